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

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use pest::Parser;
use pest::iterators::{Pair, Pairs};

use super::ast::*;
use super::diag::{Diagnostic, Error, Found};
use super::limits;
use super::suggest;
use super::units::Unit;
use crate::span::{Span, Spanned};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/task.pest"]
struct TaskParser;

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
    if let Some(d) = limits::check_nesting(source) {
        return Parsed {
            script: Script::default(),
            diagnostics: vec![d],
            fatal: true,
        };
    }
    let mut builder = Builder {
        diagnostics: Vec::new(),
    };
    let script = match TaskParser::parse(Rule::script, source) {
        Ok(mut pairs) => match pairs.next() {
            Some(script) => builder.script(script),
            None => Script::default(),
        },
        // The recovery rules accept any text, so this happens only when pest
        // itself gives up (its own stack or call limits).
        Err(e) => {
            builder
                .diagnostics
                .push(syntax_error(&e, source, 0, source.len()));
            Script::default()
        }
    };
    Parsed {
        script,
        diagnostics: builder.diagnostics,
        fatal: false,
    }
}

struct Builder {
    diagnostics: Vec<Diagnostic>,
}

/// Task bodies at least this long (bytes) are read in two pieces at once.
const PARALLEL_BODY: usize = 64 * 1024;

thread_local! {
    /// Where in the file the text being built starts: a task body is parsed
    /// on its own (see `Builder::steps`), so pest's positions in it are
    /// shifted by this. Per thread, because bodies are built on two threads.
    static BASE: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

fn base() -> usize {
    BASE.with(|b| b.get())
}

/// The span of a pair without the whitespace and comments pest leaves at
/// the end of a rule that ends in an optional or repeated part.
fn span_of(pair: &Pair<'_, Rule>) -> Span {
    let start = base() + pair.as_span().start();
    Span::new(start, start + trimmed_len(pair.as_str()))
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

/// Whether a name is a reserved word (task and block names may be any word).
fn pair_is_reserved(id: &Ident) -> bool {
    is_keyword(&id.name)
}

/// The span of a token-like pair (an atomic rule: nothing trails it).
fn leaf_span(pair: &Pair<'_, Rule>) -> Span {
    let s = pair.as_span();
    Span::new(s.start(), s.end()).shifted(base())
}

fn ident(pair: Pair<'_, Rule>) -> Ident {
    Ident {
        name: pair.as_str().to_string(),
        span: leaf_span(&pair),
    }
}

/// The next child that is not punctuation or a keyword.
fn next_node<'i>(pairs: &mut Pairs<'i, Rule>) -> Option<Pair<'i, Rule>> {
    pairs.find(|p| !is_token(p.as_rule()))
}

fn is_token(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::lbrace
            | Rule::rbrace
            | Rule::lparen
            | Rule::rparen
            | Rule::comma
            | Rule::equals
            | Rule::arrow
            | Rule::EOI
    ) || is_keyword_rule(rule)
}

fn is_step_keyword_rule(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_approach
            | Rule::kw_grasp
            | Rule::kw_lift
            | Rule::kw_move
            | Rule::kw_rotate
            | Rule::kw_place
            | Rule::kw_insert
            | Rule::kw_release
            | Rule::kw_retreat
            | Rule::kw_wait
            | Rule::kw_pick_and_place
            | Rule::kw_pin_in_hole
            | Rule::kw_rotate_translate
    )
}

fn is_keyword_rule(rule: Rule) -> bool {
    is_step_keyword_rule(rule)
        || matches!(
            rule,
            Rule::kw_let
                | Rule::kw_robot
                | Rule::kw_object
                | Rule::kw_fixture
                | Rule::kw_controller
                | Rule::kw_sensor
                | Rule::kw_sim
                | Rule::kw_task
                | Rule::kw_to
                | Rule::kw_in
                | Rule::kw_into
                | Rule::kw_with
                | Rule::kw_by
                | Rule::kw_on
                | Rule::kw_depth
                | Rule::kw_friction
                | Rule::kw_path
                | Rule::kw_force
                | Rule::kw_ramp
                | Rule::kw_over
                | Rule::kw_x
                | Rule::kw_from
                | Rule::kw_at
                | Rule::kw_size
                | Rule::kw_mass
                | Rule::kw_box
                | Rule::kw_hole
                | Rule::kw_width
                | Rule::kw_quintic
                | Rule::kw_exponential
        )
}

