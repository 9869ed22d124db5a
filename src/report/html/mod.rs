//! The pages a person opens: `report.html` of a run and `plan.html` of a
//! dry run. Each is one self-contained file: its styles, its figures as
//! inline SVG (drawn by [`plots`]), a decimated copy of the motion and the
//! small script of the replay are all inside it. Everything that comes from
//! the script (its text, names, diagnostics) is escaped. What each figure
//! shows: docs/report.md.

mod chart;
pub mod data;
mod figures;
mod focus;
pub mod plots;
mod replay;

use maud::{DOCTYPE, Markup, PreEscaped, html};

use data::Motion;
use figures::{Figures, plan_figures, run_figures};
use plots::{PhaseSpan, Scene};

use super::SourceFile;
use super::finding::Finding;
use super::summary::{Summary, figure};
use crate::lang::diag::Severity;
use crate::model::ArmModel;
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::RealPlant;
use crate::program::settings::ControllerChoice;
use crate::robot::{ArmSide, Robot};
use crate::run::{Status, Trace};

const STYLE: &str = include_str!("style.css");

/// A run's page.
pub struct RunPage<'a> {
    pub file: &'a SourceFile,
    pub program: &'a Program,
    pub robot: &'a Robot,
    pub plan: &'a Plan,
    pub summary: &'a Summary,
    /// The run's trace (the plots and the replay need it).
    pub trace: Option<&'a Trace>,
    /// The plant as the run really had it: the fixtures and the objects
    /// are drawn so.
    pub real: &'a RealPlant,
}

/// A dry run's page.
pub struct PlanPage<'a> {
    pub file: &'a SourceFile,
    pub program: &'a Program,
    pub robot: &'a Robot,
    pub plan: &'a Plan,
    /// What the check and the plan found, marked on the script.
    pub findings: &'a [Finding],
}

/// A page and its figures, each also written as its own file.
pub struct Rendered {
    pub html: String,
    /// (file name, SVG text).
    pub figures: Vec<(&'static str, String)>,
}

/// JSON made safe inside a `<script>` element: `<`, `>` and `&` as
/// `\u003c`, `\u003e`, `\u0026` (the same string to a JSON parser), so that
/// nothing in it can end the element or open a comment.
pub fn script_json(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

fn phase_spans(plan: &Plan) -> Vec<PhaseSpan> {
    plan.phases
        .iter()
        .map(|p| PhaseSpan {
            name: p.kind.name(),
            start: p.start,
            end: p.end,
        })
        .collect()
}

fn models(robot: &Robot) -> [ArmModel; 2] {
    ArmSide::BOTH.map(|side| ArmModel::of(robot, side))
}

fn xy(v: nalgebra::Vector2<f64>) -> (f64, f64) {
    (v.x, v.y)
}

/// The ticks where each phase starts, and the last one.
fn boundaries(motion: &Motion) -> Vec<usize> {
    let mut ticks = Vec::new();
    for k in 0..motion.len() {
        if k == 0 || motion.phase[k] != motion.phase[k - 1] {
            ticks.push(k);
        }
    }
    if motion.len() > 1 {
        ticks.push(motion.len() - 1);
    }
    ticks
}

fn workspace_scene(
    program: &Program,
    scenery: &data::Scenery,
    robot: &Robot,
    plan: &Plan,
    run: Option<&Motion>,
) -> Scene {
    let models = models(robot);
    let planned = Motion::of_plan(plan);
    let shown = run.unwrap_or(&planned);
    let arms = boundaries(shown)
        .into_iter()
        .map(|k| data::arm_points(shown, &models, k).map(|a| a.iter().map(|p| xy(*p)).collect()))
        .collect();
    let tip_path = |m: &Motion| -> [Vec<(f64, f64)>; 2] {
        let ticks = data::frame_ticks(m.len());
        ArmSide::BOTH.map(|side| {
            ticks
                .iter()
                .map(|&k| xy(data::arm_points(m, &models, k)[side][3]))
                .collect()
        })
    };
    let mut end = data::Objects::new(program);
    for k in 0..planned.len() {
        if k + 1 == planned.len() || planned.phase[k] != planned.phase[k + 1] {
            end.update(&planned, plan, k);
        }
    }
    let corners = |i: usize, pose: &nalgebra::Vector3<f64>| {
        scenery
            .corners(i, pose)
            .into_iter()
            .flatten()
            .map(xy)
            .collect::<Vec<_>>()
    };
    Scene {
        bounds: data::bounds(program, scenery, &models),
        fixtures: scenery
            .fixtures
            .iter()
            .map(|&(lo, hi)| (xy(lo), xy(hi)))
            .collect(),
        objects_start: program
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let pose =
                    nalgebra::Vector3::new(o.pose.position.x, o.pose.position.y, o.pose.angle);
                corners(i, &pose)
            })
            .collect(),
        objects_end: end
            .poses()
            .iter()
            .enumerate()
            .map(|(i, pose)| corners(i, pose))
            .collect(),
        arms,
        planned_tips: tip_path(&planned),
        run_tips: run.map(tip_path),
    }
}

