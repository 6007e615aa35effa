//! Time-domain simulation of the drive train (paper Eq. 13,
//! `M ü + C u̇ + K(t) u = F(t)`) under any combination of the paper's
//! excitations, by Newmark average acceleration (docs/theory/time-integration.md §1) with the
//! low-rank mesh update (docs/theory/time-integration.md §6).
//!
//! # Excitations
//! * `tvms`: `k_m(t) = c′L(τ_m(t))` with the gear angles advancing at the
//!   nominal speeds (mesh phasing, docs/theory/gear-mesh.md §5); off, `k_m = k̄_m`.
//! * `wt`: harmonic-superposition turbulence (Dryden by default, docs/theory/wind-loads.md §1) in
//!   the free wind; torque from the fixed-speed power curve.
//! * `ws`, `ts`: wind shear and tower shadow (Dolan–Lehn, docs/theory/wind-loads.md §4–§5) through the
//!   linearized Eq. 17.
//! * `pitch`, `surge`, `heave`: prescribed platform motion: the base
//!   excitation `−M R g̈` (docs/theory/platform.md §3) and, for pitch and surge, the relative wind.
//!
//! The mean aerodynamic torque at the mean wind always acts on the rotor
//! node (so that the meshes carry load and TVMS has a static deflection to
//! modulate, docs/theory/drivetrain.md §5); the run starts from the static solution under it.
//!
//! # Systems
//! * Reduced model: modal form. The mass-normalised modes of the reduced
//!   `(K̄, M)` diagonalise the constant part (Rayleigh damping is diagonal
//!   there); the mesh variations `(k_m − k̄_m) β_m β_mᵀ`, `β_m = Φᵀα_m`, go
//!   through the Woodbury update, and the loads are applied directly in modal
//!   coordinates (`Φᵀ e_rotor T(t)` and `Φᵀ M R g̈(t)`): O(n·m) per step.
//! * Full model: sparse `M, C, K̄` factored once (faer Cholesky) and the same
//!   Woodbury update: two sparse triangular solves per step.
//!
//! Outputs are the 6 DOFs of every gear node (relative to the moving
//! nacelle) and every mesh force `k_m(t) α_mᵀu` (N), sampled every
//! `output_every` steps.

use faer::Mat;
use fe_core::{CscMatrix, ExcitationContext};
use newmark::{
    DenseBase, InitialState, LowRankSystem, ModalDamping, ModalSystem, NewmarkIntegrator,
    RankOneTerm, Rayleigh, RunOptions, SparseBase, TimeFn,
};
use platform::{BaseExcitation, Harmonic, PlatformMotion, RelativeWind};
use serde::Serialize;
use wind_loads::{AeroTorque, FnWind, Spectrum, Turbine, Turbulence, TurbulenceParams};

use crate::config::{DampingConfig, ModelConfig};
use crate::error::DrivetrainError;
use crate::model::{DOF_NAMES, Drivetrain, LinearModel, ModelKind};
use crate::openfast::{DriveExcitation, DriveLoads, OpenFastDrive};

type Res<T> = Result<T, DrivetrainError>;

/// The excitation sources of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct ExcitationSet {
    /// Time-varying mesh stiffness.
    pub tvms: bool,
    /// Wind turbulence.
    pub wt: bool,
    /// Wind shear.
    pub ws: bool,
    /// Tower shadow.
    pub ts: bool,
    /// Platform pitch.
    pub pitch: bool,
    /// Platform surge.
    pub surge: bool,
    /// Platform heave.
    pub heave: bool,
}

impl ExcitationSet {
    /// Every source.
    pub const ALL: ExcitationSet = ExcitationSet {
        tvms: true,
        wt: true,
        ws: true,
        ts: true,
        pitch: true,
        surge: true,
        heave: true,
    };

    /// The short names, in canonical order.
    pub const NAMES: [&'static str; 7] = ["tvms", "wt", "ws", "ts", "pitch", "surge", "heave"];

    /// Parse `tvms,wt,ws,ts,pitch,surge,heave` (any subset) or `all`.
    pub fn parse(s: &str) -> Res<Self> {
        let mut e = ExcitationSet::default();
        for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            match part {
                "all" => e = Self::ALL,
                "tvms" => e.tvms = true,
                "wt" => e.wt = true,
                "ws" => e.ws = true,
                "ts" => e.ts = true,
                "pitch" => e.pitch = true,
                "surge" => e.surge = true,
                "heave" => e.heave = true,
                other => {
                    return Err(DrivetrainError::Config(format!(
                        "unknown excitation `{other}`: expected any of {} or all",
                        Self::NAMES.join(",")
                    )));
                }
            }
        }
        if s.split(',').all(|p| p.trim().is_empty()) {
            return Err(DrivetrainError::Config(format!(
                "--excitation is empty: expected any of {} or all",
                Self::NAMES.join(",")
            )));
        }
        Ok(e)
    }

    /// The active names joined by commas (`none` when empty).
    pub fn label(&self) -> String {
        let on = [
            self.tvms, self.wt, self.ws, self.ts, self.pitch, self.surge, self.heave,
        ];
        let v: Vec<&str> = Self::NAMES
            .iter()
            .zip(on)
            .filter(|(_, o)| *o)
            .map(|(n, _)| *n)
            .collect();
        if v.is_empty() {
            "none".into()
        } else {
            v.join(",")
        }
    }
}

/// Options of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimOptions {
    /// Sources.
    pub excitation: ExcitationSet,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// Rotor speed (rpm).
    pub rpm: f64,
    /// Turbulence seed (overrides the description's).
    pub seed: u64,
    /// Mean free wind speed (m/s), default the description's
    /// `turbine.mean_wind_m_s`.
    pub mean_wind_m_s: f64,
    /// Output every n-th step.
    pub output_every: usize,
    /// Start-up transient skipped in the amplitudes (s).
    pub skip_s: f64,
    /// Loads, speed and platform motion from an OpenFAST output window
    /// instead of the analytic excitations (`simulate --openfast`); the
    /// rotor speed `rpm` is then the window's mean.
    #[serde(skip)]
    pub openfast: Option<std::sync::Arc<OpenFastDrive>>,
    /// Tooth-contact law of the meshes (default linear, the paper's).
    pub tooth_contact: ToothContact,
    /// Modal truncation of reduced-model runs: keep the system modes below
    /// this multiple of the run's highest mesh frequency (at its fastest
    /// speed), plus static-correction modes of the loads and mesh directions
    /// for the dropped ones (docs/theory/time-integration.md §12); `None`
    /// keeps every mode. Dimensionless.
    pub modal_cutoff: Option<f64>,
    /// Time-integration scheme, the description's `simulation.integrator`
    /// (a [`crate::fingerprint::RunKey`] sees it through the description
    /// only).
    pub integrator: crate::config::IntegratorConfig,
}

impl SimOptions {
    /// The description's defaults at its rated speed.
    pub fn from_config(c: &ModelConfig, excitation: ExcitationSet) -> Self {
        SimOptions {
            excitation,
            duration_s: c.simulation.duration_s,
            dt_s: c.simulation.dt_s,
            rpm: c.turbine.rated_rotor_speed_rpm,
            seed: c.excitations.turbulence.seed,
            mean_wind_m_s: c.turbine.mean_wind_m_s,
            output_every: c.simulation.output_every,
            skip_s: c.simulation.skip_s,
            openfast: None,
            tooth_contact: ToothContact::Linear,
            modal_cutoff: c.simulation.modal_cutoff,
            integrator: c.simulation.integrator,
        }
    }

    /// The fastest rotor speed of the run (rpm): the OpenFAST window's
    /// largest, else the run's speed.
    pub fn fastest_rpm(&self) -> f64 {
        match &self.openfast {
            Some(d) => d.speed_range_rpm().1.max(self.rpm),
            None => self.rpm,
        }
    }

    /// The highest mesh frequency of the run (Hz), at
    /// [`SimOptions::fastest_rpm`].
    pub fn highest_mesh_hz(&self, gb: &crate::topology::Gearbox) -> f64 {
        gb.mesh_frequencies_hz(self.fastest_rpm())
            .into_iter()
            .fold(0.0, f64::max)
    }

    /// The modal truncation's cut-off (Hz): [`SimOptions::modal_cutoff`]
    /// times [`SimOptions::highest_mesh_hz`].
    pub fn cutoff_hz(&self, gb: &crate::topology::Gearbox) -> Option<f64> {
        self.modal_cutoff.map(|c| c * self.highest_mesh_hz(gb))
    }

    /// Drive the run by the OpenFAST window `d`: its duration and mean
    /// speed, the mesh stiffness variation kept (the only analytic source
    /// that OpenFAST's loads do not hold).
    pub fn with_openfast(mut self, d: OpenFastDrive) -> Self {
        self.duration_s = d.duration_s;
        self.rpm = d.mean_rpm();
        self.excitation = ExcitationSet {
            tvms: self.excitation.tvms,
            ..ExcitationSet::default()
        };
        if self.skip_s >= self.duration_s {
            self.skip_s = 0.2 * self.duration_s;
        }
        self.openfast = Some(std::sync::Arc::new(d));
        self
    }

    /// Minimum steps per period of the fastest mesh frequency.
    pub const MIN_STEPS_PER_MESH_PERIOD: f64 = 10.0;

    /// Check the options against the model before computing, see
    /// [`SimOptions::validate_with`].
    pub fn validate(&self, dt: &Drivetrain) -> Res<()> {
        if self.openfast.is_none() {
            check_mean_wind(&dt.config, self.mean_wind_m_s)?;
        }
        self.validate_with(&dt.gearbox)
    }

