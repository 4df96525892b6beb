"""The worked example of docs/sweeps.md, run from the repository root:

    python3 docs/examples/ball1_sweep.py [OUT]        (default out/ball1_sweep)

1. Ball 1 at 9 impact speeds x 9 aim positions (81 runs on a LocalCluster of 2
   worker processes): the lower Tibia Index as a surface over speed and position;
   the runs that fail (an aim that misses the pad, a run the energy check refuses)
   are gaps, and listed.
2. Sobol indices of the peak lower tibia Fz over five model parameters (each
   +-20 % about the model file's value), at N = 128 and 2N = 256 (the 2N design
   reuses the N runs), with the convergence check, plotted.

Re-running resumes: runs already in OUT are not repeated.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import thorlx
from thorlx import sensitivity, sweep


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "ball1_sweep")
    img = os.path.join("docs", "img")
    base = thorlx.RunRequest.of("ball1")

    # 1. Speed x position: the lower Tibia Index surface.
    speeds = [float(v) for v in np.linspace(3.0, 7.0, 9)]      # m/s (the test: 5)
    aims = [float(v) for v in np.linspace(70.0, 130.0, 9)]     # mm anterior of the dorsi axis (the test: 102.5)
    grid = sweep.grid({"scenario:impactor.speed_m_s": speeds, "scenario:impactor.aim_offset_mm[0]": aims})
    table = sweep.sweep(base, grid, os.path.join(out, "speed_position"), n_workers=2)
    # Runs that fail are rows with their reason (no contact: the aim misses the ball-of-foot
    # pad; an energy balance the library refuses): shown as gaps, listed here.
    failed = table[table["status"] != "ok"]
    for reason, rows in failed.groupby(failed["error"].str.extract(r"(meets no pad contact|energy balance is off)")[0]):
        print(f"{len(rows)} runs failed: {reason}:",
              ", ".join(f"{r['scenario:impactor.speed_m_s']:.1f} m/s at {r['scenario:impactor.aim_offset_mm[0]']:.1f} mm"
                        for _, r in rows.iterrows()))
    ti = table.pivot(index="scenario:impactor.aim_offset_mm[0]", columns="scenario:impactor.speed_m_s",
                     values="tibia_index_lower")
    fig, ax = plt.subplots(figsize=(7, 5))
    mesh = ax.pcolormesh(ti.columns, ti.index, np.ma.masked_invalid(ti.values), cmap="viridis", shading="nearest")
    ax.plot([5.0], [102.5], "*", color="white", markeredgecolor="black", markersize=14, label="Ball 1 as tested")
    fig.colorbar(mesh, label="lower Tibia Index (CFC 600)")
    ax.set_xlabel("impact speed [m/s]")
    ax.set_ylabel("aim: anterior of the dorsi axis [mm]")
    ax.set_title("Ball 1: lower Tibia Index over speed and position")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "sweep_ball1_tibia_index.png"), dpi=110)
    print(f"Tibia Index {np.nanmin(ti.values):.3f} .. {np.nanmax(ti.values):.3f}; surface in {img}/sweep_ball1_tibia_index.png")

    # 2. Sobol indices of the peak lower tibia Fz (the most negative value: peak compression).
    params = ["ball_of_foot_skin.stiffness", "ball_of_foot_skin.damping", "ankle_dorsi_soft_stop.moment_scale",
              "achilles_cable.force_scale", "achilles_cable.damping"]
    nominal = base.model.parameters_in_file()
    bounds = {"param:" + p: (0.8 * nominal[p]["value"], 1.2 * nominal[p]["value"]) for p in params}
    conv = sensitivity.convergence(base, bounds, "lower_tibia_fz_min_N", 128, os.path.join(out, "sobol"), n_workers=2)
    print(conv.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    sensitivity.plot_indices(conv, os.path.join(img, "sobol_ball1_lower_tibia_fz.png"), criterion="peak lower tibia Fz")


# Dask starts its worker processes by importing this file again: run only as the main program.
if __name__ == "__main__":
    main()