/// A mark on a line of the script.
struct Mark {
    line: usize,
    error: bool,
    message: String,
}

/// A whole page: its head, `header`, `main` (then the script listing
/// with its marks) and its scripts; and the figures to write beside it.
fn page(
    title: &str,
    header: Markup,
    main: Markup,
    file: &SourceFile,
    marks: &[Mark],
    figures: Figures,
) -> Rendered {
    let html = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                // Nothing may be fetched: no network, inline styles and
                // scripts only.
                meta http-equiv="Content-Security-Policy" content="default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:";
                title { (title) }
                style { (PreEscaped(replay::UPLOT_STYLE)) (PreEscaped(STYLE)) }
            }
            body data-replay="loading" {
                header { (header) }
                main {
                    (main)
                    (figures_section(&figures))
                    (script_listing(file, marks))
                }
                (replay::script())
            }
        }
    };
    Rendered {
        html: html.into_string() + "\n",
        figures: figures.list.into_iter().map(|f| (f.name, f.svg)).collect(),
    }
}

fn script_listing(file: &SourceFile, marks: &[Mark]) -> Markup {
    html! {
        section #script {
            h2 { "The script" }
            div.listing {
                @for (i, text) in file.text.lines().enumerate() {
                    @let n = i + 1;
                    @let here: Vec<&Mark> = marks.iter().filter(|m| m.line == n).collect();
                    @let failed = here.iter().any(|m| m.error);
                    div.line.fail[failed].warn[!failed && !here.is_empty()] id={ "L" (n) } {
                        a.ln href={ "#L" (n) } { (n) }
                        code { (text.trim_end_matches('\r')) }
                    }
                    @for m in here {
                        div class={ "diag " (if m.error { "error" } else { "warning" }) } { (m.message) }
                    }
                }
            }
        }
    }
}

fn figures_section(figures: &Figures) -> Markup {
    let charts = (!figures.charts.charts.is_empty()).then(|| {
        script_json(&serde_json::to_string(&figures.charts).unwrap_or_else(|_| "null".into()))
    });
    html! {
        section #plots {
            h2 { "Plots" }
            @if figures.list.iter().any(|f| f.interactive) {
                p.hint { "Drag across a plot to zoom in on time (every plot follows), double-click to zoom out; hover for the values; click to move the replay there." }
            }
            @for f in &figures.list {
                @let id = f.name.trim_end_matches(".svg");
                figure.plot id={ "fig-" (id) } {
                    @if f.interactive {
                        div.chart id={ "chart-" (id) } {}
                    } @else {
                        // plotters' SVG: its text is escaped by plotters.
                        (PreEscaped(strip_xml_prolog(&f.svg)))
                    }
                    figcaption { (f.caption) " (also " code { (f.name) } ")" }
                }
            }
            @if let Some(json) = charts {
                script type="application/json" #chart-data { (PreEscaped(json)) }
            }
        }
    }
}

fn strip_xml_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

