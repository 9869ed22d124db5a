//! report.html and plan.html as files: valid HTML (parsed with a real
//! parser), every plot embedded and written beside it, under the size
//! limit for every shipped task, and a failed run's failing line marked.

mod support;

use scraper::{Html, Selector};
use support::{duet, path_str, tasks};

/// The size limit of a report.
const LIMIT: u64 = 3 * 1024 * 1024;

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

/// The page's plot data: one entry per time figure, each with its panels.
fn chart_data(doc: &Html) -> Vec<serde_json::Value> {
    let text = doc
        .select(&Selector::parse("script#chart-data").unwrap())
        .next()
        .expect("chart data")
        .text()
        .collect::<String>();
    let data: serde_json::Value = serde_json::from_str(&text).expect("chart JSON");
    data["charts"].as_array().expect("charts").clone()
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
        let charts = chart_data(&doc);
        for plot in RUN_PLOTS {
            // The time plots are drawn by the page's script from the JSON,
            // the workspace is inline SVG.
            if plot == "workspace" {
                assert_eq!(select(&doc, "figure#fig-workspace > svg"), 1, "{name}");
            } else {
                let host = format!("figure#fig-{plot} > div#chart-{plot}.chart");
                assert_eq!(select(&doc, &host), 1, "{name}: {plot}");
                assert!(charts.iter().any(|c| c["id"] == plot), "{name}: {plot}");
            }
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
        // Nothing is fetched: no external scripts, styles, images or fonts,
        // and no address to fetch anywhere in the page.
        assert_eq!(
            select(&doc, "script[src], link, img, iframe, object"),
            0,
            "{name}"
        );
        // (The SVG namespace is a name, never fetched.)
        let text = std::fs::read_to_string(&report)
            .unwrap()
            .replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
        for scheme in ["http:", "https:", "//cdn", "url("] {
            assert!(!text.contains(scheme), "{name}: the page names {scheme}");
        }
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
    assert_eq!(select(&doc, "figure#fig-workspace > svg"), 1);
    let charts = chart_data(&doc);
    for plot in ["workspace", "plan_joints", "plan_torques", "plan_squeeze"] {
        if plot != "workspace" {
            assert_eq!(
                select(&doc, &format!("figure#fig-{plot} > div#chart-{plot}")),
                1,
                "{plot}"
            );
            assert!(charts.iter().any(|c| c["id"] == plot), "{plot}");
        }
        assert!(dir.path().join(format!("{plot}.svg")).is_file());
    }
    assert_eq!(select(&doc, "canvas#replay-canvas"), 1);
}

/// The boundary layer the sigma plot divides σ by is the one each link's
/// controller used, at every tick of every shipped task: the trace's φ,
/// which is κ·Δ·T_s of the bound the controller was handed for the phase.
/// Under a baseline there is no layer, and σ is drawn as it is.
#[test]
fn the_layer_of_the_sigma_plot_is_the_controllers_at_every_tick() {
    use duet::lang::{Context, check};
    use duet::program::settings::ControllerChoice;
    use duet::report::html::data::{Motion, has_layer};
    use duet::robot::{LinkId, Robot};
    use duet::run::config::Choices;
    let robot = Robot::dual_planar();
    for task in tasks() {
        let name = task.display().to_string();
        let text = std::fs::read_to_string(&task).expect("script");
        let program = check(&text, Context::default()).program.expect("checks");
        let plan = duet::plan::plan(&program, &robot).plan;
        for controller in [ControllerChoice::Vss, ControllerChoice::Pd] {
            let choices = Choices {
                controller: Some(controller),
                record: true,
                ..Choices::default()
            };
            let setup = duet::run::config::setup(&program, &plan, &choices);
            let outcome = duet::run::run(&program, &robot, &plan, &setup).expect("runs");
            let trace = outcome.trace.expect("a trace");
            let motion = Motion::of_trace(&trace);
            assert!(trace.len() > 1000, "{name}");
            let dt = plan.samples.dt;
            for link in LinkId::ALL {
                if !has_layer(&motion, link) {
                    assert_eq!(controller, ControllerChoice::Pd, "{name} {link}: no layer");
                    continue;
                }
                assert_eq!(controller, ControllerChoice::Vss, "{name} {link}: a layer");
                for k in 0..trace.len() {
                    let phi = trace.rows[k].links[link].phi;
                    let bound = setup.coord.bounds[trace.phase[k] as usize][link];
                    let expected = setup.coord.vss[link].boundary * bound * dt;
                    assert!(
                        phi > 0.0 && (phi - expected).abs() <= 1e-12 * expected,
                        "{name} {link} at {}: φ {phi}, κ·Δ·T_s {expected}",
                        trace.time[k]
                    );
                }
            }
        }
    }
}

/// The replay of a run draws the plant as the run had it: with `--set`,
/// the hole's real opening and the peg's real width, not the script's.
#[test]
fn the_replay_draws_the_plant_that_ran() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("out");
    let (code, _, err) = duet(&[
        "run",
        "tasks/pin_in_hole.task",
        "--set",
        "socket.width=4.2cm",
        "--set",
        "peg.width=3.8cm",
        "--out",
        path_str(&out),
        "--quiet",
    ]);
    assert!(code == 0 || code == 3, "exit {code}: {err}");
    let doc = parse(&out.join("report.html"));
    let data = doc
        .select(&Selector::parse("script#replay-data").unwrap())
        .next()
        .expect("replay data")
        .text()
        .collect::<String>();
    let data: serde_json::Value = serde_json::from_str(&data).expect("replay JSON");
    // The hole's floor spans its opening, 6 cm under its top at −0.78 m.
    let floors: Vec<f64> = data["fixtures"]
        .as_array()
        .expect("fixtures")
        .iter()
        .filter_map(|b| {
            let b: Vec<f64> = b.as_array()?.iter().filter_map(|v| v.as_f64()).collect();
            ((b[3] + 0.84).abs() < 1e-9).then(|| b[2] - b[0])
        })
        .collect();
    assert_eq!(floors.len(), 1, "{floors:?}");
    assert!((floors[0] - 0.042).abs() < 1e-12, "opening {}", floors[0]);
    let peg = &data["objects"][0];
    assert!((peg[0].as_f64().unwrap() - 0.038).abs() < 1e-12, "{peg}");
    assert!((peg[1].as_f64().unwrap() - 0.16).abs() < 1e-12, "{peg}");
}

