//! The derivatives of inverse and forward dynamics on every built-in robot: against central
//! differences of the functions they differentiate, the generated and the generic paths
//! against each other, and the Table 1 arm's against derivatives taken by hand.

use dynamics::generated::{GENERATED_MODELS, ModelVisitor, visit_generated};
use dynamics::{DynamicNewtonEuler, DynamicsModel, Elbow3R, NewtonEuler, robots};

use crate::common::{random_q, random_vector, rng};

/// The central-difference step: the truncation error of (f(x + h) − f(x − h)) / 2h is
/// h² f‴/6 and its rounding about ε f/h, both below 10⁻⁸ of the function's scale at h = 10⁻⁴
/// (f‴ of sines and cosines of q has the size of f; the prismatic joints' terms are at most
/// quadratic in q).
const STEP: f64 = 1e-4;

/// What a central difference with [`STEP`] may differ by, relative to the function's scale:
/// ten times h² + ε/h.
fn tolerance() -> f64 {
    10.0 * (STEP * STEP + f64::EPSILON / STEP)
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `[i][j]` = ∂fᵢ/∂xⱼ at `x` by central differences with [`STEP`].
fn differences<const N: usize>(x: &[f64; N], f: impl Fn(&[f64; N]) -> [f64; N]) -> [[f64; N]; N] {
    let mut d = [[0.0; N]; N];
    for j in 0..N {
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += STEP;
        minus[j] -= STEP;
        let (fp, fm) = (f(&plus), f(&minus));
        for i in 0..N {
            d[i][j] = (fp[i] - fm[i]) / (plus[j] - minus[j]);
        }
    }
    d
}

fn assert_matrix_close<const N: usize>(
    what: &str,
    got: &[[f64; N]; N],
    expected: &[[f64; N]; N],
    bound: f64,
) {
    for i in 0..N {
        for j in 0..N {
            assert!(
                (got[i][j] - expected[i][j]).abs() <= bound,
                "{what}[{i}][{j}] = {} for {} (bound {bound:.3e})",
                got[i][j],
                expected[i][j]
            );
        }
    }
}

/// Every derivative of `model` against central differences of its functions at (q, q̇, q̈).
fn assert_derivatives_are_differences<const N: usize>(
    what: &str,
    model: &impl DynamicsModel<N>,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) {
    // The torque's scale: its terms M q̈, C q̇ and g, and their rates.
    let m = model.mass_matrix(q);
    let scale = norm(m.as_flattened()) * (norm(qdd) + norm(qd) * norm(qd) + 1.0)
        + norm(&model.gravity(q))
        + 1.0;
    let d = model.inverse_dynamics_derivatives(q, qd, qdd);
    let dq = differences(q, |q| model.inverse_dynamics(q, qd, qdd));
    let dqd = differences(qd, |qd| model.inverse_dynamics(q, qd, qdd));
    let bound = tolerance() * scale;
    assert_matrix_close(&format!("{what} ∂τ/∂q"), &d.dtau_dq, &dq, bound);
    assert_matrix_close(&format!("{what} ∂τ/∂q̇"), &d.dtau_dqd, &dqd, bound);
    // Forward dynamics at the torque of (q, q̇, q̈), away from friction's kinks.
    let friction = model.friction(qd);
    let id = model.inverse_dynamics(q, qd, qdd);
    let tau: [f64; N] = std::array::from_fn(|i| id[i] + friction[i]);
    let f = model.forward_dynamics_derivatives(q, qd, &tau);
    let minv = model.mass_matrix_inverse(q);
    // q̈ scales as M⁻¹ times the torque's scale (and its rates).
    let fd_bound = tolerance() * norm(minv.as_flattened()) * scale;
    let dq = differences(q, |q| model.forward_dynamics(q, qd, &tau));
    let dqd = differences(qd, |qd| model.forward_dynamics(q, qd, &tau));
    let dtau = differences(&tau, |tau| model.forward_dynamics(q, qd, tau));
    assert_matrix_close(&format!("{what} ∂q̈/∂q"), &f.dqdd_dq, &dq, fd_bound);
    assert_matrix_close(&format!("{what} ∂q̈/∂q̇"), &f.dqdd_dqd, &dqd, fd_bound);
    assert_matrix_close(&format!("{what} ∂q̈/∂τ"), &f.minv, &dtau, fd_bound);
    // ∂q̈/∂τ is M⁻¹, to the rounding of two programs of it: 10³ ulps of cond(M) ‖M⁻¹‖.
    let condition = norm(m.as_flattened()) * norm(minv.as_flattened());
    let minv_bound = 1e3 * f64::EPSILON * condition * norm(minv.as_flattened());
    assert_matrix_close(&format!("{what} M⁻¹"), &f.minv, &minv, minv_bound);
}

fn derivatives_of<const N: usize, M: DynamicsModel<N>>(name: &str, generated: &M) {
    let description = robots::builtin(name).expect("a built-in of that name");
    let generic = NewtonEuler::<N>::new(&description).expect("N joints");
    let dynamic = DynamicNewtonEuler::new(&description);
    let mut rng = rng(2018);
    for _ in 0..10 {
        let q: [f64; N] = random_q(&mut rng, &description);
        // Velocities clear of friction's smoothing band, where τ_F has kinks.
        let qd: [f64; N] = random_vector(&mut rng, 2.0).map(|x: f64| x.signum() * (x.abs() + 0.5));
        let qdd: [f64; N] = random_vector(&mut rng, 5.0);
        assert_derivatives_are_differences(&format!("{name} generated"), generated, &q, &qd, &qdd);
        assert_derivatives_are_differences(
            &format!("{name} Newton–Euler"),
            &generic,
            &q,
            &qd,
            &qdd,
        );
        // The run-time path runs the same recursion.
        let d = generic.inverse_dynamics_derivatives(&q, &qd, &qdd);
        let at_run_time = dynamic
            .inverse_dynamics_derivatives(&q, &qd, &qdd)
            .expect("N values");
        let tau = generic.inverse_dynamics(&q, &qd, &qdd);
        let f = generic.forward_dynamics_derivatives(&q, &qd, &tau);
        let f_at_run_time = dynamic
            .forward_dynamics_derivatives(&q, &qd, &tau)
            .expect("N values");
        let minv = norm(f.minv.as_flattened());
        let slope = generic.friction_slope(&qd);
        for i in 0..N {
            for j in 0..N {
                assert_eq!(at_run_time.dtau_dq[(i, j)], d.dtau_dq[i][j]);
                assert_eq!(at_run_time.dtau_dqd[(i, j)], d.dtau_dqd[i][j]);
                assert_eq!(f_at_run_time.minv[(i, j)], f.minv[i][j]);
                // faer sums the products in its own order: equal to rounding.
                let bound = 1e-12 * minv * norm(d.dtau_dq.as_flattened());
                assert!((f_at_run_time.dqdd_dq[(i, j)] - f.dqdd_dq[i][j]).abs() <= bound);
                let with_slope = norm(d.dtau_dqd.as_flattened()) + norm(&slope);
                let bound = 1e-12 * minv * with_slope;
                assert!((f_at_run_time.dqdd_dqd[(i, j)] - f.dqdd_dqd[i][j]).abs() <= bound);
            }
        }
    }
}

#[test]
fn derivatives_are_central_differences_on_every_built_in() {
    struct Visit<'a>(&'a str);
    impl ModelVisitor for Visit<'_> {
        type Output = ();
        fn visit<const N: usize, M: DynamicsModel<N> + Copy + Send + Sync + 'static>(
            self,
            generated: M,
        ) {
            derivatives_of::<N, M>(self.0, &generated);
        }
    }
    for name in GENERATED_MODELS {
        visit_generated(name, Visit(name)).expect("generated");
    }
}

