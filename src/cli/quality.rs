//! `trackprep quality`: EN 13848 standard deviations per section, twist and
//! versines of a track with its irregularities (docs/irregularities.md).

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep quality`.
#[derive(Debug, Args)]
#[command(after_help = "\
Writes <out>/<name>.quality.csv, one row per section: each rail's standard deviation of level \
and alignment in the EN 13848 bands D1 (3–25 m), D2 (25–70 m), D3 (70–150 m level, 70–200 m \
alignment), zero-phase band-passed (a series longer than 131,072 samples in blocks with 4 km \
margins, read in parts: any length in bounded memory); the largest twist over the base \
(design cant plus irregularity); the gauge deviation's range. And <out>/<name>.versines.csv: \
each rail's plan mid-chord offset on 10 m and 20 m chords. SI units (m, m/m). \
See docs/irregularities.md.

Examples:
  trackprep quality data/table1.toml -o out/q                      # the design alone: twist of the cant, versines
  trackprep irregularities data/irregularities/line.toml --spectrum fra:4 --seed 1 -o out/irr && trackprep quality data/irregularities/line.toml --irregularities out/irr/line.irregularities.csv -o out/irr
  trackprep quality data/irregularities/line.toml --irregularities data/irregularities/car_run.csv --irregularities-layout data/irregularities/car_layout.toml -o out/car")]
pub struct QualityArgs {
    /// The track: a segment table (TOML or CSV), IFC or LandXML file.
    pub input: PathBuf,
    /// The irregularities: a series by station (trackprep's columns, or another layout with --irregularities-layout); without it, the design alone (twist of the cant, versines of the design rails).
    #[arg(long, value_name = "FILE.csv")]
    pub irregularities: Option<PathBuf>,
    /// The layout of the irregularities file: its columns, units, signs, station offset and direction (a TOML file).
    #[arg(long, value_name = "FILE.toml", requires = "irregularities")]
    pub irregularities_layout: Option<PathBuf>,
    /// Section length in metres.
    #[arg(long, value_name = "M", default_value_t = 200.0, value_parser = super::positive)]
    pub section: f64,
    /// Twist base in metres.
    #[arg(long, value_name = "M", default_value_t = 3.0, value_parser = super::positive)]
    pub twist_base: f64,
    /// Of an IFC or LandXML file, the alignment to use.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Also draw each rail's standard deviation in D1 and the largest twist per section, as an SVG or PNG file.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Folder for the outputs [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print no summary.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The measured series of `--irregularities`, checked to cover the track.
pub(crate) fn read_series(
    irregularities: Option<&std::path::Path>,
    layout: Option<&std::path::Path>,
    track: &crate::geometry::Track,
) -> Result<Option<crate::irregularities::measured::Measured>, crate::Error> {
    let Some(path) = irregularities else {
        return Ok(None);
    };
    let measured = crate::irregularities::measured::read_with_layout(path, layout)?;
    let (start, end) = track.stations();
    measured.check_covers(start, end)?;
    Ok(Some(measured))
}

/// Runs `trackprep quality`.
pub fn run(args: &QualityArgs) -> Result<ExitCode, crate::Error> {
    use crate::columns::irregularities::{Irr, WaveBand};
    use crate::irregularities::measured::Layout;
    use crate::quality::{
        quality, versines, write_quality, write_versine_rows, write_versines_header, Options,
    };
    let format = super::plot_format(args.plot.as_deref())?;
    let input = crate::input::read_track_named(
        &args.input,
        &Default::default(),
        args.alignment.as_deref(),
    )?;
    let track = input.track();
    let options = Options {
        section: args.section,
        twist_base: args.twist_base,
        spacing: input.settings.spacing,
    };
    // A measured series is read a part at a time, twice: checked whole
    // first, then processed block by block (quality::stream).
    let layout = Layout::load_or_default(args.irregularities_layout.as_deref())?;
    let scan = match &args.irregularities {
        Some(path) => {
            let scan = crate::quality::stream::scan(path, &layout)?;
            let (start, end) = track.stations();
            scan.check_covers(start, end)?;
            Some(scan)
        }
        None => None,
    };
    let dir = crate::build::output_dir(&args.input, args.out.as_deref());
    let q_path = dir.join(format!("{}.quality.csv", input.name));
    let v_path = dir.join(format!("{}.versines.csv", input.name));
    let rows = {
        use crate::format::{Inputs, OutputLock, OutputSet};
        let lock = OutputLock::acquire(&dir)?;
        let mut reads = vec![args.input.as_path(), input.points_path.as_path()];
        reads.extend(args.irregularities.as_deref());
        reads.extend(args.irregularities_layout.as_deref());
        let inputs = Inputs::of(reads);
        let mut set = OutputSet::new(&lock, &inputs);
        let rows = set.stage(&v_path, |w| {
            let io = |e| crate::Error::io(&v_path, e);
            write_versines_header(w).map_err(io)?;
            match (&args.irregularities, &scan) {
                (Some(path), Some(scan)) => crate::quality::stream::quality(
                    &track,
                    path,
                    &layout,
                    scan,
                    &options,
                    &mut |rows| write_versine_rows(rows, w).map_err(io),
                ),
                _ => {
                    write_versine_rows(&versines(&track, None, options.spacing), w).map_err(io)?;
                    Ok(quality(&track, None, &options))
                }
            }
        })?;
        set.stage(&q_path, |w| {
            write_quality(&rows, w).map_err(|e| crate::Error::io(&q_path, e))
        })?;
        set.commit()?;
        rows
    };
    if let (Some(plot), Some(format)) = (&args.plot, format) {
        let bytes = crate::quality::plot::render(
            &rows,
            &input.name,
            crate::plot::theme::Theme::Light,
            (1200, 800),
            format,
        )
        .map_err(|m| crate::Error::Usage(format!("--plot: {m}")))?;
        let mut reads = vec![args.input.as_path(), input.points_path.as_path()];
        reads.extend(args.irregularities.as_deref());
        super::emit(Some(plot), &bytes, &reads)?;
    }
    if args.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    let f = crate::number::format_f64;
    let mut text = format!(
        "{}: {} section{} of {} m, {}\nwrote {}\nwrote {}\n",
        input.name,
        rows.len(),
        if rows.len() == 1 { "" } else { "s" },
        f(args.section),
        match &scan {
            Some(m) => format!(
                "{} samples from {}",
                m.samples,
                crate::input::file::display_name(&m.path)
            ),
            None => "no irregularities (the design alone)".to_string(),
        },
        q_path.display(),
        v_path.display()
    );
    if scan.is_some() {
        text.push_str("largest sd [mm]:");
        for (c, ch) in Irr::RAILS.iter().enumerate() {
            let parts: Vec<String> = WaveBand::ALL
                .iter()
                .enumerate()
                .map(|(b, band)| {
                    let worst = rows
                        .iter()
                        .filter_map(|r| r.sd[c][b])
                        .fold(0.0f64, f64::max);
                    format!(
                        "{} {}",
                        band.name(),
                        crate::number::three_decimals(worst * 1e3)
                    )
                })
                .collect();
            text.push_str(&format!(
                " {} {}{}",
                ch.name(),
                parts.join(" "),
                if c == 3 { "\n" } else { ";" }
            ));
        }
    }
    match rows
        .iter()
        .filter_map(|r| r.twist_max)
        .fold(None, |best: Option<(f64, f64)>, t| match best {
            Some(b) if b.0 >= t.0 => Some(b),
            _ => Some(t),
        }) {
        Some((t, at)) => text.push_str(&format!(
            "largest twist over {} m: {} mm/m at station {} m\n",
            f(args.twist_base),
            crate::number::three_decimals(t * 1e3),
            crate::number::millimetres(at)
        )),
        None => text.push_str(&format!(
            "no twist: the track is shorter than the base of {} m\n",
            f(args.twist_base)
        )),
    }
    super::print_out(text)?;
    Ok(ExitCode::SUCCESS)
}
