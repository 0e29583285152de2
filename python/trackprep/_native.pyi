"""Type stubs of the compiled module (the Rust library, in-process)."""

from os import PathLike
from typing import Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Column = Union[npt.NDArray[np.float64], npt.NDArray[np.int64], npt.NDArray[np.uint8], npt.NDArray[np.bool_], list[Optional[str]]]
_Path = Union[str, PathLike[str]]

class TrackHandle: ...

def irregularities(
    path: _Path,
    spectrum: str,
    seed: int,
    band: str = "1:300",
    spacing: float = 0.25,
    alignment: Optional[str] = None,
) -> list[tuple[str, _Column]]: ...
def build(
    path: Optional[_Path] = None,
    text: Optional[str] = None,
    label: str = "DataFrame",
    name: str = "dataframe",
    spacing: Optional[float] = None,
    cant_base: Optional[float] = None,
    gravity: Optional[float] = None,
    bank_formula: Optional[str] = None,
    bank_interpolation: Optional[str] = None,
    stationing: Optional[str] = None,
    alignment: Optional[str] = None,
    cant_pivot: Optional[str] = None,
    placement: Optional[str] = None,
    irregularities: Optional[_Path] = None,
    irregularities_text: Optional[str] = None,
    irregularities_layout: Optional[_Path] = None,
) -> list[tuple[TrackHandle, str, int, float, list[str], list[tuple[str, _Column]], list[tuple[str, _Column]], Optional[str]]]: ...
def write(
    tracks: Sequence[TrackHandle],
    out_dir: _Path,
    formats: Sequence[str],
    compression: str = "zstd",
    mcap_encoding: str = "protobuf",
) -> list[str]: ...
def verify_parquet(path: _Path) -> str: ...
def nadal(flange_angle: float, mu: float) -> float: ...
def coefficients(flange_angle: float, mu: float) -> tuple[float, float]: ...
def gamma_c(climb_velocity: float, speed: float) -> float: ...
def spatial(flange_angle: float, mu: float, gamma_c: float, friction_sense: str = "nadal") -> Optional[float]: ...
def sweep(
    flange_angle: str,
    mu: str,
    speed: Optional[str] = None,
    climb_velocity: Optional[float] = None,
    flange_height: Optional[float] = None,
    climb_time: Optional[float] = None,
    friction_sense: str = "nadal",
) -> tuple[list[str], list[_Column], list[str]]: ...
def climb(
    flange_angle: float,
    speed: float,
    flange_height: float,
    mu: float = 0.5,
    radius: Optional[float] = None,
    track: Optional[_Path] = None,
    station: Optional[float] = None,
    bank_angle: float = 0.0,
    contact_offset: float = 0.0,
    climb_time: Optional[float] = None,
    profile: str = "cubic",
    wheel_load: Optional[float] = None,
    wheel_mass: Optional[float] = None,
    steps: int = 100,
    accelerations: Optional[_Path] = None,
    accelerations_text: Optional[str] = None,
    friction_sense: str = "nadal",
) -> tuple[list[str], list[_Column], list[str]]: ...
def criteria(
    measured: _Path,
    flange_angle: float,
    mu: float = 0.5,
    speed: Optional[float] = None,
    axle_sum_limit: float = 1.5,
    aar_limit: float = 1.0,
    aar_duration: float = 0.05,
    jnr_limit: float = 0.8,
    jnr_constant: float = 0.04,
    fra_distance: float = 1.524,
    measured_text: Optional[str] = None,
) -> tuple[tuple[list[str], list[_Column], list[str]], bool]: ...
def node_column_info() -> list[tuple[str, str, str]]: ...
def segment_kinds() -> list[str]: ...
