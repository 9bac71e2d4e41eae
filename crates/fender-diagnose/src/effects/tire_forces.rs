//! `tire_forces`: a longitudinal tire or brake force on a vehicle (for example a braked target):
//! an extra force, static while the vehicle is at rest and kinetic while it slides, so the
//! velocity keeps changing after separation. Two forms: **constant** (a vehicle held on its
//! brakes, a dragging tire), and, on the bullet, **building** (its driver braking just before
//! the impact: the brake force builds linearly from an onset over a ramp, as the brake pressure
//! rises, and may still be building through the crash).

use crate::augmented_model::{weight_n, AugmentedModel, TireForce};
use crate::effect::{blocks_mut, without_pre_impact, Context, Effect, EffectId, Parameter};
use fender_core::Role;

/// A tire or brake force on `vehicle`.
#[derive(Debug, Clone, Copy)]
pub struct TireForces {
    /// The vehicle.
    pub vehicle: Role,
    /// True for the building form (onset and ramp fitted), false for the constant one.
    pub building: bool,
}

/// Static-to-kinetic ratio of the building form (a moving vehicle hardly reaches static).
const BUILDING_STATIC_RATIO: f64 = 1.2;

impl Effect for TireForces {
    fn id(&self) -> EffectId {
        EffectId::TireForces
    }

    fn vehicle(&self) -> Option<Role> {
        Some(self.vehicle)
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let w = weight_n(ctx.mass_of(self.vehicle));
        let kinetic = Parameter {
            name: "kinetic_force_n",
            lower: 0.0,
            upper: 1.2 * w,
        };
        if self.building {
            return vec![
                kinetic,
                Parameter {
                    name: "brake_onset_s",
                    lower: -0.5,
                    upper: 0.05,
                },
                Parameter {
                    name: "brake_ramp_s",
                    lower: 0.005,
                    upper: 0.4,
                },
            ];
        }
        vec![
            kinetic,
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
        let from_evidence = (m * post).clamp(0.05 * w, 1.1 * w);
        if self.building {
            return vec![
                vec![from_evidence, -0.1, 0.15],
                vec![from_evidence, -0.02, 0.1],
                vec![0.5 * w, -0.2, 0.3],
            ];
        }
        vec![vec![from_evidence, 1.2], vec![0.5 * w, 1.2]]
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        blocks_mut(model, self.vehicle).tire = Some(if self.building {
            TireForce {
                onset_s: v[1],
                ramp_s: v[2],
                ..TireForce::constant(v[0], v[0] * BUILDING_STATIC_RATIO)
            }
        } else {
            TireForce::constant(v[0], v[0] * v[1])
        });
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        let w = weight_n(ctx.mass_of(self.vehicle));
        let mut r = vec![
            ("kinetic_force_n", v[0]),
            ("kinetic_friction_coefficient", v[0] / w),
        ];
        if self.building {
            r.extend([("brake_onset_s", v[1]), ("brake_ramp_s", v[2])]);
        } else {
            r.extend([
                ("static_to_kinetic_ratio", v[1]),
                ("static_force_n", v[0] * v[1]),
            ]);
        }
        r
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
        if self.building {
            // An onset after first contact is a driver braking in the crash, not before it.
            let (onset, consequence) = if v[1] < 0.0 {
                ("before", "it decelerated before the impact")
            } else {
                ("after", "it acts during the crash only")
            };
            return format!(
                "The {} was braking: its brake force built from {:.0} ms {onset} first contact over {:.0} ms to {:.1} kN ({:.2} × its weight), so {consequence}, and its velocity keeps changing after the bumpers separate.",
                self.vehicle.name(),
                v[1].abs() * 1e3,
                v[2] * 1e3,
                v[0] / 1e3,
                v[0] / w
            );
        }
        format!(
            "A longitudinal tire or brake force acts on the {}: {:.1} kN while sliding ({:.2} × its weight), up to {:.1} kN at rest, so its velocity keeps changing after the bumpers separate.",
            self.vehicle.name(),
            v[0] / 1e3,
            v[0] / w,
            v[0] * v[1] / 1e3
        )
    }
}
