//! `trackprep trajectory`: a motion trajectory on the track surface (P1
//! Appendix A, SPEC section 7) and the accelerations along it; the work is
//! [`crate::trajectory`]'s.

use super::speed::{Speed, SpeedUnit};
use super::SettingsArgs;
use crate::format::{OutputLock, OutputSet};
use crate::number::format_f64;
use crate::trajectory::{plot, write_csv, Offset, Spline, Trajectory, TrajectoryRow};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep trajectory`.
#[derive(Debug, Args)]
#[command(after_help = "\
Writes <name>.trajectory.csv: per node the curve D(S) = r(S) + y(S)·n_t(S) traced with the \
lateral offset y (+ to the left) from the centreline, its arc length, curvature, principal \
normal and osculating-plane bank, and the specific force V²·d²D/dS² + g·ẑ along n_t and b_t \
beside the estimate V²·C_H − g·e/B. An offset beyond B/2 (off the rails) is refused. \
See docs/trajectory.md.

Examples:
  trackprep trajectory data/trajectory/circle.toml --offset sin:0.01:20 --speed 100 -o out/hunting
  trackprep trajectory data/table1.toml --offset-file data/trajectory/slide.csv --speed 80 -o out
  trackprep trajectory data/trajectory/circle.toml --offset sin:0.01:20 --speed 30m/s --plot out/circle.png -o out")]
#[command(group(clap::ArgGroup::new("offsets").required(true).args(["offset", "offset_file"])))]
pub struct TrajectoryArgs {
    /// Track input: a TOML track file, a CSV segment table, an IFC or LandXML file (as for build).
    pub input: PathBuf,
    /// The offset y(S) as a form: sin:AMPLITUDE:WAVELENGTH (metres), y = A·sin(2π (S − S0)/L)
    /// from the track's first station S0.
    #[arg(long, value_name = "sin:A:L")]
    pub offset: Option<String>,
    /// The offset y(S) from a CSV file `station,offset` (metres), stations strictly increasing
    /// and covering the track, through which a natural cubic spline is drawn.
    #[arg(long, value_name = "FILE.csv")]
    pub offset_file: Option<PathBuf>,
    /// Forward speed V = dS/dt, constant, 0 to 1000 km/h: a number in km/h or with its unit (120km/h, 30m/s, 75mph).
    #[arg(long, value_name = "KM/H", value_parser = super::speed::parser(SpeedUnit::KmH, (0.0, 1000.0), false))]
    pub speed: Speed,
    /// Of an IFC or LandXML file with several alignments, the one to use.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Folder for <name>.trajectory.csv [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also draw the offset, curvatures, bank angles and accelerations along the track, as an SVG or PNG file.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Irregularities of the track surface the point moves on (a series by station, as
    /// `quality --irregularities` reads it): the rails' displacements interpolated across
    /// the surface at the point's offset.
    #[arg(long, value_name = "FILE.csv")]
    pub irregularities: Option<PathBuf>,
    /// The layout of the irregularities file (a TOML file, as for `quality`).
    #[arg(long, value_name = "FILE.toml", requires = "irregularities")]
    pub irregularities_layout: Option<PathBuf>,
    /// Track settings (spacing, cant base, gravity, …).
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Print no summary.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep trajectory`.
pub fn run(args: &TrajectoryArgs) -> Result<ExitCode, crate::Error> {
    let format = super::plot_format(args.plot.as_deref())?;
    let offset = match (&args.offset, &args.offset_file) {
        (Some(form), _) => Offset::parse(form)?,
        (None, Some(path)) => Offset::Spline(Spline::read(path)?),
        (None, None) => unreachable!("clap requires one of --offset and --offset-file"),
    };
    let input = crate::input::read_track_named(
        &args.input,
        &args.settings.overrides(),
        args.alignment.as_deref(),
    )?;
    let track = input.track();
    let speed = args.speed.m_per_s();
    let measured = super::quality::read_series(
        args.irregularities.as_deref(),
        args.irregularities_layout.as_deref(),
        &track,
    )?;
    let trajectory = Trajectory::new(&track, input.settings.spacing, &offset, speed)?;
    let trajectory = match &measured {
        Some(m) => trajectory.with_irregularities(&m.series),
        None => trajectory,
    };
    let dir = crate::build::output_dir(&args.input, args.out.as_deref());
    let lock = OutputLock::acquire(&dir)?;
    let mut reads = crate::build::input_files(&input);
    for path in [
        &args.offset_file,
        &args.irregularities,
        &args.irregularities_layout,
    ]
    .into_iter()
    .flatten()
    {
        reads.add(path);
    }
    let mut set = OutputSet::new(&lock, &reads);
    let path = set.path(&format!("{}.trajectory.csv", input.name));
    // The figure keeps every k-th row (and the last), at most plot::MAX_ROWS.
    let stride = trajectory.len().div_ceil(plot::MAX_ROWS).max(1);
    let mut kept: Vec<TrajectoryRow> = Vec::new();
    let mut summary = Summary::default();
    let mut index = 0;
    let rows = set.stage(&path, |w| {
        write_csv(&trajectory, w, |row| {
            summary.add(row);
            if format.is_some() && (index % stride == 0 || index + 1 == trajectory.len()) {
                kept.push(*row);
            }
            index += 1;
        })
        .map_err(|e| crate::Error::io(&path, e))
    })?;
    if let (Some(plot_path), Some(format)) = (&args.plot, format) {
        let form = match (&args.offset, &args.offset_file) {
            (Some(form), _) => form.clone(),
            (_, Some(file)) => file.display().to_string(),
            _ => String::new(),
        };
        let title = format!(
            "{}: trajectory {form} at {} km/h",
            input.name,
            format_f64(args.speed.km_h_shown())
        );
        let bytes = plot::render(&kept, &title, (1200, 1100), format)
            .map_err(|m| crate::Error::Usage(format!("--plot: {m}")))?;
        // Into the same set where it shares the folder; else once the set is in place.
        if plot_path.parent().unwrap_or(std::path::Path::new("")) == set.dir() {
            set.stage_bytes(plot_path, &bytes)?;
            set.commit()?;
        } else {
            set.commit()?;
            drop(lock);
            let mut reads: Vec<&std::path::Path> = vec![&input.path, &input.points_path, &path];
            reads.extend(args.offset_file.as_deref());
            super::emit(Some(plot_path), &bytes, &reads)?;
        }
    } else {
        set.commit()?;
    }
    if !args.quiet {
        let mut text = format!(
            "{}: trajectory of {rows} nodes at ≤ {} m spacing, {} km/h\n",
            input.name,
            format_f64(input.settings.spacing),
            format_f64(args.speed.km_h_shown())
        );
        text.push_str(&format!("wrote {}\n", path.display()));
        if let Some(plot_path) = &args.plot {
            text.push_str(&format!("wrote {}\n", plot_path.display()));
        }
        text.push_str(&summary.lines());
        super::print_out(text)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// What the run prints about the trajectory: the ranges a reader checks first.
#[derive(Debug, Clone, Copy)]
struct Summary {
    kappa_d: (f64, f64),
    a_lateral: (f64, f64),
    a_normal: (f64, f64),
    /// Largest |a_lateral − a_lateral_estimate| and its station.
    estimate_error: (f64, f64),
    /// Largest |n_D·ẑ|: how far the centrifugal direction leaves the horizontal.
    n_d_z: f64,
}

impl Default for Summary {
    fn default() -> Self {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        Summary {
            kappa_d: empty,
            a_lateral: empty,
            a_normal: empty,
            estimate_error: (0.0, f64::NAN),
            n_d_z: 0.0,
        }
    }
}

impl Summary {
    fn add(&mut self, r: &TrajectoryRow) {
        let widen = |range: &mut (f64, f64), v: f64| {
            range.0 = range.0.min(v);
            range.1 = range.1.max(v);
        };
        widen(&mut self.kappa_d, r.kappa_d);
        widen(&mut self.a_lateral, r.a_lateral);
        widen(&mut self.a_normal, r.a_normal);
        let error = (r.a_lateral - r.a_lateral_estimate).abs();
        if error > self.estimate_error.0 || self.estimate_error.1.is_nan() {
            self.estimate_error = (error, r.station);
        }
        if let Some(n) = r.n_d {
            self.n_d_z = self.n_d_z.max(n[2].abs());
        }
    }

    fn lines(&self) -> String {
        use crate::number::signed_four_digits as four;
        let range = |(a, b): (f64, f64)| format!("{} to {}", four(Some(a)), four(Some(b)));
        format!(
            "kappa_d             {} 1/m\n\
             a_lateral           {} m/s²\n\
             a_normal            {} m/s²\n\
             |a_lateral - est.|  up to {} m/s² (station {} m)\n\
             |n_d_z|             up to {}\n",
            range(self.kappa_d),
            range(self.a_lateral),
            range(self.a_normal),
            four(Some(self.estimate_error.0)),
            format_f64(self.estimate_error.1),
            four(Some(self.n_d_z)),
        )
    }
}
