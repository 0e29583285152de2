//! Matching two reports' joints on s and finding the values that changed beyond tolerance.
//!
//! Joints are matched by position, not by index: inserting a point in the
//! table renumbers every later joint but leaves them where they are.

use super::{JointRow, Report, Side, QUANTITY_COUNT};
use crate::columns::Q;

/// When two values of a quantity count as different.
///
/// Values a and b differ when |b − a| > atol + rtol · max(|a|, |b|), atol
/// being the quantity's own tolerance if one is given. Tolerances are in the
/// quantity's unit (rad, 1/m, m/s, or 1 for n_z).
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    /// Absolute tolerance for quantities without their own.
    pub atol: f64,
    /// Relative tolerance, for every quantity.
    pub rtol: f64,
    /// Per quantity ([`Q::index`]): an absolute tolerance replacing `atol`.
    pub per_quantity: [Option<f64>; QUANTITY_COUNT],
}

impl Default for Tolerances {
    /// atol = rtol = 1e-9: far below any engineering change, far above the
    /// rounding differences between two builds of the same table.
    fn default() -> Self {
        Tolerances {
            atol: 1e-9,
            rtol: 1e-9,
            per_quantity: [None; QUANTITY_COUNT],
        }
    }
}

impl Tolerances {
    /// The absolute tolerance of quantity `q`.
    pub fn atol_of(&self, q: Q) -> f64 {
        self.per_quantity[q.index()].unwrap_or(self.atol)
    }

    /// Whether `a` and `b`, values of quantity `q`, differ beyond tolerance.
    pub fn differ(&self, q: Q, a: f64, b: f64) -> bool {
        (b - a).abs() > self.atol_of(q) + self.rtol * a.abs().max(b.abs())
    }

    /// Whether two possibly undefined values differ: defined against
    /// undefined always does, undefined against undefined never does.
    pub fn differ_opt(&self, q: Q, a: Option<f64>, b: Option<f64>) -> bool {
        match (a, b) {
            (Some(a), Some(b)) => self.differ(q, a, b),
            (None, None) => false,
            _ => true,
        }
    }
}

/// One value that changed beyond tolerance at a matched joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// The quantity.
    pub quantity: Q,
    /// Left, right or jump.
    pub side: Side,
    /// The old value (`None`: undefined).
    pub old: Option<f64>,
    /// The new value (`None`: undefined).
    pub new: Option<f64>,
    /// Whether the change makes the joint worse (see [`is_worse`]).
    pub worse: bool,
}

impl Change {
    /// new − old, where both are defined.
    pub fn delta(&self) -> Option<f64> {
        Some(self.new? - self.old?)
    }

    /// The report column that changed, e.g. `c_v_right`.
    pub fn column(&self) -> String {
        super::column_name(self.quantity, self.side)
    }
}

/// Whether a change of quantity `q` on `side` from `old` to `new` makes the joint worse.
///
/// - A jump is worse when its magnitude grows beyond tolerance.
/// - A balance speed (left or right) is worse when it falls beyond
///   tolerance. A negative (signed) balance speed means no speed balances,
///   which is counted as a balance speed of 0: +20 → −5 m/s falls, −170 →
///   −240 m/s does not.
/// - Nothing else, and no change to or from an undefined value, is worse:
///   there is no magnitude to compare.
pub fn is_worse(tol: &Tolerances, q: Q, side: Side, old: Option<f64>, new: Option<f64>) -> bool {
    let (Some(a), Some(b)) = (old, new) else {
        return false;
    };
    match side {
        Side::Jump => b.abs() > a.abs() && tol.differ(q, a.abs(), b.abs()),
        Side::Left | Side::Right if is_balance_speed(q) => {
            let (a, b) = (a.max(0.0), b.max(0.0));
            b < a && tol.differ(q, a, b)
        }
        _ => false,
    }
}

/// Whether quantity `q` is one of the balance speeds.
pub fn is_balance_speed(q: Q) -> bool {
    matches!(
        q,
        Q::BalanceSpeedFrenet | Q::BalanceSpeedLinear | Q::BalanceSpeedTrack
    )
}

/// How a joint differs between the reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointStatus {
    /// In both reports, every value within tolerance and the same segment kinds.
    Unchanged,
    /// In both reports, with a changed value or segment kind.
    Changed,
    /// Only in the new report.
    Added,
    /// Only in the old report.
    Removed,
}

