//! Benchmark: one diagnosis, every candidate fitted, of a 0.4 s recording at 5 kHz.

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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
