//! The words of what the steps do to the scene: what the arms hold, the
//! grip, and where objects are put, set down and inserted.

use super::{Wording, force, length, quantity, round, unlisted, w};
use crate::lang::diag::Error;
use crate::lang::units::Dim;

/// What the arms hold, and the grip.
pub(super) fn held_and_grip(error: &Error) -> Wording {
    match error {
        Error::NotHeld { object, step } => w(
            format!("cannot {step} `{object}`: the arms are not holding it"),
            "not held here",
            Some(format!("grasp it first: `grasp {object}`")),
        ),
        Error::AlreadyHeld { object } => w(
            format!("`{object}` is already held"),
            "already held",
            Some("remove this grasp, or release first".into()),
        ),
        Error::ArmsBusy { held } => w(
            format!("the arms are holding `{held}`"),
            "arms busy",
            Some(format!("release `{held}` first")),
        ),
        Error::NotAtFace {
            object,
            arm,
            distance,
        } => w(
            format!(
                "the {arm} arm is {} away from its face of `{object}`",
                length(*distance)
            ),
            "too far to grasp",
            Some(format!(
                "approach the face first: `approach {arm} to {object}.{arm}`"
            )),
        ),
        Error::NotApproached { object } => w(
            format!("the arms have not approached `{object}`"),
            "grasp without approach",
            Some(format!(
                "add `approach both to {object}` before, or use `pick_and_place`"
            )),
        ),
        Error::WeakGrip { .. } => weak_grip(error),
        _ => unlisted(error),
    }
}

/// A grip that does not carry the weight. No number beyond what duet
/// computes is printed: a weight or a squeeze that overflows is said to.
fn weak_grip(error: &Error) -> Wording {
    let Error::WeakGrip {
        ref object,
        force,
        friction,
        mass,
        weight,
        needed,
        default_friction,
    } = *error
    else {
        return unlisted(error);
    };
    let mu = round(friction, 4);
    if !weight.is_finite() {
        return w(
            format!(
                "`{object}` is too heavy to carry: its weight, {} × g, is beyond any force duet computes",
                quantity(mass, Dim::MASS)
            ),
            "weight beyond any force",
            Some(format!(
                "give `{object}` a mass two arms can carry, such as `mass 0.5 kg`"
            )),
        );
    }
    if !force.is_finite() {
        // The default grip, twice what the weight needs, overflows.
        let raise = if default_friction > friction {
            default_friction
        } else {
            1.0
        };
        return w(
            format!(
                "with friction {mu} no squeeze carries `{object}`: the grip its weight of {} needs is beyond any force duet computes",
                self::force(weight)
            ),
            "friction too low",
            Some(format!(
                "raise the friction (`friction {}`)",
                round(raise, 4)
            )),
        );
    }
    let help = if needed.is_finite() {
        format!(
            "squeeze with at least {} (or raise the friction)",
            self::force(needed)
        )
    } else {
        // The friction, not the squeeze, is what is missing.
        let mu_needed = (weight / (2.0 * force) * 1e4).ceil() / 1e4;
        if mu_needed <= 1.0 {
            format!("raise the friction to at least {}", round(mu_needed, 4))
        } else {
            format!(
                "raise the friction to 1 and squeeze with at least {}",
                self::force(weight / 2.0)
            )
        }
    };
    w(
        format!(
            "the grip cannot carry `{object}`: 2·μ·F = 2 × {mu} × {} = {} is less than its weight {}",
            self::force(force),
            self::force(2.0 * friction * force),
            self::force(weight)
        ),
        "grip too weak",
        Some(help),
    )
}

