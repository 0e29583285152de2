//! IFC 4.3 import against the buildingSMART alignment test set: each
//! business-logic file read, its track built, and the positions (plan and
//! height) and the cant checked at every station of the expected values
//! that come with it.
//!
//! A few files of the set ship in tests/data/ifc (expected values every
//! 10th metre); set TRACKPREP_BSI_ALIGNMENT_TESTSET to the set's
//! `alignment_testset` folder to check every file at every station.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use trackprep::geometry::Track;
use trackprep::input::import::{ifc, ImportedFile};

use crate::util;

/// The test set: the full one where given, else the excerpt.
fn testset() -> (PathBuf, bool) {
    match std::env::var_os("TRACKPREP_BSI_ALIGNMENT_TESTSET") {
        Some(p) => (PathBuf::from(p), true),
        None => (
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ifc"),
            false,
        ),
    }
}

fn import(path: &Path) -> ImportedFile {
    let text = std::fs::read_to_string(path).unwrap();
    ifc::read(path, &text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn track(path: &Path) -> Track {
    let file = import(path);
    assert_eq!(file.alignments.len(), 1, "{}", path.display());
    file.alignments[0]
        .track_input(path, "case", &Default::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .track()
}

/// Rows of numbers of a text file, lines that are not all numbers skipped.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            l.split_whitespace()
                .map(|v| v.parse().ok())
                .collect::<Option<Vec<f64>>>()
        })
        .filter(|r| !r.is_empty())
        .collect()
}

/// The cant e at `station` of a track.
fn cant_at(track: &Track, station: f64) -> f64 {
    let seg = track.segment_at(station);
    seg.cant_at(station - seg.station_start)
}

/// An expected file's name without its kind suffix and the `CantAlignment_` prefix.
fn case_stem(path: &Path) -> (String, &'static str) {
    let stem = path.file_stem().unwrap().to_string_lossy();
    let stem = stem.trim_start_matches("CantAlignment_");
    let (stem, kind) = match stem.rsplit_once('-') {
        Some((s, "H" | "h")) => (s, "plan"),
        Some((s, "2CS")) => (s, "cant"),
        _ => (stem, "plan"),
    };
    (stem.to_string(), kind)
}

/// Cant files whose IFC puts the cant on the other rail than the file name
/// and the expected values say (checked by hand: the expected values are
/// e0 + Δe·g(ξ) with the name's values; the IFC states other ones).
const RAIL_SWAPPED: [&str; 6] = [
    "TS7_Bloss_100.0_300_1000_0.1_0.03_1_Meter",
    "TS7_Clothoid_100.0_300_1000_0.1_0.03_1_Meter",
    "TS7_Cosine_100.0_300_1000_0.1_0.03_1_Meter",
    "TS7_Sine_100.0_300_1000_0.1_0.03_1_Meter",
    "TS5_Cosine_100.0_1000_300_0.03_0.1_1_Meter",
    "TS3_Sine_100.0_300_inf_0.1_0_1_Meter",
];

#[derive(Default)]
struct Worst {
    value: f64,
    at: String,
    count: usize,
}

impl Worst {
    fn add(&mut self, d: f64, at: impl FnOnce() -> String) {
        self.count += 1;
        if d > self.value || d.is_nan() {
            self.value = d;
            self.at = at();
        }
    }
}

