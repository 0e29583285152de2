//! Benchmark of `trackprep convert` on a generated network of alignment
//! files (`trackprep::synthetic::network`: IFC 4.3 and LandXML 1.2 in turn,
//! by default 1,000 files, 20,000 km), written as Parquet with the
//! partitioned dataset (`--format parquet --dataset`) at 1 and at 2 jobs, as
//! a user runs it (the binary, in a child process). Reports files/s, nodes/s,
//! the speed-up of 2 jobs over 1, and each run's peak RSS; the load average
//! before each run says how busy the machine was.
//!
//! `cargo bench --bench network` (add `-- --files 100 --km 2000 --spacing 1 --runs 1` to change it).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

mod common;
use common::*;

/// The 1-minute load average, as /proc/loadavg gives it.
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

fn main() {
    let files = arg("--files", 1000.0) as usize;
    let km = arg("--km", 20_000.0);
    let spacing = arg("--spacing", 1.0);
    let runs = arg("--runs", 1.0) as usize;
    let dir = tempfile::tempdir().expect("a temporary folder");
    let src = dir.path().join("network");
    std::fs::create_dir(&src).expect("a folder");
    let t = Instant::now();
    let mut rng = trackprep::synthetic::Rng::new(42);
    let (mut total, mut nodes) = (0.0, 0usize);
    for i in 0..files {
        let length = km * 1000.0 / files as f64 * rng.range(0.5, 1.5);
        let table = trackprep::synthetic::network::flat(&trackprep::synthetic::main_line(
            length,
            43 + i as u64,
        ));
        let end = table.last().expect("points").s;
        total += end;
        // The mesh's nodes: one every `spacing` metres and one at the end.
        nodes += (end / spacing).ceil() as usize + 1;
        let name = format!("line{i:04}");
        let (file, text) = if i % 2 == 0 {
            (
                format!("{name}.ifc"),
                trackprep::synthetic::network::ifc(&table, &name),
            )
        } else {
            (
                format!("{name}.xml"),
                trackprep::synthetic::network::landxml(&table, &name),
            )
        };
        std::fs::write(src.join(file), text).expect("write a file");
    }
    println!(
        "generated {files} alignment files (IFC and LandXML in turn), {:.0} km, ≈{:.1} M nodes at {spacing} m, in {:.1} s; {} cores",
        total / 1000.0,
        nodes as f64 / 1e6,
        t.elapsed().as_secs_f64(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    let mut rates = Vec::new();
    for jobs in [1usize, 2] {
        let out = dir.path().join(format!("out{jobs}"));
        let mut best: Option<Run> = None;
        let mut loads = Vec::new();
        for _ in 0..runs.max(1) {
            let _ = std::fs::remove_dir_all(&out);
            loads.push(load());
            let run = run_child(
                Command::new(env!("CARGO_BIN_EXE_trackprep"))
                    .arg("convert")
                    .arg(&src)
                    .args(["--format", "parquet", "--dataset", "--force", "-q"])
                    .args([
                        "--spacing",
                        &spacing.to_string(),
                        "--jobs",
                        &jobs.to_string(),
                    ])
                    .arg("--out")
                    .arg(&out)
                    .stdout(std::process::Stdio::null()),
            );
            if best.as_ref().is_none_or(|b| run.time < b.time) {
                best = Some(run);
            }
        }
        let run = best.expect("a run");
        let bytes = dir_bytes(&out, Path::new("nodes"));
        let secs = run.time.as_secs_f64();
        println!(
            "--jobs {jobs}: {secs:.2} s (best of {runs}; load average before: {}): {:.1} files/s, {:.2} M nodes/s, {:.0} km/s; \
             peak RSS {:.1} MiB; nodes dataset {:.0} MB",
            loads.join(", "),
            files as f64 / secs,
            nodes as f64 / secs / 1e6,
            total / 1000.0 / secs,
            run.peak_rss_mib,
            bytes as f64 / 1e6
        );
        rates.push(files as f64 / secs);
    }
    println!("speed-up from 1 to 2 jobs: {:.2}×", rates[1] / rates[0]);
    let secs_per_km = 1.0 / (rates[1] * total / 1000.0 / files as f64);
    println!(
        "at that rate (2 jobs), a 200,000 km network would take {:.0} s ({:.1} min)",
        200_000.0 * secs_per_km,
        200_000.0 * secs_per_km / 60.0
    );
}

/// Bytes of the files under `dir/sub`.
fn dir_bytes(dir: &Path, sub: &Path) -> u64 {
    fn walk(p: &Path) -> u64 {
        std::fs::read_dir(p).map_or(0, |entries| {
            entries
                .flatten()
                .map(|e| {
                    let path = e.path();
                    if path.is_dir() {
                        walk(&path)
                    } else {
                        e.metadata().map_or(0, |m| m.len())
                    }
                })
                .sum()
        })
    }
    walk(&dir.join(sub))
}
