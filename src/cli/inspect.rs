//! `trackprep inspect`: what a trackprep file holds.

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `trackprep inspect`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// A file written by trackprep (`<name>.mcap`, `<name>.nodes.csv`, `<name>.joints.csv` or their `.parquet` forms), or an
    /// IFC 4.3 or LandXML alignment file (its alignments, lengths, segment types and closure).
    pub input: PathBuf,
}

/// Runs `trackprep inspect`.
pub fn run(args: &InspectArgs) -> Result<ExitCode, crate::Error> {
    super::print_out(crate::inspect::describe(&args.input)?)?;
    Ok(ExitCode::SUCCESS)
}
