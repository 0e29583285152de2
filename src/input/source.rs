//! Reading any track source into track inputs: a CSV segment table, a TOML
//! track file (which names its table), standard input holding either, or an
//! alignment file (IFC, LandXML) read by [`super::import`] with one track per
//! alignment. The only module that knows every input format.

use super::import::{self, FileKind, ImportedAlignment};
use super::{csv, file, toml, Settings, SettingsOverride, TableRow, TrackInput, Units};
use super::{read_csv_text, read_text, table, validate};
use crate::error::{ArgumentError, Error, InputError};
use std::path::{Path, PathBuf};

/// Every track of an input file: one for a segment table or TOML file, one
/// per alignment for an IFC or LandXML file (named by
/// [`import::output_names`]), or only the alignment called `only`.
/// The imported alignments come with the tracks of alignment files.
pub fn read_tracks(
    path: &Path,
    overrides: &SettingsOverride,
    only: Option<&str>,
) -> Result<(Vec<TrackInput>, Vec<ImportedAlignment>), Error> {
    let Some(kind) = FileKind::of(path) else {
        if only.is_some() {
            return Err(ArgumentError::new(
                "alignment",
                format!(
                    "applies to IFC and LandXML files; {} is a segment table",
                    file::display_name(path)
                ),
            )
            .into());
        }
        return Ok((vec![read_track(path, overrides)?], Vec::new()));
    };
    let file = import::read_file(path, kind)?;
    let stem = alignment_file_stem(path);
    let names = import::output_names(&stem, &file.alignments);
    let mut chosen: Vec<(String, ImportedAlignment)> =
        names.into_iter().zip(file.alignments).collect();
    if let Some(want) = only {
        let listed: Vec<String> = chosen.iter().map(|(_, a)| a.label()).collect();
        chosen.retain(|(_, a)| a.name.as_deref() == Some(want));
        match chosen.len() {
            1 => chosen[0].0 = stem,
            0 => {
                return Err(ArgumentError::value(
                    "alignment",
                    want,
                    format!(
                        "{} has no alignment of that name: it has {}",
                        path.display(),
                        listed.join(", ")
                    ),
                )
                .into())
            }
            n => {
                return Err(ArgumentError::value(
                    "alignment",
                    want,
                    format!(
                        "{} has {n} alignments of that name: expected one",
                        path.display()
                    ),
                )
                .into())
            }
        }
    }
    let inputs = chosen
        .iter()
        .map(|(name, a)| a.track_input(path, name, overrides))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((inputs, chosen.into_iter().map(|(_, a)| a).collect()))
}

/// The stem the output names of an alignment file start with.
fn alignment_file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".to_string())
}

/// The output names [`read_tracks`] gives the alignments of the alignment
/// file `path` of `kind` (reading it, without building a track).
pub fn alignment_output_names(path: &Path, kind: FileKind) -> Result<Vec<String>, Error> {
    let file = import::read_file(path, kind)?;
    Ok(import::output_names(
        &alignment_file_stem(path),
        &file.alignments,
    ))
}

/// Reads a track input by its extension: `.toml` as a TOML track file,
/// `.ifc` and `.xml` as alignment files (which must hold one alignment),
/// anything else as a CSV segment table.
///
/// `overrides` replace the file's settings before validation.
///
/// ```
/// use trackprep::input::{read_track, SettingsOverride};
///
/// # fn main() -> Result<(), trackprep::Error> {
/// let input = read_track("data/table1.toml".as_ref(), &SettingsOverride::default())?;
/// assert_eq!(input.name, "table1");
/// let track = input.track();
/// assert_eq!(track.segments().len(), 3);
///
/// // Settings given here win over the file's.
/// let coarse = SettingsOverride {
///     spacing: Some(5.0),
///     ..Default::default()
/// };
/// assert_eq!(read_track("data/table1.toml".as_ref(), &coarse)?.settings.spacing, 5.0);
/// # Ok(()) }
/// ```
pub fn read_track(path: &Path, overrides: &SettingsOverride) -> Result<TrackInput, Error> {
    if FileKind::of(path).is_some() {
        let (mut inputs, alignments) = read_tracks(path, overrides, None)?;
        if inputs.len() != 1 {
            let names: Vec<String> = alignments.iter().map(|a| a.label()).collect();
            return Err(ArgumentError::within(
                "alignment",
                format!(
                    "{} has {} alignments ({}): choose one with ",
                    path.display(),
                    inputs.len(),
                    names.join(", ")
                ),
                " NAME (build, check, diff, plot), or build them all with `trackprep build`",
            )
            .into());
        }
        // A single alignment is named for the file's stem (`output_names`).
        return Ok(inputs.remove(0));
    }
    let is_toml = match file::is_stdin(path) {
        true => looks_like_toml(&read_text(path)?),
        false => {
            check_track_extension(path)?;
            path.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
        }
    };
    let (points_path, rows, settings, locations) = if is_toml {
        let parsed = toml::parse_toml(path, &read_text(path)?)?;
        (
            parsed.points_path,
            parsed.rows,
            parsed.settings,
            parsed.setting_locations,
        )
    } else {
        let text = read_csv_text(path)?;
        let rows = csv::parse_rows(path, &text, &Units::default())?;
        (path.to_path_buf(), rows, Settings::default(), Vec::new())
    };
    let name = match file::is_stdin(path) {
        true => "stdin".to_string(),
        false => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "track".to_string()),
    };
    track_input(
        name,
        path,
        points_path,
        rows,
        settings,
        &locations,
        overrides,
    )
}

