//! Generated alignment files of a network, for the `convert` benchmark:
//! a [`main_line`](super::main_line) table laid out in the plane (tangents,
//! clothoids, circular curves, with the table's cant) and written as an
//! IFC 4.3 or a LandXML 1.2 file. The profile is flat (every θ of the table
//! is taken as 0): the files state what their horizontal and cant layouts
//! need, with each segment's stated start where the one before ends, so they
//! read without closure warnings.

use crate::input::TablePoint;

/// The rail-head distance the files state [m].
pub const CANT_BASE: f64 = 1.5;

/// One horizontal segment laid out: start point (x east, y north) and
/// heading ψ (from the x axis, counter-clockwise), length, and the signed
/// curvatures at its ends (+ to the left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laid {
    /// Station of its start [m].
    pub station: f64,
    /// Start point [m].
    pub start: [f64; 2],
    /// Heading at the start [rad].
    pub psi: f64,
    /// Length [m].
    pub length: f64,
    /// Curvature at the start and at the end [1/m].
    pub curvature: [f64; 2],
    /// Cant at the start and at the end [m], + with the right rail higher.
    pub cant: [f64; 2],
}

/// Point and heading `t` metres into a segment starting at `start`, `psi`
/// whose curvature runs linearly from `c0` to `c1` over `length`: the
/// clothoid integrals by composite 5-point Gauss–Legendre quadrature (pieces
/// of at most 25 m, far more accurate than the files' digits).
fn along(start: [f64; 2], psi: f64, c0: f64, c1: f64, length: f64, t: f64) -> ([f64; 2], f64) {
    let heading = |u: f64| psi + c0 * u + (c1 - c0) * u * u / (2.0 * length);
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let pieces = (t / 25.0).ceil().max(1.0) as usize;
    let h = t / pieces as f64;
    let [mut x, mut y] = start;
    for k in 0..pieces {
        let mid = (k as f64 + 0.5) * h;
        for (xi, wi) in X.iter().zip(W) {
            let a = heading(mid + xi * h / 2.0);
            x += wi * h / 2.0 * a.cos();
            y += wi * h / 2.0 * a.sin();
        }
    }
    ([x, y], heading(t))
}

/// The table's segments laid out from the origin, heading east.
pub fn lay_out(table: &[TablePoint]) -> Vec<Laid> {
    let (mut point, mut psi) = ([0.0, 0.0], 0.0);
    table
        .windows(2)
        .filter(|w| w[1].s > w[0].s)
        .map(|w| {
            let length = w[1].s - w[0].s;
            let laid = Laid {
                station: w[0].s - table[0].s,
                start: point,
                psi,
                length,
                curvature: [w[0].curvature, w[1].curvature],
                cant: [w[0].superelevation, w[1].superelevation],
            };
            (point, psi) = along(
                point,
                psi,
                laid.curvature[0],
                laid.curvature[1],
                length,
                length,
            );
            laid
        })
        .collect()
}

/// The end point and heading of a laid-out segment.
fn end_of(s: &Laid) -> ([f64; 2], f64) {
    along(
        s.start,
        s.psi,
        s.curvature[0],
        s.curvature[1],
        s.length,
        s.length,
    )
}

/// A radius in the file's terms: `INF` (LandXML) or 0 (IFC) for no curvature.
fn radius(c: f64) -> Option<f64> {
    (c != 0.0).then(|| 1.0 / c)
}

