//! Drawing a figure with plotters, to an SVG string or PNG bytes.
//!
//! Layout, top to bottom: the title, a strip with the joint labels, then the
//! figure's panels sharing the s axis; each panel keeps a strip on its right
//! for its legend, so no legend covers the data. Every series is drawn one
//! segment at a time (see [`super::data`]), so a jump at a joint shows as a
//! break, with a hollow circle at the left-hand limit and a filled one at the
//! right-hand limit, never as a steep line between two nodes.
//!
//! Joints beyond [`JOINT_DETAIL`] cannot be told apart at any image size, so
//! the number of SVG elements stays bounded: their lines are drawn as
//! hairlines at least two pixels apart, and their jumps are left unmarked.

use super::data::{PlotData, Run};
use super::figures::{FigureId, Panel, Series};
use super::font::{self, FAMILY};
use super::theme::{Colors, Theme};
use crate::columns::Col;
use crate::geometry::SegmentKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Most joints drawn in full: dashed joint lines, hollow and filled circles
/// at the jumps, a dot for each in the plan view. Beyond, joint lines are
/// solid hairlines at least 2 pixels apart, jumps are not marked (they show
/// as breaks or steps of the lines) and the plan view's dots are thinned.
pub const JOINT_DETAIL: usize = 200;

/// Most joint labels in the plan view of a track with more than [`JOINT_DETAIL`] joints.
const DENSE_PLAN_LABELS: usize = 24;

/// Whether a track has more joints (or runs) than [`JOINT_DETAIL`].
fn dense_joints(data: &PlotData) -> bool {
    data.joints.len() > JOINT_DETAIL || data.runs.len() > JOINT_DETAIL + 1
}

/// Size and colours of a rendering.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colour theme.
    pub theme: Theme,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 1200,
            height: 800,
            theme: Theme::Light,
        }
    }
}

/// Where a panel's data landed in the image: the axis transform of its plotting area.
///
/// A data point (x, y) is drawn at pixel
/// `px = x_pixels.0 + (x − x_range.0) / (x_range.1 − x_range.0) · (x_pixels.1 − x_pixels.0)`,
/// and likewise for y (with `y_pixels.0` the pixel row of `y_range.0`, the bottom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelFrame {
    /// Data range of the x axis (s, or x in the plan view) [m].
    pub x_range: (f64, f64),
    /// Data range of the y axis.
    pub y_range: (f64, f64),
    /// Pixel columns of `x_range.0` and `x_range.1`.
    pub x_pixels: (i32, i32),
    /// Pixel rows of `y_range.0` and `y_range.1`.
    pub y_pixels: (i32, i32),
}

impl PanelFrame {
    /// The data point drawn at pixel (px, py).
    pub fn to_data(&self, px: f64, py: f64) -> (f64, f64) {
        let fx = (px - self.x_pixels.0 as f64) / (self.x_pixels.1 - self.x_pixels.0) as f64;
        let fy = (py - self.y_pixels.0 as f64) / (self.y_pixels.1 - self.y_pixels.0) as f64;
        (
            self.x_range.0 + fx * (self.x_range.1 - self.x_range.0),
            self.y_range.0 + fy * (self.y_range.1 - self.y_range.0),
        )
    }

    /// Whether pixel (px, py) lies inside the plotting area.
    pub fn contains(&self, px: f64, py: f64) -> bool {
        let (x0, x1) = min_max(self.x_pixels.0 as f64, self.x_pixels.1 as f64);
        let (y0, y1) = min_max(self.y_pixels.0 as f64, self.y_pixels.1 as f64);
        px >= x0 - 0.5 && px <= x1 + 0.5 && py >= y0 - 0.5 && py <= y1 + 0.5
    }
}

fn min_max(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// A rendered figure.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The file's bytes (SVG text or a PNG).
    pub bytes: Vec<u8>,
    /// The panels' axis transforms, top to bottom.
    pub panels: Vec<PanelFrame>,
}

/// Renders `figure` as an SVG document.
pub fn render_svg(
    figure: FigureId,
    data: &PlotData,
    options: &RenderOptions,
) -> Result<Rendered, String> {
    font::register();
    let mut text = String::new();
    let panels = {
        let root =
            SVGBackend::with_string(&mut text, (options.width, options.height)).into_drawing_area();
        let panels = draw(&root, figure, data, options, false).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        panels
    };
    Ok(Rendered {
        bytes: text.into_bytes(),
        panels,
    })
}

