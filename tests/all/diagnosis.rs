//! Diagnosis: the augmented model's physics, the JSON contract, the blind evaluation on
//! generated recordings with concealed effects, and the real NHTSA 10146 test.

use fender_core::law::{BumperLaw, PiecewiseLinear, ReboundRule};
use fender_core::model::{simulate, Collision, SimOptions};
use fender_core::names;
use fender_core::recording::{cfc_filter, Cfc};
use fender_core::Case;
use fender_core::Inputs;
use fender_diagnose::Measures;
use fender_diagnose::{diagnose_case, Diagnosis};
use fender_diagnose::{AugmentedModel, SecondMass, Stack, VehicleBlocks};
use fender_synthetic::evaluate;
use fender_synthetic::{harder_scenario, DeformationOutside};
use fender_synthetic::{random_scenario, write_case};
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
    let p = model().predict(0.0, dt, n, &[Cfc::C60]);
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
    m.target.as_mut().unwrap().second_mass = Some(SecondMass::coupling(0.7, 8.0, 0.2, true, None));
    let p = m.predict(0.0, 2e-4, 1500, &[Cfc::C60]);
    let peak_i = (0..1500)
        .max_by(|&a, &b| p.force_n[a].total_cmp(&p.force_n[b]))
        .unwrap();
    let early = peak_i / 3;
    assert!(1200.0 * p.target_accel_mps2[early] > 1.1 * p.force_n[early]);
    // The whole vehicle's momentum still follows the impulse: the body alone does not.
    let rigid = model().predict(0.0, 2e-4, 1500, &[Cfc::C60]);
    assert!((p.target_velocity_mps[1499] - rigid.target_velocity_mps[1499]).abs() > 1e-3);
}

/// The diagnosis of the case file `case` (one input registry for the case and its recording).
fn diagnose_file(case: &Path) -> Diagnosis {
    let inputs = Inputs::new();
    diagnose_case(&inputs, &Case::load(&inputs, case).unwrap()).unwrap()
}

fn diagnose_generated(effect: &str, seed: u64) -> (Diagnosis, fender_synthetic::Scenario) {
    let dir = tempfile::tempdir().unwrap();
    let s = random_scenario(seed, effect);
    let files = write_case(&s, seed, dir.path()).unwrap();
    (diagnose_file(&files.case), s)
}

/// Every `effect` value of the interchange (the generator's effects and `unexplained`).
fn effect_names() -> Vec<&'static str> {
    let mut names = fender_synthetic::EFFECTS.to_vec();
    names.push("unexplained");
    names
}

/// The v2 JSON fields: `effect`, `vehicle`, `window_s`, `explanation`, `parameters`, `fit` with
/// `held_out`, `candidates`, `effects` and `parameter_sd` under the keys of `parameters`.
fn assert_contract(d: &Diagnosis) {
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    assert!(effect_names().contains(&v["effect"].as_str().unwrap()));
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
    let held = &v["fit"]["held_out"];
    assert!(!held["method"].as_str().unwrap().is_empty());
    assert!(held["rms_before"].as_f64().unwrap() > 0.0);
    assert!(held["rms_after"].as_f64().unwrap() > 0.0);
    let c = v["candidates"].as_array().unwrap();
    if v["effect"] != "unexplained" {
        assert_eq!(c[0]["effect"], v["effect"]);
    }
    assert!(c.iter().any(|c| c["effect"] == "none"));
    assert!(c.iter().all(|c| c["rms_after"].as_f64().is_some()));
    let effects = v["effects"].as_array().unwrap();
    if ["none", "unexplained"].contains(&v["effect"].as_str().unwrap()) {
        assert!(effects.is_empty());
    } else {
        assert_eq!(effects[0]["effect"], v["effect"]);
        assert_eq!(effects[0]["vehicle"], v["vehicle"]);
    }
    let sd = v["parameter_sd"].as_object().unwrap();
    for key in sd.keys() {
        assert!(v["parameters"].get(key).is_some(), "parameter_sd key {key}");
    }
}

#[test]
fn json_follows_the_interchange_contract() {
    let (d, _) = diagnose_generated("sprung_mass", 42);
    assert_contract(&d);
    assert_eq!(d.effect, "sprung_mass", "{}", d.explanation);
    // Every fitted parameter has an uncertainty, and the fitted value is several of them from 0.
    for key in ["body_fraction", "frequency_hz", "damping_ratio"] {
        let (v, sd) = (d.parameters[key], d.parameter_sd[key]);
        assert!(
            sd.is_finite() && sd > 0.0 && sd < 0.5 * v,
            "{key}: {v} ± {sd}"
        );
    }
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
    let e = diagnose_case(&Inputs::new(), &Case::load(&Inputs::new(), &case).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("recording"), "{e}");
}

/// A smaller blind evaluation than `examples/blind.rs` (seed 2026): 4 cases per
/// effect of the standard generator.
#[test]
fn blind_evaluation_on_concealed_effects() {
    let dir = tempfile::tempdir().unwrap();
    let report = evaluate(2026, 4, dir.path()).unwrap();
    println!("{}", report.text());
    let (fp, none) = report.false_positives_on_none();
    assert_eq!(none, 4);
    assert!(report.accuracy() >= 0.85, "accuracy {}", report.accuracy());
    assert!(fp <= 1, "{fp} false positives in {none} none cases");
    assert!(
        report.median_held_out() <= 0.5,
        "median held-out {}",
        report.median_held_out()
    );
}

