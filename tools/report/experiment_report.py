#!/usr/bin/env python3
"""Statistics, plots and report.md for `phri experiment offline|online` (Bobu et al., CoRL 2018).

Usage: experiment_report.py offline DIR | online DIR | selftest
  offline: reads DIR/samples.csv, trials.csv, summary.json; writes offline_histograms.png,
           offline_means.png and report.md (Figures 3 and 4 of the paper, the repeated-measures
           test of relevance on β̂, ROC AUC, ΔΦ of irrelevant corrections).
  online:  reads DIR/runs.csv, summary.json; writes online_regret.png, online_path.png and
           report.md (Figure 5, the method × relevance repeated-measures ANOVA, post-hoc tests,
           a verdict per hypothesis H1 and H2).
  selftest: checks the ANOVA and Holm code on hand-computed examples (exit 1 on a mismatch).
"""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

COLORS = {"irrelevant": "tab:blue", "relevant": "tab:orange", "fixed": "tab:gray", "adaptive": "tab:orange",
          "sequential": "tab:green", "sequential+suggest": "tab:purple"}
METHOD_ORDER = ["fixed", "adaptive", "sequential", "sequential+suggest", "adaptive+corrected", "sequential+corrected"]
METHOD_TEXT = {"fixed": "fixed (eq. 14)", "adaptive": "adaptive (eq. 13, per-push P(r|β̂))",
               "sequential": "sequential (eq. 13, relevance-filter posterior)",
               "sequential+suggest": "sequential+suggest (accepts the misspecification monitor's feature)",
               "adaptive+corrected": "adaptive+corrected (reference: knows the corrected feature from the start)",
               "sequential+corrected": "sequential+corrected (reference: knows the corrected feature from the start)"}
CORRECTED = {1: "table", 2: "table", 3: "cup", 4: "cup"}  # what the person of each study task corrects
NONINFERIORITY_MARGIN = 0.05  # H1: a method's relevant-task regret may exceed fixed's by at most 5 % of fixed's


def noninferiority(method, fixed, margin):
    """One-sided paired test of H0: mean(method − fixed) >= margin. Returns (t, p); a small p
    means the method is non-inferior to fixed within the margin."""
    d = np.asarray(method, float) - np.asarray(fixed, float) - margin
    r = stats.ttest_1samp(d, 0.0, alternative="less")
    return float(r.statistic), float(r.pvalue)


# ---------------------------------------------------------------- statistics


def rm_anova_1way(y):
    """Within-subject one-way ANOVA. y: subjects × levels. Returns (F, df1, df2, p)."""
    y = np.asarray(y, float)
    n, k = y.shape
    grand = y.mean()
    ss_a = n * ((y.mean(axis=0) - grand) ** 2).sum()
    ss_s = k * ((y.mean(axis=1) - grand) ** 2).sum()
    ss_err = ((y - grand) ** 2).sum() - ss_a - ss_s
    df1, df2 = k - 1, (k - 1) * (n - 1)
    f = (ss_a / df1) / (ss_err / df2) if ss_err > 0 else math.inf
    return f, df1, df2, float(stats.f.sf(f, df1, df2))


def rm_anova_2way(y):
    """Two-factor within-subject ANOVA by sums of squares. y: subjects × a × b.
    Returns {effect: (F, df1, df2, p)} for 'A', 'B' and 'AxB', each tested against its own
    effect × subject error term."""
    y = np.asarray(y, float)
    n, a, b = y.shape
    g = y.mean()
    m_s = y.mean(axis=(1, 2))
    m_a = y.mean(axis=(0, 2))
    m_b = y.mean(axis=(0, 1))
    m_ab = y.mean(axis=0)
    m_sa = y.mean(axis=2)
    m_sb = y.mean(axis=1)
    ss_a = n * b * ((m_a - g) ** 2).sum()
    ss_b = n * a * ((m_b - g) ** 2).sum()
    ss_ab = n * ((m_ab - m_a[:, None] - m_b[None, :] + g) ** 2).sum()
    ss_as = b * ((m_sa - m_s[:, None] - m_a[None, :] + g) ** 2).sum()
    ss_bs = a * ((m_sb - m_s[:, None] - m_b[None, :] + g) ** 2).sum()
    resid = y - m_sa[:, :, None] - m_sb[:, None, :] - m_ab[None] + m_s[:, None, None] + m_a[None, :, None] + m_b[None, None, :] - g
    ss_abs = (resid ** 2).sum()
    out = {}
    for name, ss, df, ss_e, df_e in [("A", ss_a, a - 1, ss_as, (a - 1) * (n - 1)),
                                     ("B", ss_b, b - 1, ss_bs, (b - 1) * (n - 1)),
                                     ("AxB", ss_ab, (a - 1) * (b - 1), ss_abs, (a - 1) * (b - 1) * (n - 1))]:
        f = (ss / df) / (ss_e / df_e) if ss_e > 0 else math.inf
        out[name] = (f, df, df_e, float(stats.f.sf(f, df, df_e)))
    return out


