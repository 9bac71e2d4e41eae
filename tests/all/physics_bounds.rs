//! Every answer checked against physics before it is written (docs/hardening.md, "The answer
//! check"): the answers that broke momentum, restitution, energy or interpenetration are
//! refused with their figures and likely cause; coefficients beyond physics and curves the
//! solver cannot resolve are refused by the readers; answers beyond the curve's extent are
//! refused; inputs outside the paper's validated envelope run with a warning.

use crate::common::{fender, repo};
use std::path::{Path, PathBuf};
use std::process::Output;

/// The paper's curve A (ends at 10.5 cm) beside a case written into `dir`; returns the case.
fn case_in(dir: &Path, bullet: &str, target: &str, system: &str) -> PathBuf {
    std::fs::copy(repo().join("models/systems/A_qs.csv"), dir.join("A_qs.csv")).unwrap();
    let case = dir.join("c.toml");
    let text = format!(
        "name = \"c\"\n[bullet]\n{bullet}\n[target]\n{target}\n[bumper_system]\n\
         curve = \"A_qs.csv\"\nrestitution = 0.5\n{system}\n"
    );
    std::fs::write(&case, text).unwrap();
    case
}

/// Runs fender with `args` in `dir`.
fn run(dir: &Path, args: &[&str]) -> Output {
    fender().current_dir(dir).args(args).output().unwrap()
}

