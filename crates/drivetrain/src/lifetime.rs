//! Lifetime load-case sets: wind-speed bins × turbulence seeds, each an
//! ordinary run whose design outputs ([`crate::rating`]) are scaled to the
//! design life and summed (docs/theory/fatigue.md §7).
//!
//! # Cases and files
//! Bin `i` (mean wind `vᵢ`, probability `pᵢ`) with seed `j` is case
//! `v<vᵢ>_s<seed>`; it stands for `pᵢ / seeds` of the design life. Every
//! finished case is written atomically to `DIR/cases/<case>.json` with the
//! fingerprint of everything it depends on, and a case whose file carries
//! the same fingerprint is not recomputed: an interrupted set resumes
//! where it stopped, nothing computed twice. `shard = (i, n)` takes every
//! n-th case starting at the i-th (cluster job arrays); [`collect`] joins
//! the case files of several shard folders and [`merge`] aggregates them.
//!
//! # Aggregation
//! With `T_L` the design life (s) and `wᶜ = T_L pᶜ / tᶜ` the weight of a
//! case counted over `tᶜ` s: the life damage of every gear flank and tooth
//! root is `Σ wᶜ Dᶜ` (Palmgren–Miner), a bearing's life equivalent load is
//! `(Σ wᶜ nᶜ Pᶜ^p / Σ wᶜ nᶜ)^(1/p)` over the revolutions `nᶜ`, its L10 the
//! ISO 281 life at that load, and the DELs refer to one equivalent cycle
//! per second of operation. Time outside the bins (below cut-in, above
//! cut-out) is idling and adds no damage.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::DrivetrainError;
use crate::fingerprint::RunKey;
use crate::model::{Drivetrain, LinearModel};
use crate::rating::{DEL_EXPONENTS, RunFatigue, evaluate};
use crate::simulate::{SimOptions, simulate};

type Res<T> = Result<T, DrivetrainError>;

/// Seconds in a year (365.25 days).
pub const SECONDS_PER_YEAR: f64 = 365.25 * 86_400.0;

/// Version of the case and lifetime file formats.
pub const LIFETIME_FORMAT: u32 = 1;

fn cfg_err(m: String) -> DrivetrainError {
    DrivetrainError::Config(m)
}

/// Wind-speed bins: centres, common width and probability of each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindBins {
    /// Bin centres (mean wind of the runs, m/s), increasing.
    pub speeds_m_s: Vec<f64>,
    /// Bin width (m/s).
    pub width_m_s: f64,
    /// Probability of each bin (fraction of the design life, –).
    pub probabilities: Vec<f64>,
    /// Where the probabilities came from (`weibull A=… k=…` or `table`).
    pub source: String,
}

impl WindBins {
    /// Bins on `speeds` (increasing, equally spaced; width = spacing, or
    /// `width` for one bin) with Weibull probabilities
    /// `F(v + w/2) − F(v − w/2)`, `F(v) = 1 − exp(−(v/A)^k)`.
    pub fn weibull(speeds: &[f64], width: f64, scale: f64, shape: f64) -> Res<Self> {
        check_speeds(speeds, width)?;
        if !(scale > 0.0 && scale < 100.0 && shape > 0.0 && shape < 20.0) {
            return Err(cfg_err(format!(
                "--weibull {scale},{shape}: need 0 < A < 100 m/s and 0 < k < 20"
            )));
        }
        let cdf = |v: f64| 1.0 - (-(v.max(0.0) / scale).powf(shape)).exp();
        let probabilities = speeds
            .iter()
            .map(|&v| cdf(v + width / 2.0) - cdf(v - width / 2.0))
            .collect();
        Ok(WindBins {
            speeds_m_s: speeds.to_vec(),
            width_m_s: width,
            probabilities,
            source: format!("weibull A={scale} k={shape}"),
        })
    }

