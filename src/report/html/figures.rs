//! The figures of the pages: each link's tracking error, the sliding
//! surfaces in units of their boundary layers, the torques against the plan
//! with their limits, the squeeze against its profile, the object's pose
//! error, the workspace. Each time figure is drawn twice from one
//! [`TimeFigure`]: as an SVG file (plotters) and as the page's interactive
//! plot ([`Charts`]).

use super::chart::Charts;
use super::data::Motion;
use super::plots::{self, Band, Curve, Panel, TimeFigure};
use super::*;
use crate::robot::{LinkId, LinkIndex, Links};

/// One figure: its file, its caption, its SVG; `interactive` when the page
/// draws it from [`Figures::charts`] rather than inline.
pub(super) struct Figure {
    pub name: &'static str,
    pub caption: &'static str,
    pub svg: String,
    pub interactive: bool,
}

/// A page's figures, in the order of the page.
pub(super) struct Figures {
    pub list: Vec<Figure>,
    pub charts: Charts,
    phases: Vec<PhaseSpan>,
    end: f64,
}

impl Figures {
    fn new(plan: &Plan, end: f64) -> Figures {
        let phases = phase_spans(plan);
        Figures {
            list: Vec::new(),
            charts: Charts::new(&phases, end),
            phases,
            end,
        }
    }

    pub fn empty() -> Figures {
        Figures {
            list: Vec::new(),
            charts: Charts::new(&[], 0.0),
            phases: Vec::new(),
            end: 0.0,
        }
    }

    fn time(&mut self, name: &'static str, caption: &'static str, figure: &TimeFigure) {
        self.charts.push(name.trim_end_matches(".svg"), figure);
        self.list.push(Figure {
            name,
            caption,
            svg: plots::time_figure(figure, &self.phases, self.end),
            interactive: true,
        });
    }

    fn picture(&mut self, name: &'static str, caption: &'static str, svg: String) {
        self.list.push(Figure {
            name,
            caption,
            svg,
            interactive: false,
        });
    }
}

fn link_panels(
    unit: &'static str,
    mut title: impl FnMut(LinkId) -> String,
    mut curves: impl FnMut(LinkId) -> Vec<Curve>,
    mut band: impl FnMut(LinkId) -> Option<Band>,
    mut limit: impl FnMut(LinkId) -> Option<f64>,
) -> Vec<Panel> {
    // Left arm in the first column, right in the second.
    LinkIndex::ALL
        .into_iter()
        .flat_map(|i| ArmSide::BOTH.map(|arm| LinkId::new(arm, i)))
        .map(|l| Panel {
            title: title(l),
            unit,
            curves: curves(l),
            band: band(l),
            limit: limit(l),
        })
        .collect()
}

fn torque_limits(robot: &Robot) -> Links<f64> {
    Links::from_arms(models(robot).map(|m| m.torque_limits()))
}

/// The run's figures, in the order of the page.
pub(super) fn run_figures(page: &RunPage, scenery: &data::Scenery, motion: &Motion) -> Figures {
    let plan = page.plan;
    let end = motion
        .time
        .last()
        .copied()
        .unwrap_or(0.0)
        .max(plan.duration());
    let t = motion.time;
    let mut out = Figures::new(plan, end);
    let joints = TimeFigure {
        title: "Tracking error per link: the plan's angle and the reference model's state less the measured angle".into(),
        cols: 2,
        panels: link_panels(
            "error (mrad)",
            |l| l.to_string(),
            |l| {
                vec![
                    Curve {
                        label: "θ_plan − θ",
                        color: plots::BLUE_,
                        dashed: false,
                        points: data::thin(t, |k| {
                            1e3 * (data::planned_theta(plan, k, l) - motion.theta(k, l))
                        }),
                    },
                    Curve {
                        label: "x̂ − θ",
                        color: plots::ORANGE_,
                        dashed: true,
                        points: data::thin(t, |k| 1e3 * (motion.model(k, l) - motion.theta(k, l))),
                    },
                ]
            },
            |_| None,
            |_| None,
        ),
    };
    out.time("joints.svg", "Tracking error per link", &joints);
    out.time(
        "sigma.svg",
        "Sliding surfaces in units of the boundary layer",
        &sigma_figure(motion),
    );
    let torques = torque_figure(
        "Joint torques against the plan, with their limits",
        motion,
        page.robot,
        Some(plan),
    );
    out.time("torques.svg", "Joint torques", &torques);
    out.time(
        "squeeze.svg",
        "Squeeze force",
        &squeeze_figure(motion, plan),
    );
    out.time(
        "pose_error.svg",
        "Object pose error",
        &pose_error_figure(motion, plan),
    );
    let scene = workspace_scene(page.program, scenery, page.robot, plan, Some(motion));
    out.picture(
        "workspace.svg",
        "Workspace",
        plots::workspace(
            &scene,
            "Workspace: both arms at every phase boundary, the tip paths",
        ),
    );
    out
}

