//! How the simulated plant really is, where it differs from what the script
//! believes: `sim { actual crate.mass 1.5 kg }` in a script, `--set
//! crate.mass=1.5kg` on the command line (also a part made off size,
//! `actual peg.width 5.1 cm`, joint friction and disturbances, a control
//! delay, imperfect sensors, an actuator that weakens, a force sensor that
//! stops). The planner and the controllers never see these; only the plant
//! a run drives does (and the coordinator's view of the sensors).
//!
//! [`RealPlant::resolve`] is the one place where the two are combined: the
//! script's lines first, then the command line's in order, a later value of
//! a setting replacing the earlier one (never compounding it). The names,
//! units and bounds of the settings are the language's
//! (`lang::actual::PLANT`); what each does is docs/run.md's ("What the real
//! plant is"), and the few models they need are here, so that the plant,
//! the coordinator and the planner share them: [`coulomb_torque`],
//! [`encoder_reading`], [`low_pass_gain`], [`RealPlant::delay_periods`].

use super::{FixtureId, FixtureShape, ObjectId, Program};
use crate::robot::{ArmSide, LinkId, Robot};
use crate::span::Span;

/// The joint rate at which Coulomb friction reaches tanh(1) ≈ 76 % of its
/// magnitude, rad/s: the friction torque is c·tanh(q̇/v_s), smooth so that
/// RK4 integrates it. Its slope at rest, c/v_s, acts as a viscous damping:
/// explicit RK4 with step h stays stable on a joint of inertia I while
/// c·h/(v_s·I) < 2.78 (docs/run.md gives the figures of the built-in arm).
pub const FRICTION_SMOOTHING: f64 = 0.1;

/// Cut-off of the low-pass on the estimated joint velocity, Hz: with an
/// encoder that is noisy or quantized, the velocity the controllers get is
/// the backward difference of the readings over a control period, through a
/// first-order low-pass of this cut-off ([`low_pass_gain`]).
pub const VELOCITY_FILTER: f64 = 100.0;

/// One property of the real plant that can differ from the believed one.
/// A joint is named by the link it drives ([`LinkId`]: joint j of an arm
/// drives link j), and its rate is the relative rate q̇_j = θ̇_j − θ̇_{j−1}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setting {
    /// An object's mass, kg.
    ObjectMass { object: ObjectId },
    /// The tip–object friction coefficient of an object.
    ObjectFriction { object: ObjectId },
    /// An object's width (along its own x axis), m: a part made off size.
    ObjectWidth { object: ObjectId },
    /// A hole's opening, m: a socket made off size.
    HoleWidth { fixture: FixtureId },
    /// A link's mass, kg; its inertia scales with it. It is the link's
    /// mass whatever [`Setting::LinkMassScale`] says.
    LinkMass { link: LinkId },
    /// Every link's mass and inertia times a factor, except a link whose
    /// own mass is given.
    LinkMassScale,
    /// Coulomb friction of a joint, N·m (≥ 0): a torque of magnitude c
    /// against the joint's relative rate, [`coulomb_torque`]. The model the
    /// controllers use has none.
    JointFriction { joint: LinkId },
    /// Viscous friction of a joint, N·m·s (per rad/s of q̇_j, ≥ 0): the
    /// real plant's, in place of the robot file's `friction`, which the
    /// model believes.
    JointDamping { joint: LinkId },
    /// A joint torque added to the actuator's, N·m, any sign (after the
    /// actuator's saturation: its limit does not bound it). With a time
    /// (`at T`), 0 before T and the value from T on.
    JointDisturbance { joint: LinkId },
    /// The share (0 to 1) of the robot file's torque limit the joint's
    /// actuator can apply; with a time, 1 before it and the share from it
    /// on.
    TorqueLimitShare { joint: LinkId },
    /// How long after it is computed a torque command reaches the
    /// actuators, s (≥ 0): [`RealPlant::delay_periods`] control periods.
    ControlDelay,
    /// Standard deviation of the joint encoders' Gaussian noise, rad (≥ 0),
    /// drawn for every reading of every joint.
    JointNoise,
    /// The joint encoders' resolution, rad (≥ 0): a reading is rounded to a
    /// whole number of it ([`encoder_reading`]).
    JointResolution,
    /// Standard deviation of the force sensors' noise, N: the real sensor's,
    /// where `sensor force { noise }` is what the planner and the
    /// controllers believe.
    ForceNoise,
    /// How often the force sensors take a reading, Hz: the real sensor's,
    /// where `sensor force { rate }` is what the planner and the
    /// controllers believe.
    ForceRate,
    /// The time at which both force sensors stop, s: the value is the time.
    /// From it on each returns its last reading, flagged stale.
    ForceDropout,
}

