//! Conformance of the S8 shell element: symmetry, rigid-body null space
//! (exactly six zero-energy modes), mass, rotation invariance, patch tests,
//! free meshes, drilling insensitivity and bad input.

use fe_core::test_support as ts;
use fe_core::{DofMap, Element};
use fe_shell::generators::{self, AnnulusSpec, CarrierSpec, HolePattern, ShellProps};
use fe_shell::model::{assemble, element_matrices};
use fe_shell::*;
use proptest::prelude::*;

fn mids(c: &[[f64; 3]; 4]) -> [[f64; 3]; 8] {
    let mut x = [[0.0; 3]; 8];
    x[..4].copy_from_slice(c);
    for k in 0..4 {
        let (a, b) = (c[k], c[(k + 1) % 4]);
        x[4 + k] = [
            (a[0] + b[0]) / 2.0,
            (a[1] + b[1]) / 2.0,
            (a[2] + b[2]) / 2.0,
        ];
    }
    x
}

fn make(x: [[f64; 3]; 8], dirs: [[f64; 3]; 8], opts: ShellOptions) -> ShellElement {
    ShellElement::new(
        [0, 1, 2, 3, 4, 5, 6, 7],
        x,
        dirs,
        Thickness::Constant(0.05),
        ShellMaterial::default(),
        opts,
    )
    .unwrap()
}

fn flat(distort: f64, opts: ShellOptions) -> ShellElement {
    let c = [
        [0.0, 0.0, 0.0],
        [1.0, 0.15 * distort, 0.0],
        [1.0 + 0.2 * distort, 1.0, 0.0],
        [0.1 * distort, 0.9, 0.0],
    ];
    make(mids(&c), [[0.0, 0.0, 1.0]; 8], opts)
}

/// A doubly curved element cut from a sphere of radius 2 (exact directors).
fn curved(opts: ShellOptions) -> ShellElement {
    let r = 2.0;
    let mut x = [[0.0; 3]; 8];
    let mut v = [[0.0; 3]; 8];
    for k in 0..8 {
        let (a, b) = (
            0.3 * fe_shell::shape::XI[k],
            0.25 * fe_shell::shape::ETA[k] + 0.1,
        );
        let n = [b.cos() * a.cos(), b.cos() * a.sin(), b.sin()];
        x[k] = [r * n[0], r * n[1], r * n[2]];
        v[k] = n;
    }
    // corners counter-clockwise seen from outside: (ξ, η) map to (azimuth, latitude)
    // with the normal outward, x_,ξ × x_,η ∥ +n.
    make(x, v, opts)
}

fn elements_under_test() -> Vec<(&'static str, ShellElement)> {
    let o = ShellOptions::default();
    vec![
        ("flat square", flat(0.0, o)),
        ("distorted", flat(1.0, o)),
        ("curved", curved(o)),
    ]
}

#[test]
fn symmetric_k_and_m() {
    for (name, e) in elements_under_test() {
        // round-off level: entries are sums of ~10³ products of O(1) terms
        ts::check_symmetry(&e, 1e-13).unwrap_or_else(|m| panic!("{name}: {m}"));
    }
}

#[test]
fn free_element_has_exactly_six_zero_modes() {
    // zero threshold 1e-10·λmax: rigid-body eigenvalues are at round-off
    // (≤1e-15·λmax), the smallest elastic ones (drilling, 1e-3 G t) ≥ 1e-6·λmax.
    for (name, e) in elements_under_test() {
        ts::check_zero_energy_modes(&e, 6, 1e-10).unwrap_or_else(|m| panic!("{name}: {m}"));
        ts::check_rigid_body_energy(&e, e.coords(), 1e-10)
            .unwrap_or_else(|m| panic!("{name}: {m}"));
    }
}

#[test]
fn full_integration_is_rank_correct_and_reduced_has_spurious_modes() {
    let full = ShellOptions {
        formulation: Formulation::Full,
        ..Default::default()
    };
    let red = ShellOptions {
        formulation: Formulation::Reduced,
        ..Default::default()
    };
    ts::check_zero_energy_modes(&flat(1.0, full), 6, 1e-10).unwrap();
    // uniform 2×2 integration: the known Q8 spurious modes appear (so the
    // zero-mode check above is able to fail)
    let ev = ts::stiffness_eigenvalues(&flat(0.0, red)).unwrap();
    let lmax = ev.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let zeros = ev.iter().filter(|v| v.abs() <= 1e-10 * lmax).count();
    assert!(zeros > 6, "2×2 reduced integration: {zeros} zero modes");
}

