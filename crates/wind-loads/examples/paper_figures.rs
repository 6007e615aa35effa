//! Writes the paper's Fig. 11 and Fig. 14 (Li et al. 2019) as CSV and SVG:
//!
//! * `fig11a_wind_turbulence`: hub wind under turbulence (Dryden, 0.1–10 Hz,
//!   100 lines, σ_u = 0.12 V₀, L = 340.2 m, V₀ = 15 m/s, seed 2019 — the
//!   paper gives neither σ_u, L nor the phases);
//! * `fig11b_torque_wt`: torque under turbulence, `P(v)/ω` (Heier surrogate);
//! * `fig11c_torque_ws_ts`: torque under uniform wind, WS, TS, WS+TS (Eq. 17);
//! * `fig11d_torque_all`: torque under WT + WS + TS;
//! * `fig14_torque_platform`: torque under platform pitch (2°, 0.1 Hz) and
//!   surge (2 m, 0.1 Hz) through the relative wind of Eq. 18, written here
//!   as harmonic disturbances (in the full model `drivetrain` feeds
//!   `platform::RelativeWind` into the same `with_disturbance` hook).
//!
//! `cargo run --release -p wind-loads --example paper_figures -- [out_dir] [svg|png]`
//! (defaults `out/figures`, `svg`).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use fe_core::output::write_csv;
use fe_core::plot::LinePlot;
use wind_loads::{AeroTorque, HarmonicWind, Turbine, Turbulence, TurbulenceParams};

type AnyResult<T> = Result<T, Box<dyn std::error::Error>>;

fn times(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|i| i as f64 * dt).collect()
}

/// Write `<dir>/<stem>.csv` (time + columns) and `<dir>/<stem>.svg`.
fn emit(
    dir: &Path,
    ext: &str,
    stem: &str,
    title: &str,
    y_label: &str,
    t: &[f64],
    cols: &[(&str, Vec<f64>)],
) -> AnyResult<()> {
    let mut header = vec!["time_s"];
    header.extend(cols.iter().map(|c| c.0));
    let rows: Vec<Vec<f64>> = (0..t.len())
        .map(|i| {
            std::iter::once(t[i])
                .chain(cols.iter().map(|c| c.1[i]))
                .collect()
        })
        .collect();
    write_csv(&dir.join(format!("{stem}.csv")), &header, &rows)?;
    let mut plot = LinePlot::new(title, "t (s)", y_label);
    for (name, y) in cols {
        plot = plot.series(name, t.iter().copied().zip(y.iter().copied()).collect());
    }
    plot.write(&dir.join(format!("{stem}.{ext}")))?;
    println!("wrote {}/{stem}.csv and .{ext}", dir.display());
    Ok(())
}

fn main() -> AnyResult<()> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/figures".into())
        .into();
    let ext = std::env::args().nth(2).unwrap_or_else(|| "svg".into());
    if ext != "svg" && ext != "png" {
        return Err(format!("plot format must be svg or png, not {ext:?}").into());
    }
    let ext = ext.as_str();
    std::fs::create_dir_all(&dir)?;
    let turbine = Turbine::paper_1p5mw();
    let v0 = turbine.rated_wind_m_s;
    let turb = || Turbulence::new(TurbulenceParams::default());

    // Fig. 11a, b, d: 100 s at 20 ms
    let t = times(100.0, 0.02);
    let wind = turb()?;
    let v: Vec<f64> = t.iter().map(|&x| wind.value(x)).collect();
    emit(
        &dir,
        ext,
        "fig11a_wind_turbulence",
        "Fig. 11a: wind speed under WT",
        "v (m/s)",
        &t,
        &[("wind_speed_m_s", v)],
    )?;
    let wt = AeroTorque::new(turbine.clone())?.with_wind(turb()?);
    emit(
        &dir,
        ext,
        "fig11b_torque_wt",
        "Fig. 11b: torque under WT",
        "T (N m)",
        &t,
        &[("torque_wt_n_m", wt.sample(&t)?)],
    )?;
    let all = AeroTorque::new(turbine.clone())?
        .with_wind(turb()?)
        .with_shear(true)
        .with_shadow(true);
    emit(
        &dir,
        ext,
        "fig11d_torque_all",
        "Fig. 11d: torque under WT, TS and WS",
        "T (N m)",
        &t,
        &[("torque_wt_ws_ts_n_m", all.sample(&t)?)],
    )?;

    // Fig. 11c: 5 s at 5 ms (about 4 revolutions, 13 blade passages)
    let tc = times(5.0, 0.005);
    let base = || AeroTorque::new(turbine.clone());
    let uniform = base()?.with_constant_wind(v0)?;
    let ws = base()?.with_shear(true);
    let ts = base()?.with_shadow(true);
    let wsts = base()?.with_shear(true).with_shadow(true);
    emit(
        &dir,
        ext,
        "fig11c_torque_ws_ts",
        "Fig. 11c: torque under uniform wind, WS, TS, WS+TS",
        "T (N m)",
        &tc,
        &[
            ("uniform_n_m", uniform.sample(&tc)?),
            ("ws_n_m", ws.sample(&tc)?),
            ("ts_n_m", ts.sample(&tc)?),
            ("ws_ts_n_m", wsts.sample(&tc)?),
        ],
    )?;

    // Fig. 14: Eq. 18 relative wind, x = A cos 2πft -> Δv = −ẋ_hub = A' sin 2πft
    let f = 0.1;
    let h = turbine.rotor.hub_height_m;
    let pitch = HarmonicWind {
        amplitude_m_s: 2f64.to_radians() * 2.0 * PI * f * h,
        frequency_hz: f,
        phase_rad: 0.0,
    };
    let surge = HarmonicWind {
        amplitude_m_s: 2.0 * 2.0 * PI * f,
        frequency_hz: f,
        phase_rad: 0.0,
    };
    let t14 = times(50.0, 0.02);
    let tp = base()?.with_disturbance(pitch);
    let tsu = base()?.with_disturbance(surge);
    emit(
        &dir,
        ext,
        "fig14_torque_platform",
        "Fig. 14: torque under platform pitch and surge",
        "T (N m)",
        &t14,
        &[
            ("pitch_n_m", tp.sample(&t14)?),
            ("surge_n_m", tsu.sample(&t14)?),
        ],
    )?;
    Ok(())
}
