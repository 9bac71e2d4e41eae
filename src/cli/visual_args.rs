//! The `--rrd` and `--report` flags, shared by the commands that produce a run.

use crate::error::Result;
use crate::viz::{report, rrd, RunView};
use std::path::PathBuf;

/// Where to write the visual outputs of a run.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct VisualArgs {
    /// Write a rerun recording of the run here (open it with `rerun OUT.rrd`).
    #[arg(long, value_name = "OUT.rrd")]
    pub rrd: Option<PathBuf>,
    /// Write a PNG report of the run here.
    #[arg(long, value_name = "OUT.png")]
    pub report: Option<PathBuf>,
}

impl VisualArgs {
    /// True when any visual output was asked for.
    pub fn any(&self) -> bool {
        self.rrd.is_some() || self.report.is_some()
    }

    /// The paths of the requested outputs.
    pub fn paths(&self) -> impl Iterator<Item = &std::path::Path> {
        self.rrd.iter().chain(&self.report).map(PathBuf::as_path)
    }

    /// Writes the requested outputs of `run`.
    pub fn write(&self, run: &RunView) -> Result<()> {
        if let Some(path) = &self.rrd {
            rrd::write_rrd(path, run)?;
        }
        if let Some(path) = &self.report {
            report::write_simulation_report(path, run)?;
        }
        Ok(())
    }
}
