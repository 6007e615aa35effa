//! Runners `cms/…` (see `validation/cases/cms-*`).
//!
//! * `cms/lattice-clamped`: a 3-D frame lattice clamped at its bottom
//!   layer, interface = its top layer; full-versus-reduced frequencies for a
//!   list of mode counts, static interface loads, recovery.
//! * `cms/rbe3-link`: an RBE3 link on a lattice face — statically
//!   equivalent load distribution, rigid-body transmission, and the
//!   Craig–Bampton reduction of the linked component onto the reference node.
use cms::mpc::{ConstrainedComponent, Mpc, Rbe3, rbe3_weights};
use cms::synthetic::{FrameProps, Lattice};
use cms::verify::{Study, convergence_study};
use fe_core::{CscMatrix, DofMap};

use crate::{CaseContext, ErrorKind, Quantities};

#[derive(Debug, serde::Deserialize)]
struct LatticeModel {
    /// nodes per axis
    n: [usize; 3],
    /// spacing (m)
    h: f64,
    /// mode counts of the convergence study, ascending
    mode_counts: Vec<usize>,
    /// the documented mode count (one of `mode_counts`)
    documented_modes: usize,
    /// frequencies compared
    n_freq: usize,
}

/// Put the convergence study's numbers into the result map.
pub(crate) fn study_quantities(
    s: &Study,
    documented: usize,
    out: &mut Quantities,
) -> Result<(), ErrorKind> {
    out.insert(
        "monotone_from_above".into(),
        f64::from(u8::from(s.monotone_from_above)),
    );
    out.insert("worst_monotonicity_violation".into(), s.worst_violation);
    let doc = s
        .reduced
        .iter()
        .find(|r| r.0 == documented)
        .ok_or_else(|| {
            ErrorKind::input(format!(
                "documented mode count {documented} not in the study"
            ))
        })?;
    out.insert("max_rel_freq_error_documented".into(), doc.2);
    // how many frequencies the error above covers (a short or empty list
    // would make it vacuous; the cases check this count)
    out.insert(
        "n_freq_compared".into(),
        s.full_hz.len().min(doc.1.len()) as f64,
    );
    for (nk, _, e) in &s.reduced {
        out.insert(format!("max_rel_freq_error_nk{nk}"), *e);
    }
    for (j, f) in s.full_hz.iter().enumerate() {
        out.insert(format!("full_f{}_hz", j + 1), *f);
        out.insert(
            format!("reduced_f{}_hz", j + 1),
            doc.1.get(j).copied().unwrap_or(f64::NAN),
        );
    }
    out.insert("static_interface_error".into(), s.static_interface_error);
    out.insert("recovery_error".into(), s.recovery_error);
    Ok(())
}

/// The case's lattice (`[model]`) clamped at its bottom layer: the model,
/// the lattice, its DOF map and `K`, `M`.
fn clamped_lattice(
    ctx: &CaseContext,
) -> Result<(LatticeModel, Lattice, DofMap, CscMatrix, CscMatrix), ErrorKind> {
    let p: LatticeModel = ctx.section("model")?;
    let lat = Lattice::new(p.n, p.h, &FrameProps::default())?;
    let mut dofs = DofMap::new(lat.coords.len());
    for node in lat.layer(0) {
        dofs.fix_node(node)?;
    }
    dofs.renumber();
    let (k, m) = lat.assemble(&dofs)?;
    Ok((p, lat, dofs, k, m))
}

pub(crate) fn lattice_clamped(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let (p, lat, dofs, k, m) = clamped_lattice(ctx)?;
    let mut boundary = Vec::new();
    for node in lat.layer(p.n[2] - 1) {
        for d in 0..6 {
            boundary.extend(dofs.free_index(node * 6 + d));
        }
    }
    let s = convergence_study(&k, &m, &boundary, &[], &p.mode_counts, p.n_freq, 1e-8)?;
    let mut out = Quantities::new();
    study_quantities(&s, p.documented_modes, &mut out)?;
    out.insert("n_full".into(), k.nrows() as f64);
    out.insert("n_reduced".into(), s.n_reduced as f64);
    Ok(out)
}

