//! Track inputs: the segment table (points of geometry change, their
//! settings and units) and the alignment files, read into tracks.
//!
//! [`source`] reads any file into track inputs ([`read_track`],
//! [`read_tracks`]). A table is read from CSV ([`csv`]) or TOML ([`toml`]);
//! values in declared US customary units are converted to SI ([`units`])
//! before the rules of SPEC sections 1 and 6 are checked ([`validate`]) and
//! the rows become the geometry's alignment ([`table`]). IFC and LandXML
//! files are read by [`import`], which lays their alignments out directly;
//! their closures ([`closure`]) travel with the track inputs. Every problem
//! is an [`InputError`] naming file, line and column.
//!
//! The types here (rows, settings, [`TrackInput`]) depend on no reader;
//! only [`source`] knows every format.

pub mod closure;
pub mod csv;
pub mod file;
pub mod import;
pub mod pick;
pub mod source;
pub mod table;
pub mod toml;
pub mod units;
pub mod validate;

use crate::error::InputError;
use crate::geometry::alignment::{Alignment, TrackSettings};
use crate::geometry::shape::Shape;
use std::path::{Path, PathBuf};

pub use crate::geometry::alignment::{
    BankFormula, BankInterpolation, CantPivot, Placement, Stationing,
};
pub use file::{read_csv_text, read_text};
pub use pick::read_track_named;
pub use source::{alignment_output_names, read_table_text, read_track, read_tracks};
pub use units::Units;

/// A row of a segment table with every quantity given and the default shapes:
/// what a survey sample or a fitted table is. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TablePoint {
    /// Station s [m].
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

/// A point's place in its file: line, and the column of each quantity.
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

/// The law a row's `transition` names for the horizontal element starting there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// A curvature law f(ξ) (SPEC section 6).
    Shape(Shape),
    /// The cubic parabola y = x³/(6RL) (IFC CUBIC).
    Cubic,
    /// The Finnish biquadratic parabola (InfraModel `biquadraticParabola`).
    BiquadraticParabola,
}

impl Transition {
    /// The transition a table names (case-insensitive), or `None`.
    pub fn from_name(name: &str) -> Option<Transition> {
        if name.trim().eq_ignore_ascii_case("cubic") {
            Some(Transition::Cubic)
        } else if name.trim().eq_ignore_ascii_case("biquadratic_parabola") {
            Some(Transition::BiquadraticParabola)
        } else {
            Shape::from_name(name).map(Transition::Shape)
        }
    }

    /// The name tables use.
    pub fn name(self) -> &'static str {
        match self {
            Transition::Shape(s) => s.name(),
            Transition::Cubic => "cubic",
            Transition::BiquadraticParabola => "biquadratic_parabola",
        }
    }
}

/// The vertical law a row's `vertical` names for the vertical element starting there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VerticalKind {
    /// θ linear in the arc length: a circular arc, or a constant gradient.
    #[default]
    Arc,
    /// tan θ linear in the horizontal distance.
    Parabola,
    /// C_V linear along the element, from the row's `c_v`.
    Clothoid,
}

impl VerticalKind {
    /// The kind a table names (case-insensitive), or `None`.
    pub fn from_name(name: &str) -> Option<VerticalKind> {
        Some(match name.trim().to_ascii_lowercase().as_str() {
            "" | "arc" | "circular" | "gradient" => VerticalKind::Arc,
            "parabola" | "parabolic" => VerticalKind::Parabola,
            "clothoid" => VerticalKind::Clothoid,
            _ => return None,
        })
    }

    /// The name tables use.
    pub fn name(self) -> &'static str {
        match self {
            VerticalKind::Arc => "arc",
            VerticalKind::Parabola => "parabola",
            VerticalKind::Clothoid => "clothoid",
        }
    }
}

/// A field of a table row, for locating messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The station.
    S,
    /// The curvature (or degree, or radius).
    Curvature,
    /// The super-elevation.
    Superelevation,
    /// θ (or grade).
    Theta,
    /// The horizontal transition shape.
    Transition,
    /// The cant transition shape.
    CantTransition,
    /// The Viennese bend's centre-of-gravity height.
    H,
    /// The vertical law.
    Vertical,
    /// The vertical clothoid's curvature.
    CV,
    /// The line speed from the row on.
    Speed,
    /// The coefficients of a polynomial C_H from the row on.
    CHCoefficients,
    /// The coefficients of a polynomial cant from the row on.
    CantCoefficients,
}

