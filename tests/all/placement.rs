//! Stated placement (SPEC section 6, issue 29): every horizontal element of
//! a real alignment file is laid out from its own stated start, so the
//! built track passes through every stated point, with positions
//! continuous; `integrated` keeps the one curve from the first point.

use std::path::{Path, PathBuf};
use trackprep::geometry::Track;
use trackprep::input::import::{read_file, FileKind, ImportedAlignment};
use trackprep::input::{Placement, SettingsOverride, TrackInput};
use trackprep::mesh::Mesh;

fn sample(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Every alignment of `name` with its track input under `placement`.
fn inputs(name: &str, placement: Placement) -> Vec<(ImportedAlignment, TrackInput)> {
    let path = sample(name);
    let file = read_file(&path, FileKind::of(&path).unwrap()).unwrap();
    let overrides = SettingsOverride {
        placement: Some(placement),
        ..Default::default()
    };
    file.alignments
        .into_iter()
        .map(|a| {
            let input = a
                .track_input(&path, "t", &overrides)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            (a, input)
        })
        .collect()
}

/// The farthest a stated point (starts and the stated end) lies from the
/// node at its station [m], and the longest plan step between nodes [m].
fn fit(a: &ImportedAlignment, input: &TrackInput) -> (f64, f64) {
    let track = input.track();
    let mesh = Mesh::new(&track, input.settings.spacing);
    let nodes: Vec<_> = mesh.iter().collect();
    let mut far: f64 = 0.0;
    for s in a.starts.iter().chain(&a.end) {
        let k = nodes.partition_point(|n| n.state.station < s.station - 1e-9);
        let node = nodes
            .get(k)
            .filter(|n| (n.state.station - s.station).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no node at station {}", s.station));
        let d = (node.position[0] - s.point[0]).hypot(node.position[1] - s.point[1]);
        far = far.max(d);
    }
    let step = nodes
        .windows(2)
        .map(|w| (w[1].position[0] - w[0].position[0]).hypot(w[1].position[1] - w[0].position[1]))
        .fold(0.0, f64::max);
    (far, step)
}

const REAL: [&str; 10] = [
    "ifc/real/UT_AWC_1_no_geometry.ifc",
    "ifc/real/UT_AWC_2_no_geometry.ifc",
    "ifc/real/UT_AWC_3_no_geometry.ifc",
    "ifc/real/UT_AWC_4_no_geometry.ifc",
    "ifc/real/UT_AWC_6_no_geometry.ifc",
    "ifc/real/UT_AWC_7_GeometryGym.ifc",
    "ifc/real/Exit_Turnout_Huni_Valley_Station.ifc",
    "landxml/geoviite_clothoids_excerpt.xml",
    "landxml/geoviite_biquadratic_parabola_excerpt.xml",
    "landxml/geoviite_testfile_simple.xml",
];

#[test]
fn every_stated_start_of_the_real_samples_is_a_node_of_the_built_track() {
    for name in REAL {
        for (a, input) in inputs(name, Placement::Stated) {
            let (far, step) = fit(&a, &input);
            assert!(far <= 1e-6, "{name} {}: {far} m", a.label());
            // No jump: consecutive nodes no farther apart than the spacing
            // (and the blend's stretch, 1.5|δ|/L of it at most).
            assert!(
                step <= input.settings.spacing * (1.0 + 1e-4),
                "{name} {}: a step of {step} m",
                a.label()
            );
        }
    }
}

#[test]
fn integrated_placement_passes_the_stated_points_as_far_as_the_misfits_add_up() {
    // SBB UT_AWC_1: one curve from the first point ends 7.4 mm off.
    let (a, input) = inputs("ifc/real/UT_AWC_1_no_geometry.ifc", Placement::Integrated)
        .pop()
        .unwrap();
    let (far, _) = fit(&a, &input);
    assert!((0.0073..0.0074).contains(&far), "{far} m");
    let integrated = Track::integrated(&input.alignment);
    assert_eq!(input.track(), integrated);
}

#[test]
fn every_stated_start_height_of_the_ifc_samples_is_a_node_height() {
    for name in REAL.iter().filter(|n| n.ends_with(".ifc")) {
        for (a, input) in inputs(name, Placement::Stated) {
            let track = input.track();
            let nodes: Vec<_> = Mesh::new(&track, input.settings.spacing).iter().collect();
            let (first, last) = a.stations();
            for h in a.heights.iter().filter(|h| !h.closing) {
                if h.station < first || h.station > last {
                    continue;
                }
                let k = nodes.partition_point(|n| n.state.station < h.station - 1e-3);
                let node = &nodes[k];
                // Within the 1 mm a start may be moved to meet the element before.
                assert!(
                    (node.state.station - h.station).abs() < 1e-3,
                    "{name}: {} vs {}",
                    node.state.station,
                    h.station
                );
                let d = (node.position[2] - h.height).abs();
                assert!(d <= 1e-6, "{name} {}: {d} m at {}", a.label(), h.station);
            }
        }
    }
}

#[test]
fn strict_refuses_a_file_whose_segments_misfit_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = crate::util::trackprep()
        .arg("build")
        .arg(crate::util::data("import/two_alignments.xml"))
        .arg("--strict")
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("two_alignments.xml:20:")
            && err.contains("segment 2 (line 20, station 40 m) lies 0.05000 m")
            && err.contains("(--strict)"),
        "{err}"
    );
    assert!(crate::util::files_in(dir.path()).is_empty());
    // Without --strict it builds, warns and the joint where the siding's
    // second line starts carries the 5 cm its first line takes up.
    let out = crate::util::trackprep()
        .arg("build")
        .arg(crate::util::data("import/two_alignments.xml"))
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let joints = crate::util::read(&dir.path().join("two_alignments.Siding.joints.csv"));
    let row = joints.lines().nth(1).unwrap();
    assert!(
        row.ends_with(",40.0,horizontal,0.05000000000000071,0.0"),
        "{row}"
    );
}

