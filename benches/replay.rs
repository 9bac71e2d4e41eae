//! Overhead of rerun logging: a run with `--rrd` must take no more than 2× the
//! unlogged run. Each model is benchmarked unlogged and logged (run + replay + .rrd written to a
//! file). The 3-D model joins with one more entry in `MODELS`.

use criterion::{criterion_group, criterion_main, Criterion};
use fender_core::law::BumperLaw;
use fender_core::model::replay_1d;
use fender_core::model::{simulate, Collision, SimOptions};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Replay;
use fender_core::Trace;
use fender_viz::encode_runs;
use fender_viz::RunView;
use fender_world::{simulate_3d, Crash3d, Options3d, OrientationRule};
use std::hint::black_box;
use std::path::Path;

/// What a model run hands to the logger.
struct Outcome {
    trace: Trace,
    replay: Replay,
}

/// Runs a model on a case with its law.
type ModelRun = fn(&Case, &BumperLaw) -> Outcome;

fn run_1d(case: &Case, law: &BumperLaw) -> Outcome {
    let collision = Collision::from_case(case);
    let sim = simulate(&collision, law, &SimOptions::default()).unwrap();
    let replay = replay_1d(&sim, &collision);
    Outcome {
        trace: sim.trace,
        replay,
    }
}

fn run_3d(case: &Case, law: &BumperLaw) -> Outcome {
    let crash = Crash3d::from_case(&Inputs::new(), case).unwrap();
    let rule = OrientationRule::for_case(&Inputs::new(), case).unwrap();
    let sim = simulate_3d(&crash, law, &rule, &Options3d::default()).unwrap();
    let (trace, replay) = sim.trace.zip(sim.replay).expect("captured in full");
    Outcome { trace, replay }
}

/// The models to compare.
const MODELS: &[(&str, ModelRun)] = &[("1d", run_1d), ("3d", run_3d)];

fn logging_overhead(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/cases/A2.toml");
    let case = Case::load(&Inputs::new(), &path).unwrap();
    let law = case.law_with(&Inputs::new(), None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("A2.rrd");
    let mut group = c.benchmark_group("replay_A2");
    for (name, run) in MODELS {
        group.bench_function(format!("{name}/unlogged"), |b| {
            b.iter(|| black_box(run(&case, &law)))
        });
        group.bench_function(format!("{name}/logged"), |b| {
            b.iter(|| {
                let outcome = run(&case, &law);
                let view = RunView::new(&case.name, &outcome.trace)
                    .with_replay(&outcome.replay)
                    .with_law(&law);
                std::fs::write(&out, encode_runs(&[view]).unwrap()).unwrap();
            })
        });
        // The same without the file: what encoding costs apart from the disk.
        group.bench_function(format!("{name}/encoded_in_memory"), |b| {
            b.iter(|| {
                let outcome = run(&case, &law);
                let view = RunView::new(&case.name, &outcome.trace)
                    .with_replay(&outcome.replay)
                    .with_law(&law);
                black_box(encode_runs(&[view]).unwrap())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, logging_overhead);
criterion_main!(benches);
