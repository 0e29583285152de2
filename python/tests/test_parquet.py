"""`trackprep build --format parquet` read by the usual readers with no
options: polars, pyarrow and DuckDB see the CSV's values, bit for bit."""

import os
from pathlib import Path

import duckdb
import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest

from test_trackprep import DATA, TESTS, assert_frame_equals_csv, cli

TRACKS = [
    DATA / "table1.toml",
    DATA / "check" / "line_160.toml",
    TESTS / "landxml" / "geoviite_clothoids_excerpt.xml",
]


@pytest.mark.parametrize("path", TRACKS, ids=lambda p: p.name)
def test_polars_pyarrow_and_duckdb_read_the_csv_values(path, tmp_path):
    cli("build", path, "--out", tmp_path, "-q", "--format", "csv,parquet")
    stems = sorted(p.name[: -len(".nodes.csv")] for p in tmp_path.glob("*.nodes.csv"))
    assert stems
    for stem in stems:
        for table in ("nodes", "joints"):
            parquet = tmp_path / f"{stem}.{table}.parquet"
            csv = tmp_path / f"{stem}.{table}.csv"
            readers = {
                "polars": pl.read_parquet(parquet).to_pandas(),
                "pyarrow": pq.read_table(parquet).to_pandas(),
                "duckdb": duckdb.sql(f"SELECT * FROM '{parquet}'").df(),
            }
            for name, frame in readers.items():
                # Nulls read back as None in text columns and NaN in number columns, as the CSV's empty fields.
                for column in frame.columns:
                    if frame[column].dtype == object or str(frame[column].dtype).startswith(("string", "str")):
                        frame[column] = frame[column].astype(object).where(frame[column].notna(), None)
                try:
                    assert_frame_equals_csv(frame, csv)
                except AssertionError as e:
                    raise AssertionError(f"{name} reading {parquet.name}: {e}") from e


def test_the_schema_types_and_units(tmp_path):
    cli("build", DATA / "table1.toml", "--out", tmp_path, "-q", "--format", "parquet")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table1.joints.parquet", "table1.nodes.parquet"]
    nodes = pq.read_table(tmp_path / "table1.nodes.parquet")
    schema = {f.name: str(f.type) for f in nodes.schema}
    assert schema["s"] == "double" and schema["segment"] == "int64" and schema["kind"] == "string"
    assert not nodes.schema.field("s").nullable and nodes.schema.field("balance_speed_track").nullable
    meta = pq.read_metadata(tmp_path / "table1.nodes.parquet")
    kv = {k.decode(): v.decode() for k, v in meta.metadata.items()}
    assert kv["c_h.unit"] == "1/m" and kv["phi_frenet.unit"] == "rad" and "Frenet" in kv["phi_frenet.description"]
    # kind is dictionary-encoded: three distinct words.
    column = meta.row_group(0).column(meta.schema.names.index("kind"))
    assert any("DICT" in e for e in column.encodings), column.encodings
    joints = pq.read_table(tmp_path / "table1.joints.parquet")
    assert str(joints.schema.field("joint").type) == "int64"
    assert joints.column("closure_position").null_count == joints.num_rows
