//! The sensors as Level III samples them. The tip force sensors read at
//! their own rate (held between samples), with seeded Gaussian noise on
//! every component, so that a run is the same for the same seed and differs
//! for another; from a dropout's time on they return their last reading,
//! flagged stale. What the readings depart from the planned force passes
//! a first-order low-pass ([`ForceFilter`]) before Level III feeds it
//! forward. The joint encoders ([`Encoders`]) read each
//! relative joint angle with noise of their own stream and round it to
//! their resolution, and then the joints' rates are estimated from them.

use nalgebra::{Vector2, Vector3};

use crate::plant::{ArmState, TipSensor};
use crate::program::actual::{VELOCITY_FILTER, encoder_reading, low_pass_gain};

pub use crate::program::random::Rng;

/// What the coordinator reads from one tip's sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reading {
    /// The object the tip touches, if any.
    pub object: Option<usize>,
    /// Force on the tip, N.
    pub force: Vector2<f64>,
    /// Normal force of the contact, N.
    pub normal: f64,
    /// The sensor has stopped: this is its last reading, held.
    pub stale: bool,
}

/// One tip's force sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSensor {
    period: f64,
    noise: f64,
    rng: Rng,
    next: f64,
    held: Reading,
    /// When it stops, s.
    dropout: Option<f64>,
}

impl ForceSensor {
    /// A sensor sampling every `period` seconds with noise of standard
    /// deviation `noise` (N) per component.
    pub fn new(period: f64, noise: f64, seed: u64) -> ForceSensor {
        ForceSensor {
            period,
            noise,
            rng: Rng::new(seed),
            next: 0.0,
            held: Reading::default(),
            dropout: None,
        }
    }

    /// The same sensor, stopping at `dropout` (s; `None`: never).
    pub fn with_dropout(mut self, dropout: Option<f64>) -> ForceSensor {
        self.dropout = dropout;
        self
    }

    /// The reading at time `t` given what the plant's sensor sees now.
    pub fn read(&mut self, t: f64, truth: &TipSensor) -> Reading {
        if self.dropout.is_some_and(|at| t >= at) {
            self.held.stale = true;
            return self.held;
        }
        // A sample is due at every multiple of the period (to rounding).
        if t + 1e-9 * self.period >= self.next {
            let mut noise = || {
                if self.noise > 0.0 {
                    self.noise * self.rng.normal()
                } else {
                    0.0
                }
            };
            let force = truth.force + Vector2::new(noise(), noise());
            let normal = truth.normal + noise();
            self.held = Reading {
                object: truth.object,
                force,
                normal,
                stale: false,
            };
            while self.next <= t + 1e-9 * self.period {
                self.next += self.period;
            }
        }
        self.held
    }
}

/// A first-order low-pass on one tip's force, updated at every control
/// tick with the held reading: y ← y + α·(x − y), α =
/// [`low_pass_gain`]`(cut-off, control period)`, the exact discretization
/// of 1/(1 + s/ω_c) for an input held over the period. It starts at the
/// first reading. With α = 1 (cut-off off) it passes the reading as it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceFilter {
    gain: f64,
    state: Option<Vector2<f64>>,
}

impl ForceFilter {
    /// A filter of cut-off `cutoff` (Hz; 0: off) updated every `period` s.
    pub fn new(cutoff: f64, period: f64) -> ForceFilter {
        ForceFilter {
            gain: low_pass_gain(cutoff, period),
            state: None,
        }
    }

    /// The filtered force after reading `x`, N.
    pub fn update(&mut self, x: Vector2<f64>) -> Vector2<f64> {
        let y = match self.state {
            Some(y) if self.gain < 1.0 => y + (x - y) * self.gain,
            _ => x,
        };
        self.state = Some(y);
        y
    }

    /// Puts the filter's output at `y` (where the force fed forward is
    /// taken from elsewhere, so that it resumes from there).
    pub fn set(&mut self, y: Vector2<f64>) {
        self.state = Some(y);
    }
}

/// How the joint encoders read: noise σ (rad) and resolution (rad; 0:
/// exact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncoderSpec {
    pub noise: f64,
    pub resolution: f64,
}

/// Both arms' joint encoders and the velocity each arm's controllers are
/// given: the backward difference of two readings over the control period,
/// through a first-order low-pass of cut-off [`VELOCITY_FILTER`], from 0
/// (the arm starts at rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoders {
    spec: EncoderSpec,
    period: f64,
    gain: f64,
    rng: [Rng; 2],
    /// The last readings (absolute angles) and rate estimates.
    last: Option<[Vector3<f64>; 2]>,
    rate: [Vector3<f64>; 2],
}

/// The stream of the encoders' noise, apart from the force sensors'
/// (`Rng::new(2s)`, `Rng::new(2s + 1)`): `Rng::stream(seed, ENCODER_STREAM
/// + arm)`.
const ENCODER_STREAM: u64 = 0x0065_6e63_6f64_6572;

