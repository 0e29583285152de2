//! Reading a segment table from CSV text.
//!
//! Header names select the quantities (SPEC section 1): `s`, one of
//! `curvature` / `degree` / `radius`, `superelevation`, and optionally one of
//! `theta` / `grade`, in any order. Lines starting with `#` are comments;
//! whitespace around fields is ignored.

use super::{Location, TablePoint, Units};
use crate::error::{Error, InputError};
use std::path::Path;

/// A column quantity of a segment table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Arc length.
    S,
    /// Horizontal curvature.
    Curvature,
    /// Degree of curve.
    Degree,
    /// Signed radius (0 = tangent).
    Radius,
    /// Super-elevation.
    Superelevation,
    /// Vertical-development angle.
    Theta,
    /// Grade, θ = atan(grade).
    Grade,
}

/// The column names a table may use, in the order they are listed in messages.
pub const COLUMN_NAMES: &str =
    "s, curvature (or degree, or radius), superelevation, and optionally theta (or grade)";

impl Quantity {
    /// The quantity a column name stands for.
    pub fn from_name(name: &str) -> Option<Quantity> {
        Some(match name {
            "s" => Quantity::S,
            "curvature" => Quantity::Curvature,
            "degree" => Quantity::Degree,
            "radius" => Quantity::Radius,
            "superelevation" => Quantity::Superelevation,
            "theta" => Quantity::Theta,
            "grade" => Quantity::Grade,
            _ => return None,
        })
    }

    /// The column name.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::S => "s",
            Quantity::Curvature => "curvature",
            Quantity::Degree => "degree",
            Quantity::Radius => "radius",
            Quantity::Superelevation => "superelevation",
            Quantity::Theta => "theta",
            Quantity::Grade => "grade",
        }
    }

    /// The SI value of `value` given in the declared `units`; `Err` says what is expected.
    pub fn to_si(self, value: f64, units: &Units) -> Result<f64, String> {
        match self {
            Quantity::S => Ok(units.station.to_metres(value)),
            Quantity::Curvature => Ok(units.curvature(value)),
            Quantity::Degree => units.curvature_from_degree(value),
            Quantity::Radius => Ok(units.curvature_from_radius(value)),
            Quantity::Superelevation => Ok(units.superelevation.to_metres(value)),
            Quantity::Theta => {
                let theta = units.theta(value);
                if theta.abs() < std::f64::consts::FRAC_PI_2 {
                    Ok(theta)
                } else {
                    Err(format!(
                        "theta = {} is not a vertical-development angle: expected |θ| < π/2",
                        crate::output::number::format_f64(value)
                    ))
                }
            }
            Quantity::Grade => {
                // atan of a huge grade rounds to π/2: a vertical track, refused as θ is.
                let theta = units.theta_from_grade(value);
                if theta.abs() < std::f64::consts::FRAC_PI_2 {
                    Ok(theta)
                } else {
                    Err(format!(
                        "grade = {} gives θ = ±π/2 (a vertical track): expected a finite slope",
                        crate::output::number::format_f64(value)
                    ))
                }
            }
        }
    }
}

/// Parses a number, refusing NaN and infinities.
pub fn parse_number(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("empty field: expected a number".to_string());
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!(
            "`{}` is not finite: expected a finite number",
            crate::error::excerpt(t)
        )),
        Err(_) => Err(format!("`{}` is not a number", crate::error::excerpt(t))),
    }
}

/// Which column holds each quantity, checked against the rules: every
/// required quantity once, no alternative twice, no unknown name.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    s: usize,
    curvature: (Quantity, usize),
    superelevation: usize,
    vertical: Option<(Quantity, usize)>,
}

