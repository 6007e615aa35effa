//! The drive-train model builder: one [`ModelConfig`] → the full FE model
//! (every shell and beam DOF kept) and the reduced Craig–Bampton model
//! (docs/theory/craig-bampton.md), both as a [`LinearModel`] `M ü + C u̇ + K(t) u = F(t)`
//! with `K(t) = K̄ + Σ_m (k_m(t) − k̄_m) α_m α_mᵀ` over the gear meshes.
//!
//! # Composition (docs/theory/drivetrain.md §12, ARCHITECTURE.md)
//! The description's stages and shafts are first solved as a gear train
//! ([`crate::topology::Gearbox`]: speeds, axes, stage inputs). The builder
//! ([`Drivetrain::build`]) then runs one step per subsystem over a
//! [`Registry`] that maps names to nodes (no node arithmetic elsewhere):
//! gears and meshes of every stage, shafts (Timoshenko beams through every
//! member and bearing station), carriers (shells with RBE2 bores and RBE3
//! pins, or rigid bodies with rigidly tied pins) with their planet
//! bearings, rings (clamped shells tied to the ring pitch nodes, or rigid
//! bodies), bearings to ground, and rotor and generator with the torsional
//! boundary condition. Gears are rigid disks (`diag(m, m, m, I, I, J)`) on
//! their nodes.
//!
//! # Treatment of rotation (paper §2.3)
//! Small vibrations about the rotating reference: gyroscopic and
//! centripetal terms are neglected, the carrier angle is frozen for the
//! geometry (planets at ψ_n, ring contact nodes fixed), and the gear angles
//! advance with the nominal speeds only in the mesh positions τ_m(t) of the
//! mesh stiffness (docs/theory/gear-mesh.md §5).
//!
//! # Torsional boundary condition
//! `[generator] boundary`: a torsional spring from the generator node to
//! ground (the default; the mean generator torque is the spring's
//! reaction), the generator rotation held, or free (docs/theory/drivetrain.md §4, §12).
//! The aerodynamic torque acts on the rotor node's θz.
//!
//! # Reduction (docs/theory/craig-bampton.md §5, docs/theory/drivetrain.md §6)
//! Level 1: Craig–Bampton of every shell carrier and ring (boundary = their
//! MPC reference nodes). Level 2: Craig–Bampton of the assembled system
//! with the mean mesh stiffness, keeping every named node (gears, ring
//! pitch, pins, bores, bearings, rotor, generator), so every mesh spring
//! connects kept DOFs and the time variation is exact. The full model
//! assembles the same components without reduction.
//!
//! Cost: element matrices O(elements); the full model's modal solve is a
//! sparse shift-invert Lanczos (fe-core); each level-1 reduction one sparse
//! factorization plus `n_b` solves and a modal solve; level 2 a sparse
//! factorization of the assembled system (a few thousand DOFs).
use std::collections::BTreeMap;

use cms::mpc::ConstrainedComponent;
use cms::{CbOptions, CraigBampton, Part, ReducedSystem, ReductionJob};
use fe_core::mesh::Mesh;
use fe_core::{CscMatrix, DofMap, Element, Substructure};
use gear_mesh::train::TrainMeshes;
use gear_mesh::{MeshElement, SlicedMesh};

use crate::config::ModelConfig;
use crate::error::DrivetrainError;
use crate::topology::Gearbox;

mod build;
pub mod cache;
mod components;
mod registry;

pub use components::{
    carrier_mesh, read_mesh as read_user_mesh, read_mesh_file, ring_mesh, set_nodes,
};
pub use registry::{Aliases, Registry};

type Res<T> = Result<T, DrivetrainError>;

/// Names of the six DOFs in channel names.
pub const DOF_NAMES: [&str; 6] = ["x", "y", "z", "theta_x", "theta_y", "theta_z"];

/// Which model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Craig–Bampton reduced model.
    Reduced,
    /// Full FE model.
    Full,
}

impl ModelKind {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Reduced => "reduced",
            ModelKind::Full => "full",
        }
    }
}

/// A named physical node of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedNode {
    /// Name (`sun`, `planet1`, `gear4`, `rotor`, `bearing.main-front`, …).
    pub name: String,
    /// System node index.
    pub node: usize,
    /// Whether it is a gear node (its 6 DOFs are output channels).
    pub gear: bool,
}

