//! [`Drivetrain::build`]: one step per subsystem over the node registry.
//!
//! Order: gears and meshes of every stage (their nodes are the members'
//! shaft stations), carriers with their planet bearings, rings, shafts
//! (beams through every member and bearing station), bearings to ground,
//! rotor and generator. Fixed DOFs and rigid links are collected and put
//! into the DOF map last.
use std::collections::{BTreeMap, HashSet};

use cms::mpc::{Mpc, Rbe2, Rbe3};
use fe_beam::{BeamMaterial, BeamSection, LumpedMass, SpringDamper, TimoshenkoBeam};
use fe_core::mesh::Mesh;
use fe_core::{Dof, DofMap, Element};
use gear_mesh::train::{StageMeshes, TrainMeshes, TrainStage};
use gear_mesh::{MeshStiffness, PlanetaryNodes, PlanetaryParams, RingModel};

use super::components::{
    carrier_mesh, contact_window, make_component, read_mesh, ring_mesh, set_nodes,
};
use super::{
    BearingInfo, BearingSpeed, Component, ComponentKind, Drivetrain, MeshInfo, MeshPair, Registry,
    Res,
};
use crate::config::{
    BearingGroup, GearConfig, LoadedConfig, MaterialConfig, ModelConfig, RigidConfig, ShaftConfig,
    StageConfig, TorsionBoundary,
};
use crate::error::DrivetrainError;
use crate::topology::{Gearbox, MemberName, member_name};

fn diag6(v: [f64; 6], s_trans: f64) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    for i in 0..6 {
        m[i][i] = v[i] * if i < 3 { s_trans } else { 1.0 };
    }
    m
}

/// A 6×6 matrix given in a planet's frame (x radial, y tangential, z axial)
/// in model axes: `T K Tᵀ` with `T = diag(R, R)`, `R` the rotation by the
/// planet angle `psi_rad` about `+z` (docs/theory/drivetrain.md §12).
fn planet_frame(k: [[f64; 6]; 6], psi_rad: f64) -> [[f64; 6]; 6] {
    let (s, c) = psi_rad.sin_cos();
    let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let t = |i: usize, j: usize| {
        if i / 3 == j / 3 { r[i % 3][j % 3] } else { 0.0 }
    };
    let mut out = [[0.0; 6]; 6];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let mut acc = 0.0;
            for a in 0..6 {
                let ta = t(i, a);
                if ta == 0.0 {
                    continue;
                }
                for b in 0..6 {
                    acc += ta * k[a][b] * t(j, b);
                }
            }
            *v = acc;
        }
    }
    // exact symmetry (the products above are symmetric up to round-off)
    for i in 0..6 {
        for j in 0..i {
            let m = 0.5 * (out[i][j] + out[j][i]);
            out[i][j] = m;
            out[j][i] = m;
        }
    }
    out
}

fn config_err(m: String) -> DrivetrainError {
    DrivetrainError::Config(m)
}

/// A rigid disk `diag(m, m, m, I, I, J)` on `node` (kg, kg·m²).
fn disk(node: usize, mass: f64, i: f64, j: f64) -> Res<Box<dyn Element>> {
    Ok(Box::new(LumpedMass::disk(
        node,
        mass,
        i,
        j,
        [0.0, 0.0, 1.0],
    )?))
}

fn gear_disk(node: usize, g: &GearConfig) -> Res<Box<dyn Element>> {
    disk(node, g.mass_kg, g.i_kgm2, g.j_kgm2)
}

fn rigid_disk(node: usize, r: &RigidConfig) -> Res<Box<dyn Element>> {
    disk(node, r.mass_kg, r.i_kgm2, r.j_kgm2)
}

/// The state of a build: the registry, elements and constraints so far.
struct Build<'a> {
    cfg: &'a LoadedConfig,
    c: &'a ModelConfig,
    gb: &'a Gearbox,
    reg: Registry,
    elements: Vec<Box<dyn Element>>,
    beams: Vec<[usize; 2]>,
    next_id: u64,
    components: Vec<Component>,
    /// Fixed DOFs: node and DOF (`None`: all six).
    fixed: Vec<(usize, Option<Dof>)>,
    /// Rigid links: master, slave.
    links: Vec<(usize, usize)>,
    /// Shaft station of every stage member on a shaft: axial `z` and node.
    stations: BTreeMap<String, (f64, usize)>,
    /// Node of a shell carrier's downwind bore or a rigid carrier, by stage.
    carrier_bearing_node: BTreeMap<String, usize>,
    bearing_nodes: Vec<Option<usize>>,
    mesh_info: Vec<MeshInfo>,
    bearing_info: Vec<BearingInfo>,
    planet_bearings: Vec<BearingInfo>,
}

