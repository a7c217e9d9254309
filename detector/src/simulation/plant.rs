//! The ground-truth robot: the *true* dynamics model (which may differ from the controller's
//! nominal one, e.g. +5 % link masses, and carries the plant's own joint friction τ_F), driven
//! by the held commanded torque and the external forces at their contact points,
//! τ_ext = Σ Jₖᵀ(q) fₖ (paper eq. 6 with no moment), integrated by RK4 with the model's
//! forward dynamics q̈ = M⁻¹(τ_m + τ_ext − τ_F(q̇) − C q̇ − g) (paper eq. 1), the library's
//! [`DynamicsModel::forward_dynamics`].

use std::fmt;

use super::contact::ContactModel;
use super::force::{ForceSchedule, Side};
use detector_core::parameter::Shorts;
use dynamics::DynamicsModel;
use dynamics::linalg::all_finite;

/// Joint positions \[rad\] and velocities \[rad/s\] of the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize> {
    /// q \[rad\].
    pub q: [f64; N],
    /// q̇ \[rad/s\].
    pub qd: [f64; N],
}

/// The plant's forward dynamics gave an acceleration that is not finite: its inertia matrix
/// is not positive definite there, or the state or the torque is not finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonFiniteAcceleration<const N: usize> {
    /// The state it was evaluated at.
    pub state: State<N>,
}

impl<const N: usize> fmt::Display for NonFiniteAcceleration<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "true arm's forward dynamics not finite at q = {} rad, q̇ = {} rad/s (inertia matrix not positive definite, or a non-finite torque)",
            Shorts::rounded(&self.state.q, 3),
            Shorts::rounded(&self.state.qd, 3)
        )
    }
}

impl<const N: usize> std::error::Error for NonFiniteAcceleration<N> {}

/// The true robot: its model (rigid bodies, armature and joint friction), where the forces
/// act, and its state.
#[derive(Debug, Clone)]
pub struct Plant<P, K, const N: usize> {
    model: P,
    contact: K,
    state: State<N>,
}

impl<P: DynamicsModel<N>, K: ContactModel<N>, const N: usize> Plant<P, K, N> {
    /// A plant at `initial` with the true `model` (its rigid bodies, armature and friction)
    /// and the forces acting as `contact` says.
    pub fn new(model: P, contact: K, initial: State<N>) -> Self {
        Plant {
            model,
            contact,
            state: initial,
        }
    }

    /// The current state.
    pub fn state(&self) -> &State<N> {
        &self.state
    }

    /// Where the forces act.
    pub fn contact(&self) -> &K {
        &self.contact
    }

    /// The external joint torque τ_ext = Jᵀ f_ext \[N·m\] at the current state and `t` \[s\].
    pub fn external_torque(&self, forces: &ForceSchedule, t: f64, side: Side) -> [f64; N] {
        self.contact.external_torque(&self.state.q, forces, t, side)
    }

    /// q̈ \[rad/s²\] = M⁻¹(τ_m + τ_ext − τ_F − C q̇ − g) at `state` with the forces of
    /// `forces` at `t` \[s\] (one-sided limit `side`).
    fn acceleration(
        &self,
        state: &State<N>,
        tau_m: &[f64; N],
        forces: &ForceSchedule,
        (t, side): (f64, Side),
    ) -> Result<[f64; N], NonFiniteAcceleration<N>> {
        let tau_ext = self.contact.external_torque(&state.q, forces, t, side);
        let tau: [f64; N] = std::array::from_fn(|i| tau_m[i] + tau_ext[i]);
        let qdd = self.model.forward_dynamics(&state.q, &state.qd, &tau);
        if all_finite(&qdd) {
            Ok(qdd)
        } else {
            Err(NonFiniteAcceleration { state: *state })
        }
    }

    /// Advances the state over [t0, t0 + h] with the constant `tau_m` by one classical RK4
    /// step. The force is evaluated as its right limit at t0 and its left limit at t0 + h, so a
    /// force switching exactly at a step boundary is integrated exactly; callers split steps at
    /// switching instants inside them (see [`ForceSchedule::breakpoint_within`]).
    pub fn rk4_step(
        &mut self,
        forces: &ForceSchedule,
        tau_m: &[f64; N],
        t0: f64,
        h: f64,
    ) -> Result<(), NonFiniteAcceleration<N>> {
        let s0 = self.state;
        let f_start = (t0, Side::After);
        let f_middle = (t0 + 0.5 * h, Side::After);
        let f_end = (t0 + h, Side::Before);
        let shifted = |by: f64, k: &State<N>| State {
            q: std::array::from_fn(|i| s0.q[i] + by * k.q[i]),
            qd: std::array::from_fn(|i| s0.qd[i] + by * k.qd[i]),
        };
        let derivative =
            |s: &State<N>, at: (f64, Side)| -> Result<State<N>, NonFiniteAcceleration<N>> {
                Ok(State {
                    q: s.qd,
                    qd: self.acceleration(s, tau_m, forces, at)?,
                })
            };
        let k1 = derivative(&s0, f_start)?;
        let k2 = derivative(&shifted(0.5 * h, &k1), f_middle)?;
        let k3 = derivative(&shifted(0.5 * h, &k2), f_middle)?;
        let k4 = derivative(&shifted(h, &k3), f_end)?;
        let combine = |a: [f64; N], b: [f64; N], c: [f64; N], d: [f64; N], x: [f64; N]| {
            std::array::from_fn(|i| x[i] + h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]))
        };
        self.state = State {
            q: combine(k1.q, k2.q, k3.q, k4.q, s0.q),
            qd: combine(k1.qd, k2.qd, k3.qd, k4.qd, s0.qd),
        };
        Ok(())
    }

    /// Advances the state over one sample interval [t0, t1] with the held `tau_m` by
    /// `substeps` equal RK4 steps, each split at any instant inside it where a force switches.
    pub fn advance(
        &mut self,
        forces: &ForceSchedule,
        tau_m: &[f64; N],
        t0: f64,
        t1: f64,
        substeps: u32,
    ) -> Result<(), NonFiniteAcceleration<N>> {
        let n = f64::from(substeps.max(1));
        for j in 0..substeps.max(1) {
            let a = t0 + (t1 - t0) * f64::from(j) / n;
            let b = t0 + (t1 - t0) * f64::from(j + 1) / n;
            let mut start = a;
            while let Some(switch) = forces.breakpoint_within(start, b) {
                self.rk4_step(forces, tau_m, start, switch - start)?;
                start = switch;
            }
            self.rk4_step(forces, tau_m, start, b - start)?;
        }
        Ok(())
    }
}
