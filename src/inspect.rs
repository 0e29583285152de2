//! `inspect`: what a node file, a joints report, an MCAP or a Parquet file holds.

use crate::error::{Error, InputError};
use crate::format::csv::{csv_kind, CsvKind, NodeReader};
use crate::format::mcap::read::read_joints;
use crate::input::file::{open_input, read_line_bounded};
use crate::number::format_f64;
use crate::report::{summary, JointRow};
use std::fmt::Write as _;
use std::io::{BufReader, Read};
use std::path::Path;

/// A human description of `path`: for MCAP its channels (schema, encoding,
/// message count), the run's metadata and the joints; for a joints report
/// the joints; for a node file the node count, the s range and the segments.
pub fn describe(path: &Path) -> Result<String, Error> {
    if let Some(kind) = crate::input::import::FileKind::of(path) {
        return describe_alignments(path, kind);
    }
    let mut magic = [0u8; 8];
    let mut file = open_input(path)?;
    let n = file.read(&mut magic).map_err(|e| Error::io(path, e))?;
    // A Parquet file whose first bytes are damaged still has the name or the closing magic.
    let named_parquet = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
        || ends_with_parquet_magic(&mut file);
    if n >= 5 && &magic[..5] == b"\x89MCAP" {
        describe_mcap(path)
    } else if n >= 4 && &magic[..4] == b"PAR1" {
        describe_parquet(path, file)
    } else if named_parquet {
        Err(InputError::new(
            path,
            0,
            0,
            "cannot be read as a Parquet file: it does not start with Parquet's magic bytes `PAR1` (the file is damaged, or not Parquet)",
        )
        .into())
    } else {
        describe_csv(path)
    }
}

/// Whether `file` ends with Parquet's magic bytes.
fn ends_with_parquet_magic(file: &mut std::fs::File) -> bool {
    use std::io::{Seek, SeekFrom};
    let mut tail = [0u8; 4];
    file.seek(SeekFrom::End(-4)).is_ok() && file.read_exact(&mut tail).is_ok() && &tail == b"PAR1"
}

fn describe_mcap(path: &Path) -> Result<String, Error> {
    let (summary, joints) = read_joints(path)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: MCAP written by {}",
        path.display(),
        summary.library
    );
    let _ = writeln!(out, "\nchannels:");
    let width = summary
        .channels
        .iter()
        .map(|c| c.topic.len())
        .max()
        .unwrap_or(0);
    for c in &summary.channels {
        // Say which encoding is which: `(protobuf, protobuf)` did not.
        let _ = writeln!(
            out,
            "  {:width$}  {:>9} {:<8}  {} (schema encoding {}, message encoding {})",
            c.topic,
            c.messages,
            crate::report::plural(c.messages as usize, "message", "messages"),
            c.schema,
            c.schema_encoding,
            c.message_encoding
        );
    }
    for (name, values) in &summary.metadata {
        let _ = writeln!(out, "\nmetadata `{name}`:");
        for (k, v) in values {
            let _ = writeln!(out, "  {k} = {v}");
        }
    }
    let _ = writeln!(out, "\njoints:");
    out.push_str(&summary_indented(&joints));
    Ok(out)
}