    /// Check the options against the gear train (no model needed): the
    /// duration and step within [`crate::checks::MAX_DURATION_S`] and
    /// [`crate::checks::DT_RANGE_S`], the step resolving the fastest mesh
    /// frequency with at least [`SimOptions::MIN_STEPS_PER_MESH_PERIOD`]
    /// steps (docs/theory/time-integration.md §8), the skipped transient shorter than the run.
    /// Messages use the command-line names.
    pub fn validate_with(&self, gb: &crate::topology::Gearbox) -> Res<()> {
        use crate::checks::{DT_RANGE_S, MAX_DURATION_S, short, within};
        let bad = |m: String| Err(DrivetrainError::Config(m));
        let c = |r: Result<(), String>| r.map_err(DrivetrainError::Config);
        c(crate::checks::positive(
            "--duration",
            self.duration_s,
            MAX_DURATION_S,
        ))?;
        c(within("--dt", self.dt_s, DT_RANGE_S.0, DT_RANGE_S.1))?;
        c(crate::checks::positive("--rpm", self.rpm, 1000.0))?;
        c(crate::checks::positive("--wind", self.mean_wind_m_s, 100.0))?;
        if self.output_every == 0 {
            return bad("output_every must be ≥ 1".into());
        }
        if !(self.skip_s >= 0.0 && self.skip_s < self.duration_s) {
            return bad(format!(
                "the skipped start-up transient ({} s) must be shorter than the run ({} s)",
                short(self.skip_s),
                short(self.duration_s)
            ));
        }
        self.validate_openfast()?;
        if let Some(v) = self.modal_cutoff {
            c(crate::checks::positive(
                "--modal-cutoff",
                v,
                MAX_MODAL_CUTOFF,
            ))?;
        }
        let fastest = self.fastest_rpm();
        let fmax = self.highest_mesh_hz(gb);
        let spp = 1.0 / (fmax * self.dt_s);
        if !(spp >= Self::MIN_STEPS_PER_MESH_PERIOD) {
            let need = 1.0 / (Self::MIN_STEPS_PER_MESH_PERIOD * fmax);
            return bad(format!(
                "time step {} s is too coarse: {spp:.1} steps per period of the {fmax:.2} Hz mesh \
                 frequency at {} rpm (at least {} needed; use --dt {} or smaller)",
                short(self.dt_s),
                short(fastest),
                Self::MIN_STEPS_PER_MESH_PERIOD,
                short(round_down_2(need))
            ));
        }
        Ok(())
    }
}

impl SimOptions {
    /// An OpenFAST-driven run takes no analytic wind or platform source
    /// (OpenFAST's loads hold them), and its rotor speed must stay positive.
    fn validate_openfast(&self) -> Res<()> {
        let Some(d) = &self.openfast else {
            return Ok(());
        };
        let e = &self.excitation;
        if e.wt || e.ws || e.ts || e.pitch || e.surge || e.heave {
            return Err(DrivetrainError::Config(format!(
                "--excitation {}: with --openfast the wind and platform loads come from the file; \
                 only tvms may be chosen",
                e.label()
            )));
        }
        let (lo, _) = d.speed_range_rpm();
        if !(lo > 0.0) {
            return Err(DrivetrainError::Config(format!(
                "{}: the rotor speed falls to {lo:.3} rpm in the window; runs need a turning rotor \
                 (start-up and stops are not modelled)",
                d.file.display()
            )));
        }
        Ok(())
    }
}

/// A modal cut-off as written on a command line or in Python: a number (a
/// multiple of the highest mesh frequency) or `none` (every mode).
pub fn parse_modal_cutoff(s: &str) -> Res<Option<f64>> {
    match s.trim() {
        "none" => Ok(None),
        v => v.parse::<f64>().map(Some).map_err(|_| {
            DrivetrainError::Config(format!(
                "modal cut-off `{v}`: give a number (a multiple of the highest mesh frequency) or none"
            ))
        }),
    }
}

/// Largest [`SimOptions::modal_cutoff`] accepted (a cut-off a thousand
/// times the mesh frequency keeps every mode of any model).
pub const MAX_MODAL_CUTOFF: f64 = 1000.0;

/// The mean wind `v` (m/s) within the turbine's operating range
/// (cut-in to cut-out); outside it the turbine idles and no run is made.
pub fn check_mean_wind(c: &ModelConfig, v: f64) -> Res<()> {
    let t = &c.turbine;
    if v >= t.cut_in_m_s && v <= t.cut_out_m_s {
        Ok(())
    } else {
        Err(DrivetrainError::Config(format!(
            "--wind {}: outside the operating range {}–{} m/s (cut-in to cut-out)",
            crate::checks::short(v),
            crate::checks::short(t.cut_in_m_s),
            crate::checks::short(t.cut_out_m_s)
        )))
    }
}

/// `v` rounded down to two significant digits (a suggested step that
/// passes the check it is suggested for).
fn round_down_2(v: f64) -> f64 {
    if !(v > 0.0 && v.is_finite()) {
        return v;
    }
    let e = 10f64.powi(v.log10().floor() as i32 - 1);
    (v / e).floor() * e
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Model simulated.
    pub kind: ModelKind,
    /// Model coordinates.
    pub dofs: usize,
    /// Output sample interval (s).
    pub dt_out: f64,
    /// Output times (s).
    pub times: Vec<f64>,
    /// The rotor's reference angle at the output times (rad): `Ω t`, or
    /// OpenFAST's rotor angle; the reference of the order spectra.
    pub rotor_angle_rad: Vec<f64>,
    /// Channel names (`gear4.theta_z`, `mesh.gear1-gear2.force`, …).
    pub names: Vec<String>,
    /// `channels[c][k]`.
    pub channels: Vec<Vec<f64>>,
    /// Steps taken.
    pub steps: usize,
    /// Wall time of the integration including channel evaluation (s).
    pub seconds: f64,
    /// Mean aerodynamic torque (N·m).
    pub mean_torque_n_m: f64,
    /// Warnings.
    pub warnings: Vec<String>,
    /// The reference channel ([`Drivetrain::reference_channel`]).
    pub reference_channel: String,
    /// Every stage's mesh frequency at the run's speed (name, Hz).
    pub mesh_frequencies_hz: Vec<(String, f64)>,
    /// What an OpenFAST-driven run took from its file, and how well the
    /// model followed OpenFAST's speed.
    pub openfast: Option<OpenFastReport>,
    /// With a one-sided tooth contact: per mesh force channel, the steps
    /// at which its teeth separated (empty with linear contact).
    pub separation_events: Vec<(String, usize)>,
    /// The modal truncation of the run (reduced runs with a cut-off).
    pub truncation: Option<TruncationReport>,
    /// Per sliced mesh its face load factor (empty without slicing).
    pub face_load: Vec<FaceLoadReport>,
}

/// The load distribution over the face of a sliced mesh
/// (docs/theory/gear-mesh.md §14).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaceLoadReport {
    /// The mesh's total force channel.
    pub channel: String,
    /// Slices along the face.
    pub slices: usize,
    /// Face width (m).
    pub face_width_m: f64,
    /// `K_Hβ` (–) of the time-mean slice forces after the transient: the
    /// largest line load at the slices' Gauss points over the mean; `None`
    /// when the mean force is not compressive.
    pub face_load_factor: Option<f64>,
    /// The largest `K_Hβ` (–) of any output sample after the transient.
    pub max_face_load_factor: Option<f64>,
}

/// What a run's modal truncation kept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TruncationReport {
    /// Cut-off frequency (Hz).
    pub cutoff_hz: f64,
    /// System modes kept (below the cut-off).
    pub kept_modes: usize,
    /// Static-correction modes added for the dropped ones.
    pub residual_modes: usize,
    /// Coordinates of the untruncated modal form.
    pub model_coordinates: usize,
}

/// The OpenFAST part of a run's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpenFastReport {
    /// The file.
    pub file: String,
    /// Channels used.
    pub channels_used: Vec<String>,
    /// File time of the run's start (s).
    pub start_s: f64,
    /// RMS of the model rotor's speed relative to OpenFAST's (rpm), after
    /// the skipped transient: the speed-tracking error.
    pub speed_tracking_rms_rpm: f64,
    /// Largest of it (rpm).
    pub speed_tracking_max_rpm: f64,
    /// Mean shaft torque of the window (N·m).
    pub mean_rotor_torque_n_m: f64,
    /// Rotor speed range of the window (rpm).
    pub rotor_speed_range_rpm: (f64, f64),
    /// The file's gearbox ratio (`GenSpeed / RotSpeed`), if present.
    pub file_gearbox_ratio: Option<f64>,
}

impl SimResult {
    /// Index of the first output sample at or after `skip_s` (s), the end of
    /// the skipped start-up transient (1e-9 tolerance for grid times).
    pub fn first_after(&self, skip_s: f64) -> usize {
        ((skip_s / self.dt_out) - 1e-9).ceil().max(0.0) as usize
    }

    /// The samples of a channel by name.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.channels[i].as_slice())
    }
}

/// A linear output functional `y = w·x` of the integrator's state
/// (sparse (index, weight) pairs), optionally scaled by a mesh stiffness.
struct Output {
    w: Vec<(usize, f64)>,
    /// The mesh term whose force this is (`α_iᵀ u · w_i k_m(t)`, through
    /// the contact law).
    mesh: Option<usize>,
    /// A mesh's total force: the sum of these channels (its slices, which
    /// come before it).
    sum: Vec<usize>,
}

impl Output {
    /// A channel read off the state by the row `w`.
    fn plain(w: Vec<(usize, f64)>) -> Self {
        Output {
            w,
            mesh: None,
            sum: Vec::new(),
        }
    }
}

fn turbine(c: &ModelConfig, rpm: f64) -> Turbine {
    let t = &c.turbine;
    let mut tb = Turbine::paper_1p5mw();
    tb.rotor.radius_m = t.blade_radius_m;
    tb.rotor.hub_height_m = t.hub_height_m;
    tb.rotor.tower_radius_m = t.tower_radius_m;
    tb.rotor.overhang_m = t.overhang_m;
    tb.rotor.shear_exponent = t.wind_shear_exponent;
    tb.rotor.blades = t.blades;
    tb.rotor_speed_rpm = rpm;
    tb.rated_wind_m_s = t.rated_wind_speed_m_s;
    tb.cut_in_m_s = t.cut_in_m_s;
    tb.cut_out_m_s = t.cut_out_m_s;
    tb.rated_power_w = t.rated_power_w;
    tb
}

/// The platform motion of the active sources.
pub fn platform_motion(c: &ModelConfig, e: &ExcitationSet) -> PlatformMotion {
    let p = &c.excitations.platform;
    let mut m = PlatformMotion::none();
    if e.pitch {
        m = m.with(Harmonic::pitch_deg(p.pitch_deg, p.pitch_hz));
    }
    if e.surge {
        m = m.with(Harmonic::surge(p.surge_m, p.surge_hz));
    }
    if e.heave {
        m = m.with(Harmonic::heave(p.heave_m, p.heave_hz));
    }
    m
}

