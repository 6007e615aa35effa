//! Structured S8 mesh generators for thin-walled gearbox parts.
//!
//! Every generator returns a [`fe_core::Mesh`] with one `ElementBlock` of
//! [`ElementType::S8`] per element set, the material, a `Section::Shell` per
//! element set, and node sets for boundaries and interfaces. Export to
//! `.inp` with `fe_io::write_inp(&mesh)`, or with [`crate::ccx::write_inp`]
//! (the minimal CalculiX deck this crate uses for its cross-checks).
//!
//! Patches are built on a `(2n+1)×(2m+1)` grid of the mapping
//! `(u, v) ∈ [0,1]² → x` (mid-side nodes on the exact curve), coincident
//! nodes of adjacent patches are merged, and every element is oriented so
//! that its normal points to the side the generator documents.

use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;

use fe_core::Mesh;
use fe_core::mesh::{ElementBlock, ElementType, Material, Section, SourceLoc};
use fe_core::vec3::{cross, dot};

use crate::element::ShellMaterial;
use crate::error::{Result, ShellError};
use crate::shape::shape;

type V3 = [f64; 3];

/// Thickness and material of a generated shell.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellProps {
    /// Thickness (m).
    pub thickness: f64,
    /// Material.
    pub material: ShellMaterial,
    /// Material name written to the mesh (upper case).
    pub material_name: String,
}

impl Default for ShellProps {
    /// 10 mm structural steel.
    fn default() -> Self {
        ShellProps {
            thickness: 0.01,
            material: ShellMaterial::default(),
            material_name: "STEEL".into(),
        }
    }
}

impl ShellProps {
    /// Check thickness and material.
    pub fn validate(&self) -> Result<()> {
        positive("thickness", self.thickness)?;
        self.material.validate()
    }
}

fn positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ShellError::InvalidParameter {
            name,
            value: v,
            reason: "must be positive and finite",
        })
    }
}

fn count(name: &'static str, n: usize) -> Result<()> {
    if n == 0 {
        Err(ShellError::InvalidParameter {
            name,
            value: 0.0,
            reason: "needs at least one element",
        })
    } else {
        Ok(())
    }
}

fn gen_loc() -> SourceLoc {
    SourceLoc {
        file: "fe-shell generator".into(),
        line: 0,
    }
}

struct Builder {
    mesh: Mesh,
    keys: HashMap<[i64; 3], u64>,
    tol: f64,
    elems: Vec<(String, [u64; 8])>,
}

impl Builder {
    fn new(size: f64) -> Self {
        Builder {
            mesh: Mesh::new(),
            keys: HashMap::new(),
            tol: 1e-9 * size,
            elems: Vec::new(),
        }
    }

    fn node(&mut self, x: V3) -> u64 {
        let key = [
            (x[0] / self.tol).round() as i64,
            (x[1] / self.tol).round() as i64,
            (x[2] / self.tol).round() as i64,
        ];
        if let Some(&id) = self.keys.get(&key) {
            return id;
        }
        let id = self.mesh.nodes.len() as u64 + 1;
        // ids are fresh by construction
        let _ = self.mesh.add_node(id, x);
        self.keys.insert(key, id);
        id
    }

    /// Mesh the map `f: [0,1]² → x` with `nu × nv` elements.
    fn patch(&mut self, elset: &str, nu: usize, nv: usize, f: &dyn Fn(f64, f64) -> V3) {
        let (gu, gv) = (2 * nu + 1, 2 * nv + 1);
        let mut grid = vec![0u64; gu * gv];
        for j in 0..gv {
            for i in 0..gu {
                if i % 2 == 1 && j % 2 == 1 {
                    continue;
                }
                grid[j * gu + i] =
                    self.node(f(i as f64 / (2 * nu) as f64, j as f64 / (2 * nv) as f64));
            }
        }
        let at = |i: usize, j: usize| grid[j * gu + i];
        for b in 0..nv {
            for a in 0..nu {
                let (i, j) = (2 * a, 2 * b);
                self.elems.push((
                    elset.to_string(),
                    [
                        at(i, j),
                        at(i + 2, j),
                        at(i + 2, j + 2),
                        at(i, j + 2),
                        at(i + 1, j),
                        at(i + 2, j + 1),
                        at(i + 1, j + 2),
                        at(i, j + 1),
                    ],
                ));
            }
        }
    }

    fn coords(&self, id: u64) -> V3 {
        self.mesh.nodes[(id - 1) as usize].xyz
    }

    /// Orient the elements so that `x_,ξ × x_,η` at the centre has a
    /// non-negative component along `want(centre)`; add blocks, material,
    /// sections (`(elset, thickness)`).
    fn finish(
        mut self,
        props: &ShellProps,
        sections: &[(&str, f64)],
        want: &dyn Fn(V3) -> V3,
    ) -> Mesh {
        let (_, nr, ns) = shape(0.0, 0.0);
        let mut blocks: BTreeMap<String, ElementBlock> = BTreeMap::new();
        let elems = std::mem::take(&mut self.elems);
        for (next, (elset, mut c)) in (1u64..).zip(elems) {
            let x: Vec<V3> = c.iter().map(|&id| self.coords(id)).collect();
            let mut a = [0.0; 3];
            let mut b = [0.0; 3];
            let mut ctr = [0.0; 3];
            for k in 0..8 {
                for d in 0..3 {
                    a[d] += nr[k] * x[k][d];
                    b[d] += ns[k] * x[k][d];
                }
            }
            for k in 4..8 {
                for d in 0..3 {
                    ctr[d] += 0.25 * x[k][d];
                }
            }
            let n = cross(a, b);
            if dot(n, want(ctr)) < 0.0 {
                c = [c[0], c[3], c[2], c[1], c[7], c[6], c[5], c[4]];
            }
            let blk = blocks.entry(elset.clone()).or_insert_with(|| ElementBlock {
                kind: ElementType::S8,
                elset: Some(elset.clone()),
                ids: Vec::new(),
                connectivity: Vec::new(),
                lines: Vec::new(),
            });
            blk.ids.push(next);
            blk.connectivity.push(c.to_vec());
            blk.lines.push(gen_loc());
        }
        for (name, blk) in blocks {
            self.mesh.element_sets.insert(name, blk.ids.clone());
            self.mesh.blocks.push(blk);
        }
        let mname = props.material_name.to_ascii_uppercase();
        self.mesh.materials.insert(
            mname.clone(),
            Material {
                name: mname.clone(),
                young: props.material.young,
                poisson: props.material.poisson,
                density: props.material.density,
                loc: gen_loc(),
            },
        );
        for &(elset, t) in sections {
            self.mesh.sections.push(Section::Shell {
                elset: elset.to_string(),
                material: mname.clone(),
                thickness: t,
                loc: gen_loc(),
            });
        }
        self.mesh
    }
}

