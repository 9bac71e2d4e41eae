//! Hostile input, the input side: crashes on odd inputs, per-channel sampling, bounded input
//! files, paths formed from a case, one-line messages (argument errors too) and a closed stdout.
//! Every refusal is one line on stderr and exit status 2.

use crate::common::{fender, repo, v2v_case_as, Sideways, TestFormat};
use crate::hardening::{a2_dir, edited_a2, simulate_args};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Asserts that the command was refused with exit status 2 and exactly one line on stderr that
/// contains `needle`.
fn assert_one_line(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.contains(needle), "stderr lacks `{needle}`: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Runs `command`, killing it (and failing the test) if it has not ended within 60 s.
fn output_within_a_minute(command: &mut Command) -> Output {
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("the command did not end within 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_nan_offset_in_a_curve_set_is_refused_by_the_3d_model_and_the_sweep() {
    let dir = a2_dir();
    std::fs::copy(
        repo().join("models/systems/A_raised_qs.csv"),
        dir.path().join("raised.csv"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("set.toml"),
        "[[curve]]\nvertical_offset_m = 0.0\nfile = \"qs.csv\"\n\n[[curve]]\nvertical_offset_m = nan\nfile = \"raised.csv\"\n",
    )
    .unwrap();
    let case = edited_a2(dir.path(), "with-set.toml", |t| {
        t.replace(
            "restitution = 0.54",
            "restitution = 0.54\norientations = \"set.toml\"",
        )
    });
    let needle = "set.toml, [[curve]] 2, vertical_offset_m: the offset is not finite";
    assert_one_line(&simulate_args(&case, &["--model", "3d"]), needle);
    let sweep = fender()
        .current_dir(dir.path())
        .arg("sweep")
        .arg(&case)
        .arg("--vertical-offset=0..0.02:0.01")
        .output()
        .unwrap();
    assert_one_line(&sweep, needle);
}

/// A vehicle URDF with its chassis link nested `depth` elements deep.
fn nested_urdf(depth: usize) -> String {
    let shipped = std::fs::read_to_string(repo().join("models/vehicles/tercel_1994.urdf")).unwrap();
    let open = "<nest>".repeat(depth);
    let close = "</nest>".repeat(depth);
    shipped.replacen("</robot>", &format!("{open}{close}</robot>"), 1)
}

#[test]
fn a_urdf_nested_deeper_than_the_limit_is_refused_at_any_depth() {
    let dir = a2_dir();
    for depth in [100, 20_000, 200_000] {
        std::fs::write(dir.path().join("deep.urdf"), nested_urdf(depth)).unwrap();
        let case = edited_a2(dir.path(), "deep.toml", |t| {
            t.replace("[target]", "urdf = \"deep.urdf\"\n\n[target]")
        });
        assert_one_line(
            &simulate_args(&case, &["--model", "3d"]),
            "element <nest>: elements are nested more than 64 deep",
        );
    }
}

#[test]
fn a_closed_stdout_still_writes_the_json_and_exits_quietly() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let commands: [&[&str]; 3] = [
        &["simulate"],
        &["reconstruct", "--max-deformation", "0.05"],
        &["simulate", "--model", "3d"],
    ];
    for (i, command) in commands.iter().enumerate() {
        let json = dir.path().join(format!("closed-{i}.json"));
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = fender()
            .arg(command[0])
            .arg(&case)
            .args(&command[1..])
            .arg("--json")
            .arg(&json)
            .stdout(writer)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{command:?}: {stderr}");
        assert!(stderr.is_empty(), "{command:?}: {stderr}");
        let open = dir.path().join(format!("open-{i}.json"));
        crate::common::run_ok(
            fender()
                .arg(command[0])
                .arg(&case)
                .args(&command[1..])
                .arg("--json")
                .arg(&open),
        );
        assert_eq!(
            std::fs::read(&json).unwrap(),
            std::fs::read(&open).unwrap(),
            "{command:?}"
        );
    }
}

#[test]
fn uncertainty_work_beyond_its_limits_is_refused_before_it_starts() {
    let case = repo().join("models/cases/A2_uncertainty.toml");
    let run = |extra: &[&str]| {
        output_within_a_minute(
            fender()
                .arg("uncertainty")
                .arg(&case)
                .args(["--max-deformation", "0.069", "--sampler", "mc"])
                .args(["--sensitivity-samples", "0"])
                .args(extra),
        )
    };
    let days = run(&["--samples", "1000000000000"]);
    assert_one_line(&days, "more than the 60 min fender starts without --force");
    let huge = run(&["--samples", "10000000000", "--batch", "10000000000"]);
    assert_one_line(&huge, "more than the 60 min fender starts without --force");
    let forced = run(&[
        "--samples",
        "10000000000",
        "--batch",
        "10000000000",
        "--force",
    ]);
    assert_one_line(&forced, "at most 10000000 of each are run");
    // A count written with an exponent is the same count.
    let written = run(&["--samples", "1e10", "--batch", "1e10"]);
    assert_one_line(&written, "10000000000 runs");
    assert_one_line(
        &written,
        "more than the 60 min fender starts without --force",
    );
    let forced = run(&["--samples", "1e10", "--batch", "1e10", "--force"]);
    assert_one_line(&forced, "10000000000 samples and 0 sensitivity runs asked");
    for (count, needle) in [
        ("1.5", "`1.5` is not a whole number of at least 0"),
        ("-1e3", "`-1e3` is not a whole number of at least 0"),
        ("1e400", "`1e400` is not a whole number of at least 0"),
        ("ten", "`ten` is not a whole number"),
    ] {
        assert_one_line(&run(&["--samples", count]), needle);
    }
}

/// Rewrites the sampling of channel file `file` (EV5 `time<TAB>value` lines) to 1 Hz.
fn resample_ev5_channel_to_1_hz(file: &Path) {
    let text = std::fs::read_to_string(file).unwrap();
    let slow: String = text
        .lines()
        .take(5)
        .enumerate()
        .map(|(k, line)| {
            let value = line.split('\t').nth(1).unwrap();
            format!("{}\t{value}\n", k as f64)
        })
        .collect();
    std::fs::write(file, slow).unwrap();
}

#[test]
fn a_channel_sampled_at_1_hz_is_refused_by_every_reader() {
    let dir = tempfile::tempdir().unwrap();
    let ev5 = v2v_case_as(dir.path(), "none", 4, Sideways::Nothing, TestFormat::Ev5);
    resample_ev5_channel_to_1_hz(&dir.path().join("v2v.002"));
    let check = |case: &Path| fender().arg("check").arg(case).output().unwrap();
    assert_one_line(
        &check(&ev5.path),
        "v2v.002, time base: the sampling interval must be in [1e-7, 0.1] s, got 1",
    );
    let dir = tempfile::tempdir().unwrap();
    let mme = v2v_case_as(dir.path(), "none", 4, Sideways::Nothing, TestFormat::Mme);
    let channel = dir.path().join("Channel/v2v.002");
    let text = std::fs::read_to_string(&channel).unwrap();
    let slow: String = text
        .lines()
        .map(|l| {
            if l.starts_with("Sampling interval") {
                "Sampling interval :1.0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&channel, slow + "\n").unwrap();
    assert_one_line(
        &check(&mme.path),
        "v2v.002, time base: the sampling interval must be in [1e-7, 0.1] s, got 1",
    );
}

#[test]
fn devices_and_fifos_are_refused_as_inputs_without_reading_or_blocking() {
    let dir = a2_dir();
    let fifo = dir.path().join("fifo.csv");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let refused = |case: &Path, needle: &str| {
        let out = output_within_a_minute(fender().arg("simulate").arg(case));
        assert_one_line(&out, needle);
    };
    refused(
        Path::new("/dev/zero"),
        "/dev/zero: is a device, not a regular file",
    );
    let curve = edited_a2(dir.path(), "zero-curve.toml", |t| {
        t.replace("qs.csv", "/dev/zero")
    });
    refused(&curve, "/dev/zero: is a device, not a regular file");
    let fifo_curve = edited_a2(dir.path(), "fifo-curve.toml", |t| {
        t.replace("qs.csv", "fifo.csv")
    });
    refused(
        &fifo_curve,
        "fifo.csv: is a FIFO (named pipe), not a regular file",
    );
    let recording = edited_a2(dir.path(), "zero-recording.toml", |t| {
        t + "\n[recording]\nfile = \"/dev/zero\"\n"
    });
    refused(&recording, "/dev/zero: is a device, not a regular file");
    let vehicle = edited_a2(dir.path(), "zero-urdf.toml", |t| {
        t.replace("[target]", "urdf = \"/dev/zero\"\n\n[target]")
    });
    let out = output_within_a_minute(
        fender()
            .arg("simulate")
            .arg(&vehicle)
            .args(["--model", "3d"]),
    );
    assert_one_line(&out, "/dev/zero: is a device, not a regular file");

    let dir = tempfile::tempdir().unwrap();
    let ev5 = v2v_case_as(dir.path(), "none", 4, Sideways::Nothing, TestFormat::Ev5);
    let channel = dir.path().join("v2v.002");
    std::fs::remove_file(&channel).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &channel).unwrap();
    let out = output_within_a_minute(fender().arg("check").arg(&ev5.path));
    assert_one_line(&out, "v2v.002: is a device, not a regular file");
}

#[test]
fn a_case_name_never_steers_the_sweep_outside_its_folder() {
    let dir = a2_dir();
    let work = dir.path().join("work/deeper");
    std::fs::create_dir_all(&work).unwrap();
    let outside = dir.path().join("x");
    for name in ["../../x", &outside.display().to_string()] {
        let case = edited_a2(dir.path(), "named.toml", |t| {
            t.replace("name = \"A2\"", &format!("name = \"{name}\""))
        });
        crate::common::run_ok(
            fender()
                .current_dir(&work)
                .arg("sweep")
                .arg(&case)
                .arg("--vertical-offset=0..0.01:0.01"),
        );
        assert!(!dir.path().join("x_sweep.csv").exists(), "{name}");
        let written: Vec<String> = std::fs::read_dir(&work)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(
            written.iter().any(|f| f.ends_with("x_sweep.csv")) && written.len() == 3,
            "{name}: {written:?}"
        );
        for file in written {
            std::fs::remove_file(work.join(file)).unwrap();
        }
    }
}

#[test]
fn output_paths_that_name_a_folder_are_refused() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    assert_one_line(
        &simulate_args(
            &case,
            &["--json", &format!("{}/new.json/", dir.path().display())],
        ),
        "new.json/, output: names a folder, not a file",
    );
    assert!(!dir.path().join("new.json").exists());
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let sweep = fender()
        .current_dir(dir.path())
        .arg("sweep")
        .arg(&case)
        .args(["--vertical-offset=0..0.01:0.01", "--out", "sub/"])
        .output()
        .unwrap();
    assert_one_line(&sweep, "sub/, --out: names a folder, not a file");
    assert_eq!(
        std::fs::read_dir(dir.path().join("sub")).unwrap().count(),
        0
    );
}

#[test]
fn argument_errors_are_one_line_and_negative_values_reach_their_range_check() {
    let dir = a2_dir();
    let case = dir.path().join("a2.toml");
    let run = |args: &[&str]| fender().args(args).output().unwrap();
    let case = case.to_str().unwrap();
    assert_one_line(
        &run(&["simulate", case, "--no-such-flag"]),
        "unexpected argument '--no-such-flag' found",
    );
    assert_one_line(
        &run(&["reconstruct", case]),
        "the following required arguments were not provided: --max-deformation",
    );
    assert_one_line(&run(&["no-such-command"]), "unrecognized subcommand");
    assert_one_line(
        &run(&["reconstruct", case, "--max-deformation", "-0.05"]),
        "must be > 0",
    );
    assert_one_line(&run(&["simulate", case, "--dt", "-1e-3"]), "must be > 0");
    let help = run(&["simulate", "--help"]);
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).contains("Usage:"));
}

/// Writes the Tercel description with `edit` applied as `NAME.urdf` in `dir`, and a copy of
/// A2 there (`NAME.toml`) whose bullet is that vehicle; returns the case.
fn a2_with_edited_tercel(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let urdf = std::fs::read_to_string(repo().join("models/vehicles/tercel_1994.urdf")).unwrap();
    std::fs::write(dir.join(format!("{name}.urdf")), edit(urdf)).unwrap();
    edited_a2(dir, &format!("{name}.toml"), |t| {
        t.replace("[target]", &format!("urdf = \"{name}.urdf\"\n\n[target]"))
    })
}

#[test]
fn an_impossible_inertia_and_a_bumper_far_from_its_body_are_refused() {
    let dir = a2_dir();
    let chassis = "ixx=\"232.7\" ixy=\"0\" ixz=\"0\" iyy=\"983.5\" iyz=\"0\" izz=\"1025.5\"";
    // (name, text replaced in the Tercel description, its replacement, the message)
    let cases = [
        (
            "triangle",
            chassis,
            "ixx=\"232.7\" ixy=\"0\" ixz=\"0\" iyy=\"983.5\" iyz=\"0\" izz=\"3000\"",
            "`izz` = 3000 exceeds `ixx` + `iyy` = 1216.2: no body has such an inertia",
        ),
        (
            "indefinite",
            chassis,
            "ixx=\"232.7\" ixy=\"600\" ixz=\"0\" iyy=\"983.5\" iyz=\"0\" izz=\"1025.5\"",
            "is not positive definite",
        ),
        (
            "far",
            "<origin xyz=\"1.96 0 0.47\"/>",
            "<origin xyz=\"24.96 0 0.47\"/>",
            "link `front_bumper`, element <collision>: the bumper lies",
        ),
    ];
    for (name, from, to, message) in cases {
        let case = a2_with_edited_tercel(dir.path(), name, |t| {
            assert!(t.contains(from), "{name}");
            t.replace(from, to)
        });
        assert_one_line(&simulate_args(&case, &["--model", "3d"]), message);
    }
}

#[test]
fn inputs_a_run_does_not_use_are_said_on_stderr_and_in_the_json() {
    let dir = a2_dir();
    let case = edited_a2(dir.path(), "unused.toml", |t| {
        t.replace(
            "[target]",
            "vertical_offset_m = 0.05\nurdf = \"car.urdf\"\n\n[target]",
        )
        .replace(
            "restitution = 0.54",
            "restitution = 0.54\nrebound = \"qs\"\nface_friction = 0.3",
        )
    });
    std::fs::copy(
        repo().join("models/vehicles/tercel_1994.urdf"),
        dir.path().join("car.urdf"),
    )
    .unwrap();
    let json = dir.path().join("unused.json");
    let out = crate::common::run_ok(fender().arg("simulate").arg(&case).arg("--json").arg(&json));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let said = [
        "bullet.vertical_offset_m = 0.05 m is not used by the 1-D model",
        "bumper_system.face_friction = 0.3 is not used by the 1-D model",
        "bullet.urdf = ",
        "bumper_system.restitution = 0.54 is not used: rebound = \"qs\"",
    ];
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let warnings = value["warnings"].to_string();
    for needle in said {
        assert!(stderr.contains(needle), "stderr lacks `{needle}`: {stderr}");
        assert!(
            warnings.contains(&needle.replace('"', "\\\"")),
            "JSON lacks `{needle}`: {warnings}"
        );
    }
    let three_d =
        crate::common::run_ok(fender().arg("simulate").arg(&case).args(["--model", "3d"]));
    let stderr = String::from_utf8_lossy(&three_d.stderr);
    assert!(!stderr.contains("is not used by the 1-D model"), "{stderr}");
    assert!(
        stderr.contains("bumper_system.restitution = 0.54 is not used"),
        "{stderr}"
    );
}

#[test]
fn a_rebound_row_above_the_loading_curve_is_refused_and_rows_left_out_are_said() {
    let dir = a2_dir();
    let qs = std::fs::read_to_string(dir.path().join("qs.csv")).unwrap();
    let qs_case = edited_a2(dir.path(), "qs-rule.toml", |t| {
        t.replace("restitution = 0.54", "rebound = \"qs\"")
    });
    // Data row 11 (0.104 m) at 90 kN: the loading curve carries 74 kN there.
    std::fs::write(
        dir.path().join("qs.csv"),
        qs.replace("0.1040,58000", "0.1040,90000"),
    )
    .unwrap();
    for case in [dir.path().join("a2.toml"), qs_case.clone()] {
        let out = simulate_args(&case, &[]);
        assert_one_line(
            &out,
            "qs.csv, data row 11: the rebound force 90000 N at 0.104 m",
        );
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("above the loading curve"),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // A row out of order but below the loading curve is left out of the QS rebound branch and
    // said, in the JSON too; the restitution line uses no rebound rows and says nothing.
    std::fs::write(
        dir.path().join("qs.csv"),
        qs.replace("0.1040,58000\n", "0.1040,58000\n0.1042,50000\n"),
    )
    .unwrap();
    let json = dir.path().join("qs.json");
    let out = crate::common::run_ok(
        fender()
            .arg("simulate")
            .arg(&qs_case)
            .arg("--json")
            .arg(&json),
    );
    let needle = "1 of the rebound rows are left out of the QS rebound branch (data rows 12)";
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        value["warnings"].to_string().contains(needle),
        "JSON lacks `{needle}`: {}",
        value["warnings"]
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).contains(needle)
            || String::from_utf8_lossy(&out.stderr).contains(needle),
        "not said: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let line = crate::common::run_ok(fender().arg("simulate").arg(dir.path().join("a2.toml")));
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&line.stdout),
        String::from_utf8_lossy(&line.stderr)
    );
    assert!(!said.contains("rebound rows are left out"), "{said}");
}

