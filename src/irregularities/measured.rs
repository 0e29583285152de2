//! Measured irregularities: a CSV series by station, in trackprep's own
//! columns (those of `<stem>.irregularities.csv`, metres) or in a
//! recording car's, declared by a layout TOML:
//!
//! ```toml
//! delimiter = ";"                 # one character, default: "," (or ";"/tab where the header has no comma)
//! station_offset = 1000.0         # m, added to the file's stations (after their unit)
//! reverse = false                 # true: the car ran against the stationing (track station = station_offset − file station; left and right swap)
//! lateral_positive = "left"       # "right": the file's lateral channels are + to the right
//! cross_level_positive = "right"  # "left": a positive cross level raises the left rail
//!
//! [columns]                       # the header's names; matched without regard to case
//! station = "Distance"
//! vertical_left = "Top L"         # the vertical pair: vertical_left and vertical_right, or vertical and cross_level
//! vertical_right = "Top R"
//! alignment = "Align"             # the lateral pair: lateral_left and lateral_right, or alignment and gauge
//! gauge = "Gauge"
//!
//! [units]
//! station = "m"                   # "m" | "km" | "ft" | "km+m" | "sta+ft"
//! irregularities = "mm"           # "m" | "mm" | "in"
//! ```
//!
//! Files read with a layout may hold other columns (twist, curvature,
//! speed): the layout names what it reads. In trackprep's own columns an
//! unknown name is an error, as a misspelt column would otherwise be lost.

use super::{Irr, Series};
use crate::convert::layout::StationFormat;
use crate::error::{Error, InputError};
use crate::input::units::CantUnit;
use std::path::{Path, PathBuf};

/// How the columns of a measured file are read.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The file the layout came from (`None`: trackprep's own columns).
    pub source: Option<PathBuf>,
    delimiter: Option<u8>,
    station: String,
    channels: Vec<(Irr, String)>,
    station_format: StationFormat,
    unit: CantUnit,
    station_offset: f64,
    reverse: bool,
    lateral_sign: f64,
    cross_level_sign: f64,
}

