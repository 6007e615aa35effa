//! Runner `fe-shell/carrier-torsion`: the torsional stiffness of the
//! generated two-plate carrier (`fe_shell::generators::carrier_with`),
//! with posts and with radial webs, against the CalculiX solid model of the
//! same geometry (`solid_reference.toml` of the case, written by
//! validation/tools/gmsh_carrier_solid.py).
//!
//! Load case (as in the solid deck): the bore edge of plate A (`BORE_A`)
//! clamped in all six DOFs; the bore edge of plate B (`BORE_B`) tied by an
//! RBE2 spider with rotations (`cms::mpc`) to a reference node on the axis
//! at `z = separation`; a torque `T` about z on that node. `k = T / θz`
//! (N·m/rad) from one static solve (`fe_core::linalg::static_solve`).
//!
//! The meshes: `[model]` is the drive train's carrier mesh; `[posts]
//! refine` multiplies every element count of the checked posts model.
//! Returns `k_posts_nm_per_rad` (the posts of `[posts]`,
//! `PostJoint::RigidFootprint`, mesh × `refine`),
//! `k_posts_drivetrain_mesh_nm_per_rad` (the same on the drive train's
//! mesh), `k_posts_fine_nm_per_rad` (mesh × `refine + 1`),
//! `k_posts_line_joint_nm_per_rad` (`PostJoint::Line`, mesh × `refine`),
//! `k_radial_nm_per_rad` (the radial webs of the drive train's carrier,
//! its mesh), `k_solid_nm_per_rad` (the reference file's value), the
//! ratio `<name>_to_solid` of each shell value to the solid one, and
//! `n_dof_posts` (DOFs of the checked model after the spider).

use std::f64::consts::PI;

use cms::mpc::{ConstrainedComponent, Mpc, Rbe2};
use fe_shell::generators::{
    AnnulusSpec, CarrierSpec, HolePattern, PostJoint, PostSpec, ShellProps, WebStyle, carrier_with,
};

use drivetrain::fe_model::FeModel;

use crate::runners::drivetrain::cms::set;
use crate::{CaseContext, ErrorKind, Quantities};

/// `[model]` of the case: the carrier of the built-in 1.5 MW model.
#[derive(serde::Deserialize)]
struct Model {
    inner_radius: f64,
    outer_radius: f64,
    pins: usize,
    pitch_radius: f64,
    hole_radius: f64,
    separation: f64,
    plate_thickness: f64,
    web_thickness: f64,
    n_circ: usize,
    n_radial: usize,
    n_ring: usize,
    n_web: usize,
    torque: f64,
}

/// `[posts]` of the case.
#[derive(serde::Deserialize)]
struct Posts {
    mid_radius: f64,
    depth: f64,
    half_angle_deg: f64,
    n_width: usize,
    /// Element-count multiplier of the checked mesh (the drive train's
    /// carrier mesh is `1`).
    refine: usize,
}

fn spec(m: &Model, refine: usize) -> CarrierSpec {
    CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: m.inner_radius,
            outer_radius: m.outer_radius,
            z: 0.0,
            n_circ: m.n_circ * refine,
            n_radial: m.n_radial * refine,
            holes: Some(HolePattern {
                count: m.pins,
                pitch_radius: m.pitch_radius,
                radius: m.hole_radius,
                n_ring: m.n_ring * refine,
            }),
        },
        separation: m.separation,
        web_thickness: m.web_thickness,
        n_web: m.n_web * refine,
    }
}

fn post_style(p: &Posts, refine: usize, joint: PostJoint) -> WebStyle {
    WebStyle::Posts(PostSpec {
        mid_radius: p.mid_radius,
        depth: p.depth,
        half_angle: p.half_angle_deg * PI / 180.0,
        n_width: p.n_width * refine,
        joint,
    })
}

/// `(k = T / θz (N·m/rad), free DOFs)` of the carrier `webs` (see the
/// module docs for the load case).
fn stiffness(m: &Model, refine: usize, webs: &WebStyle) -> Result<(f64, usize), ErrorKind> {
    let props = ShellProps {
        thickness: m.plate_thickness,
        ..Default::default()
    };
    let mesh = carrier_with(&spec(m, refine), webs, &props)?;
    let clamped = set(&mesh, "BORE_A")?;
    let spider = set(&mesh, "BORE_B")?;
    let xyz: Vec<[f64; 3]> = mesh.nodes.iter().map(|n| n.xyz).collect();
    let mut model = FeModel::from_mesh(mesh)?;
    for &n in &clamped {
        model.dofs.fix_node(n)?;
    }
    model.dofs.renumber();
    let (k, mass) = model.assemble()?;
    let mpcs = [Mpc::Rbe2(Rbe2 {
        reference: [0.0, 0.0, m.separation],
        nodes: spider,
        rotations: true,
    })];
    let cc = ConstrainedComponent::new(&k, &mass, &model.dofs, &xyz, &mpcs)?;
    let rd = cc
        .reference_dofs(0)
        .ok_or_else(|| ErrorKind::result("the spider has no reference DOFs"))?;
    let mut f = vec![0.0; cc.n()];
    f[rd[5]] = m.torque;
    let u = fe_core::linalg::static_solve(&cc.k, &f)?;
    Ok((m.torque / u[rd[5]], cc.n()))
}

/// `k_nm_per_rad` of the case's `solid_reference.toml`.
fn solid_k(ctx: &CaseContext) -> Result<f64, ErrorKind> {
    let path = ctx.file("solid_reference.toml");
    let t = crate::input::read_toml(&path)?;
    t.get("k_nm_per_rad")
        .and_then(crate::input::as_number)
        .ok_or_else(|| ErrorKind::input(format!("{}: no k_nm_per_rad", path.display())))
}

pub(crate) fn run(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let m: Model = ctx.section("model")?;
    let p: Posts = ctx.section("posts")?;
    let solid = solid_k(ctx)?;
    let rigid = PostJoint::RigidFootprint;
    let r = p.refine;
    let mut out = Quantities::new();
    let (k_posts, n_dof) = stiffness(&m, r, &post_style(&p, r, rigid))?;
    let rows = [
        ("k_posts", k_posts),
        (
            "k_posts_drivetrain_mesh",
            stiffness(&m, 1, &post_style(&p, 1, rigid))?.0,
        ),
        (
            "k_posts_fine",
            stiffness(&m, r + 1, &post_style(&p, r + 1, rigid))?.0,
        ),
        (
            "k_posts_line_joint",
            stiffness(&m, r, &post_style(&p, r, PostJoint::Line))?.0,
        ),
        ("k_radial", stiffness(&m, 1, &WebStyle::Radial)?.0),
    ];
    for (name, k) in rows {
        out.insert(format!("{name}_nm_per_rad"), k);
        out.insert(format!("{name}_to_solid"), k / solid);
    }
    out.insert("k_solid_nm_per_rad".into(), solid);
    out.insert("n_dof_posts".into(), n_dof as f64);
    Ok(out)
}
