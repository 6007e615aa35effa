//! Validation runners `wind-loads/*` for `cargo xtask validate`.
//!
//! Each case directory holds a `case.toml` with an `[input]` table; the
//! runners compute the quantities named by the case's `[[check]]` entries.
//! Turbine data are read from the `paper_tables` file named in `[input]`
//! (relative to the case directory), never typed in here.
//!
//! Runners:
//! * `wind-loads/table3-aero`: Dolan–Lehn shear and shadow, Eq. 17 torque
//!   terms and the surrogate power peak of the Table 3 turbine;
//! * `wind-loads/power-curve`: the Heier surrogate power (MW) at the wind
//!   speeds listed in `[input] wind_speeds_m_s` (keys `p_<v>_mw`, `cp_<v>`);
//! * `wind-loads/turbulence-example`: harmonic amplitudes and band standard
//!   deviation of the turbulence given in `[input]`.

use std::collections::BTreeMap;
use std::path::Path;

use crate::turbine::Turbine;
use crate::turbulence::{Spectrum, Turbulence, TurbulenceParams};

/// Run `runner` on the case in `case_dir`; `None` if the runner is not one
/// of this crate's (`wind-loads/...`).
pub fn run(runner: &str, case_dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    let name = runner.strip_prefix("wind-loads/")?;
    Some(match name {
        "table3-aero" => read_input(case_dir).and_then(|i| table3_aero(case_dir, &i)),
        "power-curve" => read_input(case_dir).and_then(|i| power_curve(case_dir, &i)),
        "turbulence-example" => read_input(case_dir).and_then(|i| turbulence_example(&i)),
        other => Err(format!("unknown runner wind-loads/{other}")),
    })
}

fn read_toml(path: &Path) -> Result<toml::Table, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    toml::from_str::<toml::Table>(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn read_input(case_dir: &Path) -> Result<toml::Table, String> {
    let case = read_toml(&case_dir.join("case.toml"))?;
    match case.get("input") {
        Some(toml::Value::Table(t)) => Ok(t.clone()),
        _ => Err(format!(
            "{}/case.toml has no [input] table",
            case_dir.display()
        )),
    }
}

fn num(t: &toml::Table, key: &str) -> Result<f64, String> {
    match t.get(key) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        _ => Err(format!("[input] has no numeric key {key:?}")),
    }
}

/// The turbine of the `[table3_turbine]` table of the file named by
/// `[input] paper_tables` (relative to `case_dir`).
pub fn turbine_from_case(case_dir: &Path, input: &toml::Table) -> Result<Turbine, String> {
    let rel = match input.get("paper_tables") {
        Some(toml::Value::String(s)) => s.clone(),
        _ => return Err("[input] has no string key \"paper_tables\"".into()),
    };
    let tables = read_toml(&case_dir.join(rel))?;
    match tables.get("table3_turbine") {
        Some(toml::Value::Table(t)) => Turbine::from_table3(t).map_err(|e| e.to_string()),
        _ => Err("paper tables have no [table3_turbine]".into()),
    }
}

