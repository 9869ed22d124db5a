//! Level II: nothing passes through anything. Along the whole plan, from
//! the start pose on, every link of both arms (a capsule of radius
//! [`LINK_RADIUS`] around the segment from joint to joint), each fingertip
//! pad (a disc of the robot's `pad_radius`) and the held object (its box)
//! are checked against every fixture box and every object not held, and
//! the links of the two arms against each other. The pads and link 3 touch
//! the object they grasp on purpose, and a set-down object touches its
//! support: those are contacts. Anything deeper than [`TOLERANCE`] is a
//! collision, reported once per body and obstacle at the step where it
//! starts, with its deepest point. docs/planning.md documents the geometry.

use std::collections::HashMap;

use nalgebra::{Vector2, Vector3};

use super::Chain;
use super::error::{Body, Obstacle, PlanError};
use super::phases::{Phase, PhaseKind};
use super::sample::{Findings, Samples};
use super::shape::{self, Turned};
use crate::model::{ArmModel, Trig};
use crate::program::Program;
use crate::program::geometry::FixtureBox;
use crate::robot::{ArmSide, LinkId, LinkIndex, Robot};

/// Half the width of a link: the radius of its capsule, m.
pub const LINK_RADIUS: f64 = 0.01;

/// Overlap below which two shapes touch rather than collide, m: an object at
/// rest sinks into its support by m·g/k, some 25 µm for half a kilogram.
pub const TOLERANCE: f64 = 1.0e-3;

/// How far the check looks around each part, m: a part farther than this
/// from everything is clear by at least this much, and the check skips the
/// instants in which nothing can move that far.
const LOOK: f64 = 0.05;

type V = Vector2<f64>;

/// A fixture box, named by its fixture.
struct Block {
    fixture: usize,
    min: V,
    max: V,
}

/// The fixture boxes of a program, holes as their three blocks.
fn blocks(program: &Program) -> Vec<Block> {
    let mut out = Vec::new();
    for (fixture, f) in program.fixtures.iter().enumerate() {
        out.extend(
            FixtureBox::of_shape(&f.shape, None)
                .into_iter()
                .map(|b| Block {
                    fixture,
                    min: b.min,
                    max: b.max,
                }),
        );
    }
    out
}

/// Who collides, for reporting once: an arm (whichever of its parts) or
/// the held object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Who {
    Arm(ArmSide),
    /// The two arms against each other.
    Arms,
    Object(usize),
}

impl Who {
    /// Its slot among the counts of collisions going on: the two arms, the
    /// arms against each other, then the objects.
    fn slot(self) -> usize {
        match self {
            Who::Arm(ArmSide::Left) => 0,
            Who::Arm(ArmSide::Right) => 1,
            Who::Arms => 2,
            Who::Object(i) => 3 + i,
        }
    }
}

/// With what, for reporting once: a fixture (whichever of its blocks), an
/// object, or the other arm (whichever of its links).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum What {
    Fixture(usize),
    Object(usize),
    OtherArm,
}

/// One overlap at one instant: which part, into what, how deep.
#[derive(Debug, Clone, Copy)]
struct Overlap {
    what: What,
    part: Body,
    obstacle: Obstacle,
    depth: f64,
    /// How much higher the part would have to be to pass over the obstacle.
    rise: f64,
}

/// One collision while it lasts.
#[derive(Debug, Clone, Copy)]
struct Episode {
    op: usize,
    start: f64,
    /// The deepest instant.
    time: f64,
    deepest: Overlap,
    /// The most the part would have to rise, over the whole collision:
    /// the deepest instant need not be the lowest.
    rise: f64,
}

/// What one body against one obstacle has done so far.
#[derive(Debug, Clone, Copy, Default)]
struct Pair {
    open: Option<Episode>,
    /// Reported already: one finding per body and obstacle.
    done: bool,
}

/// Every object's box at one instant, and which the tips hold or touch.
struct Scene {
    objects: Vec<Turned>,
    held: Option<usize>,
    /// The object the pads and link 3 may touch: held, or being grasped or
    /// let go.
    touched: Option<usize>,
    /// Objects dropping in this phase ([`Phase::falling`]): not obstacles.
    falling: Vec<usize>,
}