impl Drivetrain {
    /// Build the system from a description (no reduction yet): validate it,
    /// solve its gear train, then run the builder steps.
    pub fn build(cfg: &LoadedConfig) -> Res<Self> {
        let c = &cfg.model;
        c.validate()
            .map_err(|m| config_err(format!("{}: {m}", cfg.source)))?;
        let gb = Gearbox::of(c).map_err(|m| config_err(format!("{}: {m}", cfg.source)))?;
        let mut b = Build {
            cfg,
            c,
            gb: &gb,
            reg: Registry::new(super::Aliases::new(&c.aliases)),
            elements: Vec::new(),
            beams: Vec::new(),
            next_id: 0,
            components: Vec::new(),
            fixed: Vec::new(),
            links: Vec::new(),
            stations: BTreeMap::new(),
            carrier_bearing_node: BTreeMap::new(),
            bearing_nodes: vec![None; c.bearings.len()],
            mesh_info: Vec::new(),
            bearing_info: Vec::new(),
            planet_bearings: Vec::new(),
        };
        let meshes = b.stages()?;
        b.carriers(&meshes)?;
        b.rings()?;
        b.shafts()?;
        b.bearings()?;
        let (rotor_node, generator_node) = b.rotor_and_generator()?;
        b.check_aliases()?;
        let reference_node = b.reference_node(generator_node);
        let dofs = b.dof_map()?;
        let Build {
            reg,
            elements,
            components,
            beams,
            mesh_info,
            mut bearing_info,
            planet_bearings,
            ..
        } = b;
        bearing_info.extend(planet_bearings);
        Ok(Drivetrain {
            config: c.clone(),
            gearbox: gb,
            meshes,
            mesh_info,
            bearings: bearing_info,
            positions: reg.positions,
            named: reg.named,
            rotor_node,
            generator_node,
            reference_node,
            elements,
            components,
            dofs,
            beams,
            cache: super::cache::ReductionCache::Off,
        })
    }
}

