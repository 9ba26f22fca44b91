#!/usr/bin/env python3
"""Prints `phri infer` JSON (stdin) as a few readable lines per feature."""
import json
import sys

out = json.load(sys.stdin)
for name, f in out["features"].items():
    print("  {:6s} ΔΦ {:+.4f}  β̂ {:9.4f}  P(relevant) {:.3f}  u*: {}".format(
        name, f["delta_phi"], f["beta"], f["p_relevant"], f["status"]))
    print("         θ̂ {:+.3f} → fixed {:+.4f}, adaptive {:+.4f}".format(
        0.0, out["theta_fixed"][name], out["theta_adaptive"][name]))