/// One gear mesh of the model.
#[derive(Debug, Clone)]
pub struct MeshInfo {
    /// Name, e.g. `sun-planet1`, `planet1-ring`, `gear1-gear2`.
    pub name: String,
    /// Index of its stage in the description.
    pub stage: usize,
    /// Which members of the stage mesh (gear 1 first).
    pub pair: MeshPair,
    /// Canonical names of the two gears, gear 1 first (`stage1.sun`,
    /// `stage1.planet2`).
    pub gears: [String; 2],
    /// The time-varying element (positions set from the angles).
    pub element: MeshElement,
    /// Mean stiffness k̄ (N/m) used in K̄.
    pub mean_k: f64,
    /// Minimum and maximum of k(τ) (N/m).
    pub min_max_k: (f64, f64),
    /// Common face width of the two gears (m).
    pub face_width_m: f64,
    /// The mesh's springs along the face (the stage's `face_slices`; one at
    /// mid-face by default), docs/theory/gear-mesh.md §14.
    pub slices: Vec<gear_mesh::FaceSlice>,
}

/// One rank-one mesh term of a model: a face slice of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshTerm {
    /// Index of the mesh ([`Drivetrain::mesh_info`]).
    pub mesh: usize,
    /// Index of the slice within the mesh (0 without slicing).
    pub slice: usize,
    /// The slice's share `w_i` of the mesh stiffness (–; 1 without slicing).
    pub weight: f64,
}

/// The members of a stage that a mesh joins, gear 1 (the one named first
/// in the mesh name) first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshPair {
    /// Sun (gear 1) and a planet (gear 2).
    SunPlanet,
    /// A planet (gear 1) and the ring (gear 2, internal teeth).
    PlanetRing,
    /// Wheel (gear 1) and pinion (gear 2) of a parallel stage.
    WheelPinion,
}

/// How fast a bearing's rolling elements turn.
#[derive(Debug, Clone, PartialEq)]
pub enum BearingSpeed {
    /// At the speed of a shaft (by name) or a stage member (`stage1.carrier`).
    Body(String),
    /// At the planet's speed relative to the carrier of stage `stage`
    /// (`f_mesh / z_planet`).
    PlanetRelative {
        /// Stage index.
        stage: usize,
        /// Planet teeth.
        planet_teeth: u32,
    },
}

/// A bearing as built: its node(s) and its spring. The force on the
/// bearing is `stiffness · (u(node) − u(other))` (`other` absent: ground)
/// in the global frame (N, N·m); the damping force is not included.
/// `[[bearings]]` (to ground, in description order) come first, then the
/// planet bearings of every stage (planet − pin).
#[derive(Debug, Clone, PartialEq)]
pub struct BearingInfo {
    /// Name: the description's, or `<stage>.planet<k>`.
    pub name: String,
    /// System node it supports.
    pub node: usize,
    /// The other node of a two-node spring (the planet's pin).
    pub other: Option<usize>,
    /// Its 6×6 stiffness after calibration, global frame (N/m, N/rad,
    /// N·m/rad; DOF order ux, uy, uz, θx, θy, θz).
    pub stiffness: [[f64; 6]; 6],
    /// How fast it turns.
    pub speed: BearingSpeed,
    /// Its catalogue rating, if the description gives one.
    pub rating: Option<crate::config::BearingRatingConfig>,
}

/// What a shell component is (for its number of kept modes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ComponentKind {
    Carrier,
    Ring,
}

/// A component (carrier or ring) after its multi-point constraints.
#[derive(Clone)]
struct Component {
    /// Its shell mesh and free-DOF map (for mode-shape recovery).
    mesh: Mesh,
    dofs: DofMap,
    name: String,
    kind: ComponentKind,
    cc: ConstrainedComponent,
    /// Component coordinates of the reference DOFs (6 per reference, in order).
    boundary: Vec<usize>,
    /// System global DOF `6·node + d` of each boundary coordinate.
    system_global: Vec<usize>,
    /// Position and DOF kind of every component coordinate.
    coords: Vec<([f64; 3], usize)>,
}

/// An unreduced component seen as a substructure (boundary first, then
/// interior, no reduction): used to assemble the full model through the
/// same path as the reduced one.
#[derive(Clone)]
struct FullPart {
    boundary: Vec<usize>,
    order: Vec<usize>,
    k: CscMatrix,
    m: CscMatrix,
}

