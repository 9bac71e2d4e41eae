//! Shared by the model targets: a random case that fender's readers accept (masses, speed,
//! restitution, a curve, brakes, rolling resistance, face friction, offsets), and the physics
//! bounds an accepted answer must obey, stated here on their own (not through
//! `fender_core::bounds`), so that the targets check the answer check too.

use arbitrary::Arbitrary;
use fender_core::law::{BumperLaw, QsMeasurement};
use fender_core::model::Summary;
use fender_core::{Case, STANDARD_GRAVITY_MPS2};
use std::path::Path;

/// A fraction in [0, 1] from 16 bits.
pub fn unit(x: u16) -> f64 {
    f64::from(x) / f64::from(u16::MAX)
}

/// A value spread over [lo, hi] on a log scale, reaching both ends.
pub fn log_between(x: u16, lo: f64, hi: f64) -> f64 {
    lo * (hi / lo).powf(unit(x))
}

/// The fuzzer's raw draw of one case.
#[derive(Debug, Arbitrary)]
pub struct Draw {
    bullet_mass: u16,
    /// `None`: a rigid barrier.
    target_mass: Option<u16>,
    speed: u16,
    restitution: u16,
    brakes: Option<(u16, u16, u16, u16)>,
    face_friction: Option<u16>,
    offsets: Option<(i16, i16)>,
    /// Curve steps: (deformation step, force) fractions.
    curve: Vec<(u16, u16)>,
}

/// A case the readers accept, its law and its text (for the failure message).
pub struct ValidCase {
    /// The case.
    pub case: Case,
    /// Its bumper law.
    pub law: BumperLaw,
    /// The case text and the curve's rows.
    pub text: String,
}

impl Draw {
    /// The case, or `None` when the readers refuse it (a curve they cannot use). The masses span
    /// their whole range (1 kg to 100 t) and the speed `max_speed_mps` down to 1 mm/s.
    pub fn case(&self, max_speed_mps: f64) -> Option<ValidCase> {
        let bullet = log_between(self.bullet_mass, 1.0, 1e5);
        let speed = log_between(self.speed, 1e-3, max_speed_mps);
        let restitution = unit(self.restitution).max(1e-3);
        let mut text = format!(
            "name = \"fuzz\"\n[bullet]\nmass_kg = {bullet:?}\nimpact_speed_mps = {speed:?}\n"
        );
        if let Some((mu_b, crr_b, _, _)) = self.brakes {
            text += &format!(
                "brake_mu = {:?}\nrolling_resistance = {:?}\n",
                2.0 * unit(mu_b),
                0.5 * unit(crr_b)
            );
        }
        if let Some((v, l)) = self.offsets {
            text += &format!(
                "vertical_offset_m = {:?}\nlateral_offset_m = {:?}\n",
                0.2 * f64::from(v) / f64::from(i16::MAX),
                0.2 * f64::from(l) / f64::from(i16::MAX)
            );
        }
        text += "[target]\n";
        match self.target_mass {
            None => text += "rigid_barrier = true\n",
            Some(m) => {
                text += &format!("mass_kg = {:?}\n", log_between(m, 1.0, 1e5));
                if let Some((_, _, mu_t, crr_t)) = self.brakes {
                    text += &format!(
                        "brake_mu = {:?}\nrolling_resistance = {:?}\n",
                        2.0 * unit(mu_t),
                        0.5 * unit(crr_t)
                    );
                }
            }
        }
        text += &format!(
            "[bumper_system]\ncurve = \"fuzz.csv\"\nrestitution = {restitution:?}\n"
        );
        if let Some(mu) = self.face_friction {
            text += &format!("face_friction = {:?}\n", 2.0 * unit(mu));
        }
        let case = Case::parse(Path::new("fuzz.toml"), &text).ok()?;
        let mut rows = vec![(0.0, 0.0)];
        let mut d = 0.0f64;
        for &(step, force) in self.curve.iter().take(16) {
            d += log_between(step, 1e-6, 0.05);
            rows.push((d, unit(force) * 300e3));
        }
        let measurement = QsMeasurement::from_rows(Path::new("fuzz.csv"), &rows).ok()?;
        let law = case.law_from(measurement, None).ok()?;
        text += &format!("curve rows: {rows:?}\n");
        Some(ValidCase { case, law, text })
    }
}

/// Slack of the bounds: the model's accuracy as a share of the bullet's momentum and of the
/// kinetic energy at first contact.
pub struct Slack {
    /// Momentum, share of m_B·v.
    pub momentum: f64,
    /// Energy, share of the initial kinetic energy.
    pub energy: f64,
}

/// Asserts the physics of a two-vehicle collision on an accepted answer `s` of `c` between
/// vehicles of `masses` (`None`: a barrier): ΔVs within what restitution 0..1 allows, the
/// vehicles' momentum conserved within the Coulomb limit of every force at the wheels
/// (`wheel_coefficient`·g on at most both vehicles' weight over the pulse), the energy ledger
/// within `slack`, and no kinetic energy gained.
pub fn assert_physical(
    c: &ValidCase,
    s: &Summary,
    masses: (f64, Option<f64>),
    wheel_coefficient: f64,
    slack: &Slack,
) {
    let (m_b, m_t) = masses;
    let v = c.case.bullet.impact_speed_mps;
    let both = m_b + m_t.unwrap_or(m_b);
    let wheels = wheel_coefficient * both * STANDARD_GRAVITY_MPS2 * s.pulse_duration_s;
    let tol = slack.momentum * m_b * v + wheels;
    let fail = |what: &str| -> ! { panic!("{what}\n{}\n{s:#?}", c.text) };
    for x in [s.delta_v_bullet_mps, s.delta_v_target_mps, s.max_deformation_m, s.peak_force_n] {
        if !x.is_finite() {
            fail("a result is not finite");
        }
    }
    // S = ΔV_T − ΔV_B lies in [v − x, 2v + x] (restitution 0 to 1: the vehicles no longer close
    // when the contact ends, and part at most at the closing speed; x what the wheels change
    // the relative speed by); m_B·ΔV_B + m_T·ΔV_T within ±tol.
    let dv_b = s.delta_v_bullet_mps;
    match m_t {
        Some(m_t) => {
            let dv_t = s.delta_v_target_mps;
            let x = tol / m_b + tol / m_t;
            let relative = dv_t - dv_b;
            if relative < v - x || relative > 2.0 * v + x {
                fail("the relative ΔV lies outside what restitution 0..1 and the wheels allow");
            }
            if (m_b * dv_b + m_t * dv_t).abs() > tol {
                fail("the vehicles' momentum changed more than the wheels can explain");
            }
        }
        None => {
            if dv_b < -2.0 * v - tol / m_b || dv_b > -v + tol / m_b {
                fail("the bullet's ΔV lies outside what restitution 0..1 allows");
            }
        }
    }
    if let Some(e) = s.energy_balance_error {
        if e.abs() > slack.energy {
            fail("the energy ledger does not close");
        }
    }
    if let Some(l) = &s.energy {
        if l.final_kinetic_j > l.initial_kinetic_j * (1.0 + slack.energy) {
            fail("the vehicles gained kinetic energy");
        }
    }
}
