#!/usr/bin/env python3
"""Builds the Rust library and packs it as the FMI 2.0 Co-Simulation FMU dist/VehicleBridge.fmu,
or as a slot build of it.

    python3 scripts/build_fmu.py [--no-cargo] [--platforms P[,P...]] [--profile release]
                                 [--out dist/VehicleBridge.fmu]
    python3 scripts/build_fmu.py --vehicles N [--sensors M] [--axles J] [--piers P] [...]
    python3 scripts/build_fmu.py --binaries-from dist/VehicleBridge.fmu [--vehicles N ...] [...]

Without --vehicles/--sensors/--axles/--piers: the default FMU, the paper's variables
(`vehicle.*`, input `a0`, 4 sensors, 4 piers). With them: a slot build, N vehicle slots
`vehicle[k].*` (each of any kind, input `vehicle[k].a0`), M sensors `sensor[m].*`, P piers
`pier[p].*` and J axle outputs per slot; --vehicles is then required, and M, J, P default to
what Build::from_args says (src/model/build.rs: 4 sensors, 8 axles, 4 piers). This script
neither checks the counts nor knows their defaults: it hands the options as given to
`gen_model_description` (built with `cargo build --profile ci --bin gen_model_description`
unless --no-cargo, which needs that binary built already) and stops with its message when it
refuses them. The same library serves every build: at instantiation it reads the build from
resources/build.toml and refuses a GUID that is not that build's. The default output of a slot
build is dist/VehicleBridge-<N>v<M>s[-<J>a][-<P>p].fmu (-<J>a, -<P>p when given).

--binaries-from FMU packs the binaries of an FMU already built (its binaries/<folder>/ files,
byte for byte; with --platforms only those, each of which it must have) instead of building
the library: a slot build that ships exactly the default FMU's binaries without compiling them
again, as tests/python/conftest.py packs its slot FMU (the cross builds take minutes).
gen_model_description is still built unless --no-cargo.

Standard library only, so it runs before the virtual environment exists. Platforms (the FMU's
binaries/ folders):

    linux64        x86_64 Linux, the native build with the project's own toolchain (rustup)
    win64          x86_64-pc-windows-gnu, cross-built
    aarch64-linux  aarch64-unknown-linux-gnu, cross-built. FMI 2.0 names no folder for 64-bit
                   ARM Linux; `aarch64-linux` is the FMI 3.0 name, which importers that know
                   ARM Linux look for.

`--platforms` takes a comma-separated list or `all`; the default is every platform this machine
can build (the cross toolchain missing: the FMU is built without those binaries, and says so).
Asking explicitly for a platform whose toolchain is missing is an error that names what is
missing; `bash scripts/install_system_deps.sh` installs it (Debian).

Why the cross builds use Debian's Rust and not the project's: rustup cannot add a target's
standard library without the Rust distribution server, which this project's machines cannot
reach. Debian's rustc-web ships x86_64's std only, but rust-web-src has the exactly matching
std sources, so cargo rebuilds std for the target (`-Zbuild-std`; RUSTC_BOOTSTRAP=1 lets this
stable compiler take the unstable flag). Each cross build gets a target directory of its own
(<target>/cross/<folder>), so no two builds share a lock or an artifact and all of them run at
once: each has long single-threaded stretches (one codegen unit, thin LTO, the large faer
crate), so on 2 cores the three together take little more than the slowest alone. Each
build's output goes to <target>/build-logs/<folder>.log, printed when the build fails.

Steps:

1. `cargo build --profile release --lib` (`--profile` chooses another; unless --no-cargo), native
   and per cross target, all at once; the library
   is looked up in cargo's target directory (`cargo metadata`, which honours CARGO_TARGET_DIR
   and .cargo/config). The release profile has no debug info (Cargo.toml), on every target.
   A slot build first builds and runs gen_model_description (it must write the committed
   modelDescription/modelDescription.xml without options, else it is stale and refused).
2. The FMU archive, byte-for-byte reproducible (sorted entries, timestamps 1980-01-01 00:00,
   fixed permissions, ZIP_DEFLATED level 9):
     modelDescription.xml               modelDescription/modelDescription.xml (a slot build:
                                        gen_model_description's for it) + the list of the
                                        packed binaries (VendorAnnotations)
     binaries/linux64/<id>.so           <target>/release/libvehicle_bridge.so (or --profile's)
     binaries/win64/<id>.dll            <target>/cross/win64/x86_64-pc-windows-gnu/release/vehicle_bridge.dll
     binaries/aarch64-linux/<id>.so     <target>/cross/aarch64-linux/aarch64-unknown-linux-gnu/release/libvehicle_bridge.so
     documentation/index.html           generated from modelDescription.xml (the model, the
                                        conventions and a quick start for the build's names)
     resources/...                      copy of the repository's resources/, or a README.txt
     resources/build.toml               a slot build only: the options given, `key = value`
                                        (vehicles, sensors, axles, piers; Build::from_toml)
   where <id> is the modelIdentifier of the <CoSimulation> element.
"""
from __future__ import annotations

