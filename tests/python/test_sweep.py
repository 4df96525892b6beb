"""Tests of thorlx.sweep (and a smoke test of thorlx.sensitivity) with a fake runner: no leg runs.

They run the sweep machinery for real (Dask LocalClusters of worker processes on the
loopback interface) with a fake, deterministic runner and fake requests defined here.

Run:  PYTHONPATH=build/release/python python -m pytest -q tests/python/test_sweep.py (ctest python_package)

The fake runner and requests are module-level functions and classes of this file: Dask's
worker processes unpickle them by module name, and they inherit this process's sys.path
(pytest puts this file's folder there), so ``test_sweep`` imports there too.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import re
import signal
import threading
import time
import uuid
from collections import Counter

import numpy as np
import pandas as pd
import pytest

from thorlx import sweep as sw  # noqa: E402

distributed = pytest.importorskip("distributed")


# --------------------------------------------------------------------------- fakes (module level: pickled)

KNOWN_FIELDS = {"impactor.speed_m_s", "impactor.aim_offset_mm[0]"}


@dataclasses.dataclass(frozen=True)
class FakeRequest:
    """Stands in for thorlx.RunRequest: the same three methods a sweep uses."""

    parameters: tuple = ()
    fields: tuple = ()
    calls_dir: str = ""  # where the runner notes each call (workers are other processes); not in the key

    def with_parameters(self, p):
        d = dict(self.parameters)
        d.update(p)
        return dataclasses.replace(self, parameters=tuple(sorted(d.items())))

    def with_fields(self, f):
        for k in f:
            if k not in KNOWN_FIELDS:
                raise RuntimeError(f"scenario field {k!r}: no field there")
        d = dict(self.fields)
        d.update(f)
        return dataclasses.replace(self, fields=tuple(sorted(d.items())))

    def key(self):
        return hashlib.sha256(json.dumps([self.parameters, self.fields]).encode()).hexdigest()[:20]


class FakeResult:
    def __init__(self, completed, failure="", crit=None, n=5):
        self.completed = completed
        self.failure = failure
        self._crit = crit or {}
        self.codes = ["11TIBILEUPFOZB", "11TIBILELOFOZB"]
        self.units = ["N", "N"]
        self.time = np.arange(n) * 1e-4
        self.values = np.vstack([self.time * 1e3, -self.time * 2e3])

    def criteria(self):
        return dict(self._crit)


def expected_criteria(request) -> dict:
    p, f = dict(request.parameters), dict(request.fields)
    x, y, s = p.get("x", 0.0), p.get("y", 0.0), f.get("impactor.speed_m_s", 5.0)
    return {"peak": x * x + 2.0 * y + s, "energy_error": 1e-6 * (1 + abs(x)), "tibia_index_lower": float("nan")}


def fake_runner(request, out=None):
    if request.calls_dir:  # one file per call, at its start: "<run key>-<worker pid>-<unique>"
        key = request.key()
        open(os.path.join(request.calls_dir, f"{key}-{os.getpid()}-{uuid.uuid4().hex}"), "w").close()
    p = dict(request.parameters)
    if p.get("fail", 0.0) > 0:
        raise ValueError(f"fail requested (fail = {p['fail']})")
    if p.get("diverge", 0.0) > 0:
        return FakeResult(False, "integrator step size underflow at t = 0.0213 s")
    if out is not None:  # as the library's output protocol does: a staged folder, renamed into place
        staging = f"{out}.staging-{uuid.uuid4().hex}"
        os.makedirs(staging)
        with open(os.path.join(staging, "summary.json"), "w") as f:
            json.dump({"scenario": "fake", "criteria": expected_criteria(request)}, f)
        open(os.path.join(staging, ".thorlx-outputs"), "w").close()
        os.rename(staging, out)
    return FakeResult(True, crit=expected_criteria(request))


def slow_runner(request):
    result = fake_runner(request)  # notes the call first: a run killed in its sleep shows as started
    time.sleep(0.3)
    return result


def calls(calls_dir) -> list[str]:
    return sorted(n.split("-")[0] for n in os.listdir(calls_dir))


# --------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def cluster():
    """One LocalCluster for the tests that do not care whose cluster it is (cheaper than one each)."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as c:
        yield c


@pytest.fixture
def base(tmp_path):
    d = tmp_path / "calls"
    d.mkdir()
    return FakeRequest(calls_dir=str(d))


# --------------------------------------------------------------------------- designs

