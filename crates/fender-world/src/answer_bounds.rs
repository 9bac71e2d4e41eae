//! The 3-D answer's physics bounds ([`fender_core::bounds`]), checked after every 3-D run: what
//! the tyres, brakes and rolling resistance can give each vehicle over the pulse, the 3-D
//! world's tolerances, and the body contact's allowance for interpenetration.

use super::crash_run::{simulate_3d, Crash3d, Options3d, Simulation3d};
use super::crash_steps::BODY_STIFFNESS_NPM;
use super::crash_world::Suspension;
use super::orientation::OrientationRule;
use super::vehicle::Vehicle;
use fender_core::bounds::{check_answer, stiffest_slope, AnswerBounds};
use fender_core::law::BumperLaw;
use fender_core::Result;
use fender_core::STANDARD_GRAVITY_MPS2;

/// The 3-D world's momentum accuracy, as a share of the bullet's momentum at first contact: its
/// ΔVs agree with the exact 1-D solution within 0.003 % in the 1-D-equivalent configuration
/// (docs/3d.md), and the world applies every force between the vehicles equally and oppositely.
pub const MOMENTUM_TOLERANCE: f64 = 0.01;
/// The largest |energy balance error| of a 3-D run: the ledger closes within 0.5 % on every
/// paper case in both worlds, and rapier's position correction is held below 1 % (docs/3d.md).
pub const ENERGY_TOLERANCE: f64 = 0.01;

/// The most the body contact may let the bodies overlap beyond the bumpers' depths. It is a stop
/// that keeps the vehicles from passing through each other (1 kJ is stopped within 1 cm), not a
/// crush model: an answer in which the bodies overlap further rests on its stiffness, not on
/// the measured curve.
pub const MAX_BODY_OVERLAP_M: f64 = 0.1;

/// Runs `crash` ([`simulate_3d`]) and checks its answer against the physics bounds.
///
/// # Errors
///
/// As [`simulate_3d`], or a solver error naming the broken bounds ([`check_answer`]).
pub fn simulate_3d_checked(
    crash: &Crash3d,
    law: &BumperLaw,
    rule: &OrientationRule,
    options: &Options3d,
) -> Result<Simulation3d> {
    let mut sim = simulate_3d(crash, law, rule, options)?;
    let bounds = bounds_3d(crash, law, options, &sim);
    check_answer(&crash.case, &bounds, law, &mut sim.summary)?;
    Ok(sim)
}

