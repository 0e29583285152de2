//! Writing a track as MCAP: streamed, chunked, compressed, deterministic.

use super::records::{joint_schema, joint_to_json, node_schema};
use super::{
    foxglove, log_time, log_time_origin, proto, Compression, Encoding, FRAMES_TOPIC,
    FRENET_FRAMES_TOPIC, JOINTS_TOPIC, METADATA_NAME, NODES_TOPIC, SCENE_TOPIC,
};
use crate::columns::{NodeRow, NODE_COLUMNS};
use crate::error::Error;
use crate::input::TrackInput;
use crate::mesh::{Mesh, Node};
use crate::number::format_f64;
use crate::output::TempWriter;
use crate::report::JointRow;
use mcap::records::{MessageHeader, Metadata};
use std::collections::BTreeMap;
use std::path::Path;

/// Most points of the centerline line strip (the line is the nodes, thinned evenly).
const MAX_LINE_POINTS: usize = 20_000;
/// Most poses in each frames message.
const MAX_POSES: usize = 2_000;
/// Uncompressed chunk size: large enough to compress well and to keep zstd's
/// workers busy (a chunk ends with a flush that waits for them), small
/// enough to seek fast (about 11 MB compressed).
const CHUNK_SIZE: u64 = 32 << 20;
/// zstd worker threads. zstd's output is the same for any number of
/// workers from one up, and this number is fixed, so the bytes are the same
/// on every machine; compression overlaps the encoding of the messages.
const ZSTD_WORKERS: u32 = 2;

/// What the MCAP writer wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct McapStats {
    /// Node messages.
    pub nodes: u64,
    /// Joint messages.
    pub joints: u64,
}

fn mcap_error(path: &Path, e: mcap::McapError) -> Error {
    Error::io(path, std::io::Error::other(format!("writing MCAP: {e}")))
}

/// The run's description, stored as the `trackprep` metadata record.
pub fn run_metadata(input: &TrackInput) -> BTreeMap<String, String> {
    let s = &input.settings;
    let mut m = BTreeMap::new();
    m.insert("trackprep_version".into(), env!("CARGO_PKG_VERSION").into());
    m.insert("name".into(), input.name.clone());
    m.insert("input".into(), input.path.display().to_string());
    m.insert(
        "points_file".into(),
        input.points_path.display().to_string(),
    );
    m.insert("points".into(), input.rows.len().to_string());
    m.insert("spacing_m".into(), format_f64(s.spacing));
    m.insert("cant_base_m".into(), format_f64(s.cant_base));
    m.insert("gravity_m_s2".into(), format_f64(s.gravity));
    m.insert(
        "origin_m".into(),
        s.origin
            .iter()
            .map(|&c| format_f64(c))
            .collect::<Vec<_>>()
            .join(","),
    );
    m.insert("heading_rad".into(), format_f64(s.heading));
    m.insert("bank_formula".into(), s.bank_formula.name().into());
    m.insert(
        "bank_interpolation".into(),
        s.bank_interpolation.name().into(),
    );
    m.insert("stationing".into(), s.stationing.name().into());
    m.insert(
        "log_time".into(),
        "1 s of log time = 1 m of arc length from the log-time origin".into(),
    );
    m.insert(
        "log_time_origin_m".into(),
        format_f64(log_time_origin(input.rows.first().map_or(0.0, |p| p.s))),
    );
    m
}

/// Indices of `count` evenly thinned nodes out of `len`, always with the first and last.
fn thinned(len: usize, count: usize) -> Vec<usize> {
    if len <= count {
        return (0..len).collect();
    }
    let step = (len - 1) as f64 / (count - 1) as f64;
    (0..count)
        .map(|k| ((k as f64 * step).round() as usize).min(len - 1))
        .collect()
}

/// A chunk of encoded node messages, with each message's end offset and arc length.
#[derive(Default)]
struct FormattedChunk {
    text: Vec<u8>,
    ends: Vec<(usize, f64)>,
}

