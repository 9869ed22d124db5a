//! Robot description: the parameters of the two planar three-link arms, the
//! contact model, gravity, and the built-in default dual arm.
//!
//! A description comes from a TOML robot file (see `docs/robot.md` and
//! `model::robot_from_toml`) or is the built-in [`Robot::dual_planar`], which is
//! also what `robots/dual_planar.toml` loads to. Every value here has been
//! validated (finite, positive where physical), so [`crate::model`] and
//! [`crate::plant`] never check them again.

mod file;
mod link;

pub use file::{RobotFileError, RobotProblem};
pub use link::{LinkId, LinkIndex, Links};

/// Whether an arm (with the gravity of its robot) can start at its home pose:
/// `Err` says why not.
pub type HomeCheck = fn(&Arm, ArmSide, f64) -> Result<(), String>;

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Which of the two arms. In robot files, scripts and JSON it is written
/// `left` or `right`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ArmSide {
    Left = 0,
    Right = 1,
}

impl ArmSide {
    /// Both sides, left first: the order of per-arm arrays (`[T; 2]`, which
    /// an `ArmSide` indexes).
    pub const BOTH: [ArmSide; 2] = [ArmSide::Left, ArmSide::Right];

    /// What `f` gives each arm, left first: `ArmSide::BOTH.map(f)`, written
    /// out for the loops that run every tick (an array's `map` is not
    /// always inlined).
    #[inline]
    pub fn each<T>(mut f: impl FnMut(ArmSide) -> T) -> [T; 2] {
        [f(ArmSide::Left), f(ArmSide::Right)]
    }

    /// The name used in files and messages.
    pub fn name(self) -> &'static str {
        match self {
            ArmSide::Left => "left",
            ArmSide::Right => "right",
        }
    }

    pub fn other(self) -> ArmSide {
        match self {
            ArmSide::Left => ArmSide::Right,
            ArmSide::Right => ArmSide::Left,
        }
    }
}

impl std::fmt::Display for ArmSide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Range of a relative joint angle `q_j = θ_j − θ_{j−1}` (`q_1 = θ_1`), rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    pub min: f64,
    pub max: f64,
}

/// One link and the joint that drives it (joint j sits between link j−1, or
/// the base, and link j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// L: joint-to-joint length, m.
    pub length: f64,
    /// l: distance of the centre of mass from the link's own joint, m.
    pub com: f64,
    /// m: mass, kg.
    pub mass: f64,
    /// J: moment of inertia about the centre of mass, kg·m².
    pub inertia: f64,
    /// Largest torque the joint's actuator can apply, N·m.
    pub torque_limit: f64,
    /// Viscous friction on the relative joint velocity, N·m·s/rad.
    pub friction: f64,
    /// Optional range of the relative joint angle.
    pub limits: Option<JointLimits>,
}

/// One planar three-link arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arm {
    /// Position of joint 1 in the world, m.
    pub base: Vector2<f64>,
    pub links: [Link; 3],
    /// Tip pose (x m, y m, φ rad) the arm starts a script in.
    pub home: Vector3<f64>,
}

impl Arm {
    /// Sum of the three link lengths: the farthest the tip can be from the base.
    pub fn reach(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }
}

/// Parameters of the penalty contact model (see `docs/dynamics.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Radius of the fingertip pad centred on the tip of link 3, m.
    pub pad_radius: f64,
    /// Tip–object normal stiffness, N/m.
    pub tip_stiffness: f64,
    /// Tip–object normal damping, N·s/m.
    pub tip_damping: f64,
    /// Coulomb coefficient of a grasp until the script sets another.
    pub grip_friction: f64,
    /// Normal stiffness of one corner contact (object–fixture, object–object), N/m.
    pub surface_stiffness: f64,
    /// Normal damping of one corner contact, N·s/m.
    pub surface_damping: f64,
    /// Coulomb coefficient of corner contacts.
    pub surface_friction: f64,
    /// Sliding speed at which regularized friction reaches 1/√2 of μ·N, m/s.
    pub slip_velocity: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            pad_radius: 0.01,
            tip_stiffness: 2.0e4,
            tip_damping: 50.0,
            grip_friction: 0.5,
            surface_stiffness: 1.0e5,
            surface_damping: 200.0,
            surface_friction: 0.4,
            slip_velocity: 1.0e-3,
        }
    }
}

