//! The figure of `trackprep irregularities --plot`: the centre channels
//! along the line and their periodograms against the target spectra on
//! log-log axes, the figure to look at first to trust a synthesis.

use super::spectrum::{Channel, Spectrum};
use super::{periodogram, Irr, Series};
use crate::plot::font::FAMILY;
use crate::plot::render::{render_drawing, Drawing};
use crate::plot::theme::Theme;
use crate::plot::ImageFormat;
use plotters::coord::combinators::IntoLogRange;
use plotters::prelude::*;

/// Periodogram bins per decade of Ω (the raw periodogram averaged in each).
const PER_DECADE: f64 = 20.0;

/// Points drawn per channel along the line, at most.
const ALONG: usize = 4000;

/// The periodogram of `y` averaged in bins of 1/[`PER_DECADE`] decade:
/// (Ω, mean S) per bin. The series is Hann-windowed first (and S divided
/// by the window's mean square, 3/8): without it the jump between the
/// series' ends leaks a 1/Ω² floor over the steep high-Ω end of a spectrum.
pub fn smoothed_periodogram(y: &[f64], h: f64) -> Vec<(f64, f64)> {
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n.max(1) as f64;
    let windowed: Vec<f64> = y
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = (std::f64::consts::PI * i as f64 / (n.max(2) - 1) as f64).sin();
            (v - mean) * w * w
        })
        .collect();
    let raw: Vec<(f64, f64)> = periodogram(&windowed, h)
        .into_iter()
        .map(|(w, s)| (w, s / 0.375))
        .collect();
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut bin = i64::MIN;
    let (mut sum_w, mut sum_s, mut n) = (0.0, 0.0, 0.0);
    for (w, s) in raw {
        let b = (w.log10() * PER_DECADE).floor() as i64;
        if b != bin && n > 0.0 {
            out.push((sum_w / n, sum_s / n));
            (sum_w, sum_s, n) = (0.0, 0.0, 0.0);
        }
        bin = b;
        sum_w += w;
        sum_s += s;
        n += 1.0;
    }
    if n > 0.0 {
        out.push((sum_w / n, sum_s / n));
    }
    out
}

/// Renders the figure of `series` (made from `spectrum`, where there is
/// one, over the band `omegas` [rad/m]) as `format`, `size` pixels.
pub fn render(
    series: &Series,
    spectrum: Option<&Spectrum>,
    omegas: (f64, f64),
    theme: Theme,
    size: (u32, u32),
    format: ImageFormat,
) -> Result<Vec<u8>, String> {
    render_drawing(
        &Figure {
            series,
            spectrum,
            omegas,
            theme,
        },
        format,
        size,
    )
}

struct Figure<'a> {
    series: &'a Series,
    spectrum: Option<&'a Spectrum>,
    omegas: (f64, f64),
    theme: Theme,
}

