//! `duet schema`: the JSON outputs of real commands validate against the
//! schemas `duet schema` prints (every shipped task's check, plan and run,
//! a failing run, an infeasible plan, a check with errors, a Monte Carlo
//! compare), each carries its `schema_version`, and a field the schema
//! does not name fails validation.

mod common;

use std::path::Path;

use serde_json::Value;

/// The schema `duet schema NAME` prints, compiled.
fn validator(name: &str) -> jsonschema::Validator {
    let out = common::duet(&["schema", name]);
    assert_eq!(out.code, 0, "duet schema {name}: {}", out.stderr);
    let schema: Value = serde_json::from_slice(&out.stdout_bytes)
        .unwrap_or_else(|e| panic!("duet schema {name} is not JSON: {e}"));
    jsonschema::validator_for(&schema)
        .unwrap_or_else(|e| panic!("duet schema {name} is no JSON Schema: {e}"))
}

/// Fails with every error when `json` is not valid against `schema`.
fn assert_valid(schema: &jsonschema::Validator, json: &Value, what: &str) {
    let errors: Vec<String> = schema
        .iter_errors(json)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .take(10)
        .collect();
    assert!(errors.is_empty(), "{what}:\n{}", errors.join("\n"));
    assert!(
        json["schema_version"].as_u64().is_some_and(|v| v >= 1),
        "{what}: schema_version {}",
        json["schema_version"]
    );
}

/// `duet ARGS` in `dir`, its exit code and standard output as JSON.
fn json_of(dir: &Path, args: &[&str]) -> (i32, Value) {
    let out = common::duet_in(dir, args, None);
    let json = serde_json::from_slice(&out.stdout_bytes).unwrap_or_else(|e| {
        panic!(
            "duet {args:?} printed no JSON ({e}): {}{}",
            out.stdout, out.stderr
        )
    });
    (out.code, json)
}

fn tasks() -> Vec<String> {
    let files = common::task_files(&common::root().join("tasks"));
    assert!(files.len() >= 4, "{files:?}");
    files
        .iter()
        .map(|p| p.to_str().expect("utf-8 path").to_string())
        .collect()
}

#[test]
fn every_shipped_task_checks_plans_and_runs_within_the_schemas() {
    let (check, plan, summary) = (validator("check"), validator("plan"), validator("summary"));
    let root = common::root();
    for task in tasks() {
        let (code, json) = json_of(root, &["check", "--format", "json", &task]);
        assert_eq!(code, 0, "{task}");
        assert_valid(&check, &json, &format!("check {task}"));
        assert!(json.get("uncertainty").is_some(), "{task}: {json}");
        let (code, json) = json_of(root, &["plan", "--format", "json", &task]);
        assert_eq!(code, 0, "{task}");
        assert_valid(&plan, &json, &format!("plan {task}"));
        let out = tempfile::tempdir().expect("temporary folder");
        let dir = out.path().to_str().expect("utf-8");
        let (code, json) = json_of(root, &["run", "--format", "json", "--out", dir, &task]);
        assert_eq!(code, 0, "{task}: {json}");
        assert_valid(&summary, &json, &format!("run {task}"));
        let written: Value = serde_json::from_str(
            &std::fs::read_to_string(out.path().join("summary.json")).expect("summary.json"),
        )
        .expect("summary.json is JSON");
        assert_valid(&summary, &written, &format!("summary.json of {task}"));
    }
}

#[test]
fn failures_are_within_the_schemas_too() {
    let golden = common::root().join("tests/golden");
    // A run that fails while running: exit 3, its summary with the events.
    let (code, json) = json_of(
        &golden.join("run/fail"),
        &["run", "--format", "json", "slip_heavy_crate.task"],
    );
    assert_eq!(code, 3, "{json}");
    assert_eq!(json["status"], "failed");
    assert_valid(&validator("summary"), &json, "a failed run");
    // A plan that cannot be done: the whole plan, not feasible.
    let (code, json) = json_of(
        &golden.join("plan/fail"),
        &["plan", "--format", "json", "collision_post.task"],
    );
    assert_eq!(code, 1, "{json}");
    assert_eq!(json["feasible"], false);
    assert_valid(&validator("plan"), &json, "an infeasible plan");
    // A script with errors, from check and from run, which rejects it the
    // same way.
    let check = validator("check");
    for command in ["check", "run"] {
        let (code, json) = json_of(
            &golden.join("check/fail"),
            &[command, "--format", "json", "many_errors_sorted.task"],
        );
        assert_eq!(code, 1, "{json}");
        assert!(json["errors"].as_u64().is_some_and(|n| n > 1), "{json}");
        assert_valid(&check, &json, &format!("{command} of a script with errors"));
    }
}

#[test]
fn a_monte_carlo_comparison_is_within_its_schema() {
    let out = tempfile::tempdir().expect("temporary folder");
    let dir = out.path().to_str().expect("utf-8");
    let (code, json) = json_of(
        common::root(),
        &[
            "compare",
            "tasks/pick_and_place.task",
            "--controller",
            "vss,pd",
            "--samples",
            "2",
            "--seed",
            "1",
            "--format",
            "json",
            "--out",
            dir,
        ],
    );
    assert_eq!(code, 0, "{json}");
    assert!(
        json["summary"].as_array().is_some_and(|s| s.len() == 2),
        "{json}"
    );
    let compare = validator("compare");
    assert_valid(&compare, &json, "compare --samples");
    let written: Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("compare.json")).expect("compare.json"),
    )
    .expect("compare.json is JSON");
    assert_eq!(written, json);
}

#[test]
fn a_field_the_schema_does_not_name_fails() {
    let summary = validator("summary");
    let (_, json) = json_of(
        &common::root().join("tests/golden/run/fail"),
        &["run", "--format", "json", "slip_heavy_crate.task"],
    );
    assert!(summary.is_valid(&json));
    // At the top, in a phase, in an event: each object is closed.
    let mut top = json.clone();
    top["unnamed"] = Value::from(1);
    assert!(!summary.is_valid(&top), "a new top-level field passed");
    let mut phase = json.clone();
    phase["phases"][0]["unnamed"] = Value::from(1);
    assert!(!summary.is_valid(&phase), "a new field of a phase passed");
    let mut event = json.clone();
    event["events"][0]["unnamed"] = Value::from(1);
    assert!(!summary.is_valid(&event), "a new field of an event passed");
    // The version is required, and it is this one.
    let mut unversioned = json.clone();
    unversioned
        .as_object_mut()
        .expect("an object")
        .remove("schema_version");
    assert!(!summary.is_valid(&unversioned), "no schema_version passed");
    let mut later = json;
    later["schema_version"] = Value::from(later["schema_version"].as_u64().unwrap_or(0) + 1);
    assert!(!summary.is_valid(&later), "another schema_version passed");
}
