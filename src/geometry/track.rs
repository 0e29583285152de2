//! The whole track: the alignment's three layouts split at the union of
//! their breakpoints into segments, chained so that heading, arc length and
//! position are continuous at every joint (SPEC sections 2 and 6).

use super::alignment::Stated;
use super::alignment::{Alignment, Element, HorizontalLaw, TrackSettings, VerticalLaw};
use super::laws::{Cant, Horizontal, Vertical};
use super::placement::Blend;
use super::segment::{Changed, Limit, Segment, State};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// The height `stated` gives at `station`, if any.
fn stated_height(stated: &Stated, station: f64) -> Option<f64> {
    let i = stated
        .heights
        .partition_point(|(s, _)| *s < station - SAME_STATION * (1.0 + station.abs()));
    stated
        .heights
        .get(i)
        .filter(|(s, _)| same(*s, station))
        .map(|(_, z)| *z)
}

/// Blends into each horizontal element of `h` the misfit between its end,
/// as `segments` integrate it from its stated start, and the next stated
/// start (or the stated end; none after the last element without one), and
/// into each vertical element of `v` the misfit between its end height and
/// the height stated there (none where none is).
fn take_up_misfits(
    segments: &mut [Segment],
    h: &[Element<HorizontalLaw>],
    v: &[Element<VerticalLaw>],
    stated: &Stated,
) {
    let horizontal_of = |seg: &Segment| covering(h, seg.station_start, seg.station_end);
    let vertical_of = |seg: &Segment| covering(v, seg.station_start, seg.station_end);
    let mut ends = vec![None; h.len()];
    let mut heights = vec![None; v.len()];
    for seg in segments.iter() {
        let end = seg.position_at(seg.length());
        ends[horizontal_of(seg)] = Some(end);
        heights[vertical_of(seg)] = Some(end[2]);
    }
    let plan: Vec<Option<Blend>> = (0..h.len())
        .map(|k| {
            let target = match stated.starts.get(k + 1) {
                Some((p, _)) => Some(*p),
                None => stated.end,
            }?;
            let end = ends[k]?;
            let delta = [target[0] - end[0], target[1] - end[1], 0.0];
            (delta != [0.0; 3]).then_some(Blend {
                delta,
                start: h[k].start,
                length: h[k].length(),
            })
        })
        .collect();
    let height: Vec<Option<Blend>> = (0..v.len())
        .map(|k| {
            let delta = [0.0, 0.0, stated_height(stated, v[k].end)? - heights[k]?];
            (delta[2] != 0.0).then_some(Blend {
                delta,
                start: v[k].start,
                length: v[k].length(),
            })
        })
        .collect();
    for seg in segments.iter_mut() {
        let (a, b) = (plan[horizontal_of(seg)], height[vertical_of(seg)]);
        seg.set_blends(a, b);
    }
}

/// The track centerline of a valid [`Alignment`]: at least one segment, so
/// at least two points, by construction.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    segments: Vec<Segment>,
    settings: TrackSettings,
}

use super::alignment::{same_station as same, SAME_STATION};

/// Index of the element of `list` that covers [a, b] (the one containing its middle).
fn covering<L>(list: &[Element<L>], a: f64, b: f64) -> usize {
    let mid = (a + b) / 2.0;
    list.partition_point(|e| e.end <= mid).min(list.len() - 1)
}

/// Whether an element of `list` starts at `station`.
fn starts_at<L>(list: &[Element<L>], station: f64) -> bool {
    let i = list.partition_point(|e| e.start < station - SAME_STATION * (1.0 + station.abs()));
    i < list.len() && same(list[i].start, station)
}

impl Track {
    /// Builds the track of `alignment`: one segment between each two
    /// consecutive breakpoints of its horizontal, vertical and cant layouts.
    pub fn new(alignment: &Alignment) -> Track {
        Track::build(alignment, alignment.stated())
    }

    /// The track of `alignment` integrated as one curve from its origin,
    /// whatever placement it states: what the closure report measures
    /// stated points against.
    pub fn integrated(alignment: &Alignment) -> Track {
        Track::build(alignment, None)
    }

