//! The switching gain covers the declared set: the planner bounds what
//! interaction compensation leaves out over every plant of the script's
//! `uncertainty` block, sizes each link's layer for the lightest of them,
//! and says where the torque limits do not fit the set.

mod common;

use common::{duet, root};
use duet::lang::{Context, check};
use duet::program::Program;
use duet::program::actual::{Actual, Given, Origin, Setting};
use duet::robot::{LinkId, Robot};
use duet::run::Status;

/// pick_and_place with an `uncertainty` block in front.
fn script(block: &str) -> String {
    let text = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("script");
    format!("{block}\n{text}")
}

fn program(text: &str) -> Program {
    let checked = check(text, Context::default());
    checked.program.expect("the script checks")
}

fn given(setting: Setting, value: f64) -> Given {
    Given {
        actual: Actual {
            setting,
            value,
            at: None,
        },
        origin: Origin::CommandLine(0),
    }
}

/// The run on a plant with `actual`, optionally with every layer's κ put
/// back to the script's.
fn outcome(program: &Program, actual: Vec<Given>, script_kappa: bool) -> duet::run::Outcome {
    let robot = Robot::dual_planar();
    let planned = duet::plan::plan(program, &robot);
    let choices = duet::run::config::Choices {
        actual,
        ..Default::default()
    };
    let mut setup = duet::run::config::setup(program, &planned.plan, &choices);
    if script_kappa {
        let kappa = program.settings.vss.boundary;
        setup.coord.vss = setup.coord.vss.map(|g| duet::control::Gains {
            boundary: kappa,
            ..g
        });
    }
    duet::run::run(program, &robot, &planned.plan, &setup).expect("runs")
}

fn run(program: &Program, actual: Vec<Given>) -> (Status, f64) {
    let o = outcome(program, actual, false);
    (o.status, o.sim_time)
}

#[test]
fn the_declared_set_is_covered_at_its_corners() {
    let wide = program(&script("uncertainty {\n  links.mass 0.4 to 1.6\n}\n"));
    let default = program(&script(""));
    let scale = |s| vec![given(Setting::LinkMassScale, s)];
    for s in [0.4, 1.6] {
        let (status, t) = run(&wide, scale(s));
        assert_eq!(
            status,
            Status::Ok,
            "links ×{s} with 0.4 to 1.6 declared, stopped at {t} s"
        );
        // The default set (0.5 to 1.5) does not cover it: the same plant
        // fails under the plan made for the narrower set.
        let (status, _) = run(&default, scale(s));
        assert_eq!(status, Status::Failed, "links ×{s} with the default set");
    }
    // One link at each end of its range, the others at the other end.
    let robot = Robot::dual_planar();
    let corner: Vec<Given> = LinkId::ALL
        .iter()
        .enumerate()
        .map(|(n, &link)| {
            let m = robot.arm(link.arm).links[link.index].mass;
            given(
                Setting::LinkMass { link },
                m * if n % 2 == 0 { 0.4 } else { 1.6 },
            )
        })
        .collect();
    let (status, t) = run(&wide, corner);
    assert_eq!(status, Status::Ok, "alternating corner, stopped at {t} s");
}

#[test]
fn the_layers_are_sized_for_the_lightest_plant() {
    // With κ left at the script's 1.5, the lightest plant of the set takes
    // σ across the layer and back every tick: a limit cycle in the layer
    // that the torque's variation shows. Sized for it, the variation is the
    // nominal plant's.
    let wide = program(&script("uncertainty {\n  links.mass 0.4 to 1.6\n}\n"));
    let light = || vec![given(Setting::LinkMassScale, 0.4)];
    let (status, nominal) = chattering(&wide, vec![], false);
    assert_eq!(status, Status::Ok);
    let (status, sized) = chattering(&wide, light(), false);
    assert_eq!(status, Status::Ok);
    let (_, kept) = chattering(&wide, light(), true);
    assert!(
        sized < 3.0 * nominal,
        "sized layers: {sized} N·m/s, nominal plant {nominal}"
    );
    assert!(
        kept > 10.0 * nominal,
        "script's κ: {kept} N·m/s, nominal plant {nominal}"
    );
}

/// The run's status and its torque variation over the whole run, N·m/s.
fn chattering(program: &Program, actual: Vec<Given>, script_kappa: bool) -> (Status, f64) {
    let outcome = outcome(program, actual, script_kappa);
    let ticks: usize = outcome.figures.iter().map(|f| f.ticks).sum();
    let total: f64 = outcome
        .figures
        .iter()
        .map(|f| f.chattering_nm_per_s * f.ticks as f64)
        .sum();
    (outcome.status, total / ticks.max(1) as f64)
}

