//! The words of the findings about the real plant's settings: names with
//! two points, the times of steps, the ranges of `uncertainty`, and a real
//! plant outside the declared set.

use super::{Wording, quantity, w};
use crate::lang::diag::{Error, TimeProblem};

pub(super) fn plant(error: &Error) -> Wording {
    match error {
        Error::SettingAsValue { name } => w(
            format!("`{name}` names a setting of the real plant, not a value"),
            "not a value",
            Some(
                "a value's name has at most one point (`crate.top`); settings of the real plant go in `sim { actual ... }` and `uncertainty { ... }`"
                    .into(),
            ),
        ),
        Error::ActualTime { name, problem } => match problem {
            TimeProblem::NotTaken => w(
                format!("`{name}` holds for the whole run: it takes no time"),
                "no time here",
                Some(
                    "remove the `at ...`; of the real plant, a joint's `disturbance` and `torque_limit` step at a time, and `sensor.force.dropout` is one"
                        .into(),
                ),
            ),
            TimeProblem::TimeAlone => w(
                format!("`{name}` is a time, written after `at`"),
                "a number where the time belongs",
                Some(format!(
                    "write `{name} at 3 s` (`@3s` on a command line); in `uncertainty`, `{name} at 2 s to 5 s`"
                )),
            ),
            TimeProblem::BeforeRange => w(
                format!("the range of `{name}` is of its value; its time comes after the range"),
                "`at` before the range",
                Some(format!("write e.g. `{name} -1 Nm to 1 Nm at 2 s`")),
            ),
        },
        Error::RangeForm => w(
            "a line of `uncertainty` names a setting of the real plant, then its range",
            "expected NAME LO to HI",
            Some(
                "write e.g. `crate.mass 0.25 kg to 3 kg`, `links.mass 0.5 to 1.5` or `left.j2.friction 0 Nm to 0.5 Nm`"
                    .into(),
            ),
        ),
        Error::RangeTwice { name } => w(
            format!("`{name}` is given two ranges"),
            "given again here",
            Some(format!("keep one range of `{name}`")),
        ),
        Error::RangeOrder { name, lo, hi, dim } => w(
            format!(
                "the range of `{name}` runs backwards: {} to {}",
                quantity(*lo, *dim),
                quantity(*hi, *dim)
            ),
            "low end above the high end",
            Some(format!(
                "write the low end first: `{} to {}`",
                quantity(*hi, *dim),
                quantity(*lo, *dim)
            )),
        ),
        Error::OutsideSet {
            name,
            range,
            value,
            dim,
            interval,
            unbelieved,
            declared,
        } => {
            let set = match interval {
                Some((lo, hi)) if lo == hi => {
                    format!("which holds it at {}", quantity(*lo, *dim))
                }
                Some((lo, hi)) => format!(
                    "which holds it from {} to {}",
                    quantity(*lo, *dim),
                    quantity(*hi, *dim)
                ),
                None => format!("which holds only what the script believes ({unbelieved})"),
            };
            let help = match (declared, interval) {
                (true, Some((lo, hi))) if lo != hi => {
                    format!("widen the range of `{range}` in `uncertainty`, or give a value within it")
                }
                (true, _) => format!("give `{range}` a range in `uncertainty` that holds this value"),
                (false, _) => format!(
                    "without an `uncertainty` block the set is every link's mass within ±50 %: declare what the plant may be, e.g. `uncertainty {{ {range} LO to HI }}`"
                ),
            };
            w(
                format!(
                    "the real plant's `{name}` of {} lies outside the uncertainty set, {set}; the plan does not certify this run",
                    quantity(*value, *dim)
                ),
                "outside the uncertainty set",
                Some(help),
            )
        }
        _ => super::unlisted(error),
    }
}
