//! What can be read off the plant besides its state: the tip force sensors,
//! the accelerations, and the energy and power books.

use nalgebra::{Vector2, Vector3};

use super::Plant;
use super::eval::{Extras, Preview, State, Update};
use crate::model::ArmModel;
use crate::robot::ArmSide;

/// What one tip's force sensor reads: the force the objects exert on the tip.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TipSensor {
    /// The object the tip presses on hardest, if it touches any.
    pub object: Option<usize>,
    /// Normal force of that contact, N (≥ 0; pushes the tip out of the object).
    pub normal: f64,
    /// Tangential (friction) force of that contact along t, N, where t is the
    /// normal direction turned by +90°.
    pub tangential: f64,
    /// Unit normal of that contact, out of the object toward the tip (world).
    pub normal_direction: Vector2<f64>,
    /// Sum of all contact forces on the tip, world frame, N.
    pub force: Vector2<f64>,
}

impl TipSensor {
    pub fn in_contact(&self) -> bool {
        self.object.is_some()
    }
}

/// The plant's energy, J. Potential energy is zero at y = 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    pub kinetic: f64,
    pub potential: f64,
    /// Stored in the compressed contact springs.
    pub elastic: f64,
}

impl Energy {
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential + self.elastic
    }
}

/// Power flows, W: d(energy)/dt = actuator + disturbance − dissipated
/// within a step.
/// The friction anchors' updates between steps dissipate besides, in jumps
/// that [`Plant::slip_dissipation`] adds up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Power {
    /// Σ T_j·q̇_j over both arms, with the saturated torques.
    pub actuator: f64,
    /// Σ d_j·q̇_j over both arms, of the joint disturbances
    /// ([`Plant::set_disturbance`]).
    pub disturbance: f64,
    /// Joint friction (viscous and Coulomb), contact damping and tangential
    /// damping (≥ 0 while
    /// every contact sticks). A sliding contact's anchor spring stretches
    /// past the friction cone within a step, storing k·s·v_t more than the
    /// capped force takes: that counts here as negative, and comes back as
    /// [`Plant::slip_dissipation`] when the anchor is dragged back.
    pub dissipated: f64,
}

impl Plant {
    /// One evaluation now, with the anchors as the next step's update will
    /// leave them.
    fn extras(&self) -> (Extras, Preview<'_>) {
        let mut extras = Extras::default();
        let mut preview = Preview::new(&self.anchors);
        self.scene.rates::<true>(
            &self.state,
            &self.trig,
            &self.drive(),
            &mut preview,
            &mut extras,
            &mut State::default(),
        );
        (extras, preview)
    }

    /// What the tip force sensor of one arm reads now.
    pub fn tip_sensor(&self, side: ArmSide) -> TipSensor {
        self.tip_sensors()[side]
    }

    /// Both tip sensors, as [`Plant::tip_sensors`], from an evaluation of
    /// every contact that the next [`Plant::step`] starts from instead of
    /// evaluating them again: the anchor update that ends the previous step
    /// is done here. The same numbers as `tip_sensors`, and the same step.
    pub fn sense(&mut self) -> [TipSensor; 2] {
        let mut extras = Extras::default();
        let mut update = Update::new(&mut self.anchors);
        let forces =
            self.scene
                .forces::<false, true>(&self.state, &self.trig, &mut update, &mut extras);
        update.finish();
        self.sensed = Some(forces);
        extras.tips
    }

    /// Both tip sensors, from the tip contacts alone.
    pub fn tip_sensors(&self) -> [TipSensor; 2] {
        self.scene
            .tip_sensors(&self.state, &self.trig, &mut Preview::new(&self.anchors))
    }

    /// Absolute-angle accelerations of both arms now, with the commanded
    /// torques and every contact.
    pub fn accelerations(&self) -> [Vector3<f64>; 2] {
        let mut rate = State::default();
        self.scene.rates::<false>(
            &self.state,
            &self.trig,
            &self.drive(),
            &mut Preview::new(&self.anchors),
            &mut Extras::default(),
            &mut rate,
        );
        [rate.arms[0].omega, rate.arms[1].omega]
    }

    pub fn energy(&self) -> Energy {
        let g = self.scene.gravity;
        let mut energy = Energy {
            elastic: self.extras().0.elastic,
            ..Energy::default()
        };
        for (model, arm) in self.scene.models.iter().zip(&self.state.arms) {
            energy.kinetic += model.kinetic_energy(&arm.theta, &arm.omega);
            energy.potential += model.potential_energy(&arm.theta);
        }
        for (body, s) in self
            .scene
            .bodies
            .iter()
            .zip(&self.state.bodies[..self.scene.n_bodies])
        {
            energy.kinetic += 0.5 * body.mass * s.velocity.norm_squared()
                + 0.5 * s.omega * s.omega / body.inverse_inertia;
            energy.potential += body.mass * g * s.position.y;
        }
        energy
    }

    /// Energy the friction anchors' updates have dissipated since the plant
    /// was built, J: each time a contact slid, ½·k·(s² − s'²) for its
    /// spring's stretch s cut back to s'. With it the books close over steps:
    /// E(t₁) − E(t₀) = ∫ (P_actuator − P_dissipated) dt − ΔW_slip.
    pub fn slip_dissipation(&self) -> f64 {
        self.extras().1.dissipated
    }

