"""Session fixtures: the FMU built once by scripts/build_fmu.py, its model description, one
extracted copy (so several instances share one loaded library), and a cache of the paper's
validation cases simulated with fmpy.simulate_fmu."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import extract, read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

import vbi_cases  # noqa: E402

OUTPUT_INTERVAL = 1e-3


@pytest.fixture(scope="session")
def fmu_path(tmp_path_factory) -> Path:
    """Builds the FMU once per session (cargo build + packing) into a temporary folder."""
    out = tmp_path_factory.mktemp("fmu") / "VehicleBridge.fmu"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_fmu.py"), "--out", str(out)],
                   cwd=ROOT, check=True)
    assert out.is_file()
    return out


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(str(fmu_path), validate=False)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory) -> str:
    return extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("unzipped")))


@pytest.fixture(scope="session")
def run_case(unzipdir, model_description):
    """run_case(name) -> fmpy result of the validation case `name` (simulated once)."""
    cache: dict = {}

    def run(name: str):
        if name not in cache:
            case = vbi_cases.CASES[name]
            cache[name] = simulate_fmu(
                unzipdir,
                model_description=model_description,
                fmi_type="CoSimulation",
                start_time=0.0,
                stop_time=case.t_end,
                input=case.input_table(),
                output_interval=OUTPUT_INTERVAL,
                start_values=case.start_values(),
            )
        return cache[name]

    return run
