//! The declarations of a script: names, `let` values, objects, fixtures, the
//! robot line and the settings blocks, checked in the order they are written
//! (a name must be declared above the line that uses it; tasks see them all).

use super::actual;
use super::ast::{
    BlockKind, FixtureShape as AstShape, HolePropKind, Item, ObjectPropKind, Script, SettingsBlock,
    TaskDecl,
};
use super::consteval::{Binding, Eval, Names, Value, check_bound};
use super::diag::{Bound, Diagnostic, Error, NameKind, Role};
use super::geometry::Rect;
use super::real;
use super::settings::{self, Given, SettingValue, SpecKind};
use super::suggest;
use super::units::Dim;
use crate::program::{Fixture, FixtureShape, Object, Pose};
use crate::program::{MAX_FIXTURE_BOXES, MAX_OBJECTS};
use crate::span::Span;
use std::collections::{HashMap, HashSet};

/// Everything declared outside the tasks.
#[derive(Debug, Default)]
pub struct World<'s> {
    pub names: Names,
    /// Index = object id; `None` for an object whose declaration has errors.
    pub objects: Vec<Option<Object>>,
    pub fixtures: Vec<Option<Fixture>>,
    pub settings: Given,
    /// `sim { actual ... }`.
    pub actual: Vec<crate::program::actual::Given>,
    /// The `uncertainty` block, if the script has one.
    pub uncertainty: Option<crate::program::uncertainty::Uncertainty>,
    /// Where the first `uncertainty` block is.
    pub(crate) uncertainty_span: Option<Span>,
    /// The `actual FIXTURE.width` lines: the fixture's name and the span of
    /// `width`, checked to be holes after every fixture is read.
    pub(crate) hole_widths: Vec<(String, Span)>,
    /// The first `controller` block's controller.
    pub controller: Option<crate::program::settings::ControllerChoice>,
    pub robot: Option<(String, Span)>,
    pub tasks: Vec<&'s TaskDecl>,
    /// The objects' rectangles and the fixtures' shapes, as the evaluator
    /// sees them: kept beside `objects` and `fixtures`, not rebuilt for
    /// every value.
    rects: Vec<Option<Rect>>,
    shapes: Vec<Option<FixtureShape>>,
}

impl World<'_> {
    pub fn rects(&self) -> Vec<Option<Rect>> {
        self.rects.clone()
    }

    pub fn shapes(&self) -> Vec<Option<FixtureShape>> {
        self.shapes.clone()
    }

    fn set_object(&mut self, id: usize, object: Option<Object>) {
        self.rects[id] = object.as_ref().map(|o| Rect {
            pose: o.pose,
            width: o.width,
            height: o.height,
        });
        self.objects[id] = object;
    }

    fn set_fixture(&mut self, id: usize, fixture: Option<Fixture>) {
        self.shapes[id] = fixture.as_ref().map(|f| f.shape);
        self.fixtures[id] = fixture;
    }
}

