//! What the pages draw, taken from a run's trace or a plan's samples: time
//! series thinned for plotting, the scene, and the frames of the replay.

use nalgebra::{Vector2, Vector3};

use crate::model::ArmModel;
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::RealPlant;
use crate::robot::{ArmSide, LinkId, LinkIndex};
use crate::run::Trace;
use crate::run::trace::LinkRow;

/// Buckets a time plot keeps per curve: each holds the smallest and the
/// largest value of its span of ticks, so chattering keeps its envelope.
pub const PLOT_BUCKETS: usize = 500;
/// Most frames the replay embeds.
pub const REPLAY_FRAMES: usize = 600;

/// One motion as the pages see it, from a run or from a plan.
pub struct Motion<'a> {
    pub time: &'a [f64],
    pub phase: &'a [u32],
    source: Source<'a>,
}

enum Source<'a> {
    Run(&'a Trace),
    Plan(&'a Plan),
}

impl<'a> Motion<'a> {
    pub fn of_trace(trace: &'a Trace) -> Motion<'a> {
        Motion {
            time: &trace.time,
            phase: &trace.phase,
            source: Source::Run(trace),
        }
    }

    pub fn of_plan(plan: &'a Plan) -> Motion<'a> {
        Motion {
            time: &plan.samples.time,
            phase: &plan.samples.phase,
            source: Source::Plan(plan),
        }
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    pub fn is_run(&self) -> bool {
        matches!(self.source, Source::Run(_))
    }

    /// The plan's sample at tick `k` (a trace of bounded size keeps every
    /// `stride`-th tick).
    pub fn sample(&self, k: usize) -> usize {
        match self.source {
            Source::Run(t) => k * t.stride,
            Source::Plan(_) => k,
        }
    }

    /// What link `l` did at tick `k` in a run (none in a plan).
    fn run_link(&self, k: usize, l: LinkId) -> Option<LinkRow> {
        match self.source {
            Source::Run(t) => t.rows.get(k).map(|r| r.links[l]),
            Source::Plan(_) => None,
        }
    }

    /// Link `l`'s angle at tick `k`, rad.
    pub fn theta(&self, k: usize, l: LinkId) -> f64 {
        match self.source {
            Source::Run(_) => self.run_link(k, l).map_or(f64::NAN, |r| r.theta),
            Source::Plan(p) => p.samples.arms[l.arm].theta[k][l.index],
        }
    }

    /// The reference model's state x̂ of link `l` (a run's only).
    pub fn model(&self, k: usize, l: LinkId) -> f64 {
        self.run_link(k, l).map_or(f64::NAN, |r| r.model)
    }

    /// The sliding surface σ of link `l` (a run's only), rad/s.
    pub fn sigma(&self, k: usize, l: LinkId) -> f64 {
        self.run_link(k, l).map_or(f64::NAN, |r| r.sigma)
    }

    /// The width φ of link `l`'s boundary layer as its controller used it
    /// (a run's only), rad/s.
    pub fn phi(&self, k: usize, l: LinkId) -> f64 {
        self.run_link(k, l).map_or(f64::NAN, |r| r.phi)
    }

    /// Joint torque of link `l`: applied in a run, needed in a plan, N·m.
    pub fn torque(&self, k: usize, l: LinkId) -> f64 {
        match self.source {
            Source::Run(_) => self.run_link(k, l).map_or(f64::NAN, |r| r.torque),
            Source::Plan(p) => p.samples.arms[l.arm].torque[k][l.index],
        }
    }

    /// The force on the tip of arm `side`: measured in a run, planned
    /// contact force in a plan, N.
    pub fn force(&self, k: usize, side: ArmSide) -> Vector2<f64> {
        match self.source {
            Source::Run(t) => t
                .rows
                .get(k)
                .map_or(Vector2::repeat(f64::NAN), |r| r.forces[side]),
            Source::Plan(p) => {
                let c = p.samples.arms[side].contact[k];
                Vector2::new(c[0], c[1])
            }
        }
    }

    /// The pose of the phase's object (x, y, angle), if the run has it.
    pub fn object(&self, k: usize) -> Option<Vector3<f64>> {
        match self.source {
            Source::Run(t) => t
                .rows
                .get(k)
                .and_then(|r| r.object)
                .filter(|v| !v.x.is_nan()),
            Source::Plan(_) => None,
        }
    }
}

/// Whether link `l`'s controller had a boundary layer: a φ above zero at
/// some tick (none under the literal law, the baselines, `boundary 0`, and
/// none in a plan).
pub fn has_layer(motion: &Motion, l: LinkId) -> bool {
    (0..motion.len()).any(|k| motion.phi(k, l) > 0.0)
}

/// Link `l`'s planned angle at sample `k` of the plan (a run's tick `k`),
/// rad; NaN past the plan's end.
pub fn planned_theta(plan: &Plan, k: usize, l: LinkId) -> f64 {
    plan.samples.arms[l.arm]
        .theta
        .get(k)
        .map_or(f64::NAN, |q| q[l.index])
}

/// The planned squeeze at tick `k` of the plan, N.
pub fn planned_squeeze(plan: &Plan, k: usize) -> f64 {
    plan.samples.squeeze.get(k).copied().unwrap_or(f64::NAN)
}

/// The planned pose of the object that phase `index` moves, at sample `k`
/// of the plan (a run's tick `k` is the plan's sample `k`), as the plan
/// keeps it.
pub fn planned_object(plan: &Plan, index: usize, k: usize) -> Option<(usize, Vector3<f64>)> {
    let motion = plan.phases.get(index)?.object?;
    let pose = plan.samples.objects.get(motion.object)?.get(k)?;
    Some((motion.object, Vector3::from(*pose)))
}

/// Thins `y` over `time` into (t, y) points: per bucket of ticks the first
/// smallest and largest values, in time order. NaN values are left out; a
/// bucket with none but NaN after one with a value leaves a gap, a point
/// (t, NaN), so that no line is drawn across it.
pub fn thin(time: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let n = time.len();
    let per = n.div_ceil(PLOT_BUCKETS).max(1);
    let mut out = Vec::with_capacity(2 * PLOT_BUCKETS + 2);
    let mut k = 0;
    while k < n {
        let end = (k + per).min(n);
        let mut lo: Option<(usize, f64)> = None;
        let mut hi: Option<(usize, f64)> = None;
        for j in k..end {
            let v = y(j);
            if v.is_nan() {
                continue;
            }
            if lo.is_none_or(|(_, l)| v < l) {
                lo = Some((j, v));
            }
            if hi.is_none_or(|(_, h)| v > h) {
                hi = Some((j, v));
            }
        }
        if let (Some(a), Some(b)) = (lo, hi) {
            let (a, b) = if a.0 <= b.0 { (a, b) } else { (b, a) };
            out.push((time[a.0], a.1));
            if b.0 != a.0 {
                out.push((time[b.0], b.1));
            }
        } else if out.last().is_some_and(|p: &(f64, f64)| !p.1.is_nan()) {
            out.push((time[k], f64::NAN));
        }
        k = end;
    }
    out
}

/// The ticks the replay shows: at most [`REPLAY_FRAMES`], evenly spaced,
/// the last one included.
pub fn frame_ticks(n: usize) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    let step = n.div_ceil(REPLAY_FRAMES).max(1);
    let mut ticks: Vec<usize> = (0..n).step_by(step).collect();
    if ticks.last() != Some(&(n - 1)) {
        ticks.push(n - 1);
    }
    ticks
}

/// The joints and tips of both arms at tick `k`.
pub fn arm_points(motion: &Motion, models: &[ArmModel; 2], k: usize) -> [[Vector2<f64>; 4]; 2] {
    ArmSide::BOTH.map(|side| {
        let theta = Vector3::from(LinkIndex::ALL.map(|i| motion.theta(k, LinkId::new(side, i))));
        models[side].joint_positions(&theta)
    })
}

/// Where every object is, tick by tick: the trace's pose of the phase's
/// object (or the plan's), and the last known pose of the others.
pub struct Objects {
    poses: Vec<Vector3<f64>>,
}

impl Objects {
    pub fn new(program: &Program) -> Objects {
        Objects {
            poses: program
                .objects
                .iter()
                .map(|o| Vector3::new(o.pose.position.x, o.pose.position.y, o.pose.angle))
                .collect(),
        }
    }

    /// Moves on to tick `k`.
    pub fn update(&mut self, motion: &Motion, plan: &Plan, k: usize) {
        let index = motion.phase[k] as usize;
        let object = plan.phases.get(index).and_then(|p| p.object);
        let Some(o) = object else { return };
        let pose = if motion.is_run() {
            motion.object(k)
        } else {
            planned_object(plan, index, motion.sample(k)).map(|(_, p)| p)
        };
        if let (Some(p), Some(slot)) = (pose, self.poses.get_mut(o.object)) {
            *slot = p;
        }
    }

    pub fn poses(&self) -> &[Vector3<f64>] {
        &self.poses
    }
}

/// The corners of an object of `width` × `height` at `pose`.
pub fn corners(width: f64, height: f64, pose: &Vector3<f64>) -> [Vector2<f64>; 4] {
    let (s, c) = pose.z.sin_cos();
    let (w, h) = (width / 2.0, height / 2.0);
    [(-w, -h), (w, -h), (w, h), (-w, h)]
        .map(|(x, y)| Vector2::new(pose.x + c * x - s * y, pose.y + s * x + c * y))
}

/// The fixtures as boxes (min, max), holes as their three walls, as the
/// script says the real plant has them.
/// The fixtures and the objects' sizes as a page draws them: a run's as
/// its plant really had them, a dry run's as the script says.
pub struct Scenery {
    /// The fixture boxes (min, max), holes as their three walls.
    pub fixtures: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// The script's index of the fixture of each box.
    pub fixture_of: Vec<usize>,
    /// Each object's width and height, m.
    pub sizes: Vec<Vector2<f64>>,
}

impl Scenery {
    pub fn of(program: &Program, real: &RealPlant) -> Scenery {
        let named = crate::run::scene::named_fixture_boxes(program, real);
        Scenery {
            fixtures: named.iter().map(|(_, b)| (b.min, b.max)).collect(),
            // Fixture names are unique in a checked program.
            fixture_of: named
                .iter()
                .map(|(name, _)| {
                    program
                        .fixtures
                        .iter()
                        .position(|f| &f.name == name)
                        .unwrap_or(usize::MAX)
                })
                .collect(),
            sizes: crate::run::scene::object_sizes(program, real),
        }
    }

    /// The corners of object `index` at `pose` (none for an object it does
    /// not know).
    pub fn corners(&self, index: usize, pose: &Vector3<f64>) -> Option<[Vector2<f64>; 4]> {
        let size = self.sizes.get(index)?;
        Some(corners(size.x, size.y, pose))
    }
}

/// A box around everything the pages draw: fixtures, objects, both arms'
/// reach, with a margin.
pub fn bounds(program: &Program, scenery: &Scenery, models: &[ArmModel; 2]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut add = |p: Vector2<f64>| {
        b[0] = b[0].min(p.x);
        b[1] = b[1].max(p.x);
        b[2] = b[2].min(p.y);
        b[3] = b[3].max(p.y);
    };
    for &(lo, hi) in &scenery.fixtures {
        add(lo);
        add(hi);
    }
    for (i, o) in program.objects.iter().enumerate() {
        let pose = Vector3::new(o.pose.position.x, o.pose.position.y, o.pose.angle);
        for c in scenery.corners(i, &pose).into_iter().flatten() {
            add(c);
        }
    }
    for m in models {
        let reach: f64 = m.lengths().iter().sum();
        add(m.base() + Vector2::new(0.0, 0.05));
        add(m.base() - Vector2::new(0.0, reach));
        add(m.base() + Vector2::new(reach * 0.3, 0.0));
        add(m.base() - Vector2::new(reach * 0.3, 0.0));
    }
    let pad = 0.05;
    [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_every_extreme_in_time_order() {
        let n = 10 * PLOT_BUCKETS;
        let time: Vec<f64> = (0..n).map(|k| k as f64).collect();
        // A spike of one tick must survive.
        let y = |k: usize| if k == 4321 { 100.0 } else { (k % 7) as f64 };
        let points = thin(&time, y);
        assert!(points.len() <= 2 * PLOT_BUCKETS);
        assert!(points.contains(&(4321.0, 100.0)));
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(thin(&time, |_| f64::NAN).is_empty());
        // A stretch with no values leaves one gap, not a line across it.
        let gappy = thin(&time, |k| {
            if (2000..3000).contains(&k) {
                f64::NAN
            } else {
                1.0
            }
        });
        let gaps: Vec<f64> = gappy.iter().filter(|p| p.1.is_nan()).map(|p| p.0).collect();
        assert_eq!(gaps, [2000.0]);
    }

    fn trace_with_phi(phi: &[f64]) -> Trace {
        let mut t = Trace::default();
        for (k, &p) in phi.iter().enumerate() {
            let link = LinkRow {
                phi: p,
                ..LinkRow::default()
            };
            let row = crate::run::trace::Row {
                links: crate::robot::Links::splat(link),
                forces: [Vector2::zeros(); 2],
                object: None,
            };
            t.push(k as f64, 0, row);
        }
        t
    }

    #[test]
    fn a_layer_is_a_phi_above_zero_at_some_tick() {
        let with = trace_with_phi(&[0.0, f64::NAN, 2.0, 0.0]);
        assert!(has_layer(&Motion::of_trace(&with), LinkId::ALL[4]));
        let none = trace_with_phi(&[0.0, f64::NAN, 0.0]);
        assert!(!has_layer(&Motion::of_trace(&none), LinkId::ALL[0]));
    }

    #[test]
    fn frames_are_bounded_and_end_on_the_last_tick() {
        for n in [1, 2, 599, 600, 601, 12_345] {
            let t = frame_ticks(n);
            assert!(t.len() <= REPLAY_FRAMES + 1, "{n}");
            assert_eq!(t[0], 0);
            assert_eq!(*t.last().unwrap(), n - 1);
        }
        assert!(frame_ticks(0).is_empty());
    }
}
