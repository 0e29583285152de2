//! Alignment files: IFC 4.3 (`.ifc`) and LandXML 1.2 (`.xml`) read into the
//! track model (SPEC section 6).
//!
//! Each reader turns a file into an [`ImportedFile`]: its alignments, each
//! as horizontal, vertical and cant element lists in SI units (m, rad) with
//! stations along the horizontal projection, the start point and direction
//! of the first horizontal segment, and the start each segment states, from
//! which the closure of the file is computed against the integrated curve.

pub mod ifc;
pub mod landxml;
pub mod step;

pub use super::closure::{closure_report, Closure, Source};

use crate::error::{Error, InputError};
use crate::geometry::alignment::{
    Alignment, AlignmentError, CantLaw, Element, HorizontalLaw, Layout, Placement, Stated,
    Stationing, VerticalLaw,
};
use crate::geometry::laws::Vertical;
use crate::geometry::shape::Shape;
use crate::input::{
    validate, BankInterpolation, CantPivot, Settings, SettingsOverride, TrackInput,
};
use std::collections::HashMap;
use std::path::Path;

/// Where the items of a layout are in their file: each item's start
/// station and its place, in station order.
pub type Sources = Vec<(f64, Source)>;

/// A horizontal segment's start as its file states it, for the closure check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatedStart {
    /// Station (horizontal distance along) of the segment's start [m].
    pub station: f64,
    /// Stated start point (x east, y north) [m].
    pub point: [f64; 2],
    /// Stated start direction ψ [rad], counter-clockwise from +x (east).
    pub direction: f64,
    /// The segment in the file.
    pub source: Source,
}

/// A vertical segment's start as its file states it (IFC `StartHeight`,
/// `StartGradient`), for stated placement of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatedHeight {
    /// Station (horizontal distance along) of the segment's start [m].
    pub station: f64,
    /// Stated height [m].
    pub height: f64,
    /// Stated gradient (tan θ) [-].
    pub gradient: f64,
    /// The segment in the file.
    pub source: Source,
    /// Whether it is a zero-length (closing) segment: checked, not placed
    /// (Huni Valley's states 0.15 m at the end of a profile flat at 0).
    pub closing: bool,
}

/// One alignment of a file, in SI units (m, rad). Stations are distances
/// along the horizontal projection (u), from the file's own start station.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedAlignment {
    /// The alignment's name in the file, where it has one.
    pub name: Option<String>,
    /// The alignment in the file.
    pub source: Source,
    /// Horizontal elements, contiguous, positive lengths, in file order
    /// (zero-length closing segments left out).
    pub horizontal: Vec<Element<HorizontalLaw>>,
    /// What each horizontal element is in the file (`LINE`, `CLOTHOID`,
    /// `Spiral clothoid`, …), for `inspect`; same length as `horizontal`.
    pub horizontal_types: Vec<String>,
    /// Vertical elements; empty where the file has no profile (a flat
    /// track at `origin[2]`); may cover less than the horizontal stations.
    pub vertical: Vec<Element<VerticalLaw>>,
    /// Cant elements, e = right − left rail height [m] (> 0 raises the
    /// right rail, for a left curve); empty where the file has none; may
    /// cover less than the horizontal stations.
    pub cant: Vec<Element<CantLaw>>,
    /// Position of the first horizontal station: x (east), y (north) from
    /// the first segment's start point, z the profile's height there (0
    /// without a profile) [m].
    pub origin: [f64; 3],
    /// Heading ψ0 at the first station [rad], counter-clockwise from +x.
    pub heading: f64,
    /// Cant base B [m] (IFC RailHeadDistance, LandXML gauge), where given.
    pub cant_base: Option<f64>,
    /// The line the file cants the track about (IFC: the rail it keeps at
    /// zero; LandXML `rotationPoint`), where it says.
    pub cant_pivot: Option<CantPivot>,
    /// The start each horizontal element states, one per element, in order.
    pub starts: Vec<StatedStart>,
    /// Where the file states the last element ends (IFC's zero-length
    /// closing segment, LandXML's last End point), checked like a start.
    pub end: Option<StatedStart>,
    /// Where the file contradicts itself and which reading is built (a
    /// LandXML `CircCurve` whose radius, length and grades disagree): warned
    /// about as the closure is, refused with `--strict`.
    pub notes: Vec<(Source, String)>,
    /// The height and gradient each vertical segment states at its start
    /// (IFC; empty for LandXML, whose profile heights follow from its PVIs),
    /// in station order, zero-length segments included.
    pub heights: Vec<StatedHeight>,
    /// The start station of each item of the file's profile (an IFC
    /// segment, a LandXML PVI or curve) and where it is, in station order:
    /// errors in a vertical element name the item it starts in.
    pub vertical_sources: Sources,
    /// The same for the cant (an IFC segment, a LandXML CantStation).
    pub cant_sources: Sources,
}

