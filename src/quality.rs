//! Track geometry quality in EN 13848 terms (SPEC section 8): standard
//! deviations of each rail's level and alignment in the wavelength bands
//! D1–D3 per section, twist over a base, and each rail's versines.
//!
//! **Filtering.** Each channel is band-passed over the whole series at
//! once, zero-phase: the series is mirrored at its end (so the periodic
//! extension an FFT assumes has no jump), transformed, multiplied by a
//! real response H(λ) and transformed back. H is 1 inside the band, 0
//! outside it, with edges that rise as a half sine in ln λ over ±5 % of
//! the edge wavelength ([`EDGE`]); adjacent bands add up to one (D1 + D2 +
//! D3 of a level is the series band-passed to 3–150 m). The standard
//! deviation of a section is then that of the filtered samples in it, about
//! their mean. A measured series longer than a block is filtered block by
//! block with margins ([`stream`]).
//!
//! **Twist** at station s over a base l: (c(s) − c(s − l))/l, with c the
//! total cross level: the design's B·sin φ_t (= e where φ_t = asin(e/B))
//! plus the irregularity's.
//!
//! **Versines**: at station s, a rail's chord of straight (plan) length C
//! has its ends on the rail at stations s ∓ a (a found so that the plan
//! distance between them is C); the versine is the plan offset of the
//! chord's middle from the rail at s, + toward the left (so a left-hand
//! curve of rail radius ρ gives ρ − √(ρ² − (C/2)²) > 0).

pub mod stream;

use crate::columns::irregularities::{Irr, WaveBand, VERSINE_CHORDS};
use crate::geometry::{Limit, Track};
use crate::irregularities::Series;
use crate::rails::{Canting, Rail};
use nalgebra::Vector3;
use rayon::prelude::*;
use rustfft::num_complex::Complex;

/// The half-width of a band edge, as a ratio of wavelengths: the response
/// rises from 0 at λ_e/EDGE to 1 at λ_e·EDGE.
pub const EDGE: f64 = 1.05;

/// What `quality` computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Section length [m] (200 by default).
    pub section: f64,
    /// Twist base l [m] (3 by default).
    pub twist_base: f64,
    /// Without a series: the spacing [m] of the stations twist and versines are given at (the track's node spacing).
    pub spacing: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            section: 200.0,
            twist_base: 3.0,
            spacing: 1.0,
        }
    }
}

/// The response of the band λ ∈ (lo, hi] at wavelength `lambda` [m].
pub fn response(lambda: f64, lo: f64, hi: f64) -> f64 {
    step(lambda, lo) - step(lambda, hi)
}

/// 0 below λ_e/EDGE, 1 above λ_e·EDGE, a half sine in ln λ between.
fn step(lambda: f64, edge: f64) -> f64 {
    let x = (lambda / edge).ln() / EDGE.ln();
    if x <= -1.0 {
        0.0
    } else if x >= 1.0 {
        1.0
    } else {
        0.5 * (1.0 + (std::f64::consts::FRAC_PI_2 * x).sin())
    }
}

/// `y` (samples `h` apart) band-passed to each of `bands` (λ_lo, λ_hi] [m], zero-phase.
///
/// The line through the end samples is taken off first and the rest
/// extended oddly about each end (period 2(n − 1)): the extension is
/// continuous with its slope, so the ends leak into the bands as a jump of
/// curvature only, not as a jump (a plain periodic FFT) or a kink (an even
/// mirror).
pub fn band_pass(y: &[f64], h: f64, bands: &[(f64, f64)]) -> Vec<Vec<f64>> {
    let n = y.len();
    if n < 3 {
        return bands.iter().map(|_| vec![0.0; n]).collect();
    }
    let m = 2 * (n - 1);
    let (y0, y1) = (y[0], y[n - 1]);
    let ramp = |i: usize| y0 + (y1 - y0) * i as f64 / (n - 1) as f64;
    let d: Vec<f64> = (0..n).map(|i| y[i] - ramp(i)).collect();
    let mut planner = rustfft::FftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(m);
    let inverse = planner.plan_fft_inverse(m);
    let mut spectrum: Vec<Complex<f64>> = d
        .iter()
        .copied()
        .chain(d[1..n - 1].iter().rev().map(|v| -v))
        .map(|v| Complex::new(v, 0.0))
        .collect();
    forward.process(&mut spectrum);
    bands
        .iter()
        .map(|&(lo, hi)| {
            let mut work: Vec<Complex<f64>> = spectrum
                .iter()
                .enumerate()
                .map(|(j, &z)| {
                    let k = j.min(m - j);
                    if k == 0 {
                        return Complex::new(0.0, 0.0);
                    }
                    let lambda = m as f64 * h / k as f64;
                    z * response(lambda, lo, hi)
                })
                .collect();
            inverse.process(&mut work);
            work[..n].iter().map(|z| z.re / m as f64).collect()
        })
        .collect()
}

