//! Reader for Gmsh's MSH 4.1 ASCII format into the neutral [`Mesh`].
//!
//! What is read (Gmsh reference manual, "MSH file format", version 4.1):
//! `$MeshFormat` (4.1, ASCII only), `$PhysicalNames`, `$Entities` (the
//! physical tags of every point, curve, surface and volume), `$Nodes` and
//! `$Elements`; every other section is skipped.
//!
//! How it maps to flexdrive's mesh:
//! * node and element tags become node and element ids;
//! * the elements of the highest dimension present are the model: 8-node
//!   quadrangles (Gmsh type 16, "second order incomplete") become S8 shells,
//!   2- and 3-node lines (types 1 and 8) become B31 and B32 beams when the mesh
//!   holds no surface elements. Gmsh's quad-8 node order (corners, then the
//!   mid-side nodes of edges 1-2, 2-3, 3-4, 4-1) is Abaqus' S8 order; the
//!   3-node line (ends, then middle) is reordered to B32's (end, middle, end);
//! * elements of lower dimension (boundary lines, points) and every physical
//!   group define sets only: each physical group gives a node set of all the
//!   nodes of its elements, and a group of the model's dimension also gives an
//!   element set. Names are the `$PhysicalNames` names in upper case (as the
//!   `.inp` reader stores set names), or `PHYSICAL_<dim>_<tag>` for an
//!   unnamed group. A carrier's `BORE_A` or a ring's contact nodes are thus
//!   physical curves or points of the Gmsh model;
//! * MSH files carry no materials or sections: assign them with
//!   [`assign_shell_section`].
//!
//! Not read: the binary MSH variant (save with `Mesh.Binary = 0`), MSH 2.2
//! (save with `Mesh.MshFileVersion = 4.1`), 4-node and 9-node quadrangles and
//! triangles (flexdrive's shell is the 8-node S8: mesh with
//! `Mesh.ElementOrder = 2` and `Mesh.SecondOrderIncomplete = 1`), parametric
//! coordinates, partitioned entities, periodic links.
//!
//! Cost: one pass over the text, O(nodes + element nodes) time and memory;
//! no count read from the file is trusted for an allocation before the data
//! it announces has been read.
//!
//! Why hand-written: the `mshio` crate (0.4) does not parse
//! `$PhysicalNames`, which carry the set names flexdrive needs, and its own
//! notes list panics left on malformed input, which the workspace's
//! no-panic-on-input rule forbids.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use fe_core::mesh::{ElementBlock, ElementType, Material, Mesh, Section, SourceLoc};

use crate::error::InpError;

/// Read a Gmsh MSH 4.1 ASCII file into a mesh (nodes, elements, sets).
pub fn read_msh(path: impl AsRef<Path>) -> Result<Mesh, InpError> {
    let (name, bytes) = crate::reader::read_file(path.as_ref())?;
    parse_msh(crate::reader::to_text(&bytes, &name)?, &name)
}

/// Parse MSH 4.1 ASCII text; `file_name` is used in messages.
pub fn parse_msh(text: &str, file_name: &str) -> Result<Mesh, InpError> {
    let mut p = MshParser {
        lines: Lines::new(text, file_name),
        names: BTreeMap::new(),
        entity_groups: HashMap::new(),
        blocks: Vec::new(),
        mesh: Mesh::new(),
        seen_format: false,
    };
    p.sections()?;
    p.finish()
}

/// Give every shell element one section of `thickness_m` (m) and `material`
/// (an MSH file has neither). The section applies to a new element set
/// `ALL_SHELLS` holding every S8/S8R element.
pub fn assign_shell_section(mesh: &mut Mesh, thickness_m: f64, material: Material) {
    let ids: Vec<u64> = mesh
        .blocks
        .iter()
        .filter(|b| !b.kind.is_beam())
        .flat_map(|b| b.ids.iter().copied())
        .collect();
    mesh.element_sets.insert("ALL_SHELLS".into(), ids);
    assign_shell_section_to(mesh, "ALL_SHELLS", thickness_m, material);
}

