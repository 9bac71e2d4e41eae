//! The paper's 1-D model: two rigid masses (or one and a rigid barrier) joined by the bumper law,
//! solved exactly piece by piece ([`super::piecewise`]), with optional braking and rolling
//! resistance. On each linear piece of the law the relative motion has a closed form, so the
//! maximum deformation, the separation and every kink are located exactly; there is no
//! integration step to converge. This module turns the pieces into the summary, the energy
//! ledger and the sampled trace.

use super::collision::Collision;
use super::energy::EnergyLedger;
use super::piecewise::{solve, Bodies, Piece, Solution, MAX_PIECES_AFTER_CONTACT};
use super::resistance::Resistance;
use super::summary::{FirstContact, Summary};
use crate::error::Result;
use crate::law::BumperLaw;
use crate::trace::{names, Trace};

/// Output sampling and length of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Trace sampling interval, s (default 0.2 ms, the paper's 5 kHz).
    pub sample_dt_s: f64,
    /// Trace length, s; `None` for max(0.3 s, 1.5 × pulse duration).
    pub duration_s: Option<f64>,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            sample_dt_s: 2e-4,
            duration_s: None,
        }
    }
}

/// The result of a 1-D simulation: summary, sampled trace and the exact pieces.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Headline results.
    pub summary: Summary,
    /// Positions, velocities, accelerations, force and deformation at the sampling rate.
    pub trace: Trace,
    /// The exact piecewise solution, from first contact to the end of the trace.
    pub pieces: Vec<Piece>,
}

/// Runs the paper's model for `collision` with `law`: no braking, free rolling.
///
/// A case and its curve, served from memory by the input registry (a program ships its files
/// the same way), simulated; the exact solution returns the case's restitution and conserves
/// momentum:
///
/// ```
/// use fender_core::model::{simulate, Collision, SimOptions};
/// use fender_core::{shipped_path, Case, Inputs, ShippedFiles};
///
/// const FILES: ShippedFiles = ShippedFiles(&[
///     (
///         "case.toml",
///         "[bullet]\nmass_kg = 1500\nimpact_speed_mps = 2.0\n\
///          [target]\nmass_kg = 1200\n\
///          [bumper_system]\ncurve = \"curve.csv\"\nrestitution = 0.5\n",
///     ),
///     ("curve.csv", "deformation_m,force_n\n0,0\n0.05,40000\n0.15,90000\n"),
/// ]);
/// let inputs = Inputs::with_shipped(FILES);
/// let case = Case::load(&inputs, &shipped_path("case.toml"))?;
/// let law = case.law_with(&inputs, None)?;
/// let collision = Collision::from_case(&case);
/// let s = simulate(&collision, &law, &SimOptions::default())?.summary;
/// assert!((s.restitution - 0.5).abs() < 1e-9);
/// assert!((1500.0 * s.delta_v_bullet_mps + 1200.0 * s.delta_v_target_mps).abs() < 1e-6);
/// assert!(s.max_deformation_m > 0.0 && s.max_deformation_m < 0.15);
/// # Ok::<(), fender_core::Error>(())
/// ```
///
/// # Errors
///
/// A solver error when the exact solution cannot be followed to its end: the force is zero
/// beyond the curve so compression never stops, or the bumpers neither separate nor come to
/// rest within the solver's time limit.
pub fn simulate(
    collision: &Collision,
    law: &BumperLaw,
    options: &SimOptions,
) -> Result<Simulation> {
    simulate_with_resistance(collision, &Resistance::default(), law, options)
}

/// Runs the 1-D model for `collision` with `law`, the vehicles braked and rolling as
/// `resistance` says.
///
/// # Errors
///
/// As [`simulate`].
pub fn simulate_with_resistance(
    collision: &Collision,
    resistance: &Resistance,
    law: &BumperLaw,
    options: &SimOptions,
) -> Result<Simulation> {
    let solution = solve(&bodies(collision), law, resistance, |t_end| {
        trace_duration(options, t_end)
    })?;
    let summary = summarise(collision, law, &solution);
    let duration = trace_duration(options, solution.contact_end_s)
        .min(solution.followed_to_s.unwrap_or(f64::INFINITY));
    let trace = sample(collision, &solution.pieces, options.sample_dt_s, duration);
    Ok(Simulation {
        summary,
        trace,
        pieces: solution.pieces,
    })
}

/// The summary alone (no trace, no motion after the contact): what an inverse solve iterates on.
///
/// # Errors
///
/// As [`simulate`].
pub fn summarise_contact(
    collision: &Collision,
    resistance: &Resistance,
    law: &BumperLaw,
) -> Result<Summary> {
    let solution = solve(&bodies(collision), law, resistance, |t_end| t_end)?;
    Ok(summarise(collision, law, &solution))
}

fn bodies(collision: &Collision) -> Bodies {
    Bodies {
        bullet_mass_kg: collision.bullet_mass_kg,
        target_mass_kg: collision.target_mass_kg,
        impact_speed_mps: collision.impact_speed_mps,
    }
}

fn trace_duration(options: &SimOptions, contact_end_s: f64) -> f64 {
    options.duration_s.unwrap_or((1.5 * contact_end_s).max(0.3))
}

