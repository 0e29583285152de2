"""trackprep: track preprocessing for railroad vehicle dynamics, in Python.

The same Rust library as the ``trackprep`` command, called in-process::

    import trackprep
    t = trackprep.build("table1.toml")
    t.nodes      # pandas DataFrame: the columns of table1.nodes.csv
    t.joints     # pandas DataFrame: the columns of table1.joints.csv

Units are SI (m, rad, 1/m, m/s) as in the files; the L/V functions of
:mod:`trackprep.lv` take angles in degrees, as the command line does.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, List, NamedTuple, Optional, Sequence, Union
import warnings as _warnings

import numpy as np
import pandas as pd

from . import _native
from . import lv
from ._error import ArgumentError, FileError, InputError, TrackError
from ._frames import pandas_frame, table_csv

__all__ = [
    "build",
    "verify_parquet",
    "Build",
    "Track",
    "Frames",
    "TrackError",
    "InputError",
    "FileError",
    "ArgumentError",
    "TrackWarning",
    "lv",
    "NODE_UNITS",
]

#: The values of the nodes' ``kind`` column, in the order of their codes.
KINDS = tuple(_native.segment_kinds())

#: Unit and meaning of every node column, by name (as docs/columns in the CLI).
NODE_UNITS: Dict[str, tuple] = {name: (unit, text) for name, unit, text in _native.node_column_info()}


class TrackWarning(UserWarning):
    """Something about a track the user should hear (the CLI's warnings)."""


class Frames(NamedTuple):
    """A track's two tables as polars DataFrames."""

    nodes: Any
    joints: Any


Source = Union[str, "os.PathLike[str]", pd.DataFrame, Any]


class Track:
    """One built track: what ``trackprep build`` writes for one alignment.

    Attributes:
        name: the output name (``table1`` for ``table1.toml``; one per
            alignment of an IFC or LandXML file).
        alignment: of an IFC or LandXML file, the alignment's name in the
            file (what ``alignment=`` takes), where it has one.
        segments: number of segments.
        length: track length [m].
        warnings: what the command line would print as warnings.
    """

    def __init__(
        self, handle, name, segments, length, warnings, node_columns, joint_columns, alignment=None
    ):
        self._handle = handle
        self.name: str = name
        self.alignment: Optional[str] = alignment
        self.segments: int = segments
        self.length: float = length
        self.warnings: List[str] = list(warnings)
        self._node_columns = node_columns
        self._joint_columns = joint_columns
        self._nodes: Optional[pd.DataFrame] = None
        self._joints: Optional[pd.DataFrame] = None
        self._rails: Optional[pd.DataFrame] = None
        self._rail_joints: Optional[pd.DataFrame] = None

    def __repr__(self) -> str:
        return (
            f"<trackprep.Track {self.name!r}: {self.segments} segments, "
            f"{self.length:g} m, {self.node_count} nodes>"
        )

    @property
    def node_count(self) -> int:
        """Number of nodes."""
        return len(self._node_columns[0][1])

    @property
    def nodes(self) -> pd.DataFrame:
        """The nodes: the columns of ``<name>.nodes.csv``, in its order and
        with its values (s, station, x, y, z [m]; psi, theta, phi_frenet,
        phi_linear [rad]; c_h, c_v, kappa, tau_* [1/m]; balance speeds [m/s],
        NaN where undefined; q_* the track frame's quaternion; ``segment``
        int64; ``kind`` a categorical of tangent, spiral, curve).
        See :data:`NODE_UNITS` for every column's unit and meaning."""
        if self._nodes is None:
            data = {}
            for name, values in self._node_columns:
                if name == "kind":
                    values = pd.Categorical.from_codes(values, categories=list(KINDS))
                data[name] = values
            self._nodes = pd.DataFrame(data, copy=False)
        return self._nodes

    @property
    def joints(self) -> pd.DataFrame:
        """The discontinuity report: the columns of ``<name>.joints.csv``
        (per quantity its ``_left``, ``_right`` and ``_jump``), NaN or None
        where the CSV field is empty."""
        if self._joints is None:
            self._joints = pandas_frame(self._joint_columns)
        return self._joints

    @property
    def rails(self) -> pd.DataFrame:
        """Both rails at every node (SPEC section 7): the columns of
        ``<name>.rails.csv`` (``trackprep build --rails``) with its values:
        each rail's position [m], heading and grade [rad], horizontal and
        vertical curvature per its own arc length [1/m], its arc length
        [m], and the rails' distance [m]. Computed when first asked for."""
        if self._rails is None:
            self._rails = pd.DataFrame(dict(_native.rail_columns(self._handle)), copy=False)
        return self._rails

    @property
    def rail_joints(self) -> pd.DataFrame:
        """Each rail's kink [rad] and jumps of grade [rad], C_H and C_V
        [1/m] at every joint: the columns of ``<name>.rail_joints.csv``."""
        if self._rail_joints is None:
            self._rail_joints = pd.DataFrame(
                dict(_native.rail_joint_columns(self._handle)), copy=False
            )
        return self._rail_joints

    def to_polars(self) -> Frames:
        """The nodes and joints as polars DataFrames (``kind`` an Enum)."""
        import polars as pl

        nodes = {}
        for name, values in self._node_columns:
            if name == "kind":
                kinds = pl.Series("kind", list(KINDS), dtype=pl.Enum(list(KINDS)))
                nodes[name] = kinds.gather(values.astype(np.uint32))
            else:
                nodes[name] = pl.Series(name, values, nan_to_null=False)
        joints = {}
        for name, values in self._joint_columns:
            if isinstance(values, np.ndarray):
                joints[name] = pl.Series(name, values)
            else:
                joints[name] = pl.Series(name, values, dtype=pl.String)
        return Frames(pl.DataFrame(nodes), pl.DataFrame(joints))

    def write(
        self,
        out_dir: Union[str, "os.PathLike[str]"],
        formats: Sequence[str] = ("csv",),
        compression: str = "zstd",
        mcap_encoding: str = "protobuf",
    ) -> List[Path]:
        """Writes the files ``trackprep build`` writes: ``<name>.nodes.csv``
        and ``<name>.joints.csv`` for ``"csv"``, ``<name>.mcap`` for
        ``"mcap"`` (chunks compressed with ``"zstd"``, ``"lz4"`` or
        ``"none"``; node and joint records as ``"protobuf"`` messages with
        their schemas embedded, or as ``"json"``), ``<name>.nodes.parquet`` and ``<name>.joints.parquet``
        for ``"parquet"``. All files are written whole or none is; returns
        their paths."""
        return _write([self._handle], out_dir, formats, compression, mcap_encoding)


class Build:
    """What :func:`build` returns: the tracks of one source.

    A segment table (CSV, TOML or DataFrame) gives one track; an IFC or
    LandXML file one per alignment, all in :attr:`alignments`. Where there is
    one track, ``.nodes``, ``.joints``, ``.to_polars()`` and the other
    attributes of :class:`Track` are its own.
    """

    def __init__(self, tracks: List[Track], source: str):
        self._tracks = tracks
        self._source = source
        #: The tracks in file order, by the alignment's name in the file (what
        #: ``alignment=`` takes); by output name where an alignment has no
        #: name or shares it with another, and for a segment table.
        names = [t.alignment for t in tracks]
        self.alignments: Dict[str, Track] = {
            (t.alignment if t.alignment is not None and names.count(t.alignment) == 1 else t.name): t
            for t in tracks
        }

    def __repr__(self) -> str:
        names = ", ".join(self.alignments)
        return f"<trackprep.Build of {self._source}: {names}>"

    def _only(self) -> Track:
        if len(self._tracks) != 1:
            raise ArgumentError(
                f"{self._source} has {len(self._tracks)} alignments ({', '.join(self.alignments)}): "
                "take one from .alignments[name], or build(..., alignment=NAME)",
                argument="alignment",
            )
        return self._tracks[0]

    def __getattr__(self, attribute: str):
        if attribute.startswith("_"):
            raise AttributeError(attribute)
        return getattr(self._only(), attribute)

    @property
    def nodes(self) -> pd.DataFrame:
        """The only track's nodes (see :attr:`Track.nodes`)."""
        return self._only().nodes

    @property
    def joints(self) -> pd.DataFrame:
        """The only track's joints report (see :attr:`Track.joints`)."""
        return self._only().joints

    @property
    def rails(self) -> pd.DataFrame:
        """The only track's rails (see :attr:`Track.rails`)."""
        return self._only().rails

    @property
    def rail_joints(self) -> pd.DataFrame:
        """The only track's rail joints (see :attr:`Track.rail_joints`)."""
        return self._only().rail_joints

    def to_polars(self) -> Frames:
        """The only track's nodes and joints as polars DataFrames."""
        return self._only().to_polars()

    def write(
        self,
        out_dir: Union[str, "os.PathLike[str]"],
        formats: Sequence[str] = ("csv",),
        compression: str = "zstd",
        mcap_encoding: str = "protobuf",
    ) -> List[Path]:
        """Writes the files of every track, as ``trackprep build`` does for
        the whole source: all or none. Returns their paths."""
        return _write([t._handle for t in self._tracks], out_dir, formats, compression, mcap_encoding)


def _write(handles, out_dir, formats, compression, mcap_encoding) -> List[Path]:
    if isinstance(formats, str):
        formats = [formats]
    paths = _native.write(handles, os.fspath(out_dir), list(formats), compression, mcap_encoding)
    return [Path(p) for p in paths]


def build(
    source: Source,
    *,
    spacing: Optional[float] = None,
    cant_base: Optional[float] = None,
    gravity: Optional[float] = None,
    bank_formula: Optional[str] = None,
    bank_interpolation: Optional[str] = None,
    stationing: Optional[str] = None,
    alignment: Optional[str] = None,
    cant_pivot: Optional[str] = None,
    placement: Optional[str] = None,
    irregularities: Optional[Source] = None,
    irregularities_layout: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Build:
    """Builds a track and meshes it into nodal frames, as ``trackprep build``.

    Args:
        source: a path (segment-table CSV, TOML track file, IFC 4.3 or
            LandXML), or a pandas or polars DataFrame with the segment
            table's columns (``s``, ``curvature``, ``superelevation``, and
            the optional ones of the CSV table). Errors in a DataFrame name
            the line of its CSV form: row index + 2.
        spacing: largest node spacing [m] (``--spacing``).
        cant_base: cant base B [m] (``--cant-base``).
        gravity: g [m/s²] (``--gravity``).
        bank_formula: ``"asin"`` or ``"atan"`` (``--bank-formula``).
        bank_interpolation: ``"angle"``, ``"cant"`` or ``"ifcopenshell"`` (``--bank-interpolation``).
        stationing: ``"arc"`` or ``"horizontal"`` (``--stationing``).
        alignment: of an IFC or LandXML file, build only this alignment.
        cant_pivot: the line the track is canted about, ``"centreline"``,
            ``"low_rail"``, ``"high_rail"``, ``"left_rail"`` or
            ``"right_rail"`` (``--cant-pivot``; SPEC section 7).
        placement: of an IFC or LandXML file, ``"stated"`` (the default:
            each element from its own stated start) or ``"integrated"``
            (one curve from the first point) (``--placement``; docs/import.md).
        irregularities: irregularities the rails carry (``build
            --irregularities FILE --rails``): a path to a series by station, or
            a pandas or polars DataFrame with its columns (``station`` and the
            rail or centre channels in metres, as :func:`irregularities`
            returns). ``.rails`` and ``.rail_joints`` then carry them.
        irregularities_layout: the layout TOML of another file layout
            (``--irregularities-layout``: column names, units, signs).

    Returns:
        A :class:`Build`; ``.nodes`` and ``.joints`` are pandas DataFrames
        equal to the CLI's CSV files.

    Raises:
        InputError: the input is not usable (a TrackError and ValueError,
            with the CLI's message and ``file``, ``line``, ``column``).
        FileError: a file could not be read (also an OSError).
        ArgumentError: an argument is not usable, or does not apply.
    """
    options = dict(
        spacing=spacing,
        cant_base=cant_base,
        gravity=gravity,
        bank_formula=bank_formula,
        bank_interpolation=bank_interpolation,
        stationing=stationing,
        alignment=alignment,
        cant_pivot=cant_pivot,
        placement=placement,
    )
    if irregularities is not None:
        irregular_text = table_csv(irregularities)
        if irregular_text is not None:
            options["irregularities_text"] = irregular_text
        elif isinstance(irregularities, (str, os.PathLike)):
            options["irregularities"] = os.fspath(irregularities)
        else:
            raise TypeError(
                "build(irregularities=) takes a path or a pandas or polars DataFrame, "
                f"not {type(irregularities).__name__}"
            )
    if irregularities_layout is not None:
        options["irregularities_layout"] = os.fspath(irregularities_layout)
    text = table_csv(source)
    if text is not None:
        built = _native.build(text=text, **options)
        label = "DataFrame"
    elif isinstance(source, (str, os.PathLike)):
        built = _native.build(path=os.fspath(source), **options)
        label = os.fspath(source)
    else:
        raise TypeError(f"build() takes a path or a pandas or polars DataFrame, not {type(source).__name__}")
    tracks = [Track(*t) for t in built]
    for t in tracks:
        # One warning per track: a long line can have hundreds, all in .warnings.
        if t.warnings:
            more = len(t.warnings) - 1
            tail = f" (and {more} more in .warnings)" if more else ""
            _warnings.warn(f"{t.name}: {t.warnings[0]}{tail}", TrackWarning, stacklevel=2)
    return Build(tracks, label)


def irregularities(
    source: Union[str, "os.PathLike[str]"],
    *,
    spectrum: str,
    seed: int,
    band: str = "1:300",
    spacing: float = 0.25,
    alignment: Optional[str] = None,
) -> pd.DataFrame:
    """Synthesizes track irregularities along a track, as ``trackprep irregularities``.

    Args:
        source: the track (segment-table CSV, TOML track file, IFC 4.3 or LandXML).
        spectrum: ``"fra:1"`` … ``"fra:6"``, ``"german:low"``, ``"german:high"``
            or a spectrum TOML file (``--spectrum``).
        seed: the seed of the random phases and frequencies (``--seed``).
        band: the wavelength band ``"LMIN:LMAX"`` in metres (``--band``).
        spacing: the largest distance between samples [m] (``--spacing``).
        alignment: of an IFC or LandXML file, the alignment to use.

    Returns:
        A pandas DataFrame with the columns of ``<name>.irregularities.csv``
        (``station``, the four rail channels and the four centre forms, in
        metres), the same values the CLI writes for the same seed.

    Raises:
        InputError, FileError, ArgumentError: as :func:`build`.
    """
    columns = _native.irregularities(
        os.fspath(source), spectrum, seed, band=band, spacing=spacing, alignment=alignment
    )
    return pd.DataFrame(dict(columns))


def verify_parquet(path: Union[str, "os.PathLike[str]"]) -> str:
    """Checks a ``.nodes.parquet`` or ``.joints.parquet`` file that trackprep
    wrote before you read it with polars, pandas or DuckDB, which do not
    check Parquet's page checksums: its columns must be a node file's or a
    joints report's, and every column chunk's bytes and place must match the
    checksums written with them (as ``trackprep export`` checks). pyarrow
    checks the page checksums itself with
    ``pq.read_table(path, page_checksum_verification=True)``.

    Returns:
        The table the file holds, ``"nodes"`` or ``"joints"``.

    Raises:
        InputError: the file is damaged, not a trackprep table, or has no
            checksums (written by an older trackprep); the message names the
            file, the row group and the column.
        FileError: the file could not be read (also an OSError).
    """
    return _native.verify_parquet(os.fspath(path))
