//! Bounds on the inertia and Coriolis matrices over the joint space, and the observer gain k₀
//! they give (paper eqs. 2–5, 22, 23; DESIGN §3):
//!
//! - λ₁ = min_q λ_min(M(q))/2 and λ₂ = max_q λ_max(M(q))/2 (eq. 3), so that
//!   λ₁‖x‖² ≤ ½ xᵀM(q)x ≤ λ₂‖x‖² (eq. 2);
//! - c₀(q) = max_{‖q̇‖=1} ‖C(q, q̇)‖₂, the smallest function with ‖C(q, q̇)‖ ≤ c₀(q)‖q̇‖
//!   (eq. 5) for the spectral norm, and c̄₀ = max_q c₀(q);
//! - k₀ = c̄₀(v_max + η)/(2λ₁) (eq. 23), or the less conservative
//!   k₀ = max_q c₀(q)(v_max + η)/λ_min(M(q)) (eq. 22).
//!
//! The extrema are searched on a grid over the joint space and refined by a compass search
//! from the best grid points. λ(M) comes from `faer`'s self-adjoint eigen-solver; c₀(q), the
//! spectral norm of the 3-tensor C_k = C(q, e_k) (C is linear in q̇), from an alternating
//! power iteration started at the eigenvectors u_i of the Gram matrix G_kl = ⟨C_k, C_l⟩_F
//! and at (u_i ± u_j)/√2.
//!
//! M and C of a serial chain do not depend on q₁: turning the whole arm about the first
//! joint axis changes no kinetic energy. [`JointSpace::revolute`] therefore fixes q₁ = 0.

use std::f64::consts::PI;

use dynamics::DynamicsModel;
use faer::{Mat, Side};

/// How many of the best grid points each extremum is refined from.
const REFINED_STARTS: usize = 3;
/// The compass search stops when its step falls below this fraction of the grid spacing.
const REFINE_TOLERANCE: f64 = 1e-9;
/// Largest number of compass-search iterations per start.
const REFINE_ITERATIONS: usize = 400;
/// The power iteration for c₀(q) stops when the value changes by less than this, relatively.
const POWER_TOLERANCE: f64 = 1e-13;
/// Largest number of power iterations per start direction.
const POWER_ITERATIONS: usize = 2000;
/// Relative mismatch between C(q, x) and Σ x_k C(q, e_k) above which C is not linear in q̇.
const LINEARITY_TOLERANCE: f64 = 1e-8;
/// Largest grid accepted, in points.
const MAX_GRID_POINTS: usize = 50_000_000;

/// Default grid points per free joint of [`JointSpace::revolute`].
pub const DEFAULT_GRID_POINTS: usize = 49;

/// Why the bounds could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundsError {
    /// A joint's search range or number of grid points is invalid.
    #[error("joint {joint} of the search space: {problem}")]
    Space {
        /// The joint, numbered from 1.
        joint: usize,
        /// What is wrong.
        problem: String,
    },
    /// A model without joints has no bounds.
    #[error("the model has no joints")]
    NoJoints,
    /// The grid has too many points.
    #[error("the search grid has more than {MAX_GRID_POINTS} points")]
    GridTooLarge,
    /// The model returned a non-finite matrix.
    #[error("the model's {matrix} at q = {q:?} is not finite")]
    NonFinite {
        /// `M` or `C`.
        matrix: &'static str,
        /// The configuration.
        q: Vec<f64>,
    },
    /// M(q) is not positive definite.
    #[error("M(q) at q = {q:?} is not positive definite: its smallest eigenvalue is {lambda_min}")]
    NotPositiveDefinite {
        /// The configuration.
        q: Vec<f64>,
        /// λ_min(M(q)).
        lambda_min: f64,
    },
    /// The eigen-solver did not converge.
    #[error("the eigen-solver did not converge on {matrix} at q = {q:?}")]
    Eigen {
        /// Which matrix.
        matrix: &'static str,
        /// The configuration.
        q: Vec<f64>,
    },
    /// C(q, q̇) is not linear in q̇, which c₀ assumes.
    #[error("C(q, q̇) is not linear in q̇ at q = {q:?} (relative mismatch {mismatch:.3e})")]
    NonLinearCoriolis {
        /// The configuration.
        q: Vec<f64>,
        /// ‖C(q, x) − Σ x_k C(q, e_k)‖_F / (‖C(q, x)‖_F + ‖M(q)‖_F).
        mismatch: f64,
    },
    /// A speed bound of eq. 22/23 is not a positive finite number.
    #[error("`{name}` must be a positive finite number, got {value}")]
    Speed {
        /// `v_max` or `eta`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}

/// Where to search q: a closed range [lo, hi] per joint (\[rad\] or \[m\]) with a number of
/// equally spaced grid points (1 point fixes the joint at lo = hi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpace<const N: usize> {
    ranges: [[f64; 2]; N],
    points: [usize; N],
}