/// The bounds of the 3-D run `sim` of `crash` with `law` and `options`.
///
/// Each vehicle's external impulse over the pulse T is at most: the brakes and rolling
/// resistance, (μ + c_rr)·m·g·T (fender applies them from the static load); the tyres'
/// friction that spins the free-rolling wheels up or down with the body, Σ I/r² · |ΔV|, but no
/// more than the tyres' Coulomb limit μ_tyre·m·g·T (sprung); and, for wheels the options lock against spin, sliding friction on at most both
/// vehicles' weight, μ_tyre·(m + m_other)·g·T. The body contact stops the closing energy E
/// within √(2E/k) beyond the bumpers' depth, so the bodies interpenetrate at most by the two
/// bumpers' depths plus that, and never by more than [`MAX_BODY_OVERLAP_M`] beyond them.
pub fn bounds_3d(
    crash: &Crash3d,
    law: &BumperLaw,
    options: &Options3d,
    sim: &Simulation3d,
) -> AnswerBounds {
    let s = &sim.summary;
    let pulse = s.pulse_duration_s.max(0.0);
    let sprung = options.world.suspension == Suspension::Sprung;
    let m_b = crash.bullet.total_mass_kg();
    let m_t = crash.target.as_ref().map(Vehicle::total_mass_kg);
    let impulse = |vehicle: &Vehicle, index: usize, delta_v: f64, locked_wheels: bool| {
        let d = &crash.drivetrains[index];
        let mass = vehicle.total_mass_kg();
        let weight_both = (m_b + m_t.unwrap_or(m_b)) * STANDARD_GRAVITY_MPS2;
        let resistance = (d.brake_mu + d.rolling_resistance) * mass * STANDARD_GRAVITY_MPS2;
        // The ground spins the wheels up or down through the tyres' friction, which carries at
        // most the tyre's coefficient times the vehicle's weight.
        let spin = if sprung {
            (wheel_spin_mass(vehicle) * delta_v.abs())
                .min(options.world.tyre_friction * mass * STANDARD_GRAVITY_MPS2 * pulse)
        } else {
            0.0
        };
        let sliding = if sprung && locked_wheels {
            options.world.tyre_friction * weight_both
        } else {
            0.0
        };
        (resistance + sliding) * pulse + spin
    };
    let external = [
        impulse(
            &crash.bullet,
            0,
            s.delta_v_bullet_mps,
            options.world.bullet_braked,
        ),
        crash.target.as_ref().map_or(0.0, |t| {
            impulse(t, 1, s.delta_v_target_mps, options.world.target_braked)
        }),
    ];
    let depth = |v: &Vehicle, front: bool| {
        let bumper = if front {
            &v.front_bumper
        } else {
            &v.rear_bumper
        };
        2.0 * bumper.shape.half_extents_m[0]
    };
    let closing_energy = 0.5 * m_b * crash.impact_speed_mps.powi(2);
    let allowance = depth(&crash.bullet, true)
        + crash.target.as_ref().map_or(0.0, |t| depth(t, false))
        + (2.0 * closing_energy / BODY_STIFFNESS_NPM)
            .sqrt()
            .min(MAX_BODY_OVERLAP_M);
    let penetration = sim.results.max_body_penetration_m;
    let stiffest = if penetration > 0.0 {
        stiffest_slope(law).max(BODY_STIFFNESS_NPM)
    } else {
        stiffest_slope(law)
    };
    AnswerBounds {
        model: "3-D".into(),
        bullet_mass_kg: m_b,
        target_mass_kg: m_t,
        impact_speed_mps: crash.impact_speed_mps,
        external_impulse_ns: external,
        momentum_tolerance: MOMENTUM_TOLERANCE,
        energy_tolerance: ENERGY_TOLERANCE,
        body_penetration_m: Some((penetration, allowance)),
        stiffest_contact_npm: stiffest,
        time_step_s: Some(options.world.step_s),
        law_max_deformation_m: sim.law_max_deformation_m,
        known_causes: [
            ("bullet", Some(&crash.bullet)),
            ("target", crash.target.as_ref()),
        ]
        .into_iter()
        .filter_map(|(name, v)| chassis_note(name, v?))
        .collect(),
        // The wheels are held to the chassis along the travel; the bodies part at separation.
        vehicles_part: true,
    }
}

/// The translating mass equivalent of a vehicle's wheel spin, Σ I_spin / r², kg.
fn wheel_spin_mass(vehicle: &Vehicle) -> f64 {
    vehicle
        .wheels
        .iter()
        .map(|w| w.inertia_kgm2.iter().copied().fold(0.0, f64::max) / (w.radius_m * w.radius_m))
        .sum()
}

/// A note when the vehicle's chassis is lighter than its wheels: the case's mass is below what
/// the 3-D vehicle can carry.
fn chassis_note(name: &str, v: &Vehicle) -> Option<String> {
    let wheels: f64 = v.wheels.iter().map(|w| w.mass_kg).sum();
    (v.chassis_mass_kg < wheels).then(|| {
        format!(
            "the {name}'s 3-D chassis ({:.2} kg) is lighter than its wheels ({wheels:.0} kg): the \
             case's mass is below what the vehicle {} can carry, and the step cannot resolve it",
            v.chassis_mass_kg,
            v.source.display()
        )
    })
}
