//! Reference values computed by Pinocchio 4.1 (`tests/robots/make_reference.py`), kept as
//! JSON fixtures in `tests/robots/reference/`: any model against them.

use dynamics::DynamicsModel;
use serde_json::Value;

/// The agreement asked of every model: the measure of the reference files,
/// max |x − y| / max |y| per quantity.
pub const TOL: f64 = 1e-12;

fn numbers(value: &Value) -> Vec<f64> {
    match value {
        Value::Number(x) => vec![x.as_f64().expect("a number")],
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => panic!("not numbers: {other}"),
    }
}

fn vector<const N: usize>(value: &Value) -> [f64; N] {
    numbers(value).try_into().expect("N numbers")
}

/// max |x − y| / max |y|; NaN if any `x` is NaN (`f64::max` would drop it, and a NaN
/// output would pass every `error <= TOL`).
pub fn relative_error(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0_f64, |m, y| m.max(y.abs()));
    let worst = got.iter().zip(want).fold(0.0_f64, |m, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() || d > m { d } else { m }
    });
    worst / scale
}

/// The reference file `tests/robots/reference/{file}`.
pub fn reference(file: &str) -> Value {
    let path = format!(
        "{}/tests/robots/reference/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("JSON")
}

/// The joint names of a reference file, in order.
pub fn joints(reference: &Value) -> Vec<String> {
    reference["joints"]
        .as_array()
        .expect("joint names")
        .iter()
        .map(|j| j.as_str().expect("a name").to_owned())
        .collect()
}

/// The quantities of [`assert_matches`], in its order: the name in messages and the key of
/// the reference files.
pub const QUANTITIES: [(&str, &str); 9] = [
    ("M", "M"),
    ("C", "C"),
    ("g", "g"),
    ("T", "T"),
    ("U", "U"),
    ("p", "p"),
    ("β", "beta"),
    ("nle", "nle"),
    ("τ", "tau"),
];

/// One state of a reference file.
pub struct State<'a, const N: usize> {
    /// q.
    pub q: [f64; N],
    /// q̇.
    pub qd: [f64; N],
    /// q̈.
    pub qdd: [f64; N],
    /// The state as the file has it, with its quantities ([`entries`] reads them).
    pub values: &'a Value,
}

/// The states of `reference`.
pub fn states<const N: usize>(reference: &Value) -> Vec<State<'_, N>> {
    reference["states"]
        .as_array()
        .expect("states")
        .iter()
        .map(|state| State {
            q: vector::<N>(&state["q"]),
            qd: vector::<N>(&state["qd"]),
            qdd: vector::<N>(&state["qdd"]),
            values: state,
        })
        .collect()
}

/// The numbers of `reference[key]`, flattened.
pub fn entries(reference: &Value, key: &str) -> Vec<f64> {
    numbers(&reference[key])
}

/// The relative errors ([`relative_error`]) of `model` against each state of `reference`,
/// per state in the order of [`QUANTITIES`].
pub fn errors<const N: usize>(model: &impl DynamicsModel<N>, reference: &Value) -> Vec<[f64; 9]> {
    states::<N>(reference)
        .into_iter()
        .map(|State { q, qd, qdd, values }| {
            let got: [Vec<f64>; 9] = [
                model.mass_matrix(&q).as_flattened().to_vec(),
                model.coriolis_matrix(&q, &qd).as_flattened().to_vec(),
                model.gravity(&q).to_vec(),
                vec![model.kinetic_energy(&q, &qd)],
                vec![model.potential_energy(&q)],
                model.momentum(&q, &qd).to_vec(),
                model.beta(&q, &qd).to_vec(),
                model.nle(&q, &qd).to_vec(),
                model.inverse_dynamics(&q, &qd, &qdd).to_vec(),
            ];
            std::array::from_fn(|i| relative_error(&got[i], &numbers(&values[QUANTITIES[i].1])))
        })
        .collect()
}

/// `model` (called `name` in messages) against every state of `reference`: M, C entry by
/// entry (Pinocchio's `computeCoriolisMatrix` is the Christoffel factorization), g, T, U, p,
/// β, C q̇ + g and τ, each within [`TOL`].
pub fn assert_matches<const N: usize>(
    name: &str,
    model: &impl DynamicsModel<N>,
    reference: &Value,
) {
    let errors = errors(model, reference);
    assert!(errors.len() >= 5, "{name}: at least five reference states");
    for (k, state) in errors.iter().enumerate() {
        for ((what, _), error) in QUANTITIES.iter().zip(state) {
            assert!(
                *error <= TOL,
                "{name}, state {k}: {what} relative error {error:e} against Pinocchio"
            );
        }
    }
}
