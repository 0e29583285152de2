//! Reading either side of a diff into a [`Report`].
//!
//! A file is recognised by its extension, then by its header:
//! - `.toml`: a TOML track file, built in memory;
//! - `.mcap`: the joint records of an MCAP file written by `build --format mcap`;
//! - anything else is CSV, and its first line that is neither blank nor a `#`
//!   comment decides: a discontinuity report (`joint,s,left_kind,right_kind,…`),
//!   a segment table (`s,curvature,superelevation,…`, built in memory), or an
//!   error — a node file, an empty file, or a header that is neither.
//!
//! Track inputs are built with their own settings (a TOML's `[settings]`, the
//! defaults for a bare CSV table), and nothing is written.

use super::{JointRow, RailKink, Report, SourceKind, QUANTITY_COUNT};
use crate::columns::JointColumn;
use crate::error::{Error, InputError};
use crate::format::csv::JointsReader;
use crate::geometry::Track;
use crate::input::csv::Layout;
use crate::input::{read_csv_text, read_track_named, SettingsOverride};
use std::path::Path;

/// Reads a discontinuity report or builds a track input, whichever `path` is.
pub fn read_report(path: &Path) -> Result<Report, Error> {
    read_report_of(path, None)
}

/// [`read_report`], building only the alignment called `alignment` of an
/// IFC or LandXML file (required where it holds several).
pub fn read_report_of(path: &Path, alignment: Option<&str>) -> Result<Report, Error> {
    match extension(path).as_deref() {
        Some("toml") => read_track_input(path, None, SourceKind::TrackToml),
        // The other side of the diff may be another kind of file: the
        // alignment's name applies to the alignment files only.
        Some("ifc" | "xml" | "landxml") => {
            read_track_input(path, alignment, SourceKind::AlignmentFile)
        }
        Some("mcap") => {
            let (_, joints) = crate::format::mcap::read::read_joints(path)?;
            Ok(Report {
                path: path.to_path_buf(),
                kind: SourceKind::Mcap,
                header_line: 0,
                quantities: [true; QUANTITY_COUNT],
                joints,
                worst_rail_kink: None,
            })
        }
        _ => read_csv(path),
    }
}

/// The joints of a report as they are read, one at a time.
pub enum Rows {
    /// A joints CSV file, read line by line.
    Csv(Box<JointsReader<std::io::BufReader<std::fs::File>>>),
    /// Joints read whole (MCAP records, a report from standard input).
    Held(std::vec::IntoIter<JointRow>),
    /// The joints of a track built in memory, made one by one.
    Track {
        /// The track.
        track: Box<Track>,
        /// The next joint's segment.
        next: usize,
    },
}

impl Rows {
    /// The next joint, `None` after the last.
    pub fn next_row(&mut self) -> Result<Option<JointRow>, Error> {
        match self {
            Rows::Csv(reader) => reader.next_row(),
            Rows::Held(rows) => Ok(rows.next()),
            Rows::Track { track, next } => {
                let row = crate::report::joint(track, *next).map(|j| j.row());
                *next += 1;
                Ok(row)
            }
        }
    }

    /// Every joint left, in order of s, with the line each came from (0
    /// where the joints are not a CSV file's); a repeated s is an error.
    pub fn sorted(mut self, path: &Path) -> Result<Vec<JointRow>, Error> {
        let mut rows = Vec::new();
        while let Some(row) = self.next_row()? {
            let line = match &self {
                Rows::Csv(reader) => reader.line(),
                _ => 0,
            };
            rows.push((row, line));
        }
        rows.sort_by(|a, b| a.0.s.total_cmp(&b.0.s));
        if let Some(w) = rows.windows(2).find(|w| w[0].0.s == w[1].0.s) {
            let (first, second) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            return Err(InputError::new(
                path,
                second,
                0,
                format!(
                    "s = {} m is the joint of line {first} too: expected each joint once",
                    crate::number::format_f64(w[0].0.s)
                ),
            )
            .into());
        }
        Ok(rows.into_iter().map(|(row, _)| row).collect())
    }
}

