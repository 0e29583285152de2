//! The quantities of SPEC sections 2 and 6 at one point, each a function of
//! the track angles and curvatures there, named for what it returns.
//!
//! Arguments are SI: curvatures and rates per metre of arc length s, gravity
//! in m/s². Angles are passed as an [`Angle`], which carries its sine and
//! cosine, so that a point's quantities share one evaluation of each.

use std::f64::consts::FRAC_PI_2;

/// An angle [rad] with its sine and cosine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angle {
    /// The angle [rad].
    pub value: f64,
    /// sin of it.
    pub sin: f64,
    /// cos of it.
    pub cos: f64,
}

impl Angle {
    /// `value` with its sine and cosine.
    pub fn new(value: f64) -> Angle {
        let (sin, cos) = value.sin_cos();
        Angle { value, sin, cos }
    }

    /// tan of it.
    pub fn tan(&self) -> f64 {
        self.sin / self.cos
    }
}

/// The last [`Angle`] made, so that a run of points sharing an angle (θ on
/// a constant grade, φ_t on a curve, ψ on a tangent) evaluates its sine and
/// cosine once. It compares the bits of the value, so it returns exactly
/// what [`Angle::new`] returns.
#[derive(Debug, Clone, Copy)]
pub struct AngleMemo {
    last: Angle,
}

impl Default for AngleMemo {
    fn default() -> AngleMemo {
        AngleMemo {
            last: Angle::new(0.0),
        }
    }
}

impl AngleMemo {
    /// [`Angle::new`] of `value`, from the memo if it holds the same bits.
    #[inline(always)]
    pub fn angle(&mut self, value: f64) -> Angle {
        if value.to_bits() != self.last.value.to_bits() {
            // Returned as computed, not read back: a read of what was just
            // stored stalls where the stores cannot forward to it.
            let angle = Angle::new(value);
            self.last = angle;
            return angle;
        }
        self.last
    }
}

/// The last `value.cos()` computed, as [`AngleMemo`] for a cosine alone
/// (kept apart so that it is `cos` itself, whatever `sin_cos` calls).
#[derive(Debug, Clone, Copy)]
pub struct CosMemo {
    value: f64,
    cos: f64,
}

impl Default for CosMemo {
    fn default() -> CosMemo {
        CosMemo {
            value: 0.0,
            cos: 0f64.cos(),
        }
    }
}

impl CosMemo {
    /// `value.cos()`, from the memo if it holds the same bits.
    #[inline(always)]
    pub fn cos(&mut self, value: f64) -> f64 {
        if value.to_bits() != self.value.to_bits() {
            let cos = value.cos();
            self.value = value;
            self.cos = cos;
            return cos;
        }
        self.cos
    }
}

/// Frenet bank angle φ = atan(−C_V / (C_H cos²θ)) (P1-9).
///
/// Where C_H = 0 it is the one-sided limit of SPEC section 2: φ = 0 if also
/// C_V = 0, else −sign(C_V)·σ·π/2 with σ = `sigma`, the sign of C_H just
/// beyond the point on the limit's side (1 where C_H is 0 throughout).
///
/// ```
/// use trackprep::geometry::quantities::{phi_frenet, Angle};
/// let flat = Angle::new(0.0);
/// // Table 1's spiral: C_V > 0, C_H growing from 0 — the right-hand limit is −π/2.
/// assert_eq!(phi_frenet(0.0, 3.28e-4, &flat, 1.0), -std::f64::consts::FRAC_PI_2);
/// // A flat curve has no Frenet bank angle, whatever its cant.
/// assert_eq!(phi_frenet(0.00286, 0.0, &flat, 1.0), 0.0);
/// ```
pub fn phi_frenet(c_h: f64, c_v: f64, theta: &Angle, sigma: f64) -> f64 {
    if c_h != 0.0 {
        let ct = theta.cos;
        (-c_v / (c_h * ct * ct)).atan()
    } else if c_v == 0.0 {
        0.0
    } else {
        -c_v.signum() * sigma.signum() * FRAC_PI_2
    }
}

