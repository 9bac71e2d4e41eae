//! What `--shard K/N` and `fender merge` refuse: a shard outside 1..=N, a part that is not a
//! partial result or comes from another fender or format version, parts of different studies,
//! missing or repeated shards, and a case changed since the shards ran. Each refusal is one line
//! on stderr, exit status 2, and no output file.

use crate::common::{fender, repo, run_ok};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A small 1-D study of the paper's A2 with its uncertainty, in `dir`: its own copy of the case
/// (so that it can be changed), the curves beside it.
fn study_case(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("models/cases/A2_uncertainty.toml"))
        .unwrap()
        .replace(
            "../systems/",
            &format!("{}/", repo().join("models/systems").display()),
        );
    let path = dir.join("A2_uncertainty.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs shard `k`/`n` of the study with `seed`, writing `dir/<name>.json`.
fn shard(dir: &Path, case: &Path, seed: &str, k: usize, n: usize, name: &str) -> PathBuf {
    let part = dir.join(format!("{name}.json"));
    run_ok(
        fender()
            .arg("uncertainty")
            .arg(case)
            .args(["--max-deformation", "0.069", "--samples", "64"])
            .args(["--sensitivity-samples", "4", "--seed", seed])
            .args(["--shard", &format!("{k}/{n}"), "--json"])
            .arg(&part),
    );
    part
}

/// Asserts that `command` fails with status 2 and one line on stderr that holds every one of
/// `words`, writing nothing to `output`.
fn assert_refused(command: &mut Command, output: &Path, words: &[&str]) {
    let out = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    for word in words {
        assert!(stderr.contains(word), "`{word}` not in: {stderr}");
    }
    assert!(!output.exists(), "{} written: {stderr}", output.display());
}

fn merge(parts: &[&Path], output: &Path) -> Command {
    let mut command = fender();
    command.arg("merge").args(parts).arg("--json").arg(output);
    command
}

#[test]
fn a_shard_outside_one_to_n_is_refused_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let case = study_case(dir.path());
    let part = dir.path().join("part.json");
    for (shard, words) in [
        ("0/3", &["0/3", "1..=3"][..]),
        ("4/3", &["4/3", "1..=3"]),
        ("1/0", &["1/0", "N must be ≥ 1"]),
        ("2-7", &["2-7", "K/N"]),
        ("a/b", &["a/b", "K/N"]),
    ] {
        assert_refused(
            fender()
                .arg("uncertainty")
                .arg(&case)
                .args(["--max-deformation", "0.069", "--shard", shard, "--json"])
                .arg(&part),
            &part,
            words,
        );
        assert_refused(
            fender()
                .arg("sweep")
                .arg(repo().join("models/cases/A2.toml"))
                .args(["--vertical-offset=0..0.01:0.01", "--shard", shard, "--out"])
                .arg(dir.path().join("part")),
            &part,
            words,
        );
    }
    // A shard's partial goes to --json; the pictures and recordings are the merge's.
    assert_refused(
        fender().arg("uncertainty").arg(&case).args([
            "--max-deformation",
            "0.069",
            "--shard",
            "1/2",
        ]),
        &part,
        &["--json"],
    );
    let png = dir.path().join("u.png");
    assert_refused(
        fender()
            .arg("uncertainty")
            .arg(&case)
            .args(["--max-deformation", "0.069", "--shard", "1/2", "--json"])
            .arg(&part)
            .arg("--report")
            .arg(&png),
        &png,
        &["--report"],
    );
}

#[test]
fn merge_refuses_what_is_not_every_shard_of_one_study_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = study_case(d);
    let [a1, a2, a3] = [1, 2, 3].map(|k| shard(d, &case, "1", k, 3, &format!("a{k}")));
    let other_seed = shard(d, &case, "2", 2, 3, "b2");
    let other_n = shard(d, &case, "1", 2, 2, "c2");
    let out = d.join("merged.json");
    assert_refused(&mut merge(&[&a1, &a3], &out), &out, &["2/3", "missing"]);
    assert_refused(
        &mut merge(&[&a1, &a2, &a2, &a3], &out),
        &out,
        &["2/3", "twice"],
    );
    assert_refused(
        &mut merge(&[&a1, &other_seed, &a3], &out),
        &out,
        &["b2.json", "other options"],
    );
    assert_refused(
        &mut merge(&[&a1, &other_n, &a3], &out),
        &out,
        &["c2.json", "2 shards"],
    );
    // A sweep's table is not an uncertainty study's output.
    let csv = d.join("merged.csv");
    assert_refused(
        merge(&[&a1, &a2, &a3], &out).arg("--csv").arg(&csv),
        &csv,
        &["--csv", "uncertainty"],
    );
    assert!(!out.exists());
    // The three parts do merge.
    run_ok(&mut merge(&[&a3, &a1, &a2], &out));
}

#[test]
fn merge_refuses_a_file_that_is_not_a_partial_of_this_fender() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = study_case(d);
    let part = shard(d, &case, "1", 1, 1, "p");
    let text = std::fs::read_to_string(&part).unwrap();
    let out = d.join("merged.json");
    let edited = |name: &str, from: &str, to: &str| {
        assert!(text.contains(from), "{from} not in the partial");
        let path = d.join(name);
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        path
    };
    let version = format!("\"fender_version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    for (path, words) in [
        (
            edited("version.json", &version, "\"fender_version\":\"0.0.1\""),
            &["fender_version", "0.0.1"][..],
        ),
        (
            edited(
                "format.json",
                "\"partial_version\":1",
                "\"partial_version\":2",
            ),
            &["partial_version", "version 2"],
        ),
        (
            edited("kind.json", "\"kind\":\"fender-partial\"", "\"kind\":\"x\""),
            &["not a fender partial result"],
        ),
        (
            edited(
                "k.json",
                "\"shard\":{\"index\":1,\"count\":1}",
                "\"shard\":{\"index\":2,\"count\":1}",
            ),
            &["2/1", "1..=1"],
        ),
        (
            edited(
                "n.json",
                "\"shard\":{\"index\":1,\"count\":1}",
                "\"shard\":{\"index\":1,\"count\":0}",
            ),
            &["1/0", "N must be ≥ 1"],
        ),
    ] {
        assert_refused(&mut merge(&[&path], &out), &out, words);
    }
    // The one-process JSON is not a partial result, nor is a case file.
    let whole = d.join("whole.json");
    run_ok(
        fender()
            .arg("uncertainty")
            .arg(&case)
            .args(["--max-deformation", "0.069", "--samples", "64", "--json"])
            .arg(&whole),
    );
    for path in [&whole, &case] {
        assert_refused(
            &mut merge(&[path], &out),
            &out,
            &["not a fender partial result"],
        );
    }
}

#[test]
fn merge_refuses_parts_whose_case_changed_since_they_ran() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = study_case(d);
    let parts = [1, 2].map(|k| shard(d, &case, "1", k, 2, &format!("p{k}")));
    let text = std::fs::read_to_string(&case).unwrap();
    std::fs::write(&case, text.replace("mass_kg = 977.0", "mass_kg = 980.0")).unwrap();
    let out = d.join("merged.json");
    assert_refused(
        &mut merge(&[&parts[0], &parts[1]], &out),
        &out,
        &["inputs_sha256", "differ"],
    );
    // The merge writes neither onto a part.
    std::fs::write(&case, text).unwrap();
    assert_refused(
        &mut merge(&[&parts[0], &parts[1]], &parts[0]),
        &d.join("none"),
        &["p1.json"],
    );
}
