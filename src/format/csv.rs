//! trackprep's own CSV files, written and read back in one place (SPEC
//! section 4): `<name>.nodes.csv` (the columns of [`crate::columns::nodes`])
//! and `<name>.joints.csv` (those of [`crate::columns::joints`]).
//!
//! The readers stream: a line at a time, each at most
//! [`crate::input::file::MAX_LINE_BYTES`], so memory does not grow with the file.

use crate::columns::{node_header, JointColumn, JointRow, NodeRow, RowCaches, Side, Q};
use crate::error::{excerpt, Error, InputError};
use crate::geometry::{Changed, SegmentKind};
use crate::input::csv::parse_number;
use crate::input::file::read_line_bounded;
use crate::mesh::Mesh;
use std::io::{self, BufRead, Write};
use std::path::{Path, PathBuf};

/// Header of `<name>.joints.csv`: [`JointColumn::all`]'s names joined by
/// commas (`joint,s,left_kind,right_kind`, per quantity its left, right and
/// jump, then `station,changed,closure_position,closure_direction`).
pub fn joint_header() -> String {
    JointColumn::all()
        .map(JointColumn::name)
        .collect::<Vec<_>>()
        .join(",")
}

/// What a writer wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WriteStats {
    /// Data rows.
    pub rows: usize,
    /// Bytes, header included.
    pub bytes: u64,
}

/// Writes the node file of `mesh`: chunks are computed and formatted in
/// parallel, a few at a time, and written in order, so memory stays bounded
/// whatever the node count and the bytes do not depend on the thread count.
pub fn write_nodes(mesh: &Mesh<'_>, out: &mut (dyn Write + Send)) -> io::Result<WriteStats> {
    write_nodes_with_progress(mesh, out, &|_| {})
}

/// Bytes reserved per node row: more than its longest form (27 fields of at
/// most 24 bytes and their separators), so a row is never reallocated.
const ROW_RESERVE: usize = 27 * 25 + 8;

/// [`write_nodes`], calling `progress` with the number of rows written so far after each chunk.
///
/// Chunks are formatted on every worker and written in order by whichever
/// worker finds the next one ready ([`crate::pipeline::ordered`]), so the
/// copy into the file costs no time of its own while a core is free.
pub fn write_nodes_with_progress(
    mesh: &Mesh<'_>,
    out: &mut (dyn Write + Send),
    progress: &(dyn Fn(u64) + Sync),
) -> io::Result<WriteStats> {
    let mut stats = WriteStats::default();
    let header = node_header();
    out.write_all(header.as_bytes())?;
    out.write_all(b"\n")?;
    stats.bytes += header.len() as u64 + 1;
    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    crate::pipeline::ordered(
        ranges.len(),
        crate::pipeline::default_window(),
        || (Vec::new(), RowCaches::default()),
        |i, (nodes, caches), text: &mut Vec<u8>| {
            nodes.clear();
            text.clear();
            mesh.nodes_into(ranges[i].clone(), nodes);
            for node in nodes.iter() {
                text.reserve(ROW_RESERVE);
                NodeRow::from(node).push_csv_repeating(text, caches);
            }
        },
        |i, text| {
            out.write_all(text)?;
            stats.bytes += text.len() as u64;
            stats.rows += ranges[i].len();
            progress(stats.rows as u64);
            Ok::<(), io::Error>(())
        },
    )?;
    Ok(stats)
}

/// Appends one joints-report row (with its newline).
pub fn push_joint_row(text: &mut Vec<u8>, j: &JointRow) {
    use crate::number::{push_f64, push_opt, push_usize};
    push_usize(text, j.index);
    text.push(b',');
    push_f64(text, j.s);
    text.push(b',');
    text.extend_from_slice(j.left_kind.name().as_bytes());
    text.push(b',');
    text.extend_from_slice(j.right_kind.name().as_bytes());
    for value in j.values.iter().flatten() {
        text.push(b',');
        push_opt(text, *value);
    }
    text.push(b',');
    push_opt(text, j.station);
    text.push(b',');
    if let Some(c) = j.changed {
        text.extend_from_slice(c.name().as_bytes());
    }
    for k in 0..2 {
        text.push(b',');
        push_opt(text, j.closure.map(|c| c[k]));
    }
    text.push(b'\n');
}

