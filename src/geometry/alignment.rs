//! An alignment as geometry sees it: three lists of elements — horizontal
//! curvature, vertical profile and cant — each covering the track from its
//! first to its last station without gaps, with breakpoints that need not
//! coincide (SPEC section 6). Plain values: no files, no line numbers.
//!
//! An [`Alignment`] can only be made valid ([`Alignment::new`]), so a
//! [`super::Track`] built from it needs no further checks.

use super::limits::{MAX_ABS_S, MAX_CANT_BASE, MAX_CURVATURE, MAX_SEGMENT_TURN};

pub use super::element::{
    BankFormula, BankInterpolation, CantLaw, CantPivot, Element, HorizontalLaw, Placement,
    Stationing, VerticalLaw,
};

/// What the geometry needs besides the elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSettings {
    /// Cant base B [m].
    pub cant_base: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
    /// Position of the first station [m].
    pub origin: [f64; 3],
    /// Heading ψ0 at the first station [rad], counter-clockwise from +x.
    pub heading: f64,
    /// asin or atan for φ_t.
    pub bank_formula: BankFormula,
    /// Whether φ_t or the cant follows the cant shape.
    pub bank_interpolation: BankInterpolation,
    /// Arc-length or horizontal stations.
    pub stationing: Stationing,
    /// The line the track is canted about: where the rails lie.
    pub cant_pivot: CantPivot,
}

impl Default for TrackSettings {
    fn default() -> Self {
        TrackSettings {
            cant_base: 1.5,
            gravity: 9.81,
            origin: [0.0; 3],
            heading: 0.0,
            bank_formula: BankFormula::Asin,
            bank_interpolation: BankInterpolation::Angle,
            stationing: Stationing::Arc,
            cant_pivot: CantPivot::Centreline,
        }
    }
}

/// Which of the three element lists a problem is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// The horizontal curvature.
    Horizontal,
    /// The vertical profile.
    Vertical,
    /// The cant.
    Cant,
}

impl Layout {
    /// The name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Horizontal => "horizontal",
            Layout::Vertical => "vertical",
            Layout::Cant => "cant",
        }
    }
}

/// Why an alignment is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AlignmentError {
    /// A list has no element.
    #[error("the {} layout has no element", .0.name())]
    Empty(Layout),
    /// An element's start or length is not finite and positive.
    #[error("{} element {index}: length {length} m: expected a positive finite length", layout.name())]
    Length {
        /// The list.
        layout: Layout,
        /// 0-based index in it.
        index: usize,
        /// The length found.
        length: f64,
    },
    /// An element does not start where the one before it ends.
    #[error("{} element {index} starts at {start} m, not at {expected} m where the one before ends", layout.name())]
    Gap {
        /// The list.
        layout: Layout,
        /// 0-based index in it.
        index: usize,
        /// Its start.
        start: f64,
        /// The end of the element before.
        expected: f64,
    },
    /// The lists do not cover the same stations.
    #[error("the {} layout runs from {start} m to {end} m, the horizontal one from {h_start} m to {h_end} m", layout.name())]
    Extent {
        /// The list that differs from the horizontal one.
        layout: Layout,
        /// Its first station.
        start: f64,
        /// Its last station.
        end: f64,
        /// The horizontal layout's first station.
        h_start: f64,
        /// The horizontal layout's last station.
        h_end: f64,
    },
    /// A value is out of the range the geometry can represent.
    #[error("{} element {index}: {what}", layout.name())]
    Value {
        /// The list.
        layout: Layout,
        /// 0-based index in it.
        index: usize,
        /// What is wrong.
        what: String,
    },
    /// A setting is out of range.
    #[error("{0}")]
    Setting(String),
}

/// A valid alignment: non-empty, gap-free element lists covering the same
/// stations, values the geometry can represent.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    horizontal: Vec<Element<HorizontalLaw>>,
    vertical: Vec<Element<VerticalLaw>>,
    cant: Vec<Element<CantLaw>>,
    settings: TrackSettings,
    stated: Option<Stated>,
}

