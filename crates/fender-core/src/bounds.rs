//! The answer check: before a run's result is reported or written, in every command and for both
//! models, it must obey the physics of a collision between two vehicles.
//!
//! - **Momentum.** The bumper force (and, in 3-D, the body contact and face friction) acts
//!   equally and oppositely on the two vehicles, so their momentum changes only by what the
//!   modelled external forces (brakes, rolling resistance, tyres) can give over the pulse.
//! - **Restitution.** A restitution between 0 and 1 puts each ΔV between the perfectly plastic
//!   and the perfectly elastic collision's: ΔV_bullet in [−2·m_T/(m_B + m_T)·v,
//!   −m_T/(m_B + m_T)·v] and ΔV_target in [m_B/(m_B + m_T)·v, 2·m_B/(m_B + m_T)·v] (a barrier:
//!   ΔV_bullet in [−2v, −v]), widened by what the external forces can give the vehicles. The
//!   lower bound of the change in relative speed (restitution 0: the vehicles no longer close
//!   when the contact ends) holds where the vehicles part as wholes
//!   ([`AnswerBounds::vehicles_part`]).
//! - **Energy.** The energy ledger closes within the model's tolerance, and the vehicles never
//!   leave with more kinetic energy than they brought.
//! - **Interpenetration.** In 3-D the bodies interpenetrate at most by the body contact's
//!   allowance.
//! - **The curve's extent.** Beyond the measured curve the force is unknown: an answer of which
//!   more than [`MAX_EXTRAPOLATED_SHARE`] of the absorbed energy comes from extending the curve
//!   is refused; a smaller extension is a warning (the model's own).
//!
//! A run that breaks a bound is an error naming the figures and the likely cause; a run outside
//! the paper's validated envelope gets the envelope's warnings ([`crate::envelope`]).

use crate::constants::STANDARD_GRAVITY_MPS2;
use crate::envelope;
use crate::error::{Error, Result};
use crate::law::BumperLaw;
use crate::limits;
use crate::model::{Collision, Resistance, Summary};
use std::path::Path;

/// The largest share of the absorbed energy an answer may take from beyond the measured curve.
/// ΔV grows as the square root of the energy, so if the force beyond the curve were off by
/// 100 % (the structure bottoms out, or breaks), a 10 % share moves ΔV by about 5 %, which the
/// paper's own agreement with its crash tests spans; a larger share makes the answer rest on an
/// unmeasured force.
pub const MAX_EXTRAPOLATED_SHARE: f64 = 0.10;

/// Momentum and energy tolerances of the exact 1-D solver: rounding error only.
const EXACT_TOLERANCE: f64 = 1e-6;

/// A contact shorter than this many steps is not resolved by a time-stepped model.
const STEPS_PER_CONTACT: f64 = 20.0;

/// What bounds one run's answer: the vehicles, what the external forces can do, and the
/// model's tolerances.
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerBounds {
    /// The model's name for messages (`1-D`, `3-D`, a diagnosis's model).
    pub model: String,
    /// Bullet mass, kg.
    pub bullet_mass_kg: f64,
    /// Target mass, kg; `None` for a rigid barrier.
    pub target_mass_kg: Option<f64>,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// The largest impulse the modelled external forces (brakes, rolling resistance, tyres) can
    /// give [bullet, target] over the pulse, N·s.
    pub external_impulse_ns: [f64; 2],
    /// The model's momentum accuracy, as a share of the bullet's momentum at first contact.
    pub momentum_tolerance: f64,
    /// The largest |energy balance error| the model's ledger may show.
    pub energy_tolerance: f64,
    /// 3-D: the deepest interpenetration of the bodies and the body contact's allowance, m.
    pub body_penetration_m: Option<(f64, f64)>,
    /// The stiffest contact the run met along the normal, N/m (for the likely cause).
    pub stiffest_contact_npm: f64,
    /// The time step that had to resolve the contact, s; `None` for the exact 1-D solver.
    pub time_step_s: Option<f64>,
    /// The deepest deformation the law was loaded to, m: the answer rests on the curve up to
    /// there (in 3-D the bumpers may go on interpenetrating after an override, the law then no
    /// longer acting).
    pub law_max_deformation_m: f64,
    /// Causes the model itself knows of (e.g. a 3-D chassis lighter than its wheels).
    pub known_causes: Vec<String>,
    /// True when the answer's end is a separation of the vehicles as wholes, so that they no
    /// longer close then (restitution ≥ 0 bounds the ΔVs). False for a model whose vehicle
    /// may still move against its own part when the bumpers part (a diagnosis's two-mass
    /// vehicle, whose second part goes on loading the body through its mount), or whose
    /// contact had not ended; the upper bounds, which the energy alone implies, hold for both.
    pub vehicles_part: bool,
}

