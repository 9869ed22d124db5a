//! From source text to the typed AST ([`super::ast`]). This is the only module
//! that sees pest: it runs the grammar in `grammar/task.pest`, walks the
//! `Pair`s once into AST nodes with small `Copy` spans, converts numbers
//! (with a spanned error when a literal is too large to be finite), and turns
//! pest's errors into diagnostics that name tokens the way a user writes them.
//!
//! A line that does not parse is swallowed by the grammar's recovery rules and
//! re-parsed here on its own to find the exact place and cause, so one pass
//! reports every syntax error in the file. `unreachable!` is used only for
//! shapes the grammar guarantees; everything a user can write returns a
//! diagnostic.
//!
//! Here: the builder of items, steps and clauses. `expr.rs` builds
//! expressions; `errors.rs` turns pest's errors into diagnostics;
//! `alone.rs` reads a name or a value out of another text (the command
//! line's `--set`); `tree.rs` gives the lossless view of a script (every
//! token, comment and blank, as written) that the formatter works from.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use pest::Parser;
use pest::iterators::{Pair, Pairs};

use super::ast::*;
use super::diag::{Diagnostic, Error, Found};
use super::suggest;
use crate::span::{Span, Spanned};

mod alone;
mod errors;
mod expr;
mod invisible;
mod nesting;
mod plant;
mod rules;
pub mod tree;

pub use alone::{name_in, value_in};
use expr::unescape;
use rules::{is_clause, is_step_keyword_rule, is_token};
pub use tree::{Tree, tree};

pub use errors::{ITEM_KEYWORDS, STEP_KEYWORDS};
use errors::{find_word, form_of, is_name, syntax_error};

/// Whether `word` reads as a name: a letter or `_`, then letters, digits
/// and `_` (keywords read as names too, by where they stand).
pub fn is_word(word: &str) -> bool {
    is_name(word) && !word.chars().any(invisible::is_invisible)
}

/// Whether `word` is one of the grammar's keywords (`task`, `to`, `with`,
/// `actual`, ...).
pub fn is_keyword(word: &str) -> bool {
    errors::is_keyword(word) || word == "actual"
}

/// The grammar, in a module of its own so that pest's `Rule` stays inside
/// this folder.
mod grammar {
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/task.pest"]
    pub struct TaskParser;
}

use grammar::{Rule, TaskParser};

/// The result of parsing: the tree of everything that parsed, and the syntax
/// errors of everything that did not.
#[derive(Debug, Clone, Default)]
pub struct Parsed {
    pub script: Script,
    pub diagnostics: Vec<Diagnostic>,
    /// The input was refused before parsing (nesting too deep): there is no
    /// tree to check.
    pub fatal: bool,
}

/// Parses a whole script. Never panics on any input.
pub fn parse(source: &str) -> Parsed {
    if let Some(d) = nesting::check_nesting(source) {
        return Parsed {
            script: Script::default(),
            diagnostics: vec![d],
            fatal: true,
        };
    }
    // Characters a reader cannot see are reported here, once each, and the
    // grammar reads a copy with them masked (the same offsets).
    let mut diagnostics = invisible::scan(source);
    let masked = invisible::mask(source);
    let text = masked.as_deref().unwrap_or(source);
    let mut builder = Builder {
        diagnostics: Vec::new(),
        base: 0,
        original: source,
        misplaced: Vec::new(),
    };
    let script = match TaskParser::parse(Rule::script, text) {
        Ok(mut pairs) => match pairs.next() {
            Some(script) => builder.script(script),
            None => Script::default(),
        },
        // The recovery rules accept any text, so this happens only when pest
        // itself gives up (its own stack or call limits).
        Err(e) => {
            builder
                .diagnostics
                .push(syntax_error(&e, text, 0, text.len()));
            Script::default()
        }
    };
    if masked.is_some() {
        for d in &mut builder.diagnostics {
            invisible::unmask(d, source);
        }
    }
    diagnostics.append(&mut builder.diagnostics);
    Parsed {
        script,
        diagnostics,
        fatal: false,
    }
}