/// The aerodynamic torque model of the active sources (and its mean torque).
pub fn aero_torque(c: &ModelConfig, o: &SimOptions) -> Res<(AeroTorque, f64)> {
    let werr = |e: wind_loads::WindError| DrivetrainError::Config(format!("wind: {e}"));
    let tb = turbine(c, o.rpm);
    let v0 = o.mean_wind_m_s;
    let mean = tb.steady_torque(v0).map_err(werr)?;
    let base = AeroTorque::new(tb).map_err(werr)?;
    let e = &o.excitation;
    let mut a = if e.wt {
        let tc = &c.excitations.turbulence;
        let params = TurbulenceParams {
            mean_speed_m_s: v0,
            spectrum: match tc.spectrum.as_str() {
                "von-karman" => Spectrum::VonKarman,
                "kaimal" => Spectrum::Kaimal,
                _ => Spectrum::Dryden,
            },
            intensity: tc.intensity,
            length_scale_m: tc.length_scale_m,
            f_min_hz: tc.f_min_hz,
            f_max_hz: tc.f_max_hz,
            n_harmonics: tc.harmonics,
            seed: o.seed,
            ..TurbulenceParams::default()
        };
        base.with_wind(Turbulence::new(params).map_err(werr)?)
    } else {
        base.with_constant_wind(v0).map_err(werr)?
    };
    if e.pitch || e.surge || e.heave {
        // the hub's downwind velocity (pitch, surge) and its height in the
        // sheared wind (heave), docs/theory/platform.md §2
        let rw = RelativeWind::new(platform_motion(c, e), c.turbine.hub_height_m)
            .map_err(|e| DrivetrainError::Config(format!("platform: {e}")))?;
        let alpha = c.turbine.wind_shear_exponent;
        a = a.with_disturbance(FnWind(move |t| {
            let dv = rw.disturbance(t);
            let shear = rw.shear_disturbance(t, v0, alpha);
            dv.and_then(|d| shear.map(|s| d + s)).unwrap_or(f64::NAN)
        }));
    }
    let a = a
        .with_shear(e.ws)
        .with_shadow(e.ts)
        .with_model(c.turbine.torque_model.model(v0))
        .map_err(werr)?;
    Ok((a, mean))
}

/// Run a simulation of `model` (built from `dt`). `progress(fraction)` is
/// called about every 1 % of the steps.
pub fn simulate(
    dt: &Drivetrain,
    model: &LinearModel,
    o: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Res<SimResult> {
    let modal = model.kind == ModelKind::Reduced;
    simulate_in(dt, model, o, modal, progress)
}

/// [`simulate`] in modal coordinates (`modal`, reduced models) or in the
/// model's own coordinates (sparse).
fn simulate_in(
    dt: &Drivetrain,
    model: &LinearModel,
    o: &SimOptions,
    modal: bool,
    progress: &mut dyn FnMut(f64),
) -> Res<SimResult> {
    o.validate(dt)?;
    let mut setup = Setup::new(dt, model, o)?;
    let (names, outs) = output_channels(dt, model, setup.drive.as_ref());
    let t_start = std::time::Instant::now();
    let ((mut system, u0, rows), truncation) = match modal {
        true => modal_system(&mut setup, model, &outs)?,
        false => (sparse_system(&mut setup, model, &outs)?, None),
    };
    let steps = (o.duration_s / o.dt_s).round() as usize;
    let mut rec = Recorder::new(&setup, outs, rows, system.n(), steps / o.output_every + 1);
    let mut warnings = integrate(system.as_mut(), &setup, u0, steps, &mut rec, progress)?;
    warnings.extend(system.contact_warning());
    let separation_events = match o.tooth_contact {
        ToothContact::Linear => Vec::new(),
        _ => separation_counts(dt, &model.mesh_terms, &system.separation_events()),
    };
    let face_load = face_load_reports(dt, &names, &rec.channels, &rec.times, o.skip_s);
    let (mut names, mut channels) = (names, rec.channels);
    add_radial_forces(dt, &mut names, &mut channels);
    let dt_out = o.dt_s * o.output_every as f64;
    let openfast = match (&o.openfast, &setup.drive) {
        (Some(d), Some(l)) => {
            warnings.extend(l.warnings.iter().cloned());
            Some(openfast_report(d, &names, &channels, dt_out, o.skip_s))
        }
        _ => None,
    };
    Ok(SimResult {
        kind: model.kind,
        dofs: system.n(),
        dt_out,
        rotor_angle_rad: rec.times.iter().map(|t| setup.angle.at(*t)).collect(),
        times: rec.times,
        names,
        channels,
        steps,
        seconds: t_start.elapsed().as_secs_f64(),
        mean_torque_n_m: setup.t0,
        warnings,
        reference_channel: dt.reference_channel(),
        mesh_frequencies_hz: dt
            .mesh_frequency_names()
            .into_iter()
            .zip(dt.gearbox.mesh_frequencies_hz(o.rpm))
            .collect(),
        openfast,
        separation_events,
        truncation,
        face_load,
    })
}

/// Per mesh force channel its separation events: a mesh's own, or for a
/// sliced mesh each slice's and their sum on the mesh's total.
fn separation_counts(
    dt: &Drivetrain,
    terms: &[crate::model::MeshTerm],
    events: &[usize],
) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (m, info) in dt.mesh_info.iter().enumerate() {
        let mine: Vec<(usize, usize)> = terms
            .iter()
            .zip(events)
            .filter(|(t, _)| t.mesh == m)
            .map(|(t, &n)| (t.slice, n))
            .collect();
        if mine.len() > 1 {
            for &(i, n) in &mine {
                out.push((format!("mesh.{}.slice{}.force", info.name, i + 1), n));
            }
        }
        let total = mine.iter().map(|p| p.1).sum();
        out.push((format!("mesh.{}.force", info.name), total));
    }
    out
}

/// The face load factor of every sliced mesh (docs/theory/gear-mesh.md
/// §14), from its slice channels at the output `times` (s) from `skip_s`
/// on (all samples when the run is shorter): `K_Hβ` of the time-mean
/// slice forces and the largest `K_Hβ` of any output sample.
fn face_load_reports(
    dt: &Drivetrain,
    names: &[String],
    channels: &[Vec<f64>],
    times: &[f64],
    skip_s: f64,
) -> Vec<FaceLoadReport> {
    let from = times.iter().position(|t| *t >= skip_s).unwrap_or(0);
    let len = times.len();
    let mut out = Vec::new();
    for info in dt.mesh_info.iter().filter(|i| i.slices.len() > 1) {
        let cols: Vec<&Vec<f64>> = (1..=info.slices.len())
            .filter_map(|i| {
                let n = format!("mesh.{}.slice{i}.force", info.name);
                names.iter().position(|x| *x == n).map(|c| &channels[c])
            })
            .collect();
        if cols.len() != info.slices.len() || from >= len {
            continue;
        }
        let mean: Vec<f64> = cols
            .iter()
            .map(|c| c[from..].iter().sum::<f64>() / (len - from) as f64)
            .collect();
        let at_mean = gear_mesh::face_load_factor(&info.slices, &mean);
        let peak = (from..len)
            .filter_map(|k| {
                let f: Vec<f64> = cols.iter().map(|c| c[k]).collect();
                gear_mesh::face_load_factor(&info.slices, &f)
            })
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        out.push(FaceLoadReport {
            channel: format!("mesh.{}.force", info.name),
            slices: info.slices.len(),
            face_width_m: info.face_width_m,
            face_load_factor: at_mean,
            max_face_load_factor: peak,
        });
    }
    out
}

/// Channel of the rotor's θz relative to OpenFAST's rotor (OpenFAST runs).
pub const ROTOR_CHANNEL: &str = "rotor.theta_z";
/// Channel of the generator's θz relative to OpenFAST's rotor turned by
/// the gearbox ratio (OpenFAST runs).
pub const GENERATOR_CHANNEL: &str = "generator.theta_z";

/// The speed-tracking error of an OpenFAST run: the model rotor's speed
/// relative to OpenFAST's, by central differences of [`ROTOR_CHANNEL`]
/// (rpm), after the skipped transient.
fn openfast_report(
    d: &OpenFastDrive,
    names: &[String],
    channels: &[Vec<f64>],
    dt_out: f64,
    skip_s: f64,
) -> OpenFastReport {
    let to_rpm = 60.0 / std::f64::consts::TAU;
    let rel: Vec<f64> = names
        .iter()
        .position(|n| n == ROTOR_CHANNEL)
        .map(|i| {
            let x = &channels[i];
            let first = ((skip_s / dt_out).ceil() as usize).max(1);
            (first..x.len().saturating_sub(1))
                .map(|k| (x[k + 1] - x[k - 1]) / (2.0 * dt_out) * to_rpm)
                .collect()
        })
        .unwrap_or_default();
    let rms = (rel.iter().map(|v| v * v).sum::<f64>() / rel.len().max(1) as f64).sqrt();
    OpenFastReport {
        file: d.file.display().to_string(),
        channels_used: d.channels_used.clone(),
        start_s: d.start_s,
        speed_tracking_rms_rpm: rms,
        speed_tracking_max_rpm: rel.iter().fold(0.0, |m, v| m.max(v.abs())),
        mean_rotor_torque_n_m: d.mean_rotor_torque(),
        rotor_speed_range_rpm: d.speed_range_rpm(),
        file_gearbox_ratio: d.file_ratio,
    }
}

/// The rotor (input body) angle that sets the mesh positions: steady
/// rotation, or OpenFAST's rotor angle.
#[derive(Clone)]
enum RotorAngle {
    /// Angular speed (rad/s), counter-clockwise about +z.
    Steady(f64),
    /// `∫ RotSpeed dt` of the OpenFAST window.
    OpenFast(std::sync::Arc<OpenFastDrive>),
}

impl RotorAngle {
    fn at(&self, t: f64) -> f64 {
        match self {
            RotorAngle::Steady(w) => w * t,
            RotorAngle::OpenFast(d) => d.kinematics.angle(t),
        }
    }
}

/// What every integrator form of a run shares: loads, mesh stiffness,
/// damping law and the channel for excitation errors.
struct Setup<'a> {
    dt: &'a Drivetrain,
    o: &'a SimOptions,
    /// The aerodynamic torque, moved into the load when the system is made
    /// (`None` for an OpenFAST run).
    torque: Option<AeroTorque>,
    /// Mean aerodynamic (OpenFAST: shaft) torque (N·m).
    t0: f64,
    /// Model coordinate of the rotor's θz.
    rotor: usize,
    /// Mass influence `M r_j` of the six platform motions.
    mr: Vec<Vec<f64>>,
    motion: PlatformMotion,
    /// No wind-dependent source: the torque is the mean torque at every step.
    constant_torque: bool,
    rayleigh: Option<Rayleigh>,
    angle: RotorAngle,
    /// The loads of an OpenFAST run in model coordinates.
    drive: Option<DriveLoads>,
    /// The model's mesh terms (face slices; one per mesh without slicing).
    terms: Vec<crate::model::MeshTerm>,
    /// Gravity (`[excitations.gravity]`), if any.
    gravity: Option<platform::Gravity>,
    /// A free or slip generator's constant counter-torque (model
    /// coordinate of its θz, N·m), which holds the rotor's mean torque.
    counter: Option<(usize, f64)>,
}