#[test]
fn mass_total_and_positive_definite() {
    for (name, e) in elements_under_test() {
        let m = e.total_mass();
        // flat: ρ t A exactly (3×3 Gauss is exact for the bilinear det J)
        if name != "curved" {
            let want = 7850.0 * 0.05 * e.area();
            assert!((m - want).abs() < 1e-12 * want, "{name}: {m} vs {want}");
        }
        ts::check_total_mass(&e, e.coords(), m, 1e-12).unwrap_or_else(|s| panic!("{name}: {s}"));
        ts::check_mass_positive_definite(&e).unwrap_or_else(|s| panic!("{name}: {s}"));
    }
    // the unit square: area 1 exactly
    // corners (0,0), (1,0), (1,1), (0,0.9): a trapezoid of area 0.95
    let sq = flat(0.0, ShellOptions::default());
    assert!((sq.area() - 0.95).abs() < 1e-14);
}

#[test]
fn rotation_invariance() {
    let e = curved(ShellOptions::default());
    let r = ts::rotation([0.3, -0.5, 0.8], 0.7);
    let rot = |p: [f64; 3]| {
        [
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
        ]
    };
    let x: Vec<[f64; 3]> = e.coords().iter().map(|&p| rot(p)).collect();
    let v: Vec<[f64; 3]> = e.directors().iter().map(|&p| rot(p)).collect();
    let e2 = make(
        x.try_into().unwrap(),
        v.try_into().unwrap(),
        ShellOptions::default(),
    );
    // round-off of the lamina-frame construction, relative to the largest entry
    ts::check_rotation_invariance(&e, &e2, r, 1e-11).unwrap();
}

/// Dense patch: 2×2 distorted elements on [0,1]², boundary DOFs prescribed
/// from an exact field, interior DOFs solved.
fn patch_test(field: &dyn Fn([f64; 3]) -> [f64; 6]) -> f64 {
    patch_test_with(field, ShellOptions::default())
}

fn patch_test_with(field: &dyn Fn([f64; 3]) -> [f64; 6], opts: ShellOptions) -> f64 {
    patch_test_geometry(field, opts, false)
}

