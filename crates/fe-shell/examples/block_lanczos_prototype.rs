//! PROTOTYPE for the fe-core lead (not fe-shell API): a block shift-invert
//! Lanczos (block size `p`, full re-orthogonalisation, no restart) for the
//! 20 lowest modes of the 192 × 24 clamped rim, to measure what block solves
//! and block `M·X` products buy compared with `fe_core::modal::solve_modes`.
//! It reuses fe-core's `SparseCholesky` (block `solve_in_place`) and faer's
//! dense products; the result is compared with `solve_modes`.
//!
//! `cargo run --release -p fe-shell --example block_lanczos_prototype [-- NC NA P STEPS]`
use std::time::Instant;

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par, Side};
use fe_core::linalg::SparseCholesky;
use fe_core::{CscMatrix, Dof, DofMap};
use fe_shell::generators::{ShellProps, cylinder};

/// Y = A X for a column-major n×p block (A read once).
fn block_matvec(a: &CscMatrix, x: &Mat<f64>) -> Mat<f64> {
    let (n, p) = (x.nrows(), x.ncols());
    // row-major copy of X so that the p values of a row are contiguous
    let mut xr = vec![0.0; n * p];
    for c in 0..p {
        for i in 0..n {
            xr[i * p + c] = x[(i, c)];
        }
    }
    let mut yr = vec![0.0; n * p];
    let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.values());
    for j in 0..n {
        let xj = &xr[j * p..j * p + p];
        for k in cp[j]..cp[j + 1] {
            let (r, val) = (ri[k], v[k]);
            let y = &mut yr[r * p..r * p + p];
            for c in 0..p {
                y[c] += val * xj[c];
            }
        }
    }
    Mat::from_fn(n, p, |i, c| yr[i * p + c])
}

