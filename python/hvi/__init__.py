"""hvi: hypervelocity impact simulation, guided-wave analysis and impact location.

The Python face of the hvi libraries (the `hvi` command's engine) with NumPy
arrays in and out. Every function computes what the matching subcommand
computes, with the same checks:

    dispersion(...)            hvi dispersion       -> DispersionCurves
    read_traces(path)          TRACES of any command (.csv, .h5, gauges.h5, .tradb)
    read_sensors(path)         SENSORS (.csv, .vaex, gauges.h5; a .tradb's .vaex)
    pick(x, dt_s, ...)         one trace's first arrival -> Pick(arrival_s, quality)
    pick_traces(traces, ...)   hvi pick             -> arrivals columns
    split_modes(top, bottom)   S0 = (top + bottom)/2, A0 = (top - bottom)/2
    scalogram(x, dt_s, ...)    the Morlet scalogram of hvi analyze -> Scalogram
    locate(sensors, arrivals)  hvi locate           -> Location (location.json + arrays)
    simulate(scene)            hvi simulate         -> Simulation (traces + summary.json)

Sensors and arrivals travel as the columns of their CSV files, dicts
{"id": [...], "y_m": array, "z_m": array} and {"id": [...], "arrival_s": array
(NaN: no pick), "quality": array}; other spellings are accepted (see locate()).

Bad input raises hvi.InputError, a ValueError, whose message is the line the
command prints after "hvi: error: "; a failed write raises hvi.WriteError (an
OSError); a computation that cannot go on, hvi.NumericalError (a RuntimeError).
Long computations release the GIL. docs/python.md has the details.
"""

from __future__ import annotations

import math
import os
import warnings
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from . import _hvi
from ._hvi import (  # noqa: F401  (re-exported)
    DispersionCurves,
    InputError,
    NumericalError,
    PickOptions,
    TraceSet,
    WriteError,
    __version__,
    dispersion,
    first_arrival_channels,
    material,
    morlet_frequencies,
    pick_methods,
    plate_speed,
    rayleigh_speed,
    read_traces,
    scene_toml,
    write_traces,
)

__all__ = [
    "DispersionCurves", "HviWarning", "InputError", "Location", "NumericalError", "Pick",
    "PickOptions", "Scalogram", "Simulation", "TraceSet", "WriteError", "dispersion",
    "first_arrival_channels", "locate", "material", "morlet_frequencies", "pick",
    "pick_methods", "pick_options", "pick_traces", "plate_speed", "rayleigh_speed",
    "read_arrivals", "read_sensors", "read_traces", "scalogram", "scene_toml",
    "screen_first_arrival", "simulate", "split_modes", "write_arrivals", "write_sensors",
    "write_traces",
]


class HviWarning(UserWarning):
    """A degenerate answer the library went on with (the command's "warning:" lines)."""


def _is_path(x):
    return isinstance(x, (str, os.PathLike))


# --------------------------------------------------------------------------
# Sensors and arrivals


def read_sensors(path):
    """Sensor positions as columns {"id", "y_m", "z_m"}: a sensors CSV (id,y_m,z_m), a
    VisualAE .vaex, a simulator gauges.h5, or a Vallen .tradb/.pridb (the .vaex beside it)."""
    return _hvi._read_sensors(path)


def read_arrivals(path):
    """An arrivals CSV (id,arrival_s,quality) as columns; no pick is NaN with quality 0."""
    return _hvi._read_arrivals(path)


def write_sensors(path, sensors):
    """Writes a sensors CSV (id,y_m,z_m); sensors as accepted by locate()."""
    ids, y, z, _ = _sensor_columns(sensors)
    _hvi._write_sensors(path, ids, y, z)


def write_arrivals(path, arrivals):
    """Writes an arrivals CSV as `hvi pick` does; arrivals as accepted by locate()."""
    ids, t, q, _ = _arrival_columns(arrivals)
    _hvi._write_arrivals(path, ids, t, q)


def _columns(obj, names):
    """obj["id"], obj[...] when obj is a column mapping (a dict, a pandas DataFrame)."""
    if (isinstance(obj, Mapping) or hasattr(obj, "columns")) and names[0] in obj:
        return [obj[n] for n in names]
    return None


