#!/usr/bin/env python3
"""Redraw the collapse on x = mu/F_app from a sweep (or a results/ directory) with matplotlib.

usage: plot_collapse.py SWEEP_DIR OUT.png

One panel per quantity (xi_cross, xi_half, theta_mu, R_s) against x, one colour per F_app,
box-limited points open, and the headline fit drawn over its window where the sweep has one.
Needs the greenpack Python package (python/ in the repository, or installed) and matplotlib.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import greenpack  # noqa: E402


def main(sweep_dir, out):
    s = greenpack.open_sweep(sweep_dir)
    t = s.summary
    panels = [("xi_cross", "xi_cross_box_limited", r"$\xi_{cross}$ (d)"), ("xi_half", "xi_half_box_limited", r"$\xi_{half}$ (d)"),
              ("theta_mu", "theta_box_limited", r"$\theta_\mu$ (degrees)"), ("R_s", "R_s_box_limited", r"$R_s$ (d)")]
    forces = sorted(set(np.asarray(t["force_target"])))
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(forces)))
    fig, axes = plt.subplots(1, len(panels), figsize=(7, 2.2), constrained_layout=True)
    for ax, (key, flag, label) in zip(axes, panels):
        for F, c in zip(forces, colours):
            sel = (np.asarray(t["force_target"]) == F) & (np.asarray(t["x"]) > 0) & (np.asarray(t[key]) > 0)
            x, y = np.asarray(t["x"])[sel], np.asarray(t[key])[sel]
            # a summary from before R_s had its flag lacks the column
            boxed = np.asarray(t[flag])[sel] == 1 if flag in t else np.zeros(len(x), bool)
            ax.plot(x[~boxed], y[~boxed], "o", ms=3, color=c, label="%g" % F)
            ax.plot(x[boxed], y[boxed], "o", ms=3, mfc="none", color=c)
        fit = s.fits["collapse"]["fits"].get(key)
        if fit and fit["valid"]:
            xs = np.geomspace(fit["mu_lo"], fit["mu_hi"], 20)
            ax.plot(xs, fit["prefactor"] * xs ** -fit["exponent"], "k-", lw=1)
            ax.set_title("%s: %.2f ± %.2f" % ("β" if key == "theta_mu" else "α" if key != "R_s" else "a", fit["exponent"], fit["exponent_error"]), fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$x = \mu/F_{app}$", fontsize=7)
        ax.set_ylabel(label, fontsize=7)
        ax.tick_params(which="both", labelsize=7)
    axes[0].legend(title="F_app (k d)", fontsize=5, title_fontsize=6, frameon=False)
    fig.savefig(out, dpi=200)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
