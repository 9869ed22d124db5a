//! The command line's `--set NAME=VALUE`, and `duet compare`'s `--set
//! NAME=V1,V2,...`: each argument is read as the script reads the line of
//! the same name. A setting of the real plant as `sim { actual NAME VALUE
//! }` is (`lang::actual`: `--set crate.mass=1.5kg`, `--set
//! "left.j2.disturbance=2Nm at 3s"`, `--set sensor.force.dropout=@3s`);
//! a setting of a block as `BLOCK { KEY VALUE }` is (`lang::settings`:
//! `--set vss.surface=40/s`, `--set computed_torque.force=planned`,
//! `--set sensor.force.filter=off`). A name that is both
//! (`sensor.force.noise`, `sensor.force.rate`) is the real plant's: the
//! script's block says what the planner and the controllers believe.

use std::ops::Range;

use super::actual::{self, PlantSpec, Written};
use super::ast::{Expr, ExprKind, Ident};
use super::consteval::{Eval, Names};
use super::diag::{self, Diagnostic, Error, Role, TimeProblem};
use super::settings::{self, BlockSpec, SettingSpec, SettingValue, SpecKind};
use super::suggest;
use super::syntax;
use crate::program::Program;
use crate::program::actual::{Actual, Given, Origin, RealPlant, Setting};
use crate::program::settings::Changed;
use crate::span::Span;

/// The `--set` arguments of a command as one text, each on its own line:
/// what the findings about them point into (reported as a source named
/// `--set`), so that a label stands under the bad part of the argument.
#[derive(Debug, Clone, Default)]
pub struct CommandLine {
    pub text: String,
    lines: Vec<Range<usize>>,
}

impl CommandLine {
    pub fn new(args: &[String]) -> CommandLine {
        let mut out = CommandLine::default();
        for a in args {
            let start = out.text.len();
            // A line break inside an argument would make two lines of it;
            // a blank keeps every offset.
            out.text.extend(
                a.chars()
                    .map(|c| if matches!(c, '\n' | '\r') { ' ' } else { c }),
            );
            out.lines.push(start..out.text.len());
            out.text.push('\n');
        }
        out
    }

    /// The argument of index `i`, as given (line breaks aside).
    pub fn argument(&self, i: usize) -> &str {
        self.lines.get(i).map_or("", |r| &self.text[r.clone()])
    }
}

