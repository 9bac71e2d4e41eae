//! The analysis: draw the design, run every sample in parallel, stop early once the percentiles
//! are as precise as asked, compute the sensitivity indices, and summarise.
//!
//! Reproducibility: the design depends only on the seed; samples are evaluated in parallel but
//! collected in index order, and every sum runs over that order, so the same seed gives the same
//! bits whatever the thread count.

use super::copula::Copula;
use super::design::{Design, Sampler, SOBOL_MAX_DIMENSIONS, SOBOL_MAX_POINTS};
use super::runner::{in_sample, Outputs, Runner, DELTA_V_BULLET, DELTA_V_TARGET, OUTPUTS};
use super::sensitivity::{self, Indices};
use super::stats::Sorted;
use super::uncertainty_table::{self, Correlation, Input};
use fender_core::Case;
use fender_core::{Error, InputError, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Map, Value};

/// The percentiles always reported.
pub const STANDARD_PERCENTILES: [f64; 3] = [5.0, 50.0, 95.0];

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

/// One output's sampled values and summary.
#[derive(Debug, Clone)]
pub struct OutputSummary {
    /// Interchange name.
    pub name: &'static str,
    /// The sorted values, mean and sd.
    pub sorted: Sorted,
    /// (percent, value, 95 % interval), in increasing percent.
    pub percentiles: Vec<(f64, f64, [f64; 2])>,
}

/// The result of an analysis.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Case name.
    pub case: String,
    /// `"1d"` or `"3d"`.
    pub model: &'static str,
    /// True in reconstruct mode (`--max-deformation`).
    pub reconstruct: bool,
    /// Settings used.
    pub settings: Settings,
    /// The inputs.
    pub inputs: Vec<Input>,
    /// Declared correlations.
    pub correlations: Vec<Correlation>,
    /// Each sample's input values, in sample order.
    pub values: Vec<Vec<f64>>,
    /// Each sample's outputs, in sample order.
    pub by_sample: Vec<Outputs>,
    /// Each output's summary, in the order of [`OUTPUTS`].
    pub outputs: Vec<OutputSummary>,
    /// Index into `outputs` of the output that the precision and the tornado chart are about.
    pub target_output: usize,
    /// Sensitivity indices of each output (empty when not computed).
    pub sensitivity: Vec<Indices>,
    /// Whether the requested precision was reached.
    pub precision_reached: bool,
}

/// The JSON name of a percentile: `p05`, `p50`, `p97.5`.
pub fn percentile_key(percent: f64) -> String {
    match percent.fract() == 0.0 {
        true => format!("p{:02}", percent as u32),
        false => format!("p{percent}"),
    }
}

fn run_all(
    runner: &Runner,
    points: &[Vec<f64>],
    first_index: usize,
    bar: &ProgressBar,
) -> Result<(Vec<Vec<f64>>, Vec<Outputs>)> {
    let values: Vec<Vec<f64>> = points.iter().map(|p| runner.values(p)).collect();
    let results: Vec<Result<Outputs>> = values
        .par_iter()
        .map(|v| {
            let r = runner.run(v);
            bar.inc(1);
            r
        })
        .collect();
    // A failed sample (an error, or an answer that breaks the physics bounds) is counted, never
    // dropped: percentiles of the samples that ran would be conditional on the model's failures.
    let failed = results.iter().filter(|r| r.is_err()).count();
    let mut outputs = Vec::with_capacity(results.len());
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(o) => outputs.push(o),
            Err(e) => {
                let first = in_sample(e, first_index + i, runner.inputs(), &values[i]);
                return Err(Error::Solver(format!(
                    "{failed} of the {} samples from sample {first_index} on failed, the first: \
                     {first}",
                    values.len()
                )));
            }
        }
    }
    Ok((values, outputs))
}

fn column(outputs: &[Outputs], k: usize) -> Vec<f64> {
    outputs.iter().map(|o| o[k]).collect()
}