import argparse
import dataclasses
import html
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import md_variables  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MODEL_DESCRIPTION = ROOT / "modelDescription" / "modelDescription.xml"
RESOURCES = ROOT / "resources"
LIB_NAME = "libvehicle_bridge.so"
# The native build is linux64: the project's toolchain on an x86_64 Linux host.
NATIVE_TRIPLE = "x86_64-unknown-linux-gnu"
ZIP_TIME = (1980, 1, 1, 0, 0, 0)
FILE_MODE = 0o644
EXEC_MODE = 0o755
# A slot build (module docstring): its options, the keys of resources/build.toml
# (Build::from_toml), in the order of Build::from_args. Their defaults and checks are the Rust
# code's alone: the options go to gen_model_description as given, and its refusal is reported.
BUILD_OPTIONS = ("vehicles", "sensors", "axles", "piers")
BUILD_FILE = "build.toml"
GEN_BIN = "gen_model_description"
GEN_PROFILE = "ci"  # the profile of `cargo test --profile ci` (scripts/test.sh), which builds it
GEN_BUILD = ["cargo", "build", "--profile", GEN_PROFILE, "--bin", GEN_BIN]


def cargo_target_dir() -> Path:
    """cargo's target directory for this workspace (CARGO_TARGET_DIR, config, or ./target)."""
    out = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True,
    ).stdout
    return Path(json.loads(out)["target_directory"])


# The cross toolchain: Debian's packages (scripts/install_system_deps.sh installs them).
CROSS_CARGO = Path("/usr/bin/cargo")
CROSS_RUSTC = Path("/usr/bin/rustc")
CROSS_STD_SRC = Path("/usr/lib/rustlib/src/rust/library/std")
INSTALL_HINT = "`bash scripts/install_system_deps.sh` installs the cross toolchain (Debian; root or sudo)"


@dataclasses.dataclass(frozen=True)
class Platform:
    folder: str            # binaries/<folder>
    suffix: str            # of the library in the FMU: <modelIdentifier><suffix>
    triple: str | None     # None: the native build
    built_name: str        # the library's file name in cargo's output folder
    os_name: str           # what the binary runs on, for the modelDescription's list
    cpu: str
    linker: str | None = None
    packages: str = ""     # Debian packages with the linker and the target's C library
    note: str = ""         # said in the modelDescription's platform list

    @property
    def target(self) -> str:
        """The Rust target triple of the binary."""
        return self.triple or NATIVE_TRIPLE

    def library(self, target: Path, profile: str = "release") -> Path:
        if self.triple is None:
            return target / profile / self.built_name
        return target / "cross" / self.folder / self.triple / profile / self.built_name

    def missing(self) -> list[str]:
        """What this machine lacks to build the platform (empty: it can)."""
        if self.triple is None:
            return []
        miss = []
        for tool in (CROSS_CARGO, CROSS_RUSTC):
            if not tool.is_file():
                miss.append(f"{tool} (Debian's cargo-web, rustc-web)")
        if not CROSS_STD_SRC.is_dir():
            miss.append(f"{CROSS_STD_SRC} (Debian's rust-web-src)")
        if self.linker and shutil.which(self.linker) is None:
            miss.append(f"the linker {self.linker} ({self.packages})")
        return miss


PLATFORMS = {
    p.folder: p for p in (
        Platform("linux64", ".so", None, LIB_NAME, "Linux", "x86_64"),
        Platform("win64", ".dll", "x86_64-pc-windows-gnu", "vehicle_bridge.dll", "Windows",
                 "x86_64", "x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64",
                 "imports Windows system DLLs only; the Rust standard library needs Windows 10 or later"),
        Platform("aarch64-linux", ".so", "aarch64-unknown-linux-gnu", LIB_NAME, "Linux",
                 "aarch64", "aarch64-linux-gnu-gcc", "gcc-aarch64-linux-gnu, libc6-dev-arm64-cross",
                 "FMI 2.0 names no folder for 64-bit ARM Linux; aarch64-linux is the FMI 3.0 name"),
    )
}


def cross_env(p: Platform, target: Path) -> dict[str, str]:
    env = dict(os.environ)
    # rustup's settings must not reach Debian's cargo (it would pick rustup's rustc).
    for k in ("RUSTUP_TOOLCHAIN", "RUSTC", "RUSTC_WRAPPER", "RUSTDOC", "CARGO"):
        env.pop(k, None)
    env["RUSTC"] = str(CROSS_RUSTC)
    env["RUSTC_BOOTSTRAP"] = "1"  # -Zbuild-std is unstable; see the module docstring
    env["CARGO_TARGET_DIR"] = str(target / "cross" / p.folder)
    env[f"CARGO_TARGET_{p.triple.upper().replace('-', '_')}_LINKER"] = p.linker
    return env


