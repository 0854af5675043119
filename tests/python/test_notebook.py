"""examples/drive_cycle_study.ipynb runs from top to bottom (nbclient) against the FMU built for
this session, so it cannot rot; its own asserts check the physics it states (the braking force
R1x + R2x = (m1 + m2 + m3) decel, the response growing with the deceleration)."""
from __future__ import annotations

import nbformat
from nbclient import NotebookClient

from conftest import ROOT


def test_drive_cycle_notebook_executes(fmu_path, monkeypatch):
    monkeypatch.setenv("VBI_FMU", str(fmu_path))
    nb = nbformat.read(ROOT / "examples" / "drive_cycle_study.ipynb", as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.outputs)
    assert "decel 6.0 m/s²" in text
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if "image/png" in o.get("data", {})]
    assert len(images) == 2
