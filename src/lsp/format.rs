//! Formatting a document with `duet fmt`'s engine (`lang::format`): one
//! edit that replaces the whole text with its canonical layout, or none
//! when it is laid out so already. A script that does not parse is left as
//! it is, and the request says why.

use lsp_types::TextEdit;

use super::analysis::Analysis;
use crate::span::Span;

/// The edits that format the document, or why it cannot be formatted.
pub fn edits(a: &Analysis) -> Result<Vec<TextEdit>, String> {
    match crate::lang::format::format(&a.text) {
        Ok(formatted) if formatted == a.text => Ok(Vec::new()),
        Ok(formatted) => {
            let whole = a.lines.range(&a.text, Span::new(0, a.text.len()));
            Ok(vec![TextEdit::new(whole, formatted)])
        }
        Err(diagnostics) => {
            let first = diagnostics.iter().find(|d| d.is_error());
            let why = first.map_or_else(
                || "it does not parse".to_string(),
                |d| {
                    let words = crate::lang::wording::describe(&d.error);
                    let (line, column) = a.lines.line_column(&a.text, d.span.start as usize);
                    format!("line {line}, column {column}: {}", words.message)
                },
            );
            Err(format!(
                "the script is not formatted, for it has syntax errors: {why}"
            ))
        }
    }
}
