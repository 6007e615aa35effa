//! The sample files under `tests/data/` and the `.inp` round trip.

use fe_core::dof::Dof;
use fe_core::mesh::{
    BeamShape, BoundaryCondition, ElementBlock, ElementType, Material, Mesh, Section, SourceLoc,
    Step,
};
use fe_io::{canonicalize, inp_string, parse_inp, read_inp, strip_locations, write_inp};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn read(name: &str) -> fe_io::ReadResult {
    match read_inp(data(name)) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

/// Write `mesh`, read it back, and compare without source locations.
fn round_trip(mesh: &Mesh) -> Mesh {
    let text = inp_string(mesh).unwrap();
    let back = match parse_inp(&text, "roundtrip.inp") {
        Ok(r) => r,
        Err(e) => panic!("{e}\n{text}"),
    };
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    for line in text.lines() {
        assert!(line.len() <= 132, "line longer than CalculiX's 132: {line}");
    }
    back.mesh
}

fn same(a: &Mesh, b: &Mesh) {
    let (mut a, mut b) = (a.clone(), b.clone());
    strip_locations(&mut a);
    strip_locations(&mut b);
    assert_eq!(a, b);
}

#[test]
fn frame_sample() {
    let r = read("frame.inp");
    let m = &r.mesh;
    assert_eq!(m.nodes.len(), 7);
    assert_eq!(m.blocks.len(), 3);
    assert_eq!(m.n_elements(), 6);
    assert_eq!(m.node_sets["ALLN"].len(), 7);
    let shapes: Vec<&BeamShape> = m
        .sections
        .iter()
        .map(|s| match s {
            Section::Beam { shape, .. } => shape,
            Section::Shell { .. } => panic!("shell in frame"),
        })
        .collect();
    assert!(matches!(shapes[0], BeamShape::Circle { .. }));
    assert!(matches!(shapes[1], BeamShape::Pipe { .. }));
    assert!(matches!(shapes[2], BeamShape::Rectangle { .. }));
    assert_eq!(m.boundary.len(), 2);
    assert!(m.boundary.iter().all(|b| b.dofs == Dof::ALL));
    assert_eq!(m.requested_modes(), Some(6));
    // HEADING and NODE FILE are skipped with warnings.
    assert_eq!(r.warnings.len(), 2, "{:?}", r.warnings);
    assert!(r.warnings[0].loc.file.ends_with("frame.inp"));
    for b in &m.blocks {
        for e in &b.ids {
            assert!(m.section_of(*e, b).is_some());
        }
    }
}

#[test]
fn plate_sample() {
    let r = read("plate_s8r.inp");
    let m = &r.mesh;
    assert_eq!(m.n_elements(), 8);
    // Serendipity grid of 4 × 2 elements: (2·4+1)(2·2+1) − 4·2 nodes.
    assert_eq!(m.nodes.len(), 9 * 5 - 8);
    assert_eq!(m.blocks[0].kind, ElementType::S8R);
    assert_eq!(m.boundary.len(), 5);
    assert!(r.warnings.is_empty());
}

#[test]
fn mixed_sample() {
    let r = read("mixed.inp");
    let m = &r.mesh;
    assert_eq!(m.nodes.len(), 10);
    assert_eq!(m.nodes[8].xyz, [1.5, 0.0, 0.0]);
    assert_eq!(m.blocks[0].kind, ElementType::S8);
    assert_eq!(m.blocks[0].connectivity[0], vec![1, 3, 5, 7, 2, 4, 6, 8]);
    assert_eq!(m.blocks[1].kind, ElementType::B32);
    assert_eq!(m.node_sets["EDGE"], vec![1, 2, 3]);
    assert_eq!(m.node_sets["CORNER"], vec![1, 2, 3, 7, 8]);
    assert_eq!(m.element_sets["ALLE"], vec![1, 2]);
    assert_eq!(m.element_sets["SKIN"], vec![1]);
    assert_eq!(m.materials["STEEL"].poisson, 0.29);
    assert_eq!(m.steps, vec![Step::Static, Step::Frequency { modes: 4 }]);
    let dofs_of = |n: u64| {
        m.boundary
            .iter()
            .find(|b| b.node == n)
            .map(|b| b.dofs.clone())
    };
    assert_eq!(dofs_of(1), Some(Dof::ALL.to_vec()));
    assert_eq!(dofs_of(7), Some(vec![Dof::Rx, Dof::Ry, Dof::Rz]));
    assert_eq!(dofs_of(10), Some(vec![Dof::Ux]));
    // HEADING, EXPANSION, EL PRINT, FREQUENCY range.
    assert_eq!(r.warnings.len(), 4, "{:?}", r.warnings);
}

#[test]
fn samples_round_trip() {
    for name in ["frame.inp", "plate_s8r.inp", "mixed.inp"] {
        let m = read(name).mesh;
        same(&round_trip(&m), &m);
    }
}

#[test]
fn write_inp_to_file_and_read_back() {
    let m = read("mixed.inp").mesh;
    let path = std::env::temp_dir().join(format!("fe-io-rt-{}.inp", std::process::id()));
    write_inp(&m, &path).unwrap();
    let back = read_inp(&path).unwrap().mesh;
    same(&back, &m);
    let _ = std::fs::remove_file(&path);
}

/// A mesh as a generator (fe-shell) would build it, not in canonical form:
/// lower-case names, block ELSET missing from `element_sets`, unsorted set,
/// a BC split over two entries, a general section, awkward reals.
fn generated_mesh() -> Mesh {
    let mut m = Mesh::new();
    let pts = [
        [0.0, 0.0, 0.0],
        [0.1 + 0.2, 1e-300, -0.0],
        [1.0 / 3.0, 2.5e-7, 6.02214076e-3],
        [std::f64::consts::PI, -1.0, 1e-9],
    ];
    for (i, p) in pts.iter().enumerate() {
        m.add_node(1_000_000_000_000 + i as u64, *p).unwrap();
    }
    let ids: Vec<u64> = (0..4).map(|i| 1_000_000_000_000 + i).collect();
    m.blocks.push(ElementBlock {
        kind: ElementType::B31,
        elset: Some("shaft".into()),
        ids: vec![7, 3],
        connectivity: vec![vec![ids[0], ids[1]], vec![ids[2], ids[3]]],
        lines: Vec::new(),
    });
    m.blocks.push(ElementBlock {
        kind: ElementType::B32,
        elset: None,
        ids: vec![11],
        connectivity: vec![vec![ids[1], ids[2], ids[3]]],
        lines: vec![SourceLoc::default()],
    });
    m.element_sets.insert("Other".into(), vec![11, 11]);
    m.node_sets.insert("ends".into(), vec![ids[3], ids[0]]);
    m.materials.insert(
        "steel".into(),
        Material {
            name: "steel".into(),
            young: 2.1e11,
            poisson: 0.3,
            density: 7850.0,
            loc: SourceLoc::default(),
        },
    );
    m.sections.push(Section::Beam {
        elset: "SHAFT".into(),
        material: "steel".into(),
        shape: BeamShape::General {
            area: 1.0 / 7.0,
            iy: 2e-5,
            iz: 3e-5,
            j: 5e-5,
            ky: 0.9,
            kz: 5.0 / 6.0,
        },
        orientation: Some([0.0, 0.0, 1.0]),
        loc: SourceLoc::default(),
    });
    m.sections.push(Section::Beam {
        elset: "other".into(),
        material: "STEEL".into(),
        shape: BeamShape::Pipe {
            outer_radius: 0.3,
            thickness: 0.01,
        },
        orientation: None,
        loc: SourceLoc::default(),
    });
    m.boundary.push(BoundaryCondition {
        node: ids[0],
        dofs: vec![Dof::Rz, Dof::Ux],
        loc: SourceLoc::default(),
    });
    m.boundary.push(BoundaryCondition {
        node: ids[0],
        dofs: vec![Dof::Uy, Dof::Rx],
        loc: SourceLoc::default(),
    });
    m.steps = vec![Step::Frequency { modes: 30 }, Step::Static];
    m
}

#[test]
fn generated_mesh_round_trips_to_its_canonical_form() {
    let m = generated_mesh();
    let back = round_trip(&m);
    let mut canon = m.clone();
    canonicalize(&mut canon);
    same(&back, &canon);
    // Bit-exact reals.
    assert_eq!(back.nodes[1].xyz[0].to_bits(), (0.1f64 + 0.2).to_bits());
    assert_eq!(back.nodes[1].xyz[2].to_bits(), (-0.0f64).to_bits());
    // A second round trip is the identity.
    same(&round_trip(&back), &back);
}

#[test]
fn writer_rejects_unwritable_meshes() {
    let mut m = generated_mesh();
    let steel = m.materials.remove("steel").unwrap();
    m.materials.insert("bad name".into(), steel);
    let e = inp_string(&m).unwrap_err().to_string();
    assert!(e.contains("material name \"bad name\""), "{e}");
    let mut m = generated_mesh();
    m.nodes[0].xyz[0] = f64::NAN;
    let path = std::env::temp_dir().join("fe-io-never-written.inp");
    let e = write_inp(&m, &path).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}:0: cannot write: node", path.display())),
        "{e}"
    );
    assert!(!path.exists());
}
