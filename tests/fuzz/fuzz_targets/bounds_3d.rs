//! Fuzz target: the 3-D model on random valid cases (as `bounds_1d`, with bumper offsets, face
//! friction, sprung or locked wheels, the shipped vehicles scaled to the masses). A run may be
//! refused by fender's answer check (a time-stepped world cannot resolve every valid case), but
//! every answer it accepts must obey the physics bounds as `valid_case` states them on its own,
//! and the bodies may not pass through each other.
#![no_main]

#[path = "valid_case/mod.rs"]
mod valid_case;

use fender_core::Inputs;
use fender_world::{simulate_3d_checked, Crash3d, Options3d, OrientationRule, Suspension};
use libfuzzer_sys::fuzz_target;
use valid_case::{assert_physical, Draw, Slack};

/// The tyre-ground friction of the sprung world (`WorldOptions::default`).
const TYRE_FRICTION: f64 = 0.9;

fuzz_target!(|input: (Draw, bool)| {
    let (draw, sprung) = input;
    let Some(c) = draw.case(100.0) else {
        return;
    };
    let inputs = Inputs::new();
    let (Ok(crash), Ok(rule)) = (
        Crash3d::from_case(&inputs, &c.case),
        OrientationRule::for_case(&inputs, &c.case),
    ) else {
        return;
    };
    let mut options = Options3d {
        sample_dt_s: 1e-2,
        duration_s: Some(0.0),
        ..Options3d::default()
    };
    if !sprung {
        options.world.suspension = Suspension::Locked;
    }
    let Ok(sim) = simulate_3d_checked(&crash, &c.law, &rule, &options) else {
        return;
    };
    let applied = crash
        .drivetrains
        .iter()
        .map(|d| d.brake_mu + d.rolling_resistance)
        .fold(0.0, f64::max);
    let wheels = applied + if sprung { TYRE_FRICTION } else { 0.0 };
    let masses = (
        crash.bullet.total_mass_kg(),
        crash.target.as_ref().map(|t| t.total_mass_kg()),
    );
    let slack = Slack {
        momentum: 0.01,
        energy: 0.01,
    };
    assert_physical(&c, &sim.summary, masses, wheels, &slack);
    assert!(
        sim.results.max_body_penetration_m < 1.0,
        "the bodies interpenetrate by {} m\n{}",
        sim.results.max_body_penetration_m,
        c.text
    );
});
