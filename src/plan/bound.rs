//! The bound Δ_iu of what interaction compensation leaves out, per phase and
//! link (eq. (14) and (16)), over every plant of the script's declared set
//! (`uncertainty { }`, or the default set). The measured tip force's share
//! is cancelled and the planned coupling is fed forward, so what is left on
//! link i at a planned sample is
//!
//! ```text
//!   r_i = Σ_k (s_k − 1)·q_ik + (S·T_u)_i + L_i·(F − F̂)·n_i
//! ```
//!
//! with s_k link k's mass factor, q_ik the generalized force on θ_i that
//! link k's mass and inertia alone produce at the planned state (the model
//! is linear in the masses and inertias, so this is exact), T_u the joints'
//! unmodelled torques (Coulomb and viscous friction, disturbances) and
//! F − F̂ the force sensor's error after its filter. Over a box of factors
//! the extremes of the affine mass term are at its corners, term by term;
//! the bound is the largest |r_i| over the phase's samples, times
//! [`TRACKING`], over M_ii. The same terms give the worst plant's joint
//! torques (the torque budget) and the lightest plant's apparent inertias
//! (the layer's discrete-time stability). docs/control.md derives them.
//!
//! Shrunk by a share f of its widths about what the script believes, every
//! term of the set is affine in f (the mass factors, the unmodelled torques
//! and the force error between the believed sensor's and the set's worst),
//! so the torque budget of a joint at a sample is the larger of two lines
//! in f, and the largest share that fits is found exactly ([`Envelope`]).

use nalgebra::{Matrix3, Vector3};

use crate::model::{ArmModel, Trig};
use crate::program::Program;
use crate::program::actual::Setting;
use crate::program::uncertainty::Extreme;
use crate::robot::{ArmSide, LinkId, Links, Robot};

/// The planned coupling input of one arm's links at one sample: the planned
/// actuator share `u` of the generalized forces less each link's own
/// inertia M_ii·θ̈_i, gravity g·γ_i·sin θ_i and tip-force share
/// −L_i·(F_x cos θ_i + F_y sin θ_i), N·m; `f` is the force on the tip.
pub fn coupling(
    model: &ArmModel,
    trig: &Trig,
    alpha: &[f64; 3],
    u: &[f64; 3],
    f: &[f64; 2],
) -> [f64; 3] {
    let mii = model.inertia_coefficients();
    let (g, gm, len) = (model.gravity(), model.gravity_moments(), model.lengths());
    std::array::from_fn(|i| {
        let (s, c) = (trig.s[i], trig.c[i]);
        u[i] - mii[(i, i)] * alpha[i] - g * gm[i] * s + len[i] * (f[0] * c + f[1] * s)
    })
}

/// The planned-state bound times this covers the states the run really
/// passes through: the tracking error moves them off the plan by a little
/// (docs/control.md measures how much the residual at the run's states
/// exceeds the planned-state bound).
pub const TRACKING: f64 = 1.1;

/// The largest per-tick gain a = M_ii/(κ_i·M'_ii) of σ inside the layer
/// the planner allows over the set: σ_(k+1) ≈ (1 − a)·σ_k never changes
/// sign from a tick's own correction, so the layer holds no limit cycle
/// (tests/uncertainty_bound.rs).
pub const CONTRACTION: f64 = 1.0;

/// How many standard deviations of the filtered force noise the bound
/// covers.
pub const NOISE_SIGMAS: f64 = 4.0;

/// What the declared set leaves the controllers not knowing, per link and
/// joint, in the terms the bound needs. Everything shrinks toward what the
/// script believes with [`Spread::shrunk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Each link's mass (and inertia) factor over the set, (lo, hi); 1 is
    /// the robot file's.
    pub factor: Links<(f64, f64)>,
    /// Largest unmodelled torque of each joint that does not depend on its
    /// rate: Coulomb friction plus a disturbance, N·m.
    pub fixed: Links<f64>,
    /// Largest |b' − b| of each joint's viscous friction, N·m·s.
    pub viscous: Links<f64>,
    /// The force sensor's error after its filter, N: [`NOISE_SIGMAS`]
    /// standard deviations of the filtered noise, at the set's worst.
    pub force_error: f64,
    /// The same of the sensor the script believes (`sensor force`), which
    /// no share of the set takes away, N.
    pub force_floor: f64,
}

