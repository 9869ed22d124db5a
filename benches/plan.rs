//! Planning each shipped script (Level II only; the script is checked once
//! outside the timing). Goal: under 5 ms each.

use criterion::{Criterion, criterion_group, criterion_main};
use duet::lang::{Context, check};
use duet::robot::Robot;

fn bench(c: &mut Criterion) {
    let robot = Robot::dual_planar();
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
