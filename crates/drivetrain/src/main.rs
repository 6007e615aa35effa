//! The `drivetrain` command-line tool.
//!
//! Exit codes: 0 success, 1 a model or input error (message on stderr),
//! 2 a usage error (from the argument parser).
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use drivetrain::FeModel;

#[derive(Parser)]
#[command(
    name = "drivetrain",
    version,
    about = "Flexible dynamics of wind-turbine drive trains (flexdrive)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Natural frequencies of an Abaqus/CalculiX-style `.inp` model (beams and shells).
    FeModal {
        /// The input file.
        file: PathBuf,
        /// Number of modes (default: the file's *FREQUENCY value, else 10).
        #[arg(long)]
        modes: Option<usize>,
        /// Print exactly one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Write the mode shapes as VTK (.vtu) files into this folder.
        #[arg(long)]
        vtk: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::FeModal {
            file,
            modes,
            json,
            vtk,
        } => fe_modal(file, modes, json, vtk),
    }
}

fn fe_modal(file: PathBuf, modes: Option<usize>, json: bool, vtk: Option<PathBuf>) -> Result<()> {
    let model = FeModel::from_inp(&file)?;
    let n = modes.or(model.mesh.requested_modes()).unwrap_or(10);
    if n == 0 {
        bail!("--modes must be at least 1");
    }
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    if !model.orphan_nodes.is_empty() {
        eprintln!(
            "warning: {} node(s) belong to no element and are held fixed (first: {})",
            model.orphan_nodes.len(),
            model.orphan_nodes[0]
        );
    }
    let t0 = std::time::Instant::now();
    let res = model.modal(n)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let freqs = res.frequencies_hz();
    if let Some(dir) = &vtk {
        write_modes_vtk(&model, &res, &freqs, dir)?;
    }
    if json {
        let out = serde_json::json!({
            "dofs": model.dofs.n_free(),
            "frequencies_hz": freqs,
        });
        println!("{out}");
    } else {
        println!(
            "{}: {} nodes, {} elements, {} free DOFs; {} modes in {:.3} s ({})",
            file.display(),
            model.mesh.nodes.len(),
            model.elements.len(),
            model.dofs.n_free(),
            freqs.len(),
            elapsed,
            if res.stats.dense {
                "dense"
            } else {
                "shift-invert Lanczos"
            }
        );
        println!(
            "{:>5} {:>16} {:>12}",
            "mode", "frequency (Hz)", "backward err"
        );
        for (i, (f, r)) in freqs.iter().zip(&res.residuals).enumerate() {
            println!("{:>5} {:>16.6} {:>12.2e}", i + 1, f, r);
        }
        if let Some(s) = &res.sturm {
            println!(
                "Sturm check: {} eigenvalues below {:.6} Hz, as found",
                s.count,
                s.bound.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
            );
        }
    }
    Ok(())
}

fn write_modes_vtk(
    model: &FeModel,
    res: &fe_core::modal::ModalResult,
    freqs: &[f64],
    dir: &PathBuf,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut fields = Vec::new();
    for (i, phi) in res.modes.iter().enumerate() {
        let g = model.dofs.expand(phi)?;
        fields.push(fe_io::NodalField::from_dofs(
            format!("mode{:02}_{:.3}Hz", i + 1, freqs[i]),
            g,
        ));
    }
    let path = dir.join("modes.vtu");
    fe_io::write_vtu(&model.mesh, &fields, &path)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
