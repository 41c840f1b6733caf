#!/usr/bin/env python3
"""The results tables of the docs, made from the summaries kept in results/.

usage:
  scripts/results.py update [--check] [--root DIR]
      rewrite every marked table of DIR/docs/*.md (default: this repository) from DIR/results/;
      with --check, change nothing and exit 1 naming each table that differs from its data
  scripts/results.py table NAME ARG... [--results DIR]
      print one table (the names below) to stdout

A table in a Markdown file sits between two markers, and the first names the table and its data:
  <!-- results: finite-size paper_grid large05 -->
  ...the table, remade by `update`...
  <!-- /results -->
Each ARG is a directory under results/ holding a sweep's summary.json (written by `greenpack
sweep`, `greenpack report` or `greenpack combine`).

Tables:
  grid SET                     every point: F_app, mu, x, the response, the three xi, theta_mu, R_s
  headline SET...              the headline exponents (xi_cross's alpha, theta_mu's beta) with
                               statistical error and estimator spread, window and N, per fit
  fits SET                     every valid power law of the set (per F_app, joint, against x)
  local SET                    the local exponents -d ln y / d ln x between neighbouring x
  collapse SET                 points of equal x = mu/F_app at different F_app, side by side
  at-x SET X                   every point whose x is within 5 % of X, over all F_app
  finite-size SMALL LARGE      (each SET[,SET...]) the points both hold: each estimator in both boxes, its
                               fraction of the small box's scan limit and the relative change
  box-limit SMALL:LARGE...     per estimator, from those pairs: the fraction of the scan limit
                               below which the larger box moved it by at most 1 %
  boundary SET                 per F_app, the last anisotropic and first isotropic friction
  spans SET                    per F_app, the frictions whose xi_mu spans the domain
  convention SET               the full-shell radial force against the hemisphere F_app
  csv FILE                     a CSV kept under results/ (FILE relative to it), as a table
  points SET[@MU,...] ...      the points of several sets side by side (SET@MU1,MU2: those frictions only)
  isotropic SET                per F_app, the isotropic points (xi_mu = 0) against Boussinesq and the
                               dilatation reference
  compare A B F                per friction, the points of sets A and B at F_app target F side by side
                               (two perturbations, two engines): response, the three xi, theta_mu, R_s
"""
import json
import math
import os
import re
import sys

ESTIMATORS = ["xi_mu", "xi_half", "xi_cross"]
BOX_FLAG = {"xi_mu": "box_limited", "xi_half": "xi_half_box_limited", "xi_cross": "xi_cross_box_limited",
            "theta_mu": "theta_box_limited", "theta_first": "theta_box_limited", "R_s": "R_s_box_limited"}
MARK = re.compile(r"<!-- results: ([^\n]+?) -->\n.*?<!-- /results -->", re.S)
CHANGE_LIMIT = 0.01  # the larger box may move a value by this much (relative) below the box limit
# R_s is compared at equal x: the two boxes' calibrated F_app differ by up to 1.4 %, and R_s ~ x^-A_R
# follows that (A_R, the exponent of the large boxes' R_s over 0.1 <= x <= 1, results/large05)
A_R = 0.5


def load(results, name):
    path = os.path.join(results, name, "summary.json")
    try:
        with open(path) as f:
            s = json.load(f)
    except OSError as e:
        raise SystemExit("results.py: %s: %s" % (path, e.strerror))
    if s.get("schema") != 1:
        raise SystemExit("results.py: %s is not a sweep summary of schema 1" % path)
    return s


def num(v):
    return float("nan") if v is None else float(v)


def g(v, digits=4):
    v = num(v)
    return "–" if math.isnan(v) else "%.*g" % (digits, v)


def length(p, key):
    v = num(p.get(key))
    if math.isnan(v):
        return "–"
    if key == "xi_mu" and p.get("spans_domain"):
        return "spans (%.1f)" % v
    return "%.2f%s" % (v, "*" if p.get(BOX_FLAG.get(key, "")) else "")


