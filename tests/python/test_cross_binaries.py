"""Every binary that the FMU ships, run through the FMI 2.0 C API by one C driver
(tests/c/fmu_driver.c with fmu_checks.c and fmu_matrix.c, dlopen or LoadLibrary): linux64 natively, aarch64-linux under qemu-user,
win64 under Wine.

- The paper's five cases (scenarios/*.toml): the scenario runner (python/vbi/scenario/running.py)
  drives the native FMU through fmpy, and the exact sequence of calls it makes (start values,
  the a0 and the size of every communication step) is recorded and written as the driver's
  plan; the driver replays it on each binary and writes every output after every step. Numbers
  cross in both directions as IEEE-754 bit patterns, so no decimal conversion enters.
  Tolerance: the same source compiled for another target; the instruction selection (SIMD width
  and fused multiply-adds chosen by faer at run time, the target's libm) may change the last
  bits of a result, and the dynamics carry such differences along. So each output channel may
  differ from fmpy's by at most REL_TOL of its peak |value| over the run; the figures measured
  are printed (pytest -s) and in docs/validation.md. The native binary must agree bit for bit
  (the same library, the same calls: only the master differs).
- The driver's call-sequence and bad-input checks (`fmu_driver check`: the cases of
  tests/fmi_bad_input.rs that the C API can express) on every binary.
- The FMI 2.0 calling-sequence matrix (`fmu_driver matrix`, tests/c/fmu_matrix.c) on every
  binary: every function that takes an instance, in every reachable state, against the table
  tests/c/call_matrix.txt, which tests/fmi_call_matrix.rs writes from the standard's table
  (tests/fmi_support/standard.rs) and checks to be up to date; so the expected outcomes have
  one source, and the Rust matrix runs the same expectations on the native library.
- The same on the slot build that the session packs (conftest's slot_fmu_path, 3 vehicle
  slots, 5 sensors, the default FMU's three binaries): the matrix and the checks on each of its
  binaries, and a short run of two vehicles (importers_support.TWO_VEHICLES, its first 0.6 s in
  1 ms steps) replayed on each against fmpy with the same tolerance. A slot build reads its
  build from resources/build.toml, so the driver passes fmuResourceLocation (`--resources`):
  the `file:` URI of the unpacked resources folder, whose name has a space (%20 in the URI);
  for Wine the URI of the same folder on drive Z: (file:///Z:/...), which Wine maps to the
  Unix root. The checks and the matrix address the default FMU's names; on a slot build slot 1
  stands for the default vehicle (`vehicle.m1` is `vehicle[1].m1`, `a0` is `vehicle[1].a0`;
  see `roles`), with the value references of the build's modelDescription.
- Packaging: no debug info in any binary; the DLL imports only DLLs that Windows itself has
  (nothing of MinGW to ship); the Wine shim is not in the FMU.

The cross compilers and runners come from scripts/install_system_deps.sh; a missing one fails
the test with its name (these tests run in CI, so they do not skip).
"""
from __future__ import annotations

import os
import shutil
import struct
import subprocess
import urllib.parse
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

import importers_support as S
from conftest import ROOT

import vbi.fmu  # noqa: E402
import vbi.scenario  # noqa: E402

C_DIR = ROOT / "tests" / "c"
DRIVER_SOURCES = [C_DIR / "fmu_driver.c", C_DIR / "fmu_checks.c", C_DIR / "fmu_matrix.c"]
CALL_MATRIX = C_DIR / "call_matrix.txt"  # written by tests/fmi_call_matrix.rs
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
# Of each channel's peak |value|; see the module docstring.
REL_TOL = 1e-9

WINE = "/usr/lib/wine/wine64"  # Debian's wine64 package puts no wine64 on PATH
QEMU = "qemu-aarch64-static"
AARCH64_SYSROOT = "/usr/aarch64-linux-gnu"  # libc6-arm64-cross, for qemu's -L

