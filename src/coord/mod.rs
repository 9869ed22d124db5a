//! Level III: joint-level coordination. At every control tick the
//! coordinator samples the force sensors, works out what each of the six
//! local controllers receives (its own measured state, its reference input
//! shifted by the grip loop, the planned coupling input, its arm's tip force
//! and the interaction bound of the phase), runs them, and maps their
//! outputs — generalized forces u_i on the absolute angles — to joint
//! torques: motor i acts between link i−1 and link i, so
//! T₃ = u₃, T₂ = u₂ + u₃, T₁ = u₁ + u₂ + u₃. The baselines take the place
//! of the six local controllers in the same loop. Phases switch on the
//! plan's clock. Details: docs/control.md.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod grip;
pub mod sensor;

pub use grip::{GripGains, GripLoop};
pub use sensor::{EncoderSpec, Encoders, ForceFilter, ForceSensor, Reading, Rng};

use nalgebra::{Vector2, Vector3};

use crate::control::{
    Angle, ArmInput, Bandwidth, ComputedTorque, Discrete, Gains, JointPd, LinkConstants,
    LinkController, LinkInput, LinkOutput,
};
use crate::model::{ArmModel, Trig};
use crate::plan::phases::TipMotion;
use crate::plan::{Chain, PhaseKind, Plan};
use crate::plant::{ArmState, TipSensor};
use crate::program::settings::{CompensationChoice, ControllerChoice, ForceChoice};
use crate::robot::{ArmSide, LinkId, Links};

/// How the coordinator and the controllers are set up.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub controller: ControllerChoice,
    /// Each local controller's gains (κ_i of its layer is its own, sized
    /// by the plan over the declared set).
    pub vss: Links<Gains>,
    /// Which tip force the local controllers compensate: the sensor's or
    /// the plan's (Level III routes it; `Off` routes the sensor's, unused).
    pub compensation: CompensationChoice,
    pub pd: Bandwidth,
    pub computed_torque: Bandwidth,
    /// The grip loop's gains; `None` leaves the references as planned.
    pub grip: Option<GripGains>,
    /// Force sensor period (s) and noise (N, standard deviation).
    pub sensor_period: f64,
    pub sensor_noise: f64,
    /// Cut-off of the low-pass on the force readings' departure from the
    /// plan before it is fed forward, Hz; 0: none.
    pub force_filter: f64,
    /// When the force sensors stop, s; `None`: never.
    pub force_dropout: Option<f64>,
    /// Which tip force computed torque feeds forward.
    pub computed_torque_force: ForceChoice,
    /// The joint encoders, when they are not exact (the controllers then
    /// get the estimated rates); `None`: the plant's state as it is.
    pub encoders: Option<EncoderSpec>,
    pub seed: u64,
    /// Δ_i per phase and link, rad/s².
    pub bounds: Vec<Links<f64>>,
}

/// What the coordinator reads from the plant at a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    pub arms: [ArmState; 2],
    /// Sines and cosines of `arms`' angles.
    pub trig: [Trig; 2],
    pub tips: [TipSensor; 2],
}

impl Readings {
    /// The readings of arms in `arms` with tip sensors `tips`.
    pub fn new(arms: [ArmState; 2], tips: [TipSensor; 2]) -> Readings {
        Readings {
            trig: arms.map(|a| Trig::new(&a.theta)),
            arms,
            tips,
        }
    }
}

/// How long a stopped force sensor's last reading is still fed forward, s:
/// past it Level III takes the plan's force instead and holds the grip
/// loop's shift (docs/control.md, "A force sensor that stops").
pub const STALE_TIMEOUT: f64 = 0.02;

/// What Level III read at one tick.
#[derive(Debug, Clone, Copy)]
struct Read {
    /// The arms as the encoders read them; `None`: as they are (exact
    /// encoders), not copied.
    measured: Option<Readings>,
    sensed: [Reading; 2],
    /// Whether each arm's force fed forward is the plan's.
    fallback: [bool; 2],
    /// The force fed forward of each arm, N.
    fed: [Vector2<f64>; 2],
}

/// What Level III hands the controllers at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handed {
    /// The force sensors' readings.
    pub sensed: [Reading; 2],
    /// Whether each arm's reading had been stale past [`STALE_TIMEOUT`], so
    /// that the plan's force was fed forward in its place.
    pub fallback: [bool; 2],
    /// Mean normal force of the two tips on the held object, N.
    pub squeeze: f64,
    /// The grip loop's shift of both tips into the object, m.
    pub shift: f64,
    pub inputs: Inputs,
}

