//! Findings as the protocol's diagnostics: the code, the message and the
//! help line of `duet check --format json`, the label as the first related
//! place (at the finding's own span), and the finding's related spans after
//! it, with the words of their roles.

use lsp_types::{
    Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Uri,
};

use super::text::Lines;
use crate::lang::diag::Severity;
use crate::lang::wording;
use crate::report::Finding;

/// Most diagnostics published for one document; the rest are dropped (a
/// document of garbage can hold one per line).
pub const MAX_PUBLISHED: usize = 1000;

/// The protocol's form of one finding in `text`.
pub fn to_lsp(finding: &Finding, uri: &Uri, text: &str, lines: &Lines) -> Diagnostic {
    let words = crate::report::present::describe(&finding.error);
    let range = lines.range(text, finding.span);
    let at = |span| Location::new(uri.clone(), lines.range(text, span));
    let mut related = Vec::new();
    if !words.label.is_empty() {
        related.push(DiagnosticRelatedInformation {
            location: at(finding.span),
            message: words.label.clone(),
        });
    }
    related.extend(
        finding
            .related
            .iter()
            .map(|r| DiagnosticRelatedInformation {
                location: at(r.span),
                message: wording::role(r.role).to_string(),
            }),
    );
    let message = match &words.help {
        Some(help) => format!("{}\nhelp: {help}", words.message),
        None => words.message.clone(),
    };
    Diagnostic {
        range,
        severity: Some(match finding.severity() {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(finding.error.code().to_string())),
        code_description: None,
        source: Some("duet".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: Some(serde_json::json!({
            "label": words.label,
            "help": words.help,
        })),
    }
}

/// The protocol's diagnostics of `findings`, in their order, at most
/// [`MAX_PUBLISHED`].
pub fn all(findings: &[Finding], uri: &Uri, text: &str, lines: &Lines) -> Vec<Diagnostic> {
    findings
        .iter()
        .take(MAX_PUBLISHED)
        .map(|f| to_lsp(f, uri, text, lines))
        .collect()
}