/// σ/φ of each link: inside ±1 the law is smooth, outside it switches. A
/// link without a layer (the baselines, `law literal`, `boundary 0`) has
/// its σ in rad/s.
fn sigma_figure(motion: &Motion) -> TimeFigure {
    let t = motion.time;
    let layered = Links::from_fn(|l| data::has_layer(motion, l));
    let any = layered.values().any(|&b| b);
    TimeFigure {
        title:
            "Sliding surfaces σ_i in units of the boundary layer φ_i (|σ/φ| ≤ 1: inside the layer)"
                .into(),
        cols: 2,
        panels: link_panels(
            if any { "σ/φ" } else { "σ (rad/s)" },
            |l| l.to_string(),
            |l| {
                let inside = layered[l];
                vec![Curve {
                    label: if inside {
                        "σ/φ"
                    } else {
                        "σ (rad/s), no layer"
                    },
                    color: plots::BLUE_,
                    dashed: false,
                    points: data::thin(t, |k| {
                        let (s, phi) = (motion.sigma(k, l), motion.phi(k, l));
                        if !inside {
                            s
                        } else if phi > 0.0 {
                            s / phi
                        } else {
                            f64::NAN
                        }
                    }),
                }]
            },
            |l| {
                layered[l].then(|| Band {
                    label: "boundary layer |σ| ≤ φ",
                    color: plots::ORANGE_,
                    points: vec![
                        (0.0, -1.0, 1.0),
                        (t.last().copied().unwrap_or(0.0), -1.0, 1.0),
                    ],
                })
            },
            |_| None,
        ),
    }
}

