#!/usr/bin/env python3
"""Plots for `phri score-recorded`: β̂ distributions (ours beside the authors'), ours-vs-theirs
β̂ scatter, and ROC curves. Usage: plot_scores.py DIR (reads DIR/scores.csv and DIR/roc.csv)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(out):
    rows = list(csv.DictReader(open(f"{out}/scores.csv")))
    features = sorted({r["feature"] for r in rows})

    fig, axes = plt.subplots(2, len(features), figsize=(4.2 * len(features), 6.5), squeeze=False)
    for col, feature in enumerate(features):
        for row, (key, who) in enumerate([("beta_authors", "ours"), ("authors_beta", "authors' logged")]):
            ax = axes[row][col]
            values = {r: [float(x[key]) for x in rows if x["feature"] == feature and x["relevant"] == r] for r in "01"}
            top = np.percentile(values["0"] + values["1"], 97) if values["0"] + values["1"] else 1.0
            bins = np.linspace(0, max(top, 1e-6), 30)
            ax.hist(np.clip(values["0"], 0, top), bins, alpha=0.6, density=True, label=f"irrelevant (n={len(values['0'])})", color="tab:red")
            ax.hist(np.clip(values["1"], 0, top), bins, alpha=0.6, density=True, label=f"relevant (n={len(values['1'])})", color="tab:blue")
            ax.set_title(f"{feature}: β̂ {who}")
            ax.set_xlabel("β̂ (authors' formula), clipped at the 97th percentile")
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/beta_histograms.png", dpi=110)

    fig, ax = plt.subplots(figsize=(5.5, 5))
    for feature, color in zip(features, ["tab:blue", "tab:orange", "tab:green", "tab:red"]):
        ours = np.array([float(r["beta_authors"]) for r in rows if r["feature"] == feature])
        theirs = np.array([float(r["authors_beta"]) for r in rows if r["feature"] == feature])
        keep = (ours > 0) & (theirs > 0)
        ax.loglog(theirs[keep], ours[keep], ".", alpha=0.6, color=color, label=feature)
    lims = ax.get_xlim()
    ax.plot(lims, lims, "k--", lw=0.8, label="equal")
    ax.set_xlabel("authors' logged β̂ (u* from 10 SLSQP iterations)")
    ax.set_ylabel("our β̂ (converged u*)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{out}/beta_scatter.png", dpi=110)

    curves = {}
    for r in csv.DictReader(open(f"{out}/roc.csv")):
        curves.setdefault((r["score"], r["feature"]), []).append((float(r["fpr"]), float(r["tpr"])))
    panels = features + ["all"]
    rename = lambda score: score.replace("posterior P(r=1), ", "P(r=1|β̂): ").replace(", in-sample fit", "")
    roc_panels(curves, panels, [("posterior P(r=1), beta_authors, in-sample fit", "-", None),
                                ("posterior P(r=1), beta_paper, in-sample fit", "--", None),
                                ("authors_beta (theirs, logged)", ":", None)], rename, f"{out}/roc.png")
    # Per-push vs sequential P(r = 1), both from the configured relevance model.
    roc_panels(curves, panels, [("posterior P(r=1), configured model", "-", "per push P(r=1|β̂_t)"),
                                ("sequential P(r=1 | run so far), configured model", "--", "sequential P(r=1|β̂_1..β̂_t)")],
               rename, f"{out}/roc_sequential.png")


def roc_panels(curves, panels, scores, rename, path):
    """One ROC panel per feature; `scores` are (score name in roc.csv, line style, label or None)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 4), squeeze=False)
    for ax, feature in zip(axes[0], panels):
        for score, style, label in scores:
            points = curves.get((score, feature))
            if not points:
                continue
            x, y = zip(*points)
            ax.plot(x, y, style, label=f"{label or rename(score)}, AUC {np.trapz(y, x):.2f}")
        ax.plot([0, 1], [0, 1], color="grey", lw=0.5)
        ax.set_title(feature)
        ax.set_xlabel("false positive rate")
        ax.set_ylabel("true positive rate")
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
