//! From operations to phases: the time line of the plan.
//!
//! The three phases of the method are explicit here. While approaching (and
//! retreating, and closing or opening the grip) each arm moves on its own:
//! an open chain, each tip on its own path. While both tips hold the object
//! the two arms and the object form a closed chain: the object follows its
//! pose path and both tips follow it at their grasp offsets. A grasp is two
//! phases (`close`: the tips move onto the faces; `squeeze`: the grip force
//! rises), and so is a release (`unsqueeze`, `open`).

use nalgebra::Vector2;

use crate::model::TipPose;
use crate::program::STANDOFF;
use crate::program::{
    ArmSide, CarryKind, FaceRef, ForceProfile, ObjectId, OpKind, PathKind, Pose, Primitive,
    Program, TipGoal,
};
use crate::robot::Robot;
use crate::span::Span;

/// Whether the arms and the object form a closed chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Chain {
    Open,
    Closed,
}

/// Where a held tip is on the object: the contact point and the outward
/// normal of its face in the object's frame, and the tip angle less the
/// object's angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grasp {
    pub local_point: Vector2<f64>,
    pub local_normal: Vector2<f64>,
    pub phi_offset: f64,
}

/// What a tip does during a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipMotion {
    /// On its own path, from one pose to another.
    Free {
        from: TipPose,
        to: TipPose,
        path: PathKind,
    },
    /// With the object, at its grasp.
    Held(Grasp),
}

/// The held object's pose path during a closed-chain phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectMotion {
    pub object: ObjectId,
    pub from: Pose,
    pub to: Pose,
    pub path: PathKind,
    /// The object rests on a surface, which carries its weight.
    pub supported: bool,
    /// Where a carried object leaves its support (at the start) or comes
    /// onto one (at the end): the height of its centre when it touches the
    /// support unloaded. Below that the support pushes up like the plant's
    /// corner contacts ([`support_force`]).
    pub rest: [Option<f64>; 2],
}

impl ObjectMotion {
    /// The object staying where it is.
    fn still(object: ObjectId, pose: Pose, supported: bool) -> ObjectMotion {
        ObjectMotion {
            object,
            from: pose,
            to: pose,
            path: PathKind::Quintic,
            supported,
            rest: [None; 2],
        }
    }
}

/// The force, N, with which a support pushes a carried object up when its
/// centre is at height `y` moving at `vy`, for an object that touches the
/// support unloaded at `touch`: the plant's corner contacts, two of them
/// under a flat object, each a spring and damper that never pulls,
/// N = max(0, 2k·δ + 2c·δ̇) with δ = touch − y.
pub fn support_force(touch: f64, y: f64, vy: f64, contact: &crate::robot::ContactParams) -> f64 {
    let depth = touch - y;
    if depth <= 0.0 {
        return 0.0;
    }
    let (k, c) = (
        2.0 * contact.surface_stiffness,
        2.0 * contact.surface_damping,
    );
    (k * depth - c * vy).max(0.0)
}

/// How deep an object of `mass` sinks into what it rests on, m: its weight
/// on the two corner springs, m·g/(2k).
pub fn sink(mass: f64, robot: &Robot) -> f64 {
    let k = 2.0 * robot.contact.surface_stiffness;
    if k > 0.0 && k.is_finite() {
        mass * robot.gravity / k
    } else {
        0.0
    }
}

/// What a phase does. Every level that treats phases differently matches
/// on it, so a new kind has to be placed in each of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhaseKind {
    /// Each named tip moves on its own towards the object (or a point).
    Approach,
    /// A grasp's first half: the tips move onto their faces.
    Close,
    /// A grasp's second half: the grip force rises.
    Squeeze,
    Lift,
    Move,
    Rotate,
    Place,
    Align,
    Insert,
    /// A release's first half: the grip force falls to zero.
    Unsqueeze,
    /// A release's second half: the tips back off their faces.
    Open,
    /// Each named tip moves away.
    Retreat,
    Wait,
}