/// What a reader found in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedFile {
    /// The schema or version the file declares (`IFC4X3_ADD2`, `LandXML 1.2`).
    pub schema: String,
    /// Its alignments, in file order.
    pub alignments: Vec<ImportedAlignment>,
}

/// How far a vertical or cant layout may run past the horizontal one and be
/// taken as ending with it [m]: files close their layouts at slightly
/// different stations.
const OVERHANG: f64 = 1e-3;

impl ImportedAlignment {
    /// An alignment called `name`, at `source`, with no element yet, at
    /// the origin, heading east: what a reader fills in.
    pub fn new(name: Option<String>, source: Source) -> Self {
        ImportedAlignment {
            name,
            source,
            horizontal: Vec::new(),
            horizontal_types: Vec::new(),
            vertical: Vec::new(),
            cant: Vec::new(),
            origin: [0.0; 3],
            heading: 0.0,
            cant_base: None,
            cant_pivot: None,
            starts: Vec::new(),
            end: None,
            notes: Vec::new(),
            heights: Vec::new(),
            vertical_sources: Vec::new(),
            cant_sources: Vec::new(),
        }
    }

    /// The first and last horizontal stations.
    pub fn stations(&self) -> (f64, f64) {
        match (self.horizontal.first(), self.horizontal.last()) {
            (Some(a), Some(b)) => (a.start, b.end),
            _ => (0.0, 0.0),
        }
    }

    /// The track input of this alignment, read from `path` and called
    /// `name`: stations along the horizontal projection and the cant
    /// following its shapes (SPEC section 6), `overrides` applied; a missing
    /// profile is flat and missing cant is zero, a profile or cant layout
    /// shorter than the horizontal one is continued at its end values, and
    /// one that runs past it is cut at its ends where its law allows that
    /// exactly. The closure of every segment start is computed with it.
    pub fn track_input(
        &self,
        path: &Path,
        name: &str,
        overrides: &SettingsOverride,
    ) -> Result<TrackInput, Error> {
        let at = |message: String| -> Error {
            InputError::new(
                path,
                self.source.line(),
                0,
                format!("alignment {}: {message}", self.label()),
            )
            .into()
        };
        if self.horizontal.is_empty() {
            return Err(at(
                "no horizontal segment of positive length: expected at least one".into(),
            ));
        }
        let mut settings = Settings {
            origin: self.origin,
            heading: self.heading,
            stationing: Stationing::Horizontal,
            bank_interpolation: BankInterpolation::Cant,
            ..Settings::default()
        };
        if let Some(b) = self.cant_base {
            settings.cant_base = b;
        }
        if let Some(p) = self.cant_pivot {
            settings.cant_pivot = p;
        }
        let settings = overrides.apply(settings);
        validate::check_settings(&settings).map_err(|(_, m)| at(m))?;
        let (first, last) = self.stations();
        let stationing = settings.stationing;
        let vertical = cover(
            &self.vertical,
            first,
            last,
            |e| law_theta(e, stationing),
            |e, a, b| Some(restrict_vertical(e, a, b, stationing)),
            "vertical",
        )
        .map_err(at)?;
        let cant = cover(
            &self.cant,
            first,
            last,
            |e| (e.law.start, e.law.end),
            restrict_cant,
            "cant",
        )
        .map_err(at)?;
        // A fill is a constant gradient, a constant cant.
        let vertical = elements(vertical, |v| VerticalLaw::Arc { start: v, end: v });
        let cant = elements(cant, |v| CantLaw {
            start: v,
            end: v,
            shape: Shape::Linear,
            polynomial: None,
        });
        // Where each element starts, for messages.
        let starts = [
            vertical.iter().map(|e| e.start).collect::<Vec<f64>>(),
            cant.iter().map(|e| e.start).collect(),
        ];
        let alignment = Alignment::new(
            self.horizontal.clone(),
            vertical,
            cant,
            settings.track_settings(),
        )
        .map_err(|e| self.alignment_error(path, &e, &starts))?;
        let alignment = match settings.placement {
            Placement::Integrated => alignment,
            Placement::Stated => {
                let heights = placed_heights(&self.heights, alignment.vertical());
                alignment
                    .with_stated(Stated {
                        starts: self.starts.iter().map(|s| (s.point, s.direction)).collect(),
                        end: self.end.map(|s| s.point),
                        heights,
                    })
                    .map_err(|e| at(e.to_string()))?
            }
        };
        validate::check_node_count(&alignment, settings.spacing).map_err(at)?;
        let mut input = TrackInput {
            name: name.to_string(),
            path: path.to_path_buf(),
            points_path: path.to_path_buf(),
            rows: Vec::new(),
            settings,
            alignment,
            closures: Vec::new(),
            profile_closures: Vec::new(),
            cant_closures: Vec::new(),
            notes: Vec::new(),
        };
        // Against the one integrated curve, whatever the placement: the track
        // misfit is what integration adds up, the segment misfit what stated
        // placement takes up.
        let integrated = crate::geometry::Track::integrated(&input.alignment);
        input.closures = self.closure(&integrated);
        input.profile_closures = self.profile_closure(&integrated);
        input.cant_closures = self.cant_closure();
        input.notes = self
            .notes
            .iter()
            .map(|(s, m)| (s.line(), format!("{}: {s}: {m}", self.label())))
            .collect();
        Ok(input)
    }

