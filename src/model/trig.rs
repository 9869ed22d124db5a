//! Sine and cosine of one angle together, inlined.
//!
//! The plant evaluates seven angles four times per RK4 step, and two separate
//! calls into the platform's libm per angle cost more than the rest of the
//! step. This is fdlibm's argument reduction by π/2 (Cody–Waite, three-part
//! constant) and its minimax kernels on [−π/4, π/4], which are accurate to
//! about one unit in the last place; beyond |x| = 2¹⁹·π/2 it falls back to the
//! standard library.
//!
//! The kernel constants are from fdlibm (Sun Microsystems, 1993: "Permission
//! to use, copy, modify, and distribute this software is freely granted,
//! provided that this notice is preserved."). They are written with all the
//! digits fdlibm prints, so they can be checked against it.
#![allow(clippy::excessive_precision)]

const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// First 33 bits of π/2, so that n·PIO2_1 is exact for |n| < 2²⁰.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// π/2 − PIO2_1.
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// Adding and subtracting this rounds a double to an integer (ties to even).
const TO_INT: f64 = 6_755_399_441_055_744.0;
const REDUCE_LIMIT: f64 = 823_550.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// sin(x + y) for |x + y| ≤ π/4, with y the low part of the reduced argument.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x + y| ≤ π/4.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// (sin x, cos x). Non-finite x gives NaNs, like the standard library.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCE_LIMIT {
        return x.sin_cos();
    }
    let n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let hi = x - n * PIO2_1;
    let lo_part = n * PIO2_1T;
    let r = hi - lo_part;
    let tail = (hi - r) - lo_part;
    let s = kernel_sin(r, tail);
    let c = kernel_cos(r, tail);
    // n is an exact small integer here, so the cast is exact.
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;
    use proptest::prelude::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-3)
    }

    #[test]
    fn exact_at_special_angles() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(std::f64::consts::FRAC_PI_2);
        assert!((s - 1.0).abs() < 1e-16 && c.abs() < 1e-16, "{s} {c}");
        let (s, c) = sin_cos(-std::f64::consts::PI);
        assert!(s.abs() < 1e-15 && (c + 1.0).abs() < 1e-16, "{s} {c}");
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }

    proptest! {
        #[test]
        fn matches_std_near_zero(x in -10.0f64..10.0) {
            let (s, c) = sin_cos(x);
            prop_assert!(close(s, x.sin()), "sin {x}: {s} vs {}", x.sin());
            prop_assert!(close(c, x.cos()), "cos {x}: {c} vs {}", x.cos());
        }

        #[test]
        fn matches_std_far_out(x in -1.0e6f64..1.0e6) {
            // Past 2^19·π/2 the standard library is used; below it the
            // two-part reduction constant leaves an error of about n·2e-21.
            let (s, c) = sin_cos(x);
            prop_assert!((s - x.sin()).abs() < 4e-15, "sin {x}: {s} vs {}", x.sin());
            prop_assert!((c - x.cos()).abs() < 4e-15, "cos {x}: {c} vs {}", x.cos());
        }
    }
}
