//! `duet fmt`'s engine: a script rewritten in the one canonical layout
//! (docs/fmt.md), from its lossless tree ([`super::syntax::tree()`]). Only
//! blanks and line ends change: every token, comment and number is given
//! back as written, in the order written, so the script means what it meant.
//!
//! The layout:
//! - an item or a block entry (property, shape, setting, step) per line;
//!   entries indented two spaces; a block's `}` on a line of its own, an
//!   empty block `{}`;
//! - one blank between two tokens, none inside parentheses, before `,`,
//!   after a negating `-` or between `exponential` and its `(`; a number and
//!   its unit are one blank apart (`0.5 kg`, `20 /s`);
//! - a blank line around every block and between what was written apart
//!   (several blank lines become one), none at the start or end of a block
//!   or of the file;
//! - a comment stays where it is: on its own line at the indentation of what
//!   it stands among, or after the code of its line; the trailing comments
//!   of consecutive lines start in one column, two blanks past the longest
//!   code among them. A comment inside an entry (between a hole's parts)
//!   ends its line, and the entry goes on on the next;
//! - line ends are those of the file's first line (`\n` or `\r\n`), and the
//!   file ends with one.

use super::diag::Diagnostic;
use super::syntax::tree::{Element, Node, NodeKind, Token, TokenKind};
use super::syntax::{self, tree};
use crate::lang::ast::BinOp;

/// `source` in the canonical layout, or, when it does not parse, its syntax
/// errors (as `duet check` reports them).
pub fn format(source: &str) -> Result<String, Vec<Diagnostic>> {
    let parsed = syntax::parse(source);
    if parsed.fatal || parsed.diagnostics.iter().any(Diagnostic::is_error) {
        return Err(parsed.diagnostics);
    }
    let tree = tree(source);
    let mut printer = Printer::new(source);
    printer.script(&tree.root);
    Ok(printer.finish())
}

/// The words that start a clause (the grammar's `clause_start`): such a word
/// followed by a blank and a `-` is read as the clause, so as a name it keeps
/// a `-` after it without a blank (`in- 1 m`).
const CLAUSE_WORDS: [&str; 5] = ["in", "rotate", "path", "with", "friction"];

/// Spaces per level of indentation.
const INDENT: usize = 2;

/// A line of the output.
#[derive(Debug)]
enum Line<'s> {
    Blank,
    Code {
        indent: usize,
        code: String,
        comment: Option<&'s str>,
    },
    Comment {
        indent: usize,
        text: &'s str,
    },
}

/// Whether a blank line may come before the next line started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Blank {
    /// No blank line.
    Never,
    /// One if the source had one or more.
    Keep,
    /// Always one.
    Always,
}

struct Printer<'s> {
    source: &'s str,
    lines: Vec<Line<'s>>,
    /// The last line is code that the next token goes on.
    open: bool,
    /// Line ends in the source since the last token or comment.
    line_ends: usize,
    indent: usize,
    /// The rule for the next line started; every later line of the same
    /// element is `Never`.
    blank: Blank,
    /// The last two code tokens of the open line, for the blank before the
    /// next.
    last: [Option<Token>; 2],
    /// The next token follows the last without a blank.
    glue: bool,
    bom: bool,
}

/// Trailing whitespace is not part of a comment's text; a `\r` before the
/// line end is not either.
fn comment_text(text: &str) -> &str {
    text.trim_end_matches([' ', '\t', '\r'])
}

impl<'s> Printer<'s> {
    fn new(source: &'s str) -> Printer<'s> {
        Printer {
            source,
            lines: Vec::new(),
            open: false,
            line_ends: 0,
            indent: 0,
            blank: Blank::Never,
            last: [None, None],
            glue: false,
            bom: false,
        }
    }

    fn text(&self, t: Token) -> &'s str {
        &self.source[t.span.range()]
    }

    /// Starts a line, after a blank line if the rule asks for one.
    fn start_line(&mut self) {
        let blank = match self.blank {
            Blank::Never => false,
            Blank::Keep => self.line_ends >= 2,
            Blank::Always => true,
        };
        if blank && !self.lines.is_empty() {
            self.lines.push(Line::Blank);
        }
        self.blank = Blank::Never;
    }

