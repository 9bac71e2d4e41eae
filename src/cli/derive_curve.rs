//! `fender derive-curve CASE -o curve.csv`: the dynamic F-D curve of the case's recording, as a
//! QS-curve CSV that a case can use as its `bumper_system.curve`.

use crate::output::Outputs;
use fender_core::recording::derive_curve;
use fender_core::recording::load_recording;
use fender_core::recording::DeformationSource;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use std::path::PathBuf;

/// Arguments of `derive-curve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML) with a [recording].
    pub case: PathBuf,
    /// Write the curve here (deformation_m,force_n).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Runs `derive-curve`.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let case = Case::load(inputs, &args.case)?;
    super::warn_envelope(&case);
    let spec = case.require_recording("to derive a curve from")?;
    let recording = load_recording(inputs, spec)?;
    let curve = derive_curve(&case.test_inputs(), &recording, &case.path)?;
    let chi = match curve.deformation_source {
        DeformationSource::Measured => "measured deformation_m",
        DeformationSource::DoubleIntegrated => "χ double-integrated from bullet_accel_mps2",
    };
    let filter = recording
        .filter
        .map_or("as recorded".to_string(), |c| format!("CFC {}", c.class()));
    let provenance = format!(
        "dynamic F-D curve of case {}: {} against {chi}, channels {filter}",
        case.name, curve.force_source
    );
    outputs.write(&args.output, curve.csv_text(&provenance).as_bytes())?;
    let peak = curve.rows.iter().map(|r| r.1).fold(0.0, f64::max);
    let d_max = curve.rows.iter().map(|r| r.0).fold(0.0, f64::max);
    crate::console::print(format_args!(
        "{provenance}\n{} rows, maximum deformation {:.4} m, peak force {:.0} N -> {}\n",
        curve.rows.len(),
        d_max,
        peak,
        args.output.display()
    ));
    Ok(())
}