/// `distorted = false`: 2×2 parallelogram elements of unequal size (a
/// sheared, unevenly divided square); `true`: the unit square with its
/// centre node moved (trapezoidal elements).
fn patch_test_geometry(
    field: &dyn Fn([f64; 3]) -> [f64; 6],
    opts: ShellOptions,
    distorted: bool,
) -> f64 {
    let shear = if distorted { 0.0 } else { 0.3 };
    let corner = |i: usize, j: usize| -> [f64; 3] {
        if distorted {
            if i == 1 && j == 1 {
                [0.57, 0.41, 0.0]
            } else {
                [0.5 * i as f64, 0.5 * j as f64, 0.0]
            }
        } else {
            let x = [0.0, 0.4, 1.0][i];
            let y = [0.0, 0.55, 1.0][j];
            [x + shear * y, y, 0.0]
        }
    };
    let mut nodes: Vec<[f64; 3]> = Vec::new();
    let id = |p: [f64; 3], nodes: &mut Vec<[f64; 3]>| -> usize {
        if let Some(k) = nodes
            .iter()
            .position(|q| (q[0] - p[0]).abs() + (q[1] - p[1]).abs() < 1e-12)
        {
            k
        } else {
            nodes.push(p);
            nodes.len() - 1
        }
    };
    let mut elems = Vec::new();
    for j in 0..2 {
        for i in 0..2 {
            let c = [
                corner(i, j),
                corner(i + 1, j),
                corner(i + 1, j + 1),
                corner(i, j + 1),
            ];
            let x = mids(&c);
            let mut conn = [0usize; 8];
            for k in 0..8 {
                conn[k] = id(x[k], &mut nodes);
            }
            elems.push(
                ShellElement::new(
                    conn,
                    x,
                    [[0.0, 0.0, 1.0]; 8],
                    Thickness::Constant(0.02),
                    ShellMaterial::default(),
                    opts,
                )
                .unwrap(),
            );
        }
    }
    let nn = nodes.len();
    let n = 6 * nn;
    let mut k = vec![0.0; n * n];
    let mut buf = vec![0.0; 48 * 48];
    for e in &elems {
        e.stiffness(&mut buf).unwrap();
        for (a, &na) in e.nodes().iter().enumerate() {
            for (b, &nb) in e.nodes().iter().enumerate() {
                for p in 0..6 {
                    for q in 0..6 {
                        k[(6 * na + p) * n + 6 * nb + q] += buf[(6 * b + q) * 48 + 6 * a + p];
                    }
                }
            }
        }
    }
    let boundary = |p: [f64; 3]| {
        let x = p[0] - shear * p[1];
        x.abs() < 1e-12
            || p[1].abs() < 1e-12
            || (x - 1.0).abs() < 1e-12
            || (p[1] - 1.0).abs() < 1e-12
    };
    let exact: Vec<f64> = nodes.iter().flat_map(|&p| field(p)).collect();
    let free: Vec<usize> = (0..n).filter(|&i| !boundary(nodes[i / 6])).collect();
    let fixed: Vec<usize> = (0..n).filter(|&i| boundary(nodes[i / 6])).collect();
    // K_ff u_f = −K_fb u_b, Gaussian elimination with partial pivoting
    let m = free.len();
    let mut a = vec![0.0; m * (m + 1)];
    for (r, &i) in free.iter().enumerate() {
        for (c, &j) in free.iter().enumerate() {
            a[r * (m + 1) + c] = k[i * n + j];
        }
        a[r * (m + 1) + m] = -fixed.iter().map(|&j| k[i * n + j] * exact[j]).sum::<f64>();
    }
    for c in 0..m {
        let p = (c..m)
            .max_by(|&x, &y| {
                a[x * (m + 1) + c]
                    .abs()
                    .total_cmp(&a[y * (m + 1) + c].abs())
            })
            .unwrap();
        for q in 0..=m {
            a.swap(c * (m + 1) + q, p * (m + 1) + q);
        }
        for r in 0..m {
            if r != c {
                let f = a[r * (m + 1) + c] / a[c * (m + 1) + c];
                for q in c..=m {
                    a[r * (m + 1) + q] -= f * a[c * (m + 1) + q];
                }
            }
        }
    }
    let mut worst = 0.0f64;
    let scale = exact.iter().fold(0.0f64, |s, v| s.max(v.abs()));

    for (r, &i) in free.iter().enumerate() {
        let u = a[r * (m + 1) + m] / a[r * (m + 1) + r];
        worst = worst.max((u - exact[i]).abs() / scale);
    }
    worst
}

#[test]
fn membrane_patch_test() {
    // constant membrane strain u = (a x + b y, c x + d y, 0), drilling = in-plane rotation
    let (a, b, c, d) = (1e-3, 4e-4, -2e-4, 7e-4);
    let f = |p: [f64; 3]| {
        [
            a * p[0] + b * p[1],
            c * p[0] + d * p[1],
            0.0,
            0.0,
            0.0,
            0.5 * (c - b),
        ]
    };
    let err = patch_test(&f);
    // exact up to the round-off of the dense solve
    assert!(err < 1e-9, "membrane patch error {err:e}");
    // displacement-based 3×3 integration passes on trapezoids too
    let full = ShellOptions {
        formulation: Formulation::Full,
        ..Default::default()
    };
    let err = patch_test_geometry(&f, full, true);
    assert!(err < 1e-9, "full-integration membrane patch error {err:e}");
    // MITC on trapezoids: the tied e_ξη is not the compatible one, the
    // constant state is reproduced to 1e-4 only (measured 7.0e-5): a known
    // property of MITC9-type tying on distorted elements; it vanishes with
    // refinement (the element converges on the distorted benchmark meshes).
    let err = patch_test_geometry(&f, ShellOptions::default(), true);
    assert!(err < 1e-4, "MITC distorted membrane patch error {err:e}");
}

#[test]
fn bending_patch_test() {
    // constant curvature w = ½κ(x² + 0.4 y²) + ½τxy with Kirchhoff rotations
    // θ_x = ∂w/∂y, θ_y = −∂w/∂x (u = z θ × e_z), zero transverse shear
    let (kx, ky, kxy) = (1e-3, 4e-4, 3e-4);
    let f = |p: [f64; 3]| {
        let w = 0.5 * kx * p[0] * p[0] + 0.5 * ky * p[1] * p[1] + kxy * p[0] * p[1];
        let wx = kx * p[0] + kxy * p[1];
        let wy = ky * p[1] + kxy * p[0];
        [0.0, 0.0, w, wy, -wx, 0.0]
    };
    let err = patch_test(&f);
    assert!(err < 1e-9, "bending patch error {err:e}");
    // trapezoids: see membrane_patch_test (measured 9.3e-4)
    let err = patch_test_geometry(&f, ShellOptions::default(), true);
    assert!(err < 2e-3, "MITC distorted bending patch error {err:e}");
}

