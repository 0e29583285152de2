//! `trackprep smooth`: doucines as mathematics. Each chosen joint of a
//! segment table is replaced by a blend of a given length, a polynomial in
//! ξ ∈ [0, 1] over [a, b] (the blend split between the two neighbouring
//! elements), for the horizontal curvature and for the cant:
//!
//! - C_H: P(0) = C_H(a), P'(0) = (b − a)·C_H'(a), P(1) = C_H(b),
//!   P'(1) = (b − a)·C_H'(b) (and the second derivatives with order 2), and
//!   the heading kept: the turn over the blend, ∫ C_H cos θ ds (∫ C_H du with
//!   horizontal stationing), equals the original's. Degree 4 (order 1) or
//!   6 (order 2).
//! - e: the same end conditions, no integral (the cant has no integral to
//!   keep). Degree 3 or 5. Matching e and its derivatives matches φ_t and
//!   its derivatives as well, φ_t = asin(e/B) being smooth.
//!
//! What a blend cannot keep: the position. The heading after the blend is
//! the original's, but the track is displaced sideways by the blend (the
//! offset is reported per joint). And it leaves the vertical profile as it
//! is: where C_V ≠ 0 at a tangent, the Frenet bank angle still jumps.
//!
//! Neighbouring elements must be linear (the clothoid, a linear cant ramp,
//! tangents and curves: the first seed paper's segment tables), so that a
//! neighbour cut at the blend's end is the same law on a shorter element.
//!
//! [`plot`] draws a smoothing's before and after (`--plot`).

pub mod plot;

use crate::columns::Q;
use crate::error::{ArgumentError, Error, InputError};
use crate::geometry::polynomial::Polynomial;
use crate::geometry::shape::Shape;
use crate::geometry::{Segment, Track};
use crate::input::{Stationing, TableRow, TrackInput};
use crate::number::{format_f64, format_field};
use nalgebra::{DMatrix, DVector};

/// Which derivatives a blend matches at its ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Values and first derivatives.
    One,
    /// Values, first and second derivatives.
    Two,
}

/// What to smooth.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The blend length L [m], split evenly between the two neighbouring
    /// elements, each side at most half its neighbour.
    pub length: f64,
    /// The stations of the joints to smooth; `None` for every joint with a kink.
    pub joints: Option<Vec<f64>>,
    /// Which derivatives are matched.
    pub order: Order,
}

/// One smoothed joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    /// The joint's station [m].
    pub station: f64,
    /// The blend's ends [m].
    pub a: f64,
    /// The blend's end [m].
    pub b: f64,
    /// Whether C_H was blended (it kinks there).
    pub horizontal: Option<Polynomial>,
    /// Whether the cant was blended.
    pub cant: Option<Polynomial>,
}

/// The smoothed table and what each blend does.
#[derive(Debug, Clone)]
pub struct Smoothed {
    /// The smoothed rows.
    pub rows: Vec<TableRow>,
    /// The input, smoothed: the rows as a track input.
    pub input: TrackInput,
    /// One per smoothed joint, in order.
    pub blends: Vec<Blend>,
}

/// Relative size below which a derivative jump is no kink.
const KINK: f64 = 1e-12;

/// The slope of a linear law's element between breakpoint rows.
fn slope(a: f64, b: f64, sa: f64, sb: f64) -> f64 {
    (b - a) / (sb - sa)
}

/// The breakpoint rows of a quantity: (index, value).
fn breakpoints(rows: &[TableRow], value: fn(&TableRow) -> Option<f64>) -> Vec<(usize, f64)> {
    rows.iter()
        .enumerate()
        .filter_map(|(i, r)| value(r).map(|v| (i, v)))
        .collect()
}

/// The segment of `track` that holds `station` from the side of `ahead`, and the distance into it.
fn segment_at(track: &Track, station: f64, ahead: bool) -> (&Segment, f64) {
    let segments = track.segments();
    let k = if ahead {
        segments.partition_point(|s| s.station_end <= station)
    } else {
        segments.partition_point(|s| s.station_end < station)
    }
    .min(segments.len() - 1);
    let seg = &segments[k];
    (seg, (station - seg.station_start).clamp(0.0, seg.length()))
}