/// What a setting belongs to: the first part of its name (`crate`,
/// `left`, `left.j2`, `sensor.force`, `control`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Owner {
    Object(ObjectId),
    Fixture(FixtureId),
    Arm(ArmSide),
    /// A joint, named by the link it drives.
    Joint(LinkId),
    /// Every link of both arms.
    Links,
    /// Both tips' force sensors.
    ForceSensor,
    /// The joint encoders of both arms.
    JointSensor,
    /// The control loop.
    Control,
}

impl Owner {
    /// The first part of a setting's name, as a script writes it.
    pub fn name(self, program: &Program) -> String {
        match self {
            Owner::Object(i) => program
                .objects
                .get(i)
                .map_or("?", |o| o.name.as_str())
                .to_string(),
            Owner::Fixture(i) => program
                .fixtures
                .get(i)
                .map_or("?", |f| f.name.as_str())
                .to_string(),
            Owner::Arm(side) => side.name().to_string(),
            Owner::Joint(joint) => format!("{}.j{}", joint.arm.name(), joint.index.number()),
            Owner::Links => "links".to_string(),
            Owner::ForceSensor => "sensor.force".to_string(),
            Owner::JointSensor => "sensor.joint".to_string(),
            Owner::Control => "control".to_string(),
        }
    }
}

impl Setting {
    pub fn owner(self) -> Owner {
        match self {
            Setting::ObjectMass { object }
            | Setting::ObjectFriction { object }
            | Setting::ObjectWidth { object } => Owner::Object(object),
            Setting::HoleWidth { fixture } => Owner::Fixture(fixture),
            Setting::LinkMass { link } => Owner::Arm(link.arm),
            Setting::LinkMassScale => Owner::Links,
            Setting::JointFriction { joint }
            | Setting::JointDamping { joint }
            | Setting::JointDisturbance { joint }
            | Setting::TorqueLimitShare { joint } => Owner::Joint(joint),
            Setting::ControlDelay => Owner::Control,
            Setting::JointNoise | Setting::JointResolution => Owner::JointSensor,
            Setting::ForceNoise | Setting::ForceRate | Setting::ForceDropout => Owner::ForceSensor,
        }
    }

    /// What the script (and the planner and the controllers with it)
    /// believes, in SI units; `None` where it believes no number
    /// ([`Setting::unbelieved`] says what).
    pub fn believed(self, program: &Program, robot: &Robot) -> Option<f64> {
        let link = |link: LinkId| &robot.arm(link.arm).links[link.index];
        match self {
            Setting::ObjectMass { object } => program.objects.get(object).map(|o| o.mass),
            Setting::ObjectFriction { object } => program.objects.get(object)?.friction,
            Setting::ObjectWidth { object } => program.objects.get(object).map(|o| o.width),
            Setting::HoleWidth { fixture } => match program.fixtures.get(fixture)?.shape {
                FixtureShape::Hole { width, .. } => Some(width),
                FixtureShape::Box { .. } => None,
            },
            Setting::LinkMass { link: l } => Some(link(l).mass),
            Setting::LinkMassScale | Setting::TorqueLimitShare { .. } => Some(1.0),
            Setting::JointDamping { joint } => Some(link(joint).friction),
            Setting::JointFriction { .. }
            | Setting::JointDisturbance { .. }
            | Setting::ControlDelay
            | Setting::JointNoise
            | Setting::JointResolution => Some(0.0),
            Setting::ForceNoise => Some(program.settings.force.noise),
            Setting::ForceRate => Some(program.settings.force.rate),
            Setting::ForceDropout => None,
        }
    }

    /// What the script believes of a setting it has no number for, in
    /// words: a friction the object does not declare is each grasp's own;
    /// a force sensor never stops.
    pub fn unbelieved(self) -> &'static str {
        match self {
            Setting::ForceDropout => "never",
            _ => "each grasp's own",
        }
    }
}

