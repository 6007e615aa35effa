//! Runner `drivetrain/paper-studies`: the paper's speed sweep
//! (Fig. 8/9) and excitation study (Table 5, Figs. 12–17) on the built-in
//! model.
//!
//! Quantities (see the case notes for the checks):
//! * `sweep_peakK_rpm`, `sweep_peakK_offset_rpm` (K = 1…4): the K-th largest
//!   local maximum of gear 4 θz amplitude per unit mean torque against speed, and its distance to
//!   the nearest speed where f_e12 or 2 f_e12 meets one of the first 30
//!   natural frequencies (from the modal results);
//! * `rank_<source>`: position in the gear 4 θz ranking (1 = largest);
//!   `amp_<source>_rad` and `log10_ratio_<source>` against Table 5;
//!   `max_tvms_ws_heave_over_wt`; `wind_platform_log10_spread` (largest
//!   minus smallest `log10_ratio_*` of TS, WS, pitch and surge);
//! * spectral lines: `ws_line_hz`, `ws_other_over_main`, `ts_lineK_hz`,
//!   `heave_line_hz`, `heave_other_over_main`, `pitch_line_hz`,
//!   `pitch_2f_over_f`, `surge_line_hz`, `surge_2f_over_f`, `all_line_hz`;
//!   `pitch_torque_2f_over_f`, `surge_torque_2f_over_f` (the same ratio of
//!   the aerodynamic torque input) and `*_2f_over_f_vs_torque` (response
//!   ratio over input ratio);
//! * sweep null model: `sweep_peaks_found`, `sweep_crossings`,
//!   `sweep_null_fraction` (fraction of the speed range within the case's
//!   `peak_tolerance_rpm` of a crossing, see [`null_fraction`]) and
//!   `sweep_null_p_all` (its power by the number of peaks: the chance that
//!   randomly placed peaks would all pass), `sweep_mean_offset_rpm` and
//!   `sweep_null_p_mean_offset` (the chance that as many random sweep speeds
//!   lie on average as close to a crossing, see [`null_p_mean_at_most`]).
use std::collections::BTreeMap;
use std::path::Path;

use fe_core::signal::{amplitude_near, largest_lines};

use drivetrain::config::{LoadedConfig, TorqueModelConfig};
use drivetrain::model::{Drivetrain, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions};
use drivetrain::studies::{OrderLine, RpmRange, collect, crossings, peaks, run_source, sweep};

use crate::input::read_toml;
use crate::{CaseContext, ErrorKind, Quantities};

#[derive(serde::Deserialize)]
struct Input {
    sweep_rpm: String,
    sweep_duration_s: f64,
    sweep_skip_s: f64,
    excitation_duration_s: f64,
    excitation_skip_s: f64,
    table5: String,
    peak_tolerance_rpm: f64,
    /// Mean winds of Table 5's sensitivity study (m/s).
    sensitivity_winds_m_s: Vec<f64>,
    /// Simulated time of each sensitivity run (s).
    sensitivity_duration_s: f64,
    /// Torque model of the paper's reproduction (the checked Table 5 runs).
    paper_torque_model: drivetrain::config::TorqueModelConfig,
    /// Mean wind of the paper's reproduction (m/s).
    paper_mean_wind_m_s: f64,
}

/// Null model of the sweep-peak check: the fraction of the speed range
/// `[lo, hi]` (rpm) that lies within `tol` (rpm) of one of the crossing
/// speeds `rpm`, i.e. the probability that a peak placed at a uniformly
/// random speed would pass; the union of the intervals `[c − tol, c + tol]`
/// clipped to the range, over `hi − lo` (see the case notes of
/// `drivetrain-paper-studies`). Cost O(n log n) for n crossings.
pub(crate) fn null_fraction(rpm: &[f64], tol: f64, lo: f64, hi: f64) -> f64 {
    let mut iv: Vec<(f64, f64)> = rpm
        .iter()
        .map(|c| ((c - tol).max(lo), (c + tol).min(hi)))
        .filter(|(a, b)| b > a)
        .collect();
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut covered = 0.0;
    let mut end = f64::NEG_INFINITY;
    for (a, b) in iv {
        let a = a.max(end);
        if b > a {
            covered += b - a;
            end = b;
        }
    }
    covered / (hi - lo)
}

