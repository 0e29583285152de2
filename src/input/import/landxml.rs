//! LandXML 1.2 (also 1.1 and 1.0) alignments read into the track model
//! (SPEC section 6), InfraModel files (LandXML 1.2 with extensions) included.
//!
//! Each `Alignments/Alignment` becomes an [`ImportedAlignment`]: its
//! `CoordGeom` (Line, Curve, Spiral) the horizontal elements, its first
//! `Profile/ProfAlign` (PVI, ParaCurve, UnsymParaCurve, CircCurve) the
//! vertical ones and its `Cant` stations the cant. Points are written
//! "northing easting", so x = easting and y = northing; directions are
//! azimuths from north, clockwise (ψ = π/2 − azimuth).

use super::{ImportedAlignment, ImportedFile, Source, Sources, StatedStart};
use crate::error::{Error, InputError};
use crate::geometry::alignment::{
    CantLaw, CantPivot, Element, HorizontalLaw, Stationing, VerticalLaw,
};
use crate::geometry::laws::Vertical;
use crate::geometry::shape::Shape;
use crate::input::LineIndex;
use roxmltree::{Document, Node};
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// The LandXML versions whose alignment elements this reader knows.
const VERSIONS: [&str; 3] = ["1.2", "1.1", "1.0"];

/// Metres per international foot and per US survey foot.
const FOOT: f64 = 0.3048;
const US_SURVEY_FOOT: f64 = 1200.0 / 3937.0;

/// How a file writes angles or directions.
#[derive(Debug, Clone, Copy)]
enum AngleUnit {
    /// Radians per unit.
    Factor(f64),
    /// `decimal dd.mm.ss`: degrees, then two digits of minutes and the seconds.
    Dms,
}

/// The file's units, as factors to m and rad.
#[derive(Debug, Clone, Copy)]
struct Units {
    /// Metres per linear unit (lengths, stations, coordinates, gauge).
    linear: f64,
    /// Metres per elevation unit.
    elevation: f64,
    /// Angles (Curve delta and the like).
    angular: AngleUnit,
    /// Directions (azimuths).
    direction: AngleUnit,
    /// Metres per unit of `appliedCant`.
    cant: f64,
}

/// Reads a LandXML file's alignments; `path` names the file in errors.
///
/// Errors name the element (line and column of its start tag) and what was
/// expected; nothing on any input panics.
pub fn read(path: &Path, text: &str) -> Result<ImportedFile, Error> {
    // A byte-order mark is common in files written on Windows (InfraModel).
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        InputError::new(
            path,
            u64::from(p.row),
            u64::from(p.col),
            format!("not well-formed XML ({e}): expected a LandXML file"),
        )
    })?;
    let r = Reader {
        path,
        lines: LineIndex::new(text),
        notes: Default::default(),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "LandXML" {
        return Err(r.err(
            root,
            format!(
                "the root element is <{}>: expected <LandXML> (a LandXML 1.2 file)",
                root.tag_name().name()
            ),
        ));
    }
    let version = root.attribute("version").unwrap_or("").trim();
    if !VERSIONS.contains(&version) {
        return Err(r.err(
            root,
            format!("LandXML version `{version}`: expected 1.2, 1.1 or 1.0"),
        ));
    }
    let units = r.units(root)?;
    let points = r.cg_points(root);
    let mut alignments = Vec::new();
    for group in children(root, "Alignments") {
        for node in children(group, "Alignment") {
            alignments.push(r.alignment(node, &units, &points)?);
        }
    }
    Ok(ImportedFile {
        schema: format!("LandXML {version}"),
        alignments,
    })
}