impl FullPart {
    fn new(c: &Component) -> Res<Self> {
        let n = c.cc.k.nrows();
        let mut is_b = vec![false; n];
        for &b in &c.boundary {
            is_b[b] = true;
        }
        let mut order = c.boundary.clone();
        order.extend((0..n).filter(|&i| !is_b[i]));
        let mut pos = vec![0usize; n];
        for (p, &i) in order.iter().enumerate() {
            pos[i] = p;
        }
        let perm = |a: &CscMatrix| -> Res<CscMatrix> {
            let mut t = Vec::with_capacity(a.values().len());
            for j in 0..a.ncols() {
                for p in a.col_ptr()[j]..a.col_ptr()[j + 1] {
                    t.push((pos[a.row_idx()[p]], pos[j], a.values()[p]));
                }
            }
            Ok(CscMatrix::from_triplets(n, n, &t)?)
        };
        Ok(FullPart {
            boundary: c.boundary.clone(),
            order: order.clone(),
            k: perm(&c.cc.k)?,
            m: perm(&c.cc.m)?,
        })
    }
}

impl Substructure for FullPart {
    fn interface_dofs(&self) -> &[usize] {
        &self.boundary
    }
    fn n_reduced(&self) -> usize {
        self.order.len()
    }
    fn n_full(&self) -> usize {
        self.order.len()
    }
    fn reduced_stiffness(&self) -> &CscMatrix {
        &self.k
    }
    fn reduced_mass(&self) -> &CscMatrix {
        &self.m
    }
    fn recover(&self, reduced: &[f64]) -> fe_core::Result<Vec<f64>> {
        if reduced.len() != self.order.len() {
            return Err(fe_core::CoreError::Dimension {
                context: "full component recovery",
                expected: self.order.len(),
                got: reduced.len(),
            });
        }
        let mut out = vec![0.0; reduced.len()];
        for (p, &i) in self.order.iter().enumerate() {
            out[i] = reduced[p];
        }
        Ok(out)
    }
}

/// A linear model ready for modal analysis and time integration.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// Which model.
    pub kind: ModelKind,
    /// Mean stiffness K̄ (mean mesh stiffness), full symmetric storage.
    pub k: CscMatrix,
    /// Mass.
    pub m: CscMatrix,
    /// Element (bearing, generator) damping, if any; Rayleigh damping is added
    /// by the analyses.
    pub c_elements: Option<CscMatrix>,
    /// Model coordinate of each DOF `6·node + d` of the named nodes.
    pub index: BTreeMap<usize, usize>,
    /// Rigid-body influence vectors `r_j` (6, model coordinates), for the
    /// base excitation `−M R g̈` (reference point: the platform's, see
    /// [`Drivetrain::platform_reference`]).
    pub rigid: Vec<Vec<f64>>,
    /// Mass influence `M R` (6 vectors, model coordinates): the base
    /// excitation is `−M R g̈`. In the reduced model it is the projection
    /// `Tᵀ (M R)` of the full model's, exact also for clamped components
    /// (docs/theory/craig-bampton.md §7).
    pub mass_influence: Vec<Vec<f64>>,
    /// Mesh directions as (model coordinate, weight) pairs, one per mesh
    /// term: per mesh its face slices in order (α_i = α + s_i γ,
    /// docs/theory/gear-mesh.md §14), so one term per mesh (its mid-face α)
    /// without slicing. [`LinearModel::mesh_terms`] says which mesh and
    /// share each belongs to.
    pub mesh_alpha: Vec<Vec<(usize, f64)>>,
    /// Per entry of [`LinearModel::mesh_alpha`] its mesh and stiffness share.
    pub mesh_terms: Vec<MeshTerm>,
    /// Seconds spent building (reductions included).
    pub build_seconds: f64,
    /// What the reduction cache did (hits, stored entries, entries
    /// rebuilt); empty for the full model and without a cache.
    pub cache: cache::CacheReport,
    /// What is needed to recover the shapes of every node from the model's
    /// coordinates.
    pub recovery: Recovery,
}

/// Recovery of nodal displacements from model coordinates.
#[derive(Clone)]
pub struct Recovery {
    /// Level-2 reduction (reduced model only).
    level2: Option<CraigBampton>,
    system: ReducedSystem,
    parts: Vec<PartRecovery>,
    components: Vec<Component>,
}