/// Number of [`Field`]s.
const FIELDS: usize = 12;

/// A row's place in its file: its line and the column of each field (0 where absent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RowLocation {
    /// 1-based line.
    pub line: u64,
    /// 1-based column of each [`Field`], in declaration order; 0 where the
    /// file has no such field (32 bits: a row is held for every table row).
    pub columns: [u32; FIELDS],
    /// The line of each field where it is not the row's (a TOML point's
    /// keys on lines of their own); 0 for the row's line.
    pub lines: [u32; FIELDS],
}

impl RowLocation {
    /// The column of `field`.
    pub fn column(&self, field: Field) -> u64 {
        u64::from(self.columns[field as usize])
    }

    /// The line of `field`: its own, or the row's.
    pub fn line_of(&self, field: Field) -> u64 {
        match self.lines[field as usize] {
            0 => self.line,
            l => u64::from(l),
        }
    }

    /// Sets the column of `field` (beyond 32 bits, the largest column).
    pub fn set(&mut self, field: Field, column: u64) {
        self.columns[field as usize] = u32::try_from(column).unwrap_or(u32::MAX);
    }

    /// Sets the line and column of `field` (beyond 32 bits, the largest).
    pub fn set_at(&mut self, field: Field, line: u64, column: u64) {
        self.lines[field as usize] = u32::try_from(line).unwrap_or(u32::MAX);
        self.columns[field as usize] = u32::try_from(column).unwrap_or(u32::MAX);
    }
}

impl From<Location> for RowLocation {
    fn from(l: Location) -> Self {
        let mut r = RowLocation {
            line: l.line,
            ..RowLocation::default()
        };
        r.set(Field::S, l.s_column);
        r.set(Field::Curvature, l.curvature_column);
        r.set(Field::Superelevation, l.superelevation_column);
        r
    }
}

/// One row of a segment table as read (SPEC sections 1 and 6), SI units: a
/// station and whichever quantities have a breakpoint there. An empty field
/// means the quantity continues through the row along its element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TableRow {
    /// Station s [m] (the horizontal distance u with horizontal stationing).
    pub s: f64,
    /// Horizontal curvature C_H [1/m] at a horizontal breakpoint.
    pub curvature: Option<f64>,
    /// Cant e [m] at a cant breakpoint.
    pub superelevation: Option<f64>,
    /// θ [rad] at a vertical breakpoint.
    pub theta: Option<f64>,
    /// Law of the horizontal element starting here (default: the clothoid).
    pub transition: Option<Transition>,
    /// Law of the cant element starting here (default: linear).
    pub cant_transition: Option<Shape>,
    /// Centre-of-gravity height h [m] of a Viennese bend starting here.
    pub h: Option<f64>,
    /// Law of the vertical element starting here (default: a circular arc).
    pub vertical: Option<VerticalKind>,
    /// C_V [1/m] at the start of a vertical clothoid starting here.
    pub c_v: Option<f64>,
    /// The line speed [m/s] from this row to the next row that gives one
    /// (read by `trackprep check`; the geometry does not use it).
    pub speed: Option<f64>,
    /// C_H [1/m] as a polynomial in ξ over the horizontal element starting
    /// here (TOML `c_h_coefficients`, a blend `trackprep smooth` writes).
    pub c_h_poly: Option<crate::geometry::polynomial::Polynomial>,
    /// e [m] as a polynomial in ξ over the cant element starting here (TOML `cant_coefficients`).
    pub cant_poly: Option<crate::geometry::polynomial::Polynomial>,
    /// Where the row is in its file.
    pub origin: RowLocation,
}

impl From<TablePoint> for TableRow {
    fn from(p: TablePoint) -> Self {
        let mut origin = RowLocation::from(p.origin);
        if origin.column(Field::Theta) == 0 {
            origin.set(Field::Theta, origin.column(Field::Superelevation));
        }
        TableRow {
            s: p.s,
            curvature: Some(p.curvature),
            superelevation: Some(p.superelevation),
            theta: Some(p.theta),
            origin,
            ..TableRow::default()
        }
    }
}

