//! `fender uncertainty CASE`: sample the case's `[uncertainty]` inputs, run each sample, and
//! report percentiles, their precision and the sensitivity of each output to each input; with
//! `--shard K/N`, run only shard K of the study's runs and write them as a partial result, which
//! `fender merge` turns into the same report.

use super::budget::Estimate;
use super::partial::{self, partial_json, Parts, Runs, Shard};
use super::simulate::{Model, SuspensionArg};
use super::visual_args::write_rrd;
use crate::output::Outputs;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_uncertainty::{analyse, analyse_from, run_planned, Outcome, Plan, Source, OUTPUTS};
use fender_uncertainty::{percentile_key, Analysis, ModelRun, Runner, Sampler, Settings};
use fender_viz::{render_uncertainty_report, RunView};
use fender_world::{Crash3d, OrientationRule};
use serde::{Deserialize, Serialize};
use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `uncertainty`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The case file (TOML) with an `[uncertainty]` table.
    pub case: PathBuf,
    /// Largest number of samples (default 10000 for 1d, 200 for 3d); fewer when --precision is
    /// reached first. A count may be written with an exponent (1e4).
    #[arg(long, allow_hyphen_values = true, value_parser = fender_core::limits::parse_count)]
    pub samples: Option<usize>,
    /// Seed of the sampling design; the same seed gives the same output.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1)]
    pub seed: u64,
    /// `1d`: the paper's model; `3d`: vehicles from URDF in a rapier world.
    #[arg(long, value_enum, default_value_t = Model::OneD)]
    pub model: Model,
    /// Reconstruct mode: each sample finds the impact speed that reaches this maximum
    /// deformation (m); `max_deformation_m` in `[uncertainty]` distributes it.
    #[arg(long, allow_hyphen_values = true, value_parser = fender_core::limits::parse_max_deformation)]
    pub max_deformation: Option<f64>,
    /// Sampling design: Owen-scrambled Sobol, Latin hypercube (per batch) or plain Monte Carlo.
    #[arg(long, value_enum, default_value_t = Sampler::Sobol)]
    pub sampler: Sampler,
    /// Stop early once every reported percentile of the target's ΔV has a 95 % interval of at
    /// most ± this many m/s (the bullet's ΔV for a rigid barrier).
    #[arg(long, allow_hyphen_values = true)]
    pub precision: Option<f64>,
    /// Another percentile to report (repeatable), e.g. --percentile 2.5 --percentile 97.5.
    #[arg(long = "percentile", allow_hyphen_values = true)]
    pub percentiles: Vec<f64>,
    /// Rows of each Sobol' sensitivity matrix; costs rows × (inputs + 2) extra runs; 0 turns the
    /// sensitivity analysis off (default 1024 for 1d, 32 for 3d).
    #[arg(long, allow_hyphen_values = true, value_parser = fender_core::limits::parse_count)]
    pub sensitivity_samples: Option<usize>,
    /// Samples per batch: the precision is checked after each batch.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1024, value_parser = fender_core::limits::parse_count)]
    pub batch: usize,
    /// 3-D only: wheel attachment.
    #[arg(long, value_enum, default_value_t = SuspensionArg::Sprung)]
    pub suspension: SuspensionArg,
    /// Run even when the work is estimated at more than an hour (the estimate is the runs
    /// times the measured time of one run of the case). The memory limit holds even then: at
    /// most 10⁷ samples and 10⁷ sensitivity runs.
    #[arg(long)]
    pub force: bool,
    /// Write the JSON result here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a PNG of every output's distribution and the tornado chart here.
    #[arg(long, value_name = "OUT.png")]
    pub report: Option<PathBuf>,
    /// Write a rerun recording of the samples at the 5th, 50th and 95th percentile of the
    /// target's ΔV here.
    #[arg(long, value_name = "OUT.rrd")]
    pub rrd: Option<PathBuf>,
    /// Run only shard K of N of the study's runs (samples, then sensitivity runs; 1 ≤ K ≤ N)
    /// and write them to --json as a partial result; `fender merge` combines the N parts into
    /// the JSON of the whole run, byte for byte.
    #[arg(long, value_name = "K/N", value_parser = Shard::parse, requires = "json",
          conflicts_with_all = ["report", "rrd"])]
    pub shard: Option<Shard>,
}