def test_grid_is_full_factorial_in_order():
    g = sw.grid({"param:x": [1, 2, 3], "scenario:impactor.speed_m_s": [4.0, 5.0]})
    assert len(g) == 6
    assert g[0] == {"param:x": 1.0, "scenario:impactor.speed_m_s": 4.0}
    assert g[1] == {"param:x": 1.0, "scenario:impactor.speed_m_s": 5.0}  # last factor fastest
    assert g[-1] == {"param:x": 3.0, "scenario:impactor.speed_m_s": 5.0}
    assert g == sw.grid({"param:x": [1, 2, 3], "scenario:impactor.speed_m_s": [4.0, 5.0]})


@pytest.mark.parametrize("make", [sw.latin_hypercube, sw.sobol])
def test_sampled_designs_size_bounds_determinism(make):
    bounds = {"param:x": (-1.0, 1.0), "param:y": (10.0, 20.0), "scenario:impactor.speed_m_s": (4.0, 6.0)}
    d = make(bounds, 16, seed=7)
    assert len(d) == 16
    for name, (lo, hi) in bounds.items():
        v = np.array([p[name] for p in d])
        assert (v >= lo).all() and (v <= hi).all()
        assert v.std() > 0.2 * (hi - lo)  # spread over the range, not stuck in a corner
    assert d == make(bounds, 16, seed=7)
    assert d != make(bounds, 16, seed=8)


def test_latin_hypercube_one_point_per_stratum():
    d = sw.latin_hypercube({"param:x": (0.0, 1.0)}, 10, seed=3)
    strata = sorted(int(p["param:x"] * 10) for p in d)
    assert strata == list(range(10))


def test_sobol_wants_a_power_of_two():
    with pytest.raises(ValueError, match="power of 2.*4 or 8"):
        sw.sobol({"param:x": (0.0, 1.0)}, 6, seed=0)


def test_bad_factor_and_bounds_are_named():
    with pytest.raises(ValueError, match="'x'.*param:"):
        sw.grid({"x": [1.0]})
    with pytest.raises(ValueError, match="param:y.*lo < hi"):
        sw.latin_hypercube({"param:y": (2.0, 1.0)}, 4, seed=0)
    with pytest.raises(ValueError, match="'model:z'"):
        sw.apply(FakeRequest(), {"model:z": 1.0})


def test_apply_routes_factors():
    r = sw.apply(FakeRequest(), {"param:x": 2, "scenario:impactor.speed_m_s": 6.5})
    assert dict(r.parameters) == {"x": 2.0}
    assert dict(r.fields) == {"impactor.speed_m_s": 6.5}


def test_apply_with_the_real_run_request():
    """With the C++ module built: factors reach the real RunRequest (skipped without it)."""
    pytest.importorskip("thorlx._core")
    from thorlx.descriptions import RunRequest

    base = RunRequest.of("ball1")
    r = sw.apply(base, {"param:achilles_cable.preload": 12.0, "scenario:impactor.speed_m_s": 6.0,
                        "scenario:impactor.aim_offset_mm[0]": 90.0})
    assert r.all_parameters()["achilles_cable.preload"] == 12.0
    assert r.scenario.data["impactor"]["speed_m_s"] == 6.0
    assert r.scenario.data["impactor"]["aim_offset_mm"][0] == 90.0
    assert r.key() != base.key()


# --------------------------------------------------------------------------- sweeps

def test_local_cluster_sweep_equals_serial_runs(base, tmp_path, capsys):
    design = sw.grid({"param:x": [-1.0, 0.5, 2.0], "param:y": [0.0, 3.0], "scenario:impactor.speed_m_s": [4.0, 6.0]})
    out = tmp_path / "out"
    df = sw.sweep(base, design, out, n_workers=2, runner=fake_runner, progress_every=5)

    assert list(df["run_key"]) == [sw.apply(base, p).key() for p in design]  # design order
    assert (df["status"] == "ok").all() and (df["error"] == "").all()
    for rec, point in zip(df.to_dict("records"), design):
        serial = fake_runner(sw.apply(base, point)).criteria()
        for name, value in point.items():
            assert rec[name] == value
        for c, v in serial.items():
            assert (math.isnan(v) and math.isnan(rec[c])) or rec[c] == v, (c, rec[c], v)
    assert (df["wall_s"] >= 0).all()

    # The files: the table (CSV, Parquet) equals the returned frame; one journal line per run.
    on_disk = pd.read_csv(out / "results.csv")
    on_disk["error"] = ["" if pd.isna(e) else e for e in on_disk["error"]]  # CSV reads "" back as NaN
    pd.testing.assert_frame_equal(on_disk, df, check_dtype=False)
    if sw.importlib.util.find_spec("pyarrow"):
        pd.testing.assert_frame_equal(pd.read_parquet(out / "results.parquet"), df, check_dtype=False)
    lines = (out / "journal.jsonl").read_text().splitlines()
    assert len(lines) == len(design)
    assert all(json.loads(line)["status"] == "ok" for line in lines)
    assert "tibia_index_lower" in json.loads(lines[0])["criteria"]  # NaN as null, still standard JSON

    err = capsys.readouterr().err
    assert "sweep: 5/12 runs done (0 failed)" in err and "sweep: 12/12 runs done" in err
    assert not [f for f in os.listdir(out) if f.startswith(".tmp-")]


