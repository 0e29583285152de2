//! The CSV segment-table reader (shapes, empty fields, delimiters): any bytes
//! give rows or an error, never a panic or a hang; the rows build in both stationings.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use trackprep::input::{BankInterpolation, Settings, Stationing, Units};

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(rows) =
        trackprep::input::csv::parse_rows(Path::new("fuzz.csv"), text, &Units::default())
    {
        // The same rows with each stationing and bank interpolation.
        for (stationing, bank_interpolation) in [
            (Stationing::Arc, BankInterpolation::Angle),
            (Stationing::Horizontal, BankInterpolation::Cant),
        ] {
            let settings = Settings {
                stationing,
                bank_interpolation,
                ..Settings::default()
            };
            common::exercise_rows(rows.clone(), settings);
        }
    }
});
