//! Characters a reader cannot see: a no-break or other odd space, a
//! zero-width space or joiner, a direction mark, a byte-order mark past the
//! start of the file, a control character. Each run of them outside
//! comments is reported once, by its code point; the grammar then reads a
//! copy of the text with each one masked (bytes for bytes, so every offset
//! holds): a blank in its place, or `_` inside a word, so that the line
//! still parses and `cr\u{200B}ate` is one word. Names are taken from the
//! original text without them (`object cr\u{200B}ate` declares `crate`).

use pest::unicode::{
    CONTROL, DEFAULT_IGNORABLE_CODE_POINT, FORMAT, LINE_SEPARATOR, PARAGRAPH_SEPARATOR,
    SPACE_SEPARATOR, XID_CONTINUE,
};

use crate::lang::diag::{Diagnostic, Error, Found};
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

/// A run of `count` copies of one invisible character, bytes `start..end`.
struct Run {
    ch: char,
    start: usize,
    end: usize,
    count: usize,
}

/// Whether every character of `source` is one the grammar reads as it is.
fn plain(source: &str) -> bool {
    source
        .bytes()
        .all(|b| b.is_ascii() && (!b.is_ascii_control() || matches!(b, b'\t' | b'\n' | b'\r')))
}

/// Every run of one invisible character outside comments. A byte-order
/// mark at the very start is the file's encoding mark, not text.
fn runs(source: &str) -> Vec<Run> {
    let skip = if source.starts_with('\u{FEFF}') { 3 } else { 0 };
    let mut found: Vec<Run> = Vec::new();
    let (mut in_comment, mut in_string, mut escaped) = (false, false, false);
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
        if in_comment || !is_invisible(c) {
            continue;
        }
        let end = at + c.len_utf8();
        match found.last_mut() {
            Some(run) if run.ch == c && run.end == at => {
                run.end = end;
                run.count += 1;
            }
            _ => found.push(Run {
                ch: c,
                start: at,
                end,
                count: 1,
            }),
        }
    }
    found
}

/// The diagnostics of every run of invisible characters outside comments.
pub(super) fn scan(source: &str) -> Vec<Diagnostic> {
    if plain(source) {
        return Vec::new();
    }
    runs(source)
        .iter()
        .map(|r| diagnostic(r.ch, r.count, Span::new(r.start, r.end)))
        .collect()
}

/// The text the grammar reads, when it is not `source` itself: each
/// invisible character outside comments replaced, byte for byte, by `_`
/// between two characters of a word and by blanks elsewhere (a space-like
/// one always by blanks).
pub(super) fn mask(source: &str) -> Option<String> {
    if plain(source) {
        return None;
    }
    let runs = runs(source);
    if runs.is_empty() {
        return None;
    }
    let mut bytes = source.as_bytes().to_vec();
    // Neighbouring runs of different characters make one stretch.
    let mut i = 0;
    while i < runs.len() {
        let start = runs[i].start;
        let mut j = i;
        while j + 1 < runs.len() && runs[j + 1].start == runs[j].end {
            j += 1;
        }
        let end = runs[j].end;
        let word = |c: Option<char>| c.is_some_and(|c| c == '_' || XID_CONTINUE(c));
        let inside_word = word(source[..start].chars().next_back())
            && word(source[end..].chars().next())
            && !runs[i..=j].iter().any(|r| is_space(r.ch));
        let fill = if inside_word { b'_' } else { b' ' };
        bytes[start..end].fill(fill);
        i = j + 1;
    }
    // Whole characters were replaced by ASCII: the bytes are UTF-8.
    String::from_utf8(bytes).ok()
}

/// A word or token of a syntax error as the user wrote it (the error was
/// found in the masked text), without the characters no one can see.
pub(super) fn unmask(d: &mut Diagnostic, source: &str) {
    // In the masked text an invisible character is as many spaces as it has
    // bytes, so a span found there may end inside it here: widen it to whole
    // characters.
    let mut start = (d.span.start as usize).min(source.len());
    let mut end = (d.span.end as usize).clamp(start, source.len());
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    while !source.is_char_boundary(end) {
        end += 1;
    }
    d.span = Span::new(start, end);
    let written = clean(&source[start..end]);
    match &mut *d.error {
        Error::Unexpected {
            found: Found::Token(t),
            ..
        }
        | Error::UnknownKeyword { word: t, .. }
        | Error::UnknownUnit { word: t, .. }
        | Error::StepOutsideTask { word: t }
        | Error::KeywordAsName { word: t }
        | Error::NumberWord { word: t } => *t = written,
        _ => {}
    }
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
    fn the_masked_text_keeps_every_offset() {
        let text = "object cr\u{200B}ate {\n  mass\u{A0}1 kg # \u{200B}\n}\u{FEFF}";
        let masked = mask(text).unwrap();
        assert_eq!(masked.len(), text.len());
        assert_eq!(masked, "object cr___ate {\n  mass  1 kg # \u{200B}\n}   ");
        assert!(mask("task t {}\n").is_none());
        assert!(mask("# \u{200B} only in a comment\n").is_none());
    }

    #[test]
    fn names_are_kept_without_invisible_characters() {
        assert_eq!(clean("cr\u{200B}ate"), "crate");
        assert_eq!(clean("cräte"), "cräte");
        assert_eq!(clean("crate"), "crate");
    }
}
