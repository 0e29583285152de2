//! One segment of the track: the stretch between two consecutive breakpoints
//! of the merged horizontal, vertical and cant layouts (SPEC section 6), with
//! the laws of the three elements it lies in, its heading, arc length and
//! position in closed form where they exist (SPEC section 2).

use super::alignment::Stationing;
use super::frame::{normal_of, quaternion_components};
use super::jet::Jet;
use super::laws::{Cant, Horizontal, Vertical, VerticalState};
use super::offset::FrameJet;
use super::placement::{Blend, Blends};
use super::quadrature::{gauss_legendre, sin_minus_x_cos, sinc};
use super::quantities::{self, Angle, AngleMemo, CosMemo};
use nalgebra::Vector3;

/// What a segment is, by its horizontal curvature (SPEC section 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// C_H = 0 throughout.
    Tangent,
    /// C_H changes along it: a transition of any shape.
    Spiral,
    /// C_H constant and non-zero.
    Curve,
}

impl SegmentKind {
    /// Every kind, in the order of their codes ([`SegmentKind::code`]): the
    /// one list the files' schemas, the Parquet dictionary and the Python
    /// package's categories take.
    pub const ALL: [SegmentKind; 3] = [
        SegmentKind::Tangent,
        SegmentKind::Spiral,
        SegmentKind::Curve,
    ];

    /// The name written in node files and reports.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Tangent => "tangent",
            SegmentKind::Spiral => "spiral",
            SegmentKind::Curve => "curve",
        }
    }

    /// The position in [`SegmentKind::ALL`] (the Python package's `uint8` code).
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The kind with this name.
    pub fn from_name(name: &str) -> Option<SegmentKind> {
        SegmentKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The names for messages: `tangent, spiral or curve`.
    pub fn listed() -> String {
        let names = SegmentKind::ALL.map(SegmentKind::name);
        let (last, rest) = names.split_last().expect("kinds");
        format!("{} or {last}", rest.join(", "))
    }
}

/// Which one-sided limit to take where a quantity is discontinuous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// Approaching from larger s (inside the segment that starts at the point).
    Right,
    /// Approaching from smaller s (inside the segment that ends at the point).
    Left,
}

/// Which layouts have a breakpoint where a segment starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Changed {
    /// A horizontal element starts here.
    pub horizontal: bool,
    /// A vertical element starts here.
    pub vertical: bool,
    /// A cant element starts here.
    pub cant: bool,
}

impl Changed {
    /// `horizontal`, `vertical`, `cant`, joined by `+` (`horizontal+cant`), as reports write it.
    pub fn name(&self) -> String {
        let mut parts = Vec::with_capacity(3);
        if self.horizontal {
            parts.push("horizontal");
        }
        if self.vertical {
            parts.push("vertical");
        }
        if self.cant {
            parts.push("cant");
        }
        parts.join("+")
    }

    /// The flags a report's `changed` field names; `None` for an unknown word.
    pub fn from_name(text: &str) -> Option<Changed> {
        let mut c = Changed::default();
        for part in text.split('+').filter(|p| !p.is_empty()) {
            match part {
                "horizontal" => c.horizontal = true,
                "vertical" => c.vertical = true,
                "cant" => c.cant = true,
                _ => return None,
            }
        }
        Some(c)
    }
}

/// Everything SPEC sections 2 and 6 define at one point, except the position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Arc length s [m].
    pub s: f64,
    /// Station in the alignment's stationing [m] (= s for arc stationing).
    pub station: f64,
    /// Horizontal-curvature angle ψ [rad], continuous (not wrapped).
    pub psi: f64,
    /// Vertical-development angle θ [rad].
    pub theta: f64,
    /// Frenet bank angle φ = atan(−C_V / (C_H cos²θ)) [rad] (P1-9), with the SPEC's one-sided limits.
    pub phi_frenet: f64,
    /// Track bank angle φ_t, interpolated by the cant shape [rad].
    pub phi_linear: f64,
    /// Horizontal curvature C_H [1/m].
    pub c_h: f64,
    /// Vertical curvature C_V = θ' [1/m].
    pub c_v: f64,
    /// Signed curvature κ = C_H cos²θ cosφ − C_V sinφ [1/m] (P1-4, P1-6).
    pub kappa: f64,
    /// Torsion τ = ψ' sinθ − φ' with the exact φ' of the Frenet bank angle [1/m] (P1-4).
    pub tau_frenet: f64,
    /// Torsion τ_lin = ψ' sinθ − φ_t' [1/m].
    pub tau_linear: f64,
    /// Frenet normal n(ψ, θ, φ_frenet) (P1-2).
    pub normal: [f64; 3],
    /// z of n(ψ, θ, φ_linear) = −cosθ sin φ_linear (P1 Figure 10).
    pub n_z_linear: f64,
    /// Signed balance speed from the Frenet bank angle, v² = g cosθ sinφ / κ [m/s] (P1-7); `None` where κ = 0.
    pub balance_speed_frenet: Option<f64>,
    /// Signed balance speed from the track bank angle, v² = g cosθ sin φ_t / κ [m/s]; `None` where κ = 0.
    pub balance_speed_linear: Option<f64>,
    /// Signed practical balance speed v² = g tan φ_t / C_H [m/s]; `None` where C_H = 0.
    pub balance_speed_track: Option<f64>,
    /// Track frame A(ψ, θ, φ_linear) as a unit quaternion [w, x, y, z], w ≥ 0.
    pub quaternion: [f64; 4],
    /// dC_H/ds [1/m²], the slope a transition shape smooths.
    pub c_h_rate: f64,
    /// dφ_t/ds [rad/m].
    pub phi_linear_rate: f64,
}

