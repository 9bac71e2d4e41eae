//! `Summary`: the headline results of a simulation, serialised as the interchange JSON.

use super::energy::EnergyLedger;
use crate::constants::STANDARD_GRAVITY_MPS2;
use crate::law::{BumperLaw, ReboundRule};
use serde::{Deserialize, Serialize};

/// Results of one simulated collision. Field names are those of the simulate JSON (docs/formats.md);
/// the fields after `energy_absorbed_j` are extensions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// `"1d"` or `"3d"`.
    pub model: String,
    /// Bullet post-crash minus pre-crash x-velocity, m/s.
    pub delta_v_bullet_mps: f64,
    /// Target post-crash minus pre-crash x-velocity, m/s (0 for a barrier).
    pub delta_v_target_mps: f64,
    /// Maximum bumper-system deformation D_max, m.
    pub max_deformation_m: f64,
    /// Peak impact force, N.
    pub peak_force_n: f64,
    /// Time from first contact to separation, s.
    pub pulse_duration_s: f64,
    /// Time of common velocity (maximum deformation), s.
    pub common_velocity_time_s: f64,
    /// Achieved coefficient of restitution (Eq. 8 from the simulated velocities).
    pub restitution: f64,
    /// Compression work up to D_max, J (equals E_afc of Eq. 6).
    pub energy_absorbed_j: f64,
    /// Impact (closing) speed, m/s.
    pub impact_speed_mps: f64,
    /// Energy returned in rebound, J (ε²·E_afc).
    pub energy_returned_j: f64,
    /// E_afc of Eq. 6 from the masses and impact speed, J.
    pub energy_available_eq6_j: f64,
    /// Impact force at maximum deformation IF_maxd, N.
    pub force_at_max_deformation_n: f64,
    /// Deformation where the force returns to zero (permanent set of the law), m.
    pub permanent_deformation_m: f64,
    /// Peak bullet deceleration, g.
    pub peak_accel_bullet_g: f64,
    /// Peak target acceleration, g (0 for a barrier).
    pub peak_accel_target_g: f64,
    /// The rebound rule used: `"line"` or `"qs"`.
    pub rebound_rule: String,
    /// Things the user should know about this result (e.g. deformation past the measured curve).
    pub warnings: Vec<String>,
    /// Mean bullet acceleration magnitude over the pulse, g: |ΔV_B| / pulse duration / g
    /// (interchange v2; `mean_accel_g`).
    pub mean_accel_bullet_g: f64,
    /// Mean target acceleration magnitude over the pulse, g (0 for a barrier).
    pub mean_accel_target_g: f64,
    /// Time from first contact to the peak impact force, s (interchange v2).
    pub time_to_peak_force_s: f64,
    /// Relative error of the energy ledger (interchange v2); absent where a model has no ledger.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub energy_balance_error: Option<f64>,
    /// The energy ledger of the first contact (interchange v2).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub energy: Option<EnergyLedger>,
    /// 3-D only: peak absolute bullet pitch, degrees.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub peak_pitch_bullet_deg: Option<f64>,
    /// 3-D only: peak absolute target pitch, degrees.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub peak_pitch_target_deg: Option<f64>,
    /// 3-D only: peak absolute bullet yaw, degrees.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub peak_yaw_bullet_deg: Option<f64>,
    /// 3-D only: peak absolute target yaw, degrees.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub peak_yaw_target_deg: Option<f64>,
    /// 3-D only: peak absolute vertical component of the bumper force, N.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub peak_vertical_force_n: Option<f64>,
    /// 3-D only: overlap of the bumper faces relative to the measured orientation, 0..1.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub overlap_fraction: Option<f64>,
}

/// What a model measured of the first contact, from which [`Summary::of_first_contact`] forms
/// the headline figures. Vectors are `[bullet, target]`.
#[derive(Debug, Clone)]
pub struct FirstContact {
    /// `"1d"` or `"3d"`.
    pub model: &'static str,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// True for a rigid barrier target (its velocity change and accelerations are 0).
    pub barrier: bool,
    /// The vehicles' x-velocities at first contact, m/s.
    pub initial_velocity_mps: [f64; 2],
    /// The vehicles' x-velocities at separation (or rest), m/s.
    pub separation_velocity_mps: [f64; 2],
    /// Time from first contact to separation, s.
    pub pulse_duration_s: f64,
    /// Maximum deformation D_max, m.
    pub max_deformation_m: f64,
    /// Time of maximum deformation (common velocity), s.
    pub common_velocity_time_s: f64,
    /// Impact force at maximum deformation, N.
    pub force_at_max_deformation_n: f64,
    /// Peak impact force, N.
    pub peak_force_n: f64,
    /// Time of the peak impact force, s.
    pub time_to_peak_force_s: f64,
    /// Peak acceleration magnitudes, m/s².
    pub peak_accel_mps2: [f64; 2],
    /// The law's force multiplier (1 in 1-D; the overlap or width scaling in 3-D).
    pub law_scale: f64,
    /// E_afc of Eq. 6 from the masses and impact speed, J.
    pub energy_available_eq6_j: f64,
    /// The energy ledger of the first contact.
    pub ledger: EnergyLedger,
    /// Warnings for the user.
    pub warnings: Vec<String>,
}