/// The Table 1 arm: U = g₀ (m₂ l₂/2 s₂ + m₃ (l₂ s₂ + l₃/2 s₂₃)) + const = 9.81 (5 s₂ + s₂₃),
/// so at rest ∂τ/∂q = ∂g/∂q with g = 9.81 (0, 5 c₂ + c₂₃, c₂₃). Joint 1 is decoupled
/// (M₁₂ = M₁₃ = 0) with M₁₁ = 3/8 + (247/120) c₂² + c₂ c₂₃ + (61/240) c₂₃² (the links as
/// cylinders about the vertical axis), so τ₁ = M₁₁ q̈₁ + Ṁ₁₁ q̇₁ and
/// ∂τ₁/∂q̇ = (Ṁ₁₁, ∂M₁₁/∂q₂ q̇₁, ∂M₁₁/∂q₃ q̇₁).
#[test]
fn the_table1_arm_has_its_hand_derived_derivatives() {
    let generic =
        NewtonEuler::<3>::new(&robots::builtin("elbow3r").expect("built in")).expect("3 joints");
    let models: [(&str, &dyn DynamicsModel<3>); 2] =
        [("generated", &Elbow3R), ("Newton–Euler", &generic)];
    for q in [[0.0_f64, 0.0, 0.0], [0.3, -0.7, 1.1], [2.0, 1.2, -2.5]] {
        let (s2, c2) = q[1].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let g = 9.81;
        let dg = [
            [0.0, 0.0, 0.0],
            [0.0, -g * (5.0 * s2 + s23), -g * s23],
            [0.0, -g * s23, -g * s23],
        ];
        let dm11_dq2 =
            -(247.0 / 60.0) * c2 * s2 - (s2 * c23 + c2 * s23) - (61.0 / 120.0) * c23 * s23;
        let dm11_dq3 = -c2 * s23 - (61.0 / 120.0) * c23 * s23;
        let qd = [0.8, -1.3, 0.6];
        let row1 = [
            dm11_dq2 * qd[1] + dm11_dq3 * qd[2],
            dm11_dq2 * qd[0],
            dm11_dq3 * qd[0],
        ];
        for (what, model) in models {
            let at_rest = model.inverse_dynamics_derivatives(&q, &[0.0; 3], &[0.0; 3]);
            assert_matrix_close(&format!("{what} ∂g/∂q"), &at_rest.dtau_dq, &dg, 1e-12);
            assert_eq!(
                at_rest.dtau_dqd, [[0.0; 3]; 3],
                "{what}: C q̇ is quadratic in q̇"
            );
            let moving = model.inverse_dynamics_derivatives(&q, &qd, &[0.4, -0.2, 1.0]);
            for (j, expected) in row1.iter().enumerate() {
                assert!(
                    (moving.dtau_dqd[0][j] - expected).abs() < 1e-12,
                    "{what} ∂τ₁/∂q̇{}: {} for {expected}",
                    j + 1,
                    moving.dtau_dqd[0][j]
                );
            }
        }
    }
}

