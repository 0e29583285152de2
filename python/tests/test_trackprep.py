"""The Python package against the command line built from the same tree.

Run by python/run-tests.sh, which sets TRACKPREP_BIN (the CLI) and
TRACKPREP_DATA (the repository's data/ folder).
"""

import io
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import polars as pl
import pytest

import trackprep

BIN = os.environ.get("TRACKPREP_BIN", "trackprep")
DATA = Path(os.environ.get("TRACKPREP_DATA", Path(__file__).resolve().parents[2] / "data"))
TESTS = DATA.parent / "tests" / "data"

# The reference tracks: the paper's Table 1 in SI and US units, the design
# check's 160 km/h line, the diff and survey examples, an alignment file.
REFERENCE_TRACKS = [
    DATA / "table1.toml",
    DATA / "table1.csv",
    DATA / "table1_us.toml",
    DATA / "check" / "line_160.toml",
    DATA / "diff" / "table1_longer_spiral.toml",
    DATA / "surveys" / "si.csv",
    DATA / "car" / "line_a.csv",
    TESTS / "landxml" / "geoviite_clothoids_excerpt.xml",
]


def cli(*args, check=True):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, check=check)


def read_cli_csv(path):
    # The files hold shortest round-trip digits, which pandas reads back exactly (compared bit for bit below).
    return pd.read_csv(path, keep_default_na=False, na_values=[""])


def assert_same_numbers(ours, theirs, what):
    ours = np.asarray(ours, dtype=np.float64)
    theirs = np.asarray(theirs, dtype=np.float64)
    assert ours.shape == theirs.shape, what
    same_nan = np.isnan(ours) == np.isnan(theirs)
    assert same_nan.all(), f"{what}: undefined at different rows"
    # Bit for bit: the integer views of the defined values agree.
    defined = ~np.isnan(ours)
    bad = ours[defined].view(np.int64) != theirs[defined].view(np.int64)
    assert not bad.any(), f"{what}: {ours[defined][bad][:3]} != {theirs[defined][bad][:3]}"


def assert_frame_equals_csv(frame, csv_path):
    expected = read_cli_csv(csv_path)
    assert list(frame.columns) == list(expected.columns)
    assert len(frame) == len(expected)
    for name in expected.columns:
        ours, theirs = frame[name], expected[name]
        if name in ("kind", "left_kind", "right_kind", "changed"):
            assert [None if pd.isna(v) else str(v) for v in ours] == [
                None if pd.isna(v) else str(v) for v in theirs
            ], name
        elif name in ("segment", "joint"):
            assert ours.dtype == np.int64, name
            assert (ours.to_numpy() == theirs.to_numpy()).all(), name
        else:
            assert_same_numbers(ours, theirs, name)


def cli_build(path, out, *options):
    cli("build", path, "--out", out, "-q", *options)
    return out


@pytest.mark.filterwarnings("ignore::trackprep.TrackWarning")
@pytest.mark.parametrize("path", REFERENCE_TRACKS, ids=lambda p: p.name)
def test_nodes_and_joints_equal_the_cli_csv_bit_for_bit(path, tmp_path):
    cli_build(path, tmp_path)
    built = trackprep.build(path)
    # Keyed by the alignment's name; the files by the output name.
    for track in built.alignments.values():
        assert_frame_equals_csv(track.nodes, tmp_path / f"{track.name}.nodes.csv")
        assert_frame_equals_csv(track.joints, tmp_path / f"{track.name}.joints.csv")


def test_irregularities_equal_the_cli_csv_bit_for_bit(tmp_path):
    line = DATA / "irregularities" / "line.toml"
    cli("irregularities", line, "--spectrum", "fra:5", "--seed", "3", "--band", "2:150", "--out", tmp_path, "-q")
    frame = trackprep.irregularities(line, spectrum="fra:5", seed=3, band="2:150")
    assert_frame_equals_csv(frame, tmp_path / "line.irregularities.csv")
    with pytest.raises(trackprep.ArgumentError, match="spectrum=fra:9: unknown spectrum"):
        trackprep.irregularities(line, spectrum="fra:9", seed=3)


