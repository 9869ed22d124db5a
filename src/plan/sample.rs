//! Sampling the plan at the control rate: at every sample, each tip's pose,
//! velocity and acceleration; the joint angles, rates and accelerations of
//! all six links through the closed-form inverse kinematics; the contact
//! forces on the held object; the joint torques by inverse dynamics; the
//! reference input of each link's reference model; and each link's
//! interaction term. The checks of feasibility run on the same samples.

use nalgebra::{Vector2, Vector3};

use super::bound::{Parts, Peak, Spread, State};
use super::error::{PlanError, PlanIssue};
use super::path::Profile;
use super::phases::{self, Grasp, Phase, TipMotion};
use super::reference::ReferenceModel;
use crate::model::{ArmModel, Elbow, IkError, TipPose, Trig};
use crate::program::{ArmSide, PathKind, Program};
use crate::robot::{LinkId, LinkIndex, Links, Robot};

/// Hard limit on a planned tip speed, m/s: twice the peak speed that default
/// durations are chosen for (`lang::defaults::SPEED_LIMIT`).
pub const TIP_SPEED_LIMIT: f64 = 0.5;
/// Closest the arm may come to a singular pose: |sin(θ2 − θ1)| at least this
/// (links 1 and 2 at least 2.9° from aligned).
pub const SINGULARITY_MARGIN: f64 = 0.05;
/// The checks look at least this often, s, whatever the control rate.
pub const CHECK_PERIOD: f64 = 1e-3;

/// One instant of the plan: its time, phase and state.
struct Instant<'p> {
    t: f64,
    k: usize,
    phase: &'p Phase,
    now: Snapshot,
}

/// One arm's samples.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ArmTrack {
    /// Tip pose (x, y, φ). Its velocity and acceleration are not kept (the
    /// run does not read them): [`tip_rates`] gives them again.
    pub tip: Vec<[f64; 3]>,
    pub theta: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub alpha: Vec<[f64; 3]>,
    /// Joint torques, N·m.
    pub torque: Vec<[f64; 3]>,
    /// Reference input r_i of each link's reference model, rad.
    pub reference: Vec<[f64; 3]>,
    /// Force the object exerts on the tip (x, y), N.
    pub contact: Vec<[f64; 2]>,
    /// The planned coupling input of each link, N·m
    /// ([`super::bound::coupling`]): reference information for the local
    /// controllers.
    pub coupling: Vec<[f64; 3]>,
}

/// The plan sampled at the control rate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    /// Sample period, s.
    pub dt: f64,
    pub time: Vec<f64>,
    /// Index of the phase each sample lies in.
    pub phase: Vec<u32>,
    /// Grip force, N.
    pub squeeze: Vec<f64>,
    pub arms: [ArmTrack; 2],
    /// Each object's planned pose (x, y, ψ) at every sample, by object.
    pub objects: Vec<Vec<[f64; 3]>>,
}

/// Per-phase figures gathered while sampling.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PhaseStats {
    /// Largest |θ̇| of any link, per arm, rad/s.
    pub peak_rate: [f64; 2],
    /// Largest |T_j| per joint, N·m.
    pub peak_torque: Links<f64>,
    /// Largest tip speed per arm, m/s.
    pub peak_speed: [f64; 2],
    /// Largest |e_i| per link, rad/s².
    pub peak_interaction: Links<f64>,
    /// What the interaction bound keeps of each link over the phase
    /// ([`super::bound::fold`]).
    pub bound: Links<Peak>,
}

/// A tip's pose (x, y, φ) with its first two time derivatives.
#[derive(Debug, Clone, Copy)]
pub struct TipState {
    pub pose: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub acc: Vector3<f64>,
}

/// The time profiles of a phase's paths (the tips', the object's), worked
/// out once per phase rather than at every sample.
#[derive(Debug, Clone, Copy)]
pub struct Profiles {
    tips: [(Profile, Profile); 2],
    object: (Profile, Profile),
}

impl Profiles {
    pub fn of(phase: &Phase) -> Profiles {
        let d = phase.duration();
        let tips = phase.tips.map(|m| match m {
            TipMotion::Free { path, .. } => Profile::pair(path, d),
            TipMotion::Held(_) => Profile::pair(PathKind::Quintic, d),
        });
        let object = Profile::pair(phase.object.map_or(PathKind::Quintic, |o| o.path), d);
        Profiles { tips, object }
    }
}

