//! A fast `sin_cos` for the generated models: one shared range reduction, two minimax
//! polynomials, no branches on the quadrant.
//!
//! Two calls of `std`'s `sin_cos` cost about as much as the rest of a generated `mcgt`, so the
//! generated code calls this one instead. It is fdlibm's algorithm (FreeBSD `e_rem_pio2.c`,
//! `k_sin.c`, `k_cos.c`, © Sun Microsystems, freely usable with this notice): x = n·π/2 + r
//! with |r| ≤ π/4 by a three-part Cody–Waite reduction carried in double-double (good to 118
//! bits, more where cancellation demands it), then degree-13 and degree-14 polynomials for
//! sin r and cos r, then the quadrant n mod 4 picks and signs them by bit masks. Error below
//! 1 ulp against the true value for |x| < 2²⁰·π/2 ≈ 1.6·10⁶ (tested against `std`); beyond
//! that, and for ±∞ and NaN, it defers to `std` (NaN in, NaN out).

/// Below this magnitude the Cody–Waite reduction is exact enough; above, `std` reduces.
const MEDIUM_LIMIT: f64 = 1647099.0;

const TO_INT: f64 = 6755399441055744.0; // 1.5·2⁵², rounds to an integer when added
const INV_PIO2: f64 = 6.36619772367581382433e-01;
const PIO2_1: f64 = 1.57079632673412561417e+00; // first 33 bits of π/2
const PIO2_1T: f64 = 6.07710050650619224932e-11; // π/2 − PIO2_1
const PIO2_2: f64 = 6.07710050630396597660e-11; // next 33 bits
const PIO2_2T: f64 = 2.02226624879595063154e-21; // π/2 − (PIO2_1 + PIO2_2)
const PIO2_3: f64 = 2.02226624871116645580e-21; // next 33 bits
const PIO2_3T: f64 = 8.47842766036889956997e-32; // π/2 − (PIO2_1 + PIO2_2 + PIO2_3)

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;

const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// `(sin x, cos x)` of `x` [rad], within 1 ulp.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < MEDIUM_LIMIT) {
        return x.sin_cos();
    }
    let (n, r, tail) = reduce(x);
    let s = kernel_sin(r, tail);
    let c = kernel_cos(r, tail);
    // Quadrant n mod 4: (s, c), (c, −s), (−s, −c), (−c, s).
    let swap = (n as u64 & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = ((n as u64 >> 1) & 1) << 63;
    let cos_sign = ((n.wrapping_add(1) as u64 >> 1) & 1) << 63;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// x = n·π/2 + (r + tail), |r + tail| ≤ π/4 (fdlibm's medium-size case).
#[inline(always)]
fn reduce(x: f64) -> (i64, f64, f64) {
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let f = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f as i64;
    let mut r = x - f * PIO2_1; // exact: f·PIO2_1 has at most 53 bits
    let mut w = f * PIO2_1T;
    let mut y = r - w;
    let e = exponent(x);
    if e - exponent(y) > 16 {
        // Cancellation: x is close to a multiple of π/2; a second round, good to 118 bits.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y = r - w;
        if e - exponent(y) > 49 {
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y = r - w;
        }
    }
    (n, y, (r - y) - w)
}

/// sin(x + y) for |x| ≤ π/4, y a tiny correction (fdlibm `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4, y a tiny correction (fdlibm `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Distance in units in the last place between two finite floats of the same sign region.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |x: f64| {
            let bits = x.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    fn assert_close(x: f64) {
        let (s, c) = sin_cos(x);
        let (s_ref, c_ref) = x.sin_cos();
        assert!(ulps(s, s_ref) <= 1, "sin({x:e}) = {s:e}, std {s_ref:e}");
        assert!(ulps(c, c_ref) <= 1, "cos({x:e}) = {c:e}, std {c_ref:e}");
    }

    #[test]
    fn within_one_ulp_of_std_over_a_wide_range() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200_000 {
            assert_close(rng.random_range(-10.0..10.0));
        }
        for _ in 0..200_000 {
            // Log-uniform magnitudes from 1e-300 to 1e12, both signs.
            let magnitude = 10f64.powf(rng.random_range(-300.0..12.0));
            assert_close(if rng.random_bool(0.5) { magnitude } else { -magnitude });
        }
    }

    #[test]
    fn near_multiples_of_a_quarter_turn() {
        // Where the reduction cancels: the second and third rounds are needed.
        for k in -2000i32..=2000 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_2;
            for x in [x, x.next_up(), x.next_down()] {
                assert_close(x);
            }
        }
        for k in [1e5, 3e5, 1e6] {
            let x: f64 = k * std::f64::consts::FRAC_PI_2;
            assert_close(x);
        }
    }

    #[test]
    fn exact_values_and_special_inputs() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(-0.0).0.is_sign_negative());
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::MAX);
        assert_eq!((s, c), f64::MAX.sin_cos());
        assert_eq!(sin_cos(f64::MIN_POSITIVE), (f64::MIN_POSITIVE, 1.0));
    }
}