def test_options_are_those_of_the_command_line(tmp_path):
    path = DATA / "table1.toml"
    cli_build(path, tmp_path, "--spacing", "0.25", "--cant-base", "1.5", "--bank-formula", "atan",
              "--bank-interpolation", "cant", "--stationing", "horizontal")
    t = trackprep.build(path, spacing=0.25, cant_base=1.5, bank_formula="atan",
                        bank_interpolation="cant", stationing="horizontal")
    assert t.node_count == len(read_cli_csv(tmp_path / "table1.nodes.csv")) > 300
    assert_frame_equals_csv(t.nodes, tmp_path / "table1.nodes.csv")
    assert_frame_equals_csv(t.joints, tmp_path / "table1.joints.csv")


def test_write_gives_the_cli_files_byte_for_byte(tmp_path):
    path = DATA / "table1.toml"
    cli_build(path, tmp_path / "cli", "--format", "csv,mcap,parquet")
    written = trackprep.build(path).write(tmp_path / "py", formats=("csv", "mcap", "parquet"))
    assert sorted(p.name for p in written) == [
        "table1.joints.csv", "table1.joints.parquet", "table1.mcap", "table1.nodes.csv", "table1.nodes.parquet"]
    for p in written:
        assert p.read_bytes() == (tmp_path / "cli" / p.name).read_bytes(), p.name
    cli_build(path, tmp_path / "cli_json", "--format", "mcap", "--mcap-encoding", "json")
    (json_mcap,) = trackprep.build(path).write(tmp_path / "py_json", formats="mcap", mcap_encoding="json")
    assert json_mcap.read_bytes() == (tmp_path / "cli_json" / "table1.mcap").read_bytes()
    assert json_mcap.read_bytes() != (tmp_path / "py" / "table1.mcap").read_bytes()


def test_a_dataframe_builds_the_track_its_table_file_builds(tmp_path):
    table = pd.read_csv(DATA / "table1.csv", comment="#")
    from_file = trackprep.build(DATA / "table1.csv")
    from_pandas = trackprep.build(table)
    from_polars = trackprep.build(pl.from_dict({c: table[c].to_numpy() for c in table.columns}))
    for t in (from_pandas, from_polars):
        assert t.name == "dataframe"
        pd.testing.assert_frame_equal(t.nodes, from_file.nodes, check_exact=True)
        pd.testing.assert_frame_equal(t.joints, from_file.joints, check_exact=True)


def test_polars_frames_hold_the_same_values():
    t = trackprep.build(DATA / "table1.toml")
    nodes, joints = t.to_polars()
    assert nodes.columns == list(t.nodes.columns)
    assert nodes["kind"].dtype == pl.Enum(["tangent", "spiral", "curve"])
    assert nodes["kind"].to_list() == t.nodes["kind"].astype(str).tolist()
    assert_same_numbers(nodes["phi_frenet"].to_numpy(), t.nodes["phi_frenet"].to_numpy(), "phi_frenet")
    assert_same_numbers(joints["tau_frenet_jump"].to_numpy(), t.joints["tau_frenet_jump"].to_numpy(), "tau")
    assert joints["changed"].to_list() == t.joints["changed"].tolist()


def test_an_alignment_file_gives_one_track_per_alignment(tmp_path):
    path = DATA / "import" / "two_alignments.xml"
    built = trackprep.build(path)
    # Keyed by the names alignment= takes (issue 29).
    assert list(built.alignments) == ["Main line", "Siding"]
    assert built.alignments["Siding"].name == "two_alignments.Siding"
    with pytest.raises(trackprep.TrackError, match="2 alignments"):
        built.nodes
    # The closure warning build prints: the siding's second line moved 5 cm.
    assert any("lies 0.05000 m" in w for w in built.alignments["Siding"].warnings)
    one = trackprep.build(path, alignment="Siding")
    cli_build(path, tmp_path, "--alignment", "Siding")
    assert_frame_equals_csv(one.nodes, tmp_path / "two_alignments.nodes.csv")
    written = built.write(tmp_path / "all")
    assert len(written) == 4 and all(p.exists() for p in written)


def test_errors_carry_the_cli_message_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("s,curvature,superelevation\n0,0,0\n10,x,0\n")
    expected = cli("build", bad, "--out", tmp_path, check=False)
    assert expected.returncode == 2
    with pytest.raises(trackprep.TrackError) as caught:
        trackprep.build(bad)
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.column) == (str(bad), 3, 2)
    assert str(e) in expected.stderr
    frame = pd.DataFrame({"s": [0.0, 10.0], "curvature": [0.0, 0.0], "superelevation": [0.0, 2.0]})
    with pytest.raises(trackprep.TrackError) as caught:
        trackprep.build(frame)
    assert caught.value.file == "DataFrame" and caught.value.line == 3
    with pytest.raises(trackprep.TrackError, match="spacing"):
        trackprep.build(DATA / "table1.toml", spacing=-1)
    with pytest.raises(trackprep.TrackError, match="expected one of asin, atan"):
        trackprep.build(DATA / "table1.toml", bank_formula="sine")
    with pytest.raises(TypeError):
        trackprep.build(42)


