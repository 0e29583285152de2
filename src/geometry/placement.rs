//! Stated placement (SPEC section 6, "Placement"): each horizontal element
//! of an alignment file is laid out from its own stated start point and
//! direction, and what the file leaves between its end and the next stated
//! start (the misfit δ) is taken up inside it by a blend of position,
//! δ·w(ξ), ξ the fraction of the element's length (in stations) and
//! w(ξ) = 3ξ² − 2ξ³ the smoothstep.
//!
//! w(0) = 0 and w(1) = 1, so positions are continuous and the track passes
//! through every stated start; w'(0) = w'(1) = 0, so at both ends of the
//! element its tangent is the element's own (the stated direction at the
//! start). Inside, the blend turns the tangent by at most max|w'|·|δ|/L =
//! 1.5|δ|/L and adds at most max|w''|·|δ|/L² = 6|δ|/L² to the curvature
//! (L the element's length): these are what the node columns ψ, C_H (and
//! everything derived from them) leave out, as [`Blend::bounds`] gives them.

use nalgebra::Vector3;

/// The smoothstep w(ξ) = 3ξ² − 2ξ³, ξ clamped to [0, 1].
pub fn smoothstep(xi: f64) -> f64 {
    let x = xi.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The misfit of one element taken up inside it: the offset δ·w(ξ) added
/// to the positions integrated from its stated start. A horizontal
/// element's δ is in plan (x, y), a vertical element's in height (z); the
/// same bounds hold for the gradient and C_V of a vertical one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blend {
    /// δ: the next stated start (or stated end) minus the element's end as
    /// integrated from its own stated start, (x, y, z) [m].
    pub delta: [f64; 3],
    /// The element's first station [m].
    pub start: f64,
    /// The element's length in stations [m].
    pub length: f64,
}

impl Blend {
    /// The offset at `station` [m].
    pub fn offset(&self, station: f64) -> Vector3<f64> {
        let w = smoothstep((station - self.start) / self.length);
        Vector3::from(self.delta) * w
    }

    /// |δ| [m].
    pub fn size(&self) -> f64 {
        Vector3::from(self.delta).norm()
    }

    /// The largest turn of the tangent [rad] and the largest curvature
    /// [1/m] the blend adds inside the element: 1.5|δ|/L and 6|δ|/L².
    pub fn bounds(&self) -> [f64; 2] {
        let d = self.size();
        [1.5 * d / self.length, 6.0 * d / (self.length * self.length)]
    }
}

/// The blends a segment's positions carry: its horizontal element's and
/// its vertical element's, with the position at its start as integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Blends {
    pub plan: Option<Blend>,
    pub height: Option<Blend>,
    pub raw_start: Vector3<f64>,
}

impl Blends {
    /// The offset both blends add at `station` [m].
    pub fn offset(&self, station: f64) -> Vector3<f64> {
        let part = |b: &Option<Blend>| b.map_or(Vector3::zeros(), |b| b.offset(station));
        part(&self.plan) + part(&self.height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blend_closes_and_keeps_the_end_tangents() {
        let b = Blend {
            delta: [3e-3, -4e-3, 0.0],
            start: 100.0,
            length: 50.0,
        };
        assert_eq!(b.offset(100.0), Vector3::zeros());
        assert!((b.offset(150.0) - Vector3::new(3e-3, -4e-3, 0.0)).norm() < 1e-18);
        let h = 1e-4;
        let slope = |u: f64| (b.offset(u + h) - b.offset(u - h)).norm() / (2.0 * h);
        assert!(slope(100.0 + h) < 1e-8 && slope(150.0 - h) < 1e-8);
        // The largest slope, at the middle, is the stated bound on the turn.
        assert!(
            (slope(125.0) - b.bounds()[0]).abs() < 1e-9,
            "{}",
            slope(125.0)
        );
        // The largest curvature, at the ends (w'' = 6 − 12ξ), is the stated bound on it.
        let h = 1e-2;
        let curve =
            |u: f64| (b.offset(u + h) - 2.0 * b.offset(u) + b.offset(u - h)).norm() / (h * h);
        let c = curve(100.0 + h);
        assert!(
            (c - b.bounds()[1]).abs() < 2e-3 * b.bounds()[1],
            "{c} {:?}",
            b.bounds()
        );
    }
}