/// The total cross level [m] at `station`: the design's B·sin φ_t plus the series'.
pub fn cross_level(track: &Track, series: Option<&Series>, station: f64) -> f64 {
    let design = track.settings().cant_base * track.state_at(station).phi_linear.sin();
    design + series.map_or(0.0, |s| s.at(Irr::CrossLevel, station))
}

/// The twist [m/m] at `station` over `base`: `None` where s − l lies before the track.
pub fn twist(track: &Track, series: Option<&Series>, station: f64, base: f64) -> Option<f64> {
    let (start, _) = track.stations();
    let back = station - base;
    (back >= start - 1e-9).then(|| {
        (cross_level(track, series, station) - cross_level(track, series, back.max(start))) / base
    })
}

/// One row of `<stem>.quality.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct QualityRow {
    /// Section start [m].
    pub start: f64,
    /// Section end [m].
    pub end: f64,
    /// Samples of the series in the section.
    pub samples: usize,
    /// Standard deviation [m] per rail channel (vl, vr, ll, lr) and band (D1–D3); `None` without a series.
    pub sd: [[Option<f64>; 3]; 4],
    /// Largest |twist| [m/m] and its station.
    pub twist_max: Option<(f64, f64)>,
    /// Smallest and largest gauge deviation [m].
    pub gauge: Option<(f64, f64)>,
}

/// The stations twist and versines are given at: the series' samples on
/// the track, or without a series the mesh's nodes at the track's spacing.
pub fn stations(track: &Track, series: Option<&Series>, spacing: f64) -> Vec<f64> {
    let (start, end) = track.stations();
    match series {
        Some(s) => s
            .station
            .iter()
            .copied()
            .filter(|&x| x >= start - 1e-9 && x <= end + 1e-9)
            .collect(),
        None => crate::mesh::Mesh::new(track, spacing)
            .iter()
            .map(|n| n.state.station)
            .collect(),
    }
}

