//! `fracture`: a bumper component fails at some deformation, which the QS curve never reached or
//! never showed; the force drops to a fraction of the curve. A changed law.

use crate::diagnose::augmented_model::{AugmentedModel, Failure, Vehicle};
use crate::diagnose::effect::{deformation_integrated, Context, Effect, Parameter};

/// A component failure in the bumper system.
#[derive(Debug, Clone, Copy)]
pub struct Fracture;

impl Effect for Fracture {
    fn name(&self) -> &'static str {
        "fracture"
    }

    fn vehicle(&self) -> Option<Vehicle> {
        None
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let d = ctx.observation.max_deformation_m().max(1e-3);
        vec![
            Parameter {
                name: "failure_deformation_m",
                lower: 0.02 * d,
                upper: 1.2 * d,
            },
            Parameter {
                name: "retained_fraction",
                lower: 0.02,
                upper: 1.0,
            },
        ]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let d = ctx.observation.max_deformation_m().max(1e-3);
        let mut s: Vec<Vec<f64>> = [0.15, 0.3, 0.45, 0.6, 0.75, 0.9]
            .iter()
            .flat_map(|&x| [vec![x * d, 0.4], vec![x * d, 0.75]])
            .collect();
        if let Some(drop) = ctx.evidence.force_drop {
            s.insert(
                0,
                vec![
                    drop.deformation_m.clamp(0.05 * d, 1.1 * d),
                    drop.retained_fraction.clamp(0.05, 0.95),
                ],
            );
        }
        s
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        model.contact.failure = Some(Failure {
            deformation_m: v[0],
            retained_fraction: v[1],
        });
    }

    fn observed(&self, ctx: &Context) -> String {
        let ev = ctx.evidence;
        match ev.force_drop {
            Some(d) => format!(
                "At {:.1} mm of deformation ({:.0} ms) IF falls suddenly relative to the QS curve and keeps about {:.0} % of it.",
                d.deformation_m * 1e3,
                d.time_s * 1e3,
                100.0 * d.retained_fraction
            ),
            None => format!(
                "IF runs at {:.0} % of the QS curve late in compression, below its early level of {:.0} %.",
                100.0 * ev.late_force_over_qs,
                100.0 * ev.early_force_over_qs
            ),
        }
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        deformation_integrated(ctx)
    }

    fn meaning(&self, _ctx: &Context, v: &[f64]) -> String {
        format!(
            "A bumper component fractured at {:.1} mm of deformation: beyond it the force keeps {:.0} % of the QS curve, a failure the quasi-static measurement did not show.",
            v[0] * 1e3,
            100.0 * v[1]
        )
    }
}