impl AnswerBounds {
    /// The bounds of the 1-D run of `collision` with `resistance` and `law` that answered
    /// `summary`: the brakes and rolling resistance give each vehicle at most (μ + c_rr)·m·g
    /// over the pulse.
    pub fn one_d(
        collision: &Collision,
        resistance: &Resistance,
        law: &BumperLaw,
        summary: &Summary,
    ) -> AnswerBounds {
        let pulse_s = summary.pulse_duration_s;
        let impulse = |coefficient: f64, mass: f64| {
            coefficient * mass * STANDARD_GRAVITY_MPS2 * pulse_s.max(0.0)
        };
        AnswerBounds {
            model: "1-D".into(),
            bullet_mass_kg: collision.bullet_mass_kg,
            target_mass_kg: collision.target_mass_kg,
            impact_speed_mps: collision.impact_speed_mps,
            external_impulse_ns: [
                impulse(
                    resistance.bullet_brake_mu + resistance.bullet_rolling,
                    collision.bullet_mass_kg,
                ),
                impulse(
                    resistance.target_brake_mu + resistance.target_rolling,
                    collision.target_mass_kg.unwrap_or(0.0),
                ),
            ],
            momentum_tolerance: EXACT_TOLERANCE,
            energy_tolerance: EXACT_TOLERANCE,
            body_penetration_m: None,
            stiffest_contact_npm: stiffest_slope(law),
            time_step_s: None,
            law_max_deformation_m: summary.max_deformation_m,
            known_causes: Vec::new(),
            vehicles_part: true,
        }
    }
}

/// The steepest slope of the law's compression branch, N/m.
pub fn stiffest_slope(law: &BumperLaw) -> f64 {
    let c = law.compression();
    (0..c.len() - 1)
        .map(|i| c.segment_line(i).1)
        .fold(0.0, f64::max)
}

/// Checks the 1-D answer `summary` of `collision` with `resistance` and `law` (see
/// [`check_answer`]).
///
/// # Errors
///
/// As [`check_answer`].
pub fn check_1d(
    case: &Path,
    collision: &Collision,
    resistance: &Resistance,
    law: &BumperLaw,
    summary: &mut Summary,
) -> Result<()> {
    let bounds = AnswerBounds::one_d(collision, resistance, law, summary);
    check_answer(case, &bounds, law, summary)
}

/// Checks `summary`, the answer of a run of the case `case` with `law`, against `bounds`; adds
/// the validated envelope's warnings and the extension of the curve to its warnings.
///
/// # Errors
///
/// A solver error naming the broken bounds with their figures and the likely cause, or the share
/// of the energy that would lie beyond the measured curve.
pub fn check_answer(
    case: &Path,
    bounds: &AnswerBounds,
    law: &BumperLaw,
    summary: &mut Summary,
) -> Result<()> {
    check_physics(case, bounds, law, summary)?;
    check_extent(case, law, bounds.law_max_deformation_m)?;
    for warning in envelope::warnings(
        bounds.bullet_mass_kg,
        bounds.target_mass_kg,
        summary.impact_speed_mps,
        Some(bounds.law_max_deformation_m),
    ) {
        if !summary.warnings.contains(&warning) {
            summary.warnings.push(warning);
        }
    }
    Ok(())
}