impl Build<'_> {
    fn id(&mut self) -> u64 {
        self.next_id += 1;
        self.next_id
    }

    /// Gear nodes, gear masses and the meshes of every stage.
    fn stages(&mut self) -> Res<TrainMeshes> {
        let mut built = Vec::with_capacity(self.gb.train.stages.len());
        let mut first_id = 0;
        for (s, stage) in self.gb.train.stages.iter().enumerate() {
            let sc = &self.c.stages[s];
            let m = match stage {
                TrainStage::Planetary(p) => self.planetary_stage(sc, p, first_id)?,
                TrainStage::Parallel(p) => {
                    let w = self.reg.named_node(
                        &format!("{}.wheel", sc.name),
                        p.wheel_centre_m,
                        true,
                    )?;
                    let q = self.reg.node([0.0; 3]);
                    self.reg.name(&format!("{}.pinion", sc.name), q, true)?;
                    let m = StageMeshes::build(stage, None, Some([w, q]), first_id).map_err(
                        |source| DrivetrainError::Gear {
                            context: format!("stages.{}", sc.name),
                            source,
                        },
                    )?;
                    if let StageMeshes::Parallel(pm) = &m {
                        self.reg.positions[q] = pm.pinion_centre_m;
                    }
                    for (member, node, g) in [("wheel", w, &sc.wheel), ("pinion", q, &sc.pinion)] {
                        let g = g.as_ref().ok_or_else(|| {
                            config_err(format!("stages.{}: no {member}", sc.name))
                        })?;
                        self.elements.push(gear_disk(node, g)?);
                        self.stations
                            .insert(format!("{}.{member}", sc.name), (sc.z_m, node));
                    }
                    self.mesh_info(
                        &sc.name,
                        &m,
                        &[(
                            format!("{}.wheel-pinion", sc.name),
                            MeshPair::WheelPinion,
                            [format!("{}.wheel", sc.name), format!("{}.pinion", sc.name)],
                        )],
                    )?;
                    m
                }
            };
            first_id += m.elements().len();
            built.push(m);
        }
        Ok(TrainMeshes::new(built, self.gb.train.member_speed.clone()))
    }

    fn mesh_info(
        &mut self,
        stage: &str,
        m: &StageMeshes,
        names: &[(String, MeshPair, [String; 2])],
    ) -> Res<()> {
        let stage = self
            .c
            .stages
            .iter()
            .position(|s| s.name == stage)
            .unwrap_or_default();
        let sc = &self.c.stages[stage];
        for (e, (name, pair, gears)) in m.elements().iter().zip(names) {
            let model = e.stiffness_model();
            let face_width_m = face_width_m(sc, *pair);
            let slices = gear_mesh::face_slices(sc.face_slices as usize, face_width_m, name)
                .map_err(|source| DrivetrainError::Gear {
                    context: format!("stages.{}.face_slices", sc.name),
                    source,
                })?;
            self.mesh_info.push(MeshInfo {
                name: self.reg.display(name),
                stage,
                pair: *pair,
                gears: gears.clone(),
                element: e.clone(),
                mean_k: model.mean(),
                min_max_k: model.min_max(),
                face_width_m,
                slices,
            });
        }
        Ok(())
    }

    /// Sun, planet and ring nodes of a planetary stage, their masses and
    /// meshes (ring pitch nodes for a shell ring, one ring node for a rigid one).
    fn planetary_stage(
        &mut self,
        sc: &StageConfig,
        p: &PlanetaryParams,
        first_id: usize,
    ) -> Res<StageMeshes> {
        let st = &sc.name;
        let n = p.angles().len();
        let rigid_ring = sc.ring_gear.as_ref().is_some_and(|r| r.rigid.is_some());
        let mut p = p.clone();
        p.ring_model = if rigid_ring {
            RingModel::RigidRing
        } else {
            RingModel::PitchNodes
        };
        let sun = self
            .reg
            .named_node(&format!("{st}.sun"), p.origin_m, true)?;
        let planets: Vec<usize> = (1..=n)
            .map(|k| {
                self.reg
                    .named_node(&format!("{st}.planet{k}"), [0.0; 3], true)
            })
            .collect::<Res<_>>()?;
        let ring: Vec<usize> = if rigid_ring {
            vec![
                self.reg
                    .named_node(&format!("{st}.ring"), p.origin_m, true)?,
            ]
        } else {
            (1..=n)
                .map(|k| {
                    self.reg
                        .named_node(&format!("{st}.ring_pitch{k}"), [0.0; 3], false)
                })
                .collect::<Res<_>>()?
        };
        let nodes = PlanetaryNodes {
            sun,
            planets: planets.clone(),
            ring: ring.clone(),
        };
        let m = StageMeshes::build(&TrainStage::Planetary(p), Some(&nodes), None, first_id)
            .map_err(|source| DrivetrainError::Gear {
                context: format!("stages.{st}"),
                source,
            })?;
        if let StageMeshes::Planetary(pm) = &m {
            for (k, &node) in planets.iter().enumerate() {
                self.reg.positions[node] = pm.planet_centres_m[k];
            }
            for (k, &node) in ring.iter().enumerate() {
                self.reg.positions[node] = pm.ring_node_positions_m[k];
            }
        }
        let (gs, gp) = match (&sc.sun, &sc.planet) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                return Err(config_err(format!(
                    "stages.{st}: sun and planet are needed"
                )));
            }
        };
        self.elements.push(gear_disk(sun, gs)?);
        for &pl in &planets {
            self.elements.push(gear_disk(pl, gp)?);
        }
        self.stations.insert(format!("{st}.sun"), (sc.z_m, sun));
        let mut names: Vec<(String, MeshPair, [String; 2])> = (1..=n)
            .map(|k| {
                (
                    format!("{st}.sun-planet{k}"),
                    MeshPair::SunPlanet,
                    [format!("{st}.sun"), format!("{st}.planet{k}")],
                )
            })
            .collect();
        names.extend((1..=n).map(|k| {
            (
                format!("{st}.planet{k}-ring"),
                MeshPair::PlanetRing,
                [format!("{st}.planet{k}"), format!("{st}.ring")],
            )
        }));
        self.mesh_info(st, &m, &names)?;
        Ok(m)
    }

    /// Carriers of every planetary stage with their planet bearings.
    fn carriers(&mut self, meshes: &TrainMeshes) -> Res<()> {
        for (s, stage) in self.gb.train.stages.iter().enumerate() {
            let (TrainStage::Planetary(p), Some(StageMeshes::Planetary(pm))) =
                (stage, meshes.stages.get(s))
            else {
                continue;
            };
            let sc = &self.c.stages[s];
            let cc = sc.carrier.as_ref().ok_or_else(|| {
                config_err(format!(
                    "stages.{}.carrier: a planetary stage needs a carrier",
                    sc.name
                ))
            })?;
            let held = p.held == gear_mesh::Member::Carrier;
            let pins = match &cc.rigid {
                Some(r) => self.rigid_carrier(sc, p.origin_m, &pm.planet_centres_m, r, held)?,
                None => self.shell_carrier(sc, p, &pm.planet_centres_m, held)?,
            };
            let pb = sc.planet_bearing.as_ref().ok_or_else(|| {
                config_err(format!(
                    "stages.{}.planet_bearing: a planetary stage needs planet bearings",
                    sc.name
                ))
            })?;
            let scale = self.c.calibration.planet_bearing_scale;
            for (k, &pin) in pins.iter().enumerate() {
                let planet = self
                    .reg
                    .require(&format!("{}.planet{}", sc.name, k + 1), "planet bearing")?;
                let c = pm.planet_centres_m[k];
                let psi = (c[1] - p.origin_m[1]).atan2(c[0] - p.origin_m[0]);
                let k_global = planet_frame(diag6(pb.stiffness, scale), psi);
                self.elements.push(Box::new(SpringDamper::between(
                    pin,
                    planet,
                    k_global,
                    Some(planet_frame(diag6(pb.damping, 1.0), psi)),
                )?));
                self.planet_bearings.push(BearingInfo {
                    name: format!("{}.planet{}", sc.name, k + 1),
                    node: planet,
                    other: Some(pin),
                    stiffness: k_global,
                    speed: BearingSpeed::PlanetRelative {
                        stage: s,
                        planet_teeth: sc.planet.as_ref().map_or(0, |g| g.teeth),
                    },
                    rating: pb.rating.clone(),
                });
            }
        }
        Ok(())
    }

    /// A rigid carrier: its node at the stage centre with the carrier's
    /// mass, pins rigidly tied to it (held: the pins are fixed instead).
    fn rigid_carrier(
        &mut self,
        sc: &StageConfig,
        origin: [f64; 3],
        centres: &[[f64; 3]],
        r: &RigidConfig,
        held: bool,
    ) -> Res<Vec<usize>> {
        let st = &sc.name;
        let carrier = if held {
            None
        } else {
            let n = self
                .reg
                .named_node(&format!("{st}.carrier"), origin, false)?;
            self.elements.push(rigid_disk(n, r)?);
            self.stations.insert(format!("{st}.carrier"), (sc.z_m, n));
            self.carrier_bearing_node.insert(st.clone(), n);
            Some(n)
        };
        let mut pins = Vec::with_capacity(centres.len());
        for (k, &x) in centres.iter().enumerate() {
            let pin = self
                .reg
                .named_node(&format!("{st}.pin{}", k + 1), x, false)?;
            match carrier {
                Some(cn) => self.links.push((cn, pin)),
                None => self.fixed.push((pin, None)),
            }
            pins.push(pin);
        }
        Ok(pins)
    }

    /// A shell carrier: RBE2 spiders on both bores, an RBE3 per pin; bore A
    /// is the carrier's station on its shaft (held: both bores fixed).
    fn shell_carrier(
        &mut self,
        sc: &StageConfig,
        p: &PlanetaryParams,
        centres: &[[f64; 3]],
        held: bool,
    ) -> Res<Vec<usize>> {
        let st = &sc.name;
        let what = format!("stages.{st}.carrier");
        let mesh = self.carrier_shell_mesh(sc, p)?;
        let o = p.origin_m;
        let centroid_z = |ids: &[usize]| {
            ids.iter().map(|&i| mesh.nodes[i].xyz[2]).sum::<f64>() / ids.len().max(1) as f64
        };
        let bore_a_set = set_nodes(&mesh, "BORE_A", &what)?;
        let bore_b_set = set_nodes(&mesh, "BORE_B", &what)?;
        let (za, zb) = (centroid_z(&bore_a_set), centroid_z(&bore_b_set));
        let bore_a =
            self.reg
                .named_node(&format!("{st}.carrier.bore_a"), [o[0], o[1], za], false)?;
        let bore_b =
            self.reg
                .named_node(&format!("{st}.carrier.bore_b"), [o[0], o[1], zb], false)?;
        let mut mpcs = vec![
            Mpc::Rbe2(Rbe2 {
                reference: [o[0], o[1], za],
                nodes: bore_a_set,
                rotations: true,
            }),
            Mpc::Rbe2(Rbe2 {
                reference: [o[0], o[1], zb],
                nodes: bore_b_set,
                rotations: true,
            }),
        ];
        let mut refs = vec![[o[0], o[1], za], [o[0], o[1], zb]];
        let mut sys = vec![bore_a, bore_b];
        let mut pins = Vec::with_capacity(centres.len());
        for (k, &pc) in centres.iter().enumerate() {
            let pin = self
                .reg
                .named_node(&format!("{st}.pin{}", k + 1), pc, false)?;
            mpcs.push(Mpc::Rbe3(Rbe3 {
                reference: pc,
                nodes: set_nodes(&mesh, &format!("PIN{}", k + 1), &what)?,
                weights: None,
            }));
            refs.push(pc);
            sys.push(pin);
            pins.push(pin);
        }
        if held {
            self.fixed.extend([(bore_a, None), (bore_b, None)]);
        } else {
            self.stations.insert(format!("{st}.carrier"), (za, bore_a));
        }
        self.carrier_bearing_node.insert(st.clone(), bore_b);
        let comp = make_component(what, ComponentKind::Carrier, mesh, &mpcs, &refs, &sys, &[])?;
        self.components.push(comp);
        Ok(pins)
    }

    fn carrier_shell_mesh(&self, sc: &StageConfig, p: &PlanetaryParams) -> Res<Mesh> {
        let cc = sc
            .carrier
            .as_ref()
            .ok_or_else(|| config_err(format!("stages.{}: no carrier", sc.name)))?;
        let what = format!("stages.{}.carrier", sc.name);
        match (&cc.generated, &cc.mesh) {
            (Some(g), _) => {
                let a = p.pairs().map_err(|e| config_err(format!("{what}: {e}")))?[0]
                    .geometry
                    .centre_distance_m;
                let mut m = carrier_mesh(
                    g,
                    &cc.material,
                    &self.c.calibration,
                    p.angles().len(),
                    a,
                    sc.z_m,
                )?;
                shift_xy(&mut m, p.origin_m);
                Ok(m)
            }
            (None, Some(path)) => read_mesh(
                self.cfg,
                path,
                &cc.shell_sections,
                &cc.material,
                &format!("{what}.mesh"),
            ),
            (None, None) => Err(config_err(format!("{what}: give generated, mesh or rigid"))),
        }
    }

    /// Rings of every planetary stage.
    fn rings(&mut self) -> Res<()> {
        for (s, stage) in self.gb.train.stages.iter().enumerate() {
            let TrainStage::Planetary(p) = stage else {
                continue;
            };
            let sc = &self.c.stages[s];
            let st = &sc.name;
            let rc = sc.ring_gear.as_ref().ok_or_else(|| {
                config_err(format!(
                    "stages.{st}.ring_gear: a planetary stage needs a ring body"
                ))
            })?;
            let held = p.held == gear_mesh::Member::Ring;
            if let Some(r) = &rc.rigid {
                let node = self.reg.require(&format!("{st}.ring"), "ring")?;
                self.elements.push(rigid_disk(node, r)?);
                if held {
                    self.fixed.push((node, None));
                } else {
                    self.stations.insert(format!("{st}.ring"), (sc.z_m, node));
                }
                continue;
            }
            if !held {
                return Err(config_err(format!(
                    "stages.{st}.ring_gear: a turning ring must be `rigid` (a shell ring is clamped to the housing)"
                )));
            }
            self.shell_ring(sc, p)?;
        }
        Ok(())
    }

    /// A clamped shell ring; each ring pitch node tied by an RBE2 spider to
    /// the rim nodes within the contact half angle.
    fn shell_ring(&mut self, sc: &StageConfig, p: &PlanetaryParams) -> Res<()> {
        let st = &sc.name;
        let what = format!("stages.{st}.ring_gear");
        let rc = sc
            .ring_gear
            .as_ref()
            .ok_or_else(|| config_err(format!("{what}: missing")))?;
        let width = sc.ring.as_ref().map_or(0.0, |r| r.width_mm * 1e-3);
        let (mesh, fixed_set) = match (&rc.generated, &rc.mesh) {
            (Some(g), _) => {
                let mut m = ring_mesh(g, &rc.material, &self.c.calibration, width, sc.z_m)?;
                shift_xy(&mut m, p.origin_m);
                (m, "END0")
            }
            (None, Some(path)) => {
                let m = read_mesh(
                    self.cfg,
                    path,
                    &rc.shell_sections,
                    &rc.material,
                    &format!("{what}.mesh"),
                )?;
                (m, "FIXED")
            }
            (None, None) => {
                return Err(config_err(format!("{what}: give generated, mesh or rigid")));
            }
        };
        let fixed = set_nodes(&mesh, fixed_set, &what)?;
        let clamped: HashSet<usize> = fixed.iter().copied().collect();
        let half = rc.contact_half_angle_deg.to_radians();
        let (mut mpcs, mut refs, mut sys) = (Vec::new(), Vec::new(), Vec::new());
        for k in 1..=p.angles().len() {
            let node = self.reg.require(&format!("{st}.ring_pitch{k}"), &what)?;
            let x = self.reg.positions[node];
            let tied = contact_window(&mesh, x, [p.origin_m[0], p.origin_m[1]], half, &clamped);
            if tied.is_empty() {
                return Err(config_err(format!(
                    "{what}: no rim node within {}° of ring pitch node {k}",
                    rc.contact_half_angle_deg
                )));
            }
            mpcs.push(Mpc::Rbe2(Rbe2 {
                reference: x,
                nodes: tied,
                rotations: true,
            }));
            refs.push(x);
            sys.push(node);
        }
        let comp = make_component(what, ComponentKind::Ring, mesh, &mpcs, &refs, &sys, &fixed)?;
        self.components.push(comp);
        Ok(())
    }

    /// Beams of every shaft through its members' and bearings' stations.
    fn shafts(&mut self) -> Res<()> {
        let mat = |m: &MaterialConfig| BeamMaterial {
            young: m.young_pa,
            poisson: m.poisson,
            density: m.density_kg_m3,
        };
        let material = mat(&self.c.shaft_defaults.material);
        for (i, sh) in self.c.shafts.iter().enumerate() {
            let mut st: Vec<(f64, Option<usize>, String)> = Vec::new();
            for m in &self.gb.shaft_members[i] {
                st.push(match m {
                    MemberName::Rotor => (self.c.rotor.z_m, None, "rotor".into()),
                    MemberName::Generator => (self.c.generator.z_m, None, "generator".into()),
                    MemberName::Stage(r) => {
                        let name = member_name(&self.c.stages, *r);
                        let &(z, n) = self.stations.get(&name).ok_or_else(|| {
                            config_err(format!(
                                "shafts.{}: `{name}` has no station on a shaft",
                                sh.name
                            ))
                        })?;
                        (z, Some(n), name)
                    }
                });
            }
            let first_bearing = st.len();
            let on_this: Vec<usize> = (0..self.c.bearings.len())
                .filter(|&b| self.c.bearings[b].at == sh.name)
                .collect();
            for &b in &on_this {
                let z = self.c.bearings[b].z_m.unwrap_or(f64::NAN);
                st.push((z, None, format!("bearing {}", self.c.bearings[b].name)));
            }
            check_one_node_per_station(sh, &st)?;
            let axis = self.gb.train.body_axis_m[i];
            let stations: Vec<(f64, Option<usize>)> = st.iter().map(|s| (s.0, s.1)).collect();
            let nodes = self.shaft(sh, axis, material, &stations)?;
            for (k, s) in st.iter().enumerate().take(first_bearing) {
                if s.1.is_none() {
                    self.reg.name(&s.2, nodes[k], false)?;
                }
            }
            for (k, &b) in on_this.iter().enumerate() {
                self.bearing_nodes[b] = Some(nodes[first_bearing + k]);
            }
        }
        Ok(())
    }

    /// Beams along shaft `s` on axis `xy`; `stations` are (z, existing
    /// node) pairs that must become nodes. Returns the node at each station.
    fn shaft(
        &mut self,
        s: &ShaftConfig,
        xy: [f64; 2],
        mat: BeamMaterial,
        stations: &[(f64, Option<usize>)],
    ) -> Res<Vec<usize>> {
        let what = format!("shafts.{}", s.name);
        let max_len = self.c.shaft_defaults.max_element_m;
        let dscale = self.c.calibration.shaft_diameter_scale;
        let mut zs: Vec<f64> = vec![s.start_z_m];
        let mut z = s.start_z_m;
        for seg in &s.segments {
            z += seg.length_m;
            zs.push(z);
        }
        zs.extend(stations.iter().map(|s| s.0));
        zs.sort_by(f64::total_cmp);
        zs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let mut fixed: Vec<(f64, usize)> = stations
            .iter()
            .filter_map(|&(z, n)| n.map(|n| (z, n)))
            .collect();
        let mut node_at = |b: &mut Self, z: f64| -> usize {
            if let Some(&(_, n)) = fixed.iter().find(|(zz, _)| (zz - z).abs() < 1e-9) {
                n
            } else {
                let n = b.reg.node([xy[0], xy[1], z]);
                fixed.push((z, n));
                n
            }
        };
        let mut prev = node_at(self, zs[0]);
        for w in zs.windows(2) {
            let (za, zb) = (w[0], w[1]);
            let ne = ((zb - za) / max_len).ceil().max(1.0) as usize;
            let sec = section_at(s, 0.5 * (za + zb), dscale, mat.poisson)
                .map_err(|e| config_err(format!("{what}: {e}")))?;
            for e in 1..=ne {
                let n = if e == ne {
                    node_at(self, zb)
                } else {
                    let zz = za + (zb - za) * e as f64 / ne as f64;
                    self.reg.node([xy[0], xy[1], zz])
                };
                let id = self.id();
                let (pa, pb) = (self.reg.positions[prev], self.reg.positions[n]);
                let beam =
                    TimoshenkoBeam::new(id, [prev, n], pa, pb, sec, mat, Some([1.0, 0.0, 0.0]))
                        .map_err(|e| config_err(format!("{what}: {e}")))?;
                self.elements.push(Box::new(beam));
                self.beams.push([prev, n]);
                prev = n;
            }
        }
        Ok(stations.iter().map(|&(z, _)| node_at(self, z)).collect())
    }

    /// Bearings from their stations (or carriers) to ground.
    fn bearings(&mut self) -> Res<()> {
        let cal = &self.c.calibration;
        for (i, bc) in self.c.bearings.iter().enumerate() {
            let node = match self.bearing_nodes[i] {
                Some(n) => n,
                None => {
                    let stage = bc.at.strip_suffix(".carrier").unwrap_or("");
                    *self.carrier_bearing_node.get(stage).ok_or_else(|| {
                        config_err(format!(
                            "bearings.{}: `at = \"{}\"` is neither a shaft nor a turning carrier",
                            bc.name, bc.at
                        ))
                    })?
                }
            };
            let s = match bc.calibration {
                BearingGroup::MainBearing => cal.main_bearing_scale,
                BearingGroup::ShaftBearing => cal.shaft_bearing_scale,
            };
            let k = match &bc.stiffness_matrix {
                Some(m) => m.map(|row| row.map(|v| v * s)),
                None => diag6(bc.stiffness, s),
            };
            self.elements.push(Box::new(SpringDamper::to_ground(
                node,
                k,
                Some(diag6(bc.damping, 1.0)),
            )?));
            self.reg
                .name(&format!("bearing.{}", bc.name), node, false)?;
            self.bearing_info.push(BearingInfo {
                name: bc.name.clone(),
                node,
                other: None,
                stiffness: k,
                speed: BearingSpeed::Body(bc.at.clone()),
                rating: bc.rating.clone(),
            });
        }
        Ok(())
    }

    /// Rotor and generator inertias and the torsional boundary condition.
    fn rotor_and_generator(&mut self) -> Res<(usize, usize)> {
        let rotor = self.reg.require("rotor", "[rotor]")?;
        let generator = self.reg.require("generator", "[generator]")?;
        let g = &self.c.generator;
        match g.boundary {
            TorsionBoundary::Spring => {
                let mut kg = [0.0; 6];
                kg[5] = g.torsional_stiffness_n_m_per_rad
                    * self.c.calibration.generator_stiffness_scale;
                let mut cg = [0.0; 6];
                cg[5] = g.torsional_damping_n_m_s_per_rad;
                self.elements.push(Box::new(SpringDamper::to_ground(
                    generator,
                    diag6(kg, 1.0),
                    Some(diag6(cg, 1.0)),
                )?));
            }
            TorsionBoundary::Locked => self.fixed.push((generator, Some(Dof::Rz))),
            TorsionBoundary::Free => {}
            TorsionBoundary::Slip => {
                let mut cg = [0.0; 6];
                cg[5] = g.torsional_damping_n_m_s_per_rad;
                self.elements.push(Box::new(SpringDamper::to_ground(
                    generator,
                    diag6([0.0; 6], 1.0),
                    Some(diag6(cg, 1.0)),
                )?));
            }
        }
        if g.inertia_kgm2 > 0.0 {
            self.elements.push(Box::new(LumpedMass::new(
                generator,
                0.0,
                [[0.0; 3], [0.0; 3], [0.0, 0.0, g.inertia_kgm2]],
            )?));
        }
        let r = &self.c.rotor;
        if r.mass_kg > 0.0 || r.inertia_kgm2 > 0.0 {
            self.elements.push(Box::new(LumpedMass::new(
                rotor,
                r.mass_kg,
                [[0.0; 3], [0.0; 3], [0.0, 0.0, r.inertia_kgm2]],
            )?));
        }
        Ok((rotor, generator))
    }

    /// Every exact alias names a node or a mesh that exists.
    fn check_aliases(&self) -> Res<()> {
        let mut known = self.reg.canonical.clone();
        for sc in &self.c.stages {
            known.extend(sc.members());
            known.push(format!("{}.f_mesh", sc.name));
            match sc.kind {
                crate::config::StageKind::Parallel => {
                    known.push(format!("{}.wheel-pinion", sc.name))
                }
                crate::config::StageKind::Planetary => {
                    for k in 1..=sc.planets.unwrap_or(0) {
                        known.push(format!("{}.sun-planet{k}", sc.name));
                        known.push(format!("{}.planet{k}-ring", sc.name));
                    }
                }
            }
        }
        if let Some((alias, canonical)) = self.reg.aliases().unknown(&known).next() {
            return Err(config_err(format!(
                "aliases.{alias}: there is no node or mesh `{canonical}`"
            )));
        }
        Ok(())
    }

    /// The node whose θz is the reference output: the gear on the
    /// generator's shaft, else the generator node (a direct drive).
    fn reference_node(&self, generator: usize) -> usize {
        self.gb.shaft_members[self.gb.generator_shaft]
            .iter()
            .find_map(|m| match m {
                MemberName::Stage(r) => self
                    .stations
                    .get(&member_name(&self.c.stages, *r))
                    .map(|s| s.1),
                _ => None,
            })
            .unwrap_or(generator)
    }

    /// The DOF map with the fixed DOFs and rigid links, renumbered.
    fn dof_map(&self) -> Res<DofMap> {
        let mut dofs = DofMap::new(self.reg.positions.len());
        for &(node, d) in &self.fixed {
            match d {
                Some(d) => dofs.fix(node, d)?,
                None => dofs.fix_node(node)?,
            }
        }
        for &(m, s) in &self.links {
            let (pm, ps) = (self.reg.positions[m], self.reg.positions[s]);
            dofs.add_rigid_link(m, s, [ps[0] - pm[0], ps[1] - pm[1], ps[2] - pm[2]])?;
        }
        dofs.renumber();
        Ok(dofs)
    }
}

