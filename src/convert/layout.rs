//! Layouts of survey files: the mapping file (TOML) that declares a batch's
//! columns and units, and the common layouts recognised from their header.
//!
//! A CSV survey file is read with the first layout, in this order, that knows
//! the most of its header names: the mapping file's (if one is given), then
//! `si` (trackprep's own columns, read by [`crate::input::csv::parse_table`]
//! exactly as `build` reads them), `metric` and `us`. Units are never guessed
//! from the values: each layout fixes them, and a mapping file declares them.
//!
//! ```toml
//! # survey-layout.toml
//! kind = "table"            # or "sampled": one row per measurement, fitted to a table
//! delimiter = ";"           # one character, default ","
//! positive_turn = "left"    # or "right": the files' curvature and cant are > 0 in right-hand curves
//!
//! [columns]                 # header names in the files, matched without regard to case
//! s = "Chainage"
//! radius = "Radius"         # or curvature = "…", or degree = "…"
//! superelevation = "Cant"
//! grade = "Gradient"        # optional; or theta = "…"
//!
//! [units]                   # every key optional, SI by default
//! station = "km+m"          # "m" | "km" | "ft" | "km+m" (12+345.6) | "sta+ft" (123+45.6, 100 ft stations)
//! superelevation = "mm"     # "m" | "mm" | "in"
//! radius = "m"              # "m" | "ft"
//! curvature = "1/m"         # "1/m" | "1/ft"
//! degree = "chord"          # "chord" | "arc"
//! grade = "percent"         # "ratio" | "percent" | "permille"
//! theta = "rad"             # "rad" | "deg"
//! ```

use crate::error::{Error, InputError};
use crate::input::csv::{parse_number, parse_rows, Quantity, COLUMN_NAMES};
use crate::input::units::{AngleUnit, CantUnit, CurvatureUnit, DegreeDefinition, LengthUnit};
use crate::input::{line_column, Location, TablePoint, TableRow, Units};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// What the rows of a file are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputKind {
    /// A segment table: one row per point of geometry change.
    #[default]
    Table,
    /// Sampled geometry: one row per measurement, fitted to a segment table.
    Sampled,
}

/// How stations (arc length) are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum StationFormat {
    /// Metres.
    #[default]
    #[serde(rename = "m")]
    Metre,
    /// Kilometres.
    #[serde(rename = "km")]
    Kilometre,
    /// International feet.
    #[serde(rename = "ft")]
    Foot,
    /// Chainage `km+m`: `12+345.6` is 12,345.6 m; the metres part is below 1000.
    #[serde(rename = "km+m")]
    KmPlusM,
    /// US stations of 100 ft: `123+45.6` is 12,345.6 ft; the feet part is below 100.
    #[serde(rename = "sta+ft")]
    StationPlusFeet,
}

impl StationFormat {
    /// The station written `text`, in metres; `Err` says what is expected.
    pub fn parse(self, text: &str) -> Result<f64, String> {
        let t = text.trim();
        let (whole, unit_len, example, name) = match self {
            StationFormat::Metre => return parse_number(t),
            StationFormat::Kilometre => return parse_number(t).map(|v| v * 1000.0),
            StationFormat::Foot => return parse_number(t).map(|v| LengthUnit::Foot.to_metres(v)),
            StationFormat::KmPlusM => (1000.0, 1.0, "12+345.6", "km+m"),
            StationFormat::StationPlusFeet => (100.0, 0.3048, "123+45.6", "sta+ft"),
        };
        let bad = || format!("`{t}` is not a {name} station: expected e.g. {example}");
        let (sign, body) = match t.strip_prefix('-') {
            Some(rest) => (-1.0, rest),
            None => (1.0, t.strip_prefix('+').unwrap_or(t)),
        };
        let (major, minor) = body.split_once('+').ok_or_else(bad)?;
        if major.is_empty() || !major.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        if minor.starts_with(['-', '+']) {
            return Err(bad());
        }
        let major: f64 = major.parse().map_err(|_| bad())?;
        let minor = parse_number(minor).map_err(|_| bad())?;
        if !(0.0..whole).contains(&minor) {
            return Err(format!(
                "`{t}` is not a {name} station: the part after `+` must be below {whole}"
            ));
        }
        let value = major * whole + minor;
        Ok(sign
            * match self {
                // Exact conversion, as for plain feet.
                StationFormat::StationPlusFeet => LengthUnit::Foot.to_metres(value),
                _ => value * unit_len,
            })
    }
}