/// The quality of `track` with irregularities `series`, section by section.
///
/// A series whose samples are not equally spaced (a recording car's
/// dropouts, a file of rounded distances) is first resampled at equal
/// intervals (its mean spacing), as the band-pass needs.
pub fn quality(track: &Track, series: Option<&Series>, options: &Options) -> Vec<QualityRow> {
    let resampled = series.filter(|s| !s.is_uniform()).map(Series::resampled);
    let series = resampled.as_ref().or(series);
    let (start, end) = track.stations();
    // Band-passed rail channels: [channel][band][sample].
    let filtered: Option<Vec<Vec<Vec<f64>>>> = series.map(|s| {
        let h = s.spacing();
        Irr::RAILS
            .par_iter()
            .map(|&ch| {
                let bands: Vec<(f64, f64)> = WaveBand::ALL
                    .iter()
                    .map(|b| b.wavelengths(ch.is_vertical()))
                    .collect();
                band_pass(s.channel(ch), h, &bands)
            })
            .collect()
    });
    let grid = stations(track, series, options.spacing);
    let twists: Vec<Option<f64>> = grid
        .par_iter()
        .map(|&x| twist(track, series, x, options.twist_base))
        .collect();
    let sections = (((end - start) / options.section) * (1.0 - 1e-12))
        .ceil()
        .max(1.0) as usize;
    (0..sections)
        .map(|k| {
            let a = start + k as f64 * options.section;
            let b = if k + 1 == sections {
                end
            } else {
                a + options.section
            };
            let inside = |x: f64| x >= a && (x < b || (k + 1 == sections && x <= b + 1e-9));
            let mut row = QualityRow {
                start: a,
                end: b,
                samples: 0,
                sd: [[None; 3]; 4],
                twist_max: None,
                gauge: None,
            };
            for (x, t) in grid.iter().zip(&twists) {
                if let (true, Some(t)) = (inside(*x), t) {
                    if row.twist_max.is_none_or(|(m, _)| t.abs() > m) {
                        row.twist_max = Some((t.abs(), *x));
                    }
                }
            }
            if let (Some(s), Some(f)) = (series, &filtered) {
                let lo = s.station.partition_point(|&x| x < a);
                let hi = s.station.partition_point(|&x| inside(x) || x < a);
                row.samples = hi - lo;
                if hi > lo {
                    for (c, per_band) in f.iter().enumerate() {
                        for (bnd, y) in per_band.iter().enumerate() {
                            row.sd[c][bnd] = Some(sd(&y[lo..hi]));
                        }
                    }
                    let g = &s.channel(Irr::Gauge)[lo..hi];
                    row.gauge = Some((
                        g.iter().copied().fold(f64::INFINITY, f64::min),
                        g.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    ));
                }
            }
            row
        })
        .collect()
}

