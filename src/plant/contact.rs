//! Contact geometry, the penalty force law and the friction anchors.
//!
//! Every contact is a point P of body A pressed `depth` deep into body B, with
//! n the outward normal of B at P. The normal force is a spring and damper
//! that never pulls; the tangential force is an elastic stick–slip anchor: a
//! spring and damper along t from the anchor, the material point of B where
//! P stuck, capped by the Coulomb cone:
//!
//!   f_n = max(0, k·δ + c·δ̇),   f_t = clamp(−k·s − c·v_t, −μ·f_n, μ·f_n),
//!
//! where δ̇ = −n·v_rel and v_t = t·v_rel are the rates of the relative velocity
//! v_rel = v_A(P) − v_B(P), both taken at the material points that coincide
//! with P, and s = t·(P − anchor), measured in B's frame, is the tangential
//! stretch of the anchor spring. Its rate is v_t wherever the normal turns
//! with B (a face), so the books are exact: the springs store
//! ½·k·δ² + ½·k·s², and (f_n − k·δ)·δ̇ − (f_t + k·s)·v_t is dissipated. That
//! last term is c·v_t² ≥ 0 while the contact sticks; while it slides, the
//! spring stretches past the cone within a step and the anchor update
//! ([`drag`]) dissipates the excess at the step's end, when it drags the
//! anchor back onto the cone (k·|s| = μ·f_n).

use nalgebra::Vector2;

use super::{MAX_FIXTURES, MAX_OBJECTS};

/// Stiffness and damping of one contact. The tangential spring has the
/// normal stiffness; the tangential damper is the normal one, capped for
/// light bodies on surfaces (see `Scene::surface_law`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Law {
    pub stiffness: f64,
    pub damping: f64,
    pub tangential_damping: f64,
}

/// The force a contact puts on body A (B gets the opposite), and its energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactForce {
    pub force: Vector2<f64>,
    pub normal: f64,
    pub tangential: f64,
    /// ½·k·δ² + ½·k·s², J.
    pub elastic: f64,
    /// Power turned into heat, W (≥ 0 while the contact sticks).
    pub dissipated: f64,
}

/// The tangent direction that goes with normal n: n turned by +90°.
#[inline]
pub(crate) fn tangent(n: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-n.y, n.x)
}

/// The force of a contact `depth` deep with normal `n` and relative
/// velocity `v_rel`; `stretch` gives the anchor stretch s from the normal
/// force (0 for a contact without anchor).
#[inline]
pub(crate) fn resolve(
    depth: f64,
    n: &Vector2<f64>,
    v_rel: &Vector2<f64>,
    law: &Law,
    mu: f64,
    stretch: impl FnOnce(f64) -> f64,
) -> ContactForce {
    let depth_rate = -n.dot(v_rel);
    let spring = law.stiffness * depth;
    let normal = (spring + law.damping * depth_rate).max(0.0);
    let stretch = stretch(normal);
    let t = tangent(n);
    let v_t = t.dot(v_rel);
    let pull = law.stiffness * stretch;
    let limit = mu * normal;
    let tangential = (-pull - law.tangential_damping * v_t).clamp(-limit, limit);
    ContactForce {
        force: normal * n + tangential * t,
        normal,
        tangential,
        elastic: 0.5 * (spring * depth + pull * stretch),
        dissipated: (normal - spring) * depth_rate - (tangential + pull) * v_t,
    }
}

/// What the anchor update does to one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drag {
    /// The stretch the anchor keeps, m: s itself while the spring is inside
    /// the cone, else s cut back to k·|s| = μ·f_n; 0 for a new contact.
    pub kept: f64,
    /// How far the anchor was dragged along t, m (s − kept).
    pub slid: f64,
    /// ½·k·(s² − kept²), J.
    pub dissipated: f64,
}

/// The anchor update of a contact with stretch `held` (`None`: a new
/// contact) under normal force `normal`.
#[inline]
pub(crate) fn drag(held: Option<f64>, normal: f64, law: &Law, mu: f64) -> Drag {
    let Some(stretch) = held else {
        return Drag {
            kept: 0.0,
            slid: 0.0,
            dissipated: 0.0,
        };
    };
    let reach = mu * normal / law.stiffness;
    let kept = stretch.clamp(-reach, reach);
    Drag {
        kept,
        slid: stretch - kept,
        dissipated: 0.5 * law.stiffness * (stretch * stretch - kept * kept),
    }
}

/// Anchors of the tip pads, one per (arm, object).
const TIP_SLOTS: usize = 2 * MAX_OBJECTS;
/// Anchors of corner contacts with the fixtures, one per (object, corner,
/// box) for the object's corners in boxes and as many for the boxes' corners
/// in the object.
const FIXTURE_SLOTS: usize = MAX_OBJECTS * 4 * MAX_FIXTURES;
/// Anchors of an object's corners in another object, one per (object,
/// corner, other object).
const PAIR_SLOTS: usize = MAX_OBJECTS * 4 * MAX_OBJECTS;
const SLOTS: usize = TIP_SLOTS + 2 * FIXTURE_SLOTS + PAIR_SLOTS;

