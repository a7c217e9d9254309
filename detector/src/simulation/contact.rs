//! Where the external forces act (τ_ext = Jᵀ(q) f_ext, paper eq. 6 with no moment):
//!
//! - [`ContactPoint`]: one point's position and linear velocity Jacobian, and the force that
//!   explains a joint torque there (f̂ = (Jᵀ)⁺ τ, [`detector_core::force_estimate`]);
//! - [`ArmPoint`]: a point fixed to any link of any arm, through the forward kinematics and
//!   geometric Jacobian of `dynamics::Chain`, with the elbow arm's end effector in closed form
//!   as its fast path;
//! - [`ContactModel`]: what the plant needs, the joint torque of every force acting at once
//!   ([`Contacts`]: each force at its own point; any single [`ContactPoint`]: all at that one).

use super::force::{ForceSchedule, Side};
use detector_core::force_estimate::{PointForceMap, force_estimate};
use detector_core::kinematics::ElbowArm;
use dynamics::Chain;

/// Where an external force acts on the arm: the contact point's position and its linear
/// velocity Jacobian, both in the base frame.
pub trait ContactPoint<const N: usize> {
    /// Position of the contact point \[m\] in the base frame.
    fn position(&self, q: &[f64; N]) -> [f64; 3];

    /// Linear velocity Jacobian J(q) \[m/rad\] in the base frame: ṗ = J q̇.
    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 3];

    /// The joint torque τ = Jᵀ(q) f \[N·m\] of a force `f` \[N\] in the base frame.
    fn joint_torque(&self, q: &[f64; N], f: &[f64; 3]) -> [f64; N] {
        if f.iter().all(|&f| f == 0.0) {
            return [0.0; N];
        }
        let j = self.jacobian(q);
        std::array::from_fn(|i| (0..3).map(|row| j[row][i] * f[row]).sum())
    }

    /// The force f̂ \[N\] (base frame) at the point whose joint torque best explains `tau`
    /// \[N·m\]: (Jᵀ)⁺ τ by damped least squares ([`PointForceMap`]).
    fn force_estimate(&self, q: &[f64; N], tau: &[f64; N]) -> [f64; 3] {
        PointForceMap::new(&self.jacobian(q)).apply(tau)
    }
}

/// The end effector of the elbow arm, in closed form.
impl ContactPoint<3> for ElbowArm {
    fn position(&self, q: &[f64; 3]) -> [f64; 3] {
        self.forward(q)
    }

    fn jacobian(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        ElbowArm::jacobian(self, q)
    }

    /// The block-structure solve of the elbow's Jacobian (its fast path).
    fn force_estimate(&self, q: &[f64; 3], tau: &[f64; 3]) -> [f64; 3] {
        force_estimate(self, q, tau)
    }
}

/// A point fixed to a body of a chain, through `dynamics::Chain`'s forward kinematics and
/// geometric Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainPoint<const N: usize> {
    chain: Box<Chain<N>>,
    /// 1 to N.
    body: usize,
    /// The point in the body's frame \[m\].
    point: [f64; 3],
}

impl<const N: usize> ChainPoint<N> {
    /// The point `point` \[m\] given in the frame of body `body` (1 to N) of `chain`; `None`
    /// for the base (body 0, where a force loads no joint) or a body beyond the chain.
    pub fn new(chain: &Chain<N>, body: usize, point: [f64; 3]) -> Option<ChainPoint<N>> {
        (1..=N).contains(&body).then(|| ChainPoint {
            chain: Box::new(*chain),
            body,
            point,
        })
    }
}

impl<const N: usize> ContactPoint<N> for ChainPoint<N> {
    fn position(&self, q: &[f64; N]) -> [f64; 3] {
        // `new` keeps 1 ≤ body ≤ N.
        self.chain
            .body_poses(q)
            .get(self.body - 1)
            .map_or([f64::NAN; 3], |pose| pose.apply(self.point))
    }

    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 3] {
        self.chain
            .point_jacobian(q, self.body, self.point)
            .map_or([[f64::NAN; N]; 3], |(jacobian, _)| jacobian.linear)
    }
}

/// A point of an N-joint arm where a force acts.
#[derive(Debug, Clone, PartialEq)]
pub enum ArmPoint<const N: usize> {
    /// The elbow arm's end effector (N = 3), in closed form.
    ElbowTip(ElbowArm),
    /// Any point of any link.
    Chain(ChainPoint<N>),
}

/// `x` as an array of M entries, when M is its length.
fn resized<const A: usize, const B: usize>(x: &[f64; A]) -> Option<&[f64; B]> {
    x.as_slice().try_into().ok()
}