impl Layout {
    /// Checks the header `names` of `file` (header at `line`).
    pub fn from_header<'a>(
        file: &Path,
        line: u64,
        names: impl IntoIterator<Item = &'a str>,
    ) -> Result<Layout, InputError> {
        let mut s = None;
        let mut curvature: Option<(Quantity, usize)> = None;
        let mut superelevation = None;
        let mut vertical: Option<(Quantity, usize)> = None;
        let mut count = 0;
        for (i, raw) in names.into_iter().enumerate() {
            count += 1;
            let name = raw.trim();
            let col = i as u64 + 1;
            let q = Quantity::from_name(name).ok_or_else(|| {
                InputError::new(
                    file,
                    line,
                    col,
                    format!("unknown column `{name}`: expected {COLUMN_NAMES}"),
                )
            })?;
            let duplicate = |other: Quantity| {
                InputError::new(
                    file,
                    line,
                    col,
                    format!(
                        "column `{name}` repeats the quantity of column `{}`: give it once",
                        other.name()
                    ),
                )
            };
            match q {
                Quantity::S => match s {
                    None => s = Some(i),
                    Some(_) => return Err(duplicate(Quantity::S)),
                },
                Quantity::Superelevation => match superelevation {
                    None => superelevation = Some(i),
                    Some(_) => return Err(duplicate(Quantity::Superelevation)),
                },
                Quantity::Curvature | Quantity::Degree | Quantity::Radius => match curvature {
                    None => curvature = Some((q, i)),
                    Some((other, _)) => return Err(duplicate(other)),
                },
                Quantity::Theta | Quantity::Grade => match vertical {
                    None => vertical = Some((q, i)),
                    Some((other, _)) => return Err(duplicate(other)),
                },
            }
        }
        if count == 0 {
            return Err(InputError::new(
                file,
                line,
                1,
                format!("empty header: expected the columns {COLUMN_NAMES}"),
            ));
        }
        let missing = |what: &str| {
            InputError::new(
                file,
                line,
                count as u64 + 1,
                format!("missing column `{what}`: expected the columns {COLUMN_NAMES}"),
            )
        };
        Ok(Layout {
            s: s.ok_or_else(|| missing("s"))?,
            curvature: curvature.ok_or_else(|| missing("curvature"))?,
            superelevation: superelevation.ok_or_else(|| missing("superelevation"))?,
            vertical,
        })
    }
}

/// Parses CSV `text` (read from `file`) with the declared `units` into table points, in file order.
///
/// Only the format is checked here; the table rules (order, cant base, count)
/// are [`super::validate::check_points`].
pub fn parse_table(file: &Path, text: &str, units: &Units) -> Result<Vec<TablePoint>, Error> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let csv_error = |e: csv::Error| -> Error {
        let line = e.position().map_or(0, |p| p.line());
        InputError::new(file, line, 0, format!("malformed CSV: {e}")).into()
    };
    let header = match records.next() {
        None => {
            return Err(InputError::new(
                file,
                1,
                1,
                format!("empty file: expected a header line with the columns {COLUMN_NAMES}"),
            )
            .into());
        }
        Some(r) => r.map_err(csv_error)?,
    };
    let mut lines = LineCounter::new(text);
    let header_line = lines.line_of(&header);
    let layout = Layout::from_header(file, header_line, header.iter())?;
    let width = header.len();
    let mut points = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        // A line of spaces is a blank line, and blank lines are ignored.
        if record.len() == 1 && record[0].is_empty() {
            continue;
        }
        let line = lines.line_of(&record);
        if record.len() != width {
            return Err(InputError::new(
                file,
                line,
                record.len().min(width) as u64 + 1,
                format!("{} fields, expected {width} as in the header", record.len()),
            )
            .into());
        }
        let field = |q: Quantity, index: usize| -> Result<f64, Error> {
            let col = index as u64 + 1;
            let value = parse_number(&record[index])
                .map_err(|m| InputError::new(file, line, col, format!("{}: {m}", q.name())))?;
            q.to_si(value, units)
                .map_err(|m| InputError::new(file, line, col, m).into())
        };
        let theta = match layout.vertical {
            Some((q, i)) => field(q, i)?,
            None => 0.0,
        };
        points.push(TablePoint {
            s: field(Quantity::S, layout.s)?,
            curvature: field(layout.curvature.0, layout.curvature.1)?,
            superelevation: field(Quantity::Superelevation, layout.superelevation)?,
            theta,
            origin: Location {
                line,
                s_column: layout.s as u64 + 1,
                curvature_column: layout.curvature.1 as u64 + 1,
                superelevation_column: layout.superelevation as u64 + 1,
            },
        });
    }
    Ok(points)
}

