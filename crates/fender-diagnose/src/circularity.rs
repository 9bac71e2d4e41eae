//! Circularity: a case whose bumper curve was derived from the very recording it is compared
//! with. The paper's model run on such a curve reproduces the channels the curve was made from
//! partly by construction, so their agreement is no evidence for the model; what still carries
//! information is what the curve did not use. The curve's provenance comment
//! ([`CurveProvenance`], written by `derive-curve`) names the recording by its content hash, so
//! the case is recognised whatever paths it uses.

use crate::diagnosis::Diagnosis;
use crate::prediction_test::Measures;
use fender_core::names;
use fender_core::recording::{recording_sha256, CurveProvenance};
use fender_core::{Case, Inputs, Result};
use serde::Serialize;

/// How far a diagnosis compares a curve with the recording it was derived from.
#[derive(Debug, Clone, Serialize)]
pub struct Circularity {
    /// The case's curve file.
    pub curve: String,
    /// SHA-256 of the recording, the same in the curve's provenance and in the case.
    pub recording_sha256: String,
    /// The recording channels the curve was made from: over the contact, the paper's model
    /// reproduces them partly by construction.
    pub curve_channels: Vec<String>,
    /// What else the comparison takes from the same recording.
    pub by_construction: Vec<String>,
    /// The parts of the comparison that still carry information.
    pub informative: Vec<String>,
    /// The note, as one paragraph.
    pub note: String,
}

/// The circularity of diagnosing `case` with diagnosis `d`: `Some` when the case's curve records
/// (in its provenance comment) that it was derived from a recording with the content of the
/// case's own.
///
/// # Errors
///
/// An input error when the case's curve or recording cannot be read.
pub fn circularity(inputs: &Inputs, case: &Case, d: &Diagnosis) -> Result<Option<Circularity>> {
    let Some(spec) = case.recording.as_ref() else {
        return Ok(None);
    };
    let curve_text = inputs.read_text(&case.bumper_system.curve)?;
    let Some(provenance) = CurveProvenance::from_curve_text(&curve_text) else {
        return Ok(None);
    };
    let sha256 = recording_sha256(inputs, spec)?;
    if provenance.sha256 != sha256 {
        return Ok(None);
    }
    let used = |name: &str| provenance.channels.iter().any(|c| c == name);
    let mut by_construction = Vec::new();
    let mut informative = Vec::new();
    let qs_rebound = case.bumper_system.rebound.as_deref() == Some("qs");
    match case.bumper_system.restitution {
        Some(e) if !qs_rebound => informative.push(format!(
            "the rebound: the case's restitution {e} is not taken from the recording"
        )),
        _ if qs_rebound => {
            by_construction.push("the rebound (it follows the curve's unloading rows)".into())
        }
        _ => by_construction.push(
            "the rebound (its restitution, Eq. 8, is measured from the same recording)".into(),
        ),
    }
    let bullet_is_force =
        provenance.force_channels.first().map(String::as_str) == Some(names::BULLET_ACCEL);
    if used(names::BULLET_ACCEL) && !bullet_is_force {
        informative.push(format!(
            "bullet_accel_mps2 against the force: the curve's force comes from {} and the \
             model's bullet deceleration is that force over the bullet's mass, so the bullet's \
             accelerometer is tested against it (χ is partly integrated from it)",
            provenance.force_channels.join(" and ")
        ));
    }
    for channel in &d.channels {
        let source = recording_channel(&channel.channel);
        if let Some(source) = source.filter(|s| !used(s)) {
            informative.push(format!("{source} (the curve did not use it)"));
        }
    }
    for p in &d.prediction_test {
        if !matches!(p.measures, Measures::OffAxis | Measures::Rotation) {
            informative.push(format!("{} (no fit used it)", p.channel));
        }
    }
    let curve = case
        .bumper_system
        .curve
        .file_name()
        .map_or(String::new(), |f| f.to_string_lossy().into_owned());
    let mut note = format!(
        "The case's curve {curve} was derived from this recording (the same content, sha256 \
         {}…) from {}: over the contact the paper's model reproduces these partly by \
         construction, and their agreement is no evidence for the model",
        &sha256[..12],
        provenance.channels.join(", ")
    );
    if !by_construction.is_empty() {
        note.push_str(&format!("; so is {}", by_construction.join(", ")));
    }
    if informative.is_empty() {
        note.push_str(". Nothing else in this comparison is independent of the curve.");
    } else {
        note.push_str(&format!(". Still informative: {}.", informative.join("; ")));
    }
    Ok(Some(Circularity {
        curve,
        recording_sha256: sha256,
        curve_channels: provenance.channels,
        by_construction,
        informative,
        note,
    }))
}

/// The recording's interchange channel a diagnosis channel compares, if it is one (the
/// diagnosis also compares quantities derived from them, such as velocities).
fn recording_channel(diagnosis_channel: &str) -> Option<&'static str> {
    [
        names::BULLET_ACCEL,
        names::TARGET_ACCEL,
        names::LOADCELL_FORCE,
        names::DEFORMATION,
        names::CONTACT_FORCE,
    ]
    .into_iter()
    .find(|name| name.starts_with(diagnosis_channel))
}
