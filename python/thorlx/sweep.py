"""Parameter sweeps of the THOR-LX leg model on Dask distributed.

A sweep runs one base ``RunRequest`` at many *design points*. A design point is
a dict ``factor -> float``; a factor names what it changes:

- ``"param:<model parameter path>"``, e.g. ``"param:achilles_cable.preload"``:
  a model-file parameter (SI value), through ``RunRequest.with_parameters``;
- ``"scenario:<dotted field>"``, e.g. ``"scenario:impactor.speed_m_s"`` or
  ``"scenario:impactor.aim_offset_mm[0]"``: a field of the scenario JSON, in the
  file's own units, through ``RunRequest.with_fields``.

Designs: ``grid`` (full factorial), ``latin_hypercube`` and ``sobol`` (scrambled
Sobol' points); ``thorlx.sensitivity`` adds Saltelli designs for Sobol indices.

What a sweep leaves in its folder ``out``:

- ``journal.jsonl``: one JSON object per finished run, appended and flushed the
  moment the run's result reaches the client. It is the sweep's memory: an
  interrupted sweep (Ctrl-C, a killed job, a lost node) keeps every run that
  finished, and the next sweep into the same folder reads it and submits only
  what is missing. NaN is written as null, so the file is standard JSON Lines.
- ``results.csv`` (and ``results.parquet`` when pyarrow is installed): the table
  of the current design, one row per design point, in design order:
  ``run_key``, one column per factor, ``status`` ("ok"/"failed"), ``error``,
  the criteria of ``Result.criteria()``, ``wall_s``. Rewritten atomically (temp
  file + rename) at the end, also after an interruption, so a reader never sees
  half a file. Runs of earlier designs stay in the journal, not in the table.
- ``runs/<run_key>/`` with ``channels=True``: each ok run's files as ``thorlx-sim`` writes
  them (``iso-mme/`` channels, ``channels.csv``, ``criteria/`` Tibia Index channels,
  ``summary.json``), written by the worker through the library's output protocol, so a
  run's folder appears whole or not at all; ``thorlx-compare`` reads any of them.

One sweep at a time per folder: two sweeps appending to one journal would interleave.

Resume rules: a run is identified by ``RunRequest.key()``, a digest of the
scenario text, the model text and the overrides; so a changed model file or
scenario makes every run new, and the same point in a larger design is reused.
Runs recorded **ok** are not submitted again. Runs recorded **failed** are
submitted again: most failures of a crash simulation that are not input errors
are numerical (step size, a contact that chatters) and may well be fixed by the
time the sweep is resumed (a new build, a changed solver setting in the
library); rerunning a handful of failed runs costs little, and a deterministic
failure simply fails again with the same message. With ``channels=True`` an ok
run whose folder in ``runs/`` is missing is run again as well.

Failures: a run that raises, or whose ``Result.completed`` is False, is a row
with status "failed" and the message, never a dead sweep. The worker function
catches the exception itself, so Dask's ``retries`` are spent only on errors
outside it (e.g. a worker that cannot unpickle the request because thorlx is
not installed there). A worker that *dies* (segfault, out of memory, a killed
node) is a different thing: the scheduler notices the lost worker and reruns its
tasks on the others, by itself, up to ``distributed.scheduler.allowed-failures``
deaths per task (default 3); a task past that becomes a failed row for each of
its design points ("KilledWorker"), the rest of the sweep goes on. A task holds up
to 8 design points (at least four tasks a worker thread): a scheduler round trip
costs about what a short run does. Failed rows carry no criteria
(NaN): the peaks of a run that stopped half-way would pass for real results.

Clusters: by default ``sweep`` starts a LocalCluster of worker *processes* on the
loopback interface (the simulation releases the GIL, but one process per core
keeps one crash in the library from taking the others down) and closes it at
the end; ``dashboard=True`` gives it Dask's dashboard (per-task progress bars, the task
stream, each worker's load) on the loopback address it prints. ``scheduler="tcp://host:8786"`` connects to any running scheduler, e.g.
one of dask-jobqueue's ``SLURMCluster``/``PBSCluster`` (``cluster.scheduler_address``).
On such a cluster: every worker must import the same thorlx (same Python, the
package and its C++ module installed or on PYTHONPATH), and with
``channels=True`` the folder ``out`` must be on a file system the workers share
with the client (they write the channel files themselves, to keep the channel
arrays off the network). The request's model and scenario travel as text inside
the request, so the workers need no access to the model files.

Scripts that call ``sweep`` on a LocalCluster must guard their top level with
``if __name__ == "__main__":``: the worker processes are started by spawning a
new Python, which imports the script's main module again.

Command line: ``python -m thorlx.sweep --help`` (also ``thorlx-sweep``).
"""
from __future__ import annotations