def _sensor_columns(sensors):
    """(ids, y_m, z_m, where) from a path, columns, {id: (y, z)}, (ids, y, z) or rows."""
    if _is_path(sensors):
        c = read_sensors(sensors)
        return c["id"], c["y_m"], c["z_m"], os.fspath(sensors)
    cols = _columns(sensors, ("id", "y_m", "z_m"))
    if cols is not None:
        return list(cols[0]), cols[1], cols[2], "sensors"
    if isinstance(sensors, Mapping):
        ids = list(sensors)
        yz = [tuple(sensors[i]) for i in ids]
        return ids, [p[0] for p in yz], [p[1] for p in yz], "sensors"
    seq = list(sensors)
    if len(seq) == 3 and _all_ids(seq[0]):
        return list(seq[0]), seq[1], seq[2], "sensors"  # (ids, y, z)
    return [r[0] for r in seq], [r[1] for r in seq], [r[2] for r in seq], "sensors"  # rows


def _all_ids(x):
    """True for a sequence of strings (a column of ids), False for a row (id, y, z)."""
    return not isinstance(x, str) and all(isinstance(i, str) for i in x)


def _arrival_columns(arrivals):
    """(ids, arrival_s, quality, where) from a path, columns, {id: t | (t, q)}, (ids, t[, q])
    or rows. A missing time (None or NaN) is no pick; a time without quality has quality 1."""
    if _is_path(arrivals):
        c = read_arrivals(arrivals)
        return c["id"], c["arrival_s"], c["quality"], os.fspath(arrivals)
    cols = _columns(arrivals, ("id", "arrival_s"))
    if cols is not None:
        ids = list(cols[0])
        t = _times(cols[1])
        q = arrivals["quality"] if "quality" in arrivals else np.where(np.isnan(t), 0.0, 1.0)
        return ids, t, q, "arrivals"
    if isinstance(arrivals, Mapping):
        ids = list(arrivals)
        rows = [(i,) + (tuple(v) if isinstance(v, (tuple, list)) else (v,))
                for i, v in ((i, arrivals[i]) for i in ids)]
    else:
        seq = list(arrivals)
        if len(seq) in (2, 3) and _all_ids(seq[0]):
            ids = list(seq[0])
            t = _times(seq[1])
            q = seq[2] if len(seq) == 3 else np.where(np.isnan(t), 0.0, 1.0)
            return ids, t, q, "arrivals"
        rows = [tuple(r) for r in seq]
    ids = [r[0] for r in rows]
    t = _times([r[1] for r in rows])
    q = [r[2] if len(r) > 2 else (0.0 if math.isnan(t[k]) else 1.0) for k, r in enumerate(rows)]
    return ids, t, q, "arrivals"


def _times(values):
    return np.array([math.nan if v is None else v for v in values], dtype=float)


# --------------------------------------------------------------------------
# Pickers and mode split

Pick = namedtuple("Pick", "arrival_s quality")
Pick.__doc__ = "A first-arrival pick: arrival_s (None: no usable onset) and quality in [0, 1]."


def pick_options(method="threshold-cfd", **options):
    """PickOptions with `method` and any of its fields (see help(hvi.PickOptions))."""
    if isinstance(method, PickOptions):
        o = method
        if options:
            o = _copy_options(o)
    else:
        o = PickOptions()
        o.method = method
    for name, value in options.items():
        if name.startswith("_") or not hasattr(o, name):
            raise TypeError(f"unknown pick option '{name}' (see help(hvi.PickOptions))")
        setattr(o, name, value)
    return o


def _copy_options(o):
    c = PickOptions()
    for name in dir(o):
        if not name.startswith("_") and name != "method":
            try:
                setattr(c, name, getattr(o, name))
            except AttributeError:
                pass
    c.method = o.method
    return c


def pick(x, dt_s, method="threshold-cfd", *, t0_s=0.0, trigger_s=None, **options):
    """First arrival of one trace x (samples at t0_s + k dt_s) by `method` (as
    `hvi pick --method`); trigger_s is the record's stated trigger, if any. Options are
    PickOptions fields, e.g. band_hz=(50e3, 1e6), pre_trigger_s=20e-6. Returns Pick."""
    return Pick(*_hvi._pick(x, dt_s, pick_options(method, **options), t0_s, trigger_s))


def pick_traces(traces, method="threshold-cfd", *, trai="", **options):
    """What `hvi pick TRACES --method ...` writes, as arrivals columns: one pick per gauge
    (two-face gauges on their S0 half), with each record's own trigger. traces: a TraceSet
    or anything read_traces() reads."""
    if not isinstance(traces, TraceSet):
        traces = read_traces(traces, trai)
    return _hvi._pick_traces(traces, pick_options(method, **options))


