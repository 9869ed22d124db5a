//! `duet run` on the shipped tasks and on the method's claim: every task
//! ends where it should, the grip follows its profile, the sliding-mode law
//! tracks better than PD under load and parameter variation, computed torque
//! at its default gains carries the crate under them too, the default step
//! is converged, runs are deterministic, and a grip too weak
//! for the real object fails on the step that lifts it.

mod common;

use std::path::Path;

use common::{FiniteMax, duet, duet_in, root, shipped_scripts};
use serde_json::Value;

/// `duet run ARGS --format json`: the exit code and summary.json's content.
fn run(args: &[&str]) -> (i32, Value) {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let out = duet(&all);
    let summary = serde_json::from_slice(&out.stdout_bytes)
        .unwrap_or_else(|e| panic!("no summary from {args:?} ({e}): {}", out.stderr));
    (out.code, summary)
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number `{key}` in {v}"))
}

fn phases(summary: &Value) -> &Vec<Value> {
    summary["phases"].as_array().expect("phases")
}

/// The worst tip error over the phases that carry the object; infinite
/// when the run failed before it carried the object the whole way (a phase
/// never reached has no figures).
fn carry_error(summary: &Value) -> f64 {
    let carried: Option<Vec<f64>> = phases(summary)
        .iter()
        .filter(|p| matches!(p["name"].as_str(), Some("lift" | "move" | "place")))
        .map(|p| p["max_tip_error_m"].as_f64())
        .collect();
    let Some(carried) = carried else {
        return f64::INFINITY;
    };
    assert!(!carried.is_empty(), "no carrying phase");
    carried.iter().fold(0.0, |a, &b| a.finite_max(b))
}

#[test]
fn every_shipped_task_runs_to_ok_within_the_acceptance_bounds() {
    let scripts = shipped_scripts();
    assert!(scripts.len() >= 4);
    for script in scripts {
        let path = script.to_string_lossy().into_owned();
        let (code, s) = run(&[&path]);
        assert_eq!(code, 0, "{path}: {s}");
        assert_eq!(s["status"], "ok", "{path}");
        assert_eq!(s["controller"], "vss");
        let error = num(&s, "final_object_error_m");
        let angle = num(&s, "final_object_error_rad");
        assert!(error <= 1e-3, "{path}: final error {error} m");
        assert!(
            angle <= 0.5f64.to_radians(),
            "{path}: final angle error {angle} rad"
        );
        let mut held = 0;
        for p in phases(&s) {
            let (want, got) = (num(p, "rms_force_n"), num(p, "rms_force_error_n"));
            if want > 0.0 {
                held += 1;
                assert!(
                    got <= 0.05 * want,
                    "{path} {}: squeeze off by {got} N of {want} N",
                    p["name"]
                );
            }
        }
        assert!(held >= 3, "{path}: only {held} held phases");
        assert!(num(&s, "sim_time_s") > 5.0);
    }
}

/// pick_and_place with a 30 N grip, written next to the test's output.
fn strong_grip_script(dir: &Path, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("tasks/pick_and_place.task"))
        .expect("read pick_and_place");
    let text = format!("{extra}\n{}", text.replace("with 12 N", "with 30 N"));
    let path = dir.join("strong_grip.task");
    std::fs::write(&path, text).expect("write script");
    path.to_string_lossy().into_owned()
}

/// The four conditions of the method's claim: nominal, the crate three
/// times heavier, every link 30 % heavier, and both.
const CONDITIONS: [&[&str]; 4] = [
    &[],
    &["--set", "crate.mass=1.5kg"],
    &["--set", "links.mass_scale=1.3"],
    &["--set", "crate.mass=1.5kg", "--set", "links.mass_scale=1.3"],
];

/// At matched tuning computed torque, with the whole arm's model, carries
/// the crate closer than vss does (docs/control.md): the claim held here is
/// against the model-free PD only.
#[test]
fn sliding_mode_tracks_better_than_pd_under_load_and_link_mass_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = strong_grip_script(dir.path(), "");
    for (k, condition) in CONDITIONS.iter().enumerate() {
        let mut errors = Vec::new();
        for controller in ["vss", "pd"] {
            let mut args = vec![script.as_str(), "--controller", controller];
            args.extend_from_slice(condition);
            let (_, s) = run(&args);
            let carry = carry_error(&s);
            if controller == "vss" {
                assert_eq!(s["status"], "ok", "{condition:?}");
                assert!(num(&s, "final_object_error_m") <= 3e-3, "{condition:?}");
                assert!(carry <= 3e-3, "{condition:?}: carry error {carry}");
            }
            errors.push(carry);
        }
        if k > 0 {
            assert!(
                errors[0] < errors[1],
                "{condition:?}: vss {} pd {}",
                errors[0],
                errors[1]
            );
        }
    }
}

