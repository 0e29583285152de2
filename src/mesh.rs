//! Node placement (SPEC sections 3 and 6): each segment's station length
//! split into ceil(L/spacing) equal intervals, so that every joint is a node
//! and no interval is longer than the spacing.
//!
//! Nodes are produced in chunks of [`CHUNK_NODES`]: a chunk depends only on
//! the track, never on the thread that computes it, so a parallel build
//! writes the same bytes as a sequential one, and memory does not grow with
//! the number of nodes.

use crate::geometry::segment::NodeMemo;
use crate::geometry::{Limit, SegmentKind, State, Track};
use nalgebra::Vector3;
use std::ops::Range;

/// Nodes per chunk.
pub const CHUNK_NODES: usize = 4096;

/// A node of the mesh: the track quantities at its arc length and its position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Position r [m].
    pub position: [f64; 3],
    /// Everything else SPEC section 2 defines; right-hand limits at joints,
    /// left-hand limits at the last node.
    pub state: State,
    /// 0-based index of the segment the values belong to.
    pub segment: usize,
    /// Kind of that segment.
    pub kind: SegmentKind,
}

/// The node layout of a track at a spacing.
#[derive(Debug, Clone)]
pub struct Mesh<'a> {
    track: &'a Track,
    /// Number of intervals of each segment.
    intervals: Vec<usize>,
    /// Global index of each segment's first node, plus the total node count at the end.
    first_node: Vec<usize>,
}

/// Number of equal intervals of a segment of `length` at `spacing`: ceil(L/spacing).
///
/// A quotient within 1e-12 above an integer (rounding of L or of the spacing)
/// counts as that integer, so 30.48 m at 0.01 m gives 3048 intervals, not 3049.
pub fn interval_count(length: f64, spacing: f64) -> usize {
    let q = length / spacing;
    let n = q.ceil();
    let n = if n > 1.0 && q <= (n - 1.0) * (1.0 + 1e-12) {
        n - 1.0
    } else {
        n
    };
    n.max(1.0) as usize
}

/// Why a mesh cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The spacing is not a positive finite length.
    #[error("spacing {0} m: expected a positive finite length")]
    Spacing(f64),
    /// The node count does not fit.
    #[error("more than {max} nodes at spacing {spacing} m: use a larger spacing")]
    TooManyNodes {
        /// The spacing asked for [m].
        spacing: f64,
        /// The most nodes a mesh holds.
        max: u64,
    },
}

impl<'a> Mesh<'a> {
    /// The mesh of `track` with nodes at most `spacing` apart.
    ///
    /// # Panics
    /// If [`Mesh::try_new`] fails: a spacing that is not positive and finite,
    /// or more nodes than [`crate::geometry::limits::MAX_NODES`]. Inputs
    /// read by the input module are checked for both.
    pub fn new(track: &'a Track, spacing: f64) -> Mesh<'a> {
        Self::try_new(track, spacing).unwrap_or_else(|e| panic!("Mesh::new: {e}"))
    }

    /// The mesh of `track` with nodes at most `spacing` apart, or why there is none.
    pub fn try_new(track: &'a Track, spacing: f64) -> Result<Mesh<'a>, MeshError> {
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(MeshError::Spacing(spacing));
        }
        let max = crate::geometry::limits::MAX_NODES;
        let too_many = MeshError::TooManyNodes { spacing, max };
        let mut intervals = Vec::with_capacity(track.segments().len());
        for s in track.segments() {
            let q = s.length() / spacing;
            if q.is_nan() || q >= max as f64 {
                return Err(too_many);
            }
            intervals.push(interval_count(s.length(), spacing));
        }
        let mut first_node = Vec::with_capacity(intervals.len() + 1);
        let mut total: u64 = 0;
        for &n in &intervals {
            first_node.push(total as usize);
            total += n as u64;
            if total >= max {
                return Err(too_many);
            }
        }
        first_node.push(total as usize + 1);
        Ok(Mesh {
            track,
            intervals,
            first_node,
        })
    }

    /// The track being meshed.
    pub fn track(&self) -> &Track {
        self.track
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        *self
            .first_node
            .last()
            .expect("a mesh has at least one entry")
    }

    /// Whether the mesh has no nodes (never true for a track with a segment).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of intervals of each segment.
    pub fn intervals(&self) -> &[usize] {
        &self.intervals
    }

    /// Node index ranges of the chunks, in order.
    pub fn chunk_ranges(&self) -> impl Iterator<Item = Range<usize>> + '_ {
        let n = self.len();
        (0..n.div_ceil(CHUNK_NODES)).map(move |c| c * CHUNK_NODES..((c + 1) * CHUNK_NODES).min(n))
    }

    /// Segment and interval number of global node `i`.
    fn locate(&self, i: usize) -> (usize, usize) {
        let last = self.intervals.len() - 1;
        if i + 1 >= self.len() {
            return (last, self.intervals[last]);
        }
        let k = self.first_node.partition_point(|&f| f <= i) - 1;
        (k, i - self.first_node[k])
    }

