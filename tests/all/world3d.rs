//! The 3-D model: URDF loading and its errors, regression against the 1-D model, orientation
//! effects, determinism and time-step convergence.

use crate::common;

use fender_core::model::{simulate, Collision, SimOptions, Summary};
use fender_core::Case;
use fender_core::Inputs;
use fender_world::{
    parse_vehicle, simulate_3d, Capture, Crash3d, CrashWorld, Drivetrain, Offsets, Options3d,
    OrientationRule, Simulation3d, Suspension, WorldOptions,
};
use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn case(name: &str) -> Case {
    Case::load(&Inputs::new(), &repo(&format!("models/cases/{name}.toml"))).unwrap()
}

fn run_1d(case: &Case) -> Summary {
    let law = case.law_with(&Inputs::new(), None).unwrap();
    simulate(&Collision::from_case(case), &law, &SimOptions::default())
        .unwrap()
        .summary
}

fn run_3d(case: &Case, offsets: Offsets, options: &Options3d) -> Simulation3d {
    run_3d_with_friction(case, offsets, options, None)
}

/// A 3-D run with the face friction set (`None`: the case's, the URDFs' or the default).
fn run_3d_with_friction(
    case: &Case,
    offsets: Offsets,
    options: &Options3d,
    face_friction: Option<f64>,
) -> Simulation3d {
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let mut crash = Crash3d::from_case(&Inputs::new(), case)
        .unwrap()
        .with_offsets(offsets);
    crash.face_friction = face_friction.or(crash.face_friction);
    simulate_3d(&crash, &law, &OrientationRule::AreaScaling, options).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Signed relative differences 3-D vs 1-D of (ΔV_B, ΔV_T, D_max, peak force, pulse duration).
fn differences(three: &fender_core::model::Summary, one: &fender_core::model::Summary) -> [f64; 5] {
    let d = |a: f64, b: f64| (a - b) / b.abs();
    [
        d(three.delta_v_bullet_mps, one.delta_v_bullet_mps),
        d(three.delta_v_target_mps, one.delta_v_target_mps),
        d(three.max_deformation_m, one.max_deformation_m),
        d(three.peak_force_n, one.peak_force_n),
        d(three.pulse_duration_s, one.pulse_duration_s),
    ]
}

#[test]
fn one_d_equivalent_configuration_matches_the_1d_model_for_all_nine_cases() {
    let mut worst = [0.0f64; 5];
    for name in ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"] {
        let c = case(name);
        let one = run_1d(&c);
        let three = run_3d(&c, Offsets::default(), &Options3d::one_d_equivalent()).summary;
        let d = differences(&three, &one).map(f64::abs);
        println!(
            "{name}: dV_B {:+.4}% dV_T {:+.4}% Dmax {:+.4}% Fpeak {:+.4}% pulse {:+.4}%",
            d[0] * 100.0,
            d[1] * 100.0,
            d[2] * 100.0,
            d[3] * 100.0,
            d[4] * 100.0
        );
        for (w, v) in worst.iter_mut().zip(d) {
            *w = w.max(v);
        }
        assert!(d[0] < 0.01 && d[1] < 0.01, "{name}: ΔV differs: {d:?}");
        assert!(
            d[2] < 0.02 && d[3] < 0.02,
            "{name}: D_max/peak force differ: {d:?}"
        );
        assert!(d[4] < 0.03, "{name}: pulse duration differs: {d:?}");
    }
    println!("largest relative differences (dV_B, dV_T, Dmax, Fpeak, pulse): {worst:?}");
}

fn tercel_text() -> String {
    std::fs::read_to_string(repo("models/vehicles/tercel_1994.urdf")).unwrap()
}

