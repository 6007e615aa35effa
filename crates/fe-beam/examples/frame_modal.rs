//! Modal analysis of a clamped 3-D beam frame (the benchmark model), with a
//! timing breakdown: `cargo run --release -p fe-beam --example frame_modal -- [n] [levels] [modes]`.
use std::time::Instant;

use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{Assembler, Element, MatrixKind};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let n = args.first().copied().unwrap_or(30);
    let levels = args.get(1).copied().unwrap_or(10);
    let modes = args.get(2).copied().unwrap_or(20);
    let t0 = Instant::now();
    let (dofs, beams) = fe_beam::problems::frame(n, levels)?;
    let elems: Vec<&dyn Element> = beams.iter().map(|b| b as &dyn Element).collect();
    let asm = Assembler::new(&dofs, &elems)?;
    let t1 = Instant::now();
    let k = asm.assemble(&elems, MatrixKind::Stiffness)?;
    let m = asm.assemble(&elems, MatrixKind::Mass)?;
    let t2 = Instant::now();
    let r = solve_modes(&k, &m, &ModalOptions::with_modes(modes))?;
    let t3 = Instant::now();
    println!(
        "{} DOFs, {} elements, nnz {}: pattern {:.3} s, values {:.3} s, modal {:.3} s; stats {:?}",
        dofs.n_free(),
        beams.len(),
        k.nnz(),
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        (t3 - t2).as_secs_f64(),
        r.stats
    );
    println!(
        "f (Hz): {:?}",
        r.frequencies_hz()
            .iter()
            .map(|f| (f * 1000.0).round() / 1000.0)
            .collect::<Vec<_>>()
    );
    Ok(())
}
