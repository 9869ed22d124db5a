//! What a hover shows: a number's value in SI with its unit and dimension;
//! a name's kind, declaration and resolved value; a settings key's meaning
//! and default; a step's phases with their times, peak torques and margins,
//! squeeze, interaction bounds and feasibility, from the plan of the very
//! version hovered.

use std::fmt::Write as _;

use super::analysis::{Analysis, Resolved};
use super::index::{StepInfo, Token};
use super::planner::{PhaseSummary, PlanState, PlanSummary};
use crate::lang::consteval::Value;
use crate::lang::diag::NameKind;
use crate::lang::settings::{self, SpecKind};
use crate::lang::units::{Dim, Unit};
use crate::lang::wording::{quantity, round};
use crate::plan::closest_to_limit;
use crate::program::{FixtureShape, Vec2};
use crate::robot::{ArmSide, Links};
use crate::span::Span;

/// The hover at byte `offset`: its text (Markdown) and the span it is about.
pub fn hover(a: &Analysis, plan: &PlanState, offset: usize) -> Option<(String, Span)> {
    let token = a.index.at(offset);
    if let Some(o) = token {
        let text = match &o.token {
            Token::Number { value, unit } => Some(number(*value, *unit)),
            Token::Unit(_) => {
                // The number the unit belongs to.
                let number =
                    a.index.tokens.iter().find(|n| {
                        matches!(n.token, Token::Number { .. }) && n.span.end == o.span.end
                    });
                return number.and_then(|n| match n.token {
                    Token::Number { value, unit } => Some((self::number(value, unit), n.span)),
                    _ => None,
                });
            }
            Token::Name { name, .. } => name_hover(a, name, &o.token),
            Token::Member { base, member } => Some(member_hover(a, base, member)),
            Token::SettingKey {
                block,
                block_name,
                key,
            } => setting(*block, block_name, key),
            Token::Keyword => None,
            Token::Choice | Token::BlockName | Token::PathArg => None,
        };
        if let Some(text) = text {
            return Some((text, o.span));
        }
    }
    // A step's keywords (its own and its clauses'), or a place on its line
    // that is no other token.
    let step = a.index.step_at(offset)?;
    if token.is_some_and(|o| o.token != Token::Keyword) {
        return None;
    }
    Some((step_hover(a, plan, step), step.keyword))
}

/// `12 cm`: 0.12 m, a length.
fn number(value: f64, unit: Option<Unit>) -> String {
    match unit {
        Some(u) => {
            let dim = u.dim();
            let si = value * u.to_si();
            format!(
                "**{} {}** = {} {} — {} (SI: {})",
                round(value, 6),
                u.symbol(),
                round(si, 6),
                si_unit(dim),
                dim.describe(),
                si_unit(dim),
            )
        }
        None => format!("**{}** — a plain number, no unit", round(value, 6)),
    }
}

/// The SI unit of a dimension, by its name where it has one.
fn si_unit(dim: Dim) -> String {
    let named = [
        (Dim::LENGTH, "m"),
        (Dim::MASS, "kg"),
        (Dim::TIME, "s"),
        (Dim::ANGLE, "rad"),
        (Dim::FORCE, "N"),
        (Dim::FREQUENCY, "Hz"),
        (Dim::STIFFNESS, "N/m"),
        (Dim::SPEED, "m/s"),
        (Dim::ANGULAR_SPEED, "rad/s"),
        (Dim::PLAIN, "no unit"),
    ];
    named
        .iter()
        .find(|(d, _)| *d == dim)
        .map_or_else(|| dim.to_string(), |(_, s)| s.to_string())
}

fn point(p: Vec2) -> String {
    format!("({} m, {} m)", round(p.x, 4), round(p.y, 4))
}

fn kind_word(kind: NameKind) -> &'static str {
    match kind {
        NameKind::Value => "value",
        NameKind::Object => "object",
        NameKind::Fixture => "fixture",
        NameKind::Task => "task",
        NameKind::Controller => "controller",
        NameKind::Sensor => "sensor",
    }
}

