"""dsph.casexml against the real GenCase 5.4 Case.xml files, their Case_All.vtk (Idp, Type, Mk per
particle) and the solver's Run.out (Cs0 it derived from the constants)."""
import re

import numpy as np
import pytest
import vtk
from conftest import FIXTURES
from vtk.util.numpy_support import vtk_to_numpy

from dsph.casexml import read_casexml
from dsph.errors import DsphError

GENCASE = FIXTURES / "gencase"
CASES = sorted(p.name for p in GENCASE.iterdir() if (p / "Case.xml").is_file())

# fixtures/README.md "The cases": fixed / moving / floating / fluid, and 2-D or 3-D.
COUNTS = {
    "cylinder_entry_2d": (615, 349, 0, 2970, 2),
    "wedge_entry_2d": (615, 211, 0, 2970, 2),
    "cylinder_fall_2d": (675, 0, 97, 2970, 2),
    "dambreak_2d": (301, 0, 0, 5050, 2),
    "floatingbox_3d": (4515, 0, 168, 1588, 3),
}


def _text(path):
    # GenCase is a Windows build: CRLF; our writer uses LF.
    return path.read_bytes().decode("utf-8").replace("\r\n", "\n")


def test_all_cases_present():
    assert CASES == sorted(COUNTS)


@pytest.mark.parametrize("case", CASES)
def test_counts_and_dim(case):
    c = read_casexml(GENCASE / case / "Case.xml")
    nfixed, nmoving, nfloat, nfluid, dim = COUNTS[case]
    assert (c.nfixed, c.nmoving, c.nfloat, c.nfluid, c.dim) == (nfixed, nmoving, nfloat, nfluid, dim)
    assert c.np == nfixed + nmoving + nfloat + nfluid
    assert (c.nb, c.nbf, c.npb) == (nfixed + nmoving + nfloat, nfixed, nfixed + nmoving)


@pytest.mark.parametrize("case", CASES)
def test_write_reproduces_gencase_text(case, tmp_path):
    """The written file is GenCase's own text (apart from CRLF): layout, formats, comments."""
    src = GENCASE / case / "Case.xml"
    c = read_casexml(src)
    out = tmp_path / "Case.xml"
    c.write(out)
    assert out.read_text(encoding="utf-8") == _text(src)
    # ... and reading it back gives the same model, which writes the same text again.
    again = read_casexml(out)
    assert again.to_string() == c.to_string()
    assert again.constants == c.constants
    assert [(b.kind, b.mk, b.begin, b.count, b.refmotion) for b in again.blocks] == \
        [(b.kind, b.mk, b.begin, b.count, b.refmotion) for b in c.blocks]
    assert again.parameter_values() == c.parameter_values()
    assert list(tmp_path.iterdir()) == [out]  # no temporary file left behind


@pytest.mark.parametrize("case", CASES)
def test_mk_and_type_of_ids_match_gencase_vtk(case):
    """Mk and Type from the id ranges of the blocks equal what GenCase wrote into Case_All.vtk."""
    c = read_casexml(GENCASE / case / "Case.xml")
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(str(GENCASE / case / "Case_All.vtk"))
    reader.ReadAllFieldsOn()
    reader.ReadAllScalarsOn()
    reader.Update()
    pd = reader.GetOutput().GetPointData()
    idp = vtk_to_numpy(pd.GetArray("Idp")).astype(np.int64)
    assert len(idp) == c.np
    np.testing.assert_array_equal(c.mk_of_ids(idp), vtk_to_numpy(pd.GetArray("Mk")))
    np.testing.assert_array_equal(c.type_of_ids(idp), vtk_to_numpy(pd.GetArray("Type")))


