//! Quintic polynomials with given position, velocity and acceleration at both ends, and the
//! knot velocities and accelerations of a path through via points: those of the clamped cubic
//! spline through them (zero velocity at both ends, C² inside), with zero acceleration at both
//! ends.

/// A quintic q(s) = Σ cₖ sᵏ on 0 ≤ s ≤ duration, in local time s \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    /// c₀ … c₅.
    coefficients: [f64; 6],
}

/// Position \[rad or m\], velocity and acceleration at one end of a quintic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knot {
    /// Position.
    pub q: f64,
    /// Velocity.
    pub qd: f64,
    /// Acceleration.
    pub qdd: f64,
}

impl Quintic {
    /// A constant `q`.
    pub fn constant(q: f64) -> Quintic {
        Quintic {
            coefficients: [q, 0.0, 0.0, 0.0, 0.0, 0.0],
        }
    }

    /// The quintic from `start` at s = 0 to `end` at s = `h` \[s\], h > 0.
    pub fn between(start: Knot, end: Knot, h: f64) -> Quintic {
        let (p0, v0, a0) = (start.q, start.qd, start.qdd);
        let (p1, v1, a1) = (end.q, end.qd, end.qdd);
        let delta = p1 - p0;
        let (h2, h3) = (h * h, h * h * h);
        Quintic {
            coefficients: [
                p0,
                v0,
                0.5 * a0,
                (20.0 * delta - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
                (-30.0 * delta + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2)
                    / (2.0 * h3 * h),
                (12.0 * delta - 6.0 * (v1 + v0) * h - (a0 - a1) * h2) / (2.0 * h3 * h2),
            ],
        }
    }

    /// Position, velocity and acceleration at local time `s` \[s\].
    pub fn at(&self, s: f64) -> Knot {
        let [c0, c1, c2, c3, c4, c5] = self.coefficients;
        Knot {
            q: c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5)))),
            qd: c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5))),
            qdd: 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5)),
        }
    }
}

/// The knots of one joint through `points` (start first) with the interval `durations`
/// (one fewer, each positive): the clamped cubic spline's velocities (zero at both ends; the
/// tridiagonal system of its C² conditions, de Boor, *A Practical Guide to Splines*, ch. IV)
/// and accelerations at the inner points, zero acceleration at both ends.
pub fn spline_knots(points: &[f64], durations: &[f64]) -> Vec<Knot> {
    let n = durations.len();
    let mut velocity = vec![0.0; n + 1];
    if n >= 2 {
        // Unknowns v₁ … v_{n−1}: h_k v_{k−1} + 2(h_{k−1} + h_k) v_k + h_{k−1} v_{k+1}
        // = 3 (h_k (x_k − x_{k−1})/h_{k−1} + h_{k−1} (x_{k+1} − x_k)/h_k), by the Thomas
        // algorithm (the system is diagonally dominant).
        let m = n - 1;
        let mut diagonal = vec![0.0; m];
        let mut upper = vec![0.0; m];
        let mut rhs = vec![0.0; m];
        for j in 0..m {
            let k = j + 1;
            let (before, after) = (durations[k - 1], durations[k]);
            diagonal[j] = 2.0 * (before + after);
            upper[j] = before;
            rhs[j] = 3.0
                * (after * (points[k] - points[k - 1]) / before
                    + before * (points[k + 1] - points[k]) / after);
        }
        // Lower diagonal of row j (j ≥ 1) is h_{j+1}.
        for j in 1..m {
            let factor = durations[j + 1] / diagonal[j - 1];
            diagonal[j] -= factor * upper[j - 1];
            rhs[j] -= factor * rhs[j - 1];
        }
        velocity[m] = rhs[m - 1] / diagonal[m - 1];
        for j in (0..m - 1).rev() {
            velocity[j + 1] = (rhs[j] - upper[j] * velocity[j + 2]) / diagonal[j];
        }
    }
    (0..=n)
        .map(|k| {
            // The spline's second derivative at the start of interval k (C²: also at the end
            // of interval k − 1).
            let qdd = if k == 0 || k == n {
                0.0
            } else {
                let h = durations[k];
                6.0 * (points[k + 1] - points[k]) / (h * h)
                    - (4.0 * velocity[k] + 2.0 * velocity[k + 1]) / h
            };
            Knot {
                q: points[k],
                qd: velocity[k],
                qdd,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_quintic_meets_its_end_conditions() {
        let start = Knot {
            q: 0.3,
            qd: -0.5,
            qdd: 2.0,
        };
        let end = Knot {
            q: -1.1,
            qd: 0.7,
            qdd: -3.0,
        };
        let quintic = Quintic::between(start, end, 1.7);
        for (a, b) in [(quintic.at(0.0), start), (quintic.at(1.7), end)] {
            assert_relative_eq!(a.q, b.q, epsilon = 1e-12);
            assert_relative_eq!(a.qd, b.qd, epsilon = 1e-12);
            assert_relative_eq!(a.qdd, b.qdd, epsilon = 1e-11);
        }
    }

    /// The knots are those of a C² cubic spline: at an inner knot its second derivative from
    /// the left interval equals the one from the right.
    #[test]
    fn spline_knots_are_continuous_in_acceleration() {
        let points = [0.0, 1.0, 0.5, 2.0, 2.0];
        let durations = [1.0, 0.5, 2.0, 1.5];
        let knots = spline_knots(&points, &durations);
        assert_eq!(knots.len(), 5);
        assert_eq!((knots[0].qd, knots[4].qd), (0.0, 0.0));
        assert_eq!((knots[0].qdd, knots[4].qdd), (0.0, 0.0));
        for k in 1..4 {
            let h = durations[k - 1];
            let delta = points[k] - points[k - 1];
            let from_left =
                -6.0 * delta / (h * h) + (2.0 * knots[k - 1].qd + 4.0 * knots[k].qd) / h;
            assert_relative_eq!(from_left, knots[k].qdd, epsilon = 1e-12);
        }
    }
}
