//! The watchdog's eye for a bang-bang limit cycle: an actuator that keeps
//! hitting its torque limit and swinging back the other way between hits,
//! so that each hit is short (and alone only a warning) but the whole is
//! a controller that has lost its grip on the joint. One joint's memory
//! ([`Cycle`]) is fed the applied torque at every tick and says when the
//! hits have gone on for longer than the tolerance.

/// The longest time between two hits of the limit that keeps them in one
/// cycle, s: a swing to the other side and back within it is one period
/// of the cycle (a cycle of 10 Hz or faster).
pub const CYCLE_GAP: f64 = 0.05;

/// One actuator's hits of its limit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cycle {
    /// When the first hit of the current cycle was, s.
    start: Option<f64>,
    /// The last tick at the limit, s, and the sign of its torque.
    last: f64,
    sign: f64,
    /// Whether the torque has crossed to the other side since the last
    /// hit.
    swung: bool,
    /// Hits in the current cycle (ticks that come to the limit after a
    /// swing).
    hits: u32,
    /// Whether the current cycle has been reported.
    reported: bool,
}

/// A cycle that has lasted past the tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Found {
    /// From its first hit to now, s.
    pub duration: f64,
    pub hits: u32,
}

impl Cycle {
    /// Looks at the tick at time `t` (s) whose applied torque is `torque`
    /// (N·m), at its limit when `saturated`; `tolerance` (s) is how long a
    /// cycle may last. Says the cycle once, at the tick it passes the
    /// tolerance.
    pub fn look(&mut self, t: f64, torque: f64, saturated: bool, tolerance: f64) -> Option<Found> {
        let sign = if torque >= 0.0 { 1.0 } else { -1.0 };
        if !saturated {
            if torque * self.sign < 0.0 {
                self.swung = true;
            }
            if self.start.is_some() && t - self.last > CYCLE_GAP {
                self.start = None;
            }
            return None;
        }
        let again = self.start.is_some() && t - self.last <= CYCLE_GAP;
        if !again {
            *self = Cycle {
                start: Some(t),
                ..Cycle::default()
            };
        } else if self.swung || sign != self.sign {
            self.hits += 1;
        }
        // Else held at the limit since the last tick: the same hit.
        self.last = t;
        self.sign = sign;
        self.swung = false;
        let start = self.start?;
        let duration = t - start;
        if self.hits >= 2 && duration > tolerance && !self.reported {
            self.reported = true;
            return Some(Found {
                duration,
                hits: self.hits,
            });
        }
        None
    }

    /// Whether the actuator is in a cycle of more than one hit (its short
    /// saturations are then the cycle's, not each a warning).
    pub fn cycling(&self) -> bool {
        self.start.is_some() && self.hits > 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feeds `torque(k)` at 1 kHz for `ticks` ticks, at the limit `limit`.
    fn feed(torque: impl Fn(usize) -> f64, ticks: usize, limit: f64) -> Option<(usize, Found)> {
        let mut c = Cycle::default();
        (0..ticks).find_map(|k| {
            let tau = torque(k).clamp(-limit, limit);
            let t = k as f64 * 1e-3;
            c.look(t, tau, tau.abs() >= limit, 0.1).map(|f| (k, f))
        })
    }

    #[test]
    fn a_torque_that_swings_between_hits_of_its_limit_is_a_cycle_past_the_tolerance() {
        // +limit, −28 N·m, +limit, ... (a joint PD tuned too fast).
        let period_two = |k: usize| if k.is_multiple_of(2) { 60.0 } else { -28.0 };
        let found = feed(period_two, 1000, 50.0);
        assert_eq!(
            found.map(|(k, f)| (k, f.hits)),
            Some((102, 51)),
            "{found:?}"
        );
        let duration = found.map_or(f64::NAN, |(_, f)| f.duration);
        assert!((duration - 0.102).abs() < 1e-12, "{duration}");
        // Bang-bang between both limits at 20 Hz.
        let square = |k: usize| {
            if (k / 25).is_multiple_of(2) {
                60.0
            } else {
                -60.0
            }
        };
        assert!(feed(square, 1000, 50.0).is_some());
    }

    #[test]
    fn a_held_saturation_a_short_burst_and_slow_hits_are_no_cycle() {
        // Held at the limit: the plain saturation check's, not a cycle.
        assert_eq!(feed(|_| 80.0, 1000, 50.0), None);
        // Hits that do not swing back (a torque pressed at the limit).
        let flicker = |k: usize| if k.is_multiple_of(2) { 60.0 } else { 49.0 };
        assert_eq!(feed(flicker, 1000, 50.0), None);
        // A cycle of 80 ms: past the tolerance, not past the gap.
        let burst = |k: usize| match k {
            0..80 if k.is_multiple_of(2) => 60.0,
            0..80 => -28.0,
            _ => 0.0,
        };
        assert_eq!(feed(burst, 1000, 50.0), None);
        // One hit every 60 ms, swinging between: slower than the gap.
        let slow = |k: usize| match k % 120 {
            0 => 60.0,
            60 => -60.0,
            _ => 0.0,
        };
        assert_eq!(feed(slow, 2000, 50.0), None);
    }
}
