"""The `vbi` command: every bad input of issue 10 gives one or two lines naming the file, key or
option, the value and what is allowed, with exit status 2 (the FMU's own message as the cause);
--debug gives the traceback; every option has a help text; nothing is written into docs/."""
from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from vbi.cli import build_parser
from vbi.cli import main as vbi
from vbi.errors import UserError

SEGMENTS = '[[segment]]\na0 = -2.0\nuntil_speed = 20.0\n[[segment]]\na0 = 0.0\n'


def run_scenario(tmp_path, capsys, text: str, fmu_path, *extra):
    (tmp_path / "s.toml").write_text(text)
    rc = vbi(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path), "--quiet",
              "--no-plots", "--out", str(tmp_path / "o"), *extra])
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("text, message", [
    # a misspelt variable
    ('[parameters]\n"vehicle.vo" = 40.0\n' + SEGMENTS,
     "[parameters]: 'vehicle.vo' is not a variable of the FMU (did you mean 'vehicle.v0'?)"),
    # an output is not a parameter
    ('[parameters]\n"vehicle.x" = 4.0\n' + SEGMENTS, "'vehicle.x' is an output, not a parameter"),
    # integers must be integers: 3.7 would build 3 spans with the exit event of a 148 m deck
    ('[parameters]\n"bridge.nSpans" = 3.7\n' + SEGMENTS,
     '"bridge.nSpans" = 3.7: needs an integer (e.g. 3)'),
    ('[parameters]\n"bridge.nSpans" = 2.5\n' + SEGMENTS,
     '"bridge.nSpans" = 2.5: needs an integer (e.g. 2)'),
    ('[parameters]\n"contact.continuous" = 1\n' + SEGMENTS,
     '"contact.continuous" = 1: needs true or false'),
    # a missing drive-cycle CSV
    ('[drive_cycle]\nfile = "nope.csv"\n', "drive-cycle file"),
    ('[drive_cycle]\nfile = "c.csv"\nkind = "sped"\n', "kind = 'sped': allowed 'a0'"),
    # an unknown segment key, with a suggestion
    ('[[segment]]\na0 = -2.0\nuntill_speed = 3.0\n',
     "[[segment]] 1: unknown key 'untill_speed' (did you mean 'until_speed'?)"),
    ('[parameters]\n"vehicle.v0" = 30.0\n[[segmnt]]\na0 = 1.0\n',
     "unknown key 'segmnt' (did you mean 'segment'?)"),
    ('[stop]\ntiem = 3.0\n' + SEGMENTS, "[stop]: unknown key 'tiem' (did you mean 'time'?)"),
    # a bad number
    ('[[segment]]\na0 = "fast"\n', "[[segment]] 1: a0 = 'fast': needs a number"),
    ('[[segment]]\na0 = nan\n', "a0 = nan: needs a finite number"),
    # broken TOML
    ('[[segment]\na0 = 1\n', "not valid TOML: Expected ']]'"),
    # stop before start
    ('[stop]\ntime = -1.0\n' + SEGMENTS, "[stop] time = -1.0: must be > 0"),
    ('[output]\ninterval = 0\n' + SEGMENTS, "[output] interval = 0: must be > 0"),
    ('[[segment]]\na0 = -2.0\nuntil_speed = -5.0\n[[segment]]\na0 = 0.0\n',
     "until_speed = -5.0: must be >= 0"),
    ('[[segment]]\na0 = 0.0\nuntil_speed = 5.0\n[[segment]]\na0 = 1.0\n',
     "a0 = 0 never changes the speed"),
    ('[[segment]]\na0 = -1.0\n[[segment]]\na0 = 0.0\n', "[[segment]] 1 has no end"),
])
def test_scenario_mistakes(tmp_path, capsys, fmu_path, text, message):
    (tmp_path / "c.csv").write_text("time,v\n0,30\n1,20\n")
    rc, err = run_scenario(tmp_path, capsys, text, fmu_path)
    assert rc == 2
    assert message in err, err
    assert str(tmp_path / "s.toml") in err or "c.csv" in err or "nope.csv" in err, err
    assert err.count("\n") <= 2, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("csv_text, message", [
    ("time,a0\n0,1\n1,x\n", "line 3: '1,x' is not all numbers"),
    ("time,speed\n0,1\n1,2\n", "header 'time,speed'; kind = 'a0' needs the columns time,a0"),
    ("time,a0\n1,1\n0,2\n", "time must start at >= 0 and not decrease"),
    ("time,a0\n0,1\n", "at least two rows"),
])
def test_drive_cycle_file_mistakes(tmp_path, capsys, fmu_path, csv_text, message):
    (tmp_path / "c.csv").write_text(csv_text)
    rc, err = run_scenario(tmp_path, capsys, '[drive_cycle]\nfile = "c.csv"\n', fmu_path)
    assert rc == 2 and message in err and "c.csv" in err, err