fn dl(rows: &[(&str, String)]) -> Markup {
    html! {
        dl.facts {
            @for (k, v) in rows {
                dt { (k) }
                dd { (v) }
            }
        }
    }
}

fn robot_name(program: &Program) -> String {
    match &program.robot {
        Some((path, _)) => path.clone(),
        None => "the built-in dual planar arm".to_string(),
    }
}

/// The settings of the controller that ran, as the header shows them.
fn controller_settings(program: &Program, controller: ControllerChoice) -> String {
    let s = &program.settings;
    let body = match controller {
        ControllerChoice::Vss => format!(
            "λ = {} 1/s, κ = {}, reference model {} Hz ζ = {}, margin {}, law {}, compensation {}",
            s.vss.surface,
            s.vss.boundary,
            s.vss.model_frequency,
            s.vss.model_damping,
            s.vss.margin,
            s.vss.law.name(),
            s.vss.compensation.name(),
        ),
        ControllerChoice::Pd => {
            format!("bandwidth {} Hz, damping {}", s.pd.bandwidth, s.pd.damping)
        }
        ControllerChoice::ComputedTorque => format!(
            "bandwidth {} Hz, damping {}",
            s.computed_torque.bandwidth, s.computed_torque.damping
        ),
    };
    format!(
        "{controller}: {body}; control {} Hz, plant step {} s, force sensors {} Hz σ = {} N",
        s.sim.control, s.sim.step, s.force.rate, s.force.noise
    )
}

const RUN_COLUMNS: [&str; 14] = [
    "#",
    "phase",
    "line",
    "start (s)",
    "end (s)",
    "θ err max (mrad)",
    "θ err rms (mrad)",
    "tip err max (mm)",
    "F err rms (N)",
    "peak τ (N·m)",
    "τ margin (%)",
    "chattering (N·m/s)",
    "net of plan (N·m/s)",
    "σ outside layer (%)",
];

fn phase_table(s: &Summary) -> Markup {
    let o = &s.overall;
    html! {
        section #phases {
            h2 { "Phases" }
            table.phases {
                thead { tr { @for h in RUN_COLUMNS { th { (h) } } } }
                tbody {
                    @for (i, p) in s.phases.iter().enumerate() {
                        @let force = match (p.rms_force_error_n, p.rms_force_n) {
                            (Some(e), Some(want)) if want > 0.0 => format!("{e:.3}"),
                            _ => "–".to_string(),
                        };
                        @let margin = p.peak_torque_ratio.map(|r| 1.0 - r);
                        // The worst link's share of ticks with |σ| > φ; each
                        // link's on hover.
                        @let worst = p.outside_layer.map(|shares| shares.iter().copied().fold(0.0, f64::max));
                        @let failed = s.events.iter().any(|e| {
                            e.severity == Severity::Error && e.time_s >= p.start_s && e.time_s <= p.end_s
                        });
                        @let line = format!("#L{}", p.line);
                        tr.fail[failed] {
                            td { (i + 1) }
                            td { a href=(line) { (p.name) } }
                            td { a href=(line) { (p.line) } }
                            td { (format!("{:.3}", p.start_s)) }
                            td { (format!("{:.3}", p.end_s)) }
                            td { (figure(p.max_tracking_error_rad, 1e3, 3, "–")) }
                            td { (figure(p.rms_tracking_error_rad, 1e3, 3, "–")) }
                            td { (figure(p.max_tip_error_m, 1e3, 3, "–")) }
                            td { (force) }
                            td { (figure(p.peak_torque_nm, 1.0, 2, "–")) }
                            td { (figure(margin, 100.0, 0, "–")) }
                            td { (figure(p.chattering_nm_per_s, 1.0, 1, "–")) }
                            td { (figure(p.chattering_net_nm_per_s, 1.0, 1, "–")) }
                            td title=[layer_title(p.outside_layer)] { (figure(worst, 100.0, 1, "–")) }
                        }
                    }
                }
                tfoot {
                    tr {
                        td {} td { "whole run" } td {} td {}
                        td { (format!("{:.3}", s.sim_time_s)) }
                        td { (figure(o.max_tracking_error_rad, 1e3, 3, "–")) }
                        td {} td {}
                        td { (figure(o.rms_force_error_n, 1.0, 3, "–")) }
                        td { (figure(o.peak_torque_nm, 1.0, 2, "–")) }
                        td {}
                        td { (figure(o.chattering_nm_per_s, 1.0, 1, "–")) }
                        td { (figure(o.chattering_net_nm_per_s, 1.0, 1, "–")) }
                        td {}
                    }
                }
            }
        }
    }
}