impl Builder {
    /// A name; keywords are refused (and reported) but kept, so that the
    /// rest of the item is still checked.
    fn name(&mut self, pair: Pair<'_, Rule>) -> Ident {
        let reservable = pair.as_rule() == Rule::ident;
        let id = ident(pair);
        if reservable && pair_is_reserved(&id) {
            self.diagnostics.push(Diagnostic::new(
                Error::KeywordAsName {
                    word: id.name.clone(),
                },
                id.span,
            ));
        }
        id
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
                    let fallback = broken_from(&p);
                    items.push(self.item(p).unwrap_or(Item::Broken(fallback)));
                }
            }
        }
        Script { items }
    }

    fn item(&mut self, pair: Pair<'_, Rule>) -> Option<Item> {
        let span = span_of(&pair);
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
                let path_span = leaf_span(&string);
                let text = string.into_inner().next().map(|p| p.as_str()).unwrap_or("");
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
                let keyword = leaf_span(&inner.next()?);
                let mut name = None;
                let mut settings = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    match p.as_rule() {
                        Rule::block_name => name = Some(ident(p)),
                        _ => {
                            let span = span_of(&p);
                            let mut kv = p.into_inner();
                            let key = self.name(kv.next()?);
                            let value = self.expr(kv.next()?)?;
                            settings.push(Setting { key, value, span });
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
            Rule::task_item => {
                let name = self.name(next_node(&mut inner)?);
                let body = next_node(&mut inner)?;
                let start = base() + body.as_span().start();
                let steps = self.task_body(body.as_str(), start);
                Item::Task(TaskDecl { name, steps, span })
            }
            _ => unreachable!("grammar: not an item: {rule:?}"),
        })
    }

    fn object_prop(&mut self, pair: Pair<'_, Rule>) -> Option<ObjectProp> {
        let span = span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = leaf_span(&inner.next()?);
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
                    let keyword = leaf_span(&kv.next()?);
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
        let span = span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = leaf_span(&inner.next()?);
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
                arms: arms(head.next()?),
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
                arms: arms(head.next()?),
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
        let span = span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = leaf_span(&inner.next()?);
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
        match build_expr(pair) {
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
                    .map(|p| Ident {
                        name: p.as_str().to_string(),
                        span: leaf_span(&p).shifted(start),
                    });
                (keyword, name)
            }
            // A misspelt item keyword: the next word is still its name.
            Err(_) => {
                let mut words = chunk.split_whitespace();
                let first = words.next().unwrap_or("");
                let name = match suggest::closest(first, ITEM_KEYWORDS.iter().copied()) {
                    Some(_) => words.next().filter(|w| is_name(w)).map(|w| Ident {
                        name: w.to_string(),
                        span: find_word(chunk, w).shifted(start),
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
        // Split just after a line feed, which is always a character boundary.
        let half = body.len() / 2;
        let split = (body.len() >= PARALLEL_BODY)
            .then(|| body.as_bytes()[half..].iter().position(|&b| b == b'\n'))
            .flatten()
            .map(|i| half + i + 1);
        let Some(split) = split else {
            return self.steps(body, start);
        };
        let (first, second) = body.split_at(split);
        let read_second = || {
            let mut builder = Builder {
                diagnostics: Vec::new(),
            };
            let steps = builder.steps(second, start + split);
            (steps, builder.diagnostics)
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
        self.diagnostics.extend(b.1);
        a
    }

    /// The steps in `text`, which starts at byte `start` of the file.
    fn steps(&mut self, text: &str, start: usize) -> Vec<Step> {
        let outer = BASE.with(|b| b.replace(start));
        let mut steps = Vec::new();
        match TaskParser::parse(Rule::steps, text) {
            Ok(pairs) => {
                let inner = pairs.flatten().next().map(|p| p.into_inner());
                for p in inner.into_iter().flatten() {
                    match p.as_rule() {
                        Rule::bad_step => steps.push(self.bad_step(&p)),
                        Rule::step => {
                            let span = span_of(&p);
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
        BASE.with(|b| b.set(outer));
        steps
    }

    fn bad_step(&mut self, pair: &Pair<'_, Rule>) -> Step {
        let at = pair.as_span().start();
        let line = pair.as_str().trim_end();
        let text = pair.get_input();
        let span = Span::new(at, at + line.len()).shifted(base());
        let mut d = match TaskParser::parse(Rule::step_alone, line) {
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
        d.span = d.span.shifted(base());
        self.diagnostics.push(d);
        Step {
            kind: StepKind::Broken,
            keyword: Span::at(span.start as usize),
            clauses: Vec::new(),
            span,
        }
    }
}

/// The keyword and name of an item that parsed but could not be built.
fn broken_from(pair: &Pair<'_, Rule>) -> BrokenItem {
    let mut inner = pair.clone().into_inner();
    let keyword = inner.next().map(|k| k.as_str().to_string());
    let name = inner
        .find(|p| matches!(p.as_rule(), Rule::ident | Rule::task_name))
        .map(ident);
    BrokenItem {
        keyword,
        name,
        span: span_of(pair),
    }
}

fn is_clause(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::in_clause
            | Rule::rotate_clause
            | Rule::path_clause
            | Rule::force_clause
            | Rule::friction_clause
    )
}

fn arms(pair: Pair<'_, Rule>) -> Spanned<Arms> {
    let arms = match pair.as_str() {
        "left" => Arms::Left,
        "right" => Arms::Right,
        _ => Arms::Both,
    };
    Spanned::new(arms, leaf_span(&pair))
}

fn unescape(text: &str) -> String {
    text.replace("\\\"", "\"").replace("\\\\", "\\")
}

fn primary(pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
    let span = span_of(&pair);
    let rule = pair.as_rule();
    let kind = match rule {
        Rule::quantity => {
            let (number, unit) = split_quantity(pair.as_str());
            let start = span.start as usize;
            let number_span = Span::new(start, start + number.len());
            let value: f64 = number
                .parse()
                .map_err(|_| Diagnostic::new(Error::NumberNotFinite, number_span))?;
            if !value.is_finite() {
                return Err(Diagnostic::new(Error::NumberNotFinite, number_span));
            }
            let unit = match unit {
                Some((at, symbol)) => {
                    let unit_span = Span::new(start + at, start + at + symbol.len());
                    let unit = Unit::from_symbol(symbol).ok_or_else(|| {
                        Diagnostic::new(
                            Error::UnknownUnit {
                                word: symbol.to_string(),
                                suggestion: None,
                            },
                            unit_span,
                        )
                    })?;
                    Some(Spanned::new(unit, unit_span))
                }
                None => None,
            };
            ExprKind::Number { value, unit }
        }
        Rule::group => {
            let mut inner = pair.into_inner().filter(|p| p.as_rule() == Rule::expr);
            let Some(first) = inner.next() else {
                unreachable!("grammar: parentheses hold an expression")
            };
            match inner.next() {
                Some(second) => {
                    ExprKind::Point(Box::new(build_expr(first)?), Box::new(build_expr(second)?))
                }
                None => return build_expr(first).map(|e| Expr { span, ..e }),
            }
        }
        Rule::name => {
            let text = pair.as_str();
            let start = span.start as usize;
            let (base, member) = match text.split_once('.') {
                Some((b, m)) => (b, Some(m)),
                None => (text, None),
            };
            let base = Ident {
                name: base.to_string(),
                span: Span::new(start, start + base.len()),
            };
            if pair_is_reserved(&base) {
                let word = base.name.clone();
                return Err(Diagnostic::new(Error::KeywordAsName { word }, base.span));
            }
            match member {
                Some(m) => {
                    let at = start + base.name.len() + 1;
                    ExprKind::Anchor {
                        base,
                        member: Ident {
                            name: m.to_string(),
                            span: Span::new(at, at + m.len()),
                        },
                    }
                }
                None => ExprKind::Name(base),
            }
        }
        Rule::neg => {
            let Some(inner) = pair.into_inner().next() else {
                unreachable!("grammar: a minus sign has an operand")
            };
            ExprKind::Neg(Box::new(primary(inner)?))
        }
        _ => unreachable!("grammar: not a primary: {rule:?}"),
    };
    Ok(Expr { kind, span })
}

/// Splits the text of a `quantity` into its number and, if written, its
/// unit with the unit's offset (the grammar guarantees the shape).
fn split_quantity(text: &str) -> (&str, Option<(usize, &str)>) {
    let b = text.as_bytes();
    let mut i = usize::from(b.first() == Some(&b'-'));
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    // An exponent: e, an optional sign, digits.
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let rest = &text[i..];
    let unit = rest.trim_start_matches([' ', '\t']);
    if unit.is_empty() {
        (&text[..i], None)
    } else {
        (&text[..i], Some((text.len() - unit.len(), unit)))
    }
}

/// Orders the flat list `primary (op primary)*` of an `expr` pair by
/// precedence: `*` and `/` before `+` and `-`, each left to right. Nesting
/// depth is bounded by `limits::check_nesting`, which runs before pest.
fn build_expr(pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
    fn join(op: BinOp, l: Expr, r: Expr) -> Expr {
        Expr {
            span: l.span.to(r.span),
            kind: ExprKind::Binary(op, Box::new(l), Box::new(r)),
        }
    }
    // Operators and operands alternate; evaluation recurses once per operator.
    let span = span_of(&pair);
    let mut parts = pair.into_inner();
    if parts.len() > 2 * limits::MAX_OPERATORS + 1 {
        let limit = limits::MAX_OPERATORS;
        return Err(Diagnostic::new(Error::ExpressionTooLong { limit }, span));
    }
    let Some(first) = parts.next() else {
        unreachable!("grammar: an expression has a first operand")
    };
    // `product` is the run of `*` and `/` being built; `sum` what comes
    // before it, with the `+` or `-` that joins them.
    let mut product = primary(first)?;
    let mut sum: Option<(Expr, BinOp)> = None;
    while let (Some(op), Some(operand)) = (parts.next(), parts.next()) {
        let rhs = primary(operand)?;
        let op = match op.as_str() {
            "+" => BinOp::Add,
            "-" => BinOp::Sub,
            "*" => BinOp::Mul,
            _ => BinOp::Div,
        };
        match op {
            BinOp::Mul | BinOp::Div => product = join(op, product, rhs),
            BinOp::Add | BinOp::Sub => {
                let left = match sum.take() {
                    Some((l, lop)) => join(lop, l, product),
                    None => product,
                };
                sum = Some((left, op));
                product = rhs;
            }
        }
    }
    Ok(match sum {
        Some((l, op)) => join(op, l, product),
        None => product,
    })
}

// ---------------------------------------------------------------- errors

/// How a rule is named in "expected ..." (pest's `renamed_rules`). `None`
/// hides rules a user would not think of at that point.
fn token_name(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::item_alone | Rule::script => "an item (`object`, `fixture`, `task`, `let`, ...)",
        Rule::step | Rule::step_alone | Rule::steps => "a step",
        Rule::expr => "a value",
        Rule::ident | Rule::task_name | Rule::block_name => "a name",
        Rule::name => "a value",
        Rule::unit => "a unit",
        Rule::number | Rule::quantity => "a number",
        Rule::string => "a quoted file path",
        Rule::arms => "`left`, `right` or `both`",
        Rule::object_item => "an object",
        Rule::size_prop => "`size`",
        Rule::mass_prop => "`mass`",
        Rule::at_prop => "`at`",
        Rule::friction_prop | Rule::friction_clause => "`friction`",
        Rule::box_shape => "`box`",
        Rule::hole_shape => "`hole`",
        Rule::width_prop => "`width`",
        Rule::depth_prop => "`depth`",
        Rule::setting => "a setting",
        Rule::in_clause => "`in`",
        Rule::rotate_clause => "`rotate`",
        Rule::path_clause => "`path`",
        Rule::force_clause => "`with force`",
        Rule::exponential => "`exponential(...)`",
        Rule::path_arg => "a path parameter such as `alpha 4`",
        Rule::ramp => "`ramp`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::comma => "`,`",
        Rule::equals => "`=`",
        Rule::arrow => "`->`",
        Rule::EOI => "the end of the line",
        Rule::op | Rule::neg => return None,
        other => {
            let name = format!("{other:?}");
            return name.strip_prefix("kw_").map(keyword_name);
        }
    })
}

/// Keyword rule names as `` `keyword` ``, interned for the `&'static str` list.
fn keyword_name(kw: &str) -> &'static str {
    KEYWORD_NAMES
        .iter()
        .find(|(k, _)| *k == kw)
        .map(|(_, n)| *n)
        .unwrap_or("a keyword")
}

const KEYWORD_NAMES: &[(&str, &str)] = &[
    ("let", "`let`"),
    ("robot", "`robot`"),
    ("object", "`object`"),
    ("fixture", "`fixture`"),
    ("controller", "`controller`"),
    ("sensor", "`sensor`"),
    ("sim", "`sim`"),
    ("task", "`task`"),
    ("approach", "`approach`"),
    ("grasp", "`grasp`"),
    ("lift", "`lift`"),
    ("move", "`move`"),
    ("rotate", "`rotate`"),
    ("place", "`place`"),
    ("insert", "`insert`"),
    ("release", "`release`"),
    ("retreat", "`retreat`"),
    ("wait", "`wait`"),
    ("pick_and_place", "`pick_and_place`"),
    ("pin_in_hole", "`pin_in_hole`"),
    ("rotate_translate", "`rotate_translate`"),
    ("to", "`to`"),
    ("in", "`in`"),
    ("into", "`into`"),
    ("with", "`with`"),
    ("by", "`by`"),
    ("on", "`on`"),
    ("depth", "`depth`"),
    ("friction", "`friction`"),
    ("path", "`path`"),
    ("force", "`force`"),
    ("ramp", "`ramp`"),
    ("over", "`over`"),
    ("x", "`x`"),
    ("from", "`from`"),
    ("at", "`at`"),
    ("size", "`size`"),
    ("mass", "`mass`"),
    ("box", "`box`"),
    ("hole", "`hole`"),
    ("width", "`width`"),
    ("quintic", "`quintic`"),
    ("exponential", "`exponential`"),
];

/// Words that start a step and words that start an item, for suggestions.
pub const STEP_KEYWORDS: &[&str] = &[
    "approach",
    "grasp",
    "lift",
    "move",
    "rotate",
    "place",
    "insert",
    "release",
    "retreat",
    "wait",
    "pick_and_place",
    "pin_in_hole",
    "rotate_translate",
];
pub const ITEM_KEYWORDS: &[&str] = &[
    "let",
    "robot",
    "object",
    "fixture",
    "controller",
    "sensor",
    "sim",
    "task",
];

fn is_name(word: &str) -> bool {
    let mut chars = word.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !is_keyword(word)
}

/// The span of the first whole occurrence of `word` in `text` after its first word.
fn find_word(text: &str, word: &str) -> Span {
    let skip = text.find(char::is_whitespace).unwrap_or(0);
    let at = text[skip..].find(word).map_or(0, |i| i + skip);
    Span::new(at, at + word.len())
}

fn is_keyword(word: &str) -> bool {
    KEYWORD_NAMES.iter().any(|(k, _)| *k == word)
}

/// Turns a pest error found in a piece of `source` (`len` bytes from byte
/// `offset`) into a diagnostic located in the whole source.
fn syntax_error(
    e: &pest::error::Error<Rule>,
    source: &str,
    offset: usize,
    len: usize,
) -> Diagnostic {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    } + offset;
    let pos = pos.min(source.len());
    let rules = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    // At the start of a step, a keyword tried after its first letter matched
    // stands for "a step" (see the grammar's `step`).
    let mut rules = rules;
    if rules.iter().any(|r| is_step_keyword_rule(*r)) {
        rules.retain(|r| !is_step_keyword_rule(*r));
        rules.push(Rule::step);
    }
    let mut expected: Vec<&'static str> = Vec::new();
    for r in &rules {
        if let Some(n) = token_name(*r) {
            if !expected.contains(&n) {
                expected.push(n);
            }
        }
    }
    // After a whole step, offer only the clauses that step takes.
    if rules.contains(&Rule::EOI) {
        let chunk = &source[offset..(offset + len).min(source.len())];
        let step = chunk.split_whitespace().next().unwrap_or("");
        if STEP_KEYWORDS.contains(&step) {
            let allowed = allowed_clauses(step);
            expected.retain(|e| match clause_of_token(e) {
                Some(c) => allowed.contains(&c),
                None => true,
            });
            // The grammar looks ahead before it tries a clause, so the
            // clauses are not among pest's attempts: name them here.
            for c in allowed {
                let token = clause_token(c);
                if !expected.contains(&token) {
                    expected.push(token);
                }
            }
        }
    }
    let (found, found_span) = found_at(source, pos);
    let word = match &found {
        Found::Token(t) if t.chars().all(|c| c.is_alphanumeric() || c == '_') => Some(t.clone()),
        _ => None,
    };

    if let Some(word) = &word {
        if follows_number(source, pos) && !is_keyword(word) {
            let error = Error::UnknownUnit {
                word: word.clone(),
                suggestion: Unit::suggest(word),
            };
            return Diagnostic::new(error, found_span);
        }
        if is_keyword(word) && (expected.contains(&"a name") || expected.contains(&"a value")) {
            return Diagnostic::new(Error::KeywordAsName { word: word.clone() }, found_span);
        }
        if STEP_KEYWORDS.contains(&word.as_str()) && rules.contains(&Rule::item_alone) {
            return Diagnostic::new(Error::StepOutsideTask { word: word.clone() }, found_span);
        }
        let candidates: Vec<&'static str> = if rules.contains(&Rule::step) {
            STEP_KEYWORDS.to_vec()
        } else if rules.contains(&Rule::item_alone) {
            ITEM_KEYWORDS.to_vec()
        } else {
            expected
                .iter()
                .filter_map(|n| n.strip_prefix('`')?.strip_suffix('`'))
                .collect()
        };
        if let Some(s) = suggest::closest(word, candidates.iter().copied()) {
            if !is_keyword(word) {
                let suggestion = candidates.iter().copied().find(|c| *c == s);
                let error = Error::UnknownKeyword {
                    word: word.clone(),
                    suggestion,
                };
                return Diagnostic::new(error, found_span);
            }
        }
    }
    if pos >= offset + len {
        if let Some(b) = unclosed_brace(&source[offset..pos]) {
            return Diagnostic::new(Error::Unclosed, Span::new(offset + b, offset + b + 1));
        }
    }
    if expected.is_empty() {
        expected.push("something else");
    }
    let chunk = &source[offset..(offset + len).min(source.len())];
    let form = form_of(chunk);
    Diagnostic::new(
        Error::Unexpected {
            expected,
            found,
            form,
        },
        found_span,
    )
}

/// The form of the step or item that `text` starts with, for help lines.
fn form_of(text: &str) -> Option<&'static str> {
    let word = text
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| !w.is_empty())?;
    Some(match word {
        "approach" => "approach left|right|both to OBJECT-or-POINT [in T] [path ...]",
        "grasp" => "grasp OBJECT [with F] [friction MU] [in T]",
        "lift" => "lift OBJECT by D [in T] [path ...] [with force ...]",
        "move" => "move OBJECT to (x, y) [rotate A] [in T] [path ...] [with force ...]",
        "rotate" => "rotate OBJECT by A [in T] [path ...] [with force ...]",
        "place" => "place OBJECT on FIXTURE [in T] [path ...] [with force ...]",
        "insert" => "insert OBJECT into HOLE depth D [in T] [path ...] [with force ...]",
        "release" => "release OBJECT [in T]",
        "retreat" => "retreat left|right|both [by D] [in T] [path ...]",
        "wait" => "wait T",
        "pick_and_place" => "pick_and_place OBJECT to (x, y) [with force F] [friction MU]",
        "pin_in_hole" => "pin_in_hole OBJECT into HOLE depth D [with force F] [friction MU]",
        "rotate_translate" => {
            "rotate_translate OBJECT to (x, y) by A [in T] [path ...] [with force F] [friction MU]"
        }
        "let" => "let NAME = VALUE",
        "robot" => "robot \"FILE\"",
        "object" => "object NAME { size W x H  mass M  at (x, y)  [friction MU] }",
        "fixture" => {
            "fixture NAME { box from (x, y) to (x, y) }, or fixture NAME { hole at (x, y) width W depth D }"
        }
        "controller" => "controller vss|pd|computed_torque { SETTING VALUE ... }",
        "sensor" => "sensor force { noise F  rate HZ }",
        "sim" => "sim { step T  control HZ  integrator rk4|euler }",
        "task" => "task NAME { one step per line }",
        _ => return None,
    })
}

/// The clause a clause keyword starts, as `allowed_clauses` names it.
fn clause_of_token(token: &str) -> Option<&'static str> {
    Some(match token {
        "`in`" => "in",
        "`rotate`" => "rotate",
        "`path`" => "path",
        "`with`" | "`with force`" => "with force",
        "`friction`" => "friction",
        _ => return None,
    })
}

/// How a clause is named in "expected ...".
fn clause_token(clause: &str) -> &'static str {
    match clause {
        "in" => "`in`",
        "rotate" => "`rotate`",
        "path" => "`path`",
        "with force" => "`with force`",
        _ => "`friction`",
    }
}

