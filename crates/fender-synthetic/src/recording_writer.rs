//! The recording writer: the truth of a scenario turned into a recording like a real test's —
//! noise on every channel, then its CFC class — and written as a case, its QS curve, its
//! recording and, apart, the truth.

use crate::scenario::{DeformationOutside, Scenario, TrueEffect};
use crate::truth_model;
use fender_core::recording::recording_csv_text;
use fender_core::recording::{cfc_filter, Cfc};
use fender_core::Result;
use fender_core::Role;
use fender_core::{names, Trace};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::path::{Path, PathBuf};

/// Adds white noise of standard deviation `sigma` and filters to `cfc`.
fn instrument(x: Vec<f64>, sigma: f64, dt: f64, cfc: Cfc, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let noise = Normal::new(0.0, sigma.max(0.0)).expect("finite sigma");
    let noisy: Vec<f64> = x.into_iter().map(|v| v + noise.sample(rng)).collect();
    cfc_filter(&noisy, dt, cfc)
}

/// What the deformation sensor reads: χ in contact, then the scenario's convention.
fn deformation_reading(chi: &[f64], force: &[f64], outside: DeformationOutside) -> Vec<f64> {
    let peak = force
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |m, (i, &f)| if f > m.1 { (i, f) } else { m });
    let end = (peak.0..force.len())
        .find(|&i| force[i] <= 0.0)
        .unwrap_or(force.len());
    let mut out = chi.to_vec();
    let last = if end > 0 { chi[end - 1] } else { 0.0 };
    for v in &mut out[end..] {
        *v = match outside {
            DeformationOutside::Signed => *v,
            DeformationOutside::Zero => 0.0,
            DeformationOutside::Hold => last,
        };
    }
    out
}

/// The recording of scenario `s` (noise drawn from `seed`).
pub fn record(s: &Scenario, seed: u64) -> Trace {
    let dt = s.sample_dt_s;
    let pre = (s.pre_impact_s / dt).round() as usize;
    let post = (s.duration_s / dt).round() as usize + 1;
    let truth = truth_model::run(s, post);
    let effects = s.effects();
    let bias = |who: Role| {
        effects
            .iter()
            .map(|e| match *e {
                TrueEffect::SensorBias {
                    vehicle,
                    offset_mps2,
                } if vehicle == who => offset_mps2,
                _ => 0.0,
            })
            .sum::<f64>()
    };
    let cfc = Cfc::from_class(s.cfc_class).unwrap_or(Cfc::C60);
    let with_pre = |rest: f64, x: &[f64]| -> Vec<f64> {
        let mut v = vec![rest; pre];
        v.extend_from_slice(x);
        v
    };
    let a_b_true = with_pre(
        truth_model::pre_impact_bullet_accel(s),
        &truth.bullet_accel_mps2,
    );
    let a_t_true = with_pre(0.0, &truth.target_accel_mps2);
    let force = with_pre(0.0, &truth.force_n);
    let chi = with_pre(
        0.0,
        &deformation_reading(&truth.deformation_m, &truth.force_n, s.deformation_outside),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut trace = Trace::new(-(pre as f64) * dt, dt);
    let b_b = bias(Role::Bullet);
    let b_t = bias(Role::Target);
    let a_b: Vec<f64> = a_b_true.iter().map(|a| a + b_b).collect();
    let a_t: Vec<f64> = a_t_true.iter().map(|a| a + b_t).collect();
    trace.set_channel(
        names::BULLET_ACCEL,
        "m/s^2",
        instrument(a_b, s.accel_noise_mps2, dt, cfc, &mut rng),
    );
    trace.set_channel(
        names::TARGET_ACCEL,
        "m/s^2",
        instrument(a_t, s.accel_noise_mps2, dt, cfc, &mut rng),
    );
    match s.plate_mass_kg.filter(|_| s.has_force) {
        _ if !s.has_force => {}
        Some(m_bp) => {
            // The load cells sit behind the bumper plate: F_LC = IF − M_BP·|A_plate|.
            let lc: Vec<f64> = force
                .iter()
                .zip(&a_b_true)
                .map(|(f, a)| f - m_bp * a.abs())
                .collect();
            trace.set_channel(
                names::LOADCELL_FORCE,
                "N",
                instrument(lc, s.force_noise_n, dt, cfc, &mut rng),
            );
        }
        None => trace.set_channel(
            names::CONTACT_FORCE,
            "N",
            instrument(force, s.force_noise_n, dt, cfc, &mut rng),
        ),
    }
    if s.has_deformation {
        trace.set_channel(
            names::DEFORMATION,
            "m",
            instrument(chi, s.deformation_noise_m, dt, cfc, &mut rng),
        );
    }
    trace
}

/// The QS measurement rows of scenario `s`: its true curve sampled densely with measurement
/// noise, as a bumper crusher would record it (compression only).
pub fn qs_rows(s: &Scenario, seed: u64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x51_7cc1_b727_220a);
    let end = s.curve.last().expect("curve").0;
    let f_max = s.curve.iter().fold(0.0f64, |m, p| m.max(p.1));
    let noise = Normal::new(0.0, s.curve_noise * f_max).expect("finite");
    let rows = 240;
    let mut out: Vec<(f64, f64)> = (0..=rows)
        .map(|i| {
            let d = end * i as f64 / rows as f64;
            let f = truth_curve_force(&s.curve, d);
            (
                d,
                if i == 0 {
                    0.0
                } else {
                    (f + noise.sample(&mut rng)).max(0.0)
                },
            )
        })
        .collect();
    out.dedup_by(|b, a| b.0 <= a.0);
    out
}