/// Add a node set of all nodes satisfying `pred`.
fn add_set(mesh: &mut Mesh, name: &str, pred: &dyn Fn(V3) -> bool) {
    let ids: Vec<u64> = mesh
        .nodes
        .iter()
        .filter(|n| pred(n.xyz))
        .map(|n| n.id)
        .collect();
    mesh.node_sets.insert(name.to_string(), ids);
}

/// Element set of every generator's single-thickness shell.
pub const SHELL_ELSET: &str = "SHELL";

/// Flat rectangle `[0, lx] × [0, ly]` in the plane z = 0, `nx × ny`
/// elements, normal +z. Node sets `X0`, `X1`, `Y0`, `Y1` (edges) and
/// `CLAMPED` (= `X0`, the cantilever root).
pub fn rectangle(lx: f64, ly: f64, nx: usize, ny: usize, props: &ShellProps) -> Result<Mesh> {
    positive("lx", lx)?;
    positive("ly", ly)?;
    count("nx", nx)?;
    count("ny", ny)?;
    props.validate()?;
    let mut b = Builder::new(lx.max(ly));
    b.patch(SHELL_ELSET, nx, ny, &|u, v| [u * lx, v * ly, 0.0]);
    let tol = 1e-9 * lx.max(ly);
    let mut m = b.finish(props, &[(SHELL_ELSET, props.thickness)], &|_| {
        [0.0, 0.0, 1.0]
    });
    add_set(&mut m, "X0", &|x| x[0].abs() < tol);
    add_set(&mut m, "X1", &|x| (x[0] - lx).abs() < tol);
    add_set(&mut m, "Y0", &|x| x[1].abs() < tol);
    add_set(&mut m, "Y1", &|x| (x[1] - ly).abs() < tol);
    add_set(&mut m, "CLAMPED", &|x| x[0].abs() < tol);
    Ok(m)
}

/// Holes on a pitch circle of an annular plate (carrier pin bores).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HolePattern {
    /// Number of holes (≥ 2), equally spaced; hole 1 is on the +x axis.
    pub count: usize,
    /// Pitch-circle radius (m).
    pub pitch_radius: f64,
    /// Hole radius (m).
    pub radius: f64,
    /// Elements from the hole edge to the sector boundary (≥ 1).
    pub n_ring: usize,
}

/// An annular plate in the plane `z`, centred on the z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnnulusSpec {
    /// Inner (bore) radius (m).
    pub inner_radius: f64,
    /// Outer radius (m).
    pub outer_radius: f64,
    /// Axial position of the plate (m).
    pub z: f64,
    /// Elements around the circumference (a multiple of the hole count when
    /// holes are given; with holes, `n_circ / count` elements lie along the
    /// inner and outer arc of each hole's sector).
    pub n_circ: usize,
    /// Elements across the radial width (along each sector's radial edge).
    pub n_radial: usize,
    /// Optional holes.
    pub holes: Option<HolePattern>,
}

impl AnnulusSpec {
    /// Check the geometry.
    pub fn validate(&self) -> Result<()> {
        positive("inner_radius", self.inner_radius)?;
        positive("outer_radius", self.outer_radius - self.inner_radius)?;
        count("n_circ", self.n_circ)?;
        count("n_radial", self.n_radial)?;
        if let Some(h) = self.holes {
            if h.count < 2 {
                return Err(ShellError::InvalidParameter {
                    name: "holes.count",
                    value: h.count as f64,
                    reason: "needs at least 2 holes",
                });
            }
            count("holes.n_ring", h.n_ring)?;
            if self.n_circ % h.count != 0 {
                return Err(ShellError::InvalidParameter {
                    name: "n_circ",
                    value: self.n_circ as f64,
                    reason: "must be a multiple of the hole count",
                });
            }
            positive("holes.radius", h.radius)?;
            let room = (h.pitch_radius - self.inner_radius)
                .min(self.outer_radius - h.pitch_radius)
                .min(h.pitch_radius * (PI / h.count as f64).sin());
            if h.radius >= 0.9 * room {
                return Err(ShellError::InvalidParameter {
                    name: "holes.radius",
                    value: h.radius,
                    reason: "hole too large for its sector (must be < 0.9 × distance to the sector edges)",
                });
            }
        }
        Ok(())
    }
}

/// Mesh one annulus (plain or with holes) into `b` under `elset`.
fn annulus_into(b: &mut Builder, s: &AnnulusSpec, elset: &str) {
    let (ri, ro, z) = (s.inner_radius, s.outer_radius, s.z);
    match s.holes {
        None => {
            b.patch(elset, s.n_radial, s.n_circ, &|u, v| {
                let r = ri + u * (ro - ri);
                let p = 2.0 * PI * v;
                [r * p.cos(), r * p.sin(), z]
            });
        }
        Some(h) => {
            let dphi = 2.0 * PI / h.count as f64;
            for k in 0..h.count {
                let pc = dphi * k as f64;
                let (pa, pb) = (pc - 0.5 * dphi, pc + 0.5 * dphi);
                let sector = HoleSector {
                    s,
                    h: &h,
                    elset,
                    pc,
                    pa,
                    pb,
                    n_radial: s.n_radial,
                };
                sector.mesh_into(b, &|u| polar(ro - u * (ro - ri), pb), &|u| {
                    polar(ri + u * (ro - ri), pa)
                });
            }
        }
    }
}

fn polar(r: f64, p: f64) -> [f64; 2] {
    [r * p.cos(), r * p.sin()]
}