/// A column of the joints report, as in-process callers (the Python
/// package) take it: the values the CSV holds, undefined as NaN or `None`.
#[derive(Debug, Clone, PartialEq)]
pub enum JointValues {
    /// An integer column (`joint`).
    Index(Vec<usize>),
    /// A number column ([`crate::columns::as_written`]: NaN where the field is empty).
    Number(Vec<f64>),
    /// A text column (`left_kind`, `right_kind`, `changed`), `None` where empty.
    Text(Vec<Option<String>>),
}

/// The joints report column by column, in [`joint_header`] order.
pub fn joint_columns(joints: &[JointRow]) -> Vec<(String, JointValues)> {
    JointColumn::all()
        .map(|c| (c.name().into_owned(), joint_values(joints, c)))
        .collect()
}

/// The values of column `column` of the joints report.
pub fn joint_values(joints: &[JointRow], column: JointColumn) -> JointValues {
    use crate::columns::as_written;
    let number = |f: &dyn Fn(&JointRow) -> Option<f64>| {
        JointValues::Number(
            joints
                .iter()
                .map(|j| f(j).map_or(f64::NAN, as_written))
                .collect(),
        )
    };
    let text = |f: &dyn Fn(&JointRow) -> Option<String>| {
        JointValues::Text(
            joints
                .iter()
                .map(|j| f(j).filter(|t| !t.is_empty()))
                .collect(),
        )
    };
    match column {
        JointColumn::Joint => JointValues::Index(joints.iter().map(|j| j.index).collect()),
        JointColumn::S => number(&|j| Some(j.s)),
        JointColumn::LeftKind => text(&|j| Some(j.left_kind.name().to_string())),
        JointColumn::RightKind => text(&|j| Some(j.right_kind.name().to_string())),
        JointColumn::Value(q, side) => number(&|j| j.value(q, side)),
        JointColumn::Station => number(&|j| j.station),
        JointColumn::Changed => text(&|j| j.changed.map(|c| c.name())),
        JointColumn::ClosurePosition => number(&|j| j.closure.map(|c| c[0])),
        JointColumn::ClosureDirection => number(&|j| j.closure.map(|c| c[1])),
    }
}

/// Writes the discontinuity report.
pub fn write_joints(joints: &[JointRow], out: &mut dyn Write) -> io::Result<WriteStats> {
    write_joint_rows(joints.iter().copied(), out)
}

/// [`write_joints`] from the rows as they come (they need not all be held).
pub fn write_joint_rows(
    joints: impl Iterator<Item = JointRow>,
    out: &mut dyn Write,
) -> io::Result<WriteStats> {
    // Written in pieces of about 1 MB: a report of a million joints is 700 MB of text.
    const PIECE: usize = 1 << 20;
    let header = joint_header();
    let mut text = Vec::with_capacity(PIECE + 4096);
    text.extend_from_slice(header.as_bytes());
    text.push(b'\n');
    let mut bytes = 0u64;
    let mut rows = 0;
    for j in joints {
        push_joint_row(&mut text, &j);
        rows += 1;
        if text.len() >= PIECE {
            out.write_all(&text)?;
            bytes += text.len() as u64;
            text.clear();
        }
    }
    out.write_all(&text)?;
    bytes += text.len() as u64;
    Ok(WriteStats { rows, bytes })
}

/// What a CSV file written by trackprep is, by its header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CsvKind {
    /// A node file (nodes.csv).
    Nodes,
    /// A discontinuity report (joints.csv).
    Joints,
}

/// The kind of a trackprep CSV file from its header line, `None` if it is neither.
pub fn csv_kind(header: &str) -> Option<CsvKind> {
    let header = header
        .trim_start_matches('\u{feff}')
        .trim_end_matches(['\r', '\n']);
    if header == node_header() {
        Some(CsvKind::Nodes)
    } else if header == joint_header() {
        Some(CsvKind::Joints)
    } else {
        None
    }
}