impl Default for Layout {
    /// trackprep's own columns, metres: any of [`Irr::ALL`]'s names.
    fn default() -> Self {
        Layout {
            source: None,
            delimiter: None,
            station: "station".into(),
            channels: Irr::ALL
                .iter()
                .map(|&c| (c, c.name().to_string()))
                .collect(),
            station_format: StationFormat::Metre,
            unit: CantUnit::Metre,
            station_offset: 0.0,
            reverse: false,
            lateral_sign: 1.0,
            cross_level_sign: 1.0,
        }
    }
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutFile {
    delimiter: Option<String>,
    #[serde(default)]
    station_offset: f64,
    #[serde(default)]
    reverse: bool,
    #[serde(default)]
    lateral_positive: Side,
    #[serde(default = "right")]
    cross_level_positive: Side,
    columns: LayoutColumns,
    #[serde(default)]
    units: LayoutUnits,
}

fn right() -> Side {
    Side::Right
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
enum Side {
    #[default]
    Left,
    Right,
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutColumns {
    station: String,
    vertical_left: Option<String>,
    vertical_right: Option<String>,
    lateral_left: Option<String>,
    lateral_right: Option<String>,
    vertical: Option<String>,
    alignment: Option<String>,
    cross_level: Option<String>,
    gauge: Option<String>,
}

#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutUnits {
    #[serde(default)]
    station: StationFormat,
    #[serde(default)]
    irregularities: CantUnit,
}

impl Layout {
    /// The layout of the TOML file at `path`.
    pub fn load(path: &Path) -> Result<Layout, Error> {
        let text = crate::input::file::read_text(path)?;
        Layout::parse(path, &text)
    }

    /// The layout of the TOML file at `path` where one is given
    /// (`--irregularities-layout`), else trackprep's own columns.
    pub fn load_or_default(path: Option<&Path>) -> Result<Layout, Error> {
        match path {
            Some(path) => Layout::load(path),
            None => Ok(Layout::default()),
        }
    }

    /// [`Layout::load`] of `text` read from `path`; errors name its line and column.
    pub fn parse(path: &Path, text: &str) -> Result<Layout, Error> {
        let file: LayoutFile = toml::from_str(text).map_err(|e| {
            let (line, column) = crate::input::line_column(text, e.span().map_or(0, |s| s.start));
            InputError::new(path, line, column, e.message().trim().to_string())
        })?;
        let delimiter = match file.delimiter.as_deref() {
            None => None,
            Some("\\t") => Some(b'\t'),
            Some(d) if d.len() == 1 && d != "\"" && d != "\n" => Some(d.as_bytes()[0]),
            Some(d) => {
                return Err(InputError::new(
                    path,
                    0,
                    0,
                    format!(
                    "delimiter `{d}`: expected one ASCII character such as \",\", \";\" or \"\\t\""
                ),
                )
                .into())
            }
        };
        if !file.station_offset.is_finite() {
            return Err(
                InputError::new(path, 0, 0, "station_offset: expected a finite number").into(),
            );
        }
        let c = file.columns;
        let named = [
            (Irr::VerticalLeft, c.vertical_left),
            (Irr::VerticalRight, c.vertical_right),
            (Irr::LateralLeft, c.lateral_left),
            (Irr::LateralRight, c.lateral_right),
            (Irr::Vertical, c.vertical),
            (Irr::Alignment, c.alignment),
            (Irr::CrossLevel, c.cross_level),
            (Irr::Gauge, c.gauge),
        ];
        let channels: Vec<(Irr, String)> = named
            .into_iter()
            .filter_map(|(ch, name)| name.map(|n| (ch, n.trim().to_lowercase())))
            .collect();
        let have = |ch| channels.iter().any(|(c, _)| *c == ch);
        pairs(&have).map_err(|m| InputError::new(path, 0, 0, format!("[columns]: {m}")))?;
        Ok(Layout {
            source: Some(path.to_path_buf()),
            delimiter,
            station: c.station.trim().to_lowercase(),
            channels,
            station_format: file.units.station,
            unit: file.units.irregularities,
            station_offset: file.station_offset,
            reverse: file.reverse,
            lateral_sign: match file.lateral_positive {
                Side::Left => 1.0,
                Side::Right => -1.0,
            },
            cross_level_sign: match file.cross_level_positive {
                Side::Right => 1.0,
                Side::Left => -1.0,
            },
        })
    }
}

/// Which pairs the channels `have` give: the vertical pair (vl and vr, or
/// vertical and cross level) and the lateral pair (ll and lr, or alignment
/// and gauge); `Err` says what is missing.
fn pairs(have: &dyn Fn(Irr) -> bool) -> Result<(bool, bool), String> {
    let rails_v = have(Irr::VerticalLeft) && have(Irr::VerticalRight);
    let centre_v = have(Irr::Vertical) && have(Irr::CrossLevel);
    let rails_l = have(Irr::LateralLeft) && have(Irr::LateralRight);
    let centre_l = have(Irr::Alignment) && have(Irr::Gauge);
    if !(rails_v || centre_v) {
        return Err("expected the vertical channels: vertical_left and vertical_right, or vertical and cross_level".into());
    }
    if !(rails_l || centre_l) {
        return Err(
            "expected the lateral channels: lateral_left and lateral_right, or alignment and gauge"
                .into(),
        );
    }
    Ok((rails_v, rails_l))
}

/// A measured series as read, with where its rows are in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The file.
    pub path: PathBuf,
    /// The series, in the track's stationing and SPEC 8's signs, stations increasing.
    pub series: Series,
    /// The file lines of the first and last samples (in the track's order).
    pub lines: (u64, u64),
    /// The station column (1-based field).
    pub station_column: u64,
}

/// [`read`] with the layout file `layout`, or trackprep's own columns without one.
pub fn read_with_layout(path: &Path, layout: Option<&Path>) -> Result<Measured, Error> {
    read(path, &Layout::load_or_default(layout)?)
}

/// Reads the measured series at `path` with `layout`.
pub fn read(path: &Path, layout: &Layout) -> Result<Measured, Error> {
    let text = crate::input::file::read_csv_text(path)?;
    parse(path, &text, layout)
}

/// [`read`] of `text` read from `path`.
pub fn parse(path: &Path, text: &str, layout: &Layout) -> Result<Measured, Error> {
    parse_part(path, text, layout, 0, true)
}

/// [`parse`] of a part of a file: `text` is the header line and then some
/// of the file's lines, the first of which is line `shift` + 2 of the file;
/// without `whole`, a part may hold fewer than two samples.
fn parse_part(
    path: &Path,
    text: &str,
    layout: &Layout,
    shift: u64,
    whole: bool,
) -> Result<Measured, Error> {
    let header_text = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let delimiter = layout
        .delimiter
        .unwrap_or_else(|| crate::input::csv::delimiter_of(header_text));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .delimiter(delimiter)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let csv_error = |e: csv::Error| -> Error {
        let line = e.position().map_or(0, |p| p.line());
        InputError::new(path, line, 0, format!("malformed CSV: {e}")).into()
    };
    let expected = || {
        let names: Vec<&str> = std::iter::once(layout.station.as_str())
            .chain(layout.channels.iter().map(|(_, n)| n.as_str()))
            .collect();
        names.join(", ")
    };
    let header = match records.next() {
        None => {
            return Err(InputError::new(
                path,
                1,
                1,
                format!(
                    "empty file: expected a header line with the columns {}",
                    expected()
                ),
            )
            .into())
        }
        Some(r) => r.map_err(csv_error)?,
    };
    let mut lines = crate::input::csv::LineCounter::new(text);
    let header_line = lines.line_of(&header);
    // Field index of the station and of each channel read.
    let mut station_field = None;
    let mut fields: Vec<(Irr, usize)> = Vec::new();
    for (i, name) in header.iter().enumerate() {
        let name = name.trim_start_matches('\u{feff}').trim().to_lowercase();
        let col = i as u64 + 1;
        let at = |m: String| Error::from(InputError::new(path, header_line, col, m));
        if name == layout.station {
            if station_field.replace(i).is_some() {
                return Err(at(format!("`{name}` appears twice")));
            }
            continue;
        }
        match layout.channels.iter().find(|(_, n)| *n == name) {
            Some(&(ch, _)) => {
                if fields.iter().any(|(c, _)| *c == ch) {
                    return Err(at(format!("`{name}` appears twice")));
                }
                fields.push((ch, i));
            }
            None if layout.source.is_none() => {
                return Err(at(format!(
                    "unknown column `{name}`: expected {}",
                    expected()
                )))
            }
            None => {}
        }
    }
    let Some(station_field) = station_field else {
        return Err(InputError::new(
            path,
            header_line,
            1,
            format!(
                "no `{}` column: expected the columns {}",
                layout.station,
                expected()
            ),
        )
        .into());
    };
    let have = |ch| fields.iter().any(|(c, _)| *c == ch);
    let (rails_v, rails_l) = pairs(&have).map_err(|m| InputError::new(path, header_line, 1, m))?;
    let use_field = |ch: Irr| fields.iter().find(|(c, _)| *c == ch).map(|&(_, i)| i);
    // Per sample: station, then vl, vr, ll, lr as the file means them (before a reversal).
    let (v_fields, l_fields) = (
        match rails_v {
            true => [use_field(Irr::VerticalLeft), use_field(Irr::VerticalRight)],
            false => [use_field(Irr::Vertical), use_field(Irr::CrossLevel)],
        },
        match rails_l {
            true => [use_field(Irr::LateralLeft), use_field(Irr::LateralRight)],
            false => [use_field(Irr::Alignment), use_field(Irr::Gauge)],
        },
    );
    let width = header.len();
    let mut station = Vec::new();
    let mut rails: [Vec<f64>; 4] = Default::default();
    let mut row_lines = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        if record.len() == 1 && record[0].is_empty() {
            continue;
        }
        let line = lines.line_of(&record) + shift;
        if record.len() != width {
            return Err(InputError::new(
                path,
                line,
                record.len().min(width) as u64 + 1,
                format!("{} fields, expected {width} as in the header", record.len()),
            )
            .into());
        }
        let value = |i: usize, name: &str| -> Result<f64, Error> {
            let at = |m: String| Error::from(InputError::new(path, line, i as u64 + 1, m));
            let v = crate::input::csv::parse_number(&record[i])
                .map_err(|m| at(format!("{name}: {m}")))?;
            Ok(layout.unit.to_metres(v))
        };
        let s = layout
            .station_format
            .parse(&record[station_field])
            .map_err(|m| {
                InputError::new(
                    path,
                    line,
                    station_field as u64 + 1,
                    format!("{}: {m}", layout.station),
                )
            })?;
        let s = match layout.reverse {
            false => s + layout.station_offset,
            true => layout.station_offset - s,
        };
        let [a, b] = v_fields.map(|f| f.expect("pair checked"));
        let [c, d] = l_fields.map(|f| f.expect("pair checked"));
        let (x1, x2) = (value(a, &header[a])?, value(b, &header[b])?);
        let (y1, y2) = (value(c, &header[c])?, value(d, &header[d])?);
        // To rails in the file's own frame, with its signs made SPEC 8's.
        let (vl, vr) = match rails_v {
            true => (x1, x2),
            false => {
                let cl = layout.cross_level_sign * x2;
                (x1 - cl / 2.0, x1 + cl / 2.0)
            }
        };
        let (ll, lr) = match rails_l {
            true => (layout.lateral_sign * y1, layout.lateral_sign * y2),
            false => {
                let (al, g) = (layout.lateral_sign * y1, y2);
                (al + g / 2.0, al - g / 2.0)
            }
        };
        // A car running against the stationing has the track's right rail on its left, and its left is the track's right.
        let [vl, vr, ll, lr] = match layout.reverse {
            false => [vl, vr, ll, lr],
            true => [vr, vl, -lr, -ll],
        };
        station.push(s);
        for (r, v) in rails.iter_mut().zip([vl, vr, ll, lr]) {
            r.push(v);
        }
        row_lines.push(line);
    }
    if layout.reverse {
        station.reverse();
        row_lines.reverse();
        for r in &mut rails {
            r.reverse();
        }
    }
    let col = station_field as u64 + 1;
    if station.len() < 2 && whole {
        return Err(InputError::new(
            path,
            row_lines.first().copied().unwrap_or(header_line),
            col,
            format!(
                "{} sample(s): expected at least two rows under the header",
                station.len()
            ),
        )
        .into());
    }
    for i in 1..station.len() {
        if station[i] <= station[i - 1] {
            let (at, before) = match layout.reverse {
                false => (row_lines[i], row_lines[i - 1]),
                true => (row_lines[i - 1], row_lines[i]),
            };
            return Err(InputError::new(
                path,
                at,
                col,
                format!(
                    "station {} m does not {} the station {} m of line {before}: expected the stations to {}",
                    crate::number::format_f64(station[i]),
                    if layout.reverse { "decrease from" } else { "increase from" },
                    crate::number::format_f64(station[i - 1]),
                    if layout.reverse {
                        "decrease strictly (reverse = true)"
                    } else {
                        "increase strictly"
                    }
                ),
            )
            .into());
        }
    }
    let lines = match row_lines.len() {
        0 => (header_line, header_line),
        n => (row_lines[0], row_lines[n - 1]),
    };
    Ok(Measured {
        path: path.to_path_buf(),
        series: Series::from_rails(station, rails),
        lines,
        station_column: col,
    })
}