def table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def half_box(p):
    return num(p.get("box_length")) / 2


def by_force(s):
    series = {}
    for p in s["points"]:
        series.setdefault(p["force_target"], []).append(p)
    return {k: sorted(v, key=lambda p: p["friction"]) for k, v in sorted(series.items())}


def t_grid(results, name):
    rows = []
    for f, pts in by_force(load(results, name)).items():
        for p in pts:
            rows.append([g(f), g(p["friction"]), g(p["apparent_force"]), g(p.get("mu_over_force"), 3),
                         "twin" if p.get("response") == "twin-peak" else "single",
                         length(p, "xi_mu"), length(p, "xi_half"), length(p, "xi_cross"), "%.1f" % num(p["theta_mu"]),
                         length(p, "R_s"), "%d" % p["relaxations"]])
    return table(["F_app", "μ", "F_app measured", "x = μ/F_app", "response", "ξ_μ", "ξ_half", "ξ_cross", "θ_μ (°)", "R_s", "relaxations"], rows)


def exponent(h):
    f = h["fit"]
    spread = h.get("spread")
    if spread is None:
        return "%.3f ± %.3f" % (f["exponent"], f["exponent_error"])
    return "%.3f ± %.3f ± %.3f" % (f["exponent"], f["exponent_error"], spread)


def window(f, var):
    return "%s %s – %s (%d points)" % (var, g(f["mu_lo"], 3), g(f["mu_hi"], 3), f["points"])


def systematics(h):
    fits = lambda m: ", ".join("%s %s" % (k, "%.3f" % v["exponent"] if v["valid"] else "no fit") for k, v in sorted(m.items()))
    out = fits(h["systematics"])
    if h.get("beside"):
        out += ("; " if out else "") + "beside, not in the spread: " + fits(h["beside"])
    return out


def headline_rows(name, s):
    fits = [("against x, F_app ≤ %g" % s["fits"]["collapse"]["force_max"], "x", s["fits"]["collapse"].get("headline", {}))]
    fits += [("against μ, F_app = %g" % ser["force"], "μ", ser.get("headline", {})) for ser in s["fits"]["per_force"]]
    rows = []
    for what, var, h in fits:
        for sym in ("alpha", "beta"):
            if sym in h and h[sym]["fit"]["valid"]:
                n = "%d" % h[sym]["particles_lo"] + ("–%d" % h[sym]["particles_hi"] if h[sym]["particles_hi"] != h[sym]["particles_lo"] else "")
                rows.append([name, what, ("α (%s)" if sym == "alpha" else "β (%s)") % h[sym]["estimator"], exponent(h[sym]),
                             systematics(h[sym]), window(h[sym]["fit"], var), n])
    return rows


def t_headline(results, *names):
    rows = []
    for n in names:
        rows += headline_rows(n, load(results, n))
    if not rows:
        return "No headline exponent has a valid fit in " + ", ".join(names) + "."
    return table(["set", "fit", "exponent", "value ± stat ± estimator spread", "systematics (same window)", "window", "N"], rows)


def t_fits(results, name):
    s = load(results, name)
    rows = []
    col = s["fits"]["collapse"]
    for k, f in sorted(col["fits"].items()):
        if f["valid"]:
            rows.append(["x, F_app ≤ %g" % col["force_max"], k, "%.3f ± %.3f (± %.3f)" % (f["exponent"], f["exponent_error"], f["bootstrap_error"]),
                         window(f, "x"), g(col["scatter"].get(k), 2)])
    for k, f in sorted(col["windows"].items()):
        if f["valid"]:
            est, rng = k.split(" x in ")
            rows.append(["x in " + rng, est, "%.3f ± %.3f (± %.3f)" % (f["exponent"], f["exponent_error"], f["bootstrap_error"]), window(f, "x"), ""])
    for ser in s["fits"]["per_force"]:
        for k in ESTIMATORS + ["theta_mu", "theta_first"]:
            f = ser.get(k)
            if f and f["valid"]:
                rows.append(["μ, F_app = %g" % ser["force"], k, "%.3f ± %.3f (± %.3f)" % (f["exponent"], f["exponent_error"], f["bootstrap_error"]),
                             window(f, "μ"), ""])
    if not rows:
        return "No power law of %s has a valid fit." % name
    return table(["fit", "estimator", "exponent ± least squares (± bootstrap)", "window", "scatter of ln y"], rows)


