//! Reading a robot file: TOML into span-carrying raw types, then every number
//! validated into a [`Robot`], with diagnostics that point into the file.
//!
//! Problems are collected, not stopped at, so one run reports every bad value.

use std::sync::Arc;

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceSpan};
use nalgebra::Vector2;
use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use nalgebra::Vector3;

use super::{
    Arm, ArmSide, ContactParams, DEFAULT_HOME, HomeCheck, JointLimits, Link, Robot,
    STANDARD_GRAVITY,
};
use crate::span::LineIndex;

/// Why a robot file could not be used.
#[derive(Debug, Error, Diagnostic)]
pub enum RobotFileError {
    #[error("cannot read robot file {path}")]
    #[diagnostic(
        code(duet::robot::io),
        help(
            "a script's `robot` path is relative to the script's folder; docs/robot.md describes the file"
        )
    )]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("robot file {name}, line {line}, column {column}: {message}")]
    #[diagnostic(
        code(duet::robot::syntax),
        help("docs/robot.md lists every field of a robot file")
    )]
    Syntax {
        name: String,
        line: usize,
        column: usize,
        message: String,
        #[source_code]
        src: Arc<NamedSource<String>>,
        #[label("{message}")]
        span: Option<SourceSpan>,
    },
    #[error("robot file {name} has {} invalid value{}", problems.len(), if problems.len() == 1 { "" } else { "s" })]
    #[diagnostic(
        code(duet::robot::invalid),
        help(
            "lengths, masses, inertias and torque limits must be positive finite numbers; see docs/robot.md"
        )
    )]
    Invalid {
        name: String,
        problems: Vec<RobotProblem>,
        #[source_code]
        src: Arc<NamedSource<String>>,
        #[label(collection)]
        labels: Vec<LabeledSpan>,
    },
}

