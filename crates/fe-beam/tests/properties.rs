//! Property tests of the beam-type elements (fe-core conformance checks).
use fe_beam::{BeamMaterial, BeamSection, LumpedMass, SpringDamper, TimoshenkoBeam};
use fe_core::Element;
use fe_core::test_support::*;
use proptest::prelude::*;

fn section_strategy() -> impl Strategy<Value = BeamSection> {
    prop_oneof![
        (0.005f64..0.5).prop_map(|r| BeamSection::circle(r, 0.3).unwrap()),
        (0.01f64..0.5, 0.05f64..1.0).prop_map(|(r, f)| BeamSection::pipe(r, f * r, 0.3).unwrap()),
        (0.01f64..0.5, 0.01f64..0.5).prop_map(|(a, b)| BeamSection::rectangle(a, b, 0.3).unwrap()),
    ]
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    [-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0]
}

fn beam_strategy() -> impl Strategy<Value = ([f64; 3], [f64; 3], BeamSection, [f64; 3])> {
    (point(), point(), section_strategy(), point()).prop_filter("non-degenerate", |(a, b, _, v)| {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let c = [
            d[1] * v[2] - d[2] * v[1],
            d[2] * v[0] - d[0] * v[2],
            d[0] * v[1] - d[1] * v[0],
        ];
        let cn = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let vn = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        l > 0.05 && vn > 0.1 && cn > 0.1 * l * vn
    })
}

fn make(a: [f64; 3], b: [f64; 3], s: BeamSection, v: [f64; 3]) -> TimoshenkoBeam {
    TimoshenkoBeam::new(1, [0, 1], a, b, s, BeamMaterial::steel(), Some(v)).unwrap()
}

fn rotate(r: &[[f64; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    [
        r[0][0] * x[0] + r[0][1] * x[1] + r[0][2] * x[2],
        r[1][0] * x[0] + r[1][1] * x[1] + r[1][2] * x[2],
        r[2][0] * x[0] + r[2][1] * x[1] + r[2][2] * x[2],
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    // symmetry to round-off: the matrices are assembled from symmetric blocks
    // and a congruence transform, so only floating-point rounding remains
    #[test]
    fn beam_matrices_symmetric((a, b, s, v) in beam_strategy()) {
        prop_assert!(check_symmetry(&make(a, b, s, v), 1e-12).is_ok());
    }

    // exactly six rigid-body modes: axial, torsion and two bending planes
    // leave 6 of 12 DOFs strained; tolerance 1e-10·λ_max separates the
    // round-off zeros (~1e-16·λ_max) from the softest elastic mode
    // (bending of the longest, thinnest element here ≥ 1e-7·λ_max)
    #[test]
    fn beam_has_six_zero_energy_modes((a, b, s, v) in beam_strategy()) {
        let e = make(a, b, s, v);
        let r = check_zero_energy_modes(&e, 6, 1e-10);
        prop_assert!(r.is_ok(), "{:?}", r);
    }

    #[test]
    fn beam_rigid_motion_has_no_strain_energy((a, b, s, v) in beam_strategy()) {
        let e = make(a, b, s, v);
        prop_assert!(check_rigid_body_energy(&e, &[a, b], 1e-10).is_ok());
    }

    // total translational mass ρAL to round-off
    #[test]
    fn beam_total_mass((a, b, s, v) in beam_strategy()) {
        let e = make(a, b, s, v);
        let m = BeamMaterial::steel().density * s.area * e.length();
        prop_assert!(check_total_mass(&e, &[a, b], m, 1e-12).is_ok());
        prop_assert!(check_mass_positive_definite(&e).is_ok());
    }

    // rotating the element (nodes and orientation vector) rotates its
    // matrices: k(Rx) = T k(x) Tᵀ to round-off
    #[test]
    fn beam_rotation_invariance((a, b, s, v) in beam_strategy(), axis in point(), angle in -3.0f64..3.0) {
        prop_assume!(axis.iter().map(|c| c * c).sum::<f64>() > 0.01);
        let r = rotation(axis, angle);
        let e0 = make(a, b, s, v);
        let e1 = make(rotate(&r, a), rotate(&r, b), s, rotate(&r, v));
        let res = check_rotation_invariance(&e0, &e1, r, 1e-10);
        prop_assert!(res.is_ok(), "{:?}", res);
    }

    #[test]
    fn point_elements_symmetric_and_grounded_spring_positive(k in prop::array::uniform6(0.0f64..1e9), m in 0.1f64..1e4, i in 0.01f64..100.0, j in 0.01f64..100.0) {
        let s = SpringDamper::between(0, 1, SpringDamper::diagonal(k), Some(SpringDamper::diagonal(k))).unwrap();
        prop_assert!(check_symmetry(&s, 1e-14).is_ok());
        // a spring between two nodes has the 6 rigid translations/rotations
        // of both nodes moving together as zero-energy modes
        let mut kk = vec![0.0; 144];
        s.stiffness(&mut kk).unwrap();
        for d in 0..6 {
            let mut u = [0.0; 12];
            u[d] = 1.0;
            u[d + 6] = 1.0;
            for row in 0..12 {
                let f: f64 = (0..12).map(|c| kk[c * 12 + row] * u[c]).sum();
                prop_assert!(f.abs() < 1e-6);
            }
        }
        let d = LumpedMass::disk(0, m, i, j, [1.0, 0.0, 0.0]).unwrap();
        prop_assert!(check_total_mass(&d, &[[0.0; 3]], m, 1e-14).is_ok());
        prop_assert!(check_mass_positive_definite(&d).is_ok());
    }
}