/// dφ/ds of the Frenet bank angle (P1-9 differentiated, SPEC section 6):
/// [C_V (C_H′ cos²θ − 2 C_H C_V sinθ cosθ) − C_V′ C_H cos²θ] / (C_H² cos⁴θ + C_V²),
/// and 0 where C_H and C_V are both 0.
///
/// ```
/// use trackprep::geometry::quantities::{phi_frenet_rate, Angle};
/// // A helix (constant C_H and C_V, θ = 0): φ is constant.
/// assert_eq!(phi_frenet_rate(0.01, 0.0, 0.002, 0.0, &Angle::new(0.0)), 0.0);
/// ```
pub fn phi_frenet_rate(c_h: f64, c_h_rate: f64, c_v: f64, c_v_rate: f64, theta: &Angle) -> f64 {
    if c_h == 0.0 && c_v == 0.0 {
        return 0.0;
    }
    let (st, ct) = (theta.sin, theta.cos);
    let c2 = ct * ct;
    (c_v * (c_h_rate * c2 - 2.0 * c_h * c_v * st * ct) - c_v_rate * c_h * c2)
        / (c_h * c_h * c2 * c2 + c_v * c_v)
}

/// Signed curvature κ = C_H cos²θ cosφ − C_V sinφ (P1-4, P1-6); with the
/// Frenet bank angle, |κ| = √((C_H cos²θ)² + C_V²).
///
/// ```
/// use trackprep::geometry::quantities::{kappa, phi_frenet, Angle};
/// let (c_h, c_v, theta) = (0.004, 0.001, Angle::new(0.02));
/// let phi = Angle::new(phi_frenet(c_h, c_v, &theta, 1.0));
/// let expect = ((c_h * theta.cos.powi(2)).powi(2) + c_v * c_v).sqrt();
/// assert!((kappa(c_h, c_v, &theta, &phi) - expect).abs() < 1e-18);
/// ```
pub fn kappa(c_h: f64, c_v: f64, theta: &Angle, phi: &Angle) -> f64 {
    let ct = theta.cos;
    c_h * ct * ct * phi.cos - c_v * phi.sin
}

/// The heading rate ψ′ = dψ/ds = C_H cos θ (SPEC section 2).
pub fn heading_rate(c_h: f64, theta: &Angle) -> f64 {
    c_h * theta.cos
}

/// The bank-angle rate φ′ = ψ′ sin θ − τ that a torsion τ implies (P1-4
/// solved for φ′): how a node file's torsion gives back the slope of its bank angle.
pub fn bank_rate_from_torsion(psi_rate: f64, theta: &Angle, tau: f64) -> f64 {
    psi_rate * theta.sin - tau
}

/// Torsion τ = ψ′ sinθ − φ′ (P1-4), ψ′ = dψ/ds and φ′ the rate of the bank
/// angle used (the Frenet one for `tau_frenet`, φ_t for `tau_linear`).
pub fn torsion(psi_rate: f64, theta: &Angle, phi_rate: f64) -> f64 {
    psi_rate * theta.sin - phi_rate
}

/// The signed speed with v² = numerator / denominator (SPEC section 2:
/// sign(v²)·√|v²|), `None` where the denominator is 0. Taken as a ratio of
/// square roots where the quotient itself would overflow or underflow, so a
/// curvature of 1e-320 still gives a finite speed.
pub fn signed_speed(numerator: f64, denominator: f64) -> Option<f64> {
    if denominator == 0.0 {
        return None;
    }
    let v2 = numerator / denominator;
    Some(if v2.is_finite() && (v2 != 0.0 || numerator == 0.0) {
        v2.signum() * v2.abs().sqrt()
    } else {
        numerator.signum() * denominator.signum() * numerator.abs().sqrt()
            / denominator.abs().sqrt()
    })
}

