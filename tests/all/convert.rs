//! `trackprep convert`: end-to-end runs on a folder of mixed survey files, and
//! the accuracy of the sampled fit on synthetic surveys with noise.

use crate::util::trackprep;
use predicates::prelude::*;
use std::path::Path;
use std::time::{Duration, SystemTime};
use trackprep::convert::sampled::{fit, FitOptions};
use trackprep::input::{read_track, SettingsOverride, TablePoint};
use trackprep::synthetic::{table_at, SURVEY_NOISE as NOISE};

/// A survey of `table` sampled every `ds` metres over its length, with the
/// synthetic noise × `scale`.
fn survey(table: &[TablePoint], ds: f64, scale: f64, seed: u64) -> Vec<TablePoint> {
    let end = table.last().unwrap().s;
    trackprep::synthetic::survey(table, (end / ds).floor() as usize + 1, ds, 0.0, scale, seed)
}

/// The survey as CSV text with the given header and per-row formatter.
fn survey_csv(samples: &[TablePoint], header: &str, row: impl Fn(&TablePoint) -> String) -> String {
    let mut text = format!("{header}\n");
    for p in samples {
        text.push_str(&row(p));
        text.push('\n');
    }
    text
}

/// Largest breakpoint error [m] and largest relative error of curve curvatures of one fit.
struct Accuracy {
    breakpoint: f64,
    /// Sum of squared breakpoint errors [m²].
    squares: f64,
    curvature: f64,
    breakpoints: usize,
}

/// Checks a fitted table against the true one: same number of points, each
/// within the returned distance; each curve's fitted curvature at its middle.
fn accuracy(truth: &[TablePoint], fitted: &[TablePoint]) -> Accuracy {
    assert_eq!(
        fitted.len(),
        truth.len(),
        "breakpoints: fitted {:?}\ntrue {:?}",
        fitted.iter().map(|p| p.s).collect::<Vec<_>>(),
        truth.iter().map(|p| p.s).collect::<Vec<_>>()
    );
    let mut acc = Accuracy {
        breakpoint: 0.0,
        squares: 0.0,
        curvature: 0.0,
        breakpoints: truth.len() - 2,
    };
    // The survey ends at its last sample, not at the table's end: interior points only.
    for (t, f) in truth.iter().zip(fitted).skip(1).take(truth.len() - 2) {
        acc.breakpoint = acc.breakpoint.max((t.s - f.s).abs());
        acc.squares += (t.s - f.s) * (t.s - f.s);
    }
    for pair in truth.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if a.curvature != 0.0 && a.curvature == b.curvature {
            let mid = (a.s + b.s) / 2.0;
            let c = table_at(fitted, mid)[0];
            acc.curvature = acc.curvature.max(((c - a.curvature) / a.curvature).abs());
        }
    }
    acc
}

#[test]
fn sampled_fit_recovers_change_points_and_curvatures_of_synthetic_main_lines() {
    let mut worst = Accuracy {
        breakpoint: 0.0,
        squares: 0.0,
        curvature: 0.0,
        breakpoints: 0,
    };
    for seed in 1..=8u64 {
        let truth = trackprep::synthetic::main_line(8000.0, seed);
        let samples = survey(&truth, 1.0, 1.0, seed);
        let result = fit(Path::new("survey.csv"), &samples, &FitOptions::default()).unwrap();
        let acc = accuracy(&truth, &result.points);
        // The fitted table's kinds follow the true ones: tangents exactly 0, curves exactly constant.
        for (t, f) in truth.windows(2).zip(result.points.windows(2)) {
            let kind = |p: &[TablePoint]| {
                (
                    p[0].curvature == 0.0 && p[1].curvature == 0.0,
                    p[0].curvature == p[1].curvature,
                )
            };
            assert_eq!(kind(t), kind(f), "seed {seed} at s = {}", t[0].s);
        }
        // Residuals are the noise: the fit leaves no structure behind.
        for (r, sigma) in result.residuals.iter().zip(NOISE) {
            assert!(r.rms < 1.05 * sigma && r.rms > 0.95 * sigma, "{r:?}");
            assert!((r.noise / sigma - 1.0).abs() < 0.1, "{r:?}");
        }
        worst.breakpoint = worst.breakpoint.max(acc.breakpoint);
        worst.curvature = worst.curvature.max(acc.curvature);
        worst.breakpoints += acc.breakpoints;
        worst.squares += acc.squares;
    }
    println!(
        "sampled fit, 8 synthetic 8 km main lines at 1 m, noise σ = {NOISE:?}: {} change points, \
         rms error {:.2} m, largest {:.2} m; curve curvatures within {:.2} %",
        worst.breakpoints,
        (worst.squares / worst.breakpoints as f64).sqrt(),
        worst.breakpoint,
        100.0 * worst.curvature
    );
    assert!(worst.breakpoint < 3.0, "{}", worst.breakpoint);
    assert!(worst.curvature < 0.02, "{}", worst.curvature);
}

