"""Run folders and thorlx-sweep on the real leg (test_sweep.py tests the sweep machinery with a fake runner).

Run by ctest (python_package) with PYTHONPATH=<build>/python and THORLX_SIM the build's
thorlx-sim. What a user gets from ``thorlx.run(..., out=)`` and from ``thorlx-sweep
--channels`` must be what thorlx-sim writes for the same run: the ISO-MME channel files
byte for byte. thorlx-sweep is run as a user runs it, a separate process, for its exit
statuses and messages.
"""
import json
import os
import subprocess
import sys

import pandas as pd
import pytest

import thorlx
from thorlx import sweep as sw

pytest.importorskip("distributed")


def thorlx_sim(out, scenario, *extra):
    subprocess.run([os.environ["THORLX_SIM"], str(scenario), "--out", str(out), "--quiet", *extra], check=True,
                   stdout=subprocess.DEVNULL)
    return out


def iso_mme_files(folder):
    """name -> bytes of an ISO-MME folder's channel files (the .mme header names the writer: not compared)."""
    files = {}
    for root, _, names in os.walk(folder):
        for n in names:
            if not n.endswith(".mme"):
                path = os.path.join(root, n)
                files[os.path.relpath(path, folder)] = open(path, "rb").read()
    return files


def assert_same_run(ours, sims):
    """Two run folders of the same run: the same channels (ISO-MME and CSV), Tibia Index and figures."""
    for sub in ("iso-mme", "criteria"):
        a, b = iso_mme_files(ours / sub), iso_mme_files(sims / sub)
        assert a.keys() == b.keys() and len(a) >= 2  # at least a channel and the .chn list
        assert a == b, f"{sub}: channel files differ"
    assert (ours / "channels.csv").read_bytes() == (sims / "channels.csv").read_bytes()
    s_ours, s_sim = (json.loads((f / "summary.json").read_text()) for f in (ours, sims))
    for key in ("scenario", "channels", "tibia_index", "energy_error", "steps", "parameter_overrides"):
        assert s_ours[key] == s_sim[key], key
    return s_ours


def scenario_file(tmp_path, name="ball1", **impactor):
    """A copy of a bundled scenario with impactor fields changed (model path made absolute)."""
    path = thorlx._core.find_scenario_file(name)
    data = json.load(open(path))
    data["model"] = os.path.normpath(os.path.join(os.path.dirname(path), data["model"]))
    data["impactor"].update(impactor)
    out = tmp_path / f"{name}-changed.json"
    out.write_text(json.dumps(data))
    return out


def test_run_out_writes_what_thorlx_sim_writes(tmp_path):
    req = thorlx.RunRequest.of("ball1", parameters={"achilles_cable.preload": 12.0})
    r = thorlx.run(req, out=tmp_path / "ours")
    assert r.completed
    summary = assert_same_run(tmp_path / "ours",
                              thorlx_sim(tmp_path / "sim", "ball1", "--set", "achilles_cable.preload=12"))
    assert summary["scenario_file"] == req.scenario.path  # the user's file, not the temporary copy
    assert summary["parameter_overrides"] == {"achilles_cable.preload": 12.0}
    assert summary["writer"] == "thorlx.run (Python)"
    assert {code: v["max"] for code, v in summary["tibia_index"].items()} == r.tibia_index


def test_run_out_names_a_changed_scenario_and_writes_nothing_for_a_refused_one(tmp_path):
    req = thorlx.RunRequest.of("ball1").with_fields({"impactor.speed_m_s": 5.5})
    thorlx.run(req, out=tmp_path / "ours")
    summary = assert_same_run(tmp_path / "ours", thorlx_sim(tmp_path / "sim", scenario_file(tmp_path, speed_m_s=5.5)))
    assert summary["scenario_file"] == req.scenario.path + " (as the request changed it)"

    refused = req.with_fields({"impactor.aim_offset_mm[0]": 70.0})  # the face meets no pad there
    with pytest.raises(thorlx.Error):
        thorlx.run(refused, out=tmp_path / "refused")
    assert not (tmp_path / "refused").exists()


