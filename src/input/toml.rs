//! Reading a track from a TOML file: settings, units and the points (inline or from a CSV file).
//!
//! ```toml
//! description = "Table 1 of the first seed paper"
//! # either inline points ...
//! [[points]]
//! s = 0.0
//! curvature = 0.0
//! superelevation = 0.0
//! theta = 0.0
//! transition = "bloss"   # optional, per point: the law of the element starting here
//! # cant_transition, h, vertical and c_v likewise (SPEC section 6); a point
//! # without curvature, superelevation or theta has no breakpoint of it
//! # ... or, instead, a CSV file relative to this file:
//! # points_file = "table1.csv"
//!
//! [settings]   # SI units; every key optional
//! spacing = 1.0
//! cant_base = 1.5
//! gravity = 9.81
//! origin = [0.0, 0.0, 0.0]
//! heading = 0.0          # rad, counter-clockwise from +x
//! bank_formula = "asin"  # or "atan"
//! bank_interpolation = "angle"  # or "cant": which of φ_t and e follows the cant shape
//! stationing = "arc"     # or "horizontal": s is the horizontal distance u
//!
//! [units]      # of the points; every key optional, SI by default
//! station = "m"          # or "ft"
//! superelevation = "m"   # or "mm", "in"
//! curvature = "1/m"      # or "1/ft" (for a `curvature` column)
//! degree = "chord"       # or "arc" (for a `degree` column)
//! radius = "m"           # or "ft" (for a `radius` column)
//! grade = "ratio"        # or "percent"
//! theta = "rad"          # or "deg"
//! ```

