//! One segment of the track: C_H, θ and φ_t linear in s, with closed forms
//! for the heading and, where they exist, the position (SPEC section 2).

use super::frame::{normal, quaternion};
use super::quadrature::{gauss_legendre, sin_minus_x_cos, sinc};
use nalgebra::Vector3;
use std::f64::consts::FRAC_PI_2;

/// What a segment is, by its end curvatures (SPEC section 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// C_H = 0 at both ends.
    Tangent,
    /// C_H differs between the ends: the clothoid.
    Spiral,
    /// C_H equal and non-zero at both ends.
    Curve,
}

impl SegmentKind {
    /// The name written in node files and reports.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Tangent => "tangent",
            SegmentKind::Spiral => "spiral",
            SegmentKind::Curve => "curve",
        }
    }

    /// The kind with this name.
    pub fn from_name(name: &str) -> Option<SegmentKind> {
        match name {
            "tangent" => Some(SegmentKind::Tangent),
            "spiral" => Some(SegmentKind::Spiral),
            "curve" => Some(SegmentKind::Curve),
            _ => None,
        }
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

/// Everything SPEC section 2 defines at one arc length, except the position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Arc length s [m].
    pub s: f64,
    /// Horizontal-curvature angle ψ [rad], continuous (not wrapped).
    pub psi: f64,
    /// Vertical-development angle θ [rad].
    pub theta: f64,
    /// Frenet bank angle φ = atan(−C_V / (C_H cos²θ)) [rad] (P1-9), with the SPEC's one-sided limits.
    pub phi_frenet: f64,
    /// Track bank angle φ_t interpolated linearly between the points [rad].
    pub phi_linear: f64,
    /// Horizontal curvature C_H [1/m].
    pub c_h: f64,
    /// Vertical curvature C_V = θ' [1/m].
    pub c_v: f64,
    /// Signed curvature κ = C_H cos²θ cosφ − C_V sinφ [1/m] (P1-4, P1-6).
    pub kappa: f64,
    /// Torsion τ = ψ' sinθ − φ' with the exact φ' of the Frenet bank angle [1/m] (P1-4).
    pub tau_frenet: f64,
    /// Torsion τ_lin = ψ' sinθ − φ_lin' with the slope of the linear bank angle [1/m].
    pub tau_linear: f64,
    /// Frenet normal n(ψ, θ, φ_frenet) (P1-2).
    pub normal: [f64; 3],
    /// z of n(ψ, θ, φ_linear) = −cosθ sin φ_linear (P1 Figure 10).
    pub n_z_linear: f64,
    /// Signed balance speed from the Frenet bank angle, v² = g cosθ sinφ / κ [m/s] (P1-7); `None` where κ = 0.
    pub balance_speed_frenet: Option<f64>,
    /// Signed balance speed from the linear bank angle, v² = g cosθ sin φ_linear / κ [m/s]; `None` where κ = 0.
    pub balance_speed_linear: Option<f64>,
    /// Signed practical balance speed v² = g tan φ_linear / C_H [m/s]; `None` where C_H = 0.
    pub balance_speed_track: Option<f64>,
    /// Track frame A(ψ, θ, φ_linear) as a unit quaternion [w, x, y, z], w ≥ 0.
    pub quaternion: [f64; 4],
}

/// One segment between two consecutive points of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// 0-based index: the segment from point `index` to point `index + 1`.
    pub index: usize,
    /// What the segment is.
    pub kind: SegmentKind,
    /// Arc length at the start [m].
    pub s_start: f64,
    /// Arc length at the end [m].
    pub s_end: f64,
    /// C_H at the start and the end [1/m].
    pub c_h: [f64; 2],
    /// θ at the start and the end [rad].
    pub theta: [f64; 2],
    /// Track bank angle φ_t at the start and the end [rad].
    pub phi_t: [f64; 2],
    /// Heading ψ at the start [rad].
    pub psi_start: f64,
    /// Position at the start [m].
    pub position_start: Vector3<f64>,
}

/// Largest phase change of the integrand per quadrature panel [rad].
const PANEL_PHASE: f64 = 0.5;

/// sign(v²)·sqrt(|v²|).
fn signed_sqrt(v2: f64) -> f64 {
    v2.signum() * v2.abs().sqrt()
}

