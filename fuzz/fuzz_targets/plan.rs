//! Fuzz target: every input that checks clean is planned (see
//! `duet::report::fuzz::plan_one`); a panic, a value of a feasible plan that
//! is not finite, or a finding outside the input fails. See docs/testing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    duet::report::fuzz::plan_one(data);
});