    /// The track, each horizontal element laid out from its start in
    /// `stated` (the misfit to the next taken up inside it) where given.
    fn build(alignment: &Alignment, stated: Option<&Stated>) -> Track {
        let settings = *alignment.settings();
        let (h, v, c) = (
            alignment.horizontal(),
            alignment.vertical(),
            alignment.cant(),
        );
        let points = alignment.breakpoints();
        // Each element's law is made where a segment needs it, not held for
        // every element beside the segments (200,000 elements: 50 MB).
        let cant = |i: usize| {
            Cant::new(
                &c[i],
                settings.bank_interpolation,
                settings.bank_formula,
                settings.cant_base,
            )
        };
        // e/B at a station, as (right-hand, left-hand) limits, for the Viennese bend.
        let cant_ratio = |station: f64| {
            let ratio = |i: usize| cant(i).cant(station) / settings.cant_base;
            let right = c.partition_point(|e| e.end <= station).min(c.len() - 1);
            let left = c.partition_point(|e| e.end < station).min(c.len() - 1);
            (ratio(right), ratio(left))
        };
        let mut segments: Vec<Segment> = Vec::with_capacity(points.len() - 1);
        let mut psi = settings.heading;
        let mut position = Vector3::from(settings.origin);
        let mut s = points[0];
        for (index, pair) in points.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let changed = Changed {
                horizontal: index > 0 && starts_at(h, a),
                vertical: index > 0 && starts_at(v, a),
                cant: index > 0 && starts_at(c, a),
            };
            let element = covering(h, a, b);
            if let Some(stated) = stated {
                if index == 0 || changed.horizontal {
                    // The element starts where the file says, in its direction
                    // (unwrapped to the heading so far: ψ is continuous).
                    let (point, direction) = stated.starts[element];
                    let turns = ((psi - direction) / TAU).round();
                    psi = match turns == 0.0 {
                        true => direction,
                        false => direction + TAU * turns,
                    };
                    position[0] = point[0];
                    position[1] = point[1];
                }
                if index == 0 || changed.vertical {
                    if let Some(z) = stated_height(stated, a) {
                        position[2] = z;
                    }
                }
            }
            let segment = Segment::new(
                index,
                [a, b],
                Horizontal::new(&h[element], cant_ratio),
                Vertical::new(&v[covering(v, a, b)], settings.stationing),
                cant(covering(c, a, b)),
                settings.stationing,
                s,
                psi,
                position,
                changed,
            );
            // Segment ends come from one integration over the whole segment, so
            // they do not depend on the spacing of any mesh.
            psi = segment.psi_at(segment.length());
            position = segment.position_at(segment.length());
            s = segment.s_end;
            segments.push(segment);
        }
        if let Some(stated) = stated {
            take_up_misfits(&mut segments, h, v, stated);
        }
        Track { segments, settings }
    }

    /// The segments in order (at least one).
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The settings the track was built with.
    pub fn settings(&self) -> &TrackSettings {
        &self.settings
    }

    /// Total arc length [m].
    pub fn length(&self) -> f64 {
        self.segments[self.segments.len() - 1].s_end - self.segments[0].s_start
    }

    /// First and last station [m].
    pub fn stations(&self) -> (f64, f64) {
        (
            self.segments[0].station_start,
            self.segments[self.segments.len() - 1].station_end,
        )
    }

    /// Position at the end of the track [m].
    pub fn end_position(&self) -> Vector3<f64> {
        let last = &self.segments[self.segments.len() - 1];
        last.position_at(last.length())
    }

    /// The segment that `station` lies in: at a joint the one starting
    /// there, before the first station the first, after the last the last.
    pub fn segment_at(&self, station: f64) -> &Segment {
        let i = self
            .segments
            .partition_point(|seg| seg.station_end <= station)
            .min(self.segments.len() - 1);
        &self.segments[i]
    }

    /// The quantities at `station` (clamped to the track), right-hand limits
    /// at a joint, left-hand ones at the last station.
    pub fn state_at(&self, station: f64) -> State {
        let seg = self.segment_at(station);
        let t = (station - seg.station_start).clamp(0.0, seg.length());
        let limit = if t >= seg.length() {
            Limit::Left
        } else {
            Limit::Right
        };
        seg.state(t, limit, self.settings.gravity)
    }

    /// Position at `station` (clamped to the track).
    pub fn position_at(&self, station: f64) -> Vector3<f64> {
        let seg = self.segment_at(station);
        seg.position_at((station - seg.station_start).clamp(0.0, seg.length()))
    }

    /// The left- and right-hand limits at joint `k`, the start of segment k
    /// (1 ≤ k < number of segments); `None` for any other k.
    pub fn joint_limits(&self, k: usize) -> Option<(State, State)> {
        if k == 0 || k >= self.segments.len() {
            return None;
        }
        let left = &self.segments[k - 1];
        let right = &self.segments[k];
        let g = self.settings.gravity;
        Some((
            left.state(left.length(), Limit::Left, g),
            right.state(0.0, Limit::Right, g),
        ))
    }
}