/// The standard deviation about the mean (1/n).
pub fn sd(y: &[f64]) -> f64 {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    (y.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// A rail's position [m] at `station`, with the irregularity of `series` added (lateral along n_t, vertical along b_t).
pub fn rail_position(
    track: &Track,
    canting: &Canting,
    series: Option<&Series>,
    station: f64,
    rail: Rail,
) -> Vector3<f64> {
    let seg = track.segment_at(station);
    let t = (station - seg.station_start).clamp(0.0, seg.length());
    let side = if t >= seg.length() {
        Limit::Left
    } else {
        Limit::Right
    };
    let r = seg.position_at(t);
    let frame = seg.frame_jet(t, seg.psi_at(t));
    let p = canting.rail(r, &frame, side, rail, station).position;
    let Some(s) = series else { return p };
    let n = Vector3::from(frame.lateral().map(|j| j.v));
    let tan = Vector3::from(frame.tangent().map(|j| j.v));
    let b = tan.cross(&n);
    let (lat, vert) = match rail {
        Rail::Left => (Irr::LateralLeft, Irr::VerticalLeft),
        Rail::Right => (Irr::LateralRight, Irr::VerticalRight),
    };
    p + n * s.at(lat, station) + b * s.at(vert, station)
}

/// The versine [m] of `rail` at `station` on a chord of plan length
/// `chord`, or `None` where the chord's ends leave the track. `guess` is a
/// half-length a to start from (the last station's, or `chord`/2); it is
/// left at the one found.
#[allow(clippy::too_many_arguments)]
pub fn versine(
    track: &Track,
    canting: &Canting,
    series: Option<&Series>,
    station: f64,
    chord: f64,
    rail: Rail,
    middle: [f64; 2],
    guess: &mut f64,
) -> Option<f64> {
    let (start, end) = track.stations();
    let plan = |u: f64| {
        let p = rail_position(track, canting, series, u, rail);
        [p.x, p.y]
    };
    // The chord's ends at half-length a, and how far their distance is from the chord.
    let ends = |a: f64| {
        let (p, q) = (plan(station - a), plan(station + a));
        let miss = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt() - chord;
        (p, q, miss)
    };
    // Secant iterations on a; the distance grows as about 2a. A miss of
    // 1e-10·C moves the versine by about C/R times that: nothing.
    let tol = 1e-10 * chord;
    let mut a0 = *guess;
    let (mut p, mut q, mut f0) = ends(a0);
    let mut a1 = a0 - f0 / 2.0;
    for _ in 0..40 {
        if f0.abs() <= tol {
            break;
        }
        let (p1, q1, f1) = ends(a1);
        (p, q) = (p1, q1);
        if f1.abs() <= tol || f1 == f0 {
            a0 = a1;
            break;
        }
        let a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
        (a0, f0, a1) = (a1, f1, a2);
    }
    *guess = a0;
    if station - a0 < start - 1e-9 || station + a0 > end + 1e-9 {
        return None;
    }
    let d = [q[0] - p[0], q[1] - p[1]];
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let left = [-d[1] / len, d[0] / len];
    let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
    Some((mid[0] - middle[0]) * left[0] + (mid[1] - middle[1]) * left[1])
}

/// One row of `<stem>.versines.csv`: the station and left_10, right_10, left_20, right_20.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VersineRow {
    /// Station [m].
    pub station: f64,
    /// Per chord of [`VERSINE_CHORDS`], left then right [m].
    pub values: [Option<f64>; 4],
}

/// The versines at every station of [`stations`], in parallel runs of
/// stations, each station's chords starting from the last one's.
pub fn versines(track: &Track, series: Option<&Series>, spacing: f64) -> Vec<VersineRow> {
    versines_at(track, series, &stations(track, series, spacing))
}

/// The versines at `grid`'s stations (as [`versines`]).
pub fn versines_at(track: &Track, series: Option<&Series>, grid: &[f64]) -> Vec<VersineRow> {
    let canting = Canting::of(track);
    grid.par_chunks(2048)
        .flat_map_iter(|chunk| {
            let mut guesses = [0, 1, 2, 3].map(|i| VERSINE_CHORDS[i / 2] / 2.0);
            let canting = &canting;
            chunk.iter().map(move |&x| {
                let mut values = [None; 4];
                for (j, rail) in Rail::BOTH.iter().enumerate() {
                    let m = rail_position(track, canting, series, x, *rail);
                    for (i, chord) in VERSINE_CHORDS.iter().enumerate() {
                        let k = 2 * i + j;
                        values[k] = versine(
                            track,
                            canting,
                            series,
                            x,
                            *chord,
                            *rail,
                            [m.x, m.y],
                            &mut guesses[k],
                        );
                    }
                }
                VersineRow { station: x, values }
            })
        })
        .collect()
}

/// Writes `<stem>.quality.csv`.
pub fn write_quality(rows: &[QualityRow], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    use crate::columns::irregularities::{quality_columns, QualityColumn};
    use crate::number::push_f64;
    let cols = quality_columns();
    let header: Vec<String> = cols.iter().map(|c| c.info().name).collect();
    let mut out = header.join(",").into_bytes();
    out.push(b'\n');
    let opt = |out: &mut Vec<u8>, v: Option<f64>| {
        if let Some(v) = v {
            push_f64(out, v);
        }
    };
    for r in rows {
        for (i, c) in cols.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            match *c {
                QualityColumn::Start => push_f64(&mut out, r.start),
                QualityColumn::End => push_f64(&mut out, r.end),
                QualityColumn::Samples => out.extend_from_slice(r.samples.to_string().as_bytes()),
                QualityColumn::Sd(ch, band) => opt(&mut out, r.sd[ch as usize][band as usize]),
                QualityColumn::TwistMax => opt(&mut out, r.twist_max.map(|t| t.0)),
                QualityColumn::TwistStation => opt(&mut out, r.twist_max.map(|t| t.1)),
                QualityColumn::GaugeMin => opt(&mut out, r.gauge.map(|g| g.0)),
                QualityColumn::GaugeMax => opt(&mut out, r.gauge.map(|g| g.1)),
            }
        }
        out.push(b'\n');
    }
    w.write_all(&out)
}

/// Writes `<stem>.versines.csv`.
pub fn write_versines(rows: &[VersineRow], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    write_versines_header(w)?;
    write_versine_rows(rows, w)
}

/// Writes the header line of `<stem>.versines.csv`.
pub fn write_versines_header(w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mut out = crate::columns::irregularities::versine_header().into_bytes();
    out.push(b'\n');
    w.write_all(&out)
}

