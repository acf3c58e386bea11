"""The ``dualsphysics`` command line: outputs of a short run, option handling, refusals, aborts."""
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import FIXTURES, REPO
from dsph.files import read_case_bi4, read_part, read_part_head, read_part_info, write_case_bi4
from solver.cli import main


@pytest.fixture()
def dambreak(tmp_path):
    for ext in ("xml", "bi4"):
        src = FIXTURES / "gencase" / "dambreak_2d" / f"Case.{ext}"
        (tmp_path / f"Case.{ext}").write_bytes(src.read_bytes())
    return tmp_path


def test_short_run_writes_every_output(dambreak, capsys):
    out = dambreak / "out"
    assert main([str(dambreak / "Case"), str(out), "-nsteps:12", "-tout:0.0005", "-ompthreads:1",
                 "-symplectic", "-ddtvalue:0.05", "-viscoart:0.05", "-saveposdouble:1"]) == 0
    text = (out / "Run.out").read_text()
    # option overrides reach the run (the DDT kind stays the case's: its pass variant is the suite's)
    for needle in ('StepAlgorithm="Symplectic"', "Visco=0.05", "DensityDiffusionValue=0.05",
                   "Cs0=", "DtIni=", "Compile/cache-load time", "Finished execution (code=0)."):
        assert needle in text, needle
    assert "Finished execution (code=0)." in capsys.readouterr().out   # Run.out is echoed
    # memory as 5.4 reports it ("Initial allocated memory in CPU: 487,252 (0.46 MiB)  (6 particle
    # arrays)", "CPU Memory....: 682,228 (0.65 MiB)"), with the bytes per allocated particle
    m = re.search(r"Initial allocated memory in CPU: ([0-9,]+) \(([0-9.]+) MiB\)  \(\d+ particle arrays, "
                  r"([0-9.]+) bytes per particle\)", text)
    total = int(m.group(1).replace(",", ""))
    assert float(m.group(2)) == pytest.approx(total / 2 ** 20, abs=0.005)
    assert float(m.group(3)) == pytest.approx(total / 5351, abs=0.05)
    assert re.search(r"CPU Memory\.+: [0-9,]+ \([0-9.]+ MiB\)\n", text)
    assert re.search(r"CPU Memory per particle\.+: [0-9.]+ bytes\n", text)
    info = read_part_info(out / "data" / "PartInfo.ibi4")
    assert [p.cpart for p in info.parts] == list(range(len(info.parts)))
    assert info.parts[-1].step == 12
    last = read_part(out / "data" / f"Part_{len(info.parts) - 1:04d}.bi4")
    assert last.pos_double and last.np == 5351
    assert read_part_head(out / "data" / "Part_Head.ibi4").visco_value == pytest.approx(0.05)
    assert (out / "data" / "PartOut_000.obi4").is_file()
    runparts = pd.read_csv(out / "RunPARTs.csv", sep=";", thousands=",", comment="#").dropna()
    assert int(runparts["Steps"].sum()) == 12
    run = pd.read_csv(out / "Run.csv", sep=";", thousands=",")
    assert run["Steps"].iloc[0] == 12 and "Symplectic" in run["Configuration"].iloc[0]
    assert not list(out.glob("**/.*.tmp"))          # every file was renamed into place


BAD_OPTIONS = [("-gpu", "GPU"), ("-mdbc", "mDBC"), ("-shifting:fulladv", "advanced shifting"),
               ("-vres", "variable resolution"), ("-bogus", "unrecognised"), ("-ompthreads:x", "integer")]


