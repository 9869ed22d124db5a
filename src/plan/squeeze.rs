//! A squeeze harder than the arms can hold is one mistake, on the step that
//! sets it, not a torque limit broken on every step that keeps it. The
//! phases whose squeeze one step sets are sampled again with that squeeze
//! scaled: the findings that go away without it are its consequences, and
//! a bisection finds the largest squeeze for which the planned torques fit
//! (they grow with the squeeze, in proportion at a fixed pose).

use std::collections::HashSet;
use std::ops::Range;

use super::error::{PlanError, PlanIssue, SqueezeSetBy};
use super::phases::{Chain, Phase, PhaseKind};
use super::reference::ReferenceModel;
use super::sample::{Findings, Sampler};
use crate::model::ArmModel;
use crate::program::Program;
use crate::robot::{ArmSide, Robot};

/// The phases whose squeeze one step sets: from that step (a grasp, or a
/// step with its own `with force`) to the next such step or the end of the
/// release.
#[derive(Debug, Clone)]
struct Source {
    op: usize,
    phases: Range<usize>,
    /// The largest squeeze the step sets, N.
    force: f64,
    set_by: SqueezeSetBy,
}

/// Splits the held phases of a plan into the squeezes that steps set.
fn sources(phases: &[Phase]) -> Vec<Source> {
    let mut out: Vec<Source> = Vec::new();
    let mut open = false;
    let mut held = 0.0;
    for (k, p) in phases.iter().enumerate() {
        if p.chain == Chain::Open {
            open = false;
            continue;
        }
        let s = p.squeeze;
        // A step without a force of its own keeps the squeeze it finds; a
        // release lets it fall from there.
        let keeps = s.start == held && (s.end == held || p.kind.lets_go());
        match out.last_mut() {
            Some(source) if open && keeps => source.phases.end = k + 1,
            _ => {
                let ramp = s.ramp > 0.0 && s.start != s.end;
                let set_by = match p.kind {
                    // The grasp's own squeeze, or the grasp of a primitive.
                    PhaseKind::Squeeze if p.primitive.is_none() => SqueezeSetBy::Grasp,
                    PhaseKind::Squeeze => SqueezeSetBy::Primitive,
                    PhaseKind::Approach
                    | PhaseKind::Close
                    | PhaseKind::Lift
                    | PhaseKind::Move
                    | PhaseKind::Rotate
                    | PhaseKind::Place
                    | PhaseKind::Align
                    | PhaseKind::Insert
                    | PhaseKind::Unsqueeze
                    | PhaseKind::Open
                    | PhaseKind::Retreat
                    | PhaseKind::Wait => {
                        if ramp {
                            SqueezeSetBy::Ramp
                        } else {
                            SqueezeSetBy::Force
                        }
                    }
                };
                out.push(Source {
                    op: p.op,
                    phases: k..k + 1,
                    force: s.start.max(s.end),
                    set_by,
                });
                open = true;
            }
        }
        held = s.end;
    }
    out
}

/// Whether a finding is one that too hard a squeeze brings about: the pads
/// pressed F/k into the faces move the tips (and the links with them), and
/// the push loads the joints.
fn squeeze_kind(e: &PlanError) -> bool {
    matches!(
        e,
        PlanError::TorqueLimit { .. }
            | PlanError::Unreachable { .. }
            | PlanError::NotFinite { .. }
            | PlanError::TipTooFast { .. }
            | PlanError::JointLimit { .. }
            | PlanError::NearSingular { .. }
            | PlanError::Collision { .. }
    )
}

type Key = (
    usize,
    (std::mem::Discriminant<PlanError>, Option<ArmSide>, usize),
);

fn key(i: &PlanIssue) -> Key {
    (i.op, i.error.key())
}

/// The phases of one source, sampled on their own with another squeeze.
struct Probe<'a> {
    program: &'a Program,
    robot: &'a Robot,
    reference: ReferenceModel,
    dt: f64,
    /// The source's phases, shifted to start at t = 0.
    phases: Vec<Phase>,
    force: f64,
}

impl Probe<'_> {
    /// The findings with the squeeze scaled to peak at `force`, N, and the
    /// grip's friction `friction` if given.
    fn findings(&self, force: f64, friction: Option<f64>) -> Vec<PlanIssue> {
        let scale = if self.force > 0.0 {
            force / self.force
        } else {
            0.0
        };
        let mut phases = self.phases.clone();
        for p in &mut phases {
            p.squeeze.start *= scale;
            p.squeeze.end *= scale;
            if let Some(mu) = friction {
                p.friction = mu;
            }
        }
        let sampler = Sampler {
            program: self.program,
            robot: self.robot,
            models: ArmSide::BOTH.map(|s| ArmModel::of(self.robot, s)),
            reference: self.reference,
            phases: &phases,
            bound: None,
        };
        let mut findings = Findings::default();
        let (samples, _) = sampler.run(self.dt, &mut findings);
        super::collide::check(self.program, self.robot, &phases, &samples, &mut findings);
        findings.issues
    }

    fn keys(&self, force: f64) -> HashSet<Key> {
        self.findings(force, None)
            .iter()
            .filter(|i| squeeze_kind(&i.error))
            .map(key)
            .collect()
    }
}

/// `v` rounded down to two significant digits (95.7 → 95, 1234 → 1200).
fn floor_2(v: f64) -> f64 {
    if v <= 0.0 || !v.is_finite() {
        return 0.0;
    }
    let scale = 10f64.powi(v.log10().floor() as i32 - 1);
    (v / scale).floor() * scale
}

