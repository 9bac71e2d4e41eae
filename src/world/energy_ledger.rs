//! `EnergyLedger`: where the energy of a 3-D crash went, and how well the books close.
//!
//! Every term is measured on its own: kinetic and potential energy from the bodies' states,
//! and each dissipation as the integral of the power of a force fender applies (the law, the
//! face friction, the body contact, brakes and rolling resistance) or of the suspension
//! dampers. The balance error is what is left unexplained: the work of rapier's own tyre
//! friction and solver, and integration error.

use serde::Serialize;

/// The energy ledger of one run, J. Keys shared with the 1-D model's ledger mean the same.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EnergyLedger {
    /// Kinetic energy at first contact (both vehicles, all bodies).
    pub initial_kinetic_j: f64,
    /// Kinetic energy at the end of the run.
    pub final_kinetic_j: f64,
    /// Of which translational (chassis and wheel centres).
    pub final_translational_j: f64,
    /// Of which chassis rotation (pitch, roll, yaw).
    pub final_rotational_j: f64,
    /// Of which wheel spin.
    pub final_wheels_j: f64,
    /// Gain of gravitational and suspension-spring energy from first contact to the end.
    pub potential_change_j: f64,
    /// Work the bumpers absorbed while the law's force did negative work on the vehicles.
    pub absorbed_by_law_j: f64,
    /// Work the law gave back in rebound.
    pub returned_by_law_j: f64,
    /// Work of the friction between the bumper faces.
    pub contact_friction_j: f64,
    /// Work of the body-to-body contact (after override or past the bumpers).
    pub body_contact_j: f64,
    /// Work of brakes and rolling resistance at the tyres.
    pub tyre_j: f64,
    /// Energy dissipated in the suspension dampers.
    pub suspension_j: f64,
}

impl EnergyLedger {
    /// The energy that left the vehicles' motion by the measured routes, J.
    pub fn dissipated_j(&self) -> f64 {
        self.absorbed_by_law_j - self.returned_by_law_j
            + self.contact_friction_j
            + self.body_contact_j
            + self.tyre_j
            + self.suspension_j
    }

    /// The relative balance error: initial kinetic energy against final kinetic energy, the
    /// potential change and everything dissipated, relative to the initial kinetic energy.
    pub fn balance_error(&self) -> f64 {
        let explained = self.final_kinetic_j + self.potential_change_j + self.dissipated_j();
        (self.initial_kinetic_j - explained) / self.initial_kinetic_j
    }
}

/// Integrates the power of one force pair over steps, split into its positive and negative
/// parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WorkMeter {
    /// ∫ max(P, 0) dt, J.
    pub positive_j: f64,
    /// ∫ max(−P, 0) dt, J.
    pub negative_j: f64,
}

impl WorkMeter {
    /// Adds one step: trapezoidal mean of the power before and after, W, over `dt_s`.
    pub fn add(&mut self, power_before_w: f64, power_after_w: f64, dt_s: f64) {
        let work = 0.5 * (power_before_w + power_after_w) * dt_s;
        if work > 0.0 {
            self.positive_j += work;
        } else {
            self.negative_j -= work;
        }
    }

    /// Net work, J.
    pub fn net_j(&self) -> f64 {
        self.positive_j - self.negative_j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ledger_that_accounts_for_everything_has_no_error() {
        let ledger = EnergyLedger {
            initial_kinetic_j: 1000.0,
            final_kinetic_j: 300.0,
            absorbed_by_law_j: 800.0,
            returned_by_law_j: 200.0,
            contact_friction_j: 50.0,
            tyre_j: 50.0,
            ..EnergyLedger::default()
        };
        assert!(ledger.balance_error().abs() < 1e-12);
        let missing = EnergyLedger {
            tyre_j: 0.0,
            ..ledger
        };
        assert!((missing.balance_error() - 0.05).abs() < 1e-12);
    }
}