/// A model with only the required methods of `NewtonEuler<3>`: every other one is the trait's
/// default (`dynamics::derived`).
struct RequiredOnly(NewtonEuler<3>);

impl DynamicsModel<3> for RequiredOnly {
    fn mass_matrix(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        self.0.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; 3], qd: &[f64; 3]) -> [[f64; 3]; 3] {
        self.0.coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; 3]) -> [f64; 3] {
        self.0.gravity(q)
    }
    fn kinetic_energy(&self, q: &[f64; 3], qd: &[f64; 3]) -> f64 {
        self.0.kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &[f64; 3]) -> f64 {
        self.0.potential_energy(q)
    }
}

#[test]
fn the_default_derivatives_are_the_exact_ones_to_the_accuracy_of_their_differences() {
    // The default steps by h = ε^⅓ max(1, |x|): truncation h² f‴/6 and rounding ε f/h, each
    // about 4·10⁻¹¹ of the torque's scale; allowed ten times their sum.
    let h = f64::EPSILON.cbrt();
    let allowed = 10.0 * (h * h + f64::EPSILON / h);
    let exact =
        NewtonEuler::<3>::new(&robots::builtin("elbow3r").expect("built in")).expect("3 joints");
    let defaults = RequiredOnly(exact.clone());
    let mut rng = rng(3);
    for _ in 0..20 {
        let q: [f64; 3] = random_vector(&mut rng, 3.0);
        let qd: [f64; 3] = random_vector(&mut rng, 2.0);
        let qdd: [f64; 3] = random_vector(&mut rng, 5.0);
        let m = exact.mass_matrix(&q);
        let scale = norm(m.as_flattened()) * (norm(&qdd) + norm(&qd) * norm(&qd) + 1.0)
            + norm(&exact.gravity(&q));
        let (got, expected) = (
            defaults.inverse_dynamics_derivatives(&q, &qd, &qdd),
            exact.inverse_dynamics_derivatives(&q, &qd, &qdd),
        );
        assert_matrix_close(
            "default ∂τ/∂q",
            &got.dtau_dq,
            &expected.dtau_dq,
            allowed * scale,
        );
        assert_matrix_close(
            "default ∂τ/∂q̇",
            &got.dtau_dqd,
            &expected.dtau_dqd,
            allowed * scale,
        );
        let tau = exact.inverse_dynamics(&q, &qd, &qdd);
        let minv = norm(exact.mass_matrix_inverse(&q).as_flattened());
        let (got, expected) = (
            defaults.forward_dynamics_derivatives(&q, &qd, &tau),
            exact.forward_dynamics_derivatives(&q, &qd, &tau),
        );
        let bound = allowed * minv * scale;
        assert_matrix_close("default ∂q̈/∂q", &got.dqdd_dq, &expected.dqdd_dq, bound);
        assert_matrix_close("default ∂q̈/∂q̇", &got.dqdd_dqd, &expected.dqdd_dqd, bound);
    }
}