/// Writes one message; its publish time is its log time.
fn write_message<W: std::io::Write + std::io::Seek>(
    w: &mut mcap::Writer<W>,
    channel_id: u16,
    sequence: u32,
    log_time: u64,
    data: &[u8],
) -> mcap::McapResult<()> {
    let header = MessageHeader {
        channel_id,
        sequence,
        log_time,
        publish_time: log_time,
    };
    w.write_to_known_channel(&header, data)
}

/// Writes one JSON message.
fn write_json<W: std::io::Write + std::io::Seek>(
    w: &mut mcap::Writer<W>,
    channel_id: u16,
    sequence: u32,
    log_time: u64,
    value: &impl serde::Serialize,
) -> mcap::McapResult<()> {
    let data = serde_json::to_vec(value).expect("JSON values serialize");
    write_message(w, channel_id, sequence, log_time, &data)
}

/// Appends node record `row` in `encoding`.
fn encode_node(encoding: Encoding, row: &NodeRow, out: &mut Vec<u8>) {
    match encoding {
        Encoding::Protobuf => proto::encode_node(row, out),
        Encoding::Json => serde_json::to_writer(out, row).expect("a node serializes"),
    }
}

/// Appends joint `j` in `encoding`.
fn encode_joint(encoding: Encoding, j: &JointRow, out: &mut Vec<u8>) {
    match encoding {
        Encoding::Protobuf => proto::encode_joint(j, out),
        Encoding::Json => {
            serde_json::to_writer(out, &joint_to_json(j)).expect("JSON values serialize")
        }
    }
}

/// The options of an MCAP file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct McapOptions {
    /// Chunk compression.
    pub compression: Compression,
    /// Encoding of the node and joint records.
    pub encoding: Encoding,
}