def test_constants_and_floating_values():
    c = read_casexml(GENCASE / "floatingbox_3d" / "Case.xml")
    k = c.constants
    assert (k.data2d, k.data2dposy, k.gravity) == (False, None, (0.0, 0.0, -9.81))
    assert (k.dp, k.h, k.b, k.massbound) == (0.02, 0.034641016151, 100902.85714, 0.008)
    assert k.kernel_size == pytest.approx(2 * 0.034641016151, rel=1e-15)
    (body,) = c.floatings
    f = body.floating
    # fixtures/README.md: 168 x 0.02^3 x 500 = 0.672 kg, masspart = massbound, centre (0.21, 0.12, 0.17).
    assert f.massbody == pytest.approx(168 * 0.02 ** 3 * 500, rel=1e-12)
    assert (f.masspart, f.center) == (0.008, (0.21, 0.12, 0.17))
    assert f.inertia[0, 0] == 0.0014112 and f.inertia[0, 1] == -4.51028e-20
    assert (body.mktype, body.mk) == (5, 15)
    # gencase-xml.md §2.1: h = coefh sqrt(3 dp^2) in 3-D, printed with 11 significant digits.
    coefh = float(c.constantsdef()["coefh"]["value"])
    assert k.h == pytest.approx(coefh * np.sqrt(3 * k.dp ** 2), rel=1e-11)


@pytest.mark.parametrize("case", ["cylinder_entry_2d", "cylinder_fall_2d", "dambreak_2d"])
def test_cs0_equals_solver_runout(case):
    """Cs0 derived from <constants> as the solver does it (float32 B) equals Run.out's value."""
    c = read_casexml(GENCASE / case / "Case.xml")
    runout = (FIXTURES / "solver" / case / "Run.out").read_text()
    cs0 = float(re.search(r"^Cs0=(\S+)$", runout, re.M).group(1))
    assert f"{c.constants.cs0:.16g}" == f"{cs0:.16g}"


def test_motion_view():
    c = read_casexml(GENCASE / "cylinder_entry_2d" / "Case.xml")
    (obj,) = c.motion_objects()
    (mv,) = obj.moves
    assert (obj.ref, mv.tag, mv.duration, mv.children["vel"]["z"]) == (0, "mvrect", 0.04, "-5")
    assert c.blocks_of("moving")[0].refmotion == 0
    assert c.uservars_values()["vEntry"] == 5.0


def test_special_kept_verbatim():
    c = read_casexml(GENCASE / "dambreak_2d" / "Case.xml")
    names = [s.get("name") for s in c.special.find("gauges").findall("swl")]
    assert names == ["Swl_x02", "Swl_z003"]


# ---- bad input: one DsphError naming file, line and element --------------------------------

def _broken(tmp_path, old, new, case="cylinder_fall_2d"):
    text = _text(GENCASE / case / "Case.xml")
    assert old in text
    p = tmp_path / "Case.xml"
    p.write_text(text.replace(old, new, 1), encoding="utf-8")
    return p, text[:text.index(old)].count("\n") + 1


def test_malformed_xml(tmp_path):
    p, line = _broken(tmp_path, "<constants>", "<constants")
    with pytest.raises(DsphError) as e:
        read_casexml(p)
    assert e.value.file == str(p) and e.value.line is not None and abs(e.value.line - line) <= 1


def test_missing_required_constant(tmp_path):
    p, _ = _broken(tmp_path, '<h value="0.014142135624" units_comment="metres (m)" />', "")
    with pytest.raises(DsphError) as e:
        read_casexml(p)
    assert e.value.element == "execution/constants/h" and e.value.line is not None
    assert re.match(rf"{re.escape(str(p))}:\d+: execution/constants/h: missing <h>", e.value.oneline())


def test_bad_constant_number(tmp_path):
    p, line = _broken(tmp_path, '<dp value="0.01"', '<dp value="0.01m"')
    with pytest.raises(DsphError) as e:
        read_casexml(p)
    assert (e.value.line, e.value.element) == (line, "execution/constants/dp")


def test_block_counts_must_match_header(tmp_path):
    p, line = _broken(tmp_path, 'np="3742"', 'np="3743"')
    with pytest.raises(DsphError, match="does not match the header") as e:
        read_casexml(p)
    assert e.value.line == line


def test_blocks_must_be_contiguous(tmp_path):
    p, line = _broken(tmp_path, 'begin="772"', 'begin="773"')
    with pytest.raises(DsphError, match="contiguous") as e:
        read_casexml(p)
    assert e.value.line == line


def test_invalid_parameter_value_names_its_line(tmp_path):
    p, line = _broken(tmp_path, '<parameter key="Kernel" value="2" />',
                      '<parameter key="Kernel" value="5" />')
    with pytest.raises(DsphError, match="not allowed") as e:
        read_casexml(p)
    assert (e.value.line, e.value.element) == (line, 'parameter key="Kernel"')


