//! Sharded studies (`--shard K/N`, `fender merge`): the merged outputs of 1, 2 and 7 shards are
//! byte for byte those of the one-process run, for a 1-D uncertainty study of 4096 samples (its
//! JSON, PNG report and band recording), a Latin hypercube study stopped early, a
//! 3-D one of 64 samples (Sobol' indices included) and a 3-D sweep with a point that cannot be
//! simulated; a failed sample gives the one-process error.

use crate::common::{fender, repo, run_ok};
use std::path::{Path, PathBuf};

/// The shard counts every study is merged from.
const SHARD_COUNTS: [usize; 3] = [1, 2, 7];

/// Runs the N shards of `study` (a command line without its output flags) in `dir`, each
/// writing its partial with `part_output(path)`, and returns the parts, last shard first (the
/// merge takes them in any order).
fn run_shards(
    dir: &Path,
    study: &[String],
    n: usize,
    part_output: fn(&Path) -> Vec<String>,
) -> Vec<PathBuf> {
    let mut parts = Vec::new();
    for k in (1..=n).rev() {
        let part = dir.join(format!("part-{k}-of-{n}"));
        run_ok(
            fender()
                .args(study)
                .args(["--shard", &format!("{k}/{n}")])
                .args(part_output(&part)),
        );
        parts.push(part.with_extension("json"));
    }
    parts
}

/// `uncertainty` writes its partial to `--json`.
fn json_output(part: &Path) -> Vec<String> {
    vec![
        "--json".into(),
        part.with_extension("json").display().to_string(),
    ]
}

/// `sweep` writes its partial to `PREFIX.json`.
fn prefix_output(part: &Path) -> Vec<String> {
    vec!["--out".into(), part.display().to_string()]
}

/// The command line of a study: `command`, the case, then `options`.
fn study_line(command: &str, case: &Path, options: &[&str]) -> Vec<String> {
    [command.to_string(), case.display().to_string()]
        .into_iter()
        .chain(options.iter().map(|s| s.to_string()))
        .collect()
}

/// Asserts that the merge of `study`'s parts gives `whole`'s bytes for every shard count,
/// for the merge output flags `flags` (flag, file name of the one-process output).
fn assert_merges_to_whole(
    dir: &Path,
    study: &[String],
    part_output: fn(&Path) -> Vec<String>,
    flags: &[(&str, PathBuf)],
) {
    for n in SHARD_COUNTS {
        let parts = run_shards(dir, study, n, part_output);
        let mut merge = fender();
        merge.arg("merge").args(&parts);
        for (flag, _) in flags {
            merge.arg(flag).arg(dir.join(format!("merged-{n}{flag}")));
        }
        run_ok(&mut merge);
        for (flag, whole) in flags {
            let merged = std::fs::read(dir.join(format!("merged-{n}{flag}"))).unwrap();
            assert!(
                merged == std::fs::read(whole).unwrap(),
                "{n} shards: merge {flag} differs from the one-process {}",
                whole.display()
            );
        }
    }
}

/// An A2-like case in `dir` whose impact speed, bullet mass and restitution are uncertain.
fn uncertain_a2(dir: &Path) -> PathBuf {
    let text = format!(
        "name = \"A2 shards\"\n[bullet]\nmass_kg = 2453.0\nimpact_speed_mps = 1.7\n\
         [target]\nmass_kg = 977.0\n[bumper_system]\ncurve = \"{}\"\nrestitution = 0.54\n\
         [uncertainty]\n\"bullet.impact_speed_mps\" = {{ dist = \"normal\", rel_sd = 0.05 }}\n\
         \"bullet.mass_kg\" = {{ dist = \"normal\", rel_sd = 0.02 }}\n\
         \"bumper_system.restitution\" = {{ dist = \"uniform\", low = 0.45, high = 0.6 }}\n",
        repo().join("models/systems/A_qs.csv").display()
    );
    let path = dir.join("A2_shards.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn uncertainty_1d_of_4096_samples_merges_to_the_one_process_json() {
    let dir = tempfile::tempdir().unwrap();
    let case = repo().join("models/cases/A2_uncertainty.toml");
    let study = study_line(
        "uncertainty",
        &case,
        &["--max-deformation", "0.069", "--samples", "4096"],
    );
    let whole = dir.path().join("whole.json");
    let png = dir.path().join("whole.png");
    let rrd = dir.path().join("whole.rrd");
    run_ok(
        fender()
            .args(&study)
            .arg("--json")
            .arg(&whole)
            .arg("--report")
            .arg(&png)
            .arg("--rrd")
            .arg(&rrd),
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&whole).unwrap()).unwrap();
    assert_eq!(json["samples"], 4096);
    assert_eq!(json["sensitivity_method"]["runs"], 1024 * 6);
    assert_merges_to_whole(
        dir.path(),
        &study,
        json_output,
        &[("--json", whole), ("--png", png), ("--rrd", rrd)],
    );
}

