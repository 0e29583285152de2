//! Benchmark of `trackprep build` on a generated 100 km main line at 0.1 m
//! spacing (1,000,000 nodes): compute-only throughput, end-to-end time to a
//! nodes.csv, MB/s written, and peak memory of the `trackprep` process.
//!
//! `cargo bench --bench build` (add `-- --km 10 --spacing 0.1` to change the size).

use rayon::prelude::*;
use std::hint::black_box;
use std::path::Path;
use std::process::Command;
use std::time::Duration;
use trackprep::input::{read_track, SettingsOverride};
use trackprep::mesh::Mesh;

mod common;
use common::*;

/// The best of `runs` runs of `trackprep build INPUT --spacing S --format F --out OUT`.
fn time_build(runs: usize, input: &Path, spacing: f64, format: &str, out: &Path) -> Duration {
    best_of(runs, || {
        let status = Command::new(env!("CARGO_BIN_EXE_trackprep"))
            .arg("build")
            .arg(input)
            .args(["--spacing", &spacing.to_string(), "--format", format])
            .args(["--quiet", "--out"])
            .arg(out)
            .status()
            .expect("run trackprep");
        assert!(status.success());
    })
}

/// Peak resident set of the largest finished child process, in MiB.
fn children_peak_rss_mib() -> f64 {
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage only writes into the struct we pass.
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    usage.ru_maxrss as f64 / 1024.0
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
    let all_threads = best_of(runs, || {
        let acc: f64 = ranges
            .par_iter()
            .map_init(Vec::new, |buf, r| {
                buf.clear();
                mesh.nodes_into(r.clone(), buf);
                buf.iter()
                    .map(|n| n.position[0] + n.state.kappa)
                    .sum::<f64>()
            })
            .sum();
        black_box(acc);
    });
    let rate = |d: Duration| nodes as f64 / d.as_secs_f64();
    println!(
        "compute only (nodes, no output): 1 thread {:.3} s = {:.2} M nodes/s; all threads {:.3} s = {:.2} M nodes/s",
        one_thread.as_secs_f64(),
        rate(one_thread) / 1e6,
        all_threads.as_secs_f64(),
        rate(all_threads) / 1e6
    );

    // End to end through the binary, as a user runs it: read the CSV, write nodes.csv and joints.csv.
    let exe = env!("CARGO_BIN_EXE_trackprep");
    let out = dir.path().join("out");
    let end_to_end = time_build(runs, &input, spacing, "csv", &out);
    let bytes = std::fs::metadata(out.join("main_line.nodes.csv"))
        .expect("nodes.csv")
        .len();
    println!(
        "end to end (trackprep build → nodes.csv): {:.3} s = {:.2} M nodes/s, {:.0} MB written at {:.0} MB/s, peak RSS {:.1} MiB",
        end_to_end.as_secs_f64(),
        rate(end_to_end) / 1e6,
        bytes as f64 / 1e6,
        bytes as f64 / 1e6 / end_to_end.as_secs_f64(),
        children_peak_rss_mib()
    );

    // The same build to MCAP (zstd): node and joint records, scene and frames.
    let mcap_out = dir.path().join("mcap");
    let mcap_time = time_build(runs, &input, spacing, "mcap", &mcap_out);
    let mcap_bytes = std::fs::metadata(mcap_out.join("main_line.mcap"))
        .expect("main_line.mcap")
        .len();
    println!(
        "end to end (trackprep build --format mcap → main_line.mcap, zstd): {:.3} s = {:.2} M nodes/s, {:.0} MB written at {:.0} MB/s ({:.1}% of the CSV's size), peak RSS {:.1} MiB",
        mcap_time.as_secs_f64(),
        rate(mcap_time) / 1e6,
        mcap_bytes as f64 / 1e6,
        mcap_bytes as f64 / 1e6 / mcap_time.as_secs_f64(),
        100.0 * mcap_bytes as f64 / bytes as f64,
        children_peak_rss_mib()
    );
    // The same build to Parquet: typed columns, zstd, byte-stream-split doubles.
    let parquet_out = dir.path().join("parquet");
    let parquet_time = time_build(runs, &input, spacing, "parquet", &parquet_out);
    let parquet_bytes = std::fs::metadata(parquet_out.join("main_line.nodes.parquet"))
        .expect("main_line.nodes.parquet")
        .len();
    println!(
        "end to end (trackprep build --format parquet → main_line.nodes.parquet, zstd): {:.3} s = {:.2} M nodes/s, {:.0} MB ({:.1}% of the CSV's size), peak RSS of any run so far {:.1} MiB",
        parquet_time.as_secs_f64(),
        rate(parquet_time) / 1e6,
        parquet_bytes as f64 / 1e6,
        100.0 * parquet_bytes as f64 / bytes as f64,
        children_peak_rss_mib()
    );
    let export_time = best_of(runs, || {
        let status = Command::new(exe)
            .arg("export")
            .arg(mcap_out.join("main_line.mcap"))
            .args(["--quiet", "--out"])
            .arg(dir.path().join("export"))
            .status()
            .expect("run trackprep");
        assert!(status.success());
    });
    println!(
        "export (main_line.mcap → nodes.csv, joints.csv): {:.3} s = {:.2} M nodes/s, peak RSS of any run so far {:.1} MiB",
        export_time.as_secs_f64(),
        rate(export_time) / 1e6,
        children_peak_rss_mib()
    );
    if let Some(baseline) = std::env::var_os("TRACKPREP_BASELINE_SECONDS") {
        let s: f64 = baseline.to_string_lossy().parse().expect("seconds");
        println!(
            "speed-up over the baseline's {s:.2} s: {:.1}×",
            s / end_to_end.as_secs_f64()
        );
    }
}