pub fn resolve<'s>(script: &'s Script, diagnostics: &mut Vec<Diagnostic>) -> World<'s> {
    let mut world = World::default();
    let duplicates = declare(script, &mut world, diagnostics);
    let mut blocks: Vec<(BlockKind, &'static str, Span)> = Vec::new();
    let mut task_names: HashMap<&str, Span> = HashMap::new();
    let mut boxes = 0;
    for item in &script.items {
        // A second declaration of a name has been reported; only the first counts.
        if item_name(item).is_some_and(|s| duplicates.contains(&s)) {
            continue;
        }
        match item {
            Item::Let(l) => {
                let value = eval(&world, diagnostics, |e| e.value(&l.value));
                let binding = match value {
                    Value::Poison => Binding::Broken,
                    v => Binding::Value(v),
                };
                world.names.bind(&l.name.name, binding);
            }
            Item::Object(o) => {
                let object = object(&world, o, diagnostics);
                if let Some(Binding::Object(id)) =
                    world.names.get(&o.name.name).map(|e| e.binding.clone())
                {
                    world.set_object(id, object);
                }
            }
            Item::Fixture(f) => {
                let shape = fixture_shape(&world, &f.shape, f.name.span, diagnostics);
                // The simulated plant holds a fixed number of solid boxes.
                let solids = shape
                    .as_ref()
                    .map_or(0, |s| super::geometry::solids(s).len());
                if boxes + solids > MAX_FIXTURE_BOXES && boxes <= MAX_FIXTURE_BOXES {
                    diagnostics.push(Diagnostic::new(
                        Error::TooMany {
                            what: "fixture boxes (a hole counts three)",
                            limit: MAX_FIXTURE_BOXES,
                        },
                        f.name.span,
                    ));
                }
                boxes += solids;
                if let Some(Binding::Fixture(id)) =
                    world.names.get(&f.name.name).map(|e| e.binding.clone())
                {
                    let fixture = shape.map(|shape| Fixture {
                        name: f.name.name.clone(),
                        span: f.span,
                        shape,
                    });
                    world.set_fixture(id, fixture);
                }
            }
            Item::Settings(b) => settings_block(&mut world, b, &mut blocks, diagnostics),
            Item::Uncertainty(u) => real::uncertainty_block(&mut world, u, diagnostics),
            Item::Robot(r) => match &world.robot {
                Some((_, first)) => diagnostics.push(
                    Diagnostic::new(
                        Error::DuplicateBlock {
                            block: "robot".into(),
                        },
                        r.span,
                    )
                    .with_related(*first, Role::FirstGiven),
                ),
                None => world.robot = Some((r.path.node.clone(), r.path.span)),
            },
            Item::Task(t) => {
                if let Some(first) = task_names.get(t.name.name.as_str()) {
                    diagnostics.push(
                        Diagnostic::new(
                            Error::DuplicateName {
                                name: t.name.name.clone(),
                                kind: NameKind::Task,
                            },
                            t.name.span,
                        )
                        .with_related(*first, Role::FirstDefined),
                    );
                } else {
                    task_names.insert(&t.name.name, t.name.span);
                }
                world.tasks.push(t);
            }
            Item::Broken(_) => {}
        }
    }
    sim_rates(&world.settings, diagnostics);
    for (name, span) in std::mem::take(&mut world.hole_widths) {
        let hole = world.fixtures.iter().flatten().find(|f| f.name == name);
        if !matches!(hole.map(|f| f.shape), Some(FixtureShape::Hole { .. })) {
            let error = Error::ActualProperty {
                owner: name,
                property: "width".into(),
                valid: Vec::new(),
                suggestion: None,
            };
            diagnostics.push(Diagnostic::new(error, span));
        }
    }
    let broken_task = script
        .items
        .iter()
        .any(|i| matches!(i, Item::Broken(b) if b.keyword.as_deref() == Some("task")));
    if world.tasks.is_empty() && !broken_task {
        let end = script.items.last().map_or(0, |i| item_end(i) as usize);
        diagnostics.push(Diagnostic::new(Error::NoTask, Span::at(end)));
    }
    world
}

fn item_end(item: &Item) -> u32 {
    match item {
        Item::Let(x) => x.span.end,
        Item::Robot(x) => x.span.end,
        Item::Object(x) => x.span.end,
        Item::Fixture(x) => x.span.end,
        Item::Settings(x) => x.span.end,
        Item::Uncertainty(x) => x.span.end,
        Item::Task(x) => x.span.end,
        Item::Broken(x) => x.span.end,
    }
}

fn item_name(item: &Item) -> Option<Span> {
    match item {
        Item::Let(l) => Some(l.name.span),
        Item::Object(o) => Some(o.name.span),
        Item::Fixture(f) => Some(f.name.span),
        _ => None,
    }
}