/// The signed speed with v² = numerator / denominator (denominator ≠ 0):
/// sign(v²)·sqrt(|v²|), taken as a ratio of square roots where the quotient
/// itself would overflow or underflow (a curvature of 1e-320 still gives a
/// finite speed).
fn signed_speed(numerator: f64, denominator: f64) -> f64 {
    let v2 = numerator / denominator;
    if v2.is_finite() && (v2 != 0.0 || numerator == 0.0) {
        signed_sqrt(v2)
    } else {
        let sign = numerator.signum() * denominator.signum();
        sign * numerator.abs().sqrt() / denominator.abs().sqrt()
    }
}

impl Segment {
    /// A segment from its end values; the start heading and position come from the previous segment.
    pub fn new(
        index: usize,
        s: [f64; 2],
        c_h: [f64; 2],
        theta: [f64; 2],
        phi_t: [f64; 2],
        psi_start: f64,
        position_start: Vector3<f64>,
    ) -> Segment {
        let kind = if c_h[0] == 0.0 && c_h[1] == 0.0 {
            SegmentKind::Tangent
        } else if c_h[0] == c_h[1] {
            SegmentKind::Curve
        } else {
            SegmentKind::Spiral
        };
        Segment {
            index,
            kind,
            s_start: s[0],
            s_end: s[1],
            c_h,
            theta,
            phi_t,
            psi_start,
            position_start,
        }
    }

    /// Length L [m].
    pub fn length(&self) -> f64 {
        self.s_end - self.s_start
    }

    /// dC_H/ds [1/m²].
    pub fn c_h_slope(&self) -> f64 {
        (self.c_h[1] - self.c_h[0]) / self.length()
    }

    /// Vertical curvature C_V = dθ/ds, constant in the segment [1/m].
    pub fn c_v(&self) -> f64 {
        (self.theta[1] - self.theta[0]) / self.length()
    }

    /// dφ_t/ds [rad/m].
    pub fn phi_t_slope(&self) -> f64 {
        (self.phi_t[1] - self.phi_t[0]) / self.length()
    }

    /// Linear interpolation between end values, exact at both ends.
    fn lerp(&self, ends: [f64; 2], u: f64) -> f64 {
        if u >= self.length() {
            ends[1]
        } else {
            ends[0] + (ends[1] - ends[0]) * (u / self.length())
        }
    }

    /// C_H at distance `u` from the start.
    pub fn c_h_at(&self, u: f64) -> f64 {
        self.lerp(self.c_h, u)
    }

    /// θ at distance `u` from the start.
    pub fn theta_at(&self, u: f64) -> f64 {
        self.lerp(self.theta, u)
    }

    /// φ_t (linearly interpolated bank angle) at distance `u` from the start.
    pub fn phi_linear_at(&self, u: f64) -> f64 {
        self.lerp(self.phi_t, u)
    }

    /// ψ(u) − ψ(0) = ∫₀ᵘ C_H(v) cos θ(v) dv in closed form.
    ///
    /// With C_H = a + b v and θ = θ0 + c v, centred on m = θ(u/2) and h = u/2:
    /// (a + b h)·2h·cos m·sinc(c h) − b·2h²·sin m·(sin ch − ch cos ch)/(ch)²,
    /// free of the cancellation the textbook antiderivative has for small c.
    pub fn heading_change(&self, u: f64) -> f64 {
        let (a, b, c, t0) = (self.c_h[0], self.c_h_slope(), self.c_v(), self.theta[0]);
        if c == 0.0 {
            return t0.cos() * u * (a + b * u / 2.0);
        }
        let h = u / 2.0;
        let m = t0 + c * h;
        let (sm, cm) = m.sin_cos();
        (a + b * h) * 2.0 * h * cm * sinc(c * h) - b * 2.0 * h * h * sm * sin_minus_x_cos(c * h)
    }

    /// Heading ψ at distance `u` from the start.
    pub fn psi_at(&self, u: f64) -> f64 {
        self.psi_start + self.heading_change(u)
    }

    /// Whether the position has a closed form (constant heading, or a circular arc or helix).
    pub fn position_is_closed_form(&self) -> bool {
        self.kind == SegmentKind::Tangent || (self.kind == SegmentKind::Curve && self.c_v() == 0.0)
    }