/// The real barrier test: the diagnosis must locate where the barrier force departs from
/// mass × acceleration (near 30 ms) and name the part of the bullet ahead of the crossmember
/// accelerometers: an engine stack that meets the barrier after a gap, confirmed by the engine
/// accelerometers, which no fit uses. The model improves the held-out residual by ≥ 30 % with
/// no channel worse.
#[test]
fn nhtsa_10146_engine_and_front_move_separately_from_the_crossmember() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if crate::common::nhtsa_dir().is_none() {
        return;
    }
    let case = root.join("models/cases/nhtsa-10146.toml");
    let d = diagnose_file(&case);
    println!("{}", d.explanation);
    assert_contract(&d);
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
    let best = d.candidates.iter().find(|c| c.effect != "none").unwrap();
    assert_eq!(best.effect, "sprung_mass");
    assert_eq!(best.vehicle.as_deref(), Some("bullet"));
    assert!(best.parameters.contains_key("stack_gap_m"), "{best:?}");
    assert!(best.rms_after < 0.7 * d.fit.rms_before);
    // The fitted channels stay above their noise (ringing of the body, the barrier's unloading),
    // but the engine accelerometers, which no fit uses, confirm the part directly.
    assert_eq!(d.effect, "sprung_mass", "{}", d.explanation);
    assert_eq!(d.vehicle.as_deref(), Some("bullet"));
    assert!(!d.adequacy.channels_left.is_empty(), "{:?}", d.adequacy);
    let confirmed: Vec<&str> = d
        .adequacy
        .confirmed_by
        .iter()
        .map(|p| p.channel.as_str())
        .collect();
    assert_eq!(confirmed.len(), 2, "{confirmed:?}");
    assert!(
        confirmed.iter().all(|c| c.contains("ENGINE")),
        "{confirmed:?}"
    );
    let h = &d.fit.held_out;
    assert!(h.rms_after <= 0.7 * h.rms_before, "{h:?}");
    assert!(h.channels.iter().all(|c| !c.worse), "{h:?}");
    let engine: Vec<_> = d
        .prediction_test
        .iter()
        .filter(|p| p.measures == Measures::EngineLongitudinal)
        .collect();
    assert_eq!(engine.len(), 2, "{:?}", d.prediction_test);
    for p in &engine {
        println!("{p:?}");
        assert_eq!(p.diagnosed_predicts_better, Some(true), "{p:?}");
    }
    // The bottom-of-engine sensor is declared valid only to 66.9 ms.
    assert!(engine.iter().any(|p| p.compared_s[1] < 0.067));
}

/// The engine stack: the engine reads only its mount's pull until it has travelled the gap, then
/// the stack's pulse stops it; the barrier's impulse equals the momentum lost by body and engine
/// together (the stack's force and the structure's both act on the vehicle).
#[test]
fn an_engine_stack_engages_after_its_gap_and_conserves_momentum() {
    let mut m = model();
    m.target = None;
    m.impact_speed_mps = 8.0;
    let mut part = SecondMass::coupling(0.8, 5.0, 0.3, true, None);
    part.yield_force_n = Some(5.0 * 9.80665 * 360.0);
    part.stack = Some(Stack {
        gap_m: 0.04,
        frequency_hz: 20.0,
        restitution: 0.1,
    });
    m.bullet.second_mass = Some(part);
    let (dt, n) = (1e-4, 3000);
    let p = m.predict(0.0, dt, n, &[]);
    // Before the engine has travelled 4 cm (about 5 ms at 8 m/s) it feels at most its mount.
    let early = (0..40)
        .map(|i| p.bullet_other_accel_mps2[i].abs())
        .fold(0.0, f64::max);
    assert!(
        early <= 5.0 * 9.80665 + 1e-6,
        "engine reads {early} m/s² before the gap closes"
    );
    let hard = p
        .bullet_other_accel_mps2
        .iter()
        .fold(0.0f64, |a, &x| a.min(x));
    assert!(
        hard < -20.0 * 9.80665,
        "the stack never stops the engine: {hard} m/s²"
    );
    let integral = |x: &[f64]| x.iter().sum::<f64>() * dt;
    let impulse = integral(&p.force_n);
    let momentum =
        -(1440.0 * integral(&p.bullet_accel_mps2) + 360.0 * integral(&p.bullet_other_accel_mps2));
    assert!(
        (impulse - momentum).abs() < 0.01 * impulse,
        "impulse {impulse} N·s, momentum lost {momentum} kg·m/s"
    );
}

/// Writes `s` into a temporary folder and diagnoses it from its files.
fn diagnose_scenario(s: &fender_synthetic::Scenario, seed: u64) -> Diagnosis {
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(s, seed, dir.path()).unwrap();
    diagnose_file(&files.case)
}

/// A generated recording without an effect (seed `seed`), prepared for diagnosis.
fn prepared_without_effect(seed: u64) -> fender_diagnose::Prepared {
    let dir = tempfile::tempdir().unwrap();
    let s = random_scenario(seed, "none");
    let files = write_case(&s, seed, dir.path()).unwrap();
    let case = Case::load(&Inputs::new(), &files.case).unwrap();
    let recording =
        fender_core::recording::load_recording(&Inputs::new(), case.recording.as_ref().unwrap())
            .unwrap();
    fender_diagnose::Prepared::new(&Inputs::new(), &case, &recording).unwrap()
}

