//! The random search of the bounds (arms of more than 3 joints, where a grid of 49 points per
//! joint would have 49⁵ or more points): seeded uniform samples of the joint space, then a
//! compass search from the best ones; the sampled extrema are widened by [`SAMPLED_MARGIN`].

use super::point::{Objective, values_at};
use super::{BoundsError, Leaders, ObserverBounds, refined_bounds};
use dynamics::DynamicsModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Default random configurations of [`sampled_bounds`].
pub const DEFAULT_SAMPLES: usize = 4000;
/// The most samples a scenario may ask for (`observer.bound_samples`).
pub const MAX_SAMPLES: usize = 10_000_000;
/// The fraction the sampled extrema are widened by: λ₁ lowered, λ₂ and c̄₀ raised.
pub const SAMPLED_MARGIN: f64 = 0.05;
/// The seed of the samples: the same bounds on every run.
pub const SAMPLE_SEED: u64 = 0;

/// λ₁, λ₂, c̄₀ and max c₀/λ_min of `model` over the box `ranges` (\[lo, hi\] per joint, lo = hi
/// fixes a joint) from `samples` uniform random configurations drawn with `seed`, each
/// extremum refined from its best samples by a compass search whose first step is the spacing
/// of a grid of as many points, without margin.
pub fn sampled_bounds<D: DynamicsModel<N>, const N: usize>(
    model: &D,
    ranges: &[[f64; 2]; N],
    samples: usize,
    seed: u64,
) -> Result<ObserverBounds<N>, BoundsError> {
    if N == 0 {
        return Err(BoundsError::NoJoints);
    }
    for (i, &[lo, hi]) in ranges.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(BoundsError::Space {
                joint: i + 1,
                problem: format!("range [{lo}, {hi}] is not a finite interval"),
            });
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut leaders = [Leaders::EMPTY; 4];
    for _ in 0..samples.max(1) {
        let q: [f64; N] = std::array::from_fn(|i| {
            let [lo, hi] = ranges[i];
            if lo < hi { rng.random_range(lo..=hi) } else { lo }
        });
        let values = values_at(model, &q, true)?;
        for (objective, leaders) in Objective::ALL.iter().zip(&mut leaders) {
            leaders.offer(objective.of(&values), q);
        }
    }
    let free = ranges.iter().filter(|[lo, hi]| lo < hi).count().max(1);
    let per_joint = (samples.max(1) as f64).powf(1.0 / free as f64);
    let step = ranges.map(|[lo, hi]| (hi - lo) / per_joint);
    refined_bounds(model, ranges, step, &leaders)
}
