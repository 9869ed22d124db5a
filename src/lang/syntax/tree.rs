//! The lossless view of a script: every byte of the source lies in exactly
//! one token, in order, and the tokens hang in a tree of the grammar's shape
//! (items, the entries of a block, clauses, expressions). The typed AST keeps
//! what a script means; this keeps how it is written — comments, line ends,
//! blanks, the spelling of every number — for the formatter, which must give
//! back everything a user wrote but the layout.
//!
//! It is built from the same grammar as the AST. Blanks, line ends and
//! comments are silent rules there, so pest gives no pairs for them: they are
//! what lies between two tokens, and the grammar lets nothing else lie there
//! (the one other byte outside every pair, the sign of a negated name or
//! group, is placed from its `neg` pair). A gap's trivia belongs to the node
//! whose children it separates: the blank lines and comments between two
//! steps are children of the task, a comment between a hole's `at` and its
//! `width` is a child of the hole.

use pest::Parser;
use pest::iterators::Pair;

use super::expr::split_quantity;
use super::grammar::{Rule, TaskParser};
use super::{body_split, invisible, nesting};
use crate::lang::ast::BinOp;
use crate::span::Span;

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TokenKind {
    /// A word the grammar reads as a keyword where it stands (`object`,
    /// `to`, `in`, `left`, ...).
    Keyword,
    /// A name, or the member of a named point (`crate` and `left` in
    /// `crate.left`).
    Name,
    /// A number as written, with its sign: `-0.90`, `1e-3`.
    Number,
    Unit,
    /// A quoted string, with its quotes and escapes as written.
    String,
    /// A binary operator.
    Op(BinOp),
    /// The sign of a negated name or group (`-x`, `-(a + b)`).
    Minus,
    Arrow,
    Equals,
    Comma,
    Dot,
    LParen,
    RParen,
    LBrace,
    RBrace,
    /// `#` to the end of its line, without the line end.
    Comment,
    /// `\n` or `\r\n`.
    LineEnd,
    /// Blanks and tabs.
    Blank,
    /// The byte-order mark at the start of the file.
    Bom,
    /// An item or a step that does not parse, as written.
    Broken,
}