    /// A code token: on the open line, or on a new one.
    fn code(&mut self, t: Token) {
        let text = self.text(t);
        let blank_before = self.blank_before(t);
        match self.lines.last_mut() {
            Some(Line::Code { code, .. }) if self.open => {
                if blank_before {
                    code.push(' ');
                }
                code.push_str(text);
            }
            _ => {
                self.start_line();
                self.lines.push(Line::Code {
                    indent: self.indent,
                    code: text.to_string(),
                    comment: None,
                });
                self.open = true;
            }
        }
        self.last = [Some(t), self.last[0]];
        self.line_ends = 0;
        self.glue = false;
    }

    /// Whether a blank goes between the last token of the open line and `t`.
    fn blank_before(&self, t: Token) -> bool {
        use TokenKind as K;
        let Some(prev) = self.last[0] else {
            return true;
        };
        if self.glue || matches!(prev.kind, K::LParen | K::Minus | K::Dot) {
            return false;
        }
        // `@3s`, the short `at` of a time.
        if prev.kind == K::Keyword && self.text(prev) == "@" {
            return false;
        }
        if matches!(t.kind, K::RParen | K::Comma | K::Dot) {
            return false;
        }
        if prev.kind == K::LBrace && t.kind == K::RBrace {
            return false;
        }
        // A bare name that is a clause word keeps a `-` after it glued.
        let bare_name = prev.kind == K::Name && self.last[1].is_none_or(|p| p.kind != K::Dot);
        let minus = matches!(t.kind, K::Op(BinOp::Sub) | K::Arrow);
        !(bare_name && minus && CLAUSE_WORDS.contains(&self.text(prev)))
    }

    /// The next token goes on a new line.
    fn end_line(&mut self) {
        self.open = false;
        self.last = [None, None];
    }

    fn comment(&mut self, t: Token) {
        let text = comment_text(self.text(t));
        let trailing = self.line_ends == 0;
        match self.lines.last_mut() {
            Some(Line::Code { comment, .. }) if trailing && comment.is_none() => {
                *comment = Some(text);
            }
            _ => {
                self.start_line();
                self.lines.push(Line::Comment {
                    indent: self.indent,
                    text,
                });
            }
        }
        self.end_line();
        self.line_ends = 0;
    }

    fn trivia(&mut self, t: Token) {
        match t.kind {
            TokenKind::LineEnd => self.line_ends += 1,
            TokenKind::Comment => self.comment(t),
            TokenKind::Bom => self.bom = true,
            TokenKind::Blank => {}
            // Not in a script that parses (`format` refuses those); kept as
            // written.
            _ => self.code(t),
        }
    }

    fn element(&mut self, e: &Element) {
        match e {
            Element::Token(t) if t.kind.is_trivia() => self.trivia(*t),
            Element::Token(t) => self.code(*t),
            Element::Node(n) => self.inline(n),
        }
    }

    /// The tokens of a node on the open line.
    fn inline(&mut self, node: &Node) {
        for (i, child) in node.children.iter().enumerate() {
            self.element(child);
            // `exponential(`
            if node.kind == NodeKind::Exponential && i == 0 {
                self.glue = true;
            }
        }
    }

    fn script(&mut self, root: &Node) {
        let rules = top_level_blanks(root);
        for (child, rule) in root.children.iter().zip(rules) {
            if let Some(rule) = rule {
                self.end_line();
                self.blank = rule;
            }
            match child {
                Element::Node(n) if n.kind == NodeKind::Block => self.block(n),
                Element::Node(n) => {
                    self.inline(n);
                    self.end_line();
                }
                other => self.element(other),
            }
        }
    }