/// At its default gains (the matched bandwidth) computed torque completes
/// pick_and_place with a 30 N grip under the four conditions, carrying the
/// crate within 1 mm; at the former 8 Hz it carried it 1.8 mm off under
/// both.
#[test]
fn computed_torque_at_its_defaults_completes_the_four_conditions() {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = strong_grip_script(dir.path(), "");
    for condition in CONDITIONS {
        let mut args = vec![script.as_str(), "--controller", "computed_torque"];
        args.extend_from_slice(condition);
        let (code, s) = run(&args);
        assert_eq!(code, 0, "{condition:?}: {s}");
        assert_eq!(s["status"], "ok", "{condition:?}");
        let carry = carry_error(&s);
        assert!(carry <= 1e-3, "{condition:?}: carry error {carry} m");
    }
}

/// Torque variation per second over the whole run, summed over joints.
fn chattering(s: &Value) -> f64 {
    let total: f64 = phases(s)
        .iter()
        .map(|p| num(p, "chattering_nm_per_s") * (num(p, "end_s") - num(p, "start_s")))
        .sum();
    total / num(s, "sim_time_s")
}

#[test]
fn the_boundary_layer_keeps_chattering_near_computed_torque() {
    let path = root().join("tasks/pick_and_place.task");
    let path = path.to_string_lossy();
    let (_, vss) = run(&[&path]);
    let (_, ct) = run(&[&path, "--controller", "computed_torque"]);
    let (a, b) = (chattering(&vss), chattering(&ct));
    assert!(a.is_finite() && b > 0.0);
    assert!(
        a <= 3.0 * b,
        "vss {a} N·m/s against computed torque {b} N·m/s"
    );
    // Pure switching chatters: the layer is what keeps it down.
    let dir = tempfile::tempdir().expect("temp dir");
    let script = strong_grip_script(dir.path(), "controller vss {\n  boundary 0\n}");
    let (_, switching) = run(&[&script]);
    assert!(
        chattering(&switching) > 10.0 * a,
        "{}",
        chattering(&switching)
    );
}

#[test]
fn interaction_compensation_lowers_the_tracking_error_in_held_phases() {
    let dir = tempfile::tempdir().expect("temp dir");
    let on = strong_grip_script(dir.path(), "");
    let (_, with) = run(&[&on, "--set", "crate.mass=1.5kg"]);
    let off_dir = tempfile::tempdir().expect("temp dir");
    let off = strong_grip_script(off_dir.path(), "controller vss {\n  compensation off\n}");
    let (_, without) = run(&[&off, "--set", "crate.mass=1.5kg"]);
    let (a, b) = (carry_error(&with), carry_error(&without));
    assert!(a < 0.5 * b, "with compensation {a} m, without {b} m");
}

#[test]
fn the_default_step_is_converged() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fine = strong_grip_script(dir.path(), "sim {\n  step 0.1 ms\n}");
    let fine = fine.replace("with 30 N", "with 12 N");
    let text = std::fs::read_to_string(&fine).expect("read");
    std::fs::write(&fine, text.replace("with 30 N", "with 12 N")).expect("write");
    let path = root().join("tasks/pick_and_place.task");
    let (_, coarse) = run(&[&path.to_string_lossy()]);
    let (_, fine) = run(&[&fine]);
    assert!(num(&fine, "steps") >= 9.0 * num(&coarse, "steps"));
    let pose = |s: &Value, k: &str| num(&s["final_object_pose"], k);
    let dx = pose(&coarse, "x_m") - pose(&fine, "x_m");
    let dy = pose(&coarse, "y_m") - pose(&fine, "y_m");
    let d = (dx * dx + dy * dy).sqrt();
    assert!(d <= 1e-4, "default step and a tenth of it end {d} m apart");
}

#[test]
fn the_same_seed_gives_the_same_trace_and_noise_makes_seeds_differ() {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = strong_grip_script(dir.path(), "sensor force {\n  noise 0.05 N\n}");
    let trace = |seed: &str, out: &str| {
        let out_dir = dir.path().join(out);
        let o = out_dir.to_string_lossy().into_owned();
        let r = duet_in(
            dir.path(),
            &["run", &script, "--seed", seed, "--out", &o],
            None,
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        std::fs::read(out_dir.join("trace.csv")).expect("trace.csv")
    };
    let a = trace("1", "a");
    let b = trace("1", "b");
    let c = trace("2", "c");
    assert!(a.len() > 100_000);
    assert!(a == b, "the same seed gave different traces");
    assert!(a != c, "different seeds gave the same noisy trace");
    let header =
        String::from_utf8_lossy(&a[..a.iter().position(|&x| x == b'\n').unwrap_or(0)]).into_owned();
    assert!(header.starts_with("time_s,phase,l1_theta,") && header.ends_with("object_angle"));
}

#[test]
fn a_grip_too_weak_for_the_real_object_fails_at_the_lift() {
    let path = root().join("tasks/pick_and_place.task");
    // 2·μ·F = 14.4 N holds 0.5 kg but not 3 kg.
    let (code, s) = run(&[&path.to_string_lossy(), "--set", "crate.mass=3kg"]);
    assert_eq!(code, 3, "{s}");
    assert_eq!(s["status"], "failed");
    let events = s["events"].as_array().expect("events");
    let first = events
        .iter()
        .find(|e| e["severity"] == "error")
        .unwrap_or_else(|| panic!("no failure in {s}"));
    assert!(
        matches!(
            first["kind"].as_str(),
            Some("slip" | "dropped" | "contact_lost")
        ),
        "{first}"
    );
    // Line 16 of the script: `lift crate by 8 cm in 1.5 s`.
    assert_eq!(first["line"], 16, "{first}");
}

#[test]
fn the_script_can_say_what_the_plant_really_is_and_which_controller_runs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    // The same weak grip as above, said in the script.
    let heavy = dir.path().join("heavy.task");
    std::fs::write(
        &heavy,
        format!("sim {{\n  actual crate.mass 3 kg\n}}\n{text}"),
    )
    .expect("write");
    let (code, s) = run(&[&heavy.to_string_lossy()]);
    assert_eq!(code, 3, "{s}");
    // Without it the same script runs clean.
    let light = dir.path().join("light.task");
    std::fs::write(
        &light,
        format!("sim {{\n  actual crate.mass 0.5 kg\n}}\n{text}"),
    )
    .expect("write");
    assert_eq!(run(&[&light.to_string_lossy()]).0, 0);
    // The first controller block chooses the controller; --controller wins.
    let pd = dir.path().join("pd.task");
    std::fs::write(
        &pd,
        format!("controller pd {{\n  bandwidth 16 Hz\n}}\n{text}"),
    )
    .expect("write");
    let pd = pd.to_string_lossy();
    assert_eq!(run(&[&pd]).1["controller"], "pd");
    assert_eq!(run(&[&pd, "--controller", "vss"]).1["controller"], "vss");
}

