//! The figures of a run, per phase: joint and tip tracking, the squeeze
//! against its profile, peak torque against the limits, chattering (the
//! total variation of each joint torque per second, and of its departure
//! from the planned torque), and how often each link's σ was outside its
//! boundary layer.

use nalgebra::Vector3;

use crate::robot::{LinkId, Links};

/// What one phase of a run measured.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PhaseFigures {
    /// Largest |θ_plan − θ| of any link, rad.
    pub max_tracking_error_rad: f64,
    /// RMS over the phase's ticks and the six links, rad.
    pub rms_tracking_error_rad: f64,
    /// Largest distance of a tip from its planned position, m.
    pub max_tip_error_m: f64,
    /// RMS of the squeeze less its profile over the ticks that hold, N.
    pub rms_force_error_n: f64,
    /// RMS of the profile over the same ticks, N (0 when nothing is held).
    pub rms_force_n: f64,
    /// Largest applied |T_j|, N·m.
    pub peak_torque_nm: f64,
    /// Largest |T_j| / limit_j.
    pub peak_torque_ratio: f64,
    /// Σ_j Σ_k |T_j,k − T_j,k−1| / duration over the six joints, N·m/s.
    pub chattering_nm_per_s: f64,
    /// The same per joint.
    pub chattering_per_joint: Links<f64>,
    /// Chattering net of the plan: Σ_j Σ_k |D_j,k − D_j,k−1| / duration,
    /// D = applied − planned joint torque, N·m/s.
    pub chattering_net_nm_per_s: f64,
    /// The share of ticks with |σ_i| > φ_i, per link (0 under a baseline,
    /// which has no σ; see [`Self::layer_ticks`]).
    pub outside_layer: Links<f64>,
    /// Ticks at which the link had a boundary layer (a sliding-mode law).
    pub layer_ticks: usize,
    /// Ticks counted.
    pub ticks: usize,
}

/// Accumulates [`PhaseFigures`] tick by tick.
#[derive(Debug, Clone, Default)]
pub struct Meter {
    figures: Vec<PhaseFigures>,
    sums: Vec<(f64, f64, f64)>,
    variation: Vec<Links<f64>>,
    net: Vec<f64>,
    outside: Vec<Links<usize>>,
    last: Option<[Vector3<f64>; 2]>,
    last_net: Option<[Vector3<f64>; 2]>,
}

/// One tick's measurements.
pub struct Sample<'a> {
    pub phase: usize,
    pub joint_error: Links<f64>,
    pub tip_error: [f64; 2],
    /// (profile, measured) when the object is held.
    pub squeeze: Option<(f64, f64)>,
    pub torques: &'a [Vector3<f64>; 2],
    /// The plan's joint torques at this tick, N·m.
    pub planned: [Vector3<f64>; 2],
    /// Each link's (σ, φ) under a sliding-mode law; `None` under a
    /// baseline.
    pub sigma: Option<Links<(f64, f64)>>,
    pub limits: &'a [[f64; 3]; 2],
}

impl Meter {
    pub fn new(phases: usize) -> Meter {
        Meter {
            figures: vec![PhaseFigures::default(); phases],
            sums: vec![(0.0, 0.0, 0.0); phases],
            variation: vec![Links::default(); phases],
            net: vec![0.0; phases],
            outside: vec![Links::default(); phases],
            last: None,
            last_net: None,
        }
    }