/// Line numbers of records.
///
/// The csv reader's own line count skips blank and comment lines, and its
/// byte position points at the start of what it skipped before a record, so
/// the record's line is found by skipping those lines here too. Records come
/// in order, so newlines are counted once overall.
struct LineCounter<'a> {
    text: &'a str,
    pos: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        LineCounter {
            text,
            pos: 0,
            line: 1,
        }
    }

    fn line_of(&mut self, record: &csv::StringRecord) -> u64 {
        let bytes = self.text.as_bytes();
        let mut start = record
            .position()
            .map_or(0, |p| p.byte() as usize)
            .min(bytes.len());
        loop {
            match bytes.get(start) {
                Some(b'\n') => start += 1,
                Some(b'\r') if bytes.get(start + 1) == Some(&b'\n') => start += 2,
                Some(b'#') => {
                    start = bytes[start..]
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(bytes.len(), |i| start + i + 1);
                }
                _ => break,
            }
        }
        if start >= self.pos {
            self.line += bytes[self.pos..start]
                .iter()
                .filter(|&&b| b == b'\n')
                .count() as u64;
            self.pos = start;
        }
        self.line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<TablePoint>, String> {
        parse_table(Path::new("t.csv"), text, &Units::default()).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_columns_in_any_order_with_comments() {
        let p = parse("# Table 1\nsuperelevation, s ,curvature,theta\n0,0,0,0\n# spiral\n0.0381,45.72,0.00286,0.005\n").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].s, 45.72);
        assert_eq!(p[1].curvature, 0.00286);
        assert_eq!(p[1].superelevation, 0.0381);
        assert_eq!(p[1].theta, 0.005);
        assert_eq!(p[1].origin.line, 5);
        assert_eq!(p[1].origin.s_column, 2);
    }

    #[test]
    fn grade_column_gives_theta() {
        let p = parse("s,curvature,superelevation,grade\n0,0,0,0.01\n").unwrap();
        assert_eq!(p[0].theta, 0.01f64.atan());
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse("s,curvature,superelevation\n0,0,0\n10,abc,0\n").unwrap_err();
        assert_eq!(e, "t.csv:3:2: curvature: `abc` is not a number");
        let e = parse("s,curvature,superelevation\n0,inf,0\n").unwrap_err();
        assert!(
            e.starts_with("t.csv:2:2: curvature: `inf` is not finite"),
            "{e}"
        );
        let e = parse("s,curvature,cant\n").unwrap_err();
        assert!(e.starts_with("t.csv:1:3: unknown column `cant`"), "{e}");
        let e = parse("s,curvature\n").unwrap_err();
        assert!(
            e.starts_with("t.csv:1:3: missing column `superelevation`"),
            "{e}"
        );
        let e = parse("s,curvature,radius,superelevation\n").unwrap_err();
        assert!(
            e.contains("repeats the quantity of column `curvature`"),
            "{e}"
        );
        let e = parse("s,curvature,superelevation\n0,0\n").unwrap_err();
        assert!(e.starts_with("t.csv:2:3: 2 fields, expected 3"), "{e}");
        let e = parse("# c\n\ns,curvature,superelevation\n\n0,0,0\n# x\n\n1,x,0\n").unwrap_err();
        assert!(e.starts_with("t.csv:8:2:"), "{e}");
        let e = parse("").unwrap_err();
        assert!(e.starts_with("t.csv:1:1: empty file"), "{e}");
        let e = parse("s,curvature,superelevation\n0,0,0\n  \n\t\n1,0,x\n").unwrap_err();
        assert!(e.starts_with("t.csv:5:3:"), "{e}");
    }
}