def sweep_cli(*args):
    return subprocess.run([sys.executable, "-m", "thorlx.sweep", *map(str, args)], capture_output=True, text=True,
                          timeout=600)


def test_cli_sweep_on_the_leg_equals_thorlx_sim_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    args = ["ball1", "--out", out, "--grid", "scenario:impactor.aim_offset_mm[0]=70,102.5",
            "scenario:impactor.speed_m_s=4.5,5.5", "--set", "achilles_cable.preload=12", "--channels",
            "--workers", "2", "--progress-every", "1"]
    p = sweep_cli(*args)
    assert p.returncode == 1, p.stderr  # some runs failed: the table is written, the status says so
    assert "4 runs: 2 ok, 2 failed" in p.stdout
    assert "sweep: 4/4 runs done (2 failed)" in p.stderr

    df = pd.read_csv(out / "results.csv")
    assert list(df["status"]) == ["failed", "failed", "ok", "ok"]
    assert list(df["scenario:impactor.speed_m_s"]) == [4.5, 5.5, 4.5, 5.5]
    assert df["error"][0] and df["error"][0] == df["error"][1]  # the library's message, as a row
    assert df[df["status"] == "failed"]["tibia_index_lower"].isna().all()
    assert sorted(os.listdir(out / "runs")) == sorted(df[df["status"] == "ok"]["run_key"])

    # Each ok run's folder is thorlx-sim's run of the same scenario, and its row holds its figures.
    for i, speed in ((2, 4.5), (3, 5.5)):
        ours = out / "runs" / df["run_key"][i]
        summary = assert_same_run(ours, thorlx_sim(tmp_path / f"sim{i}", scenario_file(tmp_path, speed_m_s=speed),
                                                   "--set", "achilles_cable.preload=12"))
        lower = [v["max"] for code, v in summary["tibia_index"].items() if code[8:10] == "LO"]
        assert df["tibia_index_lower"][i] == lower[0]
        assert df["energy_error"][i] == summary["energy_error"]
    assert df["tibia_index_lower"][3] > df["tibia_index_lower"][2]  # faster, harder

    # Again into the same folder: the ok runs are not repeated, the failed ones are tried again.
    p = sweep_cli(*args)
    assert p.returncode == 1
    assert "4 design points, 2 already done" in p.stderr and "2 runs to do" in p.stderr
    pd.testing.assert_frame_equal(pd.read_csv(out / "results.csv").drop(columns="wall_s"), df.drop(columns="wall_s"))


@pytest.mark.parametrize("args, option, says", [
    (["--grid", "param:achilles_cable.prelod=1,2"], "--grid", "did you mean achilles_cable.preload"),
    (["--grid", "scenario:impactor.sped_m_s=4"], "--grid", "no field 'sped_m_s'"),
    (["--grid", "param:achilles_cable.preload=1", "--set", "skin.stiffnes=3"], "--set", "no parameter"),
    (["--grid", "param:achilles_cable.preload=1", "--model", "nope.urdf"], "--model", "nope.urdf"),
])
def test_cli_bad_input_on_the_leg_exits_2_before_any_run(tmp_path, args, option, says):
    p = sweep_cli("ball1", "--out", tmp_path / "o", *args)
    assert p.returncode == 2, p.stderr
    assert f"thorlx-sweep: {option}" in p.stderr and says in p.stderr, p.stderr
    assert not (tmp_path / "o").exists()


def test_cli_unknown_scenario_exits_2_listing_the_bundled_ones(tmp_path):
    p = sweep_cli("bal1", "--out", tmp_path / "o", "--grid", "scenario:impactor.speed_m_s=4")
    assert p.returncode == 2
    assert "thorlx-sweep: SCENARIO" in p.stderr and "ball1" in p.stderr


