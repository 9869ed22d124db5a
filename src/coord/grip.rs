//! The grip force loop: the script's squeeze profile cast as reference
//! generation. Position control through a stiff contact cannot hold a force
//! (1 mm of tip error is 20 N at the default pad stiffness), so the error
//! between the profile and the measured squeeze moves both tips' references
//! along their grasp normals.
//!
//! One loop for the pair, not one per tip: it regulates the mean of the two
//! tips' normal forces and shifts both tips by the same amount, each along
//! its own normal, so that a difference between the two readings (inertia,
//! table friction at landing) cannot walk the object sideways. The law is
//! an integral, s += k_I·(F_d − F̄)·T_s, clamped at ±s_max (the clamp is the
//! anti-windup: the integrator stops at it); over the opening the shift fades
//! out linearly, never dropped at once.

/// Gains of the grip loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripGains {
    /// k_I, m/(N·s).
    pub integral: f64,
    /// s_max, m.
    pub clamp: f64,
}

impl Default for GripGains {
    fn default() -> GripGains {
        GripGains {
            integral: 3e-3,
            clamp: 8e-3,
        }
    }
}

/// The loop's state: the shift of both tips into the object, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GripLoop {
    gains: Option<GripGains>,
    shift: f64,
    /// The shift when the opening began, and its start and length, s.
    fade: Option<(f64, f64, f64)>,
}

impl GripLoop {
    /// A loop with `gains`, or none (`None`: the references are the plan's).
    pub fn new(gains: Option<GripGains>) -> GripLoop {
        GripLoop {
            gains,
            shift: 0.0,
            fade: None,
        }
    }

    pub fn shift(&self) -> f64 {
        self.shift
    }

    /// One tick while the object is held: `desired` the profile's force and
    /// `measured` the mean of the two tips' normal forces, N.
    pub fn hold(&mut self, desired: f64, measured: f64, period: f64) -> f64 {
        self.fade = None;
        if let Some(g) = self.gains {
            let s = self.shift + g.integral * (desired - measured) * period;
            self.shift = s.clamp(-g.clamp, g.clamp);
        }
        self.shift
    }

    /// One tick of the opening that runs from `start` for `length` seconds.
    pub fn open(&mut self, t: f64, start: f64, length: f64) -> f64 {
        let (from, start, length) = *self.fade.get_or_insert((self.shift, start, length));
        let left = if length > 0.0 {
            (1.0 - (t - start) / length).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.shift = from * left;
        self.shift
    }

    /// Nothing held and nothing to fade.
    pub fn idle(&mut self) {
        self.fade = None;
        self.shift = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shift_integrates_the_force_error_and_stops_at_the_clamp() {
        let mut g = GripLoop::new(Some(GripGains::default()));
        let s = g.hold(12.0, 10.0, 1e-3);
        assert!((s - 3e-3 * 2.0 * 1e-3).abs() < 1e-15);
        for _ in 0..100_000 {
            g.hold(100.0, 0.0, 1e-3);
        }
        assert_eq!(g.shift(), 8e-3);
        // Anti-windup: one tick of the opposite error moves it off the clamp.
        assert!(g.hold(0.0, 100.0, 1e-3) < 8e-3);
    }

    #[test]
    fn the_opening_fades_the_shift_to_zero() {
        let mut g = GripLoop::new(Some(GripGains::default()));
        for _ in 0..1000 {
            g.hold(20.0, 10.0, 1e-3);
        }
        let s0 = g.shift();
        assert!((g.open(1.0, 1.0, 0.2) - s0).abs() < 1e-15);
        assert!((g.open(1.1, 1.0, 0.2) - s0 / 2.0).abs() < 1e-12);
        assert!(g.open(1.2, 1.0, 0.2).abs() < 1e-12 * s0);
        assert_eq!(g.open(1.3, 1.0, 0.2), 0.0);
    }
}
