//! report.html and plan.html as files: valid HTML (parsed with a real
//! parser), every plot embedded and written beside it, under the size
//! limit for every shipped task, and a failed run's failing line marked.

mod support;

use scraper::{Html, Selector};
use support::{duet, path_str, tasks};

/// The size limit of a report.
const LIMIT: u64 = 2 * 1024 * 1024;

const RUN_PLOTS: [&str; 6] = [
    "joints",
    "sigma",
    "torques",
    "squeeze",
    "pose_error",
    "workspace",
];

fn select(doc: &Html, css: &str) -> usize {
    doc.select(&Selector::parse(css).expect("selector")).count()
}

fn parse(path: &std::path::Path) -> Html {
    let text = std::fs::read_to_string(path).expect("page");
    let doc = Html::parse_document(&text);
    assert!(doc.errors.len() < 5, "{}: {:?}", path.display(), doc.errors);
    doc
}

#[test]
fn every_shipped_task_has_a_whole_report_under_the_limit() {
    let dir = tempfile::tempdir().expect("tmp");
    for task in tasks() {
        let name = task.file_stem().unwrap().to_str().unwrap().to_string();
        let out = dir.path().join(&name);
        let (code, _, err) = duet(&["run", path_str(&task), "--out", path_str(&out), "--quiet"]);
        assert!(code == 0 || code == 3, "{name}: exit {code}: {err}");
        let report = out.join("report.html");
        let size = std::fs::metadata(&report).expect("report.html").len();
        println!("{name}: report.html {size} bytes");
        assert!(size < LIMIT, "{name}: report.html is {size} bytes");
        let doc = parse(&report);
        for plot in RUN_PLOTS {
            assert_eq!(
                select(&doc, &format!("figure#fig-{plot} > svg")),
                1,
                "{name}: {plot}"
            );
            let svg = std::fs::read_to_string(out.join(format!("{plot}.svg"))).expect("svg file");
            assert!(svg.contains("<svg"), "{name}: {plot}.svg");
        }
        assert_eq!(select(&doc, "canvas#replay-canvas"), 1);
        // The replay's data is JSON, with a frame per drawn instant.
        let data = doc
            .select(&Selector::parse("script#replay-data").unwrap())
            .next()
            .expect("replay data")
            .text()
            .collect::<String>();
        let data: serde_json::Value = serde_json::from_str(&data).expect("replay JSON");
        let frames = data["frames"].as_array().expect("frames").len();
        assert!(frames > 1 && frames <= 601, "{name}: {frames} frames");
        // Nothing is fetched: no external scripts, styles, images or fonts.
        assert_eq!(
            select(&doc, "script[src], link, img, iframe, object"),
            0,
            "{name}"
        );
        // Every phase links to its line, and the line exists.
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        for p in summary["phases"].as_array().unwrap() {
            let line = p["line"].as_u64().unwrap();
            assert!(select(&doc, &format!("a[href='#L{line}']")) >= 1);
            assert_eq!(
                select(&doc, &format!("div#L{line}")),
                1,
                "{name}: line {line}"
            );
        }
        // A failed run marks its failing line and shows the diagnostic.
        for e in summary["events"].as_array().unwrap() {
            if e["severity"] == "error" {
                let line = e["line"].as_u64().unwrap();
                assert_eq!(
                    select(&doc, &format!("div#L{line}.fail")),
                    1,
                    "{name}: line {line}"
                );
                assert!(select(&doc, ".diag.error") >= 1);
            }
        }
        if summary["status"] == "failed" {
            assert_eq!(select(&doc, ".status.failed"), 1);
        }
    }
}

#[test]
fn a_dry_run_writes_its_page_and_plots() {
    let dir = tempfile::tempdir().expect("tmp");
    let (code, _, err) = duet(&[
        "plan",
        "tasks/pin_in_hole.task",
        "--out",
        path_str(dir.path()),
    ]);
    assert_eq!(code, 0, "{err}");
    let doc = parse(&dir.path().join("plan.html"));
    for plot in ["workspace", "plan_joints", "plan_torques", "plan_squeeze"] {
        assert_eq!(
            select(&doc, &format!("figure#fig-{plot} > svg")),
            1,
            "{plot}"
        );
        assert!(dir.path().join(format!("{plot}.svg")).is_file());
    }
    assert_eq!(select(&doc, "canvas#replay-canvas"), 1);
}
