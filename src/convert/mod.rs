//! `convert`: survey files in other layouts, or sampled geometry, to segment
//! tables, node files and discontinuity reports, many files at a time.
//!
//! One file goes through the `build` pipeline: its rows are read with the
//! layout that fits its header ([`layout`]), fitted to a segment table if they
//! are samples ([`sampled`]), checked with the table rules, and written with
//! [`crate::build::Build`], plus `<name>.table.csv`, the table in SI
//! columns. [`batch`] runs the files in parallel and summarises them.

pub mod batch;
pub mod layout;
pub mod sampled;

use crate::build::{Build, OutputOptions};
use crate::columns::{JointRow, Q};
use crate::error::Error;
use crate::format::{Inputs, OutputLock, OutputSet};
use crate::input::validate::check_points;
use crate::input::{read_csv_text, read_track, Settings, SettingsOverride, TableRow, TrackInput};
use crate::number::three_digits_with_exponent;
use layout::{InputKind, Mapping};
use std::path::{Path, PathBuf};

/// How a batch converts its files.
#[derive(Debug, Clone)]
pub struct Options {
    /// Folder of all outputs.
    pub out_dir: PathBuf,
    /// Settings given on the command line.
    pub overrides: SettingsOverride,
    /// Formats of the node and joint outputs.
    pub output: OutputOptions,
    /// The batch's mapping file, if any.
    pub mapping: Option<Mapping>,
    /// Every CSV file is sampled geometry (`--sampled`).
    pub sampled: bool,
    /// Settings of the sampled fit.
    pub fit: sampled::FitOptions,
    /// Convert even files whose outputs are up to date.
    pub force: bool,
    /// Worker threads; `None` for one per core.
    pub jobs: Option<usize>,
    /// The report quantity whose largest |jump| names a file's worst joint.
    pub worst: Q,
    /// The closure tolerances of an alignment file's segments: distance [m] and angle [rad].
    pub closure: (f64, f64),
    /// Also write the Parquet outputs as one partitioned dataset (`--dataset`, [`crate::format::dataset`]).
    pub dataset: bool,
}

/// The closure tolerances `build` warns beyond by default: 1 mm and 1 µrad.
pub const CLOSURE_TOLERANCES: (f64, f64) = (1e-3, 1e-6);

/// What a file was read as, for the summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// A trackprep TOML track file.
    Toml,
    /// A CSV file in the named layout (`si`, `metric`, `us`, `mapping`), a table or samples.
    Csv(&'static str, InputKind),
    /// An IFC or LandXML alignment file: every alignment built, no segment table.
    Alignment(crate::input::import::FileKind),
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Source::Toml => f.write_str("toml"),
            Source::Csv(layout, kind) => write!(f, "{kind} ({layout})"),
            Source::Alignment(crate::input::import::FileKind::Ifc) => f.write_str("ifc"),
            Source::Alignment(crate::input::import::FileKind::LandXml) => f.write_str("landxml"),
        }
    }
}

/// The joint with the largest |jump| of the chosen quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstJoint {
    /// Index of the joint's point in the table.
    pub index: usize,
    /// Its arc length [m].
    pub s: f64,
    /// The jump, right − left, in the quantity's unit.
    pub jump: f64,
    /// Whether the joint is a vertical curve on straight track, where a
    /// Frenet quantity jumps whatever the horizontal geometry
    /// ([`crate::report::frenet_turns_vertical`]); chosen only where every joint is one.
    pub frenet_vertical: bool,
}

/// A converted file.
#[derive(Debug, Clone)]
pub struct Converted {
    /// Number of segments of the table.
    pub segments: usize,
    /// Track length [m].
    pub length: f64,
    /// The worst joint, if any joint has the quantity defined on both sides.
    pub worst: Option<WorstJoint>,
    /// The fit, for sampled geometry.
    pub fit: Option<sampled::Fit>,
    /// Files written, in order.
    pub written: Vec<PathBuf>,
    /// What `build` would warn about: each with the name of the track it is
    /// about where the file holds several (alignments), else `None`.
    pub warnings: Vec<(Option<String>, crate::report::Warning)>,
}

/// The output name of a source: its file stem (`survey.csv` → `survey`).
pub fn output_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".to_string())
}

/// The files converting `name` writes into `out_dir` under `output`, the segment table last.
pub fn output_paths(name: &str, out_dir: &Path, output: &OutputOptions) -> Vec<PathBuf> {
    let mut paths = crate::build::output_paths(name, out_dir, output);
    paths.push(out_dir.join(format!("{name}.table.csv")));
    paths
}

/// [`output_paths`], with the dataset's partition files first where `options.dataset`.
pub fn batch_output_paths(name: &str, options: &Options) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    if options.dataset {
        paths.extend(
            crate::format::dataset::partitions(name, &options.out_dir, &options.output)
                .into_iter()
                .map(|(_, part)| part),
        );
    }
    paths.extend(output_paths(name, &options.out_dir, &options.output));
    paths
}

