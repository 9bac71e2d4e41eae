//! Wall time of the whole `fender uncertainty` command (process start to exit), the way a user
//! meets it. Targets: 10,000 1-D samples of A2 in ≤ 1 s, 200 3-D samples in ≤ 20 s,
//! on the 2-core machine. Prints the timings; run with `cargo bench --bench uncertainty`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A2 in simulate mode with its masses, impact speed and restitution uncertain.
fn simulate_case(dir: &Path) -> PathBuf {
    let path = dir.join("A2_simulate_uncertainty.toml");
    let text = format!(
        "name = \"A2\"\n[bullet]\nmass_kg = 2453.0\nimpact_speed_mps = 1.7\n[target]\nmass_kg = 977.0\n\
         [bumper_system]\ncurve = \"{}\"\nrestitution = 0.54\n[uncertainty]\n\
         \"bullet.mass_kg\" = {{ dist = \"normal\", rel_sd = 0.02 }}\n\
         \"target.mass_kg\" = {{ dist = \"normal\", rel_sd = 0.02 }}\n\
         \"bullet.impact_speed_mps\" = {{ dist = \"triangular\", low = 1.5, high = 1.9 }}\n\
         \"bumper_system.restitution\" = {{ dist = \"normal\", sd = 0.03, low = 0.3, high = 0.8 }}\n",
        repo().join("models/systems/A_qs.csv").display()
    );
    std::fs::write(&path, text).expect("writes the bench case");
    path
}

/// Runs the command `repeats` times and prints the fastest and the median wall time.
fn time(label: &str, args: &[&str], repeats: usize) {
    let mut seconds: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            let out = Command::new(env!("CARGO_BIN_EXE_fender"))
                .args(args)
                .output()
                .expect("fender starts");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            start.elapsed().as_secs_f64()
        })
        .collect();
    seconds.sort_by(f64::total_cmp);
    println!(
        "{label}: min {:.3} s, median {:.3} s over {repeats} runs",
        seconds[0],
        seconds[repeats / 2]
    );
}

fn main() {
    let dir = std::env::temp_dir().join(format!("fender-uncertainty-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("creates the bench folder");
    let paper = repo().join("models/cases/A2_uncertainty.toml");
    let paper = paper.to_str().expect("UTF-8 path");
    let simulate = simulate_case(&dir);
    let simulate = simulate.to_str().expect("UTF-8 path");
    let json = dir.join("out.json");
    let json = json.to_str().expect("UTF-8 path");
    let reconstruct_a2 = [
        "uncertainty",
        paper,
        "--max-deformation",
        "0.069",
        "--samples",
        "10000",
    ];
    time(
        "1d reconstruct A2, 10000 samples + 1024x6 sensitivity runs",
        &[&reconstruct_a2[..], &["--json", json]].concat(),
        5,
    );
    time(
        "1d reconstruct A2, 10000 samples, no sensitivity",
        &[&reconstruct_a2[..], &["--sensitivity-samples", "0"]].concat(),
        5,
    );
    time(
        "1d simulate A2 (4 case keys), 10000 samples + 1024x6 sensitivity runs",
        &["uncertainty", simulate, "--samples", "10000"],
        5,
    );
    time(
        "3d simulate A2 (4 case keys), 200 samples, no sensitivity",
        &[
            "uncertainty",
            simulate,
            "--model",
            "3d",
            "--samples",
            "200",
            "--sensitivity-samples",
            "0",
        ],
        1,
    );
    time(
        "3d simulate A2 (4 case keys), 200 samples + 32x6 sensitivity runs",
        &["uncertainty", simulate, "--model", "3d", "--samples", "200"],
        1,
    );
    let _ = std::fs::remove_dir_all(&dir);
}
