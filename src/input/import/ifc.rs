//! IFC 4.3 alignments (`.ifc`, Part 21): the business logic of every
//! IfcAlignment — its IfcAlignmentHorizontal, IfcAlignmentVertical and
//! IfcAlignmentCant layouts and their segments — read into an
//! [`ImportedFile`] (SPEC section 6).
//!
//! The Part 21 syntax is left to [`super::step`]'s lean reader; this module only
//! knows the handful of IFC entities an alignment needs, by attribute
//! position (EXPRESS order of IFC4X3_ADD2). The geometry representation
//! (IfcCompositeCurve, IfcGradientCurve, …) is not read, but for the
//! coefficient of a CUBIC: it is derived from the business logic, and the
//! two can disagree in published files.
//!
//! Choices where IFC leaves room:
//! - Stations start at 0 at the first horizontal segment: IFC 4.3 states no
//!   start station on the alignment itself (only IfcReferent with
//!   `Pset_Stationing`, not read), and vertical and cant `StartDistAlong`
//!   count from the horizontal start.
//! - CUBIC is the cubic parabola y = a·x³ between a tangent and a curve,
//!   in either order (a cubic from a curve is the mirror image), laid out
//!   along the tangent at its straight end with SegmentLength along the curve.
//!   Its coefficient a is the one the segment's own representation states
//!   (an IfcPolynomialCurve with CoefficientsY (0, 0, 0, a)) where it has
//!   one, as producers differ in how they derive a from R and L; otherwise
//!   a = 1/(6RL). A cubic between two curves is refused: no source agrees
//!   on its meaning.
//! - A vertical CLOTHOID has no end curvatures in the file: they are taken
//!   from its neighbours (as the bSI reference converter does) and the one
//!   not given by a curved neighbour is solved from the end gradient.
//! - Missing `EndCantLeft`/`EndCantRight` take the start value (CONSTANTCANT
//!   always does, as published files give it different end values).
//! - No IfcProject or IfcUnitAssignment: metre and radian.

use super::step::{Attribute, StepFile};
use super::{ImportedAlignment, ImportedFile, Source, Sources, StatedHeight, StatedStart};
use crate::error::{Error, InputError};
use crate::geometry::alignment::{CantLaw, CantPivot, Element, HorizontalLaw, VerticalLaw};
use crate::geometry::shape::Shape;
use std::collections::BTreeMap;
use std::path::Path;
use std::rc::Rc;

/// The schemas read: IFC 4.3 and its release candidate (as written in FILE_SCHEMA).
const SCHEMAS: [&str; 3] = ["IFC4X3", "IFC4X3_ADD2", "IFC4X3_RC4"];

/// How deep a unit may be defined through other units (a cycle or a chain
/// longer than this is refused).
const MAX_UNIT_DEPTH: usize = 8;

/// Read an IFC 4.3 file's alignments. `path` is only used in messages.
///
/// # Errors
///
/// An [`Error::Input`] at the offending entity's line: a Part 21 syntax
/// error, a schema other than IFC4X3, IFC4X3_ADD2 or IFC4X3_RC4, a dangling
/// reference, a missing or ill-typed attribute, a negative length, an
/// unknown unit or PredefinedType.
pub fn read(path: &Path, text: &str) -> Result<ImportedFile, Error> {
    let graph = StepFile::parse(text).map_err(|e| {
        InputError::new(
            path,
            e.line,
            e.column,
            format!("not a readable IFC (STEP Part 21) file: {e}"),
        )
    })?;
    let schema = check_schema(path, &graph)?;
    let file = File::new(path, &graph);
    let units = file.units()?;
    let mut alignments = Vec::new();
    for ent in file.all("IFCALIGNMENT") {
        alignments.push(file.alignment(ent, &units)?);
    }
    Ok(ImportedFile { schema, alignments })
}

/// The FILE_SCHEMA name, if it is one of [`SCHEMAS`].
fn check_schema(path: &Path, graph: &StepFile) -> Result<String, Error> {
    let line = graph
        .header
        .iter()
        .find(|h| h.name == "FILE_SCHEMA")
        .map_or(0, |h| h.line);
    let names: Vec<String> = graph
        .schema
        .iter()
        .map(|s| s.trim().to_ascii_uppercase())
        .collect();
    match names.iter().find(|n| SCHEMAS.contains(&n.as_str())) {
        Some(n) => Ok(n.clone()),
        None => Err(InputError::new(
            path,
            line,
            0,
            format!(
                "FILE_SCHEMA {}: expected one of {} (IFC 4.3)",
                if names.is_empty() {
                    "(none)".to_string()
                } else {
                    format!("`{}`", names.join(", "))
                },
                SCHEMAS.join(", ")
            ),
        )
        .into()),
    }
}

/// An entity instance of the file: id, keyword, attributes (parsed when it
/// was looked up, shared by its copies), line, column.
#[derive(Clone)]
struct Ent<'a> {
    id: u64,
    name: &'a str,
    attrs: Rc<[Attribute]>,
    line: u64,
    column: u64,
}

/// A profile as read: its elements, the height at the first station, where
/// each element is in the file and the start each segment states.
type Profile = (Vec<Element<VerticalLaw>>, f64, Sources, Vec<StatedHeight>);

impl Ent<'_> {
    fn source(&self) -> Source {
        Source::Entity {
            id: self.id,
            line: self.line,
        }
    }
}

/// Conversion factors of the file's units to m and rad.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Units {
    length: f64,
    angle: f64,
}

/// The file being read, with lookups that turn every problem into an
/// [`InputError`] at the entity concerned.
struct File<'a> {
    path: &'a Path,
    graph: &'a StepFile<'a>,
    /// IfcRelNests by RelatingObject: (relationship id, RelatedObjects), in id order.
    nests: BTreeMap<u64, Vec<(u64, Vec<u64>)>>,
}

/// A value an attribute holds, seen through any typed wrapper such as `IFCLENGTHMEASURE(5.)`.
fn plain(a: &Attribute) -> &Attribute {
    let mut a = a;
    // Typed parameters nest at most as deep as the parser allows (64).
    while let Attribute::Typed { value, .. } = a {
        a = value;
    }
    a
}

/// An attribute as a short text for messages.
fn show(a: &Attribute) -> String {
    match plain(a) {
        Attribute::Integer(i) => i.to_string(),
        Attribute::Real(r) => r.to_string(),
        Attribute::String(s) => format!("'{}'", crate::error::excerpt(s)),
        Attribute::Enum(e) => format!(".{}.", crate::error::excerpt(e)),
        Attribute::Binary(_) => "a binary".into(),
        Attribute::EntityRef(r) => format!("#{r}"),
        Attribute::Unset => "$".into(),
        Attribute::Derived => "*".into(),
        Attribute::List(_) => "a list".into(),
        Attribute::Typed { .. } => "a typed value".into(),
    }
}