def t_local(results, name):
    s = load(results, name)
    rows = []
    for k in ["xi_cross", "xi_mu", "xi_half", "theta_mu", "R_s"]:
        for e in s["fits"]["collapse"]["local_exponents"].get(k, []):
            err = "–" if e["error"] is None else "%.3f" % e["error"]
            rows.append([k, g(e["x_lo"], 3), g(e["x_hi"], 3), g(e["x_mid"], 3), "%.3f" % e["exponent"] if e["exponent"] is not None else "–", err,
                         "%d + %d" % (e["points_lo"], e["points_hi"])])
    return table(["estimator", "x_lo", "x_hi", "x", "local exponent", "error", "points"], rows)


def groups_by_x(points, rel=0.05):
    pts = sorted((p for p in points if num(p.get("mu_over_force")) > 0), key=lambda p: p["mu_over_force"])
    out, cur = [], []
    for p in pts:
        if cur and p["mu_over_force"] > cur[0]["mu_over_force"] * (1 + rel):
            out.append(cur)
            cur = []
        cur.append(p)
    if cur:
        out.append(cur)
    return out


def spread(values):
    v = [x for x in values if x > 0 and not math.isnan(x)]
    if len(v) < 2:
        return "–"
    return "%.1f %%" % (100 * (max(v) - min(v)) / (sum(v) / len(v)))


def t_collapse(results, name):
    s = load(results, name)
    force_max = s["fits"]["collapse"]["force_max"]
    rows = []
    for grp in groups_by_x([p for p in s["points"] if p.get("in_collapse_window")]):
        forces = sorted({p["force_target"] for p in grp})
        if len(forces) < 2 or all(math.isnan(num(p.get("R_s"))) for p in grp):
            continue
        row = ["%.3g" % (sum(p["mu_over_force"] for p in grp) / len(grp)), "%s – %s (%d)" % (g(forces[0]), g(forces[-1]), len(forces))]
        for key in ["xi_cross", "xi_mu", "xi_half", "theta_mu", "R_s"]:
            vals = [num(p.get(key)) for p in grp]
            boxed = any(p.get(BOX_FLAG[key]) for p in grp) if key in BOX_FLAG else False
            if max(vals) <= 0:
                row.append("0")
            else:
                row.append("%s – %s (%s)%s" % (g(min(vals)), g(max(vals)), spread(vals), "*" if boxed else ""))
        rows.append(row)
    if not rows:
        return "No two points of %s at F_app ≤ %g share an x." % (name, force_max)
    return ("Each row: the points whose x agree within 5 %%, F_app ≤ %g, all in one box; per quantity the range and its "
            "spread (max − min over the mean); * some of them box-limited (the same box for all, so they still compare).\n\n" % force_max +
            table(["x", "F_app (points)", "ξ_cross", "ξ_μ", "ξ_half", "θ_μ (°)", "R_s"], rows))


def t_at_x(results, name, x):
    x = float(x)
    s = load(results, name)
    rows = []
    for p in sorted(s["points"], key=lambda p: p["force_target"]):
        if num(p.get("mu_over_force")) > 0 and abs(p["mu_over_force"] / x - 1) <= 0.05:
            rows.append([g(p["force_target"]), g(p["friction"]), g(p["mu_over_force"], 3), "%d" % p["particles"], length(p, "xi_mu"), length(p, "xi_half"),
                         length(p, "xi_cross"), "%.1f" % num(p["theta_mu"]), "%.1f" % num(p["theta_first"]), length(p, "R_s"),
                         g(p["slid_contacts"])])
    return table(["F_app", "μ", "x", "N", "ξ_μ", "ξ_half", "ξ_cross", "θ_μ (°)", "θ_first (°)", "R_s", "slid contacts"], rows)


