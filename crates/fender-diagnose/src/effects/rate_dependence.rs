//! `rate_dependence`: the bumper force grows with the deformation rate (viscoelastic), so the
//! dynamic curve lies above the QS one while compressing fast and below it in rebound. A changed
//! law, in one of two forms:
//! - **linear**: F = F_QS·(1 + k·χ̇) + c·χ̇ (a viscoelastic absorber, a viscous damper);
//! - **power**: F = F_QS·(1 + g·(χ̇/v₀)^p) while compressing, p < 1 (strain-rate-sensitive
//!   steel, Cowper–Symonds: the gain rises steeply at low rates and flattens at high ones), v₀
//!   the impact speed. It raises the plastic flow stress only: the elastic unloading along the
//!   rebound line has no rate term.

use crate::augmented_model::AugmentedModel;
use crate::effect::{deformation_integrated, Context, Effect, EffectId, Parameter};
use crate::materiality::{OwnSize, PEAK_TOLERANCE};
use fender_core::Role;

/// A rate term in the bumper law.
#[derive(Debug, Clone, Copy)]
pub struct RateDependence {
    /// True for the power form, false for the linear one.
    pub power: bool,
}

impl RateDependence {
    fn peak_force(ctx: &Context) -> f64 {
        ctx.observation.peak_force_n()
    }
}

impl Effect for RateDependence {
    fn id(&self) -> EffectId {
        EffectId::RateDependence
    }

    fn vehicle(&self) -> Option<Role> {
        None
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let v = ctx.observation.impact_speed_mps;
        if self.power {
            return vec![
                Parameter {
                    name: "gain_at_impact_speed",
                    lower: 0.0,
                    upper: 2.0,
                },
                Parameter {
                    name: "rate_exponent",
                    lower: 0.1,
                    upper: 1.0,
                },
            ];
        }
        vec![
            Parameter {
                name: "rate_coefficient_s_per_m",
                lower: 0.0,
                upper: 2.0 / v,
            },
            Parameter {
                name: "damping_n_s_per_m",
                lower: 0.0,
                upper: 0.5 * Self::peak_force(ctx) / v,
            },
        ]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let v = ctx.observation.impact_speed_mps;
        let f = Self::peak_force(ctx);
        let excess = (ctx.evidence.early_force_over_qs - 1.0).clamp(0.05, 1.0);
        if self.power {
            return vec![vec![excess, 0.3], vec![0.5 * excess, 0.6], vec![0.1, 0.25]];
        }
        vec![
            vec![excess / v, 0.01 * f / v],
            vec![0.02 / v, 0.1 * excess * f / v],
        ]
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        if self.power {
            model.contact.rate_power_gain = v[0];
            model.contact.rate_power_exponent = v[1];
            model.contact.rate_reference_mps = model.impact_speed_mps;
        } else {
            model.contact.rate_coefficient_s_per_m = v[0];
            model.contact.damping_n_s_per_m = v[1];
        }
    }

    /// How far above the QS curve the force runs at the impact speed.
    fn own_size(&self, ctx: &Context, v: &[f64]) -> Option<OwnSize> {
        let speed = ctx.observation.impact_speed_mps;
        let gain = if self.power {
            v[0]
        } else {
            v[0] * speed + v[1] * speed / Self::peak_force(ctx).max(1.0)
        };
        Some(("force_gain_at_impact_speed", gain, PEAK_TOLERANCE))
    }

    fn observed(&self, ctx: &Context) -> String {
        let ev = ctx.evidence;
        format!(
            "IF runs at {:.0} % of the QS curve in fast early compression (χ below 40 % of its maximum) and {:.0} % late in compression; E_afcm/E_afc = {:.2}.",
            100.0 * ev.early_force_over_qs,
            100.0 * ev.late_force_over_qs,
            ev.energy_ratio
        )
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        deformation_integrated(ctx)
    }

    fn confounded_without_force(&self) -> Option<&'static str> {
        Some("a mass error of both vehicles together: without a force the rate term's extra force shows only as M·A")
    }

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        let speed = ctx.observation.impact_speed_mps;
        if self.power {
            return format!(
                "The bumper system is rate dependent like strain-rate-sensitive steel: F = F_QS(χ)·(1 + {:.3}·(χ̇/{:.2} m/s)^{:.2}), i.e. {:.0} % above the QS curve at the impact speed and still {:.0} % at a tenth of it, while compressing only (the elastic rebound has no rate term).",
                v[0],
                speed,
                v[1],
                100.0 * v[0],
                100.0 * v[0] * 0.1f64.powf(v[1])
            );
        }
        format!(
            "The bumper system is rate dependent (viscoelastic): F = F_QS(χ)·(1 + {:.3} s/m·χ̇) + {:.0} N·s/m·χ̇, i.e. {:.0} % above the QS curve at the impact speed of {:.2} m/s plus {:.1} kN of viscous force, and correspondingly less force (more hysteresis) in rebound.",
            v[0],
            v[1],
            100.0 * v[0] * speed,
            speed,
            v[1] * speed / 1e3
        )
    }
}
