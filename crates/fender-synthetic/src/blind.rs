//! The blind evaluation: generate cases with concealed effects, diagnose each from its files
//! alone, and score the answers against the truth the diagnosis never saw.

use super::scenario::{
    harder_scenario, random_scenario, Scenario, TrueEffect, EFFECTS, HARDER_EXTRA_KINDS,
};
use crate::write_case;
use fender_core::Inputs;
use fender_core::Result;
use fender_core::{median, Case};
use fender_diagnose::{diagnose_case, Diagnosis};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// One scored case.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// The scenario (with its truth).
    pub scenario: Scenario,
    /// The diagnosis' effect.
    pub found_effect: String,
    /// The diagnosis' vehicle.
    pub found_vehicle: Option<String>,
    /// Every effect the diagnosis named, with its vehicle.
    pub found_effects: Vec<(String, Option<String>)>,
    /// The case kind: the effect's name, `pair` or `unexplained`.
    pub kind: String,
    /// The paper's model's residual over the noise floor (strong cases ≥ `STRONG`).
    pub signal_to_noise: f64,
    /// Held-out rms_after / rms_before.
    pub held_out_ratio: f64,
    /// Residual of the paper's model.
    pub rms_before: f64,
    /// Residual after the chosen effect.
    pub rms_after: f64,
    /// Parameter errors (name, error) when the effect was found.
    pub parameter_errors: Vec<(String, f64)>,
    /// Why the diagnosis refused the recording (`found_effect` is then `refused`, counted
    /// wrong, and the figures are NaN).
    pub refusal: Option<String>,
}

impl CaseResult {
    /// True when the answer matches the truth: the effect name and no second effect (both
    /// effects of a pair, in any order, with their vehicles), or `unexplained` for
    /// out-of-vocabulary physics.
    pub fn effect_correct(&self) -> bool {
        if self.kind == "pair" {
            let truth: Vec<(String, Option<String>)> = self
                .scenario
                .effects()
                .iter()
                .map(|e| {
                    (
                        e.name().to_string(),
                        e.vehicle().map(|w| w.name().to_string()),
                    )
                })
                .collect();
            return self.found_effects.len() == truth.len()
                && truth.iter().all(|t| self.found_effects.contains(t));
        }
        self.found_effects.len() <= 1 && self.found_effect == self.scenario.expected_name()
    }

    /// True when the case's effect is strong (the paper's model misfits by ≥ `STRONG`
    /// noise floors).
    pub fn strong(&self) -> bool {
        self.signal_to_noise >= STRONG
    }

    /// True when the vehicle also matches (or neither has one).
    pub fn vehicle_correct(&self) -> bool {
        if self.kind == "pair" {
            return self.effect_correct();
        }
        let truth = self.scenario.effect.vehicle().map(|w| w.name());
        truth == self.found_vehicle.as_deref()
    }
}

/// Cases whose paper-model residual is at least this many noise floors are "strong".
pub const STRONG: f64 = 5.0;

/// Which generator an evaluation draws from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Generator {
    /// [`random_scenario`]: one effect, the interchange's conventions.
    Standard,
    /// [`harder_scenario`]: other conventions and forms, pairs, out-of-vocabulary physics.
    Harder,
}

impl Generator {
    /// The case kinds drawn.
    pub fn kinds(self) -> Vec<&'static str> {
        let mut kinds = EFFECTS.to_vec();
        if self == Generator::Harder {
            kinds.extend(HARDER_EXTRA_KINDS);
        }
        kinds
    }

    fn scenario(self, seed: u64, kind: &str) -> Scenario {
        match self {
            Generator::Standard => random_scenario(seed, kind),
            Generator::Harder => harder_scenario(seed, kind),
        }
    }
}

/// All results of one evaluation.
#[derive(Debug, Clone)]
pub struct BlindReport {
    /// Every case.
    pub cases: Vec<CaseResult>,
}

