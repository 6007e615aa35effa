//! One test per keyword and per bad-input case. Every error must name
//! `file:line`.

use fe_core::dof::Dof;
use fe_core::mesh::{BeamShape, ElementType, Section, Step};
use fe_io::{InpError, parse_inp, parse_inp_bytes, read_inp};

const FILE: &str = "t.inp";

/// A minimal valid beam model; tests append to or edit it.
const BASE: &str = "\
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 2, 0, 0
*ELEMENT, TYPE=B31, ELSET=E
1, 1, 2
2, 2, 3
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850
*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC
0.05
0, 1, 0
";

fn ok(text: &str) -> fe_io::ReadResult {
    match parse_inp(text, FILE) {
        Ok(r) => r,
        Err(e) => panic!("expected Ok, got {e}"),
    }
}

/// Parse, expect an error at `line`, containing `needle`; returns the message.
fn err_at(text: &str, line: usize, needle: &str) -> String {
    let e = match parse_inp(text, FILE) {
        Ok(_) => panic!("expected an error containing {needle:?}"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("{FILE}:{line}: ")),
        "error {msg:?} should start with {FILE}:{line}:"
    );
    assert!(
        msg.contains(needle),
        "error {msg:?} should contain {needle:?}"
    );
    assert!(!msg.contains('\n'), "error must be one line: {msg:?}");
    assert_eq!(e.loc().line, line);
    msg
}

/// Replace the first occurrence of `from` in BASE.
fn base_with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

// ---- keywords ---------------------------------------------------------

