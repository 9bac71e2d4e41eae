//! Recordings: readers (CSV, NHTSA EV5, ISO-MME), SAE J211 filtering, the paper's quantities,
//! the consistency checks, derive-curve, Table 4 arithmetic and bad input.

use crate::common;

use fender_core::recording::{cfc_filter, j211_corridor_db, Cfc};
use fender_core::recording::{load, load_recording};
use fender_core::recording::{parse_recording_csv, recording_csv_text};
use fender_core::recording::{run_checks, Status};
use fender_core::recording::{ChannelMap, Combine, RecordingFormat, RecordingSpec};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::{names, Trace};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{nhtsa_dir, repo};

/// Runs a helper script under tests/python with `FENDER_PYTHON` (default `python3`). `None`
/// when its Python package is missing, which fails the test when CI is set.
fn run_python(script: &str, args: &[&str]) -> Option<String> {
    let python = std::env::var("FENDER_PYTHON").unwrap_or_else(|_| "python3".into());
    let output = Command::new(&python)
        .arg(repo().join("tests/python").join(script))
        .args(args)
        .output();
    let output = match output {
        Ok(o) => o,
        Err(e) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI: cannot run {python}: {e}"
            );
            println!("skipping: cannot run {python}: {e}");
            return None;
        }
    };
    if output.status.code() == Some(3) {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let why = stderr.lines().last().unwrap_or("").to_string();
        assert!(
            std::env::var_os("CI").is_none(),
            "CI: {script} needs its package: {why}"
        );
        println!("skipping: {why} (set FENDER_PYTHON to an interpreter that has it)");
        return None;
    }
    assert!(
        output.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    Some(String::from_utf8(output.stdout).unwrap())
}

fn map(
    numbers: &[u32],
    description: Option<&str>,
    combine: Option<Combine>,
    scale: f64,
) -> ChannelMap {
    ChannelMap {
        numbers: numbers.to_vec(),
        description: description.map(Into::into),
        combine,
        scale,
        unit: None,
    }
}

fn spec(format: RecordingFormat, file: PathBuf, channels: &[(&str, ChannelMap)]) -> RecordingSpec {
    RecordingSpec {
        file,
        format,
        filter_cfc: None,
        contact_time_s: 0.0,
        channels: channels
            .iter()
            .map(|(k, m)| (k.to_string(), m.clone()))
            .collect::<BTreeMap<_, _>>(),
        case_file: PathBuf::from("case.toml"),
    }
}

// ---------------------------------------------------------------- round trips

#[test]
fn csv_round_trip_loses_nothing() {
    let mut trace = Trace::new(-0.01, 2e-4);
    let f: Vec<f64> = (0..400)
        .map(|i| (i as f64 * 0.123).sin() * 38_700.0 + 1e-9 * i as f64)
        .collect();
    let a: Vec<f64> = f
        .iter()
        .map(|v| -v / 2453.0 + std::f64::consts::PI * 1e-7)
        .collect();
    trace.set_channel(names::LOADCELL_FORCE, "N", f);
    trace.set_channel(names::BULLET_ACCEL, "m/s^2", a);
    let text = recording_csv_text(&trace);
    let back = parse_recording_csv(Path::new("mem.csv"), &text).unwrap();
    assert_eq!(back.len(), trace.len());
    for name in [names::LOADCELL_FORCE, names::BULLET_ACCEL] {
        assert_eq!(
            back.values(name).unwrap(),
            trace.values(name).unwrap(),
            "{name}"
        );
    }
    for i in 0..trace.len() {
        assert!((back.time(i) - trace.time(i)).abs() < 1e-15);
    }
}

/// A small EV5 test written by hand in `dir`: a barrier with two load cells (curves 1, 2, NWT,
/// negative in compression) and a vehicle accelerometer (curve 3, G'S), sampled at 10 kHz from
/// −10 ms. Returns the header.
fn write_ev5(dir: &Path, samples: usize) -> PathBuf {
    let pulse = |i: usize| {
        let t = (i as f64 - 100.0) * 1e-4;
        if (0.0..0.05).contains(&t) {
            (std::f64::consts::PI * t / 0.05).sin()
        } else {
            0.0
        }
    };
    let channel = |vehicle, sensor_type, unit, description, peak: f64| common::Ev5TestChannel {
        vehicle,
        sensor_type,
        location: "LOC",
        axis: "XG",
        unit,
        description,
        values: (0..samples).map(|i| peak * pulse(i)).collect(),
    };
    common::write_ev5(
        dir,
        "t1",
        &[(1500.0, 36.0)],
        &[
            channel(0, "LC", "NWT", "BARRIER A-01 Fx", -60_000.0),
            channel(0, "LC", "NWT", "BARRIER A-02 Fx", -40_000.0),
            channel(
                1,
                "AC",
                "G'S",
                "SEAT CROSSMEMBER X",
                -100_000.0 / 1500.0 / 9.80665,
            ),
        ],
        -0.01,
        1e-4,
    )
}

