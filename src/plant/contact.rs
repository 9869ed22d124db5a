//! Contact geometry and the penalty force law.
//!
//! Every contact is a point P of body A pressed `depth` deep into body B, with
//! n the outward normal of B at P. The normal force is a spring and damper
//! that never pulls, the tangential force regularized Coulomb friction:
//!
//!   f_n = max(0, k·δ + c·δ̇),   f_t = −μ·f_n·v_t / √(v_t² + v_s²),
//!
//! where δ̇ = −n·v_rel and v_t = t·v_rel are the rates of the relative velocity
//! v_rel = v_A(P) − v_B(P), both taken at the material points that coincide
//! with P, so that the forces' power is exactly −f_n·δ̇ + f_t·v_t. That makes
//! the energy bookkeeping exact: the spring stores ½·k·δ², and the rest,
//! (f_n − k·δ)·δ̇ − f_t·v_t ≥ 0, is dissipated.

use nalgebra::Vector2;

/// Stiffness, damping and friction of one kind of contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Law {
    pub stiffness: f64,
    pub damping: f64,
    pub slip_velocity: f64,
}

/// The force a contact puts on body A (B gets the opposite), and its energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactForce {
    pub force: Vector2<f64>,
    pub normal: f64,
    pub tangential: f64,
    /// ½·k·δ², J.
    pub elastic: f64,
    /// Power turned into heat, W (≥ 0).
    pub dissipated: f64,
}

/// The tangent direction that goes with normal n: n turned by +90°.
#[inline]
pub(crate) fn tangent(n: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-n.y, n.x)
}

#[inline]
pub(crate) fn resolve(
    depth: f64,
    n: &Vector2<f64>,
    v_rel: &Vector2<f64>,
    law: &Law,
    mu: f64,
) -> ContactForce {
    let depth_rate = -n.dot(v_rel);
    let spring = law.stiffness * depth;
    let normal = (spring + law.damping * depth_rate).max(0.0);
    let t = tangent(n);
    let v_t = t.dot(v_rel);
    let tangential =
        -mu * normal * v_t / (v_t * v_t + law.slip_velocity * law.slip_velocity).sqrt();
    ContactForce {
        force: normal * n + tangential * t,
        normal,
        tangential,
        elastic: 0.5 * spring * depth,
        dissipated: (normal - spring) * depth_rate - tangential * v_t,
    }
}

/// A point inside an axis-aligned box: depth below the nearest face and that
/// face's outward normal.
#[inline]
pub(crate) fn point_in_box(
    p: &Vector2<f64>,
    min: &Vector2<f64>,
    max: &Vector2<f64>,
) -> Option<(f64, Vector2<f64>)> {
    if !(p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y) {
        return None;
    }
    let faces = [
        (p.x - min.x, Vector2::new(-1.0, 0.0)),
        (max.x - p.x, Vector2::new(1.0, 0.0)),
        (p.y - min.y, Vector2::new(0.0, -1.0)),
        (max.y - p.y, Vector2::new(0.0, 1.0)),
    ];
    let mut best = faces[0];
    for face in &faces[1..] {
        if face.0 < best.0 {
            best = *face;
        }
    }
    Some(best)
}

/// A point, in a rectangle's own frame, inside the rectangle of half extents
/// `half` centred at the origin: depth and outward normal (own frame).
#[inline]
pub(crate) fn point_in_rect(p: &Vector2<f64>, half: &Vector2<f64>) -> Option<(f64, Vector2<f64>)> {
    point_in_box(p, &(-half), half)
}

