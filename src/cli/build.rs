//! `trackprep build`: one track, one command.

use super::{OutputArgs, SettingsArgs};
use crate::build::build;
use crate::report::summary;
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
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `trackprep build`.
pub fn run(args: &BuildArgs) -> Result<ExitCode, crate::Error> {
    let overrides = args.settings.overrides();
    let output = args.output.options();
    let outcome = build(&args.input, &overrides, args.out.as_deref(), &output)?;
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
        text.push_str(&summary(&outcome.joints));
        super::print_out(text)?;
    }
    Ok(ExitCode::SUCCESS)
}