/// M-orthonormalise the columns of `w` (CholQR twice); returns (W, M W) or None on breakdown.
fn m_orthonormalize(w: Mat<f64>, m: &CscMatrix) -> Option<(Mat<f64>, Mat<f64>)> {
    let mut w = w;
    let mut mw = block_matvec(m, &w);
    for _ in 0..2 {
        let g = w.transpose() * &mw;
        let g = Mat::from_fn(g.nrows(), g.ncols(), |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
        let llt = g.llt(Side::Lower).ok()?;
        let l = llt.L();
        let mut wt = w.transpose().to_owned();
        l.solve_lower_triangular_in_place(wt.as_mut());
        w = wt.transpose().to_owned();
        let mut mwt = mw.transpose().to_owned();
        l.solve_lower_triangular_in_place(mwt.as_mut());
        mw = mwt.transpose().to_owned();
    }
    Some((w, mw))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let nc = a.first().copied().unwrap_or(192);
    let na = a.get(1).copied().unwrap_or(24);
    let p = a.get(2).copied().unwrap_or(12);
    let steps = a.get(3).copied().unwrap_or(10);
    let modes = 20;
    let props = ShellProps {
        thickness: 0.04,
        ..ShellProps::default()
    };
    let mesh = cylinder(0.75, 0.3, nc, na, &props)?;
    let t0 = Instant::now();
    let els = fe_shell::elements_from_mesh(&mesh, fe_shell::BlockSelection::AllShells)?;
    let mut dofs = DofMap::new(mesh.nodes.len());
    fe_shell::model::fix_set(&mut dofs, &mesh, "CLAMPED", &Dof::ALL)?;
    dofs.renumber();
    let asm = fe_shell::model::assemble(&els, &dofs, 2)?;
    let t_asm = t0.elapsed().as_secs_f64();
    let (k, m) = (&asm.k, &asm.m);
    let n = k.nrows();

    let t1 = Instant::now();
    let dk: f64 = k.diag().iter().map(|v| v.abs()).sum();
    let dm: f64 = m.diag().iter().map(|v| v.abs()).sum();
    let sigma = -1e-6 * dk / dm;
    let shifted = k.lin_comb(1.0, m, -sigma)?;
    let chol = SparseCholesky::new(&shifted, "K - sigma M")?;
    let t_fact = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let mut seed = 0x1234_5678_9abc_def0u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let v0 = Mat::from_fn(n, p, |_, _| rnd());
    let (v0, mv0) = m_orthonormalize(v0, m).ok_or("start block")?;
    let cap = p * (steps + 1);
    let mut q = Mat::<f64>::zeros(n, cap);
    let mut mq = Mat::<f64>::zeros(n, cap);
    let mut z = Mat::<f64>::zeros(n, cap); // Op applied to each basis block
    q.as_mut().subcols_mut(0, p).copy_from(v0.as_ref());
    mq.as_mut().subcols_mut(0, p).copy_from(mv0.as_ref());
    let mut cur = p;
    let mut t_solve = 0.0;
    for j in 0..=steps {
        // W = (K − σM)⁻¹ M V_j (block solve)
        let ts = Instant::now();
        let mut w = mq.as_ref().subcols(j * p, p).to_owned();
        chol.solve_in_place(w.as_mut());
        t_solve += ts.elapsed().as_secs_f64();
        z.as_mut().subcols_mut(j * p, p).copy_from(w.as_ref());
        if j == steps {
            break;
        }
        // full re-orthogonalisation, block classical Gram–Schmidt twice
        for _ in 0..2 {
            let c = mq.as_ref().subcols(0, cur).transpose() * &w;
            matmul(
                w.as_mut(),
                Accum::Add,
                q.as_ref().subcols(0, cur),
                c.as_ref(),
                -1.0,
                Par::Seq,
            );
        }
        let Some((w, mw)) = m_orthonormalize(w, m) else {
            break;
        };
        q.as_mut().subcols_mut(cur, p).copy_from(w.as_ref());
        mq.as_mut().subcols_mut(cur, p).copy_from(mw.as_ref());
        cur += p;
    }
    // Rayleigh–Ritz: T = (MQ)ᵀ Z
    let t = mq.as_ref().subcols(0, cur).transpose() * z.as_ref().subcols(0, cur);
    let t = Mat::from_fn(cur, cur, |i, j| 0.5 * (t[(i, j)] + t[(j, i)]));
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| format!("{e:?}"))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let take = modes.min(cur);
    let y = Mat::from_fn(cur, take, |i, c| u[(i, cur - 1 - c)]);
    let phi = q.as_ref().subcols(0, cur) * &y;
    let t_iter = t2.elapsed().as_secs_f64();
    let kphi = block_matvec(k, &phi);
    let mphi = block_matvec(m, &phi);
    let mut freqs = Vec::new();
    let mut worst = 0.0f64;
    for c in 0..take {
        let lam_ritz = sigma + 1.0 / s[cur - 1 - c];
        let (mut kk, mut mm, mut r2, mut k2) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            kk += phi[(i, c)] * kphi[(i, c)];
            mm += phi[(i, c)] * mphi[(i, c)];
        }
        let lam = kk / mm;
        for i in 0..n {
            let r = kphi[(i, c)] - lam * mphi[(i, c)];
            r2 += r * r;
            k2 += kphi[(i, c)] * kphi[(i, c)];
        }
        worst = worst.max((r2 / k2).sqrt());
        let _ = lam_ritz;
        freqs.push(lam.sqrt() / (2.0 * std::f64::consts::PI));
    }
    println!(
        "{nc}x{na} n = {n}, block {p}, {} basis vectors: assembly {t_asm:.2} s, factor {t_fact:.2} s, \
         block Lanczos {t_iter:.2} s (of which solves {t_solve:.2} s), total {:.2} s; worst residual {worst:.2e}",
        cur,
        t0.elapsed().as_secs_f64()
    );
    let t3 = Instant::now();
    let r = fe_core::modal::solve_modes(k, m, &fe_core::modal::ModalOptions::with_modes(modes))?;
    let reference = r.frequencies_hz();
    println!("solve_modes: {:.2} s", t3.elapsed().as_secs_f64());
    let mut dmax = 0.0f64;
    for (a, b) in freqs.iter().zip(&reference) {
        dmax = dmax.max(((a - b) / b).abs());
    }
    println!("max relative difference to solve_modes over {take} modes: {dmax:.2e}");
    println!("{freqs:?}");
    Ok(())
}