impl<'a> Setup<'a> {
    fn new(dt: &'a Drivetrain, model: &LinearModel, o: &'a SimOptions) -> Res<Self> {
        let c = &dt.config;
        let rotor = model.coordinate(dt.rotor_node, 5).ok_or_else(|| {
            DrivetrainError::Model("the rotor node's θz is not a model coordinate".into())
        })?;
        let e = &o.excitation;
        let rayleigh = match &c.damping {
            DampingConfig::Rayleigh {
                f1_hz,
                zeta1,
                f2_hz,
                zeta2,
            } => Some(
                Rayleigh::from_two_frequencies_hz(*f1_hz, *zeta1, *f2_hz, *zeta2)
                    .map_err(|e| DrivetrainError::Config(format!("damping: {e}")))?,
            ),
            DampingConfig::Modal { .. } => None,
        };
        let mut s = Setup {
            dt,
            o,
            torque: None,
            t0: 0.0,
            rotor,
            mr: model.mass_influence.clone(),
            motion: platform_motion(c, e),
            constant_torque: !(e.wt || e.ws || e.ts || e.pitch || e.surge || e.heave),
            rayleigh,
            angle: RotorAngle::Steady(2.0 * std::f64::consts::PI * o.rpm / 60.0),
            drive: None,
            terms: model.mesh_terms.clone(),
            gravity: c.excitations.gravity.map(|g| platform::Gravity {
                g_m_s2: g.g_m_s2,
                include_static: g.include_static,
            }),
            counter: None,
        };
        match &o.openfast {
            None => {
                let (torque, t0) = aero_torque(c, o)?;
                s.torque = Some(torque);
                s.t0 = t0;
                s.counter = counter_torque(dt, model, t0)?;
            }
            Some(d) => {
                let l = crate::openfast::drive_loads(dt, model, d)?;
                s.mr = l.mass_influence.clone();
                s.motion = d
                    .motion
                    .clone()
                    .map_or_else(PlatformMotion::none, PlatformMotion::from_series);
                s.t0 = d.mean_rotor_torque();
                s.angle = RotorAngle::OpenFast(d.clone());
                s.drive = Some(l);
            }
        }
        Ok(s)
    }

    /// Per mesh term its contact law of the run (`None`: linear), from the
    /// term's share of the mean mesh stiffness.
    fn contact_laws(&self) -> Vec<Option<newmark::ContactLaw>> {
        self.terms
            .iter()
            .map(|t| {
                let k = self.dt.mesh_info[t.mesh].mean_k;
                self.o.tooth_contact.law(t.weight * k)
            })
            .collect()
    }

    /// Mesh stiffness at any time, positions set from the rotor angle.
    fn mesh_k(&self) -> MeshKCache {
        MeshKCache {
            t: f64::NAN,
            meshes: self.dt.meshes.clone(),
            mean: self.dt.mesh_info.iter().map(|m| m.mean_k).collect(),
            tvms: self.o.excitation.tvms,
            angle: self.angle.clone(),
        }
    }

    /// The low-rank terms' stiffness `w_i (k_m(t) − k̄_m)` (zero without
    /// TVMS; `w_i = 1` without slicing).
    fn stiffness_fn(&self) -> TimeFn {
        let mut cache = self.mesh_k();
        let terms = self.terms.clone();
        Box::new(move |t, k: &mut [f64]| {
            if cache.tvms {
                for (ki, term) in k.iter_mut().zip(&terms) {
                    let m = term.mesh;
                    *ki = cache.k(t, m) - cache.mean[m];
                    if term.weight != 1.0 {
                        *ki *= term.weight;
                    }
                }
            }
        })
    }

    /// The static load the run starts from, in model coordinates: the mean
    /// aerodynamic torque on the rotor, or an OpenFAST run's loads at t = 0.
    /// With gravity's static weight, the weight at the platform's rest
    /// attitude `−g M r_y` is added.
    fn initial_load(&self, n: usize) -> Vec<f64> {
        let mut f = match (&self.o.openfast, &self.drive) {
            (Some(d), Some(l)) => crate::openfast::initial_load(d, l, n),
            _ => {
                let mut f = vec![0.0; n];
                f[self.rotor] = self.t0;
                if let Some((g, t)) = self.counter {
                    f[g] += t;
                }
                f
            }
        };
        if let Some(g) = self.gravity.filter(|g| g.include_static) {
            let vertical = platform::PlatformDof::Heave.model_index();
            for (fi, m) in f.iter_mut().zip(&self.mr[vertical]) {
                *fi -= g.g_m_s2 * m;
            }
        }
        f
    }

    /// The platform moves in this run (harmonic motions or a series).
    fn platform_moves(&self) -> bool {
        !(self.motion.harmonics.is_empty() && self.motion.series.is_none())
    }

    /// The run has a base load: platform motion or gravity.
    fn base_loads(&self) -> bool {
        self.platform_moves() || self.gravity.is_some()
    }

    /// Every fixed spatial direction of the run's load in model coordinates
    /// (length `n`): the rotor torque's (or an OpenFAST run's load
    /// directions and turning-frame inertia), and the platform motions' mass
    /// influence when the platform moves or gravity is on.
    fn load_vectors(&self, n: usize) -> Vec<Vec<f64>> {
        let dense = |w: &[(usize, f64)]| dense_vector(w, n);
        let mut out = match &self.drive {
            Some(l) => {
                let mut v: Vec<Vec<f64>> = l.loads.iter().map(|(d, _)| dense(d)).collect();
                v.push(dense(&l.frame));
                v
            }
            None => {
                let mut v = vec![dense(&[(self.rotor, 1.0)])];
                v.extend(self.counter.map(|(g, _)| dense(&[(g, 1.0)])));
                v
            }
        };
        if self.base_loads() {
            out.extend(self.mr.iter().cloned());
        }
        out
    }

    /// The load in integrator coordinates; `project` maps a direction in
    /// model coordinates (sparse) to them.
    fn load(&mut self, project: &dyn Fn(&[(usize, f64)]) -> Vec<f64>) -> Res<newmark::LoadFn> {
        let mr: Vec<Vec<f64>> = self
            .mr
            .iter()
            .map(|v| project(&nonzero_entries(v)))
            .collect();
        let mut sum = fe_core::ExcitationSum::new("drive-train loads");
        match (&self.o.openfast, &self.drive) {
            (Some(d), Some(l)) => sum = sum.with(DriveExcitation::new(d, l, project)),
            _ => {
                let torque = self.torque.take().ok_or_else(|| {
                    DrivetrainError::Model("the load is made once per run".into())
                })?;
                let b_rot = project(&[(self.rotor, 1.0)]);
                sum = sum.with(RotorTorque::new(
                    &torque,
                    &b_rot,
                    self.constant_torque,
                    self.o.duration_s,
                )?);
                if let Some((g, t)) = self.counter {
                    sum = sum.with(ConstantLoad(project(&[(g, t)])));
                }
            }
        }
        if self.base_loads() {
            let base = BaseExcitation::from_mass_influence(mr, self.motion.clone())
                .map_err(|e| DrivetrainError::Config(format!("platform: {e}")))?
                .with_gravity(self.gravity);
            sum = sum.with(base);
        }
        Ok(newmark::excitation_load(sum))
    }
}

/// The counter-torque (model coordinate of the generator's θz, N·m) of a
/// free or slip generator that balances the rotor's mean torque `t0`
/// (N·m) over the rigid rotation of the train: `t0 + T_g ν = 0` with `ν`
/// the generator shaft's signed speed per rotor revolution. `None` for a
/// spring or locked generator, which hold the torque themselves.
fn counter_torque(dt: &Drivetrain, model: &LinearModel, t0: f64) -> Res<Option<(usize, f64)>> {
    use crate::config::TorsionBoundary;
    if !matches!(
        dt.config.generator.boundary,
        TorsionBoundary::Free | TorsionBoundary::Slip
    ) {
        return Ok(None);
    }
    let g = model.coordinate(dt.generator_node, 5).ok_or_else(|| {
        DrivetrainError::Model("the generator node's θz is not a model coordinate".into())
    })?;
    let nu = dt.gearbox.train.body_speed[dt.gearbox.generator_shaft];
    Ok(Some((g, -t0 / nu)))
}

/// A load constant in time (integrator coordinates, N and N·m).
struct ConstantLoad(Vec<f64>);

impl fe_core::Excitation for ConstantLoad {
    fn add_load(
        &self,
        _ctx: &fe_core::ExcitationContext<'_>,
        load: &mut [f64],
    ) -> fe_core::Result<()> {
        for (l, f) in load.iter_mut().zip(&self.0) {
            *l += f;
        }
        Ok(())
    }

    fn name(&self) -> &str {
        "generator counter-torque"
    }
}

/// The force channels of the meshes: `mesh.<name>.force` per mesh, and
/// for a sliced mesh first `mesh.<name>.slice<i>.force` per slice
/// (1 = the upwind end, lowest axial offset) with the total after them.
fn mesh_channels(
    dt: &Drivetrain,
    model: &LinearModel,
    names: &mut Vec<String>,
    outs: &mut Vec<Output>,
) {
    for (m, info) in dt.mesh_info.iter().enumerate() {
        let terms: Vec<usize> = (0..model.mesh_terms.len())
            .filter(|&t| model.mesh_terms[t].mesh == m)
            .collect();
        let term_output = |t: usize| Output {
            w: model.mesh_alpha[t].clone(),
            mesh: Some(t),
            sum: Vec::new(),
        };
        if let [t] = terms[..] {
            names.push(format!("mesh.{}.force", info.name));
            outs.push(term_output(t));
            continue;
        }
        let first = outs.len();
        for (i, &t) in terms.iter().enumerate() {
            names.push(format!("mesh.{}.slice{}.force", info.name, i + 1));
            outs.push(term_output(t));
        }
        names.push(format!("mesh.{}.force", info.name));
        outs.push(Output {
            w: Vec::new(),
            mesh: None,
            sum: (first..outs.len()).collect(),
        });
    }
}