fn urdf_error(text: &str) -> String {
    let path = Path::new("broken.urdf");
    match parse_vehicle(&Inputs::new(), path, text) {
        Ok(_) => panic!("the broken URDF was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_shipped_vehicle_loads_with_its_table_2_mass() {
    for (file, mass) in [
        ("tercel_1994.urdf", 977.0),
        ("civic_2002.urdf", 1257.0),
        ("civic_2008.urdf", 1330.0),
        ("express_2003.urdf", 2453.0),
        ("escape_2007.urdf", 1490.0),
        ("sedona_2005.urdf", 1874.0),
        ("buck_express_2003.urdf", 2453.0),
        ("buck_escape_2007.urdf", 1490.0),
        ("buck_sedona_2005.urdf", 1874.0),
    ] {
        let v =
            fender_world::load_vehicle(&Inputs::new(), &repo(&format!("models/vehicles/{file}")))
                .unwrap();
        assert!(
            (v.total_mass_kg() - mass).abs() < 0.5,
            "{file}: {}",
            v.total_mass_kg()
        );
        assert_eq!(v.wheels.len(), 4, "{file}");
        assert!(v.front_bumper.face_x_m() > 0.0 && v.rear_bumper.face_x_m() < 0.0);
    }
}

#[test]
fn a_missing_bumper_link_is_a_one_line_error_naming_file_and_element() {
    let text = tercel_text().replace("face=\"front\"", "face=\"rear\"");
    let e = urdf_error(&text);
    assert!(!e.contains('\n'));
    assert!(e.contains("broken.urdf"), "{e}");
    // Two rear bumpers: the second one is named.
    assert!(e.contains("<fender:bumper>"), "{e}");
    let text = tercel_text().replace(
        "    <fender:bumper face=\"front\" reference_height_m=\"0.47\" width_m=\"1.3\"/>\n",
        "",
    );
    let e = urdf_error(&text);
    assert!(!e.contains('\n'));
    assert!(
        e.contains("broken.urdf") && e.contains("missing bumper link") && e.contains("front"),
        "{e}"
    );
}

#[test]
fn a_chassis_without_inertial_is_a_one_line_error_naming_the_link() {
    let text = tercel_text();
    let start = text.find("    <inertial>").unwrap();
    let end = text.find("    </inertial>").unwrap() + "    </inertial>\n".len();
    let e = urdf_error(&format!("{}{}", &text[..start], &text[end..]));
    assert!(!e.contains('\n'));
    assert!(
        e.contains("broken.urdf") && e.contains("link `chassis`") && e.contains("<inertial>"),
        "{e}"
    );
}

#[test]
fn a_malformed_extension_is_a_one_line_error_naming_line_link_and_attribute() {
    let bad_number =
        tercel_text().replace("reference_height_m=\"0.48\"", "reference_height_m=\"high\"");
    let e = urdf_error(&bad_number);
    assert!(!e.contains('\n'));
    assert!(
        e.contains("broken.urdf")
            && e.contains("line ")
            && e.contains("link `rear_bumper`")
            && e.contains("reference_height_m"),
        "{e}"
    );
    let no_face = tercel_text().replace("face=\"rear\" ", "");
    let e = urdf_error(&no_face);
    assert!(
        e.contains("missing attribute `face`") && e.contains("rear_bumper"),
        "{e}"
    );
    let bad_face = tercel_text().replace("face=\"rear\"", "face=\"side\"");
    assert!(urdf_error(&bad_face).contains("face = \"side\""));
    let misplaced = tercel_text().replace(
        "<robot name=\"tercel_1994\" xmlns:fender=\"https://github.com/fender/urdf-extension\">",
        "<robot name=\"tercel_1994\" xmlns:fender=\"https://github.com/fender/urdf-extension\">\n  <fender:bumper face=\"rear\" reference_height_m=\"0.5\" width_m=\"1\"/>",
    );
    assert!(urdf_error(&misplaced).contains("misplaced"));
    let inconsistent =
        tercel_text().replace("reference_height_m=\"0.48\"", "reference_height_m=\"0.9\"");
    let e = urdf_error(&inconsistent);
    assert!(
        e.contains("outside the bumper box") && e.contains("rear_bumper"),
        "{e}"
    );
    let bad_spring = tercel_text().replacen("stiffness_npm=\"14962\"", "stiffness_npm=\"-1\"", 1);
    let e = urdf_error(&bad_spring);
    assert!(
        e.contains("joint `wheel_fl_suspension`") && e.contains("stiffness_npm"),
        "{e}"
    );
}

/// Peak-force time index of a trace.
fn peak_index(sim: &Simulation3d) -> usize {
    let f = sim
        .trace
        .as_ref()
        .unwrap()
        .values("contact_force_n")
        .unwrap();
    (0..f.len()).max_by(|&a, &b| f[a].total_cmp(&f[b])).unwrap()
}

#[test]
fn raising_the_bullet_bumper_5_cm_pitches_the_right_way_and_gives_vertical_force() {
    // System B: the Escape's bumper (14 cm) raised 5 cm over the Civic's (12 cm) overlaps 8 cm.
    // Without face friction the moments are the normal force's alone.
    let c = case("B2");
    let options = Options3d::default();
    let level = run_3d_with_friction(&c, Offsets::default(), &options, Some(0.0));
    let raised = run_3d_with_friction(
        &c,
        Offsets {
            vertical_m: 0.05,
            lateral_m: 0.0,
        },
        &options,
        Some(0.0),
    );
    let moment = |sim: &Simulation3d, name: &str| {
        sim.trace.as_ref().unwrap().values(name).unwrap()[peak_index(sim)]
    };
    let per_newton = |sim: &Simulation3d, name: &str| {
        moment(sim, name)
            / sim
                .trace
                .as_ref()
                .unwrap()
                .values("contact_force_n")
                .unwrap()[peak_index(sim)]
    };
    // The contact moves up: about the target's centre of mass the push gains nose-down (+)
    // moment arm; about the bullet's the backward push gains nose-up (−) arm.
    let dt = per_newton(&raised, "target_pitch_moment_nm")
        - per_newton(&level, "target_pitch_moment_nm");
    let db = per_newton(&raised, "bullet_pitch_moment_nm")
        - per_newton(&level, "bullet_pitch_moment_nm");
    println!("moment arm change: target {dt:+.4} m, bullet {db:+.4} m");
    assert!(dt > 0.015 && dt < 0.03, "target arm change {dt}");
    assert!(db < -0.015 && db > -0.03, "bullet arm change {db}");
    // And the bodies follow: the target's pitch at peak force moves nose-down.
    let pitch = |sim: &Simulation3d| {
        sim.trace
            .as_ref()
            .unwrap()
            .values("target_pitch_deg")
            .unwrap()[peak_index(sim)]
    };
    assert!(
        pitch(&raised) > pitch(&level),
        "{} vs {}",
        pitch(&raised),
        pitch(&level)
    );
    let vertical = raised.summary.peak_vertical_force_n.unwrap();
    println!("peak vertical force {vertical:.1} N");
    assert!(vertical > 1.0, "vertical force {vertical}");
    let overlap = raised.summary.overlap_fraction.unwrap();
    assert!((overlap - 8.0 / 12.0).abs() < 0.01, "overlap {overlap}");
    assert!(raised
        .summary
        .warnings
        .iter()
        .any(|w| w.starts_with("ASSUMPTION")));
}

#[test]
fn a_lateral_offset_yaws_both_vehicles_nose_right_when_the_bullet_is_shifted_left() {
    // On a frictionless ground (locked wheels) and frictionless faces nothing but the bumper's
    // normal force acts in the ground plane, so the yaw is the bumper moment's alone. (With
    // sprung wheels the tyres' Coulomb friction holds the yaw at this force level, and face
    // friction resists the faces' sideways slide; see docs/3d.md.)
    let c = case("A2");
    let sim = run_3d_with_friction(
        &c,
        Offsets {
            vertical_m: 0.0,
            lateral_m: 0.4,
        },
        &Options3d::one_d_equivalent(),
        Some(0.0),
    );
    let last = |name: &str| {
        *sim.trace
            .as_ref()
            .unwrap()
            .values(name)
            .unwrap()
            .last()
            .unwrap()
    };
    // The contact lies left of the target's centre line and right of the bullet's: the push
    // on the target's left rear and the bullet's right front both turn the noses right (−z).
    println!(
        "yaw bullet {} target {}",
        last("bullet_yaw_deg"),
        last("target_yaw_deg")
    );
    assert!(last("target_yaw_deg") < -0.05);
    assert!(last("bullet_yaw_deg") < -0.01);
    assert!(sim.summary.peak_yaw_target_deg.unwrap() > 0.05);
    let mirrored = run_3d_with_friction(
        &c,
        Offsets {
            vertical_m: 0.0,
            lateral_m: -0.4,
        },
        &Options3d::one_d_equivalent(),
        Some(0.0),
    );
    let yaw = *mirrored
        .trace
        .as_ref()
        .unwrap()
        .values("target_yaw_deg")
        .unwrap()
        .last()
        .unwrap();
    assert!(
        (yaw + last("target_yaw_deg")).abs() < 1e-3 * yaw.abs().max(1e-3),
        "not mirror-symmetric: {yaw}"
    );
}

#[test]
fn the_same_case_gives_byte_identical_json() {
    let c = case("C3");
    let a = run_3d(&c, Offsets::default(), &Options3d::default()).to_json();
    let b = run_3d(&c, Offsets::default(), &Options3d::default()).to_json();
    assert_eq!(a, b);
}

#[test]
fn the_3d_world_converges_in_the_time_step() {
    let c = case("B3");
    let at = |step_s: f64| {
        let mut o = Options3d::default();
        o.world.step_s = step_s;
        run_3d(&c, Offsets::default(), &o).summary
    };
    let step = Options3d::default().world.step_s;
    let coarse = at(2.0 * step);
    let default = at(step);
    let fine = at(2.5e-5);
    for (name, s) in [
        ("0.8 ms", &coarse),
        ("0.4 ms", &default),
        ("0.025 ms", &fine),
    ] {
        let e = s.energy.as_ref().unwrap();
        println!(
            "step {name}: ledger error {:.2e}, position correction {:+.3} J",
            s.energy_balance_error.unwrap(),
            e.position_correction_j
        );
        assert!(s.energy_balance_error.unwrap().abs() <= 0.005, "{name}");
    }
    let quantities = |s: &Summary| {
        [
            s.delta_v_target_mps,
            s.max_deformation_m,
            s.peak_force_n,
            s.pulse_duration_s,
        ]
    };
    for ((c4, d1), f) in quantities(&coarse)
        .iter()
        .zip(quantities(&default))
        .zip(quantities(&fine))
    {
        let err_default = rel(d1, f);
        let err_coarse = rel(*c4, f);
        println!("coarse {err_coarse:.2e} default {err_default:.2e}");
        assert!(
            err_default < 2e-3,
            "default step not converged: {err_default}"
        );
        assert!(
            err_default < err_coarse || err_coarse < 1e-4,
            "no convergence: {err_coarse} → {err_default}"
        );
    }
}

#[test]
fn the_curve_set_reproduces_its_measured_curves_and_interpolates_between() {
    use fender_core::law::ReboundRule;
    use fender_world::OrientationSet;
    let set =
        OrientationSet::load(&Inputs::new(), &repo("models/systems/A_orientations.toml")).unwrap();
    let rule = ReboundRule::RestitutionLine { restitution: 0.5 };
    let (low, w0) = set.law_at(0.0, rule).unwrap();
    let (high, _) = set.law_at(0.076, rule).unwrap();
    let (mid, _) = set.law_at(0.038, rule).unwrap();
    assert!(w0.is_none());
    let a =
        fender_core::law::QsMeasurement::read_csv(&Inputs::new(), &repo("models/systems/A_qs.csv"))
            .unwrap();
    let r = fender_core::law::QsMeasurement::read_csv(
        &Inputs::new(),
        &repo("models/systems/A_raised_qs.csv"),
    )
    .unwrap();
    for d in [0.01, 0.05, 0.09] {
        assert!((low.compression().force(d) - a.compression.force(d)).abs() < 1e-6);
        assert!((high.compression().force(d) - r.compression.force(d)).abs() < 1e-6);
        let half = 0.5 * (a.compression.force(d) + r.compression.force(d));
        assert!((mid.compression().force(d) - half).abs() < 1e-6);
    }
    let (_, outside) = set.law_at(0.1, rule).unwrap();
    assert!(outside.unwrap().contains("outside the curve set"));
}

#[test]
fn realistic_suspension_differences_stay_small_and_are_tabulated() {
    println!("| case | ΔV target 1-D (m/s) | ΔV target 3-D (m/s) | ΔV target | ΔV bullet | D_max | peak force | pulse | ε 1-D / 3-D | peak pitch B / T (°) | peak accel T 1-D / 3-D (g) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for name in ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"] {
        let c = case(name);
        let one = run_1d(&c);
        let three = run_3d(&c, Offsets::default(), &Options3d::default()).summary;
        // Percent, ΔV of the target first (the README table's column order).
        let [b, t, dm, f, p] = differences(&three, &one).map(|v| v * 100.0);
        let d = [t, b, dm, f, p];
        println!(
            "| {name} | {:.3} | {:.3} | {:+.2} % | {:+.2} % | {:+.2} % | {:+.2} % | {:+.2} % | {:.3} / {:.3} | {:.2} / {:.2} | {:.2} / {:.2} |",
            one.delta_v_target_mps,
            three.delta_v_target_mps,
            d[0],
            d[1],
            d[2],
            d[3],
            d[4],
            one.restitution,
            three.restitution,
            three.peak_pitch_bullet_deg.unwrap(),
            three.peak_pitch_target_deg.unwrap(),
            one.peak_accel_target_g,
            three.peak_accel_target_g,
        );
        // Suspension and rolling wheels change the answer, but not beyond a few per cent.
        for v in d {
            assert!(v.abs() < 10.0, "{name}: {d:?}");
        }
    }
}

#[test]
fn a_sweep_runs_on_every_rayon_thread_and_keeps_grid_order() {
    use fender_world::run_sweep;
    use std::collections::BTreeSet;
    use std::sync::Mutex;
    let c = case("A1");
    let law = c.law_with(&Inputs::new(), None).unwrap();
    let crash = Crash3d::from_case(&Inputs::new(), &c).unwrap();
    let threads = Mutex::new(BTreeSet::new());
    let vertical: Vec<f64> = (0..8).map(|i| -0.02 + 0.005 * i as f64).collect();
    let rows = run_sweep(
        &crash,
        &law,
        &OrientationRule::AreaScaling,
        &Options3d::one_d_equivalent(),
        &fender_world::sweep_grid(&vertical, &[0.0, 0.1]),
        false,
        &|| {
            threads
                .lock()
                .unwrap()
                .insert(rayon::current_thread_index());
        },
    );
    assert_eq!(rows.len(), 16);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.vertical_offset_m, vertical[i / 2]);
        assert_eq!(row.lateral_offset_m, [0.0, 0.1][i % 2]);
        assert!(row.summary.is_some(), "{:?}", row.error);
    }
    let used = threads.lock().unwrap().len();
    println!(
        "rayon threads available {}, used {used}",
        rayon::current_num_threads()
    );
    assert!(
        used >= rayon::current_num_threads().min(2),
        "used {used} threads"
    );
}