fn ev5_spec(header: PathBuf) -> RecordingSpec {
    spec(
        RecordingFormat::Ev5,
        header,
        &[
            (
                names::CONTACT_FORCE,
                map(&[], Some("barrier *fx"), Some(Combine::Sum), -1.0),
            ),
            (names::BULLET_ACCEL, map(&[3], None, None, 1.0)),
        ],
    )
}

#[test]
fn ev5_reader_sums_converts_and_keeps_every_written_value() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 1000);
    let recording = load_recording(&Inputs::new(), &ev5_spec(header)).unwrap();
    let trace = &recording.trace;
    assert_eq!(trace.len(), 1000);
    assert!((trace.start_s + 0.01).abs() < 1e-12 && (trace.dt_s - 1e-4).abs() < 1e-15);
    let f = trace.values(names::CONTACT_FORCE).unwrap();
    let a = trace.values(names::BULLET_ACCEL).unwrap();
    // Every sample equals what was written, summed, negated and converted to SI.
    for i in 0..1000 {
        let t = (i as f64 - 100.0) * 1e-4;
        let pulse = if (0.0..0.05).contains(&t) {
            (std::f64::consts::PI * t / 0.05).sin()
        } else {
            0.0
        };
        let written = |v: f64| format!("{v:.6}").parse::<f64>().unwrap();
        let f_expect = -(written(-60_000.0 * pulse) + written(-40_000.0 * pulse));
        assert!(
            (f[i] - f_expect).abs() <= 1e-9 * f_expect.abs().max(1.0),
            "{i}: {} {f_expect}",
            f[i]
        );
        let a_expect = written(-100_000.0 * pulse / 1500.0 / 9.80665) * 9.80665;
        assert!((a[i] - a_expect).abs() <= 1e-12 * a_expect.abs().max(1.0));
    }
    assert_eq!(recording.facts.test_mass_kg, Some(1500.0));
    assert!((recording.facts.impact_speed_mps.unwrap() - 10.0).abs() < 1e-12);
    let force_sources = &recording
        .sources
        .iter()
        .find(|s| s.0 == names::CONTACT_FORCE)
        .unwrap()
        .1;
    assert_eq!(
        force_sources,
        &vec!["1: BARRIER A-01 Fx", "2: BARRIER A-02 Fx"]
    );
}

#[test]
fn pyisomme_written_mme_reads_back_identically() {
    let dir = tempfile::tempdir().unwrap();
    let Some(json) = run_python("pyisomme_write.py", &[dir.path().to_str().unwrap()]) else {
        return;
    };
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    let channels = report["channels"].as_array().unwrap();
    assert_eq!(channels.len(), 2);
    let spec = spec(
        RecordingFormat::Mme,
        dir.path().join("T1.mme"),
        &[
            (
                names::CONTACT_FORCE,
                map(&[], Some("10BARR0000LOFOXP"), None, 1.0),
            ),
            (
                names::BULLET_ACCEL,
                map(&[], Some("*crossmember x"), None, 1.0),
            ),
        ],
    );
    let trace = load(&Inputs::new(), &spec).unwrap();
    let force = &channels[0];
    assert_eq!(force["unit"], "N");
    assert_eq!(trace.start_s, force["start_s"].as_f64().unwrap());
    assert_eq!(trace.dt_s, force["dt_s"].as_f64().unwrap());
    let expect: Vec<f64> = force["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(
        trace.values(names::CONTACT_FORCE).unwrap(),
        expect.as_slice()
    );
    let accel = &channels[1];
    let expect_g: Vec<f64> = accel["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let got = trace.values(names::BULLET_ACCEL).unwrap();
    assert_eq!(got.len(), expect_g.len());
    for (g, e) in got.iter().zip(&expect_g) {
        assert_eq!(*g, e * 9.80665, "g converted to m/s^2 exactly once");
    }
}

// ---------------------------------------------------------------- J211 filter

/// Steady-state gain, dB, of `cfc_filter` at `f_hz`: a long sine filtered, then its amplitude
/// fitted by least squares over the middle half.
fn measured_gain_db(cfc: Cfc, f_hz: f64, dt: f64) -> f64 {
    let n = ((40.0 / f_hz / dt) as usize).max(20_000);
    let w = 2.0 * std::f64::consts::PI * f_hz * dt;
    let x: Vec<f64> = (0..n).map(|i| (w * i as f64).sin()).collect();
    let y = cfc_filter(&x, dt, cfc);
    let (mut ss, mut sc, mut s2, mut c2, mut sc_cross) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, yi) in y.iter().enumerate().take(3 * n / 4).skip(n / 4) {
        let (s, c) = ((w * i as f64).sin(), (w * i as f64).cos());
        ss += yi * s;
        sc += yi * c;
        s2 += s * s;
        c2 += c * c;
        sc_cross += s * c;
    }
    // Solve [s2 sc; sc c2] [A B]' = [ss sc]'.
    let det = s2 * c2 - sc_cross * sc_cross;
    let a = (ss * c2 - sc * sc_cross) / det;
    let b = (sc * s2 - ss * sc_cross) / det;
    20.0 * (a * a + b * b).sqrt().log10()
}

