"""Picklable descriptions of what to run: a model, a scenario, a run request.

Each is plain data (text and numbers), so it pickles, travels to another
process or machine (a Dask worker), and rebuilds the same run there:

- ``Model``: the model file's text, where it was read from, and parameter
  overrides (model-file parameter paths, SI values).
- ``Scenario``: the scenario file's JSON, where it was read from, and its name.
- ``RunRequest``: a scenario, a model (None: the one the scenario names) and
  parameter overrides on top of the model's.

``RunRequest.key()`` is a digest of everything that decides the run, the key
by which a sweep knows a run is already done.
"""
from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
import numbers
import os
import re
from typing import Any, Mapping

from . import _core


def _frozen_items(d: Mapping[str, float]) -> tuple[tuple[str, float], ...]:
    out = []
    for k, v in sorted(d.items()):
        if not isinstance(k, str) or not k:
            raise _core.Error(f"parameter path {k!r}: expected a non-empty string")
        if isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise _core.Error(f"parameter {k}: expected a number (SI), got {v!r} ({type(v).__name__})")
        if not math.isfinite(float(v)):
            raise _core.Error(f"parameter {k}: expected a finite number (SI), got {float(v)}")
        out.append((k, float(v)))
    return tuple(out)


def _file_holds(path: str, text: str) -> bool:
    """Whether ``path`` is a file whose text is ``text``."""
    if not path or not os.path.isfile(path):
        return False
    with open(path, encoding="utf-8") as f:
        return f.read() == text


@dataclasses.dataclass(frozen=True)
class Model:
    """A model file's text, its origin and parameter overrides (path -> SI value)."""

    text: str
    path: str = ""  # where it was read from ("" if built from text)
    parameters: tuple[tuple[str, float], ...] = ()

    @classmethod
    def from_file(cls, path: str) -> "Model":
        path = os.path.abspath(path)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise _core.Error(f"model file {path}: {e.strerror}") from None
        return cls(text=text, path=path)

    def file_in(self, folder: str) -> str:
        """The model as a file the library reads: the file itself when it is there unchanged
        (its relative references then resolve as written), else its text written into ``folder``."""
        if _file_holds(self.path, self.text):
            return self.path
        path = os.path.join(folder, os.path.basename(self.path) or "model.urdf")
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.text)
        return path

    def origin(self) -> str:
        """What outputs name as the model: its file, said to be changed when the text is not the file's."""
        if _file_holds(self.path, self.text):
            return self.path
        return f"{self.path} (text changed in Python)" if self.path else "a model text given in Python"

    def parameters_in_file(self) -> dict[str, dict]:
        """Every parameter the model file has, by path: SI ``value``, SI ``unit``, ``source``, ``line``."""
        import tempfile
        with tempfile.TemporaryDirectory(prefix="thorlx-model-") as tmp:
            return _core.model_parameters(self.file_in(tmp))

    def with_parameters(self, parameters: Mapping[str, float]) -> "Model":
        merged = dict(self.parameters)
        merged.update(parameters)
        return dataclasses.replace(self, parameters=_frozen_items(merged))


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A scenario file's JSON (as text, so the description stays hashable), its origin and name."""

    json_text: str
    path: str = ""

    @classmethod
    def from_file(cls, name_or_path: str) -> "Scenario":
        """A scenario file, or a bundled scenario by name (``"ball1"``)."""
        path = _core.find_scenario_file(name_or_path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        json.loads(text)  # a broken file is the reader's to name; this only checks it is JSON
        return cls(json_text=text, path=os.path.abspath(path))

    @property
    def data(self) -> dict:
        return json.loads(self.json_text)

    @property
    def name(self) -> str:
        return str(self.data.get("name", os.path.splitext(os.path.basename(self.path))[0]))

    def origin(self) -> str:
        """What outputs and errors name as the scenario: its file, or the file with changed fields."""
        if _file_holds(self.path, self.json_text):
            return self.path
        return f"{self.path or self.name} (as the request changed it)"

    def model_path(self) -> str:
        """The model file the scenario names, resolved against the scenario's folder."""
        ref = self.data.get("model")
        if not isinstance(ref, str) or not ref:
            raise _core.Error(f"scenario {self.path or self.name}: no \"model\" field naming the model file")
        return os.path.normpath(os.path.join(os.path.dirname(self.path) or ".", ref))

    def with_fields(self, fields: Mapping[str, Any]) -> "Scenario":
        """The scenario with fields set by dotted path, list items by index:
        ``{"impactor.speed_m_s": 6.0, "impactor.aim_offset_mm[0]": 90.0}``.
        Every path must exist already (a typo is an error, not a new field)."""
        data = self.data
        for path, value in fields.items():
            _set_field(data, path, value)
        return dataclasses.replace(self, json_text=json.dumps(data, indent=2, sort_keys=False))


_STEP = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _set_field(data: dict, path: str, value: Any) -> None:
    steps = [m.group(1) if m.group(1) is not None else int(m.group(2)) for m in _STEP.finditer(path)]
    if not steps:
        raise _core.Error(f"scenario field {path!r}: empty path")
    node: Any = data
    for i, s in enumerate(steps):
        where = path if i == len(steps) - 1 else ".".join(str(x) for x in steps[: i + 1])
        if isinstance(s, int):
            if not isinstance(node, list) or s >= len(node):
                raise _core.Error(f"scenario field {path!r}: {where} is not an item of a list")
        elif not isinstance(node, dict) or s not in node:
            known = ", ".join(sorted(node)) if isinstance(node, dict) else "none (not an object)"
            raise _core.Error(f"scenario field {path!r}: no field {s!r} there; the fields are: {known}")
        if i == len(steps) - 1:
            node[s] = copy.deepcopy(value)
        else:
            node = node[s]


@dataclasses.dataclass(frozen=True)
class RunRequest:
    """One run: a scenario, a model (None: the scenario's own), parameter overrides."""

    scenario: Scenario
    model: Model | None = None
    parameters: tuple[tuple[str, float], ...] = ()

    @classmethod
    def of(cls, scenario: Scenario | str, model: Model | str | None = None,
           parameters: Mapping[str, float] | None = None) -> "RunRequest":
        """The model defaults to the one the scenario names, read now (its text
        travels with the request, so a worker needs no access to the file)."""
        sc = scenario if isinstance(scenario, Scenario) else Scenario.from_file(scenario)
        if model is None:
            model = sc.model_path()
        m = model if isinstance(model, Model) else Model.from_file(model)
        return cls(sc, m, _frozen_items(parameters or {}))

    def with_parameters(self, parameters: Mapping[str, float]) -> "RunRequest":
        merged = dict(self.parameters)
        merged.update(parameters)
        return dataclasses.replace(self, parameters=_frozen_items(merged))

    def with_fields(self, fields: Mapping[str, Any]) -> "RunRequest":
        return dataclasses.replace(self, scenario=self.scenario.with_fields(fields))

    def all_parameters(self) -> dict[str, float]:
        """The model's overrides, then the request's (which win)."""
        out = dict(self.model.parameters) if self.model else {}
        out.update(self.parameters)
        return out

    def key(self) -> str:
        """A digest of everything that decides the run (texts, overrides; not the paths)."""
        h = hashlib.sha256()
        for part in (self.scenario.json_text, self.model.text if self.model else "",
                     json.dumps(sorted(self.all_parameters().items()))):
            h.update(part.encode("utf-8"))
            h.update(b"\0")
        return h.hexdigest()[:20]