impl Spread {
    /// The script's declared set (or the default set), from its extremes.
    pub fn of(program: &Program, robot: &Robot) -> Spread {
        let mut s = Spread {
            factor: Links::from_fn(|_| (1.0, 1.0)),
            fixed: Links::default(),
            viscous: Links::default(),
            force_error: 0.0,
            force_floor: 0.0,
        };
        let force = &program.settings.force;
        let mut noise = force.noise;
        let mut rate = force.rate;
        let mut disturbance: Links<f64> = Links::default();
        let mut coulomb: Links<f64> = Links::default();
        let biggest = |e: &Extreme| e.lo.abs().max(e.hi.abs());
        for e in program.uncertainty.extremes(program, robot) {
            match e.setting {
                Setting::LinkMass { link } => {
                    let m = e.nominal.unwrap_or(f64::NAN);
                    s.factor[link] = (e.lo / m, e.hi / m);
                }
                Setting::JointFriction { joint } => coulomb[joint] = biggest(&e),
                Setting::JointDisturbance { joint } => disturbance[joint] = biggest(&e),
                Setting::JointDamping { joint } => {
                    let b = e.nominal.unwrap_or(0.0);
                    s.viscous[joint] = (e.lo - b).abs().max((e.hi - b).abs());
                }
                Setting::ForceNoise => noise = noise.max(e.hi),
                // The slowest sensor filters the noise least.
                Setting::ForceRate => rate = rate.min(e.lo),
                _ => {}
            }
        }
        s.fixed = Links::from_fn(|l| coulomb[l] + disturbance[l]);
        s.force_floor = NOISE_SIGMAS * force.noise * filtered_share(force.filter, force.rate);
        s.force_error = NOISE_SIGMAS * noise * filtered_share(force.filter, rate);
        s
    }

    /// The set with every width times `f` about what the script believes:
    /// the believed sensor's noise stays.
    pub fn shrunk(&self, f: f64) -> Spread {
        Spread {
            factor: self
                .factor
                .map(|(lo, hi)| (1.0 + f * (lo - 1.0), 1.0 + f * (hi - 1.0))),
            fixed: self.fixed.map(|x| f * x),
            viscous: self.viscous.map(|x| f * x),
            force_error: self.force_floor + f * (self.force_error - self.force_floor),
            force_floor: self.force_floor,
        }
    }
}

/// The standard deviation of white noise sampled at `rate` after a
/// first-order low-pass at `cutoff` updated at the same rate, over the
/// noise's own: √(a/(2 − a)) with a = 1 − e^(−2π·cutoff/rate). 1 without a
/// filter.
pub fn filtered_share(cutoff: f64, rate: f64) -> f64 {
    if cutoff > 0.0 && rate > 0.0 {
        let a = 1.0 - (-std::f64::consts::TAU * cutoff / rate).exp();
        (a / (2.0 - a)).sqrt()
    } else {
        1.0
    }
}

/// One arm's model split by link: `parts[k]` holds link k's mass and
/// inertia alone, so the arm's generalized forces are Σ_k s_k·(what
/// `parts[k]` gives) for link-mass factors s_k (every coefficient of the
/// model is linear in the masses and inertias).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parts {
    parts: [ArmModel; 3],
}

impl Parts {
    pub fn of(robot: &Robot, side: ArmSide) -> Parts {
        let arm = robot.arm(side);
        Parts {
            parts: std::array::from_fn(|k| {
                let mut only = *arm;
                for (j, link) in only.links.iter_mut().enumerate() {
                    if j != k {
                        link.mass = 0.0;
                        link.inertia = 0.0;
                    }
                }
                ArmModel::new(&only, robot.gravity)
            }),
        }
    }

    /// Link k's share of the generalized forces at (θ, θ̇, θ̈), N·m.
    fn shares(&self, trig: &Trig, omega: &Vector3<f64>, alpha: &Vector3<f64>) -> [Vector3<f64>; 3] {
        self.parts
            .map(|p| p.mass_matrix_trig(trig) * alpha + p.bias_trig(trig, omega).total())
    }

