//! Runners `gear-mesh/...` (cases in `validation/cases/gear-mesh-*/case.toml`).
//!
//! Runners (all on the built-in [`gear_mesh::paper::paper_gearbox`] sample):
//! * `gear-mesh/frequencies`: mesh frequencies at the `[input]` speeds
//!   `rated_rpm` and `range_rpm = [lo, hi]`: keys `f_p_hz_rated`,
//!   `f_e12_hz_rated`, `f_e34_hz_rated`, `f_p_hz_lo`, `f_p_hz_hi`, … ;
//! * `gear-mesh/stiffness`: mean/min/max of `k(τ) = c′L(τ)` and `c′` of the four
//!   pairs for the ISO variants of docs/theory/gear-mesh.md §12: keys
//!   `k_mean_<pair>` (the sample's default = Variant B), and
//!   `<var>_k_mean_<pair>`, `<var>_k_min_<pair>`, `<var>_k_max_<pair>`,
//!   `<var>_c_prime_<pair>` for `var` ∈ {A, B, C}; `<pair>` ∈ {sun_planet,
//!   planet_ring, gear1_gear2, gear3_gear4};
//! * `gear-mesh/contact-ratios`: `eps_alpha_<pair>`, `eps_beta_<pair>`;
//! * `gear-mesh/alpha-example`: the α of docs/theory/gear-mesh.md §8 (gear 1–gear 2 on
//!   the +x axis, κ = +1, reference helix projection): `alpha_0 … alpha_11`,
//!   and `psi_sp_deg_<n>`, `psi_rp_deg_<n>` (planet n = 1..3, docs/theory/gear-mesh.md §10);
//! * `gear-mesh/phasing`: `gamma_sun_<n>`, `gamma_ring_<n>`, `gamma_rs`,
//!   approach lengths `approach_sun_planet_mm`, `approach_planet_ring_mm`.

use gear_mesh::alpha::{Flank, HelixProjection, MeshKind, MeshLayout, mesh_vector};
use gear_mesh::iso::{InternalVirtualTeeth, ToothOrder};
use gear_mesh::paper::{PAIR_NAMES, PaperGearbox, PaperLayout, paper_gearbox};
use gear_mesh::stiffness::MeshStiffness;

use crate::input::{as_number, number};
use crate::{CaseContext, ErrorKind, Quantities};

fn key(pair: &str) -> String {
    pair.replace('-', "_")
}

pub(crate) fn frequencies(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let input = ctx.case_table("input")?;
    let rated = number(&input, "input", "rated_rpm")?;
    let range = match input.get("range_rpm") {
        Some(toml::Value::Array(a)) if a.len() == 2 => match (as_number(&a[0]), as_number(&a[1])) {
            (Some(lo), Some(hi)) => [lo, hi],
            _ => return Err(ErrorKind::input("range_rpm must hold two numbers")),
        },
        _ => return Err(ErrorKind::input("[input] needs range_rpm = [lo, hi]")),
    };
    let g = paper_gearbox();
    let mut out = Quantities::new();
    for (tag, rpm) in [("rated", rated), ("lo", range[0]), ("hi", range[1])] {
        let f = g.mesh_frequencies_hz(rpm)?;
        out.insert(format!("f_p_hz_{tag}"), f[0]);
        out.insert(format!("f_e12_hz_{tag}"), f[1]);
        out.insert(format!("f_e34_hz_{tag}"), f[2]);
    }
    let s = g.train().speeds_at_rpm(rated)?;
    out.insert("sun_rpm_rated".into(), s.planetary.sun * 60.0);
    out.insert("hss_rpm_rated".into(), s.shaft_speeds[1].abs() * 60.0);
    out.insert(
        "planet_relative_hz_rated".into(),
        s.planetary.planet_relative,
    );
    out.insert("overall_ratio".into(), s.overall_ratio);
    Ok(out)
}

/// The ISO variants of docs/theory/gear-mesh.md §12 applied to the sample.
fn variant(name: &str) -> Option<PaperGearbox> {
    let mut g = paper_gearbox();
    match name {
        "A" => {
            g.iso.tooth_order = ToothOrder::PinionFirst;
            g.iso.internal_virtual_teeth = InternalVirtualTeeth::Infinite;
        }
        "B" => {}
        "C" => g.iso.c_b = Some(1.0),
        _ => return None,
    }
    Some(g)
}

