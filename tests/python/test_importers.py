"""The FMU in two FMI 2.0 masters besides fmpy, libcosim (libcosimpy, FMI Library inside) and
Ecos (ecospy, fmi4c inside), and fmu-manipulation-toolbox's `fmutool -check` (docs/importers.md).

ex2 case 3 (v0 = 40 m/s, a0 = -5 m/s2 until t = 2 s, then 0) runs in each master with the same
start values and a 1 ms step; a0 is set from Python before the step that starts at t = 2 s, the
step from which fmpy's `simulate_fmu` applies the input table's right-hand value. Both masters
are fixed-step, so they stop at the last 1 ms grid point before the case's end, 4.633 s (fmpy's
last, shortened step to 4.6333 s has no counterpart; every other fmpy row is compared).

What the numbers are: the masters agree with the fmpy run to round-off, but not bit for bit,
because each forms the step size h of fmi2DoStep differently in its last bits:
  fmpy      t_n = n * 0.001,          h = t_{n+1} - t_n (off 0.001 by up to 5.5e-16 s)
  libcosim  t_n = (n * 10^6 ns) / 1e9, h = t_{n+1} - t_n (the same, other last bits)
  Ecos      t_{n+1} = t_n + 0.001,    h = 0.001 exactly
The FMU integrates the averaged motion with h, so x(t) ends up differing from fmpy's by 3e-14 m
(libcosim) and 3e-11 m (Ecos), a time shift of about 1 ps at most, which the stiff contact
springs (1 kHz wheel modes) turn into relative differences of 6e-11 (libcosim) and 2.4e-9
(Ecos) of a channel's peak, on the deck accelerations. test_difference_is_the_step_size_rounding
proves it: the FMU driven call by call through FMU2Slave with a master's own (t, h) sequence
equals that master's result bit for bit. A one-step lag of the a0 switch instead would differ
by >= 8.8e-5 of every channel's peak (test_tolerance_detects_a_one_step_input_lag).

A slot build (conftest's slot_fmu_path, 3 vehicle slots, 5 sensors) goes through the same
comparison and log check with importers_support.TWO_VEHICLES: two two-axle vehicles with their
own x0, v0 and a0 schedules on the deck together, 3 s in 1 ms steps; there the masters pass the
FMU its resources folder, from which it reads the build (resources/build.toml). The same rule
holds and the same tolerances: measured libcosim 9.4e-11 and Ecos 7.3e-11 of a channel's peak
(docs/importers.md), each again its own (t, h) replayed bit for bit. `fmutool -check` passes on
both FMUs.

Nothing is skipped: a missing package or system library (libtbb12 for ecospy, installed by
scripts/install_system_deps.sh) fails with its ImportError / OSError.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu

import importers_support as S
from vbi import cases as vbi_cases

CASE = "ex2_case3"
SLOT_RUN = S.TWO_VEHICLES.name  # on the slot build (conftest.slot_fmu_path)
H = 1e-3

# max |difference| / peak over all channels, against the fmpy run. Measured (docs/importers.md):
# libcosim 6.1e-11 (sensor[3].a), Ecos 2.4e-9 (sensor[4].a); the tolerances leave a factor 4
# to 16, and stay 1e4 below what a one-step input lag does (8.8e-5 on the least moved channel).
# The slot build's two vehicles: libcosim 9.4e-11, Ecos 7.3e-11 (both sensor[2].a).
TOL = {"libcosim": 1e-9, "ecos": 1e-8}

# What a master writes at or above WARNING level: libcosim "[warning]", "[error]", "[fatal]"
# (the FMU's messages included, as "[FMI status=warning, ...]"); Ecos (spdlog) "[warning]",
# "[error]", "[critical]", and the FMU's messages with their FMI status ("fmi2Warning ...",
# "fmi2Error ...") at debug level (see importers_support.run_ecos).
ALARM = re.compile(r"\[(warn|warning|error|err|fatal|critical)\]|fmi2(Warning|Discard|Error|Fatal)"
                   r"|status=(warning|discard|error|fatal)", re.IGNORECASE)


@pytest.fixture(scope="module")
def case():
    return vbi_cases.CASES[CASE]


@pytest.fixture(scope="module")
def a0_of(case):
    return S.piecewise_constant(case.input_table())


@pytest.fixture(scope="module")
def n_steps(case):
    n = S.step_count(case.t_end, H)
    assert n == 4633
    return n


@pytest.fixture(scope="module")
def slot_run():
    return S.TWO_VEHICLES


@pytest.fixture(scope="module")
def slot_md(slot_fmu_path):
    return read_model_description(str(slot_fmu_path), validate=False)


@pytest.fixture(scope="module")
def slot_unzipdir(slot_fmu_path, tmp_path_factory) -> str:
    return extract(str(slot_fmu_path), unzipdir=str(tmp_path_factory.mktemp("slot_unzipped")))


@pytest.fixture(scope="module")
def slot_fmpy_run(slot_unzipdir, slot_md, slot_run):
    """fmpy's run of TWO_VEHICLES on the slot build, as run_case runs a paper case."""
    return simulate_fmu(slot_unzipdir, model_description=slot_md, fmi_type="CoSimulation",
                        start_time=0.0, stop_time=slot_run.t_end, input=slot_run.input_table(),
                        output_interval=H, start_values=slot_run.start_values())


