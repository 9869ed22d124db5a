//! The replay: a canvas, a time slider and a play button, drawn by a small
//! script from a decimated copy of the motion embedded in the page as JSON.
//! Each frame is `[t, phase, left joints and tip (x, y)×4, right ×4, left
//! tip force (x, y), right tip force, then (x, y, angle) per object]`.

use std::fmt::Write as _;

use maud::{Markup, PreEscaped, html};

use super::data::{self, Motion};
use super::focus::Focus;
use crate::plan::Plan;
use crate::program::Program;
use crate::robot::{ArmSide, Robot};

const SCRIPT: &str = include_str!("replay.js");
const CHARTS: &str = include_str!("charts.js");
const UPLOT: &str = include_str!("vendor/uPlot.iife.min.js");
const UPLOT_LICENSE: &str = include_str!("vendor/uPlot.LICENSE");
/// uPlot's own styles, which the page's come after.
pub const UPLOT_STYLE: &str = include_str!("vendor/uPlot.min.css");

/// A number with 0.1 mm (or 0.1 mrad, 0.1 mN) resolution, as short as it
/// goes.
fn num(out: &mut String, v: f64) {
    if !v.is_finite() {
        out.push('0');
        return;
    }
    let s = format!("{:.4}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    out.push_str(if s == "-0" || s.is_empty() { "0" } else { s });
}

/// What the replay shows besides the motion.
pub struct Shown<'a> {
    pub program: &'a Program,
    /// The fixtures and the objects as drawn.
    pub scenery: &'a data::Scenery,
    pub robot: &'a Robot,
    pub plan: &'a Plan,
}

/// The JSON the script reads, `<` written as `\u003c` so that nothing in
/// it can end the script element.
/// What the replay draws red, as its script reads it.
#[derive(serde::Serialize)]
struct Marked<'a> {
    links: &'a [(usize, usize)],
    /// Indices into the fixture boxes.
    boxes: Vec<usize>,
    objects: &'a [usize],
}

fn json(shown: &Shown, motion: &Motion, focus: Option<&Focus>) -> String {
    let Shown {
        program,
        scenery,
        robot,
        plan,
    } = *shown;
    let models = super::models(robot);
    let mut out = String::from("{\"bounds\":[");
    for (i, b) in data::bounds(program, scenery, &models).iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        num(&mut out, *b);
    }
    out.push_str("],\"fixtures\":[");
    for (i, (lo, hi)) in scenery.fixtures.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push('[');
        for (j, v) in [lo.x, lo.y, hi.x, hi.y].iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            num(&mut out, *v);
        }
        out.push(']');
    }
    out.push_str("],\"objects\":[");
    for (i, size) in scenery.sizes.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push('[');
        num(&mut out, size.x);
        out.push(',');
        num(&mut out, size.y);
        out.push(']');
    }
    out.push_str("],\"phases\":[");
    for (i, p) in plan.phases.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        out.push_str(&serde_json::to_string(p.kind.name()).unwrap_or_else(|_| "\"\"".into()));
        out.push_str(",\"object\":");
        match p.object {
            Some(o) => {
                let _ = write!(out, "{}", o.object);
            }
            None => out.push_str("-1"),
        }
        out.push('}');
    }
    let _ = write!(
        out,
        "],\"measured\":{}",
        if motion.is_run() { "true" } else { "false" }
    );
    let ticks = data::frame_ticks(motion.len());
    if let Some(f) = focus {
        let marked = Marked {
            links: &f.links,
            boxes: (0..scenery.fixtures.len())
                .filter(|&b| f.fixtures.contains(&scenery.fixture_of[b]))
                .collect(),
            objects: &f.objects,
        };
        let _ = write!(
            out,
            ",\"marked\":{}",
            serde_json::to_string(&marked).unwrap_or_else(|_| "null".into())
        );
    }
    let open = focus.map(|f| f.time).map_or(0, |t| {
        ticks
            .iter()
            .position(|&k| motion.time[k] >= t)
            .unwrap_or(ticks.len().saturating_sub(1))
    });
    let _ = write!(out, ",\"open\":{open},\"frames\":[");
    let mut objects = data::Objects::new(program);
    let mut last = 0;
    for (i, &k) in ticks.iter().enumerate() {
        for j in last..=k {
            objects.update(motion, plan, j);
        }
        last = k + 1;
        if i > 0 {
            out.push(',');
        }
        out.push('[');
        num(&mut out, motion.time[k]);
        let _ = write!(out, ",{}", motion.phase[k]);
        for arm in data::arm_points(motion, &models, k) {
            for p in arm {
                out.push(',');
                num(&mut out, p.x);
                out.push(',');
                num(&mut out, p.y);
            }
        }
        for side in ArmSide::BOTH {
            let f = motion.force(k, side);
            out.push(',');
            num(&mut out, f.x);
            out.push(',');
            num(&mut out, f.y);
        }
        for pose in objects.poses() {
            for v in [pose.x, pose.y, pose.z] {
                out.push(',');
                num(&mut out, v);
            }
        }
        out.push(']');
    }
    out.push_str("]}");
    super::script_json(&out)
}

/// The replay's section, with its data; it opens at `focus` (where a run
/// failed, a plan's first error), else at the start, with what the focus
/// names marked and its message beside the canvas.
pub fn section(shown: &Shown, motion: &Motion, focus: Option<&Focus>) -> Markup {
    let last = data::frame_ticks(motion.len()).len().saturating_sub(1);
    html! {
        section #replay {
            h2 { "Replay" }
            div.stage {
                canvas #replay-canvas width="760" height="520" { "Both arms, the object and the fixtures, frame by frame." }
                @if let Some(f) = focus {
                    @if let Some(message) = &f.message {
                        aside.finding.error #replay-finding {
                            strong { (format!("At {:.3} s", f.time)) }
                            p { (message) }
                        }
                    }
                }
            }
            div.controls {
                button #replay-play type="button" { "▶ play" }
                input #replay-slider type="range" min="0" max=(last) value="0" step="1" aria-label="time";
                span #replay-time { "0.000 s" }
            }
            // Escaped for a script element by `json`.
            script type="application/json" #replay-data { (PreEscaped(json(shown, motion, focus))) }
        }
    }
}

/// The page's scripts: the replay, which writes `data-replay` on the body
/// (`ready` once it has drawn a frame and moved the slider, or the error),
/// uPlot and the plots, which write `data-charts`.
pub fn script() -> Markup {
    // uPlot's banner names its home page; the page names no address, so
    // the banner goes and its licence stays.
    let uplot = UPLOT.split_once('\n').map_or(UPLOT, |(_, code)| code);
    html! {
        script { (PreEscaped(SCRIPT)) }
        script { (PreEscaped("/* uPlot 1.6.32\n")) (PreEscaped(UPLOT_LICENSE)) (PreEscaped("*/\n")) (PreEscaped(uplot)) }
        script { (PreEscaped(CHARTS)) }
    }
}
