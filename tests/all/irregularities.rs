//! Track irregularities and geometry quality (SPEC section 8, issue 28):
//! the synthesis honours its spectrum, the same seed gives the same bytes
//! on any thread count, measured series read back, and `quality` gives
//! the standard deviations, twists and versines that closed forms give.

use crate::util::{data, read, trackprep, write};
use std::path::Path;
use trackprep::irregularities::spectrum::{Channel, Spectrum};
use trackprep::irregularities::synthesis::{Band, Synthesis};
use trackprep::irregularities::{band_variance, periodogram, Grid, Irr};

/// A straight track from 0 to `length` metres.
fn straight(dir: &Path, length: f64) -> std::path::PathBuf {
    write(
        dir,
        "line.csv",
        &format!("s,curvature,superelevation\n0,0,0\n{length},0,0\n"),
    )
}

/// The rows of a CSV file as (header, rows of fields).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = read(path);
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// Column `name` of a table, as numbers (`None` for an empty field).
fn column(t: &(Vec<String>, Vec<Vec<String>>), name: &str) -> Vec<Option<f64>> {
    let i =
        t.0.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no {name}"));
    t.1.iter().map(|r| r[i].parse().ok()).collect()
}

#[test]
fn a_20_km_series_has_the_variance_of_its_spectrum_in_d1_and_in_each_octave() {
    // 20 km at 0.25 m, two seeds each: ∫S over 3–25 m within 10 % on average, each octave within 25 %.
    let grid = Grid::new(0.0, 20_000.0, 0.25);
    let octaves = [(3.0, 6.0), (6.0, 12.0), (12.0, 24.0)];
    for name in ["fra:4", "german:low"] {
        let spectrum = Spectrum::named(name).unwrap();
        let mut d1 = [0.0; 4];
        let mut octave = [[0.0; 3]; 4];
        let seeds = [11, 12];
        for seed in seeds {
            let series = Synthesis::new(&spectrum, Band::default(), seed).series(&grid);
            for (c, (ch, irr)) in Channel::ALL
                .into_iter()
                .zip([Irr::Vertical, Irr::Alignment, Irr::CrossLevel, Irr::Gauge])
                .enumerate()
            {
                let p = periodogram(series.channel(irr), grid.spacing());
                let psd = spectrum.psd(ch);
                let target = |l1: f64, l2: f64| {
                    psd.variance(std::f64::consts::TAU / l2, std::f64::consts::TAU / l1)
                };
                d1[c] += band_variance(&p, 3.0, 25.0) / target(3.0, 25.0) / seeds.len() as f64;
                for (o, &(l1, l2)) in octaves.iter().enumerate() {
                    let r = band_variance(&p, l1, l2) / target(l1, l2);
                    assert!(
                        (r - 1.0).abs() < 0.25,
                        "{name} {ch:?} {l1}–{l2} m, seed {seed}: {r}"
                    );
                    octave[c][o] += r / seeds.len() as f64;
                }
            }
        }
        for (c, ch) in Channel::ALL.iter().enumerate() {
            assert!(
                (d1[c] - 1.0).abs() < 0.10,
                "{name} {ch:?}: D1 variance ratio {}",
                d1[c]
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_one_thread_and_on_two() {
    // 20 km at 0.25 m: 79 blocks, written in two groups.
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 20_000.0);
    let run = |threads: &str, out: &str| {
        trackprep()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "irregularities",
                track.to_str().unwrap(),
                "--spectrum",
                "german:high",
                "--seed",
                "42",
                "-q",
                "--out",
            ])
            .arg(dir.path().join(out))
            .assert()
            .success();
        std::fs::read(dir.path().join(out).join("line.irregularities.csv")).unwrap()
    };
    let one = run("1", "one");
    let two = run("2", "two");
    assert_eq!(one.len(), two.len());
    assert!(one == two, "the bytes differ between 1 and 2 threads");
    let text = String::from_utf8(one).unwrap();
    assert_eq!(text.lines().count(), 80_002);
    assert!(text.starts_with("station,vertical_left,vertical_right,lateral_left,lateral_right,vertical,alignment,cross_level,gauge\n0.0,"));
}

#[test]
fn the_rails_are_the_decomposition_of_the_centre_channels() {
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 500.0);
    trackprep()
        .args([
            "irregularities",
            track.to_str().unwrap(),
            "--spectrum",
            "fra:6",
            "--seed",
            "3",
            "--band",
            "2:100",
            "--spacing",
            "0.5",
            "-q",
        ])
        .assert()
        .success();
    let t = table(&dir.path().join("line.irregularities.csv"));
    assert_eq!(t.1.len(), 1001);
    let get = |n| {
        column(&t, n)
            .into_iter()
            .map(Option::unwrap)
            .collect::<Vec<f64>>()
    };
    let (vl, vr, ll, lr) = (
        get("vertical_left"),
        get("vertical_right"),
        get("lateral_left"),
        get("lateral_right"),
    );
    let (v, a, c, g) = (
        get("vertical"),
        get("alignment"),
        get("cross_level"),
        get("gauge"),
    );
    for i in 0..vl.len() {
        // vl = v − c/2, vr = v + c/2, ll = a + g/2, lr = a − g/2, as written; back to the centre forms to rounding.
        assert_eq!(vl[i], v[i] - c[i] / 2.0);
        assert_eq!(lr[i], a[i] - g[i] / 2.0);
        assert!((vr[i] - vl[i] - c[i]).abs() < 1e-17 && (ll[i] - lr[i] - g[i]).abs() < 1e-17);
        assert!(
            ((vl[i] + vr[i]) / 2.0 - v[i]).abs() < 1e-17
                && ((ll[i] + lr[i]) / 2.0 - a[i]).abs() < 1e-17
        );
    }
}

