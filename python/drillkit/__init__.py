"""drillkit from Python: the library stages the drillkit CLI runs, with NumPy and pandas.

Every function calls the compiled library (drillkit._drillkit); this file only turns the
columns it returns into pandas DataFrames. Errors are drillkit.InputError (bad input: the
message names the file, the place in it and what was expected), drillkit.NoResultError
(nothing could be computed, and why) or their base drillkit.Error, with the CLI's message.
Units are drillkit's own, named in every column (docs/formats.md). See docs/python.md.
"""

import math

import pandas as pd

from . import _drillkit
from ._drillkit import (
    ActuatorFit,
    Actuators,
    Discarded,
    Error,
    Estimate,
    Fits,
    InputError,
    LawFit,
    NoResultError,
    ObservedLogs,
    RockFits,
    check_model,
    load_model,
    save_model,
)

__version__ = _drillkit.__version__

__all__ = [
    "ActuatorFit", "Actuators", "Discarded", "Error", "Estimate", "Fits", "InputError",
    "LawFit", "NoResultError", "ObservedLogs", "Observations", "Recording", "RockFits",
    "check_model", "derive", "fit", "fitted_model", "identify_actuators", "load_model",
    "margins", "observe", "read_observations", "read_recording", "save_model", "simulate",
]


def _frame(columns):
    return pd.DataFrame({name: values for name, values in columns})


class Recording:
    """A recording or text log read through its channel map, calibrated to drillkit's units.

    index: sample times (s) or depths (ft) as index_name says; channels: name to values (a
    NumPy array each); units and quantities: name to unit and quantity; invalid_spans: name
    to the (start_s, end_s) spans the health watch found; depth: the rebuilt bit_depth_ft,
    hole_depth_ft and on_bottom where the recording has a depth source.
    """

    def __init__(self, raw):
        self.path = raw["path"]
        self.format = raw["format"]
        self.sample_rate_hz = raw["sample_rate_hz"]
        self.index_name = raw["index_name"]
        self.index = raw["index"]
        self.channels = {c["name"]: c["values"] for c in raw["channels"]}
        self.units = {c["name"]: c["unit"] for c in raw["channels"]}
        self.quantities = {c["name"]: c["quantity"] for c in raw["channels"]}
        self.invalid_spans = {c["name"]: c["invalid_spans"] for c in raw["channels"]}
        self.warnings = raw["warnings"]
        self.depth_source = raw.get("depth_source")
        self.depth = {k: raw[k] for k in ("bit_depth_ft", "hole_depth_ft", "on_bottom") if k in raw}

    def to_dataframe(self):
        """The channels (and the rebuilt depth) as columns, indexed by time or depth."""
        frame = pd.DataFrame({**self.channels, **self.depth})
        frame.index = pd.Index(self.index, name=self.index_name)
        return frame


def read_recording(path, channels=None, watch_health=True):
    """Reads a recording (WAV, W64, FLAC, CSV, LAS, ...) through its channel map (default:
    the sidecar .channels.json beside it)."""
    return Recording(_drillkit.read_recording(str(path), channels or "", watch_health))


def derive(path, channels=None, model=None):
    """The 10 Hz analysis series of section 5.1 (drillkit derive's columns) as a DataFrame;
    dist_psi from the friction line of `model` (a path or a model dict), else NaN. attrs hold
    the rate, the depth source, the filters' -3 dB points and the reader's warnings."""
    raw = _drillkit.derive(str(path), channels or "", model)
    frame = _frame(raw.pop("columns"))
    frame.attrs.update(raw)
    return frame


class Observations:
    """Observations of logs: frame (a DataFrame with the observations CSV's columns),
    messages (what was found, as drillkit observe prints it), friction (the line used, or
    None) and friction_fitted (whether it was fitted to the logs' states in air)."""

    def __init__(self, observed):
        self._observed = observed
        self.frame = _frame(observed.columns())
        self.messages = list(observed.messages)
        self.friction = observed.friction
        self.friction_fitted = observed.friction_fitted


def observe(logs, strata, channels=None, by="state", interval_ft=1.0, model=None,
            fallback_model=None):
    """Logs to observations, as drillkit observe makes them: test states (by="state") or
    depth intervals of interval_ft (by="depth"). P_dist from model's friction line, else
    fitted to the logs' states in air, else fallback_model's (fit passes its base)."""
    if isinstance(logs, (str, bytes)) or hasattr(logs, "__fspath__"):
        logs = [logs]
    observed = _drillkit.observe([str(log) for log in logs], str(strata), channels or "", by,
                                 float(interval_ft), model, fallback_model)
    return Observations(observed)


def read_observations(path, columns=None):
    """An observations CSV (drillkit observe's, or your own with a --columns map)."""
    return Observations(_drillkit.read_observations(str(path), str(columns or "")))


def _observed(observations):
    if isinstance(observations, Observations):
        return observations._observed
    frame = observations
    return _drillkit.observed_from_columns({name: frame[name].to_numpy() for name in frame.columns})


def fit(observations, base=None, outlier_sigma=3.0, discard_buried_inserts=False, threads=1):
    """The steady-state fits of chapter 5 (drillkit fit's tables) of an Observations or a
    DataFrame with the observations CSV's columns (rock, feed_psi or wob_klbf, rpm,
    rate_ft_per_hr, ...). base: the model whose longest insert screens buried inserts.
    threads: the rocks, and each rock's laws, side by side (the fits are the same on any
    number)."""
    return _drillkit.fit(_observed(observations), base, outlier_sigma, discard_buried_inserts,
                         threads)


def identify_actuators(logs, channels=None, assumed_feed_delay_s=math.nan):
    """The rotary and feed actuators of section 6.2 from the logs' step tests."""
    if isinstance(logs, (str, bytes)) or hasattr(logs, "__fspath__"):
        logs = [logs]
    return _drillkit.identify_actuators([str(log) for log in logs], channels or "",
                                        assumed_feed_delay_s)


def fitted_model(base, fits, observations, actuators=None, strata=None, smearing=False,
                 outlier_sigma=3.0, discard_buried_inserts=False):
    """The model drillkit fit -o writes: base (a path) with what the fits determined in its
    place. Returns a dict: model (the drillkit.model/1 document), from_base, rate_only and
    not_written (the strata's rocks with no law, each with why)."""
    if actuators is None:
        actuators = _drillkit.Actuators()
    rocks = _drillkit.strata_rocks(str(strata)) if strata is not None else []
    return _drillkit.fitted_model(str(base), fits, _observed(observations), actuators, smearing,
                                  outlier_sigma, discard_buried_inserts, rocks)


def simulate(model, scenario, plant=None, rpm=None):
    """Runs the plant and controller on a scenario file (drillkit simulate -o's columns).
    model, plant: paths or model dicts; plant drills its laws while the controller believes
    model's; rpm: a constant speed set-point in place of the scenario's operator."""
    raw = _drillkit.simulate(model, str(scenario), plant, rpm)
    frame = _frame(raw["columns"])
    frame.attrs["scenario"] = raw["scenario"]
    return frame


def margins(model, scenario, rpm=tuple(range(20, 131, 10))):
    """Gain and phase margins of the feed loop per rock and speed set-point (drillkit
    margins -o's columns)."""
    raw = _drillkit.margins(model, str(scenario), [float(r) for r in rpm])
    frame = _frame(raw["columns"])
    frame.attrs.update(scenario=raw["scenario"], controller=raw["controller"])
    return frame