/// ψ(b) − ψ(a) of `track`, and the moments ∫ ξ^k w du over [a, b] that the
/// turn of a polynomial C_H = Σ c_k ξ^k is Σ c_k·(moment k) of (w = cos θ
/// for arc stationing, 1 for horizontal).
fn turn_and_moments(track: &Track, a: f64, b: f64, terms: usize) -> (f64, Vec<f64>) {
    let turn = track.state_at(b).psi - track.state_at(a).psi;
    let length = b - a;
    let horizontal = track.settings().stationing == Stationing::Horizontal;
    // Quadrature split where θ kinks (the segments' ends).
    let segments = track.segments();
    let first = segments.partition_point(|seg| seg.station_start <= a);
    let end = segments.partition_point(|seg| seg.station_start < b);
    let mut cuts: Vec<f64> = vec![a];
    cuts.extend(
        segments[first..end.max(first)]
            .iter()
            .map(|seg| seg.station_start),
    );
    cuts.push(b);
    let mut moments = vec![0.0; terms];
    for w in cuts.windows(2) {
        let (u0, u1) = (w[0], w[1]);
        let mid = 0.5 * (u0 + u1);
        let (seg, _) = segment_at(track, mid, true);
        let weight = |u: f64| {
            if horizontal {
                1.0
            } else {
                seg.theta_at((u - seg.station_start).clamp(0.0, seg.length()))
                    .cos()
            }
        };
        for (k, m) in moments.iter_mut().enumerate() {
            *m += crate::geometry::quadrature::gauss_legendre(u0, u1, 8, |u| {
                let x = (u - a) / length;
                [x.powi(k as i32) * weight(u), 0.0]
            })[0];
        }
    }
    (turn, moments)
}

/// The polynomial meeting `conditions` (each a vector of weights on the
/// coefficients and the value it must give), the first of which is P(0):
/// c_0 is set to that value exactly, so the blend starts where its
/// neighbour ends to the last bit.
fn solve(conditions: &[(Vec<f64>, f64)]) -> Option<Polynomial> {
    let n = conditions.len();
    let m = DMatrix::from_fn(n, n, |i, j| conditions[i].0[j]);
    let rhs = DVector::from_iterator(n, conditions.iter().map(|c| c.1));
    let mut x = m.lu().solve(&rhs)?;
    x[0] = conditions[0].1;
    Polynomial::new(x.as_slice())
}

/// Conditions on P and its derivatives at ξ = 0 and 1: (derivative order, ξ, value).
fn end_conditions(terms: usize, ends: &[(usize, f64, f64)]) -> Vec<(Vec<f64>, f64)> {
    ends.iter()
        .map(|&(d, x, v)| {
            let row = (0..terms)
                .map(|k| {
                    if k < d {
                        return 0.0;
                    }
                    // d/dξ^d of ξ^k = k!/(k−d)! ξ^(k−d).
                    let factor: f64 = (0..d).map(|i| (k - i) as f64).product();
                    factor * if k == d { 1.0 } else { x.powi((k - d) as i32) }
                })
                .collect();
            (row, v)
        })
        .collect()
}

