//! One control tick of a run, stage by stage, over a shared context: what
//! the run keeps from tick to tick ([`Runner`]) and what one tick works out
//! ([`TickContext`]). [`super::run`] calls the stages in order:
//!
//! 1. [`Runner::begin`]: a phase that starts sets the grip's real friction;
//!    the joints' disturbances and the actuators' limits are set for the
//!    tick's time;
//! 2. [`Runner::sense`]: the arms' state, the tip sensors, where the joints
//!    and the tips are and how far each tip is from its plan;
//! 3. [`Runner::coordinate`]: Level III, what each controller is handed;
//! 4. [`Runner::control`]: Level IV, the controllers' torques;
//! 5. [`Runner::actuate`]: the actuators take the command of N ticks
//!    before (`control.delay`; tick 0's over the first N) and saturate it
//!    (a non-finite torque of either arm is kept, to report);
//! 6. [`Runner::measure`]: the per-phase meter;
//! 7. [`Runner::record`]: the trace row;
//! 8. [`Runner::watch`]: the watchdog's events, and the actuators' errors;
//! 9. [`Runner::integrate`]: the plant moves on by one control period.
//!
//! Measuring, recording and watching look at the state the tick's torques
//! were worked out from, before it moves on.

use std::collections::VecDeque;

use nalgebra::{Vector2, Vector3};

use super::event::{Event, EventKind};
use super::metrics::{self, Meter};
use super::trace::{self, Recorder};
use super::watch::Watch;
use super::{Setup, SetupError, scene};
use crate::coord::{Coordinator, Handed, Readings, Tick};
use crate::model::ArmModel;
use crate::plan::{Chain, Plan};
use crate::plant::{ArmState, Plant, SimError};
use crate::program::Program;
use crate::program::actual::Setting;
use crate::program::settings::ControllerChoice;
use crate::robot::{ArmSide, LinkId, LinkIndex, Links, Robot};

/// What a run keeps from tick to tick.
pub(super) struct Runner<'a> {
    plan: &'a Plan,
    setup: &'a Setup,
    pub plant: Plant,
    models: [ArmModel; 2],
    /// Each joint's torque limit, N·m.
    limits: [[f64; 3]; 2],
    coord: Coordinator<'a>,
    pub watch: Watch<'a>,
    pub meter: Meter,
    /// Whether each phase has set the grip's friction.
    grip_set: Vec<bool>,
    /// Whether the real plant has joint disturbances or weakened actuators,
    /// set at every tick.
    joint_faults: bool,
    /// The commands on their way to the actuators, the oldest first, and
    /// how many ticks each waits (`control.delay`).
    commands: VecDeque<[Vector3<f64>; 2]>,
    delay: usize,
    /// Plant steps per control period, and their length, s.
    substeps: u64,
    step: f64,
    /// Plant steps taken.
    pub steps: u64,
}

/// What one tick works out, stage by stage.
pub(super) struct TickContext {
    /// The sample of the plan, its time (s) and its phase.
    pub k: usize,
    pub time: f64,
    phase: usize,
    readings: Readings,
    /// Both arms' joints and tips.
    joints: [[Vector2<f64>; 4]; 2],
    /// Each tip's distance from its planned position, m.
    tip_error: [f64; 2],
    tick: Tick,
    /// The torques the actuators apply.
    applied: [Vector3<f64>; 2],
    /// Each arm's actuator error: a torque that is not a number.
    actuator: [Option<SimError>; 2],
}

