//! Property: no script that `duet plan` accepts makes `duet run` panic or
//! report a non-finite figure. The scripts are the shipped tasks with their
//! numbers scaled at random (so most stay feasible), run under each
//! controller, with the real plant drawn at random too.

mod common;

use common::shipped_scripts;
use duet::lang::{Context, check};
use duet::program::actual::{Actual, Given, Origin, Setting};
use duet::program::settings::ControllerChoice;
use duet::robot::{ArmSide, LinkId, LinkIndex, Robot};
use duet::run::config::{Choices, setup};
use duet::run::{EventKind, Status};
use proptest::prelude::*;

/// `text` with every number after the first `task` scaled by `factors`
/// in turn (numbers in the scene stay, so objects still rest on things).
fn scale_numbers(text: &str, factors: &[f64]) -> String {
    let start = text.find("task ").unwrap_or(text.len());
    let (head, body) = text.split_at(start);
    let mut out = String::from(head);
    let mut k = 0;
    let mut chars = body.char_indices().peekable();
    let bytes = body.as_bytes();
    while let Some((i, c)) = chars.next() {
        let starts_number = c.is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric());
        if !starts_number {
            out.push(c);
            continue;
        }
        let mut end = i + 1;
        while let Some(&(j, d)) = chars.peek() {
            if d.is_ascii_digit() || d == '.' {
                end = j + 1;
                chars.next();
            } else {
                break;
            }
        }
        let value: f64 = body[i..end].parse().unwrap_or(0.0);
        let f = factors[k % factors.len()];
        k += 1;
        out.push_str(&format!("{}", value * f));
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn no_accepted_script_makes_the_run_panic_or_go_non_finite(
        which in any::<prop::sample::Index>(),
        factors in proptest::collection::vec(0.6f64..1.4, 1..6),
        controller in prop::sample::select(vec![ControllerChoice::Vss, ControllerChoice::Pd, ControllerChoice::ComputedTorque]),
        mass in 0.2f64..4.0,
        links in 0.7f64..1.5,
        friction in 0.1f64..1.0,
        seed in any::<u64>(),
    ) {
        let scripts = shipped_scripts();
        let path = which.get(&scripts);
        let text = std::fs::read_to_string(path).expect("read script");
        let text = scale_numbers(&text, &factors);
        let robot = Robot::dual_planar();
        let Some(program) = check(&text, Context::default()).program else {
            return Ok(());
        };
        let planned = duet::plan::plan(&program, &robot);
        if !planned.issues.is_empty() {
            return Ok(());
        }
        let choices = Choices {
            controller: Some(controller),
            seed,
            actual: [
                (Setting::ObjectMass { object: 0 }, mass),
                (Setting::ObjectFriction { object: 0 }, friction),
                (Setting::LinkMassScale, links),
                (Setting::LinkMass { link: LinkId::new(ArmSide::Right, LinkIndex::SECOND) }, 3.0 * links),
            ]
            .into_iter()
            .enumerate()
            .map(|(i, (setting, value))| Given {
                actual: Actual { setting, value, at: None },
                origin: Origin::CommandLine(i),
            })
            .collect(),
            record: true,
        };
        let run_setup = setup(&program, &planned.plan, &choices);
        let outcome = duet::run::run(&program, &robot, &planned.plan, &run_setup).expect("starts");
        let diverged = outcome.events.iter().any(|e| matches!(e.kind, EventKind::Diverged(_)));
        prop_assert!(outcome.status == Status::Failed || outcome.events.iter().all(|e| !e.kind.is_failure()));
        if !diverged {
            for f in &outcome.figures {
                for v in [f.max_tracking_error_rad, f.max_tip_error_m, f.rms_force_error_n, f.peak_torque_nm, f.chattering_nm_per_s] {
                    prop_assert!(v.is_finite(), "{v} in {f:?}");
                }
            }
            let trace = outcome.trace.as_ref().expect("trace");
            prop_assert!(!trace.is_empty());
            prop_assert!(trace.rows.iter().flat_map(|r| r.values()).all(|v| v.is_finite() || v.is_nan()));
            if let Some(p) = &outcome.final_pose {
                prop_assert!(p.error_m.is_finite() && p.x_m.is_finite());
            }
        }
        prop_assert!(outcome.sim_time.is_finite() && outcome.sim_time <= planned.plan.duration() + 1e-9);
    }
}

#[test]
fn scaling_keeps_the_scene_and_changes_the_steps() {
    let text = "object a {\n  mass 2 kg\n}\ntask t {\n  lift a by 8 cm in 1.5 s\n}\n";
    let scaled = scale_numbers(text, &[0.5]);
    assert!(scaled.contains("mass 2 kg"));
    assert!(scaled.contains("by 4 cm in 0.75 s"), "{scaled}");
}

/// The property's body is reached: unscaled, every shipped task checks and
/// plans clean, so the mutated ones near it mostly do too.
#[test]
fn the_unscaled_scripts_reach_the_run() {
    let robot = Robot::dual_planar();
    for path in shipped_scripts() {
        let text = scale_numbers(&std::fs::read_to_string(&path).expect("read"), &[1.0]);
        let program = check(&text, Context::default())
            .program
            .expect("checks clean");
        let planned = duet::plan::plan(&program, &robot);
        assert!(
            planned.issues.is_empty(),
            "{}: {:?}",
            path.display(),
            planned.issues
        );
    }
}
