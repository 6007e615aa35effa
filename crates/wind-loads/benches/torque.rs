//! Cost of one aerodynamic-torque evaluation with every source on
//! (100-line turbulence, wind shear, tower shadow, a harmonic platform
//! disturbance): it runs once per time step.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use wind_loads::{AeroTorque, HarmonicWind, Turbine, Turbulence, TurbulenceParams};

fn bench(c: &mut Criterion) {
    let model = AeroTorque::new(Turbine::paper_1p5mw())
        .and_then(|m| {
            Ok(m.with_wind(Turbulence::new(TurbulenceParams::default())?)
                .with_shear(true)
                .with_shadow(true)
                .with_disturbance(HarmonicWind {
                    amplitude_m_s: 1.755,
                    frequency_hz: 0.1,
                    phase_rad: 0.0,
                }))
        })
        .unwrap_or_else(|e| panic!("model: {e}"));
    let mut t = 0.0;
    c.bench_function("torque_all_sources", |b| {
        b.iter(|| {
            t += 1e-3;
            black_box(model.torque(black_box(t), None).unwrap_or(f64::NAN))
        })
    });
    let plain = AeroTorque::new(Turbine::paper_1p5mw()).unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("torque_uniform_wind", |b| {
        b.iter(|| black_box(plain.torque(black_box(1.0), None).unwrap_or(f64::NAN)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