/// Renders `figure` as a PNG image (8-bit RGB).
///
/// plotters' bitmap backend draws lines without anti-aliasing; drawing at
/// twice the size and averaging each 2×2 block gives smooth lines and text.
pub fn render_png(
    figure: FigureId,
    data: &PlotData,
    options: &RenderOptions,
) -> Result<Rendered, String> {
    font::register();
    let (w, h) = (options.width, options.height);
    let big = RenderOptions {
        width: w * SUPERSAMPLE,
        height: h * SUPERSAMPLE,
        ..*options
    };
    let mut pixels = vec![0u8; big.width as usize * big.height as usize * 3];
    let panels = {
        let root =
            BitMapBackend::with_buffer(&mut pixels, (big.width, big.height)).into_drawing_area();
        let panels = draw(&root, figure, data, &big, true).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        panels
    };
    let pixels = downsample(&pixels, big.width as usize, w as usize, h as usize);
    let k = SUPERSAMPLE as i32;
    let panels = panels
        .into_iter()
        .map(|f| PanelFrame {
            x_pixels: (f.x_pixels.0 / k, f.x_pixels.1 / k),
            y_pixels: (f.y_pixels.0 / k, f.y_pixels.1 / k),
            ..f
        })
        .collect();
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // Plots are mostly flat colour: the fast setting compresses them well enough.
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer
            .write_image_data(&pixels)
            .map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(Rendered { bytes, panels })
}

/// Linear supersampling factor of PNG rendering.
const SUPERSAMPLE: u32 = 2;

/// Averages each SUPERSAMPLE×SUPERSAMPLE block of an RGB image `big_w` wide into one pixel.
fn downsample(big: &[u8], big_w: usize, w: usize, h: usize) -> Vec<u8> {
    let k = SUPERSAMPLE as usize;
    let mut out = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        sum += u32::from(big[((y * k + dy) * big_w + x * k + dx) * 3 + c]);
                    }
                }
                out[(y * w + x) * 3 + c] = ((sum + (k * k) as u32 / 2) / (k * k) as u32) as u8;
            }
        }
    }
    out
}

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Text sizes and line widths, from the image size.
#[derive(Debug, Clone, Copy)]
struct Metrics {
    title: f64,
    label: f64,
    tick: f64,
    line: u32,
    marker: i32,
    /// Whether lines are split at sharp turns: the bitmap backend fills a thick
    /// polyline as one polygon, whose inner corner at a near-reversal (a jump
    /// inside a merged run, a column's min and max) reaches far off the line.
    split_turns: bool,
}

impl Metrics {
    fn new(options: &RenderOptions) -> Metrics {
        // Scaled with the smaller side so a 1200×800 figure reads on a laptop
        // screen and a large poster does not get tiny text.
        let base = f64::from(options.width.min(options.height * 3 / 2)) / 1200.0;
        let label = (18.0 * base).clamp(11.0, 40.0);
        Metrics {
            title: (label * 1.25).round(),
            label: label.round(),
            tick: (label * 0.85).round(),
            line: (2.0 * base).round().clamp(1.0, 6.0) as u32,
            marker: (4.0 * base).round().clamp(3.0, 12.0) as i32,
            split_turns: false,
        }
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: FigureId,
    data: &PlotData,
    options: &RenderOptions,
    bitmap: bool,
) -> DrawResult<Vec<PanelFrame>, DB> {
    let colors = options.theme.colors();
    let m = Metrics {
        split_turns: bitmap,
        ..Metrics::new(options)
    };
    root.fill(&colors.background)?;
    let title_h = (m.title * 2.0) as u32;
    let (title_area, rest) = root.split_vertically(title_h);
    title_area.draw_text(
        &format!("{} — {}", figure.title(), data.name),
        &text_style(m.title, colors.foreground).pos(Pos::new(HPos::Left, VPos::Center)),
        ((m.label * 0.8) as i32, title_h as i32 / 2),
    )?;
    if figure == FigureId::Plan {
        return draw_plan(&rest, data, &colors, &m).map(|f| vec![f]);
    }
    let strip_h = if data.joints.is_empty() {
        0
    } else {
        (m.label * 2.6) as u32
    };
    let (strip, panels_area) = rest.split_vertically(strip_h);
    let panels = figure.panels();
    let (w, h) = panels_area.dim_in_pixel();
    let legend_w = legend_width(w, &m);
    let n = panels.len() as u32;
    let tick_axis_h = (m.tick * 1.8) as u32;
    let last_axis_h = (m.label * 3.2) as u32;
    // Equal plotting heights: the last panel is taller by its s-axis title.
    let share = h.saturating_sub(last_axis_h - tick_axis_h) / n;
    let mut frames = Vec::with_capacity(panels.len());
    let mut top = 0u32;
    for (i, panel) in panels.iter().enumerate() {
        let last = i + 1 == panels.len();
        let x_axis_h = if last { last_axis_h } else { tick_axis_h };
        let bottom = if last { h } else { (top + share).min(h) };
        let area = panels_area.clone().shrink((0, top), (w, bottom - top));
        top = bottom;
        let (chart_area, legend_area) = area.split_horizontally(w - legend_w);
        let frame = draw_panel(&chart_area, panel, data, &colors, &m, x_axis_h, last)?;
        // The profile's z is continuous: no limits to explain, but its vertical stretch.
        let markers = if last && !data.joints.is_empty() && figure != FigureId::Profile {
            if dense_joints(data) {
                Markers::Unmarked(data.joint_count)
            } else {
                Markers::Drawn
            }
        } else {
            Markers::None
        };
        draw_legend(&legend_area, &panel.series, &colors, &m, markers)?;
        if figure == FigureId::Profile {
            let (pw, ph) = (
                (frame.x_pixels.1 - frame.x_pixels.0).abs() as f64,
                (frame.y_pixels.1 - frame.y_pixels.0).abs() as f64,
            );
            let stretch = (ph / (frame.y_range.1 - frame.y_range.0))
                / (pw / (frame.x_range.1 - frame.x_range.0));
            if (stretch - 1.0).abs() > 0.05 {
                let style =
                    text_style(m.tick, colors.foreground).pos(Pos::new(HPos::Left, VPos::Center));
                let text = format!("z stretched ×{} relative to s", round_sig(stretch));
                let mut y = (m.label * 4.0) as i32;
                for line in wrap(&legend_area, &text, &style, legend_w)? {
                    legend_area.draw_text(&line, &style, (0, y))?;
                    y += (m.tick * 1.15) as i32;
                }
            }
        }
        frames.push(frame);
    }
    if let Some(frame) = frames.first() {
        draw_joint_labels(&strip, data, frame, &colors, &m)?;
    }
    Ok(frames)
}

fn text_style(size: f64, color: RGBColor) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&color)
}

