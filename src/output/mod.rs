//! Writers: they format what the mesh and the report give, never recompute geometry.

pub mod columns;
pub mod csv;
pub mod mcap;
pub mod number;
pub mod set;

pub use set::{Inputs, OutputLock, OutputSet, TempWriter};