#[test]
fn a_circular_vertical_curve_whose_radius_disagrees_is_built_with_its_length_and_grades() {
    // geoviite's testfile_simple.xml: R = 50000 m between grades 0 and
    // 0.008882 would be 444.07 m long; the file says 258.842157 m.
    let path = sample("landxml/geoviite_testfile_simple.xml");
    let out = crate::util::trackprep()
        .arg("build")
        .arg(&path)
        .arg("--out")
        .arg(tempfile::tempdir().unwrap().path())
        .args(["--warnings", "all"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`T1` (line 29): line 75: <CircCurve> of radius 50000 m")
            && err.contains("its `length` is 258.842157 m: built with the stated length and grades (radius 29144 m"),
        "{err}"
    );
    let (a, input) = inputs("landxml/geoviite_testfile_simple.xml", Placement::Stated)
        .pop()
        .unwrap();
    // The arc runs 258.842157 m along the curve, tangent to both grades.
    let v = input.alignment.vertical();
    let arc = v.iter().find(|e| (e.start - 40.09).abs() < 0.01).unwrap();
    let turn = 0.008882f64.atan();
    let r = 258.842157 / turn;
    assert!((arc.length() - r * (turn / 2.0).tan() * (1.0 + turn.cos())).abs() < 1e-3);
    assert_eq!(a.notes.len(), 2);
    // --strict refuses the file, at the curve's line.
    let dir = tempfile::tempdir().unwrap();
    let out = crate::util::trackprep()
        .arg("build")
        .arg(&path)
        .arg("--strict")
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("geoviite_testfile_simple.xml:75:"));
    assert!(crate::util::files_in(dir.path()).is_empty());
}

#[test]
fn the_ifcopenshell_bank_rule_takes_the_angle_along_the_shape_between_the_end_angles() {
    // buildingSMART TS6: a Bloss cant ramp over 100 m. By default the cant e
    // follows the shape and φ_t = asin(e/B); IfcOpenShell interpolates φ_t
    // linearly in the deviating elevation (which follows the shape) between
    // the end angles: φ_t = φ0 + (φ1 − φ0)·g(ξ).
    let name =
        "ifc/IFC-OriginalFiles/CantAlignment/TS6_Bloss_100.0_-1000_-300_-0.03_-0.1_1_Meter.ifc";
    let path = sample(name);
    let file = read_file(&path, FileKind::Ifc).unwrap();
    let a = &file.alignments[0];
    let build = |rule: Option<trackprep::input::BankInterpolation>| {
        let input = a
            .track_input(
                &path,
                "t",
                &SettingsOverride {
                    bank_interpolation: rule,
                    ..Default::default()
                },
            )
            .unwrap();
        let track = input.track();
        let nodes: Vec<_> = Mesh::new(&track, 1.0).iter().collect();
        (input.settings.cant_base, nodes)
    };
    let (b, default) = build(None);
    let (_, ifc) = build(Some(trackprep::input::BankInterpolation::IfcOpenShell));
    let ramp = a.cant.iter().find(|e| e.law.start != e.law.end).unwrap();
    let (phi0, phi1) = ((ramp.law.start / b).asin(), (ramp.law.end / b).asin());
    let mut largest: f64 = 0.0;
    for (d, i) in default.iter().zip(&ifc) {
        let u = d.state.station;
        if u < ramp.start || u > ramp.end {
            assert_eq!(
                d.state.phi_linear, i.state.phi_linear,
                "outside the ramp, at {u}"
            );
            continue;
        }
        let g = ramp.law.shape.value((u - ramp.start) / ramp.length());
        let e = ramp.law.start + (ramp.law.end - ramp.law.start) * g;
        assert!(
            (d.state.phi_linear - (e / b).asin()).abs() < 1e-12,
            "cant rule at {u}"
        );
        assert!(
            (i.state.phi_linear - (phi0 + (phi1 - phi0) * g)).abs() < 1e-12,
            "IfcOpenShell rule at {u}"
        );
        largest = largest.max((d.state.phi_linear - i.state.phi_linear).abs());
    }
    // The two differ inside the ramp by up to 1.19e-5 rad for this cant.
    assert!((1.1e-5..1.3e-5).contains(&largest), "{largest:e}");
}

#[test]
fn cant_jumps_between_stated_segments_are_reported_and_warned() {
    // SBB UT_AWC_1: #164 is typed CONSTANTCANT (its end values, 0, are not
    // read) but ramps ±0.063 m to 0 in its end values: the cant holds
    // 0.126 m and jumps to 0 where #166 starts.
    let (a, input) = inputs("ifc/real/UT_AWC_1_no_geometry.ifc", Placement::Stated)
        .pop()
        .unwrap();
    let jump = input
        .cant_closures
        .iter()
        .find(|c| c.source.to_string() == "#166")
        .unwrap();
    assert!((jump.local[0] - 0.126).abs() < 1e-12, "{jump:?}");
    let (text, warnings) =
        trackprep::input::closure::alignment_report(&a.label(), &input, 1e-3, 1e-6);
    assert!(
        text.contains("cant of #110: 23 cant joints, largest jump of e 0.1260 m"),
        "{text}"
    );
    assert!(warnings.iter().any(|w| w
        .text
        .contains("cant segment 6 (#166, station 818.91387 m) starts 0.1260 m")));
}
