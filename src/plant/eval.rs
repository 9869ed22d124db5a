//! The right-hand side of the plant's equations of motion: from a state and
//! the joint torques to the state's rates, through every contact force.
//!
//! All storage is fixed-size: a [`State`] is `Copy` and the evaluation never
//! allocates, so the integrator can call it four times per step for free.

use nalgebra::{Vector2, Vector3};

use super::body::BodyState;
use super::contact::{self, Anchors, ContactForce, Frame, Law};
use super::{MAX_FIXTURES, MAX_OBJECTS, TipSensor};
use crate::model::{ArmModel, Terms, Trig, sin_cos};
use crate::program::actual::coulomb_torque;
use crate::program::geometry::FixtureBox;
use crate::robot::{ArmSide, ContactParams};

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
    /// The smallest effective mass at a point of the body, 1/(1/m + r²/I),
    /// kg: what a corner's tangential damper pushes against.
    pub corner_mass: f64,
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
    /// Coulomb friction c of each joint of each arm, N·m
    /// ([`crate::program::actual::coulomb_torque`]); 0 for none.
    pub coulomb: [[f64; 3]; 2],
}

/// Who takes a contact's force: body A gets it at the contact point, B the
/// opposite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Party {
    Tip(usize),
    Object(usize),
    World,
}

/// One contact found at a state (see [`contact`]).
pub(crate) struct Touch {
    /// Where its anchor is kept.
    slot: usize,
    a: Party,
    b: Party,
    /// P, world, where the force acts.
    point: Vector2<f64>,
    depth: f64,
    /// Out of B, world.
    normal: Vector2<f64>,
    /// v_A(P) − v_B(P).
    v_rel: Vector2<f64>,
    /// P and the tangent in B's frame (the world's for a fixture).
    local: Vector2<f64>,
    local_tangent: Vector2<f64>,
    law: Law,
    mu: f64,
}

/// A tip's position and velocity, world.
type TipMotion = (Vector2<f64>, Vector2<f64>);

/// How an evaluation treats the friction anchors. The anchor update that
/// ends a step is done by the first evaluation of the next step, at the same
/// state ([`Update`]), so that it costs no evaluation of its own; readouts
/// in between see the anchors as that update will leave them ([`Preview`]).
pub(crate) trait Friction {
    /// The stretch contact `c` pulls with, given its normal force.
    fn stretch(&mut self, c: &Touch, normal: f64) -> f64;
}

/// The anchors as they are: the stages of a step after the first.
pub(crate) struct Held<'a>(pub &'a Anchors);

impl Friction for Held<'_> {
    #[inline]
    fn stretch(&mut self, c: &Touch, _normal: f64) -> f64 {
        self.0
            .stretch(c.slot, &c.local, &c.local_tangent)
            .unwrap_or(0.0)
    }
}

/// The anchor update, at the state a step starts from: every contact found
/// keeps its anchor, dragged onto the friction cone if its spring pulls
/// harder than μ·f_n (a new contact anchors where it is); [`Update::finish`]
/// drops every other anchor.
pub(crate) struct Update<'a> {
    anchors: &'a mut Anchors,
    next: u64,
}

impl<'a> Update<'a> {
    pub fn new(anchors: &'a mut Anchors) -> Update<'a> {
        let next = anchors.next_generation();
        Update { anchors, next }
    }

    pub fn finish(self) {
        self.anchors.finish(self.next);
    }
}

impl Friction for Update<'_> {
    #[inline]
    fn stretch(&mut self, c: &Touch, normal: f64) -> f64 {
        let drag = self.anchors.keep(
            self.next,
            c.slot,
            &c.local,
            &c.local_tangent,
            normal,
            &c.law,
            c.mu,
        );
        if let (Party::Tip(a), Party::Object(i)) = (c.a, c.b) {
            self.anchors.grip_slip[a][i] += drag.slid.abs();
        }
        drag.kept
    }
}