def holm(pvalues):
    """Holm–Bonferroni adjusted p-values, in the input order."""
    order = np.argsort(pvalues)
    m = len(pvalues)
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        adjusted[i] = running
    return adjusted


def ci95(values):
    """Half-width of the 95 % t confidence interval of the mean."""
    values = np.asarray(values, float)
    if len(values) < 2:
        return 0.0
    return float(stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / math.sqrt(len(values)))


def fmt_p(p):
    return f"{p:.2g}" if p >= 1e-4 else f"{p:.1e}"


def selftest():
    ok = True

    def check(name, got, want, tol=1e-4):
        nonlocal ok
        good = abs(got - want) <= tol * max(1.0, abs(want))
        ok &= good
        print(f"{name}: {got:.6g} (expected {want:.6g}) {'ok' if good else 'MISMATCH'}")

    # One factor, 3 subjects: levels (1,2,3) and (2,4,6). SS_A = 6, SS_S = 9, SS_err = 1 → F(1,2) = 12.
    f, df1, df2, _ = rm_anova_1way([[1, 2], [2, 4], [3, 6]])
    check("one-way F", f, 12.0)
    check("one-way df2", df2, 2)
    # Two factors, 3 subjects, cells (a0b0, a0b1, a1b0, a1b1); by hand, each effect's F is
    # n·d̄²/s² of its per-subject contrast d: A [3, 4, 1.5] → 15.2105; B [2, 2, 2.5] → 169;
    # A×B [2, 4, −1] → 1.31579.
    y = np.array([[[1, 2], [3, 6]], [[2, 2], [4, 8]], [[3, 6], [5, 7]]], float)
    r = rm_anova_2way(y)
    check("two-way F(A)", r["A"][0], 15.2105)
    check("two-way F(B)", r["B"][0], 169.0)
    check("two-way F(AxB)", r["AxB"][0], 1.31579)
    check("two-way df", r["AxB"][2], 2)
    # Non-inferiority: differences [0.1, 0.2, 0.3] − margin 1 → mean −0.8, sd 0.1, t = −0.8/(0.1/√3) = −13.8564.
    t_ni, _ = noninferiority([1.1, 2.2, 3.3], [1.0, 2.0, 3.0], 1.0)
    check("non-inferiority t", t_ni, -13.8564)
    adj = holm([0.01, 0.04, 0.03])
    check("holm 1", adj[0], 0.03)
    check("holm 2", adj[1], 0.06)
    check("holm 3", adj[2], 0.06)
    return 0 if ok else 1


# ---------------------------------------------------------------- offline


