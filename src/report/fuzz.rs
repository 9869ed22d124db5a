//! The bodies of the `plan` and `run` fuzz targets (fuzz/), also replayed
//! over their corpora by the tests. They sit in the report room, the one
//! room that knows the language, the planner and the run: every input that
//! checks clean is planned, every short one that plans clean is run, and
//! the findings are located in the script and worded.

use crate::lang::{Context, check, source};
use crate::program::Program;
use crate::robot::Robot;
use crate::span::Span;

/// Longest plan the target plans, s: a longer one costs the fuzzer seconds
/// per input for nothing the short ones do not reach.
const MAX_FUZZ_SECONDS: f64 = 120.0;

/// Longest plan the `run` target runs, s: the shipped tasks last 9–14 s.
const MAX_RUN_SECONDS: f64 = 15.0;

/// Most plant steps the `run` target lets a run take: a run may not take
/// more than its plan's length over its step (rounded up, and the ticks'
/// own), and an input that would take more is not run.
const RUN_STEP_BUDGET: f64 = 300_000.0;

/// `data` read as a script, checked, with no errors, and no longer than
/// `longest` seconds.
fn clean(data: &[u8], longest: f64) -> Option<(String, Program)> {
    let loaded = source::from_bytes("fuzz.task".into(), data.to_vec()).ok()?;
    let checked = check::check(&loaded.text, Context::default());
    let program = checked
        .program
        .filter(|_| !checked.diagnostics.iter().any(|d| d.is_error()))?;
    let total: f64 = program
        .tasks
        .iter()
        .flat_map(|t| t.ops.iter())
        .map(|o| o.duration)
        .sum();
    (total.is_finite() && total <= longest).then_some((loaded.text, program))
}

/// Whether `s` lies inside `text`, on character boundaries.
fn in_bounds(text: &str, s: Span) -> bool {
    let (a, b) = (s.start as usize, s.end as usize);
    a <= b && b <= text.len() && text.is_char_boundary(a) && text.is_char_boundary(b)
}

/// Plans `data` read as a script, if it checks clean. Panics if a plan that
/// is called feasible holds a value that is not finite, or if a finding or a
/// phase points outside the input.
#[doc(hidden)]
pub fn plan_one(data: &[u8]) {
    let Some((text, program)) = clean(data, MAX_FUZZ_SECONDS) else {
        return;
    };
    let robot = Robot::dual_planar();
    let planned = crate::plan::plan(&program, &robot);
    let text = &text;
    let in_bounds = |s: Span| in_bounds(text, s);
    let findings = super::finding::of_plan(&program, &planned.issues);
    for f in &findings {
        assert!(
            in_bounds(f.span),
            "{} at {:?} outside the input",
            f.error.code(),
            f.span
        );
    }
    // Worded and rendered without a panic.
    let file = super::SourceFile::new("fuzz.task", text.clone());
    let _ = super::to_json(&file, &findings);
    let plan = &planned.plan;
    for p in &plan.phases {
        assert!(
            in_bounds(p.span),
            "phase {} at {:?} outside the input",
            p.kind,
            p.span
        );
        assert!(p.start <= p.end, "phase {} ends before it starts", p.kind);
    }
    if !planned.issues.is_empty() {
        return;
    }
    let s = &plan.samples;
    let finite = |what: &str, values: &mut dyn Iterator<Item = f64>| {
        for v in values {
            assert!(v.is_finite(), "a feasible plan holds {v} in {what}");
        }
    };
    finite("time", &mut s.time.iter().copied());
    finite("squeeze", &mut s.squeeze.iter().copied());
    for (arm, side) in s.arms.iter().zip(crate::robot::ArmSide::BOTH) {
        let unkept = plan.unkept(&robot, side);
        for (what, track) in [
            ("tip", &arm.tip),
            ("tip_velocity", &unkept.tip_velocity),
            ("tip_acceleration", &unkept.tip_acceleration),
            ("theta", &arm.theta),
            ("omega", &arm.omega),
            ("alpha", &arm.alpha),
            ("torque", &arm.torque),
            ("reference", &arm.reference),
            ("interaction", &unkept.interaction),
        ] {
            finite(what, &mut track.iter().flatten().copied());
        }
        finite("contact", &mut arm.contact.iter().flatten().copied());
    }
    for poses in &s.objects {
        finite("objects", &mut poses.iter().flatten().copied());
    }
    finite("delta", &mut plan.delta.iter().flatten().copied());
    finite(
        "switching_gain",
        &mut plan.switching_gain.iter().flatten().copied(),
    );
    finite("unmeasured", &mut plan.unmeasured.iter().flatten().copied());
    for c in plan.samples.arms.iter().map(|a| &a.coupling) {
        finite("coupling", &mut c.iter().flatten().copied());
    }
}

