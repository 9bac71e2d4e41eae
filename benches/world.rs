//! 3-D model speed: one crash of 0.3 s, whole run (target: ≤ 15 ms of CPU), the same crash at
//! other crash steps (the dt study), and a 21-offset orientation sweep on all cores against the
//! same sweep on one thread. Before criterion's wall-clock figures, the CPU time per run is
//! printed (this thread's user + system time over 20 runs, from /proc/thread-self/stat).

use criterion::{criterion_group, criterion_main, Criterion};
use fender_core::Case;
use fender_core::Inputs;
use fender_world::{run_sweep, sweep_grid};
use fender_world::{simulate_3d, Crash3d, Options3d, OrientationRule, Suspension};
use std::path::Path;
use std::time::Duration;

fn case() -> Case {
    Case::load(
        &Inputs::new(),
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("models/cases/A2.toml"),
    )
    .unwrap()
}

/// CPU time of this thread so far, ms (Linux; `None` elsewhere).
fn thread_cpu_ms() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks * 10.0)
}

fn crash(c: &mut Criterion) {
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
            if let Some(start) = thread_cpu_ms() {
                let mut sim = run();
                for _ in 1..runs {
                    sim = run();
                }
                let cpu = thread_cpu_ms().unwrap_or(start) - start;
                println!(
                    "A2 0.3 s {name}, step {:.1} ms: {:.1} ms CPU per run ({} crash + {} coarse steps)",
                    step_s * 1e3,
                    cpu / runs as f64,
                    sim.steps[0],
                    sim.steps[1]
                );
            }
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
