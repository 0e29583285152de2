//! `trackprep lv`, `trackprep climb` and `trackprep criteria`: the wheel-climb
//! L/V analysis of the second seed paper (see docs/lv.md).
//!
//! Angles are degrees on the command line and in every output column named
//! `_deg`; the library works in radians.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use nalgebra::Vector3;

use super::emit;
use crate::error::{EXIT_FAILURE, EXIT_OK};
use crate::input::file::open_capped;
use crate::lv::climb::ClimbModel;
use crate::lv::criteria::{self, Limits, Measurement, Wheel};
use crate::lv::estimate;
use crate::lv::inverse::{self, ClimbProfile, PrescribedClimb};
use crate::lv::nadal::{self, ClimbVelocity, FrictionSense};
use crate::lv::table::{Cell, Table};
use crate::lv::timeseries;
use crate::number::format_f64;
use crate::{Error, InputError};

/// Which way the flange component of friction acts on the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FrictionSenseArg {
    /// Up the flange, as Nadal assumes (P2-12, P2-33).
    #[default]
    Nadal,
    /// Down the flange, opposing the climb.
    Opposing,
}

impl From<FrictionSenseArg> for FrictionSense {
    fn from(a: FrictionSenseArg) -> Self {
        match a {
            FrictionSenseArg::Nadal => FrictionSense::Nadal,
            FrictionSenseArg::Opposing => FrictionSense::OpposingClimb,
        }
    }
}

/// A prescribed climb profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ProfileArg {
    /// Constant climb velocity.
    Linear,
    /// 3τ² − 2τ³: starts and ends at rest.
    #[default]
    Cubic,
    /// τ − sin(2πτ)/(2π): starts and ends at rest with zero acceleration.
    Cycloid,
}

impl From<ProfileArg> for ClimbProfile {
    fn from(p: ProfileArg) -> Self {
        match p {
            ProfileArg::Linear => ClimbProfile::Linear,
            ProfileArg::Cubic => ClimbProfile::Cubic,
            ProfileArg::Cycloid => ClimbProfile::Cycloid,
        }
    }
}

/// Arguments of `trackprep lv`.
///
/// Prints Nadal's limit (P2-12), c_L and c_V (P2-11) and, given the climb and
/// forward velocities (or γ_c), the spatial limit (P2-33). With `--sweep`,
/// writes a CSV table over ranges instead.
#[derive(Debug, Args)]
pub struct LvArgs {
    /// Flange angle α [degrees], strictly between 0 and 90. With --sweep, a
    /// range START:STOP:STEP (inclusive), e.g. 60:80:1.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub flange_angle: String,
    /// Wheel/rail friction coefficient μ [-], ≥ 0. With --sweep, a range
    /// START:STOP:STEP, e.g. 0.1:0.6:0.1.
    #[arg(long, value_name = "MU", allow_hyphen_values = true)]
    pub mu: String,
    /// Forward sliding velocity v_l of the wheel relative to the rail [m/s],
    /// ≥ 0 (the paper takes the vehicle's forward speed). With --sweep, a
    /// range START:STOP:STEP, e.g. 0:40:5.
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Climb velocity v_c along the flange [m/s], ≥ 0 (P2-30).
    #[arg(long, value_name = "M/S", conflicts_with_all = ["flange_height", "climb_time", "gamma_c"], allow_negative_numbers = true)]
    pub climb_velocity: Option<f64>,
    /// Flange height h [m] climbed in --climb-time: v_c = h / (T sin α).
    #[arg(
        long,
        value_name = "M",
        requires = "climb_time",
        conflicts_with = "gamma_c"
    )]
    pub flange_height: Option<f64>,
    /// Time T [s] to climb --flange-height.
    #[arg(long, value_name = "S", requires = "flange_height")]
    pub climb_time: Option<f64>,
    /// The relative-velocity angle γ_c [degrees] in [0, 90] directly, instead
    /// of --climb-velocity and --speed (90 gives Nadal's limit).
    #[arg(long, value_name = "DEG", conflicts_with = "speed")]
    pub gamma_c: Option<f64>,
    /// Direction of the flange component of friction on the wheel.
    #[arg(long, value_enum, default_value_t = FrictionSenseArg::Nadal)]
    pub friction_sense: FrictionSenseArg,
    /// Write a CSV table over the ranges of --flange-angle, --mu and --speed.
    #[arg(long)]
    pub sweep: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Arguments of `trackprep climb`.