/// The O-grid of one hole: the sector `φ ∈ [pa, pb]` (rad) of the annulus
/// around hole `pc`, meshed by four patches from the hole edge to the
/// sector's outer arc, radial edge b, inner arc and radial edge a.
struct HoleSector<'a> {
    s: &'a AnnulusSpec,
    h: &'a HolePattern,
    elset: &'a str,
    pc: f64,
    pa: f64,
    pb: f64,
    /// Elements along each radial edge.
    n_radial: usize,
}

impl HoleSector<'_> {
    /// Mesh the sector; `edge_b(u)` runs along the radial edge φ = pb from
    /// the outer to the inner radius, `edge_a(u)` along φ = pa from the
    /// inner to the outer radius (`u ∈ [0, 1]`, points (m) in the plane).
    fn mesh_into(
        &self,
        b: &mut Builder,
        edge_b: &dyn Fn(f64) -> [f64; 2],
        edge_a: &dyn Fn(f64) -> [f64; 2],
    ) {
        let (s, h) = (self.s, *self.h);
        let (ri, ro, z) = (s.inner_radius, s.outer_radius, s.z);
        let (pc, pa, pb, elset) = (self.pc, self.pa, self.pb, self.elset);
        let nc = s.n_circ / h.count;
        let c = [h.pitch_radius * pc.cos(), h.pitch_radius * pc.sin()];
        // local angle of a point seen from the hole centre (0 = radial outward)
        let local = |q: [f64; 2]| {
            let d = [q[0] - c[0], q[1] - c[1]];
            let x = d[0] * pc.cos() + d[1] * pc.sin();
            let y = -d[0] * pc.sin() + d[1] * pc.cos();
            y.atan2(x)
        };
        let b_oa = local(polar(ro, pa));
        let b_ob = local(polar(ro, pb));
        let b_ib = local(polar(ri, pb));
        let b_ia = local(polar(ri, pa)) + 2.0 * PI;
        let hole = move |beta: f64| {
            let g = pc + beta;
            [c[0] + h.radius * g.cos(), c[1] + h.radius * g.sin()]
        };
        let blend = move |hp: [f64; 2], ep: [f64; 2], v: f64| {
            [
                (1.0 - v) * hp[0] + v * ep[0],
                (1.0 - v) * hp[1] + v * ep[1],
                z,
            ]
        };
        // outer arc C_oa → C_ob
        b.patch(elset, nc, h.n_ring, &|u, v| {
            blend(
                hole(b_oa + u * (b_ob - b_oa)),
                polar(ro, pa + u * (pb - pa)),
                v,
            )
        });
        // radial edge b, C_ob → C_ib
        b.patch(elset, self.n_radial, h.n_ring, &|u, v| {
            blend(hole(b_ob + u * (b_ib - b_ob)), edge_b(u), v)
        });
        // inner arc C_ib → C_ia
        b.patch(elset, nc, h.n_ring, &|u, v| {
            blend(
                hole(b_ib + u * (b_ia - b_ib)),
                polar(ri, pb - u * (pb - pa)),
                v,
            )
        });
        // radial edge a, C_ia → C_oa
        b.patch(elset, self.n_radial, h.n_ring, &|u, v| {
            blend(
                hole(b_ia - 2.0 * PI + u * (b_oa - (b_ia - 2.0 * PI))),
                edge_a(u),
                v,
            )
        });
    }
}

fn hole_sets(m: &mut Mesh, h: &HolePattern, tol: f64, z: Option<f64>) {
    let dphi = 2.0 * PI / h.count as f64;
    for k in 0..h.count {
        let pc = dphi * k as f64;
        let c = [h.pitch_radius * pc.cos(), h.pitch_radius * pc.sin()];
        let r = h.radius;
        add_set(m, &format!("PIN{}", k + 1), &|x| {
            let d = ((x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2)).sqrt();
            (d - r).abs() < tol && z.is_none_or(|z| (x[2] - z).abs() < tol)
        });
    }
}

/// Annular plate (optionally with holes on a pitch circle, as a carrier
/// plate), normal +z. Node sets `BORE` (inner edge), `OUTER`, `CLAMPED`
/// (= `BORE`), and `PIN1`…`PINn` (hole edges; hole 1 on +x, counter-clockwise).
pub fn annulus(spec: &AnnulusSpec, props: &ShellProps) -> Result<Mesh> {
    spec.validate()?;
    props.validate()?;
    let mut b = Builder::new(spec.outer_radius);
    annulus_into(&mut b, spec, SHELL_ELSET);
    let mut m = b.finish(props, &[(SHELL_ELSET, props.thickness)], &|_| {
        [0.0, 0.0, 1.0]
    });
    let tol = 1e-7 * spec.outer_radius;
    let (ri, ro) = (spec.inner_radius, spec.outer_radius);
    let rad = |x: V3| x[0].hypot(x[1]);
    add_set(&mut m, "BORE", &|x| (rad(x) - ri).abs() < tol);
    add_set(&mut m, "OUTER", &|x| (rad(x) - ro).abs() < tol);
    add_set(&mut m, "CLAMPED", &|x| (rad(x) - ri).abs() < tol);
    if let Some(h) = &spec.holes {
        hole_sets(&mut m, h, tol, None);
    }
    Ok(m)
}

