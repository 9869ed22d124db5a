//! The simulated dual arm: both arms, the objects, the fixtures, every
//! contact between them, the integrator, and what the sensors read.
//!
//! A [`Plant`] is built once from a robot and the script's objects and
//! fixtures; its storage is fixed then (at most [`MAX_OBJECTS`] objects and
//! [`MAX_FIXTURES`] boxes), so [`Plant::step`] never allocates. Controllers
//! set joint torques ([`Plant::set_torques`], saturated at the actuator
//! limits), step, and read the joint states, the tip force sensors and the
//! objects. Any non-finite or exploding value stops the run with a
//! [`SimError`] that names it. Models and defaults: `docs/dynamics.md`.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod body;
mod contact;
mod error;
mod eval;
mod integrate;
mod readout;

pub use body::{BodyState, ObjectSpec};
pub use error::{PlantError, Quantity, STATE_LIMIT, SimError, Subject};
pub use eval::ArmState;
pub use integrate::Integrator;
pub use readout::{Energy, Power, TipSensor};

use nalgebra::{Vector2, Vector3};

use crate::model::{ArmModel, Trig};
use crate::program::geometry::FixtureBox;
use crate::robot::{ArmSide, ContactParams, LinkIndex, Robot};
use contact::Anchors;
use eval::{BodyParams, Forces, Scene, State};
use integrate::Scratch;

/// Most objects a plant holds.
pub const MAX_OBJECTS: usize = crate::program::MAX_OBJECTS;
/// Most fixture boxes a plant holds (a hole is three).
pub const MAX_FIXTURES: usize = crate::program::MAX_FIXTURE_BOXES;

/// The simulated plant.
#[derive(Debug, Clone)]
pub struct Plant {
    scene: Scene,
    names: Vec<String>,
    state: State,
    /// Sines and cosines of both arms' angles in `state`, kept with it: the
    /// sensors, the watchdog and the next step all need them.
    trig: [Trig; 2],
    /// The forces [`Plant::sense`] found at `state`, for the next step's
    /// first evaluation (which then skips the anchor update it did).
    sensed: Option<Forces>,
    time: f64,
    /// The actuators' torques, after their saturation.
    torques: [Vector3<f64>; 2],
    /// Joint torques added to the actuators' (after their saturation).
    disturbance: [Vector3<f64>; 2],
    /// The share of each actuator's torque limit it can apply now.
    limit_share: [[f64; 3]; 2],
    saturated: [[bool; 3]; 2],
    integrator: Integrator,
    /// Whether `state` has passed [`Plant::check`] since it last changed.
    checked: bool,
    scratch: Box<Scratch>,
    /// Friction anchors, updated after each step.
    anchors: Box<Anchors>,
}

fn check_object(spec: &ObjectSpec) -> Result<(), PlantError> {
    let invalid = |field, rule, value| PlantError::InvalidObject {
        name: spec.name.clone(),
        field,
        rule,
        value,
    };
    for (field, value) in [
        ("width", spec.width),
        ("height", spec.height),
        ("mass", spec.mass),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(invalid(field, "a positive finite number", value));
        }
    }
    let s = &spec.state;
    let pose = [
        ("x", s.position.x),
        ("y", s.position.y),
        ("angle", s.angle),
        ("x velocity", s.velocity.x),
        ("y velocity", s.velocity.y),
        ("angular velocity", s.omega),
    ];
    for (field, value) in pose {
        if !value.is_finite() {
            return Err(invalid(field, "finite", value));
        }
    }
    Ok(())
}

fn check_friction(mu: f64) -> Result<(), PlantError> {
    if mu.is_finite() && mu >= 0.0 {
        Ok(())
    } else {
        Err(PlantError::InvalidFriction { value: mu })
    }
}

