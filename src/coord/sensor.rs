//! The tip force sensors as Level III samples them: at the sensor's own rate
//! (held between samples), with seeded Gaussian noise on every component,
//! so that a run is the same for the same seed and differs for another.

use nalgebra::Vector2;

use crate::plant::TipSensor;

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
}

/// One tip's force sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSensor {
    period: f64,
    noise: f64,
    rng: Rng,
    next: f64,
    held: Reading,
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
        }
    }

    /// The reading at time `t` given what the plant's sensor sees now.
    pub fn read(&mut self, t: f64, truth: &TipSensor) -> Reading {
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
            };
            while self.next <= t + 1e-9 * self.period {
                self.next += self.period;
            }
        }
        self.held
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
}
