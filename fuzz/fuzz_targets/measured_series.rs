//! The measured-series reader of criteria and climb --accelerations: any
//! bytes give a table or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use trackprep::lv::timeseries::{check_increasing, read_table_from};

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.csv");
    if let Ok(table) = read_table_from(
        data,
        path,
        &[],
        &["t", "distance", "l_left", "v_left", "l_right", "v_right"],
    ) {
        let _ = check_increasing(&table, "t", path);
        for name in ["t", "l_left", "v_left"] {
            if let Some(values) = table.get(name) {
                assert_eq!(values.len(), table.len());
                assert!(values.iter().all(|v| v.is_finite()));
            }
        }
    }
});