impl<const N: usize> JointSpace<N> {
    /// An all-revolute arm: q₁ fixed at 0 (M and C do not depend on it), every other joint
    /// over a full turn [−π, π] with `points` grid points.
    pub fn revolute(points: usize) -> Result<JointSpace<N>, BoundsError> {
        let ranges = std::array::from_fn(|i| if i == 0 { [0.0, 0.0] } else { [-PI, PI] });
        let points = std::array::from_fn(|i| if i == 0 { 1 } else { points });
        JointSpace::new(ranges, points)
    }

    /// Ranges `[lo, hi]` per joint and grid points per joint; one point needs lo = hi, more
    /// need lo < hi.
    pub fn new(ranges: [[f64; 2]; N], points: [usize; N]) -> Result<JointSpace<N>, BoundsError> {
        if N == 0 {
            return Err(BoundsError::NoJoints);
        }
        let mut total: usize = 1;
        for (i, (&[lo, hi], &n)) in ranges.iter().zip(&points).enumerate() {
            let problem = if !(lo.is_finite() && hi.is_finite()) {
                Some(format!("range [{lo}, {hi}] is not finite"))
            } else if n == 0 {
                Some("needs at least one grid point".to_owned())
            } else if n == 1 && lo != hi {
                Some(format!("one grid point needs lo = hi, got [{lo}, {hi}]"))
            } else if n > 1 && lo >= hi {
                Some(format!("{n} grid points need lo < hi, got [{lo}, {hi}]"))
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(BoundsError::Space {
                    joint: i + 1,
                    problem,
                });
            }
            total = total
                .checked_mul(n)
                .filter(|&t| t <= MAX_GRID_POINTS)
                .ok_or(BoundsError::GridTooLarge)?;
        }
        Ok(JointSpace { ranges, points })
    }

    /// Grid spacing of joint `i` (0 for a fixed joint).
    fn spacing(&self, i: usize) -> f64 {
        let [lo, hi] = self.ranges[i];
        if self.points[i] > 1 {
            (hi - lo) / (self.points[i] - 1) as f64
        } else {
            0.0
        }
    }

    /// The grid point with per-joint indices `index`.
    fn point(&self, index: &[usize; N]) -> [f64; N] {
        std::array::from_fn(|i| self.ranges[i][0] + self.spacing(i) * index[i] as f64)
    }
}

/// An extreme value and a configuration q where it is reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum<const N: usize> {
    /// The value.
    pub value: f64,
    /// Where it is reached (\[rad\] or \[m\]).
    pub q: [f64; N],
}

/// The bounds of paper eqs. 2–5 and the quantity eq. 22 maximizes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverBounds<const N: usize> {
    /// λ₁ = min_q λ_min(M(q))/2 \[kg·m²\] (eq. 3).
    pub lambda1: Extremum<N>,
    /// λ₂ = max_q λ_max(M(q))/2 \[kg·m²\] (eq. 3).
    pub lambda2: Extremum<N>,
    /// c̄₀ = max_q c₀(q) \[kg·m²\] with ‖C(q, q̇)‖₂ ≤ c₀(q)‖q̇‖ (eq. 5).
    pub c0_bar: Extremum<N>,
    /// max_q c₀(q)/λ_min(M(q)) (eq. 22 without the speed factor) \[1\].
    pub c0_over_lambda_min: Extremum<N>,
}

