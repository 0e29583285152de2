//! trackprep's file formats, written and read back: CSV ([`csv`]; the ANCF
//! mesh, written only, [`ancf`]), MCAP ([`mcap`]) and Parquet ([`parquet`];
//! a batch's Parquet files also as one partitioned dataset, [`dataset`]),
//! and the output set they are written as ([`set`]). The writers format what
//! the mesh and the report give, never recompute geometry; the readers serve
//! inspect, export and diff.

pub mod ancf;
pub mod csv;
pub mod dataset;
pub mod mcap;
pub mod parquet;
pub mod set;

pub use crate::number;
pub use set::{Inputs, OutputLock, OutputSet, TempWriter, Writeback};
