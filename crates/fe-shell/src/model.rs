//! Small model helpers: constraints from node sets, parallel element
//! matrices and assembly through [`fe_core::Assembler`], with timings.

use std::time::Instant;

use fe_core::mesh::Mesh;
use fe_core::{Assembler, CscMatrix, Dof, DofMap, Element, MatrixKind};

use crate::element::{N_DOF, ShellElement};
use crate::error::{Result, ShellError};

/// Fix `dofs` of every node of the node set `set`.
pub fn fix_set(map: &mut DofMap, mesh: &Mesh, set: &str, dofs: &[Dof]) -> Result<()> {
    let ids = mesh
        .node_sets
        .get(set)
        .ok_or_else(|| ShellError::Mesh(format!("node set {set} is not defined")))?;
    for &id in ids {
        let i = mesh
            .node_index(id)
            .ok_or_else(|| ShellError::Mesh(format!("node set {set}: node {id} not defined")))?;
        for &d in dofs {
            map.fix(i, d)?;
        }
    }
    Ok(())
}

/// Fix `dofs` of every node whose coordinates satisfy `pred`; returns how many nodes.
pub fn fix_where(
    map: &mut DofMap,
    mesh: &Mesh,
    pred: impl Fn([f64; 3]) -> bool,
    dofs: &[Dof],
) -> Result<usize> {
    let mut n = 0;
    for (i, node) in mesh.nodes.iter().enumerate() {
        if pred(node.xyz) {
            n += 1;
            for &d in dofs {
                map.fix(i, d)?;
            }
        }
    }
    Ok(n)
}

/// Fix the drilling-free DOFs of nodes that no element touches (so that
/// they do not make `K` singular).
pub fn fix_orphans(map: &mut DofMap, n_nodes: usize, elements: &[ShellElement]) -> Result<()> {
    let mut used = vec![false; n_nodes];
    for e in elements {
        for &n in e.nodes() {
            if n < n_nodes {
                used[n] = true;
            }
        }
    }
    for (i, u) in used.iter().enumerate() {
        if !u {
            map.fix_node(i)?;
        }
    }
    Ok(())
}

/// A precomputed element: stored column-major K and M.
#[derive(Debug, Clone)]
pub struct Precomputed {
    nodes: [usize; 8],
    k: Vec<f64>,
    m: Vec<f64>,
}

impl Element for Precomputed {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }
    fn stiffness(&self, out: &mut [f64]) -> fe_core::Result<()> {
        copy_into(&self.k, out)
    }
    fn mass(&self, out: &mut [f64]) -> fe_core::Result<()> {
        copy_into(&self.m, out)
    }
    fn type_name(&self) -> &'static str {
        "S8"
    }
}

fn copy_into(src: &[f64], out: &mut [f64]) -> fe_core::Result<()> {
    if out.len() != src.len() {
        return Err(fe_core::CoreError::Dimension {
            context: "Precomputed element buffer",
            expected: src.len(),
            got: out.len(),
        });
    }
    out.copy_from_slice(src);
    Ok(())
}