    fn block(&mut self, node: &Node) {
        let Some(open) = node
            .children
            .iter()
            .position(|c| matches!(c, Element::Token(t) if t.kind == TokenKind::LBrace))
        else {
            return self.inline(node);
        };
        let (head, body) = node.children.split_at(open + 1);
        for e in head {
            self.element(e);
        }
        // Nothing but blanks and line ends before the `}`.
        let empty = body.iter().all(|c| match c {
            Element::Node(_) => false,
            Element::Token(t) => {
                matches!(
                    t.kind,
                    TokenKind::RBrace | TokenKind::Blank | TokenKind::LineEnd
                )
            }
        });
        if empty {
            for e in body {
                self.element(e);
            }
            self.end_line();
            return;
        }
        self.end_line();
        let header = self.lines.len();
        self.indent += 1;
        for child in body {
            let first = self.lines.len() == header;
            match child {
                Element::Token(t) if t.kind == TokenKind::RBrace => {
                    self.indent -= 1;
                    self.blank = Blank::Never;
                    self.end_line();
                    self.code(*t);
                    self.end_line();
                }
                Element::Node(n) => {
                    self.end_line();
                    self.blank = if first { Blank::Never } else { Blank::Keep };
                    self.inline(n);
                    self.end_line();
                }
                Element::Token(t) => {
                    if !first {
                        self.blank = Blank::Keep;
                    }
                    self.trivia(*t);
                }
            }
        }
    }

    /// The lines as text: trailing comments aligned, the file's line ends,
    /// a line end after the last line.
    fn finish(mut self) -> String {
        align_comments(&mut self.lines);
        let newline = match self.source.find('\n') {
            Some(i) if i > 0 && self.source.as_bytes()[i - 1] == b'\r' => "\r\n",
            _ => "\n",
        };
        let mut out = String::with_capacity(self.source.len() + 64);
        if self.bom {
            out.push('\u{FEFF}');
        }
        for line in &self.lines {
            match line {
                Line::Blank => {}
                Line::Code {
                    indent,
                    code,
                    comment,
                } => {
                    out.extend(std::iter::repeat_n(' ', indent * INDENT));
                    out.push_str(code);
                    if let Some(c) = comment {
                        out.push_str(c);
                    }
                }
                Line::Comment { indent, text } => {
                    out.extend(std::iter::repeat_n(' ', indent * INDENT));
                    out.push_str(text);
                }
            }
            out.push_str(newline);
        }
        out
    }
}

/// Pads the code of each run of consecutive lines with trailing comments so
/// that the comments start in one column, two blanks past the longest code
/// of the run; the padding ends up in front of each comment.
fn align_comments(lines: &mut [Line<'_>]) {
    let width = |l: &Line<'_>| match l {
        Line::Code {
            indent,
            code,
            comment: Some(_),
        } => Some(indent * INDENT + code.chars().count()),
        _ => None,
    };
    let mut i = 0;
    while i < lines.len() {
        let mut j = i;
        let mut column = 0;
        while let Some(w) = lines.get(j).and_then(width) {
            column = column.max(w + 2);
            j += 1;
        }
        for line in &mut lines[i..j] {
            if let Some(w) = width(line)
                && let Line::Code { code, .. } = line
            {
                code.extend(std::iter::repeat_n(' ', column - w));
            }
        }
        i = j.max(i + 1);
    }
}

/// What stands at the top level, for the blank lines between.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Top {
    Comment,
    Line,
    Block,
}