    /// An error of [`Alignment::new`] on this alignment's layouts, at the
    /// line of the file's item the element comes from, where known (else at
    /// the alignment's), naming it.
    fn alignment_error(&self, path: &Path, e: &AlignmentError, starts: &[Vec<f64>; 2]) -> Error {
        let (layout, index, what) = match e {
            AlignmentError::Value {
                layout,
                index,
                what,
            } => (*layout, *index, what.clone()),
            AlignmentError::Length { layout, index, .. }
            | AlignmentError::Gap { layout, index, .. } => (*layout, *index, e.to_string()),
            _ => {
                return InputError::new(
                    path,
                    self.source.line(),
                    0,
                    format!("alignment {}: {e}", self.label()),
                )
                .into()
            }
        };
        let (item, source) = match layout {
            Layout::Horizontal => (
                format!(
                    "horizontal segment {}{}",
                    index + 1,
                    self.horizontal_types
                        .get(index)
                        .map_or(String::new(), |t| format!(" {t}"))
                ),
                self.starts.get(index).map(|s| s.source),
            ),
            Layout::Vertical | Layout::Cant => {
                let (sources, starts) = if layout == Layout::Vertical {
                    (&self.vertical_sources, &starts[0])
                } else {
                    (&self.cant_sources, &starts[1])
                };
                let start = starts.get(index).copied().unwrap_or(f64::NAN);
                // The last item starting at or before the element: the one it comes from.
                let tol = 1e-9 * (1.0 + start.abs());
                let k = sources.partition_point(|(s, _)| *s <= start + tol);
                (
                    format!(
                        "the {} element from station {} m",
                        layout.name(),
                        crate::number::format_f64(start)
                    ),
                    k.checked_sub(1).map(|k| sources[k].1),
                )
            }
        };
        let (line, place) = match source {
            Some(s) => (s.line(), format!(" ({s})")),
            None => (self.source.line(), String::new()),
        };
        InputError::new(
            path,
            line,
            0,
            format!("alignment {}: {item}{place}: {what}", self.label()),
        )
        .into()
    }

    /// How messages name the alignment: `` `Name` (#12) `` or `#12`.
    pub fn label(&self) -> String {
        match &self.name {
            Some(n) => format!("`{n}` ({})", self.source),
            None => self.source.to_string(),
        }
    }
}

/// The stated heights of `heights` (closing segments left out) at the
/// start of the element of `vertical` each begins, where [`cover`] moved
/// that start by up to [`OVERHANG`] to meet the element before (UT_AWC_1
/// starts #116 at 61.67185 m, 10 µm before #114 ends).
fn placed_heights(heights: &[StatedHeight], vertical: &[Element<VerticalLaw>]) -> Vec<(f64, f64)> {
    let mut placed = heights
        .iter()
        .filter(|h| !h.closing)
        .map(|h| {
            let k = vertical.partition_point(|e| e.start < h.station);
            let near = [k.checked_sub(1), Some(k)]
                .into_iter()
                .flatten()
                .filter_map(|i| vertical.get(i))
                .map(|e| e.start)
                .filter(|s| (s - h.station).abs() <= OVERHANG)
                .min_by(|a, b| (a - h.station).abs().total_cmp(&(b - h.station).abs()));
            (near.unwrap_or(h.station), h.height)
        })
        .collect::<Vec<_>>();
    placed.sort_by(|a, b| a.0.total_cmp(&b.0));
    placed
}