/// What a `--set` names.
#[derive(Debug, Clone, Copy)]
enum Target {
    Plant(Setting, &'static PlantSpec),
    Block(&'static BlockSpec, &'static SettingSpec),
}

/// One argument read up to its `=`: what it names, its name as `--set`
/// writes it, where the name stands, and the range of the text after `=`.
struct Head {
    target: Target,
    name: String,
    span: Span,
    values: Range<usize>,
}

fn head(text: &str, line: Range<usize>, program: &Program, list: bool) -> Result<Head, Diagnostic> {
    let form = |span: Span| Diagnostic::new(Error::SetForm { list }, span);
    let whole = Span::new(line.start, line.end);
    let Some(eq) = text[line.clone()].find('=') else {
        return Err(form(whole));
    };
    let eq = line.start + eq;
    let name = match syntax::name_in(text, line.start..eq)? {
        Some(e) => e,
        None => return Err(form(Span::new(line.start, eq + 1))),
    };
    let Some(parts) = actual::name_parts(&name) else {
        return Err(form(name.span));
    };
    let target = match actual::read_name(&parts, program) {
        Ok((setting, spec)) => Target::Plant(setting, spec),
        Err(plant) => block_setting(&parts, plant)?,
    };
    let name = match target {
        Target::Plant(setting, _) => actual::name(setting, program),
        Target::Block(block, row) => format!("{}.{}", block.set_name(), row.key),
    };
    Ok(Head {
        target,
        name,
        span: name_span(&parts),
        values: eq + 1..line.end,
    })
}

fn name_span(parts: &[&Ident]) -> Span {
    match (parts.first(), parts.last()) {
        (Some(a), Some(b)) => a.span.to(b.span),
        _ => Span::default(),
    }
}

/// The block setting `parts` names (`vss.surface`, `sensor.force.filter`),
/// when it names no setting of the real plant (whose finding is `plant`):
/// a block's key it does not have is reported with the block's keys; a
/// name of no block keeps the plant's finding, with a block's name among
/// its suggestions.
fn block_setting(parts: &[&Ident], plant: Diagnostic) -> Result<Target, Diagnostic> {
    let (key, block_words) = match parts.split_last() {
        Some((key, words)) => (*key, words),
        None => return Err(plant),
    };
    let words: Vec<&str> = block_words.iter().map(|w| w.name.as_str()).collect();
    let Some(block) = BlockSpec::of_set_name(&words) else {
        return Err(with_block_suggestion(plant, &words));
    };
    match block.settings.iter().find(|r| r.key == key.name) {
        Some(row) => Ok(Target::Block(block, row)),
        None => {
            let mut valid: Vec<&'static str> = block.settings.iter().map(|r| r.key).collect();
            // The real sensor's setting of the block's name.
            if block.set_name() == "sensor.force" {
                valid.push("dropout");
            }
            let error = Error::UnknownSetting {
                block: block.label(),
                key: key.name.clone(),
                suggestion: suggest::closest(&key.name, valid.iter().copied()).map(str::to_string),
                valid,
            };
            Err(Diagnostic::new(error, key.span))
        }
    }
}

/// The plant's "unknown name" finding, suggesting a block's name when one
/// is closer than any of the plant's (`vs.surface`: `vss`).
fn with_block_suggestion(mut plant: Diagnostic, words: &[&str]) -> Diagnostic {
    if let Error::ActualOwner { name, suggestion } = plant.error.as_mut()
        && suggestion.is_none()
        && words.len() == 1
    {
        let blocks: Vec<String> = settings::BLOCKS.iter().map(|b| b.set_name()).collect();
        *suggestion = suggest::closest(name, blocks.iter().map(String::as_str)).map(str::to_string);
    }
    plant
}

/// The findings of an empty value.
fn empty(text: &str, range: &Range<usize>, list: bool) -> Option<Vec<Diagnostic>> {
    text[range.clone()].trim().is_empty().then(|| {
        let at = Span::new(range.start.saturating_sub(1), range.end);
        vec![Diagnostic::new(Error::SetForm { list }, at)]
    })
}

/// Runs `f` with an evaluator of no names (a command line has none).
fn evaluate<T>(f: impl FnOnce(&mut Eval<'_>) -> T) -> (T, Vec<Diagnostic>) {
    let names = Names::default();
    let mut diagnostics = Vec::new();
    let mut eval = Eval {
        names: &names,
        rects: &[],
        fixtures: &[],
        diagnostics: &mut diagnostics,
    };
    let out = f(&mut eval);
    (out, diagnostics)
}

/// The value in `text[range]` of a setting of the real plant of row
/// `spec` named `name`: its value and time, in SI units.
fn plant_value(
    text: &str,
    range: Range<usize>,
    spec: &PlantSpec,
    name: &str,
    list: bool,
) -> Result<(f64, Option<f64>), Vec<Diagnostic>> {
    if let Some(d) = empty(text, &range, list) {
        return Err(d);
    }
    let read = syntax::value_in(text, range).map_err(|d| vec![d])?;
    let written = Written {
        value: read.value.as_ref(),
        at: read.at.as_ref(),
        whole: read.span,
    };
    let missing = Error::SetForm { list };
    let (value, found) = evaluate(|e| actual::read_value(e, spec, name, &written, missing));
    match value {
        Some(v) => Ok(v),
        None if found.is_empty() => Err(vec![Diagnostic::new(Error::SetForm { list }, read.span)]),
        None => Err(found),
    }
}

/// The value in `text[range]` of the block setting of row `row`, named
/// `name`: read as the script's line `KEY VALUE` is.
fn block_value(
    text: &str,
    range: Range<usize>,
    row: &SettingSpec,
    name: &str,
    list: bool,
) -> Result<SettingValue, Vec<Diagnostic>> {
    if let Some(d) = empty(text, &range, list) {
        return Err(d);
    }
    let read = syntax::value_in(text, range).map_err(|d| vec![d])?;
    if let Some(at) = &read.at {
        let error = Error::ActualTime {
            name: name.to_string(),
            problem: TimeProblem::NotTaken,
        };
        return Err(vec![Diagnostic::new(error, at.keyword.to(at.time.span))]);
    }
    let Some(value) = read.value else {
        return Err(vec![Diagnostic::new(Error::SetForm { list }, read.span)]);
    };
    let word = match &value.kind {
        ExprKind::Name(i) => Some(i.name.as_str()),
        _ => None,
    };
    match row.kind {
        SpecKind::Quantity {
            word: Some((w, v)), ..
        } if word == Some(w) => Ok(SettingValue::Number(v)),
        SpecKind::Quantity { dim, bound, .. } => {
            let context = settings::context(row.key);
            let (v, found) = evaluate(|e| e.bounded(&value, dim, bound, context));
            match v {
                Some(v) => Ok(SettingValue::Number(v)),
                None if found.is_empty() => {
                    Err(vec![Diagnostic::new(Error::SetForm { list }, value.span)])
                }
                None => Err(found),
            }
        }
        SpecKind::Choice { choices, .. } => match choices.iter().find(|c| Some(**c) == word) {
            Some(c) => Ok(SettingValue::Choice(c)),
            None => Err(vec![unknown_choice(row, &value, choices)]),
        },
    }
}

fn unknown_choice(row: &SettingSpec, value: &Expr, valid: &'static [&'static str]) -> Diagnostic {
    let word = match &value.kind {
        ExprKind::Name(i) => i.name.clone(),
        _ => "this value".to_string(),
    };
    let error = Error::UnknownChoice {
        setting: row.key.to_string(),
        word,
        valid,
    };
    Diagnostic::new(error, value.span)
}

/// What the `--set` arguments of `duet run` say, in the order given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sets {
    /// Values of the real plant (after the script's `actual` lines, a later
    /// value of a setting replacing an earlier one).
    pub plant: Vec<Given>,
    /// Values of the settings blocks: what the planner, the coordinator
    /// and the controllers use in place of the script's.
    pub settings: Vec<Changed>,
}