impl TokenKind {
    /// Whether the token is layout or a comment rather than code.
    pub fn is_trivia(self) -> bool {
        matches!(
            self,
            TokenKind::Comment | TokenKind::LineEnd | TokenKind::Blank | TokenKind::Bom
        )
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

/// What a node is: the shapes of the grammar a layout is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeKind {
    /// The whole file.
    Script,
    /// `let NAME = VALUE` or `robot "FILE"`: an item of one line.
    Line,
    /// `object`, `fixture`, `controller`, `sensor`, `sim`, `uncertainty` or
    /// `task`: a header, `{`, its entries, `}`.
    Block,
    /// One property, shape, setting, range or step of a block.
    Entry,
    /// `width W` or `depth D` of a hole, after its `at`.
    Part,
    /// A clause of a step: `in 2 s`, `with force ramp ...`; and the time of
    /// a value of the real plant, `at 3 s`.
    Clause,
    Expr,
    /// `(x, y)` or `(e)`.
    Group,
    /// `-x` or `-(e)`.
    Neg,
    /// `exponential(alpha 4, m 2)`.
    Exponential,
    /// `alpha 4`.
    PathArg,
    /// `ramp F1 -> F2 over T`.
    Ramp,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Element {
    Node(Node),
    Token(Token),
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Node {
    pub kind: NodeKind,
    pub children: Vec<Element>,
}

impl Node {
    fn new(kind: NodeKind) -> Node {
        Node {
            kind,
            children: Vec::new(),
        }
    }

    /// Calls `f` on every token under the node, in source order.
    pub fn visit_tokens(&self, f: &mut impl FnMut(Token)) {
        for child in &self.children {
            match child {
                Element::Node(n) => n.visit_tokens(f),
                Element::Token(t) => f(*t),
            }
        }
    }

    /// Every token under the node, in source order.
    pub fn tokens(&self) -> Vec<Token> {
        let mut out = Vec::new();
        self.visit_tokens(&mut |t| out.push(t));
        out
    }
}

/// The lossless tree of a script. Its root is a [`NodeKind::Script`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tree {
    pub root: Node,
}

/// The lossless tree of `source`. Never panics; what does not parse is in
/// [`NodeKind::Broken`] nodes, and a text refused before parsing (nesting
/// too deep) is one broken token.
pub fn tree(source: &str) -> Tree {
    let whole = || {
        let mut root = Node::new(NodeKind::Script);
        if !source.is_empty() {
            root.children.push(Element::Token(Token {
                kind: TokenKind::Broken,
                span: Span::new(0, source.len()),
            }));
        }
        Tree { root }
    };
    if nesting::check_nesting(source).is_some() {
        return whole();
    }
    // The grammar reads invisible characters masked, at the same offsets.
    let masked = invisible::mask(source);
    let text = masked.as_deref().unwrap_or(source);
    let Some(script) = TaskParser::parse(Rule::script, text)
        .ok()
        .and_then(|mut p| p.next())
    else {
        return whole();
    };
    let mut builder = Builder {
        text,
        pos: 0,
        base: 0,
    };
    let mut root = Node::new(NodeKind::Script);
    builder.children(script, &mut root.children);
    builder.trivia(text.len(), &mut root.children);
    Tree { root }
}

/// How a grammar rule enters the tree.
enum Shape {
    Token(TokenKind),
    /// `+`, `-`, `*` or `/`.
    Op,
    Node(NodeKind),
    /// Its children stand in its parent's place.
    Transparent,
    /// A number and its unit.
    Quantity,
    /// A name, or a name and its member.
    Name,
    /// A task's body, parsed on its own as steps.
    Body,
    Skip,
}

fn shape(rule: Rule) -> Shape {
    use NodeKind as N;
    use TokenKind as T;
    match rule {
        Rule::let_item | Rule::robot_item => Shape::Node(N::Line),
        Rule::object_item
        | Rule::fixture_item
        | Rule::controller_item
        | Rule::sensor_item
        | Rule::sim_item
        | Rule::uncertainty_item
        | Rule::task_item => Shape::Node(N::Block),
        Rule::size_prop
        | Rule::mass_prop
        | Rule::at_prop
        | Rule::friction_prop
        | Rule::box_shape
        | Rule::hole_shape
        | Rule::setting
        | Rule::range_line
        | Rule::approach
        | Rule::grasp
        | Rule::lift
        | Rule::move_step
        | Rule::rotate_step
        | Rule::place
        | Rule::insert
        | Rule::release
        | Rule::retreat
        | Rule::wait
        | Rule::pick_and_place
        | Rule::pin_in_hole
        | Rule::rotate_translate => Shape::Node(N::Entry),
        Rule::width_prop | Rule::depth_prop => Shape::Node(N::Part),
        Rule::in_clause
        | Rule::rotate_clause
        | Rule::path_clause
        | Rule::force_clause
        | Rule::friction_clause
        | Rule::at_time => Shape::Node(N::Clause),
        Rule::expr => Shape::Node(N::Expr),
        Rule::group => Shape::Node(N::Group),
        Rule::neg => Shape::Node(N::Neg),
        Rule::exponential => Shape::Node(N::Exponential),
        Rule::path_arg => Shape::Node(N::PathArg),
        Rule::ramp => Shape::Node(N::Ramp),
        Rule::bad_item | Rule::bad_step => Shape::Token(T::Broken),
        Rule::script | Rule::steps | Rule::step => Shape::Transparent,
        Rule::task_body => Shape::Body,
        Rule::quantity => Shape::Quantity,
        Rule::name => Shape::Name,
        Rule::ident | Rule::task_name | Rule::block_name => Shape::Token(T::Name),
        Rule::string => Shape::Token(T::String),
        Rule::op => Shape::Op,
        Rule::lbrace => Shape::Token(T::LBrace),
        Rule::rbrace => Shape::Token(T::RBrace),
        Rule::lparen => Shape::Token(T::LParen),
        Rule::rparen => Shape::Token(T::RParen),
        Rule::comma => Shape::Token(T::Comma),
        Rule::equals => Shape::Token(T::Equals),
        Rule::arrow => Shape::Token(T::Arrow),
        Rule::EOI => Shape::Skip,
        // Keywords, the arms, and the rules that are only entry points.
        _ => Shape::Token(T::Keyword),
    }
}

struct Builder<'t> {
    /// The text pest read (the file, with invisible characters masked).
    text: &'t str,
    /// Where the tokens given so far end.
    pos: usize,
    /// Where the text being walked starts in the file (a task body is parsed
    /// on its own).
    base: usize,
}

impl Builder<'_> {
    /// The children of `pair`, appended to `out`.
    fn children(&mut self, pair: Pair<'_, Rule>, out: &mut Vec<Element>) {
        for child in pair.into_inner() {
            self.element(child, out);
        }
    }