/// Cylinder segment of radius `radius` about the z axis, `z ∈ [0, length]`,
/// angle `φ ∈ [phi0, phi1]` (rad, measured from +x), `n_circ × n_axial`
/// elements, normal radially outward. A full turn (`phi1 − phi0 = 2π`)
/// closes the mesh. Node sets `END0` (z = 0), `END1` (z = L), `CLAMPED`
/// (= `END0`), and for open segments `EDGE0` (φ = phi0), `EDGE1` (φ = phi1).
pub fn cylinder_segment(
    radius: f64,
    length: f64,
    phi0: f64,
    phi1: f64,
    n_circ: usize,
    n_axial: usize,
    props: &ShellProps,
) -> Result<Mesh> {
    positive("radius", radius)?;
    positive("length", length)?;
    positive("phi1 - phi0", phi1 - phi0)?;
    if phi1 - phi0 > 2.0 * PI * (1.0 + 1e-12) {
        return Err(ShellError::InvalidParameter {
            name: "phi1 - phi0",
            value: phi1 - phi0,
            reason: "must not exceed 2π",
        });
    }
    count("n_circ", n_circ)?;
    count("n_axial", n_axial)?;
    props.validate()?;
    let full = (phi1 - phi0 - 2.0 * PI).abs() < 1e-12;
    let mut b = Builder::new(radius.max(length));
    b.patch(SHELL_ELSET, n_circ, n_axial, &|u, v| {
        // a closed ring reuses the exact start point at u = 1
        let p = if full && u == 1.0 {
            phi0
        } else {
            phi0 + u * (phi1 - phi0)
        };
        [radius * p.cos(), radius * p.sin(), v * length]
    });
    let mut m = b.finish(props, &[(SHELL_ELSET, props.thickness)], &|x| {
        [x[0], x[1], 0.0]
    });
    let tol = 1e-7 * radius.max(length);
    add_set(&mut m, "END0", &|x| x[2].abs() < tol);
    add_set(&mut m, "END1", &|x| (x[2] - length).abs() < tol);
    add_set(&mut m, "CLAMPED", &|x| x[2].abs() < tol);
    if !full {
        for (name, p) in [("EDGE0", phi0), ("EDGE1", phi1)] {
            let (c, s) = (p.cos(), p.sin());
            add_set(&mut m, name, &|x| {
                (x[0] * s - x[1] * c).abs() < tol && (x[0] * c + x[1] * s) > 0.0
            });
        }
    }
    Ok(m)
}

/// A general mapped surface: `nu × nv` elements of the map
/// `map: (u, v) ∈ [0,1]² → x` (m), elements oriented so that their normal
/// has a non-negative component along `normal(x)`. Coincident nodes are
/// merged (closed surfaces close). No node sets are added; add them with
/// [`add_node_set`]. `size` is the model's length scale (m) for the merge
/// tolerance (10⁻⁹ · size).
pub fn mapped_surface(
    nu: usize,
    nv: usize,
    size: f64,
    map: &dyn Fn(f64, f64) -> [f64; 3],
    normal: &dyn Fn([f64; 3]) -> [f64; 3],
    props: &ShellProps,
) -> Result<Mesh> {
    count("nu", nu)?;
    count("nv", nv)?;
    positive("size", size)?;
    props.validate()?;
    let mut b = Builder::new(size);
    b.patch(SHELL_ELSET, nu, nv, map);
    Ok(b.finish(props, &[(SHELL_ELSET, props.thickness)], normal))
}

/// Add (or replace) a node set of all nodes whose coordinates satisfy `pred`.
pub fn add_node_set(mesh: &mut Mesh, name: &str, pred: &dyn Fn([f64; 3]) -> bool) {
    add_set(mesh, name, pred)
}

/// Full cylinder (ring-gear rim): [`cylinder_segment`] over 2π.
pub fn cylinder(
    radius: f64,
    length: f64,
    n_circ: usize,
    n_axial: usize,
    props: &ShellProps,
) -> Result<Mesh> {
    cylinder_segment(radius, length, 0.0, 2.0 * PI, n_circ, n_axial, props)
}

/// A two-plate planet carrier: two equal annular plates (with pin holes)
/// at z = 0 and z = `separation`, joined midway between the holes by flat
/// radial webs ([`carrier`], [`WebStyle::Radial`]) or by posts
/// ([`carrier_with`], [`WebStyle::Posts`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarrierSpec {
    /// The plate (its `z` is ignored; holes are required for webs to sit
    /// between them). The plate at z = 0 is "A", the other "B".
    pub plate: AnnulusSpec,
    /// Axial distance between the plate mid-surfaces (m).
    pub separation: f64,
    /// Thickness of the radial webs (m); used by [`WebStyle::Radial`] only
    /// (a post's thickness is its [`PostSpec::depth`]).
    pub web_thickness: f64,
    /// Elements along the web or post height (axial).
    pub n_web: usize,
}

/// How the two plates of a carrier are joined ([`carrier_with`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum WebStyle {
    /// Flat radial webs spanning the plates' radial width in the
    /// axial–radial planes midway between the holes, shell normal +φ,
    /// thickness [`CarrierSpec::web_thickness`], `n_radial × n_web`
    /// elements each (the mesh of [`carrier`]). They couple the plates in
    /// torsion only through their out-of-plane bending: the 1.5 MW model's
    /// carrier with them is 3.5 × softer in torsion than with solid posts
    /// (docs/theory/shells.md §9).
    Radial,
    /// One post per gap between adjacent holes ([`PostSpec`]): a
    /// tangentially oriented wall that carries the torque in its plane.
    Posts(PostSpec),
}

/// A carrier post: a cylindrical-segment wall (shell normal radially
/// outward) of radius [`mid_radius`](Self::mid_radius) about the carrier
/// axis, centred on the bisector between two adjacent pin holes, spanning
/// `±half_angle` about it and the full separation from plate A to plate B.
/// Its shell thickness is the post's radial depth, so that it stands for a
/// solid post of the annular-sector cross-section
/// `[mid_radius − depth/2, mid_radius + depth/2] × [−half_angle, half_angle]`.
///
/// The plates are meshed so that they have node lines where the posts meet
/// them: each hole's O-grid sector is narrowed by `half_angle` on both
/// sides, and the strip between two sectors, under a post, is meshed by
/// polar patches of `n_width` elements around: from the inner radius to
/// the post's *footprint* `[mid_radius ± depth/2] × [±half_angle]`, across
/// the footprint, and from it to the outer radius, with node circles at
/// the footprint's radii and at `mid_radius`, where the wall's end lines
/// merge with the plate. The radial edges of the
/// hole sectors share these node radii; the plates then have
/// `max(1, round(n_radial · ℓ / (r_o − r_i)))` elements along each of the
/// four radial segments ℓ between `r_i`, the footprint's radii,
/// `mid_radius` and `r_o`, and `count · (n_circ / count + n_width)`
/// elements around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostSpec {
    /// Radius of the post's mid-surface (m).
    pub mid_radius: f64,
    /// Radial depth of the post (m): the wall's shell thickness.
    pub depth: f64,
    /// Half of the angle the post spans about the bisector between two
    /// adjacent holes (rad); the post's width at `mid_radius` is
    /// `2 · half_angle · mid_radius` (m).
    pub half_angle: f64,
    /// Elements across the post's width (tangential, ≥ 1).
    pub n_width: usize,
    /// How the post is joined to the plates.
    pub joint: PostJoint,
}

