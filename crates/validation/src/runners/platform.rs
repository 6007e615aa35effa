//! Runners `platform/...`.
//!
//! * `platform/relative-wind`: relative-wind amplitudes (Eq. 18) of the
//!   paper's pitch and surge motions and the heave base acceleration, with
//!   the motions and hub height read from the `paper_tables` file named in
//!   the case's `[input]` (relative to the case directory).

use platform::{
    BaseExcitation, PlatformDof, PlatformError, PlatformMotion, RelativeWind, paper_motions,
};

use crate::input::{as_number, number, read_toml, table};
use crate::{CaseContext, ErrorKind, Quantities};

/// Largest |value| of `f` over one period `1/f_hz`, sampled at 10 000 points.
fn amplitude(
    f_hz: f64,
    f: impl Fn(f64) -> Result<f64, PlatformError>,
) -> Result<f64, PlatformError> {
    let n = 10_000;
    let mut m = 0.0_f64;
    for i in 0..n {
        m = m.max(f(i as f64 / (n as f64 * f_hz))?.abs());
    }
    Ok(m)
}

pub(crate) fn relative_wind(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let input = ctx.case_table("input")?;
    let rel = input
        .get("paper_tables")
        .and_then(|v| v.as_str())
        .ok_or_else(|| ErrorKind::input("[input] has no string key \"paper_tables\""))?;
    let tables = read_toml(&ctx.file(rel))?;
    let hub = number(
        table(&tables, "table3_turbine")?,
        "table3_turbine",
        "hub_height_m",
    )?;
    let motions = table(&tables, "platform_motions")?;
    let (pitch, surge, heave) = paper_motions(|m, k| motions.get(m)?.get(k).and_then(as_number))?;
    let mut out = Quantities::new();
    for (name, h) in [("pitch", pitch), ("surge", surge), ("heave", heave)] {
        let rw = RelativeWind::new(PlatformMotion::harmonic(h), hub)?;
        let a = amplitude(h.frequency_hz, |t| rw.disturbance(t))?;
        out.insert(format!("{name}_relative_wind_amplitude_m_s"), a);
    }
    // heave base acceleration of a unit point mass at the hub
    let b = BaseExcitation::from_mass_influence(
        (0..6)
            .map(|j| vec![if j == 1 { 1.0 } else { 0.0 }])
            .collect(),
        PlatformMotion::harmonic(heave),
    )?;
    let acc = amplitude(heave.frequency_hz, |t| {
        let s = b.motion().state(t)?;
        Ok(s.acceleration[PlatformDof::Heave.model_index()])
    })?;
    out.insert("heave_base_acceleration_m_s2".into(), acc);
    Ok(out)
}
