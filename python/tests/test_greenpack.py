"""The Python package against real small runs of the greenpack program (GREENPACK: its path)."""
import json
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import greenpack  # noqa: E402
import greenpack._open as gopen  # noqa: E402

SMALL = {"packing.cells": 6, "perturbation.cluster_radius": 1.2, "output.contacts": False, "output.vtu": False}


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("py") / "sweep"
    return greenpack.sweep(out, sets=dict(SMALL, **{"sweep.friction": [0.05, 0.2], "sweep.force": 0.1}), jobs=2)


def test_run_opens_its_record_tables_and_field(tmp_path):
    r = greenpack.run(tmp_path / "one", sets=dict(SMALL, **{"contact.friction": 0.1, "perturbation.force": 0.1}))
    rec = json.load(open(tmp_path / "one" / "run.json"))
    assert r.friction == rec["friction"] == 0.1
    assert r.apparent_force == rec["apparent_force"]
    assert r.x == pytest.approx(0.1 / rec["apparent_force"])
    assert r.analysis["xi_mu"] == rec["analysis"]["xi_mu"]
    # the analysis tables, by their file's stem, with the columns the CSV header names
    shells = r.tables["shells"]
    raw = np.genfromtxt(tmp_path / "one" / "analysis" / "shells.csv", delimiter=",", names=True)
    assert np.array_equal(shells["r"], raw["r"])
    assert "angular_scan" in r.tables and "rho_z_map" in r.tables
    # the field: a memmap whose grid is the record's, equal to numpy's own reading of the file
    f = r.field("zz")
    meta = json.load(open(tmp_path / "one" / "response.npy.json"))
    assert list(f.shape) == meta["shape"][:3]
    assert f.spacing == meta["spacing"]
    assert isinstance(f.values, np.memmap) or isinstance(f.values.base, np.memmap)
    full = np.load(tmp_path / "one" / "response.npy")
    comp = meta["components"].index("zz")
    assert np.array_equal(np.asarray(f.values), full[..., comp])
    assert f.axis(2)[1] - f.axis(2)[0] == pytest.approx(meta["spacing"])
    with pytest.raises(KeyError, match="holds the components"):
        r.field("xy") if "xy" not in meta["components"] else r.field("no such")


def test_sweep_summary_has_x_and_opens_points_lazily(tiny_sweep):
    s = tiny_sweep
    assert len(s) == 2
    summary = s.summary
    pts = json.load(open(os.path.join(s.path, "summary.json")))["points"]
    xs = sorted(p["friction"] / p["apparent_force"] for p in pts)
    assert sorted(np.asarray(summary["x"])) == pytest.approx(xs)
    assert s._points == {}  # nothing opened yet
    r = s.point(0.2, 0.1)
    assert r.friction == 0.2
    assert list(s._points) == ["mu_0.2_F_0.1"]
    assert "collapse" in s.fits and "per_force" in s.fits
    with pytest.raises(KeyError, match="no point"):
        s.point(0.3, 0.1)


def test_summary_without_pandas_is_a_record_array(tiny_sweep, monkeypatch):
    monkeypatch.setattr(gopen, "_pandas", None)
    s = greenpack.open_sweep(tiny_sweep.path)
    assert isinstance(s.summary, np.recarray)
    assert np.asarray(s.summary["x"]) == pytest.approx(np.asarray(tiny_sweep.summary["x"]))


def test_committed_results_open_without_their_points():
    here = os.path.dirname(os.path.abspath(__file__))
    s = greenpack.open_sweep(os.path.join(here, "..", "..", "results", "paper_grid"))
    assert len(s) == 108
    assert s.fits["collapse"]["force_max"] == 0.05
    with pytest.raises(FileNotFoundError, match="results/ keeps none"):
        s.point(0.01, 0.05)


def test_a_bad_key_is_the_programs_error_by_name(tmp_path):
    with pytest.raises(greenpack.GreenpackError, match="no_such_key") as e:
        greenpack.run(tmp_path / "bad", sets={"contact.no_such_key": 1})
    assert e.value.returncode == 2
    assert not (tmp_path / "bad" / "run.json").exists()


def test_user_text_reaches_no_shell(tmp_path):
    # a value with shell syntax is one argument: the program refuses it by name, and no file appears
    marker = tmp_path / "pwned"
    with pytest.raises(greenpack.GreenpackError):
        greenpack.run(tmp_path / "x", sets={"contact.friction": "0.1; touch %s" % marker})
    assert not marker.exists()


def test_not_a_greenpack_directory_says_so(tmp_path):
    with pytest.raises(FileNotFoundError, match="greenpack directory"):
        greenpack.open_run(tmp_path)
    with pytest.raises(FileNotFoundError, match="summary.json"):
        greenpack.open_sweep(tmp_path)


def test_the_docs_example_redraws_the_collapse(tmp_path):
    import subprocess
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..", "..")
    out = tmp_path / "collapse.png"
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "python"))
    p = subprocess.run([sys.executable, os.path.join(root, "docs", "examples", "plot_collapse.py"), os.path.join(root, "results", "combined"), str(out)],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20000