import argparse
import contextlib
import fcntl
import difflib
import importlib.util
import itertools
import json
import math
import os
import socket
import sys
import tempfile
import time
import uuid
from typing import Any, Callable, Iterable, Iterator, Mapping, Sequence

import numpy as np
import pandas as pd

PARAM = "param:"
SCENARIO = "scenario:"

JOURNAL = "journal.jsonl"
RESULTS_CSV = "results.csv"
RESULTS_PARQUET = "results.parquet"
RUNS = "runs"  # channels=True: a folder per ok run
# A design larger than this is a typo more often than a study (a million runs of 25 ms are
# about 7 core-hours); it would also be built in memory before the first run.
MAX_POINTS = 1_000_000
LOCK = ".sweep.lock"  # held while a sweep writes the folder

# The table's fixed columns; every other column is a factor (it has a prefix) or a criterion.
_FIXED = ("run_key", "status", "error", "wall_s")


# --------------------------------------------------------------------------- factors and designs

def split_factor(name: str) -> tuple[str, str]:
    """("param", path) or ("scenario", dotted field) for a factor name; ValueError naming it otherwise."""
    if isinstance(name, str):
        for prefix in (PARAM, SCENARIO):
            if name.startswith(prefix) and len(name) > len(prefix):
                return prefix[:-1], name[len(prefix):]
    raise ValueError(f"factor {name!r}: expected \"param:<model parameter path>\" "
                     f"(e.g. param:achilles_cable.preload) or \"scenario:<dotted field>\" "
                     f"(e.g. scenario:impactor.speed_m_s)")


def _bounds(bounds: Mapping[str, Sequence[float]]) -> tuple[list[str], np.ndarray, np.ndarray]:
    if not bounds:
        raise ValueError("bounds: no factor given")
    names, lo, hi = [], [], []
    for name, b in bounds.items():
        split_factor(name)
        try:
            a, z = (float(v) for v in b)
        except (TypeError, ValueError):
            raise ValueError(f"factor {name!r}: bounds {b!r} are not a pair (lo, hi) of numbers") from None
        if not (math.isfinite(a) and math.isfinite(z) and a < z):
            raise ValueError(f"factor {name!r}: bounds ({a}, {z}) must be finite with lo < hi")
        names.append(name)
        lo.append(a)
        hi.append(z)
    return names, np.array(lo), np.array(hi)


def _points(names: Sequence[str], x: np.ndarray) -> list[dict[str, float]]:
    return [{n: float(v) for n, v in zip(names, row)} for row in x]


def grid(levels: Mapping[str, Sequence[float]]) -> list[dict[str, float]]:
    """Full factorial design: every combination of the levels, the last factor varying fastest
    (the order of ``levels`` decides the order of the runs, and so of the table)."""
    if not levels:
        raise ValueError("grid: no factor given")
    names, values = [], []
    for name, vs in levels.items():
        split_factor(name)
        vs = [float(v) for v in vs]
        if not vs:
            raise ValueError(f"factor {name!r}: no level given")
        names.append(name)
        values.append(vs)
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


def latin_hypercube(bounds: Mapping[str, Sequence[float]], n: int, seed: int) -> list[dict[str, float]]:
    """``n`` points of a Latin hypercube in the box ``bounds`` (each factor's range cut into n
    equal strata, one point in each): any n, a good default for a first look. The same seed
    and the same factor order give the same points."""
    from scipy.stats import qmc

    names, lo, hi = _bounds(bounds)
    if int(n) < 1:
        raise ValueError(f"latin_hypercube: n = {n}; at least 1 point")
    if int(n) > MAX_POINTS:
        raise ValueError(f"latin_hypercube: n = {n}; at most {MAX_POINTS} points in one design")
    u = qmc.LatinHypercube(d=len(names), rng=int(seed)).random(int(n))
    return _points(names, qmc.scale(u, lo, hi))


def is_power_of_two(n: int) -> bool:
    return int(n) >= 1 and int(n) & (int(n) - 1) == 0