/// One value a script line or a `--set` gives a setting, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actual {
    pub setting: Setting,
    pub value: f64,
    /// `at T`: the time (s, ≥ 0) from which the value holds, for a setting
    /// that steps ([`Setting::JointDisturbance`],
    /// [`Setting::TorqueLimitShare`]); before it the setting is as
    /// believed. `None`: from the start.
    pub at: Option<f64>,
}

/// Where a value of the real plant was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// A script's `actual` line: the span of the line.
    Script(Span),
    /// The command's `--set` of this index (0-based, in the order given).
    CommandLine(usize),
    /// Sample `n` (0-based) of the script's `uncertainty` set
    /// (`Uncertainty::sample`).
    Sample(u64),
}

/// A value with where it was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Given {
    pub actual: Actual,
    pub origin: Origin,
}

/// The real plant: at most one value for each setting, with where it came
/// from. Settings without a value are as the script believes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RealPlant {
    given: Vec<Given>,
}

/// A setting whose value makes the real plant differ from the believed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    pub given: Given,
    /// What the script believes (see [`Setting::believed`]).
    pub believed: Option<f64>,
}

impl RealPlant {
    /// The real plant of `given` in the order given (a script's lines, then
    /// `--set` in order): a later value of a setting replaces the earlier
    /// one, and keeps its place in the list.
    pub fn resolve<'a>(given: impl IntoIterator<Item = &'a Given>) -> RealPlant {
        let mut out: Vec<Given> = Vec::new();
        for g in given {
            match out
                .iter_mut()
                .find(|o| o.actual.setting == g.actual.setting)
            {
                Some(earlier) => *earlier = *g,
                None => out.push(*g),
            }
        }
        RealPlant { given: out }
    }

    /// The real plant as the script alone says it is.
    pub fn of_script(program: &Program) -> RealPlant {
        RealPlant::resolve(&program.actual)
    }

    /// Each setting that has a value, once.
    pub fn given(&self) -> &[Given] {
        &self.given
    }

    /// The value of `setting`, if it has one (whatever its time).
    pub fn value(&self, setting: Setting) -> Option<f64> {
        self.actual(setting).map(|a| a.value)
    }

    /// The value and time of `setting`, if it has a value.
    pub fn actual(&self, setting: Setting) -> Option<Actual> {
        self.given
            .iter()
            .find(|g| g.actual.setting == setting)
            .map(|g| g.actual)
    }

    /// The value of `setting` at time `t` (s): its value from its time on
    /// (from the start when it has none); `None` before then, or when it
    /// has no value, where the setting is as believed.
    pub fn value_at(&self, setting: Setting, t: f64) -> Option<f64> {
        let a = self.actual(setting)?;
        a.at.is_none_or(|at| t >= at).then_some(a.value)
    }

    /// Coulomb friction of `joint`, N·m (0 unless given).
    pub fn joint_friction(&self, joint: LinkId) -> f64 {
        let setting = Setting::JointFriction { joint };
        self.value(setting).unwrap_or(0.0)
    }

    /// Viscous friction of `joint`, N·m·s: the given value, else
    /// `believed` (the robot file's `friction`).
    pub fn joint_damping(&self, joint: LinkId, believed: f64) -> f64 {
        let setting = Setting::JointDamping { joint };
        self.value(setting).unwrap_or(believed)
    }

    /// The disturbance torque on `joint` at time `t`, N·m: 0 before its
    /// time, the value from it on.
    pub fn disturbance(&self, joint: LinkId, t: f64) -> f64 {
        let setting = Setting::JointDisturbance { joint };
        self.value_at(setting, t).unwrap_or(0.0)
    }

    /// The share of its torque limit the actuator of `joint` can apply at
    /// time `t`: 1 before the share's time, the share from it on.
    pub fn torque_limit_share(&self, joint: LinkId, t: f64) -> f64 {
        let setting = Setting::TorqueLimitShare { joint };
        self.value_at(setting, t).unwrap_or(1.0)
    }

    /// The control delay, s (0 unless given).
    pub fn control_delay(&self) -> f64 {
        self.value(Setting::ControlDelay).unwrap_or(0.0)
    }

    /// The control delay in control periods of `period` s: the smallest
    /// whole number of periods not shorter than the delay (to a part in
    /// 10⁹), since a command is applied at a control tick, so one ready
    /// between two ticks waits for the next. The torque computed at tick k
    /// is applied over period k + N; over the first N periods the
    /// actuators apply the command of tick 0.
    pub fn delay_periods(&self, period: f64) -> usize {
        let periods = self.control_delay() / period;
        if !(periods.is_finite() && periods > 0.0) {
            return 0;
        }
        // The language bounds the delay (1 s), so this is a small number.
        (periods * (1.0 - 1e-9)).ceil() as usize
    }

    /// Standard deviation of the encoders' noise, rad (0 unless given).
    pub fn joint_noise(&self) -> f64 {
        self.value(Setting::JointNoise).unwrap_or(0.0)
    }

    /// The encoders' resolution, rad (0, exact, unless given).
    pub fn joint_resolution(&self) -> f64 {
        self.value(Setting::JointResolution).unwrap_or(0.0)
    }

    /// Whether the controllers get an estimated joint velocity (the
    /// encoders are noisy or quantized) rather than the plant's own
    /// ([`VELOCITY_FILTER`]).
    pub fn velocity_estimated(&self) -> bool {
        self.joint_noise() > 0.0 || self.joint_resolution() > 0.0
    }

    /// The real force sensors' noise, N: the given value, else `believed`
    /// (`sensor force { noise }`).
    pub fn force_noise(&self, believed: f64) -> f64 {
        self.value(Setting::ForceNoise).unwrap_or(believed)
    }

    /// The real force sensors' rate, Hz: the given value, else `believed`
    /// (`sensor force { rate }`).
    pub fn force_rate(&self, believed: f64) -> f64 {
        self.value(Setting::ForceRate).unwrap_or(believed)
    }

    /// When the force sensors stop, s; `None`: never.
    pub fn force_dropout(&self) -> Option<f64> {
        self.value(Setting::ForceDropout)
    }

    /// The real mass of `link`, whose robot file says `believed`: the
    /// link's own value if it has one, else `believed` times the scale on
    /// every link.
    pub fn link_mass(&self, link: LinkId, believed: f64) -> f64 {
        match self.value(Setting::LinkMass { link }) {
            Some(mass) => mass,
            None => match self.value(Setting::LinkMassScale) {
                Some(scale) => believed * scale,
                None => believed,
            },
        }
    }

    /// The settings whose value changes the plant from what the script
    /// believes, in the order of [`RealPlant::given`]. A link's own mass
    /// counts when it differs from the robot file's or from what the scale
    /// would make it (it keeps that link from the scale).
    pub fn differences(&self, program: &Program, robot: &Robot) -> Vec<Difference> {
        let scale = self.value(Setting::LinkMassScale).unwrap_or(1.0);
        self.given
            .iter()
            .filter_map(|g| {
                let believed = g.actual.setting.believed(program, robot);
                let without = match g.actual.setting {
                    Setting::LinkMass { .. } => believed.map(|b| b * scale),
                    _ => believed,
                };
                let value = Some(g.actual.value);
                (believed != value || without != value).then_some(Difference {
                    given: *g,
                    believed,
                })
            })
            .collect()
    }
}

