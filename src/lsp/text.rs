//! Positions as the protocol counts them: lines end at `\n`, `\r\n` or a
//! lone `\r`, and a column counts UTF-16 code units. Byte offsets (the
//! language's spans) go to positions and back through [`Lines`].

use lsp_types::{Position, Range};

use crate::span::Span;

/// Where each line of one text starts, in bytes.
#[derive(Debug, Clone)]
pub struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    pub fn new(text: &str) -> Lines {
        let mut starts = vec![0];
        let bytes = text.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => starts.push(i + 1),
                b'\r' if bytes.get(i + 1) == Some(&b'\n') => {
                    starts.push(i + 2);
                    i += 1;
                }
                b'\r' => starts.push(i + 1),
                _ => {}
            }
            i += 1;
        }
        Lines { starts }
    }

    /// The bytes of line `line` (0-based) without its line end.
    pub fn line_range(&self, text: &str, line: usize) -> std::ops::Range<usize> {
        let start = self.starts.get(line).copied().unwrap_or(text.len());
        let mut end = self
            .starts
            .get(line + 1)
            .copied()
            .unwrap_or(text.len())
            .max(start);
        let b = text.as_bytes();
        if end > start && b[end - 1] == b'\n' {
            end -= 1;
        }
        if end > start && b[end - 1] == b'\r' {
            end -= 1;
        }
        start..end
    }

    /// The 0-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        self.starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1)
    }

    /// The position of a byte offset; offsets inside a character or past
    /// the end are taken back to the character before.
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_of(offset);
        let range = self.line_range(text, line);
        let end = offset.min(range.end).max(range.start);
        let column: usize = text[range.start..end].chars().map(char::len_utf16).sum();
        Position::new(line as u32, column as u32)
    }

    /// The byte offset of a position. A line past the last is the end of
    /// the text; a column past the end of its line is the line's end (as
    /// the protocol asks); a column inside a character (between the two
    /// halves of an emoji) is that character's start.
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let line = position.line as usize;
        if line >= self.starts.len() {
            return text.len();
        }
        let range = self.line_range(text, line);
        let mut units = 0usize;
        for (i, c) in text[range.clone()].char_indices() {
            let next = units + c.len_utf16();
            if next > position.character as usize {
                return range.start + i;
            }
            units = next;
        }
        range.end
    }

    /// The 1-based line and column (in characters, as `duet check` counts
    /// them) of a byte offset, for people to read.
    pub fn line_column(&self, text: &str, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_of(offset);
        let start = self.line_range(text, line).start.min(offset);
        (line + 1, text[start..offset].chars().count() + 1)
    }

    pub fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start as usize),
            self.position(text, span.end as usize),
        )
    }

    /// The byte range of a protocol range, start and end in order.
    pub fn span(&self, text: &str, range: Range) -> Span {
        let a = self.offset(text, range.start);
        let b = self.offset(text, range.end);
        Span::new(a.min(b), a.max(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_utf16_units_and_lines_end_three_ways() {
        // `ä` is one unit, `高` one, the emoji two (a surrogate pair).
        let text = "cräte\r\n高さ 😀x\rlast\n";
        let lines = Lines::new(text);
        assert_eq!(lines.starts.len(), 4);
        let x = text.find('x').unwrap();
        assert_eq!(lines.position(text, x), Position::new(1, 5));
        assert_eq!(lines.offset(text, Position::new(1, 5)), x);
        // Inside the emoji: back to its start.
        let emoji = text.find('😀').unwrap();
        assert_eq!(lines.offset(text, Position::new(1, 4)), emoji);
        assert_eq!(lines.position(text, emoji + 1), Position::new(1, 3));
        // Past the end of a line: the line's end, before `\r\n`.
        assert_eq!(lines.offset(text, Position::new(0, 99)), 6);
        let last = text.find("last").unwrap();
        assert_eq!(lines.position(text, last), Position::new(2, 0));
        assert_eq!(lines.offset(text, Position::new(9, 0)), text.len());
        assert_eq!(lines.position(text, text.len()), Position::new(3, 0));
        // For people: columns in characters.
        assert_eq!(lines.line_column(text, x), (2, 5));
    }
}