#[test]
fn frequency_response_lies_inside_the_j211_corridor() {
    for cfc in Cfc::ALL {
        let dt = 1.0 / (20.0 * cfc.class() * 5.0 / 3.0).max(10_000.0);
        let mut f = 0.05 * cfc.class();
        while f < 0.4 / dt && f < 10.0 * cfc.f_n_hz() {
            let gain = measured_gain_db(cfc, f, dt);
            let (lower, upper) = j211_corridor_db(cfc, f);
            assert!(
                gain >= lower && gain <= upper,
                "CFC {}: {gain:.2} dB at {f:.1} Hz outside [{lower:.2}, {upper:.2}]",
                cfc.class()
            );
            f *= 1.15;
        }
        // And the filter is zero-phase: a sine in the pass band comes out where it went in.
        let gain_at_fh = measured_gain_db(cfc, cfc.class(), dt);
        assert!(
            gain_at_fh > -1.0,
            "CFC {} at F_H: {gain_at_fh}",
            cfc.class()
        );
    }
}

#[test]
fn cfc_filter_agrees_with_crashmetrics() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("signal.csv");
    let output = dir.path().join("filtered.csv");
    let dt = 1e-4;
    // A crash-like pulse with noise, an offset and a non-zero end, so start-up matters.
    let mut state = 12345u64;
    let x: Vec<f64> = (0..3000)
        .map(|i| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 40.0;
            let t = i as f64 * dt - 0.02;
            let pulse = if (0.0..0.1).contains(&t) {
                -300.0 * (std::f64::consts::PI * t / 0.1).sin()
            } else {
                0.0
            };
            5.0 + pulse + noise + 30.0 * t
        })
        .collect();
    let mut text = String::from("time_s,value\n");
    for (i, v) in x.iter().enumerate() {
        text.push_str(&format!("{:e},{v:e}\n", i as f64 * dt));
    }
    std::fs::write(&input, text).unwrap();
    if run_python(
        "crashmetrics_cfc.py",
        &[input.to_str().unwrap(), output.to_str().unwrap()],
    )
    .is_none()
    {
        return;
    }
    let theirs = std::fs::read_to_string(&output).unwrap();
    let rows: Vec<Vec<f64>> = theirs
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), x.len());
    for (k, cfc) in Cfc::ALL.into_iter().enumerate() {
        let ours = cfc_filter(&x, dt, cfc);
        let worst = ours
            .iter()
            .zip(&rows)
            .map(|(a, r)| (a - r[k]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-9,
            "CFC {}: largest difference {worst}",
            cfc.class()
        );
    }
}

// ---------------------------------------------------------------- checks on a consistent test

/// The paper's A2 run through the 1-D model and written as a paper-style recording: load cells
/// (IF less the plate's inertia, so Eq. 1 must add it back), both accelerometers and χ.
fn model_recording_case(dir: &Path) -> Case {
    let a2 = Case::load(&Inputs::new(), &repo().join("models/cases/A2.toml")).unwrap();
    let law = a2.law_with(&Inputs::new(), None).unwrap();
    let options = fender_core::model::SimOptions {
        sample_dt_s: 2e-4,
        duration_s: None,
    };
    let sim = fender_core::model::simulate(
        &fender_core::model::Collision::from_case(&a2),
        &law,
        &options,
    )
    .unwrap();
    let t = &sim.trace;
    let plate = a2.instrumentation.as_ref().unwrap().plate_mass_kg;
    let force = t.values(names::CONTACT_FORCE).unwrap();
    let a_b = t.values(names::BULLET_ACCEL).unwrap();
    let mut rec = Trace::new(t.start_s, t.dt_s);
    rec.set_channel(
        names::LOADCELL_FORCE,
        "N",
        force.iter().zip(a_b).map(|(f, a)| f - plate * -a).collect(),
    );
    for name in [names::BULLET_ACCEL, names::TARGET_ACCEL, names::DEFORMATION] {
        rec.set_channel(name, "", t.values(name).unwrap().to_vec());
    }
    std::fs::write(dir.join("A2_model_rec.csv"), recording_csv_text(&rec)).unwrap();
    let text = std::fs::read_to_string(repo().join("models/cases/A2.toml"))
        .unwrap()
        .replace(
            "../systems/",
            &format!("{}/models/systems/", repo().display()),
        )
        + "\n[recording]\nfile = \"A2_model_rec.csv\"\n";
    let path = dir.join("A2_model.toml");
    std::fs::write(&path, text).unwrap();
    Case::load(&Inputs::new(), &path).unwrap()
}

