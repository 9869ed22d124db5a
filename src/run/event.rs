//! What can happen while a plan runs, as data: each event names the phase
//! it happened in, its time and its numbers; the report room words it and
//! places it on the step of that phase.

use crate::plant::SimError;
use crate::robot::{ArmSide, LinkIndex};

/// One thing that happened during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Index of the plan phase that was running.
    pub phase: usize,
    /// Simulated time, s.
    pub time: f64,
    pub kind: EventKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// The held object moved relative to the tips by `slip` (m) or turned
    /// by `turn` (rad) since the grip closed.
    Slipped {
        object: String,
        slip: f64,
        turn: f64,
        tolerance: f64,
    },
    /// A tip lost its contact with the held object for `duration` s.
    ContactLost {
        side: ArmSide,
        object: String,
        duration: f64,
    },
    /// The held object fell out of the grip: no tip touches it and it is
    /// `below` m under its planned position.
    Dropped { object: String, below: f64 },
    /// An actuator stayed at its limit for `duration` s.
    Saturated {
        side: ArmSide,
        joint: LinkIndex,
        duration: f64,
        limit: f64,
        /// Whether it lasted past the tolerance (a failure) or not.
        failed: bool,
    },
    /// An actuator hit its limit again and again, its torque swinging the
    /// other way between hits, for `duration` s (`hits` hits after the
    /// first): a bang-bang limit cycle (`run::cycle`).
    LimitCycle {
        side: ArmSide,
        joint: LinkIndex,
        duration: f64,
        hits: u32,
        limit: f64,
    },
    /// A relative joint angle left its range.
    JointLimit {
        side: ArmSide,
        joint: LinkIndex,
        angle: f64,
        min: f64,
        max: f64,
    },
    /// A tip is `error` m from its planned position.
    TrackingLost {
        side: ArmSide,
        error: f64,
        tolerance: f64,
    },
    /// An insertion made no progress: the object is `behind` m short of its
    /// planned depth while the tips push with `force` N.
    Jammed {
        object: String,
        behind: f64,
        force: f64,
    },
    /// A link passed into a fixture or an object it does not hold.
    Collision {
        side: ArmSide,
        link: LinkIndex,
        obstacle: String,
        depth: f64,
    },
    /// The simulation produced a non-finite or exploding value.
    Diverged(SimError),
    /// An object moved faster than anything in the cell can move it
    /// (`speed`, m/s, above `limit`), or rose `above` m higher than any arm
    /// can lift it: the integration has gone unstable (a step too large for
    /// its contacts), whatever the grip does.
    Runaway {
        object: String,
        speed: f64,
        limit: f64,
        above: f64,
    },
    /// The run reached the end of the plan with the last object it moves
    /// `error_m` (m) and `error_rad` from where the plan leaves it.
    OffTarget {
        object: String,
        error_m: f64,
        error_rad: f64,
        tolerance_m: f64,
        tolerance_rad: f64,
    },
}

impl EventKind {
    /// Whether the event ends the run as failed.
    pub fn is_failure(&self) -> bool {
        !matches!(self, EventKind::Saturated { failed: false, .. })
    }

    /// The stable name of the event's kind (summary.json's `kind`).
    pub fn name(&self) -> &'static str {
        match self {
            EventKind::Slipped { .. } => "slip",
            EventKind::ContactLost { .. } => "contact_lost",
            EventKind::Dropped { .. } => "dropped",
            EventKind::Saturated { .. } => "saturated",
            EventKind::LimitCycle { .. } => "limit_cycle",
            EventKind::JointLimit { .. } => "joint_limit",
            EventKind::TrackingLost { .. } => "tracking",
            EventKind::Jammed { .. } => "jammed",
            EventKind::Collision { .. } => "collision",
            EventKind::Diverged(_) | EventKind::Runaway { .. } => "diverged",
            EventKind::OffTarget { .. } => "off_target",
        }
    }
}

/// How far a run may stray before an event fails it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Slip of the held object relative to the tips, m.
    pub slip: f64,
    /// Tip position error, m.
    pub tracking: f64,
    /// Time a held tip may be off the object, s.
    pub contact_loss: f64,
    /// Time an actuator may stay saturated, s.
    pub saturation: f64,
    /// Time an actuator may keep hitting its limit in a cycle, s.
    pub limit_cycle: f64,
    /// Shortfall of an insertion, m.
    pub jam: f64,
    /// Depth of a link inside an obstacle, m.
    pub collision: f64,
    /// How far the last object moved may end from the plan's final pose,
    /// m and rad.
    pub final_position: f64,
    pub final_angle: f64,
    /// The speed no object reaches in the cell, m/s: a fall of 20 m.
    pub runaway_speed: f64,
}

impl Default for Tolerances {
    fn default() -> Tolerances {
        Tolerances {
            slip: 5e-3,
            tracking: 0.02,
            contact_loss: 0.02,
            saturation: 0.1,
            limit_cycle: 0.1,
            jam: 5e-3,
            collision: 2e-3,
            final_position: 5e-3,
            final_angle: 2.0 * std::f64::consts::PI / 180.0,
            runaway_speed: 20.0,
        }
    }
}