    /// Bins on `speeds` with given probabilities (each in [0, 1], sum ≤ 1).
    pub fn table(speeds: &[f64], width: f64, probabilities: &[f64]) -> Res<Self> {
        check_speeds(speeds, width)?;
        if probabilities.len() != speeds.len() {
            return Err(cfg_err(format!(
                "--probabilities: {} values for {} wind bins",
                probabilities.len(),
                speeds.len()
            )));
        }
        let sum: f64 = probabilities.iter().sum();
        if probabilities.iter().any(|p| !(0.0..=1.0).contains(p)) || sum > 1.0 + 1e-9 {
            return Err(cfg_err(format!(
                "--probabilities: each must be in [0, 1] and their sum ≤ 1 (sum {sum})"
            )));
        }
        Ok(WindBins {
            speeds_m_s: speeds.to_vec(),
            width_m_s: width,
            probabilities: probabilities.to_vec(),
            source: "table".into(),
        })
    }
}

fn check_speeds(speeds: &[f64], width: f64) -> Res<()> {
    if speeds.is_empty() || speeds.len() > 1000 {
        return Err(cfg_err("--wind: give 1 … 1000 wind speeds".into()));
    }
    if speeds
        .iter()
        .any(|v| !(v.is_finite() && *v > 0.0 && *v < 100.0))
    {
        return Err(cfg_err(
            "--wind: every speed must be in (0, 100) m/s".into(),
        ));
    }
    if speeds.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(cfg_err("--wind: speeds must increase".into()));
    }
    if !(width.is_finite() && width > 0.0) {
        return Err(cfg_err(format!("--bin-width {width}: must be > 0 m/s")));
    }
    Ok(())
}

/// A lifetime set: the bins, seeds per bin, design life and the options
/// every run shares (its `mean_wind_m_s` and `seed` are set per case).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LifetimeSpec {
    /// Wind bins.
    pub bins: WindBins,
    /// Seeds per bin (seeds `first_seed … first_seed + seeds − 1`).
    pub seeds: u64,
    /// First turbulence seed.
    pub first_seed: u64,
    /// Design life (years).
    pub design_life_years: f64,
}

/// One case of a set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Identifier and file stem (`v11_s3`).
    pub id: String,
    /// Mean wind (m/s).
    pub wind_m_s: f64,
    /// Turbulence seed.
    pub seed: u64,
    /// Fraction of the design life it stands for (–).
    pub probability: f64,
}

impl LifetimeSpec {
    /// Check the seeds and the design life.
    pub fn validate(&self) -> Res<()> {
        if !(1..=10_000).contains(&self.seeds) {
            return Err(cfg_err(format!("--seeds {}: need 1 … 10000", self.seeds)));
        }
        if !(self.design_life_years > 0.0 && self.design_life_years <= 100.0) {
            return Err(cfg_err(format!(
                "--design-life {}: need (0, 100] years",
                self.design_life_years
            )));
        }
        Ok(())
    }

    /// Every case, bin by bin, seed by seed.
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for (v, p) in self.bins.speeds_m_s.iter().zip(&self.bins.probabilities) {
            for j in 0..self.seeds {
                let seed = self.first_seed + j;
                out.push(Case {
                    id: format!("v{v}_s{seed}"),
                    wind_m_s: *v,
                    seed,
                    probability: p / self.seeds as f64,
                });
            }
        }
        out
    }
}

/// The stored result of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// [`LIFETIME_FORMAT`].
    pub format: u32,
    /// The case.
    pub case: Case,
    /// The set it belongs to.
    pub spec: LifetimeSpec,
    /// Mean aerodynamic torque of the run (N·m).
    pub mean_torque_n_m: f64,
    /// The run's design outputs.
    pub fatigue: RunFatigue,
    /// What produced the run.
    pub key: RunKey,
    /// Fingerprint of `key` and the case.
    pub fingerprint: String,
}

fn io_err(p: &Path, e: std::io::Error) -> DrivetrainError {
    DrivetrainError::Config(format!("{}: {e}", p.display()))
}

fn case_file(id: &str) -> String {
    format!("{id}.json")
}

/// What a lifetime run did (cases by id).
pub type LifetimeReport = crate::studies::BatchReport<String>;

/// The options of a case: the template with its wind and seed.
fn case_options(template: &SimOptions, case: &Case) -> SimOptions {
    let mut o = template.clone();
    o.mean_wind_m_s = case.wind_m_s;
    o.seed = case.seed;
    o
}