#[test]
fn a_rigid_body_recording_passes_the_papers_three_checks_and_momentum() {
    let dir = tempfile::tempdir().unwrap();
    let case = model_recording_case(dir.path());
    let recording = load_recording(&Inputs::new(), case.recording.as_ref().unwrap()).unwrap();
    let checks = run_checks(&case.test_inputs(), &recording);
    let get = |name: &str| checks.iter().find(|c| c.name == name).unwrap();
    for name in [
        "max_deformation_at_common_velocity",
        "impact_forces_agree",
        "crush_energy_agrees",
        "momentum_balance",
    ] {
        assert_eq!(
            get(name).status,
            Status::Pass,
            "{name}: {}",
            get(name).message
        );
    }
    // The model conserves energy: E_afcm equals Eq. 6 closely; IF_LC (Eq. 1) restores IF.
    assert!(get("crush_energy_agrees").figures["difference_percent"].abs() < 1.0);
    assert!(get("impact_forces_agree").figures["if_b_rms_difference_fraction_of_peak"] < 1e-6);
    assert!(get("impact_forces_agree").figures["if_t_rms_difference_fraction_of_peak"] < 1e-6);
    // And the measured restitution is the case's 0.54.
    let q =
        fender_core::recording::PaperQuantities::from_trace(&recording.trace, &case.test_inputs());
    assert!((q.restitution(case.bullet.impact_speed_mps).unwrap() - 0.54).abs() < 0.01);
}

#[test]
fn a_biased_accelerometer_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let case = model_recording_case(dir.path());
    // Prepend 20 ms of steady approach with a 0.5 g offset on the target accelerometer.
    let mut trace = load(&Inputs::new(), case.recording.as_ref().unwrap()).unwrap();
    let pre = 100;
    let mut shifted = Trace::new(trace.start_s - pre as f64 * trace.dt_s, trace.dt_s);
    for c in &trace.channels {
        let offset = if c.name == names::TARGET_ACCEL {
            0.5 * 9.80665
        } else {
            0.0
        };
        let mut v = vec![0.0; pre];
        v.extend_from_slice(&c.values);
        shifted.set_channel(
            &c.name,
            &c.unit,
            v.into_iter().map(|x| x + offset).collect(),
        );
    }
    trace = shifted;
    std::fs::write(
        dir.path().join("A2_model_rec.csv"),
        recording_csv_text(&trace),
    )
    .unwrap();
    let recording = load_recording(&Inputs::new(), case.recording.as_ref().unwrap()).unwrap();
    let checks = run_checks(&case.test_inputs(), &recording);
    let offset = checks
        .iter()
        .find(|c| c.name == "pre_impact_offset")
        .unwrap();
    assert_eq!(offset.status, Status::Warn, "{}", offset.message);
    assert!((offset.figures["target_offset_mps2"] - 0.5 * 9.80665).abs() < 1e-9);
    // The offset is removed before integrating, so momentum still balances.
    let momentum = checks
        .iter()
        .find(|c| c.name == "momentum_balance")
        .unwrap();
    assert_eq!(momentum.status, Status::Pass, "{}", momentum.message);
}

// ---------------------------------------------------------------- NHTSA 10146

fn nhtsa_case() -> Option<Case> {
    nhtsa_dir()?;
    Some(
        Case::load(
            &Inputs::new(),
            &repo().join("models/cases/nhtsa-10146.toml"),
        )
        .unwrap(),
    )
}

