"""``-evars:Name=value:Name2=value`` (spec gencase-xml.md §1.4, §10.1): command-line values replace the
Def file's ``newvarcte``/``newvar`` definitions.

The reference is the real GenCase output of the fixture ``cylinder_entry_2d``: the Def file with other
values for its variables, corrected back with ``-evars``, must give that case again.
"""
from __future__ import annotations

import pytest

from conftest import FIXTURES
from dsph import bi4
from dsph.casexml import read_casexml
from gencase.cli import main

CASE = FIXTURES / "gencase" / "cylinder_entry_2d"
DEF = CASE / "CaseCylinderEntry2D_Def.xml"
# the fixture's variable lines and the same lines with other values (water depth, entry speed)
ORIGINAL = ('<newvarcte tankL="1.0" tankH="0.5" depth="0.3" _rem="tank and water" />',
            '<newvarcte cylZ="depth+gap0+cylR" vEntry="5.0" tEnd="0.04" _rem="derived values" />')
CHANGED = ('<newvarcte tankL="1.0" tankH="0.5" depth="0.2" _rem="tank and water" />',
           '<newvarcte cylZ="depth+gap0+cylR" vEntry="2.5" tEnd="0.04" _rem="derived values" />')
EVARS = "-evars:depth=0.3:vEntry=5.0"


@pytest.fixture(autouse=True)
def _fixed_date(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1800000000")  # Case.xml's date, else the file's mtime


def _write(folder, text):
    folder.mkdir()
    path = folder / DEF.name
    path.write_text(text)
    return path


def _gencase(definition, out, *args):
    assert main([str(definition), str(out / "Case"), *args]) == 0
    return out


def _same_as_real_gencase_bi4(path):
    ours = bi4.read_bi4(path)
    ours.set("AppName", bi4.TYPE_TEXT, bi4.read_bi4(CASE / "Case.bi4").get("AppName"))
    bi4.write_bi4(path, ours)
    return path.read_bytes() == (CASE / "Case.bi4").read_bytes()


def test_evars_equals_the_value_in_the_file(tmp_path):
    text = DEF.read_text()
    changed = text
    for old, new in zip(ORIGINAL, CHANGED):
        assert old in changed
        changed = changed.replace(old, new)
    in_file = _gencase(_write(tmp_path / "a", text), tmp_path / "oa")
    other = _gencase(_write(tmp_path / "b", changed), tmp_path / "ob")
    by_evars = _gencase(_write(tmp_path / "c", changed), tmp_path / "oc", EVARS)
    # the changed file alone is another case (shallower water, slower body) ...
    assert (other / "Case.bi4").read_bytes() != (in_file / "Case.bi4").read_bytes()
    assert read_casexml(other / "Case.xml").uservars_values()["vEntry"] == 2.5
    # ... and -evars gives back the file's values: the same Case.xml and Case.bi4
    assert (by_evars / "Case.xml").read_bytes() == (in_file / "Case.xml").read_bytes()
    assert (by_evars / "Case.bi4").read_bytes() == (in_file / "Case.bi4").read_bytes()
    assert "-evars" in (by_evars / "Case.out").read_text()
    # which is the real GenCase's case (blocks, positions, densities)
    assert _same_as_real_gencase_bi4(by_evars / "Case.bi4")


def test_evars_in_constants_and_undefined_names(tmp_path):
    """``#`` constants may use -evars and <predefinition> variables; a name the file never defines
    is defined beforehand, with a warning."""
    fixed = '<speedsystem value="5" auto="false" units_comment="m/s" />'
    text = DEF.read_text()
    assert fixed in text
    text = text.replace(fixed, '<speedsystem value="#vSys" auto="false" />') \
        .replace('<coefsound value="10" />', '<coefsound value="#kSound" />') \
        .replace("<geometry>", '<geometry><predefinition><newvarcte vSys="1" /></predefinition>', 1)
    out = _gencase(_write(tmp_path / "a", text), tmp_path / "o", "-evars:vSys=5:kSound=10")
    ref, got = read_casexml(CASE / "Case.xml"), read_casexml(out / "Case.xml")
    for name in ("h", "b", "massbound", "massfluid"):
        assert getattr(got.constants, name) == pytest.approx(getattr(ref.constants, name), rel=1e-9)
    log = (out / "Case.out").read_text()
    assert "variable 'kSound' is not defined" in log and "'vSys'" not in log.split("WARNING")[-1]
    assert _same_as_real_gencase_bi4(out / "Case.bi4")
    assert main([str(tmp_path / "a" / DEF.name), str(tmp_path / "o2" / "Case"), "-evars:vSys=5"]) == 1


def test_setvar_still_applies_and_later_option_wins(tmp_path):
    text = DEF.read_text().replace(ORIGINAL[1], CHANGED[1] + '<setvar vEntry="vEntry*2" />')
    out = _gencase(_write(tmp_path / "a", text), tmp_path / "o", "-evars:vEntry=1", "-evars:vEntry=4")
    assert read_casexml(out / "Case.xml").uservars_values()["vEntry"] == 8.0
