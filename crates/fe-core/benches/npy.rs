//! Streaming `.npy` output: 100 s at 2 kHz of 57 channels is 11.4 million
//! values; this writes one channel of 200,000 samples (a 1.6 MB file),
//! a sample per call and the whole channel in one call (as `simulate
//! --format npy` does).

use criterion::{Criterion, criterion_group, criterion_main};
use fe_core::npy::NpyWriter;

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("fe-core-npy-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let samples: Vec<f64> = (0..200_000).map(|i| (i as f64 * 1e-3).sin()).collect();
    c.bench_function("npy_write_200k_samples", |b| {
        b.iter(|| {
            let mut w = NpyWriter::create(&dir.join("ch.npy"), 1).unwrap();
            for s in samples.chunks(1) {
                w.push(s).unwrap();
            }
            w.finish().unwrap();
        })
    });
    c.bench_function("npy_write_200k_samples_one_push", |b| {
        b.iter(|| fe_core::npy::write_npy(&dir.join("ch.npy"), &samples).unwrap())
    });
    std::fs::remove_dir_all(&dir).unwrap();
}

criterion_group!(benches, bench);
criterion_main!(benches);