/// The largest |value| of `y` over `n` ticks, NaN left out.
fn peak(n: usize, y: impl Fn(usize) -> f64) -> Option<f64> {
    (0..n)
        .map(|k| y(k).abs())
        .filter(|v| v.is_finite())
        .fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

/// Joint torques against their limits; a run's with the planned ones. Each
/// panel's title gives the peak and its margin to the limit.
fn torque_figure(
    title: &str,
    motion: &Motion,
    robot: &Robot,
    planned: Option<&Plan>,
) -> TimeFigure {
    let limits = torque_limits(robot);
    let t = motion.time;
    TimeFigure {
        title: title.into(),
        cols: 2,
        panels: link_panels(
            "torque (N·m)",
            |l| match peak(motion.len(), |k| motion.torque(k, l)) {
                Some(p) => format!(
                    "{l}: peak |τ| {p:.2} of {:.2} N·m, margin {:.0} %",
                    limits[l],
                    100.0 * (1.0 - p / limits[l])
                ),
                None => l.to_string(),
            },
            |l| {
                let mut curves = vec![Curve {
                    label: if planned.is_some() {
                        "applied"
                    } else {
                        "planned"
                    },
                    color: plots::BLUE_,
                    dashed: false,
                    points: data::thin(t, |k| motion.torque(k, l)),
                }];
                if let Some(plan) = planned {
                    curves.push(Curve {
                        label: "planned",
                        color: plots::GREY_,
                        dashed: true,
                        points: data::thin(&plan.samples.time, |k| {
                            plan.samples.arms[l.arm].torque[k][l.index]
                        }),
                    });
                }
                curves
            },
            |_| None,
            |l| Some(limits[l]),
        ),
    }
}

/// The squeeze at both tips against the script's profile, and each tip's
/// error against it.
fn squeeze_figure(motion: &Motion, plan: &Plan) -> TimeFigure {
    let t = motion.time;
    let which = if motion.is_run() {
        "measured"
    } else {
        "planned"
    };
    let tip = |side: ArmSide| move |k: usize| motion.force(k, side).norm();
    let error = |side: ArmSide| move |k: usize| tip(side)(k) - data::planned_squeeze(plan, k);
    TimeFigure {
        title: format!("Squeeze force at both tips ({which}) against the script's profile"),
        cols: 2,
        panels: vec![
            Panel {
                title: "force on each tip".into(),
                unit: "force (N)",
                curves: vec![
                    Curve {
                        label: "|F| left tip",
                        color: plots::BLUE_,
                        dashed: false,
                        points: data::thin(t, tip(ArmSide::Left)),
                    },
                    Curve {
                        label: "|F| right tip",
                        color: plots::GREEN_,
                        dashed: false,
                        points: data::thin(t, tip(ArmSide::Right)),
                    },
                    Curve {
                        label: "profile",
                        color: RGB_BLACK,
                        dashed: true,
                        points: data::thin(&plan.samples.time, |k| data::planned_squeeze(plan, k)),
                    },
                ],
                band: None,
                limit: None,
            },
            Panel {
                title: "error against the profile".into(),
                unit: "|F| − profile (N)",
                curves: vec![
                    Curve {
                        label: "left tip",
                        color: plots::BLUE_,
                        dashed: false,
                        points: data::thin(t, error(ArmSide::Left)),
                    },
                    Curve {
                        label: "right tip",
                        color: plots::GREEN_,
                        dashed: false,
                        points: data::thin(t, error(ArmSide::Right)),
                    },
                ],
                band: None,
                limit: None,
            },
        ],
    }
}

const RGB_BLACK: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

fn pose_error_figure(motion: &Motion, plan: &Plan) -> TimeFigure {
    let n = motion.len();
    let mut position = vec![f64::NAN; n];
    let mut angle = vec![f64::NAN; n];
    for k in 0..n {
        let Some(actual) = motion.object(k) else {
            continue;
        };
        let Some((_, want)) =
            data::planned_object(plan, motion.phase[k] as usize, motion.sample(k))
        else {
            continue;
        };
        position[k] = 1e3 * ((actual.x - want.x).powi(2) + (actual.y - want.y).powi(2)).sqrt();
        angle[k] = crate::program::geometry::wrap(actual.z - want.z).to_degrees();
    }
    let t = motion.time;
    TimeFigure {
        title: "Pose error of the held object against the plan".into(),
        cols: 2,
        panels: vec![
            Panel {
                title: "position error".into(),
                unit: "distance (mm)",
                curves: vec![Curve {
                    label: "|p − p_plan|",
                    color: plots::BLUE_,
                    dashed: false,
                    points: data::thin(t, |k| position[k]),
                }],
                band: None,
                limit: None,
            },
            Panel {
                title: "angle error".into(),
                unit: "angle (deg)",
                curves: vec![Curve {
                    label: "ψ − ψ_plan",
                    color: plots::ORANGE_,
                    dashed: false,
                    points: data::thin(t, |k| angle[k]),
                }],
                band: None,
                limit: None,
            },
        ],
    }
}

pub(super) fn plan_figures(page: &PlanPage, scenery: &data::Scenery) -> Figures {
    let plan = page.plan;
    let motion = Motion::of_plan(plan);
    let t = motion.time;
    let mut out = Figures::new(plan, plan.duration());
    let scene = workspace_scene(page.program, scenery, page.robot, plan, None);
    out.picture(
        "workspace.svg",
        "Workspace",
        plots::workspace(
            &scene,
            "Workspace: both arms at every phase boundary, the planned tip paths",
        ),
    );
    let joints = TimeFigure {
        title: "Planned link angles θ and reference inputs r".into(),
        cols: 2,
        panels: link_panels(
            "angle (rad)",
            |l| l.to_string(),
            |l| {
                vec![
                    Curve {
                        label: "θ planned",
                        color: plots::BLUE_,
                        dashed: false,
                        points: data::thin(t, |k| motion.theta(k, l)),
                    },
                    Curve {
                        label: "r reference input",
                        color: plots::ORANGE_,
                        dashed: true,
                        points: data::thin(t, |k| plan.samples.arms[l.arm].reference[k][l.index]),
                    },
                ]
            },
            |_| None,
            |_| None,
        ),
    };
    out.time("plan_joints.svg", "Planned link angles", &joints);
    let torques = torque_figure(
        "Planned joint torques with their limits",
        &motion,
        page.robot,
        None,
    );
    out.time("plan_torques.svg", "Planned joint torques", &torques);
    out.time(
        "plan_squeeze.svg",
        "Planned squeeze force",
        &squeeze_figure(&motion, plan),
    );
    out
}