/// Checks `summary`, the answer of a run of the case `case` with `law`, against the physics
/// bounds `bounds` (momentum, restitution, energy, interpenetration) alone.
///
/// # Errors
///
/// A solver error naming the broken bounds with their figures and the likely cause.
pub fn check_physics(
    case: &Path,
    bounds: &AnswerBounds,
    law: &BumperLaw,
    summary: &Summary,
) -> Result<()> {
    let broken = broken_bounds(bounds, summary);
    if broken.is_empty() {
        return Ok(());
    }
    Err(Error::Solver(format!(
        "{}: the {} answer breaks physics: {}; likely cause: {}; nothing written",
        case.display(),
        bounds.model,
        broken.join("; "),
        likely_cause(bounds, law)
    )))
}

/// Refuses a maximum deformation whose energy comes by more than [`MAX_EXTRAPOLATED_SHARE`] from
/// beyond the measured compression curve.
///
/// # Errors
///
/// A solver error naming the deformation, the curve's extent and the share.
pub fn check_extent(case: &Path, law: &BumperLaw, max_deformation_m: f64) -> Result<()> {
    let share = extrapolated_share(law, max_deformation_m);
    if share <= MAX_EXTRAPOLATED_SHARE {
        return Ok(());
    }
    Err(Error::Solver(format!(
        "{}: the maximum deformation {:.1} mm lies beyond the measured curve, which ends at \
         {:.1} mm: {:.0} % of the absorbed energy would come from extending its last segment, \
         more than the {:.0} % an answer may rest on (beyond the measurement the force is \
         unknown: the structure may bottom out or break); measure the curve further, or check \
         the masses, the speed or --max-deformation",
        case.display(),
        max_deformation_m * 1e3,
        law.compression().last_deformation() * 1e3,
        share * 1e2,
        MAX_EXTRAPOLATED_SHARE * 1e2
    )))
}

/// The share of the compression work up to `max_deformation_m` that lies beyond the measured
/// curve (0 within it).
pub fn extrapolated_share(law: &BumperLaw, max_deformation_m: f64) -> f64 {
    let c = law.compression();
    if !(max_deformation_m > c.last_deformation()) {
        return 0.0;
    }
    let total = c.work(max_deformation_m);
    if total > 0.0 {
        (total - c.total_work()) / total
    } else {
        1.0
    }
}

/// Each bound the answer breaks, with its figures.
fn broken_bounds(b: &AnswerBounds, s: &Summary) -> Vec<String> {
    let mut broken = Vec::new();
    if let Err(problem) = limits::IMPACT_SPEED_MPS.check(s.impact_speed_mps) {
        broken.push(format!("the impact speed {problem}"));
    }
    let v = b.impact_speed_mps;
    let m_b = b.bullet_mass_kg;
    let slack = b.momentum_tolerance * m_b * v;
    let [j_b, j_t] = b.external_impulse_ns;
    let (dv_b, dv_t) = (s.delta_v_bullet_mps, s.delta_v_target_mps);
    let mut within = |what: &str, dv: f64, low: f64, high: f64| {
        if !(dv >= low && dv <= high) {
            broken.push(format!(
                "ΔV of the {what} {dv:.4} m/s lies outside [{low:.4}, {high:.4}] m/s, what a \
                 restitution between 0 and 1 and the external forces allow"
            ));
        }
    };
    // The external impulses change the relative speed S = ΔV_T − ΔV_B by at most x. At the end
    // of the contact the vehicles no longer close (restitution 0: S ≥ v − x), and the bumper
    // force pushes them apart by at most the closing speed again (restitution 1: S ≤ 2v + x).
    // Where the vehicles need not part as wholes when the contact ends, only the upper bound,
    // which the energy alone implies, applies: S ≥ −x (the contact only pushes apart).
    // Momentum gives the rest: m_B·ΔV_B + m_T·ΔV_T = P, with |P| ≤ J. A braked target thus
    // hands its brakes' impulse to the bullet through the bumpers.
    let (j, x_b) = (j_b + j_t + slack, (j_b + slack) / m_b);
    let parted = if b.vehicles_part { v } else { 0.0 };
    match b.target_mass_kg {
        Some(m_t) => {
            let total = m_b + m_t;
            let x = x_b + (j_t + slack) / m_t;
            let (s_min, s_max) = (parted - x, 2.0 * v + x);
            within(
                "bullet",
                dv_b,
                (-j - m_t * s_max) / total,
                (j - m_t * s_min) / total,
            );
            within(
                "target",
                dv_t,
                (-j + m_b * s_min) / total,
                (j + m_b * s_max) / total,
            );
            let change = m_b * dv_b + m_t * dv_t;
            if !(change.abs() <= j) {
                broken.push(format!(
                    "the momentum of the two vehicles changes by {change:.4} N·s, more than the \
                     brakes, rolling resistance and tyres can explain ({j:.4} N·s of {:.4} N·s \
                     at first contact)",
                    m_b * v
                ));
            }
        }
        None => within("bullet", dv_b, -2.0 * v - x_b, x_b - parted),
    }
    if let Some(e) = s.energy_balance_error {
        if !(e.abs() <= b.energy_tolerance) {
            broken.push(format!(
                "the energy balance error {:.4} % exceeds the model's {:.4} %",
                e * 1e2,
                b.energy_tolerance * 1e2
            ));
        }
    }
    if let Some(ledger) = &s.energy {
        let brought = ledger.initial_kinetic_j;
        if !(ledger.final_kinetic_j <= brought * (1.0 + b.energy_tolerance)) {
            broken.push(format!(
                "the vehicles leave with {:.4} J of kinetic energy, more than the {brought:.4} J \
                 they brought",
                ledger.final_kinetic_j
            ));
        }
    }
    if let Some((depth, allowance)) = b.body_penetration_m {
        if !(depth <= allowance) {
            broken.push(format!(
                "the bodies interpenetrate by {:.1} mm, beyond the body contact's allowance of \
                 {:.1} mm",
                depth * 1e3,
                allowance * 1e3
            ));
        }
    }
    broken
}

