//! What a first-time user meets on the command line: standard input, `--out`
//! mistakes, files of the wrong kind, warnings, the joint summary, shell
//! completions and the man page.

use predicates::prelude::*;

use crate::util;
use util::{data, files_in, trackprep};

fn table1_csv() -> String {
    std::fs::read_to_string(data("table1.csv")).unwrap()
}

#[test]
fn a_dash_reads_a_csv_or_a_toml_table_from_standard_input() {
    let out = tempfile::tempdir().unwrap();
    trackprep()
        .args(["build", "-", "-q", "--out"])
        .arg(out.path())
        .write_stdin(table1_csv())
        .assert()
        .success();
    assert_eq!(
        files_in(out.path()),
        ["stdin.joints.csv", "stdin.nodes.csv"]
    );
    // The same nodes as the file gives.
    let from_file = tempfile::tempdir().unwrap();
    trackprep()
        .args(["build", data("table1.csv").to_str().unwrap(), "-q", "--out"])
        .arg(from_file.path())
        .assert()
        .success();
    assert_eq!(
        std::fs::read(out.path().join("stdin.nodes.csv")).unwrap(),
        std::fs::read(from_file.path().join("table1.nodes.csv")).unwrap()
    );
    // A TOML file is told from a CSV by its first line; its units apply.
    let toml = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(data("table1_us.toml")).unwrap();
    let points = data("table1_us.csv");
    let text = text.replace(
        "\"table1_us.csv\"",
        &format!("{:?}", points.to_str().unwrap()),
    );
    trackprep()
        .args(["build", "-", "--out"])
        .arg(toml.path())
        .write_stdin(text)
        .assert()
        .success()
        .stdout(predicate::str::contains("stdin: 3 segments, 76.2 m"));
    // Errors name standard input, not a file called `-`.
    trackprep()
        .args(["build", "-", "--out"])
        .arg(toml.path())
        .write_stdin("s,curvature,superelevation\n0,0,0\n10,0,x\n")
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "<standard input>:3:3: superelevation",
        ));
}

#[test]
fn out_mistakes_are_named_and_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let input = data("table1.toml");
    let input = input.to_str().unwrap();
    trackprep()
        .current_dir(dir.path())
        .args(["build", input, "--out", "-"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "must be a folder, not standard output",
        ));
    assert!(!dir.path().join("-").exists());
    std::fs::write(dir.path().join("file"), "x").unwrap();
    trackprep()
        .args(["build", input, "--out"])
        .arg(dir.path().join("file"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("exists and is not a folder"));
    trackprep()
        .args(["build", input, "--out", "/proc/nope/out"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "/proc/nope/out: cannot create the output folder",
        ));
    // A failed export does not leave the empty folder it made.
    let not_mcap = dir.path().join("broken.mcap");
    std::fs::write(&not_mcap, b"not an mcap file").unwrap();
    let out = dir.path().join("fresh");
    trackprep()
        .arg("export")
        .arg(&not_mcap)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(2);
    assert!(!out.exists(), "the failed export left {}", out.display());
    // One-file outputs take `-` for standard output.
    trackprep()
        .args(["lv", "--flange-angle", "72", "--mu", "0.5", "--out", "-"])
        .assert()
        .success()
        .stdout(predicate::str::contains("nadal_lv = 1.01529"));
    assert!(!dir.path().join("-").exists());
}

#[test]
fn files_that_are_not_track_inputs_are_named_for_what_they_are() {
    let dir = tempfile::tempdir().unwrap();
    for (name, what) in [
        ("x.json", "is a JSON file"),
        ("x.mcap", "is an MCAP file: `trackprep export`"),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, "{}").unwrap();
        trackprep()
            .arg("build")
            .arg(&path)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(what))
            .stderr(predicate::str::contains("expected a track input"));
    }
    let bad = dir.path().join("t.toml");
    std::fs::write(&bad, "[settings]\nspacing = 0.5m\n").unwrap();
    trackprep()
        .arg("build")
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "t.toml:2:14: `0.5m` is not a number: expected a number",
        ));
}

