"""Where the tools find the FMU and the scenario files.

The FMU: `--fmu PATH`, else the environment variable VBI_FMU, else dist/VehicleBridge.fmu of the
VehicleBridge checkout (the one `python3 scripts/build_fmu.py` builds), else the FMU the
installed wheel carries (vbi/data/, scripts/build_wheel.py). The checkout is the working
directory or one of its parents (a folder holding pyproject.toml and scripts/build_fmu.py), else
the source tree of an editable install (`pip install -e .`).
Scenario files of the paper's cases: VBI_SCENARIOS, else <checkout>/scenarios, else the
wheel's vbi/data/scenarios.
Outputs go under ./out/ (the working directory) unless --out says otherwise.
"""
from __future__ import annotations

import os
from pathlib import Path

from .errors import UserError

FMU_ENV = "VBI_FMU"
SCENARIOS_ENV = "VBI_SCENARIOS"
FMU_NAME = "VehicleBridge.fmu"
PACKAGED = Path(__file__).resolve().parent / "data"  # what a wheel of build_wheel.py carries


def _is_checkout(d: Path) -> bool:
    return (d / "pyproject.toml").is_file() and (d / "scripts" / "build_fmu.py").is_file()


def checkout() -> Path | None:
    """The VehicleBridge checkout: the working directory or a parent, else the editable
    install's source tree (python/vbi/ -> the repository), else None."""
    here = Path.cwd().resolve()
    for d in (here, *here.parents):
        if _is_checkout(d):
            return d
    src = Path(__file__).resolve().parents[2]
    return src if _is_checkout(src) else None


def fmu_path(given: str | Path | None = None) -> Path:
    """The FMU to use (see the module doc); UserError when it does not exist."""
    if given is not None:
        p, how = Path(given), "--fmu"
    elif os.environ.get(FMU_ENV):
        p, how = Path(os.environ[FMU_ENV]), FMU_ENV
    else:
        root = checkout()
        if root is None and (PACKAGED / FMU_NAME).is_file():
            return PACKAGED / FMU_NAME
        if root is None:
            raise UserError(f"no FMU: give --fmu PATH or set {FMU_ENV}")
        p, how = root / "dist" / FMU_NAME, "the default"
    if not p.is_file():
        hint = ("; build it with python3 scripts/build_fmu.py" if how == "the default"
                else "")
        raise UserError(f"FMU {p} ({how}) not found{hint}")
    return p.resolve()


def scenarios_dir() -> Path:
    if os.environ.get(SCENARIOS_ENV):
        return Path(os.environ[SCENARIOS_ENV])
    root = checkout()
    if root is None and (PACKAGED / "scenarios").is_dir():
        return PACKAGED / "scenarios"
    if root is None:
        raise UserError(f"the paper's scenario files are not found: set {SCENARIOS_ENV} to the "
                        "folder holding ex1_case1.toml ... ex2_case3.toml")
    return root / "scenarios"


def out_dir(given: str | Path | None, default: str, option: str = "--out") -> Path:
    """--out if given, else ./out/<default>; UserError now, before any work, when it cannot be
    created (nothing is created here: the writers make it when they write)."""
    out = Path(given) if given is not None else Path("out") / default
    what = f"{option} {given}" if given is not None else f"the output folder {out}"
    d = out.absolute()
    while not d.exists():
        d = d.parent
    if not d.is_dir():
        raise UserError(f"{what}: {d} is a file, not a folder, so the folder cannot be created")
    if not os.access(d, os.W_OK | os.X_OK):
        raise UserError(f"{what}: the folder {d} is not writable")
    return out
