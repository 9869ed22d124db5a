//! `duet compare`: the grid's rows, the nominal case equal to `duet run`,
//! shards merged equal to the whole sweep, the same table whatever the
//! number of threads.

mod support;

use support::{SHORT, duet, number_text, path_str};

fn csv(dir: &std::path::Path) -> String {
    std::fs::read_to_string(dir.join("compare.csv")).expect("compare.csv")
}

fn sweep(script: &str, out: &std::path::Path, extra: &[&str]) -> String {
    let mut args = vec![
        "compare",
        script,
        "--controller",
        "vss,pd,computed_torque",
        "--set",
        "crate.mass=0.5kg,1.5kg",
        "--out",
        path_str(out),
    ];
    args.extend_from_slice(extra);
    let (code, stdout, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
    stdout
}

#[test]
fn a_grid_of_three_by_two_gives_six_rows_and_the_nominal_one_is_duet_run() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let script = path_str(&script);
    let all = dir.path().join("all");
    let table = sweep(script, &all, &[]);
    assert!(table.contains("6 cases"), "{table}");
    let text = csv(&all);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 7, "{text}");
    assert_eq!(
        lines[0],
        "controller,crate.mass,seed,status,final_object_error_m,max_tracking_error_rad,rms_force_error_n,chattering_nm_per_s,peak_torque_nm,max_carry_tip_error_m,chattering_net_nm_per_s,reason"
    );
    assert!(all.join("compare.json").is_file() && all.join("compare.svg").is_file());
    let controllers: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(
        controllers,
        [
            "vss",
            "vss",
            "pd",
            "pd",
            "computed_torque",
            "computed_torque"
        ]
    );

    // vss at the script's own mass is `duet run` of the script.
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(row[1], "0.5");
    let (_, json, err) = duet(&["run", script, "--format", "json"]);
    let summary: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|_| panic!("{err}"));
    assert_eq!(row[3], summary["status"].as_str().unwrap());
    let names: Vec<&str> = lines[0].split(',').collect();
    for (i, name) in names.iter().enumerate().take(11).skip(4) {
        // Nothing is carried in this script: unmeasured in both.
        if *name == "max_carry_tip_error_m" {
            assert!(summary[*name].is_null(), "{name}: {}", summary[*name]);
            assert_eq!(row[i], "", "{name}");
            continue;
        }
        assert!(summary[*name].is_number(), "summary.json has no {name}");
        // The number's own text: serde_json's parser may round the last bit.
        let run: f64 = number_text(&json, name).parse().unwrap();
        let compared: f64 = row[i].parse().unwrap();
        assert_eq!(
            compared.to_bits(),
            run.to_bits(),
            "{name}: {compared} against {run}"
        );
    }

    // Two shards merged are the whole sweep; so is one thread.
    let shards = dir.path().join("shards");
    for k in ["1/2", "2/2"] {
        sweep(script, &shards, &["--shard", k]);
    }
    let merged = dir.path().join("merged");
    let (code, _, err) = duet(&[
        "compare",
        "--merge",
        path_str(&shards),
        "--out",
        path_str(&merged),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(csv(&merged), text);
    let one = dir.path().join("one");
    sweep(script, &one, &["--jobs", "1"]);
    assert_eq!(csv(&one), text);
}

/// A script that carries its object: the carry error and the net
/// chattering of each row are `duet run`'s, to the bit.
#[test]
fn the_carry_error_and_the_net_chattering_are_duet_runs() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tasks/pick_and_place.task");
    let (code, json, err) = duet(&[
        "compare",
        script,
        "--controller",
        "vss,computed_torque",
        "--format",
        "json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let compared: serde_json::Value = serde_json::from_str(&json).expect("compare.json");
    let rows = compared["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    for row in rows {
        let controller = row["controller"].as_str().expect("controller");
        let (_, text, err) = duet(&[
            "run",
            script,
            "--controller",
            controller,
            "--format",
            "json",
        ]);
        let run: serde_json::Value =
            serde_json::from_str(&text).unwrap_or_else(|_| panic!("{err}"));
        for name in ["max_carry_tip_error_m", "chattering_net_nm_per_s"] {
            let want = run[name]
                .as_f64()
                .unwrap_or_else(|| panic!("{name}: {run}"));
            let got = row[name]
                .as_f64()
                .unwrap_or_else(|| panic!("{name}: {row}"));
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "{controller} {name}: {got} against {want}"
            );
        }
    }
}

#[test]
fn a_missing_shard_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let shards = dir.path().join("shards");
    sweep(path_str(&script), &shards, &["--shard", "1/3"]);
    let (code, _, err) = duet(&["compare", "--merge", path_str(&shards)]);
    assert_eq!(code, 2);
    assert!(err.contains("2 of 6 cases"), "{err}");
    assert!(err.contains("missing cases 2, 3, 5, 6"), "{err}");
    assert!(err.contains("shard-1-of-3.jsonl"), "{err}");
}