impl<'a> Runner<'a> {
    /// The plant at the plan's first sample, and the run's parts.
    pub fn new(
        program: &'a Program,
        robot: &'a Robot,
        plan: &'a Plan,
        setup: &'a Setup,
    ) -> Result<Runner<'a>, SetupError> {
        let s = &plan.samples;
        if s.time.is_empty() {
            return Err(SetupError::EmptyPlan);
        }
        let mut plant =
            scene::build(program, robot, &setup.actual)?.with_integrator(setup.integrator);
        for side in ArmSide::BOTH {
            let start = ArmState {
                theta: Vector3::from(s.arms[side].theta[0]),
                omega: Vector3::from(s.arms[side].omega[0]),
            };
            plant.set_arm(side, start);
        }
        let models = ArmSide::each(|side| ArmModel::of(robot, side));
        let named = scene::named_fixture_boxes(program, &setup.actual);
        // The objects as the plant really has them.
        let halves = scene::object_sizes(program, &setup.actual)
            .into_iter()
            .map(|size| size / 2.0)
            .collect();
        let substeps = (s.dt / setup.step).round().max(1.0);
        let delay = setup.actual.delay_periods(s.dt);
        Ok(Runner {
            plan,
            setup,
            plant,
            limits: models.map(|m| m.torque_limits()),
            coord: Coordinator::new(plan, models, setup.coord.clone()),
            watch: Watch::new(plan, robot, named, halves, setup.tolerances),
            models,
            meter: Meter::new(plan.phases.len()),
            grip_set: vec![false; plan.phases.len()],
            joint_faults: setup.actual.given().iter().any(|g| {
                matches!(
                    g.actual.setting,
                    Setting::JointDisturbance { .. } | Setting::TorqueLimitShare { .. }
                )
            }),
            // Room for every command on its way, so that no tick allocates.
            commands: VecDeque::with_capacity(delay + 2),
            delay,
            step: s.dt / substeps,
            substeps: substeps as u64,
            steps: 0,
        })
    }

    /// The first tick of a phase that holds an object sets the grip's
    /// friction: the grasp's, or what the plant really has.
    pub fn begin(&mut self, k: usize) -> Result<(), SetupError> {
        if self.joint_faults {
            let (t, real) = (self.plan.samples.time[k], &self.setup.actual);
            for side in ArmSide::BOTH {
                let joints = LinkIndex::ALL.map(|index| LinkId::new(side, index));
                let d = joints.map(|joint| real.disturbance(joint, t));
                self.plant.set_disturbance(side, Vector3::from(d));
                for (joint, index) in joints.into_iter().zip(LinkIndex::ALL) {
                    let share = real.torque_limit_share(joint, t);
                    self.plant.set_limit_share(side, index, share);
                }
            }
        }
        let index = self.plan.samples.phase[k] as usize;
        let phase = &self.plan.phases[index];
        if let Some(o) = phase.object
            && !self.grip_set[index]
        {
            self.grip_set[index] = true;
            let actual = scene::actual_friction(&self.setup.actual, o.object);
            let mu = actual.unwrap_or(phase.friction);
            for side in ArmSide::BOTH {
                self.plant.set_grip_friction(side, o.object, mu)?;
            }
        }
        Ok(())
    }

    /// What the sensors and the joints' encoders read at sample `k`.
    pub fn sense(&mut self, k: usize) -> TickContext {
        let s = &self.plan.samples;
        let plant = &mut self.plant;
        let readings = Readings {
            arms: ArmSide::each(|side| plant.arm(side)),
            trig: ArmSide::each(|side| plant.arm_trig(side)),
            tips: plant.sense(),
        };
        let joints =
            ArmSide::each(|side| self.models[side].joint_positions_trig(&readings.trig[side]));
        let tip_error = ArmSide::each(|side| {
            let p = s.arms[side].tip[k];
            (joints[side][3] - Vector2::new(p[0], p[1])).norm()
        });
        TickContext {
            k,
            time: s.time[k],
            phase: s.phase[k] as usize,
            readings,
            joints,
            tip_error,
            tick: Tick::default(),
            applied: [Vector3::zeros(); 2],
            actuator: [None, None],
        }
    }

    /// Level III: what each controller is handed.
    pub fn coordinate(&mut self, c: &TickContext) -> Handed {
        self.coord.coordinate(c.k, &c.readings)
    }

    /// Level IV: the controllers' torques.
    pub fn control(&mut self, c: &mut TickContext, handed: &Handed) {
        c.tick = self.coord.control(handed);
    }

    /// The actuators take the command of `delay` ticks before (tick 0's
    /// until there is one) and saturate it.
    pub fn actuate(&mut self, c: &mut TickContext) {
        let command = if self.delay == 0 {
            c.tick.torques
        } else {
            self.commands.push_back(c.tick.torques);
            if self.commands.len() > self.delay + 1 {
                self.commands.pop_front();
            }
            self.commands.front().copied().unwrap_or(c.tick.torques)
        };
        for side in ArmSide::BOTH {
            c.actuator[side] = self.plant.set_torques(side, command[side]).err();
            c.applied[side] = self.plant.applied_torques(side);
        }
    }

    /// The per-phase figures.
    pub fn measure(&mut self, c: &TickContext) {
        let s = &self.plan.samples;
        let k = c.k;
        let phase = &self.plan.phases[c.phase];
        let arms = &c.readings.arms;
        let joint_error =
            Links::from_fn(|l| s.arms[l.arm].theta[k][l.index] - arms[l.arm].theta[l.index]);
        let held = phase.object.is_some() && phase.chain == Chain::Closed;
        let sliding = self.setup.coord.controller == ControllerChoice::Vss;
        let links = &c.tick.links;
        self.meter.add(&metrics::Sample {
            phase: c.phase,
            joint_error,
            tip_error: c.tip_error,
            squeeze: held.then_some((s.squeeze[k], c.tick.squeeze)),
            torques: &c.applied,
            planned: ArmSide::each(|side| Vector3::from(s.arms[side].torque[k])),
            sigma: sliding.then(|| Links::from_fn(|l| (links[l].sigma, links[l].boundary))),
            limits: &self.limits,
        });
    }

    /// The trace's row, handed to `recorder`.
    pub fn record(&self, c: &TickContext, recorder: &mut dyn Recorder) {
        let phase = &self.plan.phases[c.phase];
        let body = phase.object.and_then(|o| self.plant.object(o.object));
        let row = trace::row(&c.readings, &c.tick, &c.applied, body.as_ref());
        let phase = self.plan.samples.phase[c.k];
        recorder.row(c.time, phase, &row, self.watch.events());
    }

    /// The watchdog's look at the plant, and either arm's actuator error.
    pub fn watch(&mut self, c: &mut TickContext) {
        self.watch
            .check(c.k, &self.plant, &c.tick, &c.joints, &c.tip_error);
        for side in ArmSide::BOTH {
            if let Some(e) = c.actuator[side].take() {
                self.diverged(c.phase, c.time, e);
            }
        }
    }

    /// The plant moves on by one control period, in equal steps; the first
    /// step that fails is reported and ends it.
    pub fn integrate(&mut self, c: &TickContext) {
        for _ in 0..self.substeps {
            if let Err(e) = self.plant.step(self.step) {
                let time = self.plant.time();
                self.diverged(c.phase, time, e);
                return;
            }
            self.steps += 1;
        }
    }

    fn diverged(&mut self, phase: usize, time: f64, e: SimError) {
        let kind = EventKind::Diverged(e);
        self.watch.report(Event { phase, time, kind });
    }
}