const CHANNELS: [(Channel, Irr); 4] = [
    (Channel::Vertical, Irr::Vertical),
    (Channel::Alignment, Irr::Alignment),
    (Channel::CrossLevel, Irr::CrossLevel),
    (Channel::Gauge, Irr::Gauge),
];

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
                &match self.spectrum {
                    Some(spectrum) => format!(
                        "Irregularities ({}) and their periodograms against the spectrum",
                        spectrum.name
                    ),
                    None => "Irregularities and their periodograms".to_string(),
                },
                (FAMILY, px(18.0)).into_font().color(&colors.foreground),
            )
            .map_err(err)?;
        let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 * 45 / 100);
        let style = (FAMILY, px(13.0)).into_font().color(&colors.foreground);
        let s = self.series;
        let n = s.len();
        let step = n.div_ceil(ALONG).max(1);
        // Along the line: all four channels in mm.
        let (x0, x1) = (s.station[0], s.station[n - 1]);
        let mut y_max: f64 = 1e-6;
        for (_, irr) in CHANNELS {
            y_max = s
                .channel(irr)
                .iter()
                .fold(y_max, |m, v| m.max(v.abs() * 1e3));
        }
        let mut chart = ChartBuilder::on(&top)
            .margin(px(8.0))
            .x_label_area_size(px(36.0))
            .y_label_area_size(px(70.0))
            .build_cartesian_2d(x0..x1, -y_max * 1.05..y_max * 1.05)
            .map_err(err)?;
        chart
            .configure_mesh()
            .bold_line_style(colors.grid)
            .light_line_style(TRANSPARENT)
            .axis_style(colors.foreground)
            .label_style(style.clone())
            .axis_desc_style(style.clone())
            .x_desc("station [m]")
            .y_desc("irregularity [mm]")
            .draw()
            .map_err(err)?;
        for (k, (ch, irr)) in CHANNELS.iter().enumerate() {
            let y = s.channel(*irr);
            chart
                .draw_series(LineSeries::new(
                    (0..n).step_by(step).map(|i| (s.station[i], y[i] * 1e3)),
                    colors.palette[k].stroke_width(px(1.0)),
                ))
                .map_err(err)?
                .label(ch.name())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], colors.palette[k].stroke_width(2))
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
        // Periodograms (solid) against the spectra (dashed), log-log.
        let h = s.spacing();
        let (w_lo, w_hi) = self.omegas;
        let curves: Vec<Vec<(f64, f64)>> = CHANNELS
            .iter()
            .map(|(_, irr)| {
                smoothed_periodogram(s.channel(*irr), h)
                    .into_iter()
                    .filter(|&(w, p)| w >= w_lo && w <= w_hi && p > 0.0)
                    .collect()
            })
            .collect();
        let targets: Vec<Vec<(f64, f64)>> = CHANNELS
            .iter()
            .map(|(ch, _)| match self.spectrum {
                Some(spectrum) => (0..=200)
                    .map(|i| {
                        let w = w_lo * (w_hi / w_lo).powf(i as f64 / 200.0);
                        (w, spectrum.psd(*ch).at(w))
                    })
                    .filter(|&(_, p)| p > 0.0)
                    .collect(),
                None => Vec::new(),
            })
            .collect();
        let (mut p_lo, mut p_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(_, p) in curves.iter().chain(&targets).flatten() {
            p_lo = p_lo.min(p);
            p_hi = p_hi.max(p);
        }
        if !p_lo.is_finite() {
            (p_lo, p_hi) = (1e-12, 1e-6);
        }
        let mut chart = ChartBuilder::on(&bottom)
            .margin(px(8.0))
            .x_label_area_size(px(36.0))
            .y_label_area_size(px(70.0))
            .build_cartesian_2d(
                (w_lo..w_hi).log_scale(),
                (p_lo / 2.0..p_hi * 2.0).log_scale(),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .bold_line_style(colors.grid)
            .light_line_style(TRANSPARENT)
            .axis_style(colors.foreground)
            .label_style(style.clone())
            .axis_desc_style(style.clone())
            .x_desc("Ω [rad/m]")
            .y_desc("S [m²/(rad/m)]")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(err)?;
        for (k, ((ch, _), (curve, target))) in
            CHANNELS.iter().zip(curves.iter().zip(&targets)).enumerate()
        {
            chart
                .draw_series(LineSeries::new(
                    curve.iter().copied(),
                    colors.palette[k].stroke_width(px(2.0)),
                ))
                .map_err(err)?
                .label(match self.spectrum {
                    Some(_) => format!("{} (dashed: spectrum)", ch.name()),
                    None => ch.name().to_string(),
                })
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], colors.palette[k].stroke_width(2))
                });
            chart
                .draw_series(DashedLineSeries::new(
                    target.iter().copied(),
                    px(7.0),
                    px(4.0),
                    colors.foreground.mix(0.8).stroke_width(px(1.0)),
                ))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(colors.background.mix(0.85))
            .border_style(colors.grid)
            .label_font(style)
            .position(SeriesLabelPosition::LowerLeft)
            .draw()
            .map_err(err)?;
        Ok(())
    }
}
