//! Hostile input: outputs never overwrite an input, never replace a special file, and are all or
//! nothing (issue 12, "What was measured" 1-3); ranges, limits and messages.

use crate::common::{fender, repo};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A temporary folder with the paper's case A2 and its curve side by side (`a2.toml`, `qs.csv`).
fn a2_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let case = std::fs::read_to_string(repo().join("models/cases/A2.toml"))
        .unwrap()
        .replace("../systems/A_qs.csv", "qs.csv");
    std::fs::write(dir.path().join("a2.toml"), case).unwrap();
    std::fs::copy(
        repo().join("models/systems/A_qs.csv"),
        dir.path().join("qs.csv"),
    )
    .unwrap();
    dir
}

/// A generated case with a recording in a temporary folder: (folder, case path).
fn recorded_case() -> (tempfile::TempDir, PathBuf) {
    use fender::synthetic::{scenario::random_scenario, write_case};
    let dir = tempfile::tempdir().unwrap();
    let files = write_case(&random_scenario(7, "sprung_mass"), 7, dir.path()).unwrap();
    (dir, files.case)
}

/// Every file in `dir` with its bytes, sorted by name.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let bytes = std::fs::read(e.path()).unwrap_or_default();
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    files.sort();
    files
}

/// Asserts that the command failed with one line on stderr containing `needle`.
fn assert_refused(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "accepted; stderr: {stderr}");
    assert!(stderr.contains(needle), "stderr lacks `{needle}`: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    fender().args(args).output().unwrap()
}

#[test]
fn simulate_refuses_to_write_onto_its_case_or_curve() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let before = snapshot(dir.path());
    for flag in ["--json", "--report", "--rrd"] {
        for victim in ["a2.toml", "qs.csv"] {
            let out = run(&[
                "simulate".as_ref(),
                case.as_os_str(),
                flag.as_ref(),
                dir.path().join(victim).as_os_str(),
            ]);
            assert_refused(&out, "is a file this command reads");
            assert_eq!(snapshot(dir.path()), before, "{flag} {victim}");
        }
    }
}

#[cfg(unix)]
#[test]
fn a_symbolic_or_hard_link_to_an_input_is_refused_too() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    std::os::unix::fs::symlink(&case, dir.path().join("soft.json")).unwrap();
    std::fs::hard_link(dir.path().join("qs.csv"), dir.path().join("hard.json")).unwrap();
    let before = snapshot(dir.path());
    for link in ["soft.json", "hard.json"] {
        let out = run(&[
            "simulate".as_ref(),
            case.as_os_str(),
            "--json".as_ref(),
            dir.path().join(link).as_os_str(),
        ]);
        assert_refused(&out, "is a file this command reads");
    }
    assert_eq!(snapshot(dir.path()), before);
    assert!(std::fs::symlink_metadata(dir.path().join("soft.json"))
        .unwrap()
        .file_type()
        .is_symlink());
}

#[test]
fn recording_commands_refuse_to_write_onto_the_recording_or_the_case() {
    let (dir, case) = recorded_case();
    let name = case.file_stem().unwrap().to_string_lossy().into_owned();
    let recording = dir.path().join(format!("{name}_rec.csv"));
    let before = snapshot(dir.path());
    let attempts: [&[&std::ffi::OsStr]; 5] = [
        &[
            "derive-curve".as_ref(),
            case.as_os_str(),
            "-o".as_ref(),
            recording.as_os_str(),
        ],
        &[
            "check".as_ref(),
            case.as_os_str(),
            "--json".as_ref(),
            recording.as_os_str(),
        ],
        &[
            "check".as_ref(),
            case.as_os_str(),
            "--json".as_ref(),
            case.as_os_str(),
        ],
        &[
            "diagnose".as_ref(),
            case.as_os_str(),
            "--json".as_ref(),
            recording.as_os_str(),
        ],
        &[
            "reconstruct".as_ref(),
            case.as_os_str(),
            "--max-deformation".as_ref(),
            "0.05".as_ref(),
            "--json".as_ref(),
            case.as_os_str(),
        ],
    ];
    for args in attempts {
        assert_refused(&run(args), "is a file this command reads");
        assert_eq!(snapshot(dir.path()), before, "{args:?}");
    }
}

