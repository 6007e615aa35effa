//! Criterion benchmarks of the clamped ring-gear rim (R = 0.75 m,
//! L = 0.3 m, t = 0.04 m): one element's K and M, all element matrices and
//! the assembly of the 192 × 24 mesh (≈ 83k free DOFs), and the complete
//! modal analysis (20 modes) of the 48 × 6 mesh. With
//! `FE_SHELL_BENCH_FULL=1` also the complete modal analyses of the 96 × 12
//! and 192 × 24 meshes (the latter ≈ 25–40 s per run, dominated by
//! `fe_core::modal::solve_modes`, so ≥ 10 samples take minutes). The
//! side-by-side timing with CalculiX is
//! `cargo run --release -p fe-shell --example rim_performance -- --ccx`.
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fe_core::{Dof, DofMap};
use fe_shell::generators::{ShellProps, cylinder};
use fe_shell::model::{assemble, element_matrices, fix_set, modal_analysis};
use fe_shell::{BlockSelection, elements_from_mesh};

fn props() -> ShellProps {
    ShellProps {
        thickness: 0.04,
        ..ShellProps::default()
    }
}

fn bench(c: &mut Criterion) {
    let mesh = cylinder(0.75, 0.3, 192, 24, &props()).unwrap();
    let els = elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap();
    let mut dofs = DofMap::new(mesh.nodes.len());
    fix_set(&mut dofs, &mesh, "CLAMPED", &Dof::ALL).unwrap();
    dofs.renumber();
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);

    let mut g = c.benchmark_group("rim");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.bench_function("element K (1 element)", |b| {
        b.iter(|| black_box(els[0].stiffness_matrix()))
    });
    g.bench_function("element M (1 element)", |b| {
        b.iter(|| black_box(els[0].mass_matrix()))
    });
    g.bench_function("directors + elements 192x24", |b| {
        b.iter(|| black_box(elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap()))
    });
    g.bench_function("element matrices 192x24 (all threads)", |b| {
        b.iter(|| black_box(element_matrices(&els, threads)))
    });
    g.bench_function("element matrices + assembly 192x24", |b| {
        b.iter(|| black_box(assemble(&els, &dofs, threads).unwrap()))
    });
    let full = std::env::var_os("FE_SHELL_BENCH_FULL").is_some();
    let sizes: &[(usize, usize)] = if full {
        &[(48, 6), (96, 12), (192, 24)]
    } else {
        &[(48, 6)]
    };
    for &(nc, na) in sizes {
        let m = cylinder(0.75, 0.3, nc, na, &props()).unwrap();
        g.bench_function(format!("modal 20 modes {nc}x{na}"), |b| {
            b.iter(|| {
                black_box(
                    modal_analysis(&m, &["CLAMPED"], 20, Default::default(), threads).unwrap(),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
