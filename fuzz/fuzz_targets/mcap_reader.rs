//! The MCAP reader behind export and inspect, with trackprep's record decoding.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use trackprep::columns::NodeRow;
use trackprep::output::mcap::records::joint_from_json;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.mcap");
    let summary = trackprep::output::mcap::read::stream_from(
        path,
        data,
        |topic, _, msg| {
            match topic {
                "/track/nodes" => {
                    let _ = serde_json::from_slice::<NodeRow>(msg);
                }
                _ => {
                    if let Ok(v) = serde_json::from_slice(msg) {
                        let _ = joint_from_json(&v);
                    }
                }
            }
            Ok(())
        },
    );
    // The checks of a file's contents against its own metadata, on whatever was read.
    if let Ok(summary) = summary {
        let _ = trackprep::output::mcap::read::check_contents(path, &summary);
    }
});
