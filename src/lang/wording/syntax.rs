//! The words of syntax errors: what the parser expected and found, units,
//! numbers, keywords, and characters a reader cannot see.

use super::{Wording, list, unlisted, w};
use crate::lang::diag::{Error, Found};
use crate::lang::units::UNIT_SYMBOLS;

/// What the parser found.
pub(super) fn syntax(error: &Error) -> Wording {
    match error {
        Error::Unexpected {
            expected,
            found,
            form,
        } => {
            let mut w = unexpected(expected, found);
            if w.help.is_none() {
                w.help = Some(match form {
                    Some(f) => format!("the form is `{f}`"),
                    None => "docs/language.md describes every line of a script".into(),
                });
            }
            w
        }
        Error::UnknownUnit { word, suggestion } => w(
            format!("unknown unit `{word}`"),
            "not a unit duet knows",
            Some(match suggestion {
                Some(u) => format!("write `{}`", u.symbol()),
                None => format!("units are: {UNIT_SYMBOLS}"),
            }),
        ),
        Error::KeywordAsName { word } => w(
            format!(
                "`with {word}` starts the grip force clause `with {word} F`, which needs its value"
            ),
            "keyword",
            Some(format!(
                "write the force after it, e.g. `with {word} 12 N`; to grip with a value called `{word}`, rename it, e.g. `{word}_1`"
            )),
        ),
        Error::LetInTask => w(
            String::from("a `let` belongs before the tasks, not among the steps of one"),
            "inside a task",
            Some("move this line above the `task` line; the steps can use its name there".into()),
        ),
        Error::StepOutsideTask { word } => w(
            format!("`{word}` is a step, and steps belong inside a task"),
            "step outside a task",
            Some("put the step inside `task NAME { ... }`".into()),
        ),
        Error::UnknownKeyword { word, suggestion } => w(
            format!("unknown keyword `{word}`"),
            "not a keyword",
            suggestion.map(|s| format!("did you mean `{s}`?")),
        ),
        Error::NumberNotFinite => w(
            "this number is too large",
            "not a finite number",
            Some("numbers must be below 1.8e308; check the exponent".into()),
        ),
        Error::NumberWord { word } => w(
            format!("`{word}` is not a number: numbers must be finite decimals"),
            "not a number",
            Some(
                "write the value as a decimal number, e.g. `0.5` or `1e-3`, before its unit".into(),
            ),
        ),
        Error::DegreeSign { number } => w(
            "`°` is not a unit duet reads",
            "degree sign",
            Some(format!("write `{number} deg`")),
        ),
        Error::Invisible { ch, count, space } => {
            let name = char_name(*ch);
            w(
                match count {
                    1 => format!("invisible character {name} in the script"),
                    n => format!("{n} invisible characters {name} in the script"),
                },
                "invisible character",
                Some(
                    if *space {
                        "replace it with a plain space"
                    } else {
                        "delete it, or, where it is all that separates two words, replace it with a plain space"
                    }
                    .into(),
                ),
            )
        }
        Error::Unclosed => w(
            "this `{` is never closed",
            "unclosed `{`",
            Some("add a `}` on a line of its own after the last line of the block".into()),
        ),
        _ => unlisted(error),
    }
}

