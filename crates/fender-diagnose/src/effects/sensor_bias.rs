//! `sensor_bias`: an accelerometer has a zero offset, present before impact and after
//! separation alike, which drifts the integrated velocity. A changed sensor reading.

use crate::augmented_model::AugmentedModel;
use crate::effect::{blocks_mut, without_pre_impact, Context, Effect, EffectId, Parameter};
use fender_core::Role;

/// A zero offset of `vehicle`'s accelerometer.
#[derive(Debug, Clone, Copy)]
pub struct SensorBias {
    /// The vehicle.
    pub vehicle: Role,
}

impl Effect for SensorBias {
    fn id(&self) -> EffectId {
        EffectId::SensorBias
    }

    fn vehicle(&self) -> Option<Role> {
        Some(self.vehicle)
    }

    fn parameters(&self, _ctx: &Context) -> Vec<Parameter> {
        vec![Parameter {
            name: "accel_offset_mps2",
            lower: -30.0,
            upper: 30.0,
        }]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let e = ctx.evidence.vehicle(self.vehicle);
        let guess = e
            .and_then(|e| e.pre_impact_accel_mps2.or(e.post_separation_accel_mps2))
            .unwrap_or(0.0)
            .clamp(-29.0, 29.0);
        vec![vec![guess]]
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        blocks_mut(model, self.vehicle).accel_offset_mps2 = v[0];
    }

    fn observed(&self, ctx: &Context) -> String {
        let Some(e) = ctx.evidence.vehicle(self.vehicle) else {
            return String::new();
        };
        format!(
            "The {} accelerometer reads {} before impact and {} after separation.",
            e.vehicle,
            e.pre_impact_accel_mps2
                .map_or("nothing (no pre-impact samples)".into(), |a| format!(
                    "{a:+.2} m/s²"
                )),
            e.post_separation_accel_mps2
                .map_or("nothing".into(), |a| format!("{a:+.2} m/s²"))
        )
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        without_pre_impact(ctx)
    }

    fn meaning(&self, _ctx: &Context, v: &[f64]) -> String {
        format!(
            "The {}'s accelerometer has a zero offset of {:+.2} m/s² ({:+.3} g): it reads that much before impact and after separation, and its integrated velocity drifts by it.",
            self.vehicle.name(),
            v[0],
            v[0] / fender_core::STANDARD_GRAVITY_MPS2
        )
    }
}
