//! Shared by the integration tests: random DH chains, an interpreter of the lowered programs
//! behind the `DynamicsModel` trait, and comparisons scaled to the size of each quantity.

#![allow(dead_code, reason = "each test binary uses part of it")]

pub mod pinocchio;

use approx::assert_relative_eq;
use dynamics::DynamicsModel;
use dynamics::function::{Function, Output};
use dynamics::kernel::{Kernel, Program, Separate, WithKernel};
use dynamics_gen::RobotDescription;
use dynamics_gen::internals::{Arithmetic, interpret};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The Table 1 arm as the build sees it.
pub fn elbow3r() -> RobotDescription {
    RobotDescription::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../dynamics/robots/elbow3r.toml"
    ))
    .expect("elbow3r.toml is valid")
}

/// A random `n`-joint DH chain: revolute or prismatic joints, twists in {0, ±π/2}, two-digit
/// lengths, a solid cylinder or a random diagonal tensor per link.
pub fn random_chain_toml(rng: &mut ChaCha8Rng, n: usize) -> String {
    let mut toml = String::from("gravity = [0.0, 0.0, -9.81]\n");
    let length = |rng: &mut ChaCha8Rng| f64::from(rng.random_range(-60i32..=60)) / 100.0;
    for _ in 0..n {
        let alpha = ["0", "\"pi/2\"", "\"-pi/2\""][rng.random_range(0..3)];
        let a = length(rng);
        if rng.random_bool(0.7) {
            toml += &format!(
                "[[joint]]\nkind = \"revolute\"\na = {a}\nalpha = {alpha}\nd = {}\n",
                length(rng)
            );
        } else {
            let theta = ["0", "\"pi/2\"", "\"-pi/2\""][rng.random_range(0..3)];
            toml += &format!(
                "[[joint]]\nkind = \"prismatic\"\na = {a}\nalpha = {alpha}\ntheta = {theta}\noffset = {}\n",
                length(rng)
            );
        }
        let mass = f64::from(rng.random_range(5..=150)) / 10.0;
        let com = [length(rng), length(rng), length(rng)];
        toml += &format!(
            "[joint.link]\nmass = {mass}\ncom = [{}, {}, {}]\n",
            com[0], com[1], com[2]
        );
        if rng.random_bool(0.5) {
            let axis = ["x", "y", "z"][rng.random_range(0..3)];
            let l = f64::from(rng.random_range(10..=60)) / 100.0;
            let r = f64::from(rng.random_range(2..=20)) / 100.0;
            toml += &format!("cylinder = {{ length = {l}, radius = {r}, axis = \"{axis}\" }}\n");
        } else {
            // Principal moments that satisfy the triangle inequality.
            let (i1, i2) = (
                f64::from(rng.random_range(10..=100)) / 1000.0,
                f64::from(rng.random_range(10..=100)) / 1000.0,
            );
            // |I₁ − I₂| < I₃ < I₁ + I₂, on a 1e-5 grid.
            let (lo, hi) = (f64::abs(i1 - i2), i1 + i2);
            let i3 =
                ((lo + (hi - lo) * f64::from(rng.random_range(1..=9)) / 10.0) * 1e5).round() / 1e5;
            toml += &format!("inertia = [[{i1}, 0.0, 0.0], [0.0, {i2}, 0.0], [0.0, 0.0, {i3}]]\n");
        }
    }
    toml
}