/// What stands at `pos`: a word, a number, one character, or the end of the
/// line or file.
fn found_at(source: &str, pos: usize) -> (Found, Span) {
    let rest = &source[pos..];
    let Some(c) = rest.chars().next() else {
        return (Found::EndOfFile, Span::at(pos));
    };
    if c == '\n' || rest.starts_with("\r\n") {
        return (Found::EndOfLine, Span::at(pos));
    }
    let len = if c.is_alphanumeric() || c == '_' || c == '.' {
        rest.find(|ch: char| !(ch.is_alphanumeric() || ch == '_' || ch == '.'))
            .unwrap_or(rest.len())
    } else {
        c.len_utf8()
    };
    let token = rest[..len].trim_end_matches('.');
    let len = if token.is_empty() { len } else { token.len() };
    (
        Found::Token(rest[..len].to_string()),
        Span::new(pos, pos + len),
    )
}

/// Whether the text just before `pos` (spaces aside) is the end of a number.
fn follows_number(source: &str, pos: usize) -> bool {
    let before = source[..pos].trim_end_matches([' ', '\t']);
    let Some(last) = before.chars().next_back() else {
        return false;
    };
    if !(last.is_ascii_digit() || last == '.') {
        return false;
    }
    // The number must not be the tail of a name such as `p2`.
    let word_start = before
        .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
        .map_or(0, |i| i + 1);
    before[word_start..]
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '.')
}

/// The offset of the first `{` in `text` that has no matching `}`.
fn unclosed_brace(text: &str) -> Option<usize> {
    let mut open = Vec::new();
    let mut in_comment = false;
    for (i, c) in text.char_indices() {
        match c {
            '#' => in_comment = true,
            '\n' => in_comment = false,
            '{' if !in_comment => open.push(i),
            '}' if !in_comment => {
                open.pop();
            }
            _ => {}
        }
    }
    open.first().copied()
}

#[cfg(test)]
#[allow(clippy::panic, clippy::unwrap_used)]
mod tests {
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
