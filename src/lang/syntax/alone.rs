//! A name or a value read on its own, out of a text that is not a script:
//! the two halves of the command line's `--set NAME=VALUE`. Each is read
//! with the rules a script's `actual` line is read with (`name`, `expr`),
//! its spans placed in the whole text, so that a value the script would
//! reject is rejected here with the same finding.

use pest::Parser;

use super::{Builder, Rule, TaskParser, invisible, nesting, syntax_error};
use crate::lang::ast::{Expr, PlantValue};
use crate::lang::diag::Diagnostic;
use crate::span::Span;
use std::ops::Range;

/// `text[range]` read alone as a name: `crate.mass` (a name with a point),
/// `left.j2.friction` (with two) or `crate`; `None` when it is not one.
pub fn name_in(text: &str, range: Range<usize>) -> Result<Option<Expr>, Diagnostic> {
    let found = read(text, range, Rule::name_alone)?;
    Ok(found.ok().and_then(|v| v.value))
}

/// `text[range]` read alone as a value of the real plant (a value, with
/// `at T` or `@T` after it, or the time alone), as the grammar reads one in
/// a script, or the finding a script would get for it.
pub fn value_in(text: &str, range: Range<usize>) -> Result<PlantValue, Diagnostic> {
    read(text, range, Rule::value_alone)?
}

/// Parses `text[range]` with `rule`: the outer error is a character no one
/// can see or parentheses nested too deep (findings in their own right);
/// the inner one what the rule's own parse found.
fn read(
    text: &str,
    range: Range<usize>,
    rule: Rule,
) -> Result<Result<PlantValue, Diagnostic>, Diagnostic> {
    let start = range.start;
    let piece = &text[range];
    let shifted = |mut d: Diagnostic| {
        d.span = d.span.shifted(start);
        d
    };
    if let Some(d) = invisible::scan(piece).into_iter().next() {
        return Err(shifted(d));
    }
    if let Some(d) = nesting::check_nesting(piece) {
        return Err(shifted(d));
    }
    let mut builder = Builder {
        diagnostics: Vec::new(),
        base: start,
        original: text,
        misplaced: Vec::new(),
    };
    let parsed = match TaskParser::parse(rule, piece) {
        Ok(pairs) => pairs,
        Err(e) => return Ok(Err(syntax_error(&e, text, start, piece.len()))),
    };
    let mut out = PlantValue {
        value: None,
        at: None,
        span: Span::new(start, start + piece.trim_end().len()),
    };
    let pieces = parsed
        .flatten()
        .next()
        .into_iter()
        .flat_map(|p| p.into_inner());
    for p in pieces {
        match p.as_rule() {
            Rule::name => match builder.primary(p) {
                Ok(e) => out.value = Some(e),
                Err(d) => return Ok(Err(d)),
            },
            Rule::expr => match builder.build_expr(p) {
                Ok(e) => out.value = Some(e),
                Err(d) => return Ok(Err(d)),
            },
            Rule::at_time => match builder.at_time(p) {
                Some(at) => out.at = Some(at),
                None => match builder.diagnostics.pop() {
                    Some(d) => return Ok(Err(d)),
                    None => unreachable!("grammar: `at` has a time"),
                },
            },
            _ => {}
        }
    }
    Ok(Ok(out))
}

#[cfg(test)]
#[allow(clippy::panic, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::lang::ast::ExprKind;
    use crate::lang::diag::Error;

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
        let read = value_in(text, 11..17).expect("a value");
        let value = read.value.expect("a number");
        assert_eq!(value.span, Span::new(11, 17));
        assert!(matches!(value.kind, ExprKind::Number { value, .. } if value == 1.5));
        assert_eq!(read.at, None);
        // A time after the value, or the time alone, with `at` or `@`.
        let text = "left.j2.disturbance=2Nm at 3s\n";
        let Ok(Some(name)) = name_in(text, 0..19) else {
            panic!("a name")
        };
        let ExprKind::SettingPath(parts) = &name.kind else {
            panic!("{name:?}")
        };
        let middle = &parts[1];
        assert_eq!((middle.name.as_str(), middle.span), ("j2", Span::new(5, 7)));
        let read = value_in(text, 20..29).expect("a value and a time");
        assert_eq!(read.value.expect("a value").span, Span::new(20, 23));
        let at = read.at.expect("a time");
        assert_eq!(
            (at.keyword, at.time.span),
            (Span::new(24, 26), Span::new(27, 29))
        );
        let text = "sensor.force.dropout=@3s\n";
        let read = value_in(text, 21..24).expect("a time");
        assert_eq!(read.value, None);
        let at = read.at.expect("a time");
        assert_eq!(
            (at.keyword, at.time.span),
            (Span::new(21, 22), Span::new(22, 24))
        );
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
