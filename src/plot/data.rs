//! What the plots draw: the nodes of a track split into one run per segment,
//! with the left-hand limit at each joint appended to the run that ends there.
//!
//! A node file carries the right-hand limits at a joint (SPEC section 3), so a
//! line drawn node to node would ramp steeply across every discontinuity.
//! Keeping each segment's nodes apart, closed by the segment's own left-hand
//! limit, lets every figure draw a jump as a break between two runs.
//!
//! Nodes are streamed — from the mesh, or from a node file and its joints
//! report read row by row — and reduced as they come to what a figure can
//! show ([`super::thin`]), so memory does not grow with the track.

use super::series::{JointMark, Run};
use super::thin::Thinner;
use crate::columns::{Col, JointRow, NodeRow, Side, Q};
use crate::error::{Error, InputError};
use crate::format::csv::{csv_kind, CsvKind, JointsReader, NodeReader};
use crate::geometry::Track;
use crate::irregularities::Series;
use crate::mesh::{Mesh, Node};
use std::convert::Infallible;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

/// |Δφ_frenet| between the left- and right-hand limits of a joint, where both are defined.
fn phi_jump(left: &NodeRow, right: &NodeRow) -> Option<f64> {
    let jump = (right.opt(Col::PhiFrenet)? - left.opt(Col::PhiFrenet)?).abs();
    jump.is_finite().then_some(jump)
}

/// Everything a figure needs from a track.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotData {
    /// Name used in titles and file names (the input's stem).
    pub name: String,
    /// One run per segment, in order.
    pub runs: Vec<Run>,
    /// The joints, in order (on a track with very many, one per stretch a figure can show).
    pub joints: Vec<JointMark>,
    /// g [m/s²] when known (a track input's settings, or recovered from a node
    /// file's track balance speed); it scales the balance speed to the paper's β = v/√g.
    pub gravity: Option<f64>,
    /// Whether every run ends with its segment's left-hand limits. A node file
    /// without its joints report lacks them: each run then stops at its last
    /// node before the joint, leaving a gap of one node interval.
    pub left_limits: bool,
    /// Nodes of the track (or the node file), left-hand limits not counted.
    pub node_count: usize,
    /// Segments of the track.
    pub segment_count: usize,
    /// Joints of the track.
    pub joint_count: usize,
    /// Of a track input: both rails, for the rails figure.
    pub rails: Option<RailRuns>,
}

/// Both rails sampled segment by segment, each segment's own limits at its
/// ends: per sample the station and, per rail (left, right), its level
/// above the centreline's [m] and its grade minus the centreline's [rad].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RailRuns {
    /// One run per segment.
    pub runs: Vec<Vec<RailSample>>,
}

/// A sample of the rails figure: station [m], then per rail (left, right)
/// its level above the centreline [m] and its grade minus the centreline's [rad].
pub type RailSample = (f64, [f64; 2], [f64; 2]);

/// Samples of the rails figure per segment; fewer on a track of many
/// segments, so that it holds at most about [`RAIL_SAMPLES`].
const RAIL_SAMPLES_PER_SEGMENT: usize = 200;
const RAIL_SAMPLES: usize = 40_000;
/// With irregularities: the largest sample step [m] of the rails figure…
const IRREGULAR_STEP: f64 = 0.25;
/// …as long as the figure holds at most about this many samples.
const IRREGULAR_SAMPLES: usize = 400_000;

impl PlotData {
    /// The data with the rails of `track` for the rails figure; none on a
    /// track of more segments than the figure has samples (it would show no ramp).
    pub fn with_rails(mut self, track: &Track, irregularities: Option<&Series>) -> PlotData {
        self.rails = (track.segments().len() <= RAIL_SAMPLES / 2)
            .then(|| RailRuns::of(track, irregularities));
        self
    }
}

