"""Results files: an :class:`xarray.Dataset` view of a Result, NetCDF and CSV.

The dataset has a ``time`` dimension (s) with the fixed-frame positions and
velocities of the rotor, the TDB centre and the TDB base, the rotor in the
synchronously rotating frame of the key mark ``w = u + i v = z exp(-i Omega t)``
(the paper's unbalance force along +u), the contact forces and penetration, the
AMB force and, for the nonlinear AMB, the coil currents along a
``magnet`` dimension (``"+x", "-x", "+y", "-y"``). Contact episodes lie
along an ``episode`` dimension; ``final_state`` along ``state``. Complex
numbers are never stored, only their real (x) and imaginary (y) parts.
Global attributes hold the scenario as JSON (:mod:`ambcontact.files.serialize`),
the ambcontact version, the status, ``t_final``, the solver statistics and
the conventions.

>>> import tempfile, pathlib
>>> from ambcontact import presets, simulate
>>> result = simulate(presets.paper("fig3"))
>>> path = pathlib.Path(tempfile.mkdtemp()) / "fig3.nc"
>>> save_netcdf(result, path)
>>> back = load_netcdf(path)
>>> back.scenario == result.scenario, back.status.name, bool((back.t == result.t).all())
(True, 'SUCCESS', True)
"""

from __future__ import annotations

import errno
import json
import math
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .._version import __version__
from ..engine.integrator import scheme_name
from ..engine.result import ContactEpisode, Result, SolverStats, Status
from ..engine.state_layout import StateLayout, disk_layout
from ..errors import AmbContactError
from ..machine.disk_scenario import disk_machine
from ..machine.layout import state_layout
from ..machine.packing import run_scheme
from .atomic import WriteError, atomic_write, reason
from .interrupts import interrupt_deferred
from .serialize import scenario_from_dict, scenario_to_dict

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "MAGNETS",
    "ResultsFileError",
    "ResultsWriteError",
    "load_netcdf",
    "save_csv",
    "save_dataset",
    "save_netcdf",
    "to_dataset",
]

#: Value of the ``ambcontact_format`` global attribute that marks a results file.
FORMAT_NAME = "ambcontact results"
#: Layout version of the results file (``ambcontact_format_version``).
FORMAT_VERSION = 1
#: The magnets of the nonlinear AMB, in the column order of ``Result.coil_currents``.
MAGNETS = ("+x", "-x", "+y", "-y")

CONVENTIONS = (
    "SI units; complex positions z = x + i y in the fixed frame, stored as their x and y "
    "parts; rotating frame of the key mark w = u + i v = z exp(-i Omega t), in which the "
    "unbalance force points along exp(i phi_u); angles in degrees; phases (unbalance, "
    "synchronous AMB force, TDB whirl) measured from the key mark"
)

_ROTATING = "rotating frame of the key mark, w = z exp(-i Omega t)"

# name: (Result attribute, part, units, long_name)
_TIME_VARIABLES: dict[str, tuple[str, str, str, str]] = {
    "rotor_x": ("rotor_position", "real", "m", "rotor centre x, fixed frame"),
    "rotor_y": ("rotor_position", "imag", "m", "rotor centre y, fixed frame"),
    "rotor_vx": ("rotor_velocity", "real", "m/s", "rotor centre velocity x, fixed frame"),
    "rotor_vy": ("rotor_velocity", "imag", "m/s", "rotor centre velocity y, fixed frame"),
    "tdb_x": ("tdb_position", "real", "m", "TDB centre x, fixed frame"),
    "tdb_y": ("tdb_position", "imag", "m", "TDB centre y, fixed frame"),
    "tdb_vx": ("tdb_velocity", "real", "m/s", "TDB centre velocity x, fixed frame"),
    "tdb_vy": ("tdb_velocity", "imag", "m/s", "TDB centre velocity y, fixed frame"),
    "base_x": ("base_position", "real", "m", "TDB base x, fixed frame"),
    "base_y": ("base_position", "imag", "m", "TDB base y, fixed frame"),
    "rotating_u": ("rotating_position", "real", "m", f"rotor centre u, {_ROTATING}"),
    "rotating_v": ("rotating_position", "imag", "m", f"rotor centre v, {_ROTATING}"),
    "normal_force": ("normal_force", "", "N", "contact normal force (>= 0)"),
    "friction_force": ("friction_force", "", "N",
                       "contact friction force along the tangent i n (negative opposes a "
                       "positive slip)"),
    "penetration": ("penetration", "", "m",
                    "penetration |z - zB| - c_r (negative when apart)"),
    "amb_force_x": ("amb_force", "real", "N", "AMB feedback force on the rotor x"),
    "amb_force_y": ("amb_force", "imag", "N", "AMB feedback force on the rotor y"),
}
#: Variables rebuilt as complex arrays on loading (the rotating frame is derived).
_COMPLEX = {"rotor_position": ("rotor_x", "rotor_y"), "rotor_velocity": ("rotor_vx", "rotor_vy"),
            "tdb_position": ("tdb_x", "tdb_y"), "tdb_velocity": ("tdb_vx", "tdb_vy"),
            "base_position": ("base_x", "base_y"), "amb_force": ("amb_force_x", "amb_force_y")}
