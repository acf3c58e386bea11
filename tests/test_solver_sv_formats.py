"""``-sv:<list>``: the solver's own VTK (``vtks/PartVtk_NNNN.vtk``) and CSV (``data/PartCsv_NNNN.csv``)
files of every part (bi4-and-tools.md §5.1, §5.5), the binx/info split and the refused lists."""
import numpy as np
import pandas as pd
import pytest
from vtk.util import numpy_support

from conftest import FIXTURES
from dsph.casexml import read_casexml
from dsph.files import read_part, read_part_info
from dsph.vtkio import read_polydata
from solver import options
from solver.cli import main
from solver.output import CSV_HEADER, particle_types

CASE = FIXTURES / "gencase" / "dambreak_2d"
RUN = ["-nsteps:3", "-tout:0.0001", "-ompthreads:1"]
COLUMNS = ["Pos.x [m]", "Pos.y [m]", "Pos.z [m]", "Idp", "Vel.x [m/s]", "Vel.y [m/s]", "Vel.z [m/s]",
           "Rho [kg/m^3]", "Type"]


@pytest.fixture()
def dambreak(tmp_path):
    for ext in ("xml", "bi4"):
        (tmp_path / f"Case.{ext}").write_bytes((CASE / f"Case.{ext}").read_bytes())
    return tmp_path


@pytest.fixture(scope="module")
def run_all(tmp_path_factory):
    """One tiny run with -sv:binx,vtk,csv (info stays on: no ``none`` in the list)."""
    d = tmp_path_factory.mktemp("sv")
    for ext in ("xml", "bi4"):
        (d / f"Case.{ext}").write_bytes((CASE / f"Case.{ext}").read_bytes())
    assert main([str(d / "Case"), str(d / "out"), *RUN, "-sv:binx,vtk,csv"]) == 0
    return d / "out"


def _parts(out):
    return sorted(int(p.stem[-4:]) for p in (out / "data").glob("Part_????.bi4"))


def _expected_type(idp):
    """Fixed below nfixed, fluid from nb on (the dam-break case has no moving or floating body)."""
    case = read_casexml(CASE / "Case.xml")
    assert case.nmoving == case.nfloat == 0
    return np.where(idp < case.nfixed, 0, 3)


def test_one_vtk_and_csv_per_part(run_all):
    parts = _parts(run_all)
    assert len(parts) >= 2
    assert sorted(int(p.stem[-4:]) for p in (run_all / "vtks").glob("PartVtk_*.vtk")) == parts
    assert sorted(int(p.stem[-4:]) for p in (run_all / "data").glob("PartCsv_*.csv")) == parts
    assert len(read_part_info(run_all / "data" / "PartInfo.ibi4").parts) == len(parts)
    assert not list(run_all.glob("**/.*.tmp"))
    text = (run_all / "Run.out").read_text()
    assert "- vtks/PartVtk_????.vtk......: " in text and "- data/PartCsv_????.csv......: " in text


def test_vtk_layout_and_values_match_part_bi4(run_all):
    for cpart in _parts(run_all):
        bi4 = read_part(run_all / "data" / f"Part_{cpart:04d}.bi4")
        path = run_all / "vtks" / f"PartVtk_{cpart:04d}.vtk"
        raw = path.read_bytes()
        n = bi4.np
        head = (b"# vtk DataFile Version 3.0\nvtk output\nBINARY\nDATASET POLYDATA\n"
                b"POINTS %d float\n" % n)
        assert raw.startswith(head)
        for line in (b"\nVERTICES %d %d\n" % (n, 2 * n),
                     b"\nPOINT_DATA %d\nSCALARS Idp int\nLOOKUP_TABLE default\n" % n,
                     b"\nFIELD FieldData 3\nVel 3 %d float\n" % n, b"\nRho 1 %d float\n" % n,
                     b"\nType 1 %d short\n" % n):
            assert line in raw, line
        poly = read_polydata(path)
        assert poly.GetNumberOfPoints() == n and poly.GetNumberOfVerts() == n
        pd_ = poly.GetPointData()
        arr = {k: numpy_support.vtk_to_numpy(pd_.GetArray(k)) for k in ("Idp", "Vel", "Rho", "Type")}
        pos = numpy_support.vtk_to_numpy(poly.GetPoints().GetData())
        np.testing.assert_array_equal(pos, bi4.pos.astype(np.float32))
        np.testing.assert_array_equal(arr["Idp"], bi4.idp)
        np.testing.assert_array_equal(arr["Vel"], bi4.vel)
        np.testing.assert_array_equal(arr["Rho"], bi4.rhop)
        np.testing.assert_array_equal(arr["Type"], _expected_type(bi4.idp))
        assert set(np.unique(arr["Type"])) == {0, 3}


