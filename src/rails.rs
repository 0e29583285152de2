//! The two rails (SPEC section 7): each a space curve of its own beside the
//! centreline, r_c ± (B/2)·n_t with r_c the reference line lifted about the
//! cant pivot, with its own heading, grade, curvatures and arc length, and
//! the rails' own discontinuities at the joints: where φ_t' jumps (the ends
//! of a linear cant ramp) a rail's tangent turns abruptly, by about
//! (B/2)·Δφ_t'.
//!
//! Everything comes from the closed-form laws through
//! [`Segment::frame_jet`] and [`offset_point`]: no finite differences.

use crate::geometry::alignment::CantPivot;
use crate::geometry::jet::Jet;
use crate::geometry::offset::{offset_point, FrameJet, OffsetPoint};
use crate::geometry::quadrature::gauss_legendre;
use crate::geometry::{Limit, Segment, Track};
use crate::mesh::Node;
use nalgebra::Vector3;

/// Which rail: left (+n_t) or right (−n_t).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rail {
    /// The rail at +(B/2)·n_t.
    Left,
    /// The rail at −(B/2)·n_t.
    Right,
}

impl Rail {
    /// Both rails, left first (the order of every file).
    pub const BOTH: [Rail; 2] = [Rail::Left, Rail::Right];

    /// `left` or `right`, as the column names start.
    pub fn name(self) -> &'static str {
        match self {
            Rail::Left => "left",
            Rail::Right => "right",
        }
    }

    /// +1 for the left rail, −1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Rail::Left => 1.0,
            Rail::Right => -1.0,
        }
    }
}

/// How the track is canted: the rail-head distance B and the pivot; and
/// the irregularities the rails carry, if any (SPEC 8).
#[derive(Debug, Clone, PartialEq)]
pub struct Canting {
    /// Rail-head distance B [m] (the cant base).
    pub base: f64,
    /// The line the track is canted about.
    pub pivot: CantPivot,
    /// Irregularities added to the rails: lateral along n_t, vertical along b_t.
    pub irregularities: Option<std::sync::Arc<crate::irregularities::spline::RailIrregularity>>,
}

impl Canting {
    /// The canting of `track` (its cant base and pivot).
    pub fn of(track: &Track) -> Canting {
        let s = track.settings();
        Canting {
            base: s.cant_base,
            pivot: s.cant_pivot,
            irregularities: None,
        }
    }

    /// The canting of `track` with the rails carrying `series`.
    pub fn with_irregularities(track: &Track, series: &crate::irregularities::Series) -> Canting {
        Canting {
            irregularities: Some(std::sync::Arc::new(
                crate::irregularities::spline::RailIrregularity::of(series),
            )),
            ..Canting::of(track)
        }
    }

    /// The lift h of the track centre above the reference line, with its
    /// derivatives, for bank angle `phi`. Where |sin φ_t| has a corner (φ_t
    /// = 0 on a cant ramp through zero, or at its start), `side` says which
    /// one-sided limit is meant.
    pub fn lift(&self, phi: Jet, side: Limit) -> Jet {
        let half = self.base / 2.0;
        let (sin, _) = phi.sin_cos();
        // The sign of sin φ_t just beyond the point on the side asked for.
        let beyond = match side {
            Limit::Right => first_nonzero(phi.d1, phi.d2),
            Limit::Left => first_nonzero(-phi.d1, phi.d2),
        };
        match self.pivot {
            CantPivot::Centreline => Jet::constant(0.0),
            CantPivot::LeftRail => sin * half,
            CantPivot::RightRail => sin * -half,
            CantPivot::LowRail => sin.abs_with_sign(beyond) * half,
            CantPivot::HighRail => sin.abs_with_sign(beyond) * -half,
        }
    }

    /// Rail `rail` at `station`, where the centreline is at `r` with frame
    /// `frame`; with irregularities, moved by them (lateral along n_t,
    /// vertical along b_t, with their derivatives along the station).
    pub fn rail(
        &self,
        r: Vector3<f64>,
        frame: &FrameJet,
        side: Limit,
        rail: Rail,
        station: f64,
    ) -> OffsetPoint {
        let lift = self.lift(frame.phi, side);
        let half = Jet::constant(rail.sign() * self.base / 2.0);
        let Some(irr) = &self.irregularities else {
            return offset_point(r, frame, lift, half);
        };
        let (lateral, vertical) = irr.jets(rail == Rail::Left, station);
        along_normal(
            offset_point(r, frame, lift, half + lateral),
            frame,
            vertical,
        )
    }
}

