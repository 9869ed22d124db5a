//! The report room, above every level: it locates each level's findings in
//! the script, words them, and renders them for people (miette) and for
//! programs (JSON), so that every command prints the same kind of report.
//!
//! - [`finding`]: [`Finding`] gathers the span-free errors of each level
//!   ([`Error::Lang`], [`Error::Plan`]) and failures of duet itself
//!   ([`Error::Internal`]), each with its place in the script.
//! - [`present`]: the words of a finding, its miette form and its JSON form.
//! - `plan_wording`: the words of the plan's findings (Level II).
//! - [`schema`]: the JSON outputs' versions and JSON Schemas.
//! - [`render`] and [`Style`] (with the `cli` feature): miette's graphical
//!   handler, configured in one place.

pub mod compare;
mod compare_chart;
#[cfg(feature = "cli")]
mod draw;
pub mod finding;
pub mod fuzz;
pub mod html;
#[cfg(feature = "cli")]
pub mod mcap;
mod plan_wording;
pub mod present;
pub mod run_wording;
pub mod schema;
pub mod summary;
pub mod uncertainty;

#[cfg(feature = "cli")]
pub use draw::{Style, render};
pub use finding::{Error, Finding, Internal, sort};
pub use present::{Counts, JsonDiagnostic, JsonRelated, JsonReport, Report, SourceFile, to_json};

#[cfg(all(test, feature = "cli"))]
mod tests {
    use super::*;

    #[test]
    fn an_internal_failure_is_reported_apart_from_the_input() {
        let file = SourceFile::new("duet", "");
        let finding = Finding::internal("a plan step names no operation");
        let text = render(&Report::new(&file, &finding), Style::PLAIN);
        assert!(text.contains("duet::internal"), "{text}");
        assert!(
            text.contains("duet failed: a plan step names no operation"),
            "{text}"
        );
        assert!(text.contains("a bug in duet"), "{text}");
        assert_eq!(Counts::of(&[finding]).errors, 1);
    }
}
