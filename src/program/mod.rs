//! What Level I hands down: a checked script decoded into SI units, with every
//! name resolved, every default filled in, and every generic primitive
//! (`pick_and_place`, `pin_in_hole`, `rotate_translate`) expanded into the
//! operations it stands for. Each operation keeps the span of the step it
//! came from, so that later levels can report against the line the user wrote.

use nalgebra::Vector2;

use crate::span::Span;

pub mod actual;
pub mod geometry;
pub mod random;
pub mod settings;
pub mod uncertainty;

pub use settings::Settings;

pub type Vec2 = Vector2<f64>;

/// Gap between pad and face at the end of an approach, and the opening of
/// the tips on release, m.
pub const STANDOFF: f64 = 0.01;

/// The most objects a scene may hold.
pub const MAX_OBJECTS: usize = 8;
/// The most solid fixture boxes a scene may hold (a hole is three).
pub const MAX_FIXTURE_BOXES: usize = 24;

/// Index of an object in [`Program::objects`].
pub type ObjectId = usize;
/// Index of a fixture in [`Program::fixtures`].
pub type FixtureId = usize;

/// A planar pose: position of the centre (m) and angle (rad, counterclockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: Vec2,
    pub angle: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, angle: f64) -> Pose {
        Pose {
            position: Vec2::new(x, y),
            angle,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// `robot "path"` as written, if given (relative to the script's folder).
    pub robot: Option<(String, Span)>,
    pub objects: Vec<Object>,
    pub fixtures: Vec<Fixture>,
    pub settings: Settings,
    /// `sim { actual ... }`: how the simulated plant differs from the
    /// script, line by line (`actual::RealPlant` combines them).
    pub actual: Vec<actual::Given>,
    /// The set of real plants the script declares it does not know apart
    /// (`uncertainty { ... }`), or the default set.
    pub uncertainty: uncertainty::Uncertainty,
    /// The script's first `controller` block, which `duet run` uses unless
    /// told otherwise.
    pub controller: Option<settings::ControllerChoice>,
    pub tasks: Vec<Task>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub name: String,
    pub span: Span,
    /// Width (along the object's x axis) and height, m.
    pub width: f64,
    pub height: f64,
    /// kg.
    pub mass: f64,
    /// Tip–object friction coefficient, if the object declares one.
    pub friction: Option<f64>,
    /// Where it starts, resting where it is put.
    pub pose: Pose,
    /// The `at` position as written, for reports about where it starts.
    pub at_span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Fixture {
    pub name: String,
    pub span: Span,
    pub shape: FixtureShape,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FixtureShape {
    /// A solid axis-aligned rectangle.
    Box { min: Vec2, max: Vec2 },
    /// A socket: `top_center` is the middle of the opening.
    Hole {
        top_center: Vec2,
        width: f64,
        depth: f64,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub name: String,
    pub span: Span,
    pub ops: Vec<Op>,
}

pub use crate::robot::ArmSide;

/// Which generic primitive an operation was expanded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Primitive {
    PickAndPlace,
    PinInHole,
    RotateTranslate,
}

/// One operation of a task, in the order they run.
#[derive(Debug, Clone, PartialEq)]
pub struct Op {
    pub kind: OpKind,
    /// The step it came from.
    pub span: Span,
    pub primitive: Option<Primitive>,
    /// Seconds.
    pub duration: f64,
}

/// A tip's goal: the pad centre position, and the object face it is set to
/// grasp, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipGoal {
    pub point: Vec2,
    pub face: Option<FaceRef>,
}

/// A face of an object: the contact point in the object's own frame, and
/// the outward normal in the object's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceRef {
    pub object: ObjectId,
    pub local_point: Vec2,
    pub local_normal: Vec2,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathKind {
    /// Fifth-order polynomial, at rest at both ends.
    Quintic,
    /// The exponential path of eqs. (23)–(24): x(t) = x_f + (x_0 − x_f)·e^(−α t^m)
    /// on x and the angle, and (β, n) on y.
    Exponential {
        alpha: f64,
        m: f64,
        beta: f64,
        n: f64,
    },
}

/// Squeeze force of the grasp over one operation: `start` at its beginning,
/// changing linearly to `end` over `ramp` seconds, then held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceProfile {
    pub start: f64,
    pub end: f64,
    pub ramp: f64,
}

impl ForceProfile {
    pub fn constant(force: f64) -> ForceProfile {
        ForceProfile {
            start: force,
            end: force,
            ramp: 0.0,
        }
    }

    /// Squeeze at time `t` after the start of the operation, with its first
    /// two rates: the change follows a quintic blend, so the force and its
    /// rate are continuous.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        if self.ramp <= 0.0 || t >= self.ramp {
            return (self.end, 0.0, 0.0);
        }
        let u = (t / self.ramp).max(0.0);
        let d = self.end - self.start;
        let (u2, u3) = (u * u, u * u * u);
        let s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
        let ds = 30.0 * u2 * (1.0 - u) * (1.0 - u) / self.ramp;
        let dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (self.ramp * self.ramp);
        (self.start + d * s, d * ds, d * dds)
    }

    pub fn min(&self) -> f64 {
        self.start.min(self.end)
    }
}

/// What a carrying operation is, for reports (all move the held object).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CarryKind {
    Lift,
    Move,
    Rotate,
    Place,
    Align,
    Insert,
}

#[derive(Debug, Clone, PartialEq)]
pub enum OpKind {
    /// Each arm that is named moves its tip on its own (open chain).
    Approach {
        tips: [Option<TipGoal>; 2],
        path: PathKind,
    },
    /// Both tips close onto their faces and squeeze up to `force`.
    /// The object rests (on a fixture or another object) while it is grasped.
    Grasp {
        object: ObjectId,
        /// Where the object is.
        pose: Pose,
        contacts: [FaceRef; 2],
        force: f64,
        friction: f64,
    },
    /// The held object follows a pose path; both tips follow it at their grasp
    /// offsets (closed chain).
    Carry {
        kind: CarryKind,
        object: ObjectId,
        from: Pose,
        to: Pose,
        path: PathKind,
        force: ForceProfile,
        /// The fixture a place or insert ends on or in.
        fixture: Option<FixtureId>,
        /// Whether the object rests on something at the end (after a place,
        /// or an insert down to the floor of the hole).
        rests: bool,
        /// The objects that rested on it and fall when it moves away, each
        /// with the pose it comes to rest in (`None`: out of the scene).
        fallen: Vec<(ObjectId, Option<Pose>)>,
    },
    /// The squeeze falls to zero and the tips open by the standoff.
    Release {
        object: ObjectId,
        force: f64,
        /// Where the object comes to rest once let go: where it is if it
        /// rests, else where it falls to; `None` if it falls out of the
        /// scene.
        rest: Option<Pose>,
    },
    /// Each arm that is named moves its tip away: by this displacement
    /// from wherever the plan has it (straight back from the face it last
    /// touched, or up), so the object's rest sink, which the language does
    /// not know, does not bend the way back.
    Retreat {
        by: [Option<Vec2>; 2],
        path: PathKind,
    },
    Wait,
}
