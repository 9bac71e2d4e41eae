//! `fracture`: a bumper component fails at some deformation, which the QS curve never reached or
//! never showed, and the force drops. A changed law, in one of two forms:
//! - **scaled**: the whole system weakens, and the force keeps a fraction of the curve
//!   (`retained_fraction`);
//! - **shed**: a component that carried a share of the load (a bracket, an isolator, a tow
//!   mount) lets go, and the force is the curve less that share (`shed_force_n`), whatever the
//!   deformation.

use crate::augmented_model::{AugmentedModel, Failure};
use crate::effect::{deformation_integrated, Context, Effect, EffectId, Parameter};
use crate::materiality::{OwnSize, PEAK_TOLERANCE};
use fender_core::Role;

/// A component failure in the bumper system.
#[derive(Debug, Clone, Copy)]
pub struct Fracture {
    /// True for the shed form (the curve less a constant force), false for the scaled form.
    pub shed: bool,
}

impl Fracture {
    /// The QS curve's force at deformation `d`, N.
    fn qs_force(ctx: &Context, d: f64) -> f64 {
        ctx.baseline.law.compression().force(d)
    }

    /// The fraction of the curve's force lost at the failure, for the materiality test.
    fn shed_fraction(&self, ctx: &Context, v: &[f64]) -> f64 {
        if self.shed {
            v[1] / Self::qs_force(ctx, v[0]).max(1.0)
        } else {
            1.0 - v[1]
        }
    }
}

impl Effect for Fracture {
    fn id(&self) -> EffectId {
        EffectId::Fracture
    }

    fn vehicle(&self) -> Option<Role> {
        None
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let d = ctx.observation.max_deformation_m().max(1e-3);
        let failure = Parameter {
            name: "failure_deformation_m",
            lower: 0.02 * d,
            upper: 1.2 * d,
        };
        let drop = if self.shed {
            Parameter {
                name: "shed_force_n",
                lower: 0.0,
                upper: ctx.baseline.law.compression().max_force().max(1.0),
            }
        } else {
            Parameter {
                name: "retained_fraction",
                lower: 0.02,
                upper: 1.0,
            }
        };
        vec![failure, drop]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let d = ctx.observation.max_deformation_m().max(1e-3);
        // A drop is started as a retained fraction, converted for the shed form.
        let start = |x: f64, retained: f64| {
            if self.shed {
                vec![x, (1.0 - retained) * Self::qs_force(ctx, x)]
            } else {
                vec![x, retained]
            }
        };
        let mut s: Vec<Vec<f64>> = [0.15, 0.3, 0.45, 0.6, 0.75, 0.9]
            .iter()
            .flat_map(|&x| [start(x * d, 0.4), start(x * d, 0.75)])
            .collect();
        if let Some(drop) = ctx.evidence.force_drop {
            s.insert(
                0,
                start(
                    drop.deformation_m.clamp(0.05 * d, 1.1 * d),
                    drop.retained_fraction.clamp(0.05, 0.95),
                ),
            );
        }
        s
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        model.contact.failure = Some(if self.shed {
            Failure {
                deformation_m: v[0],
                retained_fraction: 1.0,
                shed_force_n: v[1],
            }
        } else {
            Failure {
                deformation_m: v[0],
                retained_fraction: v[1],
                shed_force_n: 0.0,
            }
        });
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        let mut r = vec![("failure_deformation_m", v[0])];
        if self.shed {
            r.push(("shed_force_n", v[1]));
            r.push((
                "retained_fraction_at_failure",
                1.0 - self.shed_fraction(ctx, v),
            ));
        } else {
            r.push(("retained_fraction", v[1]));
        }
        r
    }

    /// The share of the force shed when the component broke; nothing when the recorded crush
    /// never reached the failure.
    fn own_size(&self, ctx: &Context, v: &[f64]) -> Option<OwnSize> {
        let broke = v[0] < ctx.observation.max_deformation_m();
        Some((
            "force_shed_at_failure",
            if broke {
                self.shed_fraction(ctx, v)
            } else {
                0.0
            },
            PEAK_TOLERANCE,
        ))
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

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        if self.shed {
            format!(
                "A bumper component fractured at {:.1} mm of deformation and shed the {:.1} kN it carried ({:.0} % of the QS force there): beyond it the force is the QS curve less that load, a failure the quasi-static measurement did not show.",
                v[0] * 1e3,
                v[1] / 1e3,
                100.0 * self.shed_fraction(ctx, v)
            )
        } else {
            format!(
                "A bumper component fractured at {:.1} mm of deformation: beyond it the force keeps {:.0} % of the QS curve, a failure the quasi-static measurement did not show.",
                v[0] * 1e3,
                100.0 * v[1]
            )
        }
    }
}
