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
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models/cases/A2.toml")
}

/// Parses the command line and runs the command.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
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
    }
}

/// Writes JSON text to `path` atomically.
fn write_json(path: &Path, json: &str) -> Result<()> {
    crate::output::write_atomically(path, format!("{json}\n").as_bytes())
}
