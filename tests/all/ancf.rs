//! The ANCF mesh export (`build --ancf`, SPEC section 7): the nodal
//! coordinates against the node file, and the stated element errors against
//! the deviations measured between the element and the exact track.

use crate::util;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};
use trackprep::build::{Build, OutputOptions};
use trackprep::geometry::{Limit, Track};
use trackprep::input::SettingsOverride;
use trackprep::mesh::{Mesh, Node};

/// Stations within an element where the deviation is measured, as fractions of it.
const PROBES: [f64; 5] = [0.125, 0.3125, 0.5, 0.6875, 0.875];

/// The rows of an ANCF file: 15 numbers each, NaN where empty.
fn read_ancf(path: &Path) -> Vec<[f64; 15]> {
    let text = util::read(path);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("s,x,y,z,rx_x,rx_y,rx_z,ry_x,ry_y,ry_z,rz_x,rz_y,rz_z,error_centre,error_rail")
    );
    lines
        .map(|l| {
            let mut row = [f64::NAN; 15];
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), 15, "{l}");
            for (v, f) in row.iter_mut().zip(fields) {
                if !f.is_empty() {
                    assert!(f.contains('.') || f.contains('e'), "{f}: a float");
                    *v = f.parse().unwrap();
                }
            }
            row
        })
        .collect()
}

fn vector(row: &[f64; 15], k: usize) -> Vector3<f64> {
    Vector3::new(row[k], row[k + 1], row[k + 2])
}

/// The deviations of one element measured at a probe: centreline, and the worse rail.
#[derive(Debug, Clone, Copy, Default)]
struct Deviation {
    centre: f64,
    rail: f64,
}

/// The element from rows `ra` to `rb` (nodes `a`, `b` of `track`) against
/// the exact track at fraction `p` of its stations: its cubic Hermite
/// centreline and its rail lines (the lateral gradient interpolated
/// linearly), computed here from the file's coordinates, against the
/// track's position and lateral axis at that station.
fn deviation(
    track: &Track,
    a: &Node,
    b: &Node,
    ra: &[f64; 15],
    rb: &[f64; 15],
    p: f64,
) -> Deviation {
    let segment = &track.segments()[a.segment];
    let ta = a.state.station - segment.station_start;
    let tb = if b.segment == a.segment {
        b.state.station - segment.station_start
    } else {
        segment.length()
    };
    let t = ta + p * (tb - ta);
    let h = rb[0] - ra[0];
    let u = (segment.s_at(t) - ra[0]) / h;
    let (h00, h10) = (
        2.0 * u.powi(3) - 3.0 * u * u + 1.0,
        u.powi(3) - 2.0 * u * u + u,
    );
    let (h01, h11) = (-2.0 * u.powi(3) + 3.0 * u * u, u.powi(3) - u * u);
    let element = vector(ra, 1) * h00
        + vector(ra, 4) * (h * h10)
        + vector(rb, 1) * h01
        + vector(rb, 4) * (h * h11);
    let lateral = vector(ra, 7) * (1.0 - u) + vector(rb, 7) * u;
    // The track integrated from node A, as the mesh integrates it node to node.
    let exact = Vector3::from(a.position) + segment.displacement_from(ta, t, a.state.psi);
    let psi = a.state.psi + segment.heading_change(ta, t);
    let state = segment.state_with_heading(t, psi, Limit::Right, 9.81);
    let [w, i, j, k] = state.quaternion;
    let frame =
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(w, i, j, k)).to_rotation_matrix();
    let n = frame.matrix().column(1).into_owned();
    let half = track.settings().cant_base / 2.0;
    let rail =
        |side: f64| ((element + lateral * (side * half)) - (exact + n * (side * half))).norm();
    Deviation {
        centre: (element - exact).norm(),
        rail: rail(1.0).max(rail(-1.0)),
    }
}

/// How the stated errors of a track's elements compare with the measured ones.
#[derive(Debug, Default)]
struct Comparison {
    elements: usize,
    /// Elements whose measured deviation is above the rounding floor, and the
    /// smallest and largest ratio stated / measured among them.
    centre: (usize, f64, f64),
    rail: (usize, f64, f64),
    largest: (f64, f64, f64, f64),
    failures: Vec<String>,
}

