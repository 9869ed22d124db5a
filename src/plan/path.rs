//! Time profiles of a motion: how far along (0 → 1) a path is at time τ into
//! its phase, with the first two derivatives.
//!
//! - Quintic: s = 10u³ − 15u⁴ + 6u⁵, u = τ/T; at rest at both ends.
//! - Exponential, eqs. (23)–(24) of the method: x(τ) = x_f + (x_0 − x_f)·e^(−α τ^m),
//!   that is s = 1 − e(τ) with e(τ) = e^(−α τ^m). As written it reaches x_f
//!   only as τ → ∞, and at τ = T it still moves. duet adds a quintic end
//!   correction that takes out what is left at T, in position, velocity and
//!   acceleration, and one that takes out the acceleration it starts with:
//!
//!   s(τ) = 1 − e(τ) + e(T)·h₀(u) + T·ė(T)·h₁(u) + T²·ë(T)·h₂(u) + T²·ë(0)·g₂(u),
//!
//!   u = τ/T, h₀ = 10u³ − 15u⁴ + 6u⁵, h₁ = −4u³ + 7u⁴ − 3u⁵,
//!   h₂ = (u³ − 2u⁴ + u⁵)/2, g₂ = u²(1 − u)³/2, and ë(0) taken as 0 for
//!   m < 2 (whose unbounded start is reported). The last term takes out the
//!   acceleration 2α that eq. (23) starts with for m = 2, so that s, ṡ, s̈
//!   are 0, 0, 0 at τ = 0 and 1, 0, 0 at τ = T. A path that has not settled (e^(−α T^m) above [`SETTLE`]) is
//!   reported: the correction would then be a large part of the motion.

use crate::program::PathKind;

/// The largest fraction of the way an exponential path may still have to go
/// at the end of its phase (0.1 %).
pub const SETTLE: f64 = 1e-3;

/// Progress along a path and its rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// 0 at the start, 1 at the end.
    pub s: f64,
    /// ds/dτ, 1/s.
    pub ds: f64,
    /// d²s/dτ², 1/s².
    pub dds: f64,
}

impl Progress {
    pub const START: Progress = Progress {
        s: 0.0,
        ds: 0.0,
        dds: 0.0,
    };
    pub const END: Progress = Progress {
        s: 1.0,
        ds: 0.0,
        dds: 0.0,
    };
}

/// One axis's time profile over a phase of duration `duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    Quintic {
        duration: f64,
    },
    Exponential {
        rate: f64,
        power: f64,
        duration: f64,
        /// e(T), T·ė(T), T²·ë(T): what eq. (23) leaves at the end, taken
        /// out by the quintic end correction.
        end: [f64; 3],
        /// T²·ë(0): the acceleration eq. (23) starts with (m = 2), taken out
        /// by the quintic start correction.
        start: f64,
    },
}

impl Profile {
    pub fn quintic(duration: f64) -> Profile {
        Profile::Quintic { duration }
    }

    /// The exponential profile with rate α and power m over `duration`.
    pub fn exponential(rate: f64, power: f64, duration: f64) -> Profile {
        let at_end = eq23(rate, power, duration.max(0.0));
        // ë(0) is −2α for m = 2, 0 above, unbounded below (reported).
        let at_start = if power >= 2.0 {
            eq23(rate, power, 0.0)[2]
        } else {
            0.0
        };
        Profile::Exponential {
            rate,
            power,
            duration,
            start: duration * duration * at_start,
            end: [
                at_end[0],
                duration * at_end[1],
                duration * duration * at_end[2],
            ],
        }
    }

    /// The profiles for x (and angles) and for y of a path kind: (α, m) and
    /// (β, n) of eqs. (23)–(24).
    pub fn pair(path: PathKind, duration: f64) -> (Profile, Profile) {
        match path {
            PathKind::Quintic => (Profile::quintic(duration), Profile::quintic(duration)),
            PathKind::Exponential { alpha, m, beta, n } => (
                Profile::exponential(alpha, m, duration),
                Profile::exponential(beta, n, duration),
            ),
        }
    }