    fn element(&mut self, pair: Pair<'_, Rule>, out: &mut Vec<Element>) {
        let (start, end) = (
            self.base + pair.as_span().start(),
            self.base + pair.as_span().end(),
        );
        match shape(pair.as_rule()) {
            Shape::Skip => {}
            Shape::Transparent => self.children(pair, out),
            Shape::Op => {
                let op = match pair.as_str() {
                    "+" => BinOp::Add,
                    "-" => BinOp::Sub,
                    "*" => BinOp::Mul,
                    _ => BinOp::Div,
                };
                self.token(TokenKind::Op(op), start, end, out);
            }
            Shape::Token(kind) => self.token(kind, start, end, out),
            Shape::Quantity => {
                let (number, unit) = split_quantity(pair.as_str());
                self.token(TokenKind::Number, start, start + number.len(), out);
                if let Some((at, unit)) = unit {
                    self.token(TokenKind::Unit, start + at, start + at + unit.len(), out);
                }
            }
            Shape::Name => {
                // Up to three words joined by points: `left.j2.friction`.
                let mut at = start;
                for (i, word) in pair.as_str().split('.').enumerate() {
                    if i > 0 {
                        self.token(TokenKind::Dot, at, at + 1, out);
                        at += 1;
                    }
                    self.token(TokenKind::Name, at, at + word.len(), out);
                    at += word.len();
                }
            }
            Shape::Body => self.body(pair.as_str(), start, out),
            Shape::Node(kind) => {
                // What lies before the node separates it from its siblings.
                self.trivia(start, out);
                let mut node = Node::new(kind);
                if kind == NodeKind::Neg {
                    self.token(TokenKind::Minus, start, start + 1, &mut node.children);
                }
                self.children(pair, &mut node.children);
                out.push(Element::Node(node));
            }
        }
    }

    /// The steps of a task body that starts at byte `start` of the file, as
    /// children of the task; a long one in two pieces at once, as the AST
    /// reads it.
    fn body(&mut self, body: &str, start: usize, out: &mut Vec<Element>) {
        let Some(split) = body_split(body) else {
            return self.steps(body, start, out);
        };
        let (first, second) = body.split_at(split);
        let text = self.text;
        let read_second = || {
            let mut builder = Builder {
                text,
                pos: start + split,
                base: 0,
            };
            let mut steps = Vec::new();
            builder.steps(second, start + split, &mut steps);
            (steps, builder.pos)
        };
        let (rest, pos) = std::thread::scope(|scope| {
            let other = std::thread::Builder::new().spawn_scoped(scope, read_second);
            self.steps(first, start, out);
            match other {
                Ok(handle) => match handle.join() {
                    Ok(rest) => rest,
                    Err(panic) => std::panic::resume_unwind(panic),
                },
                Err(_) => read_second(),
            }
        });
        // What ends the first piece, then the second, whose trailing trivia
        // is the task's like any.
        self.trivia(start + split, out);
        out.extend(rest);
        self.pos = pos;
    }

    /// The steps of `body`, which starts at byte `start` of the file.
    fn steps(&mut self, body: &str, start: usize, out: &mut Vec<Element>) {
        match TaskParser::parse(Rule::steps, body) {
            Ok(pairs) => {
                let outer = std::mem::replace(&mut self.base, start);
                for pair in pairs {
                    self.element(pair, out);
                }
                self.base = outer;
            }
            Err(_) => self.token(TokenKind::Broken, start, start + body.len(), out),
        }
    }

    /// A token at `start..end`, after the trivia before it.
    fn token(&mut self, kind: TokenKind, start: usize, end: usize, out: &mut Vec<Element>) {
        self.trivia(start, out);
        if end > start {
            out.push(Element::Token(Token {
                kind,
                span: Span::new(start, end),
            }));
        }
        self.pos = self.pos.max(end);
    }

    /// The trivia from the end of the last token up to `to`: blanks, line
    /// ends, comments and a leading byte-order mark, which is all the
    /// grammar lets stand between two tokens.
    fn trivia(&mut self, to: usize, out: &mut Vec<Element>) {
        let bytes = self.text.as_bytes();
        let to = to.min(bytes.len());
        while self.pos < to {
            let at = self.pos;
            let (kind, end) = match bytes[at] {
                b' ' | b'\t' => (
                    TokenKind::Blank,
                    at + run(&bytes[at..to], |b| b == b' ' || b == b'\t'),
                ),
                b'\n' => (TokenKind::LineEnd, at + 1),
                b'\r' if at + 1 < to && bytes[at + 1] == b'\n' => (TokenKind::LineEnd, at + 2),
                b'#' => {
                    // A comment ends before the line end, `\n` or `\r\n`.
                    let mut end = at + run(&bytes[at..to], |b| b != b'\n');
                    if end < to && end > at + 1 && bytes[end - 1] == b'\r' {
                        end -= 1;
                    }
                    (TokenKind::Comment, end)
                }
                _ if at == 0 && self.text.starts_with('\u{FEFF}') => (TokenKind::Bom, 3),
                // Never in a script the grammar read; kept, as written, up
                // to the next blank, line end or comment.
                _ => {
                    let first = self.text[at..].chars().next().map_or(1, char::len_utf8);
                    let end = (at + first).min(to);
                    let rest = run(&bytes[end..to], |b| !b" \t\r\n#".contains(&b));
                    (TokenKind::Broken, end + rest)
                }
            };
            out.push(Element::Token(Token {
                kind,
                span: Span::new(at, end),
            }));
            self.pos = end;
        }
    }
}

