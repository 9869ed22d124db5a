//! Properties of plans of the shipped scripts, each checked against
//! something computed another way: the commanded poses, the grasp geometry,
//! finite differences, the forward dynamics, Newton's law for the held
//! object, and the reference model integrated on its own.

mod common;

use common::FiniteMax;
use duet::lang::{Context, check};
use duet::model::ArmModel;
use duet::plan::sample::evaluate;
use duet::plan::{
    Chain, PhaseKind, Plan,
    phases::{TipMotion, support_force},
};
use duet::program::uncertainty::Uncertainty;
use duet::robot::{ArmSide, LinkId, LinkIndex, Robot};
use nalgebra::{Vector2, Vector3};

fn plan_of(name: &str) -> (duet::program::Program, Plan) {
    let path = format!("{}/tasks/{name}.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    let checked = check(&text, Context::default());
    let program = checked.program.expect("the script checks clean");
    let planned = duet::plan::plan(&program, &Robot::dual_planar());
    assert!(planned.issues.is_empty(), "{name}: {:?}", planned.issues);
    (program, planned.plan)
}

/// The checked program of `tests/golden/NAME.task`.
fn golden_program(name: &str) -> duet::program::Program {
    let path = format!("{}/tests/golden/{name}.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    check(&text, Context::default())
        .program
        .expect("the script checks")
}

/// The shipped scripts, by name.
fn scripts() -> Vec<String> {
    let names: Vec<String> = common::shipped_scripts()
        .iter()
        .filter_map(|p| p.file_stem()?.to_str().map(str::to_string))
        .collect();
    assert!(names.len() >= 4, "{names:?}");
    names
}

#[test]
fn tip_paths_start_and_end_on_the_commanded_poses_and_join_up() {
    let robot = Robot::dual_planar();
    let mut worst: f64 = 0.0;
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        // The first phase starts at the home poses.
        let first = evaluate(&plan.phases[0], 0.0, &robot);
        for side in ArmSide::BOTH {
            let home = robot.arm(side).home;
            worst = worst.finite_max((first.tips[side].pose - home).norm());
        }
        for (k, phase) in plan.phases.iter().enumerate() {
            let start = evaluate(phase, 0.0, &robot);
            let end = evaluate(phase, phase.duration(), &robot);
            for side in ArmSide::BOTH {
                if let TipMotion::Free { from, to, .. } = phase.tips[side] {
                    let from = Vector3::new(from.x, from.y, from.phi);
                    let to = Vector3::new(to.x, to.y, to.phi);
                    worst = worst.finite_max((start.tips[side].pose - from).norm());
                    worst = worst.finite_max((end.tips[side].pose - to).norm());
                }
            }
            if let (Some(o), Some((p0, ..)), Some((p1, ..))) =
                (phase.object, start.object, end.object)
            {
                let from = Vector3::new(o.from.position.x, o.from.position.y, o.from.angle);
                let to = Vector3::new(o.to.position.x, o.to.position.y, o.to.angle);
                worst = worst
                    .finite_max((p0 - from).norm())
                    .finite_max((p1 - to).norm());
            }
            // Where one phase ends the next begins, position and velocity.
            if let Some(next) = plan.phases.get(k + 1) {
                let n = evaluate(next, 0.0, &robot);
                for side in ArmSide::BOTH {
                    let gap = (end.tips[side].pose - n.tips[side].pose).norm();
                    assert!(
                        gap < 1e-9,
                        "{name}: tips jump by {gap} m between phases {k} and {}",
                        k + 1
                    );
                    let dv = (end.tips[side].vel - n.tips[side].vel).norm();
                    assert!(
                        dv < 1e-9,
                        "{name}: tip velocity jumps by {dv} between phases {k} and {}",
                        k + 1
                    );
                }
            }
        }
    }
    println!("worst distance from a commanded pose: {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn in_a_closed_chain_both_tips_keep_their_grasp_offset() {
    let robot = Robot::dual_planar();
    let k = robot.contact.tip_stiffness;
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        let s = &plan.samples;
        for (k_phase, phase) in plan.phases.iter().enumerate() {
            if phase.chain != Chain::Closed {
                continue;
            }
            let samples: Vec<usize> = (0..s.time.len())
                .filter(|&i| s.phase[i] as usize == k_phase)
                .collect();
            let Some(&first) = samples.first() else {
                continue;
            };
            // The tip-to-tip vector in the object's frame, less the squeeze's
            // pressing in (F/k on each side, along the grasp axis), is fixed.
            let offset = |i: usize| {
                let now = evaluate(phase, s.time[i] - phase.start, &robot);
                let (p, ..) = now.object.expect("a held object");
                let l = Vector2::new(s.arms[0].tip[i][0], s.arms[0].tip[i][1]);
                let r = Vector2::new(s.arms[1].tip[i][0], s.arms[1].tip[i][1]);
                let (sn, cs) = p[2].sin_cos();
                let d = r - l;
                let local = Vector2::new(cs * d.x + sn * d.y, -sn * d.x + cs * d.y);
                let along = local.normalize();
                local + along * (2.0 * s.squeeze[i] / k)
            };
            let reference = offset(first);
            for &i in &samples {
                worst = worst.finite_max((offset(i) - reference).norm());
                checked += 1;
            }
        }
    }
    println!("worst change of the grasp offset: {worst:.2e} m over {checked} samples");
    assert!(
        checked > 1000,
        "only {checked} closed-chain samples were checked"
    );
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn sampled_rates_match_finite_differences_of_the_samples() {
    let (_, plan) = plan_of("rotate_translate");
    let s = &plan.samples;
    let dt = s.dt;
    let mut worst: f64 = 0.0;
    for arm in &s.arms {
        for i in 1..s.time.len() - 1 {
            // Skip samples next to a phase boundary, where the rate's slope changes.
            if s.phase[i - 1] != s.phase[i + 1] {
                continue;
            }
            for j in 0..3 {
                let fd = (arm.theta[i + 1][j] - arm.theta[i - 1][j]) / (2.0 * dt);
                let scale = 1.0 + arm.omega[i][j].abs();
                worst = worst.finite_max((fd - arm.omega[i][j]).abs() / scale);
                let fd2 = (arm.omega[i + 1][j] - arm.omega[i - 1][j]) / (2.0 * dt);
                worst = worst.finite_max(
                    (fd2 - arm.alpha[i][j]).abs() / (10.0 + arm.alpha[i][j].abs()) / 10.0,
                );
            }
        }
    }
    println!("worst relative gap to finite differences: {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn planned_torques_produce_the_planned_accelerations() {
    let robot = Robot::dual_planar();
    let mut worst: f64 = 0.0;
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        for side in ArmSide::BOTH {
            let model = ArmModel::of(&robot, side);
            let t = &plan.samples.arms[side];
            for i in (0..plan.samples.time.len()).step_by(7) {
                let theta = Vector3::from(t.theta[i]);
                let omega = Vector3::from(t.omega[i]);
                let torque = Vector3::from(t.torque[i]);
                let wrench = Vector3::new(t.contact[i][0], t.contact[i][1], 0.0);
                let alpha = model.forward_dynamics(&theta, &omega, &torque, Some(&wrench));
                worst = worst.finite_max((alpha - Vector3::from(t.alpha[i])).norm());
            }
        }
    }
    println!("worst |θ̈(forward dynamics of planned torques) − planned θ̈|: {worst:.2e} rad/s²");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn the_tips_carry_the_held_object_by_newtons_law() {
    let robot = Robot::dual_planar();
    let mut worst: f64 = 0.0;
    let mut worst_moment: f64 = 0.0;
    let mut checked = 0;
    let mut shared = 0;
    for name in scripts() {
        let (program, plan) = plan_of(&name);
        let s = &plan.samples;
        for i in 0..s.time.len() {
            let phase = &plan.phases[s.phase[i] as usize];
            let Some(o) = phase.object.filter(|o| !o.supported) else {
                continue;
            };
            let obj = &program.objects[o.object];
            let now = evaluate(phase, s.time[i] - phase.start, &robot);
            let (p, v, a) = now.object.expect("held");
            // What the support pushes while the object leaves it or settles
            // onto it: the plant's corner springs and dampers.
            let support = o
                .rest
                .iter()
                .flatten()
                .map(|&touch| support_force(touch, p[1], v[1], &robot.contact))
                .fold(0.0, |m, f| m.finite_max(f));
            if support > 0.0 {
                shared += 1;
            }
            // Forces on the object: the tips' (opposite of what the tips
            // feel) at the pad centres, where the plant applies them, the
            // support's and gravity.
            let mut on_object = Vector2::zeros();
            let mut moment = 0.0;
            for arm in &s.arms {
                let f = -Vector2::new(arm.contact[i][0], arm.contact[i][1]);
                let r = Vector2::new(arm.tip[i][0] - p[0], arm.tip[i][1] - p[1]);
                on_object += f;
                moment += r.x * f.y - r.y * f.x;
            }
            let net = on_object + Vector2::new(0.0, support - obj.mass * robot.gravity);
            worst = worst.finite_max((net - Vector2::new(a[0], a[1]) * obj.mass).norm());
            let inertia = obj.mass * (obj.width.powi(2) + obj.height.powi(2)) / 12.0;
            worst_moment = worst_moment.finite_max((moment - inertia * a[2]).abs());
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked} samples of a carried object");
    assert!(
        shared > 10,
        "only {shared} samples where the support shares the load"
    );
    println!("worst force imbalance of the carried object: {worst:.2e} N");
    println!("worst moment imbalance about its centre: {worst_moment:.2e} N·m");
    assert!(worst < 1e-9, "{worst}");
    assert!(worst_moment < 1e-9, "{worst_moment}");
}

/// The weight passes between the support and the tips over time: across a
/// lift's start (the squeeze before it, the object rising off its support)
/// and a place's end (into the unsqueeze), the planned torques change by
/// no more per sample than a quintic's jerk makes them. (A place's
/// touchdown, 25 µm before its end, is an impact of the support's damper,
/// c·v, as in the plant.)
#[test]
fn load_passes_between_support_and_tips_without_a_torque_step() {
    let mut windows = 0;
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        let s = &plan.samples;
        for (k, phase) in plan.phases.iter().enumerate() {
            let Some(o) = phase.object else { continue };
            if o.supported {
                continue;
            }
            let idx: Vec<usize> = (0..s.time.len())
                .filter(|&i| s.phase[i] as usize == k)
                .collect();
            let (first, last) = (idx[0], idx[idx.len() - 1]);
            let mut ranges = Vec::new();
            if o.rest[0].is_some() {
                ranges.push(first.saturating_sub(5)..first + 100);
            }
            if o.rest[1].is_some() {
                ranges.push(last - 5..(last + 5).min(s.time.len() - 1));
            }
            for range in ranges {
                windows += 1;
                for arm in &s.arms {
                    for i in range.clone() {
                        let step = (0..3)
                            .map(|j| (arm.torque[i + 1][j] - arm.torque[i][j]).abs())
                            .fold(0.0, |m, x| m.finite_max(x));
                        assert!(
                            step < 0.15,
                            "{name}: phase {k} ({}) torque step {step} N·m at t = {}",
                            phase.kind,
                            s.time[i + 1]
                        );
                    }
                }
            }
        }
    }
    assert!(windows >= 8, "only {windows} load transfers");
}

/// The planned state of one arm at any time, through the plan's tip paths
/// and the inverse kinematics near a sampled configuration.
/// At a phase boundary `after` picks the phase that starts there.
fn state_at(
    plan: &Plan,
    robot: &Robot,
    side: ArmSide,
    t: f64,
    after: bool,
    near: &Vector3<f64>,
) -> [Vector3<f64>; 3] {
    let k = plan
        .phases
        .iter()
        .position(|p| if after { t < p.end } else { t <= p.end })
        .unwrap_or(plan.phases.len() - 1);
    let phase = &plan.phases[k];
    let tip = evaluate(phase, t - phase.start, robot).tips[side];
    let model = ArmModel::of(robot, side);
    let pose = duet::model::TipPose::new(tip.pose[0], tip.pose[1], tip.pose[2]);
    let theta = model
        .inverse_kinematics_near(&pose, duet::model::Elbow::of(near), near)
        .expect("reachable");
    let lu = model.jacobian(&theta).lu();
    let omega = lu.solve(&tip.vel).expect("regular");
    let alpha = lu
        .solve(&(tip.acc - model.jacobian_dot_omega(&theta, &omega)))
        .expect("regular");
    [theta, omega, alpha]
}

#[test]
fn reference_models_driven_by_r_reproduce_the_planned_angles() {
    let robot = Robot::dual_planar();
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        let m = plan.reference;
        let s = &plan.samples;
        let mut worst: f64 = 0.0;
        for side in ArmSide::BOTH {
            let arm = &s.arms[side];
            // r at any time, from the plan itself.
            let r = |t: f64, after: bool, near: &[f64; 3]| {
                let [th, w, a] = state_at(&plan, &robot, side, t, after, &Vector3::from(*near));
                m.input(&th, &w, &a)
            };
            let mut x: Vec<Vector2<f64>> = (0..3)
                .map(|j| Vector2::new(arm.theta[0][j], arm.omega[0][j]))
                .collect();
            for i in 0..s.time.len() - 1 {
                let t = s.time[i];
                let h = s.time[i + 1] - t;
                if h <= 0.0 {
                    continue;
                }
                // The step's start belongs to the phase that starts there, its
                // end to the phase that ends there: r may jump at a boundary.
                let r0 = r(t, true, &arm.theta[i]);
                let rm = r(t + h / 2.0, true, &arm.theta[i]);
                let r1 = r(t + h, false, &arm.theta[i + 1]);
                for j in 0..3 {
                    // RK4 on x̂' = Â x̂ + B̂ r.
                    let xj = x[j];
                    let k1 = m.rate(&xj, r0[j]);
                    let k2 = m.rate(&(xj + k1 * (h / 2.0)), rm[j]);
                    let k3 = m.rate(&(xj + k2 * (h / 2.0)), rm[j]);
                    let k4 = m.rate(&(xj + k3 * h), r1[j]);
                    x[j] = xj + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
                    worst = worst.finite_max((x[j][0] - arm.theta[i + 1][j]).abs());
                }
            }
        }
        println!("{name}: worst |θ̂ − θ| = {worst:.2e} rad");
        assert!(worst < 1e-6, "{name}: {worst}");
    }
}

#[test]
fn a_still_arm_feels_only_its_own_gravity_as_interaction() {
    let text = "task t {\n  wait 1 s\n}\n";
    let checked = check(text, Context::default());
    let program = checked.program.expect("checks");
    let robot = Robot::dual_planar();
    let planned = duet::plan::plan(&program, &robot);
    let plan = planned.plan;
    for side in ArmSide::BOTH {
        let model = ArmModel::of(&robot, side);
        let t = &plan.samples.arms[side];
        let interaction = plan.unkept(&robot, side).interaction;
        let theta = Vector3::from(t.theta[0]);
        // e_j = −(gravity on θ_j)/M_jj when nothing moves.
        let g = model.bias(&theta, &Vector3::zeros()).gravity;
        let m = model.mass_matrix(&theta);
        for j in LinkIndex::ALL {
            let expected = -g[j] / m[(j.position(), j.position())];
            assert!((interaction[500][j] - expected).abs() < 1e-9);
            let delta = plan.delta[0][LinkId::new(side, j)];
            assert!((delta - (1.0 + plan.margin) * expected.abs()).abs() < 1e-9);
        }
    }
}

#[test]
fn delta_is_the_margined_peak_of_each_phase() {
    let (_, plan) = plan_of("pin_in_hole");
    let s = &plan.samples;
    let robot = Robot::dual_planar();
    let interaction = ArmSide::BOTH.map(|side| plan.unkept(&robot, side).interaction);
    for (k, delta) in plan.delta.iter().enumerate() {
        for (link, &d) in delta.iter() {
            let peak = (0..s.time.len())
                .filter(|&i| s.phase[i] as usize == k)
                .map(|i| interaction[link.arm][i][link.index].abs())
                .fold(0.0, |m, x| m.finite_max(x));
            assert!((d - (1.0 + plan.margin) * peak).abs() < 1e-12);
        }
    }
}

/// The samples' tip velocities and accelerations are the rates of the tip
/// poses, and each object's planned pose is the held object's path while it
/// is carried and stays put otherwise.
#[test]
fn tip_rates_and_object_poses_in_the_samples_are_the_plans() {
    let robot = Robot::dual_planar();
    for name in scripts() {
        let (program, plan) = plan_of(&name);
        let s = &plan.samples;
        let dt = s.dt;
        assert_eq!(s.objects.len(), program.objects.len());
        for (arm, side) in s.arms.iter().zip(ArmSide::BOTH) {
            let rates = plan.unkept(&robot, side);
            for i in 1..s.time.len() - 1 {
                if s.phase[i - 1] != s.phase[i + 1] {
                    continue;
                }
                for j in 0..3 {
                    let fd = (arm.tip[i + 1][j] - arm.tip[i - 1][j]) / (2.0 * dt);
                    let v = rates.tip_velocity[i][j];
                    assert!((fd - v).abs() < 1e-4 * (1.0 + v.abs()), "{name} at {i}");
                    let fd2 =
                        (rates.tip_velocity[i + 1][j] - rates.tip_velocity[i - 1][j]) / (2.0 * dt);
                    let a = rates.tip_acceleration[i][j];
                    assert!(
                        (fd2 - a).abs() < 1e-2 * (1.0 + a.abs()),
                        "{name} at {i}: {fd2} {a}"
                    );
                }
            }
        }
        for i in 0..s.time.len() {
            let phase = &plan.phases[s.phase[i] as usize];
            let now = evaluate(phase, s.time[i] - phase.start, &robot);
            for (id, poses) in s.objects.iter().enumerate() {
                let expected = match (phase.object, now.object) {
                    (Some(o), Some((p, _, _))) if o.object == id => [p[0], p[1], p[2]],
                    _ => {
                        let p = phase.scene[id];
                        [p.position.x, p.position.y, p.angle]
                    }
                };
                assert_eq!(poses[i], expected, "{name}: object {id} at sample {i}");
            }
        }
    }
}

/// Let go in the air, the object slips out of the grip: every tip force
/// stays inside its friction cone while the grip falls, the torques stay
/// continuous into the opening, and the object's planned pose afterwards is
/// where it comes to rest, on the table.
#[test]
fn a_release_in_the_air_stays_in_the_friction_cone_and_ends_at_rest() {
    let program = golden_program("plan/pass/release_in_air");
    let robot = Robot::dual_planar();
    let planned = duet::plan::plan(&program, &robot);
    assert!(planned.issues.is_empty(), "{:?}", planned.issues);
    let plan = planned.plan;
    let s = &plan.samples;
    let k = plan
        .phases
        .iter()
        .position(|p| p.kind == PhaseKind::Unsqueeze)
        .expect("unsqueeze");
    let phase = &plan.phases[k];
    let mut checked = 0;
    for i in 0..s.time.len() {
        if s.phase[i] as usize != k {
            continue;
        }
        let now = evaluate(phase, s.time[i] - phase.start, &robot);
        let (p, _, _) = now.object.expect("held");
        let TipMotion::Held(_) = phase.tips[0] else {
            panic!("held")
        };
        for (arm, tip) in s.arms.iter().zip(phase.tips) {
            let TipMotion::Held(g) = tip else {
                panic!("held")
            };
            let (sn, cs) = p[2].sin_cos();
            let n = Vector2::new(
                cs * g.local_normal.x - sn * g.local_normal.y,
                sn * g.local_normal.x + cs * g.local_normal.y,
            );
            // On the object: the opposite of the force on the tip.
            let f = -Vector2::new(arm.contact[i][0], arm.contact[i][1]);
            let push = -f.dot(&n);
            let slide = (f + n * push).norm();
            assert!(push >= -1e-12, "pulls at {}", s.time[i]);
            assert!(
                slide <= phase.friction * push + 1e-9,
                "outside the cone at {}: {slide} > μ·{push}",
                s.time[i]
            );
        }
        checked += 1;
    }
    assert!(checked > 100);
    // Continuous into the opening: no torque step there.
    let first_open = (0..s.time.len())
        .find(|&i| s.phase[i] as usize == k + 1)
        .expect("open");
    for arm in &s.arms {
        for j in 0..3 {
            let step = (arm.torque[first_open][j] - arm.torque[first_open - 1][j]).abs();
            assert!(step < 0.15, "torque step {step} N·m into the opening");
        }
    }
    // Afterwards it lies on the table (top at −0.76 m, half height 6 cm),
    // sunk by its weight.
    let last = s.objects[0][s.time.len() - 1];
    let sink = 0.5 * robot.gravity / (2.0 * robot.contact.surface_stiffness);
    assert!((last[1] - (-0.70 - sink)).abs() < 1e-9, "{last:?}");
}

#[test]
fn the_coupling_input_rebuilds_the_planned_torques_and_bounds_cover_the_sets_corners() {
    let robot = Robot::dual_planar();
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    let mut covered = 0;
    for name in scripts() {
        let (program, plan) = plan_of(&name);
        if !program.uncertainty.is_default() {
            continue;
        }
        for side in ArmSide::BOTH {
            let m = ArmModel::of(&robot, side);
            let (mii, gm, len, g) = (
                m.inertia_coefficients(),
                m.gravity_moments(),
                m.lengths(),
                m.gravity(),
            );
            let track = &plan.samples.arms[side];
            assert_eq!(track.coupling.len(), plan.samples.time.len());
            for k in 0..plan.samples.time.len() {
                // Q_i = M_ii θ̈_i + g γ_i sin θ_i − L_i (F·(cos, sin)) + c_i.
                let q = ArmModel::torque_to_generalized(&Vector3::from(track.torque[k]));
                let (th, al, f, c) = (
                    track.theta[k],
                    track.alpha[k],
                    track.contact[k],
                    track.coupling[k],
                );
                for i in 0..3 {
                    let rebuilt = mii[(i, i)] * al[i] + g * gm[i] * th[i].sin()
                        - len[i] * (f[0] * th[i].cos() + f[1] * th[i].sin())
                        + c[i];
                    worst = worst.finite_max((rebuilt - q[i]).abs());
                    checked += 1;
                }
            }
            // Every plant of the default set at its uniform corners (all
            // links ×0.5, all ×1.5): what the nominal model leaves out of
            // the planned generalized forces, by the scaled arm's own
            // inverse dynamics, is within M_ii·Δu of the phase.
            let lo_hi = Uncertainty::DEFAULT_LINK_MASS;
            for s in [lo_hi.0, lo_hi.1] {
                let mut arm = *robot.arm(side);
                for link in arm.links.iter_mut() {
                    link.mass *= s;
                    link.inertia *= s;
                }
                let real = ArmModel::new(&arm, robot.gravity);
                for k in (0..plan.samples.time.len()).step_by(7) {
                    let theta = Vector3::from(track.theta[k]);
                    let omega = Vector3::from(track.omega[k]);
                    let alpha = Vector3::from(track.alpha[k]);
                    let q = |a: &ArmModel| {
                        a.mass_matrix(&theta) * alpha + a.bias(&theta, &omega).total()
                    };
                    let left_out = q(&real) - q(&m);
                    let phase = plan.samples.phase[k] as usize;
                    for i in LinkIndex::ALL {
                        let cover =
                            plan.unmeasured[phase][LinkId::new(side, i)] * m.link_inertias()[i];
                        assert!(
                            left_out[i.position()].abs() <= cover * (1.0 + 1e-9),
                            "{name}: links ×{s}, {side} link {i} at {}: {} N·m left out, Δu covers {cover}",
                            plan.samples.time[k],
                            left_out[i.position()]
                        );
                        covered += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
    assert!(covered > 1_000, "{covered}");
    assert!(worst < 1e-9, "coupling off by {worst} N·m");
}

/// Carried out from under the lid, the crate leaves the lid to fall: from
/// the step that takes its support on, the plan has the lid resting on the
/// table (sunk by its weight), and before it on the crate.
#[test]
fn an_object_that_loses_its_support_is_planned_where_it_comes_to_rest() {
    let program = golden_program("check/pass/support_removed_lid_falls");
    let robot = Robot::dual_planar();
    let plan = duet::plan::plan(&program, &robot).plan;
    let s = &plan.samples;
    let lid = program
        .objects
        .iter()
        .position(|o| o.name == "lid")
        .expect("lid");
    let sink = 0.1 * robot.gravity / (2.0 * robot.contact.surface_stiffness);
    let moving = plan
        .phases
        .iter()
        .position(|p| p.kind == PhaseKind::Move)
        .expect("move");
    let mut seen = [0, 0];
    for k in 0..s.time.len() {
        let [x, y, angle] = s.objects[lid][k];
        let expected_y = if s.phase[k] as usize >= moving {
            seen[1] += 1;
            -0.76 + 0.01 - sink
        } else {
            seen[0] += 1;
            -0.64 + 0.01 - sink
        };
        assert!(
            (x - 0.22).abs() < 1e-12 && angle.abs() < 1e-12,
            "sample {k}"
        );
        assert!(
            (y - expected_y).abs() < 1e-9,
            "sample {k}: y {y}, expected {expected_y}"
        );
    }
    assert!(seen[0] > 1000 && seen[1] > 1000, "{seen:?}");
}

/// A retreat backs each tip straight away from the face it let go of:
/// along link 3's axis, the way φ points out of the face. The object's
/// rest sink (tens of µm) must not bend the path: the language lowers the
/// retreat without it, the plan has the tip at the sunk face.
#[test]
fn a_retreat_moves_straight_back_from_the_face_it_let_go_of() {
    let mut retreats = 0;
    let mut worst: f64 = 0.0;
    for name in scripts() {
        let (_, plan) = plan_of(&name);
        for phase in plan.phases.iter().filter(|p| p.kind == PhaseKind::Retreat) {
            for side in ArmSide::BOTH {
                let TipMotion::Free { from, to, .. } = phase.tips[side] else {
                    continue;
                };
                if !phase.arms[side] {
                    continue;
                }
                // Out of the face: minus link 3's direction (sin φ, −cos φ).
                let out = Vector2::new(-from.phi.sin(), from.phi.cos());
                let d = Vector2::new(to.x - from.x, to.y - from.y);
                let back = d.dot(&out);
                assert!(back > 0.04, "{name}: retreat of {back} m");
                let off = (d - out * back).norm();
                worst = worst.finite_max(off);
                assert!(
                    off < 1e-9,
                    "{name}: {side:?} ends {off} m off the straight line back"
                );
                retreats += 1;
            }
        }
    }
    assert!(retreats >= 6, "{retreats} retreats");
    assert!(worst < 1e-9, "{worst}");
}
