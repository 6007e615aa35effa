//! Break the modal solve of the 192 × 24 clamped rim into fe-core's
//! primitives (symbolic analysis, numeric Cholesky of K − σM, one solve,
//! Sturm LDLᵀ) to show where `solve_modes` spends its time.
//!
//! `cargo run --release -p fe-shell --example solve_breakdown [-- NC NA]`
use std::time::Instant;

use fe_core::linalg::{SparseCholesky, sturm_count};
use fe_shell::generators::{ShellProps, cylinder};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (nc, na) = (
        args.first().copied().unwrap_or(192),
        args.get(1).copied().unwrap_or(24),
    );
    let p = ShellProps {
        thickness: 0.04,
        ..ShellProps::default()
    };
    let mesh = cylinder(0.75, 0.3, nc, na, &p)?;
    let els = fe_shell::elements_from_mesh(&mesh, fe_shell::BlockSelection::AllShells)?;
    let mut dofs = fe_core::DofMap::new(mesh.nodes.len());
    fe_shell::model::fix_set(&mut dofs, &mesh, "CLAMPED", &fe_core::Dof::ALL)?;
    dofs.renumber();
    let a = fe_shell::model::assemble(&els, &dofs, 2)?;
    let n = a.k.nrows();
    let dk: f64 = (0..n).map(|i| diag(&a.k, i)).sum::<f64>() / n as f64;
    let dm: f64 = (0..n).map(|i| diag(&a.m, i)).sum::<f64>() / n as f64;
    let sigma = -1e-6 * dk / dm;
    let shifted = a.k.lin_comb(1.0, &a.m, -sigma)?;
    let t = Instant::now();
    let mut ch = SparseCholesky::analyze(&shifted)?;
    let t_sym = t.elapsed().as_secs_f64();
    let t = Instant::now();
    ch.factor(&shifted, "K - sigma M")?;
    let t_num = t.elapsed().as_secs_f64();
    let mut x = vec![1.0; n];
    let t = Instant::now();
    for _ in 0..10 {
        ch.solve_vec(&mut x)?;
    }
    let t_solve = t.elapsed().as_secs_f64() / 10.0;
    // one block solve of 16 right-hand sides vs 16 single solves
    let nrhs = 16;
    let mut blk = vec![1.0; n * nrhs];
    let t = Instant::now();
    ch.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut blk, n, nrhs));
    let t_block = t.elapsed().as_secs_f64();
    println!(
        "block solve of {nrhs} RHS {t_block:.3} s ({:.4} s per RHS) vs single solve {t_solve:.4} s",
        t_block / nrhs as f64
    );
    let t = Instant::now();
    let c = sturm_count(&a.k, &a.m, (2.0 * std::f64::consts::PI * 1000.0f64).powi(2))?;
    let t_sturm = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let asym = a.k.asymmetry() + a.m.asymmetry();
    let t_asym = t.elapsed().as_secs_f64();
    let mut y = vec![0.0; n];
    let t = Instant::now();
    for _ in 0..10 {
        a.m.matvec(&x, &mut y);
    }
    let t_mv = t.elapsed().as_secs_f64() / 10.0;
    let t = Instant::now();
    let _ = a.k.lin_comb(1.0, &a.m, -sigma)?;
    let t_lc = t.elapsed().as_secs_f64();
    println!(
        "asymmetry(K)+asymmetry(M) {t_asym:.3} s ({asym:.1e}); one M·x {t_mv:.4} s; lin_comb {t_lc:.3} s"
    );
    for (label, opts) in [
        ("default", fe_core::modal::ModalOptions::with_modes(20)),
        (
            "no Sturm",
            fe_core::modal::ModalOptions {
                sturm_check: false,
                ..fe_core::modal::ModalOptions::with_modes(20)
            },
        ),
    ] {
        let t = Instant::now();
        let r = fe_core::modal::solve_modes(&a.k, &a.m, &opts)?;
        println!(
            "solve_modes ({label}): {:.3} s, {:?}",
            t.elapsed().as_secs_f64(),
            r.stats
        );
    }
    println!(
        "{nc}x{na}: n = {n}, nnz(K) = {}, nnz(L) = {}; symbolic {t_sym:.3} s, numeric LLT {t_num:.3} s, one solve {:.4} s, Sturm LDLT (incl. its own analysis) {t_sturm:.3} s (count below 1 kHz: {c})",
        a.k.nnz(),
        ch.nnz_l(),
        t_solve
    );
    Ok(())
}

fn diag(m: &fe_core::CscMatrix, i: usize) -> f64 {
    let (cp, ri, v) = (m.col_ptr(), m.row_idx(), m.values());
    (cp[i]..cp[i + 1])
        .find(|&p| ri[p] == i)
        .map(|p| v[p])
        .unwrap_or(0.0)
}
