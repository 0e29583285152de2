//! Benchmark of `trackprep build` on a generated 100 km main line at 0.1 m
//! spacing (1,000,000 nodes): compute-only throughput on one and on all
//! threads; end-to-end time, size, throughput and peak memory of every
//! output format (CSV, MCAP with protobuf and with JSON records, Parquet) and
//! of exporting them back to CSV; a copy of the node file's bytes (read,
//! write, fsync) as the floor for the CSV; and, where a Python with numpy,
//! pandas and polars is given as `TRACKPREP_PEER_PYTHON`, the numpy + polars
//! peer (`bench/numpy_baseline.py`) writing the same nodes as CSV and as Parquet.
//!
//! `cargo bench --bench build` (add `-- --km 10 --spacing 0.1 --runs 3` to change the size,
//! `--compute-only` to stop after the compute-only figures, `--csv-only` for
//! the CSV build, the copy and the numpy + polars CSV peer side by side in
//! each of the runs, with each run's ratios and their medians).
//! Times are the best of the runs; peak RSS is that of the slowest-memory run.

use rayon::prelude::*;
use std::hint::black_box;
use std::path::Path;
use std::process::Command;
use std::time::Duration;
use trackprep::input::{read_track, SettingsOverride};
use trackprep::mesh::Mesh;

mod common;
use common::*;

/// The best time and the highest peak RSS of `runs` runs of `make()`.
fn best_run(runs: usize, mut make: impl FnMut() -> Command) -> Run {
    let all: Vec<Run> = (0..runs).map(|_| run_child(&mut make())).collect();
    Run {
        time: all.iter().map(|r| r.time).min().expect("a run"),
        peak_rss_mib: all.iter().map(|r| r.peak_rss_mib).fold(0.0, f64::max),
    }
}

/// `trackprep build INPUT --spacing S --format F [extra] --out OUT`, best of `runs`.
fn time_build(
    runs: usize,
    input: &Path,
    spacing: f64,
    format: &str,
    extra: &[&str],
    out: &Path,
) -> Run {
    best_run(runs, || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_trackprep"));
        c.arg("build")
            .arg(input)
            .args(["--spacing", &spacing.to_string(), "--format", format])
            .args(extra)
            .args(["--quiet", "--out"])
            .arg(out);
        c
    })
}

/// `trackprep export FILE --out OUT`, best of `runs`.
fn time_export(runs: usize, file: &Path, out: &Path) -> Run {
    best_run(runs, || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_trackprep"));
        c.arg("export")
            .arg(file)
            .args(["--quiet", "--out"])
            .arg(out);
        c
    })
}