fn dense_free_eigenvalues(mesh: &fe_core::Mesh) -> Vec<f64> {
    let els = elements_from_mesh(mesh, BlockSelection::AllShells).unwrap();
    let mut dofs = DofMap::new(mesh.nodes.len());
    dofs.renumber();
    let a = assemble(&els, &dofs, 2).unwrap();
    let n = a.k.nrows();
    let mut dense = faer::Mat::<f64>::zeros(n, n);
    let (cp, ri, v) = (a.k.col_ptr(), a.k.row_idx(), a.k.values());
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            dense[(ri[p], j)] = v[p];
        }
    }
    dense.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()
}

fn zero_count(ev: &[f64]) -> usize {
    let lmax = ev.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    ev.iter().filter(|v| v.abs() <= 1e-10 * lmax).count()
}

#[test]
fn free_meshes_have_exactly_six_zero_modes() {
    let p = ShellProps::default();
    let cyl = generators::cylinder_segment(0.5, 0.3, 0.0, 2.0, 4, 2, &p).unwrap();
    assert_eq!(zero_count(&dense_free_eigenvalues(&cyl)), 6);
    let ring = generators::cylinder(0.5, 0.1, 8, 1, &p).unwrap();
    assert_eq!(zero_count(&dense_free_eigenvalues(&ring)), 6);
    let holed = generators::annulus(
        &AnnulusSpec {
            inner_radius: 0.1,
            outer_radius: 0.4,
            z: 0.0,
            n_circ: 3,
            n_radial: 1,
            holes: Some(HolePattern {
                count: 3,
                pitch_radius: 0.25,
                radius: 0.05,
                n_ring: 1,
            }),
        },
        &p,
    )
    .unwrap();
    assert_eq!(zero_count(&dense_free_eigenvalues(&holed)), 6);
}

#[test]
fn free_carrier_has_six_rigid_modes() {
    let p = ShellProps::default();
    let spec = CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: 0.1,
            outer_radius: 0.4,
            z: 0.0,
            n_circ: 3,
            n_radial: 2,
            holes: Some(HolePattern {
                count: 3,
                pitch_radius: 0.25,
                radius: 0.05,
                n_ring: 1,
            }),
        },
        separation: 0.2,
        web_thickness: 0.02,
        n_web: 2,
    };
    let mesh = generators::carrier(&spec, &p).unwrap();
    let ev = dense_free_eigenvalues(&mesh);
    assert_eq!(zero_count(&ev), 6, "{:?}", &ev[..10]);
}

#[test]
fn drilling_stiffness_does_not_change_physical_modes() {
    let (mesh, fixed, _) = fe_shell::problems::ccx_model("clamped-rim").unwrap();
    let f = |alpha: f64| {
        let o = ShellOptions {
            drill_factor: alpha,
            ..Default::default()
        };
        fe_shell::model::modal_analysis(&mesh, &fixed, 8, o, 2)
            .unwrap()
            .frequencies_hz
    };
    let (a, b) = (f(1e-3), f(1e-2));
    for (x, y) in a.iter().zip(&b) {
        // a decade of drilling stiffness moves the physical modes by < 0.01 %
        // (measured 2e-5)
        assert!(((x - y) / x).abs() < 1e-4, "{x} vs {y}");
    }
}