/// Where an alignment file places its horizontal elements (SPEC section 6,
/// "Placement"): with it, [`super::Track::new`] lays each element out from
/// its own stated start and takes up the misfit to the next one inside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Stated {
    /// Per horizontal element, in order: its stated start point (x, y) [m]
    /// and direction ψ [rad].
    pub starts: Vec<([f64; 2], f64)>,
    /// Where the last element ends, where the file states it [m].
    pub end: Option<[f64; 2]>,
    /// Heights the file states for its profile: (station, z) [m], in
    /// station order. A vertical element that starts at one starts there,
    /// and the misfit to the one at its end is taken up inside it.
    pub heights: Vec<(f64, f64)>,
}

/// Largest mismatch between element ends and starts treated as contiguous,
/// relative to the station magnitude (rounding of sums of lengths).
const CONTIGUITY: f64 = 1e-9;

fn check_list<L>(layout: Layout, list: &[Element<L>]) -> Result<(), AlignmentError> {
    if list.is_empty() {
        return Err(AlignmentError::Empty(layout));
    }
    for (index, e) in list.iter().enumerate() {
        if !(e.start.is_finite() && e.end.is_finite() && e.end > e.start) {
            return Err(AlignmentError::Length {
                layout,
                index,
                length: e.length(),
            });
        }
        if index > 0 {
            let expected = list[index - 1].end;
            let tolerance = CONTIGUITY * (1.0 + expected.abs());
            if (e.start - expected).abs() > tolerance {
                return Err(AlignmentError::Gap {
                    layout,
                    index,
                    start: e.start,
                    expected,
                });
            }
        }
    }
    Ok(())
}

/// Breakpoints closer than this (relative to the station magnitude) are one breakpoint.
pub(crate) const SAME_STATION: f64 = 1e-9;

/// Whether two breakpoints are one (see [`SAME_STATION`]).
pub(crate) fn same_station(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_STATION * (1.0 + a.abs().max(b.abs()))
}

/// e/B at `station` of the cant layout `cant`, as (right-hand, left-hand)
/// limits: what the Viennese bend's coupling reads at its ends.
pub(crate) fn cant_ratio(
    cant: &[Element<CantLaw>],
    settings: &TrackSettings,
    station: f64,
) -> (f64, f64) {
    let ratio = |i: usize| {
        super::laws::Cant::new(
            &cant[i],
            settings.bank_interpolation,
            settings.bank_formula,
            settings.cant_base,
        )
        .cant(station)
            / settings.cant_base
    };
    let right = cant
        .partition_point(|e| e.end <= station)
        .min(cant.len() - 1);
    let left = cant
        .partition_point(|e| e.end < station)
        .min(cant.len() - 1);
    (ratio(right), ratio(left))
}

/// A number for messages: the shortest form that reads back to it.
fn show(x: f64) -> String {
    crate::number::format_f64(x)
}

