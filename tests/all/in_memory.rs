//! The command line run in memory (`fender::run_in_memory`, what the Python package calls): the
//! same bytes as the command's files, cases served from memory with their paths resolved beside
//! where they are served, the same one-line failures, and outputs outside `<memory>` written as
//! the command writes them.

use crate::common::{fender, repo, run_ok};
use fender::{run_in_memory, Failure, MemoryFiles};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// `fender ARGS` in memory, panicking with the message when it fails.
fn in_memory(args: &[OsString], served: Vec<(PathBuf, String)>) -> MemoryFiles {
    let line = std::iter::once(OsString::from("fender")).chain(args.iter().cloned());
    run_in_memory(line, served).unwrap_or_else(|f| panic!("{}", f.message()))
}

fn os(parts: &[&str]) -> Vec<OsString> {
    parts.iter().map(OsString::from).collect()
}

fn kept<'a>(files: &'a MemoryFiles, path: &str) -> &'a [u8] {
    files
        .get(Path::new(path))
        .unwrap_or_else(|| panic!("{path} was not handed back; got {:?}", files.keys()))
}

fn a2() -> String {
    repo().join("models/cases/A2.toml").display().to_string()
}

#[test]
fn in_memory_outputs_are_the_bytes_the_command_writes() {
    let dir = tempfile::tempdir().unwrap();
    for model in ["1d", "3d"] {
        let (json, trace) = (dir.path().join("a.json"), dir.path().join("a.csv"));
        run_ok(fender().args(["simulate", &a2(), "--model", model]).args([
            "--json".as_ref(),
            json.as_os_str(),
            "--trace".as_ref(),
            trace.as_os_str(),
        ]));
        let args = ["simulate", &a2(), "--model", model];
        let captured = ["--json", "<memory>/a.json", "--trace", "<memory>/a.csv"];
        let files = in_memory(&os(&[&args[..], &captured[..]].concat()), Vec::new());
        assert_eq!(
            kept(&files, "<memory>/a.json"),
            std::fs::read(&json).unwrap(),
            "{model}"
        );
        assert_eq!(
            kept(&files, "<memory>/a.csv"),
            std::fs::read(&trace).unwrap(),
            "{model}"
        );
        assert_eq!(files.len(), 2);
    }
    assert!(
        !Path::new("<memory>").exists(),
        "nothing is written below <memory>"
    );
}

#[test]
fn the_trace_reads_back_as_a_recording_without_loss() {
    let files = in_memory(
        &os(&["simulate", &a2(), "--trace", "<memory>/t.csv"]),
        Vec::new(),
    );
    let text = String::from_utf8(kept(&files, "<memory>/t.csv").to_vec()).unwrap();
    let header = text.lines().next().unwrap();
    for column in [
        "time_s",
        "contact_force_n",
        "deformation_m",
        "bullet_velocity_mps",
    ] {
        assert!(header.split(',').any(|c| c == column), "{header}");
    }
    let recording = fender_core::recording::parse_recording_csv(Path::new("t.csv"), &text).unwrap();
    let force = recording.values("contact_force_n").unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(force.len(), rows.len());
    let column = header
        .split(',')
        .position(|c| c == "contact_force_n")
        .unwrap();
    for (value, row) in force.iter().zip(&rows) {
        let cell: f64 = row.split(',').nth(column).unwrap().parse().unwrap();
        assert_eq!(value.to_bits(), cell.to_bits());
    }
    let peak = force.iter().cloned().fold(0.0, f64::max);
    assert!(
        (peak - 37_874.0).abs() < 1.0,
        "A2's peak force is 37.87 kN, got {peak}"
    );
}

#[test]
fn a_served_case_resolves_its_paths_beside_where_it_is_served() {
    let text = std::fs::read_to_string(repo().join("models/cases/A2.toml")).unwrap();
    // Not on disk: the case's `../systems/A_qs.csv` resolves beside it, to the shipped curve.
    let served_at = repo().join("models/cases/<dict>.toml");
    assert!(!served_at.exists());
    let at = served_at.display().to_string();
    let args = os(&["simulate", &at, "--json", "<memory>/a.json"]);
    let files = in_memory(&args, vec![(served_at.clone(), text.clone())]);
    let from_file = in_memory(
        &os(&["simulate", &a2(), "--json", "<memory>/a.json"]),
        Vec::new(),
    );
    assert_eq!(
        kept(&files, "<memory>/a.json"),
        kept(&from_file, "<memory>/a.json")
    );

    // Served where its curve is not: the message names the curve where it was looked for.
    let elsewhere = Path::new("/nonexistent-folder/<dict>.toml");
    let line = os(&["fender", "simulate", &elsewhere.display().to_string()]);
    let failure = run_in_memory(line, vec![(elsewhere.to_path_buf(), text)]).unwrap_err();
    let message = failure.message();
    assert!(
        message.starts_with("/nonexistent-folder/../systems/A_qs.csv: file not found"),
        "{message}"
    );
}

