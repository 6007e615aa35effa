//! Assembly and modal solve of a 3-D beam frame of ≥ 50,000 DOFs, 20 modes.
use criterion::{Criterion, criterion_group, criterion_main};
use fe_beam::{BeamMaterial, BeamSection, TimoshenkoBeam};
use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{Assembler, DofMap, Element, MatrixKind};

/// A space frame: an `n × n` grid of columns of height h, `levels` floors,
/// with beams along x and y at every floor; the base nodes are clamped.
fn frame(n: usize, levels: usize) -> (DofMap, Vec<TimoshenkoBeam>) {
    let id = |i: usize, j: usize, l: usize| (l * n + j) * n + i;
    let mut coords = vec![[0.0; 3]; n * n * (levels + 1)];
    for l in 0..=levels {
        for j in 0..n {
            for i in 0..n {
                coords[id(i, j, l)] = [i as f64 * 4.0, j as f64 * 4.0, l as f64 * 3.0];
            }
        }
    }
    let mat = BeamMaterial::steel();
    let sec = BeamSection::rectangle(0.3, 0.4, mat.poisson).unwrap_or(
        BeamSection::circle(0.2, 0.3).unwrap_or(BeamSection {
            area: 0.1,
            iy: 1e-3,
            iz: 1e-3,
            j: 2e-3,
            ky: 0.85,
            kz: 0.85,
        }),
    );
    let mut beams = Vec::new();
    let mut push = |a: usize, b: usize| {
        if let Ok(e) = TimoshenkoBeam::new(
            beams.len() as u64,
            [a, b],
            coords[a],
            coords[b],
            sec,
            mat,
            None,
        ) {
            beams.push(e);
        }
    };
    for l in 0..levels {
        for j in 0..n {
            for i in 0..n {
                push(id(i, j, l), id(i, j, l + 1));
            }
        }
    }
    for l in 1..=levels {
        for j in 0..n {
            for i in 0..n {
                if i + 1 < n {
                    push(id(i, j, l), id(i + 1, j, l));
                }
                if j + 1 < n {
                    push(id(i, j, l), id(i, j + 1, l));
                }
            }
        }
    }
    let mut dofs = DofMap::new(coords.len());
    for j in 0..n {
        for i in 0..n {
            let _ = dofs.fix_node(id(i, j, 0));
        }
    }
    dofs.renumber();
    (dofs, beams)
}

fn bench(c: &mut Criterion) {
    let (dofs, beams) = frame(30, 10); // 30·30·10 free nodes = 54,000 DOFs
    let elems: Vec<&dyn Element> = beams.iter().map(|b| b as &dyn Element).collect();
    let mut g = c.benchmark_group("beam_frame_54k_dofs");
    g.sample_size(10);
    g.bench_function("pattern+assembly K,M", |b| {
        b.iter(|| {
            let asm = Assembler::new(&dofs, &elems).ok();
            asm.map(|a| {
                (
                    a.assemble(&elems, MatrixKind::Stiffness).ok(),
                    a.assemble(&elems, MatrixKind::Mass).ok(),
                )
            })
        })
    });
    let asm = Assembler::new(&dofs, &elems).ok();
    if let Some(asm) = asm {
        let k = asm.assemble(&elems, MatrixKind::Stiffness).ok();
        let m = asm.assemble(&elems, MatrixKind::Mass).ok();
        if let (Some(k), Some(m)) = (k, m) {
            g.bench_function("modal 20 modes", |b| {
                b.iter(|| solve_modes(&k, &m, &ModalOptions::with_modes(20)).ok())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
