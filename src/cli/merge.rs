//! `fender merge PART…`: combine the N partial results of a sharded `uncertainty` or `sweep`
//! into the outputs of the one-process run, byte for byte.
//!
//! The merge reads the parts (each once, all N of one study), parses the command line the
//! shards stored, reads the case and its files again and checks that they are those the shards
//! read, then reports the study from the recorded runs exactly as the one-process command
//! reports it from its own.

use super::partial::Parts;
use super::{sweep, Cli, Command};
use crate::output::Outputs;
use clap::Parser;
use fender_core::{InputError, Inputs, Result};
use std::path::PathBuf;

/// Arguments of `merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The partial results (`--json` of `uncertainty --shard K/N`, `PREFIX.json` of `sweep
    /// --shard K/N`): all N shards of one study, in any order.
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// Write the JSON of the whole study here (as `uncertainty --json`, or the sweep's
    /// PREFIX.json).
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Sweep only: write the table of points here (the sweep's PREFIX.csv).
    #[arg(long, value_name = "OUT.csv")]
    pub csv: Option<PathBuf>,
    /// Write the study's picture here: the uncertainty report (as `--report`) or the sweep's
    /// plot (PREFIX.png).
    #[arg(long, value_name = "OUT.png")]
    pub png: Option<PathBuf>,
    /// Uncertainty only: write a rerun recording of the samples at the 5th, 50th and 95th
    /// percentile of the target's ΔV here (they are run again).
    #[arg(long, value_name = "OUT.rrd")]
    pub rrd: Option<PathBuf>,
}

/// Runs `merge`.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let parts = Parts::read(inputs, &args.parts)?;
    let header = parts.header();
    let stored = std::iter::once("fender".to_string()).chain(header.arguments.iter().cloned());
    let unreadable = |problem: String| {
        InputError::at(
            parts.first_path(),
            "arguments",
            problem,
            "rerun the shards with this fender",
        )
    };
    let cli = Cli::try_parse_from(stored).map_err(|e| {
        unreadable(format!(
            "the shards' command line does not parse: {}",
            super::usage_line(&e.render().to_string())
        ))
    })?;
    let refuse = |flag: &str, why: &str| -> fender_core::Error {
        InputError::at(
            parts.first_path(),
            flag,
            format!("{why}; these parts are of `{}`", header.command),
            format!("leave out {flag}"),
        )
        .into()
    };
    match cli.command {
        Some(Command::Uncertainty(study)) if header.command == "uncertainty" => {
            if args.csv.is_some() {
                return Err(refuse("--csv", "--csv writes a sweep's table"));
            }
            let study = super::uncertainty::Args {
                json: args.json,
                report: args.png,
                rrd: args.rrd,
                shard: None,
                ..study
            };
            super::uncertainty::merge(study, &parts, inputs, outputs)
        }
        Some(Command::Sweep(study)) if header.command == "sweep" => {
            if args.rrd.is_some() {
                return Err(refuse(
                    "--rrd",
                    "a sweep's recordings need every run's trace, which a partial result does not keep (run the sweep with --rrd, unsharded)",
                ));
            }
            let files = sweep::Files {
                csv: args.csv,
                json: args.json,
                png: args.png,
                rrd: None,
            };
            let study = sweep::Args {
                shard: None,
                ..study
            };
            sweep::merge(study, &files, &parts, inputs, outputs)
        }
        _ => Err(unreadable(format!(
            "the stored command line is not the `{}` of a sharded study",
            header.command
        ))
        .into()),
    }
}
