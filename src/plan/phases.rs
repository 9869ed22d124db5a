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
    ArmSide, FaceRef, ForceProfile, ObjectId, OpKind, PathKind, Pose, Primitive, Program, TipGoal,
};
use crate::robot::Robot;
use crate::span::Span;

/// Whether the arms and the object form a closed chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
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
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// `approach`, `close`, `squeeze`, `lift`, `move`, ..., `open`, `retreat`, `wait`.
    pub name: &'static str,
    /// The operation it comes from (counted across tasks) and that
    /// operation's step.
    pub op: usize,
    pub span: Span,
    pub primitive: Option<Primitive>,
    /// Times from the start of the plan, s.
    pub start: f64,
    pub end: f64,
    /// The arms that move or hold.
    pub arms: [bool; 2],
    pub chain: Chain,
    pub tips: [TipMotion; 2],
    pub object: Option<ObjectMotion>,
    /// Grip force over the phase (zero when nothing is held), N.
    pub squeeze: ForceProfile,
    /// Grip friction coefficient (when something is held).
    pub friction: f64,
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
    pose: Pose,
    grasp: [Grasp; 2],
    force: f64,
    friction: f64,
    supported: bool,
}

/// Lays the operations of every task of `program` out in time as phases.
/// The tips start at the robot's home poses.
pub fn phases(program: &Program, robot: &Robot) -> Vec<Phase> {
    let pad = robot.contact.pad_radius;
    let mut tips = [robot.left.home, robot.right.home].map(|h| TipPose::new(h[0], h[1], h[2]));
    let mut held: Option<Held> = None;
    // Where each object is now (the approach needs the angle of the face).
    let mut poses: Vec<Pose> = program.objects.iter().map(|o| o.pose).collect();
    let mut out = Vec::new();
    let mut t = 0.0;
    let ops = program.tasks.iter().flat_map(|task| task.ops.iter());
    for (index, op) in ops.enumerate() {
        // Each phase starts where the one before it ends.
        let make = |name, duration: f64, arms, chain, tips, object, squeeze, friction| Phase {
            name,
            op: index,
            span: op.span,
            primitive: op.primitive,
            start: 0.0,
            end: duration,
            arms,
            chain,
            tips,
            object,
            squeeze,
            friction,
        };
        let mut push = |out: &mut Vec<Phase>, mut phase: Phase| {
            phase.start = t;
            phase.end += t;
            t = phase.end;
            out.push(phase);
        };
        let no_force = ForceProfile::constant(0.0);
        // Tips moving on their own, no object carried.
        let free = |name, duration, arms, tips| {
            make(name, duration, arms, Chain::Open, tips, None, no_force, 0.0)
        };
        match &op.kind {
            OpKind::Approach { tips: goals, path } | OpKind::Retreat { tips: goals, path } => {
                let mut motion = tips.map(|p| TipMotion::Free {
                    from: p,
                    to: p,
                    path: PathKind::Quintic,
                });
                let mut arms = [false; 2];
                for side in ArmSide::BOTH {
                    let i = side.index();
                    let Some(TipGoal { point, face }) = goals[i] else {
                        continue;
                    };
                    let from = tips[i];
                    // Link 3 turns to point into the face it will grasp.
                    let phi = match face {
                        Some(f) => {
                            let pose = poses
                                .get(f.object)
                                .copied()
                                .unwrap_or(Pose::new(0.0, 0.0, 0.0));
                            nearest(phi_into(rotate(f.local_normal, pose.angle)), from.phi)
                        }
                        None => from.phi,
                    };
                    let to = TipPose::new(point.x, point.y, phi);
                    motion[i] = TipMotion::Free {
                        from,
                        to,
                        path: *path,
                    };
                    tips[i] = to;
                    arms[i] = true;
                }
                let name = op.kind.name();
                push(&mut out, free(name, op.duration, arms, motion));
            }
            OpKind::Grasp {
                object,
                pose,
                contacts,
                force,
                friction,
            } => {
                // Close: each tip moves onto its face, touching.
                let mut motion = [TipMotion::Held(dummy_grasp()); 2];
                let mut grasp = [dummy_grasp(); 2];
                for side in ArmSide::BOTH {
                    let i = side.index();
                    let c = contacts[i];
                    let p = face_point(pose, &c, pad);
                    let phi = nearest(phi_into(rotate(c.local_normal, pose.angle)), tips[i].phi);
                    let to = TipPose::new(p.x, p.y, phi);
                    motion[i] = TipMotion::Free {
                        from: tips[i],
                        to,
                        path: PathKind::Quintic,
                    };
                    tips[i] = to;
                    grasp[i] = Grasp {
                        local_point: c.local_point,
                        local_normal: c.local_normal,
                        phi_offset: phi - pose.angle,
                    };
                }
                let half = op.duration / 2.0;
                push(&mut out, free("close", half, [true; 2], motion));
                let still = ObjectMotion::still(*object, *pose, true);
                let squeeze = ForceProfile {
                    start: 0.0,
                    end: *force,
                    ramp: half,
                };
                let hold = grasp.map(TipMotion::Held);
                push(
                    &mut out,
                    make(
                        "squeeze",
                        half,
                        [true; 2],
                        Chain::Closed,
                        hold,
                        Some(still),
                        squeeze,
                        *friction,
                    ),
                );
                held = Some(Held {
                    object: *object,
                    pose: *pose,
                    grasp,
                    force: *force,
                    friction: *friction,
                    supported: true,
                });
            }
            OpKind::Carry {
                object,
                from,
                to,
                path,
                force,
                rests,
                ..
            } => {
                let Some(h) = held.as_mut() else { continue };
                let motion = ObjectMotion {
                    object: *object,
                    from: *from,
                    to: *to,
                    path: *path,
                    supported: false,
                };
                let hold = h.grasp.map(TipMotion::Held);
                let name = op.kind.name();
                let friction = h.friction;
                h.pose = *to;
                if let Some(p) = poses.get_mut(*object) {
                    *p = *to;
                }
                h.force = force.end;
                h.supported = *rests;
                for side in ArmSide::BOTH {
                    tips[side.index()] = held_tip(to, &h.grasp[side.index()], pad);
                }
                push(
                    &mut out,
                    make(
                        name,
                        op.duration,
                        [true; 2],
                        Chain::Closed,
                        hold,
                        Some(motion),
                        *force,
                        friction,
                    ),
                );
            }
            OpKind::Release { .. } => {
                let Some(h) = held.take() else { continue };
                let half = op.duration / 2.0;
                let still = ObjectMotion::still(h.object, h.pose, h.supported);
                let unsqueeze = ForceProfile {
                    start: h.force,
                    end: 0.0,
                    ramp: half,
                };
                let hold = h.grasp.map(TipMotion::Held);
                push(
                    &mut out,
                    make(
                        "unsqueeze",
                        half,
                        [true; 2],
                        Chain::Closed,
                        hold,
                        Some(still),
                        unsqueeze,
                        h.friction,
                    ),
                );
                // Open: each tip backs off its face by the standoff.
                let mut motion = [TipMotion::Held(dummy_grasp()); 2];
                for side in ArmSide::BOTH {
                    let i = side.index();
                    let g = &h.grasp[i];
                    let p = h.pose.position
                        + rotate(
                            g.local_point + g.local_normal * (pad + STANDOFF),
                            h.pose.angle,
                        );
                    let to = TipPose::new(p.x, p.y, tips[i].phi);
                    motion[i] = TipMotion::Free {
                        from: tips[i],
                        to,
                        path: PathKind::Quintic,
                    };
                    tips[i] = to;
                }
                push(&mut out, free("open", half, [true; 2], motion));
            }
            OpKind::Wait => match &held {
                Some(h) => {
                    let still = ObjectMotion::still(h.object, h.pose, h.supported);
                    let hold = h.grasp.map(TipMotion::Held);
                    let squeeze = ForceProfile::constant(h.force);
                    let friction = h.friction;
                    push(
                        &mut out,
                        make(
                            "wait",
                            op.duration,
                            [true; 2],
                            Chain::Closed,
                            hold,
                            Some(still),
                            squeeze,
                            friction,
                        ),
                    );
                }
                None => {
                    let motion = tips.map(|p| TipMotion::Free {
                        from: p,
                        to: p,
                        path: PathKind::Quintic,
                    });
                    push(&mut out, free("wait", op.duration, [false; 2], motion));
                }
            },
        }
    }
    out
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
