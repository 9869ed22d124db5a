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

use std::fmt::Write as _;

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

/// Appends `text` with `& < > " '` escaped.
pub fn escape_into(out: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

/// JSON made safe inside a `<script>` element: `<`, `>` and `&` as
/// `\u003c`, `\u003e`, `\u0026` (the same string to a JSON parser), so that
/// nothing in it can end the element or open a comment.
pub fn script_json(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// `text` escaped for HTML text and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    escape_into(&mut out, text);
    out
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

/// The end of a page: the script listing with its marks, the replay's
/// script, and the figures to write beside it.
fn finish_page(mut out: String, file: &SourceFile, marks: &[Mark], figures: Figures) -> Rendered {
    script_listing(&mut out, file, marks);
    out.push_str("</main>");
    replay::script(&mut out);
    out.push_str("</body></html>\n");
    Rendered {
        html: out,
        figures: figures.list.into_iter().map(|f| (f.name, f.svg)).collect(),
    }
}

fn script_listing(out: &mut String, file: &SourceFile, marks: &[Mark]) {
    out.push_str("<section id=\"script\"><h2>The script</h2><div class=\"listing\">");
    for (i, text) in file.text.lines().enumerate() {
        let n = i + 1;
        let here: Vec<&Mark> = marks.iter().filter(|m| m.line == n).collect();
        let class = if here.iter().any(|m| m.error) {
            " fail"
        } else if !here.is_empty() {
            " warn"
        } else {
            ""
        };
        let _ = write!(
            out,
            "<div class=\"line{class}\" id=\"L{n}\"><a class=\"ln\" href=\"#L{n}\">{n}</a><code>"
        );
        escape_into(out, text.trim_end_matches('\r'));
        out.push_str("</code></div>");
        for m in here {
            let _ = write!(
                out,
                "<div class=\"diag {}\">",
                if m.error { "error" } else { "warning" }
            );
            escape_into(out, &m.message);
            out.push_str("</div>");
        }
    }
    out.push_str("</div></section>");
}

fn head(out: &mut String, title: &str) {
    out.push_str("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">");
    // Nothing may be fetched: no network, inline styles and scripts only.
    out.push_str("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:\">");
    out.push_str("<title>");
    escape_into(out, title);
    out.push_str("</title><style>");
    out.push_str(replay::UPLOT_STYLE);
    out.push_str(STYLE);
    out.push_str("</style></head><body data-replay=\"loading\">");
}

fn figures_section(out: &mut String, figures: &Figures) {
    out.push_str("<section id=\"plots\"><h2>Plots</h2>");
    if figures.list.iter().any(|f| f.interactive) {
        out.push_str("<p class=\"hint\">Drag across a plot to zoom in on time (every plot follows), double-click to zoom out; hover for the values; click to move the replay there.</p>");
    }
    for f in &figures.list {
        let id = f.name.trim_end_matches(".svg");
        let _ = write!(out, "<figure id=\"fig-{id}\" class=\"plot\">");
        if f.interactive {
            let _ = write!(out, "<div class=\"chart\" id=\"chart-{id}\"></div>");
        } else {
            out.push_str(strip_xml_prolog(&f.svg));
        }
        let _ = write!(
            out,
            "<figcaption>{} (also <code>{}</code>)</figcaption></figure>",
            escape(f.caption),
            escape(f.name)
        );
    }
    if !figures.charts.charts.is_empty() {
        out.push_str("<script type=\"application/json\" id=\"chart-data\">");
        out.push_str(&script_json(
            &serde_json::to_string(&figures.charts).unwrap_or_else(|_| "null".into()),
        ));
        out.push_str("</script>");
    }
    out.push_str("</section>");
}

fn strip_xml_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

fn dl(out: &mut String, rows: &[(&str, String)]) {
    out.push_str("<dl class=\"facts\">");
    for (k, v) in rows {
        let _ = write!(out, "<dt>{}</dt><dd>{}</dd>", escape(k), escape(v));
    }
    out.push_str("</dl>");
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

fn phase_table(out: &mut String, s: &Summary) {
    out.push_str("<section id=\"phases\"><h2>Phases</h2><table class=\"phases\"><thead><tr>");
    for h in [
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
    ] {
        let _ = write!(out, "<th>{}</th>", escape(h));
    }
    out.push_str("</tr></thead><tbody>");
    for (i, p) in s.phases.iter().enumerate() {
        let force = match (p.rms_force_error_n, p.rms_force_n) {
            (Some(e), Some(want)) if want > 0.0 => format!("{e:.3}"),
            _ => "–".to_string(),
        };
        let margin = p.peak_torque_ratio.map(|r| 1.0 - r);
        // The worst link's share of ticks with |σ| > φ; each link's on hover.
        let worst = p
            .outside_layer
            .map(|shares| shares.iter().copied().fold(0.0, f64::max));
        let failed = s
            .events
            .iter()
            .any(|e| e.severity == Severity::Error && e.time_s >= p.start_s && e.time_s <= p.end_s);
        let _ = write!(
            out,
            "<tr{}><td>{}</td><td><a href=\"#L{line}\">{}</a></td><td><a href=\"#L{line}\">{line}</a></td><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td{}>{}</td></tr>",
            if failed { " class=\"fail\"" } else { "" },
            i + 1,
            escape(p.name),
            p.start_s,
            p.end_s,
            figure(p.max_tracking_error_rad, 1e3, 3, "–"),
            figure(p.rms_tracking_error_rad, 1e3, 3, "–"),
            figure(p.max_tip_error_m, 1e3, 3, "–"),
            force,
            figure(p.peak_torque_nm, 1.0, 2, "–"),
            figure(margin, 100.0, 0, "–"),
            figure(p.chattering_nm_per_s, 1.0, 1, "–"),
            figure(p.chattering_net_nm_per_s, 1.0, 1, "–"),
            layer_title(p.outside_layer),
            figure(worst, 100.0, 1, "–"),
            line = p.line,
        );
    }
    let o = &s.overall;
    let _ = write!(
        out,
        "</tbody><tfoot><tr><td></td><td>whole run</td><td></td><td></td><td>{:.3}</td><td>{}</td><td></td><td></td><td>{}</td><td>{}</td><td></td><td>{}</td><td>{}</td><td></td></tr></tfoot></table></section>",
        s.sim_time_s,
        figure(o.max_tracking_error_rad, 1e3, 3, "–"),
        figure(o.rms_force_error_n, 1.0, 3, "–"),
        figure(o.peak_torque_nm, 1.0, 2, "–"),
        figure(o.chattering_nm_per_s, 1.0, 1, "–"),
        figure(o.chattering_net_nm_per_s, 1.0, 1, "–")
    );
}

/// The hover text of a phase's boundary-layer occupancy: each link's share.
fn layer_title(shares: Option<[f64; 6]>) -> String {
    let Some(shares) = shares else {
        return String::new();
    };
    let each: Vec<String> = crate::robot::LinkId::ALL
        .into_iter()
        .zip(shares)
        .map(|(l, v)| format!("{} {:.1} %", l.label(), 100.0 * v))
        .collect();
    format!(" title=\"{}\"", escape(&each.join(", ")))
}

fn events_section(out: &mut String, s: &Summary) {
    out.push_str("<section id=\"events\"><h2>Events</h2>");
    if s.events.is_empty() {
        out.push_str("<p>None: nothing slipped, saturated, collided or diverged.</p>");
    } else {
        out.push_str("<ul class=\"events\">");
        for e in &s.events {
            let _ = write!(
                out,
                "<li class=\"{}\"><code>{}</code> at {:.3} s, <a href=\"#L{}\">line {}</a>: ",
                if e.severity == Severity::Error {
                    "error"
                } else {
                    "warning"
                },
                escape(e.code),
                e.time_s,
                e.line,
                e.line
            );
            escape_into(out, &e.message);
            out.push_str("</li>");
        }
        out.push_str("</ul>");
    }
    out.push_str("</section>");
}

/// The page of a run.
pub fn run_page(page: &RunPage) -> Rendered {
    let s = page.summary;
    let mut out = String::new();
    head(&mut out, &format!("duet run of {}", s.script));
    let status = match s.status {
        Status::Ok => "ok",
        Status::Failed => "failed",
    };
    let _ = write!(
        out,
        "<header><h1>Run of <code>{}</code> <span class=\"status {status}\">{status}</span></h1>",
        escape(&s.script)
    );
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
    dl(&mut out, &facts);
    out.push_str("</header><main>");
    let motion = page.trace.map(Motion::of_trace);
    let scenery = data::Scenery::of(page.program, page.real);
    if let Some(m) = motion.as_ref().filter(|m| !m.is_empty()) {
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
        replay::section(&mut out, &shown, m, failed.as_ref());
    }
    phase_table(&mut out, s);
    events_section(&mut out, s);
    let figures = match motion.as_ref().filter(|m| !m.is_empty()) {
        Some(m) => run_figures(page, &scenery, m),
        None => Figures::empty(),
    };
    figures_section(&mut out, &figures);
    let marks: Vec<Mark> = s
        .events
        .iter()
        .map(|e| Mark {
            line: e.line,
            error: e.severity == Severity::Error,
            message: format!("{} at {:.3} s: {}", e.code, e.time_s, e.message),
        })
        .collect();
    finish_page(out, page.file, &marks, figures)
}

/// The page of a dry run.
pub fn plan_page(page: &PlanPage) -> Rendered {
    let mut out = String::new();
    head(&mut out, &format!("duet plan of {}", page.file.name));
    let errors = page.findings.iter().filter(|f| f.is_error()).count();
    let status = if errors == 0 { "ok" } else { "failed" };
    let _ = write!(
        out,
        "<header><h1>Plan of <code>{}</code> <span class=\"status {status}\">{}</span></h1>",
        escape(&page.file.name),
        if errors == 0 {
            "feasible"
        } else {
            "not feasible"
        }
    );
    dl(
        &mut out,
        &[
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
        ],
    );
    out.push_str("</header><main>");
    let motion = Motion::of_plan(page.plan);
    // The plan's scene as the script says it is.
    let scenery = data::Scenery::of(page.program, &RealPlant::of_script(page.program));
    if !motion.is_empty() {
        let shown = replay::Shown {
            program: page.program,
            scenery: &scenery,
            robot: page.robot,
            plan: page.plan,
        };
        let first = focus::Focus::of_findings(page.findings);
        replay::section(&mut out, &shown, &motion, first.as_ref());
    }
    out.push_str("<section id=\"phases\"><h2>Phases</h2><table class=\"phases\"><thead><tr><th>#</th><th>phase</th><th>line</th><th>start (s)</th><th>end (s)</th></tr></thead><tbody>");
    for (i, p) in page.plan.phases.iter().enumerate() {
        let line = page.file.line(p.span.start as usize);
        let _ = write!(
            out,
            "<tr><td>{}</td><td><a href=\"#L{line}\">{}</a></td><td><a href=\"#L{line}\">{line}</a></td><td>{:.3}</td><td>{:.3}</td></tr>",
            i + 1,
            escape(p.kind.name()),
            p.start,
            p.end
        );
    }
    out.push_str("</tbody></table></section>");
    let figures = if motion.is_empty() {
        Figures::empty()
    } else {
        plan_figures(page, &scenery)
    };
    figures_section(&mut out, &figures);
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
    finish_page(out, page.file, &marks, figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped() {
        assert_eq!(
            escape("</script><img src=x onerror=\"a='b'\">&"),
            "&lt;/script&gt;&lt;img src=x onerror=&quot;a=&#39;b&#39;&quot;&gt;&amp;"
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