/// The mean acceleration magnitude of a pulse, g: |ΔV| over the pulse duration (first contact to
/// separation), with g = [`STANDARD_GRAVITY_MPS2`]; 0 for a pulse of no duration.
fn mean_accel_g(delta_v_mps: f64, pulse_duration_s: f64) -> f64 {
    if pulse_duration_s > 0.0 {
        delta_v_mps.abs() / pulse_duration_s / STANDARD_GRAVITY_MPS2
    } else {
        0.0
    }
}

/// `warnings` and the law's note of the curve's rebound rows it leaves out, once.
fn with_law_note(mut warnings: Vec<String>, law: &BumperLaw) -> Vec<String> {
    if let Some(note) = law.rebound_rows_note() {
        if !warnings.iter().any(|w| w == note) {
            warnings.push(note.to_string());
        }
    }
    warnings
}

impl Summary {
    /// The headline figures of a first contact under `law`: ΔV and the mean accelerations
    /// from the velocities at first contact and separation, the restitution of Eq. 8, the energy
    /// absorbed to D_max and returned on the rebound branch (scaled like the law), the permanent
    /// set, and the ledger with its balance error; the law's note of rebound rows it leaves out
    /// joins the warnings. The 3-D-only fields are left empty.
    pub fn of_first_contact(law: &BumperLaw, c: FirstContact) -> Summary {
        let [v0_b, v0_t] = c.initial_velocity_mps;
        let [v_b, v_t] = c.separation_velocity_mps;
        let delta_v_bullet = v_b - v0_b;
        let delta_v_target = if c.barrier { 0.0 } else { v_t - v0_t };
        let pulse = c.pulse_duration_s;
        let branch = law.rebound_branch(c.max_deformation_m);
        let target_g = |a: f64| if c.barrier { 0.0 } else { a };
        Summary {
            model: c.model.into(),
            delta_v_bullet_mps: delta_v_bullet,
            delta_v_target_mps: delta_v_target,
            max_deformation_m: c.max_deformation_m,
            peak_force_n: c.peak_force_n,
            pulse_duration_s: pulse,
            common_velocity_time_s: c.common_velocity_time_s,
            restitution: (v_t - v_b) / c.impact_speed_mps,
            energy_absorbed_j: c.law_scale * law.energy_absorbed(c.max_deformation_m),
            impact_speed_mps: c.impact_speed_mps,
            energy_returned_j: c.law_scale * branch.total_work(),
            energy_available_eq6_j: c.energy_available_eq6_j,
            force_at_max_deformation_n: c.force_at_max_deformation_n,
            permanent_deformation_m: branch.first_deformation(),
            peak_accel_bullet_g: c.peak_accel_mps2[0] / STANDARD_GRAVITY_MPS2,
            peak_accel_target_g: target_g(c.peak_accel_mps2[1] / STANDARD_GRAVITY_MPS2),
            rebound_rule: match law.rule() {
                ReboundRule::RestitutionLine { .. } => "line".into(),
                ReboundRule::QsBranch => "qs".into(),
            },
            warnings: with_law_note(c.warnings, law),
            mean_accel_bullet_g: mean_accel_g(delta_v_bullet, pulse),
            mean_accel_target_g: target_g(mean_accel_g(delta_v_target, pulse)),
            time_to_peak_force_s: c.time_to_peak_force_s,
            energy_balance_error: Some(c.ledger.balance_error()),
            energy: Some(c.ledger),
            peak_pitch_bullet_deg: None,
            peak_pitch_target_deg: None,
            peak_yaw_bullet_deg: None,
            peak_yaw_target_deg: None,
            peak_vertical_force_n: None,
            overlap_fraction: None,
        }
    }

    /// Pretty JSON text of the summary.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summary serialises")
    }
}
