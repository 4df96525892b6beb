"""Sobol' sensitivity indices of one criterion of the THOR-LX model, with SALib.

Which of the uncertain inputs (model parameters, impact conditions) moves a
criterion such as ``tibia_index_lower`` or ``lower_tibia_fz_min_N``, and how
much? Variance-based (Sobol') indices answer it without assuming the model is
linear:

- ``S1`` (first order): the share of the criterion's variance that the factor
  explains alone. Fixing the factor at its true value would remove that share.
- ``ST`` (total): the share that involves the factor at all, alone or through
  interactions with others. A factor with ST close to 0 can be fixed anywhere
  in its range without changing the criterion: a candidate to leave out of a
  calibration. ``ST - S1`` large means the factor acts through interactions.

``*_conf`` is the half-width of the bootstrap confidence interval (95 % by
default). Indices whose interval is wider than the index itself are not yet
resolved: run more samples (``convergence`` shows whether N was enough).

Cost: Saltelli's scheme needs N (D + 2) runs for D factors (N (2D + 2) with
second-order indices, off by default here as they double the cost and are
rarely needed to rank factors); N a power of 2 (Sobol' points, see
``thorlx.sweep.sobol``). With 6 factors and N = 256 that is 2048 runs.
The runs go through ``thorlx.sweep.sweep``: resumable, failures as rows.
Every sample is needed: a failed run stops the analysis with a message; resume
the sweep (failed runs are retried) or narrow the bounds around the failures.

Files: ``out/results.csv`` etc. (the sweep), ``out/sobol_indices.csv``;
``convergence`` writes ``out/N<n>/``, ``out/N<2n>/`` and ``out/convergence.csv``.
"""
from __future__ import annotations

import os
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from . import sweep as _sweep

INDICES_CSV = "sobol_indices.csv"
CONVERGENCE_CSV = "convergence.csv"


def problem(bounds: Mapping[str, Sequence[float]]) -> dict:
    """SALib's problem dict for factor bounds (factor order = the order of ``bounds``)."""
    names, lo, hi = _sweep._bounds(bounds)
    return {"num_vars": len(names), "names": names, "bounds": [[a, z] for a, z in zip(lo, hi)]}


def saltelli_design(bounds: Mapping[str, Sequence[float]], n: int, seed: int = 0,
                    calc_second_order: bool = False) -> list[dict[str, float]]:
    """SALib's Saltelli design on scrambled Sobol' points: N (D + 2) points (N (2D + 2) with
    second order), in the order ``SALib.analyze.sobol`` expects them.

    With the same seed, the design at 2N begins with the design at N (the Sobol' sequence is
    extended, not redrawn, and each block of D + 2 rows comes from one base point): so a 2N
    study can reuse the N study's runs (``convergence`` does)."""
    from SALib.sample import sobol as salib_sample

    if not _sweep.is_power_of_two(n):
        raise ValueError(f"Sobol indices: N = {n} is not a power of 2; Saltelli's design is built on "
                         f"Sobol' points, balanced only at N = 2^m (e.g. {_sweep._near_powers(n)})")
    prob = problem(bounds)
    x = salib_sample.sample(prob, int(n), calc_second_order=calc_second_order, scramble=True, seed=int(seed))
    return _sweep._points(prob["names"], x)


def indices_from_table(df: pd.DataFrame, bounds: Mapping[str, Sequence[float]], criterion: str, *,
                       seed: int = 0, calc_second_order: bool = False, num_resamples: int = 100,
                       conf_level: float = 0.95) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """S1, S1_conf, ST, ST_conf per factor from a finished Saltelli sweep's table (rows in
    design order); also the S2 table (pairs) with ``calc_second_order``, else None."""
    from SALib.analyze import sobol as salib_analyze

    if criterion not in df.columns:
        known = [c for c in df.columns if c not in _sweep._FIXED and not str(c).startswith((_sweep.PARAM, _sweep.SCENARIO))]
        raise ValueError(f"criterion {criterion!r}: not in the results; the criteria are: {', '.join(known) or 'none'}")
    y = df[criterion].to_numpy(dtype=float)
    bad = ~np.isfinite(y)
    if bad.any():
        n_failed = int((df["status"] != "ok").sum())
        raise ValueError(f"criterion {criterion!r}: {int(bad.sum())} of {len(y)} runs have no value "
                         f"({n_failed} runs failed); Sobol indices need every sample: resume the sweep "
                         f"(failed runs are retried) or narrow the bounds; see the sweep's results.csv")
    if np.ptp(y) == 0:
        raise ValueError(f"criterion {criterion!r} is {y[0]} in every run: no variance to apportion "
                         f"(do the factors reach the model? check the parameter paths)")
    prob = problem(bounds)
    # SALib takes a seed of 0 as "no seed" (its bootstrap would differ from call to call), hence + 1.
    si = salib_analyze.analyze(prob, y, calc_second_order=calc_second_order, num_resamples=num_resamples,
                               conf_level=conf_level, seed=int(seed) + 1)
    first = pd.DataFrame({"factor": prob["names"], "S1": si["S1"], "S1_conf": si["S1_conf"],
                          "ST": si["ST"], "ST_conf": si["ST_conf"]})
    second = None
    if calc_second_order:
        pairs = []
        names = prob["names"]
        for i in range(len(names)):
            for j in range(i + 1, len(names)):
                pairs.append({"factor_i": names[i], "factor_j": names[j],
                              "S2": si["S2"][i, j], "S2_conf": si["S2_conf"][i, j]})
        second = pd.DataFrame(pairs)
    return first, second


