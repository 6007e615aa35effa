//! VTU export read back by an independent parser (vtkio).

use fe_core::mesh::Mesh;
use fe_io::{NodalField, read_inp, vtu_string, write_vtu};
use vtkio::model::{Attribute, CellType, DataSet, Piece, VertexNumbers};

fn mesh(name: &str) -> Mesh {
    read_inp(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .mesh
}

/// Parse `text` with vtkio; return the single inline piece.
fn parse(text: &str) -> vtkio::model::UnstructuredGridPiece {
    let vtk = vtkio::Vtk::parse_xml(text.as_bytes()).unwrap();
    match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } => {
            assert_eq!(pieces.len(), 1);
            match pieces.pop().unwrap() {
                Piece::Inline(p) => *p,
                _ => panic!("piece not inline"),
            }
        }
        _ => panic!("not an unstructured grid"),
    }
}

fn point_array(p: &vtkio::model::UnstructuredGridPiece, name: &str) -> Vec<f64> {
    for a in &p.data.point {
        if let Attribute::DataArray(d) = a {
            if d.name == name {
                return d.data.cast_into::<f64>().unwrap();
            }
        }
    }
    panic!("no point array {name}");
}

#[test]
fn mixed_mesh_with_mode_shape() {
    let m = mesh("mixed.inp");
    let n = m.nodes.len();
    // A made-up mode shape: ux = node index, θz = −node index.
    let mut v = vec![0.0; 6 * n];
    for i in 0..n {
        v[6 * i] = i as f64;
        v[6 * i + 5] = -(i as f64) * 1e-3;
    }
    let fields = [
        NodalField::from_dofs("mode_1", v.clone()),
        NodalField::scalar("temperature", vec![20.0; n]),
    ];
    let text = vtu_string(&m, &fields).unwrap();
    let p = parse(&text);
    assert_eq!(p.num_points(), n);
    let pts = p.points.cast_into::<f64>().unwrap();
    for (i, node) in m.nodes.iter().enumerate() {
        assert_eq!(pts[3 * i..3 * i + 3], node.xyz);
    }
    assert_eq!(
        p.cells.types,
        vec![CellType::QuadraticQuad, CellType::QuadraticEdge]
    );
    match &p.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => {
            assert_eq!(offsets, &vec![8, 11]);
            // S8 in Abaqus order; B32 (Abaqus 3, 9, 10 = end, mid, end) as VTK end, end, mid.
            let idx = |id: u64| m.node_index(id).unwrap() as u64;
            let want: Vec<u64> = [1, 3, 5, 7, 2, 4, 6, 8, 3, 10, 9]
                .iter()
                .map(|&i| idx(i))
                .collect();
            assert_eq!(connectivity, &want);
        }
        other => panic!("{other:?}"),
    }
    let t = point_array(&p, "mode_1");
    let r = point_array(&p, "mode_1_rotation");
    assert_eq!(t.len(), 3 * n);
    for i in 0..n {
        assert_eq!(t[3 * i], v[6 * i]);
        assert_eq!(r[3 * i + 2], v[6 * i + 5]);
    }
    assert_eq!(point_array(&p, "temperature"), vec![20.0; n]);
    let ids = point_array(&p, "node_id");
    assert_eq!(ids[9], 10.0);
    assert_eq!(p.data.cell.len(), 2);
}

#[test]
fn beam_frame_to_file() {
    let m = mesh("frame.inp");
    let disp: Vec<[f64; 3]> = m.nodes.iter().map(|p| [p.xyz[2], 0.0, 0.0]).collect();
    let path = std::env::temp_dir().join(format!("fe-io-frame-{}.vtu", std::process::id()));
    write_vtu(&m, &[NodalField::vector("displacement", &disp)], &path).unwrap();
    let vtk = vtkio::Vtk::import(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    match vtk.data {
        DataSet::UnstructuredGrid { pieces, .. } => match &pieces[0] {
            Piece::Inline(p) => {
                assert_eq!(p.num_points(), 7);
                assert_eq!(p.cells.types, vec![CellType::Line; 6]);
                assert_eq!(point_array(p, "displacement")[3], 1.0);
            }
            _ => panic!(),
        },
        _ => panic!(),
    }
}

#[test]
fn bad_fields_are_errors() {
    let m = mesh("frame.inp");
    let e = vtu_string(&m, &[NodalField::from_dofs("u", vec![0.0; 5])]).unwrap_err();
    assert!(
        e.to_string()
            .contains("7 nodes × 6 components = 42 expected"),
        "{e}"
    );
    let mut v = vec![0.0; 42];
    v[13] = f64::NAN;
    let e = vtu_string(&m, &[NodalField::from_dofs("u", v)]).unwrap_err();
    assert!(
        e.to_string()
            .contains("not finite at node id 3 (component 2)"),
        "{e}"
    );
    let e = vtu_string(&m, &[NodalField::scalar("node_id", vec![0.0; 7])]).unwrap_err();
    assert!(e.to_string().contains("two point-data arrays"), "{e}");
    let e = write_vtu(&m, &[NodalField::scalar("", vec![0.0; 7])], "/tmp/x.vtu").unwrap_err();
    assert!(
        e.to_string().starts_with("/tmp/x.vtu:0: cannot write"),
        "{e}"
    );
}

#[test]
fn names_are_xml_escaped() {
    let m = mesh("frame.inp");
    let text = vtu_string(&m, &[NodalField::scalar("a<b>&\"c\"", vec![1.0; 7])]).unwrap();
    assert!(text.contains("Name=\"a&lt;b&gt;&amp;&quot;c&quot;\""));
    let p = parse(&text);
    assert_eq!(point_array(&p, "a<b>&\"c\""), vec![1.0; 7]);
}

#[test]
fn mesh_with_directly_pushed_nodes_exports() {
    let mut m = mesh("frame.inp");
    let mut raw = Mesh::new();
    raw.nodes = m.nodes.clone();
    raw.blocks = std::mem::take(&mut m.blocks);
    let p = parse(&vtu_string(&raw, &[]).unwrap());
    assert_eq!(p.num_points(), 7);
    raw.nodes.push(raw.nodes[0].clone());
    let e = vtu_string(&raw, &[]).unwrap_err().to_string();
    assert!(e.contains("node id 1 appears twice"), "{e}");
}