struct Builder<'s> {
    diagnostics: Vec<Diagnostic>,
    /// Where in the file the text being built starts: a task body is parsed
    /// on its own (see `Builder::steps`), so pest's positions in it are
    /// shifted by this.
    base: usize,
    /// The file as written, where names are read: pest reads a copy with
    /// invisible characters masked, at the same offsets.
    original: &'s str,
    /// The `let`s found among a task's steps: each is an error, and each
    /// still defines its name (an item after the task's), so the steps
    /// that use it are not reported again.
    misplaced: Vec<Let>,
}

/// Task bodies at least this long (bytes) are read in two pieces at once.
const PARALLEL_BODY: usize = 64 * 1024;

/// Where a task body is split to be read in two pieces at once, if it is
/// long enough: just after the first line feed past its middle (a step is
/// one line, and a line feed always a character boundary).
fn body_split(body: &str) -> Option<usize> {
    let half = body.len() / 2;
    (body.len() >= PARALLEL_BODY)
        .then(|| body.as_bytes()[half..].iter().position(|&b| b == b'\n'))
        .flatten()
        .map(|i| half + i + 1)
}

impl Builder<'_> {
    /// The span of a pair without the whitespace and comments pest leaves at
    /// the end of a rule that ends in an optional or repeated part.
    fn span_of(&self, pair: &Pair<'_, Rule>) -> Span {
        let start = self.base + pair.as_span().start();
        Span::new(start, start + trimmed_len(pair.as_str()))
    }
}

/// The length of `text` without trailing blanks and comments. A `#` starts a
/// comment unless it is inside a string (strings are the only other place a
/// `#` can stand).
fn trimmed_len(text: &str) -> usize {
    let blank = [' ', '\t', '\r', '\n'];
    let mut t = text.trim_end_matches(blank);
    if !t.as_bytes().contains(&b'#') {
        return t.len();
    }
    loop {
        let line_start = t.rfind('\n').map_or(0, |i| i + 1);
        let mut in_string = false;
        let mut escaped = false;
        let mut comment = None;
        for (i, c) in t[line_start..].char_indices() {
            match c {
                _ if escaped => escaped = false,
                '\\' if in_string => escaped = true,
                '"' => in_string = !in_string,
                '#' if !in_string => {
                    comment = Some(line_start + i);
                    break;
                }
                _ => {}
            }
        }
        match comment {
            Some(i) => t = t[..i].trim_end_matches(blank),
            None => return t.len(),
        }
    }
}

impl Builder<'_> {
    /// The span of a token-like pair (an atomic rule: nothing trails it).
    fn leaf_span(&self, pair: &Pair<'_, Rule>) -> Span {
        let s = pair.as_span();
        Span::new(s.start(), s.end()).shifted(self.base)
    }
}

impl Builder<'_> {
    fn ident(&self, pair: Pair<'_, Rule>) -> Ident {
        let span = self.leaf_span(&pair);
        Ident {
            name: self.name_at(span),
            span,
        }
    }

    /// The name written at `span` of the file, without invisible characters.
    fn name_at(&self, span: Span) -> String {
        invisible::clean(&self.original[span.range()])
    }
}

/// The next child that is not punctuation or a keyword.
fn next_node<'i>(pairs: &mut Pairs<'i, Rule>) -> Option<Pair<'i, Rule>> {
    pairs.find(|p| !is_token(p.as_rule()))
}