def test_an_argument_error_names_the_keyword_where_the_cli_names_its_option(tmp_path):
    table = DATA / "table1.csv"
    expected = cli("build", table, "--alignment", "Main", "--out", tmp_path, check=False)
    assert expected.returncode == 2 and "--alignment applies to IFC and LandXML files" in expected.stderr
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.build(table, alignment="Main")
    e = caught.value
    assert isinstance(e, trackprep.TrackError) and isinstance(e, ValueError)
    assert (e.argument, e.value) == ("alignment", None)
    assert str(e) == f"alignment applies to IFC and LandXML files; {table} is a segment table"
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.build(DATA / "table1.toml", bank_formula="sine")
    assert (caught.value.argument, caught.value.value) == ("bank_formula", "sine")
    assert str(caught.value) == "bank_formula=sine: expected one of asin, atan"
    # The CLI's `--out`, a folder of files, is write()'s out_dir.
    not_a_folder = tmp_path / "file"
    not_a_folder.write_text("")
    expected = cli("build", table, "--out", not_a_folder, check=False)
    assert "the output folder (--out) must be a folder" in expected.stderr
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.build(table).write(not_a_folder)
    assert caught.value.argument == "out_dir"
    assert str(caught.value) == expected.stderr.strip().removeprefix("trackprep: error: ").replace("--out", "out_dir")
    assert "--" not in str(caught.value)


def test_the_lv_errors_name_keywords_where_the_cli_names_options():
    expected = cli("lv", "--flange-angle", "60:80:5", "--mu", "0.3", "--sweep", "--speed", "0:20:10", check=False)
    assert expected.returncode == 2
    message = expected.stderr.strip().removeprefix("trackprep: error: ")
    assert message == "a --speed range needs --climb-velocity, or --flange-height and --climb-time"
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.lv.sweep("60:80:5", 0.3, "0:20:10")
    assert caught.value.argument == "speed"
    assert str(caught.value) == "a speed range needs climb_velocity, or flange_height and climb_time"
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.lv.climb(70, 10, 0.03)
    assert caught.value.argument == "climb_time"
    assert str(caught.value) == "climb_time is needed for a prescribed climb"
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.lv.climb(70, 10, 0.03, radius=-5, climb_time=0.1, wheel_load=1e5, wheel_mass=700)
    assert str(caught.value) == "radius must be positive (omit it for a tangent), got -5 m"


def test_a_file_that_cannot_be_read_is_a_file_error_and_an_os_error(tmp_path):
    missing = tmp_path / "missing.csv"
    expected = cli("build", missing, "--out", tmp_path, check=False)
    assert expected.returncode == 2
    with pytest.raises(OSError) as caught:
        trackprep.build(missing)
    e = caught.value
    assert isinstance(e, trackprep.FileError) and isinstance(e, trackprep.TrackError)
    assert e.file == str(missing) and e.errno == 2  # ENOENT
    assert str(e) in expected.stderr
    # A malformed input is an InputError, not a FileError.
    bad = tmp_path / "bad.csv"
    bad.write_text("s,curvature,superelevation\n0,0,0\n10,x,0\n")
    with pytest.raises(trackprep.InputError) as caught:
        trackprep.build(bad)
    assert not isinstance(caught.value, OSError) and caught.value.line == 3


def test_a_warning_of_the_cli_is_a_python_warning(tmp_path):
    table = pd.DataFrame({"s": [0.0, 50.0, 100.0], "curvature": [0.002, 0.002, 0.002],
                          "superelevation": [-0.05, -0.05, -0.05]})
    with pytest.warns(trackprep.TrackWarning, match="oppos"):
        t = trackprep.build(table)
    assert t.warnings