def sobol(bounds: Mapping[str, Sequence[float]], n: int, seed: int) -> list[dict[str, float]]:
    """``n`` scrambled Sobol' points (scrambling seeded by ``seed``) in the box ``bounds``.

    ``n`` must be a power of 2: a Sobol' sequence fills the box evenly (every elementary
    box of the base-2 grid gets its share of points, which is what makes its averages
    converge faster than random sampling) only at n = 2^m; a cut-off sequence is lopsided.
    For an arbitrary number of runs use ``latin_hypercube``."""
    from scipy.stats import qmc

    names, lo, hi = _bounds(bounds)
    if int(n) > MAX_POINTS:
        raise ValueError(f"sobol: n = {n}; at most {MAX_POINTS} points in one design")
    if not is_power_of_two(n):
        raise ValueError(f"sobol: n = {n} is not a power of 2; Sobol' points are balanced only at "
                         f"n = 2^m (e.g. {_near_powers(n)}); use latin_hypercube for any n")
    u = qmc.Sobol(d=len(names), scramble=True, rng=int(seed)).random_base2(int(n).bit_length() - 1)
    return _points(names, qmc.scale(u, lo, hi))


def _near_powers(n: int) -> str:
    n = max(int(n), 1)
    below = 1 << (n.bit_length() - 1)
    return f"{below} or {below * 2}" if below != n else str(n)


def apply(base, point: Mapping[str, float]):
    """The RunRequest of one design point: ``param:`` factors as model parameters,
    ``scenario:`` factors as scenario fields, on top of ``base``."""
    params: dict[str, float] = {}
    fields: dict[str, float] = {}
    for name, value in point.items():
        kind, path = split_factor(name)
        (params if kind == "param" else fields)[path] = float(value)
    request = base
    if params:
        request = request.with_parameters(params)
    if fields:
        request = request.with_fields(fields)
    return request


# --------------------------------------------------------------------------- the worker side

def _identity(x):
    # The base request enters the cluster as the result of a task (not scattered data): the
    # model text then travels once instead of once per run, and if the worker holding it
    # dies the scheduler can compute it again (scattered data would be lost for good).
    return x


def _run_point(base, point: dict, run_key: str, runner: Callable | None, runs_dir: str | None) -> dict:
    """One design point, on a worker. Returns the journal row; never raises for a failed run
    (see the module notes: Dask's retries are for worker trouble, not for input errors)."""
    t = time.perf_counter()
    row = {"run_key": run_key, "status": "ok", "error": "", "factors": dict(point), "criteria": {}}
    try:
        if runner is None:
            from thorlx.run import run as runner  # imported here: only workers need the C++ module
        request = apply(base, point)
        result = runner(request, out=run_folder(runs_dir, run_key)) if runs_dir else runner(request)
        if not result.completed:
            row["status"] = "failed"
            row["error"] = str(result.failure or "the run did not complete (no reason given)")
        else:
            row["criteria"] = {str(k): float(v) for k, v in result.criteria().items()}
    except Exception as e:  # noqa: BLE001 - every failure of a run is a row, whatever its kind
        row["status"] = "failed"
        row["error"] = f"{type(e).__name__}: {e}"
        row["criteria"] = {}
    row["wall_s"] = time.perf_counter() - t
    row["host"] = socket.gethostname()
    row["pid"] = os.getpid()
    row["finished"] = time.time()
    return row


def _run_points(base, points: list, run_keys: list, runner: Callable | None, runs_dir: str | None) -> list:
    """Several design points in one task, in order: one row each (_run_point)."""
    return [_run_point(base, p, k, runner, runs_dir) for p, k in zip(points, run_keys)]