/// The hover text of a phase's boundary-layer occupancy: each link's share.
fn layer_title(shares: Option<[f64; 6]>) -> Option<String> {
    let shares = shares?;
    let each: Vec<String> = crate::robot::LinkId::ALL
        .into_iter()
        .zip(shares)
        .map(|(l, v)| format!("{} {:.1} %", l.label(), 100.0 * v))
        .collect();
    Some(each.join(", "))
}

fn events_section(s: &Summary) -> Markup {
    html! {
        section #events {
            h2 { "Events" }
            @if s.events.is_empty() {
                p { "None: nothing slipped, saturated, collided or diverged." }
            } @else {
                ul.events {
                    @for e in &s.events {
                        li class=(if e.severity == Severity::Error { "error" } else { "warning" }) {
                            code { (e.code) }
                            (format!(" at {:.3} s, ", e.time_s))
                            a href={ "#L" (e.line) } { "line " (e.line) }
                            ": " (e.message)
                        }
                    }
                }
            }
        }
    }
}

/// The page of a run.
pub fn run_page(page: &RunPage) -> Rendered {
    let s = page.summary;
    let status = match s.status {
        Status::Ok => "ok",
        Status::Failed => "failed",
    };
    let mut facts = vec![
        ("script", s.script.clone()),
        ("robot", robot_name(page.program)),
        (
            "controller",
            controller_settings(page.program, s.controller),
        ),
        ("seed", s.seed.to_string()),
    ];
    for p in &s.plant {
        facts.push(("real plant", p.describe()));
    }
    for c in &s.settings {
        facts.push(("setting", c.describe()));
    }
    facts.extend([
        ("status", status.to_string()),
        (
            "simulated time",
            format!(
                "{:.3} s of {:.3} s planned ({} plant steps)",
                s.sim_time_s,
                page.plan.duration(),
                s.steps
            ),
        ),
        ("wall time", format!("{:.2} s", s.wall_time_s)),
    ]);
    if let (Some(name), Some(e), Some(r)) = (
        &s.final_object,
        s.final_object_error_m,
        s.final_object_error_rad,
    ) {
        facts.push((
            "final pose",
            format!(
                "`{name}` {:.3} mm and {:.3}° from the plan",
                e * 1e3,
                r.to_degrees()
            ),
        ));
    }
    let header = html! {
        h1 { "Run of " code { (s.script) } " " span class={ "status " (status) } { (status) } }
        (dl(&facts))
    };
    let motion = page.trace.map(Motion::of_trace);
    let motion = motion.as_ref().filter(|m| !m.is_empty());
    let scenery = data::Scenery::of(page.program, page.real);
    let replay = motion.map(|m| {
        let failed = s
            .events
            .iter()
            .find(|e| e.severity == Severity::Error)
            .map(|e| focus::Focus::at(e.time_s));
        let shown = replay::Shown {
            program: page.program,
            scenery: &scenery,
            robot: page.robot,
            plan: page.plan,
        };
        replay::section(&shown, m, failed.as_ref())
    });
    let main = html! {
        @if let Some(r) = replay { (r) }
        (phase_table(s))
        (events_section(s))
    };
    let figures = match motion {
        Some(m) => run_figures(page, &scenery, m),
        None => Figures::empty(),
    };
    let marks: Vec<Mark> = s
        .events
        .iter()
        .map(|e| Mark {
            line: e.line,
            error: e.severity == Severity::Error,
            message: format!("{} at {:.3} s: {}", e.code, e.time_s, e.message),
        })
        .collect();
    let title = format!("duet run of {}", s.script);
    self::page(&title, header, main, page.file, &marks, figures)
}