/// One test over every effect of the library: bounded parameters with names, starting points
/// inside the bounds, `augment` changing the prediction, and a finite own materiality figure
/// with a positive tolerance where the effect reports one.
#[test]
fn every_effect_in_the_library_is_well_formed() {
    use fender_diagnose::{effects, predict};
    let prepared = prepared_without_effect(11);
    let ctx = prepared.context();
    let library = effects::catalogue(&prepared.observation);
    assert!(library.len() >= 10, "{} effects", library.len());
    for e in &library {
        let params = e.parameters(&ctx);
        assert!(!params.is_empty(), "{} has no parameters", e.name());
        let mut names: Vec<&str> = params.iter().map(|p| p.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), params.len(), "{}: duplicate names", e.name());
        for p in &params {
            assert!(!p.name.is_empty() && p.lower.is_finite() && p.upper.is_finite());
            assert!(p.lower < p.upper, "{} {}", e.name(), p.name);
        }
        let starts = e.starts(&ctx);
        assert!(!starts.is_empty(), "{} has no start", e.name());
        for start in &starts {
            assert_eq!(start.len(), params.len(), "{}", e.name());
            for (x, p) in start.iter().zip(&params) {
                assert!(
                    x >= &p.lower && x <= &p.upper,
                    "{} {} = {x}",
                    e.name(),
                    p.name
                );
            }
        }
        let mut model = prepared.baseline.clone();
        e.augment(&mut model, &starts[0]);
        let p = predict(&ctx, &model);
        let changed = p
            .bullet_accel_mps2
            .iter()
            .chain(&p.target_accel_mps2)
            .chain(&p.force_n)
            .zip(
                prepared
                    .baseline_prediction
                    .bullet_accel_mps2
                    .iter()
                    .chain(&prepared.baseline_prediction.target_accel_mps2)
                    .chain(&prepared.baseline_prediction.force_n),
            )
            .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + b.abs()));
        assert!(
            changed,
            "{} ({:?}) does not change the prediction",
            e.name(),
            e.vehicle()
        );
        let reported = e.reported(&ctx, &starts[0]);
        for name in &names {
            assert!(
                reported.iter().any(|(k, _)| k == name),
                "{} {name}",
                e.name()
            );
        }
        assert!(!e.meaning(&ctx, &starts[0]).is_empty());
        if let Some((figure, size, tolerance)) = e.own_size(&ctx, &starts[0]) {
            assert!(
                !figure.is_empty() && size.is_finite() && tolerance > 0.0,
                "{} own figure {figure} = {size}, tolerance {tolerance}",
                e.name()
            );
        }
    }
}

/// The building brake force says when it began: before first contact the bullet decelerated
/// before the impact, after it the brake acts during the crash only.
#[test]
fn a_brake_force_is_described_before_or_after_first_contact_as_fitted() {
    use fender_diagnose::effects;
    let prepared = prepared_without_effect(11);
    let ctx = prepared.context();
    let library = effects::catalogue(&prepared.observation);
    let building = library
        .iter()
        .find(|e| {
            e.name() == "tire_forces"
                && e.parameters(&ctx).iter().any(|p| p.name == "brake_onset_s")
        })
        .expect("the building brake force is in the library");
    let before = building.meaning(&ctx, &[2000.0, -0.1, 0.05]);
    assert!(
        before.contains("100 ms before first contact") && before.contains("before the impact"),
        "{before}"
    );
    let after = building.meaning(&ctx, &[2000.0, 0.03, 0.05]);
    assert!(
        after.contains("30 ms after first contact") && !after.contains("before the impact"),
        "{after}"
    );
}

/// A deformation sensor that reads zero, or holds its last value, after separation is no crash
/// physics: a recording without an effect stays `none`, and the convention is detected.
#[test]
fn deformation_read_as_zero_or_held_outside_contact_is_no_effect() {
    for (outside, detected) in [
        (DeformationOutside::Zero, "zero_outside_contact"),
        (DeformationOutside::Hold, "holds_last_value"),
    ] {
        let mut s = random_scenario(31, "none");
        s.has_deformation = true;
        s.deformation_outside = outside;
        let d = diagnose_scenario(&s, 31);
        let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
        assert_eq!(
            v["measurement"]["deformation_convention"], detected,
            "{outside:?}"
        );
        assert_eq!(d.effect, "none", "{outside:?}: {}", d.explanation);
        assert!(
            d.fit.rms_before < 4.0 * d.noise_floor,
            "{outside:?}: {} against {}",
            d.fit.rms_before,
            d.noise_floor
        );
    }
}

/// Accelerometers only: IF comes from M·A, the diagnosis runs, names the effect and says what it
/// can no longer tell apart; `check` and `derive-curve` run on the same recording.
#[test]
fn an_accelerometer_only_recording_is_diagnosed_checked_and_derived() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = random_scenario(5, "sensor_bias");
    s.has_force = false;
    let files = write_case(&s, 5, dir.path()).unwrap();
    let case = Case::load(&Inputs::new(), &files.case).unwrap();
    let d = diagnose_case(&Inputs::new(), &case).unwrap();
    assert_contract(&d);
    assert_eq!(d.effect, "sensor_bias", "{}", d.explanation);
    assert!(!d.confounded_without_force.is_empty());
    assert!(
        d.explanation.contains("no force channel"),
        "{}",
        d.explanation
    );
    let recording =
        fender_core::recording::load_recording(&Inputs::new(), case.recording.as_ref().unwrap())
            .unwrap();
    let checks = fender_core::recording::run_checks(&case.test_inputs(), &recording);
    let forces = checks
        .iter()
        .find(|c| c.name == "impact_forces_agree")
        .unwrap();
    assert_ne!(
        forces.status,
        fender_core::recording::Status::Skipped,
        "{}",
        forces.message
    );
    let span = fender_core::recording::crash_span(
        &recording.trace,
        &case.test_inputs(),
        case.recording.as_ref().unwrap(),
    )
    .unwrap();
    let curve =
        fender_core::recording::derive_curve(&case.test_inputs(), &recording, &span, &case.path)
            .unwrap();
    assert!(
        curve.force_source.contains("inferred"),
        "{}",
        curve.force_source
    );
    assert!(curve.rows.len() > 10);
}

/// Without a force channel the impact force is inferred from an accelerometer, taken from its
/// resting level: a target accelerometer whose zero offset exceeds its whole crash pulse (an axis
/// that sees part of gravity, say) is a sensor bias, not a recording without an impact.
#[test]
fn an_accelerometer_only_recording_with_an_offset_larger_than_its_pulse_is_diagnosed() {
    use fender_core::Role;
    use fender_synthetic::TrueEffect;
    let dir = tempfile::tempdir().unwrap();
    let mut s = random_scenario(3, "none");
    s.has_force = false;
    // A gentle crash, whose target pulse (about 1 g) an offset of 1–2 g exceeds.
    s.impact_speed_mps = 0.3;
    let target_peak = |s: &fender_synthetic::Scenario, name: &str| {
        let files = write_case(s, 3, &dir.path().join(name)).unwrap();
        let case = Case::load(&Inputs::new(), &files.case).unwrap();
        let recording = fender_core::recording::load_recording(
            &Inputs::new(),
            case.recording.as_ref().unwrap(),
        )
        .unwrap();
        let peak = recording
            .trace
            .values(names::TARGET_ACCEL)
            .unwrap()
            .iter()
            .fold(f64::NEG_INFINITY, |m, &a| m.max(a));
        (case, peak)
    };
    let (_, pulse) = target_peak(&s, "plain");
    s.effect = TrueEffect::SensorBias {
        vehicle: Role::Target,
        offset_mps2: -1.3 * pulse,
    };
    let (case, peak) = target_peak(&s, "offset");
    assert!(
        peak < 0.0 && pulse < 2.0 * 9.81,
        "the pulse ({pulse} m/s²) must stay below zero on the offset: peak {peak} m/s²"
    );
    let d = diagnose_case(&Inputs::new(), &case).unwrap();
    assert_contract(&d);
    assert_named(&d, "sensor_bias", Some("target"));
}

