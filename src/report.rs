//! The discontinuity report: left- and right-hand limits at every joint and their jumps (SPEC section 4).

use crate::columns::{Side, Q};
use crate::geometry::{Changed, SegmentKind, State, Track};
use crate::number::{aligned_columns, millimetres, signed_four_digits};

pub use crate::columns::JointRow;

/// One joint: an interior breakpoint, where one segment ends and the next begins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Index of the joint's point in the merged list of breakpoints (the first joint is 1).
    pub index: usize,
    /// Arc length [m].
    pub s: f64,
    /// Station [m].
    pub station: f64,
    /// Which layouts change here.
    pub changed: Changed,
    /// Kind of the segment ending here.
    pub left_kind: SegmentKind,
    /// Kind of the segment starting here.
    pub right_kind: SegmentKind,
    /// Left-hand limits (end of the left segment).
    pub left: State,
    /// Right-hand limits (start of the right segment).
    pub right: State,
}

impl Joint {
    /// right − left of a quantity, `None` if either side is undefined.
    pub fn jump(&self, q: Q) -> Option<f64> {
        Some(q.value(&self.right)? - q.value(&self.left)?)
    }

    /// The joint as a row of the report.
    pub fn row(&self) -> JointRow {
        let mut values = [[None; 3]; Q::COUNT];
        for (v, q) in values.iter_mut().zip(Q::ALL) {
            *v = [q.value(&self.left), q.value(&self.right), self.jump(q)];
        }
        JointRow {
            index: self.index,
            s: self.s,
            left_kind: self.left_kind,
            right_kind: self.right_kind,
            values,
            station: Some(self.station),
            changed: Some(self.changed),
            closure: None,
        }
    }
}

/// Every joint of the track, in order.
///
/// ```
/// # fn main() -> Result<(), trackprep::Error> {
/// let input = trackprep::input::read_track("data/table1.toml".as_ref(), &Default::default())?;
/// let joints = trackprep::report::joints(&input.track());
/// // Table 1: tangent → spiral at 30.48 m, spiral → curve at 45.72 m.
/// assert_eq!(joints.len(), 2);
/// let row = joints[0].row();
/// assert_eq!(row.s, 30.48);
/// assert_eq!((row.left_kind.name(), row.right_kind.name()), ("tangent", "spiral"));
/// # Ok(()) }
/// ```
pub fn joints(track: &Track) -> Vec<Joint> {
    joints_of(track).collect()
}

/// The joints of [`joints`], one at a time.
pub fn joints_of(track: &Track) -> impl Iterator<Item = Joint> + '_ {
    (1..track.segments().len()).filter_map(move |k| joint(track, k))
}

/// The rows of the joints report of `track`, made joint by joint (the
/// joints with both their states are never all held at once).
pub fn joint_rows(track: &Track) -> Vec<JointRow> {
    joints_of(track).map(|j| j.row()).collect()
}

/// Joint `k` of the track, the start of segment k (1 ≤ k < number of
/// segments); `None` for any other k.
pub fn joint(track: &Track, k: usize) -> Option<Joint> {
    let segments = track.segments();
    let (left, right) = track.joint_limits(k)?;
    Some(Joint {
        index: k,
        s: segments[k].s_start,
        station: segments[k].station_start,
        changed: segments[k].changed,
        left_kind: segments[k - 1].kind,
        right_kind: segments[k].kind,
        left,
        right,
    })
}

/// The joints whose stations lie in [a, b], in order, found by bisection
/// (the cost does not grow with the rest of the track).
pub fn joints_between(track: &Track, a: f64, b: f64) -> impl Iterator<Item = Joint> + '_ {
    let segments = track.segments();
    let first = segments.partition_point(|seg| seg.station_start < a).max(1);
    let end = segments.partition_point(|seg| seg.station_start <= b);
    (first..end).filter_map(move |k| joint(track, k))
}