#[test]
fn an_uncertainty_table_and_a_braking_onset_beyond_physics_are_refused_or_said() {
    let dir = a2_dir();
    let with_table = |name: &str, table: &str| {
        edited_a2(dir.path(), name, |t| {
            format!("{t}\n[uncertainty]\n{table}\n")
        })
    };
    let uncertainty = |case: &Path, extra: &[&str]| {
        output_within_a_minute(
            fender()
                .arg("uncertainty")
                .arg(case)
                .args(["--samples", "16", "--sensitivity-samples", "4"])
                .args(extra),
        )
    };
    // A deformation scale of 1e-306 made the rebound line's force not a number (a panic).
    let tiny = with_table(
        "tiny-scale.toml",
        "\"bumper_system.deformation_scale\" = { dist = \"uniform\", low = 1e-306, high = 1e-305 }",
    );
    assert_one_line(
        &uncertainty(&tiny, &[]),
        "[uncertainty] bumper_system.deformation_scale: reaches 1.0000009e-306, but a factor on \
         the measured curve must stay within [0.01, 100]",
    );
    // A 1-D analysis that samples a key only the 3-D model uses says so.
    let geometry = with_table(
        "geometry.toml",
        "\"bullet.vertical_offset_m\" = { dist = \"uniform\", low = -0.05, high = 0.05 }",
    );
    let out = uncertainty(&geometry, &[]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(
            "[uncertainty] bullet.vertical_offset_m is sampled, but not used by the 1-D model"
        ),
        "{stderr}"
    );
    // Braking 1000 s before contact: 2.5 million 3-D steps of approach, from 4900 m/s.
    let onset = |name: &str, brakes: &str| {
        edited_a2(dir.path(), name, |t| {
            t.replace(
                "impact_speed_mps = 1.7",
                &format!("impact_speed_mps = 1.7\n{brakes}"),
            )
        })
    };
    let long = onset("long-onset.toml", "brake_mu = 0.5\nbrake_onset_s = -1000.0");
    assert_one_line(
        &simulate_args(&long, &["--model", "3d"]),
        "bullet.brake_onset_s: must be in [-10, 10] s, got -1000",
    );
    let fast = onset("fast-onset.toml", "brake_mu = 2.0\nbrake_onset_s = -9.0");
    assert_one_line(
        &simulate_args(&fast, &[]),
        "the bullet was at 178.2 m/s when it began, more than the 100 m/s",
    );
    // 1.7 m/s + 9 s at 1 g: 90 m/s when the braking began, which a road vehicle can reach.
    let within = onset("within-onset.toml", "brake_mu = 1.0\nbrake_onset_s = -9.0");
    crate::common::run_ok(fender().arg("simulate").arg(&within));
}

#[test]
fn long_work_is_announced_on_a_stderr_that_is_not_a_terminal() {
    let dir = a2_dir();
    let case = edited_a2(dir.path(), "long.toml", |t| {
        format!("{t}\n[uncertainty]\n\"bullet.mass_kg\" = {{ dist = \"normal\", rel_sd = 0.02 }}\n")
    });
    let mut child = fender()
        .arg("uncertainty")
        .arg(&case)
        .args([
            "--model",
            "3d",
            "--samples",
            "8192",
            "--sensitivity-samples",
            "0",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut first = String::new();
    std::io::BufRead::read_line(&mut stderr, &mut first).unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        first.starts_with("uncertainty A2: 8192 runs × ") && first.contains("about"),
        "{first}"
    );
}