fn shift_xy(m: &mut Mesh, o: [f64; 3]) {
    if o[0] != 0.0 || o[1] != 0.0 {
        for n in &mut m.nodes {
            n.xyz[0] += o[0];
            n.xyz[1] += o[1];
        }
    }
}

/// Two distinct members at one station of a shaft would share a node.
fn check_one_node_per_station(sh: &ShaftConfig, st: &[(f64, Option<usize>, String)]) -> Res<()> {
    for (i, a) in st.iter().enumerate() {
        for b in &st[i + 1..] {
            if let (Some(na), Some(nb)) = (a.1, b.1) {
                if na != nb && (a.0 - b.0).abs() < 1e-9 {
                    return Err(config_err(format!(
                        "shafts.{}: `{}` and `{}` sit at the same station z = {} m: two members on one node",
                        sh.name, a.2, b.2, a.0
                    )));
                }
            }
        }
    }
    Ok(())
}

/// The beam section of the segment of `s` holding the axial position `zm`.
fn section_at(
    s: &ShaftConfig,
    zm: f64,
    dscale: f64,
    poisson: f64,
) -> Result<BeamSection, fe_beam::BeamError> {
    let mut z0 = s.start_z_m;
    let mut seg = s.segments[s.segments.len() - 1];
    for sg in &s.segments {
        if zm <= z0 + sg.length_m {
            seg = *sg;
            break;
        }
        z0 += sg.length_m;
    }
    let ro = 0.5 * seg.outer_diameter_m * dscale;
    let ri = 0.5 * seg.inner_diameter_m * dscale;
    if ri > 0.0 {
        BeamSection::pipe(ro, ro - ri, poisson)
    } else {
        BeamSection::circle(ro, poisson)
    }
}

