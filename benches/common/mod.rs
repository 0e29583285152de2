//! What the benchmarks share: their command-line numbers, best-of timing and
//! the generated main line they run on. Each bench includes it with `mod common;`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The number after `name` on the bench's command line (`-- --km 10`), or `default`.
pub fn arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The shortest of `runs` timings of `f`.
pub fn best_of<F: FnMut()>(runs: usize, mut f: F) -> Duration {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .min()
        .expect("at least one run")
}

/// The generated main line of `km` kilometres (seed 42) written to `dir/main_line.csv`.
pub fn main_line_csv(dir: &Path, km: f64) -> PathBuf {
    let input = dir.join("main_line.csv");
    let table = trackprep::synthetic::main_line(km * 1000.0, 42);
    std::fs::write(&input, trackprep::synthetic::to_csv(&table)).expect("write the table");
    input
}

/// A child process's wall time and peak resident set [MiB].
pub struct Run {
    pub time: Duration,
    pub peak_rss_mib: f64,
}

/// Runs `cmd` to completion, with its own peak RSS (wait4's rusage of that child alone).
// wait4 reaps the child, which clippy does not see.
#[allow(clippy::zombie_processes)]
pub fn run_child(cmd: &mut std::process::Command) -> Run {
    let start = Instant::now();
    let child = cmd.spawn().expect("start the command");
    let mut status = 0;
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: wait4 writes only into the status and rusage we pass, for our own child.
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    let time = start.elapsed();
    assert_eq!(pid, child.id() as libc::pid_t, "wait4");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{cmd:?} failed"
    );
    Run {
        time,
        peak_rss_mib: usage.ru_maxrss as f64 / 1024.0,
    }
}
