//! The dynamic F-D curve of a recorded test, written as a QS-curve CSV that a case can use as
//! its `bumper_system.curve`: IF against χ, with χ measured or, in barrier tests, from double
//! integration of the bullet's acceleration. This is how stiffness is commonly taken from
//! NHTSA tests.
//!
//! The loading branch runs from first contact to the maximum of χ, the unloading branch from
//! there to separation ([`CrashSpan`]). When the vehicles do not reach a common velocity during
//! contact (they slide past each other, or the record ends first), χ at the end of contact is
//! no crush depth and there is no unloading: the curve holds the loading branch only, and says
//! so.

use crate::error::{InputError, Result};
use crate::law::DEFORMATION_RESOLUTION;
use crate::recording::crash_span::CrashSpan;
use crate::recording::quantities::TestInputs;
use crate::recording::quantities::{
    DeformationSource, PaperQuantities, CONTACT_END_FRACTION, IF_LC_SOURCE, IF_T_SOURCE,
};
use crate::recording::Recording;
use crate::trace::names;
use std::path::Path;

/// A dynamic curve: rows in recording order, loading then unloading.
#[derive(Debug, Clone)]
pub struct DerivedCurve {
    /// (χ m, IF N) from first contact (0, 0) to separation; negative forces set to zero.
    pub rows: Vec<(f64, f64)>,
    /// Where χ came from.
    pub deformation_source: DeformationSource,
    /// Which channel IF is.
    pub force_source: &'static str,
    /// The interchange channels IF was made from.
    pub force_channels: Vec<String>,
    /// Every interchange channel the curve was made from (force and χ).
    pub channels: Vec<String>,
    /// How the loading branch was ended.
    pub loading_end: String,
    /// How the unloading branch was ended; `None` when the curve has none.
    pub unloading_end: Option<String>,
    /// What the curve cannot stand for (for example: no common velocity was reached).
    pub warnings: Vec<String>,
}

/// Derives the dynamic F-D curve of `recording` of a test with `inputs`, whose crash lies at
/// `span`; errors name `case_file`.
///
/// # Errors
///
/// An input error naming `case_file` when the recording has no deformation (measured, or
/// integrable from the bullet's accelerometer) or no force to derive the curve from.
pub fn derive_curve(
    inputs: &TestInputs,
    recording: &Recording,
    span: &CrashSpan,
    case_file: &Path,
) -> Result<DerivedCurve> {
    let q = PaperQuantities::from_trace(&recording.trace, inputs);
    let (Some(force), Some(chi), Some(source), Some(top)) = (
        q.impact_force_n.as_ref(),
        q.deformation_m.as_ref(),
        q.deformation_source,
        span.max_deformation_index,
    ) else {
        return Err(InputError::at(
            case_file,
            "recording",
            "the recording has no force, or neither χ nor an accelerometer to integrate it from",
            "map contact_force_n (or loadcell_force_n) and deformation_m or bullet_accel_mps2",
        )
        .into());
    };
    let ms = |i: usize| 1e3 * q.time_s[i];
    let separation = span.separation_index.max(top);
    let common = span.common_velocity_index.filter(|&c| c <= separation);
    let mut warnings = Vec::new();
    let (loading_end, last) = match common {
        Some(c) => (
            format!(
                "at the maximum of χ, {:.4} m at {:.1} ms (common velocity at {:.1} ms)",
                chi[top],
                ms(top),
                ms(c)
            ),
            separation,
        ),
        None => {
            let closing = match (&q.bullet_velocity_mps, &q.target_velocity_mps) {
                (Some(vb), Some(vt)) => format!(
                    ", where the bullet still closes at {:.2} m/s",
                    vb[separation] - vt[separation]
                ),
                _ => String::new(),
            };
            warnings.push(format!(
                "the vehicles reach no common velocity before the contact ends at {:.1} ms{closing}: they slide past each other, or the record ends first; χ there ({:.4} m) is not a crush depth, and the curve holds the loading branch only",
                ms(separation),
                chi[top]
            ));
            (
                format!(
                    "at the end of contact, {:.4} m at {:.1} ms (no common velocity reached)",
                    chi[top],
                    ms(top)
                ),
                top,
            )
        }
    };
    let mut rows = vec![(0.0, 0.0)];
    rows.extend(
        (q.contact_index..=last)
            .map(|i| (chi[i], force[i]))
            .filter(|(d, _)| *d > 0.0)
            .map(|(d, f)| (d, f.max(0.0))),
    );
    // Samples closer in χ than the solver resolves (about the turn of the pulse) would make
    // the curve one that fender refuses to read: the later of two such samples is dropped.
    rows.dedup_by(|b, a| (b.0 - a.0).abs() < DEFORMATION_RESOLUTION * b.0.abs().max(1.0));
    let unloading_end = common.map(|_| {
        if let Some(end) = rows.last_mut() {
            end.1 = 0.0;
        }
        format!(
            "at separation, {:.1} ms, from where the force stays below {:.0} % of its peak",
            ms(separation),
            100.0 * CONTACT_END_FRACTION
        )
    });
    let trace = &recording.trace;
    let force_channels: &[&str] = match q.impact_force_source {
        names::CONTACT_FORCE => &[names::CONTACT_FORCE],
        IF_LC_SOURCE => &[names::LOADCELL_FORCE, names::BULLET_ACCEL],
        IF_T_SOURCE => &[names::TARGET_ACCEL],
        _ => &[names::BULLET_ACCEL],
    };
    let chi_channels: &[&str] = match source {
        DeformationSource::Measured => &[names::DEFORMATION],
        DeformationSource::DoubleIntegrated => &[names::BULLET_ACCEL, names::TARGET_ACCEL],
    };
    let recorded = |names: &[&str]| -> Vec<String> {
        names
            .iter()
            .filter(|name| trace.values(name).is_some())
            .map(|name| name.to_string())
            .collect()
    };
    let force_channels = recorded(force_channels);
    let mut channels = force_channels.clone();
    for name in recorded(chi_channels) {
        if !channels.contains(&name) {
            channels.push(name);
        }
    }
    Ok(DerivedCurve {
        rows,
        deformation_source: source,
        force_source: q.impact_force_source,
        force_channels,
        channels,
        loading_end,
        unloading_end,
        warnings,
    })
}

impl DerivedCurve {
    /// The curve as interchange QS-curve CSV text (`deformation_m,force_n`), full precision,
    /// after the comment lines `header` (each starting with `#`).
    pub fn csv_text(&self, header: &[String]) -> String {
        let mut out = String::new();
        for line in header {
            debug_assert!(line.starts_with('#'), "a comment line: {line}");
            out.push_str(line);
            out.push('\n');
        }
        out.push_str("deformation_m,force_n\n");
        for (d, f) in &self.rows {
            out.push_str(&format!("{d:e},{f:e}\n"));
        }
        out
    }

    /// How the branches were ended, as one sentence.
    pub fn branches(&self) -> String {
        match &self.unloading_end {
            Some(end) => format!(
                "loading branch ended {}; unloading branch ended {end}",
                self.loading_end
            ),
            None => format!(
                "loading branch ended {}; no unloading branch",
                self.loading_end
            ),
        }
    }
}
