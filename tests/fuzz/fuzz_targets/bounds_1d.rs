//! Fuzz target: the 1-D model on random valid cases (masses 1 kg to 100 t, speeds 1 mm/s to
//! 100 m/s, any restitution, brakes, rolling resistance, curves of up to 16 points). The exact
//! solver's answer must pass fender's answer check (only an answer resting on the curve's
//! extension may be refused), and every accepted answer must obey the physics bounds as
//! `valid_case` states them on its own.
#![no_main]

#[path = "valid_case/mod.rs"]
mod valid_case;

use fender_core::bounds::check_1d;
use fender_core::model::{simulate_with_resistance, Collision, Resistance, SimOptions};
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use valid_case::{assert_physical, Draw, Slack};

fuzz_target!(|draw: Draw| {
    let Some(c) = draw.case(100.0) else {
        return;
    };
    let collision = Collision::from_case(&c.case);
    let resistance = Resistance::from_case(&c.case);
    let options = SimOptions {
        sample_dt_s: 1e-2,
        duration_s: None,
    };
    let Ok(mut sim) = simulate_with_resistance(&collision, &resistance, &c.law, &options) else {
        return;
    };
    let s = &mut sim.summary;
    match check_1d(Path::new("fuzz.toml"), &collision, &resistance, &c.law, s) {
        Ok(()) => {
            let wheels = (resistance.bullet_brake_mu + resistance.bullet_rolling)
                .max(resistance.target_brake_mu + resistance.target_rolling);
            let masses = (collision.bullet_mass_kg, collision.target_mass_kg);
            let slack = Slack {
                momentum: 1e-6,
                energy: 1e-6,
            };
            assert_physical(&c, s, masses, wheels, &slack);
        }
        Err(e) => {
            let e = e.to_string();
            assert!(
                e.contains("beyond the measured curve"),
                "the exact 1-D solver broke a physics bound on a valid case: {e}\n{}",
                c.text
            );
        }
    }
});