/// Runs the analysis of `runner`'s inputs on `case`.
///
/// An impact speed known to ±5 % (one standard deviation), sampled 256 times through the
/// paper's model; the target's ΔV follows it, in order:
///
/// ```
/// use fender_core::{shipped_path, Case, Inputs, ShippedFiles};
/// use fender_uncertainty::{analyse, ModelRun, Runner, Sampler, Settings};
///
/// const FILES: ShippedFiles = ShippedFiles(&[
///     (
///         "case.toml",
///         "[bullet]\nmass_kg = 1500\nimpact_speed_mps = 2.0\n\
///          [target]\nmass_kg = 1200\n\
///          [bumper_system]\ncurve = \"curve.csv\"\nrestitution = 0.5\n\
///          [uncertainty]\n\"bullet.impact_speed_mps\" = { dist = \"normal\", rel_sd = 0.05 }\n",
///     ),
///     ("curve.csv", "deformation_m,force_n\n0,0\n0.05,40000\n0.15,90000\n"),
/// ]);
/// let inputs = Inputs::with_shipped(FILES);
/// let case = Case::load(&inputs, &shipped_path("case.toml"))?;
/// let runner = Runner::for_case(&inputs, &case, None, None, ModelRun::OneD)?;
/// let settings = Settings {
///     samples: 256,
///     seed: 1,
///     sampler: Sampler::Sobol,
///     extra_percentiles: vec![],
///     precision: None,
///     sensitivity_base: 0,
///     batch: 256,
///     progress: false,
/// };
/// let a = analyse(&case, &runner, &settings)?;
/// assert_eq!(a.samples(), 256);
/// let dv = &a.outputs[a.target_output];
/// assert_eq!(dv.name, "delta_v_target_mps");
/// let [p05, p50, p95] = [0, 1, 2].map(|k| dv.percentiles[k].1);
/// assert!(p05 < p50 && p50 < p95);
/// # Ok::<(), fender_core::Error>(())
/// ```
///
/// # Errors
///
/// An input error naming the case when the settings are out of range or the correlations
/// contradict each other; a solver error naming the sample and its drawn values when a sample
/// cannot be run.
pub fn analyse(case: &Case, runner: &Runner, settings: &Settings) -> Result<Analysis> {
    let inputs = runner.inputs();
    let correlations = runner.correlations();
    let k = inputs.len();
    let copula = Copula::new(inputs, correlations).map_err(|p| {
        uncertainty_table::key_error(
            case,
            "correlations",
            p,
            "lower the |rho| of the pairs that contradict each other",
        )
    })?;
    check_settings(case, settings, k)?;
    let mut percentiles: Vec<f64> = STANDARD_PERCENTILES
        .iter()
        .chain(&settings.extra_percentiles)
        .copied()
        .collect();
    percentiles.sort_by(f64::total_cmp);
    percentiles.dedup();
    let target_output = match case.target_mass() {
        Some(_) => DELTA_V_TARGET,
        None => DELTA_V_BULLET,
    };
    let sensitivity_runs = settings.sensitivity_base * (k + 2);
    let bar = match settings.progress {
        true => ProgressBar::with_draw_target(
            Some((settings.samples + sensitivity_runs) as u64),
            ProgressDrawTarget::stderr(),
        ),
        false => ProgressBar::hidden(),
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("a valid template"),
    );
    let main = Design {
        sampler: settings.sampler,
        seed: settings.seed,
        dimensions: k,
        stream: 0,
    };
    let (mut values, mut outputs) = (Vec::new(), Vec::new());
    let mut precision_reached = settings.precision.is_none();
    while values.len() < settings.samples {
        let start = values.len();
        let count = settings.batch.min(settings.samples - start);
        let mut points = main.points(start, count);
        points.iter_mut().for_each(|p| copula.apply(p));
        let (v, o) = run_all(runner, &points, start, &bar)?;
        values.extend(v);
        outputs.extend(o);
        if let Some(precision) = settings.precision {
            let sorted = Sorted::new(column(&outputs, target_output));
            precision_reached = percentiles
                .iter()
                .all(|p| sorted.percentile_half_width(*p) <= precision);
            if precision_reached {
                break;
            }
        }
    }
    let sensitivity = match settings.sensitivity_base {
        0 => Vec::new(),
        base => sensitivity_indices(runner, &copula, settings, base, &bar)?,
    };
    bar.finish_and_clear();
    let summaries = OUTPUTS
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let sorted = Sorted::new(column(&outputs, j));
            let percentiles = percentiles
                .iter()
                .map(|p| (*p, sorted.percentile(*p), sorted.percentile_interval(*p)))
                .collect();
            OutputSummary {
                name,
                sorted,
                percentiles,
            }
        })
        .collect();
    Ok(Analysis {
        case: case.name.clone(),
        model: runner.model_name(),
        reconstruct: runner.reconstructs(),
        settings: settings.clone(),
        inputs: inputs.to_vec(),
        correlations: correlations.to_vec(),
        values,
        by_sample: outputs,
        outputs: summaries,
        target_output,
        sensitivity,
        precision_reached,
    })
}

/// The most samples, and the most sensitivity runs, of one analysis: each sample's inputs and
/// outputs are kept (about 0.3 kB), so 10⁷ of them take about 3 GB.
pub const MAX_RUNS: usize = 10_000_000;

