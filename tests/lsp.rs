//! `duet lsp` through a whole session as an editor drives it, with the
//! exact answers asserted: a script with errors, its fixes, the plan's
//! findings, hovers, definition, references, completion, rename and
//! formatting, then shutdown and exit.

mod common;

use common::lsp::*;
use serde_json::{Value, json};

const V1: &str = "\
# Carry cräte 😀 across the table.
fixture table {
  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)
}

let 高さ = 8 cm
let 𝑥 = 1 s

object cräte {
  size 8 cm x 12 cm
  mass 0.5 kg
  at (0.22 m, -0.70 m)
}

task carry {
  approach both to cräte in 2 s
  grasp cräte with 12 N friction 0.6 in 0.5 s
  lift cräte by 高さ in 1.5 s  # „Höhe“ 😀
  move cräte to (𝑥, 5 kg) in 2 s
  place crate on table in 1.5 s
  release cräte in 0.5 s
  retreat both by 6 cm in 1 s
}
";

#[test]
fn a_whole_session() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("carry.task");
    let uri = format!("file://{}", file.display());
    let mut client = Client::start();
    initialize(&mut client);
    let v3_text = diagnostics_as_edited(&mut client, &uri);
    hovers(&mut client, &uri, &file, &v3_text);
    navigation(&mut client, &uri);
    formatting(&mut client, &uri, &v3_text);
    assert_eq!(client.finish(), 0, "exit after shutdown is a clean end");
}

