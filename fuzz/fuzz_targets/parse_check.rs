//! Fuzz target: any bytes through reading, parsing and checking. See
//! docs/testing.md for how to run it.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    duet::lang::check::fuzz_one(data);
});