/// The true curve's force at `d` (linear between its points).
fn truth_curve_force(curve: &[(f64, f64)], d: f64) -> f64 {
    for w in curve.windows(2) {
        if d <= w[1].0 {
            let s = (d - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    curve.last().expect("curve").1
}

/// Files written for one generated case.
#[derive(Debug, Clone)]
pub struct GeneratedCase {
    /// The case TOML (what the diagnosis reads).
    pub case: PathBuf,
    /// The truth JSON (what the diagnosis never reads).
    pub truth: PathBuf,
}

/// Writes `text` to `path` through a temporary beside it, so that a reader never sees a partial
/// file.
fn write_whole(path: &Path, text: &str) -> Result<()> {
    let mut temporary = path.as_os_str().to_owned();
    temporary.push(".partial");
    let temporary = PathBuf::from(temporary);
    std::fs::write(&temporary, text)
        .and_then(|()| std::fs::rename(&temporary, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&temporary);
            fender_core::Error::io(path, "writing", e)
        })
}

/// Writes scenario `s` into `dir`: `NAME.toml`, `NAME_qs.csv`, `NAME_rec.csv`, and the truth in
/// `NAME_truth.json`.
///
/// The case and its recording read like any test's; the truth of the concealed effect is written
/// apart:
///
/// ```
/// use fender_core::{Case, Inputs};
/// use fender_synthetic::{random_scenario, write_case};
///
/// let dir = tempfile::tempdir()?;
/// let files = write_case(&random_scenario(3, "sprung_mass"), 3, dir.path())?;
/// let inputs = Inputs::new();
/// let case = Case::load(&inputs, &files.case)?;
/// let recording = fender_core::recording::load(&inputs, case.require_recording("to read")?)?;
/// assert!(recording.len() > 100);
/// assert!(std::fs::read_to_string(&files.truth)?.contains("sprung_mass"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// An I/O error when `dir` cannot be created or a file cannot be written.
pub fn write_case(s: &Scenario, seed: u64, dir: &Path) -> Result<GeneratedCase> {
    std::fs::create_dir_all(dir).map_err(|e| fender_core::Error::io(dir, "creating", e))?;
    let name = &s.name;
    let curve_file = format!("{name}_qs.csv");
    let rec_file = format!("{name}_rec.csv");
    let mut qs = String::from("deformation_m,force_n\n");
    for (d, f) in qs_rows(s, seed) {
        qs.push_str(&format!("{d:.6},{f:.3}\n"));
    }
    let trace = record(s, seed);
    let recording = recording_csv_text(&trace);
    let mut toml = format!(
        "name = \"{name}\"\n\n[bullet]\nmass_kg = {:.1}\nimpact_speed_mps = {:.4}\n\n[target]\nmass_kg = {:.1}\n\n[bumper_system]\ncurve = \"{curve_file}\"\n\n",
        s.bullet_mass_kg, s.impact_speed_mps, s.target_mass_kg
    );
    if let Some(m) = s.plate_mass_kg.filter(|_| s.has_force) {
        toml.push_str(&format!("[instrumentation]\nplate_mass_kg = {m:.1}\n\n"));
    }
    toml.push_str(&format!("[recording]\nfile = \"{rec_file}\"\n"));
    let case = dir.join(format!("{name}.toml"));
    let truth = dir.join(format!("{name}_truth.json"));
    let json = serde_json::json!({
        "effect": s.expected_name(),
        "vehicle": s.effect.vehicle(),
        "truth": s.effect,
        "scenario": s,
    });
    let json = serde_json::to_string_pretty(&json).expect("json");
    for (path, text) in [
        (&dir.join(&curve_file), &qs),
        (&dir.join(&rec_file), &recording),
        (&case, &toml),
        (&truth, &json),
    ] {
        write_whole(path, text)?;
    }
    Ok(GeneratedCase { case, truth })
}