/// A measured file read a part at a time, so that a long series (a
/// recording car's run of thousands of kilometres) needs memory for one
/// part only: each part is a [`Measured`] of some consecutive samples, in
/// the track's order. A file whose layout reverses the direction of
/// running is read whole, as one part (its first sample is its last line).
pub struct Parts<'a> {
    path: &'a Path,
    layout: &'a Layout,
    source: PartSource,
    /// The file's header line, which every later part is parsed under.
    header: String,
    /// The last sample so far: its station and line.
    last: Option<(f64, u64)>,
}

enum PartSource {
    Whole(Option<Measured>),
    Chunks(crate::input::file::TextChunks),
}

/// Bytes of text per part.
const PART_BYTES: usize = 8 << 20;

impl<'a> Parts<'a> {
    /// The parts of the file at `path` read with `layout`.
    pub fn open(path: &'a Path, layout: &'a Layout) -> Result<Parts<'a>, Error> {
        Parts::open_sized(path, layout, PART_BYTES)
    }

    /// [`Parts::open`] with parts of about `bytes` of text.
    fn open_sized(path: &'a Path, layout: &'a Layout, bytes: usize) -> Result<Parts<'a>, Error> {
        let source = match layout.reverse || crate::error::is_stdin(path) {
            true => PartSource::Whole(Some(read(path, layout)?)),
            false => PartSource::Chunks(crate::input::file::TextChunks::open(path, bytes)?),
        };
        Ok(Parts {
            path,
            layout,
            source,
            header: String::new(),
            last: None,
        })
    }

    /// The next part, or `None` after the last.
    pub fn next_part(&mut self) -> Result<Option<Measured>, Error> {
        let chunks = match &mut self.source {
            PartSource::Whole(whole) => return Ok(whole.take()),
            PartSource::Chunks(chunks) => chunks,
        };
        let Some((first_line, text)) = chunks.next_chunk()? else {
            if self.last.is_none() {
                // No sample at all: the whole file's own message.
                return Err(parse(self.path, &self.header, self.layout).unwrap_err());
            }
            return Ok(None);
        };
        let part = if first_line == 1 {
            self.header = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty() && !l.starts_with('#'))
                .unwrap_or("")
                .to_string();
            parse_part(self.path, &text, self.layout, 0, false)?
        } else {
            let text = format!("{}\n{text}", self.header);
            parse_part(self.path, &text, self.layout, first_line - 2, false)?
        };
        if let (Some((before, line)), Some(&first)) = (self.last, part.series.station.first()) {
            if first <= before {
                return Err(InputError::new(
                    self.path,
                    part.lines.0,
                    part.station_column,
                    format!(
                        "station {} m does not increase from the station {} m of line {line}: expected the stations to increase strictly",
                        crate::number::format_f64(first),
                        crate::number::format_f64(before),
                    ),
                )
                .into());
            }
        }
        if let Some(&last) = part.series.station.last() {
            self.last = Some((last, part.lines.1));
        }
        Ok(Some(part))
    }
}

