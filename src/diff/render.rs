//! A diff for people (a terminal table, Markdown for a review comment) and for tools (JSON).
//!
//! The table and the Markdown round numbers to six significant digits and
//! write `—` for an undefined value; JSON carries every number exactly (the
//! shortest text that reads back to the same f64) and `null` for undefined.

use super::{
    column_name, Diff, Failure, JointDiff, JointRow, JointStatus, Reason, Side, QUANTITY_COUNT,
};
use crate::columns::Q;
use crate::number::{format_f64, signed_six_digits, six_digits};
use serde::Serialize;
use std::io::Write as _;

crate::named::named_enum! {
    /// An output format of `trackprep diff`.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum Format {
        /// An aligned table for the terminal (`table`, its old name, is read as `text`).
        #[default]
        Text => "text",
        /// A Markdown table, for pasting into a review comment.
        Markdown => "markdown",
        /// One JSON object, for tools.
        Json => "json",
    }
}

/// `diff` in `format`, ending with a newline.
pub fn render(diff: &Diff, format: Format) -> String {
    match format {
        Format::Text => table(diff),
        Format::Markdown => markdown(diff),
        Format::Json => json(diff),
    }
}

/// Writes `diff` in `format` to `out`; JSON is streamed, not built in memory first.
pub fn render_to(diff: &Diff, format: Format, out: &mut dyn std::io::Write) -> std::io::Result<()> {
    match format {
        Format::Json => write_json(diff, out),
        _ => out.write_all(render(diff, format).as_bytes()),
    }
}

/// The unit of quantity `q` (SPEC section 4), for headings and messages,
/// as `diff` has always spelt it ([`crate::columns::Unit::report_symbol`]).
pub fn unit(q: Q) -> &'static str {
    q.unit().report_symbol()
}

/// `2` or, where the table was renumbered, `2 → 3`.
fn joint_label(j: &JointDiff) -> String {
    match (&j.old, &j.new) {
        (Some(o), Some(n)) if o.index != n.index => format!("{} → {}", o.index, n.index),
        _ => j.latest().index.to_string(),
    }
}

fn kinds(j: &JointRow) -> String {
    format!("{} → {}", j.left_kind.name(), j.right_kind.name())
}