/// A force channel that reads zero throughout carries no measurement: the reader drops it (with a
/// warning naming it), and the diagnosis infers the impact force from the accelerometers instead
/// of "explaining" a zero force.
#[test]
fn an_all_zero_force_channel_is_dropped_and_the_force_inferred() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = random_scenario(8, "none");
    s.plate_mass_kg = None;
    let files = write_case(&s, 8, dir.path()).unwrap();
    let rec = dir.path().join(format!("{}_rec.csv", s.name));
    let text = std::fs::read_to_string(&rec).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "contact_force_n").unwrap();
    let mut out = header.join(",") + "\n";
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(String::from).collect();
        cells[col] = "0".into();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    std::fs::write(&rec, out).unwrap();
    let d = diagnose_file(&files.case);
    let json = d.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let source = v["measurement"]["force_source"]
        .as_str()
        .unwrap_or_default();
    assert!(source.contains("inferred"), "force source: {source}");
    assert!(
        v["effect"] == "none" || v["effect"] == "unexplained",
        "a dead load cell must not be explained by an effect: {}",
        v["effect"]
    );
}

/// Physics outside the vocabulary (a yawing, offset impact) is `unexplained`, with the misfit
/// located, rather than a confident in-vocabulary effect.
#[test]
fn out_of_vocabulary_physics_is_unexplained() {
    let mut s = harder_scenario(3, "unexplained");
    s.out_of_vocabulary = Some(fender_synthetic::OutOfVocabulary::Yaw {
        final_angle_rad: 1.0,
    });
    let d = diagnose_scenario(&s, 3);
    assert_contract(&d);
    assert_eq!(d.effect, "unexplained", "{}", d.explanation);
    let m = d.misfit.as_ref().expect("misfit described");
    assert!(!m.channels.is_empty());
}

/// NHTSA 10146 with its vehicle accelerometers only: IF is inferred from M·A (Eq. 3), and the
/// barrier force the case leaves out checks that inference; the diagnosis runs on it.
#[test]
fn nhtsa_10146_accelerometers_only_infer_the_barrier_force() {
    use fender_core::recording::PaperQuantities;
    if crate::common::nhtsa_dir().is_none() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let accel = Case::load(
        &Inputs::new(),
        &root.join("models/cases/nhtsa-10146-accel.toml"),
    )
    .unwrap();
    let full = Case::load(&Inputs::new(), &root.join("models/cases/nhtsa-10146.toml")).unwrap();
    let a =
        fender_core::recording::load(&Inputs::new(), accel.recording.as_ref().unwrap()).unwrap();
    let f = fender_core::recording::load(&Inputs::new(), full.recording.as_ref().unwrap()).unwrap();
    assert!(a.values(names::CONTACT_FORCE).is_none());
    let q = PaperQuantities::from_trace(&a, &accel.test_inputs());
    assert!(q.impact_force_inferred(), "{}", q.impact_force_source);
    let inferred = q.impact_force_n.as_ref().unwrap();
    let barrier = f.values(names::CONTACT_FORCE).unwrap();
    let zero = a.index_at(0.0);
    let end = a.index_at(0.12);
    let impulse = |x: &[f64]| x[zero..end].iter().sum::<f64>() * a.dt_s;
    let ratio = impulse(inferred) / impulse(barrier);
    println!("inferred / barrier impulse over 0-120 ms: {ratio:.3}");
    assert!((0.9..=1.05).contains(&ratio), "impulse ratio {ratio}");
    // The crossmember sees the pulse later and lower than the barrier: the front structure and
    // engine ahead of it take the first ~30 ms (the sprung-mass signature).
    let peak_at = |x: &[f64]| {
        (zero..end)
            .max_by(|&i, &j| x[i].total_cmp(&x[j]))
            .map(|i| a.time(i))
            .unwrap()
    };
    println!(
        "peaks: inferred {:.1} ms, barrier {:.1} ms",
        peak_at(inferred) * 1e3,
        peak_at(barrier) * 1e3
    );
    let d = diagnose_case(&Inputs::new(), &accel).unwrap();
    println!("{}", d.explanation);
    assert_contract(&d);
    assert!(!d.confounded_without_force.is_empty());
}

/// The blind scoring counts a single-effect recording named with a spurious second effect as
/// wrong (it used to count as right, since the first effect matched).
#[test]
fn a_spurious_second_effect_is_scored_wrong() {
    let s = random_scenario(4, "sensor_bias");
    let vehicle = s.effect.vehicle().expect("a per-vehicle effect").name();
    let named = |effects: &[(&str, Option<&str>)]| fender_synthetic::CaseResult {
        scenario: s.clone(),
        found_effect: effects[0].0.into(),
        found_vehicle: effects[0].1.map(String::from),
        found_effects: effects
            .iter()
            .map(|(e, v)| (e.to_string(), v.map(String::from)))
            .collect(),
        kind: "sensor_bias".into(),
        signal_to_noise: 10.0,
        held_out_ratio: 0.1,
        rms_before: 0.1,
        rms_after: 0.01,
        parameter_errors: Vec::new(),
        refusal: None,
    };
    let alone = named(&[("sensor_bias", Some(vehicle))]);
    assert!(alone.effect_correct() && alone.vehicle_correct());
    let with_tire = named(&[
        ("sensor_bias", Some(vehicle)),
        ("tire_forces", Some(vehicle)),
    ]);
    assert!(!with_tire.effect_correct());
}