    /// How far one tip has slid on one object since the plant was built, m:
    /// the sum of the distances its friction anchor was dragged. It stays 0
    /// while the grasp holds (the spring's stretch, up to μ·f_n / k, is not
    /// sliding).
    pub fn grip_slip(&self, side: ArmSide, object: usize) -> Option<f64> {
        (object < self.scene.n_bodies).then(|| self.extras().1.grip_slip[side][object])
    }

    pub fn power(&self) -> Power {
        let mut power = Power {
            dissipated: self.extras().0.dissipated,
            ..Power::default()
        };
        for (a, (model, arm)) in self.scene.models.iter().zip(&self.state.arms).enumerate() {
            power.actuator += ArmModel::joint_power(&self.torques[a], &arm.omega);
            power.disturbance += ArmModel::joint_power(&self.disturbance[a], &arm.omega);
            // Friction torque times joint rate is the (negative) friction power.
            let friction =
                model.friction_torque(&arm.omega) + self.scene.coulomb_torque(a, &arm.omega);
            power.dissipated -= ArmModel::joint_power(&friction, &arm.omega);
        }
        power
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::model::{Elbow, TipPose};
    use crate::plant::{ArmState, ObjectSpec};
    use crate::program::geometry::FixtureBox;
    use crate::robot::Robot;

    /// The left arm with its pad `depth` deep into the left face of an
    /// 8 × 12 cm block: the robot, the arm's model and angles, and the block's
    /// centre.
    fn pressing(depth: f64) -> (Robot, ArmModel, Vector3<f64>, Vector2<f64>) {
        let robot = Robot::dual_planar();
        let model = ArmModel::of(&robot, ArmSide::Left);
        let pad = robot.contact.pad_radius;
        let tip = TipPose::new(0.2, -0.6, std::f64::consts::FRAC_PI_2);
        let theta = model
            .inverse_kinematics(&tip, Elbow::default_for(ArmSide::Left))
            .expect("reachable");
        (
            robot,
            model,
            theta,
            Vector2::new(0.2 + pad - depth + 0.04, -0.6),
        )
    }

    #[test]
    fn the_cheap_sensor_readout_equals_a_full_evaluation() {
        // A block whose left face the left pad presses 1 mm deep, moving.
        let (robot, _, theta, centre) = pressing(0.001);
        let mut block = ObjectSpec::new("b", 0.08, 0.12, 0.5, centre, 0.05);
        block.state.velocity = Vector2::new(0.01, -0.02);
        let mut plant = Plant::new(&robot, &[block], &[]).expect("plant");
        let omega = Vector3::new(0.1, -0.2, 0.3);
        plant.set_arm(ArmSide::Left, ArmState { theta, omega });
        // A few steps, so that anchors exist and stretch.
        for _ in 0..5 {
            plant.step(1e-4).expect("step");
        }
        let cheap = plant.tip_sensors();
        let full = plant.extras().0.tips;
        assert!(cheap[0].in_contact() && cheap[0].normal > 1.0, "{cheap:?}");
        assert!(cheap[0].tangential != 0.0);
        assert_eq!(cheap, full);
    }

    /// `sense` reads what `tip_sensors` reads, and the steps that start from
    /// its forces are the steps that evaluate them afresh, to the last bit,
    /// through a grasp that slips (anchors dragged) and torques that change.
    #[test]
    fn a_step_after_sensing_is_the_step_without() {
        let (robot, model, theta, centre) = pressing(0.002);
        let block = ObjectSpec::new("b", 0.08, 0.12, 0.5, centre, 0.05);
        // A floor under it and a wall behind it, so that the pad keeps
        // pressing and its anchor is dragged.
        let right = centre.x + 0.04;
        let fixtures = [
            FixtureBox::new(Vector2::new(0.0, -0.70), Vector2::new(0.4, -0.66)),
            FixtureBox::new(
                Vector2::new(right, -0.66),
                Vector2::new(right + 0.05, -0.50),
            ),
        ];
        let mut a = Plant::new(&robot, &[block], &fixtures).expect("plant");
        let omega = Vector3::zeros();
        a.set_arm(ArmSide::Left, ArmState { theta, omega });
        let mut b = a.clone();
        let mut touched = 0;
        for k in 0..400 {
            // Hold the arm up and push the pad into the block with 5 N,
            // and up and down with up to 8 N: past the friction cone.
            let arm = a.arm(ArmSide::Left);
            let gravity = model.bias(&arm.theta, &Vector3::zeros()).gravity;
            let j = model.jacobian(&arm.theta);
            let push = Vector3::new(5.0, 8.0 * (k as f64 * 0.05).sin(), 0.0);
            let torque = ArmModel::generalized_to_torque(&(gravity + j.transpose() * push));
            let (sa, sb) = (a.sense(), b.tip_sensors());
            assert_eq!(sa, sb, "step {k}");
            touched += usize::from(sa[0].in_contact());
            for p in [&mut a, &mut b] {
                p.set_torques(ArmSide::Left, torque).expect("finite");
                p.step(1e-3).expect("step");
            }
            assert_eq!(a.arm(ArmSide::Left), b.arm(ArmSide::Left), "step {k}");
            assert_eq!(a.object(0), b.object(0), "step {k}");
        }
        assert!(a.slip_dissipation() > 0.0 && touched > 20, "{touched}");
        assert_eq!(a.energy(), b.energy());
    }
}