def test_fmu_range_error_shows_the_fmus_message(tmp_path, capsys, fmu_path):
    """The FMU's own message is the cause, in two lines, not 25 lines of traceback."""
    rc, err = run_scenario(tmp_path, capsys, '[parameters]\n"vehicle.m1" = -1.0\n' + SEGMENTS,
                           fmu_path)
    assert rc == 2
    line1, line2 = err.strip().splitlines()
    assert "the FMU refused the settings of" in line1 and "s.toml" in line1
    assert line2.startswith("  cause:") and "vehicle.m1 = -1" in line2 and "range" in line2


def test_debug_shows_the_traceback(tmp_path, capsys, fmu_path):
    with pytest.raises(UserError, match="did you mean 'vehicle.v0'"):
        run_scenario(tmp_path, capsys, '[parameters]\n"vehicle.vo" = 40.0\n' + SEGMENTS,
                     fmu_path, "--debug")


@pytest.mark.parametrize("argv, message", [
    (["simulate", "no/such.toml"], "scenario file no/such.toml not found"),
    (["simulate", "ex2_cse3"], "nor a paper case (did you mean 'ex2_case3'?)"),
    (["cases", "ex2_cse3"], "case 'ex2_cse3' unknown (did you mean 'ex2_case3'?)"),
    (["simulate", "ex2_case3", "--fmu", "no/such.fmu"], "FMU no/such.fmu (--fmu) not found"),
    (["sweep", "--serial", "--decel", "0", "--v0", "20", "--x-brake", "0"],
     "--decel 0: the deceleration must be > 0 m/s2"),
    (["sweep", "--serial", "--v0", "0"], "--v0 0: the speed must be > 0 m/s"),
    (["sweep", "--serial", "--decel", "-2"], "--decel -2: the deceleration must be > 0"),
    (["sweep", "--v0", "20,abc"], "argument --v0: 'abc' is not a number"),
    (["sweep", "--seeds", "1.5"], "argument --seeds: '1.5' is not an integer"),
    (["sweep", "--workers", "0"], "argument --workers: 0 must be >= 1"),
    (["sweep", "--x-brake", "130", "--serial"], "--x-brake 130: must be in [0, 120) m"),
    (["figures", "--semi-dir", "no/such"], "--semi-dir no/such: ex1-1_semi.csv"),
    (["controller", "stop", "--v0", "nan"], "argument --v0: 'nan' is not a finite number"),
    (["cosim", "--step", "0"], "--step 0: the macro step must be > 0 s"),
])
def test_option_mistakes(argv, message, capsys, fmu_path, monkeypatch, tmp_path):
    monkeypatch.setenv("VBI_FMU", str(fmu_path))
    monkeypatch.chdir(ROOT)  # the paper cases of the checkout
    try:
        rc = vbi(argv)
    except SystemExit as e:  # argparse's usage errors
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2 and message in err, err
    assert err.count("\n") <= 2, err


def test_wrong_scheduler_is_reported_within_the_timeout(capsys, fmu_path):
    import time
    t0 = time.perf_counter()
    rc = vbi(["sweep", "--fmu", str(fmu_path), "--scheduler", "tcp://127.0.0.1:9",
              "--timeout", "1", "--v0", "20", "--decel", "2", "--x-brake", "0"])
    err = capsys.readouterr().err
    assert rc == 2 and "--scheduler tcp://127.0.0.1:9: no dask scheduler answered" in err, err
    assert time.perf_counter() - t0 < 15  # not 30 s, and before the static reference runs


def _actions(parser: argparse.ArgumentParser, path=()):
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for name, sub in a.choices.items():
                yield from _actions(sub, path + (name,))
        else:
            yield path, a


def test_every_option_has_a_help_text():
    parser = build_parser()
    seen = set()
    for path, a in _actions(parser):
        assert a.help and len(a.help) > 8 and not a.help.endswith((",", "(", " and")), (path, a)
        seen.add(path)
    assert {("simulate",), ("sweep",), ("figures",), ("cases",), ("cosim",),
            ("controller", "stop"), ("controller", "track")} <= seen


@pytest.mark.parametrize("sub", ["simulate", "sweep", "figures", "cases", "cosim",
                                 "controller", "controller stop", "controller track"])
def test_help_of_each_subcommand(sub, capsys):
    with pytest.raises(SystemExit) as e:
        vbi([*sub.split(), "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: vbi {sub}") and "--debug" in out or sub == "controller"


def test_variables_table_help():
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "variables_table.py"),
                          "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "--update-docs" in out.stdout and "MODEL_DESCRIPTION" in out.stdout


def test_no_sys_path_manipulation():
    """The package is imported as installed; nothing edits sys.path."""
    offenders = [str(p.relative_to(ROOT)) for d in ("python", "scripts", "tests", "examples")
                 for p in sorted((ROOT / d).rglob("*.py")) + sorted((ROOT / d).rglob("*.ipynb"))
                 if "sys.path" in p.read_text() and p.name != "test_cli.py"]
    assert offenders == []