impl Sets {
    /// `program` with the settings blocks' values of the command line in
    /// place of the script's (the real plant's are the run's:
    /// `program::actual::RealPlant`).
    pub fn apply(&self, program: &Program) -> Program {
        changed(program, &self.settings)
    }
}

/// `program` with `changes` made to its settings, in order.
pub fn changed(program: &Program, changes: &[Changed]) -> Program {
    let mut out = program.clone();
    out.settings = settings::changed(&program.settings, changes);
    out
}

/// `duet run --set NAME=VALUE`, each argument read as the script's line of
/// the name is, in the order given; or every finding about them, sorted.
pub fn read_sets(line: &CommandLine, program: &Program) -> Result<Sets, Vec<Diagnostic>> {
    let mut out = Sets::default();
    let mut found = Vec::new();
    let mut rates: Option<Span> = None;
    for (i, range) in line.lines.iter().enumerate() {
        let h = match head(&line.text, range.clone(), program, false) {
            Ok(h) => h,
            Err(d) => {
                found.push(d);
                continue;
            }
        };
        let values = h.values.clone();
        match h.target {
            Target::Plant(setting, spec) => {
                match plant_value(&line.text, values, spec, &h.name, false) {
                    Ok((value, at)) => out.plant.push(Given {
                        actual: Actual { setting, value, at },
                        origin: Origin::CommandLine(i),
                    }),
                    Err(d) => found.extend(d),
                }
            }
            Target::Block(block, row) => match block_value(&line.text, values, row, &h.name, false)
            {
                Ok(value) => {
                    if block.set_name() == "sim" {
                        rates = Some(Span::new(h.values.start, h.values.end));
                    }
                    out.settings.push(Changed {
                        believed: settings::value_of(&program.settings, row),
                        name: h.name,
                        value,
                        index: i,
                    });
                }
                Err(d) => found.extend(d),
            },
        }
    }
    if let Some(span) = rates
        && found.is_empty()
    {
        let changed = settings::changed(&program.settings, &out.settings);
        let errors = [
            settings::rate_error(&changed),
            super::steps::count_error(program, &changed.sim),
        ];
        found.extend(
            errors
                .into_iter()
                .flatten()
                .map(|e| Diagnostic::new(e, span)),
        );
    }
    finish(out, found)
}

/// The warnings for the values of `plant` (read from `line`) that put the
/// real plant outside `program`'s uncertainty set, each under its `--set`
/// argument (as `duet check` warns of a script's `actual` lines).
pub fn outside(
    line: &CommandLine,
    program: &Program,
    robot: &crate::robot::Robot,
    plant: &[Given],
) -> Vec<Diagnostic> {
    let real = RealPlant::resolve(program.actual.iter().chain(plant));
    program
        .uncertainty
        .outside(&real, program, robot)
        .into_iter()
        .filter_map(|o| {
            let Origin::CommandLine(i) = o.given.origin else {
                return None;
            };
            let range = line.lines.get(i)?;
            let error = super::real::outside_error(&o, program);
            Some(Diagnostic::new(error, Span::new(range.start, range.end)))
        })
        .collect()
}

/// One axis of `duet compare --set NAME=V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Its name, as `--set` writes it: `crate.mass`, `vss.surface`.
    pub name: String,
    /// Each value as written.
    pub texts: Vec<String>,
    pub values: AxisValues,
}

/// The values of an axis.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    /// Of a setting of the real plant: each value and its time, in SI
    /// units.
    Plant {
        setting: Setting,
        values: Vec<(f64, Option<f64>)>,
    },
    /// Of a settings block (what the planner and the controllers use):
    /// each value, and the script's.
    Settings {
        values: Vec<SettingValue>,
        believed: SettingValue,
    },
}