/// Runs `uncertainty`: the whole study, or with `--shard` one shard of it; `argv` is the
/// command line (stored in a partial result).
pub fn run(args: Args, argv: &[OsString], inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let study = Study::open(&args, inputs)?;
    outputs.check(
        [&args.json, &args.report, &args.rrd]
            .into_iter()
            .filter_map(Option::as_deref),
    )?;
    if let Some(shard) = args.shard {
        return run_shard(&args, argv, shard, &study, inputs, outputs);
    }
    let k = study.runner.inputs().len();
    let settings = &study.settings;
    let runs = settings
        .samples
        .saturating_add(settings.sensitivity_base.saturating_mul(k + 2));
    study.check_estimate(&args, runs)?;
    let started = Instant::now();
    let analysis = analyse(&study.case, &study.runner, settings)?;
    report(&args, &study, &analysis, Some(started), outputs)
}

/// Merges the N `parts` of the study that the command line `args` (read back from the parts,
/// with the merge's outputs) describes, and reports it as the whole run does.
pub fn merge(args: Args, parts: &Parts, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let mut study = Study::open(&args, inputs)?;
    study.settings.progress = false;
    parts.check_study(&study.identify(&args, inputs)?, inputs)?;
    outputs.check(
        [&args.json, &args.report, &args.rrd]
            .into_iter()
            .filter_map(Option::as_deref),
    )?;
    let outcomes: Vec<Outcome> = parts
        .results::<RunResult>()?
        .into_iter()
        .map(Outcome::from)
        .collect();
    let source = Source::Recorded(&outcomes);
    let analysis = analyse_from(&study.case, &study.runner, &study.settings, source)?;
    report(&args, &study, &analysis, None, outputs)
}

/// One `uncertainty` study: the case, its runner and the settings of the command line.
struct Study<'a> {
    case: Case,
    runner: Runner<'a>,
    settings: Settings,
    /// What the study's runs do not use, said as warnings once it has run.
    unused: Vec<String>,
}