impl<const N: usize> ContactPoint<N> for ArmPoint<N> {
    fn position(&self, q: &[f64; N]) -> [f64; 3] {
        match self {
            ArmPoint::ElbowTip(arm) => resized(q).map_or([f64::NAN; 3], |q| arm.forward(q)),
            ArmPoint::Chain(point) => point.position(q),
        }
    }

    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 3] {
        match self {
            ArmPoint::ElbowTip(arm) => resized(q)
                .map(|q| ElbowArm::jacobian(arm, q))
                .and_then(|j| {
                    let rows = [resized(&j[0]), resized(&j[1]), resized(&j[2])];
                    match rows {
                        [Some(x), Some(y), Some(z)] => Some([*x, *y, *z]),
                        _ => None,
                    }
                })
                .unwrap_or([[f64::NAN; N]; 3]),
            ArmPoint::Chain(point) => point.jacobian(q),
        }
    }

    fn force_estimate(&self, q: &[f64; N], tau: &[f64; N]) -> [f64; 3] {
        match self {
            ArmPoint::ElbowTip(arm) => match (resized(q), resized(tau)) {
                (Some(q), Some(tau)) => force_estimate(arm, q, tau),
                _ => [f64::NAN; 3],
            },
            ArmPoint::Chain(point) => point.force_estimate(q, tau),
        }
    }
}

/// What the plant needs of the contacts: the joint torque of all the forces acting at `t` and
/// the end effector's position for the records.
pub trait ContactModel<const N: usize> {
    /// τ_ext = Σ Jₖᵀ(q) fₖ(t) \[N·m\] of the forces of `forces` at `t` \[s\], taking the
    /// one-sided limit `side` where one switches.
    fn external_torque(&self, q: &[f64; N], forces: &ForceSchedule, t: f64, side: Side)
    -> [f64; N];

    /// The end effector's position \[m\], base frame.
    fn tip_position(&self, q: &[f64; N]) -> [f64; 3];
}

/// Every force at the one point.
impl<const N: usize, K: ContactPoint<N>> ContactModel<N> for K {
    fn external_torque(
        &self,
        q: &[f64; N],
        forces: &ForceSchedule,
        t: f64,
        side: Side,
    ) -> [f64; N] {
        self.joint_torque(q, &forces.at(t, side))
    }

    fn tip_position(&self, q: &[f64; N]) -> [f64; 3] {
        self.position(q)
    }
}

/// The contact points of a run: the end effector, and the point of each force of its
/// schedule (equal points shared, so that forces at one point add before Jᵀ acts on them).
#[derive(Debug, Clone, PartialEq)]
pub struct Contacts<const N: usize> {
    /// Distinct points, the end effector first.
    points: Vec<ArmPoint<N>>,
    /// For force k of the schedule, its point's index (forces beyond it act at the end
    /// effector).
    of_force: Vec<usize>,
}

impl<const N: usize> Contacts<N> {
    /// Every force at `tip`, the end effector.
    pub fn at_tip(tip: ArmPoint<N>) -> Contacts<N> {
        Contacts {
            points: vec![tip],
            of_force: Vec::new(),
        }
    }

    /// The end effector `tip` and the points `of_forces` of the schedule's forces, in its order.
    pub fn new(tip: ArmPoint<N>, of_forces: Vec<ArmPoint<N>>) -> Contacts<N> {
        let mut contacts = Contacts::at_tip(tip);
        for point in of_forces {
            let index = match contacts.points.iter().position(|p| *p == point) {
                Some(index) => index,
                None => {
                    contacts.points.push(point);
                    contacts.points.len() - 1
                }
            };
            contacts.of_force.push(index);
        }
        contacts
    }

    /// The end effector.
    pub fn tip(&self) -> &ArmPoint<N> {
        &self.points[0]
    }

    /// Where force `k` of the schedule acts.
    pub fn of_force(&self, k: usize) -> &ArmPoint<N> {
        &self.points[self.of_force.get(k).copied().unwrap_or(0)]
    }

    /// Where the first force of `forces` acting at `t` \[s\] acts (`side` at its ends), the end
    /// effector when none does.
    pub fn acting_at(&self, forces: &ForceSchedule, t: f64, side: Side) -> &ArmPoint<N> {
        forces
            .forces()
            .iter()
            .position(|force| force.acts_at(t, side))
            .map_or(self.tip(), |k| self.of_force(k))
    }
}

impl<const N: usize> ContactModel<N> for Contacts<N> {
    fn external_torque(
        &self,
        q: &[f64; N],
        forces: &ForceSchedule,
        t: f64,
        side: Side,
    ) -> [f64; N] {
        let mut total: Option<[f64; N]> = None;
        for (index, point) in self.points.iter().enumerate() {
            let mut f = [0.0; 3];
            let mut any = false;
            for (k, force) in forces.forces().iter().enumerate() {
                if self.of_force.get(k).copied().unwrap_or(0) == index {
                    for (f, value) in f.iter_mut().zip(force.at(t, side)) {
                        *f += value;
                    }
                    any = true;
                }
            }
            if !any {
                continue;
            }
            let tau = point.joint_torque(q, &f);
            total = Some(match total {
                None => tau,
                Some(sum) => std::array::from_fn(|i| sum[i] + tau[i]),
            });
        }
        total.unwrap_or([0.0; N])
    }

    fn tip_position(&self, q: &[f64; N]) -> [f64; 3] {
        self.tip().position(q)
    }
}