    /// r(u_b) − r(u_a) = ∫ t(ψ, θ) du over [u_a, u_b] (P1-8).
    ///
    /// z is closed-form everywhere; x, y are closed-form for tangents and for
    /// curves of constant θ (arcs and helices), and otherwise Gauss–Legendre
    /// on panels over which the heading turns by at most 0.5 rad.
    pub fn displacement(&self, ua: f64, ub: f64) -> Vector3<f64> {
        let c = self.c_v();
        let half = (ub - ua) / 2.0;
        let theta_mid = self.theta[0] + c * (ua + half);
        let (st_mid, ct_mid) = theta_mid.sin_cos();
        let sc = sinc(c * half);
        let dz = 2.0 * half * st_mid * sc;
        if self.kind == SegmentKind::Tangent {
            let horizontal = 2.0 * half * ct_mid * sc;
            let (sp, cp) = self.psi_start.sin_cos();
            return Vector3::new(cp * horizontal, sp * horizontal, dz);
        }
        if self.kind == SegmentKind::Curve && c == 0.0 {
            let k = self.c_h[0] * ct_mid;
            let chord = 2.0 * half * ct_mid * sinc(k * half);
            let (sp, cp) = self.psi_at(ua + half).sin_cos();
            return Vector3::new(cp * chord, sp * chord, dz);
        }
        let max_c_h = self.c_h[0].abs().max(self.c_h[1].abs());
        let rate = max_c_h + (self.c_h_slope().abs() + max_c_h * c.abs()).sqrt() + c.abs();
        let panels = ((ub - ua) * rate / PANEL_PHASE).ceil().max(1.0) as usize;
        let [dx, dy] = gauss_legendre(ua, ub, panels, |v| {
            let (sp, cp) = self.psi_at(v).sin_cos();
            let ct = (self.theta[0] + c * v).cos();
            [cp * ct, sp * ct]
        });
        Vector3::new(dx, dy, dz)
    }

    /// Position at distance `u` from the start, integrated from the segment start.
    pub fn position_at(&self, u: f64) -> Vector3<f64> {
        self.position_start + self.displacement(0.0, u)
    }