/// Runs `data` read as a script, if it checks and plans clean and its plan
/// is short, under the script's own controller and plant, with the trace
/// kept. Panics if the run takes more plant steps than its plan allows,
/// if a run called ok reports a failure or holds a value that is not
/// finite (a figure, the final pose, a trace row), or if a finding of the
/// run points outside the input or cannot be worded. Returns whether it
/// ran.
#[doc(hidden)]
pub fn run_one(data: &[u8]) -> bool {
    let Some((text, program)) = clean(data, MAX_RUN_SECONDS) else {
        return false;
    };
    let robot = Robot::dual_planar();
    let planned = crate::plan::plan(&program, &robot);
    if !planned.issues.is_empty() {
        return false;
    }
    let plan = &planned.plan;
    let choices = crate::run::config::Choices {
        controller: None,
        seed: 0,
        actual: Vec::new(),
        record: true,
    };
    let setup = crate::run::config::setup(&program, plan, &choices);
    let allowed = (plan.duration() / setup.step).ceil() + plan.samples.time.len() as f64;
    if allowed.is_nan() || allowed > RUN_STEP_BUDGET {
        return false;
    }
    let Ok(outcome) = crate::run::run(&program, &robot, plan, &setup) else {
        return false;
    };
    assert!(
        outcome.steps as f64 <= allowed,
        "{} plant steps, {allowed} allowed",
        outcome.steps
    );
    assert!(
        outcome.sim_time.is_finite() && outcome.sim_time <= plan.duration() + 1e-9,
        "simulated to {} s of a {} s plan",
        outcome.sim_time,
        plan.duration()
    );
    let findings = super::finding::of_run(plan, &outcome.events);
    for f in &findings {
        assert!(
            in_bounds(&text, f.span),
            "{} at {:?} outside the input",
            f.error.code(),
            f.span
        );
    }
    let file = super::SourceFile::new("fuzz.task", text.clone());
    let _ = super::to_json(&file, &findings);
    if outcome.status != crate::run::Status::Ok {
        return true;
    }
    assert!(
        outcome.events.iter().all(|e| !e.kind.is_failure()),
        "a run called ok with a failure: {:?}",
        outcome.events
    );
    for f in &outcome.figures {
        for v in [
            f.max_tracking_error_rad,
            f.rms_tracking_error_rad,
            f.max_tip_error_m,
            f.rms_force_error_n,
            f.peak_torque_nm,
            f.chattering_nm_per_s,
        ] {
            assert!(v.is_finite(), "a run called ok measured {v}: {f:?}");
        }
    }
    if let Some(p) = &outcome.final_pose {
        for v in [p.x_m, p.y_m, p.angle_rad, p.error_m, p.error_rad] {
            assert!(v.is_finite(), "a run called ok ended at {p:?}");
        }
    }
    if let Some(trace) = &outcome.trace {
        assert!(!trace.is_empty(), "a run called ok kept no trace");
        for (k, row) in trace.rows.iter().enumerate() {
            // Every value but an absent object's pose (NaN in the CSV).
            let absent = row.object.is_none() as usize * 3;
            let n = row.values().count() - absent;
            assert!(
                row.values().take(n).all(f64::is_finite),
                "a run called ok holds a value that is not finite in trace row {k}"
            );
        }
    }
    true
}