    /// The nodes with indices in `range`, appended to `out`.
    ///
    /// Positions (and headings, where they have no closed form) come from
    /// one integration from the segment start to the chunk's first node in
    /// each segment, then node to node; segment ends from one integration
    /// over the whole segment, as the next segment's start does, so no
    /// value depends on the spacing.
    pub fn nodes_into(&self, range: Range<usize>, out: &mut Vec<Node>) {
        if range.is_empty() {
            return;
        }
        let g = self.track.settings().gravity;
        let segments = self.track.segments();
        let (mut k, mut j) = self.locate(range.start);
        out.reserve(range.len());
        // Running position and heading for integrated segments, with the t they are at.
        let mut base = Vector3::zeros();
        let mut offset = Vector3::zeros();
        let mut psi = f64::NAN;
        let mut at_t = f64::NAN;
        // Where `base` is (stated placement's blend is added to what is integrated from it).
        let mut base_t = 0.0;
        // The segment the running values belong to (none yet), and what it has in closed form.
        let mut at_segment = usize::MAX;
        let mut closed_heading = false;
        let mut closed_position = false;
        // The node spacing of the segment, divided once per segment, not per node.
        let mut step = f64::NAN;
        let mut memo = NodeMemo::default();
        for _ in range {
            let seg = &segments[k];
            let n = self.intervals[k];
            let is_end = j == n;
            let fresh = at_segment != k;
            if fresh {
                closed_heading = seg.heading_is_closed_form();
                closed_position = seg.position_is_closed_form();
                step = seg.length() / n as f64;
            }
            let t = if is_end {
                seg.length()
            } else {
                j as f64 * step
            };
            let psi_here = if j == 0 {
                seg.psi_start
            } else if is_end || closed_heading || fresh {
                seg.psi_at(t)
            } else {
                psi + seg.heading_change(at_t, t)
            };
            let position = if j == 0 {
                seg.position_start
            } else if is_end || closed_position {
                seg.position_memo(t, &mut memo)
            } else if fresh {
                base = seg.position_memo(t, &mut memo);
                base_t = t;
                offset = Vector3::zeros();
                base
            } else {
                offset += seg.displacement_memo(at_t, t, psi, &mut memo);
                match seg.blend_between(base_t, t) {
                    None => base + offset,
                    Some(shift) => base + offset + shift,
                }
            };
            if j == 0 {
                base = position;
                base_t = 0.0;
                offset = Vector3::zeros();
            }
            psi = psi_here;
            at_t = t;
            at_segment = k;
            let limit = if is_end { Limit::Left } else { Limit::Right };
            out.push(Node {
                position: position.into(),
                state: seg.state_memo(t, psi_here, limit, g, &mut memo),
                segment: k,
                kind: seg.kind,
            });
            j += 1;
            if j == n && k + 1 < self.intervals.len() {
                k += 1;
                j = 0;
            }
        }
    }

    /// All nodes, chunk by chunk, without holding more than one chunk.
    pub fn iter(&self) -> impl Iterator<Item = Node> + '_ {
        self.chunk_ranges().flat_map(move |r| {
            let mut v = Vec::with_capacity(r.len());
            self.nodes_into(r, &mut v);
            v.into_iter()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{track_of, Settings, TablePoint};

    fn point(s: f64, curvature: f64) -> TablePoint {
        TablePoint {
            s,
            curvature,
            superelevation: 0.0,
            theta: 0.0,
            origin: Default::default(),
        }
    }

    #[test]
    fn bad_tables_and_spacings_are_errors_not_panics() {
        let one = track_of(&[point(0.0, 0.0)], Settings::default()).unwrap_err();
        assert!(one.to_string().contains("at least two points"), "{one}");
        let track = track_of(&[point(0.0, 0.0), point(100.0, 0.01)], Settings::default()).unwrap();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Mesh::try_new(&track, bad).unwrap_err();
            assert!(matches!(e, MeshError::Spacing(_)), "{e}");
        }
        let e = Mesh::try_new(&track, 1e-12).unwrap_err();
        assert!(matches!(e, MeshError::TooManyNodes { .. }), "{e}");
        assert_eq!(Mesh::try_new(&track, 1.0).unwrap().len(), 101);
    }

    #[test]
    fn interval_count_is_ceil_with_rounding_tolerance() {
        assert_eq!(interval_count(30.48, 1.0), 31);
        assert_eq!(interval_count(15.24, 1.0), 16);
        assert_eq!(interval_count(30.48, 0.01), 3048);
        assert_eq!(interval_count(0.3, 0.1), 3);
        assert_eq!(interval_count(10.0, 2.5), 4);
        assert_eq!(interval_count(0.001, 1.0), 1);
        assert_eq!(interval_count(10.000001, 2.5), 5);
    }
}