    /// How far along the path is `tau` seconds into the phase.
    pub fn at(&self, tau: f64) -> Progress {
        match *self {
            Profile::Quintic { duration } => {
                if duration <= 0.0 || tau >= duration {
                    return Progress::END;
                }
                if tau <= 0.0 {
                    return Progress::START;
                }
                let u = tau / duration;
                let (u2, u3) = (u * u, u * u * u);
                Progress {
                    s: u3 * (10.0 - 15.0 * u + 6.0 * u2),
                    ds: 30.0 * u2 * (1.0 - u) * (1.0 - u) / duration,
                    dds: 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (duration * duration),
                }
            }
            Profile::Exponential {
                rate,
                power,
                duration,
                end,
                start,
            } => {
                if duration <= 0.0 {
                    return Progress::END;
                }
                // Past the end the path stays where the formula ends.
                let tau = tau.clamp(0.0, duration);
                let [e, de, dde] = eq23(rate, power, tau);
                let u = tau / duration;
                let h = hermite(u);
                let corr = |d: usize| {
                    end[0] * h[0][d] + end[1] * h[1][d] + end[2] * h[2][d] + start * h[3][d]
                };
                Progress {
                    s: 1.0 - e + corr(0),
                    ds: -de + corr(1) / duration,
                    dds: -dde + corr(2) / (duration * duration),
                }
            }
        }
    }

    /// For an exponential profile, the fraction of the way e^(−α T^m) it
    /// would still have to go at the end as written in eqs. (23)–(24).
    pub fn residual(&self) -> f64 {
        match *self {
            Profile::Quintic { .. } => 0.0,
            Profile::Exponential { end, .. } => end[0],
        }
    }

    /// The rate α that would leave [`SETTLE`] of the way at the end.
    pub fn settling_rate(&self) -> f64 {
        match *self {
            Profile::Quintic { .. } => 0.0,
            Profile::Exponential {
                power, duration, ..
            } => (1.0 / SETTLE).ln() / duration.powf(power),
        }
    }
}

/// e(τ) = e^(−α τ^m) with its first two derivatives.
fn eq23(rate: f64, power: f64, tau: f64) -> [f64; 3] {
    // Whole powers (m = 2 is the common one) by multiplication.
    let pow = |x: f64, p: f64| {
        if p.fract() == 0.0 && p.abs() <= 16.0 {
            x.powi(p as i32)
        } else {
            x.powf(p)
        }
    };
    let e = (-rate * pow(tau, power)).exp();
    // τ^(m−1) and τ^(m−2) at τ = 0 are 0 for m > 2, 1 for m = 2.
    let p1 = if tau == 0.0 && power != 1.0 {
        0.0
    } else {
        pow(tau, power - 1.0)
    };
    let p2 = if tau == 0.0 && power != 2.0 {
        if power > 2.0 { 0.0 } else { f64::INFINITY }
    } else {
        pow(tau, power - 2.0)
    };
    let de = -rate * power * p1 * e;
    let dde = if power == 1.0 {
        rate * rate * e
    } else {
        rate * power * e * (rate * power * p1 * p1 - (power - 1.0) * p2)
    };
    [e, de, dde]
}

