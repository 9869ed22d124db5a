//! What a run's verdict means: the plan's final pose is where a released
//! object comes to rest, a run that leaves the object elsewhere is off
//! target, and an object launched by an unstable step is a diverged
//! simulation, never a slip of the grip.

mod common;

use std::path::{Path, PathBuf};

use common::{duet, root};
use serde_json::Value;

/// `duet run FILE ARGS --format json`: the exit code and the summary.
fn run(file: &Path, args: &[&str]) -> (i32, Value) {
    let file = file.to_string_lossy();
    let mut all = vec!["run", file.as_ref()];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let out = duet(&all);
    let summary = serde_json::from_slice(&out.stdout_bytes)
        .unwrap_or_else(|e| panic!("no summary from {file} ({e}): {}", out.stderr));
    (out.code, summary)
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number `{key}` in {v}"))
}

/// A shipped task with `edits` (each `(from, to)`, each found once), written
/// to `dir`.
fn edited(dir: &Path, task: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(root().join("tasks").join(task)).expect("read task");
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "`{from}` in {task}");
        text = text.replace(from, to);
    }
    let path = dir.join(task);
    std::fs::write(&path, text).expect("write script");
    path
}

/// The events of `kind` in the summary.
fn events<'a>(s: &'a Value, kind: &str) -> Vec<&'a Value> {
    s["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter(|e| e["kind"] == kind)
        .collect()
}

/// pick_and_place's crate, lifted 4 cm and let go in the air over the table.
fn dropped_crate(dir: &Path) -> PathBuf {
    edited(
        dir,
        "pick_and_place.task",
        &[
            (
                "  move crate to (0.38 m, -0.62 m) in 2 s\n  place crate on table in 1.5 s\n",
                "",
            ),
            ("lift crate by 8 cm", "lift crate by 4 cm"),
        ],
    )
}

#[test]
fn an_object_let_go_in_the_air_is_judged_where_it_lands() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (code, s) = run(&dropped_crate(dir.path()), &[]);
    assert_eq!(code, 0, "{s}");
    assert_eq!(s["status"], "ok");
    // It lands on the table (top at y = −0.76 m), its centre 6 cm above.
    let pose = &s["final_object_pose"];
    assert!((num(pose, "y_m") + 0.70).abs() < 1e-3, "{pose}");
    // The plan puts it there too: the 4 cm it fell are no error.
    assert!(num(&s, "final_object_error_m") < 1e-3, "{s}");
}

#[test]
fn a_peg_let_go_part_way_into_a_hole_is_judged_on_the_hole_floor() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = edited(
        dir.path(),
        "pin_in_hole.task",
        &[("depth 6 cm in 2 s", "depth 3 cm in 2 s")],
    );
    let (code, s) = run(&path, &[]);
    assert_eq!(code, 0, "{s}");
    // The socket's floor is 6 cm under its rim at y = −0.78 m; the peg is
    // 16 cm tall.
    let pose = &s["final_object_pose"];
    assert!((num(pose, "y_m") + 0.76).abs() < 1e-3, "{pose}");
    assert!(num(&s, "final_object_error_m") < 1e-3, "{s}");
}

#[test]
fn an_object_that_topples_off_an_edge_is_off_target_on_its_release() {
    let dir = tempfile::tempdir().expect("temp dir");
    // The crate's centre set down on the table's very edge: the check lets
    // it rest there, the plant tips it over.
    let path = edited(
        dir.path(),
        "pick_and_place.task",
        &[(
            "move crate to (0.38 m, -0.62 m)",
            "move crate to (0.55 m, -0.62 m)",
        )],
    );
    let (code, s) = run(&path, &[]);
    assert_eq!(code, 3, "{s}");
    assert_eq!(s["status"], "failed");
    let off = events(&s, "off_target");
    assert_eq!(off.len(), 1, "{s}");
    assert_eq!(off[0]["code"], "duet::run::off_target");
    assert_eq!(off[0]["severity"], "error");
    // Line 19: `release crate in 0.5 s`, the step that last moved it.
    assert_eq!(off[0]["line"], 19, "{}", off[0]);
    assert!(num(&s, "final_object_error_m") > 5e-3, "{s}");
}

