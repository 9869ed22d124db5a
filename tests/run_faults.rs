//! The real plant's faults and imperfect sensors, each in a run of
//! `tasks/pick_and_place.task`: what it does shows in trace.csv (against
//! the run without it), and the script's `sim { actual ... }` line and the
//! command line's `--set` give the same run, byte for byte. Also the force
//! filter, computed torque's measured force, and the watchdog's limit
//! cycle.

mod common;

use common::{FiniteMax, duet_in, root};
use serde_json::Value;

/// The columns and rows of a trace.csv, with its bytes.
struct Trace {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    bytes: Vec<u8>,
}

impl Trace {
    fn read(bytes: Vec<u8>) -> Trace {
        let text = String::from_utf8(bytes.clone()).expect("UTF-8");
        let mut lines = text.lines();
        let header = lines.next().expect("header").split(',').map(String::from);
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Trace {
            header: header.collect(),
            rows,
            bytes,
        }
    }

    /// A column as numbers.
    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows
            .iter()
            .map(|r| r[i].parse().unwrap_or(f64::NAN))
            .collect()
    }

    /// The total variation of the six joint torques per row.
    fn torque_variation(&self) -> f64 {
        let mut total = 0.0;
        for link in LINKS {
            let tau = self.col(&format!("{link}_torque"));
            total += tau.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>();
        }
        total / self.rows.len() as f64
    }
}

const LINKS: [&str; 6] = ["l1", "l2", "l3", "r1", "r2", "r3"];

/// What one run gave: its exit code, summary and trace.
struct Ran {
    code: i32,
    summary: Value,
    trace: Trace,
}

/// Runs pick_and_place with `lines` in its `sim` block (none: the script
/// as shipped) and `args` on the command line, into a directory of its own.
fn run(lines: &[&str], args: &[&str]) -> Ran {
    let base = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    let script = if lines.is_empty() {
        base
    } else {
        let block: String = lines.iter().map(|l| format!("  {l}\n")).collect();
        format!("sim {{\n{block}}}\n{base}")
    };
    let (code, summary, trace) = run_script(&script, args);
    Ran {
        code,
        summary,
        trace: Trace::read(trace),
    }
}

/// Runs `script` with `args` into a directory of its own: the exit code,
/// the summary and the trace's bytes.
fn run_script(script: &str, args: &[&str]) -> (i32, Value, Vec<u8>) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("p.task"), script).expect("write");
    let mut all = vec!["run", "p.task", "--out", "out", "--format", "json"];
    all.extend_from_slice(args);
    let r = duet_in(dir.path(), &all, None);
    let summary: Value = serde_json::from_slice(&r.stdout_bytes)
        .unwrap_or_else(|e| panic!("{args:?}: no JSON ({e}): {}", r.stderr));
    let trace = std::fs::read(dir.path().join("out/trace.csv")).expect("trace.csv");
    (r.code, summary, trace)
}

/// The run with `actual LINE` in the script, checked to be the run with
/// `--set SET`, byte for byte; `args` go to both.
fn both(line: &str, set: &str, args: &[&str]) -> Ran {
    let by_line = run(&[&format!("actual {line}")], args);
    let mut with_set = vec!["--set", set];
    with_set.extend_from_slice(args);
    let by_set = run(&[], &with_set);
    assert!(
        by_line.trace.bytes == by_set.trace.bytes,
        "`actual {line}` and `--set {set}` ran differently"
    );
    assert_eq!(by_line.code, by_set.code, "{line}");
    by_line
}

fn status(r: &Ran) -> &str {
    r.summary["status"].as_str().expect("status")
}

/// Σ over `rows` of `f(row)`, over their count.
fn mean(rows: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    for x in rows {
        sum += x;
        n += 1;
    }
    assert!(n > 0, "no rows to average");
    sum / n as f64
}