#[test]
fn bad_input_is_reported() {
    let x = flat(0.0, ShellOptions::default()).coords().to_owned();
    let mk = |x: [[f64; 3]; 8], d: [[f64; 3]; 8], t: f64| {
        ShellElement::new(
            [0, 1, 2, 3, 4, 5, 6, 7],
            x,
            d,
            Thickness::Constant(t),
            ShellMaterial::default(),
            ShellOptions::default(),
        )
    };
    let up = [[0.0, 0.0, 1.0]; 8];
    assert!(matches!(
        mk(x, up, 0.0),
        Err(ShellError::BadThickness { .. })
    ));
    assert!(matches!(
        mk(x, up, -0.01),
        Err(ShellError::BadThickness { .. })
    ));
    let mut d0 = up;
    d0[5] = [0.0; 3];
    assert!(matches!(
        mk(x, d0, 0.01),
        Err(ShellError::DirectorUndefined { node: 6, .. })
    ));
    // inverted: corners clockwise seen from the director
    assert!(matches!(
        mk(x, [[0.0, 0.0, -1.0]; 8], 0.01),
        Err(ShellError::NegativeJacobian { .. })
    ));
    // warped: a mid-side node pulled across the element folds the mapping
    let mut w = x;
    w[4] = [0.95, 0.0, 0.0]; // beyond the quarter point: det J < 0 near node 2
    let e = mk(w, up, 0.01).unwrap_err();
    assert!(matches!(e, ShellError::NegativeJacobian { .. }), "{e}");
    assert!(e.to_string().contains("nodes [0, 1, 2"), "{e}");

    // from a mesh: the message names the element id
    let mut mesh = generators::rectangle(1.0, 1.0, 2, 2, &ShellProps::default()).unwrap();
    let c = mesh.blocks[0].connectivity[3].clone();
    // collapse the edge 1–5–2 to a point: no tangent there, director undefined
    mesh.blocks[0].connectivity[3][1] = c[0];
    mesh.blocks[0].connectivity[3][4] = c[0];
    let e = elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap_err();
    assert!(e.to_string().contains("element 4"), "{e}");
    let mut mesh = generators::rectangle(1.0, 1.0, 2, 2, &ShellProps::default()).unwrap();
    if let fe_core::mesh::Section::Shell { thickness, .. } = &mut mesh.sections[0] {
        *thickness = -1.0;
    }
    let e = elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap_err();
    assert!(
        matches!(e, ShellError::BadThickness { .. }) && e.to_string().contains("element 1"),
        "{e}"
    );
}

#[test]
fn generators_area_sets_and_orientation() {
    let p = ShellProps::default();
    let spec = AnnulusSpec {
        inner_radius: 0.1,
        outer_radius: 0.5,
        z: 0.0,
        n_circ: 24,
        n_radial: 4,
        holes: Some(HolePattern {
            count: 4,
            pitch_radius: 0.3,
            radius: 0.06,
            n_ring: 3,
        }),
    };
    let mesh = generators::annulus(&spec, &p).unwrap();
    let els = elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap();
    let area: f64 = els.iter().map(|e| e.area()).sum();
    let pi = std::f64::consts::PI;
    let want = pi * (0.25 - 0.01) - 4.0 * pi * 0.06 * 0.06;
    // quadratic interpolation of the arcs: relative area error ~ (h/R)⁴;
    // measured 1.2e-4 with 30° outer elements, 16× smaller with 15°
    assert!((area - want).abs() < 1e-4 * want, "{area} vs {want}");
    for e in &els {
        for d in e.directors() {
            assert!((d[2] - 1.0).abs() < 1e-12);
        }
    }
    for s in ["BORE", "OUTER", "PIN1", "PIN4", "CLAMPED"] {
        assert!(!mesh.node_sets[s].is_empty(), "{s}");
    }
    // hole edge: 2·(2 n_circ/count + 2 n_radial) nodes
    assert_eq!(mesh.node_sets["PIN1"].len(), 2 * (2 * 6 + 2 * 4));
    let cyl = generators::cylinder(0.75, 0.3, 16, 3, &p).unwrap();
    assert_eq!(cyl.nodes.len(), 4 * 32 + 3 * 16);
    let els = elements_from_mesh(&cyl, BlockSelection::AllShells).unwrap();
    let area: f64 = els.iter().map(|e| e.area()).sum();
    let want = 2.0 * pi * 0.75 * 0.3;
    assert!((area - want).abs() < 1e-4 * want);
    // directors radially outward
    for e in &els {
        for (x, d) in e.coords().iter().zip(e.directors()) {
            let r = x[0].hypot(x[1]);
            assert!((d[0] - x[0] / r).abs() < 1e-9 && (d[1] - x[1] / r).abs() < 1e-9);
        }
    }
    let pre = element_matrices(&els, 2);
    assert_eq!(pre.len(), els.len());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Random moderately distorted flat elements: symmetric, exactly six zero modes.
    #[test]
    fn random_elements_rank_correct(d in proptest::collection::vec(-0.15f64..0.15, 8), t in 0.005f64..0.2) {
        let c = [
            [d[0], d[1], 0.0],
            [1.0 + d[2], d[3], 0.0],
            [1.0 + d[4], 1.0 + d[5], 0.0],
            [d[6], 1.0 + d[7], 0.0],
        ];
        let e = ShellElement::new(
            [0, 1, 2, 3, 4, 5, 6, 7],
            mids(&c),
            [[0.0, 0.0, 1.0]; 8],
            Thickness::Constant(t),
            ShellMaterial::default(),
            ShellOptions::default(),
        ).unwrap();
        prop_assert!(ts::check_symmetry(&e, 1e-13).is_ok());
        // thin elements: drilling and bending eigenvalues scale with t³ vs
        // membrane t, so the zero threshold is 1e-12·λmax here
        let r = ts::check_zero_energy_modes(&e, 6, 1e-12);
        prop_assert!(r.is_ok(), "{:?}", r);
    }
}