fn legend_width(width: u32, m: &Metrics) -> u32 {
    (width as f64 * 0.24)
        .clamp(m.label * 9.0, m.label * 24.0)
        .min(width as f64 * 0.4) as u32
}

/// The y range of a panel: all values of its series, padded by 6 %.
fn y_range(panel: &Panel, data: &PlotData) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for series in &panel.series {
        for run in &data.runs {
            for r in &run.samples {
                if let Some(v) = (series.value)(r).filter(|v| v.is_finite()) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    padded(lo, hi)
}

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= 1e-12 * scale || span == 0.0 {
        // A constant: centre it, with a range that does not invent digits.
        return if scale == 0.0 {
            (-1.0, 1.0)
        } else {
            (lo - 0.1 * scale, hi + 0.1 * scale)
        };
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// Tick label text: the value rounded to the axis' resolution, without trailing zeros,
/// in scientific notation where the axis holds only small numbers.
fn tick_label(v: f64, range: (f64, f64)) -> String {
    let span = (range.1 - range.0).abs();
    let scale = range.0.abs().max(range.1.abs());
    if span == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let q = 10f64.powi(span.log10().floor() as i32 - 3);
    let r = (v / q).round() * q;
    if r == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&scale) {
        let e = r.abs().log10().floor() as i32;
        let mantissa = r / 10f64.powi(e);
        let digits = (e - (q.log10().round() as i32)).clamp(0, 6) as usize;
        let text = trim_zeros(format!("{mantissa:.digits$}"));
        return format!("{text}e{e}");
    }
    let decimals = (-(q.log10().round() as i32)).max(0) as usize;
    trim_zeros(format!("{r:.decimals$}"))
}

fn trim_zeros(text: String) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// One panel over s: grid, joints, series and jump markers.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    data: &PlotData,
    colors: &Colors,
    m: &Metrics,
    x_axis_h: u32,
    last: bool,
) -> DrawResult<PanelFrame, DB> {
    let (s0, s1) = data.s_range();
    let (s0, s1) = if s1 > s0 {
        (s0, s1)
    } else {
        (s0 - 1.0, s0 + 1.0)
    };
    let (y0, y1) = y_range(panel, data);
    let gravity = data.gravity.filter(|_| panel.gravity_axis);
    let mut chart = ChartBuilder::on(area)
        .margin_top((m.label * 0.6) as u32)
        .margin_left((m.label * 0.8) as u32)
        .margin_right(if gravity.is_some() {
            (m.label * 6.5) as u32
        } else {
            (m.label * 1.2) as u32
        })
        .x_label_area_size(x_axis_h)
        .y_label_area_size((m.label * 6.0) as u32)
        .build_cartesian_2d(s0..s1, y0..y1)?;
    let (ph, pw) = {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        ((yr.end - yr.start).max(1), (xr.end - xr.start).max(1))
    };
    let x_fmt = |v: &f64| tick_label(*v, (s0, s1));
    let y_fmt = |v: &f64| tick_label(*v, (y0, y1));
    let mut mesh = chart.configure_mesh();
    mesh.bold_line_style(colors.grid)
        .light_line_style(TRANSPARENT)
        .axis_style(colors.foreground)
        .label_style(text_style(m.tick, colors.foreground))
        .axis_desc_style(text_style(m.label, colors.foreground))
        .x_labels(((pw as f64) / (m.tick * 6.0)).clamp(2.0, 12.0) as usize)
        .y_labels(((ph as f64) / (m.tick * 2.5)).clamp(2.0, 8.0) as usize)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .y_desc(panel.y_label);
    if last {
        mesh.x_desc("s [m]");
    }
    mesh.draw()?;
    // Joints first, so the data is drawn over them.
    let joint_style = ShapeStyle::from(colors.joint).stroke_width(1);
    let dense = dense_joints(data);
    let mut last_px = i32::MIN;
    for joint in &data.joints {
        if dense {
            // One element per line, none closer than 2 px, in the light grid colour:
            // the dashes of thousands of lines would make a huge file of what reads
            // as a hatch, and a dark hatch would hide the data.
            let px = chart.backend_coord(&(joint.s, y0)).0;
            if px < last_px.saturating_add(2) {
                continue;
            }
            last_px = px;
            chart.draw_series(LineSeries::new(
                [(joint.s, y0), (joint.s, y1)],
                ShapeStyle::from(colors.grid).stroke_width(1),
            ))?;
        } else {
            chart.draw_series(DashedLineSeries::new(
                vec![(joint.s, y0), (joint.s, y1)],
                (m.tick * 0.5) as i32,
                (m.tick * 0.4) as i32,
                joint_style,
            ))?;
        }
    }
    // Pixels per data unit, for the length of a dashed line.
    let scale = (pw as f64 / (s1 - s0), ph as f64 / (y1 - y0));
    for series in &panel.series {
        let color = colors.palette[series.color % colors.palette.len()];
        let style = ShapeStyle::from(color).stroke_width(m.line);
        // plotters writes each dash as its own element: bound the dashed length per series.
        let mut dash_budget = if dense {
            4.0 * f64::from(pw + ph)
        } else {
            f64::INFINITY
        };
        for run in &data.runs {
            let mut chunks = defined_chunks(run, series);
            let columns = chunks
                .last()
                .map_or(0.0, |l| (l[l.len() - 1].0 - chunks[0][0].0) * scale.0);
            if chunks.len() as f64 > columns + 1.0 {
                // Undefined values at many nodes (a hostile node file): a gap narrower
                // than a pixel column does not show, and a line per gap would not bound the file.
                chunks = join_close(chunks, 1.0 / scale.0);
            }
            for chunk in chunks {
                let points = decimate(&chunk, (s0, s1), pw as usize);
                let dashed = series.dashed && {
                    let length = pixel_length(&points, scale);
                    let columns =
                        points.last().map_or(0.0, |l| (l.0 - points[0].0) * scale.0) + 1.0;
                    // A line that zigzags within its pixel columns shows no dashes anyway.
                    let zigzag =
                        points.len() as f64 > columns && length > 2.0 * (columns + f64::from(ph));
                    let fits = !zigzag && length <= dash_budget;
                    if fits {
                        dash_budget -= length;
                    }
                    fits
                };
                let pieces = if m.split_turns {
                    split_at_sharp_turns(points, |p| chart.backend_coord(p))
                } else {
                    vec![points]
                };
                for points in pieces {
                    if dashed {
                        chart.draw_series(DashedLineSeries::new(
                            points,
                            (m.tick * 0.7) as i32,
                            (m.tick * 0.45) as i32,
                            style,
                        ))?;
                    } else {
                        chart.draw_series(LineSeries::new(points, style))?;
                    }
                }
            }
        }
        if !dense {
            draw_jumps(&mut chart, data, series, color, (y1 - y0) * 2e-3, m)?;
        }
    }
    let frame = PanelFrame {
        x_range: (s0, s1),
        y_range: (y0, y1),
        x_pixels: (
            chart.backend_coord(&(s0, y0)).0,
            chart.backend_coord(&(s1, y0)).0,
        ),
        y_pixels: (
            chart.backend_coord(&(s0, y0)).1,
            chart.backend_coord(&(s0, y1)).1,
        ),
    };
    if let Some(g) = gravity {
        draw_gravity_axis(area, &frame, g.sqrt(), colors, m)?;
    }
    Ok(frame)
}

/// A right-hand axis for the paper's scaled balance speed β = v/√g (P1 Fig. 9),
/// drawn by hand: plotters' secondary axes would repeat the left labels.
fn draw_gravity_axis<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &PanelFrame,
    root_g: f64,
    colors: &Colors,
    m: &Metrics,
) -> DrawResult<(), DB> {
    let (bx, by) = area.get_base_pixel();
    let x = frame.x_pixels.1 - bx;
    let (top, bottom) = (frame.y_pixels.1 - by, frame.y_pixels.0 - by);
    let axis = ShapeStyle::from(colors.foreground).stroke_width(1);
    area.draw(&PathElement::new(vec![(x, top), (x, bottom)], axis))?;
    let range = (frame.y_range.0 / root_g, frame.y_range.1 / root_g);
    let count = ((bottom - top) as f64 / (m.tick * 2.5)).clamp(2.0, 8.0) as usize;
    let style = text_style(m.tick, colors.foreground).pos(Pos::new(HPos::Left, VPos::Center));
    let tick = (m.tick * 0.4) as i32;
    for b in nice_ticks(range, count) {
        let f = (b - range.0) / (range.1 - range.0);
        let y = bottom + (f * (top - bottom) as f64).round() as i32;
        area.draw(&PathElement::new(vec![(x, y), (x + tick, y)], axis))?;
        area.draw_text(
            &tick_label(b, range),
            &style,
            (x + tick + (m.tick * 0.3) as i32, y),
        )?;
    }
    let desc = text_style(m.label, colors.foreground)
        .transform(FontTransform::Rotate90)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(
        "β = v/√g [√m]",
        &desc,
        (x + (m.label * 5.0) as i32, (top + bottom) / 2),
    )?;
    Ok(())
}

