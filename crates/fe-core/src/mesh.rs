//! The neutral mesh: what an input file describes, independent of its format.
//!
//! Readers (`fe-io`) fill a [`Mesh`]; model builders turn it into elements.
//! Node and element ids are the user's (file) ids; [`Mesh::node_index`] maps
//! a node id to its position in [`Mesh::nodes`], which is the node index used
//! by [`crate::dof::DofMap`] and [`crate::element::Element::nodes`].

use std::collections::BTreeMap;
use std::collections::HashMap;

use crate::dof::Dof;

/// Where an item was defined in its source file (for error messages).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SourceLoc {
    /// File name as given by the user.
    pub file: String,
    /// 1-based line number.
    pub line: usize,
}

impl std::fmt::Display for SourceLoc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// A node: user id and coordinates (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// User id.
    pub id: u64,
    /// Global coordinates x, y, z (m).
    pub xyz: [f64; 3],
}

/// Element topology types the neutral mesh knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ElementType {
    /// 2-node beam (Abaqus B31); Timoshenko in flexdrive.
    B31,
    /// 3-node quadratic beam (Abaqus B32).
    B32,
    /// 8-node shell, full integration (Abaqus S8).
    S8,
    /// 8-node shell, reduced integration (Abaqus S8R).
    S8R,
}

impl ElementType {
    /// Number of nodes of the type.
    pub fn n_nodes(self) -> usize {
        match self {
            ElementType::B31 => 2,
            ElementType::B32 => 3,
            ElementType::S8 | ElementType::S8R => 8,
        }
    }

    /// The Abaqus name.
    pub fn name(self) -> &'static str {
        match self {
            ElementType::B31 => "B31",
            ElementType::B32 => "B32",
            ElementType::S8 => "S8",
            ElementType::S8R => "S8R",
        }
    }

    /// Parse an Abaqus type name (case-insensitive).
    pub fn parse(s: &str) -> Option<ElementType> {
        match s.trim().to_ascii_uppercase().as_str() {
            "B31" => Some(ElementType::B31),
            "B32" => Some(ElementType::B32),
            "S8" => Some(ElementType::S8),
            "S8R" => Some(ElementType::S8R),
            _ => None,
        }
    }

    /// Whether this is a beam type.
    pub fn is_beam(self) -> bool {
        matches!(self, ElementType::B31 | ElementType::B32)
    }
}

/// A block of elements of one type, as one `*ELEMENT` keyword defines.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementBlock {
    /// Element type.
    pub kind: ElementType,
    /// Element set the block's elements were added to (`ELSET=`), if any.
    pub elset: Option<String>,
    /// Element ids.
    pub ids: Vec<u64>,
    /// Connectivity as node ids, `kind.n_nodes()` per element.
    pub connectivity: Vec<Vec<u64>>,
    /// Source line of each element.
    pub lines: Vec<SourceLoc>,
}

/// Isotropic linear-elastic material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name (upper case as in the file).
    pub name: String,
    /// Young's modulus E (Pa).
    pub young: f64,
    /// Poisson's ratio ν (–).
    pub poisson: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Where it was defined.
    pub loc: SourceLoc,
}

impl Material {
    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// Beam cross-section shapes (local y, z are the section's principal axes).
#[derive(Debug, Clone, PartialEq)]
pub enum BeamShape {
    /// Solid circle of radius r (m).
    Circle {
        /// Radius (m).
        radius: f64,
    },
    /// Pipe (tube) of outer radius r_o and wall thickness t (m).
    Pipe {
        /// Outer radius (m).
        outer_radius: f64,
        /// Wall thickness (m).
        thickness: f64,
    },
    /// Solid rectangle, width along local y and height along local z (m).
    Rectangle {
        /// Extent along local y (m).
        width_y: f64,
        /// Extent along local z (m).
        height_z: f64,
    },
    /// General section from its properties.
    General {
        /// Area A (m²).
        area: f64,
        /// Second moment about local y, I_y (m⁴).
        iy: f64,
        /// Second moment about local z, I_z (m⁴).
        iz: f64,
        /// Torsion constant J (m⁴).
        j: f64,
        /// Shear coefficient for shear along local y (–).
        ky: f64,
        /// Shear coefficient for shear along local z (–).
        kz: f64,
    },
}

/// A section assignment of an element set.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// `*BEAM SECTION`.
    Beam {
        /// Element set the section applies to.
        elset: String,
        /// Material name.
        material: String,
        /// Cross-section.
        shape: BeamShape,
        /// Approximate direction of the local 1-axis (Abaqus n1, the local y
        /// of flexdrive's beam), global components; `None` means the default.
        orientation: Option<[f64; 3]>,
        /// Where it was defined.
        loc: SourceLoc,
    },
    /// `*SHELL SECTION`.
    Shell {
        /// Element set the section applies to.
        elset: String,
        /// Material name.
        material: String,
        /// Thickness (m).
        thickness: f64,
        /// Where it was defined.
        loc: SourceLoc,
    },
}

