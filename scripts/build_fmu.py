#!/usr/bin/env python3
"""Builds the Rust library and packs it as the FMI 2.0 Co-Simulation FMU dist/VehicleBridge.fmu.

    python3 scripts/build_fmu.py [--no-cargo] [--out dist/VehicleBridge.fmu]

Standard library only, so it runs before the virtual environment exists. Steps:

1. `cargo build --release --lib` (unless --no-cargo); the library is looked up in cargo's
   target directory (`cargo metadata`, which honours CARGO_TARGET_DIR and .cargo/config).
2. The FMU archive, byte-for-byte reproducible (sorted entries, timestamps 1980-01-01 00:00,
   fixed permissions, ZIP_DEFLATED level 9):
     modelDescription.xml               copy of modelDescription/modelDescription.xml
     binaries/linux64/<id>.so           copy of <target>/release/libvehicle_bridge.so
     documentation/index.html           generated from modelDescription.xml
     resources/...                      copy of the repository's resources/, or a README.txt
   where <id> is the modelIdentifier of the <CoSimulation> element.
"""
from __future__ import annotations

import argparse
import html
import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import md_variables  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MODEL_DESCRIPTION = ROOT / "modelDescription" / "modelDescription.xml"
RESOURCES = ROOT / "resources"
LIB_NAME = "libvehicle_bridge.so"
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


def cargo_build() -> None:
    cmd = ["cargo", "build", "--release", "--lib"]
    print("build_fmu:", " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)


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


def documentation_html(info: md_variables.ModelInfo) -> str:
    esc = html.escape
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
<code>{esc(info.model_identifier)}</code>, GUID <code>{esc(info.guid)}</code>,
binary for linux64 only.</p>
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


def archive_entries(info: md_variables.ModelInfo, library: Path) -> dict[str, tuple[bytes, int]]:
    entries: dict[str, tuple[bytes, int]] = {
        "modelDescription.xml": (MODEL_DESCRIPTION.read_bytes(), FILE_MODE),
        f"binaries/linux64/{info.model_identifier}.so": (library.read_bytes(), EXEC_MODE),
        "documentation/index.html": (documentation_html(info).encode("utf-8"), FILE_MODE),
    }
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
    args = ap.parse_args(argv)

    if not MODEL_DESCRIPTION.is_file():
        print(f"build_fmu: {MODEL_DESCRIPTION} is missing", file=sys.stderr)
        return 1
    info = md_variables.read(MODEL_DESCRIPTION)
    if info.fmi_version != "2.0":
        print(f"build_fmu: fmiVersion is {info.fmi_version!r}, expected '2.0'", file=sys.stderr)
        return 1

    if not args.no_cargo:
        cargo_build()
    library = cargo_target_dir() / "release" / LIB_NAME
    if not library.is_file():
        print(f"build_fmu: {library} not found (did cargo build --release --lib run?)",
              file=sys.stderr)
        return 1

    out = args.out if args.out.is_absolute() else Path.cwd() / args.out
    write_zip(out, archive_entries(info, library))
    print(f"build_fmu: wrote {out} ({out.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