/// Holds every element to the limits of [`super::limits`]: stations within
/// ±[`MAX_ABS_S`], |C_H| and |C_V| at most [`MAX_CURVATURE`] anywhere on an
/// element (not only at its ends: the Viennese bend's cant coupling, a
/// polynomial, a cubic's stated coefficient), a horizontal element's turn
/// at most [`MAX_SEGMENT_TURN`], |θ| < π/2 all along, |e| < B for a
/// polynomial cant, 0 ≤ h ≤ [`MAX_CANT_BASE`], a cant base up to
/// [`MAX_CANT_BASE`]. These bound every law's values and so the work of
/// integrating it.
fn check_limits(
    horizontal: &[Element<HorizontalLaw>],
    vertical: &[Element<VerticalLaw>],
    cant: &[Element<CantLaw>],
    settings: &TrackSettings,
) -> Result<(), AlignmentError> {
    let bad = |layout, index, what: String| AlignmentError::Value {
        layout,
        index,
        what,
    };
    let b = settings.cant_base;
    if b > MAX_CANT_BASE {
        return Err(AlignmentError::Setting(format!(
            "cant base {} m: expected at most {} m",
            show(b),
            show(MAX_CANT_BASE)
        )));
    }
    fn stations<L>(layout: Layout, list: &[Element<L>]) -> Result<(), AlignmentError> {
        match list
            .iter()
            .position(|e| e.start.abs() > MAX_ABS_S || e.end.abs() > MAX_ABS_S)
        {
            Some(index) => Err(AlignmentError::Value {
                layout,
                index,
                what: format!(
                    "runs from station {} m to {} m: expected stations within ±{} m",
                    show(list[index].start),
                    show(list[index].end),
                    show(MAX_ABS_S)
                ),
            }),
            None => Ok(()),
        }
    }
    stations(Layout::Horizontal, horizontal)?;
    stations(Layout::Vertical, vertical)?;
    stations(Layout::Cant, cant)?;
    for (i, e) in cant.iter().enumerate() {
        if let Some(p) = e.law.polynomial {
            let m = p.max_abs();
            if m.is_nan() || m >= b {
                return Err(bad(
                    Layout::Cant,
                    i,
                    format!(
                        "the cant polynomial reaches {} m: expected |e| < cant base {} m all along",
                        show(m),
                        show(b)
                    ),
                ));
            }
        }
    }
    for (i, e) in horizontal.iter().enumerate() {
        if let HorizontalLaw::Shaped { h, .. } = e.law {
            if !(0.0..=MAX_CANT_BASE).contains(&h) {
                return Err(bad(
                    Layout::Horizontal,
                    i,
                    format!(
                        "h = {} m: expected a centre-of-gravity height between 0 and {} m",
                        show(h),
                        show(MAX_CANT_BASE)
                    ),
                ));
            }
        }
        let law = super::laws::Horizontal::new(e, |station| cant_ratio(cant, settings, station));
        let c = law.curvature_bound();
        if c.is_nan() || c > MAX_CURVATURE {
            return Err(bad(
                Layout::Horizontal,
                i,
                format!(
                    "|C_H| reaches {} 1/m (C_H {} → {} 1/m): expected |C_H| ≤ {} 1/m all along (a radius of at least {} m)",
                    show(c),
                    show(e.law.start_curvature()),
                    show(e.law.end_curvature()),
                    show(MAX_CURVATURE),
                    show(1.0 / MAX_CURVATURE)
                ),
            ));
        }
        let turn = c * e.length();
        if turn > MAX_SEGMENT_TURN {
            return Err(bad(
                Layout::Horizontal,
                i,
                format!(
                    "{} m long at |C_H| up to {} 1/m, it turns by up to {turn:.0} rad: expected at most {} rad per element",
                    show(e.length()),
                    show(c),
                    show(MAX_SEGMENT_TURN)
                ),
            ));
        }
    }
    for (i, e) in vertical.iter().enumerate() {
        let (theta, c_v) = super::laws::Vertical::new(e, settings.stationing).extremes();
        if theta.is_nan() || theta >= std::f64::consts::FRAC_PI_2 {
            return Err(bad(
                Layout::Vertical,
                i,
                format!(
                    "a vertical {} whose θ leaves (−π/2, π/2) within the element: expected a profile no steeper than vertical",
                    e.law.name()
                ),
            ));
        }
        // A clothoid's C_V is the table's `c_v` and where it leads (an arc's
        // or a parabola's follows from the θ or grades at its ends).
        if matches!(e.law, VerticalLaw::Clothoid { .. }) && (c_v.is_nan() || c_v > MAX_CURVATURE) {
            return Err(bad(
                Layout::Vertical,
                i,
                format!(
                    "a vertical {} with |C_V| up to {} 1/m: expected |C_V| ≤ {} 1/m all along (a vertical radius of at least {} m)",
                    e.law.name(),
                    show(c_v),
                    show(MAX_CURVATURE),
                    show(1.0 / MAX_CURVATURE)
                ),
            ));
        }
    }
    Ok(())
}