impl Measured {
    /// Refuses a series that does not cover the stations [start, end] of
    /// the track, saying which part is missing.
    pub fn check_covers(&self, start: f64, end: f64) -> Result<(), Error> {
        let s = &self.series.station;
        check_covers(
            &self.path,
            (s[0], s[s.len() - 1]),
            self.lines,
            self.station_column,
            (start, end),
        )
    }
}

/// Refuses a series of the file at `path`, whose samples run from station
/// `stations.0` (at line `lines.0`) to `stations.1` (line `lines.1`) in
/// column `column`, that does not cover the track's stations `track`.
pub fn check_covers(
    path: &Path,
    stations: (f64, f64),
    lines: (u64, u64),
    column: u64,
    track: (f64, f64),
) -> Result<(), Error> {
    let ((first, last), (start, end)) = (stations, track);
    let tol = 1e-6 * start.abs().max(end.abs()).max(1.0);
    let f = crate::number::format_f64;
    if first > start + tol {
        return Err(InputError::new(
            path,
            lines.0,
            column,
            format!(
                "the series starts at station {} m, after the track's start at {} m: the track's first {} m are not covered",
                f(first),
                f(start),
                f(first - start)
            ),
        )
        .into());
    }
    if last < end - tol {
        return Err(InputError::new(
            path,
            lines.1,
            column,
            format!(
                "the series ends at station {} m, before the track's end at {} m: the track's last {} m are not covered",
                f(last),
                f(end),
                f(end - last)
            ),
        )
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn own(text: &str) -> Result<Measured, Error> {
        parse(Path::new("m.csv"), text, &Layout::default())
    }

    #[test]
    fn the_own_columns_read_back_in_either_form() {
        let rails = own("station,vertical_left,vertical_right,lateral_left,lateral_right\n0,1,2,3,4\n1,1,2,3,4\n").unwrap();
        assert_eq!(rails.series.channel(Irr::CrossLevel), [1.0, 1.0]);
        assert_eq!(rails.series.channel(Irr::Gauge), [-1.0, -1.0]);
        let centre =
            own("station,vertical,alignment,cross_level,gauge\n0,1,0,0.5,-0.2\n1,1,0,0.5,-0.2\n")
                .unwrap();
        assert_eq!(centre.series.channel(Irr::VerticalRight), [1.25, 1.25]);
        assert_eq!(centre.series.channel(Irr::LateralLeft), [-0.1, -0.1]);
    }

    #[test]
    fn bad_files_are_refused_at_their_line_and_column() {
        let e = |t: &str| own(t).unwrap_err().to_string();
        assert_eq!(
            e("station,vertical,alignment,cross_level,gauge,top\n0,0,0,0,0,0\n"),
            "m.csv:1:6: unknown column `top`: expected station, vertical_left, vertical_right, lateral_left, lateral_right, vertical, alignment, cross_level, gauge"
        );
        assert!(e("station,vertical,alignment,cross_level\n0,0,0,0\n")
            .starts_with("m.csv:1:1: expected the lateral channels"));
        assert_eq!(
            e("station,vertical,alignment,cross_level,gauge\n0,0,0,0,0\n1,0,NaN,0,0\n"),
            "m.csv:3:3: alignment: `NaN` is not finite: expected a finite number"
        );
        assert!(
            e("station,vertical,alignment,cross_level,gauge\n0,0,0,0,0\n0,0,0,0,0\n").starts_with(
                "m.csv:3:1: station 0 m does not increase from the station 0 m of line 2"
            )
        );
        let m = own("station,vertical,alignment,cross_level,gauge\n5,0,0,0,0\n\n# c\n90,0,0,0,0\n")
            .unwrap();
        assert_eq!(
            m.check_covers(0.0, 90.0).unwrap_err().to_string(),
            "m.csv:2:1: the series starts at station 5 m, after the track's start at 0 m: the track's first 5 m are not covered"
        );
        assert!(m
            .check_covers(5.0, 100.0)
            .unwrap_err()
            .to_string()
            .starts_with("m.csv:5:1: the series ends at station 90 m"));
        assert!(m.check_covers(5.0, 90.0).is_ok());
    }

    #[test]
    fn a_layout_converts_units_signs_offsets_and_the_direction() {
        let layout = Layout::parse(
            Path::new("l.toml"),
            "delimiter = \";\"\nstation_offset = 100.0\nreverse = true\nlateral_positive = \"right\"\n[columns]\nstation = \"Dist\"\nvertical_left = \"TopL\"\nvertical_right = \"TopR\"\nalignment = \"Align\"\ngauge = \"Gauge\"\n[units]\nirregularities = \"mm\"\n",
        )
        .unwrap();
        let text = "Dist;TopL;TopR;Align;Gauge;Twist\n0;1;2;3;4;9\n10;5;6;7;8;9\n";
        let m = parse(Path::new("car.csv"), text, &layout).unwrap();
        // Stations 100 − file station, increasing: the second row first.
        assert_eq!(m.series.station, [90.0, 100.0]);
        assert_eq!(m.lines, (3, 2));
        // The car's left rail is the track's right; its "+ right" alignment is + left on the track after the reversal.
        assert_eq!(m.series.channel(Irr::VerticalLeft), [0.006, 0.002]);
        assert_eq!(m.series.channel(Irr::VerticalRight), [0.005, 0.001]);
        assert!((m.series.channel(Irr::Alignment)[0] - 0.007).abs() < 1e-15);
        assert!((m.series.channel(Irr::Gauge)[0] - 0.008).abs() < 1e-15);
        let e = Layout::parse(
            Path::new("l.toml"),
            "[columns]\nstation = \"s\"\n[units]\nirregularities = \"cm\"\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("l.toml:4:18: unknown variant `cm`"), "{e}");
        let e = Layout::parse(
            Path::new("l.toml"),
            "[columns]\nstation = \"s\"\nvertical = \"v\"\n",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("[columns]: expected the vertical channels"),
            "{e}"
        );
    }

    #[test]
    fn parts_of_a_file_are_its_whole_read_and_name_the_lines_a_whole_read_names() {
        let dir = tempfile::tempdir().unwrap();
        let mut text =
            String::from("# a recording car's run\nstation,vertical,alignment,cross_level,gauge\n");
        for i in 0..1000 {
            if i % 97 == 0 {
                text.push_str("# a comment between samples\n\n");
            }
            text.push_str(&format!(
                "{},{},{},{},{}\n",
                i as f64 * 0.25,
                i,
                -i,
                2 * i,
                3
            ));
        }
        let path = dir.path().join("run.csv");
        std::fs::write(&path, &text).unwrap();
        let layout = Layout::default();
        let whole = read(&path, &layout).unwrap();
        let mut parts = Parts::open_sized(&path, &layout, 1000).unwrap();
        let (mut station, mut lines, mut count) = (Vec::new(), Vec::new(), 0);
        while let Some(p) = parts.next_part().unwrap() {
            station.extend_from_slice(&p.series.station);
            lines.push(p.lines);
            assert_eq!(p.station_column, whole.station_column);
            count += 1;
        }
        assert!(count > 10, "{count} parts");
        assert_eq!(station, whole.series.station);
        assert_eq!((lines[0].0, lines[lines.len() - 1].1), whole.lines);
        // A bad sample deep in the file: the line a whole read names.
        for bad in ["900,1,2,3,4\n", "10,x,2,3,4\n"] {
            let mut broken = text.clone();
            let at = broken.match_indices('\n').nth(700).unwrap().0 + 1;
            broken.insert_str(at, bad);
            std::fs::write(&path, &broken).unwrap();
            let expected = read(&path, &layout).unwrap_err().to_string();
            let mut parts = Parts::open_sized(&path, &layout, 1000).unwrap();
            let got = loop {
                match parts.next_part() {
                    Ok(Some(_)) => continue,
                    Ok(None) => panic!("no error for {bad}"),
                    Err(e) => break e.to_string(),
                }
            };
            let prefix = |e: &str| e.split(": ").take(2).collect::<Vec<_>>().join(": ");
            assert_eq!(prefix(&got), prefix(&expected), "{got} / {expected}");
        }
    }
}