impl Section {
    /// The element set of the section.
    pub fn elset(&self) -> &str {
        match self {
            Section::Beam { elset, .. } | Section::Shell { elset, .. } => elset,
        }
    }
    /// The material name of the section.
    pub fn material(&self) -> &str {
        match self {
            Section::Beam { material, .. } | Section::Shell { material, .. } => material,
        }
    }
    /// Where it was defined.
    pub fn loc(&self) -> &SourceLoc {
        match self {
            Section::Beam { loc, .. } | Section::Shell { loc, .. } => loc,
        }
    }
}

/// A homogeneous boundary condition: DOFs `first..=last` of a node held at zero.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryCondition {
    /// Node id.
    pub node: u64,
    /// DOFs held.
    pub dofs: Vec<Dof>,
    /// Where it was defined.
    pub loc: SourceLoc,
}

/// An analysis step the file requests.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// `*FREQUENCY`: number of eigenmodes wanted.
    Frequency {
        /// Number of modes.
        modes: usize,
    },
    /// `*STATIC`.
    Static,
}

/// The neutral mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Nodes in file order.
    pub nodes: Vec<Node>,
    /// Element blocks in file order.
    pub blocks: Vec<ElementBlock>,
    /// Node sets by (upper-case) name, node ids.
    pub node_sets: BTreeMap<String, Vec<u64>>,
    /// Element sets by (upper-case) name, element ids.
    pub element_sets: BTreeMap<String, Vec<u64>>,
    /// Materials by (upper-case) name.
    pub materials: BTreeMap<String, Material>,
    /// Section assignments.
    pub sections: Vec<Section>,
    /// Boundary conditions.
    pub boundary: Vec<BoundaryCondition>,
    /// Analysis steps.
    pub steps: Vec<Step>,
    index_of: HashMap<u64, usize>,
}

impl Mesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a node; returns its index, or `Err(existing index)` when the id is taken.
    pub fn add_node(&mut self, id: u64, xyz: [f64; 3]) -> Result<usize, usize> {
        if let Some(&i) = self.index_of.get(&id) {
            return Err(i);
        }
        let i = self.nodes.len();
        self.nodes.push(Node { id, xyz });
        self.index_of.insert(id, i);
        Ok(i)
    }

    /// Rebuild the id → index map after `nodes` was edited directly
    /// (readers and generators that push into `nodes` call this once).
    /// Returns the first duplicate id, if any.
    pub fn rebuild_index(&mut self) -> Option<u64> {
        self.index_of.clear();
        let mut dup = None;
        for (i, n) in self.nodes.iter().enumerate() {
            if self.index_of.insert(n.id, i).is_some() && dup.is_none() {
                dup = Some(n.id);
            }
        }
        dup
    }

    /// Index of a node id.
    pub fn node_index(&self, id: u64) -> Option<usize> {
        self.index_of.get(&id).copied()
    }

    /// Number of elements over all blocks.
    pub fn n_elements(&self) -> usize {
        self.blocks.iter().map(|b| b.ids.len()).sum()
    }

    /// Frequency-step mode count, if any `*FREQUENCY` step was given.
    pub fn requested_modes(&self) -> Option<usize> {
        self.steps.iter().find_map(|s| match s {
            Step::Frequency { modes } => Some(*modes),
            Step::Static => None,
        })
    }

    /// Section assigned to an element id (by element-set membership, first match).
    pub fn section_of(&self, element: u64, block: &ElementBlock) -> Option<&Section> {
        self.sections.iter().find(|s| {
            block.elset.as_deref() == Some(s.elset())
                || self
                    .element_sets
                    .get(s.elset())
                    .is_some_and(|set| set.contains(&element))
        })
    }
}