/// How well the exact track is known within an element: the distance
/// between node B and the track integrated from node A to it (as the probes
/// are), four times over, and the rounding of the coordinates. Below it a
/// measured deviation says nothing.
fn noise(track: &Track, a: &Node, b: &Node) -> f64 {
    let segment = &track.segments()[a.segment];
    let ta = a.state.station - segment.station_start;
    let tb = if b.segment == a.segment {
        b.state.station - segment.station_start
    } else {
        segment.length()
    };
    let reached = Vector3::from(a.position) + segment.displacement_from(ta, tb, a.state.psi);
    let r = Vector3::from(a.position).norm();
    4.0 * (reached - Vector3::from(b.position)).norm() + 1e-12 + 8.0 * f64::EPSILON * r
}

/// Builds `input` with `--ancf` at `spacing` and compares every element's stated errors with the measured ones.
fn compare(input: &Path, spacing: Option<f64>) -> Comparison {
    let dir = tempfile::tempdir().unwrap();
    // One integrated curve: stated placement's blend turns the tangent by up
    // to 1.5|δ|/L, which the node frames (and so the nodal gradients) leave
    // out (docs/import.md, "Placement"), so the errors stated here hold for
    // the integrated track only.
    let overrides = SettingsOverride {
        spacing,
        placement: Some(trackprep::input::Placement::Integrated),
        ..Default::default()
    };
    let built = Build::new(input)
        .overrides(overrides)
        .out_dir(dir.path())
        .output(OutputOptions {
            ancf: true,
            ..Default::default()
        })
        .run()
        .unwrap();
    let (inputs, _) = trackprep::input::read_tracks(input, &overrides, None).unwrap();
    let mut c = Comparison {
        centre: (0, f64::INFINITY, 0.0),
        rail: (0, f64::INFINITY, 0.0),
        ..Default::default()
    };
    for (outcome, input) in built.outcomes.iter().zip(&inputs) {
        let path = outcome
            .written
            .iter()
            .find(|p| p.to_string_lossy().ends_with(".ancf.csv"))
            .unwrap();
        let rows = read_ancf(path);
        let track = input.track();
        let mesh = Mesh::new(&track, input.settings.spacing);
        let nodes: Vec<Node> = mesh.iter().collect();
        assert_eq!(rows.len(), nodes.len());
        for (i, pair) in nodes.windows(2).enumerate() {
            let (ra, rb) = (&rows[i], &rows[i + 1]);
            let stated = (ra[13], ra[14]);
            let mut measured = Deviation::default();
            let tol = noise(&track, &pair[0], &pair[1]);
            for p in PROBES {
                let d = deviation(&track, &pair[0], &pair[1], ra, rb, p);
                if d.centre > stated.0 + tol || d.rail > stated.1 + tol {
                    c.failures.push(format!(
                        "{}: element {i} at s = {}: measured {:?} at {p} above the stated {stated:?}",
                        input.name, ra[0], d
                    ));
                }
                measured.centre = measured.centre.max(d.centre);
                measured.rail = measured.rail.max(d.rail);
            }
            for (slot, stated, measured) in [
                (&mut c.centre, stated.0, measured.centre),
                (&mut c.rail, stated.1, measured.rail),
            ] {
                if stated > 2.0 * measured + tol {
                    c.failures.push(format!(
                        "{}: element {i} at s = {}: stated {stated:e} more than twice the measured {measured:e}",
                        input.name, ra[0]
                    ));
                }
                if measured > 10.0 * tol {
                    let ratio = stated / measured;
                    *slot = (slot.0 + 1, slot.1.min(ratio), slot.2.max(ratio));
                }
            }
            c.largest.0 = c.largest.0.max(stated.0);
            c.largest.1 = c.largest.1.max(measured.centre);
            c.largest.2 = c.largest.2.max(stated.1);
            c.largest.3 = c.largest.3.max(measured.rail);
            c.elements += 1;
        }
        assert!(rows.last().unwrap()[13].is_nan() && rows.last().unwrap()[14].is_nan());
    }
    c
}