/// The rows of the table and the Markdown: joint, s, status, value, old, new, change, note.
fn rows(diff: &Diff) -> Vec<[String; 8]> {
    let mut rows = Vec::new();
    for j in &diff.comparison.joints {
        let status = j.status();
        if status == JointStatus::Unchanged {
            continue;
        }
        let mut first = [
            joint_label(j),
            format_f64(j.latest().s),
            status.name().to_string(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ];
        let lead = |first: &mut [String; 8]| std::mem::take(first);
        let mut out: Vec<[String; 8]> = Vec::new();
        if status != JointStatus::Changed {
            first[3] = kinds(j.latest());
            out.push(lead(&mut first));
        }
        if let (Some(o), Some(n)) = (&j.old, &j.new) {
            for (changed, name, a, b) in [
                (j.left_kind_changed, "left_kind", o.left_kind, n.left_kind),
                (
                    j.right_kind_changed,
                    "right_kind",
                    o.right_kind,
                    n.right_kind,
                ),
            ] {
                if changed {
                    let mut row = lead(&mut first);
                    row[3] = name.to_string();
                    row[4] = a.name().to_string();
                    row[5] = b.name().to_string();
                    out.push(row);
                }
            }
        }
        for c in &j.changes {
            let mut row = lead(&mut first);
            row[3] = format!("{} [{}]", c.column(), unit(c.quantity));
            row[4] = six_digits(c.old);
            row[5] = six_digits(c.new);
            row[6] = signed_six_digits(c.delta());
            row[7] = if c.worse { "worse" } else { "" }.to_string();
            out.push(row);
        }
        rows.extend(out);
    }
    rows
}

const HEADER: [&str; 8] = [
    "joint", "s [m]", "status", "value", "old", "new", "change", "",
];

/// What was compared, per side: the path, and what it is with its joint count.
fn sources(diff: &Diff) -> [(String, String); 2] {
    let count = |old: bool| diff.comparison.sides[usize::from(!old)];
    let describe = |(path, kind): &(std::path::PathBuf, super::SourceKind), n: usize| {
        (
            path.display().to_string(),
            format!("{}, {n} joint{}", kind.name(), plural(n)),
        )
    };
    [
        describe(&diff.old, count(true)),
        describe(&diff.new, count(false)),
    ]
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// The tolerances and gates, as options would be typed.
fn settings(diff: &Diff) -> String {
    let o = &diff.options;
    let mut parts = vec![
        format!("--atol {}", format_f64(o.tolerances.atol)),
        format!("--rtol {}", format_f64(o.tolerances.rtol)),
        format!("--s-tol {}", format_f64(o.s_tol)),
    ];
    for (quantity, t) in Q::ALL.into_iter().zip(o.tolerances.per_quantity) {
        if let Some(t) = t {
            parts.push(format!("--tol {}={}", quantity.name(), format_f64(t)));
        }
    }
    parts.push(format!("--fail-on {}", o.fail_on.name()));
    for (quantity, limit) in Q::ALL.into_iter().zip(o.max_jump) {
        if let Some(limit) = limit {
            parts.push(format!(
                "--max-jump {}={}",
                quantity.name(),
                format_f64(limit)
            ));
        }
    }
    parts.join(" ")
}

/// "no changes: …" or the counts of each status.
fn counts(diff: &Diff) -> String {
    let c = &diff.comparison;
    if c.is_unchanged() {
        let n = c.total();
        return format!(
            "no changes: {n} joint{} matched, every value within tolerance",
            plural(n)
        );
    }
    format!(
        "{} changed, {} added, {} removed, {} unchanged",
        c.count(JointStatus::Changed),
        c.count(JointStatus::Added),
        c.count(JointStatus::Removed),
        c.count(JointStatus::Unchanged)
    )
}

/// One failure in words.
fn failure_text(diff: &Diff, f: &Failure) -> String {
    let j = &diff.comparison.joints[f.joint];
    let at = format!(
        "joint {} at s = {} m",
        joint_label(j),
        format_f64(j.latest().s)
    );
    let what = match f.reason {
        Reason::Added => format!("added ({})", kinds(j.latest())),
        Reason::Removed => format!("removed ({})", kinds(j.latest())),
        Reason::Changed(n) => format!("changed ({n} value{})", plural(n)),
        Reason::Worse(c) => {
            let c = &j.changes[c];
            let u = unit(c.quantity);
            if c.side == Side::Jump {
                format!(
                    "|{}| grew from {} to {} {u}",
                    c.column(),
                    six_digits(c.old.map(f64::abs)),
                    six_digits(c.new.map(f64::abs))
                )
            } else {
                format!(
                    "{} fell from {} to {} {u}",
                    c.column(),
                    six_digits(c.old),
                    six_digits(c.new)
                )
            }
        }
        Reason::MaxJump {
            quantity,
            jump,
            limit,
        } => format!(
            "|{}| = {} {} exceeds --max-jump {}={}",
            column_name(quantity, Side::Jump),
            six_digits(Some(jump.abs())),
            unit(quantity),
            quantity.name(),
            format_f64(limit)
        ),
    };
    format!("{at}: {what}")
}

/// With `--rails`: the worst rail kink of each track, in mrad.
fn rails_line(diff: &Diff) -> Option<String> {
    let r = diff.rails.as_ref()?;
    let side = |k: Option<super::RailKink>| match k {
        Some(k) => format!(
            "{} mrad at joint {} (s = {} m)",
            crate::number::four_digits(Some(k.kink * 1e3)),
            k.joint,
            crate::number::millimetres(k.s)
        ),
        None => "no joint".to_string(),
    };
    Some(format!(
        "rails: worst kink {} → {}",
        side(r.old),
        side(r.new)
    ))
}

/// PASS or FAIL and the number of failures.
fn verdict(diff: &Diff) -> String {
    let rails = diff
        .rails
        .as_ref()
        .and_then(|r| r.failure.as_ref())
        .is_some();
    match diff.failures.len() + usize::from(rails) {
        0 => "PASS: no failing change".to_string(),
        n => format!("FAIL: {n} failure{}", plural(n)),
    }
}

/// The terminal table.
pub fn table(diff: &Diff) -> String {
    let [(old, old_what), (new, new_what)] = sources(diff);
    let mut text = format!("old: {old} ({old_what})\nnew: {new} ({new_what})\n\n");
    let rows = rows(diff);
    if !rows.is_empty() {
        let all: Vec<[String; 8]> = std::iter::once(HEADER.map(String::from))
            .chain(rows)
            .collect();
        text.push_str(&crate::number::aligned_columns(&all));
        text.push('\n');
    }
    text.push_str(&format!("{} ({})\n", counts(diff), settings(diff)));
    if let Some(line) = rails_line(diff) {
        text.push_str(&line);
        text.push('\n');
    }
    text.push_str(&verdict(diff));
    text.push('\n');
    for f in &diff.failures {
        text.push_str(&format!("  {}\n", failure_text(diff, f)));
    }
    if let Some(f) = diff.rails.as_ref().and_then(|r| r.failure.as_ref()) {
        text.push_str(&format!("  {f}\n"));
    }
    text
}

/// Markdown for a review comment: a heading with the verdict, the table, the failures as a list.
pub fn markdown(diff: &Diff) -> String {
    let [(old, old_what), (new, new_what)] = sources(diff);
    let mut text = format!(
        "### trackprep diff: {}\n\n- old: `{old}` ({old_what})\n- new: `{new}` ({new_what})\n- {}\n- `{}`\n\n",
        if diff.failed() { "FAIL" } else { "PASS" },
        counts(diff),
        settings(diff)
    );
    let rows = rows(diff);
    if !rows.is_empty() {
        text.push_str("| joint | s [m] | status | value | old | new | change | |\n");
        text.push_str("|---:|---:|---|---|---:|---:|---:|---|\n");
        for mut row in rows {
            if row[3].contains(" [") || row[3].ends_with("_kind") {
                row[3] = match row[3].split_once(" [") {
                    Some((col, unit)) => format!("`{col}` [{unit}"),
                    None => format!("`{}`", row[3]),
                };
            }
            if row[7] == "worse" {
                row[7] = "**worse**".to_string();
            }
            text.push_str(&format!("| {} |\n", row.join(" | ")));
        }
        text.push('\n');
    }
    if let Some(line) = rails_line(diff) {
        text.push_str(&format!("{line}\n\n"));
    }
    text.push_str(&format!("**{}**\n", verdict(diff)));
    let rails = diff.rails.as_ref().and_then(|r| r.failure.as_ref());
    if !diff.failures.is_empty() || rails.is_some() {
        text.push('\n');
        for f in &diff.failures {
            text.push_str(&format!("- {}\n", failure_text(diff, f)));
        }
        if let Some(f) = rails {
            text.push_str(&format!("- {f}\n"));
        }
    }
    text
}

/// A sequence serialized from an iterator as it is written, never held whole.
struct LazySeq<I>(std::cell::RefCell<Option<I>>);

fn lazy_seq<I>(iter: I) -> LazySeq<I> {
    LazySeq(std::cell::RefCell::new(Some(iter)))
}

impl<I> Serialize for LazySeq<I>
where
    I: Iterator,
    I::Item: Serialize,
{
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let iter = self
            .0
            .borrow_mut()
            .take()
            .ok_or_else(|| serde::ser::Error::custom("a lazy sequence serializes once"))?;
        serializer.collect_seq(iter)
    }
}

#[derive(Serialize)]
struct SourceJson<'a> {
    path: std::borrow::Cow<'a, str>,
    kind: &'static str,
}

