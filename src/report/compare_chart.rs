//! compare.svg, drawn with plotters. A grid of one case per controller
//! gets a bar per case; a grid of more (`--samples`, or `--set` with
//! several values) gets the distribution of the main figures per
//! controller and each of them against each varied parameter. A figure's
//! axis is logarithmic where its positive values span more than a decade;
//! failed cases are red crosses, counted in the title; a figure a case did
//! not measure is not drawn. docs/compare.md describes the chart.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;

use super::compare::{Comparison, Row, RowStatus};
use super::html::plots::{BLUE_, GREEN_, GREY_, ORANGE_, RED_};
use crate::program::settings::ControllerChoice;

type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A linear axis with the ticks given, so that a log axis (drawn in
/// log10 of the values) ticks each decade.
struct Axis {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Axis {
    fn new(range: Range<f64>, ticks: Vec<f64>) -> Axis {
        Axis { range, ticks }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let span = self.range.end - self.range.start;
        let share = if span == 0.0 {
            0.5
        } else {
            (v - self.range.start) / span
        };
        limit.0 + (share * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// A figure as the chart draws it: its caption, its axis' unit and how a
/// row's value (SI) becomes the drawn one.
struct Figure {
    caption: &'static str,
    unit: &'static str,
    scale: f64,
    of: fn(&Row) -> Option<f64>,
}

impl Figure {
    fn value(&self, r: &Row) -> Option<f64> {
        (self.of)(r)
            .filter(|v| v.is_finite())
            .map(|v| v * self.scale)
    }
}

/// The figures of the distribution and the scatter panels: how well the
/// object is carried, how well it is squeezed, and how hard the actuators
/// chatter beyond what the plan asks.
const MAIN: [Figure; 3] = [
    Figure {
        caption: "carry tip error",
        unit: "mm",
        scale: 1e3,
        of: |r| r.max_carry_tip_error_m,
    },
    Figure {
        caption: "squeeze error rms",
        unit: "N",
        scale: 1.0,
        of: |r| r.rms_force_error_n,
    },
    Figure {
        caption: "net chattering",
        unit: "N·m/s",
        scale: 1.0,
        of: |r| r.chattering_net_nm_per_s,
    },
];

/// The figures of the bar chart of a grid of one case per controller.
const BARS: [Figure; 2] = [
    Figure {
        caption: "final object error",
        unit: "mm",
        scale: 1e3,
        of: |r| r.final_object_error_m,
    },
    Figure {
        caption: "chattering",
        unit: "N·m/s",
        scale: 1.0,
        of: |r| r.chattering_nm_per_s,
    },
];

/// At most this many varied parameters get a row of scatter panels.
pub const MAX_PARAMETERS: usize = 12;

const CONTROLLER_COLORS: [RGBColor; 4] = [BLUE_, ORANGE_, GREEN_, GREY_];

/// How a figure's values are placed on their axis: where the axis is
/// logarithmic, a value v is drawn at log10(v), and zeros on the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scale {
    log: bool,
    lo: f64,
    hi: f64,
}

impl Scale {
    /// Logarithmic when the positive values span more than a decade.
    fn of(values: &[f64]) -> Scale {
        let positive: Vec<f64> = values.iter().copied().filter(|v| *v > 0.0).collect();
        let min = positive.iter().copied().fold(f64::INFINITY, f64::min);
        let max = positive.iter().copied().fold(0.0, f64::max);
        if !positive.is_empty() && max > 10.0 * min {
            let lo = min.log10().floor();
            let hi = max.log10().ceil().max(lo + 1.0);
            return Scale { log: true, lo, hi };
        }
        let lo = values.iter().copied().fold(0.0, f64::min);
        let top = values.iter().copied().fold(0.0, f64::max);
        let hi = if top > lo {
            top + 0.1 * (top - lo)
        } else {
            lo + 1.0
        };
        Scale { log: false, lo, hi }
    }

    /// Where `v` is drawn (a zero or a negative on a log axis: its floor).
    fn place(self, v: f64) -> f64 {
        if !self.log {
            v
        } else if v > 0.0 {
            v.log10()
        } else {
            self.lo
        }
    }

    /// The axis, with its ticks: each decade of a log axis, or about five
    /// round values of a linear one.
    fn axis(self) -> Axis {
        let ticks: Vec<f64> = if self.log {
            (self.lo as i32..=self.hi as i32).map(f64::from).collect()
        } else {
            let raw = (self.hi - self.lo) / 5.0;
            let mag = 10f64.powf(raw.log10().floor());
            let step = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .map(|m| m * mag)
                .find(|s| *s >= raw)
                .unwrap_or(10.0 * mag);
            let first = (self.lo / step).ceil() as i64;
            let last = (self.hi / step).floor() as i64;
            (first..=last).map(|k| k as f64 * step).collect()
        };
        Axis::new(self.lo..self.hi, ticks)
    }

    /// A tick's label: the value itself, not its logarithm.
    fn label(self, t: f64) -> String {
        let v = if self.log { 10f64.powf(t) } else { t };
        number(v)
    }

    /// The axis' name: the figure's unit, and `log` where it is.
    fn desc(self, f: &Figure) -> String {
        if self.log {
            format!("{} ({}, log)", f.caption, f.unit)
        } else {
            format!("{} ({})", f.caption, f.unit)
        }
    }
}

/// `v` as a tick shows it: no trailing zeros, no float noise.
fn number(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// A parameter that varies over the grid, with each row's value.
struct Parameter {
    /// The axis' name: the setting and its SI unit, `crate.mass (kg)`.
    label: String,
    values: Vec<Option<f64>>,
}

/// The numeric parameters that take more than one value over the rows:
/// the `--set` axes, then the drawn settings.
fn varied(c: &Comparison) -> Vec<Parameter> {
    c.names
        .iter()
        .chain(&c.drawn)
        .filter_map(|name| {
            let values: Vec<Option<f64>> = c
                .rows
                .iter()
                .map(|r| {
                    r.set
                        .iter()
                        .chain(&r.drawn)
                        .find(|v| &v.name == name)
                        .and_then(|v| v.value)
                })
                .collect();
            let mut seen: Vec<f64> = values.iter().flatten().copied().collect();
            seen.sort_by(f64::total_cmp);
            seen.dedup();
            (seen.len() > 1).then(|| Parameter {
                label: match c.units.get(name).filter(|u| !u.is_empty()) {
                    Some(unit) => format!("{name} ({unit})"),
                    None => name.clone(),
                },
                values,
            })
        })
        .collect()
}

fn controllers(c: &Comparison) -> Vec<ControllerChoice> {
    let mut out: Vec<ControllerChoice> = Vec::new();
    for r in &c.rows {
        if !out.contains(&r.controller) {
            out.push(r.controller);
        }
    }
    out
}

fn failed(r: &Row) -> bool {
    r.status != RowStatus::Ok
}

/// The chart of a comparison (SVG).
pub fn chart(c: &Comparison) -> String {
    let many = controllers(c)
        .iter()
        .any(|k| c.rows.iter().filter(|r| r.controller == *k).count() > 1);
    let mut svg = String::new();
    let drawn = if many {
        let parameters: Vec<Parameter> = varied(c).into_iter().take(MAX_PARAMETERS).collect();
        let size = (1140, 360 * (1 + parameters.len() as u32) + 40);
        draw_spread(&mut svg, size, c, &parameters)
    } else {
        let n = c.rows.len().max(1);
        let size = (1020, (110 + 22 * n).clamp(240, 6000) as u32);
        draw_bars(&mut svg, size, c)
    };
    match drawn {
        Ok(()) => svg,
        Err(e) => maud::html! {
            svg xmlns="http://www.w3.org/2000/svg" width="400" height="40" {
                text x="4" y="24" { "the figure could not be drawn: " (e.to_string()) }
            }
        }
        .into_string(),
    }
}

/// The title's count of the cases that are not ok.
fn title(head: &str, c: &Comparison) -> String {
    let bad = c.rows.iter().filter(|r| failed(r)).count();
    format!("{head}: {} cases, {bad} failed (red ×)", c.rows.len())
}

/// What a panel's caption adds about the values it does not draw.
fn caption(f: &Figure, scale: Scale, values: &[Option<f64>]) -> String {
    let absent = values.iter().filter(|v| v.is_none()).count();
    let zeros = values.iter().flatten().filter(|v| **v <= 0.0).count();
    let mut out = f.caption.to_string();
    if absent > 0 {
        out.push_str(&format!(", {absent} not measured"));
    }
    if scale.log && zeros > 0 {
        out.push_str(&format!(", {zeros} at 0 on the floor"));
    }
    out
}

/// The distribution per controller, then a row per varied parameter.
fn draw_spread(svg: &mut String, size: (u32, u32), c: &Comparison, ps: &[Parameter]) -> Drawn {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&title("Figures per controller", c), ("sans-serif", 22))?;
    let rows = root.split_evenly((1 + ps.len(), MAIN.len()));
    let kinds = controllers(c);
    for (j, f) in MAIN.iter().enumerate() {
        let values: Vec<Option<f64>> = c.rows.iter().map(|r| f.value(r)).collect();
        let scale = Scale::of(&values.iter().flatten().copied().collect::<Vec<_>>());
        strip(&rows[j], c, &kinds, f, scale, &values)?;
        for (i, p) in ps.iter().enumerate() {
            scatter(
                &rows[(1 + i) * MAIN.len() + j],
                c,
                &kinds,
                f,
                scale,
                &values,
                p,
            )?;
        }
    }
    root.present()?;
    Ok(())
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// Every case a point over its controller, the median a black bar.
fn strip(
    area: &Area,
    c: &Comparison,
    kinds: &[ControllerChoice],
    f: &Figure,
    scale: Scale,
    values: &[Option<f64>],
) -> Drawn {
    let n = kinds.len();
    let x = Axis::new(-0.5..n as f64 - 0.5, (0..n).map(|k| k as f64).collect());
    let mut chart = ChartBuilder::on(area)
        .caption(caption(f, scale, values), ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(56)
        .build_cartesian_2d(x, scale.axis())?;
    chart
        .configure_mesh()
        .y_desc(scale.desc(f))
        .x_label_formatter(&|t| {
            kinds
                .get(t.round() as usize)
                .map_or(String::new(), |k| k.name().to_string())
        })
        .y_label_formatter(&|t| scale.label(*t))
        .label_style(("sans-serif", 15))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(230, 230, 230))
        .draw()?;
    for (k, kind) in kinds.iter().enumerate() {
        let mine: Vec<(usize, f64)> = c
            .rows
            .iter()
            .zip(values)
            .enumerate()
            .filter(|(_, (r, _))| r.controller == *kind)
            .filter_map(|(i, (_, v))| v.map(|v| (i, v)))
            .collect();
        // A spread that does not depend on the values, so that equal
        // values do not hide one another.
        let at = |m: usize| k as f64 + 0.5 * ((m as f64 * 0.618_034).fract() - 0.5);
        let points: Vec<(f64, f64, bool)> = mine
            .iter()
            .enumerate()
            .map(|(m, (i, v))| (at(m), scale.place(*v), failed(&c.rows[*i])))
            .collect();
        marks(
            &mut chart,
            &points,
            CONTROLLER_COLORS[k % CONTROLLER_COLORS.len()],
        )?;
        let mut sorted: Vec<f64> = mine.iter().map(|(_, v)| *v).collect();
        sorted.sort_by(f64::total_cmp);
        if let Some(m) = median(&sorted) {
            let y = scale.place(m);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(k as f64 - 0.35, y), (k as f64 + 0.35, y)],
                BLACK.stroke_width(2),
            )))?;
        }
    }
    Ok(())
}

fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// Points of one colour: a circle for a case that is ok, a red cross for
/// one that is not.
fn marks(
    chart: &mut ChartContext<SVGBackend, Cartesian2d<Axis, Axis>>,
    points: &[(f64, f64, bool)],
    color: RGBColor,
) -> Drawn {
    chart.draw_series(
        points
            .iter()
            .filter(|p| !p.2)
            .map(|p| Circle::new((p.0, p.1), 3, color.mix(0.7).filled())),
    )?;
    chart.draw_series(
        points
            .iter()
            .filter(|p| p.2)
            .map(|p| Cross::new((p.0, p.1), 5, RED_.stroke_width(2))),
    )?;
    Ok(())
}

/// A figure against a parameter, each controller in its colour.
fn scatter(
    area: &Area,
    c: &Comparison,
    kinds: &[ControllerChoice],
    f: &Figure,
    scale: Scale,
    values: &[Option<f64>],
    p: &Parameter,
) -> Drawn {
    let xs: Vec<f64> = p.values.iter().flatten().copied().collect();
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.05 * (hi - lo).max(f64::MIN_POSITIVE);
    let x = Scale {
        log: false,
        lo: lo - pad,
        hi: hi + pad,
    };
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x.axis(), scale.axis())?;
    chart
        .configure_mesh()
        .x_desc(p.label.as_str())
        .y_desc(scale.desc(f))
        .x_label_formatter(&|t| number(*t))
        .y_label_formatter(&|t| scale.label(*t))
        .label_style(("sans-serif", 15))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(230, 230, 230))
        .draw()?;
    for (k, kind) in kinds.iter().enumerate() {
        let points: Vec<(f64, f64, bool)> = c
            .rows
            .iter()
            .zip(values.iter().zip(&p.values))
            .filter(|(r, _)| r.controller == *kind)
            .filter_map(|(r, (v, x))| Some((x.as_ref().copied()?, scale.place((*v)?), failed(r))))
            .collect();
        marks(
            &mut chart,
            &points,
            CONTROLLER_COLORS[k % CONTROLLER_COLORS.len()],
        )?;
    }
    Ok(())
}

