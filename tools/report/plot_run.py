#!/usr/bin/env python3
"""PNGs of one recorded run from the series `phri plot-run` writes (DIR/run.json).

Usage: plot_run.py RUN_JSON OUT_DIR
Writes theta.png (θ̂ over time, pushes marked), pushes.png (β̂ and P(r = 1 | β̂) per push, and the
share ρ of each push every known and candidate feature explains, with the misspecification verdict),
path.png (the feature frame's path planned and executed, top and side views, with the scene)
and torque.png (the torque monitor's signal per joint with its thresholds).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.grid": True, "grid.alpha": 0.3})
TIME = "time since the run's first ARM_STATUS (s, the arm's clock)"
COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
PUSH = "tab:red"


def feature_colors(run):
    names = []
    for state in run["theta"]:
        names += [n for n in state["features"] if n not in names]
    for estimate in run["estimates"]:
        names += [n for n in estimate["features"] if n not in names]
    return {n: COLORS[i % len(COLORS)] for i, n in enumerate(names)}


def mark_pushes(ax, run, label=True):
    for k, push in enumerate(run["pushes"]):
        ax.axvspan(push["start"], max(push["end"], push["start"] + 0.05), color=PUSH, alpha=0.15, lw=0,
                   label="push (INTERACTION start–end)" if k == 0 and label else None)


def push_numbers(run):
    """Push number (1-based, in time order) by interaction seq."""
    return {p["seq"]: k + 1 for k, p in enumerate(run["pushes"])}


def plot_theta(run, path, colors):
    fig, ax = plt.subplots(figsize=(10, 4.8))
    mark_pushes(ax, run)
    end = run["duration"]
    for name, color in colors.items():
        t, v = [], []
        for state in run["theta"]:
            if name in state["features"]:
                t.append(state["t"])
                v.append(state["theta"][state["features"].index(name)])
        if t:
            ax.step(t + [max(end, t[-1])], v + [v[-1]], where="post", color=color, lw=2.2,
                    label=r"$\hat{\theta}_{\mathrm{%s}}$" % name)
            ax.plot(t, v, "o", color=color, ms=4)
    numbers = push_numbers(run)
    top = ax.get_ylim()[1]
    for p in run["pushes"]:
        ax.annotate(f"push {numbers[p['seq']]}", (p["start"], top), xytext=(2, -12), textcoords="offset points",
                    color=PUSH, fontsize=9)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlim(0, end)
    ax.set_xlabel(TIME)
    ax.set_ylabel(r"$\hat{\theta}$ (feature weight, unitless)")
    ax.set_title(r"Learned weights $\hat{\theta}$ over the run (THETA messages; shaded: pushes)")
    if not run["theta"]:
        ax.text(0.5, 0.5, "no THETA messages in this log", transform=ax.transAxes, ha="center")
    ax.legend(loc="best", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_pushes(run, path, colors):
    estimates = run["estimates"]
    fig, (ax_b, ax_p, ax_r) = plt.subplots(3, 1, figsize=(10, 10), sharex=True, height_ratios=[1, 1, 1.1])
    numbers = push_numbers(run)
    names = [n for n in colors if any(n in e["features"] for e in estimates)]
    width = 0.8 / max(1, len(names))
    x = np.arange(len(estimates))
    betas = [e["features"][n]["beta"] for e in estimates for n in names if n in e["features"]]
    positive = [b for b in betas if b > 0]
    log_scale = bool(positive) and max(positive) / min(positive) > 50
    for i, name in enumerate(names):
        offset = (i - (len(names) - 1) / 2) * width
        for j, e in enumerate(estimates):
            f = e["features"].get(name)
            if f is None:
                continue
            converged = f["status"] == "converged"
            ax_b.bar(x[j] + offset, f["beta"] if converged else 0, width, color=color_of(colors, name),
                     label=r"$\hat{\beta}_{\mathrm{%s}}$" % name if j == 0 else None)
            ax_p.bar(x[j] + offset, f["p_relevant"] if converged else 0, width, color=color_of(colors, name),
                     label=r"$P(r_{\mathrm{%s}}=1\mid\hat{\beta})$" % name if j == 0 else None)
            if converged:
                ax_b.annotate(f"{f['beta']:.3g}", (x[j] + offset, f["beta"]), ha="center", va="bottom", fontsize=8)
                ax_p.annotate(f"{f['p_relevant']:.2f}", (x[j] + offset, f["p_relevant"]), ha="center", va="bottom",
                              fontsize=8)
            else:
                for ax in (ax_b, ax_p):
                    ax.annotate(f["status"].replace("_", " "), (x[j] + offset, 0), ha="center", va="bottom",
                                fontsize=7, rotation=90, color="0.3")
    if log_scale:
        ax_b.set_yscale("log")
        ax_b.set_ylim(top=max(positive) * 4)
    elif positive:
        ax_b.set_ylim(0, max(positive) * 1.25)  # room for the value labels and the legend
    ax_b.set_ylabel(r"$\hat{\beta}$ (unitless" + (", log scale)" if log_scale else ")"))
    ax_b.set_title(r"Per push: rationality estimate $\hat{\beta}$ and relevance $P(r=1\mid\hat{\beta})$ per known feature")
    ax_p.axhline(0.5, color="k", lw=0.8, ls="--", label="prior 0.5")
    ax_p.set_ylim(0, 1.15)
    ax_p.set_yticks(np.linspace(0, 1, 6))
    ax_p.set_ylabel(r"$P(r=1\mid\hat{\beta})$")
    plot_explained(ax_r, run, x, colors)
    labels = [f"push {numbers.get(e['interaction_seq'], '?')}\nt = {e['t']:.1f} s" for e in estimates]
    ax_r.set_xticks(x, labels)
    ax_r.set_xlabel("push (BETA_ESTIMATE messages, at the push's peak sample)")
    for ax in (ax_b, ax_p):
        ax.grid(axis="x", visible=False)
        if names:
            ax.legend(loc="upper left", fontsize=9)
    if not estimates:
        ax_b.text(0.5, 0.5, "no BETA_ESTIMATE messages in this log", transform=ax_b.transAxes, ha="center")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def color_of(colors, name):
    return colors.get(name, "0.5")


def plot_explained(ax, run, x, colors):
    """ρ = ‖u*‖²/‖u_H‖² per push of the known (solid) and candidate (hatched) features, and the
    misspecification verdict after the push (MISSPECIFICATION)."""
    estimates = run["estimates"]
    known = [n for n in colors if any(n in e["features"] for e in estimates)]
    candidates = sorted({n for e in estimates for n in e.get("candidates", {})} - set(known))
    spare = [c for c in COLORS if c not in colors.values()] or COLORS
    palette = {n: spare[i % len(spare)] for i, n in enumerate(candidates)}
    names = known + candidates
    width = 0.8 / max(1, len(names))
    for i, name in enumerate(names):
        offset = (i - (len(names) - 1) / 2) * width
        is_known = name in known
        for j, e in enumerate(estimates):
            f = (e["features"] if is_known else e.get("candidates", {})).get(name)
            if f is None or f.get("rho") is None:
                continue
            ax.bar(x[j] + offset, f["rho"], width, color=color_of(colors, name) if is_known else palette[name],
                   hatch=None if is_known else "//", edgecolor="white" if is_known else "0.2", lw=0.5,
                   label=(r"$\rho_{\mathrm{%s}}$" % name + ("" if is_known else " (candidate)")) if j == 0 else None)
    verdicts = {v["interaction_seq"]: v for v in run.get("misspecification", [])}
    for j, e in enumerate(estimates):
        v = verdicts.get(e["interaction_seq"])
        if v is None:
            continue
        text = f"alarm: {v['suggestion']}" if v["alarm"] else "no alarm"
        ax.annotate(text, (x[j], 1.02), ha="center", va="bottom", fontsize=9,
                    color=PUSH if v["alarm"] else "0.3", fontweight="bold" if v["alarm"] else "normal")
    ax.set_ylim(0, 1.5)  # room for the verdicts and a one-row legend above the bars
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_ylabel(r"$\rho = \|u^*\|^2 / \|u_H\|^2$")
    ax.set_title("Share of each push a feature explains (known: solid, candidates: hatched) and the misspecification verdict")
    ax.grid(axis="x", visible=False)
    if names:
        ax.legend(loc="upper left", fontsize=8, ncol=len(names), columnspacing=1.0, handlelength=1.5)


def hull(points):
    """Convex hull (monotone chain) of 2-D points, counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(points, 9))))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and np.cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]
    return np.array(half(pts) + half(pts[::-1]))


