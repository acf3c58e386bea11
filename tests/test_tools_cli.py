"""What the five tools share through dsph.toolargs: help, -createdirs, -csvsep, -opt files."""
from __future__ import annotations

import pytest

from conftest import FIXTURES
from floatinginfo.cli import main as floatinginfo
from measuretool.cli import main as measuretool
from measuretool.computeforces import main as computeforces
from partvtk.cli import main as partvtk
from partvtk.partvtkout import main as partvtkout

ENTRY = FIXTURES / "solver" / "cylinder_entry_2d" / "data"
FALL = FIXTURES / "solver" / "cylinder_fall_2d" / "data"
DAMBREAK = FIXTURES / "solver" / "dambreak_2d" / "data"
PTS = FIXTURES / "tools" / "cylinder_entry_2d" / "pts.txt"
# (main, program name, arguments before the output path, output option, file it writes)
TOOLS = [
    (partvtk, "partvtk", ["-dirdata", ENTRY, "-last:0"], "-savecsv", "O_0000.csv"),
    (measuretool, "measuretool", ["-dirdata", ENTRY, "-points", PTS], "-savecsv", "O_Press.csv"),
    (computeforces, "computeforces", ["-dirdata", ENTRY, "-onlymk:20"], "-savecsv", "O.csv"),
    (floatinginfo, "floatinginfo", ["-dirdata", FALL], "-savedata", "O_mk60.csv"),
    (partvtkout, "partvtkout", ["-dirdata", DAMBREAK], "-savecsv", "O.csv"),
]


@pytest.mark.parametrize("main,prog,args,save,written", TOOLS)
def test_help_and_no_arguments(capsys, main, prog, args, save, written):
    assert main(["-h"]) == 0
    assert prog in capsys.readouterr().out.lower()
    assert main([]) == 1                                   # usage, but a failed run for scripts
    assert capsys.readouterr().out.strip()


@pytest.mark.parametrize("main,prog,args,save,written", TOOLS)
def test_createdirs_0_refuses_a_missing_folder(tmp_path, capsys, main, prog, args, save, written):
    out = tmp_path / "missing" / "O"
    assert main([str(a) for a in args] + ["-createdirs:0", save, str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(prog + ": ") and "missing" in err[0], err
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("main,prog,args,save,written", TOOLS)
def test_csvsep_and_options_from_a_file(tmp_path, main, prog, args, save, written):
    """``-opt <file>`` ('#' comments) gives the same run as the options on the command line."""
    argv = [str(a) for a in args]
    assert main(argv + ["-csvsep:1", save, str(tmp_path / "a" / "O")]) == 0
    opt = tmp_path / "opts.txt"
    opt.write_text("# options of this run\n" + "\n".join(argv) + "\n-csvsep:1  # comma\n")
    assert main(["-opt", str(opt), save, str(tmp_path / "b" / "O")]) == 0
    a, b = (tmp_path / d / written for d in "ab")
    assert a.read_bytes() == b.read_bytes()
    first = a.read_text().splitlines()[0]
    assert ";" not in first and first.count(",") >= 2
