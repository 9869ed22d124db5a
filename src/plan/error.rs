//! Why a plan cannot be carried out: span-free findings with the numbers
//! that show it. Every finding names its operation; the report room
//! (`crate::report`) locates it at the step the operation came from and
//! words it.
use crate::robot::{ArmSide, LinkId, LinkIndex};

/// A finding about one operation of the program.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanIssue {
    /// Index of the operation in the program's tasks, counted across tasks.
    pub op: usize,
    pub error: PlanError,
}

/// A part of the robot or the held object, in a collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    /// A link of an arm (link 3 less its pad).
    Link(LinkId),
    /// The fingertip pad at the tip of link 3.
    Pad(ArmSide),
    /// An object, by its index in the program.
    Object(usize),
}

/// What a [`Body`] runs into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Obstacle {
    /// A fixture, by its index in the program.
    Fixture(usize),
    /// An object not held, by its index.
    Object(usize),
    /// A link of an arm (the other arm).
    Link(LinkId),
}

#[derive(Debug, Clone, PartialEq)]
pub enum PlanError {
    /// No joint angles put the tip there.
    Unreachable {
        arm: ArmSide,
        /// Time into the plan, s.
        time: f64,
        /// Distance of the wrist from the base, and the ring it must lie in, m.
        distance: f64,
        reach_min: f64,
        reach_max: f64,
        /// Both arms hold the object (a closed chain): the other arm cannot
        /// take over.
        carrying: bool,
    },
    /// Links 1 and 2 (nearly) aligned: |sin(θ2 − θ1)| below the margin.
    NearSingular {
        arm: ArmSide,
        time: f64,
        measure: f64,
        margin: f64,
    },
    JointLimit {
        arm: ArmSide,
        joint: LinkIndex,
        time: f64,
        angle: f64,
        min: f64,
        max: f64,
    },
    TorqueLimit {
        arm: ArmSide,
        joint: LinkIndex,
        time: f64,
        torque: f64,
        limit: f64,
    },
    TipTooFast {
        arm: ArmSide,
        time: f64,
        speed: f64,
        limit: f64,
    },
    /// The friction of the grip cannot carry the forces the motion needs.
    GripSlips {
        arm: ArmSide,
        time: f64,
        /// Planned squeeze, N.
        force: f64,
        friction: f64,
        /// Squeeze that would hold, N.
        needed: f64,
        /// The phase it slips in.
        phase: crate::plan::PhaseKind,
    },
    /// A phase or a force ramp shorter than one control period: nothing
    /// could follow it.
    TooShort {
        /// `step` or `force ramp`.
        what: &'static str,
        duration: f64,
        period: f64,
    },
    /// The plan computes a value that is not a finite number (overflow from
    /// extreme inputs).
    NotFinite {
        arm: ArmSide,
        time: f64,
        quantity: &'static str,
    },
    /// The faces of a grasp do not face each other: the angle between their
    /// outward normals is short of 180° by `off`, rad.
    FacesNotOpposed { off: f64 },
    /// An exponential path that is not near its end when its phase ends.
    Unsettled {
        /// `x`, `y` or `angle`.
        axis: &'static str,
        /// Fraction of the way it covers as written in eq. (23)–(24).
        reached: f64,
        duration: f64,
        /// The α (or β) that would settle to 0.1 %.
        settling_rate: f64,
    },
    /// An exponential path with m (or n) below 2 starts with a jump in
    /// velocity or an unbounded acceleration.
    AbruptStart { axis: &'static str, power: f64 },
    /// A link, a pad or the held object passes into a fixture, an object
    /// it does not hold, or the other arm.
    Collision {
        body: Body,
        obstacle: Obstacle,
        /// The names of the object body and of the obstacle (empty for
        /// links and pads).
        body_name: String,
        obstacle_name: String,
        /// How much higher the body would have to be at its deepest to pass
        /// over the obstacle, m.
        rise: f64,
        /// When it starts, and when it is deepest, s.
        start: f64,
        time: f64,
        /// How deep at its deepest, m.
        depth: f64,
    },
    /// A squeeze harder than the arms can hold: the torques (or the pads
    /// pressed into the faces) go beyond what the arms can do on every step
    /// that keeps it. Reported on the step that sets it, in place of those
    /// findings.
    SqueezeTooHard {
        /// The squeeze the step sets, N.
        force: f64,
        /// The largest squeeze the arms can hold (two significant digits,
        /// rounded down), N.
        fits: f64,
        /// The worst finding it causes, if it is a torque limit.
        because: Option<Box<PlanError>>,
        set_by: SqueezeSetBy,
    },
    /// The friction is so low that the squeeze that carries the weight is
    /// more than the arms can hold.
    FrictionTooLow {
        friction: f64,
        /// The squeeze that holds the weight at rest, m·g/(2μ), N.
        hold: f64,
        /// The largest squeeze the arms can hold, N.
        fits: f64,
        /// A friction with which the squeeze that fits carries the weight
        /// twice over, if there is one (at most 1) that holds the object
        /// through its motions.
        friction_needed: Option<f64>,
        /// The heaviest object that squeeze carries twice over with friction
        /// 1, kg.
        mass_fits: f64,
        set_by: SqueezeSetBy,
    },
    /// The worst plant of the declared set (`uncertainty { }`) needs more
    /// torque of a joint than it has, with the switching gain that covers
    /// the set on top: the reaching condition is certified only on a
    /// narrower set. A warning: the plan runs.
    Uncovered {
        joint: LinkId,
        /// The phase of the step where the share that fits is least.
        phase: super::PhaseKind,
        /// The worst plant's torque with the whole set, N·m.
        torque: f64,
        limit: f64,
        /// The largest share of the set's widths that fits (0: none of
        /// those looked at, the smallest being 1/16).
        fits: f64,
    },
    /// The plan would need more samples than duet keeps.
    TooLong {
        duration: f64,
        dt: f64,
        samples: usize,
        limit: usize,
        /// The longest plan duet checks, s.
        max_duration: f64,
    },
}

/// Which clause sets a squeeze, for the help that changes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SqueezeSetBy {
    /// A `grasp` step (`with F`).
    Grasp,
    /// The grasp of a primitive (`with force F`).
    Primitive,
    /// `with force F` of a step.
    Force,
    /// `with force ramp F1 -> F2 over T`.
    Ramp,
}

