//! Fuzz target: every short input that checks and plans clean is run (see
//! `duet::report::fuzz::run_one`); a panic, a run past its step budget, a
//! value that is not finite in a run called ok, or a finding outside the
//! input fails. See docs/testing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = duet::report::fuzz::run_one(data);
});