impl Builder<'_> {
    /// A name. Keywords may name things: every name stands where the
    /// grammar expects one.
    fn name(&mut self, pair: Pair<'_, Rule>) -> Ident {
        self.ident(pair)
    }

    fn script(&mut self, pair: Pair<'_, Rule>) -> Script {
        let mut items = Vec::new();
        for p in pair.into_inner() {
            match p.as_rule() {
                Rule::EOI => {}
                Rule::bad_item => items.push(self.bad_item(&p)),
                _ => {
                    // An item whose value could not be built (a number too
                    // large, reported already) is kept as broken so its name
                    // stays known.
                    let fallback = self.broken_from(&p);
                    items.push(self.item(p).unwrap_or(Item::Broken(fallback)));
                    items.extend(self.misplaced.drain(..).map(Item::Let));
                }
            }
        }
        Script { items }
    }

    fn item(&mut self, pair: Pair<'_, Rule>) -> Option<Item> {
        let span = self.span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        Some(match rule {
            Rule::let_item => {
                let name = self.name(next_node(&mut inner)?);
                let value = self.expr(next_node(&mut inner)?)?;
                Item::Let(Let { name, value, span })
            }
            Rule::robot_item => {
                let string = next_node(&mut inner)?;
                let path_span = self.leaf_span(&string);
                // Between the quotes, as written.
                let inner = path_span.start as usize + 1..path_span.end as usize - 1;
                let text = self.original.get(inner).unwrap_or("");
                Item::Robot(RobotDecl {
                    path: Spanned::new(unescape(text), path_span),
                    span,
                })
            }
            Rule::object_item => {
                let name = self.name(next_node(&mut inner)?);
                let mut props = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    props.push(self.object_prop(p)?);
                }
                Item::Object(ObjectDecl { name, props, span })
            }
            Rule::fixture_item => {
                let name = self.name(next_node(&mut inner)?);
                let shape = self.fixture_shape(next_node(&mut inner)?)?;
                Item::Fixture(FixtureDecl { name, shape, span })
            }
            Rule::controller_item | Rule::sensor_item | Rule::sim_item => {
                let kind = match rule {
                    Rule::controller_item => BlockKind::Controller,
                    Rule::sensor_item => BlockKind::Sensor,
                    _ => BlockKind::Sim,
                };
                let keyword = self.leaf_span(&inner.next()?);
                let mut name = None;
                let mut settings = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    match p.as_rule() {
                        Rule::block_name => name = Some(self.ident(p)),
                        _ => {
                            let span = self.span_of(&p);
                            let mut kv = p.into_inner();
                            let key = self.name(kv.next()?);
                            let value = self.expr(kv.next()?)?;
                            let (mut then, mut at) = (None, None);
                            for p in kv {
                                match p.as_rule() {
                                    Rule::at_time => at = Some(self.at_time(p)?),
                                    _ => then = Some(self.expr(p)?),
                                }
                            }
                            settings.push(Setting {
                                key,
                                value,
                                then,
                                at,
                                span,
                            });
                        }
                    }
                }
                Item::Settings(SettingsBlock {
                    kind,
                    keyword,
                    name,
                    settings,
                    span,
                })
            }
            Rule::uncertainty_item => {
                let keyword = self.leaf_span(&inner.next()?);
                let mut ranges = Vec::new();
                for p in inner.filter(|p| p.as_rule() == Rule::range_line) {
                    ranges.push(self.range_line(p)?);
                }
                Item::Uncertainty(UncertaintyBlock {
                    keyword,
                    ranges,
                    span,
                })
            }
            Rule::task_item => {
                let name = self.name(next_node(&mut inner)?);
                let body = next_node(&mut inner)?;
                let start = self.base + body.as_span().start();
                let steps = self.task_body(body.as_str(), start);
                Item::Task(TaskDecl { name, steps, span })
            }
            _ => unreachable!("grammar: not an item: {rule:?}"),
        })
    }

    fn object_prop(&mut self, pair: Pair<'_, Rule>) -> Option<ObjectProp> {
        let span = self.span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = self.leaf_span(&inner.next()?);
        let kind = match rule {
            Rule::size_prop => ObjectPropKind::Size {
                width: self.expr(next_node(&mut inner)?)?,
                height: self.expr(next_node(&mut inner)?)?,
            },
            Rule::mass_prop => ObjectPropKind::Mass(self.expr(next_node(&mut inner)?)?),
            Rule::at_prop => ObjectPropKind::At(self.expr(next_node(&mut inner)?)?),
            Rule::friction_prop => ObjectPropKind::Friction(self.expr(next_node(&mut inner)?)?),
            _ => unreachable!("grammar: not an object property: {rule:?}"),
        };
        Some(ObjectProp {
            kind,
            keyword,
            span,
        })
    }

    fn fixture_shape(&mut self, pair: Pair<'_, Rule>) -> Option<FixtureShape> {
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        match rule {
            Rule::box_shape => Some(FixtureShape::Box {
                from: self.expr(next_node(&mut inner)?)?,
                to: self.expr(next_node(&mut inner)?)?,
            }),
            Rule::hole_shape => {
                let at = self.expr(next_node(&mut inner)?)?;
                let mut props = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    let kind = match p.as_rule() {
                        Rule::width_prop => HolePropKind::Width,
                        _ => HolePropKind::Depth,
                    };
                    let mut kv = p.into_inner();
                    let keyword = self.leaf_span(&kv.next()?);
                    let value = self.expr(next_node(&mut kv)?)?;
                    props.push(HoleProp {
                        kind,
                        keyword,
                        value,
                    });
                }
                Some(FixtureShape::Hole { at, props })
            }
            _ => unreachable!("grammar: not a fixture shape: {rule:?}"),
        }
    }

    fn step(&mut self, pair: Pair<'_, Rule>) -> Option<Step> {
        // `step` wraps exactly one concrete step rule.
        let pair = pair.into_inner().next()?;
        let span = self.span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = self.leaf_span(&inner.next()?);
        let mut nodes: Vec<Pair<'_, Rule>> = inner.filter(|p| !is_token(p.as_rule())).collect();
        // Clauses come last, after the fixed head of the step.
        let split = nodes
            .iter()
            .position(|p| is_clause(p.as_rule()))
            .unwrap_or(nodes.len());
        let clause_pairs = nodes.split_off(split);
        let mut head = nodes.into_iter();
        let kind = match rule {
            Rule::approach => StepKind::Approach {
                arms: self.arms(head.next()?),
                target: self.expr(head.next()?)?,
            },
            Rule::grasp => StepKind::Grasp {
                object: self.name(head.next()?),
                force: match head.next() {
                    Some(p) => Some(self.expr(p)?),
                    None => None,
                },
            },
            Rule::lift => StepKind::Lift {
                object: self.name(head.next()?),
                by: self.expr(head.next()?)?,
            },
            Rule::move_step => StepKind::Move {
                object: self.name(head.next()?),
                to: self.expr(head.next()?)?,
            },
            Rule::rotate_step => StepKind::Rotate {
                object: self.name(head.next()?),
                by: self.expr(head.next()?)?,
            },
            Rule::place => StepKind::Place {
                object: self.name(head.next()?),
                on: self.name(head.next()?),
            },
            Rule::insert => StepKind::Insert {
                object: self.name(head.next()?),
                into: self.name(head.next()?),
                depth: self.expr(head.next()?)?,
            },
            Rule::release => StepKind::Release {
                object: self.name(head.next()?),
            },
            Rule::retreat => StepKind::Retreat {
                arms: self.arms(head.next()?),
                by: match head.next() {
                    Some(p) => Some(self.expr(p)?),
                    None => None,
                },
            },
            Rule::wait => StepKind::Wait {
                time: self.expr(head.next()?)?,
            },
            Rule::pick_and_place => StepKind::PickAndPlace {
                object: self.name(head.next()?),
                to: self.expr(head.next()?)?,
            },
            Rule::pin_in_hole => StepKind::PinInHole {
                object: self.name(head.next()?),
                into: self.name(head.next()?),
                depth: self.expr(head.next()?)?,
            },
            Rule::rotate_translate => StepKind::RotateTranslate {
                object: self.name(head.next()?),
                to: self.expr(head.next()?)?,
                by: self.expr(head.next()?)?,
            },
            _ => unreachable!("grammar: not a step: {rule:?}"),
        };
        let mut clauses = Vec::new();
        for p in clause_pairs {
            clauses.push(self.clause(p)?);
        }
        Some(Step {
            kind,
            keyword,
            clauses,
            span,
        })
    }

    fn clause(&mut self, pair: Pair<'_, Rule>) -> Option<Clause> {
        let span = self.span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = self.leaf_span(&inner.next()?);
        let kind = match rule {
            Rule::in_clause => ClauseKind::In(self.expr(next_node(&mut inner)?)?),
            Rule::rotate_clause => ClauseKind::Rotate(self.expr(next_node(&mut inner)?)?),
            Rule::friction_clause => ClauseKind::Friction(self.expr(next_node(&mut inner)?)?),
            Rule::path_clause => {
                let p = inner.next()?;
                match p.as_rule() {
                    Rule::kw_quintic => ClauseKind::Path(PathSpec::Quintic),
                    _ => {
                        let mut args = Vec::new();
                        for arg in p.into_inner().filter(|a| a.as_rule() == Rule::path_arg) {
                            let mut kv = arg.into_inner();
                            let name = self.name(kv.next()?);
                            let value = self.expr(kv.next()?)?;
                            args.push(PathArg { name, value });
                        }
                        ClauseKind::Path(PathSpec::Exponential(args))
                    }
                }
            }
            Rule::force_clause => {
                let value = next_node(&mut inner)?;
                match value.as_rule() {
                    Rule::ramp => {
                        let mut r = value.into_inner();
                        let from = self.expr(next_node(&mut r)?)?;
                        let to = self.expr(next_node(&mut r)?)?;
                        let over = self.expr(next_node(&mut r)?)?;
                        ClauseKind::Force(ForceSpec::Ramp { from, to, over })
                    }
                    _ => ClauseKind::Force(ForceSpec::Constant(self.expr(value)?)),
                }
            }
            _ => unreachable!("grammar: not a clause: {rule:?}"),
        };
        Some(Clause {
            kind,
            keyword,
            span,
        })
    }

    /// Builds an expression; a literal that is not a finite number is reported
    /// and makes the whole expression (and so its item or step) unavailable.
    fn expr(&mut self, pair: Pair<'_, Rule>) -> Option<Expr> {
        match self.build_expr(pair) {
            Ok(e) => Some(e),
            Err(d) => {
                self.diagnostics.push(d);
                None
            }
        }
    }

    fn bad_item(&mut self, pair: &Pair<'_, Rule>) -> Item {
        let source = pair.get_input();
        let start = pair.as_span().start();
        let chunk = pair.as_str().trim_end();
        let span = Span::new(start, start + chunk.len());
        let d = match TaskParser::parse(Rule::item_alone, chunk) {
            Err(e) => syntax_error(&e, source, start, chunk.len()),
            // The item parses alone but not in place: what follows it on its
            // line is the problem.
            Ok(_) => Diagnostic::new(
                Error::Unexpected {
                    expected: vec!["the end of the line"],
                    found: Found::Token(chunk.to_string()),
                    form: form_of(chunk),
                },
                span,
            ),
        };
        self.diagnostics.push(d);
        let (keyword, name) = match TaskParser::parse(Rule::broken_head, chunk) {
            Ok(mut pairs) => {
                let mut inner = pairs.next().map(|p| p.into_inner()).into_iter().flatten();
                let keyword = inner.next().map(|k| k.as_str().to_string());
                let name = inner
                    .find(|p| matches!(p.as_rule(), Rule::ident | Rule::task_name))
                    .map(|p| {
                        let span = self.leaf_span(&p).shifted(start);
                        Ident {
                            name: self.name_at(span),
                            span,
                        }
                    });
                (keyword, name)
            }
            // A misspelt item keyword: the next word is still its name.
            Err(_) => {
                let mut words = chunk.split_whitespace();
                let first = words.next().unwrap_or("");
                let name = match suggest::closest(first, ITEM_KEYWORDS.iter().copied()) {
                    Some(_) => words.next().filter(|w| is_name(w)).map(|w| {
                        let span = find_word(chunk, w).shifted(start);
                        Ident {
                            name: self.name_at(span),
                            span,
                        }
                    }),
                    None => None,
                };
                (None, name)
            }
        };
        Item::Broken(BrokenItem {
            keyword,
            name,
            span,
        })
    }

    /// The steps of a task body that starts at byte `start` of the file. A
    /// long body is read in two pieces at once, split at a line break.
    fn task_body(&mut self, body: &str, start: usize) -> Vec<Step> {
        let Some(split) = body_split(body) else {
            return self.steps(body, start);
        };
        let (first, second) = body.split_at(split);
        let read_second = || {
            let mut builder = Builder {
                diagnostics: Vec::new(),
                base: 0,
                original: self.original,
                misplaced: Vec::new(),
            };
            let steps = builder.steps(second, start + split);
            (steps, (builder.diagnostics, builder.misplaced))
        };
        let (mut a, b) = std::thread::scope(|scope| {
            let other = std::thread::Builder::new().spawn_scoped(scope, read_second);
            let a = self.steps(first, start);
            let b = match other {
                Ok(handle) => match handle.join() {
                    Ok(b) => b,
                    Err(panic) => std::panic::resume_unwind(panic),
                },
                // No second thread to be had: read it here.
                Err(_) => read_second(),
            };
            (a, b)
        });
        a.extend(b.0);
        let (diagnostics, misplaced) = b.1;
        self.diagnostics.extend(diagnostics);
        self.misplaced.extend(misplaced);
        a
    }

    /// The steps in `text`, which starts at byte `start` of the file.
    fn steps(&mut self, text: &str, start: usize) -> Vec<Step> {
        let outer = std::mem::replace(&mut self.base, start);
        let mut steps = Vec::new();
        match TaskParser::parse(Rule::steps, text) {
            Ok(pairs) => {
                let inner = pairs.flatten().next().map(|p| p.into_inner());
                for p in inner.into_iter().flatten() {
                    match p.as_rule() {
                        Rule::bad_step => steps.push(self.bad_step(&p)),
                        Rule::step => {
                            let span = self.span_of(&p);
                            steps.push(self.step(p).unwrap_or(Step {
                                kind: StepKind::Broken,
                                keyword: Span::at(span.start as usize),
                                clauses: Vec::new(),
                                span,
                            }));
                        }
                        _ => {}
                    }
                }
            }
            Err(e) => {
                let mut d = syntax_error(&e, text, 0, text.len());
                d.span = d.span.shifted(start);
                self.diagnostics.push(d);
            }
        }
        self.base = outer;
        steps
    }

    fn bad_step(&mut self, pair: &Pair<'_, Rule>) -> Step {
        let at = pair.as_span().start();
        let line = pair.as_str().trim_end();
        let text = pair.get_input();
        let span = Span::new(at, at + line.len()).shifted(self.base);
        let is_let = line
            .strip_prefix("let")
            .is_some_and(|rest| rest.starts_with([' ', '\t']) || rest.is_empty());
        let mut d = match TaskParser::parse(Rule::step_alone, line) {
            Err(_) if is_let => Diagnostic::new(Error::LetInTask, Span::new(at, at + line.len())),
            Err(e) => syntax_error(&e, text, at, line.len()),
            Ok(_) => Diagnostic::new(
                Error::Unexpected {
                    expected: vec!["the end of the line"],
                    found: Found::Token(line.to_string()),
                    form: form_of(line),
                },
                Span::new(at, at + line.len()),
            ),
        };
        d.span = d.span.shifted(self.base);
        self.diagnostics.push(d);
        if is_let {
            self.misplaced_let(line, at);
        }
        Step {
            kind: StepKind::Broken,
            keyword: Span::at(span.start as usize),
            clauses: Vec::new(),
            span,
        }
    }
}

