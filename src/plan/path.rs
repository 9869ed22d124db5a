//! Time profiles of a motion: how far along (0 → 1) a path is at time τ into
//! its phase, with the first two derivatives.
//!
//! - Quintic: s = 10u³ − 15u⁴ + 6u⁵, u = τ/T; at rest at both ends.
//! - Exponential, eqs. (23)–(24) of the method: x(τ) = x_f + (x_0 − x_f)·e^(−α τ^m).
//!   As written it reaches x_f only as τ → ∞; duet rescales it so that it ends
//!   exactly on x_f at τ = T: s(τ) = (1 − e^(−α τ^m)) / (1 − e^(−α T^m)). A
//!   path that has not settled (e^(−α T^m) above [`SETTLE`]) is reported, since
//!   it would end with a jump in velocity.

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
        norm: f64,
    },
}

impl Profile {
    pub fn quintic(duration: f64) -> Profile {
        Profile::Quintic { duration }
    }

    /// The exponential profile with rate α and power m over `duration`.
    pub fn exponential(rate: f64, power: f64, duration: f64) -> Profile {
        let norm = 1.0 - (-rate * duration.powf(power)).exp();
        Profile::Exponential {
            rate,
            power,
            duration,
            norm,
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
                norm,
            } => {
                if tau >= duration {
                    return Progress::END;
                }
                let tau = tau.max(0.0);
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
                let ds = rate * power * p1 * e / norm;
                let dds = if power == 1.0 {
                    -rate * rate * e / norm
                } else {
                    rate * power * e * ((power - 1.0) * p2 - rate * power * p1 * p1) / norm
                };
                Progress {
                    s: (1.0 - e) / norm,
                    ds,
                    dds,
                }
            }
        }
    }

    /// For an exponential profile, the fraction of the way e^(−α T^m) it
    /// would still have to go at the end as written in eqs. (23)–(24).
    pub fn residual(&self) -> f64 {
        match *self {
            Profile::Quintic { .. } => 0.0,
            Profile::Exponential { norm, .. } => 1.0 - norm,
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
    fn exponential_follows_equation_23_and_ends_exactly() {
        let (alpha, m, t) = (4.0, 2.0, 2.0);
        let p = Profile::exponential(alpha, m, t);
        let norm = 1.0 - (-alpha * t.powf(m)).exp();
        for tau in [0.1, 0.5, 1.0, 1.7] {
            // x(τ) = x_f + (x_0 − x_f) e^(−α τ^m), rescaled by the norm.
            let x0: f64 = 0.2;
            let xf: f64 = 0.4;
            let eq23 = xf + (x0 - xf) * (-alpha * f64::powf(tau, m)).exp();
            let ours = x0 + (xf - x0) * p.at(tau).s;
            let rescaled = x0 + (eq23 - x0) / norm;
            assert!((ours - rescaled).abs() < 1e-15);
        }
        assert_eq!(p.at(t).s, 1.0);
        assert!(p.residual() < 1e-6);
        check_derivatives(&p, t);
        // m = 2 starts at rest with a finite acceleration 2α/norm.
        let start = p.at(0.0);
        assert_eq!(start.ds, 0.0);
        assert!((start.dds - 2.0 * alpha / norm).abs() < 1e-12);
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