/// Smooths `input` (a segment table) with `options`.
pub fn smooth(input: &TrackInput, options: &Options) -> Result<Smoothed, Error> {
    let path = &input.points_path;
    let rows = &input.rows;
    if rows.is_empty() {
        return Err(Error::Usage(format!(
            "smooth: {} is not a segment table: smooth reads CSV and TOML tables",
            input.path.display()
        )));
    }
    let track = input.track();
    let settings = &input.settings;
    let at = |row: &TableRow, m: String| -> Error {
        InputError::new(path, row.origin.line, 1, m).into()
    };
    let horizontal = breakpoints(rows, |r| r.curvature);
    let cant = breakpoints(rows, |r| r.superelevation);
    // The kinked joints of each layout: row index → (left element rows, right element rows).
    let kinks = |list: &[(usize, f64)]| -> Vec<(usize, (usize, usize))> {
        list.windows(3)
            .filter_map(|w| {
                let (l, j, r) = (w[0], w[1], w[2]);
                let left = slope(l.1, j.1, rows[l.0].s, rows[j.0].s);
                let right = slope(j.1, r.1, rows[j.0].s, rows[r.0].s);
                let scale = left.abs().max(right.abs());
                ((right - left).abs() > KINK * scale && scale > 0.0).then_some((j.0, (l.0, r.0)))
            })
            .collect()
    };
    let h_kinks = kinks(&horizontal);
    let c_kinks = kinks(&cant);
    let mut chosen: Vec<usize> = h_kinks
        .iter()
        .map(|k| k.0)
        .chain(c_kinks.iter().map(|k| k.0))
        .collect();
    chosen.sort_unstable();
    chosen.dedup();
    if let Some(stations) = &options.joints {
        let mut picked = Vec::new();
        for &s in stations {
            let tol = 1e-6 * (1.0 + s.abs());
            match chosen.iter().find(|&&i| (rows[i].s - s).abs() <= tol) {
                Some(&i) => picked.push(i),
                None => {
                    let listed: Vec<String> =
                        chosen.iter().map(|&i| format_f64(rows[i].s)).collect();
                    return Err(ArgumentError::value(
                        "joints",
                        format_f64(s),
                        format!(
                            "no joint with a kink there: expected one of {}",
                            if listed.is_empty() {
                                "none (this table has no kink)".into()
                            } else {
                                listed.join(", ")
                            }
                        ),
                    )
                    .into());
                }
            }
        }
        picked.sort_unstable();
        picked.dedup();
        chosen = picked;
    }
    let linear_h = |r: &TableRow| {
        r.c_h_poly.is_none()
            && matches!(
                r.transition,
                None | Some(crate::input::Transition::Shape(Shape::Linear))
            )
    };
    let linear_c = |r: &TableRow| {
        r.cant_poly.is_none() && matches!(r.cant_transition, None | Some(Shape::Linear))
    };
    let mut blends = Vec::new();
    for &j in &chosen {
        let row = &rows[j];
        // Both lists are in row order.
        let find = |kinks: &[(usize, (usize, usize))]| {
            kinks
                .binary_search_by_key(&j, |k| k.0)
                .ok()
                .map(|i| kinks[i].1)
        };
        let (h, c) = (find(&h_kinks), find(&c_kinks));
        // Half of each neighbour at most, so that blends never overlap.
        let mut left = options.length / 2.0;
        let mut right = options.length / 2.0;
        for (l, r) in h.iter().chain(c.iter()) {
            left = left.min((row.s - rows[*l].s) / 2.0);
            right = right.min((rows[*r].s - row.s) / 2.0);
        }
        if let Some((l, _)) = h {
            if !linear_h(&rows[l]) || !linear_h(row) {
                return Err(at(row, format!(
                    "smooth: the joint at {} m has a curvature element of another law than the clothoid beside it: a cut shaped law is another shape, so only linear neighbours are smoothed",
                    format_f64(row.s)
                )));
            }
        }
        if let Some((l, _)) = c {
            if !linear_c(&rows[l]) || !linear_c(row) {
                return Err(at(row, format!(
                    "smooth: the joint at {} m has a cant element of another law than the linear ramp beside it: only linear neighbours are smoothed",
                    format_f64(row.s)
                )));
            }
        }
        let (a, b) = (row.s - left, row.s + right);
        let length = b - a;
        let terms_h = match options.order {
            Order::One => 5,
            Order::Two => 7,
        };
        let horizontal = match h {
            None => None,
            Some(_) => {
                let (sl, tl) = segment_at(&track, a, true);
                let (sr, tr) = segment_at(&track, b, false);
                let mut ends = vec![
                    (0, 0.0, sl.c_h_at(tl)),
                    (1, 0.0, length * sl.c_h_rate_at(tl)),
                    (0, 1.0, sr.c_h_at(tr)),
                    (1, 1.0, length * sr.c_h_rate_at(tr)),
                ];
                if options.order == Order::Two {
                    // Linear neighbours: no second derivative.
                    ends.extend([(2, 0.0, 0.0), (2, 1.0, 0.0)]);
                }
                let mut conditions = end_conditions(terms_h, &ends);
                let (turn, moments) = turn_and_moments(&track, a, b, terms_h);
                conditions.push((moments, turn));
                Some(solve(&conditions).ok_or_else(|| {
                    at(
                        row,
                        format!(
                            "smooth: no blend of {} m solves the joint at {} m",
                            format_f64(length),
                            format_f64(row.s)
                        ),
                    )
                })?)
            }
        };
        let cant = match c {
            None => None,
            Some(_) => {
                let (sl, tl) = segment_at(&track, a, true);
                let (sr, tr) = segment_at(&track, b, false);
                let second = |seg: &Segment, t: f64| -> f64 {
                    // e = B sin φ_t with φ_t linear (angle interpolation): e'' = −B sin φ φ'²; a linear e has none.
                    match settings.bank_interpolation {
                        crate::input::BankInterpolation::Cant => 0.0,
                        crate::input::BankInterpolation::Angle
                        | crate::input::BankInterpolation::IfcOpenShell => {
                            let e = seg.cant_at(t);
                            let rate = seg.cant_rate_at(t);
                            let b2 = settings.cant_base * settings.cant_base;
                            // φ' = e'/(B cos φ): e'' = −e φ'² = −e e'²/(B² − e²) (asin); atan: e'' = 2 e e'²/(B² + e²).
                            match settings.bank_formula {
                                crate::input::BankFormula::Asin => -e * rate * rate / (b2 - e * e),
                                crate::input::BankFormula::Atan => {
                                    2.0 * e * rate * rate / (b2 + e * e)
                                }
                            }
                        }
                    }
                };
                let mut ends = vec![
                    (0, 0.0, sl.cant_at(tl)),
                    (1, 0.0, length * sl.cant_rate_at(tl)),
                    (0, 1.0, sr.cant_at(tr)),
                    (1, 1.0, length * sr.cant_rate_at(tr)),
                ];
                let terms = match options.order {
                    Order::One => 4,
                    Order::Two => {
                        ends.extend([
                            (2, 0.0, length * length * second(sl, tl)),
                            (2, 1.0, length * length * second(sr, tr)),
                        ]);
                        6
                    }
                };
                Some(solve(&end_conditions(terms, &ends)).ok_or_else(|| {
                    at(
                        row,
                        format!(
                            "smooth: no cant blend of {} m at {} m",
                            format_f64(length),
                            format_f64(row.s)
                        ),
                    )
                })?)
            }
        };
        blends.push(Blend {
            station: row.s,
            a,
            b,
            horizontal,
            cant,
        });
    }
    let smoothed = apply(rows, &blends);
    let input = TrackInput::from_rows(&input.name, &input.path, smoothed.clone(), *settings)?;
    Ok(Smoothed {
        rows: smoothed,
        input,
        blends,
    })
}

