//! Evaluating expressions: names are looked up, units are converted to SI
//! and dimensions are checked. Every error is recorded and evaluation goes on
//! with a poisoned value, so one mistake is reported once, not again by every
//! expression that uses it.

use std::collections::HashMap;

use super::ast::{BinOp, Expr, ExprKind, Ident};
use super::diag::{Bound, Diagnostic, Error, NameKind, Role, Shape};
use super::geometry::{self, HOLE_POINTS, RECT_POINTS, Rect};
use super::suggest;
use super::units::{Dim, Unit};
use crate::program::{FixtureId, FixtureShape, ObjectId, Vec2};
use crate::span::Span;

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Scalar(f64, Dim),
    Point(Vec2),
    Object(ObjectId),
    Fixture(FixtureId),
    /// The value of something already reported as wrong.
    Poison,
}

impl Value {
    fn shape(&self) -> Option<Shape> {
        Some(match self {
            Value::Scalar(_, d) => Shape::Quantity(*d),
            Value::Point(_) => Shape::Point,
            Value::Object(_) => Shape::Object,
            Value::Fixture(_) => Shape::Fixture,
            Value::Poison => return None,
        })
    }
}

/// What a name is bound to.
#[derive(Debug, Clone, PartialEq)]
pub enum Binding {
    Value(Value),
    Object(ObjectId),
    Fixture(FixtureId),
    /// Declared further down the file and not evaluated yet.
    Pending,
    /// Declared by an item that did not parse or check.
    Broken,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub kind: NameKind,
    /// Where the name is declared.
    pub span: Span,
    pub binding: Binding,
}

/// The top-level names of a script: `let` values, objects and fixtures.
#[derive(Debug, Clone, Default)]
pub struct Names {
    entries: HashMap<String, Entry>,
}

impl Names {
    /// Declares a name; returns the earlier declaration if there is one.
    pub fn declare(&mut self, name: &str, kind: NameKind, span: Span) -> Result<(), Entry> {
        if let Some(e) = self.entries.get(name) {
            return Err(e.clone());
        }
        self.entries.insert(
            name.to_string(),
            Entry {
                kind,
                span,
                binding: Binding::Pending,
            },
        );
        Ok(())
    }

    pub fn bind(&mut self, name: &str, binding: Binding) {
        if let Some(e) = self.entries.get_mut(name) {
            e.binding = binding;
        }
    }

    pub fn get(&self, name: &str) -> Option<&Entry> {
        self.entries.get(name)
    }

    /// The closest declared name of one of `kinds`, for "did you mean".
    pub fn suggest(&self, name: &str, kinds: &[NameKind]) -> Option<String> {
        let candidates = self
            .entries
            .iter()
            .filter(|(_, e)| kinds.contains(&e.kind))
            .map(|(n, _)| n.as_str());
        suggest::closest(name, candidates).map(str::to_string)
    }
}

/// The state expressions are evaluated in: the names, and where objects are
/// now (anchors such as `crate.left` follow the object).
pub struct Eval<'a> {
    pub names: &'a Names,
    pub rects: &'a [Option<Rect>],
    pub fixtures: &'a [Option<FixtureShape>],
    pub diagnostics: &'a mut Vec<Diagnostic>,
}