fn unexpected(expected: &[&'static str], found: &Found) -> Wording {
    let found_text = match found {
        Found::Token(t) if t == "\r" => "carriage return (not followed by a line feed)".into(),
        Found::Token(t) => format!("`{t}`"),
        Found::EndOfLine => "the end of the line".into(),
        Found::EndOfFile => "the end of the file".into(),
    };
    let ends_line = expected.contains(&"the end of the line");
    let others: Vec<&str> = expected
        .iter()
        .copied()
        .filter(|e| *e != "the end of the line")
        .collect();
    if ends_line && !matches!(found, Found::EndOfLine | Found::EndOfFile) {
        return w(
            format!("unexpected {found_text}"),
            "expected the end of the line here",
            Some(if others.is_empty() {
                "remove it, or start a new line".into()
            } else {
                format!("this line may go on only with {}", list(&others))
            }),
        );
    }
    let shown: Vec<&str> = if ends_line {
        others.clone()
    } else {
        expected.to_vec()
    };
    w(
        format!("expected {}, found {found_text}", list(&shown)),
        format!("expected {}", list(&shown)),
        if shown.contains(&"a value") {
            Some(
                "a value is a number with a unit (`2 s`, `8 cm`), a point `(x, y)`, or a name"
                    .into(),
            )
        } else {
            None
        },
    )
}

/// A character by its code point and name: `` `U+00A0 NO-BREAK SPACE` ``.
pub(super) fn char_name(c: char) -> String {
    let code = c as u32;
    match NAMES.iter().find(|(k, _)| *k == code) {
        Some((_, name)) => format!("`U+{code:04X} {name}`"),
        None => format!("`U+{code:04X}`"),
    }
}

/// The names of the invisible characters a script is likely to hold
/// (pasted from a word processor, a web page or a chat).
const NAMES: &[(u32, &str)] = &[
    (0x00, "NULL"),
    (0x08, "BACKSPACE"),
    (0x0B, "LINE TABULATION"),
    (0x0C, "FORM FEED"),
    (0x1B, "ESCAPE"),
    (0x7F, "DELETE"),
    (0x85, "NEXT LINE"),
    (0xA0, "NO-BREAK SPACE"),
    (0xAD, "SOFT HYPHEN"),
    (0x034F, "COMBINING GRAPHEME JOINER"),
    (0x061C, "ARABIC LETTER MARK"),
    (0x1680, "OGHAM SPACE MARK"),
    (0x180E, "MONGOLIAN VOWEL SEPARATOR"),
    (0x2000, "EN QUAD"),
    (0x2001, "EM QUAD"),
    (0x2002, "EN SPACE"),
    (0x2003, "EM SPACE"),
    (0x2004, "THREE-PER-EM SPACE"),
    (0x2005, "FOUR-PER-EM SPACE"),
    (0x2006, "SIX-PER-EM SPACE"),
    (0x2007, "FIGURE SPACE"),
    (0x2008, "PUNCTUATION SPACE"),
    (0x2009, "THIN SPACE"),
    (0x200A, "HAIR SPACE"),
    (0x200B, "ZERO WIDTH SPACE"),
    (0x200C, "ZERO WIDTH NON-JOINER"),
    (0x200D, "ZERO WIDTH JOINER"),
    (0x200E, "LEFT-TO-RIGHT MARK"),
    (0x200F, "RIGHT-TO-LEFT MARK"),
    (0x2028, "LINE SEPARATOR"),
    (0x2029, "PARAGRAPH SEPARATOR"),
    (0x202A, "LEFT-TO-RIGHT EMBEDDING"),
    (0x202B, "RIGHT-TO-LEFT EMBEDDING"),
    (0x202C, "POP DIRECTIONAL FORMATTING"),
    (0x202D, "LEFT-TO-RIGHT OVERRIDE"),
    (0x202E, "RIGHT-TO-LEFT OVERRIDE"),
    (0x202F, "NARROW NO-BREAK SPACE"),
    (0x205F, "MEDIUM MATHEMATICAL SPACE"),
    (0x2060, "WORD JOINER"),
    (0x2061, "FUNCTION APPLICATION"),
    (0x2062, "INVISIBLE TIMES"),
    (0x2063, "INVISIBLE SEPARATOR"),
    (0x2064, "INVISIBLE PLUS"),
    (0x2066, "LEFT-TO-RIGHT ISOLATE"),
    (0x2067, "RIGHT-TO-LEFT ISOLATE"),
    (0x2068, "FIRST STRONG ISOLATE"),
    (0x2069, "POP DIRECTIONAL ISOLATE"),
    (0x3000, "IDEOGRAPHIC SPACE"),
    (0x3164, "HANGUL FILLER"),
    (0xFE0F, "VARIATION SELECTOR-16"),
    (0xFEFF, "ZERO WIDTH NO-BREAK SPACE (a byte-order mark)"),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invisible_characters_are_named_by_code_point() {
        assert_eq!(char_name('\u{A0}'), "`U+00A0 NO-BREAK SPACE`");
        assert_eq!(char_name('\u{200B}'), "`U+200B ZERO WIDTH SPACE`");
        assert_eq!(char_name('\u{E0001}'), "`U+E0001`");
        let table: Vec<u32> = NAMES.iter().map(|(k, _)| *k).collect();
        assert!(table.windows(2).all(|p| p[0] < p[1]), "sorted, once each");
    }
}
