//! Materiality: an effect that is statistically adequate is named only when it changes what a
//! reconstruction reports by more than the inputs' own tolerance.
//!
//! A long, quiet recording can detect a 0.7 % mass error or a 3 % force loss late in
//! compression. Neither changes an expert's figures: the stated masses, the QS curve and the
//! accelerometers' zero carry more uncertainty than that. The figures compared, between the model
//! with the effect and the refined paper's model, over the crash pulse (first contact to the
//! later of the two models' separations):
//! - each vehicle's ΔV and the separation speed (the restitution of Eq. 8), tolerance
//!   [`KINEMATIC_TOLERANCE`];
//! - the peak impact force, the maximum deformation and each accelerometer's peak, and the
//!   shape of the force and acceleration pulses (their rms change over the pulse relative to
//!   the pulse's peak), tolerance [`PEAK_TOLERANCE`];
//! - and the figure an effect reports of itself, when it has one ([`super::effect::Effect::own_size`]):
//!   a stated mass wrong by more than [`KINEMATIC_TOLERANCE`] is a finding even where it moves
//!   ΔV less, and a component that broke and shed more than [`PEAK_TOLERANCE`] of its force
//!   is one even when it broke at the peak and near the end of the crush, where the figures
//!   above hardly move; a part of a vehicle's mass that moves separately from its instrumented
//!   body (a sprung mass, an engine stack) is one when it is more than [`KINEMATIC_TOLERANCE`]
//!   of the vehicle's mass ([`separately_moving_share`]).
//!
//! Both tolerances are judgements, fixed before any set that reports them was generated: about
//! what an uncertain mass (fuel, occupants, cargo; 2 % of a 1500 kg car is 30 kg) leaves on ΔV,
//! and what two QS measurements of one bumper system can differ by at the peak (the paper's two
//! QS runs of System B yield at different forces).

use super::augmented_model::Prediction;
use super::observation::Observation;
use serde::Serialize;

/// Relative change of a ΔV or of the separation speed below which an effect is immaterial.
pub const KINEMATIC_TOLERANCE: f64 = 0.02;
/// Relative change of a peak (force, deformation, acceleration) below which an effect is
/// immaterial.
pub const PEAK_TOLERANCE: f64 = 0.05;
/// The separation speed's change is taken relative to at least this fraction of the impact
/// speed (a nearly plastic crash separates at almost nothing).
const SEPARATION_SPEED_FLOOR: f64 = 0.1;

/// How much an effect changes the reported figures (JSON `materiality`).
#[derive(Debug, Clone, Serialize)]
pub struct Materiality {
    /// The figure whose change is largest relative to its tolerance.
    pub figure: &'static str,
    /// Its relative change (with the effect against without it).
    pub relative_change: f64,
    /// Its tolerance.
    pub tolerance: f64,
    /// True when some figure changes by more than its tolerance.
    pub material: bool,
}

