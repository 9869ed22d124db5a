//! `duet compare`: the grid's rows, the nominal case equal to `duet run`,
//! shards merged equal to the whole sweep, the same table whatever the
//! number of threads.

mod support;

use support::{SHORT, duet, path_str};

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

/// The text of the top-level number `name` in pretty-printed JSON.
fn number_text<'a>(json: &'a str, name: &str) -> &'a str {
    let key = format!("\n  \"{name}\": ");
    let start = json.find(&key).unwrap_or_else(|| panic!("no {name}")) + key.len();
    let rest = &json[start..];
    rest[..rest.find([',', '\n']).unwrap_or(rest.len())].trim()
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
        "controller,crate.mass,seed,status,final_object_error_m,max_tracking_error_rad,rms_force_error_n,chattering_nm_per_s,peak_torque_nm,reason"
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
    for (i, name) in names.iter().enumerate().take(9).skip(4) {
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

#[test]
fn a_missing_shard_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).unwrap();
    let shards = dir.path().join("shards");
    sweep(path_str(&script), &shards, &["--shard", "1/3"]);
    let (code, _, err) = duet(&["compare", "--merge", path_str(&shards)]);
    assert_eq!(code, 1);
    assert!(err.contains("2 of 6 cases"), "{err}");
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