/// Declares every top-level name before anything is evaluated, so that a
/// use above the declaration can say "defined later" rather than "unknown".
/// Returns the name spans of declarations that repeat an earlier name.
fn declare(
    script: &Script,
    world: &mut World<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> HashSet<Span> {
    let mut duplicates = HashSet::new();
    for item in &script.items {
        let (name, kind) = match item {
            Item::Let(l) => (&l.name, NameKind::Value),
            Item::Object(o) => (&o.name, NameKind::Object),
            Item::Fixture(f) => (&f.name, NameKind::Fixture),
            Item::Broken(b) => match (&b.name, b.keyword.as_deref()) {
                (Some(n), Some("let")) => (n, NameKind::Value),
                (Some(n), Some("fixture")) => (n, NameKind::Fixture),
                (Some(n), Some("object") | None) => (n, NameKind::Object),
                _ => continue,
            },
            _ => continue,
        };
        match world.names.declare(&name.name, kind, name.span) {
            Err(first) => {
                duplicates.insert(name.span);
                diagnostics.push(
                    Diagnostic::new(
                        Error::DuplicateName {
                            name: name.name.clone(),
                            kind,
                        },
                        name.span,
                    )
                    .with_related(first.span, Role::FirstDefined),
                );
            }
            Ok(()) => {
                let binding = match (item, kind) {
                    (Item::Broken(_), _) => Binding::Broken,
                    (_, NameKind::Object) => {
                        world.objects.push(None);
                        world.rects.push(None);
                        // The simulated plant holds a fixed number of objects.
                        if world.objects.len() == MAX_OBJECTS + 1 {
                            diagnostics.push(Diagnostic::new(
                                Error::TooMany {
                                    what: "objects",
                                    limit: MAX_OBJECTS,
                                },
                                name.span,
                            ));
                        }
                        Binding::Object(world.objects.len() - 1)
                    }
                    (_, NameKind::Fixture) => {
                        world.fixtures.push(None);
                        world.shapes.push(None);
                        Binding::Fixture(world.fixtures.len() - 1)
                    }
                    _ => Binding::Pending,
                };
                world.names.bind(&name.name, binding);
            }
        }
    }
    duplicates
}

/// Runs `f` with an evaluator over the declarations made so far.
pub(crate) fn eval<T>(
    world: &World<'_>,
    diagnostics: &mut Vec<Diagnostic>,
    f: impl FnOnce(&mut Eval<'_>) -> T,
) -> T {
    let mut e = Eval {
        names: &world.names,
        rects: &world.rects,
        fixtures: &world.shapes,
        diagnostics,
    };
    f(&mut e)
}

fn object(
    world: &World<'_>,
    o: &super::ast::ObjectDecl,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Object> {
    let mut size = None;
    let mut mass = None;
    let mut at = None;
    let mut at_span = o.name.span;
    let mut friction = None;
    let mut seen: Vec<(&'static str, Span)> = Vec::new();
    let mut complete = true;
    for p in &o.props {
        let name = match p.kind {
            ObjectPropKind::Size { .. } => "size",
            ObjectPropKind::Mass(_) => "mass",
            ObjectPropKind::At(_) => "at",
            ObjectPropKind::Friction(_) => "friction",
        };
        if let Some((_, first)) = seen.iter().find(|(n, _)| *n == name) {
            diagnostics.push(
                Diagnostic::new(Error::DuplicateProp { prop: name }, p.keyword)
                    .with_related(*first, Role::FirstGiven),
            );
            continue;
        }
        seen.push((name, p.keyword));
        eval(world, diagnostics, |e| match &p.kind {
            ObjectPropKind::Size { width, height } => {
                let w = e.bounded(
                    width,
                    Dim::LENGTH,
                    Bound::Positive,
                    "the width of an object",
                );
                let h = e.bounded(
                    height,
                    Dim::LENGTH,
                    Bound::Positive,
                    "the height of an object",
                );
                // No bigger than the scene.
                let fits = |v: Option<f64>, e: &mut Eval<'_>, x: &super::ast::Expr, what| {
                    let extent = Bound::Between(0.0, super::limits::SCENE_EXTENT);
                    v.and_then(|v| check_bound(v, Dim::LENGTH, extent, what, x.span, e.diagnostics))
                };
                let w = fits(w, e, width, "the width of an object");
                let h = fits(h, e, height, "the height of an object");
                match (w, h) {
                    (Some(w), Some(h)) => size = Some((w, h)),
                    _ => complete = false,
                }
            }
            ObjectPropKind::Mass(m) => {
                mass = e.bounded(m, Dim::MASS, Bound::Positive, "the mass of an object");
                complete &= mass.is_some();
            }
            ObjectPropKind::At(p) => {
                at_span = p.span;
                at = e.point(p, "the position of an object");
                complete &= at.is_some();
            }
            ObjectPropKind::Friction(f) => {
                friction = e.bounded(f, Dim::PLAIN, Bound::Fraction, "a friction coefficient");
                complete &= friction.is_some();
            }
        });
    }
    for (prop, given) in [
        ("size", size.is_some()),
        ("mass", mass.is_some()),
        ("at", at.is_some()),
    ] {
        if !given && !seen.iter().any(|(n, _)| *n == prop) {
            diagnostics.push(Diagnostic::new(
                Error::MissingProp {
                    owner: format!("object `{}`", o.name.name),
                    prop,
                },
                o.name.span,
            ));
            complete = false;
        }
    }
    let ((width, height), mass, at) = (size?, mass?, at?);
    complete.then(|| Object {
        name: o.name.name.clone(),
        span: o.span,
        width,
        height,
        mass,
        friction,
        pose: Pose {
            position: at,
            angle: 0.0,
        },
        at_span,
    })
}

fn fixture_shape(
    world: &World<'_>,
    shape: &AstShape,
    name: Span,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<FixtureShape> {
    match shape {
        AstShape::Box { from, to } => {
            let (a, b) = eval(world, diagnostics, |e| {
                (
                    e.point(from, "a corner of a box"),
                    e.point(to, "a corner of a box"),
                )
            });
            let (a, b) = (a?, b?);
            let size = (b - a).abs();
            let span = from.span.to(to.span);
            check_bound(
                size.x,
                Dim::LENGTH,
                Bound::Positive,
                "the width of a box",
                span,
                diagnostics,
            )?;
            check_bound(
                size.y,
                Dim::LENGTH,
                Bound::Positive,
                "the height of a box",
                span,
                diagnostics,
            )?;
            Some(FixtureShape::Box {
                min: a.inf(&b),
                max: a.sup(&b),
            })
        }
        AstShape::Hole { at, props } => {
            let mut width = None;
            let mut depth = None;
            let mut seen: Vec<(HolePropKind, Span)> = Vec::new();
            let mut ok = true;
            let top = eval(world, diagnostics, |e| e.point(at, "the top of a hole"));
            for p in props {
                let prop = match p.kind {
                    HolePropKind::Width => "width",
                    HolePropKind::Depth => "depth",
                };
                if let Some((_, first)) = seen.iter().find(|(k, _)| *k == p.kind) {
                    diagnostics.push(
                        Diagnostic::new(Error::DuplicateProp { prop }, p.keyword)
                            .with_related(*first, Role::FirstGiven),
                    );
                    continue;
                }
                seen.push((p.kind, p.keyword));
                let context = match p.kind {
                    HolePropKind::Width => "the width of a hole",
                    HolePropKind::Depth => "the depth of a hole",
                };
                let v = eval(world, diagnostics, |e| {
                    e.bounded(&p.value, Dim::LENGTH, Bound::Positive, context)
                });
                ok &= v.is_some();
                match p.kind {
                    HolePropKind::Width => width = v,
                    HolePropKind::Depth => depth = v,
                }
            }
            for (kind, prop) in [
                (HolePropKind::Width, "width"),
                (HolePropKind::Depth, "depth"),
            ] {
                if !seen.iter().any(|(k, _)| *k == kind) {
                    diagnostics.push(Diagnostic::new(
                        Error::MissingProp {
                            owner: "a hole".into(),
                            prop,
                        },
                        name,
                    ));
                    ok = false;
                }
            }
            if !ok {
                return None;
            }
            Some(FixtureShape::Hole {
                top_center: top?,
                width: width?,
                depth: depth?,
            })
        }
    }
}

fn settings_block(
    world: &mut World<'_>,
    b: &SettingsBlock,
    blocks: &mut Vec<(BlockKind, &'static str, Span)>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let name = b.name.as_ref().map_or("", |n| n.name.as_str());
    let name_span = b.name.as_ref().map_or(b.keyword, |n| n.span);
    let Some(spec) = settings::block(b.kind, name) else {
        let (kind, valid) = match b.kind {
            BlockKind::Controller => ("controller", settings::block_names(b.kind)),
            _ => ("sensor", settings::block_names(b.kind)),
        };
        diagnostics.push(Diagnostic::new(
            Error::UnknownBlock {
                kind,
                name: name.to_string(),
                valid,
                suggestion: suggest::closest(name, valid.iter().copied()).map(str::to_string),
            },
            name_span,
        ));
        return;
    };
    let label = match b.kind {
        BlockKind::Controller => format!("controller {name}"),
        BlockKind::Sensor => format!("sensor {name}"),
        BlockKind::Sim => "sim".to_string(),
    };
    if let Some((_, _, first)) = blocks
        .iter()
        .find(|(k, n, _)| *k == b.kind && *n == spec.name)
    {
        diagnostics.push(
            Diagnostic::new(Error::DuplicateBlock { block: label }, name_span)
                .with_related(*first, Role::FirstGiven),
        );
        return;
    }
    blocks.push((b.kind, spec.name, name_span));
    if b.kind == BlockKind::Controller && world.controller.is_none() {
        use crate::program::settings::ControllerChoice;
        // The blocks are named after the controllers (and `vss` is the
        // default when another block comes first).
        world.controller =
            Some(ControllerChoice::from_name(spec.name).unwrap_or(ControllerChoice::Vss));
    }
    let mut seen: Vec<(&'static str, Span)> = Vec::new();
    for s in &b.settings {
        if s.key.name == "actual" {
            if b.kind == BlockKind::Sim {
                real::actual_setting(world, s, diagnostics);
            } else {
                let error = Error::ActualOutsideSim {
                    block: label.clone(),
                };
                diagnostics.push(Diagnostic::new(error, s.key.span));
            }
            continue;
        }
        let Some(setting) = spec.settings.iter().find(|x| x.key == s.key.name) else {
            let valid: Vec<&'static str> = spec.settings.iter().map(|x| x.key).collect();
            diagnostics.push(Diagnostic::new(
                Error::UnknownSetting {
                    block: label.clone(),
                    key: s.key.name.clone(),
                    suggestion: suggest::closest(&s.key.name, valid.iter().copied())
                        .map(str::to_string),
                    valid,
                },
                s.key.span,
            ));
            continue;
        };
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == setting.key) {
            diagnostics.push(
                Diagnostic::new(Error::DuplicateProp { prop: setting.key }, s.key.span)
                    .with_related(*first, Role::FirstGiven),
            );
            continue;
        }
        seen.push((setting.key, s.key.span));
        let value = match setting.kind {
            SpecKind::Quantity {
                word: Some((word, v)),
                ..
            } if matches!(&s.value.kind, super::ast::ExprKind::Name(i) if i.name == word) => {
                Some(SettingValue::Number(v))
            }
            SpecKind::Quantity { dim, bound, .. } => eval(world, diagnostics, |e| {
                e.bounded(&s.value, dim, bound, settings::context(setting.key))
            })
            .map(SettingValue::Number),
            SpecKind::Choice { choices, .. } => {
                let word = match &s.value.kind {
                    super::ast::ExprKind::Name(i) => choices.iter().find(|c| **c == i.name),
                    _ => None,
                };
                if word.is_none() {
                    diagnostics.push(Diagnostic::new(
                        Error::UnknownChoice {
                            setting: setting.key.to_string(),
                            word: match &s.value.kind {
                                super::ast::ExprKind::Name(i) => i.name.clone(),
                                _ => "this value".to_string(),
                            },
                            valid: choices,
                        },
                        s.value.span,
                    ));
                }
                word.map(|w| SettingValue::Choice(w))
            }
        };
        if let Some(v) = value {
            world.settings.set(spec.name, setting.key, v, s.span);
        }
    }
}

impl actual::Owners for World<'_> {
    fn object(&self, name: &str) -> Option<usize> {
        match self.names.get(name)?.binding {
            Binding::Object(id) => Some(id),
            _ => None,
        }
    }

    fn fixture(&self, name: &str) -> Option<(usize, Option<bool>)> {
        match self.names.get(name)?.binding {
            Binding::Fixture(id) => {
                let shape = self
                    .fixtures
                    .get(id)
                    .and_then(|f| f.as_ref().map(|f| f.shape));
                Some((id, shape.map(|s| matches!(s, FixtureShape::Hole { .. }))))
            }
            _ => None,
        }
    }

    /// The objects read so far.
    fn object_names(&self) -> Vec<&str> {
        self.objects
            .iter()
            .flatten()
            .map(|o| o.name.as_str())
            .collect()
    }
}

/// The control period must be a whole number of simulation steps.
fn sim_rates(settings: &Given, diagnostics: &mut Vec<Diagnostic>) {
    if let Some(error) = settings::rate_error(&settings.typed()) {
        let span = settings
            .span("", "control")
            .or_else(|| settings.span("", "step"))
            .unwrap_or_default();
        diagnostics.push(Diagnostic::new(error, span));
    }
}