use super::csv::{set_name, set_number, Quantity};
use super::{
    read_text, BankFormula, BankInterpolation, CantPivot, Field, LineIndex, Placement, Settings,
    Stationing, TableRow, Units,
};
use crate::error::{Error, InputError};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// What a TOML track file gives: the rows, where they came from, and the settings.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedToml {
    /// The file the rows were read from.
    pub points_path: PathBuf,
    /// The rows, in file order, SI.
    pub rows: Vec<TableRow>,
    /// The file's settings.
    pub settings: Settings,
    /// Line and column of each setting the file gives, by its `[settings]` key.
    pub setting_locations: Vec<(&'static str, u64, u64)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrackFile {
    #[allow(dead_code)]
    description: Option<String>,
    points: Option<Spanned<Vec<PointRow>>>,
    points_file: Option<Spanned<String>>,
    #[serde(default)]
    settings: SettingsFile,
    #[serde(default)]
    units: Units,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointRow {
    s: Spanned<f64>,
    curvature: Option<Spanned<f64>>,
    degree: Option<Spanned<f64>>,
    radius: Option<Spanned<f64>>,
    superelevation: Option<Spanned<f64>>,
    theta: Option<Spanned<f64>>,
    grade: Option<Spanned<f64>>,
    transition: Option<Spanned<String>>,
    cant_transition: Option<Spanned<String>>,
    h: Option<Spanned<f64>>,
    vertical: Option<Spanned<String>>,
    c_v: Option<Spanned<f64>>,
    speed: Option<Spanned<f64>>,
    c_h_coefficients: Option<Spanned<Vec<f64>>>,
    cant_coefficients: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SettingsFile {
    spacing: Option<Spanned<f64>>,
    cant_base: Option<Spanned<f64>>,
    gravity: Option<Spanned<f64>>,
    origin: Option<Spanned<[f64; 3]>>,
    heading: Option<Spanned<f64>>,
    bank_formula: Option<BankFormula>,
    bank_interpolation: Option<BankInterpolation>,
    stationing: Option<Stationing>,
    cant_pivot: Option<CantPivot>,
    placement: Option<Placement>,
}

/// Reads and checks the format of a TOML track file (the table rules are checked by the caller).
pub fn read_toml(path: &Path) -> Result<ParsedToml, Error> {
    let text = read_text(path)?;
    parse_toml(path, &text)
}

/// Parses TOML `text` read from `path`.
pub fn parse_toml(path: &Path, text: &str) -> Result<ParsedToml, Error> {
    let lines = LineIndex::new(text);
    let at = |span: std::ops::Range<usize>, message: String| -> InputError {
        let (line, column) = lines.locate(span.start);
        InputError::new(path, line, column, message)
    };
    let file: TrackFile = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let message = syntax_message(e.message().trim(), text, span.clone());
        at(span, message)
    })?;
    let settings = settings_from(&file.settings, &at)?;
    let setting_locations = setting_locations(&file.settings, &lines);
    let units = file.units;
    let (points_path, rows) = match (file.points, file.points_file) {
        (Some(_), Some(f)) => {
            return Err(at(
                f.span(),
                "both `points` and `points_file`: give the points inline or as a CSV file, not both"
                    .into(),
            )
            .into());
        }
        (None, None) => {
            return Err(InputError::new(
                path,
                1,
                1,
                "no points: expected `[[points]]` tables or `points_file = \"table.csv\"`",
            )
            .into());
        }
        (Some(rows), None) => {
            let rows_span = rows.span();
            let rows = rows.into_inner();
            if rows.is_empty() {
                return Err(at(
                    rows_span,
                    "no points: a segment table needs at least two points".into(),
                )
                .into());
            }
            let rows = rows
                .iter()
                .map(|row| row_from(row, &units, &lines, &at))
                .collect::<Result<Vec<_>, _>>()?;
            (path.to_path_buf(), rows)
        }
        (None, Some(f)) => {
            let csv_path = path
                .parent()
                .unwrap_or_else(|| Path::new(""))
                .join(f.get_ref());
            let is_self = match (path.canonicalize(), csv_path.canonicalize()) {
                (Ok(a), Ok(b)) => a == b,
                _ => false,
            };
            if is_self {
                return Err(at(
                    f.span(),
                    format!(
                        "points_file = \"{}\" names this TOML file itself: expected a CSV segment table",
                        f.get_ref()
                    ),
                )
                .into());
            }
            // The TOML's own location says where a missing or unreadable points file was named.
            let csv_text = super::read_csv_text(&csv_path).map_err(|e| match e {
                Error::Io { path: p, source } => Error::from(at(
                    f.span(),
                    format!("points_file {}: {source}", p.display()),
                )),
                Error::Input(ie) if ie.line == 0 => Error::from(at(
                    f.span(),
                    format!("points_file {}: {}", ie.file.display(), ie.message),
                )),
                other => other,
            })?;
            let rows = super::csv::parse_rows(&csv_path, &csv_text, &units)?;
            (csv_path, rows)
        }
    };
    Ok(ParsedToml {
        points_path,
        rows,
        settings,
        setting_locations,
    })
}

/// The TOML parser's message made to say what it found and what a track file
/// expects: "invalid float, expected nothing" becomes "`0.15m` is not a
/// number: expected a number such as 0.15 …".
fn syntax_message(message: &str, text: &str, span: std::ops::Range<usize>) -> String {
    // The value the parser stopped in: from the span's line start after `=` to the end of the line.
    let line_start = text[..span.start.min(text.len())]
        .rfind('\n')
        .map_or(0, |i| i + 1);
    let line_end = text[line_start..]
        .find('\n')
        .map_or(text.len(), |i| line_start + i);
    let line = &text[line_start..line_end];
    let value = line
        .split_once('=')
        .map_or(line, |(_, v)| v)
        .split('#')
        .next()
        .unwrap_or("")
        .trim();
    let base = message.trim_end_matches(", expected nothing");
    if base.starts_with("invalid float")
        || base.starts_with("invalid exponent")
        || base.starts_with("invalid number")
        || base.starts_with("invalid integer")
    {
        return format!(
            "`{value}` is not a number: expected a number such as 0.15 or 1e-3 \
             (a unit goes in [units], not after the value)"
        );
    }
    if base.starts_with("string values must be quoted") {
        return match value.is_empty() {
            true => "no value after `=`: expected a number, or text in quotes".to_string(),
            false => format!("`{value}` is not a TOML value: expected a number, or text in quotes"),
        };
    }
    if let Some(rest) = base.strip_prefix("invalid type: ") {
        // A value of the wrong kind, in serde's words ("string \"1\", expected f64").
        let rest = rest
            .replace("expected f64", "expected a number")
            .replace("expected a sequence", "expected a list [ … ]");
        return format!("wrong kind of value: {rest}");
    }
    if let Some(rest) = base.strip_prefix("unknown field ") {
        // Not syntax: a key the table does not have. Name the table it is in.
        let (key, expected) = rest.split_once(", expected ").unwrap_or((rest, ""));
        let mut m = format!("unknown key {key} {}", table_at(text, line_start));
        if !expected.is_empty() {
            m.push_str(&format!(": expected {expected}"));
        }
        return m;
    }
    let message = message.replace(", expected nothing", "");
    format!("TOML syntax: {message}")
}

