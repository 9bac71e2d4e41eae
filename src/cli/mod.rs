//! Command-line interface: one module per subcommand.

mod budget;
mod check;
mod derive_curve;
mod diagnose;
mod diagnose_many;
mod merge;
mod partial;
mod reconstruct;
mod simulate;
mod sweep;
mod tables;
mod uncertainty;
mod visual_args;

use crate::output::{MemoryFiles, Outputs};
use clap::{Parser, Subcommand};
use fender_core::recording::{crash_span, load_recording, CrashSpan, Recording};
use fender_core::Result;
use fender_core::{shipped_path, Inputs};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Reconstruct low-speed bumper-to-bumper crashes from the bumper system's quasi-static
/// force-deformation curve (SAE 2012-01-0598).
#[derive(Debug, Parser)]
#[command(name = "fender", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate a case and print its results.
    Simulate(simulate::Args),
    /// Find the impact speed that reaches a given maximum deformation, and the ΔVs.
    Reconstruct(reconstruct::Args),
    /// Run the 3-D model over a grid of bumper offsets (CSV, JSON and PNG).
    Sweep(sweep::Args),
    /// Run the consistency checks on the case's recording.
    Check(check::Args),
    /// Derive a dynamic F-D curve from the case's recording (force against χ).
    DeriveCurve(derive_curve::Args),
    /// Compare the paper's model with the case's recording, name the missing physics, fit it.
    Diagnose(diagnose::Args),
    /// Sample the case's uncertain inputs: percentiles, precision and sensitivity of the results.
    Uncertainty(uncertainty::Args),
    /// Combine the partial results of a sharded `uncertainty` or `sweep` (`--shard K/N`) into
    /// the outputs of the one-process run.
    Merge(merge::Args),
}

/// The built-in default case (the paper's crash test A2), run when no command is given.
pub fn default_case() -> PathBuf {
    shipped_path("models/cases/A2.toml")
}

/// Why a command line did not run to its end.
#[derive(Debug)]
pub enum Failure {
    /// The command line could not be parsed, or it asked for `--help` or `--version`: clap's
    /// message and exit status ([`clap::Error::exit`] prints it and exits).
    Usage(clap::Error),
    /// The command ran and failed; it wrote no output file.
    Command(fender_core::Error),
    /// The command wrote its outputs, but this many of its cases failed (a `diagnose` of
    /// several cases: each failure is a row of its summary, with its error).
    CasesFailed(usize),
}

impl Failure {
    /// Says what went wrong and gives the exit status: a command's error and a command line clap
    /// refuses are one line on stderr and status 2; `--help` and `--version` print clap's text
    /// on stdout and status 0.
    pub fn report(self) -> i32 {
        match self {
            Failure::Usage(e) if !e.use_stderr() => {
                // A closed stdout is no reason to fail `--help`; the text has nowhere to go.
                let _ = e.print();
                e.exit_code()
            }
            Failure::Usage(_) | Failure::Command(_) => {
                eprintln!("fender: error: {}", self.message());
                2
            }
            Failure::CasesFailed(_) => {
                eprintln!("fender: {}", self.message());
                1
            }
        }
    }

    /// What went wrong, in the one line the command prints after `fender: ` (and `error: `, for
    /// a refused command line or a failed command); for `--help` and `--version`, clap's text.
    pub fn message(&self) -> String {
        match self {
            Failure::Usage(e) if !e.use_stderr() => e.render().to_string(),
            Failure::Usage(e) => usage_line(&e.render().to_string()),
            Failure::Command(e) => e.to_string(),
            Failure::CasesFailed(n) => {
                format!("{n} case(s) failed; each is a row of the summary with its error")
            }
        }
    }
}

/// clap's several lines about a refused command line as one line: the error (with its tip and
/// any arguments it lists), then the usage.
fn usage_line(rendered: &str) -> String {
    let mut text = String::new();
    let mut usage = None;
    for line in rendered.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(u) = line.strip_prefix("Usage: ") {
            usage = Some(u);
        } else if !line.starts_with("For more information") {
            if !text.is_empty() {
                text.push_str(if text.ends_with(':') { " " } else { "; " });
            }
            text.push_str(line.strip_prefix("error: ").unwrap_or(line));
        }
    }
    if let Some(usage) = usage {
        text.push_str(&format!(" (usage: {usage}; see --help)"));
    }
    text
}

/// Parses the command line `args` (the program name first, as [`std::env::args_os`] gives it)
/// and runs the command, reading its files through one input registry that serves the shipped
/// default case, and writing its outputs together at the end.
///
/// # Errors
///
/// [`Failure::Usage`] for a command line clap refuses (or `--help`), [`Failure::Command`] when
/// the command fails, [`Failure::CasesFailed`] when some cases of several failed.
pub fn run_args<I, T>(args: I) -> std::result::Result<(), Failure>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let argv: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let cli = Cli::try_parse_from(&argv).map_err(Failure::Usage)?;
    let inputs = Inputs::with_shipped(crate::builtin::FILES);
    run_parsed(cli, &argv, &inputs, Outputs::begin(&inputs)).map(|_| ())
}

