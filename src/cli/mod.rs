//! The command line: one file per subcommand; each parses its arguments and calls the library.

/// A formatted line on standard error, for notes and warnings ([`note`]).
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::cli::note(format_args!($($arg)*))
    };
}

pub mod build;
pub mod check;
pub mod convert;
pub mod diff;
pub mod export;
pub mod inspect;
pub mod irregularities;
pub mod lv;
pub mod plot;
pub mod quality;
pub mod shell;
pub mod smooth;
pub mod speed;
pub mod trajectory;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// trackprep — track preprocessor for railroad vehicle dynamics.
///
/// Reads a segment table (arc length, horizontal curvature, super-elevation
/// and grade at the points where the geometry changes), builds the track
/// centerline, meshes it into nodal frames and reports every joint's
/// discontinuities. SI units throughout (m, rad, 1/m, m/s) unless a TOML input
/// declares US customary units.
#[derive(Debug, Parser)]
#[command(name = "trackprep", version, about, long_about)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// trackprep's subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Build a track: segment table → nodes.csv and joints.csv (the discontinuity report).
    Build(build::BuildArgs),
    /// Compare two discontinuity reports (or two track inputs) joint by joint; a CI gate.
    Diff(diff::DiffArgs),
    /// Smooth the joints of a segment table with blends that keep the heading (doucines), and report what they change.
    Smooth(smooth::SmoothArgs),
    /// Check a track design against EN 13803, TSI INF, FRA Part 213 or your own limits at a speed; a CI gate.
    Check(check::CheckArgs),
    /// Convert many survey files (segment tables in other layouts, sampled geometry) in parallel.
    Convert(convert::ConvertArgs),
    /// Draw the paper's figures (angles, curvatures, torsion, balance speeds, normals, plan and profile) as SVG or PNG.
    Plot(plot::PlotArgs),
    /// Turn an MCAP file written by `build --format mcap` back into nodes.csv and joints.csv, or a Parquet file into its CSV file.
    Export(export::ExportArgs),
    /// Show what a trackprep file (MCAP, Parquet, nodes.csv or joints.csv) or an IFC or LandXML alignment file holds.
    Inspect(inspect::InspectArgs),
    /// A motion trajectory on the track surface (P1 Appendix A): its curvature and the accelerations along it.
    Trajectory(trajectory::TrajectoryArgs),
    /// Nadal's and the spatial L/V limit for a flange angle and friction coefficient.
    Lv(lv::LvArgs),
    /// The spatial single-degree-of-freedom wheel-climb model on a curve.
    Climb(lv::ClimbArgs),
    /// Derailment criteria (Nadal, Weinstock, time-duration, distance) over measured L and V.
    Criteria(lv::CriteriaArgs),
    /// Synthesize track irregularities (level, alignment, cross level, gauge; per rail) from an FRA, German or own spectrum along a track.
    Irregularities(irregularities::IrregularitiesArgs),
    /// Track geometry quality: EN 13848 standard deviations per section, twist and versines, of the design and its irregularities.
    Quality(quality::QualityArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(shell::CompletionsArgs),
    /// Print the man page of trackprep, or of one of its commands, as roff.
    Man(shell::ManArgs),
}