/// One segment of the track between two consecutive breakpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// 0-based index in the track.
    pub index: usize,
    /// What the segment is, by the horizontal element it lies in.
    pub kind: SegmentKind,
    /// Station at the start [m].
    pub station_start: f64,
    /// Station at the end [m].
    pub station_end: f64,
    /// Arc length at the start [m].
    pub s_start: f64,
    /// Arc length at the end [m].
    pub s_end: f64,
    /// Heading ψ at the start [rad].
    pub psi_start: f64,
    /// Position at the start [m].
    pub position_start: Vector3<f64>,
    /// Which layouts change where the segment starts.
    pub changed: Changed,
    horizontal: Horizontal,
    vertical: Vertical,
    cant: Cant,
    stationing: Stationing,
    /// The segment's laws as straight lines, where they are (P1's segment).
    linear: Option<Linear>,
    /// Stated placement's blend of the horizontal element the segment lies
    /// in, with the position at the start as integrated (before the blend):
    /// `position_start` is that plus the blend there.
    blend: Option<Blends>,
}

/// A segment of P1: C_H, θ and φ_t linear in the arc length. Its values
/// come straight from these end values and slopes, the fast path of every
/// segment table without shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Linear {
    c_h: [f64; 2],
    theta: [f64; 2],
    phi: [f64; 2],
    c_h_slope: f64,
    c_v: f64,
    phi_slope: f64,
    length: f64,
    /// C_H, θ and cos θ at t = 0, as `c_h(0.0)`, `theta(0.0)` and its `cos()`
    /// give them: the heading from the start needs them at every node.
    c_h_start: f64,
    theta_start: f64,
    cos_theta_start: f64,
}

impl Linear {
    /// Linear interpolation between end values, exact at both ends.
    fn lerp(&self, ends: [f64; 2], slope: f64, t: f64) -> f64 {
        if t >= self.length {
            ends[1]
        } else {
            ends[0] + slope * t
        }
    }

    fn c_h(&self, t: f64) -> f64 {
        self.lerp(self.c_h, self.c_h_slope, t)
    }

    fn theta(&self, t: f64) -> f64 {
        self.lerp(self.theta, self.c_v, t)
    }

    /// ψ(t) − ψ(0): [`Segment::heading_change`]`(0.0, t)` with its values
    /// at t = 0 taken from the segment rather than recomputed, so the same
    /// bits. On a tangent (C_H = 0 throughout) the change is a signed zero,
    /// so `psi_start + change` is `psi_start` unless `psi_start` is a zero.
    #[inline]
    fn heading_from_start(&self, psi_start: f64, t: f64) -> f64 {
        if self.c_h_start == 0.0 && self.c_h_slope == 0.0 && psi_start != 0.0 {
            return psi_start;
        }
        let (a, b, length) = (self.c_h_start, self.c_h_slope, t - 0.0);
        let change = if self.c_v == 0.0 {
            // clothoid_heading's c = 0 form, with cos θ0 known.
            self.cos_theta_start * length * (a + b * length / 2.0)
        } else {
            Segment::clothoid_heading(a, b, self.theta_start, self.c_v, length)
        };
        psi_start + change
    }
}

/// The sines and cosines, Frenet bank angle and frame of the last node,
/// carried from node to node by the mesh (`mesh::Mesh`): where consecutive
/// nodes share an angle (θ on a constant grade, φ_t on a curve, ψ and
/// everything else on a tangent) it is evaluated once. Every entry is
/// keyed on the bits of its arguments, so a node's values are the same
/// bits with or without it.
#[derive(Debug, Clone)]
pub(crate) struct NodeMemo {
    /// θ in the middle of a displacement interval.
    theta_mid: AngleMemo,
    /// ψ at a tangent's start.
    psi_start: AngleMemo,
    /// cos θ inside a displacement quadrature.
    cos_theta: CosMemo,
    /// cos θ as dt/ds of horizontal stationing.
    per_s: CosMemo,
    psi: AngleMemo,
    local: LocalMemo,
    frame: FrameMemo,
}

/// The values of the last node that do not depend on its heading.
#[derive(Debug, Clone)]
struct LocalMemo {
    theta: AngleMemo,
    phi_t: AngleMemo,
    /// φ_frenet of (C_H, C_V, θ, σ).
    phi_frenet_key: [f64; 4],
    phi_frenet: Angle,
    /// C_H, C_H', θ, C_V, C_V', φ_t, φ_t', σ and g.
    key: [f64; 9],
    local: Local,
}

/// The quaternion of the last node's (ψ, θ, φ_t).
#[derive(Debug, Clone)]
struct FrameMemo {
    key: [f64; 3],
    quaternion: [f64; 4],
}