#[test]
fn nhtsa_10146_reads_with_si_units_signs_and_header_facts() {
    let Some(case) = nhtsa_case() else { return };
    let recording = load_recording(&Inputs::new(), case.recording.as_ref().unwrap()).unwrap();
    let trace = &recording.trace;
    assert_eq!(trace.len(), 3500);
    assert!((trace.start_s + 0.05).abs() < 1e-9 && (trace.dt_s - 1e-4).abs() < 1e-12);
    assert_eq!(
        recording
            .sources
            .iter()
            .find(|s| s.0 == names::CONTACT_FORCE)
            .unwrap()
            .1
            .len(),
        174
    );
    let f = trace.values(names::CONTACT_FORCE).unwrap();
    let a = trace.values(names::BULLET_ACCEL).unwrap();
    let peak_f = f.iter().cloned().fold(f64::MIN, f64::max);
    let min_a = a.iter().cloned().fold(f64::MAX, f64::min);
    // Barrier force positive in compression, several hundred kN; crossmember decelerating, tens of g.
    assert!(
        (500e3..900e3).contains(&peak_f),
        "peak barrier force {peak_f}"
    );
    assert!(
        (-60.0 * 9.81..-20.0 * 9.81).contains(&min_a),
        "crossmember minimum {min_a}"
    );
    // Near 30 ms (the data README): barrier ≈ 590 kN, 1719 kg × crossmember ≈ 140 kN.
    let f30 = trace.sample(names::CONTACT_FORCE, 0.030).unwrap();
    let ma30 = -case.bullet.mass_kg * trace.sample(names::BULLET_ACCEL, 0.030).unwrap();
    assert!((520e3..660e3).contains(&f30), "{f30}");
    assert!((100e3..180e3).contains(&ma30), "{ma30}");
    // The case holds the header's test mass and speed.
    assert_eq!(recording.facts.test_mass_kg, Some(case.bullet.mass_kg));
    assert!(
        (recording.facts.impact_speed_mps.unwrap() - case.bullet.impact_speed_mps).abs() < 1e-9
    );
}

#[test]
fn nhtsa_10146_check_reports_momentum_within_5_percent_and_where_forces_disagree() {
    let Some(case) = nhtsa_case() else { return };
    let recording = load_recording(&Inputs::new(), case.recording.as_ref().unwrap()).unwrap();
    let checks = run_checks(&case.test_inputs(), &recording);
    let get = |name: &str| checks.iter().find(|c| c.name == name).unwrap();
    let momentum = get("momentum_balance");
    assert_eq!(momentum.status, Status::Pass, "{}", momentum.message);
    let rel = momentum.figures["bullet_difference_fraction"];
    assert!(rel.abs() < 0.05, "{rel}");
    let forces = get("impact_forces_agree");
    assert_eq!(forces.status, Status::Warn, "{}", forces.message);
    let from = forces.figures["if_b_disagreement_from_s"];
    let to = forces.figures["if_b_disagreement_to_s"];
    assert!(from < 0.03 && to > 0.04, "{from} {to}");
    assert!(forces.figures["if_b_reference_above_n"] > 300e3);
    assert!(forces.figures["if_b_rms_difference_fraction_of_peak"] > 0.1);
    assert_eq!(get("header_facts").status, Status::Pass);
    assert_eq!(get("sampling_and_filter").status, Status::Pass);
    assert_eq!(get("clipped_or_flat_channels").status, Status::Pass);
}

#[test]
fn nhtsa_10146_check_cli_writes_json_and_derive_curve_makes_a_usable_curve() {
    let Some(_) = nhtsa_case() else { return };
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("check.json");
    let case = repo().join("models/cases/nhtsa-10146.toml");
    let out = common::run_ok(
        common::fender()
            .arg("check")
            .arg(&case)
            .arg("--json")
            .arg(&json),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("[pass] momentum_balance") && stdout.contains("[WARN] impact_forces_agree"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let checks = v["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 8);
    assert!(checks
        .iter()
        .all(|c| c["name"].is_string() && c["status"].is_string() && c["figures"].is_object()));

    let curve = dir.path().join("curve.csv");
    common::run_ok(
        common::fender()
            .arg("derive-curve")
            .arg(&case)
            .arg("-o")
            .arg(&curve),
    );
    let m = fender_core::law::QsMeasurement::read_csv(&Inputs::new(), &curve).unwrap();
    let d_max = m.compression.last_deformation();
    assert!((0.5..0.9).contains(&d_max), "{d_max}");
    // The shipped curve is this one.
    let shipped =
        std::fs::read_to_string(repo().join("models/systems/nhtsa-10146_dynamic.csv")).unwrap();
    assert_eq!(shipped, std::fs::read_to_string(&curve).unwrap());
}

// ---------------------------------------------------------------- bad input

fn error_of(spec: &RecordingSpec) -> String {
    load_recording(&Inputs::new(), spec)
        .unwrap_err()
        .to_string()
}

#[test]
fn truncated_ev5_line_names_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    let text = std::fs::read_to_string(&header).unwrap();
    let cut = text.replace("|AM|P|SEAT CROSSMEMBER X", "");
    std::fs::write(&header, cut).unwrap();
    let e = error_of(&ev5_spec(header));
    assert!(
        e.contains("t1.EV5")
            && e.contains("line 12")
            && e.contains("field 18")
            && e.contains("truncated"),
        "{e}"
    );
}

#[test]
fn missing_channel_file_names_the_header_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    std::fs::remove_file(dir.path().join("t1.002")).unwrap();
    let e = error_of(&ev5_spec(header));
    assert!(
        e.contains("t1.EV5")
            && e.contains("line 11")
            && e.contains("field 2")
            && e.contains("t1.002 not found"),
        "{e}"
    );
}

#[test]
fn unknown_unit_names_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    let text = std::fs::read_to_string(&header)
        .unwrap()
        .replace("|G'S|", "|FURLONGS|");
    std::fs::write(&header, text).unwrap();
    let e = error_of(&ev5_spec(header));
    assert!(
        e.contains("t1.EV5")
            && e.contains("line 12")
            && e.contains("field 8")
            && e.contains("unknown unit `FURLONGS`"),
        "{e}"
    );
}