/// At most `count` round tick values (1, 2 or 5 × 10ⁿ apart) inside `range`.
fn nice_ticks(range: (f64, f64), count: usize) -> Vec<f64> {
    let span = range.1 - range.0;
    if span <= 0.0 || !span.is_finite() {
        return vec![range.0];
    }
    let raw = span / count.max(1) as f64;
    let mag = 10f64.powi(raw.log10().floor() as i32);
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * mag)
        .find(|&st| span / st <= count as f64)
        .unwrap_or(10.0 * mag);
    let first = (range.0 / step).ceil() as i64;
    let last = (range.1 / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// The stretches of a run where `series` is defined, as (s, value) points.
fn defined_chunks(run: &Run, series: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut chunks = Vec::new();
    let mut current = Vec::new();
    for r in &run.samples {
        match (series.value)(r).filter(|v| v.is_finite()) {
            Some(v) => current.push((r.s(), v)),
            None => {
                if !current.is_empty() {
                    chunks.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        chunks.push(current);
    }
    chunks
}

/// Joins consecutive chunks less than `min_gap` apart in s.
fn join_close(chunks: Vec<Vec<(f64, f64)>>, min_gap: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    for chunk in chunks {
        match out.last_mut() {
            Some(last) if chunk[0].0 - last[last.len() - 1].0 < min_gap => last.extend(chunk),
            _ => out.push(chunk),
        }
    }
    out
}

/// Splits a polyline where it turns back by more than 120° at the pixels it
/// is drawn at (`pixel`), the piece after a turn starting at the turn's vertex.
fn split_at_sharp_turns(
    points: Vec<(f64, f64)>,
    pixel: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    // The last two distinct pixels: the backend skips a point drawn at the pixel before it.
    let mut before: Option<(i32, i32)> = None;
    let mut last: Option<(i32, i32)> = None;
    for p in points {
        let c = pixel(&p);
        if last == Some(c) {
            current.push(p);
            continue;
        }
        if let (Some(a), Some(b)) = (before, last) {
            let (u, v) = (
                (f64::from(b.0 - a.0), f64::from(b.1 - a.1)),
                (f64::from(c.0 - b.0), f64::from(c.1 - b.1)),
            );
            if u.0 * v.0 + u.1 * v.1 < -0.5 * u.0.hypot(u.1) * v.0.hypot(v.1) {
                let vertex = *current.last().expect("a vertex was pushed");
                pieces.push(std::mem::replace(&mut current, vec![vertex]));
            }
        }
        current.push(p);
        before = last;
        last = Some(c);
    }
    pieces.push(current);
    pieces
}

/// Length in pixels of a polyline in data units, with `scale` pixels per unit in x and y.
fn pixel_length(points: &[(f64, f64)], scale: (f64, f64)) -> f64 {
    points
        .windows(2)
        .map(|w| ((w[1].0 - w[0].0) * scale.0).hypot((w[1].1 - w[0].1) * scale.1))
        .sum()
}

/// Thins a polyline with far more points than pixel columns: per column, the
/// first, lowest, highest and last point in order of s. The drawn line is the
/// same to the pixel, and a 100 km track does not make a 100 MB SVG.
fn decimate(points: &[(f64, f64)], x_range: (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let scale = columns as f64 / (x_range.1 - x_range.0);
    // Columns this stretch covers: a short segment of a long track covers few.
    let covered = match (points.first(), points.last()) {
        (Some(a), Some(b)) => ((b.0 - a.0) * scale).ceil() as usize + 1,
        _ => 1,
    };
    if points.len() <= 4 * covered {
        return points.to_vec();
    }
    let column = |s: f64| ((s - x_range.0) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut i = 0;
    while i < points.len() {
        let c = column(points[i].0);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < points.len() && column(points[j].0) == c {
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(points[k]);
                last = k;
            }
        }
        i = j;
    }
    out
}

/// Hollow circle at the left-hand limit, filled circle at the right-hand limit,
/// wherever the series jumps at a joint by more than `threshold`.
fn draw_jumps<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    data: &PlotData,
    series: &Series,
    color: RGBColor,
    threshold: f64,
    m: &Metrics,
) -> DrawResult<(), DB> {
    for pair in data.runs.windows(2) {
        let right = &pair[1].samples[0];
        let left = pair[0]
            .samples
            .last()
            .filter(|l| data.left_limits && l.s() == right.s());
        let lv = left.and_then(|l| (series.value)(l));
        let rv = (series.value)(right);
        let jumps = match (lv, rv) {
            (Some(a), Some(b)) => (a - b).abs() > threshold,
            (None, None) => false,
            // Defined on one side only (a balance speed leaving a tangent): mark the defined side.
            _ => left.is_some(),
        };
        if !jumps {
            continue;
        }
        if let Some(v) = lv {
            chart.draw_series(std::iter::once(Circle::new(
                (right.s(), v),
                m.marker,
                ShapeStyle::from(color).stroke_width(m.line.max(2)),
            )))?;
        }
        if let Some(v) = rv {
            chart.draw_series(std::iter::once(Circle::new(
                (right.s(), v),
                m.marker,
                color.filled(),
            )))?;
        }
    }
    Ok(())
}

/// What the legend says about the jump markers.
#[derive(Debug, Clone, Copy)]
enum Markers {
    /// Nothing (a panel other than the last, or no joints).
    None,
    /// The hollow and filled circles.
    Drawn,
    /// That the jumps of this many joints are not marked.
    Unmarked(usize),
}

/// The legend strip right of a panel: a line sample and the label of each series.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    colors: &Colors,
    m: &Metrics,
    markers: Markers,
) -> DrawResult<(), DB> {
    let (w, _) = area.dim_in_pixel();
    let sample = (m.label * 2.2) as i32;
    let x_text = sample + (m.label * 0.5) as i32;
    let row = (m.label * 1.5) as i32;
    let mut y = (m.label * 1.4) as i32;
    let style = text_style(m.tick, colors.foreground).pos(Pos::new(HPos::Left, VPos::Center));
    for s in series {
        let color = colors.palette[s.color % colors.palette.len()];
        let line_style = ShapeStyle::from(color).stroke_width(m.line);
        if s.dashed {
            let dash = (m.tick * 0.7) as i32;
            let gap = (m.tick * 0.45) as i32;
            let mut x = 0;
            while x < sample {
                area.draw(&PathElement::new(
                    vec![(x, y), ((x + dash).min(sample), y)],
                    line_style,
                ))?;
                x += dash + gap;
            }
        } else {
            area.draw(&PathElement::new(vec![(0, y), (sample, y)], line_style))?;
        }
        let text_w = (w as i32 - x_text - (m.tick * 0.5) as i32).max(1) as u32;
        for (k, line) in wrap(area, s.label, &style, text_w)?.iter().enumerate() {
            if k > 0 {
                y += (m.tick * 1.15) as i32;
            }
            area.draw_text(line, &style, (x_text, y))?;
        }
        y += row;
    }
    if let Markers::Unmarked(count) = markers {
        let text_w = (w as i32 - (m.tick * 0.5) as i32).max(1) as u32;
        let text = format!("{count} joints: jumps not marked");
        for (k, line) in wrap(area, &text, &style, text_w)?.iter().enumerate() {
            area.draw_text(line, &style, (0, y + k as i32 * (m.tick * 1.15) as i32))?;
        }
    }
    if let Markers::Drawn = markers {
        let c = colors.foreground;
        let r = m.marker;
        area.draw(&Circle::new(
            (r + 2, y),
            r,
            ShapeStyle::from(c).stroke_width(m.line.max(2)),
        ))?;
        area.draw(&Circle::new((sample - r - 2, y), r, c.filled()))?;
        let text_w = (w as i32 - x_text - (m.tick * 0.5) as i32).max(1) as u32;
        for (k, line) in wrap(area, "left / right limit at a joint", &style, text_w)?
            .iter()
            .enumerate()
        {
            area.draw_text(
                line,
                &style,
                (x_text, y + k as i32 * (m.tick * 1.15) as i32),
            )?;
        }
    }
    Ok(())
}

/// Splits a label into lines no wider than `width` pixels, at spaces.
fn wrap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle<'_>,
    width: u32,
) -> DrawResult<Vec<String>, DB> {
    // The layout estimate ignores glyph overhangs: keep a margin.
    let width = width * 9 / 10;
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if !line.is_empty() && area.estimate_text_size(&candidate, style)?.0 > width {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    Ok(lines)
}

/// Joint labels above the top panel, at the joints' s; a label that would
/// overlap the previous one is left out (the joint line is still drawn).
fn draw_joint_labels<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    data: &PlotData,
    frame: &PanelFrame,
    colors: &Colors,
    m: &Metrics,
) -> DrawResult<(), DB> {
    let (strip_x, _) = strip.get_base_pixel();
    let style = text_style(m.tick, colors.joint).pos(Pos::new(HPos::Center, VPos::Center));
    let (_, h) = strip.dim_in_pixel();
    let mut right_edge = i32::MIN;
    for joint in &data.joints {
        let f = (joint.s - frame.x_range.0) / (frame.x_range.1 - frame.x_range.0);
        let x = frame.x_pixels.0
            + (f * (frame.x_pixels.1 - frame.x_pixels.0) as f64).round() as i32
            - strip_x;
        if x < right_edge.saturating_add((m.tick * 0.8) as i32) {
            continue; // overlaps whatever its width: no need to lay it out
        }
        let first = format!("J{} · {} m", joint.index, short_number(joint.s));
        let second = format!("{} → {}", joint.left_kind.name(), joint.right_kind.name());
        let width = strip
            .estimate_text_size(&first, &style)?
            .0
            .max(strip.estimate_text_size(&second, &style)?.0);
        let half = width as i32 / 2;
        if x - half < right_edge + (m.tick * 0.8) as i32 {
            continue;
        }
        strip.draw_text(&first, &style, (x, (h as f64 * 0.3) as i32))?;
        strip.draw_text(&second, &style, (x, (h as f64 * 0.72) as i32))?;
        right_edge = x + half;
    }
    Ok(())
}

/// s for a label: up to 3 decimals, no trailing zeros.
fn short_number(v: f64) -> String {
    trim_zeros(format!("{v:.3}"))
}

/// The plan view: the centerline in (x, y), coloured by segment kind, joints marked.
fn draw_plan<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &PlotData,
    colors: &Colors,
    m: &Metrics,
) -> DrawResult<PanelFrame, DB> {
    let (w, h) = area.dim_in_pixel();
    let legend_w = legend_width(w, m);
    let (chart_area, legend_area) = area.split_horizontally(w - legend_w);
    let samples = || data.runs.iter().flat_map(|r| r.samples.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for r in samples() {
        x0 = x0.min(r.at(Col::X));
        x1 = x1.max(r.at(Col::X));
        y0 = y0.min(r.at(Col::Y));
        y1 = y1.max(r.at(Col::Y));
    }
    let (x0, x1) = padded(x0, x1);
    let (y0, y1) = padded(y0, y1);
    // Equal scales where the track's shape allows it; otherwise y is stretched
    // to be readable and the legend says by how much.
    let label_w = m.label * 6.0;
    let axis_h = m.label * 3.2;
    let plot_w = (chart_area.dim_in_pixel().0 as f64 - label_w - m.label * 1.2).max(1.0);
    let plot_h = (h as f64 - axis_h - m.label * 0.6).max(1.0);
    let (sx, sy) = (plot_w / (x1 - x0), plot_h / (y1 - y0));
    let ((x0, x1), (y0, y1), stretch) = if sx / sy > 0.25 && sx / sy < 4.0 {
        let s = sx.min(sy);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let (hx, hy) = (plot_w / s / 2.0, plot_h / s / 2.0);
        ((cx - hx, cx + hx), (cy - hy, cy + hy), 1.0)
    } else {
        ((x0, x1), (y0, y1), sy / sx)
    };
    let mut chart = ChartBuilder::on(&chart_area)
        .margin_left((m.label * 0.8) as u32)
        .margin_top((m.label * 0.6) as u32)
        .margin_right((m.label * 1.2) as u32)
        .x_label_area_size(axis_h as u32)
        .y_label_area_size(label_w as u32)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (pw, ph) = {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        ((xr.end - xr.start).max(1), (yr.end - yr.start).max(1))
    };
    let x_fmt = |v: &f64| tick_label(*v, (x0, x1));
    let y_fmt = |v: &f64| tick_label(*v, (y0, y1));
    chart
        .configure_mesh()
        .bold_line_style(colors.grid)
        .light_line_style(TRANSPARENT)
        .axis_style(colors.foreground)
        .label_style(text_style(m.tick, colors.foreground))
        .axis_desc_style(text_style(m.label, colors.foreground))
        .x_labels(((pw as f64) / (m.tick * 6.0)).clamp(2.0, 12.0) as usize)
        .y_labels(((ph as f64) / (m.tick * 2.5)).clamp(2.0, 10.0) as usize)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    let total = data.sample_count().max(1);
    for run in &data.runs {
        let color = kind_color(colors, run.kind);
        // About four points per pixel column over the whole track, shared by the runs.
        let budget = (4 * pw as usize * run.samples.len()).div_ceil(total);
        let points: Vec<(f64, f64)> = run
            .samples
            .iter()
            .map(|r| (r.at(Col::X), r.at(Col::Y)))
            .collect();
        chart.draw_series(LineSeries::new(
            thin_path(points, budget),
            ShapeStyle::from(color).stroke_width(m.line + 1),
        ))?;
    }
    let label_style =
        text_style(m.tick, colors.foreground).pos(Pos::new(HPos::Right, VPos::Bottom));
    let mut last_label: Option<(i32, i32)> = None;
    let dense = dense_joints(data);
    // Many joints: one dot per cell of a dot's size, and labels spread along the
    // track, apart from every label drawn (the track may pass a place many times).
    let cell = 2 * (m.marker + 1);
    let mut dotted = std::collections::HashSet::new();
    let mut labels: Vec<(i32, i32)> = Vec::new();
    let label_every = data.joints.len().div_ceil(DENSE_PLAN_LABELS).max(1);
    let near = |(ax, ay): (i32, i32), (bx, by): (i32, i32)| {
        (ax - bx).abs() <= (m.tick * 6.0) as i32 && (ay - by).abs() <= (m.tick * 2.0) as i32
    };
    for (i, joint) in data.joints.iter().enumerate() {
        let p = (joint.position[0], joint.position[1]);
        let (px, py) = chart.backend_coord(&p);
        if !dense || dotted.insert((px.div_euclid(cell), py.div_euclid(cell))) {
            chart.draw_series(std::iter::once(Circle::new(
                p,
                m.marker + 1,
                colors.joint.filled(),
            )))?;
        }
        let far = if dense {
            i % label_every == 0 && !labels.iter().any(|&l| near(l, (px, py)))
        } else {
            last_label.is_none_or(|l| !near(l, (px, py)))
        };
        if far {
            // Up and to the left of the joint, off the line that leaves it to the right.
            let offset = (-(m.tick * 0.6) as i32, -(m.tick * 0.6) as i32);
            chart.draw_series(std::iter::once(
                EmptyElement::at(p)
                    + Text::new(
                        format!("J{} · {} m", joint.index, short_number(joint.s)),
                        offset,
                        label_style.clone(),
                    ),
            ))?;
            last_label = Some((px, py));
            labels.push((px, py));
        }
    }
    let frame = PanelFrame {
        x_range: (x0, x1),
        y_range: (y0, y1),
        x_pixels: (
            chart.backend_coord(&(x0, y0)).0,
            chart.backend_coord(&(x1, y0)).0,
        ),
        y_pixels: (
            chart.backend_coord(&(x0, y0)).1,
            chart.backend_coord(&(x0, y1)).1,
        ),
    };
    // Legend: the kinds present, the joints, and the stretch of y if any.
    let style = text_style(m.tick, colors.foreground).pos(Pos::new(HPos::Left, VPos::Center));
    let sample = (m.label * 2.2) as i32;
    let x_text = sample + (m.label * 0.5) as i32;
    let mut y = (m.label * 1.4) as i32;
    let row = (m.label * 1.5) as i32;
    for kind in [
        SegmentKind::Tangent,
        SegmentKind::Spiral,
        SegmentKind::Curve,
    ] {
        if data.runs.iter().any(|r| r.kind == kind) {
            let line = ShapeStyle::from(kind_color(colors, kind)).stroke_width(m.line + 1);
            legend_area.draw(&PathElement::new(vec![(0, y), (sample, y)], line))?;
            legend_area.draw_text(kind.name(), &style, (x_text, y))?;
            y += row;
        }
    }
    if !data.joints.is_empty() {
        legend_area.draw(&Circle::new(
            (sample / 2, y),
            m.marker + 1,
            colors.joint.filled(),
        ))?;
        legend_area.draw_text("joint (index · s)", &style, (x_text, y))?;
        y += row;
    }
    if stretch != 1.0 {
        y += row / 2;
        let text = format!("y stretched ×{} relative to x", round_sig(stretch));
        for line in wrap(
            &legend_area,
            &text,
            &style,
            legend_w.saturating_sub((m.tick * 0.5) as u32),
        )? {
            legend_area.draw_text(&line, &style, (0, y))?;
            y += (m.tick * 1.15) as i32;
        }
    }
    Ok(frame)
}

fn kind_color(colors: &Colors, kind: SegmentKind) -> RGBColor {
    match kind {
        SegmentKind::Tangent => colors.palette[0],
        SegmentKind::Spiral => colors.palette[1],
        SegmentKind::Curve => colors.palette[2],
    }
}

/// Keeps at most about `max` points of a path, evenly (the plan view of a long line).
fn thin_path(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max.max(2) {
        return points;
    }
    let step = points.len().div_ceil(max);
    let last = *points.last().expect("checked non-empty");
    let mut out: Vec<(f64, f64)> = points.into_iter().step_by(step).collect();
    if out.last() != Some(&last) {
        out.push(last);
    }
    out
}

/// Two significant digits.
fn round_sig(v: f64) -> String {
    if v >= 10.0 {
        format!("{}", v.round())
    } else {
        trim_zeros(format!("{v:.1}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_round_to_the_axis_resolution() {
        assert_eq!(tick_label(0.30000000000000004, (0.0, 1.0)), "0.3");
        assert_eq!(tick_label(20.0, (0.0, 76.2)), "20");
        assert_eq!(tick_label(-1.5, (-1.6, 0.1)), "-1.5");
        assert_eq!(tick_label(0.0001, (0.0, 0.00035)), "1e-4");
        assert_eq!(tick_label(0.00025, (0.0, 0.00035)), "2.5e-4");
        assert_eq!(tick_label(0.0, (0.0, 0.00035)), "0");
    }

    #[test]
    fn decimation_keeps_extremes_and_ends() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64 / 10_000.0, (i % 7) as f64))
            .collect();
        let thin = decimate(&points, (0.0, 1.0), 100);
        assert!(thin.len() <= 404, "{}", thin.len());
        // A stretch over a tenth of the axis keeps at most four points per column it covers.
        let part = decimate(&points[..1000], (0.0, 1.0), 100);
        assert!(part.len() <= 44, "{}", part.len());
        assert_eq!(thin.first(), points.first());
        assert_eq!(thin.last(), points.last());
        assert!(thin.iter().any(|p| p.1 == 6.0) && thin.iter().any(|p| p.1 == 0.0));
        assert!(thin.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn padding_of_constants() {
        assert_eq!(padded(0.0, 0.0), (-1.0, 1.0));
        let (lo, hi) = padded(2.0, 2.0);
        assert!(lo < 2.0 && hi > 2.0);
    }
}
