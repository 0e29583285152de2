//! `trackprep build`: one track, one command.

use super::{OutputArgs, SettingsArgs};
use crate::build::{Build, Built, Progress};
use crate::report::JointLimit;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep build`.
#[derive(Debug, Args)]
#[command(
    after_help = "Writes <name>.nodes.csv (one row per node) and <name>.joints.csv \
(left/right limits and jumps at every joint), or <name>.mcap with --format mcap, \
<name>.nodes.parquet and <name>.joints.parquet with --format parquet, \
and <name>.ancf.csv with --ancf (docs/ancf.md), \
<name> being the input's file stem, all or none of them. \
Options given here override the TOML file's [settings]. Transition shapes, vertical \
laws, stationing and bank interpolation: docs/transitions.md. An IFC 4.3 or LandXML \
file gives one set per alignment, <name>.<alignment>.nodes.csv … where it holds \
several (docs/import.md).

Examples:
  trackprep build data/table1.toml -o out                          # out/table1.nodes.csv, out/table1.joints.csv
  trackprep build data/surveys/si.csv --spacing 0.25 --format csv,parquet -o out
  trackprep build data/import/two_alignments.xml --rails -o out/import   # a set per alignment, with both rails"
)]
pub struct BuildArgs {
    /// Track input: a TOML track file (.toml), a CSV segment table
    /// (columns s [m], curvature [1/m], superelevation [m], optional theta [rad] or grade [-],
    /// and the shapes of docs/transitions.md: transition, cant_transition, h [m], vertical, c_v [1/m]),
    /// an IFC 4.3 file (.ifc) or a LandXML file (.xml); `-` reads a table or TOML file from standard input.
    pub input: PathBuf,
    /// Of an IFC or LandXML file, build only the alignment of this name.
    #[arg(long, value_name = "NAME")]
    pub alignment: Option<String>,
    /// Warn where an IFC or LandXML segment starts farther than this from the end of the one before it [m].
    #[arg(long, value_name = "M", default_value_t = 1e-3, value_parser = super::positive)]
    pub closure_tolerance: f64,
    /// Warn where an IFC or LandXML segment's start direction differs more than this from the end of the one before it [rad].
    #[arg(long, value_name = "RAD", default_value_t = 1e-6, value_parser = super::positive)]
    pub closure_angle: f64,
    /// Refuse (exit 2, nothing written) an IFC or LandXML file whose closure warns: a segment misfit beyond --closure-tolerance or --closure-angle.
    #[arg(long)]
    pub strict: bool,
    /// Folder for the output files [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Irregularities the rails carry (with --rails): a series by station, as `quality --irregularities` reads it (docs/irregularities.md).
    #[arg(long, value_name = "FILE.csv", requires = "rails")]
    pub irregularities: Option<PathBuf>,
    /// The layout of the irregularities file (a TOML file, as for `quality`).
    #[arg(long, value_name = "FILE.toml", requires = "irregularities")]
    pub irregularities_layout: Option<PathBuf>,
    /// Track settings.
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Output formats.
    #[command(flatten)]
    pub output: OutputArgs,
    /// Also write <name>.ancf.csv: the track as fully parameterized ANCF beam elements (r, t, n_t, b_t per node) with each element's error bounds (docs/ancf.md).
    #[arg(long)]
    pub ancf: bool,
    /// Joints the summary shows: `all`, or at most N per cause (what changes
    /// there: horizontal, vertical, cant), the worst of each (once `--joints`,
    /// which `smooth` uses for the joints it blends; still read here).
    #[arg(
        long = "summary-joints",
        alias = "joints",
        value_name = "N|all",
        default_value = "10"
    )]
    pub joints: JointLimit,
    /// Warnings.
    #[command(flatten)]
    pub warnings: super::WarningArgs,
    /// Print no summary and no progress bar (warnings, as --warnings says, and errors still go to standard error).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep build`.
pub fn run(args: &BuildArgs) -> Result<ExitCode, crate::Error> {
    let overrides = args.settings.overrides();
    let mut output = args.output.options();
    output.ancf = args.ancf;
    // indicatif draws only on a terminal; `-q` or a pipe shows nothing.
    let bar = match args.quiet {
        true => indicatif::ProgressBar::hidden(),
        false => progress_bar(),
    };
    let report = |p: Progress| {
        bar.set_length(p.total);
        bar.set_position(p.done);
    };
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
    let mut build = Build::new(&args.input)
        .irregularities(measured)
        .overrides(overrides)
        .alignment(args.alignment.as_deref())
        .strict(
            args.strict
                .then_some((args.closure_tolerance, args.closure_angle)),
        )
        .output(output)
        .progress(&report)
        .summary_joints(args.joints);
    if let Some(dir) = &args.out {
        build = build.out_dir(dir);
    }
    let built = build.run();
    bar.finish_and_clear();
    let Built {
        outcomes,
        alignments,
    } = built?;
    let mut text = String::new();
    for (k, outcome) in outcomes.iter().enumerate() {
        let closure = alignments.get(k).map(|a| {
            crate::input::closure::alignment_report(
                &a.label(),
                &outcome.input,
                args.closure_tolerance,
                args.closure_angle,
            )
        });
        let mut warnings = outcome.warnings.clone();
        if let Some((_, closure_warnings)) = &closure {
            warnings.extend(closure_warnings.iter().cloned());
        }
        for w in crate::report::grouped(&warnings, args.warnings.warnings) {
            note!("trackprep: warning: {}: {w}", outcome.input.name);
        }
        if args.quiet {
            continue;
        }
        let settings = &outcome.input.settings;
        if k > 0 {
            text.push('\n');
        }
        text.push_str(&format!(
            "{}: {}, {} m, {} at ≤ {} m spacing\n",
            outcome.input.name,
            crate::report::counted(outcome.segments, "segment", "segments"),
            // To the mm, as the joints' stations: 3700 m, not 3699.9999966800583 m.
            crate::number::millimetres(outcome.length),
            crate::report::counted(outcome.node_count, "node", "nodes"),
            crate::number::format_f64(settings.spacing)
        ));
        for path in &outcome.written {
            text.push_str(&format!("wrote {}\n", path.display()));
        }
        if let Some(e) = outcome.ancf.and_then(|a| a.largest) {
            text.push_str(&format!(
                "ANCF elements: stated error at most {} m (centreline), {} m (rails)\n",
                crate::number::three_digits_with_exponent(e.centre),
                crate::number::three_digits_with_exponent(e.rail)
            ));
        }
        if let Some((table, _)) = &closure {
            text.push_str(table);
        }
        text.push('\n');
        text.push_str(&outcome.joints.text());
        if let Some((joint, rail)) = &outcome.worst_rail_kink {
            text.push_str(&crate::rails::kink_summary(joint, *rail));
        }
    }
    if !args.quiet {
        super::print_out(text)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The bar of a long build on a terminal: nodes written, rate and time left.
fn progress_bar() -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {human_pos}/{human_len} nodes, {rate}, {eta} left",
        )
        .map(|style| {
            style.with_key(
                "rate",
                |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.1} M nodes/s", state.per_sec() / 1e6);
                },
            )
        })
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}
