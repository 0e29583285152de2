//! The joints of a segment table built with each transition shape, side by
//! side, as the Markdown tables of docs/transitions.md.
//!
//! `cargo run --release --example transitions [TABLE]` (Table 1 by default).

fn main() -> Result<(), trackprep::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/data/table1.toml").to_string());
    let input = trackprep::input::read_track(path.as_ref(), &Default::default())?;
    let results = trackprep::shape_comparison::compare(&input)?;
    print!("{}", trackprep::shape_comparison::markdown(&results));
    Ok(())
}