/// A disc of radius `r` centred at `p` (rectangle frame) against the
/// rectangle: depth r − distance, and the normal out of the rectangle toward
/// the disc's centre. A centre inside the rectangle is pushed out of the
/// nearest face.
#[inline]
pub(crate) fn disc_in_rect(
    p: &Vector2<f64>,
    half: &Vector2<f64>,
    r: f64,
) -> Option<(f64, Vector2<f64>)> {
    let closest = Vector2::new(p.x.clamp(-half.x, half.x), p.y.clamp(-half.y, half.y));
    let gap = p - closest;
    let dist2 = gap.norm_squared();
    if dist2 > 0.0 {
        if dist2 >= r * r {
            return None;
        }
        let dist = dist2.sqrt();
        return Some((r - dist, gap / dist));
    }
    point_in_rect(p, half).map(|(depth, n)| (depth + r, n))
}

/// A rigid body's placement at one instant, for moving points between frames.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub centre: Vector2<f64>,
    pub cos: f64,
    pub sin: f64,
    pub velocity: Vector2<f64>,
    pub omega: f64,
}

impl Frame {
    #[inline]
    pub fn world_point(&self, local: &Vector2<f64>) -> Vector2<f64> {
        self.centre + self.rotate(local)
    }

    #[inline]
    pub fn rotate(&self, v: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
        )
    }

    #[inline]
    pub fn local_point(&self, world: &Vector2<f64>) -> Vector2<f64> {
        let d = world - self.centre;
        Vector2::new(
            self.cos * d.x + self.sin * d.y,
            -self.sin * d.x + self.cos * d.y,
        )
    }

    /// Velocity of the body's material point now at `p` (world).
    #[inline]
    pub fn velocity_at(&self, p: &Vector2<f64>) -> Vector2<f64> {
        let r = p - self.centre;
        self.velocity + self.omega * Vector2::new(-r.y, r.x)
    }

    /// Moment about the centre of a force applied at `p`.
    #[inline]
    pub fn moment(&self, p: &Vector2<f64>, f: &Vector2<f64>) -> f64 {
        let r = p - self.centre;
        r.x * f.y - r.y * f.x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: Law = Law {
        stiffness: 1000.0,
        damping: 10.0,
        slip_velocity: 0.01,
    };

    #[test]
    fn normal_force_never_pulls() {
        let n = Vector2::new(0.0, 1.0);
        // Leaving fast: the damper would pull, the force is clamped to zero.
        let f = resolve(0.001, &n, &Vector2::new(0.0, 1.0), &LAW, 0.5);
        assert_eq!(f.normal, 0.0);
        assert!(f.dissipated > 0.0);
        let f = resolve(0.001, &n, &Vector2::new(0.0, -0.01), &LAW, 0.5);
        assert!((f.normal - (1.0 + 0.1)).abs() < 1e-12);
    }

    #[test]
    fn friction_opposes_sliding_and_saturates_at_mu_n() {
        let n = Vector2::new(0.0, 1.0);
        let f = resolve(0.01, &n, &Vector2::new(10.0, 0.0), &LAW, 0.5);
        // t = (−1, 0) here, so a positive tangential force points along −x.
        assert!(f.force.x < 0.0 && f.tangential > 0.0);
        assert!((f.tangential - 0.5 * f.normal).abs() < 1e-5 * f.normal);
        assert!((f.dissipated - f.tangential * 10.0).abs() < 1e-9 && f.dissipated > 0.0);
    }

    #[test]
    fn disc_touching_a_corner_is_pushed_radially() {
        let half = Vector2::new(1.0, 1.0);
        let (depth, n) = disc_in_rect(&Vector2::new(1.3, 1.4), &half, 0.6).unwrap_or_default();
        assert!((depth - 0.1).abs() < 1e-12);
        assert!((n - Vector2::new(0.6, 0.8)).norm() < 1e-12);
        assert!(disc_in_rect(&Vector2::new(1.3, 1.4), &half, 0.49).is_none());
        let (depth, n) = disc_in_rect(&Vector2::new(0.9, 0.0), &half, 0.5).unwrap_or_default();
        assert!((depth - 0.6).abs() < 1e-12 && n == Vector2::new(1.0, 0.0));
    }
}
