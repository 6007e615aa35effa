//! Beam elements from a neutral mesh.
use std::collections::HashMap;

use fe_core::mesh::{ElementType, Mesh, Section};

use crate::beam::{BeamMaterial, TimoshenkoBeam};
use crate::error::BeamError;
use crate::section::BeamSection;

/// The beam elements of a mesh.
#[derive(Debug, Clone, Default)]
pub struct BeamModel {
    /// Beam elements (B32 elements become two 2-node elements each).
    pub beams: Vec<TimoshenkoBeam>,
}

/// Build Timoshenko beams from every B31 and B32 block of `mesh`.
///
/// Each element takes the `*BEAM SECTION` of its element set (the block's
/// `ELSET=` or any element set that contains it) and that section's
/// material. A B32 element (end, middle, end node) is modelled by two
/// two-node Timoshenko elements through its middle node; since the
/// two-node element is exact for end loads, this converges at the same
/// rate as a B31 mesh of twice the element count.
pub fn beams_from_mesh(mesh: &Mesh) -> Result<BeamModel, BeamError> {
    // element id -> section index, from explicit element sets
    let mut by_element: HashMap<u64, usize> = HashMap::new();
    for (si, s) in mesh.sections.iter().enumerate() {
        if let Some(set) = mesh.element_sets.get(s.elset()) {
            for &e in set {
                by_element.entry(e).or_insert(si);
            }
        }
    }
    let mut beams = Vec::new();
    for block in mesh.blocks.iter().filter(|b| b.kind.is_beam()) {
        let block_section = block
            .elset
            .as_deref()
            .and_then(|name| mesh.sections.iter().position(|s| s.elset() == name));
        for (k, (&id, conn)) in block.ids.iter().zip(&block.connectivity).enumerate() {
            let loc = block
                .lines
                .get(k)
                .map(|l| l.to_string())
                .unwrap_or_else(|| "<mesh>".into());
            let si = by_element
                .get(&id)
                .copied()
                .or(block_section)
                .ok_or_else(|| BeamError::Mesh {
                    location: loc.clone(),
                    message: format!("beam element {id} has no *BEAM SECTION"),
                })?;
            let Section::Beam {
                material,
                shape,
                orientation,
                ..
            } = &mesh.sections[si]
            else {
                return Err(BeamError::Mesh {
                    location: loc,
                    message: format!("beam element {id} is assigned a shell section"),
                });
            };
            let mat = mesh
                .materials
                .get(material)
                .ok_or_else(|| BeamError::Mesh {
                    location: loc.clone(),
                    message: format!("material {material} of element {id} is not defined"),
                })?;
            let bm = BeamMaterial {
                young: mat.young,
                poisson: mat.poisson,
                density: mat.density,
            };
            let section =
                BeamSection::from_shape(shape, mat.poisson).map_err(|e| BeamError::Mesh {
                    location: loc.clone(),
                    message: format!("element {id}: {e}"),
                })?;
            let idx = |nid: u64| -> Result<(usize, [f64; 3]), BeamError> {
                let i = mesh.node_index(nid).ok_or_else(|| BeamError::Mesh {
                    location: loc.clone(),
                    message: format!("element {id} references missing node {nid}"),
                })?;
                Ok((i, mesh.nodes[i].xyz))
            };
            let pairs: Vec<(u64, u64)> = match block.kind {
                ElementType::B31 if conn.len() == 2 => vec![(conn[0], conn[1])],
                ElementType::B32 if conn.len() == 3 => vec![(conn[0], conn[1]), (conn[1], conn[2])],
                _ => {
                    return Err(BeamError::Mesh {
                        location: loc,
                        message: format!(
                            "element {id} of type {} has {} nodes",
                            block.kind.name(),
                            conn.len()
                        ),
                    });
                }
            };
            for (a, b) in pairs {
                let (ia, xa) = idx(a)?;
                let (ib, xb) = idx(b)?;
                let beam = TimoshenkoBeam::new(id, [ia, ib], xa, xb, section, bm, *orientation)
                    .map_err(|e| BeamError::Mesh {
                        location: loc.clone(),
                        message: e.to_string(),
                    })?;
                beams.push(beam);
            }
        }
    }
    Ok(BeamModel { beams })
}
