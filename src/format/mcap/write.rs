//! Writing a track as MCAP: streamed, chunked, compressed, deterministic.

use super::file::{ChunkBuilder, ChunkCompressor, McapFile, SealedChunk};
use super::records::{joint_schema, joint_to_json, node_schema};
use super::{
    foxglove, log_time, log_time_origin, proto, Compression, Encoding, FRAMES_TOPIC,
    FRENET_FRAMES_TOPIC, JOINTS_TOPIC, METADATA_NAME, NODES_TOPIC, SCENE_TOPIC,
};
use crate::columns::{NodeRow, NODE_COLUMNS};
use crate::error::Error;
use crate::format::TempWriter;
use crate::input::TrackInput;
use crate::mesh::CHUNK_NODES;
use crate::mesh::{Mesh, Node};
use crate::number::format_f64;
use crate::report::JointRow;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

/// Most points of the centerline line strip (the line is the nodes, thinned evenly).
const MAX_LINE_POINTS: usize = 20_000;
/// Most poses in each frames message.
const MAX_POSES: usize = 2_000;
/// Nodes per chunk: about 4.7 MB of protobuf records (1.6 MB compressed),
/// which compresses as well as one long stream, keeps a few chunks per
/// worker in memory, and seeks fast. Chunks are cut at fixed node indices, so
/// a file's bytes do not depend on the number of threads.
const NODES_PER_CHUNK: usize = 4 * CHUNK_NODES;

/// The zstd level of an encoding's chunks. Protobuf records are mostly
/// float bits, on which level -1 compresses about 20 % faster than level 1
/// for compressed records 2.5 % larger, and that keeps an MCAP build near
/// the CSV's time; JSON text compresses far better at level 1 (115 MB against 173 MB for a
/// million nodes), and JSON is the slow, readable choice anyway.
fn zstd_level(encoding: Encoding) -> i32 {
    match encoding {
        Encoding::Protobuf => -1,
        Encoding::Json => 1,
    }
}

/// What the MCAP writer wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct McapStats {
    /// Node messages.
    pub nodes: u64,
    /// Joint messages.
    pub joints: u64,
}

/// The run's description, stored as the `trackprep` metadata record: of
/// `input`, with `points` rows and its first station `s_first` [m].
/// `points_file` is there only where the points are in a file of their own
/// (a TOML file's `points_file`), not inline or in the input itself;
/// `points` only where there is a table (not for an alignment file).
pub fn run_metadata(input: &TrackInput, points: usize, s_first: f64) -> BTreeMap<String, String> {
    let s = &input.settings;
    let mut m = BTreeMap::new();
    m.insert("trackprep_version".into(), env!("CARGO_PKG_VERSION").into());
    m.insert("name".into(), input.name.clone());
    m.insert("input".into(), input.path.display().to_string());
    if input.points_path != input.path {
        m.insert(
            "points_file".into(),
            input.points_path.display().to_string(),
        );
    }
    // An IFC or LandXML alignment has no table of points.
    if points > 0 {
        m.insert("points".into(), points.to_string());
    }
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
        format_f64(log_time_origin(s_first)),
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

/// Appends `value` as JSON.
fn json_into(value: &impl serde::Serialize) -> impl FnOnce(&mut Vec<u8>) + '_ {
    move |out| serde_json::to_writer(out, value).expect("JSON values serialize")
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
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct McapOptions<'a> {
    /// Chunk compression.
    pub compression: Compression,
    /// Encoding of the node and joint records.
    pub encoding: Encoding,
    /// The rails the scene draws beside the centreline (SPEC section 7), if any.
    pub rails: Option<&'a crate::rails::Canting>,
    /// The input's points (rows), for the metadata: a build frees the rows before it writes.
    pub points: usize,
}