impl Builder<'_> {
    /// A `let` line at byte `at` of the text being built, kept when it
    /// reads as a whole `let` item.
    fn misplaced_let(&mut self, line: &str, at: usize) {
        let Ok(pairs) = TaskParser::parse(Rule::item_alone, line) else {
            return;
        };
        let Some(pair) = pairs.flatten().find(|p| p.as_rule() == Rule::let_item) else {
            return;
        };
        let base = self.base + at;
        let outer = std::mem::replace(&mut self.base, base);
        if let Some(Item::Let(l)) = self.item(pair) {
            self.misplaced.push(l);
        }
        self.base = outer;
    }

    /// The keyword and name of an item that parsed but could not be built.
    fn broken_from(&self, pair: &Pair<'_, Rule>) -> BrokenItem {
        let mut inner = pair.clone().into_inner();
        let keyword = inner.next().map(|k| k.as_str().to_string());
        let name = inner
            .find(|p| matches!(p.as_rule(), Rule::ident | Rule::task_name))
            .map(|p| self.ident(p));
        BrokenItem {
            keyword,
            name,
            span: self.span_of(pair),
        }
    }
}

impl Builder<'_> {
    fn arms(&self, pair: Pair<'_, Rule>) -> Spanned<Arms> {
        let arms = match pair.as_str() {
            "left" => Arms::Left,
            "right" => Arms::Right,
            _ => Arms::Both,
        };
        Spanned::new(arms, self.leaf_span(&pair))
    }
}