/// The Coulomb friction torque of a joint with friction `c` (N·m) turning
/// at relative rate `rate` (rad/s): c·tanh(rate / [`FRICTION_SMOOTHING`]).
/// It acts against the motion: the plant subtracts it from the joint's
/// torque as it does the viscous term b·q̇.
pub fn coulomb_torque(c: f64, rate: f64) -> f64 {
    c * (rate / FRICTION_SMOOTHING).tanh()
}

/// What an encoder reads of a joint at angle `q` (rad) with the noise
/// sample `noise` (rad, drawn N(0, σ²) for this reading): q + noise,
/// rounded to the nearest whole number of `resolution` (rad; 0: not
/// rounded).
pub fn encoder_reading(q: f64, noise: f64, resolution: f64) -> f64 {
    let read = q + noise;
    if resolution > 0.0 {
        (read / resolution).round() * resolution
    } else {
        read
    }
}

/// The gain α of a first-order low-pass of cut-off `cutoff` (Hz) updated
/// every `period` (s): y ← y + α·(x − y), with α = 1 − exp(−2π·cutoff·period)
/// (the exact discretization of 1/(1 + s/ω_c) for an input held over the
/// period). 1 (no filtering) for a cut-off of 0 or less, which means
/// "off".
pub fn low_pass_gain(cutoff: f64, period: f64) -> f64 {
    if cutoff > 0.0 {
        1.0 - (-std::f64::consts::TAU * cutoff * period).exp()
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::LinkIndex;

    fn given(setting: Setting, value: f64, origin: Origin) -> Given {
        Given {
            actual: Actual {
                setting,
                value,
                at: None,
            },
            origin,
        }
    }

    const SCALE: Setting = Setting::LinkMassScale;
    const fn link(arm: ArmSide, index: LinkIndex) -> LinkId {
        LinkId::new(arm, index)
    }
    const LEFT_2: Setting = Setting::LinkMass {
        link: link(ArmSide::Left, LinkIndex::SECOND),
    };

    #[test]
    fn a_later_value_replaces_an_earlier_one_and_never_compounds() {
        let script = given(SCALE, 2.0, Origin::Script(Span::new(4, 30)));
        let undo = given(SCALE, 1.0, Origin::CommandLine(0));
        let real = RealPlant::resolve(&[script, undo]);
        assert_eq!(real.value(SCALE), Some(1.0));
        assert_eq!(real.given(), &[undo]);
        let right_1 = link(ArmSide::Right, LinkIndex::FIRST);
        assert_eq!(real.link_mass(right_1, 3.6), 3.6);
        // Two values on the command line: the last one counts.
        let a = given(SCALE, 1.3, Origin::CommandLine(0));
        let b = given(SCALE, 0.8, Origin::CommandLine(1));
        let real = RealPlant::resolve(&[script, a, b]);
        assert_eq!(real.value(SCALE), Some(0.8));
        assert_eq!(real.given()[0].origin, Origin::CommandLine(1));
    }

    #[test]
    fn a_links_own_mass_is_its_mass_whatever_the_scale_and_in_any_order() {
        let own = given(LEFT_2, 3.6, Origin::CommandLine(0));
        let scale = given(SCALE, 2.0, Origin::CommandLine(1));
        for real in [
            RealPlant::resolve(&[own, scale]),
            RealPlant::resolve(&[scale, own]),
        ] {
            let mass = |arm, index, believed| real.link_mass(link(arm, index), believed);
            assert_eq!(mass(ArmSide::Left, LinkIndex::SECOND, 3.0), 3.6);
            assert_eq!(mass(ArmSide::Left, LinkIndex::FIRST, 4.0), 8.0);
            assert_eq!(mass(ArmSide::Right, LinkIndex::SECOND, 3.2), 6.4);
        }
    }
}

#[cfg(test)]
mod model_tests {
    use super::*;
    use crate::robot::LinkIndex;

    const fn link(arm: ArmSide, index: LinkIndex) -> LinkId {
        LinkId::new(arm, index)
    }
    const LEFT_J2: LinkId = link(ArmSide::Left, LinkIndex::SECOND);

    fn plant(list: &[(Setting, f64, Option<f64>)]) -> RealPlant {
        let given: Vec<Given> = list
            .iter()
            .enumerate()
            .map(|(i, &(setting, value, at))| Given {
                actual: Actual { setting, value, at },
                origin: Origin::CommandLine(i),
            })
            .collect();
        RealPlant::resolve(&given)
    }

    #[test]
    fn a_step_holds_from_its_time_on_and_the_believed_value_before() {
        let joint = LEFT_J2;
        let real = plant(&[
            (Setting::JointDisturbance { joint }, -2.0, Some(3.0)),
            (Setting::TorqueLimitShare { joint }, 0.25, Some(1.5)),
            (Setting::JointFriction { joint }, 0.5, None),
        ]);
        assert_eq!(real.disturbance(joint, 2.999), 0.0);
        assert_eq!(real.disturbance(joint, 3.0), -2.0);
        let right_2 = link(ArmSide::Right, LinkIndex::SECOND);
        assert_eq!(real.disturbance(right_2, 5.0), 0.0);
        assert_eq!(real.torque_limit_share(joint, 1.0), 1.0);
        assert_eq!(real.torque_limit_share(joint, 1.5), 0.25);
        let left_1 = link(ArmSide::Left, LinkIndex::FIRST);
        assert_eq!(real.torque_limit_share(left_1, 9.0), 1.0);
        // Without a time, from the start.
        assert_eq!(
            real.value_at(Setting::JointFriction { joint }, 0.0),
            Some(0.5)
        );
        assert_eq!(
            real.joint_friction(link(ArmSide::Left, LinkIndex::LAST)),
            0.0
        );
        assert_eq!(real.joint_damping(joint, 0.2), 0.2);
        assert!(!real.velocity_estimated());
        assert_eq!(real.force_rate(1000.0), 1000.0);
        assert_eq!(real.force_dropout(), None);
        let sensors = plant(&[
            (Setting::JointResolution, 1e-3, None),
            (Setting::ForceRate, 100.0, None),
            (Setting::ForceDropout, 4.0, None),
        ]);
        assert!(sensors.velocity_estimated());
        assert_eq!(sensors.force_rate(1000.0), 100.0);
        assert_eq!(sensors.force_noise(0.05), 0.05);
        assert_eq!(sensors.force_dropout(), Some(4.0));
    }

    #[test]
    fn a_delay_is_the_next_whole_number_of_control_periods() {
        let delay = |d: f64| plant(&[(Setting::ControlDelay, d, None)]).delay_periods(1e-3);
        assert_eq!(plant(&[]).delay_periods(1e-3), 0);
        assert_eq!(delay(0.0), 0);
        assert_eq!(delay(0.2e-3), 1);
        assert_eq!(delay(1e-3), 1);
        // 3 ms in 1 ms periods, whatever the rounding of 0.003 / 0.001.
        assert_eq!(delay(3e-3), 3);
        assert_eq!(delay(3.5e-3), 4);
        assert_eq!(delay(1.0), 1000);
    }

    #[test]
    fn friction_is_smooth_odd_and_saturates_at_its_magnitude() {
        assert_eq!(coulomb_torque(0.5, 0.0), 0.0);
        assert_eq!(coulomb_torque(0.5, -0.3), -coulomb_torque(0.5, 0.3));
        let at_vs = coulomb_torque(0.5, FRICTION_SMOOTHING);
        assert!((at_vs - 0.5 * 1f64.tanh()).abs() < 1e-15, "{at_vs}");
        assert!((coulomb_torque(0.5, 2.0) - 0.5).abs() < 1e-8);
        // The slope at rest is c/v_s, by a central difference.
        let h = 1e-6;
        let slope = (coulomb_torque(0.5, h) - coulomb_torque(0.5, -h)) / (2.0 * h);
        assert!((slope - 0.5 / FRICTION_SMOOTHING).abs() < 1e-6, "{slope}");
    }

    #[test]
    fn an_encoder_rounds_to_its_resolution_after_its_noise() {
        assert_eq!(encoder_reading(0.1234, 0.0, 0.0), 0.1234);
        assert_eq!(encoder_reading(0.1234, 0.001, 0.0), 0.1244);
        let r = 0.01;
        let read = encoder_reading(0.1234, 0.0, r);
        assert!((read - 0.12).abs() < 1e-15, "{read}");
        let read = encoder_reading(0.1234, 0.002, r);
        assert!((read - 0.13).abs() < 1e-15, "{read}");
        let read = encoder_reading(-0.1251, 0.0, r);
        assert!((read + 0.13).abs() < 1e-15, "{read}");
    }

    #[test]
    fn the_low_pass_gain_is_the_exact_step_of_a_first_order_lag() {
        assert_eq!(low_pass_gain(0.0, 1e-3), 1.0);
        // A step input: after n updates y = 1 − (1 − α)ⁿ = 1 − e^(−ω_c·n·T).
        let (fc, period, n) = (30.0, 1e-3, 20);
        let alpha = low_pass_gain(fc, period);
        let mut y = 0.0;
        for _ in 0..n {
            y += alpha * (1.0 - y);
        }
        let exact = 1.0 - (-std::f64::consts::TAU * fc * period * n as f64).exp();
        assert!((y - exact).abs() < 1e-12, "{y} {exact}");
    }
}