/// A vertical element cut to `[a, b]`: every vertical law is linear in
/// something (θ or sin θ, tan θ, C_V), so its values at the cut ends give
/// the same curve on the shorter element, exactly.
fn restrict_vertical(
    e: &Element<VerticalLaw>,
    a: f64,
    b: f64,
    stationing: Stationing,
) -> Element<VerticalLaw> {
    let v = Vertical::new(e, stationing);
    let (sa, sb) = (v.at(a), v.at(b));
    let law = match e.law {
        VerticalLaw::Arc { .. } => VerticalLaw::Arc {
            start: sa.theta,
            end: sb.theta,
        },
        VerticalLaw::Parabola { .. } => VerticalLaw::Parabola {
            start: sa.theta.tan(),
            end: sb.theta.tan(),
        },
        VerticalLaw::Clothoid { .. } => VerticalLaw::Clothoid {
            start: sa.theta,
            c_v_start: sa.c_v,
            c_v_end: sb.c_v,
        },
    };
    Element {
        start: a,
        end: b,
        law,
    }
}

/// A cant element cut to `[a, b]`, where that keeps its curve exactly: a
/// linear ramp or a constant cant (a shaped ramp cut short is another shape).
fn restrict_cant(e: &Element<CantLaw>, a: f64, b: f64) -> Option<Element<CantLaw>> {
    let law = e.law;
    if law.polynomial.is_some() || (law.start != law.end && law.shape != Shape::Linear) {
        return None;
    }
    let at = |x: f64| law.start + (law.end - law.start) * (x - e.start) / e.length();
    Some(Element {
        start: a,
        end: b,
        law: CantLaw {
            start: at(a),
            end: at(b),
            shape: law.shape,
            polynomial: None,
        },
    })
}

/// θ at the start and end of a vertical element.
fn law_theta(e: &Element<VerticalLaw>, stationing: Stationing) -> (f64, f64) {
    let v = Vertical::new(e, stationing);
    (v.at(e.start).theta, v.at(e.end).theta)
}

/// An element of a layout, or a stretch filled with a constant value.
enum Piece<L> {
    Element(Element<L>),
    Fill { start: f64, end: f64, value: f64 },
}

/// The elements of `pieces`, each fill made an element of the constant law `fill(value)`.
fn elements<L>(pieces: Vec<Piece<L>>, fill: impl Fn(f64) -> L) -> Vec<Element<L>> {
    pieces
        .into_iter()
        .map(|piece| match piece {
            Piece::Element(e) => e,
            Piece::Fill { start, end, value } => Element {
                start,
                end,
                law: fill(value),
            },
        })
        .collect()
}

/// `list` made to cover `first..last` exactly: stretches before, between and
/// after its elements filled with the neighbouring end value (`ends` gives an
/// element's start and end values); an element running past `last` (or
/// starting before `first`) by more than [`OVERHANG`] is cut there by
/// `restrict` where its law allows it exactly, else an error; elements wholly
/// outside are left out.
fn cover<L: Copy>(
    list: &[Element<L>],
    first: f64,
    last: f64,
    ends: impl Fn(&Element<L>) -> (f64, f64),
    restrict: impl Fn(&Element<L>, f64, f64) -> Option<Element<L>>,
    layout: &str,
) -> Result<Vec<Piece<L>>, String> {
    let tol = OVERHANG.max(1e-12 * last.abs().max(first.abs()));
    let mut out = Vec::new();
    let mut at = first;
    let mut value = list.first().map_or(0.0, |e| ends(e).0);
    for e in list {
        if e.end <= first + tol || e.start >= last - tol {
            // Wholly outside the horizontal stations: nothing of it is on the track.
            continue;
        }
        let e = &if e.start < first - tol || e.end > last + tol {
            restrict(e, e.start.max(first), e.end.min(last)).ok_or_else(|| {
                format!(
                    "a {layout} element runs from {} m to {} m, past the horizontal stations ({first} m to {last} m), \
                     and its shape cannot be cut there exactly: expected the same stations",
                    e.start, e.end
                )
            })?
        } else {
            *e
        };
        if e.start < at - tol {
            return Err(format!(
                "a {layout} element starts at {} m, before the one before it ends ({at} m): expected elements one after another",
                e.start
            ));
        }
        if e.start > at + tol {
            out.push(Piece::Fill {
                start: at,
                end: e.start,
                value,
            });
            at = e.start;
        }
        let mut e = *e;
        // Within the tolerance, the element starts where the one before ends and stops at the last station.
        e.start = at;
        e.end = e.end.min(last);
        if e.end - e.start <= tol.min(1e-9) {
            continue;
        }
        value = ends(&e).1;
        at = e.end;
        out.push(Piece::Element(e));
    }
    if at < last - 1e-12 * last.abs().max(1.0) {
        out.push(Piece::Fill {
            start: at,
            end: last,
            value,
        });
    }
    Ok(out)
}