def sobol_indices(base, bounds: Mapping[str, Sequence[float]], criterion: str, n: int, out, seed: int = 0, *,
                  calc_second_order: bool = False, num_resamples: int = 100, conf_level: float = 0.95,
                  **sweep_kwargs) -> pd.DataFrame:
    """Sobol' indices of ``criterion`` (a column of ``Result.criteria()``) over the factors of
    ``bounds`` (``thorlx.sweep`` factor names -> (lo, hi)), from N (D + 2) runs of ``base``.

    Returns one row per factor: factor, S1, S1_conf, ST, ST_conf (``.attrs``: criterion, N,
    runs); also written to ``out/sobol_indices.csv`` (and the pairs' S2 to
    ``out/sobol_s2.csv`` with ``calc_second_order``). ``sweep_kwargs`` go to
    ``thorlx.sweep.sweep`` (scheduler, n_workers, runner, reuse_from ...)."""
    design = saltelli_design(bounds, n, seed, calc_second_order)
    out = os.path.abspath(os.fspath(out))
    df = _sweep.sweep(base, design, out, **sweep_kwargs)
    first, second = indices_from_table(df, bounds, criterion, seed=seed, calc_second_order=calc_second_order,
                                       num_resamples=num_resamples, conf_level=conf_level)
    first.attrs.update(criterion=criterion, N=int(n), runs=len(design))
    first.to_csv(os.path.join(out, INDICES_CSV), index=False)
    if second is not None:
        second.to_csv(os.path.join(out, "sobol_s2.csv"), index=False)
    return first


def convergence(base, bounds: Mapping[str, Sequence[float]], criterion: str, n: int, out, seed: int = 0,
                **kwargs) -> pd.DataFrame:
    """Indices at N and at 2N side by side, and how much they moved: is N enough?

    Runs ``out/N<n>`` then ``out/N<2n>``. The 2N design begins with the N design (same seed;
    see ``saltelli_design``), so the 2N study takes the N study's runs as done and runs only
    the N (D + 2) new ones. Rule of thumb: N is enough when every |change| is well inside the
    confidence intervals and the ranking of the factors by ST does not change.

    Returns one row per factor: factor, S1_N, S1_conf_N, ST_N, ST_conf_N, the same with
    suffix _2N, dS1 = |S1_2N - S1_N|, dST = |ST_2N - ST_N| (``.attrs``: criterion, N);
    also written to ``out/convergence.csv``. ``kwargs`` go to ``sobol_indices``."""
    out = os.path.abspath(os.fspath(out))
    dir_n = os.path.join(out, f"N{int(n)}")
    dir_2n = os.path.join(out, f"N{2 * int(n)}")
    at_n = sobol_indices(base, bounds, criterion, n, dir_n, seed, **kwargs)
    reuse = list(kwargs.pop("reuse_from", ())) + [dir_n]
    at_2n = sobol_indices(base, bounds, criterion, 2 * n, dir_2n, seed, reuse_from=reuse, **kwargs)
    df = at_n.merge(at_2n, on="factor", suffixes=("_N", "_2N"))
    df["dS1"] = (df["S1_2N"] - df["S1_N"]).abs()
    df["dST"] = (df["ST_2N"] - df["ST_N"]).abs()
    df.attrs.update(criterion=criterion, N=int(n))
    df.to_csv(os.path.join(out, CONVERGENCE_CSV), index=False)
    return df


def plot_indices(df: pd.DataFrame, path, criterion: str | None = None, n: int | None = None) -> str:
    """Bar plot (PNG) of S1 and ST per factor with their confidence intervals, at N and 2N for a
    ``convergence`` table (or the one set of a ``sobol_indices`` table). Returns the path.

    Drawn on a bare Agg canvas, not through pyplot: no window, and the backend of a notebook or
    application that calls this is left alone."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    criterion = criterion or df.attrs.get("criterion", "the criterion")
    n = n or df.attrs.get("N")
    if "S1_N" in df.columns:
        sets = [("_N", f"N = {n}" if n else "N"), ("_2N", f"N = {2 * n}" if n else "2N")]
    else:
        sets = [("", f"N = {n}" if n else "")]
    factors = list(df["factor"])
    x = np.arange(len(factors))
    width = 0.8 / len(sets)

    fig = Figure(figsize=(max(6.0, 3.0 + 1.4 * len(factors)), 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    for ax, (index, title) in zip(axes, (("S1", "first order S1"), ("ST", "total ST"))):
        for j, (suffix, label) in enumerate(sets):
            ax.bar(x + (j - (len(sets) - 1) / 2) * width, df[index + suffix], width,
                   yerr=df[index + "_conf" + suffix], capsize=3, label=label or None)
        ax.set_xticks(x, factors, rotation=30, ha="right", fontsize=8)
        ax.set_title(title)
        ax.axhline(0.0, color="black", linewidth=0.6)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel(f"Sobol' index of {criterion}")
    if any(label for _, label in sets):
        axes[0].legend(title="bars: index, whiskers: conf. interval", fontsize=8, title_fontsize=8)
    path = os.fspath(path)
    fig.savefig(path, dpi=120)
    return path
