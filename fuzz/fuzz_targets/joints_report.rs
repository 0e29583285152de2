//! The joints-report reader behind diff, inspect and plot: any bytes give a
//! report or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(report) = trackprep::diff::read::parse_joints(Path::new("fuzz.joints.csv"), text) {
        // Comparing a report with itself must find no change.
        let outcome = trackprep::diff::diff(&report, &report, &Default::default());
        if let Ok(outcome) = outcome {
            assert!(outcome.comparison.is_unchanged(), "a report differs from itself");
            let _ = trackprep::diff::render::json(&outcome);
        }
    }
});
