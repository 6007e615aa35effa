//! The sliced mesh (docs/theory/gear-mesh.md §14): unchanged total
//! stiffness, the distributed tilting stiffness k b²/12, N = 1 identical to
//! the mid-face spring, and the face load factor of simple distributions.

use fe_core::element::Element;
use gear_mesh::paper::{PaperLayout, paper_gearbox};
use gear_mesh::{MeshElement, SlicedMesh, face_load_factor, face_slices};
use proptest::prelude::*;

fn paper_meshes() -> Vec<MeshElement> {
    paper_gearbox()
        .meshes(&PaperLayout::default())
        .unwrap()
        .elements
}

fn stiffness(e: &dyn Element) -> Vec<f64> {
    let mut k = vec![0.0; 144];
    e.stiffness(&mut k).unwrap();
    k
}

#[test]
fn one_slice_is_the_mid_face_spring_bit_for_bit() {
    for (m, e) in paper_meshes().into_iter().enumerate() {
        let s = SlicedMesh::new(e.clone(), 1, 0.3).unwrap();
        assert_eq!(stiffness(&s), stiffness(&e), "mesh {m}");
        assert_eq!(s.slices()[0].offset_m, 0.0);
        assert_eq!(s.slices()[0].weight, 1.0);
    }
}

#[test]
fn tilt_vector_moves_the_contact_point_along_the_axis() {
    // α(s) of the element equals the α of the contact point P + s a:
    // ρ_i × n grows by s (a × n); the translational part is unchanged
    let e = &paper_meshes()[0];
    let g = e.tilt_vector();
    let n = e.vector().normal;
    let a = [0.0, 0.0, 1.0];
    let t = fe_core::vec3::cross(a, n);
    for k in 0..3 {
        assert_eq!(g[k], 0.0);
        assert_eq!(g[6 + k], 0.0);
        assert!((g[3 + k] - t[k]).abs() < 1e-15);
    }
    let a1 = e.alpha_at(0.1);
    for k in 0..12 {
        assert!((a1[k] - e.alpha()[k] - 0.1 * g[k]).abs() < 1e-15);
    }
}

#[test]
fn face_load_factor_of_simple_distributions() {
    let s = face_slices(5, 0.3, "test").unwrap();
    // uniform: every slice carries its share
    let uniform: Vec<f64> = s.iter().map(|s| 1e5 * s.weight).collect();
    assert!((face_load_factor(&s, &uniform).unwrap() - 1.0).abs() < 1e-14);
    // linear f(s) = f0 (1 + 2 c s / b): sampled at the outermost point
    let (b, c) = (0.3, 0.5);
    let lin: Vec<f64> = s
        .iter()
        .map(|x| x.weight * (1.0 + 2.0 * c * x.offset_m / b))
        .collect();
    let outer = s[4].offset_m;
    let expect = 1.0 + 2.0 * c * outer / b;
    assert!((face_load_factor(&s, &lin).unwrap() - expect).abs() < 1e-14);
    assert!((outer / (0.5 * b) - 0.906_179_845_938_664).abs() < 1e-14);
    // no load, wrong length
    assert!(face_load_factor(&s, &[0.0; 5]).is_none());
    assert!(face_load_factor(&s, &[1.0; 4]).is_none());
}

#[test]
fn bad_slice_counts_and_widths_are_refused() {
    let e = paper_meshes()[0].clone();
    assert!(SlicedMesh::new(e.clone(), 0, 0.3).is_err());
    assert!(SlicedMesh::new(e.clone(), 65, 0.3).is_err());
    assert!(SlicedMesh::new(e.clone(), 5, 0.0).is_err());
    let msg = SlicedMesh::new(e, 5, f64::NAN).unwrap_err().to_string();
    assert!(msg.contains("face_width_m"), "{msg}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]
    /// For every paper mesh, N ≥ 2 slices and any face width:
    /// Σ w_i k α_i α_iᵀ = k (α αᵀ + (b²/12) γ γᵀ), i.e. the total stiffness
    /// along α is unchanged, translation and tilt do not couple, and the
    /// tilting stiffness is k b²/12.
    #[test]
    fn slices_keep_the_stiffness_and_add_k_b2_over_12(
        mesh in 0usize..18,
        count in 2usize..=16,
        b in 0.02f64..1.0,
    ) {
        let all = paper_meshes();
        let e = all[mesh % all.len()].clone();
        let k = e.current_k();
        let sliced = SlicedMesh::new(e.clone(), count, b).unwrap();
        let got = stiffness(&sliced);
        let a = e.alpha();
        let g = e.tilt_vector();
        let scale = got.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..12 {
            for j in 0..12 {
                let want = k * (a[i] * a[j] + b * b / 12.0 * g[i] * g[j]);
                // Gauss–Legendre is exact for s²; rounding of N sums, ~1e-15
                prop_assert!((got[12 * j + i] - want).abs() <= 1e-12 * scale,
                    "({i},{j}): {} vs {want}", got[12 * j + i]);
            }
        }
        let w: f64 = sliced.slices().iter().map(|s| s.weight).sum();
        prop_assert!((w - 1.0).abs() < 1e-14);
    }
}
