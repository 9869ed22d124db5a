//! What the real plant is: `sim { actual ... }` in a script and `--set` on
//! the command line are one road. The same bad value gets the same finding
//! from both (code, words, label under the same part), a bad `--set` is a
//! command-line error pointing into the `--set` argument, the script's
//! values come first and a later value of a setting replaces an earlier
//! one, and what differs is recorded in summary.json, the table and
//! report.html. A settings block's `--set BLOCK.KEY=VALUE` is read as the
//! block's line, runs as the block does, and is recorded apart.

mod common;

use common::{duet, duet_in, root};
use serde_json::Value;

fn pick_and_place() -> String {
    std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read")
}

fn json(bytes: &[u8], what: &str) -> Value {
    serde_json::from_slice(bytes).unwrap_or_else(|e| panic!("{what}: no JSON ({e})"))
}

/// The one diagnostic of a JSON report.
fn only(report: &Value, what: &str) -> Value {
    let found = report["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(found.len(), 1, "{what}: {report:#}");
    found[0].clone()
}

/// Bad values, written as a script writes them (NAME VALUE); `--set`
/// writes the same text as NAME=VALUE.
const BAD: &[(&str, &str, &str)] = &[
    ("crat.mass", "1 kg", "duet::actual::unknown"),
    ("box.mass", "1 kg", "duet::actual::unknown"),
    ("crate.mas", "1 kg", "duet::actual::property"),
    ("left.m4", "1 kg", "duet::actual::property"),
    ("table.width", "1 cm", "duet::actual::property"),
    ("crate.mass", "1.5 m", "duet::unit::mismatch"),
    ("crate.friction", "2 N", "duet::unit::mismatch"),
    ("crate.mass", "1.5", "duet::unit::mismatch"),
    ("crate.mass", "1.5 kgs", "duet::syntax::unit"),
    ("crate.mass", "0 kg", "duet::value::range"),
    ("links.mass_scale", "0", "duet::value::range"),
    ("crate.friction", "-0.1", "duet::value::range"),
    ("crate.mass", "-1 kg", "duet::value::range"),
    ("crate.friction", "NaN", "duet::syntax::number"),
    ("crate.mass", "1e999 kg", "duet::syntax::number"),
    // The joints, the sensors and the control, and the times of steps.
    ("left.j2.friction", "0.5 kg", "duet::unit::mismatch"),
    ("left.j2.friction", "-0.5 Nm", "duet::value::range"),
    ("right.j3.damping", "0.5 Nm", "duet::unit::mismatch"),
    ("left.j4.friction", "1 Nm", "duet::actual::property"),
    ("left.friction", "1 Nm", "duet::actual::property"),
    ("sensor.forc.noise", "1 N", "duet::actual::property"),
    ("sensor.force.rate", "0 Hz", "duet::value::range"),
    ("control.delay", "2 s", "duet::value::range"),
    ("right.j1.torque_limit", "1.5", "duet::value::range"),
    ("crate.mass", "1 kg at 2 s", "duet::actual::time"),
    ("sensor.force.dropout", "3 s", "duet::actual::time"),
    ("left.j2.disturbance", "1 Nm at 2 N", "duet::unit::mismatch"),
    ("left.j2.disturbance", "1 Nm at -1 s", "duet::value::range"),
];

#[test]
fn a_bad_set_and_a_bad_actual_line_get_the_same_finding() {
    let dir = tempfile::tempdir().expect("temp dir");
    let task = dir.path().join("task.task");
    let task = task.to_string_lossy();
    let base = pick_and_place();
    for &(name, value, code) in BAD {
        // After the objects, so that a misspelt name has the same names to
        // be suggested from.
        let script = format!("{base}\nsim {{\n  actual {name} {value}\n}}\n");
        std::fs::write(&*task, &script).expect("write");
        let check = duet(&["check", &task, "--format", "json"]);
        assert_eq!(check.code, 1, "{name} {value}: {}", check.stdout);
        let by_script = only(&json(&check.stdout_bytes, name), name);
        let set = format!("{name}={value}");
        let run = duet(&[
            "run",
            "tasks/pick_and_place.task",
            "--set",
            &set,
            "--format",
            "json",
        ]);
        assert_eq!(run.code, 2, "{set}: {}", run.stdout);
        let by_set = only(&json(&run.stdout_bytes, &set), &set);
        assert_eq!(by_script["code"], code, "{name} {value}: {by_script:#}");
        for key in ["code", "severity", "message", "label", "help"] {
            assert_eq!(by_set[key], by_script[key], "{set}: {key}");
        }
        assert!(by_set["help"].is_string(), "{set}: no help");
        // The label stands under the same part: `  actual ` is 9 characters
        // before the name in the script. The script takes `NAME -1 kg` as a
        // subtraction and labels from the blank before the sign.
        assert_eq!(by_set["file"], "--set");
        assert_eq!(by_set["line"], 1);
        let column = |d: &Value| d["column"].as_i64().expect("column");
        let shift = if value.starts_with('-') { 8 } else { 9 };
        assert_eq!(column(&by_set), column(&by_script) - shift, "{set}");
    }
}

#[test]
fn a_misspelt_set_is_reported_under_its_bad_part_with_a_suggestion() {
    let r = duet(&[
        "--color",
        "never",
        "run",
        "tasks/pick_and_place.task",
        "--set",
        "crate.mass=1kg",
        "--set",
        "crate.mass=1.5 kgs",
        "--set",
        "crat.mass=1kg",
        "--set",
        "nonsense",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stdout.is_empty(), "ran anyway: {}", r.stdout);
    // Each argument is a line of the `--set` source, in the order given.
    for (line, code, under) in [
        (
            "--set:2:16",
            "duet::syntax::unit",
            "2 │ crate.mass=1.5 kgs\n   ·                ─┬─",
        ),
        (
            "--set:3:1",
            "duet::actual::unknown",
            "3 │ crat.mass=1kg\n   · ──┬─",
        ),
        (
            "--set:4:1",
            "duet::set::form",
            "4 │ nonsense\n   · ────┬───",
        ),
    ] {
        let at = r
            .stderr
            .find(line)
            .unwrap_or_else(|| panic!("no {line}: {}", r.stderr));
        // The report's code is the last one above its place.
        let last = r.stderr[..at].rfind("duet::").expect("a code");
        assert!(r.stderr[last..].starts_with(code), "{line}: {}", r.stderr);
        assert!(r.stderr[at..].contains(under), "{line}: {}", r.stderr);
    }
    assert!(r.stderr.contains("did you mean `crate`?"), "{}", r.stderr);
    assert!(r.stderr.contains("help: write `kg`"), "{}", r.stderr);
    assert!(
        r.stderr.contains("error: `--set` has 3 errors"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_bad_compare_axis_is_reported_as_a_bad_set() {
    let r = duet(&[
        "--color",
        "never",
        "compare",
        "tasks/pick_and_place.task",
        "--set",
        "crate.mass=0.5kg,heavy,-1kg",
        "--set",
        "crate.mass=2kg",
        "--format",
        "json",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let report = json(&r.stdout_bytes, "compare");
    let found = report["diagnostics"].as_array().expect("diagnostics");
    let codes: Vec<&str> = found.iter().filter_map(|d| d["code"].as_str()).collect();
    assert_eq!(
        codes,
        [
            "duet::name::unknown",
            "duet::value::range",
            "duet::set::duplicate"
        ],
        "{report:#}"
    );
    assert_eq!(
        (found[0]["line"].as_i64(), found[0]["column"].as_i64()),
        (Some(1), Some(18))
    );
    assert_eq!(
        (found[1]["line"].as_i64(), found[1]["column"].as_i64()),
        (Some(1), Some(24))
    );
    assert_eq!(found[2]["line"], 2);
    assert_eq!(found[2]["related"][0]["line"], 1);
}

/// `duet run FILE ARGS --out DIR --format json` in `dir`: the exit code,
/// the summary, and trace.csv.
fn run_out(dir: &std::path::Path, file: &str, args: &[&str], out: &str) -> (i32, Value, Vec<u8>) {
    let mut all = vec!["run", file, "--out", out, "--format", "json"];
    all.extend_from_slice(args);
    let r = duet_in(dir, &all, None);
    let summary = json(&r.stdout_bytes, file);
    let trace = std::fs::read(dir.join(out).join("trace.csv")).expect("trace.csv");
    (r.code, summary, trace)
}

#[test]
fn a_set_replaces_the_scripts_value_and_the_last_set_of_a_name_counts() {
    let dir = tempfile::tempdir().expect("temp dir");
    let base = pick_and_place();
    std::fs::write(dir.path().join("plain.task"), &base).expect("write");
    // The `sim` block first: its line is line 2.
    let heavy = format!("sim {{\n  actual links.mass_scale 2\n}}\n{base}");
    std::fs::write(dir.path().join("heavy.task"), &heavy).expect("write");
    let (_, plain, plain_trace) = run_out(dir.path(), "plain.task", &[], "plain");
    let (_, script, script_trace) = run_out(dir.path(), "heavy.task", &[], "heavy");
    assert!(
        script_trace != plain_trace,
        "the script's line changed nothing"
    );
    assert_eq!(plain["plant"], serde_json::json!([]));
    assert_eq!(
        script["plant"],
        serde_json::json!([{
            "setting": "links.mass_scale", "value": 2.0, "believed": 1.0, "unit": "",
            "from": "script", "line": 2, "given": "actual links.mass_scale 2"
        }])
    );
    // `--set links.mass_scale=1` undoes it: it replaces the script's 2,
    // where a factor on a factor would leave 2.
    let undo = ["--set", "links.mass_scale=1"];
    let (code, undone, undone_trace) = run_out(dir.path(), "heavy.task", &undo, "undone");
    assert_eq!(code, 0);
    assert!(
        undone_trace == plain_trace,
        "--set did not undo the script's value"
    );
    assert_eq!(undone["plant"], serde_json::json!([]));
    // Two values of one name: the last one counts. 14.4 N of grip holds
    // 0.5 kg, not 3 kg.
    let light_last = ["--set", "crate.mass=3kg", "--set", "crate.mass=0.5kg"];
    let (code, light, _) = run_out(dir.path(), "plain.task", &light_last, "light");
    assert_eq!(code, 0, "{light:#}");
    assert_eq!(light["plant"], serde_json::json!([]));
    let heavy_last = ["--set", "crate.mass=0.5kg", "--set", "crate.mass=3kg"];
    let (code, heavy, _) = run_out(dir.path(), "plain.task", &heavy_last, "heavier");
    assert_eq!(code, 3, "{heavy:#}");
    assert_eq!(
        heavy["plant"],
        serde_json::json!([{
            "setting": "crate.mass", "value": 3.0, "believed": 0.5, "unit": "kg",
            "from": "--set", "line": null, "given": "--set crate.mass=3kg"
        }])
    );
}

#[test]
fn the_table_and_the_page_say_where_the_plant_differs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = format!(
        "{}\nsim {{\n  actual crate.width 7.9 cm\n}}\n",
        pick_and_place()
    );
    std::fs::write(dir.path().join("t.task"), &text).expect("write");
    let r = duet_in(
        dir.path(),
        &[
            "run",
            "t.task",
            "--set",
            "left.m2=3.3kg",
            "--out",
            "out",
            "--quiet",
        ],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = duet_in(
        dir.path(),
        &["run", "t.task", "--set", "left.m2=3.3kg"],
        None,
    );
    let width = "real plant: crate.width 7.9 cm (the script: 8 cm), from line 24: actual crate.width 7.9 cm";
    let link = "real plant: left.m2 3.3 kg (the script: 3 kg), from --set left.m2=3.3kg";
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert!(
        lines[0].starts_with("run of `t.task` under vss: ok"),
        "{}",
        r.stdout
    );
    assert_eq!(lines[1..3], [width, link], "{}", r.stdout);
    let page = std::fs::read_to_string(dir.path().join("out/report.html")).expect("report.html");
    let header =
        &page[page.find("<header>").expect("header")..page.find("</header>").expect("end")];
    for fact in [width, link] {
        let dd = format!(
            "<dt>real plant</dt><dd>{}</dd>",
            &fact["real plant: ".len()..]
        );
        assert!(header.contains(&dd), "no {dd} in {header}");
    }
}

/// Settings of blocks, written as a script's block writes them (BLOCK,
/// KEY VALUE) and as `--set BLOCK.KEY=VALUE`.
const BAD_BLOCK: &[(&str, &str, &str, &str, &str)] = &[
    (
        "controller vss",
        "vss",
        "surface",
        "40",
        "duet::unit::mismatch",
    ),
    (
        "controller vss",
        "vss",
        "margin",
        "-1",
        "duet::value::range",
    ),
    (
        "controller vss",
        "vss",
        "law",
        "exact",
        "duet::setting::choice",
    ),
    (
        "controller computed_torque",
        "computed_torque",
        "force",
        "sensed",
        "duet::setting::choice",
    ),
    (
        "sensor force",
        "sensor.force",
        "filter",
        "30",
        "duet::unit::mismatch",
    ),
    (
        "sensor force",
        "sensor.force",
        "filter",
        "fast",
        "duet::name::unknown",
    ),
    ("sim", "sim", "step", "0 s", "duet::value::range"),
];

#[test]
fn a_bad_block_setting_gets_the_same_finding_from_the_script_and_from_set() {
    let dir = tempfile::tempdir().expect("temp dir");
    let task = dir.path().join("task.task");
    let task = task.to_string_lossy();
    let base = pick_and_place();
    for &(block, name, key, value, code) in BAD_BLOCK {
        let script = format!("{base}\n{block} {{\n  {key} {value}\n}}\n");
        std::fs::write(&*task, &script).expect("write");
        let check = duet(&["check", &task, "--format", "json"]);
        assert_eq!(check.code, 1, "{block} {key} {value}: {}", check.stdout);
        let by_script = only(&json(&check.stdout_bytes, key), key);
        let set = format!("{name}.{key}={value}");
        let run = duet(&[
            "run",
            "tasks/pick_and_place.task",
            "--set",
            &set,
            "--format",
            "json",
        ]);
        assert_eq!(run.code, 2, "{set}: {}", run.stdout);
        let by_set = only(&json(&run.stdout_bytes, &set), &set);
        assert_eq!(by_script["code"], code, "{set}: {by_script:#}");
        for key in ["code", "severity", "message", "label", "help"] {
            assert_eq!(by_set[key], by_script[key], "{set}: {key}");
        }
        // The label stands under the value, after the `=`.
        let column = |d: &Value| d["column"].as_i64().expect("column");
        assert_eq!(
            column(&by_set),
            (name.len() + key.len() + 3) as i64,
            "{set}"
        );
    }
}

#[test]
fn a_misspelt_block_setting_is_suggested_from_its_block() {
    let r = duet(&[
        "--color",
        "never",
        "run",
        "tasks/pick_and_place.task",
        "--set",
        "vs.surface=40/s",
        "--set",
        "sensor.force.filtr=off",
        "--set",
        "computed_torque.bandwith=16Hz",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    for help in [
        "did you mean `vss`?",
        "did you mean `filter`?",
        "did you mean `bandwidth`?",
    ] {
        assert!(r.stderr.contains(help), "no {help}: {}", r.stderr);
    }
    // A control rate whose period is no whole number of steps, as in a
    // script.
    let r = duet(&[
        "run",
        "tasks/pick_and_place.task",
        "--set",
        "sim.control=333Hz",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("duet::sim::rate"), "{}", r.stderr);
}

#[test]
fn a_block_setting_on_the_command_line_is_the_scripts_block_and_is_recorded_apart() {
    let dir = tempfile::tempdir().expect("temp dir");
    let base = pick_and_place();
    std::fs::write(dir.path().join("plain.task"), &base).expect("write");
    let faster = format!("controller vss {{\n  surface 40 /s\n}}\n{base}");
    std::fs::write(dir.path().join("faster.task"), &faster).expect("write");
    let (_, _, plain) = run_out(dir.path(), "plain.task", &[], "plain");
    let (_, _, block) = run_out(dir.path(), "faster.task", &[], "block");
    let set = ["--set", "vss.surface=40/s"];
    let (code, summary, by_set) = run_out(dir.path(), "plain.task", &set, "set");
    assert_eq!(code, 0, "{summary:#}");
    assert!(block != plain, "the surface changed nothing");
    assert!(by_set == block, "--set and the block differ");
    assert_eq!(summary["plant"], serde_json::json!([]));
    assert_eq!(
        summary["settings"],
        serde_json::json!([{
            "setting": "vss.surface", "value": 40.0, "believed": 20.0, "unit": "Hz",
            "given": "--set vss.surface=40/s"
        }])
    );
    // The script's own value is no change; a word is given as a word.
    let same = [
        "--set",
        "vss.surface=20/s",
        "--set",
        "computed_torque.force=planned",
    ];
    let (_, summary, _) = run_out(dir.path(), "plain.task", &same, "same");
    assert_eq!(
        summary["settings"],
        serde_json::json!([{
            "setting": "computed_torque.force", "value": "planned", "believed": "measured",
            "unit": "", "given": "--set computed_torque.force=planned"
        }])
    );
    let r = duet_in(
        dir.path(),
        &["run", "plain.task", "--set", "vss.surface=40/s"],
        None,
    );
    let line = "setting: vss.surface 40 Hz (the script: 20 Hz), from --set vss.surface=40/s";
    assert_eq!(r.stdout.lines().nth(1), Some(line), "{}", r.stdout);
}

#[test]
fn a_step_of_the_real_plant_is_recorded_with_its_time() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("t.task"), pick_and_place()).expect("write");
    let set = [
        "--set",
        "left.j2.disturbance=0.25Nm@3s",
        "--set",
        "sensor.force.dropout=at 8.5 s",
    ];
    let (_, summary, _) = run_out(dir.path(), "t.task", &set, "out");
    assert_eq!(
        summary["plant"],
        serde_json::json!([
            {
                "setting": "left.j2.disturbance", "value": 0.25, "believed": 0.0,
                "unit": "N·m", "at_s": 3.0, "from": "--set", "line": null,
                "given": "--set left.j2.disturbance=0.25Nm@3s"
            },
            {
                "setting": "sensor.force.dropout", "value": 8.5, "believed": null,
                "unit": "s", "from": "--set", "line": null,
                "given": "--set sensor.force.dropout=at 8.5 s"
            }
        ])
    );
    let r = duet_in(
        dir.path(),
        &["--color", "never", "run", "t.task", "--set", set[1]],
        None,
    );
    let line = "real plant: left.j2.disturbance 0.25 Nm from 3 s on (the script: 0 Nm), from --set left.j2.disturbance=0.25Nm@3s";
    assert_eq!(r.stdout.lines().nth(1), Some(line), "{}", r.stdout);
    // Outside the script's uncertainty set (the default holds no
    // disturbance): a warning under the `--set`, and the run goes on.
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("duet::uncertainty::outside"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("--set:1:1"), "{}", r.stderr);
}

#[test]
fn the_real_force_sensor_is_the_blocks_unless_the_real_plant_says_otherwise() {
    let dir = tempfile::tempdir().expect("temp dir");
    let base = pick_and_place();
    std::fs::write(dir.path().join("plain.task"), &base).expect("write");
    let block = format!("sensor force {{\n  noise 0.5 N\n  rate 250 Hz\n}}\n{base}");
    std::fs::write(dir.path().join("block.task"), &block).expect("write");
    let real = format!(
        "sim {{\n  actual sensor.force.noise 0.5 N\n  actual sensor.force.rate 250 Hz\n}}\n{base}"
    );
    std::fs::write(dir.path().join("real.task"), &real).expect("write");
    let seed = ["--seed", "3"];
    let (_, _, plain) = run_out(dir.path(), "plain.task", &seed, "plain");
    let (_, _, by_block) = run_out(dir.path(), "block.task", &seed, "block");
    let (_, summary, by_actual) = run_out(dir.path(), "real.task", &seed, "actual");
    let sets = [
        "--seed",
        "3",
        "--set",
        "sensor.force.noise=0.5N",
        "--set",
        "sensor.force.rate=250Hz",
    ];
    let (_, _, by_set) = run_out(dir.path(), "plain.task", &sets, "set");
    assert!(by_block != plain, "the sensor block changed nothing");
    assert!(by_actual != plain, "the real sensor changed nothing");
    // The same real sensor, whether `actual` says it or `--set` does. The
    // block's differs: what the script believes of its sensor the planner
    // covers in the interaction bound, what only the real plant has it
    // does not.
    assert!(by_set == by_actual, "`--set` and `actual` differ");
    assert!(
        by_block != by_actual,
        "the believed noise is not in the bound"
    );
    let names: Vec<&str> = summary["plant"]
        .as_array()
        .expect("plant")
        .iter()
        .filter_map(|p| p["setting"].as_str())
        .collect();
    assert_eq!(names, ["sensor.force.noise", "sensor.force.rate"]);
}