/// The fingerprint of a case: its run key and the set's bins and life.
fn case_fingerprint(key: &RunKey, spec: &LifetimeSpec, case: &Case) -> Res<String> {
    crate::fingerprint::fingerprint_of(&(key, spec, case))
}

/// Run (or resume) the cases of `shard` into `dir/cases/` (`jobs` in
/// parallel). A finished case with the same fingerprint is skipped; one
/// with another is refused (or with `force` recomputed).
#[allow(clippy::too_many_arguments)]
pub fn run(
    dt: &Drivetrain,
    model: &LinearModel,
    template: &SimOptions,
    spec: &LifetimeSpec,
    dir: &Path,
    jobs: usize,
    shard: (usize, usize),
    force: bool,
    progress: &(dyn Fn(f64) + Sync),
) -> Res<LifetimeReport> {
    spec.validate()?;
    crate::studies::check_shard(shard)?;
    let all = spec.cases();
    for c in &all {
        case_options(template, c).validate(dt)?;
    }
    let owned: Vec<&Case> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| i % shard.1 == shard.0)
        .map(|(_, c)| c)
        .collect();
    let cdir = dir.join("cases");
    std::fs::create_dir_all(&cdir).map_err(|e| io_err(&cdir, e))?;
    fe_core::output::remove_stale_temps(&cdir);
    let t0 = std::time::Instant::now();
    let (skipped, todo) = sort_existing(dt, template, spec, &cdir, &owned, force)?;
    let one = |case: &&Case| -> Res<String> {
        let res = run_case(dt, model, template, spec, case)?;
        let text = serde_json::to_string_pretty(&res)
            .map_err(|e| DrivetrainError::Model(e.to_string()))?;
        fe_core::output::write_atomic(&cdir.join(case_file(&case.id)), text.as_bytes())?;
        Ok(case.id.clone())
    };
    let computed = crate::studies::compute_parallel(&todo, jobs, &one, progress)?;
    Ok(LifetimeReport {
        owned: owned.len(),
        computed,
        skipped,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Sort the owned cases into finished (same fingerprint) and to compute;
/// a file of another run is refused unless `force`.
fn sort_existing<'c>(
    dt: &Drivetrain,
    template: &SimOptions,
    spec: &LifetimeSpec,
    cdir: &Path,
    owned: &[&'c Case],
    force: bool,
) -> Res<(Vec<String>, Vec<&'c Case>)> {
    let (mut done, mut todo) = (Vec::new(), Vec::new());
    for &case in owned {
        let p = cdir.join(case_file(&case.id));
        if !p.exists() {
            todo.push(case);
            continue;
        }
        let key = RunKey::new(&dt.config, &case_options(template, case))?;
        let fp = case_fingerprint(&key, spec, case)?;
        match read_case(&p) {
            Some(r) if r.fingerprint == fp => done.push(case.id.clone()),
            _ if force => {
                std::fs::remove_file(&p).map_err(|e| io_err(&p, e))?;
                todo.push(case);
            }
            other => {
                let why = match other {
                    Some(r) if r.key != key => key.differences(&r.key).join("; "),
                    Some(_) => "another set of wind bins, seeds or design life".into(),
                    None => "it is not a lifetime case of this version".into(),
                };
                return Err(cfg_err(format!(
                    "{}: a result of a different run ({why}); use another --out, or --force to \
                     recompute it",
                    p.display()
                )));
            }
        }
    }
    Ok((done, todo))
}

/// One case: simulate, evaluate, fingerprint.
fn run_case(
    dt: &Drivetrain,
    model: &LinearModel,
    template: &SimOptions,
    spec: &LifetimeSpec,
    case: &Case,
) -> Res<CaseResult> {
    let o = case_options(template, case);
    let r = simulate(dt, model, &o, &mut |_| {})?;
    let fatigue = evaluate(dt, &r, &o)?;
    let key = RunKey::new(&dt.config, &o)?;
    let fingerprint = case_fingerprint(&key, spec, case)?;
    Ok(CaseResult {
        format: LIFETIME_FORMAT,
        case: case.clone(),
        spec: spec.clone(),
        mean_torque_n_m: r.mean_torque_n_m,
        fatigue,
        key,
        fingerprint,
    })
}

fn read_case(p: &Path) -> Option<CaseResult> {
    let text = fe_core::input::read_text_bounded(p).ok()?;
    serde_json::from_str(&text).ok()
}

/// Join the case files of one or more lifetime folders (shards), sorted by
/// case order of the set. Every case must belong to the same set and
/// description; a case found twice must be identical; missing cases are
/// an error naming them.
pub fn collect(dirs: &[PathBuf]) -> Res<Vec<CaseResult>> {
    let mut all: BTreeMap<String, CaseResult> = BTreeMap::new();
    let mut first: Option<(PathBuf, CaseResult)> = None;
    for d in dirs {
        let cdir = d.join("cases");
        let rd = std::fs::read_dir(&cdir)
            .map_err(|e| cfg_err(format!("{}: not a lifetime folder ({e})", d.display())))?;
        let mut paths: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
        paths.sort();
        for p in paths.into_iter().filter(|p| is_case_file(p)) {
            let r = read_case(&p).ok_or_else(|| {
                cfg_err(format!(
                    "{}: not a lifetime case of this version",
                    p.display()
                ))
            })?;
            if let Some((p0, r0)) = &first {
                if r0.spec != r.spec || r0.key.description_sha256 != r.key.description_sha256 {
                    return Err(cfg_err(format!(
                        "{} and {} belong to different lifetime sets; merge only shards of one set",
                        p0.display(),
                        p.display()
                    )));
                }
            } else {
                first = Some((p.clone(), r.clone()));
            }
            if let Some(old) = all.get(&r.case.id) {
                if old != &r {
                    return Err(cfg_err(format!(
                        "{}: case {} differs from the same case in another folder",
                        p.display(),
                        r.case.id
                    )));
                }
            }
            all.insert(r.case.id.clone(), r);
        }
    }
    let Some((_, r0)) = first else {
        return Err(cfg_err("no lifetime cases in the given folders".into()));
    };
    let order = r0.spec.cases();
    let missing: Vec<&str> = order
        .iter()
        .filter(|c| !all.contains_key(&c.id))
        .map(|c| c.id.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(cfg_err(format!(
            "{} of {} cases are missing (e.g. {}); run the remaining shards first",
            missing.len(),
            order.len(),
            missing[..missing.len().min(5)].join(", ")
        )));
    }
    Ok(order.iter().filter_map(|c| all.remove(&c.id)).collect())
}

fn is_case_file(p: &Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with('v') && n.ends_with(".json"))
}

/// Life damage of one gear mesh (both gears).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshLife {
    /// Mesh name.
    pub name: String,
    /// Gear 1 and gear 2 members.
    pub gears: [String; 2],
    /// Pitting (flank) damage of gear 1 and 2 over the design life.
    pub pitting_damage: [f64; 2],
    /// Tooth-root bending damage of gear 1 and 2 over the design life.
    pub bending_damage: [f64; 2],
    /// Damage-equivalent mesh force (N) per exponent key, one cycle per
    /// second of operation.
    pub del_n: BTreeMap<String, f64>,
}

