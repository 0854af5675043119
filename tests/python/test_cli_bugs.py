"""Bugs of issue 17, items 15-19: files written where they should not be, temporary folders
left behind, inputs that failed late or with a bare message."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

from vbi.cli import build_parser
from vbi.cli import main as vbi

END = "[[segment]]\na0 = 0.0\n[stop]\ntime = 0.05\n"


def run(argv, capsys):
    try:
        rc = vbi(argv)
    except SystemExit as e:
        rc = e.code
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize("name", ["../../escape", "../x", "/tmp/abs", "a/b", "..", ".hidden",
                                  "a\\\\b", "", "a/../../b"])
def test_scenario_name_cannot_leave_out(tmp_path, capsys, fmu_path, name):
    """15: the name becomes a file name only once checked: no separators, no '..'."""
    work = tmp_path / "w"
    work.mkdir()
    (work / "s.toml").write_text(f'name = "{name}"\n' + END)
    before = set(tmp_path.rglob("*"))
    rc, _, err = run(["simulate", str(work / "s.toml"), "--fmu", str(fmu_path), "--no-plots",
                      "--out", str(work / "out")], capsys)
    assert rc == 2 and "it names the output files" in err, err
    assert set(tmp_path.rglob("*")) == before


def test_missing_controller_fmu_builds_nothing(tmp_path, capsys, fmu_path):
    """16: --controller that does not exist: an error before anything is built or written."""
    mine = tmp_path / "path" / "mine.fmu"
    rc, _, err = run(["cosim", "--fmu", str(fmu_path), "--controller", str(mine), "--out",
                      str(tmp_path / "out")], capsys)
    assert rc == 2 and f"--controller {mine}: no such FMU" in err, err
    assert list(tmp_path.iterdir()) == []


def vbi_temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("vbi_"))


@pytest.fixture
def own_tmp(tmp_path, monkeypatch):
    """A temporary folder of this test's own, for this process and the dask workers."""
    d = tmp_path / "tmp"
    d.mkdir()
    monkeypatch.setenv("TMPDIR", str(d))
    monkeypatch.setattr(tempfile, "tempdir", str(d))
    return d


SMALL = ["--v0", "20", "--decel", "6", "--x-brake", "80", "--quiet"]


@pytest.mark.parametrize("how, extra, rc_want", [
    ("refused", ["--serial", "--x-brake", "500"], 2),
    ("serial", ["--serial", "--seeds", "1,2"], 0),
    ("dask", ["--workers", "1"], 0),
])
def test_sweep_leaves_no_temporary_folder(own_tmp, tmp_path, capsys, fmu_path, how, extra,
                                          rc_want):
    """17: no extracted FMU (vbi_fmu_*, vbi_sweep_*) nor package archive (vbi_pkg_*) is left
    in the temporary folder, whether the run is refused, serial or on dask workers.
    18: with Gd = 0 the seeds give the same road: one seed is run, and that is said."""
    assert vbi_temporaries(own_tmp) == []
    rc, out, err = run(["sweep", "--fmu", str(fmu_path), "--out", str(tmp_path / "o"), *SMALL,
                        *extra], capsys)
    assert rc == rc_want, err
    assert vbi_temporaries(own_tmp) == []
    if how == "serial":
        assert ("warning: --seeds 1,2: a smooth road (--Gd 0) is the same for every seed; "
                "running seed 1 only") in err, err
        assert "1 points (serial)" in out, out


def test_negative_number_with_exponent_is_a_value():
    """18: --Gd -1e-6 (not only --Gd=-1e-6) reaches the command's own check."""
    assert build_parser().parse_args(["sweep", "--Gd", "-1e-6"]).Gd == -1e-6


@pytest.mark.parametrize("argv, message", [
    (["cases", "ex2_case3", "--interval", "0"],
     "--interval 0: the output interval must be > 0 s and at most the case's duration"),
    (["simulate", "ex2_case3", "--out", "/dev/null/x"],
     "--out /dev/null/x: /dev/null is a file, not a folder, so the folder cannot be created"),
    (["cases", "ex2_case3", "--out", "/dev/null/x"], "/dev/null is a file, not a folder"),
    (["simulate", "scenarios"], "scenario scenarios is a folder, not a scenario file (.toml)"),
])
def test_late_or_bare_errors_name_the_input(argv, message, capsys, fmu_path, monkeypatch):
    """18: each named before any work, in one line."""
    from conftest import ROOT
    monkeypatch.setenv("VBI_FMU", str(fmu_path))
    monkeypatch.chdir(ROOT)
    rc, _, err = run(argv, capsys)
    assert rc == 2 and message in err, err
    assert err.count("\n") == 1, err


def test_no_progress_bar_when_stderr_is_not_a_terminal(tmp_path, capsys, fmu_path):
    """18: a run long enough for the bar (over 1 s of wall time), stderr captured: no bar."""
    (tmp_path / "s.toml").write_text('[[segment]]\na0 = 0.0\n[stop]\ntime = 20.0\n')
    rc, _, err = run(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path),
                      "--no-plots", "--out", str(tmp_path / "o")], capsys)
    assert rc == 0 and err == "", err


