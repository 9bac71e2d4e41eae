//! The candidate library: one module per effect, each behind the `Effect` trait.

mod engine_stack;
mod fracture;
mod mass_error;
pub(crate) mod no_effect;
mod rate_dependence;
mod sensor_bias;
mod sprung_mass;
mod tire_forces;

use super::effect::{instrumented_vehicles, Effect};
use super::observation::Observation;
use fender_core::Role;

/// Every registered effect: the law's effects once, the per-vehicle effects for each
/// instrumented vehicle.
pub fn catalogue(obs: &Observation) -> Vec<Box<dyn Effect>> {
    let mut all: Vec<Box<dyn Effect>> = vec![
        Box::new(rate_dependence::RateDependence { power: false }),
        Box::new(rate_dependence::RateDependence { power: true }),
        Box::new(fracture::Fracture { shed: false }),
        Box::new(fracture::Fracture { shed: true }),
    ];
    for vehicle in instrumented_vehicles(obs) {
        // (force on the instrumented part, crushing coupling, mount with free play)
        for (force_on_instrumented, crushing, free_play) in [
            (true, false, false),
            (true, true, false),
            (false, false, false),
            (false, true, false),
            (true, false, true),
        ] {
            all.push(Box::new(sprung_mass::SprungMass {
                vehicle,
                force_on_instrumented,
                crushing,
                free_play,
            }));
        }
        all.push(Box::new(engine_stack::EngineStack { vehicle }));
        all.push(Box::new(tire_forces::TireForces {
            vehicle,
            building: false,
        }));
        // Only the bullet's driver brakes into the crash.
        if vehicle == Role::Bullet {
            all.push(Box::new(tire_forces::TireForces {
                vehicle,
                building: true,
            }));
        }
        all.push(Box::new(mass_error::MassError { vehicle }));
        all.push(Box::new(sensor_bias::SensorBias { vehicle }));
    }
    all
}

/// The candidates for this recording: the entries of [`catalogue`] that apply to it.
pub fn library(obs: &Observation) -> Vec<Box<dyn Effect>> {
    catalogue(obs)
        .into_iter()
        .filter(|e| e.applies(obs))
        .collect()
}