///
/// The spatial single-degree-of-freedom climb model on a curve (P2-13 to
/// P2-34). Without --accelerations: the inverse problem for a prescribed climb
/// over the flange. With --accelerations: the climb estimated from measured
/// wheel accelerations.
#[derive(Debug, Args)]
pub struct ClimbArgs {
    /// Flange angle α [degrees], strictly between 0 and 90.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub flange_angle: f64,
    /// Wheel/rail friction coefficient μ [-], ≥ 0.
    #[arg(
        long,
        value_name = "MU",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub mu: f64,
    /// Forward speed v [m/s], > 0.
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub speed: f64,
    /// Curve radius R [m], > 0; omit for a tangent (R → ∞).
    #[arg(
        long,
        value_name = "M",
        conflicts_with = "track",
        allow_negative_numbers = true
    )]
    pub radius: Option<f64>,
    /// Take the curve from a track input (segment-table CSV or TOML): the
    /// horizontal curvature |C_H| at --station.
    #[arg(long, value_name = "FILE", requires = "station")]
    pub track: Option<PathBuf>,
    /// Arc length s [m] on --track at which to take the curvature.
    #[arg(long, value_name = "M", requires = "track")]
    pub station: Option<f64>,
    /// Bank angle φ^r [degrees] of P2-17 (rotation of the rail about −X1); default 0.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub bank_angle: f64,
    /// Lateral position ū_o2 [m] of the flange contact point relative to the
    /// wheel's mass centre, in the wheel frame (positive towards the curve centre).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub contact_offset: f64,
    /// Flange height h [m]: the rise of the prescribed climb, or the rise the
    /// estimate flags.
    #[arg(long, value_name = "M")]
    pub flange_height: f64,
    /// Time T [s] the prescribed climb takes to rise --flange-height; required
    /// for a prescribed climb (without --accelerations).
    #[arg(long, value_name = "S", required_unless_present = "accelerations")]
    pub climb_time: Option<f64>,
    /// Shape of the prescribed climb.
    #[arg(long, value_enum, default_value_t = ProfileArg::Cubic)]
    pub profile: ProfileArg,
    /// Vertical wheel load V [N] for the forces of the prescribed climb;
    /// required for a prescribed climb (without --accelerations).
    #[arg(long, value_name = "N", required_unless_present = "accelerations")]
    pub wheel_load: Option<f64>,
    /// Wheel mass m^w [kg] for the inertia of the prescribed climb; required
    /// for a prescribed climb (without --accelerations).
    #[arg(long, value_name = "KG", required_unless_present = "accelerations")]
    pub wheel_mass: Option<f64>,
    /// Number of time steps over the prescribed climb (samples = steps + 1).
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub steps: usize,
    /// Estimate the climb from measured wheel accelerations: CSV with columns
    /// t [s], a_long, a_lat, a_vert [m/s²] (wheel frame: forward, towards the
    /// curve centre, up; gravity removed).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["climb_time", "wheel_load", "wheel_mass"])]
    pub accelerations: Option<PathBuf>,
    /// Direction of the flange component of friction on the wheel.
    #[arg(long, value_enum, default_value_t = FrictionSenseArg::Nadal)]
    pub friction_sense: FrictionSenseArg,
    /// Write the CSV to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Arguments of `trackprep criteria`.
