//! The segment table: points of geometry change, their settings and units.
//!
//! A table is read from CSV ([`csv`]) or TOML ([`toml`]); values in declared
//! US customary units are converted to SI ([`units`]) before the rules of
//! SPEC section 1 are checked ([`validate`]). Every problem is an
//! [`InputError`] naming file, line and column.

pub mod csv;
pub mod file;
pub mod toml;
pub mod units;
pub mod validate;

use crate::error::{Error, InputError};
use std::path::{Path, PathBuf};

pub use file::read_text;
pub use units::Units;

/// One row of the segment table, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TablePoint {
    /// Arc length s [m].
    pub s: f64,
    /// Horizontal curvature C_H [1/m], > 0 turning left.
    pub curvature: f64,
    /// Super-elevation (cant height) e [m], signed like the curvature it balances.
    pub superelevation: f64,
    /// Vertical-development angle θ [rad].
    pub theta: f64,
    /// Where the row is in its file, for error messages.
    pub origin: Location,
}

/// A row's place in its file: line, and the column of each quantity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Location {
    /// 1-based line.
    pub line: u64,
    /// 1-based column of `s`.
    pub s_column: u64,
    /// 1-based column of the curvature quantity.
    pub curvature_column: u64,
    /// 1-based column of `superelevation`.
    pub superelevation_column: u64,
}

/// How the track bank angle φ_t follows from the super-elevation e and the cant base B.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum BankFormula {
    /// φ_t = asin(e/B): B is the distance between the rail contact points (SPEC default).
    #[default]
    Asin,
    /// φ_t = atan(e/B): B is the horizontal projection of that distance.
    Atan,
}

/// Settings of a build (SPEC section 1), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Largest node interval [m].
    pub spacing: f64,
    /// Cant base B [m].
    pub cant_base: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
    /// Position of the first point [m].
    pub origin: [f64; 3],
    /// Heading ψ0 at the first point [rad], counter-clockwise from +x.
    pub heading: f64,
    /// asin or atan for φ_t.
    pub bank_formula: BankFormula,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            spacing: 1.0,
            cant_base: 1.5,
            gravity: 9.81,
            origin: [0.0; 3],
            heading: 0.0,
            bank_formula: BankFormula::Asin,
        }
    }
}

/// Settings given on the command line; each overrides the input file's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SettingsOverride {
    /// `--spacing`.
    pub spacing: Option<f64>,
    /// `--cant-base`.
    pub cant_base: Option<f64>,
    /// `--gravity`.
    pub gravity: Option<f64>,
    /// `--bank-formula`.
    pub bank_formula: Option<BankFormula>,
}

impl SettingsOverride {
    /// Whether the setting called `name` (as in `[settings]`) is given here.
    pub fn gives(&self, name: &str) -> bool {
        match name {
            "spacing" => self.spacing.is_some(),
            "cant_base" => self.cant_base.is_some(),
            "gravity" => self.gravity.is_some(),
            "bank_formula" => self.bank_formula.is_some(),
            _ => false,
        }
    }

    /// `base` with every setting given here replacing its value.
    pub fn apply(&self, mut base: Settings) -> Settings {
        if let Some(v) = self.spacing {
            base.spacing = v;
        }
        if let Some(v) = self.cant_base {
            base.cant_base = v;
        }
        if let Some(v) = self.gravity {
            base.gravity = v;
        }
        if let Some(v) = self.bank_formula {
            base.bank_formula = v;
        }
        base
    }
}

/// A validated track input: the points, the file they came from, and the settings.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackInput {
    /// The output name: the input file's stem (`table1.toml` → `table1`).
    pub name: String,
    /// The file the user named (the TOML, or the CSV).
    pub path: PathBuf,
    /// The file the points were read from (the CSV a TOML refers to, or `path`).
    pub points_path: PathBuf,
    /// At least two points, s strictly increasing, |e| < B.
    pub points: Vec<TablePoint>,
    /// Settings after command-line overrides.
    pub settings: Settings,
}

/// Reads a track input by its extension: `.toml` as a TOML track file, anything else as a CSV segment table.
///
/// `overrides` replace the file's settings before validation.
pub fn read_track(path: &Path, overrides: &SettingsOverride) -> Result<TrackInput, Error> {
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let (points_path, points, settings, locations) = if is_toml {
        let parsed = toml::read_toml(path)?;
        (
            parsed.points_path,
            parsed.points,
            parsed.settings,
            parsed.setting_locations,
        )
    } else {
        let text = read_text(path)?;
        let points = csv::parse_table(path, &text, &Units::default())?;
        (path.to_path_buf(), points, Settings::default(), Vec::new())
    };
    let settings = overrides.apply(settings);
    if let Err((name, message)) = validate::check_settings(&settings) {
        // A value from the file is located there; one from the command line is named as an option.
        let located = locations
            .iter()
            .find(|(n, _, _)| *n == name && !overrides.gives(name));
        return Err(match located {
            Some(&(_, line, column)) => InputError::new(path, line, column, message),
            None => InputError::new(
                path,
                0,
                0,
                format!("{message} (--{})", name.replace('_', "-")),
            ),
        }
        .into());
    }
    validate::check_points(&points_path, &points, &settings)?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".to_string());
    Ok(TrackInput {
        name,
        path: path.to_path_buf(),
        points_path,
        points,
        settings,
    })
}

/// Where each line of a text starts, for many byte offset → line and column
/// look-ups (one per TOML value) in logarithmic time each.
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    /// The index of `text`.
    pub(crate) fn new(text: &'a str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex { text, starts }
    }

    /// 1-based line and column (in characters) of byte `offset`, as [`line_column`] gives them.
    pub(crate) fn locate(&self, offset: usize) -> (u64, u64) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let column = self.text[start..offset].chars().count() as u64 + 1;
        (line as u64, column)
    }
}

/// 1-based line and column (in characters) of a byte offset in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (u64, u64) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() as u64 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() as u64 + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one() {
        let text = "a,b\n1,2\nxy,z";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (2, 1));
        assert_eq!(line_column(text, 10), (3, 3));
        let index = LineIndex::new(text);
        for offset in 0..=text.len() + 2 {
            assert_eq!(index.locate(offset), line_column(text, offset), "{offset}");
        }
    }

    #[test]
    fn overrides_replace_only_given_settings() {
        let o = SettingsOverride {
            spacing: Some(0.25),
            ..Default::default()
        };
        let s = o.apply(Settings::default());
        assert_eq!(s.spacing, 0.25);
        assert_eq!(s.cant_base, 1.5);
    }
}