#[test]
fn nan_value_names_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    let file = dir.path().join("t1.003");
    let mut lines: Vec<String> = std::fs::read_to_string(&file)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    lines[149] = format!("{}\tNaN", lines[149].split('\t').next().unwrap());
    std::fs::write(&file, lines.join("\n")).unwrap();
    let e = error_of(&ev5_spec(header));
    assert!(
        e.contains("t1.003")
            && e.contains("line 150")
            && e.contains("field 2 (value)")
            && e.contains("NaN"),
        "{e}"
    );
    // The same in an MME data file and in the interchange CSV.
    let e = fender_core::recording::mme::parse_channel(
        Path::new("T1.001"),
        "Unit :N\nTime of first sample :0\nSampling interval :0.001\n1.0\nnan\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("T1.001") && e.contains("line 5") && e.contains("field `value`"),
        "{e}"
    );
    let e = parse_recording_csv(
        Path::new("r.csv"),
        "time_s,contact_force_n\n0,1\n0.001,NaN\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("r.csv") && e.contains("row 3") && e.contains("contact_force_n"),
        "{e}"
    );
}

#[test]
fn non_uniform_time_step_names_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    let file = dir.path().join("t1.001");
    let mut lines: Vec<String> = std::fs::read_to_string(&file)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let value = lines[200].split('\t').nth(1).unwrap().to_string();
    lines[200] = format!("0.010050\t{value}");
    std::fs::write(&file, lines.join("\n")).unwrap();
    let e = error_of(&ev5_spec(header));
    assert!(
        e.contains("t1.001")
            && e.contains("line 201")
            && e.contains("field 1 (time)")
            && e.contains("non-uniform time step"),
        "{e}"
    );
    let e = parse_recording_csv(
        Path::new("r.csv"),
        "time_s,contact_force_n\n0,1\n0.001,2\n0.0025,3\n0.003,4\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("r.csv")
            && e.contains("row 4")
            && e.contains("time_s")
            && e.contains("non-uniform"),
        "{e}"
    );
}

#[test]
fn case_channel_mapping_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let header = write_ev5(dir.path(), 300);
    let mut s = ev5_spec(header);
    s.channels.get_mut(names::CONTACT_FORCE).unwrap().combine = None;
    let e = error_of(&s);
    assert!(
        e.contains("recording.channels.contact_force_n.combine"),
        "{e}"
    );
    let case_text = "[bullet]\nmass_kg = 1\nimpact_speed_mps = 1\n[target]\nrigid_barrier = true\n[bumper_system]\ncurve = \"c.csv\"\n[recording]\nfile = \"t1.EV5\"\nformat = \"ev5\"\n[recording.channels.contact_force]\nnumbers = [1]\n";
    let e = Case::parse(Path::new("case.toml"), case_text)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("recording.channels.contact_force") && e.contains("not an interchange"),
        "{e}"
    );
}

