"""dsph.files: file models against the real DualSPHysics files and the CSVs its tools made of them.

Byte checks: every fixture file read into its model and written back gives the same bytes;
list files rebuilt by the appenders, part by part, give the same bytes; Case.bi4 rebuilt from
its particles and constants alone (all else defaults) gives GenCase's bytes. Value checks
against PartVTK, FloatingInfo and PartVTKOut CSVs and the BIFileInfo dumps.
"""
from dataclasses import fields

import numpy as np
import pandas as pd
import pytest
from conftest import FIXTURES

import dsph
from dsph import files as F
from dsph.constants import TYPE_FIXED, TYPE_FLUID, TYPE_MOVING
from dsph.errors import DsphError

SOLVER = FIXTURES / "solver"
TOOLS = FIXTURES / "tools"
CASES = sorted((FIXTURES / "gencase").glob("*/Case.bi4"))
PART_FILES = sorted(SOLVER.glob("*/data/Part_[0-9][0-9][0-9][0-9].bi4"))
ALL_FILES = sorted(p for p in FIXTURES.rglob("*") if p.suffix in (".bi4", ".ibi4", ".obi4"))

# Reader and whole-file writer of each file kind, by file-name prefix.
KINDS = {
    "Part_Head": (F.read_part_head, F.write_part_head),
    "PartInfo": (F.read_part_info, F.write_part_info),
    "PartFloatInfo": (F.read_float_info, F.write_float_info),
    "PartOut_": (F.read_part_out, F.write_part_out),
    "PartMotionRef": (F.read_motion_ref, F.write_motion_ref),
    "Part_": (F.read_part, F.write_part),
    "Case": (F.read_case_bi4, F.write_part),
}


def _kind(path):
    return next(v for k, v in KINDS.items() if path.name.startswith(k))


def _ids(paths):
    return [str(p.relative_to(FIXTURES)) for p in paths]


def _tool_csv(path, skip):
    """A DualSPHysics tool CSV: ';' separated, trailing ';' on PartVTK lines."""
    df = pd.read_csv(path, sep=";", skiprows=skip)
    return df.loc[:, ~df.columns.str.startswith("Unnamed")]


@pytest.mark.parametrize("path", ALL_FILES, ids=_ids(ALL_FILES))
def test_every_fixture_loads_and_rewrites_byte_identical(path, tmp_path):
    read, write = _kind(path)
    model = read(path)
    out = tmp_path / path.name
    write(out, model)
    assert out.read_bytes() == path.read_bytes()


@pytest.mark.parametrize("path", CASES, ids=_ids(CASES))
def test_write_case_bi4_gives_gencase_bytes(path, tmp_path):
    """Only particles and constants are taken from the fixture; every other value is the
    writer's default. AppName is GenCase's (the only value that must differ, with Date)."""
    src = F.read_case_bi4(path)
    h = src.head
    pos = src.pos
    head = F.CaseHeader(app_name="GenCase v5.4.354.01 (07-04-2025)", data2d=h.data2d,
                        data2d_posy=h.data2d_posy, case_np=len(src.idp),
                        case_nfixed=h.case_nfixed, case_nmoving=h.case_nmoving,
                        case_nfloat=h.case_nfloat, case_nfluid=h.case_nfluid,
                        case_pos_min=tuple(pos.min(axis=0)), case_pos_max=tuple(pos.max(axis=0)),
                        dp=h.dp, h=h.h, b=h.b, rhop0=h.rhop0, gamma=h.gamma,
                        massbound=h.massbound, massfluid=h.massfluid)
    out = tmp_path / "Case.bi4"
    F.write_case_bi4(out, head, src.idp, pos, src.vel, src.rhop)
    assert out.read_bytes() == path.read_bytes()