/// Distance (rpm) from `rpm` to the nearest of the crossing speeds `cr`
/// (infinite when there is none).
fn nearest_distance(cr: &[f64], rpm: f64) -> f64 {
    cr.iter()
        .map(|c| (c - rpm).abs())
        .fold(f64::INFINITY, f64::min)
}

/// Null model of the sweep peaks, by enumeration: the probability that `k`
/// distinct sweep speeds drawn at random from those whose distances to the
/// nearest crossing are `d` have a mean distance of at most `observed`, i.e.
/// the fraction of the `C(n, k)` subsets of `d` with `Σ ≤ k · observed`
/// (see the case notes of `drivetrain-paper-studies`). 1 when `k` is 0 or
/// exceeds `n`; NaN in `d` or `observed` gives NaN. Cost O(C(n, k) · k):
/// 5·10⁵ subsets for the case's 59 speeds and 4 peaks.
pub(crate) fn null_p_mean_at_most(d: &[f64], k: usize, observed: f64) -> f64 {
    if observed.is_nan() || d.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    if k == 0 || k > d.len() {
        return 1.0;
    }
    let limit = k as f64 * observed * (1.0 + 1e-12);
    let mut sorted = d.to_vec();
    sorted.sort_by(f64::total_cmp);
    fn count(d: &[f64], k: usize, start: usize, sum: f64, limit: f64) -> (u64, u64) {
        if k == 0 {
            return (u64::from(sum <= limit), 1);
        }
        let (mut hit, mut all) = (0, 0);
        for i in start..=d.len() - k {
            let (h, a) = count(d, k - 1, i + 1, sum + d[i], limit);
            hit += h;
            all += a;
        }
        (hit, all)
    }
    let (hit, all) = count(&sorted, k, 0, 0.0, limit);
    hit as f64 / all as f64
}

/// The largest line of `s` (separated by `sep` Hz from others) and the
/// amplitude near twice its frequency (within `tol` Hz) over it.
fn second_harmonic_ratio(
    s: &fe_core::signal::Spectrum,
    sep: f64,
    tol: f64,
) -> Result<(f64, f64), ErrorKind> {
    let l = largest_lines(s, 1, sep);
    let main = l
        .first()
        .ok_or_else(|| ErrorKind::result("no spectral line"))?;
    let h = amplitude_near(s, 2.0 * main.frequency_hz, tol).map_or(0.0, |x| x.amplitude);
    Ok((main.frequency_hz, h / main.amplitude))
}

/// 2f/f of the aerodynamic torque input of `set` sampled at the output times
/// of `r` after `skip_s`: what a quasi-static drive train passes on to gear 4.
fn torque_2f_over_f(
    dt: &Drivetrain,
    o: &SimOptions,
    set: ExcitationSet,
    r: &drivetrain::simulate::SimResult,
    sep: f64,
) -> Result<f64, ErrorKind> {
    let mut oo = o.clone();
    oo.excitation = set;
    let (a, _) = drivetrain::simulate::aero_torque(&dt.config, &oo)?;
    let k0 = r.first_after(o.skip_s);
    let times = r.times.get(k0..).unwrap_or(&[]);
    let x = a.sample(times)?;
    let sp =
        fe_core::signal::amplitude_spectrum(&x, r.dt_out, fe_core::signal::Window::Hann, true)?;
    Ok(second_harmonic_ratio(&sp, sep, 0.03)?.1)
}