/// Give the elements of the element set `elset` (a physical surface of an
/// MSH file) a shell section of `thickness_m` (m) and `material`, added to
/// the mesh's materials under its upper-case name. Returns `false`, and
/// changes nothing, when the mesh has no such element set.
pub fn assign_shell_section_to(
    mesh: &mut Mesh,
    elset: &str,
    thickness_m: f64,
    material: Material,
) -> bool {
    if !mesh.element_sets.contains_key(elset) {
        return false;
    }
    let name = material.name.to_ascii_uppercase();
    mesh.sections.push(Section::Shell {
        elset: elset.into(),
        material: name.clone(),
        thickness: thickness_m,
        loc: material.loc.clone(),
    });
    mesh.materials.insert(name, material);
    true
}

/// A line-oriented view of the text with 1-based line numbers.
struct Lines<'a> {
    iter: std::iter::Enumerate<std::str::Lines<'a>>,
    file: &'a str,
    line: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str, file: &'a str) -> Self {
        Lines {
            iter: text.lines().enumerate(),
            file,
            line: 0,
        }
    }

    fn loc(&self) -> SourceLoc {
        SourceLoc {
            file: self.file.to_string(),
            line: self.line,
        }
    }

    /// The next non-empty line, trimmed; `None` at the end of the text.
    fn next_line(&mut self) -> Option<&'a str> {
        for (i, l) in self.iter.by_ref() {
            self.line = i + 1;
            let t = l.trim();
            if !t.is_empty() {
                return Some(t);
            }
        }
        None
    }

    /// The next line, which must exist while `what` is unfinished.
    fn expect_line(&mut self, what: &str) -> Result<&'a str, InpError> {
        self.next_line().ok_or_else(|| InpError::Truncated {
            loc: self.loc(),
            message: format!("the file ends inside {what}"),
        })
    }

    /// The next line split into whitespace-separated fields.
    fn fields(&mut self, what: &str) -> Result<Vec<&'a str>, InpError> {
        Ok(self.expect_line(what)?.split_whitespace().collect())
    }

    fn int<T: std::str::FromStr>(&self, s: &str, what: &str) -> Result<T, InpError> {
        s.parse().map_err(|_| InpError::Number {
            loc: self.loc(),
            what: what.to_string(),
            text: shorten(s),
            expected: "an integer",
        })
    }

    fn real(&self, s: &str, what: &str) -> Result<f64, InpError> {
        let v: f64 = s.parse().map_err(|_| InpError::Number {
            loc: self.loc(),
            what: what.to_string(),
            text: shorten(s),
            expected: "a real number",
        })?;
        if !v.is_finite() {
            return Err(InpError::NonFinite {
                loc: self.loc(),
                what: what.to_string(),
                value: v,
            });
        }
        Ok(v)
    }

    fn syntax(&self, message: String) -> InpError {
        InpError::Syntax {
            loc: self.loc(),
            message,
        }
    }

    /// Field `i` of `f`, or a syntax error naming what is missing.
    fn field<'f>(&self, f: &[&'f str], i: usize, what: &str) -> Result<&'f str, InpError> {
        f.get(i)
            .copied()
            .ok_or_else(|| self.syntax(format!("missing {what} (field {} of the line)", i + 1)))
    }
}

fn shorten(s: &str) -> String {
    let t: String = s.chars().take(24).collect();
    if t.len() < s.len() {
        format!("{t}…")
    } else {
        t
    }
}

/// An element block as read, before mapping to flexdrive's types.
struct RawBlock {
    dim: u8,
    entity: i32,
    gmsh_type: u32,
    line: usize,
    tags: Vec<u64>,
    nodes: Vec<Vec<u64>>,
}

struct MshParser<'a> {
    lines: Lines<'a>,
    /// (dim, physical tag) → name.
    names: BTreeMap<(u8, i32), String>,
    /// (dim, entity tag) → physical tags.
    entity_groups: HashMap<(u8, i32), Vec<i32>>,
    blocks: Vec<RawBlock>,
    mesh: Mesh,
    seen_format: bool,
}