#[test]
fn per_node_thickness() {
    let x = flat(1.0, ShellOptions::default()).coords().to_owned();
    let mk = |t: Thickness| {
        ShellElement::new(
            [0, 1, 2, 3, 4, 5, 6, 7],
            x,
            [[0.0, 0.0, 1.0]; 8],
            t,
            ShellMaterial::default(),
            ShellOptions::default(),
        )
        .unwrap()
    };
    // equal per-node values reproduce the constant-thickness element exactly
    let a = mk(Thickness::Constant(0.03));
    let b = mk(Thickness::PerNode([0.03; 8]));
    assert_eq!(a.stiffness_matrix(), b.stiffness_matrix());
    assert_eq!(a.mass_matrix(), b.mass_matrix());
    // a thickness linear in x: t = 0.02 + 0.02 x; mass = ρ ∫ t dA, which the
    // 3×3 rule integrates exactly (t·det J is polynomial of degree ≤ 3 per direction)
    let mut tn = [0.0; 8];
    for k in 0..8 {
        tn[k] = 0.02 + 0.02 * x[k][0];
    }
    let e = mk(Thickness::PerNode(tn));
    let (gp, wp) = fe_shell::shape::gauss(3);
    let mut want = 0.0;
    for (i, &r) in gp.iter().enumerate() {
        for (j, &s) in gp.iter().enumerate() {
            let (n, nr, ns) = fe_shell::shape::shape(r, s);
            let (mut xr, mut xs, mut xp) = ([0.0; 2], [0.0; 2], 0.0);
            for k in 0..8 {
                for d in 0..2 {
                    xr[d] += nr[k] * x[k][d];
                    xs[d] += ns[k] * x[k][d];
                }
                xp += n[k] * x[k][0];
            }
            want += wp[i] * wp[j] * (xr[0] * xs[1] - xr[1] * xs[0]) * (0.02 + 0.02 * xp);
        }
    }
    want *= 7850.0;
    assert!((e.total_mass() - want).abs() < 1e-12 * want);
    ts::check_total_mass(&e, e.coords(), want, 1e-12).unwrap();
    ts::check_zero_energy_modes(&e, 6, 1e-10).unwrap();
}

#[test]
fn committed_ccx_decks_equal_todays_generator() {
    // every fe-shell-ccx case's ccx/model.inp is byte-equal to the deck that
    // fe_shell::ccx::write_inp writes today from fe_shell::problems::ccx_model,
    // so the stored CalculiX frequencies belong to the mesh the runner solves
    let root = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ));
    let mut n = 0;
    for e in std::fs::read_dir(&root).unwrap() {
        let dir = e.unwrap().path();
        let Some(name) = dir
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_prefix("fe-shell-ccx-"))
        else {
            continue;
        };
        let (mesh, fixed, modes) = fe_shell::problems::ccx_model(name).unwrap();
        let deck = fe_shell::ccx::write_inp(&mesh, &fixed, modes);
        let stored = std::fs::read_to_string(dir.join("ccx/model.inp"))
            .unwrap_or_else(|e| panic!("{name}: ccx/model.inp: {e}"));
        assert!(
            deck == stored,
            "{name}: ccx/model.inp differs from today's generator; rerun `cargo run --release -p fe-shell --example ccx_cases -- --run` and `cargo xtask refgen`"
        );
        n += 1;
    }
    assert_eq!(n, 5, "expected the five fe-shell-ccx cases");
}

