//! Characters a reader cannot see: a no-break or other odd space, a
//! zero-width space or joiner, a direction mark, a byte-order mark past the
//! start of the file, a control character. The grammar reads them as blanks,
//! or inside a name as nothing, so that the line still parses; here each run
//! of them outside comments is reported once, by its code point, and names
//! are kept without them (`object cr\u{200B}ate` declares `crate`).

use pest::unicode::{
    CONTROL, DEFAULT_IGNORABLE_CODE_POINT, FORMAT, LINE_SEPARATOR, PARAGRAPH_SEPARATOR,
    SPACE_SEPARATOR,
};

use crate::lang::diag::{Diagnostic, Error};
use crate::span::Span;

/// Whether `c` is a character a reader cannot see. Blanks, tabs and line
/// ends are not; a lone carriage return is reported as a syntax error of its
/// own.
pub(super) fn is_invisible(c: char) -> bool {
    match c {
        ' ' | '\t' | '\n' | '\r' => false,
        c if c.is_ascii() => c.is_ascii_control(),
        c => {
            SPACE_SEPARATOR(c)
                || FORMAT(c)
                || LINE_SEPARATOR(c)
                || PARAGRAPH_SEPARATOR(c)
                || CONTROL(c)
                || DEFAULT_IGNORABLE_CODE_POINT(c)
        }
    }
}

/// Whether an invisible `c` takes the place of a space (replace it) rather
/// than of nothing (delete it).
fn is_space(c: char) -> bool {
    matches!(c, '\u{B}' | '\u{C}' | '\u{85}')
        || SPACE_SEPARATOR(c)
        || LINE_SEPARATOR(c)
        || PARAGRAPH_SEPARATOR(c)
}

/// The diagnostic for `count` copies of the invisible `ch` at `span`.
pub(super) fn diagnostic(ch: char, count: usize, span: Span) -> Diagnostic {
    Diagnostic::new(
        Error::Invisible {
            ch,
            count,
            space: is_space(ch),
        },
        span,
    )
}

/// A name as it is meant: its text without invisible characters.
pub(super) fn clean(text: &str) -> String {
    if text.is_ascii() && !text.bytes().any(|b| b.is_ascii_control()) {
        return text.to_string();
    }
    text.chars().filter(|c| !is_invisible(*c)).collect()
}

/// Every run of one invisible character outside comments, once. A
/// byte-order mark at the very start is the file's encoding mark, not text.
pub(super) fn scan(source: &str) -> Vec<Diagnostic> {
    let plain =
        |b: &u8| b.is_ascii() && (!b.is_ascii_control() || matches!(b, b'\t' | b'\n' | b'\r'));
    if source.bytes().all(|b| plain(&b)) {
        return Vec::new();
    }
    let skip = if source.starts_with('\u{FEFF}') { 3 } else { 0 };
    let mut found = Vec::new();
    let mut run: Option<(char, usize, usize, usize)> = None; // (char, start, end, count)
    let mut in_comment = false;
    let mut in_string = false;
    let mut escaped = false;
    let mut close = |run: &mut Option<(char, usize, usize, usize)>| {
        if let Some((ch, start, end, count)) = run.take() {
            found.push(diagnostic(ch, count, Span::new(start, end)));
        }
    };
    for (i, c) in source[skip..].char_indices() {
        let at = i + skip;
        match c {
            '\n' => (in_comment, in_string, escaped) = (false, false, false),
            _ if in_comment => continue,
            _ if escaped => escaped = false,
            '\\' if in_string => escaped = true,
            '"' => in_string = !in_string,
            '#' if !in_string => in_comment = true,
            _ => {}
        }
        if in_comment {
            close(&mut run);
            continue;
        }
        if !is_invisible(c) {
            close(&mut run);
            continue;
        }
        let end = at + c.len_utf8();
        match &mut run {
            Some((ch, _, e, count)) if *ch == c && *e == at => {
                *e = end;
                *count += 1;
            }
            _ => {
                close(&mut run);
                run = Some((c, at, end, 1));
            }
        }
    }
    close(&mut run);
    found
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn invisible_characters_are_found_once_per_run_outside_comments() {
        let text = "\u{FEFF}object cr\u{200B}ate {\n  at (1 m,\u{A0}\u{A0}2 m) # \u{200B}\n}";
        let found = scan(text);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!(
            *found[0].error,
            Error::Invisible {
                ch: '\u{200B}',
                count: 1,
                space: false
            }
        );
        assert_eq!(&text[found[0].span.range()], "\u{200B}");
        assert_eq!(
            *found[1].error,
            Error::Invisible {
                ch: '\u{A0}',
                count: 2,
                space: true
            }
        );
        assert!(scan("task t {\n  wait 1 s\r\n}\t# ä\n").is_empty());
        assert_eq!(scan("let a = 1\u{C}").len(), 1);
    }

    #[test]
    fn names_are_kept_without_invisible_characters() {
        assert_eq!(clean("cr\u{200B}ate"), "crate");
        assert_eq!(clean("cräte"), "cräte");
        assert_eq!(clean("crate"), "crate");
    }
}