fn extent<L>(list: &[Element<L>]) -> (f64, f64) {
    (list[0].start, list[list.len() - 1].end)
}

impl Alignment {
    /// Checks and makes an alignment: each list non-empty, elements of
    /// positive length following each other without gaps, all three lists
    /// covering the same stations; |θ| < π/2, |e| < B, finite values.
    pub fn new(
        horizontal: Vec<Element<HorizontalLaw>>,
        vertical: Vec<Element<VerticalLaw>>,
        cant: Vec<Element<CantLaw>>,
        settings: TrackSettings,
    ) -> Result<Alignment, AlignmentError> {
        if !(settings.cant_base > 0.0 && settings.cant_base.is_finite()) {
            return Err(AlignmentError::Setting(format!(
                "cant base {} m: expected a positive length",
                settings.cant_base
            )));
        }
        if !(settings.gravity > 0.0 && settings.gravity.is_finite()) {
            return Err(AlignmentError::Setting(format!(
                "gravity {} m/s²: expected a positive value",
                settings.gravity
            )));
        }
        if !(settings.origin.iter().all(|c| c.is_finite()) && settings.heading.is_finite()) {
            return Err(AlignmentError::Setting(
                "origin and heading: expected finite values".into(),
            ));
        }
        check_list(Layout::Horizontal, &horizontal)?;
        check_list(Layout::Vertical, &vertical)?;
        check_list(Layout::Cant, &cant)?;
        let (h_start, h_end) = extent(&horizontal);
        for (layout, (start, end)) in [
            (Layout::Vertical, extent(&vertical)),
            (Layout::Cant, extent(&cant)),
        ] {
            let tol = CONTIGUITY * (1.0 + h_end.abs().max(h_start.abs()));
            if (start - h_start).abs() > tol || (end - h_end).abs() > tol {
                return Err(AlignmentError::Extent {
                    layout,
                    start,
                    end,
                    h_start,
                    h_end,
                });
            }
        }
        let bad = |layout, index, what: String| AlignmentError::Value {
            layout,
            index,
            what,
        };
        for (i, e) in horizontal.iter().enumerate() {
            let ok = match e.law {
                HorizontalLaw::Shaped { start, end, h, .. } => {
                    start.is_finite() && end.is_finite() && h.is_finite()
                }
                HorizontalLaw::Cubic {
                    start,
                    end,
                    coefficient,
                    extent,
                } => {
                    extent.is_none_or(|x| x.is_finite() && x > 0.0 && coefficient.is_some())
                        && start.is_finite()
                        && end.is_finite()
                        && (start == 0.0) != (end == 0.0)
                        // Curvature 6ax has the sign of a where x > 0 (to a curve), the opposite where x < 0.
                        && coefficient.is_none_or(|a| a.is_finite() && a * (end - start) > 0.0)
                }
                HorizontalLaw::BiquadraticParabola { start, end } => {
                    start.is_finite() && end.is_finite() && (start == 0.0) != (end == 0.0)
                }
                // Finite by construction.
                HorizontalLaw::Polynomial(_) => true,
            };
            if !ok {
                return Err(bad(
                    Layout::Horizontal,
                    i,
                    "expected finite curvatures (and for a cubic or biquadratic parabola, a curvature of 0 at exactly one end, and a cubic's coefficient of the curve's sense)".into(),
                ));
            }
        }
        for (i, e) in vertical.iter().enumerate() {
            let (ok, what) = match e.law {
                VerticalLaw::Arc { start, end } => (
                    start.abs() < std::f64::consts::FRAC_PI_2
                        && end.abs() < std::f64::consts::FRAC_PI_2,
                    "expected |θ| < π/2",
                ),
                VerticalLaw::Parabola { start, end } => (
                    start.is_finite() && end.is_finite(),
                    "expected finite grades",
                ),
                VerticalLaw::Clothoid {
                    start,
                    c_v_start,
                    c_v_end,
                } => (
                    start.abs() < std::f64::consts::FRAC_PI_2
                        && c_v_start.is_finite()
                        && c_v_end.is_finite(),
                    "expected |θ| < π/2 and finite curvatures",
                ),
            };
            if !ok {
                return Err(bad(Layout::Vertical, i, what.into()));
            }
        }
        for (i, e) in cant.iter().enumerate() {
            let b = settings.cant_base;
            if !(e.law.start.abs() < b && e.law.end.abs() < b) {
                return Err(bad(
                    Layout::Cant,
                    i,
                    format!(
                        "cant {} → {} m: expected |e| < cant base {b} m",
                        e.law.start, e.law.end
                    ),
                ));
            }
        }
        check_limits(&horizontal, &vertical, &cant, &settings)?;
        Ok(Alignment {
            horizontal,
            vertical,
            cant,
            settings,
            stated: None,
        })
    }