/// Writes rows of `<stem>.versines.csv` (after its header).
pub fn write_versine_rows(rows: &[VersineRow], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    use crate::number::push_f64;
    let mut out = Vec::with_capacity(1 << 20);
    for r in rows {
        push_f64(&mut out, r.station);
        for v in r.values {
            out.push(b',');
            if let Some(v) = v {
                push_f64(&mut out, v);
            }
        }
        out.push(b'\n');
        if out.len() > 1 << 20 {
            w.write_all(&out)?;
            out.clear();
        }
    }
    w.write_all(&out)
}

/// The figure of `quality --plot`: per section, each rail's standard
/// deviation in D1 (top) and the largest twist (bottom), as steps over the sections.
pub mod plot {
    use super::QualityRow;
    use crate::plot::font::FAMILY;
    use crate::plot::render::{render_drawing, Drawing};
    use crate::plot::theme::Theme;
    use crate::plot::ImageFormat;
    use plotters::prelude::*;

    /// Renders the figure of `rows` as `format`, `size` pixels.
    pub fn render(
        rows: &[QualityRow],
        name: &str,
        theme: Theme,
        size: (u32, u32),
        format: ImageFormat,
    ) -> Result<Vec<u8>, String> {
        render_drawing(&Figure { rows, name, theme }, format, size)
    }

