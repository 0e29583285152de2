//! Writes a segment table of N joints as CSV: alternating left and right
//! curves (R = 800 m, 100 mm cant) with their spirals and tangents, a point
//! every 27.5 m, so 200,000 joints are 5.5 Mm of track. Memory and time per
//! joint of build, check and diff are measured on it (README, "Speed").
//!
//! `cargo run --release --example alternating -- 200000 > alternating.csv`
//! (the number of joints; build it at `--spacing 5`).

use std::io::Write;

fn main() -> std::io::Result<()> {
    let joints: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200_000);
    let out = std::io::stdout().lock();
    let mut out = std::io::BufWriter::new(out);
    writeln!(out, "s,curvature,superelevation")?;
    // Points 4k+1 and 4k+2 bound a curve; 4k+3 → 4k+4 is a tangent, and
    // the next curve turns the other way.
    for i in 0..joints + 2 {
        let sign = if (i / 4) % 2 == 0 { "" } else { "-" };
        let (c, e) = match i % 4 {
            1 | 2 => ("0.00125", "0.1"),
            _ => ("0", "0"),
        };
        let s = i as f64 * 27.5;
        match c {
            "0" => writeln!(out, "{s},0,0")?,
            _ => writeln!(out, "{s},{sign}{c},{sign}{e}")?,
        }
    }
    out.flush()
}
