//! Level II: planning. A checked program becomes phases laid out in time
//! ([`phases`]), Cartesian paths for the tips and the held object
//! ([`path`], eqs. (23)–(24) of the method or quintics), joint trajectories of
//! all six links through the closed-form inverse kinematics, the torques the
//! plan needs by inverse dynamics, the reference input of every link's
//! reference model ([`reference`](mod@reference), eq. (4)), and the upper bound Δ_i of the
//! interactions on every link over every phase (eq. (14)), which sets δ_i of
//! eq. (15). Everything the plan cannot do is a [`PlanIssue`].
//!
//! The formulas are in docs/planning.md.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod bound;
pub mod collide;
pub mod error;
pub mod path;
pub mod phases;
pub mod reference;
pub mod sample;
pub mod shape;
mod squeeze;

pub use error::{Body, Obstacle, PlanError, PlanIssue, SqueezeSetBy};
pub use phases::{Chain, Phase, PhaseKind};
pub use reference::ReferenceModel;
pub use sample::{ArmTrack, PhaseStats, Samples};

use crate::model::ArmModel;
use crate::program::{ObjectId, PathKind, Pose, Program};
use crate::robot::{ArmSide, LinkIndex, Links, Robot};
use path::{Profile, SETTLE};

/// Most control periods a plan spans: ten minutes at 1 kHz (600,001
/// samples with both ends), about 240 MB.
pub const MAX_SAMPLES: usize = 600_000;
/// Longest a plan may last, s: ten minutes, whatever the control rate (the
/// checks look every [`sample::CHECK_PERIOD`], so as many checks as the
/// samples of [`MAX_SAMPLES`] at 1 kHz).
pub const MAX_DURATION: f64 = crate::program::settings::LONGEST_PLAN;

/// A plan: its phases with their figures, and its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub phases: Vec<Phase>,
    pub stats: Vec<PhaseStats>,
    /// Δ_i per phase and link, rad/s²: (1 + margin)·max|e_i| over the
    /// phase.
    pub delta: Vec<Links<f64>>,
    /// The margin of Δ_i.
    pub margin: f64,
    /// The switching gain δ_i of eq. (15) per phase and link, N·m:
    /// Δ_i·(C_i B_i)⁻¹·‖C_i‖ = Δ_i·M_ii·√(1 + λ²), with C_i = (λ, 1) the
    /// sliding surface and B_i = (0, 1/M_ii) the link's input.
    pub switching_gain: Vec<Links<f64>>,
    /// Δ_iu per phase and link, rad/s²: the bound of what interaction
    /// compensation leaves out, over every plant of the declared set
    /// ([`bound`]).
    pub unmeasured: Vec<Links<f64>>,
    /// κ_i of each link's boundary layer for the run: the script's κ,
    /// raised where the lightest plant of the set needs it
    /// ([`bound::layers`]).
    pub layers: Links<f64>,
    /// The share of the declared set's widths (about what the script
    /// believes) over which the reaching condition holds at every sample
    /// within the torque limits: 1 is the whole set; NaN (`null` in the
    /// JSON) when the plan was never sampled.
    pub certified: f64,
    pub reference: ReferenceModel,
    pub samples: Samples,
}

impl Plan {
    pub fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.end)
    }

    /// The last object the plan moves, the last phase that holds it, and
    /// where the plan leaves it: where it comes to rest once let go (a
    /// release above a support or inside a hole above its floor is planned
    /// as the fall to where it lands, sunk into its support), or where the
    /// last phase holds it if it is never let go. The run is judged against
    /// this pose, and the report prints it.
    pub fn final_object(&self) -> Option<FinalObject> {
        let (phase, motion) = self
            .phases
            .iter()
            .enumerate()
            .rev()
            .find_map(|(i, p)| p.object.map(|o| (i, o)))?;
        let last = self.phases.last()?;
        let pose = last.scene.get(motion.object).copied().unwrap_or(motion.to);
        Some(FinalObject {
            object: motion.object,
            phase,
            pose,
        })
    }

    /// What the sampler works out for arm `arm` but does not keep, at every
    /// sample: the tip's velocity and acceleration and each link's
    /// interaction. The run needs none of it; `duet plan --format json`
    /// prints it, equal to the values the checks used.
    pub fn unkept(&self, robot: &Robot, arm: ArmSide) -> Unkept {
        let model = ArmModel::of(robot, arm);
        let s = &self.samples;
        let n = s.time.len();
        let mut out = Unkept {
            tip_velocity: Vec::with_capacity(n),
            tip_acceleration: Vec::with_capacity(n),
            interaction: Vec::with_capacity(n),
        };
        for k in 0..n {
            let (v, acc) = sample::tip_rates(s, &self.phases, robot, arm, k);
            out.tip_velocity.push(v);
            out.tip_acceleration.push(acc);
            out.interaction.push(sample::interaction(s, &model, arm, k));
        }
        out
    }
}

