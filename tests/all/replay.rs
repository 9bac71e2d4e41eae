//! Acceptance tests of visual replay: .rrd files are read back with rerun's own
//! decoder and checked against the run they came from; PNG reports are checked as files.

use crate::common;

use fender_core::law::BumperLaw;
use fender_core::model::replay_1d;
use fender_core::model::{simulate, Collision, SimOptions, Simulation};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Replay;
use fender_core::{names, Trace};
use fender_viz::{encode_runs, ARROW_M_PER_N};
use fender_viz::{read_rrd, read_rrd_layout, RecordingContents};
use fender_viz::{render_diagnosis_report, render_simulation_report, REPORT_SIZE_PX};
use fender_viz::{DiagnosisNote, MismatchWindow, RunView};
use std::path::{Path, PathBuf};
use std::process::Command;

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/cases/{name}.toml"))
}

/// A case's law, collision, simulation and replay.
struct Run {
    name: String,
    law: BumperLaw,
    sim: Simulation,
    replay: Replay,
}

fn run_case(name: &str) -> Run {
    let case = Case::load(&Inputs::new(), &case_path(name)).unwrap();
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let collision = Collision::from_case(&case);
    let sim = simulate(&collision, &law, &SimOptions::default()).unwrap();
    let replay = replay_1d(&sim, &collision);
    Run {
        name: case.name,
        law,
        sim,
        replay,
    }
}

impl Run {
    fn view(&self) -> RunView<'_> {
        RunView::new(&self.name, &self.sim.trace)
            .with_replay(&self.replay)
            .with_law(&self.law)
    }
}

/// Encodes `runs` and writes the bytes to `path` (the binary stages them through its output
/// mechanism instead).
fn write_rrd_runs(path: &Path, runs: &[RunView]) {
    std::fs::write(path, encode_runs(runs).unwrap()).unwrap();
}

fn write_rrd(path: &Path, run: &RunView) {
    write_rrd_runs(path, std::slice::from_ref(run));
}

fn write_and_read(view: &RunView, dir: &Path) -> RecordingContents {
    let path = dir.join("run.rrd");
    write_rrd(&path, view);
    let mut recordings = read_rrd(&path).unwrap();
    assert_eq!(recordings.len(), 1);
    recordings.remove(0)
}

/// Largest relative error between the sampled peak of a 1-D trace and the exact peak: the
/// trace samples every 0.2 ms and the exact peak (at common velocity, where the deformation
/// rate is zero) falls between samples, so the sampled maximum is below it by O(dt²).
const SAMPLED_PEAK_TOLERANCE: f64 = 1e-5;

#[test]
fn rrd_holds_the_documented_entity_tree() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let contents = write_and_read(&run.view(), dir.path());
    assert_eq!(contents.recording_id, "A2");
    let paths = contents.entity_paths();
    for expected in [
        "world",
        "world/ground",
        "world/bullet",
        "world/bullet/body",
        "world/bullet/bumper",
        "world/target",
        "world/target/body",
        "world/target/bumper",
        "world/contact/point",
        "world/contact/force",
        "world/contact/deformation",
        "plots/velocity/bullet",
        "plots/velocity/target",
        "plots/acceleration/bullet",
        "plots/acceleration/target",
        "plots/force/impact",
        "plots/deformation/bumper",
        "fd/qs_compression",
        "fd/path",
        "fd/state",
    ] {
        assert!(
            paths.contains(expected),
            "{expected} missing from {paths:?}"
        );
    }
    let timelines: Vec<String> = contents.timeline_names().into_iter().collect();
    assert_eq!(timelines, ["sim_time"], "no wall-clock or tick timelines");
    assert!(
        !paths.iter().any(|p| p.starts_with("recording")),
        "no recording was given, so nothing may be logged under recording/"
    );
}

