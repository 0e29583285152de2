//! `trackprep plot`: the first seed paper's Figures 5–10 for any track, plus
//! its plan view and vertical profile, as SVG and PNG drawn with plotters.
//!
//! Data flows as everywhere in trackprep: a track input is meshed (or a node
//! file is read) into [`PlotData`], one run of nodes per segment closed by
//! the segment's left-hand limit; [`figures`] says what each figure shows;
//! [`render`] draws it. Nothing here recomputes geometry: the derivatives of
//! Figure 7 come from the node columns (ψ′ = C_H cos θ, θ′ = C_V,
//! φ′ = ψ′ sin θ − τ). Nodes are streamed and reduced as they come to what
//! a figure can show ([`thin`]), so memory and image size stay bounded for a
//! track of any length and any number of joints.
//!
//! ```no_run
//! use trackprep::plot::{render_png, FigureId, PlotData, RenderOptions};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let input = trackprep::input::read_track("data/table1.toml".as_ref(), &Default::default())?;
//! let track = input.track();
//! let data = PlotData::from_track(&input.name, &track, input.settings.spacing);
//! let png = render_png(FigureId::Fig5, &data, &RenderOptions::default())?;
//! std::fs::write("table1.fig5.png", &png.bytes)?;
//! # Ok(()) }
//! ```

pub mod data;
pub mod figures;
pub mod font;
pub mod render;
pub mod series;
pub mod theme;
pub mod thin;

pub use data::PlotData;
pub use figures::{FigureId, Panel, Series};
pub use render::{render_png, render_svg, JointLabel, PanelFrame, RenderOptions, Rendered};
pub use series::{JointMark, Run};
pub use theme::Theme;

use crate::error::{ArgumentError, Error};
use crate::input::{read_track_named, SettingsOverride};
use std::path::{Path, PathBuf};

crate::named::named_enum! {
    /// An image format `trackprep plot` writes.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
    pub enum ImageFormat {
        /// Scalable vector graphics (text drawn with the viewer's sans-serif font).
        Svg => "svg",
        /// 8-bit RGB PNG (text drawn with the embedded DejaVu Sans).
        Png => "png",
    }
}

impl ImageFormat {
    /// The format a file name's extension names (`.svg`, `.png`, any case).
    pub fn of(path: &Path) -> Option<ImageFormat> {
        match path
            .extension()?
            .to_string_lossy()
            .to_ascii_lowercase()
            .as_str()
        {
            "svg" => Some(ImageFormat::Svg),
            "png" => Some(ImageFormat::Png),
            _ => None,
        }
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }

    /// Renders `figure` in this format.
    pub fn render(
        self,
        figure: FigureId,
        data: &PlotData,
        options: &RenderOptions,
    ) -> Result<Rendered, String> {
        match self {
            ImageFormat::Svg => render_svg(figure, data, options),
            ImageFormat::Png => render_png(figure, data, options),
        }
    }
}

/// Loads what to plot from a track input (meshed at its spacing, or
/// `spacing` when given) or from a node file (with the joints report beside
/// it, `<name>.joints.csv`, for the left-hand limits at the joints);
/// `alignment` picks one alignment of an IFC or LandXML file; with `rails`,
/// a track input's rails are sampled for the rails figure, carrying
/// `irregularities` where given (which must cover the track).
///
/// Returns the data and, for a node file, the joints report used, if any.
pub fn load(
    path: &Path,
    spacing: Option<f64>,
    alignment: Option<&str>,
    rails: bool,
    irregularities: Option<&crate::irregularities::measured::Measured>,
) -> Result<(PlotData, Option<PathBuf>), Error> {
    match data::input_kind(path)? {
        data::InputKind::Track => {
            let overrides = SettingsOverride {
                spacing,
                ..SettingsOverride::default()
            };
            let input = read_track_named(path, &overrides, alignment)?;
            let track = input.track();
            let (name, spacing) = (input.name.clone(), input.settings.spacing);
            // The track holds all it needs: free the table before meshing.
            drop(input);
            if let Some(m) = irregularities {
                let (start, end) = track.stations();
                m.check_covers(start, end)?;
            }
            let data = PlotData::from_track(&name, &track, spacing);
            let series = irregularities.map(|m| &m.series);
            let data = if rails {
                data.with_rails(&track, series)
            } else {
                data
            };
            Ok((data, None))
        }
        data::InputKind::Nodes => {
            if irregularities.is_some() {
                return Err(ArgumentError::new(
                    "irregularities",
                    format!(
                        "applies to track inputs; {} is a node file, whose rails are not known",
                        path.display()
                    ),
                )
                .into());
            }
            if spacing.is_some() {
                return Err(ArgumentError::new(
                    "spacing",
                    format!(
                        "applies to track inputs; {} is a node file, already meshed",
                        path.display()
                    ),
                )
                .into());
            }
            let report_path = data::sibling_report(path);
            let data = PlotData::from_node_file(path, report_path.as_deref())?;
            Ok((data, report_path))
        }
    }
}

/// The file a figure is written to: `<dir>/<name>.<figure>.<ext>`.
pub fn output_path(dir: &Path, name: &str, figure: FigureId, format: ImageFormat) -> PathBuf {
    dir.join(format!("{name}.{}.{}", figure.name(), format.extension()))
}
