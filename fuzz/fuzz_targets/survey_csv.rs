//! convert's survey reader (si, metric and us layouts chosen by header) and,
//! for sampled geometry, the fit: any bytes give a table or an error, never a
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
    match read.kind {
        InputKind::Table => common::exercise(&read.points, Settings::default()),
        InputKind::Sampled => {
            if let Ok(fitted) = fit(path, &read.points, &FitOptions::default()) {
                common::exercise(&fitted.points, Settings::default());
            }
        }
    }
});
