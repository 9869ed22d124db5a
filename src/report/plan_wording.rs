//! The words of the plan's findings (Level II), reported at the step that
//! asks for what cannot be done.

use crate::lang::units::Dim;
use crate::lang::wording::{Wording, quantity, round, w};
use crate::plan::{PhaseKind, PlanError, SqueezeSetBy};
use crate::robot::LinkId;

fn at(time: f64) -> String {
    format!("t = {} s", round(time, 2))
}

fn length(v: f64) -> String {
    quantity(v, Dim::LENGTH)
}

fn force(v: f64) -> String {
    quantity(v, Dim::FORCE)
}

/// A number of two significant digits, as the plan rounded it (0.052, 95).
fn two_digits(v: f64) -> String {
    let digits = if v > 0.0 && v.is_finite() {
        (1 - v.log10().floor() as i64).clamp(0, 12) as usize
    } else {
        0
    };
    round(v, digits)
}

/// The words of a finding of the plan.
pub fn describe(e: &PlanError) -> Wording {
    match e {
        PlanError::Unreachable { .. }
        | PlanError::NearSingular { .. }
        | PlanError::JointLimit { .. }
        | PlanError::TorqueLimit { .. }
        | PlanError::TipTooFast { .. } => arms(e),
        PlanError::GripSlips { .. } => grip(e),
        PlanError::TooShort { .. }
        | PlanError::NotFinite { .. }
        | PlanError::FacesNotOpposed { .. }
        | PlanError::Unsettled { .. }
        | PlanError::TooLong { .. }
        | PlanError::AbruptStart { .. } => timing(e),
        PlanError::Collision { .. } => collision(e),
        PlanError::Uncovered { .. } => uncovered(e),
        PlanError::SqueezeTooHard { .. } | PlanError::FrictionTooLow { .. } => squeeze(e),
    }
}

/// The declared set's worst plant over a joint's torque limit.
fn uncovered(e: &PlanError) -> Wording {
    let PlanError::Uncovered {
        joint,
        phase,
        torque,
        limit,
        fits,
    } = *e
    else {
        return w(String::new(), String::new(), None);
    };
    let share = if fits > 0.0 {
        format!(
            "certified on {} % of the set's widths",
            round(100.0 * fits, 0)
        )
    } else {
        "certified on no share of the set looked at (1/16 and up)".to_string()
    };
    w(
        format!(
            "the declared uncertainty does not fit the torque limit of joint {} of the {} arm during `{}`: its worst plant, with the switching gain that covers it, needs {} N·m of {} N·m",
            joint.index,
            joint.arm,
            phase.name(),
            round(torque, 1),
            round(limit, 1)
        ),
        share,
        Some(
            "narrow the `uncertainty` block, give the step more time with `in`, or carry less"
                .into(),
        ),
    )
}