/// Element K and M of all elements, computed on `threads` threads (≥ 1).
pub fn element_matrices(elements: &[ShellElement], threads: usize) -> Vec<Precomputed> {
    let threads = threads.max(1).min(elements.len().max(1));
    let chunk = elements.len().div_ceil(threads).max(1);
    let mut out: Vec<Precomputed> = Vec::with_capacity(elements.len());
    std::thread::scope(|s| {
        let handles: Vec<_> = elements
            .chunks(chunk)
            .map(|c| {
                s.spawn(move || {
                    c.iter()
                        .map(|e| {
                            let k = e.stiffness_matrix();
                            let m = e.mass_matrix();
                            let mut kc = vec![0.0; N_DOF * N_DOF];
                            let mut mc = vec![0.0; N_DOF * N_DOF];
                            for j in 0..N_DOF {
                                for i in 0..N_DOF {
                                    kc[j * N_DOF + i] = k[i][j];
                                    mc[j * N_DOF + i] = m[i][j];
                                }
                            }
                            let mut nodes = [0usize; 8];
                            nodes.copy_from_slice(e.nodes());
                            Precomputed {
                                nodes,
                                k: kc,
                                m: mc,
                            }
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            match h.join() {
                Ok(v) => out.extend(v),
                // a panicking worker is a bug in this crate; re-raise it
                Err(p) => std::panic::resume_unwind(p),
            }
        }
    });
    out
}

/// Timings (s) of [`assemble`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AssemblyTimes {
    /// Element stiffness and mass matrices.
    pub element_matrices: f64,
    /// Sparsity pattern (symbolic assembly).
    pub pattern: f64,
    /// Scatter of the element matrices into K and M.
    pub scatter: f64,
}

/// Assembled free-DOF stiffness and mass.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// Stiffness (N/m, N, N·m/rad).
    pub k: CscMatrix,
    /// Mass (kg, kg·m, kg·m²).
    pub m: CscMatrix,
    /// Timings.
    pub times: AssemblyTimes,
}

/// Element matrices (in parallel on `threads` threads), pattern and values of K and M.
pub fn assemble(elements: &[ShellElement], dofs: &DofMap, threads: usize) -> Result<Assembled> {
    let t0 = Instant::now();
    let pre = element_matrices(elements, threads);
    let t1 = Instant::now();
    let refs: Vec<&dyn Element> = pre.iter().map(|e| e as &dyn Element).collect();
    let asm = Assembler::new(dofs, &refs)?;
    let t2 = Instant::now();
    let k = asm.assemble(&refs, MatrixKind::Stiffness)?;
    let m = asm.assemble(&refs, MatrixKind::Mass)?;
    let t3 = Instant::now();
    Ok(Assembled {
        k,
        m,
        times: AssemblyTimes {
            element_matrices: (t1 - t0).as_secs_f64(),
            pattern: (t2 - t1).as_secs_f64(),
            scatter: (t3 - t2).as_secs_f64(),
        },
    })
}

/// Global load vector (free numbering) of a uniform load `q` per unit area
/// (N/m², global axes) on all elements, plus point loads `(node, dof, value)`.
pub fn load_vector(
    elements: &[ShellElement],
    dofs: &DofMap,
    q: Option<[f64; 3]>,
    points: &[(usize, Dof, f64)],
) -> Vec<f64> {
    let mut f = vec![0.0; dofs.n_free()];
    if let Some(q) = q {
        for e in elements {
            let fe = e.surface_load(q);
            for (a, &n) in e.nodes().iter().enumerate() {
                for d in 0..6 {
                    if let Some(i) = dofs.free_index(6 * n + d) {
                        f[i] += fe[6 * a + d];
                    }
                }
            }
        }
    }
    for &(n, d, v) in points {
        if let Some(i) = dofs.free(n, d) {
            f[i] += v;
        }
    }
    f
}

/// Timings (s) and results of [`modal_analysis`].
#[derive(Debug, Clone)]
pub struct ModalRun {
    /// Natural frequencies (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// Free DOFs.
    pub n_free: usize,
    /// Number of elements.
    pub n_elements: usize,
    /// Stored entries of K (full symmetric storage).
    pub nnz: usize,
    /// Directors and element construction from the mesh (s).
    pub t_elements: f64,
    /// Assembly timings.
    pub assembly: AssemblyTimes,
    /// `fe_core::modal::solve_modes` wall time (factorization, Lanczos
    /// iterations and Sturm check together) (s).
    pub t_solve: f64,
    /// The solver's work counters.
    pub stats: fe_core::modal::ModalStats,
}

/// Modal analysis of all shells of `mesh` with the node sets `clamped`
/// held in all six DOFs: `modes` lowest modes by
/// [`fe_core::modal::solve_modes`], element matrices on `threads` threads.
pub fn modal_analysis(
    mesh: &Mesh,
    clamped: &[&str],
    modes: usize,
    options: crate::element::ShellOptions,
    threads: usize,
) -> Result<ModalRun> {
    let t0 = Instant::now();
    let elements = crate::from_mesh::elements_from_mesh_with(
        mesh,
        crate::from_mesh::BlockSelection::AllShells,
        options,
        crate::from_mesh::DEFAULT_FOLD_ANGLE_DEG,
    )?;
    let t_elements = t0.elapsed().as_secs_f64();
    let mut dofs = DofMap::new(mesh.nodes.len());
    for set in clamped {
        fix_set(&mut dofs, mesh, set, &Dof::ALL)?;
    }
    fix_orphans(&mut dofs, mesh.nodes.len(), &elements)?;
    dofs.renumber();
    let asm = assemble(&elements, &dofs, threads)?;
    let t1 = Instant::now();
    let opts = fe_core::modal::ModalOptions::with_modes(modes);
    let res = fe_core::modal::solve_modes(&asm.k, &asm.m, &opts).map_err(|e| dofs.name_dofs(e))?;
    let t_solve = t1.elapsed().as_secs_f64();
    Ok(ModalRun {
        frequencies_hz: res.frequencies_hz(),
        n_free: dofs.n_free(),
        n_elements: elements.len(),
        nnz: asm.k.nnz(),
        t_elements,
        assembly: asm.times,
        t_solve,
        stats: res.stats,
    })
}
