//! `duet plan --format json` against docs/planning.md: every field the JSON
//! has is in the docs' table and every field of the table is in the JSON,
//! and the coupling input it hands down is the plan's, to the bit.

mod common;

use std::collections::BTreeSet;

use duet::lang::{Context, check};
use duet::robot::{ArmSide, Robot};
use serde_json::Value;

/// The JSON of `duet plan --format json tasks/NAME.task`.
fn plan_json(name: &str) -> Value {
    let path = format!("tasks/{name}.task");
    let run = common::duet(&["plan", "--format", "json", &path]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    serde_json::from_slice(&run.stdout_bytes).expect("plan JSON")
}

/// Every field's path: `a.b`, `a[].b` inside a list of objects, with
/// `left` and `right` read as `ARM`. `diagnostics` is `duet check`'s and
/// documented there.
fn fields(value: &Value, path: &str, out: &mut BTreeSet<String>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                let key = if key == "left" || key == "right" {
                    "ARM"
                } else {
                    key
                };
                let p = if path.is_empty() {
                    key.to_string()
                } else {
                    format!("{path}.{key}")
                };
                out.insert(p.clone());
                if p != "diagnostics" {
                    fields(v, &p, out);
                }
            }
        }
        Value::Array(items) => {
            for item in items.iter().filter(|i| i.is_object()) {
                fields(item, &format!("{path}[]"), out);
            }
        }
        _ => {}
    }
}

/// The fields docs/planning.md's table names (a row may name several).
fn documented() -> BTreeSet<String> {
    let docs = std::fs::read_to_string(common::root().join("docs/planning.md")).expect("docs");
    let begin = docs.find("<!-- plan-json:begin -->").expect("begin marker");
    let end = docs.find("<!-- plan-json:end -->").expect("end marker");
    let mut out = BTreeSet::new();
    for row in docs[begin..end].lines().filter(|l| l.starts_with("| `")) {
        let first = row.split('|').nth(1).expect("a cell");
        for name in first.split(',') {
            let name = name.trim().trim_matches('`');
            assert!(!name.is_empty(), "{row}");
            out.insert(name.to_string());
        }
    }
    out
}

#[test]
fn every_field_of_the_plan_json_is_documented_and_every_documented_field_is_there() {
    let documented = documented();
    for name in ["pick_and_place", "generic_primitives"] {
        let mut present = BTreeSet::new();
        fields(&plan_json(name), "", &mut present);
        let undocumented: Vec<_> = present.difference(&documented).collect();
        let missing: Vec<_> = documented.difference(&present).collect();
        assert!(
            undocumented.is_empty(),
            "{name}: not in docs/planning.md: {undocumented:?}"
        );
        assert!(missing.is_empty(), "{name}: not in the JSON: {missing:?}");
    }
}

#[test]
fn the_json_hands_down_the_plans_coupling_input() {
    let name = "pick_and_place";
    let json = plan_json(name);
    let text =
        std::fs::read_to_string(common::root().join(format!("tasks/{name}.task"))).expect("script");
    let program = check(&text, Context::default())
        .program
        .expect("checks clean");
    let plan = duet::plan::plan(&program, &Robot::dual_planar()).plan;
    let mut nonzero = 0;
    for side in ArmSide::BOTH {
        let coupling = json["samples"][side.name()]["coupling"]
            .as_array()
            .expect("coupling");
        let planned = &plan.samples.arms[side].coupling;
        assert_eq!(coupling.len(), planned.len(), "{side:?}");
        assert_eq!(coupling.len(), plan.samples.time.len(), "{side:?}");
        for (k, (row, want)) in coupling.iter().zip(planned).enumerate() {
            for link in 0..3 {
                let got = row[link].as_f64().expect("a number");
                assert_eq!(got.to_bits(), want[link].to_bits(), "{side:?} sample {k}");
                nonzero += usize::from(got != 0.0);
            }
        }
    }
    assert!(nonzero > 1000, "{nonzero} nonzero coupling values");
}