pub(crate) fn rbe3_link(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let (p, lat, dofs, k, m) = clamped_lattice(ctx)?;
    let top = lat.layer(p.n[2] - 1);
    let zt = (p.n[2] - 1) as f64 * p.h;
    // reference point above the face centre, off-centre in x
    let reference = [
        0.3 * p.h * (p.n[0] - 1) as f64,
        0.5 * p.h * (p.n[1] - 1) as f64,
        zt + p.h,
    ];
    let link = Rbe3 {
        reference,
        nodes: top.clone(),
        weights: None,
    };
    let cc = ConstrainedComponent::new(&k, &m, &dofs, &lat.coords, &[Mpc::Rbe3(link.clone())])?;
    let rd = cc
        .reference_dofs(0)
        .ok_or_else(|| ErrorKind::result("no reference DOFs"))?;
    let mut out = Quantities::new();

    // (1) load at the reference vs the distributed load Wᵀ F on the unlinked component
    let xs: Vec<[f64; 3]> = top.iter().map(|&i| lat.coords[i]).collect();
    let w = rbe3_weights(reference, &xs, &vec![1.0; top.len()]).map_err(ErrorKind::Result)?;
    let load = [1.0e3, -2.0e3, 5.0e3, 40.0, -70.0, 120.0];
    let mut f_dist = vec![0.0; k.nrows()];
    let (mut fsum, mut msum) = ([0.0f64; 3], [0.0f64; 3]);
    for (a, &node) in top.iter().enumerate() {
        let mut fi = [0.0; 3];
        for t in 0..3 {
            fi[t] = (0..6).map(|r| w[r][3 * a + t] * load[r]).sum();
            let dof = dofs
                .free_index(node * 6 + t)
                .ok_or_else(|| ErrorKind::result("fixed face DOF"))?;
            f_dist[dof] = fi[t];
            fsum[t] += fi[t];
        }
        let d = [
            xs[a][0] - reference[0],
            xs[a][1] - reference[1],
            xs[a][2] - reference[2],
        ];
        msum[0] += d[1] * fi[2] - d[2] * fi[1];
        msum[1] += d[2] * fi[0] - d[0] * fi[2];
        msum[2] += d[0] * fi[1] - d[1] * fi[0];
    }
    let res_f = ((0..3).map(|t| (fsum[t] - load[t]).powi(2)).sum::<f64>()).sqrt() / 5.5e3;
    let res_m = ((0..3).map(|t| (msum[t] - load[3 + t]).powi(2)).sum::<f64>()).sqrt() / 1.5e2;
    out.insert("distributed_force_resultant_error".into(), res_f);
    out.insert("distributed_moment_resultant_error".into(), res_m);
    let u_dist = fe_core::linalg::static_solve(&k, &f_dist)?;
    let mut f_ref = vec![0.0; cc.n()];
    for j in 0..6 {
        f_ref[rd[j]] = load[j];
    }
    let ut = fe_core::linalg::static_solve(&cc.k, &f_ref)?;
    let u_link = cc.expand(&ut)?;
    out.insert("static_equivalence_error".into(), rel(&u_link, &u_dist));
    // the reference node's motion is the least-squares fit of the face translations
    let mut face_t = Vec::new();
    for &node in &top {
        for t in 0..3 {
            face_t.push(
                u_link[dofs
                    .free_index(node * 6 + t)
                    .ok_or_else(|| ErrorKind::result("fixed face DOF"))?],
            );
        }
    }
    let fit: Vec<f64> = (0..6)
        .map(|r| w[r].iter().zip(&face_t).map(|(a, b)| a * b).sum())
        .collect();
    let refm: Vec<f64> = rd.iter().map(|&i| ut[i]).collect();
    out.insert("reference_fit_error".into(), rel(&refm, &fit));

    // (2) rigid-body motion of the face passes exactly: unclamped component
    let dofs_free = DofMap::new(lat.coords.len());
    let mut dofs_free = dofs_free;
    dofs_free.renumber();
    let (kf, mf) = lat.assemble(&dofs_free)?;
    let ccf = ConstrainedComponent::new(&kf, &mf, &dofs_free, &lat.coords, &[Mpc::Rbe3(link)])?;
    let rigid = [1e-3, -2e-3, 3e-3, 2e-4, -1e-4, 3e-4];
    let field = |x: [f64; 3]| -> [f64; 6] {
        let d = [
            x[0] - reference[0],
            x[1] - reference[1],
            x[2] - reference[2],
        ];
        let th = [rigid[3], rigid[4], rigid[5]];
        [
            rigid[0] + th[1] * d[2] - th[2] * d[1],
            rigid[1] + th[2] * d[0] - th[0] * d[2],
            rigid[2] + th[0] * d[1] - th[1] * d[0],
            th[0],
            th[1],
            th[2],
        ]
    };
    let mut ut = vec![0.0; ccf.n()];
    for (node, &x) in lat.coords.iter().enumerate() {
        let v = field(x);
        for d in fe_core::Dof::ALL {
            if let Some(i) = ccf.dof(node, d) {
                ut[i] = v[d.index()];
            }
        }
    }
    let rdf = ccf
        .reference_dofs(0)
        .ok_or_else(|| ErrorKind::result("no reference DOFs"))?;
    for j in 0..6 {
        ut[rdf[j]] = rigid[j];
    }
    let u = ccf.expand(&ut)?;
    let exact: Vec<f64> = (0..dofs_free.n_free())
        .map(|f| {
            let g = dofs_free.global_of_free(f);
            field(lat.coords[g / 6])[g % 6]
        })
        .collect();
    out.insert("rigid_motion_error".into(), rel(&u, &exact));
    let mut ku = vec![0.0; ccf.n()];
    ccf.k.matvec(&ut, &mut ku);
    let kscale = ccf.k.values().iter().fold(0.0f64, |a, v| a.max(v.abs()));
    out.insert(
        "rigid_motion_strain_energy_residual".into(),
        ku.iter().fold(0.0f64, |a, v| a.max(v.abs())) / (kscale * norm_inf(&ut)),
    );

    // (3) CB of the clamped, linked component onto the reference node only
    let s = convergence_study(&cc.k, &cc.m, &rd, &[], &p.mode_counts, p.n_freq, 1e-8)?;
    study_quantities(&s, p.documented_modes, &mut out)?;
    out.insert("n_reduced".into(), s.n_reduced as f64);
    Ok(out)
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    let n: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / n.max(f64::MIN_POSITIVE)
}
