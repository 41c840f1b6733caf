#!/usr/bin/env python3
"""Markdown tables of finished sweeps, as docs/validation.md shows them.

usage:
  scripts/tables.py grid SWEEP_DIR
      every point: F_app, mu, the response, xi_mu / xi_half / xi_cross, theta_mu, R_s,
      relaxations and wall time
  scripts/tables.py finite-size SMALL_DIR[,SMALL_DIR...] LARGE_DIR
      every (mu, F_app) finished at both sizes: xi_mu (each estimator), theta_mu and R_s at both
      and the ratio large/small

Reads each sweep's summary.csv (written by `greenpack sweep` and `greenpack report`). A length
marked * is box-limited (>= 0.8 of the scan limit L/2: the zone may be cut by the box); 'spans'
means the twin-peak zone reaches the scan limit; 0 means single-peak from the first layer
(r_min = R_c + 2 d) on."""
import math
import sys

import numpy as np


def load(d):
    a = np.genfromtxt(d + "/summary.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    return {(float(r["friction"]), float(r["force_target"])): r for r in np.atleast_1d(a)}


def num(r, key):
    return float(r[key])


def length(r, key, limited=None, spans=None):
    v = num(r, key)
    if math.isnan(v):
        return "–"
    if spans is not None and int(r[spans]) == 1:
        return "spans (%.1f)" % v
    return "%.2f%s" % (v, "*" if limited is not None and int(r[limited]) == 1 else "")


def ratio(a, b, key):
    x, y = num(a, key), num(b, key)
    return "%.2f" % (y / x) if x > 0 and y > 0 and not (math.isnan(x) or math.isnan(y)) else "–"


def grid(d):
    pts = load(d)
    print("| F_app | μ | F_app measured | response | ξ_μ | ξ_half | ξ_cross | θ_μ (°) | θ_first (°) | R_s | relaxations | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in sorted(pts, key=lambda k: (k[1], k[0])):
        r = pts[k]
        print("| %g | %g | %.4g | %s | %s | %s | %s | %.1f | %.1f | %s | %d | %.0f |" % (
            k[1], k[0], num(r, "apparent_force"), "twin" if int(r["twin_peak"]) == 1 else "single",
            length(r, "xi_mu", "box_limited", "spans_domain"), length(r, "xi_half", "xi_half_box_limited"),
            length(r, "xi_cross", "xi_cross_box_limited"), num(r, "theta_mu"), num(r, "theta_first"), length(r, "R_s"),
            int(r["relaxations"]), num(r, "wall_s")))


def finite_size(small_dirs, large_dir):
    small = {}
    for d in small_dirs.split(","):
        small.update(load(d))
    large = load(large_dir)
    both = sorted(set(small) & set(large), key=lambda k: (k[1], k[0]))
    if not both:
        sys.exit("no (mu, F_app) point is finished at both sizes")
    n_s, n_l = int(small[both[0]]["particles"]), int(large[both[0]]["particles"])
    print("| F_app | μ | ξ_μ (N = %d) | ξ_μ (N = %d) | ratio | ξ_half | ξ_half | ξ_cross | ξ_cross | θ_μ (°) | θ_μ (°) | R_s | R_s | ratio |"
          % (n_s, n_l))
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in both:
        a, b = small[k], large[k]
        print("| %g | %g | %s | %s | %s | %s | %s | %s | %s | %.1f | %.1f | %s | %s | %s |" % (
            k[1], k[0], length(a, "xi_mu", "box_limited", "spans_domain"), length(b, "xi_mu", "box_limited", "spans_domain"),
            ratio(a, b, "xi_mu"), length(a, "xi_half", "xi_half_box_limited"), length(b, "xi_half", "xi_half_box_limited"),
            length(a, "xi_cross", "xi_cross_box_limited"), length(b, "xi_cross", "xi_cross_box_limited"),
            num(a, "theta_mu"), num(b, "theta_mu"), length(a, "R_s"), length(b, "R_s"), ratio(a, b, "R_s")))


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "grid":
        grid(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "finite-size":
        finite_size(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