/// A line of a trackprep CSV file split into trimmed fields.
fn fields(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// The rows of a node file, one at a time: the header checked against SPEC
/// section 4, every row's fields against their columns, s increasing.
pub struct NodeReader<R> {
    path: PathBuf,
    reader: R,
    buf: Vec<u8>,
    line: u64,
    previous_s: f64,
    done: bool,
}

impl NodeReader<io::BufReader<std::fs::File>> {
    /// Opens the node file `path` and checks its header.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let file = crate::input::file::open_input(path)?;
        NodeReader::new(path, io::BufReader::new(file))
    }
}

impl<R: BufRead> NodeReader<R> {
    /// Reads a node file from `reader`; `path` names it in messages.
    pub fn new(path: &Path, mut reader: R) -> Result<Self, Error> {
        let mut buf = Vec::new();
        read_line_bounded(&mut reader, &mut buf, path, 1)?;
        let header = String::from_utf8_lossy(&buf);
        if csv_kind(&header) != Some(CsvKind::Nodes) {
            return Err(InputError::new(
                path,
                1,
                1,
                format!("not a node file: expected the header `{}`", node_header()),
            )
            .into());
        }
        Ok(NodeReader {
            path: path.to_path_buf(),
            reader,
            buf,
            line: 1,
            previous_s: f64::NEG_INFINITY,
            done: false,
        })
    }

    fn read(&mut self) -> Result<Option<NodeRow>, Error> {
        let path = self.path.as_path();
        loop {
            self.line += 1;
            if !read_line_bounded(&mut self.reader, &mut self.buf, path, self.line)? {
                return Ok(None);
            }
            let text = std::str::from_utf8(&self.buf)
                .map_err(|_| InputError::new(path, self.line, 1, "not UTF-8 text"))?
                .trim_end_matches(['\n', '\r']);
            if text.trim().is_empty() {
                continue;
            }
            let row = NodeRow::from_fields(fields(text))
                .map_err(|(col, m)| InputError::new(path, self.line, col as u64 + 1, m))?;
            let s = row.values[0];
            if s <= self.previous_s {
                return Err(InputError::new(
                    path,
                    self.line,
                    1,
                    format!(
                        "s = {} does not follow s = {}: node files are ordered by s",
                        crate::number::format_f64(s),
                        crate::number::format_f64(self.previous_s)
                    ),
                )
                .into());
            }
            self.previous_s = s;
            return Ok(Some(row));
        }
    }
}

impl<R: BufRead> Iterator for NodeReader<R> {
    type Item = Result<NodeRow, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let result = self.read().transpose();
        // The first error, or the end, ends the file: nothing after it is read.
        self.done = !matches!(result, Some(Ok(_)));
        result
    }
}

/// What a joints report header must hold, for messages.
const EXPECTED_JOINT_COLUMNS: &str = "joint, s, left_kind, right_kind, then <q>_left, <q>_right \
and <q>_jump for each quantity q (c_h, c_v, kappa, phi_frenet, …), optionally station and changed";

/// Which column (0-based) of a joints report holds what.
#[derive(Debug, Clone)]
struct JointsLayout {
    keys: [usize; 4],
    values: [[Option<usize>; 3]; Q::COUNT],
    station: Option<usize>,
    changed: Option<usize>,
    closure: [Option<usize>; 2],
    width: usize,
}