def build_command(p: Platform, target: Path,
                  profile: str = "release") -> tuple[list[str], dict[str, str] | None]:
    """The cargo command that builds the platform's library with the cargo `profile`, and its
    environment."""
    if p.triple is None:
        return ["cargo", "build", "--profile", profile, "--lib"], None
    return ([str(CROSS_CARGO), "build", "--profile", profile, "--lib", "--target", p.triple,
             "-Zbuild-std=std,panic_unwind"], cross_env(p, target))


def build(platforms: list[Platform], target: Path, profile: str = "release") -> None:
    """Builds every platform's library at once (see the module docstring); exits with the log
    of each build that failed."""
    logs = target / "build-logs"
    logs.mkdir(parents=True, exist_ok=True)
    running = []
    for p in platforms:
        cmd, env = build_command(p, target, profile)
        log = logs / f"{p.folder}.log"
        print(f"build_fmu: [{p.folder}]", " ".join(cmd), f"(log: {log})", flush=True)
        with open(log, "wb") as f:
            proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=f, stderr=subprocess.STDOUT)
        running.append((p, proc, log, time.monotonic()))
    failed = []
    for p, proc, log, start in running:
        rc = proc.wait()
        print(f"build_fmu: [{p.folder}] {'done' if rc == 0 else f'FAILED (exit {rc})'} after "
              f"{time.monotonic() - start:.0f} s", flush=True)
        if rc != 0:
            sys.stderr.write(log.read_text(errors="replace"))
            failed.append(p.folder)
    if failed:
        raise SystemExit(f"build_fmu: the build of {', '.join(failed)} failed (log above)")


def select_platforms(spec: str | None) -> tuple[list[Platform], list[str]]:
    """The platforms to build, and notes on those left out. Exits on an impossible request."""
    if spec is None:
        chosen, notes = [], []
        for p in PLATFORMS.values():
            miss = p.missing()
            if miss:
                notes.append(f"build_fmu: no {p.folder} binary: this machine lacks "
                             + "; ".join(miss) + f". {INSTALL_HINT}")
            else:
                chosen.append(p)
        return chosen, notes
    names = list(PLATFORMS) if spec == "all" else [n.strip() for n in spec.split(",") if n.strip()]
    unknown = [n for n in names if n not in PLATFORMS]
    if unknown or not names:
        raise SystemExit(f"build_fmu: unknown platform(s) {unknown or spec!r}; "
                         f"choose from {', '.join(PLATFORMS)} or all")
    errors = [f"build_fmu: cannot build {n}: missing " + "; ".join(PLATFORMS[n].missing())
              for n in names if PLATFORMS[n].missing()]
    if errors:
        raise SystemExit("\n".join(errors) + f"\n{INSTALL_HINT}")
    return [PLATFORMS[n] for n in PLATFORMS if n in names], []


@dataclasses.dataclass(frozen=True)
class SlotBuild:
    """A slot build: the options given (a subset of BUILD_OPTIONS, as integers, in that
    order) and the modelDescription.xml that gen_model_description writes for them."""

    options: dict[str, int]
    model_description: str

    def build_toml(self) -> str:
        """resources/build.toml: exactly the options given, one `key = value` line each."""
        return "".join(f"{k} = {v}\n" for k, v in self.options.items())

    def file_name(self, info: md_variables.ModelInfo) -> str:
        """VehicleBridge-<N>v<M>s[-<J>a][-<P>p].fmu: N and M as the build's table has them
        (M given or not), J and P when given."""
        name = f"{info.model_name}-{count_slots(info)}v{count_sensors(info)}s"
        for key, suffix in (("axles", "a"), ("piers", "p")):
            if key in self.options:
                name += f"-{self.options[key]}{suffix}"
        return name + ".fmu"


def count_slots(info: md_variables.ModelInfo) -> int:
    """The vehicle slots of a build's table: its inputs vehicle[k].a0."""
    return sum(1 for v in info.variables if v.causality == "input"
               and v.name.startswith("vehicle[") and v.name.endswith("].a0"))


def count_sensors(info: md_variables.ModelInfo) -> int:
    """The deck sensors of a build's table: its parameters sensor[m].x."""
    return count_named(info, "sensor[", "].x")