/// Life of one bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingLife {
    /// Bearing name.
    pub name: String,
    /// Equivalent load of the whole life (N).
    pub equivalent_load_n: f64,
    /// L10 at that load (10⁶ revolutions).
    pub l10_mrev: f64,
    /// L10 in hours of operation at the life's mean speed.
    pub l10_h: f64,
    /// Damage over the design life (–; ≥ 1: L10 shorter than the life).
    pub damage: f64,
}

/// The aggregated lifetime result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LifetimeResult {
    /// [`LIFETIME_FORMAT`].
    pub format: u32,
    /// The set.
    pub spec: LifetimeSpec,
    /// Cases aggregated.
    pub cases: usize,
    /// Fraction of the life in the bins (operating, –).
    pub operating_fraction: f64,
    /// Every mesh.
    pub meshes: Vec<MeshLife>,
    /// Every rated bearing.
    pub bearings: Vec<BearingLife>,
    /// Bearings without a rating.
    pub unrated_bearings: Vec<String>,
}

/// Aggregate the cases of one set (see the module docs). O(cases ×
/// components).
pub fn merge(cases: &[CaseResult]) -> Res<LifetimeResult> {
    let Some(first) = cases.first() else {
        return Err(cfg_err("no lifetime cases to merge".into()));
    };
    let spec = first.spec.clone();
    let life_s = spec.design_life_years * SECONDS_PER_YEAR;
    let weight = |c: &CaseResult| life_s * c.case.probability / c.fatigue.counted_s.max(1e-12);
    let operating_fraction: f64 = cases.iter().map(|c| c.case.probability).sum();
    let meshes = (0..first.fatigue.meshes.len())
        .map(|m| mesh_life(cases, m, &weight, life_s * operating_fraction))
        .collect();
    let bearings = (0..first.fatigue.bearings.len())
        .map(|b| bearing_life(cases, b, &weight))
        .collect::<Res<Vec<_>>>()?;
    Ok(LifetimeResult {
        format: LIFETIME_FORMAT,
        spec,
        cases: cases.len(),
        operating_fraction,
        meshes,
        bearings,
        unrated_bearings: first.fatigue.unrated_bearings.clone(),
    })
}