/// A random `n`-joint DH chain of the general kind: every twist an arbitrary angle, revolute
/// joints with arbitrary offsets, prismatic ones with a random constant θ, centres of mass
/// off every axis and full inertia tensors (a diagonal one that satisfies the triangle
/// inequality, turned by a random rotation, so every product of inertia is nonzero).
pub fn random_general_chain_toml(rng: &mut ChaCha8Rng, n: usize) -> String {
    let mut toml = String::from("gravity = [0.3, -0.2, -9.81]\n");
    let length = |rng: &mut ChaCha8Rng| f64::from(rng.random_range(-60i32..=60)) / 100.0;
    let angle = |rng: &mut ChaCha8Rng| f64::from(rng.random_range(-314i32..=314)) / 100.0;
    for i in 0..n {
        let (a, alpha) = (length(rng), angle(rng));
        // Every third joint prismatic.
        if i % 3 == 2 {
            toml += &format!(
                "[[joint]]\nkind = \"prismatic\"\na = {a}\nalpha = {alpha}\ntheta = {}\noffset = {}\n",
                angle(rng),
                length(rng)
            );
        } else {
            toml += &format!(
                "[[joint]]\nkind = \"revolute\"\na = {a}\nalpha = {alpha}\nd = {}\noffset = {}\n",
                length(rng),
                angle(rng)
            );
        }
        let mass = f64::from(rng.random_range(5..=150)) / 10.0;
        let com: [f64; 3] = std::array::from_fn(|_| {
            let c = length(rng) / 2.0;
            if c == 0.0 { 0.05 } else { c }
        });
        // Principal moments with |I₁ − I₂| < I₃ < I₁ + I₂, strictly inside.
        let (i1, i2) = (
            f64::from(rng.random_range(20..=100)) / 1000.0,
            f64::from(rng.random_range(20..=100)) / 1000.0,
        );
        let (lo, hi) = ((i1 - i2).abs(), i1 + i2);
        let i3 = lo + (hi - lo) * f64::from(rng.random_range(2..=8)) / 10.0;
        let moments = [i1, i2, i3];
        // A rotation R = Rz(a) Ry(b) Rx(c); tensor R diag Rᵀ, rounded to 1e-9.
        let (za, yb, xc) = (angle(rng), angle(rng), angle(rng));
        let rz = [
            [za.cos(), -za.sin(), 0.0],
            [za.sin(), za.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ];
        let ry = [
            [yb.cos(), 0.0, yb.sin()],
            [0.0, 1.0, 0.0],
            [-yb.sin(), 0.0, yb.cos()],
        ];
        let rx = [
            [1.0, 0.0, 0.0],
            [0.0, xc.cos(), -xc.sin()],
            [0.0, xc.sin(), xc.cos()],
        ];
        let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())
            })
        };
        let r = mul(mul(rz, ry), rx);
        let t: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let x: f64 = (0..3).map(|k| r[i][k] * moments[k] * r[j][k]).sum();
                (x * 1e9).round() / 1e9
            })
        });
        // Rounding to 1e-9 keeps it symmetric and far inside the triangle inequality.
        toml += &format!(
            "[joint.link]\nmass = {mass}\ncom = [{}, {}, {}]\ninertia = [[{}, {}, {}], [{}, {}, {}], [{}, {}, {}]]\n",
            com[0],
            com[1],
            com[2],
            t[0][0],
            t[0][1],
            t[0][2],
            t[1][0],
            t[1][1],
            t[1][2],
            t[2][0],
            t[2][1],
            t[2][2]
        );
    }
    toml
}

/// A parsed general random chain named `general{seed}`.
pub fn random_general_chain(seed: u64, n: usize) -> RobotDescription {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let toml = random_general_chain_toml(&mut rng, n);
    RobotDescription::parse(
        &format!("general{seed}"),
        &toml,
        &format!("general{seed}.toml"),
    )
    .unwrap_or_else(|e| panic!("general chain {seed} is valid: {e}\n{toml}"))
}

/// A parsed random chain named `random{index}`.
pub fn random_chain(seed: u64, n: usize) -> RobotDescription {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let toml = random_chain_toml(&mut rng, n);
    RobotDescription::parse(
        &format!("random{seed}"),
        &toml,
        &format!("random{seed}.toml"),
    )
    .unwrap_or_else(|e| panic!("random chain {seed} is valid: {e}\n{toml}"))
}

