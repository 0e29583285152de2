//! `trackprep build`: one track, one command.

use super::{OutputArgs, SettingsArgs};
use crate::build::{build_with_progress, Progress};
use crate::report::{summary, warnings, JointLimit};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep build`.
#[derive(Debug, Args)]
#[command(
    after_help = "Writes <name>.nodes.csv (one row per node) and <name>.joints.csv \
(left/right limits and jumps at every joint), or <name>.mcap with --format mcap, \
<name> being the input's file stem, all or none of them. \
Options given here override the TOML file's [settings]. Transition shapes, vertical \
laws, stationing and bank interpolation: docs/transitions.md."
)]
pub struct BuildArgs {
    /// Track input: a TOML track file (.toml) or a CSV segment table
    /// (columns s [m], curvature [1/m], superelevation [m], optional theta [rad] or grade [-],
    /// and the shapes of docs/transitions.md: transition, cant_transition, h [m], vertical, c_v [1/m]).
    pub input: PathBuf,
    /// Folder for the output files [default: the input's folder].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Track settings.
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Output formats.
    #[command(flatten)]
    pub output: OutputArgs,
    /// Joints the summary shows: `all`, or at most N per cause (what changes
    /// there: horizontal, vertical, cant), the worst of each.
    #[arg(long, value_name = "N|all", default_value = "10")]
    pub joints: JointLimit,
    /// Print no summary and no progress bar (warnings and errors still go to standard error).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep build`.
pub fn run(args: &BuildArgs) -> Result<ExitCode, crate::Error> {
    let overrides = args.settings.overrides();
    let output = args.output.options();
    // indicatif draws only on a terminal; `-q` or a pipe shows nothing.
    let bar = match args.quiet {
        true => indicatif::ProgressBar::hidden(),
        false => progress_bar(),
    };
    let report = |p: Progress| {
        bar.set_length(p.total);
        bar.set_position(p.done);
    };
    let outcome = build_with_progress(
        &args.input,
        &overrides,
        args.out.as_deref(),
        &output,
        &report,
    );
    bar.finish_and_clear();
    let outcome = outcome?;
    for warning in warnings(&outcome.input.track()) {
        note!("trackprep: warning: {}: {warning}", outcome.input.name);
    }
    if !args.quiet {
        let settings = &outcome.input.settings;
        let mut text = format!(
            "{}: {} segments, {} m, {} nodes at ≤ {} m spacing\n",
            outcome.input.name,
            outcome.segments,
            crate::number::format_f64(outcome.length),
            outcome.node_count,
            crate::number::format_f64(settings.spacing)
        );
        for path in &outcome.written {
            text.push_str(&format!("wrote {}\n", path.display()));
        }
        text.push('\n');
        text.push_str(&summary(&outcome.joints, args.joints));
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
