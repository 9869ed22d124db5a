//! A plant step never touches the heap: counted with a global allocator
//! in this test binary of its own, per thread, so that the test harness's
//! own threads do not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Vector2, Vector3};

use duet::plant::{ArmState, Integrator, ObjectSpec, Plant};
use duet::program::geometry::FixtureBox;
use duet::robot::{ArmSide, Robot};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // try_with: a thread being torn down has no counter left.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_a_stack_on_a_table_and_reading_sensors_does_not_allocate() {
    let robot = Robot::dual_planar();
    let blocks = [
        ObjectSpec::new("a", 0.1, 0.1, 0.5, Vector2::new(0.3, -0.7), 0.0),
        ObjectSpec::new("b", 0.05, 0.05, 0.2, Vector2::new(0.3, -0.626), 0.1),
    ];
    let mut fixtures = vec![FixtureBox::slab(Vector2::new(0.3, -0.7495), 0.4, 0.05)];
    fixtures.extend(FixtureBox::hole(Vector2::new(0.1, -0.75), 0.05, 0.05));
    let mut plant = Plant::new(&robot, &blocks, &fixtures).unwrap_or_else(|e| panic!("{e}"));
    for side in ArmSide::BOTH {
        plant.set_arm(
            side,
            ArmState {
                theta: Vector3::new(0.2, 0.4, 0.6),
                omega: Vector3::new(0.1, 0.0, -0.1),
            },
        );
    }
    // Coulomb friction and a disturbance on, a weakened actuator.
    plant
        .set_joint_friction(ArmSide::Right, [0.5, 0.5, 0.5])
        .unwrap_or_else(|e| panic!("{e}"));
    let mut steps = 0;
    // The counter itself works: a Vec allocates.
    let probe = allocations();
    let boxed = std::hint::black_box(vec![1u8; 16]);
    assert_eq!(allocations() - probe, 1);
    drop(boxed);
    let before = allocations();
    for integrator in [Integrator::Rk4, Integrator::Euler] {
        plant.set_integrator(integrator);
        for _ in 0..1000 {
            plant.set_disturbance(ArmSide::Right, Vector3::new(0.5, -0.2, 0.1));
            plant.set_limit_share(ArmSide::Left, duet::robot::LinkIndex::SECOND, 0.5);
            if plant
                .set_torques(ArmSide::Left, Vector3::new(1.0, 2.0, 3.0))
                .is_ok()
                && plant.step(1e-4).is_ok()
            {
                steps += 1;
            }
            let _ = plant.tip_sensors();
            let _ = plant.energy();
            let _ = plant.power();
        }
    }
    let after = allocations();
    assert_eq!(steps, 2000);
    assert_eq!(
        after - before,
        0,
        "{} allocations in 2000 steps",
        after - before
    );
}

#[test]
fn a_control_tick_with_imperfect_sensors_does_not_allocate() {
    use duet::coord::{Coordinator, Readings};
    use duet::model::ArmModel;
    use duet::program::actual::{Actual, Given, Origin, Setting};
    use duet::run::config::{Choices, setup};

    let (robot, program, plan) = pick_and_place();
    // Noisy, quantized encoders, a noisy force sensor that stops at 5 s.
    let real = [
        (Setting::JointNoise, 1e-4, None),
        (Setting::JointResolution, 1e-4, None),
        (Setting::ForceNoise, 0.5, None),
        (Setting::ForceDropout, 5.0, None),
    ];
    let choices = Choices {
        actual: real
            .iter()
            .enumerate()
            .map(|(i, &(setting, value, at))| Given {
                actual: Actual { setting, value, at },
                origin: Origin::CommandLine(i),
            })
            .collect(),
        ..Choices::default()
    };
    let run_setup = setup(&program, &plan, &choices);
    let models = ArmSide::BOTH.map(|s| ArmModel::of(&robot, s));
    let mut coord = Coordinator::new(&plan, models, run_setup.coord.clone());
    let s = &plan.samples;
    let before = allocations();
    // Through the carry and past the dropout's 20 ms.
    for k in 4000..5100 {
        let readings = Readings::new(
            [0, 1].map(|a| ArmState {
                theta: s.arms[a].theta[k].into(),
                omega: s.arms[a].omega[k].into(),
            }),
            Default::default(),
        );
        std::hint::black_box(coord.tick(k, &readings));
    }
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "{} allocations in 1100 ticks",
        after - before
    );
}

/// Reads the allocation counter at every tick's trace row, into room made
/// before the run.
struct Counts {
    at_row: Vec<usize>,
}

impl duet::run::Recorder for Counts {
    fn row(&mut self, _: f64, _: u32, _: &duet::run::trace::Row, _: &[duet::run::Event]) {
        if self.at_row.len() < self.at_row.capacity() {
            self.at_row.push(allocations());
        }
    }
}

#[test]
fn a_whole_tick_of_a_run_does_not_allocate() {
    use duet::run::config::{Choices, setup};

    let (robot, program, plan) = pick_and_place();
    let run_setup = setup(&program, &plan, &Choices::default());
    let n = plan.samples.time.len();
    let mut counts = Counts {
        at_row: Vec::with_capacity(n),
    };
    let outcome = duet::run::run_recorded(&program, &robot, &plan, &run_setup, Some(&mut counts))
        .expect("runs");
    assert!(outcome.events.is_empty(), "{:?}", outcome.events);
    assert_eq!(counts.at_row.len(), n);
    // From one tick's row to the next: the watchdog, the plant's steps, the
    // next tick's sensors, coordinator, controllers, actuators and meter.
    let grown: Vec<(usize, usize)> = counts
        .at_row
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[1] != w[0])
        .map(|(k, w)| (k, w[1] - w[0]))
        .collect();
    assert!(
        grown.is_empty(),
        "ticks that allocate (tick, allocations): {grown:?}"
    );
}

/// The shipped pick_and_place, checked and planned on the built-in arm.
fn pick_and_place() -> (Robot, duet::program::Program, duet::plan::Plan) {
    let robot = Robot::dual_planar();
    let path = format!("{}/tasks/pick_and_place.task", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("read script");
    let program = duet::lang::check(&text, duet::lang::Context::default())
        .program
        .expect("checks clean");
    let plan = duet::plan::plan(&program, &robot).plan;
    (robot, program, plan)
}
