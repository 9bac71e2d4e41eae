//! `mass_error`: a vehicle's real mass differs from the stated one (occupants, cargo, wrong
//! data), so M·A/IF is a constant other than one. A changed model parameter.

use crate::augmented_model::AugmentedModel;
use crate::effect::{blocks_mut, Context, Effect, EffectId, Parameter};
use crate::materiality::{OwnSize, KINEMATIC_TOLERANCE};
use fender_core::Role;

/// A wrong stated mass of `vehicle`.
#[derive(Debug, Clone, Copy)]
pub struct MassError {
    /// The vehicle.
    pub vehicle: Role,
}

impl Effect for MassError {
    fn id(&self) -> EffectId {
        EffectId::MassError
    }

    fn vehicle(&self) -> Option<Role> {
        Some(self.vehicle)
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let m = ctx.mass_of(self.vehicle);
        vec![Parameter {
            name: "true_mass_kg",
            lower: 0.5 * m,
            upper: 2.0 * m,
        }]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let m = ctx.mass_of(self.vehicle);
        let mut s = vec![vec![1.1 * m], vec![0.9 * m]];
        if let Some(e) = ctx.evidence.vehicle(self.vehicle) {
            let r = 0.5 * (e.accel_force_ratio_early + e.accel_force_ratio_late);
            if r.is_finite() && r > 0.0 {
                s.insert(0, vec![(m / r).clamp(0.55 * m, 1.9 * m)]);
            }
        }
        s
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        blocks_mut(model, self.vehicle).mass_kg = v[0];
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        vec![
            ("true_mass_kg", v[0]),
            ("stated_mass_kg", ctx.mass_of(self.vehicle)),
        ]
    }

    fn own_size(&self, ctx: &Context, v: &[f64]) -> Option<OwnSize> {
        Some((
            "stated_mass",
            v[0] / ctx.mass_of(self.vehicle) - 1.0,
            KINEMATIC_TOLERANCE,
        ))
    }

    fn observed(&self, ctx: &Context) -> String {
        let Some(e) = ctx.evidence.vehicle(self.vehicle) else {
            return String::new();
        };
        format!(
            "M·|A|/IF of the {} is {:.2} while the force rises and {:.2} while it falls — a constant ratio, not a pattern in time — and its M·ΔV is {:.2} of the IF impulse.",
            e.vehicle, e.accel_force_ratio_early, e.accel_force_ratio_late, e.impulse_ratio
        )
    }

    fn fitted_mass(&self, v: &[f64]) -> Option<(Role, f64)> {
        Some((self.vehicle, v[0]))
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        if !ctx.observation.force_measured {
            return Vec::new();
        }
        vec!["A constant ratio of M·A to IF is also what a calibration (gain) error between the force and the acceleration channels gives: the test weight and the sensors' calibration records tell the two apart.".into()]
    }

    fn confounded_without_force(&self) -> Option<&'static str> {
        Some("a bumper curve scaled in force (a stiffer or softer system): without a force channel M·A is the only force, so a mass error and a scaled curve both change the accelerations by a constant factor")
    }

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        let m = ctx.mass_of(self.vehicle);
        format!(
            "The {} weighs {:.0} kg, not the stated {:.0} kg ({:+.0} %): its accelerometer reads IF/{:.0} kg throughout, a constant ratio rather than a pattern in time.",
            self.vehicle.name(),
            v[0],
            m,
            100.0 * (v[0] / m - 1.0),
            v[0]
        )
    }
}
