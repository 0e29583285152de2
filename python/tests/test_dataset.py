"""`trackprep convert --format parquet --dataset`: the batch's Parquet outputs
as one Hive-partitioned dataset, read as one table by DuckDB and polars with
the values of the per-file Parquet outputs and a `line` column."""

import shutil

import duckdb
import polars as pl
import pytest
from polars.testing import assert_frame_equal

from test_trackprep import DATA, TESTS, cli

IFC = TESTS / "ifc" / "IFC-OriginalFiles" / "CantAlignment" / "TS7_Clothoid_100.0_300_1000_0.1_0.03_1_Meter.ifc"
# The second file's name needs escaping in a partition path: a space, `=` and `%`.
ODD_NAME = "net a=b%"


def quote(name):
    """`name` as a Hive partition value: Hive's escaped characters (and space, `<`, `>`, `|`) as %XX."""
    special = set('"#%\'*/:=?\\{[]^ <>|')
    return "".join(f"%{ord(c):02X}" if c in special or ord(c) < 32 or ord(c) == 127 else c for c in name)


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    """A batch of CSV tables, a LandXML file of two alignments and an IFC file, converted with --dataset."""
    src = tmp_path_factory.mktemp("src")
    for f in (DATA / "surveys").glob("*.csv"):
        shutil.copy(f, src / f.name)
    shutil.copy(DATA / "import" / "two_alignments.xml", src / f"{ODD_NAME}.xml")
    shutil.copy(TESTS / "landxml" / "geoviite_clothoids_excerpt.xml", src / "geoviite.xml")
    shutil.copy(IFC, src / "ts7.ifc")
    out = tmp_path_factory.mktemp("out")
    cli("convert", src, "--format", "csv,parquet", "--dataset", "-q", "-o", out)
    lines = sorted(p.name[: -len(".nodes.parquet")] for p in out.glob("*.nodes.parquet"))
    return out, lines


def test_every_line_has_one_partition_per_table_named_as_hive_escapes_it(network):
    out, lines = network
    assert f"{ODD_NAME}.Main_line" in lines and "si" in lines and "ts7" in lines
    for table in ("nodes", "joints"):
        parts = sorted(p.relative_to(out / table).as_posix() for p in (out / table).rglob("*.parquet"))
        assert parts == sorted(f"line={quote(n)}/part-0.parquet" for n in lines)
        assert (out / table / "line=net%20a%3Db%25.Siding" / "part-0.parquet").is_file()
        # The partition holds the per-file output's bytes.
        for n in lines:
            part = out / table / f"line={quote(n)}" / "part-0.parquet"
            assert part.read_bytes() == (out / f"{n}.{table}.parquet").read_bytes()


def _per_file(out, lines, table):
    """The per-file Parquet outputs of `table`, each with its `line`, in one frame."""
    return pl.concat(
        [pl.read_parquet(out / f"{n}.{table}.parquet").with_columns(line=pl.lit(n)) for n in lines]
    )


def _order(frame, table):
    return frame.sort(["line", "s" if table == "nodes" else "joint"], maintain_order=True)


@pytest.mark.parametrize("table", ["nodes", "joints"])
def test_duckdb_reads_the_dataset_as_one_table_with_the_per_file_values(network, table):
    out, lines = network
    expected = _order(_per_file(out, lines, table), table)
    frame = duckdb.sql(
        f"SELECT * FROM read_parquet('{out}/{table}/**/*.parquet', hive_partitioning = true)"
    ).pl()
    assert frame.columns == expected.columns
    # Every line, but those without a row (a one-segment alignment has no joint).
    assert sorted(frame["line"].unique().to_list()) == sorted(expected["line"].unique().to_list())
    assert len(expected["line"].unique()) >= len(lines) - (table == "joints")
    assert_frame_equal(_order(frame, table), expected, check_exact=True)


@pytest.mark.parametrize("table", ["nodes", "joints"])
def test_polars_reads_the_dataset_as_one_table_with_the_per_file_values(network, table):
    out, lines = network
    expected = _order(_per_file(out, lines, table), table)
    frame = pl.scan_parquet(out / table / "**" / "*.parquet", hive_partitioning=True).collect()
    assert frame.columns == expected.columns
    # Every line, but those without a row (a one-segment alignment has no joint).
    assert sorted(frame["line"].unique().to_list()) == sorted(expected["line"].unique().to_list())
    assert len(expected["line"].unique()) >= len(lines) - (table == "joints")
    assert_frame_equal(_order(frame, table), expected, check_exact=True)


# The query of docs/convert.md.
WORST_JOINTS = """
SELECT line, joint, s, station, left_kind, right_kind, c_h_jump
FROM read_parquet('{out}/joints/**/*.parquet', hive_partitioning = true)
WHERE c_h_jump IS NOT NULL
ORDER BY abs(c_h_jump) DESC, line, joint
LIMIT 20
"""


def test_the_documented_query_finds_the_worst_joints_of_the_network(network):
    out, lines = network
    worst = duckdb.sql(WORST_JOINTS.format(out=out)).pl()
    every = _per_file(out, lines, "joints").filter(pl.col("c_h_jump").is_not_null())
    assert len(worst) == min(20, len(every))
    top = every["c_h_jump"].abs().sort(descending=True).head(len(worst))
    assert worst["c_h_jump"].abs().to_list() == top.to_list()
    assert set(worst["line"]) <= set(lines)
    assert WORST_JOINTS.format(out="out/network").strip() in (DATA.parent / "docs" / "convert.md").read_text()