#[test]
fn plan_and_cant_follow_the_domain_expert_values() {
    let (set, full) = testset();
    let originals = set.join("IFC-OriginalFiles");
    let mut plan: BTreeMap<&str, Worst> = BTreeMap::new();
    let mut cant = Worst::default();
    let mut swapped_seen = 0;
    for ifc_path in util::files_under(&originals, "ifc") {
        let rel = ifc_path.strip_prefix(&originals).unwrap();
        let parts: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        let folder = if parts[0] == "CantAlignment" && parts[1] == "Extra" {
            "Extra"
        } else if parts.len() == 2 {
            parts[0].as_str()
        } else {
            continue;
        };
        let stem = ifc_path.file_stem().unwrap().to_string_lossy().into_owned();
        if stem.starts_with("Cubic") {
            // The published Cubic values are copies of the clothoid's: see the_cubic_is_the_cubic_parabola.
            continue;
        }
        let expected: Vec<(PathBuf, &str)> =
            util::files_under(&set.join("DomainExpert").join(folder), "txt")
                .into_iter()
                .filter_map(|p| {
                    let (s, kind) = case_stem(&p);
                    (s == stem).then_some((p, kind))
                })
                .collect();
        if expected.is_empty() {
            continue;
        }
        let track = track(&ifc_path);
        let ty = import(&ifc_path).alignments[0].horizontal_types[0].clone();
        let ty: &'static str = Box::leak(ty.into_boxed_str());
        for (path, kind) in expected {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if kind == "plan" {
                let w = plan.entry(ty).or_default();
                for r in rows(&path) {
                    let p = track.position_at(r[0]);
                    w.add((p.x - r[1]).hypot(p.y - r[2]), || {
                        format!("{name} at {} m", r[0])
                    });
                }
            } else if RAIL_SWAPPED.contains(&stem.as_str()) {
                // The published values disagree with the file by more than a millimetre.
                let off = rows(&path)
                    .iter()
                    .map(|r| (cant_at(&track, r[0]) - r[1]).abs())
                    .fold(0.0, f64::max);
                assert!(
                    off > 1e-3,
                    "{name}: expected the known rail swap, found agreement to {off} m"
                );
                swapped_seen += 1;
            } else {
                for r in rows(&path) {
                    cant.add((cant_at(&track, r[0]) - r[1]).abs(), || {
                        format!("{name} at {} m", r[0])
                    });
                }
            }
        }
    }
    for (ty, w) in &plan {
        eprintln!(
            "{ty}: {} stations, largest position error {:.2e} m ({})",
            w.count, w.value, w.at
        );
    }
    eprintln!(
        "cant: {} stations, largest error {:.2e} m ({}); {swapped_seen} rail-swapped files ({})",
        cant.count,
        cant.value,
        cant.at,
        if full { "full set" } else { "excerpt" }
    );
    for ty in [
        "CLOTHOID",
        "BLOSSCURVE",
        "COSINECURVE",
        "SINECURVE",
        "HELMERTCURVE",
        "VIENNESEBEND",
    ] {
        let w = plan
            .get(ty)
            .unwrap_or_else(|| panic!("no {ty} case found in {}", set.display()));
        assert!(w.count >= 10, "{ty}: only {} stations", w.count);
        assert!(
            w.value <= 1e-6,
            "{ty}: position off by {} m at {}",
            w.value,
            w.at
        );
    }
    assert!(cant.count >= 10, "only {} cant stations", cant.count);
    // The expected cant is written with 10 decimals.
    assert!(
        cant.value <= 1e-9,
        "cant off by {} m at {}",
        cant.value,
        cant.at
    );
    assert!(swapped_seen >= 1, "no rail-swapped file checked");
}

#[test]
fn profiles_follow_the_toolbox_heights() {
    // The set has no domain-expert profile values; the RDF toolbox's
    // evaluation of the generated geometry is checked against the EN 13803
    // formulas instead (circle in (u, z), parabola in u): it agrees to 1e-12.
    let (set, _) = testset();
    let mut checked = BTreeMap::new();
    for ifc_path in util::files_under(&set.join("IFC-OriginalFiles/VerticalAlignment"), "ifc") {
        let stem = ifc_path.file_stem().unwrap().to_string_lossy().into_owned();
        let ty = stem.split('_').next().unwrap().to_string();
        let expected = set
            .join("ToolboxProcessed/VerticalAlignment")
            .join(&ty)
            .join(format!("{stem}.txt"));
        if !expected.exists() {
            continue;
        }
        // Four columns: sample, u, y, z.
        let rows: Vec<Vec<f64>> = rows(&expected)
            .into_iter()
            .filter(|r| r.len() == 4)
            .collect();
        if rows.is_empty() {
            // The toolbox produced nothing usable for the vertical clothoid.
            continue;
        }
        let track = track(&ifc_path);
        let (mut worst, mut at) = (0.0f64, String::new());
        for r in &rows {
            // Columns: sample, u (x), y, z; the plan is a line along +x, so u = x.
            let p = track.position_at(r[1]);
            let d = (p.z - r[3]).abs().max((p.x - r[1]).abs());
            if d > worst {
                worst = d;
                at = format!("{stem} at u = {} m", r[1]);
            }
        }
        eprintln!(
            "{stem}: {} heights, largest error {worst:.2e} m",
            rows.len()
        );
        assert!(worst <= 1e-6, "height off by {worst} m: {at}");
        *checked.entry(ty).or_insert(0) += 1;
    }
    for ty in ["CircularArc", "ParabolicArc", "ConstantGradient"] {
        assert!(
            checked.get(ty).copied().unwrap_or(0) >= 1,
            "no {ty} profile checked: {checked:?}"
        );
    }
}

