//! Real and recorded crash tests end to end: NHTSA 4429 (head-on, accelerometers only) and
//! 10146 through `check`, `derive-curve` and `diagnose`; several cases in one `diagnose`; a
//! derived curve read back by every command that reads curves; the circularity note; and
//! recordings that do not hold the crash, refused with the reason.

use crate::common::{fender, nhtsa_4429_dir, nhtsa_dir, repo, run_ok};
use fender_core::recording::{parse_recording_csv, recording_csv_text, CurveProvenance};
use fender_synthetic::{random_scenario, write_case};
use std::path::{Path, PathBuf};
use std::process::Output;

/// The interchange version 3 summary columns.
const SUMMARY_HEADER: &str =
    "case,effect,vehicle,rms_before,rms_after,held_out_rms_before,held_out_rms_after,error";

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The data rows (comment lines left out) of a curve CSV.
fn curve_rows(text: &str) -> Vec<&str> {
    text.lines().filter(|l| !l.starts_with('#')).collect()
}

/// Writes a copy of `case` (a TOML file) into `dir` as `stem.toml`, its curve replaced by
/// `curve` and every relative path made absolute against the case's folder.
fn case_with_curve(case: &Path, curve: &Path, dir: &Path, stem: &str) -> PathBuf {
    let folder = case.parent().unwrap();
    let text = std::fs::read_to_string(case).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        if key == "curve" {
            out.push_str(&format!("curve = {:?}\n", curve.display().to_string()));
        } else if key == "file" {
            let value = line.split('"').nth(1).unwrap();
            out.push_str(&format!(
                "file = {:?}\n",
                folder.join(value).display().to_string()
            ));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    let path = dir.join(format!("{stem}.toml"));
    std::fs::write(&path, out).unwrap();
    path
}

/// Derives the curve of `case` into `dir`, checks it against the shipped curve `shipped` (the
/// same rows and provenance), and reads it back with `check`, `simulate`, `reconstruct` and
/// `diagnose` through a copy of the case that uses it. Returns the derived curve's path.
fn derive_and_read_back(case: &Path, shipped: &str, dir: &Path) -> PathBuf {
    let stem = case.file_stem().unwrap().to_string_lossy().into_owned();
    let curve = dir.join(format!("{stem}-derived.csv"));
    let out = run_ok(fender().arg("derive-curve").arg(case).arg("-o").arg(&curve));
    let said = stdout(&out);
    assert!(
        said.contains("loading branch ended at the maximum of χ")
            && said.contains("unloading branch ended at separation"),
        "{said}"
    );
    let text = std::fs::read_to_string(&curve).unwrap();
    let shipped_text = std::fs::read_to_string(repo().join(shipped)).unwrap();
    assert_eq!(curve_rows(&text), curve_rows(&shipped_text), "{shipped}");
    let provenance = CurveProvenance::from_curve_text(&text).expect("a provenance line");
    assert_eq!(
        Some(provenance),
        CurveProvenance::from_curve_text(&shipped_text)
    );
    let copy = case_with_curve(case, &curve, dir, &format!("{stem}-derived"));
    for args in [
        vec!["check"],
        vec!["simulate"],
        vec!["reconstruct", "--max-deformation", "0.3"],
        vec!["diagnose"],
    ] {
        let out = fender().args(&args).arg(&copy).output().unwrap();
        assert!(
            out.status.success(),
            "{args:?} refused the derived curve of {stem}: {}",
            stderr(&out)
        );
    }
    curve
}

#[test]
fn nhtsa_4429_runs_check_derive_curve_and_diagnose() {
    if nhtsa_4429_dir().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let case = repo().join("models/cases/nhtsa-4429.toml");
    let json = dir.path().join("check.json");
    let out = run_ok(fender().arg("check").arg(&case).arg("--json").arg(&json));
    let said = stdout(&out);
    // Both vehicles' accelerometers: momentum is exchanged between them within 5 %.
    assert!(said.contains("[pass] momentum_balance"), "{said}");
    derive_and_read_back(&case, "models/systems/nhtsa-4429_dynamic.csv", dir.path());
    let json = dir.path().join("diagnose.json");
    run_ok(fender().arg("diagnose").arg(&case).arg("--json").arg(&json));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(v["effect"].is_string(), "{v}");
    assert!(v["fit"]["held_out"]["rms_after"]
        .as_f64()
        .unwrap()
        .is_finite());
    // The shipped curve was derived from this recording: the diagnosis says so.
    let c = &v["circularity"];
    assert_eq!(
        c["curve_channels"],
        serde_json::json!(["target_accel_mps2", "bullet_accel_mps2"])
    );
    assert!(c["note"]
        .as_str()
        .unwrap()
        .contains("partly by construction"));
}

#[test]
fn nhtsa_10146_curves_derive_and_read_back_in_every_command() {
    if nhtsa_dir().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for stem in ["nhtsa-10146", "nhtsa-10146-accel"] {
        derive_and_read_back(
            &repo().join(format!("models/cases/{stem}.toml")),
            &format!("models/systems/{stem}_dynamic.csv"),
            dir.path(),
        );
    }
}

#[test]
fn every_real_test_diagnoses_in_one_multi_case_call() {
    if nhtsa_dir().is_none() || nhtsa_4429_dir().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<PathBuf> = ["nhtsa-10146", "nhtsa-10146-accel", "nhtsa-4429"]
        .iter()
        .map(|s| repo().join(format!("models/cases/{s}.toml")))
        .collect();
    let summary = dir.path().join("summary.csv");
    let out = run_ok(
        fender()
            .arg("diagnose")
            .args(&cases)
            .arg("--summary")
            .arg(&summary)
            .arg("--json")
            .arg(dir.path()),
    );
    let table = stdout(&out);
    assert!(
        table.contains("Diagnosis of 3 cases (3 diagnosed, 0 failed)"),
        "{table}"
    );
    let csv = std::fs::read_to_string(&summary).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(SUMMARY_HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    for (row, case) in rows.iter().zip(&cases) {
        assert_eq!(row[0], case.display().to_string());
        assert_ne!(row[1], "error", "{csv}");
        let held_out: f64 = row[6].parse().unwrap();
        assert!(held_out.is_finite() && held_out > 0.0, "{csv}");
        assert_eq!(row[7], "");
        // Each case's JSON in the folder is the one-case command's JSON.
        let stem = case.file_stem().unwrap().to_string_lossy();
        let single = dir.path().join(format!("{stem}-single.json"));
        run_ok(
            fender()
                .arg("diagnose")
                .arg(case)
                .arg("--json")
                .arg(&single),
        );
        assert_eq!(
            std::fs::read(dir.path().join(format!("{stem}.json"))).unwrap(),
            std::fs::read(&single).unwrap(),
            "{stem}"
        );
        // The printed table shows the verdict with its held-out figure.
        let line = table
            .lines()
            .find(|l| l.contains(&*case.display().to_string()))
            .unwrap();
        assert!(
            line.contains(row[1]) && line.contains(&format!("{held_out:.4}")),
            "{line}"
        );
    }
}

/// A synthetic vehicle-to-vehicle test with a force channel, written as a case in `dir`.
fn synthetic_case(dir: &Path, seed: u64) -> PathBuf {
    let mut s = random_scenario(seed, "none");
    s.has_force = true;
    s.has_deformation = true;
    s.pre_impact_s = 0.03;
    write_case(&s, seed, dir).unwrap().case
}

/// The recording CSV a synthetic case points at.
fn recording_of(case: &Path) -> PathBuf {
    let text = std::fs::read_to_string(case).unwrap();
    let file = text
        .lines()
        .find(|l| l.starts_with("file = "))
        .and_then(|l| l.split('"').nth(1))
        .unwrap();
    case.parent().unwrap().join(file)
}

#[test]
fn several_cases_fail_as_rows_and_the_exit_status_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let good = synthetic_case(dir.path(), 11);
    let summary = dir.path().join("summary.csv");
    let no_recording = repo().join("models/cases/A1.toml");
    let out = fender()
        .arg("diagnose")
        .arg(&good)
        .arg(&no_recording)
        .arg("--summary")
        .arg(&summary)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("1 case(s) failed"),
        "{}",
        stderr(&out)
    );
    let csv = std::fs::read_to_string(&summary).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(!rows[1].contains(",error,"), "{csv}");
    assert!(
        rows[2].contains(",error,,,,,,") && rows[2].contains("has no recording"),
        "{csv}"
    );
    // A folder of cases is every case file in it; a case file of a folder writes its JSON as
    // <stem>.json into the --json folder.
    let folder = dir.path().join("cases");
    std::fs::create_dir(&folder).unwrap();
    let a = synthetic_case(&folder, 12);
    let b = synthetic_case(&folder, 13);
    let json = dir.path().join("json");
    std::fs::create_dir(&json).unwrap();
    let out = run_ok(
        fender()
            .arg("diagnose")
            .arg(&folder)
            .arg("--json")
            .arg(&json),
    );
    assert!(
        stdout(&out).contains("Diagnosis of 2 cases (2 diagnosed, 0 failed)"),
        "{}",
        stdout(&out)
    );
    for case in [a, b] {
        let stem = case.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(json.join(format!("{stem}.json")).exists(), "{stem}");
    }
    // --json must name an existing folder with several cases: one line, nothing written.
    let out = fender()
        .arg("diagnose")
        .arg(&folder)
        .arg("--json")
        .arg(dir.path().join("no-such-folder"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("names a folder"), "{}", stderr(&out));
}

#[test]
fn a_curve_derived_from_the_compared_recording_is_named_circular() {
    let dir = tempfile::tempdir().unwrap();
    let case = synthetic_case(dir.path(), 21);
    let curve = dir.path().join("derived.csv");
    run_ok(
        fender()
            .arg("derive-curve")
            .arg(&case)
            .arg("-o")
            .arg(&curve),
    );
    let circular = case_with_curve(&case, &curve, dir.path(), "circular");
    let json = dir.path().join("circular.json");
    let out = run_ok(
        fender()
            .arg("diagnose")
            .arg(&circular)
            .arg("--json")
            .arg(&json),
    );
    assert!(stdout(&out).contains("Circularity: "), "{}", stdout(&out));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let provenance =
        CurveProvenance::from_curve_text(&std::fs::read_to_string(&curve).unwrap()).unwrap();
    assert_eq!(v["circularity"]["recording_sha256"], provenance.sha256);
    assert!(!v["circularity"]["informative"]
        .as_array()
        .unwrap()
        .is_empty());

    // The same curve against another recording (one sample changed) is not circular.
    let recording = recording_of(&circular);
    let mut trace =
        parse_recording_csv(&recording, &std::fs::read_to_string(&recording).unwrap()).unwrap();
    trace.channels[0].values[0] += 1e-6;
    let other = dir.path().join("other_rec.csv");
    std::fs::write(&other, recording_csv_text(&trace)).unwrap();
    let text = std::fs::read_to_string(&circular).unwrap();
    let not_circular = dir.path().join("not_circular.toml");
    std::fs::write(
        &not_circular,
        text.lines()
            .map(|l| {
                if l.starts_with("file = ") {
                    format!("file = {:?}", other.display().to_string())
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n"),
    )
    .unwrap();
    let json = dir.path().join("not_circular.json");
    run_ok(
        fender()
            .arg("diagnose")
            .arg(&not_circular)
            .arg("--json")
            .arg(&json),
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(v.get("circularity").is_none(), "{}", v["circularity"]);
}

/// Runs `check`, `derive-curve` and `diagnose` on `case` and asserts that each refuses it with
/// one line holding `reason`, exit status 2, and writes nothing.
fn refused_by_every_command(case: &Path, reason: &str) {
    let out_dir = tempfile::tempdir().unwrap();
    let written = out_dir.path().join("out");
    for args in [
        vec!["check", "--json"],
        vec!["derive-curve", "-o"],
        vec!["diagnose", "--json"],
    ] {
        let out = fender()
            .arg(args[0])
            .arg(case)
            .arg(args[1])
            .arg(&written)
            .output()
            .unwrap();
        let err = stderr(&out);
        let last = err.lines().last().unwrap_or("");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            last.starts_with("fender: error: ") && last.contains(reason),
            "{args:?}: {err}"
        );
        assert!(!written.exists(), "{args:?} wrote an output");
    }
}

#[test]
fn a_recording_that_does_not_hold_the_crash_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let case = synthetic_case(dir.path(), 31);
    let text = std::fs::read_to_string(&case).unwrap();
    let recording = recording_of(&case);
    let trace =
        parse_recording_csv(&recording, &std::fs::read_to_string(&recording).unwrap()).unwrap();

    // First contact stated 50 s after the record ends.
    let late = dir.path().join("late.toml");
    std::fs::write(
        &late,
        text.replace("[recording]\n", "[recording]\ncontact_time_s = 50.0\n"),
    )
    .unwrap();
    refused_by_every_command(&late, "lies outside the record");

    // The record cut in the middle of the pulse: it ends before separation.
    let mut cut = trace.clone();
    let keep = cut.index_at(0.02);
    for c in &mut cut.channels {
        c.values.truncate(keep);
    }
    let cut_file = dir.path().join("cut_rec.csv");
    std::fs::write(&cut_file, recording_csv_text(&cut)).unwrap();
    let cut_case = dir.path().join("cut.toml");
    let rec_name = recording
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    std::fs::write(&cut_case, text.replace(&rec_name, "cut_rec.csv")).unwrap();
    refused_by_every_command(&cut_case, "before separation");

    // Channels that hold no pulse (a hundredth of the crash's): the stated masses and speed
    // need a pulse there.
    let mut quiet = trace.clone();
    for c in &mut quiet.channels {
        for v in &mut c.values {
            *v *= 0.01;
        }
    }
    let quiet_file = dir.path().join("quiet_rec.csv");
    std::fs::write(&quiet_file, recording_csv_text(&quiet)).unwrap();
    let quiet_case = dir.path().join("quiet.toml");
    std::fs::write(&quiet_case, text.replace(&rec_name, "quiet_rec.csv")).unwrap();
    refused_by_every_command(&quiet_case, "show no crash pulse");
}

#[test]
fn vehicles_that_reach_no_common_velocity_give_a_loading_branch_only() {
    // A bullet of 1000 kg at 10 m/s and a target of 1000 kg at rest exchange a half-sine pulse
    // of 3000 N·s over 50 ms: the bullet goes on at 7 m/s, the target leaves at 3 m/s, and the
    // bullet still closes at 4 m/s when the force has ended (they slide past each other): no
    // common velocity is reached.
    let dir = tempfile::tempdir().unwrap();
    let (m, v, dt, tau, impulse) = (1000.0, 10.0, 1e-4, 0.05, 3000.0);
    let peak = impulse * std::f64::consts::PI / (2.0 * tau);
    let mut trace = fender_core::Trace::new(-0.02, dt);
    let force: Vec<f64> = (0..1500)
        .map(|i| {
            let t = -0.02 + i as f64 * dt;
            if (0.0..=tau).contains(&t) {
                peak * (std::f64::consts::PI * t / tau).sin()
            } else {
                0.0
            }
        })
        .collect();
    trace.set_channel(
        fender_core::names::BULLET_ACCEL,
        "m/s^2",
        force.iter().map(|f| -f / m).collect(),
    );
    trace.set_channel(
        fender_core::names::TARGET_ACCEL,
        "m/s^2",
        force.iter().map(|f| f / m).collect(),
    );
    std::fs::write(dir.path().join("slide_rec.csv"), recording_csv_text(&trace)).unwrap();
    std::fs::write(
        dir.path().join("qs.csv"),
        "deformation_m,force_n\n0,0\n0.1,50000\n0.2,80000\n",
    )
    .unwrap();
    let case = dir.path().join("slide.toml");
    std::fs::write(
        &case,
        format!(
            "name = \"slide\"\n[bullet]\nmass_kg = {m}\nimpact_speed_mps = {v}\n[target]\nmass_kg = {m}\n[bumper_system]\ncurve = \"qs.csv\"\nrestitution = 0.2\n[recording]\nfile = \"slide_rec.csv\"\n"
        ),
    )
    .unwrap();
    let curve = dir.path().join("slide_curve.csv");
    let out = run_ok(
        fender()
            .arg("derive-curve")
            .arg(&case)
            .arg("-o")
            .arg(&curve),
    );
    assert!(
        stderr(&out).contains("reach no common velocity")
            && stdout(&out).contains("no unloading branch"),
        "{}\n{}",
        stderr(&out),
        stdout(&out)
    );
    // The curve is readable: a case with it simulates a crash its loading branch can stop
    // (at the recorded 10 m/s it cannot: the vehicles did not stop closing in the test).
    let m = fender_core::law::QsMeasurement::read_csv(&fender_core::Inputs::new(), &curve).unwrap();
    assert!(m.rebound.is_none());
    let copy = case_with_curve(&case, &curve, dir.path(), "slide-derived");
    let text = std::fs::read_to_string(&copy).unwrap();
    std::fs::write(
        &copy,
        text.replace("impact_speed_mps = 10", "impact_speed_mps = 2"),
    )
    .unwrap();
    run_ok(fender().arg("simulate").arg(&copy));
}
