//! `sprung_mass` in the form of an engine stack: the engine (with the radiator stack ahead of it)
//! rides on mounts that yield, travels freely, and after a gap meets the barrier or the other
//! vehicle itself — a second crush path that engages late, in parallel with the structure that
//! loads the instrumented body. A single linear sprung mass cannot reproduce it: the engine
//! reads nothing until the gap closes, then a hard pulse that stops it, while the body's
//! accelerometer reads less than IF/M during that pulse and more after it.

use super::sprung_mass::SprungMass;
use crate::augmented_model::{AugmentedModel, SecondMass, Stack};
use crate::effect::{blocks_mut, Context, Effect, EffectId, Parameter};
use crate::materiality::{separately_moving_share, OwnSize};
use crate::observation::Observation;
use fender_core::Role;
use fender_core::STANDARD_GRAVITY_MPS2 as G;

/// Least crush of the front structure before an engine stack can be reached, m: bumper beam,
/// crush cans and radiator support lie ahead of it. Shallower crashes (the bumper-to-bumper
/// tests of the paper) are not offered this candidate.
pub const ENGINE_REACH_M: f64 = 0.15;

/// Restitution of the stack's crush: engine and radiator crush nearly plastically.
pub const STACK_RESTITUTION: f64 = 0.1;

/// A part of `vehicle` ahead of its accelerometer that meets the other vehicle after a gap.
#[derive(Debug, Clone, Copy)]
pub struct EngineStack {
    /// The vehicle.
    pub vehicle: Role,
}

impl EngineStack {
    /// Largest deformation the gap may have, m: the recorded maximum deformation, with margin.
    fn gap_limit(ctx: &Context) -> f64 {
        1.2 * ctx.observation.max_deformation_m().max(1e-3)
    }
}

impl Effect for EngineStack {
    fn id(&self) -> EffectId {
        EffectId::SprungMass
    }

    fn vehicle(&self) -> Option<Role> {
        Some(self.vehicle)
    }

    fn applies(&self, obs: &Observation) -> bool {
        // Ahead of the striking vehicle's accelerometer, behind ENGINE_REACH_M of structure.
        self.vehicle == Role::Bullet && obs.max_deformation_m() >= ENGINE_REACH_M
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        vec![
            Parameter {
                name: "body_fraction",
                lower: 0.5,
                upper: 0.97,
            },
            Parameter {
                name: "stack_gap_m",
                lower: 0.0,
                upper: Self::gap_limit(ctx),
            },
            Parameter {
                name: "stack_frequency_hz",
                lower: 3.0,
                upper: 100.0,
            },
            Parameter {
                name: "frequency_hz",
                lower: 1.0,
                upper: 40.0,
            },
            Parameter {
                name: "mount_yield_g",
                lower: 1.0,
                upper: 100.0,
            },
            Parameter {
                name: "damping_ratio",
                lower: 0.02,
                upper: 1.0,
            },
        ]
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let d = Self::gap_limit(ctx) / 1.2;
        let mut grid = Vec::new();
        for fraction in [0.75, 0.85] {
            for gap in [0.25 * d, 0.5 * d] {
                for stack in [10.0, 25.0] {
                    for mount in [3.0, 10.0] {
                        grid.push(vec![fraction, gap, stack, mount, 10.0, 0.3]);
                    }
                }
            }
        }
        grid
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        let blocks = blocks_mut(model, self.vehicle);
        let engine_kg = (1.0 - v[0]) * blocks.mass_kg;
        let mut part = SecondMass::coupling(v[0], v[3], v[5], true, None);
        part.yield_force_n = Some(v[4] * G * engine_kg);
        part.stack = Some(Stack {
            gap_m: v[1],
            frequency_hz: v[2],
            restitution: STACK_RESTITUTION,
        });
        blocks.second_mass = Some(part);
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        let m = ctx.mass_of(self.vehicle);
        vec![
            ("body_fraction", v[0]),
            ("stack_gap_m", v[1]),
            ("stack_frequency_hz", v[2]),
            ("frequency_hz", v[3]),
            ("mount_yield_g", v[4]),
            ("damping_ratio", v[5]),
            ("body_mass_kg", v[0] * m),
            ("engine_mass_kg", (1.0 - v[0]) * m),
            ("force_on_instrumented_part", 1.0),
            ("stack_restitution", STACK_RESTITUTION),
        ]
    }

    fn observed(&self, ctx: &Context) -> String {
        // What the accelerometer shows against IF is the same evidence as for any second mass.
        SprungMass {
            vehicle: self.vehicle,
            force_on_instrumented: true,
            crushing: false,
            free_play: false,
        }
        .observed(ctx)
    }

    fn caveats(&self, _ctx: &Context) -> Vec<String> {
        vec![format!(
            "The stack's crush is taken as nearly plastic (restitution {STACK_RESTITUTION}); the bumper curve is read as the total force of both crush paths."
        )]
    }

    fn confounded_without_force(&self) -> Option<&'static str> {
        Some("a changed bumper curve: without a force only the accelerometer's pattern in time shows the engine's separate pulse")
    }

    fn own_size(&self, _ctx: &Context, v: &[f64]) -> Option<OwnSize> {
        Some(separately_moving_share(v[0]))
    }

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        let m = ctx.mass_of(self.vehicle);
        format!(
            "The {} is not one rigid mass: a part ahead of its accelerometer ({:.0} kg, e.g. the engine and the radiator stack) rides on mounts ({:.1} Hz, yielding at {:.0} g) and after {:.0} mm of travel meets the other side itself, crushing at {:.0} Hz; while that part is being stopped the structure that loads the instrumented body ({:.0} kg) carries less of the force, and afterwards more.",
            self.vehicle.name(),
            (1.0 - v[0]) * m,
            v[3],
            v[4],
            1e3 * v[1],
            v[2],
            v[0] * m
        )
    }
}
