//! Expressions: quantities with their units, points, names and strings, and
//! the binary operators ordered by precedence.

use pest::iterators::Pair;

use super::{Builder, Rule};
use crate::lang::ast::*;
use crate::lang::diag::{Diagnostic, Error};
use crate::lang::limits;
use crate::lang::units::Unit;
use crate::span::{Span, Spanned};

pub(super) fn unescape(text: &str) -> String {
    text.replace("\\\"", "\"").replace("\\\\", "\\")
}

impl Builder<'_> {
    pub(super) fn primary(&self, pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
        let span = self.span_of(&pair);
        let rule = pair.as_rule();
        let kind = match rule {
            Rule::quantity => {
                let (number, unit) = split_quantity(pair.as_str());
                let start = span.start as usize;
                let number_span = Span::new(start, start + number.len());
                let value: f64 = number
                    .parse()
                    .map_err(|_| Diagnostic::new(Error::NumberNotFinite, number_span))?;
                if !value.is_finite() {
                    return Err(Diagnostic::new(Error::NumberNotFinite, number_span));
                }
                let unit = match unit {
                    Some((at, symbol)) => {
                        let unit_span = Span::new(start + at, start + at + symbol.len());
                        let unit = Unit::from_symbol(symbol).ok_or_else(|| {
                            Diagnostic::new(
                                Error::UnknownUnit {
                                    word: symbol.to_string(),
                                    suggestion: None,
                                },
                                unit_span,
                            )
                        })?;
                        Some(Spanned::new(unit, unit_span))
                    }
                    None => None,
                };
                ExprKind::Number { value, unit }
            }
            Rule::group => {
                let mut inner = pair.into_inner().filter(|p| p.as_rule() == Rule::expr);
                let Some(first) = inner.next() else {
                    unreachable!("grammar: parentheses hold an expression")
                };
                match inner.next() {
                    Some(second) => ExprKind::Point(
                        Box::new(self.build_expr(first)?),
                        Box::new(self.build_expr(second)?),
                    ),
                    None => return self.build_expr(first).map(|e| Expr { span, ..e }),
                }
            }
            Rule::name => {
                let text = &self.original[span.range()];
                let start = span.start as usize;
                // Up to three words joined by points (the grammar's `name`).
                let mut parts = Vec::with_capacity(3);
                let mut at = start;
                for word in text.split('.') {
                    let word_span = Span::new(at, at + word.len());
                    parts.push(Ident {
                        name: self.name_at(word_span),
                        span: word_span,
                    });
                    at += word.len() + 1;
                }
                let mut parts = parts.into_iter();
                match (parts.next(), parts.next(), parts.next()) {
                    (Some(base), None, _) => ExprKind::Name(base),
                    (Some(base), Some(member), None) => ExprKind::Anchor { base, member },
                    (Some(base), Some(middle), Some(member)) => {
                        ExprKind::SettingPath(Box::new([base, middle, member]))
                    }
                    (None, ..) => unreachable!("grammar: a name has a word"),
                }
            }
            Rule::neg => {
                let Some(inner) = pair.into_inner().next() else {
                    unreachable!("grammar: a minus sign has an operand")
                };
                ExprKind::Neg(Box::new(self.primary(inner)?))
            }
            _ => unreachable!("grammar: not a primary: {rule:?}"),
        };
        Ok(Expr { kind, span })
    }
}

/// Splits the text of a `quantity` into its number and, if written, its
/// unit with the unit's offset (the grammar guarantees the shape).
pub(super) fn split_quantity(text: &str) -> (&str, Option<(usize, &str)>) {
    let b = text.as_bytes();
    let mut i = usize::from(b.first() == Some(&b'-'));
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    // An exponent: e, an optional sign, digits.
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let rest = &text[i..];
    let unit = rest.trim_start_matches([' ', '\t']);
    if unit.is_empty() {
        (&text[..i], None)
    } else {
        (&text[..i], Some((text.len() - unit.len(), unit)))
    }
}

impl Builder<'_> {
    /// Orders the flat list `primary (op primary)*` of an `expr` pair by
    /// precedence: `*` and `/` before `+` and `-`, each left to right. Nesting
    /// depth is bounded by `nesting::check_nesting`, which runs before pest.
    pub(super) fn build_expr(&self, pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
        fn join(op: BinOp, l: Expr, r: Expr) -> Expr {
            Expr {
                span: l.span.to(r.span),
                kind: ExprKind::Binary(op, Box::new(l), Box::new(r)),
            }
        }
        // Operators and operands alternate; evaluation recurses once per operator.
        let span = self.span_of(&pair);
        let mut parts = pair.into_inner();
        if parts.len() > 2 * limits::MAX_OPERATORS + 1 {
            let limit = limits::MAX_OPERATORS;
            return Err(Diagnostic::new(Error::ExpressionTooLong { limit }, span));
        }
        let Some(first) = parts.next() else {
            unreachable!("grammar: an expression has a first operand")
        };
        // `product` is the run of `*` and `/` being built; `sum` what comes
        // before it, with the `+` or `-` that joins them.
        let mut product = self.primary(first)?;
        let mut sum: Option<(Expr, BinOp)> = None;
        while let (Some(op), Some(operand)) = (parts.next(), parts.next()) {
            let rhs = self.primary(operand)?;
            let op = match op.as_str() {
                "+" => BinOp::Add,
                "-" => BinOp::Sub,
                "*" => BinOp::Mul,
                _ => BinOp::Div,
            };
            match op {
                BinOp::Mul | BinOp::Div => product = join(op, product, rhs),
                BinOp::Add | BinOp::Sub => {
                    let left = match sum.take() {
                        Some((l, lop)) => join(lop, l, product),
                        None => product,
                    };
                    sum = Some((left, op));
                    product = rhs;
                }
            }
        }
        Ok(match sum {
            Some((l, op)) => join(op, l, product),
            None => product,
        })
    }
}