/// A squeeze the arms cannot hold, on the step that sets it.
fn squeeze(e: &PlanError) -> Wording {
    match e {
        PlanError::SqueezeTooHard {
            force: f,
            fits,
            because,
            set_by,
        } => {
            let why = match because.as_deref() {
                Some(PlanError::TorqueLimit {
                    arm,
                    joint,
                    torque,
                    limit,
                    ..
                }) => format!(
                    "joint {joint} of the {arm} arm would need {} N·m, more than its limit of {} N·m",
                    round(torque.abs(), 1),
                    round(*limit, 1)
                ),
                _ => "the pads pressed that far into the faces take the tips where the arms cannot follow".into(),
            };
            let fits = two_digits(*fits);
            let help = match set_by {
                SqueezeSetBy::Grasp => format!("grasp with at most {fits} N (`with {fits} N`)"),
                SqueezeSetBy::Force | SqueezeSetBy::Primitive => {
                    format!("squeeze with at most {fits} N (`with force {fits} N`)")
                }
                SqueezeSetBy::Ramp => format!("keep both ends of the ramp at most {fits} N"),
            };
            w(
                format!(
                    "a squeeze of {} is more than the arms can hold: {why}",
                    force(*f)
                ),
                format!("squeezes {}", force(*f)),
                Some(help),
            )
        }
        PlanError::FrictionTooLow {
            friction,
            hold,
            fits,
            friction_needed,
            mass_fits,
            set_by,
        } => {
            let fits = two_digits(*fits);
            let help = match (friction_needed, set_by) {
                (Some(mu), SqueezeSetBy::Grasp) => format!(
                    "raise the friction and squeeze at most {fits} N: `with {fits} N friction {}` carries the object twice over",
                    two_digits(*mu)
                ),
                (Some(mu), SqueezeSetBy::Primitive) => format!(
                    "raise the friction and squeeze at most {fits} N: `with force {fits} N friction {}` carries the object twice over",
                    two_digits(*mu)
                ),
                (Some(mu), _) => format!(
                    "raise the friction of the grasp to {} and squeeze at most {fits} N here",
                    two_digits(*mu)
                ),
                (None, _) => format!(
                    "no squeeze the arms can hold carries this object: make it at most {} heavy",
                    quantity(*mass_fits, Dim::MASS)
                ),
            };
            w(
                format!(
                    "with friction {} the grip must squeeze at least {} to carry the object, more than the {fits} N the arms can hold",
                    round(*friction, 4),
                    force(*hold)
                ),
                format!("friction {}", round(*friction, 4)),
                Some(help),
            )
        }
        _ => w(e.code(), "", None),
    }
}

/// A link, a pad or the held object passing through something.
fn collision(e: &PlanError) -> Wording {
    use crate::plan::{Body, Obstacle};
    let PlanError::Collision {
        body,
        obstacle,
        ref body_name,
        ref obstacle_name,
        rise,
        start,
        time,
        depth,
    } = *e
    else {
        return w(e.code(), "", None);
    };
    let who = match body {
        Body::Link(link) => format!("link {} of the {} arm", link.index, link.arm),
        Body::Pad(arm) => format!("the {arm} arm's fingertip pad"),
        Body::Object(_) => format!("`{body_name}`"),
    };
    let what = match obstacle {
        Obstacle::Fixture(_) | Obstacle::Object(_) => format!("`{obstacle_name}`"),
        Obstacle::Link(link) => format!("link {} of the {} arm", link.index, link.arm),
    };
    let when = if start <= 0.0 {
        "in the start pose".to_string()
    } else {
        format!("from {}", at(start))
    };
    let during = if time > start {
        format!(", deepest at {}", at(time))
    } else {
        String::new()
    };
    let rise = length(((rise + 0.01) * 100.0).ceil() / 100.0);
    let (message, help) = match (body, obstacle) {
        (Body::Link(LinkId { arm, .. }) | Body::Pad(arm), Obstacle::Link(other)) => (
            format!(
                "{who} runs into {what} {when}{during}: they overlap by {}",
                length(depth)
            ),
            format!(
                "keep the arms apart: move the {} arm out of the way first, or give the {arm} arm a target farther from it",
                other.arm
            ),
        ),
        (Body::Object(_), _) => (
            format!("{who} passes {} into {what} {when}{during}", length(depth)),
            format!("carry `{body_name}` over {what}: lift it by at least {rise} before this step"),
        ),
        (Body::Link(LinkId { arm, .. }) | Body::Pad(arm), _) if start <= 0.0 => (
            format!("{who} passes {} into {what} {when}", length(depth)),
            format!(
                "move {what} out of the {arm} arm's start pose, or give the arm another `home` in the robot file"
            ),
        ),
        (Body::Link(LinkId { arm, .. }) | Body::Pad(arm), _) => (
            format!("{who} passes {} into {what} {when}{during}", length(depth)),
            format!(
                "take the {arm} arm around {what}: add a waypoint before this step (an `approach {arm} to ...` at least {rise} higher), or move {what} out of its way"
            ),
        ),
    };
    let label = if start <= 0.0 {
        "collision in the start pose".to_string()
    } else {
        format!("collision at {}", at(start))
    };
    w(message, label, Some(help))
}