#[test]
fn a_failure_has_the_command_lines_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("bad.toml");
    let text = std::fs::read_to_string(repo().join("models/cases/A2.toml"))
        .unwrap()
        .replace(
            "../systems/A_qs.csv",
            &repo().join("models/systems/A_qs.csv").display().to_string(),
        )
        .replace("mass_kg = 2453.0", "mass_kg = -5.0");
    assert!(text.contains("mass_kg = -5.0"));
    std::fs::write(&case, text).unwrap();
    let report = dir.path().join("r.png");
    let refused_lines: [Vec<OsString>; 3] = [
        vec![
            "simulate".into(),
            case.clone().into(),
            "--report".into(),
            report.clone().into(),
        ],
        os(&["simulate", &a2(), "--model", "4d"]),
        os(&["reconstruct", &a2()]),
    ];
    for args in refused_lines {
        let cli = fender().args(&args).output().unwrap();
        assert_eq!(cli.status.code(), Some(2));
        let stderr = String::from_utf8(cli.stderr).unwrap();
        let line = std::iter::once(OsString::from("fender")).chain(args.iter().cloned());
        let failure = run_in_memory(line, Vec::new()).unwrap_err();
        assert!(matches!(failure, Failure::Command(_) | Failure::Usage(_)));
        assert_eq!(stderr, format!("fender: error: {}\n", failure.message()));
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    assert!(!report.exists(), "a failed command writes nothing");
}

#[test]
fn outputs_outside_memory_are_written_as_the_command_writes_them() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("a2.png");
    let mut args = os(&["simulate", &a2(), "--json", "<memory>/a.json", "--report"]);
    args.push(report.clone().into());
    let files = in_memory(&args, Vec::new());
    assert_eq!(
        files.keys().collect::<Vec<_>>(),
        [Path::new("<memory>/a.json")]
    );
    let png = std::fs::read(&report).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The same safety as the command's: never onto an input.
    let onto_input = os(&["simulate", &a2(), "--report", &a2()]);
    let line = std::iter::once(OsString::from("fender")).chain(onto_input);
    let message = run_in_memory(line, Vec::new()).unwrap_err().message();
    assert!(
        message.contains("is a file this command reads"),
        "{message}"
    );
    // Two outputs onto one path in memory are refused as on disk.
    let twice = os(&[
        "fender",
        "simulate",
        &a2(),
        "--json",
        "<memory>/x",
        "--trace",
        "<memory>/x",
    ]);
    let message = run_in_memory(twice, Vec::new()).unwrap_err().message();
    assert!(
        message.contains("is already an output of this command"),
        "{message}"
    );
}

#[test]
fn a_merge_in_memory_reads_its_parts_from_memory() {
    let study = repo()
        .join("models/cases/A2_uncertainty.toml")
        .display()
        .to_string();
    let common = [
        "uncertainty",
        &study,
        "--max-deformation",
        "0.069",
        "--samples",
        "256",
        "--sensitivity-samples",
        "16",
    ];
    let one = in_memory(
        &os(&[&common[..], &["--json", "<memory>/one.json"]].concat()),
        vec![],
    );
    let mut served = Vec::new();
    for k in [2, 1] {
        let shard = format!("{k}/2");
        let part = [
            &common[..],
            &["--shard", &shard, "--json", "<memory>/p.json"],
        ]
        .concat();
        let files = in_memory(&os(&part), Vec::new());
        let text = String::from_utf8(kept(&files, "<memory>/p.json").to_vec()).unwrap();
        served.push((PathBuf::from(format!("<part {k}>.json")), text));
    }
    let mut merge = os(&["merge", "--json", "<memory>/merged.json"]);
    merge.extend(served.iter().map(|(path, _)| path.clone().into_os_string()));
    let merged = in_memory(&merge, served);
    assert_eq!(
        kept(&merged, "<memory>/merged.json"),
        kept(&one, "<memory>/one.json")
    );
}