/// The likely cause of a broken bound, in words.
fn likely_cause(b: &AnswerBounds, law: &BumperLaw) -> String {
    if let Some(cause) = b.known_causes.first() {
        return cause.clone();
    }
    let lighter = b
        .target_mass_kg
        .map_or(b.bullet_mass_kg, |m| m.min(b.bullet_mass_kg));
    let reduced = b.target_mass_kg.map_or(b.bullet_mass_kg, |m| {
        m * b.bullet_mass_kg / (m + b.bullet_mass_kg)
    });
    let contact_s = std::f64::consts::PI * (reduced / b.stiffest_contact_npm).sqrt();
    let against = format!(
        "{} kg against a {:.0} kN curve",
        readable_mass(lighter),
        law.compression().max_force() / 1e3
    );
    match b.time_step_s {
        Some(step) if !(contact_s >= STEPS_PER_CONTACT * step) => format!(
            "{against}: the contact lasts about {:.3} ms, {:.1} steps of {:.2} ms, and the step \
             cannot resolve the contact",
            contact_s * 1e3,
            contact_s / step,
            step * 1e3
        ),
        Some(_) => {
            "the 3-D world did not follow the contact (check the vehicles' masses, URDFs, offsets \
             and coefficients)"
                .to_string()
        }
        None if !(contact_s >= 1e-6) => format!(
            "{against}: the contact lasts about {contact_s:.1e} s, too short for floating point \
             to resolve (check the curve's deformation unit: metres)"
        ),
        None => "the case lies outside what the model can compute (check its masses, speed and \
                 curve)"
            .to_string(),
    }
}

