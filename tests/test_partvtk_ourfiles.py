"""partvtk on Part files written by pydsph's own writer (dsph.files), with values known here."""
from __future__ import annotations

import numpy as np

from conftest import FIXTURES
from dsph.files import CaseHeader, MkBlock, PartData, PartHead, PartValues, write_part, write_part_head
from partvtk.cli import main


def _case(folder):
    """2 fixed (mk 11), 2 moving (mk 12), 4 fluid (mk 1) particles, 2-D, B = 1e5 Pa."""
    folder.mkdir()
    n = 8
    blocks = [MkBlock("fixed", 11, 1, 0, 2), MkBlock("moving", 12, 2, 2, 2), MkBlock("fluid", 1, 0, 4, 4)]
    kw = dict(data2d=True, case_pos_min=(0, 0, 0), case_pos_max=(1, 0, 1), case_np=n, case_nfixed=2,
              case_nmoving=2, case_nfloat=0, case_nfluid=4)
    write_part_head(folder / "Part_Head.ibi4", PartHead(
        **kw, map_pos_min=(0, 0, 0), map_pos_max=(1, 0, 1), visco_type=1, visco_value=0.01,
        visco_bound_factor=1.0, dp=0.1, h=0.15, b=1e5, gamma=7.0, rhop_zero=1000.0, massbound=9.0,
        massfluid=10.0, gravity=(0, 0, -9.81), blocks=blocks))
    head = CaseHeader(**kw, h=0.15, dp=0.1, b=1e5, rhop0=1000.0, gamma=7.0, massbound=9.0, massfluid=10.0)
    idp = np.array([5, 0, 7, 2, 4, 1, 6, 3], dtype=np.uint32)       # not sorted, as the solver writes
    pos = np.column_stack([np.arange(n) * 0.1, np.zeros(n), np.arange(n)[::-1] * 0.05])
    vel = np.column_stack([np.arange(n), np.zeros(n), -np.arange(n)]).astype(np.float32)
    rhop = np.linspace(990, 1030, n).astype(np.float32)
    write_part(folder / "Part_0003.bi4", PartData(head=head, values=PartValues(cpart=3, time=0.125, npok=n),
                                                  idp=idp, pos=pos, vel=vel, rhop=rhop))
    return idp, pos, vel, rhop


def test_csv_of_our_part(tmp_path):
    idp, pos, vel, rhop = _case(tmp_path / "data")
    assert main(["-dirdata", str(tmp_path / "data"), "-savecsv", str(tmp_path / "P"),
                 "-vars:+mass,+mk,+vol"]) == 0
    lines = (tmp_path / "P_0003.csv").read_text().splitlines()
    assert lines[0] == "TimeStep [s];Np;Nbound;Nfixed;Nmoving;Nfloat;Nfluid"
    assert lines[1] == "0.125;8;4;2;2;0;4"
    assert lines[3] == ("Pos.x [m];Pos.y [m];Pos.z [m];Idp;Vel.x [m/s];Vel.y [m/s];Vel.z [m/s];"
                        "Rhop [kg/m^3];Mass [kg];Vol [m^3];Press [Pa];Type;Mk;")
    t = np.array([[float(x) for x in ln.split(";")[:-1]] for ln in lines[4:]])
    np.testing.assert_array_equal(t[:, 3], idp)
    np.testing.assert_allclose(t[:, :3], pos, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(t[:, 4:7], vel, rtol=1e-7)
    np.testing.assert_allclose(t[:, 7], rhop, rtol=1e-7)
    fluid = idp >= 4
    np.testing.assert_array_equal(t[:, 8], np.where(fluid, 10.0, 9.0))
    np.testing.assert_allclose(t[:, 9], np.where(fluid, 10.0, 9.0) / rhop, rtol=1e-6)
    np.testing.assert_allclose(t[:, 10], 1e5 * ((rhop.astype(np.float64) / 1000.0) ** 7 - 1), rtol=1e-6)
    np.testing.assert_array_equal(t[:, 11], np.select([idp < 2, idp < 4], [0, 1], 3))
    np.testing.assert_array_equal(t[:, 12], np.select([idp < 2, idp < 4], [11, 12], 1))


def test_onlyvel_and_onlyid_select_as_asked(tmp_path):
    """-onlyvel keeps 1 <= |v| <= 3 m/s, -onlyid the listed ids; counted on the real PartAll CSV."""
    data = FIXTURES / "solver" / "cylinder_entry_2d" / "data"
    assert main(["-dirdata", str(data), "-files:4", "-savecsv", str(tmp_path / "V"), "-onlyvel:1:3",
                 "-savecsv", str(tmp_path / "I"), "-onlyid:0-9,3000"]) == 0
    real = np.genfromtxt(FIXTURES / "tools" / "cylinder_entry_2d" / "PartAll_0004.csv", delimiter=";",
                         skip_header=4)[:, :-1]
    speed = np.sqrt((real[:, 4:7].astype(np.float32) ** 2).sum(axis=1, dtype=np.float32))
    v = np.genfromtxt(tmp_path / "V_0004.csv", delimiter=";", skip_header=4)[:, :-1]
    expect = real[(speed >= 1) & (speed <= 3)]
    np.testing.assert_array_equal(v, expect)
    ids = np.genfromtxt(tmp_path / "I_0004.csv", delimiter=";", skip_header=4)[:, 3]
    assert sorted(ids) == list(range(10)) + [3000]
