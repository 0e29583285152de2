//! End-to-end tests of `trackprep diff`: Table 1 against edited versions of it, the gates, the formats and bad input.
//!
//! The variants are in data/diff/: a longer and a shorter spiral, a larger and a
//! smaller cant, an added point in the tangent.

use crate::util::{self, trackprep};
use predicates::prelude::*;
use std::path::{Path, PathBuf};

/// A file shipped in `data/`, as a command-line argument.
fn data(name: &str) -> String {
    util::data(name).to_string_lossy().into_owned()
}

fn table1() -> String {
    data("table1.toml")
}

fn variant(name: &str) -> String {
    data(&format!("diff/table1_{name}.toml"))
}

fn diff(old: &str, new: &str, options: &[&str]) -> assert_cmd::assert::Assert {
    trackprep()
        .arg("diff")
        .arg(old)
        .arg(new)
        .args(options)
        .assert()
}

/// Builds Table 1 into `dir` and returns the paths of its node file and report.
fn build_table1(dir: &Path) -> (PathBuf, PathBuf) {
    trackprep()
        .args(["build", &table1(), "--quiet", "--out"])
        .arg(dir)
        .assert()
        .success();
    (dir.join("table1.nodes.csv"), dir.join("table1.joints.csv"))
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn identical_inputs_exit_0_and_say_no_changes() {
    diff(&table1(), &table1(), &[])
        .code(0)
        .stdout(predicate::str::contains(
            "no changes: 2 joints matched, every value within tolerance",
        ))
        .stdout(predicate::str::contains("PASS"));
    // The same track as a TOML file and as a bare CSV segment table.
    diff(&table1(), &data("table1.csv"), &[])
        .code(0)
        .stdout(predicate::str::contains("no changes"));
}

#[test]
fn a_written_report_equals_its_track_input_to_the_last_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (_, joints) = build_table1(dir.path());
    diff(&table1(), path(&joints), &["--atol", "0", "--rtol", "0"])
        .code(0)
        .stdout(predicate::str::contains("(joints report, 2 joints)"))
        .stdout(predicate::str::contains("no changes"));
}

#[test]
fn a_longer_spiral_changes_joint_1_and_moves_joint_2() {
    diff(&table1(), &variant("longer_spiral"), &[])
        .code(1)
        .stdout(predicate::str::is_match(r"1\s+30\.48\s+changed\s+c_v_right \[1/m\]\s+3\.28084e-4\s+1\.64042e-4\s+-1\.64042e-4").unwrap())
        .stdout(predicate::str::is_match(r"2\s+45\.72\s+removed\s+spiral → curve").unwrap())
        .stdout(predicate::str::is_match(r"2\s+60\.96\s+added\s+spiral → curve").unwrap())
        .stdout(predicate::str::contains("1 changed, 1 added, 1 removed, 0 unchanged"))
        .stdout(predicate::str::contains("FAIL: 3 failures"));

    // Every jump at joint 1 shrinks, and the moved joint is not a matched joint:
    // nothing is worse. The more negative balance_speed_frenet_right (no speed
    // balances, before or after) is shown but is not a fall.
    diff(
        &table1(),
        &variant("longer_spiral"),
        &["--fail-on", "worse"],
    )
    .code(0)
    .stdout(predicate::str::contains("balance_speed_frenet_right"))
    .stdout(
        // No row is marked worse.
        predicate::str::is_match(r"(?m)\sworse$").unwrap().not(),
    )
    .stdout(predicate::str::contains("PASS: no failing change"));
    // With an s tolerance wider than the move, joint 2 is matched and changed instead.
    diff(&table1(), &variant("longer_spiral"), &["--s-tol", "20"])
        .code(1)
        .stdout(predicate::str::contains("2 changed, 0 added, 0 removed"));
}

#[test]
fn fail_on_worse_fails_when_a_jump_magnitude_grows() {
    diff(
        &table1(),
        &variant("shorter_spiral"),
        &["--fail-on", "worse"],
    )
    .code(1)
    .stdout(predicate::str::contains(
        "joint 1 at s = 30.48 m: |c_v_jump| grew from 3.28084e-4 to 6.56168e-4 1/m",
    ))
    .stdout(predicate::str::contains("FAIL: 5 failures"))
    .stdout(predicate::str::contains(
        "|c_h_rate_jump| grew from 1.87664e-4 to 3.75328e-4 1/m²",
    ));
    // The same change the other way round makes every jump smaller.
    diff(
        &variant("shorter_spiral"),
        &table1(),
        &["--fail-on", "worse"],
    )
    .code(0);
    // Per-quantity tolerances wide enough for the growth let it pass.
    diff(
        &table1(),
        &variant("shorter_spiral"),
        &[
            "--fail-on",
            "worse",
            "--tol",
            "c_v=1e-3",
            "--tol",
            "kappa=1e-3",
            "--tol",
            "tau_linear=1e-2",
            "--tol",
            "c_h_rate=1e-3",
            "--tol",
            "phi_linear_rate=1e-2",
        ],
    )
    .code(0);
}

