//! `trackprep diff`: two discontinuity reports (or track inputs) compared joint by joint; a CI gate.

use crate::columns::Q;
use crate::diff::gate::parse_quantity_value;
use crate::diff::render::{render_to, Format};
use crate::diff::{diff_files, FailOn, Options, Tolerances, QUANTITY_COUNT};
use crate::error::{EXIT_FAILURE, EXIT_OK};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep diff`.
#[derive(Debug, Args)]
#[command(after_help = "\
Each of OLD and NEW is a discontinuity report (<name>.joints.csv, as `trackprep build` \
writes it) or a track input (a .toml track file or a CSV segment table), which is built \
in memory with its own settings; nothing is written.

Joints are matched by s (within --s-tol), not by index. Values a, b of a quantity differ \
when |b - a| > atol + rtol * max(|a|, |b|); a value defined on one side and undefined (an \
empty field) on the other always differs. Tolerances are in each quantity's unit.

Quantities: c_h, c_v, kappa, phi_frenet, phi_linear, tau_frenet, tau_linear, n_z, \
n_z_linear, balance_speed_frenet, balance_speed_linear, balance_speed_track, c_h_rate, \
phi_linear_rate.

Exit codes: 0 no failing change, 1 a failing change (by --fail-on or --max-jump), \
2 error (unreadable or malformed file, different column sets, bad option).

See docs/diff.md for the rules and a CI snippet.

Examples:
  trackprep diff data/table1.toml data/diff/table1_longer_spiral.toml    # exits 1: joints moved and changed
  trackprep diff data/table1.toml data/diff/table1_longer_spiral.toml --fail-on worse   # passes: no jump grows
  trackprep diff data/table1.toml data/table1_us.toml --atol 1e-6 --format json")]
pub struct DiffArgs {
    /// The old report or track input (e.g. the main branch's).
    pub old: PathBuf,
    /// The new report or track input.
    pub new: PathBuf,
    /// Of IFC or LandXML files with several alignments, the one to compare (in both).
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Absolute tolerance, in each quantity's unit (rad, 1/m, m/s, 1).
    #[arg(long, value_name = "X", default_value = "1e-9", value_parser = non_negative)]
    pub atol: f64,
    /// Relative tolerance, a fraction of the larger magnitude.
    #[arg(long, value_name = "X", default_value = "1e-9", value_parser = non_negative)]
    pub rtol: f64,
    /// Absolute tolerance of one quantity, replacing --atol for it (repeatable; the last
    /// for a quantity wins), e.g. --tol phi_frenet=1e-6.
    #[arg(long = "tol", value_name = "NAME=X", value_parser = parse_quantity_value)]
    pub tol: Vec<(Q, f64)>,
    /// Largest difference of s, in metres, at which two joints are the same joint.
    #[arg(long, value_name = "M", default_value = "1e-6", value_parser = non_negative)]
    pub s_tol: f64,
    /// Which changes fail (exit 1): any change beyond tolerance (added and removed joints
    /// included); only worse ones (a jump magnitude grows, or a left or right balance speed
    /// falls, at a matched joint); or none.
    #[arg(long, value_name = "WHEN", default_value_t = FailOn::Any, value_parser = super::named::<FailOn>())]
    pub fail_on: FailOn,
    /// Fail (exit 1) when |jump| of a quantity exceeds a limit at any joint of NEW, whatever
    /// OLD says; in the quantity's unit (repeatable), e.g. --max-jump phi_frenet=0.2.
    #[arg(long = "max-jump", value_name = "NAME=LIMIT", value_parser = parse_quantity_value)]
    pub max_jump: Vec<(Q, f64)>,
    /// Compare the worst rail kink of the two tracks too (SPEC 7; track inputs only), gated by --fail-on.
    #[arg(long)]
    pub rails: bool,
    /// Fail (exit 1) when a rail of NEW kinks by more than this at a joint, in rad (e.g. 2.5e-3); implies --rails.
    #[arg(long, value_name = "RAD", value_parser = non_negative)]
    pub max_rail_kink: Option<f64>,
    /// Output: an aligned table, Markdown (for a review comment) or JSON (for tools).
    #[arg(long, default_value_t = Format::Text, value_parser = super::named_or_old::<Format>(&[("table", "text")]))]
    pub format: Format,
}

/// A non-negative finite number.
fn non_negative(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(_) => Err(format!("`{text}` is not a non-negative finite number")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// `NAME=VALUE` pairs as one optional value per quantity.
fn per_quantity(pairs: &[(Q, f64)]) -> [Option<f64>; QUANTITY_COUNT] {
    let mut values = [None; QUANTITY_COUNT];
    for &(q, v) in pairs {
        values[q.index()] = Some(v);
    }
    values
}

/// Runs `trackprep diff`: prints the comparison on stdout; exit 0 or 1 by the gates, 2 on error.
pub fn run(args: &DiffArgs) -> Result<ExitCode, crate::Error> {
    let options = Options {
        tolerances: Tolerances {
            atol: args.atol,
            rtol: args.rtol,
            per_quantity: per_quantity(&args.tol),
        },
        s_tol: args.s_tol,
        fail_on: args.fail_on,
        max_jump: per_quantity(&args.max_jump),
        rails: args.rails,
        max_rail_kink: args.max_rail_kink,
    };
    let every_joint = args.format == Format::Json;
    let (outcome, note) = diff_files(
        &args.old,
        &args.new,
        args.alignment.as_deref(),
        &options,
        every_joint,
    )?;
    if let Some(note) = note {
        note!("trackprep: note: {note}");
    }
    super::write_out(|w| render_to(&outcome, args.format, w))?;
    Ok(ExitCode::from(if outcome.failed() {
        EXIT_FAILURE
    } else {
        EXIT_OK
    }))
}