#[test]
fn a_case_with_a_curve_set_uses_the_curve_measured_at_its_offset() {
    let text = |offset: f64| {
        format!(
            "name = \"A2 raised\"\n[bullet]\nmass_kg = 2453.0\nimpact_speed_mps = 2.5\nvertical_offset_m = {offset}\n[target]\nmass_kg = 977.0\n[bumper_system]\ncurve = \"../systems/A_qs.csv\"\norientations = \"../systems/A_orientations.toml\"\nrestitution = 0.5\n"
        )
    };
    let run = |offset: f64| {
        let c = Case::parse(&repo("models/cases/A2_raised.toml"), &text(offset)).unwrap();
        let law = c.law_with(&Inputs::new(), None).unwrap();
        let rule = OrientationRule::for_case(&Inputs::new(), &c).unwrap();
        assert!(matches!(rule, OrientationRule::CurveSet(_)));
        let crash = Crash3d::from_case(&Inputs::new(), &c).unwrap();
        simulate_3d(&crash, &law, &rule, &Options3d::one_d_equivalent())
            .unwrap()
            .summary
    };
    let level = run(0.0);
    let raised = run(0.076);
    // The raised system is softer (no face-bar rotation, the Tercel's brackets bend): it
    // crushes further for the same energy.
    println!(
        "D_max level {:.4} raised {:.4}",
        level.max_deformation_m, raised.max_deformation_m
    );
    assert!(raised.max_deformation_m > level.max_deformation_m + 0.003);
    assert!(raised
        .warnings
        .iter()
        .any(|w| w.contains("interpolated from the curve set")));
    // The van's 24 cm bar raised 7.6 cm still covers the Tercel's 12 cm bar: no width or
    // area scaling on top of the measured curve.
    assert!(!raised.warnings.iter().any(|w| w.starts_with("ASSUMPTION")));
}

