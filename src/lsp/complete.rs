//! Completion, from the half-typed line before the cursor and the item it
//! stands in: step keywords at the start of a step, object and fixture
//! names where a name belongs (`grasp `), the points of an object after
//! `crate.`, units after a number (only those of the dimension expected
//! there, where the keyword before the number tells it), clause keywords
//! after a whole step, and the keys of a settings block.

use lsp_types::{CompletionItem, CompletionItemKind};

use super::analysis::Analysis;
use super::lex::{Kind, Lexeme, lex};
use crate::lang::ast::{BlockKind, Item, StepKind, allowed_clauses};
use crate::lang::diag::NameKind;
use crate::lang::settings::{self, SpecKind};
use crate::lang::syntax::{self, ITEM_KEYWORDS, STEP_KEYWORDS};
use crate::lang::units::{Dim, UNIT_SYMBOLS, Unit};

/// The item the cursor stands in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place<'a> {
    Top,
    Task,
    Object,
    Fixture,
    Block(BlockKind, &'a str),
}

/// The completions at byte `offset`.
pub fn complete(a: &Analysis, offset: usize) -> Vec<CompletionItem> {
    let offset = offset.min(a.text.len());
    let line = a.lines.line_of(offset);
    let start = a.lines.line_range(&a.text, line).start.min(offset);
    let before = &a.text[start..offset];
    let mut lexemes = lex(before);
    if lexemes
        .iter()
        .any(|l| matches!(l.kind, Kind::Comment | Kind::String))
    {
        return Vec::new();
    }
    // The word being typed is replaced by the completion: leave it out.
    let typing = lexemes
        .last()
        .is_some_and(|l| l.end == before.len() && l.kind == Kind::Word);
    if typing {
        lexemes.pop();
    }
    let words: Vec<&str> = lexemes.iter().map(|l| &before[l.start..l.end]).collect();
    // `crate.` or `crate.le`: the points of `crate`.
    if let [.., base, "."] = words.as_slice() {
        return members(a, base);
    }
    let place = if words.first().is_some_and(|w| ITEM_KEYWORDS.contains(w)) {
        Place::Top
    } else {
        place(a, offset)
    };
    match place {
        Place::Top if words.is_empty() => keywords(ITEM_KEYWORDS),
        Place::Top => after_number(&words, &lexemes, None).unwrap_or_default(),
        Place::Task => in_step(
            a,
            &words,
            &lexemes,
            &before[..lexemes.last().map_or(0, |l| l.end)],
        ),
        Place::Object if words.is_empty() => keywords(&["size", "mass", "at", "friction"]),
        Place::Object => after_number(&words, &lexemes, None).unwrap_or_default(),
        Place::Fixture if words.is_empty() => keywords(&["box", "hole", "width", "depth"]),
        Place::Fixture => after_number(&words, &lexemes, Some(Dim::LENGTH)).unwrap_or_default(),
        Place::Block(kind, name) => in_block(kind, name, &words, &lexemes),
    }
}

/// The item that holds `offset`.
fn place(a: &Analysis, offset: usize) -> Place<'_> {
    let inside = |span: crate::span::Span| {
        let (s, e) = (span.start as usize, span.end as usize);
        // A block that ends with its `}` ends before it; one cut short by
        // a line that did not parse goes on to its end.
        let closed = a.text[..e.min(a.text.len())].ends_with('}');
        s < offset && (offset < e || (!closed && offset == e))
    };
    for d in &a.index.declarations {
        if inside(d.item) {
            return match d.kind {
                NameKind::Task => Place::Task,
                NameKind::Object => Place::Object,
                NameKind::Fixture => Place::Fixture,
                _ => Place::Top,
            };
        }
    }
    for b in &a.index.blocks {
        if inside(b.span) {
            return Place::Block(b.kind, &b.name);
        }
    }
    Place::Top
}

fn item(label: &str, kind: CompletionItemKind, detail: Option<String>) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail,
        ..CompletionItem::default()
    }
}

fn keywords(words: &[&str]) -> Vec<CompletionItem> {
    words
        .iter()
        .map(|w| item(w, CompletionItemKind::KEYWORD, None))
        .collect()
}

/// The declared names of the given kinds, first declarations only.
fn names(a: &Analysis, kinds: &[NameKind]) -> Vec<CompletionItem> {
    let mut out: Vec<CompletionItem> = Vec::new();
    for d in &a.index.declarations {
        if !kinds.contains(&d.kind) || out.iter().any(|c| c.label == d.name) {
            continue;
        }
        let (kind, detail) = match d.kind {
            NameKind::Object => (CompletionItemKind::CLASS, "object"),
            NameKind::Fixture => (CompletionItemKind::STRUCT, "fixture"),
            _ => (CompletionItemKind::VARIABLE, "value"),
        };
        out.push(item(&d.name, kind, Some(detail.to_string())));
    }
    out
}

fn members(a: &Analysis, base: &str) -> Vec<CompletionItem> {
    let (_, valid) = a.scene.member(base, "");
    valid
        .iter()
        .map(|m| {
            item(
                m,
                CompletionItemKind::FIELD,
                Some(format!("a point of `{base}`")),
            )
        })
        .collect()
}