/// Channel names and their output rows in model coordinates: the six DOFs
/// of every gear node, then every mesh force (`α_mᵀ u · k_m(t)`), every
/// bearing force, and for an OpenFAST run the rotor's and generator's θz
/// (relative to OpenFAST's rotation).
fn output_channels(
    dt: &Drivetrain,
    model: &LinearModel,
    drive: Option<&DriveLoads>,
) -> (Vec<String>, Vec<Output>) {
    let mut names = Vec::new();
    let mut outs: Vec<Output> = Vec::new();
    for nn in dt.named.iter().filter(|n| n.gear) {
        for (d, dn) in DOF_NAMES.iter().enumerate() {
            if let Some(i) = model.coordinate(nn.node, d) {
                names.push(format!("{}.{dn}", nn.name));
                outs.push(Output::plain(vec![(i, 1.0)]));
            }
        }
    }
    mesh_channels(dt, model, &mut names, &mut outs);
    for b in &dt.bearings {
        for (r, axis) in ["x", "y", "z"].iter().enumerate() {
            // F = K (u(node) − u(other)): weights of both nodes' coordinates
            let mut w: Vec<(usize, f64)> = Vec::new();
            let ends = [(Some(b.node), 1.0), (b.other, -1.0)];
            for (node, sign) in ends.iter().filter_map(|&(n, s)| n.map(|n| (n, s))) {
                for d in (0..6).filter(|&d| b.stiffness[r][d] != 0.0) {
                    if let Some(i) = model.coordinate(node, d) {
                        w.push((i, sign * b.stiffness[r][d]));
                    }
                }
            }
            names.push(format!("bearing.{}.force_{axis}", b.name));
            outs.push(Output::plain(w));
        }
    }
    if let Some(l) = drive {
        for (name, i) in [(ROTOR_CHANNEL, l.rotor), (GENERATOR_CHANNEL, l.generator)] {
            names.push(name.into());
            outs.push(Output::plain(vec![(i, 1.0)]));
        }
    }
    (names, outs)
}

/// Append `bearing.<name>.force_radial = hypot(force_x, force_y)` (N) after
/// each bearing's `force_z`.
fn add_radial_forces(dt: &Drivetrain, names: &mut Vec<String>, channels: &mut Vec<Vec<f64>>) {
    for b in &dt.bearings {
        let find = |axis: &str, names: &[String]| {
            let n = format!("bearing.{}.force_{axis}", b.name);
            names.iter().position(|x| *x == n)
        };
        let (Some(ix), Some(iy), Some(iz)) = (find("x", names), find("y", names), find("z", names))
        else {
            continue;
        };
        let radial: Vec<f64> = channels[ix]
            .iter()
            .zip(&channels[iy])
            .map(|(x, y)| x.hypot(*y))
            .collect();
        names.insert(iz + 1, format!("bearing.{}.force_radial", b.name));
        channels.insert(iz + 1, radial);
    }
}

/// A system in integrator coordinates, its initial state and the output rows.
type Built = (Box<dyn RunSystem>, Vec<f64>, Vec<Vec<(usize, f64)>>);

/// A system the run integrates, with its tooth-contact counters.
trait RunSystem: fe_core::SecondOrderSystem {
    /// Per mesh, the steps that ended its tooth contact (empty without
    /// contact laws).
    fn separation_events(&self) -> Vec<usize>;
    /// A warning when some steps ended without a consistent contact state.
    fn contact_warning(&self) -> Option<String>;
    /// Set the contact states from the initial state `x` (no events).
    fn init_contact(&mut self, x: &[f64]) -> Res<()>;
}

impl<B: newmark::ConstantPart> RunSystem for LowRankSystem<B> {
    fn separation_events(&self) -> Vec<usize> {
        LowRankSystem::separation_events(self).to_vec()
    }
    fn contact_warning(&self) -> Option<String> {
        LowRankSystem::contact_warning(self)
    }
    fn init_contact(&mut self, x: &[f64]) -> Res<()> {
        LowRankSystem::init_contact(self, x).map_err(DrivetrainError::Simulation)
    }
}

impl RunSystem for ModalSystem {
    fn separation_events(&self) -> Vec<usize> {
        (**self).separation_events().to_vec()
    }
    fn contact_warning(&self) -> Option<String> {
        (**self).contact_warning()
    }
    fn init_contact(&mut self, x: &[f64]) -> Res<()> {
        ModalSystem::init_contact(self, x).map_err(DrivetrainError::Simulation)
    }
}

/// The tooth-contact law of every mesh: linear (a mesh pulls as it
/// pushes, the paper's model), one-sided, or one-sided with back-flank
/// contact across a backlash (docs/theory/time-integration.md §11,
/// docs/theory/gear-mesh.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(rename_all = "lowercase", tag = "law")]
pub enum ToothContact {
    /// `F = k δ` for any δ (no separation). Default.
    #[default]
    Linear,
    /// `F = k max(δ, 0)`: the teeth separate when the deflection drops
    /// below zero.
    Separation,
    /// As `Separation`, and the back flanks touch at `δ < −b`:
    /// `F = k (δ + b)` there.
    Backlash {
        /// Backlash along the line of action (m).
        backlash_m: f64,
    },
}

impl ToothContact {
    /// Parse `linear`, `separation` or `backlash:<metres>`.
    pub fn parse(s: &str) -> Res<Self> {
        let bad = || {
            DrivetrainError::Config(format!(
                "--tooth-contact {s}: expected linear, separation or backlash:<metres> (e.g. backlash:2e-4)"
            ))
        };
        match s.trim() {
            "linear" => Ok(ToothContact::Linear),
            "separation" => Ok(ToothContact::Separation),
            other => {
                let b = other.strip_prefix("backlash:").ok_or_else(bad)?;
                let b: f64 = b.trim().parse().map_err(|_| bad())?;
                if !(b > 0.0 && b < 0.1) {
                    return Err(bad());
                }
                Ok(ToothContact::Backlash { backlash_m: b })
            }
        }
    }

    /// The contact law of a mesh whose mean stiffness `k_mean` (N/m) is in
    /// the constant part; `None` for linear contact.
    fn law(self, k_mean: f64) -> Option<newmark::ContactLaw> {
        match self {
            ToothContact::Linear => None,
            ToothContact::Separation => Some(newmark::ContactLaw::front(k_mean)),
            ToothContact::Backlash { backlash_m } => {
                Some(newmark::ContactLaw::front(k_mean).with_backlash(backlash_m))
            }
        }
    }
}

/// Put the run's contact laws on `sys` (none for linear contact) and set
/// the states from the initial state `x0`.
fn with_contact<S: RunSystem + 'static>(
    s: &Setup<'_>,
    sys: S,
    add: impl FnOnce(S, Vec<Option<newmark::ContactLaw>>) -> newmark::Result<S>,
    x0: &[f64],
) -> Res<Box<dyn RunSystem>> {
    if s.o.tooth_contact == ToothContact::Linear {
        return Ok(Box::new(sys));
    }
    let mut sys = add(sys, s.contact_laws()).map_err(DrivetrainError::Simulation)?;
    sys.init_contact(x0)?;
    Ok(Box::new(sys))
}

/// The reduced model in modal form, starting from the static deflection
/// under the initial load: a diagonal base (Rayleigh or one ratio, diagonal
/// in the modes) with dense rank-one mesh terms, or, with element damping
/// (bearings, generator), a dense base with the projected damping
/// `ΦᵀC_eΦ + diag(2ζω)` (docs/theory/time-integration.md §7). Cost: one dense
/// symmetric eigen-solve (O(n³), n ≈ 200); per step O(n·m) diagonal, O(n²)
/// dense.
fn modal_system(
    s: &mut Setup<'_>,
    model: &LinearModel,
    outs: &[Output],
) -> Res<(Built, Option<TruncationReport>)> {
    let md = dense(&model.m);
    let modes =
        newmark::dense_modes(&md, &dense(&model.k), None).map_err(DrivetrainError::Simulation)?;
    let (modes, truncation) = truncate(s, model, modes)?;
    let damping = match (&s.dt.config.damping, s.rayleigh) {
        (_, Some(ray)) => ModalDamping::Rayleigh(ray),
        (DampingConfig::Modal { ratio }, None) => ModalDamping::Uniform(*ratio),
        _ => ModalDamping::None,
    };
    let damping = without_rigid_drag(damping, &modes)?;
    let terms = mesh_terms(model)?;
    let project = |w: &[(usize, f64)]| newmark::project(&modes, w);
    let f0 = project(&nonzero_entries(&s.initial_load(model.n())));
    // a rigid-body mode (free or slip generator) carries no static load:
    // the generator's counter-torque balances the rotor's
    let q0: Vec<f64> = f0
        .iter()
        .zip(&modes.lambda)
        .map(|(f, &l)| if l > RIGID_LAMBDA { f / l } else { 0.0 })
        .collect();
    let rows = outs
        .iter()
        .map(|out| nonzero_entries(&project(&out.w)))
        .collect();
    let load = s.load(&project)?;
    let sys = match &model.c_elements {
        None => with_contact(
            s,
            ModalSystem::with_modal_load(md, modes, damping, &terms, s.stiffness_fn(), load)
                .map_err(DrivetrainError::Simulation)?,
            ModalSystem::with_contact,
            &q0,
        )?,
        Some(ce) => with_contact(
            s,
            dense_modal_system(
                &modes,
                &damping,
                ce,
                &model.mesh_alpha,
                s.stiffness_fn(),
                load,
            )?,
            LowRankSystem::with_contact,
            &q0,
        )?,
    };
    Ok(((sys, q0, rows), truncation))
}

/// Eigenvalues (rad²/s²) at or below this are rigid-body modes: below
/// (2π · 0.01 Hz)², far under any elastic drive-train mode and far above
/// the rounding of a rigid mode's eigenvalue (≈ ε λ_max ≈ 1e-5).
const RIGID_LAMBDA: f64 = 3.95e-3;