#[test]
fn a_rigid_barrier_in_the_locked_world_matches_the_1d_barrier_model() {
    let text = "[bullet]\nmass_kg = 1490.0\nimpact_speed_mps = 1.5\n[target]\nrigid_barrier = true\n[bumper_system]\ncurve = \"../systems/B_qs.csv\"\nrestitution = 0.4\n";
    let c = Case::parse(&repo("models/cases/barrier.toml"), text).unwrap();
    let one = run_1d(&c);
    let three = run_3d(&c, Offsets::default(), &Options3d::one_d_equivalent()).summary;
    assert_eq!(three.delta_v_target_mps, 0.0);
    assert!(rel(three.delta_v_bullet_mps, one.delta_v_bullet_mps) < 0.01);
    assert!(rel(three.max_deformation_m, one.max_deformation_m) < 0.02);
    assert!(rel(three.pulse_duration_s, one.pulse_duration_s) < 0.03);
}

#[test]
fn the_replay_has_a_pose_per_frame_and_the_contact_during_the_pulse() {
    let sim = run_3d(&case("A2"), Offsets::default(), &Options3d::default());
    let replay = sim.replay.as_ref().unwrap();
    assert_eq!(replay.times_s.len(), sim.trace.as_ref().unwrap().len());
    assert_eq!(replay.contacts.len(), sim.trace.as_ref().unwrap().len());
    // Bullet, target and four wheels each.
    assert_eq!(replay.bodies.len(), 10);
    for body in &replay.bodies {
        assert_eq!(body.poses.len(), replay.times_s.len(), "{}", body.name);
    }
    let pulse = sim.summary.pulse_duration_s;
    let during = sim.trace.as_ref().unwrap().index_at(0.5 * pulse);
    let after = sim.trace.as_ref().unwrap().index_at(pulse + 0.01);
    let contact = replay.contacts[during].expect("in contact mid-pulse");
    assert!(contact.force_n[0] > 1e3 && contact.normal[0] > 0.99);
    assert!(replay.contacts[after].is_none());
}

#[test]
fn a_braked_target_gains_less_speed_and_then_slides_to_rest_at_mu_g() {
    let c = case("A2");
    let mut braked = Options3d::default();
    braked.world.target_braked = true;
    // Frictionless faces: with face friction the crash leaves the target's rear pushed down,
    // and its rebound on the springs raises the tyre loads in the window measured below.
    let free = run_3d_with_friction(&c, Offsets::default(), &Options3d::default(), Some(0.0));
    let held = run_3d_with_friction(&c, Offsets::default(), &braked, Some(0.0));
    println!(
        "ΔV target free {:.3} braked {:.3}",
        free.summary.delta_v_target_mps, held.summary.delta_v_target_mps
    );
    assert!(held.summary.delta_v_target_mps < free.summary.delta_v_target_mps - 0.1);
    // After separation only the sliding tyres act: deceleration μ·g with μ = 0.9.
    let v = held
        .trace
        .as_ref()
        .unwrap()
        .values("target_velocity_mps")
        .unwrap();
    let t0 = held.summary.pulse_duration_s + 0.01;
    let (i0, i1) = (
        held.trace.as_ref().unwrap().index_at(t0),
        held.trace.as_ref().unwrap().index_at(t0 + 0.1),
    );
    let decel = (v[i0] - v[i1])
        / (held.trace.as_ref().unwrap().time(i1) - held.trace.as_ref().unwrap().time(i0));
    println!("post-crash deceleration {decel:.3} m/s²");
    assert!(rel(decel, 0.9 * 9.80665) < 0.05, "deceleration {decel}");
    // The free-rolling target keeps its speed.
    let w = free
        .trace
        .as_ref()
        .unwrap()
        .values("target_velocity_mps")
        .unwrap();
    let f0 = free
        .trace
        .as_ref()
        .unwrap()
        .index_at(free.summary.pulse_duration_s + 0.01);
    assert!((w[f0] - w[w.len() - 1]).abs() < 0.02);
}