impl RailRuns {
    /// The rails of `track`, carrying `irregularities` where given.
    pub fn of(track: &Track, irregularities: Option<&Series>) -> RailRuns {
        use crate::geometry::Limit;
        let canting = match irregularities {
            Some(series) => crate::rails::Canting::with_irregularities(track, series),
            None => crate::rails::Canting::of(track),
        };
        let segments = track.segments();
        let even = (RAIL_SAMPLES / segments.len().max(1)).clamp(1, RAIL_SAMPLES_PER_SEGMENT);
        let g = track.settings().gravity;
        // Irregularities need the series' detail: a sample every
        // IRREGULAR_STEP, as far as the total allows.
        let total: f64 = segments.iter().map(|s| s.length()).sum();
        let fine = irregularities.is_some();
        let step = IRREGULAR_STEP.max(total / IRREGULAR_SAMPLES as f64);
        let runs = segments
            .iter()
            .map(|seg| {
                let n = match fine {
                    true => even.max((seg.length() / step).ceil() as usize),
                    false => even,
                };
                (0..=n)
                    .map(|k| {
                        let t = seg.length() * k as f64 / n as f64;
                        let side = if k == n { Limit::Left } else { Limit::Right };
                        let psi = seg.psi_at(t);
                        let r = seg.position_at(t);
                        let rails = crate::rails::rails_at(seg, t, psi, r, &canting, side);
                        let theta = seg.state_with_heading(t, psi, side, g).theta;
                        (
                            seg.station_at(t),
                            rails.map(|p| p.position.z - r.z),
                            rails.map(|p| p.theta - theta),
                        )
                    })
                    .collect()
            })
            .collect();
        RailRuns { runs }
    }
}

impl PlotData {
    /// The data of a track meshed at `spacing`, left-hand limits from the joint report.
    pub fn from_track(name: &str, track: &Track, spacing: f64) -> PlotData {
        let mesh = Mesh::new(track, spacing);
        let mut thin = Thinner::new();
        let mut node_count = 0;
        for node in mesh.iter() {
            let k = node.segment;
            if thin.current().is_some_and(|(segment, _)| segment != k) {
                // Segment k starts at point k: joint k closes segment k − 1 with its left-hand limits.
                let Some((left, _)) = track.joint_limits(k) else {
                    continue;
                };
                let left = Node {
                    position: node.position,
                    state: left,
                    segment: k - 1,
                    kind: track.segments()[k - 1].kind,
                };
                let left = NodeRow::from(&left);
                thin.push(left);
                thin.push_mark(JointMark {
                    index: k,
                    s: track.segments()[k].s_start,
                    left_kind: track.segments()[k - 1].kind,
                    right_kind: track.segments()[k].kind,
                    position: node.position,
                    phi_jump: phi_jump(&left, &NodeRow::from(&node)),
                });
            }
            thin.push(NodeRow::from(&node));
            node_count += 1;
        }
        let (runs, joints) = thin.finish();
        PlotData {
            name: name.to_string(),
            runs,
            joints,
            gravity: Some(track.settings().gravity),
            left_limits: true,
            node_count,
            segment_count: track.segments().len(),
            joint_count: track.segments().len().saturating_sub(1),
            // Sampled only for the rails figure: see `with_rails`.
            rails: None,
        }
    }

    /// The data of node records as written to nodes.csv, with the left-hand
    /// limits taken from `report` (the track's joints report) when given.
    ///
    /// Runs are split where the `segment` column changes. A report row is used
    /// for the joint at the same s (to 1e-9 relative); quantities the report
    /// does not carry (ψ, θ, position) are continuous at joints and are taken
    /// from the joint's node.
    pub fn from_records(
        name: &str,
        records: impl IntoIterator<Item = NodeRow>,
        report: Option<&[JointRow]>,
    ) -> PlotData {
        // Reports are written in increasing s: look rows up by bisection, unless given out of order.
        let sorted = report.is_some_and(|rows| rows.windows(2).all(|w| w[0].s <= w[1].s));
        let lookup = |s: f64| -> Result<Option<JointRow>, Infallible> {
            let Some(rows) = report else {
                return Ok(None);
            };
            let tol = 1e-9 * s.abs().max(1.0);
            let row = if sorted {
                let i = rows.partition_point(|r| r.s < s - tol);
                rows.get(i).filter(|r| (r.s - s).abs() <= tol)
            } else {
                rows.iter().find(|r| (r.s - s).abs() <= tol)
            };
            Ok(row.copied())
        };
        match from_stream(name, records.into_iter().map(Ok), report.is_some(), lookup) {
            Ok(data) => data,
            Err(never) => match never {},
        }
    }