/// The track settings a command line may override (SPEC section 1), shared by `build` and `convert`.
#[derive(Debug, Clone, clap::Args)]
pub struct SettingsArgs {
    /// Largest distance between nodes, in metres [default: 1.0, or the TOML's].
    #[arg(long, value_name = "M", value_parser = positive, allow_negative_numbers = true)]
    pub spacing: Option<f64>,
    /// Cant base B in metres, for φ_t = asin(e/B) [default: 1.5, or the TOML's].
    #[arg(long, value_name = "M", value_parser = positive, allow_negative_numbers = true)]
    pub cant_base: Option<f64>,
    /// Gravitational acceleration g in m/s² [default: 9.81, or the TOML's].
    #[arg(long, value_name = "M/S²", value_parser = positive, allow_negative_numbers = true)]
    pub gravity: Option<f64>,
    /// Track bank angle from cant: asin(e/B) or atan(e/B) [default: asin, or the TOML's].
    #[arg(long, value_name = "FORMULA", value_parser = named::<crate::input::BankFormula>())]
    pub bank_formula: Option<crate::input::BankFormula>,
    /// Which follows the cant shape: the bank angle φ_t (angle) or the cant e itself (cant) [default: angle, or the TOML's].
    #[arg(long, value_name = "WHICH", value_parser = named::<crate::input::BankInterpolation>())]
    pub bank_interpolation: Option<crate::input::BankInterpolation>,
    /// What the table's s is: the 3D arc length (arc) or the horizontal distance u (horizontal) [default: arc, or the TOML's].
    #[arg(long, value_name = "WHICH", value_parser = named::<crate::input::Stationing>())]
    pub stationing: Option<crate::input::Stationing>,
    /// The line the track is canted about, where the rails lie (SPEC 7): centreline, low_rail, high_rail, left_rail or right_rail [default: centreline for tables, the file's for IFC and LandXML].
    #[arg(long, value_name = "LINE", value_parser = named::<crate::input::CantPivot>())]
    pub cant_pivot: Option<crate::input::CantPivot>,
    /// Of an IFC or LandXML file: each element from its own stated start (stated), or one curve integrated from the first (integrated) [default: stated] (docs/import.md).
    #[arg(long, value_name = "HOW", value_parser = named::<crate::input::Placement>())]
    pub placement: Option<crate::input::Placement>,
}

impl SettingsArgs {
    /// The settings given, to override an input file's.
    pub fn overrides(&self) -> crate::input::SettingsOverride {
        crate::input::SettingsOverride {
            spacing: self.spacing,
            cant_base: self.cant_base,
            gravity: self.gravity,
            bank_formula: self.bank_formula,
            bank_interpolation: self.bank_interpolation,
            stationing: self.stationing,
            cant_pivot: self.cant_pivot,
            placement: self.placement,
        }
    }
}

/// How `build` and `convert` print the warnings about a track.
#[derive(Debug, Clone, clap::Args)]
pub struct WarningArgs {
    /// Warnings: one line per kind with their count and the worst case (grouped), each on a
    /// line of its own (all), or none; `-q` keeps them.
    #[arg(long, value_name = "WHICH", default_value = "grouped", value_parser = named::<crate::report::WarningMode>())]
    pub warnings: crate::report::WarningMode,
}

/// The output formats of `build` and `convert`.
#[derive(Debug, Clone, clap::Args)]
pub struct OutputArgs {
    /// Output formats, comma-separated: csv (nodes.csv and joints.csv), mcap (<name>.mcap), parquet (nodes.parquet and joints.parquet), or a list such as csv,mcap.
    #[arg(
        long,
        value_name = "FORMATS",
        value_delimiter = ',',
        default_value = "csv",
        value_parser = named::<crate::build::Format>()
    )]
    pub format: Vec<crate::build::Format>,
    /// MCAP chunk compression.
    #[arg(long, value_name = "ALGORITHM", default_value = "zstd", value_parser = named::<crate::format::mcap::Compression>())]
    pub compression: crate::format::mcap::Compression,
    /// Encoding of the MCAP node and joint records: protobuf (schemas embedded; what Foxglove decodes natively) or json (JSON Schemas; readable as text).
    #[arg(long, value_name = "ENCODING", default_value = "protobuf", value_parser = named::<crate::format::mcap::Encoding>())]
    pub mcap_encoding: crate::format::mcap::Encoding,
    /// Also write both rails (SPEC 7): with csv, <name>.rails.csv (each rail's position, heading, grade, curvatures and arc length at every node) and <name>.rail_joints.csv (each rail's kink and curvature jumps at every joint).
    #[arg(long)]
    pub rails: bool,
}

impl OutputArgs {
    /// The output options given.
    pub fn options(&self) -> crate::build::OutputOptions {
        crate::build::OutputOptions {
            formats: self.format.clone(),
            compression: self.compression,
            mcap_encoding: self.mcap_encoding,
            rails: self.rails,
            ancf: false,
        }
    }
}

/// The image format a `--plot FILE` names by its extension, if one is asked for.
pub(crate) fn plot_format(
    plot: Option<&std::path::Path>,
) -> Result<Option<crate::plot::ImageFormat>, crate::Error> {
    plot.map(|p| {
        crate::plot::ImageFormat::of(p).ok_or_else(|| {
            crate::Error::Usage(format!(
                "--plot {}: expected a file name ending in .svg or .png",
                p.display()
            ))
        })
    })
    .transpose()
}