_REAL = ("normal_force", "friction_force", "penetration")
_STATS = ("steps", "rejected_steps", "rhs_evaluations", "events", "wall_time_s")


class ResultsFileError(AmbContactError, OSError):
    """A results file is missing, unreadable or not an ambcontact results file; or it could
    not be written (then :class:`~ambcontact.files.atomic.WriteError`, which it is too)."""


class ResultsWriteError(ResultsFileError, WriteError):
    """A results file could not be written; an existing file of that name is unchanged."""


def to_dataset(result: Result) -> xr.Dataset:
    """The time histories, episodes and metadata of ``result`` as a Dataset.

    Parameters
    ----------
    result : Result
        A finished run (from :func:`ambcontact.simulate` or :func:`load_netcdf`).

    Returns
    -------
    xarray.Dataset
        Dimensions ``time`` (s), ``episode`` and ``state``, plus ``magnet``
        for the nonlinear AMB (variable ``coil_current``). Every variable
        has ``units`` and ``long_name``; the global attributes are described
        in the module docstring.

    Examples
    --------
    >>> from ambcontact import presets, simulate
    >>> ds = to_dataset(simulate(presets.paper("fig3")))
    >>> ds["rotor_x"].attrs["units"], "coil_current" in ds, ds.attrs["status"]
    ('m', False, 'SUCCESS')
    """
    if not isinstance(result, Result):
        raise TypeError(f"to_dataset() takes a Result, not {type(result).__name__}")
    data = {**_time_variables(result), **_episode_variables(result),
            "final_state": ("state", np.asarray(result.final_state, float),
                            {"units": "1", "long_name": "full state vector at t_final (SI, "
                             "named by the state coordinate)"})}
    coords: dict[str, tuple] = {
        "time": ("time", np.asarray(result.t, float), {"units": "s", "long_name": "time"}),
        "state": ("state", np.array(result.layout.names, dtype=str),
                  {"units": "1", "long_name": "state name (block:component, "
                                             "machine.layout.state_layout)"}),
        "episode": ("episode", np.arange(len(result.episodes)),
                    {"units": "1", "long_name": "contact episode number"}),
    }
    if result.coil_currents is not None:
        coords["magnet"] = ("magnet", np.array(MAGNETS, dtype=object),
                            {"units": "1", "long_name": "electromagnet (axis and side)"})
    return xr.Dataset(data, coords=coords, attrs=_global_attributes(result))


def _time_variables(result: Result) -> dict[str, tuple]:
    """The sampled histories (dimension ``time``; ``magnet`` too for coil currents)."""
    data: dict[str, tuple] = {}
    for name, (attr, part, units, long_name) in _TIME_VARIABLES.items():
        values = np.asarray(getattr(result, attr))
        values = getattr(values, part) if part else values
        data[name] = ("time", np.asarray(values, dtype=float),
                      {"units": units, "long_name": long_name})
    if result.coil_currents is not None:
        data["coil_current"] = (("time", "magnet"), np.asarray(result.coil_currents, float),
                                {"units": "A", "long_name": "coil current of each magnet"})
    return data


def _episode_variables(result: Result) -> dict[str, tuple]:
    """Start, end and peak force of each contact episode (dimension ``episode``)."""
    episodes = result.episodes
    return {
        "episode_start": ("episode", np.array([e.start for e in episodes], float),
                          {"units": "s", "long_name": "contact onset time"}),
        "episode_end": ("episode",
                        np.array([math.nan if e.end is None else e.end for e in episodes],
                                 float),
                        {"units": "s",
                         "long_name": "contact loss time (NaN: in contact at the end)"}),
        "episode_peak_force": ("episode", np.array([e.peak_force for e in episodes], float),
                               {"units": "N", "long_name": "peak normal contact force"}),
    }


