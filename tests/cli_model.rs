//! `duet model` run as a program: its numbers against the library and
//! independent checks, and its exit codes for bad input.

mod common;

use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

use common::{duet, matrix, vector};
use duet::model::ArmModel;
use duet::robot::{ArmSide, Robot};

/// The JSON `duet ARGS` prints, which must succeed.
fn json(args: &[&str]) -> Value {
    let out = duet(args);
    assert_eq!(out.code, 0, "{}", out.stderr);
    serde_json::from_str(&out.stdout).unwrap_or_else(|e| panic!("not JSON: {e}"))
}

#[test]
fn prints_the_model_with_negative_numbers_in_both_spellings() {
    let a = json(&[
        "model",
        "--arm",
        "left",
        "--theta",
        "-0.3,0.2,1",
        "--omega",
        "1,-2,0.5",
        "--torque",
        "3,-1,0.2",
    ]);
    let b = json(&[
        "model",
        "--arm=left",
        "--theta=-0.3,0.2,1",
        "--omega=1,-2,0.5",
        "--torque=3,-1,0.2",
    ]);
    assert_eq!(a, b);
    assert_eq!(a["arm"], "left");
    assert_eq!(vector(&a["theta"]), Vector3::new(-0.3, 0.2, 1.0));
    let model = ArmModel::of(&Robot::dual_planar(), ArmSide::Left);
    let theta = Vector3::new(-0.3, 0.2, 1.0);
    let expected = model.forward_dynamics(
        &theta,
        &Vector3::new(1.0, -2.0, 0.5),
        &Vector3::new(3.0, -1.0, 0.2),
        None,
    );
    assert!((vector(&a["theta_ddot"]) - expected).amax() < 1e-12);
    let tip = &a["tip"];
    let x = 0.5 * (-0.3f64).sin() + 0.4 * 0.2f64.sin() + 0.2 * 1.0f64.sin();
    assert!((tip["x"].as_f64().unwrap_or(f64::NAN) - x).abs() < 1e-12);
    assert_eq!(tip["phi"].as_f64(), Some(1.0));
    assert!((matrix(&a["jacobian"]) - model.jacobian(&theta)).amax() < 1e-15);
}

#[test]
fn mass_matrix_matches_an_independent_computation() {
    let out = json(&["model", "--arm", "right", "--theta", "0.4,-1.1,2.5"]);
    let m = matrix(&out["mass_matrix"]);
    // Right arm by hand: M_ab = μ_ab·cos(θa − θb).
    let (l1, l2) = (0.45, 0.45);
    let (c1, c2, c3) = (0.20, 0.22, 0.07);
    let (m1, m2, m3) = (3.6, 3.2, 0.8);
    let (j1, j2, j3) = (0.061, 0.054, 0.0015);
    let theta = [0.4, -1.1, 2.5];
    let mu = [
        [
            m1 * c1 * c1 + (m2 + m3) * l1 * l1 + j1,
            (m2 * c2 + m3 * l2) * l1,
            m3 * l1 * c3,
        ],
        [
            (m2 * c2 + m3 * l2) * l1,
            m2 * c2 * c2 + m3 * l2 * l2 + j2,
            m3 * l2 * c3,
        ],
        [m3 * l1 * c3, m3 * l2 * c3, m3 * c3 * c3 + j3],
    ];
    let hand = Matrix3::from_fn(|a, b| mu[a][b] * f64::cos(theta[a] - theta[b]));
    assert!((m - hand).amax() < 1e-12, "{m} vs {hand}");
    assert_eq!(vector(&out["omega"]), Vector3::zeros());
    assert_eq!(vector(&out["torque"]), Vector3::zeros());
}

#[test]
fn gravity_torque_really_holds_the_arm() {
    for arm in ["left", "right"] {
        let first = json(&["model", "--arm", arm, "--theta", "0.7,-0.4,1.9"]);
        let hold = vector(&first["gravity_torque"]);
        let torque = format!("{},{},{}", hold[0], hold[1], hold[2]);
        let second = json(&[
            "model",
            "--arm",
            arm,
            "--theta",
            "0.7,-0.4,1.9",
            "--torque",
            &torque,
        ]);
        let acc = vector(&second["theta_ddot"]);
        assert!(acc.amax() < 1e-9, "{arm}: {acc}");
        // Without the holding torque the arm falls back toward hanging.
        assert!(vector(&first["theta_ddot"])[0] < 0.0);
    }
}

#[test]
fn a_robot_file_changes_the_numbers() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let path = dir.path().join("space.toml");
    let src =
        include_str!("../robots/dual_planar.toml").replacen("gravity = 9.81", "gravity = 0", 1);
    std::fs::write(&path, src).unwrap_or_else(|e| panic!("{e}"));
    let path = path.to_string_lossy();
    let out = json(&[
        "model",
        "--robot",
        &path,
        "--arm",
        "left",
        "--theta",
        "0.7,-0.4,1.9",
    ]);
    assert_eq!(vector(&out["gravity_torque"]), Vector3::zeros());
    assert_eq!(vector(&out["theta_ddot"]), Vector3::zeros());
}

#[test]
fn bad_input_exits_1_with_a_clear_message() {
    let cases: [(&[&str], &str); 5] = [
        (&["--theta", "0.1,x,0.3"], "`x` is not a number"),
        (&["--theta", "0.1,0.2"], "found 2 numbers"),
        (&["--theta", "0.1,0.2,0.3,0.4"], "found 4 numbers"),
        (
            &["--theta", "0,0,0", "--omega", "1,inf,0"],
            "`inf` is not a finite number",
        ),
        (&["--theta", "0,,0"], "a number is missing"),
    ];
    for (args, message) in cases {
        let mut all = vec!["model", "--arm", "left"];
        all.extend_from_slice(args);
        let out = duet(&all);
        let stderr = &out.stderr;
        assert_eq!(out.code, 1, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty());
    }
    let out = duet(&[
        "model",
        "--robot",
        "/nonexistent/robot.toml",
        "--arm",
        "left",
        "--theta",
        "0,0,0",
    ]);
    assert_eq!(out.code, 1);
    assert!(out.stderr.contains("cannot read robot file"));
    // A wrong arm name is a bad command line: clap's exit code 2.
    assert_eq!(
        duet(&["model", "--arm", "middle", "--theta", "0,0,0"]).code,
        2
    );
}

/// Rates so large that the accelerations overflow give an error, not nulls.
#[test]
fn overflowing_accelerations_are_an_error() {
    let out = duet(&[
        "model",
        "--arm",
        "left",
        "--theta",
        "0.1,0.5,1",
        "--omega",
        "1e160,0,0",
    ]);
    assert_eq!(out.code, 1);
    assert!(out.stdout.is_empty());
    assert!(out.stderr.contains("not finite"));
}

#[test]
fn a_closed_output_pipe_ends_the_model_quietly() {
    // The reading end is gone before duet writes: every write fails with a
    // broken pipe, as under `duet model ... | head -c 10`.
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_duet"))
        .args(["model", "--arm", "left", "--theta", "0.1,0.2,0.3"])
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
}
