//! `fender simulate CASE`: run a case and print its summary.

use super::tables::{summary_table, summary_table_3d};
use crate::output::Outputs;
use fender_core::bounds::check_1d;
use fender_core::model::replay_1d;
use fender_core::model::{simulate_with_resistance, Collision, Resistance, SimOptions};
use fender_core::recording::{self, trace_csv_text, PaperQuantities};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_core::Trace;
use fender_viz::RunView;
use fender_world::{simulate_3d_checked, Capture, Crash3d, Options3d, OrientationRule, Suspension};
use std::path::PathBuf;

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Write the JSON summary here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the run's trace here as CSV: `time_s`, then every channel of the run (the
    /// recording CSV's channels and the vehicles' velocities and positions), one row per
    /// sampling interval.
    #[arg(long, value_name = "OUT.csv")]
    pub trace: Option<PathBuf>,
    /// Trace sampling interval, s (10 µs to 10 ms).
    #[arg(long, allow_hyphen_values = true, default_value_t = 2e-4, value_parser = fender_core::limits::parse_sample_dt)]
    pub dt: f64,
    /// `1d`: the paper's two-mass model; `3d`: vehicles from URDF in a rapier world.
    #[arg(long, value_enum, default_value_t = Model::OneD)]
    pub model: Model,
    /// 3-D only: `sprung` wheels on their URDF spring-dampers, or `locked` (rigid, frictionless
    /// ground: the 1-D-equivalent configuration).
    #[arg(long, value_enum, default_value_t = SuspensionArg::Sprung)]
    pub suspension: SuspensionArg,
    /// Visual outputs: `--rrd OUT.rrd`, `--report OUT.png`.
    #[command(flatten)]
    pub visuals: super::visual_args::VisualArgs,
}

/// Which model `simulate` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// The paper's 1-D model.
    #[value(name = "1d")]
    OneD,
    /// The 3-D rapier model.
    #[value(name = "3d")]
    ThreeD,
}

/// Wheel attachment of the 3-D model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SuspensionArg {
    /// Wheels on spring-damper suspension, rolling on the ground.
    Sprung,
    /// Wheels locked to the chassis on a frictionless ground.
    Locked,
}

impl SuspensionArg {
    /// The 3-D options for this choice, sampling the trace every `sample_dt_s`.
    pub fn options(self, sample_dt_s: f64) -> Options3d {
        let mut options = Options3d {
            sample_dt_s,
            ..Options3d::default()
        };
        options.world.suspension = match self {
            SuspensionArg::Sprung => Suspension::Sprung,
            SuspensionArg::Locked => Suspension::Locked,
        };
        options
    }
}

impl Args {
    /// Default arguments for a case.
    pub fn for_case(case: PathBuf) -> Self {
        Args {
            case,
            json: None,
            trace: None,
            dt: 2e-4,
            model: Model::OneD,
            suspension: SuspensionArg::Sprung,
            visuals: Default::default(),
        }
    }
}

/// The restitution to use when the case gives none: ε_test measured from its recording (Eq. 8,
/// velocities at the end of contact with pre-impact accelerometer offsets removed).
pub fn recording_restitution(inputs: &Inputs, case: &Case) -> Result<Option<f64>> {
    let recording = case
        .recording
        .as_ref()
        .map(|spec| recording::load(inputs, spec))
        .transpose()?;
    Ok(restitution_from(case, recording.as_ref()))
}

/// ε_test from an already loaded recording, when the case gives no restitution of its own.
fn restitution_from(case: &Case, recording: Option<&Trace>) -> Option<f64> {
    measured_restitution(case, recording)?.ok()
}