def test_relative_profile_file_is_read_next_to_the_scenario(tmp_path, capsys, fmu_path):
    """19: road.profileFile = "bump.csv" is the file beside the scenario: with a 2 cm bump at
    x = 20 m and a flat road elsewhere, the front contact force equals the smooth road's until
    the front axle reaches the bump and departs from it after; a missing file names the
    folder it was looked for in."""
    (tmp_path / "bump.csv").write_text("x,r\n-50,0\n19.5,0\n20,0.02\n20.5,0\n300,0\n")
    text = ('name = "{name}"\n[parameters]\n{profile}"vehicle.v0" = 20.0\n[[segment]]\n'
            'a0 = 0.0\n[stop]\ntime = 1.5\n')
    runs = {}
    for name, profile in (("flat", ""), ("bump", '"road.profileFile" = "bump.csv"\n')):
        (tmp_path / "s.toml").write_text(text.format(name=name, profile=profile))
        rc, _, err = run(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path),
                          "--quiet", "--no-plots", "--out", str(tmp_path / "o")], capsys)
        assert rc == 0, err
        runs[name] = np.genfromtxt(tmp_path / "o" / f"{name}.csv", delimiter=",", names=True,
                                   deletechars="")
    flat, bump = runs["flat"], runs["bump"]
    static = (1e3 + 18e3 * 7.0 / 14.0) * 9.81
    before = flat["time"] < 19.5 / 20.0  # the front axle reaches the bump's foot
    diff = np.abs(bump["contact.R1"] - flat["contact.R1"])
    assert np.max(diff[before]) <= 1e-9 * static
    assert np.max(diff[~before]) > 0.1 * static
    (tmp_path / "s.toml").write_text(text.format(name="x", profile='"road.profileFile" = '
                                                 '"nope.csv"\n'))
    rc, _, err = run(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path), "--quiet",
                      "--no-plots", "--out", str(tmp_path / "o")], capsys)
    assert rc == 2 and f"{tmp_path / 'nope.csv'} not found (a relative name is read from the " \
        "scenario file's folder)" in err, err


BLOCK_EXTRAS = """
import sys
for name in ('matplotlib', 'dask', 'distributed', 'pythonfmu'):
    sys.modules[name] = None  # as if not installed: importing it raises ModuleNotFoundError
from vbi.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.parametrize("argv, rc_want, said", [
    (["cases"], 0, None),
    (["cases", "ex1_case1", "--out", "{tmp}"], 0, "vbi cases: warning: no plots: matplotlib is not installed "
     "(pip install 'vehicle-bridge[plots]'); the CSV and JSON are written"),
    (["simulate", "ex1_case1", "--quiet", "--out", "{tmp}"], 0, "vbi simulate: warning: no plots: matplotlib"),
    (["controller", "stop", "--out", "{tmp}"], 0, "vbi controller: warning: no plots: matplotlib"),
    (["sweep", "--v0", "20", "--decel", "6", "--x-brake", "80", "--out", "{tmp}"], 2,
     "vbi sweep: error: a sweep on dask needs distributed, which is not installed: pip install "
     "'vehicle-bridge[sweeps]' (or use --serial)"),
    (["cosim", "--out", "{tmp}"], 2, "vbi cosim: error: building the controller FMU needs pythonfmu, which is not "
     "installed: pip install 'vehicle-bridge[controllers]' (or give --controller FMU)"),
    (["figures", "--figures", "{tmp}"], 2, "vbi figures: error: vbi figures needs matplotlib, which is not installed: "
     "pip install 'vehicle-bridge[plots]'"),
])
def test_core_commands_without_the_extras(tmp_path, fmu_path, argv, rc_want, said):
    """23: without matplotlib, dask and pythonfmu (as `pip install .` leaves them out), the core
    commands run and say which plots they skip; the others say which extra to install."""
    import subprocess
    import sys

    from conftest import ROOT
    argv = [a.format(tmp=tmp_path) for a in argv]
    out = subprocess.run([sys.executable, "-c", BLOCK_EXTRAS, *argv], capture_output=True, text=True, cwd=ROOT,
                         env={"VBI_FMU": str(fmu_path), "PATH": "/usr/bin:/bin"})
    assert out.returncode == rc_want, out.stderr
    assert "Traceback" not in out.stderr
    if said is not None:
        assert said in out.stderr, out.stderr
        assert out.stderr.count("\n") == 1, out.stderr


def test_dask_worker_threads_extract_the_fmu_once(own_tmp, fmu_path):
    """17: two points at once on one worker with two threads: one extraction, removed after."""
    from dask.distributed import Client, LocalCluster

    from vbi import sweep
    points = sweep.grid([20.0, 30.0], [4.0], [40.0], [1], 0.0)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        sweep.run_dask(fmu_path.read_bytes(), points, {}, client, progress=False)
        assert vbi_temporaries(own_tmp) == []
