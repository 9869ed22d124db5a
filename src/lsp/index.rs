//! What each piece of a script is, read once from its syntax tree: every
//! name (declared or used), member, number, unit, settings key and keyword
//! the tree holds, in the order of the text, and the declarations, tasks,
//! steps and settings blocks. Hover, go to definition, references, rename,
//! symbols and semantic tokens all read this one index.

use crate::lang::ast::{
    BlockKind, ClauseKind, Expr, ExprKind, FixtureShape, ForceSpec, Item, PathSpec, Script, Step,
    StepKind,
};
use crate::lang::diag::NameKind;
use crate::lang::units::Unit;
use crate::span::Span;

/// What a piece of the script is.
#[derive(Debug, Clone, PartialEq)]
pub enum Token {
    /// A name: its declaration (`object crate`) or a use of it.
    Name {
        name: String,
        declares: Option<NameKind>,
    },
    /// `left` of `crate.left`.
    Member {
        base: String,
        member: String,
    },
    /// A number as written, with its unit (the span covers both).
    Number {
        value: f64,
        unit: Option<Unit>,
    },
    Unit(Unit),
    /// A key of a settings block: `surface` of `controller vss`.
    SettingKey {
        block: BlockKind,
        /// `vss` of `controller vss`; empty for `sim`.
        block_name: String,
        key: String,
    },
    /// The word of a settings choice: `rk4` of `integrator rk4`.
    Choice,
    /// `vss` of `controller vss { ... }`.
    BlockName,
    /// `alpha` of `exponential(alpha 4, m 2)`.
    PathArg,
    Keyword,
}

/// One token with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Occurrence {
    pub span: Span,
    pub token: Token,
}

/// A declared name.
#[derive(Debug, Clone, PartialEq)]
pub struct Declaration {
    pub name: String,
    pub kind: NameKind,
    /// The name as written in its declaration.
    pub span: Span,
    /// The whole item.
    pub item: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    pub span: Span,
    pub keyword: Span,
    /// The step keyword (`grasp`), or `step` for a line that did not parse.
    pub word: &'static str,
    /// The index of its task in [`Index::tasks`].
    pub task: usize,
    /// The clauses it has, as [`ClauseKind::name`] gives them.
    pub clauses: Vec<&'static str>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BlockInfo {
    /// `controller vss`, `sensor force`, `sim`.
    pub label: String,
    pub kind: BlockKind,
    /// `vss` of `controller vss`; empty for `sim`.
    pub name: String,
    pub span: Span,
    pub keyword: Span,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Index {
    /// Every token, by position.
    pub tokens: Vec<Occurrence>,
    /// Lets, objects, fixtures and tasks, in the order written (repeats
    /// included: the first of a name is the one that counts).
    pub declarations: Vec<Declaration>,
    pub steps: Vec<StepInfo>,
    pub blocks: Vec<BlockInfo>,
}

impl Index {
    pub fn of(script: &Script) -> Index {
        let mut index = Index::default();
        for item in &script.items {
            index.item(item);
        }
        index.tokens.sort_by_key(|o| (o.span.start, o.span.end));
        index
    }

    /// The token at byte `offset`: the innermost one whose span holds it,
    /// or ends at it (the cursor just after a word is on the word).
    pub fn at(&self, offset: usize) -> Option<&Occurrence> {
        let offset = offset as u32;
        let upto = self.tokens.partition_point(|o| o.span.start <= offset);
        self.tokens[..upto]
            .iter()
            .rev()
            .take(64)
            .filter(|o| o.span.end >= offset)
            .min_by_key(|o| o.span.len())
    }

    /// The declaration a name refers to: the first of that name among the
    /// lets, objects and fixtures (one namespace), or among the tasks.
    pub fn declaration(&self, name: &str, task: bool) -> Option<&Declaration> {
        self.declarations
            .iter()
            .find(|d| d.name == name && (d.kind == NameKind::Task) == task)
    }

    /// The declaration of the name at a token, if it is a name of a let,
    /// object, fixture or task, or the base of a member.
    pub fn declaration_of(&self, token: &Token) -> Option<&Declaration> {
        match token {
            Token::Name { name, declares } => {
                self.declaration(name, *declares == Some(NameKind::Task))
            }
            Token::Member { base, .. } => self.declaration(base, false),
            _ => None,
        }
    }

    /// Every span where the name of `decl` stands: its declarations and
    /// its uses (the base of `crate.left` too), by position.
    pub fn occurrences(&self, decl: &Declaration) -> Vec<Span> {
        let task = decl.kind == NameKind::Task;
        self.tokens
            .iter()
            .filter(|o| match &o.token {
                Token::Name { name, declares } => {
                    *name == decl.name && (*declares == Some(NameKind::Task)) == task
                }
                _ => false,
            })
            .map(|o| o.span)
            .collect()
    }

