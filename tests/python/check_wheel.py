"""The installed wheel on its own (tests/python/wheel_test.cmake runs this under env -i).

Usage: check_wheel.py WHEEL THORLX_SIM SCRATCH_DIR

Checks that the wheel holds the package, libthorlx, the Release Simbody, the bundled data
and plugins, and no development files; that every binary in it finds its libraries by
$ORIGIN only; that, imported from outside the repository, its libraries load from the
installed package; and that each bundled scenario runs equal bit for bit to thorlx-sim.
"""
import csv
import os
import subprocess
import sys
import zipfile

wheel, sim, scratch = sys.argv[1:4]
os.chdir(scratch)
problems = []

names = zipfile.ZipFile(wheel).namelist()
for wanted in ("thorlx/__init__.py", "thorlx/sweep.py", "thorlx/lib/libSimTKsimbody.so.3.7",
               "thorlx/lib/libSimTKmath.so.3.7", "thorlx/lib/libSimTKcommon.so.3.7",
               "thorlx/share/thorlx/models/thorlx_left.urdf", "thorlx/share/thorlx/data/scenarios/ball1.json"):
    if wanted not in names:
        problems.append(f"the wheel lacks {wanted}")
for n in names:
    if n.startswith("thorlx/include/") or "/cmake/" in n or "/pkgconfig/" in n:
        problems.append(f"the wheel holds a development file: {n}")
if not any(n.startswith("thorlx/_core") and n.endswith(".so") for n in names):
    problems.append("the wheel lacks the module thorlx._core")
if not any(n.startswith("thorlx/lib/thorlx/effect_plugins/") for n in names):
    problems.append("the wheel lacks the effect plugins (thorlx/lib/thorlx/effect_plugins/)")

import thorlx  # noqa: E402 - from the venv: the scratch folder is not the repository

package = os.path.dirname(os.path.realpath(thorlx.__file__))
if "site-packages" not in package:
    problems.append(f"thorlx imported from {package}, not from the venv")

for root, _, files in os.walk(package):
    for f in files:
        path = os.path.join(root, f)
        with open(path, "rb") as fh:
            if fh.read(4) != b"\x7fELF":
                continue
        dyn = subprocess.run(["readelf", "-d", path], capture_output=True, text=True, check=True).stdout
        for line in dyn.splitlines():
            if "(RUNPATH)" in line or "(RPATH)" in line:
                for entry in line.split("[", 1)[1].rstrip("]").split(":"):
                    if not entry.startswith("$ORIGIN"):
                        problems.append(f"{os.path.relpath(path, package)}: RUNPATH entry {entry} is not relative")

results = {name: thorlx.run(name) for name in ("ball1", "heel1", "achilles1", "skin1")}
with open("/proc/self/maps") as f:
    mapped = {line.split()[-1] for line in f if ".so" in line}
for lib in ("libthorlx.so", "libSimTKsimbody.so", "libSimTKmath.so", "libSimTKcommon.so"):
    where = [m for m in mapped if os.path.basename(m).startswith(lib)]
    if not where or not all(os.path.realpath(m).startswith(package + os.sep) for m in where):
        problems.append(f"{lib} is loaded from {where or 'nowhere'}, not from {package}")

for name, r in results.items():
    out = os.path.join(scratch, "sim-" + name)
    subprocess.run([sim, name, "--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "channels.csv"), newline="") as f:
        rows = list(csv.reader(f))
    values = [[float(x) for x in row[1:]] for row in rows[2:]]
    if not r.completed or r.codes != rows[0][1:] or r.values.T.tolist() != values:
        problems.append(f"{name}: the wheel's run differs from thorlx-sim's")

for p in problems:
    print("check_wheel:", p)
print(f"check_wheel: {len(names)} files in the wheel, {len(results)} runs equal to thorlx-sim, "
      f"{len(problems)} problems")
sys.exit(1 if problems else 0)
