//! LandXML import against public files (tests/data/landxml/README.md): the
//! integrated track must reach the points and directions each file states at
//! every element's start and at the last element's end (the closure).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use trackprep::error::Error;
use trackprep::input::import::{landxml, ImportedAlignment};

/// A file of tests/data/landxml.
fn landxml(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/landxml")
        .join(name)
}

fn read(name: &str) -> Result<trackprep::input::import::ImportedFile, Error> {
    let path = landxml(name);
    let text = std::fs::read_to_string(&path).unwrap();
    landxml::read(&path, &text)
}

/// The last `<End>` point of the CoordGeom, "N E" → (x east, y north), read
/// here independently of the reader.
fn last_end(name: &str) -> [f64; 2] {
    let text = std::fs::read_to_string(landxml(name)).unwrap();
    let geom_end = text.find("</CoordGeom>").unwrap();
    let at = text[..geom_end].rfind("<End>").unwrap() + "<End>".len();
    let stop = at + text[at..].find("</End>").unwrap();
    let v: Vec<f64> = text[at..stop]
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    [v[1], v[0]]
}

/// The largest position misfit [m] and direction misfit [rad] between the
/// integrated track and each stated start, plus the stated end point.
fn closure(a: &ImportedAlignment, path: &Path, end: [f64; 2]) -> (f64, f64) {
    let track = a
        .track_input(path, "t", &Default::default())
        .unwrap()
        .integrated_track();
    let (mut dp, mut dd) = (0.0f64, 0.0f64);
    for s in &a.starts {
        let p = track.position_at(s.station);
        dp = dp.max((p[0] - s.point[0]).hypot(p[1] - s.point[1]));
        let psi = track.state_at(s.station).psi;
        dd = dd.max(((psi - s.direction + PI).rem_euclid(2.0 * PI) - PI).abs());
    }
    let (_, last) = a.stations();
    let p = track.position_at(last);
    dp = dp.max((p[0] - end[0]).hypot(p[1] - end[1]));
    (dp, dd)
}

/// The largest misfit [m] between each element integrated alone from its
/// stated start and the start stated for the next one: the laws alone, free
/// of the rounding that accumulates along the whole alignment.
fn element_closure(a: &ImportedAlignment, path: &Path) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..a.starts.len().saturating_sub(1) {
        let s = a.starts[k];
        let one = ImportedAlignment {
            horizontal: vec![a.horizontal[k]],
            horizontal_types: vec![a.horizontal_types[k].clone()],
            starts: vec![s],
            vertical: Vec::new(),
            cant: Vec::new(),
            origin: [s.point[0], s.point[1], 0.0],
            heading: s.direction,
            ..a.clone()
        };
        let track = one
            .track_input(path, "t", &Default::default())
            .unwrap()
            .integrated_track();
        let p = track.position_at(a.horizontal[k].end);
        let next = a.starts[k + 1].point;
        worst = worst.max((p[0] - next[0]).hypot(p[1] - next[1]));
    }
    worst
}