#[test]
fn joint_friction_and_damping_are_paid_for_by_the_actuator() {
    let nominal = run(&[], &[]);
    let coulomb = both("left.j2.friction 0.5 Nm", "left.j2.friction=0.5Nm", &[]);
    let viscous = both("left.j2.damping 0.5 Nms", "left.j2.damping=0.5Nms", &[]);
    for r in [&nominal, &coulomb, &viscous] {
        assert_eq!(status(r), "ok", "{:#}", r.summary);
    }
    // Joint 2 turns at q̇₂ = θ̇₂ − θ̇₁; where it turns fast (tanh ≈ 1), the
    // actuator applies what friction takes on top of the nominal torque:
    // c·sgn(q̇₂), and b·q̇₂.
    let rate: Vec<f64> = {
        let (w1, w2) = (nominal.trace.col("l1_omega"), nominal.trace.col("l2_omega"));
        w1.iter().zip(&w2).map(|(a, b)| b - a).collect()
    };
    let tau = nominal.trace.col("l2_torque");
    let fast: Vec<usize> = (0..rate.len()).filter(|&k| rate[k].abs() > 0.3).collect();
    assert!(fast.len() > 300, "only {} fast ticks", fast.len());
    let extra = |r: &Ran, k: usize| r.trace.col("l2_torque")[k] - tau[k];
    let by_coulomb = mean(fast.iter().map(|&k| extra(&coulomb, k) * rate[k].signum()));
    assert!((by_coulomb - 0.5).abs() < 0.05, "{by_coulomb} N·m");
    let by_damping = mean(fast.iter().map(|&k| extra(&viscous, k) / rate[k]));
    assert!((by_damping - 0.5).abs() < 0.05, "{by_damping} N·m·s");
}

#[test]
fn a_disturbance_from_its_time_on_is_cancelled_by_the_actuator() {
    let nominal = run(&[], &[]);
    let step = both(
        "left.j2.disturbance 1 Nm at 3 s",
        "left.j2.disturbance=1Nm@3s",
        &[],
    );
    assert_eq!(status(&step), "ok", "{:#}", step.summary);
    let time = nominal.trace.col("time_s");
    let before = time.iter().filter(|&&t| t < 3.0).count();
    // Up to the tick at 3 s, whose torques are worked out before it acts,
    // the run without it to the last digit; from the next on, not.
    assert!(before > 2900);
    assert_eq!(nominal.trace.rows[..=before], step.trace.rows[..=before]);
    assert!(nominal.trace.rows[before + 1] != step.trace.rows[before + 1]);
    // From 3.5 s on the actuator gives about 1 N·m less, so that joint 2
    // gets what it got before (the closed chain through the crate lets the
    // other joints and the right arm take a few per cent of it).
    let (tau, tau_step) = (nominal.trace.col("l2_torque"), step.trace.col("l2_torque"));
    let shift = mean(
        (0..time.len())
            .filter(|&k| time[k] >= 3.5)
            .map(|k| tau_step[k] - tau[k]),
    );
    assert!((shift + 1.0).abs() < 0.05, "{shift} N·m");
}

#[test]
fn a_weakened_actuator_applies_no_more_than_its_share_from_its_time_on() {
    let nominal = run(&[], &[]);
    // The left arm's joint 2 (50 N·m) keeps a fifth from 3 s on.
    let weak = both(
        "left.j2.torque_limit 0.2 at 3 s",
        "left.j2.torque_limit=0.2@3s",
        &[],
    );
    let time = weak.trace.col("time_s");
    let (tau, tau_weak) = (nominal.trace.col("l2_torque"), weak.trace.col("l2_torque"));
    let after = |k: &usize| time[*k] >= 3.0;
    let over = (0..time.len())
        .filter(after)
        .filter(|&k| tau[k].abs() > 10.0);
    // (The weakened run ends 0.1 s after 3 s: held at its limit.)
    assert!(
        over.count() > 50,
        "the nominal torque never needs more than 10 N·m"
    );
    let most = (0..time.len())
        .filter(after)
        .fold(0.0, |m, k| m.finite_max(tau_weak[k].abs()));
    assert!(most <= 10.0 + 1e-12, "{most} N·m past the weakened limit");
    let peak = (0..time.len())
        .filter(|k| !after(k))
        .fold(0.0, |m, k| m.finite_max(tau_weak[k].abs()));
    assert!(peak > 10.0, "before 3 s: at most {peak} N·m");
    // Held at its new limit, the arm cannot hold the crate up: it slips.
    let held = (0..time.len())
        .filter(after)
        .filter(|&k| (tau_weak[k].abs() - 10.0).abs() < 1e-12);
    assert!(held.count() > 20);
    assert_eq!(weak.code, 3);
}

