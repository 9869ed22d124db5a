//! Nothing passes through anything in an accepted plan: random scenes (a
//! post of random size and place beside the crate of a pick-and-place), each
//! planned, and every plan that `duet plan` accepts checked sample by sample
//! with geometry of its own: points along every link's centre line and along
//! the held object's edges, none of which may lie inside a fixture.

mod common;

use duet::lang::{Context, check};
use duet::model::ArmModel;
use duet::plan::PlanError;
use duet::plan::collide::TOLERANCE;
use duet::robot::{ArmSide, Robot};
use nalgebra::Vector2;
use proptest::prelude::RngExt;

/// How deep `p` lies inside the box (≤ 0: outside).
fn inside(p: Vector2<f64>, min: Vector2<f64>, max: Vector2<f64>) -> f64 {
    (p.x - min.x)
        .min(max.x - p.x)
        .min(p.y - min.y)
        .min(max.y - p.y)
}

struct Scene {
    text: String,
    boxes: Vec<(Vector2<f64>, Vector2<f64>)>,
}

fn scene(rng: &mut proptest::test_runner::TestRng) -> Scene {
    let x = rng.random_range(-0.05..0.50);
    let y = rng.random_range(-0.76..-0.45);
    let w = rng.random_range(0.01..0.06);
    let h = rng.random_range(0.02..0.20);
    let (post_min, post_max) = (Vector2::new(x, y), Vector2::new(x + w, y + h));
    let crate_x = rng.random_range(0.15..0.30);
    let to_x = rng.random_range(0.20..0.45);
    let lift = rng.random_range(0.03..0.15);
    let text = format!(
        "fixture table {{\n  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)\n}}\n\
         fixture post {{\n  box from ({x} m, {y} m) to ({} m, {} m)\n}}\n\
         object crate {{\n  size 8 cm x 12 cm\n  mass 0.5 kg\n  at ({crate_x} m, -0.70 m)\n}}\n\
         task t {{\n  approach both to crate in 2 s\n  grasp crate with 12 N friction 0.6 in 0.5 s\n  \
         lift crate by {lift} m in 1.5 s\n  move crate to ({to_x} m, {} m) in 2 s\n  \
         place crate on table in 1.5 s\n  release crate in 0.5 s\n  retreat both by 6 cm in 1 s\n}}\n",
        x + w,
        y + h,
        -0.70 + lift
    );
    let table = (Vector2::new(0.05, -0.90), Vector2::new(0.55, -0.76));
    Scene {
        text,
        boxes: vec![table, (post_min, post_max)],
    }
}

#[test]
fn accepted_plans_keep_every_link_and_the_held_object_out_of_every_fixture() {
    let robot = Robot::dual_planar();
    let models = ArmSide::BOTH.map(|s| ArmModel::of(&robot, s));
    let pad = robot.contact.pad_radius;
    let mut rng = common::rng(7);
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..60 {
        let scene = scene(&mut rng);
        let checked = check(&scene.text, Context::default());
        let Some(program) = checked.program.filter(|_| {
            !checked
                .diagnostics
                .iter()
                .any(duet::lang::diag::Diagnostic::is_error)
        }) else {
            continue;
        };
        let planned = duet::plan::plan(&program, &robot);
        if planned
            .issues
            .iter()
            .any(|i| matches!(i.error, PlanError::Collision { .. }))
        {
            refused += 1;
        }
        if !planned.issues.is_empty() {
            continue;
        }
        accepted += 1;
        let s = &planned.plan.samples;
        for k in 0..s.time.len() {
            for (a, model) in models.iter().enumerate() {
                let joints = model.joint_positions(&nalgebra::Vector3::from(s.arms[a].theta[k]));
                for link in 0..3 {
                    // Link 3 less its pad, as the plant's links are.
                    let (p, mut q) = (joints[link], joints[link + 1]);
                    if link == 2 {
                        q -= (q - p).normalize() * 2.0 * pad;
                    }
                    for j in 0..=40 {
                        let point = p + (q - p) * (j as f64 / 40.0);
                        for &(min, max) in &scene.boxes {
                            let depth = inside(point, min, max);
                            assert!(
                                depth <= 0.0,
                                "case {case}: link {} of arm {a} {depth} m inside a fixture at t = {}\n{}",
                                link + 1,
                                s.time[k],
                                scene.text
                            );
                        }
                    }
                }
            }
            let [x, y, angle] = s.objects[0][k];
            let (sin, cos) = angle.sin_cos();
            let half = Vector2::new(0.04, 0.06);
            for j in 0..=40 {
                let u = -1.0 + 2.0 * j as f64 / 40.0;
                for local in [
                    Vector2::new(u * half.x, -half.y),
                    Vector2::new(u * half.x, half.y),
                    Vector2::new(-half.x, u * half.y),
                    Vector2::new(half.x, u * half.y),
                ] {
                    let point = Vector2::new(
                        x + cos * local.x - sin * local.y,
                        y + sin * local.x + cos * local.y,
                    );
                    for &(min, max) in &scene.boxes {
                        let depth = inside(point, min, max);
                        assert!(
                            depth <= TOLERANCE,
                            "case {case}: the crate {depth} m inside a fixture at t = {}\n{}",
                            s.time[k],
                            scene.text
                        );
                    }
                }
            }
        }
    }
    // Both outcomes occur, or the property says nothing.
    assert!(accepted >= 8, "{accepted} scenes accepted");
    assert!(refused >= 8, "{refused} scenes refused for a collision");
}
