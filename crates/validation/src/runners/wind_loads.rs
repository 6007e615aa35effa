//! Runners `wind-loads/...`.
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

use wind_loads::Turbine;
use wind_loads::turbulence::{AmplitudeRule, Spectrum, Turbulence, TurbulenceParams};

use crate::input::{as_number, number, read_toml, table};
use crate::{CaseContext, ErrorKind, Quantities};

/// The turbine of the `[table3_turbine]` table of the file named by
/// `[input] paper_tables` (relative to the case folder).
fn turbine_from_case(ctx: &CaseContext, input: &toml::Table) -> Result<Turbine, ErrorKind> {
    let rel = match input.get("paper_tables") {
        Some(toml::Value::String(s)) => s.clone(),
        _ => {
            return Err(ErrorKind::input(
                "[input] has no string key \"paper_tables\"",
            ));
        }
    };
    let tables = read_toml(&ctx.file(rel))?;
    let t3 = table(&tables, "table3_turbine")?;
    Ok(Turbine::from_table3(|k| t3.get(k).and_then(as_number))?)
}

pub(crate) fn table3_aero(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let input = ctx.case_table("input")?;
    let turbine = turbine_from_case(ctx, &input)?;
    let v = number(&input, "input", "wind_speed_m_s")?;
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
    let t0 = turbine.steady_torque(v)?;
    let gain = 2.0 * t0 / v;
    let (v_peak, p_peak) = turbine.peak_power();
    let mut out = Quantities::new();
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

pub(crate) fn power_curve(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let input = ctx.case_table("input")?;
    let turbine = turbine_from_case(ctx, &input)?;
    let speeds = match input.get("wind_speeds_m_s") {
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|x| {
                as_number(x).ok_or_else(|| ErrorKind::input("wind_speeds_m_s must hold numbers"))
            })
            .collect::<Result<Vec<f64>, ErrorKind>>()?,
        _ => return Err(ErrorKind::input("[input] has no array \"wind_speeds_m_s\"")),
    };
    let mut out = Quantities::new();
    for v in speeds {
        let p = turbine.power(v)?;
        out.insert(format!("p_{v}_mw"), p / 1e6);
        out.insert(format!("cp_{v}"), turbine.cp(v));
    }
    Ok(out)
}

pub(crate) fn turbulence_example(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let input = ctx.case_table("input")?;
    let num = |key: &str| number(&input, "input", key);
    let spectrum = match input.get("spectrum").and_then(|s| s.as_str()) {
        Some(s) if s.eq_ignore_ascii_case("dryden") => Spectrum::Dryden,
        Some(s) if s.eq_ignore_ascii_case("von_karman") => Spectrum::VonKarman,
        Some(s) if s.eq_ignore_ascii_case("kaimal") => Spectrum::Kaimal,
        other => return Err(ErrorKind::input(format!("unknown spectrum {other:?}"))),
    };
    let n = num("n_harmonics")?;
    let p = TurbulenceParams {
        mean_speed_m_s: num("mean_speed_m_s")?,
        spectrum,
        intensity: num("intensity")?,
        length_scale_m: num("length_scale_m")?,
        f_min_hz: num("f_min_hz")?,
        f_max_hz: num("f_max_hz")?,
        n_harmonics: if n >= 0.0 { n as usize } else { 0 },
        seed: 0,
        amplitude_rule: AmplitudeRule::Sampled,
    };
    let t = Turbulence::new(p)?;
    let a = t.amplitudes();
    let mut out = Quantities::new();
    for k in [1usize, 10, 100] {
        if let Some(x) = a.get(k - 1) {
            out.insert(format!("a_{k}"), *x);
        }
    }
    out.insert("std_m_s".into(), t.variance().sqrt());
    Ok(out)
}