#[derive(Clone)]
enum PartRecovery {
    Full(Box<FullPart>),
    Cb(Box<CraigBampton>),
}

impl std::fmt::Debug for Recovery {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recovery")
            .field("system_coordinates", &self.system.n())
            .finish()
    }
}

/// Nodal 6-DOF values of every node: system nodes, then each component's mesh nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct NodalShape {
    /// System nodes (node-major, 6 per node).
    pub system: Vec<f64>,
    /// Per component (carrier, ring): node-major, 6 per mesh node.
    pub components: Vec<Vec<f64>>,
}

impl Recovery {
    /// Nodal values of a model vector `x` (m, rad).
    pub fn nodal(&self, x: &[f64]) -> Res<NodalShape> {
        let e = |m: String| DrivetrainError::Model(format!("shape recovery: {m}"));
        let sysx = match &self.level2 {
            Some(cb) => cb.recover(x).map_err(|x| e(x.to_string()))?,
            None => x.to_vec(),
        };
        let system = self
            .system
            .dofs()
            .expand(&sysx[..self.system.dofs().n_free()])
            .map_err(|x| e(x.to_string()))?;
        let mut components = Vec::new();
        for (p, (pr, comp)) in self.parts.iter().zip(&self.components).enumerate() {
            let sub: &dyn Substructure = match pr {
                PartRecovery::Full(f) => f.as_ref(),
                PartRecovery::Cb(c) => c.as_ref(),
            };
            let cx = self
                .system
                .recover_part(p, sub, &sysx)
                .map_err(|x| e(x.to_string()))?;
            let free = comp.cc.expand(&cx).map_err(|x| e(x.to_string()))?;
            components.push(comp.dofs.expand(&free).map_err(|x| e(x.to_string()))?);
        }
        Ok(NodalShape { system, components })
    }
}

impl LinearModel {
    /// Number of coordinates.
    pub fn n(&self) -> usize {
        self.k.nrows()
    }

    /// Model coordinate of DOF `d` of system node `node`.
    pub fn coordinate(&self, node: usize, d: usize) -> Option<usize> {
        self.index.get(&(6 * node + d)).copied()
    }
}

/// The built drive train: the system's nodes, elements and components.
pub struct Drivetrain {
    /// The description.
    pub config: ModelConfig,
    /// The solved gear train (speeds, axes, stage inputs).
    pub gearbox: Gearbox,
    /// Mesh elements of every stage with their phasing, in train order.
    pub meshes: TrainMeshes,
    /// Mesh names and stiffness statistics (same order as `meshes`).
    pub mesh_info: Vec<MeshInfo>,
    /// The description's bearings, in its order.
    pub bearings: Vec<BearingInfo>,
    /// System node positions (m).
    pub positions: Vec<[f64; 3]>,
    /// Named nodes (all kept in the reduced model).
    pub named: Vec<NamedNode>,
    /// Node of the aerodynamic torque (the rotor).
    pub rotor_node: usize,
    /// Generator node.
    pub generator_node: usize,
    /// Node whose θz is the reference output (the last stage's output
    /// gear, nearest the generator).
    pub reference_node: usize,
    elements: Vec<Box<dyn Element>>,
    components: Vec<Component>,
    dofs: DofMap,
    /// Beam elements of the shafts (system node pairs).
    pub beams: Vec<[usize; 2]>,
    /// Where the reduced model's Craig–Bampton reductions are cached
    /// ([`cache`]; off unless set with [`Drivetrain::with_cache`]).
    pub cache: cache::ReductionCache,
}

impl std::fmt::Debug for Drivetrain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Drivetrain")
            .field("nodes", &self.positions.len())
            .field("elements", &self.elements.len())
            .field("components", &self.component_dofs())
            .finish()
    }
}