#[test]
fn a_recording_cars_export_reads_back_as_the_series_it_was_made_from() {
    use trackprep::irregularities::measured::{read as read_measured, Layout};
    let layout = Layout::load(&data("irregularities/car_layout.toml")).unwrap();
    let car = read_measured(&data("irregularities/car_run.csv"), &layout).unwrap();
    let input =
        trackprep::input::read_track(&data("irregularities/line.toml"), &Default::default())
            .unwrap();
    let (start, end) = input.track().stations();
    car.check_covers(start, end).unwrap();
    let spectrum = Spectrum::named("fra:5").unwrap();
    let made = Synthesis::new(&spectrum, Band::parse("3:200").unwrap(), 2026)
        .series(&Grid::new(start, end, 0.25));
    assert_eq!(car.series.len(), made.len());
    for (i, (a, b)) in car.series.station.iter().zip(&made.station).enumerate() {
        assert!((a - b).abs() < 1e-9, "sample {i}: {a} vs {b}");
    }
    for ch in Irr::RAILS {
        for (x, y) in car.series.channel(ch).iter().zip(made.channel(ch)) {
            // The export rounds to 0.01 mm.
            assert!((x - y).abs() <= 0.005e-3 + 1e-12, "{ch:?}: {x} vs {y}");
        }
    }
}

/// Writes a measured series of the centre channels with `f(station) -> [v, a, c, g]`.
fn measured(dir: &Path, length: f64, h: f64, f: impl Fn(f64) -> [f64; 4]) -> std::path::PathBuf {
    let mut text = String::from("station,vertical,alignment,cross_level,gauge\n");
    let n = (length / h).round() as usize;
    for i in 0..=n {
        let s = i as f64 * h;
        let [v, a, c, g] = f(s);
        text.push_str(&format!("{s},{v},{a},{c},{g}\n"));
    }
    write(dir, "measured.csv", &text)
}

#[test]
fn a_2_mm_10_m_sinusoid_has_sd_1_414_mm_in_d1_and_next_to_nothing_in_d2_and_d3() {
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 1000.0);
    let series = measured(dir.path(), 1000.0, 0.25, |s| {
        [
            0.002 * (std::f64::consts::TAU * s / 10.0).sin(),
            0.0,
            0.0,
            0.0,
        ]
    });
    trackprep()
        .args([
            "quality",
            track.to_str().unwrap(),
            "--irregularities",
            series.to_str().unwrap(),
            "-q",
        ])
        .assert()
        .success();
    let t = table(&dir.path().join("line.quality.csv"));
    assert_eq!(t.1.len(), 5);
    for rail in ["vertical_left", "vertical_right"] {
        for (k, sd) in column(&t, &format!("sd_{rail}_d1")).into_iter().enumerate() {
            let sd = sd.unwrap();
            assert!(
                (sd / 1.414_213_56e-3 - 1.0).abs() < 0.01,
                "section {k}: {sd}"
            );
        }
        for band in ["d2", "d3"] {
            for sd in column(&t, &format!("sd_{rail}_{band}")) {
                assert!(sd.unwrap() < 0.01 * 1.414e-3, "{rail} {band}: {sd:?}");
            }
        }
    }
    for sd in column(&t, "sd_lateral_left_d1") {
        assert_eq!(sd, Some(0.0));
    }
}