/// The parser of an option whose values are the names of a library
/// enumeration ([`crate::named::Named`]): clap lists the names with their
/// help (`--help`, man pages, completions) and refuses any other value with
/// its "possible values" message; `FromStr` makes the value.
pub(crate) fn named<T>() -> impl clap::builder::TypedValueParser<Value = T>
where
    T: crate::named::Named + std::str::FromStr,
    T::Err: std::fmt::Debug,
{
    use clap::builder::TypedValueParser as _;
    let values = T::ALL
        .iter()
        .map(|v| clap::builder::PossibleValue::new(v.name()).help(v.help()));
    clap::builder::PossibleValuesParser::new(values).map(|name| {
        name.parse::<T>()
            .expect("clap accepts only the names of values")
    })
}

/// [`named`], also reading each old name of `old` (old, new) as its new
/// name: accepted, and not listed (`diff --format table`, now `text`).
pub(crate) fn named_or_old<T>(
    old: &'static [(&'static str, &'static str)],
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: crate::named::Named + std::str::FromStr,
    T::Err: std::fmt::Debug,
{
    use clap::builder::TypedValueParser as _;
    let values = T::ALL.iter().map(|v| {
        let value = clap::builder::PossibleValue::new(v.name()).help(v.help());
        // PossibleValue's aliases are hidden from help and completions.
        old.iter()
            .filter(|(_, new)| *new == v.name())
            .fold(value, |value, (old, _)| value.alias(*old))
    });
    clap::builder::PossibleValuesParser::new(values).map(move |name| {
        let name = old
            .iter()
            .find(|(o, _)| *o == name)
            .map_or(name.as_str(), |(_, new)| new);
        name.parse::<T>()
            .expect("clap accepts only the names of values and their old names")
    })
}

/// A positive finite number, for options such as `--spacing`.
pub(crate) fn positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(_) => Err(format!("`{text}` is not a positive finite number")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// Writes `bytes` to standard output. A reader that closed the pipe
/// (`trackprep … | head -1`) is [`crate::Error::ClosedPipe`], which ends the
/// run quietly; any other failure is an error.
pub(crate) fn print_out(bytes: impl AsRef<[u8]>) -> Result<(), crate::Error> {
    write_out(|w| w.write_all(bytes.as_ref()))
}

/// Runs `write` on buffered standard output and flushes it, with the errors of [`print_out`].
pub(crate) fn write_out(
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), crate::Error> {
    use std::io::Write;
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    write(&mut stdout)
        .and_then(|_| stdout.flush())
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::BrokenPipe => crate::Error::ClosedPipe,
            _ => crate::Error::io(std::path::Path::new("<standard output>"), e),
        })
}

/// Writes a line to standard error; a failure is ignored, as there is nowhere left to report it.
pub(crate) fn note(line: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// Writes a one-file result: to `out` (atomically, as a one-file output set
/// that must not replace any of `reads`), or to standard output when `out`
/// is absent or `-`.
pub(crate) fn emit(
    out: Option<&std::path::Path>,
    bytes: &[u8],
    reads: &[&std::path::Path],
) -> Result<(), crate::Error> {
    use crate::format::{Inputs, OutputLock, OutputSet};
    match out {
        Some(path) if !crate::input::file::is_stdin(path) => {
            let dir = path.parent().unwrap_or(std::path::Path::new(""));
            let lock = OutputLock::acquire(dir)?;
            let inputs = Inputs::of(reads.iter().copied());
            let mut set = OutputSet::new(&lock, &inputs);
            set.stage_bytes(path, bytes)?;
            set.commit().map(|_| ())
        }
        _ => print_out(bytes),
    }
}

/// A command line clap refuses, reported with trackprep's prefix
/// (`trackprep: error: …`, as every other error), exit code 2; help and
/// version requests are printed as clap prints them.
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    use std::io::IsTerminal;
    if !e.use_stderr() || e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        e.exit()
    }
    let styled = e.render();
    let text = match std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
        true => styled.ansi().to_string(),
        false => styled.to_string(),
    };
    note!("trackprep: {}", text.trim_end());
    ExitCode::from(crate::error::EXIT_ERROR)
}