    /// The alignment placed where `stated` says: one start per horizontal
    /// element, every coordinate finite (else an error, and nothing changes).
    pub fn with_stated(mut self, stated: Stated) -> Result<Alignment, AlignmentError> {
        if stated.starts.len() != self.horizontal.len() {
            return Err(AlignmentError::Setting(format!(
                "{} stated starts for {} horizontal elements: expected one each",
                stated.starts.len(),
                self.horizontal.len()
            )));
        }
        let finite = stated
            .starts
            .iter()
            .all(|(p, d)| p[0].is_finite() && p[1].is_finite() && d.is_finite())
            && stated
                .end
                .is_none_or(|p| p[0].is_finite() && p[1].is_finite())
            && stated
                .heights
                .iter()
                .all(|(s, z)| s.is_finite() && z.is_finite())
            && stated.heights.windows(2).all(|w| w[0].0 <= w[1].0);
        if !finite {
            return Err(AlignmentError::Setting(
                "stated starts: expected finite points, directions and heights, heights in station order".into(),
            ));
        }
        self.stated = Some(stated);
        Ok(self)
    }

    /// Where the file places the horizontal elements, for stated placement
    /// (`None`: one curve integrated from the origin).
    pub fn stated(&self) -> Option<&Stated> {
        self.stated.as_ref()
    }

    /// The stations where a segment of the track starts, and the last one:
    /// the horizontal breakpoints, and the vertical and cant ones that are
    /// not within rounding of one already there (the horizontal layout's
    /// stations win where layouts differ by rounding only).
    pub fn breakpoints(&self) -> Vec<f64> {
        let h = &self.horizontal;
        let mut points: Vec<f64> = h.iter().map(|e| e.start).collect();
        points.push(h[h.len() - 1].end);
        // Vertical starts first, then cant ones, each merged in order: a start
        // is left out where it is within rounding of its neighbours so far.
        for extra in [
            self.vertical.iter().map(|e| e.start).collect::<Vec<f64>>(),
            self.cant.iter().map(|e| e.start).collect(),
        ] {
            let mut merged = Vec::with_capacity(points.len() + extra.len());
            let mut rest = points.iter().copied().peekable();
            for x in extra {
                while let Some(&p) = rest.peek() {
                    if p < x {
                        merged.push(p);
                        rest.next();
                    } else {
                        break;
                    }
                }
                let near = merged.last().is_some_and(|&p| same_station(p, x))
                    || rest.peek().is_some_and(|&p| same_station(p, x));
                if !near {
                    merged.push(x);
                }
            }
            merged.extend(rest);
            points = merged;
        }
        points
    }