#[test]
fn a_latin_hypercube_study_stopped_early_by_its_precision_merges_to_the_same_stop() {
    // Latin hypercubes are drawn batch by batch, and --precision stops after a batch: the
    // shards' blocks cut across batches, and the merge must stop where the whole run stops.
    let dir = tempfile::tempdir().unwrap();
    let case = uncertain_a2(dir.path());
    let study = study_line(
        "uncertainty",
        &case,
        &[
            "--sampler",
            "lhs",
            "--samples",
            "6000",
            "--batch",
            "700",
            "--precision",
            "0.012",
            "--sensitivity-samples",
            "100",
            "--seed",
            "3",
        ],
    );
    let whole = dir.path().join("whole.json");
    run_ok(fender().args(&study).arg("--json").arg(&whole));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&whole).unwrap()).unwrap();
    let samples = json["samples"].as_u64().unwrap();
    assert!(
        samples < 6000 && samples.is_multiple_of(700),
        "the whole run stops early, after a batch: {samples} samples"
    );
    assert_eq!(json["precision"]["reached"], true);
    assert_merges_to_whole(dir.path(), &study, json_output, &[("--json", whole)]);
}

#[test]
fn uncertainty_3d_of_64_samples_merges_to_the_one_process_json() {
    let dir = tempfile::tempdir().unwrap();
    let case = uncertain_a2(dir.path());
    let study = study_line(
        "uncertainty",
        &case,
        &[
            "--model",
            "3d",
            "--samples",
            "64",
            "--sensitivity-samples",
            "8",
        ],
    );
    let whole = dir.path().join("whole.json");
    let started = std::time::Instant::now();
    run_ok(fender().args(&study).arg("--json").arg(&whole));
    println!(
        "one-process 3-D uncertainty (64 + 8·5 runs): {:.1} s wall",
        started.elapsed().as_secs_f64()
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&whole).unwrap()).unwrap();
    assert_eq!(json["model"], "3d");
    assert_eq!(json["sensitivity_method"]["runs"], 8 * 5);
    let indices = json["sensitivity_total"]["delta_v_target_mps"]
        .as_object()
        .unwrap();
    assert_eq!(indices.len(), 3, "a total index per input");
    assert!(indices.values().all(|s| s.as_f64().unwrap().is_finite()));
    assert_merges_to_whole(dir.path(), &study, json_output, &[("--json", whole)]);
}

#[test]
fn a_3d_sweep_with_a_point_that_cannot_run_merges_to_the_one_process_files() {
    let dir = tempfile::tempdir().unwrap();
    // At 0.14 m up and 0.2 m aside the answer check refuses the run (its deformation passes
    // the measured curve): that row is an error.
    let study = study_line(
        "sweep",
        &repo().join("models/cases/A2.toml"),
        &[
            "--vertical-offset=-0.02..0.3:0.16",
            "--lateral-offset=0..0.2:0.1",
        ],
    );
    let prefix = dir.path().join("whole");
    run_ok(fender().args(&study).arg("--out").arg(&prefix));
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(prefix.with_extension("json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    let failed = rows.iter().filter(|r| r.get("error").is_some()).count();
    assert!(
        failed > 0 && failed < rows.len(),
        "{failed} of {} points fail",
        rows.len()
    );
    let csv = std::fs::read_to_string(prefix.with_extension("csv")).unwrap();
    assert_eq!(csv.matches(",error,").count(), failed);
    assert_merges_to_whole(
        dir.path(),
        &study,
        prefix_output,
        &[
            ("--json", prefix.with_extension("json")),
            ("--csv", prefix.with_extension("csv")),
            ("--png", prefix.with_extension("png")),
        ],
    );
}

#[test]
fn a_failed_sample_gives_the_one_process_error_after_the_merge() {
    // Deformations drawn past the end of the measured curve cannot be reconstructed: the whole
    // run fails naming the first such sample, and so does the merge of shards that each ran.
    let dir = tempfile::tempdir().unwrap();
    let case = uncertain_a2(dir.path());
    let text = std::fs::read_to_string(&case).unwrap()
        + "max_deformation_m = { dist = \"uniform\", low = 0.05, high = 0.2 }\n";
    std::fs::write(&case, text).unwrap();
    let study = study_line(
        "uncertainty",
        &case,
        &[
            "--max-deformation",
            "0.07",
            "--samples",
            "256",
            "--sensitivity-samples",
            "0",
        ],
    );
    let whole = dir.path().join("whole.json");
    let out = fender()
        .args(&study)
        .arg("--json")
        .arg(&whole)
        .output()
        .unwrap();
    let error = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{error}");
    assert!(error.contains("failed"), "{error}");
    assert!(!whole.exists());
    for n in [2, 7] {
        let parts = run_shards(dir.path(), &study, n, json_output);
        let merged = dir.path().join("merged.json");
        let out = fender()
            .arg("merge")
            .args(&parts)
            .arg("--json")
            .arg(&merged)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let merge_error = String::from_utf8_lossy(&out.stderr);
        assert_eq!(merge_error, error, "{n} shards");
        assert!(!merged.exists());
    }
}
