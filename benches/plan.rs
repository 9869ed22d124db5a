//! Planning each shipped script (Level II only; the script is checked once
//! outside the timing; goal: under 5 ms each), and the check and the plan
//! of pick_and_place together, as `duet run` does them before running
//! (goal: under 2 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use duet::lang::{Context, check};
use duet::robot::Robot;

fn bench(c: &mut Criterion) {
    let robot = Robot::dual_planar();
    let path = format!("{}/tasks/pick_and_place.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    c.bench_function("check and plan pick_and_place", |b| {
        b.iter(|| {
            let program = check(&text, Context::default())
                .program
                .expect("checks clean");
            duet::plan::plan(&program, &robot)
        })
    });
    for name in [
        "pick_and_place",
        "pin_in_hole",
        "rotate_translate",
        "generic_primitives",
    ] {
        let path = format!("{}/tasks/{name}.task", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).expect("read script");
        let program = check(&text, Context::default())
            .program
            .expect("checks clean");
        let planned = duet::plan::plan(&program, &robot);
        assert!(planned.issues.is_empty());
        c.bench_function(&format!("plan {name}"), |b| {
            b.iter(|| duet::plan::plan(&program, &robot))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