impl JointStatus {
    /// The word used in every output format.
    pub fn name(self) -> &'static str {
        match self {
            JointStatus::Unchanged => "unchanged",
            JointStatus::Changed => "changed",
            JointStatus::Added => "added",
            JointStatus::Removed => "removed",
        }
    }
}

/// One joint of either report, with its partner in the other if it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDiff {
    /// The joint in the old report.
    pub old: Option<JointRow>,
    /// The joint in the new report.
    pub new: Option<JointRow>,
    /// Whether the kind of the segment ending here changed.
    pub left_kind_changed: bool,
    /// Whether the kind of the segment starting here changed.
    pub right_kind_changed: bool,
    /// The values that changed beyond tolerance, in column order.
    pub changes: Vec<Change>,
}

impl JointDiff {
    /// Unchanged, changed, added or removed.
    pub fn status(&self) -> JointStatus {
        match (&self.old, &self.new) {
            (Some(_), None) => JointStatus::Removed,
            (None, Some(_)) => JointStatus::Added,
            _ if self.left_kind_changed || self.right_kind_changed || !self.changes.is_empty() => {
                JointStatus::Changed
            }
            _ => JointStatus::Unchanged,
        }
    }

    /// The joint as the new report has it, else as the old one had it.
    pub fn latest(&self) -> &JointRow {
        self.new
            .as_ref()
            .or(self.old.as_ref())
            .expect("a joint diff has at least one side")
    }
}

/// Every joint of either report, in increasing s.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Comparison {
    /// One entry per joint: matched pairs, added and removed joints. A
    /// comparison of streams ([`compare_rows`]) keeps only the joints it
    /// is told to (those that changed or fail); the counts are of all.
    pub joints: Vec<JointDiff>,
    /// Per status (unchanged, changed, added, removed): how many joints have it.
    pub counts: [usize; 4],
    /// How many joints the old and the new report have.
    pub sides: [usize; 2],
}

impl Comparison {
    /// How many joints have `status`.
    pub fn count(&self, status: JointStatus) -> usize {
        self.counts[status as usize]
    }

    /// How many joints in all, of either report.
    pub fn total(&self) -> usize {
        self.counts.iter().sum()
    }

    /// Whether nothing changed: every joint matched and unchanged.
    pub fn is_unchanged(&self) -> bool {
        self.count(JointStatus::Unchanged) == self.total()
    }

    /// Counts `j` and keeps it if `keep` says so.
    fn push(&mut self, j: JointDiff, keep: &dyn Fn(&JointDiff) -> bool) {
        self.counts[j.status() as usize] += 1;
        self.sides[0] += usize::from(j.old.is_some());
        self.sides[1] += usize::from(j.new.is_some());
        if keep(&j) {
            self.joints.push(j);
        }
    }
}

/// A report whose joints do not come in increasing s: [`compare_rows`]
/// stops at the first such joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unsorted {
    /// Which report: 0 the old one, 1 the new one.
    pub side: usize,
    /// The joint's s [m], and that of the joint before it.
    pub s: [f64; 2],
}

/// The next two joints of a report as it is read, checked for increasing s.
struct Window<'r, E> {
    rows: &'r mut dyn FnMut() -> Result<Option<JointRow>, E>,
    ahead: std::collections::VecDeque<JointRow>,
    last: Option<f64>,
    side: usize,
}

/// Why [`compare_rows`] stopped.
#[derive(Debug)]
pub enum Stopped<E> {
    /// A report's joints are not in increasing s.
    Unsorted(Unsorted),
    /// A report could not be read.
    Error(E),
}

impl<E> Window<'_, E> {
    /// Joint `k` ahead (0 the next), reading as needed.
    fn peek(&mut self, k: usize) -> Result<Option<JointRow>, Stopped<E>> {
        while self.ahead.len() <= k {
            let Some(row) = (self.rows)().map_err(Stopped::Error)? else {
                return Ok(None);
            };
            if let Some(last) = self.last.filter(|&last| row.s < last) {
                return Err(Stopped::Unsorted(Unsorted {
                    side: self.side,
                    s: [row.s, last],
                }));
            }
            self.last = Some(row.s);
            self.ahead.push_back(row);
        }
        Ok(self.ahead.get(k).copied())
    }

    fn pop(&mut self) -> JointRow {
        self.ahead.pop_front().expect("peeked")
    }
}