/// Whether two bounding boxes (low and high corners) come within `gap`.
fn near(a: (V, V), b: (V, V), gap: f64) -> bool {
    a.1.x + gap > b.0.x && b.1.x + gap > a.0.x && a.1.y + gap > b.0.y && b.1.y + gap > a.0.y
}

/// The box around a set of points.
fn bounds(points: &[V; 4]) -> (V, V) {
    let mut lo = points[0];
    let mut hi = points[0];
    for p in &points[1..] {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// The box around a segment.
fn bounds2(a: V, b: V) -> (V, V) {
    (a.inf(&b), a.sup(&b))
}

/// Keeps the deepest overlap of each obstacle.
fn deepest(all: &mut Vec<Overlap>) {
    all.sort_by(|a, b| a.what.cmp(&b.what).then(b.depth.total_cmp(&a.depth)));
    all.dedup_by(|a, b| a.what == b.what);
}

/// The checker's state along the plan.
struct Check {
    blocks: Vec<Block>,
    models: [ArmModel; 2],
    pad: f64,
    pairs: HashMap<(Who, What), Pair>,
    /// How many collisions of each [`Who`] are going on now.
    open: Vec<usize>,
    found: Vec<Episode>,
}

impl Check {
    /// Records what `who` overlaps at time `t`; every pair not listed, or
    /// listed no deeper than [`TOLERANCE`], is clear.
    fn record(&mut self, who: Who, overlaps: &[Overlap], t: f64, op: usize) {
        let w = who.slot();
        let deep = |o: &&Overlap| o.depth > TOLERANCE;
        // Nearly always: nothing touches, and nothing did.
        if self.open[w] == 0 && !overlaps.iter().any(|o| deep(&o)) {
            return;
        }
        for o in overlaps.iter().filter(deep) {
            let pair = self.pairs.entry((who, o.what)).or_default();
            if pair.done {
                continue;
            }
            if pair.open.is_none() {
                self.open[w] += 1;
            }
            let e = pair.open.get_or_insert(Episode {
                op,
                start: t,
                time: t,
                deepest: *o,
                rise: o.rise,
            });
            e.rise = e.rise.max(o.rise);
            if o.depth > e.deepest.depth {
                (e.time, e.deepest) = (t, *o);
            }
        }
        for (&(p, what), pair) in self.pairs.iter_mut() {
            let still = overlaps.iter().filter(deep).any(|o| o.what == what);
            if p == who
                && !still
                && let Some(e) = pair.open.take()
            {
                pair.done = true;
                self.open[w] -= 1;
                self.found.push(e);
            }
        }
    }

    /// Closes every collision still going at the end of the plan.
    fn finish(mut self) -> Vec<Episode> {
        for pair in self.pairs.values_mut() {
            if let Some(e) = pair.open.take() {
                self.found.push(e);
            }
        }
        self.found
    }

    /// One instant: both arms' sines and cosines `trig`, the objects as in
    /// `scene`.
    /// Returns the clearance: how far every part is from touching anything
    /// (at most [`LOOK`]; negative while something touches).
    fn instant(&mut self, t: f64, op: usize, trig: &[Trig; 2], scene: &Scene) -> f64 {
        let joints = ArmSide::each(|side| self.models[side].joint_positions_trig(&trig[side]));
        let mut overlaps = Vec::new();
        let mut clearance = LOOK;
        let mut seen = |overlaps: &[Overlap]| {
            for o in overlaps {
                clearance = clearance.min(-o.depth);
            }
        };
        for side in ArmSide::BOTH {
            overlaps.clear();
            self.arm(side, &joints[side], scene, &mut overlaps);
            seen(&overlaps);
            self.record(Who::Arm(side), &overlaps, t, op);
        }
        overlaps.clear();
        arms(&joints, &mut overlaps);
        seen(&overlaps);
        self.record(Who::Arms, &overlaps, t, op);
        if let Some(h) = scene.held {
            overlaps.clear();
            self.held(h, scene, &mut overlaps);
            seen(&overlaps);
            self.record(Who::Object(h), &overlaps, t, op);
        }
        clearance
    }

    /// One arm's links and pad against the fixtures and the objects.
    fn arm(&self, side: ArmSide, joints: &[V; 4], scene: &Scene, out: &mut Vec<Overlap>) {
        let reach = LINK_RADIUS.max(self.pad) + LOOK;
        let around = bounds(joints);
        // Link 3 less its pad: the pad is the disc at the tip.
        let tip = joints[3];
        let d = tip - joints[2];
        let len = d.norm();
        let wrist_end = if len > 2.0 * self.pad {
            tip - d * (2.0 * self.pad / len)
        } else {
            joints[2]
        };
        let ends = |index: LinkIndex| match index {
            // Link 3 less its pad, which the pad's own check covers.
            LinkIndex::LAST => (joints[2], wrist_end),
            _ => index.ends(joints),
        };
        let mut push =
            |what, obstacle, top: f64, skip_wrist: bool, seg: &dyn Fn(V, V) -> f64, pt: f64| {
                for index in LinkIndex::ALL {
                    let (p, q) = ends(index);
                    if !(skip_wrist && index == LinkIndex::LAST) {
                        out.push(Overlap {
                            what,
                            part: Body::Link(LinkId::new(side, index)),
                            obstacle,
                            depth: LINK_RADIUS - seg(p, q),
                            rise: top + LINK_RADIUS - p.y.min(q.y),
                        });
                    }
                }
                if !skip_wrist {
                    out.push(Overlap {
                        what,
                        part: Body::Pad(side),
                        obstacle,
                        depth: self.pad - pt,
                        rise: top + self.pad - tip.y,
                    });
                }
            };
        for block in &self.blocks {
            if near(around, (block.min, block.max), reach) {
                let f = block.fixture;
                let seg = |p, q| shape::segment_box(p, q, block.min, block.max);
                let pt = shape::point_box(tip, block.min, block.max);
                push(
                    What::Fixture(f),
                    Obstacle::Fixture(f),
                    block.max.y,
                    false,
                    &seg,
                    pt,
                );
            }
        }
        for (o, object) in scene.objects.iter().enumerate() {
            if near(around, object.bounds(), reach) && !scene.falling.contains(&o) {
                let (lo, hi) = (-object.half, object.half);
                let seg = |p, q| shape::segment_box(object.local(p), object.local(q), lo, hi);
                let pt = shape::point_box(object.local(tip), lo, hi);
                let touched = scene.touched == Some(o);
                let top = object.bounds().1.y;
                push(What::Object(o), Obstacle::Object(o), top, touched, &seg, pt);
            }
        }
        deepest(out);
    }

    /// The held object against the fixtures and the other objects.
    fn held(&self, h: usize, scene: &Scene, out: &mut Vec<Overlap>) {
        let object = &scene.objects[h];
        let around = object.bounds();
        for block in &self.blocks {
            if near(around, (block.min, block.max), LOOK) {
                let centre = (block.min + block.max) / 2.0;
                let fixed = Turned::new(centre, (block.max - block.min) / 2.0, 0.0);
                out.push(Overlap {
                    what: What::Fixture(block.fixture),
                    part: Body::Object(h),
                    obstacle: Obstacle::Fixture(block.fixture),
                    depth: shape::box_box(object, &fixed),
                    rise: block.max.y - around.0.y,
                });
            }
        }
        for (o, other) in scene.objects.iter().enumerate() {
            if o != h && near(around, other.bounds(), LOOK) && !scene.falling.contains(&o) {
                out.push(Overlap {
                    what: What::Object(o),
                    part: Body::Object(h),
                    obstacle: Obstacle::Object(o),
                    depth: shape::box_box(object, other),
                    rise: other.bounds().1.y - around.0.y,
                });
            }
        }
        deepest(out);
    }
}

/// The links of the two arms against each other.
fn arms(joints: &[[V; 4]; 2], out: &mut Vec<Overlap>) {
    let [l, r] = joints;
    if !near(bounds(l), bounds(r), 2.0 * LINK_RADIUS + LOOK) {
        return;
    }
    for i in LinkIndex::ALL {
        for j in LinkIndex::ALL {
            let ((l0, l1), (r0, r1)) = (i.ends(l), j.ends(r));
            let (a, b) = (bounds2(l0, l1), bounds2(r0, r1));
            if !near(a, b, 2.0 * LINK_RADIUS + LOOK) {
                continue;
            }
            let gap = shape::segment_segment(l0, l1, r0, r1);
            out.push(Overlap {
                what: What::OtherArm,
                part: Body::Link(LinkId::new(ArmSide::Left, i)),
                obstacle: Obstacle::Link(LinkId::new(ArmSide::Right, j)),
                depth: 2.0 * LINK_RADIUS - gap,
                rise: f64::NAN,
            });
        }
    }
    deepest(out);
}

/// The object the tips touch in phase `p`: the held one, or the one a
/// `close` is about to grasp or an `open` has let go.
fn touched(phases: &[Phase], p: usize) -> Option<usize> {
    let of = |i: usize| phases.get(i).and_then(|q| q.object).map(|o| o.object);
    match phases[p].kind {
        PhaseKind::Close => of(p + 1),
        PhaseKind::Open => p.checked_sub(1).and_then(of),
        PhaseKind::Approach
        | PhaseKind::Squeeze
        | PhaseKind::Lift
        | PhaseKind::Move
        | PhaseKind::Rotate
        | PhaseKind::Place
        | PhaseKind::Align
        | PhaseKind::Insert
        | PhaseKind::Unsqueeze
        | PhaseKind::Retreat
        | PhaseKind::Wait => of(p),
    }
}

/// Sets `scene` to sample `k`, or to `f` of the way to the next; an
/// object's box is turned again only when its pose changes.
fn update_scene(
    scene: &mut Scene,
    poses: &mut [[f64; 3]],
    program: &Program,
    phases: &[Phase],
    s: &Samples,
    k: usize,
    f: f64,
) {
    let p = s.phase[k] as usize;
    let phase = &phases[p];
    // Poses jump where a phase hands an object a new rest: no sliding
    // between the two.
    let next = (k + 1).min(s.time.len() - 1);
    let next = if s.phase[next] == s.phase[k] { next } else { k };
    for (i, (o, track)) in program.objects.iter().zip(&s.objects).enumerate() {
        let (a, b) = (track[k], track[next]);
        let pose: [f64; 3] = std::array::from_fn(|j| a[j] + f * (b[j] - a[j]));
        if pose != poses[i] {
            poses[i] = pose;
            scene.objects[i] = Turned::new(
                V::new(pose[0], pose[1]),
                V::new(o.width / 2.0, o.height / 2.0),
                pose[2],
            );
        }
    }
    scene.held = phase
        .object
        .filter(|_| phase.chain == Chain::Closed)
        .map(|o| o.object);
    scene.touched = touched(phases, p);
    scene.falling.clone_from(&phase.falling);
}

/// How far any point of the arms or of the objects can move from sample
/// `k` to the next, m (zero at the last): a point of an arm moves at most
/// Σ L_i·|Δθ_i|, a point of an object at most its centre's shift plus its
/// half diagonal times its turn. Two arms approach each other by at most the
/// sum of their moves.
fn motion(s: &Samples, program: &Program, lengths: &[[f64; 3]; 2], k: usize) -> f64 {
    let Some(next) = (k + 1 < s.time.len()).then_some(k + 1) else {
        return 0.0;
    };
    let mut moved = 0.0;
    for side in ArmSide::BOTH {
        let (track, lengths) = (&s.arms[side].theta, &lengths[side]);
        for i in LinkIndex::ALL {
            moved += lengths[i] * (track[next][i] - track[k][i]).abs();
        }
    }
    for (o, poses) in program.objects.iter().zip(&s.objects) {
        let (a, b) = (poses[k], poses[next]);
        let shift = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let half = (o.width.powi(2) + o.height.powi(2)).sqrt() / 2.0;
        moved += shift + half * (b[2] - a[2]).abs();
    }
    moved
}

/// Checks the whole plan and adds a [`PlanError::Collision`] for each body
/// and obstacle that meet, at the step where they first do.
pub(super) fn check(
    program: &Program,
    robot: &Robot,
    phases: &[Phase],
    s: &Samples,
    findings: &mut Findings,
) {
    if s.time.is_empty() || phases.is_empty() {
        return;
    }
    let n_objects = program.objects.len().min(s.objects.len());
    let mut check = Check {
        blocks: blocks(program),
        models: ArmSide::each(|side| ArmModel::of(robot, side)),
        pad: robot.contact.pad_radius,
        pairs: HashMap::new(),
        open: vec![0; 3 + n_objects],
        found: Vec::new(),
    };
    let mut scene = Scene {
        objects: vec![Turned::new(V::zeros(), V::zeros(), 0.0); n_objects],
        held: None,
        touched: None,
        falling: Vec::new(),
    };
    let mut poses = vec![[f64::NAN; 3]; n_objects];
    let theta_at = |side: ArmSide, k: usize| Vector3::from(s.arms[side].theta[k]);
    // Each instant's sines and cosines from the last one's: they are close.
    let mut last = ArmSide::each(|side| theta_at(side, 0));
    let mut trig = last.map(|th| Trig::new(&th));
    let lengths = check.models.map(|m| m.lengths());
    // Conservative advancement: after an instant that is clear by c, no
    // instant needs a look until the parts may have moved c between them.
    let mut budget = -1.0;
    for k in 0..s.time.len() {
        let moved = motion(s, program, &lengths, k);
        // Between samples as often as keeps each look within half a link
        // radius of the last: a fast motion does not tunnel.
        let n = (moved / (0.5 * LINK_RADIUS)).ceil().clamp(1.0, 64.0);
        let n = if n.is_finite() { n as usize } else { 1 };
        let next = (k + 1).min(s.time.len() - 1);
        // A new phase may hand the pads another object: look again.
        if k > 0 && s.phase[k] != s.phase[k - 1] {
            budget = -1.0;
        }
        for j in 0..n {
            if budget > 0.0 {
                budget -= moved / n as f64;
                continue;
            }
            let f = j as f64 / n as f64;
            let t = s.time[k] + f * (s.time[next] - s.time[k]);
            for side in ArmSide::BOTH {
                let (p, q) = (theta_at(side, k), theta_at(side, next));
                let theta = p + (q - p) * f;
                trig[side] = trig[side].near(&last[side], &theta);
                last[side] = theta;
            }
            update_scene(&mut scene, &mut poses, program, phases, s, k, f);
            let op = phases[s.phase[k] as usize].op;
            // Skipped instants could not reach past the tolerance.
            budget = check.instant(t, op, &trig, &scene) + TOLERANCE - moved / n as f64;
        }
    }
    let name = |i: usize| program.objects.get(i).map_or("", |o| o.name.as_str());
    let found = check.finish();
    // The arms follow the object they carry: when it runs into something,
    // their links running into the same thing in the same step are that
    // one mistake, not more.
    let carried: Vec<(usize, Obstacle)> = found
        .iter()
        .filter(|e| matches!(e.deepest.part, Body::Object(_)))
        .map(|e| (e.op, e.deepest.obstacle))
        .collect();
    let follows = |e: &Episode| {
        !matches!(e.deepest.part, Body::Object(_)) && carried.contains(&(e.op, e.deepest.obstacle))
    };
    for e in found.iter().filter(|e| !follows(e)) {
        let body_name = match e.deepest.part {
            Body::Object(i) => name(i).to_string(),
            _ => String::new(),
        };
        let obstacle_name = match e.deepest.obstacle {
            Obstacle::Fixture(i) => program
                .fixtures
                .get(i)
                .map_or(String::new(), |f| f.name.clone()),
            Obstacle::Object(i) => name(i).to_string(),
            Obstacle::Link(..) => String::new(),
        };
        let error = PlanError::Collision {
            body: e.deepest.part,
            obstacle: e.deepest.obstacle,
            body_name,
            obstacle_name,
            rise: e.rise,
            start: e.start,
            time: e.time,
            depth: e.deepest.depth,
        };
        findings.add(e.op, error);
    }
}
