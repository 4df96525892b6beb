#!/usr/bin/env python3
"""Writes tests/sim/reference_channels/<test>.csv from thorlx-sim output folders.

    python3 scripts/make_reference_channels.py RUNS_DIR

RUNS_DIR holds <test>/channels.csv as `thorlx-sim SCENARIO... --out RUNS_DIR` writes
them. Keeps every 10th sample (1 kHz) with 9 significant digits: small enough for the
repository, dense enough to see any change of the dynamics. The bundled references
were written from runs on Debian's binary Simbody 3.7 with every run stepping to each
output time (solver.dense_output false), before the speed work of issue 11.
"""
import os
import sys

TESTS = ["ball1", "ball2", "ball3", "heel1", "heel2", "achilles1", "achilles2", "achilles3", "skin1", "skin2"]
DECIMATION = 10


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    runs = sys.argv[1]
    out_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "sim", "reference_channels")
    os.makedirs(out_dir, exist_ok=True)
    for test in TESTS:
        src = os.path.join(runs, test, "channels.csv")
        if not os.path.exists(src):
            sys.exit(f"make_reference_channels: {src} not found (run thorlx-sim on the ten tests first)")
        lines = open(src).read().splitlines()
        out = lines[:2]  # codes, units
        for i, row in enumerate(lines[2:]):
            if i % DECIMATION:
                continue
            f = row.split(",")
            out.append(",".join([f[0]] + ["%.9g" % float(x) for x in f[1:]]))
        tmp = os.path.join(out_dir, test + ".csv.tmp")
        with open(tmp, "w") as fh:
            fh.write("\n".join(out) + "\n")
        os.replace(tmp, os.path.join(out_dir, test + ".csv"))
        print(f"{test}: {len(out) - 2} rows")


if __name__ == "__main__":
    main()