#[test]
fn the_layout_overlays_recordings_on_the_model_panels() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let path = dir.path().join("run.rrd");
    write_rrd(&path, &run.view());
    let layout = read_rrd_layout(&path)
        .unwrap()
        .expect("a layout is written");
    let paths = layout.entity_paths();
    assert!(paths.contains("viewport"));
    let views = paths
        .iter()
        .filter(|p| p.starts_with("view/") && !p.ends_with("ViewContents"))
        .count();
    assert_eq!(views, 6, "replay, F-D plane and four quantities: {paths:?}");
    let queries: Vec<String> = layout
        .chunks
        .iter()
        .filter(|c| c.entity_path().to_string().ends_with("ViewContents"))
        .flat_map(|c| {
            c.iter_component::<rerun::blueprint::components::QueryExpression>(
                rerun::external::re_sdk_types::blueprint::archetypes::ViewContents::descriptor_query()
                    .component,
            )
            .flat_map(|batch| batch.iter().map(|q| q.0.to_string()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
        })
        .collect();
    for quantity in ["velocity", "acceleration", "force", "deformation"] {
        for root in ["plots", "recording"] {
            let query = format!("+ /{root}/{quantity}/**");
            assert!(queries.contains(&query), "{query} missing from {queries:?}");
        }
    }
    rerun_verify(&path);
}

#[test]
fn frames_match_the_steps_logged_on_sim_time() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let contents = write_and_read(&run.view(), dir.path());
    let trace = &run.sim.trace;
    for body in ["world/bullet", "world/target"] {
        let poses = contents.translations(body);
        assert_eq!(poses.len(), run.replay.times_s.len(), "{body}");
        for (k, (t, _)) in poses.iter().enumerate() {
            assert!(
                (t - run.replay.times_s[k]).abs() < 1e-9,
                "{body} frame {k} at {t}"
            );
        }
    }
    for series in [
        "plots/velocity/bullet",
        "plots/force/impact",
        "plots/deformation/bumper",
    ] {
        let samples = contents.scalars(series);
        assert_eq!(samples.len(), trace.len(), "{series}");
        let last = samples.last().unwrap().0;
        assert!(
            (last - trace.time(trace.len() - 1)).abs() < 1e-9,
            "{series} ends at {last}"
        );
    }
    // One force arrow per frame in contact, none outside.
    let arrows = contents.arrow_vectors("world/contact/force");
    assert_eq!(arrows.len(), run.replay.times_s.len());
    let in_contact = arrows.iter().filter(|(_, v)| !v.is_empty()).count();
    let expected = run.replay.contacts.iter().filter(|c| c.is_some()).count();
    assert_eq!(in_contact, expected);
    let pulse = run.sim.summary.pulse_duration_s;
    assert!(((in_contact - 1) as f64 * trace.dt_s - pulse).abs() <= trace.dt_s);
}

#[test]
fn largest_logged_force_equals_the_peak_force() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let contents = write_and_read(&run.view(), dir.path());
    let peak = run.sim.summary.peak_force_n;
    let plotted = contents
        .scalars("plots/force/impact")
        .iter()
        .map(|(_, kn)| kn * 1e3)
        .fold(0.0, f64::max);
    let sampled = run
        .sim
        .trace
        .values(names::CONTACT_FORCE)
        .unwrap()
        .iter()
        .copied()
        .fold(0.0, f64::max);
    assert!(
        (plotted - sampled).abs() <= 1e-9 * sampled,
        "plotted {plotted} vs trace {sampled}"
    );
    assert!(
        (plotted - peak).abs() <= SAMPLED_PEAK_TOLERANCE * peak,
        "plotted peak {plotted} N vs summary peak {peak} N"
    );
    let arrow = contents
        .arrow_vectors("world/contact/force")
        .iter()
        .flat_map(|(_, v)| v.iter().map(|a| a[0] as f64 / ARROW_M_PER_N))
        .fold(0.0, f64::max);
    // The arrow is stored in f32 metres.
    assert!(
        (arrow - peak).abs() <= 1e-5 * peak,
        "arrow {arrow} N vs peak {peak} N"
    );
}

#[test]
fn vehicle_transforms_move_as_the_velocities_say() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let contents = write_and_read(&run.view(), dir.path());
    for (body, velocity) in [
        ("world/bullet", "plots/velocity/bullet"),
        ("world/target", "plots/velocity/target"),
    ] {
        let poses = contents.translations(body);
        let speeds = contents.scalars(velocity);
        assert_eq!(poses.len(), speeds.len());
        let mut worst: f64 = 0.0;
        for i in 0..poses.len() - 1 {
            let dt = poses[i + 1].0 - poses[i].0;
            let moved = (poses[i + 1].1[0] as f64 - poses[i].1[0] as f64) / dt;
            let mean_speed = 0.5 * (speeds[i].1 + speeds[i + 1].1);
            worst = worst.max((moved - mean_speed).abs());
            assert_eq!(poses[i].1[1], 0.0, "{body} leaves the x axis");
        }
        // f32 positions over 0.2 ms steps resolve speed to about 1e-3 m/s.
        assert!(
            worst < 2e-3,
            "{body}: transform speed differs from plotted by {worst} m/s"
        );
        let travelled = poses.last().unwrap().1[0] - poses[0].1[0];
        assert!(travelled > 0.1, "{body} travelled only {travelled} m");
    }
}