#[test]
fn the_sweep_command_writes_csv_json_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let prefix = dir.path().join("b1");
    let out = common::run_ok(
        common::fender()
            .args(["sweep", repo("models/cases/B1.toml").to_str().unwrap()])
            .args([
                "--vertical-offset",
                "-0.02..0.02:0.02",
                "--suspension",
                "locked",
            ])
            .arg("--out")
            .arg(&prefix),
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("ASSUMPTION"));
    let csv = std::fs::read_to_string(dir.path().join("b1.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("vertical_offset_m,lateral_offset_m,status,delta_v_bullet_mps"));
    assert_eq!(lines.len(), 4);
    assert!(lines[1..].iter().all(|l| l.split(',').nth(2) == Some("ok")));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b1.json")).unwrap())
            .unwrap();
    assert_eq!(json["rows"].as_array().unwrap().len(), 3);
    assert_eq!(json["rows"][1]["summary"]["model"], "3d");
    let png = std::fs::read(dir.path().join("b1.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    // Nothing but the three outputs is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
}

#[test]
fn simulate_3d_json_has_the_1d_fields_and_the_3d_fields() {
    let dir = tempfile::tempdir().unwrap();
    let json_path = dir.path().join("a2.json");
    let out = common::run_ok(
        common::fender()
            .args(["simulate", repo("models/cases/A2.toml").to_str().unwrap()])
            .args(["--model", "3d", "--json"])
            .arg(&json_path),
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    for key in [
        "delta_v_bullet_mps",
        "delta_v_target_mps",
        "max_deformation_m",
        "peak_force_n",
        "pulse_duration_s",
        "common_velocity_time_s",
        "restitution",
        "energy_absorbed_j",
        "peak_pitch_bullet_deg",
        "peak_pitch_target_deg",
        "peak_yaw_bullet_deg",
        "peak_yaw_target_deg",
        "peak_vertical_force_n",
        "overlap_fraction",
        "vertical_force_target_n",
        "pitch_bullet_deg",
        "pitch_target_deg",
        "energy_balance_error",
        "time_to_peak_force_s",
        "mean_accel_bullet_g",
        "mean_accel_target_g",
    ] {
        assert!(json[key].is_number(), "{key} missing");
    }
    assert!(json["override"].is_null(), "aligned A2 has no override");
    for key in common::ENERGY_LEDGER_KEYS {
        assert!(json["energy"][key].is_number(), "energy.{key} missing");
    }
    assert_eq!(json["model"], "3d");
    // The default vehicles are announced.
    assert!(String::from_utf8_lossy(&out.stdout).contains("closest in mass"));
}

#[test]
fn sweep_rrd_holds_one_recording_per_offset() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("sweep.rrd");
    common::run_ok(
        common::fender()
            .args(["sweep", repo("models/cases/A1.toml").to_str().unwrap()])
            .args([
                "--vertical-offset=-0.02..0.02:0.02",
                "--suspension",
                "locked",
            ])
            .arg("--out")
            .arg(dir.path().join("s"))
            .arg("--rrd")
            .arg(&rrd),
    );
    let recordings = fender_viz::read_rrd(&rrd).unwrap();
    assert_eq!(recordings.len(), 3, "one recording per offset");
    let ids: std::collections::BTreeSet<&str> =
        recordings.iter().map(|r| r.recording_id.as_str()).collect();
    assert_eq!(
        ids.len(),
        3,
        "recordings are named by their offsets: {ids:?}"
    );
    for r in &recordings {
        assert!(r
            .entity_paths()
            .iter()
            .any(|p| p.starts_with("/world/") || p.starts_with("world/")));
    }
}

/// A2 with the bullet's bumper moved by `raise_m`, sprung suspension, default face friction.
fn a2_raised(raise_m: f64) -> Simulation3d {
    run_3d(
        &case("A2"),
        Offsets {
            vertical_m: raise_m,
            lateral_m: 0.0,
        },
        &Options3d::default(),
    )
}

#[test]
fn the_vertical_force_follows_the_face_geometry_above_and_below() {
    // The van's face bar is flat over its lower 19 cm and leans back over its top 5 cm
    // (models/vehicles/README.md). Lowered 6 cm, the Tercel's cover supports (top 6 cm below
    // the bar's top when aligned) sit 1 cm up the inclined top: the normal tilts up, the target
    // is pushed up and forward, the van down and back. (Lowered exactly 5 cm, the supports'
    // lower edge sits on the lower edge of the incline, and sub-millimetre settling decides
    // which face they meet; docs/3d.md.) Raised 5 cm, they meet the flat face: only the face
    // friction acts vertically, and it resists the faces' relative slide.
    let level = a2_raised(0.0);
    let low = a2_raised(-0.06);
    let high = a2_raised(0.05);
    for (name, s) in [("aligned", &level), ("-6 cm", &low), ("+5 cm", &high)] {
        println!(
            "{name}: ΔV T {:.4} B {:.4} m/s, peak normal {:.0} N, vertical on target {:+.0} N, pitch B {:+.3}° T {:+.3}°, override {:?}",
            s.summary.delta_v_target_mps,
            s.summary.delta_v_bullet_mps,
            s.summary.peak_force_n,
            s.results.vertical_force_target_n,
            s.results.pitch_bullet_deg,
            s.results.pitch_target_deg,
            s.results.override_event
        );
    }
    let ratio = |s: &Simulation3d| s.results.vertical_force_target_n / s.summary.peak_force_n;
    assert!(
        ratio(&low) >= 0.03,
        "lowered: vertical/normal {}",
        ratio(&low)
    );
    assert!(
        low.results.vertical_force_target_n * high.results.vertical_force_target_n < 0.0,
        "the vertical force changes sign between -6 and +5 cm"
    );
    // Lowered: the target's rear is lifted (pitch nose-down, +) and the van's nose pushed down.
    assert!(
        low.results.pitch_target_deg > 0.0,
        "{}",
        low.results.pitch_target_deg
    );
    assert!(low.results.pitch_bullet_deg > level.results.pitch_bullet_deg);
    assert!(
        rel(
            low.summary.delta_v_target_mps,
            level.summary.delta_v_target_mps
        ) > 1e-3
    );
}

#[test]
fn a_raise_that_misses_the_beam_is_an_override_and_the_bodies_stop_the_bullet() {
    // Raised 25 cm the van's face bar (0.61–0.85 m) passes over the Tercel's bumper
    // (0.42–0.54 m): override at first contact, and the bodies carry the crash.
    let s = a2_raised(0.25);
    let o = s.results.override_event.expect("override reported");
    println!(
        "override {o:?}; body penetration {:.1} mm; ΔV T {:.3} m/s",
        s.results.max_body_penetration_m * 1e3,
        s.summary.delta_v_target_mps
    );
    assert_eq!(o.rider, "bullet");
    assert_eq!(o.time_s, 0.0);
    assert!(o.offset_m > 0.18, "{}", o.offset_m);
    let last = case("A2")
        .law_with(&Inputs::new(), None)
        .unwrap()
        .compression()
        .last_deformation();
    assert!(
        s.results.max_body_penetration_m <= last,
        "{}",
        s.results.max_body_penetration_m
    );
    assert!(s.summary.delta_v_target_mps > 0.5);
    assert!(s.summary.warnings.iter().any(|w| w.contains("override")));
}

#[test]
fn an_override_mid_crash_hands_over_to_the_bodies_without_throwing_them_apart() {
    // Lowered 15 cm the van's bar meets a quarter of the Tercel's bumper, crushes it about
    // 9.5 cm, and the Tercel's bumper rides over at about 120 ms. The van's bar then already
    // lies some 8 cm inside the Tercel's body box (crushed bumper): the bumper-to-body pairs
    // that join the body contact start from there. Before they did, the stiff body law pushed
    // with 1.6 MN at once and threw the Tercel off at 8.2 m/s, 3.4 times the most momentum
    // allows.
    let s = a2_raised(-0.15);
    let c = case("A2");
    let o = s.results.override_event.expect("override reported");
    assert_eq!(o.rider, "target");
    assert!(o.time_s > 0.05, "mid-crash: {}", o.time_s);
    let (m_b, m_t) = (c.bullet.mass_kg, c.target_mass().unwrap());
    let most = 2.0 * m_b / (m_b + m_t) * c.bullet.impact_speed_mps;
    let dv = s.summary.delta_v_target_mps;
    println!(
        "override {o:?}; ΔV T {dv:.3} m/s (elastic bound {most:.3}); body penetration {:.1} mm; ledger {:.5}",
        s.results.max_body_penetration_m * 1e3,
        s.summary.energy_balance_error.unwrap()
    );
    assert!(dv > 0.0 && dv < most, "{dv} vs {most}");
    assert!(s.summary.energy_balance_error.unwrap().abs() <= 0.005);
    let last = c
        .law_with(&Inputs::new(), None)
        .unwrap()
        .compression()
        .last_deformation();
    assert!(s.results.max_body_penetration_m <= last);
}

#[test]
fn the_energy_ledger_closes_on_every_paper_case() {
    // Every force on the vehicles is either applied by fender (law, face friction, body
    // contact, brakes, rolling resistance, suspension springs and dampers) and metered, or is a
    // rapier constraint (tyre contacts, joint axes). Rapier's position correction, which moves
    // bodies without velocity, is metered as `position_correction_j`.
    for name in ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"] {
        for options in [Options3d::one_d_equivalent(), Options3d::default()] {
            let s = run_3d(&case(name), Offsets::default(), &options);
            let e = s.summary.energy.as_ref().unwrap();
            let error = s.summary.energy_balance_error.unwrap();
            println!(
                "{name} {:?}: error {error:.6}, KE {:.1} -> {:.1} + {:.1} J, law {:.1}/{:.1} J, friction {:.3} J, dampers {:.2} J, potential {:+.2} J (correction {:+.2} J), wheels {:.1} J",
                options.world.suspension,
                e.initial_kinetic_j,
                e.final_kinetic_bullet_j,
                e.final_kinetic_target_j,
                e.absorbed_by_law_j,
                e.returned_by_law_j,
                e.contact_friction_j,
                e.suspension_j,
                e.potential_change_j,
                e.position_correction_j,
                e.final_wheels_j
            );
            assert!(
                error.abs() <= 0.005,
                "{name} {:?}: {error}",
                options.world.suspension
            );
            assert_eq!(error, e.balance_error());
            // The position correction is a few joules of sinking into the soft tyre contacts,
            // not a hidden remainder: it stays far below the crash energy.
            assert!(
                e.position_correction_j.abs() < 0.01 * e.initial_kinetic_j,
                "{name}: correction {} J",
                e.position_correction_j
            );
            // The law's measured work matches its curve: absorbed up to D_max, returned after.
            assert!(
                rel(e.absorbed_by_law_j, s.summary.energy_absorbed_j) < 0.01,
                "{name}"
            );
        }
    }
}

#[test]
fn an_unmetered_force_shows_in_the_ledger() {
    // A target whose wheels are locked against spin by their joints (`target_braked`) slides
    // on rapier's tyre friction, which fender does not meter: the ledger must not close.
    let mut options = Options3d::default();
    options.world.target_braked = true;
    let s = run_3d(&case("A2"), Offsets::default(), &options);
    let error = s.summary.energy_balance_error.unwrap();
    println!("target sliding on locked wheels: balance error {error:.4}");
    assert!(error > 0.01, "{error}");
}

#[test]
fn pre_impact_braking_dips_the_nose_before_contact() {
    let c = case("A2");
    let law = c.law_with(&Inputs::new(), None).unwrap();
    let mut crash = Crash3d::from_case(&Inputs::new(), &c).unwrap();
    let free = simulate_3d(
        &crash,
        &law,
        &OrientationRule::AreaScaling,
        &Options3d::default(),
    )
    .unwrap();
    crash.drivetrains[0] = fender_world::Drivetrain {
        brake_mu: 0.7,
        brake_onset_s: -0.3,
        rolling_resistance: 0.0,
    };
    let braked = simulate_3d(
        &crash,
        &law,
        &OrientationRule::AreaScaling,
        &Options3d::default(),
    )
    .unwrap();
    println!(
        "dive at contact {:.3}° (free {:.3}°); ΔV T {:.4} vs {:.4} m/s; ledger {:+.5}",
        braked.results.pitch_bullet_at_contact_deg,
        free.results.pitch_bullet_at_contact_deg,
        braked.summary.delta_v_target_mps,
        free.summary.delta_v_target_mps,
        braked.summary.energy_balance_error.unwrap()
    );
    assert!(braked.results.pitch_bullet_at_contact_deg > 0.2);
    assert!(free.results.pitch_bullet_at_contact_deg.abs() < 0.01);
    assert!(braked.summary.delta_v_target_mps < free.summary.delta_v_target_mps);
    assert!(braked.summary.energy.unwrap().tyre_j > 0.0);
}

#[test]
fn impossible_urdf_numbers_are_refused_naming_the_key() {
    let wheel_mass = tercel_text().replacen("<mass value=\"20.0\"/>", "<mass value=\"0\"/>", 1);
    let e = urdf_error(&wheel_mass);
    assert!(
        e.contains("link `wheel_fl`") && e.contains("<mass>") && e.contains("wheel mass"),
        "{e}"
    );
    let radius = tercel_text().replacen("radius=\"0.28\"", "radius=\"0\"", 1);
    let e = urdf_error(&radius);
    assert!(e.contains("`radius`") && e.contains("tyre radius"), "{e}");
    let inertia = tercel_text().replacen("iyy=\"0.941\"", "iyy=\"NaN\"", 1);
    assert!(urdf_error(&inertia).contains("`iyy`"));
    // A spin inertia beyond m·r² with transverse moments large enough that the tensor itself
    // is possible (iyy ≤ ixx + izz).
    let spin = tercel_text().replacen(
        "ixx=\"0.564\" ixy=\"0\" ixz=\"0\" iyy=\"0.941\" iyz=\"0\" izz=\"0.564\"",
        "ixx=\"5.0\" ixy=\"0\" ixz=\"0\" iyy=\"9.0\" iyz=\"0\" izz=\"5.0\"",
        1,
    );
    assert!(urdf_error(&spin).contains("mass × radius²"));
    let flat = tercel_text().replacen("iyy=\"0.941\"", "iyy=\"9.0\"", 1);
    assert!(urdf_error(&flat).contains("exceeds `izz` + `ixx`"));
    let negative_box = tercel_text().replace("size=\"0.162 1.3 0.12\"", "size=\"0.162 1.3 -0.12\"");
    let e = urdf_error(&negative_box);
    assert!(
        e.contains("box size z") && e.contains("impact_bar") && !e.contains("reference_height_m"),
        "{e}"
    );
    let friction = tercel_text().replace(
        "width_m=\"1.3\"/>\n  </link>\n  <joint name=\"rear",
        "width_m=\"1.3\" face_friction=\"-1\"/>\n  </link>\n  <joint name=\"rear",
    );
    assert!(urdf_error(&friction).contains("face_friction"));
}

/// ΔV of a target held by a Coulomb brake force μ·m·g, by a direct two-mass integration of the
/// same law (an independent 1-D reference: 1 µs steps, the brake acts only while the target
/// moves forward or the push exceeds it).
fn one_d_braked_target_delta_v(case: &Case, brake_mu: f64) -> f64 {
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let (mb, mt) = (case.bullet.mass_kg, case.target_mass().unwrap());
    let brake = brake_mu * mt * 9.80665;
    let (mut xb, mut vb, mut xt, mut vt) = (0.0f64, case.bullet.impact_speed_mps, 0.0f64, 0.0f64);
    let mut state = fender_core::law::LawState::new();
    let dt = 1e-6;
    let mut loaded = false;
    loop {
        let force = law.update(xb - xt, &mut state);
        if force > 0.0 {
            loaded = true;
        } else if loaded {
            return vt;
        }
        let resist = if vt > 0.0 { brake } else { force.min(brake) };
        vb -= force / mb * dt;
        vt += (force - resist) / mt * dt;
        vt = vt.max(0.0);
        xb += vb * dt;
        xt += vt * dt;
    }
}

#[test]
fn a_braked_target_in_3d_gains_the_delta_v_of_the_1d_reference() {
    let c = case("A2");
    let law = c.law_with(&Inputs::new(), None).unwrap();
    let mut crash = Crash3d::from_case(&Inputs::new(), &c).unwrap();
    crash.drivetrains[1].brake_mu = 0.6;
    crash.drivetrains[1].brake_onset_s = f64::NEG_INFINITY;
    let reference = one_d_braked_target_delta_v(&c, 0.6);
    let free = one_d_braked_target_delta_v(&c, 0.0);
    // The project's 1-D model with the same braking force (the acceptance comparison), which the
    // independent two-mass integration above must confirm.
    let braked_1d = fender_core::model::Resistance {
        target_brake_mu: 0.6,
        ..fender_core::model::Resistance::from_case(&c)
    };
    let model_1d = fender_core::model::simulate_with_resistance(
        &fender_core::model::Collision::from_case(&c),
        &braked_1d,
        &law,
        &fender_core::model::SimOptions::default(),
    )
    .unwrap()
    .summary
    .delta_v_target_mps;
    assert!(
        rel(model_1d, reference) < 0.002,
        "1-D model {model_1d} vs the two-mass integration {reference}"
    );
    for options in [Options3d::one_d_equivalent(), Options3d::default()] {
        let s = simulate_3d(&crash, &law, &OrientationRule::AreaScaling, &options).unwrap();
        let dv = s.summary.delta_v_target_mps;
        println!(
            "{:?}: braked target ΔV 3-D {dv:.4} m/s, 1-D model {model_1d:.4}, two-mass reference {reference:.4} (free {free:.4}), difference to the 1-D model {:+.2} %, ledger {:.4}",
            options.world.suspension,
            100.0 * (dv - model_1d) / model_1d,
            s.summary.energy_balance_error.unwrap()
        );
        if options.world.suspension == fender_world::Suspension::Locked {
            assert!(
                rel(dv, model_1d) < 0.02,
                "3-D {dv} vs the 1-D model {model_1d}"
            );
            assert!(s.summary.energy_balance_error.unwrap().abs() <= 0.005);
        }
    }
    assert!(
        reference < free - 0.05,
        "the brake matters: {reference} vs {free}"
    );
}

/// μ comes from the case when it sets `bumper_system.face_friction`, else from the bumpers'
/// URDF `face_friction`, else the documented default.
#[test]
fn a_urdf_face_friction_applies_when_the_case_gives_none() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("tercel.urdf");
    let with_mu = tercel_text().replace(
        "width_m=\"1.3\"/>\n  </link>\n  <joint name=\"rear",
        "width_m=\"1.3\" face_friction=\"0.8\"/>\n  </link>\n  <joint name=\"rear",
    );
    assert_ne!(with_mu, tercel_text(), "the edit found its place");
    std::fs::write(&urdf, with_mu).unwrap();
    let a2 = std::fs::read_to_string(repo("models/cases/A2.toml"))
        .unwrap()
        .replace(
            "../systems/",
            &format!("{}/", repo("models/systems").display()),
        );
    let mu_of = |case_text: String| {
        let path = dir.path().join("a2.toml");
        std::fs::write(&path, case_text).unwrap();
        Crash3d::from_case(&Inputs::new(), &Case::load(&Inputs::new(), &path).unwrap())
            .unwrap()
            .face_friction()
    };
    assert_eq!(mu_of(a2.clone()), fender_world::DEFAULT_FACE_FRICTION);
    let with_urdf = a2.replace("[target]\n", &format!("[target]\nurdf = {:?}\n", urdf));
    assert_eq!(mu_of(with_urdf.clone()), 0.8);
    let with_key = with_urdf.replace(
        "restitution = 0.54",
        "restitution = 0.54\nface_friction = 0.25",
    );
    assert_eq!(mu_of(with_key), 0.25);
}

/// A bumper part given as a `<mesh>` (OBJ or ASCII STL, read as its convex hull) behaves as the
/// `<box>` it describes, and a mesh with no solid hull is refused naming the file.
#[test]
fn a_mesh_part_acts_as_the_box_it_describes() {
    let dir = tempfile::tempdir().unwrap();
    let (hx, hy, hz) = (0.081, 0.65, 0.06);
    let corners: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            [s(1) * hx, s(2) * hy, s(4) * hz]
        })
        .collect();
    let obj: String = corners
        .iter()
        .map(|[x, y, z]| format!("v {x} {y} {z}\n"))
        .collect();
    let stl: String = corners
        .iter()
        .map(|[x, y, z]| format!("vertex {x} {y} {z}\n"))
        .collect();
    std::fs::write(dir.path().join("bar.obj"), obj).unwrap();
    std::fs::write(dir.path().join("bar.stl"), stl).unwrap();
    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 -0.65 -0.06\nv 0 0.65 -0.06\nv 0 -0.65 0.06\nv 0 0.65 0.06\n",
    )
    .unwrap();
    let box_geometry = "<geometry><box size=\"0.162 1.3 0.12\"/></geometry>";
    assert!(tercel_text().contains(box_geometry));
    let a2 = std::fs::read_to_string(repo("models/cases/A2.toml"))
        .unwrap()
        .replace(
            "../systems/",
            &format!("{}/", repo("models/systems").display()),
        );
    let run_with = |geometry: &str| {
        let urdf = dir.path().join("tercel.urdf");
        std::fs::write(&urdf, tercel_text().replacen(box_geometry, geometry, 1)).unwrap();
        let path = dir.path().join("a2.toml");
        std::fs::write(
            &path,
            a2.replace("[target]\n", &format!("[target]\nurdf = {urdf:?}\n")),
        )
        .unwrap();
        let case = Case::load(&Inputs::new(), &path).map_err(|e| e.to_string())?;
        Crash3d::from_case(&Inputs::new(), &case)
            .map(|_| run_3d(&case, Offsets::default(), &Options3d::one_d_equivalent()).summary)
            .map_err(|e| e.to_string())
    };
    let as_box = run_with(box_geometry).unwrap();
    for mesh in ["bar.obj", "bar.stl"] {
        let as_mesh =
            run_with(&format!("<geometry><mesh filename=\"{mesh}\"/></geometry>")).unwrap();
        for (what, a, b) in [
            (
                "ΔV target",
                as_mesh.delta_v_target_mps,
                as_box.delta_v_target_mps,
            ),
            ("D_max", as_mesh.max_deformation_m, as_box.max_deformation_m),
            ("peak force", as_mesh.peak_force_n, as_box.peak_force_n),
        ] {
            assert!(rel(a, b) < 1e-3, "{mesh}: {what} {a} against the box's {b}");
        }
    }
    let e = run_with("<geometry><mesh filename=\"flat.obj\"/></geometry>").unwrap_err();
    assert!(e.contains("flat.obj") && e.contains("convex hull"), "{e}");
}

