//! The uncertainty set a script declares, as `duet check --format json`
//! gives it: the declared block with each range's name, ends (SI), unit,
//! time and line, or the default set, marked as such.

mod common;

use common::{duet, duet_in};
use serde_json::{Value, json};

fn check_json(dir: &std::path::Path, file: &str) -> Value {
    let r = duet_in(dir, &["check", file, "--format", "json"], None);
    assert_eq!(r.code, 0, "{}", r.stdout);
    serde_json::from_slice(&r.stdout_bytes).expect("JSON")
}

#[test]
fn a_script_without_a_block_has_the_default_set_marked_as_the_default() {
    let report = check_json(common::root(), "tasks/pick_and_place.task");
    assert_eq!(
        report["uncertainty"],
        json!({
            "declared": "default", "line": null,
            "ranges": [{
                "setting": "links.mass", "lo": 0.5, "hi": 1.5, "unit": "",
                "at_s": null, "line": null
            }]
        })
    );
}

#[test]
fn a_declared_block_is_given_range_by_range_in_si_units() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text =
        std::fs::read_to_string(common::root().join("tasks/pick_and_place.task")).expect("read");
    let block = "uncertainty {\n  links.mass 0.4 to 1.6\n  crate.mass 250 g to 3 kg\n  left.j2.disturbance -1 N·m to 1 Nm at 2 s\n  sensor.force.dropout at 2 s to 5000 ms\n}\n";
    std::fs::write(dir.path().join("t.task"), format!("{block}{text}")).expect("write");
    let report = check_json(dir.path(), "t.task");
    assert_eq!(report["warnings"], 0, "{report:#}");
    let u = &report["uncertainty"];
    assert_eq!((&u["declared"], &u["line"]), (&json!("script"), &json!(1)));
    let ranges = u["ranges"].as_array().expect("ranges");
    let row = |i: usize| {
        let r = &ranges[i];
        (
            r["setting"].as_str().unwrap_or("").to_string(),
            r["lo"].as_f64(),
            r["hi"].as_f64(),
            r["unit"].as_str().unwrap_or("?").to_string(),
            r["at_s"].as_f64(),
            r["line"].as_u64(),
        )
    };
    assert_eq!(ranges.len(), 4);
    let s = String::from;
    assert_eq!(
        row(0),
        (s("links.mass"), Some(0.4), Some(1.6), s(""), None, Some(2))
    );
    assert_eq!(
        row(1),
        (
            s("crate.mass"),
            Some(0.25),
            Some(3.0),
            s("kg"),
            None,
            Some(3)
        )
    );
    assert_eq!(
        row(2),
        (
            s("left.j2.disturbance"),
            Some(-1.0),
            Some(1.0),
            s("N·m"),
            Some(2.0),
            Some(4)
        )
    );
    assert_eq!(
        row(3),
        (
            s("sensor.force.dropout"),
            Some(2.0),
            Some(5.0),
            s("s"),
            None,
            Some(5)
        )
    );
}

#[test]
fn a_script_with_errors_has_no_set_in_its_report() {
    let r = duet(&["check", "-", "--format", "json"]);
    assert_eq!(r.code, 1);
    let report: Value = serde_json::from_slice(&r.stdout_bytes).expect("JSON");
    assert!(report.get("uncertainty").is_none(), "{report:#}");
}
