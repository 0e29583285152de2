//! convert's survey reader (si, metric and us layouts chosen by header) and
//! the sampled fit of what it read: any bytes give a table or an error, never a
//! panic, a hang or a huge allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use trackprep::convert::layout::{read_points, InputKind};
use trackprep::convert::sampled::{fit, FitOptions};
use trackprep::input::Settings;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.csv");
    let Ok(read) = read_points(path, text, None) else {
        return;
    };
    if read.kind == InputKind::Table {
        common::exercise_rows(read.rows.clone(), Settings::default());
    }
    // `--sampled` fits any CSV, so every table read is also fitted.
    let Ok(points) = read.points(path) else {
        return;
    };
    if points.len() <= 20_000 {
        if let Ok(fitted) = fit(path, &points, &FitOptions::default()) {
            common::exercise(&fitted.points, Settings::default());
        }
    }
});