impl Drivetrain {
    /// One mesh of the whole drive train for visualisation: the system
    /// nodes (ids 1…) with the shafts as B31 lines, then the carrier and
    /// ring shells (their nodes renumbered after the system nodes), and a
    /// function that turns a [`NodalShape`] into node-major 6-DOF values in
    /// that node order.
    pub fn visual_mesh(&self) -> Mesh {
        use fe_core::mesh::{ElementBlock, ElementType, Node, SourceLoc};
        let mut mesh = Mesh::new();
        for (i, x) in self.positions.iter().enumerate() {
            mesh.nodes.push(Node {
                id: i as u64 + 1,
                xyz: *x,
            });
        }
        let loc = || SourceLoc::default();
        mesh.blocks.push(ElementBlock {
            kind: ElementType::B31,
            elset: Some("SHAFTS".into()),
            ids: (1..=self.beams.len() as u64).collect(),
            connectivity: self
                .beams
                .iter()
                .map(|b| vec![b[0] as u64 + 1, b[1] as u64 + 1])
                .collect(),
            lines: self.beams.iter().map(|_| loc()).collect(),
        });
        let mut next_node = self.positions.len() as u64;
        let mut next_el = self.beams.len() as u64;
        for c in &self.components {
            let offset = next_node;
            let mut id_map = std::collections::HashMap::new();
            for (k, n) in c.mesh.nodes.iter().enumerate() {
                id_map.insert(n.id, offset + k as u64 + 1);
                mesh.nodes.push(Node {
                    id: offset + k as u64 + 1,
                    xyz: n.xyz,
                });
            }
            next_node += c.mesh.nodes.len() as u64;
            for blk in &c.mesh.blocks {
                let conn: Vec<Vec<u64>> = blk
                    .connectivity
                    .iter()
                    .map(|e| {
                        e.iter()
                            .map(|id| id_map.get(id).copied().unwrap_or(0))
                            .collect()
                    })
                    .collect();
                let ids: Vec<u64> = (0..conn.len() as u64).map(|k| next_el + k + 1).collect();
                next_el += conn.len() as u64;
                mesh.blocks.push(ElementBlock {
                    kind: blk.kind,
                    elset: Some(c.name.to_uppercase()),
                    ids,
                    lines: conn.iter().map(|_| loc()).collect(),
                    connectivity: conn,
                });
            }
        }
        mesh.rebuild_index();
        mesh
    }

    /// Coordinates of each component after its constraints: carrier, ring.
    pub fn component_dofs(&self) -> Vec<(String, usize)> {
        self.components
            .iter()
            .map(|c| (c.name.clone(), c.cc.n()))
            .collect()
    }

    /// The platform reference point in model axes: the still-water level,
    /// one hub height below the rotor node (docs/theory/platform.md §3).
    pub fn platform_reference(&self) -> [f64; 3] {
        let r = self.positions[self.rotor_node];
        [r[0], r[1] - self.config.turbine.hub_height_m, r[2]]
    }

    /// Output name of the mesh frequency of every stage: the alias of
    /// `<stage>.f_mesh` if the description gives one (li2019: `f_p`,
    /// `f_e12`, `f_e34`), else `f_<stage>`.
    pub fn mesh_frequency_names(&self) -> Vec<String> {
        let aliases = Aliases::new(&self.config.aliases);
        self.config
            .stages
            .iter()
            .map(|s| {
                let canonical = format!("{}.f_mesh", s.name);
                let shown = aliases.display(&canonical);
                if shown == canonical {
                    format!("f_{}", s.name)
                } else {
                    shown
                }
            })
            .collect()
    }

    /// The output name of a node (its first name).
    pub fn node_name(&self, node: usize) -> Option<&str> {
        self.named
            .iter()
            .find(|n| n.node == node)
            .map(|n| n.name.as_str())
    }

    /// The reference output channel: θz of the gear on the generator's
    /// shaft (`gear4.theta_z` for li2019), used by the plots, the sweep
    /// amplitude and the excitation ranking.
    pub fn reference_channel(&self) -> String {
        let name = self.node_name(self.reference_node).unwrap_or("generator");
        format!("{name}.theta_z")
    }

