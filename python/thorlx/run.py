"""Running a RunRequest in this process: the channels as NumPy arrays."""
from __future__ import annotations

import contextlib
import json
import os
import tempfile
from typing import Iterator

import numpy as np

from . import _core
from .descriptions import Model, RunRequest


class Result:
    """One run's channels and figures.

    ``values`` is a C-contiguous (channels x samples) float64 array in SI units and
    SAE J211 signs; ``codes``, ``names``, ``units`` and ``quantities`` name its rows;
    ``time`` (s) its columns. ``criteria()`` gives the figures a sweep tabulates.
    """

    def __init__(self, raw: dict):
        self.name: str = raw["name"]
        self.completed: bool = raw["completed"]
        self.failure: str = raw["failure"]
        self.warnings: list[str] = list(raw["warnings"])
        self.codes: list[str] = list(raw["codes"])
        self.names: list[str] = list(raw["names"])
        self.units: list[str] = list(raw["units"])
        self.quantities: list[str] = list(raw["quantities"])
        self.values: np.ndarray = np.frombuffer(raw["values"], dtype=np.float64).reshape(raw["shape"])
        self.t0: float = raw["t0"]
        self.dt: float = raw["dt"]
        self.time: np.ndarray = self.t0 + self.dt * np.arange(self.values.shape[1] if self.values.ndim == 2 else 0)
        self.energy_error: float = raw["energy_error"]
        self.steps: int = raw["steps"]
        self.wall_s: float = raw["wall_s"]
        self.tibia_index: dict[str, float] = dict(raw["tibia_index"])  # code -> max TI (CFC 600)
        # why there is none although the run has load cells ("" otherwise): sampled too slowly for CFC 600
        self.tibia_index_note: str = raw["tibia_index_note"]

    def channel(self, code: str) -> np.ndarray:
        """The channel with ISO code ``code`` (any filter character if the exact code is absent)."""
        if code in self.codes:
            return self.values[self.codes.index(code)]
        for i, c in enumerate(self.codes):
            if c[:15] == code[:15]:
                return self.values[i]
        raise KeyError(f"{self.name}: no channel {code}; the run has {', '.join(self.codes)}")

    def by_quantity(self, quantity: str) -> np.ndarray:
        if quantity not in self.quantities:
            raise KeyError(f"{self.name}: no channel of quantity {quantity}")
        return self.values[self.quantities.index(quantity)]

    def criteria(self) -> dict[str, float]:
        """Peaks (J211 signs: compression negative), the Tibia Index and the energy error."""
        out: dict[str, float] = {"energy_error": self.energy_error}
        for key, q, pick in (("lower_tibia_fz_min_N", "lower_load_cell.Fz", np.min),
                             ("upper_tibia_fz_min_N", "upper_load_cell.Fz", np.min),
                             ("achilles_force_max_N", "achilles_cable.tension", np.max),
                             ("impactor_acceleration_min_m_s2", "impactor.acceleration", np.min)):
            out[key] = float(pick(self.by_quantity(q))) if q in self.quantities else float("nan")
        for code, ti in self.tibia_index.items():
            out["tibia_index_" + ("upper" if code[8:10] == "UP" else "lower")] = ti
        return out


@contextlib.contextmanager
def materialized(request: RunRequest) -> Iterator[tuple[str, str]]:
    """The request as files the library reads: the model (Model.file_in) and the
    scenario, always in a temporary folder, naming that model."""
    model = request.model if request.model is not None else Model.from_file(request.scenario.model_path())
    with tempfile.TemporaryDirectory(prefix="thorlx-run-") as tmp:
        model_path = model.file_in(tmp)
        data = request.scenario.data
        data["model"] = model_path
        scenario_path = os.path.join(tmp, (request.scenario.name or "scenario") + ".json")
        with open(scenario_path, "w", encoding="utf-8") as f:
            json.dump(data, f)
        yield scenario_path, model_path


def run(request: RunRequest | str, out: str | os.PathLike | None = None) -> Result:
    """Runs the request (or a bundled scenario by name) here; the GIL is released while it runs.
    Raises thorlx.Error for bad input (the library's message); a run that fails is a Result
    with ``completed`` False and ``failure`` saying why.

    ``out``: a folder for a completed run's files as ``thorlx-sim`` writes them (``iso-mme/``,
    ``channels.csv``, ``criteria/``, ``summary.json``; thorlx-compare reads it), all appearing
    together or not at all; nothing is written for a run that fails."""
    if isinstance(request, str):
        request = RunRequest.of(request)
    with materialized(request) as (scenario_path, model_path), named_as_given(request, scenario_path):
        if out is None:  # a sweep's usual run: no origins to look up (each reads a file)
            return Result(_core.run_scenario(scenario_path, model_path, request.all_parameters()))
        return Result(_core.run_scenario(
            scenario_path, model_path, request.all_parameters(), out=os.fspath(out),
            scenario_origin=request.scenario.origin(),
            model_origin=request.model.origin() if request.model is not None else ""))


@contextlib.contextmanager
def named_as_given(request: RunRequest, scenario_path: str) -> Iterator[None]:
    """Errors name the scenario the user gave, not the temporary copy the library read."""
    try:
        yield
    except _core.Error as e:
        given = request.scenario.origin()
        raise _core.Error(str(e).replace(scenario_path, given)) from None