/// The element children of `node` called `name` (namespaces ignored: InfraModel uses its own).
fn children<'a, 'i>(node: Node<'a, 'i>, name: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The first element child called `name`.
fn child<'a, 'i>(node: Node<'a, 'i>, name: &'static str) -> Option<Node<'a, 'i>> {
    children(node, name).next()
}

/// `a` wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// Direction ψ of the vector `a` → `b` (x east, y north).
fn direction(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[1] - a[1]).atan2(b[0] - a[0])
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// Rotation sense of a Curve, Spiral or CantStation: +1 for `ccw` (left), −1 for `cw`.
type Sense = f64;

/// A horizontal element as read, before stations are laid.
struct Horizontal {
    length: f64,
    law: HorizontalLaw,
    kind: String,
    start: [f64; 2],
    direction: f64,
    /// The End point and the direction there, as the file states or implies them.
    end: Option<([f64; 2], f64)>,
    source: Source,
}

/// A profile point: PVI, ParaCurve, UnsymParaCurve or CircCurve.
struct ProfilePoint<'a, 'i> {
    node: Node<'a, 'i>,
    station: f64,
    elevation: f64,
}

struct Reader<'a, 'i> {
    path: &'a Path,
    /// Lines of the document's text, to locate elements: roxmltree's own
    /// look-up counts from the start of the text each time, which made
    /// reading quadratic in the number of elements.
    lines: LineIndex<'i>,
    /// What the alignment being read contradicts itself in, and which
    /// reading is built (taken by [`ImportedAlignment::notes`]).
    notes: std::cell::RefCell<Vec<(Source, String)>>,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn source(&self, node: Node) -> Source {
        let (line, column) = self.lines.locate(node.range().start);
        Source::Element { line, column }
    }

    /// An input error at `node`'s start tag.
    fn err(&self, node: Node, message: String) -> Error {
        let (line, column) = self.lines.locate(node.range().start);
        InputError::new(self.path, line, column, message).into()
    }

    fn required<'n>(&self, node: Node<'n, 'i>, attr: &str) -> Result<&'n str, Error> {
        node.attribute(attr).ok_or_else(|| {
            self.err(
                node,
                format!(
                    "<{}> has no `{attr}` attribute: expected one",
                    node.tag_name().name()
                ),
            )
        })
    }

    /// A finite number in `text`, the value of `what` of `node`.
    fn number(&self, node: Node, what: &str, text: &str) -> Result<f64, Error> {
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(
                node,
                format!(
                    "<{}> {what} is `{}`: expected a number",
                    node.tag_name().name(),
                    text.trim()
                ),
            )),
        }
    }

    fn attr_number(&self, node: Node, attr: &str) -> Result<Option<f64>, Error> {
        node.attribute(attr)
            .map(|t| self.number(node, &format!("attribute `{attr}`"), t))
            .transpose()
    }

    /// A length attribute in the linear unit, in metres, ≥ 0.
    fn attr_length(&self, node: Node, attr: &str, units: &Units) -> Result<Option<f64>, Error> {
        match self.attr_number(node, attr)? {
            Some(v) if v < 0.0 => Err(self.err(
                node,
                format!(
                    "<{}> `{attr}` is {v}: expected a length ≥ 0",
                    node.tag_name().name()
                ),
            )),
            v => Ok(v.map(|v| v * units.linear)),
        }
    }

    /// An angle or direction attribute in radians.
    fn attr_angle(&self, node: Node, attr: &str, unit: AngleUnit) -> Result<Option<f64>, Error> {
        let Some(text) = node.attribute(attr) else {
            return Ok(None);
        };
        let v = self.number(node, &format!("attribute `{attr}`"), text)?;
        Ok(Some(match unit {
            AngleUnit::Factor(f) => v * f,
            AngleUnit::Dms => {
                if let Some((minutes, seconds)) = dms_parts(text.trim(), v) {
                    if minutes >= 60.0 || seconds >= 60.0 {
                        return Err(self.err(
                            node,
                            format!(
                                "<{}> `{attr}` is {} in decimal dd.mm.ss: {} minutes and {} seconds: expected minutes and seconds below 60",
                                node.tag_name().name(),
                                text.trim(),
                                crate::number::format_f64(minutes),
                                crate::number::format_f64(seconds)
                            ),
                        ));
                    }
                }
                // dd.mmss…: the digits after the point are minutes (2) then seconds.
                let a = v.abs();
                let deg = a.trunc();
                let rest = (a - deg) * 100.0;
                let min = rest.trunc();
                let sec = (rest - min) * 100.0;
                v.signum() * (deg + min / 60.0 + sec / 3600.0).to_radians()
            }
        }))
    }

    /// A direction attribute (azimuth) as ψ, counter-clockwise from east.
    fn attr_direction(&self, node: Node, attr: &str, units: &Units) -> Result<Option<f64>, Error> {
        Ok(self
            .attr_angle(node, attr, units.direction)?
            .map(|az| wrap(FRAC_PI_2 - az)))
    }

    /// `rot` of a Curve or Spiral, `curvature` of a CantStation.
    fn sense(&self, node: Node, attr: &str) -> Result<Sense, Error> {
        match self.required(node, attr)?.trim() {
            "ccw" => Ok(1.0),
            "cw" => Ok(-1.0),
            other => Err(self.err(
                node,
                format!(
                    "<{}> `{attr}` is `{other}`: expected cw or ccw",
                    node.tag_name().name()
                ),
            )),
        }
    }

    /// The `Units/Metric` or `Units/Imperial` of the file.
    fn units(&self, root: Node) -> Result<Units, Error> {
        let Some(units) = child(root, "Units") else {
            return Err(self.err(
                root,
                "no <Units>: expected Units/Metric or Units/Imperial".into(),
            ));
        };
        let (node, imperial) = match (child(units, "Metric"), child(units, "Imperial")) {
            (Some(m), _) => (m, false),
            (None, Some(i)) => (i, true),
            (None, None) => {
                return Err(self.err(
                    units,
                    "<Units> has neither <Metric> nor <Imperial>: expected one".into(),
                ))
            }
        };
        let length = |attr: &str, default: Option<&str>| -> Result<f64, Error> {
            let text = match node.attribute(attr).or(default) {
                Some(t) => t,
                None => self.required(node, attr)?,
            };
            Ok(match text.trim() {
                "meter" => 1.0,
                "millimeter" => 1e-3,
                "centimeter" => 1e-2,
                "kilometer" => 1e3,
                "foot" => FOOT,
                "USSurveyFoot" => US_SURVEY_FOOT,
                "inch" => FOOT / 12.0,
                "mile" => 5280.0 * FOOT,
                other => {
                    return Err(self.err(
                        node,
                        format!(
                            "unknown {attr} `{other}`: expected meter, millimeter, centimeter, kilometer, foot, USSurveyFoot, inch or mile"
                        ),
                    ))
                }
            })
        };
        let angle = |attr: &str| -> Result<AngleUnit, Error> {
            // The schema's default for both angular units is radians.
            Ok(match node.attribute(attr).unwrap_or("radians").trim() {
                "radians" => AngleUnit::Factor(1.0),
                "decimal degrees" => AngleUnit::Factor(PI / 180.0),
                "grads" => AngleUnit::Factor(PI / 200.0),
                "decimal dd.mm.ss" => AngleUnit::Dms,
                other => {
                    return Err(self.err(
                        node,
                        format!(
                            "unknown {attr} `{other}`: expected radians, decimal degrees, grads or decimal dd.mm.ss"
                        ),
                    ))
                }
            })
        };
        let linear = length("linearUnit", None)?;
        let elevation = length("elevationUnit", node.attribute("linearUnit"))?;
        // The schema gives appliedCant in mm or inches; InfraModel writes it in
        // the linear unit (metres), which its namespace tells.
        let infra_model = root
            .tag_name()
            .namespace()
            .is_some_and(|n| n.to_ascii_lowercase().contains("inframodel"));
        let cant = if infra_model {
            linear
        } else if imperial {
            FOOT / 12.0
        } else {
            1e-3
        };
        Ok(Units {
            linear,
            elevation,
            angular: angle("angularUnit")?,
            direction: angle("directionUnit")?,
            cant,
        })
    }

    /// The named points of `CgPoints`, for `pntRef`.
    fn cg_points(&self, root: Node<'a, 'i>) -> HashMap<&'a str, Node<'a, 'i>> {
        let mut map = HashMap::new();
        for group in root
            .descendants()
            .filter(|n| n.is_element() && n.tag_name().name() == "CgPoints")
        {
            for p in children(group, "CgPoint") {
                if let Some(name) = p.attribute("name") {
                    map.entry(name).or_insert(p);
                }
            }
        }
        map
    }

    /// The point (x east, y north) [m] of child `name` of `node` ("N E [z]" text or pntRef).
    fn point(
        &self,
        node: Node,
        name: &'static str,
        units: &Units,
        points: &HashMap<&str, Node>,
    ) -> Result<[f64; 2], Error> {
        let Some(p) = child(node, name) else {
            return Err(self.err(
                node,
                format!(
                    "<{}> has no <{name}>: expected its point as \"northing easting\"",
                    node.tag_name().name()
                ),
            ));
        };
        let holder = match p.attribute("pntRef") {
            Some(r) => *points.get(r).ok_or_else(|| {
                self.err(
                    p,
                    format!(
                        "<{name}> pntRef `{r}` names no CgPoint: expected a CgPoint of that name"
                    ),
                )
            })?,
            None => p,
        };
        let text = holder.text().unwrap_or("");
        let items: Vec<&str> = text.split_whitespace().take(4).collect();
        let (&[n, e] | &[n, e, _]) = &items[..] else {
            return Err(self.err(
                holder,
                format!(
                    "<{}> is `{}`: expected \"northing easting [elevation]\", two or three numbers",
                    holder.tag_name().name(),
                    crate::error::excerpt(text.trim())
                ),
            ));
        };
        let n = self.number(holder, "northing", n)?;
        let e = self.number(holder, "easting", e)?;
        if let Some(z) = items.get(2) {
            self.number(holder, "elevation", z)?;
        }
        Ok([e * units.linear, n * units.linear])
    }

    fn alignment(
        &self,
        node: Node<'a, 'i>,
        units: &Units,
        points: &HashMap<&str, Node>,
    ) -> Result<ImportedAlignment, Error> {
        let name = node
            .attribute("name")
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .map(String::from);
        let sta_start = self.attr_number(node, "staStart")?.unwrap_or(0.0) * units.linear;
        let mut pieces = Vec::new();
        for geom in children(node, "CoordGeom") {
            for e in geom.children().filter(|c| c.is_element()) {
                match e.tag_name().name() {
                    "Line" => pieces.push(self.line(e, units, points)?),
                    "Curve" => pieces.push(self.curve(e, units, points)?),
                    "Spiral" => pieces.push(self.spiral(e, units, points)?),
                    "Feature" => {}
                    other => {
                        return Err(self.err(
                            e,
                            format!("<{other}> in CoordGeom is not supported: expected Line, Curve or Spiral"),
                        ))
                    }
                }
            }
        }
        let mut horizontal = Vec::new();
        let mut horizontal_types = Vec::new();
        let mut starts = Vec::new();
        let mut station = sta_start;
        let mut stated_end = None;
        for p in &pieces {
            if p.length == 0.0 {
                continue;
            }
            starts.push(StatedStart {
                station,
                point: p.start,
                direction: p.direction,
                source: p.source,
            });
            let end = station + p.length;
            horizontal.push(Element {
                start: station,
                end,
                law: p.law,
            });
            horizontal_types.push(p.kind.clone());
            stated_end = p.end.map(|(point, direction)| StatedStart {
                station: end,
                point,
                direction,
                source: p.source,
            });
            station = end;
        }
        let first = horizontal.first().map_or(sta_start, |e| e.start);
        let last = horizontal.last().map_or(first, |e| e.end);
        let (vertical, z0, vertical_sources) =
            match child(node, "Profile").and_then(|p| child(p, "ProfAlign")) {
                Some(prof) => self.profile(prof, units, first)?,
                None => (Vec::new(), 0.0, Vec::new()),
            };
        let (cant, cant_base, cant_pivot, cant_sources) = self.cant(node, units, first, last)?;
        let vertical = fit_vertical(vertical, first, last);
        let cant = fit_cant(cant, first, last);
        let (origin, heading) = match starts.first() {
            Some(s) => ([s.point[0], s.point[1], z0], s.direction),
            None => ([0.0, 0.0, z0], 0.0),
        };
        Ok(ImportedAlignment {
            name,
            source: self.source(node),
            horizontal,
            horizontal_types,
            vertical,
            cant,
            origin,
            heading,
            cant_base,
            cant_pivot,
            starts,
            end: stated_end,
            notes: self.notes.take(),
            // The profile's heights follow from its PVIs: nothing to place.
            heights: Vec::new(),
            vertical_sources,
            cant_sources,
        })
    }

    fn line(
        &self,
        e: Node,
        units: &Units,
        points: &HashMap<&str, Node>,
    ) -> Result<Horizontal, Error> {
        let start = self.point(e, "Start", units, points)?;
        let end = self.point(e, "End", units, points)?;
        let length = self
            .attr_length(e, "length", units)?
            .unwrap_or(distance(start, end));
        let (direction, kind) = match self.attr_direction(e, "dir", units)? {
            Some(d) => (d, "Line".to_string()),
            None if distance(start, end) > 0.0 => (
                direction(start, end),
                "Line (no dir: direction from Start to End)".to_string(),
            ),
            None => {
                return Err(self.err(
                    e,
                    "<Line> has no `dir` and its Start is its End: expected a direction".into(),
                ))
            }
        };
        Ok(Horizontal {
            length,
            law: HorizontalLaw::Shaped {
                start: 0.0,
                end: 0.0,
                shape: Shape::Linear,
                h: 0.0,
            },
            kind,
            start,
            direction,
            end: Some((end, direction)),
            source: self.source(e),
        })
    }

    fn curve(
        &self,
        e: Node,
        units: &Units,
        points: &HashMap<&str, Node>,
    ) -> Result<Horizontal, Error> {
        let sense = self.sense(e, "rot")?;
        let start = self.point(e, "Start", units, points)?;
        let center = self.point(e, "Center", units, points)?;
        let radius = match self.attr_length(e, "radius", units)? {
            Some(r) => r,
            None => distance(start, center),
        };
        if radius <= 0.0 {
            return Err(self.err(e, "<Curve> has radius 0: expected a radius > 0".into()));
        }
        let radial = direction(center, start);
        let delta = self.attr_angle(e, "delta", units.angular)?;
        let length = match (self.attr_length(e, "length", units)?, delta) {
            (Some(l), _) => l,
            (None, Some(d)) => d.abs() * radius,
            (None, None) => {
                // The angle swept from Start to End about Center in the sense of rot.
                let end = self.point(e, "End", units, points)?;
                let sweep = (sense * (direction(center, end) - radial)).rem_euclid(2.0 * PI);
                sweep * radius
            }
        };
        let (direction, kind) = match self.attr_direction(e, "dirStart", units)? {
            Some(d) => (d, "Curve".to_string()),
            None => (
                wrap(radial + sense * FRAC_PI_2),
                "Curve (no dirStart: direction from Start, Center and rot)".to_string(),
            ),
        };
        let c = sense / radius;
        let end = match self.point(e, "End", units, points).ok() {
            Some(end) => Some((
                end,
                match self.attr_direction(e, "dirEnd", units)? {
                    Some(d) => d,
                    None => wrap(self::direction(center, end) + sense * FRAC_PI_2),
                },
            )),
            None => None,
        };
        Ok(Horizontal {
            length,
            law: HorizontalLaw::Shaped {
                start: c,
                end: c,
                shape: Shape::Linear,
                h: 0.0,
            },
            kind,
            start,
            direction,
            end,
            source: self.source(e),
        })
    }

    /// A spiral radius as a curvature magnitude [1/m]: INF is 0.
    fn inverse_radius(&self, e: Node, attr: &str, units: &Units) -> Result<f64, Error> {
        let text = self.required(e, attr)?.trim();
        if matches!(text, "INF" | "-INF") {
            return Ok(0.0);
        }
        let r = self.number(e, &format!("attribute `{attr}`"), text)?.abs() * units.linear;
        if r == 0.0 {
            return Err(self.err(
                e,
                format!("<Spiral> `{attr}` is 0: expected a radius > 0 or INF"),
            ));
        }
        Ok(1.0 / r)
    }

    fn spiral(
        &self,
        e: Node,
        units: &Units,
        points: &HashMap<&str, Node>,
    ) -> Result<Horizontal, Error> {
        let Some(length) = self.attr_length(e, "length", units)? else {
            return Err(self.err(e, "<Spiral> has no `length` attribute: expected one".into()));
        };
        let sense = self.sense(e, "rot")?;
        let c0 = sense * self.inverse_radius(e, "radiusStart", units)?;
        let c1 = sense * self.inverse_radius(e, "radiusEnd", units)?;
        let spi_type = self.required(e, "spiType")?.trim();
        let law = match spi_type {
            "cubicParabola" => {
                if (c0 == 0.0) == (c1 == 0.0) {
                    return Err(self.err(
                        e,
                        "<Spiral> cubicParabola between these radii: trackprep's cubic parabola runs between a tangent (radius INF) and a curve".into(),
                    ));
                }
                HorizontalLaw::Cubic {
                    start: c0,
                    end: c1,
                    coefficient: None,
                    extent: None,
                }
            }
            "biquadraticParabola" => {
                if (c0 == 0.0) == (c1 == 0.0) {
                    return Err(self.err(
                        e,
                        "<Spiral> biquadraticParabola between these radii: it runs between a tangent (radius INF) and a curve".into(),
                    ));
                }
                HorizontalLaw::BiquadraticParabola { start: c0, end: c1 }
            }
            other => {
                let shape = match other {
                    "clothoid" => Shape::Linear,
                    "bloss" => Shape::Bloss,
                    "cosine" => Shape::Cosine,
                    "sinusoid" => Shape::Sine,
                    "biquadratic" => Shape::Helmert,
                    // The Wiener Bogen; LandXML gives no centre-of-gravity height, so h = 0.
                    "weinerBogen" => Shape::Viennese,
                    _ => return Err(self.err(e, unsupported_spiral(other))),
                };
                HorizontalLaw::Shaped {
                    start: c0,
                    end: c1,
                    shape,
                    h: 0.0,
                }
            }
        };
        let start = self.point(e, "Start", units, points)?;
        let mut kind = format!("Spiral {spi_type}");
        if spi_type == "weinerBogen" {
            kind.push_str(" (h = 0: no cant coupling)");
        }
        let direction = match self.attr_direction(e, "dirStart", units)? {
            Some(d) => d,
            None => {
                let pi = self.point(e, "PI", units, points)?;
                if distance(start, pi) == 0.0 {
                    return Err(self.err(
                        e,
                        "<Spiral> has no `dirStart` and its PI is its Start: expected a direction"
                            .into(),
                    ));
                }
                kind.push_str(" (no dirStart: direction from Start to PI)");
                direction(start, pi)
            }
        };
        let end = match self.point(e, "End", units, points).ok() {
            Some(end) => match self.attr_direction(e, "dirEnd", units)? {
                Some(d) => Some((end, d)),
                None => self
                    .point(e, "PI", units, points)
                    .ok()
                    .filter(|pi| distance(*pi, end) > 0.0)
                    .map(|pi| (end, self::direction(pi, end))),
            },
            None => None,
        };
        Ok(Horizontal {
            length,
            law,
            kind,
            start,
            direction,
            end,
            source: self.source(e),
        })
    }

    /// The vertical elements of `prof` and the elevation at station `first` [m].
    fn profile(
        &self,
        prof: Node<'a, 'i>,
        units: &Units,
        first: f64,
    ) -> Result<(Vec<Element<VerticalLaw>>, f64, Sources), Error> {
        let mut pts: Vec<ProfilePoint> = Vec::new();
        for n in prof.children().filter(|c| c.is_element()) {
            if !matches!(
                n.tag_name().name(),
                "PVI" | "ParaCurve" | "UnsymParaCurve" | "CircCurve"
            ) {
                continue;
            }
            let text = n.text().unwrap_or("");
            let items: Vec<&str> = text.split_whitespace().take(3).collect();
            let &[s, z] = &items[..] else {
                return Err(self.err(
                    n,
                    format!(
                        "<{}> is `{}`: expected \"station elevation\", two numbers",
                        n.tag_name().name(),
                        crate::error::excerpt(text.trim())
                    ),
                ));
            };
            let station = self.number(n, "station", s)? * units.linear;
            let elevation = self.number(n, "elevation", z)? * units.elevation;
            if let Some(prev) = pts.last() {
                if station <= prev.station {
                    return Err(self.err(
                        n,
                        format!(
                            "<{}> at station {station} m after one at {} m: expected increasing stations",
                            n.tag_name().name(),
                            prev.station
                        ),
                    ));
                }
            }
            pts.push(ProfilePoint {
                node: n,
                station,
                elevation,
            });
        }
        if pts.len() < 2 {
            return Err(self.err(
                prof,
                format!("<ProfAlign> has {} PVI: expected at least two", pts.len()),
            ));
        }
        let grade = |i: usize| {
            (pts[i + 1].elevation - pts[i].elevation) / (pts[i + 1].station - pts[i].station)
        };
        // Each curve as (start, end, laws in order); straight grades fill between.
        let mut out: Vec<Element<VerticalLaw>> = Vec::new();
        // Where each element of `out` comes from: its curve, or the point its grade starts at.
        let mut sources: Vec<(f64, Source)> = Vec::new();
        let mut at = pts[0].station;
        for i in 0..pts.len() {
            let p = &pts[i];
            let name = p.node.tag_name().name();
            if name == "PVI" {
                continue;
            }
            if i == 0 || i + 1 == pts.len() {
                return Err(self.err(
                    p.node,
                    format!("<{name}> is the first or last point of the profile: expected a PVI there, curves between grades"),
                ));
            }
            let (g0, g1) = (grade(i - 1), grade(i));
            let curve: Vec<Element<VerticalLaw>> = match name {
                "ParaCurve" => {
                    let l = self.vertical_length(p.node, "length", units)?;
                    vec![Element {
                        start: p.station - l / 2.0,
                        end: p.station + l / 2.0,
                        law: VerticalLaw::Parabola { start: g0, end: g1 },
                    }]
                }
                "UnsymParaCurve" => {
                    let l_in = self.vertical_length(p.node, "lengthIn", units)?;
                    let l_out = self.vertical_length(p.node, "lengthOut", units)?;
                    // Two parabolas meeting below the PVI with a common grade, which
                    // makes their elevations agree there.
                    let gm = (l_in * g0 + l_out * g1) / (l_in + l_out);
                    vec![
                        Element {
                            start: p.station - l_in,
                            end: p.station,
                            law: VerticalLaw::Parabola { start: g0, end: gm },
                        },
                        Element {
                            start: p.station,
                            end: p.station + l_out,
                            law: VerticalLaw::Parabola { start: gm, end: g1 },
                        },
                    ]
                }
                _ => self.circ_curve(p.node, p.station, g0, g1, units)?,
            };
            let curve: Vec<_> = curve.into_iter().filter(|e| e.end > e.start).collect();
            let (Some(c0), Some(c1)) = (curve.first(), curve.last()) else {
                continue;
            };
            let (cs, ce) = (c0.start, c1.end);
            let tol = 1e-6 * cs.abs().max(1.0);
            if cs < at - tol || ce > pts[i + 1].station + tol {
                return Err(self.err(
                    p.node,
                    format!(
                        "<{name}> runs from station {cs:.6} m to {ce:.6} m, past the curve or PVI before or after it: expected vertical curves that do not overlap"
                    ),
                ));
            }
            if cs > at {
                let t = g0.atan();
                sources.push((at, self.source(pts[i - 1].node)));
                out.push(Element {
                    start: at,
                    end: cs,
                    law: VerticalLaw::Arc { start: t, end: t },
                });
            }
            sources.push((cs, self.source(p.node)));
            out.extend(curve);
            at = ce.max(at);
        }
        let last = pts[pts.len() - 1].station;
        if last > at {
            let t = grade(pts.len() - 2).atan();
            sources.push((at, self.source(pts[pts.len() - 2].node)));
            out.push(Element {
                start: at,
                end: last,
                law: VerticalLaw::Arc { start: t, end: t },
            });
        }
        let z = elevation_at(&out, pts[0].elevation, first);
        Ok((out, z, sources))
    }

    /// A positive length attribute of a vertical curve [m].
    fn vertical_length(&self, n: Node, attr: &str, units: &Units) -> Result<f64, Error> {
        match self.attr_length(n, attr, units)? {
            Some(l) => Ok(l),
            None => Err(self.err(
                n,
                format!(
                    "<{}> has no `{attr}` attribute: expected the curve's length",
                    n.tag_name().name()
                ),
            )),
        }
    }

    /// A circular vertical curve tangent to grades `g0` and `g1` at the PVI:
    /// its radius from `radius` (or from `length` as arc length where absent);
    /// the stated `length` must agree with the arc or its horizontal extent.
    fn circ_curve(
        &self,
        n: Node,
        station: f64,
        g0: f64,
        g1: f64,
        units: &Units,
    ) -> Result<Vec<Element<VerticalLaw>>, Error> {
        let (t0, t1) = (g0.atan(), g1.atan());
        let turn = (t1 - t0).abs();
        let length = self.attr_length(n, "length", units)?;
        let radius = match self.attr_number(n, "radius")? {
            Some(r) if r != 0.0 => r.abs() * units.linear,
            Some(_) => {
                return Err(self.err(n, "<CircCurve> has radius 0: expected a radius ≠ 0".into()))
            }
            None => match length {
                Some(l) if turn > 0.0 => l / turn,
                Some(_) => 0.0,
                None => {
                    return Err(self.err(
                        n,
                        "<CircCurve> has neither `radius` nor `length`: expected them".into(),
                    ))
                }
            },
        };
        if turn == 0.0 {
            return Ok(Vec::new());
        }
        let tangent = radius * (turn / 2.0).tan();
        let start = station - tangent * t0.cos();
        let end = station + tangent * t1.cos();
        if let Some(l) = length {
            let arc = radius * turn;
            let tol = 1e-3 * l + 1e-3;
            if (arc - l).abs() > tol && (end - start - l).abs() > tol {
                // The stated length and grades are what the design tool drew:
                // the circle tangent to both grades with that arc length.
                let extent = end - start;
                let r = l / turn;
                let tangent = r * (turn / 2.0).tan();
                let (start, end) = (station - tangent * t0.cos(), station + tangent * t1.cos());
                self.notes.borrow_mut().push((
                    self.source(n),
                    format!(
                        "<CircCurve> of radius {radius} m between grades {g0:.6} and {g1:.6} would be {arc:.4} m long (horizontally {:.4} m), but its `length` is {l} m: \
                         built with the stated length and grades (radius {} m, stations {} … {} m), the radius not used",
                        extent,
                        crate::number::four_digits(Some(r)),
                        crate::number::four_digits(Some(start)),
                        crate::number::four_digits(Some(end)),
                    ),
                ));
                return Ok(vec![Element {
                    start,
                    end,
                    law: VerticalLaw::Arc { start: t0, end: t1 },
                }]);
            }
        }
        Ok(vec![Element {
            start,
            end,
            law: VerticalLaw::Arc { start: t0, end: t1 },
        }])
    }

    /// The cant elements of every `Cant` of `node`, the cant base B and
    /// where each CantStation is. Stations `first` … `last` are the
    /// horizontal layout's: where every CantStation is at one station (a
    /// single one, say), the cant holds its value there over them.
    fn cant(&self, node: Node, units: &Units, first: f64, last: f64) -> Result<Cants, Error> {
        let mut base = None;
        let mut pivot = None;
        // (station, e, shape towards the next station, node)
        let mut stations: Vec<(f64, f64, Shape, Node)> = Vec::new();
        for c in children(node, "Cant") {
            let gauge = match self.attr_length(c, "gauge", units)? {
                Some(g) if g > 0.0 => g,
                _ => {
                    return Err(self.err(
                        c,
                        "<Cant> has no positive `gauge`: expected the rail-to-rail distance".into(),
                    ))
                }
            };
            base.get_or_insert(gauge);
            // The inside rail of a canted curve is its low rail.
            let rotation = match c.attribute("rotationPoint").map(str::trim) {
                None => None,
                Some("center") => Some(CantPivot::Centreline),
                Some("insideRail") => Some(CantPivot::LowRail),
                Some("outsideRail") => Some(CantPivot::HighRail),
                Some("leftRail") => Some(CantPivot::LeftRail),
                Some("rightRail") => Some(CantPivot::RightRail),
                Some(other) => {
                    return Err(self.err(
                        c,
                        format!("<Cant> rotationPoint `{other}`: expected insideRail, outsideRail, center, leftRail or rightRail"),
                    ))
                }
            };
            if pivot.is_none() {
                pivot = rotation;
            }
            for s in children(c, "CantStation") {
                let station =
                    self.number(s, "attribute `station`", self.required(s, "station")?)?
                        * units.linear;
                let applied = self
                    .number(
                        s,
                        "attribute `appliedCant`",
                        self.required(s, "appliedCant")?,
                    )?
                    .abs()
                    * units.cant;
                let sense = self.sense(s, "curvature")?;
                let shape = match s.attribute("transitionType").map(str::trim) {
                    None | Some("clothoid") => Shape::Linear,
                    Some("bloss") => Shape::Bloss,
                    Some("cosine") => Shape::Cosine,
                    Some("sinusoid") => Shape::Sine,
                    // For cant, geoviite's biquadratic parabola is Helmert's law in the station.
                    Some("biquadratic") | Some("biquadraticParabola") => Shape::Helmert,
                    Some("weinerBogen") => Shape::Viennese,
                    Some(other) => {
                        return Err(self.err(
                            s,
                            format!("<CantStation> transitionType `{other}`: expected clothoid, bloss, cosine, sinusoid, biquadratic, biquadraticParabola or weinerBogen"),
                        ))
                    }
                };
                if let Some(prev) = stations.last() {
                    if station < prev.0 {
                        return Err(self.err(
                            s,
                            format!(
                                "<CantStation> at station {station} m after one at {} m: expected increasing stations",
                                prev.0
                            ),
                        ));
                    }
                }
                if applied >= gauge {
                    return Err(self.err(
                        s,
                        format!(
                            "<CantStation> appliedCant {} is {} m of cant: expected less than the <Cant>'s gauge, {} m",
                            self.required(s, "appliedCant")?.trim(),
                            crate::number::format_f64(applied),
                            crate::number::format_f64(gauge)
                        ),
                    ));
                }
                stations.push((station, sense * applied, shape, s));
            }
        }
        let sources = stations
            .iter()
            .map(|&(station, _, _, s)| (station, self.source(s)))
            .collect();
        let mut cant: Vec<Element<CantLaw>> = stations
            .windows(2)
            .filter(|w| w[1].0 > w[0].0)
            .map(|w| Element {
                start: w[0].0,
                end: w[1].0,
                law: CantLaw {
                    start: w[0].1,
                    end: w[1].1,
                    shape: w[0].2,
                    polynomial: None,
                },
            })
            .collect();
        if let (true, Some(a), Some(b)) = (cant.is_empty(), stations.first(), stations.last()) {
            // No stretch between two stations: the first value holds before
            // the station, the last after it (the same, for a single one).
            let constant = |start: f64, end: f64, e: f64| Element {
                start,
                end,
                law: CantLaw {
                    start: e,
                    end: e,
                    shape: Shape::Linear,
                    polynomial: None,
                },
            };
            let at = a.0;
            if a.1 == b.1 || at <= first || at >= last {
                let e = if at <= first { b.1 } else { a.1 };
                cant.push(constant(first, last, e));
            } else {
                cant.push(constant(first, at, a.1));
                cant.push(constant(at, last, b.1));
            }
            cant.retain(|e| e.end > e.start);
        }
        Ok((cant, base, pivot, sources))
    }
}