/// A bullet accelerometer offset of 2.7 m/s² integrates into the velocities at separation, so
/// that Eq. 8 gives no restitution; with none in the case and no rebound rows the diagnosis used
/// to refuse the recording. It now starts the rebound line from a neutral value, refines it,
/// and finds the offset (harder generator, case seed 10000064).
#[test]
fn a_recording_without_an_eq8_restitution_is_diagnosed_not_refused() {
    let dir = tempfile::tempdir().unwrap();
    let s = harder_scenario(10_000_064, "sensor_bias");
    let files = write_case(&s, 10_000_064, dir.path()).unwrap();
    let d = diagnose_file(&files.case);
    assert!(
        d.explanation.contains("Eq. 8 gives no restitution"),
        "{}",
        d.explanation
    );
    assert_eq!(d.effect, "sensor_bias", "{}", d.explanation);
    assert_eq!(d.vehicle.as_deref(), Some("bullet"));
}

/// Makes `s` a quiet recording: low sensor noise and an exact QS curve.
fn quieted(s: &mut fender_synthetic::Scenario) {
    s.accel_noise_mps2 = 0.02;
    s.force_noise_n = 2.0;
    s.deformation_noise_m = 1e-5;
    s.curve_noise = 0.0;
}

/// A quiet recording makes a 0.6 % mass error statistically adequate, but it changes no figure a
/// reconstruction reports beyond its tolerance: the answer is `none` (verdict `immaterial`), and
/// the JSON says by how much it would have changed what. The same recording with a 15 % error
/// names it, and its materiality is reported as material.
#[test]
fn an_adequate_but_immaterial_effect_is_not_named() {
    use fender_core::Role;
    use fender_synthetic::TrueEffect;
    let quiet = |change: f64| {
        let mut s = random_scenario(21, "none");
        s.effect = TrueEffect::MassError {
            vehicle: Role::Target,
            true_mass_kg: s.target_mass_kg * (1.0 + change),
        };
        quieted(&mut s);
        s
    };
    let tiny = diagnose_scenario(&quiet(0.006), 21);
    let v: serde_json::Value = serde_json::from_str(&tiny.to_json()).unwrap();
    assert_eq!(v["verdict"], "immaterial", "{}", tiny.explanation);
    assert_eq!(tiny.effect, "none");
    assert!(tiny.effects.is_empty());
    let m = &v["materiality"];
    assert_eq!(m["material"], false);
    assert!(m["relative_change"].as_f64().unwrap() < m["tolerance"].as_f64().unwrap());
    assert!(
        tiny.explanation.contains("paper's model stands"),
        "{}",
        tiny.explanation
    );

    let large = diagnose_scenario(&quiet(0.15), 21);
    let v: serde_json::Value = serde_json::from_str(&large.to_json()).unwrap();
    assert_eq!(large.effect, "mass_error", "{}", large.explanation);
    assert_eq!(v["materiality"]["material"], true);
}

/// Delays column `column` of the recording CSV of `case` by `rows` samples (the first value held
/// before it), as a sensor that runs late would.
fn delay_column(case: &std::path::Path, column: &str, rows: usize) {
    let name = case.file_stem().unwrap().to_string_lossy().to_string();
    let rec = case.with_file_name(format!("{name}_rec.csv"));
    rewrite_column(&rec, column, |x| {
        (0..x.len())
            .map(|i| format!("{}", x[i.saturating_sub(rows)]))
            .collect()
    });
}

/// A deformation sensor that runs 0.6 ms late is a sensor, not crash physics: a quiet recording
/// without an effect stays `none`, and the lag is measured (JSON `sensor_lag_s`) to within a
/// tenth of a millisecond.
#[test]
fn a_sensor_that_runs_late_is_aligned_not_explained() {
    let mut s = random_scenario(33, "none");
    s.has_deformation = true;
    s.sample_dt_s = 2e-4;
    s.deformation_noise_m = 2e-5;
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(&s, 33, dir.path()).unwrap();
    delay_column(&files.case, "deformation_m", 3);
    let d = diagnose_file(&files.case);
    assert_eq!(d.effect, "none", "{}", d.explanation);
    let lag = d.sensor_lag_s["deformation"];
    assert!((lag - 6e-4).abs() < 1e-4, "deformation lag {lag} s");
    for (channel, lag) in &d.sensor_lag_s {
        if channel != "deformation" {
            assert!(lag.abs() < 1e-4, "{channel} lag {lag} s");
        }
    }
}

/// A 1.5 g offset of the bullet's accelerometer, in a recording whose force comes from the load
/// cells by Eq. 1 (so the offset enters the force channel as well, as −M_BP·offset): the channel
/// is not flipped for the opposite sign convention, and the offset is found.
#[test]
fn a_large_offset_is_found_and_not_taken_for_the_opposite_sign() {
    use fender_core::Role;
    use fender_synthetic::TrueEffect;
    let mut s = random_scenario(9, "none");
    s.effect = TrueEffect::SensorBias {
        vehicle: Role::Bullet,
        offset_mps2: 15.0,
    };
    s.plate_mass_kg = Some(180.0);
    s.pre_impact_s = 0.03;
    let d = diagnose_scenario(&s, 9);
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    assert_eq!(v["measurement"]["flipped_channels"], serde_json::json!([]));
    assert_eq!(
        v["measurement"]["force_source"],
        "loadcell_force_n with Eq. 1"
    );
    assert_eq!(
        (d.effect.as_str(), d.vehicle.as_deref()),
        ("sensor_bias", Some("bullet")),
        "{}",
        d.explanation
    );
    assert!((d.parameters["accel_offset_mps2"] - 15.0).abs() < 0.5);
}