impl Eval<'_> {
    fn report(&mut self, error: Error, span: Span) {
        self.diagnostics.push(Diagnostic::new(error, span));
    }

    /// `name` is used before the line that defines it, at `defined`.
    fn defined_later(&mut self, name: &Ident, defined: Span) {
        let error = Error::DefinedLater {
            name: name.name.clone(),
        };
        let d = Diagnostic::new(error, name.span).with_related(defined, Role::DefinedHere);
        self.diagnostics.push(d);
    }

    pub fn value(&mut self, e: &Expr) -> Value {
        let v = self.value_inner(e);
        let finite = match &v {
            Value::Scalar(x, _) => x.is_finite(),
            Value::Point(p) => p.x.is_finite() && p.y.is_finite(),
            _ => true,
        };
        if finite {
            v
        } else {
            self.report(
                Error::ValueNotFinite {
                    context: "this expression",
                },
                e.span,
            );
            Value::Poison
        }
    }

    fn value_inner(&mut self, e: &Expr) -> Value {
        match &e.kind {
            ExprKind::Number { value, unit } => match unit {
                Some(u) => Value::Scalar(value * u.node.to_si(), u.node.dim()),
                None => Value::Scalar(*value, Dim::PLAIN),
            },
            ExprKind::Point(xe, ye) => {
                // Every point of a script lies in the scene.
                let r = super::limits::SCENE_EXTENT;
                let inside = Bound::Between(-r, r);
                // A point is written in metres: `(0.3, -0.6)` wants `0.3 m`.
                let x = self.bounded_in(xe, Dim::LENGTH, inside, "m", "the x of a point");
                let y = self.bounded_in(ye, Dim::LENGTH, inside, "m", "the y of a point");
                match (x, y) {
                    (Some(x), Some(y)) => Value::Point(Vec2::new(x, y)),
                    _ => Value::Poison,
                }
            }
            ExprKind::Name(ident) => match self.names.get(&ident.name) {
                Some(entry) => match &entry.binding {
                    Binding::Value(v) => v.clone(),
                    Binding::Object(id) => Value::Object(*id),
                    Binding::Fixture(id) => Value::Fixture(*id),
                    Binding::Broken => Value::Poison,
                    Binding::Pending => {
                        self.defined_later(ident, entry.span);
                        Value::Poison
                    }
                },
                None if super::suggest::is_number_word(&ident.name) => {
                    let word = ident.name.clone();
                    self.report(Error::NumberWord { word }, ident.span);
                    Value::Poison
                }
                None => {
                    let suggestion = self.names.suggest(
                        &ident.name,
                        &[NameKind::Value, NameKind::Object, NameKind::Fixture],
                    );
                    self.report(
                        Error::UnknownName {
                            name: ident.name.clone(),
                            expected: NameKind::Value,
                            suggestion,
                        },
                        ident.span,
                    );
                    Value::Poison
                }
            },
            ExprKind::Anchor { base, member } => self.anchor(base, member),
            ExprKind::SettingPath(parts) => {
                let [base, middle, member] = &**parts;
                let name = format!("{}.{}.{}", base.name, middle.name, member.name);
                self.report(Error::SettingAsValue { name }, e.span);
                Value::Poison
            }
            ExprKind::Neg(inner) => match self.value(inner) {
                Value::Scalar(v, d) => Value::Scalar(-v, d),
                Value::Point(p) => Value::Point(-p),
                Value::Poison => Value::Poison,
                other => {
                    let shape = other.shape().unwrap_or(Shape::Word);
                    self.report(Error::Negate { shape }, e.span);
                    Value::Poison
                }
            },
            ExprKind::Binary(op, l, r) => {
                let (l, r) = (self.value(l), self.value(r));
                self.binary(*op, l, r, e.span)
            }
        }
    }

    fn anchor(&mut self, base: &super::ast::Ident, member: &super::ast::Ident) -> Value {
        let Some(entry) = self.names.get(&base.name) else {
            let suggestion = self
                .names
                .suggest(&base.name, &[NameKind::Object, NameKind::Fixture]);
            self.report(
                Error::UnknownName {
                    name: base.name.clone(),
                    expected: NameKind::Object,
                    suggestion,
                },
                base.span,
            );
            return Value::Poison;
        };
        let (point, valid) = match &entry.binding {
            Binding::Object(id) => match self.rects.get(*id).copied().flatten() {
                Some(rect) => (geometry::rect_point(&rect, &member.name), RECT_POINTS),
                None => return Value::Poison,
            },
            Binding::Fixture(id) => match self.fixtures.get(*id).copied().flatten() {
                Some(shape) => {
                    let valid = match shape {
                        FixtureShape::Box { .. } => RECT_POINTS,
                        FixtureShape::Hole { .. } => HOLE_POINTS,
                    };
                    (geometry::fixture_point(&shape, &member.name), valid)
                }
                None => return Value::Poison,
            },
            Binding::Broken => return Value::Poison,
            Binding::Pending => {
                self.defined_later(base, entry.span);
                return Value::Poison;
            }
            Binding::Value(_) => {
                self.report(
                    Error::WrongKind {
                        name: base.name.clone(),
                        found: NameKind::Value,
                        expected: NameKind::Object,
                    },
                    base.span,
                );
                return Value::Poison;
            }
        };
        match point {
            Some(p) => Value::Point(p),
            None => {
                let suggestion =
                    suggest::closest(&member.name, valid.iter().copied()).map(str::to_string);
                self.report(
                    Error::UnknownMember {
                        base: base.name.clone(),
                        member: member.name.clone(),
                        valid,
                        suggestion,
                    },
                    member.span,
                );
                Value::Poison
            }
        }
    }

    fn binary(&mut self, op: BinOp, l: Value, r: Value, span: Span) -> Value {
        use Value::*;
        let plain = |d: Dim| d == Dim::PLAIN;
        match (op, &l, &r) {
            (_, Poison, _) | (_, _, Poison) => Poison,
            (BinOp::Add, Scalar(a, da), Scalar(b, db)) if da == db => Scalar(a + b, *da),
            (BinOp::Sub, Scalar(a, da), Scalar(b, db)) if da == db => Scalar(a - b, *da),
            (BinOp::Add, Point(a), Point(b)) => Point(a + b),
            (BinOp::Sub, Point(a), Point(b)) => Point(a - b),
            (BinOp::Mul | BinOp::Div, Scalar(a, da), Scalar(b, db)) => {
                let (v, d) = match op {
                    BinOp::Mul => (a * b, da.checked_mul(*db)),
                    _ => (a / b, da.checked_div(*db)),
                };
                match d {
                    Some(d) => Scalar(v, d),
                    None => {
                        self.report(Error::DimensionTooLarge, span);
                        Poison
                    }
                }
            }
            (BinOp::Mul, Scalar(a, d), Point(p)) | (BinOp::Mul, Point(p), Scalar(a, d))
                if plain(*d) =>
            {
                Point(p * *a)
            }
            (BinOp::Div, Point(p), Scalar(a, d)) if plain(*d) => Point(p / *a),
            _ => {
                let (Some(left), Some(right)) = (l.shape(), r.shape()) else {
                    return Poison;
                };
                self.report(
                    Error::Operands {
                        op: op.symbol(),
                        left,
                        right,
                    },
                    span,
                );
                Poison
            }
        }
    }

    /// A quantity of dimension `dim`, in SI; reports a mismatch otherwise.
    pub fn quantity(&mut self, e: &Expr, dim: Dim, context: &'static str) -> Option<f64> {
        self.quantity_in(e, dim, None, dim.suggested_unit(), context)
    }

    /// A quantity of dimension `dim`, in SI, that the caller checks against
    /// `bound`: a mismatch's help proposes the number as written, in `unit`,
    /// only where that keeps the bound.
    fn quantity_in(
        &mut self,
        e: &Expr,
        dim: Dim,
        bound: Option<Bound>,
        unit: &'static str,
        context: &'static str,
    ) -> Option<f64> {
        match self.value(e) {
            Value::Scalar(v, d) if d == dim => Some(v),
            Value::Poison => None,
            other => {
                let found = other.shape().unwrap_or(Shape::Word);
                let to_si = Unit::from_symbol(unit).map_or(1.0, Unit::to_si);
                let written = match (&e.kind, found) {
                    (ExprKind::Number { value, .. }, Shape::Quantity(_)) => Some(*value),
                    _ => None,
                }
                .filter(|v| bound.is_none_or(|b| b.admits(v * to_si)));
                self.report(
                    Error::Mismatch {
                        context,
                        expected: Shape::Quantity(dim),
                        found,
                        written,
                        unit,
                        bound,
                    },
                    e.span,
                );
                None
            }
        }
    }

    /// A quantity that must also satisfy `bound`.
    pub fn bounded(
        &mut self,
        e: &Expr,
        dim: Dim,
        bound: Bound,
        context: &'static str,
    ) -> Option<f64> {
        self.bounded_in(e, dim, bound, dim.suggested_unit(), context)
    }

    /// Like [`Eval::bounded`], with the unit a mismatch's help writes.
    fn bounded_in(
        &mut self,
        e: &Expr,
        dim: Dim,
        bound: Bound,
        unit: &'static str,
        context: &'static str,
    ) -> Option<f64> {
        let v = self.quantity_in(e, dim, Some(bound), unit, context)?;
        check_bound(v, dim, bound, context, e.span, self.diagnostics)
    }

    pub fn point(&mut self, e: &Expr, context: &'static str) -> Option<Vec2> {
        match self.value(e) {
            Value::Point(p) => Some(p),
            Value::Poison => None,
            other => {
                let found = other.shape().unwrap_or(Shape::Word);
                self.report(
                    Error::Mismatch {
                        context,
                        expected: Shape::Point,
                        found,
                        written: None,
                        unit: "",
                        bound: None,
                    },
                    e.span,
                );
                None
            }
        }
    }
}

/// Records an out-of-range error and returns `None` if `v` breaks `bound`.
pub fn check_bound(
    v: f64,
    dim: Dim,
    bound: Bound,
    context: &'static str,
    span: Span,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<f64> {
    if bound.admits(v) {
        Some(v)
    } else {
        diagnostics.push(Diagnostic::new(
            Error::OutOfRange {
                context,
                value: v,
                dim,
                bound,
            },
            span,
        ));
        None
    }
}
