//! Helpers the integration tests share: running the `duet` program, reading
//! JSON numbers, seeded random numbers, the shipped scripts, and a maximum
//! that fails on a non-finite value (so a NaN cannot pass as "no error").
//!
//! Each test file that needs them says `mod common;`; not every file uses
//! every helper.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};
use serde_json::Value;

/// The root of the crate.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// What one run of `duet` gave.
#[derive(Debug)]
pub struct Run {
    /// The exit code (-1 if it was killed by a signal).
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
    /// Standard output as bytes, for JSON.
    pub stdout_bytes: Vec<u8>,
}

/// Runs `duet ARGS` in `dir`, with `stdin` on standard input (none: empty)
/// and `NO_COLOR` removed.
pub fn duet_in(dir: &Path, args: &[&str], stdin: Option<&[u8]>) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_duet"))
        .current_dir(dir)
        .args(args)
        .env_remove("NO_COLOR")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run duet: {e}"));
    let mut input = child.stdin.take().expect("stdin");
    if let Some(bytes) = stdin {
        input.write_all(bytes).expect("write stdin");
    }
    drop(input);
    let out = child.wait_with_output().expect("wait for duet");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        stdout_bytes: out.stdout,
    }
}

/// Runs `duet ARGS` from the root of the crate.
pub fn duet(args: &[&str]) -> Run {
    duet_in(root(), args, None)
}

/// A JSON array of three numbers; a missing or non-number entry is NaN.
pub fn vector(v: &Value) -> Vector3<f64> {
    Vector3::from_fn(|i, _| v[i].as_f64().unwrap_or(f64::NAN))
}

/// A JSON array of three rows of three numbers; a missing entry is NaN.
pub fn matrix(v: &Value) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[i][j].as_f64().unwrap_or(f64::NAN))
}

/// `object[key]`, failing the test when the key is missing.
pub fn field<'a>(object: &'a Value, key: &str) -> &'a Value {
    object
        .get(key)
        .unwrap_or_else(|| panic!("no `{key}` in {}", short(object)))
}

fn short(v: &Value) -> String {
    let text = v.to_string();
    text.chars().take(120).collect()
}

/// A seeded generator, so failures reproduce.
pub fn rng(seed: u8) -> TestRng {
    TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32])
}

/// A vector of three numbers drawn uniformly from `lo..hi`.
pub fn random_vector(rng: &mut TestRng, lo: f64, hi: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| rng.random_range(lo..hi))
}

/// The shipped scripts `tasks/*.task`, sorted by name.
pub fn shipped_scripts() -> Vec<PathBuf> {
    task_files(&root().join("tasks"))
}

/// The `.task` files of `dir`, sorted by name.
pub fn task_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("read {}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "task"))
        .collect();
    files.sort();
    files
}

/// The larger of two numbers, failing the test when either is not finite:
/// `f64::max` drops a NaN, so a broken computation would look perfect.
pub trait FiniteMax {
    fn finite_max(self, x: f64) -> f64;
}

impl FiniteMax for f64 {
    #[track_caller]
    fn finite_max(self, x: f64) -> f64 {
        assert!(
            self.is_finite() && x.is_finite(),
            "a non-finite value ({self}, {x}) where a finite difference was expected"
        );
        self.max(x)
    }
}

/// Pieces of the language, so that random sequences get deep into the grammar.
pub const TOKENS: &[&str] = &[
    "task",
    "t",
    "{",
    "}",
    "\n",
    "\n",
    "\n",
    " ",
    " ",
    "object",
    "crate",
    "fixture",
    "table",
    "box",
    "from",
    "to",
    "hole",
    "at",
    "width",
    "depth",
    "size",
    "x",
    "mass",
    "let",
    "=",
    "approach",
    "both",
    "left",
    "right",
    "grasp",
    "with",
    "friction",
    "lift",
    "by",
    "move",
    "rotate",
    "place",
    "on",
    "insert",
    "into",
    "release",
    "retreat",
    "wait",
    "in",
    "pick_and_place",
    "pin_in_hole",
    "rotate_translate",
    "path",
    "quintic",
    "exponential",
    "alpha",
    "m",
    "force",
    "ramp",
    "->",
    "over",
    "(",
    ")",
    ",",
    "+",
    "-",
    "*",
    "/",
    ".",
    "left",
    "top",
    "0.2",
    "-0.7",
    "12",
    "1e3",
    "1e999",
    "0",
    "m",
    "cm",
    "mm",
    "s",
    "ms",
    "N",
    "kg",
    "g",
    "deg",
    "rad",
    "Hz",
    "kHz",
    "/s",
    "N/m",
    "#",
    "# note\n",
    "\"r.toml\"",
    "robot",
    "controller",
    "vss",
    "surface",
    "boundary",
    "sensor",
    "sim",
    "step",
    "control",
    "é",
    "\t",
    "\r\n",
    "\u{feff}",
];

/// `text` with each cut `(at, len, insert)` made in turn: the `len` bytes
/// from the place `at` picks (both moved back to character boundaries)
/// replaced by `insert`.
pub fn mutate(text: &str, cuts: &[(proptest::sample::Index, usize, &str)]) -> String {
    let mut text = text.to_string();
    for (at, len, insert) in cuts {
        let mut i = at.index(text.len() + 1);
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        let mut j = (i + len).min(text.len());
        while !text.is_char_boundary(j) {
            j -= 1;
        }
        text.replace_range(i..j, insert);
    }
    text
}
