//! `trackprep diff`: two discontinuity reports compared joint by joint, and the gates that make the comparison a CI check.
//!
//! Data flows one way: each side is read into a [`Report`] ([`read`]: a
//! joints CSV as `trackprep build` writes it, or a track input built in
//! memory); the two reports are matched joint by joint on s and their values
//! compared within tolerances ([`compare`]); the gates decide which of the
//! differences fail ([`gate`]); [`render`] writes the outcome for a terminal,
//! a review comment (Markdown) or a tool (JSON).
//!
//! ```
//! use trackprep::diff::{diff, read::read_report, Options};
//! use std::path::Path;
//!
//! let table1 = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/table1.toml"));
//! let old = read_report(table1)?;
//! let new = read_report(table1)?;
//! let outcome = diff(&old, &new, &Options::default())?;
//! assert!(outcome.comparison.is_unchanged());
//! assert!(!outcome.failed());
//! # Ok::<(), trackprep::Error>(())
//! ```

pub mod compare;
pub mod gate;
pub mod read;
pub mod render;

use crate::columns::Q;
use crate::error::{Error, InputError};

pub use crate::columns::joints::column_name;
pub use crate::columns::{JointRow, Side};
use std::path::PathBuf;

pub use compare::{compare, compare_rows, Change, Comparison, JointDiff, JointStatus, Tolerances};
pub use gate::{failures, FailOn, Failure, Reason};

/// Number of quantities in a report (SPEC section 4): the length of the
/// per-quantity arrays, indexed by [`Q::index`].
pub const QUANTITY_COUNT: usize = Q::COUNT;

/// Where a report came from: what [`read::read_report`] recognised the file as.
///
/// A new kind of source (an MCAP file's joint records) is a new variant and
/// one more reader in [`read`]; comparison and rendering only see [`Report`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceKind {
    /// A `<name>.joints.csv` discontinuity report.
    JointsCsv,
    /// A TOML track file, built in memory.
    TrackToml,
    /// A CSV segment table, built in memory.
    TrackCsv,
    /// The joint records of a trackprep MCAP file.
    Mcap,
    /// An IFC or LandXML alignment file (one alignment), built in memory.
    AlignmentFile,
}

impl SourceKind {
    /// A short description for people and for JSON.
    pub fn name(self) -> &'static str {
        match self {
            SourceKind::JointsCsv => "joints report",
            SourceKind::TrackToml => "TOML track file",
            SourceKind::TrackCsv => "segment table",
            SourceKind::Mcap => "MCAP file",
            SourceKind::AlignmentFile => "alignment file",
        }
    }
}

/// A discontinuity report: its joints in increasing s, and which quantities it has columns for.
///
/// For a quantity the report has no columns for, the rows hold `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The file the user named.
    pub path: PathBuf,
    /// What the file was recognised as.
    pub kind: SourceKind,
    /// Line of the header (1-based), 0 for a report built from a track input.
    pub header_line: u64,
    /// Per quantity ([`Q::index`]): whether the report has its three columns.
    pub quantities: [bool; QUANTITY_COUNT],
    /// The joints, s strictly increasing.
    pub joints: Vec<JointRow>,
    /// Of a track input, built in memory: the worst rail kink (SPEC section
    /// 7), `Some(None)` for a track without joints; `None` for a report
    /// file, which holds no rails.
    pub worst_rail_kink: Option<Option<RailKink>>,
}

/// The worst rail kink of a track: where, and how large.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailKink {
    /// The larger rail's kink [rad].
    pub kink: f64,
    /// The joint's index.
    pub joint: usize,
    /// Its arc length [m].
    pub s: f64,
}

impl RailKink {
    /// The worst kink of `joint`.
    pub fn of(joint: &crate::rails::RailJoint) -> RailKink {
        RailKink {
            kink: joint.worst_kink().0,
            joint: joint.index,
            s: joint.s,
        }
    }
}

/// `diff --rails`: the worst rail kink of each track and whether it fails.
#[derive(Debug, Clone, PartialEq)]
pub struct RailsChange {
    /// The old track's worst kink (`None` without joints).
    pub old: Option<RailKink>,
    /// The new track's.
    pub new: Option<RailKink>,
    /// Why the change fails the diff, if it does.
    pub failure: Option<String>,
}

impl Report {
    /// Whether the report has the columns of quantity `q`.
    pub fn has(&self, q: Q) -> bool {
        self.quantities[q.index()]
    }
}

/// Everything `trackprep diff` is told besides the two files.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// When values count as changed.
    pub tolerances: Tolerances,
    /// Largest |s_old − s_new| [m] at which two joints are the same joint.
    pub s_tol: f64,
    /// Which changes fail.
    pub fail_on: FailOn,
    /// Per quantity ([`Q::index`]): the largest |jump| allowed at any joint of the new report, whatever the old one says.
    pub max_jump: [Option<f64>; QUANTITY_COUNT],
    /// Compare the two tracks' worst rail kinks too (track inputs only), gated by `fail_on`.
    pub rails: bool,
    /// The largest rail kink [rad] allowed in the new track (implies `rails`).
    pub max_rail_kink: Option<f64>,
}