/// The terminal table of a 3-D run shows the signed orientation figures the JSON carries.
#[test]
fn the_printed_3d_table_shows_the_signed_orientation_figures() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("a2.json");
    let case = crate::common::repo().join("models/cases/A2.toml");
    let out = crate::common::run_ok(crate::common::fender().args([
        "simulate",
        case.to_str().unwrap(),
        "--model",
        "3d",
        "--json",
        json.to_str().unwrap(),
    ]));
    let text = String::from_utf8_lossy(&out.stdout);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let number = |key: &str| j[key].as_f64().unwrap();
    for (label, value) in [
        (
            "vertical force on target at peak",
            format!("{:+.2} kN", number("vertical_force_target_n") / 1e3),
        ),
        (
            "pitch bullet / target (signed)",
            format!(
                "{:+.3}° / {:+.3}°",
                number("pitch_bullet_deg"),
                number("pitch_target_deg")
            ),
        ),
        ("override", "none".to_string()),
        (
            "max body interpenetration",
            format!("{:.1} mm", number("max_body_penetration_m") * 1e3),
        ),
    ] {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no `{label}` line in:\n{text}"));
        assert!(line.contains(&value), "`{line}` lacks {value}");
    }
    assert!(j["override"].is_null());
}

/// Largest displacement of any body, m, and largest body speed, m/s, of the world left alone
/// (no contact forces) for `time_s` at its crash step.
fn drift_at_rest(world: &mut CrashWorld, time_s: f64) -> (f64, f64) {
    let poses = |w: &CrashWorld| {
        let mut p = vec![w.chassis_pose(&w.bullet), w.chassis_pose(&w.target)];
        p.extend(w.wheel_poses(&w.bullet));
        p.extend(w.wheel_poses(&w.target));
        p
    };
    let start = poses(world);
    let (mut moved, mut speed) = (0.0f64, 0.0f64);
    while world.time_s() < time_s {
        world.apply_contact_forces(&[]);
        world.step();
        for (p, q) in poses(world).iter().zip(&start) {
            moved = moved.max((p.translation - q.translation).length());
        }
        for v in [&world.bullet, &world.target] {
            speed = speed.max(world.chassis_velocity(v).length());
        }
    }
    (moved, speed)
}