    /// The data of a node file, read row by row, with the left-hand limits from
    /// `report` (a joints report, `<name>.joints.csv`), also read row by row.
    ///
    /// Errors name the file, the line and the column (field number).
    pub fn from_node_file(path: &Path, report: Option<&Path>) -> Result<PlotData, Error> {
        let name = nodes_name(path);
        let nodes = NodeReader::open(path)?;
        let data = match report {
            Some(report) => {
                let mut rows = ReportRows::open(report)?;
                let data = from_stream(&name, nodes, true, |s| rows.at(s))?;
                // A damaged report is refused, as when it was read whole, even past the last joint.
                while rows.reader.next_row()?.is_some() {}
                data
            }
            None => from_stream(&name, nodes, false, |_| Ok(None))?,
        };
        if data.node_count == 0 {
            return Err(
                InputError::new(path, 0, 0, "a node file with no nodes: nothing to plot").into(),
            );
        }
        Ok(data)
    }

    /// Smallest and largest s.
    pub fn s_range(&self) -> (f64, f64) {
        let first = self
            .runs
            .first()
            .and_then(|r| r.samples.first())
            .map_or(0.0, |n| n.s());
        let last = self
            .runs
            .last()
            .and_then(|r| r.samples.last())
            .map_or(0.0, |n| n.s());
        (first, last)
    }

    /// Number of node records kept (left-hand limits included): every one on
    /// a track below the bounds of [`super::thin`], fewer beyond.
    pub fn sample_count(&self) -> usize {
        self.runs.iter().map(|r| r.samples.len()).sum()
    }
}

/// Plot data from node records in order, with `joint_at(s)` the report row of the joint at s.
fn from_stream<E>(
    name: &str,
    records: impl IntoIterator<Item = Result<NodeRow, E>>,
    report: bool,
    mut joint_at: impl FnMut(f64) -> Result<Option<JointRow>, E>,
) -> Result<PlotData, E> {
    let mut thin = Thinner::new();
    let mut all_left = report;
    let mut gravity = None;
    let (mut node_count, mut joint_count) = (0, 0);
    for record in records {
        let r = record?;
        if let Some((segment, kind)) = thin.current().filter(|&(seg, _)| seg != r.segment) {
            let row = joint_at(r.s())?;
            let mut jump = None;
            match &row {
                Some(row) => {
                    let left = left_record(&r, row, segment);
                    gravity = gravity.or_else(|| gravity_from_track_speed(&left));
                    jump = phi_jump(&left, &r);
                    thin.push(left);
                }
                None => all_left = false,
            }
            thin.push_mark(JointMark {
                index: row.map_or(r.segment, |row| row.index),
                s: r.s(),
                left_kind: kind,
                right_kind: r.kind,
                position: [r.at(Col::X), r.at(Col::Y), r.at(Col::Z)],
                phi_jump: jump,
            });
            joint_count += 1;
        }
        gravity = gravity.or_else(|| gravity_from_track_speed(&r));
        thin.push(r);
        node_count += 1;
    }
    let (runs, joints) = thin.finish();
    Ok(PlotData {
        name: name.to_string(),
        runs,
        joints,
        gravity,
        left_limits: all_left || joint_count == 0,
        node_count,
        segment_count: if node_count == 0 { 0 } else { joint_count + 1 },
        joint_count,
        rails: None,
    })
}

/// The left-hand limits at a joint: the joint node with the report's left
/// values of every quantity that is also a node column.
fn left_record(joint_node: &NodeRow, row: &JointRow, segment: usize) -> NodeRow {
    let mut r = *joint_node;
    for q in Q::ALL {
        if let Some(col) = q.node_column() {
            // The report leaves a value empty only where it is undefined.
            r.set(col, row.value(q, Side::Left).unwrap_or(f64::NAN));
        }
    }
    r.segment = segment;
    r.kind = row.left_kind;
    r
}

/// g from a node's track balance speed, v² = g tan φ_t / C_H, where it is defined and well conditioned.
fn gravity_from_track_speed(r: &NodeRow) -> Option<f64> {
    let v = r.opt(Col::BalanceSpeedTrack)?;
    let t = r.at(Col::PhiLinear).tan();
    let c_h = r.at(Col::CH);
    if v == 0.0 || t.abs() < 1e-6 || c_h == 0.0 {
        return None;
    }
    let g = v * v.abs() * c_h / t;
    (g.is_finite() && g > 0.0).then_some(g)
}

