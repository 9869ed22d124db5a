//! The figures, drawn as SVG with plotters: time plots of panels sharing
//! the phases (shaded and named on every panel), and the workspace picture.

use plotters::prelude::*;

type Drawn = Result<(), Box<dyn std::error::Error>>;

pub const BLUE_: RGBColor = RGBColor(31, 119, 180);
pub const ORANGE_: RGBColor = RGBColor(255, 127, 14);
pub const GREEN_: RGBColor = RGBColor(44, 160, 44);
pub const RED_: RGBColor = RGBColor(214, 39, 40);
pub const GREY_: RGBColor = RGBColor(120, 120, 120);

/// One curve of a panel.
pub struct Curve {
    pub label: &'static str,
    pub color: RGBColor,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

/// A shaded band (a boundary layer) around zero or between two curves.
pub struct Band {
    pub label: &'static str,
    pub color: RGBColor,
    /// (t, low, high).
    pub points: Vec<(f64, f64, f64)>,
}

/// One panel of a time plot.
pub struct Panel {
    pub title: String,
    /// The y axis' name with its unit.
    pub unit: &'static str,
    pub curves: Vec<Curve>,
    pub band: Option<Band>,
    /// Horizontal lines at ±limit (torque limits).
    pub limit: Option<f64>,
}

/// A phase as the time plots shade it.
pub struct PhaseSpan {
    pub name: &'static str,
    pub start: f64,
    pub end: f64,
}

/// A time plot: panels in `cols` columns.
pub struct TimeFigure {
    pub title: String,
    pub cols: usize,
    pub panels: Vec<Panel>,
}

fn y_range(panel: &Panel) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut add = |v: f64| {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    for c in &panel.curves {
        for &(_, y) in &c.points {
            add(y);
        }
    }
    if let Some(b) = &panel.band {
        for &(_, l, h) in &b.points {
            add(l);
            add(h);
        }
    }
    // The limits only when the curves come near them: a signal far below
    // its limit is drawn at its own scale (the title gives the margin).
    let reach = lo.abs().max(hi.abs());
    if let Some(l) = panel.limit.filter(|&l| reach >= 0.5 * l) {
        lo = lo.min(-l * 1.05);
        hi = hi.max(l * 1.05);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-9 * lo.abs().max(1.0)).max(1e-12);
    (lo - 0.08 * span, hi + 0.26 * span)
}

/// Draws `figure` over the time `end` s with `phases` shaded; SVG text.
pub fn time_figure(figure: &TimeFigure, phases: &[PhaseSpan], end: f64) -> String {
    let rows = figure.panels.len().div_ceil(figure.cols.max(1)).max(1);
    let size = ((460 * figure.cols.max(1)) as u32, (40 + 240 * rows) as u32);
    let mut svg = String::new();
    if let Err(e) = draw_time(&mut svg, size, figure, phases, end, rows) {
        return error_svg(&e.to_string());
    }
    svg
}

fn draw_time(
    svg: &mut String,
    size: (u32, u32),
    figure: &TimeFigure,
    phases: &[PhaseSpan],
    end: f64,
    rows: usize,
) -> Drawn {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&figure.title, ("sans-serif", 18))?;
    let end = if end > 0.0 { end } else { 1.0 };
    for (area, panel) in root
        .split_evenly((rows, figure.cols.max(1)))
        .iter()
        .zip(&figure.panels)
    {
        let (y0, y1) = y_range(panel);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(62)
            .build_cartesian_2d(0.0..end, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(panel.unit)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .x_labels(8)
            .y_labels(6)
            .draw()?;
        chart.draw_series(phases.iter().enumerate().filter(|(i, _)| i % 2 == 1).map(
            |(_, p)| {
                Rectangle::new(
                    [(p.start, y0), (p.end, y1)],
                    RGBColor(0, 0, 0).mix(0.06).filled(),
                )
            },
        ))?;
        // Names on up to three rows, each where it does not overlap the
        // one before it on its row; a phase too short for any row is shaded
        // but not named (the page's hover names it).
        let width_px = area.dim_in_pixel().0 as f64 - 78.0;
        let per_s = width_px / end;
        let mut row_end = [f64::NEG_INFINITY; 3];
        let mut names = Vec::new();
        for p in phases {
            let x = p.start * per_s + 3.0;
            let Some(row) = row_end.iter().position(|&e| e < x) else {
                continue;
            };
            row_end[row] = x + 7.0 * p.name.len() as f64 + 6.0;
            let y = y1 - (0.02 + 0.07 * row as f64) * (y1 - y0);
            names.push(Text::new(
                p.name,
                (p.start + 3.0 / per_s, y),
                ("sans-serif", 12).into_font().color(&GREY_),
            ));
        }
        chart.draw_series(names)?;
        if let Some(b) = &panel.band {
            let mut ring: Vec<(f64, f64)> = b.points.iter().map(|&(t, _, h)| (t, h)).collect();
            ring.extend(b.points.iter().rev().map(|&(t, l, _)| (t, l)));
            let color = b.color;
            chart
                .draw_series(std::iter::once(Polygon::new(
                    ring,
                    color.mix(0.25).filled(),
                )))?
                .label(b.label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 16, y + 4)], color.mix(0.25).filled())
                });
        }
        if let Some(l) = panel.limit {
            for y in [l, -l].into_iter().filter(|y| (y0..=y1).contains(y)) {
                chart.draw_series(LineSeries::new([(0.0, y), (end, y)], RED_.stroke_width(1)))?;
            }
        }
        for c in &panel.curves {
            let color = c.color;
            // A NaN point is a gap: each stretch between gaps is its own line.
            for (i, stretch) in c.points.split(|p| p.1.is_nan()).enumerate() {
                let series = if c.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        stretch.iter().copied(),
                        6,
                        4,
                        color.stroke_width(2),
                    ))?
                } else {
                    chart.draw_series(LineSeries::new(
                        stretch.iter().copied(),
                        color.stroke_width(1),
                    ))?
                };
                if i == 0 {
                    series.label(c.label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                    });
                }
            }
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present()?;
    Ok(())
}