def test_cli_sweep_on_a_scheduler_and_workers_started_apart(tmp_path):
    """A cluster as a batch system makes one (dask-jobqueue starts the same commands on
    nodes): a scheduler process and a worker process of its own, found through a scheduler
    file, the sweep a client of it. Loopback only."""
    import time

    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ)
    common = ["--no-dashboard", "--host", "127.0.0.1"]
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--port", "0",
                                  "--scheduler-file", str(sched_file), *common],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    workers = None
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        workers = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                    str(sched_file), "--nworkers", "2", "--nthreads", "1", *common],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        import distributed
        with distributed.Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            worker_pids = set(client.run(os.getpid).values())

        out = tmp_path / "sweep"
        p = sweep_cli("ball1", "--out", out, "--scheduler", address, "--channels", "--grid",
                      "scenario:impactor.speed_m_s=4.5,5.5", "scenario:impactor.direction[0]=0,0.0875")
        assert p.returncode == 0, p.stderr
        assert f"runs to do on {address}" in p.stderr
        journal = [json.loads(line) for line in (out / "journal.jsonl").read_text().splitlines()]
        assert len(journal) == 4 and {row["pid"] for row in journal} <= worker_pids  # the workers ran them
        df = pd.read_csv(out / "results.csv")
        for key, speed, tilt in zip(df["run_key"], df["scenario:impactor.speed_m_s"],
                                    df["scenario:impactor.direction[0]"]):
            local = thorlx.run(thorlx.RunRequest.of("ball1").with_fields(
                {"impactor.speed_m_s": speed, "impactor.direction[0]": tilt}))
            summary = json.loads((out / "runs" / key / "summary.json").read_text())
            assert summary["tibia_index"] and \
                {c: v["max"] for c, v in summary["tibia_index"].items()} == local.tibia_index
    finally:
        for proc in (workers, scheduler):
            if proc is not None:
                proc.terminate()
                proc.wait(30)


def test_sampled_bands_from_draws_run_on_dask(tmp_path):
    # The validation's sampled propagation on any engine: draws from the inputs' uncertainty,
    # run as a Dask sweep with channels, read back by thorlx-compare --uncertainty-runs.
    sigmas = {"heel_pad.stiffness": 40000.0, "tibia_compliance_spring.K0": 50000.0}
    draws = thorlx.input_draws(sigmas, n=8, seed=3)
    assert len(draws) == 8 and set(draws[0]) == {"param:heel_pad.stiffness", "param:tibia_compliance_spring.K0"}
    k0 = [d["param:tibia_compliance_spring.K0"] for d in draws]
    assert abs(sum(k0) / 8 - 1e6) < 3e4 and min(k0) < 1e6 < max(k0)  # centred on the model's value
    df = sw.sweep(thorlx.RunRequest.of("heel1"), draws, tmp_path / "draws", channels=True, n_workers=2)
    assert list(df["status"]) == ["ok"] * 8
    cal = tmp_path / "calibration.json"
    cal.write_text(json.dumps({"params": {p: {"stderr": s} for p, s in sigmas.items()}}))
    tool = os.path.join(os.path.dirname(os.environ["THORLX_SIM"]), "thorlx-compare")
    source = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    subprocess.run([tool, "--scenarios", "heel1", "--measurements", os.path.join(source, "data", "measurements"),
                    "--out", str(tmp_path / "c"), "--quiet", "--uncertainty", str(cal),
                    "--uncertainty-runs", str(tmp_path / "draws" / "runs")], check=True, stdout=subprocess.DEVNULL)
    with open(tmp_path / "c" / "comparison.json") as f:
        v = json.load(f)["tests"][0]
    assert v["validation"]["samples"] == 8 and v["validation"]["simulations"] == 1 + 2 + 8
    fz = next(c["validation"] for c in v["channels"] if c["iso_code"].startswith("11TIBILELOTHFOZ"))
    assert 0.5 < fz["u_input_sampled_rms"] / fz["u_input_rms"] < 2  # 8 draws: the same size, not the same digits
    with pytest.raises(thorlx.Error, match="n: expected"):
        thorlx.input_draws(sigmas, n=1)
    with pytest.raises(thorlx.Error, match="heel_pad.stifness"):
        thorlx.input_draws({"heel_pad.stifness": 1.0}, n=4)