/// A pose path (x, y, angle) with its derivatives at τ.
fn pose_path(
    from: [f64; 3],
    to: [f64; 3],
    (px, py): (Profile, Profile),
    tau: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sx, sy) = (px.at(tau), py.at(tau));
    let d = Vector3::new(to[0] - from[0], to[1] - from[1], to[2] - from[2]);
    // x and the angle follow (α, m); y follows (β, n).
    let s = [sx, sy, sx];
    let mut p = Vector3::zeros();
    let mut v = Vector3::zeros();
    let mut a = Vector3::zeros();
    for k in 0..3 {
        p[k] = from[k] + d[k] * s[k].s;
        v[k] = d[k] * s[k].ds;
        a[k] = d[k] * s[k].dds;
    }
    (p, v, a)
}

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn rot(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The tip of a grasp on an object moving as (p, ṗ, p̈) with squeeze
/// (F, Ḟ, F̈): the pad centre sits `pad − F/k` outside the face, so that the
/// compliant contact carries the squeeze.
fn held_tip(
    g: &Grasp,
    obj: &(Vector3<f64>, Vector3<f64>, Vector3<f64>),
    force: (f64, f64, f64),
    pad: f64,
    stiffness: f64,
) -> TipState {
    let (p, v, a) = obj;
    let psi = p[2];
    let (w, dw) = (v[2], a[2]);
    let (sn, cs) = psi.sin_cos();
    let rot = |u: Vector2<f64>| Vector2::new(cs * u.x - sn * u.y, sn * u.x + cs * u.y);
    let arm = rot(g.local_point + g.local_normal * (pad - force.0 / stiffness));
    let darm = rot(g.local_normal * (-force.1 / stiffness));
    let ddarm = rot(g.local_normal * (-force.2 / stiffness));
    let pos = Vector2::new(p[0], p[1]) + arm;
    let vel = Vector2::new(v[0], v[1]) + perp(arm) * w + darm;
    let acc =
        Vector2::new(a[0], a[1]) + perp(arm) * dw - arm * (w * w) + perp(darm) * (2.0 * w) + ddarm;
    TipState {
        pose: Vector3::new(pos.x, pos.y, psi + g.phi_offset),
        vel: Vector3::new(vel.x, vel.y, w),
        acc: Vector3::new(acc.x, acc.y, dw),
    }
}

/// Where everything is at one instant of a phase.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot {
    /// Each tip's pose (x, y, φ), velocity and acceleration.
    pub tips: [TipState; 2],
    /// The held object's pose (x, y, angle), velocity and acceleration.
    pub object: Option<(Vector3<f64>, Vector3<f64>, Vector3<f64>)>,
    /// Grip force and its first two rates.
    pub squeeze: (f64, f64, f64),
}

/// The tips, the object and the squeeze `tau` seconds into `phase`.
pub fn evaluate(phase: &Phase, tau: f64, robot: &Robot) -> Snapshot {
    evaluate_with(phase, &Profiles::of(phase), tau, robot)
}

/// The interaction e_j = θ̈_j − u_j/M̄_jj of each link of an arm with
/// accelerations `alpha` under joint torques `torque`, rad/s². The actuators'
/// share of the generalized forces is u = S·T: joint friction is part of the
/// interaction, not of the link's input.
pub fn interaction_of(model: &ArmModel, alpha: &Vector3<f64>, torque: &Vector3<f64>) -> [f64; 3] {
    let u = ArmModel::torque_to_generalized(torque);
    let mass = model.inertia_coefficients();
    std::array::from_fn(|j| alpha[j] - u[j] / mass[(j, j)])
}

/// The interaction of arm `arm`'s links at sample `k` (see
/// [`interaction_of`]), from the kept accelerations and torques.
pub fn interaction(samples: &Samples, model: &ArmModel, arm: ArmSide, k: usize) -> [f64; 3] {
    let track = &samples.arms[arm];
    interaction_of(
        model,
        &Vector3::from(track.alpha[k]),
        &Vector3::from(track.torque[k]),
    )
}

/// Arm `arm`'s planned tip velocity and acceleration at sample `k`, from the
/// path of the phase the sample lies in: the values the sampler used.
pub fn tip_rates(
    samples: &Samples,
    phases: &[Phase],
    robot: &Robot,
    arm: ArmSide,
    k: usize,
) -> ([f64; 3], [f64; 3]) {
    let Some(phase) = phases.get(samples.phase[k] as usize) else {
        return ([f64::NAN; 3], [f64::NAN; 3]);
    };
    let tip = evaluate(phase, samples.time[k] - phase.start, robot).tips[arm];
    (tip.vel.into(), tip.acc.into())
}