    /// The SPEC section 2 quantities at distance `u` from the start, taking the
    /// `limit` side where φ_frenet is discontinuous (C_H = 0 with C_V ≠ 0).
    pub fn state(&self, u: f64, limit: Limit, gravity: f64) -> State {
        let s = if u >= self.length() {
            self.s_end
        } else {
            self.s_start + u
        };
        let psi = self.psi_at(u);
        let theta = self.theta_at(u);
        let c_h = self.c_h_at(u);
        let c_v = self.c_v();
        let c_h_slope = self.c_h_slope();
        let (st, ct) = theta.sin_cos();
        let horizontal = c_h * ct * ct;
        let phi_frenet = if c_h != 0.0 {
            (-c_v / horizontal).atan()
        } else if c_v == 0.0 {
            0.0
        } else {
            // C_H passes through 0 here: the sign of C_H just beyond the point, on the limit's side.
            let sigma = if c_h_slope == 0.0 {
                1.0
            } else {
                match limit {
                    Limit::Right => c_h_slope.signum(),
                    Limit::Left => -c_h_slope.signum(),
                }
            };
            -c_v.signum() * sigma * FRAC_PI_2
        };
        let (sf, cf) = phi_frenet.sin_cos();
        let kappa = horizontal * cf - c_v * sf;
        let psi_slope = c_h * ct;
        let phi_slope = if c_h == 0.0 && c_v == 0.0 {
            0.0
        } else {
            c_v * (c_h_slope * ct * ct - 2.0 * c_h * c_v * st * ct)
                / (c_h * c_h * ct.powi(4) + c_v * c_v)
        };
        let phi_linear = self.phi_linear_at(u);
        let sl = phi_linear.sin();
        let n = normal(psi, theta, phi_frenet);
        let q = quaternion(psi, theta, phi_linear);
        let over_kappa = |numerator: f64| (kappa != 0.0).then(|| signed_speed(numerator, kappa));
        State {
            s,
            psi,
            theta,
            phi_frenet,
            phi_linear,
            c_h,
            c_v,
            kappa,
            tau_frenet: psi_slope * st - phi_slope,
            tau_linear: psi_slope * st - self.phi_t_slope(),
            normal: [n.x, n.y, n.z],
            n_z_linear: -ct * sl,
            balance_speed_frenet: over_kappa(gravity * ct * sf),
            balance_speed_linear: over_kappa(gravity * ct * sl),
            balance_speed_track: (c_h != 0.0)
                .then(|| signed_speed(gravity * phi_linear.tan(), c_h)),
            quaternion: [q.w, q.i, q.j, q.k],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spiral(theta: [f64; 2]) -> Segment {
        Segment::new(
            0,
            [10.0, 110.0],
            [0.0, 0.004],
            theta,
            [0.0, 0.05],
            0.3,
            Vector3::zeros(),
        )
    }

    #[test]
    fn heading_change_matches_quadrature_of_its_derivative() {
        for seg in [
            spiral([0.0, 0.0]),
            spiral([0.01, -0.03]),
            spiral([0.02, 0.0200001]),
        ] {
            for u in [0.0, 1e-3, 17.5, 100.0] {
                let numeric =
                    gauss_legendre(0.0, u, 20, |v| [seg.c_h_at(v) * seg.theta_at(v).cos(), 0.0])[0];
                assert!((seg.heading_change(u) - numeric).abs() < 1e-15, "u = {u}");
            }
        }
    }

    #[test]
    fn kinds_follow_end_curvatures() {
        let k = |c: [f64; 2]| {
            Segment::new(0, [0.0, 1.0], c, [0.0; 2], [0.0; 2], 0.0, Vector3::zeros()).kind
        };
        assert_eq!(k([0.0, 0.0]), SegmentKind::Tangent);
        assert_eq!(k([0.01, 0.01]), SegmentKind::Curve);
        assert_eq!(k([0.0, 0.01]), SegmentKind::Spiral);
        assert_eq!(k([0.01, -0.01]), SegmentKind::Spiral);
    }

    #[test]
    fn frenet_bank_limits_follow_the_spec_sign_rule() {
        // Spiral from C_H = 0 upwards with θ rising: right limit at the start is −π/2.
        let up = spiral([0.0, 0.005]);
        assert_eq!(up.state(0.0, Limit::Right, 9.81).phi_frenet, -FRAC_PI_2);
        // Spiral back down to 0 (curve → tangent), θ rising: left limit at its end, σ = −sign(C_H') = +1.
        let down = Segment::new(
            0,
            [0.0, 50.0],
            [0.004, 0.0],
            [0.0, 0.005],
            [0.0; 2],
            0.0,
            Vector3::zeros(),
        );
        assert_eq!(down.state(50.0, Limit::Left, 9.81).phi_frenet, -FRAC_PI_2);
        // Tangent with a vertical curve: σ = 1.
        let vertical = Segment::new(
            0,
            [0.0, 50.0],
            [0.0, 0.0],
            [0.0, -0.005],
            [0.0; 2],
            0.0,
            Vector3::zeros(),
        );
        assert_eq!(
            vertical.state(20.0, Limit::Right, 9.81).phi_frenet,
            FRAC_PI_2
        );
        // κ keeps the sign of σ|C_V| there, and the balance speeds are defined.
        let st = up.state(0.0, Limit::Right, 9.81);
        assert!((st.kappa - up.c_v()).abs() < 1e-20);
        assert!(st.balance_speed_frenet.is_some());
        assert!(st.balance_speed_track.is_none());
    }

    #[test]
    fn balance_speeds_stay_finite_for_the_smallest_curvatures() {
        let g = 9.81;
        let tiny = 5e-324_f64;
        // √(0.1962 / 4.9e-324) ≈ 2e161, through logarithms as an independent check.
        let expected = (0.5 * ((g * 0.02f64).ln() - tiny.ln())).exp();
        let v = signed_speed(g * 0.02, tiny);
        assert!(
            v.is_finite() && (v / expected - 1.0).abs() < 1e-12,
            "{v} vs {expected}"
        );
        assert!(signed_speed(-g * 0.02, tiny) < 0.0);
        assert_eq!(signed_speed(0.0, tiny), 0.0);
        // Ordinary values are the plain signed square root.
        assert_eq!(signed_speed(2.0, 0.5), 2.0);
        assert_eq!(signed_speed(-2.0, 0.5), -2.0);
    }

    #[test]
    fn curvature_magnitude_is_the_norm_of_its_components() {
        let seg = spiral([0.01, -0.03]);
        for u in [0.0, 30.0, 99.0] {
            let st = seg.state(u, Limit::Right, 9.81);
            let expect = ((st.c_h * st.theta.cos().powi(2)).powi(2) + st.c_v.powi(2)).sqrt();
            assert!((st.kappa.abs() - expect).abs() < 1e-15);
        }
    }
}
