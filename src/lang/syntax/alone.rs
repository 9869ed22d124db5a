//! A name or a value read on its own, out of a text that is not a script:
//! the two halves of the command line's `--set NAME=VALUE`. Each is read
//! with the rules a script's `actual` line is read with (`name`, `expr`),
//! its spans placed in the whole text, so that a value the script would
//! reject is rejected here with the same finding.

use pest::Parser;

use super::{Builder, Rule, TaskParser, invisible, syntax_error};
use crate::lang::ast::Expr;
use crate::lang::diag::Diagnostic;
use crate::lang::limits;
use std::ops::Range;

/// `text[range]` read alone as a name: `crate.mass` (a name with a point)
/// or `crate`; `None` when it is not one.
pub fn name_in(text: &str, range: Range<usize>) -> Result<Option<Expr>, Diagnostic> {
    read(text, range, Rule::name_alone).map(|e| e.ok())
}

/// `text[range]` read alone as a value, as the grammar reads a value in a
/// script, or the finding a script would get for it.
pub fn value_in(text: &str, range: Range<usize>) -> Result<Expr, Diagnostic> {
    read(text, range, Rule::value_alone)?
}

/// Parses `text[range]` with `rule`: the outer error is a character no one
/// can see or parentheses nested too deep (findings in their own right);
/// the inner one what the rule's own parse found.
fn read(
    text: &str,
    range: Range<usize>,
    rule: Rule,
) -> Result<Result<Expr, Diagnostic>, Diagnostic> {
    let start = range.start;
    let piece = &text[range];
    let shifted = |mut d: Diagnostic| {
        d.span = d.span.shifted(start);
        d
    };
    if let Some(d) = invisible::scan(piece).into_iter().next() {
        return Err(shifted(d));
    }
    if let Some(d) = limits::check_nesting(piece) {
        return Err(shifted(d));
    }
    let builder = Builder {
        diagnostics: Vec::new(),
        base: start,
        original: text,
    };
    let parsed = match TaskParser::parse(rule, piece) {
        Ok(pairs) => pairs,
        Err(e) => return Ok(Err(syntax_error(&e, text, start, piece.len()))),
    };
    let inner = parsed
        .flatten()
        .find(|p| matches!(p.as_rule(), Rule::name | Rule::expr));
    Ok(match inner {
        Some(p) if p.as_rule() == Rule::name => builder.primary(p),
        Some(p) => builder.build_expr(p),
        None => unreachable!("grammar: {rule:?} holds a name or a value"),
    })
}

#[cfg(test)]
#[allow(clippy::panic, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::lang::ast::ExprKind;
    use crate::lang::diag::Error;
    use crate::span::Span;

    #[test]
    fn a_piece_is_read_where_it_stands_in_the_text() {
        let text = "crate.mass=1.5 kg\n";
        let Ok(Some(name)) = name_in(text, 0..10) else {
            panic!("a name")
        };
        let ExprKind::Anchor { base, member } = &name.kind else {
            panic!("{name:?}")
        };
        assert_eq!((base.name.as_str(), base.span), ("crate", Span::new(0, 5)));
        assert_eq!(
            (member.name.as_str(), member.span),
            ("mass", Span::new(6, 10))
        );
        let value = value_in(text, 11..17).expect("a value");
        assert_eq!(value.span, Span::new(11, 17));
        assert!(matches!(value.kind, ExprKind::Number { value, .. } if value == 1.5));
    }

    #[test]
    fn a_bad_piece_gets_the_scripts_finding_at_its_place() {
        let text = "crate.mass=1.5 kgs\n";
        let d = value_in(text, 11..18).expect_err("not a unit");
        assert_eq!(d.error.code(), "duet::syntax::unit");
        assert_eq!(d.span, Span::new(15, 18));
        let text = "x=1e999 kg\n";
        let d = value_in(text, 2..10).expect_err("not finite");
        assert_eq!(*d.error, Error::NumberNotFinite);
        assert_eq!(d.span, Span::new(2, 7));
        assert_eq!(name_in("2.mass=1", 0..6), Ok(None));
    }
}