/// A segment table held in memory as CSV text (a DataFrame's rows, say),
/// read as a CSV file called `label` would be and named `name`: errors name
/// `label` with the line and field of the text.
pub fn read_table_text(
    label: &Path,
    name: &str,
    text: &str,
    overrides: &SettingsOverride,
) -> Result<TrackInput, Error> {
    let rows = csv::parse_rows(label, text, &Units::default())?;
    track_input(
        name.to_string(),
        label,
        label.to_path_buf(),
        rows,
        Settings::default(),
        &[],
        overrides,
    )
}

/// The track input of rows read from `path`: overrides applied, settings and
/// rows validated, the alignment laid out.
fn track_input(
    name: String,
    path: &Path,
    points_path: PathBuf,
    rows: Vec<TableRow>,
    settings: Settings,
    locations: &[(&'static str, u64, u64)],
    overrides: &SettingsOverride,
) -> Result<TrackInput, Error> {
    let settings = overrides.apply(settings);
    if let Err((name, message)) = validate::check_settings(&settings) {
        // A value from the file is located there; one from the command line is named as an option.
        let located = locations
            .iter()
            .find(|(n, _, _)| *n == name && !overrides.gives(name));
        return Err(match located {
            Some(&(_, line, column)) => InputError::new(path, line, column, message).into(),
            // As InputError shows a whole-file problem, with the argument named.
            None => ArgumentError::within(
                name,
                format!("{}: {message} (", file::display_name(path)),
                ")",
            )
            .into(),
        });
    }
    validate::check_rows(&points_path, &rows, &settings)?;
    let alignment = table::alignment(&points_path, &rows, &settings)?;
    Ok(TrackInput {
        name,
        path: path.to_path_buf(),
        points_path,
        rows,
        settings,
        alignment,
        closures: Vec::new(),
        profile_closures: Vec::new(),
        cant_closures: Vec::new(),
        notes: Vec::new(),
    })
}

/// Whether a track input read from standard input is TOML rather than CSV:
/// its first line that is neither blank nor a comment is a `[table]` header
/// or a `key = value` pair, which no segment-table header is.
fn looks_like_toml(text: &str) -> bool {
    let Some(first) = text
        .lines()
        .map(|l| l.trim_start_matches('\u{feff}').trim())
        .find(|l| !l.is_empty() && !l.starts_with('#'))
    else {
        return false;
    };
    first.starts_with('[')
        || first.split_once('=').is_some_and(|(key, _)| {
            let key = key.trim();
            !key.is_empty()
                && key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '"'))
        })
}

/// The file kinds trackprep writes or knows that are not track inputs, by
/// extension, with the command that reads each: a clear refusal instead of
/// "unknown column" or "not UTF-8 text".
const NOT_TRACK_INPUTS: [(&str, &str); 6] = [
    (
        "mcap",
        "an MCAP file: `trackprep export` turns it back into CSV; inspect, diff and plot read it",
    ),
    ("json", "a JSON file"),
    ("parquet", "a Parquet file"),
    ("png", "an image"),
    ("svg", "an image"),
    ("zip", "an archive"),
];

/// Refuses a file whose extension says it is not a track input.
fn check_track_extension(path: &Path) -> Result<(), Error> {
    let Some(ext) = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
    else {
        return Ok(());
    };
    match NOT_TRACK_INPUTS.iter().find(|(e, _)| *e == ext) {
        Some((_, what)) => Err(InputError::new(
            path,
            0,
            0,
            format!(
                "is {what}: expected a track input, a CSV segment table (.csv) or a TOML track file (.toml)"
            ),
        )
        .into()),
        None => Ok(()),
    }
}
