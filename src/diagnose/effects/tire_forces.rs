//! `tire_forces`: a longitudinal tire or brake force on a vehicle (for example a braked target):
//! an extra force, static while the vehicle is at rest and kinetic while it slides, so the
//! velocity keeps changing after separation.

use crate::diagnose::augmented_model::{weight_n, AugmentedModel, TireForce, Vehicle};
use crate::diagnose::effect::{blocks_mut, without_pre_impact, Context, Effect, Parameter};

/// A tire or brake force on `vehicle`.
#[derive(Debug, Clone, Copy)]
pub struct TireForces {
    /// The vehicle.
    pub vehicle: Vehicle,
}

impl Effect for TireForces {
    fn name(&self) -> &'static str {
        "tire_forces"
    }

    fn vehicle(&self) -> Option<Vehicle> {
        Some(self.vehicle)
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let w = weight_n(ctx.mass_of(self.vehicle));
        vec![
            Parameter {
                name: "kinetic_force_n",
                lower: 0.0,
                upper: 1.2 * w,
            },
            Parameter {
                name: "static_to_kinetic_ratio",
                lower: 1.0,
                upper: 2.0,
            },
        ]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let m = ctx.mass_of(self.vehicle);
        let w = weight_n(m);
        let post = ctx
            .evidence
            .vehicle(self.vehicle)
            .and_then(|e| e.post_separation_accel_mps2)
            .map_or(0.0, f64::abs);
        vec![
            vec![(m * post).clamp(0.05 * w, 1.1 * w), 1.2],
            vec![0.5 * w, 1.2],
        ]
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        blocks_mut(model, self.vehicle).tire = Some(TireForce {
            kinetic_force_n: v[0],
            static_force_n: v[0] * v[1],
        });
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        let w = weight_n(ctx.mass_of(self.vehicle));
        vec![
            ("kinetic_force_n", v[0]),
            ("static_to_kinetic_ratio", v[1]),
            ("static_force_n", v[0] * v[1]),
            ("kinetic_friction_coefficient", v[0] / w),
        ]
    }

    fn observed(&self, ctx: &Context) -> String {
        let ev = ctx.evidence;
        let Some(e) = ev.vehicle(self.vehicle) else {
            return String::new();
        };
        format!(
            "After separation the {} still accelerates at {} (its velocity keeps changing), against {} before impact; momentum imbalance over the contact {}.",
            e.vehicle,
            e.post_separation_accel_mps2
                .map_or("an unknown rate".into(), |a| format!("{a:+.2} m/s²")),
            e.pre_impact_accel_mps2
                .map_or("no pre-impact samples".into(), |a| format!("{a:+.2} m/s²")),
            ev.momentum_imbalance.map_or("not measurable".into(), |p| format!(
                "{:+.1} % of the bullet's momentum",
                100.0 * p
            ))
        )
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        without_pre_impact(ctx)
    }

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        let w = weight_n(ctx.mass_of(self.vehicle));
        format!(
            "A longitudinal tire or brake force acts on the {}: {:.1} kN while sliding ({:.2} × its weight), up to {:.1} kN at rest, so its velocity keeps changing after the bumpers separate.",
            self.vehicle.name(),
            v[0] / 1e3,
            v[0] / w,
            v[0] * v[1] / 1e3
        )
    }
}
