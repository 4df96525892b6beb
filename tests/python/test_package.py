"""The thorlx Python package against the library's own tools.

Run by ctest (python_package) with PYTHONPATH=<build>/python and THORLX_SIM the
build's thorlx-sim: the package's channels equal thorlx-sim's bit for bit; a
pickled request rebuilds the same channels in another process; the GIL is free
while the leg runs; bad input is thorlx.Error with the library's message.
"""
import csv
import multiprocessing
import os
import pickle
import subprocess
import threading

import numpy as np
import pytest

import thorlx

BUNDLED = ["ball1", "ball2", "ball3", "heel1", "heel2", "achilles1", "achilles2", "achilles3", "skin1", "skin2"]


def sim_channels(tmp_path, name, *extra):
    """thorlx-sim's channels.csv for a bundled scenario: codes, units, time, values (exact: shortest round trip)."""
    out = tmp_path / name
    subprocess.run([os.environ["THORLX_SIM"], name, "--out", str(out), "--quiet", *extra], check=True,
                   stdout=subprocess.DEVNULL)
    with open(out / "channels.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, units, data = rows[0], rows[1], np.array([[float(x) for x in r] for r in rows[2:]])
    return header[1:], units[1:], data[:, 0], data[:, 1:].T


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_scenario_equals_thorlx_sim_bit_for_bit(tmp_path, name):
    r = thorlx.run(name)
    assert r.completed, r.failure
    codes, units, time, values = sim_channels(tmp_path, name)
    assert r.codes == codes
    assert r.units == units
    assert r.values.flags["C_CONTIGUOUS"] and r.values.dtype == np.float64
    assert r.values.shape == values.shape
    assert np.array_equal(r.values, values), f"{name}: channels differ from thorlx-sim's"
    assert np.allclose(r.time, time, rtol=0, atol=1e-12)


def test_parameter_overrides_equal_thorlx_sim_set(tmp_path):
    req = thorlx.RunRequest.of("heel1", parameters={"tibia_compliance_spring.K0": 3.0e6})
    r = thorlx.run(req)
    _, _, _, values = sim_channels(tmp_path, "heel1", "--set", "tibia_compliance_spring.K0=3e6")
    assert np.array_equal(r.values, values)
    assert not np.array_equal(r.values, thorlx.run("heel1").values)  # the override did something


def _run_pickled(blob, queue):
    import pickle as p
    import thorlx as t
    queue.put(p.dumps(t.run(p.loads(blob)).values))


def test_a_pickled_request_rebuilds_the_same_channels_in_another_process():
    model = thorlx.Model.from_file(thorlx.Scenario.from_file("ball1").model_path()).with_parameters(
        {"tibia_compliance_spring.K0": 2.5e6})
    req = thorlx.RunRequest.of("ball1", model=model).with_fields({"impactor.speed_m_s": 6.5})
    blob = pickle.dumps(req)
    assert pickle.loads(blob) == req and pickle.loads(blob).key() == req.key()
    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter, as a Dask worker has
    q = ctx.Queue()
    p = ctx.Process(target=_run_pickled, args=(blob, q))
    p.start()
    there = pickle.loads(q.get(timeout=120))
    p.join(60)
    assert p.exitcode == 0
    here = thorlx.run(req).values
    assert np.array_equal(here, there)
    assert not np.array_equal(here, thorlx.run("ball1").values)


def test_a_model_given_as_text_alone_runs_the_same(tmp_path):
    m = thorlx.Model.from_file(thorlx.Scenario.from_file("skin1").model_path())
    detached = thorlx.Model(text=m.text, path="")  # no file behind it: materialized from the text
    assert np.array_equal(thorlx.run(thorlx.RunRequest.of("skin1", model=detached)).values,
                          thorlx.run("skin1").values)


def test_the_gil_is_released_while_the_leg_runs():
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        before = ticks
        for _ in range(3):
            thorlx.run("heel1")
        during = ticks - before
    finally:
        stop.set()
        t.join()
    # With the GIL held for the ~50 ms of three runs the counter could not move.
    assert during > 10000, during


def test_channels_carry_codes_units_and_time():
    r = thorlx.run("ball1")
    fz = r.channel("11TIBILELOTHFOZ0")
    assert fz.shape == r.time.shape
    assert r.units[r.codes.index("11TIBILELOTHFOZ0")] == "N"
    assert fz.min() < -3000  # compression, J211 negative
    assert r.time[0] == pytest.approx(r.t0) and r.time[1] - r.time[0] == pytest.approx(1e-4)
    c = r.criteria()
    assert 0.5 < c["tibia_index_lower"] < 0.8
    assert c["energy_error"] < 1e-3


def test_bad_input_is_a_thorlx_error_with_the_librarys_message():
    with pytest.raises(thorlx.Error, match="no parameter 'nope.k'"):
        thorlx.run(thorlx.RunRequest.of("ball1", parameters={"nope.k": 1.0}))
    with pytest.raises(thorlx.Error, match="no-such-scenario"):
        thorlx.run("no-such-scenario")
    with pytest.raises(thorlx.Error, match="no field 'speed'.*speed_m_s"):
        thorlx.RunRequest.of("ball1").with_fields({"impactor.speed": 6.0})
    with pytest.raises(thorlx.Error, match="speed_m_s"):  # the reader's own range check
        thorlx.run(thorlx.RunRequest.of("ball1").with_fields({"impactor.speed_m_s": -1e9}))
    assert issubclass(thorlx.Error, RuntimeError)


SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MEAS = os.path.join(SOURCE, "data", "measurements")


def test_compare_equals_thorlx_compare(tmp_path):
    tool = os.path.join(os.path.dirname(os.environ["THORLX_SIM"]), "thorlx-compare")
    subprocess.run([tool, "--scenarios", "ball3", "--measurements", MEAS, "--out", str(tmp_path / "c"), "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(tmp_path / "c" / "comparison.json") as f:
        j = __import__("json").load(f)
    c = thorlx.compare("ball3", os.path.join(MEAS, "ball3"), report=str(tmp_path / "report.html"))
    assert c["iso18571"] == j["tests"][0]["iso_total"]
    assert [ch["code"] for ch in c["channels"]] == [ch["iso_code"] for ch in j["tests"][0]["channels"]]
    lower = next(k for k in c["criteria"] if k["id"] == "tibia_index_lower")
    assert lower["available"] and lower["measured"] > 0 and lower["model"] > 0
    assert (tmp_path / "report.html").stat().st_size > 100000


def test_compare_with_uncertainty_equals_thorlx_compare(tmp_path):
    # The V&V 20 validation as data: the same figures as thorlx-compare --uncertainty writes.
    tool = os.path.join(os.path.dirname(os.environ["THORLX_SIM"]), "thorlx-compare")
    cal = tmp_path / "calibration.json"
    cal.write_text('{"params": {"heel_pad.stiffness": {"stderr": 40000}, "tibia_compliance_spring.K0": {"stderr": 50000}},'
                   ' "correlation": {"params": ["heel_pad.stiffness", "tibia_compliance_spring.K0"],'
                   ' "matrix": [[1, 0.2], [0.2, 1]]}}')
    subprocess.run([tool, "--scenarios", "heel1", "--measurements", MEAS, "--out", str(tmp_path / "c"), "--quiet",
                    "--uncertainty", str(cal)], check=True, stdout=subprocess.DEVNULL)
    with open(tmp_path / "c" / "comparison.json") as f:
        j = __import__("json").load(f)["tests"][0]
    c = thorlx.compare("heel1", os.path.join(MEAS, "heel1"), uncertainty=str(cal))
    assert c["validation"]["simulations"] == j["validation"]["simulations"] == 3
    for ch, jc in zip(c["channels"], j["channels"]):
        v = ch["validation"]
        assert v["verdict"] == jc["validation"]["verdict"]
        assert v["u_val_rms"] == pytest.approx(jc["validation"]["u_val_rms"], rel=1e-12)
        assert v["u_val"].shape == ch["sim"].shape and np.all(v["u_val"] >= v["u_data"])
    # Independent standard deviations as a dict; bad ones named.
    d = thorlx.compare("heel1", os.path.join(MEAS, "heel1"), uncertainty={"heel_pad.stiffness": 40000.0})
    assert d["validation"]["parameters"] == ["heel_pad.stiffness"]
    with pytest.raises(thorlx.Error, match="heel_pad.stifness"):
        thorlx.compare("heel1", os.path.join(MEAS, "heel1"), uncertainty={"heel_pad.stifness": 1.0})
    with pytest.raises(thorlx.Error, match="expected a standard deviation"):
        thorlx.compare("heel1", os.path.join(MEAS, "heel1"), uncertainty={"heel_pad.stiffness": "wide"})
    with pytest.raises(thorlx.Error, match="uncertainty_samples"):
        thorlx.compare("heel1", os.path.join(MEAS, "heel1"), uncertainty="model", uncertainty_samples=1)


def test_compare_takes_a_tests_repeats_as_thorlx_compare_does(tmp_path):
    lab = os.path.join(MEAS, "lab")
    tool = os.path.join(os.path.dirname(os.environ["THORLX_SIM"]), "thorlx-compare")
    subprocess.run([tool, "--scenarios", "ball3", "--measurements", lab, "--out", str(tmp_path / "c"), "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(tmp_path / "c" / "comparison.json") as f:
        j = __import__("json").load(f)["tests"][0]
    c = thorlx.compare("ball3", [os.path.join(lab, "ball3_1"), os.path.join(lab, "ball3_2")])
    assert c["iso18571"] == j["iso_total"]
    assert len(c["repeats"]["folders"]) == 2 and c["repeats"]["onset_channel"] == j["repeats"]["onset_channel"]
    assert all(ch["repeats"] == 2 for ch in c["repeats"]["channels"])
    with pytest.raises(thorlx.Error, match="measurement_dir: an empty list"):
        thorlx.compare("ball3", [])


def test_calibrate_returns_the_fit_as_data():
    f = thorlx.calibrate(os.path.join(SOURCE, "models", "thorlx_left.urdf"),
                         [os.path.join(MEAS, "ball1"), os.path.join(MEAS, "heel1")], ["heel_pad.stiffness"],
                         max_iterations=5)
    assert f["failure"] == ""
    (p,) = f["parameters"]
    assert p["path"] == "heel_pad.stiffness" and p["identifiable"]
    assert p["stderr"] > 0 and abs(p["value"] - p["start"]) < 0.1 * p["start"]
    assert f["cost_after"] <= f["cost_before"]
    with pytest.raises(thorlx.Error, match="nope"):
        thorlx.calibrate(os.path.join(SOURCE, "models", "thorlx_left.urdf"), [os.path.join(MEAS, "ball1")], ["nope.k"])


def test_calibrate_starts_from_the_model_it_is_given():
    # A Model's overrides and its text as changed in Python, not the file's values (issue 26).
    m = thorlx.Model.from_file(os.path.join(SOURCE, "models", "thorlx_left.urdf"))
    start = 1.15 * m.parameters_in_file()["heel_pad.stiffness"]["value"]
    f = thorlx.calibrate(m.with_parameters({"heel_pad.stiffness": np.float64(start)}), os.path.join(MEAS, "heel1"),
                         "heel_pad.stiffness", max_iterations=1)
    (p,) = f["parameters"]
    assert p["start"] == pytest.approx(start, rel=1e-9)
    assert 'name="stiffness" value="9.24e5" unit="N/m^1.5"' in m.text
    changed = thorlx.Model(text=m.text.replace('name="stiffness" value="9.24e5"', 'name="stiffness" value="8e5"'),
                           path=m.path)
    g = thorlx.calibrate(changed, [os.path.join(MEAS, "heel1")], ["heel_pad.stiffness"], max_iterations=1)
    assert g["parameters"][0]["start"] == pytest.approx(8e5, rel=1e-12)
    with pytest.raises(thorlx.Error, match="nope.k"):
        thorlx.calibrate(m.with_parameters({"nope.k": 1.0}), [os.path.join(MEAS, "heel1")], ["heel_pad.stiffness"])
    with pytest.raises(thorlx.Error, match="heel_pad.stiffness: expected a finite number"):
        m.with_parameters({"heel_pad.stiffness": float("nan")})
    with pytest.raises(thorlx.Error, match="expected a number"):
        m.with_parameters({"heel_pad.stiffness": "2e5"})
    with pytest.raises(thorlx.Error, match="parameters: expected strings"):
        thorlx.calibrate(m, [os.path.join(MEAS, "heel1")], [3])


def test_ctrl_c_stops_a_calibration_in_cpp_and_raises_keyboard_interrupt():
    # Issue 26: Ctrl-C was ignored until the C++ call returned (16 s into a calibration).
    import signal
    import threading
    import time
    sent = []

    def press():
        time.sleep(1.0)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=press, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        thorlx.calibrate(os.path.join(SOURCE, "models", "thorlx_left.urdf"),
                         [os.path.join(MEAS, m) for m in ("ball1", "ball3", "heel1", "heel2", "achilles1")],
                         ["heel_pad.stiffness", "ankle_dorsi_soft_stop.moment_scale", "achilles_cable.damping"],
                         max_iterations=50)
    latency = time.perf_counter() - sent[0]
    print(f"Ctrl-C to KeyboardInterrupt: {latency:.2f} s")
    assert latency < 10  # the whole fit takes far longer; it stopped at the next steps
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # Python's handler is back
    assert thorlx.run("ball1").values.size > 0  # and the next call runs as before


def test_diagnose_finds_the_hysteresis_the_bundled_data_hide():
    # The bundled measurements hide 150 N of Achilles hysteresis (data/measurements/README.md).
    d = thorlx.diagnose(os.path.join(SOURCE, "models", "thorlx_left.urdf"),
                        [os.path.join(MEAS, "achilles1"), os.path.join(MEAS, "ball3")],
                        base=["achilles_cable.force_scale"], max_effects=1, families=False)
    assert d["accepted"] == ["achilles_hysteresis"]
    assert d["steps"][-1]["iso18571"] > d["steps"][0]["iso18571"]
    assert d["steps"][-1]["elapsed_s"] > d["steps"][0]["elapsed_s"] > 0
    strength = next(c for c in d["rounds"][0]["candidates"] if c["accepted"])["strength"]
    assert 120 < strength < 180
