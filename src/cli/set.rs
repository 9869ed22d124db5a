//! `--set NAME=VALUE`: what the simulated plant really is, given on the
//! command line (the same names as `sim { actual ... }`): `OBJECT.mass`,
//! `OBJECT.friction`, `OBJECT.width`, `HOLE.width`, `left.m1`–`left.m3`, `right.m1`–`right.m3` (link
//! masses) and `links.mass_scale` (every link's mass times a factor).

use duet::program::Program;
use duet::robot::ArmSide;
use duet::run::Actual;

/// A number and its unit: `1.5kg`, `1.5 kg`, `1500 g`, `0.3`.
fn number(text: &str) -> Option<(f64, &str)> {
    let text = text.trim();
    let end = text
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .unwrap_or(text.len());
    // `1e` would be cut inside an exponent: back off to the last digit.
    let (num, unit) = text.split_at(end);
    let value: f64 = num.parse().ok()?;
    Some((value, unit.trim()))
}

/// A kind of quantity `--set` reads: its name, an example, and its units
/// with their factors to SI.
struct Kind {
    what: &'static str,
    example: &'static str,
    units: &'static [(&'static str, f64)],
}

const MASS: Kind = Kind {
    what: "mass",
    example: "1.5kg",
    units: &[("kg", 1.0), ("g", 1e-3)],
};

const LENGTH: Kind = Kind {
    what: "length",
    example: "5.1cm",
    units: &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3)],
};

/// A positive quantity of `kind`, in SI units.
fn positive(value: &str, name: &str, kind: &Kind) -> Result<f64, String> {
    let Kind {
        what,
        example,
        units,
    } = kind;
    let Some((v, unit)) = number(value) else {
        return Err(format!(
            "`{name}` needs a {what} such as `{example}`, not `{value}`"
        ));
    };
    let si = match units.iter().find(|(u, _)| *u == unit) {
        Some((_, factor)) => v * factor,
        None if unit.is_empty() => {
            return Err(format!(
                "`{name}={value}` needs a unit: write `{value}{}`",
                units[0].0
            ));
        }
        None => {
            let names: Vec<&str> = units.iter().map(|(u, _)| *u).collect();
            return Err(format!(
                "`{name}` is a {what}, but `{unit}` is not a unit of {what} (use {})",
                names.join(", ")
            ));
        }
    };
    if si.is_finite() && si > 0.0 {
        Ok(si)
    } else {
        Err(format!("`{name}` must be a positive {what}, not `{value}`"))
    }
}

fn plain(value: &str, name: &str, what: &str) -> Result<f64, String> {
    match number(value) {
        Some((v, "")) if v.is_finite() && v >= 0.0 => Ok(v),
        Some((_, "")) => Err(format!(
            "`{name}` must be a non-negative {what}, not `{value}`"
        )),
        Some((_, unit)) => Err(format!(
            "`{name}` is a plain number: drop the unit `{unit}`"
        )),
        None => Err(format!("`{name}` needs a number, not `{value}`")),
    }
}

/// One `NAME=VALUE`.
pub fn parse(text: &str, program: &Program) -> Result<Actual, String> {
    let Some((name, value)) = text.split_once('=') else {
        return Err(format!(
            "`--set {text}` needs the form NAME=VALUE, e.g. `crate.mass=1.5kg`"
        ));
    };
    let name = name.trim();
    let Some((owner, property)) = name.split_once('.') else {
        return Err(format!(
            "`{name}` is not a settable name: use OBJECT.mass, OBJECT.friction, left.m2, ..."
        ));
    };
    let side = match owner {
        "left" => Some(ArmSide::Left),
        "right" => Some(ArmSide::Right),
        _ => None,
    };
    if let Some(side) = side {
        let link = match property {
            "m1" => 1,
            "m2" => 2,
            "m3" => 3,
            _ => {
                return Err(format!(
                    "`{name}`: an arm has link masses `m1`, `m2` and `m3`, not `{property}`"
                ));
            }
        };
        return Ok(Actual::LinkMass {
            side,
            link,
            value: positive(value, name, &MASS)?,
        });
    }
    if owner == "links" && property == "mass_scale" {
        let value = plain(value, name, "factor")?;
        return Ok(Actual::LinkMassScale { value });
    }
    let hole = program.fixtures.iter().position(|f| {
        f.name == owner && matches!(f.shape, duet::program::FixtureShape::Hole { .. })
    });
    if let Some(fixture) = hole {
        return match property {
            "width" => Ok(Actual::HoleWidth {
                fixture,
                value: positive(value, name, &LENGTH)?,
            }),
            _ => Err(format!("`{name}`: of a hole, only its `width` can differ")),
        };
    }
    let Some(object) = program.objects.iter().position(|o| o.name == owner) else {
        let names: Vec<&str> = program.objects.iter().map(|o| o.name.as_str()).collect();
        return Err(format!(
            "`{owner}` is not an object of the script (its objects: {})",
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ));
    };
    match property {
        "mass" => Ok(Actual::ObjectMass {
            object,
            value: positive(value, name, &MASS)?,
        }),
        "friction" => Ok(Actual::ObjectFriction {
            object,
            value: plain(value, name, "friction coefficient")?,
        }),
        "width" => Ok(Actual::ObjectWidth {
            object,
            value: positive(value, name, &LENGTH)?,
        }),
        _ => Err(format!(
            "`{name}`: an object has `mass`, `friction` and `width`, not `{property}`"
        )),
    }
}

pub fn parse_all(texts: &[String], program: &Program) -> Result<Vec<Actual>, String> {
    texts.iter().map(|t| parse(t, program)).collect()
}