impl<'a> Study<'a> {
    /// Reads the case and its `[uncertainty]` table and prepares the runs `args` ask for.
    fn open(args: &Args, inputs: &'a Inputs) -> Result<Study<'a>> {
        let case = Case::load(inputs, &args.case)?;
        if args.max_deformation.is_none() {
            super::warn_envelope(&case);
        }
        let fallback = super::simulate::recording_restitution(inputs, &case)?;
        let (model, default_samples, default_base) = match args.model {
            Model::OneD => (ModelRun::OneD, 10_000, 1024),
            Model::ThreeD => (
                ModelRun::ThreeD {
                    options: args.suspension.options(2e-4),
                    orientation: OrientationRule::for_case(inputs, &case)?,
                },
                200,
                32,
            ),
        };
        let runner = Runner::for_case(inputs, &case, fallback, args.max_deformation, model)?;
        let settings = Settings {
            samples: args.samples.unwrap_or(default_samples),
            seed: args.seed,
            sampler: args.sampler,
            extra_percentiles: args.percentiles.clone(),
            precision: args.precision,
            sensitivity_base: args.sensitivity_samples.unwrap_or(default_base),
            batch: args.batch,
            progress: std::io::stderr().is_terminal(),
        };
        let three_d = args.model == Model::ThreeD;
        let mut unused = case.unused_inputs(three_d);
        for input in runner.inputs() {
            if let Some(why) = case.unused_key(&input.key, three_d) {
                unused.push(format!(
                    "[uncertainty] {} is sampled, but {why}: its sensitivity indices are 0 by \
                     construction",
                    input.key
                ));
            }
        }
        // The samples' summaries are not printed: the curve's rebound rows left out are said.
        let law = case.law_with(inputs, fallback)?;
        unused.extend(law.rebound_rows_note().map(str::to_string));
        Ok(Study {
            case,
            runner,
            settings,
            unused,
        })
    }

    /// The study's identity for a partial result. A 3-D study reads its vehicles first, as
    /// each of its samples does, so that their files are part of it.
    fn identify(&self, args: &Args, inputs: &Inputs) -> Result<partial::Study> {
        if args.model == Model::ThreeD {
            Crash3d::from_case(inputs, &self.case)?;
        }
        let options = Args {
            case: PathBuf::new(),
            force: false,
            json: None,
            report: None,
            rrd: None,
            shard: None,
            ..args.clone()
        };
        partial::Study::identify("uncertainty", &format!("{options:?}"), inputs, &args.case)
    }

    /// Refuses `runs` runs estimated beyond an hour unless `--force`, and says the estimate
    /// above the progress bar.
    fn check_estimate(&self, args: &Args, runs: usize) -> Result<()> {
        let k = self.runner.inputs().len();
        let estimate = Estimate::measure(runs as u64, || {
            // Only the time of the run matters here; its result is the analysis's to report.
            let _ = self.runner.run(&self.runner.values(&vec![0.5; k]));
        });
        estimate.check(&args.case, "--samples, --sensitivity-samples", args.force)?;
        // The limits --force does not lift (the plan checks them), before the estimate is said.
        Plan::new(&self.case, &self.runner, &self.settings)?;
        if self.settings.progress {
            eprintln!("uncertainty {}: {}", self.case.name, estimate.describe());
        } else {
            estimate.announce_without_bar(&format!("uncertainty {}", self.case.name));
        }
        Ok(())
    }
}

/// One run's result in a partial: the outputs in [`OUTPUTS`] order, or why the run failed.
#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum RunResult {
    /// The run's outputs.
    Ran([f64; OUTPUTS.len()]),
    /// The run's error.
    Failed {
        /// The error's one-line message.
        error: String,
    },
}

impl From<Outcome> for RunResult {
    fn from(outcome: Outcome) -> Self {
        match outcome {
            Ok(outputs) => RunResult::Ran(outputs),
            Err(error) => RunResult::Failed { error },
        }
    }
}

impl From<RunResult> for Outcome {
    fn from(result: RunResult) -> Self {
        match result {
            RunResult::Ran(outputs) => Ok(outputs),
            RunResult::Failed { error } => Err(error),
        }
    }
}

/// Runs shard `shard` of the study's runs and stages its partial result for `--json`.
fn run_shard(
    args: &Args,
    argv: &[OsString],
    shard: Shard,
    study: &Study,
    inputs: &Inputs,
    outputs: &mut Outputs,
) -> Result<()> {
    let identity = study.identify(args, inputs)?;
    let plan = Plan::new(&study.case, &study.runner, &study.settings)?;
    let runs = shard.runs(plan.runs());
    study.check_estimate(args, runs.len())?;
    let outcomes = run_planned(&study.runner, &plan, runs.clone(), study.settings.progress);
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    let results: Vec<RunResult> = outcomes.into_iter().map(RunResult::from).collect();
    let held = Runs {
        first: runs.start,
        count: runs.len(),
        total: plan.runs(),
    };
    let names = Some(OUTPUTS.iter().map(|s| s.to_string()).collect());
    let path = args
        .json
        .as_deref()
        .expect("clap requires --json with --shard");
    let json = partial_json(path, &identity, argv, (shard, held), names, &results)?;
    super::write_json(outputs, path, &json)?;
    crate::console::print(format_args!(
        "uncertainty {} shard {}/{}: runs {}..{} of {} ({failed} failed); wrote {}\n",
        study.case.name,
        shard.index,
        shard.count,
        runs.start,
        runs.end,
        plan.runs(),
        path.display()
    ));
    Ok(())
}