impl JointsLayout {
    fn from_header(path: &Path, line: u64, names: &[&str]) -> Result<JointsLayout, InputError> {
        let mut keys: [Option<usize>; 4] = [None; 4];
        let mut values = [[None; 3]; Q::COUNT];
        let (mut station, mut changed) = (None, None);
        let mut closure = [None; 2];
        for (i, name) in names.iter().enumerate() {
            let slot = match JointColumn::from_name(name) {
                Some(JointColumn::Joint) => &mut keys[0],
                Some(JointColumn::S) => &mut keys[1],
                Some(JointColumn::LeftKind) => &mut keys[2],
                Some(JointColumn::RightKind) => &mut keys[3],
                Some(JointColumn::Station) => &mut station,
                Some(JointColumn::Changed) => &mut changed,
                Some(JointColumn::ClosurePosition) => &mut closure[0],
                Some(JointColumn::ClosureDirection) => &mut closure[1],
                Some(JointColumn::Value(q, side)) => &mut values[q.index()][side.index()],
                None => {
                    return Err(InputError::new(
                        path,
                        line,
                        i as u64 + 1,
                        format!(
                        "unknown column `{}` in a joints report: expected {EXPECTED_JOINT_COLUMNS}",
                        excerpt(name)
                    ),
                    ))
                }
            };
            if let Some(first) = *slot {
                return Err(InputError::new(
                    path,
                    line,
                    i as u64 + 1,
                    format!("column `{name}` repeats column {}: give it once", first + 1),
                ));
            }
            *slot = Some(i);
        }
        let missing = |what: String| {
            InputError::new(
                path,
                line,
                names.len() as u64 + 1,
                format!("missing column `{what}`: expected {EXPECTED_JOINT_COLUMNS}"),
            )
        };
        let mut found = [0usize; 4];
        for (k, key) in JointColumn::KEYS.iter().enumerate() {
            found[k] = keys[k].ok_or_else(|| missing(key.name().into_owned()))?;
        }
        let mut any = false;
        for (q, sides) in Q::ALL.into_iter().zip(&values) {
            let present = sides.iter().filter(|c| c.is_some()).count();
            if present > 0 && present < 3 {
                let side = Side::ALL
                    .into_iter()
                    .find(|s| sides[s.index()].is_none())
                    .expect("a side is missing");
                return Err(missing(crate::columns::joints::column_name(q, side)));
            }
            any |= present == 3;
        }
        if !any {
            return Err(missing("<q>_left".to_string()));
        }
        Ok(JointsLayout {
            keys: found,
            values,
            station,
            changed,
            closure,
            width: names.len(),
        })
    }
}

/// The rows of a joints report (SPEC section 4), one at a time. Columns are
/// found by name, in any order; a quantity without columns is absent (its
/// values `None`). Blank lines and `#` comments are skipped; joints must
/// come in increasing s.
pub struct JointsReader<R> {
    path: PathBuf,
    reader: R,
    buf: Vec<u8>,
    line: u64,
    layout: JointsLayout,
    header_line: u64,
    previous: Option<(f64, u64)>,
    /// Whether a joint may come before the previous one in s (not at it):
    /// `diff` sorts such a report itself.
    any_order: bool,
}

impl JointsReader<io::BufReader<std::fs::File>> {
    /// Opens the joints report `path` and reads its header.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let file = crate::input::file::open_input(path)?;
        JointsReader::new(path, io::BufReader::new(file))
    }
}

/// The next line of `reader` that is neither blank nor a `#` comment, BOM and line end removed.
fn data_line<'b>(
    reader: &mut impl BufRead,
    buf: &'b mut Vec<u8>,
    path: &Path,
    line: &mut u64,
) -> Result<Option<&'b str>, Error> {
    loop {
        *line += 1;
        if !read_line_bounded(reader, buf, path, *line)? {
            return Ok(None);
        }
        let ok = std::str::from_utf8(buf).is_ok();
        if !ok {
            return Err(InputError::new(
                path,
                *line,
                1,
                "not UTF-8 text: expected a joints report",
            )
            .into());
        }
        let text = std::str::from_utf8(buf).expect("checked");
        let t = text.trim_start_matches('\u{feff}').trim();
        if !t.is_empty() && !t.starts_with('#') {
            break;
        }
    }
    let text = std::str::from_utf8(buf).expect("checked");
    Ok(Some(
        text.trim_start_matches('\u{feff}')
            .trim_end_matches(['\n', '\r']),
    ))
}