    /// The innermost step whose line holds `offset`.
    pub fn step_at(&self, offset: usize) -> Option<&StepInfo> {
        let offset = offset as u32;
        self.steps
            .iter()
            .find(|s| s.span.start <= offset && offset <= s.span.end)
    }

    fn push(&mut self, span: Span, token: Token) {
        self.tokens.push(Occurrence { span, token });
    }

    fn name(&mut self, ident: &crate::lang::ast::Ident, declares: Option<NameKind>) {
        self.push(
            ident.span,
            Token::Name {
                name: ident.name.clone(),
                declares,
            },
        );
    }

    fn declare(&mut self, ident: &crate::lang::ast::Ident, kind: NameKind, item: Span) {
        self.name(ident, Some(kind));
        self.declarations.push(Declaration {
            name: ident.name.clone(),
            kind,
            span: ident.span,
            item,
        });
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Let(l) => {
                self.declare(&l.name, NameKind::Value, l.span);
                self.expr(&l.value);
            }
            Item::Robot(_) => {}
            Item::Object(o) => {
                self.declare(&o.name, NameKind::Object, o.span);
                for p in &o.props {
                    self.push(p.keyword, Token::Keyword);
                    match &p.kind {
                        crate::lang::ast::ObjectPropKind::Size { width, height } => {
                            self.expr(width);
                            self.expr(height);
                        }
                        crate::lang::ast::ObjectPropKind::Mass(e)
                        | crate::lang::ast::ObjectPropKind::At(e)
                        | crate::lang::ast::ObjectPropKind::Friction(e) => self.expr(e),
                    }
                }
            }
            Item::Fixture(f) => {
                self.declare(&f.name, NameKind::Fixture, f.span);
                match &f.shape {
                    FixtureShape::Box { from, to } => {
                        self.expr(from);
                        self.expr(to);
                    }
                    FixtureShape::Hole { at, props } => {
                        self.expr(at);
                        for p in props {
                            self.push(p.keyword, Token::Keyword);
                            self.expr(&p.value);
                        }
                    }
                }
            }
            Item::Settings(b) => self.block(b),
            Item::Uncertainty(u) => {
                self.push(u.keyword, Token::Keyword);
                for r in &u.ranges {
                    self.expr(&r.name);
                    if let Some(at) = r.at {
                        self.push(at, Token::Keyword);
                    }
                    self.expr(&r.lo);
                    self.push(r.to, Token::Keyword);
                    self.expr(&r.hi);
                    if let Some(at) = &r.then_at {
                        self.push(at.keyword, Token::Keyword);
                        self.expr(&at.time);
                    }
                }
            }
            Item::Task(t) => {
                self.declare(&t.name, NameKind::Task, t.span);
                for s in &t.steps {
                    self.step(s);
                }
            }
            Item::Broken(b) => {
                let kind = match b.keyword.as_deref() {
                    Some("let") => NameKind::Value,
                    Some("fixture") => NameKind::Fixture,
                    Some("object") | None => NameKind::Object,
                    Some("task") => NameKind::Task,
                    // A settings block being written: its keys complete.
                    Some(word @ ("controller" | "sensor" | "sim")) => {
                        let kind = match word {
                            "controller" => BlockKind::Controller,
                            "sensor" => BlockKind::Sensor,
                            _ => BlockKind::Sim,
                        };
                        let name = b.name.as_ref().map_or(String::new(), |n| n.name.clone());
                        let label = if name.is_empty() {
                            word.to_string()
                        } else {
                            format!("{word} {name}")
                        };
                        self.blocks.push(BlockInfo {
                            label,
                            kind,
                            name,
                            span: b.span,
                            keyword: Span::new(
                                b.span.start as usize,
                                b.span.start as usize + word.len(),
                            ),
                        });
                        return;
                    }
                    _ => return,
                };
                if let Some(n) = &b.name {
                    self.declare(n, kind, b.span);
                }
            }
        }
    }