def _global_attributes(result: Result) -> dict:
    """Format, version, scenario, status, solver statistics and conventions."""
    stats = {f"solver_{k}": getattr(result.stats, k) for k in _STATS}
    return {
        "title": "ambcontact simulation results",
        "ambcontact_format": FORMAT_NAME,
        "ambcontact_format_version": FORMAT_VERSION,
        "ambcontact_version": __version__,
        "scenario": json.dumps(scenario_to_dict(result.scenario)),
        "amb_model": result.scenario.system.amb.kind,
        "status": result.status.name,
        "status_message": result.status.value,
        "t_final": float(result.t_final),
        **stats,
        "conventions": CONVENTIONS,
    }


def _free_bytes(folder: Path) -> float:
    try:
        st = os.statvfs(folder)
    except OSError:
        return math.inf
    return st.f_bavail * st.f_frsize


def save_dataset(ds: xr.Dataset, path: str | os.PathLike, what: str = "the NetCDF file") -> None:
    """Write any Dataset to a NetCDF-4 file, atomically (:mod:`ambcontact.files.atomic`).

    Ctrl-C waits for the write to finish. A failed write (disk full, quota,
    I/O error) leaves an existing file of that name as it was.

    Raises
    ------
    ResultsWriteError
        With the reason (the NetCDF library reports a full disk as an HDF
        error or as permission denied; the free space then says which it was).
    """
    try:
        with interrupt_deferred(), atomic_write(path, what) as tmp:
            try:
                ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")
            except (OSError, RuntimeError) as exc:
                # HDF5 reports a full disk as "NetCDF: HDF error" (RuntimeError, no errno)
                # or as EACCES on creating the file: the free space tells which it was
                if _free_bytes(tmp.parent) < 1 << 20:
                    raise OSError(errno.ENOSPC, f"No space left on device (the NetCDF "
                                                f"library said: {reason(exc)})") from exc
                if isinstance(exc, OSError):
                    raise
                raise OSError(reason(exc)) from exc
    except WriteError as exc:
        raise ResultsWriteError(str(exc)) from exc.__cause__


def save_netcdf(result: Result, path: str | os.PathLike) -> None:
    """Write ``result`` to a NetCDF-4 file (engine ``netcdf4``).

    Parameters
    ----------
    result : Result
    path : str or path-like
        Replaced if it exists, only once the new file is complete (written
        to a temporary file beside it, then renamed). :func:`load_netcdf`
        reads it back.

    Raises
    ------
    ResultsWriteError
        The file could not be written; an existing file is unchanged.
    """
    save_dataset(to_dataset(result), path, "the results file")


def _complex(ds: xr.Dataset, x: str, y: str) -> np.ndarray:
    out = np.empty(ds.sizes["time"], dtype=complex)
    out.real = ds[x].values
    out.imag = ds[y].values
    return out


def open_results(path: str | os.PathLike, format_name: str, format_version: int,
                 kind: str) -> xr.Dataset:
    """A results file read into memory, checked to be ``kind`` in the expected layout version.

    Raises :class:`ResultsFileError` naming the file when it is missing, is
    not NetCDF, is not of ``format_name`` at ``format_version``, or holds
    infinite numbers (damaged).
    """
    name = os.fspath(path)
    if not Path(path).is_file():
        raise ResultsFileError(f"no results file at {name!r}")
    try:
        with xr.open_dataset(Path(path), engine="netcdf4") as handle:
            ds = handle.load()
    except (OSError, ValueError, RuntimeError) as exc:
        raise ResultsFileError(f"{name!r} is not a readable NetCDF file: {exc}") from exc
    if ds.attrs.get("ambcontact_format") != format_name:
        raise ResultsFileError(f"{name!r} is not {kind} (no ambcontact_format = "
                               f"{format_name!r} global attribute)")
    version = ds.attrs.get("ambcontact_format_version")
    if version != format_version:
        raise ResultsFileError(f"{name!r} has layout version {version!r}; this ambcontact "
                               f"reads version {format_version}")
    _check_finite(ds, name)
    return ds


def _check_finite(ds: xr.Dataset, name: str) -> None:
    """Refuse a file with infinite numbers, which no run writes (its samples are finite, or
    NaN after a failure): a damaged file, whose figures could not even be scaled."""
    for var in [*ds.coords, *ds.data_vars]:
        values = ds[var].values
        if values.dtype.kind == "f" and np.isinf(values).any():
            raise ResultsFileError(f"{name!r} is a damaged results file: {var} holds infinite "
                                   "values (a run writes finite numbers, or NaN after a "
                                   "failure)")