/// Runs the command line `args` as [`run_args`] does, in memory: `served` files (each a path
/// and its text, such as a case a program holds) are read from memory instead of disk, every
/// output below the virtual folder `<memory>` (e.g. `--json <memory>/run.json`) is handed back
/// instead of written, other outputs are written as the command writes them, nothing is
/// printed on stdout (warnings still go to stderr), and no signal handler is installed. The
/// bytes handed back are those the command would have written.
///
/// ```
/// let text = std::fs::read_to_string("models/cases/A2.toml").unwrap();
/// // A case held in memory; its relative curve path resolves beside the path it is served at.
/// let served = vec![("models/cases/A2-copy.toml".into(), text)];
/// let args = ["fender", "simulate", "models/cases/A2-copy.toml", "--json", "<memory>/a.json"];
/// let outputs = fender::run_in_memory(args, served).unwrap();
/// let json = String::from_utf8(outputs[std::path::Path::new("<memory>/a.json")].clone()).unwrap();
/// assert!(json.contains("\"delta_v_target_mps\": 1.87"));
/// ```
///
/// # Errors
///
/// As [`run_args`]; nothing is written then.
pub fn run_in_memory<I, T>(
    args: I,
    served: Vec<(PathBuf, String)>,
) -> std::result::Result<MemoryFiles, Failure>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let argv: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let cli = Cli::try_parse_from(&argv).map_err(Failure::Usage)?;
    let mut inputs = Inputs::with_shipped(crate::builtin::FILES);
    for (path, text) in served {
        inputs.serve(path, text);
    }
    crate::console::silenced(|| run_parsed(cli, &argv, &inputs, Outputs::in_memory(&inputs)))
}

/// Runs a parsed command line (`argv`, as given) with its outputs, then writes them (handing
/// back those kept in memory).
fn run_parsed(
    cli: Cli,
    argv: &[OsString],
    inputs: &Inputs,
    mut outputs: Outputs,
) -> std::result::Result<MemoryFiles, Failure> {
    let mut failed = 0;
    let outcome = run_command(cli.command, argv, inputs, &mut outputs).map(|n| failed = n);
    let kept = outputs.finish(outcome).map_err(Failure::Command)?;
    match failed {
        0 => Ok(kept),
        n => Err(Failure::CasesFailed(n)),
    }
}

/// Runs one command (the built-in default case when none is given) of the command line `argv`;
/// returns how many of its cases failed (only a `diagnose` of several cases has more than one).
fn run_command(
    command: Option<Command>,
    argv: &[OsString],
    inputs: &Inputs,
    outputs: &mut Outputs,
) -> Result<usize> {
    let done = match command {
        Some(Command::Simulate(args)) => simulate::run(args, inputs, outputs),
        Some(Command::Reconstruct(args)) => reconstruct::run(args, inputs, outputs),
        Some(Command::Sweep(args)) => sweep::run(args, argv, inputs, outputs),
        Some(Command::Check(args)) => check::run(args, inputs, outputs),
        Some(Command::DeriveCurve(args)) => derive_curve::run(args, inputs, outputs),
        Some(Command::Diagnose(args)) => return diagnose::run(args, inputs, outputs),
        Some(Command::Uncertainty(args)) => uncertainty::run(args, argv, inputs, outputs),
        Some(Command::Merge(args)) => merge::run(args, inputs, outputs),
        None => {
            crate::console::print(format_args!(
                "No command given: simulating the built-in default, the paper's crash test A2.\n"
            ));
            crate::console::print(format_args!("(Run `fender --help` for the commands.)\n\n"));
            simulate::run(simulate::Args::for_case(default_case()), inputs, outputs)
        }
    };
    done.map(|()| 0)
}

/// Reads the recording of `case` (the one `purpose` needs) and finds the crash in it; a
/// recording that does not hold the crash is refused with the reason. Warns first of the case's
/// inputs outside the validated envelope.
fn load_crash_recording(
    inputs: &Inputs,
    case: &fender_core::Case,
    purpose: &str,
) -> Result<(Recording, CrashSpan)> {
    warn_envelope(case);
    let spec = case.require_recording(purpose)?;
    let recording = load_recording(inputs, spec)?;
    let span = crash_span(&recording.trace, &case.test_inputs(), spec)?;
    Ok((recording, span))
}

/// Says on stderr the case's inputs that the run did not use ([`fender_core::Case::unused_inputs`]),
/// once the command's result stands.
fn say_unused(unused: &[String]) {
    for warning in unused {
        eprintln!("warning: {warning}");
    }
}

/// Prints on stderr the warnings for the case's inputs outside the paper's validated envelope
/// (commands whose JSON has no `warnings` array; a run's summary carries its own).
fn warn_envelope(case: &fender_core::Case) {
    for warning in case.envelope_warnings() {
        eprintln!("warning: {}: {warning}", case.path.display());
    }
}

/// Stages JSON text for `path`.
fn write_json(outputs: &mut Outputs, path: &Path, json: &str) -> Result<()> {
    outputs.write(path, format!("{json}\n").as_bytes())
}

/// Checks a simulation's results before they are reported: a number that is not finite is an
/// error (it would become `null` in the JSON), and a restitution outside (0, 1] is a warning in
/// the summary itself.
fn vet_summary(case: &Path, summary: &mut fender_core::model::Summary) -> Result<()> {
    let value = serde_json::to_value(&*summary).expect("summary serialises");
    if let Some(key) = value.as_object().and_then(|map| {
        map.iter()
            .find(|(_, v)| v.is_null())
            .map(|(k, _)| k.clone())
    }) {
        return Err(fender_core::Error::Solver(format!(
            "{}: the result `{key}` is not a finite number; the case lies outside what the model \
             can compute (check its masses, speed and curve)",
            case.display()
        )));
    }
    if !(summary.restitution > 0.0 && summary.restitution <= 1.0) {
        summary.warnings.push(format!(
            "the simulated restitution {:.3} lies outside (0, 1]: the rebound returns {} energy \
             than the compression absorbed; check the curve's rebound rows",
            summary.restitution,
            if summary.restitution > 1.0 {
                "more"
            } else {
                "no or negative"
            }
        ));
    }
    Ok(())
}
