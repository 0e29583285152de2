//! `trackprep convert`: many survey files, in parallel, to segment tables, node files and joint reports.

use super::{positive, OutputArgs, SettingsArgs};
use crate::columns::Q;
use crate::convert::batch::{self, Progress, Status};
use crate::convert::layout::{Layout, Mapping};
use crate::convert::sampled::FitOptions;
use crate::convert::Options;
use crate::error::{EXIT_FAILURE, EXIT_OK};
use crate::number::three_digits_with_exponent;
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep convert`.
#[derive(Debug, Args)]
#[command(after_help = "\
Each source file becomes, in --out: <name>.table.csv (the segment table read or fitted, \
SI columns), <name>.nodes.csv and <name>.joints.csv (or <name>.mcap with --format mcap). \
A CSV file is read with the layout that knows most of its header: the --layout mapping \
file's, then si (s, curvature|degree|radius, superelevation, [theta|grade]), metric \
(chainage km+m, radius m, cant mm, [gradient ‰]) or us (station 100 ft+ft, degree chord, \
superelevation in, [grade %]). A .toml file is a trackprep track file. An .ifc or .xml \
file is an IFC 4.3 or LandXML alignment file: each of its alignments is built, with no \
<name>.table.csv (docs/import.md).

With --dataset (and --format parquet), the Parquet outputs are also one Hive-partitioned \
dataset in --out: nodes/line=<name>/part-0.parquet, joints/line=<name>/part-0.parquet (the same \
bytes as <name>.nodes.parquet and <name>.joints.parquet; <name> percent-encoded as Hive does), \
which DuckDB, polars and Spark read as one table with a `line` column.

Files whose outputs are all at least as new as the file (and the mapping file) and were \
converted from this very file are skipped unless --force. A file's outputs are written as \
one set (all or none); no output may replace a file the batch reads.

Exit codes: 0 every file converted or up to date, 1 some files failed (each is listed with \
file:line:column and its error), 2 usage error (bad option, no files, unreadable mapping file, \
an output that would replace an input).

See docs/convert.md.

Examples:
  trackprep convert data/surveys -o out/batch                      # every .csv and .toml file of the folder
  trackprep convert 'data/surveys/*.csv' --format csv,parquet -j 2 -o out/batch2
  trackprep convert data/car_export/line_b.csv --layout data/car_export/layout.toml -o out/car")]
pub struct ConvertArgs {
    /// Survey files, folders (their .csv, .toml, .ifc and .xml files, not trackprep's own outputs) and globs (quote them: 'surveys/*.csv').
    #[arg(required = true, value_name = "SOURCES")]
    pub sources: Vec<String>,
    /// Folder for all outputs (created if needed).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Mapping file (TOML) declaring the columns, units and kind of the batch's files.
    #[arg(long, value_name = "FILE")]
    pub layout: Option<PathBuf>,
    /// Every CSV file is sampled geometry (one row per measurement), fitted to a segment table.
    #[arg(long)]
    pub sampled: bool,
    /// Files converted at once [default: one per core; at most 4 per core].
    #[arg(long, short, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// Convert files even when their outputs are up to date.
    #[arg(long)]
    pub force: bool,
    /// Output formats.
    #[command(flatten)]
    pub output: OutputArgs,
    /// Track settings.
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Spacing of candidate change points of the sampled fit, in metres, before refinement.
    #[arg(long, value_name = "M", default_value = "3", value_parser = positive, allow_negative_numbers = true)]
    pub fit_grid: f64,
    /// Multiplier of the sampled fit's penalty per change point (larger: fewer segments).
    #[arg(long, value_name = "X", default_value = "1", value_parser = positive, allow_negative_numbers = true)]
    pub fit_penalty: f64,
    /// Report quantity whose largest |jump| names each file's worst joint.
    #[arg(long, value_name = "QUANTITY", default_value = "phi_frenet", value_parser = str::parse::<Q>)]
    pub worst: Q,
    /// Warn where an IFC or LandXML segment starts farther than this from the end of the one before it [m].
    #[arg(long, value_name = "M", default_value_t = crate::convert::CLOSURE_TOLERANCES.0, value_parser = positive)]
    pub closure_tolerance: f64,
    /// Warn where an IFC or LandXML segment's start direction differs more than this from the end of the one before it [rad].
    #[arg(long, value_name = "RAD", default_value_t = crate::convert::CLOSURE_TOLERANCES.1, value_parser = positive)]
    pub closure_angle: f64,
    /// Also write the Parquet outputs as one Hive-partitioned dataset: <table>/line=<name>/part-0.parquet for nodes and joints (and the rails), read as one table with a `line` column by DuckDB, polars and Spark (needs --format parquet; docs/convert.md).
    #[arg(long)]
    pub dataset: bool,
    /// Warnings (in the summary, after the file they are about).
    #[command(flatten)]
    pub warnings: super::WarningArgs,
    /// No progress lines or bar; the summary is still printed.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep convert`: the summary on stdout, failures and progress on
