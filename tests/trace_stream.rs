//! trace.csv and run.mcap written as the run goes give the same bytes as
//! written from the whole trace after it: the rows handed over tick by
//! tick, each event known only after its tick's row (as the run reports
//! it), against every row and every event known from the start. And the
//! report's copy of the trace stays bounded, keeping evenly spaced ticks.

use duet::lang::{Context, check};
use duet::program::actual::{Actual, Given, Origin, Setting};
use duet::report::SourceFile;
use duet::report::mcap::{Recording, Stream};
use duet::robot::{ArmSide, LinkId, LinkIndex, Robot};
use duet::run::config::{Choices, setup};
use duet::run::trace::CsvTrace;
use duet::run::{Event, Outcome, Recorder, Trace};

/// pick_and_place with the left elbow pushed off its path from 3 s on:
/// the run fails with an event at its last tick.
fn disturbed() -> (SourceFile, duet::program::Program, Robot) {
    let path = format!("{}/tasks/pick_and_place.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    let program = check(&text, Context::default())
        .program
        .expect("checks clean");
    (
        SourceFile::new("pick_and_place.task", text),
        program,
        Robot::dual_planar(),
    )
}

/// A recorder that writes both files into memory as the run goes.
struct Live<'a> {
    csv: CsvTrace<Vec<u8>>,
    mcap: Stream<'a, Vec<u8>>,
}

impl Recorder for Live<'_> {
    fn row(&mut self, time: f64, phase: u32, row: &duet::run::trace::Row, events: &[Event]) {
        self.csv.row(time, phase, row).expect("csv row");
        self.mcap.row(time, phase, row, events).expect("mcap row");
    }
}

fn summary(
    file: &SourceFile,
    plan: &duet::plan::Plan,
    outcome: &Outcome,
) -> duet::report::summary::Summary {
    let controller = duet::program::settings::ControllerChoice::Vss;
    duet::report::summary::summary(file, plan, outcome, controller, 0, Vec::new())
}

/// The files from the whole trace, with `events` known from the first row.
fn after(
    rec: &Recording,
    trace: &Trace,
    events: &[Event],
    outcome: &Outcome,
) -> (Vec<u8>, Vec<u8>) {
    let mut csv = Vec::new();
    trace.write_csv(&mut csv).expect("csv");
    let mut mcap = Stream::new(rec, Vec::new()).expect("mcap");
    for k in 0..trace.len() {
        mcap.row(trace.time[k], trace.phase[k], &trace.rows[k], events)
            .expect("row");
    }
    let s = summary(rec.file, rec.plan, outcome);
    (csv, mcap.finish(events, &s).expect("finish"))
}

#[test]
fn streamed_files_are_the_whole_traces_files() {
    let (file, program, robot) = disturbed();
    let plan = duet::plan::plan(&program, &robot).plan;
    let left_elbow = LinkId::new(ArmSide::Left, LinkIndex::SECOND);
    let choices = Choices {
        actual: vec![Given {
            actual: Actual {
                setting: Setting::JointDisturbance { joint: left_elbow },
                value: 40.0,
                at: Some(3.0),
            },
            origin: Origin::CommandLine(0),
        }],
        ..Choices::default()
    };
    let mut run_setup = setup(&program, &plan, &choices);
    let rec = Recording {
        file: &file,
        program: &program,
        robot: &robot,
        plan: &plan,
        config: &run_setup.coord,
        real: &run_setup.actual,
    };
    let phases = plan.phases.iter().map(|p| p.kind).collect();
    let mut live = Live {
        csv: CsvTrace::new(Vec::new(), phases).expect("csv"),
        mcap: Stream::new(&rec, Vec::new()).expect("mcap"),
    };
    let outcome = duet::run::run_recorded(&program, &robot, &plan, &run_setup, Some(&mut live))
        .expect("runs");
    assert!(!outcome.events.is_empty(), "the disturbance fails the run");
    let s = summary(&file, &plan, &outcome);
    let csv = live.csv.finish().expect("csv");
    let mcap = live.mcap.finish(&outcome.events, &s).expect("mcap");

    run_setup.record = true;
    let whole = duet::run::run(&program, &robot, &plan, &run_setup).expect("runs");
    let trace = whole.trace.as_ref().expect("a trace");
    assert_eq!(
        trace.len(),
        outcome.sim_time.mul_add(1e3, 1.0).round() as usize
    );
    let (csv_after, mcap_after) = after(&rec, trace, &whole.events, &whole);
    assert!(csv == csv_after, "trace.csv differs");
    assert!(mcap == mcap_after, "run.mcap differs");

    // Events in the middle of the run, at a tick's time and between two
    // ticks, each made known with the first row after it (as the run
    // reports an event after its tick's row).
    let mut events = Vec::new();
    for (i, t) in [0.5, 1.0005, 1.0005, 2.2, 2.2].into_iter().enumerate() {
        let mut e = whole.events[0].clone();
        e.time = t;
        e.phase = i % plan.phases.len().max(1);
        events.push(e);
    }
    events.extend(whole.events.iter().cloned());
    let mut live = Stream::new(&rec, Vec::new()).expect("mcap");
    for k in 0..trace.len() {
        let known = events
            .iter()
            .take_while(|e| e.time < trace.time[k] || k + 1 == trace.len())
            .count();
        live.row(
            trace.time[k],
            trace.phase[k],
            &trace.rows[k],
            &events[..known],
        )
        .expect("row");
    }
    let with = Outcome {
        events: events.clone(),
        trace: None,
        ..whole.clone()
    };
    let streamed = live
        .finish(&events, &summary(&file, &plan, &with))
        .expect("mcap");
    let (_, whole_file) = after(&rec, trace, &events, &with);
    assert!(
        streamed == whole_file,
        "run.mcap with events mid-run differs"
    );
}

#[test]
fn a_bounded_trace_keeps_evenly_spaced_ticks() {
    let (_, program, robot) = disturbed();
    let plan = duet::plan::plan(&program, &robot).plan;
    let row = |k: usize| duet::run::trace::Row {
        links: duet::robot::Links::splat(duet::run::trace::LinkRow {
            theta: k as f64,
            ..Default::default()
        }),
        forces: [nalgebra::Vector2::zeros(); 2],
        object: None,
    };
    for (ticks, limit, stride) in [(100, 100, 1), (101, 100, 2), (1000, 100, 16), (5, 2, 4)] {
        let mut t = Trace::bounded(&plan, limit);
        for k in 0..ticks {
            t.push(k as f64 * 1e-3, 0, row(k));
        }
        assert!(
            t.len() <= limit,
            "{ticks} ticks: {} rows over {limit}",
            t.len()
        );
        assert_eq!(t.stride, stride, "{ticks} ticks in {limit} rows");
        assert_eq!(t.len(), ticks.div_ceil(stride));
        for (j, r) in t.rows.iter().enumerate() {
            let tick = j * t.stride;
            assert_eq!(r.links.values().next().map(|l| l.theta), Some(tick as f64));
            assert_eq!(t.time[j], tick as f64 * 1e-3);
        }
    }
}