/// A 400 m line: tangent, a 100 m transition to R 300 m with 120 mm of cant
/// and θ from 0 to 0.01, 100 m of curve, the transition back, tangent; the
/// transitions in `shape` (the cant in `cant_shape`), the vertical law `vertical`.
fn shaped_table(shape: &str, cant_shape: &str, vertical: &str, stationing: &str) -> String {
    let law = format!(
        "transition = \"{shape}\"\ncant_transition = \"{cant_shape}\"\nvertical = \"{vertical}\"\n"
    );
    format!(
        "[settings]\nstationing = \"{stationing}\"\n\
         [[points]]\ns = 0\ncurvature = 0\nsuperelevation = 0\ntheta = 0\n\
         [[points]]\ns = 50\ncurvature = 0\nsuperelevation = 0\ntheta = 0\n{law}\
         [[points]]\ns = 150\ncurvature = 0.0033333333333333335\nsuperelevation = 0.12\ntheta = 0.01\nvertical = \"{vertical}\"\n\
         [[points]]\ns = 250\ncurvature = 0.0033333333333333335\nsuperelevation = 0.12\ntheta = 0.01\n{law}\
         [[points]]\ns = 350\ncurvature = 0\nsuperelevation = 0\ntheta = 0\n\
         [[points]]\ns = 400\ncurvature = 0\nsuperelevation = 0\ntheta = 0\n"
    )
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The shipped examples: Table 1, the 160 km/h line (a linear cant ramp on
/// a clothoid), an IFC file of each horizontal shape, cant shape and
/// vertical law of tests/data (horizontal stationing), LandXML's clothoids
/// and biquadratic parabolas, and a LandXML file of two alignments.
const SHIPPED: [&str; 16] = [
    "data/table1.toml",
    "data/check/line_160.toml",
    "data/import/two_alignments.xml",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/BlossCurve_100.0_300_1000_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/CosineCurve_100.0_-1000_-300_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/HelmertCurve_100.0_300_1000_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/SineCurve_100.0_300_inf_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/Cubic_100.0_inf_300_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/HorizontalAlignment/Clothoid_100.0_inf_300_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/CantAlignment/TS1_VienneseBend_100.0_inf_300_0_0.1_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/CantAlignment/TS6_Bloss_100.0_-1000_-300_-0.03_-0.1_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/CantAlignment/TS7_Clothoid_100.0_300_1000_0.1_0.03_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/VerticalAlignment/ParabolicArc_100.0_10.0_0.5_1.0_1_Meter.ifc",
    "tests/data/ifc/IFC-OriginalFiles/VerticalAlignment/CircularArc_100.0_10.0_0.0_0.5_1_Meter.ifc",
    "tests/data/landxml/geoviite_biquadratic_parabola_excerpt.xml",
    "tests/data/landxml/geoviite_clothoids_excerpt.xml",
];

/// Asserts that every element's stated errors bound the measured deviations
/// and are within twice the largest of them, and that enough elements were
/// measured above the noise to say so.
fn assert_bounded(name: &str, c: &Comparison, centre_measured: bool) {
    assert!(
        c.failures.is_empty(),
        "{name}: {} failures:\n{}",
        c.failures.len(),
        c.failures[..c.failures.len().min(10)].join("\n")
    );
    assert!(c.rail.0 > 0, "{name}: no rail deviation above the noise");
    assert!(c.rail.2 <= 2.0, "{name}: {c:?}");
    if centre_measured {
        assert!(
            c.centre.0 > 0,
            "{name}: no centreline deviation above the noise"
        );
        assert!(c.centre.2 <= 2.0, "{name}: {c:?}");
    }
}

/// The stated errors are honest and tight on every shipped example, at its
/// own spacing (1 m) and at 5 m.
#[test]
fn stated_errors_bound_the_measured_ones_on_the_shipped_examples() {
    for input in SHIPPED {
        for spacing in [None, Some(5.0)] {
            // 4,877 elements at 1 m, as many as all the others: at 5 m only.
            if spacing.is_none() && input.ends_with("geoviite_clothoids_excerpt.xml") {
                continue;
            }
            let c = compare(&repo(input), spacing);
            // Far from the origin (LandXML's national grid, 6.7e6 m) the
            // centreline's deviation is below the coordinates' rounding, and
            // on the 160 km/h line's gentle curve at 1 m it is 3e-11 m.
            let centre =
                !(input.contains("geoviite") || (spacing.is_none() && input.contains("line_160")));
            assert_bounded(&format!("{input} at {spacing:?}"), &c, centre);
        }
    }
}

/// Every transition shape and vertical law in both stationings, at 2 m and
/// at 7.3 m (where the kinks of the Helmert and biquadratic laws fall
/// inside elements), with the cant in a shape of its own.
#[test]
fn every_shape_and_kink_is_bounded_within_twice() {
    let dir = tempfile::tempdir().unwrap();
    let shapes = [
        ("clothoid", "linear"),
        ("bloss", "bloss"),
        ("cosine", "cosine"),
        ("sine", "sine"),
        ("helmert", "helmert"),
        ("viennese", "viennese"),
        ("cubic", "linear"),
        ("biquadratic_parabola", "helmert"),
    ];
    for (shape, cant) in shapes {
        for (vertical, stationing) in [("arc", "arc"), ("parabola", "horizontal")] {
            let name = format!("{shape}_{vertical}_{stationing}");
            let path = util::write(
                dir.path(),
                &format!("{name}.toml"),
                &shaped_table(shape, cant, vertical, stationing),
            );
            for spacing in [Some(2.0), Some(7.3)] {
                let c = compare(&path, spacing);
                assert_bounded(&format!("{name} at {spacing:?}"), &c, true);
                assert!(c.largest.2 > 1e-6, "{name}: {c:?}");
            }
        }
    }
}

/// The centreline's error goes as h⁴, the rails' as h²: Table 1's curve
/// (R = 350 m, e = 38.1 mm, θ = 0.005) and spiral at spacings h and h/2.
#[test]
fn the_errors_scale_as_the_fourth_and_second_power_of_the_spacing() {
    let largest_in = |spacing: f64, kind: &str| {
        let dir = tempfile::tempdir().unwrap();
        util::trackprep()
            .args([
                "build",
                "--ancf",
                "--quiet",
                "--spacing",
                &spacing.to_string(),
                "--out",
            ])
            .arg(dir.path())
            .arg(util::data("table1.toml"))
            .assert()
            .success();
        let rows = read_ancf(&dir.path().join("table1.ancf.csv"));
        let nodes = util::read(&dir.path().join("table1.nodes.csv"));
        let kinds: Vec<String> = nodes
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().to_string())
            .collect();
        rows.iter()
            .zip(&kinds)
            .filter(|(r, k)| k.as_str() == kind && !r[13].is_nan())
            .fold((0.0f64, 0.0f64), |m, (r, _)| {
                (m.0.max(r[13]), m.1.max(r[14]))
            })
    };
    for kind in ["curve", "spiral"] {
        let (coarse, fine) = (largest_in(2.0, kind), largest_in(1.0, kind));
        let (centre, rail) = (coarse.0 / fine.0, coarse.1 / fine.1);
        // The intervals are not exactly halved (ceil(L/h)), hence the margins.
        assert!(
            (12.0..20.0).contains(&centre),
            "{kind}: centre ratio {centre}"
        );
        assert!((3.4..4.6).contains(&rail), "{kind}: rail ratio {rail}");
    }
}

/// The nodal coordinates are the node file's: the same s and position, bit
/// for bit, and the columns of its quaternion's frame to 1e-12; the last
/// node has no element. With arc and with horizontal stationing.
#[test]
fn the_nodal_coordinates_are_the_node_files_position_and_track_frame() {
    let inputs = [
        util::data("table1.toml"),
        repo("tests/data/ifc/IFC-OriginalFiles/CantAlignment/TS1_VienneseBend_100.0_inf_300_0_0.1_1_Meter.ifc"),
    ];
    for input in inputs {
        let dir = tempfile::tempdir().unwrap();
        let out = util::trackprep()
            .args(["build", "--ancf", "--out"])
            .arg(dir.path())
            .arg(&input)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let stdout = String::from_utf8(out).unwrap();
        let stem = input.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(stdout.contains(&format!("{stem}.ancf.csv")), "{stdout}");
        assert!(
            stdout.contains("ANCF elements: stated error at most"),
            "{stdout}"
        );
        let rows = read_ancf(&dir.path().join(format!("{stem}.ancf.csv")));
        let nodes = util::read(&dir.path().join(format!("{stem}.nodes.csv")));
        let nodes: Vec<Vec<&str>> = nodes
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows.len(), nodes.len());
        let mut frame_error = 0.0f64;
        for (row, node) in rows.iter().zip(&nodes) {
            let value = |k: usize| node[k].parse::<f64>().unwrap();
            // s, then x, y, z (columns 0 and 2–4 of nodes.csv).
            for (a, k) in [(0, 0), (1, 2), (2, 3), (3, 4)] {
                assert_eq!(
                    row[a].to_bits(),
                    value(k).to_bits(),
                    "column {a} at s = {}",
                    row[0]
                );
            }
            let q = UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
                value(21),
                value(22),
                value(23),
                value(24),
            ));
            let frame = q.to_rotation_matrix();
            for (c, k) in [(0, 4), (1, 7), (2, 10)] {
                let column = frame.matrix().column(c).into_owned();
                frame_error = frame_error.max((vector(row, k) - column).norm());
            }
            assert!((vector(row, 4).norm() - 1.0).abs() < 1e-15);
            assert!(vector(row, 4).dot(&vector(row, 7)).abs() < 1e-15);
            assert!((vector(row, 4).cross(&vector(row, 7)) - vector(row, 10)).norm() < 1e-15);
        }
        assert!(frame_error < 1e-12, "{frame_error}");
        let (last, rest) = rows.split_last().unwrap();
        assert!(last[13].is_nan() && last[14].is_nan());
        assert!(rest
            .iter()
            .all(|r| r[13] >= 0.0 && r[14] >= r[13] && r[14].is_finite()));
    }
}