/// A Parquet file's table from its footer: who wrote it, rows and row
/// groups, and each column's type, nulls and unit; for a file trackprep
/// wrote, its checksums verified (every column chunk read) and its columns
/// checked against its table's, a damaged file refused.
fn describe_parquet(path: &Path, mut file: std::fs::File) -> Result<String, Error> {
    use crate::format::parquet::{entry, table_of, verify, CHECKSUMS_KEY};
    use parquet::file::reader::FileReader;
    let reader =
        crate::format::parquet::open(path, file.try_clone().map_err(|e| Error::io(path, e))?)?;
    if entry(&reader, "trackprep.file").is_some() {
        table_of(path, &reader)?;
    }
    let checksums = match verify(path, &reader, &mut file)? {
        Some(v) => format!(
            "checksums: the CRC-32 of all {} column {} in {} {} match (each page carries its own CRC-32 too)",
            v.chunks,
            crate::report::plural(v.chunks, "chunk", "chunks"),
            v.row_groups,
            crate::report::plural(v.row_groups, "row group", "row groups"),
        ),
        None => format!("checksums: none (no `{CHECKSUMS_KEY}` entry): the values are not verified"),
    };
    let meta = reader.metadata();
    let file_meta = meta.file_metadata();
    let kv: Vec<(String, String)> = file_meta
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let get = |key: &str| kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: Parquet{} written by {}",
        path.display(),
        get("trackprep.file").map_or(String::new(), |t| format!(" {t} table")),
        file_meta.created_by().unwrap_or("an unnamed writer")
    );
    let compressed: i64 = (0..meta.num_row_groups())
        .map(|g| meta.row_group(g).compressed_size())
        .sum();
    let _ = writeln!(
        out,
        "{} rows in {} {}, {} compressed",
        file_meta.num_rows(),
        meta.num_row_groups(),
        crate::report::plural(meta.num_row_groups(), "row group", "row groups"),
        crate::input::file::human_bytes(compressed.max(0) as u64)
    );
    let _ = writeln!(out, "{checksums}");
    let _ = writeln!(
        out,
        "
columns:"
    );
    let columns = file_meta.schema_descr().columns();
    let width = columns.iter().map(|c| c.name().len()).max().unwrap_or(0);
    for (i, c) in columns.iter().enumerate() {
        let nulls: Option<u64> = (0..meta.num_row_groups())
            .map(|g| {
                meta.row_group(g)
                    .column(i)
                    .statistics()
                    .and_then(|s| s.null_count_opt())
            })
            .sum();
        let unit = get(&format!("{}.unit", c.name()))
            .or_else(|| {
                // Joint columns carry the unit of their quantity (`c_h_left` → `c_h.unit`).
                let stem = c.name().rsplit_once('_').map(|(stem, _)| stem)?;
                get(&format!("{stem}.unit"))
            })
            .unwrap_or("");
        let _ = writeln!(
            out,
            "  {:width$}  {:<10} {:>9} nulls  {unit}",
            c.name(),
            format!("{:?}", c.physical_type()).to_lowercase(),
            nulls.map_or("?".to_string(), |n| n.to_string()),
        );
    }
    Ok(out)
}

fn summary_indented(joints: &[JointRow]) -> String {
    summary(joints, crate::report::JointLimit::Worst(10))
        .lines()
        .map(|l| format!("  {l}\n"))
        .collect()
}

fn describe_csv(path: &Path) -> Result<String, Error> {
    let mut reader = BufReader::new(open_input(path)?);
    let mut line = Vec::new();
    read_line_bounded(&mut reader, &mut line, path, 1)?;
    let header = std::str::from_utf8(&line).map_err(|_| {
        Error::from(InputError::new(
            path,
            1,
            1,
            "not UTF-8 text: expected a trackprep CSV, MCAP or Parquet file",
        ))
    })?;
    match csv_kind(header) {
        Some(CsvKind::Joints) => {
            let joints = crate::format::csv::read_joints(path)?;
            Ok(format!(
                "{}: joints report, {}\n\n{}",
                path.display(),
                crate::report::counted(joints.len(), "joint", "joints"),
                summary_indented(&joints)
            ))
        }
        Some(CsvKind::Nodes) => describe_nodes(path),
        None => Err(InputError::new(
            path,
            1,
            1,
            "not a trackprep file: expected an MCAP or Parquet file, or a CSV with the nodes.csv or joints.csv header",
        )
        .into()),
    }
}

/// Segments listed by name in a node file's description.
const SEGMENTS_LISTED: usize = 50;