def points_of(results, names):
    """the points of one or more sets (NAME[,NAME...]), the first set listed winning a tie"""
    out = {}
    for n in reversed(names.split(",")):
        out.update({(p["friction"], p["force_target"]): dict(p, set=n) for p in load(results, n)["points"]})
    return out


def pairs(results, small, large):
    a, b = points_of(results, small), points_of(results, large)
    return [(a[k], b[k]) for k in sorted(set(a) & set(b), key=lambda k: (k[1], k[0]))]


def change(p, q, key):
    x, y = num(p.get(key)), num(q.get(key))
    if not (x > 0 and y > 0):
        return float("nan")
    if key == "R_s":  # at equal x = mu / F_app (A_R)
        return y / x * (num(q["apparent_force"]) / num(p["apparent_force"])) ** -A_R - 1
    return y / x - 1


def fraction_of(p, key):
    """where KEY's value sits for its box limit: its own value, but the angles' is their xi_mu's"""
    return fraction(p, "xi_mu" if key in ("theta_mu", "theta_first") else key)


def fraction(p, key):
    return num(p.get(key)) / half_box(p)


def t_finite_size(results, small, large):
    rows = []
    pr = pairs(results, small, large)
    if not pr:
        return "%s and %s hold no common point." % (small, large)
    for p, q in pr:
        row = [g(p["force_target"]), g(p["friction"])]
        for key in ESTIMATORS + ["theta_mu", "R_s"]:
            c = change(p, q, key)
            frac = fraction_of(p, key)
            row += [length(p, key) if key != "theta_mu" else "%.2f" % num(p[key]), length(q, key) if key != "theta_mu" else "%.2f" % num(q[key]),
                    "%.2f" % frac if not math.isnan(frac) else "–", "–" if math.isnan(c) else "%+.1f %%" % (100 * c)]
        rows.append(row)
    n1, n2 = int(pr[0][0]["particles"]), int(pr[0][1]["particles"])
    head = ["F_app", "μ"]
    for key in ["ξ_μ", "ξ_half", "ξ_cross", "θ_μ (°)", "R_s"]:
        head += ["%s (N = %d)" % (key, n1), "(N = %d)" % n2, "f", "change"]
    return ("f: the small box's value (for θ_μ, its ξ_μ) over its scan limit L/2; * box-limited as recorded; "
            "change: large/small − 1 (for R_s at equal x: times (F_app,large/F_app,small)^−%g).\n\n" % A_R + table(head, rows))


def box_limits(results, specs):
    """Per estimator, over the pairs (small box, box 8x larger): the fraction f of the small box's
    scan limit at which the value sits (for theta_mu, its xi_mu's), and how far the larger box
    moved it. The applied box limit is the largest f that moved by at most CHANGE_LIMIT with every
    smaller f also within it; the smallest f that moved more bounds it from above."""
    found = {}
    for spec in specs:
        small, large = spec.split(":")
        for p, q in pairs(results, small, large):
            for key in ESTIMATORS + ["theta_mu", "R_s"]:
                c = change(p, q, key)
                f = fraction_of(p, key)
                if math.isnan(c) or math.isnan(f) or num(p.get("xi_mu")) <= 0:
                    continue
                found.setdefault(key, []).append((f, abs(c), "μ = %g, F_app = %g" % (p["friction"], p["force_target"])))
    out = {}
    for key, obs in found.items():
        obs.sort()
        moved = [o for o in obs if o[1] > CHANGE_LIMIT]
        below = [o for o in obs if not moved or o[0] < moved[0][0]]
        applied = below[-1] if below else None
        out[key] = (applied, moved[0] if moved else None, len(obs))
    return out