/// Version 1 with errors, version 2 with one fixed, version 3 clean with
/// the plan's findings; returns the text of version 3.
fn diagnostics_as_edited(client: &mut Client, uri: &str) -> String {
    // A script with three errors and a warning, non-ASCII names among them.
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": V1}}),
    );
    let v1 = client.diagnostics(uri, 1, |_| true);
    assert_eq!(
        summary(&v1),
        vec![
            (
                "duet::unit::mismatch".into(),
                range(18, 17, 19),
                "the x of a point must be a length, but this is a duration\nhelp: write `8 cm`".into(),
                1
            ),
            (
                "duet::unit::mismatch".into(),
                range(18, 21, 25),
                "the y of a point must be a length, but this is a mass\nhelp: write `5 m`".into(),
                1
            ),
            (
                "duet::name::unknown".into(),
                range(19, 8, 13),
                "unknown object `crate`\nhelp: did you mean `cräte`?".into(),
                1
            ),
            (
                "duet::place::floating".into(),
                range(20, 2, 24),
                "`cräte` is 8 cm above `table` and will fall\nhelp: set it down on `table` before letting go".into(),
                2
            ),
        ]
    );
    // The label is the first related place, at the finding's own range.
    assert_eq!(
        v1[2]["relatedInformation"],
        json!([{"location": {"uri": uri, "range": range(19, 8, 13)}, "message": "no object is called `crate`"}])
    );
    assert_eq!(v1[2]["source"], "duet");

    // Fix the point: the unknown name is left, and so the warning.
    let v2_text = V1.replace("(𝑥, 5 kg)", "(0.38 m, -0.62 m)");
    change(client, uri, 2, &v2_text);
    let v2 = client.diagnostics(uri, 2, |_| true);
    let codes: Vec<String> = summary(&v2).into_iter().map(|d| d.0).collect();
    assert_eq!(codes, ["duet::name::unknown", "duet::place::floating"]);
    assert_eq!(v2[0]["range"], range(19, 8, 13));

    // Fix the name and retreat a metre: the script checks clean, and the
    // plan's findings follow on the retreat's line.
    let v3_text = v2_text
        .replace("place crate", "place cräte")
        .replace("retreat both by 6 cm", "retreat both by 1 m");
    change(client, uri, 3, &v3_text);
    let checked = client.diagnostics(uri, 3, |_| true);
    assert!(checked.is_empty(), "{checked:?}");
    let planned = client.diagnostics(uri, 3, |d| !d.is_empty());
    let reach: Vec<(String, Value)> = summary(&planned).into_iter().map(|d| (d.0, d.1)).collect();
    assert_eq!(
        reach,
        vec![
            ("duet::plan::reach".into(), range(21, 2, 28)),
            ("duet::plan::reach".into(), range(21, 2, 28)),
        ]
    );
    assert!(
        planned[0]["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("the left arm cannot reach"))
    );
    assert!(
        planned[1]["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("the right arm cannot reach"))
    );

    v3_text
}

/// Hovers on steps, numbers and names of version 3 (saved as `file` to
/// ask `duet plan` about it).
fn hovers(client: &mut Client, uri: &str, file: &std::path::Path, v3_text: &str) {
    // Hover on a step: its phases as `duet plan` planned them.
    std::fs::write(file, v3_text).expect("write the script");
    let plan = common::duet(&["plan", file.to_str().expect("utf-8"), "--format", "json"]);
    let plan: Value = serde_json::from_str(&plan.stdout).expect("plan JSON");
    let hover = client.result("textDocument/hover", at(uri, 16, 3));
    assert_eq!(hover["contents"]["kind"], "markdown");
    assert_eq!(
        hover["contents"]["value"],
        expected_step_hover(&plan, 17, "grasp", "")
    );
    assert_eq!(hover["range"], range(16, 2, 7));
    let hover = client.result("textDocument/hover", at(uri, 21, 4));
    let infeasible = "not feasible: duet::plan::reach";
    assert_eq!(
        hover["contents"]["value"],
        expected_step_hover(&plan, 22, "retreat", infeasible)
    );

    // Hover on a number, and on a name with its value.
    let hover = client.result("textDocument/hover", at(uri, 16, 20));
    assert_eq!(
        hover["contents"]["value"],
        "**12 N** = 12 N — a force (SI: N)"
    );
    assert_eq!(hover["range"], range(16, 19, 23));
    let hover = client.result("textDocument/hover", at(uri, 21, 18));
    assert_eq!(
        hover["contents"]["value"],
        "**1 m** = 1 m — a length (SI: m)"
    );
    let hover = client.result("textDocument/hover", at(uri, 17, 16));
    assert_eq!(
        hover["contents"]["value"],
        "**value `高さ`** — defined on line 6, column 5\n\n= 8 cm (0.08 m, a length)"
    );

    // Go to the definition of `cräte` from the grasp.
    let definition = client.result("textDocument/definition", at(uri, 16, 10));
    assert_eq!(definition, json!({"uri": uri, "range": range(8, 7, 12)}));
}

/// Definition, references, semantic tokens, completion and rename.
fn navigation(client: &mut Client, uri: &str) {
    // The uses of `cräte`, and the colours of the script.
    let uses = client.result(
        "textDocument/references",
        json!({"textDocument": {"uri": uri}, "position": position(16, 10), "context": {"includeDeclaration": false}}),
    );
    let lines: Vec<u64> = uses
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|l| l["range"]["start"]["line"].as_u64().unwrap_or(0))
        .collect();
    assert_eq!(lines, [15, 16, 17, 18, 19, 20]);
    let tokens = client.result(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let data = tokens["data"].as_array().map_or(0, Vec::len);
    assert!(data > 0 && data.is_multiple_of(5), "{tokens}");

    // Completion: objects after `grasp `, fixtures and objects after
    // `place cräte on `, lengths after `retreat both by 1 `.
    let labels = |result: &Value| -> Vec<String> {
        let items = result.as_array().cloned().unwrap_or_default();
        items
            .iter()
            .map(|i| i["label"].as_str().unwrap_or("").to_string())
            .collect()
    };
    let grasp = client.result("textDocument/completion", at(uri, 16, 8));
    assert_eq!(labels(&grasp), ["cräte"]);
    assert_eq!(grasp[0]["kind"], 7, "an object is a class");
    let place = client.result("textDocument/completion", at(uri, 19, 17));
    assert_eq!(labels(&place), ["table", "cräte"]);
    let units = client.result("textDocument/completion", at(uri, 21, 20));
    assert_eq!(labels(&units), ["m", "cm", "mm"]);

    // Rename `cräte` across the script, naming the version it is for.
    let rename = client.result(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "kiste"}),
    );
    let expected: Vec<Value> = [
        (8, 7, 12),
        (15, 19, 24),
        (16, 8, 13),
        (17, 7, 12),
        (18, 7, 12),
        (19, 8, 13),
        (20, 10, 15),
    ]
    .iter()
    .map(|&(l, s, e)| json!({"range": range(l, s, e), "newText": "kiste"}))
    .collect();
    assert_eq!(
        rename,
        json!({"documentChanges": [{"textDocument": {"uri": uri, "version": 3}, "edits": expected}]})
    );
    let refused = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "task"}),
    );
    assert_eq!(
        refused["error"]["message"],
        "`task` is a keyword of the language"
    );
    let refused = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "table"}),
    );
    assert_eq!(
        refused["error"]["message"],
        "`table` is already the name of a fixture on line 2"
    );
}