/// Where a contact's anchor is kept.
#[inline]
pub(crate) fn tip_slot(arm: usize, object: usize) -> usize {
    arm * MAX_OBJECTS + object
}

/// Corner `corner` of `object` in fixture box `fixture`.
#[inline]
pub(crate) fn corner_in_fixture_slot(object: usize, corner: usize, fixture: usize) -> usize {
    TIP_SLOTS + (object * 4 + corner) * MAX_FIXTURES + fixture
}

/// Corner `corner` of fixture box `fixture` in `object`.
#[inline]
pub(crate) fn fixture_in_object_slot(object: usize, corner: usize, fixture: usize) -> usize {
    corner_in_fixture_slot(object, corner, fixture) + FIXTURE_SLOTS
}

/// Corner `corner` of `object` in `other`.
#[inline]
pub(crate) fn pair_slot(object: usize, corner: usize, other: usize) -> usize {
    TIP_SLOTS + 2 * FIXTURE_SLOTS + (object * 4 + corner) * MAX_OBJECTS + other
}

/// The friction anchors of every possible contact, in fixed storage. A slot
/// holds an anchor only while its stamp equals the generation, so that
/// dropping every anchor of the contacts that opened costs nothing: an
/// update stamps the contacts it finds with the next generation.
#[derive(Debug, Clone)]
pub(crate) struct Anchors {
    /// Each anchor in B's frame (the world's for a fixture), m.
    point: [Vector2<f64>; SLOTS],
    stamp: [u64; SLOTS],
    generation: u64,
    /// Distance each tip has slid on each object, m.
    pub grip_slip: [[f64; MAX_OBJECTS]; 2],
    /// Energy the anchor updates have dissipated, J.
    pub dissipated: f64,
}

impl Default for Anchors {
    fn default() -> Anchors {
        Anchors {
            point: [Vector2::zeros(); SLOTS],
            stamp: [0; SLOTS],
            generation: 1,
            grip_slip: [[0.0; MAX_OBJECTS]; 2],
            dissipated: 0.0,
        }
    }
}

impl Anchors {
    /// The stretch s of the contact in `slot` whose point is `local` in B's
    /// frame with tangent `t_local` there; `None` without an anchor.
    #[inline]
    pub fn stretch(
        &self,
        slot: usize,
        local: &Vector2<f64>,
        t_local: &Vector2<f64>,
    ) -> Option<f64> {
        (self.stamp[slot] == self.generation).then(|| t_local.dot(&(local - self.point[slot])))
    }

    /// Drops every anchor: the next update anchors each contact where it is.
    pub fn clear(&mut self) {
        self.generation += 1;
    }

    /// Starts an update: contacts not passed to [`Anchors::keep`] before
    /// [`Anchors::finish`] lose their anchors.
    #[inline]
    pub fn next_generation(&self) -> u64 {
        self.generation + 1
    }