impl MshParser<'_> {
    fn sections(&mut self) -> Result<(), InpError> {
        while let Some(l) = self.lines.next_line() {
            if !self.seen_format && l != "$MeshFormat" {
                return Err(self
                    .lines
                    .syntax("an MSH file starts with $MeshFormat".into()));
            }
            match l {
                "$MeshFormat" => self.mesh_format()?,
                "$PhysicalNames" => self.physical_names()?,
                "$Entities" => self.entities()?,
                "$Nodes" => self.nodes()?,
                "$Elements" => self.elements()?,
                s if s.starts_with('$') && !s.starts_with("$End") => self.skip_section(&s[1..])?,
                s => {
                    return Err(self.lines.syntax(format!(
                        "expected a section such as $Nodes, found '{}'",
                        shorten(s)
                    )));
                }
            }
            if !self.seen_format {
                return Err(self
                    .lines
                    .syntax("an MSH file starts with $MeshFormat".into()));
            }
        }
        Ok(())
    }

    fn end(&mut self, name: &str) -> Result<(), InpError> {
        let l = self.lines.expect_line(&format!("${name}"))?;
        if l != format!("$End{name}") {
            return Err(self
                .lines
                .syntax(format!("expected $End{name}, found '{}'", shorten(l))));
        }
        Ok(())
    }

    fn skip_section(&mut self, name: &str) -> Result<(), InpError> {
        let end = format!("$End{name}");
        loop {
            if self.lines.expect_line(&format!("${name}"))? == end {
                return Ok(());
            }
        }
    }

    fn mesh_format(&mut self) -> Result<(), InpError> {
        let f = self.lines.fields("$MeshFormat")?;
        let version = self.lines.field(&f, 0, "the format version")?;
        let file_type = self.lines.field(&f, 1, "the file type")?;
        if !version.starts_with("4.1") {
            return Err(InpError::Unsupported {
                loc: self.lines.loc(),
                message: format!(
                    "MSH version {version}: only 4.1 is read (save with Mesh.MshFileVersion = 4.1)"
                ),
            });
        }
        if file_type != "0" {
            return Err(InpError::Unsupported {
                loc: self.lines.loc(),
                message: "binary MSH is not read (save as ASCII with Mesh.Binary = 0)".into(),
            });
        }
        self.seen_format = true;
        self.end("MeshFormat")
    }

    fn physical_names(&mut self) -> Result<(), InpError> {
        let f = self.lines.fields("$PhysicalNames")?;
        let n: usize = self.lines.int(
            self.lines.field(&f, 0, "the number of names")?,
            "number of names",
        )?;
        for _ in 0..n {
            let l = self.lines.expect_line("$PhysicalNames")?;
            let (head, name) = l.split_once('"').ok_or_else(|| {
                self.lines
                    .syntax("a physical name line is: dim tag \"name\"".into())
            })?;
            let f: Vec<&str> = head.split_whitespace().collect();
            let dim: u8 = self
                .lines
                .int(self.lines.field(&f, 0, "the dimension")?, "dimension")?;
            let tag: i32 = self
                .lines
                .int(self.lines.field(&f, 1, "the tag")?, "physical tag")?;
            let name = name.trim_end().trim_end_matches('"');
            self.names.insert((dim, tag), name.to_ascii_uppercase());
        }
        self.end("PhysicalNames")
    }

    fn entities(&mut self) -> Result<(), InpError> {
        let f = self.lines.fields("$Entities")?;
        let mut counts = [0usize; 4];
        for (d, c) in counts.iter_mut().enumerate() {
            *c = self
                .lines
                .int(self.lines.field(&f, d, "an entity count")?, "entity count")?;
        }
        for (dim, &count) in counts.iter().enumerate() {
            // a point has 3 coordinates before its physical tags, the others a bounding box of 6
            let skip = if dim == 0 { 4 } else { 7 };
            for _ in 0..count {
                let f = self.lines.fields("$Entities")?;
                let tag: i32 = self
                    .lines
                    .int(self.lines.field(&f, 0, "the entity tag")?, "entity tag")?;
                let n: usize = self.lines.int(
                    self.lines.field(&f, skip, "the number of physical tags")?,
                    "number of physical tags",
                )?;
                let mut groups = Vec::new();
                for k in 0..n {
                    let t = self.lines.field(&f, skip + 1 + k, "a physical tag")?;
                    groups.push(self.lines.int::<i32>(t, "physical tag")?.abs());
                }
                self.entity_groups.insert((dim as u8, tag), groups);
            }
        }
        self.end("Entities")
    }

    fn nodes(&mut self) -> Result<(), InpError> {
        let f = self.lines.fields("$Nodes")?;
        let n_blocks: usize = self.lines.int(
            self.lines.field(&f, 0, "the number of node blocks")?,
            "node block count",
        )?;
        for _ in 0..n_blocks {
            let f = self.lines.fields("$Nodes")?;
            let parametric = self.lines.field(&f, 2, "the parametric flag")? != "0";
            let n: usize = self.lines.int(
                self.lines.field(&f, 3, "the number of nodes")?,
                "node count",
            )?;
            if parametric {
                return Err(InpError::Unsupported {
                    loc: self.lines.loc(),
                    message: "parametric node coordinates are not read (save with Mesh.SaveParametric = 0)".into(),
                });
            }
            let mut tags = Vec::new();
            for _ in 0..n {
                let f = self.lines.fields("a node block's tags")?;
                tags.push(
                    self.lines
                        .int::<u64>(self.lines.field(&f, 0, "a node tag")?, "node tag")?,
                );
            }
            for &tag in &tags {
                let f = self.lines.fields("a node block's coordinates")?;
                let mut xyz = [0.0; 3];
                for (k, c) in xyz.iter_mut().enumerate() {
                    let what = format!("node {tag} {} coordinate", ["x", "y", "z"][k]);
                    *c = self.lines.real(self.lines.field(&f, k, &what)?, &what)?;
                }
                if self.mesh.add_node(tag, xyz).is_err() {
                    return Err(InpError::Syntax {
                        loc: self.lines.loc(),
                        message: format!("node {tag} is defined twice"),
                    });
                }
            }
        }
        self.end("Nodes")
    }

    fn elements(&mut self) -> Result<(), InpError> {
        let f = self.lines.fields("$Elements")?;
        let n_blocks: usize = self.lines.int(
            self.lines.field(&f, 0, "the number of element blocks")?,
            "element block count",
        )?;
        for _ in 0..n_blocks {
            let f = self.lines.fields("$Elements")?;
            let dim: u8 = self.lines.int(
                self.lines.field(&f, 0, "the entity dimension")?,
                "dimension",
            )?;
            let entity: i32 = self
                .lines
                .int(self.lines.field(&f, 1, "the entity tag")?, "entity tag")?;
            let gmsh_type: u32 = self
                .lines
                .int(self.lines.field(&f, 2, "the element type")?, "element type")?;
            let n: usize = self.lines.int(
                self.lines.field(&f, 3, "the number of elements")?,
                "element count",
            )?;
            let mut b = RawBlock {
                dim,
                entity,
                gmsh_type,
                line: self.lines.line,
                tags: Vec::new(),
                nodes: Vec::new(),
            };
            for _ in 0..n {
                let f = self.lines.fields("an element block")?;
                let ids = f
                    .iter()
                    .map(|s| self.lines.int::<u64>(s, "element or node tag"))
                    .collect::<Result<Vec<u64>, _>>()?;
                let (tag, nodes) = ids
                    .split_first()
                    .ok_or_else(|| self.lines.syntax("an element line is empty".into()))?;
                b.tags.push(*tag);
                b.nodes.push(nodes.to_vec());
            }
            self.blocks.push(b);
        }
        self.end("Elements")
    }

    /// Map the raw blocks to flexdrive element blocks and the physical groups
    /// to sets.
    fn finish(mut self) -> Result<Mesh, InpError> {
        let model_dim = self
            .blocks
            .iter()
            .map(|b| b.dim)
            .max()
            .ok_or_else(|| InpError::Empty {
                loc: self.lines.loc(),
                message: "no $Elements in the MSH file".into(),
            })?;
        let blocks = std::mem::take(&mut self.blocks);
        for b in &blocks {
            self.check_nodes(b)?;
            if b.dim == model_dim {
                self.add_model_block(b, model_dim)?;
            }
            for group in self
                .entity_groups
                .get(&(b.dim, b.entity))
                .cloned()
                .unwrap_or_default()
            {
                let name = self.group_name(b.dim, group);
                let set = self.mesh.node_sets.entry(name.clone()).or_default();
                set.extend(b.nodes.iter().flatten().copied());
                if b.dim == model_dim {
                    self.mesh
                        .element_sets
                        .entry(name)
                        .or_default()
                        .extend(&b.tags);
                }
            }
        }
        if self.mesh.blocks.is_empty() {
            return Err(InpError::Empty {
                loc: self.lines.loc(),
                message: "no 8-node quadrangles or beam lines in the MSH file".into(),
            });
        }
        crate::canonicalize(&mut self.mesh);
        Ok(self.mesh)
    }

    fn group_name(&self, dim: u8, tag: i32) -> String {
        self.names
            .get(&(dim, tag))
            .cloned()
            .unwrap_or_else(|| format!("PHYSICAL_{dim}_{tag}"))
    }

    fn check_nodes(&self, b: &RawBlock) -> Result<(), InpError> {
        let loc = SourceLoc {
            file: self.lines.file.to_string(),
            line: b.line,
        };
        for (tag, nodes) in b.tags.iter().zip(&b.nodes) {
            if let Some(n) = nodes.iter().find(|&&n| self.mesh.node_index(n).is_none()) {
                return Err(InpError::MissingReference {
                    loc,
                    message: format!("element {tag} uses node {n}, which $Nodes does not define"),
                });
            }
        }
        Ok(())
    }

    fn add_model_block(&mut self, b: &RawBlock, model_dim: u8) -> Result<(), InpError> {
        let loc = SourceLoc {
            file: self.lines.file.to_string(),
            line: b.line,
        };
        let (kind, order): (ElementType, &[usize]) = match (b.gmsh_type, model_dim) {
            (16, _) => (ElementType::S8, &[0, 1, 2, 3, 4, 5, 6, 7]),
            (1, 1) => (ElementType::B31, &[0, 1]),
            (8, 1) => (ElementType::B32, &[0, 2, 1]),
            (t, _) => {
                return Err(InpError::Unsupported {
                    loc,
                    message: format!(
                        "Gmsh element type {t} ({}) is not a flexdrive element: shells are 8-node \
                         quadrangles (type 16: Mesh.ElementOrder = 2, Mesh.SecondOrderIncomplete = 1, \
                         Mesh.RecombineAll = 1), beams 2- or 3-node lines",
                        gmsh_type_name(t)
                    ),
                });
            }
        };
        let mut connectivity = Vec::with_capacity(b.nodes.len());
        for (tag, nodes) in b.tags.iter().zip(&b.nodes) {
            if nodes.len() != order.len() {
                return Err(InpError::Syntax {
                    loc,
                    message: format!(
                        "element {tag} of type {} has {} nodes, expected {}",
                        b.gmsh_type,
                        nodes.len(),
                        order.len()
                    ),
                });
            }
            connectivity.push(order.iter().map(|&k| nodes[k]).collect());
        }
        let elset = self
            .entity_groups
            .get(&(b.dim, b.entity))
            .and_then(|g| g.first())
            .map(|&g| self.group_name(b.dim, g));
        self.mesh.blocks.push(ElementBlock {
            kind,
            elset,
            ids: b.tags.clone(),
            lines: vec![loc; b.tags.len()],
            connectivity,
        });
        Ok(())
    }
}

