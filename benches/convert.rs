//! Benchmark of `trackprep convert`: a batch of generated survey files of
//! 1–10 km each (by default 1,000: segment tables in the si, metric and us
//! layouts, and one in four sampled every metre with noise), converted to
//! table, node and joint files at 1 and at 2 jobs. Reports files/s and the
//! speed-up.
//!
//! `cargo bench --bench convert` (add `-- --files 200 --spacing 1 --sampled-share 0.25` to change the batch).

use std::path::{Path, PathBuf};
use std::time::Instant;
use trackprep::build::OutputOptions;
use trackprep::convert::batch::{self, Progress, Status};
use trackprep::convert::sampled::FitOptions;
use trackprep::convert::Options;
use trackprep::format::number::format_f64;
use trackprep::input::{SettingsOverride, TablePoint};

mod common;
use common::*;

/// CPU time (user + system) of this process so far, in seconds.
fn cpu_seconds() -> f64 {
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage only writes into the struct we pass.
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) };
    let t = |v: libc::timeval| v.tv_sec as f64 + v.tv_usec as f64 * 1e-6;
    t(usage.ru_utime) + t(usage.ru_stime)
}

/// `x` metres as a `km+m` chainage.
fn chainage(x: f64) -> String {
    let km = (x / 1000.0).floor();
    format!("{}+{:07.3}", km, x - km * 1000.0)
}

/// `x` metres as a US station of 100 ft.
fn station(x: f64) -> String {
    let ft = x / 0.3048;
    let sta = (ft / 100.0).floor();
    format!("{}+{:06.3}", sta, ft - sta * 100.0)
}

fn write_table(path: &Path, table: &[TablePoint], layout: usize) {
    let mut text = String::new();
    match layout {
        0 => text = trackprep::synthetic::to_csv(table),
        1 => {
            text.push_str("chainage,radius,cant,gradient\n");
            for p in table {
                let radius = if p.curvature == 0.0 {
                    0.0
                } else {
                    1.0 / p.curvature
                };
                text.push_str(&format!(
                    "{},{},{},{}\n",
                    chainage(p.s),
                    format_f64(radius),
                    format_f64(p.superelevation * 1000.0),
                    format_f64(p.theta.tan() * 1000.0)
                ));
            }
        }
        _ => {
            text.push_str("station,degree,superelevation,grade\n");
            for p in table {
                let degree = 2.0 * (p.curvature * 15.24).asin().to_degrees();
                text.push_str(&format!(
                    "{},{},{},{}\n",
                    station(p.s),
                    format_f64(degree),
                    format_f64(p.superelevation / 0.0254),
                    format_f64(p.theta.tan() * 100.0)
                ));
            }
        }
    }
    std::fs::write(path, text).expect("write a table");
}

fn write_sampled(path: &Path, table: &[TablePoint], rng: &mut trackprep::synthetic::Rng) {
    let end = table.last().expect("points").s;
    let mut text = String::from("s,curvature,superelevation,grade\n");
    let mut k = 1;
    for i in 0..=end.floor() as usize {
        let s = i as f64;
        while k + 1 < table.len() && table[k].s <= s {
            k += 1;
        }
        let (a, b) = (&table[k - 1], &table[k]);
        let w = ((s - a.s) / (b.s - a.s)).clamp(0.0, 1.0);
        let lerp = |x: f64, y: f64| x + (y - x) * w;
        text.push_str(&format!(
            "{},{:.7},{:.4},{:.5}\n",
            s,
            lerp(a.curvature, b.curvature) + 3e-5 * rng.normal(),
            lerp(a.superelevation, b.superelevation) + 2e-3 * rng.normal(),
            lerp(a.theta, b.theta).tan() + 2e-4 * rng.normal()
        ));
    }
    std::fs::write(path, text).expect("write a survey");
}

fn main() {
    let files = arg("--files", 1000.0) as usize;
    let spacing = arg("--spacing", 1.0);
    let sampled_share = arg("--sampled-share", 0.25);
    let dir = tempfile::tempdir().expect("a temporary folder");
    let src = dir.path().join("surveys");
    std::fs::create_dir(&src).expect("a folder");
    let mut rng = trackprep::synthetic::Rng::new(0x5eed);
    let (mut km, mut sampled) = (0.0, 0);
    let t = Instant::now();
    for i in 0..files {
        let length = 1000.0 + 9000.0 * rng.uniform();
        let table = trackprep::synthetic::main_line(length, i as u64 + 1);
        km += table.last().expect("points").s / 1000.0;
        if rng.uniform() < sampled_share {
            write_sampled(&src.join(format!("car{i:04}.csv")), &table, &mut rng);
            sampled += 1;
        } else {
            write_table(&src.join(format!("line{i:04}.csv")), &table, i % 3);
        }
    }
    println!(
        "generated {files} survey files ({sampled} sampled every 1 m, the rest tables in the si, metric and us layouts), {km:.0} km, in {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let sources = vec![src.to_string_lossy().into_owned()];
    let paths: Vec<PathBuf> = batch::expand_sources(&sources, None).expect("the files");
    let mut rates = Vec::new();
    for jobs in [1usize, 2] {
        let options = Options {
            out_dir: dir.path().join(format!("out{jobs}")),
            overrides: SettingsOverride {
                spacing: Some(spacing),
                ..Default::default()
            },
            output: OutputOptions::default(),
            mapping: None,
            sampled: false,
            fit: FitOptions::default(),
            force: true,
            jobs: Some(jobs),
            worst: trackprep::columns::Q::PhiFrenet,
            closure: trackprep::convert::CLOSURE_TOLERANCES,
            dataset: false,
        };
        // Only the table files are named line*; the car* files are fitted.
        let t = Instant::now();
        let cpu = cpu_seconds();
        let results = {
            let sampled_opts = Options {
                sampled: true,
                ..options.clone()
            };
            let (cars, lines): (Vec<PathBuf>, Vec<PathBuf>) =
                paths.iter().cloned().partition(|p| {
                    p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with("car"))
                });
            let mut r = batch::run(&lines, &options, Progress::Quiet).expect("a batch");
            r.extend(batch::run(&cars, &sampled_opts, Progress::Quiet).expect("a batch"));
            r
        };
        let secs = t.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - cpu;
        let failed = results
            .iter()
            .filter(|r| matches!(r.status, Status::Failed(_)))
            .count();
        assert_eq!(failed, 0, "every generated file converts");
        let rate = files as f64 / secs;
        println!(
            "--jobs {jobs}: {files} files in {secs:.2} s: {rate:.1} files/s ({:.0} km/s) at {spacing} m spacing; \
             {cpu:.1} CPU-s ({:.0} ms per file), CPU use {:.2} cores",
            km / secs,
            1000.0 * cpu / files as f64,
            cpu / secs
        );
        rates.push(rate);
        std::fs::remove_dir_all(&options.out_dir).ok();
    }
    println!(
        "speed-up from 1 to 2 jobs: {:.2}× ({} cores available)",
        rates[1] / rates[0],
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
}