impl PlanError {
    /// When it happens, s, for findings at one instant.
    pub fn time(&self) -> Option<f64> {
        match *self {
            PlanError::Unreachable { time, .. }
            | PlanError::NearSingular { time, .. }
            | PlanError::JointLimit { time, .. }
            | PlanError::TorqueLimit { time, .. }
            | PlanError::TipTooFast { time, .. }
            | PlanError::GripSlips { time, .. }
            | PlanError::NotFinite { time, .. } => Some(time),
            _ => None,
        }
    }

    /// The stable code, e.g. `duet::plan::reach`.
    pub fn code(&self) -> &'static str {
        match self {
            PlanError::Unreachable { .. } => "duet::plan::reach",
            PlanError::NearSingular { .. } => "duet::plan::singular",
            PlanError::JointLimit { .. } => "duet::plan::joint_limit",
            PlanError::TorqueLimit { .. } => "duet::plan::torque",
            PlanError::TipTooFast { .. } => "duet::plan::speed",
            PlanError::GripSlips { .. } => "duet::plan::grip",
            PlanError::FacesNotOpposed { .. } => "duet::plan::faces",
            PlanError::Unsettled { .. } => "duet::plan::unsettled",
            PlanError::AbruptStart { .. } => "duet::plan::abrupt",
            PlanError::SqueezeTooHard { .. } => "duet::plan::squeeze",
            PlanError::FrictionTooLow { .. } => "duet::plan::friction",
            PlanError::TooLong { .. } => "duet::plan::too_long",
            PlanError::TooShort { .. } => "duet::plan::too_short",
            PlanError::NotFinite { .. } => "duet::plan::finite",
            PlanError::Collision { .. } => "duet::plan::collision",
            PlanError::Uncovered { .. } => "duet::plan::uncovered",
        }
    }

    /// Which arm and joint it is about, to keep one finding of a kind per
    /// operation, arm and joint (the worst), and to sort them: a joint's
    /// findings after those of its whole arm, by joint.
    pub(crate) fn key(&self) -> (std::mem::Discriminant<PlanError>, Option<ArmSide>, usize) {
        let d = std::mem::discriminant(self);
        match *self {
            PlanError::Unreachable { arm, .. }
            | PlanError::NearSingular { arm, .. }
            | PlanError::TipTooFast { arm, .. }
            | PlanError::GripSlips { arm, .. }
            | PlanError::NotFinite { arm, .. } => (d, Some(arm), 0),
            PlanError::JointLimit { arm, joint, .. }
            | PlanError::TorqueLimit { arm, joint, .. } => (d, Some(arm), joint.number()),
            PlanError::Uncovered { joint, .. } => (d, Some(joint.arm), joint.index.number()),
            PlanError::FacesNotOpposed { .. }
            | PlanError::TooLong { .. }
            | PlanError::SqueezeTooHard { .. }
            | PlanError::FrictionTooLow { .. } => (d, None, 0),
            PlanError::Unsettled { axis, .. } | PlanError::AbruptStart { axis, .. } => {
                (d, None, usize::from(axis == "y"))
            }
            PlanError::TooShort { what, .. } => (d, None, usize::from(what == "force ramp")),
            PlanError::Collision { body, obstacle, .. } => {
                // Every body and obstacle pair apart.
                let (arm, b) = match body {
                    Body::Link(LinkId { arm, .. }) | Body::Pad(arm) => (Some(arm), 0),
                    Body::Object(i) => (None, 1 + i),
                };
                let o = match obstacle {
                    Obstacle::Fixture(i) => 3 * i,
                    Obstacle::Object(i) => 3 * i + 1,
                    Obstacle::Link(..) => 2,
                };
                (d, arm, b * 1_000_000 + o)
            }
        }
    }

    /// How bad it is, to keep the worst of several alike.
    pub(crate) fn severity(&self) -> f64 {
        match *self {
            PlanError::Unreachable {
                distance,
                reach_min,
                reach_max,
                ..
            } => (distance - reach_max).max(reach_min - distance),
            PlanError::NearSingular { measure, .. } => -measure,
            PlanError::JointLimit {
                angle, min, max, ..
            } => (angle - max).max(min - angle),
            PlanError::TorqueLimit { torque, limit, .. } => torque.abs() - limit,
            PlanError::TipTooFast { speed, .. } => speed,
            PlanError::GripSlips { needed, .. } => needed,
            PlanError::FacesNotOpposed { off } => off,
            PlanError::Unsettled { reached, .. } => -reached,
            PlanError::AbruptStart { power, .. } => -power,
            PlanError::TooLong { samples, .. } => samples as f64,
            PlanError::SqueezeTooHard { force, .. } => force,
            PlanError::FrictionTooLow { hold, .. } => hold,
            PlanError::TooShort { duration, .. } => -duration,
            PlanError::NotFinite { time, .. } => -time,
            PlanError::Collision { depth, .. } => depth,
            // The least share that fits, then the most torque over the limit.
            PlanError::Uncovered {
                fits,
                torque,
                limit,
                ..
            } => (1.0 - fits) * 1e3 + torque / limit.max(f64::MIN_POSITIVE),
        }
    }

    /// Whether the plan can run with it: the finding is a warning.
    pub fn is_warning(&self) -> bool {
        matches!(self, PlanError::Uncovered { .. })
    }
}