def gen_model_description(target: Path, no_cargo: bool) -> Path:
    """The gen_model_description binary, built with cargo unless --no-cargo (then it must be
    there). Exits when it is absent, or stale: without options it must write the committed
    modelDescription/modelDescription.xml, as tests/fmi_model_description.rs checks of the
    sources."""
    exe = target / GEN_PROFILE / GEN_BIN
    if not no_cargo:
        print("build_fmu: [model description]", " ".join(GEN_BUILD), flush=True)
        subprocess.run(GEN_BUILD, cwd=ROOT, check=True)
    elif not exe.is_file():
        raise SystemExit(f"build_fmu: {exe} not found; a slot build needs it: build it with "
                         f"`{' '.join(GEN_BUILD)}`, or run without --no-cargo")
    default = subprocess.run([str(exe)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if default.returncode != 0 or default.stdout != MODEL_DESCRIPTION.read_bytes():
        raise SystemExit(f"build_fmu: {exe} without options does not write {MODEL_DESCRIPTION}: "
                         f"the binary is stale (rebuild it: `{' '.join(GEN_BUILD)}`), or the "
                         "committed file is (tests/fmi_model_description.rs)")
    return exe


def slot_build(options: dict[str, str], target: Path, no_cargo: bool) -> SlotBuild:
    """The modelDescription of the build of `options` (the command-line values, unchecked),
    written by gen_model_description, which checks the counts; exits with its message when it
    refuses them."""
    exe = gen_model_description(target, no_cargo)
    args = [a for k, v in options.items() for a in (f"--{k}", v)]
    with tempfile.TemporaryDirectory(prefix="build_fmu-") as tmp:
        path = Path(tmp) / "modelDescription.xml"
        run = subprocess.run([str(exe), *args, str(path)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            raise SystemExit(f"build_fmu: the build {' '.join(args)} is refused: "
                             + (run.stderr.strip() or f"{GEN_BIN} exit {run.returncode}"))
        text = path.read_text(encoding="utf-8")
    # gen_model_description accepted them, so each value is a count (Rust's usize syntax).
    return SlotBuild({k: int(v) for k, v in options.items()}, text)


CONVENTIONS_HTML = """
<h2>Conventions</h2>
<ul>
<li><b>Frame</b>: global X along the deck in the direction of travel, Z vertical <b>up</b>,
rotations about Y. The deck runs from x = 0 to x = nSpans &middot; spanLength at z = 0; piers
stand at every x = k &middot; spanLength, fixed at z = &minus;pierHeight.</li>
<li><b>Signs</b>: vertical displacements positive up (a deck sagging under the vehicle reads
<i>negative</i> <code>sensor[k].w</code>); longitudinal displacements positive in the direction of
travel; pitch <code>vehicle.phi</code> positive nose-up.</li>
<li><b>Vehicle</b>: wheel 1 is the front axle, D1 ahead of the body centre; wheel 2 the rear
axle, D2 behind. <code>vehicle.x</code> is the front-axle position; the rear axle is at
x &minus; (D1 + D2).</li>
<li><b>Input</b> <code>a0</code> (m/s&sup2;): the averaged vehicle acceleration, held constant
over each communication step (or ramped when its derivative is set with
<code>fmi2SetRealInputDerivatives</code>); negative is braking. The speed never goes negative: a vehicle that
brakes to v = 0 stays stopped while a0 &le; 0.</li>
<li><b>Contact forces</b>: <code>contact.R1</code>, <code>contact.R2</code> compression positive
(static value = axle load); <code>contact.R1x</code>, <code>contact.R2x</code> the longitudinal
force of each wheel on the deck or ground, +X. In steady acceleration
R1x + R2x = &minus;(m1 + m2 + m3) &middot; a0.</li>
<li><b>Reference state</b>: bridge displacements from the unloaded bridge (its own weight is not
applied); vehicle displacements from its static equilibrium on rigid ground at t = 0.</li>
<li>Contact forces and wheel channels carry the fast (about 1 kHz) wheel modes; sampled every
1 ms they alias. Compare them through averages over a window (e.g. 20 ms).</li>
</ul>
"""

DEFAULT_MODEL_HTML = """<p>Model: the finite-element vehicle&ndash;bridge interaction with braking and acceleration of
Ju &amp; Lin (2007), &ldquo;A finite element model of vehicle-bridge interaction considering
braking and acceleration&rdquo;: a 2-D frame bridge (continuous deck on piers) and a two-axle,
7-DOF vehicle with vertical and longitudinal suspensions and contact springs, integrated
together by Newmark&rsquo;s method with step <code>solver.dt</code>.</p>
"""

QUICK_START = """import numpy as np
from fmpy import simulate_fmu

# a0 = -5 m/s2 (braking) until t = 2 s, then 0: a step by a duplicated time point
a0 = np.array([(0.0, -5.0), (2.0, -5.0), (2.0, 0.0), (5.0, 0.0)],
              dtype=[('time', np.float64), ('a0', np.float64)])
result = simulate_fmu('VehicleBridge.fmu', fmi_type='CoSimulation',
                      start_values={'vehicle.v0': 40.0},
                      input=a0, stop_time=4.6, output_interval=1e-3)
print(result['time'][-1], result['vehicle.v'][-1], result['sensor[2].w'].min())
"""


# The fixed texts of a slot build's documentation/index.html (the default FMU's are above).
SLOT_CONVENTIONS_HTML = """
<h2>Conventions</h2>
<ul>
<li><b>Frame</b>: global X along the deck in the direction of travel, Z vertical <b>up</b>,
rotations about Y. The deck runs from x = 0 to x = nSpans &middot; spanLength at z = 0; piers
stand at every x = k &middot; spanLength, fixed at z = &minus;pierHeight.</li>
<li><b>Slots</b>: slot k holds one vehicle of the kind <code>vehicle[k].kind</code> names
(<code>none</code>: an empty slot), with its parameters <code>vehicle[k].*</code>; slot 1 starts
as <code>two_axle</code>, the paper's two-axle vehicle, the others as <code>none</code>. Every
output of an empty slot, and of an axle a vehicle does not have, reads 0. All vehicles travel in
+X and interact only through the bridge.</li>
<li><b>Signs</b>: vertical displacements positive up (a deck sagging under a vehicle reads
<i>negative</i> <code>sensor[m].w</code>); longitudinal displacements positive in the direction
of travel; pitch <code>vehicle[k].body.pitch</code> positive nose-up.</li>
<li><b>Vehicle</b>: axles are numbered from the front; <code>vehicle[k].x</code> is the position
of the first axle (start <code>vehicle[k].x0</code>; negative = still on the approach).</li>
<li><b>Inputs</b> <code>vehicle[k].a0</code> (m/s&sup2;), one per slot: the averaged acceleration
of slot k's vehicle, held constant over each communication step (or ramped when its derivative
is set with <code>fmi2SetRealInputDerivatives</code>); negative is braking. The speed never goes
negative: a vehicle that brakes to v = 0 stays stopped while its a0 &le; 0.</li>
<li><b>Contact forces</b>: <code>vehicle[k].axle[j].R</code> compression positive (static value
= axle load); <code>vehicle[k].axle[j].Rx</code> the longitudinal force of the axle on the deck
or ground, +X. For <code>two_axle</code> in steady acceleration
axle[1].Rx + axle[2].Rx = &minus;(m1 + m2 + m3) &middot; a0.</li>
<li><b>Piers</b>: <code>pier[p].V</code>, <code>pier[p].M</code>, <code>pier[p].N</code>: the base
shear (+X), base moment (counter-clockwise about Y) and vertical base reaction (+Z) of pier p,
the forces of the foundation on the pier; a pier the bridge does not have reads 0.</li>
<li><b>Reference state</b>: bridge displacements from the unloaded bridge (its own weight is not
applied); vehicle displacements from their static equilibrium on rigid ground at t = 0.</li>
<li>Contact forces and wheel channels carry the fast (about 1 kHz) wheel modes; sampled every
1 ms they alias. Compare them through averages over a window (e.g. 20 ms).</li>
</ul>
"""


def plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def count_named(info: md_variables.ModelInfo, prefix: str, suffix: str) -> int:
    return sum(1 for v in info.variables if v.name.startswith(prefix) and v.name.endswith(suffix))


def slot_model_html(info: md_variables.ModelInfo, slot: SlotBuild) -> str:
    """The model paragraphs of a slot build's documentation (counts as its table has them)."""
    n = count_slots(info)
    axles = count_named(info, "vehicle[1].axle[", "].R")
    piers = count_named(info, "pier[", "].V")
    slots = "<code>vehicle[1]</code>" + (f" &hellip; <code>vehicle[{n}]</code>" if n > 1 else "")
    toml = html.escape(", ".join(f"{k} = {v}" for k, v in slot.options.items()))
    return f"""<p>Model: the finite-element vehicle&ndash;bridge interaction with braking and acceleration of
Ju &amp; Lin (2007), &ldquo;A finite element model of vehicle-bridge interaction considering
braking and acceleration&rdquo;: a 2-D frame bridge (continuous deck on piers) crossed by the
vehicles of {plural(n, "slot")}, {slots}, each of its own kind (<code>vehicle[k].kind</code>),
start position, start speed and acceleration input <code>vehicle[k].a0</code>, integrated
together with the bridge by Newmark&rsquo;s method with step <code>solver.dt</code>.</p>
<p>This is a slot build: {plural(n, "vehicle slot")} with {plural(axles, "axle output")} each,
{plural(count_sensors(info), "deck sensor")} <code>sensor[m]</code>, {plural(piers, "pier output")}
<code>pier[p]</code>. The FMU reads its build from <code>resources/{BUILD_FILE}</code> ({toml}) at
instantiation and refuses a GUID that is not that build&rsquo;s: keep this modelDescription.xml
and that file together.</p>
"""


def slot_quick_start(info: md_variables.ModelInfo, fmu_name: str) -> str:
    """The quick-start snippet of a slot build: slot 1's two_axle runs the paper's example 2,
    case 3 (v0 = 40 m/s, braking at 5 m/s2 for 2 s)."""
    n, m = count_slots(info), count_sensors(info)
    if n == 1:
        empty = ""
    else:
        others = {2: "slot 2 is", 3: "slots 2 and 3 are"}.get(n, f"slots 2 to {n} are")
        empty = f"\n# {others} empty (vehicle[k].kind = 'none': outputs 0)"
    deck = f"sensor[{min(m, 2)}].w" if m else "vehicle[1].body.w"
    return f"""import numpy as np
from fmpy import simulate_fmu

# slot 1 holds the paper's two-axle vehicle (vehicle[1].kind = 'two_axle', the default);{empty}
# vehicle[1].a0 = -5 m/s2 (braking) until t = 2 s, then 0: a step by a duplicated time point
inputs = [f'vehicle[{{k}}].a0' for k in range(1, {n + 1})]  # one per slot
a0 = np.zeros(4, dtype=[('time', np.float64)] + [(name, np.float64) for name in inputs])
a0['time'] = [0.0, 2.0, 2.0, 5.0]
a0['vehicle[1].a0'] = [-5.0, -5.0, 0.0, 0.0]
result = simulate_fmu('{fmu_name}', fmi_type='CoSimulation',
                      start_values={{'vehicle[1].v0': 40.0}},
                      input=a0, stop_time=4.6, output_interval=1e-3)
print(result['time'][-1], result['vehicle[1].v'][-1], result['{deck}'].min())
"""


def documentation_html(info: md_variables.ModelInfo, folders: list[str],
                       slot: SlotBuild | None = None, fmu_name: str = "") -> str:
    """documentation/index.html: the default FMU's, or slot build `slot`'s (packed as
    `fmu_name`, which its quick start opens)."""
    esc = html.escape
    binaries = ", ".join(folders)
    if "aarch64-linux" in folders:
        binaries += (" (aarch64-linux, 64-bit ARM Linux, is the FMI 3.0 folder name: FMI 2.0 "
                     "names none for it)")
    if slot is None:
        model, conventions, quick_start = DEFAULT_MODEL_HTML, CONVENTIONS_HTML, QUICK_START
    else:
        model = slot_model_html(info, slot)
        conventions, quick_start = SLOT_CONVENTIONS_HTML, slot_quick_start(info, fmu_name)
    rows = []
    for v in md_variables.grouped(info.variables):
        rows.append(
            "<tr>" + "".join(f"<td>{esc(x)}</td>" for x in (
                v.name, v.causality, v.variability, v.type, v.start, v.unit, v.description,
            )) + "</tr>"
        )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{esc(info.model_name)} &mdash; FMU documentation</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 1em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 0.9em; }}
th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }}
th {{ background: #eee; }}
pre {{ background: #f6f6f6; padding: 0.7em; overflow-x: auto; }}
</style>
</head>
<body>
<h1>{esc(info.model_name)}</h1>
<p>{esc(info.description)}</p>
<p>FMI {esc(info.fmi_version)} Co-Simulation, model identifier
<code>{esc(info.model_identifier)}</code>, GUID <code>{esc(info.guid)}</code>.
Binaries in this FMU: {esc(binaries)}.</p>
{model}{conventions}
<h2>Quick start (Python, FMPy)</h2>
<pre>{esc(quick_start)}</pre>
<h2>Variables</h2>
<p>{len(info.variables)} variables, generated from <code>modelDescription.xml</code>.</p>
<table>
<thead><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th>
<th>unit</th><th>description</th></tr></thead>
<tbody>
{chr(10).join(rows)}
</tbody>
</table>
</body>
</html>
"""


def resources_readme(info: md_variables.ModelInfo, slot: SlotBuild | None = None) -> str:
    profile = next((v for v in info.variables if v.name == "road.profileFile"), None)
    text = [
        "resources/ of the VehicleBridge FMU",
        "",
        "The importer unpacks this folder and hands its location to the FMU at instantiation",
        "(fmuResourceLocation).",
        "",
    ]
    if profile is not None:
        text += [
            "road.profileFile: a road irregularity profile read by the FMU. The modelDescription",
            "says:",
            "",
            f"    {profile.name} ({profile.type}, causality {profile.causality}, "
            f"variability {profile.variability}, start {profile.start!r}):",
            f"    {profile.description}",
            "",
            "Put a profile file in this folder and set road.profileFile to its file name. With the",
            "default start values the road is smooth (r(x) = 0).",
        ]
    else:
        text += [
            "This build of the FMU exposes no road-profile parameter (road.profileFile): the road",
            "is smooth, r(x) = 0, and nothing here is read by the FMU.",
        ]
    if slot is not None:
        text += [
            "",
            f"{BUILD_FILE}: the build of this FMU "
            f"({', '.join(f'{k} = {v}' for k, v in slot.options.items())}),",
            "read at instantiation; the FMU refuses a GUID that is not this build's, so it goes",
            "with this FMU's modelDescription.xml (scripts/build_fmu.py writes both).",
        ]
    return "\n".join(text) + "\n"


def platforms_annotation(folders: list[str]) -> str:
    """The `VendorAnnotations` element that lists the binaries packed into this FMU, one
    `Platform` per binaries/<folder> (FMI 2.0 has no element of its own for this; a Tool
    annotation holds one element of any content, here `Platforms`)."""
    lines = ['  <VendorAnnotations>', '    <Tool name="VehicleBridge build_fmu.py">',
             '      <Platforms>']
    for folder in folders:
        p = PLATFORMS[folder]
        note = f' note="{html.escape(p.note)}"' if p.note else ""
        lines.append(f'        <Platform folder="{folder}" os="{p.os_name}" cpu="{p.cpu}" '
                     f'target="{p.target}"{note}/>')
    lines += ['      </Platforms>', '    </Tool>', '  </VendorAnnotations>']
    return "\n".join(lines) + "\n"


def packed_model_description(folders: list[str], slot: SlotBuild | None = None) -> bytes:
    """modelDescription/modelDescription.xml (a slot build: gen_model_description's for it) with
    the platform list of the packed binaries inserted where the FMI 2.0 schema puts
    VendorAnnotations (right before ModelVariables)."""
    if slot is None:
        text, source = MODEL_DESCRIPTION.read_text(encoding="utf-8"), str(MODEL_DESCRIPTION)
    else:
        text, source = slot.model_description, f"{GEN_BIN}'s output"
    anchor = "  <ModelVariables>\n"
    if text.count(anchor) != 1 or "<VendorAnnotations>" in text:
        raise SystemExit(f"{source}: expected one '<ModelVariables>' line and no "
                         "VendorAnnotations (the file is gen_model_description's)")
    return text.replace(anchor, platforms_annotation(folders) + anchor).encode("utf-8")


def archive_entries(info: md_variables.ModelInfo, libraries: dict[Platform, bytes],
                    slot: SlotBuild | None = None,
                    fmu_name: str = "") -> dict[str, tuple[bytes, int]]:
    folders = [p.folder for p in libraries]
    entries: dict[str, tuple[bytes, int]] = {
        "modelDescription.xml": (packed_model_description(folders, slot), FILE_MODE),
        "documentation/index.html": (
            documentation_html(info, folders, slot, fmu_name).encode("utf-8"), FILE_MODE),
    }
    for p, library in libraries.items():
        entries[f"binaries/{p.folder}/{info.model_identifier}{p.suffix}"] = (library, EXEC_MODE)
    files = [p for p in RESOURCES.rglob("*") if p.is_file()] if RESOURCES.is_dir() else []
    for p in files:
        entries["resources/" + p.relative_to(RESOURCES).as_posix()] = (p.read_bytes(), FILE_MODE)
    if not files:
        entries["resources/README.txt"] = (resources_readme(info, slot).encode("utf-8"), FILE_MODE)
    if slot is not None:
        name = f"resources/{BUILD_FILE}"
        if name in entries:
            raise SystemExit(f"build_fmu: {RESOURCES / BUILD_FILE} would be the build of "
                             "every FMU packed from this checkout; remove it (a slot build "
                             "writes its own)")
        entries[name] = (slot.build_toml().encode("utf-8"), FILE_MODE)
    return entries


def write_zip(path: Path, entries: dict[str, tuple[bytes, int]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".fmu-", suffix=".zip")
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w") as zf:
            for name in sorted(entries):
                data, mode = entries[name]
                zi = zipfile.ZipInfo(name, date_time=ZIP_TIME)
                zi.compress_type = zipfile.ZIP_DEFLATED
                zi.create_system = 3  # Unix, so external_attr carries the permission bits
                zi.external_attr = (0o100000 | mode) << 16
                zf.writestr(zi, data, compress_type=zipfile.ZIP_DEFLATED, compresslevel=9)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def binaries_of(fmu: Path, spec: str | None, ident: str) -> dict[Platform, bytes]:
    """The libraries that FMU ships (--binaries-from): {platform: bytes} of its
    binaries/<folder>/<ident><suffix>, every platform it has or those of `spec` (the
    --platforms list, each of which it must have). Exits when it has none of them."""
    try:
        with zipfile.ZipFile(fmu) as zf:
            names = set(zf.namelist())
            found = {p: zf.read(f"binaries/{p.folder}/{ident}{p.suffix}")
                     for p in PLATFORMS.values()
                     if f"binaries/{p.folder}/{ident}{p.suffix}" in names}
    except (OSError, zipfile.BadZipFile) as e:
        raise SystemExit(f"build_fmu: --binaries-from {fmu}: not a readable FMU ({e})")
    if spec is not None:
        wanted = (list(PLATFORMS) if spec == "all"
                  else [n.strip() for n in spec.split(",") if n.strip()])
        unknown = [n for n in wanted if n not in PLATFORMS]
        if unknown or not wanted:
            raise SystemExit(f"build_fmu: unknown platform(s) {unknown or spec!r}; "
                             f"choose from {', '.join(PLATFORMS)} or all")
        missing = [n for n in wanted if PLATFORMS[n] not in found]
        if missing:
            raise SystemExit(f"build_fmu: --binaries-from {fmu} has no {', '.join(missing)} binary")
        found = {p: b for p, b in found.items() if p.folder in wanted}
    if not found:
        raise SystemExit(f"build_fmu: --binaries-from {fmu} ships no binary of "
                         f"{', '.join(PLATFORMS)}")
    return found


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-cargo", action="store_true", help="pack the library already built")
    ap.add_argument("--out", type=Path,
                    help="the FMU to write (default: dist/VehicleBridge.fmu; a slot build: "
                         "dist/VehicleBridge-<N>v<M>s[-<J>a][-<P>p].fmu)")
    ap.add_argument("--platforms", metavar="P[,P...]",
                    help=f"binaries to build and pack: {', '.join(PLATFORMS)} or all "
                         "(default: all that this machine can build)")
    ap.add_argument("--profile", default="release",
                    help="the cargo profile of the library (default: release, thin LTO and one "
                         "codegen unit; ci: the same code generation without them, which "
                         "builds in three quarters of the time, scripts/main.sh)")
    ap.add_argument("--binaries-from", metavar="FMU", type=Path,
                    help="pack the binaries of FMU, byte for byte, instead of building them "
                         "(all it has, or those of --platforms)")
    slots = ap.add_argument_group(
        "slot build", "any of these given: a slot build (module docstring); the counts and their "
        f"defaults are checked by {GEN_BIN} (src/model/build.rs, Build::from_args)")
    for key, metavar in zip(BUILD_OPTIONS, "NMJP"):
        slots.add_argument(f"--{key}", metavar=metavar)
    args = ap.parse_args(argv)
    options = {k: getattr(args, k) for k in BUILD_OPTIONS if getattr(args, k) is not None}
    if options and "vehicles" not in options:
        ap.error("a slot build needs --vehicles N (--sensors, --axles and --piers count its "
                 "sensors, axles and piers)")
    platforms, notes = ([], []) if args.binaries_from else select_platforms(args.platforms)
    for n in notes:
        print(n, file=sys.stderr)

    if not MODEL_DESCRIPTION.is_file():
        print(f"build_fmu: {MODEL_DESCRIPTION} is missing", file=sys.stderr)
        return 1
    info = md_variables.read(MODEL_DESCRIPTION)
    if info.fmi_version != "2.0":
        print(f"build_fmu: fmiVersion is {info.fmi_version!r}, expected '2.0'", file=sys.stderr)
        return 1

    # Before anything is built: --binaries-from's FMU has the binaries asked for.
    shipped = (binaries_of(args.binaries_from, args.platforms, info.model_identifier)
               if args.binaries_from is not None else None)
    target = cargo_target_dir()
    slot = slot_build(options, target, args.no_cargo) if options else None
    if slot is not None:
        with tempfile.TemporaryDirectory(prefix="build_fmu-") as tmp:
            path = Path(tmp) / "modelDescription.xml"
            path.write_text(slot.model_description, encoding="utf-8")
            info = md_variables.read(path)
    if args.out is not None:
        out = args.out if args.out.is_absolute() else Path.cwd() / args.out
    else:
        out = ROOT / "dist" / (slot.file_name(info) if slot else "VehicleBridge.fmu")
    if shipped is not None:
        libraries, source = shipped, f" from {args.binaries_from}"
    else:
        if not args.no_cargo:
            build(platforms, target, args.profile)
        paths = {p: p.library(target, args.profile) for p in platforms}
        absent = [f"build_fmu: {lib} not found (did the {p.folder} build run?)"
                  for p, lib in paths.items() if not lib.is_file()]
        if absent:
            print("\n".join(absent), file=sys.stderr)
            return 1
        libraries, source = {p: lib.read_bytes() for p, lib in paths.items()}, ""

    write_zip(out, archive_entries(info, libraries, slot, out.name))
    print(f"build_fmu: wrote {out} ({out.stat().st_size} bytes; binaries{source}: "
          + ", ".join(f"{p.folder} {len(lib)} bytes" for p, lib in libraries.items()) + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