/// A bullet braking into the crash: before the onset its accelerometer reads nothing, while the
/// brake builds it reads the share built so far (μ·m·g·(t − onset)/ramp over the vehicle's mass),
/// and the brake keeps building through the contact, so the bullet ends slower than with the
/// brake held at its share at contact.
#[test]
fn a_brake_building_into_the_crash_decelerates_the_bullet_as_it_builds() {
    use fender_diagnose::TireForce;
    let dt = 2e-4;
    let start = -0.2;
    let n = 2500;
    let building = TireForce {
        onset_s: -0.1,
        ramp_s: 0.2,
        ..TireForce::constant(8000.0, 9600.0)
    };
    let mut m = model();
    m.bullet.tire = Some(building);
    let p = m.predict(start, dt, n, &[]);
    let at = |t: f64| ((t - start) / dt).round() as usize;
    assert!(p.bullet_accel_mps2[at(-0.15)].abs() < 1e-9);
    let expected = -8000.0 * (-0.05 - -0.1) / 0.2 / 1800.0;
    assert!((p.bullet_accel_mps2[at(-0.05)] - expected).abs() < 1e-6);
    // Held at the share it had reached at contact, the brake takes less speed off.
    let mut held = model();
    held.bullet.tire = Some(TireForce::constant(4000.0, 4800.0));
    let q = held.predict(start, dt, n, &[]);
    let end = n - 1;
    assert!(p.bullet_velocity_mps[end] < q.bullet_velocity_mps[end] - 0.01);
}

/// A bullet braking hard at a low impact speed decelerates before the impact and comes to rest
/// soon after it: its accelerometer then rises from the braking level back to zero, which a
/// polarity test over a fixed span reads as the opposite convention. Judged on the crash pulse,
/// the channel keeps its sign and the brake is found.
#[test]
fn a_braking_bullet_that_stops_after_the_crash_keeps_its_sign() {
    let mut s = braked(41, fender_core::Role::Bullet, 0.75);
    s.impact_speed_mps = 1.2;
    s.pre_impact_s = 0.03;
    s.duration_s = 0.35;
    let d = diagnose_scenario(&s, 41);
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    assert_eq!(v["measurement"]["flipped_channels"], serde_json::json!([]));
    assert_named(&d, "tire_forces", Some("bullet"));
}

/// A standard scenario whose `who` is braked with a kinetic friction coefficient `mu` (static
/// 0.9), and nothing else.
fn braked(seed: u64, who: fender_core::Role, mu: f64) -> fender_synthetic::Scenario {
    use fender_core::Role;
    use fender_synthetic::TrueEffect;
    let mut s = random_scenario(seed, "none");
    let mass = match who {
        Role::Bullet => s.bullet_mass_kg,
        Role::Target => s.target_mass_kg,
    };
    s.effect = TrueEffect::TireForces {
        vehicle: who,
        kinetic_n: mu * mass * 9.81,
        static_n: 0.9 * mass * 9.81,
    };
    s
}

/// Asserts that `d` names `effect` on `vehicle`.
fn assert_named(d: &Diagnosis, effect: &str, vehicle: Option<&str>) {
    assert_eq!(
        (d.effect.as_str(), d.vehicle.as_deref()),
        (effect, vehicle),
        "{}",
        d.explanation
    );
}

/// A power-law (Cowper–Symonds) rate term raises the plastic flow stress while the bumpers
/// compress; the elastic unloading has none: after the maximum deformation the force is the
/// rebound line's from that maximum, at every sample.
#[test]
fn a_power_law_rate_term_acts_while_compressing_only() {
    let dt = 1e-5;
    let mut m = model();
    m.contact.rate_power_gain = 0.4;
    m.contact.rate_power_exponent = 0.3;
    m.contact.rate_reference_mps = m.impact_speed_mps;
    let p = m.predict(0.0, dt, 30_000, &[]);
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |a, &b| a.max(b));
    // Early in compression, near the impact speed, the force is well above the QS curve.
    let early = p.deformation_m.iter().position(|&x| x >= 0.01).unwrap();
    let qs = m.law.compression().force(p.deformation_m[early]);
    assert!(
        p.force_n[early] > 1.2 * qs,
        "{} N against QS {qs} N",
        p.force_n[early]
    );
    let (i_max, chi_max) = p
        .deformation_m
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
    let rebound = m.law.rebound_branch(chi_max);
    let mut compared = 0;
    for i in i_max + 1..p.force_n.len() {
        if p.force_n[i] <= 0.0 {
            break;
        }
        let line = rebound.force(p.deformation_m[i]).max(0.0);
        assert!(
            (p.force_n[i] - line).abs() < 2e-3 * peak(&p.force_n),
            "sample {i}: {} N against the rebound line's {line} N",
            p.force_n[i]
        );
        compared += 1;
    }
    assert!(compared > 100, "only {compared} rebound samples");
}

/// Removes column `column` from the recording CSV of `case`, as a test without that sensor.
fn drop_column(case: &std::path::Path, column: &str) {
    let name = case.file_stem().unwrap().to_string_lossy().to_string();
    let rec = case.with_file_name(format!("{name}_rec.csv"));
    let text = std::fs::read_to_string(&rec).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let j = header
        .iter()
        .position(|h| *h == column)
        .expect("column present");
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(j);
            cells.join(",")
        })
        .collect();
    std::fs::write(&rec, out.join("\n") + "\n").unwrap();
}

/// Without a bullet accelerometer, Eq. 8 still comes from the recording: the bullet's velocity
/// at separation is the impact speed less the impulse of the measured contact force on its mass
/// (Eq. 3).
#[test]
fn eq8_without_a_bullet_accelerometer_comes_from_the_force_impulse() {
    let mut s = random_scenario(17, "none");
    s.plate_mass_kg = None;
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(&s, 17, dir.path()).unwrap();
    drop_column(&files.case, names::BULLET_ACCEL);
    let d = diagnose_file(&files.case);
    assert!(
        !d.explanation.contains("Eq. 8 gives no restitution"),
        "{}",
        d.explanation
    );
    assert!(
        (d.restitution_eq8 - s.restitution).abs() < 0.05,
        "Eq. 8 {} against the true {}",
        d.restitution_eq8,
        s.restitution
    );
    assert_eq!(d.effect, "none", "{}", d.explanation);
}

