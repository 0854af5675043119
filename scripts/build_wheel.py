#!/usr/bin/env python3
"""Builds the wheel of the vbi package that carries the FMU and the paper's scenario files, so
that `pip install` of it gives a `vbi` that runs from any folder without the checkout:

    python3 scripts/build_fmu.py              # dist/VehicleBridge.fmu
    .venv/bin/python scripts/build_wheel.py   # dist/vehicle_bridge-<version>-py3-none-any.whl

The package is staged in a temporary folder with the FMU and scenarios/ex*_case*.toml under
vbi/data/ (pyproject.toml's package-data), and built there with `pip wheel` (no network: the
build backend, setuptools, comes from the running environment). Standard library only.
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="build_wheel.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu",
                    help="the FMU to carry (default: dist/VehicleBridge.fmu)")
    ap.add_argument("--out", type=Path, default=ROOT / "dist",
                    help="folder of the wheel (default: dist/)")
    args = ap.parse_args(argv[1:])
    if not args.fmu.is_file():
        print(f"build_wheel: error: {args.fmu} not found; build it with python3 "
              "scripts/build_fmu.py", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="vbi_wheel_") as tmp:
        stage = Path(tmp)
        shutil.copytree(ROOT / "python", stage / "python",
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info"))
        for name in ("pyproject.toml", "README.md"):
            shutil.copy2(ROOT / name, stage / name)
        data = stage / "python" / "vbi" / "data"
        (data / "scenarios").mkdir(parents=True)
        shutil.copy2(args.fmu, data / "VehicleBridge.fmu")
        for case in sorted((ROOT / "scenarios").glob("ex*_case*.toml")):
            shutil.copy2(case, data / "scenarios" / case.name)
        args.out.mkdir(parents=True, exist_ok=True)
        subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                        "--no-build-isolation", "--disable-pip-version-check",
                        "--wheel-dir", str(args.out.resolve()), str(stage)], check=True)
    wheels = sorted(args.out.glob("vehicle_bridge-*.whl"), key=lambda p: p.stat().st_mtime)
    print(f"build_wheel: wrote {wheels[-1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