/// Seeded random states: q in [−2π, 2π] (prismatic joints in [−0.5, 0.5] m), q̇ in [−4, 4].
pub fn states<const N: usize>(
    robot: &RobotDescription,
    seed: u64,
    count: usize,
) -> Vec<([f64; N], [f64; N])> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let q = std::array::from_fn(|i| match robot.joints[i].kind() {
                dynamics_gen::JointKind::Revolute => {
                    rng.random_range(-2.0 * std::f64::consts::PI..2.0 * std::f64::consts::PI)
                }
                dynamics_gen::JointKind::Prismatic => rng.random_range(-0.5..0.5),
            });
            let qd = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
            (q, qd)
        })
        .collect()
}

/// The programs of a description, run by their interpreter: exactly the operations that
/// would be emitted, one [`Program`] per function.
pub struct Lowered<const N: usize> {
    pipeline: dynamics_gen::internals::Pipeline,
    arithmetic: Arithmetic,
}

/// [`Lowered`] behind the trait, like every other model.
pub type Interpreted<const N: usize> = WithKernel<Lowered<N>, Separate>;

/// The programs of `robot` (N joints), interpreted with `std`'s sines and cosines and every
/// operation rounded separately.
pub fn interpreted<const N: usize>(robot: &RobotDescription) -> Interpreted<N> {
    interpreted_with(robot, Arithmetic::default())
}

/// As [`interpreted`], with the sines, cosines and multiply–adds of `arithmetic`.
pub fn interpreted_with<const N: usize>(
    robot: &RobotDescription,
    arithmetic: Arithmetic,
) -> Interpreted<N> {
    assert_eq!(robot.dof(), N);
    WithKernel::new(Lowered {
        pipeline: dynamics_gen::internals::pipeline(robot).expect("derivable"),
        arithmetic,
    })
}

impl<const N: usize> Lowered<N> {
    /// The arguments of the programs' sines and cosines at `q` (each joint angle plus its
    /// offset).
    pub fn angles(&self, q: &[f64; N]) -> Vec<f64> {
        self.pipeline
            .simplifier
            .symbols
            .angles()
            .iter()
            .filter_map(|a| match a.kind {
                dynamics_gen::internals::AngleKind::Joint { joint, offset } => {
                    Some(q[joint] + offset)
                }
                _ => None,
            })
            .collect()
    }
}

/// The program of `F`, interpreted with the model's own arithmetic (whatever `K`).
impl<F: Function<N>, const N: usize> Program<F, N> for Lowered<N> {
    fn run<K: Kernel>(&self, arguments: F::Arguments<'_>) -> F::Output {
        let program = self
            .pipeline
            .programs
            .iter()
            .find(|p| p.kind().name() == F::NAME)
            .expect("every function is lowered");
        let named: Vec<(&str, &[f64])> = F::ARGUMENTS
            .iter()
            .enumerate()
            .map(|(i, &name)| {
                let values = F::argument(arguments, i).expect("an argument per name");
                (name, values.as_slice())
            })
            .collect();
        let values = interpret(
            program,
            &self.pipeline.simplifier.symbols,
            &named,
            self.arithmetic,
        );
        assert_eq!(values.len(), <F::Output as Output>::LEN, "{}", F::NAME);
        let mut values = values.into_iter();
        F::Output::from_entries(&mut || values.next().expect("as many values as entries"))
    }
}

/// Every output of every function of `model` at (q, q̇), with q̈ = q̇ for τ, in one list.
pub fn all_outputs<const N: usize>(
    model: &impl DynamicsModel<N>,
    q: &[f64; N],
    qd: &[f64; N],
) -> Vec<f64> {
    let mcgt = model.mcgt(q, qd);
    let mut all: Vec<f64> = model.mass_matrix(q).as_flattened().to_vec();
    all.extend(model.coriolis_matrix(q, qd).as_flattened());
    all.extend(model.gravity(q));
    all.push(model.kinetic_energy(q, qd));
    all.push(model.potential_energy(q));
    all.extend(model.momentum(q, qd));
    all.extend(model.beta(q, qd));
    all.extend(model.nle(q, qd));
    all.extend(model.inverse_dynamics(q, qd, qd));
    all.extend(mcgt.m.as_flattened());
    all.extend(mcgt.c.as_flattened());
    all.extend(mcgt.g);
    all.push(mcgt.t);
    all.extend(model.friction(qd));
    all.extend(model.armature());
    all
}