/// The alignment file formats trackprep reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// IFC 4.3, a STEP (ISO 10303-21) file.
    Ifc,
    /// LandXML 1.0–1.2.
    LandXml,
}

impl FileKind {
    /// The kind of `path` by its extension (`.ifc`; `.xml`, `.landxml`), if it is an alignment file.
    pub fn of(path: &Path) -> Option<FileKind> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "ifc" => Some(FileKind::Ifc),
            "xml" | "landxml" => Some(FileKind::LandXml),
            _ => None,
        }
    }
}

/// Reads the alignment file `path` of `kind`.
pub fn read_file(path: &Path, kind: FileKind) -> Result<ImportedFile, Error> {
    let text = crate::input::read_text(path)?;
    let file = match kind {
        FileKind::Ifc => ifc::read(path, &text)?,
        FileKind::LandXml => landxml::read(path, &text)?,
    };
    if file.alignments.is_empty() {
        return Err(InputError::new(
            path,
            0,
            0,
            "no alignment in the file: expected at least one",
        )
        .into());
    }
    Ok(file)
}

/// The output names of a file's alignments: `stem` for a single one, else
/// `stem.<name>` with the name made safe for file names, or `stem.<k>` (k
/// from 1, in file order) where a name is missing, unusable or repeated, or
/// is the `<k>` another alignment takes (a name `2` beside an unnamed second
/// alignment). The names are distinct whatever the alignments are called.
pub fn output_names(stem: &str, alignments: &[ImportedAlignment]) -> Vec<String> {
    if alignments.len() == 1 {
        return vec![stem.to_string()];
    }
    let safe: Vec<Option<String>> = alignments
        .iter()
        .map(|a| a.name.as_deref().map(safe_name).filter(|n| !n.is_empty()))
        .collect();
    let mut count: HashMap<&str, usize> = HashMap::new();
    for n in safe.iter().flatten() {
        *count.entry(n).or_default() += 1;
    }
    // The alignments that keep their name: at first those whose safe name is unique.
    let mut named: Vec<Option<&str>> = safe
        .iter()
        .map(|n| n.as_deref().filter(|n| count[n] == 1))
        .collect();
    let mut holder: HashMap<&str, usize> = named
        .iter()
        .enumerate()
        .filter_map(|(k, n)| Some(((*n)?, k)))
        .collect();
    // A kept name equal to the index of an alignment that takes its index
    // (its own index is no clash) gives up its name and takes its index too,
    // which can clash with another kept name in turn. Each alignment takes
    // its index at most once, so this ends, in linear time, with the most
    // names kept: distinct kept names, distinct indices, none equal to another.
    let mut numbered: Vec<usize> = (0..named.len()).filter(|&k| named[k].is_none()).collect();
    while let Some(k) = numbered.pop() {
        let index = (k + 1).to_string();
        if let Some(j) = holder.get(index.as_str()).copied().filter(|&j| j != k) {
            holder.remove(index.as_str());
            named[j] = None;
            numbered.push(j);
        }
    }
    named
        .iter()
        .enumerate()
        .map(|(k, name)| match name {
            Some(n) => format!("{stem}.{n}"),
            None => format!("{stem}.{}", k + 1),
        })
        .collect()
}

/// `name` with every character but letters, digits, `-` and `_` replaced by
/// `_`, runs of `_` merged and none at the ends (no dots: they would read as
/// the file's extension, or as `..`).
pub fn safe_name(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        let c = if c.is_alphanumeric() || c == '-' || c == '_' {
            c
        } else {
            '_'
        };
        if !(c == '_' && out.ends_with('_')) {
            out.push(c);
        }
    }
    out.trim_matches('_').chars().take(100).collect()
}

impl ImportedAlignment {
    /// Where each cant element starts against the end of the one before it
    /// (contiguous ones only): as [`Closure`]s whose `distance` and
    /// `local[0]` are the jump |Δe| of the cant [m] (each element keeps its
    /// stated values, so the jump stays in the track) and whose angles are 0.
    pub fn cant_closure(&self) -> Vec<Closure> {
        let source_at = |station: f64| {
            let k = self
                .cant_sources
                .partition_point(|(s, _)| *s <= station + 1e-9);
            k.checked_sub(1)
                .map_or(self.source, |k| self.cant_sources[k].1)
        };
        self.cant
            .windows(2)
            .enumerate()
            .filter(|(_, w)| (w[1].start - w[0].end).abs() <= OVERHANG)
            .map(|(k, w)| {
                let jump = (w[1].law.start - w[0].law.end).abs();
                Closure {
                    segment: k + 2,
                    station: w[1].start,
                    source: source_at(w[1].start),
                    distance: jump,
                    direction: 0.0,
                    local: [jump, 0.0],
                    is_end: false,
                    length: w[0].length(),
                }
            })
            .collect()
    }

