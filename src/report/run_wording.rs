//! The words of what happened while a plan ran (Levels III–IV), reported at
//! the step whose phase was running, with the time and the numbers.

use crate::lang::units::Dim;
use crate::lang::wording::{Wording, quantity, round, w};
use crate::plant::SimError;
use crate::run::EventKind;

fn at(time: f64) -> String {
    format!("t = {} s", round(time, 3))
}

fn mm(v: f64) -> String {
    format!("{} mm", round(v * 1e3, 2))
}

/// The stable code of a run finding.
pub fn code(kind: &EventKind) -> &'static str {
    match kind {
        EventKind::Slipped { .. } => "duet::run::slip",
        EventKind::ContactLost { .. } => "duet::run::contact_lost",
        EventKind::Dropped { .. } => "duet::run::dropped",
        EventKind::Saturated { .. } => "duet::run::saturated",
        EventKind::LimitCycle { .. } => "duet::run::limit_cycle",
        EventKind::JointLimit { .. } => "duet::run::joint_limit",
        EventKind::TrackingLost { .. } => "duet::run::tracking",
        EventKind::Jammed { .. } => "duet::run::jammed",
        EventKind::Collision { .. } => "duet::run::collision",
        EventKind::Diverged(_) | EventKind::Runaway { .. } => "duet::run::diverged",
        EventKind::OffTarget { .. } => "duet::run::off_target",
    }
}

pub fn describe(kind: &EventKind, time: f64) -> Wording {
    match kind {
        EventKind::Slipped {
            object,
            slip,
            turn,
            tolerance,
        } => w(
            format!(
                "`{object}` slipped in the grip: it moved {} relative to the tips{} (the tolerance is {})",
                mm(*slip),
                if turn.abs() > 1e-3 {
                    format!(" and turned {}°", round(turn.to_degrees(), 1))
                } else {
                    String::new()
                },
                mm(*tolerance)
            ),
            format!("slipped at {}", at(time)),
            Some(
                "grip harder (`with ... N`) or with more friction, or move more slowly so the tips need less force"
                    .into(),
            ),
        ),
        EventKind::ContactLost {
            side,
            object,
            duration,
        } => w(
            format!(
                "the {side} tip lost its contact with `{object}` for {} while holding it",
                quantity(*duration, Dim::TIME)
            ),
            format!("contact lost at {}", at(time)),
            Some("grip harder, or give the step more time so the arms need less force".into()),
        ),
        EventKind::Dropped { object, below } => w(
            format!(
                "`{object}` fell out of the grip: it is {} below where the plan holds it and no tip touches it",
                mm(*below)
            ),
            format!("dropped at {}", at(time)),
            Some(
                "the grip is too weak for the object as it really is: raise the grip force (2·μ·F must exceed m·g)"
                    .into(),
            ),
        ),
        EventKind::Saturated {
            side,
            joint,
            duration,
            limit,
            failed,
        } => w(
            if *failed {
                format!(
                    "joint {joint} of the {side} arm stayed at its torque limit ({} N·m) for more than {}",
                    round(*limit, 1),
                    quantity(*duration, Dim::TIME)
                )
            } else {
                format!(
                    "joint {joint} of the {side} arm touched its torque limit ({} N·m) for {}",
                    round(*limit, 1),
                    quantity(*duration, Dim::TIME)
                )
            },
            format!("saturated at {}", at(time)),
            Some("give the step more time, carry less, or lower the controller's gains".into()),
        ),
        EventKind::LimitCycle {
            side,
            joint,
            duration,
            hits,
            limit,
        } => w(
            format!(
                "joint {joint} of the {side} arm is in a bang-bang limit cycle: it hit its torque limit ({} N·m) {} times in {}, swinging the other way between hits",
                round(*limit, 1),
                hits + 1,
                quantity(*duration, Dim::TIME)
            ),
            format!("limit cycle from {}", at(time - duration)),
            Some("lower the controller's gains (its bandwidth), or give the step more time".into()),
        ),
        EventKind::JointLimit {
            side,
            joint,
            angle,
            min,
            max,
        } => w(
            format!(
                "joint {joint} of the {side} arm reached {}°, outside its range [{}°, {}°]",
                round(angle.to_degrees(), 1),
                round(min.to_degrees(), 1),
                round(max.to_degrees(), 1)
            ),
            format!("out of range at {}", at(time)),
            Some("choose a target the arm reaches with its joints inside their ranges".into()),
        ),
        EventKind::TrackingLost {
            side,
            error,
            tolerance,
        } => w(
            format!(
                "the {side} tip is {} from its planned position (the tolerance is {})",
                mm(*error),
                mm(*tolerance)
            ),
            format!("off its path at {}", at(time)),
            Some("give the step more time, or check that the robot file matches the arm".into()),
        ),
        EventKind::Jammed {
            object,
            behind,
            force,
        } => w(
            format!(
                "the insertion of `{object}` jammed: it is {} short of its planned place while the tips squeeze with {} N",
                mm(*behind),
                round(*force, 1)
            ),
            format!("jammed at {}", at(time)),
            Some("the part does not go in as planned: check that the hole and the part are the sizes the script says, align them before inserting, or insert less deep".into()),
        ),
        EventKind::Collision {
            side,
            link,
            obstacle,
            depth,
        } => w(
            format!(
                "link {link} of the {side} arm passed {} into `{obstacle}`",
                mm(*depth)
            ),
            format!("collision at {}", at(time)),
            Some("add a waypoint that goes around it (an `approach` above it first)".into()),
        ),
        EventKind::Diverged(e) => w(
            format!("the simulation failed: {}", sim_error(e)),
            format!("diverged at {}", at(time)),
            Some("use a smaller `sim { step }`, or lower the controller's gains".into()),
        ),
        EventKind::Runaway {
            object,
            speed,
            limit,
            above,
        } => w(
            if *above > 0.0 {
                format!(
                    "the simulation diverged: `{object}` rose to {} above the highest an arm can lift it",
                    mm(*above)
                )
            } else {
                format!(
                    "the simulation diverged: `{object}` moved at {} m/s, faster than anything in the cell moves it ({} m/s)",
                    round(*speed, 1),
                    round(*limit, 1)
                )
            },
            format!("diverged at {}", at(time)),
            Some("the step is too large for the object's contacts: use a smaller `sim { step }` (docs/dynamics.md, \"The step\"), or a heavier object".into()),
        ),
        EventKind::OffTarget {
            object,
            error_m,
            error_rad,
            tolerance_m,
            tolerance_rad,
        } => w(
            format!(
                "`{object}` ended {} and {}° from where the plan leaves it (the tolerance is {} and {}°)",
                mm(*error_m),
                round(error_rad.to_degrees(), 2),
                mm(*tolerance_m),
                round(tolerance_rad.to_degrees(), 1)
            ),
            format!("off target at {}", at(time)),
            Some("the object did not come to rest where the plan puts it: check where it is let go (over a support, level, and not over an edge), and the real plant's sizes and masses".into()),
        ),
    }
}

fn sim_error(e: &SimError) -> String {
    e.to_string()
}