    pub fn add(&mut self, s: &Sample) {
        let (Some(f), Some(sum), Some(var), Some(net), Some(outside)) = (
            self.figures.get_mut(s.phase),
            self.sums.get_mut(s.phase),
            self.variation.get_mut(s.phase),
            self.net.get_mut(s.phase),
            self.outside.get_mut(s.phase),
        ) else {
            return;
        };
        f.ticks += 1;
        if let Some(sigma) = &s.sigma {
            f.layer_ticks += 1;
            for l in LinkId::ALL {
                let (sigma, phi) = sigma[l];
                // A NaN σ is outside any layer.
                if sigma.is_nan() || sigma.abs() > phi {
                    outside[l] += 1;
                }
            }
        }
        let departure = [0, 1].map(|a| s.torques[a] - s.planned[a]);
        if let Some(last) = &self.last_net {
            *net += (0..2)
                .map(|a| (departure[a] - last[a]).abs().sum())
                .sum::<f64>();
        }
        self.last_net = Some(departure);
        for &e in &s.joint_error {
            // NaN must not hide behind a max: keep it.
            f.max_tracking_error_rad = nan_max(f.max_tracking_error_rad, e.abs());
            sum.0 += e * e;
        }
        for e in s.tip_error {
            f.max_tip_error_m = nan_max(f.max_tip_error_m, e);
        }
        if let Some((want, got)) = s.squeeze {
            sum.1 += (got - want) * (got - want);
            sum.2 += want * want;
        }
        for l in LinkId::ALL {
            let t = s.torques[l.arm][l.index];
            f.peak_torque_nm = nan_max(f.peak_torque_nm, t.abs());
            f.peak_torque_ratio = nan_max(f.peak_torque_ratio, t.abs() / s.limits[l.arm][l.index]);
            if let Some(last) = &self.last {
                var[l] += (t - last[l.arm][l.index]).abs();
            }
        }
        self.last = Some(*s.torques);
    }

    /// The figures, given the time (s) the run spent in each phase.
    pub fn finish(mut self, durations: &[f64]) -> Vec<PhaseFigures> {
        for (k, f) in self.figures.iter_mut().enumerate() {
            let (sq, force, want) = self.sums[k];
            let n = f.ticks.max(1) as f64;
            f.rms_tracking_error_rad = (sq / (6.0 * n)).sqrt();
            f.rms_force_error_n = (force / n).sqrt();
            f.rms_force_n = (want / n).sqrt();
            let d = durations.get(k).copied().unwrap_or(0.0);
            if d > 0.0 {
                f.chattering_per_joint = self.variation[k].map(|v| v / d);
                f.chattering_nm_per_s = f.chattering_per_joint.values().sum();
                f.chattering_net_nm_per_s = self.net[k] / d;
            }
            if f.layer_ticks > 0 {
                let n = f.layer_ticks as f64;
                f.outside_layer = self.outside[k].map(|c| c as f64 / n);
            }
        }
        self.figures
    }
}

/// max that keeps a NaN.
pub fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_follow_the_samples_and_keep_nan() {
        let limits = [[10.0; 3]; 2];
        let mut m = Meter::new(1);
        let t0 = [Vector3::new(1.0, 0.0, 0.0), Vector3::zeros()];
        let t1 = [Vector3::new(-1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 5.0)];
        for (t, e) in [(&t0, 0.1), (&t1, -0.3)] {
            m.add(&Sample {
                phase: 0,
                joint_error: Links::from_fn(|l| if l == LinkId::ALL[0] { e } else { 0.0 }),
                tip_error: [0.0, 0.002],
                squeeze: Some((10.0, 9.0)),
                torques: t,
                planned: [Vector3::new(0.5, 0.0, 0.0), Vector3::zeros()],
                sigma: Some(Links::from_fn(|l| {
                    if l == LinkId::ALL[0] {
                        (e, 0.2)
                    } else {
                        (0.0, 0.2)
                    }
                })),
                limits: &limits,
            });
        }
        let f = m.finish(&[0.5])[0];
        // The planned torque is constant: the net variation is the same.
        assert!((f.chattering_net_nm_per_s - 14.0).abs() < 1e-12);
        // |−0.3| > 0.2 at one tick of two, on the first link alone.
        assert_eq!(f.outside_layer[LinkId::ALL[0]], 0.5);
        assert_eq!(f.outside_layer[LinkId::ALL[1]], 0.0);
        assert_eq!(f.max_tracking_error_rad, 0.3);
        assert!((f.rms_tracking_error_rad - ((0.01 + 0.09) / 12.0f64).sqrt()).abs() < 1e-15);
        assert_eq!(f.max_tip_error_m, 0.002);
        assert!((f.rms_force_error_n - 1.0).abs() < 1e-15);
        assert_eq!(f.peak_torque_ratio, 0.5);
        // |−1 − 1| + |5 − 0| over 0.5 s.
        assert!((f.chattering_nm_per_s - 14.0).abs() < 1e-12);
        assert!(nan_max(0.0, f64::NAN).is_nan() && nan_max(f64::NAN, 1.0).is_nan());
    }
}