#[test]
fn cant_against_the_curve_is_a_warning_naming_the_segment() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    std::fs::write(
        &path,
        "s,curvature,superelevation\n0,0,0\n30,0.01,-0.1\n60,0.01,-0.1\n",
    )
    .unwrap();
    trackprep()
        .args(["build", "-q", "--warnings", "all"])
        .arg(&path)
        .assert()
        .success()
        .stdout("")
        .stderr(predicate::str::contains(
            "trackprep: warning: t: segment 2 (s = 30 … 60 m, curve): the cant opposes the curvature",
        ));
    // Both segments (the spiral into the curve and the curve) on one line by default.
    trackprep()
        .args(["build", "-q"])
        .arg(&path)
        .assert()
        .success()
        .stdout("")
        .stderr(predicate::str::starts_with(
            "trackprep: warning: t: the cant opposes the curvature in 2 segments",
        ));
    trackprep()
        .args([
            "build",
            "-q",
            data("table1.toml").to_str().unwrap(),
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success()
        .stderr("");
}

/// A line of `n` curves, each with a vertical curve on the straight before it.
fn long_line(n: usize) -> String {
    let mut text = String::from("s,curvature,superelevation,theta\n");
    let mut s = 0.0;
    for k in 0..n {
        let theta = if k % 2 == 0 { 0.005 } else { -0.005 };
        for (len, c, e, th) in [
            (200.0, 0.0, 0.0, 0.0),
            (200.0, 0.0, 0.0, theta),
            (80.0, 0.0, 0.0, theta),
            (300.0, 1.0 / (800.0 + 10.0 * k as f64), 0.1, theta),
            (80.0, 1.0 / (800.0 + 10.0 * k as f64), 0.1, theta),
            (100.0, 0.0, 0.0, 0.0),
        ] {
            text.push_str(&format!("{s},{c},{e},{th}\n"));
            s += len;
        }
    }
    text.push_str(&format!("{s},0,0,0\n"));
    text
}

#[test]
fn the_summary_of_a_long_line_shows_the_worst_joints_of_each_cause() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("line.csv");
    std::fs::write(&path, long_line(20)).unwrap();
    let out = trackprep().arg("build").arg(&path).assert().success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let rows = |t: &str| {
        t.lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()) && l.contains(" → "))
            .count()
    };
    // Three causes, at most 10 rows each, instead of all 119 joints.
    assert_eq!(rows(&text), 30, "{text}");
    assert!(
        text.contains("vertical changes: 39 joints, the 10 worst"),
        "{text}"
    );
    assert!(text.contains("119 joints in all"), "{text}");
    assert!(
        text.contains("note: 39 joints have a tangent on both sides"),
        "{text}"
    );
    assert!(
        text.contains("every one: --summary-joints all, or the joints file"),
        "{text}"
    );
    // `--joints`, the option's old name (smooth's `--joints` picks the joints to blend), still reads.
    for option in ["--summary-joints", "--joints"] {
        let all = trackprep()
            .args(["build", option, "all"])
            .arg(&path)
            .assert()
            .success();
        assert_eq!(
            rows(&String::from_utf8_lossy(&all.get_output().stdout)),
            119
        );
    }
    trackprep()
        .args(["build", "--summary-joints", "many"])
        .arg(&path)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "expected a count of joints or `all`",
        ));
}