fn evaluate_with(phase: &Phase, profiles: &Profiles, tau: f64, robot: &Robot) -> Snapshot {
    let contact = &robot.contact;
    let squeeze = phase.squeeze.at(tau);
    let object = phase.object.map(|o| {
        let from = [o.from.position.x, o.from.position.y, o.from.angle];
        let to = [o.to.position.x, o.to.position.y, o.to.angle];
        pose_path(from, to, profiles.object, tau)
    });
    let tip = |i: usize| match phase.tips[i] {
        TipMotion::Free { from, to, .. } => {
            let (pose, vel, acc) = pose_path(
                [from.x, from.y, from.phi],
                [to.x, to.y, to.phi],
                profiles.tips[i],
                tau,
            );
            TipState { pose, vel, acc }
        }
        TipMotion::Held(g) => match &object {
            Some(obj) => held_tip(&g, obj, squeeze, contact.pad_radius, contact.tip_stiffness),
            None => TipState {
                pose: Vector3::zeros(),
                vel: Vector3::zeros(),
                acc: Vector3::zeros(),
            },
        },
    };
    Snapshot {
        tips: [tip(0), tip(1)],
        object,
        squeeze,
    }
}

/// Forces the two tips exert on the held object so that it follows its path
/// (or rests) with the planned squeeze: the two forces sum to what the
/// object's motion and weight need, their moments to its angular motion, and
/// their average push into the faces is the squeeze.
fn contact_forces(
    contacts: [Vector2<f64>; 2],
    normals: [Vector2<f64>; 2],
    centre: Vector2<f64>,
    force: Vector2<f64>,
    moment: f64,
    squeeze: f64,
) -> Option<[Vector2<f64>; 2]> {
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    let (rl, rr) = (contacts[0] - centre, contacts[1] - centre);
    let (nl, nr) = (normals[0], normals[1]);
    // With f_R = force − f_L, the moment and the squeeze give two linear
    // equations a·f_L = b for f_L:
    //   (r_L − r_R) × f_L = moment − r_R × force
    //   (n_R − n_L) · f_L = 2·squeeze + n_R · force
    let d = rl - rr;
    let a1 = Vector2::new(-d.y, d.x);
    let b1 = moment - cross(rr, force);
    let a2 = nr - nl;
    let b2 = 2.0 * squeeze + nr.dot(&force);
    let det = a1.x * a2.y - a1.y * a2.x;
    if det.abs() < 1e-12 {
        return None;
    }
    let fl = Vector2::new((b1 * a2.y - a1.y * b2) / det, (a1.x * b2 - b1 * a2.x) / det);
    Some([fl, force - fl])
}

/// Joint rates from tip rates, v = J·θ̇, in closed form: the last row of J
/// is (0, 0, 1), so θ̇3 = φ̇ and a 2×2 system with determinant
/// L1·L2·sin(θ2 − θ1) remains (zero only at a singular pose, which the
/// checks report; the rates are then set to zero).
fn solve_jacobian(model: &ArmModel, t: &Trig, v: &Vector3<f64>) -> Vector3<f64> {
    let l = model.lengths();
    let w3 = v[2];
    let bx = v[0] - l[2] * t.c[2] * w3;
    let by = v[1] - l[2] * t.s[2] * w3;
    let det = l[0] * l[1] * t.sin_diff(1, 0);
    if det.abs() < 1e-12 {
        return Vector3::zeros();
    }
    // [L1 c1  L2 c2] [θ̇1]   [bx]
    // [L1 s1  L2 s2] [θ̇2] = [by]
    let w1 = (l[1] * t.s[1] * bx - l[1] * t.c[1] * by) / det;
    let w2 = (l[0] * t.c[0] * by - l[0] * t.s[0] * bx) / det;
    Vector3::new(w1, w2, w3)
}

/// Keeps the worst finding of each kind per operation, arm and joint.
#[derive(Default)]
pub(super) struct Findings {
    pub issues: Vec<PlanIssue>,
}