/// Which table the line starting at byte `at` of `text` is in, for a message:
/// `in [settings]`, `in [[points]]`, or `at the top level`. A header's own
/// line (`[setings]`) names the top level, where the table's name is a key.
fn table_at(text: &str, at: usize) -> String {
    let header = text[..at.min(text.len())]
        .lines()
        .rev()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .find(|l| l.starts_with('[') && l.ends_with(']'));
    match header {
        Some(h) => format!("in {h}"),
        None => "at the top level".to_string(),
    }
}

/// Where each setting given in `[settings]` is.
fn setting_locations(file: &SettingsFile, lines: &LineIndex) -> Vec<(&'static str, u64, u64)> {
    let mut found = Vec::new();
    let mut add = |name: &'static str, span: Option<std::ops::Range<usize>>| {
        if let Some(span) = span {
            let (line, column) = lines.locate(span.start);
            found.push((name, line, column));
        }
    };
    add("spacing", file.spacing.as_ref().map(|v| v.span()));
    add("cant_base", file.cant_base.as_ref().map(|v| v.span()));
    add("gravity", file.gravity.as_ref().map(|v| v.span()));
    add("origin", file.origin.as_ref().map(|v| v.span()));
    add("heading", file.heading.as_ref().map(|v| v.span()));
    found
}

fn settings_from(
    file: &SettingsFile,
    at: &dyn Fn(std::ops::Range<usize>, String) -> InputError,
) -> Result<Settings, InputError> {
    let mut settings = Settings::default();
    let positive =
        |v: &Option<Spanned<f64>>, name: &str, unit: &str| -> Result<Option<f64>, InputError> {
            match v {
                None => Ok(None),
                Some(x) if x.get_ref().is_finite() && *x.get_ref() > 0.0 => Ok(Some(*x.get_ref())),
                Some(x) => Err(at(
                    x.span(),
                    format!(
                        "{name} = {}: expected a positive number of {unit}",
                        crate::number::format_f64(*x.get_ref())
                    ),
                )),
            }
        };
    if let Some(v) = positive(&file.spacing, "spacing", "metres")? {
        settings.spacing = v;
    }
    if let Some(v) = positive(&file.cant_base, "cant_base", "metres")? {
        settings.cant_base = v;
    }
    if let Some(v) = positive(&file.gravity, "gravity", "m/s²")? {
        settings.gravity = v;
    }
    if let Some(o) = &file.origin {
        if o.get_ref().iter().any(|c| !c.is_finite()) {
            return Err(at(
                o.span(),
                "origin: expected three finite coordinates [x, y, z] in metres".into(),
            ));
        }
        settings.origin = *o.get_ref();
    }
    if let Some(h) = &file.heading {
        if !h.get_ref().is_finite() {
            return Err(at(
                h.span(),
                "heading: expected a finite angle in radians".into(),
            ));
        }
        settings.heading = *h.get_ref();
    }
    if let Some(b) = file.bank_formula {
        settings.bank_formula = b;
    }
    if let Some(p) = file.cant_pivot {
        settings.cant_pivot = p;
    }
    if let Some(p) = file.placement {
        settings.placement = p;
    }
    if let Some(b) = file.bank_interpolation {
        settings.bank_interpolation = b;
    }
    if let Some(s) = file.stationing {
        settings.stationing = s;
    }
    Ok(settings)
}