#[test]
fn sampled_fit_is_exact_without_noise() {
    let truth = trackprep::synthetic::main_line(5000.0, 3);
    let samples = survey(&truth, 0.5, 0.0, 3);
    let result = fit(Path::new("survey.csv"), &samples, &FitOptions::default()).unwrap();
    let acc = accuracy(&truth, &result.points);
    println!(
        "noise-free survey at 0.5 m: {} change points within {:.1e} m, curvatures within {:.1e}",
        acc.breakpoints, acc.breakpoint, acc.curvature
    );
    assert!(acc.breakpoint < 0.01, "{}", acc.breakpoint);
    assert!(acc.curvature < 1e-6, "{}", acc.curvature);
}

/// Table 1 (SPEC section 1) followed by a curve, in SI.
const SI_TABLE: &str = "s,curvature,superelevation,theta\n0,0,0,0\n30.48,0,0,0\n45.72,0.00286,0.0381,0\n76.2,0.00286,0.0381,0\n";

/// The same track in the us layout (stations of 100 ft, chord degree, inches).
const US_TABLE: &str = "station,degree,superelevation\n0+00,0,0\n1+00,0,0\n1+50,4.996216327884568,1.5\n2+50,4.996216327884568,1.5\n";

/// A right-hand curve in the metric layout.
const METRIC_TABLE: &str = "# a right-hand curve\nChainage,Radius,Cant,Gradient\n0+000,0,0,0\n0+300,0,0,2\n0+400,-800,120,2\n0+900,-800,120,2\n1+000,0,0,0\n";

/// The mapping file of the sampled survey.
const MAPPING: &str = "kind = \"sampled\"\ndelimiter = \";\"\n[columns]\ns = \"Dist\"\ncurvature = \"Curv\"\nsuperelevation = \"XLevel\"\ngrade = \"Grade\"\n[units]\nsuperelevation = \"mm\"\ngrade = \"percent\"\n";

/// A folder of good tables in three layouts, a sampled survey (by the mapping file) and broken files.
fn survey_folder() -> (tempfile::TempDir, Vec<TablePoint>) {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("surveys");
    std::fs::create_dir(&src).unwrap();
    let write = |name: &str, text: &[u8]| std::fs::write(src.join(name), text).unwrap();
    write("si.csv", SI_TABLE.as_bytes());
    write("us.csv", US_TABLE.as_bytes());
    write("metric.csv", METRIC_TABLE.as_bytes());
    write("layout.toml", MAPPING.as_bytes());
    let truth = trackprep::synthetic::main_line(3000.0, 11);
    let samples = survey(&truth, 1.0, 1.0, 11);
    let text = survey_csv(&samples, "Dist;Curv;XLevel;Grade;Speed", |p| {
        format!(
            "{};{};{};{};80",
            p.s,
            p.curvature,
            p.superelevation * 1000.0,
            p.theta.tan() * 100.0
        )
    });
    write("survey.csv", text.as_bytes());
    write(
        "bad_number.csv",
        b"s,curvature,superelevation\n0,0,0\n10,abc,0\n",
    );
    write("missing_column.csv", b"s,curvature\n0,0\n10,0\n");
    write("empty.csv", b"");
    write(
        "garbage.csv",
        &[0x89, 0xff, 0x00, 0x13, 0xfe, 0x42, 0x00, 0xc3],
    );
    (dir, truth)
}

fn convert(dir: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    trackprep()
        .current_dir(dir)
        .args([
            "convert",
            "surveys",
            "--out",
            "out",
            "--layout",
            "surveys/layout.toml",
        ])
        .args(extra)
        .assert()
}