impl PhaseKind {
    /// The name in tables, traces and JSON: `approach`, `close`, ...
    pub fn name(self) -> &'static str {
        match self {
            PhaseKind::Approach => "approach",
            PhaseKind::Close => "close",
            PhaseKind::Squeeze => "squeeze",
            PhaseKind::Lift => "lift",
            PhaseKind::Move => "move",
            PhaseKind::Rotate => "rotate",
            PhaseKind::Place => "place",
            PhaseKind::Align => "align",
            PhaseKind::Insert => "insert",
            PhaseKind::Unsqueeze => "unsqueeze",
            PhaseKind::Open => "open",
            PhaseKind::Retreat => "retreat",
            PhaseKind::Wait => "wait",
        }
    }

    /// Whether the grip lets go of the held object in this phase: its force
    /// falls to zero while the tips still touch (a release's first half).
    #[inline]
    pub fn lets_go(self) -> bool {
        match self {
            PhaseKind::Unsqueeze => true,
            PhaseKind::Approach
            | PhaseKind::Close
            | PhaseKind::Squeeze
            | PhaseKind::Lift
            | PhaseKind::Move
            | PhaseKind::Rotate
            | PhaseKind::Place
            | PhaseKind::Align
            | PhaseKind::Insert
            | PhaseKind::Open
            | PhaseKind::Retreat
            | PhaseKind::Wait => false,
        }
    }

    /// The phase of a carrying operation.
    /// Whether a phase of this kind carries an object (the operations of
    /// [`CarryKind`]).
    pub fn carries(self) -> bool {
        match self {
            PhaseKind::Lift
            | PhaseKind::Move
            | PhaseKind::Rotate
            | PhaseKind::Place
            | PhaseKind::Align
            | PhaseKind::Insert => true,
            PhaseKind::Approach
            | PhaseKind::Close
            | PhaseKind::Squeeze
            | PhaseKind::Unsqueeze
            | PhaseKind::Open
            | PhaseKind::Retreat
            | PhaseKind::Wait => false,
        }
    }

    pub fn carry(kind: CarryKind) -> PhaseKind {
        match kind {
            CarryKind::Lift => PhaseKind::Lift,
            CarryKind::Move => PhaseKind::Move,
            CarryKind::Rotate => PhaseKind::Rotate,
            CarryKind::Place => PhaseKind::Place,
            CarryKind::Align => PhaseKind::Align,
            CarryKind::Insert => PhaseKind::Insert,
        }
    }
}

impl std::fmt::Display for PhaseKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

impl serde::Serialize for PhaseKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub kind: PhaseKind,
    /// The operation it comes from (counted across tasks) and that
    /// operation's step.
    pub op: usize,
    pub span: Span,
    pub primitive: Option<Primitive>,
    /// Times from the start of the plan, s.
    pub start: f64,
    pub end: f64,
    /// The duration it was given, s: `end − start` but for rounding, which
    /// makes a step far shorter than the time before it last no time at all.
    pub length: f64,
    /// The arms that move or hold.
    pub arms: [bool; 2],
    pub chain: Chain,
    pub tips: [TipMotion; 2],
    pub object: Option<ObjectMotion>,
    /// Grip force over the phase (zero when nothing is held), N.
    pub squeeze: ForceProfile,
    /// Grip friction coefficient (when something is held).
    pub friction: f64,
    /// Where every object is planned to be during the phase (the held one
    /// at the end of the phase; it follows `object` in between), sunk into
    /// its support where it rests.
    pub scene: Vec<Pose>,
    /// Objects that lose their support in this phase and drop while the
    /// held one leaves from under them: in `scene` where they come to rest,
    /// not yet there, so not obstacles during it.
    pub falling: Vec<ObjectId>,
}

