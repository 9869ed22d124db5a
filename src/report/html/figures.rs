//! The figures of the pages: each link's angle against its reference model,
//! the sliding surfaces with their layers, the torques with their limits,
//! the squeeze against its profile, the object's pose error, the workspace.

use super::data::Motion;
use super::plots::{self, Band, Curve, Panel, TimeFigure};
use super::*;
use crate::robot::{LinkId, LinkIndex, Links};

fn link_panels(
    motion: &Motion,
    unit: &'static str,
    mut curves: impl FnMut(LinkId) -> Vec<Curve>,
    mut band: impl FnMut(LinkId) -> Option<Band>,
    mut limit: impl FnMut(LinkId) -> Option<f64>,
) -> Vec<Panel> {
    let _ = motion;
    // Left arm in the first column, right in the second.
    LinkIndex::ALL
        .into_iter()
        .flat_map(|i| ArmSide::BOTH.map(|arm| LinkId::new(arm, i)))
        .map(|l| Panel {
            title: l.to_string(),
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
pub(super) fn run_figures(
    page: &RunPage,
    scenery: &data::Scenery,
    motion: &Motion,
) -> Vec<(&'static str, &'static str, String)> {
    let plan = page.plan;
    let phases = phase_spans(plan);
    let end = motion
        .time
        .last()
        .copied()
        .unwrap_or(0.0)
        .max(plan.duration());
    let t = motion.time;
    let mut out = Vec::new();
    let joints = TimeFigure {
        title: "Link angles θ against the reference-model state x̂".into(),
        cols: 2,
        panels: link_panels(
            motion,
            "angle (rad)",
            |l| {
                vec![
                    Curve {
                        label: "θ measured",
                        color: plots::BLUE_,
                        dashed: false,
                        points: data::thin(t, |k| motion.theta(k, l)),
                    },
                    Curve {
                        label: "x̂ reference model",
                        color: plots::ORANGE_,
                        dashed: true,
                        points: data::thin(t, |k| motion.model(k, l)),
                    },
                ]
            },
            |_| None,
            |_| None,
        ),
    };
    out.push((
        "joints.svg",
        "Link angles against the reference model",
        plots::time_figure(&joints, &phases, end),
    ));
    let sigma = TimeFigure {
        title: "Sliding surfaces σ_i with the boundary layer ±φ_i".into(),
        cols: 2,
        panels: link_panels(
            motion,
            "σ (rad/s)",
            |l| {
                vec![Curve {
                    label: "σ",
                    color: plots::BLUE_,
                    dashed: false,
                    points: data::thin(t, |k| motion.sigma(k, l)),
                }]
            },
            // The layer each controller used, as the trace recorded it.
            |l| {
                data::boundary_band(motion, l).map(|points| Band {
                    label: "boundary layer ±φ",
                    color: plots::ORANGE_,
                    points,
                })
            },
            |_| None,
        ),
    };
    out.push((
        "sigma.svg",
        "Sliding surfaces and the boundary layer",
        plots::time_figure(&sigma, &phases, end),
    ));
    let torques = torque_figure(
        "Joint torques with their limits",
        motion,
        page.robot,
        Some(plan),
    );
    out.push((
        "torques.svg",
        "Joint torques",
        plots::time_figure(&torques, &phases, end),
    ));
    out.push((
        "squeeze.svg",
        "Squeeze force",
        plots::time_figure(&squeeze_figure(motion, plan), &phases, end),
    ));
    out.push((
        "pose_error.svg",
        "Object pose error",
        plots::time_figure(&pose_error_figure(motion, plan), &phases, end),
    ));
    let scene = workspace_scene(page.program, scenery, page.robot, plan, Some(motion));
    out.push((
        "workspace.svg",
        "Workspace",
        plots::workspace(
            &scene,
            "Workspace: both arms at every phase boundary, the tip paths",
        ),
    ));
    out
}

/// Joint torques against their limits; a run's with the planned ones.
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
            motion,
            "torque (N·m)",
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

fn squeeze_figure(motion: &Motion, plan: &Plan) -> TimeFigure {
    let t = motion.time;
    let which = if motion.is_run() {
        "measured"
    } else {
        "planned"
    };
    TimeFigure {
        title: format!("Squeeze force at both tips ({which}) against the script's profile"),
        cols: 1,
        panels: vec![Panel {
            title: "force on each tip".into(),
            unit: "force (N)",
            curves: vec![
                Curve {
                    label: "|F| left tip",
                    color: plots::BLUE_,
                    dashed: false,
                    points: data::thin(t, |k| motion.force(k, ArmSide::Left).norm()),
                },
                Curve {
                    label: "|F| right tip",
                    color: plots::GREEN_,
                    dashed: false,
                    points: data::thin(t, |k| motion.force(k, ArmSide::Right).norm()),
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
        }],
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

pub(super) fn plan_figures(
    page: &PlanPage,
    scenery: &data::Scenery,
) -> Vec<(&'static str, &'static str, String)> {
    let plan = page.plan;
    let motion = Motion::of_plan(plan);
    let phases = phase_spans(plan);
    let end = plan.duration();
    let t = motion.time;
    let mut out = Vec::new();
    let scene = workspace_scene(page.program, scenery, page.robot, plan, None);
    out.push((
        "workspace.svg",
        "Workspace",
        plots::workspace(
            &scene,
            "Workspace: both arms at every phase boundary, the planned tip paths",
        ),
    ));
    let joints = TimeFigure {
        title: "Planned link angles θ and reference inputs r".into(),
        cols: 2,
        panels: link_panels(
            &motion,
            "angle (rad)",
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
    out.push((
        "plan_joints.svg",
        "Planned link angles",
        plots::time_figure(&joints, &phases, end),
    ));
    let torques = torque_figure(
        "Planned joint torques with their limits",
        &motion,
        page.robot,
        None,
    );
    out.push((
        "plan_torques.svg",
        "Planned joint torques",
        plots::time_figure(&torques, &phases, end),
    ));
    out.push((
        "plan_squeeze.svg",
        "Planned squeeze force",
        plots::time_figure(&squeeze_figure(&motion, plan), &phases, end),
    ));
    out
}