fn row_from(
    row: &PointRow,
    units: &Units,
    lines: &LineIndex,
    at: &dyn Fn(std::ops::Range<usize>, String) -> InputError,
) -> Result<TableRow, InputError> {
    let mut out = TableRow::default();
    out.origin.line = lines.locate(row.s.span().start).0;
    let number = |q: Quantity, v: &Spanned<f64>, out: &mut TableRow| -> Result<(), InputError> {
        let value = *v.get_ref();
        if !value.is_finite() {
            return Err(at(
                v.span(),
                format!(
                    "{}: `{value}` is not finite: expected a finite number",
                    q.name()
                ),
            ));
        }
        let si = q.to_si(value, units).map_err(|m| at(v.span(), m))?;
        set_number(out, q, si);
        let (line, column) = lines.locate(v.span().start);
        out.origin.set_at(q.field(), line, column);
        Ok(())
    };
    number(Quantity::S, &row.s, &mut out)?;
    if let Some((q, v)) = one_of(
        &[
            (Quantity::Curvature, &row.curvature),
            (Quantity::Degree, &row.degree),
            (Quantity::Radius, &row.radius),
        ],
        at,
    )? {
        number(q, v, &mut out)?;
    }
    if let Some(v) = &row.superelevation {
        number(Quantity::Superelevation, v, &mut out)?;
    }
    if let Some((q, v)) = one_of(
        &[(Quantity::Theta, &row.theta), (Quantity::Grade, &row.grade)],
        at,
    )? {
        number(q, v, &mut out)?;
    }
    for (q, v) in [
        (Quantity::H, &row.h),
        (Quantity::CV, &row.c_v),
        (Quantity::Speed, &row.speed),
    ] {
        if let Some(v) = v {
            number(q, v, &mut out)?;
        }
    }
    for (q, v) in [
        (Quantity::Transition, &row.transition),
        (Quantity::CantTransition, &row.cant_transition),
        (Quantity::Vertical, &row.vertical),
    ] {
        if let Some(v) = v {
            set_name(&mut out, q, v.get_ref()).map_err(|m| at(v.span(), m))?;
            let (line, column) = lines.locate(v.span().start);
            out.origin.set_at(q.field(), line, column);
        }
    }
    for (field, list, what, unit_scale) in [
        (
            Field::CHCoefficients,
            &row.c_h_coefficients,
            "c_h_coefficients",
            units.curvature(1.0),
        ),
        (
            Field::CantCoefficients,
            &row.cant_coefficients,
            "cant_coefficients",
            units.superelevation.to_metres(1.0),
        ),
    ] {
        if let Some(list) = list {
            let scaled: Vec<f64> = list.get_ref().iter().map(|c| c * unit_scale).collect();
            let poly = crate::geometry::polynomial::Polynomial::new(&scaled).ok_or_else(|| {
                at(
                    list.span(),
                    format!(
                        "{what}: expected 1 to {} finite numbers (c_0 first, the polynomial in ξ over the element)",
                        crate::geometry::polynomial::Polynomial::MAX_TERMS
                    ),
                )
            })?;
            match field {
                Field::CHCoefficients => out.c_h_poly = Some(poly),
                _ => out.cant_poly = Some(poly),
            }
            let (line, column) = lines.locate(list.span().start);
            out.origin.set_at(field, line, column);
        }
    }
    // A point must say where it is, even when it gives nothing else.
    if out.origin.column(Field::S) == 0 {
        out.origin.set(Field::S, 1);
    }
    Ok(out)
}