pub(crate) fn stiffness(_: &CaseContext) -> Result<Quantities, ErrorKind> {
    let mut out = Quantities::new();
    for p in paper_gearbox().pairs()? {
        out.insert(format!("k_mean_{}", key(p.name)), p.stiffness.mean());
    }
    for v in ["A", "B", "C"] {
        let Some(g) = variant(v) else { continue };
        for p in g.pairs()? {
            let k = key(p.name);
            let (lo, hi) = p.stiffness.min_max();
            out.insert(format!("{v}_k_mean_{k}"), p.stiffness.mean());
            out.insert(format!("{v}_k_min_{k}"), lo);
            out.insert(format!("{v}_k_max_{k}"), hi);
            out.insert(format!("{v}_c_prime_{k}"), p.iso.c_prime);
            out.insert(format!("{v}_c_gamma_alpha_{k}"), p.iso.c_gamma_alpha);
        }
    }
    Ok(out)
}

pub(crate) fn contact_ratios(_: &CaseContext) -> Result<Quantities, ErrorKind> {
    let mut out = Quantities::new();
    for p in paper_gearbox().pairs()? {
        let g = p.geometry();
        out.insert(format!("eps_alpha_{}", key(p.name)), g.contact_ratio);
        out.insert(format!("eps_beta_{}", key(p.name)), g.overlap_ratio);
        out.insert(
            format!("base_helix_deg_{}", key(p.name)),
            g.base_helix_angle_rad.to_degrees(),
        );
        out.insert(format!("zn1_{}", key(p.name)), g.virtual_teeth[0]);
        out.insert(format!("zn2_{}", key(p.name)), g.virtual_teeth[1]);
    }
    Ok(out)
}

pub(crate) fn alpha_example(_: &CaseContext) -> Result<Quantities, ErrorKind> {
    let mut out = Quantities::new();
    let mut g = paper_gearbox();
    g.projection = HelixProjection::ReferenceHelix;
    let pairs = g.pairs()?;
    let g12 = pairs[2].geometry();
    // gear 1 (i) at the origin, gear 2 on +x, κ = +1, H₁ = left, β = 20° projection
    let l = MeshLayout {
        kind: MeshKind::External,
        centre_i_m: [0.0; 3],
        centre_j_m: [g12.centre_distance_m, 0.0, 0.0],
        axis: [0.0, 0.0, 1.0],
        pitch_radius_i_m: g12.operating_pitch_radius_m[0],
        base_radius_i_m: g12.base_radius_m[0],
        base_radius_j_m: g12.base_radius_m[1],
        flank: Flank::Positive,
        hand_i: g12.hands[0],
        projection_helix_angle_rad: g12.helix_angle_rad,
    };
    let v = mesh_vector(&l, 0)?;
    for (k, a) in v.alpha.iter().enumerate() {
        out.insert(format!("alpha_{k}"), *a);
    }
    out.insert("psi_deg".into(), v.psi_rad.to_degrees());
    let m = g.meshes(&PaperLayout::default())?;
    let n = g.planets as usize;
    for k in 0..n {
        out.insert(
            format!("psi_sp_deg_{}", k + 1),
            m.elements[k].vector().psi_rad.to_degrees(),
        );
        out.insert(
            format!("psi_rp_deg_{}", k + 1),
            m.elements[n + k].vector().psi_rad.to_degrees(),
        );
        out.insert(format!("nz_sp_{}", k + 1), m.elements[k].vector().normal[2]);
        out.insert(
            format!("nz_rp_{}", k + 1),
            m.elements[n + k].vector().normal[2],
        );
    }
    Ok(out)
}

pub(crate) fn phasing(_: &CaseContext) -> Result<Quantities, ErrorKind> {
    let g = paper_gearbox();
    let ph = g.phasing()?;
    let mut out = Quantities::new();
    for (k, (s, r)) in ph.gamma_sun.iter().zip(&ph.gamma_ring).enumerate() {
        out.insert(format!("gamma_sun_{}", k + 1), *s);
        out.insert(format!("gamma_ring_{}", k + 1), *r);
    }
    out.insert("gamma_rs".into(), ph.gamma_rs);
    out.insert(
        "assembly_quotient".into(),
        (g.sun.teeth + g.ring.teeth) as f64 / g.planets as f64,
    );
    let pairs = g.pairs()?;
    for (i, p) in pairs.iter().enumerate().take(2) {
        // driven gear index: sun–planet → sun (0), planet–ring → planet (0)
        let driven = match p.driver {
            gear_mesh::phasing::Driver::Gear1 => 1,
            gear_mesh::phasing::Driver::Gear2 => 0,
        };
        out.insert(
            format!("approach_{}_mm", key(PAIR_NAMES[i])),
            p.geometry().tip_to_pitch_m(driven) * 1e3,
        );
        out.insert(
            format!("pitch_progress_{}", key(PAIR_NAMES[i])),
            p.pitch_progress(),
        );
    }
    Ok(out)
}
