//! `inp-check FILE.inp [--vtu OUT.vtu] [--write OUT.inp]`: read and check an
//! Abaqus/CalculiX input file, print its warnings (stderr) and a summary
//! (stdout). On a bad file it prints the one-line `file:line: message` error
//! and exits with status 1 (2 for usage errors).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut input = None;
    let mut vtu = None;
    let mut inp = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--vtu" => vtu = it.next().cloned(),
            "--write" => inp = it.next().cloned(),
            "-h" | "--help" => {
                println!("usage: inp-check FILE.inp [--vtu OUT.vtu] [--write OUT.inp]");
                return ExitCode::SUCCESS;
            }
            _ if input.is_none() => input = Some(a.clone()),
            _ => {
                eprintln!("inp-check: unexpected argument {a:?}");
                return ExitCode::from(2);
            }
        }
    }
    let Some(input) = input else {
        eprintln!("usage: inp-check FILE.inp [--vtu OUT.vtu] [--write OUT.inp]");
        return ExitCode::from(2);
    };
    let r = match fe_io::read_inp(&input) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    for w in &r.warnings {
        eprintln!("{w}");
    }
    let m = &r.mesh;
    println!(
        "{input}: {} nodes, {} elements in {} blocks, {} node sets, {} element sets, {} materials, {} sections, {} constrained nodes, {} steps",
        m.nodes.len(),
        m.n_elements(),
        m.blocks.len(),
        m.node_sets.len(),
        m.element_sets.len(),
        m.materials.len(),
        m.sections.len(),
        m.boundary.len(),
        m.steps.len()
    );
    if let Some(path) = vtu {
        if let Err(e) = fe_io::write_vtu(m, &[], &path) {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    if let Some(path) = inp {
        if let Err(e) = fe_io::write_inp(m, &path) {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