# folder -> (C compiler, extra link flags, library suffix, how to run a program)
PLATFORMS = {
    "linux64": ("gcc", ["-ldl"], ".so", []),
    "aarch64-linux": ("aarch64-linux-gnu-gcc", ["-ldl"], ".so", [QEMU, "-L", AARCH64_SYSROOT]),
    "win64": ("x86_64-w64-mingw32-gcc", [], ".dll", [WINE]),
}
OBJDUMP = {"linux64": "objdump", "aarch64-linux": "aarch64-linux-gnu-objdump",
           "win64": "x86_64-w64-mingw32-objdump"}
# DLLs that every Windows 10+ has; the FMU's DLL may import these only.
WINDOWS_SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "msvcrt.dll",
                       "bcryptprimitives.dll", "advapi32.dll", "bcrypt.dll",
                       "api-ms-win-core-synch-l1-2-0.dll"}
SHIM = "bcryptprimitives"  # tests/c/wine_bcryptprimitives.c, Wine only


def bits(x: float) -> str:
    return format(struct.unpack("<Q", struct.pack("<d", float(x)))[0], "016x")


def from_bits(h: str) -> float:
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


def need(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        pytest.fail(f"{tool} not found: bash scripts/install_system_deps.sh installs it")
    return path


def extract_binaries(fmu: Path, tmp_path_factory, tag: str = "") -> dict[str, Path]:
    """folder -> the binary extracted from `fmu`, each in a folder of its own."""
    out = {}
    with zipfile.ZipFile(fmu) as zf:
        for folder, (_, _, suffix, _) in PLATFORMS.items():
            name = f"binaries/{folder}/VehicleBridge{suffix}"
            if name not in zf.namelist():
                pytest.fail(f"{name} is not in {fmu.name}: build it with "
                            "`python3 scripts/build_fmu.py --platforms all`")
            d = tmp_path_factory.mktemp(tag + folder)
            (d / f"VehicleBridge{suffix}").write_bytes(zf.read(name))
            out[folder] = d / f"VehicleBridge{suffix}"
    return out


@pytest.fixture(scope="session")
def fmu_binaries(fmu_path, tmp_path_factory) -> dict[str, Path]:
    return extract_binaries(fmu_path, tmp_path_factory)


@pytest.fixture(scope="session")
def slot_binaries(slot_fmu_path, drivers, tmp_path_factory) -> dict[str, Path]:
    """folder -> the slot build's binary, each in a folder of its own with a copy of the
    driver compiled for it (and the Wine shim)."""
    out = extract_binaries(slot_fmu_path, tmp_path_factory, "slot_")
    for folder, lib in out.items():
        for f in drivers[folder].parent.iterdir():
            if f.name.startswith("fmu_driver") or f.name == f"{SHIM}.dll":
                shutil.copy2(f, lib.parent / f.name)
    return out


@pytest.fixture(scope="session")
def slot_resources(slot_fmu_path, tmp_path_factory) -> Path:
    """The slot build's resources/ unpacked into a folder whose name has a space."""
    folder = tmp_path_factory.mktemp("slot_fmu") / "unpacked resources"
    with zipfile.ZipFile(slot_fmu_path) as zf:
        for name in zf.namelist():
            if name.startswith("resources/") and not name.endswith("/"):
                target = folder / name[len("resources/"):]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(zf.read(name))
    assert (folder / "build.toml").is_file()
    return folder


def resource_uri(folder: str, path: Path) -> str:
    """fmuResourceLocation of `path` for the binary of `folder`: file:///tmp/a%20b; under Wine
    the same folder on drive Z: (Wine's Z: is the Unix root), file:///Z:/tmp/a%20b."""
    drive = "/Z:" if folder == "win64" else ""
    return "file://" + drive + urllib.parse.quote(str(path.resolve()))


@pytest.fixture(scope="session")
def slot_md(slot_fmu_path):
    return read_model_description(str(slot_fmu_path), validate=False)


def roles(md) -> dict[str, tuple[str, int]]:
    """role -> (name, value reference) of the variables that fmu_driver check and matrix use,
    addressed by the default FMU's names: every variable under its own name; in a slot build
    (no `a0`) slot 1 stands for the default vehicle as well, `vehicle.<q>` for `vehicle[1].<q>`
    and `a0` for `vehicle[1].a0`."""
    out = {v.name: (v.name, v.valueReference) for v in md.modelVariables}
    if "a0" not in out:
        for v in md.modelVariables:
            if v.name.startswith("vehicle[1]."):
                q = v.name[len("vehicle[1]."):]
                out["a0" if q == "a0" else f"vehicle.{q}"] = (v.name, v.valueReference)
    return out


def check_args(md) -> list[str]:
    """`fmu_driver check`'s arguments after the GUID: two outputs (the body's vertical motion,
    a deck sensor), then ROLE=VR, or ROLE=NAME=VR where the role is another variable."""
    r = roles(md)
    body = r["vehicle.v3"] if "vehicle.v3" in r else r["vehicle.body.w"]
    return [str(body[1]), str(r["sensor[2].w"][1]),
            *(f"{role}={vr}" if role == name else f"{role}={name}={vr}"
              for role, (name, vr) in r.items())]


def matrix_args(md) -> list[str]:
    """`fmu_driver matrix`'s NAME=VR arguments: the value references of the build's
    modelDescription for the names of the table's `vr` lines."""
    r = roles(md)
    names = [line.split()[1] for line in CALL_MATRIX.read_text().splitlines()
             if line.startswith("vr ")]
    assert names, f"{CALL_MATRIX} has no vr lines"
    return [f"{name}={r[name][1]}" for name in names]


@pytest.fixture(scope="session")
def build_under_test(request):
    """build -> (binaries, model description, resource location of a folder or None)."""
    def get(build: str):
        if build == "default":
            return (request.getfixturevalue("fmu_binaries"),
                    request.getfixturevalue("model_description"), lambda folder: None)
        res = request.getfixturevalue("slot_resources")
        return (request.getfixturevalue("slot_binaries"), request.getfixturevalue("slot_md"),
                lambda folder: resource_uri(folder, res))
    return get


@pytest.fixture(scope="session")
def wine_env(tmp_path_factory) -> dict[str, str]:
    """A fresh Wine prefix of the session (its creation takes ~15 s)."""
    if not os.access(WINE, os.X_OK):
        pytest.fail(f"{WINE} not found: bash scripts/install_system_deps.sh installs wine64")
    env = dict(os.environ, WINEPREFIX=str(tmp_path_factory.mktemp("wineprefix")),
               WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    subprocess.run([WINE, "cmd", "/c", "exit"], env=env, check=True, capture_output=True,
                   timeout=300)
    return env


@pytest.fixture(scope="session")
def drivers(fmu_binaries) -> dict[str, Path]:
    """folder -> the C driver compiled for that platform, next to the platform's binary (and,
    for Wine, the test-only bcryptprimitives shim)."""
    out = {}
    for folder, (cc, ldflags, _, runner) in PLATFORMS.items():
        need(cc)
        if runner:
            need(runner[0])
        d = fmu_binaries[folder].parent
        exe = d / ("fmu_driver.exe" if folder == "win64" else "fmu_driver")
        subprocess.run([cc, "-O2", "-std=c11", "-D_DEFAULT_SOURCE", "-Wall", "-Wextra", "-Werror",
                        "-I", str(C_DIR), "-o", str(exe), *map(str, DRIVER_SOURCES), *ldflags],
                       check=True)
        if folder == "win64":
            subprocess.run([cc, "-O2", "-Wall", "-Werror", "-shared", "-o", str(d / f"{SHIM}.dll"),
                            str(C_DIR / "wine_bcryptprimitives.c"), "-lbcrypt"], check=True)
        out[folder] = exe
    return out


def run_driver(folder: str, drivers, fmu_binaries, wine_env, args: list[str],
               timeout: float = 900, resources: str | None = None) -> subprocess.CompletedProcess:
    """fmu_driver MODE LIBRARY ARGS... (args: [MODE, ARGS...]) on the binary of `folder`, with
    the copy of the driver next to it; `resources`: the driver's --resources URI."""
    lib = fmu_binaries[folder]
    exe = lib.parent / drivers[folder].name
    runner = PLATFORMS[folder][3]
    env = wine_env if folder == "win64" else None
    option = ["--resources", resources] if resources else []
    # Run from the binaries' folder with relative names: the same for Linux and Wine paths.
    return subprocess.run([*runner, f"./{exe.name}", *option, args[0], f"./{lib.name}",
                           *args[1:]], cwd=exe.parent, env=env, capture_output=True, text=True,
                          timeout=timeout)


class RecordingSlave(vbi.fmu.Slave):
    """vbi.fmu.Slave that records the calls the scenario runner makes, as a driver plan."""

    last: "RecordingSlave | None" = None

    def __init__(self, model, name="vbi"):
        super().__init__(model, name)
        self.plan = [f"guid {model.md.guid}",
                     f"outputs {len(self.out_vrs)} " + " ".join(map(str, self.out_vrs))]
        RecordingSlave.last = self

    def set(self, values):
        for name, value in values.items():
            v = self.model.var[name]
            if v.type == "Real":
                self.plan.append(f"real {v.valueReference} {bits(value)}")
            elif v.type in ("Integer", "Enumeration"):
                self.plan.append(f"integer {v.valueReference} {int(value)}")
            elif v.type == "Boolean":
                self.plan.append(f"boolean {v.valueReference} {int(bool(value))}")
            else:
                raise NotImplementedError(f"{name}: String start values are not in the plan format")
        super().set(values)

    def initialize(self, start_values=None, t0=0.0, stop_time=None):
        assert stop_time is None, "the plan's init has no stop time"
        self.set(start_values or {})
        self.plan.append(f"init {bits(t0)}")
        super().initialize({}, t0, stop_time)

    def step(self, h, a0, slope=None):
        cmd = f"step {self.vr['a0']} {bits(self.t)} {bits(h)} {bits(a0)}"
        self.plan.append(cmd + (f" {bits(slope)}" if slope is not None else ""))
        super().step(h, a0, slope)


@pytest.fixture(scope="session")
def fmpy_runs(fmu_path, tmp_path_factory) -> dict[str, tuple[Path, np.ndarray, list[str]]]:
    """case -> (plan file, fmpy's outputs after every step (rows), output names)."""
    model = vbi.fmu.Model(fmu_path)
    d = tmp_path_factory.mktemp("plans")
    out = {}
    try:
        for path in SCENARIOS:
            scn = vbi.scenario.load(path)
            orig = vbi.scenario.running.Slave
            vbi.scenario.running.Slave = RecordingSlave  # the runner builds its Slave by this name
            try:
                res = vbi.scenario.run(scn, model, progress=False)
            finally:
                vbi.scenario.running.Slave = orig
            plan = d / f"{scn.name}.plan"
            plan.write_text("\n".join(RecordingSlave.last.plan) + "\n")
            out[scn.name] = (plan, res.data[:, 2:], res.names[2:])
    finally:
        model.close()
    return out


def read_outputs(path: Path) -> np.ndarray:
    return np.array([[from_bits(h) for h in line.split()] for line in path.read_text().splitlines()])


CASES = [p.stem for p in SCENARIOS]


@pytest.mark.parametrize("folder", list(PLATFORMS))
@pytest.mark.parametrize("case", CASES)
def test_paper_case_on_every_binary(case, folder, fmpy_runs, drivers, fmu_binaries, wine_env,
                                    capsys):
    plan, ref, names = fmpy_runs[case]
    out = plan.parent / f"{case}.{folder}.out"
    r = run_driver(folder, drivers, fmu_binaries, wine_env,
                   ["run", str(plan), str(out)])
    assert r.returncode == 0, f"fmu_driver on {folder}: rc {r.returncode}\n{r.stderr}"
    assert_replay_matches(case, folder, read_outputs(out), ref, names, capsys)


def assert_replay_matches(case: str, folder: str, got, ref, names, capsys):
    """A plan's outputs on the binary of `folder` against fmpy's (the module docstring's
    rule: bit for bit natively, each channel within REL_TOL of its peak elsewhere)."""
    assert got.shape == ref.shape, f"{folder}: {got.shape} rows x outputs, fmpy {ref.shape}"
    scale = np.max(np.abs(ref), axis=0)
    scale[scale == 0.0] = 1.0
    rel = np.max(np.abs(got - ref), axis=0) / scale
    worst = int(np.argmax(rel))
    identical = float(np.mean(got == ref))
    with capsys.disabled():
        print(f"\n[cross] {case:10s} {folder:14s} {got.shape[0]} steps x {got.shape[1]} outputs: "
              f"max |diff| / peak = {rel[worst]:.3g}"
              + (f" ({names[worst]}), " if rel[worst] > 0 else ", ")
              + f"{100 * identical:.2f} % of values bit-identical")
    if folder == "linux64":
        assert np.array_equal(got, ref), "the native binary must agree with fmpy bit for bit"
    bad = [f"{names[k]}: {rel[k]:.3g}" for k in np.flatnonzero(rel > REL_TOL)]
    assert not bad, f"{folder}, {case}: max |diff| / peak > {REL_TOL}: " + ", ".join(bad)


SLOT_STEPS = 600  # of TWO_VEHICLES, 1 ms each: both vehicles' a0 switches (0.25 s, 0.5 s)


@pytest.fixture(scope="session")
def slot_fmpy_run(slot_fmu_path, tmp_path_factory) -> tuple[Path, np.ndarray, list[str]]:
    """(plan file, fmpy's outputs after init and every step, output names) of the first
    SLOT_STEPS steps of TWO_VEHICLES on the slot build: the run drives vbi.fmu.Slave step by
    step (step_inputs_to, every vehicle[k].a0 set before each step) and writes each call into
    the plan as it makes it (the inputs but the last as `real` lines, the last with `step`)."""
    run = S.TWO_VEHICLES
    model = vbi.fmu.Model(slot_fmu_path)
    plan_path = tmp_path_factory.mktemp("slot_plan") / f"{run.name}.plan"
    try:
        with vbi.fmu.Slave(model, "plan") as inst:
            plan = [f"guid {model.md.guid}",
                    f"outputs {len(inst.out_vrs)} " + " ".join(map(str, inst.out_vrs))]
            start = run.start_values()
            for name, value in start.items():
                v = model.var[name]
                if v.type == "Real":
                    plan.append(f"real {v.valueReference} {bits(value)}")
                elif v.type == "String":
                    assert value and not any(c.isspace() for c in value), value
                    plan.append(f"string {v.valueReference} {value}")
                else:
                    raise NotImplementedError(f"{name}: {v.type} start value")
            plan.append(f"init {bits(0.0)}")
            inst.initialize(start)
            rows = [inst.outputs()]
            inputs = S.inputs_of(run.input_table())
            for n in range(SLOT_STEPS):
                t, t_next = inst.t, (n + 1) * 1e-3
                values = {name: f(t) for name, f in inputs.items()}
                *first, last = values
                plan += [f"real {inst.vr[name]} {bits(values[name])}" for name in first]
                plan.append(f"step {inst.vr[last]} {bits(t)} {bits(t_next - t)} "
                            f"{bits(values[last])}")
                inst.step_inputs_to(t_next, values)
                rows.append(inst.outputs())
            names = list(inst.out_names)
    finally:
        model.close()
    plan_path.write_text("\n".join(plan) + "\n")
    return plan_path, np.array(rows), names


@pytest.mark.parametrize("folder", list(PLATFORMS))
def test_slot_build_run_on_every_binary(folder, slot_fmpy_run, drivers, slot_binaries,
                                        slot_resources, wine_env, capsys):
    plan, ref, names = slot_fmpy_run
    out = plan.parent / f"{plan.stem}.{folder}.out"
    r = run_driver(folder, drivers, slot_binaries, wine_env, ["run", str(plan), str(out)],
                   resources=resource_uri(folder, slot_resources))
    assert r.returncode == 0, f"fmu_driver on {folder}: rc {r.returncode}\n{r.stderr}"
    got = read_outputs(out)
    assert_replay_matches(f"slot {plan.stem}", folder, got, ref, names, capsys)
    # both vehicles are on the deck and load it (the run is not trivially zero)
    col = {n: j for j, n in enumerate(names)}
    assert got[-1, col["vehicle[2].x"]] > 5.0 and np.max(np.abs(got[:, col["sensor[1].w"]])) > 0


def summary(stdout: str, unit: str) -> tuple[int, int]:
    """(count, failures) from the driver's last line `N <unit>, M failure(s)`."""
    lines = stdout.strip().splitlines()
    words = lines[-1].split() if lines else []
    if len(words) != 4 or words[1] != f"{unit}," or words[3] != "failure(s)":
        pytest.fail(f"no 'N {unit}, M failure(s)' line at the end of:\n{stdout}")
    return int(words[0]), int(words[2])


@pytest.mark.parametrize("build", ["default", "slot"])
@pytest.mark.parametrize("folder", list(PLATFORMS))
def test_call_sequence_and_bad_input_on_every_binary(folder, build, drivers, build_under_test,
                                                     wine_env, capsys):
    binaries, md, resources = build_under_test(build)
    r = run_driver(folder, drivers, binaries, wine_env, ["check", md.guid, *check_args(md)],
                   timeout=300, resources=resources(folder))
    assert r.returncode == 0, f"{folder}:\n{r.stdout}\n{r.stderr}"
    checks, failures = summary(r.stdout, "checks")
    with capsys.disabled():
        print(f"\n[cross] bad input   {folder:14s} {build:7s} {checks} checks, "
              f"{failures} failure(s)")
    assert failures == 0 and checks > 0, r.stdout


@pytest.mark.parametrize("build", ["default", "slot"])
@pytest.mark.parametrize("folder", list(PLATFORMS))
def test_call_matrix_on_every_binary(folder, build, drivers, build_under_test, wine_env, capsys):
    binaries, md, resources = build_under_test(build)
    table = [line for line in CALL_MATRIX.read_text().splitlines()
             if line.strip() and not line.startswith(("#", "vr "))]
    assert table, f"{CALL_MATRIX} has no cases"
    r = run_driver(folder, drivers, binaries, wine_env,
                   ["matrix", md.guid, str(CALL_MATRIX), *matrix_args(md)], timeout=300,
                   resources=resources(folder))
    assert r.returncode == 0, f"{folder}:\n{r.stdout}\n{r.stderr}"
    cases, failures = summary(r.stdout, "cases")
    with capsys.disabled():
        print(f"\n[cross] call matrix {folder:14s} {build:7s} {cases} cases, "
              f"{failures} failure(s)")
    assert cases == len(table), f"{folder}: {cases} cases run, the table has {len(table)}"
    assert failures == 0, r.stdout


@pytest.mark.parametrize("folder", list(PLATFORMS))
def test_binaries_carry_no_debug_info(folder, fmu_binaries):
    tool = need(OBJDUMP[folder])
    sections = subprocess.run([tool, "-h", str(fmu_binaries[folder])], check=True,
                              capture_output=True, text=True).stdout
    debug = sorted({w for w in sections.split() if w.startswith(".debug")})
    assert not debug, f"{folder}: debug sections {debug}"
    assert ".text" in sections  # the listing is real


def test_dll_needs_only_windows_system_dlls(fmu_binaries, fmu_path):
    tool = need(OBJDUMP["win64"])
    dump = subprocess.run([tool, "-p", str(fmu_binaries["win64"])], check=True,
                          capture_output=True, text=True).stdout
    imports = {line.split("DLL Name:")[1].strip().lower()
               for line in dump.splitlines() if "DLL Name:" in line}
    assert "kernel32.dll" in imports, imports
    assert imports <= WINDOWS_SYSTEM_DLLS, f"DLLs a Windows machine may lack: {imports - WINDOWS_SYSTEM_DLLS}"
    with zipfile.ZipFile(fmu_path) as zf:
        assert not [n for n in zf.namelist() if SHIM in n.lower()], "the Wine shim is in the FMU"