impl<const N: usize> ObserverBounds<N> {
    /// k₀ = c̄₀(v_max + η)/(2λ₁) (eq. 23) \[1/s\], for the joint-speed bound `v_max` \[rad/s\]
    /// (eq. 20) and the estimation-error margin `eta` \[rad/s\].
    pub fn k0(&self, v_max: f64, eta: f64) -> Result<f64, BoundsError> {
        Ok(self.c0_bar.value * speed_margin(v_max, eta)? / (2.0 * self.lambda1.value))
    }

    /// k₀ = max_q c₀(q)(v_max + η)/λ_min(M(q)) (eq. 22) \[1/s\], never larger than
    /// [`ObserverBounds::k0`].
    pub fn k0_pointwise(&self, v_max: f64, eta: f64) -> Result<f64, BoundsError> {
        Ok(self.c0_over_lambda_min.value * speed_margin(v_max, eta)?)
    }
}

fn speed_margin(v_max: f64, eta: f64) -> Result<f64, BoundsError> {
    for (name, value) in [("v_max", v_max), ("eta", eta)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(BoundsError::Speed { name, value });
        }
    }
    Ok(v_max + eta)
}

/// The four quantities at one configuration.
#[derive(Debug, Clone, Copy)]
struct PointValues {
    lambda_min: f64,
    lambda_max: f64,
    c0: f64,
}

/// Which extremum a search looks for; each is written as a maximization.
#[derive(Debug, Clone, Copy)]
enum Objective {
    /// −λ_min(M).
    NegLambdaMin,
    /// λ_max(M).
    LambdaMax,
    /// c₀.
    C0,
    /// c₀/λ_min(M).
    C0OverLambdaMin,
}

impl Objective {
    const ALL: [Objective; 4] = [
        Objective::NegLambdaMin,
        Objective::LambdaMax,
        Objective::C0,
        Objective::C0OverLambdaMin,
    ];

    fn needs_c0(self) -> bool {
        matches!(self, Objective::C0 | Objective::C0OverLambdaMin)
    }

    fn of(self, v: &PointValues) -> f64 {
        match self {
            Objective::NegLambdaMin => -v.lambda_min,
            Objective::LambdaMax => v.lambda_max,
            Objective::C0 => v.c0,
            Objective::C0OverLambdaMin => v.c0 / v.lambda_min,
        }
    }
}

/// λ_min and λ_max of M(q) \[kg·m²\], by `faer`'s self-adjoint eigen-solver.
pub fn inertia_eigenvalue_range<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    q: &[f64; N],
) -> Result<(f64, f64), BoundsError> {
    if N == 0 {
        return Err(BoundsError::NoJoints);
    }
    let m = model.mass_matrix(q);
    if !m.iter().flatten().all(|x| x.is_finite()) {
        return Err(BoundsError::NonFinite {
            matrix: "M",
            q: q.to_vec(),
        });
    }
    let eigenvalues = Mat::from_fn(N, N, |i, j| m[i][j])
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| BoundsError::Eigen {
            matrix: "M",
            q: q.to_vec(),
        })?;
    let (lambda_min, lambda_max) = (eigenvalues[0], eigenvalues[N - 1]);
    if lambda_min <= 0.0 {
        return Err(BoundsError::NotPositiveDefinite {
            q: q.to_vec(),
            lambda_min,
        });
    }
    Ok((lambda_min, lambda_max))
}