fn mesh_life(
    cases: &[CaseResult],
    m: usize,
    weight: &dyn Fn(&CaseResult) -> f64,
    operating_s: f64,
) -> MeshLife {
    let f0 = &cases[0].fatigue.meshes[m];
    let mut pit = [0.0; 2];
    let mut bend = [0.0; 2];
    let mut sums: BTreeMap<String, f64> = BTreeMap::new();
    for c in cases {
        let w = weight(c);
        let f = &c.fatigue.meshes[m];
        for i in 0..2 {
            pit[i] += w * f.pitting_damage[i];
            bend[i] += w * f.bending_damage[i];
        }
        for (k, s) in &f.del_sums {
            *sums.entry(k.clone()).or_default() += w * s;
        }
    }
    let del_n = DEL_EXPONENTS
        .iter()
        .map(|(exp, key)| {
            let s = sums.get(*key).copied().unwrap_or(0.0);
            (
                (*key).to_string(),
                (s / operating_s.max(1e-12)).powf(1.0 / exp),
            )
        })
        .collect();
    MeshLife {
        name: f0.name.clone(),
        gears: f0.gears.clone(),
        pitting_damage: pit,
        bending_damage: bend,
        del_n,
    }
}

fn bearing_life(
    cases: &[CaseResult],
    b: usize,
    weight: &dyn Fn(&CaseResult) -> f64,
) -> Res<BearingLife> {
    let b0 = &cases[0].fatigue.bearings[b];
    let (mut rev, mut time, mut damage) = (0.0, 0.0, 0.0);
    for c in cases {
        let w = weight(c);
        let f = &c.fatigue.bearings[b];
        rev += w * f.revolutions;
        time += w * c.fatigue.counted_s;
        damage += w * f.damage;
    }
    // Miner over the life: D = N / (10⁶ L10), and L10 = (C/P)^p
    let l10_mrev = if damage > 0.0 {
        rev / (1e6 * damage)
    } else {
        f64::INFINITY
    };
    let mean_rpm = 60.0 * rev / time.max(1e-12);
    Ok(BearingLife {
        name: b0.name.clone(),
        equivalent_load_n: b0.rating_c_n * l10_mrev.powf(-1.0 / b0.life_exponent),
        l10_mrev,
        l10_h: l10_mrev * 1e6 / (60.0 * mean_rpm.max(1e-12)),
        damage,
    })
}

/// The life damage of one component: a gear flank (all meshes that load
/// it, e.g. a sun's flank by every planet), a gear's tooth root (every mesh
/// of the gear, reverse bending of planets counted as separate cycles), or
/// a bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComponentDamage {
    /// `stage1.sun flank (planet side)`, `stage1.planet1 root`, `bearing main-front`.
    pub component: String,
    /// `pitting`, `bending` or `bearing`.
    pub kind: String,
    /// Palmgren–Miner damage over the design life (–; ≥ 1 fails).
    pub damage: f64,
}

/// The member kind without its index (`stage1.planet2` → `planet`).
fn partner_kind(member: &str) -> &str {
    let last = member.rsplit('.').next().unwrap_or(member);
    last.trim_end_matches(|c: char| c.is_ascii_digit())
}