/// One invalid value: where it is in the file and what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotProblem {
    /// Byte range in the file.
    pub span: std::ops::Range<usize>,
    /// 1-based line and column (in characters) of the start of the span.
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl RobotFileError {
    /// The invalid values, in file order (empty for I/O and syntax errors).
    pub fn problems(&self) -> &[RobotProblem] {
        match self {
            RobotFileError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    gravity: Option<Spanned<f64>>,
    #[serde(default)]
    contact: RawContact,
    left: RawArm,
    right: RawArm,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawContact {
    pad_radius: Option<Spanned<f64>>,
    tip_stiffness: Option<Spanned<f64>>,
    tip_damping: Option<Spanned<f64>>,
    grip_friction: Option<Spanned<f64>>,
    surface_stiffness: Option<Spanned<f64>>,
    surface_damping: Option<Spanned<f64>>,
    surface_friction: Option<Spanned<f64>>,
    slip_velocity: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArm {
    // Vectors, not arrays: serde's arrays ignore extra elements.
    base: Spanned<Vec<Spanned<f64>>>,
    links: Spanned<Vec<RawLink>>,
    home: Option<Spanned<Vec<Spanned<f64>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    length: Spanned<f64>,
    com: Spanned<f64>,
    mass: Spanned<f64>,
    inertia: Spanned<f64>,
    torque_limit: Spanned<f64>,
    friction: Option<Spanned<f64>>,
    limits: Option<Spanned<Vec<Spanned<f64>>>>,
}

/// What a number must be.
#[derive(Clone, Copy)]
enum Rule {
    Finite,
    Positive,
    NonNegative,
}

struct Checker<'s> {
    source: &'s str,
    lines: LineIndex,
    home: HomeCheck,
    problems: Vec<RobotProblem>,
}

impl Checker<'_> {
    fn problem(&mut self, span: std::ops::Range<usize>, message: String) {
        let (line, column) = self.lines.line_col(self.source, span.start);
        self.problems.push(RobotProblem {
            span,
            line,
            column,
            message,
        });
    }

    fn number(&mut self, value: &Spanned<f64>, what: &str, rule: Rule) -> f64 {
        let v = *value.get_ref();
        let bad = if !v.is_finite() {
            Some("must be a finite number")
        } else {
            match rule {
                Rule::Finite => None,
                Rule::Positive if v <= 0.0 => Some("must be positive"),
                Rule::NonNegative if v < 0.0 => Some("must not be negative"),
                _ => None,
            }
        };
        if let Some(why) = bad {
            self.problem(value.span(), format!("{what} {why}, found {v}"));
        }
        v
    }

    /// The two numbers of a `[a, b]` field, or a problem.
    fn pair<'v>(
        &mut self,
        value: &'v Spanned<Vec<Spanned<f64>>>,
        what: &str,
        shape: &str,
    ) -> Option<&'v [Spanned<f64>; 2]> {
        let items = value.get_ref();
        let pair = <&[Spanned<f64>; 2]>::try_from(items.as_slice()).ok();
        if pair.is_none() {
            self.problem(
                value.span(),
                format!("{what} must be two numbers {shape}, found {}", items.len()),
            );
        }
        pair
    }

    fn optional(
        &mut self,
        value: &Option<Spanned<f64>>,
        what: &str,
        rule: Rule,
        default: f64,
    ) -> f64 {
        match value {
            Some(v) => self.number(v, what, rule),
            None => default,
        }
    }

    fn contact(&mut self, raw: &RawContact) -> ContactParams {
        let d = ContactParams::default();
        use Rule::{NonNegative, Positive};
        ContactParams {
            pad_radius: self.optional(&raw.pad_radius, "pad_radius", Positive, d.pad_radius),
            tip_stiffness: self.optional(
                &raw.tip_stiffness,
                "tip_stiffness",
                Positive,
                d.tip_stiffness,
            ),
            tip_damping: self.optional(&raw.tip_damping, "tip_damping", NonNegative, d.tip_damping),
            grip_friction: self.optional(
                &raw.grip_friction,
                "grip_friction",
                NonNegative,
                d.grip_friction,
            ),
            surface_stiffness: self.optional(
                &raw.surface_stiffness,
                "surface_stiffness",
                Positive,
                d.surface_stiffness,
            ),
            surface_damping: self.optional(
                &raw.surface_damping,
                "surface_damping",
                NonNegative,
                d.surface_damping,
            ),
            surface_friction: self.optional(
                &raw.surface_friction,
                "surface_friction",
                NonNegative,
                d.surface_friction,
            ),
            slip_velocity: self.optional(
                &raw.slip_velocity,
                "slip_velocity",
                Positive,
                d.slip_velocity,
            ),
        }
    }

    fn arm(&mut self, raw: &RawArm, side: ArmSide, gravity: f64) -> Arm {
        let problems = self.problems.len();
        let base = match self.pair(&raw.base, "base", "[x, y]") {
            Some([x, y]) => Vector2::new(
                self.number(x, "base x", Rule::Finite),
                self.number(y, "base y", Rule::Finite),
            ),
            None => Vector2::zeros(),
        };
        let placeholder = Link {
            length: 1.0,
            com: 0.5,
            mass: 1.0,
            inertia: 1.0,
            torque_limit: 1.0,
            friction: 0.0,
            limits: None,
        };
        let mut links = [placeholder; 3];
        let raw_links = raw.links.get_ref();
        if raw_links.len() != 3 {
            self.problem(
                raw.links.span(),
                format!(
                    "the {side} arm must have exactly 3 links, found {}",
                    raw_links.len()
                ),
            );
        }
        for (link, raw_link) in links.iter_mut().zip(raw_links) {
            *link = self.link(raw_link);
        }
        let mut arm = Arm {
            base,
            links,
            home: Vector3::from(DEFAULT_HOME[side]),
        };
        if let Some(raw_home) = &raw.home {
            let items = raw_home.get_ref();
            if items.len() == 3 {
                for (i, what) in ["home x", "home y", "home phi"].iter().enumerate() {
                    arm.home[i] = self.number(&items[i], what, Rule::Finite);
                }
            } else {
                self.problem(
                    raw_home.span(),
                    format!(
                        "home must be three numbers [x, y, phi], found {}",
                        items.len()
                    ),
                );
            }
        }
        // The arm must be able to start where it is put.
        if self.problems.len() == problems
            && let Err(e) = (self.home)(&arm, side, gravity)
        {
            let span = raw.home.as_ref().map_or(raw.base.span(), |h| h.span());
            self.problem(
                span,
                format!("the {side} arm cannot reach its home pose: {e}"),
            );
        }
        arm
    }

    fn link(&mut self, raw: &RawLink) -> Link {
        use Rule::{NonNegative, Positive};
        let length = self.number(&raw.length, "length", Positive);
        let com = self.number(&raw.com, "com", NonNegative);
        if com.is_finite() && length.is_finite() && length > 0.0 && com > length {
            self.problem(
                raw.com.span(),
                format!("com must lie on the link (at most its length {length}), found {com}"),
            );
        }
        let limits = raw.limits.as_ref().and_then(|spanned| {
            let [lo, hi] = self.pair(spanned, "limits", "[min, max]")?;
            let min = self.number(lo, "lower joint limit", Rule::Finite);
            let max = self.number(hi, "upper joint limit", Rule::Finite);
            if min.is_finite() && max.is_finite() && min >= max {
                self.problem(
                    spanned.span(),
                    format!("joint limits must be [min, max] with min < max, found [{min}, {max}]"),
                );
            }
            Some(JointLimits { min, max })
        });
        Link {
            length,
            com,
            mass: self.number(&raw.mass, "mass", Positive),
            inertia: self.number(&raw.inertia, "inertia", Positive),
            torque_limit: self.number(&raw.torque_limit, "torque_limit", Positive),
            friction: self.optional(&raw.friction, "friction", NonNegative, 0.0),
            limits,
        }
    }
}

pub(super) fn parse(source: &str, name: &str, home: HomeCheck) -> Result<Robot, RobotFileError> {
    let named = || Arc::new(NamedSource::new(name, source.to_string()).with_language("TOML"));
    let raw: RawRobot = toml::from_str(source).map_err(|e| {
        let span = e.span();
        let offset = span.as_ref().map_or(0, |s| s.start);
        let (line, column) = LineIndex::new(source).line_col(source, offset);
        RobotFileError::Syntax {
            name: name.to_string(),
            line,
            column,
            // serde names Rust types; a robot file speaks of numbers.
            message: e
                .message()
                .trim()
                .replace("expected f64", "expected a number"),
            src: named(),
            span: span.map(|s| SourceSpan::from(s.start..s.end)),
        }
    })?;

    let mut checker = Checker {
        source,
        lines: LineIndex::new(source),
        home,
        problems: Vec::new(),
    };
    let gravity = checker.optional(&raw.gravity, "gravity", Rule::NonNegative, STANDARD_GRAVITY);
    let contact = checker.contact(&raw.contact);
    let left = checker.arm(&raw.left, ArmSide::Left, gravity);
    let right = checker.arm(&raw.right, ArmSide::Right, gravity);

    if checker.problems.is_empty() {
        return Ok(Robot {
            gravity,
            contact,
            left,
            right,
        });
    }
    let mut problems = checker.problems;
    problems.sort_by_key(|p| p.span.start);
    let labels = problems
        .iter()
        .map(|p| LabeledSpan::new_with_span(Some(p.message.clone()), p.span.clone()))
        .collect();
    Err(RobotFileError::Invalid {
        name: name.to_string(),
        problems,
        src: named(),
        labels,
    })
}