/// A target held hard on its brakes, in a record without a pre-impact segment: it stops soon
/// after the first contact and the bullet hits it again (at about 0.18 s). The second impact is
/// crash physics, not noise: the noise comes from the tail after the last contact, so the force
/// channel's noise stays below the white noise the generator added before the CFC 60 filter
/// (with the second impact in the tail it read 818 N against at most 339 N), and the brake is
/// named.
#[test]
fn a_second_impact_is_not_taken_for_noise() {
    let mut s = braked(52, fender_core::Role::Target, 0.8);
    s.pre_impact_s = 0.0;
    s.duration_s = 0.4;
    let d = diagnose_scenario(&s, 52);
    assert!(
        d.noise_source.contains("last contact"),
        "{}",
        d.noise_source
    );
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    let force_noise = v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["channel"] == "impact_force")
        .and_then(|c| c["noise"].as_f64())
        .expect("a force channel with its noise");
    assert!(
        force_noise < s.force_noise_n,
        "force noise {force_noise} N against the {} N added",
        s.force_noise_n
    );
    assert_named(&d, "tire_forces", Some("target"));
}

/// Load cells behind a bumper plate, and no bullet accelerometer for Eq. 1: the plate decelerates
/// with the bullet as a whole, so IF = F_LC/(1 − M_BP/M_B). A recording without an effect stays
/// `none` (with the plate's inertia left out, IF ran 8 % low and a mass error and a fracture were
/// named together).
#[test]
fn load_cells_without_a_bullet_accelerometer_carry_the_plate_with_the_bullet() {
    let s = random_scenario(17, "none");
    assert!(s.plate_mass_kg.is_some(), "the scenario has load cells");
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(&s, 17, dir.path()).unwrap();
    drop_column(&files.case, names::BULLET_ACCEL);
    let d = diagnose_file(&files.case);
    assert_eq!(d.effect, "none", "{}", d.explanation);
    assert!(d.effects.is_empty(), "{}", d.explanation);
}

/// The diagnosis of a committed independent-generator case, `tests/independent/cases/NAME`.
fn independent_case(name: &str) -> Diagnosis {
    let case = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/independent/cases")
        .join(name)
        .join("case.toml");
    diagnose_file(&case)
}

/// A recording of the independent generator (`tests/independent/gen.py --seed 8 --deformation
/// without`, case c16: the bullet is 8 % lighter than stated, accelerometers only, 22 ms after
/// separation). The mass error is named alone, with the true mass: the adequacy floor allows the
/// quiet tail's scatter, so the mass error alone is adequate.
#[test]
fn a_bullet_mass_error_on_accelerometers_only_is_named_alone() {
    let d = independent_case("s8-without-c16");
    assert_named(&d, "mass_error", Some("bullet"));
    assert_eq!(d.effects.len(), 1, "{}", d.explanation);
    let true_mass = 1423.107;
    assert!((d.parameters["true_mass_kg"] / true_mass - 1.0).abs() < 0.02);
}

/// A recording of the independent generator (`--seed 2 --deformation without`, case c11): 13 %
/// of the bullet (280 kg) rides on mounts at 11.5 Hz. The sprung mass alone leaves one channel
/// above its floors; with a small bullet accelerometer offset every channel is adequate, but the
/// offset's BIC gain over the sprung mass alone is below the margin. The sprung mass is named,
/// the offset is not, and the explanation says why (the pair rule; before it, `unexplained`).
#[test]
fn a_second_effect_adequacy_needs_but_the_evidence_does_not_is_not_named() {
    let d = independent_case("s2-without-c11");
    assert_named(&d, "sprung_mass", Some("bullet"));
    assert_eq!(d.effects.len(), 1, "{}", d.explanation);
    assert!(
        d.explanation
            .contains("Only with it does the fit pass the adequacy test"),
        "{}",
        d.explanation
    );
    let part_kg = 280.33;
    let body_fraction = d.parameters["body_fraction"];
    let part = (1.0 - body_fraction) * d.parameters["body_mass_kg"] / body_fraction;
    assert!((part / part_kg - 1.0).abs() < 0.25, "part {part} kg");
}

/// A recording of the independent generator (`--seed 10 --deformation without`, case c29): the
/// target weighs 1272 kg, not the stated 1411 kg. The pre-impact record is 22 ms; after the
/// crash, with the target rolling, its accelerometer scatters about twice as much as before it.
/// The adequacy test allows the quiet tail's scatter where it is the larger: the mass error is
/// named (before, the target accelerometer stayed above 3 of its pre-impact noise floors, and it
/// was `unexplained`).
#[test]
fn a_target_noisier_after_the_crash_than_at_rest_still_gets_its_effect() {
    let d = independent_case("s10-without-c29");
    assert_named(&d, "mass_error", Some("target"));
    let true_mass = 1272.306;
    assert!(
        (d.parameters["true_mass_kg"] / true_mass - 1.0).abs() < 0.03,
        "{}",
        d.parameters["true_mass_kg"]
    );
}

/// A recording of the independent generator (`--seed 2 --deformation with`, case c35): the
/// target's accelerometer reads 1.2 g too much (−11.74 m/s²). The offset fits every channel it
/// touches to its noise floors; the deformation channel, which an offset cannot touch, comes out
/// 2 % above the paper's model's there. A bystander channel like that need only not get clearly
/// worse: the offset is named (before, the deformation channel was left, and it was
/// `unexplained`).
#[test]
fn a_bystander_channel_need_only_not_get_clearly_worse() {
    let d = independent_case("s2-with-c35");
    assert_named(&d, "sensor_bias", Some("target"));
    assert!((d.parameters["accel_offset_mps2"] + 11.74).abs() < 0.3);
}

