//! Replays the fuzz corpora (fuzz/corpus/parse_check, plan, run) through
//! the fuzz targets' bodies, so the target and its findings keep working without the
//! fuzzer.

#[test]
fn fuzz_corpus_replays_without_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/parse_check");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("corpus folder") {
        let path = entry.expect("entry").path();
        let data = std::fs::read(&path).expect("read corpus file");
        duet::lang::check::fuzz_one(&data);
        n += 1;
    }
    assert!(n >= 10, "the corpus has only {n} inputs");
}

/// Replays the planner's fuzz corpus (fuzz/corpus/plan) through the `plan`
/// target's body: every input that checks clean is planned.
#[test]
fn plan_fuzz_corpus_replays_without_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/plan");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("corpus folder") {
        let path = entry.expect("entry").path();
        let data = std::fs::read(&path).expect("read corpus file");
        duet::report::fuzz::plan_one(&data);
        n += 1;
    }
    assert!(n >= 10, "the corpus has only {n} inputs");
}

/// Replays the run's fuzz corpus (fuzz/corpus/run) through the `run`
/// target's body: every short input that plans clean is run.
#[test]
fn run_fuzz_corpus_replays_without_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/run");
    let (mut n, mut ran) = (0, 0);
    for entry in std::fs::read_dir(dir).expect("corpus folder") {
        let path = entry.expect("entry").path();
        let data = std::fs::read(&path).expect("read corpus file");
        ran += usize::from(duet::report::fuzz::run_one(&data));
        n += 1;
    }
    assert!(n >= 10, "the corpus has only {n} inputs");
    // The replay reaches the run, not only the check.
    assert!(ran >= 10, "only {ran} of {n} inputs were run");
}