impl TableRow {
    /// The row as a fully given point, if it is one (every quantity given, default shapes).
    pub fn point(&self) -> Option<TablePoint> {
        let plain = self
            .transition
            .is_none_or(|t| t == Transition::Shape(Shape::Linear))
            && self.cant_transition.is_none_or(|s| s == Shape::Linear)
            && self.vertical.is_none_or(|v| v == VerticalKind::Arc)
            && self.h.is_none()
            && self.c_v.is_none();
        Some(TablePoint {
            s: self.s,
            curvature: self.curvature?,
            superelevation: self.superelevation?,
            theta: self.theta.unwrap_or(0.0),
            origin: Location {
                line: self.origin.line,
                s_column: self.origin.column(Field::S),
                curvature_column: self.origin.column(Field::Curvature),
                superelevation_column: self.origin.column(Field::Superelevation),
            },
        })
        .filter(|_| plain)
    }
}

/// Settings of a build (SPEC sections 1 and 6), SI units.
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
    /// Whether φ_t or the cant follows the cant shape.
    pub bank_interpolation: BankInterpolation,
    /// Whether stations are arc lengths or horizontal distances.
    pub stationing: Stationing,
    /// The line the track is canted about: where the rails lie (SPEC section 7).
    pub cant_pivot: CantPivot,
    /// Where an alignment file's elements are laid out (no effect on a segment table).
    pub placement: Placement,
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
            bank_interpolation: BankInterpolation::Angle,
            stationing: Stationing::Arc,
            cant_pivot: CantPivot::Centreline,
            placement: Placement::Stated,
        }
    }
}

impl Settings {
    /// The settings the geometry needs (all but the node spacing).
    pub fn track_settings(&self) -> TrackSettings {
        TrackSettings {
            cant_base: self.cant_base,
            gravity: self.gravity,
            origin: self.origin,
            heading: self.heading,
            bank_formula: self.bank_formula,
            bank_interpolation: self.bank_interpolation,
            stationing: self.stationing,
            cant_pivot: self.cant_pivot,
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
    /// `--bank-interpolation`.
    pub bank_interpolation: Option<BankInterpolation>,
    /// `--stationing`.
    pub stationing: Option<Stationing>,
    /// `--cant-pivot`.
    pub cant_pivot: Option<CantPivot>,
    /// `--placement`.
    pub placement: Option<Placement>,
}

impl SettingsOverride {
    /// Whether the setting called `name` (as in `[settings]`) is given here.
    pub fn gives(&self, name: &str) -> bool {
        match name {
            "spacing" => self.spacing.is_some(),
            "cant_base" => self.cant_base.is_some(),
            "gravity" => self.gravity.is_some(),
            "bank_formula" => self.bank_formula.is_some(),
            "bank_interpolation" => self.bank_interpolation.is_some(),
            "stationing" => self.stationing.is_some(),
            "cant_pivot" => self.cant_pivot.is_some(),
            "placement" => self.placement.is_some(),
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
        if let Some(v) = self.bank_interpolation {
            base.bank_interpolation = v;
        }
        if let Some(v) = self.stationing {
            base.stationing = v;
        }
        if let Some(v) = self.cant_pivot {
            base.cant_pivot = v;
        }
        if let Some(v) = self.placement {
            base.placement = v;
        }
        base
    }
}

/// A validated track input: the rows, the file they came from, the settings
/// and the alignment they make.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackInput {
    /// The output name: the input file's stem (`table1.toml` → `table1`).
    pub name: String,
    /// The file the user named (the TOML, or the CSV).
    pub path: PathBuf,
    /// The file the rows were read from (the CSV a TOML refers to, or `path`).
    pub points_path: PathBuf,
    /// At least two rows, s strictly increasing, |e| < B.
    pub rows: Vec<TableRow>,
    /// Settings after command-line overrides.
    pub settings: Settings,
    /// The horizontal, vertical and cant layouts of the rows.
    pub alignment: Alignment,
    /// Of an alignment file: the misfit of every stated horizontal segment
    /// start after the first against the integrated track (empty otherwise).
    pub closures: Vec<closure::Closure>,
    /// Of an IFC file: the misfit of every stated vertical segment start
    /// after the first (height [m], gradient angle [rad]) against the
    /// integrated profile ([`import::ImportedAlignment::profile_closure`]).
    pub profile_closures: Vec<closure::Closure>,
    /// Of an alignment file: the jump of the cant e [m] where each cant
    /// element starts, against the end of the one before
    /// ([`import::ImportedAlignment::cant_closure`]).
    pub cant_closures: Vec<closure::Closure>,
    /// Of an alignment file: where it contradicts itself and which reading
    /// is built, with the line of the item ([`import::ImportedAlignment::notes`]).
    pub notes: Vec<(u64, String)>,
}

impl TrackInput {
    /// A track input made in memory (a fitted or generated table): the rows
    /// are checked as a file's are, `path` names them in messages.
    pub fn from_rows(
        name: &str,
        path: &Path,
        rows: Vec<TableRow>,
        settings: Settings,
    ) -> Result<TrackInput, InputError> {
        validate::check_settings(&settings).map_err(|(_, m)| InputError::new(path, 0, 0, m))?;
        validate::check_rows(path, &rows, &settings)?;
        let alignment = table::alignment(path, &rows, &settings)?;
        Ok(TrackInput {
            name: name.to_string(),
            path: path.to_path_buf(),
            points_path: path.to_path_buf(),
            rows,
            settings,
            alignment,
            closures: Vec::new(),
            profile_closures: Vec::new(),
            cant_closures: Vec::new(),
            notes: Vec::new(),
        })
    }

    /// [`TrackInput::from_rows`] of fully given points.
    pub fn from_points(
        name: &str,
        path: &Path,
        points: &[TablePoint],
        settings: Settings,
    ) -> Result<TrackInput, InputError> {
        Self::from_rows(
            name,
            path,
            points.iter().copied().map(TableRow::from).collect(),
            settings,
        )
    }

    /// The track of the input.
    pub fn track(&self) -> crate::geometry::Track {
        crate::geometry::Track::new(&self.alignment)
    }

    /// The track integrated as one curve from the first point, whatever the
    /// placement: what the closure of an alignment file is measured against.
    pub fn integrated_track(&self) -> crate::geometry::Track {
        crate::geometry::Track::integrated(&self.alignment)
    }
}

/// The track of fully given `points` (a generated or fitted table), checked
/// as a file's table is; errors name the file `"points"`.
pub fn track_of(
    points: &[TablePoint],
    settings: Settings,
) -> Result<crate::geometry::Track, InputError> {
    Ok(TrackInput::from_points("points", Path::new("points"), points, settings)?.track())
}

/// Where each line of a text starts, for many byte offset → line and column
/// look-ups (one per TOML value, one per LandXML element) in logarithmic
/// time each, however long the lines: the characters before every
/// [`LineIndex::MARK`]-th byte are counted once, so a column counts at most
/// that many bytes.
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
    /// For each k, the characters before byte k·MARK (moved back to a character boundary).
    marks: Vec<u64>,
}

impl<'a> LineIndex<'a> {
    /// Bytes between two character-count marks.
    const MARK: usize = 4096;

