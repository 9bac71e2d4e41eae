//! The runs of one analysis, numbered in one sequence, so that any range of them can be computed
//! apart (a shard) and give exactly the values the whole analysis computes for those numbers.
//!
//! Run r < samples is sample r of the main design (every one of `samples`, also when
//! `--precision` stops the analysis earlier); run r ≥ samples is sensitivity run r − samples:
//! the pick-freeze matrices A, B, then A_B^(i) for each input i, `base` rows each. The main
//! design is drawn batch by batch as the analysis draws it (a Latin hypercube or a Monte Carlo
//! stream is seeded per batch), and the sensitivity matrices as one block, so the points of a
//! range are cut from the same draws.

use super::copula::Copula;
use super::design::{Design, Sampler, SOBOL_MAX_DIMENSIONS, SOBOL_MAX_POINTS};
use super::runner::Runner;
use super::sensitivity;
use super::uncertainty_table;
use fender_core::Case;
use fender_core::{Error, InputError, Result};
use std::ops::Range;

/// How to run the analysis.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Largest number of samples (fewer when the precision is reached first).
    pub samples: usize,
    /// The seed of the design.
    pub seed: u64,
    /// The design.
    pub sampler: Sampler,
    /// Percentiles reported besides 5, 50 and 95.
    pub extra_percentiles: Vec<f64>,
    /// Stop once every reported percentile of the target output has a 95 % interval no wider
    /// than ± this (in the output's unit).
    pub precision: Option<f64>,
    /// Rows of each sensitivity matrix (0: no sensitivity analysis).
    pub sensitivity_base: usize,
    /// Samples per batch (the precision is checked after each).
    pub batch: usize,
    /// Draw a progress bar on stderr.
    pub progress: bool,
}

/// The most samples, and the most sensitivity runs, of one analysis: each sample's inputs and
/// outputs are kept (about 0.3 kB), so 10⁷ of them take about 3 GB.
pub const MAX_RUNS: usize = 10_000_000;

/// The numbered runs of one analysis (see the module doc).
#[derive(Debug, Clone)]
pub struct Plan {
    copula: Copula,
    main: Design,
    sensitivity: Design,
    samples: usize,
    batch: usize,
    base: usize,
    inputs: usize,
}

impl Plan {
    /// The runs that `settings` ask of `runner`'s inputs on `case`.
    ///
    /// # Errors
    ///
    /// An input error naming the case when the settings are out of range or the correlations
    /// contradict each other.
    pub fn new(case: &Case, runner: &Runner, settings: &Settings) -> Result<Plan> {
        let k = runner.inputs().len();
        let copula = Copula::new(runner.inputs(), runner.correlations()).map_err(|p| {
            uncertainty_table::key_error(
                case,
                "correlations",
                p,
                "lower the |rho| of the pairs that contradict each other",
            )
        })?;
        check_settings(case, settings, k)?;
        let design = |dimensions, stream| Design {
            sampler: settings.sampler,
            seed: settings.seed,
            dimensions,
            stream,
        };
        Ok(Plan {
            copula,
            main: design(k, 0),
            sensitivity: design(2 * k, 1),
            samples: settings.samples,
            batch: settings.batch,
            base: settings.sensitivity_base,
            inputs: k,
        })
    }

    /// The number of runs: every sample and every sensitivity run.
    pub fn runs(&self) -> usize {
        self.samples + self.sensitivity_runs()
    }

    /// The number of main samples (the runs before the sensitivity runs).
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The number of sensitivity runs: base · (inputs + 2).
    pub fn sensitivity_runs(&self) -> usize {
        self.base * (self.inputs + 2)
    }

    /// The uniform points (correlated by the copula) of the main batch that begins at sample
    /// `start`; it holds the batch size, or the samples left.
    pub(crate) fn main_batch(&self, start: usize) -> Vec<Vec<f64>> {
        let count = self.batch.min(self.samples - start);
        let mut points = self.main.points(start, count);
        points.iter_mut().for_each(|p| self.copula.apply(p));
        points
    }

    /// The uniform points (correlated) of every sensitivity run, in run order.
    pub(crate) fn sensitivity_points(&self) -> Vec<Vec<f64>> {
        let k = self.inputs;
        let rows = self.sensitivity.points(0, self.base);
        let a: Vec<Vec<f64>> = rows.iter().map(|r| r[..k].to_vec()).collect();
        let b: Vec<Vec<f64>> = rows.iter().map(|r| r[k..].to_vec()).collect();
        let mut points: Vec<Vec<f64>> = a.iter().chain(&b).cloned().collect();
        for i in 0..k {
            points.extend(a.iter().zip(&b).map(|(x, y)| sensitivity::picked(x, y, i)));
        }
        points.iter_mut().for_each(|p| self.copula.apply(p));
        points
    }

