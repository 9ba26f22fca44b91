#!/usr/bin/env python3
"""Plots of simulated against real people (`phri calibrate-people --report`, `phri experiment
offline --compare-with`).

Usage: people_report.py DIR
  For every DIR/*/distributions.csv (and DIR/distributions.csv) writes comparison.png beside it:
  empirical CDFs of real (black) and simulated (orange) values of each quantity, per feature and
  relevance, titled with the two-sample KS statistic D.
"""
import csv
import glob
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

QUANTITIES = ["rho", "u_h_norm", "beta_authors", "beta_paper", "pushes_per_task", "gap"]
LOG_AXES = {"beta_authors", "beta_paper"}


def plot(path):
    values = defaultdict(lambda: {"real": [], "simulated": []})
    for row in csv.DictReader(open(path)):
        values[(row["quantity"], row["feature"], row["relevance"])][row["source"]].append(float(row["value"]))
    keys = sorted((k for k in values if values[k]["real"] and values[k]["simulated"]),
                  key=lambda k: (QUANTITIES.index(k[0]) if k[0] in QUANTITIES else 99, k[1], k[2]))
    if not keys:
        return
    cols = 4
    rows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 2.8 * rows), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        for source, color in (("real", "black"), ("simulated", "tab:orange")):
            v = np.sort(values[key][source])
            if key[0] in LOG_AXES:
                v = np.maximum(v, 1e-6)
            ax.step(v, np.arange(1, len(v) + 1) / len(v), where="post", color=color, label=f"{source} (n={len(v)})")
        d = stats.ks_2samp(values[key]["real"], values[key]["simulated"]).statistic
        ax.set_title(f"{key[0]} · {key[1]} · {key[2]}  D={d:.2f}", fontsize=9)
        if key[0] in LOG_AXES:
            ax.set_xscale("log")
        ax.legend(fontsize=7, loc="lower right")
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(os.path.dirname(path), "comparison.png"), dpi=80)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    paths = sorted(glob.glob(os.path.join(sys.argv[1], "distributions.csv")) +
                   glob.glob(os.path.join(sys.argv[1], "*", "distributions.csv")))
    if not paths:
        sys.exit(f"people_report.py: no distributions.csv under {sys.argv[1]}")
    for path in paths:
        plot(path)


if __name__ == "__main__":
    main()
