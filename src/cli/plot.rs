//! `trackprep plot`: the paper's figures for a track input or a node file.

use super::positive;
use crate::error::Error;
use crate::format::{Inputs, OutputLock, OutputSet};
use crate::plot::{load, output_path, FigureId, ImageFormat, RenderOptions, Theme};
use clap::Args;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `trackprep plot`.
#[derive(Debug, Args)]
#[command(
    after_help = "Figures (--only): fig5 track angles ψ, θ, φ; fig6 curvatures C_H, C_V; \
fig7 derivatives of the track angles; fig8 torsion, Frenet vs linear; fig9 balance speed, \
Frenet vs linear vs track formula; fig10 z of the normal, Frenet vs linear; plan (x, y); \
profile (s, z); rails (each rail's level and grade relative to the centreline, drawn only when asked \
for: --only rails, of a track input). With --irregularities FILE, the rails carry them, and \
<name>.irregularities.<format> draws them along the line with their periodograms (against --spectrum). Each is written as <out>/<name>.<figure>.<format>; without --out, <out> is \
<name>.plots beside the input (data/table1.toml → data/table1.plots/table1.fig5.png), \
created if missing. A node file's left-hand limits at the joints come from <name>.joints.csv beside it, when present.

Examples:
  trackprep plot data/table1.toml -o out/plots                     # all eight figures, SVG and PNG
  trackprep plot data/table1.toml --only fig5,fig9 --format png --theme dark -o out/plots
  trackprep plot data/import/two_alignments.xml --alignment Siding --only plan,profile -o out/plots"
)]
pub struct PlotArgs {
    /// A track input (.toml, a CSV segment table, an IFC or LandXML file) or a node file written by `build` (<name>.nodes.csv).
    pub input: PathBuf,
    /// Of an IFC or LandXML file with several alignments, the one to draw.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Image formats, comma-separated: svg, png, or svg,png.
    #[arg(
        long,
        value_name = "FORMATS",
        value_delimiter = ',',
        default_value = "svg,png",
        value_parser = super::named::<ImageFormat>()
    )]
    pub format: Vec<ImageFormat>,
    /// Figures to draw, comma-separated [default: all]: fig5, fig6, fig7, fig8, fig9, fig10, plan, profile.
    #[arg(long, value_name = "FIGURES", value_delimiter = ',', value_parser = figure)]
    pub only: Vec<FigureId>,
    /// Folder for the images, created if missing [default: <name>.plots beside the input].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Image width in pixels (320 to 8000).
    #[arg(long, value_name = "PX", default_value_t = 1200, value_parser = clap::value_parser!(u32).range(320..=8000))]
    pub width: u32,
    /// Image height in pixels (240 to 8000).
    #[arg(long, value_name = "PX", default_value_t = 800, value_parser = clap::value_parser!(u32).range(240..=8000))]
    pub height: u32,
    /// Colour theme.
    #[arg(long, default_value = "light", value_parser = super::named::<Theme>())]
    pub theme: Theme,
    /// Largest node spacing in metres for a track input [default: 1.0, or the TOML's].
    #[arg(long, value_name = "M", value_parser = positive, allow_negative_numbers = true)]
    pub spacing: Option<f64>,
    /// Irregularities of a track input: the rails figure carries them, and a figure
    /// `irregularities` draws them along the line with their periodograms
    /// (a series by station, as `quality --irregularities` reads it).
    #[arg(long, value_name = "FILE.csv")]
    pub irregularities: Option<PathBuf>,
    /// The layout of the irregularities file (a TOML file, as for `quality`).
    #[arg(long, value_name = "FILE.toml", requires = "irregularities")]
    pub irregularities_layout: Option<PathBuf>,
    /// A spectrum to draw the periodograms against (fra:1 … fra:6, german:low, german:high, or a .toml file).
    #[arg(long, value_name = "NAME|FILE", requires = "irregularities")]
    pub spectrum: Option<String>,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

fn figure(text: &str) -> Result<FigureId, String> {
    FigureId::from_name(text.trim()).ok_or_else(|| {
        let names: Vec<&str> = FigureId::ALL.iter().map(|f| f.name()).collect();
        format!(
            "`{text}` is not a figure; expected one of {}",
            names.join(", ")
        )
    })
}

/// The default output folder: `<name>.plots` beside the input, so sixteen
/// images do not land among the input files (and `*.plots/` in a
/// .gitignore keeps them out of version control).
pub fn default_dir(input: &Path, name: &str) -> PathBuf {
    let folder = format!("{name}.plots");
    match input.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(parent) => parent.join(folder),
        None => PathBuf::from(folder),
    }
}