/// A signed deformation sensor keeps reading after separation: the distance between the
/// vehicles grows past −1 m in a long record, and that is read; a crush of more than 2 m is a
/// unit error and is refused naming the row and the column.
#[test]
fn a_signed_deformation_far_below_zero_after_separation_is_read_but_a_huge_crush_is_not() {
    let csv = |last_m: f64| {
        let mut text = String::from("time_s,contact_force_n,deformation_m\n");
        for i in 0..200 {
            let t = f64::from(i) * 0.01;
            let (force, chi) = if i < 10 {
                (1e4 * f64::from(i), 0.005 * f64::from(i))
            } else {
                (0.0, 0.05 + (last_m - 0.05) * f64::from(i - 10) / 189.0)
            };
            text.push_str(&format!("{t:e},{force:e},{chi:e}\n"));
        }
        text
    };
    let path = std::path::Path::new("signed.csv");
    let apart = fender_core::recording::parse_recording_csv(path, &csv(-3.0)).unwrap();
    let chi = apart.values(fender_core::names::DEFORMATION).unwrap();
    assert!((chi.last().unwrap() + 3.0).abs() < 1e-9);
    let e = fender_core::recording::parse_recording_csv(path, &csv(12.0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("deformation_m") && e.contains("[-1000, 10] m"),
        "{e}"
    );
}

/// The accelerometer-only vehicle-to-vehicle EV5 test with a concealed mass error, written into
/// `dir`: its case, its recording as read, and its diagnosis (which names the mass error).
fn v2v_mass_error(dir: &Path) -> (Case, Trace, fender_diagnose::Diagnosis) {
    let case = common::v2v_case(dir, "mass_error", 11, common::Sideways::Nothing);
    let trace = load_recording(&Inputs::new(), case.recording.as_ref().unwrap())
        .unwrap()
        .trace;
    let d = fender_diagnose::diagnose_case(&Inputs::new(), &case).unwrap();
    assert_eq!(d.effect, "mass_error", "{}", d.explanation);
    (case, trace, d)
}

/// Sets field `field` of the target accelerometer's (channel 2's) INSTRUMENTATION line in the
/// EV5 header of [`v2v_mass_error`]'s test in `dir`: 15 is its first valid sample, 16 its last.
fn declare_target_valid_sample(dir: &Path, field: usize, sample: i64) {
    let header = dir.join("v2v.EV5");
    let text: Vec<String> = std::fs::read_to_string(&header)
        .unwrap()
        .lines()
        .map(|line| {
            let mut fields: Vec<String> = line.split('|').map(String::from).collect();
            if fields.len() >= 20 && fields[0] == "2" && fields[1] == "2" {
                fields[field - 1] = sample.to_string();
            }
            fields.join("|")
        })
        .collect();
    std::fs::write(&header, text.join("\n") + "\n").unwrap();
}

/// A vehicle-to-vehicle test whose two vehicles were recorded by separate data recorders: the
/// target's at half the bullet's rate and with a shorter pre-trigger record. The recording is put
/// on the finest rate over the span both cover, with a warning, and diagnosed as the test
/// recorded on one base.
#[test]
fn channels_from_two_recorders_share_one_time_base() {
    let dir = tempfile::tempdir().unwrap();
    let (case, one_base, reference) = v2v_mass_error(dir.path());
    let spec = case.recording.as_ref().unwrap();
    // Channel 2 (the target's x accelerometer): every other sample, from 10 ms later.
    let target_file = dir.path().join("v2v.002");
    let rows: Vec<String> = std::fs::read_to_string(&target_file)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let skip = (0.01 / one_base.dt_s).round() as usize;
    let coarse: Vec<String> = rows.iter().skip(skip + 1).step_by(2).cloned().collect();
    std::fs::write(&target_file, coarse.join("\n") + "\n").unwrap();
    let two_bases = load_recording(&Inputs::new(), spec).unwrap().trace;
    assert_eq!(two_bases.dt_s, one_base.dt_s);
    let offset = two_bases.start_s - one_base.start_s;
    assert!(
        (offset - (skip + 1) as f64 * one_base.dt_s).abs() < 1e-9,
        "{offset}"
    );
    // The bullet's samples are only trimmed; the target's are interpolated between its own.
    let shift = (offset / one_base.dt_s).round() as usize;
    let bullet = |t: &Trace| t.values(names::BULLET_ACCEL).unwrap().to_vec();
    let target = |t: &Trace| t.values(names::TARGET_ACCEL).unwrap().to_vec();
    let peak = target(&one_base).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Away from the record's ends, where the filter's padding differs.
    let inner = 200..two_bases.len() - 200;
    for i in inner {
        assert!((bullet(&two_bases)[i] - bullet(&one_base)[i + shift]).abs() < 1e-3 * peak);
        assert!((target(&two_bases)[i] - target(&one_base)[i + shift]).abs() < 0.01 * peak);
    }
    let d = fender_diagnose::diagnose_case(&Inputs::new(), &case).unwrap();
    assert_eq!(d.effect, reference.effect, "{}", d.explanation);
    assert_eq!(d.effect, "mass_error");
    // The command says what it did, in one line per channel changed.
    let out = common::run_ok(common::fender().arg("check").arg(&spec.case_file));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let notes: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("common time base"))
        .collect();
    assert_eq!(notes.len(), 2, "{stderr}");
    assert!(notes
        .iter()
        .any(|l| l.contains("2: TARGET") && l.contains("interpolated")));
    assert!(notes
        .iter()
        .any(|l| l.contains("1: BULLET") && l.contains("trimmed")));
}

