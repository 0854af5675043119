"""The packed FMU: fmpy's validator, the archive layout, reproducibility, and the variable names
and defaults of the model (docs/model.md, "Variables" and "Defaults")."""
from __future__ import annotations

import subprocess
import sys
import zipfile
import xml.etree.ElementTree as ET

import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT

# The contract's parameters and their defaults (the paper's example 2).
CONTRACT_PARAMETERS = {
    "bridge.nSpans": 3,
    "bridge.spanLength": 40.0,
    "bridge.pierHeight": 15.0,
    "bridge.elementsPerSpan": 6,
    "bridge.elementsPerPier": 4,
    "bridge.E": 2e11,
    "bridge.A": 0.2,
    "bridge.I": 0.03,
    "bridge.massPerLength": 4e3,
    "bridge.dampingRatio": 0.0,
    "pier.E": 2e11,
    "pier.A": 0.2,
    "pier.I": 0.03,
    "pier.massPerLength": 4e3,
    "vehicle.m1": 1e3,
    "vehicle.m2": 1e3,
    "vehicle.m3": 18e3,
    "vehicle.I": 1e5,
    "vehicle.D1": 7.0,
    "vehicle.D2": 7.0,
    "vehicle.Hc": 2.0,
    "vehicle.k1": 8e6,
    "vehicle.k2": 8e6,
    "vehicle.kx1": 8e6,
    "vehicle.kx2": 8e6,
    "vehicle.c1": 2e4,
    "vehicle.c2": 2e4,
    "vehicle.cx1": 2e4,
    "vehicle.cx2": 2e4,
    "vehicle.K1": 3.85e10,
    "vehicle.K2": 3.85e10,
    "vehicle.K1x": 3.85e10,
    "vehicle.K2x": 3.85e10,
    "vehicle.v0": 30.0,
    "vehicle.x0": 0.0,
    "contact.continuous": True,
    "g": 9.81,
    "solver.dt": 1e-3,
    "solver.beta": 0.25,
    "solver.gamma": 0.5,
    "sensor[1].x": 20.0,
    "sensor[2].x": 60.0,
    "sensor[3].x": 100.0,
    "sensor[4].x": 120.0,
}

CONTRACT_OUTPUTS = [
    "vehicle.x", "vehicle.v", "vehicle.v3", "vehicle.phi", "vehicle.v1", "vehicle.v2",
    "vehicle.u3", "vehicle.u1", "vehicle.u2",
    "contact.R1", "contact.R2", "contact.R1x", "contact.R2x",
] + [f"sensor[{k}].{c}" for k in range(1, 5) for c in ("w", "u")]


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_contract_parameters_exist_with_their_defaults(model_description):
    var = {v.name: v for v in model_description.modelVariables}
    missing = sorted(set(CONTRACT_PARAMETERS) - set(var))
    assert not missing, f"contract parameters missing from the FMU: {missing}"
    wrong = []
    for name, default in CONTRACT_PARAMETERS.items():
        v = var[name]
        if v.causality != "parameter" or v.variability not in ("fixed", "tunable"):
            wrong.append(f"{name}: causality {v.causality}, variability {v.variability}")
        start = v.start
        if isinstance(default, bool):
            ok = str(start).lower() in ("true", "1") if default else str(start).lower() in ("false", "0")
        else:
            ok = start is not None and float(start) == pytest.approx(default, rel=1e-12, abs=0.0)
        if not ok:
            wrong.append(f"{name}: start {start!r}, contract {default!r}")
    assert not wrong, "\n".join(wrong)


def test_contract_input_and_outputs(model_description):
    var = {v.name: v for v in model_description.modelVariables}
    assert var["a0"].causality == "input" and var["a0"].type == "Real"
    assert var["a0"].unit == "m/s2"
    missing = [n for n in CONTRACT_OUTPUTS if n not in var]
    assert not missing, f"contract outputs missing from the FMU: {missing}"
    not_out = [n for n in CONTRACT_OUTPUTS if var[n].causality != "output"]
    assert not not_out, f"not outputs: {not_out}"


def test_cosimulation_capabilities(model_description):
    cs = model_description.coSimulation
    assert cs.modelIdentifier == "VehicleBridge"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate


def test_archive_layout_and_fixed_metadata(fmu_path, model_description):
    with zipfile.ZipFile(fmu_path) as zf:
        infos = zf.infolist()
        names = [i.filename for i in infos]
        assert names == sorted(names)
        assert "modelDescription.xml" in names
        assert "binaries/linux64/VehicleBridge.so" in names
        assert "documentation/index.html" in names
        assert any(n.startswith("resources/") for n in names)
        for i in infos:
            assert i.date_time == (1980, 1, 1, 0, 0, 0), i.filename
            assert i.compress_type == zipfile.ZIP_DEFLATED, i.filename
            mode = (i.external_attr >> 16) & 0o777
            assert mode == (0o755 if i.filename.endswith((".so", ".dll")) else 0o644), i.filename
        doc = zf.read("documentation/index.html").decode("utf-8")
    for v in model_description.modelVariables:
        assert f"<td>{v.name}</td>" in doc, f"{v.name} missing from documentation/index.html"


def test_model_description_lists_the_packed_binaries(fmu_path):
    """The packed modelDescription.xml is the committed one plus one VendorAnnotations element
    (before ModelVariables, where the FMI 2.0 schema puts it) whose Platform entries are exactly
    the binaries/<folder> of the archive."""
    committed = (ROOT / "modelDescription" / "modelDescription.xml").read_text(encoding="utf-8")
    with zipfile.ZipFile(fmu_path) as zf:
        packed = zf.read("modelDescription.xml").decode("utf-8")
        folders = sorted({n.split("/")[1] for n in zf.namelist() if n.startswith("binaries/")})
    start, end = packed.index("  <VendorAnnotations>"), packed.index("</VendorAnnotations>\n")
    rest = packed[end + len("</VendorAnnotations>\n"):]
    assert packed[:start] + rest == committed
    assert rest.startswith("  <ModelVariables>")
    root = ET.fromstring(packed)
    tools = root.findall("VendorAnnotations/Tool")
    assert len(tools) == 1 and len(list(tools[0])) == 1  # the schema allows one element per Tool
    listed = tools[0].findall("Platforms/Platform")
    assert sorted(p.get("folder") for p in listed) == folders
    assert folders == ["aarch64-linux", "linux64", "win64"]  # the suite builds all three
    by_folder = {p.get("folder"): p.attrib for p in listed}
    assert by_folder["win64"]["target"] == "x86_64-pc-windows-gnu"
    assert by_folder["aarch64-linux"]["cpu"] == "aarch64"
    assert "FMI 3.0" in by_folder["aarch64-linux"]["note"]


def test_build_is_reproducible(fmu_path, tmp_path):
    again = tmp_path / "again.fmu"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_fmu.py"), "--no-cargo",
                    "--out", str(again)], cwd=ROOT, check=True)
    assert again.read_bytes() == fmu_path.read_bytes()


def test_docs_variables_table_matches_model_description():
    """docs/model.md's table is scripts/variables_table.py's output, pasted; it must not go
    stale."""
    table = subprocess.run([sys.executable, str(ROOT / "scripts" / "variables_table.py")],
                           cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True).stdout
    doc = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    begin, end = "<!-- variables-table:begin -->\n", "<!-- variables-table:end -->"
    assert begin in doc and end in doc
    pasted = doc[doc.index(begin) + len(begin): doc.index(end)]
    assert pasted == table, (
        "docs/model.md variables table is stale: run python3 scripts/variables_table.py "
        "--update-docs")
