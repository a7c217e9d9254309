//! An optimization barrier for the generated models' outputs.
//!
//! Left alone, LLVM's SLP vectorizer starts at the stores of a generated function's output
//! array, pairs neighbouring entries into SIMD lanes and follows their expressions up the
//! shared DAG. In a recursion the two expressions of a pair are not alike, so the packed code
//! pays more in shuffles and register copies than it saves in arithmetic: on the 2-core x86-64
//! machine the 7-joint arm's `nle` ran 13–18 % faster with the barrier (`docs/performance.md`).
//! The generated M, g, p, β, C q̇ + g and τ pass each computed output entry through [`opaque`],
//! which the vectorizer cannot look through; the arithmetic that feeds it stays scalar, as
//! written, and gives the same bits.

/// `x`, unchanged and in the same register, through an empty `asm!` block that the optimizer
/// treats as opaque (x86-64 only; elsewhere the identity). It emits no instruction.
#[inline(always)]
#[must_use]
pub fn opaque(x: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        let mut x = x;
        // SAFETY: the template is a comment; it reads and writes no memory, no stack, no flags,
        // and leaves the register holding `x` as it was.
        #[allow(
            unsafe_code,
            reason = "an empty asm block is the one opaque identity that costs nothing \
                      (`core::hint::black_box` goes through memory)"
        )]
        unsafe {
            core::arch::asm!(
                "/* {0} */",
                inout(xmm_reg) x,
                options(pure, nomem, nostack, preserves_flags)
            );
        }
        x
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::opaque;

    #[test]
    fn is_the_identity_bit_for_bit() {
        for x in [0.0, -0.0, 1.5, -3.25e-300, f64::INFINITY, f64::MIN_POSITIVE] {
            assert_eq!(opaque(x).to_bits(), x.to_bits());
        }
        assert!(opaque(f64::NAN).is_nan());
    }
}