/// `table` as a LandXML 1.2 file of one alignment called `name`: Lines,
/// clothoid Spirals and Curves, and its cant as CantStations.
pub fn landxml(table: &[TablePoint], name: &str) -> String {
    let laid = lay_out(table);
    let total: f64 = laid.iter().map(|s| s.length).sum();
    // LandXML points are "northing easting"; directions are azimuths (from north, clockwise).
    let pt = |p: [f64; 2]| format!("{:.6} {:.6}", p[1], p[0]);
    let az = |psi: f64| {
        let a = std::f64::consts::FRAC_PI_2 - psi;
        a.rem_euclid(std::f64::consts::TAU)
    };
    let mut x = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\" version=\"1.2\">\n\
         <Units><Metric linearUnit=\"meter\" areaUnit=\"squareMeter\" volumeUnit=\"cubicMeter\" \
         angularUnit=\"radians\" directionUnit=\"radians\"/></Units>\n<Alignments>\n",
    );
    x.push_str(&format!(
        "<Alignment name=\"{name}\" length=\"{total:.6}\" staStart=\"0\">\n<CoordGeom>\n"
    ));
    for s in &laid {
        let (end, psi_end) = end_of(s);
        let [c0, c1] = s.curvature;
        let rot = if c0 + c1 >= 0.0 { "ccw" } else { "cw" };
        if c0 == 0.0 && c1 == 0.0 {
            x.push_str(&format!(
                "<Line dir=\"{:.12}\" length=\"{:.6}\"><Start>{}</Start><End>{}</End></Line>\n",
                az(s.psi),
                s.length,
                pt(s.start),
                pt(end)
            ));
        } else if c0 == c1 {
            let r = 1.0 / c0;
            let center = [s.start[0] - r * s.psi.sin(), s.start[1] + r * s.psi.cos()];
            x.push_str(&format!(
                "<Curve rot=\"{rot}\" radius=\"{:.6}\" length=\"{:.6}\" dirStart=\"{:.12}\" dirEnd=\"{:.12}\">\
                 <Start>{}</Start><Center>{}</Center><End>{}</End></Curve>\n",
                r.abs(),
                s.length,
                az(s.psi),
                az(psi_end),
                pt(s.start),
                pt(center),
                pt(end)
            ));
        } else {
            let r = |c: f64| radius(c).map_or("INF".to_string(), |r| format!("{:.6}", r.abs()));
            x.push_str(&format!(
                "<Spiral length=\"{:.6}\" rot=\"{rot}\" radiusStart=\"{}\" radiusEnd=\"{}\" spiType=\"clothoid\" \
                 dirStart=\"{:.12}\" dirEnd=\"{:.12}\"><Start>{}</Start><End>{}</End></Spiral>\n",
                s.length,
                r(c0),
                r(c1),
                az(s.psi),
                az(psi_end),
                pt(s.start),
                pt(end)
            ));
        }
    }
    x.push_str("</CoordGeom>\n");
    x.push_str(&format!("<Cant name=\"cant\" gauge=\"{CANT_BASE}\">\n"));
    let mut stations: Vec<(f64, f64)> = laid.iter().map(|s| (s.station, s.cant[0])).collect();
    if let Some(last) = laid.last() {
        stations.push((last.station + last.length, last.cant[1]));
    }
    for (station, e) in stations {
        x.push_str(&format!(
            "<CantStation station=\"{station:.6}\" appliedCant=\"{:.6}\" curvature=\"{}\"/>\n",
            (e * 1000.0).abs(),
            if e >= 0.0 { "ccw" } else { "cw" }
        ));
    }
    x.push_str("</Cant>\n</Alignment>\n</Alignments>\n</LandXML>\n");
    x
}