/// The values of a node that do not depend on its heading.
#[derive(Debug, Clone, Copy)]
struct Local {
    theta: Angle,
    phi_frenet: Angle,
    phi_t: Angle,
    kappa: f64,
    tau_frenet: f64,
    tau_linear: f64,
    n_z_linear: f64,
    balance_speed_frenet: Option<f64>,
    balance_speed_linear: Option<f64>,
    balance_speed_track: Option<f64>,
}

/// Whether `a` and `b` are the same bits. Compared one by one on values
/// already in registers: a key array built on the stack and compared as a
/// whole stalls on store-to-load forwarding.
#[inline(always)]
fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

impl Default for NodeMemo {
    fn default() -> NodeMemo {
        let zero = Angle::new(0.0);
        let mut local = LocalMemo {
            theta: AngleMemo::default(),
            phi_t: AngleMemo::default(),
            phi_frenet_key: [0.0, 0.0, 0.0, 1.0],
            phi_frenet: Angle::new(quantities::phi_frenet(0.0, 0.0, &zero, 1.0)),
            key: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            local: Local {
                theta: zero,
                phi_frenet: zero,
                phi_t: zero,
                kappa: 0.0,
                tau_frenet: 0.0,
                tau_linear: 0.0,
                n_z_linear: 0.0,
                balance_speed_frenet: None,
                balance_speed_linear: None,
                balance_speed_track: None,
            },
        };
        // The values of its initial key, computed as for any other.
        let [c_h, c_h_rate, theta, c_v, c_v_rate, phi, phi_rate, sigma, g] = local.key;
        local.refresh(c_h, c_h_rate, theta, c_v, c_v_rate, phi, phi_rate, sigma, g);
        NodeMemo {
            theta_mid: AngleMemo::default(),
            psi_start: AngleMemo::default(),
            cos_theta: CosMemo::default(),
            per_s: CosMemo::default(),
            psi: AngleMemo::default(),
            local,
            frame: FrameMemo {
                key: [0.0; 3],
                quaternion: quaternion_components(&zero, &zero, &zero),
            },
        }
    }
}

impl LocalMemo {
    /// The Frenet bank angle with its sine and cosine.
    #[inline]
    fn phi_frenet(&mut self, c_h: f64, c_v: f64, theta: &Angle, sigma: f64) -> Angle {
        let k = &self.phi_frenet_key;
        if !(same_bits(c_h, k[0])
            && same_bits(c_v, k[1])
            && same_bits(theta.value, k[2])
            && same_bits(sigma, k[3]))
        {
            let phi = Angle::new(quantities::phi_frenet(c_h, c_v, theta, sigma));
            self.phi_frenet_key = [c_h, c_v, theta.value, sigma];
            self.phi_frenet = phi;
            return phi;
        }
        self.phi_frenet
    }

    /// The values of a node that do not depend on its heading.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn get(
        &mut self,
        c_h: f64,
        c_h_rate: f64,
        v: &VerticalState,
        phi_linear: f64,
        phi_linear_rate: f64,
        sigma: f64,
        gravity: f64,
    ) -> &Local {
        let k = &self.key;
        let hit = same_bits(c_h, k[0])
            && same_bits(c_h_rate, k[1])
            && same_bits(v.theta, k[2])
            && same_bits(v.c_v, k[3])
            && same_bits(v.c_v_rate, k[4])
            && same_bits(phi_linear, k[5])
            && same_bits(phi_linear_rate, k[6])
            && same_bits(sigma, k[7])
            && same_bits(gravity, k[8]);
        if !hit {
            self.refresh(
                c_h,
                c_h_rate,
                v.theta,
                v.c_v,
                v.c_v_rate,
                phi_linear,
                phi_linear_rate,
                sigma,
                gravity,
            );
        }
        &self.local
    }

    /// The entry of [`LocalMemo::get`] for new values. Inlined, so that the
    /// caller takes the new values from registers rather than reading back
    /// what was just stored.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn refresh(
        &mut self,
        c_h: f64,
        c_h_rate: f64,
        theta: f64,
        c_v: f64,
        c_v_rate: f64,
        phi_linear: f64,
        phi_linear_rate: f64,
        sigma: f64,
        gravity: f64,
    ) {
        self.key = [
            c_h,
            c_h_rate,
            theta,
            c_v,
            c_v_rate,
            phi_linear,
            phi_linear_rate,
            sigma,
            gravity,
        ];
        // Each angle's sine and cosine once, shared by every quantity below.
        let theta = self.theta.angle(theta);
        let phi_frenet = self.phi_frenet(c_h, c_v, &theta, sigma);
        let phi_t = self.phi_t.angle(phi_linear);
        let kappa = quantities::kappa(c_h, c_v, &theta, &phi_frenet);
        let psi_rate = quantities::heading_rate(c_h, &theta);
        let phi_rate = quantities::phi_frenet_rate(c_h, c_h_rate, c_v, c_v_rate, &theta);
        self.local = Local {
            theta,
            phi_frenet,
            phi_t,
            kappa,
            tau_frenet: quantities::torsion(psi_rate, &theta, phi_rate),
            tau_linear: quantities::torsion(psi_rate, &theta, phi_linear_rate),
            n_z_linear: quantities::normal_z(&theta, &phi_t),
            balance_speed_frenet: quantities::balance_speed(gravity, &theta, &phi_frenet, kappa),
            balance_speed_linear: quantities::balance_speed(gravity, &theta, &phi_t, kappa),
            balance_speed_track: quantities::balance_speed_track(gravity, &phi_t, c_h),
        };
    }
}

