//! Every default the language fills in, and the tolerances of its geometric
//! checks. docs/language.md ("Defaults") lists these same numbers.

use crate::program::Vec2;

/// Smallest default grip, N: gravity may be zero, a grip still has to hold.
pub const MIN_GRIP: f64 = 2.0;
/// A default grip squeezes this many times harder than the weight needs.
pub const GRIP_SAFETY: f64 = 2.0;
/// Peak Cartesian speed of a default-timed motion, m/s.
pub const SPEED_LIMIT: f64 = 0.25;
/// Peak turn rate of a default-timed motion, rad/s (90 deg/s).
pub const TURN_RATE_LIMIT: f64 = std::f64::consts::FRAC_PI_2;
/// Peak speed over mean speed of a quintic rest-to-rest motion (15/8).
pub const QUINTIC_PEAK: f64 = 1.875;
/// Shortest default motion, s.
pub const MIN_DURATION: f64 = 0.5;
/// Default durations of grasp and release, s.
pub const GRASP_DURATION: f64 = 0.5;
pub const RELEASE_DURATION: f64 = 0.5;
pub use crate::program::STANDOFF;
/// Farthest a pad may be from its face for a grasp to close on it, m.
pub const MAX_GRASP_GAP: f64 = 0.03;
/// Clearance of the pad above the surface an object rests on, m.
pub const PAD_CLEARANCE: f64 = 0.005;
/// Height a primitive lifts a resting object above the higher of its start
/// and goal before carrying it, m.
pub const LIFT_CLEARANCE: f64 = 0.05;
/// Gap between the bottom of an object and the rim of a hole when the object
/// is brought above it, m.
pub const HOLE_CLEARANCE: f64 = 0.02;
/// Default retreat distance, m.
pub const RETREAT_DISTANCE: f64 = 0.05;
/// An object whose bottom is within this of a surface rests on it, m.
pub const REST_TOLERANCE: f64 = 1e-3;
/// Overlaps smaller than this are not reported, m.
pub const OVERLAP_TOLERANCE: f64 = 5e-4;
/// A released object that falls farther than this is warned about, m.
pub const DROP_WARNING: f64 = 0.02;
/// Angles within this of level count as level, rad (0.5 deg).
pub const LEVEL_TOLERANCE: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Width of the solid rim on each side of a hole, and thickness of its
/// floor, m.
pub const HOLE_RIM: f64 = 0.05;
pub const HOLE_FLOOR: f64 = 0.02;

/// What the language needs to know of the robot: gravity, the fingertip pad,
/// where the tips start, and the robot itself (its link masses, for the
/// real plant's settings and the uncertainty set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Context {
    /// m/s², along −y.
    pub gravity: f64,
    /// Radius of the fingertip pad, m.
    pub pad_radius: f64,
    /// Tip positions and angles at the start of the first task, left then right.
    pub home_tips: [Vec2; 2],
    pub home_phis: [f64; 2],
    /// Tip–object friction of a grasp that names none, on an object that
    /// declares none: the robot file's `grip_friction`.
    pub friction: f64,
    robot: crate::robot::Robot,
}

impl Context {
    /// What the language needs of `robot`.
    pub fn of(robot: &crate::robot::Robot) -> Context {
        let tip = |arm: &crate::robot::Arm| Vec2::new(arm.home[0], arm.home[1]);
        Context {
            gravity: robot.gravity,
            pad_radius: robot.contact.pad_radius,
            home_tips: [tip(&robot.left), tip(&robot.right)],
            home_phis: [robot.left.home[2], robot.right.home[2]],
            friction: robot.contact.grip_friction,
            robot: *robot,
        }
    }

    /// The robot the context is of.
    pub fn robot(&self) -> crate::robot::Robot {
        self.robot
    }
}

impl Default for Context {
    /// The built-in dual arm (robots/dual_planar.toml).
    fn default() -> Context {
        Context::of(&crate::robot::Robot::dual_planar())
    }
}