fn source_json((path, kind): &(std::path::PathBuf, super::SourceKind)) -> SourceJson<'_> {
    SourceJson {
        path: path.to_string_lossy(),
        kind: kind.name(),
    }
}

#[derive(Serialize)]
struct RecordJson {
    joint: usize,
    s: f64,
    left_kind: &'static str,
    right_kind: &'static str,
}

fn record_json(j: &JointRow) -> RecordJson {
    RecordJson {
        joint: j.index,
        s: j.s,
        left_kind: j.left_kind.name(),
        right_kind: j.right_kind.name(),
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum ChangeJson {
    Kind {
        column: &'static str,
        old: &'static str,
        new: &'static str,
    },
    Value {
        column: String,
        quantity: &'static str,
        side: &'static str,
        unit: &'static str,
        old: Option<f64>,
        new: Option<f64>,
        change: Option<f64>,
        worse: bool,
    },
}

#[derive(Serialize)]
struct JointJson {
    status: &'static str,
    old: Option<RecordJson>,
    new: Option<RecordJson>,
    changes: Vec<ChangeJson>,
}

fn joint_json(j: &JointDiff) -> JointJson {
    let mut changes = Vec::new();
    if let (Some(old), Some(new)) = (&j.old, &j.new) {
        if j.left_kind_changed {
            changes.push(ChangeJson::Kind {
                column: "left_kind",
                old: old.left_kind.name(),
                new: new.left_kind.name(),
            });
        }
        if j.right_kind_changed {
            changes.push(ChangeJson::Kind {
                column: "right_kind",
                old: old.right_kind.name(),
                new: new.right_kind.name(),
            });
        }
    }
    changes.extend(j.changes.iter().map(|c| ChangeJson::Value {
        column: c.column(),
        quantity: c.quantity.name(),
        side: c.side.name(),
        unit: unit(c.quantity),
        old: c.old,
        new: c.new,
        change: c.delta(),
        worse: c.worse,
    }));
    JointJson {
        status: j.status().name(),
        old: j.old.as_ref().map(record_json),
        new: j.new.as_ref().map(record_json),
        changes,
    }
}

#[derive(Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
enum ReasonJson {
    Added,
    Removed,
    Changed {
        changes: usize,
    },
    Worse {
        column: String,
    },
    MaxJump {
        column: String,
        jump: f64,
        limit: f64,
    },
}

#[derive(Serialize)]
struct FailureJson {
    joint: usize,
    s: f64,
    message: String,
    #[serde(flatten)]
    reason: ReasonJson,
}

fn failure_json(diff: &Diff, f: &Failure) -> FailureJson {
    let j = &diff.comparison.joints[f.joint];
    FailureJson {
        joint: j.latest().index,
        s: j.latest().s,
        message: failure_text(diff, f),
        reason: match f.reason {
            Reason::Added => ReasonJson::Added,
            Reason::Removed => ReasonJson::Removed,
            Reason::Changed(n) => ReasonJson::Changed { changes: n },
            Reason::Worse(c) => ReasonJson::Worse {
                column: j.changes[c].column(),
            },
            Reason::MaxJump {
                quantity,
                jump,
                limit,
            } => ReasonJson::MaxJump {
                column: column_name(quantity, Side::Jump),
                jump,
                limit,
            },
        },
    }
}

/// Per-quantity values as an object of the quantities given.
struct PerQuantity<'a>(&'a [Option<f64>; QUANTITY_COUNT]);

impl Serialize for PerQuantity<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(
            Q::ALL
                .into_iter()
                .filter_map(|q| Some((q.name(), self.0[q.index()]?))),
        )
    }
}