def test_missing_required_parameter_reported_on_resolve(tmp_path):
    p, _ = _broken(tmp_path, '<parameter key="TimeMax" value="0.2" units_comment="s" />', "")
    c = read_casexml(p)
    with pytest.raises(DsphError, match="TimeMax"):
        c.resolved_parameters()


def test_unknown_parameter_kept_and_reported(tmp_path):
    p, _ = _broken(tmp_path, '<parameter key="MinFluidStop" value="0" />',
                   '<parameter key="MinFluidStop" value="0" />\n<parameter key="MyKey" value="abc" />')
    c = read_casexml(p)
    assert c.unknown_parameters == ["MyKey"]
    assert c.resolved_parameters()["MyKey"] == "abc"
    assert '<parameter key="MyKey" value="abc" />' in c.to_string()


def test_moving_block_needs_its_motion_object(tmp_path):
    p, _ = _broken(tmp_path, '<objreal ref="0">', '<objreal ref="1">', case="cylinder_entry_2d")
    with pytest.raises(DsphError, match="refmotion=0"):
        read_casexml(p)


MINIMAL = """<case>
 <execution>
  <parameters>
   <parameter key="Visco" value="0.01"/> <parameter key="TimeMax" value="0.05"/>
   <parameter key="TimeOut" value="0.01"/>
  </parameters>
  <particles np="3391" nb="2041" nbf="1941" mkboundfirst="11" mkfluidfirst="1">
   <fixed mkbound="0" begin="0" count="1941"/>
   <floating mkbound="1" begin="1941" count="100">
    <massbody value="1.5"/> <masspart value="0.001"/> <center x="0.1" y="0.2" z="0.3"/>
    <inertia x="0.01" y="0.02" z="0.03"/> <velini x="0.5" y="0" z="0"/>
   </floating>
   <fluid mkfluid="0" begin="2041" count="1350"/>
  </particles>
  <constants>
   <data2d value="false"/> <gravity x="0" y="0" z="-9.81"/> <cflnumber value="0.2"/>
   <gamma value="7"/> <rhop0 value="1000"/> <dp value="0.01"/> <h value="0.015"/>
   <b value="100000"/> <massbound value="0.001"/> <massfluid value="0.001"/>
  </constants>
 </execution>
</case>
"""


def test_minimal_case_xml_of_the_spec(tmp_path):
    """bi4-and-tools.md §3.7: the smallest Case.xml the solver accepts (no casedef, no mk attributes,
    old velini name) reads, resolves to defaults and survives a write/read round trip."""
    p = tmp_path / "Case.xml"
    p.write_text(MINIMAL)
    c = read_casexml(p)
    assert (c.np, c.nfixed, c.nfloat, c.nfluid, c.dim) == (3391, 1941, 100, 1350, 3)
    assert [b.mk for b in c.blocks] == [11, 12, 1]
    f = c.floatings[0].floating
    np.testing.assert_array_equal(f.inertia, np.diag([0.01, 0.02, 0.03]))
    assert f.linearvelini == (0.5, 0.0, 0.0)
    r = c.resolved_parameters()
    assert (r["StepAlgorithm"], r["Kernel"], r["TimeMax"]) == (1, 2, 0.05)
    out = tmp_path / "again.xml"
    c.write(out)
    again = read_casexml(out)
    assert again.to_string() == c.to_string() and again.constants == c.constants
    assert again.floatings[0].floating.linearvelini == (0.5, 0.0, 0.0)
    assert '<inertia x="0.01" y="0.02" z="0.03" units_comment="kg*m^2" />' in c.to_string()


def test_properties_block_kept(tmp_path):
    props = ('<properties><property name="steel"><Young_Modulus value="2e11" /></property>'
             '<links><link mkbound="0" property="steel" /></links></properties>')
    p, _ = _broken(tmp_path, '<fluid mkfluid="0" mk="1" begin="772" count="2970" />',
                   f'<fluid mkfluid="0" mk="1" begin="772" count="2970" />{props}')
    c = read_casexml(p)
    assert c.properties.find("property").get("name") == "steel"
    out = tmp_path / "again.xml"
    c.write(out)
    assert read_casexml(out).properties.find("links/link").get("property") == "steel"