def screen_first_arrival(x, dt_s, method="threshold-cfd", *, t0_s=0.0, trigger_s=None,
                         **options):
    """The first-arrival packet alone (paper, section 4.2): (samples, start_s, end_s)."""
    return _hvi._screen_first_arrival(x, dt_s, pick_options(method, **options), t0_s, trigger_s)


def split_modes(top, bottom=None):
    """S0 = (top + bottom) / 2 and A0 = (top - bottom) / 2 of a two-face gauge: arrays
    (top, bottom) -> (s0, a0); a TraceSet -> {gauge: (s0, a0)} for every <id>.top/.bottom."""
    if bottom is None:
        if not isinstance(top, TraceSet):
            raise TypeError("split_modes(top, bottom) takes two arrays, or one TraceSet")
        return _hvi._split_modes_traces(top)
    return _hvi._split_modes(top, bottom)


# --------------------------------------------------------------------------
# Scalogram


@dataclass
class Scalogram:
    """|W(f, t)| of the analytic Morlet transform (dsp/morlet.hpp): magnitude[i_f, k] at
    f_hz[i_f] (ascending) and time_s[k]; a tone of amplitude A reads A. Samples outside
    [coi_begin[i_f], coi_end[i_f]) lie in the cone of influence (edge-affected)."""

    magnitude: np.ndarray
    f_hz: np.ndarray
    time_s: np.ndarray
    coi_begin: np.ndarray
    coi_end: np.ndarray

    @property
    def reliable(self):
        """Boolean mask, True outside the cone of influence."""
        k = np.arange(self.magnitude.shape[1])
        return (k >= self.coi_begin[:, None]) & (k < self.coi_end[:, None])


def scalogram(x, dt_s, f_min_hz=None, f_max_hz=None, *, band=None, n_freq=300,
              log_spacing=True, omega0=6.0, band_limited=True, accuracy=1e-4, threads=1,
              t0_s=0.0):
    """Morlet scalogram of x sampled every dt_s, at n_freq frequencies (log- or linearly
    spaced) in [f_min_hz, f_max_hz] or band=(lo, hi); by default the band of `hvi analyze`
    (10 kHz to 2 MHz, at most 0.45 of the sampling rate). Returns Scalogram."""
    if band is not None:
        if f_min_hz is not None or f_max_hz is not None:
            raise TypeError("give band or f_min_hz/f_max_hz, not both")
        f_min_hz, f_max_hz = band
    d = _hvi._scalogram(x, dt_s, f_min_hz, f_max_hz, n_freq, log_spacing, omega0,
                        band_limited, accuracy, threads, t0_s)
    return Scalogram(**d)


# --------------------------------------------------------------------------
# Location