/// Runs `trackprep plot`.
pub fn run(args: &PlotArgs) -> Result<ExitCode, Error> {
    let start = Instant::now();
    let rails = args.only.contains(&FigureId::Rails);
    let measured = args
        .irregularities
        .as_deref()
        .map(|path| {
            crate::irregularities::measured::read_with_layout(
                path,
                args.irregularities_layout.as_deref(),
            )
        })
        .transpose()?;
    let spectrum = match &args.spectrum {
        Some(name) => Some(crate::irregularities::spectrum::Spectrum::resolve(name)?),
        None => None,
    };
    let (data, report) = load(
        &args.input,
        args.spacing,
        args.alignment.as_deref(),
        rails,
        measured.as_ref(),
    )?;
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => default_dir(&args.input, &data.name),
    };
    let lock = OutputLock::acquire(&dir)?;
    let mut inputs = Inputs::of([&args.input]);
    if let Some(p) = &report {
        inputs.add(p);
    }
    for p in [&args.irregularities, &args.irregularities_layout]
        .into_iter()
        .flatten()
    {
        inputs.add(p);
    }
    let mut figures = if args.only.is_empty() {
        FigureId::DEFAULT.to_vec()
    } else {
        args.only.clone()
    };
    figures.sort();
    figures.dedup();
    if figures.contains(&FigureId::Rails) && data.rails.is_none() {
        return Err(crate::ArgumentError::new(
            "only",
            format!(
                "rails: the rails figure needs a track input (a table, TOML, IFC or LandXML file) \
                 of at most 20000 segments; {} is not one",
                args.input.display()
            ),
        )
        .into());
    }
    let mut formats = args.format.clone();
    formats.sort();
    formats.dedup();
    let options = RenderOptions {
        width: args.width,
        height: args.height,
        theme: args.theme,
    };
    let jobs: Vec<(FigureId, ImageFormat)> = figures
        .iter()
        .flat_map(|&f| formats.iter().map(move |&x| (f, x)))
        .collect();
    // Figures are independent: render them across the cores, then write them as one set.
    let rendered: Vec<Result<(PathBuf, Vec<u8>), Error>> = jobs
        .par_iter()
        .map(|&(figure, format)| {
            let path = output_path(&dir, &data.name, figure, format);
            let rendered = format
                .render(figure, &data, &options)
                .map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
            Ok((path, rendered.bytes))
        })
        .collect();
    let mut set = OutputSet::new(&lock, &inputs);
    for r in rendered {
        let (path, bytes) = r?;
        set.stage_bytes(&path, &bytes)?;
    }
    // The irregularities along the line and their periodograms, where given.
    if let Some(m) = &measured {
        let series = &m.series;
        let series = match series.is_uniform() {
            true => std::borrow::Cow::Borrowed(series),
            false => std::borrow::Cow::Owned(series.resampled()),
        };
        let h = series.spacing();
        let length = series.station[series.len() - 1] - series.station[0];
        let omega = |lambda: f64| std::f64::consts::TAU / lambda;
        let band = (omega(300.0_f64.min(length)), omega(1.0_f64.max(2.0 * h)));
        for &format in &formats {
            let path = dir.join(format!(
                "{}.irregularities.{}",
                data.name,
                format.extension()
            ));
            let bytes = crate::irregularities::plot::render(
                &series,
                spectrum.as_ref(),
                band,
                args.theme,
                (args.width, args.height.max(args.width * 5 / 6)),
                format,
            )
            .map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
            set.stage_bytes(&path, &bytes)?;
        }
    }
    let written = set.commit()?;
    if !args.quiet {
        let mut text = format!(
            "{}: {}, {}, {}{}\n",
            data.name,
            crate::report::counted(data.segment_count, "segment", "segments"),
            crate::report::counted(data.node_count, "node", "nodes"),
            crate::report::counted(data.joint_count, "joint", "joints"),
            match (&report, data.left_limits) {
                (Some(p), _) => format!("; left-hand limits from {}", p.display()),
                (None, false) => "; no joints report beside the node file: lines stop one node short of each joint".into(),
                (None, true) => String::new(),
            }
        );
        for path in &written {
            text.push_str(&format!("wrote {}\n", path.display()));
        }
        text.push_str(&format!(
            "{} in {:.2} s\n",
            crate::report::counted(written.len(), "image", "images"),
            start.elapsed().as_secs_f64()
        ));
        super::print_out(text)?;
    }
    Ok(ExitCode::SUCCESS)
}