impl Plant {
    /// A plant with both arms hanging still (θ = 0), the objects at their
    /// initial states and the fixtures in place, integrating with RK4.
    pub fn new(
        robot: &Robot,
        objects: &[ObjectSpec],
        fixtures: &[FixtureBox],
    ) -> Result<Plant, PlantError> {
        if objects.len() > MAX_OBJECTS {
            return Err(PlantError::TooManyObjects {
                count: objects.len(),
                max: MAX_OBJECTS,
            });
        }
        if fixtures.len() > MAX_FIXTURES {
            return Err(PlantError::TooManyFixtures {
                count: fixtures.len(),
                max: MAX_FIXTURES,
            });
        }
        let mut state = State::default();
        let mut bodies = [BodyParams::default(); MAX_OBJECTS];
        for (i, spec) in objects.iter().enumerate() {
            check_object(spec)?;
            let half = Vector2::new(spec.width / 2.0, spec.height / 2.0);
            bodies[i] = BodyParams {
                half,
                mass: spec.mass,
                inverse_mass: 1.0 / spec.mass,
                inverse_inertia: 1.0 / spec.inertia(),
                radius: half.norm(),
                corner_mass: 1.0 / (1.0 / spec.mass + half.norm_squared() / spec.inertia()),
            };
            state.bodies[i] = spec.state;
        }
        let mut boxes = [FixtureBox::new(Vector2::zeros(), Vector2::zeros()); MAX_FIXTURES];
        for (i, fixture) in fixtures.iter().enumerate() {
            if !fixture.is_valid() {
                return Err(PlantError::InvalidFixture {
                    index: i,
                    min: [fixture.min.x, fixture.min.y],
                    max: [fixture.max.x, fixture.max.y],
                });
            }
            boxes[i] = *fixture;
        }
        let scene = Scene {
            models: [
                ArmModel::of(robot, ArmSide::Left),
                ArmModel::of(robot, ArmSide::Right),
            ],
            bodies,
            n_bodies: objects.len(),
            fixtures: boxes,
            n_fixtures: fixtures.len(),
            contact: robot.contact,
            gravity: robot.gravity,
            grip: [[robot.contact.grip_friction; MAX_OBJECTS]; 2],
            coulomb: [[0.0; 3]; 2],
        };
        Ok(Plant {
            scene,
            names: objects.iter().map(|o| o.name.clone()).collect(),
            trig: state.arm_trig(),
            sensed: None,
            state,
            time: 0.0,
            torques: [Vector3::zeros(); 2],
            disturbance: [Vector3::zeros(); 2],
            limit_share: [[1.0; 3]; 2],
            saturated: [[false; 3]; 2],
            integrator: Integrator::Rk4,
            checked: false,
            scratch: Box::default(),
            anchors: Box::default(),
        })
    }