def test_nadal_and_the_spatial_limit_follow_their_formulas():
    a, mu = math.radians(72), 0.5
    assert round(trackprep.lv.nadal(72, 0.5), 4) == 1.0153
    assert trackprep.lv.nadal(72, 0.5) == pytest.approx((math.tan(a) - mu) / (1 + mu * math.tan(a)), rel=1e-15)
    c_l, c_v = trackprep.lv.coefficients(72, 0.5)
    assert c_v / c_l == pytest.approx(trackprep.lv.nadal(72, 0.5), rel=1e-15)
    assert trackprep.lv.spatial(72, 0.5, 90) == pytest.approx(trackprep.lv.nadal(72, 0.5), rel=1e-15)
    g = math.radians(30)
    assert trackprep.lv.spatial(72, 0.5, 30) == pytest.approx(
        (math.tan(a) - mu * math.sin(g)) / (1 + mu * math.tan(a) * math.sin(g)), rel=1e-14)
    assert trackprep.lv.spatial(80, 0.9, 90, friction_sense="opposing") is None
    assert trackprep.lv.gamma_c(1.0, 1.0) == pytest.approx(45.0)
    with pytest.raises(trackprep.TrackError):
        trackprep.lv.nadal(95, 0.5)


def read_stdout_csv(text):
    return pd.read_csv(io.StringIO(text), keep_default_na=False, na_values=[""])


def assert_table_equals_csv(frame, expected):
    assert list(frame.columns) == list(expected.columns)
    assert len(frame) == len(expected) > 0
    for name in expected.columns:
        if frame[name].dtype == bool:
            assert (frame[name].astype(int).to_numpy() == expected[name].to_numpy()).all(), name
        elif frame[name].dtype == object:
            assert frame[name].tolist() == expected[name].astype(str).tolist(), name
        else:
            assert_same_numbers(frame[name], expected[name], name)


def test_the_lv_tables_equal_the_cli_tables():
    sweep = trackprep.lv.sweep("60:80:5", (0.1, 0.5, 0.2), "0:20:10", climb_velocity=0.1)
    expected = cli("lv", "--flange-angle", "60:80:5", "--mu", "0.1:0.5:0.2", "--speed", "0:20:10",
                   "--climb-velocity", "0.1", "--sweep")
    assert_table_equals_csv(sweep, read_stdout_csv(expected.stdout))

    climb = trackprep.lv.climb(72, 20, 0.03, radius=150, climb_time=0.5, wheel_load=80000, wheel_mass=1200)
    expected = cli("climb", "--flange-angle", "72", "--speed", "20", "--flange-height", "0.03", "--radius",
                   "150", "--climb-time", "0.5", "--wheel-load", "80000", "--wheel-mass", "1200")
    assert_table_equals_csv(climb, read_stdout_csv(expected.stdout))
    assert any("largest L/V needed" in n for n in climb.attrs["notes"])

    accelerations = DATA / "lv" / "wheel_accelerations.csv"
    estimate = trackprep.lv.climb(72, 20, 0.045, radius=150, accelerations=accelerations)
    expected = cli("climb", "--flange-angle", "72", "--speed", "20", "--flange-height", "0.045",
                   "--radius", "150", "--accelerations", accelerations)
    assert_table_equals_csv(estimate, read_stdout_csv(expected.stdout))
    assert estimate["over_flange"].dtype == bool and estimate["over_flange"].any()
    frame = pd.read_csv(accelerations, comment="#")
    from_frame = trackprep.lv.climb(72, 20, 0.045, radius=150, accelerations=frame)
    pd.testing.assert_frame_equal(from_frame, estimate, check_exact=True)

    forces = DATA / "lv" / "wheel_forces.csv"
    found = trackprep.lv.criteria(forces, 72)
    expected = cli("criteria", forces, "--flange-angle", "72", check=False)
    assert_table_equals_csv(found, read_stdout_csv(expected.stdout))
    assert found.attrs["violation"] == (expected.returncode == 1) == found["violation"].any()


def test_node_units_describe_every_column():
    t = trackprep.build(DATA / "table1.toml")
    assert list(trackprep.NODE_UNITS) == list(t.nodes.columns)
    assert trackprep.NODE_UNITS["c_h"][0] == "1/m"
    assert trackprep.NODE_UNITS["phi_frenet"][0] == "rad"


def test_the_readme_examples_run(tmp_path, monkeypatch):
    """Every ```python block of python/README.md, in order, in one namespace."""
    import re

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    assert len(blocks) >= 3
    (tmp_path / "data").symlink_to(DATA)
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in blocks:
        exec(compile(block, "python/README.md", "exec"), namespace)
    assert (tmp_path / "table1_bank_angles.png").stat().st_size > 10_000
    assert namespace["t"].nodes.phi_frenet.min() == pytest.approx(-math.pi / 2)