/// `table` as an IFC 4.3 file of one alignment called `name`: its horizontal
/// layout (LINE, CLOTHOID, CIRCULARARC) and its cant layout
/// (CONSTANTCANT, LINEARTRANSITION), in metres and radians.
pub fn ifc(table: &[TablePoint], name: &str) -> String {
    let laid = lay_out(table);
    let mut id = 0usize;
    let mut lines: Vec<String> = Vec::new();
    let mut entity = |text: String| {
        id += 1;
        lines.push(format!("#{id}={text};"));
        id
    };
    // 22-character GlobalIds, distinct within the file.
    let guid = |k: usize| format!("{:0>22}", format!("{k:X}"));
    let units = [
        entity("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)".into()),
        entity("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)".into()),
    ];
    let assignment = entity(format!("IFCUNITASSIGNMENT((#{},#{}))", units[0], units[1]));
    entity(format!(
        "IFCPROJECT('{}',$,'network',$,$,$,$,$,#{assignment})",
        guid(0)
    ));
    let alignment = entity(format!("IFCALIGNMENT('{}',$,'{name}',$,$,$,$,$)", guid(1)));
    let horizontal = entity(format!("IFCALIGNMENTHORIZONTAL('{}',$,$,$,$,$,$)", guid(2)));
    let cant = entity(format!(
        "IFCALIGNMENTCANT('{}',$,$,$,$,$,$,{CANT_BASE:.1})",
        guid(3)
    ));
    entity(format!(
        "IFCRELNESTS('{}',$,$,$,#{alignment},(#{horizontal},#{cant}))",
        guid(4)
    ));
    let r = |c: f64| radius(c).map_or("0.".to_string(), |r| format!("{r:.6}"));
    let mut h_segments = Vec::new();
    let mut c_segments = Vec::new();
    for (k, s) in laid.iter().enumerate() {
        let [c0, c1] = s.curvature;
        let kind = if c0 == 0.0 && c1 == 0.0 {
            "LINE"
        } else if c0 == c1 {
            "CIRCULARARC"
        } else {
            "CLOTHOID"
        };
        let point = entity(format!(
            "IFCCARTESIANPOINT(({:.6},{:.6}))",
            s.start[0], s.start[1]
        ));
        let params = entity(format!(
            "IFCALIGNMENTHORIZONTALSEGMENT($,$,#{point},{:.12},{},{},{:.6},$,.{kind}.)",
            s.psi,
            r(c0),
            r(c1),
            s.length
        ));
        h_segments.push(entity(format!(
            "IFCALIGNMENTSEGMENT('{}',$,$,$,$,$,$,#{params})",
            guid(10 + 2 * k)
        )));
        let [e0, e1] = s.cant;
        let side = |e: f64| (e.min(0.0).abs(), e.max(0.0));
        let ((l0, r0), (l1, r1)) = (side(e0), side(e1));
        let law = if e0 == e1 {
            "CONSTANTCANT"
        } else {
            "LINEARTRANSITION"
        };
        let params = entity(format!(
            "IFCALIGNMENTCANTSEGMENT($,$,{:.6},{:.6},{l0:.6},{l1:.6},{r0:.6},{r1:.6},.{law}.)",
            s.station, s.length
        ));
        c_segments.push(entity(format!(
            "IFCALIGNMENTSEGMENT('{}',$,$,$,$,$,$,#{params})",
            guid(11 + 2 * k)
        )));
    }
    // The closing segment: the alignment's stated end.
    if let Some(last) = laid.last() {
        let (end, psi) = end_of(last);
        let point = entity(format!("IFCCARTESIANPOINT(({:.6},{:.6}))", end[0], end[1]));
        let params = entity(format!(
            "IFCALIGNMENTHORIZONTALSEGMENT($,$,#{point},{psi:.12},0.,0.,0.,$,.LINE.)"
        ));
        h_segments.push(entity(format!(
            "IFCALIGNMENTSEGMENT('{}',$,$,$,$,$,$,#{params})",
            guid(10 + 2 * laid.len())
        )));
    }
    let list = |ids: &[usize]| {
        ids.iter()
            .map(|i| format!("#{i}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let nests_h = format!(
        "IFCRELNESTS('{}',$,$,$,#{horizontal},({}))",
        guid(5),
        list(&h_segments)
    );
    entity(nests_h);
    let nests_c = format!(
        "IFCRELNESTS('{}',$,$,$,#{cant},({}))",
        guid(6),
        list(&c_segments)
    );
    entity(nests_c);
    let mut text = String::from(
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [Alignment-basedView]'),'2;1');\n\
         FILE_NAME('network.ifc','2026-01-01T00:00:00',(''),(''),'trackprep synthetic','','');\n\
         FILE_SCHEMA(('IFC4X3_ADD2'));\nENDSEC;\nDATA;\n",
    );
    for l in lines {
        text.push_str(&l);
        text.push('\n');
    }
    text.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    text
}

/// A flat copy of `table` (every θ 0), as the files are.
pub fn flat(table: &[TablePoint]) -> Vec<TablePoint> {
    table
        .iter()
        .map(|p| TablePoint { theta: 0.0, ..*p })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_laid_out_circle_closes() {
        // A full circle of R = 100 m returns to its start, heading east again.
        let (end, psi) = along(
            [0.0, 0.0],
            0.0,
            0.01,
            0.01,
            200.0 * std::f64::consts::PI,
            200.0 * std::f64::consts::PI,
        );
        assert!(end[0].abs() < 1e-9 && end[1].abs() < 1e-9, "{end:?}");
        assert!((psi - std::f64::consts::TAU).abs() < 1e-12);
    }
}