class Location(dict):
    """The result of locate(): the keys of location.json (y_m, z_m, sigma_y_m, sigma_z_m,
    cov_yz_m2, speed_m_s, t0_s, rms_residual_s, chi2, dof, sensors_used, sensors_rejected,
    residuals, rejections, warnings, image_peak, region, ...), readable as attributes too,
    plus arrays: image (nz x ny, rows along z, over `region`), covariance_m2 (the 2 x 2
    covariance of (y, z), NaN where undetermined) and residuals_s (per sensors_used)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self):
        mm = 1e3
        return (f"<hvi.Location y = {self['y_m'] * mm:.3f} mm, z = {self['z_m'] * mm:.3f} mm, "
                f"v = {self['speed_m_s']:.0f} m/s, {len(self['sensors_used'])} used, "
                f"{len(self['sensors_rejected'])} rejected>")


def locate(sensors, arrivals=None, *, traces=None, speed="auto", region=None, pixel_m=None,
           fusion="sum", loss="huber", sigma_t_s=0.1e-6, near_field=None, screen=True,
           threads=0, force=False, method="threshold-cfd", trai="", **pick_opts):
    """Impact location as `hvi locate`: delay-and-sum image (Eq. 19), Ceres refinement with
    error bars, sensor screening.

    sensors: a file (CSV, .vaex, gauges.h5, or a .tradb/.pridb whose .vaex lies beside it),
        columns {"id", "y_m", "z_m"} (a dict or a DataFrame), {id: (y, z)}, (ids, y, z) or
        rows [(id, y, z), ...].
    arrivals: an arrivals CSV, columns {"id", "arrival_s"[, "quality"]}, {id: t or (t, q)},
        (ids, t[, q]) or rows; None or NaN is no pick, a time without quality has quality 1.
    traces: instead of arrivals, a TraceSet or a TRACES file: picked with `method` and
        **pick_opts (PickOptions fields) with S0 screening, as `hvi locate --traces`.
    speed: the plate (S0) speed in m/s, or "auto" to estimate it.
    region: (y_min, y_max, z_min, z_max) in m; pixel_m; fusion "sum" | "product";
    loss "huber" | "cauchy" | "none"; sigma_t_s: the standard deviation of a quality-1 pick;
    near_field: a shock-speed profile CSV or (r_m, speed_m_s) arrays (Eq. 18);
    screen=False keeps outliers; force=True allows more than 256 sensors.

    Returns a Location; its warnings are also issued as HviWarning."""
    if (arrivals is None) == (traces is None):
        raise InputError("locate: give exactly one of arrivals or traces")
    ids, y, z, sensors_where = _sensor_columns(sensors)
    if traces is not None:
        where = os.fspath(traces) if _is_path(traces) else "traces"
        if not isinstance(traces, TraceSet):
            traces = read_traces(traces, trai)
        _hvi._check_traces_match_sensors(traces, ids, y, z, where)
        picked = pick_traces(traces, method, screen_s0=True, **pick_opts)
        a_ids, t, q, arrivals_where = picked["id"], picked["arrival_s"], picked["quality"], \
            where + " (picked)"
    else:
        if pick_opts or method != "threshold-cfd":
            raise TypeError("pick options apply to traces=, not to arrivals")
        a_ids, t, q, arrivals_where = _arrival_columns(arrivals)
    speed_m_s = _speed(speed)
    d = _hvi._locate(ids, y, z, a_ids, t, q, speed_m_s, region, pixel_m, fusion, loss,
                     sigma_t_s, near_field, screen, threads, force, sensors_where,
                     arrivals_where)
    if traces is not None:
        d["arrivals"] = picked
    for w in d["warnings"]:
        warnings.warn(w, HviWarning, stacklevel=2)
    return Location(d)


def _speed(speed):
    if isinstance(speed, str):
        if speed == "auto":
            return None
        try:
            v = float(speed)
        except ValueError:
            v = math.nan
        if not math.isfinite(v):
            raise InputError(f"speed: '{speed}' is not a finite number")
        return v
    return float(speed)


# --------------------------------------------------------------------------
# Simulation


@dataclass
class Simulation:
    """The result of simulate(): summary (the dict `hvi simulate` writes to summary.json),
    time_s (the gauge times), traces ({"<id>.top"/"<id>.bottom": Eq. 15 strain}, as
    traces.csv), trace_set (the same as a TraceSet, for pick_traces/locate), sensors (the
    covered sensors' columns, as sensors.csv), strains ({id: {"y_m", "z_m", "source", "top",
    "bottom"}} with every strain component) and probes ({id: pressure, density, velocity,
    stress histories})."""

    summary: dict
    time_s: np.ndarray
    traces: dict
    trace_set: TraceSet
    sensors: dict
    strains: dict
    probes: dict

    def __repr__(self):
        s = self.summary
        return (f"<hvi.Simulation {s.get('scene')}: {s.get('steps')} steps to "
                f"{s.get('end_time_s', 0.0):.3g} s, {len(self.traces)} traces x "
                f"{len(self.time_s)} samples>")


def simulate(scene, *, set=(), threads=0, force=False, out_dir=None, progress=False):
    """Runs a scene as `hvi simulate`: scene is a dict with the keys of a TOML deck
    (e.g. tomllib.load(open("data/scenes/default.toml", "rb")), edited) or a deck's path;
    set: overrides "key=value" as --set; force=True runs beyond the work bounds; out_dir
    also writes the command's files there. Ctrl-C stops the run at the next step and
    raises KeyboardInterrupt. Returns Simulation; its warnings are issued as HviWarning."""
    if isinstance(set, str):
        set = [set]
    d = _hvi._simulate(scene, list(set), threads, force, out_dir, progress)
    for w in d["summary"].get("warnings", []):
        warnings.warn(w, HviWarning, stacklevel=2)
    return Simulation(**d)