#[test]
fn an_object_launched_by_an_unstable_step_is_diverged_not_a_slip() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dropped_crate(dir.path());
    // At the default 1 ms step a 20 g crate's contacts are unstable.
    for mass in ["0.005kg", "0.02kg"] {
        let set = format!("crate.mass={mass}");
        let (code, s) = run(&path, &["--set", &set]);
        assert_eq!(code, 3, "{s}");
        let errors: Vec<&Value> = s["events"]
            .as_array()
            .expect("events")
            .iter()
            .filter(|e| e["severity"] == "error")
            .collect();
        assert_eq!(errors.len(), 1, "{mass}: {s}");
        assert_eq!(errors[0]["kind"], "diverged", "{mass}: {}", errors[0]);
        assert_eq!(errors[0]["code"], "duet::run::diverged");
        let message = errors[0]["message"].as_str().expect("message");
        assert!(!message.contains("grip"), "{message}");
    }
}

/// `duet check FILE --format json`: the exit code and the diagnostics.
fn check(file: &Path) -> (i32, Vec<Value>) {
    let out = duet(&["check", &file.to_string_lossy(), "--format", "json"]);
    let json: Value = serde_json::from_slice(&out.stdout_bytes)
        .unwrap_or_else(|e| panic!("no JSON ({e}): {}", out.stderr));
    let found = json["diagnostics"].as_array().expect("diagnostics").clone();
    (out.code, found)
}

fn with_code<'a>(found: &'a [Value], code: &str) -> Vec<&'a Value> {
    found.iter().filter(|d| d["code"] == code).collect()
}

#[test]
fn a_step_too_large_for_the_lightest_object_is_rejected_on_its_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    // 2.785·√(m / 4k) with k = 10⁵ N/m: 1 ms needs 52 g, 0.5 ms 13 g.
    let cases = [
        // The step given, too large for a 20 g crate: on the step's line.
        ("mass 0.02 kg", "sim { step 1 ms }\n", Some((13, 0.623e-3))),
        ("mass 0.02 kg", "sim { step 0.5 ms }\n", None),
        // The default step, an object too light for it: on the object.
        ("mass 0.05 kg", "", Some((7, 0.985e-3))),
        ("mass 0.06 kg", "", None),
        // A real mass that breaks it where the script's does not.
        (
            "mass 0.5 kg",
            "sim { actual crate.mass 20 g }\n",
            Some((13, 0.623e-3)),
        ),
    ];
    for (mass, sim, expected) in cases {
        let path = edited(
            dir.path(),
            "pick_and_place.task",
            &[
                ("mass 0.5 kg", mass),
                (
                    "task pick_and_place {",
                    &format!("{sim}task pick_and_place {{"),
                ),
            ],
        );
        let (code, found) = check(&path);
        let unstable = with_code(&found, "duet::sim::unstable");
        match expected {
            Some((line, largest)) => {
                assert_eq!(code, 1, "{mass} {sim}: {found:?}");
                assert_eq!(unstable.len(), 1, "{mass} {sim}: {found:?}");
                assert_eq!(unstable[0]["line"], line, "{mass} {sim}: {}", unstable[0]);
                let message = unstable[0]["message"].as_str().expect("message");
                let ms = format!("{} ms", (largest * 1e6_f64).round() / 1e3);
                assert!(message.contains(&ms), "{message} lacks {ms}");
            }
            None => {
                assert_eq!(code, 0, "{mass} {sim}: {found:?}");
                assert!(unstable.is_empty(), "{found:?}");
            }
        }
    }
}

#[test]
fn a_step_so_small_the_run_would_take_too_many_plant_steps_is_rejected() {
    let dir = tempfile::tempdir().expect("temp dir");
    // pick_and_place lasts 9 s: 9·10⁷ steps of 0.1 µs, 9·10⁶ of 1 µs.
    for (step, rejected) in [("0.0001 ms", true), ("0.001 ms", false)] {
        let sim = format!("sim {{ step {step} }}\ntask pick_and_place {{");
        let path = edited(
            dir.path(),
            "pick_and_place.task",
            &[("task pick_and_place {", &sim)],
        );
        let (code, found) = check(&path);
        let steps = with_code(&found, "duet::sim::steps");
        assert_eq!(steps.len(), usize::from(rejected), "{step}: {found:?}");
        assert_eq!(code, i32::from(rejected), "{step}: {found:?}");
        if rejected {
            assert_eq!(steps[0]["line"], 13, "{}", steps[0]);
        }
    }
    // On the command line too, before anything runs.
    let path = root().join("tasks/pick_and_place.task");
    let out = duet(&["run", &path.to_string_lossy(), "--set", "sim.step=0.0001ms"]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains("duet::sim::steps"), "{}", out.stderr);
}

/// pick_and_place with a 3 kg crate: the grip of 14.4 N lets it slip at
/// the lift (line 16), and the run stops there.
fn failed_at_the_lift(out: &Path) -> (Value, String) {
    let path = root().join("tasks/pick_and_place.task");
    let dir = out.to_string_lossy();
    let args = ["--set", "crate.mass=3kg", "--out", dir.as_ref()];
    let human = duet(
        &[
            &["run", &path.to_string_lossy(), "--color", "never"],
            &args[..],
        ]
        .concat(),
    );
    assert_eq!(human.code, 3, "{}", human.stderr);
    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    (serde_json::from_str(&summary).expect("json"), human.stdout)
}