/// For each child of the script, the blank-line rule before it when it
/// starts a line of its own (an item, or a comment on its own line): one
/// blank line after a block, and before a block or the comments directly
/// above it; elsewhere one where the source had one.
fn top_level_blanks(root: &Node) -> Vec<Option<Blank>> {
    // The elements that start a line, with the line ends before each.
    let mut elements: Vec<(usize, Top, usize)> = Vec::new();
    let mut line_ends = 0;
    for (i, child) in root.children.iter().enumerate() {
        let top = match child {
            Element::Node(n) if n.kind == NodeKind::Block => Top::Block,
            Element::Node(_) => Top::Line,
            Element::Token(t) => match t.kind {
                TokenKind::LineEnd => {
                    line_ends += 1;
                    continue;
                }
                // A comment on the line of the item before it trails that
                // item.
                TokenKind::Comment if line_ends == 0 && !elements.is_empty() => continue,
                TokenKind::Comment => Top::Comment,
                TokenKind::Blank | TokenKind::Bom => continue,
                _ => Top::Line,
            },
        };
        elements.push((i, top, line_ends));
        line_ends = 0;
    }
    // Whether element k is a comment directly above a block (through other
    // comments directly above it).
    let mut leads_block = vec![false; elements.len()];
    for k in (0..elements.len()).rev() {
        let next = elements.get(k + 1);
        leads_block[k] = elements[k].1 == Top::Comment
            && next.is_some_and(|&(_, top, ends)| {
                ends == 1 && (top == Top::Block || leads_block[k + 1])
            });
    }
    let mut rules = vec![None; root.children.len()];
    for (k, &(i, top, ends)) in elements.iter().enumerate() {
        let rule = match k.checked_sub(1).map(|p| elements[p].1) {
            None => Blank::Never,
            Some(Top::Block) => Blank::Always,
            Some(Top::Line) if top == Top::Block || leads_block[k] => Blank::Always,
            Some(_) if ends >= 2 => Blank::Always,
            Some(_) => Blank::Never,
        };
        rules[i] = Some(rule);
    }
    rules
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_messy_script_takes_the_canonical_layout() {
        let messy = "\n\n# head\nfixture table { box from ( 0.05m,-0.90 m ) to (0.55 m , -0.76 m) }\n\
                     object crate {   # the crate\n size 8cm x 12 cm mass 0.5\tkg\n\n\n at (0.22 m, -0.70 m)\n\n}\n\
                     let a=1 cm*2 # two\nlet b = - a\n\n\n\nlet c = a\ntask t {\n\n  lift crate by a in 1.5 s with force ramp 10 N->14 N over 0.5 s\n\
                     move crate to (0.38 m, -0.62 m) path exponential ( alpha 4 , m 2 )   # go\n  wait 1 s }\ntask e {\n\n}\n";
        let expected = "# head\nfixture table {\n  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)\n}\n\n\
                        object crate {  # the crate\n  size 8 cm x 12 cm\n  mass 0.5 kg\n\n  at (0.22 m, -0.70 m)\n}\n\n\
                        let a = 1 cm * 2  # two\nlet b = -a\n\nlet c = a\n\ntask t {\n  lift crate by a in 1.5 s with force ramp 10 N -> 14 N over 0.5 s\n\
                        \x20 move crate to (0.38 m, -0.62 m) path exponential(alpha 4, m 2)  # go\n  wait 1 s\n}\n\ntask e {}\n";
        assert_eq!(format(messy).unwrap(), expected);
        assert_eq!(format(expected).unwrap(), expected);
    }

    #[test]
    fn trailing_comments_of_consecutive_lines_share_a_column() {
        let text = "object crate {\n  size 8 cm x 12 cm # w x h\n  mass 0.5 kg # m\n\n  at (0.22 m, -0.70 m) # c\n}\n";
        let expected = "object crate {\n  size 8 cm x 12 cm  # w x h\n  mass 0.5 kg        # m\n\n  at (0.22 m, -0.70 m)  # c\n}\n";
        assert_eq!(format(text).unwrap(), expected);
    }

    #[test]
    fn a_comment_inside_a_hole_ends_its_line() {
        let text = "fixture s {\n  hole at (0.4 m, -0.78 m) # top\n  # then\n  width 5 cm\n  depth 6 cm\n}\n";
        let expected = "fixture s {\n  hole at (0.4 m, -0.78 m)  # top\n  # then\n  width 5 cm depth 6 cm\n}\n";
        assert_eq!(format(text).unwrap(), expected);
    }

    #[test]
    fn a_clause_word_name_keeps_its_minus_glued() {
        let text = "task t {\n  lift c by in-1 cm in 2 s\n}\n";
        assert_eq!(
            format(text).unwrap(),
            "task t {\n  lift c by in- 1 cm in 2 s\n}\n"
        );
    }

    #[test]
    fn crlf_files_stay_crlf_and_scripts_that_do_not_parse_are_refused() {
        assert_eq!(
            format("let a = 1 m\r\nlet b=a\r\n").unwrap(),
            "let a = 1 m\r\nlet b = a\r\n"
        );
        let errors = format("task t {\n  lift crate by\n}\n").unwrap_err();
        assert!(!errors.is_empty());
        assert_eq!(format("").unwrap(), "");
    }
}