/// The joint between a post and a plate ([`PostSpec::joint`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum PostJoint {
    /// The wall's end lines merge with the plates' node circles at
    /// `mid_radius`; nothing else. The plate under a post then bends like
    /// the rest of the plate, and the carrier comes out about 25 % too soft
    /// in torsion against a solid post (docs/theory/shells.md
    /// §9).
    Line,
    /// As `Line`, and the plate under each post (its footprint
    /// `[mid_radius ± depth/2] × [±half_angle]`, element set `POST_FEET`)
    /// is rigid: a solid post many plate thicknesses deep does not let the
    /// plate bend inside its footprint. "Rigid" is a material of
    /// [`RIGID_FOOTPRINT_FACTOR`] × the Young's modulus (named with
    /// [`JOINT_MATERIAL_SUFFIX`]; same Poisson ratio and density, so the
    /// mass is unchanged).
    RigidFootprint,
}

/// Young's-modulus multiplier (–) that makes a post's footprint rigid
/// ([`PostJoint::RigidFootprint`]): the torsional stiffness of the 1.5 MW
/// carrier changes by 0.3–0.5 % from 10⁵ to 10⁶ (docs/theory/shells.md
/// §9), while 10⁶ makes a modal analysis of it iterate five times longer
/// (153 against 23 Lanczos restarts) for a 0.2 % change of its first 12
/// frequencies.
pub const RIGID_FOOTPRINT_FACTOR: f64 = 1.0e5;

impl PostSpec {
    /// Check the post against the plate of `spec` (holes required).
    pub fn validate(&self, spec: &CarrierSpec) -> Result<()> {
        positive("posts.mid_radius", self.mid_radius)?;
        positive("posts.depth", self.depth)?;
        positive("posts.half_angle", self.half_angle)?;
        count("posts.n_width", self.n_width)?;
        let p = &spec.plate;
        let (r1, r2) = self.radii();
        if !(r1 > p.inner_radius && r2 < p.outer_radius) {
            return Err(ShellError::InvalidParameter {
                name: "posts.mid_radius",
                value: self.mid_radius,
                reason: "the post (mid_radius ± depth/2) must lie strictly between the plate's inner and outer radius",
            });
        }
        let holes = p.holes.ok_or(ShellError::InvalidParameter {
            name: "plate.holes",
            value: 0.0,
            reason: "a carrier needs pin holes (the posts sit between them)",
        })?;
        let half_gap = PI / holes.count as f64;
        if self.half_angle >= 0.5 * half_gap {
            return Err(ShellError::InvalidParameter {
                name: "posts.half_angle",
                value: self.half_angle,
                reason: "a post may span at most half of the angle between two holes (2 · half_angle < π / count)",
            });
        }
        let room = (holes.pitch_radius - p.inner_radius)
            .min(p.outer_radius - holes.pitch_radius)
            .min(holes.pitch_radius * (half_gap - self.half_angle).sin());
        if holes.radius >= 0.9 * room {
            return Err(ShellError::InvalidParameter {
                name: "holes.radius",
                value: holes.radius,
                reason: "hole too large for its sector between the posts (must be < 0.9 × distance to the sector edges)",
            });
        }
        Ok(())
    }

    /// Inner and outer radius of the post's footprint (m).
    fn radii(&self) -> (f64, f64) {
        (
            self.mid_radius - 0.5 * self.depth,
            self.mid_radius + 0.5 * self.depth,
        )
    }
}

/// Element set of the carrier plates.
pub const PLATES_ELSET: &str = "PLATES";
/// Element set of the carrier webs ([`WebStyle::Radial`]).
pub const WEBS_ELSET: &str = "WEBS";
/// Element set of the carrier posts' walls ([`WebStyle::Posts`]; thickness
/// [`PostSpec::depth`]).
pub const POSTS_ELSET: &str = "POSTS";
/// Element set of the plate elements under the posts with a
/// [`PostJoint::RigidFootprint`] joint (plate thickness).
pub const POST_FEET_ELSET: &str = "POST_FEET";

/// Two-plate carrier with radial webs ([`CarrierSpec`],
/// [`WebStyle::Radial`]). Plates have normal +z, webs normal +φ. Element
/// sets `PLATES` (thickness `props.thickness`) and `WEBS`
/// (`web_thickness`). Node sets `PIN1`…`PINn` (hole edges of both plates),
/// `BORE_A`, `BORE_B`, `BORE` (both), `OUTER_A`, `OUTER_B`.
pub fn carrier(spec: &CarrierSpec, props: &ShellProps) -> Result<Mesh> {
    carrier_with(spec, &WebStyle::Radial, props)
}

/// Two-plate carrier ([`CarrierSpec`]) with the plates joined as `webs`
/// says. Plates have normal +z (element set `PLATES`, thickness
/// `props.thickness`); radial webs normal +φ (`WEBS`, `web_thickness`);
/// posts normal radially outward (`POSTS`, [`PostSpec::depth`]; with [`PostJoint::RigidFootprint`] the plate
/// under the posts in `POST_FEET`). Node sets `PIN1`…`PINn`
/// (hole edges of both plates; hole 1 on +x, counter-clockwise), `BORE_A`
/// (bore edge of plate A, z = 0), `BORE_B` (z = separation), `BORE`
/// (both), `OUTER_A`, `OUTER_B`. [`WebStyle::Radial`] gives the mesh of
/// [`carrier`].
pub fn carrier_with(spec: &CarrierSpec, webs: &WebStyle, props: &ShellProps) -> Result<Mesh> {
    spec.plate.validate()?;
    props.validate()?;
    positive("separation", spec.separation)?;
    if *webs == WebStyle::Radial {
        positive("web_thickness", spec.web_thickness)?;
    }
    count("n_web", spec.n_web)?;
    let holes = spec.plate.holes.ok_or(ShellError::InvalidParameter {
        name: "plate.holes",
        value: 0.0,
        reason: "a carrier needs pin holes (the webs sit between them)",
    })?;
    let mut m = match webs {
        WebStyle::Radial => radial_webs(spec, &holes, props),
        WebStyle::Posts(post) => {
            post.validate(spec)?;
            posts(spec, &holes, post, props)
        }
    };
    carrier_sets(&mut m, spec, &holes);
    Ok(m)
}

