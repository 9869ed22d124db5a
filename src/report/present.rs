//! Presenting findings: as miette reports (for people, drawn by
//! [`super::render`]) and as JSON (for editors and CI). Both read the same
//! data and the same wording.

use std::fmt;

use miette::{LabeledSpan, MietteError, MietteSpanContents, NamedSource, SourceCode, SpanContents};
use serde::Serialize;

use super::finding::{Error, Finding};
use super::plan_wording;
use crate::lang::diag::Severity;
use crate::lang::wording::{self, Wording, w};
use crate::span::LineIndex;

/// The words of a finding of any level.
pub(crate) fn describe(error: &Error) -> Wording {
    match error {
        Error::Lang(e) => wording::describe(e),
        Error::Plan(e) => plan_wording::describe(e),
        Error::Run(e) => super::run_wording::describe(&e.kind, e.time),
        Error::Internal(i) => w(
            format!("duet failed: {}", i.message),
            "",
            Some(
                "this is a bug in duet, not in the script; please report it with the script".into(),
            ),
        ),
    }
}

/// A script's text under the name it is reported with.
pub struct SourceFile {
    pub name: String,
    pub text: String,
    source: NamedSource<String>,
    lines: LineIndex,
}

impl SourceFile {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> SourceFile {
        let name = name.into();
        let text = text.into();
        SourceFile {
            source: NamedSource::new(name.clone(), text.clone()),
            lines: LineIndex::new(&text),
            name,
            text,
        }
    }

    /// 1-based line and column of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        self.lines.line_col(&self.text, offset)
    }

    pub fn line(&self, offset: usize) -> usize {
        self.lines.line(offset)
    }
}

/// The text as miette reads it, except that the place a report names in
/// its header (`[file:line:column]`, read with no lines of context) is
/// located by [`SourceFile::line_col`]: miette counts a column in bytes,
/// the JSON form and editors in characters.
impl SourceCode for SourceFile {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let contents = self
            .source
            .read_span(span, context_lines_before, context_lines_after)?;
        if context_lines_before > 0 {
            return Ok(contents);
        }
        let (line, column) = self.line_col(contents.span().offset());
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            contents.data(),
            *contents.span(),
            line - 1,
            column - 1,
            contents.line_count(),
        )))
    }
}

/// One finding with its source, as a `miette::Diagnostic`.
pub struct Report<'a> {
    file: &'a SourceFile,
    diagnostic: &'a Finding,
    wording: Wording,
}

impl<'a> Report<'a> {
    pub fn new(file: &'a SourceFile, diagnostic: &'a Finding) -> Report<'a> {
        Report {
            file,
            diagnostic,
            wording: describe(&diagnostic.error),
        }
    }
}

impl Report<'_> {
    /// A file that could not be read has no text to point into.
    fn has_source(&self) -> bool {
        !self.file.text.is_empty() || !self.diagnostic.span.is_empty()
    }
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Report")
            .field("diagnostic", self.diagnostic)
            .finish()
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.wording.message)
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diagnostic.error.code()))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diagnostic.severity() {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.wording
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.has_source().then_some(self.file as &dyn SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if !self.has_source() {
            return None;
        }
        let label = (!self.wording.label.is_empty()).then(|| self.wording.label.clone());
        let primary = LabeledSpan::new_primary_with_span(label, self.diagnostic.span);
        let related =
            self.diagnostic.related.iter().map(|r| {
                LabeledSpan::new_with_span(Some(wording::role(r.role).to_string()), r.span)
            });
        Some(Box::new(std::iter::once(primary).chain(related)))
    }
}

/// Counts of a list of diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub errors: usize,
    pub warnings: usize,
}

impl Counts {
    pub fn of(diagnostics: &[Finding]) -> Counts {
        let errors = diagnostics.iter().filter(|d| d.is_error()).count();
        Counts {
            errors,
            warnings: diagnostics.len() - errors,
        }
    }
}

impl fmt::Display for Counts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
        match (self.errors, self.warnings) {
            (0, 0) => write!(f, "no problems"),
            (e, 0) => write!(f, "{}", plural(e, "error")),
            (0, w) => write!(f, "{}", plural(w, "warning")),
            (e, w) => write!(f, "{} and {}", plural(e, "error"), plural(w, "warning")),
        }
    }
}

/// The JSON form of one diagnostic: a stable wire type for editors and CI.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct JsonDiagnostic {
    pub file: String,
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    pub label: String,
    pub help: Option<String>,
    /// 1-based line of the start of the span; `None` (`null`) for a finding
    /// at no place in its file (a robot file that cannot be read).
    pub line: Option<usize>,
    /// 1-based column (in characters) of the start of the span.
    pub column: Option<usize>,
    pub end_line: Option<usize>,
    pub end_column: Option<usize>,
    pub related: Vec<JsonRelated>,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct JsonRelated {
    pub line: usize,
    pub column: usize,
    pub label: &'static str,
}

/// A script's diagnostics: what `duet check --format json` prints, and
/// every command for a script that does not pass checking.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct JsonReport {
    pub diagnostics: Vec<JsonDiagnostic>,
    pub errors: usize,
    pub warnings: usize,
    /// `duet check`'s: the checked program's uncertainty set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<super::uncertainty::UncertaintyJson>,
}

impl super::schema::Output for JsonReport {
    const NAME: &'static str = "check";
    const SCHEMA_VERSION: u32 = 1;
}

impl JsonReport {
    /// Puts `first` (the robot file's own findings) before the script's,
    /// and counts them too.
    pub fn prepend(&mut self, first: &[JsonDiagnostic]) {
        self.diagnostics.splice(0..0, first.iter().cloned());
        let errors = |d: &&JsonDiagnostic| d.severity == Severity::Error;
        self.errors = self.diagnostics.iter().filter(errors).count();
        self.warnings = self.diagnostics.len() - self.errors;
    }
}

pub fn to_json(file: &SourceFile, diagnostics: &[Finding]) -> JsonReport {
    let counts = Counts::of(diagnostics);
    JsonReport {
        uncertainty: None,
        diagnostics: diagnostics
            .iter()
            .map(|d| {
                let wording = describe(&d.error);
                let (line, column) = file.line_col(d.span.start as usize);
                let (end_line, end_column) = file.line_col(d.span.end as usize);
                JsonDiagnostic {
                    file: file.name.clone(),
                    code: d.error.code(),
                    severity: d.severity(),
                    message: wording.message,
                    label: wording.label,
                    help: wording.help,
                    line: Some(line),
                    column: Some(column),
                    end_line: Some(end_line),
                    end_column: Some(end_column),
                    related: d
                        .related
                        .iter()
                        .map(|r| {
                            let (line, column) = file.line_col(r.span.start as usize);
                            JsonRelated {
                                line,
                                column,
                                label: wording::role(r.role),
                            }
                        })
                        .collect(),
                }
            })
            .collect(),
        errors: counts.errors,
        warnings: counts.warnings,
    }
}