    /// The index of `text`.
    pub(crate) fn new(text: &'a str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let mut marks = Vec::with_capacity(text.len() / Self::MARK + 1);
        let mut chars = 0u64;
        let mut at = 0;
        for k in 0..=text.len() / Self::MARK {
            let b = Self::boundary(text, k * Self::MARK);
            chars += text[at..b].chars().count() as u64;
            at = b;
            marks.push(chars);
        }
        LineIndex {
            text,
            starts,
            marks,
        }
    }

    /// `offset` (at most the text's length) moved back to a character boundary.
    fn boundary(text: &str, offset: usize) -> usize {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    /// The characters before byte `offset`, a character boundary.
    fn chars_before(&self, offset: usize) -> u64 {
        let k = offset / Self::MARK;
        let from = Self::boundary(self.text, k * Self::MARK);
        self.marks[k] + self.text[from..offset].chars().count() as u64
    }

    /// 1-based line and column (in characters) of byte `offset`, as [`line_column`] gives them.
    pub(crate) fn locate(&self, offset: usize) -> (u64, u64) {
        let offset = Self::boundary(self.text, offset);
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let column = self.chars_before(offset) - self.chars_before(start) + 1;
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
        // Long lines of characters of several bytes, across the count marks.
        let text = format!(
            "{}\nä{}\n{}",
            "ab€".repeat(3000),
            "x".repeat(9000),
            "ü".repeat(5000)
        );
        let index = LineIndex::new(&text);
        for offset in (0..=text.len()).filter(|&o| text.is_char_boundary(o)) {
            assert_eq!(index.locate(offset), line_column(&text, offset), "{offset}");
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
