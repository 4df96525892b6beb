"""Comparison, calibration and diagnosis from Python: the library's own, as the
tools (thorlx-compare, thorlx-calibrate, thorlx-diagnose) run them, returning data.

Measurement sets are folders as the tools read them (ISO-MME or channels.csv,
docs/compare.md); a set's scenario is the bundled one of the same name unless
``scenario_dir`` says where. Values are SI; criteria carry their units.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
from typing import Iterator, Sequence

import numpy as np

from . import _core
from .descriptions import Model, RunRequest
from .run import materialized, named_as_given


def compare(request: RunRequest | str, measurement_dir, report: str = "", uncertainty=None,
            uncertainty_samples: int = 0, threads: int = 2) -> dict:
    """Runs the request and rates it against ``measurement_dir``: ``iso18571`` and ``cora``
    totals, per channel (``code``, ratings, the processed ``test``/``sim`` curves, NumPy), the
    injury ``criteria`` (measured, model, error in %). ``report``: also write the HTML report there.

    ``measurement_dir`` may be a list of folders: one test's repeats, aligned by the impactor's
    onset and averaged as thorlx-compare does (``repeats`` in the result: the scatter per channel).

    ``uncertainty`` adds the ASME V&V 20 validation (``validation`` in the result, each channel
    and criterion): ``"model"`` (the model file's ``sigma`` attributes), a path to a
    thorlx-calibrate ``calibration.json`` (its standard errors and correlation), or a dict of
    parameter paths to standard deviations (SI, independent). ``uncertainty_samples``: also
    that many Latin-hypercube draws. Each channel's ``u_num``, ``u_input``, ``u_data`` and
    ``u_val`` curves are NumPy arrays on its time base."""
    if isinstance(request, str):
        request = RunRequest.of(request)
    kind, sigmas = "", {}
    if isinstance(uncertainty, dict):
        kind = "sigmas"
        for path, sd in uncertainty.items():
            if not isinstance(path, str):
                raise _core.Error(f"uncertainty: keys are parameter paths (strings), got {path!r}")
            try:
                sigmas[path] = float(sd)
            except (TypeError, ValueError):
                raise _core.Error(f"uncertainty['{path}']: expected a standard deviation (a number), got {sd!r}") from None
        if not sigmas:
            raise _core.Error("uncertainty: an empty dict; give parameter paths and standard deviations")
    elif isinstance(uncertainty, (str, os.PathLike)):
        kind = "model" if str(uncertainty) == "model" else os.path.abspath(uncertainty)
    elif uncertainty is not None:
        raise _core.Error(f"uncertainty: expected 'model', a calibration.json path or a dict, got {type(uncertainty).__name__}")
    if not isinstance(uncertainty_samples, (int, np.integer)) or isinstance(uncertainty_samples, bool) or \
            uncertainty_samples < 0 or uncertainty_samples == 1:
        raise _core.Error(f"uncertainty_samples: expected 0 or a whole number >= 2, got {uncertainty_samples!r}")
    if uncertainty_samples and not kind:
        raise _core.Error("uncertainty_samples needs uncertainty")
    if not isinstance(threads, (int, np.integer)) or isinstance(threads, bool) or not 1 <= threads <= 256:
        raise _core.Error(f"threads: expected a whole number from 1 to 256, got {threads!r}")
    dirs = _names(measurement_dir, "measurement_dir") if not isinstance(measurement_dir, os.PathLike) else [measurement_dir]
    if not dirs:
        raise _core.Error("measurement_dir: an empty list; give a measurement folder or a test's repeats")
    with materialized(request) as (scenario_path, model_path), named_as_given(request, scenario_path):
        c = _core.compare(scenario_path, model_path, request.all_parameters(), [os.path.abspath(d) for d in dirs],
                          os.path.abspath(report) if report else "", kind, sigmas, int(uncertainty_samples), int(threads))
    for ch in c["channels"]:
        for k in ("test", "sim"):
            ch[k] = np.frombuffer(ch[k], dtype=np.float64)
        for k in ("u_num", "u_input", "u_data", "u_val"):
            if "validation" in ch:
                ch["validation"][k] = np.frombuffer(ch["validation"][k], dtype=np.float64)
    return c


def input_draws(uncertainty, n: int, seed: int = 1, model=None) -> list[dict]:
    """``n`` parameter sets drawn from the inputs' uncertainty, as design points for
    ``thorlx.sweep`` (Latin hypercube in the normal space, correlated; the draws the library's
    validation makes itself): each a dict ``{"param:<path>": SI value}``, a sweep's factor names. ``uncertainty``:
    ``"model"`` (the sigma attributes of ``model``), a thorlx-calibrate ``calibration.json``
    (centred on its fitted values) or a dict of paths to standard deviations (centred on the
    model's values). ``model``: a path or a ``Model`` (default: the bundled model). Run them
    with ``sweep(base, draws, out, channels=True)`` on any cluster, then give ``out/runs`` to
    ``thorlx-compare --uncertainty ... --uncertainty-runs`` for the sampled bands."""
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 2:
        raise _core.Error(f"input_draws: n: expected a whole number >= 2, got {n!r}")
    with _model_file(model if model is not None else _core.default_model_path()) as model_path:
        nominal = {p: v["value"] for p, v in _core.model_parameters(model_path).items()}
        if isinstance(uncertainty, dict):
            paths, sigma = list(uncertainty), [float(uncertainty[p]) for p in uncertainty]
            correlation = []
        elif isinstance(uncertainty, (str, os.PathLike)):
            source = "model" if str(uncertainty) == "model" else os.path.abspath(uncertainty)
            paths, sigma, correlation, _ = _core.input_uncertainty(source, model_path)
            if source != "model":
                import json
                with open(source, encoding="utf-8") as f:
                    fitted = json.load(f).get("params", {})
                for p in paths:
                    if isinstance(fitted.get(p), dict) and isinstance(fitted[p].get("value"), (int, float)):
                        nominal[p] = float(fitted[p]["value"])
        else:
            raise _core.Error(f"input_draws: uncertainty: expected 'model', a calibration.json path or a dict, "
                              f"got {type(uncertainty).__name__}")
        deltas = _core.parameter_draws(paths, sigma, correlation, model_path, int(n), int(seed))
    return [{"param:" + p: nominal[p] + d for p, d in zip(paths, row)} for row in deltas]


@contextlib.contextmanager
def _model_file(model) -> Iterator[str]:
    """``model`` (a path or a ``Model``) as a file the library reads: a ``Model``'s text as it
    is in Python and its parameter overrides written into a copy (values and sources only, in
    the file's own units), so a fit or a diagnosis starts where a run of that ``Model`` does."""
    if isinstance(model, (str, os.PathLike)):
        yield os.path.abspath(model)
        return
    if not isinstance(model, Model):
        raise _core.Error(f"model: expected a model file path or a thorlx.Model, got {type(model).__name__}")
    with tempfile.TemporaryDirectory(prefix="thorlx-model-") as tmp:
        path = model.file_in(tmp)
        try:
            if model.parameters:
                out = os.path.join(tmp, "overridden_" + (os.path.basename(model.path) or "model.urdf"))
                _core.write_model_with(path, dict(model.parameters), out, "override (thorlx.Model)")
                path = out
            yield path
        except _core.Error as e:
            raise _core.Error(str(e).replace(path, model.origin())) from None


def _names(value, what: str) -> list[str]:
    """A list of strings from a list, a tuple or one string (one name, not its letters)."""
    if isinstance(value, str):
        return [value]
    try:
        items = list(value)
    except TypeError:
        raise _core.Error(f"{what}: expected a list of strings, got {type(value).__name__}") from None
    for v in items:
        if not isinstance(v, (str, os.PathLike)):
            raise _core.Error(f"{what}: expected strings, got {v!r} ({type(v).__name__})")
    return [os.fspath(v) for v in items]


def calibrate(model, measurement_dirs: Sequence[str], parameters: Sequence[str], scenario_dir: str = "",
              max_iterations: int = 0) -> dict:
    """Fits ``parameters`` (model-file paths) of the model file to the measured tests: each
    fitted value with its standard error and identifiability, the cost before and after, and
    ``failure`` (empty unless the fit failed: then its values are not a result)."""
    dirs = [os.path.abspath(d) for d in _names(measurement_dirs, "measurement_dirs")]
    with _model_file(model) as path:
        return _core.calibrate(path, dirs, _names(parameters, "parameters"),
                               os.path.abspath(scenario_dir) if scenario_dir else "", int(max_iterations))


def diagnose(model, measurement_dirs: Sequence[str], base: Sequence[str] = (), scenario_dir: str = "",
             max_effects: int = 3, families: bool = True) -> dict:
    """Which physical effect the model lacks: ``accepted`` effects in order, the ``steps`` (cost,
    ISO total, wall time), every round's candidates, and what ``remains``."""
    dirs = [os.path.abspath(d) for d in _names(measurement_dirs, "measurement_dirs")]
    with _model_file(model) as path:
        return _core.diagnose(path, dirs, _names(base, "base"), os.path.abspath(scenario_dir) if scenario_dir else "",
                              int(max_effects), bool(families))