#[test]
fn figures_of_phases_a_failed_run_never_reached_are_null_and_a_dash() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (s, table) = failed_at_the_lift(dir.path());
    let sim_time = num(&s, "sim_time_s");
    let figures = [
        "max_tracking_error_rad",
        "rms_tracking_error_rad",
        "max_tip_error_m",
        "rms_force_error_n",
        "rms_force_n",
        "chattering_nm_per_s",
        "peak_torque_nm",
        "peak_torque_ratio",
    ];
    let phases = s["phases"].as_array().expect("phases");
    let unreached: Vec<&Value> = phases
        .iter()
        .filter(|p| num(p, "start_s") >= sim_time)
        .collect();
    assert_eq!(unreached.len(), 5, "{s}");
    for p in &phases[..] {
        let reached = num(p, "start_s") < sim_time;
        for f in figures {
            assert_eq!(p[f].is_number(), reached, "{f} of {p}");
            assert_eq!(p[f].is_null(), !reached, "{f} of {p}");
        }
    }
    // The table's rows of those phases show dashes, not 0.000 (100 %).
    let rows: Vec<&str> = table
        .lines()
        .filter(|l| l.contains("retreat") || l.contains(" move "))
        .collect();
    assert_eq!(rows.len(), 2, "{table}");
    for row in rows {
        assert!(!row.contains("100 %") && !row.contains("0.000"), "{row}");
        assert_eq!(
            row.split_whitespace().filter(|w| *w == "-").count(),
            6,
            "{row}"
        );
    }
}

#[test]
fn a_failed_run_divides_its_torque_variation_by_the_time_it_ran() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (s, _) = failed_at_the_lift(dir.path());
    let trace = std::fs::read_to_string(dir.path().join("trace.csv")).expect("trace.csv");
    let mut lines = trace.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let torque: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].ends_with("_torque"))
        .collect();
    let phase = header.iter().position(|h| *h == "phase").expect("phase");
    assert_eq!(torque.len(), 6);
    // Σ_j Σ_k |ΔT_j| over the ticks of the lift (and the step into it).
    let mut last: Option<Vec<f64>> = None;
    let mut variation = 0.0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let t: Vec<f64> = torque
            .iter()
            .map(|&i| cells[i].parse().expect("torque"))
            .collect();
        if let Some(l) = &last
            && cells[phase] == "lift"
        {
            variation += t.iter().zip(l).map(|(a, b)| (a - b).abs()).sum::<f64>();
        }
        last = Some(t);
    }
    let lift = s["phases"]
        .as_array()
        .expect("phases")
        .iter()
        .find(|p| p["name"] == "lift")
        .expect("lift");
    let spent = num(&s, "sim_time_s") - num(lift, "start_s");
    assert!(
        spent < num(lift, "end_s") - num(lift, "start_s") - 0.5,
        "{lift}"
    );
    let want = variation / spent;
    let got = num(lift, "chattering_nm_per_s");
    assert!(
        (got - want).abs() < 0.02 * want,
        "lift: {got} N·m/s, the trace {want}"
    );
}

#[test]
fn a_run_that_diverged_at_the_start_has_no_figures() {
    use duet::lang::{Context, check};
    use duet::report::{SourceFile, summary::summary};
    let path = root().join("tasks/pick_and_place.task");
    let text = std::fs::read_to_string(path).expect("script");
    let program = check(&text, Context::default()).program.expect("checks");
    let robot = duet::robot::Robot::dual_planar();
    let plan = duet::plan::plan(&program, &robot).plan;
    let mut setup = duet::run::config::setup(&program, &plan, &Default::default());
    // A torque that is not a number at the first tick.
    setup.coord.vss = setup.coord.vss.map(|g| duet::control::Gains {
        surface: f64::NAN,
        ..g
    });
    let outcome = duet::run::run(&program, &robot, &plan, &setup).expect("runs");
    assert_eq!(outcome.sim_time, 0.0);
    let file = SourceFile::new("pick_and_place.task", text);
    let s = summary(
        &file,
        &plan,
        &outcome,
        duet::program::settings::ControllerChoice::Vss,
        0,
        Vec::new(),
    );
    let json = serde_json::to_value(&s).expect("json");
    for key in [
        "max_tracking_error_rad",
        "rms_force_error_n",
        "chattering_nm_per_s",
        "peak_torque_nm",
    ] {
        assert!(json[key].is_null(), "{key}: {}", json[key]);
    }
    for p in json["phases"].as_array().expect("phases") {
        assert!(p["max_tracking_error_rad"].is_null(), "{p}");
        assert!(p["peak_torque_nm"].is_null(), "{p}");
    }
}