impl<R: BufRead> JointsReader<R> {
    /// Reads a joints report from `reader`; `path` names it in messages.
    pub fn new(path: &Path, mut reader: R) -> Result<Self, Error> {
        let mut buf = Vec::new();
        let mut line = 0;
        let header = data_line(&mut reader, &mut buf, path, &mut line)?.ok_or_else(|| {
            InputError::new(path, 1, 1, "empty file: expected a joints report header")
        })?;
        let layout = JointsLayout::from_header(path, line, &fields(header))?;
        Ok(JointsReader {
            path: path.to_path_buf(),
            reader,
            buf: Vec::new(),
            line,
            layout,
            header_line: line,
            previous: None,
            any_order: false,
        })
    }

    /// The reader, taking joints in any order of s (each s once only next
    /// to its neighbours: a repeated s is still an error).
    pub fn in_any_order(mut self) -> Self {
        self.any_order = true;
        self
    }

    /// The 1-based line of the last row read.
    pub fn line(&self) -> u64 {
        self.line
    }

    /// The 1-based line of the header.
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    /// Which quantities the report has columns for.
    pub fn quantities(&self) -> [bool; Q::COUNT] {
        let mut has = [false; Q::COUNT];
        for (h, sides) in has.iter_mut().zip(&self.layout.values) {
            *h = sides[0].is_some();
        }
        has
    }

    /// The next row, checked: numbers finite, kinds known, s increasing.
    pub fn next_row(&mut self) -> Result<Option<JointRow>, Error> {
        let path = self.path.clone();
        let path = path.as_path();
        let Some(text) = data_line(&mut self.reader, &mut self.buf, path, &mut self.line)? else {
            return Ok(None);
        };
        let line = self.line;
        let layout = &self.layout;
        let row = fields(text);
        let at = |col: usize, message: String| -> Error {
            InputError::new(path, line, col as u64 + 1, message).into()
        };
        if row.len() != layout.width {
            return Err(at(
                row.len().min(layout.width),
                format!(
                    "{} fields, expected {} as in the header",
                    row.len(),
                    layout.width
                ),
            ));
        }
        let [c_joint, c_s, c_left, c_right] = layout.keys;
        let index = row[c_joint]
            .parse::<usize>()
            .ok()
            .filter(|&i| i >= 1)
            .ok_or_else(|| {
                at(
                    c_joint,
                    format!(
                        "joint: `{}` is not a joint index: expected a whole number ≥ 1",
                        excerpt(row[c_joint])
                    ),
                )
            })?;
        let s = parse_number(row[c_s]).map_err(|m| at(c_s, format!("s: {m}")))?;
        let kind = |col: usize, name: &str| -> Result<SegmentKind, Error> {
            SegmentKind::from_name(row[col]).ok_or_else(|| {
                at(
                    col,
                    format!(
                        "{name}: `{}` is not a segment kind: expected {}",
                        excerpt(row[col]),
                        SegmentKind::listed()
                    ),
                )
            })
        };
        let (left_kind, right_kind) = (kind(c_left, "left_kind")?, kind(c_right, "right_kind")?);
        let mut values = [[None; 3]; Q::COUNT];
        for (q, sides) in Q::ALL.into_iter().zip(&layout.values) {
            for (side, col) in Side::ALL.into_iter().zip(sides) {
                let Some(col) = *col else { continue };
                let field = row[col];
                if field.is_empty() {
                    continue; // an empty field is an undefined value (SPEC section 4)
                }
                let v = parse_number(field).map_err(|m| {
                    at(
                        col,
                        format!(
                            "{}: {m}: expected a number, or an empty field for undefined",
                            crate::columns::joints::column_name(q, side)
                        ),
                    )
                })?;
                values[q.index()][side.index()] = Some(v);
            }
        }
        let station = match layout.station.map(|c| (c, row[c])) {
            Some((c, f)) if !f.is_empty() => {
                Some(parse_number(f).map_err(|m| at(c, format!("station: {m}")))?)
            }
            _ => None,
        };
        let changed = match layout.changed.map(|c| (c, row[c])) {
            Some((c, f)) => Some(Changed::from_name(f).ok_or_else(|| {
                at(
                    c,
                    format!(
                        "changed: `{}` is not horizontal, vertical and/or cant joined by +",
                        excerpt(f)
                    ),
                )
            })?),
            None => None,
        };
        if let Some((prev, prev_line)) = self.previous {
            if s == prev || (s < prev && !self.any_order) {
                return Err(at(
                    c_s,
                    format!(
                        "s = {} is not greater than s = {} on line {prev_line}: joints must be in increasing s",
                        row[c_s],
                        crate::number::format_f64(prev),
                    ),
                ));
            }
        }
        let mut closure = [None; 2];
        for (k, name) in ["closure_position", "closure_direction"].iter().enumerate() {
            if let Some((c, f)) = layout.closure[k].map(|c| (c, row[c])) {
                if !f.is_empty() {
                    closure[k] = Some(parse_number(f).map_err(|m| at(c, format!("{name}: {m}")))?);
                }
            }
        }
        let closure = match closure {
            [Some(p), Some(d)] => Some([p, d]),
            [None, None] => None,
            _ => {
                return Err(at(
                    layout.closure[0].or(layout.closure[1]).unwrap_or(0),
                    "closure_position and closure_direction: expected both or neither".into(),
                ))
            }
        };
        self.previous = Some((s, line));
        Ok(Some(JointRow {
            index,
            s,
            left_kind,
            right_kind,
            values,
            station,
            changed,
            closure,
        }))
    }
}

