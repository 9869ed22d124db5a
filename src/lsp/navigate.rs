//! Go to definition, find references and rename, for the names of values
//! (`let`), objects, fixtures and tasks: one namespace for the first three,
//! where the first declaration of a name is the one every use means.

use super::analysis::Analysis;
use super::index::{Declaration, Token};
use crate::lang::diag::NameKind;
use crate::lang::syntax;
use crate::lang::units::UNIT_SYMBOLS;
use crate::span::Span;

/// The declaration of the name at `offset` (the base's, on a member).
fn declaration_at(a: &Analysis, offset: usize) -> Option<&Declaration> {
    a.index.declaration_of(&a.index.at(offset)?.token)
}

/// Where the name at `offset` is declared.
pub fn definition(a: &Analysis, offset: usize) -> Option<Span> {
    declaration_at(a, offset).map(|d| d.span)
}

/// Every place the name at `offset` stands, its declarations among them
/// when `declarations` is set.
pub fn references(a: &Analysis, offset: usize, declarations: bool) -> Vec<Span> {
    let Some(decl) = declaration_at(a, offset) else {
        return Vec::new();
    };
    let decls: Vec<Span> = a
        .index
        .declarations
        .iter()
        .filter(|d| {
            d.name == decl.name && (d.kind == NameKind::Task) == (decl.kind == NameKind::Task)
        })
        .map(|d| d.span)
        .collect();
    a.index
        .occurrences(decl)
        .into_iter()
        .filter(|s| declarations || !decls.contains(s))
        .collect()
}

/// The name at `offset` that can be renamed, or why it cannot.
pub fn prepare_rename(a: &Analysis, offset: usize) -> Result<(Span, &Declaration), String> {
    let Some(o) = a.index.at(offset) else {
        return Err("there is no name here to rename".into());
    };
    match &o.token {
        Token::Name { name, .. } => match a.index.declaration_of(&o.token) {
            Some(d) => Ok((o.span, d)),
            None => Err(format!("`{name}` is not declared in this script")),
        },
        Token::Member { base, member } => Err(format!(
            "`{member}` is a point of `{base}`, not a name of the script"
        )),
        _ => Err("only the names of values, objects, fixtures and tasks can be renamed".into()),
    }
}

/// The spans to write `new_name` over to rename the name at `offset`
/// across the script, or why it cannot be renamed so.
pub fn rename(a: &Analysis, offset: usize, new_name: &str) -> Result<Vec<Span>, String> {
    let (_, decl) = prepare_rename(a, offset)?;
    if let Some(why) = refuse(new_name) {
        return Err(why);
    }
    let task = decl.kind == NameKind::Task;
    if new_name != decl.name
        && let Some(other) = a.index.declaration(new_name, task)
    {
        let (line, _) = a.lines.line_column(&a.text, other.span.start as usize);
        return Err(format!(
            "`{new_name}` is already the name of {} on line {line}",
            match other.kind {
                NameKind::Object => "an object",
                NameKind::Fixture => "a fixture",
                NameKind::Task => "a task",
                _ => "a value",
            },
        ));
    }
    Ok(a.index.occurrences(decl))
}

/// Why `name` cannot name anything, if it cannot.
fn refuse(name: &str) -> Option<String> {
    if !syntax::is_word(name) {
        return Some(format!(
            "`{name}` is not a name: a name is a letter or `_`, then letters, digits and `_`"
        ));
    }
    if syntax::is_keyword(name) || matches!(name, "left" | "right" | "both") {
        return Some(format!("`{name}` is a keyword of the language"));
    }
    if UNIT_SYMBOLS.split(' ').any(|u| u == name) {
        return Some(format!("`{name}` is a unit"));
    }
    None
}
