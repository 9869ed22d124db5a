//! Formatting a document with `duet fmt`'s engine: one edit that replaces
//! the whole text with its canonical layout, or none when it already is.

use super::analysis::Analysis;

/// The edits that format the document, or why it cannot be formatted.
pub fn edits(_a: &Analysis) -> Result<Vec<lsp_types::TextEdit>, String> {
    Err("formatting is not available".into())
}
