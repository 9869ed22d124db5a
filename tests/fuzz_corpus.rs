//! Replays the fuzz corpus (fuzz/corpus/parse_check) through the fuzz
//! target's body, so the target and its findings keep working without the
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
