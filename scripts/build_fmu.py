#!/usr/bin/env python3
"""Builds the Rust library and packs it as the FMI 2.0 Co-Simulation FMU dist/VehicleBridge.fmu.

    python3 scripts/build_fmu.py [--no-cargo] [--platforms P[,P...]] [--out dist/VehicleBridge.fmu]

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

1. `cargo build --release --lib` (unless --no-cargo), native and per cross target, all at once; the library
   is looked up in cargo's target directory (`cargo metadata`, which honours CARGO_TARGET_DIR
   and .cargo/config). The release profile has no debug info (Cargo.toml), on every target.
2. The FMU archive, byte-for-byte reproducible (sorted entries, timestamps 1980-01-01 00:00,
   fixed permissions, ZIP_DEFLATED level 9):
     modelDescription.xml               modelDescription/modelDescription.xml + the list of
                                        the packed binaries (VendorAnnotations)
     binaries/linux64/<id>.so           <target>/release/libvehicle_bridge.so
     binaries/win64/<id>.dll            <target>/cross/win64/x86_64-pc-windows-gnu/release/vehicle_bridge.dll
     binaries/aarch64-linux/<id>.so     <target>/cross/aarch64-linux/aarch64-unknown-linux-gnu/release/libvehicle_bridge.so
     documentation/index.html           generated from modelDescription.xml
     resources/...                      copy of the repository's resources/, or a README.txt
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

    def library(self, target: Path) -> Path:
        if self.triple is None:
            return target / "release" / self.built_name
        return target / "cross" / self.folder / self.triple / "release" / self.built_name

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


def build_command(p: Platform, target: Path) -> tuple[list[str], dict[str, str] | None]:
    """The cargo command that builds the platform's library, and its environment."""
    if p.triple is None:
        return ["cargo", "build", "--release", "--lib"], None
    return ([str(CROSS_CARGO), "build", "--release", "--lib", "--target", p.triple,
             "-Zbuild-std=std,panic_unwind"], cross_env(p, target))


def build(platforms: list[Platform], target: Path) -> None:
    """Builds every platform's library at once (see the module docstring); exits with the log
    of each build that failed."""
    logs = target / "build-logs"
    logs.mkdir(parents=True, exist_ok=True)
    running = []
    for p in platforms:
        cmd, env = build_command(p, target)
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


def documentation_html(info: md_variables.ModelInfo, folders: list[str]) -> str:
    esc = html.escape
    binaries = ", ".join(folders)
    if "aarch64-linux" in folders:
        binaries += (" (aarch64-linux, 64-bit ARM Linux, is the FMI 3.0 folder name: FMI 2.0 "
                     "names none for it)")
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
<p>Model: the finite-element vehicle&ndash;bridge interaction with braking and acceleration of
Ju &amp; Lin (2007), &ldquo;A finite element model of vehicle-bridge interaction considering
braking and acceleration&rdquo;: a 2-D frame bridge (continuous deck on piers) and a two-axle,
7-DOF vehicle with vertical and longitudinal suspensions and contact springs, integrated
together by Newmark&rsquo;s method with step <code>solver.dt</code>.</p>
{CONVENTIONS_HTML}
<h2>Quick start (Python, FMPy)</h2>
<pre>{esc(QUICK_START)}</pre>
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


def resources_readme(info: md_variables.ModelInfo) -> str:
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


def packed_model_description(folders: list[str]) -> bytes:
    """modelDescription/modelDescription.xml with the platform list of the packed binaries
    inserted where the FMI 2.0 schema puts VendorAnnotations (right before ModelVariables)."""
    text = MODEL_DESCRIPTION.read_text(encoding="utf-8")
    anchor = "  <ModelVariables>\n"
    if text.count(anchor) != 1 or "<VendorAnnotations>" in text:
        raise SystemExit(f"{MODEL_DESCRIPTION}: expected one '<ModelVariables>' line and no "
                         "VendorAnnotations (the file is gen_model_description's)")
    return text.replace(anchor, platforms_annotation(folders) + anchor).encode("utf-8")


def archive_entries(info: md_variables.ModelInfo,
                    libraries: dict[Platform, Path]) -> dict[str, tuple[bytes, int]]:
    folders = [p.folder for p in libraries]
    entries: dict[str, tuple[bytes, int]] = {
        "modelDescription.xml": (packed_model_description(folders), FILE_MODE),
        "documentation/index.html": (documentation_html(info, folders).encode("utf-8"), FILE_MODE),
    }
    for p, library in libraries.items():
        entries[f"binaries/{p.folder}/{info.model_identifier}{p.suffix}"] = (
            library.read_bytes(), EXEC_MODE)
    if RESOURCES.is_dir():
        files = [p for p in RESOURCES.rglob("*") if p.is_file()]
        for p in files:
            entries["resources/" + p.relative_to(RESOURCES).as_posix()] = (p.read_bytes(), FILE_MODE)
        if not files:
            entries["resources/README.txt"] = (resources_readme(info).encode("utf-8"), FILE_MODE)
    else:
        entries["resources/README.txt"] = (resources_readme(info).encode("utf-8"), FILE_MODE)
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


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-cargo", action="store_true", help="pack the library already built")
    ap.add_argument("--out", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu")
    ap.add_argument("--platforms", metavar="P[,P...]",
                    help=f"binaries to build and pack: {', '.join(PLATFORMS)} or all "
                         "(default: all that this machine can build)")
    args = ap.parse_args(argv)
    platforms, notes = select_platforms(args.platforms)
    for n in notes:
        print(n, file=sys.stderr)

    if not MODEL_DESCRIPTION.is_file():
        print(f"build_fmu: {MODEL_DESCRIPTION} is missing", file=sys.stderr)
        return 1
    info = md_variables.read(MODEL_DESCRIPTION)
    if info.fmi_version != "2.0":
        print(f"build_fmu: fmiVersion is {info.fmi_version!r}, expected '2.0'", file=sys.stderr)
        return 1

    target = cargo_target_dir()
    if not args.no_cargo:
        build(platforms, target)
    libraries = {p: p.library(target) for p in platforms}
    absent = [f"build_fmu: {lib} not found (did the {p.folder} build run?)"
              for p, lib in libraries.items() if not lib.is_file()]
    if absent:
        print("\n".join(absent), file=sys.stderr)
        return 1

    out = args.out if args.out.is_absolute() else Path.cwd() / args.out
    write_zip(out, archive_entries(info, libraries))
    print(f"build_fmu: wrote {out} ({out.stat().st_size} bytes; binaries: "
          + ", ".join(f"{p.folder} {lib.stat().st_size} bytes" for p, lib in libraries.items())
          + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