/// stderr; exit 0 if every file converted or was up to date, 1 if some failed.
pub fn run(args: &ConvertArgs) -> Result<ExitCode, crate::Error> {
    let mapping = match &args.layout {
        Some(path) => Some(Mapping {
            path: path.clone(),
            layout: Layout::read_mapping(path)?,
        }),
        None => None,
    };
    if args.dataset && !args.output.format.contains(&crate::build::Format::Parquet) {
        return Err(crate::ArgumentError::new(
            "dataset",
            "partitions the Parquet outputs: it needs ",
        )
        .and("format")
        .then(" parquet (or a list with it, such as csv,parquet)")
        .into());
    }
    let options = Options {
        out_dir: args.out.clone(),
        overrides: args.settings.overrides(),
        output: args.output.options(),
        mapping,
        sampled: args.sampled,
        fit: FitOptions {
            grid: args.fit_grid,
            penalty: args.fit_penalty,
        },
        force: args.force,
        jobs: args.jobs.map(usize::from),
        worst: args.worst,
        closure: (args.closure_tolerance, args.closure_angle),
        dataset: args.dataset,
    };
    let files = batch::expand_sources(&args.sources, args.layout.as_deref())?;
    let progress = if args.quiet {
        Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        Progress::Bar
    } else {
        Progress::Lines
    };
    let results = batch::run(&files, &options, progress)?;
    let mut text = batch::summary(&results, options.worst);
    for r in &results {
        if let Status::Converted(c) = &r.status {
            // Grouped per track, as build prints them; named by the track where the file holds several.
            let mut tracks: Vec<&Option<String>> = Vec::new();
            for (name, _) in &c.warnings {
                if !tracks.contains(&name) {
                    tracks.push(name);
                }
            }
            for name in tracks {
                let of: Vec<crate::report::Warning> = c
                    .warnings
                    .iter()
                    .filter(|(n, _)| n == name)
                    .map(|(_, w)| w.clone())
                    .collect();
                for line in crate::report::grouped(&of, args.warnings.warnings) {
                    match name {
                        Some(name) => text
                            .push_str(&format!("{}: warning: {name}: {line}\n", r.path.display())),
                        None => text.push_str(&format!("{}: warning: {line}\n", r.path.display())),
                    }
                }
            }
            if let Some(fit) = &c.fit {
                let parts: Vec<String> = fit
                    .residuals
                    .iter()
                    .map(|x| {
                        format!(
                            "{} rms {} (max {}, noise {})",
                            x.name,
                            three_digits_with_exponent(x.rms),
                            three_digits_with_exponent(x.max),
                            three_digits_with_exponent(x.noise)
                        )
                    })
                    .collect();
                text.push_str(&format!(
                    "{}: fit of {} samples: {}\n",
                    r.path.display(),
                    fit.samples,
                    parts.join(", ")
                ));
            }
        }
    }
    let failed: Vec<_> = results.iter().filter(|r| r.failed()).collect();
    for r in &failed {
        if let Status::Failed(e) = &r.status {
            note!("trackprep: error: {e}");
        }
    }
    let count = |f: fn(&Status) -> bool| results.iter().filter(|r| f(&r.status)).count();
    text.push_str(&format!(
        "{} {}: {} converted, {} up to date, {} failed\n",
        results.len(),
        crate::report::plural(results.len(), "file", "files"),
        count(|s| matches!(s, Status::Converted(_))),
        count(|s| matches!(s, Status::UpToDate)),
        failed.len()
    ));
    super::print_out(text)?;
    Ok(ExitCode::from(if failed.is_empty() {
        EXIT_OK
    } else {
        EXIT_FAILURE
    }))
}