/// SHORT in `dir`, and the two shards of its 6-case sweep in `dir/shards`.
fn two_shards(dir: &std::path::Path, extra: &[&str]) -> (String, std::path::PathBuf) {
    let script = dir.join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let shards = dir.join("shards");
    for k in ["1/2", "2/2"] {
        let mut args = vec!["--shard", k, "--quiet"];
        args.extend_from_slice(extra);
        sweep(path_str(&script), &shards, &args);
    }
    (path_str(&script).to_string(), shards)
}

fn merge(args: &[&str]) -> (i32, String) {
    let mut all = vec!["compare"];
    all.extend_from_slice(args);
    let (code, _, err) = duet(&all);
    (code, err)
}

#[test]
fn shards_of_different_grids_are_not_merged() {
    let dir = tempfile::tempdir().unwrap();
    let (script, shards) = two_shards(dir.path(), &[]);
    // The second slice of another grid: the same names, the same size.
    let other = dir.path().join("other");
    let (code, _, err) = duet(&[
        "compare",
        &script,
        "--controller",
        "vss,pd,computed_torque",
        "--set",
        "crate.mass=0.5kg,2kg",
        "--shard",
        "2/2",
        "--out",
        path_str(&other),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let first = shards.join("shard-1-of-2.jsonl");
    let second = other.join("shard-2-of-2.jsonl");
    let (code, err) = merge(&["--merge", path_str(&first), path_str(&second)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("different grids"), "{err}");
    assert!(
        err.contains("shard-1-of-2.jsonl") && err.contains("other"),
        "{err}"
    );
    assert!(err.contains("crate.mass=0.5kg,2kg"), "{err}");

    // Nor shards of the same grid cut into a different number of slices.
    let thirds = dir.path().join("thirds");
    sweep(&script, &thirds, &["--shard", "2/3", "--quiet"]);
    let (code, err) = merge(&[
        "--merge",
        path_str(&first),
        path_str(&thirds.join("shard-2-of-3.jsonl")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("the number of slices (2 against 3)"), "{err}");
}

#[test]
fn shards_read_with_another_robot_file_are_not_merged() {
    let dir = tempfile::tempdir().unwrap();
    let robot = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/dual_planar.toml"
    ))
    .unwrap();
    std::fs::write(dir.path().join("arm.toml"), &robot).unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, format!("robot \"arm.toml\"\n{SHORT}")).unwrap();
    let shards = dir.path().join("shards");
    sweep(path_str(&script), &shards, &["--shard", "1/2", "--quiet"]);
    // The same script, its robot file changed between the slices.
    let changed = robot.replace("surface_friction = 0.4", "surface_friction = 0.5");
    assert_ne!(changed, robot);
    std::fs::write(dir.path().join("arm.toml"), changed).unwrap();
    sweep(path_str(&script), &shards, &["--shard", "2/2", "--quiet"]);
    let (code, err) = merge(&["--merge", path_str(&shards)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("different grids: they differ in the robot file"),
        "{err}"
    );
    assert!(
        err.contains("shard-1-of-2.jsonl") && err.contains("shard-2-of-2.jsonl"),
        "{err}"
    );
}

#[test]
fn a_shard_given_twice_with_different_rows_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, shards) = two_shards(dir.path(), &[]);
    let first = std::fs::read_to_string(shards.join("shard-1-of-2.jsonl")).unwrap();
    let again = dir.path().join("again.jsonl");
    // The same shard twice is the same rows: it merges.
    std::fs::write(&again, &first).unwrap();
    let (code, err) = merge(&["--merge", path_str(&shards), path_str(&again)]);
    assert_eq!(code, 0, "{err}");
    // A row changed is another run's.
    let changed = first.replacen("\"seed\":0", "\"seed\":7", 1);
    assert_ne!(changed, first);
    std::fs::write(&again, changed).unwrap();
    let (code, err) = merge(&["--merge", path_str(&shards), path_str(&again)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("case 1 is at"), "{err}");
    assert!(err.contains("different rows"), "{err}");
    assert!(err.contains("again.jsonl` line 1"), "{err}");
}

#[test]
fn a_case_outside_the_grid_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, shards) = two_shards(dir.path(), &[]);
    let path = shards.join("shard-2-of-2.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    // The last row (case 6) numbered 9.
    let changed = text.replace("\"case\":5,", "\"case\":8,");
    assert_ne!(changed, text);
    std::fs::write(&path, changed).unwrap();
    let (code, err) = merge(&["--merge", path_str(&shards)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("case 9 is outside the grid of 6 cases"),
        "{err}"
    );
    assert!(err.contains("shard-2-of-2.jsonl` line 3"), "{err}");
}

#[test]
fn a_script_that_is_not_the_grids_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (script, shards) = two_shards(dir.path(), &[]);
    let out = dir.path().join("out");
    let (code, err) = merge(&[
        &script,
        "--merge",
        path_str(&shards),
        "--out",
        path_str(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("compare.csv").is_file());
    // One character more is another script.
    let other = dir.path().join("other.task");
    std::fs::write(&other, format!("{SHORT}\n")).unwrap();
    let out = dir.path().join("out2");
    let (code, err) = merge(&[
        path_str(&other),
        "--merge",
        path_str(&shards),
        "--out",
        path_str(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("is not the script of the shards' grid"),
        "{err}"
    );
    assert!(
        err.contains("other.task") && err.contains("shard-1-of-2.jsonl"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn an_empty_folder_holds_no_shards() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = merge(&["--merge", path_str(dir.path())]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("holds no shards"), "{err}");
}

#[test]
fn a_grid_too_large_is_refused_up_front_with_its_size() {
    let (code, _, err) = duet(&[
        "compare",
        "tasks/pick_and_place.task",
        "--controller",
        "vss,pd",
        "--seeds",
        "18446744073709551615",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("2 controllers × 18446744073709551615 seeds"),
        "{err}"
    );
    assert!(err.contains("more than duet can number"), "{err}");
    let (code, _, err) = duet(&[
        "compare",
        "tasks/pick_and_place.task",
        "--set",
        "crate.mass=1kg,2kg,3kg",
        "--seeds",
        "400000",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("= 1200000 cases"), "{err}");
}

#[test]
fn jobs_are_capped_and_zero_is_every_core() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let many = (4 * cores + 1).to_string();
    let (code, _, err) = duet(&["compare", "tasks/pick_and_place.task", "--jobs", &many]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than 4 threads per core"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let zero = dir.path().join("zero");
    sweep(path_str(&script), &zero, &["--jobs", "0", "--quiet"]);
    let one = dir.path().join("one");
    sweep(path_str(&script), &one, &["--jobs", "1", "--quiet"]);
    assert_eq!(csv(&zero), csv(&one));
}

#[test]
fn root_lets_a_script_read_a_robot_file_beside_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(&robots).unwrap();
    let robot = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/dual_planar.toml"
    ));
    std::fs::write(robots.join("arm.toml"), robot.unwrap()).unwrap();
    let tasks = dir.path().join("tasks");
    std::fs::create_dir_all(&tasks).unwrap();
    let script = tasks.join("short.task");
    std::fs::write(&script, format!("robot \"../robots/arm.toml\"\n{SHORT}")).unwrap();
    let (code, _, err) = duet(&["compare", path_str(&script), "--quiet"]);
    assert_eq!(code, 1, "outside the script's folder: {err}");
    assert!(err.contains("--root"), "{err}");
    let (code, out, err) = duet(&[
        "compare",
        path_str(&script),
        "--root",
        path_str(dir.path()),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("vss"), "{out}");
}

#[test]
fn seeds_without_sensor_noise_are_warned_of() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let script = path_str(&script);
    let run = |extra: &[&str]| {
        let mut args = vec!["compare", script, "--seeds", "2", "--quiet"];
        args.extend_from_slice(extra);
        let (code, _, err) = duet(&args);
        assert_eq!(code, 0, "{err}");
        err
    };
    let err = run(&[]);
    assert!(err.contains("identical"), "{err}");
    let err = run(&["--set", "sensor.force.noise=0N,0.5N"]);
    assert!(!err.contains("identical"), "{err}");
    let err = run(&["--set", "sensor.force.noise=0N"]);
    assert!(err.contains("identical"), "{err}");
    // Noise the script's sensor block believes in is the real sensor's too.
    let noisy = dir.path().join("noisy.task");
    std::fs::write(
        &noisy,
        format!("{SHORT}sensor force {{\n  noise 0.3 N\n}}\n"),
    )
    .unwrap();
    let (code, _, err) = duet(&["compare", path_str(&noisy), "--seeds", "2", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("identical"), "{err}");
}

#[test]
fn a_bad_value_is_a_usage_error() {
    let (code, _, err) = duet(&[
        "compare",
        "tasks/pick_and_place.task",
        "--set",
        "crate.mass=0.5kg,heavy",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("crate.mass"), "{err}");
}

#[test]
fn a_block_setting_is_swept_each_value_with_its_own_plan_as_duet_run_plans_it() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let script = path_str(&script);
    let out = dir.path().join("out");
    let (code, _, err) = duet(&[
        "compare",
        script,
        "--controller",
        "vss",
        "--set",
        "vss.surface=20/s,40/s",
        "--set",
        "vss.law=equivalent,literal",
        "--out",
        path_str(&out),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = csv(&out);
    let lines: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(lines.len(), 5, "{text}");
    assert_eq!(lines[0][1..3], ["vss.surface", "vss.law"]);
    // A word is written as the word; a number in SI units.
    let cells: Vec<(&str, &str)> = lines[1..].iter().map(|l| (l[1], l[2])).collect();
    assert_eq!(
        cells,
        [
            ("20", "equivalent"),
            ("20", "literal"),
            ("40", "equivalent"),
            ("40", "literal")
        ]
    );
    // Each case is `duet run` with the same `--set`: the surface enters the
    // plan (the switching gains), so each value has its own.
    let names = lines[0].clone();
    for (row, sets) in lines[1..].iter().zip([
        ["vss.surface=20/s", "vss.law=equivalent"],
        ["vss.surface=20/s", "vss.law=literal"],
        ["vss.surface=40/s", "vss.law=equivalent"],
        ["vss.surface=40/s", "vss.law=literal"],
    ]) {
        let (_, json, err) = duet(&[
            "run", script, "--set", sets[0], "--set", sets[1], "--format", "json",
        ]);
        assert!(json.starts_with('{'), "{err}");
        for (i, name) in names.iter().enumerate().take(10).skip(5) {
            // A figure the run never measured is null there and empty here.
            let text = number_text(&json, name);
            if text == "null" {
                assert_eq!(row[i], "", "{sets:?} {name}");
                continue;
            }
            let run: f64 = text.parse().unwrap();
            let compared: f64 = row[i].parse().unwrap();
            assert_eq!(compared.to_bits(), run.to_bits(), "{sets:?} {name}");
        }
    }
    assert_ne!(
        lines[1][5..10],
        lines[3][5..10],
        "the surface changed nothing"
    );
}