/// Whether `path` is a TOML track file (by its extension).
pub fn is_toml(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// A file that could not be converted: what it was read as, when that is known, and why.
#[derive(Debug)]
pub struct Failure {
    /// What the file was read as, if reading got that far.
    pub source: Option<Source>,
    /// The error, naming file, line and column.
    pub error: Error,
}

/// A source read and validated, not yet built.
#[derive(Debug, Clone)]
pub struct ReadSource {
    /// What it was read as.
    pub source: Source,
    /// The validated input (for sampled geometry, the fitted table).
    pub input: TrackInput,
    /// The fit, for sampled geometry.
    pub fit: Option<sampled::Fit>,
}

/// Reads a source as what it is and validates it; nothing is written.
pub fn read_source(path: &Path, options: &Options) -> Result<ReadSource, Failure> {
    read_source_with_progress(path, options, &|_| {})
}

/// [`read_source`], reporting the fraction done of a sampled fit to `progress`.
pub fn read_source_with_progress(
    path: &Path,
    options: &Options,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<ReadSource, Failure> {
    let unknown = |error: Error| Failure {
        source: None,
        error,
    };
    if is_toml(path) {
        let input = read_track(path, &options.overrides).map_err(|error| Failure {
            source: Some(Source::Toml),
            error,
        })?;
        return Ok(ReadSource {
            source: Source::Toml,
            input,
            fit: None,
        });
    }
    let text = read_csv_text(path).map_err(unknown)?;
    let read = layout::read_points(path, &text, options.mapping.as_ref().map(|m| &m.layout))
        .map_err(unknown)?;
    let kind = if options.sampled {
        InputKind::Sampled
    } else {
        read.kind
    };
    let source = Source::Csv(read.layout, kind);
    let fail = |error: Error| Failure {
        source: Some(source),
        error,
    };
    let settings = options.overrides.apply(Settings::default());
    let name = output_name(path);
    let (input, fit) = match kind {
        InputKind::Table => (
            TrackInput::from_rows(&name, path, read.rows, settings).map_err(|e| fail(e.into()))?,
            None,
        ),
        InputKind::Sampled => {
            let samples = read.points(path).map_err(|e| fail(e.into()))?;
            check_points(path, &samples, &settings).map_err(|e| fail(e.into()))?;
            let fit = sampled::fit_with_progress(path, &samples, &options.fit, progress)
                .map_err(|e| fail(e.into()))?;
            let input = TrackInput::from_points(&name, path, &fit.points, settings)
                .map_err(|e| fail(e.into()))?;
            (input, Some(fit))
        }
    };
    Ok(ReadSource { source, input, fit })
}

/// Converts one source: reads it, builds it and writes its outputs into the
/// folder `lock` holds as one output set, the segment table last; none of
/// them may replace one of `inputs` (every file the batch reads). Nothing is
/// written unless the source is valid and every output was written whole.
pub fn convert_file(
    path: &Path,
    options: &Options,
    lock: &OutputLock,
    inputs: &Inputs,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<(Source, Converted), Failure> {
    if let Some(kind) = crate::input::import::FileKind::of(path) {
        return convert_alignments(path, kind, options, lock, inputs);
    }
    let ReadSource { source, input, fit } = read_source_with_progress(path, options, progress)?;
    let fail = |error: Error| Failure {
        source: Some(source),
        error,
    };
    // A CSV table cannot carry polynomial laws (TOML only): refuse, not drop them.
    if let Some(row) = input
        .rows
        .iter()
        .find(|r| r.c_h_poly.is_some() || r.cant_poly.is_some())
    {
        return Err(fail(
            crate::error::InputError::new(
                &input.points_path,
                row.origin.line,
                1,
                "polynomial laws (c_h_coefficients, cant_coefficients) cannot be written to a CSV table: \
                 build this track with `trackprep build`, which reads them",
            )
            .into(),
        ));
    }
    let mut set = OutputSet::new(lock, inputs);
    let table_path = set.path(&format!("{}.table.csv", input.name));
    set.claim(
        std::slice::from_ref(&table_path),
        &crate::input::file::display_name(path),
    )
    .map_err(fail)?;
    let text = table_text(path, source, &input.rows, fit.as_ref());
    let outcome = Build::of_inputs(vec![input])
        .output(options.output.clone())
        .stage(&mut set)
        .map_err(fail)?
        .remove(0);
    if options.dataset {
        crate::format::dataset::stage_partitions(
            &mut set,
            [outcome.input.name.as_str()],
            &options.output,
            &crate::input::file::display_name(path),
        )
        .map_err(fail)?;
    }
    set.stage_bytes(&table_path, text.as_bytes())
        .map_err(fail)?;
    let written = set.commit().map_err(fail)?;
    Ok((
        source,
        Converted {
            segments: outcome.segments,
            length: outcome.length,
            worst: outcome.joints.worst(options.worst),
            fit,
            written,
            warnings: outcome.warnings.into_iter().map(|w| (None, w)).collect(),
        },
    ))
}

/// Converts an IFC or LandXML file: every alignment built into the folder
/// `lock` holds, all of them as one output set (no segment table: the
/// alignment's shapes and stations are the file's own).
fn convert_alignments(
    path: &Path,
    kind: crate::input::import::FileKind,
    options: &Options,
    lock: &OutputLock,
    inputs: &Inputs,
) -> Result<(Source, Converted), Failure> {
    let source = Source::Alignment(kind);
    let fail = |error: Error| Failure {
        source: Some(source),
        error,
    };
    let (tracks, alignments) =
        crate::input::read_tracks(path, &options.overrides, None).map_err(fail)?;
    let mut set = OutputSet::new(lock, inputs);
    let (mut segments, mut length, mut worst) = (0, 0.0, None);
    let mut warnings = Vec::new();
    let outcomes = Build::of_inputs(tracks)
        .output(options.output.clone())
        .stage(&mut set)
        .map_err(fail)?;
    if options.dataset {
        crate::format::dataset::stage_partitions(
            &mut set,
            outcomes.iter().map(|o| o.input.name.as_str()),
            &options.output,
            &crate::input::file::display_name(path),
        )
        .map_err(fail)?;
    }
    let several = outcomes.len() > 1;
    for (outcome, alignment) in outcomes.into_iter().zip(&alignments) {
        segments += outcome.segments;
        length += outcome.length;
        let (_, closure) = crate::input::closure::alignment_report(
            &alignment.label(),
            &outcome.input,
            options.closure.0,
            options.closure.1,
        );
        let name = several.then(|| outcome.input.name.clone());
        warnings.extend(
            outcome
                .warnings
                .into_iter()
                .chain(closure)
                .map(|w| (name.clone(), w)),
        );
        worst = WorstJoint::worse(worst, outcome.joints.worst(options.worst));
    }
    let written = set.commit().map_err(fail)?;
    Ok((
        source,
        Converted {
            segments,
            length,
            worst,
            fit: None,
            written,
            warnings,
        },
    ))
}

/// The report quantities that come from the Frenet frame, which turns
/// vertical on straight track wherever C_V ≠ 0.
const FRENET_QUANTITIES: [Q; 4] = [Q::PhiFrenet, Q::TauFrenet, Q::NZ, Q::BalanceSpeedFrenet];

/// The joint with the largest |jump| of `quantity`; the first of equals.
/// For a Frenet quantity, vertical curves on straight track (a π/2 jump of
/// φ_frenet at each) would hide every spiral joint, so they count only
/// where the track has no other joint.
pub fn worst_joint(joints: &[JointRow], quantity: Q) -> Option<WorstJoint> {
    joints
        .iter()
        .fold(None, |worst, j| worse_joint(worst, j, quantity))
}

/// [`worst_joint`] one joint at a time: `worst` so far, or `j` where it is worse.
pub fn worse_joint(worst: Option<WorstJoint>, j: &JointRow, quantity: Q) -> Option<WorstJoint> {
    let frenet = FRENET_QUANTITIES.contains(&quantity);
    let Some(jump) = j.jump(quantity) else {
        return worst;
    };
    let candidate = WorstJoint {
        index: j.index,
        s: j.s,
        jump,
        frenet_vertical: frenet && crate::report::frenet_turns_vertical(j),
    };
    WorstJoint::worse(worst, Some(candidate))
}

impl WorstJoint {
    /// The worse of two (`a` where they are equal): the worst joint of two
    /// stretches of joints from the worst of each, the earlier stretch first.
    pub fn worse(a: Option<WorstJoint>, b: Option<WorstJoint>) -> Option<WorstJoint> {
        match (a, b) {
            (None, b) => b,
            (a, None) => a,
            (Some(w), Some(c)) => {
                let better = match w.frenet_vertical != c.frenet_vertical {
                    true => w.frenet_vertical,
                    false => c.jump.abs() > w.jump.abs(),
                };
                Some(if better { c } else { w })
            }
        }
    }
}

/// The segment table in SI columns, with `#` comment lines saying where it
/// came from and, for a fit, its residuals (`build` reads it back as is).
pub fn table_text(
    path: &Path,
    source: Source,
    rows: &[TableRow],
    fit: Option<&sampled::Fit>,
) -> String {
    let mut text = format!(
        "# trackprep convert: segment table of {} ({source})\n{}\n",
        path.display(),
        batch::source_stamp(path)
    );
    if let Some(fit) = fit {
        text.push_str(&format!(
            "# fitted to {} samples: {}, {}\n",
            fit.samples,
            crate::report::counted(rows.len(), "point", "points"),
            crate::report::counted(rows.len() - 1, "segment", "segments")
        ));
        for r in &fit.residuals {
            text.push_str(&format!(
                "# residual {}: rms {}, max {}, noise estimate {} (SI units)\n",
                r.name,
                three_digits_with_exponent(r.rms),
                three_digits_with_exponent(r.max),
                three_digits_with_exponent(r.noise)
            ));
        }
    }
    text.push_str(&crate::input::csv::table_text(rows));
    text
}
