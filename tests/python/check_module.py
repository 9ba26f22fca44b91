"""The phri module from an install tree against the installed `phri` command line's output.

Usage: check_module.py PREFIX TASK TRAJECTORY PUSH_TIME PUSH INFER_JSON ROBOT Q FK_JSON
"""
import json
import os
import sys

import numpy as np
import phri

prefix, task_path, trajectory, push_time, push, infer_json, robot_path, q, fk_json = sys.argv[1:]
problems = []
if not phri.__file__.startswith(prefix):
    problems.append(f"phri imported from {phri.__file__}, not from the install tree {prefix}")

# One push: the same numbers as `phri infer` (the same inputs, the same common/ code).
task = phri.Task(task_path)
plan = phri.Trajectory.read(trajectory)
u_h = np.array([float(x) for x in push.split(",")])
ours = phri.infer(task, plan, float(push_time), u_h, known=["table", "cup"], theta=np.array([0.2, -0.1]))
theirs = json.load(open(infer_json))
for name, f in theirs["features"].items():
    mine = ours["features"][name]
    if f["status"] != "converged" or mine["status"] != "converged":
        problems.append(f"{name}: status cli {f['status']}, python {mine['status']} (the check needs converged u*)")
    for key in ("beta", "p_relevant", "delta_phi", "u_star_norm2"):
        if not abs(mine[key] - f[key]) <= 1e-12 * max(1.0, abs(f[key])):
            problems.append(f"{name}.{key}: python {mine[key]!r}, phri infer {f[key]!r}")
    if not np.allclose(mine["u_star"], f["u_star"], rtol=0, atol=1e-12):
        problems.append(f"{name}.u_star differs: {mine['u_star']} vs {f['u_star']}")
    print(f"{name}: β̂ python {mine['beta']!r}, phri infer {f['beta']!r}")
for which in ("theta_fixed", "theta_adaptive"):
    for name, value in theirs[which].items():
        if not abs(ours[which][name] - value) <= 1e-12:
            problems.append(f"{which}.{name}: python {ours[which][name]!r}, phri infer {value!r}")
if ours["window_start"] != theirs["window_start"]:
    problems.append(f"window_start: python {ours['window_start']}, phri infer {theirs['window_start']}")

# FK: every link's pose as `phri fk` prints it.
robot = phri.Robot(robot_path)
poses = robot.fk(np.array([float(x) for x in q.split(",")]))
for link, pose in json.load(open(fk_json))["links"].items():
    if not np.allclose(poses[link][:3, 3], pose["position"], rtol=0, atol=1e-12) or not np.allclose(
            poses[link][:3, :3], pose["rotation"], rtol=0, atol=1e-12):
        problems.append(f"fk {link}: python {poses[link][:3, 3]}, phri fk {pose['position']}")
last = robot.link_names[-1]
if not np.array_equal(robot.fk(np.array([float(x) for x in q.split(",")]), last), poses[last]):
    problems.append(f"fk(q, '{last}') differs from fk(q)['{last}']")

# Features and gradients: a central difference along one waypoint's joint.
features = task.feature_set(["table", "cup"])
values, gradients = features.evaluate_with_gradients(plan.waypoints)
if not np.array_equal(values, features.evaluate(plan.waypoints)):
    problems.append("evaluate and evaluate_with_gradients disagree on Φ")
h = 1e-6
for i, name in enumerate(features.names):
    up, down = plan.waypoints.copy(), plan.waypoints.copy()
    up[10, 1] += h
    down[10, 1] -= h
    numeric = (features.evaluate(up)[i] - features.evaluate(down)[i]) / (2 * h)
    if not abs(numeric - gradients[i][10, 1]) <= 1e-5 * max(1.0, abs(numeric)):
        problems.append(f"dΦ_{name}/dξ[10,1]: analytic {gradients[i][10, 1]}, central difference {numeric}")

# The deformation: ξ_H − ξ_R = μ·H·u over the window, as the estimator deforms the plan.
d = task.deformation()
start = d.window_start(plan, float(push_time))
deformed = d.deform(plan, float(push_time), u_h)
expected = plan.waypoints.copy()
expected[start:start + d.window] += d.mu * np.outer(d.shape, u_h)
if start != theirs["window_start"] or not np.allclose(deformed.waypoints, expected, rtol=0, atol=1e-15):
    problems.append("the deformation is not ξ_R + μ·H·u over the window")

# Bad input is a ValueError naming the input, never a crash.
try:
    phri.infer(task, plan, float(push_time), np.zeros(3))
    problems.append("a 3-torque push on a 7-joint arm was accepted")
except phri.InputError as e:
    if "u_h" not in str(e):
        problems.append(f"the error for a wrong-size push does not name u_h: {e}")
try:
    features.evaluate(np.zeros((4, 3)))
    problems.append("3-joint waypoints were accepted for a 7-joint robot")
except ValueError:
    pass

# Relevance: fitting labelled samples and scoring with the fitted model.
rng = np.random.default_rng(7)
relevant = np.r_[np.ones(60, bool), np.zeros(60, bool)]
beta = np.r_[rng.chisquare(6, 60) * 2.0, rng.chisquare(2, 60) * 0.3]
model, report = phri.fit_relevance(["table"] * 120, relevant.tolist(), beta)
p = model.probability_relevant("table", np.array([0.05, 20.0]))
if not (p[0] < 0.5 < p[1]):
    problems.append(f"the fitted model does not separate β̂ = 0.05 (P = {p[0]}) from β̂ = 20 (P = {p[1]})")
if report["table"]["relevant"]["samples"] != 60:
    problems.append(f"fit report: {report['table']['relevant']}")
shipped = phri.RelevanceModel.load(os.path.join(os.environ["PHRI_DATA_DIR"], "config/relevance.yaml"))  # the install tree's
chance = shipped.chance_efficiency
if not (set(chance) >= {"table", "cup", "human"} and all(0.0 < c <= 1.0 for c in chance.values())):
    problems.append(f"the shipped model's chance efficiencies: {chance}")

if problems:
    print("FAIL:\n  " + "\n  ".join(problems))
    sys.exit(1)
print("module checks: ok")