/// [`read_report_of`] without reading the joints: the report (its joints
/// empty) and its joints to read one by one. A joints CSV file is read
/// line by line, in any order of s; a track input is built and its
/// joints made as they are read.
pub fn open_report_of(path: &Path, alignment: Option<&str>) -> Result<(Report, Rows), Error> {
    let track_input = |alignment, kind| -> Result<(Report, Rows), Error> {
        let mut input = read_track_named(path, &SettingsOverride::default(), alignment)?;
        // The alignment holds all the track needs: the rows go first.
        input.rows = Vec::new();
        let track = Track::new(&input.alignment);
        drop(input);
        let report = Report {
            path: path.to_path_buf(),
            kind,
            header_line: 0,
            quantities: [true; QUANTITY_COUNT],
            joints: Vec::new(),
            worst_rail_kink: Some(
                crate::rails::worst_kink(&track, &crate::rails::Canting::of(&track))
                    .map(|(j, _)| RailKink::of(&j)),
            ),
        };
        let track = Box::new(track);
        Ok((report, Rows::Track { track, next: 1 }))
    };
    match extension(path).as_deref() {
        Some("toml") => return track_input(None, SourceKind::TrackToml),
        Some("ifc" | "xml" | "landxml") => {
            return track_input(alignment, SourceKind::AlignmentFile)
        }
        Some("mcap") => {}
        _ => match first_header(path) {
            Some(Header::Joints) => {
                let reader = JointsReader::open(path)?.in_any_order();
                let report = Report {
                    path: path.to_path_buf(),
                    kind: SourceKind::JointsCsv,
                    header_line: reader.header_line(),
                    quantities: reader.quantities(),
                    joints: Vec::new(),
                    worst_rail_kink: None,
                };
                return Ok((report, Rows::Csv(Box::new(reader))));
            }
            Some(Header::Table) => return track_input(None, SourceKind::TrackCsv),
            None => {}
        },
    }
    let mut report = read_report_of(path, alignment)?;
    let rows = std::mem::take(&mut report.joints);
    Ok((report, Rows::Held(rows.into_iter())))
}

/// What a CSV file's first data line says it is, where it is plain.
enum Header {
    /// A joints report, to read line by line.
    Joints,
    /// A segment table, to build.
    Table,
}

/// What the first data line of `path`, a regular file, says it is; `None`
/// for anything else (standard input, a node file, an unreadable first
/// line), which is read whole, with the messages of [`read_report`].
fn first_header(path: &Path) -> Option<Header> {
    use std::io::{BufRead, Read};
    if crate::input::file::is_stdin(path) || !path.is_file() {
        return None;
    }
    let file = std::fs::File::open(path).ok()?;
    let mut reader = std::io::BufReader::new(file).take(1 << 20);
    let mut line = String::new();
    let mut number = 0;
    while reader.read_line(&mut line).is_ok_and(|n| n > 0) {
        number += 1;
        let text = line.strip_prefix('\u{feff}').unwrap_or(&line).trim();
        if !text.is_empty() && !text.starts_with('#') {
            let names = fields(text);
            return match () {
                _ if is_node_header(&names) => None,
                _ if names.iter().any(|n| is_joints_column(n)) => Some(Header::Joints),
                _ if Layout::from_header(path, number, names.iter().copied()).is_ok() => {
                    Some(Header::Table)
                }
                _ => None,
            };
        }
        line.clear();
    }
    None
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// Builds a track input (the alignment called `alignment` of an alignment
/// file) in memory and takes its joints.
fn read_track_input(
    path: &Path,
    alignment: Option<&str>,
    kind: SourceKind,
) -> Result<Report, Error> {
    let input = read_track_named(path, &SettingsOverride::default(), alignment)?;
    Ok(report_of_input(path, &input, kind))
}

/// The joints of a track input built in memory, as a report of `path`.
fn report_of_input(path: &Path, input: &crate::input::TrackInput, kind: SourceKind) -> Report {
    let track = Track::new(&input.alignment);
    Report {
        path: path.to_path_buf(),
        kind,
        header_line: 0,
        quantities: [true; QUANTITY_COUNT],
        joints: crate::report::joint_rows(&track),
        worst_rail_kink: Some(
            crate::rails::worst_kink(&track, &crate::rails::Canting::of(&track))
                .map(|(j, _)| RailKink::of(&j)),
        ),
    }
}

/// The lines of a CSV text that carry data: 1-based line number and text, blank and `#` lines skipped.
fn data_lines(text: &str) -> impl Iterator<Item = (u64, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i as u64 + 1, l.strip_prefix('\u{feff}').unwrap_or(l)))
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
}