    /// Node of a named node.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.named.iter().find(|n| n.name == name).map(|n| n.node)
    }

    /// Mean-stiffness mesh elements (for K̄), each cut into its face slices.
    fn mean_meshes(&self) -> Res<Vec<SlicedMesh>> {
        let mut out = Vec::new();
        for (e, info) in self.meshes.elements().zip(&self.mesh_info) {
            let m = MeshElement::new(
                e.id(),
                [e.nodes()[0], e.nodes()[1]],
                e.layout(),
                e.stiffness_model().to_mean(),
            )
            .and_then(|m| SlicedMesh::new(m, info.slices.len(), info.face_width_m))
            .map_err(|e| DrivetrainError::Model(format!("mesh {}: {e}", info.name)))?;
            out.push(m);
        }
        Ok(out)
    }

    fn assemble(&self, parts: &[&dyn Substructure]) -> Res<ReducedSystem> {
        let mean = self.mean_meshes()?;
        let mut refs: Vec<&dyn Element> = self.elements.iter().map(|e| e.as_ref()).collect();
        refs.extend(mean.iter().map(|e| e as &dyn Element));
        let ps: Vec<Part<'_>> = parts
            .iter()
            .zip(&self.components)
            .map(|(s, c)| Part {
                sub: *s,
                interface_global: c.system_global.clone(),
            })
            .collect();
        ReducedSystem::assemble(&self.dofs, &ps, &refs).map_err(|source| {
            DrivetrainError::Reduction {
                context: "system assembly".into(),
                source,
            }
        })
    }

    /// Rigid-body influence of the assembled system's coordinates; `full`
    /// gives the unreduced components' interior coordinates their rigid
    /// motion, otherwise modal coordinates get 0 (docs/theory/craig-bampton.md §7).
    /// `M R` in the assembled system's coordinates, each Craig–Bampton
    /// component contributing `T_cᵀ M_c r_c` (its full rigid motion,
    /// interior included) instead of `M_r,c [r_b; 0]`: the two agree for a
    /// free component, whose constraint modes carry its rigid motion, but
    /// not for a clamped one, whose interior the constraint modes hold at
    /// the clamp (docs/theory/craig-bampton.md §7).
    fn mass_influence_system(
        &self,
        sys: &ReducedSystem,
        cbs: &[CraigBampton],
        rigid_sys: &[Vec<f64>],
    ) -> Res<Vec<Vec<f64>>> {
        let reference = self.platform_reference();
        let mut out: Vec<Vec<f64>> = rigid_sys.iter().map(|r| matvec(&sys.m, r)).collect();
        for (p, (cb, comp)) in cbs.iter().zip(&self.components).enumerate() {
            let nb = comp.boundary.len();
            for (j, f_sys) in out.iter_mut().enumerate() {
                // the component's rigid motion j on every coordinate
                let r: Vec<f64> = comp
                    .coords
                    .iter()
                    .map(|(x, d)| {
                        let rho = [
                            x[0] - reference[0],
                            x[1] - reference[1],
                            x[2] - reference[2],
                        ];
                        platform::rigid_influence_row(rho, *d)[j]
                    })
                    .collect();
                let exact = cb.reduce_load(&matvec(&comp.cc.m, &r)).map_err(|source| {
                    DrivetrainError::Reduction {
                        context: format!("{} base-excitation load", comp.name),
                        source,
                    }
                })?;
                let mut rb = vec![0.0; cb.n_reduced()];
                for (k, &c) in comp.boundary.iter().enumerate() {
                    rb[k] = r[c];
                }
                let approx = matvec(cb.reduced_mass(), &rb);
                let modal = sys.modal_range(p);
                for (k, (e, a)) in exact.iter().zip(&approx).enumerate() {
                    let i = if k < nb {
                        sys.physical(comp.system_global[k])
                    } else {
                        modal.map(|(off, _)| off + k - nb)
                    };
                    if let Some(i) = i {
                        f_sys[i] += e - a;
                    }
                }
            }
        }
        Ok(out)
    }

    fn rigid_vectors(&self, sys: &ReducedSystem, interiors: Option<&[FullPart]>) -> Vec<Vec<f64>> {
        let n = sys.n();
        let reference = self.platform_reference();
        let mut r = vec![vec![0.0; n]; 6];
        let put = |i: usize, x: [f64; 3], d: usize, r: &mut Vec<Vec<f64>>| {
            let rho = [
                x[0] - reference[0],
                x[1] - reference[1],
                x[2] - reference[2],
            ];
            for (j, c) in platform::rigid_influence_row(rho, d).iter().enumerate() {
                r[j][i] = *c;
            }
        };
        for (node, x) in self.positions.iter().enumerate() {
            for d in 0..6 {
                if let Some(i) = sys.physical(6 * node + d) {
                    put(i, *x, d, &mut r);
                }
            }
        }
        if let Some(fp) = interiors {
            for (p, (part, comp)) in fp.iter().zip(&self.components).enumerate() {
                let Some((off, nk)) = sys.modal_range(p) else {
                    continue;
                };
                let nb = part.boundary.len();
                for j in 0..nk {
                    let ci = part.order[nb + j];
                    let (x, d) = comp.coords[ci];
                    put(off + j, x, d, &mut r);
                }
            }
        }
        r
    }

    /// Every mesh term's direction in model coordinates (`coord` maps a
    /// DOF `6·node + d` to its coordinate) and which mesh and share it is:
    /// per mesh its mid-face α, or α_i = α + s_i γ per face slice.
    fn mesh_alpha(
        &self,
        coord: &dyn Fn(usize) -> Option<usize>,
    ) -> (Vec<Vec<(usize, f64)>>, Vec<MeshTerm>) {
        let mut alphas = Vec::new();
        let mut terms = Vec::new();
        for (m, (e, info)) in self.meshes.elements().zip(&self.mesh_info).enumerate() {
            let nodes = e.nodes();
            for (slice, s) in info.slices.iter().enumerate() {
                let a = if info.slices.len() == 1 {
                    *e.alpha()
                } else {
                    e.alpha_at(s.offset_m)
                };
                let mut v = Vec::new();
                for (k, &node) in nodes.iter().enumerate().take(2) {
                    for d in 0..6 {
                        let w = a[6 * k + d];
                        if w != 0.0 {
                            if let Some(i) = coord(6 * node + d) {
                                v.push((i, w));
                            }
                        }
                    }
                }
                alphas.push(v);
                terms.push(MeshTerm {
                    mesh: m,
                    slice,
                    weight: s.weight,
                });
            }
        }
        (alphas, terms)
    }

    /// The full FE model (no reduction).
    pub fn full_model(&self) -> Res<LinearModel> {
        let t0 = std::time::Instant::now();
        let parts: Vec<FullPart> = self
            .components
            .iter()
            .map(FullPart::new)
            .collect::<Res<_>>()?;
        let subs: Vec<&dyn Substructure> = parts.iter().map(|p| p as &dyn Substructure).collect();
        let sys = self.assemble(&subs)?;
        let rigid = self.rigid_vectors(&sys, Some(&parts));
        let mass_influence = rigid.iter().map(|r| matvec(&sys.m, r)).collect();
        let mut index = BTreeMap::new();
        for nn in &self.named {
            for d in 0..6 {
                if let Some(i) = sys.physical(6 * nn.node + d) {
                    index.insert(6 * nn.node + d, i);
                }
            }
        }
        let (mesh_alpha, mesh_terms) = self.mesh_alpha(&|g| sys.physical(g));
        let recovery = Recovery {
            level2: None,
            system: sys.clone(),
            parts: parts
                .iter()
                .cloned()
                .map(|p| PartRecovery::Full(Box::new(p)))
                .collect(),
            components: self.components.clone(),
        };
        Ok(LinearModel {
            kind: ModelKind::Full,
            recovery,
            c_elements: nonzero(sys.c.clone()),
            k: sys.k,
            m: sys.m,
            index,
            rigid,
            mass_influence,
            mesh_alpha,
            mesh_terms,
            build_seconds: t0.elapsed().as_secs_f64(),
            cache: cache::CacheReport::default(),
        })
    }

    /// The reduced (two-level Craig–Bampton) model.
    pub fn reduced_model(&self) -> Res<LinearModel> {
        let t0 = std::time::Instant::now();
        let r = &self.config.reduction;
        let jobs: Vec<ReductionJob<'_>> = self
            .components
            .iter()
            .map(|c| ReductionJob {
                k: &c.cc.k,
                m: &c.cc.m,
                boundary: c.boundary.clone(),
                options: CbOptions::with_modes(if c.kind == ComponentKind::Carrier {
                    r.carrier_modes
                } else {
                    r.ring_modes
                }),
            })
            .collect();
        let mut report = cache::CacheReport::default();
        let cbs: Vec<CraigBampton> = cache::reduce_all_cached(&self.cache, &jobs, &mut report)
            .into_iter()
            .zip(&self.components)
            .map(|(res, c)| {
                res.map_err(|source| DrivetrainError::Reduction {
                    context: format!("{} reduction", c.name),
                    source,
                })
            })
            .collect::<Res<_>>()?;
        let subs: Vec<&dyn Substructure> = cbs.iter().map(|p| p as &dyn Substructure).collect();
        let sys = self.assemble(&subs)?;
        let rigid_sys = self.rigid_vectors(&sys, None);
        let mass_influence_sys = self.mass_influence_system(&sys, &cbs, &rigid_sys)?;
        // level 2: keep every named node
        let mut keep_nodes: Vec<usize> = self.named.iter().map(|n| n.node).collect();
        keep_nodes.sort_unstable();
        keep_nodes.dedup();
        let mut boundary = Vec::new();
        let mut index = BTreeMap::new();
        for &node in &keep_nodes {
            for d in 0..6 {
                if let Some(i) = sys.physical(6 * node + d) {
                    index.insert(6 * node + d, boundary.len());
                    boundary.push(i);
                }
            }
        }
        let cb = cache::reduce_cached(
            &self.cache,
            &sys.k,
            &sys.m,
            &boundary,
            &CbOptions::with_modes(r.system_modes),
            &mut report,
        )
        .map_err(|source| DrivetrainError::Reduction {
            context: "system reduction".into(),
            source,
        })?;
        let n = cb.n_reduced();
        let mass_influence = mass_influence_sys
            .iter()
            .map(|f| cb.reduce_load(f))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|source| DrivetrainError::Reduction {
                context: "base-excitation load, system level".into(),
                source,
            })?;
        let rigid = rigid_sys
            .iter()
            .map(|col| {
                let mut v = vec![0.0; n];
                for (j, &i) in boundary.iter().enumerate() {
                    v[j] = col[i];
                }
                v
            })
            .collect();
        // element damping touches kept DOFs only (bearing and generator nodes): exact
        let c_elements = match nonzero(sys.c.clone()) {
            None => None,
            Some(c) => Some(restrict(&c, &boundary, sys.n(), n)?),
        };
        let (mesh_alpha, mesh_terms) = self.mesh_alpha(&|g| index.get(&g).copied());
        let recovery = Recovery {
            level2: Some(cb.clone()),
            system: sys.clone(),
            parts: cbs
                .iter()
                .cloned()
                .map(|c| PartRecovery::Cb(Box::new(c)))
                .collect(),
            components: self.components.clone(),
        };
        Ok(LinearModel {
            kind: ModelKind::Reduced,
            recovery,
            k: cb.reduced_stiffness().clone(),
            m: cb.reduced_mass().clone(),
            c_elements,
            index,
            rigid,
            mass_influence,
            mesh_alpha,
            mesh_terms,
            build_seconds: t0.elapsed().as_secs_f64(),
            cache: report,
        })
    }

    /// Use `cache` for the reductions of [`Drivetrain::reduced_model`].
    pub fn with_cache(mut self, cache: cache::ReductionCache) -> Self {
        self.cache = cache;
        self
    }

    /// Build the requested model.
    pub fn model(&self, kind: ModelKind) -> Res<LinearModel> {
        match kind {
            ModelKind::Reduced => self.reduced_model(),
            ModelKind::Full => self.full_model(),
        }
    }
}

