//! The run: a plan executed on the simulated dual arm under Level III and
//! Level IV. The plant starts from the plan's first sample; at every
//! control tick the coordinator computes the torques, the actuators
//! saturate them, the plant integrates one control period in equal steps,
//! the meter and the watchdog look at the result. The run stops at the end
//! of the plan or at the first event that fails it, keeping what it has.
//! What the figures and the files mean: docs/run.md.

pub mod config;
pub mod event;
pub mod metrics;
pub mod scene;
pub mod trace;
pub mod watch;

pub use event::{Event, EventKind, Tolerances};
pub use metrics::PhaseFigures;
pub use scene::Actual;
pub use trace::Trace;

use nalgebra::{Vector2, Vector3};

use crate::coord::{Config, Coordinator, Readings};
use crate::model::ArmModel;
use crate::plan::Plan;
use crate::plant::{ArmState, Integrator, PlantError};
use crate::program::Program;
use crate::robot::{ArmSide, Robot};

/// Everything a run needs besides the program, the robot and the plan.
#[derive(Debug, Clone)]
pub struct Setup {
    pub coord: Config,
    /// The plant's integration step, s (rounded so that a whole number of
    /// steps makes one control period).
    pub step: f64,
    pub integrator: Integrator,
    /// How the real plant differs from the believed one.
    pub actual: scene::RealPlant,
    pub tolerances: Tolerances,
    /// Keep a trace row for every tick.
    pub record: bool,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    Failed,
}

/// Where the last object moved ended, against where the plan put it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FinalPose {
    pub object: String,
    pub x_m: f64,
    pub y_m: f64,
    pub angle_rad: f64,
    pub error_m: f64,
    pub error_rad: f64,
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub status: Status,
    /// Simulated time reached, s.
    pub sim_time: f64,
    /// Plant integration steps taken.
    pub steps: u64,
    pub figures: Vec<PhaseFigures>,
    pub events: Vec<Event>,
    pub final_pose: Option<FinalPose>,
    pub trace: Option<Trace>,
}

/// A run that could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    #[error("the plan has no samples")]
    EmptyPlan,
    #[error(transparent)]
    Plant(#[from] PlantError),
}

