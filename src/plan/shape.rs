//! Exact distances and depths between the planar shapes the collision check
//! uses: points, segments (a capsule is a segment with a radius) and boxes,
//! axis-aligned or turned. Signed distances are positive apart and negative
//! inside, where their size is the depth.

use nalgebra::Vector2;

type V = Vector2<f64>;

/// A box turned by `angle` about its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turned {
    pub centre: V,
    pub half: V,
    pub cos: f64,
    pub sin: f64,
}

impl Turned {
    pub fn new(centre: V, half: V, angle: f64) -> Turned {
        let (sin, cos) = crate::model::sin_cos(angle);
        Turned {
            centre,
            half,
            cos,
            sin,
        }
    }

    /// A world point in the box's frame.
    pub fn local(&self, p: V) -> V {
        let d = p - self.centre;
        V::new(
            self.cos * d.x + self.sin * d.y,
            -self.sin * d.x + self.cos * d.y,
        )
    }

    /// Its two axes, world.
    fn axes(&self) -> [V; 2] {
        [V::new(self.cos, self.sin), V::new(-self.sin, self.cos)]
    }

    /// The half width of its shadow on the unit direction `n`.
    fn reach(&self, n: V) -> f64 {
        let [u, v] = self.axes();
        self.half.x * u.dot(&n).abs() + self.half.y * v.dot(&n).abs()
    }

    /// The smallest box around it with sides along the world's axes.
    pub fn bounds(&self) -> (V, V) {
        let r = V::new(self.reach(V::x()), self.reach(V::y()));
        (self.centre - r, self.centre + r)
    }
}

/// Signed distance from `p` to the box from `min` to `max`.
pub fn point_box(p: V, min: V, max: V) -> f64 {
    let d = V::new(
        (min.x - p.x).max(p.x - max.x),
        (min.y - p.y).max(p.y - max.y),
    );
    if d.x <= 0.0 && d.y <= 0.0 {
        d.x.max(d.y)
    } else {
        V::new(d.x.max(0.0), d.y.max(0.0)).norm()
    }
}

/// Distance from `p` to the segment from `a` to `b`.
pub fn point_segment(p: V, a: V, b: V) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - p).norm()
}

/// The part of the segment from `a` to `b` inside the box, as the interval
/// of its parameter (Liang–Barsky), if any.
fn clip(a: V, b: V, min: V, max: V) -> Option<(f64, f64)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - min.x),
        (d.x, max.x - a.x),
        (-d.y, a.y - min.y),
        (d.y, max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Signed distance from the segment from `a` to `b` to the box from `min`
/// to `max`: the least over the segment, exact. Inside, the depth along the
/// segment is concave and piecewise linear, so its peak lies at an end of the
/// part inside or where two of the four wall distances are equal; apart,
/// the closest pair has a corner of one shape on the other.
pub fn segment_box(a: V, b: V, min: V, max: V) -> f64 {
    if let Some((t0, t1)) = clip(a, b, min, max) {
        let d = b - a;
        let at = |t: f64| point_box(a + d * t, min, max);
        let mut best = at(t0).min(at(t1));
        // Wall distances along the segment: w(t) = w0 + t·w1.
        let walls = [
            (a.x - min.x, d.x),
            (max.x - a.x, -d.x),
            (a.y - min.y, d.y),
            (max.y - a.y, -d.y),
        ];
        for i in 0..4 {
            for j in (i + 1)..4 {
                let slope = walls[i].1 - walls[j].1;
                if slope != 0.0 {
                    let t = (walls[j].0 - walls[i].0) / slope;
                    if t > t0 && t < t1 {
                        best = best.min(at(t));
                    }
                }
            }
        }
        return best;
    }
    let corners = [min, V::new(max.x, min.y), max, V::new(min.x, max.y)];
    corners
        .iter()
        .map(|&c| point_segment(c, a, b))
        .fold(point_box(a, min, max).min(point_box(b, min, max)), f64::min)
}

/// Distance between the segments `a0`–`a1` and `b0`–`b1` (zero if they
/// cross).
pub fn segment_segment(a0: V, a1: V, b0: V, b1: V) -> f64 {
    let cross = |u: V, v: V| u.x * v.y - u.y * v.x;
    let (da, db) = (a1 - a0, b1 - b0);
    let denom = cross(da, db);
    if denom != 0.0 {
        let t = cross(b0 - a0, db) / denom;
        let u = cross(b0 - a0, da) / denom;
        if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
            return 0.0;
        }
    }
    point_segment(a0, b0, b1)
        .min(point_segment(a1, b0, b1))
        .min(point_segment(b0, a0, a1))
        .min(point_segment(b1, a0, a1))
}