/// Signals that would end the process without a word, turned into errors:
/// SIGXFSZ (a file-size limit, `ulimit -f`) becomes a write error (EFBIG),
/// which removes the temporary file and says so. SIGPIPE stays ignored, as
/// Rust sets it, so a closed pipe is an error value that [`print_out`] handles.
fn ignore_signals() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

/// The groups of the top-level command list, each with its commands in
/// order; a command no group names is listed under "Other commands".
const GROUPS: &[(&str, &[&str])] = &[
    ("Build and inspect", &["build", "plot", "inspect"]),
    (
        "Analysis",
        &[
            "check",
            "diff",
            "smooth",
            "trajectory",
            "quality",
            "irregularities",
        ],
    ),
    ("Conversion", &["convert", "export"]),
    ("Wheel-climb L/V (docs/lv.md)", &["lv", "climb", "criteria"]),
    ("Shell", &["completions", "man", "help"]),
];

/// The top-level help: clap's, with the commands listed by [`GROUPS`].
fn grouped_help_template(cmd: &clap::Command) -> String {
    let mut commands: Vec<(String, String)> = cmd
        .get_subcommands()
        .map(|s| {
            let about = s.get_about().map(|a| a.to_string()).unwrap_or_default();
            (s.get_name().to_string(), about)
        })
        .collect();
    // clap adds `help` when it builds the command, after this.
    commands.push((
        "help".into(),
        "Print this message or the help of the given subcommand(s)".into(),
    ));
    let width = commands.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    let line = |(name, about): &(String, String)| format!("  {name:width$}  {about}\n");
    let mut list = String::new();
    for (title, names) in GROUPS {
        let group: Vec<&(String, String)> = names
            .iter()
            .filter_map(|n| commands.iter().find(|(c, _)| c == n))
            .collect();
        if !group.is_empty() {
            list.push_str(&format!("{title}:\n"));
            group.into_iter().for_each(|c| list.push_str(&line(c)));
            list.push('\n');
        }
    }
    let others: Vec<&(String, String)> = commands
        .iter()
        .filter(|(c, _)| !GROUPS.iter().any(|(_, names)| names.contains(&c.as_str())))
        .collect();
    if !others.is_empty() {
        list.push_str("Other commands:\n");
        others.into_iter().for_each(|c| list.push_str(&line(c)));
        list.push('\n');
    }
    // Braces in the abouts would read as template tags.
    let list = list.replace('{', "(").replace('}', ")");
    format!("{{before-help}}{{about-with-newline}}\n{{usage-heading}} {{usage}}\n\n{list}Options:\n{{options}}{{after-help}}")
}

/// The command line as clap sees it: [`Cli`], with every option value allowed
/// to start with `-` where it is a number (`--station -5`, `--atol -1`, which
/// then gets its own range message instead of "unexpected argument"), and
/// the top-level command list grouped ([`GROUPS`]).
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    let cmd = Cli::command();
    let template = grouped_help_template(&cmd);
    cmd.help_template(template).mut_subcommands(|mut sub| {
        let ids: Vec<clap::Id> = sub
            .get_arguments()
            .filter(|a| a.get_action().takes_values())
            .map(|a| a.get_id().clone())
            .collect();
        for id in ids {
            sub = sub.mut_arg(id, |a| a.allow_negative_numbers(true));
        }
        sub
    })
}

/// Parses the process arguments, runs the command and reports any error on stderr.
pub fn main() -> ExitCode {
    use clap::FromArgMatches;
    ignore_signals();
    let matches = command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match matches {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    let result = match &cli.command {
        Command::Build(args) => build::run(args),
        Command::Diff(args) => diff::run(args),
        Command::Check(args) => check::run(args),
        Command::Smooth(args) => smooth::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Export(args) => export::run(args),
        Command::Inspect(args) => inspect::run(args),
        Command::Trajectory(args) => trajectory::run(args),
        Command::Lv(args) => lv::run_lv(args),
        Command::Climb(args) => lv::run_climb(args),
        Command::Criteria(args) => lv::run_criteria(args),
        Command::Irregularities(args) => irregularities::run(args),
        Command::Quality(args) => quality::run(args),
        Command::Completions(args) => shell::run_completions(args),
        Command::Man(args) => shell::run_man(args),
    };
    match result {
        Ok(code) => code,
        Err(crate::Error::ClosedPipe) => ExitCode::from(crate::error::EXIT_OK),
        Err(err) => {
            note!("trackprep: error: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}