/// The common face width (m) of the two gears of a mesh of stage `sc`: the
/// narrower one's.
fn face_width_m(sc: &StageConfig, pair: MeshPair) -> f64 {
    let (a, b) = match pair {
        MeshPair::SunPlanet => (&sc.sun, &sc.planet),
        MeshPair::PlanetRing => (&sc.planet, &sc.ring),
        MeshPair::WheelPinion => (&sc.wheel, &sc.pinion),
    };
    let w = |g: &Option<crate::config::GearConfig>| g.as_ref().map_or(f64::NAN, |g| g.width_mm);
    1e-3 * w(a).min(w(b))
}

#[cfg(test)]
mod tests {
    use super::planet_frame;

    #[test]
    fn planet_frame_turns_radial_stiffness_with_the_planet() {
        let k = super::diag6([3.0, 1.0, 2.0, 5.0, 4.0, 0.0], 1.0);
        let q = planet_frame(k, std::f64::consts::FRAC_PI_2);
        // at 90° the radial direction is +y
        assert!((q[1][1] - 3.0).abs() < 1e-12 && (q[0][0] - 1.0).abs() < 1e-12);
        assert!((q[4][4] - 5.0).abs() < 1e-12 && (q[3][3] - 4.0).abs() < 1e-12);
        assert!(q[0][1].abs() < 1e-12 && (q[2][2] - 2.0).abs() < 1e-15);
        // isotropic values are unchanged in every direction
        let iso = super::diag6([4.0, 4.0, 1.0, 5.0, 5.0, 0.0], 1.0);
        for psi in [0.3, 2.0, 4.1] {
            let q = planet_frame(iso, psi);
            for i in 0..6 {
                for j in 0..6 {
                    assert!((q[i][j] - iso[i][j]).abs() < 1e-14, "{psi} {i} {j}");
                }
            }
        }
    }
}