#[test]
fn sweep_refuses_a_prefix_whose_csv_is_the_curve() {
    let dir = a2_dir();
    let before = snapshot(dir.path());
    let out = run(&[
        "sweep".as_ref(),
        dir.path().join("a2.toml").as_os_str(),
        "--vertical-offset=0..0:0.01".as_ref(),
        "--suspension".as_ref(),
        "locked".as_ref(),
        "--out".as_ref(),
        dir.path().join("qs").as_os_str(),
    ]);
    assert_refused(&out, "is a file this command reads");
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn two_outputs_on_one_file_are_refused() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let x = dir.path().join("x");
    let before = snapshot(dir.path());
    let out = run(&[
        "simulate".as_ref(),
        case.as_os_str(),
        "--json".as_ref(),
        x.as_os_str(),
        "--report".as_ref(),
        x.as_os_str(),
    ]);
    assert_refused(&out, "is the same file as output");
    assert_eq!(snapshot(dir.path()), before);
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_device_fails_clearly_and_stays_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let dir = a2_dir();
    let out = run(&[
        "simulate".as_ref(),
        dir.path().join("a2.toml").as_os_str(),
        "--json".as_ref(),
        "/dev/full".as_ref(),
    ]);
    assert_refused(&out, "/dev/full");
    assert!(std::fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_char_device());
}

