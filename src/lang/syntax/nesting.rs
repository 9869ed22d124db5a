//! The nesting of parentheses, checked before pest runs: pest recurses once
//! per level and has no depth guard of its own that gives a useful message.

use crate::lang::diag::{Diagnostic, Error};
use crate::lang::limits::MAX_NESTING;
use crate::span::Span;

/// Reports the first parenthesis that opens a level deeper than
/// [`MAX_NESTING`]. Comments and strings do not count.
pub fn check_nesting(source: &str) -> Option<Diagnostic> {
    let mut depth = 0usize;
    let mut in_comment = false;
    let mut in_string = false;
    let mut escaped = false;
    for (i, c) in source.char_indices() {
        if in_comment {
            in_comment = c != '\n';
            continue;
        }
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' | '\n' => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '#' => in_comment = true,
            '"' => in_string = true,
            '(' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(Diagnostic::new(
                        Error::TooDeep { limit: MAX_NESTING },
                        Span::new(i, i + 1),
                    ));
                }
            }
            ')' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn nesting_at_the_limit_passes_and_one_more_fails() {
        let ok = format!(
            "let a = {}1 m{}",
            "(".repeat(MAX_NESTING),
            ")".repeat(MAX_NESTING)
        );
        assert!(check_nesting(&ok).is_none());
        let deep = format!(
            "let a = {}1 m{}",
            "(".repeat(MAX_NESTING + 1),
            ")".repeat(MAX_NESTING + 1)
        );
        let d = check_nesting(&deep).unwrap();
        assert_eq!(d.span, Span::new(8 + MAX_NESTING, 9 + MAX_NESTING));
    }

    #[test]
    fn parentheses_in_comments_and_strings_do_not_count() {
        let src = format!("# {}\nrobot \"{}\"\n", "(".repeat(100), "(".repeat(100));
        assert!(check_nesting(&src).is_none());
    }
}
