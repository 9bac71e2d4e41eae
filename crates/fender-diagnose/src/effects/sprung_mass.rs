//! `sprung_mass`: the vehicle is two masses on a spring and damper (body on suspension, engine
//! on mounts), so its accelerometer does not read IF/M. An extra degree of freedom.

use crate::augmented_model::{AugmentedModel, SecondMass};
use crate::effect::{blocks_mut, Context, Effect, EffectId, Parameter};
use crate::materiality::{separately_moving_share, OwnSize};
use fender_core::Role;

/// A separately moving part of `vehicle`'s mass.
#[derive(Debug, Clone, Copy)]
pub struct SprungMass {
    /// The vehicle.
    pub vehicle: Role,
    /// True: the bumper force acts on the instrumented body and the rest (wheels, engine) hangs
    /// on it. False: the force acts on a part ahead of the accelerometer (engine and front
    /// structure), which then pushes the instrumented body.
    pub force_on_instrumented: bool,
    /// True for a crushing coupling (compression only, plastic unloading) instead of an
    /// elastic mount; it adds the parameter `coupling_restitution`.
    pub crushing: bool,
    /// True for an elastic mount with free play (it carries nothing until the parts have moved
    /// `free_play_m` apart, as a worn or loose engine mount); it adds `free_play_m`.
    pub free_play: bool,
}

/// Largest free play of a mount, m.
const MAX_FREE_PLAY_M: f64 = 0.02;

impl Effect for SprungMass {
    fn id(&self) -> EffectId {
        EffectId::SprungMass
    }

    fn vehicle(&self) -> Option<Role> {
        Some(self.vehicle)
    }

    fn parameters(&self, _ctx: &Context) -> Vec<Parameter> {
        let mut p = vec![
            Parameter {
                name: "body_fraction",
                lower: 0.2,
                upper: 0.98,
            },
            Parameter {
                name: "frequency_hz",
                lower: 2.0,
                upper: 40.0,
            },
            Parameter {
                name: "damping_ratio",
                lower: 0.02,
                upper: 1.0,
            },
        ];
        if self.crushing {
            p.push(Parameter {
                name: "coupling_restitution",
                lower: 0.05,
                upper: 0.95,
            });
        }
        if self.free_play {
            p.push(Parameter {
                name: "free_play_m",
                lower: 0.0,
                upper: MAX_FREE_PLAY_M,
            });
        }
        p
    }

    fn starts(&self, _ctx: &Context) -> Vec<Vec<f64>> {
        // A grid, screened by the fit: the residual surface has a local minimum per mode.
        let mut grid = Vec::new();
        for fraction in [0.5, 0.7, 0.85] {
            for frequency in [4.0, 8.0, 14.0, 24.0] {
                for damping in [0.1, 0.4] {
                    let mut start = vec![fraction, frequency, damping];
                    if self.crushing {
                        start.push(0.3);
                    }
                    if self.free_play {
                        start.push(0.005);
                    }
                    grid.push(start);
                }
            }
        }
        grid
    }

    fn augment(&self, model: &mut AugmentedModel, v: &[f64]) {
        let mut part = SecondMass::coupling(
            v[0],
            v[1],
            v[2],
            self.force_on_instrumented,
            self.crushing.then(|| v[3]),
        );
        if self.free_play {
            part.free_play_m = v[3];
        }
        blocks_mut(model, self.vehicle).second_mass = Some(part);
    }

    fn reported(&self, ctx: &Context, v: &[f64]) -> Vec<(&'static str, f64)> {
        vec![
            ("body_fraction", v[0]),
            ("frequency_hz", v[1]),
            ("damping_ratio", v[2]),
            ("body_mass_kg", v[0] * ctx.mass_of(self.vehicle)),
            (
                "force_on_instrumented_part",
                if self.force_on_instrumented { 1.0 } else { 0.0 },
            ),
            (
                "coupling_restitution",
                if self.crushing { v[3] } else { 1.0 },
            ),
            ("free_play_m", if self.free_play { v[3] } else { 0.0 }),
        ]
    }

    fn observed(&self, ctx: &Context) -> String {
        let Some(e) = ctx.evidence.vehicle(self.vehicle) else {
            return String::new();
        };
        let m = if self.vehicle == Role::Bullet {
            "M_B·|A_B|"
        } else {
            "M_T·A_T"
        };
        format!(
            "{m} is {:.0} % of IF while the force rises and {:.0} % while it falls; the largest departure, {:+.0} % of the peak force, is at {:.0} ms.",
            100.0 * e.accel_force_ratio_early,
            100.0 * e.accel_force_ratio_late,
            100.0 * e.accel_force_largest_departure,
            1e3 * e.accel_force_largest_departure_s
        )
    }

    fn confounded_without_force(&self) -> Option<&'static str> {
        Some("which part of the vehicle the bumper force loads (body or a part ahead of the accelerometer), and a changed bumper curve: without a force only the accelerometer's pattern in time shows the second mass")
    }

    fn own_size(&self, _ctx: &Context, v: &[f64]) -> Option<OwnSize> {
        Some(separately_moving_share(v[0]))
    }

    fn meaning(&self, ctx: &Context, v: &[f64]) -> String {
        let m = ctx.mass_of(self.vehicle);
        let who = self.vehicle.name();
        let rest = (1.0 - v[0]) * m;
        let coupling = if self.crushing {
            format!(
                "a crushing coupling (compression only, restitution {:.2}) at {:.1} Hz with damping ratio {:.2}",
                v[3], v[1], v[2]
            )
        } else {
            let play = if self.free_play {
                format!(" and {:.1} mm of free play", 1e3 * v[3])
            } else {
                String::new()
            };
            format!(
                "mounts at {:.1} Hz with damping ratio {:.2}{play}",
                v[1], v[2]
            )
        };
        if self.force_on_instrumented {
            format!(
                "The {who} is not one rigid mass: its instrumented body ({:.0} % of M, {:.0} kg) takes the bumper force and the remaining {:.0} kg (suspension, wheels, engine) follows through {coupling}, so the body reads more than IF/M early and less later.",
                100.0 * v[0], v[0] * m, rest
            )
        } else {
            format!(
                "The {who} is not one rigid mass: the bumper force acts on a part ahead of the accelerometer ({rest:.0} kg, e.g. engine and front structure) that is pushed by the instrumented body ({:.0} % of M, {:.0} kg) through {coupling}, so the accelerometer reads less than IF/M early and more later.",
                100.0 * v[0], v[0] * m
            )
        }
    }
}