    /// The uniform points (correlated) of the runs `range`, cut from the same draws as the
    /// whole analysis makes: equal, bit for bit, to those runs' points there.
    pub fn points(&self, range: Range<usize>) -> Vec<Vec<f64>> {
        let mut points = Vec::with_capacity(range.len());
        for start in (0..self.samples).step_by(self.batch) {
            let end = (start + self.batch).min(self.samples);
            if start < range.end && range.start < end {
                let batch = self.main_batch(start);
                let (from, to) = (range.start.max(start), range.end.min(end));
                points.extend_from_slice(&batch[from - start..to - start]);
            }
        }
        if range.end > self.samples && self.base > 0 {
            let all = self.sensitivity_points();
            let from = range.start.max(self.samples) - self.samples;
            points.extend_from_slice(&all[from..range.end - self.samples]);
        }
        points
    }
}

fn check_settings(case: &Case, settings: &Settings, k: usize) -> Result<()> {
    let bad =
        |problem: String, fix: &str| -> Error { InputError::new(&case.path, problem, fix).into() };
    if settings.samples < 2 {
        return Err(bad(
            format!("--samples must be ≥ 2, got {}", settings.samples),
            "ask for more samples",
        ));
    }
    let sensitivity_runs = settings.sensitivity_base.saturating_mul(k + 2);
    if settings.samples > MAX_RUNS || sensitivity_runs > MAX_RUNS {
        return Err(bad(
            format!(
                "{} samples and {sensitivity_runs} sensitivity runs asked; at most {MAX_RUNS} of \
                 each are run (every sample's inputs and outputs are kept in memory, about 0.3 kB \
                 each)",
                settings.samples
            ),
            "lower --samples / --sensitivity-samples, or ask for --precision",
        ));
    }
    if settings.batch == 0 {
        return Err(bad(
            "the batch size must be ≥ 1".into(),
            "give a positive batch size",
        ));
    }
    if let Some(p) = settings
        .extra_percentiles
        .iter()
        .find(|p| !(**p > 0.0 && **p < 100.0))
    {
        return Err(bad(
            format!("--percentile {p} is outside (0, 100)"),
            "give a percentile such as 2.5 or 99",
        ));
    }
    if let Some(p) = settings.precision {
        if !(p > 0.0 && p.is_finite()) {
            return Err(bad(
                format!("--precision must be > 0, got {p}"),
                "give the half-width wanted, e.g. 0.01 (m/s)",
            ));
        }
    }
    if settings.sampler == Sampler::Sobol {
        if settings.samples > SOBOL_MAX_POINTS || settings.sensitivity_base > SOBOL_MAX_POINTS {
            return Err(bad(
                format!("the Sobol sequence holds at most {SOBOL_MAX_POINTS} points"),
                "lower --samples / --sensitivity-samples, or use --sampler lhs or mc",
            ));
        }
        let dims = if settings.sensitivity_base > 0 {
            2 * k
        } else {
            k
        };
        if dims > SOBOL_MAX_DIMENSIONS {
            return Err(bad(
                format!("{k} inputs need {dims} Sobol dimensions; the sequence holds {SOBOL_MAX_DIMENSIONS}"),
                "use fewer inputs, or --sampler lhs or mc",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_split_into_ranges_gives_the_points_of_the_whole() {
        for sampler in [Sampler::Sobol, Sampler::Lhs, Sampler::Mc] {
            let design = |dimensions, stream| Design {
                sampler,
                seed: 5,
                dimensions,
                stream,
            };
            // 23 samples in batches of 7 (the last one short), 3 sensitivity rows, 2 inputs.
            let plan = Plan {
                copula: Copula::new(&[], &[]).expect("no correlations"),
                main: design(2, 0),
                sensitivity: design(4, 1),
                samples: 23,
                batch: 7,
                base: 3,
                inputs: 2,
            };
            let mut whole: Vec<Vec<f64>> = (0..23)
                .step_by(7)
                .flat_map(|s| plan.main_batch(s))
                .collect();
            whole.extend(plan.sensitivity_points());
            assert_eq!(whole.len(), plan.runs());
            assert_eq!(plan.points(0..plan.runs()), whole);
            for n in [2, 5, 13] {
                let cuts: Vec<usize> = (0..=n).map(|k| k * plan.runs() / n).collect();
                let joined: Vec<Vec<f64>> = cuts
                    .windows(2)
                    .flat_map(|w| plan.points(w[0]..w[1]))
                    .collect();
                assert_eq!(joined, whole, "{sampler:?} in {n} ranges");
            }
        }
    }
}