///
/// Exit status 1 when any exceedance violates its criterion, 0 otherwise.
#[derive(Debug, Args)]
pub struct CriteriaArgs {
    /// Measured series: CSV with t [s] and/or distance [m], and l_left,
    /// v_left and/or l_right, v_right [N].
    #[arg(value_name = "MEASURED.csv")]
    pub input: PathBuf,
    /// Flange angle α [degrees] for Nadal's limit.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub flange_angle: f64,
    /// Friction coefficient μ for Nadal's limit (the FRA uses 0.5).
    #[arg(
        long,
        value_name = "MU",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub mu: f64,
    /// Constant forward speed [m/s] to convert time to distance (or back)
    /// when the file has only one of them.
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Weinstock axle-sum L/V limit [-].
    #[arg(long, value_name = "L/V", default_value_t = 1.5)]
    pub axle_sum_limit: f64,
    /// AAR Chapter XI single-wheel L/V limit [-].
    #[arg(long, value_name = "L/V", default_value_t = 1.0)]
    pub aar_limit: f64,
    /// AAR Chapter XI duration [s] the limit may be exceeded for.
    #[arg(long, value_name = "S", default_value_t = 0.05)]
    pub aar_duration: f64,
    /// JNR L/V limit for durations ≥ k / limit [-].
    #[arg(long, value_name = "L/V", default_value_t = 0.8)]
    pub jnr_limit: f64,
    /// JNR constant k [s] of the short-duration limit k / t.
    #[arg(long, value_name = "S", default_value_t = 0.04)]
    pub jnr_constant: f64,
    /// FRA distance [m] Nadal's limit may be exceeded for (5 ft).
    #[arg(long, value_name = "M", default_value_t = 1.524)]
    pub fra_distance: f64,
    /// Write the exceedance table to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// A value or an inclusive range START:STOP:STEP.
fn parse_range(option: &str, text: &str) -> Result<Vec<f64>, Error> {
    let bad = |why: &str| Error::Usage(format!("--{option} `{text}`: {why}"));
    let parts: Vec<&str> = text.split(':').collect();
    let num = |s: &str| -> Result<f64, Error> {
        let x: f64 = s.trim().parse().map_err(|_| bad("not a number"))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(bad("not finite"))
        }
    };
    match parts.as_slice() {
        [x] => Ok(vec![num(x)?]),
        [a, b, step] => {
            let (a, b, step) = (num(a)?, num(b)?, num(step)?);
            if step <= 0.0 {
                return Err(bad("the step must be positive"));
            }
            if b < a {
                return Err(bad("the stop must not be below the start"));
            }
            // Tolerate rounding so that 0.1:0.6:0.1 includes 0.6.
            let n = ((b - a) / step + 1e-9).floor() as usize;
            if n > 1_000_000 {
                return Err(bad("more than a million values"));
            }
            // Round to 12 significant digits so that 0.1:0.6:0.1 gives 0.3,
            // not 0.30000000000000004, in the table.
            Ok((0..=n)
                .map(|i| {
                    let x = a + i as f64 * step;
                    format!("{x:.11e}").parse().unwrap_or(x)
                })
                .collect())
        }
        _ => Err(bad("expected a value or START:STOP:STEP")),
    }
}

fn single(option: &str, text: &str) -> Result<f64, Error> {
    let v = parse_range(option, text)?;
    if v.len() != 1 || text.contains(':') {
        return Err(Error::Usage(format!(
            "--{option} `{text}`: a range needs --sweep"
        )));
    }
    Ok(v[0])
}

/// γ_c given in degrees, checked to lie in [0, 90], in radians.
pub fn check_gamma(gamma_deg: f64) -> Result<f64, Error> {
    if !gamma_deg.is_finite() || !(0.0..=90.0).contains(&gamma_deg) {
        return Err(Error::Usage(format!(
            "--gamma-c must lie in [0, 90] degrees, got {gamma_deg}"
        )));
    }
    Ok(gamma_deg.to_radians())
}

fn climb_velocity_arg(args: &LvArgs) -> ClimbVelocity {
    match (args.climb_velocity, args.flange_height, args.climb_time) {
        (Some(v), _, _) => ClimbVelocity::Fixed(v),
        (None, Some(height), Some(time)) => ClimbVelocity::OverFlange { height, time },
        _ => ClimbVelocity::None,
    }
}

