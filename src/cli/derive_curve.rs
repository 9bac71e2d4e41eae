//! `fender derive-curve CASE -o curve.csv`: the dynamic F-D curve of the case's recording, as a
//! QS-curve CSV that a case can use as its `bumper_system.curve`, with its provenance (the
//! recording's content hash and the channels used) in its header comment. The curve is read back
//! before it is written: fender never writes a curve that it refuses to read.

use crate::output::Outputs;
use fender_core::law::QsMeasurement;
use fender_core::names;
use fender_core::recording::{derive_curve, recording_sha256, CurveProvenance, DeformationSource};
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
    let (recording, span) = super::load_crash_recording(inputs, &case, "to derive a curve from")?;
    let spec = case.require_recording("to derive a curve from")?;
    let curve = derive_curve(&case.test_inputs(), &recording, &span, &case.path)?;
    let chi = match curve.deformation_source {
        DeformationSource::Measured => "measured deformation_m",
        DeformationSource::DoubleIntegrated
            if curve.channels.iter().any(|c| c == names::TARGET_ACCEL) =>
        {
            "χ double-integrated from bullet_accel_mps2 and target_accel_mps2"
        }
        DeformationSource::DoubleIntegrated => "χ double-integrated from bullet_accel_mps2",
    };
    let filter = recording
        .filter
        .map_or("as recorded".to_string(), |c| format!("CFC {}", c.class()));
    let description = format!(
        "dynamic F-D curve of case {}: {} against {chi}, channels {filter}",
        case.name, curve.force_source
    );
    let provenance = CurveProvenance {
        sha256: recording_sha256(inputs, spec)?,
        force_channels: curve.force_channels.clone(),
        channels: curve.channels.clone(),
        recording: spec
            .file
            .file_name()
            .map_or(String::new(), |f| f.to_string_lossy().into_owned()),
    };
    let mut header = vec![
        format!("# {description}"),
        provenance.comment_line(),
        format!("# {}", curve.branches()),
    ];
    header.extend(curve.warnings.iter().map(|w| format!("# warning: {w}")));
    let text = curve.csv_text(&header);
    QsMeasurement::parse_csv(&args.output, &text).map_err(|e| {
        fender_core::Error::Solver(format!(
            "{}: the derived curve would not be readable, so it is not written: {e}",
            case.path.display()
        ))
    })?;
    outputs.write(&args.output, text.as_bytes())?;
    let peak = curve.rows.iter().map(|r| r.1).fold(0.0, f64::max);
    let d_max = curve.rows.iter().map(|r| r.0).fold(0.0, f64::max);
    for w in &curve.warnings {
        eprintln!("warning: {w}");
    }
    crate::console::print(format_args!(
        "{description}\n{}\n{} rows, maximum deformation {:.4} m, peak force {:.0} N -> {}\n",
        curve.branches(),
        curve.rows.len(),
        d_max,
        peak,
        args.output.display()
    ));
    Ok(())
}
