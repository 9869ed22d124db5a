//! A lexer of the editor's own, for text that may not parse: words,
//! numbers, punctuation, strings and comments, by byte range. It reads a
//! half-typed line for completion and colours what the syntax tree does not
//! hold (comments, strings, keywords of lines that did not parse). It does
//! not decide what anything means; the language's parser does.

/// What a lexeme is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Word,
    Number,
    /// `(`, `)`, `,`, `{`, `}`, `=`, `+`, `-`, `*`, `/`, `->`, `.`.
    Punct,
    String,
    Comment,
    /// Any other character.
    Other,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lexeme {
    pub kind: Kind,
    pub start: usize,
    pub end: usize,
}

fn word_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn word_char(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

/// The lexemes of `text`, in order; blanks and line ends are skipped.
pub fn lex(text: &str) -> Vec<Lexeme> {
    let mut out = Vec::new();
    let mut chars = text.char_indices().peekable();
    while let Some((start, c)) = chars.next() {
        let mut end = start + c.len_utf8();
        let kind = match c {
            ' ' | '\t' | '\n' | '\r' => continue,
            '#' => {
                take_while(&mut chars, |d| d != '\n' && d != '\r', &mut end);
                Kind::Comment
            }
            '"' => {
                let mut escaped = false;
                while let Some(&(i, d)) = chars.peek() {
                    if d == '\n' || d == '\r' {
                        break;
                    }
                    end = i + d.len_utf8();
                    chars.next();
                    match d {
                        _ if escaped => escaped = false,
                        '\\' => escaped = true,
                        '"' => break,
                        _ => {}
                    }
                }
                Kind::String
            }
            c if c.is_ascii_digit() || (c == '.' && next_is_digit(text, end)) => {
                take_while(&mut chars, |d| d.is_ascii_digit() || d == '.', &mut end);
                // An exponent: `1e-3`.
                let rest = &text[end..];
                let exp = rest
                    .strip_prefix(['e', 'E'])
                    .map(|r| r.strip_prefix(['+', '-']).unwrap_or(r));
                if let Some(digits) = exp
                    && digits.starts_with(|d: char| d.is_ascii_digit())
                {
                    let skip = rest.len() - digits.len();
                    for _ in 0..skip {
                        chars.next();
                    }
                    end += skip;
                    take_while(&mut chars, |d| d.is_ascii_digit(), &mut end);
                }
                Kind::Number
            }
            c if word_start(c) => {
                take_while(&mut chars, word_char, &mut end);
                Kind::Word
            }
            '-' if text[end..].starts_with('>') => {
                chars.next();
                end += 1;
                Kind::Punct
            }
            '(' | ')' | ',' | '{' | '}' | '=' | '+' | '-' | '*' | '/' | '.' => Kind::Punct,
            _ => Kind::Other,
        };
        out.push(Lexeme { kind, start, end });
    }
    out
}

/// Takes characters while `f` holds, moving `end` past them.
fn take_while(
    chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
    f: impl Fn(char) -> bool,
    end: &mut usize,
) {
    while let Some(&(i, d)) = chars.peek() {
        if !f(d) {
            break;
        }
        *end = i + d.len_utf8();
        chars.next();
    }
}

fn next_is_digit(text: &str, at: usize) -> bool {
    text[at..].starts_with(|d: char| d.is_ascii_digit())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(Kind, &str)> {
        lex(text)
            .into_iter()
            .map(|l| (l.kind, &text[l.start..l.end]))
            .collect()
    }

    #[test]
    fn words_numbers_strings_and_comments() {
        use Kind::*;
        assert_eq!(
            kinds("lift cräte by 1.5e-2 m # „Höhe“ 😀\nrobot \"a\\\"b\" ramp 1 N -> 2 N"),
            vec![
                (Word, "lift"),
                (Word, "cräte"),
                (Word, "by"),
                (Number, "1.5e-2"),
                (Word, "m"),
                (Comment, "# „Höhe“ 😀"),
                (Word, "robot"),
                (String, "\"a\\\"b\""),
                (Word, "ramp"),
                (Number, "1"),
                (Word, "N"),
                (Punct, "->"),
                (Number, "2"),
                (Word, "N"),
            ]
        );
        assert_eq!(
            kinds("高さ=(.5,-2)"),
            vec![
                (Word, "高さ"),
                (Punct, "="),
                (Punct, "("),
                (Number, ".5"),
                (Punct, ","),
                (Punct, "-"),
                (Number, "2"),
                (Punct, ")"),
            ]
        );
        assert_eq!(kinds("1e"), vec![(Number, "1"), (Word, "e")]);
        assert_eq!(kinds("\"open"), vec![(String, "\"open")]);
    }
}