/// The element frame is continuous at joints, where the Frenet frame
/// jumps: the track frame's left-hand limit at each joint of Table 1 is the
/// node's (right-hand) frame, while the Frenet normal turns by up to π/2.
#[test]
fn the_element_frame_is_continuous_across_joints() {
    let input =
        trackprep::input::read_track(&util::data("table1.toml"), &SettingsOverride::default())
            .unwrap();
    let track = input.track();
    let mesh = Mesh::new(&track, 1.0);
    let nodes: Vec<Node> = mesh.iter().collect();
    let mut frenet_turn = 0.0f64;
    for k in 1..track.segments().len() {
        let (left, right) = track.joint_limits(k).unwrap();
        let node = nodes
            .iter()
            .find(|n| n.segment == k && n.state.station == track.segments()[k].station_start)
            .unwrap();
        let coordinates = trackprep::ancf::NodeCoordinates::of(node);
        let frame = |s: &trackprep::geometry::State| {
            let [w, i, j, k] = s.quaternion;
            UnitQuaternion::new_normalize(nalgebra::Quaternion::new(w, i, j, k))
                .to_rotation_matrix()
        };
        let f = frame(&left);
        for (c, g) in [
            (0, coordinates.r_x),
            (1, coordinates.r_y),
            (2, coordinates.r_z),
        ] {
            assert!(
                (f.matrix().column(c).into_owned() - g).norm() < 1e-12,
                "joint {k}"
            );
        }
        frenet_turn =
            frenet_turn.max(Vector3::from(left.normal).angle(&Vector3::from(right.normal)));
    }
    assert!(frenet_turn > 1.5, "{frenet_turn}");
}

