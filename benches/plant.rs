//! Cost of one plant step with every kind of contact active: both tips
//! squeezing an object that rests on a table. Also one semi-implicit Euler
//! step and one forward-dynamics call of one arm.
//!
//! The step works on fixed-size state and never allocates
//! (tests/plant_alloc.rs counts). One plant steps in a loop, put back to the
//! scene every RESET steps so that every contact stays active.
//!
//! With `PLANT_STEPS=N` in the environment the binary skips criterion and
//! just takes N RK4 steps of the same scene, for an instruction count that
//! the machine's load does not disturb:
//!
//!     cargo bench --bench plant --no-run
//!     PLANT_STEPS=20000 valgrind --tool=callgrind target/release/deps/plant-…
//!
//! and the same with 10000: the difference of the two totals over 10000 is
//! the count of one step.

use criterion::{Criterion, criterion_group};
use nalgebra::{Vector2, Vector3};
use std::hint::black_box;
use std::time::{Duration, Instant};

use duet::model::{ArmModel, Elbow, TipPose};
use duet::plant::{ArmState, Integrator, ObjectSpec, Plant};
use duet::program::geometry::FixtureBox;
use duet::robot::{ArmSide, Robot};

const TABLE_TOP: f64 = -0.7495;

/// Object 0.1 m square at (0.3, −0.7) on a table whose top is 0.5 mm above
/// the object's bottom; each tip 1 mm into one side of the object.
fn squeeze() -> Plant {
    let robot = Robot::dual_planar();
    let centre = Vector2::new(0.3, -0.7);
    let object = ObjectSpec::new("block", 0.1, 0.1, 0.5, centre, 0.0);
    let table = FixtureBox::slab(Vector2::new(0.3, TABLE_TOP), 0.4, 0.05);
    let mut plant = match Plant::new(&robot, &[object], &[table]) {
        Ok(plant) => plant,
        Err(e) => panic!("bench scene: {e}"),
    };
    let pad = robot.contact.pad_radius;
    let poses = [
        (
            ArmSide::Left,
            TipPose::new(0.25 - pad + 0.001, -0.7, std::f64::consts::FRAC_PI_2),
        ),
        (
            ArmSide::Right,
            TipPose::new(0.35 + pad - 0.001, -0.7, -std::f64::consts::FRAC_PI_2),
        ),
    ];
    for (side, pose) in poses {
        let model = ArmModel::of(&robot, side);
        let theta = match model.inverse_kinematics(&pose, Elbow::default_for(side)) {
            Ok(theta) => theta,
            Err(e) => panic!("bench scene: {e}"),
        };
        plant.set_arm(
            side,
            ArmState {
                theta,
                omega: Vector3::new(0.1, -0.2, 0.3),
            },
        );
        let hold = model.gravity_torque(&theta);
        if let Err(e) = plant.set_torques(side, hold) {
            panic!("bench scene: {e}");
        }
    }
    plant
}

const RESET: u64 = 50;
const STEP: f64 = 1e-4;

/// Times `iters` steps of `scene`, putting its arms and object back every
/// RESET steps; the reset copies a few states (the next step then anchors
/// the contacts afresh), about 1/RESET of the time.
fn steps(scene: &Plant, iters: u64) -> Duration {
    let mut plant = scene.clone();
    let start = Instant::now();
    for i in 0..iters {
        if i % RESET == 0 {
            reset(&mut plant, scene);
        }
        let _ = black_box(plant.step(black_box(STEP)));
    }
    start.elapsed()
}

fn reset(plant: &mut Plant, scene: &Plant) {
    for side in ArmSide::BOTH {
        plant.set_arm(side, scene.arm(side));
    }
    for i in 0..scene.object_count() {
        if let Some(state) = scene.object(i) {
            let _ = plant.set_object(i, state);
        }
    }
}

fn bench(c: &mut Criterion) {
    let plant = squeeze();
    let mut later = plant.clone();
    for _ in 0..RESET {
        let _ = later.step(STEP);
    }
    for p in [&plant, &later] {
        let sensors = p.tip_sensors();
        assert!(
            sensors[0].in_contact() && sensors[1].in_contact(),
            "both tips must touch"
        );
        let bottom = p.object(0).map_or(f64::NAN, |o| o.position.y - 0.05);
        assert!(bottom < TABLE_TOP, "the block must press on the table");
    }

    c.bench_function(
        "plant rk4 step (2 arms, object, tips + table contacts)",
        |b| b.iter_custom(|iters| steps(&plant, iters)),
    );
    let euler = plant.clone().with_integrator(Integrator::Euler);
    c.bench_function("plant semi-implicit Euler step (same scene)", |b| {
        b.iter_custom(|iters| steps(&euler, iters))
    });
    let model = ArmModel::of(&Robot::dual_planar(), ArmSide::Left);
    let theta = Vector3::new(0.3, -0.5, 1.2);
    let omega = Vector3::new(0.5, -1.0, 2.0);
    let torque = Vector3::new(10.0, -5.0, 1.0);
    c.bench_function("arm forward dynamics", |b| {
        b.iter(|| {
            model.forward_dynamics(
                black_box(&theta),
                black_box(&omega),
                black_box(&torque),
                None,
            )
        })
    });
}

criterion_group!(benches, bench);

fn main() {
    if let Some(n) = std::env::var("PLANT_STEPS")
        .ok()
        .and_then(|n| n.parse::<u64>().ok())
    {
        let elapsed = steps(&squeeze(), n);
        println!("{n} steps in {elapsed:?}");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
