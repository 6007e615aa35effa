//! The runners, one module per crate, and the registry.
use crate::Runner;

mod carrier_torsion;
mod cms;
mod drivetrain;
mod fe_beam;
mod fe_io;
mod fe_shell;
mod gear_mesh;
mod newmark;
mod platform;
mod wind_loads;

/// `Runner { name, run }` for a runner function `f(&CaseContext) ->
/// Result<Quantities, ErrorKind>`, its errors tagged with the case.
macro_rules! runner {
    ($name:literal, $f:path) => {
        Runner {
            name: $name,
            run: |ctx| ctx.tag($f(ctx)),
        }
    };
}

/// Every runner, by crate.
pub(crate) const ALL: &[Runner] = &[
    runner!("fe-beam/shaft-modal", fe_beam::shaft_modal),
    runner!("fe-beam/convergence", fe_beam::convergence),
    runner!("fe-io/section-mass", fe_io::section_mass),
    runner!("fe-shell/scordelis-lo", fe_shell::scordelis_lo),
    runner!("fe-shell/pinched-cylinder", fe_shell::pinched_cylinder),
    runner!("fe-shell/pinched-hemisphere", fe_shell::pinched_hemisphere),
    runner!("fe-shell/twisted-beam", fe_shell::twisted_beam),
    runner!("fe-shell/leissa-cantilever", fe_shell::leissa_cantilever),
    runner!("fe-shell/ccx", fe_shell::ccx),
    runner!("fe-shell/carrier-torsion", carrier_torsion::run),
    runner!("gear-mesh/frequencies", gear_mesh::frequencies),
    runner!("gear-mesh/stiffness", gear_mesh::stiffness),
    runner!("gear-mesh/contact-ratios", gear_mesh::contact_ratios),
    runner!("gear-mesh/alpha-example", gear_mesh::alpha_example),
    runner!("gear-mesh/phasing", gear_mesh::phasing),
    runner!("newmark/forced-sdof", newmark::forced_sdof),
    runner!("newmark/spectral-radius", newmark::spectral_radius),
    runner!("wind-loads/table3-aero", wind_loads::table3_aero),
    runner!("wind-loads/power-curve", wind_loads::power_curve),
    runner!(
        "wind-loads/turbulence-example",
        wind_loads::turbulence_example
    ),
    runner!("platform/relative-wind", platform::relative_wind),
    runner!("cms/lattice-clamped", cms::lattice_clamped),
    runner!("cms/rbe3-link", cms::rbe3_link),
    runner!("drivetrain/fe-modal", drivetrain::fe_modal),
    runner!("drivetrain/shaft-modes", drivetrain::shaft_modes),
    runner!("drivetrain/paper-1p5mw", drivetrain::paper::run),
    runner!("drivetrain/paper-studies", drivetrain::studies::run),
    runner!("drivetrain/time-step", drivetrain::timestep::run),
    runner!("drivetrain/builtin", drivetrain::builtin::run),
    runner!("drivetrain/lifetime", drivetrain::lifetime::run_case),
    runner!("drivetrain/cms-clamped-rim", drivetrain::cms::rim),
    runner!("drivetrain/cms-carrier", drivetrain::cms::carrier),
    runner!("drivetrain/cms-beam-frame", drivetrain::cms::beam_frame),
];