/// The element's shape functions as the library gives them reproduce the
/// nodes and the Hermite centreline the tests measure.
#[test]
fn the_library_element_is_the_measured_element() {
    let input =
        trackprep::input::read_track(&util::data("table1.toml"), &SettingsOverride::default())
            .unwrap();
    let track = input.track();
    let nodes: Vec<Node> = Mesh::new(&track, 3.0).iter().collect();
    let (a, b) = (&nodes[12], &nodes[13]);
    let element = trackprep::ancf::Element {
        a: trackprep::ancf::NodeCoordinates::of(a),
        b: trackprep::ancf::NodeCoordinates::of(b),
    };
    let row = |n: &trackprep::ancf::NodeCoordinates| {
        let mut r = [f64::NAN; 15];
        r[0] = n.s;
        for (k, v) in [(1, n.r), (4, n.r_x), (7, n.r_y), (10, n.r_z)] {
            r[k..k + 3].copy_from_slice(v.as_slice());
        }
        r
    };
    let (ra, rb) = (row(&element.a), row(&element.b));
    assert_eq!(element.point(0.0, 0.0, 0.0), element.a.r);
    assert!((element.point(element.length(), 0.0, 0.0) - element.b.r).norm() < 1e-12);
    let half = input.settings.cant_base / 2.0;
    let segment = &track.segments()[a.segment];
    let ta = a.state.station - segment.station_start;
    for p in PROBES {
        let d = deviation(&track, a, b, &ra, &rb, p);
        let x = p * element.length();
        let exact = Vector3::from(a.position) + segment.displacement_from(ta, ta + x, a.state.psi);
        assert!(((element.point(x, 0.0, 0.0) - exact).norm() - d.centre).abs() < 1e-12);
        // Across the element, r_y interpolated linearly in x.
        let lateral = element.a.r_y * (1.0 - p) + element.b.r_y * p;
        let across = element.point(x, half, 0.0) - element.point(x, 0.0, 0.0);
        assert!((across - lateral * half).norm() < 1e-14);
        let up = element.point(x, 0.0, 0.1) - element.point(x, 0.0, 0.0);
        assert!((up - (element.a.r_z * (1.0 - p) + element.b.r_z * p) * 0.1).norm() < 1e-14);
    }
}
