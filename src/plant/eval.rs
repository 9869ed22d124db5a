//! The right-hand side of the plant's equations of motion: from a state and
//! the joint torques to the state's rates, through every contact force.
//!
//! All storage is fixed-size: a [`State`] is `Copy` and the evaluation never
//! allocates, so the integrator can call it four times per step for free.

use nalgebra::{Vector2, Vector3};

use super::body::{BodyState, FixtureBox};
use super::contact::{self, ContactForce, Frame, Law};
use super::{MAX_FIXTURES, MAX_OBJECTS, TipSensor};
use crate::model::{ArmModel, Terms, Trig, sin_cos};
use crate::robot::ContactParams;

/// Angles and angular velocities of one arm (absolute angles, see
/// [`crate::model`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmState {
    pub theta: Vector3<f64>,
    pub omega: Vector3<f64>,
}

/// The whole plant's state; the same shape holds its rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct State {
    pub arms: [ArmState; 2],
    pub bodies: [BodyState; MAX_OBJECTS],
}

impl State {
    /// Sines and cosines of both arms' angles.
    #[inline]
    pub fn arm_trig(&self) -> [Trig; 2] {
        [
            Trig::new(&self.arms[0].theta),
            Trig::new(&self.arms[1].theta),
        ]
    }

    /// [`State::arm_trig`] from those of a nearby state (see [`Trig::near`]).
    #[inline]
    pub fn arm_trig_near(&self, base: &State, base_trig: &[Trig; 2]) -> [Trig; 2] {
        [
            base_trig[0].near(&base.arms[0].theta, &self.arms[0].theta),
            base_trig[1].near(&base.arms[1].theta, &self.arms[1].theta),
        ]
    }

    /// self = base + h·rate, over the arms and the first `n` bodies.
    #[inline]
    pub fn set_scaled(&mut self, base: &State, h: f64, rate: &State, n: usize) {
        for ((o, b), r) in self.arms.iter_mut().zip(&base.arms).zip(&rate.arms) {
            o.theta = b.theta + h * r.theta;
            o.omega = b.omega + h * r.omega;
        }
        for ((o, b), r) in self.bodies[..n]
            .iter_mut()
            .zip(&base.bodies[..n])
            .zip(&rate.bodies[..n])
        {
            o.position = b.position + h * r.position;
            o.angle = b.angle + h * r.angle;
            o.velocity = b.velocity + h * r.velocity;
            o.omega = b.omega + h * r.omega;
        }
    }

    /// self += h·rate, over the arms and the first `n` bodies.
    #[inline]
    pub fn accumulate(&mut self, h: f64, rate: &State, n: usize) {
        for (o, r) in self.arms.iter_mut().zip(&rate.arms) {
            o.theta += h * r.theta;
            o.omega += h * r.omega;
        }
        for (o, r) in self.bodies[..n].iter_mut().zip(&rate.bodies[..n]) {
            o.position += h * r.position;
            o.angle += h * r.angle;
            o.velocity += h * r.velocity;
            o.omega += h * r.omega;
        }
    }
}

/// Constant properties of one object.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct BodyParams {
    pub half: Vector2<f64>,
    pub mass: f64,
    pub inverse_mass: f64,
    pub inverse_inertia: f64,
    /// Half diagonal: no point of the body is farther from its centre.
    pub radius: f64,
}

/// Energy and power side results of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Extras {
    pub elastic: f64,
    pub dissipated: f64,
    pub tips: [TipSensor; 2],
}

/// Everything constant during a run.
#[derive(Debug, Clone)]
pub(crate) struct Scene {
    pub models: [ArmModel; 2],
    pub bodies: [BodyParams; MAX_OBJECTS],
    pub n_bodies: usize,
    pub fixtures: [FixtureBox; MAX_FIXTURES],
    pub n_fixtures: usize,
    pub contact: ContactParams,
    pub gravity: f64,
    /// μ of each tip against each object.
    pub grip: [[f64; MAX_OBJECTS]; 2],
}

/// Forces and moments accumulated on the bodies during one evaluation.
struct Loads {
    tip: [Vector2<f64>; 2],
    force: [Vector2<f64>; MAX_OBJECTS],
    moment: [f64; MAX_OBJECTS],
}

impl Loads {
    /// A force `f` on object `i` at world point `p`.
    #[inline]
    fn push(&mut self, i: usize, frame: &Frame, p: &Vector2<f64>, f: &Vector2<f64>) {
        self.force[i] += f;
        self.moment[i] += frame.moment(p, f);
    }
}