/// The units of `dim` (every unit when it is not known), after a number;
/// `None` when the last word is not a number.
fn after_number(
    words: &[&str],
    lexemes: &[Lexeme],
    dim: Option<Dim>,
) -> Option<Vec<CompletionItem>> {
    if lexemes.last()?.kind != Kind::Number {
        return None;
    }
    let dim = dim.or_else(|| expected(words));
    let units = UNIT_SYMBOLS
        .split(' ')
        .filter_map(Unit::from_symbol)
        .filter(|u| dim.is_none_or(|d| u.dim() == d))
        .map(|u| {
            item(
                u.symbol(),
                CompletionItemKind::UNIT,
                Some(u.dim().describe()),
            )
        })
        .collect();
    Some(units)
}

/// The dimension a number stands for, from the word before it: `in 2`
/// is a duration, `(0.3` a length.
fn expected(words: &[&str]) -> Option<Dim> {
    let [.., before, _number] = words else {
        return None;
    };
    let step = words.first().copied().unwrap_or("");
    Some(match *before {
        "in" | "over" | "wait" => Dim::TIME,
        "by" if matches!(step, "rotate" | "rotate_translate") => Dim::ANGLE,
        "by" | "depth" | "width" | "size" | "x" | "at" | "(" | "," => Dim::LENGTH,
        "rotate" => Dim::ANGLE,
        "with" | "force" | "ramp" | "->" => Dim::FORCE,
        "mass" => Dim::MASS,
        "friction" | "alpha" | "m" | "beta" | "n" => Dim::PLAIN,
        _ => return None,
    })
}

/// Inside a task: `written` is the line up to the word being typed.
fn in_step(a: &Analysis, words: &[&str], lexemes: &[Lexeme], written: &str) -> Vec<CompletionItem> {
    let Some(&step) = words.first() else {
        return keywords(STEP_KEYWORDS);
    };
    let mut out = after_number(words, lexemes, None).unwrap_or_default();
    // A bare number where a quantity with a unit belongs wants its unit.
    if !out.is_empty() && expected(words).is_some_and(|d| d != Dim::PLAIN) {
        return out;
    }
    let object = [NameKind::Object];
    let last = words.last().copied().unwrap_or("");
    let takes_object = matches!(
        step,
        "grasp"
            | "lift"
            | "move"
            | "rotate"
            | "place"
            | "insert"
            | "release"
            | "pick_and_place"
            | "pin_in_hole"
            | "rotate_translate"
    );
    match (words.len(), last) {
        (1, _) if takes_object => return names(a, &object),
        (1, "approach" | "retreat") => return keywords(&["left", "right", "both"]),
        (_, "on") if step == "place" => {
            return names(a, &[NameKind::Fixture, NameKind::Object]);
        }
        (_, "into") => return names(a, &[NameKind::Fixture]),
        (_, "to" | "by" | "+" | "-" | "*" | "/" | "(" | ",") => {
            return names(a, &[NameKind::Value, NameKind::Object, NameKind::Fixture]);
        }
        (_, "path") => return keywords(&["quintic", "exponential"]),
        (_, "with") => out.extend(keywords(&["force"])),
        _ => {}
    }
    out.extend(clauses(written));
    out
}

/// The clauses a whole step may still take: those of its keyword it does
/// not have yet. Nothing when `written` is not a whole step.
fn clauses(written: &str) -> Vec<CompletionItem> {
    let script = format!("task t {{\n{}\n}}\n", written.trim());
    let parsed = syntax::parse(&script);
    if !parsed.diagnostics.is_empty() {
        return Vec::new();
    }
    let Some(Item::Task(t)) = parsed.script.items.first() else {
        return Vec::new();
    };
    let [step] = t.steps.as_slice() else {
        return Vec::new();
    };
    if step.kind == StepKind::Broken {
        return Vec::new();
    }
    let have: Vec<&str> = step.clauses.iter().map(|c| c.kind.name()).collect();
    let allowed = allowed_clauses(step.kind.keyword());
    allowed
        .iter()
        .filter(|c| !have.contains(c))
        .map(|c| item(c, CompletionItemKind::KEYWORD, Some("clause".into())))
        .collect()
}

fn in_block(
    kind: BlockKind,
    name: &str,
    words: &[&str],
    lexemes: &[Lexeme],
) -> Vec<CompletionItem> {
    let Some(spec) = settings::block(kind, name) else {
        return Vec::new();
    };
    let Some(&key) = words.first() else {
        let mut out: Vec<CompletionItem> = spec
            .settings
            .iter()
            .map(|r| {
                item(
                    r.key,
                    CompletionItemKind::PROPERTY,
                    Some(r.meaning.to_string()),
                )
            })
            .collect();
        if kind == BlockKind::Sim {
            out.push(item("actual", CompletionItemKind::KEYWORD, None));
        }
        return out;
    };
    let Some(row) = spec.settings.iter().find(|r| r.key == key) else {
        return after_number(words, lexemes, None).unwrap_or_default();
    };
    match row.kind {
        SpecKind::Choice { choices, .. } if words.len() == 1 => choices
            .iter()
            .map(|c| item(c, CompletionItemKind::ENUM_MEMBER, None))
            .collect(),
        SpecKind::Quantity { dim, .. } => {
            after_number(words, lexemes, Some(dim)).unwrap_or_default()
        }
        SpecKind::Choice { .. } => Vec::new(),
    }
}
