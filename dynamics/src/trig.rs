//! A fast `sin_cos` for the generated models and the kinematics: one shared range reduction,
//! two minimax polynomials, no branches on the quadrant; one, two or four angles per call.
//!
//! Two calls of `std`'s `sin_cos` cost about as much as the rest of a generated `mcgt`, so the
//! generated code calls this one instead. It is fdlibm's algorithm (FreeBSD `e_rem_pio2.c`,
//! `k_sin.c`, `k_cos.c`, © Sun Microsystems, freely usable with this notice): x = n·π/2 + r
//! with |r| ≤ π/4 by a three-part Cody–Waite reduction carried in double-double (good to 118
//! bits, more where cancellation demands it), then degree-13 and degree-14 polynomials for
//! sin r and cos r, then the quadrant n mod 4 picks and signs them by bit masks. Error below
//! 1 ulp against the true value for |x| < 2²⁰·π/2 ≈ 1.6·10⁶ (tested against `std`); beyond
//! that, and for ±∞ and NaN, it defers to `libm`'s `sin` and `cos` (NaN in, NaN out).
//!
//! The `_with` versions take the [`Kernel`] of the generated code that calls them: with
//! [`Fused`](crate::kernel::Fused) the polynomials' Horner steps are fused multiply–adds.

use crate::kernel::{Kernel, Separate};

/// Below this magnitude the Cody–Waite reduction is exact enough; above, `libm` reduces.
const MEDIUM_LIMIT: f64 = 1647099.0;

/// 2⁻¹⁵ and 2⁻⁴⁸: when |y| falls below these fractions of |x|, the reduction cancelled.
const CANCEL_2: f64 = 1.0 / 32768.0;
const CANCEL_3: f64 = 1.0 / 281474976710656.0;

// fdlibm's constants, bit for bit.
const TO_INT: f64 = 6755399441055744.0; // 1.5·2⁵²: adding it rounds to an integer
const INV_PIO2: f64 = f64::from_bits(0x3FE45F30_6DC9C883);
const PIO2_1: f64 = f64::from_bits(0x3FF921FB_54400000); // first 33 bits of π/2
const PIO2_1T: f64 = f64::from_bits(0x3DD0B461_1A626331); // π/2 − PIO2_1
const PIO2_2: f64 = f64::from_bits(0x3DD0B461_1A600000); // next 33 bits
const PIO2_2T: f64 = f64::from_bits(0x3BA3198A_2E037073); // π/2 − (PIO2_1 + PIO2_2)
const PIO2_3: f64 = f64::from_bits(0x3BA3198A_2E000000); // next 33 bits
const PIO2_3T: f64 = f64::from_bits(0x397B839A_252049C1); // π/2 − (PIO2_1 + PIO2_2 + PIO2_3)

const S1: f64 = f64::from_bits(0xBFC55555_55555549);
const S2: f64 = f64::from_bits(0x3F811111_1110F8A6);
const S3: f64 = f64::from_bits(0xBF2A01A0_19C161D5);
const S4: f64 = f64::from_bits(0x3EC71DE3_57B1FE7D);
const S5: f64 = f64::from_bits(0xBE5AE5E6_8A2B9CEB);
const S6: f64 = f64::from_bits(0x3DE5D93A_5ACFD57C);

const C1: f64 = f64::from_bits(0x3FA55555_5555554C);
const C2: f64 = f64::from_bits(0xBF56C16C_16C15177);
const C3: f64 = f64::from_bits(0x3EFA01A0_19CB1590);
const C4: f64 = f64::from_bits(0xBE927E4F_809C52AD);
const C5: f64 = f64::from_bits(0x3E21EE9E_BDB4B1C4);
const C6: f64 = f64::from_bits(0xBDA8FAE9_BE8838D4);

/// `(sin x, cos x)` of `x` \[rad\], within 1 ulp.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_with::<Separate>(x)
}

/// `([sin a, sin b], [cos a, cos b])` of `[a, b]` \[rad\], within 1 ulp: the two angles go
/// through the same operations side by side, which the compiler packs into SIMD lanes.
#[inline(always)]
pub fn sin_cos2(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    sin_cos_lanes::<Separate, 2>(x)
}

/// `(sin, cos)` of four angles \[rad\], lane by lane, within 1 ulp: as [`sin_cos2`], with the
/// latency of one call for all four.
#[inline(always)]
pub fn sin_cos4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    sin_cos_lanes::<Separate, 4>(x)
}

/// [`sin_cos`] with the polynomials' multiply–adds rounded by `K` (within 1 ulp either way).
#[inline(always)]
pub fn sin_cos_with<K: Kernel>(x: f64) -> (f64, f64) {
    let ([s], [c]) = sin_cos_lanes::<K, 1>([x]);
    (s, c)
}

/// [`sin_cos2`] with the polynomials' multiply–adds rounded by `K`.
#[inline(always)]
pub fn sin_cos2_with<K: Kernel>(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    sin_cos_lanes::<K, 2>(x)
}

/// [`sin_cos4`] with the polynomials' multiply–adds rounded by `K`.
#[inline(always)]
pub fn sin_cos4_with<K: Kernel>(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    sin_cos_lanes::<K, 4>(x)
}