def t_box_limit(results, *specs):
    rows = []
    for key, (applied, first, n) in sorted(box_limits(results, specs).items()):
        rows.append([key, "%.2f" % applied[0] if applied else "–", "%s, %+.1f %%" % (applied[2], 100 * applied[1]) if applied else "–",
                     "%.2f (%s, %.1f %%)" % (first[0], first[2], 100 * first[1]) if first else "none moved", n])
    return table(["estimator", "box limit f (applied)", "its pair, change", "smallest f that moved > 1 %", "pairs"], rows)


def t_boundary(results, name):
    rows = []
    for f, pts in by_force(load(results, name)).items():
        aniso = iso = None
        for a, b in zip(pts, pts[1:]):
            if num(a["xi_mu"]) > 0 and num(b["xi_mu"]) == 0:
                aniso, iso = a, b
                break
        if aniso is None:
            rows.append([g(f), "–", "–", "–", "no step from ξ_μ > 0 to ξ_μ = 0"])
            continue
        rows.append([g(f), g(aniso["friction"]), g(iso["friction"]), "%.3g – %.3g" % (aniso["mu_over_force"], iso["mu_over_force"]), ""])
    return table(["F_app", "last μ with ξ_μ > 0", "first μ with ξ_μ = 0", "x = μ/F_app across the step", "note"], rows)


def t_spans(results, name):
    rows = []
    for f, pts in by_force(load(results, name)).items():
        spans = [g(p["friction"]) for p in pts if p.get("spans_domain")]
        boxed = [g(p["friction"]) for p in pts if p.get("box_limited") and not p.get("spans_domain")]
        rows.append([g(f), ", ".join(spans) or "none", ", ".join(boxed) or "none"])
    return table(["F_app", "μ whose ξ_μ spans the domain", "μ box-limited (not spanning)"], rows)