/// A target accelerometer that fails after the crash (its header declares it valid only until
/// then, EV5 field 16, and it writes a drifting offset afterwards): the diagnosis compares it
/// only where it is declared valid and names the concealed effect as with the sound sensor.
#[test]
fn a_sensor_declared_valid_for_part_of_the_record_is_compared_only_there() {
    let dir = tempfile::tempdir().unwrap();
    let (case, sound, reference) = v2v_mass_error(dir.path());
    let spec = case.recording.as_ref().unwrap();
    // The sensor fails at 60 % of the record, after the crash.
    let fail_s = sound.start_s + 0.6 * (sound.len() - 1) as f64 * sound.dt_s;
    let target = sound.values(names::TARGET_ACCEL).unwrap();
    let peak = target.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let failed_from = (0..sound.len()).find(|&i| sound.time(i) > fail_s).unwrap();
    assert!(target[failed_from..].iter().all(|a| a.abs() < 0.05 * peak));
    let data = dir.path().join("v2v.002");
    let rows: Vec<String> = std::fs::read_to_string(&data)
        .unwrap()
        .lines()
        .enumerate()
        .map(|(k, row)| {
            if k < failed_from {
                return row.to_string();
            }
            let t: f64 = row.split('\t').next().unwrap().parse().unwrap();
            // 3 g and climbing: what a debonded or overloaded sensor writes.
            format!("{t:.6}\t{:.6}", 3.0 + 40.0 * (t - fail_s))
        })
        .collect();
    std::fs::write(&data, rows.join("\n") + "\n").unwrap();
    let last_valid = (sound.time(failed_from - 1) / sound.dt_s).round() as i64;
    declare_target_valid_sample(dir.path(), 16, last_valid);
    let recording = load_recording(&Inputs::new(), spec).unwrap();
    assert_eq!(recording.validity.len(), 1, "{:?}", recording.validity);
    let v = &recording.validity[0];
    assert_eq!(v.channel, names::TARGET_ACCEL);
    assert!(
        (v.valid_s[1] - sound.time(failed_from - 1)).abs() < 1e-9,
        "{v:?}"
    );
    // The failed samples hold the last valid one.
    let held = recording.trace.values(names::TARGET_ACCEL).unwrap();
    assert!(held[failed_from + 50..]
        .iter()
        .all(|a| a.abs() < 0.05 * peak));
    let d = fender_diagnose::diagnose_case(&Inputs::new(), &case).unwrap();
    assert_eq!(d.effect, "mass_error", "{}", d.explanation);
    assert_eq!(d.vehicle, reference.vehicle);
}

/// A target accelerometer declared valid only from first contact (EV5 field 15): its held
/// pre-impact record is no noise sample, so its noise floor comes from the quiet tail, and the
/// concealed effect is named as with the sound sensor.
#[test]
fn a_sensor_declared_valid_only_from_contact_takes_its_noise_from_the_tail() {
    let dir = tempfile::tempdir().unwrap();
    let (case, sound, reference) = v2v_mass_error(dir.path());
    let spec = case.recording.as_ref().unwrap();
    declare_target_valid_sample(dir.path(), 15, 0);
    let recording = load_recording(&Inputs::new(), spec).unwrap();
    assert_eq!(recording.validity.len(), 1, "{:?}", recording.validity);
    assert!(recording.validity[0].valid_s[0].abs() < 0.5 * sound.dt_s);
    let d = fender_diagnose::diagnose_case(&Inputs::new(), &case).unwrap();
    // The target accelerometer's noise floor, as the JSON reports it.
    let target_noise = |d: &fender_diagnose::Diagnosis| {
        let v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
        v["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["channel"] == "target_accel")
            .unwrap()["noise"]
            .as_f64()
            .unwrap()
    };
    let (noise, sound_noise) = (target_noise(&d), target_noise(&reference));
    // The tail of a vehicle at rest scatters like its pre-impact record, within a factor 3.
    assert!(
        noise > sound_noise / 3.0 && noise < 3.0 * sound_noise,
        "{noise} against {sound_noise}"
    );
    assert_eq!(d.effect, "mass_error", "{}", d.explanation);
}

/// A recording sampled at 3 kHz with its time column printed to 1 µs steps by 333 and 334 µs: it
/// is uniformly sampled and loads at 3 kHz; the same column with a sample dropped does not.
#[test]
fn a_time_column_printed_to_a_microsecond_is_uniform() {
    let rows: Vec<String> = (0..600)
        .map(|i| format!("{:.6},{}", -0.05 + i as f64 / 3000.0, i % 7))
        .collect();
    let text = |rows: &[String]| format!("time_s,contact_force_n\n{}\n", rows.join("\n"));
    let trace = parse_recording_csv(Path::new("r.csv"), &text(&rows)).unwrap();
    assert!((trace.dt_s * 3000.0 - 1.0).abs() < 1e-5, "{}", trace.dt_s);
    let mut dropped = rows.clone();
    dropped.remove(300);
    let e = parse_recording_csv(Path::new("r.csv"), &text(&dropped))
        .unwrap_err()
        .to_string();
    assert!(e.contains("row 302") && e.contains("non-uniform"), "{e}");
}