impl Default for Options {
    /// atol = rtol = 1e-9, s-tol = 1e-6 m, `--fail-on any`, no jump limits.
    fn default() -> Self {
        Options {
            tolerances: Tolerances::default(),
            s_tol: 1e-6,
            fail_on: FailOn::Any,
            max_jump: [None; QUANTITY_COUNT],
            rails: false,
            max_rail_kink: None,
        }
    }
}

/// The outcome of a diff: what was compared, with what, what changed and what fails.
#[derive(Debug, Clone, PartialEq)]
pub struct Diff {
    /// The old report's file and kind.
    pub old: (PathBuf, SourceKind),
    /// The new report's file and kind.
    pub new: (PathBuf, SourceKind),
    /// The options the reports were compared with.
    pub options: Options,
    /// Which quantities both reports have.
    pub quantities: [bool; QUANTITY_COUNT],
    /// Every joint of either report, matched, in increasing s.
    pub comparison: Comparison,
    /// The changes and limit violations that fail the diff.
    pub failures: Vec<Failure>,
    /// With `rails`: the worst rail kinks compared.
    pub rails: Option<RailsChange>,
}

impl Diff {
    /// Whether the diff fails (exit code 1).
    pub fn failed(&self) -> bool {
        !self.failures.is_empty() || self.rails.as_ref().is_some_and(|r| r.failure.is_some())
    }
}

/// Compares `old` with `new` and applies the gates of `options`.
///
/// Errors (exit 2) when the reports have different column sets, or an
/// option names a quantity the reports have no columns for.
pub fn diff(old: &Report, new: &Report, options: &Options) -> Result<Diff, Error> {
    check_options(old, new, options)?;
    let comparison = compare(old, new, &options.tolerances, options.s_tol);
    outcome(old, new, comparison, options)
}

/// The diff of the files `old` and `new` ([`read::open_report_of`]), read
/// side by side and merged in one pass: memory holds the joints that
/// changed or fail (every joint with `every_joint`, for JSON), not the
/// reports. Where a report's joints are not in increasing s, both are read
/// whole and sorted, and the note says so.
pub fn diff_files(
    old: &std::path::Path,
    new: &std::path::Path,
    alignment: Option<&str>,
    options: &Options,
    every_joint: bool,
) -> Result<(Diff, Option<String>), Error> {
    let (old_report, mut old_rows) = read::open_report_of(old, alignment)?;
    let (new_report, mut new_rows) = read::open_report_of(new, alignment)?;
    check_options(&old_report, &new_report, options)?;
    let keep = |j: &JointDiff| {
        every_joint
            || j.status() != JointStatus::Unchanged
            || j.new.as_ref().is_some_and(|n| {
                gate::over_limits(n, &new_report, &options.max_jump)
                    .next()
                    .is_some()
            })
    };
    let compared = compare::compare_rows(
        &old_report,
        &mut || old_rows.next_row(),
        &mut || new_rows.next_row(),
        &options.tolerances,
        options.s_tol,
        &keep,
    );
    let unsorted = match compared {
        Ok(comparison) => {
            return Ok((
                outcome(&old_report, &new_report, comparison, options)?,
                None,
            ))
        }
        Err(compare::Stopped::Error(e)) => return Err(e),
        Err(compare::Stopped::Unsorted(u)) => u,
    };
    let sorted = |path: &std::path::Path| -> Result<Report, Error> {
        let (mut report, rows) = read::open_report_of(path, alignment)?;
        report.joints = rows.sorted(path)?;
        Ok(report)
    };
    let (old_report, new_report) = (sorted(old)?, sorted(new)?);
    let note = format!(
        "{}: the joints are not in increasing s (s = {} m after s = {} m): both reports were read whole and sorted by s",
        crate::input::file::display_name([old, new][unsorted.side]),
        crate::number::format_f64(unsorted.s[0]),
        crate::number::format_f64(unsorted.s[1]),
    );
    Ok((diff(&old_report, &new_report, options)?, Some(note)))
}

/// The column and option checks of [`diff`].
fn check_options(old: &Report, new: &Report, options: &Options) -> Result<(), Error> {
    check_same_columns(old, new)?;
    for q in Q::ALL {
        let named = options.tolerances.per_quantity[q.index()].is_some()
            || options.max_jump[q.index()].is_some();
        if named && !new.has(q) {
            return Err(Error::Usage(format!(
                "an option names `{}`, but the reports have no {}_left/_right/_jump columns",
                q.name(),
                q.name()
            )));
        }
    }
    Ok(())
}

/// The outcome of `comparison`: its failures and the rails compared.
fn outcome(
    old: &Report,
    new: &Report,
    comparison: Comparison,
    options: &Options,
) -> Result<Diff, Error> {
    let failures = failures(&comparison, new, options.fail_on, &options.max_jump);
    let rails = match options.rails || options.max_rail_kink.is_some() {
        true => Some(rails_change(old, new, options)?),
        false => None,
    };
    Ok(Diff {
        old: (old.path.clone(), old.kind),
        new: (new.path.clone(), new.kind),
        options: options.clone(),
        quantities: new.quantities,
        comparison,
        failures,
        rails,
    })
}

