#!/usr/bin/env python3
"""thorlx_leg.fmu in FMPy, an FMI importer independent of libthorlx (ctest fmu_fmpy).

1. FMPy's validation (schema, names, ModelStructure, start values, units) finds no
   problem, both through the API and through the command line `fmpy validate`; the
   unpacked binary finds its libthorlx beside it (ldd).
2. The model description declares the inputs, parameters and outputs of
   docs/embedding.md with their units.
3. simulate_fmu with the host example's coupling as input signals (the knee on a
   decelerating sled, a half-sine toe-pan push on the ball of the foot) gives every
   output finite and the same curves as the same run done directly through LegInstance
   (tests/embed/fmu/fmu_reference.cpp), to 1e-6 of each curve's peak.
4. A missing model file gives fmi2Error from fmi2ExitInitializationMode and a log
   message naming the file; an unknown solver likewise names the solvers.

Run by run_fmpy_test.cmake inside a venv with the pinned FMPy.
"""

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import fmpy
from fmpy import dump, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


# ---- the input signals: the host example's sled and toe-pan push (apps/thorlx-host-example) ----

SLED_V0, SLED_T0, SLED_T = 5.0, 0.010, 0.040
PUSH_PEAK, PUSH_T0, PUSH_T = 3000.0, 0.020, 0.030


def sled(t):
    w = math.pi / SLED_T
    if t <= SLED_T0:
        return SLED_V0 * t, SLED_V0
    if t <= SLED_T0 + SLED_T:
        s = t - SLED_T0
        return SLED_V0 * SLED_T0 + 0.5 * SLED_V0 * (s + math.sin(w * s) / w), 0.5 * SLED_V0 * (1 + math.cos(w * s))
    return SLED_V0 * SLED_T0 + 0.5 * SLED_V0 * SLED_T, 0.0


def push(t):
    """The toe-pan's force on the ball of the foot, N along Z: up the tibia (-Z, J211)."""
    if PUSH_T0 < t < PUSH_T0 + PUSH_T:
        return -PUSH_PEAK * math.sin(math.pi * (t - PUSH_T0) / PUSH_T)
    return 0.0


INPUTS = ['knee.x', 'knee.y', 'knee.z', 'knee.vx', 'knee.vy', 'knee.vz', 'foot_load.Fx', 'foot_load.Fy', 'foot_load.Fz']


def signals(stop, h):
    n = int(round(stop / h))
    table = np.zeros(n + 1, dtype=[('time', np.float64)] + [(name, np.float64) for name in INPUTS])
    for i in range(n + 1):
        t = i * h  # the same doubles as FMPy's communication points (start + i * interval)
        x, v = sled(t)
        table[i]['time'] = t
        table[i]['knee.x'] = x
        table[i]['knee.vx'] = v
        table[i]['foot_load.Fz'] = push(t)
    return table