fn name_hover(a: &Analysis, name: &str, token: &Token) -> Option<String> {
    let decl = a.index.declaration_of(token)?;
    let (line, column) = a.lines.line_column(&a.text, decl.span.start as usize);
    let mut out = format!(
        "**{} `{}`** — defined on line {line}, column {column}",
        kind_word(decl.kind),
        name,
    );
    let value = match decl.kind {
        NameKind::Task => {
            let steps = a
                .index
                .steps
                .iter()
                .filter(|s| decl.item.start <= s.span.start && s.span.end <= decl.item.end)
                .count();
            Some(format!("{steps} step{}", if steps == 1 { "" } else { "s" }))
        }
        _ => resolved(a.scene.resolved(name)),
    };
    match value {
        Some(v) => {
            let _ = write!(out, "\n\n{v}");
        }
        None => out.push_str("\n\n(no value: its declaration has errors)"),
    }
    Some(out)
}

fn resolved(r: Resolved<'_>) -> Option<String> {
    Some(match r {
        Resolved::Value(Value::Scalar(v, d)) => format!(
            "= {} ({} {}, {})",
            quantity(*v, *d),
            round(*v, 6),
            si_unit(*d),
            d.describe()
        ),
        Resolved::Value(Value::Point(p)) => format!("= the point {}", point(*p)),
        Resolved::Value(_) | Resolved::Unknown => return None,
        Resolved::Object(o) => {
            let mut s = format!(
                "{} × {}, {}, at {}",
                quantity(o.width, Dim::LENGTH),
                quantity(o.height, Dim::LENGTH),
                quantity(o.mass, Dim::MASS),
                point(o.pose.position)
            );
            if let Some(f) = o.friction {
                let _ = write!(s, ", friction {}", round(f, 4));
            }
            s
        }
        Resolved::Fixture(f) => match f.shape {
            FixtureShape::Box { min, max } => {
                format!("a box from {} to {}", point(min), point(max))
            }
            FixtureShape::Hole {
                top_center,
                width,
                depth,
            } => format!(
                "a hole at {}, {} wide and {} deep",
                point(top_center),
                quantity(width, Dim::LENGTH),
                quantity(depth, Dim::LENGTH)
            ),
        },
    })
}

