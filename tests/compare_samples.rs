//! `duet compare --samples N --seed S`: plants drawn from the script's
//! `uncertainty` block, one row per (controller, sample) with the drawn
//! values as columns, each row `duet run` of its plant to the last bit, the
//! same table whatever the threads and the slices, and each controller's
//! summary computed again here from the rows.

mod support;

use std::path::Path;

use support::{duet, number_text, path_str};

/// A short script that declares what it does not know of the plant.
const UNCERTAIN: &str = "\
# Two arms reach for a box of uncertain mass and take it.
fixture table {
  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)
}
object crate {
  size 8 cm x 12 cm
  mass 0.5 kg
  at (0.22 m, -0.70 m)
}
uncertainty {
  links.mass 0.8 to 1.2
  crate.mass 0.25 kg to 1 kg
}
task reach {
  approach both to crate in 1 s
  grasp crate with 12 N friction 0.6 in 0.5 s
}
";

/// The robot file's link masses, left 1–3 then right 1–3.
const FILE_MASSES: [f64; 6] = [4.0, 3.0, 1.0, 3.6, 3.2, 0.8];

const DRAWN: [&str; 7] = [
    "left.m1",
    "left.m2",
    "left.m3",
    "right.m1",
    "right.m2",
    "right.m3",
    "crate.mass",
];

/// The figures this script measures (it carries nothing, so
/// `max_carry_tip_error_m`, between peak torque and net chattering, is
/// absent).
const FIGURES: [&str; 6] = [
    "final_object_error_m",
    "max_tracking_error_rad",
    "rms_force_error_n",
    "chattering_nm_per_s",
    "peak_torque_nm",
    "chattering_net_nm_per_s",
];

fn script(dir: &Path) -> String {
    let path = dir.join("uncertain.task");
    std::fs::write(&path, UNCERTAIN).unwrap();
    path_str(&path).to_string()
}

/// The 8 cases of vss and pd on 4 plants drawn with `--seed 3` (or the
/// `--seed` of `extra`).
fn sampled(script: &str, out: &Path, extra: &[&str]) {
    let seed = if extra.contains(&"--seed") {
        &[][..]
    } else {
        &["--seed", "3"][..]
    };
    let mut args = vec![
        "compare",
        script,
        "--controller",
        "vss,pd",
        "--samples",
        "4",
        "--out",
        path_str(out),
        "--quiet",
    ];
    args.extend_from_slice(seed);
    args.extend_from_slice(extra);
    let (code, _, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The CSV as (header, rows of cells).
fn cells(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = csv
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect());
    let head = lines.next().expect("a header");
    (head, lines.collect())
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&read(path)).expect("JSON")
}

#[test]
fn each_sample_is_a_plant_of_the_set_and_its_row_is_duet_run_of_it() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    let out = dir.path().join("out");
    sampled(&script, &out, &[]);
    let (head, rows) = cells(&read(&out.join("compare.csv")));
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {head:?}"))
    };
    assert_eq!(head[1], "sample");
    assert_eq!(head[2..9], DRAWN);
    assert_eq!(rows.len(), 8, "{rows:?}");
    let controllers: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        controllers,
        ["vss", "vss", "vss", "vss", "pd", "pd", "pd", "pd"]
    );
    let drawn = |r: &Vec<String>| -> Vec<f64> {
        DRAWN.iter().map(|n| r[col(n)].parse().unwrap()).collect()
    };
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[col("sample")], (k % 4).to_string());
        let values = drawn(r);
        for (i, &m) in FILE_MASSES.iter().enumerate() {
            let f = values[i] / m;
            assert!((0.8..=1.2).contains(&f), "{}: {f}", DRAWN[i]);
        }
        assert!(
            (0.25..=1.0).contains(&values[6]),
            "crate.mass {}",
            values[6]
        );
        // Both controllers meet the same plants.
        assert_eq!(values, drawn(&rows[k % 4]));
    }
    let plants: Vec<Vec<f64>> = rows[..4].iter().map(drawn).collect();
    for i in 0..4 {
        for j in 0..i {
            assert_ne!(plants[i], plants[j], "samples {i} and {j} are one plant");
        }
    }
    // Each row is `duet run` of its plant, given as `--set`, to the last bit.
    for r in &rows {
        let sets: Vec<String> = DRAWN
            .iter()
            .map(|n| format!("{n}={}kg", r[col(n)]))
            .collect();
        let mut args = vec![
            "run",
            script.as_str(),
            "--controller",
            r[0].as_str(),
            "--format",
            "json",
        ];
        for s in &sets {
            args.extend(["--set", s.as_str()]);
        }
        let (_, text, err) = duet(&args);
        assert!(text.starts_with('{'), "{err}");
        let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(r[col("status")], summary["status"].as_str().unwrap());
        for f in FIGURES {
            let run: f64 = number_text(&text, f).parse().unwrap();
            let compared: f64 = r[col(f)].parse().unwrap();
            assert_eq!(compared.to_bits(), run.to_bits(), "{sets:?} {f}");
        }
    }
    // The plants change the runs.
    assert_ne!(rows[0][col(FIGURES[1])], rows[1][col(FIGURES[1])]);
}