/// Every row of the joints report `path`.
pub fn read_joints(path: &Path) -> Result<Vec<JointRow>, Error> {
    let mut reader = JointsReader::open(path)?;
    let mut joints = Vec::new();
    while let Some(j) = reader.next_row()? {
        joints.push(j);
    }
    Ok(joints)
}

/// Writes `<name>.rails.csv` of `mesh`: both rails at every node (SPEC
/// section 7). Chunks are computed and formatted in parallel and written in
/// order, as the node file is; each rail's arc length, a running sum, is
/// added in order as the chunks are written.
pub fn write_rails(
    mesh: &Mesh<'_>,
    canting: &crate::rails::Canting,
    out: &mut (dyn Write + Send),
) -> io::Result<WriteStats> {
    use crate::columns::rails::{rail_header, RailRow, RAIL_COLUMNS};
    use crate::number::push_f64;
    use crate::rails::{rail_arc_step, rails_at_node};
    /// A formatted chunk: each row's text up to its arc-length fields, with
    /// the arc-length steps from the node before and the rails' distance.
    #[derive(Default)]
    struct Chunk {
        text: Vec<u8>,
        rows: Vec<(usize, [f64; 2], f64)>,
    }
    let track = mesh.track();
    let mut stats = WriteStats::default();
    let header = rail_header();
    out.write_all(header.as_bytes())?;
    out.write_all(b"\n")?;
    stats.bytes += header.len() as u64 + 1;
    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    // The columns before the arc lengths (`left_s`, `right_s`, `distance` close the row).
    let leading = RAIL_COLUMNS.len() - 3;
    let mut arc = [0.0f64; 2];
    let mut line = Vec::new();
    crate::pipeline::ordered(
        ranges.len(),
        crate::pipeline::default_window(),
        Vec::new,
        |i, nodes, chunk: &mut Chunk| {
            nodes.clear();
            chunk.text.clear();
            chunk.rows.clear();
            let range = ranges[i].clone();
            // The node before the chunk, for the first arc-length step, on
            // its own: a chunk's nodes are those of the node file's chunk.
            if range.start > 0 {
                mesh.nodes_into(range.start - 1..range.start, nodes);
            }
            let skip = nodes.len();
            mesh.nodes_into(range, nodes);
            for (k, node) in nodes.iter().enumerate().skip(skip) {
                let step = match k {
                    0 => [0.0, 0.0],
                    _ => rail_arc_step(track, &nodes[k - 1], node, canting),
                };
                let row = RailRow {
                    s: node.state.s,
                    station: node.state.station,
                    rails: rails_at_node(track, node, canting),
                    arc: [0.0, 0.0],
                };
                for c in &RAIL_COLUMNS[..leading] {
                    push_f64(&mut chunk.text, (c.value)(&row));
                    chunk.text.push(b',');
                }
                chunk.rows.push((chunk.text.len(), step, row.distance()));
            }
        },
        |i, chunk| {
            line.clear();
            let mut start = 0;
            for &(end, step, distance) in &chunk.rows {
                line.extend_from_slice(&chunk.text[start..end]);
                start = end;
                arc[0] += step[0];
                arc[1] += step[1];
                push_f64(&mut line, arc[0]);
                line.push(b',');
                push_f64(&mut line, arc[1]);
                line.push(b',');
                push_f64(&mut line, distance);
                line.push(b'\n');
            }
            out.write_all(&line)?;
            stats.bytes += line.len() as u64;
            stats.rows += ranges[i].len();
            Ok::<(), io::Error>(())
        },
    )?;
    Ok(stats)
}