#[test]
fn fail_on_worse_fails_when_a_balance_speed_falls() {
    diff(&table1(), &variant("smaller_cant"), &["--fail-on", "worse"])
        .code(1)
        .stdout(predicate::str::contains(
            "joint 2 at s = 45.72 m: balance_speed_track_right fell from 9.33552 to 6.60041 m/s",
        ))
        .stdout(predicate::str::contains("grew").not());
    // A larger cant raises the balance speeds, but the torsion of the linear bank angle jumps harder.
    diff(&table1(), &variant("larger_cant"), &["--fail-on", "worse"])
        .code(1)
        .stdout(predicate::str::contains("fell").not())
        .stdout(predicate::str::contains(
            "joint 2 at s = 45.72 m: |tau_linear_jump| grew",
        ));
    diff(&table1(), &variant("larger_cant"), &[])
        .code(1)
        .stdout(
            predicate::str::is_match(r"phi_linear_right \[rad\]\s+0\.0254027\s+0\.0508219")
                .unwrap(),
        );
}

#[test]
fn an_added_joint_is_matched_by_position_not_by_index() {
    diff(&table1(), &variant("added_joint"), &[])
        .code(1)
        .stdout(predicate::str::is_match(r"1\s+15\.24\s+added\s+tangent → tangent").unwrap())
        .stdout(predicate::str::contains(
            "0 changed, 1 added, 0 removed, 2 unchanged",
        ))
        .stdout(predicate::str::contains(
            "joint 1 at s = 15.24 m: added (tangent → tangent)",
        ));
    // A joint with no jump is not worse, and the renumbered joints are unchanged.
    diff(&table1(), &variant("added_joint"), &["--fail-on", "worse"]).code(0);
    diff(&table1(), &variant("added_joint"), &["--fail-on", "none"]).code(0);
}

#[test]
fn max_jump_fails_on_table1_whatever_the_old_report_says() {
    for fail_on in ["any", "worse", "none"] {
        diff(
            &table1(),
            &table1(),
            &["--fail-on", fail_on, "--max-jump", "phi_frenet=0.2"],
        )
        .code(1)
        .stdout(predicate::str::contains("no changes"))
        .stdout(predicate::str::contains(
            "joint 1 at s = 30.48 m: |phi_frenet_jump| = 1.5708 rad exceeds --max-jump phi_frenet=0.2",
        ));
    }
    diff(&table1(), &table1(), &["--max-jump", "phi_frenet=1.6"]).code(0);
    // |C_V jump| is 3.28e-4 1/m at both joints, over 1e-4. The Frenet balance
    // speed jumps by 19.7 m/s at joint 2; at joint 1 it is undefined (the tangent
    // side has none), and an undefined jump is not bounded.
    diff(
        &table1(),
        &table1(),
        &[
            "--max-jump",
            "c_v=1e-4",
            "--max-jump",
            "balance_speed_frenet=0",
        ],
    )
    .code(1)
    .stdout(predicate::str::contains("FAIL: 3 failures"))
    .stdout(predicate::str::contains(
        "joint 2 at s = 45.72 m: |balance_speed_frenet_jump| = 19.7074 m/s exceeds",
    ))
    .stdout(predicate::str::contains("joint 1 at s = 30.48 m: |balance_speed_frenet_jump|").not());
}

#[test]
fn markdown_is_a_review_comment_with_a_table() {
    diff(
        &table1(),
        &variant("shorter_spiral"),
        &["--fail-on", "worse", "--format", "markdown"],
    )
    .code(1)
    .stdout(predicate::str::starts_with("### trackprep diff: FAIL\n"))
    .stdout(predicate::str::contains(
        "| joint | s [m] | status | value | old | new | change | |\n|---:|",
    ))
    .stdout(predicate::str::contains(
        "|  |  |  | `c_v_jump` [1/m] | 3.28084e-4 | 6.56168e-4 | +3.28084e-4 | **worse** |",
    ))
    .stdout(predicate::str::contains(
        "- joint 1 at s = 30.48 m: |c_v_jump| grew",
    ));
}