    pub fn with_integrator(mut self, integrator: Integrator) -> Plant {
        self.integrator = integrator;
        self
    }

    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
    }

    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self, side: ArmSide) -> &ArmModel {
        &self.scene.models[side]
    }

    pub fn contact_params(&self) -> &ContactParams {
        &self.scene.contact
    }

    pub fn gravity(&self) -> f64 {
        self.scene.gravity
    }

    pub fn arm(&self, side: ArmSide) -> ArmState {
        self.state.arms[side]
    }

    /// Sines and cosines of an arm's absolute angles now.
    pub fn arm_trig(&self, side: ArmSide) -> Trig {
        self.trig[side]
    }

    /// Puts an arm in a state. Not checked here: the next [`Plant::step`]
    /// reports a non-finite value by name. Every contact's friction anchor
    /// is dropped: the next step anchors each contact where it then is.
    pub fn set_arm(&mut self, side: ArmSide, state: ArmState) {
        self.state.arms[side] = state;
        self.trig = self.state.arm_trig();
        self.placed();
    }

    /// After a body was put somewhere: check the state and re-anchor.
    fn placed(&mut self) {
        self.checked = false;
        self.sensed = None;
        self.anchors.clear();
    }

    pub fn object_count(&self) -> usize {
        self.scene.n_bodies
    }

    pub fn object(&self, index: usize) -> Option<BodyState> {
        (index < self.scene.n_bodies).then(|| self.state.bodies[index])
    }

    pub fn object_name(&self, index: usize) -> Option<&str> {
        self.names.get(index).map(String::as_str)
    }

    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Puts an object in a state (checked and re-anchored like
    /// [`Plant::set_arm`], at the next step).
    pub fn set_object(&mut self, index: usize, state: BodyState) -> Result<(), PlantError> {
        self.object_slot(index)?;
        self.state.bodies[index] = state;
        self.placed();
        Ok(())
    }

    fn object_slot(&self, index: usize) -> Result<(), PlantError> {
        if index < self.scene.n_bodies {
            Ok(())
        } else {
            Err(PlantError::NoSuchObject {
                index,
                count: self.scene.n_bodies,
            })
        }
    }

    /// The μ of a grasp: friction between one tip and one object.
    pub fn set_grip_friction(
        &mut self,
        side: ArmSide,
        object: usize,
        mu: f64,
    ) -> Result<(), PlantError> {
        self.object_slot(object)?;
        check_friction(mu)?;
        self.scene.grip[side][object] = mu;
        self.sensed = None;
        Ok(())
    }

    pub fn grip_friction(&self, side: ArmSide, object: usize) -> Option<f64> {
        (object < self.scene.n_bodies).then(|| self.scene.grip[side][object])
    }

    /// Coulomb friction of an arm's joints, N·m (each ≥ 0 and finite): a
    /// torque c_j·tanh(q̇_j / v_s) against each joint's relative rate
    /// ([`crate::program::actual::coulomb_torque`]), beside the robot file's
    /// viscous friction. None unless set.
    pub fn set_joint_friction(
        &mut self,
        side: ArmSide,
        coulomb: [f64; 3],
    ) -> Result<(), PlantError> {
        for c in coulomb {
            check_friction(c)?;
        }
        self.scene.coulomb[side] = coulomb;
        self.sensed = None;
        Ok(())
    }

    /// Joint torques added to the actuators' for the following steps, N·m,
    /// after their saturation (the limits do not bound them). Not checked
    /// here: a non-finite one shows in the next step's state.
    pub fn set_disturbance(&mut self, side: ArmSide, torque: Vector3<f64>) {
        self.disturbance[side] = torque;
    }

    /// The share (0 to 1) of its torque limit an arm's actuator of `joint`
    /// can apply from the next [`Plant::set_torques`] on.
    pub fn set_limit_share(&mut self, side: ArmSide, joint: LinkIndex, share: f64) {
        self.limit_share[side][joint] = share;
    }

    /// The torque limits of an arm's actuators now, N·m: the robot file's
    /// times the share each can still apply.
    pub fn torque_limits(&self, side: ArmSide) -> [f64; 3] {
        let file = self.scene.models[side].torque_limits();
        let share = self.limit_share[side];
        [file[0] * share[0], file[1] * share[1], file[2] * share[2]]
    }

    /// The joint torques that drive the arms: the actuators' and the
    /// disturbances.
    fn drive(&self) -> [Vector3<f64>; 2] {
        [
            self.torques[0] + self.disturbance[0],
            self.torques[1] + self.disturbance[1],
        ]
    }

    /// Commands joint torques for the following steps. Each is clamped to its
    /// actuator's limit ([`Plant::torque_limits`]), as the physical actuator
    /// would; the result says which were. A non-finite torque is an error and
    /// leaves the command unchanged.
    pub fn set_torques(
        &mut self,
        side: ArmSide,
        torque: Vector3<f64>,
    ) -> Result<[bool; 3], SimError> {
        if let Some(link) = LinkIndex::ALL.into_iter().find(|&j| !torque[j].is_finite()) {
            return Err(SimError::NonFinite {
                quantity: Quantity::Torque,
                subject: Subject::Arm { side, link },
                time: self.time,
                value: torque[link],
            });
        }
        let limits = self.torque_limits(side);
        let mut saturated = [false; 3];
        for j in LinkIndex::ALL {
            saturated[j] = torque[j].abs() > limits[j];
            self.torques[side][j] = torque[j].clamp(-limits[j], limits[j]);
        }
        self.saturated[side] = saturated;
        Ok(saturated)
    }

    /// The torques the actuators apply (after saturation; without the
    /// disturbances).
    pub fn applied_torques(&self, side: ArmSide) -> Vector3<f64> {
        self.torques[side]
    }

    /// Which joints the last [`Plant::set_torques`] clamped.
    pub fn saturated(&self, side: ArmSide) -> [bool; 3] {
        self.saturated[side]
    }

    /// Advances the simulation by `dt` seconds with the commanded torques
    /// and the friction anchors held; the anchors are updated at the state
    /// the step starts from, i.e. after the previous step. On error the
    /// state is left as it was before the step (its anchors updated).
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::InvalidStep { dt });
        }
        if !self.checked {
            self.check(&self.state, self.time)?;
        }
        let drive = self.drive();
        let start = integrate::Start {
            state: &self.state,
            trig: &self.trig,
            anchors: &mut self.anchors,
            sensed: self.sensed.as_ref(),
        };
        integrate::advance(
            self.integrator,
            &self.scene,
            start,
            &drive,
            dt,
            &mut self.scratch,
        );
        // Read where it was found, not moved: the forces are large.
        self.sensed = None;
        let time = self.time + dt;
        self.check(&self.scratch.next, time)?;
        self.state = self.scratch.next;
        self.trig = self.state.arm_trig();
        self.time = time;
        self.checked = true;
        Ok(())
    }

    /// The first non-finite or exploding value of a state, named.
    fn check(&self, state: &State, time: f64) -> Result<(), SimError> {
        let bad = |v: f64| v.is_nan() || v.abs() > STATE_LIMIT;
        for side in ArmSide::BOTH {
            let arm = &state.arms[side];
            for (quantity, values) in [
                (Quantity::Angle, &arm.theta),
                (Quantity::AngularVelocity, &arm.omega),
            ] {
                if let Some(link) = LinkIndex::ALL.into_iter().find(|&j| bad(values[j])) {
                    return Err(SimError::NonFinite {
                        quantity,
                        subject: Subject::Arm { side, link },
                        time,
                        value: values[link],
                    });
                }
            }
        }
        for (index, body) in state.bodies[..self.scene.n_bodies].iter().enumerate() {
            let values = [
                (Quantity::PositionX, body.position.x),
                (Quantity::PositionY, body.position.y),
                (Quantity::ObjectAngle, body.angle),
                (Quantity::VelocityX, body.velocity.x),
                (Quantity::VelocityY, body.velocity.y),
                (Quantity::ObjectAngularVelocity, body.omega),
            ];
            if let Some((quantity, value)) = values.into_iter().find(|(_, v)| bad(*v)) {
                return Err(SimError::NonFinite {
                    quantity,
                    subject: Subject::Object {
                        index,
                        name: self.names.get(index).cloned().unwrap_or_default(),
                    },
                    time,
                    value,
                });
            }
        }
        Ok(())
    }
}