/// An infeasible plan's page opens at its first error's instant, with the
/// link and the obstacle the finding names marked and its message beside
/// the replay.
#[test]
fn an_infeasible_plan_opens_at_its_collision_with_both_bodies_marked() {
    let dir = tempfile::tempdir().expect("tmp");
    let (code, _, _) = duet(&[
        "plan",
        "tests/golden/plan/fail/collision_post.task",
        "--out",
        path_str(dir.path()),
    ]);
    assert_eq!(code, 1);
    let doc = parse(&dir.path().join("plan.html"));
    let aside = doc
        .select(&Selector::parse("#replay aside#replay-finding").unwrap())
        .next()
        .expect("the finding beside the replay")
        .text()
        .collect::<String>();
    assert!(
        aside.contains("duet::plan::collision") && aside.contains("`post`"),
        "{aside}"
    );
    let data = doc
        .select(&Selector::parse("script#replay-data").unwrap())
        .next()
        .expect("replay data")
        .text()
        .collect::<String>();
    let data: serde_json::Value = serde_json::from_str(&data).expect("replay JSON");
    // Link 2 of the left arm into the post, deepest at 0.91 s (the golden
    // message of this script).
    assert_eq!(data["marked"]["links"], serde_json::json!([[0, 1]]));
    let boxes = data["marked"]["boxes"].as_array().expect("boxes");
    assert_eq!(boxes.len(), 1, "{boxes:?}");
    let post = &data["fixtures"][boxes[0].as_u64().unwrap() as usize];
    assert!(
        post[2].as_f64().unwrap() - post[0].as_f64().unwrap() < 0.05,
        "{post}"
    );
    let open = data["open"].as_u64().expect("open") as usize;
    let frames = data["frames"].as_array().unwrap();
    let t = frames[open][0].as_f64().unwrap();
    let gap = frames[1][0].as_f64().unwrap() - frames[0][0].as_f64().unwrap();
    assert!((t - 0.905).abs() <= gap + 5e-3, "opens at {t} s");
}