type Out = Quantities;
type Runs = Vec<(
    drivetrain::studies::SourceResult,
    drivetrain::simulate::SimResult,
)>;

/// Run the case of `ctx`.
pub(crate) fn run(ctx: &CaseContext) -> Result<Out, ErrorKind> {
    let inp: Input = ctx.section("input")?;
    let cfg = LoadedConfig::builtin()?;
    let dt = Drivetrain::build(&cfg)?;
    let red = dt.model(ModelKind::Reduced)?;
    let mut out = Out::new();
    let (pts, results) = sweep_checks(&dt, &red, &inp, &mut out)?;
    let mut o = SimOptions::from_config(&dt.config, ExcitationSet::ALL);
    o.duration_s = inp.excitation_duration_s;
    o.skip_s = inp.excitation_skip_s;
    // the built-in model as it is (Table 3's mean wind, its torque model): reported
    let defaults = excitation_runs(&dt, &red, &o)?;
    default_values(&defaults, &dt, &o, &mut out)?;
    // the paper's reproduction (its torque model, the mean wind that gives
    // its ranking): the checked Table 5 and spectra
    let mut pc = cfg.clone();
    pc.model.turbine.torque_model = inp.paper_torque_model;
    let paper = Drivetrain::build(&pc)?;
    let mut op = o.clone();
    op.mean_wind_m_s = inp.paper_mean_wind_m_s;
    let runs = excitation_runs(&paper, &red, &op)?;
    out.insert("paper_mean_wind_m_s".into(), op.mean_wind_m_s);
    out.insert(
        "paper_torque_model".into(),
        model_index(inp.paper_torque_model),
    );
    let spectra = gear4_spectra(&runs, op.skip_s)?;
    ranking_checks(&runs, &spectra, ctx, &inp, &mut out)?;
    sensitivity(&cfg, &red, &o, &inp, &mut out)?;
    spectral_checks(&paper, &op, &runs, &spectra, &mut out)?;
    // Table 4: absolute amplitudes of every gear under heave (reported)
    if let Some((h, _)) = runs.iter().find(|(r, _)| r.source == "heave") {
        for (k, v) in &h.absolute_amplitudes {
            out.insert(format!("heave_abs.{k}"), *v);
        }
    }
    if let Some(pd) = ctx.plot_folder()? {
        report_plots(pd, &pts, &results, &spectra)?;
    }
    Ok(out)
}