#[test]
fn completions_and_man_pages_come_from_the_command_line_itself() {
    for shell in ["bash", "zsh", "fish"] {
        trackprep()
            .args(["completions", shell])
            .assert()
            .success()
            .stdout(predicate::str::contains("cant-base"));
    }
    trackprep()
        .arg("man")
        .assert()
        .success()
        .stdout(predicate::str::starts_with(".ie"))
        .stdout(predicate::str::contains(".TH trackprep 1"));
    trackprep()
        .args(["man", "build"])
        .assert()
        .success()
        .stdout(predicate::str::contains(".TH trackprep-build 1"))
        .stdout(predicate::str::contains(
            "trackprep\\-build \\- Build a track",
        ))
        // The synopsis is the command as typed.
        .stdout(predicate::str::contains(
            ".SH SYNOPSIS\n\\fBtrackprep build\\fR",
        ))
        .stdout(predicate::str::contains("cant\\-base"));
    trackprep()
        .args(["man", "nope"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("expected one of build, diff"));
}

#[test]
fn a_piped_build_shows_no_progress_bar() {
    // indicatif draws only on a terminal: a pipe gets the summary alone.
    let out = tempfile::tempdir().unwrap();
    trackprep()
        .args([
            "build",
            data("table1.toml").to_str().unwrap(),
            "--spacing",
            "0.01",
            "--out",
        ])
        .arg(out.path())
        .assert()
        .success()
        .stderr("");
}

/// The stdout of a run that must succeed.
fn stdout_of(args: &[&str]) -> String {
    let out = trackprep().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", util::stderr(&out));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_speed_option_takes_a_unit_and_a_bare_number_keeps_its_own() {
    let line = data("check/line_160.toml");
    let line = line.to_str().unwrap();
    // check: bare km/h; with a unit, the same check.
    assert_eq!(
        stdout_of(&["check", line, "--speed", "150"]),
        stdout_of(&["check", line, "--speed", "150km/h"])
    );
    assert_eq!(
        stdout_of(&["check", line, "--speed", "150", "--min-speed", "80"]),
        stdout_of(&["check", line, "--speed", "150 KM/H", "--min-speed", "80kmh"])
    );
    // 30 m/s is 108 km/h; 100 mph is 160.9344 km/h.
    assert_eq!(
        stdout_of(&["check", line, "--speed", "108"]),
        stdout_of(&["check", line, "--speed", "30m/s"])
    );
    assert!(stdout_of(&["check", line, "--speed", "100mph"]).contains("up to 160.9344 km/h"));
    trackprep()
        .args(["check", line, "--speed", "120kn"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "`kn` is not a unit of speed: expected km/h, m/s or mph",
        ));
    trackprep()
        .args(["check", line, "--speed", "300m/s"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--speed 300m/s (1080 km/h): expected a speed above 0 and up to 1000 km/h",
        ));
    // The L/V commands: bare m/s.
    let lv = [
        "lv",
        "--flange-angle",
        "72",
        "--mu",
        "0.5",
        "--climb-velocity",
    ];
    let with = |extra: &[&'static str]| -> Vec<&str> { lv.iter().chain(extra).copied().collect() };
    assert_eq!(
        stdout_of(&with(&["0.02", "--speed", "20"])),
        stdout_of(&with(&["0.02m/s", "--speed", "72km/h"]))
    );
    assert_eq!(
        stdout_of(&with(&["0.02", "--speed", "0:40:5", "--sweep"])),
        stdout_of(&with(&["0.02", "--speed", "0:144:18km/h", "--sweep"]))
    );
    let climb = [
        "climb",
        "--flange-angle",
        "72",
        "--flange-height",
        "0.0381",
        "--climb-time",
        "2",
        "--wheel-load",
        "8e4",
        "--wheel-mass",
        "600",
        "--radius",
        "150",
        "--speed",
    ];
    let with = |v: &'static str| -> Vec<&str> { climb.iter().copied().chain([v]).collect() };
    assert_eq!(stdout_of(&with("20")), stdout_of(&with("72km/h")));
    // trajectory: bare km/h; the summary says km/h whatever was given.
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let table1 = data("table1.toml");
    let run = |speed: &str, out: &std::path::Path| {
        stdout_of(&[
            "trajectory",
            table1.to_str().unwrap(),
            "--offset",
            "sin:0.01:20",
            "--speed",
            speed,
            "-o",
            out.to_str().unwrap(),
        ])
    };
    let (text_a, text_b) = (run("108", &a), run("30 m/s", &b));
    assert!(text_b.contains(", 108 km/h\n"), "{text_b}");
    assert_eq!(
        text_a.replace(a.to_str().unwrap(), ""),
        text_b.replace(b.to_str().unwrap(), "")
    );
    assert_eq!(
        std::fs::read(a.join("table1.trajectory.csv")).unwrap(),
        std::fs::read(b.join("table1.trajectory.csv")).unwrap()
    );
    // Every help line of a speed says its unit.
    for (command, option, unit) in [
        ("check", "--speed", "km/h"),
        ("check", "--min-speed", "km/h"),
        ("trajectory", "--speed", "km/h"),
        ("lv", "--speed", "m/s"),
        ("lv", "--climb-velocity", "m/s"),
        ("climb", "--speed", "m/s"),
        ("criteria", "--speed", "m/s"),
    ] {
        let help = stdout_of(&[command, "--help"]);
        let at = help.find(&format!("      {option} <")).unwrap();
        let entry: String = help[at..].lines().take(4).collect::<Vec<_>>().join(" ");
        assert!(
            entry.contains(&format!("a number in {unit} or with its unit")),
            "{command} {option}: {entry}"
        );
    }
}

#[test]
fn check_and_diff_name_their_formats_alike() {
    let (old, new) = (data("table1.toml"), data("diff/table1_larger_cant.toml"));
    let (old, new) = (old.to_str().unwrap(), new.to_str().unwrap());
    let run = |extra: &[&str]| {
        let out = trackprep()
            .args(["diff", old, new])
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{}", util::stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = run(&[]);
    assert_eq!(run(&["--format", "text"]), text);
    // `table`, diff's old name for it, is still read, and no longer listed.
    assert_eq!(run(&["--format", "table"]), text);
    for command in ["check", "diff"] {
        let help = stdout_of(&[command, "-h"]);
        assert!(
            help.contains("[possible values: text, markdown, json]"),
            "{help}"
        );
    }
}

#[test]
fn every_command_that_writes_takes_o_for_out() {
    let dir = tempfile::tempdir().unwrap();
    let table1 = data("table1.toml");
    let table1 = table1.to_str().unwrap();
    let out = dir.path().to_str().unwrap();
    stdout_of(&["build", table1, "-o", out, "-q"]);
    assert!(dir.path().join("table1.joints.csv").exists());
    stdout_of(&["smooth", table1, "--length", "10", "-o", out]);
    assert!(dir.path().join("table1.smoothed.toml").exists());
    let sweep = dir.path().join("sweep.csv");
    stdout_of(&[
        "lv",
        "--flange-angle",
        "60:80:10",
        "--mu",
        "0.5",
        "--sweep",
        "-o",
        sweep.to_str().unwrap(),
    ]);
    assert!(sweep.exists());
    for command in [
        "build",
        "convert",
        "smooth",
        "trajectory",
        "plot",
        "export",
        "lv",
        "climb",
        "criteria",
        "quality",
        "irregularities",
    ] {
        let help = stdout_of(&[command, "--help"]);
        assert!(help.contains("-o, --out <"), "{command}: {help}");
    }
}

#[test]
fn repeated_warnings_make_one_line_per_kind_and_all_lists_them() {
    // The SBB sample raises the inner rail in 38 segments (docs/import.md).
    let ifc = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ifc/real/UT_AWC_1_no_geometry.ifc");
    let dir = tempfile::tempdir().unwrap();
    let warnings = |extra: &[&str]| -> Vec<String> {
        let out = trackprep()
            .arg("build")
            .arg(&ifc)
            .arg("-o")
            .arg(dir.path())
            // One integrated curve, as before issue 29: stated placement adds
            // the file's cant jumps (tests/all/placement.rs).
            .args(["--placement", "integrated"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", util::stderr(&out));
        util::stderr(&out).lines().map(String::from).collect()
    };
    // -q keeps the warnings (a quiet CI build still hears of a wrong cant), grouped.
    let grouped = warnings(&["-q"]);
    assert_eq!(grouped.len(), 2, "{grouped:#?}");
    assert!(
        grouped[0].starts_with(
            "trackprep: warning: UT_AWC_1_no_geometry: the cant opposes the curvature in 38 segments"
        ),
        "{}",
        grouped[0]
    );
    assert!(
        grouped[0].contains(
            "the largest opposing cant: segment 10 (s = 525.795 … 589.15 m, spiral), 126 mm \
             (--warnings all lists every segment)"
        ),
        "{}",
        grouped[0]
    );
    // The one closure warning is printed as it always was.
    assert!(grouped[1].contains("#110: segment 2 (#38, station 18.11881 m) lies 4.113e-6 m"));
    let all = warnings(&["-q", "--warnings", "all"]);
    assert_eq!(all.len(), 39);
    assert_eq!(
        all.iter()
            .filter(|l| l.contains("the cant opposes the curvature (C_H"))
            .count(),
        38
    );
    assert!(warnings(&["--warnings", "none", "-q"]).is_empty());
}

#[test]
fn convert_shows_what_build_warns_about_per_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = trackprep()
        .arg("convert")
        .arg(data("import/two_alignments.xml"))
        .arg("-o")
        .arg(dir.path())
        .arg("-q")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", util::stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    // The siding's second segment starts 0.05 m from where the first ends.
    assert!(
        text.contains(
            "two_alignments.xml: warning: two_alignments.Siding: `Siding` (line 17): segment 2 \
             (line 20, station 40 m) lies 0.05000 m and 0 rad from the end of segment 1"
        ),
        "{text}"
    );
    // Lengths to the mm, no -0.0000, and one file is one file.
    assert!(text.contains("  387.08  "), "{text}");
    assert!(text.contains("#1 at 100 m: 0  "), "{text}");
    assert!(
        text.ends_with("\n1 file: 1 converted, 0 up to date, 0 failed\n"),
        "{text}"
    );
    // A looser tolerance drops it, as for build.
    let out = trackprep()
        .arg("convert")
        .arg(data("import/two_alignments.xml"))
        .arg("-o")
        .arg(dir.path())
        .args(["-q", "--closure-tolerance", "0.1"])
        .output()
        .unwrap();
    assert!(!String::from_utf8(out.stdout).unwrap().contains("warning"));
}

#[test]
fn counts_and_numbers_read_as_words_would() {
    let dir = tempfile::tempdir().unwrap();
    // One segment is `1 segment`.
    let one = util::write(
        dir.path(),
        "one.csv",
        "s,curvature,superelevation\n0,0,0\n10,0,0\n",
    );
    let text = stdout_of(&[
        "build",
        one.to_str().unwrap(),
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        text.starts_with("one: 1 segment, 10 m, 11 nodes at ≤ 1 m spacing\n"),
        "{text}"
    );
    // One joint smoothed is `1 joint smoothed`.
    let two = util::write(
        dir.path(),
        "two.csv",
        "s,curvature,superelevation\n0,0,0\n50,0.002,0\n100,0.002,0\n",
    );
    let text = stdout_of(&[
        "smooth",
        two.to_str().unwrap(),
        "--length",
        "10",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        text.contains("\n1 joint smoothed; largest offset"),
        "{text}"
    );
    // inspect says which encoding is which, and `1 message`.
    let table1 = data("table1.toml");
    stdout_of(&[
        "build",
        table1.to_str().unwrap(),
        "--format",
        "mcap",
        "-q",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    let mcap = dir.path().join("table1.mcap");
    let text = stdout_of(&["inspect", mcap.to_str().unwrap()]);
    assert!(
        text.contains(
            "79 messages  trackprep.Node (schema encoding protobuf, message encoding protobuf)"
        ),
        "{text}"
    );
    assert!(
        text.contains(
            "1 message   foxglove.SceneUpdate (schema encoding jsonschema, message encoding json)"
        ),
        "{text}"
    );
    // Inline points have no points_file, and the points are counted.
    assert!(!text.contains("points_file"), "{text}");
    assert!(text.contains("  points = 4\n"), "{text}");
    let us = data("table1_us.toml");
    stdout_of(&[
        "build",
        us.to_str().unwrap(),
        "--format",
        "mcap",
        "-q",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    let text = stdout_of(&[
        "inspect",
        dir.path().join("table1_us.mcap").to_str().unwrap(),
    ]);
    assert!(
        text.contains("  points_file = ") && text.contains("table1_us.csv\n"),
        "{text}"
    );
    // A track that starts at s = -5 is logged from there, and the metadata says so.
    let neg = util::write(
        dir.path(),
        "neg.csv",
        "s,curvature,superelevation\n-5,0,0\n10,0,0\n",
    );
    stdout_of(&[
        "build",
        neg.to_str().unwrap(),
        "--format",
        "mcap",
        "-q",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    let text = stdout_of(&["inspect", dir.path().join("neg.mcap").to_str().unwrap()]);
    assert!(text.contains("  log_time_origin_m = -5\n"), "{text}");
}

#[test]
fn messages_quote_what_they_found_and_name_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let ifc = util::write(dir.path(), "t.ifc", "this is not a STEP file\n");
    trackprep()
        .arg("build")
        .arg(&ifc)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "expected ISO-10303-21, found `this`",
        ));
    let toml = util::write(
        dir.path(),
        "t.toml",
        "[settings]\nspacng = 0.5\n[[points]]\ns = 0\ncurvature = 0\nsuperelevation = 0\n",
    );
    trackprep()
        .arg("build")
        .arg(&toml)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "t.toml:2:1: unknown key `spacng` in [settings]: expected one of `spacing`",
        ))
        .stderr(predicate::str::contains("TOML syntax").not());
}

#[test]
fn help_groups_the_commands_and_every_error_has_one_prefix() {
    let help = stdout_of(&["--help"]);
    let at = |s: &str| {
        help.find(s)
            .unwrap_or_else(|| panic!("no {s:?} in\n{help}"))
    };
    // The groups, in order, each with its commands.
    assert!(at("Build and inspect:\n  build ") < at("Analysis:\n  check "));
    assert!(at("Analysis:\n") < at("Conversion:\n  convert "));
    assert!(at("Conversion:\n") < at("Wheel-climb L/V (docs/lv.md):\n  lv "));
    assert!(help.contains("Show what a trackprep file (MCAP, Parquet, nodes.csv or joints.csv) or an IFC or LandXML alignment file holds"));
    // Every command is listed once.
    for sub in trackprep::cli::command().get_subcommands() {
        let line = format!("\n  {} ", sub.get_name());
        assert_eq!(help.matches(&line).count(), 1, "{line:?} in\n{help}");
    }
    // A default is said once.
    let climb = stdout_of(&["climb", "-h"]);
    assert!(
        climb.contains("(rotation of the rail about −X1) [default: 0]"),
        "{climb}"
    );
    // clap's refusals carry trackprep's prefix, as trackprep's own errors do.
    for args in [
        &["bild"][..],
        &["build"],
        &["build", "x.csv", "--spacing", "-1"],
        &["diff", "a", "b", "--format", "yaml"],
    ] {
        let out = trackprep().args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = util::stderr(&out);
        assert!(err.starts_with("trackprep: error: "), "{args:?}: {err}");
    }
    trackprep()
        .args(["build", "missing.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with("trackprep: error: "));
}