#[test]
fn barrier_stays_put_while_the_bullet_rebounds() {
    let dir = tempfile::tempdir().unwrap();
    let case = Case::load(&Inputs::new(), &case_path("A2")).unwrap();
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let collision = Collision {
        target_mass_kg: None,
        ..Collision::from_case(&case)
    };
    let sim = simulate(&collision, &law, &SimOptions::default()).unwrap();
    let replay = replay_1d(&sim, &collision);
    let view = RunView::new("barrier", &sim.trace).with_replay(&replay);
    let contents = write_and_read(&view, dir.path());
    let barrier = contents.translations("world/barrier");
    assert_eq!(barrier.len(), replay.times_s.len());
    assert!(barrier.iter().all(|(_, p)| *p == [0.0, 0.0, 0.0]));
    let bullet = contents.translations("world/bullet");
    let end_speed = contents.scalars("plots/velocity/bullet").last().unwrap().1;
    assert!(
        end_speed < 0.0,
        "the bullet must bounce back from a barrier"
    );
    assert!(bullet.last().unwrap().1[0] < bullet[bullet.len() / 2].1[0]);
}

#[test]
fn same_input_writes_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let (a, b) = (dir.path().join("a.rrd"), dir.path().join("b.rrd"));
    write_rrd(&a, &run.view());
    write_rrd(&b, &run.view());
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 10_000);
    assert!(a == b, "two writes of the same run differ");
    // A second, independently computed run of the same case encodes to the same bytes too.
    assert!(encode_runs(&[run_case("A2").view()]).unwrap() == a);
    // ...and a different run does not.
    assert!(encode_runs(&[run_case("A1").view()]).unwrap() != a);
}

#[test]
fn several_runs_become_one_recording_each() {
    let dir = tempfile::tempdir().unwrap();
    let runs = [run_case("A1"), run_case("A2"), run_case("A3")];
    let views: Vec<RunView> = runs.iter().map(Run::view).collect();
    let path = dir.path().join("sweep.rrd");
    write_rrd_runs(&path, &views);
    let recordings = read_rrd(&path).unwrap();
    let ids: Vec<&str> = recordings.iter().map(|r| r.recording_id.as_str()).collect();
    assert_eq!(ids, ["A1", "A2", "A3"]);
    for (recording, run) in recordings.iter().zip(&runs) {
        let force = recording.scalars("plots/force/impact");
        assert_eq!(force.len(), run.sim.trace.len());
        let peak = force.iter().map(|(_, kn)| kn * 1e3).fold(0.0, f64::max);
        let expected = run.sim.summary.peak_force_n;
        assert!(
            (peak - expected).abs() <= SAMPLED_PEAK_TOLERANCE * expected,
            "{}",
            run.name
        );
    }
    let first = std::fs::read(&path).unwrap();
    write_rrd_runs(&path, &views);
    assert!(
        std::fs::read(&path).unwrap() == first,
        "multi-run files must be reproducible"
    );
    rerun_verify(&path);
}