/// Prints the summary (and, after a run, its wall time) and stages the JSON, the report and the
/// recording of the band's samples that `args` ask for.
fn report(
    args: &Args,
    study: &Study,
    analysis: &Analysis,
    started: Option<Instant>,
    outputs: &mut Outputs,
) -> Result<()> {
    super::say_unused(&study.unused);
    crate::console::print(format_args!("{}", text_table(analysis)));
    if let Some(started) = started {
        crate::console::print(format_args!(
            "({:.2} s wall)\n",
            started.elapsed().as_secs_f64()
        ));
    }
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&analysis.to_json()).expect("serialises");
        super::write_json(outputs, path, &text)?;
    }
    if let Some(path) = &args.report {
        let png = render_uncertainty_report(analysis).map_err(|e| e.for_output(path))?;
        outputs.write(path, &png)?;
    }
    if let Some(path) = &args.rrd {
        write_band_runs(outputs, path, &study.runner, analysis)?;
    }
    Ok(())
}

/// The samples nearest the 5th, 50th and 95th percentile of the target output, run in full
/// and staged as three recordings.
fn write_band_runs(
    outputs: &mut Outputs,
    path: &std::path::Path,
    runner: &Runner,
    analysis: &Analysis,
) -> Result<()> {
    let target = &analysis.outputs[analysis.target_output];
    let picks: Vec<(String, usize)> = [5.0, 50.0, 95.0]
        .iter()
        .map(|p| {
            let value = target.sorted.percentile(*p);
            let i = analysis.sample_nearest(value);
            (
                format!("{} {} sample {i}", runner.case_name(), percentile_key(*p)),
                i,
            )
        })
        .collect();
    let runs = picks
        .iter()
        .map(|(_, i)| runner.run_for_view(&analysis.values[*i]))
        .collect::<Result<Vec<_>>>()?;
    let views: Vec<RunView> = picks
        .iter()
        .zip(&runs)
        .map(|((name, _), (trace, replay, law))| {
            RunView::new(name, trace).with_replay(replay).with_law(law)
        })
        .collect();
    write_rrd(outputs, path, &views)
}

/// The printed summary: one row per output, then the tornado ranking of the target output.
fn text_table(a: &Analysis) -> String {
    let mut s = format!(
        "{} · uncertainty ({} model, {}, {} samples, {:?}, seed {})\n",
        a.case,
        a.model,
        if a.reconstruct {
            "reconstruct"
        } else {
            "simulate"
        },
        a.samples(),
        a.settings.sampler,
        a.settings.seed
    );
    let header: Vec<String> = a.outputs[0]
        .percentiles
        .iter()
        .map(|(p, _, _)| format!("{:>11}", percentile_key(*p)))
        .collect();
    s += &format!(
        "{:<24}{:>11}{:>11}{}\n",
        "output",
        "mean",
        "sd",
        header.join("")
    );
    for o in &a.outputs {
        let cells: Vec<String> = o
            .percentiles
            .iter()
            .map(|(_, v, _)| format!(" {v:>10.4}"))
            .collect();
        // Every number keeps a space before it, however wide it grows.
        s += &format!(
            "{:<24} {:>10.4} {:>10.4}{}\n",
            o.name,
            o.sorted.mean,
            o.sorted.sd,
            cells.join("")
        );
    }
    s += &format!(
        "precision of {} percentiles (95 % half-width): ±{:.4}\n",
        a.outputs[a.target_output].name,
        a.achieved_precision()
    );
    if let Some(indices) = a.sensitivity.get(a.target_output) {
        s += &format!(
            "sensitivity of {} (first-order / total Sobol' index):\n",
            a.outputs[a.target_output].name
        );
        let mut order: Vec<usize> = (0..a.inputs.len()).collect();
        order.sort_by(|&i, &j| indices.total[j].total_cmp(&indices.total[i]));
        for i in order {
            s += &format!(
                "  {:<36}{:>8.3}{:>8.3}\n",
                a.inputs[i].key, indices.first[i], indices.total[i]
            );
        }
    }
    s
}