#[cfg(test)]
#[allow(clippy::panic, clippy::unwrap_used)]
mod tests {
    use super::expr::split_quantity;
    use super::*;

    #[test]
    fn trailing_blanks_and_comments_are_not_part_of_a_span() {
        assert_eq!(trimmed_len("wait 1 s  "), 8);
        assert_eq!(trimmed_len("wait 1 s  # pause\n  # more\n"), 8);
        assert_eq!(trimmed_len("robot \"a#b.toml\""), 16);
        assert_eq!(trimmed_len("robot \"a#b.toml\" # c"), 16);
        assert_eq!(trimmed_len("x {\n  # inside\n}"), 16);
    }

    #[test]
    fn quantities_split_into_number_and_unit() {
        assert_eq!(split_quantity("12"), ("12", None));
        assert_eq!(split_quantity("-0.9 m"), ("-0.9", Some((5, "m"))));
        assert_eq!(split_quantity("1e-3 s"), ("1e-3", Some((5, "s"))));
        assert_eq!(split_quantity("10 /s"), ("10", Some((3, "/s"))));
        assert_eq!(split_quantity("5cm"), ("5", Some((1, "cm"))));
        assert_eq!(split_quantity(".5\tkHz"), (".5", Some((3, "kHz"))));
    }

    #[test]
    fn operators_bind_by_precedence() {
        let p = parse("let a = 1 m + 2 m * 3 - 4 m / 2\ntask t {\n  wait 1 s\n}\n");
        assert!(p.diagnostics.is_empty());
        let Some(Item::Let(l)) = p.script.items.first() else {
            panic!("a let")
        };
        // ((1 + (2 * 3)) - (4 / 2))
        let ExprKind::Binary(BinOp::Sub, sum, quotient) = &l.value.kind else {
            panic!("subtraction at the top: {:?}", l.value.kind)
        };
        assert!(matches!(quotient.kind, ExprKind::Binary(BinOp::Div, ..)));
        let ExprKind::Binary(BinOp::Add, _, product) = &sum.kind else {
            panic!("addition on the left")
        };
        assert!(matches!(product.kind, ExprKind::Binary(BinOp::Mul, ..)));
    }
}