/// The joint of an arm whose peak torque `peaks` comes closest to its limit
/// in `limits`, and that peak over the limit (the first of equals).
pub fn closest_to_limit(peaks: &[f64; 3], limits: &[f64; 3]) -> (LinkIndex, f64) {
    LinkIndex::ALL
        .into_iter()
        .map(|j| (j, peaks[j] / limits[j]))
        .fold((LinkIndex::FIRST, f64::NEG_INFINITY), |a, b| {
            if b.1 > a.1 { b } else { a }
        })
}

/// See [`Plan::final_object`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalObject {
    pub object: ObjectId,
    /// The index of the last phase that holds it.
    pub phase: usize,
    pub pose: Pose,
}

/// See [`Plan::unkept`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Unkept {
    /// (ẋ, ẏ, φ̇) of the tip.
    pub tip_velocity: Vec<[f64; 3]>,
    /// (ẍ, ÿ, φ̈) of the tip.
    pub tip_acceleration: Vec<[f64; 3]>,
    /// e_i of each link, rad/s² ([`sample::interaction_of`]).
    pub interaction: Vec<[f64; 3]>,
}

/// The plan, and what in it cannot be done (empty when it is feasible).
#[derive(Debug, Clone)]
pub struct Planned {
    pub plan: Plan,
    pub issues: Vec<PlanIssue>,
}

/// Plans `program` for `robot`.
pub fn plan(program: &Program, robot: &Robot) -> Planned {
    let settings = &program.settings;
    let dt = 1.0 / settings.sim.control;
    let reference = ReferenceModel {
        omega: std::f64::consts::TAU * settings.vss.model_frequency,
        zeta: settings.vss.model_damping,
    };
    let margin = settings.vss.margin;
    let phases = phases::phases(program, robot);
    let mut findings = sample::Findings::default();
    let duration = phases.last().map_or(0.0, |p| p.end);
    // Periods, not samples with both ends counted: ten minutes at 1 kHz is
    // 600,000 periods, and within the limit.
    let periods = (duration / dt).round();
    let samples = periods + 1.0;
    // Ten minutes is within the limit, give or take a rounding.
    let too_long = duration.is_nan() || duration > MAX_DURATION * (1.0 + 1e-12);
    if periods.is_nan() || periods > MAX_SAMPLES as f64 || too_long {
        // Report it at the step where the plan passes the limit.
        let limit_time = (MAX_SAMPLES as f64 * dt).min(MAX_DURATION);
        let op = phases
            .iter()
            .find(|p| p.end > limit_time)
            .map_or(0, |p| p.op);
        let error = PlanError::TooLong {
            duration,
            dt,
            samples: samples.min(usize::MAX as f64) as usize,
            limit: MAX_SAMPLES + 1,
            max_duration: MAX_DURATION,
        };
        return Planned {
            plan: Plan {
                stats: vec![PhaseStats::default(); phases.len()],
                delta: vec![Links::default(); phases.len()],
                switching_gain: vec![Links::default(); phases.len()],
                unmeasured: vec![Links::default(); phases.len()],
                layers: Links::from_fn(|_| settings.vss.boundary),
                // Never sampled: nothing is certified, and no share is known.
                certified: f64::NAN,
                phases,
                margin,
                reference,
                samples: Samples::default(),
            },
            issues: vec![PlanIssue { op, error }],
        };
    }
    check_paths(&phases, &mut findings);
    check_durations(&phases, dt, &mut findings);
    check_grasps(program, &mut findings);
    let sampler = sample::Sampler {
        program,
        robot,
        models: ArmSide::BOTH.map(|s| ArmModel::of(robot, s)),
        reference,
        phases: &phases,
        bound: Some((
            bound::Spread::of(program, robot),
            ArmSide::BOTH.map(|s| bound::Parts::of(robot, s)),
        )),
    };
    let (samples, stats) = sampler.run(dt, &mut findings);
    collide::check(program, robot, &phases, &samples, &mut findings);
    let delta: Vec<Links<f64>> = stats
        .iter()
        .map(|s| s.peak_interaction.map(|e| (1.0 + margin) * e))
        .collect();
    let lambda = settings.vss.surface;
    let models = ArmSide::BOTH.map(|s| ArmModel::of(robot, s));
    let inertia = Links::from_arms(models.map(|m| m.link_inertias()));
    let switching_gain = delta
        .iter()
        .map(|d| Links::from_fn(|l| d[l] * inertia[l] * (1.0 + lambda * lambda).sqrt()))
        .collect();
    let issues = root_causes(findings.issues);
    let issues = once_at_boundaries(issues, &phases, dt);
    let mut issues = squeeze::squeeze_causes(program, robot, reference, &phases, dt, issues);
    let peaks: Vec<Links<bound::Peak>> = stats.iter().map(|p| p.bound.clone()).collect();
    let certified = uncovered(&phases, &peaks, &models, &mut issues);
    // By operation, then arm (those of neither first) and joint: the same
    // every run.
    issues.sort_by_key(|i| {
        let (_, arm, joint) = i.error.key();
        (i.op, arm, joint)
    });
    let plan = Plan {
        unmeasured: peaks
            .iter()
            .map(|p| bound::unmeasured(p, &models))
            .collect(),
        layers: bound::layers(&peaks, &models, settings.vss.boundary),
        certified,
        phases,
        stats,
        delta,
        margin,
        switching_gain,
        reference,
        samples,
    };
    Planned { plan, issues }
}