def test_case_bi4_with_boundary_normals(tmp_path):
    src = F.read_case_bi4(CASES[0])
    nb = src.head.case_nfixed + src.head.case_nmoving + src.head.case_nfloat
    normals = np.tile(np.float32([0, 0, 1]), (nb, 1))
    out = tmp_path / "Case.bi4"
    F.write_case_bi4(out, src.head, src.idp, src.pos, src.vel, src.rhop, bound_normals=normals)
    back = F.read_case_bi4(out)
    assert list(back.arrays) == ["BoundNor"] and np.array_equal(back.arrays["BoundNor"].data, normals)
    assert "BoundNor.x" not in back.to_dataframe()          # one per boundary particle only
    with pytest.raises(ValueError, match="BoundNor"):
        F.write_case_bi4(out, src.head, src.idp, src.pos, src.vel, src.rhop, bound_normals=normals[1:])


def test_case_bi4_content_matches_case_xml_counts():
    src = F.read_case_bi4(FIXTURES / "gencase" / "cylinder_fall_2d" / "Case.bi4")
    # Values from the BIFileInfo dump Case_.xml and the README case table.
    assert src.pos_double and src.head.app_name.startswith("GenCase v5.4.354")
    assert src.counts == {"fixed": 675, "moving": 0, "floating": 97, "fluid": 2970}
    assert np.array_equal(src.idp, np.arange(3742))      # GenCase writes ids in order
    assert np.bincount(src.ptype, minlength=4).tolist() == [675, 0, 97, 2970]
    assert src.head.h == pytest.approx(0.014142135623730950, rel=1e-15)


def test_part_file_values_match_bifileinfo_dump():
    d = dsph.read_part(SOLVER / "cylinder_fall_2d" / "data" / "Part_0001.bi4")
    assert (d.cpart, d.step, d.np) == (1, 593, 3742)
    assert d.time == pytest.approx(5.001075879266908e-02, rel=1e-15)
    assert not d.pos_double and d.pos.dtype == np.float64 and d.vel.dtype == np.float32
    assert d.values.stats["nct"] == 703 and d.values.stats["cpualloc"] == 744120
    assert d.values.stats["SymplecticDtPre"] == pytest.approx(8.377750859044728e-05, rel=1e-15)
    assert d.head.symmetry is False and d.head.h == pytest.approx(1.414213608950377e-02, rel=1e-15)


def test_part_dataframe_matches_partvtk_csv():
    """PartVTK -first:4 -last:4 -savecsv of cylinder_entry_2d: every particle, %15.7E."""
    d = dsph.read_part(SOLVER / "cylinder_entry_2d" / "data" / "Part_0004.bi4")
    csv = _tool_csv(TOOLS / "cylinder_entry_2d" / "PartAll_0004.csv", skip=3)
    head = pd.read_csv(TOOLS / "cylinder_entry_2d" / "PartAll_0004.csv", sep=";", nrows=1)
    assert head["TimeStep [s]"][0] == pytest.approx(d.time, abs=1e-7)
    assert int(head["Nmoving"][0]) == d.counts["moving"]
    df = d.to_dataframe()
    assert list(df.columns[:8]) == ["Pos.x", "Pos.y", "Pos.z", "Idp", "Vel.x", "Vel.y", "Vel.z",
                                    "Rhop"]
    mine = df.set_index("Idp").sort_index()
    ref = csv.set_index("Idp").sort_index()
    assert np.array_equal(mine.index, ref.index)
    for col in ("Pos.x", "Pos.y", "Pos.z", "Vel.x", "Vel.y", "Vel.z", "Rhop"):
        # %15.7E keeps 8 significant digits: relative 5e-8, plus an absolute floor near zero.
        np.testing.assert_allclose(mine[col], ref[f"{col} [{_unit(col)}]"], rtol=6e-8, atol=1e-12)
    assert np.array_equal(mine["Type"], ref["Type"])


def _unit(col):
    return {"Pos": "m", "Vel": "m/s", "Rhop": "kg/m^3"}[col.split(".")[0]]