/// Where objects are put, set down and inserted.
pub(super) fn placement(error: &Error) -> Wording {
    match error {
        Error::Overlap {
            object,
            other,
            depth,
        } => w(
            format!("`{object}` overlaps `{other}` by {}", length(*depth)),
            "overlapping",
            Some(format!(
                "move `{object}` so that it does not overlap `{other}`"
            )),
        ),
        Error::Floating {
            object,
            drop,
            full_depth,
        } => match drop {
            Some((d, onto)) => w(
                format!("`{object}` is {} above `{onto}` and will fall", length(*d)),
                "nothing holds it here",
                Some(match full_depth {
                    Some(depth) => format!(
                        "insert it the full depth, `depth {}`, so that it rests on the floor of `{onto}`",
                        length(*depth)
                    ),
                    None => format!("set it down on `{onto}` before letting go"),
                }),
            ),
            None => w(
                format!("nothing is under `{object}`: it will fall"),
                "nothing under it",
                Some("put it on a fixture or another object".into()),
            ),
        },
        Error::Unsupported {
            object,
            under,
            drop,
        } => w(
            match drop {
                Some((d, onto)) => format!(
                    "`{object}` rests on `{under}`, which this step moves away: it falls {} onto `{onto}`",
                    length(*d)
                ),
                None => format!(
                    "`{object}` rests on `{under}`, which this step moves away: nothing is under it, it falls out of the scene"
                ),
            },
            "takes its support away",
            Some(format!(
                "move `{object}` off `{under}` first: grasp it, lift it and place it elsewhere"
            )),
        ),
        Error::OffFixture {
            object,
            fixture,
            x,
            min,
            max,
        } => w(
            format!(
                "`{object}` is at x = {}, which is not over `{fixture}` (x from {} to {})",
                length(*x),
                length(*min),
                length(*max)
            ),
            "not over the fixture",
            Some(format!("move `{object}` over `{fixture}` first")),
        ),
        Error::NotRestingAt { object, support } => match support {
            Some((fixture, y)) => w(
                format!("`{object}` would not rest on `{fixture}` at this point"),
                "not a resting place",
                Some(format!(
                    "resting on `{fixture}`, the centre of `{object}` is at y = {}",
                    length(*y)
                )),
            ),
            None => w(
                format!("there is nothing under this point to set `{object}` down on"),
                "nothing under it",
                Some("choose a point over a fixture".into()),
            ),
        },
        Error::BelowTop { object, fixture } => w(
            format!("`{object}` is already below the top of `{fixture}`"),
            "below the surface",
            Some(format!("lift `{object}` above `{fixture}` first")),
        ),
        _ => holes(error),
    }
}

/// Placing into holes and inserting, tilts and ramps.
fn holes(error: &Error) -> Wording {
    match error {
        Error::PlaceOnHole { fixture } => w(
            format!("`{fixture}` is a hole: things go into it, not on it"),
            "a hole",
            Some(format!("use `insert OBJECT into {fixture} depth D`")),
        ),
        Error::NotAHole { fixture } => w(
            format!("`{fixture}` is a box, not a hole"),
            "not a hole",
            Some(format!(
                "use `place OBJECT on {fixture}`, or name a hole fixture"
            )),
        ),
        Error::HoleTooNarrow {
            object,
            width,
            hole,
            hole_width,
        } => w(
            format!(
                "`{object}` is {} wide and does not fit into `{hole}`, which is {} wide",
                length(*width),
                length(*hole_width)
            ),
            "too narrow",
            Some("use a narrower object or a wider hole".into()),
        ),
        Error::HoleTooShallow {
            depth,
            hole,
            hole_depth,
        } => w(
            format!(
                "the insertion depth {} is deeper than `{hole}` ({})",
                length(*depth),
                length(*hole_depth)
            ),
            "too deep",
            Some(format!("insert at most {}", length(*hole_depth))),
        ),
        Error::Misaligned {
            object,
            offset,
            allowed,
        } => w(
            format!(
                "`{object}` is {} off the axis of the hole (at most {} fits)",
                length(*offset),
                length(*allowed)
            ),
            "not above the hole",
            Some(format!(
                "move `{object}` above the hole first, or use `pin_in_hole`"
            )),
        ),
        Error::Tilted { object, angle } => w(
            format!(
                "`{object}` is turned by {} and will jam in the hole",
                quantity(*angle, Dim::ANGLE)
            ),
            "tilted",
            Some(format!("rotate it upright first: `rotate {object} by ...`")),
        ),
        Error::TiltedPlace { object, angle } => w(
            format!(
                "`{object}` is set down turned by {} and rests on one corner",
                quantity(*angle, Dim::ANGLE)
            ),
            "tilted",
            Some("rotate it level before placing it".into()),
        ),
        Error::RampTooLong { over, duration } => w(
            format!(
                "the force ramp takes {} but the step lasts {}",
                quantity(*over, Dim::TIME),
                quantity(*duration, Dim::TIME)
            ),
            "ramp longer than the step",
            Some("shorten the ramp or lengthen the step with `in`".into()),
        ),
        _ => unlisted(error),
    }
}