    /// Updates the anchor of one contact (see [`drag`]): a new contact
    /// anchors at its point, a held one is dragged onto the cone.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn keep(
        &mut self,
        next: u64,
        slot: usize,
        local: &Vector2<f64>,
        t_local: &Vector2<f64>,
        normal: f64,
        law: &Law,
        mu: f64,
    ) -> Drag {
        let held = self.stretch(slot, local, t_local);
        let drag = drag(held, normal, law, mu);
        if held.is_none() {
            self.point[slot] = *local;
        } else if drag.slid != 0.0 {
            self.point[slot] += drag.slid * t_local;
            self.dissipated += drag.dissipated;
        }
        self.stamp[slot] = next;
        drag
    }

    /// Ends an update begun with [`Anchors::next_generation`].
    #[inline]
    pub fn finish(&mut self, next: u64) {
        self.generation = next;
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
        tangential_damping: 10.0,
    };

    #[test]
    fn normal_force_never_pulls() {
        let n = Vector2::new(0.0, 1.0);
        // Leaving fast: the damper would pull, the force is clamped to zero.
        let f = resolve(0.001, &n, &Vector2::new(0.0, 1.0), &LAW, 0.5, |_| 0.0);
        assert_eq!(f.normal, 0.0);
        assert!(f.dissipated > 0.0);
        let f = resolve(0.001, &n, &Vector2::new(0.0, -0.01), &LAW, 0.5, |_| 0.0);
        assert!((f.normal - (1.0 + 0.1)).abs() < 1e-12);
    }

    #[test]
    fn friction_is_a_spring_from_the_anchor_capped_at_mu_n() {
        let n = Vector2::new(0.0, 1.0);
        // t = (−1, 0) here. Stretched by 1 mm along t and still: the spring
        // pulls back with k·s = 1 N, inside the cone μ·f_n = 5 N, and stores
        // ½·k·s² on top of ½·k·δ².
        let f = resolve(0.01, &n, &Vector2::zeros(), &LAW, 0.5, |_| 0.001);
        assert!((f.tangential + 1.0).abs() < 1e-12, "{f:?}");
        assert!((f.force - Vector2::new(1.0, 10.0)).norm() < 1e-12, "{f:?}");
        assert!((f.elastic - 0.5 * (1000.0 * 1e-4 + 1000.0 * 1e-6)).abs() < 1e-15);
        assert!(f.dissipated.abs() < 1e-15);
        // Sticking and moving along t at 0.1 m/s: the damper adds c·v_t and
        // dissipates c·v_t²; the spring's power k·s·v_t is stored, not lost.
        let f = resolve(0.01, &n, &Vector2::new(-0.1, 0.0), &LAW, 0.5, |_| 0.001);
        assert!((f.tangential + 2.0).abs() < 1e-12, "{f:?}");
        assert!((f.dissipated - 10.0 * 0.01).abs() < 1e-12, "{f:?}");
        // Sliding fast: capped at μ·f_n, opposing the slip.
        let f = resolve(0.01, &n, &Vector2::new(10.0, 0.0), &LAW, 0.5, |_| 0.0);
        assert!(f.force.x < 0.0 && f.tangential > 0.0);
        assert!((f.tangential - 0.5 * f.normal).abs() < 1e-12 * f.normal);
        // Stretched past the cone: capped too, whatever the stretch.
        let f = resolve(0.01, &n, &Vector2::zeros(), &LAW, 0.5, |_| 0.02);
        assert!((f.tangential + 5.0).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn an_anchor_sticks_inside_the_cone_and_is_dragged_onto_it_outside() {
        let mut anchors = Anchors::default();
        let t = Vector2::new(1.0, 0.0);
        let slot = pair_slot(1, 2, 3);
        assert_eq!(anchors.stretch(slot, &Vector2::zeros(), &t), None);
        // A new contact anchors where it is.
        let next = anchors.next_generation();
        let drag = anchors.keep(next, slot, &Vector2::new(0.1, 0.2), &t, 10.0, &LAW, 0.5);
        assert_eq!(drag.slid, 0.0);
        anchors.finish(next);
        let s = anchors.stretch(slot, &Vector2::new(0.103, 0.5), &t);
        assert!(s.is_some_and(|s| (s - 0.003).abs() < 1e-15), "{s:?}");
        // 3 mm stretch, cone at μ·f_n / k = 5 mm: stays.
        let next = anchors.next_generation();
        let slid = anchors
            .keep(next, slot, &Vector2::new(0.103, 0.2), &t, 10.0, &LAW, 0.5)
            .slid;
        anchors.finish(next);
        assert_eq!(slid, 0.0);
        assert_eq!(anchors.dissipated, 0.0);
        // 8 mm: dragged 3 mm, to 5 mm behind, ½·k·(s² − s'²) dissipated.
        let next = anchors.next_generation();
        let slid = anchors
            .keep(next, slot, &Vector2::new(0.108, 0.2), &t, 10.0, &LAW, 0.5)
            .slid;
        anchors.finish(next);
        assert!((slid - 0.003).abs() < 1e-12, "{slid}");
        let s = anchors.stretch(slot, &Vector2::new(0.108, 0.2), &t);
        assert!(s.is_some_and(|s| (s - 0.005).abs() < 1e-12), "{s:?}");
        let lost = 0.5 * 1000.0 * (0.008f64.powi(2) - 0.005f64.powi(2));
        assert!((anchors.dissipated - lost).abs() < 1e-12);
        // An update that does not find the contact drops its anchor.
        let next = anchors.next_generation();
        anchors.finish(next);
        assert_eq!(anchors.stretch(slot, &Vector2::zeros(), &t), None);
        // So does clear.
        let next = anchors.next_generation();
        anchors.keep(next, slot, &Vector2::zeros(), &t, 10.0, &LAW, 0.5);
        anchors.finish(next);
        anchors.clear();
        assert_eq!(anchors.stretch(slot, &Vector2::zeros(), &t), None);
    }

    #[test]
    fn anchor_slots_are_distinct() {
        let mut seen = vec![false; SLOTS];
        let mut mark = |slot: usize| {
            assert!(!seen[slot], "slot {slot} twice");
            seen[slot] = true;
        };
        for i in 0..MAX_OBJECTS {
            for a in 0..2 {
                mark(tip_slot(a, i));
            }
            for c in 0..4 {
                for f in 0..MAX_FIXTURES {
                    mark(corner_in_fixture_slot(i, c, f));
                    mark(fixture_in_object_slot(i, c, f));
                }
                for k in 0..MAX_OBJECTS {
                    mark(pair_slot(i, c, k));
                }
            }
        }
        assert!(seen.iter().all(|s| *s));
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