/// The rows with each blend in place: the joint row gives up the blended
/// quantities, and rows at a (starting the polynomial) and b (resuming the
/// neighbour's law) carry them.
fn apply(rows: &[TableRow], blends: &[Blend]) -> Vec<TableRow> {
    let mut out: Vec<TableRow> = Vec::with_capacity(rows.len() + 2 * blends.len());
    // Blends are in station order, as the rows are.
    let mut next = blends.iter().peekable();
    for row in rows {
        while next.next_if(|b| b.station < row.s).is_some() {}
        let Some(blend) = next.next_if(|b| b.station == row.s) else {
            out.push(*row);
            continue;
        };
        let plain = TableRow {
            origin: row.origin,
            ..TableRow::default()
        };
        let mut a = TableRow {
            s: blend.a,
            ..plain
        };
        let mut b = TableRow {
            s: blend.b,
            ..plain
        };
        let mut middle = *row;
        if let Some(p) = blend.horizontal {
            a.curvature = Some(p.value(0.0));
            a.c_h_poly = Some(p);
            b.curvature = Some(p.value(1.0));
            b.transition = row.transition;
            middle.curvature = None;
            middle.transition = None;
            middle.c_h_poly = None;
        }
        if let Some(p) = blend.cant {
            a.superelevation = Some(p.value(0.0));
            a.cant_poly = Some(p);
            b.superelevation = Some(p.value(1.0));
            b.cant_transition = row.cant_transition;
            middle.superelevation = None;
            middle.cant_transition = None;
            middle.cant_poly = None;
        }
        // A speed given at the joint holds from the blend's start.
        a.speed = row.speed;
        middle.speed = None;
        push(&mut out, a);
        // The row keeps what was not blended (θ, a speed …), if anything.
        if middle.curvature.is_some() || middle.superelevation.is_some() || middle.theta.is_some() {
            push(&mut out, middle);
        }
        push(&mut out, b);
    }
    out
}