/// The corners of a rectangle, as signs of its half extents.
const CORNER_SIGNS: [(f64, f64); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];

impl Scene {
    fn tip_law(&self) -> Law {
        Law {
            stiffness: self.contact.tip_stiffness,
            damping: self.contact.tip_damping,
            slip_velocity: self.contact.slip_velocity,
        }
    }

    fn surface_law(&self) -> Law {
        Law {
            stiffness: self.contact.surface_stiffness,
            damping: self.contact.surface_damping,
            slip_velocity: self.contact.slip_velocity,
        }
    }

    /// Writes the rates of `state` under `torques` (already saturated) to
    /// the arms and the first bodies of `rate`; `trig` holds the sines and
    /// cosines of both arms' angles in `state`. With `RECORD` the elastic
    /// energy, the contact dissipation and the tip sensors are added to
    /// `extras`; without it the compiler drops that work.
    #[inline]
    pub fn rates<const RECORD: bool>(
        &self,
        state: &State,
        trig: &[Trig; 2],
        torques: &[Vector3<f64>; 2],
        extras: &mut Extras,
        rate: &mut State,
    ) {
        let n = self.n_bodies;
        let arms = [
            self.models[0].terms_trig(&trig[0], &state.arms[0].omega),
            self.models[1].terms_trig(&trig[1], &state.arms[1].omega),
        ];
        let mut frames = [Frame {
            centre: Vector2::zeros(),
            cos: 1.0,
            sin: 0.0,
            velocity: Vector2::zeros(),
            omega: 0.0,
        }; MAX_OBJECTS];
        for (frame, body) in frames[..n].iter_mut().zip(&state.bodies[..n]) {
            let (sin, cos) = sin_cos(body.angle);
            *frame = Frame {
                centre: body.position,
                cos,
                sin,
                velocity: body.velocity,
                omega: body.omega,
            };
        }
        let mut loads = Loads {
            tip: [Vector2::zeros(); 2],
            force: [Vector2::zeros(); MAX_OBJECTS],
            moment: [0.0; MAX_OBJECTS],
        };
        for (i, body) in self.bodies[..n].iter().enumerate() {
            loads.force[i].y = -body.mass * self.gravity;
        }

        self.tip_contacts::<RECORD>(&arms, state, &frames[..n], &mut loads, extras);
        for i in 0..n {
            for fixture in &self.fixtures[..self.n_fixtures] {
                self.fixture_contacts::<RECORD>(i, &frames[i], fixture, &mut loads, extras);
            }
            for k in (i + 1)..n {
                self.object_contacts::<RECORD>([i, k], &frames, &mut loads, extras);
            }
        }

        for (a, terms) in arms.iter().enumerate() {
            let model = &self.models[a];
            let omega = &state.arms[a].omega;
            let j = &terms.jacobian;
            let f = &loads.tip[a];
            let mut q =
                ArmModel::torque_to_generalized(&(torques[a] + model.friction_torque(omega)));
            q += Vector3::new(
                j[(0, 0)] * f.x + j[(1, 0)] * f.y,
                j[(0, 1)] * f.x + j[(1, 1)] * f.y,
                j[(0, 2)] * f.x + j[(1, 2)] * f.y,
            );
            rate.arms[a] = ArmState {
                theta: *omega,
                omega: crate::model::solve_spd3(&terms.mass, &(q - terms.bias.total())),
            };
        }
        for i in 0..n {
            let body = &self.bodies[i];
            let s = &state.bodies[i];
            rate.bodies[i] = BodyState {
                position: s.velocity,
                angle: s.omega,
                velocity: loads.force[i] * body.inverse_mass,
                omega: loads.moment[i] * body.inverse_inertia,
            };
        }
    }