/// Runs `trackprep lv`.
pub fn run_lv(args: &LvArgs) -> Result<ExitCode, Error> {
    let sense: FrictionSense = args.friction_sense.into();
    let climb = climb_velocity_arg(args);
    if args.sweep {
        let table = sweep_table(args)?;
        emit(args.out.as_deref(), &table.to_csv(), &[])?;
        return Ok(ExitCode::from(EXIT_OK));
    }
    let alpha_deg = single("flange-angle", &args.flange_angle)?;
    let alpha = alpha_deg.to_radians();
    let mu = single("mu", &args.mu)?;
    nadal::check_flange_and_friction(alpha, mu)?;
    let speed = args
        .speed
        .as_deref()
        .map(|s| single("speed", s))
        .transpose()?;
    let v_c = climb.at(alpha)?;
    let gamma =
        match (args.gamma_c, v_c, speed) {
            (Some(g), _, _) => Some(check_gamma(g)?),
            (None, Some(vc), Some(vl)) => Some(nadal::gamma_c(vc, vl)?),
            (None, Some(_), None) => {
                return Err(Error::Usage(
                    "the climb velocity needs --speed (the forward velocity) for gamma_c".into(),
                ))
            }
            (None, None, Some(_)) => return Err(Error::Usage(
                "--speed needs --climb-velocity, or --flange-height and --climb-time, for gamma_c"
                    .into(),
            )),
            (None, None, None) => None,
        };
    let c = nadal::climb_coefficients(alpha, mu);
    let mut text = String::new();
    let mut line = |s: String| {
        text.push_str(&s);
        text.push('\n');
    };
    line(format!(
        "flange_angle = {} deg",
        format_f64(alpha.to_degrees())
    ));
    line(format!("mu = {}", format_f64(mu)));
    line(format!(
        "nadal_lv = {}  (P2-12: (tan a - mu)/(1 + mu tan a))",
        format_f64(nadal::nadal_limit(alpha, mu))
    ));
    line(format!(
        "c_l = {}  (P2-11: cos a + mu sin a)",
        format_f64(c.c_l)
    ));
    line(format!(
        "c_v = {}  (P2-11: sin a - mu cos a)",
        format_f64(c.c_v)
    ));
    line(format!(
        "tan_alpha = {}  (the limit as mu -> 0)",
        format_f64(alpha.tan())
    ));
    if let Some(vc) = v_c {
        let how = match climb {
            ClimbVelocity::OverFlange { .. } => "  (h / (T sin a), along the flange)",
            _ => "  (along the flange)",
        };
        line(format!("climb_velocity = {} m/s{how}", format_f64(vc)));
    }
    if let Some(vl) = speed {
        line(format!("speed = {} m/s", format_f64(vl)));
    }
    if let Some(g) = gamma {
        line(format!(
            "gamma_c = {} deg  (P2-29: tan gamma_c = v_c / v_l)",
            format_f64(g.to_degrees())
        ));
        let sense_name = match sense {
            FrictionSense::Nadal => "nadal",
            FrictionSense::OpposingClimb => "opposing",
        };
        match nadal::spatial_limit(alpha, mu, g, sense) {
            Some(s) => line(format!(
                "spatial_lv = {}  (P2-33, friction sense {sense_name})",
                format_f64(s)
            )),
            None => line(format!(
                "spatial_lv =   (no finite limit: mu tan a sin gamma_c >= 1, friction sense {sense_name})"
            )),
        }
    }
    emit(args.out.as_deref(), text.as_bytes(), &[])?;
    Ok(ExitCode::from(EXIT_OK))
}

/// The table of `trackprep lv --sweep`: one row per flange angle, μ and
/// speed of the ranges of `args`.
pub fn sweep_table(args: &LvArgs) -> Result<Table, Error> {
    let sense: FrictionSense = args.friction_sense.into();
    let climb = climb_velocity_arg(args);
    let alphas_deg = parse_range("flange-angle", &args.flange_angle)?;
    let mus = parse_range("mu", &args.mu)?;
    let speeds = match &args.speed {
        Some(s) => parse_range("speed", s)?,
        None => Vec::new(),
    };
    if args.gamma_c.is_some() {
        return Err(Error::Usage(
            "--sweep tabulates gamma_c from --climb-velocity and --speed; --gamma-c is not swept"
                .into(),
        ));
    }
    if !speeds.is_empty() && matches!(climb, ClimbVelocity::None) {
        return Err(Error::Usage(
            "a --speed range needs --climb-velocity, or --flange-height and --climb-time".into(),
        ));
    }
    // One flange angle at a time, so the table shows the degrees as given
    // rather than their round trip through radians.
    let per_alpha = mus.len().saturating_mul(speeds.len().max(1));
    if alphas_deg.len().saturating_mul(per_alpha) > nadal::MAX_SWEEP_ROWS {
        return Err(Error::Usage(format!(
            "the sweep has {} × {} × {} rows: expected at most {}; use coarser steps",
            alphas_deg.len(),
            mus.len(),
            speeds.len().max(1),
            nadal::MAX_SWEEP_ROWS
        )));
    }
    let mut rows = Vec::new();
    for &a in &alphas_deg {
        for r in nadal::sweep(&[a.to_radians()], &mus, &speeds, climb, sense)? {
            rows.push((a, r));
        }
    }
    let mut table = Table::new(&[
        "flange_angle_deg",
        "mu",
        "speed_m_s",
        "climb_velocity_m_s",
        "gamma_c_deg",
        "tan_alpha",
        "nadal_lv",
        "c_l",
        "c_v",
        "spatial_lv",
    ]);
    for (alpha_deg, r) in &rows {
        table.push_numbers(&[
            Some(*alpha_deg),
            Some(r.mu),
            r.speed,
            r.climb_velocity,
            r.gamma_c.map(f64::to_degrees),
            Some(r.alpha.tan()),
            Some(r.nadal),
            Some(r.coefficients.c_l),
            Some(r.coefficients.c_v),
            r.spatial,
        ]);
    }
    Ok(table)
}