/// Runs `rerun rrd verify` on `path` when the `rerun` command (pip `rerun-sdk==0.36.3`) is
/// installed; CI installs it, so there this check always runs.
fn rerun_verify(path: &Path) {
    match Command::new("rerun")
        .args(["rrd", "verify"])
        .arg(path)
        .output()
    {
        Ok(out) => assert!(
            out.status.success(),
            "rerun rrd verify {}: {}{}",
            path.display(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
        Err(_) => eprintln!("skipping rerun rrd verify: the rerun command is not installed"),
    }
}

/// A synthetic recording: the model's accelerations with a 10 % overshoot and a delay.
fn synthetic_recording(model: &Trace) -> Trace {
    let mut recording = Trace::new(-0.01, model.dt_s);
    let n = model.len() + 50;
    for name in [names::BULLET_ACCEL, names::TARGET_ACCEL] {
        let values = (0..n)
            .map(|i| 1.1 * model.sample(name, recording.time(i) - 0.003).unwrap())
            .collect();
        recording.set_channel(name, "m/s^2", values);
    }
    recording
}

#[test]
fn recording_and_diagnosis_are_overlaid() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let recording = synthetic_recording(&run.sim.trace);
    let note = DiagnosisNote {
        window: MismatchWindow {
            t0_s: 0.02,
            t1_s: 0.06,
        },
        explanation: "The target's seat-back rebound adds an oscillation.".into(),
    };
    let view = run.view().with_recording(&recording).with_diagnosis(&note);
    let contents = write_and_read(&view, dir.path());
    rerun_verify(&dir.path().join("run.rrd"));
    let paths = contents.entity_paths();
    for expected in [
        "recording/acceleration/bullet",
        "recording/acceleration/target",
        "recording/diagnosis",
        "recording/diagnosis/window",
    ] {
        assert!(
            paths.contains(expected),
            "{expected} missing from {paths:?}"
        );
    }
    let target = contents.scalars("recording/acceleration/target");
    assert_eq!(target.len(), recording.len());
    assert!(
        (target[0].0 - recording.start_s).abs() < 1e-9,
        "recordings keep their own time base"
    );
    let g = fender_core::STANDARD_GRAVITY_MPS2;
    let raw = recording.values(names::TARGET_ACCEL).unwrap();
    assert!(
        (target[300].1 - raw[300] / g).abs() < 1e-12,
        "accelerations are plotted in g"
    );
}

#[test]
fn failed_renders_name_the_output_and_the_cause() {
    let run = run_case("A2");
    // A replay whose per-frame lists disagree is refused before any bytes exist.
    let mut broken = run.replay.clone();
    broken.bodies[1].poses.pop();
    let view = RunView::new("broken", &run.sim.trace).with_replay(&broken);
    let err = encode_runs(&[view])
        .unwrap_err()
        .for_output(Path::new("broken.rrd"))
        .to_string();
    assert!(
        err.contains("broken.rrd") && err.contains("poses of target"),
        "{err}"
    );
    // A diagnosis report of a recording with nothing to plot fails before drawing.
    let empty = Trace::new(0.0, 1e-4);
    let window = MismatchWindow {
        t0_s: 0.0,
        t1_s: 0.01,
    };
    let err = render_diagnosis_report(&empty, &run.sim.trace, &run.sim.trace, &window)
        .unwrap_err()
        .for_output(Path::new("diag.png"))
        .to_string();
    assert!(
        err.contains("diag.png") && err.contains("nothing to report"),
        "{err}"
    );
}

#[test]
fn visual_outputs_into_a_missing_folder_fail_naming_the_file_and_leave_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, name) in [("--rrd", "run.rrd"), ("--report", "run.png")] {
        let out = dir.path().join("no/such/dir").join(name);
        let result = common::fender()
            .arg("simulate")
            .arg(case_path("A2"))
            .arg(flag)
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(
            !result.status.success(),
            "{flag} into a missing folder succeeded"
        );
        assert!(stderr.contains(name), "the error names the file: {stderr}");
    }
    let leftovers: Vec<_> = walk(dir.path());
    assert!(leftovers.is_empty(), "files left behind: {leftovers:?}");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .flat_map(|e| {
            let p = e.path();
            if p.is_dir() {
                walk(&p)
            } else {
                vec![p]
            }
        })
        .collect()
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn simulation_and_diagnosis_reports_are_reproducible_pngs() {
    let run = run_case("A2");
    let first = render_simulation_report(&run.view()).unwrap();
    assert_eq!(png_size(&first), REPORT_SIZE_PX);
    assert!(render_simulation_report(&run.view()).unwrap() == first);

    let recording = synthetic_recording(&run.sim.trace);
    let mut augmented = run.sim.trace.clone();
    for name in [names::BULLET_ACCEL, names::TARGET_ACCEL] {
        let values: Vec<f64> = (0..augmented.len())
            .map(|i| recording.sample(name, augmented.time(i)).unwrap())
            .collect();
        augmented.set_channel(name, "m/s^2", values);
    }
    let window = MismatchWindow {
        t0_s: 0.01,
        t1_s: 0.05,
    };
    let diag = render_diagnosis_report(&recording, &run.sim.trace, &augmented, &window).unwrap();
    assert_eq!(png_size(&diag), REPORT_SIZE_PX);
    assert!(diag != first);
    // The shaded window changes the picture.
    let other = MismatchWindow {
        t0_s: 0.06,
        t1_s: 0.08,
    };
    let moved = render_diagnosis_report(&recording, &run.sim.trace, &augmented, &other).unwrap();
    assert!(moved != diag);
}