/// The inputs of the controller that runs.
// Made and read once a tick on the stack: boxing the larger one would
// allocate every tick.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inputs {
    /// One per link, for the six local sliding-mode controllers.
    Vss(Links<LinkInput>),
    /// One per arm, for the joint PD baseline.
    Pd([ArmInput; 2]),
    /// One per arm, for the computed-torque baseline.
    ComputedTorque([ArmInput; 2]),
}

/// What happened at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tick {
    /// Commanded joint torques (before the actuators saturate them), N·m.
    pub torques: [Vector3<f64>; 2],
    /// The six local controllers' outputs (zero under a baseline).
    pub links: Links<LinkOutput>,
    /// The reference input each link was given (r_i, or θ_ref for a
    /// baseline), rad.
    pub reference: Links<f64>,
    /// The force sensors' readings.
    pub sensed: [Reading; 2],
    /// Mean normal force of the two tips on the held object, N.
    pub squeeze: f64,
    /// The grip loop's shift of both tips into the object, m.
    pub shift: f64,
}

/// Level III for one run of a plan.
#[derive(Debug, Clone)]
pub struct Coordinator<'p> {
    plan: &'p Plan,
    config: Config,
    models: [ArmModel; 2],
    links: Links<LinkController>,
    pd: [JointPd; 2],
    computed_torque: ComputedTorque,
    sensors: [ForceSensor; 2],
    filters: [ForceFilter; 2],
    /// Since when each sensor's reading has been stale, s.
    stale_since: [Option<f64>; 2],
    encoders: Option<Encoders>,
    grip: GripLoop,
    /// The inward grasp normals of the last hold, for the opening.
    normals: [Vector2<f64>; 2],
}