    /// What the nominal model leaves out of each link's generalized force
    /// on the arm whose link masses are the factors `s` times the file's,
    /// at (θ, θ̇, θ̈): Σ_k (s_k − 1)·q_ik, N·m.
    pub fn mass_residual(
        &self,
        trig: &Trig,
        omega: &Vector3<f64>,
        alpha: &Vector3<f64>,
        s: [f64; 3],
    ) -> [f64; 3] {
        let q = self.shares(trig, omega, alpha);
        std::array::from_fn(|i| (0..3).map(|k| (s[k] - 1.0) * q[k][i]).sum())
    }

    /// The apparent inertia of each link, 1/(M⁻¹)_ii, of the arm whose
    /// link masses are the factors `s` times the file's; NaN if singular.
    fn apparent(&self, trig: &Trig, s: [f64; 3]) -> [f64; 3] {
        let m = (0..3).fold(Matrix3::zeros(), |m, k| {
            m + s[k] * self.parts[k].mass_matrix_trig(trig)
        });
        match m.try_inverse() {
            Some(inv) => [0, 1, 2].map(|i| 1.0 / inv[(i, i)]),
            None => [f64::NAN; 3],
        }
    }
}

/// The extremes over factors s_k ∈ [lo_k, hi_k] of Σ_k (s_k − 1)·x_k: an
/// affine function's are at the box's corners, term by term.
fn affine_extremes(factor: [(f64, f64); 3], x: [f64; 3]) -> (f64, f64) {
    (0..3).fold((0.0, 0.0), |(lo, hi), k| {
        let (a, b) = ((factor[k].0 - 1.0) * x[k], (factor[k].1 - 1.0) * x[k]);
        (lo + a.min(b), hi + a.max(b))
    })
}

/// What the bound keeps of one link over a phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// The largest residual R_i at a planned sample, N·m (NaN once any is).
    pub residual: f64,
    /// The part of it that no share of the set takes away: the believed
    /// force sensor's error on the link, L_i·[`Spread::force_floor`], N·m.
    pub floor: f64,
    /// The least apparent inertia of the link over the phase with every
    /// link at the bottom of its mass range, kg·m².
    pub lightest: f64,
    /// The joint of this link's number: the largest |T_j| the worst plant
    /// of the set needs over the phase, as a function of the share of the
    /// set's widths, N·m (the switching gain not included).
    pub budget: Envelope,
}

impl Default for Peak {
    fn default() -> Peak {
        Peak {
            residual: 0.0,
            floor: 0.0,
            lightest: f64::INFINITY,
            budget: Envelope::default(),
        }
    }
}

/// The upper envelope over shares f ∈ [0, 1] of lines a + b·f: the worst
/// plant's torque of a joint at each sample, with the set's widths times f,
/// is the larger of two such lines (one per sign of the torque), and the
/// phase's is their envelope, convex and piecewise linear. Only the lines
/// that are on the envelope somewhere in [0, 1] are kept.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    /// (a, b), by slope once compacted.
    lines: Vec<(f64, f64)>,
    /// How many lines the last compaction kept.
    kept: usize,
    /// Whether a line was NaN: the envelope is then NaN.
    nan: bool,
    /// Whether a line was infinite (and none NaN): the envelope is then
    /// infinite and no share fits.
    infinite: bool,
}

impl Envelope {
    pub fn add(&mut self, a: f64, b: f64) {
        if a.is_nan() || b.is_nan() {
            self.nan = true;
            return;
        }
        if a.is_infinite() || b.is_infinite() {
            self.infinite = true;
            return;
        }
        self.lines.push((a, b));
        if self.lines.len() > 2 * self.kept + 32 {
            self.compact();
        }
    }