/// How many joints a terminal summary shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointLimit {
    /// Every joint, in order.
    All,
    /// At most this many per cause (see [`cause`]), the worst of each.
    Worst(usize),
}

impl std::str::FromStr for JointLimit {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "all" => Ok(JointLimit::All),
            t => t
                .parse::<usize>()
                .map(JointLimit::Worst)
                .map_err(|_| format!("`{text}`: expected a count of joints or `all`")),
        }
    }
}

/// What changes at a joint: `horizontal` (the kind, C_H or its slope),
/// `vertical` (C_V), `cant` (φ_t or its slope), joined by `+`; `none` where
/// a breakpoint changes nothing. From the values, not from which columns a
/// table row gives: a row of a plain table is a breakpoint of all three.
pub fn cause(j: &JointRow) -> String {
    let jumps = |q: Q| {
        let (l, r) = (j.value(q, Side::Left), j.value(q, Side::Right));
        match (l, r) {
            (Some(l), Some(r)) => (r - l).abs() > 1e-12 * l.abs().max(r.abs()),
            _ => false,
        }
    };
    let changed = Changed {
        horizontal: j.left_kind != j.right_kind || jumps(Q::CH) || jumps(Q::CHRate),
        vertical: jumps(Q::CV),
        cant: jumps(Q::PhiLinear) || jumps(Q::PhiLinearRate),
    };
    match changed.name() {
        name if name.is_empty() => "none".to_string(),
        name => name,
    }
}

/// Whether φ_frenet jumps at `j` only because the Frenet frame turns
/// vertical: a tangent on both sides (C_H = 0 throughout), so φ_frenet =
/// atan(−C_V / 0) is ±π/2 or 0 by the sign of C_V alone (SPEC section 2), and
/// no horizontal transition shape can change it.
pub fn frenet_turns_vertical(j: &JointRow) -> bool {
    j.left_kind == SegmentKind::Tangent
        && j.right_kind == SegmentKind::Tangent
        && j.jump(Q::PhiFrenet)
            .is_some_and(|d| (d.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-9)
}

/// How bad a joint is, for picking the worst: |Δφ_frenet|, then |Δτ_frenet|,
/// then |Δv_track| (larger is worse; undefined counts as 0).
fn severity(j: &JointRow) -> [f64; 3] {
    [Q::PhiFrenet, Q::TauFrenet, Q::BalanceSpeedTrack].map(|q| j.jump(q).map_or(0.0, f64::abs))
}

/// A short table of the joints for the terminal: kinds on each side, what
/// changes there, and the jumps of φ_frenet, C_V, τ_frenet and the balance
/// speeds, at four significant digits. With [`JointLimit::Worst`] and more
/// joints than that, each cause gets its own table of its worst joints (in
/// order of s), so that joints where only the profile changes — where the
/// Frenet bank angle jumps by π/2 — do not crowd out the spiral joints.
pub fn summary(joints: &[JointRow], limit: JointLimit) -> String {
    let mut summary = JointSummary::new(limit);
    for j in joints {
        summary.push(j);
    }
    summary.text()
}

/// The [`summary`] of a report and its worst joint by each quantity, made
/// joint by joint: it holds the worst joints of each cause, not all of them
/// (only [`JointLimit::All`], which prints every joint, holds every row).
#[derive(Debug, Clone)]
pub struct JointSummary {
    limit: JointLimit,
    count: usize,
    flips: usize,
    /// The joints so far while there are no more than the limit: the table
    /// lists them all then.
    held: Vec<JointRow>,
    /// Per cause, in name order: how many joints, and the worst kept.
    groups: std::collections::BTreeMap<String, Group>,
    worst: [Option<crate::convert::WorstJoint>; Q::COUNT],
}

#[derive(Debug, Clone, Default)]
struct Group {
    count: usize,
    kept: std::collections::BinaryHeap<Ranked>,
}

/// A joint kept as one of its cause's worst; the greatest is the mildest
/// kept (smallest severity, then the latest): the one the next worse joint
/// replaces.
#[derive(Debug, Clone)]
struct Ranked {
    severity: [f64; 3],
    order: usize,
    row: JointRow,
}

impl Ranked {
    fn key(&self) -> impl Ord + '_ {
        let [a, b, c] = self.severity.map(Milder);
        (a, b, c, self.order)
    }
}

