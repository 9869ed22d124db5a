//! The options every Slurm slice repeats, read from the parsed command
//! line.

use clap::Parser as _;

use super::*;

/// The parsed arguments of `duet compare ARGS`.
fn compare_args(args: &[&str]) -> CompareArgs {
    let all = ["duet", "compare"].iter().chain(args);
    match crate::cli::Args::try_parse_from(all)
        .expect("parses")
        .command
    {
        crate::cli::Command::Compare(a) => a,
        other => panic!("not compare: {other:?}"),
    }
}

#[test]
fn every_grid_option_is_repeated() {
    let args = compare_args(&[
        "f.task",
        "--set",
        "crate.mass=0.5kg, 1.5kg",
        "--controller",
        "pd,computed-torque",
        "--set",
        "left.m2=3kg,3.9kg",
        "--seeds",
        "3",
        "--root",
        "/shared/robots",
        "--out",
        "sweep",
        "--slurm",
        "4",
        "--quiet",
    ]);
    assert_eq!(
        grid_words(&args),
        [
            "--controller",
            "pd,computed_torque",
            "--set",
            "crate.mass=0.5kg, 1.5kg",
            "--set",
            "left.m2=3kg,3.9kg",
            "--seeds",
            "3",
            "--root",
            "/shared/robots"
        ]
    );
}