    /// The envelope at share `f`, NaN if any line was not finite.
    pub fn at(&self, f: f64) -> f64 {
        if self.nan {
            return f64::NAN;
        }
        if self.infinite {
            return f64::INFINITY;
        }
        self.lines
            .iter()
            .map(|(a, b)| a + b * f)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The largest share f ∈ [0, 1] at which the envelope plus the line
    /// c + d·f stays within `limit` (0 if none does, NaN if the envelope
    /// is). Each line crosses the limit once at most; the first crossing
    /// is the envelope's.
    pub fn largest_within(&self, c: f64, d: f64, limit: f64) -> f64 {
        if self.nan || c.is_nan() || d.is_nan() {
            return f64::NAN;
        }
        if self.infinite || c.is_infinite() || d.is_infinite() {
            return 0.0;
        }
        self.lines.iter().fold(1.0f64, |f, &(a, b)| {
            let (a, b) = (a + c, b + d);
            if a > limit {
                0.0
            } else if a + b > limit {
                f.min((limit - a) / b)
            } else {
                f
            }
        })
    }

    /// Drops every line that is nowhere on the envelope in [0, 1].
    fn compact(&mut self) {
        let lines = &mut self.lines;
        lines.sort_by(|p, q| p.1.total_cmp(&q.1).then(p.0.total_cmp(&q.0)));
        // Of equal slopes the last, the highest, is kept.
        lines.dedup_by(|later, earlier| {
            if later.1 == earlier.1 {
                *earlier = *later;
                true
            } else {
                false
            }
        });
        // Where line q overtakes line p (p's slope below q's).
        let cross = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0) / (q.1 - p.1);
        let mut hull: Vec<(f64, f64)> = Vec::with_capacity(lines.len());
        for &l in lines.iter() {
            while hull.len() >= 2 {
                let (p, q) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                if cross(p, l) <= cross(p, q) {
                    hull.pop();
                } else {
                    break;
                }
            }
            // A line already overtaken before 0 is not on the envelope in
            // [0, 1].
            if hull.len() == 1 && cross(hull[0], l) <= 0.0 {
                hull.pop();
            }
            if hull.last().is_none_or(|q| cross(*q, l) < 1.0) {
                hull.push(l);
            }
        }
        self.kept = hull.len();
        *lines = hull;
    }
}

/// One planned sample of an arm, as the bound reads it.
pub struct State<'a> {
    pub trig: &'a Trig,
    /// Absolute angular rates and accelerations, rad/s, rad/s².
    pub omega: &'a Vector3<f64>,
    pub alpha: &'a Vector3<f64>,
    /// The nominal plan's joint torques, N·m.
    pub torque: &'a Vector3<f64>,
}

/// Folds one sample of arm `side` into the phase's peaks: the residual of
/// every link over the set, its lightest apparent inertia, and the worst
/// plant's joint torques.
pub fn fold(
    peaks: &mut [Peak],
    parts: &Parts,
    lengths: [f64; 3],
    spread: &Spread,
    side: ArmSide,
    x: &State<'_>,
) {
    let q = parts.shares(x.trig, x.omega, x.alpha);
    let factor = *spread.factor.arm(side);
    let fixed = *spread.fixed.arm(side);
    let viscous = *spread.viscous.arm(side);
    let rates = ArmModel::joint_angles(x.omega);
    // The unmodelled torque of each joint, and its share on each link's
    // absolute angle: u_i = T_i − T_(i+1).
    let joint: [f64; 3] = std::array::from_fn(|j| fixed[j] + viscous[j] * rates[j].abs());
    let lowest = parts.apparent(x.trig, factor.map(|f| f.0));
    for i in 0..3 {
        let (lo, hi) = affine_extremes(factor, [q[0][i], q[1][i], q[2][i]]);
        let beside = if i < 2 { joint[i + 1] } else { 0.0 };
        let force = lengths[i] * spread.force_error;
        let r = hi.max(-lo) + joint[i] + beside + force;
        let p = &mut peaks[i];
        p.residual = if r.is_nan() || p.residual.is_nan() {
            f64::NAN
        } else {
            p.residual.max(r)
        };
        p.floor = lengths[i] * spread.force_floor;
        p.lightest = p.lightest.min(lowest[i]);
        // T_j = Σ_(i≥j) u_i, so the mass terms of joint i add up the shares
        // of links i..3, and the force sensor's error likewise. At share f
        // the worst plant needs max(t + f·hi, −t − f·lo) + e₀ + f·e₁.
        let sum = |k: usize| (i..3).map(|l| q[k][l]).sum::<f64>();
        let (lo, hi) = affine_extremes(factor, [sum(0), sum(1), sum(2)]);
        let arm: f64 = (i..3).map(|l| lengths[l]).sum();
        let e0 = arm * spread.force_floor;
        let e1 = joint[i] + arm * (spread.force_error - spread.force_floor);
        let t = x.torque[i];
        p.budget.add(t + e0, hi + e1);
        p.budget.add(-t + e0, -lo + e1);
    }
}

