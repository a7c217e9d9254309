//! Joint friction τ_F of the paper's eq. 1, per joint: viscous plus Coulomb,
//! τ_F = F_v q̇ + F_c sat(q̇ / ε), with the sign of q̇ smoothed to a straight line across the
//! band |q̇| < ε (sat(x) = x for |x| ≤ 1, ±1 beyond).
//!
//! The sign of an estimated velocity chatters where the joint reverses; within the band the
//! Coulomb torque goes through zero linearly, and outside it it is exactly ±F_c. The band's
//! half-width ε is part of each joint's description. This is the one friction model of the
//! workspace: the descriptions hold its parameters, and the generated models, the generic path
//! and the lab's plant all evaluate it.

/// The friction parameters of one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFriction {
    /// Viscous coefficient F_v \[N·m·s/rad\] (revolute) or \[N·s/m\] (prismatic).
    pub viscous: f64,
    /// Coulomb level F_c \[N·m\] or \[N\].
    pub coulomb: f64,
    /// Half-width ε of the band of velocities around 0 across which the sign of q̇ is
    /// smoothed \[rad/s\] or \[m/s\], positive.
    pub width: f64,
}

impl JointFriction {
    /// No friction (ε of the default band).
    pub const NONE: JointFriction = JointFriction {
        viscous: 0.0,
        coulomb: 0.0,
        width: DEFAULT_WIDTH,
    };

    /// Whether this joint has no friction at all.
    pub fn is_none(&self) -> bool {
        self.viscous == 0.0 && self.coulomb == 0.0
    }

    /// τ_F = F_v q̇ + F_c sat(q̇ / ε) at the joint velocity `qd` \[rad/s or m/s\], computed as
    /// `viscous · qd + coulomb · clamp(qd · (1/ε), −1, 1)`.
    #[inline]
    pub fn torque(&self, qd: f64) -> f64 {
        self.viscous * qd + self.coulomb * smoothed_sign(qd * (1.0 / self.width))
    }

    /// dτ_F/dq̇ = F_v + (F_c/ε) sat′(q̇/ε) at `qd`: F_v + F_c/ε inside the band, F_v outside
    /// (and on its edges, the flat side), the same products as [`Self::torque`].
    #[inline]
    pub fn slope(&self, qd: f64) -> f64 {
        let inverse_width = 1.0 / self.width;
        self.viscous + self.coulomb * inverse_width * smoothed_sign_slope(qd * inverse_width)
    }
}

/// The default half-width ε of the band across which the sign of q̇ is smoothed: 0.01 rad/s
/// (or m/s).
pub const DEFAULT_WIDTH: f64 = 0.01;

/// sat(x): `x` clamped to \[−1, 1\] (NaN stays NaN).
#[inline]
pub fn smoothed_sign(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// sat′(x): 1 inside the band |x| < 1, 0 outside and on its edges (NaN stays NaN).
#[inline]
pub fn smoothed_sign_slope(x: f64) -> f64 {
    if x.is_nan() {
        x
    } else if x.abs() < 1.0 {
        1.0
    } else {
        0.0
    }
}

/// τ_F of every joint at the joint velocities `qd`.
#[inline]
pub fn joint_friction<const N: usize>(friction: &[JointFriction; N], qd: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| friction[i].torque(qd[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const JOINT: JointFriction = JointFriction {
        viscous: 0.5,
        coulomb: 2.0,
        width: 0.1,
    };

    #[test]
    fn coulomb_is_exact_outside_the_band_and_linear_inside() {
        assert_eq!(JOINT.torque(1.0), 0.5 + 2.0);
        assert_eq!(JOINT.torque(-3.0), -1.5 - 2.0);
        assert_eq!(JOINT.torque(0.0), 0.0);
        assert!((JOINT.torque(0.05) - (0.025 + 1.0)).abs() < 1e-15);
        assert!((JOINT.torque(-0.05) + (0.025 + 1.0)).abs() < 1e-15);
    }

    #[test]
    fn the_slope_is_the_derivative_of_the_torque() {
        // Central differences away from the band's edges (τ_F is piecewise linear, so they
        // are exact up to rounding).
        for qd in [-3.0, -0.07, -0.01, 0.0, 0.03, 0.099, 2.5] {
            let h = 1e-4;
            let difference = (JOINT.torque(qd + h) - JOINT.torque(qd - h)) / (2.0 * h);
            assert!((JOINT.slope(qd) - difference).abs() < 1e-9, "{qd}");
        }
        assert_eq!(JOINT.slope(0.0), 0.5 + 2.0 / 0.1);
        assert_eq!(JOINT.slope(0.1), 0.5, "the band's edge takes the flat side");
        assert!(JOINT.slope(f64::NAN).is_nan());
    }

    #[test]
    fn no_friction_is_zero_and_nan_stays_nan() {
        assert!(JointFriction::NONE.is_none());
        assert_eq!(
            joint_friction(&[JointFriction::NONE; 2], &[3.0, -1.0]),
            [0.0, 0.0]
        );
        assert!(JOINT.torque(f64::NAN).is_nan());
    }
}
