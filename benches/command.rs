//! The whole `duet` command as a user runs it, process start-up and
//! printing included: `duet run tasks/pick_and_place.task --format json`
//! (goal: at most 1/8 of MuJoCo's RK4 step of the two bare arms per plant
//! step, tools/mujoco_step.py), the same with `--out DIR` (goal: within 2×
//! of it), and the Monte Carlo sweep `duet compare` of pick_and_place on
//! 200 plants drawn from the default uncertainty × 3 controllers (goal:
//! simulated time over wall time at least 1.8× one run's real-time factor
//! on 2 cores).

use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};

fn duet(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_duet"))
        .args(args)
        .output()
        .expect("duet starts");
    assert!(
        out.status.success(),
        "duet {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn bench(c: &mut Criterion) {
    let task = format!("{}/tasks/pick_and_place.task", env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let out = out.to_str().expect("a UTF-8 path");
    let mut group = c.benchmark_group("command");
    group.sample_size(20);
    group.bench_function("duet run pick_and_place --format json", |b| {
        b.iter(|| duet(&["run", &task, "--format", "json"]))
    });
    group.bench_function("duet run pick_and_place --format json --out DIR", |b| {
        b.iter(|| duet(&["run", &task, "--format", "json", "--out", out]))
    });
    group.sample_size(10);
    group.bench_function(
        "duet compare pick_and_place --samples 200, 3 controllers",
        |b| {
            b.iter(|| {
                duet(&[
                    "compare",
                    &task,
                    "--controller",
                    "vss,pd,computed_torque",
                    "--samples",
                    "200",
                    "--quiet",
                ])
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