@pytest.fixture(scope="module")
def importer_runs(fmu_path, request, tmp_path_factory):
    """run(name, what=CASE) -> (table, info, log text) of `what` in master `name` (the paper
    case CASE on the default FMU, SLOT_RUN on the slot build), run once, in a child process
    (importers_support.main): an FMU error inside libcosim aborts its process."""
    cache: dict = {}

    def run(name: str, what: str = CASE):
        if (name, what) not in cache:
            fmu = request.getfixturevalue("slot_fmu_path") if what in S.RUNS else fmu_path
            out = tmp_path_factory.mktemp(f"{name}_{what}") / "run.npz"
            proc = subprocess.run(
                [sys.executable, S.__file__, name, str(fmu), what, str(out)],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
            hint = ("\n(libtbb.so.12 is Debian's libtbb12: bash scripts/install_system_deps.sh)"
                    if "libtbb" in proc.stdout else "")
            assert proc.returncode == 0, \
                f"{name} run failed (exit {proc.returncode}):\n{proc.stdout}{hint}"
            table, info = S.load(out)
            cache[(name, what)] = (table, info, proc.stdout)
        return cache[(name, what)]

    return run


def assert_matches_fmpy(importer, table, info, log, ref, md, start_values, n_steps,
                        vehicles: list[str], v_tol: float = 1e-12):
    """The master's run `table` (info, log: importer_runs') against fmpy's `ref`, the
    tolerances and log rule of the module docstring; `vehicles`: the prefixes of the vehicles'
    averaged-motion outputs (vehicle.v, vehicle.a; vehicle[k].v, ...), whose speed may differ
    by v_tol (m/s) at most: the rounding of v += a0 h summed over the steps."""
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    kind = {v.name: v.type for v in md.modelVariables}

    # the master saw the start values and ran the whole grid
    assert info["readback"] == {n: float(x) for n, x in start_values.items() if kind[n] == "Real"}
    assert len(table) == n_steps
    np.testing.assert_allclose(table["time"], np.arange(1, n_steps + 1) * H, rtol=0, atol=1e-11)
    if importer == "libcosim":
        # libcosim read the same outputs, with the same value references, from modelDescription
        seen = {n: vr for n, (vr, c) in info["variables"].items() if c == "OUTPUT"}
        assert seen == {v.name: v.valueReference for v in md.modelVariables
                        if v.causality == "output"}
    assert list(table.dtype.names[1:]) == outputs

    matched, stats = S.compare_on_grid(ref, table)
    assert matched == n_steps  # each row has its fmpy row (all fmpy's rows but t = 0 and t_end)
    assert set(stats) == set(outputs)
    rel = {c: d / max(p, 1e-300) for c, (d, p) in stats.items()}
    worst_name, worst_rel = S.worst(stats)
    print(f"{importer}: {len(stats)} channels, {matched} rows; worst {worst_name} "
          f"{worst_rel:.2e} of its peak")
    bad = [f"{c}: max |diff| {stats[c][0]:.3e}, peak {stats[c][1]:.3e}, rel {rel[c]:.2e}"
           for c in outputs if rel[c] > TOL[importer]]
    assert not bad, f"{importer} against fmpy, tolerance {TOL[importer]:.0e}:\n" + "\n".join(bad)
    # the averaged motion: the a0 switch is in the same step (a lag would move v by 0.005 m/s)
    for vehicle in vehicles:
        print(f"{importer}: {vehicle}.v max |diff| {stats[f'{vehicle}.v'][0]:.2e} m/s")
        assert stats[f"{vehicle}.v"][0] <= v_tol and stats[f"{vehicle}.a"][0] == 0.0, vehicle

    # neither the master nor the FMU (whose messages the master logs) warned about anything
    alarms = [line for line in log.splitlines() if ALARM.search(line)]
    assert not alarms, f"{importer} logged:\n" + "\n".join(alarms)


@pytest.mark.parametrize("importer", ["libcosim", "ecos"])
def test_ex2_case3_matches_fmpy(importer, importer_runs, run_case, model_description, case,
                                n_steps):
    table, info, log = importer_runs(importer)
    assert_matches_fmpy(importer, table, info, log, run_case(CASE), model_description,
                        case.start_values(), n_steps, ["vehicle"])
    assert case.start_values() == {"vehicle.v0": case.v0}


@pytest.mark.parametrize("importer", ["libcosim", "ecos"])
def test_slot_build_two_vehicles_match_fmpy(importer, importer_runs, slot_fmpy_run, slot_md,
                                            slot_run):
    """The slot build in the master: its own variables and value references, the two
    vehicles' inputs and String start values (vehicle[k].kind), and the build read from the
    resources folder that the master hands over (else fmi2Instantiate refuses the GUID)."""
    table, info, log = importer_runs(importer, SLOT_RUN)
    n_steps = S.step_count(slot_run.t_end, H)
    assert n_steps == 3000
    # The speeds may differ by one ulp of the top speed per step at most (the rounding of
    # v += a0 h summed over the run, 1.1e-11 m/s; Ecos measured 1.8e-12 m/s, 2500 steps of
    # braking): a one-step lag of an a0 switch would move v by 0.004 m/s.
    assert_matches_fmpy(importer, table, info, log, slot_fmpy_run, slot_md,
                        slot_run.start_values(), n_steps, ["vehicle[1]", "vehicle[2]"],
                        v_tol=n_steps * np.spacing(30.0))
    # both vehicles ran their own schedule, on the deck together
    assert table["vehicle[1].v"][-1] == pytest.approx(20.0, abs=1e-9)  # 30 - 4 * 2.5
    assert table["vehicle[2].v"][-1] == pytest.approx(29.125, abs=1e-9)  # 25 + 1.5 * 2.75
    assert np.all(table["vehicle[3].x"] == 0.0)  # the empty slot
    late = table["time"] >= 2.0
    for k in (1, 2):
        load = np.mean(table[f"vehicle[{k}].axle[1].R"][late] + table[f"vehicle[{k}].axle[2].R"][late])
        assert load == pytest.approx(20e3 * 9.81, rel=0.02), k  # its weight on the deck


@pytest.mark.parametrize("what", [CASE, SLOT_RUN])
@pytest.mark.parametrize("importer", ["libcosim", "ecos"])
def test_difference_is_the_step_size_rounding(importer, what, importer_runs, request):
    """The importer's result equals, bit for bit, the FMU driven through fmpy's FMU2Slave with
    that importer's own communication points and step sizes: what is left against the fmpy
    run comes from the last bits of h only, not from how the master sets inputs or parameters
    (the default FMU's ex2 case 3, and the slot build's two vehicles)."""
    table, _, _ = importer_runs(importer, what)
    slot = what in S.RUNS
    md = request.getfixturevalue("slot_md" if slot else "model_description")
    unzipped = request.getfixturevalue("slot_unzipdir" if slot else "unzipdir")
    run = S.run_named(what)
    n_steps = S.step_count(run.t_end, H)
    ends = table["time"]
    points = np.concatenate([[0.0], ends[:-1]])
    if importer == "libcosim":
        steps = ends - points  # t_n = (n * 1e6 ns) / 1e9, h = t_{n+1} - t_n
    else:
        steps = np.full(n_steps, H)  # Ecos hands over its step size as it is; t accumulates
    outputs = list(table.dtype.names[1:])
    rows = S.replay(md, unzipped, run.start_values(), S.inputs_of(run.input_table()), points,
                    steps, outputs)
    differ = [c for j, c in enumerate(outputs) if not np.array_equal(rows[:, j], table[c])]
    assert not differ, f"{importer} differs from its (t, h) replayed through FMU2Slave: {differ}"


def test_tolerance_detects_a_one_step_input_lag(run_case, model_description, unzipdir, case,
                                                a0_of, n_steps):
    """A master that applied the a0 switch one step late (from t = 2.001 s) would fail
    test_ex2_case3_matches_fmpy by far: the comparison can fail."""
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    points = np.arange(n_steps) * H
    steps = (np.arange(n_steps) + 1) * H - points
    rows = S.replay(model_description, unzipdir, case.start_values(),
                    lambda t: a0_of(t - H), points, steps, outputs)
    lagged = np.zeros(n_steps, dtype=[("time", np.float64)] + [(n, np.float64) for n in outputs])
    lagged["time"] = points + steps
    for j, name in enumerate(outputs):
        lagged[name] = rows[:, j]
    _, stats = S.compare_on_grid(run_case(CASE), lagged)
    least = min(d / max(p, 1e-300) for d, p in stats.values())
    assert least > 1e3 * max(TOL.values()), f"a one-step lag moves some channel only {least:.2e}"


# --- fmutool -check ----------------------------------------------------------------------------
ANSI = re.compile(r"\x1b\[[0-9;]*m")
LEVELS = ("DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL")
CHECK_FAILED = 7  # fmu_manipulation_toolbox.cli.utils.ExitCode.CHECK_FAILED


def fmutool_check(fmu: Path) -> tuple[int, list[tuple[str, str]], str]:
    """Runs `fmutool -input FMU -check`; returns (exit code, [(level, message)], raw output)."""
    exe = Path(sys.executable).with_name("fmutool")
    if not exe.is_file():
        found = shutil.which("fmutool")
        assert found, "fmutool (fmu-manipulation-toolbox) is not installed"
        exe = Path(found)
    proc = subprocess.run([str(exe), "-input", str(fmu), "-check"], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=300)
    text = ANSI.sub("", proc.stdout)
    records = []
    for line in text.splitlines():
        level, sep, message = line.partition("|")
        if sep and level.strip() in LEVELS:
            records.append((level.strip(), message.strip()))
        elif line.strip():
            records.append(("UNPARSED", line.strip()))  # a traceback, say: counts as a finding
    return proc.returncode, records, text


@pytest.mark.parametrize("fmu", ["fmu_path", "slot_fmu_path"])
def test_fmutool_check_finds_nothing(fmu, request):
    code, records, text = fmutool_check(request.getfixturevalue(fmu))
    findings = [r for r in records if r[0] not in ("DEBUG", "INFO")]
    assert code == 0 and not findings, f"fmutool -check, exit {code}:\n{text}"
    messages = [m for _, m in records]
    # both checkers ran and passed: the FMI 2.0 XSD schema and the semantic rules
    assert "This FMU seems to be compliant with FMI-2.0." in messages, text
    assert "No semantic error against the FMI-2 standard." in messages, text


def test_fmutool_check_reports_a_broken_model_description(fmu_path, tmp_path):
    """The same check on a copy of the FMU with three defects in its modelDescription.xml: it
    must fail and name each of them (so test_fmutool_check_finds_nothing can fail)."""
    with zipfile.ZipFile(fmu_path) as zf:
        entries = {i.filename: zf.read(i) for i in zf.infolist()}
    md = entries["modelDescription.xml"].decode("utf-8")
    out_index = _variable_index(md, "vehicle.v")
    broken, n = re.subn(r'(<ScalarVariable name="a0"[^>]*>\s*<Real) start="0\.0"', r"\1", md)
    assert n == 1  # 1. the input a0 without a start value (FMI 2.0 requires one)
    broken, n = re.subn(r'(<ScalarVariable name="g"[^>]*) causality="parameter"',
                        r'\1 causality="bogus"', broken)
    assert n == 1  # 2. a causality the schema does not know
    head, sep, rest = broken.partition("<Outputs>")
    outputs, sep2, tail = rest.partition("</Outputs>")
    outputs, n = re.subn(rf'\s*<Unknown index="{out_index}"[^>]*/>', "", outputs)
    assert sep and sep2 and n == 1  # 3. the output vehicle.v left out of <Outputs>
    broken = head + sep + outputs + sep2 + tail
    entries["modelDescription.xml"] = broken.encode("utf-8")
    bad_fmu = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(bad_fmu, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in entries.items():
            zf.writestr(name, data)

    code, records, text = fmutool_check(bad_fmu)
    errors = [m for level, m in records if level == "ERROR"]
    assert code == CHECK_FAILED, text
    assert any("Variable 'a0': a start value is required" in m for m in errors), text
    assert any("bogus" in m for m in errors), text  # the XSD validation error
    assert "This FMU does not validate with FMI standard." in errors, text
    assert any("Output 'vehicle.v' is not listed in <Outputs>" in m for m in errors), text


def _variable_index(md: str, name: str) -> int:
    """1-based index of variable `name` in <ModelVariables> (the <ModelStructure> reference)."""
    names = re.findall(r'<ScalarVariable name="([^"]*)"', md)
    return names.index(name) + 1