#[test]
fn a_delayed_command_reaches_the_actuators_whole_periods_later() {
    let nominal = run(&[], &[]);
    let delayed = both("control.delay 2.5 ms", "control.delay=2.5ms", &[]);
    // The applied joint torque of row k against the link inputs of row
    // k − n: T₃ = u₃, T₂ = u₂ + u₃, T₁ = u₁ + u₂ + u₃ (docs/control.md).
    let worst_at = |r: &Ran, n: usize| {
        let mut worst = 0.0;
        for arm in ["l", "r"] {
            let u: Vec<Vec<f64>> = (1..=3)
                .map(|j| r.trace.col(&format!("{arm}{j}_u")))
                .collect();
            for j in 0..3 {
                let tau = r.trace.col(&format!("{arm}{}_torque", j + 1));
                for k in n..tau.len() {
                    let command: f64 = (j..3).map(|i| u[i][k - n]).sum();
                    worst = (tau[k] - command).abs().finite_max(worst);
                }
                // Until a command has come through, tick 0's.
                let first: f64 = (j..3).map(|i| u[i][0]).sum();
                for applied in &tau[..n] {
                    worst = (applied - first).abs().finite_max(worst);
                }
            }
        }
        worst
    };
    assert!(worst_at(&nominal, 0) < 1e-9);
    assert!(worst_at(&nominal, 3) > 1e-3);
    // 2.5 ms at 1 kHz: three periods.
    assert!(worst_at(&delayed, 3) < 1e-9, "{}", worst_at(&delayed, 3));
    assert!(worst_at(&delayed, 2) > 1e-3);
    assert_eq!(status(&delayed), "ok", "{:#}", delayed.summary);
}

#[test]
fn imperfect_encoders_make_the_controllers_work_from_estimates() {
    let nominal = run(&[], &[]);
    let coarse = both(
        "sensor.joint.resolution 0.0002 rad",
        "sensor.joint.resolution=0.0002rad",
        &[],
    );
    let noisy = both(
        "sensor.joint.noise 0.0001 rad",
        "sensor.joint.noise=0.0001rad",
        &["--seed", "4"],
    );
    let noisy_again = run(
        &[],
        &["--set", "sensor.joint.noise=0.0001rad", "--seed", "5"],
    );
    assert!(
        noisy.trace.bytes != noisy_again.trace.bytes,
        "the seed changed nothing"
    );
    // σ is worked out from the readings, the plant's state is written:
    // σ no longer follows from the written θ, θ̇ and x̂ alone, and the
    // torque varies more.
    let calm = nominal.trace.torque_variation();
    for (what, r) in [("quantized", &coarse), ("noisy", &noisy)] {
        assert_eq!(status(r), "ok", "{what}: {:#}", r.summary);
        let rough = r.trace.torque_variation();
        assert!(
            rough > 2.0 * calm,
            "{what}: {rough} against {calm} N·m a tick"
        );
    }
}

