//! The elements of an alignment as plain values: where each starts and
//! ends, and the parameters of its horizontal, vertical or cant law, with
//! the settings that say how stations and the bank angle are read. The laws
//! themselves are evaluated in `laws`; the lists are checked in `alignment`.

use super::polynomial::Polynomial;
use super::shape::Shape;

crate::named::named_enum! {
    /// How distances along the track are measured (SPEC section 6).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Stationing {
        /// Stations are the 3D arc length s (segment tables, P1).
        #[default]
        Arc => "arc",
        /// Stations are the horizontal distance u, du/ds = cos θ (IFC, LandXML).
        Horizontal => "horizontal",
    }
}

crate::named::named_enum! {
    /// How the track bank angle follows the cant shape g(ξ) (SPEC section 6).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum BankInterpolation {
        /// φ_t = φ_t,start + Δφ_t·g(ξ) (P1's independent interpolation).
        #[default]
        Angle => "angle",
        /// e = e_start + Δe·g(ξ) and φ_t = asin(e/B) (or atan): the cant itself follows the shape.
        Cant => "cant",
        /// IfcOpenShell's rule (Bonsai's frames): inside a transition φ_t is linear in the
        /// deviating elevation between the end angles asin(e/B); the deviating elevation
        /// follows the shape, so φ_t = φ_t,start + Δφ_t·g(ξ), as `angle` does.
        IfcOpenShell => "ifcopenshell",
    }
}

crate::named::named_enum! {
    /// Where an alignment file's elements are laid out (SPEC section 6, "Placement").
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Placement {
        /// Each horizontal element from its own stated start point and direction, the
        /// misfit to the next stated start taken up inside it (alignment files' default).
        #[default]
        Stated => "stated",
        /// One curve integrated from the first stated point: the misfits add up along the track.
        Integrated => "integrated",
    }
}

crate::named::named_enum! {
    /// How the track bank angle φ_t follows from the cant e and the cant base B.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum BankFormula {
        /// φ_t = asin(e/B): B is the distance between the rail contact points (SPEC default).
        #[default]
        Asin => "asin",
        /// φ_t = atan(e/B): B is the horizontal projection of that distance.
        Atan => "atan",
    }
}

crate::named::named_enum! {
    /// The line the track is canted about (SPEC section 7): where the rails
    /// lie relative to the reference line the nodes follow.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
    #[serde(rename_all = "snake_case")]
    pub enum CantPivot {
        /// The nodes are the track centre; the rails are r ± (B/2)·n_t (segment tables).
        #[default]
        Centreline => "centreline",
        /// The low rail keeps the reference line's level: the centre is lifted by (B/2)·|sin φ_t| (IFC's deviating elevation, GENSYS).
        LowRail => "low_rail",
        /// The high rail keeps the reference line's level: the centre is lowered by (B/2)·|sin φ_t|.
        HighRail => "high_rail",
        /// The left rail keeps the reference line's level, whichever way the track is canted (LandXML leftRail).
        LeftRail => "left_rail",
        /// The right rail keeps the reference line's level (LandXML rightRail).
        RightRail => "right_rail",
    }
}

impl BankFormula {
    /// φ_t of cant `e` over cant base `b`.
    pub fn bank_angle(self, e: f64, b: f64) -> f64 {
        match self {
            BankFormula::Asin => (e / b).asin(),
            BankFormula::Atan => (e / b).atan(),
        }
    }

    /// dφ_t/de at cant `e` over cant base `b`.
    pub fn bank_angle_per_cant(self, e: f64, b: f64) -> f64 {
        match self {
            BankFormula::Asin => 1.0 / (b * b - e * e).sqrt(),
            BankFormula::Atan => b / (b * b + e * e),
        }
    }

    /// d²φ_t/de² at cant `e` over cant base `b`.
    pub fn bank_angle_per_cant_second(self, e: f64, b: f64) -> f64 {
        match self {
            BankFormula::Asin => e / (b * b - e * e).powf(1.5),
            BankFormula::Atan => -2.0 * b * e / (b * b + e * e).powi(2),
        }
    }
}