/// The worst rail kinks of two track inputs and whether the change fails:
/// beyond `max_rail_kink`; with `--fail-on worse` a larger kink than the
/// old one's; with `--fail-on any` any change beyond tolerance.
fn rails_change(old: &Report, new: &Report, options: &Options) -> Result<RailsChange, Error> {
    let (Some(o), Some(n)) = (old.worst_rail_kink, new.worst_rail_kink) else {
        let file = if old.worst_rail_kink.is_none() {
            old
        } else {
            new
        };
        return Err(crate::ArgumentError::new(
            if options.max_rail_kink.is_some() { "max_rail_kink" } else { "rails" },
            format!(
                "compares the rails of track inputs (a table, TOML, IFC or LandXML file); {} is a report, which holds no rails",
                file.path.display()
            ),
        )
        .into());
    };
    let kink = |k: Option<RailKink>| k.map_or(0.0, |k| k.kink);
    let (was, now) = (kink(o), kink(n));
    let t = &options.tolerances;
    let changed = (now - was).abs() > t.atol + t.rtol * was.abs().max(now.abs());
    let mrad = |v: f64| crate::number::four_digits(Some(v * 1e3));
    let failure = match options.max_rail_kink {
        Some(limit) if now > limit => Some(format!(
            "the worst rail kink {} mrad exceeds --max-rail-kink {} mrad",
            mrad(now),
            mrad(limit)
        )),
        _ => match options.fail_on {
            FailOn::Worse if changed && now > was => Some(format!(
                "the worst rail kink grows from {} to {} mrad",
                mrad(was),
                mrad(now)
            )),
            FailOn::Any if changed => Some(format!(
                "the worst rail kink changes from {} to {} mrad",
                mrad(was),
                mrad(now)
            )),
            _ => None,
        },
    };
    Ok(RailsChange {
        old: o,
        new: n,
        failure,
    })
}

/// Two reports are only comparable column by column: a quantity one of them lacks is an error, not a change.
fn check_same_columns(old: &Report, new: &Report) -> Result<(), Error> {
    let list = |a: &Report, b: &Report| -> Vec<String> {
        Q::ALL
            .into_iter()
            .filter(|&q| a.has(q) && !b.has(q))
            .map(|q| format!("{}_left/_right/_jump", q.name()))
            .collect()
    };
    let (only_old, only_new) = (list(old, new), list(new, old));
    if only_old.is_empty() && only_new.is_empty() {
        return Ok(());
    }
    let mut what = Vec::new();
    if !only_old.is_empty() {
        what.push(format!(
            "it lacks the columns {} that {} has",
            only_old.join(", "),
            old.path.display()
        ));
    }
    if !only_new.is_empty() {
        what.push(format!(
            "it has the columns {} that {} lacks",
            only_new.join(", "),
            old.path.display()
        ));
    }
    Err(InputError::new(
        &new.path,
        new.header_line,
        0,
        format!(
            "different column sets: {}; expected reports with the same columns \
             (written by the same trackprep version, or give both track inputs)",
            what.join(", and ")
        ),
    )
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn report(path: &str, quantities: [bool; QUANTITY_COUNT]) -> Report {
        Report {
            path: Path::new(path).to_path_buf(),
            kind: SourceKind::JointsCsv,
            header_line: 1,
            quantities,
            joints: Vec::new(),
            worst_rail_kink: None,
        }
    }

    #[test]
    fn different_column_sets_are_an_error_naming_the_missing_columns() {
        let old = report("old.csv", [true; QUANTITY_COUNT]);
        let mut fewer = [true; QUANTITY_COUNT];
        fewer[Q::TauLinear.index()] = false;
        let new = report("new.csv", fewer);
        let e = diff(&old, &new, &Options::default())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("new.csv:1: different column sets: it lacks the columns tau_linear_left/_right/_jump that old.csv has"), "{e}");
        let e = diff(&new, &old, &Options::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("it has the columns tau_linear_left/_right/_jump that new.csv lacks"),
            "{e}"
        );
    }

    #[test]
    fn an_option_on_a_quantity_the_reports_lack_is_an_error() {
        let mut q = [true; QUANTITY_COUNT];
        q[Q::CV.index()] = false;
        let (old, new) = (report("a.csv", q), report("b.csv", q));
        let mut options = Options::default();
        options.max_jump[Q::CV.index()] = Some(1e-4);
        let e = diff(&old, &new, &options).unwrap_err().to_string();
        assert!(e.contains("`c_v`"), "{e}");
    }

    #[test]
    fn column_names_follow_the_report_header() {
        assert_eq!(column_name(Q::PhiFrenet, Side::Jump), "phi_frenet_jump");
        assert_eq!(
            Q::from_name("balance_speed_track"),
            Some(Q::BalanceSpeedTrack)
        );
        assert_eq!(Q::from_name("phi"), None);
    }
}