#[test]
fn the_draws_are_the_same_whatever_the_threads_and_the_slices() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    let all = dir.path().join("all");
    sampled(&script, &all, &[]);
    let one = dir.path().join("one");
    sampled(&script, &one, &["--jobs", "1"]);
    let shards = dir.path().join("shards");
    for k in ["1/3", "2/3", "3/3"] {
        sampled(&script, &shards, &["--shard", k]);
    }
    let merged = dir.path().join("merged");
    let (code, _, err) = duet(&[
        "compare",
        &script,
        "--merge",
        path_str(&shards),
        "--out",
        path_str(&merged),
    ]);
    assert_eq!(code, 0, "{err}");
    for file in ["compare.csv", "compare.json"] {
        let whole = read(&all.join(file));
        assert_eq!(read(&one.join(file)), whole, "{file} on one thread");
        assert_eq!(read(&merged.join(file)), whole, "{file} merged");
    }
    // Another seed is other plants; shards of another seed are another grid.
    let other = dir.path().join("other");
    sampled(&script, &other, &["--seed", "4"]);
    let (_, a) = cells(&read(&all.join("compare.csv")));
    let (_, b) = cells(&read(&other.join("compare.csv")));
    assert_ne!(a[0][2..9], b[0][2..9]);
    let theirs = dir.path().join("theirs");
    sampled(&script, &theirs, &["--seed", "4", "--shard", "3/3"]);
    let (code, _, err) = duet(&[
        "compare",
        "--merge",
        path_str(&shards.join("shard-1-of-3.jsonl")),
        path_str(&shards.join("shard-2-of-3.jsonl")),
        path_str(&theirs.join("shard-3-of-3.jsonl")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--samples 4 --seed 3 against --samples 4 --seed 4"),
        "{err}"
    );
}

/// The median as the summary defines it (the mean of the middle two of an
/// even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

#[test]
fn each_controller_is_summed_up_in_compare_json_and_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    let out = dir.path().join("out");
    sampled(&script, &out, &[]);
    let c = json(&out.join("compare.json"));
    assert_eq!(c["drawn"].as_array().unwrap().len(), 7);
    let rows = c["rows"].as_array().unwrap();
    let summary = c["summary"].as_array().expect("a summary");
    assert_eq!(summary.len(), 2);
    for s in summary {
        let controller = s["controller"].as_str().unwrap();
        let mine: Vec<&serde_json::Value> = rows
            .iter()
            .filter(|r| r["controller"] == controller)
            .collect();
        assert_eq!(mine.len(), 4);
        let ok = mine.iter().filter(|r| r["status"] == "ok").count();
        assert_eq!(s["ok"], ok);
        assert_eq!(s["success_rate"].as_f64().unwrap(), ok as f64 / 4.0);
        let figures = s["figures"].as_array().unwrap();
        for f in &FIGURES {
            let figure = figures
                .iter()
                .find(|x| x["figure"] == *f)
                .unwrap_or_else(|| panic!("no {f} in the summary"));
            let values: Vec<f64> = mine.iter().filter_map(|r| r[*f].as_f64()).collect();
            assert_eq!(values.len(), 4, "{controller} {f}");
            let worst = values.iter().copied().fold(f64::NEG_INFINITY, |a, b| {
                assert!(b.is_finite(), "{controller} {f}: {b}");
                a.max(b)
            });
            assert_eq!(figure["worst"].as_f64().unwrap(), worst, "{controller} {f}");
            assert_eq!(
                figure["median"].as_f64().unwrap(),
                median(values),
                "{controller} {f}"
            );
        }
        // Every case is ok: the worst is the largest final object error.
        assert_eq!(ok, 4, "{controller}");
        let worst = mine
            .iter()
            .max_by(|a, b| {
                let e = |r: &serde_json::Value| r["final_object_error_m"].as_f64().unwrap();
                e(a).total_cmp(&e(b))
            })
            .unwrap();
        assert_eq!(s["worst"]["case"], worst["case"], "{controller}");
        assert_eq!(s["worst"]["drawn"], worst["drawn"], "{controller}");
    }
    let (code, table, err) = duet(&[
        "compare",
        &script,
        "--controller",
        "vss,pd",
        "--samples",
        "4",
        "--seed",
        "3",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(table.contains("vss: 4 of 4 ok (100.0 %)"), "{table}");
    assert!(table.contains("pd: 4 of 4 ok (100.0 %)"), "{table}");
    assert!(table.contains("  worst case "), "{table}");
}

#[test]
fn a_set_of_a_drawn_setting_and_a_seed_without_samples_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    for set in [
        "crate.mass=0.5kg,1kg",
        "left.m2=3kg",
        "links.mass_scale=1.1",
    ] {
        let (code, _, err) = duet(&["compare", &script, "--samples", "2", "--set", set]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(
            err.contains("draws from the script's uncertainty set"),
            "{err}"
        );
    }
    let (code, _, err) = duet(&["compare", &script, "--seed", "2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--samples"), "{err}");
    let (code, _, err) = duet(&["compare", &script, "--samples", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("at least 1"), "{err}");
}

#[test]
fn a_controller_setting_is_swept_over_the_same_plants() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    let out = dir.path().join("out");
    let (code, _, err) = duet(&[
        "compare",
        &script,
        "--controller",
        "computed_torque",
        "--set",
        "computed_torque.bandwidth=8Hz,40Hz",
        "--samples",
        "2",
        "--out",
        path_str(&out),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let (head, rows) = cells(&read(&out.join("compare.csv")));
    assert_eq!(
        head[1..4],
        ["computed_torque.bandwidth", "sample", "left.m1"]
    );
    let keys: Vec<(&str, &str)> = rows
        .iter()
        .map(|r| (r[1].as_str(), r[2].as_str()))
        .collect();
    assert_eq!(keys, [("8", "0"), ("8", "1"), ("40", "0"), ("40", "1")]);
    // Each plant meets both gains, and the gains change the runs.
    assert_eq!(rows[0][3..10], rows[2][3..10]);
    assert_eq!(rows[1][3..10], rows[3][3..10]);
    let tracking = head
        .iter()
        .position(|h| h == "max_tracking_error_rad")
        .unwrap();
    assert_ne!(rows[0][tracking], rows[2][tracking]);
}

#[test]
fn seeds_over_drawn_sensor_noise_are_not_warned_of() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("noisy.task");
    let text = UNCERTAIN.replace(
        "  crate.mass 0.25 kg to 1 kg\n",
        "  crate.mass 0.25 kg to 1 kg\n  sensor.force.noise 0 N to 0.5 N\n",
    );
    assert_ne!(text, UNCERTAIN);
    std::fs::write(&path, text).unwrap();
    let script = path_str(&path);
    let (code, _, err) = duet(&[
        "compare",
        script,
        "--samples",
        "2",
        "--seeds",
        "2",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("identical"), "{err}");
    // Without the samples the script's sensors have none.
    let (code, _, err) = duet(&["compare", script, "--seeds", "2", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("identical"), "{err}");
}

#[test]
fn the_chart_names_each_drawn_setting_with_its_unit_and_counts_the_failed_cases() {
    let dir = tempfile::tempdir().unwrap();
    let script = script(dir.path());
    let out = dir.path().join("out");
    sampled(&script, &out, &[]);
    let svg = read(&out.join("compare.svg"));
    let texts: Vec<&str> = svg
        .split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim())
        })
        .collect();
    for name in DRAWN {
        let axis = format!("{name} (kg)");
        assert!(texts.contains(&axis.as_str()), "no axis {axis}: {texts:?}");
    }
    let (head, rows) = cells(&read(&out.join("compare.csv")));
    let status = head.iter().position(|h| h == "status").expect("a status");
    let failed = rows.iter().filter(|r| r[status] != "ok").count();
    let title = format!("{} cases, {failed} failed", rows.len());
    assert!(
        texts[0].contains(&title),
        "{:?} is not of {title}",
        texts[0]
    );
}
