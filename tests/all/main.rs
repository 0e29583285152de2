//! The end-to-end tests, built as one test binary (as ripgrep's are): one
//! link instead of one per file, and the helpers of [`util`] compiled once.
//! `cargo test --test all cli::` runs the tests of one file.

mod util;

mod ancf;
mod check;
mod cli;
mod convert;
mod crash;
mod diff;
mod docs;
mod first_use;
mod geometry;
mod hostile;
mod import_cli;
mod import_ifc;
mod import_landxml;
mod irregularities;
mod lv;
mod mcap;
mod parquet;
mod placement;
mod plot;
mod properties;
mod rails;
mod robustness;
mod smooth;
mod trajectory;
mod transitions;