/// The torque budget over the declared set: one finding on each step
/// whose worst plant of the set does not fit a joint's limit, at the joint
/// and phase where the share that fits is least (not on a step that has
/// errors of its own: the nominal plan does not hold there either).
/// Returns the share of the set's widths that fits everywhere.
fn uncovered(
    phases: &[Phase],
    peaks: &[Links<bound::Peak>],
    models: &[ArmModel; 2],
    issues: &mut Vec<PlanIssue>,
) -> f64 {
    let limits = Links::from_arms(models.map(|m| m.torque_limits()));
    let mut certified: f64 = 1.0;
    let mut found: Vec<PlanIssue> = Vec::new();
    for (phase, peak) in phases.iter().zip(peaks) {
        for short in bound::budget(peak, &limits) {
            certified = certified.min(short.fits);
            if issues.iter().any(|i| i.op == phase.op) {
                continue;
            }
            let error = PlanError::Uncovered {
                joint: short.joint,
                phase: phase.kind,
                torque: short.torque,
                limit: short.limit,
                fits: short.fits,
            };
            match found.iter_mut().find(|i| i.op == phase.op) {
                Some(i) => {
                    if error.severity() > i.error.severity() {
                        i.error = error;
                    }
                }
                None => found.push(PlanIssue {
                    op: phase.op,
                    error,
                }),
            }
        }
    }
    issues.extend(found);
    certified
}

/// Drops findings that follow from another one of the same operation and
/// arm: beyond its reach, or near it, or in a step too short to follow, an
/// arm's torques and speeds blow up, and where its numbers are not finite
/// they mean nothing; a grip on faces that do not face each other cannot be
/// judged.
fn root_causes(issues: Vec<PlanIssue>) -> Vec<PlanIssue> {
    let has = |op: usize, arm: Option<ArmSide>, f: fn(&PlanError) -> bool| {
        issues
            .iter()
            .any(|i| i.op == op && f(&i.error) && (arm.is_none() || i.error.key().1 == arm))
    };
    let faces = issues
        .iter()
        .any(|i| matches!(i.error, PlanError::FacesNotOpposed { .. }));
    issues
        .iter()
        .filter(|i| {
            let arm = i.error.key().1;
            let unreachable = has(i.op, arm, |e| matches!(e, PlanError::Unreachable { .. }));
            let singular = has(i.op, arm, |e| matches!(e, PlanError::NearSingular { .. }));
            let overflow = has(i.op, arm, |e| matches!(e, PlanError::NotFinite { .. }));
            // A step too short to follow makes speeds and forces blow up.
            let short = has(i.op, None, |e| matches!(e, PlanError::TooShort { .. }));
            match i.error {
                PlanError::NearSingular { .. } => !unreachable && !short,
                PlanError::TorqueLimit { .. }
                | PlanError::TipTooFast { .. }
                | PlanError::JointLimit { .. } => !unreachable && !singular && !short && !overflow,
                PlanError::GripSlips { .. } => !faces && !short && !overflow,
                _ => true,
            }
        })
        .cloned()
        .collect()
}