/// Unit of a grade column in a mapping file (adds per mille to the build units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GradeScale {
    /// Rise over run.
    #[default]
    Ratio,
    /// Per cent.
    Percent,
    /// Per mille (‰), common on European profiles.
    Permille,
}

impl GradeScale {
    fn per_ratio(self) -> f64 {
        match self {
            GradeScale::Ratio => 1.0,
            GradeScale::Percent => 100.0,
            GradeScale::Permille => 1000.0,
        }
    }
}

/// Direction in which a file's curvature and cant are positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Turn {
    /// Positive in left-hand curves (trackprep's convention).
    #[default]
    Left,
    /// Positive in right-hand curves: values are negated on reading.
    Right,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MappingUnits {
    #[serde(default)]
    station: StationFormat,
    #[serde(default)]
    superelevation: CantUnit,
    #[serde(default)]
    curvature: CurvatureUnit,
    #[serde(default)]
    degree: DegreeDefinition,
    #[serde(default)]
    radius: LengthUnit,
    #[serde(default)]
    grade: GradeScale,
    #[serde(default)]
    theta: AngleUnit,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MappingColumns {
    s: String,
    curvature: Option<String>,
    degree: Option<String>,
    radius: Option<String>,
    superelevation: String,
    grade: Option<String>,
    theta: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MappingFile {
    #[serde(default)]
    kind: InputKind,
    delimiter: Option<String>,
    #[serde(default)]
    positive_turn: Turn,
    columns: MappingColumns,
    #[serde(default)]
    units: MappingUnits,
}

/// A column of a layout: the quantity it holds and how its values convert to SI.
#[derive(Debug, Clone, PartialEq)]
struct Column {
    /// Header name, lower case.
    name: String,
    quantity: Quantity,
    /// Multiplies the value before the unit conversion (sign of turn, per mille).
    scale: f64,
    required: bool,
}

/// A layout: the columns it reads and their units.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Its name in the summary: `si`, `metric`, `us`, or `mapping`.
    pub name: &'static str,
    /// What the rows are.
    pub kind: InputKind,
    delimiter: u8,
    station: StationFormat,
    units: Units,
    columns: Vec<Column>,
    /// Unknown header names are refused (recognised layouts) or ignored (a mapping, which names what it reads).
    strict: bool,
}

impl Layout {
    /// `metric`: `chainage` (km+m), `radius` (m, signed, 0 = tangent), `cant` (mm), optional `gradient` (‰).
    pub fn metric() -> Layout {
        Layout {
            name: "metric",
            kind: InputKind::Table,
            delimiter: b',',
            station: StationFormat::KmPlusM,
            units: Units {
                superelevation: CantUnit::Millimetre,
                grade: crate::input::units::GradeUnit::Ratio,
                ..Units::default()
            },
            columns: vec![
                column("chainage", Quantity::S, 1.0, true),
                column("radius", Quantity::Radius, 1.0, true),
                column("cant", Quantity::Superelevation, 1.0, true),
                column("gradient", Quantity::Grade, 1e-3, false),
            ],
            strict: true,
        }
    }

    /// `us`: `station` (100 ft stations, 123+45.6), `degree` (chord), `superelevation` (in), optional `grade` (%).
    pub fn us() -> Layout {
        Layout {
            name: "us",
            kind: InputKind::Table,
            delimiter: b',',
            station: StationFormat::StationPlusFeet,
            units: Units {
                superelevation: CantUnit::Inch,
                degree: DegreeDefinition::Chord,
                grade: crate::input::units::GradeUnit::Ratio,
                ..Units::default()
            },
            columns: vec![
                column("station", Quantity::S, 1.0, true),
                column("degree", Quantity::Degree, 1.0, true),
                column("superelevation", Quantity::Superelevation, 1.0, true),
                column("grade", Quantity::Grade, 1e-2, false),
            ],
            strict: true,
        }
    }

    /// The layout of a mapping file's text; errors name the mapping file's line and column.
    pub fn from_mapping(path: &Path, text: &str) -> Result<Layout, InputError> {
        let at = |span: Option<std::ops::Range<usize>>, message: String| {
            let (line, column) = line_column(text, span.map_or(0, |s| s.start));
            InputError::new(path, line, column, message)
        };
        let file: MappingFile =
            toml::from_str(text).map_err(|e| at(e.span(), e.message().trim().to_string()))?;
        let delimiter = match file.delimiter.as_deref() {
            None => b',',
            Some(d) if d.len() == 1 && d != "\"" && d != "\n" => d.as_bytes()[0],
            Some("\\t") => b'\t',
            Some(d) => {
                return Err(InputError::new(
                    path,
                    0,
                    0,
                    format!(
                    "delimiter `{d}`: expected one ASCII character such as \",\", \";\" or \"\\t\""
                ),
                ))
            }
        };
        let c = &file.columns;
        let sign = match file.positive_turn {
            Turn::Left => 1.0,
            Turn::Right => -1.0,
        };
        let mut columns = vec![column(&c.s, Quantity::S, 1.0, true)];
        let curvature = [
            (&c.curvature, Quantity::Curvature),
            (&c.degree, Quantity::Degree),
            (&c.radius, Quantity::Radius),
        ];
        let given: Vec<_> = curvature.iter().filter(|(n, _)| n.is_some()).collect();
        if given.len() != 1 {
            return Err(InputError::new(
                path,
                0,
                0,
                "[columns]: expected exactly one of `curvature`, `degree` or `radius`",
            ));
        }
        let (name, q) = given[0];
        columns.push(column(name.as_deref().unwrap_or_default(), *q, sign, true));
        columns.push(column(
            &c.superelevation,
            Quantity::Superelevation,
            sign,
            true,
        ));
        match (&c.grade, &c.theta) {
            (Some(_), Some(_)) => {
                return Err(InputError::new(
                    path,
                    0,
                    0,
                    "[columns]: expected at most one of `grade` or `theta`",
                ))
            }
            (Some(g), None) => columns.push(column(
                g,
                Quantity::Grade,
                1.0 / file.units.grade.per_ratio(),
                false,
            )),
            (None, Some(t)) => columns.push(column(t, Quantity::Theta, 1.0, false)),
            (None, None) => {}
        }
        for (i, a) in columns.iter().enumerate() {
            if columns[..i].iter().any(|b| b.name == a.name) {
                return Err(InputError::new(
                    path,
                    0,
                    0,
                    format!("[columns]: the column name `{}` is given twice", a.name),
                ));
            }
        }
        let u = &file.units;
        Ok(Layout {
            name: "mapping",
            kind: file.kind,
            delimiter,
            station: u.station,
            units: Units {
                station: LengthUnit::Metre,
                superelevation: u.superelevation,
                curvature: u.curvature,
                degree: u.degree,
                radius: u.radius,
                grade: crate::input::units::GradeUnit::Ratio,
                theta: u.theta,
            },
            columns,
            strict: false,
        })
    }

    /// The layout of a mapping file.
    pub fn read_mapping(path: &Path) -> Result<Layout, Error> {
        let text = crate::input::read_text(path)?;
        Ok(Layout::from_mapping(path, &text)?)
    }

    /// How many of the header `names` (lower case) this layout reads.
    fn known(&self, names: &[String]) -> usize {
        names
            .iter()
            .filter(|n| self.columns.iter().any(|c| &c.name == *n))
            .count()
    }

    fn describe(&self) -> String {
        let cols: Vec<String> = self
            .columns
            .iter()
            .map(|c| {
                if c.required {
                    format!("`{}`", c.name)
                } else {
                    format!("optionally `{}`", c.name)
                }
            })
            .collect();
        format!("the {} layout's columns {}", self.name, cols.join(", "))
    }
}

fn column(name: &str, quantity: Quantity, scale: f64, required: bool) -> Column {
    Column {
        name: name.trim().to_lowercase(),
        quantity,
        scale,
        required,
    }
}

/// The names and units of the SI layout, for the summary and messages.
pub const SI: &str = "si";

/// Points read from a survey file, in SI, with the layout that read them.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadPoints {
    /// The layout's name (`si`, `metric`, `us`, `mapping`).
    pub layout: &'static str,
    /// Table or sampled.
    pub kind: InputKind,
    /// The rows in file order, SI; not yet checked against the table rules.
    pub rows: Vec<TableRow>,
}