def _batch_size(runs: int, threads: int) -> int:
    """Design points a task: a scheduler round trip costs about what a short run does, so
    short runs go in batches, at most 8, and at least four tasks a thread keep every core
    busy to the end (and a task lost with its worker reruns few points)."""
    return max(1, min(8, runs // (4 * max(1, threads))))


def run_folder(runs_dir: str, run_key: str) -> str:
    return os.path.join(runs_dir, run_key)


def has_run_folder(runs_dir: str, run_key: str) -> bool:
    """Whether a run's folder is complete: the output protocol writes its list of files
    (``.thorlx-outputs``) into the staging folder before the one rename that makes it appear."""
    return os.path.isfile(os.path.join(run_folder(runs_dir, run_key), ".thorlx-outputs"))


# --------------------------------------------------------------------------- journal and table

def _clean(x: Any) -> Any:
    """NaN/inf -> None, so the journal is standard JSON (jq, other languages read it)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def _num(v: Any) -> float:
    return float("nan") if v is None else float(v)


def read_journal(path: str) -> dict[str, dict]:
    """run_key -> row of a journal. An ok row wins over failed ones of the same run; a line
    that does not parse (the last one, cut by a kill mid-write) is skipped with a warning."""
    rows: dict[str, dict] = {}
    if not os.path.exists(path):
        return rows
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                key = row["run_key"]
                if not (isinstance(key, str) and isinstance(row.get("status"), str)
                        and isinstance(row.get("criteria", {}), dict) and isinstance(row.get("factors", {}), dict)):
                    raise TypeError("not a journal row")
            except (json.JSONDecodeError, KeyError, TypeError, AttributeError):
                print(f"sweep: {path}:{lineno}: not a journal row, skipped", file=sys.stderr)
                continue
            if rows.get(key, {}).get("status") == "ok" and row.get("status") != "ok":
                continue
            rows[key] = row
    return rows


def _read_results_csv(path: str) -> dict[str, dict]:
    """The ok rows of a results table, as journal rows: for a folder whose journal is gone."""
    rows: dict[str, dict] = {}
    if not os.path.exists(path):
        return rows
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as e:
        print(f"sweep: {path}: not a results table ({type(e).__name__}: {e}); its rows are not reused",
              file=sys.stderr)
        return rows
    if "run_key" not in df.columns or "status" not in df.columns:
        return rows
    factors = [c for c in df.columns if str(c).startswith((PARAM, SCENARIO))]
    criteria = [c for c in df.columns if c not in _FIXED and c not in factors]
    for line, rec in enumerate(df.to_dict("records"), 2):
        if rec["status"] != "ok":
            continue
        try:
            rows[str(rec["run_key"])] = {
                "run_key": str(rec["run_key"]), "status": "ok", "error": "",
                "factors": {c: float(rec[c]) for c in factors if pd.notna(rec[c])},
                "criteria": {c: float(rec[c]) for c in criteria},
                "wall_s": float(rec.get("wall_s", float("nan"))),
            }
        except (TypeError, ValueError):
            print(f"sweep: {path}:{line}: a value is not a number; the row is not reused", file=sys.stderr)
    return rows


def previous_rows(out: str) -> dict[str, dict]:
    """What a folder already holds: its journal, plus ok rows of a results.csv that the
    journal lacks (a folder whose journal was deleted or that came from elsewhere)."""
    rows = _read_results_csv(os.path.join(out, RESULTS_CSV))
    rows.update(read_journal(os.path.join(out, JOURNAL)))
    return rows


def table(design: Sequence[Mapping[str, float]], keys: Sequence[str], rows: Mapping[str, dict]) -> pd.DataFrame:
    """The results table of a design: one row per design point that has a result, in design
    order (a point that occurs twice in the design is run once and listed twice)."""
    factor_names = list(dict.fromkeys(f for p in design for f in p))
    crit_names = list(dict.fromkeys(c for k in keys if k in rows for c in rows[k].get("criteria", {})))
    records = []
    for point, key in zip(design, keys):
        row = rows.get(key)
        if row is None:
            continue
        rec: dict[str, Any] = {"run_key": key}
        rec.update({f: float(point[f]) if f in point else float("nan") for f in factor_names})
        rec["status"] = row["status"]
        rec["error"] = row.get("error") or ""
        crit = row.get("criteria") or {}
        rec.update({c: _num(crit.get(c)) for c in crit_names})
        rec["wall_s"] = _num(row.get("wall_s"))
        records.append(rec)
    columns = ["run_key", *factor_names, "status", "error", *crit_names, "wall_s"]
    return pd.DataFrame.from_records(records, columns=columns)


def _atomic(path: str, write: Callable[[str], None]) -> None:
    folder = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.basename(path))
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it 0600: the table is the user's, as any file they write
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_table(df: pd.DataFrame, out: str) -> None:
    """results.csv, and results.parquet when pyarrow is there (typed columns, faster to read)."""
    _atomic(os.path.join(out, RESULTS_CSV), lambda p: df.to_csv(p, index=False))
    if importlib.util.find_spec("pyarrow") is not None:
        _atomic(os.path.join(out, RESULTS_PARQUET), lambda p: df.to_parquet(p, index=False, engine="pyarrow"))


# --------------------------------------------------------------------------- the sweep

DASHBOARD_PORT = 8787  # Dask's usual one; a busy port makes Dask take a free one (and say so)
_NEEDS_BOKEH = "Dask's dashboard needs bokeh (pip install bokeh==3.9.2, as pinned in python/requirements.txt)"


@contextlib.contextmanager
def _client(scheduler, n_workers: int, threads_per_worker: int, dashboard: bool) -> Iterator[Any]:
    import distributed

    if scheduler is None:
        # Loopback only: nothing of a sweep is reachable from the network, the dashboard neither.
        with distributed.LocalCluster(n_workers=n_workers, threads_per_worker=threads_per_worker,
                                      processes=True, host="127.0.0.1",
                                      dashboard_address=f"127.0.0.1:{DASHBOARD_PORT}" if dashboard else None) as cluster, \
                distributed.Client(cluster) as client:
            yield client
    elif isinstance(scheduler, distributed.Client):
        yield scheduler  # the caller's client: theirs to close
    else:
        # An address string, or a cluster object (LocalCluster, dask-jobqueue's SLURMCluster ...).
        address = getattr(scheduler, "scheduler_address", scheduler)
        with distributed.Client(address) as client:
            yield client


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def _folder_lock(out: str) -> Iterator[None]:
    """One sweep at a time writes a folder: a second one would interleave the journal and
    replace the other's table with its own."""
    path = os.path.join(out, LOCK)
    with open(path, "a", encoding="utf-8") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise RuntimeError(f"sweep: another sweep is writing to {out} (it holds {path}); wait for it to "
                               "finish or give another folder (reuse_from= takes its runs)") from None
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def _whole(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"sweep: {name} = {value!r}; expected a whole number >= {low}")
    return int(value)


def _failed_row(run_key: str, point: dict, error: str) -> dict:
    return {"run_key": run_key, "status": "failed", "error": error, "factors": dict(point),
            "criteria": {}, "wall_s": float("nan"), "finished": time.time()}


def sweep(base, design: Iterable[Mapping[str, float]], out, *, scheduler=None, n_workers: int = 2,
          threads_per_worker: int = 1, retries: int = 2, progress_every: int = 10, channels: bool = False,
          dashboard: bool = False, runner: Callable | None = None, reuse_from: Sequence[str] = ()) -> pd.DataFrame:
    """Runs ``base`` at every point of ``design`` on Dask and returns the results table
    (old and new rows, in design order); see the module notes for the files and the rules.

    scheduler: None starts a loopback LocalCluster of ``n_workers`` processes x
        ``threads_per_worker`` threads for this sweep; an address (or a cluster object, or a
        ``distributed.Client``) uses that cluster.
    retries: Dask retries of a task whose function raised outside the run (see the notes).
    progress_every: a progress line on stderr every that many finished runs (0: only the last).
    dashboard: start the local cluster with Dask's dashboard (progress bars, task stream,
        workers' load) on http://127.0.0.1:8787/status, and print its address; with a
        ``scheduler``, print that scheduler's dashboard address. Needs bokeh.
    channels: also write each ok run's files (ISO-MME channels and the rest, as thorlx-sim
        writes them) to ``out/runs/<run_key>/``.
    runner: callable(request, out=None) -> Result-like; default ``thorlx.run.run``
        (imported on the worker); ``out`` is passed only with ``channels``. It is pickled
        to the workers, so it must be a module-level function.
    reuse_from: other sweep folders whose ok runs count as done here (copied into this
        folder's journal, so the folder stays complete on its own).
    """
    if dashboard and importlib.util.find_spec("bokeh") is None:
        raise ValueError(f"dashboard: {_NEEDS_BOKEH}")
    n_workers = _whole("n_workers", n_workers, 1)
    threads_per_worker = _whole("threads_per_worker", threads_per_worker, 1)
    retries = _whole("retries", retries, 0)
    progress_every = _whole("progress_every", progress_every, 0)
    if isinstance(reuse_from, (str, bytes, os.PathLike)):
        reuse_from = [reuse_from]  # one folder, not its characters
    if hasattr(design, "to_dict"):  # a DataFrame of design points
        design = design.to_dict("records")
    design = [dict(p) for p in design]
    out = os.path.abspath(os.fspath(out))
    os.makedirs(out, exist_ok=True)
    with _folder_lock(out):
        return _sweep_locked(base, design, out, scheduler=scheduler, n_workers=n_workers,
                             threads_per_worker=threads_per_worker, retries=retries, progress_every=progress_every,
                             channels=channels, dashboard=dashboard, runner=runner, reuse_from=reuse_from)


def _sweep_locked(base, design, out, *, scheduler, n_workers, threads_per_worker, retries, progress_every,
                  channels, dashboard, runner, reuse_from) -> pd.DataFrame:
    runs_dir = os.path.join(out, RUNS) if channels else None
    if runs_dir:
        os.makedirs(runs_dir, exist_ok=True)

    # Every request is built here first: a misspelt factor or a scenario field that does not
    # exist stops the sweep now, with its message, before a cluster starts or a run is spent.
    keys = [apply(base, p).key() for p in design]
    first_index = {}
    for i, k in enumerate(keys):
        first_index.setdefault(k, i)

    rows: dict[str, dict] = {}
    for k, row in previous_rows(out).items():
        if k in first_index and row.get("status") == "ok":
            rows[k] = row
    adopted = []
    for folder in reuse_from:
        for k, row in previous_rows(os.path.abspath(os.fspath(folder))).items():
            if k in first_index and k not in rows and row.get("status") == "ok":
                rows[k] = row
                adopted.append(row)
    if runs_dir:  # asked for channels: a run without its folder is not done
        for k in [k for k in rows if not has_run_folder(runs_dir, k)]:
            del rows[k]
            adopted = [r for r in adopted if r["run_key"] != k]
    todo = [k for k in first_index if k not in rows]

    journal_path = os.path.join(out, JOURNAL)
    n_done_before = sum(1 for k in keys if k in rows)
    try:
        with open(journal_path, "a", encoding="utf-8") as journal:
            def record(row: dict) -> None:
                journal.write(json.dumps(_clean(row), allow_nan=False) + "\n")
                journal.flush()

            for row in adopted:
                record(row)
            if not todo:
                print(f"sweep: all {len(design)} runs already done in {out}", file=sys.stderr, flush=True)
            else:
                where = "a local cluster" if scheduler is None else str(getattr(scheduler, "scheduler_address", scheduler))
                print(f"sweep: {len(design)} design points, {n_done_before} already done in {out}, "
                      f"{len(todo)} runs to do on {where}", file=sys.stderr, flush=True)
                _submit_and_collect(base, design, todo, first_index, rows, record, scheduler=scheduler,
                                    n_workers=n_workers, threads_per_worker=threads_per_worker,
                                    retries=retries, progress_every=progress_every, dashboard=dashboard,
                                    runs_dir=runs_dir, runner=runner)
    finally:
        # Also after Ctrl-C or an error: the table then holds what finished.
        df = table(design, keys, rows)
        write_table(df, out)
    return df


def _submit_and_collect(base, design, todo, first_index, rows, record, *, scheduler, n_workers,
                        threads_per_worker, retries, progress_every, dashboard, runs_dir, runner) -> None:
    import distributed

    # A fresh suffix per sweep: Dask shares a result between tasks of the same key, so a failed
    # run that a resumed sweep retries on a long-lived cluster must not get the old result back.
    token = uuid.uuid4().hex[:8]
    t0 = time.perf_counter()
    with _client(scheduler, n_workers, threads_per_worker, dashboard) as client:
        if dashboard:
            print(f"sweep: Dask's dashboard (progress, task stream, workers): {client.dashboard_link}",
                  file=sys.stderr, flush=True)
        base_future = client.submit(_identity, base, key=f"thorlx-base-{token}", pure=False)
        futures = {}
        size = _batch_size(len(todo), sum(client.nthreads().values()))
        for b in range(0, len(todo), size):
            keys = todo[b:b + size]
            points = [design[first_index[k]] for k in keys]
            fut = client.submit(_run_points, base_future, points, keys, runner, runs_dir,
                                key=f"thorlx-runs-{keys[0]}-{token}", pure=False, retries=retries)
            futures[fut] = keys
        done = failed = 0
        next_progress = progress_every
        for fut in distributed.as_completed(futures):
            keys = futures.pop(fut)
            try:
                batch = fut.result()
            except Exception as e:  # noqa: BLE001 - e.g. KilledWorker: the task's workers kept dying
                batch = [_failed_row(k, design[first_index[k]], f"{type(e).__name__}: {e}") for k in keys]
            fut.release()
            for k, row in zip(keys, batch):
                rows[k] = row
                record(row)
                done += 1
                failed += row["status"] != "ok"
            if (progress_every > 0 and done >= next_progress) or done == len(todo):
                next_progress = (done // progress_every + 1) * progress_every if progress_every > 0 else 0
                dt = time.perf_counter() - t0
                print(f"sweep: {done}/{len(todo)} runs done ({failed} failed), {dt:.1f} s, "
                      f"{done / dt if dt > 0 else 0.0:.1f} runs/s", file=sys.stderr, flush=True)
        base_future.release()


# --------------------------------------------------------------------------- command line

class UsageError(Exception):
    """Bad usage or input, named by its option: exit status 2."""

    def __init__(self, option: str, message: str):
        super().__init__(f"{option}: {message}")
        self.option = option


def _pairs(option: str, items: Sequence[str], what: str) -> list[tuple[str, str]]:
    out = []
    for item in items or ():
        name, eq, value = item.partition("=")
        if not eq or not name or not value:
            raise UsageError(option, f"{item!r} is not {what}")
        out.append((name.strip(), value.strip()))
    return out


def _floats(option: str, text: str, sep: str) -> list[float]:
    try:
        return [float(v) for v in text.split(sep)]
    except ValueError:
        raise UsageError(option, f"{text!r}: not numbers separated by {sep!r}") from None


def _design_from_args(args) -> tuple[list[dict[str, float]], str]:
    """The design and the option to blame for an error in its factors."""
    if args.grid:
        if args.bounds:
            raise UsageError("--bounds", "goes with --lhs or --sobol, not with --grid (give the levels)")
        levels: dict[str, list[float]] = {}
        for name, values in _pairs("--grid", args.grid, "FACTOR=v1,v2,..."):
            if name in levels:
                raise UsageError("--grid", f"factor {name!r} given twice")
            levels[name] = _floats("--grid", values, ",")
        try:
            return grid(levels), "--grid"
        except ValueError as e:
            raise UsageError("--grid", str(e)) from None
    option = "--lhs" if args.lhs is not None else "--sobol"
    n = args.lhs if args.lhs is not None else args.sobol
    if not args.bounds:
        raise UsageError("--bounds", f"{option} needs the factors' ranges: --bounds FACTOR=lo:hi ...")
    bounds: dict[str, tuple[float, float]] = {}
    for name, values in _pairs("--bounds", args.bounds, "FACTOR=lo:hi"):
        lohi = _floats("--bounds", values, ":")
        if len(lohi) != 2:
            raise UsageError("--bounds", f"{name}={values}: expected lo:hi")
        if name in bounds:
            raise UsageError("--bounds", f"factor {name!r} given twice")
        bounds[name] = (lohi[0], lohi[1])
    if n < 1:
        raise UsageError(option, f"N = {n}; at least 1 run")
    if n > MAX_POINTS:
        raise UsageError(option, f"N = {n}; at most {MAX_POINTS} runs in one design (split a larger study into "
                                 "sweeps into one folder, one after the other, or reuse_from)")
    if option == "--sobol" and not is_power_of_two(n):
        raise UsageError("--sobol", f"N = {n} is not a power of 2; Sobol' points are balanced only at "
                                    f"N = 2^m (e.g. {_near_powers(n)}); --lhs takes any N")
    try:
        design = latin_hypercube(bounds, n, args.seed) if option == "--lhs" else sobol(bounds, n, args.seed)
    except ValueError as e:
        raise UsageError("--bounds", str(e)) from None
    return design, "--bounds"


def _check_parameter_paths(base, checks: Sequence[tuple[str, Mapping[str, float]]]) -> None:
    """A misspelt parameter path would fail every run with the same message; find it before any
    run, with the model file's own list of parameters."""
    try:
        known = set(base.model.parameters_in_file())
    except RuntimeError as e:
        raise UsageError("--model", str(e)) from None
    for option, factors in checks:
        for name in factors:
            kind, param = split_factor(name)
            if kind == "param" and param not in known:
                near = difflib.get_close_matches(param, sorted(known), n=3)
                hint = f"; did you mean {', '.join(near)}?" if near else "; see the model file's parameters"
                raise UsageError(option, f"no parameter {param!r} in the model file {base.model.origin()}{hint}")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="thorlx-sweep",
        description="Run a THOR-LX scenario over a design of model parameters and scenario fields "
                    "on Dask; the table goes to DIR/results.csv, each finished run to DIR/journal.jsonl "
                    "(run again with the same DIR to resume).",
        epilog="FACTOR is param:<model parameter path> (e.g. param:achilles_cable.preload) or "
               "scenario:<dotted field> (e.g. scenario:impactor.speed_m_s, scenario:impactor.aim_offset_mm[0]). "
               "Exit status: 0 all runs ok, 1 some runs failed (the table is written), 2 bad usage or input.")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario file, or a bundled scenario by name (ball1)")
    p.add_argument("--out", metavar="DIR", required=True, help="the sweep's folder (created; reused to resume)")
    d = p.add_mutually_exclusive_group(required=True)
    d.add_argument("--grid", metavar="FACTOR=v1,v2,...", nargs="+", action="extend",
                   help="full factorial over these levels (repeat or list several factors)")
    d.add_argument("--lhs", metavar="N", type=int, help="N points of a Latin hypercube in --bounds")
    d.add_argument("--sobol", metavar="N", type=int, help="N (a power of 2) scrambled Sobol' points in --bounds")
    p.add_argument("--bounds", metavar="FACTOR=lo:hi", nargs="+", action="extend", help="ranges for --lhs/--sobol")
    p.add_argument("--model", metavar="FILE", help="model file (default: the one the scenario names)")
    p.add_argument("--set", metavar="PATH=VALUE", nargs="+", action="extend", default=[],
                   help="fixed overrides for every run: a model parameter path, or a FACTOR name")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: a local cluster)")
    p.add_argument("--workers", metavar="N", type=int, default=2, help="worker processes of the local cluster (2)")
    p.add_argument("--seed", metavar="S", type=int, default=0, help="seed of --lhs/--sobol (0)")
    p.add_argument("--retries", metavar="N", type=int, default=2, help="Dask retries per task (2)")
    p.add_argument("--progress-every", metavar="N", type=int, default=10, help="progress line every N runs (10)")
    p.add_argument("--dashboard", action="store_true",
                   help="Dask's dashboard for the sweep: on http://127.0.0.1:8787/status for the local cluster "
                        "(its address is printed); needs bokeh")
    p.add_argument("--channels", action="store_true", help="also write each ok run's channels (ISO-MME), Tibia Index and summary to DIR/runs/<run_key>/")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # argparse has printed its message (it names the option)
        return int(e.code or 0)

    try:
        if args.workers < 1:
            raise UsageError("--workers", f"{args.workers}; at least 1")
        if args.dashboard and importlib.util.find_spec("bokeh") is None:
            raise UsageError("--dashboard", _NEEDS_BOKEH)
        design, design_option = _design_from_args(args)
        fixed = {}  # a bare path is a model parameter, as in RunRequest.with_parameters
        for name, value in _pairs("--set", args.set, "PATH=VALUE"):
            try:
                fixed[name if name.startswith((PARAM, SCENARIO)) else PARAM + name] = float(value)
            except ValueError:
                raise UsageError("--set", f"{name}={value}: not a number") from None

        # The package proper (and its C++ module) is needed only from here on.
        from thorlx.descriptions import RunRequest, Scenario

        try:
            scenario = Scenario.from_file(args.scenario)
        except (RuntimeError, OSError, ValueError) as e:
            raise UsageError("SCENARIO", str(e)) from None
        try:
            base = RunRequest.of(scenario, args.model)
        except (RuntimeError, OSError, ValueError) as e:
            raise UsageError("--model" if args.model else "SCENARIO (its \"model\" field)", str(e)) from None
        try:
            base = apply(base, fixed)
        except (RuntimeError, ValueError) as e:
            raise UsageError("--set", str(e)) from None
        try:  # a factor naming a scenario field that does not exist is found on the first point
            apply(base, design[0])
        except (RuntimeError, ValueError) as e:
            raise UsageError(design_option, str(e)) from None
        _check_parameter_paths(base, [("--set", fixed), (design_option, design[0])])
        out = os.path.abspath(args.out)
        try:
            os.makedirs(out, exist_ok=True)
        except OSError as e:
            raise UsageError("--out", f"{args.out}: cannot create the folder ({e.strerror})") from None
        if not os.access(out, os.W_OK | os.X_OK):
            raise UsageError("--out", f"{args.out}: the folder is not writable")
    except UsageError as e:
        print(f"thorlx-sweep: {e}", file=sys.stderr)
        return 2

    try:
        df = sweep(base, design, args.out, scheduler=args.scheduler, n_workers=args.workers,
                   retries=args.retries, progress_every=args.progress_every, channels=args.channels,
                   dashboard=args.dashboard)
    except KeyboardInterrupt:
        print(f"thorlx-sweep: interrupted; {os.path.join(os.path.abspath(args.out), RESULTS_CSV)} holds the runs "
              "that finished (run the same command again to go on)", file=sys.stderr)
        return 130
    except Exception as e:  # noqa: BLE001 - the tool's boundary: one line, not a traceback
        where = f" (scheduler {args.scheduler})" if args.scheduler and isinstance(e, (OSError, TimeoutError)) else ""
        print(f"thorlx-sweep: {type(e).__name__}{where}: {e}", file=sys.stderr)
        return 1
    n_failed = int((df["status"] != "ok").sum())
    print(f"{len(df)} runs: {len(df) - n_failed} ok, {n_failed} failed; table: "
          f"{os.path.join(os.path.abspath(args.out), RESULTS_CSV)}")
    for rec in df[df["status"] != "ok"].head(10).to_dict("records"):
        print(f"  failed {rec['run_key']}: {rec['error']}")
    return 1 if n_failed else 0


if __name__ == "__main__":
    # Run through the package's module rather than this __main__ copy, so the worker function
    # pickles by reference (thorlx.sweep._run_point) instead of by value.
    from thorlx.sweep import main as _main

    sys.exit(_main())