/// A severity ordered mildest last, as the summary's stable sort by
/// decreasing severity leaves them.
#[derive(Debug, Clone, Copy)]
struct Milder(f64);

impl PartialEq for Milder {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}
impl Eq for Milder {}
impl PartialOrd for Milder {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Milder {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0)
    }
}

impl PartialEq for Ranked {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}
impl Eq for Ranked {}
impl PartialOrd for Ranked {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ranked {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key().cmp(&other.key())
    }
}

impl JointSummary {
    /// An empty summary that will show `limit` joints.
    pub fn new(limit: JointLimit) -> JointSummary {
        JointSummary {
            limit,
            count: 0,
            flips: 0,
            held: Vec::new(),
            groups: Default::default(),
            worst: [None; Q::COUNT],
        }
    }

    /// Adds the next joint (in order of s).
    pub fn push(&mut self, j: &JointRow) {
        self.count += 1;
        self.flips += usize::from(frenet_turns_vertical(j));
        for q in Q::ALL {
            self.worst[q.index()] = crate::convert::worse_joint(self.worst[q.index()], j, q);
        }
        let n = match self.limit {
            JointLimit::All => {
                self.held.push(*j);
                return;
            }
            JointLimit::Worst(n) => n,
        };
        if self.count <= n {
            self.held.push(*j);
        } else if !self.held.is_empty() {
            self.held = Vec::new();
        }
        let c = cause(j);
        let group = match self.groups.get_mut(&c) {
            Some(g) => g,
            None => self.groups.entry(c).or_default(),
        };
        group.count += 1;
        let ranked = Ranked {
            severity: severity(j),
            order: self.count,
            row: *j,
        };
        if group.kept.len() < n {
            group.kept.push(ranked);
        } else if group.kept.peek().is_some_and(|mildest| ranked < *mildest) {
            group.kept.pop();
            group.kept.push(ranked);
        }
    }

    /// How many joints were added.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The joint with the largest |jump| of `q` ([`crate::convert::worst_joint`]).
    pub fn worst(&self, q: Q) -> Option<crate::convert::WorstJoint> {
        self.worst[q.index()]
    }

    /// The summary's text, as [`summary`] gives it for the same joints.
    pub fn text(&self) -> String {
        let mut text = String::new();
        if self.count == 0 {
            text.push_str("(no joints: the table has a single segment)\n");
            return text;
        }
        match self.limit {
            JointLimit::Worst(n) if self.count > n => {
                let mut causes: Vec<&String> = self.groups.keys().collect();
                // Joints that change the plan or the cant first: they are what transitions are for.
                causes.sort_by_key(|c| (!c.contains("horizontal"), !c.contains("cant"), *c));
                for c in causes {
                    let g = &self.groups[c];
                    let mut group: Vec<&JointRow> = g.kept.iter().map(|r| &r.row).collect();
                    group.sort_by(|a, b| a.s.total_cmp(&b.s));
                    let count = g.count;
                    let shown = match group.len() {
                        k if k == count => format!("{count} {}", plural(count, "joint", "joints")),
                        k => format!(
                            "{count} joints, the {k} worst by |Δφ_frenet|, |Δτ_frenet|, |Δv_track|"
                        ),
                    };
                    text.push_str(&format!("{c} changes: {shown}\n"));
                    text.push_str(&table(&group));
                    text.push('\n');
                }
                text.push_str(&format!(
                    "{} joints in all; every one: --summary-joints all, or the joints file\n",
                    self.count
                ));
            }
            _ => text.push_str(&table(&self.held.iter().collect::<Vec<_>>())),
        }
        let flips = self.flips;
        if flips > 0 {
            text.push_str(&format!(
                "note: {flips} {} a tangent on both sides where C_V changes (a vertical curve \
                 on straight track): φ_frenet jumps by π/2 there because the Frenet frame turns \
                 vertical (SPEC section 2), not because of the horizontal geometry\n",
                plural(flips, "joint has", "joints have"),
            ));
        }
        text
    }
}