#[test]
fn ccx_parser_reads_the_stored_reference_tables() {
    // each case's ccx/model.dat, parsed, equals its ccx_frequencies.toml
    // (written with 7 significant digits)
    let root = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ));
    for name in [
        "cantilever-plate",
        "clamped-rim",
        "free-ring",
        "clamped-annulus",
        "holed-annulus",
    ] {
        let dir = root.join(format!("fe-shell-ccx-{name}"));
        // a missing .dat fails: the stored reference must stay traceable
        let dat = std::fs::read_to_string(dir.join("ccx/model.dat"))
            .unwrap_or_else(|e| panic!("{name}: ccx/model.dat: {e}"));
        let parsed = fe_shell::ccx::parse_dat_frequencies(&dat).unwrap();
        let text = std::fs::read_to_string(dir.join("ccx_frequencies.toml")).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        let stored: Vec<f64> = table["frequencies_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect();
        assert_eq!(parsed.len(), stored.len(), "{name}");
        for (a, b) in parsed.iter().zip(&stored) {
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1e-3),
                "{name}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn carrier_sets_and_clamped_modes() {
    let p = ShellProps::default();
    let spec = CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: 0.1,
            outer_radius: 0.4,
            z: 0.0,
            n_circ: 8,
            n_radial: 2,
            holes: Some(HolePattern {
                count: 4,
                pitch_radius: 0.25,
                radius: 0.05,
                n_ring: 1,
            }),
        },
        separation: 0.2,
        web_thickness: 0.02,
        n_web: 2,
    };
    let mesh = generators::carrier(&spec, &p).unwrap();
    assert_eq!(mesh.blocks.len(), 2);
    // hole edge: 2·(2·2 + 2·2) nodes per plate, both plates in each PIN set
    for k in 1..=4 {
        assert_eq!(mesh.node_sets[&format!("PIN{k}")].len(), 2 * 16);
    }
    let bore = mesh.node_sets["BORE"].len();
    assert_eq!(
        bore,
        mesh.node_sets["BORE_A"].len() + mesh.node_sets["BORE_B"].len()
    );
    // webs share nodes with both plates: the radial line of each web has
    // 2·n_radial + 1 nodes on each plate
    let els = elements_from_mesh(&mesh, BlockSelection::AllShells).unwrap();
    let webs = &mesh
        .blocks
        .iter()
        .find(|b| b.elset.as_deref() == Some("WEBS"))
        .unwrap()
        .ids;
    assert_eq!(webs.len(), 4 * 2 * 2);
    // clamped at both bores the carrier is stable and its modes are positive
    let r =
        fe_shell::model::modal_analysis(&mesh, &["BORE"], 6, ShellOptions::default(), 2).unwrap();
    assert!(r.frequencies_hz[0] > 1.0, "{:?}", r.frequencies_hz);
    assert_eq!(r.n_elements, els.len());
}

fn carrier_1p5mw(web_thickness: f64) -> CarrierSpec {
    CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: 0.18,
            outer_radius: 0.70,
            z: 0.0,
            n_circ: 24,
            n_radial: 4,
            holes: Some(HolePattern {
                count: 3,
                pitch_radius: 0.47888,
                radius: 0.10,
                n_ring: 2,
            }),
        },
        separation: 0.42,
        web_thickness,
        n_web: 4,
    }
}

fn post_1p5mw(joint: generators::PostJoint) -> generators::PostSpec {
    generators::PostSpec {
        mid_radius: 0.48,
        depth: 0.20,
        half_angle: 12f64.to_radians(),
        n_width: 2,
        joint,
    }
}

/// Torsional stiffness (N·m/rad) of a carrier: `BORE_A` clamped, a torque
/// as equal tangential forces on the `BORE_B` nodes, `k = T / θ` with `θ`
/// the mean rotation of those nodes.
fn torsional_stiffness(mesh: &fe_core::Mesh) -> f64 {
    let els = elements_from_mesh(mesh, BlockSelection::AllShells).unwrap();
    let mut dofs = DofMap::new(mesh.nodes.len());
    fe_shell::model::fix_set(&mut dofs, mesh, "BORE_A", &fe_core::Dof::ALL).unwrap();
    dofs.renumber();
    let a = assemble(&els, &dofs, 2).unwrap();
    let ring: Vec<usize> = mesh.node_sets["BORE_B"]
        .iter()
        .map(|&id| mesh.node_index(id).unwrap())
        .collect();
    let torque = 1e6;
    let mut f = vec![0.0; dofs.n_free()];
    for &n in &ring {
        let x = mesh.nodes[n].xyz;
        let r2 = x[0] * x[0] + x[1] * x[1];
        let s = torque / (ring.len() as f64 * r2);
        f[dofs.free(n, fe_core::Dof::Ux).unwrap()] = -s * x[1];
        f[dofs.free(n, fe_core::Dof::Uy).unwrap()] = s * x[0];
    }
    let u = fe_core::linalg::static_solve(&a.k, &f).unwrap();
    let theta = ring
        .iter()
        .map(|&n| {
            let x = mesh.nodes[n].xyz;
            let ux = u[dofs.free(n, fe_core::Dof::Ux).unwrap()];
            let uy = u[dofs.free(n, fe_core::Dof::Uy).unwrap()];
            (x[0] * uy - x[1] * ux) / (x[0] * x[0] + x[1] * x[1])
        })
        .sum::<f64>()
        / ring.len() as f64;
    torque / theta
}