/// Writes the MCAP file of a build into `out` (a temporary file; `path` names
/// it in errors), calling `progress` with the node records written so far.
///
/// Node records are encoded in parallel chunk by chunk and written in
/// order, with each joint record just before its node; memory stays bounded
/// by a few chunks. The writer is finished explicitly so that its errors are
/// reported.
pub fn write_mcap(
    mesh: &Mesh<'_>,
    joints: &[JointRow],
    input: &TrackInput,
    options: McapOptions,
    path: &Path,
    out: &mut TempWriter,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<McapStats, Error> {
    let err = |e| mcap_error(path, e);
    let mut w = mcap::WriteOptions::new()
        .compression(options.compression.to_mcap())
        .compression_threads(ZSTD_WORKERS)
        .compression_level(1)
        .chunk_size(Some(CHUNK_SIZE))
        .library(format!("trackprep {}", env!("CARGO_PKG_VERSION")))
        .create(out)
        .map_err(err)?;
    let encoding = options.encoding;
    let (node_schema_data, joint_schema_data) = match encoding {
        Encoding::Protobuf => (proto::node_schema(), proto::joint_schema()),
        Encoding::Json => (
            node_schema().to_string().into_bytes(),
            joint_schema().to_string().into_bytes(),
        ),
    };
    let node_schema = w
        .add_schema(
            proto::NODE_MESSAGE,
            encoding.schema_encoding(),
            &node_schema_data,
        )
        .map_err(err)?;
    let joint_schema = w
        .add_schema(
            proto::JOINT_MESSAGE,
            encoding.schema_encoding(),
            &joint_schema_data,
        )
        .map_err(err)?;
    let scene_schema = w
        .add_schema(
            "foxglove.SceneUpdate",
            "jsonschema",
            foxglove::SCENE_UPDATE.as_bytes(),
        )
        .map_err(err)?;
    let poses_schema = w
        .add_schema(
            "foxglove.PosesInFrame",
            "jsonschema",
            foxglove::POSES_IN_FRAME.as_bytes(),
        )
        .map_err(err)?;
    let units: BTreeMap<String, String> = NODE_COLUMNS
        .iter()
        .map(|c| (format!("unit.{}", c.name), c.unit.to_string()))
        .collect();
    let nodes_ch = w
        .add_channel(
            node_schema,
            NODES_TOPIC,
            encoding.message_encoding(),
            &units,
        )
        .map_err(err)?;
    let joints_ch = w
        .add_channel(
            joint_schema,
            JOINTS_TOPIC,
            encoding.message_encoding(),
            &BTreeMap::new(),
        )
        .map_err(err)?;
    let scene_ch = w
        .add_channel(scene_schema, SCENE_TOPIC, "json", &BTreeMap::new())
        .map_err(err)?;
    let frames_ch = w
        .add_channel(poses_schema, FRAMES_TOPIC, "json", &BTreeMap::new())
        .map_err(err)?;
    let frenet_ch = w
        .add_channel(poses_schema, FRENET_FRAMES_TOPIC, "json", &BTreeMap::new())
        .map_err(err)?;
    let mut metadata = run_metadata(input);
    // The counts let a reader tell a whole file from one that lost records.
    metadata.insert("nodes".into(), mesh.len().to_string());
    metadata.insert("joints".into(), joints.len().to_string());
    w.write_metadata(&Metadata {
        name: METADATA_NAME.into(),
        metadata,
    })
    .map_err(err)?;

    let origin = log_time_origin(mesh.track().segments().first().map_or(0.0, |s| s.s_start));
    let sample = |indices: Vec<usize>| -> Vec<Node> {
        let mut v = Vec::with_capacity(indices.len());
        for i in indices {
            mesh.nodes_into(i..i + 1, &mut v);
        }
        v
    };
    let t0 = 0;
    let line = sample(thinned(mesh.len(), MAX_LINE_POINTS));
    let scene = super::scene::scene(mesh.track(), joints, &line, t0);
    write_json(&mut w, scene_ch, 0, t0, &scene).map_err(err)?;
    drop(scene);
    let poses = sample(thinned(mesh.len(), MAX_POSES));
    for (channel, frenet) in [(frames_ch, false), (frenet_ch, true)] {
        write_json(
            &mut w,
            channel,
            0,
            t0,
            &super::scene::frames(&poses, frenet, t0),
        )
        .map_err(err)?;
    }

    let mut stats = McapStats::default();
    let mut pending = joints.iter().peekable();
    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    let mut joint_data = Vec::new();
    // Chunks are encoded on every worker and written, in order, by
    // whichever finds the next one ready; zstd compresses on its own workers.
    crate::pipeline::ordered(
        ranges.len(),
        crate::pipeline::default_window(),
        Vec::new,
        |i, nodes, chunk: &mut FormattedChunk| {
            nodes.clear();
            chunk.text.clear();
            chunk.ends.clear();
            mesh.nodes_into(ranges[i].clone(), nodes);
            for node in nodes.iter() {
                encode_node(encoding, &NodeRow::from(node), &mut chunk.text);
                chunk.ends.push((chunk.text.len(), node.state.s));
            }
        },
        |_, FormattedChunk { text, ends }| {
            let mut start = 0;
            for &(end, s) in ends.iter() {
                while let Some(j) = pending.next_if(|j| j.s <= s) {
                    let t = log_time(j.s, origin);
                    joint_data.clear();
                    encode_joint(encoding, j, &mut joint_data);
                    write_message(&mut w, joints_ch, stats.joints as u32, t, &joint_data)
                        .map_err(err)?;
                    stats.joints += 1;
                }
                let t = log_time(s, origin);
                write_message(&mut w, nodes_ch, stats.nodes as u32, t, &text[start..end])
                    .map_err(err)?;
                stats.nodes += 1;
                start = end;
            }
            progress(stats.nodes);
            Ok::<(), Error>(())
        },
    )?;
    w.finish().map_err(err)?;
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_ends_and_the_count() {
        assert_eq!(thinned(5, 10), vec![0, 1, 2, 3, 4]);
        let t = thinned(1_000_001, 2000);
        assert_eq!(t.len(), 2000);
        assert_eq!((t[0], *t.last().unwrap()), (0, 1_000_000));
        assert!(t.windows(2).all(|w| w[0] < w[1]));
    }
}
