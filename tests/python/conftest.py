"""Session fixtures: the FMU built once by scripts/build_fmu.py (and a slot build of it), its
model description, one extracted copy (so several instances share one loaded library) as a
vbi.fmu.Model, and a cache of the paper's validation cases (vbi.cases, read from
scenarios/*.toml) simulated with fmpy.simulate_fmu. The vbi package is imported as installed
(pip install -e ., which scripts/setup_venv.sh does)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import extract, read_model_description, simulate_fmu

from vbi import cases as vbi_cases
from vbi.fmu import Model

ROOT = Path(__file__).resolve().parents[2]
OUTPUT_INTERVAL = 1e-3


@pytest.fixture(scope="session")
def fmu_path(tmp_path_factory) -> Path:
    """Builds the FMU once per session (cargo build + packing) into a temporary folder; with
    VBI_TEST_FMU set, that FMU instead (for running a few tests while developing)."""
    if os.environ.get("VBI_TEST_FMU"):
        return Path(os.environ["VBI_TEST_FMU"]).resolve()
    out = tmp_path_factory.mktemp("fmu") / "VehicleBridge.fmu"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_fmu.py"), "--out", str(out)],
                   cwd=ROOT, check=True)
    assert out.is_file()
    return out


# The slot build the session packs (tests/python/test_slot_fmu.py): 3 vehicle slots, 5 sensors,
# the default 8 axles per slot and 4 piers.
SLOT_BUILD = ["--vehicles", "3", "--sensors", "5"]


@pytest.fixture(scope="session")
def slot_fmu_path(fmu_path, tmp_path_factory) -> Path:
    """A slot build packed once per session with the binaries of `fmu_path`, byte for byte
    (build_fmu.py --binaries-from: every platform that FMU ships, so the cross-binary tests run
    the slot build on each; nothing is compiled again). cargo runs only to build
    gen_model_description if it is not there yet. With VBI_TEST_SLOT_FMU set, that FMU instead
    (while developing)."""
    if os.environ.get("VBI_TEST_SLOT_FMU"):
        return Path(os.environ["VBI_TEST_SLOT_FMU"]).resolve()
    out = tmp_path_factory.mktemp("slot_fmu") / "VehicleBridge-3v5s.fmu"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_fmu.py"), *SLOT_BUILD,
                    "--binaries-from", str(fmu_path), "--out", str(out)], cwd=ROOT, check=True)
    assert out.is_file()
    return out


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(str(fmu_path), validate=False)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory) -> str:
    return extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("unzipped")))


@pytest.fixture(scope="session")
def model(fmu_path, unzipdir) -> Model:
    """The FMU for vbi.fmu.Slave instances (the one FMU driver of the project)."""
    return Model(fmu_path, unzipdir=unzipdir)


@pytest.fixture(scope="session")
def run_case(unzipdir, model_description):
    """run_case(name, rule="auto") -> fmpy result of the validation case `name` (simulated once
    per rule), its bridge stepped by solver.modalIntegration = rule."""
    cache: dict = {}

    def run(name: str, rule: str = "auto"):
        if (name, rule) not in cache:
            case = vbi_cases.CASES[name]
            cache[name, rule] = simulate_fmu(
                unzipdir,
                model_description=model_description,
                fmi_type="CoSimulation",
                start_time=0.0,
                stop_time=case.t_end,
                input=case.input_table(),
                output_interval=OUTPUT_INTERVAL,
                start_values={**case.start_values(), "solver.modalIntegration": rule},
            )
        return cache[name, rule]

    return run