    fn block(&mut self, b: &crate::lang::ast::SettingsBlock) {
        self.push(b.keyword, Token::Keyword);
        if let Some(n) = &b.name {
            self.push(n.span, Token::BlockName);
        }
        let block_name = b.name.as_ref().map_or(String::new(), |n| n.name.clone());
        self.blocks.push(BlockInfo {
            label: match (b.kind, &b.name) {
                (BlockKind::Sim, _) | (_, None) => "sim".to_string(),
                (BlockKind::Controller, Some(n)) => format!("controller {}", n.name),
                (BlockKind::Sensor, Some(n)) => format!("sensor {}", n.name),
            },
            kind: b.kind,
            name: block_name.clone(),
            span: b.span,
            keyword: b.keyword,
        });
        let spec = crate::lang::settings::block(b.kind, &block_name);
        for s in &b.settings {
            if s.key.name == "actual" && b.kind == BlockKind::Sim {
                self.push(s.key.span, Token::Keyword);
            } else {
                let key = Token::SettingKey {
                    block: b.kind,
                    block_name: block_name.clone(),
                    key: s.key.name.clone(),
                };
                self.push(s.key.span, key);
            }
            let choice = spec
                .and_then(|spec| spec.settings.iter().find(|x| x.key == s.key.name))
                .is_some_and(|x| matches!(x.kind, crate::lang::settings::SpecKind::Choice { .. }));
            match &s.value.kind {
                ExprKind::Name(_) if choice => self.push(s.value.span, Token::Choice),
                _ => self.expr(&s.value),
            }
            if let Some(e) = &s.then {
                self.expr(e);
            }
        }
    }

    fn step(&mut self, s: &Step) {
        self.push(s.keyword, Token::Keyword);
        let task = self
            .declarations
            .iter()
            .filter(|d| d.kind == NameKind::Task)
            .count()
            .saturating_sub(1);
        self.steps.push(StepInfo {
            span: s.span,
            keyword: s.keyword,
            word: s.kind.keyword(),
            task,
            clauses: s.clauses.iter().map(|c| c.kind.name()).collect(),
        });
        match &s.kind {
            StepKind::Approach { target: e, .. } | StepKind::Wait { time: e } => self.expr(e),
            StepKind::Retreat { by, .. } => {
                if let Some(e) = by {
                    self.expr(e);
                }
            }
            StepKind::Grasp { object, force } => {
                self.name(object, None);
                if let Some(e) = force {
                    self.expr(e);
                }
            }
            StepKind::Lift { object, by: e }
            | StepKind::Move { object, to: e }
            | StepKind::Rotate { object, by: e }
            | StepKind::PickAndPlace { object, to: e } => {
                self.name(object, None);
                self.expr(e);
            }
            StepKind::Place { object, on } => {
                self.name(object, None);
                self.name(on, None);
            }
            StepKind::Insert {
                object,
                into,
                depth,
            }
            | StepKind::PinInHole {
                object,
                into,
                depth,
            } => {
                self.name(object, None);
                self.name(into, None);
                self.expr(depth);
            }
            StepKind::Release { object } => self.name(object, None),
            StepKind::RotateTranslate { object, to, by } => {
                self.name(object, None);
                self.expr(to);
                self.expr(by);
            }
            StepKind::Broken => {}
        }
        for c in &s.clauses {
            self.push(c.keyword, Token::Keyword);
            match &c.kind {
                ClauseKind::In(e) | ClauseKind::Rotate(e) | ClauseKind::Friction(e) => self.expr(e),
                ClauseKind::Path(PathSpec::Quintic) => {}
                ClauseKind::Path(PathSpec::Exponential(args)) => {
                    for a in args {
                        self.push(a.name.span, Token::PathArg);
                        self.expr(&a.value);
                    }
                }
                ClauseKind::Force(ForceSpec::Constant(e)) => self.expr(e),
                ClauseKind::Force(ForceSpec::Ramp { from, to, over }) => {
                    self.expr(from);
                    self.expr(to);
                    self.expr(over);
                }
            }
        }
    }

    fn expr(&mut self, e: &Expr) {
        match &e.kind {
            ExprKind::Number { value, unit } => {
                self.push(
                    e.span,
                    Token::Number {
                        value: *value,
                        unit: unit.map(|u| u.node),
                    },
                );
                if let Some(u) = unit {
                    self.push(u.span, Token::Unit(u.node));
                }
            }
            ExprKind::Point(a, b) | ExprKind::Binary(_, a, b) => {
                self.expr(a);
                self.expr(b);
            }
            ExprKind::Neg(a) => self.expr(a),
            ExprKind::Name(i) => self.name(i, None),
            // `left.j2.friction`: the name of a setting, not of a value.
            ExprKind::SettingPath(parts) => {
                for part in parts.iter() {
                    self.push(part.span, Token::Keyword);
                }
            }
            ExprKind::Anchor { base, member } => {
                self.name(base, None);
                self.push(
                    member.span,
                    Token::Member {
                        base: base.name.clone(),
                        member: member.name.clone(),
                    },
                );
            }
        }
    }
}