/// `list` cut to the horizontal stations `first..last` (a profile usually
/// runs past the track's ends) and, where it starts after `first`, led in at
/// its first grade, so that the track's profile is the file's where both exist.
fn fit_vertical(
    list: Vec<Element<VerticalLaw>>,
    first: f64,
    last: f64,
) -> Vec<Element<VerticalLaw>> {
    let mut out = Vec::new();
    for e in list {
        if e.end <= first || e.start >= last {
            continue;
        }
        let (a, b) = (e.start.max(first), e.end.min(last));
        let law = if a == e.start && b == e.end {
            e.law
        } else {
            let (x0, x1) = (a - e.start, b - e.start);
            let l = e.length();
            match e.law {
                VerticalLaw::Parabola { start, end } => VerticalLaw::Parabola {
                    start: start + (end - start) * x0 / l,
                    end: start + (end - start) * x1 / l,
                },
                VerticalLaw::Arc { start, end } => {
                    // sin θ is linear in u along a circular vertical curve.
                    let at = |x: f64| {
                        (start.sin() + (end.sin() - start.sin()) * x / l)
                            .clamp(-1.0, 1.0)
                            .asin()
                    };
                    VerticalLaw::Arc {
                        start: at(x0),
                        end: at(x1),
                    }
                }
                // Not produced by this reader.
                other => other,
            }
        };
        out.push(Element {
            start: a,
            end: b,
            law,
        });
    }
    if let Some(e) = out.first() {
        if e.start > first {
            let t = start_grade(e).atan();
            out.insert(
                0,
                Element {
                    start: first,
                    end: e.start,
                    law: VerticalLaw::Arc { start: t, end: t },
                },
            );
        }
    }
    out
}

