//! `trackprep check`: a track design against a standard's limits at a speed; a CI gate.

use super::speed::{Speed, SpeedUnit};
use super::SettingsArgs;
use crate::check::render::{render_to, Format};
use crate::check::speed::SpeedProfile;
use crate::check::{check_with, profile, speed, Options};
use crate::error::{EXIT_FAILURE, EXIT_OK};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep check`.
#[derive(Debug, Args)]
#[command(after_help = "\
Profiles shipped: en13803, tsi-inf, tsi-inf-mixed, fra-213-class-1 … fra-213-class-9 (`--list-profiles` \
prints them with their titles); a path to a .toml file of the same form checks your own. \
Each rule bounds one quantity (cant, cant_deficiency, cant_excess, cant_gradient, cant_rate, \
cant_deficiency_rate, cant_deficiency_change, radius, transition_length, elevation, unbalance, \
runoff, speed, frenet_bank_jump, torsion_jump, balance_speed, rail_kink), computed from the built track, \
and the surface quantities (warp, twist, profile_deviation, alignment_deviation, cross_level_deviation, \
sd_vertical_d1 … sd_lateral_d3) of the design with --irregularities.

Exit codes: 0 every rule holds, 1 a rule of a failing level is broken, 2 bad input.

See docs/check.md for the formulas, the profiles' sources and a CI snippet.

Examples:
  trackprep check data/check/line_160.toml                        # at the table's speed column
  trackprep check data/check/line_160.toml --speed 200km/h --plot out/line_160.check.svg   # exits 1
  trackprep check data/check/line_160.toml --profile tsi-inf --min-speed 80 --format markdown")]
pub struct CheckArgs {
    /// Track input: a TOML track file, a CSV segment table, an IFC or LandXML file (as for build).
    #[arg(required_unless_present = "list_profiles")]
    pub input: Option<PathBuf>,
    /// Line speed: a number in km/h or with its unit (120km/h, 33.3m/s, 75mph), or a CSV file
    /// of ranges `s_start,s_end,speed` (m, m, km/h) [default: the table's `speed` column].
    #[arg(long, value_name = "KM/H|FILE")]
    pub speed: Option<String>,
    /// Lowest speed, for the cant excess of slow trains: a number in km/h or with its unit (80km/h, 50mph).
    #[arg(long, value_name = "KM/H", value_parser = super::speed::parser(SpeedUnit::KmH, (0.0, 1000.0), true))]
    pub min_speed: Option<Speed>,
    /// The limits: a shipped profile's name or a profile file (.toml).
    #[arg(long, value_name = "NAME|FILE", default_value = "en13803")]
    pub profile: String,
    /// Which limits fail the check: the maximum (exceptional) ones, or the recommended ones too.
    #[arg(long, value_enum, value_name = "LEVEL", default_value_t = LevelArg::Maximum)]
    pub level: LevelArg,
    /// Of an IFC or LandXML file with several alignments, the one to check.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Track settings (cant base, gravity, …).
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Output: an aligned table, Markdown (for a review comment) or JSON (for tools).
    #[arg(long, default_value_t = Format::Text, value_parser = super::named::<Format>())]
    pub format: Format,
    /// Also draw the checked quantities against their limits, as an SVG or PNG file.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Irregularities for the surface rules (warp, twist, profile and alinement deviations,
    /// standard deviations): a series by station, as `quality --irregularities` reads it.
    #[arg(long, value_name = "FILE.csv")]
    pub irregularities: Option<PathBuf>,
    /// The layout of the irregularities file (a TOML file, as for `quality`).
    #[arg(long, value_name = "FILE.toml", requires = "irregularities")]
    pub irregularities_layout: Option<PathBuf>,
    /// Print the shipped profiles and exit.
    #[arg(long)]
    pub list_profiles: bool,
}

/// `--level`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LevelArg {
    /// Only maximum limits fail.
    Maximum,
    /// Recommended limits fail too.
    Recommended,
}

/// Runs `trackprep check`.
pub fn run(args: &CheckArgs) -> Result<ExitCode, crate::Error> {
    if args.list_profiles {
        let mut text = String::new();
        for (name, _) in profile::BUILTIN {
            let p = profile::load(name)?;
            text.push_str(&format!(
                "{name:<18} {} ({} rules)\n",
                p.title,
                p.rules.len()
            ));
        }
        super::print_out(text)?;
        return Ok(ExitCode::from(EXIT_OK));
    }
    let input_path = args.input.as_deref().expect("required by clap");
    let profile = profile::load(&args.profile)?;
    let overrides = args.settings.overrides();
    let mut input =
        crate::input::read_track_named(input_path, &overrides, args.alignment.as_deref())?;
    let speed = match args.speed.as_deref() {
        Some(text) => match super::speed::parse(text, SpeedUnit::KmH) {
            Ok(v) => {
                let kmh = v.in_unit(SpeedUnit::KmH);
                if !(kmh.is_finite() && kmh > 0.0 && kmh <= 1000.0) {
                    let given = match v.explicit {
                        true => format!(" ({} km/h)", crate::number::format_f64(kmh)),
                        false => String::new(),
                    };
                    return Err(crate::Error::Usage(format!(
                        "--speed {text}{given}: expected a speed above 0 and up to 1000 km/h, or a CSV file"
                    )));
                }
                SpeedProfile::constant(v.m_per_s())
            }
            // A number with a word after it that is no file is a speed with a wrong unit.
            Err(why)
                if text.trim().starts_with(|c: char| c.is_ascii_digit())
                    && !std::path::Path::new(text).exists() =>
            {
                return Err(crate::Error::Usage(format!(
                    "--speed {why}, or a CSV file s_start,s_end,speed"
                )))
            }
            Err(_) => speed::read_csv(std::path::Path::new(text)).map_err(|e| match e {
                crate::Error::Io { path, source } => crate::Error::Usage(format!(
                    "--speed {text}: not a speed, and not a readable speed profile ({}: {source}): expected a speed in km/h or with its unit ({}) or a CSV file s_start,s_end,speed",
                    path.display(),
                    super::speed::EXAMPLES
                )),
                other => other,
            })?,
        },
        None => match speed::from_rows(&input.points_path, &input.rows)? {
            Some(p) => p,
            None => {
                return Err(crate::Error::Usage(format!(
                    "no speed: give --speed KM/H (or a CSV of ranges), or a `speed` column in {}",
                    crate::input::file::display_name(&input.points_path)
                )))
            }
        },
    };
    // The alignment holds all the track needs: the rows go first.
    input.rows = Vec::new();
    let track = input.track();
    let (first, last) = track.stations();
    speed
        .covers(first, last)
        .map_err(|m| crate::Error::Usage(format!("--speed: {m}")))?;
    let options = Options {
        speed,
        min_speed: args.min_speed.map(Speed::m_per_s),
        fail_level: match args.level {
            LevelArg::Maximum => profile::Level::Maximum,
            LevelArg::Recommended => profile::Level::Recommended,
        },
    };
    let format = super::plot_format(args.plot.as_deref())?;
    let measured = super::quality::read_series(
        args.irregularities.as_deref(),
        args.irregularities_layout.as_deref(),
        &track,
    )?;
    let outcome = check_with(
        &track,
        &profile,
        &options,
        measured.as_ref().map(|m| &m.series),
    );
    if let (Some(plot), Some(format)) = (&args.plot, format) {
        let bytes = crate::check::plot::render(
            &track,
            &options,
            &outcome,
            crate::plot::theme::Theme::Light,
            (1200, 1000),
            format,
        )
        .map_err(|m| crate::Error::Usage(format!("--plot: {m}")))?;
        super::emit(Some(plot), &bytes, &[input_path, &input.points_path])?;
    }
    super::write_out(|w| render_to(&outcome, args.format, w))?;
    Ok(ExitCode::from(if outcome.failed() {
        EXIT_FAILURE
    } else {
        EXIT_OK
    }))
}
