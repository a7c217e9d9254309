//! Two `f64` lanes that go through the same operations, for the generated models.
//!
//! Where the generator traces two quantities through the same sequence of operations (the
//! two force vectors that the Coriolis recursion carries down the chain side by side), it
//! writes them as one [`F64x2`], so that every addition and multiplication of the pair is one
//! SIMD instruction instead of two scalar ones. Each lane computes exactly what the scalar
//! code would: the same operations in the same order, the same bits.

use core::ops::{Add, Mul, Sub};

#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set_pd, _mm_set1_pd, _mm_sub_pd,
    _mm_unpackhi_pd, _mm_xor_pd,
};

/// Two `f64` lanes, `lo` and `hi` (an SSE2 register on x86-64, a pair elsewhere).
#[derive(Debug, Clone, Copy)]
pub struct F64x2(
    #[cfg(target_arch = "x86_64")] __m128d,
    #[cfg(not(target_arch = "x86_64"))] [f64; 2],
);

// SSE2 is part of the x86-64 baseline: every x86-64 target has it, so the intrinsics below,
// which only compute on registers, are always sound to call.
#[cfg(target_arch = "x86_64")]
#[allow(
    unsafe_code,
    reason = "SSE2 intrinsics, part of the x86-64 baseline, on registers only"
)]
impl F64x2 {
    /// `(lo, hi)`.
    #[inline(always)]
    #[must_use]
    pub fn new(lo: f64, hi: f64) -> F64x2 {
        // SAFETY: SSE2 is enabled on every x86-64 target (see above).
        F64x2(unsafe { _mm_set_pd(hi, lo) })
    }

    /// `(x, x)`.
    #[inline(always)]
    #[must_use]
    pub fn splat(x: f64) -> F64x2 {
        // SAFETY: as in `new`.
        F64x2(unsafe { _mm_set1_pd(x) })
    }

    /// The low lane.
    #[inline(always)]
    #[must_use]
    pub fn lo(self) -> f64 {
        // SAFETY: as in `new`.
        unsafe { _mm_cvtsd_f64(self.0) }
    }

    /// The high lane.
    #[inline(always)]
    #[must_use]
    pub fn hi(self) -> f64 {
        // SAFETY: as in `new`.
        unsafe { _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)) }
    }

    /// `(lo, −hi)`: the sign bit of the high lane flipped.
    #[inline(always)]
    #[must_use]
    pub fn negate_high(self) -> F64x2 {
        // SAFETY: as in `new`.
        F64x2(unsafe { _mm_xor_pd(self.0, _mm_set_pd(-0.0, 0.0)) })
    }

    #[inline(always)]
    fn plus(self, other: F64x2) -> F64x2 {
        // SAFETY: as in `new`.
        F64x2(unsafe { _mm_add_pd(self.0, other.0) })
    }

    #[inline(always)]
    fn minus(self, other: F64x2) -> F64x2 {
        // SAFETY: as in `new`.
        F64x2(unsafe { _mm_sub_pd(self.0, other.0) })
    }

    #[inline(always)]
    fn times(self, other: F64x2) -> F64x2 {
        // SAFETY: as in `new`.
        F64x2(unsafe { _mm_mul_pd(self.0, other.0) })
    }
}

#[cfg(not(target_arch = "x86_64"))]
impl F64x2 {
    /// `(lo, hi)`.
    #[inline(always)]
    #[must_use]
    pub fn new(lo: f64, hi: f64) -> F64x2 {
        F64x2([lo, hi])
    }

    /// `(x, x)`.
    #[inline(always)]
    #[must_use]
    pub fn splat(x: f64) -> F64x2 {
        F64x2([x, x])
    }

    /// The low lane.
    #[inline(always)]
    #[must_use]
    pub fn lo(self) -> f64 {
        self.0[0]
    }

    /// The high lane.
    #[inline(always)]
    #[must_use]
    pub fn hi(self) -> f64 {
        self.0[1]
    }

    /// `(lo, −hi)`: the sign bit of the high lane flipped.
    #[inline(always)]
    #[must_use]
    pub fn negate_high(self) -> F64x2 {
        F64x2([self.0[0], -self.0[1]])
    }

    #[inline(always)]
    fn plus(self, other: F64x2) -> F64x2 {
        F64x2([self.0[0] + other.0[0], self.0[1] + other.0[1]])
    }

    #[inline(always)]
    fn minus(self, other: F64x2) -> F64x2 {
        F64x2([self.0[0] - other.0[0], self.0[1] - other.0[1]])
    }

    #[inline(always)]
    fn times(self, other: F64x2) -> F64x2 {
        F64x2([self.0[0] * other.0[0], self.0[1] * other.0[1]])
    }
}

impl Add for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn add(self, other: F64x2) -> F64x2 {
        self.plus(other)
    }
}

impl Sub for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn sub(self, other: F64x2) -> F64x2 {
        self.minus(other)
    }
}

impl Mul for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn mul(self, other: F64x2) -> F64x2 {
        self.times(other)
    }
}

#[cfg(test)]
mod tests {
    use super::F64x2;

    const VALUES: [f64; 8] = [
        0.0,
        -0.0,
        1.5,
        -2.25,
        1e-300,
        3.7e300,
        core::f64::consts::PI,
        -7.1,
    ];

    #[test]
    fn each_lane_computes_what_the_scalar_code_would_bit_for_bit() {
        for a in VALUES {
            for b in VALUES {
                let (x, y) = (F64x2::new(a, b), F64x2::new(b, a));
                let lanes = [
                    (x + y, a + b, b + a),
                    (x - y, a - b, b - a),
                    (x * y, a * b, b * a),
                ];
                for (got, lo, hi) in lanes {
                    assert_eq!(got.lo().to_bits(), lo.to_bits(), "{a} {b}");
                    assert_eq!(got.hi().to_bits(), hi.to_bits(), "{a} {b}");
                }
                let s = F64x2::splat(a) * y;
                assert_eq!(
                    (s.lo().to_bits(), s.hi().to_bits()),
                    ((a * b).to_bits(), (a * a).to_bits())
                );
                let n = x.negate_high();
                assert_eq!(
                    (n.lo().to_bits(), n.hi().to_bits()),
                    (a.to_bits(), (-b).to_bits())
                );
                // A sum with the high lane negated is the difference, bit for bit.
                let d = F64x2::new(a, a) + n;
                assert_eq!(d.hi().to_bits(), (a - b).to_bits(), "{a} − {b}");
            }
        }
    }
}