/// The anchors as the next update will leave them, and what that update
/// will dissipate and slide, without changing them: readouts between steps.
pub(crate) struct Preview<'a> {
    anchors: &'a Anchors,
    /// J.
    pub dissipated: f64,
    /// m, per (arm, object).
    pub grip_slip: [[f64; MAX_OBJECTS]; 2],
}

impl<'a> Preview<'a> {
    pub fn new(anchors: &'a Anchors) -> Preview<'a> {
        Preview {
            anchors,
            dissipated: anchors.dissipated,
            grip_slip: anchors.grip_slip,
        }
    }
}

impl Friction for Preview<'_> {
    #[inline]
    fn stretch(&mut self, c: &Touch, normal: f64) -> f64 {
        let held = self.anchors.stretch(c.slot, &c.local, &c.local_tangent);
        let drag = contact::drag(held, normal, &c.law, c.mu);
        self.dissipated += drag.dissipated;
        if let (Party::Tip(a), Party::Object(i)) = (c.a, c.b) {
            self.grip_slip[a][i] += drag.slid.abs();
        }
        drag.kept
    }
}

/// What an evaluation finds before the torques enter: each arm's dynamic
/// terms and the loads on the tips and the bodies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Forces {
    arms: [Terms; 2],
    loads: Loads,
}

/// Forces and moments accumulated on the bodies during one evaluation.
#[derive(Debug, Clone, Copy)]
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

    /// A force `f` on `party` at world point `p`.
    #[inline]
    fn apply(&mut self, party: Party, frames: &[Frame], p: &Vector2<f64>, f: &Vector2<f64>) {
        match party {
            Party::Tip(a) => self.tip[a] += f,
            Party::Object(i) => self.push(i, &frames[i], p, f),
            Party::World => {}
        }
    }
}

/// What a tip's sensor reads of contact `c`: the sum of its forces, and
/// the contact that presses hardest.
#[inline]
fn sense(sensors: &mut [TipSensor; 2], c: &Touch, f: &ContactForce) {
    if let (Party::Tip(a), Party::Object(i)) = (c.a, c.b) {
        let sensor = &mut sensors[a];
        sensor.force += f.force;
        if sensor.object.is_none() || f.normal > sensor.normal {
            sensor.object = Some(i);
            sensor.normal = f.normal;
            sensor.tangential = f.tangential;
            sensor.normal_direction = c.normal;
        }
    }
}

/// Damping ratio that caps a surface contact's tangential damper.
pub(crate) const TANGENTIAL_DAMPING_RATIO: f64 = 0.3;

/// The corners of a rectangle, as signs of its half extents.
const CORNER_SIGNS: [(f64, f64); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];

/// The tip's velocity J·ω (its x and y rows).
#[inline]
fn tip_motion(tip: Vector2<f64>, j: &nalgebra::Matrix3<f64>, omega: &Vector3<f64>) -> TipMotion {
    let velocity = Vector2::new(
        j[(0, 0)] * omega[0] + j[(0, 1)] * omega[1] + j[(0, 2)] * omega[2],
        j[(1, 0)] * omega[0] + j[(1, 1)] * omega[1] + j[(1, 2)] * omega[2],
    );
    (tip, velocity)
}

impl Scene {
    /// The Coulomb friction torques of arm `a`'s joints turning at `omega`
    /// (absolute rates), N·m: −c_j·tanh(q̇_j / v_s), against each joint's
    /// relative rate. A joint without friction costs nothing.
    #[inline(always)]
    pub fn coulomb_torque(&self, a: usize, omega: &Vector3<f64>) -> Vector3<f64> {
        let c = &self.coulomb[a];
        let mut t = Vector3::zeros();
        let mut before = 0.0;
        for j in 0..3 {
            if c[j] != 0.0 {
                t[j] = -coulomb_torque(c[j], omega[j] - before);
            }
            before = omega[j];
        }
        t
    }

    fn tip_law(&self) -> Law {
        Law {
            stiffness: self.contact.tip_stiffness,
            damping: self.contact.tip_damping,
            tangential_damping: self.contact.tip_damping,
        }
    }