/// Appends `row`, or merges it into the last row where two blends meet at
/// one station (the end of one is the start of the next): the values there
/// agree, and the laws are those of the element that starts there.
fn push(out: &mut Vec<TableRow>, row: TableRow) {
    match out.last_mut() {
        Some(last) if last.s == row.s => {
            let merged = TableRow {
                curvature: row.curvature.or(last.curvature),
                superelevation: row.superelevation.or(last.superelevation),
                theta: row.theta.or(last.theta),
                transition: if row.curvature.is_some() {
                    row.transition
                } else {
                    last.transition
                },
                c_h_poly: if row.curvature.is_some() {
                    row.c_h_poly
                } else {
                    last.c_h_poly
                },
                cant_transition: if row.superelevation.is_some() {
                    row.cant_transition
                } else {
                    last.cant_transition
                },
                cant_poly: if row.superelevation.is_some() {
                    row.cant_poly
                } else {
                    last.cant_poly
                },
                speed: row.speed.or(last.speed),
                ..*last
            };
            *last = merged;
        }
        _ => out.push(row),
    }
}

/// The smoothed table as a TOML track file (SI units, the input's settings).
pub fn toml_text(smoothed: &Smoothed, source: &str, options: &Options) -> String {
    let s = &smoothed.input.settings;
    let mut t = String::new();
    t.push_str(&format!(
        "# {source} smoothed by trackprep smooth: blends of {} m, order {} (docs/smooth.md).\n",
        format_f64(options.length),
        match options.order {
            Order::One => 1,
            Order::Two => 2,
        }
    ));
    t.push_str(&format!(
        "description = \"{} smoothed\"\n\n[settings]\n",
        source.replace('"', "'")
    ));
    t.push_str(&format!("spacing = {}\n", format_field(s.spacing)));
    t.push_str(&format!("cant_base = {}\n", format_field(s.cant_base)));
    t.push_str(&format!("gravity = {}\n", format_field(s.gravity)));
    t.push_str(&format!(
        "origin = [{}, {}, {}]\n",
        format_field(s.origin[0]),
        format_field(s.origin[1]),
        format_field(s.origin[2])
    ));
    t.push_str(&format!("heading = {}\n", format_field(s.heading)));
    t.push_str(&format!("bank_formula = \"{}\"\n", s.bank_formula.name()));
    t.push_str(&format!(
        "bank_interpolation = \"{}\"\n",
        s.bank_interpolation.name()
    ));
    t.push_str(&format!("stationing = \"{}\"\n", s.stationing.name()));
    let list = |p: &Polynomial| -> String {
        let items: Vec<String> = p.coefficients().iter().map(|c| format_field(*c)).collect();
        format!("[{}]", items.join(", "))
    };
    for r in &smoothed.rows {
        t.push_str(&format!("\n[[points]]\ns = {}\n", format_field(r.s)));
        let mut field = |name: &str, value: String| t.push_str(&format!("{name} = {value}\n"));
        if let Some(v) = r.curvature {
            field("curvature", format_field(v));
        }
        if let Some(v) = r.superelevation {
            field("superelevation", format_field(v));
        }
        if let Some(v) = r.theta {
            field("theta", format_field(v));
        }
        if let Some(v) = r.transition {
            field("transition", format!("\"{}\"", v.name()));
        }
        if let Some(v) = r.cant_transition {
            field("cant_transition", format!("\"{}\"", v.name()));
        }
        if let Some(v) = r.h {
            field("h", format_field(v));
        }
        if let Some(v) = r.vertical {
            field("vertical", format!("\"{}\"", v.name()));
        }
        if let Some(v) = r.c_v {
            field("c_v", format_field(v));
        }
        if let Some(v) = r.speed {
            field("speed", format_field(v * 3.6));
        }
        if let Some(p) = &r.c_h_poly {
            field("c_h_coefficients", list(p));
        }
        if let Some(p) = &r.cant_poly {
            field("cant_coefficients", list(p));
        }
    }
    t
}

