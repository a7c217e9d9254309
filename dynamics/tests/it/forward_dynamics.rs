//! Forward dynamics and M⁻¹ on every built-in robot, generated and generic:
//! `forward_dynamics(q, q̇, inverse_dynamics(q, q̇, q̈) + friction(q̇)) = q̈` and M⁻¹ M = 1, to a
//! tolerance that grows with M's condition number (a light wrist makes it 10⁵ or more).
//!
//! The bound: a backward-stable solve with M errs by at most about cond(M) times the
//! relative rounding of its inputs, and the torque τ is rounded in its terms M q̈, C q̇, g and
//! τ_F. With ε the machine epsilon and `ALLOWANCE` for the sums of n terms in each step:
//! |q̈ − q̈*| ≤ ALLOWANCE·ε·(‖M⁻¹‖ (‖M‖ ‖q̈‖ + ‖n‖ + ‖τ_F‖) + cond(M) ‖q̈‖) and
//! |M⁻¹ M − 1| ≤ ALLOWANCE·ε·cond(M), with cond(M) ≤ ‖M‖_F ‖M⁻¹‖_F.

use dynamics::generated::{GENERATED_MODELS, ModelVisitor, visit_generated};
use dynamics::{DynamicNewtonEuler, DynamicsModel, MassScaled, NewtonEuler, robots};
use symdyn_test_support::models::PlanarTwoLink;

use crate::common::{random_q, random_vector, rng};

/// For the rounding of sums of up to a few hundred terms in the factorization, the solve and
/// the torque: 10³ ulps.
const ALLOWANCE: f64 = 1e3;

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Checks the round trip q̈ → τ → q̈ and M⁻¹ M = 1 of `model` at (q, q̇, q̈).
fn assert_round_trip<const N: usize>(
    what: &str,
    model: &impl DynamicsModel<N>,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) {
    let m = model.mass_matrix(q);
    let minv = model.mass_matrix_inverse(q);
    let (m_norm, minv_norm) = (norm(m.as_flattened()), norm(minv.as_flattened()));
    let condition = m_norm * minv_norm;
    let eps = f64::EPSILON * ALLOWANCE;
    for (i, row) in minv.iter().enumerate() {
        for j in 0..N {
            let product: f64 = row.iter().zip(&m).map(|(x, m_row)| x * m_row[j]).sum();
            let identity = if i == j { 1.0 } else { 0.0 };
            assert!(
                (product - identity).abs() <= eps * condition,
                "{what}: (M⁻¹M)[{i}][{j}] = {product} at q = {q:?} (cond ≤ {condition:.3e})"
            );
        }
    }
    let friction = model.friction(qd);
    let id = model.inverse_dynamics(q, qd, qdd);
    let tau: [f64; N] = std::array::from_fn(|i| id[i] + friction[i]);
    let got = model.forward_dynamics(q, qd, &tau);
    let nle = model.nle(q, qd);
    let bound = eps
        * (minv_norm * (m_norm * norm(qdd) + norm(&nle) + norm(&friction)) + condition * norm(qdd));
    for (i, (got, expected)) in got.iter().zip(qdd).enumerate() {
        assert!(
            (got - expected).abs() <= bound,
            "{what}: q̈[{i}] = {got} for {expected} at q = {q:?} (bound {bound:.3e})"
        );
    }
}

/// The generated model of a built-in and its generic paths, on seeded random states.
fn round_trips_of<const N: usize, M: DynamicsModel<N>>(name: &str, generated: &M) {
    let description = robots::builtin(name).expect("a built-in of that name");
    let generic = NewtonEuler::<N>::new(&description).expect("N joints");
    let dynamic = DynamicNewtonEuler::new(&description);
    let scaled = MassScaled::new(generic.clone(), 1.3).expect("valid scale");
    let mut rng = rng(25);
    for _ in 0..50 {
        let q: [f64; N] = random_q(&mut rng, &description);
        let qd: [f64; N] = random_vector(&mut rng, 2.0);
        let qdd: [f64; N] = random_vector(&mut rng, 5.0);
        assert_round_trip(&format!("{name} generated"), generated, &q, &qd, &qdd);
        assert_round_trip(&format!("{name} Newton–Euler"), &generic, &q, &qd, &qdd);
        assert_round_trip(&format!("{name} ×1.3"), &scaled, &q, &qd, &qdd);
        // The run-time path runs the same recursions.
        let tau = generic.inverse_dynamics(&q, &qd, &qdd);
        let fixed = generic.forward_dynamics(&q, &qd, &tau);
        let at_run_time = dynamic.forward_dynamics(&q, &qd, &tau).expect("N values");
        assert_eq!(at_run_time.iter().copied().collect::<Vec<_>>(), fixed);
        let minv = dynamic.mass_matrix_inverse(&q).expect("N values");
        let expected = generic.mass_matrix_inverse(&q);
        for (i, row) in expected.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                assert_eq!(minv[(i, j)], x);
            }
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics_on_every_built_in() {
    struct Visit<'a>(&'a str);
    impl ModelVisitor for Visit<'_> {
        type Output = ();
        fn visit<const N: usize, M: DynamicsModel<N> + Copy + Send + Sync + 'static>(
            self,
            generated: M,
        ) {
            round_trips_of::<N, M>(self.0, &generated);
        }
    }
    for name in GENERATED_MODELS {
        visit_generated(name, Visit(name)).expect("generated");
    }
}

#[test]
fn the_derived_defaults_invert_inverse_dynamics() {
    // A model with only the required methods: M⁻¹ and q̈ from its M, C and g.
    let model = PlanarTwoLink::default();
    let mut rng = rng(7);
    for _ in 0..50 {
        let q: [f64; 2] = random_vector(&mut rng, 3.0);
        let qd: [f64; 2] = random_vector(&mut rng, 2.0);
        let qdd: [f64; 2] = random_vector(&mut rng, 5.0);
        assert_round_trip("planar two-link", &model, &q, &qd, &qdd);
    }
}

#[test]
fn a_run_time_model_refuses_a_torque_of_the_wrong_length() {
    let dynamic = DynamicNewtonEuler::new(&robots::builtin("elbow3r").expect("built in"));
    let error = dynamic
        .forward_dynamics(&[0.0; 3], &[0.0; 3], &[0.0; 2])
        .unwrap_err()
        .to_string();
    assert!(error.contains("`tau` has 2 values"), "{error}");
}

#[test]
fn a_mass_matrix_that_is_not_positive_definite_gives_nan_not_a_panic() {
    // A massless chain: M = 0.
    let mut description = robots::builtin("elbow3r").expect("built in");
    for joint in &mut description.joints {
        joint.link.inertial = dynamics::description::Inertial::none();
    }
    let model = NewtonEuler::<3>::new(&description).expect("3 joints");
    let scaled = MassScaled::new(model.clone(), 2.0).expect("valid scale");
    assert!(scaled.forward_dynamics(&[0.1; 3], &[0.0; 3], &[1.0; 3])[0].is_nan());
    assert!(scaled.mass_matrix_inverse(&[0.1; 3])[0][0].is_nan());
    // The articulated-body recursion divides by the joints' zero inertia: not finite either.
    assert!(!model.forward_dynamics(&[0.1; 3], &[0.0; 3], &[1.0; 3])[0].is_finite());
}