impl FrameMemo {
    /// The track frame's quaternion.
    #[inline(always)]
    fn quaternion(&mut self, psi: &Angle, theta: &Angle, phi_t: &Angle) -> [f64; 4] {
        let k = &self.key;
        if !(same_bits(psi.value, k[0])
            && same_bits(theta.value, k[1])
            && same_bits(phi_t.value, k[2]))
        {
            let q = quaternion_components(psi, theta, phi_t);
            self.key = [psi.value, theta.value, phi_t.value];
            self.quaternion = q;
            return q;
        }
        self.quaternion
    }
}

/// Largest phase change of the integrand per quadrature panel [rad].
const PANEL_PHASE: f64 = 0.5;

/// Most panels of a displacement whose heading, where it has no closed
/// form, comes from one quadrature from the interval's start at each point;
/// beyond, it is carried panel by panel ([`Segment::carried_quadrature`]).
const NESTED_PANELS: usize = 64;

impl Segment {
    /// A segment from `station_start` to `station_end` in the given element
    /// laws; heading, arc length and position at its start come from the
    /// segment before (see [`super::Track`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        index: usize,
        stations: [f64; 2],
        horizontal: Horizontal,
        vertical: Vertical,
        cant: Cant,
        stationing: Stationing,
        s_start: f64,
        psi_start: f64,
        position_start: Vector3<f64>,
        changed: Changed,
    ) -> Segment {
        let kind = if horizontal.is_zero() {
            SegmentKind::Tangent
        } else if horizontal.is_constant() {
            SegmentKind::Curve
        } else {
            SegmentKind::Spiral
        };
        let length = stations[1] - stations[0];
        let linear = (stationing == Stationing::Arc
            && horizontal.is_linear()
            && vertical.arc_in_s().is_some()
            && cant.is_linear())
        .then(|| {
            let (c0, c1) = (horizontal.c_h(stations[0]), horizontal.c_h(stations[1]));
            let (t0, t1) = (
                vertical.at(stations[0]).theta,
                vertical.at(stations[1]).theta,
            );
            let (p0, p1) = (cant.bank(stations[0]).0, cant.bank(stations[1]).0);
            let mut lin = Linear {
                c_h: [c0, c1],
                theta: [t0, t1],
                phi: [p0, p1],
                c_h_slope: horizontal.linear_slope(),
                c_v: vertical.arc_in_s().map_or(0.0, |(_, c)| c),
                phi_slope: (p1 - p0) / length,
                length,
                c_h_start: 0.0,
                theta_start: 0.0,
                cos_theta_start: 0.0,
            };
            lin.c_h_start = lin.c_h(0.0);
            lin.theta_start = lin.theta(0.0);
            lin.cos_theta_start = lin.theta_start.cos();
            lin
        });
        let mut segment = Segment {
            index,
            kind,
            station_start: stations[0],
            station_end: stations[1],
            s_start,
            s_end: s_start,
            psi_start,
            position_start,
            changed,
            horizontal,
            vertical,
            cant,
            stationing,
            linear,
            blend: None,
        };
        segment.s_end = s_start + segment.arc_length_between(0.0, segment.length());
        segment
    }

    /// Length in stations [m] (the arc length for arc stationing).
    pub fn length(&self) -> f64 {
        self.station_end - self.station_start
    }

    /// Arc length [m].
    pub fn arc_length(&self) -> f64 {
        self.s_end - self.s_start
    }

    /// The station at distance `t` (in stations) from the start, exact at both ends.
    pub fn station_at(&self, t: f64) -> f64 {
        if t >= self.length() {
            self.station_end
        } else {
            self.station_start + t
        }
    }

    /// Arc length s at distance `t` from the start.
    pub fn s_at(&self, t: f64) -> f64 {
        if t >= self.length() {
            self.s_end
        } else if t <= 0.0 {
            self.s_start
        } else {
            self.s_start + self.arc_length_between(0.0, t)
        }
    }

    fn arc_length_between(&self, ta: f64, tb: f64) -> f64 {
        match self.stationing {
            Stationing::Arc => tb - ta,
            Stationing::Horizontal => self
                .vertical
                .arc_length(self.station_at(ta), self.station_at(tb)),
        }
    }

    /// C_H at distance `t` from the start.
    pub fn c_h_at(&self, t: f64) -> f64 {
        self.horizontal.c_h(self.station_at(t))
    }

    /// θ at distance `t` from the start.
    pub fn theta_at(&self, t: f64) -> f64 {
        self.vertical.at(self.station_at(t)).theta
    }

    /// φ_t at distance `t` from the start.
    pub fn phi_linear_at(&self, t: f64) -> f64 {
        self.cant.bank(self.station_at(t)).0
    }

    /// The cant e [m] at distance `t` from the start.
    pub fn cant_at(&self, t: f64) -> f64 {
        self.cant.cant(self.station_at(t))
    }

    /// de/d(station) [m/m] at distance `t` from the start.
    pub fn cant_rate_at(&self, t: f64) -> f64 {
        self.cant.cant_rate(self.station_at(t))
    }

    /// dC_H/d(station) [1/m²] at distance `t` from the start.
    pub fn c_h_rate_at(&self, t: f64) -> f64 {
        self.horizontal.c_h_rate(self.station_at(t))
    }

    /// The closed form of the heading change of the clothoid on a circular
    /// vertical arc (P1): ∫ (a + b v) cos(θ0 + c v) dv over [0, h2], centred
    /// on the middle m = θ(h) to avoid the cancellation of the textbook
    /// antiderivative for small c.
    fn clothoid_heading(a: f64, b: f64, theta0: f64, c: f64, length: f64) -> f64 {
        if c == 0.0 {
            return theta0.cos() * length * (a + b * length / 2.0);
        }
        let h = length / 2.0;
        let m = theta0 + c * h;
        let (sm, cm) = m.sin_cos();
        (a + b * h) * 2.0 * h * cm * sinc(c * h) - b * 2.0 * h * h * sm * sin_minus_x_cos(c * h)
    }

    /// Whether [`Segment::heading_change`] is a closed form (else a quadrature).
    pub fn heading_is_closed_form(&self) -> bool {
        match self.stationing {
            Stationing::Horizontal => true,
            Stationing::Arc => {
                self.vertical.is_straight()
                    || (self.horizontal.is_linear() && self.vertical.arc_in_s().is_some())
            }
        }
    }

    /// ψ(tb) − ψ(ta): ∫ C_H du for horizontal stations, ∫ C_H cos θ ds for arc stations (SPEC section 2).
    pub fn heading_change(&self, ta: f64, tb: f64) -> f64 {
        if let Some(lin) = &self.linear {
            return Self::clothoid_heading(
                lin.c_h(ta),
                lin.c_h_slope,
                lin.theta(ta),
                lin.c_v,
                tb - ta,
            );
        }
        let (sa, sb) = (self.station_at(ta), self.station_at(tb));
        match self.stationing {
            Stationing::Horizontal => self.horizontal.integral(sa, sb),
            Stationing::Arc => {
                if self.horizontal.is_linear() {
                    if let Some((_, c)) = self.vertical.arc_in_s() {
                        let a = self.horizontal.c_h(sa);
                        let theta_a = self.vertical.at(sa).theta;
                        let b = self.horizontal.linear_slope();
                        return Self::clothoid_heading(a, b, theta_a, c, sb - sa);
                    }
                }
                if self.vertical.is_straight() {
                    return self.vertical.at(sa).theta.cos() * self.horizontal.integral(sa, sb);
                }
                let panels =
                    self.panels(ta, tb, self.horizontal.max_abs() + self.vertical.max_abs());
                self.split_at_kink(ta, tb, |a, b| {
                    gauss_legendre(a, b, panels, |v| {
                        let st = self.station_at(v);
                        [
                            self.horizontal.c_h(st) * self.vertical.at(st).theta.cos(),
                            0.0,
                        ]
                    })[0]
                })
            }
        }
    }

    /// Heading ψ at distance `t` from the start.
    #[inline]
    pub fn psi_at(&self, t: f64) -> f64 {
        match &self.linear {
            Some(lin) => lin.heading_from_start(self.psi_start, t),
            None => self.psi_start + self.heading_change(0.0, t),
        }
    }

    /// Panels over [ta, tb] so that a phase rate of `rate` [rad/m] moves at most [`PANEL_PHASE`] per panel.
    fn panels(&self, ta: f64, tb: f64, rate: f64) -> usize {
        ((tb - ta).abs() * rate / PANEL_PHASE)
            .ceil()
            .clamp(1.0, 1e7) as usize
    }

    /// `integrate` over [ta, tb], split where the horizontal law has a kink.
    fn split_at_kink(&self, ta: f64, tb: f64, integrate: impl Fn(f64, f64) -> f64) -> f64 {
        match self.horizontal.kink().map(|k| k - self.station_start) {
            Some(k) if k > ta && k < tb => integrate(ta, k) + integrate(k, tb),
            _ => integrate(ta, tb),
        }
    }

    /// Whether the position has a closed form everywhere in the segment.
    pub fn position_is_closed_form(&self) -> bool {
        match self.stationing {
            Stationing::Horizontal => self.horizontal.is_constant(),
            Stationing::Arc => {
                (self.kind == SegmentKind::Tangent && self.vertical.arc_in_s().is_some())
                    || (self.kind == SegmentKind::Curve && self.vertical.is_straight())
            }
        }
    }

    /// r(tb) − r(ta) (P1-8), the heading at `ta` being `psi_a`.
    ///
    /// z is closed-form for every vertical law but the clothoid; x, y are
    /// closed-form for tangents and for curves (of constant θ with arc
    /// stations), and otherwise Gauss–Legendre on panels over which the
    /// heading turns by at most 0.5 rad.
    pub fn displacement_from(&self, ta: f64, tb: f64, psi_a: f64) -> Vector3<f64> {
        self.displacement_memo(ta, tb, psi_a, &mut NodeMemo::default())
    }

    /// [`Segment::displacement_from`] with the sines and cosines of the last
    /// node in `memo`. P1's segment is inlined into the mesh's loop, the
    /// general laws are a call.
    #[inline(always)]
    pub(crate) fn displacement_memo(
        &self,
        ta: f64,
        tb: f64,
        psi_a: f64,
        memo: &mut NodeMemo,
    ) -> Vector3<f64> {
        match &self.linear {
            Some(lin) => self.linear_displacement(lin, ta, tb, memo),
            None => self.general_displacement(ta, tb, psi_a, memo),
        }
    }

    /// [`Segment::displacement_memo`] of a segment that is not P1's.
    #[inline(never)]
    fn general_displacement(
        &self,
        ta: f64,
        tb: f64,
        psi_a: f64,
        memo: &mut NodeMemo,
    ) -> Vector3<f64> {
        let (sa, sb) = (self.station_at(ta), self.station_at(tb));
        let dz = self.vertical.rise(sa, sb);
        let closed_heading = self.heading_is_closed_form();
        // ψ inside [ta, tb]: from the segment start where that is a closed
        // form (spacing-independent), else from `psi_a` over the short interval.
        let psi = |v: f64| {
            if closed_heading {
                self.psi_at(v)
            } else {
                psi_a + self.heading_change(ta, v)
            }
        };
        let half = (tb - ta) / 2.0;
        match self.stationing {
            Stationing::Horizontal => {
                if self.horizontal.is_constant() {
                    let k = self.horizontal.c_h(sa);
                    let chord = 2.0 * half * sinc(k * half);
                    let (sp, cp) = psi(ta + half).sin_cos();
                    return Vector3::new(cp * chord, sp * chord, dz);
                }
                let panels = self.panels(ta, tb, self.plan_rate());
                let [dx, dy] = self.xy_quadrature(ta, tb, panels, |v| {
                    let (sp, cp) = psi(v).sin_cos();
                    [cp, sp]
                });
                Vector3::new(dx, dy, dz)
            }
            Stationing::Arc => {
                if self.kind == SegmentKind::Tangent {
                    let horizontal = match self.vertical.arc_in_s() {
                        Some((_, c)) => {
                            let mid = self.vertical.at(self.station_at(ta + half)).theta;
                            2.0 * half * mid.cos() * sinc(c * half)
                        }
                        None => {
                            let panels = self.panels(ta, tb, self.vertical.max_abs());
                            gauss_legendre(ta, tb, panels, |v| {
                                [self.vertical.at(self.station_at(v)).theta.cos(), 0.0]
                            })[0]
                        }
                    };
                    let psi = memo.psi_start.angle(self.psi_start);
                    return Vector3::new(psi.cos * horizontal, psi.sin * horizontal, dz);
                }
                if self.kind == SegmentKind::Curve && self.vertical.is_straight() {
                    let ct = self.vertical.at(sa).theta.cos();
                    let k = self.horizontal.c_h(sa) * ct;
                    let chord = 2.0 * half * ct * sinc(k * half);
                    let (sp, cp) = psi(ta + half).sin_cos();
                    return Vector3::new(cp * chord, sp * chord, dz);
                }
                let panels = self.panels(ta, tb, self.plan_rate() + self.vertical.max_abs());
                if !closed_heading && panels > NESTED_PANELS {
                    let [dx, dy] = self.carried_quadrature(ta, tb, panels, psi_a);
                    return Vector3::new(dx, dy, dz);
                }
                let [dx, dy] = self.xy_quadrature(ta, tb, panels, |v| {
                    let (sp, cp) = psi(v).sin_cos();
                    let ct = self.vertical.at(self.station_at(v)).theta.cos();
                    [cp * ct, sp * ct]
                });
                Vector3::new(dx, dy, dz)
            }
        }
    }

    /// ∫ (cos ψ, sin ψ) cos θ over [ta, tb] for arc stations where ψ has no
    /// closed form, on `panels` panels, ψ carried from panel to panel from
    /// `psi_a` at `ta`: each panel's ψ is a quadrature from its own start,
    /// so the work grows with the panels, not with their square (as ψ from
    /// `ta` at every point would).
    fn carried_quadrature(&self, ta: f64, tb: f64, panels: usize, psi_a: f64) -> [f64; 2] {
        let h = (tb - ta) / panels as f64;
        let mut psi = psi_a;
        let mut sum = [0.0; 2];
        for k in 0..panels {
            let a = ta + h * k as f64;
            let b = if k + 1 == panels {
                tb
            } else {
                ta + h * (k + 1) as f64
            };
            let [dx, dy] = self.xy_quadrature(a, b, 1, |v| {
                let (sp, cp) = (psi + self.heading_change(a, v)).sin_cos();
                let ct = self.vertical.at(self.station_at(v)).theta.cos();
                [cp * ct, sp * ct]
            });
            sum[0] += dx;
            sum[1] += dy;
            psi += self.heading_change(a, b);
        }
        sum
    }

    /// [`Segment::displacement_from`] of P1's segment: z and, for tangents and
    /// curves of constant θ, x and y in closed form; otherwise Gauss–Legendre
    /// on panels over which the heading turns by at most 0.5 rad.
    #[inline(always)]
    fn linear_displacement(
        &self,
        lin: &Linear,
        ta: f64,
        tb: f64,
        memo: &mut NodeMemo,
    ) -> Vector3<f64> {
        let c = lin.c_v;
        let half = (tb - ta) / 2.0;
        let theta_mid = memo.theta_mid.angle(lin.theta[0] + c * (ta + half));
        let (st_mid, ct_mid) = (theta_mid.sin, theta_mid.cos);
        let sc = sinc(c * half);
        let dz = 2.0 * half * st_mid * sc;
        match self.kind {
            SegmentKind::Tangent => {
                let horizontal = 2.0 * half * ct_mid * sc;
                let psi = memo.psi_start.angle(self.psi_start);
                Vector3::new(psi.cos * horizontal, psi.sin * horizontal, dz)
            }
            SegmentKind::Curve if c == 0.0 => {
                let k = lin.c_h[0] * ct_mid;
                let chord = 2.0 * half * ct_mid * sinc(k * half);
                let (sp, cp) = self.psi_at(ta + half).sin_cos();
                Vector3::new(cp * chord, sp * chord, dz)
            }
            _ => {
                let max_c_h = lin.c_h[0].abs().max(lin.c_h[1].abs());
                let rate = max_c_h + (lin.c_h_slope.abs() + max_c_h * c.abs()).sqrt() + c.abs();
                let panels = self.panels(ta, tb, rate);
                let [dx, dy] = gauss_legendre(ta, tb, panels, |v| {
                    let (sp, cp) = self.psi_at(v).sin_cos();
                    let ct = memo.cos_theta.cos(lin.theta[0] + c * v);
                    [cp * ct, sp * ct]
                });
                Vector3::new(dx, dy, dz)
            }
        }
    }

    /// The phase rate of the plan integrand: curvature plus the square root of its slope.
    fn plan_rate(&self) -> f64 {
        let k = self.horizontal.max_abs();
        k + (self.horizontal.max_rate() + k * self.vertical.max_abs()).sqrt()
    }

    fn xy_quadrature(
        &self,
        ta: f64,
        tb: f64,
        panels: usize,
        f: impl Fn(f64) -> [f64; 2],
    ) -> [f64; 2] {
        match self.horizontal.kink().map(|k| k - self.station_start) {
            Some(k) if k > ta && k < tb => {
                let a = gauss_legendre(ta, k, panels, &f);
                let b = gauss_legendre(k, tb, panels, &f);
                [a[0] + b[0], a[1] + b[1]]
            }
            _ => gauss_legendre(ta, tb, panels, f),
        }
    }

    /// r(tb) − r(ta).
    pub fn displacement(&self, ta: f64, tb: f64) -> Vector3<f64> {
        self.displacement_from(ta, tb, self.psi_at(ta))
    }

    /// Position at distance `t` from the start, integrated from the segment start.
    pub fn position_at(&self, t: f64) -> Vector3<f64> {
        self.position_memo(t, &mut NodeMemo::default())
    }

    /// [`Segment::position_at`] with the sines and cosines of the last node in `memo`.
    #[inline(always)]
    pub(crate) fn position_memo(&self, t: f64, memo: &mut NodeMemo) -> Vector3<f64> {
        match &self.blend {
            None => self.position_start + self.displacement_memo(0.0, t, self.psi_start, memo),
            Some(b) => {
                b.raw_start
                    + self.displacement_memo(0.0, t, self.psi_start, memo)
                    + b.offset(self.station_at(t))
            }
        }
    }

    /// The blends of stated placement the segment's positions carry: its
    /// horizontal element's (in plan) and its vertical element's (in height).
    pub fn blends(&self) -> [Option<&Blend>; 2] {
        match &self.blend {
            None => [None, None],
            Some(b) => [b.plan.as_ref(), b.height.as_ref()],
        }
    }

    /// How much more the blends move the track at `tb` than at `ta`
    /// (`None` without a blend): what positions integrated from `ta` add.
    #[inline(always)]
    pub(crate) fn blend_between(&self, ta: f64, tb: f64) -> Option<Vector3<f64>> {
        self.blend
            .as_ref()
            .map(|b| b.offset(self.station_at(tb)) - b.offset(self.station_at(ta)))
    }

    /// Takes up `plan` (its horizontal element's misfit) and `height` (its
    /// vertical element's) in the segment's positions (stated placement).
    pub(crate) fn set_blends(&mut self, plan: Option<Blend>, height: Option<Blend>) {
        if plan.is_none() && height.is_none() {
            return;
        }
        let blends = Blends {
            plan,
            height,
            raw_start: self.position_start,
        };
        self.position_start = blends.raw_start + blends.offset(self.station_start);
        self.blend = Some(blends);
    }

    /// The SPEC quantities at distance `t` from the start with heading `psi`,
    /// taking the `limit` side where φ_frenet is discontinuous (C_H = 0 with C_V ≠ 0).
    pub fn state_with_heading(&self, t: f64, psi: f64, limit: Limit, gravity: f64) -> State {
        self.state_memo(t, psi, limit, gravity, &mut NodeMemo::default())
    }

    /// [`Segment::state_with_heading`] with the angles of the last node in
    /// `memo`. Always inlined, so that the mesh writes the state straight
    /// into its node rather than copying it there.
    #[inline(always)]
    pub(crate) fn state_memo(
        &self,
        t: f64,
        psi: f64,
        limit: Limit,
        gravity: f64,
        memo: &mut NodeMemo,
    ) -> State {
        let station = self.station_at(t);
        let (v, c_h, c_h_rate, phi_linear, phi_linear_rate, sigma) = match &self.linear {
            Some(lin) => {
                let v = VerticalState {
                    theta: lin.theta(t),
                    c_v: lin.c_v,
                    c_v_rate: 0.0,
                };
                // C_H passes through 0 here: the sign of C_H just beyond the point, on the limit's side.
                let sigma = match (lin.c_h_slope == 0.0, limit) {
                    (true, _) => 1.0,
                    (false, Limit::Right) => lin.c_h_slope.signum(),
                    (false, Limit::Left) => -lin.c_h_slope.signum(),
                };
                let phi = lin.lerp(lin.phi, lin.phi_slope, t);
                (v, lin.c_h(t), lin.c_h_slope, phi, lin.phi_slope, sigma)
            }
            None => {
                let v = self.vertical.at(station);
                // Rates per station unit become rates per metre of arc: dt/ds = cos θ for horizontal stations.
                let per_s = match self.stationing {
                    Stationing::Arc => 1.0,
                    Stationing::Horizontal => memo.per_s.cos(v.theta),
                };
                let (phi, phi_rate) = self.cant.bank(station);
                (
                    v,
                    self.horizontal.c_h(station),
                    self.horizontal.c_h_rate(station) * per_s,
                    phi,
                    phi_rate * per_s,
                    self.horizontal.sign_beyond(station, limit == Limit::Right),
                )
            }
        };
        let psi_angle = memo.psi.angle(psi);
        let local = memo.local.get(
            c_h,
            c_h_rate,
            &v,
            phi_linear,
            phi_linear_rate,
            sigma,
            gravity,
        );
        let n = normal_of(&psi_angle, &local.theta, &local.phi_frenet);
        let quaternion = memo
            .frame
            .quaternion(&psi_angle, &local.theta, &local.phi_t);
        State {
            s: self.s_at(t),
            station,
            psi,
            theta: v.theta,
            phi_frenet: local.phi_frenet.value,
            phi_linear,
            c_h,
            c_v: v.c_v,
            kappa: local.kappa,
            tau_frenet: local.tau_frenet,
            tau_linear: local.tau_linear,
            normal: [n.x, n.y, n.z],
            n_z_linear: local.n_z_linear,
            balance_speed_frenet: local.balance_speed_frenet,
            balance_speed_linear: local.balance_speed_linear,
            balance_speed_track: local.balance_speed_track,
            quaternion,
            c_h_rate,
            phi_linear_rate,
        }
    }

    /// The track frame's angles at distance `t` from the start, each with
    /// its first and second derivatives with respect to the station, and
    /// ds/du: what the rails, the ANCF mesh and the trajectories of SPEC
    /// section 7 are built from. `psi` is the heading there, continuous
    /// along the track. At the segment's ends the values are its own
    /// one-sided limits (left at its end, right at its start).
    pub fn frame_jet(&self, t: f64, psi: f64) -> FrameJet {
        let station = self.station_at(t);
        let v = self.vertical.at(station);
        let c_h = self.horizontal.c_h(station);
        // dC_H per station unit: per s for arc stations, per u for horizontal ones.
        let c_h_rate = self.horizontal.c_h_rate(station);
        let phi = self.cant.bank_jet(station);
        let (st, ct) = v.theta.sin_cos();
        match self.stationing {
            // ψ' = C_H cos θ (C_H is the plan curvature dψ/du, du = cos θ ds).
            Stationing::Arc => FrameJet {
                psi: Jet::new(psi, c_h * ct, c_h_rate * ct - c_h * st * v.c_v),
                theta: Jet::new(v.theta, v.c_v, v.c_v_rate),
                phi,
                ds_du: Jet::constant(1.0),
            },
            // Along u: dθ/du = C_V ds/du with ds/du = 1/cos θ.
            Stationing::Horizontal => {
                let theta_u = v.c_v / ct;
                let theta_uu = v.c_v_rate / (ct * ct) + v.c_v * v.c_v * st / (ct * ct * ct);
                let ds_du = Jet::new(
                    1.0 / ct,
                    st / (ct * ct) * theta_u,
                    (1.0 / ct + 2.0 * st * st / (ct * ct * ct)) * theta_u * theta_u
                        + st / (ct * ct) * theta_uu,
                );
                FrameJet {
                    psi: Jet::new(psi, c_h, c_h_rate),
                    theta: Jet::new(v.theta, theta_u, theta_uu),
                    phi,
                    ds_du,
                }
            }
        }
    }

    /// Distances from the start (in stations) strictly inside the segment
    /// where the second derivative of the horizontal or of the cant law
    /// jumps (the middle of a Helmert law, the switch of the biquadratic
    /// parabola): the frame's derivatives have a kink there.
    pub fn law_kinks(&self) -> [Option<f64>; 2] {
        let inside = |k: Option<f64>| {
            k.map(|k| k - self.station_start)
                .filter(|&t| t > 0.0 && t < self.length())
        };
        [inside(self.horizontal.kink()), inside(self.cant.kink())]
    }

    /// [`Segment::state_with_heading`] with the heading computed from the segment start.
    pub fn state(&self, t: f64, limit: Limit, gravity: f64) -> State {
        self.state_with_heading(t, self.psi_at(t), limit, gravity)
    }
}