/// `list` without the stretches wholly outside `first..last`, led in at its
/// first cant and out at its last (the first and last CantStation hold to the
/// track's ends), so that it covers the horizontal stations.
fn fit_cant(list: Vec<Element<CantLaw>>, first: f64, last: f64) -> Vec<Element<CantLaw>> {
    let mut out: Vec<_> = list
        .into_iter()
        .filter(|e| e.end > first && e.start < last)
        .collect();
    if let Some(e) = out.last() {
        if e.end < last {
            let v = e.law.end;
            out.push(Element {
                start: e.end,
                end: last,
                law: CantLaw {
                    start: v,
                    end: v,
                    shape: Shape::Linear,
                    polynomial: None,
                },
            });
        }
    }
    if let Some(e) = out.first() {
        if e.start > first {
            let v = e.law.start;
            out.insert(
                0,
                Element {
                    start: first,
                    end: e.start,
                    law: CantLaw {
                        start: v,
                        end: v,
                        shape: Shape::Linear,
                        polynomial: None,
                    },
                },
            );
        }
    }
    out
}

/// The minutes and seconds of an angle `text` (value `v`) written as
/// dd.mmss…: from its digits where it is written so (the digits after the
/// point are two of minutes, then the seconds, `.3` being 30 minutes), else
/// from the value, rounded to a microsecond of arc; `None` where neither tells.
fn dms_parts(text: &str, v: f64) -> Option<(f64, f64)> {
    let digits = text.trim_start_matches(['+', '-']);
    match digits.split_once('.') {
        Some((deg, frac))
            if deg.bytes().all(|b| b.is_ascii_digit())
                && !frac.is_empty()
                && frac.bytes().all(|b| b.is_ascii_digit()) =>
        {
            let frac = format!("{frac:0<4}");
            let minutes: f64 = frac[..2].parse().ok()?;
            let seconds: f64 = format!("{}.{}0", &frac[2..4], &frac[4..]).parse().ok()?;
            Some((minutes, seconds))
        }
        Some(_) => {
            // An exponent or the like: the value's own digits, to rounding.
            let a = v.abs();
            let rest = (a - a.trunc()) * 100.0;
            let minutes = (rest + 1e-9).trunc();
            let seconds = ((rest - minutes) * 100.0 * 1e6).round() / 1e6;
            Some((minutes, seconds.max(0.0)))
        }
        None => None,
    }
}