#[test]
fn a_3_mm_per_m_cross_level_ramp_twists_3_mm_per_m() {
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 100.0);
    let series = measured(dir.path(), 100.0, 0.25, |s| [0.0, 0.0, 0.003 * s, 0.0]);
    trackprep()
        .args([
            "quality",
            track.to_str().unwrap(),
            "--irregularities",
            series.to_str().unwrap(),
            "-q",
        ])
        .assert()
        .success();
    let t = table(&dir.path().join("line.quality.csv"));
    let twist = column(&t, "twist_max")[0].unwrap();
    assert!((twist - 0.003).abs() < 1e-12, "{twist}");
}

#[test]
fn table_1s_cant_ramp_twists_2_5_mm_per_m() {
    // 38.1 mm over 15.24 m (30.48–45.72 m). φ_t = asin(e/B) is what varies
    // linearly, so the cross level B·sin φ_t rises at B·φ_t' = 2.50027 mm/m
    // at the ramp's foot and 2.4995 at its top: 2.50025 over the first 3 m.
    let dir = tempfile::tempdir().unwrap();
    trackprep()
        .args([
            "quality",
            data("table1.toml").to_str().unwrap(),
            "-q",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let t = table(&dir.path().join("table1.quality.csv"));
    assert_eq!(t.1.len(), 1);
    let twist = column(&t, "twist_max")[0].unwrap();
    assert!((twist / 0.0025 - 1.0).abs() < 2e-4, "{twist}");
    let at = column(&t, "twist_station")[0].unwrap();
    assert!((33.48..=45.72).contains(&at), "{at}");
    // No series: no standard deviations (empty, not zero).
    assert_eq!(column(&t, "sd_vertical_left_d1")[0], None);
}

#[test]
fn a_1000_m_curves_rails_have_the_versines_of_their_circles() {
    // Centreline pivot, no cant: the rails are circles of R ∓ B/2 (left rail inside).
    for (cant, tag) in [(0.0, "flat"), (0.15, "canted")] {
        let dir = tempfile::tempdir().unwrap();
        let track = write(
            dir.path(),
            "curve.csv",
            &format!("s,curvature,superelevation\n0,0.001,{cant}\n300,0.001,{cant}\n"),
        );
        trackprep()
            .args(["quality", track.to_str().unwrap(), "-q"])
            .assert()
            .success();
        let t = table(&dir.path().join("curve.versines.csv"));
        let half = 1.5 / 2.0 * (1.0 - (cant / 1.5f64).powi(2)).sqrt(); // (B/2)·cos φ_t
        let mut checked = 0;
        for (chord, side) in [
            (10.0, "left"),
            (10.0, "right"),
            (20.0, "left"),
            (20.0, "right"),
        ] {
            let rho: f64 = if side == "left" {
                1000.0 - half
            } else {
                1000.0 + half
            };
            let exact = rho - (rho * rho - (chord / 2.0f64).powi(2)).sqrt();
            let values = column(&t, &format!("{side}_{chord}"));
            let stations = column(&t, "station");
            for (v, s) in values.iter().zip(&stations) {
                let s = s.unwrap();
                match v {
                    Some(v) => {
                        assert!(
                            (v - exact).abs() < 3e-8,
                            "{tag} {side} {chord} m at {s}: {v} vs {exact}"
                        );
                        checked += 1;
                    }
                    // Only where the chord's ends would leave the track.
                    None => assert!(
                        s < chord / 2.0 + 0.01 || s > 300.0 - chord / 2.0 - 0.01,
                        "{tag} {side} {chord} at {s}"
                    ),
                }
            }
        }
        assert!(checked > 4 * 270, "{checked}");
    }
}

#[test]
fn the_examples_own_spectrum_and_the_summary_say_what_was_made() {
    let dir = tempfile::tempdir().unwrap();
    let out = trackprep()
        .args([
            "irregularities",
            data("irregularities/line.toml").to_str().unwrap(),
            "--spectrum",
        ])
        .arg(data("irregularities/spectrum.toml"))
        .args(["--seed", "1", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(
        stdout.starts_with(
            "line: 1601 samples 0.2500 m apart, stations 0–400 m; spectrum own: German low"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "expected sd over the band: vertical 3.803 mm, alignment 2.757 mm, cross_level 0 mm"
        ),
        "{stdout}"
    );
    let t = table(&dir.path().join("line.irregularities.csv"));
    assert!(column(&t, "cross_level").iter().all(|c| *c == Some(0.0)));
}

#[test]
fn build_rails_carry_the_irregularities_exactly() {
    // line.toml's segments are multiples of 0.25 m: every node is a sample.
    let dir = tempfile::tempdir().unwrap();
    let line = data("irregularities/line.toml");
    trackprep()
        .args([
            "irregularities",
            line.to_str().unwrap(),
            "--spectrum",
            "fra:5",
            "--seed",
            "9",
            "-q",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let series = dir.path().join("line.irregularities.csv");
    for (out, with) in [("design", false), ("irregular", true)] {
        let mut cmd = trackprep();
        cmd.args([
            "build",
            line.to_str().unwrap(),
            "--rails",
            "--spacing",
            "0.25",
            "-q",
            "--out",
        ])
        .arg(dir.path().join(out));
        if with {
            cmd.arg("--irregularities").arg(&series);
        }
        cmd.assert().success();
    }
    let design = table(&dir.path().join("design/line.rails.csv"));
    let irregular = table(&dir.path().join("irregular/line.rails.csv"));
    let nodes = table(&dir.path().join("design/line.nodes.csv"));
    let irr = table(&series);
    assert_eq!(design.1.len(), irr.1.len());
    let col = |t: &(Vec<String>, Vec<Vec<String>>), n: &str| -> Vec<f64> {
        column(t, n).into_iter().map(Option::unwrap).collect()
    };
    let (psi, theta) = (col(&nodes, "psi"), col(&nodes, "theta"));
    let mut largest: f64 = 0.0;
    for (side, lat, vert) in [
        ("left", "lateral_left", "vertical_left"),
        ("right", "lateral_right", "vertical_right"),
    ] {
        let (lat, vert) = (col(&irr, lat), col(&irr, vert));
        let p =
            |t, i: usize| [0, 1, 2].map(|k| col(t, &format!("{side}_{}", ["x", "y", "z"][k]))[i]);
        let other = if side == "left" { "right" } else { "left" };
        let q =
            |t, i: usize| [0, 1, 2].map(|k| col(t, &format!("{other}_{}", ["x", "y", "z"][k]))[i]);
        for i in (0..design.1.len()).step_by(7) {
            let (a, b, o) = (p(&design, i), p(&irregular, i), q(&design, i));
            // n_t from the design rails, b_t = t × n_t.
            let sign = if side == "left" { 1.0 } else { -1.0 };
            let n: Vec<f64> = (0..3).map(|k| sign * (a[k] - o[k]) / 1.5).collect();
            let t = [
                psi[i].cos() * theta[i].cos(),
                psi[i].sin() * theta[i].cos(),
                theta[i].sin(),
            ];
            let bt = [
                t[1] * n[2] - t[2] * n[1],
                t[2] * n[0] - t[0] * n[2],
                t[0] * n[1] - t[1] * n[0],
            ];
            let d: Vec<f64> = (0..3).map(|k| b[k] - a[k]).collect();
            let along = |v: &[f64]| d.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
            assert!(
                (along(&n) - lat[i]).abs() < 1e-11,
                "{side} lateral at row {i}: {} vs {}",
                along(&n),
                lat[i]
            );
            assert!(
                (along(&bt) - vert[i]).abs() < 1e-11,
                "{side} vertical at row {i}: {} vs {}",
                along(&bt),
                vert[i]
            );
            largest = largest.max(lat[i].abs());
        }
    }
    assert!(
        largest > 1e-3,
        "the series is not trivially small: {largest}"
    );
    // The rails' curvatures now carry the irregularities' (κ ≈ y'' ~ 1e-4 1/m on a tangent).
    let c_v = col(&irregular, "left_c_v");
    assert!(
        c_v[..400].iter().any(|c| c.abs() > 1e-5),
        "no vertical curvature from the irregularities"
    );
    trackprep()
        .args(["build", line.to_str().unwrap(), "--irregularities"])
        .arg(&series)
        .assert()
        .code(2);
}

#[test]
fn the_rails_carry_the_irregularities_in_every_format_alike() {
    let dir = tempfile::tempdir().unwrap();
    let line = data("irregularities/line.toml");
    trackprep()
        .args([
            "irregularities",
            line.to_str().unwrap(),
            "--spectrum",
            "fra:5",
            "--seed",
            "9",
            "-q",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let out = dir.path().join("out");
    trackprep()
        .args([
            "build",
            line.to_str().unwrap(),
            "--rails",
            "--format",
            "csv,mcap,parquet",
            "-q",
            "--irregularities",
        ])
        .arg(dir.path().join("line.irregularities.csv"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    // The Parquet rails are the CSV's, byte for byte once exported.
    let back = dir.path().join("back");
    for table in ["rails", "rail_joints"] {
        trackprep()
            .arg("export")
            .arg(out.join(format!("line.{table}.parquet")))
            .arg("--out")
            .arg(&back)
            .assert()
            .success();
        assert_eq!(
            std::fs::read(back.join(format!("line.{table}.csv"))).unwrap(),
            std::fs::read(out.join(format!("line.{table}.csv"))).unwrap(),
            "{table}"
        );
    }
    // The MCAP scene's rails start where the CSV's first row puts them.
    let view = crate::mcap::python_view(&out.join("line.mcap"), 1);
    let scene = view["scene"].as_array().unwrap();
    let rails = table(&out.join("line.rails.csv"));
    let first = |name: &str| -> f64 { column(&rails, name)[0].unwrap() };
    let left = &scene[2]["lines"][0][0];
    for (axis, name) in [("x", "left_x"), ("y", "left_y"), ("z", "left_z")] {
        assert!(
            (left[axis].as_f64().unwrap() - first(name)).abs() < 1e-9,
            "{axis}"
        );
    }
}

/// `check --format json` of `track` with `series` against `profile`: (exit code, rules by id).
fn check_json(
    track: &Path,
    series: Option<&Path>,
    profile: &Path,
) -> (i32, std::collections::HashMap<String, serde_json::Value>) {
    let mut cmd = trackprep();
    cmd.args([
        "check",
        track.to_str().unwrap(),
        "--speed",
        "100",
        "--profile",
        profile.to_str().unwrap(),
        "--format",
        "json",
    ]);
    if let Some(s) = series {
        cmd.args(["--irregularities", s.to_str().unwrap()]);
    }
    let out = cmd.output().unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    let rules = json["rules"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["rule"].as_str().unwrap().to_string(), r.clone()))
        .collect();
    (out.status.code().unwrap(), rules)
}

/// A profile of one rule per `(id, quantity, max in mm or mm/m, extra TOML)`.
fn surface_profile(dir: &Path, rules: &[(&str, &str, f64, &str)]) -> std::path::PathBuf {
    let mut text = String::from("name = \"surface\"\ntitle = \"surface rules\"\n");
    for (id, quantity, max, extra) in rules {
        let unit = if *quantity == "twist" { "mm/m" } else { "mm" };
        text.push_str(&format!(
            "[[rule]]\nid = \"{id}\"\nquantity = \"{quantity}\"\nmax = {max}\nunit = \"{unit}\"\n{extra}\nsource = \"a test's own limit\"\n"
        ));
    }
    write(dir, "surface.toml", &text)
}

#[test]
fn check_bounds_twist_sd_and_mid_chord_deviations_with_their_closed_forms() {
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 1000.0);
    // Level a·sin(2πs/λ) with λ = 2c: on a chord c the mid-ordinate is
    // a·sin(2πs/λ)·(1 − cos(πc/λ)), at most a. Alignment a·sin(2πs/10):
    // its SD in D1 is a/√2, its mid-ordinate a·(1 − cos(πc/10)) at most. A
    // cross-level ramp of 3 mm/m twists 3 mm/m on any base and warps 3 mm/m·w
    // (a ramp has no mid-ordinate).
    let (a, c) = (0.002, 18.8976);
    let series = measured(dir.path(), 1000.0, 0.25, |s| {
        let v = a * (std::f64::consts::PI * s / c).sin();
        let lateral = a * (std::f64::consts::TAU * s / 10.0).sin();
        [v, lateral, 0.003 * s, 0.0]
    });
    let profile = surface_profile(
        dir.path(),
        &[
            ("twist", "twist", 2.9, "window = 3.0"),
            ("warp", "warp", 60.0, "window = 18.8976"),
            ("profile", "profile_deviation", 1.9, "window = 18.8976"),
            ("sd_d1", "sd_lateral_d1", 1.5, ""),
            ("alignment", "alignment_deviation", 1.0, "window = 18.8976"),
            (
                "cross_level",
                "cross_level_deviation",
                1e9,
                "on = \"curve\"",
            ),
        ],
    );
    let (code, rules) = check_json(&track, Some(&series), &profile);
    assert_eq!(code, 1, "twist, warp and profile break their limits");
    let worst = |id: &str| rules[id]["worst"]["value"].as_f64().unwrap();
    assert!((worst("twist") - 3.0).abs() < 1e-6, "{}", worst("twist"));
    assert_eq!(rules["twist"]["result"], "FAIL");
    // 3 mm/m over the samples less than 18.8976 m apart (18.75 m at 0.25 m).
    assert!(
        (worst("warp") - 3.0 * 18.75).abs() < 1e-6,
        "{}",
        worst("warp")
    );
    assert!(
        (worst("profile") / 2.0 - 1.0).abs() < 1e-3,
        "{}",
        worst("profile")
    );
    assert_eq!(rules["profile"]["result"], "FAIL");
    assert!(
        (worst("sd_d1") / std::f64::consts::SQRT_2 - 1.0).abs() < 0.01,
        "{}",
        worst("sd_d1")
    );
    assert_eq!(rules["sd_d1"]["result"], "pass");
    let chord = 2.0 * (1.0 - (std::f64::consts::PI * c / 10.0).cos());
    assert!(
        (worst("alignment") / chord - 1.0).abs() < 0.05,
        "{} {chord}",
        worst("alignment")
    );
    // A straight track has no curve for a rule `on = "curve"`.
    assert_eq!(rules["cross_level"]["skipped"], "no curved track");
}

#[test]
fn check_without_irregularities_checks_the_designs_warp_and_says_what_it_skipped() {
    let dir = tempfile::tempdir().unwrap();
    // Table 1's ramp: 38.1 mm over 15.24 m, 2.5 mm/m, shorter than 62 ft.
    let (code, rules) = check_json(
        &data("table1.toml"),
        None,
        std::path::Path::new("fra-213-class-5"),
    );
    assert!(code == 0 || code == 1);
    let warp = &rules["warp"];
    assert_eq!(warp["result"], "pass");
    let inches = warp["worst"]["value"].as_f64().unwrap();
    assert!((inches * 0.0254 - 0.0381).abs() < 1e-9, "{inches}");
    for id in [
        "profile_deviation",
        "cross_level_deviation_tangent",
        "alignment_deviation_tangent_62ft",
        "alignment_deviation_curve_31ft",
        "alignment_deviation_curve_62ft",
    ] {
        assert_eq!(rules[id]["skip_kind"], "needs_irregularities", "{id}");
    }
    let _ = dir;
}

#[test]
fn a_surface_rule_without_its_window_or_with_on_elsewhere_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let track = straight(dir.path(), 100.0);
    for (rule, expected) in [
        (("w", "warp", 10.0, ""), "a warp rule needs `window`"),
        (
            ("c", "cant", 10.0, "on = \"tangent\""),
            "`on` belongs to warp, twist, deviation",
        ),
    ] {
        let profile = surface_profile(dir.path(), &[rule]);
        trackprep()
            .args([
                "check",
                track.to_str().unwrap(),
                "--speed",
                "100",
                "--profile",
                profile.to_str().unwrap(),
            ])
            .assert()
            .code(2)
            .stderr(predicates::str::contains(expected));
    }
}

#[test]
fn a_trajectory_on_the_left_rail_of_an_irregular_track_is_that_rail() {
    // y = B/2 all along: the point runs on the left rail, so with the same
    // irregularities it traces the rail `build --rails` writes, node for node.
    let dir = tempfile::tempdir().unwrap();
    let line = data("irregularities/line.toml");
    let out = dir.path();
    trackprep()
        .arg("irregularities")
        .arg(&line)
        .args(["--spectrum", "fra:4", "--seed", "5", "-q", "--out"])
        .arg(out)
        .assert()
        .success();
    let series = out.join("line.irregularities.csv");
    trackprep()
        .arg("build")
        .arg(&line)
        .args(["--rails", "-q", "--irregularities"])
        .arg(&series)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
    let on_rail = write(out, "rail.csv", "station,offset\n0,0.75\n400,0.75\n");
    for (sub, irregular) in [("design", false), ("irregular", true)] {
        let mut cmd = trackprep();
        cmd.arg("trajectory")
            .arg(&line)
            .arg("--offset-file")
            .arg(&on_rail)
            .args(["--speed", "80", "-q", "--out"])
            .arg(out.join(sub));
        if irregular {
            cmd.arg("--irregularities").arg(&series);
        }
        cmd.assert().success();
    }
    let rails = table(&out.join("line.rails.csv"));
    let irregular = table(&out.join("irregular/line.trajectory.csv"));
    let design = table(&out.join("design/line.trajectory.csv"));
    let mut moved: f64 = 0.0;
    for (axis, name) in [("x", "left_x"), ("y", "left_y"), ("z", "left_z")] {
        let (rail, traj, plain) = (
            column(&rails, name),
            column(&irregular, axis),
            column(&design, axis),
        );
        assert_eq!(rail.len(), traj.len());
        for ((r, t), p) in rail.iter().zip(&traj).zip(&plain) {
            assert!(
                (r.unwrap() - t.unwrap()).abs() < 1e-9,
                "{axis}: {r:?} {t:?}"
            );
            moved = moved.max((t.unwrap() - p.unwrap()).abs());
        }
    }
    // The irregularities move the point by millimetres, as they move the rail.
    assert!(moved > 1e-3 && moved < 0.2, "{moved}");
}

#[test]
fn plot_draws_the_irregular_rails_and_the_periodograms() {
    let dir = tempfile::tempdir().unwrap();
    let line = data("irregularities/line.toml");
    let out = dir.path();
    trackprep()
        .arg("irregularities")
        .arg(&line)
        .args(["--spectrum", "german:low", "--seed", "2", "-q", "--out"])
        .arg(out)
        .assert()
        .success();
    let series = out.join("line.irregularities.csv");
    for (sub, with) in [("design", false), ("irregular", true)] {
        let mut cmd = trackprep();
        cmd.arg("plot")
            .arg(&line)
            .args(["--only", "rails", "--format", "svg", "-q", "--out"])
            .arg(out.join(sub));
        if with {
            cmd.arg("--irregularities")
                .arg(&series)
                .args(["--spectrum", "german:low"]);
        }
        cmd.assert().success();
    }
    let svg = |p: &str| std::fs::read_to_string(out.join(p)).unwrap();
    assert_ne!(
        svg("design/line.rails.svg"),
        svg("irregular/line.rails.svg")
    );
    let figure = svg("irregular/line.irregularities.svg");
    assert!(
        figure.contains("german:low"),
        "the title names the spectrum"
    );
    assert!(!out.join("design/line.irregularities.svg").exists());
    // A node file has no rails to carry them.
    trackprep()
        .arg("build")
        .arg(&line)
        .args(["-q", "--out"])
        .arg(out)
        .assert()
        .success();
    trackprep()
        .arg("plot")
        .arg(out.join("line.nodes.csv"))
        .arg("--irregularities")
        .arg(&series)
        .args(["--out"])
        .arg(out.join("nodes"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--irregularities"));
}