/// The curvature k = 1/R [1/m] of the climb command's curve.
fn curvature(args: &ClimbArgs) -> Result<f64, Error> {
    if let Some(r) = args.radius {
        if !r.is_finite() || r <= 0.0 {
            return Err(Error::Usage(format!(
                "--radius must be positive (omit it for a tangent), got {r} m"
            )));
        }
        return Ok(1.0 / r);
    }
    if let (Some(path), Some(station)) = (&args.track, args.station) {
        let track = crate::input::read_track(path, &Default::default())?.track();
        let (first, last) = track.stations();
        if !station.is_finite() || station < first || station > last {
            return Err(Error::Usage(format!(
                "--station {} m lies outside {} ({} to {} m)",
                format_f64(station),
                path.display(),
                format_f64(first),
                format_f64(last)
            )));
        }
        // The model's flange faces the curve centre: it describes the outer
        // (flanging) wheel whichever way the curve turns, so |C_H| is used;
        // at a joint, the right-hand limit, as the mesh takes it.
        return Ok(track.state_at(station).c_h.abs());
    }
    Ok(0.0)
}

/// Runs `trackprep climb`.
pub fn run_climb(args: &ClimbArgs) -> Result<ExitCode, Error> {
    let table = climb_table(args, None)?;
    let mut reads: Vec<&Path> = args.track.iter().map(PathBuf::as_path).collect();
    reads.extend(args.accelerations.as_deref());
    emit(args.out.as_deref(), &table.to_csv(), &reads)?;
    for n in &table.notes {
        note!("{n}");
    }
    Ok(ExitCode::from(EXIT_OK))
}

/// The table of `trackprep climb`, with its notes: the prescribed climb, or
/// with `args.accelerations` the estimate from measured accelerations, read
/// from `accelerations_text` instead of the file where given (the file name
/// then only labels messages).
pub fn climb_table(args: &ClimbArgs, accelerations_text: Option<&str>) -> Result<Table, Error> {
    let alpha = args.flange_angle.to_radians();
    nadal::check_flange_and_friction(alpha, args.mu)?;
    if !args.speed.is_finite() || args.speed <= 0.0 {
        return Err(Error::Usage(format!(
            "--speed must be positive: the climb model's friction direction tan gamma_c = v_c / v \
             needs a forward speed, got {} m/s",
            args.speed
        )));
    }
    if !args.flange_height.is_finite() || args.flange_height <= 0.0 {
        return Err(Error::Usage(format!(
            "--flange-height must be positive, got {} m",
            args.flange_height
        )));
    }
    let k = curvature(args)?;
    let model = ClimbModel::new(
        alpha,
        k,
        args.bank_angle.to_radians(),
        args.speed,
        Vector3::new(0.0, args.contact_offset, 0.0),
    )?;
    let radius_text = if k == 0.0 {
        "inf (tangent)".to_string()
    } else {
        format!("{} m", format_f64(1.0 / k))
    };
    let first = format!(
        "climb: flange angle {} deg, mu {}, speed {} m/s, radius {radius_text}, bank angle {} deg",
        format_f64(args.flange_angle),
        format_f64(args.mu),
        format_f64(args.speed),
        format_f64(args.bank_angle)
    );
    let mut table = match &args.accelerations {
        Some(path) => estimate_table(&model, path, accelerations_text, args),
        None => prescribed_table(model, args),
    }?;
    table.notes.insert(0, first);
    Ok(table)
}