fn rotate(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = crate::model::sin_cos(angle);
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl<'p> Coordinator<'p> {
    /// A coordinator for `plan` on arms whose nominal models are `models`.
    /// The plan must have at least one sample.
    pub fn new(plan: &'p Plan, models: [ArmModel; 2], config: Config) -> Coordinator<'p> {
        let s = &plan.samples;
        let period = s.dt;
        let model = Discrete::new(plan.reference.omega, plan.reference.zeta, period);
        let links = Links::from_fn(|LinkId { arm, index: i }| {
            let m = &models[arm];
            let constants = LinkConstants {
                inertia: m.link_inertias()[i],
                gravity_moment: m.gravity() * m.gravity_moments()[i],
                length: m.lengths()[i],
            };
            let track = &s.arms[arm];
            let (theta, omega) = (track.theta[0][i], track.omega[0][i]);
            LinkController::new(
                constants,
                config.vss[LinkId { arm, index: i }],
                model,
                theta,
                omega,
            )
        });
        let pd = ArmSide::each(|side| {
            let start = Vector3::from(s.arms[side].theta[0]);
            JointPd::new(&models[side], &start, config.pd)
        });
        // Each sensor its own stream of noise: seeds 2s and 2s + 1.
        let sensors = ArmSide::each(|side| {
            let stream = match side {
                ArmSide::Left => 0,
                ArmSide::Right => 1,
            };
            let seed = config.seed.wrapping_mul(2).wrapping_add(stream);
            ForceSensor::new(config.sensor_period, config.sensor_noise, seed)
                .with_dropout(config.force_dropout)
        });
        let filters = [ForceFilter::new(config.force_filter, period); 2];
        let encoders = config
            .encoders
            .map(|spec| Encoders::new(spec, period, config.seed));
        Coordinator {
            plan,
            computed_torque: ComputedTorque::new(config.computed_torque),
            grip: GripLoop::new(config.grip),
            config,
            models,
            links,
            pd,
            sensors,
            filters,
            stale_since: [None; 2],
            encoders,
            normals: [Vector2::zeros(); 2],
        }
    }

    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The controllers' torques at sample `k` of the plan: Level III, then
    /// Level IV.
    pub fn tick(&mut self, k: usize, readings: &Readings) -> Tick {
        let handed = self.coordinate(k, readings);
        self.control(&handed)
    }

    /// What Level III reads at sample `k` of the plant whose state is
    /// `truth`: the encoders (or the state as it is, when they are exact),
    /// the force sensors, and the force to feed forward of each arm: the
    /// planned force plus the reading's departure from it through the
    /// filter, or the plan's alone where the reading has been stale for
    /// longer than [`STALE_TIMEOUT`].
    fn read(&mut self, k: usize, truth: &Readings) -> Read {
        let s = &self.plan.samples;
        let t = s.time[k];
        let measured = self
            .encoders
            .as_mut()
            .map(|encoders| Readings::new(encoders.read(&truth.arms), truth.tips));
        let sensed = ArmSide::each(|side| self.sensors[side].read(t, &truth.tips[side]));
        let fallback = ArmSide::each(|side| {
            let since = &mut self.stale_since[side];
            if !sensed[side].stale {
                *since = None;
                return false;
            }
            t - *since.get_or_insert(t) > STALE_TIMEOUT
        });
        // The filter acts on the reading's departure from the plan, not on
        // the reading: the planned force is known ahead and passes without
        // the filter's lag, and only what the plan did not expect (a
        // heavier load, the noise) is delayed (docs/control.md, "The force
        // filter").
        let fed = ArmSide::each(|side| {
            let filter = &mut self.filters[side];
            let planned = Vector2::from(s.arms[side].contact[k]);
            if fallback[side] {
                // So that the filter resumes from what was fed.
                filter.set(Vector2::zeros());
                planned
            } else {
                planned + filter.update(sensed[side].force - planned)
            }
        });
        Read {
            measured,
            sensed,
            fallback,
            fed,
        }
    }

    /// Level III at sample `k`: reads the sensors, runs the grip loop, and
    /// works out what each controller is handed.
    pub fn coordinate(&mut self, k: usize, truth: &Readings) -> Handed {
        let s = &self.plan.samples;
        let t = s.time[k];
        let phase_index = s.phase[k] as usize;
        let phase = &self.plan.phases[phase_index];
        let Read {
            measured,
            sensed,
            fallback,
            fed,
        } = self.read(k, truth);
        let readings = measured.as_ref().unwrap_or(truth);
        let held = phase.object.map(|o| o.object);
        let on_held = |r: &Reading| match (held, r.object) {
            (Some(h), Some(o)) if h == o => r.normal.max(0.0),
            _ => 0.0,
        };
        let squeeze = (on_held(&sensed[0]) + on_held(&sensed[1])) / 2.0;
        // The grip loop's shift, and the direction of each tip's push.
        let held = match (phase.chain, phase.tips) {
            (Chain::Closed, [TipMotion::Held(gl), TipMotion::Held(gr)]) => Some([gl, gr]),
            _ => None,
        };
        let shift = match phase.kind {
            // The opening fades out what the hold left.
            PhaseKind::Open => self.grip.open(t, phase.start, phase.duration()),
            PhaseKind::Approach
            | PhaseKind::Close
            | PhaseKind::Squeeze
            | PhaseKind::Lift
            | PhaseKind::Move
            | PhaseKind::Rotate
            | PhaseKind::Place
            | PhaseKind::Align
            | PhaseKind::Insert
            | PhaseKind::Unsqueeze
            | PhaseKind::Retreat
            | PhaseKind::Wait => match held {
                Some(grasps) => {
                    for side in ArmSide::BOTH {
                        let g = grasps[side];
                        let angle = s.arms[side].tip[k][2] - g.phi_offset;
                        self.normals[side] = -rotate(g.local_normal, angle);
                    }
                    if fallback.iter().any(|&f| f) {
                        // No squeeze to regulate: hold the shift.
                        self.grip.shift()
                    } else {
                        self.grip.hold(s.squeeze[k], squeeze, s.dt)
                    }
                }
                None => {
                    self.grip.idle();
                    0.0
                }
            },
        };
        // Each arm's planned angles, shifted by the grip loop.
        let offsets = ArmSide::each(|side| {
            let theta_plan = Vector3::from(s.arms[side].theta[k]);
            if shift != 0.0 {
                joint_shift(&self.models[side], &theta_plan, self.normals[side] * shift)
            } else {
                Vector3::zeros()
            }
        });
        let inputs = match self.config.controller {
            ControllerChoice::Vss => {
                let next = (k + 1).min(s.time.len() - 1);
                let bounds = &self.config.bounds[phase_index];
                let tip_force = ArmSide::each(|side| match self.config.compensation {
                    // Without compensation the force is not used.
                    CompensationChoice::Measured | CompensationChoice::Off => fed[side],
                    CompensationChoice::Planned => Vector2::from(s.arms[side].contact[k]),
                });
                Inputs::Vss(Links::from_fn(|link| {
                    let LinkId {
                        arm: side,
                        index: i,
                    } = link;
                    let (track, arm) = (&s.arms[side], &readings.arms[side]);
                    let (trig, offset) = (&readings.trig[side], offsets[side]);
                    let ff = track.coupling.get(k).copied().unwrap_or_default();
                    LinkInput {
                        theta: Angle {
                            rad: arm.theta[i],
                            sin: trig.s[i],
                            cos: trig.c[i],
                        },
                        omega: arm.omega[i],
                        reference: track.reference[k][i] + offset[i],
                        reference_next: track.reference[next][i] + offset[i],
                        feedforward: ff[i],
                        tip_force: tip_force[side],
                        bound: bounds[link],
                    }
                }))
            }
            ControllerChoice::Pd => {
                let planned = ArmSide::each(|side| s.arms[side].contact[k]);
                Inputs::Pd(self.baseline_inputs(k, readings, &offsets, planned))
            }
            ControllerChoice::ComputedTorque => {
                let force = ArmSide::each(|side| match self.config.computed_torque_force {
                    ForceChoice::Measured => [fed[side].x, fed[side].y],
                    ForceChoice::Planned => s.arms[side].contact[k],
                });
                Inputs::ComputedTorque(self.baseline_inputs(k, readings, &offsets, force))
            }
        };
        Handed {
            sensed,
            fallback,
            squeeze,
            shift,
            inputs,
        }
    }

    /// Level IV: runs the controllers on what Level III handed them, and
    /// maps the six local controllers' link inputs to joint torques.
    pub fn control(&mut self, handed: &Handed) -> Tick {
        let mut tick = Tick {
            sensed: handed.sensed,
            squeeze: handed.squeeze,
            shift: handed.shift,
            ..Tick::default()
        };
        match &handed.inputs {
            Inputs::Vss(inputs) => {
                for (link, input) in inputs.iter() {
                    let out = self.links[link].step(input);
                    tick.links[link] = out;
                    tick.reference[link] = input.reference;
                }
                for side in ArmSide::BOTH {
                    let u = Vector3::from(tick.links.arm(side).map(|out| out.input));
                    tick.torques[side] = ArmModel::generalized_to_torque(&u);
                }
            }
            Inputs::Pd(inputs) => {
                for side in ArmSide::BOTH {
                    *tick.reference.arm_mut(side) = inputs[side].theta_ref.into();
                    tick.torques[side] = self.pd[side].torques(&self.models[side], &inputs[side]);
                }
            }
            Inputs::ComputedTorque(inputs) => {
                for side in ArmSide::BOTH {
                    *tick.reference.arm_mut(side) = inputs[side].theta_ref.into();
                    let model = &self.models[side];
                    tick.torques[side] = self.computed_torque.torques(model, &inputs[side]);
                }
            }
        }
        tick
    }

    /// What the baseline of each arm is handed at sample `k`: its state, the
    /// planned motion with the angles shifted by `offsets`, and the tip force
    /// `force` to feed forward.
    fn baseline_inputs(
        &self,
        k: usize,
        readings: &Readings,
        offsets: &[Vector3<f64>; 2],
        force: [[f64; 2]; 2],
    ) -> [ArmInput; 2] {
        ArmSide::each(|side| {
            let (track, arm) = (&self.plan.samples.arms[side], &readings.arms[side]);
            ArmInput {
                theta: arm.theta,
                omega: arm.omega,
                theta_ref: Vector3::from(track.theta[k]) + offsets[side],
                omega_ref: Vector3::from(track.omega[k]),
                alpha_ref: Vector3::from(track.alpha[k]),
                tip_force: force[side],
            }
        })
    }
}

/// The joint offsets that move the tip of the arm of `model` by `dp` at the
/// planned pose `theta`, its angle kept: link 3 stays, links 1 and 2 solve
/// the 2×2 position Jacobian, whose determinant is L₁L₂·sin(θ₂ − θ₁).
fn joint_shift(model: &ArmModel, theta: &Vector3<f64>, dp: Vector2<f64>) -> Vector3<f64> {
    let l = model.lengths();
    let (s1, c1) = crate::model::sin_cos(theta[0]);
    let (s2, c2) = crate::model::sin_cos(theta[1]);
    // [L₁c₁ L₂c₂; L₁s₁ L₂s₂]·(δθ₁, δθ₂) = δp.
    let det = l[0] * l[1] * (c1 * s2 - s1 * c2);
    if det.is_nan() || det.abs() <= 1e-9 {
        return Vector3::zeros();
    }
    let d1 = (l[1] * s2 * dp.x - l[1] * c2 * dp.y) / det;
    let d2 = (-l[0] * s1 * dp.x + l[0] * c1 * dp.y) / det;
    Vector3::new(d1, d2, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    #[test]
    fn a_joint_shift_moves_the_tip_by_the_given_offset_and_keeps_its_angle() {
        let model = ArmModel::of(&Robot::dual_planar(), ArmSide::Left);
        let theta = Vector3::new(0.3, 1.1, 1.6);
        let dp = Vector2::new(2e-6, -1e-6);
        let d = joint_shift(&model, &theta, dp);
        let before = model.tip_pose(&theta);
        let after = model.tip_pose(&(theta + d));
        let moved = after.position() - before.position();
        // Linear in dp: the rest is second order, ~1e-12 m here.
        assert!((moved - dp).norm() < 1e-10, "{moved:?} vs {dp:?}");
        assert_eq!(after.phi, before.phi);
        // Links 1 and 2 aligned: no solution, no shift.
        let singular = Vector3::new(0.4, 0.4, 1.0);
        assert_eq!(joint_shift(&model, &singular, dp), Vector3::zeros());
    }
}