@pytest.mark.parametrize("part", range(5))
def test_mk_from_part_head_matches_partvtk_onlymk(part):
    """PartVTK -onlymk:20 lists exactly the particles whose Mk we compute as 20 (the cylinder)."""
    d = dsph.read_part(SOLVER / "cylinder_entry_2d" / "data" / f"Part_{part:04d}.bi4")
    assert d.blocks is not None            # found Part_Head.ibi4 beside the file
    ref = _tool_csv(TOOLS / "cylinder_entry_2d" / f"PartCylinder_{part:04d}.csv", skip=3)
    df = d.to_dataframe()
    cyl = df[df["Mk"] == 20].sort_values("Idp")
    assert cyl["Idp"].tolist() == sorted(ref["Idp"].tolist())
    assert set(ref["Mk"]) == {20} and set(ref["Type"]) == {1} and set(cyl["Type"]) == {1}
    np.testing.assert_allclose(cyl["Pos.z"], ref.sort_values("Idp")["Pos.z [m]"], rtol=6e-8)


def test_floating_mk_and_types():
    d = dsph.read_part(SOLVER / "cylinder_fall_2d" / "data" / "Part_0003.bi4")
    ref = _tool_csv(TOOLS / "cylinder_fall_2d" / "PartFloating_0003.csv", skip=3)
    flo = d.to_dataframe().query("Type == 2")
    assert sorted(flo["Idp"]) == sorted(ref["Idp"]) and set(flo["Mk"]) == set(ref["Mk"]) == {60}


def test_type_mk_mapping_from_block_table():
    blocks = [F.MkBlock("fluid", 1, 0, 10, 5), F.MkBlock("fixed", 11, 0, 0, 6),
              F.MkBlock("moving", 12, 1, 6, 4)]
    idp = np.array([14, 0, 5, 6, 9, 10], dtype=np.uint32)
    ptype, mk = F.particle_type_mk(idp, blocks)
    assert ptype.tolist() == [3, 0, 0, 1, 1, 3] and mk.tolist() == [1, 11, 11, 12, 12, 1]
    assert F.particle_types(idp, 6, 4, 0, 5).tolist() == ptype.tolist()
    assert [b.ptype for b in blocks] == [TYPE_FLUID, TYPE_FIXED, TYPE_MOVING]
    with pytest.raises(DsphError, match="Idp 15 lies in no Mk block"):
        F.particle_type_mk(np.array([15]), blocks)
    with pytest.raises(DsphError, match="Idp 15 is not below Np=15"):
        F.particle_types(np.array([15]), 6, 4, 0, 5)


def test_mk_without_block_table_is_an_error(tmp_path):
    alone = tmp_path / "Case.bi4"                # no Case.xml beside it
    alone.write_bytes(CASES[0].read_bytes())
    d = F.read_case_bi4(alone)
    with pytest.raises(DsphError, match="no block table"):
        _ = d.mk