/// `v` rounded up to two significant digits (0.0512 → 0.052).
fn ceil_2(v: f64) -> f64 {
    if v <= 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(v.log10().floor() as i32 - 1);
    // Rounding of v / scale must not push an exact value up a step.
    ((v / scale) * (1.0 - 1e-12)).ceil() * scale
}

/// The largest squeeze in [0, `force`] for which no finding of
/// [`squeeze_kind`] beyond those of `base` (no squeeze at all) appears.
fn largest_fit(probe: &Probe<'_>, base: &HashSet<Key>, force: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, force);
    for _ in 0..100 {
        if hi - lo <= 2e-3 * hi {
            break;
        }
        // Far apart (a grip of 1e300 N): halve the exponent first.
        let floor = lo.max(1.0);
        let mid = if hi > 1e3 * floor {
            (floor * hi).sqrt()
        } else {
            0.5 * (lo + hi)
        };
        if probe.keys(mid).is_subset(base) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Replaces the findings that too hard a squeeze causes by one finding on
/// the step that sets it.
pub(super) fn squeeze_causes(
    program: &Program,
    robot: &Robot,
    reference: ReferenceModel,
    phases: &[Phase],
    dt: f64,
    issues: Vec<PlanIssue>,
) -> Vec<PlanIssue> {
    let mut issues = issues;
    for source in sources(phases) {
        let ops: HashSet<usize> = phases[source.phases.clone()].iter().map(|p| p.op).collect();
        let suspect = issues
            .iter()
            .any(|i| ops.contains(&i.op) && squeeze_kind(&i.error));
        if !suspect || source.force.is_nan() || source.force <= 0.0 {
            continue;
        }
        let start = phases[source.phases.start].start;
        let shifted = phases[source.phases.clone()]
            .iter()
            .map(|p| Phase {
                start: p.start - start,
                end: p.end - start,
                ..p.clone()
            })
            .collect();
        let probe = Probe {
            program,
            robot,
            reference,
            dt,
            phases: shifted,
            force: source.force,
        };
        let Some(error) = diagnose(&probe, &source, phases, program, robot) else {
            continue;
        };
        let (finding, caused) = error;
        issues.retain(|i| !caused.contains(&key(i)));
        issues.push(PlanIssue {
            op: source.op,
            error: finding,
        });
    }
    issues
}

/// The finding on the step that sets the squeeze, and the findings it
/// explains; `None` when the squeeze is not what the arms cannot do.
fn diagnose(
    probe: &Probe<'_>,
    source: &Source,
    phases: &[Phase],
    program: &Program,
    robot: &Robot,
) -> Option<(PlanError, HashSet<Key>)> {
    let full = probe.findings(source.force, None);
    let base = probe.keys(0.0);
    let caused: HashSet<Key> = full
        .iter()
        .filter(|i| squeeze_kind(&i.error))
        .map(key)
        .filter(|k| !base.contains(k))
        .collect();
    if caused.is_empty() {
        return None;
    }
    let fits = floor_2(largest_fit(probe, &base, source.force));
    // What the squeeze would do: the torque furthest over its limit, or
    // else the first of its consequences.
    let worst = full
        .iter()
        .filter(|i| caused.contains(&key(i)))
        .filter_map(|i| match i.error {
            PlanError::TorqueLimit { torque, limit, .. } if torque.is_finite() && limit > 0.0 => {
                Some((torque.abs() / limit, i.error.clone()))
            }
            _ => None,
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, e)| e);
    let first = &phases[source.phases.start];
    let object = first.object.map(|o| o.object)?;
    let mass = program.objects.get(object)?.mass;
    let weight = mass * robot.gravity;
    let friction = first.friction;
    // What holds the weight at rest: 2·μ·F ≥ m·g.
    let hold = if friction > 0.0 {
        weight / (2.0 * friction)
    } else {
        f64::INFINITY
    };
    let slips = |force: f64, mu: Option<f64>| {
        probe
            .findings(force, mu)
            .iter()
            .any(|i| matches!(i.error, PlanError::GripSlips { .. }))
    };
    let because = worst.map(Box::new);
    if fits > 0.0 && fits >= hold && !slips(fits, None) {
        let error = PlanError::SqueezeTooHard {
            force: source.force,
            fits,
            because,
            set_by: source.set_by,
        };
        return Some((error, caused));
    }
    // Where the arms cannot carry the object even without a squeeze, its
    // weight or its motion is the cause, not the friction.
    if hold > fits && base.is_empty() {
        // No squeeze the arms can hold carries the weight with this
        // friction: twice the friction the weight needs at the squeeze that
        // fits, as the default grip has twice the squeeze it needs.
        let needed = if fits > 0.0 {
            ceil_2(weight / fits)
        } else {
            f64::INFINITY
        };
        let helps = needed <= 1.0 && !slips(fits, Some(needed));
        let error = PlanError::FrictionTooLow {
            friction,
            hold,
            fits,
            friction_needed: helps.then_some(needed),
            // With friction 1 and the default's factor of two.
            mass_fits: if robot.gravity > 0.0 {
                fits / robot.gravity
            } else {
                f64::INFINITY
            },
            set_by: source.set_by,
        };
        return Some((error, caused));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_significant_digits() {
        assert_eq!(floor_2(95.7), 95.0);
        assert_eq!(floor_2(1234.0), 1200.0);
        assert!((floor_2(3.47) - 3.4).abs() < 1e-12);
        assert_eq!(floor_2(0.0), 0.0);
        assert!((ceil_2(0.0512) - 0.052).abs() < 1e-15);
        assert!((ceil_2(0.05) - 0.05).abs() < 1e-15);
        assert_eq!(ceil_2(4.5), 4.5);
    }
}
