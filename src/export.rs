//! `export`: an MCAP file written by trackprep back to nodes.csv and joints.csv,
//! byte for byte what `build --format csv` writes for the same input.

use crate::columns::{node_header, NodeRow};
use crate::error::{Error, InputError};
use crate::output::csv::write_joints;
use crate::output::mcap::read::{check_contents, stream};
use crate::output::mcap::records::joint_from_json;
use crate::output::mcap::{JOINTS_TOPIC, NODES_TOPIC};
use crate::output::{Inputs, OutputLock, OutputSet};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Node messages decoded and formatted together, in parallel.
const BATCH_MESSAGES: usize = 16_384;

/// Raw node messages waiting to be decoded: their bytes end to end, and where each ends.
#[derive(Default)]
struct Batch {
    data: Vec<u8>,
    ends: Vec<usize>,
    /// Number of node messages before this batch.
    first: u64,
}

impl Batch {
    /// Decodes the batch in parallel and returns the CSV rows, or the first bad
    /// message; `last_s` is the s of the node before the batch, and becomes the
    /// batch's last (node records must come in strictly increasing s).
    fn to_csv(&self, last_s: &mut Option<f64>) -> Result<Vec<u8>, String> {
        let starts = std::iter::once(0).chain(self.ends.iter().copied());
        let spans: Vec<(usize, usize)> = starts.zip(self.ends.iter().copied()).collect();
        type Part = Result<(Vec<u8>, Option<(f64, f64)>), String>;
        let parts: Vec<Part> = spans
            .par_chunks(1024)
            .enumerate()
            .map(|(k, spans)| {
                let mut text = Vec::with_capacity(spans.len() * 480);
                let mut range: Option<(f64, f64)> = None;
                for (i, &(a, b)) in spans.iter().enumerate() {
                    let number = self.first + (k * 1024 + i) as u64 + 1;
                    let record: NodeRow = serde_json::from_slice(&self.data[a..b])
                        .map_err(|e| format!("node message {number}: {e}"))?;
                    let s = record.values[0];
                    if let Some((_, prev)) = range {
                        out_of_order(number, s, prev)?;
                    }
                    range = Some((range.map_or(s, |r| r.0), s));
                    record.push_csv(&mut text);
                }
                Ok((text, range))
            })
            .collect();
        let mut out = Vec::new();
        for (k, part) in parts.into_iter().enumerate() {
            let (text, range) = part?;
            if let Some((first, last)) = range {
                if let Some(prev) = *last_s {
                    out_of_order(self.first + (k * 1024) as u64 + 1, first, prev)?;
                }
                *last_s = Some(last);
            }
            out.extend_from_slice(&text);
        }
        Ok(out)
    }
}

/// An error if node message `number` at `s` does not come after the node at `prev`.
fn out_of_order(number: u64, s: f64, prev: f64) -> Result<(), String> {
    if s > prev {
        Ok(())
    } else {
        Err(format!(
            "node message {number}: s = {s} m does not follow the previous node's s = {prev} m \
             (node records must be in strictly increasing s: the file is damaged)"
        ))
    }
}

/// Writes `<stem>.nodes.csv` and `<stem>.joints.csv` from the MCAP file `mcap`
/// (`<stem>` being its file stem, which `build` makes the input's name) into
/// `out_dir`, by default the MCAP file's folder, as one output set. Returns the paths written.
///
/// The node file streams while the MCAP file is read; node records must come
/// in increasing s and both channels must hold as many messages as the file's
/// metadata says. A corrupt, truncated or incomplete MCAP file leaves no
/// output behind.
pub fn export_csv(mcap: &Path, out_dir: Option<&Path>) -> Result<Vec<PathBuf>, Error> {
    let lock = OutputLock::acquire(&crate::build::output_dir(mcap, out_dir))?;
    let inputs = Inputs::of([mcap]);
    let mut set = OutputSet::new(&lock, &inputs);
    let stem = mcap
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "track".into());
    let nodes_path = set.path(&format!("{stem}.nodes.csv"));
    let joints_path = set.path(&format!("{stem}.joints.csv"));
    set.check(&nodes_path)?;
    set.check(&joints_path)?;
    let joints = set.stage(&nodes_path, |w| {
        let io = |e: std::io::Error| e.to_string();
        w.write_all(node_header().as_bytes())
            .map_err(|e| Error::io(&nodes_path, e))?;
        w.write_all(b"\n").map_err(|e| Error::io(&nodes_path, e))?;
        let mut batch = Batch::default();
        let mut joints = Vec::new();
        let mut last_s = None;
        let mut flush = |batch: &mut Batch, w: &mut crate::output::TempWriter| {
            let text = batch.to_csv(&mut last_s)?;
            w.write_all(&text).map_err(io)?;
            batch.first += batch.ends.len() as u64;
            batch.data.clear();
            batch.ends.clear();
            Ok::<(), String>(())
        };
        let summary = stream(mcap, |topic, _, data| match topic {
            NODES_TOPIC => {
                batch.data.extend_from_slice(data);
                batch.ends.push(batch.data.len());
                if batch.ends.len() >= BATCH_MESSAGES {
                    flush(&mut batch, w)?;
                }
                Ok(())
            }
            JOINTS_TOPIC => {
                let value = serde_json::from_slice(data).map_err(|e| e.to_string())?;
                joints.push(joint_from_json(&value)?);
                Ok(())
            }
            _ => Ok(()),
        })?;
        flush(&mut batch, w).map_err(|m| Error::from(InputError::new(mcap, 0, 0, m)))?;
        check_contents(mcap, &summary)?;
        Ok(joints)
    })?;
    if let Some(w) = joints.windows(2).find(|w| w[1].s <= w[0].s) {
        return Err(InputError::new(
            mcap,
            0,
            0,
            format!(
                "joint at s = {} m follows the joint at s = {} m: joint records must be in increasing s (the file is damaged)",
                w[1].s, w[0].s
            ),
        )
        .into());
    }
    set.stage(&joints_path, |w| {
        write_joints(&joints, w)
            .map(|_| ())
            .map_err(|e| Error::io(&joints_path, e))
    })?;
    set.commit()
}
