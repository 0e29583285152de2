"""Wheel-climb L/V analysis (Shabana, *Spatial-dynamics formulation of the
L/V ratio*, cited P2-n): the functions of ``trackprep lv``, ``trackprep
climb`` and ``trackprep criteria``, with their names and units.

Angles are in degrees, as on the command line; speeds in m/s, lengths in m,
forces in N, times in s. Tables come back as pandas DataFrames with the
CLI's CSV columns (unit suffixes ``_deg``, ``_m_s`` …), NaN where the CSV
leaves a field empty; ``df.attrs["notes"]`` holds what the CLI prints on
standard error.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

import pandas as pd

from . import _native
from ._frames import pandas_frame, table_csv

__all__ = ["nadal", "coefficients", "gamma_c", "spatial", "sweep", "climb", "criteria"]

Range = Union[float, str, Sequence[float]]
PathOrFrame = Union[str, "os.PathLike[str]", pd.DataFrame, Any]


def nadal(flange_angle: float, mu: float) -> float:
    """Nadal's single-wheel L/V limit (tan α − μ)/(1 + μ tan α) (P2-12).

    Args:
        flange_angle: α [degrees], strictly between 0 and 90.
        mu: wheel/rail friction coefficient μ [-], ≥ 0.

    >>> round(nadal(72, 0.5), 4)
    1.0153
    """
    return _native.nadal(float(flange_angle), float(mu))


def coefficients(flange_angle: float, mu: float) -> tuple:
    """The climb-equation coefficients (c_L, c_V) = (cos α + μ sin α,
    sin α − μ cos α) (P2-11), α in degrees."""
    return _native.coefficients(float(flange_angle), float(mu))


def gamma_c(climb_velocity: float, speed: float) -> float:
    """The friction-direction angle γ_c [degrees], tan γ_c = v_c / v_l
    (P2-29), from the climb velocity v_c along the flange and the forward
    sliding velocity v_l [m/s]."""
    return _native.gamma_c(float(climb_velocity), float(speed))


def spatial(flange_angle: float, mu: float, gamma_c: float, friction_sense: str = "nadal") -> Optional[float]:
    """The spatial L/V limit (tan α − μ sin γ_c)/(1 + μ tan α sin γ_c)
    (P2-33); γ_c = 90 gives Nadal's limit.

    Args:
        flange_angle: α [degrees].
        mu: μ [-].
        gamma_c: γ_c [degrees] in [0, 90].
        friction_sense: ``"nadal"`` (friction up the flange, as Nadal) or
            ``"opposing"`` (down the flange).

    Returns:
        The limit, or None where no finite limit exists (friction lock:
        opposing friction with μ tan α sin γ_c ≥ 1).
    """
    return _native.spatial(float(flange_angle), float(mu), float(gamma_c), friction_sense)


def _range(value: Optional[Range]) -> Optional[str]:
    """A range as the CLI writes it: one value, ``"START:STOP:STEP"``, or a
    (start, stop, step) triple."""
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return repr(float(value))
    parts = list(value)
    if len(parts) != 3:
        raise ValueError(f"a range is (start, stop, step), got {value!r}")
    return ":".join(repr(float(p)) for p in parts)


def _frame(table) -> pd.DataFrame:
    names, columns, notes = table
    frame = pandas_frame(zip(names, columns))
    frame.attrs["notes"] = list(notes)
    return frame


def _csv_source(value: PathOrFrame, what: str):
    """(path, text) of a file path or a DataFrame of measured series."""
    text = table_csv(value)
    if text is not None:
        return what, text
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value), None
    raise TypeError(f"{what}: expected a path or a DataFrame, not {type(value).__name__}")


def sweep(
    flange_angle: Range,
    mu: Range,
    speed: Optional[Range] = None,
    *,
    climb_velocity: Optional[float] = None,
    flange_height: Optional[float] = None,
    climb_time: Optional[float] = None,
    friction_sense: str = "nadal",
) -> pd.DataFrame:
    """``trackprep lv --sweep``: Nadal's and the spatial limit over ranges.

    Args:
        flange_angle: α [degrees]: a value, ``"60:80:1"`` or ``(60, 80, 1)``
            (inclusive).
        mu: μ [-], a value or range.
        speed: forward sliding velocity v_l [m/s], a value or range; needs
            ``climb_velocity`` or ``flange_height`` and ``climb_time``.
        climb_velocity: v_c along the flange [m/s].
        flange_height: h [m] climbed in ``climb_time`` [s]: v_c = h/(T sin α).
        friction_sense: ``"nadal"`` or ``"opposing"``.

    Returns:
        Columns flange_angle_deg, mu, speed_m_s, climb_velocity_m_s,
        gamma_c_deg, tan_alpha, nadal_lv, c_l, c_v, spatial_lv.
    """
    return _frame(
        _native.sweep(
            _range(flange_angle),
            _range(mu),
            _range(speed),
            climb_velocity,
            flange_height,
            climb_time,
            friction_sense,
        )
    )


def climb(
    flange_angle: float,
    speed: float,
    flange_height: float,
    *,
    mu: float = 0.5,
    radius: Optional[float] = None,
    track: Optional[Union[str, "os.PathLike[str]"]] = None,
    station: Optional[float] = None,
    bank_angle: float = 0.0,
    contact_offset: float = 0.0,
    climb_time: Optional[float] = None,
    profile: str = "cubic",
    wheel_load: Optional[float] = None,
    wheel_mass: Optional[float] = None,
    steps: int = 100,
    accelerations: Optional[PathOrFrame] = None,
    friction_sense: str = "nadal",
) -> pd.DataFrame:
    """``trackprep climb``: the spatial climb model on a curve (P2-13 to P2-34).

    Without ``accelerations``: the prescribed climb of ``profile``
    (``"linear"``, ``"cubic"``, ``"cycloid"``) rising ``flange_height`` [m]
    in ``climb_time`` [s], with the forces for ``wheel_load`` [N] and
    ``wheel_mass`` [kg]. With ``accelerations`` (a CSV path or a DataFrame
    with t [s], a_long, a_lat, a_vert [m/s²]): the climb estimated from them.

    Args:
        flange_angle: α [degrees]; speed: forward speed v [m/s] > 0;
        radius: curve radius [m] (omit for a tangent), or ``track`` (a track
            file) with ``station`` [m] to take |C_H| from;
        bank_angle: φ^r [degrees]; contact_offset: ū_o2 [m];
        steps: time steps of the prescribed climb.

    Returns:
        The CLI's climb table (t_s, climb_m, …, lv_required,
        lv_spatial_quasi_static, lv_nadal; or the estimate's t_s …
        over_flange as bool).
    """
    path, text = (None, None)
    if accelerations is not None:
        path, text = _csv_source(accelerations, "accelerations")
    return _frame(
        _native.climb(
            float(flange_angle),
            float(speed),
            float(flange_height),
            mu=float(mu),
            radius=radius,
            track=os.fspath(track) if track is not None else None,
            station=station,
            bank_angle=float(bank_angle),
            contact_offset=float(contact_offset),
            climb_time=climb_time,
            profile=profile,
            wheel_load=wheel_load,
            wheel_mass=wheel_mass,
            steps=int(steps),
            accelerations=path,
            accelerations_text=text,
            friction_sense=friction_sense,
        )
    )


def criteria(
    measured: PathOrFrame,
    flange_angle: float,
    *,
    mu: float = 0.5,
    speed: Optional[float] = None,
    axle_sum_limit: float = 1.5,
    aar_limit: float = 1.0,
    aar_duration: float = 0.05,
    jnr_limit: float = 0.8,
    jnr_constant: float = 0.04,
    fra_distance: float = 1.524,
) -> pd.DataFrame:
    """``trackprep criteria``: Nadal, Weinstock, AAR 50 ms, JNR and FRA 5 ft
    exceedances of measured L and V.

    Args:
        measured: a CSV path or a DataFrame with t [s] and/or distance [m],
            and l_left, v_left and/or l_right, v_right [N].
        flange_angle: α [degrees] for Nadal's limit; mu: μ (FRA uses 0.5).
        speed: constant forward speed [m/s] to convert time to distance.
        axle_sum_limit, aar_limit, jnr_limit: L/V limits [-];
        aar_duration, jnr_constant: [s]; fra_distance: [m] (5 ft).

    Returns:
        The exceedance table (criterion, channel, limit, start_time_s, …,
        censored, violation as bool); ``attrs["violation"]`` is True when
        any exceedance violates its criterion (the CLI's exit status 1).
    """
    path, text = _csv_source(measured, "measured")
    table, violation = _native.criteria(
        path,
        float(flange_angle),
        mu=float(mu),
        speed=speed,
        axle_sum_limit=float(axle_sum_limit),
        aar_limit=float(aar_limit),
        aar_duration=float(aar_duration),
        jnr_limit=float(jnr_limit),
        jnr_constant=float(jnr_constant),
        fra_distance=float(fra_distance),
        measured_text=text,
    )
    frame = _frame(table)
    frame.attrs["violation"] = bool(violation)
    return frame