/// `n` and `one` or `many` after it: `1 segment`, `3 segments`.
pub fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `one` or `many`, by `n`.
pub fn plural(n: usize, one: &'static str, many: &'static str) -> &'static str {
    if n == 1 {
        one
    } else {
        many
    }
}

/// The rows of `joints` as an aligned table with a header.
fn table(joints: &[&JointRow]) -> String {
    let jump = |j: &JointRow, q: Q| signed_four_digits(j.jump(q));
    let header = [
        "joint",
        "s [m]",
        "left → right",
        "changes",
        "Δφ_frenet [rad]",
        "ΔC_V [1/m]",
        "Δτ_frenet [1/m]",
        "Δv_frenet [m/s]",
        "Δv_track [m/s]",
    ];
    let mut rows: Vec<[String; 9]> = vec![header.map(String::from)];
    for j in joints {
        rows.push([
            j.index.to_string(),
            millimetres(j.s),
            format!("{} → {}", j.left_kind.name(), j.right_kind.name()),
            cause(j),
            jump(j, Q::PhiFrenet),
            jump(j, Q::CV),
            jump(j, Q::TauFrenet),
            jump(j, Q::BalanceSpeedFrenet),
            jump(j, Q::BalanceSpeedTrack),
        ]);
    }
    aligned_columns(&rows)
}

/// What a build should tell its user about the track, beyond errors: the
/// segments whose cant leans the vehicle out of the curve (C_H and the cant e
/// of opposite signs somewhere in the segment), where the track's balance
/// speed is negative — legal, but almost always a sign error in the table.
pub fn warnings(track: &Track) -> Vec<Warning> {
    let mut out = Vec::new();
    for seg in track.segments() {
        // The shapes are monotone between breakpoints, so the ends and the middle show a sign change.
        let opposing = [0.0, 0.5, 1.0]
            .iter()
            .map(|&f| {
                let t = f * seg.length();
                (seg.c_h_at(t), seg.cant_at(t))
            })
            .filter(|(c_h, e)| c_h * e < 0.0)
            .map(|(_, e)| e.abs())
            .reduce(f64::max);
        if let Some(cant) = opposing {
            let place = format!(
                "segment {} (s = {} … {} m, {})",
                seg.index + 1,
                millimetres(seg.s_start),
                millimetres(seg.s_end),
                seg.kind.name(),
            );
            out.push(Warning {
                kind: WarningKind::CantOpposesCurvature,
                scope: None,
                text: format!(
                    "{place}: the cant opposes the curvature \
                     (C_H and the superelevation have opposite signs), so the track's balance speed is negative there; \
                     expected the outer rail raised — check the sign of the superelevation"
                ),
                worst: format!("{place}, {} mm", millimetres(cant * 1e3)),
                size: cant,
            });
        }
    }
    out
}