/// What one blend changes, measured on the two built tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct BlendReport {
    /// The blend.
    pub blend: Blend,
    /// Per quantity ([`Q::index`]): |jump| at the joint before, and
    /// the largest |jump| at any joint in [a, b] after (`None` where undefined).
    pub jumps: Vec<(Option<f64>, Option<f64>)>,
    /// The sideways shift of the track the blend introduces [m]: the
    /// change of the displacement from a to b, perpendicular to the heading at b.
    pub offset: f64,
    /// The whole shift, plan and height [m].
    pub shift: f64,
    /// Largest |dC_H/ds| inside the blend and beside it [1/m²].
    pub c_h_rate: (f64, f64),
    /// Largest |dφ_t/ds| inside the blend and beside it [rad/m].
    pub phi_rate: (f64, f64),
}

/// The largest of two optional magnitudes.
fn larger(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

/// Measures each blend of `smoothed` against the original track of `input`.
pub fn report(input: &TrackInput, smoothed: &Smoothed) -> Vec<BlendReport> {
    let before = input.track();
    let after = smoothed.input.track();
    smoothed
        .blends
        .iter()
        .map(|blend| measure(&before, &after, blend))
        .collect()
}

/// What `blend` (in the track `after`) changes against the track `before`;
/// only the joints and stations near the blend are evaluated.
fn measure(before: &Track, after: &Track, blend: &Blend) -> BlendReport {
    let tol = 1e-9 * (1.0 + blend.station.abs());
    let old = crate::report::joints_between(before, blend.station - tol, blend.station + tol)
        .next()
        .map(|j| j.row());
    let inside: Vec<crate::report::JointRow> =
        crate::report::joints_between(after, blend.a - tol, blend.b + tol)
            .map(|j| j.row())
            .collect();
    let jumps = Q::ALL
        .into_iter()
        .map(|q| {
            let was = old.and_then(|j| j.jump(q)).map(f64::abs);
            let now = inside
                .iter()
                .map(|j| j.jump(q).map(f64::abs))
                .fold(None, larger);
            (was, now)
        })
        .collect();
    let shift = |t: &Track, u: f64| t.position_at(u);
    let d = (shift(after, blend.b) - shift(before, blend.b))
        - (shift(after, blend.a) - shift(before, blend.a));
    let psi = before.state_at(blend.b).psi;
    let offset = -psi.sin() * d.x + psi.cos() * d.y;
    let rates = |t: &Track, u: f64| {
        let s = t.state_at(u);
        (s.c_h_rate.abs(), s.phi_linear_rate.abs())
    };
    let mut inside_rates = (0.0f64, 0.0f64);
    for k in 0..=200 {
        let u = blend.a + (blend.b - blend.a) * k as f64 / 200.0;
        let (c, p) = rates(after, u);
        inside_rates = (inside_rates.0.max(c), inside_rates.1.max(p));
    }
    let (ca, pa) = rates(before, blend.a);
    let (cb, pb) = rates(before, blend.b);
    BlendReport {
        blend: blend.clone(),
        jumps,
        offset,
        shift: d.norm(),
        c_h_rate: (inside_rates.0, ca.max(cb)),
        phi_rate: (inside_rates.1, pa.max(pb)),
    }
}

/// The report as CSV: one row per blend, before and after of every joint quantity.
pub fn report_csv(reports: &[BlendReport]) -> String {
    let mut t = String::from("station,a,b,length,offset,shift,c_h_rate_blend,c_h_rate_beside,phi_linear_rate_blend,phi_linear_rate_beside");
    for q in Q::ALL {
        t.push_str(&format!(",{0}_jump_before,{0}_jump_after", q.name()));
    }
    t.push('\n');
    let num = |x: Option<f64>| x.map(format_field).unwrap_or_default();
    for r in reports {
        let b = &r.blend;
        t.push_str(
            &[
                format_field(b.station),
                format_field(b.a),
                format_field(b.b),
                format_field(b.b - b.a),
                format_field(r.offset),
                format_field(r.shift),
                format_field(r.c_h_rate.0),
                format_field(r.c_h_rate.1),
                format_field(r.phi_rate.0),
                format_field(r.phi_rate.1),
            ]
            .join(","),
        );
        for (was, now) in &r.jumps {
            t.push_str(&format!(",{},{}", num(*was), num(*now)));
        }
        t.push('\n');
    }
    t
}

/// The report for the terminal: the joint quantities a blend is for, before
/// and after, the offsets, and a warning where a blend's rate exceeds the
/// rate beside it.
pub fn report_text(reports: &[BlendReport]) -> (String, Vec<String>) {
    use crate::number::{aligned_columns, four_digits, signed_four_digits};
    let shown = [
        Q::CH,
        Q::CHRate,
        Q::PhiLinear,
        Q::PhiLinearRate,
        Q::PhiFrenet,
    ];
    let mut header: [String; 8] = Default::default();
    header[0] = "joint [m]".into();
    header[1] = "blend [m]".into();
    for (k, q) in shown.iter().enumerate() {
        header[2 + k] = format!("Δ{} before → after", q.name());
    }
    header[7] = "offset [m]".into();
    let mut rows = vec![header];
    let mut warnings = Vec::new();
    for r in reports {
        let b = &r.blend;
        let mut row: [String; 8] = Default::default();
        row[0] = format_f64(b.station);
        row[1] = format!(
            "{} … {}",
            format_f64((b.a * 1e6).round() / 1e6),
            format_f64((b.b * 1e6).round() / 1e6)
        );
        for (k, q) in shown.iter().enumerate() {
            let (was, now) = r.jumps[q.index()];
            row[2 + k] = format!("{} → {}", four_digits(was), four_digits(now));
        }
        row[7] = signed_four_digits(Some(r.offset));
        rows.push(row);
        for (what, (inside, beside)) in [("dC_H/ds", r.c_h_rate), ("dφ_t/ds", r.phi_rate)] {
            if worse_rate(inside, beside) {
                warnings.push(format!(
                    "the blend at {} m reaches {what} = {} ({:.2}× the {} beside it)",
                    format_f64(b.station),
                    four_digits(Some(inside)),
                    inside / beside,
                    four_digits(Some(beside))
                ));
            }
        }
    }
    let mut text = aligned_columns(&rows);
    let largest = reports.iter().map(|r| r.offset.abs()).fold(0.0, f64::max);
    text.push_str(&format!(
        "{} smoothed; largest offset {} m\n",
        crate::report::counted(reports.len(), "joint", "joints"),
        four_digits(Some(largest))
    ));
    (text, warnings)
}

/// Whether a blend's largest rate exceeds the rate beside it.
fn worse_rate(inside: f64, beside: f64) -> bool {
    beside > 0.0 && inside > beside * (1.0 + 1e-9)
}

impl BlendReport {
    /// Whether the blend's largest dC_H/ds or dφ_t/ds exceeds the rate beside it.
    pub fn rates_worse(&self) -> bool {
        worse_rate(self.c_h_rate.0, self.c_h_rate.1) || worse_rate(self.phi_rate.0, self.phi_rate.1)
    }
}

/// Of the blend lengths 0.25 … 4 times `options.length` (those the
/// neighbours allow), the one closest to it whose blend at `station` rates
/// no worse than its neighbours, if any; `track` is the track of `input`.
///
/// Each trial smooths only the rows around the joint (a blend reaches no
/// further than half of each neighbouring element), so the cost of a trial
/// does not grow with the length of the track.
pub fn length_without_worse_rate(
    input: &TrackInput,
    track: &Track,
    station: f64,
    options: &Options,
) -> Option<f64> {
    let local = around(input, track, station)?;
    let mut best: Option<f64> = None;
    for factor in [0.25, 0.5, 0.75, 1.25, 1.5, 2.0, 3.0, 4.0] {
        let trial = Options {
            length: options.length * factor,
            joints: Some(vec![station]),
            order: options.order,
        };
        let Ok(smoothed) = smooth(&local, &trial) else {
            continue;
        };
        let r = &report(&local, &smoothed)[0];
        let used = r.blend.b - r.blend.a;
        if !r.rates_worse() {
            let better =
                best.is_none_or(|b| (used - options.length).abs() < (b - options.length).abs());
            if better {
                best = Some(used);
            }
        }
    }
    best
}

/// The rows of `input` from the breakpoint before the joint at `station` to
/// the one after it, of both the curvature and the cant, as a table of its
/// own: the first and last rows are given the track's values where they
/// have none, and the elements that hold the joint keep their laws exactly.
fn around(input: &TrackInput, track: &Track, station: f64) -> Option<TrackInput> {
    let rows = &input.rows;
    let tol = 1e-6 * (1.0 + station.abs());
    let j = rows.partition_point(|r| r.s < station - tol);
    if j >= rows.len() || (rows[j].s - station).abs() > tol {
        return None;
    }
    let before = |given: fn(&TableRow) -> bool| rows[..j].iter().rposition(given).unwrap_or(0);
    let after = |given: fn(&TableRow) -> bool| {
        rows[j + 1..]
            .iter()
            .position(given)
            .map_or(rows.len() - 1, |k| j + 1 + k)
    };
    let from = before(|r| r.curvature.is_some()).min(before(|r| r.superelevation.is_some()));
    let to = after(|r| r.curvature.is_some()).max(after(|r| r.superelevation.is_some()));
    let has_theta = rows.iter().any(|r| r.theta.is_some());
    let complete = |row: &TableRow, ahead: bool| {
        let (seg, t) = segment_at(track, row.s, ahead);
        TableRow {
            curvature: row.curvature.or(Some(seg.c_h_at(t))),
            superelevation: row.superelevation.or(Some(seg.cant_at(t))),
            theta: row.theta.or(has_theta.then(|| seg.theta_at(t))),
            ..*row
        }
    };
    let mut local: Vec<TableRow> = rows[from..=to].to_vec();
    local[0] = complete(&rows[from], true);
    let last = local.len() - 1;
    local[last] = complete(&rows[to], false);
    TrackInput::from_rows(&input.name, &input.path, local, input.settings).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search on the rows around a joint finds what the same search on
    /// the whole table finds: a curve whose cant ramps start and end apart
    /// from its clothoids, with grade breaks between them.
    #[test]
    fn the_local_search_finds_the_whole_table_result() {
        let text = "s,curvature,superelevation,theta\n\
            0,0,0,0\n50,0,,\n80,,0,0.002\n120,0.004,,\n150,,0.12,\n\
            200,0.004,,-0.001\n230,,0.12,\n260,0,0,\n300,,,0\n330,0.001,0.02,\n400,0.001,0.02,0\n";
        let input = crate::input::read_table_text(
            std::path::Path::new("t.csv"),
            "t",
            text,
            &Default::default(),
        )
        .unwrap();
        let track = input.track();
        let options = Options {
            length: 12.0,
            joints: None,
            order: Order::One,
        };
        let mut searched = 0;
        for order in [Order::One, Order::Two] {
            let options = Options {
                order,
                ..options.clone()
            };
            let smoothed = smooth(&input, &options).unwrap();
            for blend in &smoothed.blends {
                let whole = {
                    let mut best: Option<f64> = None;
                    for factor in [0.25, 0.5, 0.75, 1.25, 1.5, 2.0, 3.0, 4.0] {
                        let trial = Options {
                            length: options.length * factor,
                            joints: Some(vec![blend.station]),
                            order,
                        };
                        let Ok(s) = smooth(&input, &trial) else {
                            continue;
                        };
                        let r = &report(&input, &s)[0];
                        let used = r.blend.b - r.blend.a;
                        if !r.rates_worse()
                            && best.is_none_or(|b| {
                                (used - options.length).abs() < (b - options.length).abs()
                            })
                        {
                            best = Some(used);
                        }
                    }
                    best
                };
                let local = length_without_worse_rate(&input, &track, blend.station, &options);
                assert_eq!(local, whole, "joint at {} m", blend.station);
                searched += usize::from(whole.is_some());
            }
        }
        assert!(searched > 0, "no joint had a blend to find");
    }
}