/// The mesh of [`carrier`] (plates and radial webs, no node sets).
fn radial_webs(spec: &CarrierSpec, holes: &HolePattern, props: &ShellProps) -> Mesh {
    let h = spec.separation;
    let mut b = Builder::new(spec.plate.outer_radius.max(h));
    let mut pa = spec.plate;
    pa.z = 0.0;
    annulus_into(&mut b, &pa, PLATES_ELSET);
    let mut pb = spec.plate;
    pb.z = h;
    annulus_into(&mut b, &pb, PLATES_ELSET);
    let (ri, ro) = (spec.plate.inner_radius, spec.plate.outer_radius);
    let dphi = 2.0 * PI / holes.count as f64;
    for k in 0..holes.count {
        let p = dphi * (k as f64 + 0.5);
        b.patch(WEBS_ELSET, spec.plate.n_radial, spec.n_web, &|u, v| {
            let r = ri + u * (ro - ri);
            [r * p.cos(), r * p.sin(), v * h]
        });
    }
    let ztol = 1e-7 * h;
    b.finish(
        props,
        &[
            (PLATES_ELSET, props.thickness),
            (WEBS_ELSET, spec.web_thickness),
        ],
        &|x| {
            if x[2].abs() < ztol || (x[2] - h).abs() < ztol {
                [0.0, 0.0, 1.0]
            } else {
                [-x[1], x[0], 0.0]
            }
        },
    )
}

/// Node sets of a carrier mesh (see [`carrier_with`]).
fn carrier_sets(m: &mut Mesh, spec: &CarrierSpec, holes: &HolePattern) {
    let h = spec.separation;
    let (ri, ro) = (spec.plate.inner_radius, spec.plate.outer_radius);
    let tol = 1e-7 * ro.max(h);
    let rad = |x: V3| x[0].hypot(x[1]);
    hole_sets(m, holes, tol, None);
    add_set(m, "BORE_A", &|x| {
        (rad(x) - ri).abs() < tol && x[2].abs() < tol
    });
    add_set(m, "BORE_B", &|x| {
        (rad(x) - ri).abs() < tol && (x[2] - h).abs() < tol
    });
    add_set(m, "BORE", &|x| {
        (rad(x) - ri).abs() < tol && (x[2].abs() < tol || (x[2] - h).abs() < tol)
    });
    add_set(m, "OUTER_A", &|x| {
        (rad(x) - ro).abs() < tol && x[2].abs() < tol
    });
    add_set(m, "OUTER_B", &|x| {
        (rad(x) - ro).abs() < tol && (x[2] - h).abs() < tol
    });
}

/// Node radii (m) of the plates' radial grid lines with posts: the
/// segments between `ri`, the footprint's inner radius `r1`, the wall's
/// radius `rm`, the footprint's outer radius `r2` and `ro`, with
/// `max(1, round(n_radial · length / (ro − ri)))` elements each, two grid
/// points per element plus the last; and the grid indices of `r1` and
/// `r2`.
fn post_radii(plate: &AnnulusSpec, post: &PostSpec) -> (Vec<f64>, [usize; 2]) {
    let (ri, ro) = (plate.inner_radius, plate.outer_radius);
    let (r1, r2) = post.radii();
    let breaks = [ri, r1, post.mid_radius, r2, ro];
    let mut r = vec![ri];
    let mut marks = [0usize; 2];
    for (j, w) in breaks.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let n = ((plate.n_radial as f64 * (b - a) / (ro - ri)).round() as usize).max(1);
        for q in 1..=2 * n {
            r.push(if q == 2 * n {
                b
            } else {
                a + (b - a) * q as f64 / (2 * n) as f64
            });
        }
        if j == 0 {
            marks[0] = r.len() - 1;
        } else if j == 2 {
            marks[1] = r.len() - 1;
        }
    }
    (r, marks)
}

/// Grid value `table[lo + round(t · (hi − lo))]` for `t ∈ [0, 1]`: patches
/// sample their parameter at `i / (2n)`, so this picks grid point `i`.
fn on_grid(table: &[f64], lo: usize, hi: usize, t: f64) -> f64 {
    let i = lo as f64 + (t * (hi as f64 - lo as f64)).round();
    table[(i as usize).min(table.len() - 1)]
}

/// The carrier with posts (plates, walls, footprints; no node sets).
fn posts(spec: &CarrierSpec, holes: &HolePattern, post: &PostSpec, props: &ShellProps) -> Mesh {
    let h = spec.separation;
    let mut b = Builder::new(spec.plate.outer_radius.max(h));
    let (radii, marks) = post_radii(&spec.plate, post);
    let rigid = post.joint == PostJoint::RigidFootprint;
    for z in [0.0, h] {
        let mut plate = spec.plate;
        plate.z = z;
        post_plate_into(&mut b, &plate, holes, post, &radii, marks, rigid);
    }
    let dphi = 2.0 * PI / holes.count as f64;
    for k in 0..holes.count {
        let p0 = dphi * (k as f64 + 0.5) - post.half_angle;
        let span = 2.0 * post.half_angle;
        let rm = post.mid_radius;
        b.patch(POSTS_ELSET, post.n_width, spec.n_web, &|u, v| {
            let p = p0 + u * span;
            [rm * p.cos(), rm * p.sin(), v * h]
        });
    }
    let mut sections = vec![(PLATES_ELSET, props.thickness), (POSTS_ELSET, post.depth)];
    if rigid {
        sections.push((POST_FEET_ELSET, props.thickness));
    }
    let ztol = 1e-7 * h;
    let mut m = b.finish(props, &sections, &|x| {
        if x[2].abs() < ztol || (x[2] - h).abs() < ztol {
            [0.0, 0.0, 1.0]
        } else {
            [x[0], x[1], 0.0]
        }
    });
    if rigid {
        rigid_feet(&mut m, props);
    }
    m
}

/// Name of the rigid footprint's material ([`PostJoint::RigidFootprint`]):
/// the shell material's name with this suffix.
pub const JOINT_MATERIAL_SUFFIX: &str = "_JOINT";