/// Δ_iu of one phase, per link, rad/s²: [`TRACKING`] times the phase's
/// largest residual, over M_ii.
pub fn unmeasured(peaks: &Links<Peak>, models: &[ArmModel; 2]) -> Links<f64> {
    Links::from_fn(|l| TRACKING * peaks[l].residual / models[l.arm].link_inertias()[l.index])
}

/// κ_i of each link for the run: the script's κ, raised where the lightest
/// plant of the set would take σ across the layer faster than
/// [`CONTRACTION`] allows (σ_(k+1) ≈ (1 − M_ii/(κ_i·M'_ii))·σ_k inside the
/// layer). κ = 0, the pure switching law the script asks for with
/// `boundary 0`, stays 0.
pub fn layers(peaks: &[Links<Peak>], models: &[ArmModel; 2], kappa: f64) -> Links<f64> {
    Links::from_fn(|l| {
        if kappa == 0.0 {
            return 0.0;
        }
        let m = models[l.arm].link_inertias()[l.index];
        peaks.iter().fold(kappa, |k, p| {
            let need = m / (CONTRACTION * p[l].lightest);
            if need.is_finite() { k.max(need) } else { k }
        })
    })
}

/// Where the worst plant of the set does not fit a joint's torque limit
/// in a phase, with the switching gain on top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortfall {
    pub joint: LinkId,
    /// The worst plant's torque with the whole set, N·m.
    pub torque: f64,
    pub limit: f64,
    /// The largest share of the set's widths that fits (0 if none does;
    /// NaN if the torque is).
    pub fits: f64,
}