/// The workspace picture's content, in metres.
pub struct Scene {
    pub bounds: [f64; 4],
    /// Fixture boxes (min, max).
    pub fixtures: Vec<((f64, f64), (f64, f64))>,
    /// Objects where they start (dashed) and where the plan puts them.
    pub objects_start: Vec<Vec<(f64, f64)>>,
    pub objects_end: Vec<Vec<(f64, f64)>>,
    /// Both arms (joints and tip) at each phase boundary.
    pub arms: Vec<[Vec<(f64, f64)>; 2]>,
    /// Tip paths: planned (dashed) and, for a run, as run.
    pub planned_tips: [Vec<(f64, f64)>; 2],
    pub run_tips: Option<[Vec<(f64, f64)>; 2]>,
}

pub fn workspace(scene: &Scene, title: &str) -> String {
    let [x0, x1, y0, y1] = scene.bounds;
    // Equal scales on both axes.
    let width = 820u32;
    let plot_w = width as f64 - 100.0;
    let height = ((plot_w * (y1 - y0) / (x1 - x0)) + 110.0).clamp(300.0, 1000.0) as u32;
    let mut svg = String::new();
    if let Err(e) = draw_workspace(&mut svg, (width, height), scene, title, [x0, x1, y0, y1]) {
        return error_svg(&e.to_string());
    }
    svg
}

fn draw_workspace(
    svg: &mut String,
    size: (u32, u32),
    scene: &Scene,
    title: &str,
    b: [f64; 4],
) -> Drawn {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(b[0]..b[1], b[2]..b[3])?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(230, 230, 230))
        .draw()?;
    chart
        .draw_series(
            scene
                .fixtures
                .iter()
                .map(|&(lo, hi)| Rectangle::new([lo, hi], RGBColor(160, 160, 160).filled())),
        )?
        .label("fixtures")
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 4), (x + 16, y + 4)],
                RGBColor(160, 160, 160).filled(),
            )
        });
    for (i, o) in scene.objects_start.iter().enumerate() {
        let mut ring = o.clone();
        ring.extend(o.first().copied());
        let s = chart.draw_series(DashedLineSeries::new(ring, 5, 3, ORANGE_.stroke_width(2)))?;
        if i == 0 {
            s.label("object at start").legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], ORANGE_.stroke_width(2))
            });
        }
    }
    for (i, o) in scene.objects_end.iter().enumerate() {
        let s = chart.draw_series(std::iter::once(Polygon::new(
            o.clone(),
            ORANGE_.mix(0.35).filled(),
        )))?;
        if i == 0 {
            s.label("object at the end of the plan").legend(|(x, y)| {
                Rectangle::new([(x, y - 4), (x + 16, y + 4)], ORANGE_.mix(0.35).filled())
            });
        }
    }
    let n = scene.arms.len().max(1);
    for (i, arms) in scene.arms.iter().enumerate() {
        let shade = 0.25 + 0.75 * (i as f64 + 1.0) / n as f64;
        for (a, points) in arms.iter().enumerate() {
            let color = if a == 0 { BLUE_ } else { GREEN_ };
            chart.draw_series(LineSeries::new(
                points.iter().copied(),
                color.mix(shade).stroke_width(2),
            ))?;
            chart.draw_series(
                points
                    .iter()
                    .map(|&p| Circle::new(p, 2, color.mix(shade).filled())),
            )?;
        }
    }
    for (a, path) in scene.planned_tips.iter().enumerate() {
        let color = if a == 0 { BLUE_ } else { GREEN_ };
        let s = chart.draw_series(DashedLineSeries::new(
            path.iter().copied(),
            4,
            3,
            color.stroke_width(1),
        ))?;
        s.label(if a == 0 {
            "left tip, planned"
        } else {
            "right tip, planned"
        })
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
    }
    if let Some(run) = &scene.run_tips {
        for (a, path) in run.iter().enumerate() {
            let color = if a == 0 { BLUE_ } else { GREEN_ };
            let s = chart.draw_series(LineSeries::new(
                path.iter().copied(),
                RED_.mix(0.8).stroke_width(1),
            ))?;
            if a == 0 {
                s.label("tips as run").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], RED_.stroke_width(2))
                });
            }
            let _ = color;
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

fn error_svg(message: &str) -> String {
    maud::html! {
        svg xmlns="http://www.w3.org/2000/svg" width="400" height="40" {
            text x="4" y="24" { "the figure could not be drawn: " (message) }
        }
    }
    .into_string()
}

/// The legend of a chart, in one style everywhere.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    position: SeriesLabelPosition,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .label_font(("sans-serif", 12))
        .draw()
}
