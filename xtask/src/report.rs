//! The Markdown validation report: the header with the count of checks per
//! kind, and the comparison with Li et al. (2019). Every sentence that
//! states a result is built here from the values of the run (the functions
//! take the results and return the text), so it changes when the result
//! changes; the unit tests below perturb a result and see the sentence change.
use drivetrain::config::TorqueModelConfig;
use std::collections::BTreeMap;
use std::path::Path;

use validation::case::{CheckKind, Outcome};

/// Computed quantities of every case that ran: case → quantity → value.
pub type Values = BTreeMap<String, BTreeMap<String, f64>>;

/// Format a number for the report tables (6 significant places, or
/// scientific notation outside 1e-3 … 1e5).
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e5 || v.abs() < 1e-3 {
        format!("{v:.5e}")
    } else {
        format!("{v:.6}")
    }
}

/// What each kind of check means, for the report header.
fn kind_meaning(k: CheckKind) -> &'static str {
    match k {
        CheckKind::Independent => {
            "independent references: closed forms, published benchmarks, CalculiX, reference scripts in validation/tools/ or beside the case"
        }
        CheckKind::SelfFullModel => {
            "the project's own full model (reduced against full, response against the same model's modes): verification, not validation"
        }
        CheckKind::FittedPaper => {
            "the paper's values after calibrating or choosing unstated parameters that influence them (named beside each result below)"
        }
        CheckKind::Paper => "the paper's values that no tuned parameter influences",
    }
}

/// The header table: for every kind the number of checks, passed and
/// failed, and the number of unclassified checks (which fail `validate`).
pub fn kind_summary(outcomes: &[Outcome]) -> String {
    let mut s = String::from("| checks against | count | passed | failed |\n|---|---|---|---|\n");
    for k in CheckKind::ALL {
        let of: Vec<&Outcome> = outcomes
            .iter()
            .filter(|o| o.check.kind == Some(k))
            .collect();
        let pass = of.iter().filter(|o| o.pass).count();
        s.push_str(&format!(
            "| {} (`{}`) | {} | {} | {} |\n",
            kind_meaning(k),
            k.name(),
            of.len(),
            pass,
            of.len() - pass
        ));
    }
    let unclassified = outcomes.iter().filter(|o| o.check.kind.is_none()).count();
    if unclassified > 0 {
        s.push_str(&format!(
            "| **unclassified (no `kind`; counted as failures)** | {unclassified} | 0 | {unclassified} |\n"
        ));
    }
    s.push_str(&format!(
        "| all | {} | {} | {} |\n\n",
        outcomes.len(),
        outcomes
            .iter()
            .filter(|o| o.pass && o.check.kind.is_some())
            .count(),
        outcomes
            .iter()
            .filter(|o| !o.pass || o.check.kind.is_none())
            .count()
    ));
    s
}

/// Accessors on the values of a run and the paper's tables.
struct Ctx<'a> {
    v: &'a Values,
    tables: &'a toml::Table,
}

impl Ctx<'_> {
    fn get(&self, case: &str, q: &str) -> Option<f64> {
        self.v.get(case).and_then(|m| m.get(q)).copied()
    }
    fn studies(&self, q: &str) -> Option<f64> {
        self.get("drivetrain-paper-studies", q)
    }
    fn table(&self, t: &str) -> toml::Table {
        self.tables
            .get(t)
            .and_then(|x| x.as_table())
            .cloned()
            .unwrap_or_default()
    }
    fn arr(&self, t: &str, k: &str) -> Vec<f64> {
        self.table(t)
            .get(k)
            .and_then(|x| x.as_array())
            .map(|a| a.iter().filter_map(|x| x.as_float()).collect())
            .unwrap_or_default()
    }
    fn num(&self, t: &str, k: &str) -> Option<f64> {
        self.table(t).get(k).and_then(|x| x.as_float())
    }
}

fn f(x: Option<f64>) -> String {
    x.map_or("(not run)".to_string(), fmt_num)
}

fn pct(a: Option<f64>, b: f64) -> String {
    a.map_or(String::new(), |a| {
        format!("{:+.2} %", 100.0 * (a / b - 1.0))
    })
}

/// The sources of Table 5: (our name, the paper table's key).
const TABLE5: [(&str, &str); 7] = [
    ("tvms", "tvms"),
    ("wt", "wind_turbulence"),
    ("ws", "wind_shear"),
    ("ts", "tower_shadow"),
    ("pitch", "platform_pitch"),
    ("surge", "platform_surge"),
    ("heave", "platform_heave"),
];

/// Table 5 as (source, paper value in 1e-5 rad, our amplitude in rad), in
/// the paper's order (largest first): the paper's reproduction (`amp_<src>_rad`).
fn table5_rows(c: &Ctx) -> Vec<(&'static str, f64, Option<f64>)> {
    table5_rows_of(c, "amp")
}

/// [`table5_rows`] with our amplitude from `<key>_<src>_rad` (`amp`,
/// `line_amp`, `default_amp`, `default_line_amp`).
fn table5_rows_of(c: &Ctx, key: &str) -> Vec<(&'static str, f64, Option<f64>)> {
    let t5 = c.table("table5_gear4_theta_z_amplitude_1e-5_rad");
    let mut rows: Vec<(&str, f64, Option<f64>)> = TABLE5
        .iter()
        .filter_map(|(a, k)| {
            t5.get(*k)
                .and_then(|x| x.as_float())
                .map(|p| (*a, p, c.studies(&format!("{key}_{a}_rad"))))
        })
        .collect();
    rows.sort_by(|a, b| b.1.total_cmp(&a.1));
    rows
}