/// A warning about a track: what it says alone, and what a line of many of
/// its kind names as the worst ([`grouped`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Its kind: warnings of one kind (and scope) make one line.
    pub kind: WarningKind,
    /// What it is about, said first where warnings of its kind are grouped:
    /// the alignment a closure warning is about.
    pub scope: Option<String>,
    /// The whole message, as it is printed alone.
    pub text: String,
    /// The place and how bad, as a grouped line names the worst of its kind.
    pub worst: String,
    /// How bad, larger worse, to find the worst of a kind (the kind's own measure).
    pub size: f64,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// The kinds of [`Warning`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarningKind {
    /// A segment's cant opposes its curvature (size: the opposing cant [m]).
    CantOpposesCurvature,
    /// An alignment file's segment starts away from where the segment before
    /// ends (size: the misfit over the tolerance, the larger of distance and angle).
    SegmentMisfit,
    /// The small misfits of an alignment file's segments add up past the tolerance.
    MisfitsAddUp,
    /// An alignment file's element contradicts itself; the reading built is named.
    Contradiction,
}

impl WarningKind {
    /// The line for `count` warnings of the kind, `worst` the worst of them.
    fn grouped(self, count: usize, worst: &str) -> String {
        match self {
            WarningKind::CantOpposesCurvature => format!(
                "the cant opposes the curvature in {count} segments (C_H and the superelevation \
                 have opposite signs), so the track's balance speed is negative there; expected \
                 the outer rail raised — check the sign of the superelevation; the largest \
                 opposing cant: {worst} (--warnings all lists every segment)"
            ),
            WarningKind::SegmentMisfit => format!(
                "{count} segments lie farther than the tolerance from the end of the segment \
                 before laid out from its own stated start; the worst: {worst} (--warnings all \
                 lists every segment)"
            ),
            WarningKind::MisfitsAddUp | WarningKind::Contradiction => {
                format!("{count} warnings; the worst: {worst}")
            }
        }
    }
}

crate::named::named_enum! {
    /// How many warnings a command prints (`--warnings`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum WarningMode {
        /// One line per kind of warning, with their count and the worst case.
        #[default]
        Grouped => "grouped",
        /// Every warning on a line of its own.
        All => "all",
        /// None.
        None => "none",
    }
}