#[test]
fn posts_carry_torsion_better_than_radial_webs() {
    // the 1.5 MW carrier (plates 0.07 m × 0.7949, radial webs 0.06 m ×
    // 0.7949) with the posts of the validation case fe-shell-carrier-torsion
    use generators::{PostJoint, WebStyle};
    let p = ShellProps {
        thickness: 0.055643,
        ..Default::default()
    };
    let spec = carrier_1p5mw(0.047694);
    let k_radial = torsional_stiffness(&generators::carrier(&spec, &p).unwrap());
    let k = |joint| {
        let m = generators::carrier_with(&spec, &WebStyle::Posts(post_1p5mw(joint)), &p).unwrap();
        torsional_stiffness(&m)
    };
    let (k_line, k_rigid) = (k(PostJoint::Line), k(PostJoint::RigidFootprint));
    // measured: k_radial 6.19e7, k_line 1.71e8 (2.76×), k_rigid 2.38e8 (3.8×)
    // N·m/rad; the thin plates carry most of the compliance
    assert!(k_line > 2.5 * k_radial, "{k_line} vs {k_radial}");
    assert!(k_rigid > 3.5 * k_radial, "{k_rigid} vs {k_radial}");
    // a rigid footprint only stiffens (measured +40 %)
    assert!(k_rigid > 1.3 * k_line && k_rigid < 1.6 * k_line);
    // with plates 0.3 m thick the webs govern; radial webs of the posts'
    // volume ((r_o − r_i) t_w = 2 α r_m d) are still 2.8× softer (measured
    // 1.16e9 / 4.19e8): the posts are short, so shear takes a good part of
    // their compliance
    let thick = ShellProps {
        thickness: 0.3,
        ..Default::default()
    };
    let post = post_1p5mw(PostJoint::Line);
    let t_w = 2.0 * post.half_angle * post.mid_radius * post.depth / (0.70 - 0.18);
    let spec = carrier_1p5mw(t_w);
    let k_radial = torsional_stiffness(&generators::carrier(&spec, &thick).unwrap());
    let m = generators::carrier_with(&spec, &WebStyle::Posts(post), &thick).unwrap();
    let k_posts = torsional_stiffness(&m);
    assert!(k_posts > 2.5 * k_radial, "{k_posts} vs {k_radial}");
}

#[test]
fn free_post_carrier_has_six_rigid_modes() {
    use generators::{PostJoint, PostSpec, WebStyle};
    let p = ShellProps::default();
    let spec = CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: 0.1,
            outer_radius: 0.4,
            z: 0.0,
            n_circ: 3,
            n_radial: 2,
            holes: Some(HolePattern {
                count: 3,
                pitch_radius: 0.25,
                radius: 0.05,
                n_ring: 1,
            }),
        },
        separation: 0.2,
        web_thickness: 0.02,
        n_web: 2,
    };
    for joint in [PostJoint::Line, PostJoint::RigidFootprint] {
        let post = PostSpec {
            mid_radius: 0.25,
            depth: 0.06,
            half_angle: 10f64.to_radians(),
            n_width: 1,
            joint,
        };
        let mesh = generators::carrier_with(&spec, &WebStyle::Posts(post), &p).unwrap();
        let ev = dense_free_eigenvalues(&mesh);
        if joint == PostJoint::Line {
            assert_eq!(zero_count(&ev), 6, "{joint:?}: {:?}", &ev[..10]);
        } else {
            // the rigid footprint's 10⁵ E puts the largest eigenvalue far
            // up; count by the gap instead
            assert!(ev[5].abs() < 1e-2 * ev[6], "{joint:?}: {:?}", &ev[..10]);
            assert!(ev[6] > 0.0);
        }
    }
}