/// The cant elements of an alignment, its cant base B, where each CantStation is.
type Cants = (
    Vec<Element<CantLaw>>,
    Option<f64>,
    Option<CantPivot>,
    Sources,
);

/// The message for a spiral type trackprep does not model.
fn unsupported_spiral(name: &str) -> String {
    let why = match name {
        "cubic" => " (its definition is not given by LandXML)",
        "sineHalfWave" | "japaneseCubic" | "radioid" => " (not modelled)",
        n if n.starts_with("rev") => " (the reversed types are not defined by LandXML)",
        _ => "",
    };
    format!(
        "<Spiral> spiType `{name}`{why}: expected clothoid, bloss, cosine, sinusoid, biquadratic, biquadraticParabola, weinerBogen or cubicParabola"
    )
}

/// The elevation at station `u` of the profile `list` starting at elevation
/// `z0`, continued at its end grades outside it.
fn elevation_at(list: &[Element<VerticalLaw>], z0: f64, u: f64) -> f64 {
    let Some(first) = list.first() else {
        return z0;
    };
    let mut z = z0;
    if u <= first.start {
        return z0 - (first.start - u) * start_grade(first);
    }
    for e in list {
        // The height gained as the track will integrate it (the law clamps u to the element).
        z += Vertical::new(e, Stationing::Horizontal).rise(e.start, u);
        if u <= e.end {
            return z;
        }
    }
    let last = &list[list.len() - 1];
    z + (u - last.end) * end_grade(last)
}

