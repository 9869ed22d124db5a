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

use std::sync::LazyLock;

use pest::Parser;
use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};

use super::ast::*;
use super::diag::{Diagnostic, Error, Found};
use super::limits;
use super::span::{Span, Spanned};
use super::suggest;
use super::units::Unit;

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

/// The span of a pair without the whitespace and comments pest leaves at
/// the end of a rule that ends in an optional or repeated part: the rule
/// really ends where its last descendant ends.
fn span_of(pair: &Pair<'_, Rule>) -> Span {
    let start = pair.as_span().start();
    let mut end = pair.as_span().end();
    let mut last = pair.clone().into_inner().last();
    while let Some(p) = last {
        end = p.as_span().end();
        last = p.into_inner().last();
    }
    Span::new(start, end.max(start))
}

fn ident(pair: Pair<'_, Rule>) -> Ident {
    Ident {
        name: pair.as_str().to_string(),
        span: span_of(&pair),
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

fn is_keyword_rule(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_let
            | Rule::kw_robot
            | Rule::kw_object
            | Rule::kw_fixture
            | Rule::kw_controller
            | Rule::kw_sensor
            | Rule::kw_sim
            | Rule::kw_task
            | Rule::kw_approach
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
                let name = ident(next_node(&mut inner)?);
                let value = self.expr(next_node(&mut inner)?)?;
                Item::Let(Let { name, value, span })
            }
            Rule::robot_item => {
                let string = next_node(&mut inner)?;
                let path_span = span_of(&string);
                let text = string.into_inner().next().map(|p| p.as_str()).unwrap_or("");
                Item::Robot(RobotDecl {
                    path: Spanned::new(unescape(text), path_span),
                    span,
                })
            }
            Rule::object_item => {
                let name = ident(next_node(&mut inner)?);
                let mut props = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    props.push(self.object_prop(p)?);
                }
                Item::Object(ObjectDecl { name, props, span })
            }
            Rule::fixture_item => {
                let name = ident(next_node(&mut inner)?);
                let shape = self.fixture_shape(next_node(&mut inner)?)?;
                Item::Fixture(FixtureDecl { name, shape, span })
            }
            Rule::controller_item | Rule::sensor_item | Rule::sim_item => {
                let kind = match rule {
                    Rule::controller_item => BlockKind::Controller,
                    Rule::sensor_item => BlockKind::Sensor,
                    _ => BlockKind::Sim,
                };
                let keyword = span_of(&inner.next()?);
                let mut name = None;
                let mut settings = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    match p.as_rule() {
                        Rule::block_name => name = Some(ident(p)),
                        _ => {
                            let span = span_of(&p);
                            let mut kv = p.into_inner();
                            let key = ident(kv.next()?);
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
                let name = ident(next_node(&mut inner)?);
                let mut steps = Vec::new();
                for p in inner.filter(|p| !is_token(p.as_rule())) {
                    match p.as_rule() {
                        Rule::bad_step => steps.push(self.bad_step(&p)),
                        _ => {
                            let span = span_of(&p);
                            steps.push(self.step(p).unwrap_or(Step {
                                kind: StepKind::Broken,
                                keyword: Span::at(span.start as usize),
                                clauses: Vec::new(),
                                span,
                            }));
                        }
                    }
                }
                Item::Task(TaskDecl { name, steps, span })
            }
            _ => unreachable!("grammar: not an item: {rule:?}"),
        })
    }

    fn object_prop(&mut self, pair: Pair<'_, Rule>) -> Option<ObjectProp> {
        let span = span_of(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let keyword = span_of(&inner.next()?);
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
                    let keyword = span_of(&kv.next()?);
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
        let keyword = span_of(&inner.next()?);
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
                object: ident(head.next()?),
                force: match head.next() {
                    Some(p) => Some(self.expr(p)?),
                    None => None,
                },
            },
            Rule::lift => StepKind::Lift {
                object: ident(head.next()?),
                by: self.expr(head.next()?)?,
            },
            Rule::move_step => StepKind::Move {
                object: ident(head.next()?),
                to: self.expr(head.next()?)?,
            },
            Rule::rotate_step => StepKind::Rotate {
                object: ident(head.next()?),
                by: self.expr(head.next()?)?,
            },
            Rule::place => StepKind::Place {
                object: ident(head.next()?),
                on: ident(head.next()?),
            },
            Rule::insert => StepKind::Insert {
                object: ident(head.next()?),
                into: ident(head.next()?),
                depth: self.expr(head.next()?)?,
            },
            Rule::release => StepKind::Release {
                object: ident(head.next()?),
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
                object: ident(head.next()?),
                to: self.expr(head.next()?)?,
            },
            Rule::pin_in_hole => StepKind::PinInHole {
                object: ident(head.next()?),
                into: ident(head.next()?),
                depth: self.expr(head.next()?)?,
            },
            Rule::rotate_translate => StepKind::RotateTranslate {
                object: ident(head.next()?),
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
        let keyword = span_of(&inner.next()?);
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
                            let name = ident(kv.next()?);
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
                        span: span_of(&p).shifted(start),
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

    fn bad_step(&mut self, pair: &Pair<'_, Rule>) -> Step {
        let start = pair.as_span().start();
        let chunk = pair.as_str().trim_end();
        let span = Span::new(start, start + chunk.len());
        let full = pair.get_input();
        let d = match TaskParser::parse(Rule::step_alone, chunk) {
            Err(e) => syntax_error(&e, full, start, chunk.len()),
            Ok(_) => Diagnostic::new(
                Error::Unexpected {
                    expected: vec!["the end of the line"],
                    found: Found::Token(chunk.to_string()),
                },
                span,
            ),
        };
        self.diagnostics.push(d);
        Step {
            kind: StepKind::Broken,
            keyword: Span::at(start),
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
    Spanned::new(arms, span_of(&pair))
}

fn unescape(text: &str) -> String {
    text.replace("\\\"", "\"").replace("\\\\", "\\")
}

static PRATT: LazyLock<PrattParser<Rule>> = LazyLock::new(|| {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg))
});

fn primary(pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
    let span = span_of(&pair);
    let rule = pair.as_rule();
    let kind = match rule {
        Rule::quantity => {
            let mut inner = pair.into_inner();
            let number = inner
                .next()
                .ok_or_else(|| Diagnostic::new(Error::NumberNotFinite, span))?;
            let number_span = span_of(&number);
            let value: f64 = number
                .as_str()
                .parse()
                .map_err(|_| Diagnostic::new(Error::NumberNotFinite, number_span))?;
            if !value.is_finite() {
                return Err(Diagnostic::new(Error::NumberNotFinite, number_span));
            }
            let unit = match inner.next() {
                Some(u) => {
                    let unit = Unit::from_symbol(u.as_str()).ok_or_else(|| {
                        Diagnostic::new(
                            Error::UnknownUnit {
                                word: u.as_str().to_string(),
                                suggestion: None,
                            },
                            span_of(&u),
                        )
                    })?;
                    Some(Spanned::new(unit, span_of(&u)))
                }
                None => None,
            };
            ExprKind::Number { value, unit }
        }
        Rule::point => {
            let mut inner = pair.into_inner().filter(|p| p.as_rule() == Rule::expr);
            let (Some(x), Some(y)) = (inner.next(), inner.next()) else {
                unreachable!("grammar: a point has two coordinates")
            };
            ExprKind::Point(Box::new(build_expr(x)?), Box::new(build_expr(y)?))
        }
        Rule::paren => {
            let Some(e) = pair.into_inner().find(|p| p.as_rule() == Rule::expr) else {
                unreachable!("grammar: parentheses hold an expression")
            };
            return build_expr(e).map(|e| Expr { span, ..e });
        }
        Rule::anchor => {
            let mut inner = pair.into_inner();
            let (Some(base), Some(member)) = (inner.next(), inner.next()) else {
                unreachable!("grammar: an anchor is `name.member`")
            };
            ExprKind::Anchor {
                base: ident(base),
                member: ident(member),
            }
        }
        Rule::name => {
            let Some(i) = pair.into_inner().next() else {
                unreachable!("grammar: a name holds an identifier")
            };
            ExprKind::Name(ident(i))
        }
        _ => unreachable!("grammar: not a primary: {rule:?}"),
    };
    Ok(Expr { kind, span })
}

/// Orders the flat operator list of an `expr` pair by precedence. Nesting
/// depth is bounded by `limits::check_nesting`, which runs before pest.
fn build_expr(pair: Pair<'_, Rule>) -> Result<Expr, Diagnostic> {
    PRATT
        .map_primary(primary)
        .map_prefix(|op, rhs| {
            let rhs = rhs?;
            Ok(Expr {
                span: span_of(&op).to(rhs.span),
                kind: ExprKind::Neg(Box::new(rhs)),
            })
        })
        .map_infix(|lhs, op, rhs| {
            let (lhs, rhs) = (lhs?, rhs?);
            let op = match op.as_rule() {
                Rule::add => BinOp::Add,
                Rule::sub => BinOp::Sub,
                Rule::mul => BinOp::Mul,
                _ => BinOp::Div,
            };
            Ok(Expr {
                span: lhs.span.to(rhs.span),
                kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)),
            })
        })
        .parse(pair.into_inner())
}

// ---------------------------------------------------------------- errors

/// How a rule is named in "expected ..." (pest's `renamed_rules`). `None`
/// hides rules a user would not think of at that point.
fn token_name(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::item_alone | Rule::script => "an item (`object`, `fixture`, `task`, `let`, ...)",
        Rule::step | Rule::step_alone => "a step",
        Rule::expr => "a value",
        Rule::ident | Rule::name | Rule::task_name | Rule::block_name => "a name",
        Rule::member => "a point name such as `left`",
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
        Rule::point => "a point `(x, y)`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::comma => "`,`",
        Rule::equals => "`=`",
        Rule::arrow => "`->`",
        Rule::EOI => "the end of the line",
        Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::neg => return None,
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
    Diagnostic::new(Error::Unexpected { expected, found }, found_span)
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

/// What stands at `pos`: a word, a number, one character, or the end of the
/// line or file.
fn found_at(source: &str, pos: usize) -> (Found, Span) {
    let rest = &source[pos..];
    let Some(c) = rest.chars().next() else {
        return (Found::EndOfFile, Span::at(pos));
    };
    if c == '\n' || c == '\r' {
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
