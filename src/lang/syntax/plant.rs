//! The real plant's syntax: the time of a value (`at 3 s`, `@3s`) and the
//! ranges of an `uncertainty` block.

use pest::iterators::Pair;

use super::{Builder, Rule};
use crate::lang::ast::{AtTime, Expr, RangeDecl};

impl Builder<'_> {
    /// `at T` or `@T`.
    pub(super) fn at_time(&mut self, pair: Pair<'_, Rule>) -> Option<AtTime> {
        let mut inner = pair.into_inner();
        let keyword = self.leaf_span(&inner.next()?);
        let time = self.expr(inner.next()?)?;
        Some(AtTime { keyword, time })
    }

    /// `NAME [at] LO to HI [at T]` of an `uncertainty` block.
    pub(super) fn range_line(&mut self, pair: Pair<'_, Rule>) -> Option<RangeDecl> {
        let span = self.span_of(&pair);
        let mut inner = pair.into_inner().peekable();
        let name = self.build_expr_or_report(inner.next()?)?;
        let at = match inner.peek().map(Pair::as_rule) {
            Some(Rule::at_word) => Some(self.leaf_span(&inner.next()?)),
            _ => None,
        };
        let lo = self.expr(inner.next()?)?;
        let to = self.leaf_span(&inner.next()?);
        let hi = self.expr(inner.next()?)?;
        let then_at = match inner.next() {
            Some(p) => Some(self.at_time(p)?),
            None => None,
        };
        Some(RangeDecl {
            name,
            at,
            lo,
            to,
            hi,
            then_at,
            span,
        })
    }

    /// A primary (a name) built alone; reported like an expression.
    fn build_expr_or_report(&mut self, pair: Pair<'_, Rule>) -> Option<Expr> {
        match self.primary(pair) {
            Ok(e) => Some(e),
            Err(d) => {
                self.diagnostics.push(d);
                None
            }
        }
    }
}