def draw_object(ax, o, axes):
    """A scene object's outline in the plane of world axes `axes` (0 x, 1 y, 2 z)."""
    a, b = axes
    c = np.array(o["position"])
    rotation = np.array(o["rotation"])
    style = dict(facecolor="tan" if o["collision"] else "none", edgecolor="saddlebrown", alpha=0.5, lw=1.5)
    vertical = abs(rotation[2, 2]) > 0.999  # the object's z is the world's
    if o["shape"] == "sphere" or (o["shape"] == "cylinder" and vertical and b != 2):
        ax.add_patch(patches.Circle((c[a], c[b]), o["radius"], **style))
    elif o["shape"] in ("box", "cylinder"):
        h = np.array(o["half_extents"]) if o["shape"] == "box" else np.array([o["radius"], o["radius"], o["length"] / 2])
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        world = c + corners @ rotation.T
        ax.add_patch(patches.Polygon(hull(world[:, [a, b]]), closed=True, **style))
    else:
        ax.plot(c[a], c[b], "D", color="saddlebrown", ms=7)
    ax.annotate(o["name"], (c[a], c[b]), xytext=(4, 4), textcoords="offset points", color="saddlebrown", fontsize=9,
                annotation_clip=True)


def plot_path(run, path):
    fig, axes = plt.subplots(1, 2, figsize=(13, 6))
    executed = np.array(run["executed"]["positions"])
    plans = run["plans"]
    views = [(axes[0], (0, 1), "top view (looking down −z)", "y (m)"), (axes[1], (0, 2), "side view (looking along +y)", "z (m)")]
    for ax, (a, b), title, ylabel in views:
        for o in run["scene"]:
            draw_object(ax, o, (a, b))
        for k, plan in enumerate(plans[1:-1]):
            p = np.array(plan["positions"])
            ax.plot(p[:, a], p[:, b], color="tab:blue", alpha=0.4, lw=1, label="replans (after each push)" if k == 0 else None)
        if plans:
            p = np.array(plans[0]["positions"])
            ax.plot(p[:, a], p[:, b], "--", color="tab:blue", lw=2, label="first plan")
        if len(plans) > 1:
            p = np.array(plans[-1]["positions"])
            ax.plot(p[:, a], p[:, b], color="tab:purple", lw=6, alpha=0.35, solid_capstyle="round", label="last plan")
        if len(executed):
            ax.plot(executed[:, a], executed[:, b], color="k", lw=1.6, label="executed (ARM_STATUS)")
        for k, push in enumerate(run["pushes"]):
            ax.plot(push["position"][a], push["position"][b], "v", color=PUSH, ms=10,
                    label="push start" if k == 0 else None)
            ax.annotate(str(k + 1), (push["position"][a], push["position"][b]), xytext=(5, -12),
                        textcoords="offset points", color=PUSH, fontsize=9, fontweight="bold")
        ax.plot(run["start"][a], run["start"][b], "o", color="tab:green", ms=9, label="start")
        if run["goal"]:
            ax.plot(run["goal"][a], run["goal"][b], "*", color="tab:orange", ms=14, label="goal")
        # The motion fills the view; objects beyond it are cut at its edges.
        motion = [executed[:, [a, b]]] if len(executed) else []
        motion += [np.array(plan["positions"])[:, [a, b]] for plan in plans]
        motion += [np.array([run["start"][a], run["start"][b]])[None]]
        if run["goal"]:
            motion.append(np.array([run["goal"][a], run["goal"][b]])[None])
        pts = np.vstack(motion)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        half = max((hi - lo).max() / 2 + 0.15, 0.3)
        mid = (lo + hi) / 2
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
    axes[0].legend(loc="best", fontsize=9, framealpha=0.9)
    fig.suptitle(f"Path of the feature frame ({run['feature_frame_link']}) in the world frame; "
                 f"scene objects filled when the planner avoids them")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_torque(run, path):
    torque = run["torque"]
    t = np.array(torque["t"])
    u = np.array(torque["u"]).reshape(len(t), -1)
    thresholds = torque["thresholds"]
    release = torque["release_fraction"]
    n = len(thresholds)
    fig, axes = plt.subplots(n, 1, figsize=(10, 1.6 * n + 1.2), sharex=True)
    axes = np.atleast_1d(axes)
    for j, ax in enumerate(axes):
        mark_pushes(ax, run, label=j == 0)
        ax.plot(t, u[:, j], color="k", lw=1, label=r"$u_j = \tau_{\mathrm{ext},j} - \mathrm{bias}_j$" if j == 0 else None)
        for sign in (1, -1):
            ax.axhline(sign * thresholds[j], color="tab:red", ls="--", lw=1.2,
                       label="push threshold" if j == 0 and sign == 1 else None)
            ax.axhline(sign * release * thresholds[j], color="tab:orange", ls=":", lw=1.2,
                       label=f"release ({release:g} × threshold)" if j == 0 and sign == 1 else None)
        limit = max(1.3 * thresholds[j], 1.1 * float(np.max(np.abs(u[:, j]))) if len(t) else 0)
        ax.set_ylim(-limit, limit)
        ax.set_ylabel(f"joint {j + 1}\n(N·m)", fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=4)
    axes[-1].set_xlabel(TIME)
    axes[-1].set_xlim(0, run["duration"])
    bias = "measured while still" if torque["bias_measured"] else "from the config"
    fig.suptitle(f"Torque monitor's signal per joint (external torque minus the bias {bias}) and its thresholds")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    run = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    colors = feature_colors(run)
    plot_theta(run, f"{out}/theta.png", colors)
    plot_pushes(run, f"{out}/pushes.png", colors)
    plot_path(run, f"{out}/path.png")
    plot_torque(run, f"{out}/torque.png")


if __name__ == "__main__":
    main()