#[test]
fn geoviite_clothoids_and_arcs_close_to_the_stated_points() {
    let name = "geoviite_clothoids_excerpt.xml";
    let file = read(name).unwrap();
    assert_eq!(file.schema, "LandXML 1.2");
    assert_eq!(file.alignments.len(), 1);
    let a = &file.alignments[0];
    assert_eq!(a.name.as_deref(), Some("1"));
    assert_eq!(a.horizontal.len(), 21);
    assert_eq!(a.cant_base, Some(1.524));
    // KA: rot="cw" radius 802 m is a right curve.
    assert!((a.horizontal[2].law.start_curvature() + 1.0 / 802.0).abs() < 1e-15);
    // The cant of that right curve (0.150 m in InfraModel's metres) is negative.
    let top = a
        .cant
        .iter()
        .find(|e| (e.start - 952.019).abs() < 1e-9)
        .unwrap();
    assert!((top.law.start + 0.150).abs() < 1e-12, "{:?}", top.law);
    // Grads: azimuth 238.048438 gon is ψ = π/2 − 238.048438·π/200.
    let psi0 = std::f64::consts::FRAC_PI_2 - 238.048438 * PI / 200.0;
    assert!(((a.heading - psi0 + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-12);
    // The last element's End is the alignment's stated end, checked with the starts.
    let end = a.end.expect("a stated end");
    assert_eq!(end.point, last_end(name));
    assert_eq!(end.station, a.stations().1);
    let (dp, dd) = closure(a, &landxml(name), last_end(name));
    let de = element_closure(a, &landxml(name));
    eprintln!("{name}: closure {dp:.6} m, {dd:.3e} rad; per element {de:.6} m");
    // The file rounds points to 1 mm (0.5 mm at best); its stations run over
    // 4.9 km, so a misfit under a few mm shows the laws are right.
    assert!(dp < 5e-3, "position closure {dp} m");
    assert!(dd < 5e-6, "direction closure {dd} rad");
    // Element by element the misfit is the file's own 1 mm rounding of
    // lengths (Line S: length 772.019 m, Start→End 772.0195 m) and points.
    assert!(de < 1e-3, "per-element closure {de} m");
}

#[test]
fn a_biquadratic_parabola_closes_on_its_stated_end_as_the_polynomial_run_along_the_curve() {
    // Q141 of geoviite's test plan: 240 m from a tangent to R = 1201.6 m (ccw).
    // Laid out as Helmert's law along the arc it would end 15.6 mm and
    // 5.1e-4 rad off its stated End; as the biquadratic parabola y(x) run
    // along the curve for its 240 m it closes to the file's 1 mm rounding.
    let name = "geoviite_biquadratic_parabola_excerpt.xml";
    let file = read(name).unwrap();
    let a = &file.alignments[0];
    assert_eq!(a.horizontal_types, ["Spiral biquadraticParabola"]);
    assert_eq!(
        a.horizontal[0].law,
        trackprep::geometry::alignment::HorizontalLaw::BiquadraticParabola {
            start: 0.0,
            end: 1.0 / 1201.6
        }
    );
    let (dp, dd) = closure(a, &landxml(name), last_end(name));
    assert!(dp < 1e-3 && dd < 1e-7, "{dp} m, {dd} rad");
    let track = a
        .track_input(&landxml(name), "t", &Default::default())
        .unwrap()
        .integrated_track();
    let end = a.closure(&track).pop().unwrap();
    assert!(end.is_end && end.local[1].abs() < 1e-7, "{end:?}");
    // Read as Helmert's law instead, the same element misses its End.
    let mut helmert = a.clone();
    helmert.horizontal[0].law = trackprep::geometry::alignment::HorizontalLaw::Shaped {
        start: 0.0,
        end: 1.0 / 1201.6,
        shape: trackprep::geometry::shape::Shape::Helmert,
        h: 0.0,
    };
    let track = helmert
        .track_input(&landxml(name), "t", &Default::default())
        .unwrap()
        .integrated_track();
    let end = helmert.closure(&track).pop().unwrap();
    assert!(
        (0.015..0.016).contains(&end.distance) && (5.0e-4..5.2e-4).contains(&end.direction.abs()),
        "{end:?}"
    );
}

#[test]
fn geoviite_simple_file_with_an_inconsistent_profile_is_read_with_its_stated_lengths() {
    // The anonymised file keeps the CircCurve radius and length of curves
    // whose neighbouring PVIs were removed: they no longer fit the grades.
    // Read with the stated length and grades (issue 29), and said so; the
    // --strict refusal is tested in placement.rs.
    let name = "geoviite_testfile_simple.xml";
    let file = read(name).unwrap();
    let notes = &file.alignments[0].notes;
    let (source, text) = &notes[0];
    assert!(
        text.contains("CircCurve") && text.contains("444.07"),
        "{text}"
    );
    assert_eq!(
        *source,
        trackprep::input::import::Source::Element {
            line: 75,
            column: 11
        }
    );
}