/// Bytes of `path`.
fn size(path: &Path) -> u64 {
    std::fs::metadata(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .len()
}

fn main() {
    let km = arg("--km", 100.0);
    let spacing = arg("--spacing", 0.1);
    let runs = arg("--runs", 3.0) as usize;
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = main_line_csv(dir.path(), km);
    let overrides = SettingsOverride {
        spacing: Some(spacing),
        ..Default::default()
    };
    let parsed = read_track(&input, &overrides).expect("a valid table");
    let track = parsed.track();
    let mesh = Mesh::new(&track, spacing);
    let nodes = mesh.len();
    let kinds = |k: trackprep::geometry::SegmentKind| {
        track
            .segments()
            .iter()
            .filter(|s| s.kind == k)
            .map(|s| s.length())
            .sum::<f64>()
            / 1000.0
    };
    println!(
        "track: {:.1} km, {} points ({:.1} km tangent, {:.1} km spiral, {:.1} km curve), spacing {spacing} m, {nodes} nodes, {} threads",
        track.length() / 1000.0,
        parsed.rows.len(),
        kinds(trackprep::geometry::SegmentKind::Tangent),
        kinds(trackprep::geometry::SegmentKind::Spiral),
        kinds(trackprep::geometry::SegmentKind::Curve),
        rayon::current_num_threads()
    );

    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    let one_thread = best_of(runs, || {
        let mut buf = Vec::new();
        let mut acc = 0.0;
        for r in &ranges {
            buf.clear();
            mesh.nodes_into(r.clone(), &mut buf);
            acc += buf
                .iter()
                .map(|n| n.position[0] + n.state.kappa)
                .sum::<f64>();
        }
        black_box(acc);
    });
    // One node buffer per thread for all runs, as the one-thread loop has:
    // map_init's per-job buffers would be page-faulted in afresh.
    thread_local! {
        static BUFFER: std::cell::RefCell<Vec<trackprep::mesh::Node>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    let all_threads = best_of(runs, || {
        let acc: f64 = ranges
            .par_iter()
            .map(|r| {
                BUFFER.with_borrow_mut(|buf| {
                    buf.clear();
                    mesh.nodes_into(r.clone(), buf);
                    buf.iter()
                        .map(|n| n.position[0] + n.state.kappa)
                        .sum::<f64>()
                })
            })
            .sum();
        black_box(acc);
    });
    let rate = |d: Duration| nodes as f64 / d.as_secs_f64();
    println!(
        "compute only (nodes, no output): 1 thread {:.3} s = {:.2} M nodes/s; all threads {:.3} s = {:.2} M nodes/s ({:.2}× one thread)",
        one_thread.as_secs_f64(),
        rate(one_thread) / 1e6,
        all_threads.as_secs_f64(),
        rate(all_threads) / 1e6,
        one_thread.as_secs_f64() / all_threads.as_secs_f64()
    );
    if std::env::args().any(|a| a == "--compute-only") {
        return;
    }

    if std::env::args().any(|a| a == "--csv-only") {
        csv_side_by_side(runs, &input, spacing, dir.path());
        return;
    }

    // End to end through the binary, as a user runs it: read the table, write the files.
    let rate = |d: Duration| nodes as f64 / d.as_secs_f64() / 1e6;
    let mb = |b: u64| b as f64 / 1e6;
    let line = |what: &str, r: &Run, bytes: u64| {
        println!(
            "{what}: {:.3} s = {:.2} M nodes/s, {:.0} MB at {:.0} MB/s, peak RSS {:.1} MiB",
            r.time.as_secs_f64(),
            rate(r.time),
            mb(bytes),
            mb(bytes) / r.time.as_secs_f64(),
            r.peak_rss_mib
        );
    };
    let out = dir.path().join("csv");
    let csv = time_build(runs, &input, spacing, "csv", &[], &out);
    let csv_file = out.join("main_line.nodes.csv");
    let csv_bytes = size(&csv_file);
    line(
        "end to end, trackprep build → nodes.csv + joints.csv",
        &csv,
        csv_bytes,
    );

    // The floor: the same bytes copied and synced, as `cp` + `sync` would.
    let copy = best_of(runs, || {
        let to = dir.path().join("copy.csv");
        let _ = std::fs::remove_file(&to);
        std::fs::copy(&csv_file, &to).expect("copy");
        std::fs::File::open(&to)
            .and_then(|f| f.sync_all())
            .expect("sync");
    });
    std::fs::remove_file(dir.path().join("copy.csv")).expect("remove the copy");
    println!(
        "copy of nodes.csv (read, write, fsync): {:.3} s = {:.0} MB/s; the CSV build takes {:.2}× the copy",
        copy.as_secs_f64(),
        mb(csv_bytes) / copy.as_secs_f64(),
        csv.time.as_secs_f64() / copy.as_secs_f64()
    );

    let mcap_out = dir.path().join("mcap");
    let mcap = time_build(runs, &input, spacing, "mcap", &[], &mcap_out);
    let mcap_file = mcap_out.join("main_line.mcap");
    line(
        "end to end, --format mcap (protobuf records, zstd)",
        &mcap,
        size(&mcap_file),
    );
    println!(
        "  MCAP takes {:.2}× the CSV time, {:.1}% of its size",
        mcap.time.as_secs_f64() / csv.time.as_secs_f64(),
        100.0 * size(&mcap_file) as f64 / csv_bytes as f64
    );
    let json_out = dir.path().join("mcap_json");
    let json = time_build(
        runs,
        &input,
        spacing,
        "mcap",
        &["--mcap-encoding", "json"],
        &json_out,
    );
    line(
        "end to end, --format mcap --mcap-encoding json (zstd)",
        &json,
        size(&json_out.join("main_line.mcap")),
    );
    let parquet_out = dir.path().join("parquet");
    let parquet = time_build(runs, &input, spacing, "parquet", &[], &parquet_out);
    let parquet_file = parquet_out.join("main_line.nodes.parquet");
    line(
        "end to end, --format parquet (zstd)",
        &parquet,
        size(&parquet_file),
    );

    let export = time_export(runs, &mcap_file, &dir.path().join("export_mcap"));
    line(
        "export main_line.mcap → nodes.csv + joints.csv",
        &export,
        csv_bytes,
    );
    let export_parquet = time_export(runs, &parquet_file, &dir.path().join("export_parquet"));
    line(
        "export main_line.nodes.parquet → nodes.csv",
        &export_parquet,
        csv_bytes,
    );

    // The numpy + polars peer, where a Python with numpy, pandas and polars is given.
    match std::env::var_os("TRACKPREP_PEER_PYTHON") {
        None => println!(
            "numpy + polars peer: not run (set TRACKPREP_PEER_PYTHON to a Python with numpy, pandas and polars, e.g. target/python-package-venv/bin/python after python/run-tests.sh)"
        ),
        Some(python) => {
            let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("bench/numpy_baseline.py");
            for (writer, file, ours, what) in [
                ("polars-csv", "peer.csv", &csv, "CSV"),
                ("polars-parquet", "peer.parquet", &parquet, "Parquet"),
            ] {
                let to = dir.path().join(file);
                let peer = best_run(runs, || {
                    let mut c = Command::new(&python);
                    c.arg(&script)
                        .arg(&input)
                        .args(["--spacing", &spacing.to_string(), "--writer", writer, "--out"])
                        .arg(&to)
                        .stdout(std::process::Stdio::null());
                    c
                });
                line(&format!("numpy + polars peer, {writer}"), &peer, size(&to));
                println!(
                    "  trackprep's {what} is {:.1}× faster than the peer's, {:.0}% of its size",
                    peer.time.as_secs_f64() / ours.time.as_secs_f64(),
                    100.0 * size(&if what == "CSV" { csv_file.clone() } else { parquet_file.clone() }) as f64
                        / size(&to) as f64
                );
            }
        }
    }
}

/// The median of `values`.
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

/// The CSV build, a copy of its node file (read, write, fsync) and, with
/// `TRACKPREP_PEER_PYTHON`, the numpy + polars peer writing the same nodes as
/// CSV, one after the other in each of `runs` rounds, so that each round's
/// ratios compare runs made under the same load; prints each round and the medians.
fn csv_side_by_side(runs: usize, input: &Path, spacing: f64, dir: &Path) {
    let out = dir.join("csv");
    let csv_file = out.join("main_line.nodes.csv");
    let peer_python = std::env::var_os("TRACKPREP_PEER_PYTHON");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("bench/numpy_baseline.py");
    let (mut builds, mut copies, mut peers) = (Vec::new(), Vec::new(), Vec::new());
    for round in 1..=runs {
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        let build = time_build(1, input, spacing, "csv", &[], &out)
            .time
            .as_secs_f64();
        let copy = best_of(1, || {
            let to = dir.join("copy.csv");
            let _ = std::fs::remove_file(&to);
            std::fs::copy(&csv_file, &to).expect("copy");
            std::fs::File::open(&to)
                .and_then(|f| f.sync_all())
                .expect("sync");
        })
        .as_secs_f64();
        let _ = std::fs::remove_file(dir.join("copy.csv"));
        let peer = peer_python.as_ref().map(|python| {
            let to = dir.join("peer.csv");
            let t = run_child(
                Command::new(python)
                    .arg(&script)
                    .arg(input)
                    .args([
                        "--spacing",
                        &spacing.to_string(),
                        "--writer",
                        "polars-csv",
                        "--out",
                    ])
                    .arg(&to)
                    .stdout(std::process::Stdio::null()),
            )
            .time
            .as_secs_f64();
            let _ = std::fs::remove_file(&to);
            t
        });
        println!(
            "round {round} (load average {}): build → nodes.csv {build:.3} s; copy {copy:.3} s: build/copy {:.2}×{}",
            load.split_whitespace().take(3).collect::<Vec<_>>().join(" "),
            build / copy,
            peer.map_or(String::new(), |p| format!("; numpy + polars peer {p:.3} s: peer/build {:.1}×", p / build))
        );
        builds.push(build);
        copies.push(copy);
        if let Some(p) = peer {
            peers.push(p);
        }
    }
    let ratio = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x / y).collect::<Vec<_>>();
    println!(
        "median of {runs} rounds ({} bytes of nodes.csv): build {:.3} s, copy {:.3} s, build/copy {:.2}×{}",
        size(&csv_file),
        median(builds.clone()),
        median(copies.clone()),
        median(ratio(&builds, &copies)),
        if peers.is_empty() {
            " (peer not run: set TRACKPREP_PEER_PYTHON)".to_string()
        } else {
            format!(
                ", peer {:.3} s, peer/build {:.1}×",
                median(peers.clone()),
                median(ratio(&peers, &builds))
            )
        }
    );
}