/// A mass as written in messages: whole kilograms, or three significant digits below 10 kg.
fn readable_mass(kg: f64) -> String {
    if kg >= 10.0 {
        format!("{kg:.0}")
    } else {
        format!("{kg:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{PiecewiseLinear, ReboundRule};
    use crate::model::{simulate, SimOptions};

    fn law() -> BumperLaw {
        let c = PiecewiseLinear::new(&[(0.0, 0.0), (0.05, 40e3), (0.1, 76e3)]).unwrap();
        BumperLaw::new(c, None, ReboundRule::RestitutionLine { restitution: 0.5 }).unwrap()
    }

    fn collision() -> Collision {
        Collision {
            bullet_mass_kg: 1500.0,
            target_mass_kg: Some(1200.0),
            impact_speed_mps: 2.0,
        }
    }

    #[test]
    fn an_exact_run_passes_and_each_broken_bound_is_named_with_its_figures() {
        let (c, law) = (collision(), law());
        let mut s = simulate(&c, &law, &SimOptions::default()).unwrap().summary;
        let case = Path::new("c.toml");
        check_1d(case, &c, &Resistance::default(), &law, &mut s.clone()).unwrap();
        s.delta_v_target_mps += 1.0;
        let e = check_1d(case, &c, &Resistance::default(), &law, &mut s)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("c.toml: the 1-D answer breaks physics"),
            "{e}"
        );
        assert!(
            e.contains("ΔV of the target") && e.contains("momentum"),
            "{e}"
        );
        assert!(!e.contains("ΔV of the bullet"), "{e}");
    }

    #[test]
    fn vehicles_that_still_close_when_the_contact_ends_break_the_restitution_0_bound() {
        // Both ΔVs halved keep the momentum, but the vehicles would still close at the end:
        // restitution −0.25, below the perfectly plastic collision.
        let (c, law) = (collision(), law());
        let exact = simulate(&c, &law, &SimOptions::default()).unwrap().summary;
        let mut s = exact.clone();
        s.delta_v_bullet_mps *= 0.5;
        s.delta_v_target_mps *= 0.5;
        let case = Path::new("c.toml");
        let e = check_1d(case, &c, &Resistance::default(), &law, &mut s.clone())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("ΔV of the bullet") && e.contains("ΔV of the target"),
            "{e}"
        );
        assert!(!e.contains("momentum"), "{e}");
        let mut bounds = AnswerBounds::one_d(&c, &Resistance::default(), &law, &s);
        bounds.vehicles_part = false;
        check_answer(case, &bounds, &law, &mut s).unwrap();
        // A barrier: the bullet must at least stop.
        let barrier = Collision {
            target_mass_kg: None,
            ..collision()
        };
        let mut s = simulate(&barrier, &law, &SimOptions::default())
            .unwrap()
            .summary;
        check_1d(case, &barrier, &Resistance::default(), &law, &mut s.clone()).unwrap();
        s.delta_v_bullet_mps = -0.9 * barrier.impact_speed_mps;
        let e = check_1d(case, &barrier, &Resistance::default(), &law, &mut s)
            .unwrap_err()
            .to_string();
        assert!(e.contains("ΔV of the bullet -1.8000 m/s"), "{e}");
    }

    #[test]
    fn braking_widens_the_momentum_bound_by_its_impulse_only() {
        let (c, law) = (collision(), law());
        let mut s = simulate(&c, &law, &SimOptions::default()).unwrap().summary;
        let braked = Resistance {
            target_brake_mu: 0.8,
            ..Resistance::default()
        };
        let pulse = s.pulse_duration_s;
        let impulse = 0.8 * 1200.0 * STANDARD_GRAVITY_MPS2 * pulse;
        s.delta_v_target_mps -= 0.9 * impulse / 1200.0;
        check_1d(Path::new("c"), &c, &braked, &law, &mut s.clone()).unwrap();
        assert!(check_1d(Path::new("c"), &c, &Resistance::default(), &law, &mut s).is_err());
    }

    #[test]
    fn energy_beyond_the_curve_is_refused_above_its_share_and_the_envelope_warns() {
        let law = law();
        assert_eq!(extrapolated_share(&law, 0.08), 0.0);
        assert!(check_extent(Path::new("c"), &law, 0.104).is_ok());
        let e = check_extent(Path::new("c"), &law, 2.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("2000.0 mm") && e.contains("100.0 mm"), "{e}");
        let c = collision().at_speed(31.5);
        let mut s = simulate(&c, &law, &SimOptions::default()).unwrap().summary;
        let e = check_1d(Path::new("c"), &c, &Resistance::default(), &law, &mut s);
        assert!(e
            .unwrap_err()
            .to_string()
            .contains("beyond the measured curve"));
    }
}