impl LifetimeResult {
    /// Every gear flank, tooth root and rated bearing with its life damage,
    /// in the order of the meshes and bearings.
    pub fn components(&self) -> Vec<ComponentDamage> {
        let mut flank: Vec<(String, f64)> = Vec::new();
        let mut root: Vec<(String, f64)> = Vec::new();
        let add = |list: &mut Vec<(String, f64)>, key: String, d: f64| match list
            .iter_mut()
            .find(|(k, _)| *k == key)
        {
            Some(e) => e.1 += d,
            None => list.push((key, d)),
        };
        for m in &self.meshes {
            for i in 0..2 {
                let partner = partner_kind(&m.gears[1 - i]);
                let key = format!("{} flank ({partner} side)", m.gears[i]);
                add(&mut flank, key, m.pitting_damage[i]);
                add(
                    &mut root,
                    format!("{} root", m.gears[i]),
                    m.bending_damage[i],
                );
            }
        }
        let mut out: Vec<ComponentDamage> = Vec::new();
        let mut push = |list: Vec<(String, f64)>, kind: &str| {
            out.extend(list.into_iter().map(|(component, damage)| ComponentDamage {
                component,
                kind: kind.into(),
                damage,
            }))
        };
        push(flank, "pitting");
        push(root, "bending");
        for b in &self.bearings {
            out.push(ComponentDamage {
                component: format!("bearing {}", b.name),
                kind: "bearing".into(),
                damage: b.damage,
            });
        }
        out
    }
}

