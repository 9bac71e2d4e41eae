//! `Resistance`: the longitudinal braking and rolling-resistance coefficients of both vehicles,
//! applied by the 1-D model as Coulomb forces k·m·g (interchange v2).

use crate::case::Case;
use crate::constants::STANDARD_GRAVITY_MPS2;

/// Braking and rolling resistance of the two vehicles. All coefficients are dimensionless
/// (force over weight); zero everywhere is the paper's free-rolling model.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Resistance {
    /// The bullet's braking coefficient, active from `bullet_brake_onset_s`.
    pub bullet_brake_mu: f64,
    /// When the bullet's braking starts, relative to first contact, s (≤ 0: already at contact).
    pub bullet_brake_onset_s: f64,
    /// The bullet's rolling-resistance coefficient, always active.
    pub bullet_rolling: f64,
    /// The target's braking coefficient (also "in gear" as an equivalent coefficient).
    pub target_brake_mu: f64,
    /// The target's rolling-resistance coefficient.
    pub target_rolling: f64,
}

impl Resistance {
    /// The resistance a case describes (its v2 `brake_mu`, `brake_onset_s` and
    /// `rolling_resistance` keys).
    pub fn from_case(case: &Case) -> Self {
        Resistance {
            bullet_brake_mu: case.bullet.brake_mu,
            bullet_brake_onset_s: case.bullet.brake_onset_s,
            bullet_rolling: case.bullet.rolling_resistance,
            target_brake_mu: case.target.brake_mu,
            target_rolling: case.target.rolling_resistance,
        }
    }

    /// True when no resistance acts at any time (the paper's model).
    pub fn is_none(&self) -> bool {
        self.bullet_brake_mu == 0.0
            && self.bullet_rolling == 0.0
            && self.target_brake_mu == 0.0
            && self.target_rolling == 0.0
    }

    /// The bullet's total coefficient at time `t_s` after first contact.
    pub fn bullet_coefficient(&self, t_s: f64) -> f64 {
        let braking = if t_s >= self.bullet_brake_onset_s {
            self.bullet_brake_mu
        } else {
            0.0
        };
        self.bullet_rolling + braking
    }

    /// The target's total coefficient.
    pub fn target_coefficient(&self) -> f64 {
        self.target_rolling + self.target_brake_mu
    }

    /// The time after `t_s` at which the bullet's coefficient changes (its brake onset), if any.
    pub fn next_change_after(&self, t_s: f64) -> Option<f64> {
        (self.bullet_brake_mu > 0.0 && self.bullet_brake_onset_s > t_s)
            .then_some(self.bullet_brake_onset_s)
    }
}

/// The deceleration limit k·g of a coefficient, m/s².
pub fn decel_limit(coefficient: f64) -> f64 {
    coefficient * STANDARD_GRAVITY_MPS2
}