/// The structural damping of the modes, with no drag on a rigid-body mode:
/// Rayleigh's mass-proportional part gives a rigid rotation the damping
/// `a`, a drag to ground that no structure has (for a free or slip
/// generator the rigid rotation's damping is the generator's own), so with
/// rigid modes present Rayleigh becomes per-mode ratios with those modes
/// at 0; otherwise `damping` is returned unchanged.
fn without_rigid_drag(damping: ModalDamping, modes: &newmark::Modes) -> Res<ModalDamping> {
    if !matches!(damping, ModalDamping::Rayleigh(_))
        || modes.lambda.iter().all(|&l| l > RIGID_LAMBDA)
    {
        return Ok(damping);
    }
    let c = newmark::modal_damping(modes, &damping).map_err(DrivetrainError::Simulation)?;
    let ratios = c
        .iter()
        .zip(&modes.lambda)
        .map(|(c, &l)| {
            if l > RIGID_LAMBDA {
                c / (2.0 * l.sqrt())
            } else {
                0.0
            }
        })
        .collect();
    Ok(ModalDamping::Ratios(ratios))
}

/// The modes a run integrates: all, or with [`SimOptions::modal_cutoff`]
/// those below the cut-off plus static-correction modes for every load
/// direction of the run and every mesh direction (newmark's
/// `Modes::truncated`, docs/theory/time-integration.md §12).
fn truncate(
    s: &Setup<'_>,
    model: &LinearModel,
    modes: newmark::Modes,
) -> Res<(newmark::Modes, Option<TruncationReport>)> {
    let Some(cutoff_hz) = s.o.cutoff_hz(&s.dt.gearbox) else {
        return Ok((modes, None));
    };
    let n = modes.lambda.len();
    let keep = modes
        .count_below((std::f64::consts::TAU * cutoff_hz).powi(2))
        .max(1);
    let mut directions = s.load_vectors(model.n());
    directions.extend(model.mesh_alpha.iter().map(|a| dense_vector(a, model.n())));
    let t = modes
        .truncated(keep, &directions)
        .map_err(DrivetrainError::Simulation)?;
    let report = TruncationReport {
        cutoff_hz,
        kept_modes: keep,
        residual_modes: t.lambda.len() - keep,
        model_coordinates: n,
    };
    Ok((t, Some(report)))
}

