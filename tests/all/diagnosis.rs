//! Diagnosis: the augmented model's physics, the JSON contract, the blind evaluation on
//! generated recordings with concealed effects, and the real NHTSA 10146 test.

use fender::case::Case;
use fender::diagnose::augmented_model::{AugmentedModel, SecondMass, VehicleBlocks};
use fender::diagnose::{diagnose_case, Diagnosis};
use fender::law::{BumperLaw, PiecewiseLinear, ReboundRule};
use fender::model::{simulate, Collision, SimOptions};
use fender::recording::cfc::{cfc_filter, Cfc};
use fender::synthetic::blind::evaluate;
use fender::synthetic::{scenario::random_scenario, write_case};
use fender::trace::names;
use std::path::Path;

fn law() -> BumperLaw {
    let c = PiecewiseLinear::new(&[(0.0, 0.0), (0.03, 15e3), (0.06, 45e3), (0.1, 90e3)]).unwrap();
    BumperLaw::new(c, None, ReboundRule::RestitutionLine { restitution: 0.4 }).unwrap()
}

fn model() -> AugmentedModel {
    AugmentedModel {
        law: law(),
        impact_speed_mps: 2.0,
        bullet: VehicleBlocks::rigid(1800.0),
        target: Some(VehicleBlocks::rigid(1200.0)),
        contact: Default::default(),
    }
}

#[test]
fn augmented_model_without_blocks_is_the_papers_exact_model() {
    let dt = 2e-4;
    let n = 1500;
    let p = model().predict(0.0, dt, n);
    let collision = Collision {
        bullet_mass_kg: 1800.0,
        target_mass_kg: Some(1200.0),
        impact_speed_mps: 2.0,
    };
    let options = SimOptions {
        sample_dt_s: dt,
        duration_s: Some((n - 1) as f64 * dt),
    };
    let exact = simulate(&collision, &law(), &options).unwrap();
    let force = cfc_filter(
        exact.trace.values(names::CONTACT_FORCE).unwrap(),
        dt,
        Cfc::C60,
    );
    let peak = force.iter().fold(0.0f64, |m, &f| m.max(f));
    let worst = force
        .iter()
        .zip(&p.force_n)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        worst < 0.01 * peak,
        "force differs by {worst} N of {peak} N"
    );
    let v_t = exact.trace.values(names::TARGET_VELOCITY).unwrap()[n - 1];
    assert!((p.target_velocity_mps[n - 1] - v_t).abs() < 2e-3);
}

#[test]
fn a_body_on_its_suspension_reads_more_than_if_over_m_early_and_conserves_momentum() {
    let mut m = model();
    m.target.as_mut().unwrap().second_mass = Some(SecondMass {
        instrumented_fraction: 0.7,
        frequency_hz: 8.0,
        damping_ratio: 0.2,
        force_on_instrumented: true,
        coupling_restitution: None,
    });
    let p = m.predict(0.0, 2e-4, 1500);
    let peak_i = (0..1500)
        .max_by(|&a, &b| p.force_n[a].total_cmp(&p.force_n[b]))
        .unwrap();
    let early = peak_i / 3;
    assert!(1200.0 * p.target_accel_mps2[early] > 1.1 * p.force_n[early]);
    // The whole vehicle's momentum still follows the impulse: the body alone does not.
    let rigid = model().predict(0.0, 2e-4, 1500);
    assert!((p.target_velocity_mps[1499] - rigid.target_velocity_mps[1499]).abs() > 1e-3);
}

fn diagnose_generated(
    effect: &str,
    seed: u64,
) -> (Diagnosis, fender::synthetic::scenario::Scenario) {
    let dir = tempfile::tempdir().unwrap();
    let s = random_scenario(seed, effect);
    let files = write_case(&s, seed, dir.path()).unwrap();
    (diagnose_case(&Case::load(&files.case).unwrap()).unwrap(), s)
}