fn outputs(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn mtime(path: &Path) -> SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

#[test]
fn a_mixed_folder_converts_the_good_files_and_lists_the_broken_ones() {
    let (dir, truth) = survey_folder();
    let assert = convert(dir.path(), &["--jobs", "2"])
        .code(1)
        .stderr(predicate::str::contains(
            "surveys/bad_number.csv:3:2: curvature: `abc` is not a number",
        ))
        .stderr(predicate::str::contains(
            "surveys/missing_column.csv:1:3: missing column `superelevation`",
        ))
        .stderr(predicate::str::contains(
            "surveys/empty.csv:1:1: empty file",
        ))
        .stderr(predicate::str::contains(
            "surveys/garbage.csv:1:1: not UTF-8",
        ))
        .stdout(predicate::str::contains(
            "8 files: 4 converted, 0 up to date, 4 failed",
        ));
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    let row = |name: &str| {
        stdout
            .lines()
            .find(|l| l.starts_with(&format!("surveys/{name}")))
            .unwrap_or_else(|| panic!("no row for {name} in\n{stdout}"))
            .to_string()
    };
    assert!(row("si.csv").contains("table (si)") && row("si.csv").contains("converted"));
    assert!(row("us.csv").contains("table (us)"));
    assert!(row("metric.csv").contains("table (metric)"));
    assert!(row("survey.csv").contains("sampled (mapping)"));
    assert!(row("empty.csv").contains("FAILED"));
    // To the mm, as build shows stations: 30.48, not 30.5.
    assert!(row("si.csv").contains("#1 at 30.48 m"), "{}", row("si.csv"));
    assert!(row("si.csv").contains("  76.2  "), "{}", row("si.csv"));
    assert!(
        stdout.contains("surveys/survey.csv: fit of ")
            && stdout.contains(" samples: curvature rms"),
        "{stdout}"
    );

    // Outputs of the good files only; no temporary left behind.
    let mut expected = Vec::new();
    for name in ["metric", "si", "survey", "us"] {
        for suffix in ["joints.csv", "nodes.csv", "table.csv"] {
            expected.push(format!("{name}.{suffix}"));
        }
    }
    assert_eq!(outputs(dir.path()), expected);

    // The good files' outputs are those of `build` on the same table.
    let alone = tempfile::tempdir().unwrap();
    trackprep()
        .arg("build")
        .arg(dir.path().join("surveys/si.csv"))
        .arg("--out")
        .arg(alone.path())
        .assert()
        .success();
    for f in ["si.nodes.csv", "si.joints.csv"] {
        assert_eq!(
            std::fs::read(dir.path().join("out").join(f)).unwrap(),
            std::fs::read(alone.path().join(f)).unwrap(),
            "{f}"
        );
    }
    // The us layout is the same track as the SI one: same nodes to rounding.
    let read = |f: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(dir.path().join("out").join(f))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| {
                l.split(',')
                    .take(24)
                    .map(|x| x.parse().unwrap_or(0.0))
                    .collect()
            })
            .collect()
    };
    let (si, us) = (read("si.nodes.csv"), read("us.nodes.csv"));
    assert_eq!(si.len(), us.len());
    for (a, b) in si.iter().zip(&us) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-9 * (1.0 + x.abs()), "{a:?} vs {b:?}");
        }
    }
    // The metric table: chainage km+m, radius in m (right-hand: negative curvature), cant in mm, gradient ‰.
    let metric = read_track(
        &dir.path().join("out/metric.table.csv"),
        &SettingsOverride::default(),
    )
    .unwrap();
    let p = metric.rows[2].point().unwrap();
    assert_eq!(
        (p.s, p.curvature, p.superelevation),
        (400.0, -1.0 / 800.0, 0.12)
    );
    assert_eq!(p.theta, 0.002f64.atan());
    // The fitted table reads back with `build`, breakpoints within a few metres of the truth.
    let fitted = read_track(
        &dir.path().join("out/survey.table.csv"),
        &SettingsOverride::default(),
    )
    .unwrap();
    let fitted: Vec<TablePoint> = fitted.rows.iter().map(|r| r.point().unwrap()).collect();
    let acc = accuracy(&truth, &fitted);
    assert!(
        acc.breakpoint < 3.0 && acc.curvature < 0.02,
        "{} m, {}",
        acc.breakpoint,
        acc.curvature
    );
    let table = std::fs::read_to_string(dir.path().join("out/survey.table.csv")).unwrap();
    assert!(table.contains("# residual curvature: rms"), "{table}");
}

