//! The analysis: draw the design, run every sample in parallel, stop early once the percentiles
//! are as precise as asked, compute the sensitivity indices, and summarise.
//!
//! Reproducibility: the design depends only on the seed; samples are evaluated in parallel but
//! collected in index order, and every sum runs over that order, so the same seed gives the same
//! bits whatever the thread count. The runs are numbered by a [`Plan`]; their outcomes may also
//! come from shards that ran ranges of them ([`Source::Recorded`]), which gives the same bits.

use super::plan::{Plan, Settings};
use super::runner::{in_sample, Outputs, Runner, DELTA_V_BULLET, DELTA_V_TARGET, OUTPUTS};
use super::sensitivity::{self, Indices};
use super::stats::Sorted;
use super::uncertainty_table::{Correlation, Input};
use fender_core::Case;
use fender_core::{Error, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Map, Value};
use std::ops::Range;

/// The percentiles always reported.
pub const STANDARD_PERCENTILES: [f64; 3] = [5.0, 50.0, 95.0];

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

/// One run's outputs, or why it failed, in words (the error's one-line message).
pub type Outcome = std::result::Result<Outputs, String>;

/// Where the outputs of an analysis's runs come from.
#[derive(Debug, Clone, Copy)]
pub enum Source<'a> {
    /// Run each sample now, in parallel.
    Run,
    /// The outcome of every run of the [`Plan`], in its numbering, computed before (by shards
    /// that each ran a range of the runs with [`run_planned`]).
    Recorded(&'a [Outcome]),
}

/// Runs each of `values` in parallel, in order, ticking `bar` once per run.
fn evaluate(runner: &Runner, values: &[Vec<f64>], bar: &ProgressBar) -> Vec<Result<Outputs>> {
    values
        .par_iter()
        .map(|v| {
            let r = runner.run(v);
            bar.inc(1);
            r
        })
        .collect()
}

/// Runs the runs `runs` of `plan` (a shard's share), in parallel, with a progress bar on stderr
/// when `progress`; the outcomes are in run order.
pub fn run_planned(
    runner: &Runner,
    plan: &Plan,
    runs: Range<usize>,
    progress: bool,
) -> Vec<Outcome> {
    let values: Vec<Vec<f64>> = plan.points(runs).iter().map(|p| runner.values(p)).collect();
    let bar = progress_bar(progress, values.len());
    let outcomes = evaluate(runner, &values, &bar)
        .into_iter()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect();
    bar.finish_and_clear();
    outcomes
}

fn progress_bar(shown: bool, runs: usize) -> ProgressBar {
    let bar = match shown {
        true => ProgressBar::with_draw_target(Some(runs as u64), ProgressDrawTarget::stderr()),
        false => ProgressBar::hidden(),
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("a valid template"),
    );
    bar
}

/// The runs of `points`, which are the plan's runs from number `first_run` on, and their
/// outputs. A failure names the sample by `first_index` (its number in its own design).
fn run_all(
    runner: &Runner,
    source: Source,
    points: &[Vec<f64>],
    (first_run, first_index): (usize, usize),
    bar: &ProgressBar,
) -> Result<(Vec<Vec<f64>>, Vec<Outputs>)> {
    let values: Vec<Vec<f64>> = points.iter().map(|p| runner.values(p)).collect();
    let results: Vec<Result<Outputs>> = match source {
        Source::Run => evaluate(runner, &values, bar),
        Source::Recorded(outcomes) => outcomes[first_run..first_run + values.len()]
            .iter()
            .map(|o| o.clone().map_err(Error::Solver))
            .collect(),
    };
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
    analyse_from(case, runner, settings, Source::Run)
}

/// Runs the analysis as [`analyse`] does, with the runs' outputs from `source`: computed now,
/// or recorded by shards. Both give the same bits: the loop, its early stop and every sum are
/// the same, and so is the error of a failed sample.
///
/// # Errors
///
/// As [`analyse`]; a solver error when `source` does not hold one outcome per run of the plan.
pub fn analyse_from(
    case: &Case,
    runner: &Runner,
    settings: &Settings,
    source: Source,
) -> Result<Analysis> {
    let plan = Plan::new(case, runner, settings)?;
    if let Source::Recorded(outcomes) = source {
        if outcomes.len() != plan.runs() {
            return Err(Error::Solver(format!(
                "{} recorded runs for an analysis of {} runs",
                outcomes.len(),
                plan.runs()
            )));
        }
    }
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
    let bar = progress_bar(settings.progress, plan.runs());
    let (mut values, mut outputs) = (Vec::new(), Vec::new());
    let mut precision_reached = settings.precision.is_none();
    while values.len() < settings.samples {
        let start = values.len();
        let points = plan.main_batch(start);
        let (v, o) = run_all(runner, source, &points, (start, start), &bar)?;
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
        base => sensitivity_indices(runner, source, &plan, base, &bar)?,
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
        inputs: runner.inputs().to_vec(),
        correlations: runner.correlations().to_vec(),
        values,
        by_sample: outputs,
        outputs: summaries,
        target_output,
        sensitivity,
        precision_reached,
    })
}

/// First-order and total indices of every output, from the plan's pick-freeze runs.
fn sensitivity_indices(
    runner: &Runner,
    source: Source,
    plan: &Plan,
    base: usize,
    bar: &ProgressBar,
) -> Result<Vec<Indices>> {
    let k = runner.inputs().len();
    let points = plan.sensitivity_points();
    let (_, outputs) = run_all(runner, source, &points, (plan.samples(), 0), bar)?;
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
