//! The candidate library: one module per effect, each behind [`super::effect::Effect`].

mod fracture;
mod mass_error;
pub(crate) mod no_effect;
mod rate_dependence;
mod sensor_bias;
mod sprung_mass;
mod tire_forces;

use super::effect::{instrumented_vehicles, Effect};
use super::observation::Observation;

/// Every candidate for this recording: the law's effects once, the per-vehicle effects for
/// each instrumented vehicle.
pub fn library(obs: &Observation) -> Vec<Box<dyn Effect>> {
    let mut all: Vec<Box<dyn Effect>> = vec![
        Box::new(rate_dependence::RateDependence),
        Box::new(fracture::Fracture),
    ];
    for vehicle in instrumented_vehicles(obs) {
        for force_on_instrumented in [true, false] {
            for crushing in [false, true] {
                all.push(Box::new(sprung_mass::SprungMass {
                    vehicle,
                    force_on_instrumented,
                    crushing,
                }));
            }
        }
        all.push(Box::new(tire_forces::TireForces { vehicle }));
        all.push(Box::new(mass_error::MassError { vehicle }));
        all.push(Box::new(sensor_bias::SensorBias { vehicle }));
    }
    all
}
