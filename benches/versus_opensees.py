#!/usr/bin/env python3
"""The FE scheme per step against OpenSeesPy's fastest configuration, in alternated runs.

For each case, `rounds` times in a row: the Rust bench (`step_time`, low-rank path) and then
the OpenSeesPy peer (`opensees_peer.py`, `BandSPD` with `Linear -factorOnce`, the fastest
configuration it measures on these meshes), so that both see the same machine. The best time
of each is reported, with the ratio and the load average before and after.

    python benches/versus_opensees.py                  # ex2, 30 and 300 spans, 5 rounds
    python benches/versus_opensees.py --cases ex2 --rounds 9
    python benches/versus_opensees.py --cases 30x10,300x10,300x20 --rounds 3   # N vehicles
    python benches/versus_opensees.py --cases ex2 --rule auto   # the FMU's default time rule

Run it with the Python that has openseespy (benches/run_all.sh sets up target/venv-bench);
`cargo bench --bench step_time --no-run` must have built the bench (this script does it).
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# step_time's --filter and case name, and the peer's case.
CASES = {
    "ex2": ("ex2", "ex2 (5 s case)", "ex2"),
    "30": ("30-span, 1 veh", "30-span, 1 veh", "30"),
    "300": ("300-span, 1 veh", "300-span, 1 veh", "300"),
    # N vehicles: the paper's two-axle vehicle (the peer's pair of moving forces), one every
    # 100 m from x = 50 m; 20 of them are 40 axles.
    "30x10": ("30-span, 10 veh", "30-span, 10 veh", "30x10"),
    "300x10": ("300-span, 10 veh", "300-span, 10 veh", "300x10"),
    "300x20": ("300-span, 20 veh", "300-span, 20 veh", "300x20"),
}


def micros(text):
    """'3.45 µs' or '1.234 ms' -> µs."""
    value, unit = text.split()
    return float(value) * (1e3 if unit == "ms" else 1.0)


def rust_bench():
    out = subprocess.run(
        ["cargo", "bench", "--bench", "step_time", "--no-run", "--message-format=json"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout
    exe = [m for m in re.findall(r'"executable":"([^"]+)"', out) if "step_time" in m]
    return exe[-1]


def rust_once(exe, filter, name, rule):
    out = subprocess.run([exe, "--filter", filter, "--path", "lowrank", "--rule", rule],
                         cwd=ROOT, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) > 6 and cells[1] == name and cells[2] == "LowRank":
            return int(cells[3]), micros(cells[6])
    raise RuntimeError(f"step_time printed no row for {name!r}:\n{out}")


def peer_once(case):
    out = subprocess.run(
        [sys.executable, os.path.join(HERE, "opensees_peer.py"), "--cases", case,
         "--systems", "BandSPD", "--modes", "factorOnce"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) > 6 and cells[2] == "BandSPD" and "factorOnce" in cells[3]:
            return int(cells[4]), micros(cells[5])
    raise RuntimeError(f"opensees_peer printed no row for {case!r}:\n{out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="ex2,30,300")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--rule", default="newmark",
                    help="the bridge's time rule in step_time: newmark (the paper's scheme), auto "
                         "(the FMU's default: example 2 in all its modes, stepped exactly)")
    args = ap.parse_args()
    exe = rust_bench()
    with open("/proc/cpuinfo") as f:
        cpu = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "?")
    print(f"# versus_opensees: {cpu}, {os.cpu_count()} cores, load before {os.getloadavg()}")
    print("| case | DOFs | FE scheme (best) | OpenSeesPy BandSPD, Linear -factorOnce (best) "
          "| OpenSeesPy / FE |")
    print("|---|---:|---:|---:|---:|")
    for key in args.cases.split(","):
        filter, name, peer_case = CASES[key]
        ours, theirs, dofs = [], [], None
        for _ in range(args.rounds):
            dofs, us = rust_once(exe, filter, name, args.rule)
            ours.append(us)
            peer_dofs, us = peer_once(peer_case)
            theirs.append(us)
            if peer_dofs != dofs:
                raise RuntimeError(f"{key}: {dofs} DOFs here, {peer_dofs} in the peer")
        print(f"| {name} | {dofs} | {min(ours):.2f} µs | {min(theirs):.2f} µs "
              f"| {min(theirs) / min(ours):.1f}× |", flush=True)
    print(f"load after {os.getloadavg()}")


if __name__ == "__main__":
    main()