#[inline(always)]
fn sin_cos_lanes<K: Kernel, const L: usize>(x: [f64; L]) -> ([f64; L], [f64; L]) {
    // Tested on all lanes without a short circuit, so that it stays one packed compare.
    if !x.iter().fold(true, |all, x| all & (x.abs() < MEDIUM_LIMIT)) {
        return (x.map(libm::sin), x.map(libm::cos));
    }
    let lanes = |f: &dyn Fn(usize) -> f64| -> [f64; L] { core::array::from_fn(f) };
    // x = n·π/2 + (r + tail), |r + tail| ≤ π/4 (fdlibm's medium-size case). The low bits of
    // `shifted` hold n in two's complement.
    let shifted = lanes(&|i| x[i] * INV_PIO2 + TO_INT);
    let f = lanes(&|i| shifted[i] - TO_INT);
    let mut r = lanes(&|i| x[i] - f[i] * PIO2_1); // exact: f·PIO2_1 has at most 53 bits
    let mut w = lanes(&|i| f[i] * PIO2_1T);
    let mut y = lanes(&|i| r[i] - w[i]);
    // fdlibm takes another round when the exponents of x and y differ by more than 16 (then
    // 49); |y| < 2⁻¹⁵|x| (then 2⁻⁴⁸|x|) holds in all those cases, and is a packed compare
    // (all lanes tested, no short circuit).
    let cancels = |y: &[f64; L], ratio: f64| {
        (0..L).fold(false, |any, i| any | (y[i].abs() < x[i].abs() * ratio))
    };
    if cancels(&y, CANCEL_2) {
        // x is close to a multiple of π/2: a second round, good to 118 bits, and a third
        // where even that cancels. Both are merely more precise, so all lanes take them.
        let t = r;
        w = lanes(&|i| f[i] * PIO2_2);
        r = lanes(&|i| t[i] - w[i]);
        w = lanes(&|i| f[i] * PIO2_2T - ((t[i] - r[i]) - w[i]));
        y = lanes(&|i| r[i] - w[i]);
        if cancels(&y, CANCEL_3) {
            let t = r;
            w = lanes(&|i| f[i] * PIO2_3);
            r = lanes(&|i| t[i] - w[i]);
            w = lanes(&|i| f[i] * PIO2_3T - ((t[i] - r[i]) - w[i]));
            y = lanes(&|i| r[i] - w[i]);
        }
    }
    let tail = lanes(&|i| (r[i] - y[i]) - w[i]);

    // The kernels (fdlibm __kernel_sin and __kernel_cos) on r = y + tail.
    let z = lanes(&|i| y[i] * y[i]);
    let zz = lanes(&|i| z[i] * z[i]);
    let v = lanes(&|i| z[i] * y[i]);
    // Horner steps as multiply–adds of `K`; with `Separate` the same operations, in the same
    // order, as fdlibm's.
    let rs = lanes(&|i| {
        let low = K::mul_add(z[i], K::mul_add(z[i], S4, S3), S2);
        K::mul_add(z[i] * zz[i], K::mul_add(z[i], S6, S5), low)
    });
    let s = lanes(&|i| {
        let inner = K::mul_add(-v[i], rs[i], 0.5 * tail[i]);
        y[i] - K::mul_add(-v[i], S1, K::mul_add(z[i], inner, -tail[i]))
    });
    let rc = lanes(&|i| {
        let high = K::mul_add(z[i], K::mul_add(z[i], C6, C5), C4);
        let low = K::mul_add(z[i], K::mul_add(z[i], C3, C2), C1);
        K::mul_add(z[i], low, zz[i] * zz[i] * high)
    });
    let hz = lanes(&|i| 0.5 * z[i]);
    let one_minus_hz = lanes(&|i| 1.0 - hz[i]);
    let c = lanes(&|i| {
        one_minus_hz[i]
            + (((1.0 - one_minus_hz[i]) - hz[i]) + K::mul_add(z[i], rc[i], -(y[i] * tail[i])))
    });

    // Quadrant n mod 4: (s, c), (c, −s), (−s, −c), (−c, s), by bit masks.
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    for i in 0..L {
        let n = shifted[i].to_bits();
        let swap = (n & 1).wrapping_neg();
        let (sb, cb) = (s[i].to_bits(), c[i].to_bits());
        let sin_sign = ((n >> 1) & 1) << 63;
        let cos_sign = ((n.wrapping_add(1) >> 1) & 1) << 63;
        sin[i] = f64::from_bits(((sb & !swap) | (cb & swap)) ^ sin_sign);
        cos[i] = f64::from_bits(((cb & !swap) | (sb & swap)) ^ cos_sign);
    }
    (sin, cos)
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
        assert_close_with::<Separate>(x);
        assert_close_with::<crate::kernel::Fused>(x);
        // The plain versions are the `Separate` ones.
        let separate = sin_cos_with::<Separate>(x);
        assert_eq!(sin_cos(x), separate);
        assert_eq!(sin_cos2([x, 0.5]).0[0], separate.0);
        assert_eq!(sin_cos4([0.5, -1.0, x, 2.0]).1[2], separate.1);
    }

    fn assert_close_with<K: Kernel>(x: f64) {
        let (s_ref, c_ref) = x.sin_cos();
        let (s, c) = sin_cos_with::<K>(x);
        assert!(ulps(s, s_ref) <= 1, "sin({x:e}) = {s:e}, std {s_ref:e}");
        assert!(ulps(c, c_ref) <= 1, "cos({x:e}) = {c:e}, std {c_ref:e}");
        // The paired version, with a partner that does not need the extra reduction rounds;
        // every lane computes what one angle alone does.
        let ([s2, _], [c2, _]) = sin_cos2_with::<K>([x, 0.5]);
        assert_eq!((s2, c2), (s, c), "sin_cos2({x:e})");
        let ([_, _, s4, _], [_, _, c4, _]) = sin_cos4_with::<K>([0.5, -1.0, x, 2.0]);
        assert_eq!((s4, c4), (s, c), "sin_cos4({x:e})");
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
            assert_close(if rng.random_bool(0.5) {
                magnitude
            } else {
                -magnitude
            });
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