/// How many leading bytes of `bytes` satisfy `f`.
fn run(bytes: &[u8], f: impl Fn(u8) -> bool) -> usize {
    bytes.iter().position(|&b| !f(b)).unwrap_or(bytes.len())
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;

    fn kinds(source: &str) -> Vec<(TokenKind, &str)> {
        tree(source)
            .root
            .tokens()
            .into_iter()
            .map(|t| (t.kind, &source[t.span.range()]))
            .collect()
    }

    #[test]
    fn every_byte_is_in_one_token_in_order() {
        let texts = [
            "\u{FEFF}# head\r\n\nobject crate {  # c\n  size 8cm x 12 cm mass 0.5\tkg\n}\n",
            "let a = -(1 m + 2 m) * 3 # three\nlet b = crate.left - -x\n",
            "fixture socket {\n  hole at (0.4 m, -0.78 m) # top\n  # width next\n  width 5 cm\n depth 6 cm\n}",
            "task t {\n  # first\n\n  lift c by 1 cm in 2 s with force ramp 1 N -> 2 N over 1 s  # up\n  move c to p path exponential( alpha 4 , m 2 )\n}\n",
            "robot \"a#b.toml\" # the arm\nsim { step 1 ms control 1 kHz }",
            "object o { size 1 cm x 1 cm\n  oops\n}\nnot an item\n",
            "# only a comment with a lone \r inside",
            "",
        ];
        for text in texts {
            let rebuilt: String = tree(text)
                .root
                .tokens()
                .iter()
                .map(|t| &text[t.span.range()])
                .collect();
            assert_eq!(rebuilt, text);
        }
    }

    #[test]
    fn a_long_body_read_in_two_pieces_is_whole() {
        let line = "  wait 1 s  # a pause\n\n";
        let text = format!("task t {{\n{}  # last\n\n}}\n# after\n", line.repeat(4000));
        assert!(body_split(&text).is_some());
        let whole = tree(&text);
        let rebuilt: String = whole
            .root
            .tokens()
            .iter()
            .map(|t| &text[t.span.range()])
            .collect();
        assert_eq!(rebuilt, text);
        let Some(Element::Node(task)) = whole.root.children.first() else {
            panic!("a task first")
        };
        let steps = task
            .children
            .iter()
            .filter(|c| matches!(c, Element::Node(n) if n.kind == NodeKind::Entry))
            .count();
        assert_eq!(steps, 4000);
    }

    #[test]
    fn trivia_and_tokens_are_told_apart() {
        let k = kinds("let a = -x * 2cm # two\r\n");
        use TokenKind::*;
        assert_eq!(
            k,
            [
                (Keyword, "let"),
                (Blank, " "),
                (Name, "a"),
                (Blank, " "),
                (Equals, "="),
                (Blank, " "),
                (Minus, "-"),
                (Name, "x"),
                (Blank, " "),
                (Op(BinOp::Mul), "*"),
                (Blank, " "),
                (Number, "2"),
                (Unit, "cm"),
                (Blank, " "),
                (Comment, "# two"),
                (LineEnd, "\r\n"),
            ]
        );
        let k = kinds("\u{FEFF}task t {\n  wait 1 s # w\n}");
        assert_eq!(k[0], (Bom, "\u{FEFF}"));
        assert!(k.contains(&(Comment, "# w")));
        assert!(!k.iter().any(|(kind, _)| *kind == Broken));
    }

    #[test]
    fn comments_between_siblings_belong_to_their_parent() {
        let t = tree("task t {\n  wait 1 s\n  # between\n  wait 2 s\n}\n");
        let Some(Element::Node(task)) = t.root.children.first() else {
            panic!("a task first")
        };
        assert_eq!(task.kind, NodeKind::Block);
        let comment = task
            .children
            .iter()
            .position(|c| matches!(c, Element::Token(t) if t.kind == TokenKind::Comment));
        let entries: Vec<usize> = task
            .children
            .iter()
            .enumerate()
            .filter(|(_, c)| matches!(c, Element::Node(n) if n.kind == NodeKind::Entry))
            .map(|(i, _)| i)
            .collect();
        assert_eq!(entries.len(), 2);
        assert!(comment.is_some_and(|c| entries[0] < c && c < entries[1]));
    }
}