impl<'a> File<'a> {
    fn new(path: &'a Path, graph: &'a StepFile<'a>) -> Self {
        let mut nests: BTreeMap<u64, Vec<(u64, Vec<u64>)>> = BTreeMap::new();
        for id in graph.ids_of("IFCRELNESTS") {
            if let Some(ent) = graph.get(id) {
                let attributes = &ent.attributes;
                let (Some(Attribute::EntityRef(parent)), Some(Attribute::List(children))) =
                    (attributes.get(4).map(plain), attributes.get(5).map(plain))
                else {
                    // Checked where it matters: a broken nest simply nests nothing here.
                    continue;
                };
                let children = children
                    .iter()
                    .filter_map(|c| match plain(c) {
                        Attribute::EntityRef(r) => Some(*r),
                        _ => None,
                    })
                    .collect();
                nests.entry(*parent).or_default().push((id, children));
            }
        }
        File { path, graph, nests }
    }

    fn error(&self, ent: &Ent, message: String) -> Error {
        InputError::new(
            self.path,
            ent.line,
            ent.column,
            format!("#{} {}: {message}", ent.id, ent.name),
        )
        .into()
    }

    /// Entity `id` of the file, its attributes parsed (a complex instance,
    /// none of the entities read here, has none).
    fn get(&self, id: u64) -> Option<Ent<'a>> {
        let i = self.graph.get(id)?;
        Some(Ent {
            id: i.id,
            name: i.name,
            attrs: i.attributes.into(),
            line: i.line,
            column: i.column,
        })
    }

    /// Every simple entity called `keyword`, in file order.
    fn all(&self, keyword: &str) -> Vec<Ent<'a>> {
        let mut out: Vec<Ent<'a>> = self
            .graph
            .ids_of(keyword)
            .into_iter()
            .filter_map(|id| self.get(id))
            .collect();
        out.sort_by_key(|e| (e.line, e.column));
        out
    }

    /// The entity attribute `index` (called `what`) of `from` refers to, which must be one of `expected`.
    fn follow(
        &self,
        from: &Ent,
        index: usize,
        what: &str,
        expected: &[&str],
    ) -> Result<Ent<'a>, Error> {
        let r = match from.attrs.get(index).map(plain) {
            Some(Attribute::EntityRef(r)) => *r,
            Some(a) => {
                return Err(self.error(
                    from,
                    format!(
                        "{what} {}: expected a reference to {}",
                        show(a),
                        expected.join(" or ")
                    ),
                ))
            }
            None => {
                return Err(self.error(
                    from,
                    format!(
                        "{what} missing: expected a reference to {}",
                        expected.join(" or ")
                    ),
                ))
            }
        };
        self.resolve(from, r, what, expected)
    }

    fn resolve(&self, from: &Ent, r: u64, what: &str, expected: &[&str]) -> Result<Ent<'a>, Error> {
        let Some(target) = self.get(r) else {
            return Err(self.error(
                from,
                format!(
                    "{what} #{r}: no such entity in the file: expected {}",
                    expected.join(" or ")
                ),
            ));
        };
        if !expected.is_empty() && !expected.contains(&target.name) {
            return Err(self.error(
                from,
                format!(
                    "{what} #{r} is {}: expected {}",
                    target.name,
                    expected.join(" or ")
                ),
            ));
        }
        Ok(target)
    }

    /// A real number attribute (an integer is accepted as one); `None` where unset.
    fn opt_real(&self, ent: &Ent, index: usize, what: &str) -> Result<Option<f64>, Error> {
        let value = match ent.attrs.get(index).map(plain) {
            None | Some(Attribute::Unset) => return Ok(None),
            Some(Attribute::Real(r)) => *r,
            Some(Attribute::Integer(i)) => *i as f64,
            Some(a) => {
                return Err(self.error(ent, format!("{what} {}: expected a number", show(a))))
            }
        };
        if !value.is_finite() {
            return Err(self.error(ent, format!("{what} {value}: expected a finite number")));
        }
        Ok(Some(value))
    }

    fn real(&self, ent: &Ent, index: usize, what: &str) -> Result<f64, Error> {
        self.opt_real(ent, index, what)?
            .ok_or_else(|| self.error(ent, format!("{what} missing ($): expected a number")))
    }

    /// A length attribute in m, `factor` m per file unit; it must be ≥ 0 if `non_negative`.
    fn length(
        &self,
        ent: &Ent,
        index: usize,
        what: &str,
        factor: f64,
        non_negative: bool,
    ) -> Result<f64, Error> {
        let v = self.real(ent, index, what)?;
        self.check_length(ent, what, v, factor, non_negative)
    }

    fn check_length(
        &self,
        ent: &Ent,
        what: &str,
        v: f64,
        factor: f64,
        non_negative: bool,
    ) -> Result<f64, Error> {
        if non_negative && v < 0.0 {
            return Err(self.error(ent, format!("{what} {v}: expected a length ≥ 0")));
        }
        let m = v * factor;
        if !m.is_finite() {
            return Err(self.error(
                ent,
                format!("{what} {v}: expected a length of finite size in metres"),
            ));
        }
        Ok(m)
    }

    fn enumeration<'e>(
        &self,
        ent: &'e Ent<'a>,
        index: usize,
        what: &str,
    ) -> Result<&'e str, Error> {
        match ent.attrs.get(index).map(plain) {
            Some(Attribute::Enum(e)) => Ok(e.as_str()),
            Some(a) => Err(self.error(
                ent,
                format!("{what} {}: expected an enumeration value", show(a)),
            )),
            None => Err(self.error(
                ent,
                format!("{what} missing: expected an enumeration value"),
            )),
        }
    }

    /// The objects nested under `parent` (IfcRelNests), in the order the
    /// relationships list them, looked up one by one as they are taken: a
    /// layout of a million segments is never held parsed at once.
    fn nested<'s>(&'s self, parent: &Ent) -> impl Iterator<Item = Result<Ent<'a>, Error>> + 's {
        self.nests
            .get(&parent.id)
            .into_iter()
            .flatten()
            .flat_map(|(rel, children)| children.iter().map(move |&c| (*rel, c)))
            .map(move |(rel, c)| match self.get(c) {
                Some(child) => Ok(child),
                None => {
                    // Where it is missing, the error names the relationship.
                    let rel = self.get(rel).expect("indexed from the file");
                    self.resolve(&rel, c, "RelatedObjects", &[])
                }
            })
    }

    /// The units of the (first) IfcProject.
    fn units(&self) -> Result<Units, Error> {
        let mut units = Units {
            length: 1.0,
            angle: 1.0,
        };
        let Some(project) = self.all("IFCPROJECT").into_iter().next() else {
            return Ok(units);
        };
        if matches!(
            project.attrs.get(8).map(plain),
            None | Some(Attribute::Unset)
        ) {
            return Ok(units);
        }
        let assignment = self.follow(&project, 8, "UnitsInContext", &["IFCUNITASSIGNMENT"])?;
        let list = match assignment.attrs.first().map(plain) {
            Some(Attribute::List(l)) => l,
            _ => return Err(self.error(&assignment, "Units: expected a list of units".into())),
        };
        for item in list {
            let Attribute::EntityRef(r) = plain(item) else {
                return Err(self.error(
                    &assignment,
                    format!("Units {}: expected a reference to a unit", show(item)),
                ));
            };
            let unit = self.resolve(&assignment, *r, "Units", &[])?;
            if !matches!(
                unit.name,
                "IFCSIUNIT" | "IFCCONVERSIONBASEDUNIT" | "IFCCONVERSIONBASEDUNITWITHOFFSET"
            ) {
                // Derived and monetary units do not concern an alignment.
                continue;
            }
            match self.enumeration(&unit, 1, "UnitType")? {
                "LENGTHUNIT" => units.length = self.unit_factor(&unit, "LENGTHUNIT", 0)?,
                "PLANEANGLEUNIT" => units.angle = self.unit_factor(&unit, "PLANEANGLEUNIT", 0)?,
                _ => {}
            }
        }
        Ok(units)
    }

    /// The SI value of one `unit` of type `kind` (m or rad).
    fn unit_factor(&self, unit: &Ent, kind: &str, depth: usize) -> Result<f64, Error> {
        if depth > MAX_UNIT_DEPTH {
            return Err(self.error(unit, format!("defined through more than {MAX_UNIT_DEPTH} other units: expected a unit defined from an SI unit")));
        }
        let unit_type = self.enumeration(unit, 1, "UnitType")?;
        if unit_type != kind {
            return Err(self.error(unit, format!("UnitType .{unit_type}.: expected .{kind}.")));
        }
        match unit.name {
            "IFCSIUNIT" => {
                let base = self.enumeration(unit, 3, "Name")?;
                match (kind, base) {
                    ("LENGTHUNIT", "METRE") | ("PLANEANGLEUNIT", "RADIAN") => {}
                    _ => {
                        let expected = if kind == "LENGTHUNIT" {
                            ".METRE."
                        } else {
                            ".RADIAN."
                        };
                        return Err(self.error(
                            unit,
                            format!("Name .{base}.: expected {expected} for a {kind}"),
                        ));
                    }
                }
                let prefix = match unit.attrs.get(2).map(plain) {
                    None | Some(Attribute::Unset) => return Ok(1.0),
                    Some(_) => self.enumeration(unit, 2, "Prefix")?,
                };
                let exponent = match prefix {
                    "EXA" => 18,
                    "PETA" => 15,
                    "TERA" => 12,
                    "GIGA" => 9,
                    "MEGA" => 6,
                    "KILO" => 3,
                    "HECTO" => 2,
                    "DECA" => 1,
                    "DECI" => -1,
                    "CENTI" => -2,
                    "MILLI" => -3,
                    "MICRO" => -6,
                    "NANO" => -9,
                    "PICO" => -12,
                    "FEMTO" => -15,
                    "ATTO" => -18,
                    p => {
                        return Err(self.error(
                            unit,
                            format!(
                                "Prefix .{p}.: expected an SI prefix such as .MILLI. or .KILO."
                            ),
                        ))
                    }
                };
                Ok(10f64.powi(exponent))
            }
            "IFCCONVERSIONBASEDUNIT" | "IFCCONVERSIONBASEDUNITWITHOFFSET" => {
                let measure = self.follow(unit, 3, "ConversionFactor", &["IFCMEASUREWITHUNIT"])?;
                let value = self.real(&measure, 0, "ValueComponent")?;
                let of = self.follow(
                    &measure,
                    1,
                    "UnitComponent",
                    &[
                        "IFCSIUNIT",
                        "IFCCONVERSIONBASEDUNIT",
                        "IFCCONVERSIONBASEDUNITWITHOFFSET",
                    ],
                )?;
                let factor = value * self.unit_factor(&of, kind, depth + 1)?;
                if !(factor.is_finite() && factor > 0.0) {
                    return Err(self.error(
                        &measure,
                        format!("ValueComponent {value}: expected a conversion factor > 0"),
                    ));
                }
                Ok(factor)
            }
            other => Err(self.error(
                unit,
                format!("{other} is not a unit: expected IFCSIUNIT or IFCCONVERSIONBASEDUNIT"),
            )),
        }
    }

    /// One IfcAlignment and its layouts.
    fn alignment(&self, ent: Ent<'a>, units: &Units) -> Result<ImportedAlignment, Error> {
        let name = match ent.attrs.get(2).map(plain) {
            Some(Attribute::String(s)) => Some(s.clone()),
            _ => None,
        };
        let mut out = ImportedAlignment::new(name, ent.source());
        let (mut horizontal, mut vertical, mut cant) = (None, None, None);
        for child in self.nested(&ent) {
            let child = child?;
            let slot = match child.name {
                "IFCALIGNMENTHORIZONTAL" => &mut horizontal,
                "IFCALIGNMENTVERTICAL" => &mut vertical,
                "IFCALIGNMENTCANT" => &mut cant,
                // Referents, child alignments and the like carry no layout.
                _ => continue,
            };
            let (id, name) = (child.id, child.name);
            if let Some(first) = slot.replace(child) {
                return Err(self.error(
                    &ent,
                    format!(
                        "nests both #{} and #{id} {name}: expected one layout of each kind",
                        first.id
                    ),
                ));
            }
        }
        if let Some(h) = horizontal {
            self.horizontal(&h, units, &mut out)?;
        }
        if let Some(v) = vertical {
            let first = out.horizontal.first().map_or(0.0, |e| e.start);
            let (elements, z, sources, heights) = self.vertical(&v, units, first)?;
            out.heights = heights;
            out.vertical = elements;
            out.vertical_sources = sources;
            out.origin[2] = z;
        }
        if let Some(c) = cant {
            let b = self.length(&c, 7, "RailHeadDistance", units.length, true)?;
            if b <= 0.0 {
                return Err(self.error(&c, format!("RailHeadDistance {b}: expected a length > 0")));
            }
            out.cant_base = Some(b);
            let pivot;
            (out.cant, out.cant_sources, pivot) = self.cant(&c, units)?;
            out.cant_pivot = Some(pivot);
        }
        Ok(out)
    }

    /// The segments nested under `layout` with their design parameters,
    /// which must be of type `kind`, in order, one at a time.
    fn segments<'s>(
        &'s self,
        layout: &'s Ent<'a>,
        kind: &'s str,
    ) -> impl Iterator<Item = Result<(Ent<'a>, Ent<'a>), Error>> + 's {
        self.nested(layout).map(move |seg| {
            let seg = seg?;
            if seg.name != "IFCALIGNMENTSEGMENT" {
                return Err(self.error(
                    layout,
                    format!(
                        "nests #{} {}: expected IFCALIGNMENTSEGMENT",
                        seg.id, seg.name
                    ),
                ));
            }
            let parameters = self.follow(&seg, 7, "DesignParameters", &[kind])?;
            Ok((seg, parameters))
        })
    }

    /// The cubic parabola y = a·x³ a cubic segment's representation states:
    /// a [1/m²] and, where the IfcCurveSegment runs from the tangent's end
    /// (x = 0) to the curve's (x = X, or −X for a cubic `exit`ing to a
    /// tangent), the extent X [m]. The path is Representation →
    /// IfcShapeRepresentation → IfcCurveSegment → IfcPolynomialCurve with
    /// CoefficientsX (0, 1) and CoefficientsY (0, 0, 0, a). `None` where the
    /// segment has no such representation (it is optional, and the design
    /// parameters suffice without it).
    fn cubic_parabola(&self, product: &Ent, metres: f64, exit: bool) -> Option<(f64, Option<f64>)> {
        let entity = |ent: &Ent, index: usize| match ent.attrs.get(index).map(plain) {
            Some(Attribute::EntityRef(r)) => self.get(*r),
            _ => None,
        };
        let list = |ent: &Ent<'a>, index: usize| -> Vec<Attribute> {
            match ent.attrs.get(index).map(plain) {
                Some(Attribute::List(items)) => items.iter().map(|a| plain(a).clone()).collect(),
                _ => Vec::new(),
            }
        };
        let number = |a: &Attribute| match plain(a) {
            Attribute::Real(v) => Some(*v),
            Attribute::Integer(v) => Some(*v as f64),
            _ => None,
        };
        let shape = entity(product, 6).filter(|e| e.name == "IFCPRODUCTDEFINITIONSHAPE")?;
        let mut found = None;
        for r in list(&shape, 2) {
            let Some(rep) = self.reference(&r) else {
                continue;
            };
            for item in list(&rep, 3) {
                let Some(segment) = self
                    .reference(&item)
                    .filter(|e| e.name == "IFCCURVESEGMENT")
                else {
                    continue;
                };
                let Some(curve) = entity(&segment, 4).filter(|e| e.name == "IFCPOLYNOMIALCURVE")
                else {
                    continue;
                };
                let x: Vec<f64> = list(&curve, 1).iter().filter_map(number).collect();
                let y: Vec<f64> = list(&curve, 2).iter().filter_map(number).collect();
                if x != [0.0, 1.0] || y.len() != 4 || y[..3] != [0.0; 3] {
                    continue;
                }
                // y = a x³ in file units is y = (a / f²) x³ in metres.
                let a = y[3] / (metres * metres);
                if !a.is_finite() || a == 0.0 {
                    continue;
                }
                let bound = |i: usize| segment.attrs.get(i).and_then(number);
                let extent = match (bound(2), bound(3)) {
                    (Some(from), Some(along)) => {
                        let (tangent, curve) = if exit {
                            (from + along, -from)
                        } else {
                            (from, along)
                        };
                        (curve > 0.0 && tangent.abs() <= 1e-9 * curve).then_some(curve * metres)
                    }
                    _ => None,
                };
                found = Some((a, extent.filter(|x| x.is_finite())));
            }
        }
        found
    }

    /// The entity an attribute refers to, if it is a reference to one in the file.
    fn reference(&self, a: &Attribute) -> Option<Ent<'a>> {
        match plain(a) {
            Attribute::EntityRef(r) => self.get(*r),
            _ => None,
        }
    }

    fn horizontal(
        &self,
        layout: &Ent,
        units: &Units,
        out: &mut ImportedAlignment,
    ) -> Result<(), Error> {
        let mut station = 0.0;
        let curvature = |seg: &Ent, index: usize, what: &str| -> Result<f64, Error> {
            let r = self.length(seg, index, what, units.length, false)?;
            // R = 0 stands for an infinite radius.
            let c = if r == 0.0 { 0.0 } else { 1.0 / r };
            if !c.is_finite() {
                return Err(self.error(
                    seg,
                    format!("{what} {r}: expected a radius of finite curvature"),
                ));
            }
            Ok(c)
        };
        let mut closing = None;
        for pair in self.segments(layout, "IFCALIGNMENTHORIZONTALSEGMENT") {
            let (product, seg) = pair?;
            let point = self.follow(&seg, 2, "StartPoint", &["IFCCARTESIANPOINT"])?;
            let coords = match point.attrs.first().map(plain) {
                Some(Attribute::List(l)) => l,
                _ => {
                    return Err(
                        self.error(&point, "Coordinates: expected a list of 2 numbers".into())
                    )
                }
            };
            let mut xy = [0.0; 2];
            for (i, c) in xy.iter_mut().enumerate() {
                let what = if i == 0 { "x" } else { "y" };
                *c = match coords.get(i).map(plain) {
                    Some(Attribute::Real(v)) => *v,
                    Some(Attribute::Integer(v)) => *v as f64,
                    Some(a) => {
                        return Err(self.error(
                            &point,
                            format!("Coordinates {what} {}: expected a number", show(a)),
                        ))
                    }
                    None => {
                        return Err(self.error(
                            &point,
                            format!("Coordinates {what} missing: expected a number"),
                        ))
                    }
                };
                *c = self.check_length(&point, what, *c, units.length, false)?;
            }
            let direction = self.real(&seg, 3, "StartDirection")? * units.angle;
            let c0 = curvature(&seg, 4, "StartRadiusOfCurvature")?;
            let c1 = curvature(&seg, 5, "EndRadiusOfCurvature")?;
            let length = self.length(&seg, 6, "SegmentLength", units.length, true)?;
            let h = match self.opt_real(&seg, 7, "GravityCenterLineHeight")? {
                Some(v) => {
                    self.check_length(&seg, "GravityCenterLineHeight", v, units.length, true)?
                }
                None => 0.0,
            };
            let kind = self.enumeration(&seg, 8, "PredefinedType")?;
            let radius = |c: f64| if c == 0.0 { 0.0 } else { 1.0 / c };
            let shaped = |start: f64, end: f64, shape: Shape| HorizontalLaw::Shaped {
                start,
                end,
                shape,
                h: 0.0,
            };
            let law = match kind {
                "LINE" => shaped(0.0, 0.0, Shape::Linear),
                "CIRCULARARC" => {
                    if c0 == 0.0 {
                        return Err(self.error(&seg, "CIRCULARARC with StartRadiusOfCurvature 0 (infinite): expected a radius ≠ 0".into()));
                    }
                    shaped(c0, c0, Shape::Linear)
                }
                "CLOTHOID" => shaped(c0, c1, Shape::Linear),
                "BLOSSCURVE" => shaped(c0, c1, Shape::Bloss),
                "COSINECURVE" => shaped(c0, c1, Shape::Cosine),
                "SINECURVE" => shaped(c0, c1, Shape::Sine),
                "HELMERTCURVE" => shaped(c0, c1, Shape::Helmert),
                // Without GravityCenterLineHeight the plain 7th-order law (h = 0), as IfcOpenShell reads it.
                "VIENNESEBEND" => HorizontalLaw::Shaped { start: c0, end: c1, shape: Shape::Viennese, h },
                "CUBIC" => {
                    if (c0 == 0.0) == (c1 == 0.0) {
                        return Err(self.error(&seg, format!(
                            "CUBIC from radius {} to {}: expected one of them 0 (a cubic parabola between a tangent and a curve; a cubic between two curves is not read, as no source agrees on its meaning)",
                            radius(c0) / units.length,
                            radius(c1) / units.length
                        )));
                    }
                    let stated = self
                        .cubic_parabola(&product, units.length, c0 != 0.0)
                        .filter(|(a, _)| a * (c1 - c0) > 0.0);
                    // An extent whose arc (a series to 9a²x⁴/10) is far from SegmentLength describes another curve.
                    let extent = stated.and_then(|(a, x)| {
                        x.filter(|x| (x * (1.0 + 0.9 * a * a * x.powi(4)) / length - 1.0).abs() <= 1e-3)
                    });
                    HorizontalLaw::Cubic {
                        start: c0,
                        end: c1,
                        coefficient: stated.map(|(a, _)| a),
                        extent,
                    }
                }
                other => {
                    return Err(self.error(&seg, format!(
                        "PredefinedType .{other}.: expected LINE, CIRCULARARC, CLOTHOID, CUBIC, HELMERTCURVE, BLOSSCURVE, COSINECURVE, SINECURVE or VIENNESEBEND"
                    )))
                }
            };
            if length == 0.0 {
                // The closing segment the concept template requires, or an empty one.
                // A closing segment at exactly (0, 0) heading east is a placeholder
                // (the Huni Valley sample writes one), not a stated end.
                let placeholder = xy == [0.0, 0.0] && direction == 0.0;
                closing = (!out.horizontal.is_empty() && !placeholder).then(|| StatedStart {
                    station,
                    point: xy,
                    direction,
                    source: seg.source(),
                });
                continue;
            }
            closing = None;
            if out.horizontal.is_empty() {
                out.origin[0] = xy[0];
                out.origin[1] = xy[1];
                out.heading = direction;
            }
            let end = station + length;
            out.horizontal.push(Element {
                start: station,
                end,
                law,
            });
            out.horizontal_types.push(kind.to_string());
            out.starts.push(StatedStart {
                station,
                point: xy,
                direction,
                source: seg.source(),
            });
            station = end;
        }
        out.end = closing;
        Ok(())
    }

    /// The vertical elements, the height at station `first` (the profile's
    /// start height carried back at its start gradient, as
    /// [`super::ImportedAlignment::track_input`] fills a gap before it),
    /// where each element comes from and the height each segment states.
    fn vertical(&self, layout: &Ent, units: &Units, first: f64) -> Result<Profile, Error> {
        let mut out = Vec::new();
        let mut sources = Vec::new();
        let mut heights = Vec::new();
        let mut kinds = Vec::new();
        let mut z = None;
        for pair in self.segments(layout, "IFCALIGNMENTVERTICALSEGMENT") {
            let (_, seg) = pair?;
            let start = self.length(&seg, 2, "StartDistAlong", units.length, false)?;
            let length = self.length(&seg, 3, "HorizontalLength", units.length, true)?;
            let height = self.length(&seg, 4, "StartHeight", units.length, false)?;
            let g0 = self.real(&seg, 5, "StartGradient")?;
            let g1 = self.real(&seg, 6, "EndGradient")?;
            let kind = self.enumeration(&seg, 8, "PredefinedType")?;
            let (t0, t1) = (g0.atan(), g1.atan());
            let law = match kind {
                "CONSTANTGRADIENT" => VerticalLaw::Arc { start: t0, end: t0 },
                // A circle in the (u, z) plane: in horizontal stationing the
                // Arc law has sin θ linear in u, which is that circle.
                "CIRCULARARC" => VerticalLaw::Arc { start: t0, end: t1 },
                "PARABOLICARC" => VerticalLaw::Parabola { start: g0, end: g1 },
                // End curvatures are filled in below, from the neighbours.
                "CLOTHOID" => VerticalLaw::Clothoid { start: t0, c_v_start: 0.0, c_v_end: 0.0 },
                other => {
                    return Err(self.error(&seg, format!(
                        "PredefinedType .{other}.: expected CONSTANTGRADIENT, CIRCULARARC, PARABOLICARC or CLOTHOID"
                    )))
                }
            };
            if z.is_none() {
                z = Some(height - g0 * (start - first));
            }
            // Every segment states its start height, a closing one (length 0) the end's.
            heights.push(StatedHeight {
                station: start,
                height,
                gradient: g0,
                source: seg.source(),
                closing: length == 0.0,
            });
            let end = start + length;
            if length == 0.0 || end <= start {
                continue;
            }
            out.push(Element { start, end, law });
            sources.push((start, seg.source()));
            kinds.push((seg.id, t1));
        }
        for i in 0..out.len() {
            let VerticalLaw::Clothoid { start: t0, .. } = out[i].law else {
                continue;
            };
            let (seg, t1) = kinds[i];
            let seg = self.get(seg).expect("read above");
            let l = out[i].length();
            // C_V of a neighbour at the joint; None where it is not a curve of known curvature.
            let neighbour = |e: Option<&Element<VerticalLaw>>, at_end: bool| -> Option<f64> {
                let e = e?;
                let v = crate::geometry::laws::Vertical::new(
                    e,
                    crate::geometry::alignment::Stationing::Horizontal,
                );
                let c = v.at(if at_end { e.end } else { e.start }).c_v;
                (c != 0.0 && !matches!(e.law, VerticalLaw::Clothoid { .. })).then_some(c)
            };
            // With C_V linear in u, sin θ1 = sin θ0 + L (c0 + c1)/2.
            let sum = 2.0 * (t1.sin() - t0.sin()) / l;
            let (c0, c1) = match (
                neighbour(i.checked_sub(1).and_then(|j| out.get(j)), true),
                neighbour(out.get(i + 1), false),
            ) {
                (Some(c0), _) => (c0, sum - c0),
                (None, Some(c1)) => (sum - c1, c1),
                // From a constant gradient (or the start).
                (None, None) => (0.0, sum),
            };
            if !(c0.is_finite() && c1.is_finite()) {
                return Err(self.error(
                    &seg,
                    "CLOTHOID: expected a finite vertical curvature".into(),
                ));
            }
            out[i].law = VerticalLaw::Clothoid {
                start: t0,
                c_v_start: c0,
                c_v_end: c1,
            };
        }
        Ok((out, z.unwrap_or(0.0), sources, heights))
    }

    /// The cant elements of `layout`, where each comes from, and the line
    /// the file cants the track about: the low rail where every segment
    /// keeps one rail at zero and raises the other (IFC's deviating
    /// elevation, (CantLeft + CantRight)/2, is then half the cant), the
    /// high rail where it lowers the other, and the centreline otherwise
    /// (±e/2 on both rails, or a mixture no one pivot describes).
    fn cant(
        &self,
        layout: &Ent,
        units: &Units,
    ) -> Result<(Vec<Element<CantLaw>>, Sources, CantPivot), Error> {
        let mut out = Vec::new();
        let mut sources = Vec::new();
        // Per segment: Some(low) where one rail is 0 at both ends and the other one-signed.
        let mut one_rail: Vec<Option<bool>> = Vec::new();
        for pair in self.segments(layout, "IFCALIGNMENTCANTSEGMENT") {
            let (_, seg) = pair?;
            let start = self.length(&seg, 2, "StartDistAlong", units.length, false)?;
            let length = self.length(&seg, 3, "HorizontalLength", units.length, true)?;
            let left0 = self.length(&seg, 4, "StartCantLeft", units.length, false)?;
            let right0 = self.length(&seg, 6, "StartCantRight", units.length, false)?;
            let end_value = |index: usize, what: &str, start: f64| -> Result<f64, Error> {
                match self.opt_real(&seg, index, what)? {
                    Some(v) => self.check_length(&seg, what, v, units.length, false),
                    None => Ok(start),
                }
            };
            let left1 = end_value(5, "EndCantLeft", left0)?;
            let right1 = end_value(7, "EndCantRight", right0)?;
            let kind = self.enumeration(&seg, 8, "PredefinedType")?;
            let (e0, e1) = (right0 - left0, right1 - left1);
            let raised = |a: f64, b: f64| {
                if a >= 0.0 && b >= 0.0 && (a > 0.0 || b > 0.0) {
                    Some(true)
                } else if a <= 0.0 && b <= 0.0 && (a < 0.0 || b < 0.0) {
                    Some(false)
                } else {
                    None
                }
            };
            if e0 != 0.0 || e1 != 0.0 {
                one_rail.push(
                    match (left0 == 0.0 && left1 == 0.0, right0 == 0.0 && right1 == 0.0) {
                        (true, false) => raised(right0, right1),
                        (false, true) => raised(left0, left1),
                        _ => None,
                    },
                );
            }
            let shape = match kind {
                "CONSTANTCANT" => Shape::Linear,
                "LINEARTRANSITION" => Shape::Linear,
                "HELMERTCURVE" => Shape::Helmert,
                "BLOSSCURVE" => Shape::Bloss,
                "COSINECURVE" => Shape::Cosine,
                "SINECURVE" => Shape::Sine,
                "VIENNESEBEND" => Shape::Viennese,
                other => {
                    return Err(self.error(&seg, format!(
                        "PredefinedType .{other}.: expected CONSTANTCANT, LINEARTRANSITION, HELMERTCURVE, BLOSSCURVE, COSINECURVE, SINECURVE or VIENNESEBEND"
                    )))
                }
            };
            let e1 = if kind == "CONSTANTCANT" { e0 } else { e1 };
            let end = start + length;
            if length == 0.0 || end <= start {
                continue;
            }
            out.push(Element {
                start,
                end,
                law: CantLaw {
                    start: e0,
                    end: e1,
                    shape,
                    polynomial: None,
                },
            });
            sources.push((start, seg.source()));
        }
        let pivot = match one_rail.first() {
            Some(&Some(low)) if one_rail.iter().all(|&r| r == Some(low)) => match low {
                true => CantPivot::LowRail,
                false => CantPivot::HighRail,
            },
            _ => CantPivot::Centreline,
        };
        Ok((out, sources, pivot))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A whole IFC file around `data` (entities #1–#9 are the project and its units).
    fn file(schema: &str, units: &str, data: &str) -> String {
        format!(
            "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition'),'2;1');\nFILE_NAME('t.ifc','',(''),(''),'','','');\nFILE_SCHEMA(('{schema}'));\nENDSEC;\nDATA;\n#1=IFCPROJECT('0',$,'P',$,$,$,$,$,#9);\n{units}\n{data}\nENDSEC;\nEND-ISO-10303-21;\n"
        )
    }

    const SI: &str = "#7=IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.);\n#8=IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.);\n#9=IFCUNITASSIGNMENT((#7,#8));";

    /// An alignment with two horizontal segments (a line and a left arc) and the closing segment,
    /// a profile and a cant layout; `seg` replaces the arc's design parameters.
    fn alignment(seg: &str) -> String {
        format!(
            "#20=IFCALIGNMENT('1',$,'Main',$,$,$,$,$);\n\
             #21=IFCALIGNMENTHORIZONTAL('2',$,$,$,$,$,$);\n\
             #22=IFCRELNESTS('3',$,$,$,#20,(#21,#41,#61));\n\
             #23=IFCRELNESTS('4',$,$,$,#21,(#30,#32,#34));\n\
             #28=IFCCARTESIANPOINT((10.,20.));\n#29=IFCCARTESIANPOINT((60.,20.));\n\
             #30=IFCALIGNMENTSEGMENT('5',$,$,$,$,$,$,#31);\n\
             #31=IFCALIGNMENTHORIZONTALSEGMENT($,$,#28,0.,0.,0.,50.,$,.LINE.);\n\
             #32=IFCALIGNMENTSEGMENT('6',$,$,$,$,$,$,#33);\n\
             {seg}\n\
             #34=IFCALIGNMENTSEGMENT('7',$,$,$,$,$,$,#35);\n\
             #35=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.5,0.,0.,0.,$,.LINE.);\n\
             #41=IFCALIGNMENTVERTICAL('8',$,$,$,$,$,$);\n\
             #42=IFCRELNESTS('9',$,$,$,#41,(#43));\n\
             #43=IFCALIGNMENTSEGMENT('10',$,$,$,$,$,$,#44);\n\
             #44=IFCALIGNMENTVERTICALSEGMENT($,$,0.,150.,12.,0.01,0.02,$,.PARABOLICARC.);\n\
             #61=IFCALIGNMENTCANT('11',$,$,$,$,$,$,1.5);\n\
             #62=IFCRELNESTS('12',$,$,$,#61,(#63));\n\
             #63=IFCALIGNMENTSEGMENT('13',$,$,$,$,$,$,#64);\n\
             #64=IFCALIGNMENTCANTSEGMENT($,$,0.,150.,0.,$,0.,0.1,.BLOSSCURVE.);"
        )
    }

    const ARC: &str =
        "#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,500.,500.,100.,$,.CIRCULARARC.);";

    fn read_str(text: &str) -> Result<ImportedFile, Error> {
        read(Path::new("t.ifc"), text)
    }

    /// The message and line of an import error.
    fn error(text: &str) -> (String, u64) {
        match read_str(text) {
            Err(Error::Input(e)) => (e.message, e.line),
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    #[test]
    fn the_cant_pivot_is_the_rail_the_file_keeps_at_zero() {
        let pivot = |cant: &str| {
            let text = alignment(ARC).replace("0.,150.,0.,$,0.,0.1,.BLOSSCURVE.", cant);
            read_str(&file("IFC4X3_ADD2", SI, &text))
                .unwrap()
                .alignments[0]
                .cant_pivot
        };
        // The right rail raised from a left rail at zero: about the low rail.
        assert_eq!(
            pivot("0.,150.,0.,$,0.,0.1,.BLOSSCURVE."),
            Some(CantPivot::LowRail)
        );
        assert_eq!(
            pivot("0.,150.,0.,0.1,0.,0.,.BLOSSCURVE."),
            Some(CantPivot::LowRail)
        );
        // One rail lowered from a rail at zero: about the high rail.
        assert_eq!(
            pivot("0.,150.,0.,-0.1,0.,0.,.BLOSSCURVE."),
            Some(CantPivot::HighRail)
        );
        assert_eq!(
            pivot("0.,150.,0.,0.,0.,-0.1,.BLOSSCURVE."),
            Some(CantPivot::HighRail)
        );
        // ±e/2 on both rails: about the centreline.
        assert_eq!(
            pivot("0.,150.,0.,-0.05,0.,0.05,.BLOSSCURVE."),
            Some(CantPivot::Centreline)
        );
    }

    #[test]
    fn reads_layouts_stations_and_signs() {
        let f = read_str(&file("IFC4X3_ADD2", SI, &alignment(ARC))).unwrap();
        assert_eq!(f.schema, "IFC4X3_ADD2");
        let a = &f.alignments[0];
        assert_eq!(a.name.as_deref(), Some("Main"));
        assert_eq!(a.source, Source::Entity { id: 20, line: 12 });
        // The zero-length closing segment is left out; stations count from 0.
        assert_eq!(a.horizontal.len(), 2);
        assert_eq!(a.horizontal_types, ["LINE", "CIRCULARARC"]);
        assert_eq!((a.horizontal[1].start, a.horizontal[1].end), (50.0, 150.0));
        assert_eq!(a.horizontal[1].law.start_curvature(), 1.0 / 500.0);
        assert_eq!(a.origin, [10.0, 20.0, 12.0]);
        assert_eq!(a.starts[1].point, [60.0, 20.0]);
        assert_eq!(a.starts[1].source, Source::Entity { id: 33, line: 21 });
        assert_eq!(
            a.vertical[0].law,
            VerticalLaw::Parabola {
                start: 0.01,
                end: 0.02
            }
        );
        // e = right − left; a missing EndCantLeft keeps the start value.
        assert_eq!(
            a.cant[0].law,
            CantLaw {
                start: 0.0,
                end: 0.1,
                shape: Shape::Bloss,
                polynomial: None,
            }
        );
        assert_eq!((a.cant[0].start, a.cant[0].end), (0.0, 150.0));
        assert_eq!(a.cant_base, Some(1.5));
        // The whole track builds, and the arc ends 100 m on, turned 0.2 rad to the left.
        let track = a
            .track_input(Path::new("t.ifc"), "t", &Default::default())
            .unwrap()
            .integrated_track();
        let p = track.position_at(150.0);
        let (x, y) = (
            60.0 + 500.0 * 0.2f64.sin(),
            20.0 + 500.0 * (1.0 - 0.2f64.cos()),
        );
        assert!((p.x - x).hypot(p.y - y) < 1e-6, "{p:?}");
        // The closing segment states the end (here at the arc's start, so it misfits by the arc's chord).
        let end = a.end.expect("the closing segment");
        assert_eq!(
            (end.station, end.point, end.direction),
            (150.0, [60.0, 20.0], 0.5)
        );
        assert_eq!(end.source, Source::Entity { id: 35, line: 23 });
        let last = a.closure(&track).pop().unwrap();
        assert!(last.is_end && (last.distance - (p.x - 60.0).hypot(p.y - 20.0)).abs() < 1e-9);
        // A closing segment at (0, 0) heading east is a placeholder, not a stated end.
        let text = file("IFC4X3_ADD2", SI, &alignment(ARC))
            .replace(
                "#35=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.5,",
                "#35=IFCALIGNMENTHORIZONTALSEGMENT($,$,#36,0.,",
            )
            .replace(
                "#41=IFCALIGNMENTVERTICAL",
                "#36=IFCCARTESIANPOINT((0.,0.));\n#41=IFCALIGNMENTVERTICAL",
            );
        assert_eq!(read_str(&text).unwrap().alignments[0].end, None);
    }

    #[test]
    fn converts_feet_and_degrees() {
        let units = "#5=IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.);\n#6=IFCMEASUREWITHUNIT(IFCLENGTHMEASURE(0.3048),#5);\n\
                     #7=IFCCONVERSIONBASEDUNIT(#4,.LENGTHUNIT.,'FOOT',#6);\n#4=IFCDIMENSIONALEXPONENTS(1,0,0,0,0,0,0);\n\
                     #3=IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.);\n#2=IFCMEASUREWITHUNIT(IFCPLANEANGLEMEASURE(0.017453292519943295),#3);\n\
                     #8=IFCCONVERSIONBASEDUNIT(#4,.PLANEANGLEUNIT.,'DEGREE',#2);\n#9=IFCUNITASSIGNMENT((#7,#8));";
        let data = alignment(
            "#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,90.,-1000.,-1000.,100.,$,.CIRCULARARC.);",
        );
        let a = &read_str(&file("IFC4X3", units, &data)).unwrap().alignments[0];
        let ft = 0.3048;
        assert_eq!(a.origin[..2], [10.0 * ft, 20.0 * ft]);
        assert!((a.origin[2] - 12.0 * ft).abs() < 1e-12);
        assert!((a.starts[1].direction - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((a.horizontal[1].law.start_curvature() + 1.0 / (1000.0 * ft)).abs() < 1e-15);
        assert!((a.horizontal[1].end - 150.0 * ft).abs() < 1e-12);
        assert!((a.cant[0].law.end - 0.1 * ft).abs() < 1e-15);
        assert!((a.cant_base.unwrap() - 1.5 * ft).abs() < 1e-15);
    }

    #[test]
    fn millimetres_by_prefix() {
        let units = "#7=IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.);\n#8=IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.);\n#9=IFCUNITASSIGNMENT((#7,#8));";
        let a = &read_str(&file("IFC4X3_RC4", units, &alignment(ARC)))
            .unwrap()
            .alignments[0];
        assert!((a.horizontal[1].end - 0.15).abs() < 1e-15);
    }

    #[test]
    fn shapes_and_cubic_by_predefined_type() {
        let seg = "#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,0.,300.,100.,1.8,.VIENNESEBEND.);";
        let a = &read_str(&file("IFC4X3", SI, &alignment(seg)))
            .unwrap()
            .alignments[0];
        assert_eq!(
            a.horizontal[1].law,
            HorizontalLaw::Shaped {
                start: 0.0,
                end: 1.0 / 300.0,
                shape: Shape::Viennese,
                h: 1.8
            }
        );
        let seg = "#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,0.,-300.,100.,$,.CUBIC.);";
        let a = &read_str(&file("IFC4X3", SI, &alignment(seg)))
            .unwrap()
            .alignments[0];
        assert_eq!(
            a.horizontal[1].law,
            HorizontalLaw::Cubic {
                start: 0.0,
                end: -1.0 / 300.0,
                coefficient: None,
                extent: None
            }
        );
        let (m, line) = error(&file(
            "IFC4X3",
            SI,
            &alignment("#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,1000.,300.,100.,$,.CUBIC.);"),
        ));
        assert!(
            m.starts_with("#33 IFCALIGNMENTHORIZONTALSEGMENT: CUBIC from radius 1000 to 300: expected one of them 0"),
            "{m}"
        );
        assert_eq!(line, 21);
    }

    #[test]
    fn a_cubic_reads_its_coefficient_and_extent_from_its_representation() {
        // From a right curve (R −288 m) to a tangent, as GeometryGym writes it: the
        // parabola runs over x ∈ [−84, 0] with a > 0 (curvature 6ax < 0 there).
        let seg = "#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,-288.,0.,84.18,$,.CUBIC.);";
        let bare = read_str(&file("IFC4X3", SI, &alignment(seg))).unwrap();
        assert_eq!(
            bare.alignments[0].horizontal[1].law,
            HorizontalLaw::Cubic {
                start: -1.0 / 288.0,
                end: 0.0,
                coefficient: None,
                extent: None
            }
        );
        let represented = alignment(seg).replace(
            "#32=IFCALIGNMENTSEGMENT('6',$,$,$,$,$,$,#33);",
            "#32=IFCALIGNMENTSEGMENT('6',$,$,$,$,$,#70,#33);\n\
             #70=IFCPRODUCTDEFINITIONSHAPE($,$,(#71));\n\
             #71=IFCSHAPEREPRESENTATION($,'Axis','Curve2D',(#72));\n\
             #72=IFCCURVESEGMENT(.CONTSAMEGRADIENTSAMECURVATURE.,$,IFCPARAMETERVALUE(-84.),IFCPARAMETERVALUE(84.),#73);\n\
             #73=IFCPOLYNOMIALCURVE($,(0.,1.),(0.,0.,0.,6.96E-06),$);",
        );
        let law = read_str(&file("IFC4X3", SI, &represented))
            .unwrap()
            .alignments[0]
            .horizontal[1]
            .law;
        assert_eq!(
            law,
            HorizontalLaw::Cubic {
                start: -1.0 / 288.0,
                end: 0.0,
                coefficient: Some(6.96e-6),
                extent: Some(84.0)
            }
        );
        // A coefficient of the wrong sense is another curve: the design parameters rule.
        let wrong = represented.replace("6.96E-06", "-6.96E-06");
        let law = read_str(&file("IFC4X3", SI, &wrong)).unwrap().alignments[0].horizontal[1].law;
        assert_eq!(law, bare.alignments[0].horizontal[1].law);
        // In millimetres, a is per mm²: 6.96e-6 /m² is 6.96e-12 /mm².
        let mm = "#7=IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.);\n#8=IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.);\n#9=IFCUNITASSIGNMENT((#7,#8));";
        let scaled = represented
            .replace("6.96E-06", "6.96E-12")
            .replace(
                "IFCPARAMETERVALUE(-84.),IFCPARAMETERVALUE(84.)",
                "IFCPARAMETERVALUE(-84000.),IFCPARAMETERVALUE(84000.)",
            )
            .replace("0.,-288.,0.,84.18,", "0.,-288000.,0.,84180.,")
            .replace("(10.,20.)", "(10000.,20000.)")
            .replace("(60.,20.)", "(60000.,20000.)")
            .replace(",50.,$,.LINE.", ",50000.,$,.LINE.")
            .replace("0.,150.,12.,", "0.,150000.,12000.,")
            .replace("0.,150.,0.,$,0.,0.1,", "0.,150000.,0.,$,0.,100.,")
            .replace(",1.5);", ",1500.);");
        let HorizontalLaw::Cubic {
            coefficient: Some(a),
            extent: Some(x),
            ..
        } = read_str(&file("IFC4X3", mm, &scaled)).unwrap().alignments[0].horizontal[1].law
        else {
            panic!("expected the stated cubic");
        };
        assert!(
            (a / 6.96e-6 - 1.0).abs() < 1e-12 && (x - 84.0).abs() < 1e-12,
            "{a} {x}"
        );
    }

    #[test]
    fn each_error_names_the_entity_and_what_was_expected() {
        let cases = [
            (file("IFC4", SI, &alignment(ARC)), "FILE_SCHEMA `IFC4`: expected one of IFC4X3, IFC4X3_ADD2, IFC4X3_RC4"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace("#33=IFCALIGNMENTHORIZONTALSEGMENT", "#99=IFCALIGNMENTHORIZONTALSEGMENT")),
                "#32 IFCALIGNMENTSEGMENT: DesignParameters #33: no such entity in the file: expected IFCALIGNMENTHORIZONTALSEGMENT"),
            (
                file("IFC4X3", SI, &alignment("#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,500.,500.,$,$,.CIRCULARARC.);")),
                "#33 IFCALIGNMENTHORIZONTALSEGMENT: SegmentLength missing ($): expected a number"),
            (
                file("IFC4X3", SI, &alignment("#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,500.,500.,-5.,$,.CIRCULARARC.);")),
                "#33 IFCALIGNMENTHORIZONTALSEGMENT: SegmentLength -5: expected a length ≥ 0"),
            (
                file("IFC4X3", SI, &alignment("#33=IFCALIGNMENTHORIZONTALSEGMENT($,$,#29,0.,500.,500.,100.,$,.SPIRAL.);")),
                "#33 IFCALIGNMENTHORIZONTALSEGMENT: PredefinedType .SPIRAL.: expected LINE, CIRCULARARC"),
            (
                file("IFC4X3", &SI.replace(".METRE.", ".GRAM."), &alignment(ARC)),
                "#7 IFCSIUNIT: Name .GRAM.: expected .METRE. for a LENGTHUNIT"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace(".PARABOLICARC.", ".ARC.")),
                "#44 IFCALIGNMENTVERTICALSEGMENT: PredefinedType .ARC.: expected CONSTANTGRADIENT"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace(".BLOSSCURVE.", ".LINEAR.")),
                "#64 IFCALIGNMENTCANTSEGMENT: PredefinedType .LINEAR.: expected CONSTANTCANT"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace("#28,0.,0.,0.", "#29,'north',0.,0.")),
                "#31 IFCALIGNMENTHORIZONTALSEGMENT: StartDirection 'north': expected a number"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace("#31);", "#29);")),
                "#30 IFCALIGNMENTSEGMENT: DesignParameters #29 is IFCCARTESIANPOINT: expected IFCALIGNMENTHORIZONTALSEGMENT"),
            (
                file("IFC4X3", SI, &alignment(ARC).replace(",1.5);", ",0.);")),
                "#61 IFCALIGNMENTCANT: RailHeadDistance 0: expected a length > 0"),
        ];
        for (text, expected) in cases {
            let (m, l) = error(&text);
            assert!(m.starts_with(expected), "got `{m}`, expected `{expected}`");
            // The line is that of the entity the message names first.
            let tag = match m.split(' ').next() {
                Some(id) if id.starts_with('#') => format!("{id}="),
                _ => "FILE_SCHEMA".to_string(),
            };
            let line = text.lines().position(|l| l.starts_with(&tag)).unwrap() as u64 + 1;
            assert_eq!(l, line, "{m}");
        }
        // Part 21 syntax errors name their line.
        let (m, line) = error(&file(
            "IFC4X3",
            SI,
            "#20=IFCALIGNMENT('1',$,'Main',$,$,$,$,$)\n#21=IFC",
        ));
        assert!(m.starts_with("not a readable IFC"), "{m}");
        assert_eq!(line, 13);
    }

    #[test]
    fn garbage_is_refused_without_panicking() {
        let good = file("IFC4X3", SI, &alignment(ARC));
        // Every prefix of a good file, and every single-byte change to a few characters.
        for cut in 0..good.len() {
            if good.is_char_boundary(cut) {
                let _ = read_str(&good[..cut]);
            }
        }
        for (i, _) in good.char_indices().step_by(7) {
            for c in ["$", "#0", "(", "1.E999", "-", "'", "*", ".X."] {
                let mut t = good.clone();
                let end = i + good[i..].chars().next().map_or(0, char::len_utf8);
                t.replace_range(i..end, c);
                if let Ok(f) = read_str(&t) {
                    for a in &f.alignments {
                        let _ = a
                            .track_input(Path::new("t.ifc"), "t", &Default::default())
                            .map(|t| t.track());
                    }
                }
            }
        }
        for text in [
            "",
            "ISO-10303-21;",
            "\u{0}\u{1}garbage",
            &"(".repeat(10_000),
        ] {
            assert!(read_str(text).is_err());
        }
    }
}