/// Errors of the fitted parameters against the truth, for a correctly named effect.
fn parameter_errors(truth: &TrueEffect, s: &Scenario, d: &Diagnosis) -> Vec<(String, f64)> {
    let p = |k: &str| d.parameters.get(k).copied().unwrap_or(f64::NAN);
    let rel = |fit: f64, t: f64| (fit - t) / t;
    match *truth {
        TrueEffect::SprungMass {
            body_fraction,
            frequency_hz,
            ..
        } => vec![
            (
                "body_fraction (abs)".into(),
                p("body_fraction") - body_fraction,
            ),
            (
                "frequency_hz (rel)".into(),
                rel(p("frequency_hz"), frequency_hz),
            ),
        ],
        TrueEffect::RateDependence {
            coefficient,
            exponent,
            damping_n_s_per_m,
        } => {
            let v = s.impact_speed_mps;
            let peak_truth = s.curve.iter().fold(0.0f64, |m, p| m.max(p.1));
            let truth_gain = coefficient * v.powf(exponent) + damping_n_s_per_m * v / peak_truth;
            let peak = d.channels.first().map_or(1.0, |c| c.scale);
            let fit_gain = if d.parameters.contains_key("gain_at_impact_speed") {
                p("gain_at_impact_speed")
            } else {
                p("rate_coefficient_s_per_m") * v + p("damping_n_s_per_m") * v / peak
            };
            vec![(
                "force gain at impact speed (abs)".into(),
                fit_gain - truth_gain,
            )]
        }
        TrueEffect::TireForces { kinetic_n, .. } => {
            vec![(
                "kinetic_force_n (rel)".into(),
                rel(p("kinetic_force_n"), kinetic_n),
            )]
        }
        TrueEffect::Fracture {
            deformation_m,
            retained_fraction,
            ..
        } => vec![
            (
                "failure_deformation_m (rel)".into(),
                rel(p("failure_deformation_m"), deformation_m),
            ),
            (
                "retained_fraction (abs)".into(),
                // The shed form reports the fraction kept just after the failure.
                if d.parameters.contains_key("retained_fraction") {
                    p("retained_fraction")
                } else {
                    p("retained_fraction_at_failure")
                } - retained_fraction,
            ),
        ],
        TrueEffect::MassError { true_mass_kg, .. } => {
            vec![(
                "true_mass_kg (rel)".into(),
                rel(p("true_mass_kg"), true_mass_kg),
            )]
        }
        TrueEffect::SensorBias { offset_mps2, .. } => vec![(
            "accel_offset_mps2 (abs, m/s²)".into(),
            p("accel_offset_mps2") - offset_mps2,
        )],
        TrueEffect::None => Vec::new(),
    }
}

/// Generates `per_effect` cases of every effect (seeded by `seed`) into `dir`, diagnoses each
/// from its files, and scores them.
///
/// # Errors
///
/// As [`evaluate_with`].
pub fn evaluate(seed: u64, per_effect: usize, dir: &Path) -> Result<BlindReport> {
    evaluate_with(Generator::Standard, seed, per_effect, dir)
}