/// Writes the MCAP file of a build into `out` (a temporary file; `path` names
/// it in errors), calling `progress` with the node records written so far.
///
/// Node records are encoded and compressed in parallel chunk by chunk and
/// appended in order, with each joint record just before the first node at
/// or past it; memory stays bounded by a few chunks per worker.
pub fn write_mcap(
    mesh: &Mesh<'_>,
    joints: &crate::build::JointSource<'_>,
    input: &TrackInput,
    options: McapOptions<'_>,
    path: &Path,
    out: &mut TempWriter,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<McapStats, Error> {
    let err = |e| Error::io(path, e);
    let library = format!("trackprep {}", env!("CARGO_PKG_VERSION"));
    let mut w = McapFile::new(out, &library).map_err(err)?;
    let encoding = options.encoding;
    let (node_schema_data, joint_schema_data) = match encoding {
        Encoding::Protobuf => (proto::node_schema(), proto::joint_schema()),
        Encoding::Json => (
            node_schema().to_string().into_bytes(),
            joint_schema().to_string().into_bytes(),
        ),
    };
    let schema_encoding = encoding.schema_encoding();
    let node_schema = w
        .schema(proto::NODE_MESSAGE, schema_encoding, &node_schema_data)
        .map_err(err)?;
    let joint_schema = w
        .schema(proto::JOINT_MESSAGE, schema_encoding, &joint_schema_data)
        .map_err(err)?;
    let scene_schema = w
        .schema(
            "foxglove.SceneUpdate",
            "jsonschema",
            foxglove::SCENE_UPDATE.as_bytes(),
        )
        .map_err(err)?;
    let poses_schema = w
        .schema(
            "foxglove.PosesInFrame",
            "jsonschema",
            foxglove::POSES_IN_FRAME.as_bytes(),
        )
        .map_err(err)?;
    let units: BTreeMap<String, String> = NODE_COLUMNS
        .iter()
        .map(|c| (format!("unit.{}", c.name), c.unit.to_string()))
        .collect();
    let message_encoding = encoding.message_encoding();
    let none = BTreeMap::new();
    let nodes_ch = w
        .channel(node_schema, NODES_TOPIC, message_encoding, &units)
        .map_err(err)?;
    let joints_ch = w
        .channel(joint_schema, JOINTS_TOPIC, message_encoding, &none)
        .map_err(err)?;
    let scene_ch = w
        .channel(scene_schema, SCENE_TOPIC, "json", &none)
        .map_err(err)?;
    let frames_ch = w
        .channel(poses_schema, FRAMES_TOPIC, "json", &none)
        .map_err(err)?;
    let frenet_ch = w
        .channel(poses_schema, FRENET_FRAMES_TOPIC, "json", &none)
        .map_err(err)?;
    let s_first = mesh.track().segments().first().map_or(0.0, |s| s.s_start);
    let mut metadata = run_metadata(input, options.points, s_first);
    // The counts let a reader tell a whole file from one that lost records.
    metadata.insert("nodes".into(), mesh.len().to_string());
    metadata.insert("joints".into(), joints.len().to_string());
    w.metadata(METADATA_NAME, metadata).map_err(err)?;

    let origin = log_time_origin(mesh.track().segments().first().map_or(0.0, |s| s.s_start));
    let sample = |indices: Vec<usize>| -> Vec<Node> {
        let mut v = Vec::with_capacity(indices.len());
        for i in indices {
            mesh.nodes_into(i..i + 1, &mut v);
        }
        v
    };
    // The scene and the frames make the first chunk.
    let t0 = 0;
    let mut builder = ChunkBuilder::default();
    let line = sample(thinned(mesh.len(), MAX_LINE_POINTS));
    let scene = super::scene::scene(joints, &line, t0, options.rails);
    builder.message(scene_ch, 0, t0, json_into(&scene));
    drop(scene);
    let poses = sample(thinned(mesh.len(), MAX_POSES));
    for (channel, frenet) in [(frames_ch, false), (frenet_ch, true)] {
        let frames = super::scene::frames(&poses, frenet, t0);
        builder.message(channel, 0, t0, json_into(&frames));
    }
    let mut sealed = SealedChunk::default();
    builder.seal(
        &mut ChunkCompressor::new(options.compression, zstd_level(encoding)),
        &mut sealed,
    );
    w.chunk(&mut sealed).map_err(err)?;

    let n = mesh.len();
    let ranges: Vec<Range<usize>> = (0..n.div_ceil(NODES_PER_CHUNK))
        .map(|c| c * NODES_PER_CHUNK..((c + 1) * NODES_PER_CHUNK).min(n))
        .collect();
    // Each joint goes just before the first node at or past it: a chunk
    // takes the joints up to its last node, the last chunk all that are left.
    let mut last = Vec::new();
    // Joint p starts segment p + 1, at that segment's s.
    let joint_starts = &mesh.track().segments()[1.min(mesh.track().segments().len())..];
    let joint_ends: Vec<usize> = ranges
        .iter()
        .enumerate()
        .map(|(c, r)| {
            if c + 1 == ranges.len() {
                return joints.len();
            }
            last.clear();
            mesh.nodes_into(r.end - 1..r.end, &mut last);
            joint_starts.partition_point(|seg| seg.s_start <= last[0].state.s)
        })
        .collect();
    let mut stats = McapStats::default();
    // Chunks are encoded and compressed on every worker and appended, in
    // order, by whichever finds the next one ready.
    crate::pipeline::ordered(
        ranges.len(),
        crate::pipeline::default_window(),
        || ChunkWorker {
            nodes: Vec::new(),
            builder: ChunkBuilder::default(),
            compressor: ChunkCompressor::new(options.compression, zstd_level(encoding)),
        },
        |c, worker: &mut ChunkWorker, sealed: &mut SealedChunk| {
            let range = ranges[c].clone();
            let mut next = if c == 0 { 0 } else { joint_ends[c - 1] };
            let end = joint_ends[c];
            let ChunkWorker {
                nodes,
                builder,
                compressor,
            } = worker;
            let mut rows = joints.rows(next..end).peekable();
            let mut add_joints_to = |builder: &mut ChunkBuilder, s: f64| {
                while let Some(j) = rows.next_if(|j| j.s <= s) {
                    builder.message(joints_ch, next as u32, log_time(j.s, origin), |out| {
                        encode_joint(encoding, &j, out)
                    });
                    next += 1;
                }
            };
            nodes.clear();
            // Mesh chunk by mesh chunk: a node's last bits depend on where its
            // run of nodes starts, and the CSV starts one every CHUNK_NODES.
            for start in range.clone().step_by(CHUNK_NODES) {
                mesh.nodes_into(start..(start + CHUNK_NODES).min(range.end), nodes);
            }
            for (i, node) in range.zip(nodes.iter()) {
                let s = node.state.s;
                add_joints_to(builder, s);
                builder.message(nodes_ch, i as u32, log_time(s, origin), |out| {
                    encode_node(encoding, &NodeRow::from(node), out)
                });
            }
            add_joints_to(builder, f64::INFINITY);
            builder.seal(compressor, sealed);
        },
        |_, sealed: &mut SealedChunk| {
            w.chunk(sealed).map_err(err)?;
            stats.nodes += sealed.count(nodes_ch);
            stats.joints += sealed.count(joints_ch);
            progress(stats.nodes);
            Ok::<(), Error>(())
        },
    )?;
    w.finish().map_err(err)?;
    Ok(stats)
}

/// What each worker keeps from chunk to chunk.
struct ChunkWorker {
    nodes: Vec<Node>,
    builder: ChunkBuilder,
    compressor: ChunkCompressor,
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