def load_netcdf(path: str | os.PathLike) -> Result:
    """Read a results file written by :func:`save_netcdf` back into a Result.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Result
        With its scenario, status, episodes, solver statistics and final
        state; ``coil_currents`` is None for the linearised AMB.

    Raises
    ------
    ResultsFileError
        The file does not exist, cannot be read as NetCDF, or is not an
        ambcontact results file.
    ParameterError
        The stored scenario is not valid for this version of ambcontact.
    """
    name = os.fspath(path)
    ds = open_results(path, FORMAT_NAME, FORMAT_VERSION, "an ambcontact results file")
    try:
        return _result_from_dataset(ds)
    except (KeyError, ValueError, TypeError, json.JSONDecodeError) as exc:
        if isinstance(exc, AmbContactError):
            raise
        raise ResultsFileError(f"{name!r} is an incomplete or damaged ambcontact results "
                               f"file: {exc!r}") from exc


def _result_from_dataset(ds: xr.Dataset) -> Result:
    scenario = scenario_from_dict(json.loads(ds.attrs["scenario"]))
    machine, run = disk_machine(scenario)
    ends = ds["episode_end"].values
    episodes = tuple(
        ContactEpisode(float(s), None if math.isnan(e) else float(e), float(p))
        for s, e, p in zip(ds["episode_start"].values, ends, ds["episode_peak_force"].values,
                           strict=True))
    stats = SolverStats(**{k: (float if k == "wall_time_s" else int)(ds.attrs[f"solver_{k}"])
                           for k in _STATS})
    fields = {attr: _complex(ds, *xy) for attr, xy in _COMPLEX.items()}
    fields.update({attr: np.asarray(ds[attr].values, float) for attr in _REAL})
    currents = ds["coil_current"].values.copy() if "coil_current" in ds else None
    return Result(
        scenario=scenario,
        status=Status[str(ds.attrs["status"])],
        t_final=float(ds.attrs["t_final"]),
        t=np.asarray(ds["time"].values, float),
        coil_currents=currents,
        episodes=episodes,
        stats=stats,
        final_state=np.asarray(ds["final_state"].values, float),
        layout=_layout_named(scenario, machine, tuple(str(n) for n in ds["state"].values)),
        integration_scheme=scheme_name(run_scheme(machine, run)),
        **fields,
    )


def _layout_named(scenario, machine, names: tuple[str, ...]) -> StateLayout:
    """The layout whose state names a file holds: the one engine's, of the scenario's
    ``machine``, or the disk engine's of a file written before the scenarios ran on the one
    engine."""
    for layout in (state_layout(machine), disk_layout(scenario)):
        if layout.names == names:
            return layout
    raise ValueError(f"its states ({', '.join(names)}) are neither the scenario's "
                     "machine's nor its disk's")


def _csv_unit(units: str) -> str:
    return {"m/s": "m_per_s"}.get(units, units)


def save_csv(result: Result, path: str | os.PathLike) -> None:
    """Write the time histories of ``result`` to CSV, one row per output sample.

    The header names each column with its unit, e.g. ``time_s,rotor_x_m,
    rotor_vx_m_per_s,...,normal_force_N,...``, then for the nonlinear AMB
    ``coil_current_xp_A, coil_current_xm_A, coil_current_yp_A,
    coil_current_ym_A`` (magnets +x, -x, +y, -y). Values are written with
    17 significant digits; samples after a failed run are ``nan``.
    Episodes and metadata are not in the CSV: use :func:`save_netcdf`.

    Parameters
    ----------
    result : Result
    path : str or path-like
        Replaced, like :func:`save_netcdf`, only once the new file is complete.

    Raises
    ------
    ResultsWriteError
        The file could not be written; an existing file is unchanged.
    """
    ds = to_dataset(result)
    names = [f"time_{ds['time'].attrs['units']}"]
    columns = [ds["time"].values]
    for name in _TIME_VARIABLES:
        names.append(f"{name}_{_csv_unit(ds[name].attrs['units'])}")
        columns.append(ds[name].values)
    if "coil_current" in ds:
        for k, magnet in enumerate(MAGNETS):
            tag = magnet[1] + ("p" if magnet[0] == "+" else "m")
            names.append(f"coil_current_{tag}_A")
            columns.append(ds["coil_current"].values[:, k])
    table = np.column_stack(columns)
    try:
        with atomic_write(path, "the CSV file") as tmp:
            np.savetxt(tmp, table, delimiter=",", header=",".join(names), comments="",
                       fmt="%.17g")
    except WriteError as exc:
        raise ResultsWriteError(str(exc)) from exc.__cause__
