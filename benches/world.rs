//! 3-D model speed, as a user pays it and inside the model.
//!
//! First the whole command (printed before criterion's figures): `fender simulate A2 --model 3d
//! --json OUT` against the 1-D command and `fender --version` (the process start), each run 7
//! times round-robin as a child process, the CPU of each child read from `wait4` (user + system,
//! every thread, microseconds); the medians, ranges and differences are printed with the load
//! average. Then the inner figure: `simulate_3d` alone, this thread's CPU clock, and criterion's
//! wall-clock groups (one crash of 0.3 s at three crash steps, a 21-offset orientation sweep on
//! all cores against one thread).

use criterion::{criterion_group, criterion_main, Criterion};
use fender_core::Case;
use fender_core::Inputs;
use fender_world::{run_sweep, sweep_grid};
use fender_world::{simulate_3d, Crash3d, Options3d, OrientationRule, Suspension};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn case() -> Case {
    Case::load(
        &Inputs::new(),
        &Path::new(ROOT).join("models/cases/A2.toml"),
    )
    .unwrap()
}

/// CPU time (user + system, every thread) of one run of the `fender` binary with `args`, ms.
/// The child is reaped by `wait4`, which also gives its CPU time (`Child::wait` does not).
#[allow(unsafe_code, clippy::zombie_processes)]
fn command_cpu_ms(args: &[&str]) -> f64 {
    let child = Command::new(env!("CARGO_BIN_EXE_fender"))
        .args(args)
        .current_dir(ROOT)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the fender binary runs");
    let pid = libc::pid_t::try_from(child.id()).expect("a process id");
    let mut status = 0;
    // SAFETY: `rusage` is plain old data, and `wait4` fills it and `status` for the child
    // spawned above, which nothing else waits for.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4 reaps the child");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "fender {args:?} failed"
    );
    let ms = |t: libc::timeval| t.tv_sec as f64 * 1e3 + t.tv_usec as f64 * 1e-3;
    ms(usage.ru_utime) + ms(usage.ru_stime)
}

/// This thread's CPU time so far, ms (user + system, nanosecond clock).
#[allow(unsafe_code)]
fn thread_cpu_ms() -> f64 {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `clock_gettime` writes one `timespec`, which outlives the call.
    let done = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(done, 0, "the thread CPU clock is readable");
    now.tv_sec as f64 * 1e3 + now.tv_nsec as f64 * 1e-6
}

/// The median, minimum and maximum of `values`.
fn spread(values: &mut [f64]) -> (f64, f64, f64) {
    values.sort_by(f64::total_cmp);
    (
        values[values.len() / 2],
        values[0],
        values[values.len() - 1],
    )
}

/// The whole commands' CPU, as users pay it: medians of 7 round-robin runs.
fn whole_command() {
    let out = tempfile::tempdir().unwrap();
    let json = out.path().join("out.json");
    let json = json.to_str().unwrap();
    let commands: [(&str, Vec<&str>); 3] = [
        ("fender --version (process start)", vec!["--version"]),
        (
            "fender simulate A2 --json (1-D)",
            vec!["simulate", "models/cases/A2.toml", "--json", json],
        ),
        (
            "fender simulate A2 --model 3d --json",
            vec![
                "simulate",
                "models/cases/A2.toml",
                "--model",
                "3d",
                "--json",
                json,
            ],
        ),
    ];
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "whole command, CPU of every thread (wait4), 7 runs round-robin; load {}",
        load().trim()
    );
    let mut cpu = vec![Vec::new(); commands.len()];
    for _ in 0..7 {
        for (runs, (_, args)) in cpu.iter_mut().zip(&commands) {
            runs.push(command_cpu_ms(args));
        }
    }
    let mut medians = Vec::new();
    for (runs, (name, _)) in cpu.iter_mut().zip(&commands) {
        let (median, low, high) = spread(runs);
        println!("  {name}: median {median:.2} ms (range {low:.2}-{high:.2})");
        medians.push(median);
    }
    println!(
        "  3-D beyond process start: {:.2} ms; 3-D beyond the 1-D command: {:.2} ms (load after {})",
        medians[2] - medians[0],
        medians[2] - medians[1],
        load().trim()
    );
}

fn crash(c: &mut Criterion) {
    whole_command();
    let case = case();
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let crash = Crash3d::from_case(&Inputs::new(), &case).unwrap();
    for (name, suspension) in [
        ("sprung", Suspension::Sprung),
        ("locked", Suspension::Locked),
    ] {
        for step_s in [1e-4, 2e-4, 4e-4] {
            let mut options = Options3d {
                duration_s: Some(0.3),
                ..Options3d::default()
            };
            options.world.suspension = suspension;
            options.world.step_s = step_s;
            let run =
                || simulate_3d(&crash, &law, &OrientationRule::AreaScaling, &options).unwrap();
            let runs = 20;
            let start = thread_cpu_ms();
            let mut sim = run();
            for _ in 1..runs {
                sim = run();
            }
            println!(
                "inner, simulate_3d only: A2 0.3 s {name}, step {:.1} ms: {:.2} ms CPU per run \
                 ({} crash + {} coarse steps)",
                step_s * 1e3,
                (thread_cpu_ms() - start) / runs as f64,
                sim.steps[0],
                sim.steps[1]
            );
            c.bench_function(&format!("3d_crash_0.3s_{name}_step_{step_s}"), |b| {
                b.iter(run)
            });
        }
    }
}

fn sweep(c: &mut Criterion) {
    let case = case();
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let crash = Crash3d::from_case(&Inputs::new(), &case).unwrap();
    let options = Options3d::default();
    let vertical: Vec<f64> = (0..21).map(|i| -0.05 + 0.005 * i as f64).collect();
    let run = || {
        run_sweep(
            &crash,
            &law,
            &OrientationRule::AreaScaling,
            &options,
            &sweep_grid(&vertical, &[0.0]),
            false,
            &|| {},
        )
    };
    let mut group = c.benchmark_group("3d_sweep_21_offsets");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    println!("rayon threads: {}", rayon::current_num_threads());
    group.bench_function("all_cores", |b| b.iter(run));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.bench_function("one_thread", |b| b.iter(|| one.install(run)));
    group.finish();
}

criterion_group!(benches, crash, sweep);
criterion_main!(benches);