def test_failed_runs_are_rows_and_retried_on_resume(base, tmp_path, cluster):
    design = [{"param:x": 1.0}, {"param:x": 2.0, "param:fail": 1.0}, {"param:x": 3.0, "param:diverge": 1.0},
              {"param:x": 4.0}]
    out = tmp_path / "out"
    df = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner)
    assert list(df["status"]) == ["ok", "failed", "failed", "ok"]
    assert df["error"][1] == "ValueError: fail requested (fail = 1.0)"
    assert df["error"][2] == "integrator step size underflow at t = 0.0213 s"
    assert math.isnan(df["peak"][1]) and math.isnan(df["peak"][2])  # no half-run peaks
    assert df["peak"][3] == 16.0 + 5.0

    # Resume: the ok runs stay, the failed ones run again (and fail again: deterministic).
    keys = list(df["run_key"])
    df2 = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner)
    assert Counter(calls(base.calls_dir)) == {keys[0]: 1, keys[1]: 2, keys[2]: 2, keys[3]: 1}
    pd.testing.assert_frame_equal(df2.drop(columns="wall_s"), df.drop(columns="wall_s"))


def test_resume_submits_nothing_then_only_new_points(base, tmp_path, cluster):
    out = tmp_path / "out"
    design = sw.grid({"param:x": [1.0, 2.0], "param:y": [0.0, 1.0]})
    df1 = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner, channels=True)
    assert len(calls(base.calls_dir)) == 4

    df2 = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner, channels=True)
    assert len(calls(base.calls_dir)) == 4  # nothing submitted
    pd.testing.assert_frame_equal(df1, df2)

    bigger = sw.grid({"param:x": [1.0, 2.0, 3.0], "param:y": [0.0, 1.0]})
    df3 = sw.sweep(base, bigger, out, scheduler=cluster.scheduler_address, runner=fake_runner, channels=True)
    ran = calls(base.calls_dir)
    assert len(ran) == 6
    new_keys = {sw.apply(base, p).key() for p in bigger if p["param:x"] == 3.0}
    assert set(ran) - set(df1["run_key"]) == new_keys
    assert len(df3) == 6 and (df3["status"] == "ok").all()
    assert list(df3["run_key"]) == [sw.apply(base, p).key() for p in bigger]

    # channels=True: one folder per ok run, written by the runner (the real one: test_sweep_on_the_leg).
    assert sorted(os.listdir(out / "runs")) == sorted(df3["run_key"])

    # A run whose folder went missing is not done: it runs again, and only it.
    import shutil
    shutil.rmtree(out / "runs" / df3["run_key"][1])
    sw.sweep(base, bigger, out, scheduler=cluster.scheduler_address, runner=fake_runner, channels=True)
    assert Counter(calls(base.calls_dir))[df3["run_key"][1]] == 2 and len(calls(base.calls_dir)) == 7


def test_resume_survives_a_cut_journal_line(base, tmp_path, cluster):
    out = tmp_path / "out"
    design = [{"param:x": 1.0}, {"param:x": 2.0}]
    sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner)
    with open(out / "journal.jsonl", "a") as f:
        f.write('{"run_key": "abc", "stat')  # a kill in the middle of a write
    df = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner)
    assert len(calls(base.calls_dir)) == 2 and (df["status"] == "ok").all()


