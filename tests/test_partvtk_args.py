"""DualSPHysics option syntax (spec §4.1): -opt files, comments, space splitting, lists, flags."""
from __future__ import annotations

import numpy as np
import pytest

from dsph.errors import DsphError
from dsph.toolargs import OptionReader, parse_int_list, parse_plus_minus


def _opts(argv):
    r = OptionReader(argv)
    out = []
    for o in r:
        out.append((o.name, o.values, r.path(o) if o.name in ("dirdata", "savecsv") else None))
    return out


def test_words_values_paths_and_comments(tmp_path):
    f = tmp_path / "more.txt"
    f.write_text("-SaveCSV out/X\n-onlymk:20  # the cylinder\n")
    got = _opts(["-DirData", "d/data", "-opt", str(f), "-first:2 -last:3", "#ignored",
                 "-onlytype:-all,+fluid#c"])
    assert got == [("dirdata", (), "d/data"), ("savecsv", (), "out/X"), ("onlymk", ("20",), None),
                   ("first", ("2",), None), ("last", ("3",), None), ("onlytype", ("-all,+fluid",), None)]


def test_flags_numbers_and_missing_path():
    r = OptionReader(["-createdirs", "-csvsep:1", "-kcusedummy:0", "-onlypos:0.8:-1:-1:2:1:0.3", "-savecsv"])
    a, b, c, d = list(r)[:4]
    assert a.flag() is True and b.flag() is True and c.flag() is False
    assert d.numbers(6) == [0.8, -1, -1, 2, 1, 0.3]
    with pytest.raises(DsphError, match="expected 3 values"):
        d.numbers(3)
    r = OptionReader(["-savecsv"])
    opt = next(iter(r))
    with pytest.raises(DsphError, match='Parameter "-savecsv" unrecognised or invalid'):
        r.path(opt)
    with pytest.raises(DsphError, match="expected an option"):
        list(OptionReader(["stray"]))


def test_lists():
    (o,) = list(OptionReader(["-onlymk:10-12,20,11"]))
    np.testing.assert_array_equal(parse_int_list(o), [10, 11, 12, 20])
    (o,) = list(OptionReader(["-onlytype:-all,+fluid,moving"]))
    names = ["fixed", "moving", "floating", "fluid"]
    assert parse_plus_minus(o, names, names) == ["moving", "fluid"]
    (o,) = list(OptionReader(["-vars:-bound"]))
    assert parse_plus_minus(o, names, names, {"bound": names[:3]}) == ["fluid"]
    (o,) = list(OptionReader(["-onlymk:5-3"]))
    with pytest.raises(DsphError, match="backwards"):
        parse_int_list(o)