    /// The closure of every stated height after the first, against `track`
    /// (built from this alignment, integrated): as [`Closure`]s whose
    /// `distance` is the height misfit [m] to the track and `direction` the
    /// stated gradient's angle minus the track's θ just before [rad], and
    /// `local` the same against the vertical segment before alone, laid
    /// out from its own stated start height.
    pub fn profile_closure(&self, track: &crate::geometry::Track) -> Vec<Closure> {
        let (first, last) = self.stations();
        let tol = 1e-9 * last.abs().max(first.abs()).max(1.0);
        let z = |station: f64| track.position_at(station)[2];
        // θ just before `station`: the left-hand limit of the segment ending there.
        let theta_before = |station: f64| {
            let segments = track.segments();
            let k = segments.partition_point(|s| s.station_start < station - tol);
            let seg = &segments[k.saturating_sub(1)];
            let t = (station - seg.station_start).clamp(0.0, seg.length());
            seg.state(t, crate::geometry::Limit::Left, track.settings().gravity)
                .theta
        };
        let on_track: Vec<&StatedHeight> = self
            .heights
            .iter()
            .filter(|h| h.station > first - tol && h.station < last + tol)
            .collect();
        on_track
            .windows(2)
            .enumerate()
            .filter(|(_, pair)| pair[1].station > pair[0].station + tol)
            .map(|(k, pair)| {
                let (before, stated) = (pair[0], pair[1]);
                let (za, zb) = (z(before.station), z(stated.station));
                let theta = theta_before(stated.station);
                let direction = stated.gradient.atan() - theta;
                Closure {
                    segment: k + 2,
                    station: stated.station,
                    source: stated.source,
                    distance: (stated.height - zb).abs(),
                    direction,
                    local: [(stated.height - (before.height + zb - za)).abs(), direction],
                    is_end: stated.closing,
                    length: stated.station - before.station,
                }
            })
            .collect()
    }

