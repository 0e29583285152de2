//! Writes a generated network of alignment files (see
//! `trackprep::synthetic::network`): FILES files of KM/FILES km each on
//! average (each a main line of 0.5–1.5× that length), IFC 4.3 and LandXML
//! 1.2 in turn, into DIR.
//!
//! `cargo run --release --features synthetic --example network -- DIR FILES KM [SEED]`
//! (e.g. `-- /tmp/network 1000 20000`: 1,000 files, 20,000 km).

use trackprep::synthetic::{main_line, network, Rng};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(dir) = args.get(1) else {
        eprintln!("usage: network DIR FILES KM [SEED]");
        std::process::exit(2);
    };
    let files: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let km: f64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(20_000.0);
    let seed: u64 = args.get(4).and_then(|a| a.parse().ok()).unwrap_or(42);
    std::fs::create_dir_all(dir).expect("create the folder");
    let mut rng = Rng::new(seed);
    let mut total = 0.0;
    for i in 0..files {
        let length = km * 1000.0 / files as f64 * rng.range(0.5, 1.5);
        let table = network::flat(&main_line(length, seed + i as u64 + 1));
        total += table.last().map_or(0.0, |p| p.s);
        let name = format!("line{i:04}");
        let (file, text) = if i % 2 == 0 {
            (format!("{name}.ifc"), network::ifc(&table, &name))
        } else {
            (format!("{name}.xml"), network::landxml(&table, &name))
        };
        std::fs::write(std::path::Path::new(dir).join(file), text).expect("write a file");
    }
    eprintln!("{files} files, {:.0} km, in {dir}", total / 1000.0);
}