#[test]
fn a_force_sensor_that_stops_holds_its_last_reading() {
    let stops = both(
        "sensor.force.dropout at 5 s",
        "sensor.force.dropout=@5s",
        &[],
    );
    let time = stops.trace.col("time_s");
    let at = time.iter().position(|&t| t >= 5.0).expect("a row at 5 s");
    for name in [
        "force_left_x",
        "force_left_y",
        "force_right_x",
        "force_right_y",
    ] {
        let f = stops.trace.col(name);
        let held = f[at - 1];
        assert!(f[at..].iter().all(|&x| x == held), "{name} moved after 5 s");
        assert!(
            f[at - 500..at].iter().any(|&x| x != held),
            "{name} never moved"
        );
    }
    // Level III feeds the plan's force in its place: the crate is carried
    // and set down.
    assert_eq!(status(&stops), "ok", "{:#}", stops.summary);
}

#[test]
fn the_force_filter_takes_the_noise_out_of_the_torques() {
    let noise = ["--set", "sensor.force.noise=0.5N", "--seed", "2"];
    let filtered = run(&[], &noise);
    let mut off_args = noise.to_vec();
    off_args.extend(["--set", "sensor.force.filter=off"]);
    let raw = run(&[], &off_args);
    let dir = tempfile::tempdir().expect("temp dir");
    let base = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    let block = format!("sensor force {{\n  filter off\n}}\n{base}");
    std::fs::write(dir.path().join("b.task"), block).expect("write");
    let mut args = vec!["run", "b.task", "--out", "out"];
    args.extend(noise);
    assert_eq!(duet_in(dir.path(), &args, None).code, 0);
    let by_block = std::fs::read(dir.path().join("out/trace.csv")).expect("trace");
    assert!(by_block == raw.trace.bytes, "the block and --set differ");
    for r in [&filtered, &raw] {
        assert_eq!(status(r), "ok", "{:#}", r.summary);
    }
    let (smooth, rough) = (
        filtered.trace.torque_variation(),
        raw.trace.torque_variation(),
    );
    assert!(3.0 * smooth < rough, "{smooth} against {rough} N·m a tick");
}

#[test]
fn computed_torque_reads_the_force_sensor_unless_told_the_plan() {
    let args = ["--controller", "computed_torque", "--set", "crate.mass=1kg"];
    let measured = run(&[], &args);
    let mut planned_args = args.to_vec();
    planned_args.extend(["--set", "computed_torque.force=planned"]);
    let planned = run(&[], &planned_args);
    assert!(measured.trace.bytes != planned.trace.bytes);
    let worst = |r: &Ran| {
        r.summary["phases"]
            .as_array()
            .expect("phases")
            .iter()
            .filter(|p| p["name"] == "move" || p["name"] == "lift")
            .fold(0.0, |m, p| {
                m.finite_max(p["max_tip_error_m"].as_f64().expect("m"))
            })
    };
    // The crate's weight, unknown to the model, is in what the sensors read.
    let (by_sensor, by_plan) = (worst(&measured), worst(&planned));
    assert!(
        by_sensor < 0.5 * by_plan,
        "{by_sensor} m against {by_plan} m"
    );
}

#[test]
fn a_joint_pd_tuned_too_fast_fails_in_a_limit_cycle() {
    let fast = run(&[], &["--controller", "pd", "--set", "pd.bandwidth=40Hz"]);
    assert_eq!(fast.code, 3);
    let events = fast.summary["events"].as_array().expect("events");
    let failures: Vec<&Value> = events.iter().filter(|e| e["severity"] == "error").collect();
    assert_eq!(failures.len(), 1, "{events:#?}");
    assert_eq!(failures[0]["kind"], "limit_cycle");
    assert_eq!(failures[0]["code"], "duet::run::limit_cycle");
    // Its hits are the cycle's, not each a warning.
    assert!(events.len() <= 3, "{events:#?}");
    let tuned = run(&[], &["--controller", "pd"]);
    assert_eq!(status(&tuned), "ok");
}

