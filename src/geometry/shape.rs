//! Transition shapes (SPEC section 6): how a quantity goes from its start
//! value to its end value along an element, as a law f(ξ) of the fraction
//! ξ = (distance − start)/L ∈ [0, 1], with f(0) = 0 and f(1) = 1.
//!
//! The same laws serve the horizontal curvature (`transition`) and the cant
//! (`cant_transition`). Every shape here is symmetric, f(1 − ξ) = 1 − f(ξ),
//! so a value is formed as `start·f(1 − ξ) + end·f(ξ)`: exact at both ends,
//! and accurate near either end, where the sign of a value passing through
//! zero decides the Frenet bank angle's one-sided limit.

/// A transition law f(ξ).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Shape {
    /// f = ξ: the clothoid for curvature, a linear ramp for cant (P1).
    #[default]
    Linear,
    /// f = 3ξ² − 2ξ³ (Bloss).
    Bloss,
    /// f = (1 − cos πξ)/2.
    Cosine,
    /// f = ξ − sin(2πξ)/(2π).
    Sine,
    /// f = 2ξ² for ξ ≤ ½, 1 − 2(1 − ξ)² after (Helmert, Schramm).
    Helmert,
    /// f = 35ξ⁴ − 84ξ⁵ + 70ξ⁶ − 20ξ⁷ (Wiener Bogen); for curvature with the
    /// cant-coupled term of [`viennese_coupling`].
    Viennese,
}

use std::f64::consts::PI;

impl Shape {
    /// Every shape, in the order the docs list them.
    pub const ALL: [Shape; 6] = [
        Shape::Linear,
        Shape::Bloss,
        Shape::Cosine,
        Shape::Sine,
        Shape::Helmert,
        Shape::Viennese,
    ];

    /// The name used in tables and reports.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Linear => "linear",
            Shape::Bloss => "bloss",
            Shape::Cosine => "cosine",
            Shape::Sine => "sine",
            Shape::Helmert => "helmert",
            Shape::Viennese => "viennese",
        }
    }

    /// The shape a table names (case-insensitive; `clothoid` is the linear
    /// curvature law, `schramm` Helmert's, `wiener` the Viennese bend).
    pub fn from_name(name: &str) -> Option<Shape> {
        Some(match name.trim().to_ascii_lowercase().as_str() {
            "" | "linear" | "clothoid" => Shape::Linear,
            "bloss" => Shape::Bloss,
            "cosine" => Shape::Cosine,
            "sine" | "sinusoid" => Shape::Sine,
            "helmert" | "schramm" => Shape::Helmert,
            "viennese" | "wiener" | "viennesebend" => Shape::Viennese,
            _ => return None,
        })
    }

    /// f(ξ).
    pub fn value(self, x: f64) -> f64 {
        match self {
            Shape::Linear => x,
            Shape::Bloss => x * x * (3.0 - 2.0 * x),
            Shape::Cosine => (1.0 - (PI * x).cos()) / 2.0,
            Shape::Sine => x - (2.0 * PI * x).sin() / (2.0 * PI),
            Shape::Helmert => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    let r = 1.0 - x;
                    1.0 - 2.0 * r * r
                }
            }
            Shape::Viennese => {
                let x4 = x * x * x * x;
                x4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)))
            }
        }
    }

    /// f′(ξ).
    pub fn slope(self, x: f64) -> f64 {
        match self {
            Shape::Linear => 1.0,
            Shape::Bloss => 6.0 * x * (1.0 - x),
            // sin(πx) = sin(π(1 − x)): evaluated on the nearer end, so the slope is exactly 0 at both.
            Shape::Cosine => PI / 2.0 * (PI * x.min(1.0 - x)).sin(),
            Shape::Sine => 1.0 - (2.0 * PI * x.min(1.0 - x)).cos(),
            Shape::Helmert => {
                if x <= 0.5 {
                    4.0 * x
                } else {
                    4.0 * (1.0 - x)
                }
            }
            Shape::Viennese => {
                let q = x * (1.0 - x);
                140.0 * q * q * q
            }
        }
    }

    /// f″(ξ); for Helmert's law, whose f″ jumps at ½, the value on the side of larger ξ there.
    pub fn curvature(self, x: f64) -> f64 {
        match self {
            Shape::Linear => 0.0,
            Shape::Bloss => 6.0 - 12.0 * x,
            Shape::Cosine => PI * PI / 2.0 * (PI * x).cos(),
            Shape::Sine => {
                let r = x.min(1.0 - x);
                let sign = if x <= 0.5 { 1.0 } else { -1.0 };
                sign * 2.0 * PI * (2.0 * PI * r).sin()
            }
            Shape::Helmert => {
                if x < 0.5 {
                    4.0
                } else {
                    -4.0
                }
            }
            Shape::Viennese => {
                let q = x * (1.0 - x);
                420.0 * q * q * (1.0 - 2.0 * x)
            }
        }
    }

    /// F(ξ) = ∫₀^ξ f, for headings in closed form.
    pub fn integral(self, x: f64) -> f64 {
        match self {
            Shape::Linear => x * x / 2.0,
            Shape::Bloss => x * x * x * (1.0 - x / 2.0),
            Shape::Cosine => x / 2.0 - (PI * x).sin() / (2.0 * PI),
            Shape::Sine => x * x / 2.0 + ((2.0 * PI * x).cos() - 1.0) / (4.0 * PI * PI),
            Shape::Helmert => {
                if x <= 0.5 {
                    2.0 * x * x * x / 3.0
                } else {
                    let r = 1.0 - x;
                    x - 0.5 + 2.0 * r * r * r / 3.0
                }
            }
            Shape::Viennese => {
                let x5 = x * x * x * x * x;
                x5 * (7.0 + x * (-14.0 + x * (10.0 - 2.5 * x)))
            }
        }
    }

    /// `start·(1 − f(ξ)) + end·f(ξ)`, formed from f(1 − ξ) and f(ξ) so that it
    /// is exact at both ends and keeps its sign near them.
    pub fn blend(self, start: f64, end: f64, x: f64) -> f64 {
        // A constant stays exactly constant (a curve's C_H, a cant plateau).
        if x <= 0.0 || start == end {
            return start;
        }
        if x >= 1.0 {
            return end;
        }
        start * self.value(1.0 - x) + end * self.value(x)
    }

    /// ∫ over ξ ∈ [a, b] of `start·(1 − f) + end·f`, per unit of ξ.
    pub fn blend_integral(self, start: f64, end: f64, a: f64, b: f64) -> f64 {
        start * (self.integral(1.0 - a) - self.integral(1.0 - b))
            + end * (self.integral(b) - self.integral(a))
    }
}