/// [`evaluate`] with the cases of `generator`.
///
/// # Errors
///
/// An I/O error when a generated case cannot be written into `dir`. A case the diagnosis
/// refuses is scored as a refusal, not returned as an error.
pub fn evaluate_with(
    generator: Generator,
    seed: u64,
    per_effect: usize,
    dir: &Path,
) -> Result<BlindReport> {
    let jobs: Vec<(usize, &str)> = generator
        .kinds()
        .iter()
        .enumerate()
        .flat_map(|(k, e)| (0..per_effect).map(move |i| (k * per_effect + i, *e)))
        .collect();
    let cases = jobs
        .par_iter()
        .map(|&(i, effect)| {
            let case_seed = seed.wrapping_mul(1_000_003).wrapping_add(i as u64);
            let scenario = generator.scenario(case_seed, effect);
            let files = write_case(&scenario, case_seed, dir)?;
            let inputs = Inputs::new();
            let d = match Case::load(&inputs, &files.case).and_then(|c| diagnose_case(&inputs, &c))
            {
                Ok(d) => d,
                Err(e) => return Ok(refused(scenario, effect, e.to_string())),
            };
            let none_rms = d
                .candidates
                .iter()
                .find(|c| c.effect == "none")
                .map_or(d.fit.rms_before, |c| c.rms_after);
            let parameter_errors =
                if d.effect == scenario.effect.name() && scenario.second.is_none() {
                    parameter_errors(&scenario.effect, &scenario, &d)
                } else {
                    Vec::new()
                };
            Ok(CaseResult {
                found_effect: d.effect.clone(),
                found_vehicle: d.vehicle.clone(),
                found_effects: d
                    .effects
                    .iter()
                    .map(|e| (e.effect.clone(), e.vehicle.clone()))
                    .collect(),
                kind: effect.to_string(),
                signal_to_noise: none_rms / d.noise_floor.max(f64::MIN_POSITIVE),
                held_out_ratio: d.fit.held_out.rms_after / d.fit.held_out.rms_before,
                rms_before: d.fit.rms_before,
                rms_after: d.fit.rms_after,
                parameter_errors,
                refusal: None,
                scenario,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(BlindReport { cases })
}

/// The result of a case whose recording the diagnosis refused: scored wrong, the rest of the
/// evaluation goes on.
fn refused(scenario: Scenario, kind: &str, why: String) -> CaseResult {
    CaseResult {
        scenario,
        found_effect: "refused".into(),
        found_vehicle: None,
        found_effects: Vec::new(),
        kind: kind.to_string(),
        signal_to_noise: f64::NAN,
        held_out_ratio: f64::NAN,
        rms_before: f64::NAN,
        rms_after: f64::NAN,
        parameter_errors: Vec::new(),
        refusal: Some(why),
    }
}

/// The kind of answer a case got: the effect, or `pair` when two were named.
fn found_kind(c: &CaseResult) -> &str {
    if c.found_effects.len() > 1 {
        "pair"
    } else {
        &c.found_effect
    }
}

impl BlindReport {
    /// Fraction of cases whose effect was named correctly.
    pub fn accuracy(&self) -> f64 {
        let ok = self.cases.iter().filter(|c| c.effect_correct()).count();
        ok as f64 / self.cases.len().max(1) as f64
    }

    /// Accuracy (effect and vehicle right) over the cases with an effect that are strong
    /// (`strong = true`) or subtle, and how many there were.
    pub fn accuracy_by_strength(&self, strong: bool) -> (f64, usize) {
        let cases: Vec<_> = self
            .cases
            .iter()
            .filter(|c| c.kind != "none" && c.strong() == strong)
            .collect();
        let ok = cases
            .iter()
            .filter(|c| c.effect_correct() && c.vehicle_correct())
            .count();
        (ok as f64 / cases.len().max(1) as f64, cases.len())
    }

    /// Median held-out rms_after/rms_before over the cases where an in-vocabulary effect is
    /// present ([`median`]: of the finite ratios, NaN when there is none).
    pub fn median_held_out(&self) -> f64 {
        median(
            &self
                .cases
                .iter()
                .filter(|c| c.kind != "none" && c.kind != "unexplained")
                .map(|c| c.held_out_ratio)
                .collect::<Vec<f64>>(),
        )
        .unwrap_or(f64::NAN)
    }

    /// Fraction of correctly named per-vehicle effects whose vehicle is also right.
    pub fn vehicle_accuracy(&self) -> f64 {
        let named: Vec<_> = self
            .cases
            .iter()
            .filter(|c| c.effect_correct() && c.scenario.effect.vehicle().is_some())
            .collect();
        named.iter().filter(|c| c.vehicle_correct()).count() as f64 / named.len().max(1) as f64
    }

    /// Number of `none` cases diagnosed as some effect, and the number of `none` cases.
    pub fn false_positives_on_none(&self) -> (usize, usize) {
        let none: Vec<_> = self.cases.iter().filter(|c| c.kind == "none").collect();
        (
            none.iter().filter(|c| c.found_effect != "none").count(),
            none.len(),
        )
    }

    /// Median rms_after/rms_before over cases where an effect is present (NaN when there is
    /// none).
    pub fn median_improvement(&self) -> f64 {
        median(
            &self
                .cases
                .iter()
                .filter(|c| c.kind != "none" && c.kind != "unexplained")
                .map(|c| c.rms_after / c.rms_before)
                .collect::<Vec<f64>>(),
        )
        .unwrap_or(f64::NAN)
    }

    /// The printed report: confusion matrix, accuracy, false positives, improvement, parameter
    /// errors.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let short = |e: &str| e.chars().take(9).collect::<String>();
        let _ = writeln!(s, "Confusion matrix (rows: truth, columns: diagnosis)");
        let _ = write!(s, "{:>16}", "");
        let kinds: Vec<&str> = {
            let mut k: Vec<&str> = EFFECTS.to_vec();
            k.extend(HARDER_EXTRA_KINDS);
            k.retain(|k| {
                self.cases
                    .iter()
                    .any(|c| c.kind == *k || found_kind(c) == *k)
            });
            k
        };
        for e in &kinds {
            let _ = write!(s, " {:>9}", short(e));
        }
        let _ = writeln!(s);
        for truth in &kinds {
            let _ = write!(s, "{truth:>16}");
            for found in &kinds {
                let n = self
                    .cases
                    .iter()
                    .filter(|c| c.kind == *truth && found_kind(c) == *found)
                    .count();
                let _ = write!(s, " {n:>9}");
            }
            let _ = writeln!(s);
        }
        let (fp, none) = self.false_positives_on_none();
        let _ = writeln!(
            s,
            "\naccuracy (effect): {:.1} % of {} cases",
            100.0 * self.accuracy(),
            self.cases.len()
        );
        let _ = writeln!(
            s,
            "vehicle right when a per-vehicle effect was named: {:.1} %",
            100.0 * self.vehicle_accuracy()
        );
        let _ = writeln!(s, "false positives on none: {fp} of {none}");
        let refused = self.cases.iter().filter(|c| c.refusal.is_some()).count();
        let _ = writeln!(
            s,
            "recordings the diagnosis refused (counted wrong): {refused}"
        );
        let (strong, n_strong) = self.accuracy_by_strength(true);
        let (subtle, n_subtle) = self.accuracy_by_strength(false);
        let _ = writeln!(
            s,
            "effect and vehicle right: strong {:.1} % of {n_strong}, subtle {:.1} % of {n_subtle} (strong: paper-model residual ≥ {STRONG} noise floors)",
            100.0 * strong,
            100.0 * subtle
        );
        let _ = writeln!(
            s,
            "median held-out rms_after/rms_before where an effect is present: {:.3}",
            self.median_held_out()
        );
        let _ = writeln!(
            s,
            "median rms_after/rms_before where an effect is present: {:.3}",
            self.median_improvement()
        );
        let _ = writeln!(
            s,
            "\nParameter errors (correctly named cases): median |error|, worst"
        );
        for effect in EFFECTS.iter().skip(1) {
            let mut by_name: Vec<(String, Vec<f64>)> = Vec::new();
            for c in self
                .cases
                .iter()
                .filter(|c| c.scenario.effect.name() == *effect)
            {
                for (k, v) in &c.parameter_errors {
                    match by_name.iter_mut().find(|(n, _)| n == k) {
                        Some((_, list)) => list.push(v.abs()),
                        None => by_name.push((k.clone(), vec![v.abs()])),
                    }
                }
            }
            for (k, v) in by_name {
                let worst = v.iter().copied().fold(0.0f64, f64::max);
                let _ = writeln!(
                    s,
                    "  {effect:>16} {k:<34} {:>8.3} {:>8.3}",
                    median(&v).unwrap_or(f64::NAN),
                    worst
                );
            }
        }
        s
    }
}