#[test]
fn vss_carries_the_crate_against_unmodelled_friction_on_every_joint() {
    // Declared, the friction is in the interaction bound: the switching
    // gain covers it on every link.
    let mut ranges = vec!["links.mass 0.5 to 1.5".to_string()];
    let mut args = Vec::new();
    for arm in ["left", "right"] {
        for j in 1..=3 {
            ranges.push(format!("{arm}.j{j}.friction 0 Nm to 0.5 Nm"));
            args.push("--set".to_string());
            args.push(format!("{arm}.j{j}.friction=0.5Nm"));
        }
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let base = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    let block: String = ranges.iter().map(|l| format!("  {l}\n")).collect();
    let script = format!("uncertainty {{\n{block}}}\n{base}");
    std::fs::write(dir.path().join("p.task"), script).expect("write");
    let mut all = vec!["run", "p.task", "--format", "json"];
    all.extend(args.iter().map(String::as_str));
    let r = duet_in(dir.path(), &all, None);
    let summary: Value = serde_json::from_slice(&r.stdout_bytes)
        .unwrap_or_else(|e| panic!("no JSON ({e}): {}", r.stderr));
    assert_eq!(summary["status"], "ok", "{summary:#}");
    let error = summary["final_object_error_m"].as_f64().expect("error");
    assert!(error < 1e-3, "{error} m");
}

/// pick_and_place with a 30 N grip and `head` in front, run with `args`:
/// its summary and trace bytes.
fn gripped(head: &str, args: &[&str]) -> (Value, Vec<u8>) {
    let base = std::fs::read_to_string(root().join("tasks/pick_and_place.task")).expect("read");
    let grip = "grasp crate with 12 N";
    assert!(base.contains(grip), "the script's grip changed");
    let script = format!("{head}\n{}", base.replace(grip, "grasp crate with 30 N"));
    let (_, summary, trace) = run_script(&script, args);
    (summary, trace)
}

fn figure(summary: &Value, name: &str) -> f64 {
    summary[name]
        .as_f64()
        .unwrap_or_else(|| panic!("no {name}: {summary:#}"))
}

/// The filter acts on the reading's departure from the planned force, so
/// the plan's own force reaches the compensation without the filter's
/// lag: with clean readings the 30 Hz filter costs vss well under 3× the
/// unfiltered carry error (filtering the whole reading cost 4.7×, 0.112
/// against 0.024 mm, docs/control.md).
#[test]
fn the_force_filter_delays_only_what_the_plan_did_not_expect() {
    let (filtered, _) = gripped("", &[]);
    let (raw, _) = gripped("", &["--set", "sensor.force.filter=off"]);
    for s in [&filtered, &raw] {
        assert_eq!(s["status"], "ok", "{s:#}");
    }
    let (with, without) = (
        figure(&filtered, "max_carry_tip_error_m"),
        figure(&raw, "max_carry_tip_error_m"),
    );
    assert!(
        with < 3.0 * without,
        "{with} m against {without} m unfiltered"
    );
}

/// A sensor the script declares slower than 300 Hz gets a cut-off of a
/// tenth of its rate by default, the run that names 10 Hz for a 100 Hz
/// sensor byte for byte; there vss holds the 30 N squeeze within 5 % RMS
/// and carries within 0.5 mm, where the fixed 30 Hz lets the squeeze
/// error past 5 %.
#[test]
fn a_slow_sensors_default_cut_off_is_a_tenth_of_its_rate() {
    let head = "sensor force {\n  rate 100 Hz\n}\n";
    let (by_rule, trace) = gripped(head, &[]);
    let (named, named_trace) = gripped(head, &["--set", "sensor.force.filter=10Hz"]);
    assert!(
        trace == named_trace,
        "the default is not a tenth of the rate"
    );
    assert_eq!(named["status"], "ok", "{named:#}");
    let (fixed, _) = gripped(head, &["--set", "sensor.force.filter=30Hz"]);
    let squeeze = |s: &Value| figure(s, "rms_force_error_n") / 30.0;
    assert!(squeeze(&by_rule) < 0.05, "{}", squeeze(&by_rule));
    assert!(
        figure(&by_rule, "max_carry_tip_error_m") < 0.5e-3,
        "{by_rule:#}"
    );
    assert!(squeeze(&fixed) > 0.05, "{}", squeeze(&fixed));
}