fn prescribed_table(model: ClimbModel, args: &ClimbArgs) -> Result<Table, Error> {
    let missing = |name: &str| Error::Usage(format!("--{name} is needed for a prescribed climb"));
    let climb = PrescribedClimb {
        model,
        mu: args.mu,
        sense: args.friction_sense.into(),
        profile: args.profile.into(),
        flange_height: args.flange_height,
        climb_time: args.climb_time.ok_or_else(|| missing("climb-time"))?,
        mass: args.wheel_mass.ok_or_else(|| missing("wheel-mass"))?,
        vertical_load: args.wheel_load.ok_or_else(|| missing("wheel-load"))?,
    };
    let samples = climb.run(args.steps)?;
    let alpha = climb.model.alpha;
    let nadal_lv = nadal::nadal_limit(alpha, climb.mu);
    let mut table = Table::new(&[
        "t_s",
        "climb_m",
        "climb_velocity_m_s",
        "climb_acceleration_m_s2",
        "rise_m",
        "gamma_c_deg",
        "acc_long_m_s2",
        "acc_lat_m_s2",
        "acc_vert_m_s2",
        "centrifugal_long_m_s2",
        "centrifugal_lat_m_s2",
        "centrifugal_vert_m_s2",
        "coriolis_long_m_s2",
        "coriolis_lat_m_s2",
        "coriolis_vert_m_s2",
        "acc_tangential_m_s2",
        "acc_normal_m_s2",
        "zero_tangential_climb_acceleration_m_s2",
        "normal_force_n",
        "lateral_force_n",
        "vertical_force_n",
        "lv_required",
        "lv_spatial_quasi_static",
        "lv_nadal",
    ]);
    let mut worst: Option<(f64, f64)> = None;
    for s in &samples {
        let k = &s.kinematics;
        let acc = inverse::wheel_frame(k, &k.acceleration);
        let cen = inverse::wheel_frame(k, &k.centrifugal);
        let cor = inverse::wheel_frame(k, &k.coriolis);
        let lv = s.forces.map(|f| f.l_over_v());
        if let Some(lv) = lv {
            if worst.is_none_or(|(w, _)| lv > w) {
                worst = Some((lv, s.t));
            }
        }
        table.push_numbers(&[
            Some(s.t),
            Some(s.climb),
            Some(s.climb_velocity),
            Some(s.climb_acceleration),
            Some(s.rise),
            Some(s.gamma_c.to_degrees()),
            Some(acc.x),
            Some(acc.y),
            Some(acc.z),
            Some(cen.x),
            Some(cen.y),
            Some(cen.z),
            Some(cor.x),
            Some(cor.y),
            Some(cor.z),
            Some(k.acceleration.dot(&k.t_w)),
            Some(k.acceleration.dot(&k.n_w)),
            Some(s.zero_tangential_climb_acceleration),
            s.forces.map(|f| f.normal),
            s.forces.map(|f| f.lateral),
            s.forces.map(|f| f.vertical),
            lv,
            s.spatial_limit,
            Some(nadal_lv),
        ]);
    }
    table.notes.push(format!(
        "climb: prescribed {} rise of {} m in {} s; Nadal L/V {} (P2-12)",
        args.profile.to_possible_value().map_or_else(
            || format!("{:?}", climb.profile),
            |v| v.get_name().to_string()
        ),
        format_f64(climb.flange_height),
        format_f64(climb.climb_time),
        format_f64(nadal_lv)
    ));
    if let Some((lv, t)) = worst {
        table.notes.push(format!(
            "climb: largest L/V needed {} at t = {} s",
            format_f64(lv),
            format_f64(t)
        ));
    }
    if samples
        .iter()
        .any(|s| s.forces.is_none_or(|f| f.normal < 0.0))
    {
        table.notes.push("climb: note: some samples need a negative normal force or hit friction lock (empty fields)".into());
    }
    Ok(table)
}