fn fields(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// Reads a CSV file: a joints report, or a segment table to build.
fn read_csv(path: &Path) -> Result<Report, Error> {
    let text = read_csv_text(path)?;
    parse_csv(path, &text)
}

/// Classifies CSV `text` read from `path` by its header and reads it accordingly.
fn parse_csv(path: &Path, text: &str) -> Result<Report, Error> {
    let Some((line, header)) = data_lines(text).next() else {
        return Err(InputError::new(
            path,
            1,
            1,
            "empty file: expected a joints report (a header `joint,s,left_kind,right_kind,…` \
             and one row per joint) or a track input",
        )
        .into());
    };
    let names = fields(header);
    if is_node_header(&names) {
        return Err(node_file_error(path, line).into());
    }
    let looks_like_joints = names.iter().any(|n| is_joints_column(n));
    if looks_like_joints {
        return parse_joints(path, text);
    }
    match Layout::from_header(path, line, names.iter().copied()) {
        Ok(_) => read_track_input(path, None, SourceKind::TrackCsv),
        Err(e) => Err(InputError::new(
            path,
            e.line,
            e.column,
            format!(
                "neither a joints report (header `joint,s,left_kind,right_kind,…`) nor a \
                 segment table: {}",
                e.message
            ),
        )
        .into()),
    }
}

/// A node file has the position columns a report never has.
fn is_node_header(names: &[&str]) -> bool {
    ["s", "x", "y", "z", "psi"]
        .iter()
        .all(|n| names.contains(n))
}

fn node_file_error(path: &Path, line: u64) -> InputError {
    let name = path.to_string_lossy();
    let hint = match name.strip_suffix(".nodes.csv") {
        Some(stem) => format!("give {stem}.joints.csv"),
        None => "give the <name>.joints.csv that `trackprep build` writes beside it".to_string(),
    };
    let first = crate::columns::NODE_COLUMNS[..5]
        .iter()
        .map(|c| c.name)
        .collect::<Vec<_>>()
        .join(",");
    InputError::new(
        path,
        line,
        1,
        format!(
            "this is a node file (header `{first},…`), not a discontinuity report: \
             {hint}, or the track input"
        ),
    )
}

/// Whether a header name is a joints-report column (`joint` or `<q>_<side>`).
fn is_joints_column(name: &str) -> bool {
    matches!(
        JointColumn::from_name(name),
        Some(JointColumn::Joint | JointColumn::Value(..))
    )
}

/// Parses a joints report (SPEC section 4) with trackprep's one reader of them;
/// columns are found by name, in any order.
pub fn parse_joints(path: &Path, text: &str) -> Result<Report, Error> {
    let mut reader = JointsReader::new(path, text.as_bytes())?;
    let mut joints: Vec<JointRow> = Vec::new();
    while let Some(row) = reader.next_row()? {
        joints.push(row);
    }
    Ok(Report {
        path: path.to_path_buf(),
        kind: SourceKind::JointsCsv,
        header_line: reader.header_line(),
        quantities: reader.quantities(),
        joints,
        worst_rail_kink: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::columns::{Side, Q};
    use crate::format::csv::{joint_header, write_joints};
    use crate::geometry::SegmentKind;
    use crate::input::read_track;

    fn table1() -> Track {
        let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/table1.toml"));
        read_track(path, &SettingsOverride::default())
            .unwrap()
            .track()
    }

    fn table1_report_text() -> String {
        let mut out = Vec::new();
        let rows: Vec<JointRow> = crate::report::joint_rows(&table1());
        write_joints(&rows, &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn parse(text: &str) -> Result<Report, String> {
        parse_csv(Path::new("r.csv"), text).map_err(|e| e.to_string())
    }

    #[test]
    fn a_written_report_reads_back_to_the_built_joints_exactly() {
        let report = parse(&table1_report_text()).unwrap();
        let built: Vec<JointRow> = crate::report::joint_rows(&table1());
        assert_eq!(report.kind, SourceKind::JointsCsv);
        assert_eq!(report.quantities, [true; QUANTITY_COUNT]);
        assert_eq!(report.joints.len(), 2);
        for (read, built) in report.joints.iter().zip(&built) {
            assert_eq!(read.values, built.values);
            assert_eq!((read.index, read.s), (built.index, built.s));
            assert_eq!(
                (read.left_kind, read.right_kind),
                (built.left_kind, built.right_kind)
            );
        }
        // Undefined balance speeds on the tangent side stay undefined.
        assert_eq!(
            report.joints[0].value(Q::BalanceSpeedFrenet, Side::Left),
            None
        );
    }

    #[test]
    fn columns_are_found_by_name_in_any_order() {
        let text = "s,joint,right_kind,left_kind,c_h_jump,c_h_right,c_h_left\n\
                    # a comment\n\n30.48,1,spiral,tangent,0,0,0\n";
        let r = parse(text).unwrap();
        assert_eq!(r.quantities.iter().filter(|&&q| q).count(), 1);
        assert!(r.has(Q::CH));
        let j = &r.joints[0];
        assert_eq!((j.index, j.s), (1, 30.48));
        assert_eq!(j.left_kind, SegmentKind::Tangent);
        assert_eq!(j.right_kind, SegmentKind::Spiral);
    }

    #[test]
    fn a_header_without_rows_is_a_report_without_joints() {
        let r = parse(&format!("{}\n", joint_header())).unwrap();
        assert!(r.joints.is_empty());
    }

    #[test]
    fn a_segment_table_is_built() {
        let r = parse_csv(
            Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/table1.csv")),
            "s,curvature,superelevation,theta\n",
        )
        .unwrap();
        assert_eq!(r.kind, SourceKind::TrackCsv);
        assert_eq!(r.joints.len(), 2);
        assert_eq!(r.joints[1].s, 45.72);
    }

    #[test]
    fn a_node_file_is_refused_with_the_joints_file_to_give_instead() {
        let e = parse_csv(
            Path::new("out/table1.nodes.csv"),
            &format!("{}\n0,0,0,0\n", crate::columns::node_header()),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("out/table1.nodes.csv:1:1: this is a node file"),
            "{e}"
        );
        assert!(e.contains("give out/table1.joints.csv"), "{e}");
    }

    #[test]
    fn an_empty_file_is_refused() {
        for text in ["", "\n\n", "# only a comment\n"] {
            let e = parse(text).unwrap_err();
            assert!(e.starts_with("r.csv:1:1: empty file"), "{e}");
        }
    }

    #[test]
    fn header_errors_name_the_column() {
        let e = parse("joint,s,left_kind,right_kind,c_h_left,c_h_right\n").unwrap_err();
        assert!(e.starts_with("r.csv:1:7: missing column `c_h_jump`"), "{e}");
        let e = parse("joint,s,left_kind,c_h_left,c_h_right,c_h_jump\n").unwrap_err();
        assert!(
            e.starts_with("r.csv:1:7: missing column `right_kind`"),
            "{e}"
        );
        let e = parse("joint,s,left_kind,right_kind,c_h_left,c_h_right,c_h_jump,x\n").unwrap_err();
        assert!(e.starts_with("r.csv:1:8: unknown column `x`"), "{e}");
        let e = parse("joint,s,s,left_kind,right_kind,c_h_left,c_h_right,c_h_jump\n").unwrap_err();
        assert!(
            e.starts_with("r.csv:1:3: column `s` repeats column 2"),
            "{e}"
        );
        let e = parse("joint,s,left_kind,right_kind\n").unwrap_err();
        assert!(e.contains("missing column `<q>_left`"), "{e}");
        let e = parse("a,b,c\n1,2,3\n").unwrap_err();
        assert!(
            e.starts_with("r.csv:1:1: neither a joints report (header `joint,s,left_kind,right_kind,…`) nor a segment table: unknown column `a`"),
            "{e}"
        );
    }

    #[test]
    fn row_errors_name_line_column_and_what_was_expected() {
        let h = "joint,s,left_kind,right_kind,c_h_left,c_h_right,c_h_jump";
        let e = parse(&format!("{h}\n1,30.48,tangent,spiral,0,abc,0\n")).unwrap_err();
        assert_eq!(
            e,
            "r.csv:2:6: c_h_right: `abc` is not a number: expected a number, or an empty field for undefined"
        );
        let e = parse(&format!("{h}\n1,30.48,tangent,spiral,0,inf,0\n")).unwrap_err();
        assert!(
            e.starts_with("r.csv:2:6: c_h_right: `inf` is not finite"),
            "{e}"
        );
        let e = parse(&format!("{h}\n1,30.48,tangent,bend,0,0,0\n")).unwrap_err();
        assert!(
            e.starts_with("r.csv:2:4: right_kind: `bend` is not a segment kind"),
            "{e}"
        );
        let e = parse(&format!("{h}\n0,30.48,tangent,spiral,0,0,0\n")).unwrap_err();
        assert!(
            e.starts_with("r.csv:2:1: joint: `0` is not a joint index"),
            "{e}"
        );
        let e = parse(&format!("{h}\n1,,tangent,spiral,0,0,0\n")).unwrap_err();
        assert!(e.starts_with("r.csv:2:2: s: empty field"), "{e}");
        let e = parse(&format!("{h}\n1,30.48,tangent,spiral,0,0\n")).unwrap_err();
        assert!(e.starts_with("r.csv:2:7: 6 fields, expected 7"), "{e}");
        let e = parse(&format!(
            "{h}\n1,30.48,tangent,spiral,0,0,0\n2,30.48,spiral,curve,0,0,0\n"
        ))
        .unwrap_err();
        assert!(
            e.starts_with("r.csv:3:2: s = 30.48 is not greater than s = 30.48 on line 2"),
            "{e}"
        );
    }
}