@pytest.mark.parametrize("opt, msg", BAD_OPTIONS)
def test_bad_or_unsupported_option_is_one_line(dambreak, capsys, opt, msg):
    assert main([str(dambreak / "Case"), str(dambreak / "out"), opt]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("dualsphysics: ") and msg in err[0]


@pytest.mark.parametrize("gauge, msg", [
    ("mesh", "mesh: not supported yet (supported: swl, velocity, maxz, force)"),
    ("probe", "probe: unknown gauge (supported: swl, velocity")])
def test_unsupported_gauge_is_refused(dambreak, capsys, gauge, msg):
    """A gauge the solver cannot compute stops the run before it starts (no run without it)."""
    xml = dambreak / "Case.xml"
    text = xml.read_text()
    xml.write_text(text.replace("</gauges>", f'<{gauge} name="g" /></gauges>', 1))
    assert main([str(dambreak / "Case"), str(dambreak / "out"), "-nsteps:2"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Case.xml:" in err[0] and msg in err[0], err
    assert not (dambreak / "out" / "data" / "Part_0000.bi4").exists()


def test_help_and_python_m():
    r = subprocess.run([sys.executable, "-m", "solver", "-h"], capture_output=True, text=True, cwd=REPO,
                       timeout=120)
    assert r.returncode == 0
    for opt in ("-ompthreads", "-nsteps", "-tmax", "-viscoart", "-ddt", "-partbegin", "-sv"):
        assert opt in r.stdout


def test_missing_case_file(tmp_path, capsys):
    assert main([str(tmp_path / "Nope"), str(tmp_path)]) == 1
    assert "Nope.xml" in capsys.readouterr().err


def test_nan_aborts_with_diagnostic_and_keeps_part0(dambreak, capsys):
    """A fluid particle with zero density gives an infinite acceleration: the run stops at once."""
    data = read_case_bi4(dambreak / "Case.bi4")
    rho = data.rhop.copy()
    rho[1000] = 0.0
    write_case_bi4(dambreak / "Case.bi4", data.head, data.idp, data.pos, data.vel, rho)
    assert main([str(dambreak / "Case"), str(dambreak / "out"), "-nsteps:5"]) == 1
    err = capsys.readouterr().err
    assert "NaN or infinite" in err
    assert "ABORTED" in (dambreak / "out" / "Run.out").read_text()
    assert read_part(dambreak / "out" / "data" / "Part_0000.bi4").np == 5351


def test_restart_from_part(dambreak):
    """-partbegin continues from a saved part with its time and SymplecticDtPre (Symplectic is a
    one-step method: with double positions the continuation is exact); the step count starts
    again at 0, as DualSPHysics 5.4 (JSph::InitRun: Nstep=0)."""
    out = dambreak / "out"
    opts = ["-tmax:0.002", "-tout:0.001", "-ompthreads:1", "-symplectic", "-saveposdouble:1"]
    assert main([str(dambreak / "Case"), str(out), *opts]) == 0
    first = read_part(out / "data" / "Part_0001.bi4")
    out2 = dambreak / "out2"
    assert main([str(dambreak / "Case"), str(out2), *opts, "-partbegin:1", str(out / "data")]) == 0
    a = read_part(out / "data" / "Part_0002.bi4")
    b = read_part(out2 / "data" / "Part_0002.bi4")
    assert b.step == a.step - first.step and first.step < a.step
    np.testing.assert_allclose(b.pos[np.argsort(b.idp)], a.pos[np.argsort(a.idp)], atol=1e-9)


def test_results_do_not_depend_on_thread_count(dambreak, thread_counts):
    """prange over target particles, fixed neighbour order, no atomics: Part files are byte-identical
    with 1 and 2 threads (they hold no run times, as DualSPHysics' -nortimes default)."""
    for nt in (1, 2):
        assert main([str(dambreak / "Case"), str(dambreak / f"out{nt}"), "-nsteps:25", "-tout:0.001",
                     f"-ompthreads:{nt}"]) == 0
        assert f"(Threads:{nt})" in (dambreak / f"out{nt}" / "Run.out").read_text()
    assert {1, 2} <= set(thread_counts)
    parts = sorted((dambreak / "out1" / "data").glob("Part_*.bi4"))
    assert len(parts) >= 2
    for f in parts:
        assert f.read_bytes() == (dambreak / "out2" / "data" / f.name).read_bytes(), f.name


def test_the_vtk_package_is_loaded_only_to_write_vtk(dambreak, tmp_path):
    """Importing vtk costs about half a second of start-up: a run loads it only with -sv:vtk or
    gauges with savevtkpart (the dambreak case's gauges have it; a copy without it)."""
    code = ("import sys; from solver.cli import main; "
            "rc = main(sys.argv[1:]); print(rc, 'vtk' in sys.modules)")
    plain = tmp_path / "plain"
    plain.mkdir()
    (plain / "Case.bi4").write_bytes((dambreak / "Case.bi4").read_bytes())
    xml = (dambreak / "Case.xml").read_text()
    assert '<savevtkpart value="true"' in xml
    (plain / "Case.xml").write_text(xml.replace('<savevtkpart value="true"', '<savevtkpart value="false"'))
    for case, sv, loaded in ((plain, "binx", False), (plain, "binx,vtk", True), (dambreak, "binx", True)):
        argv = [str(case / "Case"), str(tmp_path / f"{case.name}_{sv}"), "-nsteps:1", f"-sv:{sv}",
                "-ompthreads:1"]
        r = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, cwd=REPO)
        assert r.stdout.split()[-2:] == ["0", str(loaded)], r.stderr[-2000:]
