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

use crate::Mcgt;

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

/// The functions of a generated model as programs generic over the kernel: the generated
/// code implements this trait, and its [`DynamicsModel`](crate::DynamicsModel) methods run each program through
/// [`run`] (with a struct of [`calls`]). Calling a program directly with a chosen kernel
/// gives the result of that kernel on any CPU (slowly where `Fused` has no instruction).
pub trait Programs<const N: usize> {
    /// [`DynamicsModel::mass_matrix`](crate::DynamicsModel::mass_matrix) with kernel `K`.
    fn mass_matrix_with<K: Kernel>(&self, q: &[f64; N]) -> [[f64; N]; N];
    /// [`DynamicsModel::coriolis_matrix`](crate::DynamicsModel::coriolis_matrix) with kernel `K`.
    fn coriolis_matrix_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N];
    /// [`DynamicsModel::gravity`](crate::DynamicsModel::gravity) with kernel `K`.
    fn gravity_with<K: Kernel>(&self, q: &[f64; N]) -> [f64; N];
    /// [`DynamicsModel::kinetic_energy`](crate::DynamicsModel::kinetic_energy) with kernel `K`.
    fn kinetic_energy_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> f64;
    /// [`DynamicsModel::potential_energy`](crate::DynamicsModel::potential_energy) with kernel `K`.
    fn potential_energy_with<K: Kernel>(&self, q: &[f64; N]) -> f64;
    /// [`DynamicsModel::momentum`](crate::DynamicsModel::momentum) with kernel `K`.
    fn momentum_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N];
    /// [`DynamicsModel::beta`](crate::DynamicsModel::beta) with kernel `K`.
    fn beta_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N];
    /// [`DynamicsModel::nle`](crate::DynamicsModel::nle) with kernel `K`.
    fn nle_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N];
    /// [`DynamicsModel::inverse_dynamics`](crate::DynamicsModel::inverse_dynamics) with kernel `K`.
    fn inverse_dynamics_with<K: Kernel>(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> [f64; N];
    /// [`DynamicsModel::mcgt`](crate::DynamicsModel::mcgt) with kernel `K`.
    fn mcgt_with<K: Kernel>(&self, q: &[f64; N], qd: &[f64; N]) -> Mcgt<N>;
}

/// One [`Program`] per [`DynamicsModel`](crate::DynamicsModel) method: a call of the [`Programs`] method of that
/// name on `model` with the arguments, for [`run`].
pub mod calls {
    use super::{Kernel, Program, Programs};

    macro_rules! calls {
        ($($(#[$doc:meta])* $call:ident: $method:ident($($arg:ident),*) -> $output:ty;)*) => {$(
            $(#[$doc])*
            #[derive(Debug)]
            pub struct $call<'a, M, const N: usize> {
                /// The model.
                pub model: &'a M,
                $(
                    #[allow(missing_docs, reason = "the argument of the same name")]
                    pub $arg: &'a [f64; N],
                )*
            }

            impl<M: Programs<N>, const N: usize> Program for $call<'_, M, N> {
                type Output = $output;
                #[inline(always)]
                fn run<K: Kernel>(self) -> $output {
                    self.model.$method::<K>($(self.$arg),*)
                }
            }
        )*};
    }

    calls! {
        /// [`Programs::mass_matrix_with`].
        MassMatrix: mass_matrix_with(q) -> [[f64; N]; N];
        /// [`Programs::coriolis_matrix_with`].
        CoriolisMatrix: coriolis_matrix_with(q, qd) -> [[f64; N]; N];
        /// [`Programs::gravity_with`].
        Gravity: gravity_with(q) -> [f64; N];
        /// [`Programs::kinetic_energy_with`].
        KineticEnergy: kinetic_energy_with(q, qd) -> f64;
        /// [`Programs::potential_energy_with`].
        PotentialEnergy: potential_energy_with(q) -> f64;
        /// [`Programs::momentum_with`].
        Momentum: momentum_with(q, qd) -> [f64; N];
        /// [`Programs::beta_with`].
        Beta: beta_with(q, qd) -> [f64; N];
        /// [`Programs::nle_with`].
        Nle: nle_with(q, qd) -> [f64; N];
        /// [`Programs::inverse_dynamics_with`].
        InverseDynamics: inverse_dynamics_with(q, qd, qdd) -> [f64; N];
        /// [`Programs::mcgt_with`].
        Mcgt: mcgt_with(q, qd) -> crate::Mcgt<N>;
    }
}

/// Whether [`run`] uses [`Fused`] on this CPU (an x86-64 CPU with AVX and FMA).
#[inline]
#[must_use]
pub fn fused() -> bool {
    #[cfg(target_feature = "fma")]
    {
        true
    }
    #[cfg(all(not(target_feature = "fma"), target_arch = "x86_64", feature = "std"))]
    {
        std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("fma")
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
            // SAFETY: `fused()` detected AVX and FMA (with the operating system's support for
            // their registers), all that `run_fused` is compiled for.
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