/// The joints of one phase whose torque limit the set does not fit.
pub fn budget(peaks: &Links<Peak>, limits: &Links<f64>) -> Vec<Shortfall> {
    let mut out = Vec::new();
    for joint in LinkId::ALL {
        // δ_i = M_ii·Δ_iu of the links the joint carries, which shrink with
        // the set too, down to the believed sensor's share: c + d·f.
        let arm = peaks.arm(joint.arm);
        let carried = || (joint.index.position()..3).map(|l| &arm[l]);
        let c: f64 = carried().map(|p| TRACKING * p.floor).sum();
        let d: f64 = carried().map(|p| TRACKING * (p.residual - p.floor)).sum();
        let limit = limits[joint];
        let budget = &peaks[joint].budget;
        let whole = budget.at(1.0) + c + d;
        if whole <= limit {
            continue;
        }
        let fits = budget.largest_within(c, d, limit);
        out.push(Shortfall {
            joint,
            torque: whole,
            limit,
            fits,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm_state(seed: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let theta = Vector3::new(-1.1 + seed, 0.4 - 0.3 * seed, 1.9 + 0.7 * seed);
        let omega = Vector3::new(0.8, -1.3 * seed, 0.5);
        let alpha = Vector3::new(-2.0 * seed, 3.1, -0.7);
        (theta, omega, alpha)
    }

    /// Σ_k s_k·(link k's share) is the inverse dynamics of the arm with
    /// every link's mass and inertia times s_k: the split is exact.
    #[test]
    fn the_parts_add_up_to_the_scaled_arm() {
        let robot = Robot::dual_planar();
        let side = ArmSide::Left;
        let parts = Parts::of(&robot, side);
        for (seed, s) in [
            (0.0, [1.0, 1.0, 1.0]),
            (0.3, [0.4, 1.6, 0.7]),
            (-0.5, [1.3, 0.5, 1.9]),
        ] {
            let (theta, omega, alpha) = arm_state(seed);
            let trig = Trig::new(&theta);
            let q = parts.shares(&trig, &omega, &alpha);
            let sum = q[0] * s[0] + q[1] * s[1] + q[2] * s[2];
            let mut arm = *robot.arm(side);
            for (k, link) in arm.links.iter_mut().enumerate() {
                link.mass *= s[k];
                link.inertia *= s[k];
            }
            let scaled = ArmModel::new(&arm, robot.gravity);
            let whole =
                scaled.mass_matrix_trig(&trig) * alpha + scaled.bias_trig(&trig, &omega).total();
            assert!(
                (sum - whole).amax() < 1e-12 * (1.0 + whole.amax()),
                "{sum} vs {whole}"
            );
        }
    }

    /// The extremes of the affine mass term over the box are those of its
    /// eight corners.
    #[test]
    fn affine_extremes_are_the_corners() {
        let factor = [(0.4, 1.6), (0.9, 1.2), (1.0, 2.0)];
        let x = [3.0, -7.0, 0.5];
        let (lo, hi) = affine_extremes(factor, x);
        let mut corners = Vec::new();
        for c in 0..8 {
            let pick = |k: usize| {
                if c >> k & 1 == 1 {
                    factor[k].1
                } else {
                    factor[k].0
                }
            };
            corners.push((0..3).map(|k| (pick(k) - 1.0) * x[k]).sum::<f64>());
        }
        let max = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = corners.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            (hi - max).abs() < 1e-12 && (lo - min).abs() < 1e-12,
            "{lo} {hi} vs {min} {max}"
        );
    }

    /// The residual covers the real plant's generalized force at every
    /// corner of the set, and is reached at one of them.
    #[test]
    fn the_residual_bounds_every_corner_plant() {
        let robot = Robot::dual_planar();
        let side = ArmSide::Right;
        let parts = Parts::of(&robot, side);
        let nominal = ArmModel::of(&robot, side);
        let mut spread = Spread {
            factor: Links::from_fn(|_| (1.0, 1.0)),
            fixed: Links::default(),
            viscous: Links::default(),
            force_error: 0.0,
            force_floor: 0.0,
        };
        *spread.factor.arm_mut(side) = [(0.4, 1.6), (0.5, 1.5), (0.7, 1.3)];
        let (theta, omega, alpha) = arm_state(0.2);
        let trig = Trig::new(&theta);
        let torque = Vector3::zeros();
        let mut peaks: [Peak; 3] = Default::default();
        let state = State {
            trig: &trig,
            omega: &omega,
            alpha: &alpha,
            torque: &torque,
        };
        fold(&mut peaks, &parts, nominal.lengths(), &spread, side, &state);
        let q0 = nominal.mass_matrix_trig(&trig) * alpha + nominal.bias_trig(&trig, &omega).total();
        let factor = *spread.factor.arm(side);
        let mut reached = [0.0f64; 3];
        for c in 0..8 {
            let mut arm = *robot.arm(side);
            for (k, link) in arm.links.iter_mut().enumerate() {
                let s = if c >> k & 1 == 1 {
                    factor[k].1
                } else {
                    factor[k].0
                };
                link.mass *= s;
                link.inertia *= s;
            }
            let real = ArmModel::new(&arm, robot.gravity);
            let q = real.mass_matrix_trig(&trig) * alpha + real.bias_trig(&trig, &omega).total();
            for i in 0..3 {
                let r = (q[i] - q0[i]).abs();
                assert!(
                    r <= peaks[i].residual * (1.0 + 1e-12),
                    "link {i}: {r} > {}",
                    peaks[i].residual
                );
                reached[i] = reached[i].max(r);
            }
        }
        for i in 0..3 {
            assert!(
                (reached[i] - peaks[i].residual).abs() < 1e-9,
                "link {i} not tight"
            );
        }
    }

    /// Folds a phase of varied states of the right arm over `spread` and
    /// returns its peaks.
    fn phase(parts: &Parts, lengths: [f64; 3], spread: &Spread) -> [Peak; 3] {
        let mut peaks: [Peak; 3] = Default::default();
        for k in 0..400 {
            let seed = (k as f64 * 0.37).sin();
            let (theta, omega, alpha) = arm_state(seed);
            let (omega, alpha) = (omega * (1.0 + seed), alpha * (2.0 - seed));
            let trig = Trig::new(&theta);
            let torque = Vector3::new(
                30.0 * seed,
                -12.0 + 8.0 * seed,
                3.0 * (k as f64 * 0.11).cos(),
            );
            let state = State {
                trig: &trig,
                omega: &omega,
                alpha: &alpha,
                torque: &torque,
            };
            fold(&mut peaks, parts, lengths, spread, ArmSide::Right, &state);
        }
        peaks
    }

    /// The share the budget reports is where the set shrunk by it, folded
    /// afresh, first stops fitting: a fine bisection over `Spread::shrunk`
    /// finds the same share on every joint, the believed sensor's noise
    /// kept at every share.
    #[test]
    fn the_share_that_fits_is_exact() {
        let robot = Robot::dual_planar();
        let side = ArmSide::Right;
        let parts = Parts::of(&robot, side);
        let lengths = ArmModel::of(&robot, side).lengths();
        let mut spread = Spread {
            factor: Links::from_fn(|_| (1.0, 1.0)),
            fixed: Links::from_fn(|_| 0.3),
            viscous: Links::from_fn(|_| 0.05),
            force_error: 6.0,
            force_floor: 2.0,
        };
        *spread.factor.arm_mut(side) = [(0.3, 2.5), (0.4, 2.2), (0.2, 2.8)];
        let whole = |spread: &Spread| -> Links<Peak> {
            let mut peaks = Links::<Peak>::default();
            *peaks.arm_mut(side) = phase(&parts, lengths, spread);
            peaks
        };
        let full = whole(&spread);
        let nominal = whole(&spread.shrunk(0.0));
        let mut checked = 0;
        for index in crate::robot::LinkIndex::ALL {
            let joint = LinkId::new(side, index);
            // A limit between what the believed plant and the whole set
            // need, so that the share is strictly inside (0, 1).
            let need = |p: &Links<Peak>| {
                let mut none = Links::from_fn(|_| f64::INFINITY);
                none[joint] = f64::NEG_INFINITY;
                budget(p, &none)[0].torque
            };
            let (lo, hi) = (need(&nominal), need(&full));
            let limit = lo + 0.3 * (hi - lo);
            let mut limits = Links::from_fn(|_| f64::INFINITY);
            limits[joint] = limit;
            let reported = budget(&full, &limits);
            assert_eq!(reported.len(), 1, "{joint:?}");
            let fits = reported[0].fits;
            let (mut a, mut b) = (0.0, 1.0);
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if budget(&whole(&spread.shrunk(m)), &limits).is_empty() {
                    a = m;
                } else {
                    b = m;
                }
            }
            assert!(fits > 0.0 && fits < 1.0, "{joint:?}: {fits}");
            assert!((fits - a).abs() < 1e-9, "{joint:?}: {fits} against {a}");
            checked += 1;
        }
        assert_eq!(checked, 3);
        // Shrunk to nothing, the set is the believed plant, whose sensor
        // still has its noise.
        assert_eq!(spread.shrunk(0.0).force_error, spread.force_floor);
    }

    /// The compacted envelope is the maximum of every line added, at every
    /// share.
    #[test]
    fn the_envelope_keeps_the_maximum_of_its_lines() {
        let mut env = Envelope::default();
        let mut lines = Vec::new();
        for k in 0..2000 {
            let x = k as f64 * 0.013;
            let line = (x.sin() * 5.0, (x * 1.7).cos() * 9.0);
            lines.push(line);
            env.add(line.0, line.1);
        }
        env.compact();
        assert!(env.lines.len() < 100, "{}", env.lines.len());
        for j in 0..=1000 {
            let f = j as f64 / 1000.0;
            let max = lines
                .iter()
                .map(|(a, b)| a + b * f)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (env.at(f) - max).abs() < 1e-12,
                "{f}: {} vs {max}",
                env.at(f)
            );
        }
        let mut inf = env.clone();
        inf.add(f64::INFINITY, 0.0);
        assert!(inf.at(0.5) == f64::INFINITY && inf.largest_within(0.0, 0.0, 1.0) == 0.0);
        env.add(f64::NAN, 0.0);
        assert!(env.at(0.5).is_nan() && env.largest_within(0.0, 0.0, 1.0).is_nan());
    }
}