/// Checks `settings` for `case`'s analysis of `k` inputs before anything runs: at least two
/// samples, at most [`MAX_RUNS`] samples and sensitivity runs, a batch of at least one, the
/// percentiles within (0, 100) and a positive precision; [`analyse`] checks them too.
///
/// # Errors
///
/// An input error naming the case and the setting.
pub fn check_settings(case: &Case, settings: &Settings, k: usize) -> Result<()> {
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

/// First-order and total indices of every output, from the pick-freeze design on stream 1.
fn sensitivity_indices(
    runner: &Runner,
    copula: &Copula,
    settings: &Settings,
    base: usize,
    bar: &ProgressBar,
) -> Result<Vec<Indices>> {
    let k = runner.inputs().len();
    let design = Design {
        sampler: settings.sampler,
        seed: settings.seed,
        dimensions: 2 * k,
        stream: 1,
    };
    let rows = design.points(0, base);
    let a: Vec<Vec<f64>> = rows.iter().map(|r| r[..k].to_vec()).collect();
    let b: Vec<Vec<f64>> = rows.iter().map(|r| r[k..].to_vec()).collect();
    // All matrices stacked: A, B, then A_B^(i) for each input i.
    let mut points: Vec<Vec<f64>> = a.iter().chain(&b).cloned().collect();
    for i in 0..k {
        points.extend(a.iter().zip(&b).map(|(x, y)| sensitivity::picked(x, y, i)));
    }
    points.iter_mut().for_each(|p| copula.apply(p));
    let (_, outputs) = run_all(runner, &points, 0, bar)?;
    Ok((0..OUTPUTS.len())
        .map(|j| {
            let f = column(&outputs, j);
            let f_ab: Vec<Vec<f64>> = (0..k)
                .map(|i| f[(2 + i) * base..(3 + i) * base].to_vec())
                .collect();
            sensitivity::indices(&f[..base], &f[base..2 * base], &f_ab)
        })
        .collect())
}

impl Analysis {
    /// The samples actually run.
    pub fn samples(&self) -> usize {
        self.values.len()
    }

    /// The largest 95 % half-width of the target output's reported percentiles.
    pub fn achieved_precision(&self) -> f64 {
        let target = &self.outputs[self.target_output];
        target
            .percentiles
            .iter()
            .map(|(_, _, [lo, hi])| 0.5 * (hi - lo))
            .fold(0.0, f64::max)
    }

    /// The index of the first sample whose target output lies nearest `value`.
    pub fn sample_nearest(&self, value: f64) -> usize {
        let distance = |i: usize| (self.by_sample[i][self.target_output] - value).abs();
        (0..self.samples())
            .min_by(|&i, &j| distance(i).total_cmp(&distance(j)))
            .expect("an analysis has samples")
    }

    /// The interchange JSON of `fender uncertainty` (docs/formats.md), with extensions.
    pub fn to_json(&self) -> Value {
        let mut outputs = Map::new();
        for o in &self.outputs {
            let mut entry = Map::new();
            entry.insert("mean".into(), o.sorted.mean.into());
            entry.insert("sd".into(), o.sorted.sd.into());
            let mut intervals = Map::new();
            for (p, value, ci) in &o.percentiles {
                entry.insert(percentile_key(*p), (*value).into());
                intervals.insert(percentile_key(*p), json!(ci));
            }
            entry.insert("ci95".into(), Value::Object(intervals));
            outputs.insert(o.name.into(), Value::Object(entry));
        }
        let (mut first, mut total) = (Map::new(), Map::new());
        for (o, indices) in self.outputs.iter().zip(&self.sensitivity) {
            let by_key = |v: &[f64]| -> Value {
                Value::Object(
                    self.inputs
                        .iter()
                        .zip(v)
                        .map(|(i, s)| (i.key.clone(), (*s).into()))
                        .collect(),
                )
            };
            first.insert(o.name.into(), by_key(&indices.first));
            total.insert(o.name.into(), by_key(&indices.total));
        }
        let inputs: Vec<Value> = self
            .inputs
            .iter()
            .enumerate()
            .map(|(j, input)| {
                let drawn = Sorted::new(self.values.iter().map(|v| v[j]).collect());
                json!({
                    "key": input.key,
                    "unit": super::unit::si_unit(&input.key),
                    "distribution": input.distribution,
                    "sampled_mean": drawn.mean,
                    "sampled_sd": drawn.sd,
                })
            })
            .collect();
        let s = &self.settings;
        json!({
            "case": self.case,
            "model": self.model,
            "mode": if self.reconstruct { "reconstruct" } else { "simulate" },
            "samples": self.samples(),
            "max_samples": s.samples,
            "seed": s.seed,
            "sampler": s.sampler,
            "inputs": inputs,
            "correlations": self.correlations,
            "outputs": outputs,
            "percentile_method": "linear between order statistics (Hyndman-Fan type 7); ci95: distribution-free order-statistic 95 % interval (conservative for sobol and lhs)",
            "precision": {
                "output": OUTPUTS[self.target_output],
                "requested": s.precision,
                "achieved": self.achieved_precision(),
                "reached": self.precision_reached,
                "batch": s.batch,
            },
            "sensitivity": first,
            "sensitivity_total": total,
            "sensitivity_method": {
                "index": "sensitivity: first-order Sobol' index (Saltelli 2010 estimator), the input's share of the output variance alone; sensitivity_total: total index (Jansen 1999 estimator)",
                "base_samples": s.sensitivity_base,
                "runs": s.sensitivity_base * (self.inputs.len() + 2),
                "correlated_inputs": "with declared correlations the indices belong to the copula's independent factors in key order: a correlated pair's shared variance is credited to the first key",
            },
        })
    }
}