#[test]
fn json_follows_the_interchange_contract() {
    let (d, _) = diagnose_generated("sprung_mass", 42);
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    let names = [
        "none",
        "sprung_mass",
        "rate_dependence",
        "tire_forces",
        "fracture",
        "mass_error",
        "sensor_bias",
    ];
    assert!(names.contains(&v["effect"].as_str().unwrap()));
    assert!(
        v["vehicle"].is_null() || ["bullet", "target"].contains(&v["vehicle"].as_str().unwrap())
    );
    let w = v["window_s"].as_array().unwrap();
    assert_eq!(w.len(), 2);
    assert!(w[0].as_f64().unwrap() <= w[1].as_f64().unwrap());
    assert!(!v["explanation"].as_str().unwrap().is_empty());
    assert!(v["parameters"].is_object());
    assert!(v["fit"]["rms_before"].as_f64().unwrap() > 0.0);
    assert!(v["fit"]["rms_after"].as_f64().unwrap() > 0.0);
    let c = v["candidates"].as_array().unwrap();
    assert_eq!(c[0]["effect"], v["effect"]);
    assert!(c
        .iter()
        .all(|c| names.contains(&c["effect"].as_str().unwrap())));
    assert!(c.iter().any(|c| c["effect"] == "none"));
    assert!(c.iter().all(|c| c["rms_after"].as_f64().is_some()));
}

#[test]
fn a_case_without_a_recording_is_an_error_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let curve = dir.path().join("c.csv");
    std::fs::write(&curve, "deformation_m,force_n\n0,0\n0.1,50000\n").unwrap();
    let case = dir.path().join("c.toml");
    std::fs::write(
        &case,
        "[bullet]\nmass_kg = 1000\nimpact_speed_mps = 2\n[target]\nmass_kg = 1000\n[bumper_system]\ncurve = \"c.csv\"\nrestitution = 0.3\n",
    )
    .unwrap();
    let e = diagnose_case(&Case::load(&case).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("recording"), "{e}");
}

#[test]
fn blind_evaluation_on_concealed_effects() {
    let dir = tempfile::tempdir().unwrap();
    let report = evaluate(2026, 10, dir.path()).unwrap();
    println!("{}", report.text());
    let (fp, none) = report.false_positives_on_none();
    assert_eq!(none, 10);
    assert!(report.accuracy() >= 0.9, "accuracy {}", report.accuracy());
    assert!(fp <= 1, "{fp} false positives in {none} none cases");
    assert!(
        report.median_improvement() <= 0.5,
        "median {}",
        report.median_improvement()
    );
}

/// The real barrier test: the diagnosis must locate where the barrier force departs from
/// mass × acceleration (near 30 ms), name a separately moving mass on the bullet (engine and
/// front structure ahead of the crossmember accelerometers) and show the fit improve.
#[test]
fn nhtsa_10146_engine_and_front_move_separately_from_the_crossmember() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if crate::common::nhtsa_dir().is_none() {
        return;
    }
    let case = root.join("models/cases/nhtsa-10146.toml");
    if !case.is_file() {
        println!("skipping: models/cases/nhtsa-10146.toml not present on this branch");
        return;
    }
    let d = diagnose_case(&Case::load(&case).unwrap()).unwrap();
    println!("{}", d.explanation);
    let bullet = &d.evidence.vehicles[0];
    assert!(
        bullet.accel_force_ratio_early < 0.8,
        "{}",
        bullet.accel_force_ratio_early
    );
    assert!(
        bullet.accel_force_ratio_late > 1.1,
        "{}",
        bullet.accel_force_ratio_late
    );
    assert!((bullet.accel_force_largest_departure_s - 0.031).abs() < 0.01);
    assert!(
        d.window_s[0] < 0.031 && d.window_s[1] > 0.031,
        "{:?}",
        d.window_s
    );
    assert_eq!(d.effect, "sprung_mass", "{}", d.explanation);
    assert_eq!(d.vehicle.as_deref(), Some("bullet"));
    assert_eq!(d.parameters["force_on_instrumented_part"], 0.0);
    assert!(d.fit.rms_after < 0.9 * d.fit.rms_before);
}