    /// The number of nodes a mesh at `spacing` has at most: 1 plus ceil(L/spacing)
    /// for each segment (counted in f64, so a tiny spacing gives a count to
    /// print rather than a saturated integer).
    pub fn node_count(&self, spacing: f64) -> f64 {
        1.0 + self
            .breakpoints()
            .windows(2)
            .map(|w| ((w[1] - w[0]) / spacing).ceil())
            .sum::<f64>()
    }

    /// The horizontal elements, in order.
    pub fn horizontal(&self) -> &[Element<HorizontalLaw>] {
        &self.horizontal
    }

    /// The vertical elements, in order.
    pub fn vertical(&self) -> &[Element<VerticalLaw>] {
        &self.vertical
    }

    /// The cant elements, in order.
    pub fn cant(&self) -> &[Element<CantLaw>] {
        &self.cant
    }

    /// The settings.
    pub fn settings(&self) -> &TrackSettings {
        &self.settings
    }

    /// First and last station [m].
    pub fn stations(&self) -> (f64, f64) {
        extent(&self.horizontal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::Shape;

    fn flat(start: f64, length: f64) -> Element<VerticalLaw> {
        Element {
            start,
            end: start + length,
            law: VerticalLaw::Arc {
                start: 0.0,
                end: 0.0,
            },
        }
    }

    fn straight(start: f64, length: f64) -> Element<HorizontalLaw> {
        Element {
            start,
            end: start + length,
            law: HorizontalLaw::Shaped {
                start: 0.0,
                end: 0.0,
                shape: Shape::Linear,
                h: 0.0,
            },
        }
    }

    fn level(start: f64, length: f64) -> Element<CantLaw> {
        Element {
            start,
            end: start + length,
            law: CantLaw {
                start: 0.0,
                end: 0.0,
                shape: Shape::Linear,
                polynomial: None,
            },
        }
    }

    #[test]
    fn lists_must_be_contiguous_and_cover_the_same_stations() {
        let s = TrackSettings::default();
        assert!(Alignment::new(
            vec![straight(0.0, 100.0)],
            vec![flat(0.0, 40.0), flat(40.0, 60.0)],
            vec![level(0.0, 100.0)],
            s
        )
        .is_ok());
        let e = Alignment::new(vec![], vec![flat(0.0, 1.0)], vec![level(0.0, 1.0)], s).unwrap_err();
        assert_eq!(e, AlignmentError::Empty(Layout::Horizontal));
        let e = Alignment::new(
            vec![straight(0.0, 100.0)],
            vec![flat(0.0, 40.0), flat(41.0, 59.0)],
            vec![level(0.0, 100.0)],
            s,
        )
        .unwrap_err();
        assert!(matches!(
            e,
            AlignmentError::Gap {
                layout: Layout::Vertical,
                index: 1,
                ..
            }
        ));
        let e = Alignment::new(
            vec![straight(0.0, 100.0)],
            vec![flat(0.0, 100.0)],
            vec![level(0.0, 90.0)],
            s,
        )
        .unwrap_err();
        assert!(matches!(
            e,
            AlignmentError::Extent {
                layout: Layout::Cant,
                ..
            }
        ));
        let e = Alignment::new(
            vec![straight(0.0, 0.0)],
            vec![flat(0.0, 100.0)],
            vec![level(0.0, 90.0)],
            s,
        )
        .unwrap_err();
        assert!(matches!(e, AlignmentError::Length { .. }));
    }

    #[test]
    fn bank_formulas_and_their_rates() {
        let (e, b) = (0.1, 1.5);
        for f in [BankFormula::Asin, BankFormula::Atan] {
            let h = 1e-7;
            let fd = (f.bank_angle(e + h, b) - f.bank_angle(e - h, b)) / (2.0 * h);
            assert!((f.bank_angle_per_cant(e, b) - fd).abs() < 1e-8);
        }
    }
}