#[test]
fn json_is_one_object_with_exact_values() {
    let out = diff(
        &table1(),
        &variant("longer_spiral"),
        &["--format", "json", "--fail-on", "worse"],
    )
    .code(0)
    .get_output()
    .stdout
    .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["failed"], false);
    assert_eq!(v["options"]["fail_on"], "worse");
    assert_eq!(v["counts"]["changed"], 1);
    assert_eq!(v["counts"]["added"], 1);
    assert_eq!(v["counts"]["removed"], 1);
    let joints = v["joints"].as_array().unwrap();
    let statuses: Vec<&str> = joints
        .iter()
        .map(|j| j["status"].as_str().unwrap())
        .collect();
    assert_eq!(statuses, ["changed", "removed", "added"]);
    let c_v = joints[0]["changes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["column"] == "c_v_jump")
        .unwrap();
    // C_V = θ / L: 0.005 over 15.24 m, then over 30.48 m.
    assert!((c_v["old"].as_f64().unwrap() - 0.005 / 15.24).abs() < 1e-15);
    assert!((c_v["new"].as_f64().unwrap() - 0.005 / 30.48).abs() < 1e-15);
    assert_eq!(c_v["worse"], false);
    assert_eq!(joints[2]["new"]["s"], 60.96);
    assert_eq!(joints[2]["old"], serde_json::Value::Null);
}

#[test]
fn a_node_file_is_refused_with_exit_2_naming_the_report_to_give() {
    let dir = tempfile::tempdir().unwrap();
    let (nodes, joints) = build_table1(dir.path());
    diff(path(&joints), path(&nodes), &[])
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(format!(
            "{}:1:1: this is a node file",
            nodes.display()
        )))
        .stderr(predicate::str::contains(format!(
            "give {}",
            joints.display()
        )));
}

#[test]
fn different_column_sets_are_an_error_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let (_, joints) = build_table1(dir.path());
    // The report without one quantity, balance_speed_track.
    let text = std::fs::read_to_string(&joints).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let keep: Vec<bool> = header
        .iter()
        .map(|h| !h.starts_with("balance_speed_track_"))
        .collect();
    assert_eq!(keep.iter().filter(|k| !**k).count(), 3);
    let fewer: String = text
        .lines()
        .map(|l| {
            let f: Vec<&str> = l
                .split(',')
                .zip(&keep)
                .filter_map(|(f, k)| k.then_some(f))
                .collect();
            format!("{}\n", f.join(","))
        })
        .collect();
    let fewer_path = dir.path().join("fewer.joints.csv");
    std::fs::write(&fewer_path, fewer).unwrap();
    diff(path(&joints), path(&fewer_path), &[])
        .code(2)
        .stderr(predicate::str::contains(format!(
        "{}:1: different column sets: it lacks the columns balance_speed_track_left/_right/_jump",
        fewer_path.display()
    )));
    diff(&table1(), path(&fewer_path), &[])
        .code(2)
        .stderr(predicate::str::contains("different column sets"));
}

#[test]
fn empty_files_and_bad_numbers_are_errors_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    diff(path(&empty), &table1(), &[])
        .code(2)
        .stderr(predicate::str::contains(format!(
            "{}:1:1: empty file: expected a joints report",
            empty.display()
        )));

    let (_, joints) = build_table1(dir.path());
    let text = std::fs::read_to_string(&joints).unwrap();
    // Joint 2 (line 3): its phi_frenet_jump, column 4 + 3·3 + 3 = 16.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut fields: Vec<&str> = lines[2].split(',').collect();
    fields[15] = "0.11x";
    lines[2] = fields.join(",");
    let bad = dir.path().join("bad.joints.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    diff(path(&joints), path(&bad), &[])
        .code(2)
        .stderr(predicate::str::contains(format!(
            "{}:3:16: phi_frenet_jump: `0.11x` is not a number",
            bad.display()
        )));
}

#[test]
fn bad_options_and_missing_files_exit_2() {
    diff(&table1(), &table1(), &["--max-jump", "phi=0.2"])
        .code(2)
        .stderr(predicate::str::contains("`phi` is not a report quantity"));
    diff(&table1(), &table1(), &["--atol", "-1"]).code(2);
    diff(&table1(), "no/such/file.csv", &[])
        .code(2)
        .stderr(predicate::str::contains("no/such/file.csv"));
}

