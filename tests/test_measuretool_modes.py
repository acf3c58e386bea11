"""measuretool modes beyond the fixture commands: -trackmk, -hvars, -savevtk, -pointspos."""
from __future__ import annotations

import numpy as np

from conftest import FIXTURES
from measuretool.cli import main
from dsph.vtkio import read_polydata
from vtk.util.numpy_support import vtk_to_numpy

CASE = "cylinder_entry_2d"
DATA = FIXTURES / "solver" / CASE / "data"
TOOLS = FIXTURES / "tools" / CASE


def _csv(path):
    lines = path.read_text().replace("\r\n", "\n").splitlines()
    return np.array([[float(x) for x in ln.split(";")] for ln in lines[4:]])


def test_trackmk_follows_the_forced_motion(tmp_path):
    """The cylinder (mk 20) moves with vz = -5 m/s for 0.04 s (mvrect, then it stops): a tracked
    point must move the same."""
    assert main(["-dirdata", str(DATA), "-pointsdef:pt=0.5:0:0.33", "-trackmk:20", "-onlytype:-all,+fluid",
                 "-vars:-all,+kcorr", "-savevtk", str(tmp_path / "T")]) == 0
    times = _csv(TOOLS / "Measure_Press.csv")[:, 1]
    for k, t in enumerate(times):
        pts = vtk_to_numpy(read_polydata(tmp_path / f"T_{k:04d}.vtk").GetPoints().GetData())
        np.testing.assert_allclose(pts[0], [0.5, 0.0, 0.33 - 5.0 * min(t, 0.04)], atol=2e-6)


def test_hvars_on_single_wet_segment_columns(tmp_path):
    """eta equals the real Elevation file; the columns hold one wet segment each, so
    eta1 = eta and every depth is eta - bottom."""
    assert main(["-dirdata", str(DATA), "-points", str(TOOLS / "elev.txt"), "-onlytype:-all,+fluid",
                 "-hvars:eta,eta1,bottom,depthsum,depthmax,depthfirst,depthlast",
                 "-savecsv", str(tmp_path / "H")]) == 0
    got = {k: _csv(tmp_path / f"H_{k}.csv")[:, 2:] for k in
           ("Elevation", "ZEta1", "Bottom", "DepthSum", "DepthMax", "DepthFirst", "DepthLast")}
    real = _csv(TOOLS / "Elevation_Elevation.csv")[:, 2:]
    np.testing.assert_allclose(got["Elevation"], real, rtol=1e-5)
    np.testing.assert_allclose(got["ZEta1"], got["Elevation"], rtol=1e-6)
    for k in ("DepthSum", "DepthMax", "DepthFirst", "DepthLast"):
        np.testing.assert_allclose(got[k], got["Elevation"] - got["Bottom"], rtol=1e-5, atol=1e-6)
    # the lowest fluid particles sit at z = dp = 0.01: the wet bottom is below them, above z = 0
    assert np.all((got["Bottom"] > 0) & (got["Bottom"] < 0.01))


def test_pointspos_gives_the_same_values_as_fixed_points(tmp_path):
    pts = np.loadtxt(TOOLS / "pts.txt", skiprows=1)
    f = tmp_path / "pp.csv"
    f.write_text("\n".join([";".join("%g" % v for v in pts.ravel())] * 5) + "\n")
    assert main(["-dirdata", str(DATA), "-pointspos", str(f), "-onlytype:-all,+fluid", "-vars:-all,+press",
                 "-savecsv", str(tmp_path / "P")]) == 0
    np.testing.assert_allclose(_csv(tmp_path / "P_Press.csv"), _csv(TOOLS / "Measure_Press.csv"), rtol=2e-5)


def test_distinter_options(tmp_path):
    """-distinter_2h:1 is the default; -distinter:d equals -distinter_2h:d/2h; a wider support keeps
    the kernel normalised (kernel sum ~1 at a point deep in the water)."""
    h = 0.014142136089503765                       # H of the cylinder_entry_2d Part files
    common = ["-dirdata", str(DATA), "-pointsdef:pt=0.3:0:0.1", "-onlytype:-all,+fluid", "-vars:-all,+kcorr"]
    runs = {"d": [], "a": ["-distinter_2h:1"], "b": ["-distinter_2h:1.5"], "c": [f"-distinter:{3 * h!r}"]}
    for name, extra in runs.items():
        assert main(common + extra + ["-savecsv", str(tmp_path / name)]) == 0
    kc = {name: _csv(tmp_path / f"{name}_Kcorr.csv")[:, 2] for name in runs}
    np.testing.assert_array_equal(kc["a"], kc["d"])
    np.testing.assert_allclose(kc["c"], kc["b"], rtol=1e-6)
    assert not np.allclose(kc["b"], kc["d"], rtol=1e-4)
    np.testing.assert_allclose(kc["b"][0], 1.0, atol=0.02)
