//! `EnergyLedger`: where the kinetic energy at first contact went (interchange v2 `energy`).

use serde::{Deserialize, Serialize};

/// The energy ledger of the first contact, J. Keys are shared by the 1-D and 3-D models
/// (docs/model.md); every term is positive as named.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Kinetic energy of both vehicles at first contact.
    pub initial_kinetic_j: f64,
    /// The bullet's kinetic energy at the end of contact.
    pub final_kinetic_bullet_j: f64,
    /// The target's kinetic energy at the end of contact (0 for a barrier).
    pub final_kinetic_target_j: f64,
    /// Work done on the bumper law while the deformation grows (loading and reloading).
    pub law_absorbed_j: f64,
    /// Work the law gives back while the deformation falls.
    pub law_returned_j: f64,
    /// Energy dissipated by braking and rolling resistance (1-D) or the tyre forces (3-D).
    pub tyre_work_j: f64,
    /// Energy dissipated by friction between the bumper faces (3-D; 0 in 1-D).
    pub contact_friction_work_j: f64,
}

impl EnergyLedger {
    /// The relative balance error: |initial − (final + absorbed − returned + friction work)| /
    /// initial.
    pub fn balance_error(&self) -> f64 {
        let accounted =
            self.final_kinetic_bullet_j + self.final_kinetic_target_j + self.law_absorbed_j
                - self.law_returned_j
                + self.tyre_work_j
                + self.contact_friction_work_j;
        (self.initial_kinetic_j - accounted).abs() / self.initial_kinetic_j
    }
}