/// The measured series of `path`, or of `text` (labelled `path`) where given.
fn read_series(
    path: &Path,
    text: Option<&str>,
    required: &[&'static str],
    optional: &[&'static str],
) -> Result<timeseries::Table, Error> {
    match text {
        Some(text) => timeseries::read_table_from(text.as_bytes(), path, required, optional),
        None => timeseries::read_table_from(open_capped(path)?, path, required, optional),
    }
}

fn estimate_table(
    model: &ClimbModel,
    path: &Path,
    text: Option<&str>,
    args: &ClimbArgs,
) -> Result<Table, Error> {
    let table = read_series(path, text, &["t", "a_long", "a_lat", "a_vert"], &[])?;
    if table.len() < 2 {
        return Err(
            InputError::new(path, 0, 0, "the climb estimate needs at least two samples").into(),
        );
    }
    timeseries::check_increasing(&table, "t", path)?;
    let col = |n: &str| table.get(n).expect("required column");
    let times = col("t").to_vec();
    let acc: Vec<Vector3<f64>> = (0..table.len())
        .map(|i| Vector3::new(col("a_long")[i], col("a_lat")[i], col("a_vert")[i]))
        .collect();
    let est = estimate::estimate_climb(model, &times, &acc, args.flange_height)?;
    let mut out = Table::new(&[
        "t_s",
        "climb_acceleration_m_s2",
        "climb_velocity_m_s",
        "climb_m",
        "rise_m",
        "over_flange",
    ]);
    for s in &est.samples {
        let mut row: Vec<Cell> = [s.t, s.climb_acceleration, s.climb_velocity, s.climb, s.rise]
            .iter()
            .map(|&x| Cell::Number(Some(x)))
            .collect();
        row.push(Cell::Flag(s.over_flange));
        out.rows.push(row);
    }
    out.notes.push(match est.over_flange_at {
        Some(t) => format!(
            "climb: estimated rise passes the flange height {} m at t = {} s",
            format_f64(args.flange_height),
            format_f64(t)
        ),
        None => format!(
            "climb: estimated rise stays below the flange height {} m",
            format_f64(args.flange_height)
        ),
    });
    Ok(out)
}

/// Reads the measured L and V of `criteria` from `path`, or from `text` where given.
fn read_measurement(path: &Path, text: Option<&str>) -> Result<Measurement, Error> {
    let table = read_series(
        path,
        text,
        &[],
        &["t", "distance", "l_left", "v_left", "l_right", "v_right"],
    )?;
    let header_error = |msg: &str| Error::from(InputError::new(path, 1, 0, msg));
    if table.get("t").is_none() && table.get("distance").is_none() {
        return Err(header_error(
            "missing column `t` or `distance`: the header must name at least one",
        ));
    }
    let mut wheels = Vec::new();
    for (name, l, v) in [
        ("left", "l_left", "v_left"),
        ("right", "l_right", "v_right"),
    ] {
        match (table.get(l), table.get(v)) {
            (Some(l), Some(v)) => wheels.push(Wheel {
                name,
                lateral: l.to_vec(),
                vertical: v.to_vec(),
            }),
            (None, None) => {}
            (Some(_), None) => {
                return Err(header_error(&format!(
                    "missing column `{v}` to go with `{l}`"
                )))
            }
            (None, Some(_)) => {
                return Err(header_error(&format!(
                    "missing column `{l}` to go with `{v}`"
                )))
            }
        }
    }
    if wheels.is_empty() {
        return Err(header_error(
            "missing wheel columns: the header must name l_left, v_left and/or l_right, v_right",
        ));
    }
    if table.is_empty() {
        return Err(InputError::new(path, 0, 0, "no samples after the header").into());
    }
    timeseries::check_increasing(&table, "t", path)?;
    timeseries::check_increasing(&table, "distance", path)?;
    Ok(Measurement {
        time: table.get("t").map(<[f64]>::to_vec),
        distance: table.get("distance").map(<[f64]>::to_vec),
        wheels,
    })
}

/// Runs `trackprep criteria`.
pub fn run_criteria(args: &CriteriaArgs) -> Result<ExitCode, Error> {
    let (table, violation) = criteria_table(args, None)?;
    emit(args.out.as_deref(), &table.to_csv(), &[&args.input])?;
    for n in &table.notes {
        note!("{n}");
    }
    Ok(ExitCode::from(if violation {
        EXIT_FAILURE
    } else {
        EXIT_OK
    }))
}

/// The exceedance table of `trackprep criteria`, with its notes, and whether
/// any exceedance violates its criterion; the measured series are read from
/// `measured_text` instead of `args.input` where given (the name then only
/// labels messages).
pub fn criteria_table(
    args: &CriteriaArgs,
    measured_text: Option<&str>,
) -> Result<(Table, bool), Error> {
    let limits = Limits {
        axle_sum: args.axle_sum_limit,
        aar_wheel: args.aar_limit,
        aar_duration: args.aar_duration,
        jnr_wheel: args.jnr_limit,
        jnr_constant: args.jnr_constant,
        fra_distance: args.fra_distance,
        ..Limits::standard(args.flange_angle.to_radians(), args.mu)
    };
    limits.check()?;
    let mut m = read_measurement(&args.input, measured_text)?;
    if let Some(v) = args.speed {
        m = m.with_speed(v)?;
    }
    let eval = criteria::evaluate(&m, &limits)?;
    let mut out = Table::new(&[
        "criterion",
        "channel",
        "limit",
        "start_time_s",
        "end_time_s",
        "duration_s",
        "start_distance_m",
        "end_distance_m",
        "distance_m",
        "peak",
        "peak_time_s",
        "censored",
        "violation",
    ]);
    for e in &eval.exceedances {
        let mut row = vec![Cell::Text(e.criterion.name()), Cell::Text(e.channel)];
        let fields = [
            Some(e.limit),
            e.time.map(|t| t.0),
            e.time.map(|t| t.1),
            e.duration(),
            e.distance.map(|d| d.0),
            e.distance.map(|d| d.1),
            e.length(),
            // An unloaded wheel (V ≤ 0) has an infinite L/V: left empty.
            Some(e.peak).filter(|p| p.is_finite()),
            e.peak_time,
        ];
        row.extend(fields.into_iter().map(Cell::Number));
        row.push(Cell::Flag(e.censored));
        row.push(Cell::Flag(e.violation));
        out.rows.push(row);
    }
    out.notes.push(format!(
        "criteria: flange angle {} deg, mu {}: Nadal limit {} (P2-12)",
        format_f64(args.flange_angle),
        format_f64(args.mu),
        format_f64(nadal::nadal_limit(limits.alpha, limits.mu))
    ));
    for c in [
        criteria::Criterion::NadalSingleWheel,
        criteria::Criterion::WeinstockAxleSum,
        criteria::Criterion::Aar50ms,
        criteria::Criterion::JnrTimeDuration,
        criteria::Criterion::Fra5ft,
    ] {
        if let Some((_, why)) = eval.skipped.iter().find(|(s, _)| *s == c) {
            out.notes
                .push(format!("criteria: {}: not evaluated ({why})", c.name()));
            continue;
        }
        let of: Vec<_> = eval
            .exceedances
            .iter()
            .filter(|e| e.criterion == c)
            .collect();
        let violations = of.iter().filter(|e| e.violation).count();
        out.notes.push(format!(
            "criteria: {}: {} {}, {} {}",
            c.name(),
            of.len(),
            crate::report::plural(of.len(), "exceedance", "exceedances"),
            violations,
            crate::report::plural(violations, "violation", "violations"),
        ));
    }
    Ok((out, eval.any_violation()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_their_stop() {
        assert_eq!(parse_range("mu", "0.5").unwrap(), vec![0.5]);
        let r = parse_range("mu", "0.1:0.6:0.1").unwrap();
        assert_eq!(r.len(), 6);
        assert!((r[5] - 0.6).abs() < 1e-12);
        assert_eq!(
            parse_range("speed", "0:40:10").unwrap(),
            vec![0.0, 10.0, 20.0, 30.0, 40.0]
        );
        assert!(parse_range("mu", "0:1:0").is_err());
        assert!(parse_range("mu", "1:0:0.1").is_err());
        assert!(parse_range("mu", "a").is_err());
        assert!(parse_range("mu", "0:1").is_err());
        assert!(single("mu", "0:1:0.5").is_err());
        assert!(single("mu", "0:0:1").is_err());
    }
}