/// What a plot input file is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InputKind {
    /// A track input (TOML track file or CSV segment table), to be built in memory.
    Track,
    /// A node file written by `trackprep build`.
    Nodes,
}

/// Tells a node file from a track input by its first line (a `.toml` file is always a track).
///
/// A joints report is refused: it holds only the joints, not the curves between them.
pub fn input_kind(path: &Path) -> Result<InputKind, Error> {
    // Standard input can be read only once: it is a track input, as for `build -`.
    if crate::input::file::is_stdin(path)
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        return Ok(InputKind::Track);
    }
    // The first line only: a node file can be gigabytes.
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut first = Vec::new();
    std::io::BufReader::new(file)
        .take(FIRST_LINE_LIMIT)
        .read_until(b'\n', &mut first)
        .map_err(|e| Error::io(path, e))?;
    let first = String::from_utf8_lossy(&first);
    match csv_kind(first.trim_start_matches('\u{feff}')) {
        Some(CsvKind::Nodes) => Ok(InputKind::Nodes),
        Some(CsvKind::Joints) => Err(InputError::new(
            path,
            1,
            0,
            "this is a joints report; plot needs a track input (.toml or a CSV segment table) \
             or a node file (<name>.nodes.csv)",
        )
        .into()),
        None => Ok(InputKind::Track),
    }
}

/// The name of a node file's track: `table1.nodes.csv` → `table1`.
pub fn nodes_name(path: &Path) -> String {
    let file = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".into());
    for suffix in [".nodes.csv", ".csv"] {
        if let Some(stem) = file.strip_suffix(suffix) {
            if !stem.is_empty() {
                return stem.to_string();
            }
        }
    }
    file
}

/// The joints report written beside a node file by the same build, if there is one.
pub fn sibling_report(path: &Path) -> Option<PathBuf> {
    let name = path.file_name()?.to_string_lossy().into_owned();
    let stem = name.strip_suffix(".nodes.csv")?;
    let candidate = path.with_file_name(format!("{stem}.joints.csv"));
    candidate.is_file().then_some(candidate)
}

/// Longest first line read to tell a node file from a track input (a node
/// file's header is a few hundred bytes).
const FIRST_LINE_LIMIT: u64 = 64 * 1024;

/// Reads a node file: every row, checked against the header of SPEC section 4.
///
/// Errors name the file, the line and the column (field number). Plotting
/// reads the rows one at a time instead ([`PlotData::from_node_file`]).
pub fn read_nodes(path: &Path) -> Result<Vec<NodeRow>, Error> {
    NodeReader::open(path)?.collect()
}

/// The rows of a joints report matched to joints in increasing s.
struct ReportRows {
    reader: JointsReader<std::io::BufReader<std::fs::File>>,
    /// The next row, read but not yet matched to a joint.
    pending: Option<JointRow>,
}

impl ReportRows {
    fn open(path: &Path) -> Result<ReportRows, Error> {
        Ok(ReportRows {
            reader: JointsReader::open(path)?,
            pending: None,
        })
    }

    /// The row of the joint at `s` (to 1e-9 relative), skipping rows before it.
    fn at(&mut self, s: f64) -> Result<Option<JointRow>, Error> {
        let tol = 1e-9 * s.abs().max(1.0);
        loop {
            let row = match self.pending.take() {
                Some(row) => row,
                None => match self.reader.next_row()? {
                    Some(row) => row,
                    None => return Ok(None),
                },
            };
            if (row.s - s).abs() <= tol {
                return Ok(Some(row));
            }
            if row.s > s {
                // A joint of the node file the report does not have: keep the row for later joints.
                self.pending = Some(row);
                return Ok(None);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_file_names() {
        assert_eq!(nodes_name(Path::new("out/table1.nodes.csv")), "table1");
        assert_eq!(nodes_name(Path::new("survey.csv")), "survey");
        assert_eq!(nodes_name(Path::new("plain")), "plain");
    }
}