    /// The law of a surface contact of a body whose effective mass at the
    /// contact is at least `mass`. The tangential damper is capped at
    /// 2·ζ_t·√(k·m) (ζ_t = [`TANGENTIAL_DAMPING_RATIO`]): a light body
    /// rocking on its corners would otherwise see a damper past what RK4
    /// can integrate at a 1 ms step, and never come to rest.
    fn surface_law(&self, mass: f64) -> Law {
        let k = self.contact.surface_stiffness;
        let c = self.contact.surface_damping;
        let cap = 2.0 * TANGENTIAL_DAMPING_RATIO * (k * mass).sqrt();
        Law {
            stiffness: k,
            damping: c,
            tangential_damping: c.min(cap),
        }
    }

    /// The placement of the first bodies of `state`.
    #[inline(always)]
    fn frames(&self, state: &State) -> [Frame; MAX_OBJECTS] {
        let mut frames = [Frame {
            centre: Vector2::zeros(),
            cos: 1.0,
            sin: 0.0,
            velocity: Vector2::zeros(),
            omega: 0.0,
        }; MAX_OBJECTS];
        for (frame, body) in frames[..self.n_bodies]
            .iter_mut()
            .zip(&state.bodies[..self.n_bodies])
        {
            let (sin, cos) = sin_cos(body.angle);
            *frame = Frame {
                centre: body.position,
                cos,
                sin,
                velocity: body.velocity,
                omega: body.omega,
            };
        }
        frames
    }