/// Formatting of a formatted text, a messy one and one that does not parse.
fn formatting(client: &mut Client, uri: &str, v3_text: &str) {
    // Formatting: nothing to do on a formatted script, one edit of the
    // whole text otherwise, and a refusal while it does not parse.
    let options =
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}});
    assert_eq!(
        client.result("textDocument/formatting", options.clone()),
        json!([])
    );
    let messy = v3_text.replace("  grasp cräte with 12 N", "grasp   cräte   with 12N");
    change(client, uri, 4, &messy);
    let end = messy.lines().count() as u32;
    assert_eq!(
        client.result("textDocument/formatting", options.clone()),
        json!([{"range": {"start": position(0, 0), "end": position(end, 0)}, "newText": v3_text}])
    );
    change(client, uri, 5, &format!("{messy}task {{\n"));
    let refused = client.request("textDocument/formatting", options);
    assert_eq!(
        refused["error"]["message"],
        "the script is not formatted, for it has syntax errors: line 24, column 6: expected a name, found `{`"
    );
}

/// `v` with at most `digits` decimals and no trailing zeros.
fn round(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// The hover of the step on 1-based `line`, made from `duet plan`'s JSON
/// and the built-in arm's torque limits.
fn expected_step_hover(plan: &Value, line: u64, word: &str, infeasible: &str) -> String {
    let robot = duet::robot::Robot::dual_planar();
    let limits = duet::robot::ArmSide::BOTH.map(|s| robot.arm(s).links.map(|l| l.torque_limit));
    let phases: Vec<&Value> = plan["phases"]
        .as_array()
        .expect("phases")
        .iter()
        .filter(|p| p["line"] == line)
        .collect();
    let n = |v: &Value| v.as_f64().expect("a number");
    let mut out = format!(
        "**`{word}`** — plans to {} phase{} of a {} s plan",
        phases.len(),
        if phases.len() == 1 { "" } else { "s" },
        round(n(&plan["duration"]), 3)
    );
    for p in &phases {
        let arms: Vec<&str> = p["arms"]
            .as_array()
            .expect("arms")
            .iter()
            .map(|a| a.as_str().unwrap_or(""))
            .collect();
        let chain = if p["chain"] == "closed" {
            ", closed chain"
        } else {
            ""
        };
        let which = match arms.as_slice() {
            ["left", "right"] => "both arms",
            ["left"] => "left arm",
            ["right"] => "right arm",
            _ => "no arm",
        };
        out += &format!(
            "\n\n`{}` {} s → {} s, {which}{chain}",
            p["name"].as_str().unwrap_or(""),
            round(n(&p["start"]), 3),
            round(n(&p["end"]), 3)
        );
        let mut torques = Vec::new();
        for (side, name) in [(0, "left"), (1, "right")] {
            if !arms.contains(&name) {
                continue;
            }
            let peaks: Vec<f64> = p["peak_torque"][name]
                .as_array()
                .expect("torques")
                .iter()
                .map(n)
                .collect();
            let (j, ratio) = (0..3)
                .map(|j| (j, peaks[j] / limits[side][j]))
                .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
            torques.push(format!(
                "{name} {} N·m at joint {} (margin {} %)",
                round(peaks[j], 2),
                j + 1,
                round(100.0 * (1.0 - ratio), 0)
            ));
        }
        if !torques.is_empty() {
            out += &format!("\n- peak torque: {}", torques.join("; "));
        }
        let (lo, hi) = (n(&p["squeeze"][0]), n(&p["squeeze"][1]));
        out += &if lo == hi {
            format!("\n- squeeze: {} N", round(lo, 2))
        } else {
            format!("\n- squeeze: {} N → {} N", round(lo, 2), round(hi, 2))
        };
        let links = |key: &str, k: usize| {
            format!(
                "{}, {}, {}",
                round(n(&p[key][k]), 1),
                round(n(&p[key][k + 1]), 1),
                round(n(&p[key][k + 2]), 1)
            )
        };
        out += &format!(
            "\n- interaction bound Δ (rad/s²): left {}; right {} (Δu: left {}; right {})",
            links("delta", 0),
            links("delta", 3),
            links("unmeasured_bound", 0),
            links("unmeasured_bound", 3)
        );
    }
    out += if infeasible.is_empty() {
        "\n\nfeasible"
    } else {
        "\n\n"
    };
    out += infeasible;
    out
}
