//! The outline of a script (fixtures, objects, values, settings blocks,
//! tasks with their steps) and its semantic tokens, so that an editor
//! without a grammar of its own still colours it: the syntax tree's tokens
//! by what they are, and the lexer's comments, strings, numbers and
//! keywords where the tree holds nothing (lines that did not parse).

use std::collections::HashMap;

use lsp_types::{
    DocumentSymbol, SemanticToken, SemanticTokenModifier, SemanticTokenType, SemanticTokensLegend,
    SymbolKind,
};

use super::analysis::Analysis;
use super::index::Token;
use super::lex::{Kind, lex};
use crate::lang::diag::NameKind;
use crate::lang::syntax;
use crate::span::Span;

/// The outline of the script, in the order written.
pub fn outline(a: &Analysis) -> Vec<DocumentSymbol> {
    let mut out: Vec<(Span, DocumentSymbol)> = Vec::new();
    let range = |span: Span| a.lines.range(&a.text, span);
    for d in &a.index.declarations {
        let kind = match d.kind {
            NameKind::Object => SymbolKind::CLASS,
            NameKind::Fixture => SymbolKind::STRUCT,
            NameKind::Task => SymbolKind::FUNCTION,
            _ => SymbolKind::CONSTANT,
        };
        let children = (d.kind == NameKind::Task).then(|| {
            a.index
                .steps
                .iter()
                .filter(|s| d.item.start <= s.span.start && s.span.end <= d.item.end)
                .map(|s| {
                    symbol(
                        step_text(a, s.span),
                        s.word,
                        SymbolKind::EVENT,
                        range(s.span),
                        range(s.keyword),
                        None,
                    )
                })
                .collect()
        });
        let detail = match d.kind {
            NameKind::Object => "object",
            NameKind::Fixture => "fixture",
            NameKind::Task => "task",
            _ => "let",
        };
        let item = range(d.item);
        let mut selection = range(d.span);
        if !(item.start <= selection.start && selection.end <= item.end) {
            selection = item;
        }
        out.push((
            d.item,
            symbol(d.name.clone(), detail, kind, item, selection, children),
        ));
    }
    for b in &a.index.blocks {
        let s = symbol(
            b.label.clone(),
            "settings",
            SymbolKind::NAMESPACE,
            range(b.span),
            range(b.keyword),
            None,
        );
        out.push((b.span, s));
    }
    out.sort_by_key(|(span, _)| span.start);
    out.into_iter().map(|(_, s)| s).collect()
}

/// The text of a step, on one line, for the outline.
fn step_text(a: &Analysis, span: Span) -> String {
    let text = a.text.get(span.range()).unwrap_or("");
    let one: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut cut: String = one.chars().take(80).collect();
    if cut.len() < one.len() {
        cut.push('…');
    }
    if cut.is_empty() { "step".into() } else { cut }
}

fn symbol(
    name: String,
    detail: &str,
    kind: SymbolKind,
    range: lsp_types::Range,
    selection_range: lsp_types::Range,
    children: Option<Vec<DocumentSymbol>>,
) -> DocumentSymbol {
    #[allow(deprecated)] // the field must be written; it is not used
    DocumentSymbol {
        name,
        detail: Some(detail.to_string()),
        kind,
        tags: None,
        deprecated: None,
        range,
        selection_range,
        children,
    }
}

/// The token types, in the order of the legend.
const TYPES: &[SemanticTokenType] = &[
    SemanticTokenType::KEYWORD,
    SemanticTokenType::VARIABLE,
    SemanticTokenType::CLASS,
    SemanticTokenType::STRUCT,
    SemanticTokenType::FUNCTION,
    SemanticTokenType::PROPERTY,
    SemanticTokenType::NUMBER,
    SemanticTokenType::TYPE,
    SemanticTokenType::COMMENT,
    SemanticTokenType::STRING,
    SemanticTokenType::ENUM_MEMBER,
    SemanticTokenType::NAMESPACE,
    SemanticTokenType::PARAMETER,
    SemanticTokenType::OPERATOR,
];

/// What a token is drawn as; the index into [`TYPES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
enum Colour {
    Keyword = 0,
    Value = 1,
    Object = 2,
    Fixture = 3,
    Task = 4,
    Property = 5,
    Number = 6,
    Unit = 7,
    Comment = 8,
    Text = 9,
    Choice = 10,
    Block = 11,
    Parameter = 12,
    Operator = 13,
}