/// A deformation sensor that reads compression as negative (a string potentiometer wired the
/// other way): the channel is flipped, said so, and the diagnosis is that of the recording with
/// the interchange's sign. With and without a force channel. The sensor keeps reading the signed
/// separation after the crash; in this recording it grows to several times the crush within
/// 0.2 s of contact, which is no reason to flip the channel: without a force, its sign is judged
/// on the accelerometers' pulse.
#[test]
fn a_deformation_recorded_negative_in_compression_is_flipped() {
    for has_force in [true, false] {
        let mut s = random_scenario(19, "none");
        s.has_deformation = true;
        s.has_force = has_force;
        s.deformation_outside = DeformationOutside::Signed;
        // A record that runs on well after the crash.
        s.duration_s = s.duration_s.max(0.4);
        let dir = tempfile::tempdir().unwrap();
        let files = write_case(&s, 19, dir.path()).unwrap();
        let case = Case::load(&Inputs::new(), &files.case).unwrap();
        let flipped = |d: &Diagnosis| {
            let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
            v["measurement"]["flipped_channels"].clone()
        };
        let reference = diagnose_case(&Inputs::new(), &case).unwrap();
        assert_eq!(
            flipped(&reference),
            serde_json::json!([]),
            "force {has_force}"
        );
        let file = &case.recording.as_ref().unwrap().file;
        rewrite_column(file, names::DEFORMATION, |x| {
            x.iter().map(|v| format!("{}", -v)).collect()
        });
        let d = diagnose_case(&Inputs::new(), &case).unwrap();
        assert_eq!(
            flipped(&d),
            serde_json::json!(["deformation"]),
            "force {has_force}"
        );
        assert_eq!(
            (d.effect.as_str(), d.vehicle.as_deref()),
            (reference.effect.as_str(), reference.vehicle.as_deref()),
            "{}",
            d.explanation
        );
        assert!(
            (d.fit.rms_before - reference.fit.rms_before).abs() < 1e-6 * reference.fit.rms_before
        );
    }
}

/// Rewrites column `column` of the recording CSV `file`: `f` maps the column's values to new ones.
fn rewrite_column(file: &Path, column: &str, f: impl FnOnce(Vec<f64>) -> Vec<String>) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let j = rows[0]
        .iter()
        .position(|h| h == column)
        .expect("column present");
    let values = rows[1..].iter().map(|r| r[j].parse().unwrap()).collect();
    for (row, v) in rows[1..].iter_mut().zip(f(values)) {
        row[j] = v;
    }
    let out: Vec<String> = rows.iter().map(|r| r.join(",")).collect();
    std::fs::write(file, out.join("\n") + "\n").unwrap();
}

/// A peak written at a coarse resolution repeats its value over a few samples and is compared;
/// an accelerometer held at its range for much longer than that lost samples, which are left out
/// of the comparison, so the recording still shows no effect.
#[test]
fn a_coarsely_written_peak_is_compared_and_a_clipped_accelerometer_is_not() {
    let mut s = random_scenario(23, "none");
    s.has_deformation = true;
    s.sample_dt_s = 5e-5;
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(&s, 23, dir.path()).unwrap();
    let case = Case::load(&Inputs::new(), &files.case).unwrap();
    let file = case.recording.as_ref().unwrap().file.clone();
    let clipped = |d: &Diagnosis| {
        let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
        v["measurement"]["clipped_channels"].clone()
    };

    // Deformation written to the micrometre: its peak repeats, and nothing is clipped.
    let mut repeats = 0;
    rewrite_column(&file, names::DEFORMATION, |x| {
        let peak = x.iter().copied().fold(f64::MIN, f64::max);
        let written: Vec<String> = x.iter().map(|v| format!("{v:.6}")).collect();
        repeats = written
            .iter()
            .filter(|w| **w == format!("{peak:.6}"))
            .count();
        written
    });
    assert!(repeats >= 3, "the peak is written {repeats} times");
    let coarse = diagnose_case(&Inputs::new(), &case).unwrap();
    assert_eq!(clipped(&coarse), serde_json::json!([]));
    assert_eq!(coarse.effect, "none", "{}", coarse.explanation);

    // The target's accelerometer saturates at 60 % of its peak.
    let mut limit = 0.0;
    rewrite_column(&file, names::TARGET_ACCEL, |x| {
        limit = 0.6 * x.iter().copied().fold(f64::MIN, f64::max);
        x.iter().map(|v| format!("{}", v.min(limit))).collect()
    });
    assert!(limit > 0.0);
    let d = diagnose_case(&Inputs::new(), &case).unwrap();
    let marked = clipped(&d);
    assert_eq!(marked[0]["channel"], names::TARGET_ACCEL, "{marked}");
    assert!(marked[0]["samples"].as_u64().unwrap() > 20, "{marked}");
    assert_eq!(d.effect, "none", "{}", d.explanation);
}

/// A quiet recording with 10 % of the target's mass on a stiff, well-damped mount: the sprung
/// mass moves ΔV and the separation speed by less than their tolerances, but a vehicle that is
/// 10 % not rigid is a finding, so it is named, its materiality figure being the separately
/// moving share.
#[test]
fn a_separately_moving_tenth_of_the_mass_is_material() {
    use fender_core::Role;
    use fender_synthetic::TrueEffect;
    let mut s = random_scenario(21, "none");
    s.effect = TrueEffect::SprungMass {
        vehicle: Role::Target,
        body_fraction: 0.9,
        frequency_hz: 25.0,
        damping_ratio: 0.25,
        gap_m: 0.0,
    };
    quieted(&mut s);
    let d = diagnose_scenario(&s, 21);
    let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    assert_eq!(
        (d.effect.as_str(), d.vehicle.as_deref()),
        ("sprung_mass", Some("target")),
        "{}",
        d.explanation
    );
    let m = &v["materiality"];
    assert_eq!(m["figure"], "separately_moving_share", "{m}");
    assert!(
        (m["relative_change"].as_f64().unwrap() - 0.1).abs() < 0.02,
        "{m}"
    );
    assert_eq!(m["material"], true);
}