/// Runs `plan` (made from `program` for `robot`) on the simulated plant.
pub fn run(
    program: &Program,
    robot: &Robot,
    plan: &Plan,
    setup: &Setup,
) -> Result<Outcome, SetupError> {
    let s = &plan.samples;
    let n = s.time.len();
    if n == 0 {
        return Err(SetupError::EmptyPlan);
    }
    let mut plant = scene::build(program, robot, &setup.actual)?.with_integrator(setup.integrator);
    for side in ArmSide::BOTH {
        let a = side.index();
        plant.set_arm(
            side,
            ArmState {
                theta: Vector3::from(s.arms[a].theta[0]),
                omega: Vector3::from(s.arms[a].omega[0]),
            },
        );
    }
    let models = ArmSide::BOTH.map(|side| ArmModel::of(robot, side));
    let limits = models.map(|m| m.torque_limits());
    let mut coord = Coordinator::new(plan, models, setup.coord.clone());
    let named = scene::named_fixture_boxes(program, &setup.actual);
    let halves = program
        .objects
        .iter()
        .map(|o| Vector2::new(o.width / 2.0, o.height / 2.0))
        .collect();
    let mut watch = watch::Watch::new(plan, robot, named, halves, setup.tolerances);
    let mut meter = metrics::Meter::new(plan.phases.len());
    let substeps = (s.dt / setup.step).round().max(1.0);
    let h = s.dt / substeps;
    let substeps = substeps as u64;
    let mut trace = setup.record.then(|| Trace {
        phases: plan.phases.iter().map(|p| p.name).collect(),
        ..Trace::default()
    });
    let mut steps = 0u64;
    let mut grip_set = vec![false; plan.phases.len()];
    let mut sim_time = 0.0;
    for k in 0..n {
        let index = s.phase[k] as usize;
        let phase = &plan.phases[index];
        // The grip's friction is the grasp's, or what the plant really has.
        if let Some(o) = phase.object
            && !grip_set[index]
        {
            grip_set[index] = true;
            let mu = scene::actual_friction(&setup.actual, o.object).unwrap_or(phase.friction);
            for side in ArmSide::BOTH {
                plant.set_grip_friction(side, o.object, mu)?;
            }
        }
        let readings = Readings {
            arms: [plant.arm(ArmSide::Left), plant.arm(ArmSide::Right)],
            trig: [
                plant.arm_trig(ArmSide::Left),
                plant.arm_trig(ArmSide::Right),
            ],
            tips: plant.sense(),
        };
        let tick = coord.tick(k, &readings);
        let mut failed = None;
        for side in ArmSide::BOTH {
            if let Err(e) = plant.set_torques(side, tick.torques[side.index()]) {
                failed = Some(e);
            }
        }
        let applied = [
            plant.applied_torques(ArmSide::Left),
            plant.applied_torques(ArmSide::Right),
        ];
        let joints = ArmSide::BOTH
            .map(|side| models[side.index()].joint_positions_trig(&plant.arm_trig(side)));
        let mut joint_error = [0.0; 6];
        let mut tip_error = [0.0; 2];
        for a in 0..2 {
            let arm = readings.arms[a];
            for i in 0..3 {
                joint_error[3 * a + i] = s.arms[a].theta[k][i] - arm.theta[i];
            }
            let p = s.arms[a].tip[k];
            tip_error[a] = (joints[a][3] - Vector2::new(p[0], p[1])).norm();
        }
        let held = phase.object.is_some() && phase.chain == crate::plan::Chain::Closed;
        meter.add(&metrics::Sample {
            phase: index,
            joint_error,
            tip_error,
            squeeze: held.then_some((s.squeeze[k], tick.squeeze)),
            torques: &applied,
            limits: &limits,
        });
        if let Some(trace) = trace.as_mut() {
            let body = phase.object.and_then(|o| plant.object(o.object));
            let row = trace::row(&readings, &tick, &applied, body.as_ref());
            trace.push(s.time[k], s.phase[k], &row);
        }
        watch.check(k, &plant, &tick, &joints);
        if let Some(e) = failed {
            watch.events.push(Event {
                phase: index,
                time: s.time[k],
                kind: EventKind::Diverged(e),
            });
        }
        sim_time = s.time[k];
        if watch.failed() || k + 1 == n {
            break;
        }
        for _ in 0..substeps {
            if let Err(e) = plant.step(h) {
                watch.events.push(Event {
                    phase: index,
                    time: plant.time(),
                    kind: EventKind::Diverged(e),
                });
                break;
            }
            steps += 1;
        }
        if watch.failed() {
            sim_time = plant.time();
            break;
        }
    }
    let durations: Vec<f64> = plan.phases.iter().map(|p| p.duration()).collect();
    let final_pose = final_pose(program, plan, &plant);
    let status = if watch.failed() {
        Status::Failed
    } else {
        Status::Ok
    };
    Ok(Outcome {
        status,
        sim_time,
        steps,
        figures: meter.finish(&durations),
        events: watch.events,
        final_pose,
        trace,
    })
}

/// The last object the plan moves, where it ended and how far from the plan.
fn final_pose(program: &Program, plan: &Plan, plant: &crate::plant::Plant) -> Option<FinalPose> {
    let motion = plan.phases.iter().rev().find_map(|p| p.object)?;
    let body = plant.object(motion.object)?;
    let want = motion.to;
    let name = program.objects.get(motion.object)?.name.clone();
    let turn = body.angle - want.angle;
    let turn = turn - (turn / std::f64::consts::TAU).round() * std::f64::consts::TAU;
    Some(FinalPose {
        object: name,
        x_m: body.position.x,
        y_m: body.position.y,
        angle_rad: body.angle,
        error_m: (body.position - Vector2::new(want.position.x, want.position.y)).norm(),
        error_rad: turn.abs(),
    })
}