def offline(out):
    summary = json.load(open(f"{out}/summary.json"))
    rows = [r for r in csv.DictReader(open(f"{out}/samples.csv")) if r["status"] == "converged"]
    trials = list(csv.DictReader(open(f"{out}/trials.csv")))
    features = summary["features"]
    fits = {(f["feature"], f["relevant"]): f for f in summary["fits"]}
    label = {"1": "relevant", "0": "irrelevant"}

    # Figure 3: β̂ spans decades, so the histograms are of log10 β̂, with each χ² density carried
    # over to that axis (p(log10 β̂) = p(β̂) · β̂ · ln 10).
    fig, axes = plt.subplots(1, len(features), figsize=(4.3 * len(features), 3.8), squeeze=False)
    for ax, feature in zip(axes[0], features):
        values = {r: np.array([float(x["beta"]) for x in rows if x["feature"] == feature and x["relevant"] == r]) for r in "01"}
        everything = np.concatenate([values["0"], values["1"]])
        everything = everything[everything > 0]
        lo, hi = (np.log10(np.percentile(everything, [0.5, 99.5])) if len(everything) else (-3.0, 1.0))
        bins = np.linspace(lo, hi, 35)
        grid = np.linspace(lo, hi, 400)
        for r in "01":
            v = values[r][values[r] > 0]
            ax.hist(np.clip(np.log10(v), lo, hi), bins, density=True, alpha=0.5, color=COLORS[label[r]],
                    label=f"{label[r]} (n={len(v)})")
            fit = fits.get((feature, r == "1"))
            if fit:
                beta = 10.0 ** grid
                ax.plot(grid, stats.chi2.pdf(beta, fit["df"], scale=fit["scale"]) * beta * math.log(10), color=COLORS[label[r]],
                        lw=2, label=f"χ²(df {fit['df']:.2f}, scale {fit['scale']:.3g})")
        ax.set_title(f"P(β̂ | r): {feature}")
        ax.set_xlabel(f"log10 β̂ ({summary['variant']} variant)")
        ax.set_ylabel("density")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{out}/offline_histograms.png", dpi=110)

    # Figure 4: mean β̂ and mean |ΔΦ| per condition, per feature.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    width = 0.38
    for ax, key, title in [(axes[0], "beta", "mean β̂"), (axes[1], "delta_phi", "mean |ΔΦ|")]:
        for j, r in enumerate("01"):
            means, errors = [], []
            for feature in features:
                v = [abs(float(x[key])) for x in rows if x["feature"] == feature and x["relevant"] == r]
                means.append(np.mean(v) if v else 0.0)
                errors.append(ci95(v))
            ax.bar(np.arange(len(features)) + (j - 0.5) * width, means, width, yerr=errors, capsize=3,
                   color=COLORS[label[r]], label=label[r])
        ax.set_xticks(np.arange(len(features)))
        ax.set_xticklabels(features)
        ax.set_title(f"{title} (95 % CI)")
        ax.legend()
    fig.tight_layout()
    fig.savefig(f"{out}/offline_means.png", dpi=110)

    # Repeated measures: per participant, the mean β̂ of their relevant and irrelevant samples.
    participants = sorted({int(x["participant"]) for x in rows})
    cells = []
    for p in participants:
        cell = []
        for r in "10":
            v = [float(x["beta"]) for x in rows if int(x["participant"]) == p and x["relevant"] == r]
            cell.append(np.mean(v) if v else np.nan)
        cells.append(cell)
    cells = np.array([c for c in cells if not np.isnan(c).any()])
    rm = rm_anova_1way(cells) if len(cells) >= 2 else (math.nan, 1, 0, math.nan)
    beta_r = np.array([float(x["beta"]) for x in rows if x["relevant"] == "1"])
    beta_i = np.array([float(x["beta"]) for x in rows if x["relevant"] == "0"])
    pooled = stats.f_oneway(beta_r, beta_i) if len(beta_r) > 1 and len(beta_i) > 1 else None
    log_rm = rm_anova_1way(np.log(np.maximum(cells, 1e-12))) if len(cells) >= 2 else (math.nan, 1, 0, math.nan)

    md = [f"# Offline β̂ experiment (simulated people)\n",
          f"{summary['participants']} simulated participants × {len(features)} corrected features × "
          f"{summary['trials']} trials on `{summary['task']}`, seed {summary['seed']}: "
          f"{summary['trials_detected']} of {summary['trials_run']} corrections detected by the torque monitor, "
          f"{summary['samples']} (push, hypothesis space, known feature) samples, {len(rows)} with a converged u*_H. "
          f"β̂ variant: `{summary['variant']}`. Wall time {summary['wall_time_s']:.1f} s.\n",
          "Files: `samples.csv` (every sample), `trials.csv` (every correction), `participants.csv`, "
          "`relevance.yaml` (the fitted P(β̂ | r)), `summary.json`.\n",
          "## β̂ by relevance (paper: Figure 3 and Figure 4a)\n",
          "![histograms](offline_histograms.png)\n", "![means](offline_means.png)\n",
          "| feature | mean β̂ relevant (n) | mean β̂ irrelevant (n) | median relevant | median irrelevant | mean \\|ΔΦ\\| relevant | mean \\|ΔΦ\\| irrelevant |",
          "|---|---|---|---|---|---|---|"]
    for feature in features + ["all"]:
        sel = lambda r: [x for x in rows if x["relevant"] == r and (feature == "all" or x["feature"] == feature)]  # noqa: E731
        b = {r: [float(x["beta"]) for x in sel(r)] for r in "01"}
        d = {r: [abs(float(x["delta_phi"])) for x in sel(r)] for r in "01"}
        md.append(f"| {feature} | {np.mean(b['1']):.3f} ({len(b['1'])}) | {np.mean(b['0']):.3f} ({len(b['0'])}) | "
                  f"{np.median(b['1']):.3f} | {np.median(b['0']):.3f} | {np.mean(d['1']):.4f} | {np.mean(d['0']):.4f} |")
    md += ["", "## Repeated-measures test of relevance on β̂ (paper: F(1,521) = 9.9, p = 0.0017)\n",
           f"- Within-subject ANOVA on each participant's mean β̂ of relevant and of irrelevant samples: "
           f"**F({rm[1]},{rm[2]}) = {rm[0]:.2f}, p = {fmt_p(rm[3])}** ({len(cells)} participants).",
           f"- The same on log β̂ means (β̂ is heavy-tailed): F({log_rm[1]},{log_rm[2]}) = {log_rm[0]:.2f}, p = {fmt_p(log_rm[3])}."]
    if pooled is not None:
        md.append(f"- Every sample as its own observation (one-way ANOVA, the degrees of freedom the paper's F(1,521) "
                  f"suggests): F(1,{len(beta_r) + len(beta_i) - 2}) = {pooled.statistic:.2f}, p = {fmt_p(pooled.pvalue)}.")
    md += ["", "## P(β̂ | r): χ² fits (maximum likelihood, loc 0)\n",
           "| feature | r | df | scale | samples | KS statistic |", "|---|---|---|---|---|---|"]
    for f in summary["fits"]:
        md.append(f"| {f['feature']} | {int(f['relevant'])} | {f['df']:.4g} | {f['scale']:.4g} | {f['samples']} | {f['ks']:.3f} |")
    md += ["", "## Relevance detection: ROC AUC\n",
           "P(r = 1 | β̂) from the fits above, evaluated on the same samples (in sample, optimistic).\n",
           "| feature | AUC of β̂ | AUC of P(r=1\\|β̂) | samples |", "|---|---|---|---|"]
    for feature, a in summary["auc"].items():
        fmt_auc = lambda v: "–" if v is None else f"{v:.3f}"  # noqa: E731
        md.append(f"| {feature} | {fmt_auc(a['beta'])} | {fmt_auc(a['p_relevant'])} | {a['samples']} |")
    d_irr = [abs(float(x["delta_phi"])) for x in rows if x["relevant"] == "0"]
    d_rel = [abs(float(x["delta_phi"])) for x in rows if x["relevant"] == "1"]
    share = np.mean([v > 0.1 * np.median(d_rel) for v in d_irr]) if d_irr and d_rel else math.nan
    md += ["", "## ΔΦ of irrelevant corrections (paper: Figure 4b, H2)\n",
           f"Mean |ΔΦ| of irrelevant samples {np.mean(d_irr):.4f} against {np.mean(d_rel):.4f} for relevant ones "
           f"(ratio {np.mean(d_irr) / np.mean(d_rel):.2f}); {share * 100:.0f} % of irrelevant samples change their feature by more "
           f"than a tenth of the median relevant change. A learner that trusts every push (eq. 14) would move θ̂ by "
           f"α·ΔΦ on each of them.", ""]
    detected = {}
    for t in trials:
        detected.setdefault(t["corrected"], []).append(t["detected"] == "1")
    md.append("Corrections detected per feature: " + ", ".join(f"{k} {sum(v)}/{len(v)}" for k, v in detected.items()) + ".\n")
    open(f"{out}/report.md", "w").write("\n".join(md))