/// The law of the horizontal curvature C_H along an element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HorizontalLaw {
    /// C_H = C_start·(1 − f(ξ)) + C_end·f(ξ) (SPEC section 6); for the
    /// Viennese shape plus the cant-coupled term, with `h` the height of the
    /// centre of gravity above the rails [m].
    Shaped {
        /// C_H at the start [1/m], > 0 turning left.
        start: f64,
        /// C_H at the end [1/m].
        end: f64,
        /// The law f.
        shape: Shape,
        /// Centre-of-gravity height h [m] of the Viennese bend (0 otherwise).
        h: f64,
    },
    /// The cubic parabola y = a·x³ along the tangent at its straight end (IFC
    /// CUBIC), between a tangent (C_H = 0) and a curve of radius R, in either
    /// order: from the tangent to the curve (`start` = 0) or, mirrored, from
    /// the curve to the tangent (`end` = 0). The station runs along the curve
    /// and the element's length L is its length along the curve (the variant
    /// IfcOpenShell evaluates).
    Cubic {
        /// C_H at the start [1/m]: 0, or 1/R for a cubic from a curve.
        start: f64,
        /// C_H at the end [1/m]: 1/R, or 0 for a cubic to a tangent.
        end: f64,
        /// The coefficient a [1/m²] where the source states it (an IFC
        /// IfcPolynomialCurve); otherwise a = 1/(6RL) with R signed like
        /// the curvature (the buildingSMART rule).
        coefficient: Option<f64>,
        /// The parabola's extent X along the tangent [m] where the source
        /// states it with the coefficient: the element then turns as that arc
        /// of the parabola does, its arc length mapped evenly onto the
        /// element's length (the two differ where a file's SegmentLength is
        /// not the arc length of the curve it represents), so that its end
        /// direction is the parabola's.
        extent: Option<f64>,
    },
    /// The Finnish biquadratic parabola (InfraModel `biquadraticParabola`):
    /// y(x) along the tangent at its straight end with y'' = (1/R)·2(x/L)²
    /// up to x = L/2 and (1/R)(1 − 2(1 − x/L)²) after (Helmert's law in x
    /// instead of the arc length), L the element's length; the element runs
    /// along the curve for its length L, so it stops a little before x = L.
    /// From a tangent (`start` = 0) or, mirrored, to one (`end` = 0).
    BiquadraticParabola {
        /// C_H at the start [1/m]: 0, or 1/R from a curve.
        start: f64,
        /// C_H at the end [1/m]: 1/R, or 0 to a tangent.
        end: f64,
    },
    /// C_H = P(ξ) [1/m], a polynomial in ξ = (u − start)/(end − start): the
    /// blends `trackprep smooth` writes.
    Polynomial(Polynomial),
}

impl HorizontalLaw {
    /// C_H at the element's start.
    pub fn start_curvature(&self) -> f64 {
        match *self {
            HorizontalLaw::Shaped { start, .. } => start,
            HorizontalLaw::Cubic { start, .. } => start,
            HorizontalLaw::BiquadraticParabola { start, .. } => start,
            HorizontalLaw::Polynomial(p) => p.value(0.0),
        }
    }

    /// The nominal C_H at the element's end (the curvature the element leads to).
    pub fn end_curvature(&self) -> f64 {
        match *self {
            HorizontalLaw::Shaped { end, .. } => end,
            HorizontalLaw::Cubic { end, .. } => end,
            HorizontalLaw::BiquadraticParabola { end, .. } => end,
            HorizontalLaw::Polynomial(p) => p.value(1.0),
        }
    }

    /// The name of the law, as tables write it.
    pub fn name(&self) -> &'static str {
        match self {
            HorizontalLaw::Shaped { shape, .. } => shape.name(),
            HorizontalLaw::Cubic { .. } => "cubic",
            HorizontalLaw::BiquadraticParabola { .. } => "biquadratic_parabola",
            HorizontalLaw::Polynomial(_) => "polynomial",
        }
    }
}

/// The law of the vertical profile along an element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VerticalLaw {
    /// A circular vertical arc: θ linear in the arc length s (C_V constant),
    /// a constant gradient where θ is the same at both ends.
    Arc {
        /// θ at the start [rad].
        start: f64,
        /// θ at the end [rad].
        end: f64,
    },
    /// A parabolic arc: the grade tan θ linear in the horizontal distance u.
    Parabola {
        /// tan θ at the start.
        start: f64,
        /// tan θ at the end.
        end: f64,
    },
    /// A vertical clothoid: C_V linear in the element's distance (its
    /// stations), from θ at the start.
    Clothoid {
        /// θ at the start [rad].
        start: f64,
        /// C_V at the start [1/m].
        c_v_start: f64,
        /// C_V at the end [1/m].
        c_v_end: f64,
    },
}

impl VerticalLaw {
    /// The name of the law, as tables write it.
    pub fn name(&self) -> &'static str {
        match self {
            VerticalLaw::Arc { .. } => "arc",
            VerticalLaw::Parabola { .. } => "parabola",
            VerticalLaw::Clothoid { .. } => "clothoid",
        }
    }
}

/// The cant along an element: e = e_start·(1 − g(ξ)) + e_end·g(ξ) (or φ_t so, by the bank interpolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantLaw {
    /// Cant e at the start [m], signed like the curvature it balances.
    pub start: f64,
    /// Cant at the end [m].
    pub end: f64,
    /// The law g.
    pub shape: Shape,
    /// Where given, e = P(ξ) [m] instead (a blend `trackprep smooth`
    /// writes, P(0) = `start`, P(1) = `end`), whatever the bank
    /// interpolation: e and its derivatives are what a blend matches.
    pub polynomial: Option<Polynomial>,
}

/// One element of a list: the stations where it starts and ends, and its law.
///
/// Both ends are stored, not a length, so that an element ends exactly where
/// the next one starts and a law reaches its end value exactly there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element<L> {
    /// Station of the start [m].
    pub start: f64,
    /// Station of the end [m], > start.
    pub end: f64,
    /// The law along it.
    pub law: L,
}

impl<L> Element<L> {
    /// Length in stations [m].
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
}
