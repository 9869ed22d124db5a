//! `duet schema summary|plan|check|compare`: prints the JSON Schema of an
//! output, generated from the types that are serialized into it
//! (`duet::report::schema`).

use duet::report::JsonReport;
use duet::report::compare::Comparison;
use duet::report::schema::schema;
use duet::report::summary::Summary;

use super::ExitStatus;
use super::plan::PlanJson;

#[derive(Debug, clap::Args)]
pub struct SchemaArgs {
    /// The output: summary.json and `duet run --format json` (`summary`),
    /// `duet plan --format json` (`plan`), `duet check --format json` and
    /// every command's rejected script (`check`), compare.json and `duet
    /// compare --format json` (`compare`).
    #[arg(value_enum)]
    pub output: SchemaOutput,
}

/// The JSON documents duet writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SchemaOutput {
    Summary,
    Plan,
    Check,
    Compare,
}

pub fn run(args: &SchemaArgs) -> ExitStatus {
    let schema = match args.output {
        SchemaOutput::Summary => schema::<Summary>(),
        SchemaOutput::Plan => schema::<PlanJson<'static>>(),
        SchemaOutput::Check => schema::<JsonReport>(),
        SchemaOutput::Compare => schema::<Comparison>(),
    };
    let text = serde_json::to_string_pretty(&schema).unwrap_or_default() + "\n";
    super::shell::write_stdout(text.as_bytes())
}
