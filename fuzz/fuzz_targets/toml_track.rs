//! The TOML track reader (inline points, settings, units).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // A relative points_file would be read from the working folder; the
    // fuzzer's inputs are the TOML text alone.
    if text.contains("points_file") {
        return;
    }
    if let Ok(parsed) = trackprep::input::toml::parse_toml(Path::new("fuzz.toml"), text) {
        if trackprep::input::validate::check_settings(&parsed.settings).is_ok() {
            common::exercise_rows(parsed.rows, parsed.settings);
        }
    }
});
