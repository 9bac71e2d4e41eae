//! Benchmark: one diagnosis, every candidate fitted, of a 0.4 s recording at 5 kHz, and of the
//! real NHTSA 10146 test (EV5, 184 channels; skipped when ../shared is absent).

use criterion::{criterion_group, criterion_main, Criterion};
use fender::case::Case;
use fender::diagnose::diagnose_case;
use fender::synthetic::{random_scenario, write_case};

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary folder");
    let mut s = random_scenario(7, "sprung_mass");
    s.sample_dt_s = 2e-4;
    s.duration_s = 0.4 - s.pre_impact_s;
    let files = write_case(&s, 7, dir.path()).expect("case written");
    let case = Case::load(&files.case).expect("case loads");
    let mut group = c.benchmark_group("diagnose");
    group.sample_size(10);
    group.bench_function("0.4 s at 5 kHz, all candidates", |b| {
        b.iter(|| diagnose_case(&case).expect("diagnosis"))
    });
    let nhtsa =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/cases/nhtsa-10146.toml");
    match Case::load(&nhtsa) {
        Ok(case) if case.recording.as_ref().is_some_and(|r| r.file.exists()) => {
            group.bench_function("NHTSA 10146, whole diagnosis", |b| {
                b.iter(|| diagnose_case(&case).expect("diagnosis"))
            });
        }
        _ => eprintln!(
            "NHTSA 10146 bench skipped: ../shared/data/nhtsa-10146 is not beside the repository"
        ),
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