def test_the_package_ships_its_type_stubs_and_docstrings():
    package = Path(trackprep.__file__).parent
    assert (package / "py.typed").exists()
    stubs = (package / "_native.pyi").read_text()
    assert "def build(" in stubs and "def criteria(" in stubs
    assert "[m]" in trackprep.build.__doc__ and "degrees" in trackprep.lv.nadal.__doc__


def test_a_dataframe_loses_no_digit(tmp_path):
    """Values with all 17 significant digits build the same track from a
    DataFrame (pandas or polars) as from a CSV file holding their repr."""
    s = [0.0, 100.0 / 3.0, 70.123456789012345, 1e2 + 2.0 ** -40]
    curvature = [0.0, 1.0 / 700.0, 1.0 / 700.0, 0.0]
    superelevation = [0.0, 0.1 / 3.0, 0.1 / 3.0, 0.0]
    path = tmp_path / "digits.csv"
    lines = ["s,curvature,superelevation"] + [",".join(map(repr, row)) for row in zip(s, curvature, superelevation)]
    path.write_text("\n".join(lines) + "\n")
    from_file = trackprep.build(path)
    frame = pd.DataFrame({"s": s, "curvature": curvature, "superelevation": superelevation})
    for t in (trackprep.build(frame), trackprep.build(pl.DataFrame(frame.to_dict("list")))):
        pd.testing.assert_frame_equal(t.nodes, from_file.nodes, check_exact=True)
        pd.testing.assert_frame_equal(t.joints, from_file.joints, check_exact=True)


def test_the_cant_pivot_is_a_keyword_with_the_cli_names():
    built = trackprep.build(DATA / "table1.toml", cant_pivot="low_rail")
    assert len(built.nodes) == 79
    with pytest.raises(trackprep.ArgumentError) as caught:
        trackprep.build(DATA / "table1.toml", cant_pivot="sideways")
    assert caught.value.argument == "cant_pivot"
    assert "low_rail" in str(caught.value)


def test_rails_are_the_rails_files_of_the_cli(tmp_path):
    source = DATA / "rails" / "ramp_linear.toml"
    cli("build", source, "--rails", "--cant-pivot", "low_rail", "--out", tmp_path)
    built = trackprep.build(source, cant_pivot="low_rail")
    expected = pd.read_csv(tmp_path / "ramp_linear.rails.csv")
    assert list(built.rails.columns) == list(expected.columns)
    # The same values to the last bit: the CSV holds each float's shortest round-trip form.
    assert (built.rails.to_numpy() == expected.to_numpy()).all()
    joints = pd.read_csv(tmp_path / "ramp_linear.rail_joints.csv")
    pd.testing.assert_frame_equal(built.rail_joints, joints, check_exact=True)
    assert built.rail_joints["right_kink"].max() > 2.4e-3


def test_build_with_irregularities_gives_the_cli_irregular_rails(tmp_path):
    line = DATA / "irregularities" / "line.toml"
    series = trackprep.irregularities(line, spectrum="fra:4", seed=7)
    csv = tmp_path / "series.csv"
    cli("irregularities", line, "--spectrum", "fra:4", "--seed", "7", "--out", tmp_path, "-q")
    cli("build", line, "--rails", "--irregularities", tmp_path / "line.irregularities.csv", "--out", tmp_path, "-q")
    expected = pd.read_csv(tmp_path / "line.rails.csv")
    design = trackprep.build(line).rails
    # A DataFrame (pandas and polars) and a path give the CLI's rails to the last bit.
    for source in (series, pl.from_pandas(series), tmp_path / "line.irregularities.csv"):
        built = trackprep.build(line, irregularities=source)
        assert (built.rails.to_numpy() == expected.to_numpy()).all()
    joints = pd.read_csv(tmp_path / "line.rail_joints.csv")
    pd.testing.assert_frame_equal(built.rail_joints, joints, check_exact=True)
    # The irregularities move the rails: millimetres off the design.
    moved = (built.rails["left_z"] - design["left_z"]).abs().max()
    assert 1e-4 < moved < 0.1
    # A series that does not cover the track is refused, naming what is missing.
    with pytest.raises(trackprep.InputError) as caught:
        trackprep.build(line, irregularities=series[series["station"] < 100.0])
    assert "irregularities DataFrame" in str(caught.value)
    del csv