#[test]
fn every_shipped_vehicle_starts_the_crash_at_rest_on_its_tyres() {
    // The vehicles are placed at the static equilibrium on their preloaded springs and rapier's
    // soft tyre contacts; left alone for 0.3 s (a crash) no body may move by more than 1 µm
    // and no chassis reach 0.1 mm/s (after the former 0.15 s of settling from the design
    // height, a body of the Express buck moved 1.8 mm and its chassis reached 8.5 mm/s).
    let load = |file: &str| {
        fender_world::load_vehicle(&Inputs::new(), &repo(&format!("models/vehicles/{file}")))
    };
    for suspension in [Suspension::Sprung, Suspension::Locked] {
        let options = WorldOptions {
            suspension,
            ..WorldOptions::default()
        };
        for (bullet, target) in [
            ("buck_express_2003.urdf", "tercel_1994.urdf"),
            ("buck_escape_2007.urdf", "civic_2002.urdf"),
            ("buck_sedona_2005.urdf", "civic_2008.urdf"),
            ("express_2003.urdf", "escape_2007.urdf"),
            ("sedona_2005.urdf", "express_2003.urdf"),
        ] {
            let (b, t) = (load(bullet).unwrap(), load(target).unwrap());
            let mut world = CrashWorld::new(
                &b,
                Some(&t),
                0.0,
                Offsets::default(),
                &options,
                [Drivetrain::default(); 2],
            );
            let (moved, speed) = drift_at_rest(&mut world, 0.3);
            println!(
                "{suspension:?} {bullet} / {target}: moved {moved:.2e} m, speed {speed:.2e} m/s"
            );
            assert!(
                moved < 1e-6 && speed < 1e-4,
                "{suspension:?} {bullet} / {target}: moved {moved:.2e} m, speed {speed:.2e} m/s"
            );
        }
    }
}

