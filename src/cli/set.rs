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

fn mass(value: &str, name: &str) -> Result<f64, String> {
    let Some((v, unit)) = number(value) else {
        return Err(format!(
            "`{name}` needs a mass such as `1.5kg`, not `{value}`"
        ));
    };
    let kg = match unit {
        "kg" => v,
        "g" => v / 1000.0,
        "" => return Err(format!("`{name}={value}` needs a unit: write `{value}kg`")),
        other => {
            return Err(format!(
                "`{name}` is a mass, but `{other}` is not a unit of mass (use kg or g)"
            ));
        }
    };
    if kg.is_finite() && kg > 0.0 {
        Ok(kg)
    } else {
        Err(format!("`{name}` must be a positive mass, not `{value}`"))
    }
}

fn length(value: &str, name: &str) -> Result<f64, String> {
    let Some((v, unit)) = number(value) else {
        return Err(format!(
            "`{name}` needs a length such as `5.1cm`, not `{value}`"
        ));
    };
    let m = match unit {
        "m" => v,
        "cm" => v / 100.0,
        "mm" => v / 1000.0,
        "" => return Err(format!("`{name}={value}` needs a unit: write `{value}cm`")),
        other => {
            return Err(format!(
                "`{name}` is a length, but `{other}` is not a unit of length (use m, cm or mm)"
            ));
        }
    };
    if m.is_finite() && m > 0.0 {
        Ok(m)
    } else {
        Err(format!("`{name}` must be a positive length, not `{value}`"))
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
            value: mass(value, name)?,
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
                value: length(value, name)?,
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
            value: mass(value, name)?,
        }),
        "friction" => Ok(Actual::ObjectFriction {
            object,
            value: plain(value, name, "friction coefficient")?,
        }),
        "width" => Ok(Actual::ObjectWidth {
            object,
            value: length(value, name)?,
        }),
        _ => Err(format!(
            "`{name}`: an object has `mass`, `friction` and `width`, not `{property}`"
        )),
    }
}

pub fn parse_all(texts: &[String], program: &Program) -> Result<Vec<Actual>, String> {
    texts.iter().map(|t| parse(t, program)).collect()
}