impl Axis {
    pub fn len(&self) -> usize {
        self.texts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.texts.is_empty()
    }

    /// The `i`-th value as written.
    pub fn text(&self, i: usize) -> &str {
        self.texts.get(i).map_or("", String::as_str)
    }

    /// The `i`-th value in SI units; `None` for a choice's word.
    pub fn si(&self, i: usize) -> Option<f64> {
        match &self.values {
            AxisValues::Plant { values, .. } => values.get(i).map(|v| v.0),
            AxisValues::Settings { values, .. } => match values.get(i) {
                Some(SettingValue::Number(v)) => Some(*v),
                _ => None,
            },
        }
    }

    /// Whether the axis changes what the planner and the controllers use
    /// (each of its values needs its own plan).
    pub fn is_settings(&self) -> bool {
        matches!(self.values, AxisValues::Settings { .. })
    }

    /// The `i`-th value, given by the `index`-th `--set`, of a setting of
    /// the real plant.
    pub fn given(&self, i: usize, index: usize) -> Option<Given> {
        let AxisValues::Plant { setting, values } = &self.values else {
            return None;
        };
        let &(value, at) = values.get(i)?;
        Some(Given {
            actual: Actual {
                setting: *setting,
                value,
                at,
            },
            origin: Origin::CommandLine(index),
        })
    }

    /// The `i`-th value, given by the `index`-th `--set`, of a settings
    /// block.
    pub fn changed(&self, i: usize, index: usize) -> Option<Changed> {
        let AxisValues::Settings { values, believed } = &self.values else {
            return None;
        };
        Some(Changed {
            name: self.name.clone(),
            value: *values.get(i)?,
            believed: *believed,
            index,
        })
    }
}

/// The axes of `duet compare --set NAME=V1,V2,...`, each value read as the
/// script's line of the name is; one setting may be given only once. Or
/// every finding about them, sorted.
pub fn read_axes(line: &CommandLine, program: &Program) -> Result<Vec<Axis>, Vec<Diagnostic>> {
    let mut axes: Vec<(Axis, Span)> = Vec::new();
    let mut found = Vec::new();
    let mut rates = Vec::new();
    for range in &line.lines {
        let h = match head(&line.text, range.clone(), program, true) {
            Ok(h) => h,
            Err(d) => {
                found.push(d);
                continue;
            }
        };
        if let Some((_, first)) = axes.iter().find(|(a, _)| a.name == h.name) {
            let error = Error::SetTwice { name: h.name };
            found.push(Diagnostic::new(error, h.span).with_related(*first, Role::FirstGiven));
            continue;
        }
        let mut texts = Vec::new();
        let mut plant = Vec::new();
        let mut block = Vec::new();
        let mut start = h.values.start;
        for piece in line.text[h.values.clone()].split(',') {
            let range = start..start + piece.len();
            start = range.end + 1;
            let span = Span::new(range.start, range.end);
            let read = match h.target {
                Target::Plant(_, spec) => {
                    plant_value(&line.text, range, spec, &h.name, true).map(|v| plant.push(v))
                }
                Target::Block(b, row) => {
                    block_value(&line.text, range, row, &h.name, true).map(|v| {
                        if b.set_name() == "sim" {
                            rates.push((row, v, span));
                        }
                        block.push(v)
                    })
                }
            };
            match read {
                Ok(()) => texts.push(piece.trim().to_string()),
                Err(d) => found.extend(d),
            }
        }
        let values = match h.target {
            Target::Plant(setting, _) => AxisValues::Plant {
                setting,
                values: plant,
            },
            Target::Block(_, row) => AxisValues::Settings {
                values: block,
                believed: settings::value_of(&program.settings, row),
            },
        };
        let axis = Axis {
            name: h.name,
            texts,
            values,
        };
        axes.push((axis, h.span));
    }
    // Each value of `sim.step` or `sim.control` must suit the script's
    // other rate (a grid of both is checked case by case when it runs).
    for (row, value, span) in rates {
        let mut s = program.settings;
        settings::set(&mut s, row, value);
        if let Some(error) = settings::rate_error(&s) {
            found.push(Diagnostic::new(error, span));
        }
    }
    finish(axes.into_iter().map(|(a, _)| a).collect(), found)
}

fn finish<T>(read: T, mut found: Vec<Diagnostic>) -> Result<T, Vec<Diagnostic>> {
    if found.is_empty() {
        Ok(read)
    } else {
        diag::sort(&mut found);
        Err(found)
    }
}
