//! Whether a recording holds the crash it is said to hold, and where in it the crash is: first
//! contact inside the record, a pulse in its channels, the maximum deformation, the common
//! velocity, and separation before the record ends. `check`, `derive-curve` and `diagnose`
//! refuse a recording that does not hold the crash, with the reason, instead of answering on
//! noise.

use crate::error::{InputError, Result};
use crate::recording::quantities::{
    energy_available_for_crush, PaperQuantities, TestInputs, CONTACT_END_FRACTION, IF_B_SOURCE,
    IF_T_SOURCE,
};
use crate::recording::RecordingSpec;
use crate::trace::Trace;

/// The least impulse a recording's impact force must carry over the record, as a fraction of
/// the least impulse any collision at the stated masses and speed transfers (μ·V, a perfectly
/// plastic one; every restitution above zero transfers more). Set from the physics, with room
/// for mass and speed errors of tens of percent.
pub const MIN_IMPULSE_FRACTION: f64 = 0.5;

/// Where the crash lies in a recording (indices into its trace).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CrashSpan {
    /// First contact: the first sample at or after time zero.
    pub contact_index: usize,
    /// The maximum of χ during contact, when χ is known (measured or double-integrated).
    pub max_deformation_index: Option<usize>,
    /// The first sample at which the bullet is no faster than the target (the common
    /// velocity), when both velocities are known and they reach it within the record.
    pub common_velocity_index: Option<usize>,
    /// Separation: the first sample after the force peak from which the force stays below
    /// `CONTACT_END_FRACTION` of the peak.
    pub separation_index: usize,
}

/// Finds the crash in `trace` of a test with `inputs`, read as `spec` says.
///
/// # Errors
///
/// An input error naming the case file when the stated contact time lies outside the record,
/// when the record ends before separation (a measured force is still above
/// `CONTACT_END_FRACTION` of its peak at the last sample; a force inferred from accelerometers
/// is not judged so, because an accelerometer's zero offset holds it above that level after
/// separation too), or when the channels carry no pulse (their impulse is below
/// [`MIN_IMPULSE_FRACTION`] of the least a collision at the stated masses and speed transfers).
pub fn crash_span(trace: &Trace, inputs: &TestInputs, spec: &RecordingSpec) -> Result<CrashSpan> {
    let file = spec.case_file.as_path();
    let (start, end) = (trace.start_s, trace.time(trace.len().saturating_sub(1)));
    if trace.len() < 2 || start > 0.5 * trace.dt_s || end <= 0.0 {
        return Err(InputError::at(
            file,
            "recording.contact_time_s",
            format!(
                "first contact at {:.4} s on the file's clock lies outside the record, which runs from {:.4} to {:.4} s",
                spec.contact_time_s,
                start + spec.contact_time_s,
                end + spec.contact_time_s
            ),
            "give the time of first contact on the file's clock, inside the record",
        )
        .into());
    }
    let q = PaperQuantities::from_trace(trace, inputs);
    if let Some(force) = &q.impact_force_n {
        let peak = force[q.contact_index..].iter().copied().fold(0.0, f64::max);
        let last = force.len() - 1;
        let measured_force = ![IF_T_SOURCE, IF_B_SOURCE].contains(&q.impact_force_source);
        if measured_force && q.end_index == last && force[last] >= CONTACT_END_FRACTION * peak {
            return Err(InputError::at(
                file,
                "recording",
                format!(
                    "the record ends at {:.1} ms before separation: the impact force ({}) is still {:.0} % of its peak there",
                    1e3 * end,
                    q.impact_force_source,
                    100.0 * force[last] / peak
                ),
                "use a record that runs until the vehicles separate, and check that the mapped channels hold the crash",
            )
            .into());
        }
        // μ·V = 2·E_afc/V (Eq. 6, μ the reduced mass).
        let least =
            2.0 * energy_available_for_crush(
                inputs.bullet_mass_kg,
                inputs.target_mass_kg,
                inputs.impact_speed_mps,
            ) / inputs.impact_speed_mps;
        let impulse = q.impulse_ns(trace.dt_s).unwrap_or(0.0);
        if !(impulse >= MIN_IMPULSE_FRACTION * least) {
            return Err(InputError::at(
                file,
                "recording.channels",
                format!(
                    "the channels show no crash pulse: the impact force ({}) carries {impulse:.0} N·s after first contact, {:.0} % of the {least:.0} N·s that the least violent collision at {:.2} m/s transfers",
                    q.impact_force_source,
                    100.0 * impulse / least,
                    inputs.impact_speed_mps
                ),
                "check the mapped channels, their sign and unit, the contact time, the masses and the speed",
            )
            .into());
        }
    }
    Ok(CrashSpan {
        contact_index: q.contact_index,
        max_deformation_index: q.max_deformation_index(),
        common_velocity_index: q.common_velocity_index(),
        separation_index: q.end_index,
    })
}