#[test]
fn cli_rrd_peak_force_matches_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let (rrd, json, png) = (
        dir.path().join("A2.rrd"),
        dir.path().join("A2.json"),
        dir.path().join("A2.png"),
    );
    let status = Command::new(env!("CARGO_BIN_EXE_fender"))
        .arg("simulate")
        .arg(case_path("A2"))
        .arg("--rrd")
        .arg(&rrd)
        .arg("--json")
        .arg(&json)
        .arg("--report")
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let peak = summary["peak_force_n"].as_f64().unwrap();
    let recordings = read_rrd(&rrd).unwrap();
    let logged = recordings[0]
        .scalars("plots/force/impact")
        .iter()
        .map(|(_, kn)| kn * 1e3)
        .fold(0.0, f64::max);
    assert!(
        (logged - peak).abs() <= SAMPLED_PEAK_TOLERANCE * peak,
        "logged {logged} N vs JSON {peak} N"
    );
    assert_eq!(png_size(&std::fs::read(&png).unwrap()), REPORT_SIZE_PX);
}

#[test]
fn cli_overlays_the_case_recording() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_case("A2");
    let recording = synthetic_recording(&run.sim.trace);
    std::fs::write(
        dir.path().join("rec.csv"),
        fender_core::recording::recording_csv_text(&recording),
    )
    .unwrap();
    let curve = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/systems/A_qs.csv");
    let case = format!(
        "name = \"A2 with recording\"\n\
         [bullet]\nmass_kg = 2453.0\nimpact_speed_mps = 1.7\n\
         [target]\nmass_kg = 977.0\n\
         [bumper_system]\ncurve = {curve:?}\nrestitution = 0.54\n\
         [recording]\nfile = \"rec.csv\"\n"
    );
    let case_file = dir.path().join("case.toml");
    std::fs::write(&case_file, case).unwrap();
    let rrd = dir.path().join("out.rrd");
    common::run_ok(
        common::fender()
            .arg("simulate")
            .arg(&case_file)
            .arg("--rrd")
            .arg(&rrd),
    );
    let recordings = read_rrd(&rrd).unwrap();
    assert_eq!(recordings[0].recording_id, "A2 with recording");
    let overlay = recordings[0].scalars("recording/acceleration/target");
    assert_eq!(overlay.len(), recording.len());
    let g = fender_core::STANDARD_GRAVITY_MPS2;
    let raw = recording.values(names::TARGET_ACCEL).unwrap();
    let worst = overlay
        .iter()
        .zip(raw)
        .map(|((_, shown), si)| (shown - si / g).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9,
        "recorded target acceleration differs by {worst} g"
    );
    rerun_verify(&rrd);
}

#[test]
fn diagnose_writes_a_verified_rrd_and_a_report_of_both_models_over_the_recording() {
    use fender_synthetic::{random_scenario, write_case};
    let dir = tempfile::tempdir().unwrap();
    let generated = write_case(&random_scenario(7, "sprung_mass"), 7, dir.path()).unwrap();
    let rrd = dir.path().join("diag.rrd");
    let png = dir.path().join("diag.png");
    common::run_ok(
        common::fender()
            .arg("diagnose")
            .arg(&generated.case)
            .arg("--rrd")
            .arg(&rrd)
            .arg("--report")
            .arg(&png),
    );
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    let recordings = fender_viz::read_rrd(&rrd).unwrap();
    assert_eq!(
        recordings.len(),
        2,
        "the paper's model and the augmented model"
    );
    for r in &recordings {
        let paths = r.entity_paths();
        assert!(paths.iter().any(|p| p.contains("recording/")), "{paths:?}");
        assert!(paths.iter().any(|p| p.contains("diagnosis")), "{paths:?}");
    }
}
