//! `fender check CASE [--json OUT]`: the consistency checks on the case's recording.

use crate::output::Outputs;
use fender_core::recording::{run_checks, Status};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use std::path::PathBuf;

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML) with a [recording].
    pub case: PathBuf,
    /// Write the checks as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `check`: prints each check with its figures, pass or warn; exits 0 when the checks ran.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let case = Case::load(inputs, &args.case)?;
    let (recording, _) = super::load_crash_recording(inputs, &case, "to check")?;
    outputs.check(args.json.as_deref())?;
    let checks = run_checks(&case.test_inputs(), &recording);
    crate::console::print(format_args!(
        "Checks of {} ({} channels, {:.0} Hz):\n",
        case.name,
        recording.trace.channels.len(),
        recording.trace.sample_rate_hz()
    ));
    for check in &checks {
        let status = match check.status {
            Status::Pass => "pass",
            Status::Warn => "WARN",
            Status::Skipped => "skip",
            // A status the checks gained after this listing is shown as a warning until it has
            // its own label: it draws the reader's attention either way.
            _ => "WARN",
        };
        crate::console::print(format_args!(
            "  [{status}] {}: {}\n",
            check.name, check.message
        ));
    }
    if let Some(path) = &args.json {
        let json = serde_json::json!({ "case": case.name, "checks": checks });
        super::write_json(
            outputs,
            path,
            &serde_json::to_string_pretty(&json).expect("checks serialise"),
        )?;
    }
    Ok(())
}