/// Writes `<name>.rail_joints.csv`: the rails' discontinuities at every
/// joint, one joint at a time.
pub fn write_rail_joints(
    track: &crate::geometry::Track,
    canting: &crate::rails::Canting,
    out: &mut dyn Write,
) -> io::Result<WriteStats> {
    use crate::columns::rails::{rail_joint_header, RAIL_JOINT_COLUMNS};
    use crate::number::{push_f64, push_usize};
    const PIECE: usize = 1 << 20;
    let mut text = Vec::with_capacity(PIECE + 4096);
    text.extend_from_slice(rail_joint_header().as_bytes());
    text.push(b'\n');
    let (mut bytes, mut rows) = (0u64, 0usize);
    for j in crate::rails::rail_joints(track, canting) {
        push_usize(&mut text, j.index);
        for c in &RAIL_JOINT_COLUMNS {
            text.push(b',');
            push_f64(&mut text, (c.value)(&j));
        }
        text.push(b'\n');
        rows += 1;
        if text.len() >= PIECE {
            out.write_all(&text)?;
            bytes += text.len() as u64;
            text.clear();
        }
    }
    out.write_all(&text)?;
    bytes += text.len() as u64;
    Ok(WriteStats { rows, bytes })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_columns_follow_the_header() {
        let names: Vec<String> = joint_columns(&[]).into_iter().map(|(n, _)| n).collect();
        assert_eq!(names.join(","), joint_header());
    }

    #[test]
    fn headers_are_told_apart() {
        assert_eq!(csv_kind(&node_header()), Some(CsvKind::Nodes));
        assert_eq!(
            csv_kind(&format!("\u{feff}{}\r\n", joint_header())),
            Some(CsvKind::Joints)
        );
        assert_eq!(csv_kind("s,curvature,superelevation"), None);
        assert!(joint_header()
            .ends_with(",phi_linear_rate_jump,station,changed,closure_position,closure_direction"));
    }

    #[test]
    fn joints_read_back_with_their_errors_located() {
        let text = format!(
            "{}\n1,30.48,tangent,spiral{}\n",
            joint_header(),
            ",1".repeat(Q::COUNT * 3) + ",30.48,horizontal+cant,0.002,-1e-5"
        );
        let mut r = JointsReader::new(Path::new("j.csv"), text.as_bytes()).unwrap();
        let row = r.next_row().unwrap().unwrap();
        assert_eq!((row.index, row.s, row.station), (1, 30.48, Some(30.48)));
        assert_eq!(
            row.changed,
            Some(Changed {
                horizontal: true,
                vertical: false,
                cant: true
            })
        );
        assert_eq!(row.closure, Some([0.002, -1e-5]));
        assert!(r.next_row().unwrap().is_none());
        let half = text.replace(",0.002,-1e-5", ",0.002,");
        let e = JointsReader::new(Path::new("j.csv"), half.as_bytes())
            .unwrap()
            .next_row()
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected both or neither"), "{e}");
        let bad = text.replace("horizontal+cant", "sideways");
        let mut r = JointsReader::new(Path::new("j.csv"), bad.as_bytes()).unwrap();
        let e = r.next_row().unwrap_err().to_string();
        assert!(
            e.starts_with("j.csv:2:") && e.contains("changed: `sideways`"),
            "{e}"
        );
    }
}
