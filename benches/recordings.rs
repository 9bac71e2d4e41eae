//! Reading and filtering the whole shared NHTSA 10146 test: the header and its 184 channel
//! files (185 files), each channel CFC 60-filtered; the target is 1 s or less. Also the
//! shipped case's load (176 channels read, combined and filtered). Skips with a message when
//! ../shared is absent.

use criterion::{criterion_group, criterion_main, Criterion};
use fender_core::recording::{cfc_filter, Cfc};
use fender_core::recording::{ev5, load_recording};
use fender_core::Case;
use fender_core::Inputs;
use rayon::prelude::*;
use std::path::Path;

/// Reads the header and every channel file it declares that exists, and filters each channel;
/// returns the number of channels.
fn read_and_filter_all(header: &Path) -> usize {
    let header = ev5::read_header(&Inputs::new(), header).expect("header");
    let present: Vec<_> = header
        .channels
        .iter()
        .filter(|c| ev5::channel_file(&header.path, c.source.number).exists())
        .collect();
    present
        .par_iter()
        .map(|c| {
            let data = ev5::read_channel(&Inputs::new(), &header, &c.source).expect("channel");
            cfc_filter(&data.values, data.dt_s, Cfc::C60).len().min(1)
        })
        .sum()
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = root.join("../shared/data/nhtsa-10146/v10146.EV5");
    if !header.exists() {
        println!("skipping: ../shared not found (NHTSA 10146 data)");
        return;
    }
    assert_eq!(read_and_filter_all(&header), 184, "every channel file read");
    c.bench_function("nhtsa_10146 read + CFC60 all 185 files", |b| {
        b.iter(|| read_and_filter_all(&header))
    });
    let case =
        Case::load(&Inputs::new(), &root.join("models/cases/nhtsa-10146.toml")).expect("case");
    let spec = case.recording.clone().expect("recording");
    c.bench_function("nhtsa_10146 case load (176 channels)", |b| {
        b.iter(|| {
            load_recording(&Inputs::new(), &spec)
                .expect("load")
                .trace
                .len()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