    /// A curve of a panel: its colour index, its points and its name.
    type Curve<'a> = (usize, &'a Vec<(f64, f64)>, String);

    struct Figure<'a> {
        rows: &'a [QualityRow],
        name: &'a str,
        theme: Theme,
    }

    /// The steps of `value` over the sections, in mm (or mm/m): one run per stretch where it is defined.
    fn steps(rows: &[QualityRow], value: impl Fn(&QualityRow) -> Option<f64>) -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| value(r).map(|v| [(r.start, v * 1e3), (r.end, v * 1e3)]))
            .flatten()
            .collect()
    }

    impl Drawing for Figure<'_> {
        fn draw<DB: DrawingBackend>(
            &self,
            root: &DrawingArea<DB, plotters::coord::Shift>,
            scale: f64,
        ) -> Result<(), String> {
            let px = |v: f64| (v * scale).round() as u32;
            let colors = self.theme.colors();
            let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
            root.fill(&colors.background).map_err(err)?;
            let root = root.margin(px(8.0), 0, 0, 0);
            let root = root
                .titled(
                    &format!("{}: quality per section", self.name),
                    (FAMILY, px(18.0)).into_font().color(&colors.foreground),
                )
                .map_err(err)?;
            let style = (FAMILY, px(13.0)).into_font().color(&colors.foreground);
            let (x0, x1) = (
                self.rows.first().map_or(0.0, |r| r.start),
                self.rows.last().map_or(1.0, |r| r.end),
            );
            let areas = root.split_evenly((2, 1));
            let names = [
                "vertical_left",
                "vertical_right",
                "lateral_left",
                "lateral_right",
            ];
            let sd: Vec<Vec<(f64, f64)>> =
                (0..4).map(|c| steps(self.rows, |r| r.sd[c][0])).collect();
            let twist = steps(self.rows, |r| r.twist_max.map(|t| t.0));
            let panels: [(&str, Vec<Curve>); 2] = [
                (
                    "sd in D1 (3–25 m) [mm]",
                    sd.iter()
                        .enumerate()
                        .map(|(c, s)| (c, s, names[c].to_string()))
                        .collect(),
                ),
                (
                    "largest twist [mm/m]",
                    vec![(0, &twist, "twist_max".to_string())],
                ),
            ];
            for (area, (label, series)) in areas.iter().zip(panels) {
                let y1 = series
                    .iter()
                    .flat_map(|(_, s, _)| s.iter().map(|p| p.1))
                    .fold(1e-9f64, f64::max)
                    * 1.1;
                let mut chart = ChartBuilder::on(area)
                    .margin(px(8.0))
                    .x_label_area_size(px(36.0))
                    .y_label_area_size(px(70.0))
                    .build_cartesian_2d(x0..x1, 0.0..y1)
                    .map_err(err)?;
                chart
                    .configure_mesh()
                    .bold_line_style(colors.grid)
                    .light_line_style(TRANSPARENT)
                    .axis_style(colors.foreground)
                    .label_style(style.clone())
                    .axis_desc_style(style.clone())
                    .x_desc("station [m]")
                    .y_desc(label)
                    .draw()
                    .map_err(err)?;
                for (k, s, name) in series {
                    chart
                        .draw_series(LineSeries::new(
                            s.iter().copied(),
                            colors.palette[k].stroke_width(px(2.0)),
                        ))
                        .map_err(err)?
                        .label(name)
                        .legend(move |(x, y)| {
                            PathElement::new(
                                [(x, y), (x + 16, y)],
                                colors.palette[k].stroke_width(2),
                            )
                        });
                }
                chart
                    .configure_series_labels()
                    .background_style(colors.background.mix(0.85))
                    .border_style(colors.grid)
                    .label_font(style.clone())
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(err)?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjacent_bands_add_up_to_one() {
        for lambda in [
            2.0, 2.9, 3.0, 3.1, 10.0, 24.0, 25.0, 26.5, 69.0, 140.0, 149.0, 152.0,
        ] {
            let sum = response(lambda, 3.0, 25.0)
                + response(lambda, 25.0, 70.0)
                + response(lambda, 70.0, 150.0);
            assert!(
                (sum - response(lambda, 3.0, 150.0)).abs() < 1e-15,
                "{lambda}"
            );
        }
        assert_eq!(response(10.0, 3.0, 25.0), 1.0);
        assert_eq!(response(30.0, 3.0, 25.0), 0.0);
        assert_eq!(response(3.0, 3.0, 25.0), 0.5);
    }

    #[test]
    fn a_sinusoid_in_d1_keeps_its_standard_deviation_there_alone() {
        // 2 mm at 10 m over 1 km at 0.25 m: sd 2/√2 mm in D1, next to nothing in D2, D3.
        let h = 0.25;
        let y: Vec<f64> = (0..=4000)
            .map(|i| 0.002 * (std::f64::consts::TAU * i as f64 * h / 10.0).sin())
            .collect();
        let f = band_pass(&y, h, &[(3.0, 25.0), (25.0, 70.0), (70.0, 150.0)]);
        let mid = 400..3600;
        assert!((sd(&f[0][mid.clone()]) / (0.002 / 2f64.sqrt()) - 1.0).abs() < 1e-3);
        assert!(sd(&f[1][mid.clone()]) < 1e-6, "{}", sd(&f[1][mid.clone()]));
        assert!(sd(&f[2][mid.clone()]) < 1e-6);
    }

    #[test]
    fn an_unevenly_sampled_series_is_resampled_before_it_is_filtered() {
        // The sinusoid of the test above with every fifth sample missing: the same D1 sd to 1 %.
        let track = crate::input::read_table_text(
            std::path::Path::new("t.csv"),
            "t",
            "s,curvature,superelevation\n0,0,0\n1000,0,0\n",
            &Default::default(),
        )
        .unwrap()
        .track();
        let station: Vec<f64> = (0..=4000)
            .filter(|i| i % 5 != 2)
            .map(|i| i as f64 * 0.25)
            .collect();
        let y: Vec<f64> = station
            .iter()
            .map(|s| 0.002 * (std::f64::consts::TAU * s / 10.0).sin())
            .collect();
        let series = Series::from_centre(
            station.clone(),
            [
                y,
                vec![0.0; station.len()],
                vec![0.0; station.len()],
                vec![0.0; station.len()],
            ],
        );
        assert!(!series.is_uniform());
        let rows = quality(&track, Some(&series), &Options::default());
        let sd_d1 = rows[1].sd[0][0].unwrap();
        assert!(
            (sd_d1 / (0.002 / 2f64.sqrt()) - 1.0).abs() < 0.01,
            "{sd_d1}"
        );
    }
}