def test_csv_header_and_values_match_part_bi4(run_all):
    for cpart in _parts(run_all):
        bi4 = read_part(run_all / "data" / f"Part_{cpart:04d}.bi4")
        path = run_all / "data" / f"PartCsv_{cpart:04d}.csv"
        lines = path.read_text().split("\n")
        assert lines[0] == CSV_HEADER and lines[-1] == ""
        assert all(line.endswith(";") for line in lines[:-1])
        df = pd.read_csv(path, sep=";")
        assert list(df.columns[:9]) == COLUMNS and df.columns[9].startswith("Unnamed")
        assert df.iloc[:, 9].isna().all() and len(df) == bi4.np
        np.testing.assert_array_equal(df["Idp"].to_numpy(), bi4.idp)
        np.testing.assert_array_equal(df["Type"].to_numpy(), _expected_type(bi4.idp))
        pos32 = bi4.pos.astype(np.float32)
        for name, unit, data in (("Pos", "m", pos32), ("Vel", "m/s", bi4.vel)):
            for i, a in enumerate("xyz"):
                col = df[f"{name}.{a} [{unit}]"].to_numpy()
                np.testing.assert_allclose(col, data[:, i], rtol=6e-8, atol=0)
        np.testing.assert_allclose(df["Rho [kg/m^3]"].to_numpy(), bi4.rhop, rtol=6e-8, atol=0)
        # Each value is the bi4 value printed with %15.7E.
        k = len(lines) // 3
        row = lines[1 + k].split(";")
        assert row[0] == "%15.7E" % float(pos32[k, 0]) and row[7] == "%15.7E" % float(bi4.rhop[k])
        assert row[3] == "%u" % bi4.idp[k]


def test_none_vtk_writes_only_vtk(dambreak):
    out = dambreak / "out"
    assert main([str(dambreak / "Case"), str(out), *RUN, "-sv:none,vtk"]) == 0
    assert len(list((out / "vtks").glob("PartVtk_*.vtk"))) >= 2
    data = out / "data"
    assert not data.exists() or not [p.name for p in data.iterdir()]
    assert "PartInfo.ibi4" not in (out / "Run.out").read_text().split("[Output files]")[1]


def test_none_info_and_none_binx(dambreak):
    """binx and info are independent (JSph::ConfigSaveData): PartInfo without Part files and back."""
    a, b = dambreak / "a", dambreak / "b"
    assert main([str(dambreak / "Case"), str(a), *RUN, "-sv:none,info"]) == 0
    assert sorted(p.name for p in (a / "data").iterdir()) == ["PartInfo.ibi4"]
    assert main([str(dambreak / "Case"), str(b), *RUN, "-sv:none,binx,csv"]) == 0
    names = {p.name for p in (b / "data").iterdir()}
    assert "PartInfo.ibi4" not in names and {"Part_0000.bi4", "Part_Head.ibi4", "PartOut_000.obi4",
                                             "PartCsv_0000.csv"} <= names
    assert not (b / "vtks").exists()


@pytest.mark.parametrize("arg, flags", [
    ("-sv:vtk", (True, True, True, False)), ("-sv:none", (False, False, False, False)),
    ("-sv:none,csv", (False, False, False, True)), ("-sv:all", (True, True, True, True)),
    ("-sv:none,all", (True, True, True, True)), ("-sv:vtk,none", (False, False, False, False)),
    ("-sv:NONE,Bin,INF", (True, True, False, False)), ("-sv:none,binx,info", (True, True, False, False)),
])
def test_sv_list_read_left_to_right(arg, flags):
    o = options.parse(["Case", arg])
    assert (o.sv_binx, o.sv_info, o.sv_vtk, o.sv_csv) == flags


@pytest.mark.parametrize("arg, msg", [("-sv:", "expected -sv:<list>"), ("-sv", "expected -sv:<list>"),
                                      ("-sv:binx,,vtk", "empty output format"),
                                      ("-sv:vtk,", "empty output format"),
                                      ("-sv:vtp", "unknown output format 'vtp'")])
def test_bad_sv_list_is_one_line_error(dambreak, capsys, arg, msg):
    assert main([str(dambreak / "Case"), str(dambreak / "out"), arg]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("dualsphysics: ") and msg in err[0], err
    assert not (dambreak / "out").exists()


def test_help_lists_the_formats():
    text = options.help_text()
    sv = text[text.index("-sv:<list>"):text.index("-svres")]
    for word in ("none", "binx|bin", "info|inf", "vtk", "csv", "all", "vtks/PartVtk_NNNN.vtk",
                 "data/PartCsv_NNNN.csv", "-sv:none,vtk"):
        assert word in sv, word


def test_particle_types():
    idp = np.array([0, 4, 5, 7, 8, 9, 12, 20], dtype=np.uint32)
    np.testing.assert_array_equal(particle_types(idp, nfixed=5, npb=8, nbound=12), [0, 0, 1, 1, 2, 2, 3, 3])