/// Largest robot file duet reads (64 KiB; the shipped one is 1.5 KiB).
pub const MAX_ROBOT_FILE_BYTES: usize = 64 * 1024;

/// Standard gravity, m/s², the default of a robot file.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Default home tip poses (x, y, φ) of the built-in arms: above the shared
/// workspace, link 3 level and pointing at the other arm, ready to approach
/// an object from its side.
pub const DEFAULT_HOME: [[f64; 3]; 2] = [
    [0.15, -0.55, std::f64::consts::FRAC_PI_2],
    [0.45, -0.55, -std::f64::consts::FRAC_PI_2],
];

/// A validated description of the dual arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    /// Gravitational acceleration along −y, m/s² (0 in space).
    pub gravity: f64,
    pub contact: ContactParams,
    pub left: Arm,
    pub right: Arm,
}

impl Robot {
    /// The built-in dual arm; `robots/dual_planar.toml` holds the same numbers.
    pub fn dual_planar() -> Robot {
        let link = |length, com, mass, inertia, torque_limit| Link {
            length,
            com,
            mass,
            inertia,
            torque_limit,
            friction: 0.0,
            limits: None,
        };
        Robot {
            gravity: STANDARD_GRAVITY,
            contact: ContactParams::default(),
            left: Arm {
                base: Vector2::new(0.0, 0.0),
                home: Vector3::from(DEFAULT_HOME[0]),
                links: [
                    link(0.50, 0.25, 4.0, 0.0833, 80.0),
                    link(0.40, 0.20, 3.0, 0.040, 50.0),
                    link(0.20, 0.10, 1.0, 0.0033, 20.0),
                ],
            },
            right: Arm {
                base: Vector2::new(0.6, 0.0),
                home: Vector3::from(DEFAULT_HOME[1]),
                links: [
                    link(0.45, 0.20, 3.6, 0.061, 80.0),
                    link(0.45, 0.22, 3.2, 0.054, 50.0),
                    link(0.15, 0.07, 0.8, 0.0015, 20.0),
                ],
            },
        }
    }

    pub fn arm(&self, side: ArmSide) -> &Arm {
        match side {
            ArmSide::Left => &self.left,
            ArmSide::Right => &self.right,
        }
    }

    pub fn arm_mut(&mut self, side: ArmSide) -> &mut Arm {
        match side {
            ArmSide::Left => &mut self.left,
            ArmSide::Right => &mut self.right,
        }
    }

    /// Parses and validates a robot file. `name` is what reports call the
    /// file (usually its path); `home` says whether an arm can start at its
    /// home pose (the kinematics above this room answer it: see
    /// `model::robot_from_toml`).
    pub fn from_toml_with(
        source: &str,
        name: &str,
        home: HomeCheck,
    ) -> Result<Robot, RobotFileError> {
        file::parse(source, name, home)
    }

    /// Reads, parses and validates a robot file of at most
    /// [`MAX_ROBOT_FILE_BYTES`]; `home` as for [`Robot::from_toml_with`].
    pub fn load_with(path: &std::path::Path, home: HomeCheck) -> Result<Robot, RobotFileError> {
        use std::io::Read;
        let name = path.display().to_string();
        let io = |source| RobotFileError::Io {
            path: name.clone(),
            source,
        };
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| {
                f.take(MAX_ROBOT_FILE_BYTES as u64 + 1)
                    .read_to_end(&mut bytes)
            })
            .map_err(io)?;
        if bytes.len() > MAX_ROBOT_FILE_BYTES {
            let why = format!("it is larger than {MAX_ROBOT_FILE_BYTES} bytes");
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                why,
            )));
        }
        let source = String::from_utf8(bytes).map_err(|_| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                "it is not UTF-8 text",
            ))
        })?;
        file::parse(&source, &name, home)
    }
}

impl Default for Robot {
    fn default() -> Self {
        Robot::dual_planar()
    }
}