#[test]
fn base_model_reads() {
    let r = ok(BASE);
    let m = &r.mesh;
    assert_eq!(m.nodes.len(), 3);
    assert_eq!(m.nodes[2].xyz, [2.0, 0.0, 0.0]);
    assert_eq!(m.blocks.len(), 1);
    assert_eq!(m.blocks[0].kind, ElementType::B31);
    assert_eq!(m.blocks[0].elset.as_deref(), Some("E"));
    assert_eq!(m.blocks[0].connectivity, vec![vec![1, 2], vec![2, 3]]);
    assert_eq!(m.blocks[0].lines[1].line, 7);
    assert_eq!(m.element_sets["E"], vec![1, 2]);
    let steel = &m.materials["STEEL"];
    assert_eq!(
        (steel.young, steel.poisson, steel.density),
        (2.1e11, 0.3, 7850.0)
    );
    assert_eq!(steel.loc.line, 8);
    match &m.sections[0] {
        Section::Beam {
            shape, orientation, ..
        } => {
            assert_eq!(*shape, BeamShape::Circle { radius: 0.05 });
            assert_eq!(*orientation, Some([0.0, 1.0, 0.0]));
        }
        s => panic!("{s:?}"),
    }
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn node_missing_coordinates_default_to_zero_and_nset_param() {
    let r = ok(&base_with(
        "3, 2, 0, 0",
        "3, 2\n*NODE, NSET=EXTRA\n4, 1, 1,",
    ));
    assert_eq!(r.mesh.nodes[2].xyz, [2.0, 0.0, 0.0]);
    assert_eq!(r.mesh.nodes[3].xyz, [1.0, 1.0, 0.0]);
    assert_eq!(r.mesh.node_sets["EXTRA"], vec![4]);
}

#[test]
fn fortran_exponent_is_accepted() {
    let r = ok(&base_with("3, 2, 0, 0", "3, 2.0D0, 0, 0"));
    assert_eq!(r.mesh.nodes[2].xyz[0], 2.0);
}

#[test]
fn element_continuation_lines() {
    let r = ok(&base_with("2, 2, 3", "2,\n2,\n3"));
    assert_eq!(r.mesh.blocks[0].connectivity[1], vec![2, 3]);
    assert_eq!(
        r.mesh.blocks[0].lines[1].line, 7,
        "element line is its first line"
    );
    // Without trailing commas the element still continues to its node count.
    let r = ok(&base_with("2, 2, 3", "2, 2\n3"));
    assert_eq!(r.mesh.blocks[0].connectivity[1], vec![2, 3]);
}

#[test]
fn b32_and_s8_and_s8r_types() {
    let text = "\
*NODE
1,0,0,0
2,1,0,0
3,1,1,0
4,0,1,0
5,.5,0,0
6,1,.5,0
7,.5,1,0
8,0,.5,0
9,2,0,0
10,3,0,0
11,0,2,0
12,1,2,0
13,.5,2,0
14,0,1.5,0
15,1,1.5,0
*ELEMENT, TYPE=S8, ELSET=A
1, 1, 2, 3, 4, 5, 6, 7, 8
*ELEMENT, TYPE=S8R, ELSET=B
2, 4, 3, 12, 11, 7, 15, 13, 14
*ELEMENT, TYPE=B32, ELSET=C
3, 2, 9, 10
*MATERIAL, NAME=M
*ELASTIC
1e9, 0.25
*DENSITY
1000
*SHELL SECTION, ELSET=A, MATERIAL=M
0.01
*SHELL SECTION, ELSET=B, MATERIAL=M
0.02, 5
*BEAM SECTION, ELSET=C, MATERIAL=M, SECTION=PIPE
0.1, 0.01
";
    let r = ok(text);
    let kinds: Vec<_> = r.mesh.blocks.iter().map(|b| b.kind).collect();
    assert_eq!(
        kinds,
        vec![ElementType::S8, ElementType::S8R, ElementType::B32]
    );
    assert_eq!(r.mesh.sections.len(), 3);
    match &r.mesh.sections[1] {
        Section::Shell { thickness, .. } => assert_eq!(*thickness, 0.02),
        s => panic!("{s:?}"),
    }
    match &r.mesh.sections[2] {
        Section::Beam {
            shape, orientation, ..
        } => {
            assert_eq!(
                *shape,
                BeamShape::Pipe {
                    outer_radius: 0.1,
                    thickness: 0.01
                }
            );
            assert_eq!(*orientation, None);
        }
        s => panic!("{s:?}"),
    }
}

#[test]
fn rect_section() {
    let r = ok(&base_with("SECTION=CIRC\n0.05", "SECTION=RECT\n0.1, 0.2"));
    match &r.mesh.sections[0] {
        Section::Beam { shape, .. } => assert_eq!(
            *shape,
            BeamShape::Rectangle {
                width_y: 0.1,
                height_z: 0.2
            }
        ),
        s => panic!("{s:?}"),
    }
}

#[test]
fn general_section_with_keyword_continuation() {
    let r = ok(&base_with(
        "*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05",
        "*BEAM GENERAL SECTION, ELSET=E, MATERIAL=STEEL,\n SECTION=GENERAL, KY=0.9, KZ=0.8\n1e-2, 2e-5, 0, 3e-5, 4e-5",
    ));
    match &r.mesh.sections[0] {
        Section::Beam { shape, .. } => assert_eq!(
            *shape,
            BeamShape::General {
                area: 1e-2,
                iy: 2e-5,
                iz: 3e-5,
                j: 4e-5,
                ky: 0.9,
                kz: 0.8
            }
        ),
        s => panic!("{s:?}"),
    }
    assert!(r.warnings.is_empty());
    // Missing shear coefficients: 5/6 with a warning.
    let r = ok(&base_with(
        "*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05",
        "*BEAM GENERAL SECTION, ELSET=E, MATERIAL=STEEL\n1e-2, 2e-5, 0, 3e-5, 4e-5",
    ));
    assert_eq!(r.warnings.len(), 2);
    assert!(r.warnings[0].to_string().starts_with("t.inp:13: warning:"));
}

#[test]
fn sets_lists_generate_and_set_references() {
    let extra = "\
*NSET, NSET=A, GENERATE
1, 3, 2
*NSET, NSET=B
2, A,
*ELSET, ELSET=ALL, GENERATE
1, 2
*nset, nset=a
3
";
    let r = ok(&format!("{BASE}{extra}"));
    assert_eq!(r.mesh.node_sets["A"], vec![1, 3]);
    assert_eq!(r.mesh.node_sets["B"], vec![1, 2, 3]);
    assert_eq!(r.mesh.element_sets["ALL"], vec![1, 2]);
}

#[test]
fn boundary_node_set_range_and_types() {
    let extra = "\
*NSET, NSET=ENDS
1, 3
*BOUNDARY
ENDS, 1, 3
1, 4
3, 4, 6, 0.0
2, PINNED
";
    let r = ok(&format!("{BASE}{extra}"));
    let bc = &r.mesh.boundary;
    assert_eq!(bc.len(), 3);
    assert_eq!(bc[0].node, 1);
    assert_eq!(bc[0].dofs, vec![Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx]);
    assert_eq!(bc[0].loc.line, 19);
    assert_eq!(bc[1].node, 3);
    assert_eq!(bc[1].dofs, Dof::ALL.to_vec());
    assert_eq!(bc[2].node, 2);
    assert_eq!(bc[2].dofs, vec![Dof::Ux, Dof::Uy, Dof::Uz]);
    let r = ok(&format!("{BASE}*BOUNDARY\n1, ENCASTRE\n"));
    assert_eq!(r.mesh.boundary[0].dofs, Dof::ALL.to_vec());
}

#[test]
fn steps_frequency_and_static() {
    let extra = "\
*STEP
*STATIC
0.1, 1.0
*END STEP
*STEP, PERTURBATION
*FREQUENCY, EIGENSOLVER=LANCZOS
12, , 100.
*END STEP
";
    let r = ok(&format!("{BASE}{extra}"));
    assert_eq!(
        r.mesh.steps,
        vec![Step::Static, Step::Frequency { modes: 12 }]
    );
    assert_eq!(r.mesh.requested_modes(), Some(12));
}

#[test]
fn utf8_byte_order_mark_is_ignored() {
    let r = ok(&format!("\u{feff}{BASE}"));
    assert_eq!(r.mesh.nodes.len(), 3);
}

#[test]
fn comments_blank_lines_mixed_case_crlf() {
    let text = BASE
        .replace("*NODE", "** comment\n\n*node")
        .replace("*BEAM SECTION, ELSET=E", "*Beam  Section,elset=e")
        .replace('\n', "\r\n");
    let r = ok(&text);
    assert_eq!(r.mesh.sections.len(), 1);
    assert_eq!(r.mesh.sections[0].elset(), "E");
}

#[test]
fn skipped_and_unknown_keywords_warn_with_location() {
    let text = format!(
        "*HEADING\nmy model, with a comma\n{BASE}*CLOAD\n2, 2, 1000.\n*FOO, BAR=1\n1, 2, 3\n*STEP\n*FREQUENCY\n3\n*NODE PRINT\nU\n*END STEP\n"
    );
    let r = ok(&text);
    let w: Vec<String> = r.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(w.len(), 4, "{w:?}");
    assert!(w[0].starts_with("t.inp:1: warning: *HEADING skipped"));
    assert!(w[1].starts_with("t.inp:18: warning: *CLOAD"));
    assert!(w[2].starts_with("t.inp:20: warning: unknown keyword *FOO"));
    assert!(w[3].starts_with("t.inp:25: warning: *NODE PRINT"));
}

#[test]
fn unknown_material_option_keeps_material_open() {
    let r = ok(&base_with("*DENSITY", "*EXPANSION\n1.2e-5\n*DENSITY"));
    assert_eq!(r.mesh.materials["STEEL"].density, 7850.0);
    assert_eq!(r.warnings.len(), 1);
}

#[test]
fn include_relative_to_including_file() {
    let dir = std::env::temp_dir().join(format!("fe-io-include-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/nodes.inp"), "3, 2, 0, 0\n").unwrap();
    std::fs::write(
        dir.join("main.inp"),
        base_with("3, 2, 0, 0", "*INCLUDE, INPUT=sub/nodes.inp"),
    )
    .unwrap();
    let r = read_inp(dir.join("main.inp")).unwrap();
    assert_eq!(r.mesh.nodes.len(), 3);
    // An include cycle is stopped by the depth cap with a located error.
    std::fs::write(dir.join("loop.inp"), "*INCLUDE, INPUT=loop.inp\n").unwrap();
    let e = read_inp(dir.join("loop.inp")).unwrap_err().to_string();
    assert!(
        e.contains("loop.inp:1:") && e.contains("nested deeper"),
        "{e}"
    );
    // A missing include names the *INCLUDE line.
    std::fs::write(dir.join("miss.inp"), "*NODE\n*INCLUDE, INPUT=nope.inp\n").unwrap();
    let e = read_inp(dir.join("miss.inp")).unwrap_err().to_string();
    assert!(e.contains("miss.inp:2: cannot read"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let e = read_inp("/nonexistent/x.inp").unwrap_err().to_string();
    assert!(e.starts_with("/nonexistent/x.inp:0: cannot read"), "{e}");
}

// ---- bad input ----------------------------------------------------------

#[test]
fn empty_and_comment_only_files() {
    err_at("", 1, "no keyword lines");
    err_at("** only a comment\n\n", 2, "no keyword lines");
    err_at("*HEADING\nx\n", 2, "no *NODE data");
    err_at("*NODE\n1, 0, 0, 0\n", 2, "no *ELEMENT data");
    err_at("*NODE\n1, 0, 0, 0", 2, "no *ELEMENT data");
}

#[test]
fn truncated_files() {
    // The file ends inside an S8 element's node list.
    let cut = "*NODE\n1,0,0,0\n*ELEMENT, TYPE=S8\n1, 1, 2, 3,\n";
    err_at(cut, 4, "element 1 has 3 of the 8 nodes");
    // Keywords that need a data line.
    err_at(&base_with("0.05\n0, 1, 0\n", ""), 13, "expects a data line");
    let s = BASE.split("*DENSITY").next().unwrap().to_string() + "*DENSITY\n";
    err_at(&s, 11, "*DENSITY expects a data line");
    err_at(&format!("{BASE}*STEP\n*FREQUENCY\n"), 17, "number of modes");
    // A truncated file in the middle of the node list: missing nodes.
    let cut = &BASE[..BASE.find("3, 2, 0, 0").unwrap()];
    let text = format!("{cut}*ELEMENT, TYPE=B31\n1, 1, 3\n");
    err_at(&text, 5, "references node 3, which is not defined");
    // Step without end: warning only.
    let r = ok(&format!("{BASE}*STEP\n*FREQUENCY\n5\n"));
    assert!(r.warnings[0].to_string().contains("not closed"));
}

#[test]
fn non_numeric_nan_and_infinite_coordinates() {
    err_at(
        &base_with("2, 1, 0, 0", "2, 1, abc, 0"),
        3,
        "node 2 y coordinate",
    );
    err_at(&base_with("2, 1, 0, 0", "2, NaN, 0, 0"), 3, "not finite");
    err_at(&base_with("2, 1, 0, 0", "2, 1, 0, inf"), 3, "not finite");
    err_at(&base_with("2, 1, 0, 0", "2, 1, 0, 1e999"), 3, "not finite");
    err_at(&base_with("2, 1, 0, 0", "x2, 1, 0, 0"), 3, "node id");
    err_at(
        &base_with("2, 1, 0, 0", "0, 1, 0, 0"),
        3,
        "positive integer",
    );
    err_at(&base_with("2, 1, 0, 0", "2, 1, 0, 0, 5"), 3, "5 fields");
}

#[test]
fn nan_anywhere() {
    err_at(&base_with("2.1e11, 0.3", "nan, 0.3"), 10, "not finite");
    err_at(&base_with("7850", "inf"), 12, "not finite");
    err_at(&base_with("0.05\n", "NaN\n"), 14, "not finite");
    err_at(&base_with("0, 1, 0", "0, nan, 0"), 15, "not finite");
}

#[test]
fn duplicate_ids() {
    let m = err_at(
        &base_with("3, 2, 0, 0", "2, 2, 0, 0"),
        4,
        "duplicate node id 2",
    );
    assert!(m.contains("first defined at t.inp:3"));
    err_at(
        &base_with("2, 2, 3", "1, 2, 3"),
        7,
        "duplicate element id 1",
    );
    err_at(
        &base_with("*BEAM", "*MATERIAL, NAME=steel\n*BEAM"),
        13,
        "duplicate material STEEL",
    );
}

#[test]
fn elements_referencing_missing_nodes() {
    err_at(&base_with("2, 2, 3", "2, 2, 9"), 7, "references node 9");
}

#[test]
fn degenerate_elements() {
    err_at(&base_with("2, 2, 3", "2, 2, 2"), 7, "node 2 appears twice");
    err_at(&base_with("3, 2, 0, 0", "3, 1, 0, 0"), 7, "zero length");
    err_at(
        &base_with("0, 1, 0\n", "1, 0, 0\n"),
        6,
        "parallel to the beam axis",
    );
    err_at(&base_with("0, 1, 0\n", "0, 0, 0\n"), 15, "zero vector");
    err_at(&base_with("2, 2, 3", "2, 2, 3, 1"), 7, "lists 3 nodes");
}

#[test]
fn unknown_element_types() {
    err_at(
        &base_with("TYPE=B31", "TYPE=C3D8"),
        5,
        "unsupported element type 'C3D8'",
    );
    err_at(&base_with("TYPE=B31, ", ""), 5, "needs TYPE=");
}

#[test]
fn missing_materials_sections_and_sets() {
    err_at(
        &base_with("MATERIAL=STEEL", "MATERIAL=ALU"),
        13,
        "material ALU",
    );
    err_at(
        &base_with("ELSET=E, MATERIAL", "ELSET=F, MATERIAL"),
        13,
        "element set F",
    );
    let no_section = BASE.split("*BEAM").next().unwrap();
    err_at(no_section, 6, "element 1 (B31) has no section");
    err_at(&base_with("*DENSITY\n7850\n", ""), 8, "no *DENSITY");
    err_at(&base_with("*ELASTIC\n2.1e11, 0.3\n", ""), 8, "no *ELASTIC");
    err_at(
        &base_with("*MATERIAL, NAME=STEEL\n", ""),
        8,
        "outside a *MATERIAL",
    );
    err_at(
        &base_with(
            "SECTION=CIRC\n0.05",
            "SECTION=CIRC\n0.05\n*SHELL SECTION, ELSET=E, MATERIAL=STEEL\n0.01",
        ),
        15,
        "duplicate section assignment of element 1",
    );
    err_at(
        &base_with("*NODE\n", "*ELSET, ELSET=Q\nBOGUS\n*NODE\n"),
        2,
        "element set BOGUS is not defined",
    );
    err_at(
        &format!("{BASE}*ELSET, ELSET=Q\n7\n"),
        17,
        "lists element 7",
    );
    err_at(
        &format!("{BASE}*NSET, NSET=Q, GENERATE\n1, 5\n"),
        17,
        "lists node 4",
    );
    err_at(
        &base_with(
            "*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05\n0, 1, 0",
            "*SHELL SECTION, ELSET=E, MATERIAL=STEEL\n0.01",
        ),
        6,
        "is a *SHELL SECTION",
    );
}

#[test]
fn non_physical_values() {
    err_at(
        &base_with("2.1e11, 0.3", "0, 0.3"),
        10,
        "Young's modulus E = 0",
    );
    err_at(&base_with("2.1e11, 0.3", "-1e9, 0.3"), 10, "must be > 0");
    err_at(&base_with("2.1e11, 0.3", "2.1e11, 0.5"), 10, "in (-1, 0.5)");
    err_at(&base_with("2.1e11, 0.3", "2.1e11, -1"), 10, "in (-1, 0.5)");
    err_at(
        &base_with("2.1e11, 0.3", "2.1e11"),
        10,
        "missing Poisson's ratio",
    );
    err_at(&base_with("7850", "0"), 12, "density rho = 0");
    err_at(&base_with("7850", "-7850"), 12, "density");
    err_at(&base_with("0.05\n", "-0.05\n"), 14, "radius");
    err_at(
        &base_with("SECTION=CIRC\n0.05", "SECTION=PIPE\n0.05, 0.05"),
        14,
        "< outer radius",
    );
    err_at(
        &base_with("SECTION=CIRC\n0.05", "SECTION=PIPE\n0.05, 0"),
        14,
        "wall thickness",
    );
    err_at(
        &base_with("SECTION=CIRC\n0.05", "SECTION=RECT\n0.05, 0"),
        14,
        "height",
    );
    err_at(
        &base_with("SECTION=CIRC\n0.05", "SECTION=BOX\n0.05"),
        13,
        "SECTION=BOX not supported",
    );
    let shell = BASE
        .replace("TYPE=B31", "TYPE=S8")
        .replace("1, 1, 2\n2, 2, 3", "1,1,2,3,4,5,6,7,8");
    let shell = shell.replace(
        "3, 2, 0, 0",
        "3,1,1,0\n4,0,1,0\n5,.5,0,0\n6,1,.5,0\n7,.5,1,0\n8,0,.5,0",
    );
    let shell = shell.replace(
        "*BEAM SECTION, ELSET=E, MATERIAL=STEEL, SECTION=CIRC\n0.05\n0, 1, 0\n",
        "*SHELL SECTION, ELSET=E, MATERIAL=STEEL\n0\n",
    );
    err_at(&shell, 18, "shell thickness = 0");
}

#[test]
fn boundary_errors() {
    err_at(
        &format!("{BASE}*BOUNDARY\n9, 1, 6\n"),
        17,
        "node 9, which is not defined",
    );
    err_at(&format!("{BASE}*BOUNDARY\nFIX, 1, 6\n"), 17, "node set FIX");
    err_at(
        &format!("{BASE}*BOUNDARY\n1, 1, 3, 0.001\n"),
        17,
        "non-zero prescribed displacement not supported",
    );
    err_at(&format!("{BASE}*BOUNDARY\n1, 1, 7\n"), 17, "DOFs 1..6");
    err_at(
        &format!("{BASE}*BOUNDARY\n1, 3, 1\n"),
        17,
        "last DOF 1 < first DOF 3",
    );
    err_at(&format!("{BASE}*BOUNDARY\n1\n"), 17, "first DOF");
    err_at(
        &format!("{BASE}*BOUNDARY\n1, CLAMPED\n"),
        17,
        "boundary type",
    );
}

#[test]
fn structure_errors() {
    err_at(&format!("1, 2, 3\n{BASE}"), 1, "before any keyword");
    err_at(&format!("{BASE}*FREQUENCY\n3\n"), 16, "outside a *STEP");
    err_at(&format!("{BASE}*STEP\n*STEP\n"), 17, "inside the step");
    err_at(&format!("{BASE}*STEP\n1\n"), 17, "after *STEP");
    err_at(
        &format!("{BASE}*STEP\n*FREQUENCY\nzero\n"),
        18,
        "number of modes",
    );
    err_at(
        &format!("{BASE}*STEP\n*FREQUENCY\n0\n"),
        18,
        "positive integer",
    );
    err_at(&format!("{BASE}*NSET\n1\n"), 16, "needs NSET=");
    err_at(
        &format!("{BASE}*NSET, NSET=G, GENERATE\n5, 1\n"),
        17,
        "last < first",
    );
    err_at(
        &format!("{BASE}*NSET, NSET=G, GENERATE\n1, 99999999999\n"),
        17,
        "more than 20000000 members",
    );
    err_at(&format!("{BASE}*\n"), 16, "without a keyword name");
    err_at(
        &base_with("*ELASTIC", "*ELASTIC, TYPE=ORTHOTROPIC"),
        9,
        "isotropic only",
    );
    err_at(&base_with("2, 2, 3", "2, 2,, 3"), 7, "empty node field");
}

#[test]
fn binary_garbage() {
    err_at("*NODE\n1, 0\u{0}, 0\n", 2, "control byte 0x00");
    let e = parse_inp_bytes(b"*NODE\n1, 0, 0\n\xff\xfe\x00garbage", FILE).unwrap_err();
    let m = e.to_string();
    assert!(m.starts_with("t.inp:3: not a text file"), "{m}");
    assert!(matches!(e, InpError::NotText { .. }));
}

#[test]
fn self_referencing_sets_stay_small() {
    // Each line would double the set if repeats were kept.
    let mut text = format!("{BASE}*NSET, NSET=A\n1, 2\n");
    for _ in 0..200 {
        text.push_str("A, A, A\n");
    }
    let r = ok(&text);
    assert_eq!(r.mesh.node_sets["A"], vec![1, 2]);
    // The total work cap turns a huge input into a located error.
    let text =
        format!("{BASE}*NSET, NSET=A, GENERATE\n1, 5\n*NSET, NSET=B, GENERATE\n1, 99999999999\n");
    err_at(&text, 19, "more than");
}

#[test]
fn beam_section_on_a_shell_element() {
    let text = base_with(
        "*ELEMENT, TYPE=B31, ELSET=E\n1, 1, 2\n2, 2, 3",
        "*ELEMENT, TYPE=S8R, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8",
    )
    .replace(
        "3, 2, 0, 0",
        "3,1,1,0\n4,0,1,0\n5,.5,0,0\n6,1,.5,0\n7,.5,1,0\n8,0,.5,0",
    );
    err_at(&text, 11, "is a S8R shell but its section");
}

#[test]
fn include_with_element_data_and_errors_in_included_file() {
    let dir = std::env::temp_dir().join(format!("fe-io-include2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The included file holds the continuation of an element line.
    std::fs::write(dir.join("conn.inp"), "** part of element 2\n3\n").unwrap();
    std::fs::write(
        dir.join("main.inp"),
        base_with("2, 2, 3", "2, 2,\n*INCLUDE, INPUT=conn.inp"),
    )
    .unwrap();
    let r = read_inp(dir.join("main.inp")).unwrap();
    assert_eq!(r.mesh.blocks[0].connectivity[1], vec![2, 3]);
    // An error inside the included file names it and its line.
    std::fs::write(dir.join("bad.inp"), "\n4, x, 0, 0\n").unwrap();
    std::fs::write(
        dir.join("main2.inp"),
        base_with("3, 2, 0, 0", "3, 2, 0, 0\n*INCLUDE, INPUT=bad.inp"),
    )
    .unwrap();
    let e = read_inp(dir.join("main2.inp")).unwrap_err().to_string();
    assert!(
        e.contains("bad.inp:2: cannot read node 4 x coordinate"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_changing_keywords_are_errors() {
    for kw in [
        "*PART, NAME=P",
        "*INSTANCE, NAME=I, PART=P",
        "*EQUATION",
        "*TRANSFORM, NSET=A",
        "*RIGID BODY, NSET=A",
        "*PARAMETER",
    ] {
        err_at(&format!("{BASE}{kw}\n"), 16, "changes the model");
    }
    err_at(&base_with("*NODE", "*NODE, SYSTEM=C"), 1, "SYSTEM=");
    assert!(parse_inp(&base_with("*NODE", "*NODE, SYSTEM=R"), FILE).is_ok());
}

#[test]
fn frequency_range_is_warned_about() {
    let r = ok(&format!(
        "{BASE}*STEP\n*FREQUENCY\n4, 0.0, 100.0\n*END STEP\n"
    ));
    assert_eq!(r.mesh.requested_modes(), Some(4));
    assert!(
        r.warnings[0]
            .to_string()
            .starts_with("t.inp:18: warning: *FREQUENCY range")
    );
}
