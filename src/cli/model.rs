//! `duet model`: evaluate one arm's kinematics and dynamics at a state and
//! print them as JSON (fields and coordinates: `docs/dynamics.md`).

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use miette::{Diagnostic, NamedSource, SourceSpan};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use thiserror::Error;

use super::{Context, ExitStatus};
use duet::model::{ArmModel, TipPose};
use duet::robot::{ArmSide, Robot};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Prints JSON: arm, theta, omega, torque, theta_ddot (absolute-angle accelerations, no contacts), \
tip {x, y, phi}, jacobian (rows x, y, phi; columns theta1..3), mass_matrix (rows and columns theta1..3) and \
gravity_torque (joint torques that hold the arm still). Angles are absolute, counterclockwise from the downward \
vertical; see docs/dynamics.md."
)]
pub struct ModelArgs {
    /// Robot file (TOML, see docs/robot.md); the built-in dual arm if absent.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Which arm to evaluate.
    #[arg(long, value_enum)]
    pub arm: ArmSide,
    /// Absolute link angles θ1,θ2,θ3 in rad, counterclockwise from the
    /// downward vertical.
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub theta: String,
    /// Angular velocities of the links, rad/s [default: 0,0,0].
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// Joint torques T1,T2,T3, N·m [default: 0,0,0].
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub torque: Option<String>,
}

/// A comma list on the command line that is not three finite numbers.
#[derive(Debug, Error, Diagnostic)]
#[error("--{flag} needs three numbers separated by commas: {problem}")]
#[diagnostic(
    code(duet::model::argument),
    help("for example --{flag} 0.3,-0.2,1 or --{flag}=-0.3,0.2,1")
)]
struct ListError {
    flag: &'static str,
    problem: String,
    #[source_code]
    src: Arc<NamedSource<String>>,
    #[label("{problem}")]
    span: SourceSpan,
}

/// Inputs so large that the accelerations overflow.
#[derive(Debug, Error, Diagnostic)]
#[error("the accelerations at this state are not finite numbers")]
#[diagnostic(
    code(duet::model::finite),
    help("the rates or torques are too large for double precision; use smaller values")
)]
struct NotFinite;

/// Parses `A,B,C` into three finite numbers.
fn parse_triple(flag: &'static str, text: &str) -> Result<Vector3<f64>, ListError> {
    let error = |problem: String, span: std::ops::Range<usize>| ListError {
        flag,
        problem,
        src: Arc::new(NamedSource::new(format!("--{flag}"), text.to_string())),
        span: span.into(),
    };
    let mut values = Vec::with_capacity(3);
    let mut start = 0;
    for item in text.split(',') {
        // An empty item is pointed at by the comma after (or before) it.
        let span = if item.is_empty() && !text.is_empty() {
            let at = start.min(text.len() - 1);
            at..at + 1
        } else {
            start..start + item.len()
        };
        start += item.len() + 1;
        let word = item.trim();
        match word.parse::<f64>() {
            Ok(v) if v.is_finite() => values.push(v),
            Ok(_) => return Err(error(format!("`{word}` is not a finite number"), span)),
            Err(_) if word.is_empty() => {
                return Err(error("a number is missing".to_string(), span));
            }
            Err(_) => return Err(error(format!("`{word}` is not a number"), span)),
        }
    }
    match values[..] {
        [a, b, c] => Ok(Vector3::new(a, b, c)),
        _ => Err(error(
            format!("found {} numbers", values.len()),
            0..text.len(),
        )),
    }
}

#[derive(Serialize)]
struct Output {
    arm: ArmSide,
    theta: [f64; 3],
    omega: [f64; 3],
    torque: [f64; 3],
    theta_ddot: [f64; 3],
    tip: TipPose,
    jacobian: [[f64; 3]; 3],
    mass_matrix: [[f64; 3]; 3],
    gravity_torque: [f64; 3],
}

fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// Row-major: `rows[i][j]` is the entry in row i, column j.
fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
}

fn evaluate(args: &ModelArgs) -> Result<Output, Box<dyn Diagnostic + Send + Sync>> {
    let theta = parse_triple("theta", &args.theta)?;
    let zero = "0,0,0";
    let omega = parse_triple("omega", args.omega.as_deref().unwrap_or(zero))?;
    let torque = parse_triple("torque", args.torque.as_deref().unwrap_or(zero))?;
    let robot = match &args.robot {
        Some(path) => duet::model::load_robot(path)?,
        None => Robot::dual_planar(),
    };
    let side = args.arm;
    let model = ArmModel::of(&robot, side);
    let theta_ddot = model.forward_dynamics(&theta, &omega, &torque, None);
    if !theta_ddot.iter().all(|v| v.is_finite()) {
        return Err(Box::new(NotFinite));
    }
    Ok(Output {
        arm: side,
        theta: array(&theta),
        omega: array(&omega),
        torque: array(&torque),
        theta_ddot: array(&theta_ddot),
        tip: model.tip_pose(&theta),
        jacobian: rows(&model.jacobian(&theta)),
        mass_matrix: rows(&model.mass_matrix(&theta)),
        gravity_torque: array(&model.gravity_torque(&theta)),
    })
}

pub fn run(ctx: &Context, args: &ModelArgs) -> ExitStatus {
    let output = match evaluate(args) {
        Ok(output) => output,
        Err(diagnostic) => {
            eprint!("{}", duet::report::render(diagnostic.as_ref(), ctx.style()));
            return ExitStatus::Failure;
        }
    };
    match serde_json::to_string_pretty(&output) {
        Ok(json) => {
            // A reader that stops early (`| head`) is no failure, as with
            // the other subcommands.
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "{json}").and_then(|()| out.flush());
            ExitStatus::Success
        }
        Err(e) => super::output::emit_internal(
            ctx,
            super::Format::Human,
            format!("cannot write the model as JSON: {e}"),
        ),
    }
}