impl ReadPoints {
    /// The rows as fully given points, for the sampled fit; `Err` names the first row that is not one.
    pub fn points(&self, file: &Path) -> Result<Vec<TablePoint>, InputError> {
        self.rows
            .iter()
            .map(|r| {
                r.point().ok_or_else(|| {
                    InputError::new(
                        file,
                        r.origin.line,
                        1,
                        "sampled geometry needs curvature and superelevation on every row, and no shape columns",
                    )
                })
            })
            .collect()
    }
}

/// Splits one line into fields: `delimiter` separates them, double quotes may
/// enclose a field (with `""` for a quote), and whitespace around fields is dropped.
/// Returns each field with its 1-based column.
fn split_fields(line: &str, delimiter: u8) -> Vec<String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        if quoted {
            if ch == '"' {
                if chars.peek() == Some(&'"') {
                    field.push('"');
                    chars.next();
                } else {
                    quoted = false;
                }
            } else {
                field.push(ch);
            }
        } else if ch == '"' && field.trim().is_empty() {
            field.clear();
            quoted = true;
        } else if ch as u32 == delimiter as u32 {
            fields.push(std::mem::take(&mut field).trim().to_string());
        } else {
            field.push(ch);
        }
    }
    fields.push(field.trim().to_string());
    fields
}

