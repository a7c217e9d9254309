//! [`MassScaled`]: a model with every link's mass and inertia scaled by one factor.

use crate::DynamicsModel;
use crate::function::Output;

/// A model whose every link has its mass and inertia tensor multiplied by `scale`, the same
/// geometry and the same drives: the plant of the paper's "+5 % mass" experiment is
/// `MassScaled::new(model, 1.05)`.
///
/// M, C, g, T, U, p and β are all linear in the links' inertial parameters, and the joints'
/// armature adds a part that is not: each inertial function is `scale` times the wrapped
/// model's, less `scale − 1` times the armature's part (the function of a model of the rotors
/// alone), and friction and armature are the wrapped model's. M⁻¹ and the forward dynamics,
/// which are not linear in them, come from the scaled M, C and g. This is how a generated model,
/// whose constants are baked in at build time, serves `--mass-scale` exactly as a rebuilt
/// description (`RobotDescription::with_mass_scale`) would.
#[derive(Debug, Clone, PartialEq)]
pub struct MassScaled<M> {
    model: M,
    scale: f64,
}

/// The scale of a [`MassScaled`] model must be a positive finite number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvalidMassScale(pub f64);

impl core::fmt::Display for InvalidMassScale {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "mass scale must be a positive finite number, got {}",
            self.0
        )
    }
}

impl core::error::Error for InvalidMassScale {}

impl<M> MassScaled<M> {
    /// `model` with every mass and inertia multiplied by `scale` (> 0, finite).
    pub fn new(model: M, scale: f64) -> Result<Self, InvalidMassScale> {
        if scale.is_finite() && scale > 0.0 {
            Ok(MassScaled { model, scale })
        } else {
            Err(InvalidMassScale(scale))
        }
    }

    /// The scale factor.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The unscaled model.
    pub fn inner(&self) -> &M {
        &self.model
    }
}

/// The rotors of a model's joints alone: M = diag(I_a), T = ½ Σ I_a q̇², no C, g or U (and so,
/// by the derived defaults, p = I_a q̇, τ = I_a q̈, β = 0): the armature's part of every
/// function.
struct Rotors<const N: usize> {
    armature: [f64; N],
}

impl<const N: usize> DynamicsModel<N> for Rotors<N> {
    fn mass_matrix(&self, _q: &[f64; N]) -> [[f64; N]; N] {
        core::array::from_fn(|i| {
            let mut row = [0.0; N];
            row[i] = self.armature[i];
            row
        })
    }
    fn coriolis_matrix(&self, _q: &[f64; N], _qd: &[f64; N]) -> [[f64; N]; N] {
        [[0.0; N]; N]
    }
    fn gravity(&self, _q: &[f64; N]) -> [f64; N] {
        [0.0; N]
    }
    fn kinetic_energy(&self, _q: &[f64; N], qd: &[f64; N]) -> f64 {
        (0..N).map(|i| 0.5 * self.armature[i] * qd[i] * qd[i]).sum()
    }
    fn potential_energy(&self, _q: &[f64; N]) -> f64 {
        0.0
    }
    fn armature(&self) -> [f64; N] {
        self.armature
    }
}

/// A method of [`MassScaled`]: an `inertial` function scaled without its armature's part, a
/// `nonlinear` one (M⁻¹, q̈) derived from the scaled ones, a `drive` function the wrapped
/// model's.
macro_rules! scaled_method {
    (inertial, $method:ident ($($argument:ident),*) -> $output:ident) => {
        fn $method(&self, $($argument: &[f64; N]),*) -> output_type!($output) {
            let scale = self.scale;
            let whole = self.model.$method($($argument),*);
            let armature = self.model.armature();
            if armature.iter().all(|&a| a == 0.0) {
                return whole.map_entries(&mut |x| scale * x);
            }
            let rotors = Rotors { armature }.$method($($argument),*);
            whole.zip_entries(&rotors, &mut |x, r| scale * x + (1.0 - scale) * r)
        }
    };
    (nonlinear, $method:ident ($($argument:ident),*) -> $output:ident) => {
        fn $method(&self, $($argument: &[f64; N]),*) -> output_type!($output) {
            crate::derived::$method(self, $($argument),*)
        }
    };
    (drive, $method:ident ($($argument:ident),*) -> $output:ident) => {
        fn $method(&self, $($argument: &[f64; N]),*) -> output_type!($output) {
            self.model.$method($($argument),*)
        }
    };
}

macro_rules! define_mass_scaled {
    (
        structs { $($structs:tt)* }
        functions { $(
            $(#[$doc:meta])*
            $method:ident / $camel:ident ($($argument:ident),*) -> $output:ident
                [$default:ident, $stores:ident, $masses:ident];
        )* }
    ) => {
        impl<const N: usize, M: DynamicsModel<N>> DynamicsModel<N> for MassScaled<M> {
            $( scaled_method!($masses, $method ($($argument),*) -> $output); )*
        }
    };
}

dynamics_shared::dynamics_functions!(define_mass_scaled);