/// A pose out of reach, near singular or past a joint limit where one step
/// ends and the next begins is the doing of the step that moves there: the
/// next one only starts from it. A finding of the next step at its very
/// first instant is dropped when the step before has one of the same kind
/// and arm.
fn once_at_boundaries(issues: Vec<PlanIssue>, phases: &[Phase], dt: f64) -> Vec<PlanIssue> {
    // How far apart the checks look (sample::Sampler::run_sides).
    let span = dt.min(phases.last().map_or(dt, |p| p.end));
    let spacing = span / (span / sample::CHECK_PERIOD).ceil().max(1.0);
    let starts_there = |i: &PlanIssue| {
        let pose = matches!(
            i.error,
            PlanError::Unreachable { .. }
                | PlanError::NearSingular { .. }
                | PlanError::JointLimit { .. }
        );
        let (Some(t), Some(k)) = (i.error.time(), phases.iter().position(|p| p.op == i.op)) else {
            return false;
        };
        let Some(before) = k.checked_sub(1).map(|b| phases[b].op) else {
            return false;
        };
        pose && t - phases[k].start <= spacing * (1.0 + 1e-6)
            && issues
                .iter()
                .any(|j| j.op == before && j.error.key() == i.error.key())
    };
    let keep: Vec<bool> = issues.iter().map(|i| !starts_there(i)).collect();
    issues
        .into_iter()
        .zip(keep)
        .filter_map(|(i, k)| k.then_some(i))
        .collect()
}

/// Every phase and force ramp must last at least one control period.
fn check_durations(phases: &[Phase], dt: f64, findings: &mut sample::Findings) {
    for phase in phases {
        // A phase of no length (nothing to do) is fine; its given length,
        // not end − start, which rounds a tiny step away.
        let d = phase.length;
        if d > 0.0 && d < dt * (1.0 - 1e-9) {
            let error = PlanError::TooShort {
                what: "step",
                duration: d,
                period: dt,
            };
            findings.add(phase.op, error);
        }
        let ramp = phase.squeeze.ramp;
        if ramp > 0.0 && ramp < dt * (1.0 - 1e-9) && phase.squeeze.start != phase.squeeze.end {
            let error = PlanError::TooShort {
                what: "force ramp",
                duration: ramp,
                period: dt,
            };
            findings.add(phase.op, error);
        }
    }
}

/// Exponential paths must start at rest and end settled. Each finding names
/// an axis that moves: x (or the angle, when x stays) for (α, m), y for
/// (β, n); one finding when both pairs are the same.
fn check_paths(phases: &[Phase], findings: &mut sample::Findings) {
    for phase in phases {
        // Each path with how far it goes on x, y and the angle.
        let tips = phase.tips.iter().filter_map(|t| match t {
            phases::TipMotion::Free { path, from, to } => {
                Some((*path, [to.x - from.x, to.y - from.y, to.phi - from.phi]))
            }
            phases::TipMotion::Held(_) => None,
        });
        let object = phase.object.map(|o| {
            let d = o.to.position - o.from.position;
            (o.path, [d.x, d.y, o.to.angle - o.from.angle])
        });
        for (path, [dx, dy, da]) in tips.chain(object) {
            let PathKind::Exponential { alpha, m, beta, n } = path else {
                continue;
            };
            let first = if dx != 0.0 {
                Some("x")
            } else if da != 0.0 {
                Some("angle")
            } else {
                None
            };
            let second = (dy != 0.0).then_some("y");
            let axes: Vec<(&'static str, f64, f64)> = if (beta, n) == (alpha, m) {
                first
                    .or(second)
                    .map(|a| (a, alpha, m))
                    .into_iter()
                    .collect()
            } else {
                let x = first.map(|a| (a, alpha, m));
                x.into_iter().chain(second.map(|a| (a, beta, n))).collect()
            };
            for (axis, rate, power) in axes {
                let profile = Profile::exponential(rate, power, phase.duration());
                if power < 2.0 {
                    findings.add(phase.op, PlanError::AbruptStart { axis, power });
                }
                if profile.residual() > SETTLE {
                    let error = PlanError::Unsettled {
                        axis,
                        reached: 1.0 - profile.residual(),
                        duration: phase.duration(),
                        settling_rate: profile.settling_rate(),
                    };
                    findings.add(phase.op, error);
                }
            }
        }
    }
}

/// The two faces of a grasp must face each other (normals within 25° of
/// opposite).
fn check_grasps(program: &Program, findings: &mut sample::Findings) {
    let ops = program.tasks.iter().flat_map(|t| t.ops.iter());
    for (index, op) in ops.enumerate() {
        if let crate::program::OpKind::Grasp { contacts, .. } = &op.kind {
            let (a, b) = (contacts[0].local_normal, contacts[1].local_normal);
            let cos = a.dot(&b) / (a.norm() * b.norm());
            let off = std::f64::consts::PI - cos.clamp(-1.0, 1.0).acos();
            if off > 25f64.to_radians() {
                findings.add(index, PlanError::FacesNotOpposed { off });
            }
        }
    }
}