#[test]
fn a_rerun_skips_up_to_date_files_unless_forced() {
    let (dir, _) = survey_folder();
    convert(dir.path(), &[]).code(1);
    let nodes = dir.path().join("out/si.nodes.csv");
    let before = mtime(&nodes);
    convert(dir.path(), &[])
        .code(1)
        .stdout(predicate::str::contains(
            "8 files: 0 converted, 4 up to date, 4 failed",
        ));
    assert_eq!(mtime(&nodes), before);

    // A source edited after its outputs is converted again, and only it.
    let table = std::fs::File::options()
        .write(true)
        .open(dir.path().join("out/metric.table.csv"))
        .unwrap();
    table
        .set_modified(mtime(&dir.path().join("surveys/metric.csv")) - Duration::from_secs(5))
        .unwrap();
    drop(table);
    convert(dir.path(), &[])
        .code(1)
        .stdout(predicate::str::contains(
            "8 files: 1 converted, 3 up to date, 4 failed",
        ));
    assert_eq!(mtime(&nodes), before);

    // A missing output makes the file out of date.
    std::fs::remove_file(dir.path().join("out/us.joints.csv")).unwrap();
    convert(dir.path(), &[])
        .code(1)
        .stdout(predicate::str::contains(
            "8 files: 1 converted, 3 up to date, 4 failed",
        ));
    convert(dir.path(), &["--force"])
        .code(1)
        .stdout(predicate::str::contains(
            "8 files: 4 converted, 0 up to date, 4 failed",
        ));
    assert!(mtime(&nodes) >= before);
}

#[test]
fn all_good_files_exit_0_and_globs_select_files() {
    let (dir, _) = survey_folder();
    trackprep()
        .current_dir(dir.path())
        .args([
            "convert",
            "surveys/[su][is].csv",
            "surveys/metric.csv",
            "--out",
            "out",
            "--jobs",
            "1",
            "--format",
            "csv,mcap",
        ])
        .assert()
        .code(0)
        .stdout(predicate::str::contains("3 files: 3 converted"));
    let names = outputs(dir.path());
    assert!(names.contains(&"metric.mcap".to_string()), "{names:?}");
    assert!(names.contains(&"us.table.csv".to_string()), "{names:?}");
}

#[test]
fn same_output_names_and_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["a", "b"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
        std::fs::write(dir.path().join(sub).join("x.csv"), SI_TABLE).unwrap();
    }
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "a", "b", "--out", "out"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "b/x.csv: its outputs `x.*` would overwrite those of a/x.csv",
        ));
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "nowhere", "--out", "out"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "`nowhere`: no such file or folder",
        ));
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "a", "--out", "out", "--jobs", "0"])
        .assert()
        .code(2);
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "a/*.toml", "--out", "out"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("matches no survey file"));
    std::fs::write(dir.path().join("map.toml"), "[columns]\ns = \"S\"\n").unwrap();
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "a", "--out", "out", "--layout", "map.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("map.toml:"));
}

#[test]
fn sampled_flag_fits_si_surveys() {
    let dir = tempfile::tempdir().unwrap();
    let truth = trackprep::synthetic::main_line(2000.0, 5);
    let samples = survey(&truth, 0.5, 1.0, 5);
    let text = survey_csv(&samples, "s,curvature,superelevation,grade", |p| {
        format!(
            "{},{},{},{}",
            p.s,
            p.curvature,
            p.superelevation,
            p.theta.tan()
        )
    });
    std::fs::write(dir.path().join("car.csv"), text).unwrap();
    trackprep()
        .current_dir(dir.path())
        .args(["convert", "car.csv", "--out", "out", "--sampled", "--quiet"])
        .assert()
        .code(0)
        .stdout(predicate::str::contains("sampled (si)"))
        .stderr(predicate::str::is_empty());
    let fitted = read_track(
        &dir.path().join("out/car.table.csv"),
        &SettingsOverride::default(),
    )
    .unwrap();
    let fitted: Vec<TablePoint> = fitted.rows.iter().map(|r| r.point().unwrap()).collect();
    let acc = accuracy(&truth, &fitted);
    assert!(acc.breakpoint < 3.0 && acc.curvature < 0.02);
}