#[derive(Serialize)]
struct OptionsJson<'a> {
    atol: f64,
    rtol: f64,
    tol: PerQuantity<'a>,
    s_tol: f64,
    fail_on: &'static str,
    max_jump: PerQuantity<'a>,
}

#[derive(Serialize)]
struct CountsJson {
    unchanged: usize,
    changed: usize,
    added: usize,
    removed: usize,
}

/// Writes one JSON object — sources, options, counts, every joint with its
/// changes, the failures and the verdict — to `out` as it goes: memory does
/// not grow with the number of joints beyond the comparison itself.
pub fn write_json(diff: &Diff, out: &mut dyn std::io::Write) -> std::io::Result<()> {
    #[derive(Serialize)]
    struct DiffJson<'a, J, F> {
        old: SourceJson<'a>,
        new: SourceJson<'a>,
        options: OptionsJson<'a>,
        counts: CountsJson,
        joints: J,
        failures: F,
        #[serde(skip_serializing_if = "Option::is_none")]
        rails: Option<RailsJson<'a>>,
        failed: bool,
    }
    #[derive(Serialize)]
    struct KinkJson {
        kink: f64,
        joint: usize,
        s: f64,
    }
    #[derive(Serialize)]
    struct RailsJson<'a> {
        old: Option<KinkJson>,
        new: Option<KinkJson>,
        failure: Option<&'a str>,
    }
    let kink = |k: Option<super::RailKink>| {
        k.map(|k| KinkJson {
            kink: k.kink,
            joint: k.joint,
            s: k.s,
        })
    };
    let o = &diff.options;
    let c = &diff.comparison;
    let value = DiffJson {
        old: source_json(&diff.old),
        new: source_json(&diff.new),
        options: OptionsJson {
            atol: o.tolerances.atol,
            rtol: o.tolerances.rtol,
            tol: PerQuantity(&o.tolerances.per_quantity),
            s_tol: o.s_tol,
            fail_on: o.fail_on.name(),
            max_jump: PerQuantity(&o.max_jump),
        },
        counts: CountsJson {
            unchanged: c.count(JointStatus::Unchanged),
            changed: c.count(JointStatus::Changed),
            added: c.count(JointStatus::Added),
            removed: c.count(JointStatus::Removed),
        },
        joints: lazy_seq(c.joints.iter().map(joint_json)),
        failures: lazy_seq(diff.failures.iter().map(|f| failure_json(diff, f))),
        rails: diff.rails.as_ref().map(|r| RailsJson {
            old: kink(r.old),
            new: kink(r.new),
            failure: r.failure.as_deref(),
        }),
        failed: diff.failed(),
    };
    let mut out = std::io::BufWriter::new(out);
    serde_json::to_writer_pretty(&mut out, &value).map_err(std::io::Error::from)?;
    out.write_all(b"\n")?;
    out.flush()
}

