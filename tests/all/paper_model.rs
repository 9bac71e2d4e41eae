//! Acceptance tests of the paper's 1-D model: energy, restitution, momentum,
//! convergence, inverse solve, Eq. 10 for A2, and bad input.

use fender_core::law::ReboundRule;
use fender_core::model::simulate_numeric;
use fender_core::model::{mer_delta_v, reconstruct};
use fender_core::model::{simulate, simulate_with_resistance, Collision, Resistance, SimOptions};
use fender_core::Case;
use fender_core::Inputs;
use std::path::{Path, PathBuf};
use std::process::Command;

const PAPER_CASES: [&str; 9] = ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"];

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/cases/{name}.toml"))
}

fn load(name: &str) -> Case {
    Case::load(&Inputs::new(), &case_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Relative difference of `a` from `b` (0 when both are 0).
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn energy_absorbed_equals_eq6_for_every_paper_case() {
    for name in PAPER_CASES {
        let case = load(name);
        let collision = Collision::from_case(&case);
        let sim = simulate(
            &collision,
            &case.law_with(&Inputs::new(), None).unwrap(),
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
        let base = case.law_with(&Inputs::new(), None).unwrap();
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
            &case.law_with(&Inputs::new(), None).unwrap(),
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
        let law = case.law_with(&Inputs::new(), None).unwrap();
        let c = Collision::from_case(&case);
        let coarse = simulate_numeric(&c, &Resistance::default(), &law, 5e-5, 1.0);
        let fine = simulate_numeric(&c, &Resistance::default(), &law, 2.5e-5, 1.0);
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
    let law = case.law_with(&Inputs::new(), None).unwrap();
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
        let law = case.law_with(&Inputs::new(), None).unwrap();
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
    let law = load("A2").law_with(&Inputs::new(), None).unwrap();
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
        .law_with(&Inputs::new(), None)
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
    assert_one_line_error(
        &err,
        &[
            "curve.csv",
            "row 3",
            "force_n",
            "`NaN` is not a finite number",
        ],
    );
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
    let raw =
        fender_core::law::QsMeasurement::read_csv(&Inputs::new(), &systems.join("A_measured.csv"))
            .unwrap();
    let table =
        fender_core::law::QsMeasurement::read_csv(&Inputs::new(), &systems.join("A_qs.csv"))
            .unwrap();
    assert!(
        raw.regularised,
        "the synthetic raw record has backward jitter and must be binned"
    );
    assert!(raw.raw_rows > 1000);
    // Work to the paper's A2 point agrees with the straight-line table within 3 %.
    assert!(rel(raw.compression.work(0.069), table.compression.work(0.069)) < 0.03);
    // A straight-line fit of the raw record (the paper's practice) stays close to it.
    let fit = fender_core::law::fit_segments(&raw.compression, 6);
    for d in [0.02, 0.05, 0.069, 0.09] {
        assert!(
            (fit.force(d) - raw.compression.force(d)).abs() < 2.5e3,
            "fit at {d}"
        );
    }
    let case = load("A2");
    let c = Collision::from_case(&case);
    let rule = ReboundRule::RestitutionLine { restitution: 0.54 };
    let from_raw = fender_core::law::BumperLaw::new(raw.compression, raw.rebound, rule).unwrap();
    let s_raw = simulate(&c, &from_raw, &SimOptions::default())
        .unwrap()
        .summary;
    let s_table = simulate(
        &c,
        &case.law_with(&Inputs::new(), None).unwrap(),
        &SimOptions::default(),
    )
    .unwrap()
    .summary;
    assert!(rel(s_raw.max_deformation_m, s_table.max_deformation_m) < 0.03);
    assert!(
        rel(s_raw.delta_v_target_mps, s_table.delta_v_target_mps) < 1e-3,
        "ΔV is set by ε and momentum"
    );
}

fn parse_case(
    bullet_extra: &str,
    target_extra: &str,
    system_extra: &str,
) -> fender_core::Result<Case> {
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
    assert_eq!(plain.bumper_system.face_friction, None);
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
    assert_eq!(braked.bumper_system.face_friction, Some(0.25));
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

/// A case's collision and law with the given resistance.
fn braked(
    name: &str,
    resistance: Resistance,
) -> (Collision, fender_core::law::BumperLaw, Resistance) {
    let case = load(name);
    (
        Collision::from_case(&case),
        case.law_with(&Inputs::new(), None).unwrap(),
        resistance,
    )
}

fn run(
    c: &Collision,
    law: &fender_core::law::BumperLaw,
    r: &Resistance,
) -> fender_core::model::Summary {
    simulate_with_resistance(c, r, law, &SimOptions::default())
        .unwrap()
        .summary
}

const TARGET_BRAKED: Resistance = Resistance {
    bullet_brake_mu: 0.0,
    bullet_brake_onset_s: 0.0,
    bullet_rolling: 0.0,
    target_brake_mu: 0.7,
    target_rolling: 0.0,
};

/// Asserts that `a` lies within relative `tolerance` of `b`.
fn assert_rel(a: f64, b: f64, tolerance: f64, what: &str) {
    assert!(rel(a, b) < tolerance, "{what}: {a} vs {b}");
}

/// Runs `check` on each of `cases` with every resistance variant:
/// `check(case name, variant label, collision, law, resistance)`.
fn each_variant(
    cases: &[&str],
    mut check: impl FnMut(&str, &str, &Collision, &fender_core::law::BumperLaw, &Resistance),
) {
    for name in cases {
        let case = load(name);
        let (c, law) = (
            Collision::from_case(&case),
            case.law_with(&Inputs::new(), None).unwrap(),
        );
        for (label, r) in resistance_variants() {
            check(name, label, &c, &law, &r);
        }
    }
}

/// Resistance variants every physics check runs on.
fn resistance_variants() -> [(&'static str, Resistance); 5] {
    let none = Resistance::default();
    [
        ("free", none),
        ("target braked 0.7", TARGET_BRAKED),
        (
            "bullet braked 0.8 before contact, rolling 0.015",
            Resistance {
                bullet_brake_mu: 0.8,
                bullet_brake_onset_s: -0.3,
                bullet_rolling: 0.015,
                target_rolling: 0.015,
                ..none
            },
        ),
        (
            "bullet braked from 20 ms, target braked 0.5",
            Resistance {
                bullet_brake_mu: 0.7,
                bullet_brake_onset_s: 0.02,
                target_brake_mu: 0.5,
                ..none
            },
        ),
        (
            "target held hard (1.5), both rolling",
            Resistance {
                bullet_rolling: 0.02,
                target_brake_mu: 1.5,
                target_rolling: 0.02,
                ..none
            },
        ),
    ]
}

#[test]
fn braked_target_gains_less_delta_v_and_stops_the_bullet_more() {
    for name in PAPER_CASES {
        let (c, law, _) = braked(name, Resistance::default());
        let free = run(&c, &law, &Resistance::default());
        let held = run(&c, &law, &TARGET_BRAKED);
        assert!(
            held.delta_v_target_mps < free.delta_v_target_mps,
            "{name}: braked {} vs free {}",
            held.delta_v_target_mps,
            free.delta_v_target_mps
        );
        // The braked target resists, so the bullet loses more speed.
        assert!(held.delta_v_bullet_mps < free.delta_v_bullet_mps, "{name}");
        // The momentum the brakes take is at most their limit force over the pulse.
        let (m_b, m_t) = (c.bullet_mass_kg, c.target_mass_kg.unwrap());
        let taken = -(m_b * held.delta_v_bullet_mps + m_t * held.delta_v_target_mps);
        let bound = 0.7 * m_t * 9.80665 * held.pulse_duration_s;
        assert!(
            taken > 0.0 && taken <= bound * (1.0 + 1e-9),
            "{name}: {taken} vs {bound}"
        );
    }
}

#[test]
fn an_immovably_braked_target_acts_as_a_rigid_barrier() {
    let (c, law, _) = braked("A2", Resistance::default());
    let wall = Collision {
        target_mass_kg: None,
        ..c
    };
    let barrier = run(&wall, &law, &Resistance::default());
    let held = run(
        &c,
        &law,
        &Resistance {
            target_brake_mu: 1e4,
            ..Resistance::default()
        },
    );
    assert_eq!(held.delta_v_target_mps, 0.0);
    assert!(rel(held.max_deformation_m, barrier.max_deformation_m) < 1e-9);
    assert!(rel(held.delta_v_bullet_mps, barrier.delta_v_bullet_mps) < 1e-9);
}

#[test]
fn zero_resistance_keeps_the_paper_model_and_its_table() {
    // The README's nine-case table (rounded as printed there).
    let table: [(&str, f64, f64, f64); 9] = [
        ("A1", -0.477, 1.199, 4.52),
        ("A2", -0.746, 1.872, 6.77),
        ("A3", -1.057, 2.653, 9.36),
        ("B1", -0.922, 1.093, 4.48),
        ("B2", -1.901, 2.253, 10.45),
        ("B3", -2.462, 2.919, 14.52),
        ("C1", -0.566, 0.797, 3.81),
        ("C2", -1.044, 1.471, 7.82),
        ("C3", -1.175, 1.655, 11.79),
    ];
    for (name, dv_b, dv_t, d_max_cm) in table {
        let (c, law, _) = braked(name, Resistance::default());
        let s = run(&c, &law, &Resistance::default());
        assert!((s.delta_v_bullet_mps - dv_b).abs() <= 5e-4, "{name} ΔV_B");
        assert!((s.delta_v_target_mps - dv_t).abs() <= 5e-4, "{name} ΔV_T");
        assert!(
            (s.max_deformation_m * 100.0 - d_max_cm).abs() <= 5e-3,
            "{name} D_max"
        );
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    }
}

#[test]
fn braked_runs_agree_with_the_independent_integrator_and_it_converges() {
    each_variant(&["A2", "B3", "C3"], |name, label, c, law, r| {
        let exact = run(c, law, r);
        let coarse = simulate_numeric(c, r, law, 2e-5, 2.0);
        let fine = simulate_numeric(c, r, law, 1e-5, 2.0);
        for (what, a, b, e) in [
            (
                "ΔV_T",
                coarse.delta_v_target_mps,
                fine.delta_v_target_mps,
                exact.delta_v_target_mps,
            ),
            (
                "ΔV_B",
                coarse.delta_v_bullet_mps,
                fine.delta_v_bullet_mps,
                exact.delta_v_bullet_mps,
            ),
            (
                "D_max",
                coarse.max_deformation_m,
                fine.max_deformation_m,
                exact.max_deformation_m,
            ),
        ] {
            // Converging: halving the step changes little, and towards the exact answer.
            assert!(rel(a, b) < 2e-3, "{name} {label} {what}: {a} vs {b}");
            assert!(
                rel(b, e) < 2e-3,
                "{name} {label} {what}: numeric {b} vs exact {e}"
            );
        }
        assert!(
            (fine.pulse_duration_s - exact.pulse_duration_s).abs() < 2e-4,
            "{name} {label} pulse {} vs {}",
            fine.pulse_duration_s,
            exact.pulse_duration_s
        );
    });
}

#[test]
fn energy_ledger_closes_within_half_a_percent_on_every_paper_case_with_and_without_braking() {
    each_variant(&PAPER_CASES, |name, label, c, law, r| {
        let s = run(c, law, r);
        let ledger = s.energy.expect("the 1-D model keeps a ledger");
        let error = s.energy_balance_error.unwrap();
        assert!(error.abs() <= 5e-3, "{name} {label}: balance error {error}");
        assert_eq!(error, ledger.balance_error());
        let kinetic = 0.5 * c.bullet_mass_kg * c.impact_speed_mps.powi(2);
        assert_rel(ledger.initial_kinetic_j, kinetic, 1e-12, name);
        assert_eq!(ledger.contact_friction_j, 0.0);
        if r.is_none() {
            // Without braking the law's terms are Eq. 6's E_afc and the rebound energy.
            assert_eq!(ledger.tyre_j, 0.0);
            assert_rel(ledger.absorbed_by_law_j, s.energy_absorbed_j, 1e-9, name);
            assert_rel(ledger.returned_by_law_j, s.energy_returned_j, 1e-9, name);
        } else {
            assert!(ledger.tyre_j > 0.0, "{name} {label}");
        }
        // Momentum: the only external forces are the tyres', which resist the motion.
        let momentum = c.bullet_mass_kg * s.delta_v_bullet_mps
            + c.target_mass_kg.unwrap() * s.delta_v_target_mps;
        if r.is_none() {
            assert!(momentum.abs() < 1e-6 * c.bullet_mass_kg, "{name}");
        } else {
            assert!(momentum < 0.0, "{name} {label}: {momentum}");
        }
    });
}

#[test]
fn brake_onset_before_contact_keeps_the_impact_speed_and_a_late_onset_does_nothing() {
    let base = Resistance {
        bullet_brake_mu: 0.8,
        ..Resistance::default()
    };
    let (c, law, _) = braked("A2", base);
    let at_contact = run(&c, &law, &base);
    let before = run(
        &c,
        &law,
        &Resistance {
            bullet_brake_onset_s: -0.3,
            ..base
        },
    );
    assert_eq!(at_contact, before);
    assert_eq!(before.impact_speed_mps, c.impact_speed_mps);
    let free = run(&c, &law, &Resistance::default());
    let after_pulse = run(
        &c,
        &law,
        &Resistance {
            bullet_brake_onset_s: 0.5,
            ..base
        },
    );
    assert_eq!(after_pulse.delta_v_target_mps, free.delta_v_target_mps);
    let mid = run(
        &c,
        &law,
        &Resistance {
            bullet_brake_onset_s: 0.03,
            ..base
        },
    );
    // Braking from mid-pulse lies between none and braking from contact.
    let (lo, hi) = (
        at_contact.delta_v_bullet_mps.min(free.delta_v_bullet_mps),
        at_contact.delta_v_bullet_mps.max(free.delta_v_bullet_mps),
    );
    assert!(
        mid.delta_v_bullet_mps > lo && mid.delta_v_bullet_mps < hi,
        "{lo} < {} < {hi}",
        mid.delta_v_bullet_mps
    );
}

#[test]
fn pulse_metrics_follow_their_documented_conventions() {
    each_variant(&PAPER_CASES, |name, label, c, law, r| {
        let sim = simulate_with_resistance(c, r, law, &SimOptions::default()).unwrap();
        let s = &sim.summary;
        let g = fender_core::STANDARD_GRAVITY_MPS2;
        assert_eq!(g, 9.80665);
        let mean_b = s.delta_v_bullet_mps.abs() / s.pulse_duration_s / g;
        let mean_t = s.delta_v_target_mps.abs() / s.pulse_duration_s / g;
        assert!(rel(s.mean_accel_bullet_g, mean_b) < 1e-12, "{name} {label}");
        assert!(rel(s.mean_accel_target_g, mean_t) < 1e-12, "{name} {label}");
        // A mean never exceeds the peak.
        assert!(
            s.mean_accel_bullet_g <= s.peak_accel_bullet_g,
            "{name} {label}"
        );
        assert!(
            s.mean_accel_target_g <= s.peak_accel_target_g,
            "{name} {label}"
        );
        // Time to peak force: inside the pulse, and the exact solution's force there is the
        // peak, which no sample exceeds.
        assert!(s.time_to_peak_force_s > 0.0 && s.time_to_peak_force_s < s.pulse_duration_s);
        let t_peak = s.time_to_peak_force_s;
        let piece = sim
            .pieces
            .iter()
            .find(|p| p.motion.t0_s <= t_peak && t_peak <= p.t1_s)
            .unwrap();
        let (chi, _) = piece.state_at(t_peak);
        assert!(
            rel(piece.force(chi), s.peak_force_n) < 1e-9,
            "{name} {label}: force {} at the time to peak, peak {}",
            piece.force(chi),
            s.peak_force_n
        );
        let force = sim.trace.values("contact_force_n").unwrap();
        let f_peak = force.iter().fold(0.0f64, |m, &f| m.max(f));
        assert!(f_peak <= s.peak_force_n * (1.0 + 1e-12));
        // The sampled accelerations never exceed the reported peaks.
        for (channel, peak) in [
            ("bullet_accel_mps2", s.peak_accel_bullet_g),
            ("target_accel_mps2", s.peak_accel_target_g),
        ] {
            let sampled = sim.trace.values(channel).unwrap();
            let max = sampled.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            assert!(max / g <= peak * (1.0 + 1e-9), "{name} {label} {channel}");
        }
    });
}

#[test]
fn reconstruct_with_braking_round_trips_by_root_finding() {
    use fender_core::model::reconstruct_with_resistance;
    each_variant(&["A2", "B2", "C3"], |name, label, c, law, r| {
        for target in [0.04, 0.07] {
            let rec =
                reconstruct_with_resistance(c, r, law, target, &SimOptions::default()).unwrap();
            let again = run(&c.at_speed(rec.impact_speed_mps), law, r);
            assert!(
                rel(again.max_deformation_m, target) < 1e-9,
                "{name} {label} {target}: {}",
                again.max_deformation_m
            );
            assert_eq!(again, rec.simulation.summary);
            let frictionless = c.speed_for_energy(law.energy_absorbed(target));
            if r.is_none() {
                assert_eq!(rec.impact_speed_mps, frictionless);
            } else {
                // Eq. 6 no longer gives the speed: the tyres and a held target change it.
                assert!(
                    rel(rec.impact_speed_mps, frictionless) > 1e-6,
                    "{name} {label}"
                );
            }
        }
    });
}

#[test]
fn simulate_and_reconstruct_json_carry_the_v2_fields() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("braked.toml");
    let systems = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/systems/A_qs.csv");
    std::fs::write(
        &case,
        format!(
            "[bullet]\nmass_kg = 2453.0\nimpact_speed_mps = 1.7\nbrake_mu = 0.7\nbrake_onset_s = -0.3\n\
             [target]\nmass_kg = 977.0\nbrake_mu = 0.6\nrolling_resistance = 0.015\n\
             [bumper_system]\ncurve = {:?}\nrestitution = 0.54\n",
            systems.to_str().unwrap()
        ),
    )
    .unwrap();
    let sim_json = dir.path().join("sim.json");
    let rec_json = dir.path().join("rec.json");
    crate::common::run_ok(crate::common::fender().args([
        "simulate",
        case.to_str().unwrap(),
        "--json",
        sim_json.to_str().unwrap(),
    ]));
    crate::common::run_ok(crate::common::fender().args([
        "reconstruct",
        case.to_str().unwrap(),
        "--max-deformation",
        "0.069",
        "--json",
        rec_json.to_str().unwrap(),
    ]));
    let free = run(
        &Collision::from_case(&load("A2")),
        &load("A2").law_with(&Inputs::new(), None).unwrap(),
        &Resistance::default(),
    );
    for path in [&sim_json, &rec_json] {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        for key in [
            "mean_accel_bullet_g",
            "mean_accel_target_g",
            "time_to_peak_force_s",
            "energy_balance_error",
            "peak_accel_bullet_g",
            "peak_accel_target_g",
            "pulse_duration_s",
        ] {
            assert!(v[key].is_f64(), "{}: {key} missing", path.display());
        }
        assert!(v["energy_balance_error"].as_f64().unwrap().abs() <= 5e-3);
        for key in crate::common::ENERGY_LEDGER_KEYS {
            assert!(
                v["energy"][key].is_f64(),
                "{}: energy.{key}",
                path.display()
            );
        }
        assert!(v["energy"]["tyre_j"].as_f64().unwrap() > 0.0);
    }
    // The case's braking reaches the CLI: the braked target gains less than the free one.
    let sim: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sim_json).unwrap()).unwrap();
    assert!(sim["delta_v_target_mps"].as_f64().unwrap() < free.delta_v_target_mps);
}

#[test]
fn bad_input_negative_brake_mu_on_the_command_line() {
    let (ok, err, wrote) = run_bad(
        &good_case("mass_kg = 1500.0\nbrake_mu = -0.2", "restitution = 0.5", ""),
        &[("curve.csv", CURVE)],
    );
    assert!(!ok && !wrote);
    assert_one_line_error(&err, &["case.toml", "bullet.brake_mu", "[0, 2]"]);
}

#[test]
fn random_braking_runs_solve_close_their_ledger_and_match_the_integrator() {
    // A fixed-seed sweep over cases, speeds and resistance (no case tuned anything here).
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move |lo: f64, hi: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        lo + (hi - lo) * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for run_index in 0..60 {
        let name = PAPER_CASES[run_index % PAPER_CASES.len()];
        let case = load(name);
        let law = case.law_with(&Inputs::new(), None).unwrap();
        let c = Collision::from_case(&case).at_speed(uniform(0.3, 4.0));
        let r = Resistance {
            bullet_brake_mu: uniform(0.0, 1.0),
            bullet_brake_onset_s: uniform(-0.2, 0.1),
            bullet_rolling: uniform(0.0, 0.03),
            target_brake_mu: uniform(0.0, 1.0),
            target_rolling: uniform(0.0, 0.03),
        };
        let what = format!("{name} at {:.3} m/s with {r:?}", c.impact_speed_mps);
        let s = simulate_with_resistance(&c, &r, &law, &SimOptions::default())
            .unwrap_or_else(|e| panic!("{what}: {e}"))
            .summary;
        let error = s.energy_balance_error.unwrap();
        assert!(error.abs() < 1e-9, "{what}: balance {error}");
        let numeric = simulate_numeric(&c, &r, &law, 1e-5, 5.0);
        let scale = c.impact_speed_mps;
        assert!(
            (numeric.delta_v_target_mps - s.delta_v_target_mps).abs() < 5e-3 * scale,
            "{what}: ΔV_T numeric {} exact {}",
            numeric.delta_v_target_mps,
            s.delta_v_target_mps
        );
        assert!(
            (numeric.delta_v_bullet_mps - s.delta_v_bullet_mps).abs() < 5e-3 * scale,
            "{what}: ΔV_B numeric {} exact {}",
            numeric.delta_v_bullet_mps,
            s.delta_v_bullet_mps
        );
        assert_rel(numeric.max_deformation_m, s.max_deformation_m, 5e-3, &what);
    }
}

/// The terminal table shows the interchange v2 figures that the JSON carries.
#[test]
fn the_printed_table_shows_the_version_2_figures() {
    let out = crate::common::run_ok(
        crate::common::fender().args([
            "simulate",
            crate::common::repo()
                .join("models/cases/A2.toml")
                .to_str()
                .unwrap(),
        ]),
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let s = simulate(
        &Collision::from_case(&load("A2")),
        &load("A2").law_with(&Inputs::new(), None).unwrap(),
        &SimOptions::default(),
    )
    .unwrap()
    .summary;
    for (label, value) in [
        (
            "mean acceleration bullet / target",
            format!(
                "{:.2} g / {:.2} g",
                s.mean_accel_bullet_g, s.mean_accel_target_g
            ),
        ),
        (
            "peak force at",
            format!("{:.1} ms", s.time_to_peak_force_s * 1e3),
        ),
        (
            "energy balance error",
            format!("{:.3} %", s.energy_balance_error.unwrap() * 100.0),
        ),
    ] {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no `{label}` line in:\n{text}"));
        assert!(line.contains(&value), "`{line}` lacks {value}");
    }
}

/// A heavy braked target broken away by a light, fast bullet moves far slower than the closing
/// rate; its velocity, formed as the bullet's less that rate, was lost in the rate's rounding and
/// the solver found it stopping again at once, piece after piece, without time advancing (a
/// `bounds_1d` input that took 48 s, then was refused after a million pieces).
#[test]
fn a_heavy_braked_target_that_breaks_away_is_solved_in_a_few_pieces() {
    use fender_core::law::{BumperLaw, PiecewiseLinear};
    let c = Collision {
        bullet_mass_kg: 99.14288207036023,
        target_mass_kg: Some(24843.264723875833),
        impact_speed_mps: 36.57720347155013,
    };
    let r = Resistance {
        bullet_brake_mu: 1.2585641260395208,
        bullet_brake_onset_s: 0.0,
        bullet_rolling: 0.07579919127183947,
        target_brake_mu: 0.7267566948958571,
        target_rolling: 0.4757305256733043,
    };
    let curve = PiecewiseLinear::new(&[
        (0.0, 0.0),
        (5.107372743780075e-6, 293971.1604486152),
        (0.3, 300000.0),
    ])
    .unwrap();
    let rule = ReboundRule::RestitutionLine {
        restitution: 0.9506828412298771,
    };
    let law = BumperLaw::new(curve, None, rule).unwrap();
    let sim = simulate_with_resistance(&c, &r, &law, &SimOptions::default()).unwrap();
    assert!(sim.pieces.len() < 100, "{} pieces", sim.pieces.len());
    let s = sim.summary;
    let momentum =
        c.bullet_mass_kg * s.delta_v_bullet_mps + c.target_mass_kg.unwrap() * s.delta_v_target_mps;
    let brakes = (r.target_brake_mu + r.target_rolling + r.bullet_brake_mu + r.bullet_rolling)
        * 24942.4
        * fender_core::STANDARD_GRAVITY_MPS2
        * s.pulse_duration_s;
    assert!(momentum.abs() <= brakes, "{momentum} N·s of {brakes}");
    assert!(s.energy_balance_error.unwrap().abs() < 1e-9);
}
