//! Assembly and modal solve of a 3-D beam frame of ≥ 50,000 DOFs, 20 modes.
use criterion::{Criterion, criterion_group, criterion_main};
use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{Assembler, Element, MatrixKind};

fn bench(c: &mut Criterion) {
    let (dofs, beams) = fe_beam::problems::frame(30, 10).expect("frame"); // 30·30·10 free nodes = 54,000 DOFs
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