/// [`write_json`] into a string.
pub fn json(diff: &Diff) -> String {
    let mut text = Vec::new();
    write_json(diff, &mut text).expect("writing to memory cannot fail");
    String::from_utf8(text).expect("JSON is UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::{diff, read::read_report, Options, Report};
    use serde_json::Value;
    use std::path::Path;

    fn table1() -> Report {
        read_report(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/table1.toml"
        )))
        .unwrap()
    }

    /// Table 1 with joint 2's C_V jump doubled and joint 1 removed.
    fn edited() -> (Report, Report) {
        let old = table1();
        let mut new = old.clone();
        new.path = "new.csv".into();
        let j = &mut new.joints[1].values[Q::CV.index()];
        j[0] = j[0].map(|v| 2.0 * v);
        j[2] = j[2].map(|v| 2.0 * v);
        new.joints.remove(0);
        (old, new)
    }

    #[test]
    fn identical_reports_say_no_changes_in_every_format() {
        let t = table1();
        let d = diff(&t, &t, &Options::default()).unwrap();
        assert!(table(&d).contains("no changes: 2 joints matched"));
        assert!(table(&d).contains("PASS"));
        assert!(!table(&d).contains("status"), "no table without changes");
        assert!(markdown(&d).starts_with("### trackprep diff: PASS\n"));
        let v: Value = serde_json::from_str(&json(&d)).unwrap();
        assert_eq!(v["failed"], false);
        assert_eq!(v["counts"]["unchanged"], 2);
    }

    #[test]
    fn changes_show_old_new_and_change_with_units() {
        let (old, new) = edited();
        let d = diff(&old, &new, &Options::default()).unwrap();
        let t = table(&d);
        assert!(t.contains("removed  tangent → spiral"), "{t}");
        let line = t.lines().find(|l| l.contains("c_v_jump")).unwrap();
        assert!(line.contains("c_v_jump [1/m]"), "{line}");
        assert!(
            line.contains("-3.28084e-4  -6.56168e-4  -3.28084e-4  worse"),
            "{line}"
        );
        assert!(
            t.contains("1 changed, 0 added, 1 removed, 0 unchanged"),
            "{t}"
        );
        assert!(t.contains("FAIL: 2 failures"), "{t}");
        assert!(
            t.contains("joint 1 at s = 30.48 m: removed (tangent → spiral)"),
            "{t}"
        );
        let m = markdown(&d);
        assert!(m.starts_with("### trackprep diff: FAIL"), "{m}");
        assert!(
            m.contains("| 2 | 45.72 | changed | `c_v_left` [1/m] |"),
            "{m}"
        );
        assert!(m.contains("| **worse** |"), "{m}");
    }

    #[test]
    fn json_carries_exact_values_and_nulls() {
        let (old, new) = edited();
        let mut options = Options {
            fail_on: crate::diff::FailOn::Worse,
            ..Options::default()
        };
        options.max_jump[Q::PhiFrenet.index()] = Some(0.1);
        let d = diff(&old, &new, &options).unwrap();
        let v: Value = serde_json::from_str(&json(&d)).unwrap();
        assert_eq!(v["joints"][0]["status"], "removed");
        assert_eq!(v["joints"][0]["new"], Value::Null);
        let change = &v["joints"][1]["changes"][1];
        assert_eq!(change["column"], "c_v_jump");
        assert_eq!(change["old"].as_f64(), old.joints[1].jump(Q::CV));
        assert_eq!(change["worse"], true);
        let reasons: Vec<&str> = v["failures"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["reason"].as_str().unwrap())
            .collect();
        // Joint 2's C_V jump grew; its |φ_frenet jump| 0.114 is over 0.1.
        assert_eq!(reasons, ["worse", "max_jump"]);
        assert_eq!(v["failures"][1]["limit"], 0.1);
        assert_eq!(v["options"]["max_jump"]["phi_frenet"], 0.1);
        assert_eq!(v["failed"], true);
    }
}