/// The one quantity given among alternatives (`None` if none is); two given is an error at the second.
fn one_of<'a>(
    options: &[(Quantity, &'a Option<Spanned<f64>>)],
    at: &dyn Fn(std::ops::Range<usize>, String) -> InputError,
) -> Result<Option<(Quantity, &'a Spanned<f64>)>, InputError> {
    let mut given = options
        .iter()
        .filter_map(|(q, v)| v.as_ref().map(|v| (*q, v)));
    let first = given.next();
    if let (Some(first), Some(second)) = (first, given.next()) {
        return Err(at(
            second.1.span(),
            format!(
                "`{}` repeats the quantity of `{}`: give it once",
                second.0.name(),
                first.0.name()
            ),
        ));
    }
    Ok(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ParsedToml, String> {
        parse_toml(Path::new("t.toml"), text).map_err(|e| e.to_string())
    }

    #[test]
    fn inline_points_with_us_units() {
        let p = parse(
            "[[points]]\ns = 0\ncurvature = 0\nsuperelevation = 0\n\
             [[points]]\ns = 150\ndegree = 5.0\nsuperelevation = 1.5\ngrade = 0.5\n\
             [settings]\nspacing = 0.5\n\
             [units]\nstation = \"ft\"\nsuperelevation = \"in\"\ngrade = \"percent\"\n",
        )
        .unwrap();
        assert_eq!(p.rows.len(), 2);
        assert_eq!(p.rows[1].s, 45.72);
        assert_eq!(p.rows[1].superelevation, Some(0.0381));
        assert_eq!(p.rows[1].theta, Some(0.005f64.atan()));
        assert!((p.rows[1].curvature.unwrap() - 2.5f64.to_radians().sin() / 15.24).abs() < 1e-18);
        assert_eq!(p.rows[1].origin.line, 6);
        assert_eq!(p.settings.spacing, 0.5);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse("[[points]]\ns = 0\ncurvature = 0\nsuperelevation = \"x\"\n").unwrap_err();
        assert!(e.starts_with("t.toml:4:18:"), "{e}");
        let e =
            parse("[[points]]\ns = 0\ncurvature = 0\ncant = 1\nsuperelevation = 0\n").unwrap_err();
        assert!(
            e.starts_with("t.toml:4:1:")
                && e.contains("unknown key `cant` in [[points]]: expected one of `s`"),
            "{e}"
        );
        // Not called syntax, and the table named.
        let e = parse("[settings]\nspacng = 1\n[[points]]\ns=0\ncurvature=0\nsuperelevation=0\n")
            .unwrap_err();
        assert!(
            e.starts_with(
                "t.toml:2:1: unknown key `spacng` in [settings]: expected one of `spacing`"
            ),
            "{e}"
        );
        let e = parse("descripton = \"x\"\n").unwrap_err();
        assert!(
            e.contains("unknown key `descripton` at the top level"),
            "{e}"
        );
        let e = parse("[settings]\nspacing = -1\n[[points]]\ns=0\ncurvature=0\nsuperelevation=0\n")
            .unwrap_err();
        assert!(e.starts_with("t.toml:2:11: spacing = -1"), "{e}");
        let e =
            parse("[units]\nstation = \"yd\"\n[[points]]\ns=0\ncurvature=0\nsuperelevation=0\n")
                .unwrap_err();
        assert!(e.starts_with("t.toml:2:11:") && e.contains("yd"), "{e}");
        let e = parse("[[points]]\ns = 0\ncurvature = 0\nradius = 100\nsuperelevation = 0\n")
            .unwrap_err();
        assert!(
            e.starts_with("t.toml:4:10:") && e.contains("repeats"),
            "{e}"
        );
        let e = parse("description = \"x\"\n").unwrap_err();
        assert!(e.contains("no points"), "{e}");
    }
}