    /// Each tip's pad against each object.
    fn tip_contacts<const RECORD: bool>(
        &self,
        arms: &[Terms; 2],
        state: &State,
        frames: &[Frame],
        loads: &mut Loads,
        extras: &mut Extras,
    ) {
        let law = self.tip_law();
        let pad = self.contact.pad_radius;
        for (a, terms) in arms.iter().enumerate() {
            let omega = &state.arms[a].omega;
            let tip = terms.tip;
            let j = &terms.jacobian;
            let tip_velocity = Vector2::new(
                j[(0, 0)] * omega[0] + j[(0, 1)] * omega[1] + j[(0, 2)] * omega[2],
                j[(1, 0)] * omega[0] + j[(1, 1)] * omega[1] + j[(1, 2)] * omega[2],
            );
            for (i, frame) in frames.iter().enumerate() {
                let reach = self.bodies[i].radius + pad;
                if (tip - frame.centre).norm_squared() > reach * reach {
                    continue;
                }
                let local = frame.local_point(&tip);
                let Some((depth, n_local)) =
                    contact::disc_in_rect(&local, &self.bodies[i].half, pad)
                else {
                    continue;
                };
                let normal = frame.rotate(&n_local);
                let v_rel = tip_velocity - frame.velocity_at(&tip);
                let f = contact::resolve(depth, &normal, &v_rel, &law, self.grip[a][i]);
                loads.tip[a] += f.force;
                loads.push(i, frame, &tip, &(-f.force));
                if RECORD {
                    record(extras, &f);
                    let sensor = &mut extras.tips[a];
                    sensor.force += f.force;
                    if sensor.object.is_none() || f.normal > sensor.normal {
                        sensor.object = Some(i);
                        sensor.normal = f.normal;
                        sensor.tangential = f.tangential;
                        sensor.normal_direction = normal;
                    }
                }
            }
        }
    }

    /// Object `i` against one fixture box: its corners in the box, and the
    /// box's corners in it.
    fn fixture_contacts<const RECORD: bool>(
        &self,
        i: usize,
        frame: &Frame,
        fixture: &FixtureBox,
        loads: &mut Loads,
        extras: &mut Extras,
    ) {
        let body = &self.bodies[i];
        let c = frame.centre;
        if c.x + body.radius <= fixture.min.x
            || c.x - body.radius >= fixture.max.x
            || c.y + body.radius <= fixture.min.y
            || c.y - body.radius >= fixture.max.y
        {
            return;
        }
        let law = self.surface_law();
        let mu = self.contact.surface_friction;
        for (sx, sy) in CORNER_SIGNS {
            let p = frame.world_point(&Vector2::new(sx * body.half.x, sy * body.half.y));
            if let Some((depth, normal)) = contact::point_in_box(&p, &fixture.min, &fixture.max) {
                let f = contact::resolve(depth, &normal, &frame.velocity_at(&p), &law, mu);
                loads.push(i, frame, &p, &f.force);
                if RECORD {
                    record(extras, &f);
                }
            }
        }
        for p in &fixture.corners() {
            if let Some((depth, n_local)) =
                contact::point_in_rect(&frame.local_point(p), &body.half)
            {
                let normal = frame.rotate(&n_local);
                let f = contact::resolve(depth, &normal, &(-frame.velocity_at(p)), &law, mu);
                loads.push(i, frame, p, &(-f.force));
                if RECORD {
                    record(extras, &f);
                }
            }
        }
    }

    /// Two objects: the corners of each inside the other.
    fn object_contacts<const RECORD: bool>(
        &self,
        pair: [usize; 2],
        frames: &[Frame; MAX_OBJECTS],
        loads: &mut Loads,
        extras: &mut Extras,
    ) {
        let [i, k] = pair;
        let reach = self.bodies[i].radius + self.bodies[k].radius;
        if (frames[i].centre - frames[k].centre).norm_squared() >= reach * reach {
            return;
        }
        let law = self.surface_law();
        let mu = self.contact.surface_friction;
        for (a, b) in [(i, k), (k, i)] {
            let (fa, fb) = (&frames[a], &frames[b]);
            let (ha, hb) = (self.bodies[a].half, self.bodies[b].half);
            for (sx, sy) in CORNER_SIGNS {
                let p = fa.world_point(&Vector2::new(sx * ha.x, sy * ha.y));
                let Some((depth, n_local)) = contact::point_in_rect(&fb.local_point(&p), &hb)
                else {
                    continue;
                };
                let normal = fb.rotate(&n_local);
                let v_rel = fa.velocity_at(&p) - fb.velocity_at(&p);
                let f = contact::resolve(depth, &normal, &v_rel, &law, mu);
                loads.push(a, fa, &p, &f.force);
                loads.push(b, fb, &p, &(-f.force));
                if RECORD {
                    record(extras, &f);
                }
            }
        }
    }
}

#[inline]
fn record(extras: &mut Extras, f: &ContactForce) {
    extras.elastic += f.elastic;
    extras.dissipated += f.dissipated;
}