# ---------------------------------------------------------------- online


def online(out):
    summary = json.load(open(f"{out}/summary.json"))
    runs = list(csv.DictReader(open(f"{out}/runs.csv")))
    tasks = sorted({int(r["task"]) for r in runs})
    present = {r["method"] for r in runs}
    methods = [m for m in METHOD_ORDER if m in present] + sorted(present - set(METHOD_ORDER))
    participants = sorted({int(r["participant"]) for r in runs})

    def values(metric, task, method):
        """Per participant: the mean over trials of `metric` in one task and method."""
        out_values = []
        for p in participants:
            v = [float(r[metric]) for r in runs if int(r["participant"]) == p and int(r["task"]) == task and r["method"] == method]
            if v:
                out_values.append(np.mean(v))
        return np.array(out_values)

    plots = {"regret_features": ("online_regret.png", "regret |Φ(ξ_θ*) − Φ(ξ_actual)| (table + cup)"),
             "path_length": ("online_path.png", "θ̂ path length through weight space")}
    for metric, (name, title) in plots.items():
        fig, ax = plt.subplots(figsize=(1.8 * len(tasks) + 2, 3.8))
        width = 0.8 / len(methods)
        for j, method in enumerate(methods):
            means = [values(metric, t, method).mean() for t in tasks]
            errors = [ci95(values(metric, t, method)) for t in tasks]
            ax.bar(np.arange(len(tasks)) + (j - (len(methods) - 1) / 2) * width, means, width, yerr=errors, capsize=3,
                   color=COLORS.get(method, "tab:purple"), label=method)
        ax.set_xticks(np.arange(len(tasks)))
        ax.set_xticklabels([f"task {t}\n({'relevant' if t in (1, 3) else 'irrelevant'})" for t in tasks])
        ax.set_title(f"{title}, mean over participants (95 % CI)", fontsize=9)
        ax.legend(loc="upper left")
        fig.tight_layout()
        fig.savefig(f"{out}/{name}", dpi=110)

    md = [f"# Online study analogue (simulated people)\n",
          f"{len(participants)} simulated participants × tasks {tasks} × methods {{{', '.join(METHOD_TEXT.get(m, m) for m in methods)}}} "
          f"× {summary['trials']} trials = {len(runs)} runs on `{summary['task']}`, seed {summary['seed']}; "
          f"relevance model `{summary['relevance']}` ({summary['variant']} β̂). Wall time {summary['wall_time_s']:.1f} s, "
          f"of which {summary['planning_wall_time_s']:.1f} s in the planner. Relevance filter: prior "
          f"{summary.get('relevance_prior', 'n/a')}, switch probability {summary.get('switch_probability', 'n/a')} "
          f"(it runs for every method; only `sequential` learns from it).\n",
          "Files: `runs.csv` (every run), `theta_path.csv` (every θ̂ step), `participants.csv`, `summary.json`.\n",
          "![regret](online_regret.png)\n", "![path](online_path.png)\n",
          "## Per task and method (means over runs)\n",
          "| task | method | regret (table + cup) | regret (corrected feature) | regret (cost θ*ᵀΔΦ) | θ̂ path length | final θ̂ | interactions | interaction time s | mean P(r=1\\|β̂) | mean posterior | posterior from push 2 | reached goal | arm e-stopped |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for t in tasks:
        for m in methods:
            sel = [r for r in runs if int(r["task"]) == t and r["method"] == m]
            mean = lambda k: np.mean([float(r[k]) for r in sel])  # noqa: E731
            nanmean = lambda k: (np.nanmean(v) if np.isfinite(v := np.array([float(r.get(k) or "nan") for r in sel])).any()  # noqa: E731
                                 else math.nan)
            md.append(f"| {t} | {m} | {mean('regret_features'):.3f} | {mean('regret_corrected'):.3f} | {mean('regret_cost'):.3f} | {mean('path_length'):.3f} | "
                      f"{mean('theta_final'):+.3f} | {mean('interactions'):.2f} | {mean('interaction_time'):.2f} | "
                      f"{mean('mean_p_relevant'):.3f} | {nanmean('mean_p_sequential'):.3f} | {nanmean('mean_p_sequential_later'):.3f} | "
                      f"{sum(r['reached_goal'] == '1' for r in sel)}/{len(sel)} | {sum(r.get('arm_stopped') == '1' for r in sel)}/{len(sel)} |")

    verdicts = []
    have_both = any(t in (1, 3) for t in tasks) and any(t in (2, 4) for t in tasks)
    for metric, title in [("regret_features", "regret in feature space"),
                          ("regret_corrected", "regret in the corrected feature only"), ("regret_cost", "cost regret θ*ᵀΦ"),
                          ("path_length", "θ̂ path length")]:
        md += ["", f"## {title}: repeated-measures ANOVA, method × relevance\n"]
        if not have_both or len(participants) < 2:
            md.append("Needs relevant and irrelevant tasks and at least two participants.")
            continue
        # Cell = a participant's mean over the trials and the two tasks of one relevance level.
        y = np.zeros((len(participants), len(methods), 2))
        for i, p in enumerate(participants):
            for a, m in enumerate(methods):
                for b, rel in enumerate(["1", "0"]):
                    y[i, a, b] = np.mean([float(r[metric]) for r in runs
                                          if int(r["participant"]) == p and r["method"] == m and r["relevant"] == rel])
        if len(methods) < 2:
            md.append("Needs at least two methods.")
            continue
        res = rm_anova_2way(y)
        for key, name in [("A", "method"), ("B", "relevance"), ("AxB", "method × relevance")]:
            f, d1, d2, p = res[key]
            md.append(f"- {name}: F({d1},{d2}) = {f:.2f}, p = {fmt_p(p)}")
        pairs = [(a, c) for a in range(len(methods)) for c in range(a + 1, len(methods))]
        cells = [(a, c, b) for b in range(2) for a, c in pairs]
        tests = [stats.ttest_rel(y[:, a, b], y[:, c, b]) for a, c, b in cells]
        adjusted = holm([t.pvalue for t in tests])
        p_holm = {}
        md.append(f"\nPost hoc, paired t-tests of every pair of methods within each relevance level, Holm-corrected "
                  f"over all {len(cells)}:\n")
        for (a, c, b), t, adj in zip(cells, tests, adjusted):
            rel = ["relevant", "irrelevant"][b]
            p_holm[(methods[a], methods[c], b)] = adj
            md.append(f"- {rel}, {methods[a]} vs {methods[c]}: {y[:, a, b].mean():.3f} vs {y[:, c, b].mean():.3f}; "
                      f"t({len(participants) - 1}) = {t.statistic:.2f}, p_Holm = {fmt_p(adj)}")
        if metric == "regret_features" and "fixed" in methods:
            f_i = methods.index("fixed")
            rel_f, irr_f = y[:, f_i, 0].mean(), y[:, f_i, 1].mean()
            margin = NONINFERIORITY_MARGIN * rel_f
            for m in methods:
                if m == "fixed":
                    continue
                j = methods.index(m)
                rel_m, irr_m = y[:, j, 0].mean(), y[:, j, 1].mean()
                # H1 as non-inferiority: one-sided paired test that m's relevant regret is below fixed's + margin.
                t_ni, p_ni = noninferiority(y[:, j, 0], y[:, f_i, 0], margin)
                h1 = p_ni < 0.05
                verdicts.append(f"- **H1, {m}** (relevant corrections: not inferior to fixed, margin 5 % of fixed's regret = "
                                f"{margin:.3f}): {'supported' if h1 else 'not supported'} — {m} {rel_m:.3f} vs fixed {rel_f:.3f} "
                                f"mean regret ({rel_m / rel_f:.3f}×); one-sided paired test of {m} − fixed < margin: "
                                f"t({len(participants) - 1}) = {t_ni:.2f}, p = {fmt_p(p_ni)}.")
                adj = p_holm[("fixed", m, 1)] if ("fixed", m, 1) in p_holm else p_holm[(m, "fixed", 1)]
                h2 = irr_m < irr_f and adj < 0.05
                verdicts.append(f"- **H2, {m}** (irrelevant corrections: less unintended learning than fixed): "
                                f"{'supported' if h2 else 'not supported'} — {m} {irr_m:.3f} vs fixed {irr_f:.3f} mean regret "
                                f"({irr_m / irr_f:.3f}×), p_Holm = {fmt_p(adj)}.")
    if verdicts:
        md += ["", "## Hypotheses of the paper's online study (judged on regret in feature space)\n"] + verdicts
    if runs and "first_alarm_push" in runs[0]:
        md += ["", "## Misspecification alarm (the monitor runs for every method; only sequential+suggest accepts)\n",
               "| task | method | runs | alarm raised | alarm within 3 pushes | right feature named (of alarms) | accepted |",
               "|---|---|---|---|---|---|---|"]
        for t in tasks:
            for m in methods:
                sel = [r for r in runs if int(r["task"]) == t and r["method"] == m]
                alarms = [r for r in sel if int(r["first_alarm_push"]) > 0]
                early = [r for r in alarms if int(r["first_alarm_push"]) <= 3]
                right = [r for r in alarms if r["suggestion"] == CORRECTED.get(t)]
                accepted = [r for r in sel if r.get("accepted") not in ("", "none", None)]
                md.append(f"| {t} | {m} | {len(sel)} | {len(alarms)} | {len(early)} | {len(right)}/{len(alarms)} | {len(accepted)} |")
    md.append("")
    open(f"{out}/report.md", "w").write("\n".join(md))


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "selftest":
        sys.exit(selftest())
    if len(sys.argv) != 3 or sys.argv[1] not in ("offline", "online"):
        sys.exit(__doc__)
    (offline if sys.argv[1] == "offline" else online)(sys.argv[2])
