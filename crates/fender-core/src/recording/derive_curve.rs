//! The dynamic F-D curve of a recorded test, written as a QS-curve CSV that a case can use as
//! its `bumper_system.curve`: IF against χ, with χ measured or, in barrier tests, from double
//! integration of the bullet's acceleration. This is how stiffness is commonly taken from
//! NHTSA tests.

use crate::error::{InputError, Result};
use crate::law::DEFORMATION_RESOLUTION;
use crate::recording::quantities::TestInputs;
use crate::recording::quantities::{DeformationSource, PaperQuantities};
use crate::recording::Recording;
use std::path::Path;

/// A dynamic curve: rows in recording order, compression then rebound.
#[derive(Debug, Clone)]
pub struct DerivedCurve {
    /// (χ m, IF N) from first contact (0, 0) to the end of contact; negative forces set to zero.
    pub rows: Vec<(f64, f64)>,
    /// Where χ came from.
    pub deformation_source: DeformationSource,
    /// Which channel IF is.
    pub force_source: &'static str,
}

/// Derives the dynamic F-D curve of `recording` of a test with `inputs`; errors name `case_file`.
///
/// # Errors
///
/// An input error naming `case_file` when the recording has no deformation (measured, or
/// integrable from the bullet's accelerometer) or no force to derive the curve from.
pub fn derive_curve(
    inputs: &TestInputs,
    recording: &Recording,
    case_file: &Path,
) -> Result<DerivedCurve> {
    let q = PaperQuantities::from_trace(&recording.trace, inputs);
    let (Some(curve), Some(source)) = (q.dynamic_curve(), q.deformation_source) else {
        return Err(InputError::at(
            case_file,
            "recording",
            "the recording has no force, or neither χ nor an accelerometer to integrate it from",
            "map contact_force_n (or loadcell_force_n) and deformation_m or bullet_accel_mps2",
        )
        .into());
    };
    let mut rows = vec![(0.0, 0.0)];
    rows.extend(
        curve
            .into_iter()
            .filter(|(d, _)| *d > 0.0)
            .map(|(d, f)| (d, f.max(0.0))),
    );
    // Samples closer in χ than the solver resolves (about the turn of the pulse) would make
    // the curve one that fender refuses to read: the later of two such samples is dropped.
    rows.dedup_by(|b, a| (b.0 - a.0).abs() < DEFORMATION_RESOLUTION * b.0.abs().max(1.0));
    if let Some(last) = rows.last_mut() {
        last.1 = 0.0;
    }
    Ok(DerivedCurve {
        rows,
        deformation_source: source,
        force_source: q.impact_force_source,
    })
}

impl DerivedCurve {
    /// The curve as interchange QS-curve CSV text (`deformation_m,force_n`), full precision.
    pub fn csv_text(&self, provenance: &str) -> String {
        let mut out = format!("# {provenance}\ndeformation_m,force_n\n");
        for (d, f) in &self.rows {
            out.push_str(&format!("{d:e},{f:e}\n"));
        }
        out
    }
}