/// The label of a case in the bar chart: its controller and values.
fn case_label(c: &Comparison, r: &Row) -> String {
    let mut l = r.controller.name().to_string();
    for v in &r.set {
        l.push(' ');
        l.push_str(&v.text);
    }
    if c.rows.iter().any(|o| o.seed != 0) {
        l.push_str(&format!(" s{}", r.seed));
    }
    l
}

/// A horizontal bar per case (the first on top) for each of [`BARS`],
/// side by side; a case that is not ok is red, with a red cross at its end.
fn draw_bars(svg: &mut String, size: (u32, u32), c: &Comparison) -> Drawn {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        &title("Final object error and chattering per case", c),
        ("sans-serif", 22),
    )?;
    let labels: Vec<String> = c.rows.iter().map(|r| case_label(c, r)).collect();
    let n = labels.len().max(1);
    let widest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(4);
    let (names, rest) = root.split_horizontally((24 + 7 * widest.min(60)) as u32);
    let row = |i: usize| i as f64;
    {
        let mut chart = ChartBuilder::on(&names)
            .margin(8)
            .margin_top(30)
            .x_label_area_size(40)
            .build_cartesian_2d(0.0..1.0, (n as f64 - 0.5)..-0.5)?;
        chart.draw_series(labels.iter().zip(&c.rows).enumerate().map(|(i, (l, r))| {
            Text::new(
                l.clone(),
                (0.0, row(i)),
                ("sans-serif", 15)
                    .into_font()
                    .color(if failed(r) { &RED_ } else { &BLACK })
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    )),
            )
        }))?;
    }
    for (area, f) in rest.split_evenly((1, BARS.len())).iter().zip(&BARS) {
        let values: Vec<Option<f64>> = c.rows.iter().map(|r| f.value(r)).collect();
        let scale = Scale::of(&values.iter().flatten().copied().collect::<Vec<_>>());
        let y = Axis::new((n as f64 - 0.5)..-0.5, Vec::new());
        let mut chart = ChartBuilder::on(area)
            .caption(caption(f, scale, &values), ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(8)
            .build_cartesian_2d(scale.axis(), y)?;
        chart
            .configure_mesh()
            .x_desc(scale.desc(f))
            .x_label_formatter(&|t| scale.label(*t))
            .label_style(("sans-serif", 15))
            .disable_y_mesh()
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(230, 230, 230))
            .draw()?;
        let base = scale.place(0.0).max(scale.lo);
        chart.draw_series(
            c.rows
                .iter()
                .zip(&values)
                .enumerate()
                .filter_map(|(i, (r, v))| {
                    let color = if failed(r) { RED_ } else { BLUE_ };
                    Some(Rectangle::new(
                        [(base, row(i) - 0.35), (scale.place((*v)?), row(i) + 0.35)],
                        color.mix(0.8).filled(),
                    ))
                }),
        )?;
        chart.draw_series(
            c.rows
                .iter()
                .zip(&values)
                .enumerate()
                .filter_map(|(i, (r, v))| {
                    let v = (*v)?;
                    failed(r).then(|| Cross::new((scale.place(v), row(i)), 5, RED_.stroke_width(2)))
                }),
        )?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::compare::Value;
    use super::*;

    /// A case of `controller` with only the carry tip error measured (m).
    fn case(controller: ControllerChoice, carry: Option<f64>, ok: bool) -> Row {
        let mut r = Row::error(0, 1, controller, Vec::new(), 0, String::new());
        r.status = if ok { RowStatus::Ok } else { RowStatus::Failed };
        r.max_carry_tip_error_m = carry;
        r
    }

    fn grid(rows: Vec<Row>) -> Comparison {
        Comparison {
            script: "t.task".into(),
            names: Vec::new(),
            drawn: Vec::new(),
            units: Default::default(),
            rows,
            summary: Vec::new(),
        }
    }

    /// Every text of the SVG, trimmed.
    fn texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let body = &t[t.find('>')? + 1..];
                Some(body[..body.find("</text>")?].trim().to_string())
            })
            .collect()
    }

    fn vss_cases(carry_mm: &[f64]) -> Comparison {
        grid(
            carry_mm
                .iter()
                .map(|v| case(ControllerChoice::Vss, Some(v * 1e-3), true))
                .collect(),
        )
    }

    #[test]
    fn a_figure_that_spans_decades_is_drawn_on_a_log_axis_ticked_per_decade() {
        let t = texts(&chart(&vss_cases(&[0.02, 0.05, 0.3, 2.0, 8.0])));
        assert!(t.iter().any(|t| t == "carry tip error (mm, log)"), "{t:?}");
        for tick in ["0.01", "0.1", "1", "10"] {
            assert!(t.iter().any(|t| t == tick), "no tick {tick}: {t:?}");
        }
    }

    #[test]
    fn a_figure_within_a_decade_is_drawn_on_a_linear_axis() {
        let t = texts(&chart(&vss_cases(&[1.0, 2.0, 3.0, 4.0, 5.0])));
        assert!(t.iter().any(|t| t == "carry tip error (mm)"), "{t:?}");
        assert!(!t.iter().any(|t| t.contains("log")), "{t:?}");
        for tick in ["0", "2", "4"] {
            assert!(t.iter().any(|t| t == tick), "no tick {tick}: {t:?}");
        }
        assert!(!t.iter().any(|t| t == "0.01" || t == "10"), "{t:?}");
    }

    /// The strokes of the red crosses (two lines each).
    fn red_lines(svg: &str) -> usize {
        svg.split("<line")
            .skip(1)
            .filter(|l| l[..l.find("/>").unwrap_or(l.len())].contains("stroke=\"#D62728\""))
            .count()
    }

    #[test]
    fn failed_cases_are_red_crosses_counted_in_the_title() {
        let mut rows: Vec<Row> = (1..=5)
            .map(|k| case(ControllerChoice::Vss, Some(k as f64 * 1e-3), true))
            .collect();
        rows[1].status = RowStatus::Failed;
        rows[3].status = RowStatus::Error;
        let svg = chart(&grid(rows.clone()));
        assert!(
            texts(&svg)[0].contains("5 cases, 2 failed"),
            "{:?}",
            texts(&svg)[0]
        );
        // Two crosses on the one panel whose figure they measured.
        assert_eq!(red_lines(&svg), 4);
        assert_eq!(svg.matches("<circle").count(), 3);
        for r in &mut rows {
            r.status = RowStatus::Ok;
        }
        let svg = chart(&grid(rows));
        assert!(texts(&svg)[0].contains("5 cases, 0 failed"));
        assert_eq!(red_lines(&svg), 0);
    }

    #[test]
    fn an_absent_figure_draws_no_point() {
        let mut c = vss_cases(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(chart(&c).matches("<circle").count(), 4);
        c.rows[2].max_carry_tip_error_m = None;
        let svg = chart(&c);
        assert_eq!(svg.matches("<circle").count(), 3);
        assert!(
            texts(&svg)
                .iter()
                .any(|t| t == "carry tip error, 1 not measured")
        );
    }

    #[test]
    fn every_varied_parameter_is_named_on_an_axis_with_its_unit() {
        let mut c = vss_cases(&[1.0, 2.0, 3.0, 4.0]);
        c.names = vec!["crate.mass".into(), "vss.margin".into(), "pd.force".into()];
        c.drawn = vec!["left.m1".into(), "control.delay".into()];
        c.units = [
            ("crate.mass", "kg"),
            ("left.m1", "kg"),
            ("control.delay", "s"),
        ]
        .iter()
        .map(|(n, u)| (n.to_string(), u.to_string()))
        .collect();
        let value = |name: &str, v: Option<f64>| Value {
            name: name.into(),
            text: String::new(),
            value: v,
        };
        for (k, r) in c.rows.iter_mut().enumerate() {
            let k = k as f64;
            r.set = vec![
                value("crate.mass", Some(0.5 + k)),
                value("vss.margin", Some(0.1 * k)),
                value("pd.force", None),
            ];
            r.drawn = vec![
                value("left.m1", Some(3.0 + k)),
                value("control.delay", Some(0.0)),
            ];
        }
        let t = texts(&chart(&c));
        for name in ["crate.mass (kg)", "vss.margin", "left.m1 (kg)"] {
            // One panel per main figure.
            assert_eq!(
                t.iter().filter(|t| *t == name).count(),
                MAIN.len(),
                "{name}: {t:?}"
            );
        }
        // A setting that does not vary, or is a word, has no panel.
        assert!(
            !t.iter()
                .any(|t| t.starts_with("control.delay") || t.starts_with("pd.force"))
        );
    }

    #[test]
    fn a_one_case_grid_keeps_its_bars_with_the_log_rule_and_failures_marked() {
        let mut rows: Vec<Row> = [
            (ControllerChoice::Vss, 0.02),
            (ControllerChoice::Pd, 0.4),
            (ControllerChoice::ComputedTorque, 160.0),
        ]
        .iter()
        .map(|(k, mm)| {
            let mut r = case(*k, None, true);
            r.final_object_error_m = Some(mm * 1e-3);
            r
        })
        .collect();
        rows[2].status = RowStatus::Failed;
        let svg = chart(&grid(rows));
        let t = texts(&svg);
        assert!(t[0].starts_with("Final object error and chattering per case"));
        assert!(t[0].contains("3 cases, 1 failed"), "{:?}", t[0]);
        assert!(
            t.iter().any(|t| t == "final object error (mm, log)"),
            "{t:?}"
        );
        for tick in ["0.01", "1", "100", "1000"] {
            assert!(t.iter().any(|t| t == tick), "no tick {tick}: {t:?}");
        }
        assert_eq!(red_lines(&svg), 2);
        assert!(t.iter().any(|t| t == "chattering, 3 not measured"), "{t:?}");
    }
}