/// [`compare`] of two reports read joint by joint (`old_rows`, `new_rows`
/// give their joints in turn, `None` at the end), in one pass: memory holds
/// the joints `keep` keeps, not the reports. Stops, with the joint, at a
/// report whose joints do not come in increasing s.
pub fn compare_rows<E>(
    old: &Report,
    old_rows: &mut dyn FnMut() -> Result<Option<JointRow>, E>,
    new_rows: &mut dyn FnMut() -> Result<Option<JointRow>, E>,
    tol: &Tolerances,
    s_tol: f64,
    keep: &dyn Fn(&JointDiff) -> bool,
) -> Result<Comparison, Stopped<E>> {
    let window = |rows, side| Window {
        rows,
        ahead: Default::default(),
        last: None,
        side,
    };
    let (mut a, mut b) = (window(old_rows, 0), window(new_rows, 1));
    let mut out = Comparison::default();
    let alone = |old: Option<JointRow>, new: Option<JointRow>| JointDiff {
        old,
        new,
        left_kind_changed: false,
        right_kind_changed: false,
        changes: Vec::new(),
    };
    loop {
        let (Some(x), Some(y)) = (a.peek(0)?, b.peek(0)?) else {
            break;
        };
        let d = (x.s - y.s).abs();
        let joint = if d <= s_tol {
            if b.peek(1)?.is_some_and(|n| (n.s - x.s).abs() < d) {
                alone(None, Some(b.pop()))
            } else if a.peek(1)?.is_some_and(|o| (o.s - y.s).abs() < d) {
                alone(Some(a.pop()), None)
            } else {
                let (o, n) = (a.pop(), b.pop());
                matched(&o, &n, old, tol)
            }
        } else if x.s < y.s {
            alone(Some(a.pop()), None)
        } else {
            alone(None, Some(b.pop()))
        };
        out.push(joint, keep);
    }
    while a.peek(0)?.is_some() {
        out.push(alone(Some(a.pop()), None), keep);
    }
    while b.peek(0)?.is_some() {
        out.push(alone(None, Some(b.pop())), keep);
    }
    Ok(out)
}

/// Matches the joints of `old` and `new` on s and compares every quantity both have.
///
/// Both reports list joints in increasing s, so they are merged in one pass.
/// Two joints match when |s_old − s_new| ≤ `s_tol`, each with the nearest
/// candidate: if the next joint of the other report is also within `s_tol`
/// and nearer, the nearer one is taken and the farther joint stands alone.
pub fn compare(old: &Report, new: &Report, tol: &Tolerances, s_tol: f64) -> Comparison {
    let (a, b) = (&old.joints, &new.joints);
    let mut joints = Vec::with_capacity(a.len().max(b.len()));
    let alone = |old: Option<&JointRow>, new: Option<&JointRow>| JointDiff {
        old: old.copied(),
        new: new.copied(),
        left_kind_changed: false,
        right_kind_changed: false,
        changes: Vec::new(),
    };
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let d = (a[i].s - b[j].s).abs();
        if d <= s_tol {
            if b.get(j + 1).is_some_and(|n| (n.s - a[i].s).abs() < d) {
                joints.push(alone(None, Some(&b[j])));
                j += 1;
            } else if a.get(i + 1).is_some_and(|o| (o.s - b[j].s).abs() < d) {
                joints.push(alone(Some(&a[i]), None));
                i += 1;
            } else {
                joints.push(matched(&a[i], &b[j], old, tol));
                i += 1;
                j += 1;
            }
        } else if a[i].s < b[j].s {
            joints.push(alone(Some(&a[i]), None));
            i += 1;
        } else {
            joints.push(alone(None, Some(&b[j])));
            j += 1;
        }
    }
    joints.extend(a[i..].iter().map(|o| alone(Some(o), None)));
    joints.extend(b[j..].iter().map(|n| alone(None, Some(n))));
    let mut comparison = Comparison::default();
    for j in joints {
        comparison.push(j, &|_| true);
    }
    comparison
}