/// c₀(q) = max over unit q̇ of the spectral norm ‖C(q, q̇)‖₂ \[kg·m²\] (eq. 5), with a unit q̇
/// that reaches it.
pub fn coriolis_bound<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    q: &[f64; N],
) -> Result<(f64, [f64; N]), BoundsError> {
    let slices: [[[f64; N]; N]; N] = std::array::from_fn(|k| {
        let unit = std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 });
        model.coriolis_matrix(q, &unit)
    });
    if !slices.iter().flatten().flatten().all(|x| x.is_finite()) {
        return Err(BoundsError::NonFinite {
            matrix: "C",
            q: q.to_vec(),
        });
    }
    let gram = Mat::from_fn(N, N, |k, l| {
        (0..N)
            .flat_map(|i| (0..N).map(move |j| (i, j)))
            .map(|(i, j)| slices[k][i][j] * slices[l][i][j])
            .sum::<f64>()
    });
    let eigen = gram
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| BoundsError::Eigen {
            matrix: "the Gram matrix of C",
            q: q.to_vec(),
        })?;
    // Starts: the eigenvectors u_i of G and the pairs (u_i ± u_j)/√2. The eigenvectors alone
    // can span subspaces the iteration never leaves (for the elbow arm G is block diagonal).
    let u = |i: usize, k: usize| eigen.U()[(k, i)];
    let mut best = (0.0, std::array::from_fn(|i| if i == 0 { 1.0 } else { 0.0 }));
    let mut try_start = |x0: [f64; N]| {
        let (value, x) = tensor_power_iteration(&slices, x0);
        if value > best.0 {
            best = (value, x);
        }
    };
    for i in 0..N {
        try_start(std::array::from_fn(|k| u(i, k)));
        for j in i + 1..N {
            for sign in [1.0, -1.0] {
                try_start(std::array::from_fn(|k| {
                    (u(i, k) + sign * u(j, k)) * std::f64::consts::FRAC_1_SQRT_2
                }));
            }
        }
    }
    check_linearity(model, q, &slices, &best.1)?;
    Ok(best)
}

/// Σ_k x_k C_k.
fn contract<const N: usize>(slices: &[[[f64; N]; N]; N], x: &[f64; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| x[k] * slices[k][i][j]).sum()))
}

/// `v / ‖v‖`, or `None` for a zero vector.
fn normalized<const N: usize>(v: [f64; N]) -> Option<[f64; N]> {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (norm > 0.0).then(|| v.map(|x| x / norm))
}

/// A local maximum of yᵀ(Σ_k x_k C_k)z over unit x, y, z by alternating maximization, from
/// the direction `x`; returns the value and the maximizing x.
fn tensor_power_iteration<const N: usize>(
    slices: &[[[f64; N]; N]; N],
    mut x: [f64; N],
) -> (f64, [f64; N]) {
    let mut a = contract(slices, &x);
    // z starts at the unit vector of A's largest column, a start for its top right singular
    // vector.
    let column_norm =
        |a: &[[f64; N]; N], j: usize| a.iter().map(|row| row[j] * row[j]).sum::<f64>();
    let Some(largest) = (0..N).max_by(|&u, &w| column_norm(&a, u).total_cmp(&column_norm(&a, w)))
    else {
        return (0.0, x);
    };
    let mut z: [f64; N] = std::array::from_fn(|i| if i == largest { 1.0 } else { 0.0 });
    let mut value = 0.0;
    for _ in 0..POWER_ITERATIONS {
        let Some(y) = normalized(dynamics::model::mat_vec(&a, &z)) else {
            return (0.0, x);
        };
        let at_y = std::array::from_fn(|j| (0..N).map(|i| a[i][j] * y[i]).sum());
        let Some(z_next) = normalized(at_y) else {
            return (0.0, x);
        };
        z = z_next;
        let gradient = std::array::from_fn(|k| {
            (0..N)
                .flat_map(|i| (0..N).map(move |j| (i, j)))
                .map(|(i, j)| y[i] * slices[k][i][j] * z[j])
                .sum()
        });
        let Some(x_next) = normalized(gradient) else {
            return (0.0, x);
        };
        x = x_next;
        a = contract(slices, &x);
        let next: f64 = (0..N)
            .map(|i| y[i] * (0..N).map(|j| a[i][j] * z[j]).sum::<f64>())
            .sum();
        let converged = (next - value).abs() <= POWER_TOLERANCE * next.abs();
        value = next;
        if converged {
            break;
        }
    }
    (value, x)
}

/// Checks that C(q, x) = Σ_k x_k C(q, e_k), which c₀ relies on; the mismatch is measured
/// against ‖C(q, x)‖_F + ‖M(q)‖_F (same unit, kg·m²) so that round-off on a vanishing C passes.
fn check_linearity<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    q: &[f64; N],
    slices: &[[[f64; N]; N]; N],
    x: &[f64; N],
) -> Result<(), BoundsError> {
    let direct = model.coriolis_matrix(q, x);
    let combined = contract(slices, x);
    let norm = |m: &[[f64; N]; N]| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    let difference: [[f64; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| direct[i][j] - combined[i][j]));
    let mismatch = norm(&difference) / (norm(&direct) + norm(&model.mass_matrix(q)));
    if mismatch.is_nan() || mismatch > LINEARITY_TOLERANCE {
        return Err(BoundsError::NonLinearCoriolis {
            q: q.to_vec(),
            mismatch,
        });
    }
    Ok(())
}