fn member_hover(a: &Analysis, base: &str, member: &str) -> String {
    let (value, valid) = a.scene.member(base, member);
    match value {
        Some(p) => format!(
            "**`{base}.{member}`** — the point {} (where the script starts)",
            point(p)
        ),
        None if valid.is_empty() => format!("**`{base}.{member}`**"),
        None => format!(
            "**`{base}.{member}`** — the points of `{base}` are {}",
            valid
                .iter()
                .map(|v| format!("`{v}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A settings key: its meaning, dimension, rule and default, from
/// `lang::settings`' table.
fn setting(block: crate::lang::ast::BlockKind, block_name: &str, key: &str) -> Option<String> {
    let spec = settings::block(block, block_name)?;
    let row = spec.settings.iter().find(|r| r.key == key)?;
    let label = match block {
        crate::lang::ast::BlockKind::Sim => "sim".to_string(),
        crate::lang::ast::BlockKind::Controller => format!("controller {block_name}"),
        crate::lang::ast::BlockKind::Sensor => format!("sensor {block_name}"),
    };
    let detail = match row.kind {
        SpecKind::Quantity {
            dim,
            bound,
            default,
            ..
        } => {
            let rule = match bound {
                crate::lang::diag::Bound::Positive => "> 0".to_string(),
                crate::lang::diag::Bound::NonNegative => "≥ 0".to_string(),
                crate::lang::diag::Bound::Fraction => "in (0, 1]".to_string(),
                crate::lang::diag::Bound::Any => "any finite number".to_string(),
                crate::lang::diag::Bound::Between(lo, hi) => {
                    format!("between {} and {}", round(lo, 6), round(hi, 6))
                }
            };
            format!(
                "{}, {rule}; default {}",
                dim.describe(),
                quantity(default, dim)
            )
        }
        SpecKind::Choice {
            choices, default, ..
        } => format!(
            "one of {}; default `{default}`",
            choices
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Some(format!(
        "**`{key}`** of `{label}` — {}\n\n{detail}",
        row.meaning
    ))
}

fn step_hover(a: &Analysis, plan: &PlanState, step: &StepInfo) -> String {
    let head = format!("**`{}`**", step.word);
    match plan {
        PlanState::NotPlanned => {
            let why = if a.program.is_none() {
                "the script has errors"
            } else {
                "the script was not planned"
            };
            format!("{head} — not planned: {why}")
        }
        PlanState::Planning => format!("{head} — being planned…"),
        PlanState::Done(summary) => planned_step(&head, summary, step),
    }
}

fn planned_step(head: &str, summary: &PlanSummary, step: &StepInfo) -> String {
    let phases: Vec<&PhaseSummary> = summary
        .phases
        .iter()
        .filter(|p| p.span == step.span)
        .collect();
    let mut out = match phases.len() {
        0 => format!("{head} — plans to no phase"),
        1 => format!("{head} — plans to 1 phase"),
        n => format!("{head} — plans to {n} phases"),
    };
    let _ = write!(out, " of a {} s plan", round(summary.duration, 3));
    for p in &phases {
        let chain = match p.chain {
            crate::plan::Chain::Open => "",
            crate::plan::Chain::Closed => ", closed chain",
        };
        let _ = write!(
            out,
            "\n\n`{}` {} s → {} s, {}{chain}",
            p.kind.name(),
            round(p.start, 3),
            round(p.end, 3),
            arms(p.arms)
        );
        if summary.measured {
            phase_figures(&mut out, p);
        }
    }
    let mut issues: Vec<&str> = Vec::new();
    for (_, code) in summary.issues.iter().filter(|(s, _)| *s == step.span) {
        if !issues.contains(code) {
            issues.push(code);
        }
    }
    if issues.is_empty() {
        out.push_str("\n\nfeasible");
    } else {
        let _ = write!(out, "\n\nnot feasible: {}", issues.join(", "));
    }
    out
}

fn arms(arms: [bool; 2]) -> &'static str {
    match arms {
        [true, true] => "both arms",
        [true, false] => "left arm",
        [false, true] => "right arm",
        [false, false] => "no arm",
    }
}

fn phase_figures(out: &mut String, p: &PhaseSummary) {
    let mut torques = Vec::new();
    for side in ArmSide::BOTH {
        if !p.arms[side] {
            continue;
        }
        let peaks = p.peak_torque.arm(side);
        let (j, ratio) = closest_to_limit(peaks, p.torque_limit.arm(side));
        torques.push(format!(
            "{side} {} N·m at joint {j} (margin {} %)",
            round(peaks[j], 2),
            round(100.0 * (1.0 - ratio), 0)
        ));
    }
    if !torques.is_empty() {
        let _ = write!(out, "\n- peak torque: {}", torques.join("; "));
    }
    let (lo, hi) = p.squeeze;
    if lo == hi {
        let _ = write!(out, "\n- squeeze: {} N", round(lo, 2));
    } else {
        let _ = write!(out, "\n- squeeze: {} N → {} N", round(lo, 2), round(hi, 2));
    }
    let links = |v: &Links<f64>, side: ArmSide| {
        let [a, b, c] = v.arm(side).map(|x| round(x, 1));
        format!("{a}, {b}, {c}")
    };
    let (left, right) = (ArmSide::Left, ArmSide::Right);
    let _ = write!(
        out,
        "\n- interaction bound Δ (rad/s²): left {}; right {} (Δu: left {}; right {})",
        links(&p.delta, left),
        links(&p.delta, right),
        links(&p.unmeasured, left),
        links(&p.unmeasured, right)
    );
}