/// `c` restricted to the kept coordinates `boundary` (system coordinates,
/// the first coordinates of the `n`-coordinate reduced model); an entry on
/// a coordinate not kept is an error.
fn restrict(c: &CscMatrix, boundary: &[usize], n_sys: usize, n: usize) -> Res<CscMatrix> {
    let mut pos = vec![usize::MAX; n_sys];
    for (j, &i) in boundary.iter().enumerate() {
        pos[i] = j;
    }
    let mut t = Vec::new();
    for j in 0..c.ncols() {
        for p in c.col_ptr()[j]..c.col_ptr()[j + 1] {
            let (a, b) = (pos[c.row_idx()[p]], pos[j]);
            if a == usize::MAX || b == usize::MAX {
                return Err(DrivetrainError::Model(
                    "element damping on a DOF that the reduction does not keep".into(),
                ));
            }
            t.push((a, b, c.values()[p]));
        }
    }
    Ok(CscMatrix::from_triplets(n, n, &t)?)
}

/// `A x` as a new vector.
pub(crate) fn matvec(a: &CscMatrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    a.matvec(x, &mut y);
    y
}

fn nonzero(c: Option<CscMatrix>) -> Option<CscMatrix> {
    c.filter(|c| c.values().iter().any(|v| *v != 0.0))
}