/// Lines that hold data: 1-based number and text, without blank lines, `#` comments, a BOM or `\r`.
fn data_lines(text: &str) -> impl Iterator<Item = (u64, &str)> {
    text.strip_prefix('\u{feff}')
        .unwrap_or(text)
        .split('\n')
        .enumerate()
        .map(|(i, l)| (i as u64 + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| {
            let t = l.trim_start();
            !t.is_empty() && !t.starts_with('#')
        })
}

/// Reads the CSV `text` of `file` with the layout that best fits its header
/// (see the module documentation); `mapping` is the batch's mapping file, if any.
pub fn read_points(file: &Path, text: &str, mapping: Option<&Layout>) -> Result<ReadPoints, Error> {
    let Some((header_line, header)) = data_lines(text).next() else {
        return Err(InputError::new(
            file,
            1,
            1,
            format!("empty file: expected a header line with the columns {COLUMN_NAMES}"),
        )
        .into());
    };
    let si_score = |names: &[String]| {
        names
            .iter()
            .filter(|n| Quantity::from_name(n).is_some())
            .count()
    };
    // The mapping is tried first with its own delimiter; recognised layouts use commas.
    if let Some(m) = mapping {
        let names = lower(split_fields(header, m.delimiter));
        let comma = lower(split_fields(header, b','));
        let others = si_score(&comma)
            .max(Layout::metric().known(&comma))
            .max(Layout::us().known(&comma));
        if m.known(&names) > 0 && m.known(&names) >= others {
            return read_with(file, text, m, header_line, &names);
        }
    }
    let names = lower(split_fields(header, b','));
    let candidates = [Layout::metric(), Layout::us()];
    let best = candidates.iter().max_by_key(|l| l.known(&names));
    match best {
        Some(l) if l.known(&names) > si_score(&names) => {
            read_with(file, text, l, header_line, &names)
        }
        _ => {
            let rows = parse_rows(file, text, &Units::default()).map_err(|e| match e {
                Error::Input(mut ie) if si_score(&names) == 0 => {
                    ie.message = format!(
                        "{}; or the metric layout (chainage, radius, cant, optionally gradient), \
                         or the us layout (station, degree, superelevation, optionally grade), \
                         or a mapping file (--layout)",
                        ie.message
                    );
                    Error::Input(ie)
                }
                other => other,
            })?;
            Ok(ReadPoints {
                layout: SI,
                kind: InputKind::Table,
                rows,
            })
        }
    }
}

fn lower(names: Vec<String>) -> Vec<String> {
    names.into_iter().map(|n| n.to_lowercase()).collect()
}

fn read_with(
    file: &Path,
    text: &str,
    layout: &Layout,
    header_line: u64,
    names: &[String],
) -> Result<ReadPoints, Error> {
    let at = |line: u64, col: usize, message: String| -> Error {
        InputError::new(file, line, col as u64 + 1, message).into()
    };
    if layout.strict {
        if let Some(i) = names
            .iter()
            .position(|n| !layout.columns.iter().any(|c| &c.name == n))
        {
            return Err(at(
                header_line,
                i,
                format!(
                    "unknown column `{}`: expected {}",
                    names[i],
                    layout.describe()
                ),
            ));
        }
    }
    // Index of each layout column in the file, None for an absent optional one.
    let mut index = Vec::with_capacity(layout.columns.len());
    for c in &layout.columns {
        let found: Vec<usize> = (0..names.len()).filter(|&i| names[i] == c.name).collect();
        match found.as_slice() {
            [] if c.required => {
                return Err(at(
                    header_line,
                    names.len(),
                    format!(
                        "missing column `{}`: expected {}",
                        c.name,
                        layout.describe()
                    ),
                ))
            }
            [] => index.push(None),
            [i] => index.push(Some(*i)),
            [_, second, ..] => {
                return Err(at(
                    header_line,
                    *second,
                    format!("column `{}` is given twice: give it once", c.name),
                ))
            }
        }
    }
    let needed = index.iter().flatten().max().map_or(0, |i| i + 1);
    let width = names.len();
    let mut points = Vec::new();
    for (line, text) in data_lines(text).skip(1) {
        let fields = split_fields(text, layout.delimiter);
        if (layout.strict && fields.len() != width) || fields.len() < needed {
            return Err(at(
                line,
                fields.len().min(width),
                format!("{} fields, expected {width} as in the header", fields.len()),
            ));
        }
        let mut values = [0.0; 4];
        for ((c, i), v) in layout.columns.iter().zip(&index).zip(values.iter_mut()) {
            let Some(i) = *i else { continue };
            let raw = &fields[i];
            let parsed = if c.quantity == Quantity::S {
                layout.station.parse(raw)
            } else {
                parse_number(raw).and_then(|x| c.quantity.to_si(x * c.scale, &layout.units))
            };
            *v = parsed.map_err(|m| at(line, i, format!("{}: {m}", c.name)))?;
        }
        points.push(TablePoint {
            s: values[0],
            curvature: values[1],
            superelevation: values[2],
            theta: values[3],
            origin: Location {
                line,
                s_column: index[0].map_or(0, |i| i as u64 + 1),
                curvature_column: index[1].map_or(0, |i| i as u64 + 1),
                superelevation_column: index[2].map_or(0, |i| i as u64 + 1),
            },
        });
    }
    Ok(ReadPoints {
        layout: layout.name,
        kind: layout.kind,
        rows: points.into_iter().map(TableRow::from).collect(),
    })
}

impl fmt::Display for InputKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InputKind::Table => "table",
            InputKind::Sampled => "sampled",
        })
    }
}

