//! Sampling designs: points in the unit hypercube, reproducible from a seed and independent of
//! how many threads evaluate them.
//!
//! - **Sobol** (default): the Owen-scrambled Sobol sequence of `sobol_burley` (Burley's
//!   hash-based scrambling), seeded; at most 2^16 points and 256 dimensions per stream.
//! - **Latin hypercube**: each batch is its own Latin hypercube (one point per stratum and
//!   dimension, random position within it), so that sampling can stop after any batch.
//! - **Monte Carlo**: independent uniform numbers from ChaCha8, seeded per batch.

use super::uncertainty_table::U_MIN;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Which design draws the points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Sampler {
    /// Owen-scrambled Sobol sequence.
    Sobol,
    /// Latin hypercube, batch by batch.
    Lhs,
    /// Plain Monte Carlo.
    Mc,
}

/// The largest number of points a Sobol stream holds.
pub const SOBOL_MAX_POINTS: usize = 1 << 16;
/// The largest number of dimensions a Sobol stream holds.
pub const SOBOL_MAX_DIMENSIONS: usize = 256;

/// A seeded design of `dimensions` dimensions. Streams with different numbers are independent
/// designs from the same seed (the main sample and the sensitivity matrices).
#[derive(Debug, Clone, Copy)]
pub struct Design {
    /// The sampler.
    pub sampler: Sampler,
    /// The user's seed.
    pub seed: u64,
    /// Number of dimensions.
    pub dimensions: usize,
    /// Stream number.
    pub stream: u64,
}

/// SplitMix64 finaliser: decorrelates seeds built from small integers.
fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

impl Design {
    fn rng(&self, start: usize, dimension: usize) -> ChaCha8Rng {
        let key = mix(mix(mix(self.seed) ^ self.stream) ^ start as u64) ^ dimension as u64;
        ChaCha8Rng::seed_from_u64(mix(key))
    }

    /// Points `start .. start + count` of the design, each with `dimensions` numbers in
    /// [U_MIN, 1 − U_MIN]. Callers keep Sobol within [`SOBOL_MAX_POINTS`] and
    /// [`SOBOL_MAX_DIMENSIONS`].
    pub fn points(&self, start: usize, count: usize) -> Vec<Vec<f64>> {
        let d = self.dimensions;
        let mut points = vec![vec![0.0; d]; count];
        match self.sampler {
            Sampler::Sobol => {
                let seed = mix(self.seed ^ mix(self.stream)) as u32;
                for (k, point) in points.iter_mut().enumerate() {
                    for (j, u) in point.iter_mut().enumerate() {
                        let x = sobol_burley::sample((start + k) as u32, j as u32, seed) as f64;
                        // The sequence is on a 2^-24 grid from 0: take the cell centre.
                        *u = x + 0.5 / (1u32 << 24) as f64;
                    }
                }
            }
            Sampler::Lhs => {
                for j in 0..d {
                    let mut rng = self.rng(start, j);
                    let mut strata: Vec<usize> = (0..count).collect();
                    for i in (1..count).rev() {
                        strata.swap(i, rng.random_range(0..=i));
                    }
                    for (point, stratum) in points.iter_mut().zip(strata) {
                        point[j] = (stratum as f64 + rng.random::<f64>()) / count as f64;
                    }
                }
            }
            Sampler::Mc => {
                let mut rng = self.rng(start, 0);
                for point in points.iter_mut() {
                    for u in point.iter_mut() {
                        *u = rng.random::<f64>();
                    }
                }
            }
        }
        for u in points.iter_mut().flatten() {
            *u = u.clamp(U_MIN, 1.0 - U_MIN);
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn designs_are_reproducible_and_stratified() {
        for sampler in [Sampler::Sobol, Sampler::Lhs, Sampler::Mc] {
            let design = Design {
                sampler,
                seed: 7,
                dimensions: 3,
                stream: 0,
            };
            let a = design.points(0, 64);
            assert_eq!(a, design.points(0, 64));
            let other = Design { seed: 8, ..design };
            assert_ne!(a, other.points(0, 64));
            if sampler != Sampler::Mc {
                // Each of 8 equal strata of every dimension holds exactly 8 of 64 points.
                for j in 0..3 {
                    let mut counts = [0; 8];
                    for p in &a {
                        counts[(p[j] * 8.0) as usize] += 1;
                    }
                    assert_eq!(counts, [8; 8], "{sampler:?} dimension {j}");
                }
            }
        }
    }
}
