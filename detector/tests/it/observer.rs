//! The reduced-order observer (eq. 19) on a planar arm and on the Table 1 arm, from x̂₂(0) = 0.

use crate::common;
use detector::choice::EstimatorKind::Observer;
use detector::kinematics::ContactPoint;
use detector::simulation::{ForceSchedule, Plant, State};
use detector_core::estimate::{ReducedOrderObserver, VelocityEstimator};
use dynamics::DynamicsModel;
use dynamics::linalg::norm;
use symdyn_test_support::models::PlanarTwoLink;

/// A contact point where no force is ever applied (position and Jacobian zero).
#[derive(Debug, Clone, Copy, Default)]
struct NoContact;

impl<const N: usize> ContactPoint<N> for NoContact {
    fn position(&self, _q: &[f64; N]) -> [f64; 3] {
        [0.0; 3]
    }

    fn jacobian(&self, _q: &[f64; N]) -> [[f64; N]; 3] {
        [[0.0; N]; 3]
    }
}

/// On a free-swinging planar arm fed its true torque (zero), the error falls from
/// ε(0) = q̇(0) at the rate k₀: after 10/k₀ it is below e⁻⁹ of its start.
#[test]
fn error_decays_at_the_gain_rate_on_a_swinging_arm() {
    let model = PlanarTwoLink::default();
    let k0 = 100.0;
    let mut observer = ReducedOrderObserver::new(k0).unwrap();
    let dt = 1e-4;
    let initial = State {
        q: [0.3, 0.5],
        qd: [0.8, -0.6],
    };
    let mut plant = Plant::new(model, NoContact, initial);
    let no_force = ForceSchedule::default();
    let error = |observer: &mut ReducedOrderObserver<2>, state: &State<2>| {
        let qd_hat = observer.estimate(&state.q, dt);
        observer
            .input(&model.mcgt(&state.q, &qd_hat), &[0.0; 2])
            .unwrap();
        norm(&[state.qd[0] - qd_hat[0], state.qd[1] - qd_hat[1]])
    };
    let initial_error = error(&mut observer, &initial);
    for k in 0..1000 {
        let t = f64::from(k) * dt;
        plant.advance(&no_force, &[0.0; 2], t, t + dt, 1).unwrap();
        let e = error(&mut observer, plant.state());
        if k == 999 {
            assert!(
                e < initial_error * (-9.0f64).exp(),
                "error {e} of {initial_error}"
            );
        }
    }
}

/// Fed the exact joint torque, the error decays exponentially at the rate k₀ (measured
/// 0.996 k₀) down to a floor of about 7·10⁻⁵ rad/s (the one-step model acceleration of the
/// sampled observer, Δt·q⃛/(2k₀)): ‖ε(t)‖ ≤ ‖ε(0)‖ e^{−0.95 k₀ t} + 10⁻⁴ rad/s over the first
/// 0.2 s, while the arm swings under gravity compensation from the paper's initial state.
#[test]
fn error_converges_exponentially_from_zero_estimate() {
    let setup = common::setup();
    let scenario = common::scenario("ideal");
    let k0 = setup.k0(&scenario).unwrap();
    let model = dynamics::Elbow3R;
    let q0 = common::initial_q(&scenario);
    let mut plant = Plant::new(
        model,
        setup.point("link3", [0.0; 3]).unwrap(),
        State {
            q: q0,
            qd: scenario.initial.velocity.as_ref().unwrap().array().unwrap(),
        },
    );
    let mut observer = ReducedOrderObserver::<3>::new(k0).unwrap();
    let no_force = ForceSchedule::default();
    let dt = 1e-3;
    let mut initial_error = None;
    for k in 0..=200 {
        let t = f64::from(k) * dt;
        let state = *plant.state();
        let qd_hat = observer.estimate(&state.q, dt);
        let error = (0..3)
            .map(|i| (state.qd[i] - qd_hat[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let e0 = *initial_error.get_or_insert(error);
        let envelope = e0 * (-0.95 * k0 * t).exp() + 1e-4;
        assert!(error <= envelope, "‖ε({t})‖ = {error} above {envelope}");
        let tau = model.gravity(&state.q);
        observer
            .input(&model.mcgt(&state.q, &qd_hat), &tau)
            .unwrap();
        plant.advance(&no_force, &tau, t, t + dt, 4).unwrap();
    }
    assert!(
        initial_error.unwrap() > 1.0,
        "starts from q̇(0) = (0.5, −0.5, 1) rad/s"
    );
}

/// In the closed loop of the ideal run (τ_tot = τ_m + r, r starting from zero as well) the
/// start-up error has fallen to 1 % of ‖q̇(0)‖ by 0.1 s (measured 0.84 %) and stays below
/// 0.02 rad/s until the first push at 2.2 s (measured 0.0103 rad/s).
#[test]
fn closed_loop_start_up_settles_before_the_first_push() {
    let outcome = common::run("ideal", Observer);
    let initial = common::velocity_error(&outcome.rows[0]);
    let settled = outcome
        .rows
        .iter()
        .filter(|r| (0.1..2.2).contains(&r.t))
        .map(common::velocity_error);
    let worst = settled.fold(0.0, f64::max);
    let at_01 = outcome
        .rows
        .iter()
        .find(|r| r.t >= 0.1)
        .map(common::velocity_error)
        .unwrap();
    assert!(at_01 <= 0.01 * initial);
    assert!(worst <= 0.02, "max ‖ε‖ = {worst} rad/s on [0.1, 2.2) s");
}
