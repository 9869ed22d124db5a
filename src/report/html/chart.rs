//! The time plots as the page's script draws them: each figure's panels as
//! JSON for the vendored uPlot (MIT, `vendor/`), the phases shared by all.
//! The data are the same [`TimeFigure`]s the SVG files are drawn from; per
//! panel the curves are put on one time grid (the union of their thinned
//! points), each curve read on the straight line between its own points, so
//! that the hover shows every curve's value and a curve's extremes stay
//! where [`super::data::thin`] put them.

use serde::Serialize;

use super::plots::{PhaseSpan, TimeFigure};

/// The page's plot data: the phases and every time figure.
#[derive(Serialize)]
pub struct Charts {
    /// The end of the time axis, s.
    pub end: f64,
    pub phases: Vec<PhaseJson>,
    pub charts: Vec<ChartJson>,
}

#[derive(Serialize)]
pub struct PhaseJson {
    name: &'static str,
    start: f64,
    end: f64,
}

#[derive(Serialize)]
pub struct ChartJson {
    /// The figure's id: its SVG file's name without `.svg`.
    pub id: String,
    cols: usize,
    panels: Vec<PanelJson>,
}

#[derive(Serialize)]
struct PanelJson {
    title: String,
    unit: &'static str,
    t: Vec<f64>,
    series: Vec<SeriesJson>,
    band: Option<BandJson>,
    limit: Option<f64>,
}

#[derive(Serialize)]
struct SeriesJson {
    label: &'static str,
    color: String,
    dash: bool,
    /// At each time of the panel's grid; `null` outside the curve or in a
    /// gap of it.
    y: Vec<Option<f64>>,
}

#[derive(Serialize)]
struct BandJson {
    label: &'static str,
    color: String,
    t: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// `v` to four significant digits (what a plot can show), so that the page
/// stays small.
fn round(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    format!("{v:.3e}").parse().unwrap_or(v)
}

/// `points`' value at `t` on the straight line between its points: `None`
/// before the first, after the last, or next to a gap (a NaN point).
fn at(points: &[(f64, f64)], t: f64) -> Option<f64> {
    let i = points.partition_point(|p| p.0 < t);
    let b = points.get(i)?;
    if b.0 == t {
        return b.1.is_finite().then_some(b.1);
    }
    let a = points.get(i.checked_sub(1)?)?;
    if !(a.1.is_finite() && b.1.is_finite()) {
        return None;
    }
    Some(a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0))
}

impl Charts {
    pub fn new(phases: &[PhaseSpan], end: f64) -> Charts {
        Charts {
            end,
            phases: phases
                .iter()
                .map(|p| PhaseJson {
                    name: p.name,
                    start: p.start,
                    end: p.end,
                })
                .collect(),
            charts: Vec::new(),
        }
    }

    /// Adds `figure` under `id`.
    pub fn push(&mut self, id: &str, figure: &TimeFigure) {
        let panels = figure
            .panels
            .iter()
            .map(|p| {
                let mut t: Vec<f64> = p
                    .curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|q| q.0))
                    .collect();
                t.sort_by(f64::total_cmp);
                t.dedup();
                PanelJson {
                    title: p.title.clone(),
                    unit: p.unit,
                    series: p
                        .curves
                        .iter()
                        .map(|c| SeriesJson {
                            label: c.label,
                            color: hex(c.color),
                            dash: c.dashed,
                            y: t.iter().map(|&x| at(&c.points, x).map(round)).collect(),
                        })
                        .collect(),
                    t: t.into_iter().map(round).collect(),
                    band: p.band.as_ref().map(|b| BandJson {
                        label: b.label,
                        color: hex(b.color),
                        t: b.points.iter().map(|q| q.0).collect(),
                        lo: b.points.iter().map(|q| q.1).collect(),
                        hi: b.points.iter().map(|q| q.2).collect(),
                    }),
                    limit: p.limit,
                }
            })
            .collect();
        self.charts.push(ChartJson {
            id: id.to_string(),
            cols: figure.cols,
            panels,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_is_read_on_its_lines_and_not_across_its_gaps() {
        let p = [
            (0.0, 0.0),
            (2.0, 4.0),
            (3.0, f64::NAN),
            (5.0, 1.0),
            (6.0, 2.0),
        ];
        assert_eq!(at(&p, -1.0), None);
        assert_eq!(at(&p, 0.0), Some(0.0));
        assert_eq!(at(&p, 1.0), Some(2.0));
        assert_eq!(at(&p, 2.0), Some(4.0));
        assert_eq!(at(&p, 2.5), None);
        assert_eq!(at(&p, 4.0), None);
        assert_eq!(at(&p, 5.5), Some(1.5));
        assert_eq!(at(&p, 7.0), None);
        assert_eq!(round(0.000_123_456), 0.000_123_5);
        assert_eq!(round(-98_765.4), -98_770.0);
    }
}