/// The figures a reconstruction reports, from one model's prediction.
struct Figures {
    /// (name, value, tolerance, floor of the value's magnitude for the relative change).
    values: Vec<(&'static str, f64, f64, f64)>,
}

impl Figures {
    fn of(obs: &Observation, p: &Prediction, end: usize) -> Self {
        let start = obs.contact_index.min(end);
        let pulse = |x: &[f64]| x[start..=end].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let change = |x: &[f64]| x[end] - x[start];
        let v0 = obs.impact_speed_mps;
        let mut values = vec![
            ("peak_force", pulse(&p.force_n), PEAK_TOLERANCE, 0.0),
            (
                "max_deformation",
                pulse(&p.deformation_m),
                PEAK_TOLERANCE,
                0.0,
            ),
            (
                "peak_accel_bullet",
                pulse(&p.bullet_accel_mps2),
                PEAK_TOLERANCE,
                0.0,
            ),
            (
                "delta_v_bullet",
                change(&p.bullet_velocity_mps),
                KINEMATIC_TOLERANCE,
                0.0,
            ),
        ];
        let target_v = if obs.target_mass_kg.is_some() {
            values.push((
                "peak_accel_target",
                pulse(&p.target_accel_mps2),
                PEAK_TOLERANCE,
                0.0,
            ));
            values.push((
                "delta_v_target",
                change(&p.target_velocity_mps),
                KINEMATIC_TOLERANCE,
                0.0,
            ));
            p.target_velocity_mps[end]
        } else {
            0.0
        };
        values.push((
            "separation_speed",
            target_v - p.bullet_velocity_mps[end],
            KINEMATIC_TOLERANCE,
            SEPARATION_SPEED_FLOOR * v0,
        ));
        Figures { values }
    }
}

/// The figure an effect reports of itself: its name, its relative size and its tolerance.
pub type OwnSize = (&'static str, f64, f64);

/// The own figure of an effect that lets part of a vehicle's mass move separately from its
/// instrumented body, `body_fraction` being the body's share: the other part's share of the
/// vehicle's mass, with a stated mass's tolerance. Taken as one rigid mass, the vehicle is wrong
/// during the pulse by that share, as it is by a stated mass's error.
pub fn separately_moving_share(body_fraction: f64) -> OwnSize {
    (
        "separately_moving_share",
        1.0 - body_fraction,
        KINEMATIC_TOLERANCE,
    )
}

/// How much `model` changes the figures against `reference` (the same model without the effect
/// in question), with the effect's own figure `own` when it has one.
pub fn assess(
    obs: &Observation,
    model: &Prediction,
    reference: &Prediction,
    own: Option<OwnSize>,
) -> Materiality {
    let last = obs.len.saturating_sub(1);
    let index = |t: f64| (((t - obs.start_s) / obs.dt_s).round().max(0.0) as usize).min(last);
    let end = index(model.contact_end_s.max(reference.contact_end_s));
    let with = Figures::of(obs, model, end);
    let without = Figures::of(obs, reference, end);
    let mut worst = Materiality {
        figure: "none",
        relative_change: 0.0,
        tolerance: PEAK_TOLERANCE,
        material: false,
    };
    let mut consider = |figure: &'static str, relative: f64, tolerance: f64| {
        if relative / tolerance > worst.relative_change / worst.tolerance {
            worst = Materiality {
                figure,
                relative_change: relative,
                tolerance,
                material: relative > tolerance,
            };
        }
    };
    for (&(name, a, tolerance, floor), &(_, b, _, _)) in with.values.iter().zip(&without.values) {
        let scale = b.abs().max(floor);
        if scale > 0.0 && a.is_finite() && b.is_finite() {
            consider(name, (a - b).abs() / scale, tolerance);
        }
    }
    // The pulses' shapes: rms change over the pulse relative to the pulse's peak.
    let start = obs.contact_index.min(end);
    let mut pulses = vec![
        ("force_pulse", &model.force_n, &reference.force_n),
        (
            "bullet_accel_pulse",
            &model.bullet_accel_mps2,
            &reference.bullet_accel_mps2,
        ),
    ];
    if obs.target_mass_kg.is_some() {
        pulses.push((
            "target_accel_pulse",
            &model.target_accel_mps2,
            &reference.target_accel_mps2,
        ));
    }
    for (name, a, b) in pulses {
        let (a, b) = (&a[start..=end], &b[start..=end]);
        let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let ms = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64;
        if peak > 0.0 && ms.is_finite() {
            consider(name, ms.sqrt() / peak, PEAK_TOLERANCE);
        }
    }
    if let Some((name, relative, tolerance)) = own {
        consider(name, relative.abs(), tolerance);
    }
    worst
}

impl Materiality {
    /// One sentence: the largest change and its tolerance.
    pub fn words(&self) -> String {
        format!(
            "its largest change to a reported figure is {:.1} % of the {} (tolerance {:.0} %)",
            100.0 * self.relative_change,
            self.figure.replace('_', " "),
            100.0 * self.tolerance
        )
    }
}
