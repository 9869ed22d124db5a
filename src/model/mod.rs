//! Kinematics and dynamics of one planar three-link arm.
