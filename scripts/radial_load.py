#!/usr/bin/python3
# radial_load.py SWEEP_DIR OUT_DIR: the radial load of each point (analysis/radial_force.csv) as
# results/radial_load/: profiles.csv every 0.5 d, and summary.csv with y = F_rad R / (4 F_app P(R))
# at r_min, at R_s and at the scan limit, and the log-log slope of F_rad between r_min and R_s
import csv, json, math, os, sys
src, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
prof = [["friction", "force_target", "R", "F_rad", "y"]]
summ = [["friction", "force_target", "x", "R_s", "r_min", "y_at_r_min", "y_at_R_s", "y_at_scan_limit", "F_rad_slope_r_min_to_R_s"]]
for d in sorted(os.listdir(os.path.join(src, "points"))):
    p = os.path.join(src, "points", d)
    r = json.load(open(os.path.join(p, "run.json")))
    F, mu, Ft = r["apparent_force"], r["friction"], r["apparent_force_target"]
    rows = list(csv.DictReader(open(os.path.join(p, "analysis", "radial_force.csv"))))
    R = [float(q["R"]) for q in rows]
    y = [float(q["F_rad_R_over_periodic_factor"]) / (4 * F) for q in rows]
    for k in range(0, len(R), 5):
        prof.append([mu, Ft, "%.1f" % R[k], "%.6g" % float(rows[k]["F_rad"]), "%.5g" % y[k]])
    def at(x):
        k = min(range(len(R)), key=lambda i: abs(R[i] - x))
        return y[k], R[k]
    rmin = r["analysis"]["r_min"]
    Rs = r.get("R_s")
    ya, ra = at(rmin)
    yl = y[-1]
    if mu > 0 and Rs is not None and Rs < R[-1] and Rs > rmin + 1:
        yb, rb = at(Rs)
        slope = math.log(yb / ya) / math.log(rb / ra) - 1  # F_rad ~ R^slope (F_rad R / P ~ R^(slope + 1))
        summ.append([mu, Ft, "%.4g" % (mu / F), "%.3f" % Rs, "%.3f" % rmin, "%.4g" % ya, "%.4g" % yb, "%.4g" % yl, "%.3f" % slope])
    else:
        summ.append([mu, Ft, "%.4g" % (mu / F) if mu > 0 else "0", "%.3f" % Rs if Rs is not None else "", "%.3f" % rmin, "%.4g" % ya, "", "%.4g" % yl, ""])
for name, rows in (("profiles.csv", prof), ("summary.csv", summ)):
    with open(os.path.join(out, name), "w", newline="") as f:
        csv.writer(f).writerows(rows)