/// Balance speed v² = g cosθ sinφ / κ (P1-7), signed, for a bank angle φ
/// (Frenet: `balance_speed_frenet`; φ_t: `balance_speed_linear`); `None` where κ = 0.
///
/// ```
/// use trackprep::geometry::quantities::{balance_speed, Angle};
/// // A flat curve of radius 350 m banked by 0.1 rad, with φ and κ of that bank.
/// let v = balance_speed(9.81, &Angle::new(0.0), &Angle::new(0.1), 0.1f64.cos() / 350.0).unwrap();
/// assert!((v - (9.81 * 350.0 * 0.1f64.tan()).sqrt()).abs() < 1e-12);
/// ```
pub fn balance_speed(gravity: f64, theta: &Angle, phi: &Angle, kappa: f64) -> Option<f64> {
    signed_speed(gravity * theta.cos * phi.sin, kappa)
}

/// The practical balance speed v² = g tanφ_t / C_H, signed; `None` where C_H = 0.
///
/// ```
/// use trackprep::geometry::quantities::{balance_speed_track, Angle};
/// // Table 1's curve: e = 0.0381 m on B = 1.5 m, C_H = 0.00286 1/m.
/// let v = balance_speed_track(9.81, &Angle::new((0.0381f64 / 1.5).asin()), 0.00286).unwrap();
/// assert!((v - 9.3355).abs() < 1e-4);
/// ```
pub fn balance_speed_track(gravity: f64, phi_t: &Angle, c_h: f64) -> Option<f64> {
    signed_speed(gravity * phi_t.tan(), c_h)
}

/// z of the normal n(ψ, θ, φ) = −cosθ sinφ (P1-2; P1 Figure 10 with φ_t).
pub fn normal_z(theta: &Angle, phi: &Angle) -> f64 {
    -theta.cos * phi.sin
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bank_rate_is_the_derivative_of_the_bank_angle() {
        // Along a spiral with linear C_H and C_V, θ = θ0 + ∫C_V: φ(s) by finite differences.
        let (a, b, cv0, cv1, t0) = (0.001, 2e-5, 1e-4, -3e-6, 0.01);
        let at = |s: f64| {
            let c_v = cv0 + cv1 * s;
            let theta = t0 + cv0 * s + cv1 * s * s / 2.0;
            (a + b * s, c_v, theta)
        };
        for s in [1.0, 20.0, 60.0] {
            let h = 1e-4;
            let phi = |s: f64| {
                let (c_h, c_v, th) = at(s);
                phi_frenet(c_h, c_v, &Angle::new(th), 1.0)
            };
            let fd = (phi(s + h) - phi(s - h)) / (2.0 * h);
            let (c_h, c_v, th) = at(s);
            let exact = phi_frenet_rate(c_h, b, c_v, cv1, &Angle::new(th));
            assert!(
                (exact - fd).abs() < 1e-9 * (1.0 + fd.abs()),
                "{exact} vs {fd}"
            );
        }
    }

    #[test]
    fn one_sided_limits_follow_the_sign_rule() {
        let flat = Angle::new(0.0);
        assert_eq!(phi_frenet(0.0, 1e-4, &flat, -1.0), FRAC_PI_2);
        assert_eq!(phi_frenet(0.0, -1e-4, &flat, 1.0), FRAC_PI_2);
        assert_eq!(phi_frenet(0.0, 0.0, &Angle::new(0.1), -1.0), 0.0);
        assert_eq!(phi_frenet_rate(0.0, 1e-5, 0.0, 0.0, &flat), 0.0);
    }

    #[test]
    fn speeds_are_signed_and_undefined_without_curvature() {
        assert_eq!(signed_speed(-4.0, 1.0), Some(-2.0));
        assert_eq!(signed_speed(4.0, -1.0), Some(-2.0));
        assert_eq!(signed_speed(1.0, 0.0), None);
        assert_eq!(balance_speed_track(9.81, &Angle::new(0.05), 0.0), None);
        let v = signed_speed(0.2, 5e-324).unwrap();
        let expected = (0.5 * (0.2f64.ln() - 5e-324f64.ln())).exp();
        assert!((v / expected - 1.0).abs() < 1e-12);
    }
}