fn start_grade(e: &Element<VerticalLaw>) -> f64 {
    match e.law {
        VerticalLaw::Arc { start, .. } | VerticalLaw::Clothoid { start, .. } => start.tan(),
        VerticalLaw::Parabola { start, .. } => start,
    }
}

fn end_grade(e: &Element<VerticalLaw>) -> f64 {
    match e.law {
        VerticalLaw::Arc { end, .. } => end.tan(),
        VerticalLaw::Parabola { end, .. } => end,
        VerticalLaw::Clothoid { start, .. } => start.tan(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = r#"<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
"#;

    fn doc(units: &str, body: &str) -> String {
        format!("{HEAD}<Units>{units}</Units>\n{body}\n</LandXML>\n")
    }

    const METRIC: &str = r#"<Metric linearUnit="meter" angularUnit="decimal degrees" directionUnit="decimal degrees"/>"#;

    /// A metric file with one alignment `name`: a 10 m line east, then `after` on a line of its own.
    fn short_line(name: &str, after: &str) -> String {
        doc(
            METRIC,
            &format!(
                "<Alignments><Alignment name=\"{name}\"><CoordGeom><Line length=\"10\"><Start>0 0</Start><End>10 0</End></Line></CoordGeom>\n{after}\n</Alignment></Alignments>"
            ),
        )
    }

    fn read_str(text: &str) -> Result<ImportedFile, Error> {
        read(Path::new("t.xml"), text)
    }

    fn input_err(text: &str) -> InputError {
        match read_str(text) {
            Err(Error::Input(e)) => e,
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    /// A left curve of radius 100 (in the file's unit) after a line due east.
    fn line_and_curve(units: &str) -> String {
        doc(
            units,
            r#"<Alignments><Alignment name="A" staStart="10">
<CoordGeom>
<Line dir="90" length="100"><Start>0 0</Start><End>0 100</End></Line>
<Curve rot="ccw" radius="100" length="157.07963267948966"><Start>0 100</Start><Center>100 100</Center><End>100 200</End></Curve>
</CoordGeom></Alignment></Alignments>"#,
        )
    }

    #[test]
    fn feet_and_degrees_become_metres_and_radians() {
        let f = read_str(&line_and_curve(
            r#"<Imperial linearUnit="foot" angularUnit="decimal degrees" directionUnit="decimal degrees"/>"#,
        ))
        .unwrap();
        assert_eq!(f.schema, "LandXML 1.2");
        let a = &f.alignments[0];
        assert_eq!(a.name.as_deref(), Some("A"));
        // Azimuth 90° (east) is ψ = 0; the line runs along +x.
        assert!(a.heading.abs() < 1e-12);
        assert!((a.horizontal[0].start - 10.0 * FOOT).abs() < 1e-12);
        assert!((a.horizontal[0].end - 110.0 * FOOT).abs() < 1e-12);
        match a.horizontal[1].law {
            HorizontalLaw::Shaped { start, end, .. } => {
                // ccw: a left curve, C_H > 0.
                assert!((start - 1.0 / (100.0 * FOOT)).abs() < 1e-12);
                assert_eq!(start, end);
            }
            _ => panic!("expected a shaped curve"),
        }
        // Northing first: "0 100" is 100 ft east.
        assert!((a.starts[1].point[0] - 100.0 * FOOT).abs() < 1e-9);
        assert!(a.starts[1].point[1].abs() < 1e-9);
        // No dirStart on the Curve: from Start, Center and rot, also east.
        assert!(a.starts[1].direction.abs() < 1e-12);
        assert!(a.horizontal_types[1].contains("Center"));
        assert_eq!(a.starts[1].source, Source::Element { line: 7, column: 1 });
    }

    #[test]
    fn the_track_closes_on_the_stated_curve_end() {
        let f = read_str(&line_and_curve(METRIC)).unwrap();
        let a = &f.alignments[0];
        let t = a
            .track_input(Path::new("t.xml"), "A", &Default::default())
            .unwrap()
            .track();
        // The quarter circle ends 100 m north and 100 m east of its start, heading north.
        let p = t.position_at(a.horizontal[1].end);
        assert!(
            (p[0] - 200.0).abs() < 1e-6 && (p[1] - 100.0).abs() < 1e-6,
            "{p:?}"
        );
        let psi = t.state_at(a.horizontal[1].end).psi;
        assert!((psi - FRAC_PI_2).abs() < 1e-9, "{psi}");
    }

    #[test]
    fn spirals_map_their_types_and_infinite_radii() {
        let body = |t: &str| {
            format!(
                r#"<Alignments><Alignment name="S"><CoordGeom>
<Spiral length="50" radiusStart="INF" radiusEnd="500" rot="cw" spiType="{t}"><Start>0 0</Start><PI>30 0</PI><End>50 1</End></Spiral>
</CoordGeom></Alignment></Alignments>"#
            )
        };
        for (t, shape) in [
            ("clothoid", Shape::Linear),
            ("bloss", Shape::Bloss),
            ("cosine", Shape::Cosine),
            ("sinusoid", Shape::Sine),
            ("biquadratic", Shape::Helmert),
        ] {
            let f = read_str(&doc(METRIC, &body(t))).unwrap();
            let a = &f.alignments[0];
            assert_eq!(
                a.horizontal[0].law,
                HorizontalLaw::Shaped {
                    start: 0.0,
                    end: -1.0 / 500.0,
                    shape,
                    h: 0.0
                },
                "{t}"
            );
            // No dirStart: Start → PI is due north, ψ = π/2.
            assert!((a.heading - FRAC_PI_2).abs() < 1e-12);
        }
        let f = read_str(&doc(METRIC, &body("cubicParabola"))).unwrap();
        assert_eq!(
            f.alignments[0].horizontal[0].law,
            HorizontalLaw::Cubic {
                start: 0.0,
                end: -1.0 / 500.0,
                coefficient: None,
                extent: None
            }
        );
    }

    #[test]
    fn profile_and_cant_in_feet() {
        let f = read_str(&doc(
            r#"<Imperial linearUnit="USSurveyFoot" angularUnit="radians" directionUnit="radians"/>"#,
            r#"<Alignments><Alignment name="P" staStart="0"><CoordGeom>
<Line length="1000"><Start>0 0</Start><End>1000 0</End></Line></CoordGeom>
<Profile><ProfAlign name="p">
<PVI>0 100</PVI><ParaCurve length="200">400 108</ParaCurve><CircCurve radius="10000" length="399.95">800 100</CircCurve><PVI>1000 104</PVI>
</ProfAlign></Profile>
<Cant name="c" gauge="4.708"><CantStation station="100" appliedCant="0" curvature="ccw"/>
<CantStation station="300" appliedCant="6" curvature="ccw" transitionType="bloss"/><CantStation station="400" appliedCant="6" curvature="cw"/></Cant>
</Alignment></Alignments>"#,
        ))
        .unwrap();
        let a = &f.alignments[0];
        let ft = US_SURVEY_FOOT;
        assert!((a.origin[2] - 100.0 * ft).abs() < 1e-9);
        // Line without dir: due north.
        assert!((a.heading - FRAC_PI_2).abs() < 1e-12);
        let v = &a.vertical;
        let VerticalLaw::Arc { start, end } = v[0].law else {
            panic!("expected a constant grade, got {:?}", v[0].law)
        };
        assert!((start - 0.02f64.atan()).abs() < 1e-12 && start == end);
        assert!((v[0].end - 300.0 * ft).abs() < 1e-9);
        let VerticalLaw::Parabola { start, end } = v[1].law else {
            panic!("expected a parabola, got {:?}", v[1].law)
        };
        assert!((start - 0.02).abs() < 1e-12 && (end + 0.02).abs() < 1e-12);
        assert!((v[1].end - 500.0 * ft).abs() < 1e-9);
        assert!(matches!(v[3].law, VerticalLaw::Arc { .. }));
        assert_eq!(a.cant_base, Some(4.708 * ft));
        // appliedCant is in inches; ccw is e > 0.
        // Zero from the track's start to the first CantStation, then the ramps.
        assert_eq!(a.cant.len(), 4);
        assert_eq!((a.cant[0].start, a.cant[0].law.end), (0.0, 0.0));
        assert!((a.cant[1].law.end - 6.0 * FOOT / 12.0).abs() < 1e-12);
        assert_eq!(a.cant[2].law.shape, Shape::Bloss);
        // A curvature cw station makes the cant negative: the right curve's sign.
        assert!((a.cant[2].law.end + 0.5 * FOOT).abs() < 1e-12);
        let t = a
            .track_input(Path::new("t.xml"), "P", &Default::default())
            .unwrap()
            .track();
        // The parabola's middle lies halfway between the PVI and its tangent points' mean.
        let z = t.position_at(400.0 * ft)[2];
        assert!((z - 107.0 * ft).abs() < 1e-6, "{z}");
    }

    #[test]
    fn errors_name_the_element_and_what_was_expected() {
        let cases: [(&str, &str, u64, &str); 7] = [
            (
                "<Line><Start>0 0</Start><End>x 1</End></Line>",
                METRIC,
                5,
                "expected a number",
            ),
            ("<Line><Start>0 0</Start></Line>", METRIC, 5, "no <End>"),
            (
                r#"<Curve radius="10"><Start>0 0</Start></Curve>"#,
                METRIC,
                5,
                "`rot`",
            ),
            (
                r#"<Line length="-1"><Start>0 0</Start><End>1 1</End></Line>"#,
                METRIC,
                5,
                "length ≥ 0",
            ),
            (
                r#"<Spiral length="5" radiusStart="INF" radiusEnd="9" rot="cw" spiType="revBloss"><Start>0 0</Start></Spiral>"#,
                METRIC,
                5,
                "spiType `revBloss`",
            ),
            (
                "<Line/>",
                r#"<Metric linearUnit="league"/>"#,
                3,
                "unknown linearUnit `league`",
            ),
            (
                "<Line/>",
                r#"<Metric linearUnit="meter" directionUnit="turns"/>"#,
                3,
                "directionUnit",
            ),
        ];
        for (element, units, line, expected) in cases {
            let text = doc(
                units,
                &format!("<Alignments><Alignment name=\"E\"><CoordGeom>\n{element}\n</CoordGeom></Alignment></Alignments>"),
            );
            let e = input_err(&text);
            assert_eq!(e.line, line, "{element}: {}", e.message);
            assert!(e.message.contains(expected), "{element}: {}", e.message);
        }
    }

    #[test]
    fn other_files_are_refused() {
        let e = input_err("<IfcFile/>");
        assert!(e.message.contains("expected <LandXML>"), "{}", e.message);
        let e = input_err(r#"<LandXML version="2.0"/>"#);
        assert!(e.message.contains("version `2.0`"), "{}", e.message);
        let e = input_err("<LandXML version=\"1.2\"><Units>");
        assert!(e.message.contains("not well-formed"), "{}", e.message);
        assert_eq!(e.line, 1);
        let e = input_err("ISO-10303-21;");
        assert!(e.message.contains("LandXML"), "{}", e.message);
    }

    #[test]
    fn profile_errors() {
        let with = |prof: &str| {
            short_line(
                "P",
                &format!("<Profile><ProfAlign name=\"p\">\n{prof}\n</ProfAlign></Profile>"),
            )
        };
        // A CircCurve whose radius disagrees with its length and grades is
        // built with the length and grades, and says so (issue 29).
        let file = read_str(&with("<PVI>0 1</PVI><CircCurve radius=\"1000\" length=\"50\">100 2</CircCurve><PVI>200 1</PVI>")).unwrap();
        let notes = &file.alignments[0].notes;
        assert_eq!(notes.len(), 1);
        assert_eq!(notes[0].0.line(), 6);
        assert!(
            notes[0]
                .1
                .contains("built with the stated length and grades (radius 2500 m"),
            "{}",
            notes[0].1
        );
        let e = input_err(&with("<PVI>0 1</PVI><PVI>abc 2</PVI>"));
        assert!(e.message.contains("station is `abc`"), "{}", e.message);
        let e = input_err(&with(
            "<PVI>0 1</PVI><ParaCurve length=\"300\">100 2</ParaCurve><PVI>200 1</PVI>",
        ));
        assert!(e.message.contains("do not overlap"), "{}", e.message);
        let e = input_err(&with("<PVI>0 1</PVI>"));
        assert!(e.message.contains("at least two"), "{}", e.message);
    }

    #[test]
    fn cant_errors() {
        let with = |cant: &str| short_line("C", cant);
        let e = input_err(&with("<Cant name=\"c\"/>"));
        assert!(e.message.contains("gauge"), "{}", e.message);
        let e = input_err(&with("<Cant name=\"c\" gauge=\"1.5\"><CantStation station=\"0\" appliedCant=\"1\" curvature=\"left\"/></Cant>"));
        assert!(e.message.contains("expected cw or ccw"), "{}", e.message);
        let e = input_err(&with(
            "<Cant name=\"c\" gauge=\"1.5\"><CantStation station=\"0\" curvature=\"cw\"/></Cant>",
        ));
        assert!(e.message.contains("`appliedCant`"), "{}", e.message);
    }

    #[test]
    fn hostile_numbers_and_text_do_not_panic() {
        for junk in ["NaN", "inf", "1e400", "-0", "", "1 2 3 4", "\u{0}", "🚂"] {
            let text = doc(
                METRIC,
                &format!(
                    r#"<Alignments><Alignment name="{junk}" staStart="{junk}"><CoordGeom>
<Spiral length="{junk}" radiusStart="{junk}" radiusEnd="INF" rot="cw" spiType="clothoid"><Start>{junk}</Start><PI>{junk}</PI></Spiral>
<Curve rot="ccw" radius="{junk}"><Start>{junk}</Start><Center>0 0</Center><End>{junk}</End></Curve>
</CoordGeom></Alignment></Alignments>"#
                ),
            );
            let _ = read_str(&text);
        }
    }
}
