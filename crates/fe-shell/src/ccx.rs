//! Minimal CalculiX (`ccx` 2.20) frequency deck for the cross-check cases,
//! and a parser for the eigenvalue table of `ccx`'s `.dat` output.
//!
//! The full `.inp` writer of flexdrive is `fe_io::write_inp`; this one only
//! writes what the S8 cross-checks need: `*NODE`, `*ELEMENT, TYPE=S8`,
//! `*NSET`, `*MATERIAL`/`*ELASTIC`/`*DENSITY`, `*SHELL SECTION`,
//! `*BOUNDARY`, `*STEP`/`*FREQUENCY`/`*END STEP`.

use std::fmt::Write;

use fe_core::mesh::{Mesh, Section};

/// The deck text: all blocks, all node sets, materials and shell sections of
/// `mesh`; `fixed` node sets held in DOFs 1–6; `modes` eigenmodes.
pub fn write_inp(mesh: &Mesh, fixed: &[&str], modes: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "** written by fe-shell (flexdrive) ccx::write_inp");
    let _ = writeln!(s, "*NODE, NSET=NALL");
    for n in &mesh.nodes {
        let _ = writeln!(
            s,
            "{}, {:.12e}, {:.12e}, {:.12e}",
            n.id, n.xyz[0], n.xyz[1], n.xyz[2]
        );
    }
    for b in &mesh.blocks {
        let es = b.elset.clone().unwrap_or_else(|| "EALL".into());
        let _ = writeln!(s, "*ELEMENT, TYPE={}, ELSET={es}", b.kind.name());
        for (id, c) in b.ids.iter().zip(&b.connectivity) {
            let list: Vec<String> = c.iter().map(|x| x.to_string()).collect();
            let _ = writeln!(s, "{id}, {}", list.join(", "));
        }
    }
    for (name, ids) in &mesh.node_sets {
        if ids.is_empty() {
            continue;
        }
        let _ = writeln!(s, "*NSET, NSET={name}");
        for c in ids.chunks(12) {
            let list: Vec<String> = c.iter().map(|x| x.to_string()).collect();
            let _ = writeln!(s, "{},", list.join(", "));
        }
    }
    for m in mesh.materials.values() {
        let _ = writeln!(s, "*MATERIAL, NAME={}", m.name);
        let _ = writeln!(s, "*ELASTIC\n{:.10e}, {}", m.young, m.poisson);
        let _ = writeln!(s, "*DENSITY\n{:.10e}", m.density);
    }
    for sec in &mesh.sections {
        if let Section::Shell {
            elset,
            material,
            thickness,
            ..
        } = sec
        {
            let _ = writeln!(s, "*SHELL SECTION, ELSET={elset}, MATERIAL={material}");
            let _ = writeln!(s, "{thickness:.10e}");
        }
    }
    if !fixed.is_empty() {
        let _ = writeln!(s, "*BOUNDARY");
        for f in fixed {
            let _ = writeln!(s, "{f}, 1, 6");
        }
    }
    let _ = writeln!(s, "*STEP\n*FREQUENCY\n{modes}\n*END STEP");
    s
}

/// Frequencies (Hz) from the `E I G E N V A L U E   O U T P U T` table of a
/// CalculiX `.dat` file (columns: mode, eigenvalue, ω (rad/s), f (cycles/time), …).
pub fn parse_dat_frequencies(dat: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in dat.lines() {
        if line.contains("E I G E N V A L U E   O U T P U T") {
            inside = true;
            continue;
        }
        if !inside {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() >= 4 && f[0].parse::<usize>().is_ok() {
            if let Ok(v) = f[3].parse::<f64>() {
                out.push(v);
            }
        } else if (!out.is_empty() && f.is_empty()) || line.contains("P A R T I C I P A T I O N") {
            break;
        }
    }
    out
}