fn describe_nodes(path: &Path) -> Result<String, Error> {
    let (mut count, mut first, mut last) = (0u64, None, None);
    let mut segments: Vec<(usize, &'static str, u64)> = Vec::new();
    let (mut segment_count, mut last_segment) = (0u64, None);
    // trackprep's one node-file reader: every field checked against its column.
    for row in NodeReader::open(path)? {
        let row = row?;
        let (segment, kind) = (row.segment, row.kind.name());
        // Only the first rows are listed, so only they are kept: memory stays flat.
        if last_segment != Some(segment) {
            last_segment = Some(segment);
            segment_count += 1;
            if segments.len() < SEGMENTS_LISTED {
                segments.push((segment, kind, 1));
            }
        } else if segment_count as usize <= SEGMENTS_LISTED {
            if let Some((_, _, n)) = segments.last_mut() {
                *n += 1;
            }
        }
        first.get_or_insert(row.s());
        last = Some(row.s());
        count += 1;
    }
    let mut out = format!(
        "{}: node file, {}",
        path.display(),
        crate::report::counted(count as usize, "node", "nodes")
    );
    if let (Some(a), Some(b)) = (first, last) {
        let _ = write!(out, ", s from {} to {} m", format_f64(a), format_f64(b));
    }
    let _ = writeln!(
        out,
        ", {}",
        crate::report::counted(segment_count as usize, "segment", "segments")
    );
    for (seg, kind, n) in &segments {
        let _ = writeln!(out, "  segment {seg:>4}  {kind:<8} {n:>9} nodes");
    }
    if segment_count as usize > SEGMENTS_LISTED {
        let _ = writeln!(
            out,
            "  … {} more segments",
            segment_count as usize - SEGMENTS_LISTED
        );
    }
    Ok(out)
}

/// An IFC or LandXML file's alignments: name, stations and length, the
/// segment types of each layout, and the closure of the horizontal segments.
fn describe_alignments(path: &Path, kind: crate::input::import::FileKind) -> Result<String, Error> {
    let file = crate::input::import::read_file(path, kind)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let names = crate::input::import::output_names(&stem, &file.alignments);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {}, {} {}",
        path.display(),
        file.schema,
        file.alignments.len(),
        crate::report::plural(file.alignments.len(), "alignment", "alignments")
    );
    for (a, name) in file.alignments.iter().zip(&names) {
        let (first, last) = a.stations();
        let _ = writeln!(
            out,
            "\nalignment {} → {name}.*: stations {} … {} m, {} m in plan",
            a.label(),
            // To the mm, as build's summary: 3700 m, not 3699.9999966800583 m.
            crate::number::millimetres(first),
            crate::number::millimetres(last),
            crate::number::millimetres(last - first)
        );
        let mut counts: Vec<(String, usize)> = Vec::new();
        for t in &a.horizontal_types {
            match counts.iter_mut().find(|(n, _)| n == t) {
                Some((_, c)) => *c += 1,
                None => counts.push((t.clone(), 1)),
            }
        }
        let types: Vec<String> = counts.iter().map(|(t, c)| format!("{c} {t}")).collect();
        let _ = writeln!(
            out,
            "  horizontal: {} {} ({})",
            a.horizontal.len(),
            crate::report::plural(a.horizontal.len(), "segment", "segments"),
            types.join(", ")
        );
        let _ = writeln!(
            out,
            "  vertical: {} {}{}",
            a.vertical.len(),
            crate::report::plural(a.vertical.len(), "segment", "segments"),
            if a.vertical.is_empty() { " (flat)" } else { "" }
        );
        let _ = writeln!(
            out,
            "  cant: {} {}{}",
            a.cant.len(),
            crate::report::plural(a.cant.len(), "segment", "segments"),
            if a.cant.is_empty() { " (none)" } else { "" }
        );
        match a.track_input(path, name, &Default::default()) {
            Ok(input) => {
                let (text, _) =
                    crate::input::closure::alignment_report(&a.label(), &input, 1e-3, 1e-6);
                for line in text.lines() {
                    let _ = writeln!(out, "  {line}");
                }
            }
            Err(e) => {
                let _ = writeln!(out, "  not buildable: {e}");
            }
        }
    }
    Ok(out)
}
