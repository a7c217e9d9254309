//! How the generated programs round a product that feeds a sum, chosen for the CPU at run time.
//!
//! A generated function is a straight-line program of additions and multiplications. Where a
//! product is used once, by a sum, the generator writes the pair as `K::mul_add(a, b, c)`:
//! `a · b + c`, with `K` a [`Kernel`]. [`Separate`] rounds the product and then the sum, as
//! `a * b + c` does (the x86-64 baseline has no other way). [`Fused`] rounds once, in one FMA
//! instruction where the CPU has one: fewer instructions, and each result as close to the
//! exact one or closer. [`run`] runs a [`Program`] with [`Fused`] on a CPU with FMA, in a copy
//! of the program compiled for it (AVX and FMA), and with [`Separate`] elsewhere. Both kernels
//! compute every other operation identically, so the two results of one program differ only
//! where a fused product rounds differently, in the last bits (`docs/generator.md`, "Fused
//! multiply–adds").
//!
//! Without the `std` feature there is no run-time detection: [`run`] uses [`Fused`] when the
//! crate is compiled with FMA enabled (`-C target-feature=+fma`, or a `target-cpu` that has it),
//! [`Separate`] otherwise.

/// How `a · b + c` is rounded.
pub trait Kernel {
    /// `a · b + c`.
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// `a · b + c` rounded twice: the product, then the sum (`a * b + c`).
#[derive(Debug, Clone, Copy)]
pub enum Separate {}

/// `a · b + c` rounded once ([`f64::mul_add`]): one instruction on a CPU with FMA, a software
/// fused multiply–add elsewhere (correct, but slow; [`run`] does not choose it there).
#[derive(Debug, Clone, Copy)]
pub enum Fused {}

impl Kernel for Separate {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

impl Kernel for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        #[cfg(feature = "std")]
        {
            a.mul_add(b, c)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::fma(a, b, c)
        }
    }
}

/// A computation written once for any [`Kernel`], which [`run`] runs with the CPU's best one.
pub trait Program {
    /// What it computes.
    type Output;
    /// Computes it with `K`.
    fn run<K: Kernel>(self) -> Self::Output;
}

/// Whether [`run`] uses [`Fused`] on this CPU.
#[inline]
#[must_use]
pub fn fused() -> bool {
    #[cfg(target_feature = "fma")]
    {
        true
    }
    #[cfg(all(not(target_feature = "fma"), target_arch = "x86_64", feature = "std"))]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(all(
        not(target_feature = "fma"),
        not(all(target_arch = "x86_64", feature = "std"))
    ))]
    {
        false
    }
}

/// Runs `program` with [`Fused`] where the CPU has FMA, with [`Separate`] elsewhere.
#[inline(always)]
pub fn run<P: Program>(program: P) -> P::Output {
    #[cfg(target_feature = "fma")]
    {
        program.run::<Fused>()
    }
    #[cfg(not(target_feature = "fma"))]
    {
        #[cfg(all(target_arch = "x86_64", feature = "std"))]
        if fused() {
            // SAFETY: `fused()` detected FMA (and, with it, AVX and the operating system's
            // support for its registers), all that `run_fused` is compiled for.
            #[allow(
                unsafe_code,
                reason = "calling the copy compiled for FMA, after detecting it"
            )]
            return unsafe { run_fused(program) };
        }
        program.run::<Separate>()
    }
}

/// `program` with [`Fused`], compiled for AVX and FMA.
#[cfg(all(not(target_feature = "fma"), target_arch = "x86_64", feature = "std"))]
#[target_feature(enable = "avx,fma")]
#[allow(unsafe_code, reason = "compiled for FMA, which `run` detects first")]
unsafe fn run_fused<P: Program>(program: P) -> P::Output {
    program.run::<Fused>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separate_rounds_twice_and_fused_once() {
        // (1 + 2⁻³⁰)² = 1 + 2⁻²⁹ + 2⁻⁶⁰: the product rounds to 1 + 2⁻²⁹, the fused sum keeps
        // the 2⁻⁶⁰.
        let a = 1.0 + f64::powi(2.0, -30);
        let c = -(1.0 + f64::powi(2.0, -29));
        assert_eq!(Separate::mul_add(a, a, c), 0.0);
        assert_eq!(Fused::mul_add(a, a, c), f64::powi(2.0, -60));
    }

    #[test]
    fn run_uses_the_kernel_fused_names() {
        struct Probe;
        impl Program for Probe {
            type Output = f64;
            fn run<K: Kernel>(self) -> f64 {
                let a = 1.0 + f64::powi(2.0, -30);
                K::mul_add(a, a, -(1.0 + f64::powi(2.0, -29)))
            }
        }
        let expected = if fused() { f64::powi(2.0, -60) } else { 0.0 };
        assert_eq!(run(Probe), expected);
    }
}