/// pick_and_place run in-process with `extra` before its task, under
/// `controller`, keeping the trace: the plan, the outcome and the summary.
fn traced(
    extra: &str,
    controller: duet::program::settings::ControllerChoice,
) -> (duet::plan::Plan, duet::run::Outcome, Value) {
    use duet::lang::{Context, check};
    use duet::report::{SourceFile, summary::summary};
    let text = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    let text = text.replace(
        "task pick_and_place {",
        &format!("{extra}task pick_and_place {{"),
    );
    let program = check(&text, Context::default()).program.expect("checks");
    let robot = duet::robot::Robot::dual_planar();
    let plan = duet::plan::plan(&program, &robot).plan;
    let choices = duet::run::config::Choices {
        controller: Some(controller),
        ..Default::default()
    };
    let mut setup = duet::run::config::setup(&program, &plan, &choices);
    setup.record = true;
    let outcome = duet::run::run(&program, &robot, &plan, &setup).expect("runs");
    let file = SourceFile::new("pick_and_place.task", text);
    let s = summary(&file, &plan, &outcome, controller, 0, Vec::new());
    let json = serde_json::to_value(&s).expect("json");
    (plan, outcome, json)
}

#[test]
fn the_chattering_net_of_the_plan_and_the_layer_occupancy_are_read_from_what_ran() {
    use duet::program::settings::ControllerChoice;
    use duet::robot::LinkId;
    // Links 50 % heavier than the model: σ leaves the layer in places.
    let (plan, outcome, s) = traced(
        "sim { actual links.mass_scale 1.5 }\n",
        ControllerChoice::Vss,
    );
    assert_eq!(s["status"], "ok", "{s}");
    let trace = outcome.trace.as_ref().expect("trace");
    let samples = &plan.samples;
    let mut net = 0.0;
    let mut last: Option<[f64; 6]> = None;
    let mut outside = vec![[0usize; 6]; plan.phases.len()];
    let mut ticks = vec![0usize; plan.phases.len()];
    for (k, row) in trace.rows.iter().enumerate() {
        let mut d = [0.0; 6];
        let phase = trace.phase[k] as usize;
        ticks[phase] += 1;
        for (i, l) in LinkId::ALL.into_iter().enumerate() {
            let link = &row.links[l];
            d[i] = link.torque - samples.arms[l.arm].torque[k][l.index];
            if link.sigma.abs() > link.phi {
                outside[phase][i] += 1;
            }
        }
        if let Some(last) = last {
            net += d.iter().zip(&last).map(|(a, b)| (a - b).abs()).sum::<f64>();
        }
        last = Some(d);
    }
    let want = net / outcome.sim_time;
    let got = num(&s, "chattering_net_nm_per_s");
    assert!(
        (got - want).abs() <= 1e-9 * want,
        "{got} against the trace's {want}"
    );
    // Net of the plan's own variation, less than the torque's variation.
    assert!(got < num(&s, "chattering_nm_per_s"), "{s}");
    let mut seen = 0.0_f64;
    for (p, phase) in s["phases"].as_array().expect("phases").iter().enumerate() {
        let shares = phase["outside_layer"].as_array().expect("shares");
        for i in 0..6 {
            let want = outside[p][i] as f64 / ticks[p] as f64;
            assert_eq!(shares[i].as_f64(), Some(want), "phase {p} link {i}");
            seen = seen.max(want);
        }
    }
    // The run passes, yet σ spent ticks outside the layer: the warning.
    assert!(seen > 0.0, "{s}");
    // The worst tip error of the carrying phases.
    let carry = ["lift", "move", "place"]
        .iter()
        .map(|name| {
            let p = s["phases"]
                .as_array()
                .expect("phases")
                .iter()
                .find(|p| p["name"] == *name);
            num(p.expect("phase"), "max_tip_error_m")
        })
        .fold(0.0, f64::max);
    assert_eq!(num(&s, "max_carry_tip_error_m"), carry);
    // A baseline has no σ.
    let (_, _, pd) = traced("", ControllerChoice::Pd);
    for phase in pd["phases"].as_array().expect("phases") {
        assert!(phase["outside_layer"].is_null(), "{phase}");
    }
    assert!(
        pd["chattering_net_nm_per_s"]
            .as_f64()
            .is_some_and(|v| v > 0.0),
        "{pd}"
    );
}