#[cfg(unix)]
#[test]
fn a_fifo_is_written_directly_and_stays_a_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let dir = a2_dir();
    let fifo = dir.path().join("pipe.json");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = run(&[
        "simulate".as_ref(),
        dir.path().join("a2.toml").as_os_str(),
        "--json".as_ref(),
        fifo.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_str(&reader.join().unwrap()).unwrap();
    assert!(json["delta_v_target_mps"].is_number());
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[cfg(unix)]
#[test]
fn stdout_by_dash_or_by_a_link_to_dev_stdout_is_written_directly() {
    let dir = a2_dir();
    let link = dir.path().join("to-stdout.json");
    std::os::unix::fs::symlink("/dev/stdout", &link).unwrap();
    for target in [Path::new("-"), link.as_path()] {
        let out = run(&[
            "simulate".as_ref(),
            dir.path().join("a2.toml").as_os_str(),
            "--json".as_ref(),
            target.as_os_str(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("\"delta_v_target_mps\""));
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
}

#[test]
fn a_failing_second_output_leaves_the_first_untouched() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let json = dir.path().join("out.json");
    std::fs::write(&json, "the user's file\n").unwrap();
    let before = snapshot(dir.path());
    let missing = dir.path().join("no/dir/x.rrd");
    let out = run(&[
        "simulate".as_ref(),
        case.as_os_str(),
        "--json".as_ref(),
        json.as_os_str(),
        "--rrd".as_ref(),
        missing.as_os_str(),
    ]);
    assert_refused(&out, "does not exist");
    assert_eq!(snapshot(dir.path()), before);

    let out = run(&[
        "sweep".as_ref(),
        case.as_os_str(),
        "--vertical-offset=0..0:0.01".as_ref(),
        "--suspension".as_ref(),
        "locked".as_ref(),
        "--out".as_ref(),
        dir.path().join("out").as_os_str(),
        "--rrd".as_ref(),
        missing.as_os_str(),
    ]);
    assert_refused(&out, "does not exist");
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn diagnose_writes_nothing_when_one_output_fails() {
    let (dir, case) = recorded_case();
    let json = dir.path().join("out.json");
    std::fs::write(&json, "the user's file\n").unwrap();
    let before = snapshot(dir.path());
    let out = run(&[
        "diagnose".as_ref(),
        case.as_os_str(),
        "--json".as_ref(),
        json.as_os_str(),
        "--report".as_ref(),
        dir.path().join("no/dir/x.png").as_os_str(),
    ]);
    assert_refused(&out, "does not exist");
    assert_eq!(snapshot(dir.path()), before);
}

/// Interrupts `simulate --json --rrd --report` after `delay` with `signal` and checks the
/// invariant: no temporary is left, and the outputs are either all the old ones or all new.
#[cfg(unix)]
fn interrupt_once(signal: &str, delay: std::time::Duration) -> Option<i32> {
    let dir = a2_dir();
    let json = dir.path().join("out.json");
    std::fs::write(&json, "the user's file\n").unwrap();
    let mut child = fender()
        .arg("simulate")
        .arg(dir.path().join("a2.toml"))
        .arg("--json")
        .arg(&json)
        .arg("--rrd")
        .arg(dir.path().join("out.rrd"))
        .arg("--report")
        .arg(dir.path().join("out.png"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    std::process::Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    let names: Vec<String> = snapshot(dir.path()).into_iter().map(|(n, _)| n).collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "{signal} after {delay:?} left a temporary: {names:?}"
    );
    let old = std::fs::read_to_string(&json).is_ok_and(|t| t == "the user's file\n");
    let new_files = ["out.rrd", "out.png"]
        .iter()
        .filter(|n| dir.path().join(n).exists())
        .count();
    if signal == "INT" || signal == "TERM" {
        let all_new = !old && new_files == 2;
        let untouched = old && new_files == 0;
        assert!(
            all_new || untouched,
            "{signal} after {delay:?}: json old {old}, {new_files} new files; {status:?}"
        );
        if untouched {
            assert_eq!(status.code(), Some(130), "{status:?}");
        }
    } else if old {
        // SIGKILL cannot be caught: some outputs may be in place, but never a partial one and
        // never a temporary.
        assert!(new_files <= 2);
    }
    status.code()
}

#[cfg(unix)]
#[test]
fn sigint_sigterm_and_sigkill_leave_no_temporary_and_no_mixed_outputs() {
    let mut interrupted = 0;
    for (k, ms) in [50u64, 150, 300, 450, 600, 800, 1100, 1500]
        .into_iter()
        .enumerate()
    {
        let signal = ["INT", "TERM", "KILL"][k % 3];
        if interrupt_once(signal, std::time::Duration::from_millis(ms)) == Some(130) {
            interrupted += 1;
        }
    }
    assert!(
        interrupted > 0,
        "no run was interrupted: the delays are too long"
    );
}

#[test]
fn the_binary_runs_its_default_case_from_an_empty_folder_away_from_the_source_tree() {
    let dir = tempfile::tempdir().unwrap();
    let binary = dir.path().join("fender");
    std::fs::copy(env!("CARGO_BIN_EXE_fender"), &binary).unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let out = std::process::Command::new(&binary)
        .current_dir(&empty)
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("A2"), "{stdout}");
    assert!(stdout.contains("ΔV"), "{stdout}");
    // The 3-D default vehicles come from the binary too.
    let case = empty.join("a2.toml");
    std::fs::write(
        &case,
        std::fs::read_to_string(repo().join("models/cases/A2.toml"))
            .unwrap()
            .replace("../systems/A_qs.csv", "qs.csv"),
    )
    .unwrap();
    std::fs::copy(repo().join("models/systems/A_qs.csv"), empty.join("qs.csv")).unwrap();
    let out = std::process::Command::new(&binary)
        .current_dir(&empty)
        .args([
            "simulate",
            "a2.toml",
            "--model",
            "3d",
            "--suspension",
            "locked",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("closest in mass"));
    assert_eq!(
        std::fs::read_dir(&empty).unwrap().count(),
        2,
        "nothing written"
    );
}
