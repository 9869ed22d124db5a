//! The body of the `plan` fuzz target (fuzz/), also replayed over its corpus
//! by the tests. It sits in the report room, the one room that knows both the
//! language and the planner: every input that checks clean is planned, and
//! the plan's findings are located in the script and worded.

use crate::lang::{Context, check, source};
use crate::robot::Robot;
use crate::span::Span;

/// Longest plan the target plans, s: a longer one costs the fuzzer seconds
/// per input for nothing the short ones do not reach.
const MAX_FUZZ_SECONDS: f64 = 120.0;

/// Plans `data` read as a script, if it checks clean. Panics if a plan that
/// is called feasible holds a value that is not finite, or if a finding or a
/// phase points outside the input.
#[doc(hidden)]
pub fn plan_one(data: &[u8]) {
    let Ok(loaded) = source::from_bytes("fuzz.task".into(), data.to_vec()) else {
        return;
    };
    let checked = check::check(&loaded.text, Context::default());
    let Some(program) = checked
        .program
        .filter(|_| !checked.diagnostics.iter().any(|d| d.is_error()))
    else {
        return;
    };
    let total: f64 = program
        .tasks
        .iter()
        .flat_map(|t| t.ops.iter())
        .map(|o| o.duration)
        .sum();
    if total.is_nan() || total > MAX_FUZZ_SECONDS {
        return;
    }
    let robot = Robot::dual_planar();
    let planned = crate::plan::plan(&program, &robot);
    let text = &loaded.text;
    let in_bounds = |s: Span| {
        let (a, b) = (s.start as usize, s.end as usize);
        a <= b && b <= text.len() && text.is_char_boundary(a) && text.is_char_boundary(b)
    };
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