    /// The closure of every horizontal segment after the first, against `track` (built from this alignment).
    pub fn closure(&self, track: &crate::geometry::Track) -> Vec<Closure> {
        let turn = |d: f64| d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
        let plan = |station: f64| {
            let r = track.position_at(station);
            ([r[0], r[1]], track.state_at(station).psi)
        };
        // Each stated point with where the built track is at its station, once.
        let stated: Vec<(StatedStart, ([f64; 2], f64))> = self
            .starts
            .iter()
            .chain(&self.end)
            .map(|s| (*s, plan(s.station)))
            .collect();
        stated
            .windows(2)
            .enumerate()
            .map(|(k, pair)| {
                let ((before, (a, psi_a)), (stated, (r, psi))) = (pair[0], pair[1]);
                // The segment before, moved from where the track starts it to where the file does.
                let (dx, dy) = (r[0] - a[0], r[1] - a[1]);
                let (sin, cos) = (before.direction - psi_a).sin_cos();
                let laid = [
                    before.point[0] + cos * dx - sin * dy,
                    before.point[1] + sin * dx + cos * dy,
                ];
                let laid_direction = before.direction + (psi - psi_a);
                Closure {
                    segment: k + 2,
                    station: stated.station,
                    source: stated.source,
                    distance: (stated.point[0] - r[0]).hypot(stated.point[1] - r[1]),
                    direction: turn(stated.direction - psi),
                    local: [
                        (stated.point[0] - laid[0]).hypot(stated.point[1] - laid[1]),
                        turn(stated.direction - laid_direction),
                    ],
                    is_end: k + 2 > self.starts.len(),
                    length: stated.station - before.station,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alignment(name: Option<&str>) -> ImportedAlignment {
        ImportedAlignment::new(
            name.map(String::from),
            Source::Element { line: 1, column: 1 },
        )
    }

    #[test]
    fn output_names_are_safe_and_unique() {
        let a = alignment;
        assert_eq!(output_names("line", &[a(Some("Main"))]), ["line"]);
        let names = output_names(
            "line",
            &[
                a(Some("Track 1/up")),
                a(None),
                a(Some("x")),
                a(Some("x")),
                a(Some("../..")),
                a(Some("Gleis Ä")),
            ],
        );
        assert_eq!(
            names,
            [
                "line.Track_1_up",
                "line.2",
                "line.3",
                "line.4",
                "line.5",
                "line.Gleis_Ä"
            ]
        );
        let clash = output_names("line", &[a(Some("2")), a(None)]);
        assert_eq!(clash, ["line.1", "line.2"]);
        // Giving up "3" for the third alignment's index frees nothing: "2" then meets the second's.
        let chain = output_names("t", &[a(Some("2")), a(Some("3")), a(None), a(None)]);
        assert_eq!(chain, ["t.1", "t.2", "t.3", "t.4"]);
        // A name equal to its own index keeps it.
        let own = output_names("t", &[a(None), a(Some("2")), a(Some("x"))]);
        assert_eq!(own, ["t.1", "t.2", "t.x"]);
    }

    proptest::proptest! {
        /// Whatever the alignments are called (names drawn from a small
        /// alphabet of digits, so that they meet indices and each other
        /// often), every output name is distinct, and a name that is unique
        /// and no other alignment's index is kept.
        #[test]
        fn output_names_are_distinct_for_any_names(
            names in proptest::collection::vec(
                proptest::option::of("[0-9]{1,2}|[a ./]{0,2}"),
                2..12,
            )
        ) {
            let alignments: Vec<ImportedAlignment> =
                names.iter().map(|n| alignment(n.as_deref())).collect();
            let out = output_names("t", &alignments);
            proptest::prop_assert_eq!(out.len(), names.len());
            let distinct: std::collections::HashSet<&String> = out.iter().collect();
            proptest::prop_assert_eq!(distinct.len(), out.len(), "{:?} -> {:?}", names, out);
            for (k, n) in names.iter().enumerate() {
                let safe = n.as_deref().map(safe_name).filter(|s| !s.is_empty());
                let Some(safe) = safe else {
                    proptest::prop_assert_eq!(&out[k], &format!("t.{}", k + 1));
                    continue;
                };
                let repeated = names
                    .iter()
                    .filter(|m| m.as_deref().map(safe_name).as_deref() == Some(safe.as_str()))
                    .count()
                    > 1;
                let numeric = safe.parse::<usize>().ok();
                if !repeated && numeric.is_none_or(|i| i == k + 1 || i == 0 || i > names.len()) {
                    proptest::prop_assert_eq!(&out[k], &format!("t.{safe}"));
                }
            }
        }
    }

    fn cant(start: f64, end: f64, e0: f64, e1: f64) -> Element<CantLaw> {
        Element {
            start,
            end,
            law: CantLaw {
                start: e0,
                end: e1,
                shape: Shape::Linear,
                polynomial: None,
            },
        }
    }

    fn ends(e: &Element<CantLaw>) -> (f64, f64) {
        (e.law.start, e.law.end)
    }

    /// Two 100 m lines east from (1000, 2000), the second stated with a turn of `kink` rad,
    /// and the end stated at `end` (east of the second's start, in its direction).
    fn two_lines(kink: f64, end: Option<[f64; 2]>) -> ImportedAlignment {
        let line = |start: f64| Element {
            start,
            end: start + 100.0,
            law: HorizontalLaw::Shaped {
                start: 0.0,
                end: 0.0,
                shape: Shape::Linear,
                h: 0.0,
            },
        };
        let stated = |station, point, direction, line| StatedStart {
            station,
            point,
            direction,
            source: Source::Element { line, column: 1 },
        };
        ImportedAlignment {
            horizontal: vec![line(0.0), line(100.0)],
            horizontal_types: vec!["Line".into(), "Line".into()],
            origin: [1000.0, 2000.0, 0.0],
            starts: vec![
                stated(0.0, [1000.0, 2000.0], 0.0, 3),
                stated(100.0, [1100.0, 2000.0], kink, 4),
            ],
            end: end.map(|p| stated(200.0, p, kink, 4)),
            ..alignment(Some("A"))
        }
    }

    fn closures_of(a: &ImportedAlignment) -> Vec<Closure> {
        let track = a
            .track_input(Path::new("a.xml"), "a", &Default::default())
            .unwrap()
            .integrated_track();
        a.closure(&track)
    }

    #[test]
    fn a_stated_end_is_checked_against_the_last_segment_laid_from_its_own_start() {
        // The second line is stated turned 1e-3 rad; its end, 100 m along that direction,
        // closes on it (local misfit 0) but lies 0.1 m off the built track, which
        // carries the turn (cumulative misfit).
        let kink: f64 = 1e-3;
        let end = [1100.0 + 100.0 * kink.cos(), 2000.0 + 100.0 * kink.sin()];
        let c = closures_of(&two_lines(kink, Some(end)));
        assert_eq!(c.len(), 2);
        assert!(!c[0].is_end && c[1].is_end && c[1].segment == 3);
        assert!(c[0].local[0] < 1e-9 && (c[0].local[1] - kink).abs() < 1e-15);
        assert!(
            c[1].local[0] < 1e-9 && c[1].local[1].abs() < 1e-15,
            "{:?}",
            c[1]
        );
        assert!((c[1].distance - 0.1).abs() < 1e-6 && (c[1].direction - kink).abs() < 1e-15);
        let (text, warnings) = closure_report("A", &c, 1e-3, 1e-6, Placement::Integrated);
        assert!(text.contains("2 stated points"), "{text}");
        // One warning, at the kink; the end closes on its own segment.
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0]
                .text
                .contains("segment 2 (line 4, station 100 m)"),
            "{}",
            warnings[0]
        );
        // An end stated 5 cm short of the second line's end is named as the end.
        let c = closures_of(&two_lines(0.0, Some([1199.95, 2000.0])));
        let (_, warnings) = closure_report("A", &c, 1e-3, 1e-6, Placement::Integrated);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0]
                .text
                .contains("the end the file states (line 4, station 200 m) lies 0.05000 m"),
            "{}",
            warnings[0]
        );
        // Small misfits that add up only warn as a sum.
        let small: f64 = 5e-7;
        let c = closures_of(&two_lines(
            small,
            Some([1100.0 + 100.0 * small.cos(), 2000.0 + 100.0 * small.sin()]),
        ));
        let (_, warnings) = closure_report("A", &c, 1e-3, 1e-6, Placement::Integrated);
        assert!(warnings.is_empty(), "{warnings:?}");
        let (_, warnings) = closure_report("A", &c, 1e-5, 1e-6, Placement::Integrated);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0]
                .text
                .contains("the small misfits of the segments before add up"),
            "{}",
            warnings[0]
        );
    }

    #[test]
    fn gaps_are_filled_with_the_neighbouring_values_and_elements_keep_their_stations() {
        let list = [cant(10.0, 20.0, 0.0, 0.1), cant(30.0, 40.0, 0.1, 0.0)];
        let pieces = cover(&list, 0.0, 50.0, ends, restrict_cant, "cant").unwrap();
        let got: Vec<(f64, f64, Option<f64>)> = pieces
            .iter()
            .map(|p| match p {
                Piece::Element(e) => (e.start, e.end, None),
                Piece::Fill { start, end, value } => (*start, *end, Some(*value)),
            })
            .collect();
        assert_eq!(
            got,
            [
                (0.0, 10.0, Some(0.0)),
                (10.0, 20.0, None),
                (20.0, 30.0, Some(0.1)),
                (30.0, 40.0, None),
                (40.0, 50.0, Some(0.0)),
            ]
        );
    }

    #[test]
    fn an_overhang_is_cut_exactly_where_the_law_allows_it() {
        // A linear ramp past the last station is cut there, on the same line.
        let long = [cant(0.0, 60.0, 0.0, 0.12)];
        let pieces = cover(&long, 0.0, 50.0, ends, restrict_cant, "cant").unwrap();
        match &pieces[..] {
            [Piece::Element(e)] => {
                assert_eq!((e.start, e.end), (0.0, 50.0));
                assert!((e.law.end - 0.1).abs() < 1e-15, "{}", e.law.end);
            }
            _ => panic!("one element expected"),
        }
        // A shaped ramp cut short would be another shape: refused.
        let mut bloss = long;
        bloss[0].law.shape = Shape::Bloss;
        let e = cover(&bloss, 0.0, 50.0, ends, restrict_cant, "cant");
        assert!(e.is_err_and(|m| m.contains("cannot be cut there exactly")));
        // A vertical arc cut at both ends keeps its curve: θ at the cut ends.
        let arc = Element {
            start: -10.0,
            end: 110.0,
            law: VerticalLaw::Arc {
                start: -0.012,
                end: 0.012,
            },
        };
        let cut = restrict_vertical(&arc, 0.0, 100.0, Stationing::Horizontal);
        let (whole, part) = (
            Vertical::new(&arc, Stationing::Horizontal),
            Vertical::new(&cut, Stationing::Horizontal),
        );
        for u in [0.0, 37.5, 100.0] {
            assert!((whole.at(u).theta - part.at(u).theta).abs() < 1e-15);
        }
    }
}