/// The page of a dry run.
pub fn plan_page(page: &PlanPage) -> Rendered {
    let errors = page.findings.iter().filter(|f| f.is_error()).count();
    let status = if errors == 0 { "ok" } else { "failed" };
    let facts = [
        ("script", page.file.name.clone()),
        ("robot", robot_name(page.program)),
        (
            "duration",
            format!(
                "{:.3} s in {} phases",
                page.plan.duration(),
                page.plan.phases.len()
            ),
        ),
        (
            "findings",
            format!("{errors} errors, {} warnings", page.findings.len() - errors),
        ),
    ];
    let header = html! {
        h1 {
            "Plan of " code { (page.file.name) } " "
            span class={ "status " (status) } { (if errors == 0 { "feasible" } else { "not feasible" }) }
        }
        (dl(&facts))
    };
    let motion = Motion::of_plan(page.plan);
    // The plan's scene as the script says it is.
    let scenery = data::Scenery::of(page.program, &RealPlant::of_script(page.program));
    let replay = (!motion.is_empty()).then(|| {
        let shown = replay::Shown {
            program: page.program,
            scenery: &scenery,
            robot: page.robot,
            plan: page.plan,
        };
        let first = focus::Focus::of_findings(page.findings);
        replay::section(&shown, &motion, first.as_ref())
    });
    let main = html! {
        @if let Some(r) = replay { (r) }
        section #phases {
            h2 { "Phases" }
            table.phases {
                thead { tr { th { "#" } th { "phase" } th { "line" } th { "start (s)" } th { "end (s)" } } }
                tbody {
                    @for (i, p) in page.plan.phases.iter().enumerate() {
                        @let line = page.file.line(p.span.start as usize);
                        tr {
                            td { (i + 1) }
                            td { a href={ "#L" (line) } { (p.kind.name()) } }
                            td { a href={ "#L" (line) } { (line) } }
                            td { (format!("{:.3}", p.start)) }
                            td { (format!("{:.3}", p.end)) }
                        }
                    }
                }
            }
        }
    };
    let figures = if motion.is_empty() {
        Figures::empty()
    } else {
        plan_figures(page, &scenery)
    };
    let marks: Vec<Mark> = page
        .findings
        .iter()
        .map(|f| Mark {
            line: page.file.line(f.span.start as usize),
            error: f.is_error(),
            message: format!(
                "{}: {}",
                f.error.code(),
                super::present::describe(&f.error).message
            ),
        })
        .collect();
    let title = format!("duet plan of {}", page.file.name);
    self::page(&title, header, main, page.file, &marks, figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAYLOAD: &str = "</script><img src=x onerror=\"a='b'\">&";

    #[test]
    fn the_script_and_its_marks_are_escaped() {
        let file = SourceFile::new("a.task", format!("# {PAYLOAD}\n"));
        let marks = [Mark {
            line: 1,
            error: true,
            message: PAYLOAD.to_string(),
        }];
        let html = script_listing(&file, &marks).into_string();
        let escaped = "&lt;/script&gt;&lt;img src=x onerror=&quot;a='b'&quot;&gt;&amp;";
        assert_eq!(html.matches(escaped).count(), 2, "{html}");
        assert!(
            !html.contains("<img") && !html.contains("</script>"),
            "{html}"
        );
        assert!(html.contains("class=\"line fail\" id=\"L1\""), "{html}");
        let facts = dl(&[("k", PAYLOAD.to_string())]).into_string();
        assert!(
            facts.contains(escaped) && !facts.contains("<img"),
            "{facts}"
        );
    }

    #[test]
    fn json_cannot_end_its_script_element() {
        let json = serde_json::to_string("</script><!-- & -->").unwrap();
        let safe = script_json(&json);
        assert!(!safe.contains('<') && !safe.contains('>') && !safe.contains('&'));
        let back: String = serde_json::from_str(&safe).unwrap();
        assert_eq!(back, "</script><!-- & -->");
    }
}