/// `--dataset` partitions the Parquet outputs; it needs the parquet format,
/// and a missing partition makes its file out of date.
#[test]
fn the_dataset_needs_parquet_and_counts_for_up_to_date() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let surveys = crate::util::data("surveys");
    trackprep()
        .arg("convert")
        .arg(&surveys)
        .args(["--dataset", "-q", "-o"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--dataset partitions the Parquet outputs: it needs --format parquet",
        ));
    assert!(!out.exists(), "a refused batch writes nothing");
    let convert = || {
        trackprep()
            .arg("convert")
            .arg(&surveys)
            .args(["--format", "parquet", "--dataset", "-q", "-o"])
            .arg(&out)
            .assert()
            .success()
    };
    convert().stdout(predicate::str::contains("3 files: 3 converted"));
    for table in ["nodes", "joints"] {
        for name in ["metric", "si", "us"] {
            let part = out.join(table).join(format!("line={name}/part-0.parquet"));
            assert_eq!(
                std::fs::read(&part).unwrap(),
                std::fs::read(out.join(format!("{name}.{table}.parquet"))).unwrap(),
                "{}",
                part.display()
            );
        }
        assert!(crate::util::temporaries(&out.join(table).join("line=si")).is_empty());
    }
    convert().stdout(predicate::str::contains(
        "3 files: 0 converted, 3 up to date",
    ));
    std::fs::remove_file(out.join("joints/line=si/part-0.parquet")).unwrap();
    convert().stdout(predicate::str::contains(
        "3 files: 1 converted, 2 up to date",
    ));
    assert!(out.join("joints/line=si/part-0.parquet").is_file());
}

/// The generated network files of the convert benchmark (IFC and LandXML)
/// read without warnings and build the track of the table they come from.
#[test]
fn generated_alignment_files_build_their_table() {
    use trackprep::synthetic::{main_line, network};
    let dir = tempfile::tempdir().unwrap();
    let table = network::flat(&main_line(6000.0, 5));
    let csv = dir.path().join("t.csv");
    std::fs::write(&csv, trackprep::synthetic::to_csv(&table)).unwrap();
    std::fs::write(dir.path().join("t_ifc.ifc"), network::ifc(&table, "t")).unwrap();
    std::fs::write(dir.path().join("t_xml.xml"), network::landxml(&table, "t")).unwrap();
    let out = dir.path().join("out");
    let assert = trackprep()
        // The files' rail-head distance, and their cant following its shape.
        .args([
            "convert",
            "-q",
            "--cant-base",
            "1.5",
            "--bank-interpolation",
            "cant",
        ])
        .args(["--spacing", "5", "-o"])
        .arg(&out)
        .arg(dir.path().join("t.csv"))
        .arg(dir.path().join("t_ifc.ifc"))
        .arg(dir.path().join("t_xml.xml"))
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(!stdout.contains("warning"), "{stdout}");
    let read = |name: &str| {
        let mut r = csv::Reader::from_path(out.join(format!("{name}.nodes.csv"))).unwrap();
        let header = r.headers().unwrap().clone();
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        let (x, y, phi) = (col("x"), col("y"), col("phi_linear"));
        r.records()
            .map(|rec| {
                let rec = rec.unwrap();
                let f = |i: usize| rec[i].parse::<f64>().unwrap();
                [f(x), f(y), f(phi)]
            })
            .collect::<Vec<_>>()
    };
    let table_nodes = read("t");
    assert!(table_nodes.len() > 1000);
    for name in ["t_ifc", "t_xml"] {
        let nodes = read(name);
        assert_eq!(nodes.len(), table_nodes.len(), "{name}");
        let worst = nodes
            .iter()
            .zip(&table_nodes)
            .map(|(a, b)| [(a[0] - b[0]).hypot(a[1] - b[1]), (a[2] - b[2]).abs()])
            .fold([0.0f64; 2], |m, d| [m[0].max(d[0]), m[1].max(d[1])]);
        assert!(worst[0] < 1e-4 && worst[1] < 1e-6, "{name}: {worst:?}");
    }
}