/// What the arms cannot do: reach, singular poses, joint and torque limits,
/// tip speed.
fn arms(e: &PlanError) -> Wording {
    match *e {
        PlanError::Unreachable {
            arm,
            time,
            distance,
            reach_min,
            reach_max,
            carrying,
        } => {
            let why = if !distance.is_finite() {
                "farther from its base than any number duet computes".to_string()
            } else if distance > reach_max {
                format!(
                    "{} from its base, beyond its reach of {}",
                    length(distance),
                    length(reach_max)
                )
            } else {
                format!(
                    "{} from its base, closer than its links allow ({})",
                    length(distance),
                    length(reach_min)
                )
            };
            let help = if distance > reach_max && carrying {
                // Both arms hold it: neither can hand it to the other.
                "carry the object closer to both arms' bases"
            } else if distance > reach_max {
                "move the target toward the arm's base, or use the other arm"
            } else {
                "move the target away from the arm's base"
            };
            w(
                format!("the {arm} arm cannot reach this pose: its wrist would be {why}"),
                format!("out of the {arm} arm's reach at {}", at(time)),
                Some(help.into()),
            )
        }
        PlanError::NearSingular {
            arm,
            time,
            measure,
            margin,
        } => w(
            format!(
                "the {arm} arm comes close to a singular pose: links 1 and 2 nearly line up (|sin(θ2 − θ1)| = {}, below {})",
                round(measure, 3),
                round(margin, 3)
            ),
            format!("near-singular at {}", at(time)),
            Some("keep the target away from the edge of the arm's reach".into()),
        ),
        PlanError::JointLimit {
            arm,
            joint,
            time,
            angle,
            min,
            max,
        } => w(
            format!(
                "joint {joint} of the {arm} arm would turn to {}, outside its limits {} to {}",
                quantity(angle, Dim::ANGLE),
                quantity(min, Dim::ANGLE),
                quantity(max, Dim::ANGLE)
            ),
            format!("beyond the joint limit at {}", at(time)),
            Some("choose a target the arm reaches within its joint limits".into()),
        ),
        PlanError::TorqueLimit {
            arm,
            joint,
            time,
            torque,
            limit,
        } => w(
            format!(
                "joint {joint} of the {arm} arm needs {} N·m, more than its limit of {} N·m",
                round(torque.abs(), 1),
                round(limit, 1)
            ),
            format!("torque over the limit at {}", at(time)),
            Some("give the step more time with `in`, or carry less".into()),
        ),
        PlanError::TipTooFast {
            arm,
            time,
            speed,
            limit,
        } => w(
            format!(
                "the {arm} tip would move at {} m/s, faster than the limit of {} m/s",
                round(speed, 3),
                round(limit, 3)
            ),
            format!("too fast at {}", at(time)),
            Some("give the step more time with `in`".into()),
        ),
        _ => w(e.code(), "", None),
    }
}

/// A grip that slips in the planned motion.
fn grip(e: &PlanError) -> Wording {
    let PlanError::GripSlips {
        arm,
        time,
        force,
        friction,
        needed,
        phase,
    } = *e
    else {
        return w(e.code(), "", None);
    };
    let label = format!("slips at {}", at(time));
    if !needed.is_finite() {
        // No number past what duet computes: say that no squeeze holds.
        return w(
            format!(
                "the grip slips: no squeeze of the {arm} tip holds the object through this motion (friction {}, squeeze {} N)",
                round(friction, 3),
                round(force, 2)
            ),
            label,
            Some(format!(
                "give the {phase} more time, so that it moves the object more gently"
            )),
        );
    }
    let at_least = (needed * 1.1).ceil();
    // While the object only hangs in the grip (the squeeze phase of a grasp,
    // a wait) only a harder grasp helps.
    let hangs = match phase {
        PhaseKind::Squeeze | PhaseKind::Wait => true,
        PhaseKind::Approach
        | PhaseKind::Close
        | PhaseKind::Lift
        | PhaseKind::Move
        | PhaseKind::Rotate
        | PhaseKind::Place
        | PhaseKind::Align
        | PhaseKind::Insert
        | PhaseKind::Unsqueeze
        | PhaseKind::Open
        | PhaseKind::Retreat => false,
    };
    let help = if hangs {
        format!("grasp with at least {at_least} N (`grasp ... with {at_least} N`)")
    } else {
        format!("squeeze harder (`with force {at_least} N`), or give the step more time")
    };
    w(
        format!(
            "the grip slips: to hold the object through this motion the {arm} tip needs a squeeze of {} N (friction {}), but the plan squeezes {} N",
            round(needed, 2),
            round(friction, 3),
            round(force, 2)
        ),
        label,
        Some(help),
    )
}