/// The lines to print of `warnings` in `mode`: each alone, or one line per
/// kind and scope (in order of first appearance) where it has several, with
/// their count and the worst of them.
pub fn grouped(warnings: &[Warning], mode: WarningMode) -> Vec<String> {
    match mode {
        WarningMode::None => Vec::new(),
        WarningMode::All => warnings.iter().map(|w| w.text.clone()).collect(),
        WarningMode::Grouped => {
            let mut groups: Vec<Vec<&Warning>> = Vec::new();
            for w in warnings {
                match groups
                    .iter_mut()
                    .find(|g| g[0].kind == w.kind && g[0].scope == w.scope)
                {
                    Some(g) => g.push(w),
                    None => groups.push(vec![w]),
                }
            }
            groups
                .into_iter()
                .map(|g| match g.as_slice() {
                    [one] => one.text.clone(),
                    many => {
                        let worst = many
                            .iter()
                            .copied()
                            .reduce(|a, b| if b.size > a.size { b } else { a })
                            .expect("a group has a warning");
                        let line = worst.kind.grouped(many.len(), &worst.worst);
                        match &worst.scope {
                            Some(scope) => format!("{scope}: {line}"),
                            None => line,
                        }
                    }
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{csv::parse_rows, Settings, TrackInput, Units};
    use std::path::Path;

    fn track(csv: &str) -> Track {
        let path = Path::new("t.csv");
        let rows = parse_rows(path, csv, &Units::default()).unwrap();
        TrackInput::from_rows("t", path, rows, Settings::default())
            .unwrap()
            .track()
    }

    /// A vertical curve on straight track (joints 1, 2), then a spiral into a
    /// curve (3, 4), the spiral on a vertical curve of its own.
    const GRADE_THEN_CURVE: &str = "s,curvature,superelevation,theta\n\
        0,0,0,0\n100,0,0,0\n200,0,0,0.01\n300,0,0,0.01\n360,0.002,0.08,0.02\n500,0.002,0.08,0.02\n";

    fn rows(csv: &str) -> Vec<JointRow> {
        joints(&track(csv)).iter().map(Joint::row).collect()
    }

    /// The joint rows of a summary: the lines that start with a joint number.
    fn data_rows(text: &str) -> usize {
        text.lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()) && l.contains(" → "))
            .count()
    }

    #[test]
    fn causes_come_from_what_changes_not_from_the_columns_given() {
        let j = rows(GRADE_THEN_CURVE);
        let causes: Vec<String> = j.iter().map(cause).collect();
        assert_eq!(
            causes,
            [
                "vertical",
                "vertical",
                "horizontal+vertical+cant",
                "horizontal+vertical+cant"
            ]
        );
        assert!(frenet_turns_vertical(&j[0]) && frenet_turns_vertical(&j[1]));
        assert!(!frenet_turns_vertical(&j[2]));
    }

    #[test]
    fn a_short_summary_keeps_the_worst_of_each_cause() {
        let j = rows(GRADE_THEN_CURVE);
        let all = summary(&j, JointLimit::All);
        assert_eq!(data_rows(&all), 4, "{all}");
        assert!(
            all.contains("note: 2 joints have a tangent on both sides"),
            "{all}"
        );
        let short = summary(&j, JointLimit::Worst(1));
        // The spiral joints come first, in their own table, not crowded out by the π/2 jumps.
        let first = short.lines().next().unwrap();
        assert_eq!(
            first,
            "horizontal+vertical+cant changes: 2 joints, the 1 worst by |Δφ_frenet|, |Δτ_frenet|, |Δv_track|"
        );
        assert!(
            short.contains("vertical changes: 2 joints, the 1 worst"),
            "{short}"
        );
        assert_eq!(data_rows(&short), 2, "{short}");
        assert!(short.contains("4 joints in all"), "{short}");
        assert_eq!("all".parse(), Ok(JointLimit::All));
        assert_eq!("3".parse(), Ok(JointLimit::Worst(3)));
        assert!("x".parse::<JointLimit>().is_err());
    }

    /// The summary as it was made before it was made joint by joint: every
    /// row held, each cause's joints sorted by severity.
    fn reference_summary(joints: &[JointRow], limit: JointLimit) -> String {
        let mut text = String::new();
        if joints.is_empty() {
            text.push_str("(no joints: the table has a single segment)\n");
            return text;
        }
        match limit {
            JointLimit::Worst(n) if joints.len() > n => {
                let mut causes: Vec<String> = joints.iter().map(cause).collect();
                causes.sort();
                causes.dedup();
                // Joints that change the plan or the cant first: they are what transitions are for.
                causes.sort_by_key(|c| (!c.contains("horizontal"), !c.contains("cant"), c.clone()));
                for c in causes {
                    let mut group: Vec<&JointRow> =
                        joints.iter().filter(|j| cause(j) == c).collect();
                    let count = group.len();
                    group.sort_by(|a, b| {
                        severity(b)
                            .partial_cmp(&severity(a))
                            .unwrap_or(std::cmp::Ordering::Equal)
                    });
                    group.truncate(n);
                    group.sort_by(|a, b| a.s.total_cmp(&b.s));
                    let shown = match group.len() {
                        k if k == count => format!("{count} {}", plural(count, "joint", "joints")),
                        k => format!(
                            "{count} joints, the {k} worst by |Δφ_frenet|, |Δτ_frenet|, |Δv_track|"
                        ),
                    };
                    text.push_str(&format!("{c} changes: {shown}\n"));
                    text.push_str(&table(&group));
                    text.push('\n');
                }
                text.push_str(&format!(
                    "{} joints in all; every one: --summary-joints all, or the joints file\n",
                    joints.len()
                ));
            }
            _ => text.push_str(&table(&joints.iter().collect::<Vec<_>>())),
        }
        let flips = joints.iter().filter(|j| frenet_turns_vertical(j)).count();
        if flips > 0 {
            text.push_str(&format!(
                "note: {flips} {} a tangent on both sides where C_V changes (a vertical curve \
                 on straight track): φ_frenet jumps by π/2 there because the Frenet frame turns \
                 vertical (SPEC section 2), not because of the horizontal geometry\n",
                plural(flips, "joint has", "joints have"),
            ));
        }
        text
    }

    #[test]
    fn the_summary_made_joint_by_joint_is_the_one_of_all_rows() {
        // Curvatures and grades from short lists: many joints of equal
        // severity, where the first ones must be kept.
        let mut csv = String::from("s,curvature,superelevation,theta\n");
        for i in 0..90 {
            let c = [0.0, 0.001, 0.002, 0.001, 0.0, -0.003][i % 6];
            let theta = [0.0, 0.0, 0.01, 0.01, -0.004][i % 5];
            csv.push_str(&format!("{},{c},{},{theta}\n", 40 * i, c * 50.0));
        }
        let j = rows(&csv);
        assert!(j.len() > 80);
        for limit in [
            JointLimit::Worst(0),
            JointLimit::Worst(1),
            JointLimit::Worst(3),
            JointLimit::Worst(12),
            JointLimit::Worst(200),
            JointLimit::All,
        ] {
            assert_eq!(
                summary(&j, limit),
                reference_summary(&j, limit),
                "{limit:?}"
            );
        }
        let mut s = JointSummary::new(JointLimit::Worst(3));
        for row in &j {
            s.push(row);
        }
        assert_eq!(s.count(), j.len());
        assert_eq!(
            s.worst(Q::PhiFrenet),
            crate::convert::worst_joint(&j, Q::PhiFrenet)
        );
    }

    #[test]
    fn convert_worst_frenet_joint_is_not_a_vertical_curve_on_straight_track() {
        let j = rows(GRADE_THEN_CURVE);
        let w = crate::convert::worst_joint(&j, Q::PhiFrenet).unwrap();
        assert!(!w.frenet_vertical && w.index >= 3, "{w:?}");
        // C_V is not a Frenet quantity: the grade changes may be its worst.
        let v = crate::convert::worst_joint(&j, Q::CV).unwrap();
        assert!(!v.frenet_vertical);
        let only_grades = rows(
            "s,curvature,superelevation,theta\n0,0,0,0\n100,0,0,0\n200,0,0,0.01\n300,0,0,0.01\n",
        );
        let w = crate::convert::worst_joint(&only_grades, Q::PhiFrenet).unwrap();
        assert!(w.frenet_vertical, "{w:?}");
    }

    #[test]
    fn cant_against_the_curve_is_warned_with_its_segment() {
        let t = track("s,curvature,superelevation\n0,0,0\n30,0.01,-0.1\n60,0.01,-0.1\n");
        let w = warnings(&t);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].text.starts_with("segment 1 (s = 0 … 30 m, spiral)"),
            "{}",
            w[0]
        );
        assert!(
            w[1].text.starts_with("segment 2 (s = 30 … 60 m, curve)"),
            "{}",
            w[1]
        );
        // Grouped: one line, naming the worst (both have 100 mm against the curve; the first is kept).
        let lines = grouped(&w, WarningMode::Grouped);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(
            lines[0].starts_with("the cant opposes the curvature in 2 segments"),
            "{}",
            lines[0]
        );
        assert!(
            lines[0]
                .contains("the largest opposing cant: segment 1 (s = 0 … 30 m, spiral), 100 mm"),
            "{}",
            lines[0]
        );
        assert_eq!(grouped(&w, WarningMode::All).len(), 2);
        assert!(grouped(&w, WarningMode::None).is_empty());
        assert_eq!(grouped(&w[..1], WarningMode::Grouped), [w[0].text.clone()]);
        assert!(warnings(&track(
            "s,curvature,superelevation\n0,0,0\n30,0.01,0.1\n60,0.01,0.1\n"
        ))
        .is_empty());
    }
}