/// Gmsh's name of an element type (GmshDefines.h), for messages.
fn gmsh_type_name(t: u32) -> &'static str {
    match t {
        1 => "2-node line",
        2 => "3-node triangle",
        3 => "4-node quadrangle",
        4 => "4-node tetrahedron",
        5 => "8-node hexahedron",
        8 => "3-node line",
        9 => "6-node triangle",
        10 => "9-node quadrangle",
        11 => "10-node tetrahedron",
        15 => "1-node point",
        16 => "8-node quadrangle",
        17 => "20-node hexahedron",
        _ => "another Gmsh type",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n\
        $PhysicalNames\n2\n1 5 \"edge\"\n2 7 \"plate\"\n$EndPhysicalNames\n\
        $Entities\n0 1 1 0\n1 0 0 0 1 0 0 1 5 2 1 2\n1 0 0 0 1 1 0 1 7 0\n$EndEntities\n\
        $Nodes\n2 8 1 8\n1 1 0 3\n1\n2\n5\n0 0 0\n1 0 0\n0.5 0 0\n2 1 0 5\n3\n4\n6\n7\n8\n\
        1 1 0\n0 1 0\n1 0.5 0\n0.5 1 0\n0 0.5 0\n$EndNodes\n\
        $Elements\n2 2 1 2\n1 1 8 1\n1 1 2 5\n2 1 16 1\n2 1 2 3 4 5 6 7 8\n$EndElements\n";

    #[test]
    fn reads_a_quad8_with_groups() {
        let m = parse_msh(SQUARE, "sq.msh").unwrap();
        assert_eq!(m.nodes.len(), 8);
        assert_eq!(m.blocks.len(), 1, "the boundary line is a set, not a beam");
        assert_eq!(m.blocks[0].kind, ElementType::S8);
        assert_eq!(m.blocks[0].connectivity[0], vec![1, 2, 3, 4, 5, 6, 7, 8]);
        assert_eq!(m.blocks[0].elset.as_deref(), Some("PLATE"));
        assert_eq!(m.node_sets["EDGE"], vec![1, 2, 5]);
        assert_eq!(m.element_sets["PLATE"], vec![2]);
        assert_eq!(m.node_sets["PLATE"].len(), 8);
    }

    #[test]
    fn line3_becomes_b32_in_abaqus_order() {
        let text = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n1 1 0 3\n1\n2\n3\n\
            0 0 0\n1 0 0\n0.5 0 0\n$EndNodes\n$Elements\n1 1 9 9\n1 1 8 1\n9 1 2 3\n$EndElements\n";
        let m = parse_msh(text, "l.msh").unwrap();
        assert_eq!(m.blocks[0].kind, ElementType::B32);
        assert_eq!(m.blocks[0].connectivity[0], vec![1, 3, 2]);
    }

    #[test]
    fn refusals_name_the_line_and_the_fix() {
        let err = |t: &str| parse_msh(t, "x.msh").unwrap_err().to_string();
        assert!(err("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n").contains("MshFileVersion = 4.1"));
        assert!(err("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n").contains("Mesh.Binary = 0"));
        assert!(err("$Nodes\n").contains("starts with $MeshFormat"));
        let quad4 = SQUARE.replace("2 1 16 1\n2 1 2 3 4 5 6 7 8", "2 1 3 1\n2 1 2 3 4");
        let e = err(&quad4);
        assert!(
            e.starts_with("x.msh:") && e.contains("4-node quadrangle"),
            "{e}"
        );
        let missing = SQUARE.replace("2 1 2 3 4 5 6 7 8", "2 1 2 3 4 5 6 7 99");
        assert!(err(&missing).contains("node 99"));
        let truncated = &SQUARE[..SQUARE.len() - 40];
        assert!(err(truncated).contains("truncated"), "{}", err(truncated));
        let nan = SQUARE.replace("0.5 1 0", "0.5 nan 0");
        assert!(err(&nan).contains("node 7 y coordinate"), "{}", err(&nan));
    }

    #[test]
    fn huge_counts_do_not_allocate_before_data() {
        let text = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 99999999999 1 9\n\
            1 1 0 99999999999\n1\n$EndNodes\n";
        assert!(parse_msh(text, "h.msh").is_err());
    }
}