/// The modifier bit of a declaration.
const DECLARATION: u32 = 1;

pub fn legend() -> SemanticTokensLegend {
    SemanticTokensLegend {
        token_types: TYPES.to_vec(),
        token_modifiers: vec![SemanticTokenModifier::DECLARATION],
    }
}

fn colour_of(kind: NameKind) -> Colour {
    match kind {
        NameKind::Object => Colour::Object,
        NameKind::Fixture => Colour::Fixture,
        NameKind::Task => Colour::Task,
        _ => Colour::Value,
    }
}

/// The semantic tokens of the whole script, encoded as the protocol asks
/// (each relative to the one before, in UTF-16 units).
pub fn tokens(a: &Analysis) -> Vec<SemanticToken> {
    let kinds: HashMap<&str, NameKind> = a
        .index
        .declarations
        .iter()
        .rev()
        .filter(|d| d.kind != NameKind::Task)
        .map(|d| (d.name.as_str(), d.kind))
        .collect();
    // The tree's tokens: (start, end, colour, modifiers).
    let mut found: Vec<(usize, usize, Colour, u32)> = Vec::new();
    for o in &a.index.tokens {
        let (s, e) = (o.span.start as usize, o.span.end as usize);
        let (colour, modifiers) = match &o.token {
            Token::Name {
                declares: Some(k), ..
            } => (colour_of(*k), DECLARATION),
            Token::Name { name, .. } => (
                kinds
                    .get(name.as_str())
                    .map_or(Colour::Value, |k| colour_of(*k)),
                0,
            ),
            Token::Member { .. } | Token::SettingKey { .. } => (Colour::Property, 0),
            Token::Number { .. } => {
                // The digits only: the unit is a token of its own.
                let text = a.text.get(s..e).unwrap_or("");
                let digits = lex(text)
                    .into_iter()
                    .find(|l| l.kind == Kind::Number)
                    .map_or(text.len(), |l| l.end);
                found.push((s, s + digits, Colour::Number, 0));
                continue;
            }
            Token::Unit(_) => (Colour::Unit, 0),
            Token::Choice => (Colour::Choice, 0),
            Token::BlockName => (Colour::Block, 0),
            Token::PathArg => (Colour::Parameter, 0),
            Token::Keyword => (Colour::Keyword, 0),
        };
        found.push((s, e, colour, modifiers));
    }
    found.sort_by_key(|t| t.0);
    // The lexer's, where the tree has none.
    let mut all = found.clone();
    let mut k = 0;
    for l in lex(&a.text) {
        while k < found.len() && found[k].1 <= l.start {
            k += 1;
        }
        if k < found.len() && found[k].0 < l.end {
            continue; // the tree knows it
        }
        let word = &a.text[l.start..l.end];
        let colour = match l.kind {
            Kind::Comment => Colour::Comment,
            Kind::String => Colour::Text,
            Kind::Number => Colour::Number,
            Kind::Word if syntax::is_keyword(word) => Colour::Keyword,
            Kind::Punct if matches!(word, "+" | "-" | "*" | "/" | "->" | "=") => Colour::Operator,
            _ => continue,
        };
        all.push((l.start, l.end, colour, 0));
    }
    all.sort_by_key(|t| t.0);
    encode(a, &all)
}

fn encode(a: &Analysis, tokens: &[(usize, usize, Colour, u32)]) -> Vec<SemanticToken> {
    let mut out = Vec::with_capacity(tokens.len());
    let (mut line, mut column) = (0u32, 0u32);
    let mut last_end = 0usize;
    for &(s, e, colour, modifiers) in tokens {
        if s < last_end || e <= s {
            continue; // overlapping or empty: the protocol takes neither
        }
        let at = a.lines.position(&a.text, s);
        let length: usize = a
            .text
            .get(s..e)
            .unwrap_or("")
            .chars()
            .map(char::len_utf16)
            .sum();
        out.push(SemanticToken {
            delta_line: at.line - line,
            delta_start: if at.line == line {
                at.character - column
            } else {
                at.character
            },
            length: length as u32,
            token_type: colour as u32,
            token_modifiers_bitset: modifiers,
        });
        (line, column) = (at.line, at.character);
        last_end = e;
    }
    out
}