fn table3_aero(case_dir: &Path, input: &toml::Table) -> Result<BTreeMap<String, f64>, String> {
    let turbine = turbine_from_case(case_dir, input)?;
    let v = num(input, "wind_speed_m_s")?;
    let rotor = &turbine.rotor;
    let n = 36_000; // 0.01° azimuth grid
    let (mut ws_min, mut ws_max, mut ws_sum, mut ws_quad_diff) = (f64::MAX, f64::MIN, 0.0, 0.0_f64);
    let (mut ts_min, mut ts_min_at, mut ts_quad_diff) = (f64::MAX, 0.0, 0.0_f64);
    for i in 0..n {
        let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        let ws = rotor.wind_shear_veq(v, th);
        ws_min = ws_min.min(ws);
        ws_max = ws_max.max(ws);
        ws_sum += ws;
        let ts = rotor.tower_shadow_veq(v, th);
        // blade 1's own lower passage (the other blades' passages repeat it)
        let deg = th.to_degrees();
        if (90.0..=270.0).contains(&deg) && ts < ts_min {
            ts_min = ts;
            ts_min_at = deg;
        }
        if i % 100 == 0 {
            // quadrature checks on a 1° grid; Simpson with 4000 panels
            ws_quad_diff =
                ws_quad_diff.max((ws - rotor.wind_shear_veq_quadrature(v, th, 4000)).abs());
            ts_quad_diff =
                ts_quad_diff.max((ts - rotor.tower_shadow_veq_quadrature(v, th, 4000)).abs());
        }
    }
    let t0 = turbine.steady_torque(v).map_err(|e| e.to_string())?;
    let gain = 2.0 * t0 / v;
    let (v_peak, p_peak) = turbine.peak_power();
    let mut out = BTreeMap::new();
    out.insert("shear_dc_m_s".into(), ws_sum / n as f64);
    out.insert("shear_3p_amplitude_m_s".into(), 0.5 * (ws_max - ws_min));
    out.insert("shear_closed_vs_quadrature_max_m_s".into(), ws_quad_diff);
    out.insert("shadow_min_m_s".into(), ts_min);
    out.insert("shadow_min_azimuth_deg".into(), ts_min_at);
    out.insert("shadow_closed_vs_quadrature_max_m_s".into(), ts_quad_diff);
    out.insert("shadow_factor_m".into(), rotor.shadow_factor());
    out.insert("tip_speed_m_s".into(), turbine.omega() * rotor.radius_m);
    out.insert("tip_speed_ratio".into(), turbine.tip_speed_ratio(v));
    out.insert("t0_n_m".into(), t0);
    out.insert("dt_dveq_n_m_per_m_s".into(), gain);
    out.insert("shadow_torque_dip_n_m".into(), gain * ts_min);
    out.insert(
        "shadow_torque_dip_percent".into(),
        100.0 * gain * ts_min / t0,
    );
    out.insert("peak_power_w".into(), p_peak);
    out.insert("peak_power_wind_m_s".into(), v_peak);
    out.insert(
        "blade_passing_frequency_hz".into(),
        f64::from(rotor.blades) * turbine.rotor_frequency_hz(),
    );
    Ok(out)
}

fn power_curve(case_dir: &Path, input: &toml::Table) -> Result<BTreeMap<String, f64>, String> {
    let turbine = turbine_from_case(case_dir, input)?;
    let speeds = match input.get("wind_speeds_m_s") {
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|x| match x {
                toml::Value::Float(f) => Ok(*f),
                toml::Value::Integer(i) => Ok(*i as f64),
                _ => Err("wind_speeds_m_s must hold numbers".to_string()),
            })
            .collect::<Result<Vec<f64>, String>>()?,
        _ => return Err("[input] has no array \"wind_speeds_m_s\"".into()),
    };
    let mut out = BTreeMap::new();
    for v in speeds {
        let p = turbine.power(v).map_err(|e| e.to_string())?;
        out.insert(format!("p_{v}_mw"), p / 1e6);
        out.insert(format!("cp_{v}"), turbine.cp(v));
    }
    Ok(out)
}

fn turbulence_example(input: &toml::Table) -> Result<BTreeMap<String, f64>, String> {
    let spectrum = match input.get("spectrum").and_then(|s| s.as_str()) {
        Some(s) if s.eq_ignore_ascii_case("dryden") => Spectrum::Dryden,
        Some(s) if s.eq_ignore_ascii_case("von_karman") => Spectrum::VonKarman,
        Some(s) if s.eq_ignore_ascii_case("kaimal") => Spectrum::Kaimal,
        other => return Err(format!("unknown spectrum {other:?}")),
    };
    let n = num(input, "n_harmonics")?;
    let p = TurbulenceParams {
        mean_speed_m_s: num(input, "mean_speed_m_s")?,
        spectrum,
        intensity: num(input, "intensity")?,
        length_scale_m: num(input, "length_scale_m")?,
        f_min_hz: num(input, "f_min_hz")?,
        f_max_hz: num(input, "f_max_hz")?,
        n_harmonics: if n >= 0.0 { n as usize } else { 0 },
        seed: 0,
        amplitude_rule: crate::turbulence::AmplitudeRule::Sampled,
    };
    let t = Turbulence::new(p).map_err(|e| e.to_string())?;
    let a = t.amplitudes();
    let mut out = BTreeMap::new();
    for k in [1usize, 10, 100] {
        if let Some(x) = a.get(k - 1) {
            out.insert(format!("a_{k}"), *x);
        }
    }
    out.insert("std_m_s".into(), t.variance().sqrt());
    Ok(out)
}
