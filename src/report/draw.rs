//! Drawing findings for people: miette's graphical handler, configured in
//! one place so that `check`, `plan`, `model` and the golden tests all print the
//! same kind of report.

use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme};

/// How a report is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Style {
    /// ANSI colours on or off.
    pub color: bool,
    /// Line width the renderer wraps at.
    pub width: usize,
}

impl Style {
    /// The deterministic style of golden tests: unicode, no colour, 80 columns.
    pub const PLAIN: Style = Style {
        color: false,
        width: 80,
    };
}

/// Renders one diagnostic (with its source code, labels, help and related
/// diagnostics) to a string.
pub fn render(diagnostic: &dyn Diagnostic, style: Style) -> String {
    let theme = if style.color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(style.width)
        .with_context_lines(1);
    let mut out = String::new();
    if handler.render_report(&mut out, diagnostic).is_err() {
        // Writing into a String cannot fail; keep the message if it ever does.
        out = format!("{diagnostic}\n");
    }
    out
}