/// ε_test measured from the recording when the case gives none: `Ok(ε)` in (0, 1], or `Err`
/// saying why it cannot be used; `None` when the case gives ε or has no recording.
fn measured_restitution(
    case: &Case,
    recording: Option<&Trace>,
) -> Option<std::result::Result<f64, String>> {
    if case.bumper_system.restitution.is_some() {
        return None;
    }
    let measured = PaperQuantities::from_trace(recording?, &case.test_inputs())
        .restitution(case.bullet.impact_speed_mps);
    Some(match measured {
        Some(e) if e > 0.0 && e <= 1.0 => Ok(e),
        Some(e) => Err(format!(
            "ε measured from the recording is {e:.3}, outside (0, 1]"
        )),
        None => Err(
            "ε cannot be measured from the recording (it needs both vehicles' accelerations)"
                .to_string(),
        ),
    })
}

/// The warning when the case relied on the recording for ε and did not get it, so that the
/// rebound rule changed to the QS curve's rebound branch.
fn rebound_rule_note(case: &Case, recording: Option<&Trace>) -> Option<String> {
    let reason = measured_restitution(case, recording)?.err()?;
    (case.bumper_system.rebound.as_deref() != Some("qs")).then(|| {
        format!(
            "{reason}: the rebound follows the QS curve's rebound branch instead of the \
             restitution line (set bumper_system.restitution to choose ε)"
        )
    })
}

/// Runs `simulate`.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let case = Case::load(inputs, &args.case)?;
    let recording = case
        .recording
        .as_ref()
        .map(|spec| recording::load(inputs, spec))
        .transpose()?;
    let law = case.law_with(inputs, restitution_from(&case, recording.as_ref()))?;
    outputs.check(
        [&args.json, &args.trace]
            .into_iter()
            .filter_map(Option::as_deref)
            .chain(args.visuals.paths()),
    )?;
    // Warnings and the finiteness vetting go into the summary before any JSON is made of it.
    let rule_note = rebound_rule_note(&case, recording.as_ref());
    let unused = case.unused_inputs(args.model == Model::ThreeD);
    let finish = |summary: &mut fender_core::model::Summary| {
        summary.warnings.extend(rule_note.clone());
        summary.warnings.extend(unused.iter().cloned());
        super::vet_summary(&args.case, summary)
    };
    // The trace and the replay are built only for the outputs that use them.
    let keeps_run = args.visuals.any() || args.trace.is_some();
    let (run, json, table) = match args.model {
        Model::OneD => {
            let options = SimOptions {
                sample_dt_s: args.dt,
                duration_s: None,
            };
            let collision = Collision::from_case(&case);
            let resistance = Resistance::from_case(&case);
            let mut sim = simulate_with_resistance(&collision, &resistance, &law, &options)?;
            finish(&mut sim.summary)?;
            check_1d(&args.case, &collision, &resistance, &law, &mut sim.summary)?;
            let json = sim.summary.to_json();
            let table = summary_table(&case.name, &sim.summary);
            let run = keeps_run.then(|| {
                let replay = replay_1d(&sim, &collision);
                (sim.trace, replay)
            });
            (run, json, table)
        }
        Model::ThreeD => {
            let crash = Crash3d::from_case(inputs, &case)?;
            let rule = OrientationRule::for_case(inputs, &case)?;
            let options = Options3d {
                capture: if keeps_run {
                    Capture::Full
                } else {
                    Capture::SummaryOnly
                },
                ..args.suspension.options(args.dt)
            };
            let mut sim = simulate_3d_checked(&crash, &law, &rule, &options)?;
            finish(&mut sim.summary)?;
            let json = sim.to_json();
            let table = summary_table_3d(&case.name, &sim.summary, &sim.results);
            (sim.trace.zip(sim.replay), json, table)
        }
    };
    crate::console::print(format_args!("{table}"));
    super::say_unused(&unused);
    if let Some(path) = &args.json {
        super::write_json(outputs, path, &json)?;
    }
    if let Some((trace, replay)) = &run {
        if let Some(path) = &args.trace {
            outputs.write(path, trace_csv_text(trace).as_bytes())?;
        }
        if args.visuals.any() {
            let mut view = RunView::new(&case.name, trace)
                .with_replay(replay)
                .with_law(&law);
            if let Some(recording) = &recording {
                view = view.with_recording(recording);
            }
            args.visuals.write(outputs, &view)?;
        }
    }
    Ok(())
}
