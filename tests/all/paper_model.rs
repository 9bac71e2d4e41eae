//! Acceptance tests of the paper's 1-D model (issue 2): energy, restitution, momentum,
//! convergence, inverse solve, Eq. 10 for A2, and bad input.

use fender::case::Case;
use fender::law::ReboundRule;
use fender::model::numeric::simulate_numeric;
use fender::model::reconstruct::{mer_delta_v, reconstruct};
use fender::model::{simulate, Collision, SimOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

const PAPER_CASES: [&str; 9] = ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"];

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/cases/{name}.toml"))
}

fn load(name: &str) -> Case {
    Case::load(&case_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn energy_absorbed_equals_eq6_for_every_paper_case() {
    for name in PAPER_CASES {
        let case = load(name);
        let collision = Collision::from_case(&case);
        let sim = simulate(
            &collision,
            &case.law_with(None).unwrap(),
            &SimOptions::default(),
        )
        .unwrap();
        let eq6 = 0.5
            * case.bullet.mass_kg
            * case.target.mass_kg.unwrap()
            * case.bullet.impact_speed_mps.powi(2)
            / (case.bullet.mass_kg + case.target.mass_kg.unwrap());
        assert!(
            rel(sim.summary.energy_absorbed_j, eq6) < 1e-3,
            "{name}: {} vs {eq6}",
            sim.summary.energy_absorbed_j
        );
    }
}

#[test]
fn achieved_restitution_equals_requested_including_nonlinear_curves() {
    for name in PAPER_CASES {
        let case = load(name);
        let base = case.law_with(None).unwrap();
        for eps in [0.2, 0.54, 0.9] {
            let law = base
                .with_rule(ReboundRule::RestitutionLine { restitution: eps })
                .unwrap();
            let s = simulate(&Collision::from_case(&case), &law, &SimOptions::default())
                .unwrap()
                .summary;
            // Eq. 8 from the simulated velocities.
            let v_b_post = case.bullet.impact_speed_mps + s.delta_v_bullet_mps;
            let v_t_post = s.delta_v_target_mps;
            let achieved = (v_t_post - v_b_post) / case.bullet.impact_speed_mps;
            assert!(
                rel(achieved, eps) < 1e-3,
                "{name} ε={eps}: achieved {achieved}"
            );
        }
    }
}

#[test]
fn momentum_is_conserved() {
    for name in PAPER_CASES {
        let case = load(name);
        let s = simulate(
            &Collision::from_case(&case),
            &case.law_with(None).unwrap(),
            &SimOptions::default(),
        )
        .unwrap()
        .summary;
        let (mb, mt) = (case.bullet.mass_kg, case.target.mass_kg.unwrap());
        let imbalance = mb * s.delta_v_bullet_mps + mt * s.delta_v_target_mps;
        assert!(
            imbalance.abs() <= 1e-6 * mb * s.delta_v_bullet_mps.abs(),
            "{name}: {imbalance}"
        );
    }
}

#[test]
fn halving_the_time_step_changes_results_by_less_than_0_05_percent() {
    for name in PAPER_CASES {
        let case = load(name);
        let law = case.law_with(None).unwrap();
        let c = Collision::from_case(&case);
        let coarse = simulate_numeric(&c, &law, 5e-5, 1.0);
        let fine = simulate_numeric(&c, &law, 2.5e-5, 1.0);
        assert!(
            rel(coarse.delta_v_target_mps, fine.delta_v_target_mps) < 5e-4,
            "{name} ΔV_T"
        );
        assert!(
            rel(coarse.delta_v_bullet_mps, fine.delta_v_bullet_mps) < 5e-4,
            "{name} ΔV_B"
        );
        assert!(
            rel(coarse.max_deformation_m, fine.max_deformation_m) < 5e-4,
            "{name} D_max"
        );
        // And the converged numeric answer agrees with the exact piecewise solution.
        let exact = simulate(&c, &law, &SimOptions::default()).unwrap().summary;
        assert!(
            rel(fine.delta_v_target_mps, exact.delta_v_target_mps) < 5e-4,
            "{name} exact ΔV_T"
        );
        assert!(
            rel(fine.max_deformation_m, exact.max_deformation_m) < 5e-4,
            "{name} exact D_max"
        );
        assert!(
            rel(fine.peak_force_n, exact.peak_force_n) < 2e-3,
            "{name} exact peak force"
        );
        assert!(
            (fine.pulse_duration_s - exact.pulse_duration_s).abs() < 1e-4,
            "{name} pulse"
        );
    }
}

#[test]
fn exact_summary_does_not_depend_on_output_sampling() {
    let case = load("B3");
    let law = case.law_with(None).unwrap();
    let c = Collision::from_case(&case);
    let a = simulate(
        &c,
        &law,
        &SimOptions {
            sample_dt_s: 1e-3,
            duration_s: None,
        },
    )
    .unwrap();
    let b = simulate(
        &c,
        &law,
        &SimOptions {
            sample_dt_s: 1e-5,
            duration_s: None,
        },
    )
    .unwrap();
    assert_eq!(a.summary, b.summary);
    // The sampled trace agrees with the summary's maximum deformation.
    let sampled_max = b
        .trace
        .values("deformation_m")
        .unwrap()
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    assert!(rel(sampled_max, b.summary.max_deformation_m) < 1e-6);
}

#[test]
fn reconstruct_round_trips_to_the_requested_max_deformation() {
    for name in PAPER_CASES {
        let case = load(name);
        let law = case.law_with(None).unwrap();
        let c = Collision::from_case(&case);
        for target in [0.03, 0.06, 0.09] {
            let r = reconstruct(&c, &law, target, &SimOptions::default()).unwrap();
            let again = simulate(
                &c.at_speed(r.impact_speed_mps),
                &law,
                &SimOptions::default(),
            )
            .unwrap();
            assert!(
                rel(again.summary.max_deformation_m, target) < 1e-3,
                "{name} {target}"
            );
            // MER and the simulation agree for the rigid model.
            assert!(
                rel(r.mer.delta_v_target_mps, again.summary.delta_v_target_mps) < 1e-3,
                "{name} MER"
            );
        }
    }
}

#[test]
fn a2_rebound_slope_matches_the_hand_computation_of_eq10() {
    let law = load("A2").law_with(None).unwrap();
    // Hand computation (paper's Figure 7/28 numbers): IF_maxd = 38.7 kN, ε = 0.54, E_afc = 1060 J.
    let hand_slope = 38_700.0f64.powi(2) / (2.0 * 0.54f64.powi(2) * 1060.0);
    assert!(
        (hand_slope - 2.4227e6).abs() < 1e3,
        "hand value {hand_slope}"
    );
    let branch = law.rebound_branch(0.069);
    let (_, slope) = branch.segment_line(0);
    assert!(
        rel(slope, hand_slope) < 0.01,
        "law slope {slope} vs {hand_slope}"
    );
    // Returned energy is exactly ε² of the absorbed energy.
    assert!(
        rel(
            branch.total_work(),
            0.54f64.powi(2) * law.energy_absorbed(0.069)
        ) < 1e-9
    );
}

#[test]
fn a2_qs_rebound_rule_reports_an_implied_restitution_near_the_papers_0_61() {
    let law = load("A2")
        .law_with(None)
        .unwrap()
        .with_rule(ReboundRule::QsBranch)
        .unwrap();
    let implied = law.implied_restitution(0.069);
    assert!((implied - 0.61).abs() < 0.03, "implied ε {implied}");
    let sim = simulate(
        &Collision::from_case(&load("A2")).at_speed(1.742),
        &law,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(
        (sim.summary.restitution - law.implied_restitution(sim.summary.max_deformation_m)).abs()
            < 1e-6
    );
}

#[test]
fn mer_matches_momentum_and_energy_by_hand() {
    let c = Collision {
        bullet_mass_kg: 2000.0,
        target_mass_kg: Some(1000.0),
        impact_speed_mps: 0.0,
    };
    let m = mer_delta_v(&c, 600.0, 0.5);
    // μ = 666.7 kg, V = √(2·600/666.7) = 1.3416 m/s, ΔV_T = 1.5·V·2/3.
    assert!((m.closing_speed_mps - 1.341_640_8).abs() < 1e-6);
    assert!((m.delta_v_target_mps - 1.5 * 1.341_640_8 * 2.0 / 3.0).abs() < 1e-6);
    assert!((2000.0 * m.delta_v_bullet_mps + 1000.0 * m.delta_v_target_mps).abs() < 1e-9);
}

/// Runs the binary on a case and returns (exit success, stderr, whether the JSON was written).
fn run_bad(case_text: &str, files: &[(&str, &str)]) -> (bool, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let case = dir.path().join("case.toml");
    std::fs::write(&case, case_text).unwrap();
    let out = dir.path().join("out.json");
    let output = Command::new(env!("CARGO_BIN_EXE_fender"))
        .args([
            "simulate",
            case.to_str().unwrap(),
            "--json",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count() > files.len() + 1;
    (output.status.success(), stderr, out.exists() || leftovers)
}

const CURVE: &str = "deformation_m,force_n\n0,0\n0.05,30000\n0.1,80000\n0.09,40000\n0.08,0\n";

fn good_case(bullet: &str, restitution: &str, extra: &str) -> String {
    format!(
        "name = \"t\"\n[bullet]\n{bullet}\nimpact_speed_mps = 1.5\n[target]\nmass_kg = 1000.0\n\
         [bumper_system]\ncurve = \"curve.csv\"\n{restitution}\n{extra}"
    )
}

fn assert_one_line_error(stderr: &str, needles: &[&str]) {
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "one line expected: {stderr}"
    );
    for n in needles {
        assert!(stderr.contains(n), "`{n}` not in: {stderr}");
    }
}

#[test]
fn bad_input_negative_mass() {
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = -5.0", "restitution = 0.5", ""),
        &[("curve.csv", CURVE)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["case.toml", "bullet.mass_kg", "> 0"]);
}

#[test]
fn bad_input_restitution_above_one() {
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = 1500.0", "restitution = 1.5", ""),
        &[("curve.csv", CURVE)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["case.toml", "bumper_system.restitution", "(0, 1]"]);
}

#[test]
fn bad_input_unknown_key() {
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = 1500.0", "restitution = 0.5", "stiffnes = 3.0"),
        &[("curve.csv", CURVE)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["case.toml", "stiffnes"]);
}

#[test]
fn bad_input_nan_cell_in_curve() {
    let curve = "deformation_m,force_n\n0,0\n0.05,NaN\n0.1,80000\n";
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = 1500.0", "restitution = 0.5", ""),
        &[("curve.csv", curve)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["curve.csv", "row 3", "force_n", "not finite"]);
}

#[test]
fn bad_input_non_monotonic_time_in_recording() {
    let rec =
        "time_s,bullet_accel_mps2,target_accel_mps2\n0,0,0\n0.001,-1,1\n0.0005,-2,2\n0.002,0,0\n";
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = 1500.0", "", "[recording]\nfile = \"rec.csv\""),
        &[("curve.csv", CURVE), ("rec.csv", rec)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["rec.csv", "time_s", "non-uniform"]);
}

#[test]
fn bad_input_missing_file() {
    let (ok, err, wrote) = run_bad(&good_case("mass_kg = 1500.0", "restitution = 0.5", ""), &[]);
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["curve.csv", "not found"]);
}

#[test]
fn bad_input_missing_required_key() {
    let text = "[bullet]\nimpact_speed_mps = 1.5\n[target]\nmass_kg = 1000.0\n[bumper_system]\ncurve = \"curve.csv\"\n";
    let (ok, err, wrote) = run_bad(text, &[("curve.csv", CURVE)]);
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["case.toml", "mass_kg"]);
}

#[test]
fn raw_noisy_crusher_record_gives_the_same_reconstruction_as_the_table() {
    let systems = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/systems");
    let raw = fender::law::QsMeasurement::read_csv(&systems.join("A_measured.csv")).unwrap();
    let table = fender::law::QsMeasurement::read_csv(&systems.join("A_qs.csv")).unwrap();
    assert!(
        raw.regularised,
        "the synthetic raw record has backward jitter and must be binned"
    );
    assert!(raw.raw_rows > 1000);
    // Work to the paper's A2 point agrees with the straight-line table within 3 %.
    assert!(rel(raw.compression.work(0.069), table.compression.work(0.069)) < 0.03);
    // A straight-line fit of the raw record (the paper's practice) stays close to it.
    let fit = fender::law::segment_fit::fit_segments(&raw.compression, 6);
    for d in [0.02, 0.05, 0.069, 0.09] {
        assert!(
            (fit.force(d) - raw.compression.force(d)).abs() < 2.5e3,
            "fit at {d}"
        );
    }
    let case = load("A2");
    let c = Collision::from_case(&case);
    let rule = ReboundRule::RestitutionLine { restitution: 0.54 };
    let from_raw = fender::law::BumperLaw::new(raw.compression, raw.rebound, rule).unwrap();
    let s_raw = simulate(&c, &from_raw, &SimOptions::default())
        .unwrap()
        .summary;
    let s_table = simulate(&c, &case.law_with(None).unwrap(), &SimOptions::default())
        .unwrap()
        .summary;
    assert!(rel(s_raw.max_deformation_m, s_table.max_deformation_m) < 0.03);
    assert!(
        rel(s_raw.delta_v_target_mps, s_table.delta_v_target_mps) < 1e-3,
        "ΔV is set by ε and momentum"
    );
}

fn parse_case(bullet_extra: &str, target_extra: &str, system_extra: &str) -> fender::Result<Case> {
    let text = format!(
        "[bullet]\nmass_kg = 1500.0\nimpact_speed_mps = 1.5\n{bullet_extra}\n\
         [target]\nmass_kg = 1000.0\n{target_extra}\n\
         [bumper_system]\ncurve = \"curve.csv\"\nrestitution = 0.5\n{system_extra}\n"
    );
    Case::parse(Path::new("cases/braked.toml"), &text)
}

#[test]
fn v2_braking_keys_default_to_no_resistance_and_are_read() {
    let plain = parse_case("", "", "").unwrap();
    assert_eq!(plain.bullet.brake_mu, 0.0);
    assert_eq!(plain.bullet.brake_onset_s, 0.0);
    assert_eq!(plain.bullet.rolling_resistance, 0.0);
    assert_eq!(plain.target.brake_mu, 0.0);
    assert_eq!(plain.target.rolling_resistance, 0.0);
    assert_eq!(
        plain.bumper_system.face_friction,
        fender::case::DEFAULT_FACE_FRICTION
    );
    let braked = parse_case(
        "brake_mu = 0.7\nbrake_onset_s = -0.3\nrolling_resistance = 0.015",
        "brake_mu = 0.6\nrolling_resistance = 0.012",
        "face_friction = 0.25",
    )
    .unwrap();
    assert_eq!(braked.bullet.brake_mu, 0.7);
    assert_eq!(braked.bullet.brake_onset_s, -0.3);
    assert_eq!(braked.bullet.rolling_resistance, 0.015);
    assert_eq!(braked.target.brake_mu, 0.6);
    assert_eq!(braked.target.rolling_resistance, 0.012);
    assert_eq!(braked.bumper_system.face_friction, 0.25);
}

#[test]
fn v2_braking_keys_out_of_range_name_the_file_and_key() {
    let cases = [
        (parse_case("brake_mu = -0.1", "", ""), "bullet.brake_mu"),
        (
            parse_case("rolling_resistance = -0.01", "", ""),
            "bullet.rolling_resistance",
        ),
        (
            parse_case("brake_onset_s = nan", "", ""),
            "bullet.brake_onset_s",
        ),
        (parse_case("", "brake_mu = -1.0", ""), "target.brake_mu"),
        (
            parse_case("", "rolling_resistance = inf", ""),
            "target.rolling_resistance",
        ),
        (
            parse_case("", "", "face_friction = -0.3"),
            "bumper_system.face_friction",
        ),
    ];
    for (result, key) in cases {
        let message = result.expect_err(key).to_string();
        assert!(message.contains("braked.toml"), "{message}");
        assert!(message.contains(key), "{message}");
        assert_eq!(message.lines().count(), 1, "{message}");
    }
    let barrier = Case::parse(
        Path::new("cases/wall.toml"),
        "[bullet]\nmass_kg = 1500.0\nimpact_speed_mps = 1.5\n[target]\nrigid_barrier = true\n\
         brake_mu = 0.7\n[bumper_system]\ncurve = \"c.csv\"\n",
    );
    let message = barrier.expect_err("barrier brakes").to_string();
    assert!(
        message.contains("wall.toml") && message.contains("target.brake_mu"),
        "{message}"
    );
}