def write_csv(path, table):
    with open(path, 'w', newline='') as f:
        w = csv.writer(f, lineterminator='\n')
        w.writerow(table.dtype.names)
        for row in table:
            w.writerow([repr(float(x)) for x in row])


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return {name: data[:, k] for k, name in enumerate(header)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--fmu', required=True)
    ap.add_argument('--reference', required=True, help='the fmu_reference executable')
    ap.add_argument('--source-dir', required=True)
    ap.add_argument('--work-dir', required=True)
    ap.add_argument('--fmpy-version', required=True)
    a = ap.parse_args()
    print('FMPy', fmpy.__version__, 'on', a.fmu)
    check(fmpy.__version__ == a.fmpy_version, 'FMPy is the pinned version ' + a.fmpy_version)

    # 1. FMPy's own validation, API and command line.
    problems = validate_fmu(a.fmu)
    for p in problems:
        print('   problem:', p)
    check(problems == [], 'fmpy.validation.validate_fmu finds no problems')
    cli = subprocess.run([sys.executable, '-m', 'fmpy', 'validate', a.fmu], capture_output=True, text=True)
    print(cli.stdout.strip())
    check(cli.returncode == 0 and 'No problems found' in cli.stdout, '`fmpy validate` exits 0: no problems found')
    dump(a.fmu)

    # The binary loads on its own from the unpacked FMU: libthorlx comes from beside it.
    unzipdir = fmpy.extract(a.fmu)
    so = os.path.join(unzipdir, 'binaries', 'linux64', 'thorlx_leg.so')
    ldd = subprocess.run(['ldd', so], capture_output=True, text=True)
    lib = [line.split('=>')[1].split()[0] for line in ldd.stdout.splitlines() if 'libthorlx.so' in line and '=>' in line]
    check(ldd.returncode == 0 and 'not found' not in ldd.stdout, 'ldd resolves every library of thorlx_leg.so')
    check(len(lib) == 1 and os.path.dirname(os.path.realpath(lib[0])) == os.path.dirname(os.path.realpath(so)),
          f'libthorlx is the copy inside the unpacked FMU ({lib})')
    shutil.rmtree(unzipdir, ignore_errors=True)

    # 2. The declared interface.
    md = read_model_description(a.fmu, validate=True)
    by_name = {v.name: v for v in md.modelVariables}
    check(md.fmiVersion == '2.0' and md.coSimulation is not None and md.modelExchange is None,
          'FMI 2.0, co-simulation only')
    check(md.coSimulation.modelIdentifier == 'thorlx_leg', 'modelIdentifier thorlx_leg')
    for name in INPUTS:
        v = by_name.get(name)
        check(v is not None and v.causality == 'input' and v.variability == 'continuous' and v.start == '0',
              f'input {name}, continuous, start 0')
    for name, unit in [('knee.x', 'm'), ('knee.vx', 'm/s'), ('foot_load.Fz', 'N')]:
        check(by_name[name].unit == unit, f'{name} in {unit}')
    for name, typ, start in [('model_file', 'String', 'thorlx_left.urdf'), ('solver', 'String', 'rk3'),
                             ('foot_load_site', 'String', 'ball_of_foot'), ('leg_step', 'Real', '0'),
                             ('solver_fixed_step', 'Real', '1e-05'), ('gravity_z', 'Real', '0')]:
        v = by_name.get(name)
        check(v is not None and v.causality == 'parameter' and v.variability == 'fixed' and v.type == typ
              and v.start == start, f'parameter {name} ({typ}, fixed, start {start})')
    outputs = [v.name for v in md.modelVariables if v.causality == 'output']
    for name, unit in [('knee_wrench.Fx', 'N'), ('knee_wrench.My', 'Nm'), ('lower_load_cell.Fz', 'N'),
                       ('lower_load_cell.My', 'Nm'), ('upper_load_cell.Fz', 'N'), ('achilles_cable.tension', 'N'),
                       ('ankle_dorsi.angle', 'rad'), ('foot_accelerometer.Az', 'm/s**2'),
                       ('foot_load_point.z', 'm'), ('energy.balance_error', 'J')]:
        check(name in outputs and by_name[name].unit == unit, f'output {name} in {unit}')
    check('11TIBILELOTHFOZ0' in (by_name['lower_load_cell.Fz'].description or ''),
          'lower_load_cell.Fz names its ISO-MME channel 11TIBILELOTHFOZ0')
    check([u.variable.name for u in md.outputs] == outputs, 'ModelStructure/Outputs lists every output in order')

    # 3. The sled and toe-pan run, in FMPy and directly.
    stop, h = 0.12, 1e-4
    table = signals(stop, h)
    inputs_csv = os.path.join(a.work_dir, 'inputs.csv')
    reference_csv = os.path.join(a.work_dir, 'reference.csv')
    write_csv(inputs_csv, table)
    ref_run = subprocess.run([a.reference, os.path.join(a.source_dir, 'models', 'thorlx_left.urdf'),
                              os.path.join(a.source_dir, 'data', 'channels', 'thorlx_channels.csv'),
                              inputs_csv, reference_csv], capture_output=True, text=True)
    check(ref_run.returncode == 0, 'the direct LegInstance run (fmu_reference) succeeds: ' + ref_run.stderr.strip())
    if ref_run.returncode != 0:
        return
    ref = read_csv(reference_csv)

    started = time.perf_counter()
    result = simulate_fmu(a.fmu, start_time=0.0, stop_time=stop, output_interval=h, input=table, output=outputs)
    seconds = time.perf_counter() - started
    print(f'   simulate_fmu: {len(result)} rows of {len(outputs)} outputs in {seconds:.2f} s '
          f'({(len(result) - 1) / seconds:.0f} communication steps/s)')
    check(len(result) == len(ref['time']) == int(round(stop / h)) + 1, f'{int(round(stop / h)) + 1} rows from both runs')
    if len(result) != len(ref['time']):
        return
    check(np.max(np.abs(result['time'] - ref['time'])) <= 1e-12, 'the same communication points')
    finite = all(np.all(np.isfinite(result[name])) for name in outputs)
    check(finite, f'all {len(outputs)} outputs finite at every communication point')

    worst = 0.0
    for name in [n for n in ref if n != 'time']:
        peak = float(np.max(np.abs(ref[name])))
        diff = float(np.max(np.abs(result[name] - ref[name])))
        rel = diff / peak if peak > 0 else diff
        worst = max(worst, rel)
        print(f'   {name:26s} peak {peak:12.6g}  max |FMU - direct| {diff:.3g} ({rel:.3g} of the peak)')
        check(rel <= 1e-6, f'{name}: FMU equals the direct LegInstance run to 1e-6 of its peak')
    print(f'   largest relative difference FMU vs direct: {worst:.3g}')

    # The run carries physics, so the comparison is not one of zeros: the toe-pan push loads
    # the lower tibia in compression (Fz < 0) by a good part of the push, and the sled's stop
    # puts a forward force on the knee mount.
    fz = result['lower_load_cell.Fz']
    check(np.min(fz) < -0.3 * PUSH_PEAK, f'lower tibia Fz reaches {np.min(fz):.0f} N in compression (push {PUSH_PEAK:.0f} N)')
    check(np.max(np.abs(result['knee_wrench.Fx'])) > 50.0,
          f'the sled stop loads the knee: peak |knee Fx| {np.max(np.abs(result["knee_wrench.Fx"])):.0f} N')
    # The foot load point rides the sled: it ends displaced by about the sled's travel.
    x_end, _ = sled(stop)
    moved = result['foot_load_point.x'][-1] - result['foot_load_point.x'][0]
    check(abs(moved - x_end) < 0.02, f'the ball of the foot moves with the sled ({moved:.4f} m, the sled {x_end:.4f} m)')

    # 4. Bad parameters: fmi2Error with a message naming the cause, never a crash.
    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode('utf-8', 'replace'))

    missing = '/nonexistent/dir/no_such_leg.urdf'
    try:
        simulate_fmu(a.fmu, stop_time=0.001, output_interval=1e-4, start_values={'model_file': missing}, logger=logger)
        raised = None
    except FMICallException as e:
        raised = e
    check(raised is not None and raised.function == 'fmi2ExitInitializationMode' and raised.status == 3,
          f'a missing model file: fmi2ExitInitializationMode returns fmi2Error ({raised})')
    check(any(missing in m for m in messages), 'the log message names the missing file: ' + ' | '.join(messages))

    messages.clear()
    try:
        simulate_fmu(a.fmu, stop_time=0.001, output_interval=1e-4, start_values={'solver': 'euler-forward'},
                     logger=logger)
        raised = None
    except FMICallException as e:
        raised = e
    check(raised is not None and raised.status == 3, 'an unknown solver: fmi2Error')
    check(any('euler-forward' in m and 'rk3' in m for m in messages),
          'the log message names the solver and the choices: ' + ' | '.join(messages))


if __name__ == '__main__':
    main()
    if failures:
        print(f'{len(failures)} check(s) failed:')
        for f in failures:
            print('  ', f)
        sys.exit(1)
    print('all checks passed')
