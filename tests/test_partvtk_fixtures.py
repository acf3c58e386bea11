"""partvtk on real DualSPHysics 5.4 output gives what the real PartVTK gave (fixtures/tools).

Each case is one command line of fixtures/README.md. VTK files must be byte-identical; CSV files
identical once the Windows CRLF line ends of the fixtures are made LF.
"""
from __future__ import annotations

import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import vtk_to_numpy

from conftest import FIXTURES
from partvtk.cli import main
from dsph.vtkio import read_polydata as vtkout_read

SOLVER = FIXTURES / "solver"
TOOLS = FIXTURES / "tools"

# (case, PartVTK arguments after -dirdata, output base names written by that command)
COMMANDS = [
    ("cylinder_entry_2d", "-savevtk {o}/PartFluid -onlytype:-all,+fluid", "PartFluid"),
    ("cylinder_entry_2d", "-first:4 -last:4 -savecsv {o}/PartAll", "PartAll"),
    ("cylinder_entry_2d", "-savecsv {o}/PartCylinder -onlymk:20 -vars:+mk,+mass", "PartCylinder"),
    ("cylinder_entry_2d", "-last:0 -savevtk {o}/PartBound -onlytype:-all,+bound -vars:-all,+idp,+type,+mk",
     "PartBound"),
    ("cylinder_fall_2d", "-savecsv {o}/PartFloating -onlytype:-all,+floating -vars:+mk,+mass",
     "PartFloating"),
    ("dambreak_2d", "-savecsv {o}/PartToe -onlypos:0.8:-1:-1:2:1:0.3 -onlytype:-all,+fluid -vars:+mk,+mass",
     "PartToe"),
    ("dambreak_2d", "-savevtk {o}/PartFluid -onlytype:-all,+fluid", "PartFluid"),
]


def _lf(path) -> bytes:
    return path.read_bytes().replace(b"\r\n", b"\n")


@pytest.mark.parametrize("case,args,base", COMMANDS, ids=[f"{c[0]}-{c[2]}" for c in COMMANDS])
def test_partvtk_matches_real_tool(tmp_path, case, args, base):
    argv = ["-dirdata", str(SOLVER / case / "data")] + args.format(o=tmp_path).split()
    assert main(argv) == 0
    expected = sorted(p.name for p in (TOOLS / case).glob(f"{base}_*"))
    produced = sorted(p.name for p in tmp_path.iterdir())
    assert produced == expected
    for name in expected:
        ours, real = tmp_path / name, TOOLS / case / name
        if name.endswith(".vtk"):
            assert ours.read_bytes() == real.read_bytes(), name
        else:
            assert _lf(ours) == _lf(real), name


def _arrays(poly) -> dict[str, np.ndarray]:
    pd = poly.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def test_savevtp_and_pvd_hold_the_same_data_and_times(tmp_path):
    """-savevtp: XML files with the arrays of the real legacy files and a .pvd with part times."""
    case = "cylinder_entry_2d"
    argv = ["-dirdata", str(SOLVER / case / "data"), "-savevtp", str(tmp_path / "F"),
            "-onlytype:-all,+fluid"]
    assert main(argv) == 0
    from lxml import etree
    sets = etree.parse(str(tmp_path / "F.pvd")).getroot().findall("Collection/DataSet")
    assert [d.get("file") for d in sets] == [f"F_{i:04d}.vtp" for i in range(5)]
    # Times printed by the real PartVTK (%g) in the CSV headers of the same run.
    real_times = [float((TOOLS / case / f"PartCylinder_{i:04d}.csv").read_text().splitlines()[1]
                        .split(";")[0]) for i in range(5)]
    np.testing.assert_allclose([float(d.get("timestep")) for d in sets], real_times, rtol=1e-5, atol=0)
    for i in range(5):
        xr = vtk.vtkXMLPolyDataReader()
        xr.SetFileName(str(tmp_path / f"F_{i:04d}.vtp"))
        xr.Update()
        lr = vtk.vtkPolyDataReader()
        lr.SetFileName(str(TOOLS / case / f"PartFluid_{i:04d}.vtk"))
        lr.ReadAllScalarsOn()
        lr.ReadAllFieldsOn()
        lr.Update()
        ours, real = xr.GetOutput(), lr.GetOutput()
        np.testing.assert_array_equal(vtk_to_numpy(ours.GetPoints().GetData()),
                                      vtk_to_numpy(real.GetPoints().GetData()))
        a, b = _arrays(ours), _arrays(real)
        assert list(a) == list(b) == ["Idp", "Vel", "Rhop", "Press", "Type"]
        for k in a:
            assert a[k].dtype == b[k].dtype
            np.testing.assert_array_equal(a[k], b[k])


def test_saveascii_and_component_vars(tmp_path):
    """-saveascii rows equal the real CSV rows; vel.x / vel.m columns come from the real Vel."""
    case = "cylinder_entry_2d"
    argv = ["-dirdata", str(SOLVER / case / "data"), "-files:4", "-saveascii", str(tmp_path / "A"),
            "-savecsv", str(tmp_path / "C"), "-vars:-all,+vel.x,+vel.m"]
    assert main(argv) == 0
    real = np.genfromtxt(TOOLS / case / "PartAll_0004.csv", delimiter=";", skip_header=4)[:, :-1]
    ascii_rows = np.loadtxt(tmp_path / "A_0004.asc")
    np.testing.assert_array_equal(ascii_rows, real)
    comp = np.genfromtxt(tmp_path / "C_0004.csv", delimiter=";", skip_header=4)[:, :-1]
    header = (tmp_path / "C_0004.csv").read_text().splitlines()[3]
    assert header == "Pos.x [m];Pos.y [m];Pos.z [m];Vel.x [m/s];Vel.m [m/s];"
    np.testing.assert_array_equal(comp[:, 3], real[:, 4])
    speed = np.sqrt((real[:, 4:7].astype(np.float32) ** 2).sum(axis=1, dtype=np.float32))
    np.testing.assert_allclose(comp[:, 4], speed, rtol=1e-6, atol=1e-7)


def test_savestatscsv_alone_equals_the_stats_of_savecsv(tmp_path):
    case = "cylinder_entry_2d"
    argv = ["-dirdata", str(SOLVER / case / "data"), "-savestatscsv", str(tmp_path / "S"), "-onlymk:20",
            "-vars:+mk,+mass"]
    assert main(argv) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["S.csv"]
    assert _lf(tmp_path / "S.csv") == _lf(TOOLS / case / "PartCylinder_stats.csv")


def test_3d_case_bi4_with_filexml(tmp_path):
    """3-D GenCase Case.bi4 (double Posd), Mk blocks from -filexml (no Part_Head beside it):
    the same particles, types and mk as GenCase's own Case_All.vtk."""
    g = FIXTURES / "gencase" / "floatingbox_3d"
    assert main(["-filedata", str(g / "Case.bi4"), "-filexml", str(g / "Case.xml"),
                 "-savevtk", str(tmp_path / "All"), "-vars:+mk"]) == 0
    ours, real = (vtkout_read(p) for p in (tmp_path / "All_0000.vtk", g / "Case_All.vtk"))
    np.testing.assert_array_equal(vtk_to_numpy(ours.GetPoints().GetData()),
                                  vtk_to_numpy(real.GetPoints().GetData()))
    a, b = _arrays(ours), _arrays(real)
    for k in ("Idp", "Vel", "Rhop", "Type", "Mk"):
        np.testing.assert_array_equal(a[k].astype(np.float64), b[k].astype(np.float64), err_msg=k)
    assert set(np.unique(a["Type"])) == {0, 2, 3}
