//! Command-line interface: one module per subcommand.

mod check;
mod derive_curve;
mod diagnose;
mod reconstruct;
mod simulate;
mod sweep;
mod uncertainty;
mod visual_args;

use crate::error::Result;
use clap::{Parser, Subcommand};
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
}

/// The built-in default case (the paper's crash test A2), run when no command is given.
pub fn default_case() -> PathBuf {
    crate::builtin::path("models/cases/A2.toml")
}

/// Parses the command line and runs the command.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    crate::output::begin_command();
    let outcome = match cli.command {
        Some(Command::Simulate(args)) => simulate::run(args),
        Some(Command::Reconstruct(args)) => reconstruct::run(args),
        Some(Command::Sweep(args)) => sweep::run(args),
        Some(Command::Check(args)) => check::run(args),
        Some(Command::DeriveCurve(args)) => derive_curve::run(args),
        Some(Command::Diagnose(args)) => diagnose::run(args),
        Some(Command::Uncertainty(args)) => uncertainty::run(args),
        None => {
            println!(
                "No command given: simulating the built-in default, the paper's crash test A2."
            );
            println!("(Run `fender --help` for the commands.)\n");
            simulate::run(simulate::Args::for_case(default_case()))
        }
    };
    crate::output::finish_command(outcome)
}

/// Writes JSON text to `path` atomically.
fn write_json(path: &Path, json: &str) -> Result<()> {
    crate::output::write_atomically(path, format!("{json}\n").as_bytes())
}

/// Checks a simulation's results before they are reported: a number that is not finite is an
/// error (it would become `null` in the JSON), and a restitution outside (0, 1] is a warning in
/// the summary itself.
fn vet_summary(case: &Path, summary: &mut crate::model::Summary) -> Result<()> {
    let value = serde_json::to_value(&*summary).expect("summary serialises");
    if let Some(key) = value.as_object().and_then(|map| {
        map.iter()
            .find(|(_, v)| v.is_null())
            .map(|(k, _)| k.clone())
    }) {
        return Err(crate::error::Error::Solver(format!(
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