impl Encoders {
    /// Encoders read every control `period` s, their noise seeded by `seed`.
    pub fn new(spec: EncoderSpec, period: f64, seed: u64) -> Encoders {
        Encoders {
            spec,
            period,
            gain: low_pass_gain(VELOCITY_FILTER, period),
            rng: [0, 1].map(|arm| Rng::stream(seed, ENCODER_STREAM + arm)),
            last: None,
            rate: [Vector3::zeros(); 2],
        }
    }

    /// What the controllers get of both arms whose true states are `arms`:
    /// the absolute angles of the encoders' relative readings, and the
    /// estimated rates.
    pub fn read(&mut self, arms: &[ArmState; 2]) -> [ArmState; 2] {
        let spec = self.spec;
        let theta: [Vector3<f64>; 2] = std::array::from_fn(|a| {
            let rng = &mut self.rng[a];
            let t = arms[a].theta;
            let mut absolute = Vector3::zeros();
            let (mut true_before, mut read_before) = (0.0, 0.0);
            for j in 0..3 {
                let noise = if spec.noise > 0.0 {
                    spec.noise * rng.normal()
                } else {
                    0.0
                };
                let q = encoder_reading(t[j] - true_before, noise, spec.resolution);
                absolute[j] = read_before + q;
                true_before = t[j];
                read_before = absolute[j];
            }
            absolute
        });
        let last = self.last.unwrap_or(theta);
        for a in 0..2 {
            let difference = (theta[a] - last[a]) / self.period;
            self.rate[a] += (difference - self.rate[a]) * self.gain;
        }
        self.last = Some(theta);
        std::array::from_fn(|a| ArmState {
            theta: theta[a],
            omega: self.rate[a],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slow_sensor_holds_its_reading_between_samples() {
        let mut s = ForceSensor::new(0.01, 0.0, 1);
        let mut truth = TipSensor {
            normal: 1.0,
            ..TipSensor::default()
        };
        assert_eq!(s.read(0.0, &truth).normal, 1.0);
        truth.normal = 2.0;
        assert_eq!(s.read(0.005, &truth).normal, 1.0);
        assert_eq!(s.read(0.01, &truth).normal, 2.0);
    }

    #[test]
    fn a_sensor_that_stops_returns_its_last_reading_flagged_stale() {
        let mut s = ForceSensor::new(1e-3, 0.0, 1).with_dropout(Some(0.002));
        let mut truth = TipSensor {
            normal: 1.0,
            ..TipSensor::default()
        };
        assert!(!s.read(0.0, &truth).stale);
        truth.normal = 2.0;
        let last = s.read(0.001, &truth);
        assert_eq!((last.normal, last.stale), (2.0, false));
        truth.normal = 3.0;
        for t in [0.002, 0.003, 1.0] {
            let r = s.read(t, &truth);
            assert_eq!((r.normal, r.stale), (2.0, true), "{t}");
        }
    }

    #[test]
    fn the_force_filter_lags_a_step_as_a_first_order_system_and_off_passes() {
        let (fc, period) = (30.0, 1e-3);
        let mut f = ForceFilter::new(fc, period);
        assert_eq!(f.update(Vector2::zeros()), Vector2::zeros());
        let mut y = Vector2::zeros();
        for _ in 0..10 {
            y = f.update(Vector2::new(1.0, -2.0));
        }
        let exact = 1.0 - (-std::f64::consts::TAU * fc * 10.0 * period).exp();
        assert!((y.x - exact).abs() < 1e-12 && (y.y + 2.0 * exact).abs() < 1e-12);
        let mut off = ForceFilter::new(0.0, period);
        off.update(Vector2::new(5.0, 1.0));
        let x = Vector2::new(0.1, 0.7);
        assert_eq!(off.update(x), x);
    }

    #[test]
    fn encoders_round_each_relative_angle_and_estimate_the_rate() {
        let spec = EncoderSpec {
            noise: 0.0,
            resolution: 1e-3,
        };
        let mut e = Encoders::new(spec, 1e-3, 7);
        let at = |t: f64| ArmState {
            theta: Vector3::new(0.3 * t, 0.3 * t + 0.10049, 0.3 * t + 0.2),
            omega: Vector3::repeat(0.3),
        };
        let first = e.read(&[at(0.0); 2]);
        // Relative angles 0, 0.10049, 0.09951 round to 0, 0.100, 0.100.
        let want = Vector3::new(0.0, 0.1, 0.2);
        assert!(
            (first[0].theta - want).norm() < 1e-15,
            "{:?}",
            first[0].theta
        );
        assert_eq!(first[0].omega, Vector3::zeros());
        // A steady 0.3 rad/s: the estimate averages to it, and strays from
        // it by less than a count per period.
        let (mut sum, mut worst) = (0.0, 0.0f64);
        for k in 1..=1000 {
            let read = e.read(&[at(k as f64 * 1e-3); 2]);
            if k > 100 {
                sum += read[1].omega[2];
                worst = worst.max((read[1].omega[2] - 0.3).abs());
            }
            assert_eq!(read[0].omega, read[1].omega);
        }
        let mean = sum / 900.0;
        assert!((mean - 0.3).abs() < 0.01, "{mean}");
        assert!(worst > 0.05 && worst < 1.0, "{worst}");
    }
}