/// The quintic Hermite functions that end with value, slope or curvature 1
/// at u = 1 and start flat at u = 0: h₀, h₁, h₂; and g₂ = u²(1 − u)³/2,
/// with curvature 1 at u = 0 and flat at both ends otherwise; each with its
/// first two derivatives in u.
fn hermite(u: f64) -> [[f64; 3]; 4] {
    let (u2, u3) = (u * u, u * u * u);
    let v = 1.0 - u;
    [
        [
            u3 * (10.0 - 15.0 * u + 6.0 * u2),
            30.0 * u2 * (1.0 - u) * (1.0 - u),
            60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
        ],
        [
            u3 * (-4.0 + 7.0 * u - 3.0 * u2),
            u2 * (-12.0 + 28.0 * u - 15.0 * u2),
            u * (-24.0 + 84.0 * u - 60.0 * u2),
        ],
        [
            0.5 * u3 * (1.0 - 2.0 * u + u2),
            0.5 * u2 * (3.0 - 8.0 * u + 5.0 * u2),
            0.5 * u * (6.0 - 24.0 * u + 20.0 * u2),
        ],
        [
            0.5 * u2 * v * v * v,
            0.5 * u * v * v * (2.0 - 5.0 * u),
            v * (1.0 - 8.0 * u + 10.0 * u2),
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of s and ds reproduce ds and dds.
    fn check_derivatives(p: &Profile, duration: f64) {
        let h = 1e-6;
        for i in 1..100 {
            let t = duration * i as f64 / 100.0;
            let (a, b, c) = (p.at(t - h), p.at(t), p.at(t + h));
            assert!(
                ((c.s - a.s) / (2.0 * h) - b.ds).abs() < 1e-6 * (1.0 + b.ds.abs()),
                "ds at {t}"
            );
            assert!(
                ((c.ds - a.ds) / (2.0 * h) - b.dds).abs() < 1e-4 * (1.0 + b.dds.abs()),
                "dds at {t}"
            );
        }
    }

    #[test]
    fn quintic_rests_at_both_ends_and_has_consistent_rates() {
        let p = Profile::quintic(2.0);
        assert_eq!(p.at(0.0), Progress::START);
        assert_eq!(p.at(2.0), Progress::END);
        let mid = p.at(1.0);
        assert!((mid.s - 0.5).abs() < 1e-15);
        // Peak speed of a quintic is 15/8 of the mean.
        assert!((mid.ds - 1.875 / 2.0).abs() < 1e-12);
        check_derivatives(&p, 2.0);
    }

    #[test]
    fn exponential_follows_equation_23_with_the_end_correction() {
        let (alpha, m, t) = (4.0, 2.0, 2.0);
        let p = Profile::exponential(alpha, m, t);
        let e = |tau: f64| (-alpha * tau.powf(m)).exp();
        let (et, det) = (e(t), -alpha * m * t * e(t));
        let ddet = alpha * m * e(t) * (alpha * m * t * t - (m - 1.0));
        for tau in [0.0, 0.1, 0.5, 1.0, 1.7, 2.0] {
            // The documented formula, written out.
            let u = tau / t;
            let h0 = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
            let h1 = -4.0 * u.powi(3) + 7.0 * u.powi(4) - 3.0 * u.powi(5);
            let h2 = (u.powi(3) - 2.0 * u.powi(4) + u.powi(5)) / 2.0;
            let g2 = u * u * (1.0 - u).powi(3) / 2.0;
            // ë(0) = −2α for m = 2.
            let s = 1.0 - e(tau) + et * h0 + t * det * h1 + t * t * ddet * h2
                - t * t * 2.0 * alpha * g2;
            assert!((p.at(tau).s - s).abs() < 1e-15, "s at {tau}");
        }
        let end = p.at(t);
        assert!((end.s - 1.0).abs() < 1e-15);
        assert!(end.ds.abs() < 1e-15 && end.dds.abs() < 1e-14, "{end:?}");
        // Past the end it stays where the formula ends.
        assert_eq!(p.at(t + 1.0), end);
        assert!(p.residual() < 1e-6);
        check_derivatives(&p, t);
        // m = 2 starts at rest, without the acceleration 2α of eq. (23).
        let start = p.at(0.0);
        assert_eq!(start.s, 0.0);
        assert_eq!(start.ds, 0.0);
        assert!(start.dds.abs() < 1e-12, "{start:?}");
        let soon = p.at(1e-4);
        assert!(soon.dds.abs() < 1e-2, "{soon:?}");
    }

    #[test]
    fn an_exponential_that_has_just_settled_ends_at_rest() {
        // A 4 cm retreat with α 7.5, m 3 over 1 s: eq. (23) as written
        // still moves at 5e-4 m/s at T.
        let p = Profile::exponential(7.5, 3.0, 1.0);
        assert!(p.residual() < SETTLE);
        let end = p.at(1.0);
        assert!(end.ds.abs() < 1e-15 && end.dds.abs() < 1e-13, "{end:?}");
        // Continuous: eq. (23) alone would end at ṡ = 0.0124/s.
        for (h, ds, dds) in [(1e-3, 1e-5, 1e-2), (1e-5, 1e-9, 1e-4)] {
            let before = p.at(1.0 - h);
            assert!(before.ds.abs() < ds && before.dds.abs() < dds, "{before:?}");
        }
        check_derivatives(&p, 1.0);
    }

    #[test]
    fn an_unsettled_exponential_says_which_rate_would_settle() {
        let p = Profile::exponential(0.5, 2.0, 2.0);
        assert!((p.residual() - (-2.0f64).exp()).abs() < 1e-15);
        let alpha = p.settling_rate();
        let q = Profile::exponential(alpha, 2.0, 2.0);
        assert!((q.residual() - SETTLE).abs() < 1e-12);
    }
}
