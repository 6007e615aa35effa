//! Mode-shape recovery of the reduced model (two-level Craig–Bampton back
//! to every shell node) against the full FE model's shapes, and the
//! visualisation mesh that the `modal --vtk` output uses.
use drivetrain::config::LoadedConfig;
use drivetrain::modal::{mac, modal};
use drivetrain::model::{Drivetrain, ModelKind};

#[test]
fn reduced_shapes_recovered_on_the_shells_match_the_full_model() {
    let cfg = LoadedConfig::builtin().unwrap();
    let dt = Drivetrain::build(&cfg).unwrap();
    let red = dt.model(ModelKind::Reduced).unwrap();
    let full = dt.model(ModelKind::Full).unwrap();
    let mr = modal(&red, 4).unwrap();
    let mf = modal(&full, 4).unwrap();
    let mesh = dt.visual_mesh();
    for i in 0..4 {
        let a = red.recovery.nodal(&mr.result.modes[i]).unwrap();
        let b = full.recovery.nodal(&mf.result.modes[i]).unwrap();
        let n_nodes = a.system.len() / 6 + a.components.iter().map(|c| c.len() / 6).sum::<usize>();
        assert_eq!(n_nodes, mesh.nodes.len());
        // every node together, and each shell where it takes part in the mode
        // (a shell that hardly moves compares round-off); 0.99 allows for the
        // truncation that leaves the frequencies 0.03 % apart
        let all = |s: &drivetrain::model::NodalShape| {
            let mut v = s.system.clone();
            for c in &s.components {
                v.extend(c);
            }
            v
        };
        let (va, vb) = (all(&a), all(&b));
        let m = mac(&va, &vb);
        assert!(m > 0.99, "mode {}: MAC over all nodes {m}", i + 1);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (ca, cb) in a.components.iter().zip(&b.components) {
            if norm(cb) > 1e-2 * norm(&vb) {
                let m = mac(ca, cb);
                assert!(m > 0.99, "mode {}: shell MAC {m}", i + 1);
            }
        }
    }
}