@pytest.mark.parametrize("path", CASES, ids=_ids(CASES))
def test_case_type_and_mk_match_gencase_vtk(path):
    """Blocks from the Case.xml beside Case.bi4 give GenCase's own Type and Mk (Case_All.vtk)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(str(path.with_name("Case_All.vtk")))
    reader.Update()
    pdata = reader.GetOutput().GetPointData()
    ref = {n: vtk_to_numpy(pdata.GetArray(n)) for n in ("Idp", "Type", "Mk")}
    d = F.read_case_bi4(path)
    assert d.blocks is not None
    order = np.argsort(ref["Idp"])
    mine = np.argsort(d.idp)
    assert np.array_equal(d.idp[mine], ref["Idp"][order])
    assert np.array_equal(d.ptype[mine], ref["Type"][order])
    assert np.array_equal(d.mk[mine], ref["Mk"][order])
    np.testing.assert_allclose(d.pos[mine], vtk_to_numpy(reader.GetOutput().GetPoints().GetData())[order],
                               rtol=6e-8, atol=1e-9)


def test_part_head_blocks():
    h = dsph.read_part_head(SOLVER / "cylinder_fall_2d" / "data" / "Part_Head.ibi4")
    assert [(b.kind, b.mk, b.mktype, b.begin, b.count) for b in h.blocks] == [
        ("fixed", 10, 0, 0, 675), ("floating", 60, 50, 675, 97), ("fluid", 1, 0, 772, 2970)]
    assert h.visco_type == 1 and h.gravity[2] == pytest.approx(-9.81, rel=1e-7)
    assert h.rhop_zero == 1000.0 and h.run_code == "4cx0is8e"


def test_part_info_matches_runparts_csv():
    info = dsph.read_part_info(SOLVER / "cylinder_entry_2d" / "data" / "PartInfo.ibi4")
    runparts = pd.read_csv(SOLVER / "cylinder_entry_2d" / "RunPARTs.csv", sep=";", thousands=",")
    runparts = runparts[pd.to_numeric(runparts["Part"], errors="coerce").notna()]
    df = info.to_dataframe()
    assert df["Cpart"].tolist() == runparts["Part"].astype(int).tolist() == [0, 1, 2, 3, 4]
    np.testing.assert_allclose(info.time, runparts["TimeStep [s]"].astype(float), rtol=1e-14)
    assert df["Step"].tolist() == runparts["Steps"].astype(int).cumsum().tolist()
    assert df["Step"].iloc[-1] == 1503                     # README: 1,503 steps
    assert df["Npok"].tolist() == runparts["NpSave"].astype(int).tolist()
    assert df["nct"].tolist() == runparts["NctSim"].astype(int).tolist()


def test_float_info_matches_floatinginfo_csv():
    fi = dsph.read_float_info(SOLVER / "cylinder_fall_2d" / "data" / "PartFloatInfo.ibi4")
    ref = pd.read_csv(TOOLS / "cylinder_fall_2d" / "FloatingMotion_mk60.csv", sep=";")
    assert fi.head.mkbound.tolist() == [50] and fi.head.mk_bound_first == 10
    assert fi.head.countp.tolist() == [97] and fi.head.mass[0] == pytest.approx(4.85, rel=1e-7)
    np.testing.assert_allclose(fi.time, ref["time [s]"], rtol=1e-12)
    center = fi.series("center")[:, 0, :]
    for i, c in enumerate("xyz"):
        np.testing.assert_allclose(center[:, i], ref[f"center.{c} [m]"], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(fi.series("fvel")[:, 0, i], ref[f"fvel.{c} [m/s]"], rtol=6e-8)
        np.testing.assert_allclose(fi.series("fluforcelin")[:, 0, i], ref[f"fluidforcelin.{c} [N]"],
                                   rtol=6e-8, atol=1e-30)


def test_float_info_buffered_variant():
    """Spec §2.5: an item with Count holds Count time-major records."""
    item = dsph.Item("PART_0003", hide=True)
    item.set("Cpart", dsph.bi4.TYPE_UINT, 3)
    item.set("Count", dsph.bi4.TYPE_UINT, 2)
    item.set_array("TimeStep", dsph.bi4.TYPE_DOUBLE, [0.1, 0.2])
    item.set_array("Step", dsph.bi4.TYPE_UINT, [10, 20])
    nft = 2
    for f in fields(F.FloatInfoPart):
        kind, name, code = f.metadata["bi4"]
        if kind == "a" and not name.startswith("Fpt"):
            item.set_array(name, code, np.arange(2 * nft * 3).reshape(-1, 3))
    recs = F._float_parts(item)
    assert [(r.cpart, r.time, r.step) for r in recs] == [(3, 0.1, 10), (3, 0.2, 20)]
    assert recs[1].center.tolist() == [[6, 7, 8], [9, 10, 11]]


def test_part_out_matches_partvtkout_csv():
    out = dsph.read_part_out(SOLVER / "dambreak_2d" / "data" / "PartOut_000.obi4")
    resume = pd.read_csv(TOOLS / "dambreak_2d" / "PartFluidOut_Resume.csv", sep=";")
    got = {p.cpart: p.nout for p in out.parts}
    assert [got.get(int(k), 0) for k in resume["Part"]] == resume["Nout"].tolist()
    assert out.head.rhop_min == 700.0 and out.head.rhop_max == 1300.0
    ref = _tool_csv(TOOLS / "dambreak_2d" / "PartFluidOut.csv", skip=0)
    idp = np.concatenate([p.idp for p in out.parts])
    motive = np.concatenate([p.motive for p in out.parts])
    rhop = np.concatenate([p.rhop for p in out.parts])
    assert idp.tolist() == ref["Idp"].tolist() and motive.tolist() == ref["Motive"].tolist()
    np.testing.assert_allclose(rhop, ref["Rhop [kg/m^3]"], rtol=6e-8)
    # Every excluded particle is absent from the Part file of that part (and later ones).
    last = dsph.read_part(SOLVER / "dambreak_2d" / "data" / "Part_0004.bi4")
    assert not np.isin(idp, last.idp).any() and last.np + len(idp) == last.head.case_np


def test_motion_ref_values():
    m = dsph.read_motion_ref(SOLVER / "cylinder_fall_2d" / "data" / "PartMotionRef.ibi4")
    # From the BIFileInfo dump PartMotionRef_.xml.
    assert m.head.id.tolist() == [680, 766, 751] and m.head.mk_float_count == 1
    assert [p.step for p in m.parts] == [0, 593, 1190, 1794, 2417]
    assert m.parts[1].posref[0, 2] == pytest.approx(4.077534590461896e-01, rel=1e-15)


# ---- appenders rebuild the real list files part by part -------------------------------------
APPENDED = [
    (SOLVER / "cylinder_fall_2d" / "data" / "PartInfo.ibi4", F.read_part_info, F.append_part_info),
    (SOLVER / "cylinder_fall_2d" / "data" / "PartFloatInfo.ibi4", F.read_float_info,
     F.append_float_info),
    (SOLVER / "dambreak_2d" / "data" / "PartOut_000.obi4", F.read_part_out, F.append_part_out),
    (SOLVER / "cylinder_entry_2d" / "data" / "PartMotionRef.ibi4", F.read_motion_ref,
     F.append_motion_ref),
]


@pytest.mark.parametrize("path,read,append", APPENDED, ids=[p.name for p, _, _ in APPENDED])
def test_appenders_rebuild_list_file(path, read, append, tmp_path):
    model = read(path)
    out = tmp_path / path.name
    for part in model.parts:
        append(out, model.head, part)
    assert out.read_bytes() == path.read_bytes()


def test_part_out_head_only_file(tmp_path):
    """PartOut_000.obi4 exists from the start, header only (584 bytes when nothing left)."""
    src = SOLVER / "cylinder_entry_2d" / "data" / "PartOut_000.obi4"
    model = dsph.read_part_out(src)
    out = tmp_path / "PartOut_000.obi4"
    F.write_part_out(out, F.PartOut(model.head, []))
    assert out.stat().st_size == 584 and out.read_bytes() == src.read_bytes()


def test_write_part_float_pos_and_checks(tmp_path):
    d = dsph.read_part(PART_FILES[0])
    d.pos_double = True
    out = tmp_path / "Part_0000.bi4"
    F.write_part(out, d)
    back = dsph.read_part(out)
    assert back.pos_double and np.array_equal(back.pos, d.pos)
    d.values.npok -= 1
    with pytest.raises(ValueError, match="Npok"):
        F.write_part(out, d)


def test_truncated_part_file_raises(tmp_path):
    bad = tmp_path / "Part_0001.bi4"
    bad.write_bytes(PART_FILES[1].read_bytes()[:-5])
    with pytest.raises(DsphError, match=r"Part_0001\.bi4: byte \d+: file truncated"):
        dsph.read_part(bad)
