//! Parse speed: a generated S8R plate with ~100k nodes, built in memory.
//!
//! `cargo bench -p fe-io --bench parse`

use std::fmt::Write as _;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

/// An `nx × ny` S8R plate (serendipity nodes: (2nx+1)(2ny+1) − nx·ny).
fn plate_text(nx: usize, ny: usize) -> (String, usize) {
    let mut s = String::new();
    s.push_str("*NODE, NSET=ALL\n");
    let mut id = vec![0usize; (2 * nx + 1) * (2 * ny + 1)];
    let mut n = 0;
    for j in 0..=2 * ny {
        for i in 0..=2 * nx {
            if i % 2 == 1 && j % 2 == 1 {
                continue;
            }
            n += 1;
            id[j * (2 * nx + 1) + i] = n;
            let _ = writeln!(s, "{n}, {}, {}, 0.0", i as f64 * 0.01, j as f64 * 0.01);
        }
    }
    s.push_str("*ELEMENT, TYPE=S8R, ELSET=PLATE\n");
    let at = |i: usize, j: usize| id[j * (2 * nx + 1) + i];
    let mut e = 0;
    for ey in 0..ny {
        for ex in 0..nx {
            let (i, j) = (2 * ex, 2 * ey);
            e += 1;
            let _ = writeln!(
                s,
                "{e}, {}, {}, {}, {},\n{}, {}, {}, {}",
                at(i, j),
                at(i + 2, j),
                at(i + 2, j + 2),
                at(i, j + 2),
                at(i + 1, j),
                at(i + 2, j + 1),
                at(i + 1, j + 2),
                at(i, j + 1)
            );
        }
    }
    s.push_str("*NSET, NSET=EDGE, GENERATE\n1, 100, 1\n");
    s.push_str("*MATERIAL, NAME=STEEL\n*ELASTIC\n210e9, 0.3\n*DENSITY\n7850\n");
    s.push_str("*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n");
    s.push_str("*BOUNDARY\nEDGE, 1, 6\n*STEP\n*FREQUENCY\n20\n*END STEP\n");
    (s, n)
}

fn bench(c: &mut Criterion) {
    let (text, n) = plate_text(180, 180);
    eprintln!(
        "generated plate: {n} nodes, {} elements, {} bytes",
        180 * 180,
        text.len()
    );
    let mut g = c.benchmark_group("parse_inp");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(4));
    g.bench_function(format!("s8r_plate_{n}_nodes"), |b| {
        b.iter(|| {
            let r = fe_io::parse_inp(black_box(&text), "bench.inp");
            assert!(r.is_ok());
            r
        })
    });
    let mesh = fe_io::parse_inp(&text, "bench.inp").map(|r| r.mesh);
    if let Ok(mesh) = mesh {
        g.bench_function("write_inp_string", |b| {
            b.iter(|| fe_io::inp_string(black_box(&mesh)))
        });
        let field = fe_io::NodalField::from_dofs("mode_1", vec![1e-3; 6 * mesh.nodes.len()]);
        g.bench_function("vtu_string_one_field", |b| {
            b.iter(|| fe_io::vtu_string(black_box(&mesh), std::slice::from_ref(&field)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