    /// Writes the rates of `state` under `torques` (already saturated) to
    /// the arms and the first bodies of `rate`; `trig` holds the sines and
    /// cosines of both arms' angles in `state`; `friction` gives each
    /// contact's anchor stretch. With `RECORD` the elastic energy, the
    /// contact dissipation and the tip sensors are added to `extras`; without
    /// it the compiler drops that work.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn rates<const RECORD: bool>(
        &self,
        state: &State,
        trig: &[Trig; 2],
        torques: &[Vector3<f64>; 2],
        friction: &mut impl Friction,
        extras: &mut Extras,
        rate: &mut State,
    ) {
        self.with_forces::<RECORD, RECORD, ()>(state, trig, friction, extras, |arms, loads| {
            self.rates_under(state, arms, loads, torques, rate)
        });
    }

    /// The first half of [`Scene::rates`]: the arms' dynamic terms and every
    /// contact force at `state`, which the torques do not change. With
    /// `ENERGY` the elastic energy and the dissipation are added to
    /// `extras`, with `SENSE` the tip sensors.
    #[inline(always)]
    pub fn forces<const ENERGY: bool, const SENSE: bool>(
        &self,
        state: &State,
        trig: &[Trig; 2],
        friction: &mut impl Friction,
        extras: &mut Extras,
    ) -> Forces {
        self.with_forces::<ENERGY, SENSE, Forces>(state, trig, friction, extras, |arms, loads| {
            Forces {
                arms: *arms,
                loads: *loads,
            }
        })
    }

    /// [`Scene::forces`], handed to `then` where they were found: the
    /// integrator's stages use them in place, with nothing copied.
    #[inline(always)]
    fn with_forces<const ENERGY: bool, const SENSE: bool, R>(
        &self,
        state: &State,
        trig: &[Trig; 2],
        friction: &mut impl Friction,
        extras: &mut Extras,
        then: impl FnOnce(&[Terms; 2], &Loads) -> R,
    ) -> R {
        let n = self.n_bodies;
        let arms = [
            self.models[0].terms_trig(&trig[0], &state.arms[0].omega),
            self.models[1].terms_trig(&trig[1], &state.arms[1].omega),
        ];
        let frames = self.frames(state);
        let mut loads = Loads {
            tip: [Vector2::zeros(); 2],
            force: [Vector2::zeros(); MAX_OBJECTS],
            moment: [0.0; MAX_OBJECTS],
        };
        for (i, body) in self.bodies[..n].iter().enumerate() {
            loads.force[i].y = -body.mass * self.gravity;
        }

        let tips = ArmSide::each(|side| {
            tip_motion(
                arms[side].tip,
                &arms[side].jacobian,
                &state.arms[side].omega,
            )
        });
        self.contacts(&tips, &frames, |c| {
            let f = contact::resolve(c.depth, &c.normal, &c.v_rel, &c.law, c.mu, |normal| {
                friction.stretch(c, normal)
            });
            loads.apply(c.a, &frames, &c.point, &f.force);
            loads.apply(c.b, &frames, &c.point, &(-f.force));
            if ENERGY {
                record(extras, &f);
            }
            if SENSE {
                sense(&mut extras.tips, c, &f);
            }
        });
        then(&arms, &loads)
    }

    /// The rates of `state` under `torques` from [`Scene::forces`] found
    /// there.
    #[inline]
    pub fn rates_from(
        &self,
        state: &State,
        forces: &Forces,
        torques: &[Vector3<f64>; 2],
        rate: &mut State,
    ) {
        self.rates_under(state, &forces.arms, &forces.loads, torques, rate);
    }

    /// The second half of [`Scene::rates`]: the rates of `state` under the
    /// terms and loads found at `state` and `torques`.
    #[inline(always)]
    fn rates_under(
        &self,
        state: &State,
        arms: &[Terms; 2],
        loads: &Loads,
        torques: &[Vector3<f64>; 2],
        rate: &mut State,
    ) {
        for (a, terms) in arms.iter().enumerate() {
            let model = &self.models[a];
            let omega = &state.arms[a].omega;
            let j = &terms.jacobian;
            let f = &loads.tip[a];
            let friction = model.friction_torque(omega) + self.coulomb_torque(a, omega);
            let mut q = ArmModel::torque_to_generalized(&(torques[a] + friction));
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
        for i in 0..self.n_bodies {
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

    /// What the two tip sensors read at `state`: the tip–object contacts
    /// alone, as [`Scene::rates`] records them, without the arms' dynamics
    /// and the other contacts (a readout costs a fraction of an evaluation).
    pub fn tip_sensors(
        &self,
        state: &State,
        trig: &[Trig; 2],
        friction: &mut impl Friction,
    ) -> [TipSensor; 2] {
        let tips = ArmSide::each(|side| {
            let model = &self.models[side];
            let tip = model.tip_position_trig(&trig[side]);
            tip_motion(
                tip,
                &model.jacobian_trig(&trig[side]),
                &state.arms[side].omega,
            )
        });
        let frames = self.frames(state);
        let mut sensors = [TipSensor::default(); 2];
        self.tip_contacts(&tips, &frames[..self.n_bodies], &mut |c| {
            let f = contact::resolve(c.depth, &c.normal, &c.v_rel, &c.law, c.mu, |normal| {
                friction.stretch(c, normal)
            });
            sense(&mut sensors, c, &f);
        });
        sensors
    }

    /// Every contact at a state with the tips at `tips` and the bodies at
    /// `frames`: each tip's pad against each object, each object against
    /// each fixture box, each pair of objects.
    #[inline]
    fn contacts(&self, tips: &[TipMotion; 2], frames: &[Frame], mut visit: impl FnMut(&Touch)) {
        let n = self.n_bodies;
        self.tip_contacts(tips, &frames[..n], &mut visit);
        for i in 0..n {
            for (f, fixture) in self.fixtures[..self.n_fixtures].iter().enumerate() {
                self.fixture_contacts([i, f], &frames[i], fixture, &mut visit);
            }
            for k in (i + 1)..n {
                self.object_contacts([i, k], frames, &mut visit);
            }
        }
    }

    /// Each tip's pad against each object.
    #[inline]
    fn tip_contacts(
        &self,
        tips: &[TipMotion; 2],
        frames: &[Frame],
        visit: &mut impl FnMut(&Touch),
    ) {
        let law = self.tip_law();
        let pad = self.contact.pad_radius;
        for (a, (tip, tip_velocity)) in tips.iter().enumerate() {
            for (i, frame) in frames.iter().enumerate() {
                let reach = self.bodies[i].radius + pad;
                if (tip - frame.centre).norm_squared() > reach * reach {
                    continue;
                }
                let local = frame.local_point(tip);
                let Some((depth, n_local)) =
                    contact::disc_in_rect(&local, &self.bodies[i].half, pad)
                else {
                    continue;
                };
                visit(&Touch {
                    slot: contact::tip_slot(a, i),
                    a: Party::Tip(a),
                    b: Party::Object(i),
                    point: *tip,
                    depth,
                    normal: frame.rotate(&n_local),
                    v_rel: tip_velocity - frame.velocity_at(tip),
                    local,
                    local_tangent: contact::tangent(&n_local),
                    law,
                    mu: self.grip[a][i],
                });
            }
        }
    }

    /// Object `i` against fixture box `f`: its corners in the box, and the
    /// box's corners in it.
    #[inline]
    fn fixture_contacts(
        &self,
        [i, f]: [usize; 2],
        frame: &Frame,
        fixture: &FixtureBox,
        visit: &mut impl FnMut(&Touch),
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
        let law = self.surface_law(body.corner_mass);
        let mu = self.contact.surface_friction;
        for (corner, (sx, sy)) in CORNER_SIGNS.into_iter().enumerate() {
            let p = frame.world_point(&Vector2::new(sx * body.half.x, sy * body.half.y));
            if let Some((depth, normal)) = contact::point_in_box(&p, &fixture.min, &fixture.max) {
                visit(&Touch {
                    slot: contact::corner_in_fixture_slot(i, corner, f),
                    a: Party::Object(i),
                    b: Party::World,
                    point: p,
                    depth,
                    normal,
                    v_rel: frame.velocity_at(&p),
                    local: p,
                    local_tangent: contact::tangent(&normal),
                    law,
                    mu,
                });
            }
        }
        for (corner, p) in fixture.corners().iter().enumerate() {
            let local = frame.local_point(p);
            if let Some((depth, n_local)) = contact::point_in_rect(&local, &body.half) {
                visit(&Touch {
                    slot: contact::fixture_in_object_slot(i, corner, f),
                    a: Party::World,
                    b: Party::Object(i),
                    point: *p,
                    depth,
                    normal: frame.rotate(&n_local),
                    v_rel: -frame.velocity_at(p),
                    local,
                    local_tangent: contact::tangent(&n_local),
                    law,
                    mu,
                });
            }
        }
    }

    /// Two objects: the corners of each inside the other.
    #[inline]
    fn object_contacts(&self, pair: [usize; 2], frames: &[Frame], visit: &mut impl FnMut(&Touch)) {
        let [i, k] = pair;
        let reach = self.bodies[i].radius + self.bodies[k].radius;
        if (frames[i].centre - frames[k].centre).norm_squared() >= reach * reach {
            return;
        }
        // The two bodies' corner masses in series.
        let (mi, mk) = (self.bodies[i].corner_mass, self.bodies[k].corner_mass);
        let law = self.surface_law(mi * mk / (mi + mk));
        let mu = self.contact.surface_friction;
        for (a, b) in [(i, k), (k, i)] {
            let (fa, fb) = (&frames[a], &frames[b]);
            let (ha, hb) = (self.bodies[a].half, self.bodies[b].half);
            for (corner, (sx, sy)) in CORNER_SIGNS.into_iter().enumerate() {
                let p = fa.world_point(&Vector2::new(sx * ha.x, sy * ha.y));
                let local = fb.local_point(&p);
                let Some((depth, n_local)) = contact::point_in_rect(&local, &hb) else {
                    continue;
                };
                visit(&Touch {
                    slot: contact::pair_slot(a, corner, b),
                    a: Party::Object(a),
                    b: Party::Object(b),
                    point: p,
                    depth,
                    normal: fb.rotate(&n_local),
                    v_rel: fa.velocity_at(&p) - fb.velocity_at(&p),
                    local,
                    local_tangent: contact::tangent(&n_local),
                    law,
                    mu,
                });
            }
        }
    }
}

#[inline]
fn record(extras: &mut Extras, f: &ContactForce) {
    extras.elastic += f.elastic;
    extras.dissipated += f.dissipated;
}