impl Canting {
    /// The point at lateral offset `y` (+ left, with its derivatives along
    /// the station) on the track surface at `station`, where the centreline
    /// is at `r` with frame `frame`: the track centre plus y·n_t, and with
    /// irregularities the rails' displacements interpolated linearly across
    /// the surface between the rails, (1/2 + y/B)·left + (1/2 − y/B)·right,
    /// lateral along n_t and vertical along b_t (a rigid cross-section between
    /// the rails; at y = ±B/2 it is the rail).
    pub fn surface_point(
        &self,
        r: Vector3<f64>,
        frame: &FrameJet,
        side: Limit,
        y: Jet,
        station: f64,
    ) -> OffsetPoint {
        let lift = self.lift(frame.phi, side);
        let Some(irr) = &self.irregularities else {
            return offset_point(r, frame, lift, y);
        };
        let to_left = Jet::constant(0.5) + y * (1.0 / self.base);
        let to_right = Jet::constant(1.0) - to_left;
        let (lateral_l, vertical_l) = irr.jets(true, station);
        let (lateral_r, vertical_r) = irr.jets(false, station);
        let lateral = to_left * lateral_l + to_right * lateral_r;
        let vertical = to_left * vertical_l + to_right * vertical_r;
        along_normal(offset_point(r, frame, lift, y + lateral), frame, vertical)
    }
}

/// `p` moved by `v` along the track plane's normal b_t = t × n_t, its
/// derivatives and so its tangent and curvature with it.
fn along_normal(p: OffsetPoint, frame: &FrameJet, v: Jet) -> OffsetPoint {
    let [tx, ty, tz] = frame.tangent();
    let [nx, ny, nz] = frame.lateral();
    let b = [ty * nz - tz * ny, tz * nx - tx * nz, tx * ny - ty * nx];
    let [b0, b1, b2] = crate::geometry::jet::split(&b);
    let position = p.position + b0 * v.v;
    let d_u = p.d_u + b0 * v.d1 + b1 * v.v;
    let d_uu = p.d_uu + b0 * v.d2 + b1 * (2.0 * v.d1) + b2 * v.v;
    let speed = d_u.norm();
    let tangent = d_u / speed;
    let curvature = (d_uu - tangent * d_uu.dot(&tangent)) / (speed * speed);
    OffsetPoint {
        position,
        d_u,
        d_uu,
        tangent,
        curvature,
    }
}

fn first_nonzero(a: f64, b: f64) -> f64 {
    if a != 0.0 {
        a.signum()
    } else if b != 0.0 {
        b.signum()
    } else {
        1.0
    }
}

/// One rail at one point, with what SPEC section 7 gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailPoint {
    /// Position [m].
    pub position: Vector3<f64>,
    /// Unit tangent with respect to the rail's own arc length.
    pub tangent: Vector3<f64>,
    /// Heading ψ_r [rad], continuous with the centreline's.
    pub psi: f64,
    /// Grade angle θ_r [rad].
    pub theta: f64,
    /// Horizontal curvature C_H,r [1/m] with respect to the rail's arc length.
    pub c_h: f64,
    /// Vertical curvature C_V,r [1/m] with respect to the rail's arc length.
    pub c_v: f64,
}

impl RailPoint {
    fn of(p: &OffsetPoint, psi_near: f64) -> RailPoint {
        RailPoint {
            position: p.position,
            tangent: p.tangent,
            psi: p.psi(psi_near),
            theta: p.theta(),
            c_h: p.c_h(),
            c_v: p.c_v(),
        }
    }
}

/// Both rails at distance `t` from the start of `segment`, where the
/// centreline is at `r` with heading `psi`; `side` picks the one-sided
/// limit at the segment's ends.
pub fn rails_at(
    segment: &Segment,
    t: f64,
    psi: f64,
    r: Vector3<f64>,
    canting: &Canting,
    side: Limit,
) -> [RailPoint; 2] {
    let frame = segment.frame_jet(t, psi);
    let station = segment.station_at(t);
    Rail::BOTH.map(|rail| RailPoint::of(&canting.rail(r, &frame, side, rail, station), psi))
}

/// Both rails at a node of the mesh (right-hand limits at joints, left-hand
/// at the last node, as the node's other values).
pub fn rails_at_node(track: &Track, node: &Node, canting: &Canting) -> [RailPoint; 2] {
    let segment = &track.segments()[node.segment];
    let t = node_t(segment, node);
    let side = if t >= segment.length() && node.segment + 1 == track.segments().len() {
        Limit::Left
    } else {
        Limit::Right
    };
    rails_at(
        segment,
        t,
        node.state.psi,
        Vector3::from(node.position),
        canting,
        side,
    )
}

fn node_t(segment: &Segment, node: &Node) -> f64 {
    (node.state.station - segment.station_start).clamp(0.0, segment.length())
}

