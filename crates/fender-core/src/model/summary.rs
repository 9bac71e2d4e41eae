//! `Summary`: the headline results of a simulation, serialised as the interchange JSON.

use super::energy::EnergyLedger;
use crate::units::STANDARD_GRAVITY_MPS2;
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

/// The mean acceleration magnitude of a pulse, g: |ΔV| over the pulse duration (first contact to
/// separation), with g = [`STANDARD_GRAVITY_MPS2`]; 0 for a pulse of no duration.
pub fn mean_accel_g(delta_v_mps: f64, pulse_duration_s: f64) -> f64 {
    if pulse_duration_s > 0.0 {
        delta_v_mps.abs() / pulse_duration_s / STANDARD_GRAVITY_MPS2
    } else {
        0.0
    }
}

impl Summary {
    /// Pretty JSON text of the summary.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summary serialises")
    }
}
