//! Hostile input: outputs never overwrite an input, never replace a special file, and are all or
//! nothing; ranges, limits and messages.

use crate::common::{fender, repo};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A temporary folder with the paper's case A2 and its curve side by side (`a2.toml`, `qs.csv`).
pub(crate) fn a2_dir() -> tempfile::TempDir {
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
    use fender_synthetic::{random_scenario, write_case};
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
    // Refused before the diagnosis ran: it prints its verdict only after computing.
    assert!(
        out.stdout.is_empty(),
        "the diagnosis ran before the refusal: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn uncertainty_refuses_an_output_onto_its_case_before_sampling() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("a2.toml");
    let text = std::fs::read_to_string(repo().join("models/cases/A2_uncertainty.toml")).unwrap();
    let systems = repo().join("models/systems");
    std::fs::write(
        &case,
        text.replace("../systems", &systems.display().to_string()),
    )
    .unwrap();
    let before = snapshot(dir.path());
    let out = run(&[
        "uncertainty".as_ref(),
        case.as_os_str(),
        "--max-deformation".as_ref(),
        "0.069".as_ref(),
        "--samples".as_ref(),
        "200".as_ref(),
        "--json".as_ref(),
        case.as_os_str(),
    ]);
    assert_refused(&out, "is a file this command reads");
    assert_eq!(snapshot(dir.path()), before);
    assert!(
        out.stdout.is_empty(),
        "the samples ran before the refusal: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// Interrupts `simulate --json --rrd --report` after `delay` with `signal` (or lets it finish
/// when `delay` is `None`) and checks the invariant: no temporary is left, and the outputs are
/// either all the old ones or all new.
#[cfg(unix)]
fn interrupt_once(signal: &str, delay: Option<std::time::Duration>) -> Option<i32> {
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
        .args(["--model", "3d", "--dt", "1e-5"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let Some(delay) = delay else {
        child.wait().unwrap();
        return None;
    };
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
            // 130 from the handler; or killed by the signal itself when it came before the
            // handler was installed (the first milliseconds).
            assert!(matches!(status.code(), Some(130) | None), "{status:?}");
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
    // The signals come at fractions of an uninterrupted run's duration on this machine, so
    // that some land while the command computes and some while it writes, however fast it is.
    let start = std::time::Instant::now();
    interrupt_once("INT", None);
    let full = start.elapsed();
    let mut interrupted = 0;
    for (k, fraction) in [0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 0.97]
        .into_iter()
        .enumerate()
    {
        let signal = ["INT", "TERM", "KILL"][k % 3];
        if interrupt_once(signal, Some(full.mul_f64(fraction))) == Some(130) {
            interrupted += 1;
        }
    }
    assert!(
        interrupted > 0,
        "no run was interrupted by SIGINT or SIGTERM (an uninterrupted run took {full:?})"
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

/// Writes `a2.toml` with `edit` applied to the case text into `dir`, and returns its path.
pub(crate) fn edited_a2(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(dir.join("a2.toml")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

pub(crate) fn simulate_args(case: &Path, extra: &[&str]) -> Output {
    fender()
        .arg("simulate")
        .arg(case)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn out_of_range_case_numbers_name_the_key_and_the_range() {
    let dir = a2_dir();
    let cases = [
        (
            "impact_speed_mps = 1.7",
            "impact_speed_mps = 1e308",
            "bullet.impact_speed_mps",
            "[0.001, 100] m/s",
        ),
        (
            "impact_speed_mps = 1.7",
            "impact_speed_mps = 1e-300",
            "bullet.impact_speed_mps",
            "[0.001, 100] m/s",
        ),
        (
            "mass_kg = 2453.0",
            "mass_kg = 1e308",
            "bullet.mass_kg",
            "[1, 100000] kg",
        ),
        (
            "[bullet]",
            "[bullet]\nvertical_offset_m = nan",
            "bullet.vertical_offset_m",
            "not finite",
        ),
        (
            "plate_mass_kg = 190.0",
            "plate_mass_kg = 3000.0",
            "instrumentation.plate_mass_kg",
            "bullet's mass",
        ),
    ];
    for (from, to, key, range) in cases {
        let case = edited_a2(dir.path(), "bad.toml", |t| t.replacen(from, to, 1));
        let out = simulate_args(&case, &[]);
        assert_refused(&out, key);
        assert_refused(&out, range);
        assert_eq!(
            String::from_utf8_lossy(&out.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
}

#[test]
fn dt_outside_its_range_is_refused_before_anything_runs() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    for dt in ["0", "-1e-4", "nan", "inf", "1e-12", "1e-9", "1"] {
        let out = simulate_args(&case, &[&format!("--dt={dt}"), "--rrd", "x.rrd"]);
        assert_refused(&out, "--dt");
        assert_refused(&out, "[1e-5, 0.01] s");
    }
    assert!(!dir.path().join("x.rrd").exists());
}

#[test]
fn a_huge_sweep_grid_is_refused_before_allocating() {
    let dir = a2_dir();
    let out = run(&[
        "sweep".as_ref(),
        dir.path().join("a2.toml").as_os_str(),
        "--vertical-offset=-0.05..0.05:1e-13".as_ref(),
    ]);
    assert_refused(&out, "more than 10 000 values");
}

/// Writes 0.3 m wide copies of the default vehicles into `dir` and a case `narrow.toml` that
/// uses them, so that a lateral offset of 0.9 m makes the bumpers miss each other.
fn narrow_vehicles_case(dir: &Path) -> PathBuf {
    let narrow = |file: &str, widths: &[&str]| {
        let mut text = std::fs::read_to_string(repo().join("models/vehicles").join(file)).unwrap();
        for w in widths {
            text = text
                .replace(&format!("width_m=\"{w}\""), "width_m=\"0.3\"")
                .replace(&format!(" {w} 0."), " 0.3 0.");
        }
        text.replace("xyz=\"-2.035 0.3 0.52\"", "xyz=\"-2.035 0.1 0.52\"")
            .replace("xyz=\"-2.035 -0.3 0.52\"", "xyz=\"-2.035 -0.1 0.52\"")
    };
    std::fs::write(
        dir.join("bullet.urdf"),
        narrow("buck_express_2003.urdf", &["1.6", "1.4"]),
    )
    .unwrap();
    std::fs::write(
        dir.join("target.urdf"),
        narrow("tercel_1994.urdf", &["1.3"]),
    )
    .unwrap();
    edited_a2(dir, "narrow.toml", |t| {
        t.replace("[bullet]\n", "[bullet]\nurdf = \"bullet.urdf\"\n")
            .replace("[target]\n", "[target]\nurdf = \"target.urdf\"\n")
    })
}

#[test]
fn a_sweep_in_which_every_point_fails_exits_non_zero_and_writes_nothing() {
    let dir = a2_dir();
    let case = narrow_vehicles_case(dir.path());
    let before = snapshot(dir.path());
    let out = run(&[
        "sweep".as_ref(),
        case.as_os_str(),
        "--lateral-offset=0.9..0.95:0.05".as_ref(),
        "--suspension".as_ref(),
        "locked".as_ref(),
        "--out".as_ref(),
        dir.path().join("s").as_os_str(),
    ]);
    assert_refused(&out, "none of the 2 sweep points could be simulated");
    assert_eq!(snapshot(dir.path()), before);
}

/// Replaces the case's curve with `rows` and returns the case path.
fn a2_with_curve(dir: &Path, rows: &str) -> PathBuf {
    std::fs::write(
        dir.join("bad.csv"),
        format!("deformation_m,force_n\n{rows}"),
    )
    .unwrap();
    edited_a2(dir, "curve.toml", |t| {
        t.replace("qs.csv", "bad.csv")
            .replace("restitution = 0.54", "")
    })
}

#[test]
fn impossible_curves_are_refused_with_the_file_and_the_row() {
    let dir = a2_dir();
    let refusals = [
        (
            "0,0\n0.05,1e308\n0.1,76000\n",
            "bad.csv, row 3, column force_n",
        ),
        (
            "0.10,76000\n0.06,30000\n0.03,10000\n0,0\n",
            "bad.csv, row 3: the deformation falls",
        ),
        (
            "0,0\n0.03,10000\n0.06,30000\n0.10,76000\n0.05,40000\n0.0,10000\n-0.05,0\n",
            "bad.csv, rebound rows",
        ),
        (
            "0,0\n0.09,1000\n0.10,76000\n0.05,60000\n0.0,0\n",
            "more than the compression absorbs",
        ),
    ];
    for (rows, needle) in refusals {
        let case = a2_with_curve(dir.path(), rows);
        assert_refused(&simulate_args(&case, &[]), needle);
    }
}

#[test]
fn rebound_rows_returning_more_than_absorbed_are_refused_only_where_they_are_used() {
    // A nearly elastic system's raw crusher record can return a little more than it absorbed by
    // its scatter alone; on the restitution line the rows play no part.
    let dir = a2_dir();
    let rows = "0,0\n0.05,30000\n0.1,76000\n0.06,50000\n0.02,30000\n0.0,0\n";
    std::fs::write(
        dir.path().join("bad.csv"),
        format!("deformation_m,force_n\n{rows}"),
    )
    .unwrap();
    let on_line = edited_a2(dir.path(), "line.toml", |t| t.replace("qs.csv", "bad.csv"));
    let out = simulate_args(&on_line, &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("bad.csv, rebound rows")
            && stderr.contains("more than the compression absorbs")
            && stderr.contains("not used"),
        "{stderr}"
    );
    let on_branch = edited_a2(dir.path(), "branch.toml", |t| {
        t.replace("qs.csv", "bad.csv")
            .replace("restitution = 0.54", "rebound = \"qs\"")
    });
    assert_refused(
        &simulate_args(&on_branch, &[]),
        "more than the compression absorbs",
    );
}

/// A recording CSV of a half-sine pulse on the A2 case: `columns` picks what it holds.
fn pulse_recording(dir: &Path, header: &str, row: impl Fn(f64, f64) -> String) -> PathBuf {
    let mut text = format!("{header}\n");
    for i in -100..2000 {
        let t = f64::from(i) * 1e-4;
        let f = if (0.0..=0.085).contains(&t) {
            38e3 * (std::f64::consts::PI * t / 0.085).sin()
        } else {
            0.0
        };
        text.push_str(&format!("{t:.6},{}\n", row(t, f)));
    }
    std::fs::write(dir.join("rec.csv"), text).unwrap();
    edited_a2(dir, "rec.toml", |t| {
        t.replace("restitution = 0.54", "") + "\n[recording]\nfile = \"rec.csv\"\n"
    })
}

#[test]
fn a_duplicate_recording_column_is_refused_naming_it() {
    let dir = a2_dir();
    let case = pulse_recording(
        dir.path(),
        "time_s,contact_force_n,target_accel_mps2,contact_force_n",
        |_, f| format!("{f},{},0", f / 977.0),
    );
    assert_refused(
        &simulate_args(&case, &[]),
        "rec.csv, header: column `contact_force_n` appears twice (columns 2 and 4)",
    );
}

#[test]
fn constant_channels_are_dropped_with_a_warning_and_an_all_constant_recording_is_refused() {
    let dir = a2_dir();
    let case = pulse_recording(
        dir.path(),
        "time_s,bullet_accel_mps2,target_accel_mps2,contact_force_n",
        |_, f| format!("{},{},0", -f / 2453.0, f / 977.0),
    );
    let out = simulate_args(&case, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("channel contact_force_n is 0 in every one of its 2100 samples"),
        "{stderr}"
    );
    let case = pulse_recording(
        dir.path(),
        "time_s,bullet_accel_mps2,contact_force_n",
        |_, _| "0,0".to_string(),
    );
    assert_refused(&simulate_args(&case, &[]), "every channel is constant");
    assert_refused(
        &run(&["diagnose".as_ref(), case.as_os_str()]),
        "every channel is constant",
    );
}

#[test]
fn simulate_says_when_the_recording_cannot_give_epsilon_and_the_rule_changes() {
    let dir = a2_dir();
    let case = pulse_recording(dir.path(), "time_s,contact_force_n", |_, f| format!("{f}"));
    let json = dir.path().join("out.json");
    let out = simulate_args(&case, &["--json", json.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["rebound_rule"], "qs");
    let warnings = v["warnings"].to_string();
    assert!(
        warnings.contains("ε cannot be measured from the recording"),
        "{warnings}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("ε cannot be measured"));
}

#[cfg(unix)]
#[test]
fn an_output_through_a_symbolic_link_replaces_the_file_and_keeps_the_link() {
    let dir = a2_dir();
    let real = dir.path().join("real.json");
    std::fs::write(&real, "old\n").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let out = simulate_args(
        &dir.path().join("a2.toml"),
        &["--json", link.to_str().unwrap()],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&real)
        .unwrap()
        .contains("delta_v_target_mps"));
}

#[test]
fn sweep_grids_beyond_their_limits_are_refused_before_running() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let grid = |extra: &[&str]| {
        fender()
            .arg("sweep")
            .arg(&case)
            .args([
                "--vertical-offset=-0.05..0.05:0.001",
                "--lateral-offset=-0.05..0.05:0.001",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    assert_refused(
        &grid(&[]),
        "the sweep grid has 10201 points, more than 10000",
    );
    let out = fender()
        .arg("sweep")
        .arg(&case)
        .args(["--vertical-offset=-0.05..0.05:0.0001", "--rrd", "x.rrd"])
        .output()
        .unwrap();
    assert_refused(
        &out,
        "more than 500 (with --rrd every run is kept in memory)",
    );
    let out = fender()
        .arg("sweep")
        .arg(&case)
        .arg("--vertical-offset=-5..5:0.5")
        .output()
        .unwrap();
    assert_refused(&out, "an offset must be in [-1, 1] m");
}

#[test]
fn a_recording_sampled_outside_the_physical_range_is_refused() {
    let dir = a2_dir();
    let mut text = String::from("time_s,contact_force_n\n");
    for i in 0..50 {
        text.push_str(&format!("{:e},{}\n", f64::from(i) * 1e-9, i * 100));
    }
    std::fs::write(dir.path().join("fast.csv"), text).unwrap();
    let case = edited_a2(dir.path(), "fast.toml", |t| {
        t + "\n[recording]\nfile = \"fast.csv\"\n"
    });
    assert_refused(
        &simulate_args(&case, &[]),
        "fast.csv, time base: the sampling interval must be in [1e-7, 0.1] s",
    );
}
