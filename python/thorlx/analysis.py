"""Comparison, calibration and diagnosis from Python: the library's own, as the
tools (thorlx-compare, thorlx-calibrate, thorlx-diagnose) run them, returning data.

Measurement sets are folders as the tools read them (ISO-MME or channels.csv,
docs/compare.md); a set's scenario is the bundled one of the same name unless
``scenario_dir`` says where. Values are SI; criteria carry their units.
"""
from __future__ import annotations

import os
from typing import Sequence

import numpy as np

from . import _core
from .descriptions import RunRequest
from .run import materialized, named_as_given


def compare(request: RunRequest | str, measurement_dir: str, report: str = "") -> dict:
    """Runs the request and rates it against ``measurement_dir``: ``iso18571`` and ``cora``
    totals, per channel (``code``, ratings, the processed ``test``/``sim`` curves, NumPy), the
    injury ``criteria`` (measured, model, error in %). ``report``: also write the HTML report there."""
    if isinstance(request, str):
        request = RunRequest.of(request)
    with materialized(request) as (scenario_path, model_path), named_as_given(request, scenario_path):
        c = _core.compare(scenario_path, model_path, request.all_parameters(), os.path.abspath(measurement_dir),
                          os.path.abspath(report) if report else "")
    for ch in c["channels"]:
        for k in ("test", "sim"):
            ch[k] = np.frombuffer(ch[k], dtype=np.float64)
    return c


def _model_path(model) -> str:
    return os.path.abspath(model if isinstance(model, str) else model.path)


def calibrate(model, measurement_dirs: Sequence[str], parameters: Sequence[str], scenario_dir: str = "",
              max_iterations: int = 0) -> dict:
    """Fits ``parameters`` (model-file paths) of the model file to the measured tests: each
    fitted value with its standard error and identifiability, the cost before and after, and
    ``failure`` (empty unless the fit failed: then its values are not a result)."""
    return _core.calibrate(_model_path(model), [os.path.abspath(d) for d in measurement_dirs], list(parameters),
                           os.path.abspath(scenario_dir) if scenario_dir else "", max_iterations)


def diagnose(model, measurement_dirs: Sequence[str], base: Sequence[str] = (), scenario_dir: str = "",
             max_effects: int = 3, families: bool = True) -> dict:
    """Which physical effect the model lacks: ``accepted`` effects in order, the ``steps`` (cost,
    ISO total, wall time), every round's candidates, and what ``remains``."""
    return _core.diagnose(_model_path(model), [os.path.abspath(d) for d in measurement_dirs], list(base),
                          os.path.abspath(scenario_dir) if scenario_dir else "", max_effects, families)