#[test]
fn mcap_reports_diff_like_their_csv_reports() {
    let dir = tempfile::tempdir().unwrap();
    trackprep()
        .args([
            "build",
            &table1(),
            "--format",
            "csv,mcap",
            "--quiet",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let mcap = dir.path().join("table1.mcap");
    let csv = dir.path().join("table1.joints.csv");
    diff(path(&mcap), path(&csv), &["--atol", "0", "--rtol", "0"])
        .code(0)
        .stdout(predicate::str::contains("no changes"));
    diff(
        path(&mcap),
        &variant("shorter_spiral"),
        &["--fail-on", "worse"],
    )
    .code(1);
    let truncated = dir.path().join("cut.mcap");
    let bytes = std::fs::read(&mcap).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).unwrap();
    diff(path(&truncated), path(&csv), &[])
        .code(2)
        .stderr(predicate::str::contains("not a readable MCAP file"));
}

/// A generated main line's report, and the same report edited (a value
/// changed, a joint removed): the new report as written and with its
/// joints shuffled, each named `new.joints.csv` in its own folder.
fn sorted_and_shuffled(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let table = trackprep::synthetic::to_csv(&trackprep::synthetic::main_line(30_000.0, 5));
    let table = util::write(dir, "line.csv", &table);
    trackprep()
        .args(["build", path(&table), "--quiet", "--out", path(dir)])
        .assert()
        .success();
    let old = dir.join("line.joints.csv");
    let text = util::read(&old);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    assert!(lines.len() > 40, "{} joints", lines.len() - 1);
    let mut fields: Vec<String> = lines[10].split(',').map(str::to_string).collect();
    fields[5] = format!("{}", fields[5].parse::<f64>().unwrap() + 1e-3);
    lines[10] = fields.join(",");
    lines.remove(20);
    let (sorted, shuffled) = (dir.join("sorted"), dir.join("shuffled"));
    std::fs::create_dir_all(&sorted).unwrap();
    std::fs::create_dir_all(&shuffled).unwrap();
    let sorted = util::write(&sorted, "new.joints.csv", &(lines.join("\n") + "\n"));
    // Reversed in blocks of three: out of order, but every joint once.
    let mut rows: Vec<String> = lines[1..].to_vec();
    rows.reverse();
    for block in rows.chunks_mut(3) {
        block.reverse();
    }
    let text = std::iter::once(lines[0].clone())
        .chain(rows)
        .collect::<Vec<_>>()
        .join("\n");
    let shuffled = util::write(&shuffled, "new.joints.csv", &(text + "\n"));
    (old, sorted, shuffled)
}

#[test]
fn reports_out_of_order_are_sorted_with_a_note_and_compare_as_the_merge_does() {
    let dir = tempfile::tempdir().unwrap();
    let (old, sorted, shuffled) = sorted_and_shuffled(dir.path());
    for format in ["text", "markdown", "json"] {
        let run = |new: &Path| {
            let out = util::trackprep_process()
                .current_dir(new.parent().unwrap())
                .args(["diff", path(&old), "new.joints.csv", "--format", format])
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(1), "{}", util::stderr(&out));
            let stderr = util::stderr(&out);
            (String::from_utf8(out.stdout).unwrap(), stderr)
        };
        let (merged, quiet) = run(&sorted);
        let (indexed, note) = run(&shuffled);
        assert_eq!(merged, indexed, "{format}");
        assert!(merged.contains("removed"), "{merged}");
        assert_eq!(quiet, "", "{format}");
        assert!(
            note.starts_with("trackprep: note: new.joints.csv: the joints are not in increasing s")
                && note.contains("both reports were read whole and sorted by s"),
            "{note}"
        );
    }
    // A report against the table it was built from: the file read line by
    // line, the track's joints made one by one.
    diff(path(&old), path(&dir.path().join("line.csv")), &[])
        .code(0)
        .stdout(predicate::str::contains("no changes"));
}

#[test]
fn a_joint_twice_in_a_report_out_of_order_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (old, _, shuffled) = sorted_and_shuffled(dir.path());
    // The first joint again at the end, away from its neighbours.
    let mut text = util::read(&shuffled);
    let first = text.lines().nth(1).unwrap().to_string();
    text.push_str(&first);
    text.push('\n');
    let twice = util::write(dir.path(), "twice.joints.csv", &text);
    diff(path(&old), path(&twice), &[])
        .code(2)
        .stderr(predicate::str::contains("expected each joint once"));
}