/// Write `lifetime.json` (the result with its components), `lifetime.csv`
/// (component, kind, damage) and the bar chart of damage per component
/// `lifetime_damage.{png,svg}` into `dir`, each file atomically.
pub fn write_lifetime(dir: &Path, r: &LifetimeResult) -> Res<()> {
    let comps = r.components();
    let json = serde_json::json!({ "lifetime": r, "components": comps });
    let text =
        serde_json::to_string_pretty(&json).map_err(|e| DrivetrainError::Model(e.to_string()))?;
    let write = |name: &str, body: &str| {
        fe_core::output::write_atomic(&dir.join(name), body.as_bytes())
            .map_err(DrivetrainError::from)
    };
    write("lifetime.json", &text)?;
    let mut csv = String::from("component,kind,damage\n");
    for c in &comps {
        csv.push_str(&format!("{},{},{}\n", c.component, c.kind, c.damage));
    }
    write("lifetime.csv", &csv)?;
    let mut chart = fe_core::plot::BarChart::new(
        &format!(
            "Damage over {} years ({} cases)",
            r.spec.design_life_years, r.cases
        ),
        "Palmgren–Miner damage (–)",
    );
    for c in &comps {
        chart = chart.bar(&c.component, &c.kind, c.damage);
    }
    if comps.iter().any(|c| c.damage > 0.0 && c.damage.is_finite()) {
        for ext in ["png", "svg"] {
            chart.write(&dir.join(format!("lifetime_damage.{ext}")))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rating::{BearingFatigue, MeshFatigue};

    #[test]
    fn weibull_bins_hold_the_distribution_between_their_edges() {
        let b = WindBins::weibull(&[5.0, 7.0, 9.0], 2.0, 9.59, 2.0).unwrap();
        let cdf = |v: f64| 1.0 - (-(v / 9.59f64).powi(2)).exp();
        let sum: f64 = b.probabilities.iter().sum();
        assert!((sum - (cdf(10.0) - cdf(4.0))).abs() < 1e-15);
        assert!(WindBins::weibull(&[5.0], 2.0, -1.0, 2.0).is_err());
        assert!(WindBins::table(&[5.0, 7.0], 2.0, &[0.6, 0.6]).is_err());
        assert!(WindBins::table(&[7.0, 5.0], 2.0, &[0.1, 0.1]).is_err());
    }

    fn case(
        id: &str,
        probability: f64,
        counted_s: f64,
        pitting: f64,
        rev: f64,
        p: f64,
    ) -> CaseResult {
        let spec = LifetimeSpec {
            bins: WindBins::table(&[10.0], 2.0, &[1.0]).unwrap(),
            seeds: 1,
            first_seed: 1,
            design_life_years: 1.0,
        };
        let c_n = 1e6;
        let l10 = (c_n / p).powf(3.0);
        let mesh = MeshFatigue {
            name: "m".into(),
            gears: ["s1.sun".into(), "s1.planet1".into()],
            del_n: BTreeMap::new(),
            del_sums: [("m3".to_string(), 8.0 * counted_s)].into_iter().collect(),
            mean_tangential_force_n: 0.0,
            max_tangential_force_n: 0.0,
            max_contact_stress_mpa: [0.0; 2],
            max_root_stress_mpa: [0.0; 2],
            load_cycles: [0.0; 2],
            pitting_damage: [pitting, 0.0],
            bending_damage: [0.0; 2],
            tensile_samples: 0,
            load_table: crate::rating::LoadTable {
                edges_n: vec![0.0, 1.0],
                time_s: vec![0.0],
                cycles_gear1: vec![0.0],
                time_above_s: 0.0,
            },
        };
        let bearing = BearingFatigue {
            name: "b".into(),
            speed_rpm: 60.0 * rev / counted_s,
            equivalent_load_n: p,
            revolutions: rev,
            l10_mrev: l10,
            l10_h: 0.0,
            damage: rev / (1e6 * l10),
            rating_c_n: c_n,
            life_exponent: 3.0,
            max_radial_n: p,
            max_axial_n: 0.0,
        };
        CaseResult {
            format: LIFETIME_FORMAT,
            case: Case {
                id: id.into(),
                wind_m_s: 10.0,
                seed: 1,
                probability,
            },
            spec,
            mean_torque_n_m: 1.0,
            fatigue: RunFatigue {
                counted_s,
                rpm: 10.0,
                meshes: vec![mesh],
                bearings: vec![bearing],
                unrated_bearings: vec![],
            },
            key: RunKey {
                format_version: 1,
                description_sha256: String::new(),
                excitation: String::new(),
                duration_s: counted_s,
                skip_s: 0.0,
                dt_s: 1e-4,
                output_every: 1,
                seed: 1,
                mean_wind_m_s: 10.0,
            },
            fingerprint: String::new(),
        }
    }

    #[test]
    fn merge_scales_each_case_to_its_share_of_the_life() {
        let life = SECONDS_PER_YEAR;
        let a = case("a", 0.25, 10.0, 1e-9, 100.0, 2e5);
        let b = case("b", 0.5, 20.0, 4e-9, 400.0, 1e5);
        let r = merge(&[a, b]).unwrap();
        let expect = 1e-9 * 0.25 * life / 10.0 + 4e-9 * 0.5 * life / 20.0;
        assert!((r.meshes[0].pitting_damage[0] / expect - 1.0).abs() < 1e-12);
        assert!((r.operating_fraction - 0.75).abs() < 1e-15);
        // bearing: P_eq of the pooled history (Σ N P³ / Σ N)^(1/3)
        let (na, nb) = (100.0 * 0.25 * life / 10.0, 400.0 * 0.5 * life / 20.0);
        let p = ((na * 2e5f64.powi(3) + nb * 1e5f64.powi(3)) / (na + nb)).cbrt();
        assert!((r.bearings[0].equivalent_load_n / p - 1.0).abs() < 1e-12);
        // DEL m = 3: Σ sums / operating seconds, sums 8 per counted second
        let del = r.meshes[0].del_n["m3"];
        assert!((del / 2.0 - 1.0).abs() < 1e-12, "{del}");
        let comps = r.components();
        assert_eq!(comps[0].component, "s1.sun flank (planet side)");
        assert_eq!(comps[1].component, "s1.planet1 flank (sun side)");
    }

    #[test]
    fn cases_cover_every_bin_and_seed_once() {
        let spec = LifetimeSpec {
            bins: WindBins::weibull(&[6.0, 10.0, 14.0], 4.0, 9.59, 2.0).unwrap(),
            seeds: 3,
            first_seed: 7,
            design_life_years: 20.0,
        };
        let cases = spec.cases();
        assert_eq!(cases.len(), 9);
        let total: f64 = cases.iter().map(|c| c.probability).sum();
        let bins: f64 = spec.bins.probabilities.iter().sum();
        assert!((total - bins).abs() < 1e-15);
        assert_eq!(cases[4].id, "v10_s8");
    }
}