/// The Viennese bend's cant-coupled curvature term, per unit of its
/// coefficient −(420 h/L²)(ψ_e − ψ_s) (SPEC section 6): w(ξ) = ξ² − 4ξ³ + 5ξ⁴ − 2ξ⁵,
/// which is 0 with its slope at both ends and integrates to 0 over [0, 1],
/// so it leaves the heading at the element's end unchanged.
pub mod viennese_coupling {
    /// w(ξ).
    pub fn value(x: f64) -> f64 {
        x * x * (1.0 + x * (-4.0 + x * (5.0 - 2.0 * x)))
    }

    /// w′(ξ).
    pub fn slope(x: f64) -> f64 {
        x * (2.0 + x * (-12.0 + x * (20.0 - 10.0 * x)))
    }

    /// w″(ξ).
    pub fn curvature(x: f64) -> f64 {
        2.0 + x * (-24.0 + x * (60.0 - 40.0 * x))
    }

    /// ∫₀^ξ w.
    pub fn integral(x: f64) -> f64 {
        let x3 = x * x * x;
        x3 * (1.0 / 3.0 + x * (-1.0 + x * (1.0 - x / 3.0)))
    }

    /// The coefficient −(420 h/L²)(ψ_e − ψ_s) [1/m] of w in C_H, with ψ = e/B
    /// at the element's ends, h the centre-of-gravity height [m] and L its length [m].
    pub fn coefficient(h: f64, length: f64, psi_start: f64, psi_end: f64) -> f64 {
        -420.0 * h / (length * length) * (psi_end - psi_start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::quadrature::gauss_legendre;

    #[test]
    fn every_shape_runs_from_zero_to_one_symmetrically() {
        for shape in Shape::ALL {
            assert_eq!(shape.value(0.0), 0.0, "{shape:?}");
            assert!((shape.value(1.0) - 1.0).abs() < 1e-15, "{shape:?}");
            for x in [0.1, 0.25, 0.37, 0.5, 0.8] {
                assert!(
                    (shape.value(1.0 - x) - (1.0 - shape.value(x))).abs() < 1e-13,
                    "{shape:?} at {x}"
                );
            }
            assert!((shape.integral(1.0) - 0.5).abs() < 1e-15, "{shape:?}");
            assert_eq!(shape.blend(0.002, 0.004, 0.0), 0.002);
            assert_eq!(shape.blend(0.002, 0.004, 1.0), 0.004);
        }
    }

    #[test]
    fn derivatives_and_integrals_agree_with_the_values() {
        let h = 1e-5;
        for shape in Shape::ALL {
            for x in [0.05, 0.3, 0.45, 0.55, 0.7, 0.95] {
                let fd = (shape.value(x + h) - shape.value(x - h)) / (2.0 * h);
                assert!((shape.slope(x) - fd).abs() < 1e-8, "{shape:?} f' at {x}");
                let fd2 = (shape.slope(x + h) - shape.slope(x - h)) / (2.0 * h);
                assert!(
                    (shape.curvature(x) - fd2).abs() < 1e-6,
                    "{shape:?} f'' at {x}"
                );
                // Helmert's law has a kink at ½: integrate each smooth piece on its own.
                let mid = x.min(0.5);
                let f = |v: f64| [shape.value(v), 0.0];
                let q = gauss_legendre(0.0, mid, 8, f)[0] + gauss_legendre(mid, x, 8, f)[0];
                assert!((shape.integral(x) - q).abs() < 1e-14, "{shape:?} F at {x}");
            }
        }
        for x in [0.05, 0.3, 0.7, 0.95] {
            use viennese_coupling as w;
            let fd = (w::value(x + h) - w::value(x - h)) / (2.0 * h);
            assert!((w::slope(x) - fd).abs() < 1e-9);
            let fd2 = (w::slope(x + h) - w::slope(x - h)) / (2.0 * h);
            assert!((w::curvature(x) - fd2).abs() < 1e-7);
            let q = gauss_legendre(0.0, x, 8, |v| [w::value(v), 0.0])[0];
            assert!((w::integral(x) - q).abs() < 1e-15);
        }
        assert!(viennese_coupling::integral(1.0).abs() < 1e-15);
    }

    #[test]
    fn the_smooth_shapes_start_and_end_with_zero_slope() {
        for shape in [
            Shape::Bloss,
            Shape::Cosine,
            Shape::Sine,
            Shape::Helmert,
            Shape::Viennese,
        ] {
            assert!(shape.slope(0.0).abs() < 1e-15 && shape.slope(1.0).abs() < 1e-15);
            // Exactly zero, so a joint's rate jump is exactly zero too.
            assert_eq!(
                (shape.slope(0.0), shape.slope(1.0)),
                (0.0, 0.0),
                "{shape:?}"
            );
        }
        // The sine and Viennese laws are smoother still: zero curvature at the ends.
        for shape in [Shape::Sine, Shape::Viennese] {
            assert_eq!(
                (shape.curvature(0.0), shape.curvature(1.0)),
                (0.0, 0.0),
                "{shape:?}"
            );
        }
    }

    #[test]
    fn a_blend_through_zero_keeps_its_sign_near_the_end() {
        // Curve → tangent with a Viennese law: just before the end C_H is tiny but positive.
        let c = Shape::Viennese.blend(0.004, 0.0, 1.0 - 1e-5);
        assert!(c > 0.0 && c < 1e-20, "{c}");
        let integral = Shape::Bloss.blend_integral(0.002, 0.004, 0.0, 1.0);
        assert!((integral - 0.003).abs() < 1e-18);
    }

    #[test]
    fn names_read_back() {
        for shape in Shape::ALL {
            assert_eq!(Shape::from_name(shape.name()), Some(shape));
        }
        assert_eq!(Shape::from_name("Clothoid"), Some(Shape::Linear));
        assert_eq!(Shape::from_name("Schramm"), Some(Shape::Helmert));
        assert_eq!(Shape::from_name("spline"), None);
    }
}