/// The mapping file given with `--layout`, kept with its path for up-to-date checks.
#[derive(Debug, Clone)]
pub struct Mapping {
    /// The mapping file.
    pub path: PathBuf,
    /// Its layout.
    pub layout: Layout,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stations() {
        let km = StationFormat::KmPlusM;
        assert_eq!(km.parse("12+345.6").unwrap(), 12345.6);
        assert_eq!(km.parse("0+000").unwrap(), 0.0);
        assert_eq!(km.parse("-0+120").unwrap(), -120.0);
        assert!(km.parse("12+1345").is_err());
        assert!(km.parse("12345").is_err());
        assert!(km.parse("1a+3").is_err());
        let sta = StationFormat::StationPlusFeet;
        assert_eq!(sta.parse("1+50").unwrap(), 45.72);
        assert!(sta.parse("1+100").is_err());
        assert_eq!(StationFormat::Foot.parse("100").unwrap(), 30.48);
    }

    #[test]
    fn fields_with_quotes() {
        assert_eq!(split_fields(" a ; \"b;c\" ;d", b';'), ["a", "b;c", "d"]);
        assert_eq!(split_fields("\"x\"\"y\",1", b','), ["x\"y", "1"]);
    }

    #[test]
    fn recognised_layouts() {
        let f = Path::new("m.csv");
        let r = read_points(
            f,
            "# metric\nChainage,Radius,Cant\n0+000,0,0\n\n1+200.5,-500,150\n",
            None,
        )
        .unwrap();
        assert_eq!(r.layout, "metric");
        assert_eq!(r.rows[1].s, 1200.5);
        assert_eq!(r.rows[1].curvature, Some(-0.002));
        assert_eq!(r.rows[1].superelevation, Some(0.15));
        assert_eq!(r.rows[1].origin.line, 5);
        let r = read_points(f, "station,degree,superelevation\n1+50,0,1.5\n", None).unwrap();
        assert_eq!(r.layout, "us");
        assert_eq!(r.rows[0].s, 45.72);
        assert_eq!(r.rows[0].superelevation, Some(0.0381));
        let e = read_points(f, "chainage,radius,cant\n0+000,x,0\n", None).unwrap_err();
        assert_eq!(e.to_string(), "m.csv:2:2: radius: `x` is not a number");
        let e = read_points(f, "chainage,radius\n", None).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("m.csv:1:3: missing column `cant`"),
            "{e}"
        );
        let e = read_points(f, "a,b\n", None).unwrap_err();
        assert!(
            e.to_string().starts_with("m.csv:1:1: unknown column `a`"),
            "{e}"
        );
    }

    #[test]
    fn mapping_file() {
        let m = Layout::from_mapping(
            Path::new("map.toml"),
            "kind = \"sampled\"\ndelimiter = \";\"\npositive_turn = \"right\"\n\
             [columns]\ns = \"KM\"\nradius = \"R\"\nsuperelevation = \"Cant\"\ngrade = \"G\"\n\
             [units]\nstation = \"km\"\nsuperelevation = \"mm\"\ngrade = \"permille\"\n",
        )
        .unwrap();
        let r = read_points(
            Path::new("a.csv"),
            "km;R;Cant;G;note\n1.5;250;100;5;x\n",
            Some(&m),
        )
        .unwrap();
        assert_eq!(r.layout, "mapping");
        assert_eq!(r.kind, InputKind::Sampled);
        let p = r.rows[0].point().unwrap();
        assert_eq!(p.s, 1500.0);
        assert_eq!(p.curvature, -0.004);
        assert_eq!(p.superelevation, -0.1);
        assert_eq!(p.theta, 0.005f64.atan());
        let e = Layout::from_mapping(Path::new("map.toml"), "[columns]\ns = \"a\"\n").unwrap_err();
        assert!(e.to_string().starts_with("map.toml:"), "{e}");
        let e = Layout::from_mapping(Path::new("map.toml"), "kind = \"x\"\n").unwrap_err();
        assert!(e.to_string().starts_with("map.toml:1:8"), "{e}");
    }
}