/// The TVMS sweep: its four largest gear 4 θz peaks, their distances to
/// the f_e12 / 2 f_e12 crossings of the first 30 modes, and the null model.
fn sweep_checks(
    dt: &Drivetrain,
    red: &drivetrain::model::LinearModel,
    inp: &Input,
    out: &mut Out,
) -> Result<(Vec<(f64, f64)>, Vec<drivetrain::studies::SpeedResult>), ErrorKind> {
    let range = RpmRange::parse(&inp.sweep_rpm, 0.25)?;
    let mut o = SimOptions::from_config(&dt.config, ExcitationSet::parse("tvms")?);
    o.duration_s = inp.sweep_duration_s;
    o.skip_s = inp.sweep_skip_s;
    let tmp = std::env::temp_dir().join(format!("flexdrive-validate-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let key = drivetrain::fingerprint::RunKey::new(&dt.config, &o)?;
    let speeds = range.speeds();
    sweep(
        dt,
        red,
        &o,
        &key,
        &speeds,
        &tmp,
        jobs,
        (0, 1),
        false,
        &|_| {},
    )?;
    let results = collect(std::slice::from_ref(&tmp));
    let _ = std::fs::remove_dir_all(&tmp);
    let results = results?;
    // the TVMS response is proportional to the mean torque (the meshes'
    // static deflection), which changes with speed at a fixed wind through
    // the tip-speed ratio: per unit mean torque the curve is the dynamic
    // amplification alone, the same at every mean wind (see the case notes)
    let pts: Vec<(f64, f64)> = results
        .iter()
        .map(|r| {
            let mut at = o.clone();
            at.rpm = r.rpm;
            let (_, t0) = drivetrain::simulate::aero_torque(&dt.config, &at)?;
            let a = r.amplitudes.get("gear4.theta_z").copied().unwrap_or(0.0);
            Ok((r.rpm, a / t0))
        })
        .collect::<Result<_, ErrorKind>>()?;
    let modes = drivetrain::modal::modal(red, 30)?;
    let f = dt.gearbox.mesh_frequencies_hz(1.0);
    let lines = vec![
        OrderLine {
            name: "f_e12".into(),
            slope_hz_per_rpm: f[1],
        },
        OrderLine {
            name: "2 f_e12".into(),
            slope_hz_per_rpm: 2.0 * f[1],
        },
    ];
    let cr = crossings(&modes.frequencies_hz, &lines, range.start, range.end);
    let top: Vec<(f64, f64)> = peaks(&pts).into_iter().take(4).collect();
    for (k, (rpm, _)) in top.iter().enumerate() {
        let off = cr
            .iter()
            .map(|c| (c.rpm - rpm).abs())
            .fold(f64::INFINITY, f64::min);
        out.insert(format!("sweep_peak{}_rpm", k + 1), *rpm);
        out.insert(format!("sweep_peak{}_offset_rpm", k + 1), off);
    }
    near_coincidence_values(dt, &modes.frequencies_hz, out);
    let cr_rpm: Vec<f64> = cr.iter().map(|c| c.rpm).collect();
    let p = null_fraction(&cr_rpm, inp.peak_tolerance_rpm, range.start, range.end);
    out.insert("sweep_peaks_found".into(), top.len() as f64);
    out.insert("sweep_peak_tolerance_rpm".into(), inp.peak_tolerance_rpm);
    out.insert("sweep_crossings".into(), cr.len() as f64);
    out.insert("sweep_null_fraction".into(), p);
    out.insert("sweep_null_p_all".into(), p.powi(top.len() as i32));
    // a peak needs both neighbours, so only interior sweep speeds can be one
    let interior: Vec<f64> = pts
        .iter()
        .skip(1)
        .take(pts.len().saturating_sub(2))
        .map(|(rpm, _)| nearest_distance(&cr_rpm, *rpm))
        .collect();
    let offsets: Vec<f64> = top
        .iter()
        .map(|(rpm, _)| nearest_distance(&cr_rpm, *rpm))
        .collect();
    let mean = offsets.iter().sum::<f64>() / offsets.len().max(1) as f64;
    out.insert("sweep_mean_offset_rpm".into(), mean);
    out.insert(
        "sweep_null_p_mean_offset".into(),
        null_p_mean_at_most(&interior, offsets.len(), mean),
    );
    Ok((pts, results))
}

/// The mesh harmonics 1–5 within 2 % of one of `modes` (Hz) at the rated
/// speed (issue of the near-coincidences: those responses depend on the
/// unstated damping more than any other), reported, not checked:
/// `near_count`, and per coincidence k (1-based, in the order of
/// [`drivetrain::studies::near_coincidences`]) `near{k}_mode`,
/// `near{k}_frequency_hz`, `near{k}_stage` (0-based), `near{k}_harmonic`
/// (the multiple h), `near{k}_harmonic_hz` and `near{k}_gap` (relative).
fn near_coincidence_values(dt: &Drivetrain, modes: &[f64], out: &mut Out) {
    let rated = dt.config.turbine.rated_rotor_speed_rpm;
    let names = dt.mesh_frequency_names();
    let near = drivetrain::studies::near_coincidences(dt, modes, rated, 5, 0.02);
    out.insert("near_count".into(), near.len() as f64);
    for (k, c) in near.iter().enumerate() {
        let (h, name) = match c.harmonic.split_once(' ') {
            Some((h, n)) => (h.parse::<f64>().unwrap_or(f64::NAN), n),
            None => (1.0, c.harmonic.as_str()),
        };
        let stage = names
            .iter()
            .position(|n| n == name)
            .map_or(f64::NAN, |s| s as f64);
        let q = |x: &str| format!("near{}_{x}", k + 1);
        out.insert(q("mode"), c.mode as f64);
        out.insert(q("frequency_hz"), c.frequency_hz);
        out.insert(q("stage"), stage);
        out.insert(q("harmonic"), h);
        out.insert(q("harmonic_hz"), c.harmonic_hz);
        out.insert(q("gap"), c.gap);
    }
}

/// Every excitation alone and all together (in parallel).
fn excitation_runs(
    dt: &Drivetrain,
    red: &drivetrain::model::LinearModel,
    o: &SimOptions,
) -> Result<Runs, ErrorKind> {
    let mut names: Vec<&str> = ExcitationSet::NAMES.to_vec();
    names.push("all");
    use rayon::prelude::*;
    names
        .par_iter()
        .map(|n| {
            let set = ExcitationSet::parse(n)?;
            Ok(run_source(dt, red, o, n, set)?)
        })
        .collect()
}

/// Gear 4 θz spectrum (after `skip_s`) of every run, by source.
fn gear4_spectra(
    runs: &Runs,
    skip_s: f64,
) -> Result<BTreeMap<String, fe_core::signal::Spectrum>, ErrorKind> {
    runs.iter()
        .map(|(src, r)| {
            drivetrain::output::channel_spectrum(r, "gear4.theta_z", skip_s)
                .map(|sp| (src.source.clone(), sp))
        })
        .collect::<Result<_, drivetrain::DrivetrainError>>()
        .map_err(ErrorKind::from)
}

/// Table 5 of the runs `runs` (whose gear 4 θz spectra are `spectra`), per
/// single source `n`: `<prefix>amp_<n>_rad` (half the peak-to-peak),
/// `<prefix>rank_<n>` (1 = largest), `<prefix>line_amp_<n>_rad` and
/// `<prefix>line_hz_<n>` (the largest spectral line: the paper reads its
/// amplitudes off spectra), and
/// `<prefix>paper_order` (1 when the order by half the peak-to-peak is the
/// paper's).
fn table5_values(
    runs: &Runs,
    spectra: &BTreeMap<String, fe_core::signal::Spectrum>,
    prefix: &str,
    out: &mut Out,
) -> Result<(), ErrorKind> {
    let mut rank: Vec<(&str, f64)> = Vec::new();
    for n in ExcitationSet::NAMES {
        let (r, _) = runs
            .iter()
            .find(|(r, _)| r.source == n)
            .ok_or_else(|| ErrorKind::result(format!("no run for {n}")))?;
        out.insert(format!("{prefix}amp_{n}_rad"), r.gear4_theta_z_rad);
        rank.push((n, r.gear4_theta_z_rad));
        if let Some(x) = spectra
            .get(n)
            .and_then(|s| largest_lines(s, 1, LINE_SEPARATION_HZ).into_iter().next())
        {
            out.insert(format!("{prefix}line_amp_{n}_rad"), x.amplitude);
            out.insert(format!("{prefix}line_hz_{n}"), x.frequency_hz);
        }
    }
    rank.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (i, (n, _)) in rank.iter().enumerate() {
        out.insert(format!("{prefix}rank_{n}"), (i + 1) as f64);
    }
    let same = rank.iter().map(|a| a.0).eq(PAPER_ORDER.iter().copied());
    out.insert(format!("{prefix}paper_order"), f64::from(u8::from(same)));
    Ok(())
}

/// Table 5 of the built-in model as it is (reported, [`table5_values`]
/// with the prefix `default_`), its `default_mean_wind_m_s` and
/// `default_torque_model` (the index in [`TorqueModelConfig::ALL`]).
fn default_values(
    runs: &Runs,
    dt: &Drivetrain,
    o: &SimOptions,
    out: &mut Out,
) -> Result<(), ErrorKind> {
    table5_values(runs, &gear4_spectra(runs, o.skip_s)?, "default_", out)?;
    out.insert("default_mean_wind_m_s".into(), o.mean_wind_m_s);
    out.insert(
        "default_torque_model".into(),
        model_index(dt.config.turbine.torque_model),
    );
    Ok(())
}

/// The position of `m` in [`TorqueModelConfig::ALL`] (how a quantity names
/// a torque model).
fn model_index(m: TorqueModelConfig) -> f64 {
    TorqueModelConfig::ALL
        .iter()
        .position(|x| *x == m)
        .map_or(f64::NAN, |i| i as f64)
}

/// Separation (Hz) of distinct spectral lines in the excitation runs'
/// spectra (0.025 Hz resolution).
const LINE_SEPARATION_HZ: f64 = 0.04;

/// The paper's Table 5 order of the single sources.
const PAPER_ORDER: [&str; 7] = ["ts", "pitch", "surge", "wt", "tvms", "ws", "heave"];

/// Table 5's sensitivity to the mean wind and to the torque model (issue
/// 14, item 2): for every torque model ([`TorqueModelConfig::ALL`]) and
/// every mean wind of `inp`, gear 4 θz's amplitude (half the peak-to-peak,
/// rad) of every single source, `sens_<model>_<v>_<src>`, and whether their
/// order is the paper's, `sens_<model>_<v>_paper_order` (1 or 0). Reported,
/// not checked. `red` is the model (the torque model does not change it).
fn sensitivity(
    cfg: &LoadedConfig,
    red: &drivetrain::model::LinearModel,
    template: &SimOptions,
    inp: &Input,
    out: &mut Out,
) -> Result<(), ErrorKind> {
    use rayon::prelude::*;
    for model in TorqueModelConfig::ALL {
        let label = model.name();
        let mut c = cfg.clone();
        c.model.turbine.torque_model = model;
        let dt = Drivetrain::build(&c)?;
        let jobs: Vec<(f64, &str)> = inp
            .sensitivity_winds_m_s
            .iter()
            .flat_map(|&v| ExcitationSet::NAMES.iter().map(move |n| (v, *n)))
            .collect();
        let amps: Vec<(f64, &str, f64)> = jobs
            .par_iter()
            .map(|&(v, n)| {
                let mut o = template.clone();
                o.mean_wind_m_s = v;
                o.duration_s = inp.sensitivity_duration_s;
                let (r, _) = run_source(&dt, red, &o, n, ExcitationSet::parse(n)?)?;
                Ok((v, n, r.gear4_theta_z_rad))
            })
            .collect::<Result<_, ErrorKind>>()?;
        for &v in &inp.sensitivity_winds_m_s {
            let mut order: Vec<(&str, f64)> = amps
                .iter()
                .filter(|a| a.0 == v)
                .map(|a| (a.1, a.2))
                .collect();
            for (n, a) in &order {
                out.insert(format!("sens_{label}_{v}_{n}"), *a);
            }
            order.sort_by(|a, b| b.1.total_cmp(&a.1));
            let same = order.iter().map(|a| a.0).eq(PAPER_ORDER.iter().copied());
            out.insert(
                format!("sens_{label}_{v}_paper_order"),
                f64::from(u8::from(same)),
            );
        }
    }
    Ok(())
}

/// Table 5 of the paper's reproduction ([`table5_values`], no prefix) and
/// the log ratios of its amplitudes to the paper's.
fn ranking_checks(
    runs: &Runs,
    spectra: &BTreeMap<String, fe_core::signal::Spectrum>,
    ctx: &CaseContext,
    inp: &Input,
    out: &mut Out,
) -> Result<(), ErrorKind> {
    table5_values(runs, spectra, "", out)?;
    let amp = |n: &str| {
        runs.iter()
            .find(|(r, _)| r.source == n)
            .map_or(f64::NAN, |(r, _)| r.gear4_theta_z_rad)
    };
    let t5 = read_toml(&ctx.file(&inp.table5))?;
    let t5 = t5
        .get("table5_gear4_theta_z_amplitude_1e-5_rad")
        .and_then(|v| v.as_table())
        .ok_or_else(|| ErrorKind::result("paper_tables.toml: no Table 5"))?;
    for n in ExcitationSet::NAMES {
        let a = amp(n);
        let key = match n {
            "tvms" => "tvms",
            "wt" => "wind_turbulence",
            "ws" => "wind_shear",
            "ts" => "tower_shadow",
            "pitch" => "platform_pitch",
            "surge" => "platform_surge",
            _ => "platform_heave",
        };
        if let Some(pv) = t5.get(key).and_then(|v| v.as_float()) {
            out.insert(format!("log10_ratio_{n}"), (a / (pv * 1e-5)).log10());
        }
    }
    // TS, WS, pitch and surge share the quasi-static torsional compliance:
    // the spread of their log ratios to Table 5 (see the case notes)
    let shared: Vec<f64> = ["ts", "ws", "pitch", "surge"]
        .iter()
        .map(|n| {
            out.get(&format!("log10_ratio_{n}"))
                .copied()
                .unwrap_or(f64::NAN)
        })
        .collect();
    let spread = if shared.iter().any(|x| x.is_nan()) {
        f64::NAN
    } else {
        shared.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            - shared.iter().fold(f64::INFINITY, |a, &b| a.min(b))
    };
    out.insert("wind_platform_log10_spread".into(), spread);
    out.insert(
        "max_tvms_ws_heave_over_wt".into(),
        amp("tvms").max(amp("ws")).max(amp("heave")) / amp("wt"),
    );
    Ok(())
}

/// Spectral lines of the single-source runs (WS, heave, TS, pitch, surge, all).
fn spectral_checks(
    dt: &Drivetrain,
    o: &SimOptions,
    runs: &Runs,
    spectra: &BTreeMap<String, fe_core::signal::Spectrum>,
    out: &mut Out,
) -> Result<(), ErrorKind> {
    let spec = |n: &str| {
        spectra
            .get(n)
            .ok_or_else(|| ErrorKind::result(format!("no run for {n}")))
    };
    let sep = LINE_SEPARATION_HZ;
    for n in ["ws", "heave"] {
        let s = spec(n)?;
        let l = largest_lines(s, 2, sep);
        out.insert(
            format!("{n}_line_hz"),
            l.first().map_or(f64::NAN, |x| x.frequency_hz),
        );
        out.insert(
            format!("{n}_other_over_main"),
            match (l.first(), l.get(1)) {
                (Some(a), Some(b)) => b.amplitude / a.amplitude,
                _ => 0.0,
            },
        );
    }
    let s = spec("ts")?;
    let mut l = largest_lines(s, 3, sep);
    l.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (k, x) in l.iter().enumerate() {
        out.insert(format!("ts_line{}_hz", k + 1), x.frequency_hz);
    }
    for n in ["pitch", "surge"] {
        let (f1, ratio) = second_harmonic_ratio(spec(n)?, sep, 0.03)?;
        out.insert(format!("{n}_line_hz"), f1);
        out.insert(format!("{n}_2f_over_f"), ratio);
        let (_, r) = runs
            .iter()
            .find(|(src, _)| src.source == n)
            .ok_or_else(|| ErrorKind::result(format!("no run for {n}")))?;
        let set = ExcitationSet::parse(n)?;
        let input = torque_2f_over_f(dt, o, set, r, sep)?;
        out.insert(format!("{n}_torque_2f_over_f"), input);
        out.insert(format!("{n}_2f_over_f_vs_torque"), ratio / input);
    }
    let s = spec("all")?;
    out.insert(
        "all_line_hz".into(),
        largest_lines(s, 1, sep)
            .first()
            .map_or(f64::NAN, |x| x.frequency_hz),
    );
    Ok(())
}

/// The report's plots: the sweep (gear 4 and sun θz) and the spectra of
/// every source but TVMS (Fig. 7 is drawn by `drivetrain/paper-1p5mw`).
fn report_plots(
    pd: &Path,
    pts: &[(f64, f64)],
    results: &[drivetrain::studies::SpeedResult],
    spectra: &BTreeMap<String, fe_core::signal::Spectrum>,
) -> Result<(), ErrorKind> {
    let spec = |n: &str| {
        spectra
            .get(n)
            .ok_or_else(|| ErrorKind::result(format!("no run for {n}")))
    };
    let pl = |name: &str,
              t: &str,
              xl: &str,
              yl: &str,
              pts: Vec<(f64, f64)>,
              log: bool|
     -> Result<(), ErrorKind> {
        fe_core::plot::LinePlot::new(t, xl, yl)
            .series(name, pts)
            .log_y(log)
            .write(&pd.join(format!("{name}.png")))?;
        Ok(())
    };
    pl(
        "sweep_gear4_theta_z",
        "Gear 4 θz amplitude per unit mean rotor torque against rotor speed (TVMS)",
        "rotor speed (rpm)",
        "amplitude per mean torque (rad/(N·m))",
        pts.to_vec(),
        true,
    )?;
    let sun: Vec<(f64, f64)> = results
        .iter()
        .map(|r| {
            (
                r.rpm,
                r.amplitudes.get("sun.theta_z").copied().unwrap_or(0.0),
            )
        })
        .collect();
    pl(
        "sweep_sun_theta_z",
        "Sun θz amplitude against rotor speed (TVMS)",
        "rotor speed (rpm)",
        "amplitude (rad)",
        sun,
        true,
    )?;
    // (the TVMS spectrum of Fig. 7 is drawn by drivetrain/paper-1p5mw)
    for n in ExcitationSet::NAMES
        .iter()
        .chain(&["all"])
        .filter(|n| **n != "tvms")
    {
        let sp = spec(n)?;
        let pts: Vec<(f64, f64)> = sp
            .frequencies_hz
            .iter()
            .zip(&sp.amplitudes)
            .skip(1)
            .filter(|(f, _)| **f <= 10.0)
            .map(|(f, a)| (*f, *a))
            .collect();
        pl(
            &format!("spectrum_{n}"),
            &format!("Gear 4 θz spectrum under {n}"),
            "frequency (Hz)",
            "amplitude (rad)",
            pts,
            true,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_fraction_is_the_covered_share_of_the_range() {
        // [4.9, 5.1] clipped to [5, 6] and [5.05, 5.25] overlap: [5, 5.25]
        let p = null_fraction(&[5.0, 5.15, 7.0], 0.1, 5.0, 6.0);
        assert!((p - 0.25).abs() < 1e-12, "{p}");
        assert_eq!(null_fraction(&[], 0.1, 5.0, 6.0), 0.0);
    }

    #[test]
    fn null_p_enumerates_the_subsets() {
        let d = [0.0, 0.1, 0.2, 0.3];
        // pairs with mean <= 0.1: {0, 0.1}, {0, 0.2}: 2 of 6
        assert!((null_p_mean_at_most(&d, 2, 0.1) - 2.0 / 6.0).abs() < 1e-12);
        assert_eq!(null_p_mean_at_most(&d, 4, 0.15), 1.0);
        assert_eq!(null_p_mean_at_most(&d, 1, -1.0), 0.0);
        assert!(null_p_mean_at_most(&d, 2, f64::NAN).is_nan());
        assert!(null_p_mean_at_most(&[0.1, f64::NAN], 1, 0.1).is_nan());
    }
}