impl Phase {
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

pub use crate::program::geometry::phi_into;

/// `angle` shifted by whole turns to lie within half a turn of `near`.
fn nearest(angle: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle + ((near - angle) / tau).round() * tau
}

fn rotate(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// World position of a face point of an object at `pose`, pushed out along
/// the face's normal by `gap`.
pub fn face_point(pose: &Pose, face: &FaceRef, gap: f64) -> Vector2<f64> {
    pose.position + rotate(face.local_point + face.local_normal * gap, pose.angle)
}

struct Held {
    object: ObjectId,
    /// The planned pose: sunk into its support while it rests.
    pose: Pose,
    /// The height its centre touches its support at, unloaded, while it
    /// rests.
    touch: Option<f64>,
    grasp: [Grasp; 2],
    force: f64,
    friction: f64,
    supported: bool,
}

/// Lays the operations of every task of `program` out in time as phases.
/// The tips start at the robot's home poses.
pub fn phases(program: &Program, robot: &Robot) -> Vec<Phase> {
    let mut layout = Layout {
        pad: robot.contact.pad_radius,
        sink: program
            .objects
            .iter()
            .map(|o| sink(o.mass, robot))
            .collect(),
        tips: [robot.left.home, robot.right.home].map(|h| TipPose::new(h[0], h[1], h[2])),
        held: None,
        poses: program
            .objects
            .iter()
            .map(|o| {
                let d = sink(o.mass, robot);
                Pose::new(o.pose.position.x, o.pose.position.y - d, o.pose.angle)
            })
            .collect(),
        out: Vec::new(),
        t: 0.0,
        current: Current::default(),
    };
    let ops = program.tasks.iter().flat_map(|task| task.ops.iter());
    for (index, op) in ops.enumerate() {
        layout.current = Current {
            index,
            span: op.span,
            primitive: op.primitive,
            duration: op.duration,
        };
        match &op.kind {
            OpKind::Approach { tips: goals, path } => {
                layout.free_motion(PhaseKind::Approach, goals, *path);
            }
            OpKind::Retreat { by, path } => layout.retreat(by, *path),
            OpKind::Grasp {
                object,
                pose,
                contacts,
                force,
                friction,
            } => layout.grasp(*object, pose, contacts, *force, *friction),
            OpKind::Carry {
                kind,
                object,
                to,
                path,
                force,
                rests,
                from,
                fallen,
                ..
            } => {
                layout.fall(fallen);
                let kind = PhaseKind::carry(*kind);
                layout.carry(kind, *object, [*from, *to], *path, *force, *rests);
                if let Some(last) = layout.out.last_mut() {
                    last.falling = fallen.iter().map(|f| f.0).collect();
                }
            }
            OpKind::Release { rest, .. } => layout.release(*rest),
            OpKind::Wait => layout.wait(),
        }
    }
    layout.out
}

/// The operation being laid out.
#[derive(Debug, Clone, Copy, Default)]
struct Current {
    /// Counted across tasks.
    index: usize,
    span: Span,
    primitive: Option<Primitive>,
    duration: f64,
}

/// The state of the scene while the operations are laid out one after the
/// other: where the tips and the objects are, what is held, and the time.
struct Layout {
    pad: f64,
    /// How deep each object sinks into what it rests on, m.
    sink: Vec<f64>,
    tips: [TipPose; 2],
    held: Option<Held>,
    /// Where each object is now, sunk into its support where it rests (the
    /// approach needs the angle of the face).
    poses: Vec<Pose>,
    out: Vec<Phase>,
    t: f64,
    current: Current,
}

impl Layout {
    /// A phase of the current operation with the tips moving on their own
    /// and no object carried.
    fn open(&self, kind: PhaseKind, duration: f64, arms: [bool; 2], tips: [TipMotion; 2]) -> Phase {
        Phase {
            kind,
            op: self.current.index,
            span: self.current.span,
            primitive: self.current.primitive,
            start: 0.0,
            end: duration,
            length: duration,
            arms,
            chain: Chain::Open,
            tips,
            object: None,
            squeeze: ForceProfile::constant(0.0),
            friction: 0.0,
            scene: self.poses.clone(),
            falling: Vec::new(),
        }
    }

    /// A phase of the current operation with both tips holding `object`.
    fn closed(
        &self,
        kind: PhaseKind,
        duration: f64,
        grasp: &[Grasp; 2],
        object: ObjectMotion,
        squeeze: ForceProfile,
        friction: f64,
    ) -> Phase {
        Phase {
            chain: Chain::Closed,
            object: Some(object),
            squeeze,
            friction,
            ..self.open(kind, duration, [true; 2], grasp.map(TipMotion::Held))
        }
    }

    /// Appends `phase`, starting where the one before it ends.
    fn push(&mut self, mut phase: Phase) {
        phase.start = self.t;
        phase.end += self.t;
        self.t = phase.end;
        self.out.push(phase);
    }

    /// Every tip standing still.
    fn standing(&self) -> [TipMotion; 2] {
        self.tips.map(|p| TipMotion::Free {
            from: p,
            to: p,
            path: PathKind::Quintic,
        })
    }

    /// An approach or a retreat: each named tip moves on its own.
    fn free_motion(&mut self, kind: PhaseKind, goals: &[Option<TipGoal>; 2], path: PathKind) {
        let mut motion = self.standing();
        let mut arms = [false; 2];
        for side in ArmSide::BOTH {
            let Some(TipGoal { point, face }) = goals[side] else {
                continue;
            };
            let from = self.tips[side];
            // Link 3 turns to point into the face it will grasp.
            let phi = match face {
                Some(f) => {
                    let pose = self
                        .poses
                        .get(f.object)
                        .copied()
                        .unwrap_or(Pose::new(0.0, 0.0, 0.0));
                    nearest(phi_into(rotate(f.local_normal, pose.angle)), from.phi)
                }
                None => from.phi,
            };
            let to = TipPose::new(point.x, point.y, phi);
            motion[side] = TipMotion::Free { from, to, path };
            self.tips[side] = to;
            arms[side] = true;
        }
        let phase = self.open(kind, self.current.duration, arms, motion);
        self.push(phase);
    }

    /// A retreat: each named tip moves by its displacement from where the
    /// plan has it, which after a release on a resting object is its sunk
    /// face, not the face the language placed it at.
    fn retreat(&mut self, by: &[Option<Vector2<f64>>; 2], path: PathKind) {
        let goals = ArmSide::BOTH.map(|side| {
            by[side].map(|d| TipGoal {
                point: Vector2::new(self.tips[side].x, self.tips[side].y) + d,
                face: None,
            })
        });
        self.free_motion(PhaseKind::Retreat, &goals, path);
    }

    /// A grasp: `close` (each tip moves onto its face, touching), then
    /// `squeeze` (the grip rises to `force`).
    fn grasp(
        &mut self,
        object: ObjectId,
        pose: &Pose,
        contacts: &[FaceRef; 2],
        force: f64,
        friction: f64,
    ) {
        // It rests where it is, sunk into its support by its weight.
        let touch = pose.position.y;
        let sunk = self.sunk(object, pose);
        let pose = &sunk;
        if let Some(p) = self.poses.get_mut(object) {
            *p = sunk;
        }
        let mut motion = [TipMotion::Held(dummy_grasp()); 2];
        let mut grasp = [dummy_grasp(); 2];
        for side in ArmSide::BOTH {
            let c = contacts[side];
            let p = face_point(pose, &c, self.pad);
            let phi = nearest(
                phi_into(rotate(c.local_normal, pose.angle)),
                self.tips[side].phi,
            );
            let to = TipPose::new(p.x, p.y, phi);
            motion[side] = TipMotion::Free {
                from: self.tips[side],
                to,
                path: PathKind::Quintic,
            };
            self.tips[side] = to;
            grasp[side] = Grasp {
                local_point: c.local_point,
                local_normal: c.local_normal,
                phi_offset: phi - pose.angle,
            };
        }
        let half = self.current.duration / 2.0;
        let close = self.open(PhaseKind::Close, half, [true; 2], motion);
        self.push(close);
        let still = ObjectMotion::still(object, *pose, true);
        let squeeze = ForceProfile {
            start: 0.0,
            end: force,
            ramp: half,
        };
        let squeeze = self.closed(PhaseKind::Squeeze, half, &grasp, still, squeeze, friction);
        self.push(squeeze);
        self.held = Some(Held {
            object,
            pose: *pose,
            touch: Some(touch),
            grasp,
            force,
            friction,
            supported: true,
        });
    }

    /// The held object carried from `from` to `to`, the tips
    /// following at their grasps.
    fn carry(
        &mut self,
        kind: PhaseKind,
        object: ObjectId,
        [from, to]: [Pose; 2],
        path: PathKind,
        force: ForceProfile,
        rests: bool,
    ) {
        let end_touch = rests.then_some(to.position.y);
        let to = if rests { self.sunk(object, &to) } else { to };
        let Some(h) = self.held.as_mut() else { return };
        // From where it is: sunk into its support if it rested.
        let from = if h.touch.is_some() { h.pose } else { from };
        let motion = ObjectMotion {
            object,
            from,
            to,
            path,
            supported: false,
            rest: [h.touch, end_touch],
        };
        let (grasp, friction) = (h.grasp, h.friction);
        h.pose = to;
        h.touch = end_touch;
        h.force = force.end;
        h.supported = rests;
        if let Some(p) = self.poses.get_mut(object) {
            *p = to;
        }
        for side in ArmSide::BOTH {
            self.tips[side] = held_tip(&to, &grasp[side], self.pad);
        }
        let phase = self.closed(kind, self.current.duration, &grasp, motion, force, friction);
        self.push(phase);
    }

    /// Objects whose support the coming carry takes away: from its start
    /// the plan has them where they come to rest, as the checker's warning
    /// says on that step (one that falls out of the scene stays where it
    /// was; nothing can use it again).
    fn fall(&mut self, fallen: &[(ObjectId, Option<Pose>)]) {
        for &(k, rest) in fallen {
            if let Some(rest) = rest {
                let sunk = self.sunk(k, &rest);
                if let Some(p) = self.poses.get_mut(k) {
                    *p = sunk;
                }
            }
        }
    }

    /// `pose` lowered by how deep `object` sinks into what it rests on.
    fn sunk(&self, object: ObjectId, pose: &Pose) -> Pose {
        let d = self.sink.get(object).copied().unwrap_or(0.0);
        Pose::new(pose.position.x, pose.position.y - d, pose.angle)
    }

    /// A release: `unsqueeze` (the grip falls to zero), then `open` (each
    /// tip backs off its face by the standoff).
    fn release(&mut self, rest: Option<Pose>) {
        let Some(h) = self.held.take() else { return };
        // Let go in the air, it falls to where it comes to rest (sunk into
        // its support); resting, it stays.
        let after = if h.supported {
            Some(h.pose)
        } else {
            rest.map(|p| self.sunk(h.object, &p))
        };
        let half = self.current.duration / 2.0;
        let still = ObjectMotion::still(h.object, h.pose, h.supported);
        let unsqueeze = ForceProfile {
            start: h.force,
            end: 0.0,
            ramp: half,
        };
        let phase = self.closed(
            PhaseKind::Unsqueeze,
            half,
            &h.grasp,
            still,
            unsqueeze,
            h.friction,
        );
        self.push(phase);
        let mut motion = [TipMotion::Held(dummy_grasp()); 2];
        for side in ArmSide::BOTH {
            let g = &h.grasp[side];
            let p = h.pose.position
                + rotate(
                    g.local_point + g.local_normal * (self.pad + STANDOFF),
                    h.pose.angle,
                );
            let to = TipPose::new(p.x, p.y, self.tips[side].phi);
            motion[side] = TipMotion::Free {
                from: self.tips[side],
                to,
                path: PathKind::Quintic,
            };
            self.tips[side] = to;
        }
        if let (Some(p), Some(pose)) = (self.poses.get_mut(h.object), after) {
            *p = pose;
        }
        let open = self.open(PhaseKind::Open, half, [true; 2], motion);
        self.push(open);
    }

    /// A wait: holding still whatever is held, or the tips standing.
    fn wait(&mut self) {
        let duration = self.current.duration;
        let phase = match &self.held {
            Some(h) => {
                let still = ObjectMotion::still(h.object, h.pose, h.supported);
                let squeeze = ForceProfile::constant(h.force);
                self.closed(
                    PhaseKind::Wait,
                    duration,
                    &h.grasp,
                    still,
                    squeeze,
                    h.friction,
                )
            }
            None => self.open(PhaseKind::Wait, duration, [false; 2], self.standing()),
        };
        self.push(phase);
    }
}

fn dummy_grasp() -> Grasp {
    Grasp {
        local_point: Vector2::zeros(),
        local_normal: Vector2::zeros(),
        phi_offset: 0.0,
    }
}

/// The tip pose of a grasp on an object at `pose`, touching (no squeeze).
fn held_tip(pose: &Pose, g: &Grasp, pad: f64) -> TipPose {
    let p = pose.position + rotate(g.local_point + g.local_normal * pad, pose.angle);
    TipPose::new(p.x, p.y, pose.angle + g.phi_offset)
}