impl Findings {
    pub fn add(&mut self, op: usize, error: PlanError) {
        let key = error.key();
        match self
            .issues
            .iter_mut()
            .find(|i| i.op == op && i.error.key() == key)
        {
            Some(i) if i.error.severity() < error.severity() => i.error = error,
            Some(_) => {}
            None => self.issues.push(PlanIssue { op, error }),
        }
    }
}

pub(super) struct Sampler<'a> {
    pub program: &'a Program,
    pub robot: &'a Robot,
    pub models: [ArmModel; 2],
    pub reference: ReferenceModel,
    pub phases: &'a [Phase],
    /// The declared set the interaction bound is taken over, with each
    /// arm's model split by link; `None` for a look that needs no bound.
    pub bound: Option<(Spread, [Parts; 2])>,
}

impl Sampler<'_> {
    /// Samples every `dt` from 0 to the end of the last phase. The two arms
    /// are independent once the object's path is known, so the right arm is
    /// sampled on a second thread while this one samples the left.
    pub fn run(&self, dt: f64, findings: &mut Findings) -> (Samples, Vec<PhaseStats>) {
        let (out, stats, mut left_findings) = std::thread::scope(|scope| {
            let right = std::thread::Builder::new()
                .spawn_scoped(scope, || self.run_sides(dt, &[ArmSide::Right]))
                .ok();
            match right {
                Some(handle) => {
                    let (mut out, mut stats, mut f) = self.run_sides(dt, &[ArmSide::Left]);
                    let (r_out, r_stats, r_f) = match handle.join() {
                        Ok(r) => r,
                        Err(panic) => std::panic::resume_unwind(panic),
                    };
                    let right = ArmSide::Right;
                    let [_, right_track] = r_out.arms;
                    out.arms[right] = right_track;
                    for (s, r) in stats.iter_mut().zip(&r_stats) {
                        s.peak_rate[right] = r.peak_rate[right];
                        s.peak_speed[right] = r.peak_speed[right];
                        for table in [
                            (&mut s.peak_torque, &r.peak_torque),
                            (&mut s.peak_interaction, &r.peak_interaction),
                        ] {
                            *table.0.arm_mut(right) = *table.1.arm(right);
                        }
                        *s.bound.arm_mut(right) = r.bound.arm(right).clone();
                    }
                    for issue in r_f.issues {
                        f.add(issue.op, issue.error);
                    }
                    (out, stats, f)
                }
                // No second thread to be had: both arms here.
                None => self.run_sides(dt, &ArmSide::BOTH),
            }
        });
        for issue in std::mem::take(&mut left_findings.issues) {
            findings.add(issue.op, issue.error);
        }
        (out, stats)
    }

    /// Samples the arms in `sides`; the first of them also records what is
    /// common to both (times, phases, squeeze, grip).
    fn run_sides(&self, dt: f64, sides: &[ArmSide]) -> (Samples, Vec<PhaseStats>, Findings) {
        let mut findings = Findings::default();
        let end = self.phases.last().map_or(0.0, |p| p.end);
        // Kept samples every `dt`, the last one at the very end; between two
        // of them the checks also look at `sub` evenly spaced instants, so
        // a coarse control rate does not hide what happens between samples.
        let n = (end / dt).ceil() as usize + 1;
        // (No more of them than the plan's own length needs: a period of
        // 1e300 s is not checked 1e303 times.)
        let sub = (dt.min(end) / CHECK_PERIOD).ceil().max(1.0) as usize;
        let mut out = Samples {
            dt,
            ..Samples::default()
        };
        let common = sides.first() == Some(&ArmSide::Left);
        if common {
            out.time.reserve(n);
            out.phase.reserve(n);
            out.squeeze.reserve(n);
            out.objects = vec![Vec::with_capacity(n); self.program.objects.len()];
        }
        for &side in sides {
            let track = &mut out.arms[side];
            for v in [
                &mut track.tip,
                &mut track.theta,
                &mut track.omega,
                &mut track.alpha,
                &mut track.torque,
                &mut track.reference,
                &mut track.coupling,
            ] {
                v.reserve(n);
            }
            track.contact.reserve(n);
        }
        let mut stats = vec![PhaseStats::default(); self.phases.len()];
        // The configuration each arm is in, for continuity of the IK.
        let mut last: [Option<Vector3<f64>>; 2] = [None, None];
        let mut k = 0;
        let Some(first) = self.phases.first() else {
            return (out, stats, findings);
        };
        let mut profiles = Profiles::of(first);
        for i in 0..n {
            let t0 = (i as f64 * dt).min(end);
            let t1 = ((i + 1) as f64 * dt).min(end);
            let steps = if i + 1 < n { sub } else { 1 };
            for j in 0..steps {
                let t = t0 + (t1 - t0) * j as f64 / sub as f64;
                while k + 1 < self.phases.len() && t > self.phases[k].end {
                    k += 1;
                    profiles = Profiles::of(&self.phases[k]);
                }
                let phase = &self.phases[k];
                let now = evaluate_with(phase, &profiles, t - phase.start, self.robot);
                let keep = (j == 0).then_some(&mut out);
                let at = Instant { t, k, phase, now };
                self.sample(at, sides, &mut last, keep, &mut stats[k], &mut findings);
            }
        }
        (out, stats, findings)
    }

    /// Samples the arms in `sides` at one instant: records the figures and
    /// the findings, and keeps the sample if `out` is given.
    fn sample(
        &self,
        at: Instant<'_>,
        sides: &[ArmSide],
        last: &mut [Option<Vector3<f64>>; 2],
        out: Option<&mut Samples>,
        stats: &mut PhaseStats,
        findings: &mut Findings,
    ) {
        let Instant { t, k, phase, now } = at;
        let (tips, squeeze) = (now.tips, now.squeeze);
        let common = sides.first() == Some(&ArmSide::Left);
        let tip_forces = self.object_forces(phase, &now, t, common, findings);
        let mut out = out;
        if let (true, Some(out)) = (common, out.as_deref_mut()) {
            out.time.push(t);
            out.phase.push(k as u32);
            out.squeeze.push(squeeze.0);
            for (id, poses) in out.objects.iter_mut().enumerate() {
                let pose = match (phase.object, now.object) {
                    (Some(o), Some((p, _, _))) if o.object == id => [p[0], p[1], p[2]],
                    _ => phase
                        .scene
                        .get(id)
                        .map_or([0.0; 3], |p| [p.position.x, p.position.y, p.angle]),
                };
                poses.push(pose);
            }
        }
        for &side in sides {
            let tip = tips[side];
            let model = &self.models[side];
            let pose = TipPose::new(tip.pose[0], tip.pose[1], tip.pose[2]);
            // Each arm keeps the elbow of its default for the whole plan; the
            // angles stay within half a turn of the last sample's.
            let elbow = Elbow::default_for(side);
            let theta = match last[side] {
                Some(prev) => model.inverse_kinematics_near(&pose, elbow, &prev),
                None => model.inverse_kinematics(&pose, elbow),
            };
            let theta = match theta {
                Ok(theta) => theta,
                Err(e) => {
                    let error = match e {
                        IkError::Unreachable {
                            distance,
                            reach_min,
                            reach_max,
                            ..
                        } => PlanError::Unreachable {
                            arm: side,
                            time: t,
                            distance,
                            reach_min,
                            reach_max,
                            carrying: phase.chain == super::Chain::Closed,
                        },
                        IkError::NonFinite { .. } => PlanError::NotFinite {
                            arm: side,
                            time: t,
                            quantity: "tip pose",
                        },
                    };
                    findings.add(phase.op, error);
                    // Keep the last good configuration so sampling goes on.
                    last[side].unwrap_or_else(Vector3::zeros)
                }
            };
            last[side] = Some(theta);
            let trig = Trig::new(&theta);
            let omega = solve_jacobian(model, &trig, &tip.vel);
            let jdot = model.jacobian_dot_omega_trig(&trig, &omega);
            let alpha = solve_jacobian(model, &trig, &(tip.acc - jdot));
            let f = tip_forces[side];
            // The object pushes back on the tip.
            let wrench = Vector3::new(-f.x, -f.y, 0.0);
            let terms = model.terms_trig(&trig, &omega);
            let q = terms.mass * alpha + terms.bias.total() - terms.jacobian.transpose() * wrench;
            let torque = ArmModel::generalized_to_torque(&q) - model.friction_torque(&omega);
            // The actuators' share of the generalized forces: joint friction
            // is part of the interaction, not of the link's input.
            let interaction = interaction_of(model, &alpha, &torque);
            if let Some((spread, parts)) = &self.bound {
                let state = State {
                    trig: &trig,
                    omega: &omega,
                    alpha: &alpha,
                    torque: &torque,
                };
                let peaks = stats.bound.arm_mut(side);
                super::bound::fold(peaks, &parts[side], model.lengths(), spread, side, &state);
            }
            for index in LinkIndex::ALL {
                let link = LinkId::new(side, index);
                let e = &mut stats.peak_interaction[link];
                *e = e.max(interaction[index].abs());
                let peak = &mut stats.peak_torque[link];
                *peak = peak.max(torque[index].abs());
            }
            stats.peak_rate[side] = stats.peak_rate[side].max(omega.amax());
            let speed = tip.vel.xy().norm();
            stats.peak_speed[side] = stats.peak_speed[side].max(speed);
            let measure = trig.sin_diff(1, 0).abs();
            let finite = [&theta, &omega, &alpha, &torque]
                .iter()
                .all(|v| v.iter().all(|x| x.is_finite()));
            if !finite {
                let error = PlanError::NotFinite {
                    arm: side,
                    time: t,
                    quantity: "joint trajectory or torque",
                };
                findings.add(phase.op, error);
            }
            self.check_arm(phase, side, t, &theta, measure, &torque, speed, findings);
            let Some(out) = out.as_deref_mut() else {
                continue;
            };
            let track = &mut out.arms[side];
            track.tip.push(tip.pose.into());
            track.theta.push(theta.into());
            track.omega.push(omega.into());
            track.alpha.push(alpha.into());
            track.torque.push(torque.into());
            track
                .reference
                .push(self.reference.input(&theta, &omega, &alpha).into());
            track.contact.push([-f.x, -f.y]);
            let u = ArmModel::torque_to_generalized(&torque);
            let (alpha, f) = (alpha.into(), [-f.x, -f.y]);
            let c = super::bound::coupling(model, &trig, &alpha, &u.into(), &f);
            track.coupling.push(c);
        }
    }

    /// The forces the tips exert on the held object at one instant, and the
    /// grip check (by the thread that records what is common to both arms).
    fn object_forces(
        &self,
        phase: &Phase,
        now: &Snapshot,
        t: f64,
        common: bool,
        findings: &mut Findings,
    ) -> [Vector2<f64>; 2] {
        let (Some(o), Some((p, v, a))) = (phase.object, now.object) else {
            return [Vector2::zeros(); 2];
        };
        let [TipMotion::Held(_), TipMotion::Held(_)] = phase.tips else {
            return [Vector2::zeros(); 2];
        };
        let contact = &self.robot.contact;
        // The plant's tip contact is a spring and damper at the pad centre:
        // commanded F/k inside touching, the pad moves into the face at Ḟ/k,
        // so each pushes F + c·Ḟ/k, and the forces act at the pad centres.
        let damping = if contact.tip_stiffness > 0.0 {
            contact.tip_damping / contact.tip_stiffness
        } else {
            0.0
        };
        let push = now.squeeze.0 + damping * now.squeeze.1;
        let centre = Vector2::new(p[0], p[1]);
        let contacts = now.tips.map(|tip| tip.pose.xy());
        let normals = phase.tips.map(|m| match m {
            TipMotion::Held(g) => rot(g.local_normal, p[2]),
            TipMotion::Free { .. } => Vector2::zeros(),
        });
        // Each tip pushing straight into its face.
        let pure = normals.map(|n| -n * push);
        if o.supported {
            // What it rests on carries its weight and any moment: the tips
            // only squeeze.
            return pure;
        }
        let spec = &self.program.objects[o.object];
        let inertia = spec.mass * (spec.width.powi(2) + spec.height.powi(2)) / 12.0;
        let weight = spec.mass * self.robot.gravity;
        let mut force = Vector2::new(spec.mass * a[0], spec.mass * a[1] + weight);
        let mut moment = inertia * a[2];
        // Leaving its support or coming onto it, the support carries what
        // its corner springs push: the load passes between the support and
        // the tips as the object rises off it or settles into it. In
        // proportion w to the weight it carries, the support also takes
        // what the squeeze alone does not balance, as it does at rest.
        let support = o
            .rest
            .iter()
            .flatten()
            .map(|&touch| phases::support_force(touch, p[1], v[1], contact))
            .fold(0.0, f64::max);
        if support > 0.0 {
            let w = if weight > 0.0 {
                (support / weight).min(1.0)
            } else {
                1.0
            };
            let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
            let pure_moment =
                cross(contacts[0] - centre, pure[0]) + cross(contacts[1] - centre, pure[1]);
            force += (pure[0] + pure[1]) * w - Vector2::new(0.0, support);
            moment += pure_moment * w;
        }
        let Some(mut f) = contact_forces(contacts, normals, centre, force, moment, push) else {
            return [Vector2::zeros(); 2];
        };
        if phase.kind.lets_go() {
            // Letting go of an object in the air: as the grip falls the
            // object slips down between the tips, which hold what friction
            // lets them, μ times their push, and no more.
            for (f, n) in f.iter_mut().zip(normals) {
                let along = -f.dot(&n);
                let normal = along.max(0.0);
                let tangential = *f + n * along;
                let limit = phase.friction.max(0.0) * normal;
                let slide = tangential.norm();
                let kept = if slide > limit && slide > 0.0 {
                    tangential * (limit / slide)
                } else {
                    tangential
                };
                *f = -n * normal + kept;
            }
        } else if common {
            self.check_grip(phase, t, f, normals, push, findings);
        }
        f
    }

    #[allow(clippy::too_many_arguments)]
    fn check_arm(
        &self,
        phase: &Phase,
        arm: ArmSide,
        time: f64,
        theta: &Vector3<f64>,
        measure: f64,
        torque: &Vector3<f64>,
        speed: f64,
        findings: &mut Findings,
    ) {
        let model = &self.models[arm];
        if measure < SINGULARITY_MARGIN {
            let error = PlanError::NearSingular {
                arm,
                time,
                measure,
                margin: SINGULARITY_MARGIN,
            };
            findings.add(phase.op, error);
        }
        if let Err(e) = model.check_limits(theta) {
            let error = PlanError::JointLimit {
                arm,
                joint: e.joint,
                time,
                angle: e.angle,
                min: e.min,
                max: e.max,
            };
            findings.add(phase.op, error);
        }
        let limits = model.torque_limits();
        for joint in LinkIndex::ALL {
            if torque[joint].abs() > limits[joint] {
                let error = PlanError::TorqueLimit {
                    arm,
                    joint,
                    time,
                    torque: torque[joint],
                    limit: limits[joint],
                };
                findings.add(phase.op, error);
            }
        }
        if speed > TIP_SPEED_LIMIT {
            let error = PlanError::TipTooFast {
                arm,
                time,
                speed,
                limit: TIP_SPEED_LIMIT,
            };
            findings.add(phase.op, error);
        }
    }

    /// Each contact's tangential force must stay inside its friction cone.
    fn check_grip(
        &self,
        phase: &Phase,
        time: f64,
        forces: [Vector2<f64>; 2],
        normals: [Vector2<f64>; 2],
        squeeze: f64,
        findings: &mut Findings,
    ) {
        let mu = phase.friction;
        if mu <= 0.0 {
            return;
        }
        for side in ArmSide::BOTH {
            let (f, n) = (forces[side], normals[side]);
            let push = -f.dot(&n);
            let slide = (f + n * push).norm();
            // The squeeze that would hold: the push grows one for one with it.
            let needed = slide / mu - (push - squeeze);
            if slide > mu * push + 1e-9 {
                let error = PlanError::GripSlips {
                    arm: side,
                    time,
                    force: squeeze,
                    friction: mu,
                    needed,
                    phase: phase.kind,
                };
                findings.add(phase.op, error);
            }
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn contact_forces_balance_the_object_and_carry_the_squeeze() {
        let centre = Vector2::new(0.3, -0.6);
        let contacts = [
            centre + Vector2::new(-0.04, 0.01),
            centre + Vector2::new(0.04, 0.01),
        ];
        let normals = [Vector2::new(-1.0, 0.0), Vector2::new(1.0, 0.0)];
        let force = Vector2::new(0.4, 5.2);
        let moment = 0.03;
        let f = contact_forces(contacts, normals, centre, force, moment, 12.0).unwrap();
        let sum = f[0] + f[1];
        assert!((sum - force).norm() < 1e-12);
        let cross = |r: Vector2<f64>, v: Vector2<f64>| r.x * v.y - r.y * v.x;
        let m = cross(contacts[0] - centre, f[0]) + cross(contacts[1] - centre, f[1]);
        assert!((m - moment).abs() < 1e-12);
        let push = (-f[0].dot(&normals[0]) - f[1].dot(&normals[1])) / 2.0;
        assert!((push - 12.0).abs() < 1e-12);
    }
}