/// Asserts a refusal: non-zero exit, one error line (the last on stderr, after any notes and
/// warnings) holding every needle, no panic.
fn assert_refused(out: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "accepted; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.contains("error")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert_eq!(
        stderr.trim_end().lines().last(),
        Some(errors[0]),
        "{stderr}"
    );
    for needle in needles {
        assert!(
            errors[0].contains(needle),
            "the error lacks `{needle}`: {stderr}"
        );
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Two 1 kg vehicles: the 1-D model answers within the bounds; the 3-D world (the shipped
/// vehicles cannot be scaled to 1 kg) used to give both ΔVs about −10 m/s from 1.7 m/s and is
/// refused, naming the broken bounds, the figures and the cause, with nothing written.
#[test]
fn two_one_kg_vehicles_are_answered_in_1d_and_refused_in_3d_with_the_figures_and_the_cause() {
    let dir = tempfile::tempdir().unwrap();
    let case = case_in(
        dir.path(),
        "mass_kg = 1.0\nimpact_speed_mps = 1.7",
        "mass_kg = 1.0",
        "",
    );
    let case = case.to_str().unwrap();
    let out = run(dir.path(), &["simulate", case, "--json", "one.json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&dir.path().join("one.json"));
    let (dv_b, dv_t) = (
        v["delta_v_bullet_mps"].as_f64().unwrap(),
        v["delta_v_target_mps"].as_f64().unwrap(),
    );
    assert!(
        (dv_b + dv_t).abs() < 1e-9 && dv_t > 0.85 && dv_t <= 1.7,
        "{dv_b} {dv_t}"
    );
    let out = run(
        dir.path(),
        &["simulate", case, "--model", "3d", "--json", "three.json"],
    );
    assert_refused(
        &out,
        &[
            "the 3-D answer breaks physics",
            "momentum",
            "energy balance error",
            "interpenetrate",
            "likely cause",
            "lighter than its wheels",
        ],
    );
    assert!(!dir.path().join("three.json").exists());
}

/// A 1 kg bullet into a 40 t truck, which gave the bullet +78 m/s in 3-D, is refused; `sweep`
/// marks such points failed (`error`), never `ok`, and with every point failed writes nothing.
#[test]
fn a_one_kg_bullet_into_a_truck_is_refused_in_3d_and_its_sweep_points_fail() {
    let dir = tempfile::tempdir().unwrap();
    let case = case_in(
        dir.path(),
        "mass_kg = 1.0\nimpact_speed_mps = 1.7",
        "mass_kg = 40000.0",
        "",
    );
    let case_text = case.to_str().unwrap();
    let out = run(dir.path(), &["simulate", case_text, "--model", "3d"]);
    assert_refused(&out, &["breaks physics", "ΔV of the bullet"]);
    let out = run(
        dir.path(),
        &[
            "sweep",
            case_text,
            "--vertical-offset",
            "0..0.02:0.01",
            "--out",
            "s",
        ],
    );
    assert_refused(&out, &["none of the 3 sweep points", "breaks physics"]);
    assert!(!dir.path().join("s.csv").exists());
    let inputs = fender_core::Inputs::new();
    let c = fender_core::Case::load(&inputs, &case).unwrap();
    let law = c.law_with(&inputs, None).unwrap();
    let crash = fender_world::Crash3d::from_case(&inputs, &c).unwrap();
    let rows = fender_world::run_sweep(
        &crash,
        &law,
        &fender_world::OrientationRule::AreaScaling,
        &fender_world::Options3d::default(),
        &[(0.0, 0.0)],
        false,
        &|| {},
    );
    assert!(rows[0].summary.is_none());
    assert!(rows[0].error.as_deref().unwrap().contains("breaks physics"));
    let csv = fender_world::sweep_csv(&rows);
    assert!(csv.lines().nth(1).unwrap().contains(",error,"), "{csv}");
}

/// Coefficients beyond physics are refused by the case reader and the URDF reader alike, from
/// one table of ranges.
#[test]
fn coefficients_beyond_physics_are_refused_in_the_case_and_in_the_urdf() {
    let dir = tempfile::tempdir().unwrap();
    for (bullet, system, key, range) in [
        ("brake_mu = 1e6", "", "bullet.brake_mu", "[0, 2]"),
        (
            "rolling_resistance = 0.9",
            "",
            "bullet.rolling_resistance",
            "[0, 0.5]",
        ),
        (
            "",
            "face_friction = 1e308",
            "bumper_system.face_friction",
            "[0, 2]",
        ),
    ] {
        let case = case_in(
            dir.path(),
            &format!("mass_kg = 1500.0\nimpact_speed_mps = 2.0\n{bullet}"),
            "mass_kg = 1200.0",
            system,
        );
        let out = run(dir.path(), &["simulate", case.to_str().unwrap()]);
        assert_refused(&out, &["c.toml", key, range]);
    }
    let urdf = std::fs::read_to_string(repo().join("models/vehicles/tercel_1994.urdf")).unwrap();
    let inputs = fender_core::Inputs::new();
    for (from, to, needle) in [
        (
            "stiffness_npm=\"14962\"",
            "stiffness_npm=\"1e300\"",
            "suspension stiffness",
        ),
        (
            "damping_nspm=\"1099\"",
            "damping_nspm=\"1e9\"",
            "suspension damping",
        ),
    ] {
        assert!(urdf.contains(from));
        let bad = urdf.replacen(from, to, 1);
        let e = fender_world::parse_vehicle(&inputs, Path::new("t.urdf"), &bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle) && e.contains("t.urdf"), "{e}");
    }
}

/// Curves whose points lie closer than the solver resolves are refused with the reason (one
/// panicked in `law::rebound`, another gave ΔV 10⁴⁵ m/s), in 1-D and 3-D.
#[test]
fn curves_the_solver_cannot_resolve_are_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    for spacing in ["1e-310", "1e-200", "1e-12"] {
        let case = case_in(
            dir.path(),
            "mass_kg = 1500.0\nimpact_speed_mps = 2.0",
            "mass_kg = 1200.0",
            "",
        );
        let curve = format!("deformation_m,force_n\n0,0\n{spacing},1000\n0.05,40000\n");
        std::fs::write(dir.path().join("A_qs.csv"), curve).unwrap();
        for model in ["1d", "3d"] {
            let out = run(
                dir.path(),
                &["simulate", case.to_str().unwrap(), "--model", model],
            );
            assert_refused(
                &out,
                &["A_qs.csv", "compression rows", "1 nm the solver resolves"],
            );
        }
    }
}

/// `reconstruct A2 --max-deformation 2` (the curve ends at 10.5 cm) answered 101 m/s: refused,
/// with the share of the energy beyond the curve; 1 mm beyond the curve answers with the
/// warning; reconstruct-mode uncertainty with 1.5 m of crush (median 78 m/s) fails with the
/// count of its samples.
#[test]
fn answers_resting_on_the_curve_extension_are_refused_and_a_small_extension_warns() {
    let dir = tempfile::tempdir().unwrap();
    let a2 = repo().join("models/cases/A2.toml");
    let a2 = a2.to_str().unwrap();
    let out = run(
        dir.path(),
        &[
            "reconstruct",
            a2,
            "--max-deformation",
            "2",
            "--json",
            "r.json",
        ],
    );
    assert_refused(
        &out,
        &[
            "2000.0 mm lies beyond the measured curve",
            "105.0 mm",
            "100 % of the absorbed energy",
        ],
    );
    assert!(!dir.path().join("r.json").exists());
    let out = run(
        dir.path(),
        &[
            "reconstruct",
            a2,
            "--max-deformation",
            "0.106",
            "--json",
            "r.json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let warnings = json(&dir.path().join("r.json"))["warnings"].to_string();
    assert!(
        warnings.contains("exceeds the measured curve"),
        "{warnings}"
    );
    let unc = repo().join("models/cases/A2_uncertainty.toml");
    let out = run(
        dir.path(),
        &[
            "uncertainty",
            unc.to_str().unwrap(),
            "--max-deformation",
            "1.5",
            "--samples",
            "64",
            "--sensitivity-samples",
            "0",
            "--json",
            "u.json",
        ],
    );
    assert_refused(
        &out,
        &["of the 64 samples", "failed", "beyond the measured curve"],
    );
    assert!(!dir.path().join("u.json").exists());
}

/// Above the paper's validated envelope (speed, heavy-truck mass, crush beyond bumper depths) a
/// case runs and its answer says so in `warnings`.
#[test]
fn an_answer_outside_the_validated_envelope_carries_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let case = case_in(
        dir.path(),
        "mass_kg = 5000.0\nimpact_speed_mps = 8.0",
        "mass_kg = 1200.0",
        "",
    );
    // A structure's curve to 30 cm: the crash crushes about 25 cm, within the measurement.
    let curve = "deformation_m,force_n\n0,0\n0.1,100000\n0.3,300000\n";
    std::fs::write(dir.path().join("A_qs.csv"), curve).unwrap();
    let out = run(
        dir.path(),
        &["simulate", case.to_str().unwrap(), "--json", "o.json"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let warnings = json(&dir.path().join("o.json"))["warnings"].to_string();
    for needle in [
        "8.00 m/s",
        "validated low-speed envelope",
        "5000 kg",
        "heavy vehicle",
        "crush beyond bumper depths",
    ] {
        assert!(warnings.contains(needle), "{needle}: {warnings}");
    }
}

/// A vehicle-to-vehicle test with accelerometers only at 31.5 m/s closing speed (the crush
/// scaled to about half a metre), which `check`, `derive-curve` and `diagnose` refused while the
/// speed range stopped at 30 m/s, runs through all three with the envelope warning.
#[test]
fn a_31_5_mps_vehicle_to_vehicle_test_runs_check_derive_curve_and_diagnose_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = fender_synthetic::random_scenario(11, "none");
    let speed = 31.5;
    let energy_scale = (speed / s.impact_speed_mps).powi(2);
    let deformation_scale = 6.0;
    s.curve = s
        .curve
        .iter()
        .map(|&(d, f)| (d * deformation_scale, f * energy_scale / deformation_scale))
        .collect();
    s.impact_speed_mps = speed;
    s.has_force = false;
    let files = fender_synthetic::write_case(&s, 11, dir.path()).unwrap();
    let case = files.case.to_str().unwrap();
    let curve = dir.path().join("derived.csv");
    for args in [
        vec!["check", case],
        vec!["derive-curve", case, "-o", curve.to_str().unwrap()],
        vec!["diagnose", case, "--json", "d.json"],
    ] {
        let out = run(dir.path(), &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {stderr}");
        assert!(
            stderr.contains("31.50 m/s") && stderr.contains("validated low-speed envelope"),
            "{args:?}: {stderr}"
        );
    }
    assert!(curve.exists() && dir.path().join("d.json").exists());
}

/// Found by `bounds_3d`: a 62 kg bullet on the shipped buck (whose wheels alone weigh 80 kg)
/// into a 155 kg target ended its contact still closing (restitution −0.10). The answer check
/// let the ground spin the wheels by Σ I/r²·|ΔV| however large, beyond what the tyres' friction
/// can carry; capped at the tyres' Coulomb limit, the answer is refused.
#[test]
fn wheels_spun_beyond_the_tyres_friction_do_not_excuse_vehicles_still_closing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("fuzz.csv"),
        "deformation_m,force_n\n0,0\n0.01581487808107359,49686.427100022884\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("c.toml"),
        "name = \"fuzz\"\n[bullet]\nmass_kg = 62.33990778056925\n\
         impact_speed_mps = 2.9350312255069944\n[target]\nmass_kg = 155.30861412990436\n\
         [bumper_system]\ncurve = \"fuzz.csv\"\nrestitution = 0.035919737544823374\n",
    )
    .unwrap();
    let out = run(dir.path(), &["simulate", "c.toml", "--model", "3d"]);
    assert_refused(&out, &["the 3-D answer breaks physics", "ΔV of the"]);
}
