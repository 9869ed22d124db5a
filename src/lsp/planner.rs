//! Planning in the background. A script that checks clean is planned on a
//! thread of its own, so that the editor never waits for a plan; the newest
//! text wins: a job waiting for the thread is replaced by the next version
//! of its document, and the result of a plan whose document has changed
//! meanwhile is discarded by the server (the planner has no point to stop
//! at, so a plan already running finishes first).

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex};

use crossbeam_channel::Sender;
use lsp_types::Uri;

use crate::plan::{Chain, PhaseKind};
use crate::program::Program;
use crate::report::Finding;
use crate::robot::{Links, Robot};
use crate::span::Span;

/// A version of a document to plan.
pub struct Job {
    pub uri: Uri,
    pub version: i32,
    pub program: Arc<Program>,
    pub robot: Arc<Robot>,
}

/// A plan done.
pub struct Planned {
    pub uri: Uri,
    pub version: i32,
    /// The plan's findings, at their steps, and the figures of its phases.
    pub findings: Vec<Finding>,
    pub summary: PlanSummary,
}

/// The figures of a plan that hovers show; the samples are not kept.
#[derive(Debug, Clone, Default)]
pub struct PlanSummary {
    /// Whether the plan was sampled: a plan too long to sample has phases
    /// but no figures.
    pub measured: bool,
    pub duration: f64,
    pub phases: Vec<PhaseSummary>,
    /// The step and code of each of the plan's findings.
    pub issues: Vec<(Span, &'static str)>,
}

#[derive(Debug, Clone)]
pub struct PhaseSummary {
    pub kind: PhaseKind,
    /// The step it comes from.
    pub span: Span,
    pub start: f64,
    pub end: f64,
    pub arms: [bool; 2],
    pub chain: Chain,
    /// Largest |T_j| per joint, N·m, and the joints' limits.
    pub peak_torque: Links<f64>,
    pub torque_limit: Links<f64>,
    /// The grip force at the phase's start and end, N.
    pub squeeze: (f64, f64),
    /// Δ_i and Δ_iu per link, rad/s².
    pub delta: Links<f64>,
    pub unmeasured: Links<f64>,
}

#[derive(Default)]
struct Queue {
    jobs: VecDeque<Job>,
    closed: bool,
}

/// The planning thread and the jobs waiting for it.
pub struct Planner {
    queue: Arc<(Mutex<Queue>, Condvar)>,
}

impl Planner {
    /// Starts the thread; each plan done is sent to `done`.
    pub fn start(done: Sender<Planned>) -> Planner {
        let queue: Arc<(Mutex<Queue>, Condvar)> = Arc::default();
        let shared = Arc::clone(&queue);
        let spawned = std::thread::Builder::new()
            .name("duet-plan".into())
            .spawn(move || work(&shared, &done));
        if let Err(e) = spawned {
            eprintln!("duet lsp: cannot start the planning thread ({e}); plans are not shown");
        }
        Planner { queue }
    }

    /// Plans `job` when the thread is free, instead of any job of the same
    /// document still waiting.
    pub fn submit(&self, job: Job) {
        let (lock, ready) = &*self.queue;
        let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
        q.jobs.retain(|j| j.uri != job.uri);
        q.jobs.push_back(job);
        ready.notify_one();
    }

    /// Drops the waiting job of `uri`, if there is one.
    pub fn cancel(&self, uri: &Uri) {
        let (lock, _) = &*self.queue;
        let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
        q.jobs.retain(|j| j.uri != *uri);
    }
}

impl Drop for Planner {
    fn drop(&mut self) {
        let (lock, ready) = &*self.queue;
        let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
        q.closed = true;
        q.jobs.clear();
        ready.notify_all();
    }
}

fn work(queue: &(Mutex<Queue>, Condvar), done: &Sender<Planned>) {
    let (lock, ready) = queue;
    loop {
        let job = {
            let mut q = lock.lock().unwrap_or_else(|p| p.into_inner());
            loop {
                if q.closed {
                    return;
                }
                if let Some(job) = q.jobs.pop_front() {
                    break job;
                }
                q = ready.wait(q).unwrap_or_else(|p| p.into_inner());
            }
        };
        let planned = std::panic::catch_unwind(|| plan(&job.program, &job.robot));
        let (findings, summary) = planned.unwrap_or_else(|_| {
            let finding = Finding::internal("the planner stopped on an unexpected condition");
            (vec![finding], PlanSummary::default())
        });
        let sent = done.send(Planned {
            uri: job.uri,
            version: job.version,
            findings,
            summary,
        });
        if sent.is_err() {
            return;
        }
    }
}

/// Plans `program` as `duet plan` does: its findings at their steps, and
/// the figures of each phase.
pub fn plan(program: &Program, robot: &Robot) -> (Vec<Finding>, PlanSummary) {
    let planned = crate::plan::plan(program, robot);
    let findings = crate::report::finding::of_plan(program, &planned.issues);
    let limits = Links::from_fn(|l| robot.arm(l.arm).links[l.index].torque_limit);
    let unknown = Links::splat(f64::NAN);
    let plan = &planned.plan;
    let phases = plan
        .phases
        .iter()
        .enumerate()
        .map(|(i, p)| PhaseSummary {
            kind: p.kind,
            span: p.span,
            start: p.start,
            end: p.end,
            arms: p.arms,
            chain: p.chain,
            peak_torque: plan.stats.get(i).map_or(unknown, |s| s.peak_torque),
            torque_limit: limits,
            squeeze: (p.squeeze.start, p.squeeze.end),
            delta: plan.delta.get(i).copied().unwrap_or(unknown),
            unmeasured: plan.unmeasured.get(i).copied().unwrap_or(unknown),
        })
        .collect();
    let issues = findings.iter().map(|f| (f.span, f.error.code())).collect();
    let summary = PlanSummary {
        measured: !plan.samples.time.is_empty(),
        duration: plan.duration(),
        phases,
        issues,
    };
    (findings, summary)
}

/// Where the plan of a document's current version is.
#[derive(Debug, Clone)]
pub enum PlanState {
    /// The script has errors: it is not planned.
    NotPlanned,
    /// Being planned (or waiting for the thread).
    Planning,
    Done(Arc<PlanSummary>),
}