/// Headline results and the energy ledger of the first contact.
fn summarise(collision: &Collision, law: &BumperLaw, solution: &Solution) -> Summary {
    let (m_b, m_t) = (collision.bullet_mass_kg, collision.target_mass_kg);
    let v_impact = collision.impact_speed_mps;
    let contact = &solution.pieces[..solution.contact_pieces.max(1)];
    let first = &contact[0];
    let (mut d_max, mut t_max) = (0.0f64, 0.0);
    let (mut peak_force, mut t_peak) = (first.force(0.0), 0.0);
    let (mut peak_a_b, mut peak_a_t) = (0.0f64, 0.0f64);
    let mut ledger = EnergyLedger {
        initial_kinetic_j: 0.5 * m_b * v_impact * v_impact,
        ..EnergyLedger::default()
    };
    for piece in contact {
        let end_force = piece.force(piece.chi1_m);
        if piece.chi1_m > d_max {
            (d_max, t_max) = (piece.chi1_m, piece.t1_s);
        }
        if end_force > peak_force {
            (peak_force, t_peak) = (end_force, piece.t1_s);
        }
        for chi in [piece.motion.chi0_m, piece.chi1_m] {
            let (a_b, a_t) = piece.accelerations(chi, m_b, m_t);
            peak_a_b = peak_a_b.max(a_b.abs());
            peak_a_t = peak_a_t.max(a_t.abs());
        }
        let work = piece.law_work();
        ledger.absorbed_by_law_j += work.max(0.0);
        ledger.returned_by_law_j += (-work).max(0.0);
        ledger.tyre_j += piece.tyre_work(m_b, m_t);
    }
    let end = contact.last().expect("at least one piece").end;
    ledger.final_kinetic_bullet_j = 0.5 * m_b * end.v_bullet_mps * end.v_bullet_mps;
    ledger.final_kinetic_target_j = m_t.map_or(0.0, |m| 0.5 * m * end.v_target_mps.powi(2));
    ledger.final_kinetic_j = ledger.final_kinetic_bullet_j + ledger.final_kinetic_target_j;
    ledger.final_translational_j = ledger.final_kinetic_j;
    let pulse = solution.contact_end_s;
    let mut warnings: Vec<String> = law.range_warning(d_max).into_iter().collect();
    if solution.rest_in_contact {
        warnings.push(format!(
            "the vehicles came to rest at {pulse:.4} s with the bumpers still touching; the pulse ends there"
        ));
    }
    if let Some(t) = solution.second_contact_s {
        warnings.push(format!(
            "the bullet strikes the target again at {t:.4} s (the target is braked harder); the summary describes the first contact"
        ));
    }
    if let Some(t) = solution.followed_to_s {
        warnings.push(format!(
            "the motion after the first contact is followed to {t:.4} s only: the bullet strikes \
             the target again and again, ever more softly, and after {MAX_PIECES_AFTER_CONTACT} \
             pieces of exact motion the trace ends there"
        ));
    }
    Summary::of_first_contact(
        law,
        FirstContact {
            model: "1d",
            impact_speed_mps: v_impact,
            barrier: m_t.is_none(),
            initial_velocity_mps: [v_impact, 0.0],
            separation_velocity_mps: [end.v_bullet_mps, end.v_target_mps],
            pulse_duration_s: pulse,
            max_deformation_m: d_max,
            common_velocity_time_s: t_max,
            force_at_max_deformation_n: law.compression().force(d_max),
            peak_force_n: peak_force,
            time_to_peak_force_s: t_peak,
            peak_accel_mps2: [peak_a_b, peak_a_t],
            law_scale: 1.0,
            energy_available_eq6_j: collision.energy_available(),
            ledger,
            warnings,
        },
    )
}

/// Samples the exact solution into a trace of both vehicles' motion.
fn sample(collision: &Collision, pieces: &[Piece], dt: f64, duration: f64) -> Trace {
    let n = (duration / dt).round() as usize + 1;
    let (m_b, m_t) = (collision.bullet_mass_kg, collision.target_mass_kg);
    let mut columns: [Vec<f64>; 8] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut k = 0;
    for i in 0..n {
        let t = i as f64 * dt;
        while k + 1 < pieces.len() && pieces[k].t1_s <= t {
            k += 1;
        }
        let piece = &pieces[k];
        let (chi, kin) = piece.state_at(t);
        let force = piece.force(chi);
        let (a_b, a_t) = piece.accelerations(chi, m_b, m_t);
        for (col, value) in columns.iter_mut().zip([
            kin.x_bullet_m,
            kin.x_target_m,
            kin.v_bullet_mps,
            kin.v_target_mps,
            a_b,
            a_t,
            force,
            chi,
        ]) {
            col.push(value);
        }
    }
    let [x_b, x_t, v_b, v_t, a_b, a_t, force, chi] = columns;
    let mut trace = Trace::new(0.0, dt);
    trace.set_channel(names::BULLET_POSITION, "m", x_b);
    trace.set_channel(names::TARGET_POSITION, "m", x_t);
    trace.set_channel(names::BULLET_VELOCITY, "m/s", v_b);
    trace.set_channel(names::TARGET_VELOCITY, "m/s", v_t);
    trace.set_channel(names::BULLET_ACCEL, "m/s^2", a_b);
    trace.set_channel(names::TARGET_ACCEL, "m/s^2", a_t);
    trace.set_channel(names::CONTACT_FORCE, "N", force);
    trace.set_channel(names::DEFORMATION, "m", chi);
    trace
}