/// The differences between two joints at the same place.
fn matched(o: &JointRow, n: &JointRow, report: &Report, tol: &Tolerances) -> JointDiff {
    let mut changes = Vec::new();
    for q in Q::ALL.into_iter().filter(|&q| report.has(q)) {
        for side in Side::ALL {
            let (old, new) = (o.value(q, side), n.value(q, side));
            if tol.differ_opt(q, old, new) {
                changes.push(Change {
                    quantity: q,
                    side,
                    old,
                    new,
                    worse: is_worse(tol, q, side, old, new),
                });
            }
        }
    }
    JointDiff {
        old: Some(*o),
        new: Some(*n),
        left_kind_changed: o.left_kind != n.left_kind,
        right_kind_changed: o.right_kind != n.right_kind,
        changes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::SourceKind;
    use crate::geometry::SegmentKind;
    use std::path::PathBuf;

    fn joint(index: usize, s: f64) -> JointRow {
        JointRow {
            index,
            s,
            left_kind: SegmentKind::Tangent,
            right_kind: SegmentKind::Spiral,
            values: [[Some(1.0), Some(2.0), Some(1.0)]; QUANTITY_COUNT],
            station: Some(s),
            changed: None,
            closure: None,
        }
    }

    fn report(joints: Vec<JointRow>) -> Report {
        Report {
            path: PathBuf::from("r.csv"),
            kind: SourceKind::JointsCsv,
            header_line: 1,
            quantities: [true; QUANTITY_COUNT],
            joints,
            worst_rail_kink: None,
        }
    }

    fn rows(r: &Report) -> impl FnMut() -> Result<Option<JointRow>, ()> {
        let mut it = r.joints.clone().into_iter();
        move || Ok(it.next())
    }

    #[test]
    fn the_merge_of_streams_keeps_what_it_is_told_and_counts_every_joint() {
        let old = report(vec![joint(1, 10.0), joint(2, 20.0), joint(3, 30.0)]);
        let mut changed = joint(2, 20.0);
        changed.values[0][1] = Some(5.0);
        let new = report(vec![joint(1, 10.0), changed, joint(3, 40.0)]);
        let tol = Tolerances::default();
        let full = compare(&old, &new, &tol, 1e-6);
        let keep = |j: &JointDiff| j.status() != JointStatus::Unchanged;
        let streamed =
            compare_rows(&old, &mut rows(&old), &mut rows(&new), &tol, 1e-6, &keep).unwrap();
        assert_eq!(streamed.counts, full.counts);
        assert_eq!(streamed.counts, [1, 1, 1, 1]);
        assert_eq!((streamed.sides, full.sides), ([3, 3], [3, 3]));
        let kept: Vec<JointDiff> = full.joints.iter().filter(|j| keep(j)).cloned().collect();
        assert_eq!(streamed.joints, kept);
        let all = compare_rows(&old, &mut rows(&old), &mut rows(&new), &tol, 1e-6, &|_| {
            true
        });
        assert_eq!(all.unwrap(), full);
        let backwards = report(vec![joint(1, 20.0), joint(2, 10.0)]);
        match compare_rows(
            &old,
            &mut rows(&old),
            &mut rows(&backwards),
            &tol,
            1e-6,
            &keep,
        ) {
            Err(Stopped::Unsorted(u)) => assert_eq!((u.side, u.s), (1, [10.0, 20.0])),
            other => panic!("{other:?}"),
        }
    }

    fn statuses(c: &Comparison) -> Vec<(&'static str, f64)> {
        c.joints
            .iter()
            .map(|j| (j.status().name(), j.latest().s))
            .collect()
    }

    #[test]
    fn joints_match_on_s_not_on_index() {
        let old = report(vec![joint(1, 30.48), joint(2, 45.72)]);
        let new = report(vec![joint(1, 15.0), joint(2, 30.48), joint(3, 45.72)]);
        let c = compare(&old, &new, &Tolerances::default(), 1e-6);
        assert_eq!(
            statuses(&c),
            [("added", 15.0), ("unchanged", 30.48), ("unchanged", 45.72)]
        );
    }

    #[test]
    fn a_moved_joint_is_removed_and_added() {
        let old = report(vec![joint(1, 30.48), joint(2, 45.72)]);
        let new = report(vec![joint(1, 30.48), joint(2, 60.96)]);
        let c = compare(&old, &new, &Tolerances::default(), 1e-6);
        assert_eq!(
            statuses(&c),
            [("unchanged", 30.48), ("removed", 45.72), ("added", 60.96)]
        );
        // Within a wide enough s tolerance it is the same joint.
        let c = compare(&old, &new, &Tolerances::default(), 20.0);
        assert_eq!(statuses(&c), [("unchanged", 30.48), ("unchanged", 60.96)]);
    }

    #[test]
    fn each_joint_matches_its_nearest_partner() {
        let old = report(vec![joint(1, 10.0)]);
        let new = report(vec![joint(1, 9.5), joint(2, 10.1)]);
        let c = compare(&old, &new, &Tolerances::default(), 1.0);
        assert_eq!(statuses(&c), [("added", 9.5), ("unchanged", 10.1)]);
        let c = compare(&new, &old, &Tolerances::default(), 1.0);
        assert_eq!(statuses(&c), [("removed", 9.5), ("unchanged", 10.0)]);
    }

    #[test]
    fn tolerances_are_absolute_plus_relative_and_per_quantity() {
        let mut t = Tolerances {
            atol: 1e-6,
            rtol: 1e-3,
            per_quantity: [None; QUANTITY_COUNT],
        };
        assert!(!t.differ(Q::CH, 1000.0, 1000.9)); // within 1e-6 + 1e-3 · 1000.9
        assert!(t.differ(Q::CH, 1000.0, 1001.1));
        assert!(!t.differ(Q::CH, 0.0, 1e-6));
        assert!(t.differ(Q::CH, 0.0, 3e-6));
        t.per_quantity[Q::CH.index()] = Some(1e-5);
        assert!(!t.differ(Q::CH, 0.0, 3e-6));
        assert!(t.differ(Q::CV, 0.0, 3e-6));
        assert!(t.differ_opt(Q::CH, None, Some(0.0)));
        assert!(t.differ_opt(Q::CH, Some(0.0), None));
        assert!(!t.differ_opt(Q::CH, None, None));
    }

    #[test]
    fn changes_list_the_columns_beyond_tolerance_with_kinds() {
        let old = report(vec![joint(1, 30.48)]);
        let mut n = joint(1, 30.48);
        n.values[Q::CV.index()] = [Some(0.0), Some(1.5), Some(1.5)];
        n.right_kind = SegmentKind::Curve;
        let c = compare(&old, &report(vec![n]), &Tolerances::default(), 1e-6);
        let j = &c.joints[0];
        assert_eq!(j.status(), JointStatus::Changed);
        assert!(j.right_kind_changed && !j.left_kind_changed);
        let cols: Vec<String> = j.changes.iter().map(Change::column).collect();
        assert_eq!(cols, ["c_v_left", "c_v_right", "c_v_jump"]);
        assert_eq!(j.changes[1].delta(), Some(-0.5));
        // |jump| grew from 1 to 1.5: worse; the left and right values are not jumps.
        assert_eq!(
            j.changes.iter().map(|c| c.worse).collect::<Vec<_>>(),
            [false, false, true]
        );
    }

    #[test]
    fn worse_means_a_larger_jump_magnitude_or_a_falling_balance_speed() {
        let t = Tolerances::default();
        let (phi, v) = (Q::PhiFrenet, Q::BalanceSpeedTrack);
        assert!(is_worse(&t, phi, Side::Jump, Some(-0.1), Some(0.2)));
        assert!(!is_worse(&t, phi, Side::Jump, Some(-0.2), Some(0.1)));
        assert!(!is_worse(&t, phi, Side::Jump, Some(0.1), Some(-0.1)));
        assert!(!is_worse(&t, phi, Side::Jump, Some(0.1), Some(0.1 + 1e-12)));
        assert!(!is_worse(&t, phi, Side::Right, Some(0.1), Some(0.5)));
        assert!(is_worse(&t, v, Side::Right, Some(20.0), Some(19.0)));
        assert!(is_worse(&t, v, Side::Left, Some(20.0), Some(-5.0)));
        assert!(!is_worse(&t, v, Side::Left, Some(-170.0), Some(-240.0)));
        assert!(!is_worse(&t, v, Side::Left, Some(19.0), Some(20.0)));
        assert!(!is_worse(&t, v, Side::Left, Some(20.0), None));
        assert!(!is_worse(&t, v, Side::Jump, None, Some(3.0)));
    }
}