/// Give the footprint section (`POST_FEET`) a material of
/// [`RIGID_FOOTPRINT_FACTOR`] × the Young's modulus of `props` (same
/// Poisson ratio and density, so that the mass is unchanged).
fn rigid_feet(m: &mut Mesh, props: &ShellProps) {
    let name = format!(
        "{}{JOINT_MATERIAL_SUFFIX}",
        props.material_name.to_ascii_uppercase()
    );
    m.materials.insert(
        name.clone(),
        Material {
            name: name.clone(),
            young: RIGID_FOOTPRINT_FACTOR * props.material.young,
            poisson: props.material.poisson,
            density: props.material.density,
            loc: gen_loc(),
        },
    );
    for sec in &mut m.sections {
        if let Section::Shell {
            elset, material, ..
        } = sec
        {
            if elset == POST_FEET_ELSET {
                *material = name.clone();
            }
        }
    }
}

/// One carrier plate (at `plate.z`) with node lines for the posts: the
/// hole sectors narrowed by the posts' half angle, their radial edges on
/// the grid `radii`, and between them the strip under each post (polar
/// patches from the bore to the footprint, across it, and from it to the
/// rim; the footprint in `POST_FEET` when `feet`, else in `PLATES`).
fn post_plate_into(
    b: &mut Builder,
    plate: &AnnulusSpec,
    holes: &HolePattern,
    post: &PostSpec,
    radii: &[f64],
    marks: [usize; 2],
    feet: bool,
) {
    let z = plate.z;
    let last = radii.len() - 1;
    let n_radial = last / 2;
    let dphi = 2.0 * PI / holes.count as f64;
    let al = post.half_angle;
    for k in 0..holes.count {
        let pc = dphi * k as f64;
        let (pa, pb) = (dphi * (k as f64 - 0.5) + al, dphi * (k as f64 + 0.5) - al);
        let sector = HoleSector {
            s: plate,
            h: holes,
            elset: PLATES_ELSET,
            pc,
            pa,
            pb,
            n_radial,
        };
        sector.mesh_into(b, &|u| polar(on_grid(radii, last, 0, u), pb), &|u| {
            polar(on_grid(radii, 0, last, u), pa)
        });
        let foot = if feet { POST_FEET_ELSET } else { PLATES_ELSET };
        let strips = [
            (0, marks[0], PLATES_ELSET),
            (marks[0], marks[1], foot),
            (marks[1], last, PLATES_ELSET),
        ];
        for (lo, hi, elset) in strips {
            b.patch(elset, post.n_width, (hi - lo) / 2, &|u, v| {
                let p = pb + u * 2.0 * al;
                let r = on_grid(radii, lo, hi, v);
                [r * p.cos(), r * p.sin(), z]
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate() -> AnnulusSpec {
        AnnulusSpec {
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
        }
    }

    fn spec() -> CarrierSpec {
        CarrierSpec {
            plate: plate(),
            separation: 0.42,
            web_thickness: 0.048,
            n_web: 4,
        }
    }

    fn post(joint: PostJoint) -> PostSpec {
        PostSpec {
            mid_radius: 0.48,
            depth: 0.20,
            half_angle: 12f64.to_radians(),
            n_width: 2,
            joint,
        }
    }

    fn props() -> ShellProps {
        ShellProps {
            thickness: 0.0556,
            ..Default::default()
        }
    }

    /// Element edges (sorted corner pair) → (use count, mid-side node).
    fn edges(m: &Mesh, elset: Option<&str>) -> BTreeMap<(u64, u64), (usize, u64)> {
        let mut out: BTreeMap<(u64, u64), (usize, u64)> = BTreeMap::new();
        for blk in &m.blocks {
            if elset.is_some_and(|s| blk.elset.as_deref() != Some(s)) {
                continue;
            }
            for c in &blk.connectivity {
                for k in 0..4 {
                    let (a, b) = (c[k], c[(k + 1) % 4]);
                    let e = out.entry((a.min(b), a.max(b))).or_insert((0, c[4 + k]));
                    assert_eq!(e.1, c[4 + k], "edge {a}-{b}: two different mid-side nodes");
                    e.0 += 1;
                }
            }
        }
        out
    }

    fn xyz(m: &Mesh, id: u64) -> V3 {
        m.nodes[m.node_index(id).unwrap()].xyz
    }

    #[test]
    fn posts_share_their_end_edges_with_both_plates() {
        for joint in [PostJoint::Line, PostJoint::RigidFootprint] {
            let m = carrier_with(&spec(), &WebStyle::Posts(post(joint)), &props()).unwrap();
            let all = edges(&m, None);
            let posts = edges(&m, Some(POSTS_ELSET));
            let mut joined = 0;
            for (&(a, b), &(_, mid)) in &posts {
                let (za, zb) = (xyz(&m, a)[2], xyz(&m, b)[2]);
                let on_plate = |z: f64| z.abs() < 1e-9 || (z - 0.42).abs() < 1e-9;
                if on_plate(za) && on_plate(zb) {
                    // the wall's edge is also an edge of two plate elements
                    assert_eq!(all[&(a, b)].0, 3, "joint edge {a}-{b}");
                    assert_eq!(all[&(a, b)].1, mid);
                    joined += 1;
                }
            }
            // 3 posts × 2 plates × n_width edges
            assert_eq!(joined, 3 * 2 * 2);
        }
    }

    #[test]
    fn free_edges_of_a_post_carrier_are_only_its_boundaries() {
        let m = carrier_with(
            &spec(),
            &WebStyle::Posts(post(PostJoint::RigidFootprint)),
            &props(),
        )
        .unwrap();
        let holes = plate().holes.unwrap();
        let on_boundary = |x: V3| {
            let r = x[0].hypot(x[1]);
            let plate_z = x[2].abs() < 1e-9 || (x[2] - 0.42).abs() < 1e-9;
            let hole = (0..3).any(|k| {
                let a = 2.0 * PI * k as f64 / 3.0;
                let d = (x[0] - holes.pitch_radius * a.cos())
                    .hypot(x[1] - holes.pitch_radius * a.sin());
                (d - holes.radius).abs() < 1e-9
            });
            let side = (0..3).any(|k| {
                let phi_b = 2.0 * PI * (k as f64 + 0.5) / 3.0;
                let dp = (x[1].atan2(x[0]) - phi_b).rem_euclid(2.0 * PI);
                let dp = dp.min(2.0 * PI - dp);
                (r - 0.48).abs() < 1e-9 && (dp - 12f64.to_radians()).abs() < 1e-9
            });
            (plate_z && ((r - 0.18).abs() < 1e-9 || (r - 0.70).abs() < 1e-9 || hole)) || side
        };
        for (&(a, b), &(n, mid)) in &edges(&m, None) {
            if n == 1 {
                for id in [a, b, mid] {
                    assert!(
                        on_boundary(xyz(&m, id)),
                        "free edge {a}-{b} inside the carrier at {:?}",
                        xyz(&m, id)
                    );
                }
            }
        }
    }

    #[test]
    fn post_carrier_sets_and_sections() {
        let m = carrier_with(
            &spec(),
            &WebStyle::Posts(post(PostJoint::RigidFootprint)),
            &props(),
        )
        .unwrap();
        // per hole sector: 2 arcs × 8 + 2 radial edges × 5 segments... × n_ring
        let n_rad = 2 + 1 + 1 + 1; // segments [ri, r1], [r1, rm], [rm, r2], [r2, ro]
        let per_plate = 3 * ((2 * 8 + 2 * n_rad) * 2 + 2 * n_rad);
        let feet = 3 * 2 * 2;
        assert_eq!(m.element_sets[PLATES_ELSET].len(), 2 * (per_plate - feet));
        assert_eq!(m.element_sets[POST_FEET_ELSET].len(), 2 * feet);
        assert_eq!(m.element_sets[POSTS_ELSET].len(), 3 * 2 * 4);
        let rigid = format!("STEEL{JOINT_MATERIAL_SUFFIX}");
        assert_eq!(
            m.materials[&rigid].young,
            RIGID_FOOTPRINT_FACTOR * props().material.young
        );
        for s in &m.sections {
            let want = match s.elset() {
                POSTS_ELSET => (0.20, "STEEL"),
                POST_FEET_ELSET => (0.0556, rigid.as_str()),
                _ => (0.0556, "STEEL"),
            };
            let Section::Shell {
                thickness,
                material,
                ..
            } = s
            else {
                panic!("{s:?}")
            };
            assert_eq!((*thickness, material.as_str()), want, "{}", s.elset());
        }
        // bore: 2 nodes per element edge around, 3 × (8 + n_width) elements
        for (set, z) in [("BORE_A", 0.0), ("BORE_B", 0.42)] {
            let ids = &m.node_sets[set];
            assert_eq!(ids.len(), 2 * 3 * (8 + 2), "{set}");
            for &id in ids {
                let x = xyz(&m, id);
                assert!((x[0].hypot(x[1]) - 0.18).abs() < 1e-9 && (x[2] - z).abs() < 1e-9);
            }
        }
        assert_eq!(m.node_sets["BORE"].len(), 2 * 2 * 3 * 10);
        // a hole's edge: 2 arcs × 8 + 2 radial edges × n_rad elements, both plates
        for k in 1..=3 {
            assert_eq!(
                m.node_sets[&format!("PIN{k}")].len(),
                2 * 2 * (2 * 8 + 2 * n_rad)
            );
        }
        // a line joint has no footprint set and one material
        let line =
            carrier_with(&spec(), &WebStyle::Posts(post(PostJoint::Line)), &props()).unwrap();
        assert!(!line.element_sets.contains_key(POST_FEET_ELSET));
        assert_eq!(line.materials.len(), 1);
        assert_eq!(line.element_sets[PLATES_ELSET].len(), 2 * per_plate);
    }

    #[test]
    fn radial_style_is_the_old_carrier() {
        let a = carrier(&spec(), &props()).unwrap();
        let b = carrier_with(&spec(), &WebStyle::Radial, &props()).unwrap();
        assert_eq!(a.nodes.len(), b.nodes.len());
        for (p, q) in a.nodes.iter().zip(&b.nodes) {
            assert_eq!(p.xyz.map(f64::to_bits), q.xyz.map(f64::to_bits));
        }
        assert_eq!(a.element_sets, b.element_sets);
        assert_eq!(a.node_sets, b.node_sets);
    }

    #[test]
    fn bad_posts_are_refused() {
        let bad = |f: &dyn Fn(&mut PostSpec)| {
            let mut p = post(PostJoint::Line);
            f(&mut p);
            carrier_with(&spec(), &WebStyle::Posts(p), &props())
        };
        let name = |r: Result<Mesh>| match r {
            Err(ShellError::InvalidParameter { name, .. }) => name,
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("accepted"),
        };
        assert_eq!(name(bad(&|p| p.depth = 0.0)), "posts.depth");
        assert_eq!(name(bad(&|p| p.depth = f64::NAN)), "posts.depth");
        assert_eq!(name(bad(&|p| p.n_width = 0)), "posts.n_width");
        assert_eq!(name(bad(&|p| p.half_angle = -0.1)), "posts.half_angle");
        assert_eq!(
            name(bad(&|p| p.half_angle = 31f64.to_radians())),
            "posts.half_angle"
        );
        assert_eq!(name(bad(&|p| p.mid_radius = 0.25)), "posts.mid_radius");
        assert_eq!(name(bad(&|p| p.mid_radius = 0.65)), "posts.mid_radius");
        // a wide post leaves too little room for the holes
        let mut s = spec();
        s.plate.outer_radius = 0.9;
        s.plate.holes = Some(HolePattern {
            radius: 0.23,
            ..plate().holes.unwrap()
        });
        assert!(carrier(&s, &props()).is_ok());
        let p = PostSpec {
            half_angle: 29f64.to_radians(),
            ..post(PostJoint::Line)
        };
        assert_eq!(
            name(carrier_with(&s, &WebStyle::Posts(p), &props())),
            "holes.radius"
        );
        s.plate.holes = None;
        assert_eq!(
            name(carrier_with(
                &s,
                &WebStyle::Posts(post(PostJoint::Line)),
                &props()
            )),
            "plate.holes"
        );
    }
}