/// The modal form with non-proportional damping: `M = I`, `K₀ = Λ`,
/// `C = ΦᵀC_eΦ + diag(c_i)` dense (the element damping couples the modes),
/// the mesh terms `β_m = Φᵀα_m`, over a dense constant part factored once.
fn dense_modal_system(
    modes: &newmark::Modes,
    damping: &ModalDamping,
    ce: &CscMatrix,
    alphas: &[Vec<(usize, f64)>],
    stiffness: TimeFn,
    load: newmark::LoadFn,
) -> Res<LowRankSystem<DenseBase>> {
    let sim = DrivetrainError::Simulation;
    let r = modes.lambda.len();
    let phi = &modes.phi;
    let cd = dense(ce);
    let cphi = &cd * phi;
    let mut cq = phi.transpose() * &cphi;
    let diag = newmark::modal_damping(modes, damping).map_err(sim)?;
    for (i, c) in diag.iter().enumerate() {
        cq[(i, i)] += c;
    }
    // symmetric to rounding: average the two triangles
    let cq = Mat::from_fn(r, r, |i, j| 0.5 * (cq[(i, j)] + cq[(j, i)]));
    let base = DenseBase::new(
        Mat::identity(r, r),
        cq,
        Mat::from_fn(r, r, |i, j| if i == j { modes.lambda[i] } else { 0.0 }),
    )
    .map_err(sim)?;
    let beta = alphas
        .iter()
        .map(|a| RankOneTerm::dense(newmark::project(modes, a)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(sim)?;
    LowRankSystem::with_load(base, beta, stiffness, load).map_err(sim)
}

/// The mesh directions α_m as sparse rank-one terms in model coordinates.
fn mesh_terms(model: &LinearModel) -> Res<Vec<RankOneTerm>> {
    model
        .mesh_alpha
        .iter()
        .map(|a| {
            RankOneTerm::sparse(
                a.iter().map(|x| x.0).collect(),
                a.iter().map(|x| x.1).collect(),
            )
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(DrivetrainError::Simulation)
}

/// The sparse vector `w` (index, value; repeated indices add) as a dense
/// vector of length `n`.
fn dense_vector(w: &[(usize, f64)], n: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    for &(i, x) in w {
        v[i] += x;
    }
    v
}

/// The non-zero entries of `v` as (index, value) pairs.
pub(crate) fn nonzero_entries(v: &[f64]) -> Vec<(usize, f64)> {
    v.iter()
        .enumerate()
        .filter(|(_, x)| **x != 0.0)
        .map(|(i, x)| (i, *x))
        .collect()
}

/// The model in physical coordinates (sparse base with Rayleigh and element
/// damping, sparse rank-one mesh terms), starting from the static
/// deflection under the initial load. Cost: one sparse factorization.
fn sparse_system(s: &mut Setup<'_>, model: &LinearModel, outs: &[Output]) -> Res<Built> {
    if s.counter.is_some() {
        return Err(DrivetrainError::Config(
            "generator.boundary = \"free\" or \"slip\" leaves a rigid rotation, which the \
             sparse (physical-coordinate) form cannot start from a static solve; run the reduced \
             model (its modal form drops the rigid mode from the static start)"
                .into(),
        ));
    }
    let mut cmat = match s.rayleigh {
        Some(ray) => ray
            .sparse(&model.m, &model.k)
            .map_err(|e| DrivetrainError::Model(format!("damping: {e}")))?,
        None => {
            return Err(DrivetrainError::Config(
                "modal damping (damping.kind = \"modal\") is only available for the reduced model; \
                 use Rayleigh damping"
                    .into(),
            ));
        }
    };
    if let Some(ce) = &model.c_elements {
        cmat = add_sparse(&cmat, ce)?;
    }
    let base = SparseBase::new(model.m.clone(), cmat, model.k.clone())
        .map_err(|e| DrivetrainError::Model(format!("system: {e}")))?;
    let terms = mesh_terms(model)?;
    let n = model.n();
    let project = |w: &[(usize, f64)]| dense_vector(w, n);
    let load = s.load(&project)?;
    let sys = LowRankSystem::with_load(base, terms, s.stiffness_fn(), load)
        .map_err(|e| DrivetrainError::Model(format!("system: {e}")))?;
    let u0 = fe_core::linalg::static_solve(&model.k, &s.initial_load(n))?;
    let rows = outs.iter().map(|out| out.w.clone()).collect();
    let sys = with_contact(s, sys, LowRankSystem::with_contact, &u0)?;
    Ok((sys, u0, rows))
}

/// The output channels of a run, evaluated from the state at the output
/// times (dense rows through one faer product, sparse rows directly; mesh
/// forces scaled by `k_m(t)`).
struct Recorder {
    outs: Vec<Output>,
    rows: Vec<Vec<(usize, f64)>>,
    row_mat: Option<Mat<f64>>,
    ybuf: Vec<f64>,
    cache: MeshKCache,
    /// Per mesh term its contact law (none: linear).
    laws: Vec<Option<newmark::ContactLaw>>,
    /// The mesh terms (mesh and share of each).
    terms: Vec<crate::model::MeshTerm>,
    channels: Vec<Vec<f64>>,
    times: Vec<f64>,
}

impl Recorder {
    fn new(
        s: &Setup<'_>,
        outs: Vec<Output>,
        rows: Vec<Vec<(usize, f64)>>,
        nx: usize,
        capacity: usize,
    ) -> Self {
        let dense_rows = rows.iter().map(Vec::len).sum::<usize>() > rows.len() * nx / 4;
        let row_mat = dense_rows.then(|| {
            Mat::from_fn(rows.len(), nx, |i, j| {
                rows[i]
                    .iter()
                    .find(|(k, _)| *k == j)
                    .map_or(0.0, |(_, w)| *w)
            })
        });
        Recorder {
            channels: vec![Vec::with_capacity(capacity); outs.len()],
            times: Vec::with_capacity(capacity),
            ybuf: vec![0.0; rows.len()],
            cache: s.mesh_k(),
            laws: s.contact_laws(),
            terms: s.terms.clone(),
            outs,
            rows,
            row_mat,
        }
    }

    fn record(&mut self, t: f64, x: &[f64]) {
        self.times.push(t);
        match &self.row_mat {
            Some(rm) => {
                let nr = self.rows.len();
                let xr = faer::MatRef::from_column_major_slice(x, x.len(), 1);
                let yr = faer::MatMut::from_column_major_slice_mut(&mut self.ybuf, nr, 1);
                faer::linalg::matmul::matmul(
                    yr,
                    faer::Accum::Replace,
                    rm.as_ref(),
                    xr,
                    1.0,
                    faer::Par::Seq,
                );
            }
            None => {
                for (y, row) in self.ybuf.iter_mut().zip(&self.rows) {
                    *y = row.iter().map(|&(i, w)| w * x[i]).sum();
                }
            }
        }
        for (ci, out) in self.outs.iter().enumerate() {
            let mut y = self.ybuf[ci];
            if let Some(term) = out.mesh {
                let tm = &self.terms[term];
                let mut k = self.cache.k(t, tm.mesh);
                if tm.weight != 1.0 {
                    k *= tm.weight;
                }
                y = match self.laws.get(term).copied().flatten() {
                    Some(law) => law.force(k, y),
                    None => y * k,
                };
            }
            if !out.sum.is_empty() {
                y = out
                    .sum
                    .iter()
                    .filter_map(|&c| self.channels[c].last())
                    .sum();
            }
            self.channels[ci].push(y);
        }
    }
}

/// The run's Newmark-family scheme over `steps` steps in chunks of about 1 %
/// (progress reported after each), recording every `output_every`-th step.
/// Returns the integrator's distinct warnings.
fn integrate(
    system: &mut dyn fe_core::SecondOrderSystem,
    s: &Setup<'_>,
    u0: Vec<f64>,
    steps: usize,
    rec: &mut Recorder,
    progress: &mut dyn FnMut(f64),
) -> Res<Vec<String>> {
    let o = s.o;
    let nx = system.n();
    let mut integ = NewmarkIntegrator::new(o.integrator.scheme())
        .map_err(|e| DrivetrainError::Model(format!("integrator: {e}")))?;
    let chunk = (steps / 100).max(o.output_every);
    let chunk = chunk - chunk % o.output_every;
    let mut state = InitialState {
        t: 0.0,
        u: u0,
        v: vec![0.0; nx],
        a: None,
    };
    rec.record(0.0, &state.u);
    let mut warnings = Vec::new();
    let mut done = 0usize;
    while done < steps {
        let ns = chunk.min(steps - done);
        let opts = RunOptions {
            dt: o.dt_s,
            n_steps: ns,
            decimation: o.output_every,
            store_states: false,
            divergence_limit: 1e6,
            resolve_frequency_hz: None,
            min_steps_per_period: 20.0,
        };
        // outputs at the decimated steps (the driver also reports the chunk's
        // initial state, recorded already)
        let mut first = true;
        let mut ch = vec![newmark::Channel::new("outputs", |t, u, _v, _a| {
            if !first {
                rec.record(t, u);
            }
            first = false;
            0.0
        })];
        let res = newmark::simulate(system, &mut integ, &state, &opts, &mut ch);
        drop(ch);
        let res = res.map_err(DrivetrainError::Simulation)?;
        for w in res.warnings {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
        state = res.final_state.into();
        done += ns;
        progress(done as f64 / steps as f64);
    }
    Ok(warnings)
}

/// Mesh stiffness `k_m(t)` for the force channels, positions set once per
/// output time.
struct MeshKCache {
    t: f64,
    meshes: gear_mesh::train::TrainMeshes,
    mean: Vec<f64>,
    tvms: bool,
    /// The rotor angle that sets the mesh positions.
    angle: RotorAngle,
}

impl MeshKCache {
    fn k(&mut self, t: f64, m: usize) -> f64 {
        if !self.tvms {
            return self.mean[m];
        }
        if self.t != t {
            self.meshes.set_input_angle(self.angle.at(t));
            self.t = t;
        }
        self.meshes
            .element(m)
            .map_or(self.mean[m], |e| e.current_k())
    }
}

/// A sparse matrix as a dense faer matrix.
fn dense(a: &CscMatrix) -> Mat<f64> {
    let d = a.to_dense();
    let n = a.nrows();
    Mat::from_fn(n, a.ncols(), |i, j| d[i + j * n])
}

fn add_sparse(a: &CscMatrix, b: &CscMatrix) -> Res<CscMatrix> {
    let mut t = Vec::with_capacity(a.values().len() + b.values().len());
    for x in [a, b] {
        for j in 0..x.ncols() {
            for p in x.col_ptr()[j]..x.col_ptr()[j + 1] {
                t.push((x.row_idx()[p], j, x.values()[p]));
            }
        }
    }
    Ok(CscMatrix::from_triplets(a.nrows(), a.ncols(), &t)?)
}

/// Interval of the aerodynamic-torque grid (s): the torque (turbulence
/// harmonics ≤ 10 Hz, 3P shear/shadow harmonics, 0.1 Hz platform terms) is
/// evaluated every 0.25 ms and interpolated linearly in between; the
/// interpolation error of a harmonic of frequency f is below
/// `(2π f h)²/8` = 3·10⁻⁴ of its amplitude up to 100 Hz. Evaluating the
/// 100-harmonic turbulence at every 50 µs step would cost more than the
/// whole time step of the reduced model.
pub const TORQUE_STEP_S: f64 = 2.5e-4;

/// The rotor torque `T(t)` along a direction `b` of the integrator's
/// coordinates (the rotor's θz, or its modal projection), sampled on a
/// [`TORQUE_STEP_S`] grid and interpolated linearly: one torque evaluation
/// per grid step instead of one per solve (docs/theory/time-integration.md §8).
struct RotorTorque {
    dir: Vec<(usize, f64)>,
    /// `T(k h)` for `k = 0, 1, …` up to one step past the run (N·m); one
    /// sample when no wind-dependent source acts (the mean torque).
    samples: Vec<f64>,
}

impl RotorTorque {
    /// Sample `torque` on the grid over `[0, duration_s]`. Cost: one torque
    /// evaluation per grid step (`duration / TORQUE_STEP_S + 2`), the
    /// turbulence by its recurrence (`AeroTorque::torques_on_grid`).
    fn new(
        torque: &AeroTorque,
        b: &[f64],
        constant: bool,
        duration_s: f64,
    ) -> fe_core::Result<Self> {
        let n = if constant {
            1
        } else {
            (duration_s / TORQUE_STEP_S).ceil() as usize + 2
        };
        Ok(RotorTorque {
            dir: nonzero_entries(b),
            samples: torque.torques_on_grid(TORQUE_STEP_S, n)?,
        })
    }

    /// `T(t)`, linear between the grid samples (constant past the last).
    fn interpolated(&self, t: f64) -> f64 {
        let last = self.samples.len() - 1;
        let x = (t / TORQUE_STEP_S).max(0.0);
        let k = (x.floor() as usize).min(last);
        if k == last {
            return self.samples[last];
        }
        let w = x - k as f64;
        self.samples[k] + w * (self.samples[k + 1] - self.samples[k])
    }
}

impl fe_core::Excitation for RotorTorque {
    fn add_load(&self, ctx: &ExcitationContext<'_>, load: &mut [f64]) -> fe_core::Result<()> {
        let tq = self.interpolated(ctx.time);
        let n = load.len();
        for &(i, b) in &self.dir {
            *load
                .get_mut(i)
                .ok_or_else(|| fe_core::CoreError::Dimension {
                    context: "rotor torque load vector",
                    expected: i + 1,
                    got: n,
                })? += b * tq;
        }
        Ok(())
    }

    fn name(&self) -> &str {
        "aerodynamic torque"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fe_core::Excitation;

    /// The NREL 5 MW's bearings carry element damping, which couples the
    /// modes: its reduced model runs in modal coordinates over a dense
    /// base (projected damping) and must give what the sparse form in the
    /// model's own coordinates gives for the same equations.
    #[test]
    fn dense_modal_form_equals_the_sparse_form_with_element_damping() {
        let c = crate::config::LoadedConfig::named("nrel-5mw").unwrap();
        let dt = Drivetrain::build(&c).unwrap();
        let model = dt.reduced_model().unwrap();
        assert!(model.c_elements.is_some());
        let mut o =
            SimOptions::from_config(&c.model, ExcitationSet::parse("tvms,ts,pitch").unwrap());
        o.duration_s = 0.3;
        o.skip_s = 0.1;
        let a = simulate_in(&dt, &model, &o, true, &mut |_| {}).unwrap();
        let b = simulate_in(&dt, &model, &o, false, &mut |_| {}).unwrap();
        assert_eq!(a.names, b.names);
        // the same Newmark recursion in two bases: the differences are the
        // eigen-solve's rounding, ε times the spread of the eigenvalues
        // κ = λ_max/λ_min (the low modes' shapes carry the error of the
        // stiff ones); measured worst 5.5e-8 of a channel's range
        let modes = newmark::dense_modes(&dense(&model.m), &dense(&model.k), None).unwrap();
        let (lo, hi) = (modes.lambda[0], modes.lambda[modes.lambda.len() - 1]);
        let tol = f64::EPSILON * hi / lo;
        assert!(tol < 1e-5, "{tol}");
        for (k, (x, y)) in a.channels.iter().zip(&b.channels).enumerate() {
            let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-30);
            let err = x
                .iter()
                .zip(y)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            assert!(
                err <= tol * scale,
                "{}: {err} of {scale} (tol {tol})",
                a.names[k]
            );
        }
    }

    /// Sliced meshes (docs/theory/gear-mesh.md §14) on li2019: the reduced
    /// stiffness gains exactly `k̄ b²/12 γγᵀ` per mesh (the gear DOFs are
    /// kept coordinates, so the mesh terms enter the reduced matrix
    /// linearly), a mesh's total force channel is the sum of its slices',
    /// and every sliced mesh reports its face load factor.
    #[test]
    fn sliced_meshes_add_the_tilting_stiffness_and_sum_to_the_mesh_force() {
        let mut c = crate::config::LoadedConfig::builtin().unwrap();
        let one = Drivetrain::build(&c).unwrap().reduced_model().unwrap();
        for st in &mut c.model.stages {
            st.face_slices = 5;
        }
        let dt = Drivetrain::build(&c).unwrap();
        let five = dt.reduced_model().unwrap();
        assert_eq!(five.mesh_alpha.len(), 5 * dt.mesh_info.len());
        let n = one.n();
        let mut want = vec![0.0; n * n];
        for info in &dt.mesh_info {
            let g = info.element.tilt_vector();
            let nodes = fe_core::Element::nodes(&info.element);
            let entries: Vec<(usize, f64)> = (0..12)
                .filter(|&k| g[k] != 0.0)
                .filter_map(|k| five.coordinate(nodes[k / 6], k % 6).map(|i| (i, g[k])))
                .collect();
            let kt = info.mean_k * info.face_width_m.powi(2) / 12.0;
            for &(i, a) in &entries {
                for &(j, b) in &entries {
                    want[i + n * j] += kt * a * b;
                }
            }
        }
        let (k1, k5) = (one.k.to_dense(), five.k.to_dense());
        let scale = k1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tilt = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // the tilting terms are far above the rounding of the reduction
        // (ε·scale·n ≈ 1e-11 of scale), so the check can fail
        assert!(tilt > 1e-6 * scale, "{tilt} of {scale}");
        for (k, ((a, b), w)) in k1.iter().zip(&k5).zip(&want).enumerate() {
            assert!(
                (b - a - w).abs() <= 1e-10 * scale,
                "K[{}, {}]: {} vs {w}",
                k % n,
                k / n,
                b - a
            );
        }
        let mut o = SimOptions::from_config(&c.model, ExcitationSet::parse("tvms").unwrap());
        o.duration_s = 0.02;
        o.skip_s = 0.005;
        let r = simulate(&dt, &five, &o, &mut |_| {}).unwrap();
        for info in &dt.mesh_info {
            let col = |name: &str| &r.channels[r.names.iter().position(|x| x == name).unwrap()];
            let total = col(&format!("mesh.{}.force", info.name));
            for (k, t) in total.iter().enumerate() {
                let sum: f64 = (1..=5)
                    .map(|i| col(&format!("mesh.{}.slice{i}.force", info.name))[k])
                    .sum();
                assert!(
                    (t - sum).abs() <= 1e-12 * t.abs(),
                    "{}: {t} vs {sum}",
                    info.name
                );
            }
            let f = r
                .face_load
                .iter()
                .find(|f| f.channel == format!("mesh.{}.force", info.name))
                .unwrap();
            let k = f.face_load_factor.unwrap();
            assert!(k >= 1.0 && f.max_face_load_factor.unwrap() >= k, "{f:?}");
        }
    }

    /// Gravity (`[excitations.gravity]`) on li2019 without platform motion:
    /// the run starts in the static equilibrium under torque and weight and
    /// stays there (the dynamic load holds the same weight), so every
    /// channel's time history is the gravity-free one shifted by the static
    /// response to `−g M r_y`.
    #[test]
    fn gravity_is_a_static_load_the_run_starts_in_equilibrium_with() {
        let mut c = crate::config::LoadedConfig::builtin().unwrap();
        let dt0 = Drivetrain::build(&c).unwrap();
        let model = dt0.reduced_model().unwrap();
        let mut o = SimOptions::from_config(&c.model, ExcitationSet::parse("tvms").unwrap());
        o.duration_s = 0.02;
        o.skip_s = 0.0;
        // the sparse form in model coordinates: its start is a direct
        // static solve, so superposition holds to the solver's rounding
        let free = simulate_in(&dt0, &model, &o, false, &mut |_| {}).unwrap();
        c.model.excitations.gravity = Some(crate::config::GravityConfig {
            g_m_s2: 9.80665,
            include_static: true,
        });
        let dt = Drivetrain::build(&c).unwrap();
        let heavy = simulate_in(&dt, &model, &o, false, &mut |_| {}).unwrap();
        assert_eq!(free.names, heavy.names);
        // the static response to the weight alone, in model coordinates
        let vertical = platform::PlatformDof::Heave.model_index();
        let w: Vec<f64> = model.mass_influence[vertical]
            .iter()
            .map(|m| -9.80665 * m)
            .collect();
        let u = fe_core::linalg::static_solve(&model.k, &w).unwrap();
        let mut shifted = 0;
        for nn in dt.named.iter().filter(|n| n.gear) {
            for (d, dn) in DOF_NAMES.iter().enumerate() {
                let Some(i) = model.coordinate(nn.node, d) else {
                    continue;
                };
                let name = format!("{}.{dn}", nn.name);
                let k = free.names.iter().position(|x| *x == name).unwrap();
                let (a, b) = (&free.channels[k], &heavy.channels[k]);
                let scale = a.iter().chain(b).fold(u[i].abs(), |m, x| m.max(x.abs()));
                // t = 0: both runs start from static solves with K̄, so the
                // shift is the weight's static response up to rounding
                assert!(
                    (b[0] - a[0] - u[i]).abs() <= 1e-9 * scale,
                    "{name}: {} − {} vs {}",
                    b[0],
                    a[0],
                    u[i]
                );
                for (x, y) in a.iter().zip(b) {
                    // later the weight's deflection follows k(t), which
                    // varies by a few % about k̄ (measured up to 1.0e-3 of
                    // the scale, gear1.theta_y); a weight missing from the
                    // dynamic load would swing by the whole shift (≥ 0.1 of
                    // the scale on the counted channels)
                    assert!(
                        (y - x - u[i]).abs() <= 1e-2 * scale,
                        "{name}: {y} − {x} vs {}",
                        u[i]
                    );
                }
                if u[i].abs() > 0.1 * scale {
                    shifted += 1;
                }
            }
        }
        // the weight moves the gears vertically: the check is not vacuous
        assert!(shifted >= 5, "{shifted} channels shifted");
    }

    /// A slip generator (li2019 with `boundary = "slip"`): the train has a
    /// rigid rotation, the generator's counter-torque balances the rotor's
    /// mean torque so that a run under a constant torque neither drifts nor
    /// loads the meshes differently from the spring boundary, and the
    /// sparse form refuses the rigid start with a clear message.
    #[test]
    fn slip_generator_holds_the_mean_torque_without_a_spring() {
        let mut c = crate::config::LoadedConfig::builtin().unwrap();
        let spring_dt = Drivetrain::build(&c).unwrap();
        let spring_model = spring_dt.reduced_model().unwrap();
        c.model.generator.boundary = crate::config::TorsionBoundary::Slip;
        c.model.generator.torsional_damping_n_m_s_per_rad = 4768.0;
        let dt = Drivetrain::build(&c).unwrap();
        let model = dt.reduced_model().unwrap();
        let modes = newmark::dense_modes(&dense(&model.m), &dense(&model.k), None).unwrap();
        assert!(modes.lambda[0].abs() <= RIGID_LAMBDA, "{}", modes.lambda[0]);
        assert!(modes.lambda[1] > 1e3, "one rigid mode: {}", modes.lambda[1]);
        let mut o = SimOptions::from_config(&c.model, ExcitationSet::parse("tvms").unwrap());
        o.duration_s = 0.05;
        o.skip_s = 0.01;
        let slip = simulate(&dt, &model, &o, &mut |_| {}).unwrap();
        let spring = simulate(&spring_dt, &spring_model, &o, &mut |_| {}).unwrap();
        let col = |r: &SimResult, n: &str| {
            r.channels[r.names.iter().position(|x| x == n).unwrap()].clone()
        };
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        for m in &dt.mesh_info {
            let name = format!("mesh.{}.force", m.name);
            let (a, b) = (mean(&col(&slip, &name)), mean(&col(&spring, &name)));
            // the same mean torque through the same gears; the boundary
            // only changes the dynamics (TVMS ripple ~1 % of the force)
            assert!((a - b).abs() <= 1e-2 * b.abs(), "{name}: {a} vs {b}");
        }
        // no drift of the rigid rotation: the generator turns back and forth
        // by the TVMS ripple only (1e-6 rad here), not by a torque imbalance
        // (an unbalanced 1e4 N·m over 4768 N·m·s/rad would drift 0.1 rad)
        let g = col(
            &slip,
            &format!("{}.theta_z", dt.node_name(dt.reference_node).unwrap()),
        );
        let drift = (g[g.len() - 1] - g[0]).abs();
        assert!(drift < 1e-4, "drift {drift} rad");
        let err = simulate_in(&dt, &model, &o, false, &mut |_| {})
            .unwrap_err()
            .to_string();
        assert!(err.contains("reduced"), "{err}");
    }

    /// Modal truncation with static correction (li2019, diagonal modal
    /// path): the run starts from exactly the untruncated static deflection
    /// (the rotor torque is a correction direction), a cut-off above every
    /// mode changes nothing, and a cut-off of 6 × the highest mesh
    /// frequency keeps the gear DOFs' amplitudes close.
    ///
    /// The loads are pinned (the paper's torque models at 14 m/s: shadow
    /// and pitch as large as the mesh excitation), because the truncation
    /// error depends on the load mix: with the description's power-curve
    /// model at 15 m/s the wind loads are 50 times smaller, the mesh
    /// frequencies dominate this 0.2 s window and the worst gear DOF
    /// (gear 4 θx) is 2.9 % off in it (over 10 s with every excitation,
    /// 0.22 %; docs/theory/time-integration.md §12).
    #[test]
    fn truncated_runs_start_from_the_full_static_deflection() {
        let mut c = crate::config::LoadedConfig::builtin().unwrap();
        c.model.turbine.torque_model = crate::config::TorqueModelConfig::Paper;
        let dt = Drivetrain::build(&c).unwrap();
        let model = dt.reduced_model().unwrap();
        let mut o =
            SimOptions::from_config(&c.model, ExcitationSet::parse("tvms,ts,pitch").unwrap());
        o.mean_wind_m_s = 14.0;
        o.duration_s = 0.3;
        o.skip_s = 0.1;
        let full = simulate(&dt, &model, &o, &mut |_| {}).unwrap();
        assert!(full.truncation.is_none());
        let all = simulate(
            &dt,
            &model,
            &SimOptions {
                modal_cutoff: Some(MAX_MODAL_CUTOFF),
                ..o.clone()
            },
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(all.channels, full.channels);
        let t = all.truncation.unwrap();
        assert_eq!((t.kept_modes, t.residual_modes), (model.n(), 0));

        let cut = simulate(
            &dt,
            &model,
            &SimOptions {
                modal_cutoff: Some(6.0),
                ..o.clone()
            },
            &mut |_| {},
        )
        .unwrap();
        let t = cut.truncation.unwrap();
        assert!(t.kept_modes < model.n() && t.residual_modes > 0, "{t:?}");
        assert_eq!(cut.dofs, t.kept_modes + t.residual_modes);
        let k0 = full.first_after(o.skip_s);
        for (k, (x, y)) in cut.channels.iter().zip(&full.channels).enumerate() {
            let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-30);
            // t = 0: the static deflection, exact up to the eigen-solve's
            // rounding (ε·κ ≈ 1e-9 of the scale here)
            assert!(
                (x[0] - y[0]).abs() <= 1e-8 * scale,
                "{}: {} vs {}",
                full.names[k],
                x[0],
                y[0]
            );
            if !full.names[k].starts_with("gear") {
                continue;
            }
            let amp = |v: &[f64]| {
                let v = &v[k0..];
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &u| {
                        (a.min(u), b.max(u))
                    });
                0.5 * (hi - lo)
            };
            let (a, b) = (amp(x), amp(y));
            // measured worst 0.77 % (gear4.theta_y) over 10 s with every
            // excitation; the 2 % bound leaves room for this shorter window
            assert!((a - b).abs() <= 0.02 * b, "{}: {a} vs {b}", full.names[k]);
        }
    }

    #[test]
    fn rotor_torque_is_linear_between_its_grid_points() {
        let c = crate::config::LoadedConfig::builtin().unwrap();
        let o = SimOptions::from_config(&c.model, ExcitationSet::parse("ts,wt").unwrap());
        let (torque, _) = aero_torque(&c.model, &o).unwrap();
        let (direct, _) = aero_torque(&c.model, &o).unwrap();
        let rt = RotorTorque::new(&torque, &[0.0, 2.0], false, 2.0).unwrap();
        let h = TORQUE_STEP_S;
        for t in [0.0, 0.3 * h, 7.0 * h, 7.6 * h, 8.0 * h, 1.2345] {
            let mut f = vec![0.0; 2];
            rt.add_load(&ExcitationContext::at(t), &mut f).unwrap();
            let k = (t / h).floor();
            let (a, b) = (
                direct.torque(k * h, None).unwrap(),
                direct.torque((k + 1.0) * h, None).unwrap(),
            );
            let want = 2.0 * (a + (t / h - k) * (b - a));
            // same arithmetic, same order: equal to round-off of the weight
            assert!(
                (f[1] - want).abs() <= 1e-12 * want.abs(),
                "{t}: {} vs {want}",
                f[1]
            );
            assert_eq!(f[0], 0.0);
        }
        // a load vector too short is an error naming the load, not a panic
        assert!(
            rt.add_load(&ExcitationContext::at(0.0), &mut [0.0])
                .is_err()
        );
    }
}