#[test]
fn coarse_steps_after_separation_leave_the_crash_and_its_peaks_unchanged() {
    // Coarse steps start once the faces are 3 mm below their permanent set: everything decided
    // before separation must be the same as with the crash step throughout, and the peak pitch
    // and yaw (reached after separation too) within max(0.001°, 1 %).
    let fine_throughout = Options3d {
        coarse_step_s: None,
        ..Options3d::default()
    };
    let offsets = [
        Offsets::default(),
        Offsets {
            vertical_m: 0.05,
            lateral_m: 0.0,
        },
        Offsets {
            vertical_m: -0.03,
            lateral_m: 0.2,
        },
    ];
    for name in ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"] {
        let c = case(name);
        for offsets in offsets {
            let coarse = run_3d(&c, offsets, &Options3d::default());
            let fine = run_3d(&c, offsets, &fine_throughout);
            assert!(
                coarse.steps[1] > 0,
                "{name} {offsets:?}: no coarse step taken"
            );
            let (a, b) = (&coarse.summary, &fine.summary);
            let decided = |s: &Summary| {
                [
                    s.delta_v_bullet_mps,
                    s.delta_v_target_mps,
                    s.max_deformation_m,
                    s.peak_force_n,
                    s.pulse_duration_s,
                    s.restitution,
                ]
            };
            assert_eq!(decided(a), decided(b), "{name} {offsets:?}");
            let peaks = |s: &Summary| {
                [
                    s.peak_pitch_bullet_deg,
                    s.peak_pitch_target_deg,
                    s.peak_yaw_bullet_deg,
                    s.peak_yaw_target_deg,
                ]
            };
            for (x, y) in peaks(a).into_iter().zip(peaks(b)) {
                let (x, y) = (x.unwrap(), y.unwrap());
                assert!(
                    (x - y).abs() <= (0.01 * y.abs()).max(1e-3),
                    "{name} {offsets:?}: peak angle {x}° with coarse steps, {y}° without"
                );
            }
        }
    }
}

#[test]
fn a_summary_only_run_gives_the_full_runs_numbers_without_its_trace() {
    let c = case("B3");
    let full = run_3d(&c, Offsets::default(), &Options3d::default());
    let summary_only = run_3d(
        &c,
        Offsets::default(),
        &Options3d {
            capture: Capture::SummaryOnly,
            ..Options3d::default()
        },
    );
    assert_eq!(full.to_json(), summary_only.to_json());
    assert!(summary_only.trace.is_none() && summary_only.replay.is_none());
    let (trace, replay) = (full.trace.unwrap(), full.replay.unwrap());
    assert_eq!(replay.times_s.len(), trace.len());
}

#[test]
fn a_malformed_standard_urdf_element_is_a_one_line_error_with_its_line() {
    let cases = [
        (
            tercel_text()
                .replacen("<robot ", "<vehicle ", 1)
                .replacen("</robot>", "</vehicle>", 1),
            "not <robot>",
        ),
        (
            tercel_text().replace("size=\"0.162 1.3 0.12\"", "size=\"0.162 1.3\""),
            "holds 2 numbers, not 3",
        ),
        (
            tercel_text().replacen("<mass value=\"20.0\"/>", "<mass value=\"heavy\"/>", 1),
            "`heavy` is not a number",
        ),
        (
            tercel_text().replacen("<child link=\"wheel_fl\"/>", "", 1),
            "missing element <child>",
        ),
        (tercel_text().replacen("</robot>", "", 1), "line "),
    ];
    for (text, needle) in cases {
        let e = urdf_error(&text);
        assert!(!e.contains('\n'), "{e}");
        assert!(
            e.contains("broken.urdf") && e.contains("line ") && e.contains(needle),
            "{e}"
        );
    }
}
