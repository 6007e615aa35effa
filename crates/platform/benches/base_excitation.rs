//! Cost of one base-excitation load evaluation (`−M R g̈` plus gravity and
//! the centripetal term) for a lumped model of 1 000 nodes (6 000 DOFs), and
//! of one relative-wind evaluation; both run every time step.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fe_core::{CscMatrix, DofMap, Excitation, ExcitationContext};
use platform::{BaseExcitation, Gravity, Harmonic, PlatformMotion, RelativeWind};

fn bench(c: &mut Criterion) {
    let nodes = 1000;
    let map = DofMap::new(nodes);
    let d: Vec<f64> = (0..6 * nodes).map(|i| 100.0 + i as f64).collect();
    let m = CscMatrix::diagonal(&d);
    let pos: Vec<[f64; 3]> = (0..nodes).map(|k| [0.0, 0.0, 0.004 * k as f64]).collect();
    let motion = PlatformMotion::harmonic(Harmonic::pitch_deg(2.0, 0.1))
        .with(Harmonic::surge(2.0, 0.1))
        .with(Harmonic::heave(0.3, 0.1));
    let b = BaseExcitation::new(&m, &map, &pos, [0.0, -80.0, 0.0], motion.clone())
        .and_then(|b| b.with_centripetal(true))
        .map(|b| b.with_gravity(Some(Gravity::default())))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut load = vec![0.0; 6 * nodes];
    let mut t = 0.0;
    c.bench_function("base_excitation_6000_dofs", |bch| {
        bch.iter(|| {
            t += 1e-3;
            load.fill(0.0);
            b.add_load(&ExcitationContext::at(t), &mut load)
                .unwrap_or(());
            black_box(load[2])
        })
    });
    let rw = RelativeWind::new(motion, 80.0).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("relative_wind", |bch| {
        bch.iter(|| black_box(rw.disturbance(black_box(3.3)).unwrap_or(f64::NAN)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