/// The arc length of each rail between stations `ta` and `tb` (distances
/// from the start of `segment`, within it), by the 6-point Gauss–Legendre
/// rule: |dD/du| is smooth inside a segment and nearly constant over a node
/// interval, so one panel is exact to rounding at any spacing a mesh uses.
pub fn rail_arc_lengths(segment: &Segment, ta: f64, tb: f64, canting: &Canting) -> [f64; 2] {
    if tb <= ta {
        return [0.0, 0.0];
    }
    gauss_legendre(ta, tb, 1, |t| {
        // |dD/du| does not depend on ψ itself (a turn about z), only on its rates.
        let frame = segment.frame_jet(t, 0.0);
        let side = if frame.phi.v >= 0.0 {
            Limit::Right
        } else {
            Limit::Left
        };
        Rail::BOTH.map(|rail| {
            canting
                .rail(Vector3::zeros(), &frame, side, rail, segment.station_at(t))
                .d_u
                .norm()
        })
    })
}

/// The arc length of each rail from the node before `node` (in the mesh's
/// order) to `node`: the interval lies in the segment of the node before.
pub fn rail_arc_step(track: &Track, before: &Node, node: &Node, canting: &Canting) -> [f64; 2] {
    let segment = &track.segments()[before.segment];
    let ta = node_t(segment, before);
    let tb = (node.state.station - segment.station_start).clamp(0.0, segment.length());
    rail_arc_lengths(segment, ta, tb, canting)
}

/// The rails' discontinuities at one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailJoint {
    /// The joint's index (the start of segment `index`), as in joints.csv.
    pub index: usize,
    /// Arc length of the centreline at the joint [m].
    pub s: f64,
    /// Station at the joint [m].
    pub station: f64,
    /// Per rail (left, right): the angle between its tangents on either side [rad].
    pub kink: [f64; 2],
    /// Per rail: the jump of its grade angle θ_r, right minus left [rad].
    pub theta_jump: [f64; 2],
    /// Per rail: the jump of C_H,r [1/m].
    pub c_h_jump: [f64; 2],
    /// Per rail: the jump of C_V,r [1/m].
    pub c_v_jump: [f64; 2],
}

impl RailJoint {
    /// The larger of the two rails' kinks [rad] and which rail has it.
    pub fn worst_kink(&self) -> (f64, Rail) {
        if self.kink[1] > self.kink[0] {
            (self.kink[1], Rail::Right)
        } else {
            (self.kink[0], Rail::Left)
        }
    }
}

/// The rails at joint `k` (1 ≤ k < number of segments); `None` for any other k.
pub fn rail_joint(track: &Track, k: usize, canting: &Canting) -> Option<RailJoint> {
    let segments = track.segments();
    if k == 0 || k >= segments.len() {
        return None;
    }
    let (a, b) = (&segments[k - 1], &segments[k]);
    let r = b.position_start;
    // The heading the segment before ends with: the same as b's start on one
    // integrated curve, the kink before it where stated placement starts b
    // in its stated direction.
    let left = rails_at(a, a.length(), a.psi_at(a.length()), r, canting, Limit::Left);
    let right = rails_at(b, 0.0, b.psi_start, r, canting, Limit::Right);
    let per = |f: &dyn Fn(&RailPoint, &RailPoint) -> f64| [0, 1].map(|i| f(&left[i], &right[i]));
    Some(RailJoint {
        index: k,
        s: b.s_start,
        station: b.station_start,
        kink: per(&|l, r| {
            l.tangent
                .cross(&r.tangent)
                .norm()
                .atan2(l.tangent.dot(&r.tangent))
        }),
        theta_jump: per(&|l, r| r.theta - l.theta),
        c_h_jump: per(&|l, r| r.c_h - l.c_h),
        c_v_jump: per(&|l, r| r.c_v - l.c_v),
    })
}

/// Every joint's rail discontinuities, in order; one joint at a time, so a
/// caller that streams them holds none.
pub fn rail_joints<'a>(
    track: &'a Track,
    canting: &'a Canting,
) -> impl Iterator<Item = RailJoint> + 'a {
    (1..track.segments().len()).filter_map(move |k| rail_joint(track, k, canting))
}

/// The joint whose rail kinks most, with the rail; `None` without joints.
pub fn worst_kink(track: &Track, canting: &Canting) -> Option<(RailJoint, Rail)> {
    rail_joints(track, canting)
        .map(|j| {
            let (_, rail) = j.worst_kink();
            (j, rail)
        })
        .fold(
            None,
            |best: Option<(RailJoint, Rail)>, (j, rail)| match best {
                Some((b, _)) if b.worst_kink().0 >= j.worst_kink().0 => best,
                _ => Some((j, rail)),
            },
        )
}

/// The summary line of the worst rail kink: `worst rail kink: 0.3 mrad,
/// left rail at joint 2 (s = 91.44 m)`.
pub fn kink_summary(joint: &RailJoint, rail: Rail) -> String {
    let (kink, _) = joint.worst_kink();
    format!(
        "worst rail kink: {} mrad, {} rail at joint {} (s = {} m)\n",
        crate::number::four_digits(Some(kink * 1e3)),
        rail.name(),
        joint.index,
        crate::number::millimetres(joint.s)
    )
}