/// How far two boxes overlap: the least overlap of their shadows over the
/// four axes of the two (zero or less: apart, by the widest gap). The
/// overlap of two shadows is the length they share, so a box that passes
/// through a thin wall overlaps it by no more than the wall's width.
pub fn box_box(p: &Turned, q: &Turned) -> f64 {
    let d = q.centre - p.centre;
    p.axes()
        .into_iter()
        .chain(q.axes())
        .map(|n| {
            let (rp, rq, c) = (p.reach(n), q.reach(n), d.dot(&n));
            rp.min(c + rq) - (-rp).max(c - rq)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> V {
        V::new(x, y)
    }

    /// The least of many points along the segment: what the exact answer
    /// must equal to within the spacing.
    fn sampled(a: V, b: V, min: V, max: V) -> f64 {
        (0..=20_000)
            .map(|k| point_box(a + (b - a) * (k as f64 / 20_000.0), min, max))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn point_distances_are_signed() {
        let (min, max) = (v(0.0, 0.0), v(2.0, 1.0));
        assert_eq!(point_box(v(1.0, 0.5), min, max), -0.5);
        assert_eq!(point_box(v(0.2, 0.5), min, max), -0.2);
        assert_eq!(point_box(v(3.0, 0.5), min, max), 1.0);
        assert!((point_box(v(5.0, 5.0), min, max) - 5.0).abs() < 1e-15);
    }

    #[test]
    fn a_segment_against_a_box_matches_dense_sampling() {
        let (min, max) = (v(-0.3, -0.1), v(0.4, 0.25));
        let mut rng = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 * 1.6 - 0.8
        };
        let (mut inside, mut apart) = (0, 0);
        for _ in 0..2000 {
            let (a, b) = (v(next(), next()), v(next(), next()));
            let exact = segment_box(a, b, min, max);
            let dense = sampled(a, b, min, max);
            // The exact value is a lower bound the samples approach.
            assert!(exact <= dense + 1e-12, "{a:?} {b:?}: {exact} > {dense}");
            assert!(dense - exact < 2e-4, "{a:?} {b:?}: {exact} vs {dense}");
            if exact < 0.0 {
                inside += 1;
            } else {
                apart += 1;
            }
        }
        assert!(
            inside > 100 && apart > 100,
            "{inside} inside, {apart} apart"
        );
    }

    #[test]
    fn segments_cross_or_keep_their_distance() {
        assert_eq!(
            segment_segment(v(0.0, 0.0), v(1.0, 1.0), v(0.0, 1.0), v(1.0, 0.0)),
            0.0
        );
        let d = segment_segment(v(0.0, 0.0), v(1.0, 0.0), v(0.5, 0.3), v(2.0, 2.0));
        assert!((d - 0.3).abs() < 1e-15, "{d}");
        let d = segment_segment(v(0.0, 0.0), v(1.0, 0.0), v(2.0, 1.0), v(3.0, 1.0));
        assert!((d - 2.0f64.sqrt()).abs() < 1e-15, "{d}");
    }

    #[test]
    fn boxes_overlap_by_the_shortest_push() {
        let a = Turned::new(v(0.0, 0.0), v(0.5, 0.5), 0.0);
        let b = Turned::new(v(0.9, 0.0), v(0.5, 0.5), 0.0);
        assert!((box_box(&a, &b) - 0.1).abs() < 1e-15);
        let far = Turned::new(v(1.1, 0.0), v(0.5, 0.5), 0.0);
        assert!(box_box(&a, &far) < 0.0);
        // A diamond whose corner pokes 0.05 into the square's side.
        let h = 0.5 / 2.0f64.sqrt();
        let diamond = Turned::new(
            v(1.0 - 0.05 + 0.0, 0.0),
            v(h, h),
            std::f64::consts::FRAC_PI_4,
        );
        let depth = box_box(&a, &diamond);
        assert!((depth - 0.05).abs() < 1e-12, "{depth}");
        let (lo, hi) = diamond.bounds();
        assert!((hi.x - lo.x - 1.0).abs() < 1e-12);
    }

    /// A 10 cm box pushed through a 2 cm wall, centred in it: the shadows
    /// share the wall's 2 cm across it and the box's 10 cm along it, so
    /// the overlap is the wall's width (the push that parts them, 6 cm,
    /// is not a depth into the wall).
    #[test]
    fn a_box_through_a_thin_wall_overlaps_it_by_the_wall_width() {
        let wall = Turned::new(v(0.0, 0.0), v(0.01, 0.5), 0.0);
        let crate_ = Turned::new(v(0.0, 0.0), v(0.05, 0.05), 0.0);
        for (p, q) in [(&wall, &crate_), (&crate_, &wall)] {
            let depth = box_box(p, q);
            assert!((depth - 0.02).abs() < 1e-15, "{depth}");
        }
        // Part way in, the shared length is what has passed in.
        let entering = Turned::new(v(-0.045, 0.0), v(0.05, 0.05), 0.0);
        assert!((box_box(&wall, &entering) - 0.015).abs() < 1e-12);
        // Turned, the box still shares at most the wall's width across it.
        let turned = Turned::new(v(0.0, 0.0), v(0.05, 0.05), 0.3);
        let depth = box_box(&wall, &turned);
        assert!(depth > 0.0 && depth <= 0.02 + 1e-15, "{depth}");
    }
}