/// What the timing, the paths or the numbers do not allow.
fn timing(e: &PlanError) -> Wording {
    match *e {
        PlanError::TooShort {
            what,
            duration,
            period,
        } => w(
            format!(
                "this {what} lasts {}, less than one control period ({}): nothing can follow it",
                quantity(duration, Dim::TIME),
                quantity(period, Dim::TIME)
            ),
            format!("{what} too short"),
            Some(if period > crate::plan::MAX_DURATION {
                // No step of a plan duet checks lasts a period that long.
                "raise the control rate in `sim`".to_string()
            } else {
                format!(
                    "give it at least {}, or raise the control rate in `sim`",
                    quantity(period, Dim::TIME)
                )
            }),
        ),
        PlanError::NotFinite {
            arm,
            time,
            quantity: what,
        } => w(
            format!("the {arm} arm's {what} is not a finite number"),
            format!("not finite at {}", at(time)),
            Some("some value of the script or robot file is too large or too small to plan with".into()),
        ),
        PlanError::FacesNotOpposed { off } => w(
            format!(
                "the two grasped faces do not face each other: they are {} from opposite",
                quantity(off, Dim::ANGLE)
            ),
            "faces not opposed",
            Some("grasp the object while two of its faces look at the arms (turned by less than 25°)".into()),
        ),
        PlanError::Unsettled {
            axis,
            reached,
            duration,
            settling_rate,
        } => w(
            format!(
                "the exponential path does not settle: on {axis} it covers only {} % of the way in {}",
                round(100.0 * reached, 2),
                quantity(duration, Dim::TIME)
            ),
            "does not settle",
            Some(format!(
                "use a rate of at least {} to settle to 0.1 % (`{} {}`), or give the step more time",
                round(settling_rate, 3),
                if axis == "y" { "beta" } else { "alpha" },
                round((settling_rate * 100.0).ceil() / 100.0, 2)
            )),
        ),
        PlanError::TooLong {
            duration,
            samples,
            limit,
            max_duration,
            ..
        } if samples <= limit && duration.is_finite() => w(
            format!(
                "the plan lasts {}, more than the {} duet checks",
                quantity(duration, Dim::TIME),
                quantity(max_duration, Dim::TIME)
            ),
            "the plan passes the limit here",
            Some("split the work into shorter scripts".into()),
        ),
        PlanError::TooLong {
            duration,
            dt,
            samples,
            limit,
            ..
        } => w(
            if duration.is_finite() {
                format!(
                    "the plan lasts {} and would need {} samples of {}, more than the {limit} duet keeps",
                    quantity(duration, Dim::TIME),
                    // A count past 10¹⁵ is not worth its digits.
                    if samples as f64 >= 1e15 {
                        format!("about {:.1e}", duration / dt)
                    } else {
                        samples.to_string()
                    },
                    quantity(dt, Dim::TIME)
                )
            } else {
                format!("the plan would last forever, more than the {limit} samples duet keeps")
            },
            "the plan passes the limit here",
            Some("split the work into shorter scripts, or lower the control rate in `sim`".into()),
        ),
        PlanError::AbruptStart { axis, power } => w(
            format!(
                "with {} = {} the exponential path does not start at rest",
                if axis == "y" { "n" } else { "m" },
                round(power, 3)
            ),
            "starts with a jump",
            Some(format!(
                "use {} of at least 2 (the path then starts with zero speed)",
                if axis == "y" { "n" } else { "m" }
            )),
        ),
        _ => w(e.code(), "", None),
    }
}