fn values_at<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    q: &[f64; N],
    with_c0: bool,
) -> Result<PointValues, BoundsError> {
    let (lambda_min, lambda_max) = inertia_eigenvalue_range(model, q)?;
    let c0 = if with_c0 {
        coriolis_bound(model, q)?.0
    } else {
        0.0
    };
    Ok(PointValues {
        lambda_min,
        lambda_max,
        c0,
    })
}

/// The best `REFINED_STARTS` grid points of one objective, best first.
#[derive(Debug, Clone, Copy)]
struct Leaders<const N: usize> {
    entries: [Option<(f64, [f64; N])>; REFINED_STARTS],
}

impl<const N: usize> Leaders<N> {
    fn offer(&mut self, value: f64, q: [f64; N]) {
        let Some(slot) = self
            .entries
            .iter()
            .position(|e| e.is_none_or(|(best, _)| value > best))
        else {
            return;
        };
        self.entries[slot..].rotate_right(1);
        self.entries[slot] = Some((value, q));
    }
}

/// λ₁, λ₂, c̄₀ and max c₀/λ_min of `model` over `space` (paper eqs. 3, 5, 22, 23).
pub fn observer_bounds<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    space: &JointSpace<N>,
) -> Result<ObserverBounds<N>, BoundsError> {
    let mut leaders = [Leaders {
        entries: [None; REFINED_STARTS],
    }; 4];
    let mut index = [0usize; N];
    loop {
        let q = space.point(&index);
        let values = values_at(model, &q, true)?;
        for (objective, leaders) in Objective::ALL.iter().zip(&mut leaders) {
            leaders.offer(objective.of(&values), q);
        }
        // Next grid index, joint N fastest.
        let Some(joint) = (0..N).rev().find(|&i| index[i] + 1 < space.points[i]) else {
            break;
        };
        index[joint] += 1;
        index[joint + 1..].fill(0);
    }
    let mut best = [Extremum {
        value: f64::NEG_INFINITY,
        q: [0.0; N],
    }; 4];
    for ((objective, leaders), best) in Objective::ALL.iter().zip(&leaders).zip(&mut best) {
        for &(value, q) in leaders.entries.iter().flatten() {
            let refined = refine(model, space, *objective, Extremum { value, q })?;
            if refined.value > best.value {
                *best = refined;
            }
        }
    }
    let [neg_lambda_min, lambda_max, c0, ratio] = best;
    Ok(ObserverBounds {
        lambda1: Extremum {
            value: -neg_lambda_min.value / 2.0,
            q: neg_lambda_min.q,
        },
        lambda2: Extremum {
            value: lambda_max.value / 2.0,
            q: lambda_max.q,
        },
        c0_bar: c0,
        c0_over_lambda_min: ratio,
    })
}

/// Compass search for a local maximum of `objective` from `start`, inside `space`.
fn refine<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    space: &JointSpace<N>,
    objective: Objective,
    start: Extremum<N>,
) -> Result<Extremum<N>, BoundsError> {
    let mut step: [f64; N] = std::array::from_fn(|i| space.spacing(i));
    let stop: [f64; N] = step.map(|s| s * REFINE_TOLERANCE);
    let mut best = start;
    for _ in 0..REFINE_ITERATIONS {
        if (0..N).all(|i| step[i] <= stop[i]) {
            break;
        }
        let mut improved = false;
        for i in (0..N).filter(|&i| step[i] > stop[i]) {
            for direction in [1.0, -1.0] {
                let mut q = best.q;
                let [lo, hi] = space.ranges[i];
                q[i] = (q[i] + direction * step[i]).clamp(lo, hi);
                let value = objective.of(&values_at(model, &q, objective.needs_c0())?);
                if value > best.value {
                    best = Extremum { value, q };
                    improved = true;
                }
            }
        }
        if !improved {
            step.iter_mut().for_each(|s| *s *= 0.5);
        }
    }
    Ok(best)
}
