//! `trackprep irregularities`: a series of track irregularities synthesized
//! from a spectrum along a track (docs/irregularities.md).

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep irregularities`.
#[derive(Debug, Args)]
#[command(after_help = "\
Writes <out>/<name>.irregularities.csv: station, vertical_left, vertical_right, lateral_left, \
lateral_right, vertical, alignment, cross_level, gauge (metres, SPEC 8 signs), one row per \
sample from the track's first station to its last. The four centre channels are drawn \
independently (a sum of cosines with random phases and frequencies, seeded); the rail \
channels are their decomposition. The same seed gives the same bytes on every machine. \
See docs/irregularities.md.

Examples:
  trackprep irregularities data/irregularities/line.toml --spectrum fra:4 --seed 1 -o out/irr
  trackprep irregularities data/irregularities/line.toml --spectrum german:low --seed 2 --band 3:150 --plot out/irr/line.png -o out/irr
  trackprep irregularities data/irregularities/line.toml --spectrum data/irregularities/spectrum.toml --seed 7 -o out/own")]
pub struct IrregularitiesArgs {
    /// The track: a segment table (TOML or CSV), IFC or LandXML file; its stations are the series'.
    pub input: PathBuf,
    /// The spectrum: fra:1 … fra:6 (FRA track classes), german:low, german:high, or a spectrum TOML file.
    #[arg(long, value_name = "NAME|FILE.toml")]
    pub spectrum: String,
    /// The seed of the random phases and frequencies (an integer, 0 to 2^64 − 1).
    #[arg(long, value_name = "N")]
    pub seed: u64,
    /// The wavelength band in metres, LMIN:LMAX.
    #[arg(long, value_name = "LMIN:LMAX", default_value = "1:300")]
    pub band: String,
    /// The largest distance between samples, in metres (recording cars: 0.2–0.3 m).
    #[arg(long, value_name = "M", default_value_t = 0.25, value_parser = super::positive)]
    pub spacing: f64,
    /// Of an IFC or LandXML file, the alignment to use.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Also draw the centre channels along the line and their periodograms against the spectrum (log-log), as an SVG or PNG file.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Folder for the series [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print no summary.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep irregularities`.
pub fn run(args: &IrregularitiesArgs) -> Result<ExitCode, crate::Error> {
    use crate::irregularities::spectrum::{Channel, Spectrum};
    use crate::irregularities::synthesis::{Band, Synthesis};
    use crate::irregularities::Grid;
    let format = super::plot_format(args.plot.as_deref())?;
    let band = Band::parse(&args.band)?;
    band.check(args.spacing)?;
    let spectrum = Spectrum::resolve(&args.spectrum)?;
    let input = crate::input::read_track_named(
        &args.input,
        &Default::default(),
        args.alignment.as_deref(),
    )?;
    let track = input.track();
    let (start, end) = track.stations();
    let grid = Grid::new(start, end, args.spacing);
    if let Some((lo, hi)) = spectrum.table_range {
        let (w_lo, w_hi) = band.omegas();
        if w_lo < lo * (1.0 - 1e-12) || w_hi > hi * (1.0 + 1e-12) {
            super::note(format!(
                "trackprep: warning: {}: the band's Ω = {}–{} rad/m reaches beyond the table's {}–{} rad/m, where S is taken as 0",
                args.spectrum,
                crate::number::four_digits(Some(w_lo)),
                crate::number::four_digits(Some(w_hi)),
                crate::number::four_digits(Some(lo)),
                crate::number::four_digits(Some(hi)),
            ));
        }
    }
    let synthesis = Synthesis::new(&spectrum, band, args.seed);
    let dir = crate::build::output_dir(&args.input, args.out.as_deref());
    let path = dir.join(format!("{}.irregularities.csv", input.name));
    {
        use crate::format::{Inputs, OutputLock, OutputSet};
        let lock = OutputLock::acquire(&dir)?;
        let inputs = Inputs::of([args.input.as_path(), input.points_path.as_path()]);
        let mut set = OutputSet::new(&lock, &inputs);
        set.stage(&path, |w| {
            synthesis
                .write_csv(&grid, w)
                .map_err(|e| crate::Error::io(&path, e))
        })?;
        set.commit()?;
    }
    if let (Some(plot), Some(format)) = (&args.plot, format) {
        let series = synthesis.series(&grid);
        let bytes = crate::irregularities::plot::render(
            &series,
            Some(&spectrum),
            band.omegas(),
            crate::plot::theme::Theme::Light,
            (1200, 1000),
            format,
        )
        .map_err(|m| crate::Error::Usage(format!("--plot: {m}")))?;
        super::emit(Some(plot), &bytes, &[&args.input, &input.points_path])?;
    }
    if !args.quiet {
        let (w_lo, w_hi) = band.omegas();
        let mut text = format!(
            "{}: {} samples {} m apart, stations {}–{} m; spectrum {}, band {}–{} m, seed {}\nwrote {}\nexpected sd over the band:",
            input.name,
            grid.len(),
            crate::number::four_digits(Some(grid.spacing())),
            crate::number::format_f64(start),
            crate::number::format_f64(end),
            spectrum.name,
            crate::number::format_f64(band.min),
            crate::number::format_f64(band.max),
            args.seed,
            path.display(),
        );
        for ch in Channel::ALL {
            let sd = spectrum.psd(ch).variance(w_lo, w_hi).sqrt();
            text.push_str(&format!(
                " {} {} mm{}",
                ch.name(),
                crate::number::four_digits(Some(sd * 1e3)),
                if ch == Channel::Gauge { "\n" } else { "," }
            ));
        }
        super::print_out(text)?;
    }
    Ok(ExitCode::SUCCESS)
}