#[test]
fn the_cubic_is_the_cubic_parabola() {
    // y = x³/(6RL) along the start tangent, stations along the curve; the
    // published Cubic values are the clothoid's and cannot be used.
    let (set, _) = testset();
    let path = set.join("IFC-OriginalFiles/HorizontalAlignment/Cubic_100.0_inf_300_1_Meter.ifc");
    let file = import(&path);
    assert_eq!(file.alignments[0].horizontal_types, ["CUBIC"]);
    let track = track(&path);
    let (r, l) = (300.0, 100.0);
    let y = |x: f64| x * x * x / (6.0 * r * l);
    // Arc length to x, by Simpson's rule on √(1 + y′²).
    let arc = |x: f64| {
        let n = 2000;
        let f = |t: f64| (1.0 + (t * t / (2.0 * r * l)).powi(2)).sqrt();
        let h = x / n as f64;
        (0..=n)
            .map(|i| {
                f(i as f64 * h)
                    * if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    let mut worst = 0.0f64;
    for i in 0..=10 {
        let x = 10.0 * i as f64 * 0.99;
        let p = track.position_at(arc(x));
        worst = worst.max((p.x - x).hypot(p.y - y(x)));
    }
    eprintln!("cubic: largest position error {worst:.2e} m");
    assert!(worst <= 1e-6, "cubic off by {worst} m");
}

#[test]
fn lines_and_arcs_are_exact() {
    let (set, _) = testset();
    let dir = set.join("IFC-OriginalFiles/HorizontalAlignment");
    let line = track(&dir.join("Line_100.0_inf_300_1_Meter.ifc"));
    let p = line.position_at(100.0);
    assert!(
        (p.x - 100.0).abs() < 1e-9 && p.y.abs() < 1e-9,
        "line ends at {p:?}"
    );
    // A right-hand arc (negative radius): the centre is at (0, −300).
    let arc = track(&dir.join("CircularArc_100.0_-inf_-300_1_Meter.ifc"));
    for s in [0.0, 37.5, 100.0] {
        let p = arc.position_at(s);
        let phi = s / 300.0;
        let d = (p.x - 300.0 * phi.sin()).hypot(p.y + 300.0 * (1.0 - phi.cos()));
        assert!(d < 1e-6, "arc off by {d} m at {s} m");
    }
}

// Real alignments: the IFC-Rail "Alignment with Cant" unit tests (SBB, SNCF,
// Nordic, RFI, CRBIM) and the Huni Valley turnout, in tests/data/ifc/real
// (sources in tests/data/ifc/README.md). Each stated segment start is
// checked against the integrated track; where a file states inconsistent
// values the test pins the misfit found by hand, so that a change in the
// reader shows.

fn real(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ifc/real")
        .join(name)
}

/// One closure: entity id, position misfit [m], direction misfit [rad].
type Misfit = (u64, f64, f64);

/// The closures of every alignment of a real file, by alignment name.
fn real_closures(name: &str) -> Vec<(String, Vec<Misfit>)> {
    let path = real(name);
    import(&path)
        .alignments
        .iter()
        .map(|a| {
            let track = a
                .track_input(&path, "real", &Default::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"))
                .integrated_track();
            let c = a
                .closure(&track)
                .iter()
                .map(|c| {
                    let id = match c.source {
                        trackprep::input::import::Source::Entity { id, .. } => id,
                        other => panic!("{other:?}"),
                    };
                    (id, c.distance, c.direction)
                })
                .collect();
            (a.name.clone().unwrap_or_default(), c)
        })
        .collect()
}

fn worst(c: &[Misfit]) -> (f64, f64) {
    c.iter().fold((0.0, 0.0), |(d, a), &(_, m, r)| {
        (f64::max(d, m), f64::max(a, r.abs()))
    })
}

#[test]
fn real_nordic_rfi_crbim_and_huni_valley_close_within_a_millimetre() {
    // (file, alignments, bound on the position misfit [m], on the direction misfit [rad])
    let cases = [
        ("UT_AWC_3_no_geometry.ifc", 19, 2e-5, 1e-6),
        ("UT_AWC_4_no_geometry.ifc", 1, 1e-7, 1e-10),
        ("Exit_Turnout_Huni_Valley_Station.ifc", 1, 3e-6, 1e-13),
    ];
    for (name, count, metres, radians) in cases {
        let all = real_closures(name);
        assert_eq!(all.len(), count, "{name}");
        for (alignment, c) in &all {
            assert!(!c.is_empty(), "{name} {alignment}");
            let (d, a) = worst(c);
            assert!(
                d <= metres && a <= radians,
                "{name} {alignment}: {d} m, {a} rad"
            );
        }
    }
}

#[test]
fn real_sbb_first_line_states_a_direction_off_by_two_ten_thousandths_of_a_gon() {
    // #35 (LINE) states 3.09857953777317 rad, the arc #38 after it
    // 3.09858267936582: π·1e-6 rad (0.0002 gon) more, which a line cannot
    // turn. From #38 on, the file closes to 5e-5 m; the 2.46 km after it
    // carry the turn into a 7.4 mm misfit at the end.
    let all = real_closures("UT_AWC_1_no_geometry.ifc");
    assert_eq!(all.len(), 1);
    let c = &all[0].1;
    assert_eq!(c.len(), 24);
    assert_eq!(c[0].0, 38);
    assert!(
        (c[0].2 - std::f64::consts::PI * 1e-6).abs() < 1e-10,
        "{:?}",
        c[0]
    );
    assert!(c[0].1 < 1e-5, "{:?}", c[0]);
    let (d, a) = worst(c);
    assert!(
        (0.0073..0.0074).contains(&d) && a < 3.2e-6,
        "{d} m, {a} rad"
    );
}

#[test]
fn real_sncf_turnout_states_a_kink_after_its_reverse_arc() {
    let all = real_closures("UT_AWC_2_no_geometry.ifc");
    assert_eq!(all.len(), 2);
    let (d, a) = worst(&all[0].1);
    assert!(d < 1e-9 && a < 1e-12, "V1: {d} m, {a} rad");
    // V2: the points close (2e-7 m) but #68 (R 2530.43 m, 34.26 m long,
    // turning 0.013537 rad left) is followed by #71 stating a direction
    // 0.01870 rad to the right of its end; #68 itself starts 5.35e-5 rad
    // off the end of #65. Everything after #71 is consistent with #71.
    let v2 = &all[1].1;
    assert_eq!(all[1].0, "V2");
    assert_eq!((v2[0].0, v2[1].0), (68, 71));
    assert!(
        v2[0].1 < 1e-6 && (v2[0].2 + 5.348e-5).abs() < 1e-8,
        "{:?}",
        v2[0]
    );
    assert!(
        v2[1].1 < 0.002 && (v2[1].2 + 0.01870).abs() < 1e-5,
        "{:?}",
        v2[1]
    );
}

#[test]
fn real_crbim_second_track_with_a_profile_a_metre_too_long_builds_cut_at_its_plan() {
    let path = real("UT_AWC_6_no_geometry.ifc");
    let file = import(&path);
    assert_eq!(file.alignments.len(), 2);
    let first = real_closures_of(&path, &file.alignments[0]);
    let (d, a) = worst(&first);
    assert_eq!(first.len(), 16);
    assert!(d < 1e-8 && a < 1e-13, "{d} m, {a} rad");
    // The second track's profile is the first's, to 4063.30 m; its plan ends
    // at 4062.28 m: the last vertical element is cut there (exactly: its law
    // is linear in the station), and the track closes as the first does.
    let second = real_closures_of(&path, &file.alignments[1]);
    let (d, a) = worst(&second);
    assert_eq!(second.len(), 16);
    assert!(d < 1e-8 && a < 1e-13, "{d} m, {a} rad");
}

fn real_closures_of(path: &Path, a: &trackprep::input::import::ImportedAlignment) -> Vec<Misfit> {
    let track = a
        .track_input(path, "real", &Default::default())
        .unwrap()
        .integrated_track();
    a.closure(&track)
        .iter()
        .map(|c| (0, c.distance, c.direction))
        .collect()
}

#[test]
fn real_rfi_cubics_to_and_from_curves_close_on_their_stated_parabolas() {
    // UT_AWC_7 (GeometryGym) lays out its transitions as cubic parabolas, four
    // of them from the arc's radius to a tangent, each with its
    // IfcPolynomialCurve (a and the range of x). Read with those, every
    // segment closes on the one before it within 0.07 mm and 1e-7 rad (the
    // file rounds to 1e-5 m), but two. The cubic #44 is 84.18468 m long by
    // its SegmentLength and 84.18413 m along its parabola; the built track
    // runs the parabola's turn over the SegmentLength, so it arrives 0.55 mm
    // past #47's stated start, in its stated direction. And the
    // arc #77 (R 299.86983 m, 392.98627 m long) ends 2.17 mm from #80's
    // stated start. Its stated end points imply R = 299.8684 m, so the
    // file contradicts itself there, and the built track carries that
    // misfit on (1.7 mm to the end).
    let path = real("UT_AWC_7_GeometryGym.ifc");
    let file = import(&path);
    let a = &file.alignments[0];
    let track = a
        .track_input(&path, "real", &Default::default())
        .unwrap()
        .integrated_track();
    let closures = a.closure(&track);
    assert_eq!(closures.len(), 16);
    let id = |c: &trackprep::input::import::Closure| match c.source {
        trackprep::input::import::Source::Entity { id, .. } => id,
        other => panic!("{other:?}"),
    };
    for c in &closures {
        let [d, r] = c.local;
        if id(c) == 80 {
            assert!(
                (0.00216..0.00217).contains(&d) && r.abs() < 1e-8,
                "#80: {d} m, {r} rad"
            );
        } else if id(c) == 47 {
            assert!(
                (0.00055..0.00056).contains(&d) && r.abs() < 1e-10,
                "#47: {d} m, {r} rad"
            );
        } else {
            assert!(d < 7e-5 && r.abs() < 1e-7, "#{}: {d} m, {r} rad", id(c));
        }
        assert!(
            c.distance < 0.0018 && c.direction.abs() < 6e-8,
            "#{}: {c:?}",
            id(c)
        );
    }
    // Read by the design parameters alone (a = 1/(6RL), arc length = SegmentLength),
    // the first cubic from the 288 m arc would end 0.10 m and 1.8 mrad off.
    let bare = std::fs::read_to_string(&path)
        .unwrap()
        .replace("IFCPOLYNOMIALCURVE", "IFCPOLYNOMIALCURVEX");
    let bare = ifc::read(&path, &bare).unwrap();
    let a = &bare.alignments[0];
    let track = a
        .track_input(&path, "real", &Default::default())
        .unwrap()
        .integrated_track();
    let c = &a.closure(&track)[2];
    assert_eq!(id(c), 47);
    assert!(
        (0.09..0.11).contains(&c.local[0]) && (1.7e-3..1.9e-3).contains(&c.local[1].abs()),
        "{c:?}"
    );
}

/// step-io's attribute as the lean reader's.
fn reference_attribute(
    a: &step_io::parser::Attribute,
) -> trackprep::input::import::step::Attribute {
    use step_io::parser::Attribute as A;
    use trackprep::input::import::step::Attribute as B;
    match a {
        A::Integer(i) => B::Integer(*i),
        A::Real(r) => B::Real(*r),
        A::String(s) => B::String(s.clone()),
        A::Enum(e) => B::Enum(e.clone()),
        A::Binary(b) => B::Binary(b.clone()),
        A::EntityRef(r) => B::EntityRef(*r),
        A::Unset => B::Unset,
        A::Derived => B::Derived,
        A::List(l) => B::List(l.iter().map(reference_attribute).collect()),
        A::Typed { type_name, value } => B::Typed {
            type_name: type_name.clone(),
            value: Box::new(reference_attribute(value)),
        },
    }
}

#[test]
fn the_lean_part_21_reader_reads_every_shipped_file_as_step_io_does() {
    // The reader that indexes instances and parses them on look-up, against
    // the full parser it replaced: every instance's keyword, attributes and line.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ifc");
    let files = util::files_under(&dir, "ifc");
    assert!(files.len() >= 20, "{files:?}");
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let want = step_io::parser::parse(text.as_bytes()).unwrap();
        let got = trackprep::input::import::step::StepFile::parse(&text).unwrap();
        assert_eq!(got.len(), want.entities.len(), "{}", path.display());
        assert_eq!(got.schema, want.schema.raw, "{}", path.display());
        for (id, e) in &want.entities {
            let i = got.get(*id).unwrap();
            match e {
                step_io::parser::RawEntity::Simple {
                    name,
                    attributes,
                    span,
                    ..
                } => {
                    let attributes: Vec<_> = attributes.iter().map(reference_attribute).collect();
                    assert_eq!(
                        (i.name, &i.attributes, i.line, i.column),
                        (
                            name.as_str(),
                            &attributes,
                            u64::from(span.line),
                            u64::from(span.column)
                        ),
                        "{} #{id}",
                        path.display()
                    );
                }
                step_io::parser::RawEntity::Complex { .. } => {
                    assert_eq!(i.name, trackprep::input::import::step::COMPLEX_NAME)
                }
            }
        }
    }
}