#[test]
fn a_set_the_torque_limits_cannot_cover_is_said_on_its_step() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("too_wide.task");
    std::fs::write(&path, script("uncertainty {\n  links.mass 0.2 to 3\n}\n")).expect("write");
    let file = path.to_str().expect("utf-8 path");
    let out = duet(&["plan", file, "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&out.stdout).expect("plan json");
    let share = json["certified"]["share"]
        .as_f64()
        .expect("certified share");
    assert!(share > 0.0 && share < 1.0, "share {share}");
    let uncovered: Vec<&serde_json::Value> = json["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .filter(|d| d["code"] == "duet::plan::uncovered")
        .collect();
    assert!(!uncovered.is_empty(), "{}", out.stdout);
    assert!(uncovered.iter().all(|d| d["severity"] == "warning"));
    // The certified set is the declared one narrowed about 1 by the share.
    let range = &json["certified"]["ranges"][0];
    let (lo, hi) = (
        range["lo"].as_f64().unwrap_or(f64::NAN),
        range["hi"].as_f64().unwrap_or(f64::NAN),
    );
    assert!(
        (lo - (1.0 - share * 0.8)).abs() < 1e-12 && (hi - (1.0 + share * 2.0)).abs() < 1e-12,
        "{lo} {hi}"
    );
    // The human report names the step and the share.
    let human = duet(&["--color", "never", "plan", file]);
    assert!(
        human.stderr.contains("duet::plan::uncovered"),
        "{}",
        human.stderr
    );
    assert!(
        human.stdout.contains("certified:") && human.stdout.contains("% of the widths"),
        "{}",
        human.stdout
    );
    // The set that fits gives no such warning.
    let fits = dir.path().join("fits.task");
    std::fs::write(&fits, script("uncertainty {\n  links.mass 0.4 to 1.6\n}\n")).expect("write");
    let out = duet(&["plan", fits.to_str().expect("utf-8"), "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&out.stdout).expect("plan json");
    assert_eq!(json["certified"]["share"].as_f64(), Some(1.0));
}

/// The believed sensor's noise is what no share of the set removes: the
/// set shrunk to nothing keeps the noise of `sensor force`, and the whole
/// set has its declared worst.
#[test]
fn the_believed_force_noise_stays_when_the_set_shrinks() {
    let robot = Robot::dual_planar();
    let text = script(
        "sensor force {\n  noise 0.2 N\n}\nuncertainty {\n  sensor.force.noise 0 N to 0.5 N\n}\n",
    );
    let p = program(&text);
    let spread = duet::plan::bound::Spread::of(&p, &robot);
    let share = duet::plan::bound::filtered_share(p.settings.force.filter, p.settings.force.rate);
    let sigmas = duet::plan::bound::NOISE_SIGMAS;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(
        close(spread.force_error, sigmas * 0.5 * share),
        "{spread:?}"
    );
    assert!(
        close(spread.shrunk(0.0).force_error, sigmas * 0.2 * share),
        "{spread:?}"
    );
    assert!(
        close(spread.shrunk(0.5).force_error, sigmas * 0.35 * share),
        "{spread:?}"
    );
}

/// The factor `bound::TRACKING` measured: on each corner plant of the
/// default set (every link's mass at 0.5 or 1.5 times the file's, the same
/// pattern on both arms), the residual the nominal model leaves out at the
/// states the run really passes through (its angles, rates and the rates'
/// central differences) against the bound at the planned states, per phase
/// and link. Its worst ratio over the corners, past the start, is what the
/// factor must cover. The first ticks are the exception: the arm starts at
/// rest on a plant the controller does not know, and until its first
/// corrections act the rates' differences are the plant's own fall
/// (docs/control.md, "Why the error stays within φ_i/λ").
#[test]
fn the_tracking_factor_covers_the_residual_at_the_runs_states() {
    use duet::model::{ArmModel, Trig};
    use duet::plan::bound::{Parts, TRACKING};
    use duet::robot::{ArmSide, LinkIndex};
    use nalgebra::Vector3;
    // The start: the first ten ticks.
    const START: f64 = 0.01;
    let robot = Robot::dual_planar();
    let p = program(&script(""));
    let plan = duet::plan::plan(&p, &robot).plan;
    let models = ArmSide::BOTH.map(|s| ArmModel::of(&robot, s));
    let parts = ArmSide::BOTH.map(|s| Parts::of(&robot, s));
    let (mut worst, mut at_start): (f64, f64) = (0.0, 0.0);
    let mut looked = 0usize;
    for corner in 0..8 {
        let s: [f64; 3] = std::array::from_fn(|k| if corner >> k & 1 == 1 { 1.5 } else { 0.5 });
        let actual = LinkId::ALL
            .iter()
            .map(|&link| {
                let i = link.index.position();
                given(
                    Setting::LinkMass { link },
                    s[i] * robot.arm(link.arm).links[i].mass,
                )
            })
            .collect();
        let choices = duet::run::config::Choices {
            actual,
            record: true,
            ..Default::default()
        };
        let setup = duet::run::config::setup(&p, &plan, &choices);
        let o = duet::run::run(&p, &robot, &plan, &setup).expect("runs");
        assert_eq!(o.status, Status::Ok, "corner {s:?}");
        let trace = o.trace.expect("recorded");
        let dt = trace.time[1] - trace.time[0];
        for k in 1..trace.len() - 1 {
            // The phase's bound at the planned states, without the factor.
            let bound = &plan.unmeasured[trace.phase[k] as usize];
            for side in ArmSide::BOTH {
                let link = |i: usize| LinkId::new(side, LinkIndex::ALL[i]);
                let row = |k: usize, i: usize| trace.rows[k].links[link(i)];
                let theta = Vector3::from_fn(|i, _| row(k, i).theta);
                let omega = Vector3::from_fn(|i, _| row(k, i).omega);
                let alpha = Vector3::from_fn(|i, _| {
                    (row(k + 1, i).omega - row(k - 1, i).omega) / (2.0 * dt)
                });
                let r = parts[side].mass_residual(&Trig::new(&theta), &omega, &alpha, s);
                let m = models[side].link_inertias();
                for i in 0..3 {
                    let planned = bound[link(i)] * m[i] / TRACKING;
                    let ratio = r[i].abs() / planned;
                    assert!(ratio.is_finite(), "{ratio} at {}", trace.time[k]);
                    if trace.time[k] < START {
                        at_start = at_start.max(ratio);
                    } else {
                        worst = worst.max(ratio);
                        looked += 1;
                    }
                }
            }
        }
    }
    eprintln!(
        "worst residual at the run's states over the planned bound: {worst:.4} ({at_start:.4} in the first {START} s)"
    );
    assert!(looked > 100_000, "{looked}");
    assert!(worst <= TRACKING, "{worst} > {TRACKING}");
}
