//! One control tick of Levels III–IV (the coordinator, its sensors and grip
//! loop, and all six local controllers) in the middle of a held carry; and a
//! whole `pick_and_place` run (plant, controllers, watchdog, meter; no
//! trace), alone and with the check and the plan before it (what `duet run`
//! does but for starting the process and printing). Goals: a tick under
//! 300 ns; the command at least 500× faster than real time (9 s simulated in
//! under 18 ms).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use duet::coord::{Coordinator, Readings};
use duet::lang::{Context, check};
use duet::model::ArmModel;
use duet::plant::ArmState;
use duet::robot::{ArmSide, Robot};
use duet::run::config::{Choices, setup};

fn bench(c: &mut Criterion) {
    let robot = Robot::dual_planar();
    let path = format!("{}/tasks/pick_and_place.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    let program = check(&text, Context::default())
        .program
        .expect("checks clean");
    let plan = duet::plan::plan(&program, &robot).plan;
    let run_setup = setup(&program, &plan, &Choices::default());
    let models = ArmSide::BOTH.map(|s| ArmModel::of(&robot, s));
    let mut coord = Coordinator::new(&plan, models, run_setup.coord.clone());
    // 5 s in: the crate is carried.
    let k = 5000;
    let s = &plan.samples;
    let readings = Readings::new(
        [0, 1].map(|a| ArmState {
            theta: s.arms[a].theta[k].into(),
            omega: s.arms[a].omega[k].into(),
        }),
        Default::default(),
    );
    c.bench_function("control tick (coordinator + 6 local controllers)", |b| {
        b.iter(|| coord.tick(black_box(k), black_box(&readings)))
    });
    let mut group = c.benchmark_group("run");
    group.sample_size(20);
    group.bench_function("pick_and_place (9 s simulated)", |b| {
        b.iter(|| duet::run::run(&program, &robot, &plan, &run_setup).expect("runs"))
    });
    group.bench_function("pick_and_place checked, planned and run", |b| {
        b.iter(|| {
            let program = check(black_box(&text), Context::default())
                .program
                .expect("checks clean");
            let plan = duet::plan::plan(&program, &robot).plan;
            let run_setup = setup(&program, &plan, &Choices::default());
            duet::run::run(&program, &robot, &plan, &run_setup).expect("runs")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
