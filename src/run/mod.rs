//! The run: a plan executed on the simulated dual arm under Level III and
//! Level IV. The plant starts from the plan's first sample; at every
//! control tick (`stages`) the sensors are read, the coordinator hands
//! the controllers their inputs, the controllers compute the torques, the
//! actuators saturate them, the meter, the trace and the watchdog look at
//! the result, and the plant integrates one control period in equal steps.
//! The run stops at the end of the plan or at the first event that fails
//! it, keeping what it has. What the figures and the files mean:
//! docs/run.md.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod config;
pub mod cycle;
pub mod event;
pub mod metrics;
pub mod scene;
mod stages;
pub mod trace;
pub mod watch;

pub use event::{Event, EventKind, Tolerances};
pub use metrics::PhaseFigures;
pub use scene::Actual;
pub use trace::{Recorder, Trace};

use nalgebra::Vector2;

use crate::coord::Config;
use crate::plan::Plan;
use crate::plant::{Integrator, PlantError};
use crate::program::Program;
use crate::robot::Robot;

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
    /// Keep a trace row for every tick in [`Outcome::trace`] (a run that
    /// hands its rows to a [`Recorder`] as it goes needs none).
    pub record: bool,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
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

/// Runs `plan` (made from `program` for `robot`) on the simulated plant,
/// tick by tick through the stages of `run::stages`, keeping every row of
/// the trace when `setup.record` asks.
pub fn run(
    program: &Program,
    robot: &Robot,
    plan: &Plan,
    setup: &Setup,
) -> Result<Outcome, SetupError> {
    let mut trace = setup.record.then(|| Trace::of(plan));
    let recorder = trace.as_mut().map(|t| t as &mut dyn Recorder);
    let outcome = run_recorded(program, robot, plan, setup, recorder)?;
    Ok(Outcome { trace, ..outcome })
}

/// Runs `plan` as [`run`] does, handing each tick's trace row to
/// `recorder` as the run makes it (none kept in the outcome).
pub fn run_recorded(
    program: &Program,
    robot: &Robot,
    plan: &Plan,
    setup: &Setup,
    mut recorder: Option<&mut dyn Recorder>,
) -> Result<Outcome, SetupError> {
    let mut run = stages::Runner::new(program, robot, plan, setup)?;
    let n = plan.samples.time.len();
    let mut sim_time = 0.0;
    for k in 0..n {
        run.begin(k)?;
        let mut tick = run.sense(k);
        let handed = run.coordinate(&tick);
        run.control(&mut tick, &handed);
        run.actuate(&mut tick);
        run.measure(&tick);
        if let Some(r) = recorder.as_deref_mut() {
            run.record(&tick, r);
        }
        run.watch(&mut tick);
        sim_time = tick.time;
        if run.watch.failed() || k + 1 == n {
            break;
        }
        run.integrate(&tick);
        if run.watch.failed() {
            sim_time = run.plant.time();
            break;
        }
    }
    // Per second of the time the run spent in each phase: a failed run
    // left its last phase early, and never entered the ones after it.
    let durations: Vec<f64> = plan
        .phases
        .iter()
        .map(|p| (p.end.min(sim_time) - p.start).max(0.0))
        .collect();
    let final_pose = final_pose(program, plan, &run.plant);
    // A run that reached the end is judged by where it left the object.
    if !run.watch.failed()
        && let (Some(pose), Some(last)) = (&final_pose, plan.final_object())
    {
        let t = &setup.tolerances;
        if !(pose.error_m <= t.final_position && pose.error_rad <= t.final_angle) {
            let kind = EventKind::OffTarget {
                object: pose.object.clone(),
                error_m: pose.error_m,
                error_rad: pose.error_rad,
                tolerance_m: t.final_position,
                tolerance_rad: t.final_angle,
            };
            let (phase, time) = (last.phase, sim_time);
            run.watch.report(Event { phase, time, kind });
        }
    }
    let status = if run.watch.failed() {
        Status::Failed
    } else {
        Status::Ok
    };
    Ok(Outcome {
        status,
        sim_time,
        steps: run.steps,
        final_pose,
        figures: run.meter.finish(&durations),
        events: run.watch.into_events(),
        trace: None,
    })
}

/// The last object the plan moves, where it ended and how far from where
/// the plan leaves it.
fn final_pose(program: &Program, plan: &Plan, plant: &crate::plant::Plant) -> Option<FinalPose> {
    let last = plan.final_object()?;
    let body = plant.object(last.object)?;
    let want = last.pose;
    let name = program.objects.get(last.object)?.name.clone();
    let turn = crate::program::geometry::wrap(body.angle - want.angle);
    Some(FinalPose {
        object: name,
        x_m: body.position.x,
        y_m: body.position.y,
        angle_rad: body.angle,
        error_m: (body.position - Vector2::new(want.position.x, want.position.y)).norm(),
        error_rad: turn.abs(),
    })
}