/// A post the plan did not know of stands where the left arm's second link
/// passes: run on the real scene, the plan's links run into it, and the run
/// fails with a collision at the approach, naming the link and the post.
#[test]
fn a_link_that_runs_into_a_fixture_the_plan_did_not_know_is_a_collision() {
    use duet::lang::{Context, check};
    use duet::robot::{ArmSide, Robot};
    use duet::run::event::EventKind;
    let scene = |post: &str| {
        format!(
            "fixture table {{\n  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)\n}}\n{post}\
             object crate {{\n  size 8 cm x 12 cm\n  mass 0.5 kg\n  at (0.22 m, -0.70 m)\n}}\n\
             task t {{\n  approach both to crate in 2 s\n  grasp crate with 12 N friction 0.6 in 0.5 s\n}}\n"
        )
    };
    let robot = Robot::dual_planar();
    let believed = check(&scene(""), Context::default())
        .program
        .expect("checks");
    let real = check(
        &scene("fixture post {\n  box from (-0.20 m, -0.62 m) to (-0.17 m, -0.48 m)\n}\n"),
        Context::default(),
    )
    .program
    .expect("checks");
    let planned = duet::plan::plan(&believed, &robot);
    assert!(planned.issues.is_empty(), "{:?}", planned.issues);
    let setup = duet::run::config::setup(&real, &planned.plan, &Default::default());
    let outcome = duet::run::run(&real, &robot, &planned.plan, &setup).expect("runs");
    let hit = outcome
        .events
        .iter()
        .find_map(|e| match &e.kind {
            EventKind::Collision {
                side,
                link,
                obstacle,
                depth,
            } => Some((e.phase, e.time, *side, *link, obstacle.clone(), *depth)),
            _ => None,
        })
        .expect("a collision");
    let (phase, time, side, link, obstacle, depth) = hit;
    assert_eq!(
        (side, link, obstacle.as_str()),
        (ArmSide::Left, duet::robot::LinkIndex::SECOND, "post")
    );
    assert_eq!(
        planned.plan.phases[phase].kind,
        duet::plan::PhaseKind::Approach
    );
    assert!(time > 0.5 && time < 1.5 && depth > 0.002, "{time} {depth}");
    assert_eq!(outcome.status, duet::run::Status::Failed);
}

/// A controller that turns out torques that are not numbers fails the run
/// on its first tick, and both arms' actuators report it: neither error
/// hides the other.
#[test]
fn both_arms_report_a_torque_that_is_not_a_number() {
    use duet::lang::{Context, check};
    use duet::plant::{SimError, Subject};
    use duet::robot::{ArmSide, Robot};
    use duet::run::event::EventKind;
    let path = root().join("tasks/pick_and_place.task");
    let text = std::fs::read_to_string(path).expect("script");
    let program = check(&text, Context::default()).program.expect("checks");
    let robot = Robot::dual_planar();
    let planned = duet::plan::plan(&program, &robot);
    let mut setup = duet::run::config::setup(&program, &planned.plan, &Default::default());
    setup.coord.vss = setup.coord.vss.map(|g| duet::control::Gains {
        surface: f64::NAN,
        ..g
    });
    let outcome = duet::run::run(&program, &robot, &planned.plan, &setup).expect("runs");
    assert_eq!(outcome.status, duet::run::Status::Failed);
    let sides: Vec<ArmSide> = outcome
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Diverged(SimError::NonFinite {
                subject: Subject::Arm { side, .. },
                ..
            }) if e.time == 0.0 => Some(*side),
            _ => None,
        })
        .collect();
    assert_eq!(sides, ArmSide::BOTH, "{:?}", outcome.events);
}