def test_a_corrupt_journal_or_table_is_skipped_by_name_not_fatal(base, tmp_path, cluster, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "journal.jsonl").write_text('[1, 2]\n{"run_key": ["x"], "status": "ok"}\n'
                                       '{"run_key": "k", "status": "ok", "criteria": [3]}\n')
    (out / "results.csv").write_bytes(b"run_key,status\n\xff\xfe\x00garbage,\"unclosed\n")
    design = [{"param:x": 1.0}, {"param:x": 2.0}]
    df = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=fake_runner)
    assert (df["status"] == "ok").all() and len(calls(base.calls_dir)) == 2
    err = capsys.readouterr().err
    assert "journal.jsonl:1: not a journal row" in err and "journal.jsonl:3: not a journal row" in err
    assert "results.csv: not a results table" in err


def test_the_table_is_written_with_the_users_umask(base, tmp_path, cluster):
    old = os.umask(0o027)
    try:
        sw.sweep(base, [{"param:x": 1.0}], tmp_path / "out", scheduler=cluster.scheduler_address, runner=fake_runner)
    finally:
        os.umask(old)
    assert (os.stat(tmp_path / "out" / "results.csv").st_mode & 0o777) == 0o640


def test_a_second_sweep_into_a_busy_folder_is_refused(base, tmp_path):
    import fcntl
    out = tmp_path / "out"
    out.mkdir()
    with open(out / ".sweep.lock", "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as a running sweep holds it
        with pytest.raises(RuntimeError, match="another sweep is writing to"):
            sw.sweep(base, [{"param:x": 1.0}], out, runner=fake_runner)
    assert calls(base.calls_dir) == [] and not (out / "results.csv").exists()


@pytest.mark.parametrize("kwargs, says", [
    ({"n_workers": 0}, "n_workers = 0"), ({"n_workers": 1.5}, "n_workers = 1.5"),
    ({"threads_per_worker": "2"}, "threads_per_worker = '2'"), ({"retries": -1}, "retries = -1"),
])
def test_sweep_arguments_are_checked_before_anything_starts(base, tmp_path, kwargs, says):
    with pytest.raises(ValueError, match=re.escape(says)):
        sw.sweep(base, [{"param:x": 1.0}], tmp_path / "out", runner=fake_runner, **kwargs)
    assert calls(base.calls_dir) == []


def test_a_design_too_large_to_be_meant_is_refused():
    with pytest.raises(ValueError, match="at most 1000000 points"):
        sw.latin_hypercube({"param:x": (0, 1)}, 10**9, seed=1)
    assert sw.main(["ball1", "--out", "o", "--lhs", str(10**9), "--bounds", "param:x=0:1"]) == 2


def test_bad_factor_stops_before_any_run(base, tmp_path):
    with pytest.raises(RuntimeError, match="scenario field 'impactor.mass'"):
        sw.sweep(base, [{"scenario:impactor.mass": 1.0}], tmp_path / "out", runner=fake_runner)
    assert calls(base.calls_dir) == []


# This test's own cluster finds the module cluster's scheduler on the HTTP port 8787 and moves on.
@pytest.mark.filterwarnings("ignore:Port 8787 is already in use")
def test_killed_worker_loses_nothing(base, tmp_path):
    design = [{"param:x": float(i)} for i in range(12)]
    out = tmp_path / "out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        assert len(pids) == 2 and os.getpid() not in pids
        killed = []  # (pid, run key) of the run that was cut short

        def kill_when_busy():
            # Mid-sweep (a few runs started), SIGKILL the worker of the run that started last,
            # 50 ms into its 0.3 s: it dies inside that run, whose result is then lost.
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and len(os.listdir(base.calls_dir)) < 3:
                time.sleep(0.01)
            newest = max(os.scandir(base.calls_dir), key=lambda e: e.stat().st_mtime_ns).name
            key, pid = newest.split("-")[0], int(newest.split("-")[1])
            assert pid in pids
            time.sleep(0.05)
            os.kill(pid, signal.SIGKILL)
            killed.append((pid, key))

        t = threading.Thread(target=kill_when_busy, daemon=True)
        t.start()
        df = sw.sweep(base, design, out, scheduler=cluster.scheduler_address, runner=slow_runner)
        t.join(5)

    assert killed, "the worker was not killed"
    pid, cut_key = killed[0]
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert len(df) == 12 and (df["status"] == "ok").all(), df[["status", "error"]]
    assert list(df["peak"]) == [float(i) ** 2 + 5.0 for i in range(12)]
    assert Counter(calls(base.calls_dir))[cut_key] == 2  # the run cut short ran again elsewhere
    assert len((out / "journal.jsonl").read_text().splitlines()) == 12


@pytest.mark.filterwarnings("ignore:Port 8787 is already in use")
def test_dashboard_is_on_loopback_and_answers(base, tmp_path, capsys):
    pytest.importorskip("bokeh")
    import urllib.request

    with sw._client(None, 1, 1, dashboard=True) as client:
        link = client.dashboard_link
        assert link.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(link.replace("/status", "/individual-progress"), timeout=20) as page:
            assert page.status == 200 and b"bokeh" in page.read().lower()
    sw.sweep(base, [{"param:x": 1.0}], tmp_path / "out", n_workers=1, runner=fake_runner, dashboard=True)
    assert "sweep: Dask's dashboard (progress, task stream, workers): http://127.0.0.1:" in capsys.readouterr().err


# --------------------------------------------------------------------------- command line

@pytest.mark.parametrize("argv, option", [
    (["ball1", "--grid", "param:x=1,2"], "--out"),
    (["ball1", "--out", "o"], "--grid"),
    (["ball1", "--out", "o", "--grid", "x=1,2"], "--grid"),
    (["ball1", "--out", "o", "--grid", "param:x=1,a"], "--grid"),
    (["ball1", "--out", "o", "--grid", "param:x"], "--grid"),
    (["ball1", "--out", "o", "--grid", "param:x=1", "--lhs", "4"], "--lhs"),
    (["ball1", "--out", "o", "--lhs", "4"], "--bounds"),
    (["ball1", "--out", "o", "--lhs", "4", "--bounds", "param:x=3:1"], "--bounds"),
    (["ball1", "--out", "o", "--lhs", "4", "--bounds", "param:x=1"], "--bounds"),
    (["ball1", "--out", "o", "--sobol", "6", "--bounds", "param:x=0:1"], "--sobol"),
    (["ball1", "--out", "o", "--sobol", "8", "--bounds", "param:x=0:1", "--workers", "0"], "--workers"),
    (["ball1", "--out", "o", "--grid", "param:x=1", "--set", "a.b=fast"], "--set"),
    (["ball1", "--out", "o", "--lhs", "four", "--bounds", "param:x=0:1"], "--lhs"),
])
def test_cli_bad_usage_exits_2_naming_the_option(argv, option, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert sw.main(argv) == 2
    err = capsys.readouterr().err
    assert option in err, err
    assert not os.path.exists(tmp_path / "o")  # nothing started


def test_cli_help_exits_0(capsys):
    assert sw.main(["--help"]) == 0
    assert "param:" in capsys.readouterr().out


# --------------------------------------------------------------------------- sensitivity (smoke)

def test_sobol_indices_and_convergence(base, tmp_path, cluster):
    from thorlx import sensitivity as sa

    # peak = x^2 + 2y + s over x in [-1, 1], y in [0, 1], s fixed: additive, so S1 = ST;
    # Var(x^2) = 4/45, Var(2y) = 1/3: S1_x = 0.21, S1_y = 0.79.
    bounds = {"param:x": (-1.0, 1.0), "param:y": (0.0, 1.0)}
    df = sa.convergence(base, bounds, "peak", 64, tmp_path / "sa", seed=1,
                        scheduler=cluster.scheduler_address, runner=fake_runner, progress_every=0)
    n_runs = len(calls(base.calls_dir))
    assert n_runs == 128 * (2 + 2)  # the 2N study reused the N study's 256 runs
    assert list(df["factor"]) == ["param:x", "param:y"]
    s1 = df.set_index("factor")["S1_2N"]
    assert s1["param:x"] == pytest.approx(4 / 45 / (4 / 45 + 1 / 3), abs=0.08)
    assert s1["param:y"] == pytest.approx(1 / 3 / (4 / 45 + 1 / 3), abs=0.08)
    assert (df["dS1"] < 0.1).all() and (df["dST"] < 0.1).all()
    assert os.path.exists(tmp_path / "sa" / "convergence.csv")
    assert os.path.exists(tmp_path / "sa" / "N64" / "sobol_indices.csv")

    png = sa.plot_indices(df, tmp_path / "sa" / "indices.png")
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"

    with pytest.raises(ValueError, match="criterion 'nope'.*peak"):
        sa.sobol_indices(base, bounds, "nope", 64, tmp_path / "sa" / "N64", seed=1,
                         scheduler=cluster.scheduler_address, runner=fake_runner, progress_every=0)