/// Euclidean norm.
pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `a` equals `b` to a relative error of `tol`, measured against the size of the whole
/// quantity (`scale`, at least 1e-300), so that entries that are zero compare sensibly.
pub fn assert_close(what: &str, a: &[f64], b: &[f64], scale: f64, tol: f64) {
    let scale = scale.max(1e-300);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(x.is_finite(), "{what}[{i}] = {x}");
        assert_relative_eq!(*x, *y, epsilon = tol * scale, max_relative = tol);
        let _ = i;
    }
}

/// `C q̇` and `Cᵀ q̇`.
pub fn c_products<const N: usize>(c: &[[f64; N]; N], qd: &[f64; N]) -> ([f64; N], [f64; N]) {
    (
        std::array::from_fn(|i| (0..N).map(|j| c[i][j] * qd[j]).sum()),
        std::array::from_fn(|j| (0..N).map(|i| c[i][j] * qd[i]).sum()),
    )
}

/// Every quantity of `model` against `reference` on `states`, relative error ≤ `tol` (each
/// quantity's scale is the reference's norm plus the products that make it up).
pub fn compare_models<const N: usize>(
    model: &impl DynamicsModel<N>,
    reference: &impl DynamicsModel<N>,
    states: &[([f64; N], [f64; N])],
    tol: f64,
) {
    for (q, qd) in states {
        let m = reference.mass_matrix(q);
        let m_scale = norm(m.as_flattened());
        let v_scale = norm(qd).max(1.0);
        assert_close(
            "M",
            model.mass_matrix(q).as_flattened(),
            m.as_flattened(),
            m_scale,
            tol,
        );
        let c = reference.coriolis_matrix(q, qd);
        // C is linear in q̇ and its entries carry derivatives of M: scale ‖M‖‖q̇‖² per metre.
        let c_scale = m_scale * v_scale * v_scale;
        // Both are the Christoffel factorization: equal entry by entry.
        assert_close(
            "C",
            model.coriolis_matrix(q, qd).as_flattened(),
            c.as_flattened(),
            c_scale,
            tol,
        );
        let g = reference.gravity(q);
        let g_scale = norm(&g).max(reference.potential_energy(q).abs()).max(1.0);
        assert_close("g", &model.gravity(q), &g, g_scale, tol);
        let t = reference.kinetic_energy(q, qd);
        assert_close(
            "T",
            &[model.kinetic_energy(q, qd)],
            &[t],
            m_scale * v_scale * v_scale,
            tol,
        );
        let u = reference.potential_energy(q);
        assert_close("U", &[model.potential_energy(q)], &[u], g_scale, tol);
        let p = reference.momentum(q, qd);
        assert_close("p", &model.momentum(q, qd), &p, m_scale * v_scale, tol);
        let beta = reference.beta(q, qd);
        assert_close("β", &model.beta(q, qd), &beta, g_scale + c_scale, tol);
        let nle = reference.nle(q, qd);
        assert_close("nle", &model.nle(q, qd), &nle, g_scale + c_scale, tol);
        // A q̈ of the size of q̇, different in every component.
        let qdd: [f64; N] = std::array::from_fn(|i| qd[(i + 1) % N] - 0.5 * qd[i]);
        let tau = reference.inverse_dynamics(q, qd, &qdd);
        assert_close(
            "τ",
            &model.inverse_dynamics(q, qd, &qdd),
            &tau,
            g_scale + c_scale,
            tol,
        );
        let fused = model.mcgt(q, qd);
        assert_close(
            "mcgt.m",
            fused.m.as_flattened(),
            m.as_flattened(),
            m_scale,
            tol,
        );
        assert_close(
            "mcgt.c",
            fused.c.as_flattened(),
            c.as_flattened(),
            c_scale,
            tol,
        );
        assert_close("mcgt.g", &fused.g, &g, g_scale, tol);
        assert_close("mcgt.t", &[fused.t], &[t], m_scale * v_scale * v_scale, tol);
        let friction = reference.friction(qd);
        let f_scale = norm(&friction).max(1.0);
        assert_close("friction", &model.friction(qd), &friction, f_scale, tol);
        // A solve with M loses up to cond(M) ≤ ‖M‖_F ‖M⁻¹‖_F times its inputs' rounding.
        let minv = reference.mass_matrix_inverse(q);
        let minv_scale = norm(minv.as_flattened());
        let condition = m_scale * minv_scale;
        assert_close(
            "M⁻¹",
            model.mass_matrix_inverse(q).as_flattened(),
            minv.as_flattened(),
            condition * minv_scale,
            tol,
        );
        let slope = reference.friction_slope(qd);
        assert_close(
            "friction slope",
            &model.friction_slope(qd),
            &slope,
            f_scale,
            tol,
        );
        // ∂τ/∂q carries M's derivatives times q̈ and C's times q̇.
        let d_scale = (g_scale + c_scale) * (norm(&qdd) + 1.0);
        let d = reference.inverse_dynamics_derivatives(q, qd, &qdd);
        let got = model.inverse_dynamics_derivatives(q, qd, &qdd);
        assert_close(
            "∂τ/∂q",
            got.dtau_dq.as_flattened(),
            d.dtau_dq.as_flattened(),
            d_scale,
            tol,
        );
        assert_close(
            "∂τ/∂q̇",
            got.dtau_dqd.as_flattened(),
            d.dtau_dqd.as_flattened(),
            d_scale,
            tol,
        );
        let drive: [f64; N] = std::array::from_fn(|i| tau[i] + friction[i]);
        // −M⁻¹ times those (and friction's slope).
        let fd_scale = condition * minv_scale * (d_scale + norm(&slope));
        let d = reference.forward_dynamics_derivatives(q, qd, &drive);
        let got = model.forward_dynamics_derivatives(q, qd, &drive);
        assert_close(
            "∂q̈/∂q",
            got.dqdd_dq.as_flattened(),
            d.dqdd_dq.as_flattened(),
            fd_scale,
            tol,
        );
        assert_close(
            "∂q̈/∂q̇",
            got.dqdd_dqd.as_flattened(),
            d.dqdd_dqd.as_flattened(),
            fd_scale,
            tol,
        );
        assert_close(
            "∂q̈/∂τ",
            got.minv.as_flattened(),
            d.minv.as_flattened(),
            condition * minv_scale,
            tol,
        );
        assert_close(
            "q̈",
            &model.forward_dynamics(q, qd, &drive),
            &reference.forward_dynamics(q, qd, &drive),
            condition * (norm(&qdd) + 1.0),
            tol,
        );
        let armature = reference.armature();
        assert_close("armature", &model.armature(), &armature, 1.0, tol);
    }
}

/// Ṁ = C + Cᵀ, Ṁ by central differences along q̇ (paper eq. 4).
pub fn assert_skew_property<const N: usize>(
    model: &impl DynamicsModel<N>,
    states: &[([f64; N], [f64; N])],
) {
    let h = 1e-6;
    for (q, qd) in states {
        let plus: [f64; N] = std::array::from_fn(|i| q[i] + h * qd[i]);
        let minus: [f64; N] = std::array::from_fn(|i| q[i] - h * qd[i]);
        let (mp, mm) = (model.mass_matrix(&plus), model.mass_matrix(&minus));
        let c = model.coriolis_matrix(q, qd);
        let scale = norm(model.mass_matrix(q).as_flattened()) * norm(qd).max(1.0);
        for i in 0..N {
            for j in 0..N {
                let m_dot = (mp[i][j] - mm[i][j]) / (2.0 * h);
                assert_relative_eq!(m_dot, c[i][j] + c[j][i], epsilon = 1e-7 * scale);
            }
        }
    }
}
