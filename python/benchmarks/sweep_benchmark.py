"""Benchmark, not a test: runs per second of a sweep on this machine.

    PYTHONPATH=build/release/python python3 python/benchmarks/sweep_benchmark.py [RUNS]

Ball 1 at RUNS impact speeds (default 200), three ways: serially in this process
(thorlx.run, the leg alone), then thorlx.sweep on a LocalCluster of 1 and of 2
worker processes. The engine's overhead per run is the sweep's wall time per run
times its workers, less the serial time per run (cluster start-up excluded: it
is timed on its own).
"""
import sys
import tempfile
import time

import numpy as np

import thorlx
from thorlx import sweep


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    base = thorlx.RunRequest.of("ball1")
    design = [{"scenario:impactor.speed_m_s": float(v)} for v in np.linspace(3.0, 7.0, runs)]

    t = time.perf_counter()
    for p in design:
        thorlx.run(sweep.apply(base, p))
    serial = (time.perf_counter() - t) / runs
    print(f"serial, in process: {1 / serial:.1f} runs/s ({1e3 * serial:.1f} ms a run)")

    from distributed import Client, LocalCluster  # noqa: E402

    for workers in (1, 2):
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None)
        client = Client(cluster)
        client.submit(lambda: 0).result()  # workers up
        startup = time.perf_counter() - t0
        with tempfile.TemporaryDirectory() as out:
            t = time.perf_counter()
            df = sweep.sweep(base, design, out, scheduler=client, progress_every=0)
            wall = time.perf_counter() - t
        client.close()
        cluster.close()
        assert (df["status"] == "ok").all()
        overhead = wall * workers / runs - serial
        print(f"sweep, {workers} worker(s): {runs / wall:.1f} runs/s, engine overhead {1e3 * overhead:.1f} ms a run "
              f"(cluster start {startup:.1f} s)")


# Dask starts its worker processes by importing this file again: run only as the main program.
if __name__ == "__main__":
    main()