def t_convention(results, name):
    s = load(results, name)
    r = [num(p["full_shell_radial_force"]) / num(p["apparent_force"]) for p in s["points"]
         if num(p.get("full_shell_radial_force")) > 0 and num(p.get("apparent_force")) > 0]
    if not r:
        return "No point of %s records the full-shell radial force." % name
    r.sort()
    return table(["points", "F_rad / F_app: min", "median", "max"], [[len(r), "%.3f" % r[0], "%.3f" % r[len(r) // 2], "%.3f" % r[-1]]])


def t_isotropic(results, name):
    rows = []
    for f, pts in by_force(load(results, name)).items():
        single = [p for p in pts if p.get("response") == "single-peak" and p["friction"] > 0 and num(p.get("xi_mu")) == 0]
        fw = sorted(num(p.get("fwhm_ratio")) for p in single if not math.isnan(num(p.get("fwhm_ratio"))))
        l2 = sorted(num(p.get("dilatation_l2")) for p in single if not math.isnan(num(p.get("dilatation_l2"))))
        if not single:
            continue
        rows.append([g(f), "%s – %s" % (g(single[0]["friction"]), g(single[-1]["friction"])), len(single),
                     "%.3f – %.3f (median %.3f)" % (fw[0], fw[-1], fw[len(fw) // 2]) if fw else "–",
                     "%.3f – %.3f (median %.3f)" % (l2[0], l2[-1], l2[len(l2) // 2]) if l2 else "–"])
    return table(["F_app", "isotropic μ (ξ_μ = 0)", "points", "Δ/Δ_B (FWHM over Boussinesq's)", "L2 error against the dilatation reference"], rows)


def t_csv(results, path):
    """a CSV kept under results/ (a small measured table), as it is"""
    import csv
    with open(os.path.join(results, path), newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit("results.py: %s is empty" % os.path.join(results, path))
    return table(rows[0], rows[1:])


def t_points(results, *names):
    """the points of several sets side by side, one row each; NAME@MU1,MU2 keeps those frictions only"""
    rows = []
    for spec in names:
        name, _, keep = spec.partition("@")
        mus = [float(m) for m in keep.split(",")] if keep else None
        for p in sorted(load(results, name)["points"], key=lambda p: (p["force_target"], p["friction"])):
            if mus is not None and not any(abs(p["friction"] - m) <= 1e-12 * max(1.0, m) for m in mus):
                continue
            rows.append([name, g(p["force_target"]), g(p["friction"]), g(p["apparent_force"], 4), g(p.get("mu_over_force"), 3), "%d" % p["particles"],
                         g(p["swelling"], 3), "%d" % p["relaxations"], length(p, "xi_mu"), length(p, "xi_half"), length(p, "xi_cross"),
                         "%.2f" % num(p["theta_mu"]), "%.1f" % num(p["theta_first"]), length(p, "R_s")])
    return table(["set", "F_app", "μ", "F_app measured", "x", "N", "s", "relaxations", "ξ_μ", "ξ_half", "ξ_cross", "θ_μ (°)", "θ_first (°)", "R_s"], rows)


def t_compare(results, a, b, force):
    f = float(force)
    def at(name):
        return {p["friction"]: p for p in load(results, name)["points"] if abs(p["force_target"] - f) <= 1e-12 * f}
    pa, pb = at(a), at(b)
    def cells(p):
        return ["twin" if p.get("response") == "twin-peak" else "single", g(p["apparent_force"], 4), length(p, "xi_mu"),
                length(p, "xi_half"), length(p, "xi_cross"), "%.1f" % num(p["theta_mu"]), length(p, "R_s")]
    rows = [[g(mu)] + cells(pa[mu]) + cells(pb[mu]) for mu in sorted(set(pa) & set(pb))]
    head = ["response", "F_app measured", "ξ_μ", "ξ_half", "ξ_cross", "θ_μ (°)", "R_s"]
    return table(["μ"] + [h + " (" + a + ")" for h in head] + [h + " (" + b + ")" for h in head], rows)


TABLES = {"compare": t_compare, "points": t_points, "grid": t_grid, "headline": t_headline, "fits": t_fits, "local": t_local, "collapse": t_collapse, "at-x": t_at_x,
          "finite-size": t_finite_size, "box-limit": t_box_limit, "boundary": t_boundary, "isotropic": t_isotropic, "spans": t_spans, "convention": t_convention, "csv": t_csv}


def make(results, spec):
    words = spec.split()
    if not words or words[0] not in TABLES:
        raise SystemExit("results.py: unknown table %r (known: %s)" % (spec, ", ".join(sorted(TABLES))))
    try:
        return TABLES[words[0]](results, *words[1:])
    except TypeError:
        raise SystemExit("results.py: table %r: wrong arguments (see scripts/results.py --help)" % spec)


def update(root, check):
    results, docs = os.path.join(root, "results"), os.path.join(root, "docs")
    stale = []
    for fn in sorted(os.listdir(docs)):
        if not fn.endswith(".md"):
            continue
        path = os.path.join(docs, fn)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        new = MARK.sub(lambda m: "<!-- results: %s -->\n%s\n<!-- /results -->" % (m.group(1), make(results, m.group(1))), text)
        if new != text:
            old_blocks = dict((m.group(1), m.group(0)) for m in MARK.finditer(text))
            for m in MARK.finditer(new):
                if old_blocks.get(m.group(1)) != m.group(0):
                    stale.append("%s: %s" % (fn, m.group(1)))
            if not check:
                tmp = path + ".tmp"
                with open(tmp, "w", encoding="utf-8") as f:
                    f.write(new)
                os.replace(tmp, path)
    if check and stale:
        print("results.py: these tables differ from results/ (run scripts/results.py update):\n  " + "\n  ".join(stale))
        return 1
    if not check:
        print("results.py: %d tables remade" % len(stale))
    return 0


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if argv[1] == "update":
        args = argv[2:]
        check = "--check" in args
        root = args[args.index("--root") + 1] if "--root" in args else here
        return update(root, check)
    if argv[1] == "table":
        args = argv[2:]
        results = os.path.join(here, "results")
        if "--results" in args:
            i = args.index("--results")
            results = args[i + 1]
            args = args[:i] + args[i + 2:]
        print(make(results, " ".join(args)))
        return 0
    print("results.py: unknown command %r (update or table)" % argv[1])
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
