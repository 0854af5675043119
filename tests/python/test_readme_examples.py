"""The README's Python examples (section "From Python (FMPy)") run as written from a folder
outside the checkout, and print what the physics says (item 22 of issue 17)."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import ROOT


def readme_examples() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("### From Python (FMPy)"):text.index("### From other tools")]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_readme_has_the_three_examples():
    kinds = [("simulate_fmu" in c, "FMU2Slave" in c, "vbi.fmu" in c) for c in readme_examples()]
    assert kinds == [(True, False, False), (False, True, False), (False, False, True)]
    assert not any("dist/" in c for c in readme_examples())  # no path of the checkout


@pytest.mark.parametrize("index, wants", [
    # v0 = 40 m/s at -5 m/s2 for 2 s: 30 m/s; a 98 kN axle on a 40 m span sags by millimetres
    (0, [r"v at the end 30\.000 m/s, lowest midspan 2 deflection -\d+\.\d\d mm"]),
    # braking at -4 m/s2 down to 20 m/s, checked every 1 ms step: stops within 4 mm/s of it
    (1, [r"t = 5 s: x = \d+\.\d\d m, v = (19\.99[6-9]|20\.000) m/s"]),
    # -5 m/s2 for 2 s from 40 m/s; the FMU's own message for a negative mass
    (2, [r"t = 2 s: v = 30\.000 m/s, pier 1 base shear -?\d+\.\d kN",
         r"parameter vehicle\.m1 = -1 is out of range"]),
])
def test_readme_example_runs_from_any_folder(index, wants, tmp_path, fmu_path):
    code = readme_examples()[index]
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, env={"VBI_FMU": str(fmu_path), "PATH": "/usr/bin:/bin"},
                         timeout=120)
    assert out.returncode == 0, out.stderr
    for w in wants:
        assert re.search(w, out.stdout), out.stdout
    assert list(tmp_path.iterdir()) == []  # nothing left in the working folder


def test_readme_train_and_convoy_example(tmp_path, slot_fmu_path):
    """The README's train and convoy from FMPy (section "Slot builds") on the session's slot
    build, from a folder outside the checkout: the speeds and stops are the closed form of the
    inputs (12.8 m/s; 103.125 m from each truck's start, to the 10 mm the print shows), and it
    prints what the README says it prints."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("A train and a convoy from FMPy"):text.index("### From Python")]
    code, printed = re.findall(r"```(?:python|text)\n(.*?)```", section, re.S)
    assert "'dist/VehicleBridge-3v5s.fmu'" in code
    code = code.replace("'dist/VehicleBridge-3v5s.fmu'", repr(str(slot_fmu_path)))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "v = 12.800 m/s" in out.stdout and "x = 103.12, 77.62, 52.12 m" in out.stdout
    assert out.stdout == printed, (out.stdout, printed)
    assert list(tmp_path.iterdir()) == []