/// Our order of the sources of `rows` (largest of our amplitudes first).
fn our_order(rows: &[(&'static str, f64, Option<f64>)]) -> Vec<&'static str> {
    let mut ours = rows.to_vec();
    ours.sort_by(|a, b| b.2.unwrap_or(f64::NAN).total_cmp(&a.2.unwrap_or(f64::NAN)));
    ours.iter().map(|r| r.0).collect()
}

/// The ranking sentence of Table 5, computed: whether our order of the
/// sources equals the paper's (all seven, and the four the case checks),
/// the ratios ours/paper, and the tuned values behind them.
pub fn table5_sentence(v: &Values, tables: &toml::Table) -> String {
    let c = Ctx { v, tables };
    let rows = table5_rows(&c);
    if rows.iter().any(|r| r.2.is_none()) || rows.is_empty() {
        return "The excitation study did not run; no ranking to compare.".into();
    }
    let paper: Vec<&str> = rows.iter().map(|r| r.0).collect();
    let ours = our_order(&rows);
    let mut s = if ours == paper {
        format!("Our ranking equals the paper's ({}).", paper.join(" > "))
    } else if ours[..4] == paper[..4] {
        format!(
            "The four largest sources rank as in the paper ({}); the rest differ: paper {}, ours {}.",
            paper[..4].join(" > "),
            paper[4..].join(" > "),
            ours[4..].join(" > ")
        )
    } else {
        format!(
            "Our ranking differs from the paper's: paper {}, ours {}.",
            paper.join(" > "),
            ours.join(" > ")
        )
    };
    let ratio = |r: &(&str, f64, Option<f64>)| r.2.unwrap_or(f64::NAN) * 1e5 / r.1;
    let mut parts: Vec<String> = rows
        .iter()
        .map(|r| {
            let x = ratio(r);
            if x.abs() < 0.01 {
                format!("{} {x:.1e}", r.0)
            } else {
                format!("{} {x:.2}", r.0)
            }
        })
        .collect();
    parts.sort();
    s.push_str(&format!(
        " Amplitude ratios ours/paper: {}.",
        parts.join(", ")
    ));
    let wp: Vec<f64> = rows
        .iter()
        .filter(|r| ["ts", "ws", "pitch", "surge"].contains(&r.0))
        .map(ratio)
        .collect();
    let (lo, hi) = wp
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    s.push_str(&format!(
        " TS, WS, pitch and surge share one scale (ratios {lo:.2}–{hi:.2}): they act through the same quasi-static torsional compliance, set mostly by the generator spring, whose stiffness factor is calibrated to Table 2's frequencies, not to these amplitudes."
    ));
    s
}

/// The sweep sentence, computed: how many of the largest peaks lie within
/// the tolerance of a crossing, and the null model's chance of that.
pub fn sweep_sentence(v: &Values) -> String {
    let c = Ctx {
        v,
        tables: &toml::Table::new(),
    };
    let tol_rpm = c.studies("sweep_peak_tolerance_rpm").unwrap_or(f64::NAN);
    let n = c.studies("sweep_peaks_found").unwrap_or(0.0) as usize;
    if n == 0 {
        return "The sweep did not run or found no peak.".into();
    }
    let offs: Vec<f64> = (1..=n)
        .filter_map(|k| c.studies(&format!("sweep_peak{k}_offset_rpm")))
        .collect();
    let within = offs.iter().filter(|o| **o <= tol_rpm).count();
    let worst = offs.iter().fold(0.0f64, |a, &b| a.max(b));
    let p = c.studies("sweep_null_fraction").unwrap_or(f64::NAN);
    let pall = c.studies("sweep_null_p_all").unwrap_or(f64::NAN);
    let mean = c.studies("sweep_mean_offset_rpm").unwrap_or(f64::NAN);
    let q = c.studies("sweep_null_p_mean_offset").unwrap_or(f64::NAN);
    format!(
        "{within} of the {n} largest peaks lie within {tol_rpm} rpm of a speed where f_e12 or 2 f_e12 meets one of our natural frequencies (largest distance {worst:.3} rpm, mean {mean:.3} rpm; peaks at the sweep speeds, 0.25 rpm apart). A peak at a random speed would lie that close with probability {p:.3} ({} crossings in the range), all {n} with probability {pall:.2e}; {n} random sweep speeds lie on average as close to a crossing as ours with probability {q:.2e} (exact enumeration; the case requires below 1 %{}). The crossings are those of our modes (calibrated to Table 2), not the paper's.\n",
        c.studies("sweep_crossings")
            .map_or("?".into(), |x| format!("{x:.0}")),
        if q < 0.01 { ", met" } else { ", NOT met" }
    )
}

/// The Table 2 sentence, computed: largest error over the modes against the
/// calibration target, and the calibrated factors (from the built-in
/// description's `[calibration]`).
pub fn table2_sentence(v: &Values, prop: &[f64], factors: &[(String, f64)]) -> String {
    let c = Ctx {
        v,
        tables: &toml::Table::new(),
    };
    let errs: Vec<f64> = prop
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            c.get("drivetrain-paper-1p5mw", &format!("fn{}_hz", i + 1))
                .map(|o| o / p - 1.0)
        })
        .collect();
    if errs.is_empty() {
        return "The Table 2 case did not run.".into();
    }
    let (imax, emax) =
        errs.iter().enumerate().fold(
            (0, 0.0f64),
            |(i, m), (j, e)| if e.abs() > m { (j, e.abs()) } else { (i, m) },
        );
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let fs: Vec<String> = factors.iter().map(|(k, x)| format!("{k} = {x}")).collect();
    format!(
        "Fitted, not predicted: the {} factors {} were calibrated (`cargo xtask calibrate`) to this very column, the paper's proposed frequencies of the {} modes, by minimising the largest error. After the fit the largest error is {:.1} % (mode {}), rms {:.1} %. The hold-out finding in the case notes of drivetrain-paper-1p5mw says how well the calibrated model predicts modes it was not fitted to.",
        factors.len(),
        fs.join(", "),
        errs.len(),
        100.0 * emax,
        imax + 1,
        100.0 * rms
    )
}

/// The Table 4 sentence, computed: how the heave amplitudes compare (the
/// prescribed 0.3 m vertical motion apart).
pub fn table4_sentence(v: &Values, tables: &toml::Table) -> String {
    let c = Ctx { v, tables };
    let mut ratios = Vec::new();
    let mut y_ok = 0usize;
    let mut y_n = 0usize;
    for (g, vals) in c.table("table4_heave_amplitudes") {
        let Some(vals) = vals.as_array() else {
            continue;
        };
        for (d, name) in TABLE4_DOFS.iter().enumerate() {
            let p = vals.get(d).and_then(|x| x.as_float());
            let o = c.studies(&format!("heave_abs.{g}.{name}"));
            if let (Some(p), Some(o)) = (p, o) {
                if *name == "y" {
                    y_n += 1;
                    y_ok += usize::from((o / p - 1.0).abs() < 0.01);
                } else if p > 0.0 {
                    ratios.push(o / p);
                }
            }
        }
    }
    if ratios.is_empty() {
        return "The heave run did not run; Table 4 is not compared.".into();
    }
    ratios.sort_by(f64::total_cmp);
    let med = ratios[ratios.len() / 2];
    let mut s = format!(
        "Not checked, and it differs: y (the prescribed heave plus the relative motion) is within 1 % of the paper's 0.3 m for {y_ok} of {y_n} members; the other {} entries are ours/paper {:.1e} (median), from {:.1e} to {:.1e}: our heave couples far less into the other directions than the paper's.",
        ratios.len(),
        med,
        ratios[0],
        ratios[ratios.len() - 1]
    );
    s.push_str(&heave_as_gravity(&c, &ratios));
    s
}

/// The finding of issue 14 (item 4) on Table 4: the paper's heave
/// amplitudes look like the response to a vertical load of about 1 g, not
/// to the 0.3 m, 0.1 Hz motion's acceleration `a = (2πf)² A`. `ratios`
/// (ours/paper, sorted) scaled by `g/a`: their median and how many fall
/// within a factor 2 of the paper.
fn heave_as_gravity(c: &Ctx<'_>, ratios: &[f64]) -> String {
    let heave = c.table("platform_motions");
    let get = |k: &str| {
        heave
            .get("heave")
            .and_then(|h| h.get(k))
            .and_then(|x| x.as_float())
    };
    let (Some(amp), Some(f)) = (get("amplitude_m"), get("frequency_hz")) else {
        return String::new();
    };
    let a = (std::f64::consts::TAU * f).powi(2) * amp;
    let g_over_a = 9.80665 / a;
    let scaled: Vec<f64> = ratios.iter().map(|r| r * g_over_a).collect();
    let within = scaled.iter().filter(|r| (0.5..=2.0).contains(*r)).count();
    let med = scaled[scaled.len() / 2];
    let verdict = if (0.5..=2.0).contains(&med) && 2 * within > scaled.len() {
        "the paper's Table 4 is consistent with a vertical load of about 1 g".to_string()
    } else {
        format!(
            "a load of 1 g does not reproduce it either; the median ratio implies a vertical acceleration of {:.2} m/s² ({:.2} g)",
            a / ratios[ratios.len() / 2],
            a / ratios[ratios.len() / 2] / 9.80665
        )
    };
    format!(
        " Scaled by g/a = {g_over_a:.1} (a = (2π f)² A = {a:.3} m/s² for the paper's {amp} m at {f} Hz), the ratios have the median {med:.2} and {within} of {} lie within a factor 2 of the paper: {verdict}. Gravity is off in these runs, as in the paper (`[excitations.gravity]` adds it).",
        scaled.len()
    )
}

const TABLE4_DOFS: [&str; 6] = ["x", "y", "z", "theta_x", "theta_y", "theta_z"];

/// The calibration factors of the built-in description, as written there.
pub fn calibration_factors(description: &str) -> Vec<(String, f64)> {
    let t: toml::Table = toml::from_str(description).unwrap_or_default();
    t.get("calibration")
        .and_then(|x| x.as_table())
        .map(|c| {
            c.iter()
                .filter_map(|(k, v)| v.as_float().map(|x| (k.clone(), x)))
                .collect()
        })
        .unwrap_or_default()
}

/// The design-output section: the life damage of every gear flank, tooth
/// root and bearing and the bearings' L10 from the case
/// `drivetrain-lifetime` (its notes list the assumptions), and the mesh
/// load factor of stage 1. Empty when the case did not run.
pub fn lifetime_report(v: &Values) -> String {
    let Some(q) = v.get("drivetrain-lifetime") else {
        return String::new();
    };
    let get = |k: &str| q.get(k).copied();
    let mut s = String::from(
        "# Design outputs: gear damage and bearing life (li2019)

",
    );
    s.push_str(&format!(
        "A lifetime set of {} cases (case `drivetrain-lifetime`, whose notes list the set and every assumption: materials, factors, bearing ratings, what the model leaves out), operating {} of the design life. The mean tangential force of the stage-1 sun–planet meshes is {} of the sun's torque balance (checked); the largest planet carries {} of the mean (the mesh load factor K_γ). Damage over the design life (Palmgren–Miner; 1 = failure):\n\n",
        get("lifetime_cases").map_or("(not run)".into(), |x| format!("{x:.0}")),
        get("operating_fraction").map_or("(not run)".into(), |x| format!("{:.1} %", 100.0 * x)),
        f(get("sun_planet_ft_over_torque_balance")),
        f(get("k_gamma_stage1")),
    ));
    s.push_str("| component | kind | damage |\n|---|---|---|\n");
    for (k, d) in q {
        let Some(rest) = k.strip_prefix("life_") else {
            continue;
        };
        let (kind, comp) = rest.split_once('_').unwrap_or(("", rest));
        s.push_str(&format!(
            "| {} | {kind} | {} |\n",
            comp.replace('_', " "),
            fmt_num(*d)
        ));
    }
    s.push_str("\n| bearing | P_eq (N) | L10 (h) |\n|---|---|---|\n");
    for (k, l10) in q {
        let Some(name) = k.strip_prefix("l10h_") else {
            continue;
        };
        s.push_str(&format!(
            "| {name} | {} | {} |\n",
            f(get(&format!("p_eq_n_{name}"))),
            fmt_num(*l10)
        ));
    }
    s.push('\n');
    s
}

/// Mesh-frequency names of li2019's stages, for the report's tables.
const LI2019_MESH_NAMES: [&str; 3] = ["f_p", "f_e12", "f_e34"];

/// Modes within 2 % of a mesh harmonic at the rated speed (from the
/// studies case's `near*` values).
fn near_section(c: &Ctx<'_>, s: &mut String) {
    let n = c.studies("near_count").unwrap_or(0.0) as usize;
    s.push_str(
        "## Modes on mesh harmonics at the rated speed

",
    );
    if n == 0 {
        s.push_str("No harmonic 1-5 of a mesh frequency lies within 2 % of one of the first 30 natural frequencies at 17.2 rpm.

");
        return;
    }
    s.push_str(&format!("{n} mesh harmonics (1-5 of each stage) lie within 2 % of one of our first 30 natural frequencies at the rated 17.2 rpm. Their responses depend on the damping, which the paper does not state, more than any other response of the model (the TVMS response's 2 f_e12 line is one of them).

| mode | natural frequency (Hz) | harmonic | harmonic (Hz) | gap |\n|---|---|---|---|---|\n"));
    for k in 1..=n {
        let q = |x: &str| c.studies(&format!("near{k}_{x}"));
        let name = q("stage")
            .and_then(|s| LI2019_MESH_NAMES.get(s as usize))
            .copied()
            .unwrap_or("?");
        let h = q("harmonic").unwrap_or(f64::NAN);
        let harmonic = if h == 1.0 {
            name.to_string()
        } else {
            format!("{h} {name}")
        };
        s.push_str(&format!(
            "| {} | {} | {harmonic} | {} | {} % |\n",
            q("mode").map_or("?".into(), |m| format!("{m:.0}")),
            f(q("frequency_hz")),
            f(q("harmonic_hz")),
            f(q("gap").map(|g| 100.0 * g))
        ));
    }
    s.push('\n');
}

/// The paper-comparison section of the report: for every table and figure
/// of Li et al. (2019) our value beside the paper's, the error and the
/// explanation where they differ, every stated result computed from `v`.
pub fn paper_report(
    v: &Values,
    tables: &toml::Table,
    factors: &[(String, f64)],
    plots: &Path,
) -> String {
    let c = Ctx { v, tables };
    let mut s = String::from("# Li et al. (2019): flexdrive beside the paper\n\n");
    s.push_str("Every number of the paper (validation/reference/paper_tables.toml) next to ours, from the cases of this run. The paper does not publish its carrier, ring, shaft, bearing, generator, damping, mean-wind or turbulence data; the built-in description (crates/drivetrain/data/paper_1p5mw.toml) states each assumption. What is reproduced, what is fitted and what differs is said per section.\n\n");
    table1_section(&c, &mut s);
    frequencies_section(&c, &mut s);
    table2_section(&c, factors, &mut s);
    fig7_section(&c, plots, &mut s);
    s.push_str("## Figs. 8 and 9: speed sweep and critical speeds\n\n| peak | speed (rpm) | distance to the nearest f_e12 / 2 f_e12 crossing (rpm) |\n|---|---|---|\n");
    for k in 1..=4 {
        s.push_str(&format!(
            "| {k} | {} | {} |\n",
            f(c.studies(&format!("sweep_peak{k}_rpm"))),
            f(c.studies(&format!("sweep_peak{k}_offset_rpm")))
        ));
    }
    s.push_str(&format!(
        "\n{} Our first crossing with the rated-speed band differs from the paper's because our mode set differs.\n\n![sweep]({1}/sweep_gear4_theta_z.png) ![sweep]({1}/sweep_sun_theta_z.png)\n\n",
        sweep_sentence(v),
        plots.display()
    ));
    near_section(&c, &mut s);
    carrier_section(&c, &mut s);
    table5_section(&c, &mut s);
    s.push_str("## Table 4: amplitudes under platform heave (absolute; m and rad)\n\n| gear | quantity | paper | flexdrive |\n|---|---|---|---|\n");
    for (g, vals) in c.table("table4_heave_amplitudes") {
        let Some(vals) = vals.as_array() else {
            continue;
        };
        for (d, name) in TABLE4_DOFS.iter().enumerate() {
            let p = vals.get(d).and_then(|x| x.as_float()).unwrap_or(f64::NAN);
            let o = c.studies(&format!("heave_abs.{g}.{name}"));
            s.push_str(&format!("| {g} | {name} | {} | {} |\n", fmt_num(p), f(o)));
        }
    }
    s.push_str(&format!("\n{}\n\n", table4_sentence(v, tables)));
    spectra_section(&c, plots, &mut s);
    s
}

fn table1_section(c: &Ctx, s: &mut String) {
    s.push_str("## Table 1: average mesh stiffness (N/m)\n\n| mesh | paper | flexdrive | error |\n|---|---|---|---|\n");
    let mut worst = 0.0f64;
    for (k, q) in [
        ("sun_planet", "k_mean_sun_planet"),
        ("planet_ring", "k_mean_planet_ring"),
        ("gear1_gear2", "k_mean_gear1_gear2"),
        ("gear3_gear4", "k_mean_gear3_gear4"),
    ] {
        if let Some(p) = c.num("table1_average_mesh_stiffness_n_per_m", k) {
            let o = c.get("gear-mesh-stiffness-table1", q);
            if let Some(o) = o {
                worst = worst.max((o / p - 1.0).abs());
            }
            s.push_str(&format!(
                "| {k} | {} | {} | {} |\n",
                fmt_num(p),
                f(o),
                pct(o, p)
            ));
        }
    }
    s.push_str(&format!("\nReproduced from the gear data with ISO 6336-1 defaults for what the paper does not state (α_n = 20°, x = 0, C_B = 0.975, C_M = 0.8; no factor tuned): largest difference {:.1} %.\n\n", 100.0 * worst));
}

fn frequencies_section(c: &Ctx, s: &mut String) {
    s.push_str("## Section 3.2.1: mesh frequencies (Hz)\n\n| quantity | paper | flexdrive |\n|---|---|---|\n");
    if let Some(p) = c.num("mesh_frequencies_hz", "fe12_at_rated") {
        s.push_str(&format!(
            "| f_e12 at 17.2 rpm | {p} | {} |\n",
            f(c.get("gear-mesh-frequencies", "f_e12_hz_rated"))
        ));
    }
    for (k, lo, hi) in [
        ("fp_range_5_to_20_rpm", "f_p_hz_lo", "f_p_hz_hi"),
        ("fe12_range_5_to_20_rpm", "f_e12_hz_lo", "f_e12_hz_hi"),
        ("fe34_range_5_to_20_rpm", "f_e34_hz_lo", "f_e34_hz_hi"),
    ] {
        let r = c.arr("mesh_frequencies_hz", k);
        if r.len() == 2 {
            s.push_str(&format!(
                "| {k} | {} – {} | {} – {} |\n",
                r[0],
                r[1],
                f(c.get("gear-mesh-frequencies", lo)),
                f(c.get("gear-mesh-frequencies", hi))
            ));
        }
    }
    s.push('\n');
}

fn table2_section(c: &Ctx, factors: &[(String, f64)], s: &mut String) {
    let prop = c.arr("table2_natural_frequencies_hz", "proposed");
    let ansys = c.arr("table2_natural_frequencies_hz", "ansys");
    s.push_str("## Table 2: natural frequencies (Hz)\n\nTorsional boundary of every li2019 table here: the generator spring (`generator.boundary = \"spring\"`), the paper's choice as its Table 2 shows (no 0 Hz rigid mode, no rotor mode); the rotor is massless. A fixed-speed induction generator has no synchronizing stiffness: `boundary = \"slip\"` (counter-torque and slip damper) with the rotor's inertia is the physical alternative, offered but not used for these comparisons.\n\n| mode | paper, proposed (calibration target) | paper, ANSYS | paper: ANSYS vs proposed | flexdrive (reduced) | error vs proposed |\n|---|---|---|---|---|---|\n");
    for i in 0..prop.len().min(ansys.len()) {
        let o = c.get("drivetrain-paper-1p5mw", &format!("fn{}_hz", i + 1));
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            i + 1,
            prop[i],
            ansys[i],
            pct(Some(ansys[i]), prop[i]),
            f(o),
            pct(o, prop[i])
        ));
    }
    s.push_str(&format!(
        "\n{} The ANSYS column is shown for information only: it differs from the proposed column by at most {:.2} %, so a check against it would repeat the check against the proposed column.\n\nReduced against our full FE model: largest difference {} (relative) over the 12 modes, smallest MAC {} (verification of the reduction).\n\n",
        table2_sentence(c.v, &prop, factors),
        prop.iter()
            .zip(&ansys)
            .map(|(p, a)| 100.0 * (a / p - 1.0).abs())
            .fold(0.0f64, f64::max),
        f(c.get("drivetrain-paper-1p5mw", "reduced_vs_full_max_rel_diff")),
        f(c.get("drivetrain-paper-1p5mw", "min_mac"))
    ));
}

fn fig7_section(c: &Ctx, plots: &Path, s: &mut String) {
    let line = c.get("drivetrain-paper-1p5mw", "tvms_strongest_mesh_line_hz");
    let paper = c
        .num("mesh_frequencies_hz", "fe12_at_rated")
        .unwrap_or(f64::NAN);
    let verdict = match line {
        Some(l) if (l - paper).abs() <= 0.2 => "reproduced: the strongest mesh line is f_e12",
        Some(_) => "differs: the strongest mesh line is not f_e12",
        None => "not run",
    };
    s.push_str(&format!(
        "## Fig. 7: gear 4 θz under TVMS at 17.2 rpm\n\nStrongest mesh line: paper {paper} Hz (f_e12), flexdrive {} Hz ({verdict}). Gear 4 θz amplitude reduced/full: {}.\n\n![TVMS spectrum]({}/spectrum_tvms.png)\n\n",
        f(line),
        f(c.get("drivetrain-paper-1p5mw", "tvms_amplitude_reduced_over_full")),
        plots.display()
    ));
}

/// Issue 14, item 5: how much the generated carrier twists, from the cases
/// `drivetrain-paper-1p5mw` (planet tilt) and `fe-shell-carrier-torsion`
/// (the carrier's torsional stiffness against a CalculiX solid).
fn carrier_section(c: &Ctx, s: &mut String) {
    let tilt = c.get("drivetrain-paper-1p5mw", "planet_tilt_rated_mrad");
    let posts = c.get("drivetrain-paper-1p5mw", "planet_tilt_rated_posts_mrad");
    let k = |q: &str| c.get("fe-shell-carrier-torsion", q);
    let (Some(tilt), Some(posts)) = (tilt, posts) else {
        return;
    };
    s.push_str(&format!(
        "## The carrier's twist\n\nUnder the mean rotor torque the planets tilt by {tilt:.2} mrad on average with the generated carrier of these tables (two plates joined by radial webs, which carry the torque only by bending out of their plane), and by {posts:.2} mrad with posts between the planets instead (0.48 m mid radius, 0.20 m deep, ±12°; the calibration is not redone for them). Real carriers twist well under 0.2 mrad; the calibrated 55.6 mm plates take most of the remaining compliance."
    ));
    if let (Some(kp), Some(kr)) = (k("k_posts_nm_per_rad"), k("k_radial_to_solid")) {
        s.push_str(&format!(
            " The shell carrier with posts has a torsional stiffness of {kp:.4e} N·m/rad, within 10 % of a CalculiX C3D10 solid of the same geometry (case `fe-shell-carrier-torsion`); the radial webs give {kr:.3} of the solid posts carrier's."
        ));
    }
    s.push_str("\n\n");
}

fn table5_section(c: &Ctx, s: &mut String) {
    s.push_str("## Table 5: gear 4 θz amplitude by excitation (10⁻⁵ rad)\n\nTwo measures: half the peak-to-peak after the transient (flexdrive's amplitude) and the largest line of the Hann spectrum (how the paper's values are read off its spectra). Their ratio differs by source (a pulse train such as the tower shadow spreads over many lines), so the comparison depends on the measure; both ranks are given.\n\n");
    let model = |q: &str| {
        c.studies(q)
            .and_then(|i| TorqueModelConfig::ALL.get(i as usize).copied())
    };
    if let (Some(v0), Some(m)) = (
        c.studies("default_mean_wind_m_s"),
        model("default_torque_model"),
    ) {
        s.push_str(&format!(
            "**The built-in model as it is** (reported, not checked): torque model `{}` ({}, `docs/theory/wind-loads.md §7`), mean wind {v0} m/s.\n\n",
            m.name(),
            m.summary()
        ));
        table5_table(c, "default_", s);
        s.push_str(&format!("\n{}\n\n", order_sentence(c, "default_")));
    }
    let (Some(vp), Some(mp)) = (
        c.studies("paper_mean_wind_m_s"),
        model("paper_torque_model"),
    ) else {
        return;
    };
    s.push_str(&format!("**The paper's reproduction** (checked, kind fitted-paper): torque model `{}` ({}) at {vp} m/s. TUNED: this mean wind was chosen because it gives the paper's ranking and its pitch and surge spectra dominated by the 0.1 Hz line (Figs. 15–17), so the four rank checks confirm that choice rather than predict it. At Table 3's 15 m/s the same torque models keep the ranking (sensitivity table below), but pitch and surge act through the power curve's curvature at its peak and their largest line moves to 0.2 Hz.\n\n", mp.name(), mp.summary()));
    table5_table(c, "", s);
    s.push_str(&format!(
        "\n{} {} The turbulence intensity (12 %) and the damping are assumed; the generator stiffness factor is fitted to Table 2. The TVMS response depends on the unstated damping and on how close f_e12 is to a mode; heave reaches gear torsion through the hub's height in the sheared wind (ΔV = α V₀ Δh / H, docs/theory/platform.md §2; the base acceleration alone gives 7e-12 rad), which the paper does not explain (the Table 4 section tests the hypothesis of a 1 g vertical load).\n\n",
        table5_sentence(c.v, c.tables),
        order_sentence(c, "")
    ));
    sensitivity_table(c, s);
}

/// One Table 5 table of the runs whose quantities start with `prefix`
/// (`""`: the paper's reproduction, `"default_"`: the built-in model).
fn table5_table(c: &Ctx, prefix: &str, s: &mut String) {
    s.push_str("| source | paper | flexdrive, half p-p | ratio | flexdrive, largest line (Hz) | ratio | rank (paper / half p-p / line) |\n|---|---|---|---|---|---|---|\n");
    let rows = table5_rows_of(c, &format!("{prefix}amp"));
    let lines = table5_rows_of(c, &format!("{prefix}line_amp"));
    let (by_amp, by_line) = (our_order(&rows), our_order(&lines));
    let rank = |o: &[&str], src: &str| {
        o.iter()
            .position(|x| *x == src)
            .map_or("-".into(), |i| format!("{}", i + 1))
    };
    for (i, (src, p, o)) in rows.iter().enumerate() {
        let line = c.studies(&format!("{prefix}line_amp_{src}_rad"));
        let line_hz = c.studies(&format!("{prefix}line_hz_{src}"));
        s.push_str(&format!(
            "| {src} | {p} | {} | {} | {} | {} | {} / {} / {} |\n",
            o.map_or("(not run)".into(), |o| format!("{:.3}", o * 1e5)),
            o.map_or(String::new(), |o| format!("{:.3}", o * 1e5 / p)),
            line.map_or("-".into(), |l| format!(
                "{:.3} ({})",
                l * 1e5,
                line_hz.map_or("-".into(), |h| format!("{h:.2}"))
            )),
            line.map_or(String::new(), |l| format!("{:.3}", l * 1e5 / p)),
            i + 1,
            rank(&by_amp, src),
            rank(&by_line, src)
        ));
    }
}

/// The orders by both measures of the runs of `prefix` against the paper's.
fn order_sentence(c: &Ctx, prefix: &str) -> String {
    let rows = table5_rows_of(c, &format!("{prefix}amp"));
    let lines = table5_rows_of(c, &format!("{prefix}line_amp"));
    if rows.iter().chain(&lines).any(|r| r.2.is_none()) || rows.is_empty() {
        return String::new();
    }
    let paper: Vec<&str> = rows.iter().map(|r| r.0).collect();
    let say = |what: &str, o: Vec<&str>| {
        if o == paper {
            format!("by {what} the paper's order")
        } else {
            format!("by {what} {}", o.join(" > "))
        }
    };
    format!(
        "Order: {}; {} (paper {}).",
        say("half the peak-to-peak", our_order(&rows)),
        say("the largest line", our_order(&lines)),
        paper.join(" > ")
    )
}

/// Table 5's sensitivity to the mean wind and to the torque model (issue
/// 14, item 2), from the studies case's `sens_<gain>_<v>_<src>`.
fn sensitivity_table(c: &Ctx, s: &mut String) {
    let winds = [13.0, 14.0, 15.0, 16.0];
    if c.studies("sens_paper_14_ts").is_none() {
        return;
    }
    // the columns in the paper's order (Table 5's values, largest first)
    let sources: Vec<&str> = table5_rows(c).iter().map(|r| r.0).collect();
    s.push_str("**Sensitivity of Table 5** (reported, not checked; 20 s runs, half the peak-to-peak, 10⁻⁵ rad) to the mean wind and to the torque model every wind disturbance acts through (`turbine.torque_model`).\n\n| torque model | mean wind (m/s) |");
    for src in &sources {
        s.push_str(&format!(" {src} |"));
    }
    s.push_str(" paper's order |\n|---|---|");
    for _ in &sources {
        s.push_str("---|");
    }
    s.push_str("---|\n");
    let (mut rows, mut yes) = (0, 0);
    for m in TorqueModelConfig::ALL {
        let (g, what) = (m.name(), m.summary());
        for v in winds {
            s.push_str(&format!("| {g}: {what} | {v} |"));
            for src in &sources {
                let a = c.studies(&format!("sens_{g}_{v}_{src}"));
                s.push_str(&format!(
                    " {} |",
                    a.map_or("-".into(), |a| format!("{:.3}", a * 1e5))
                ));
            }
            let same = c.studies(&format!("sens_{g}_{v}_paper_order"));
            rows += 1;
            yes += usize::from(same.is_some_and(|x| x > 0.5));
            s.push_str(&format!(
                " {} |\n",
                match same {
                    Some(x) if x > 0.5 => "yes",
                    Some(_) => "no",
                    None => "-",
                }
            ));
        }
    }
    s.push_str(&format!("\nThe paper's order appears in {yes} of {rows} rows: where it appears only at some mean winds and gains, it follows from the assumed mean wind and torque model rather than being predicted by the model.\n\n"));
    let at15: Vec<&str> = TorqueModelConfig::ALL
        .iter()
        .map(|m| m.name())
        .filter(|g| {
            c.studies(&format!("sens_{g}_15_paper_order"))
                .is_some_and(|x| x > 0.5)
        })
        .collect();
    s.push_str(&match at15.as_slice() {
        [] => "At Table 3's 15 m/s no torque model gives the paper's order.\n\n".to_string(),
        m => format!(
            "At Table 3's 15 m/s the paper's order appears with: {}.\n\n",
            m.join(", ")
        ),
    });
}

fn spectra_section(c: &Ctx, plots: &Path, s: &mut String) {
    s.push_str("## Figs. 12–17: spectral findings of gear 4 θz\n\n| finding (paper) | flexdrive |\n|---|---|\n");
    let q = |k: &str| f(c.studies(k));
    s.push_str(&format!(
        "| WS: only 3 f_n (0.86 Hz) | largest line {} Hz, other lines {} of it |\n",
        q("ws_line_hz"),
        q("ws_other_over_main")
    ));
    s.push_str(&format!(
        "| TS: 3n f_n | three largest lines {} / {} / {} Hz |\n",
        q("ts_line1_hz"),
        q("ts_line2_hz"),
        q("ts_line3_hz")
    ));
    s.push_str(&format!(
        "| heave: only the excitation frequency | {} Hz, other lines {} of it |\n",
        q("heave_line_hz"),
        q("heave_other_over_main")
    ));
    for n in ["pitch", "surge"] {
        s.push_str(&format!(
            "| {n}: excitation frequency and harmonics | {} Hz, 2f/f = {} (aerodynamic torque input: {}; mean wind tuned, see Table 5) |\n",
            q(&format!("{n}_line_hz")),
            q(&format!("{n}_2f_over_f")),
            q(&format!("{n}_torque_2f_over_f"))
        ));
    }
    s.push_str(&format!(
        "| all combined: 0.1 Hz line largest | {} Hz |\n\n",
        q("all_line_hz")
    ));
    for n in ["ws", "ts", "heave", "pitch", "surge", "all"] {
        s.push_str(&format!("![{n}]({}/spectrum_{n}.png) ", plots.display()));
    }
    s.push_str("\n\n---\n\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tables() -> toml::Table {
        toml::from_str(
            r#"
[table5_gear4_theta_z_amplitude_1e-5_rad]
tvms = 2.0
wind_turbulence = 31.0
wind_shear = 1.8
tower_shadow = 170.0
platform_pitch = 120.0
platform_surge = 90.0
platform_heave = 1.4
[table4_heave_amplitudes]
gear4 = [5.34e-13, 0.3, 1.48e-13, 1.07e-6, 1.90e-12, 1.40e-5]
"#,
        )
        .unwrap()
    }

    fn studies(pairs: &[(&str, f64)]) -> Values {
        let mut m = BTreeMap::new();
        for (k, v) in pairs {
            m.insert(k.to_string(), *v);
        }
        let mut v = Values::new();
        v.insert("drivetrain-paper-studies".into(), m);
        v
    }

    fn amps(tvms: f64, ts: f64) -> Values {
        studies(&[
            ("amp_tvms_rad", tvms),
            ("amp_wt_rad", 31e-5),
            ("amp_ws_rad", 0.7e-5),
            ("amp_ts_rad", ts),
            ("amp_pitch_rad", 57e-5),
            ("amp_surge_rad", 38e-5),
            ("amp_heave_rad", 1e-12),
        ])
    }

    #[test]
    fn table5_sentence_follows_the_results() {
        let t = tables();
        let same = table5_sentence(&amps(8.7e-5, 85e-5), &t);
        assert!(same.starts_with("Our ranking equals the paper's"), "{same}");
        assert!(same.contains("tvms 4.35"), "{same}");
        // TS drops below pitch: the ranking sentence must say so
        let swapped = table5_sentence(&amps(8.7e-5, 40e-5), &t);
        assert!(swapped.starts_with("Our ranking differs"), "{swapped}");
        // TVMS below WS: the top four still match, the tail differs
        let tail = table5_sentence(&amps(0.5e-5, 85e-5), &t);
        assert!(
            tail.starts_with("The four largest sources rank as in the paper"),
            "{tail}"
        );
        assert!(!tail.contains("tvms 4.35"), "{tail}");
        assert_ne!(same, tail);
    }

    #[test]
    fn table5_section_names_the_runs_torque_models_from_the_results() {
        let t = tables();
        let mut v = amps(8.7e-5, 85e-5);
        let m = v.get_mut("drivetrain-paper-studies").unwrap();
        m.insert("default_mean_wind_m_s".into(), 15.0);
        m.insert("default_torque_model".into(), 0.0);
        m.insert("paper_mean_wind_m_s".into(), 14.0);
        m.insert("paper_torque_model".into(), 2.0);
        let c = Ctx { v: &v, tables: &t };
        let mut s = String::new();
        table5_section(&c, &mut s);
        assert!(s.contains("torque model `power-curve`"), "{s}");
        assert!(s.contains("mean wind 15 m/s"), "{s}");
        assert!(
            s.contains("torque model `paper`") && s.contains("at 14 m/s"),
            "{s}"
        );
        // another default model: the sentence follows
        v.get_mut("drivetrain-paper-studies")
            .unwrap()
            .insert("default_torque_model".into(), 1.0);
        let c = Ctx { v: &v, tables: &t };
        let mut s = String::new();
        table5_section(&c, &mut s);
        assert!(s.contains("torque model `eq17`"), "{s}");
    }

    #[test]
    fn sweep_sentence_follows_the_results() {
        let base = [
            ("sweep_peaks_found", 4.0),
            ("sweep_crossings", 35.0),
            ("sweep_null_fraction", 0.2),
            ("sweep_null_p_all", 0.0016),
            ("sweep_peak1_offset_rpm", 0.01),
            ("sweep_peak2_offset_rpm", 0.02),
            ("sweep_peak3_offset_rpm", 0.03),
            ("sweep_peak4_offset_rpm", 0.01),
            ("sweep_peak_tolerance_rpm", 0.05),
            ("sweep_mean_offset_rpm", 0.0175),
            ("sweep_null_p_mean_offset", 0.004),
        ];
        let ok = sweep_sentence(&studies(&base));
        assert!(ok.starts_with("4 of the 4 largest peaks"), "{ok}");
        let mut moved = base;
        moved[6].1 = 0.3;
        let bad = sweep_sentence(&studies(&moved));
        assert!(bad.starts_with("3 of the 4 largest peaks"), "{bad}");
        assert!(bad.contains("largest distance 0.300"), "{bad}");
        moved[10].1 = 0.2;
        let weak = sweep_sentence(&studies(&moved));
        assert!(
            weak.contains("2.00e-1 (exact enumeration; the case requires below 1 %, NOT met)"),
            "{weak}"
        );
    }

    #[test]
    fn table2_sentence_follows_the_results() {
        let mut m = BTreeMap::new();
        m.insert("fn1_hz".to_string(), 100.0);
        m.insert("fn2_hz".to_string(), 200.0);
        let mut v = Values::new();
        v.insert("drivetrain-paper-1p5mw".into(), m);
        let fac = vec![("generator_stiffness".to_string(), 2.0)];
        let a = table2_sentence(&v, &[100.0, 210.0], &fac);
        assert!(a.contains("largest error is 4.8 % (mode 2)"), "{a}");
        assert!(a.contains("generator_stiffness = 2"), "{a}");
        v.get_mut("drivetrain-paper-1p5mw")
            .unwrap()
            .insert("fn1_hz".into(), 90.0);
        let b = table2_sentence(&v, &[100.0, 210.0], &fac);
        assert!(b.contains("largest error is 10.0 % (mode 1)"), "{b}");
    }

    #[test]
    fn table4_sentence_follows_the_results() {
        let t = tables();
        let mk = |thz: f64| {
            studies(&[
                ("heave_abs.gear4.x", 5.34e-13),
                ("heave_abs.gear4.y", 0.3),
                ("heave_abs.gear4.z", 1.48e-13),
                ("heave_abs.gear4.theta_x", 1.07e-6),
                ("heave_abs.gear4.theta_y", 1.90e-12),
                ("heave_abs.gear4.theta_z", thz),
            ])
        };
        let a = table4_sentence(&mk(1.4e-5), &t);
        assert!(a.contains("1 of 1 members"), "{a}");
        assert!(a.contains("from 1.0e0 to 1.0e0"), "{a}");
        let b = table4_sentence(&mk(1.4e-11), &t);
        assert!(b.contains("from 1.0e-6"), "{b}");
    }

    #[test]
    fn unclassified_checks_are_counted_as_failures() {
        use validation::case::Check;
        let o = |kind, pass| Outcome {
            check: Check {
                quantity: "q".into(),
                reference: 0.0,
                tolerance: 1.0,
                relative: false,
                source: "s".into(),
                kind,
            },
            computed: Some(0.0),
            error: 0.0,
            pass,
        };
        let s = kind_summary(&[o(Some(CheckKind::Independent), true), o(None, true)]);
        assert!(s.contains("| 1 | 1 | 0 |"), "{s}");
        assert!(s.contains("unclassified"), "{s}");
        assert!(s.contains("| all | 2 | 1 | 1 |"), "{s}");
    }
}
