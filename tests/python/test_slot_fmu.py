"""A slot build packed by scripts/build_fmu.py (`--vehicles 3 --sensors 5`, conftest's
slot_fmu_path) run through fmpy: fmpy accepts it and its variables are the build's; with
two_axle in slot 1 and the other slots empty it runs the paper's example 2 case 3 as the default
FMU does; two vehicles each follow their own a0 and load the deck together (docs/traffic.md,
"Slot builds"); a build.toml the FMU refuses is refused at instantiation, by name. Also the
packing itself: resources/build.toml, the documentation's quick start (run here), the default
file name and the options' errors."""
from __future__ import annotations

import html
import os
import re
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT



def _script_module(name: str):
    """scripts/<name>.py as a module, loaded from its file (the scripts are not a package)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # build_fmu imports md_variables by name
    spec.loader.exec_module(module)
    return module


md_variables = _script_module("md_variables")
build_fmu = _script_module("build_fmu")

SLOTS, SENSORS, AXLES, PIERS = 3, 5, 8, 4  # conftest.SLOT_BUILD; axles and piers the defaults
BUILD_SCRIPT = ROOT / "scripts" / "build_fmu.py"


def step_table(t_switch: float, t_end: float, steps: dict[str, tuple[float, float]]):
    """fmpy input table: input `name` is `before` until t_switch, then `after`, for each
    name: (before, after) of `steps` (a step by a duplicated time point, which fmpy applies
    from t_switch on)."""
    rows = [(0.0, 0), (t_switch, 0), (t_switch, 1), (t_end, 1)]
    return np.array([(t, *(s[i] for s in steps.values())) for t, i in rows],
                    dtype=[("time", np.float64)] + [(n, np.float64) for n in steps])


def slot_inputs(t_switch: float, t_end: float, steps: dict[str, tuple[float, float]]):
    """step_table of the slot build's inputs vehicle[1..3].a0, 0 where `steps` has none."""
    return step_table(t_switch, t_end, {f"vehicle[{k}].a0": steps.get(f"vehicle[{k}].a0", (0, 0))
                                        for k in range(1, SLOTS + 1)})


@pytest.fixture(scope="module")
def slot_md(slot_fmu_path):
    return read_model_description(str(slot_fmu_path), validate=True)


@pytest.fixture(scope="module")
def slot_unzipdir(slot_fmu_path, tmp_path_factory) -> str:
    return extract(str(slot_fmu_path), unzipdir=str(tmp_path_factory.mktemp("slot_unzipped")))


def simulate_slots(unzipdir, md, start_values, inputs, stop_time, output_interval=1e-3):
    return simulate_fmu(unzipdir, model_description=md, fmi_type="CoSimulation",
                        start_time=0.0, stop_time=stop_time, input=inputs,
                        output_interval=output_interval, start_values=start_values)


# --- a. fmpy accepts it; its variables are the build's ---------------------------------------

def test_fmpy_validation_accepts_the_slot_fmu(slot_fmu_path, slot_md):
    assert validate_fmu(str(slot_fmu_path)) == []
    assert slot_md.fmiVersion == "2.0" and slot_md.coSimulation.modelIdentifier == "VehicleBridge"


def test_variables_are_the_builds(slot_md):
    var = {v.name: v for v in slot_md.modelVariables}
    inputs = sorted(v.name for v in slot_md.modelVariables if v.causality == "input")
    assert inputs == [f"vehicle[{k}].a0" for k in range(1, SLOTS + 1)]
    for name in (f"sensor[{SENSORS}].w", f"sensor[{SENSORS}].x", f"pier[{PIERS}].N",
                 f"vehicle[{SLOTS}].axle[{AXLES}].R", f"vehicle[{SLOTS}].kind"):
        assert name in var, name
    for name in (f"sensor[{SENSORS + 1}].w", f"pier[{PIERS + 1}].V", f"vehicle[{SLOTS + 1}].x",
                 f"vehicle[1].axle[{AXLES + 1}].R", "a0", "vehicle.v0", "contact.R1"):
        assert name not in var, name
    assert var["vehicle[1].kind"].start == "two_axle"
    assert var["vehicle[2].kind"].start == "none"
    assert var["pier[1].N"].causality == "output" and var["pier[1].N"].unit == "N"


def test_archive_holds_the_builds_description_and_build_toml(slot_fmu_path, slot_md):
    """modelDescription.xml is gen_model_description's for the build (plus the packed
    binaries' VendorAnnotations), resources/build.toml exactly the options given, and the
    documentation speaks the build's names."""
    exe = build_fmu.cargo_target_dir() / build_fmu.GEN_PROFILE / build_fmu.GEN_BIN
    generated = subprocess.run([str(exe), "--vehicles", "3", "--sensors", "5"], check=True,
                               stdout=subprocess.PIPE, text=True).stdout
    with zipfile.ZipFile(slot_fmu_path) as zf:
        packed = zf.read("modelDescription.xml").decode("utf-8")
        build_toml = zf.read("resources/build.toml").decode("utf-8")
        doc = zf.read("documentation/index.html").decode("utf-8")
        names = zf.namelist()
    start, end = packed.index("  <VendorAnnotations>"), packed.index("</VendorAnnotations>\n")
    assert packed[:start] + packed[end + len("</VendorAnnotations>\n"):] == generated
    assert build_toml == "vehicles = 3\nsensors = 5\n"
    assert "binaries/linux64/VehicleBridge.so" in names
    for v in slot_md.modelVariables:
        assert f"<td>{v.name}</td>" in doc, v.name
    for text in ("vehicle[1].v0", "vehicle[1].a0", "vehicle[1].v", "sensor[2].w",
                 "vehicle[k].axle[j].R", "pier[p].N", "resources/build.toml"):
        assert text in doc, text
    for text in ("'vehicle.v0'", "('a0'", "contact.R1", "vehicle.phi"):
        assert text not in doc, text


def test_documentation_quick_start_runs(slot_fmu_path, tmp_path):
    """The quick start of the slot FMU's index.html, run as it is next to the FMU: slot 1
    brakes from 40 m/s at 5 m/s2 for 2 s (30 m/s at the end) and sags the deck."""
    with zipfile.ZipFile(slot_fmu_path) as zf:
        doc = zf.read("documentation/index.html").decode("utf-8")
    code = html.unescape(re.search(r"<pre>(.*?)</pre>", doc, re.S).group(1))
    assert f"'{slot_fmu_path.name}'" in code
    shutil.copy(slot_fmu_path, tmp_path / slot_fmu_path.name)
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=True,
                         stdout=subprocess.PIPE, text=True).stdout.split()
    t, v, w = (float(x) for x in out)
    assert t == pytest.approx(4.6)
    assert v == pytest.approx(30.0, abs=1e-9)  # a0 integrated exactly: 40 - 5 * 2
    assert w < -1e-3  # the two-axle vehicle sags midspan 2 by millimetres (docs/validation.md)


# --- b. the default FMU's run, output by output -----------------------------------------------

def slot_counterpart(name: str) -> str | None:
    """The slot build's name of a default-FMU output (src/model/layout.rs,
    default_to_slot_outputs): slot 1's motion, body and axle channels; the deck and piers under
    their own names; None for the default vehicle's channels a slot does not have."""
    motion = {"vehicle.x": "x", "vehicle.v": "v", "vehicle.a": "a", "vehicle.v3": "body.w",
              "vehicle.phi": "body.pitch", "contact.R1": "axle[1].R", "contact.R2": "axle[2].R",
              "contact.R1x": "axle[1].Rx", "contact.R2x": "axle[2].Rx"}
    if name in motion:
        return f"vehicle[1].{motion[name]}"
    return None if name.startswith("vehicle.") else name


def test_slot_one_runs_example_2_case_3_as_the_default_fmu(
        unzipdir, model_description, slot_unzipdir, slot_md):
    """Example 2 case 3 (v0 = 40 m/s, a0 = -5 m/s2 until v = 30 m/s at t = 2 s, then 0) in the
    default FMU and in slot 1 (two_axle; slots 2, 3 none) of the slot build, sensors 1-4 at the
    default FMU's positions."""
    stop, dt = 4.6, 1e-3
    default_start = {v.name: float(v.start) for v in model_description.modelVariables
                     if re.fullmatch(r"sensor\[\d+\]\.x", v.name)}
    d = simulate_fmu(unzipdir, model_description=model_description, fmi_type="CoSimulation",
                     start_time=0.0, stop_time=stop, output_interval=dt,
                     start_values={"vehicle.v0": 40.0},
                     input=step_table(2.0, 5.0, {"a0": (-5.0, 0.0)}))
    s = simulate_slots(slot_unzipdir, slot_md,
                       {"vehicle[1].kind": "two_axle", "vehicle[2].kind": "none",
                        "vehicle[3].kind": "none", "vehicle[1].v0": 40.0, **default_start},
                       slot_inputs(2.0, 5.0, {"vehicle[1].a0": (-5.0, 0.0)}), stop)
    assert np.array_equal(d["time"], s["time"])
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    compared, bad = [], []
    for name in outputs:
        other = slot_counterpart(name)
        if other is None:
            continue
        assert other in s.dtype.names, f"{name}: no {other} in the slot build"
        peak = np.max(np.abs(d[name]))
        worst = np.max(np.abs(d[name] - s[other]))
        # The two builds run the same equations on the same numbers: agreement to rounding,
        # 1e-9 of the channel's peak (far below any modelling effect; a wrong binding or
        # sensor position differs by percents).
        if not (peak > 0.0 and worst <= 1e-9 * peak):
            bad.append(f"{name} vs {other}: worst {worst:.3e} of peak {peak:.3e}")
        compared.append(name)
    assert not bad, "\n".join(bad)
    assert {"vehicle.x", "vehicle.v3", "contact.R1", "sensor[4].w", "pier[4].V"} <= set(compared)
    assert d["vehicle.x"][-1] > 120.0  # the front axle crossed the deck
    assert s["vehicle[1].v"][-1] == pytest.approx(30.0, abs=1e-9)
    # Empty slots, and the axles a two-axle vehicle does not have, read exactly 0.
    zeros = [n for n in s.dtype.names if n.startswith(("vehicle[2].", "vehicle[3]."))]
    zeros += [f"vehicle[1].axle[{j}].{q}" for j in range(3, AXLES + 1) for q in ("R", "Rx")]
    assert len(zeros) > 2 * (5 + 2 * AXLES)
    assert all(np.all(s[n] == 0.0) for n in zeros), [n for n in zeros if np.any(s[n] != 0.0)]
    # The fifth sensor, beyond the default FMU's, reads the deck too.
    assert np.max(np.abs(s["sensor[5].w"])) > 0.0


# --- c. two vehicles, each with its own a0 ----------------------------------------------------

TWO = {"vehicle[1].kind": "two_axle", "vehicle[2].kind": "two_axle", "vehicle[3].kind": "none",
       "vehicle[1].v0": 30.0, "vehicle[2].v0": 30.0, "vehicle[1].x0": 0.0,
       "vehicle[2].x0": -30.0}


def two_inputs(t_end: float):
    """Slot 1 cruises until t = 0.5 s, then brakes at 4 m/s2; slot 2 cruises (a0 = 0)."""
    return slot_inputs(0.5, t_end, {"vehicle[1].a0": (0.0, -4.0)})


def test_two_vehicles_each_follow_their_own_a0(slot_unzipdir, slot_md):
    stop = 3.0
    r = simulate_slots(slot_unzipdir, slot_md, TWO, two_inputs(stop + 1.0), stop)
    t = r["time"]
    tb = np.maximum(t - 0.5, 0.0)
    v1, x1 = 30.0 - 4.0 * tb, 30.0 * t - 2.0 * tb**2
    # The averaged motion is prescribed by a0 (docs/model.md, "Braking and acceleration") and
    # integrated exactly for a0 constant over a step: only rounding, 1e-9 relative.
    assert np.max(np.abs(r["vehicle[1].v"] - v1)) <= 1e-9 * 30.0
    assert np.max(np.abs(r["vehicle[1].x"] - x1)) <= 1e-9 * np.max(x1)
    assert np.max(np.abs(r["vehicle[2].v"] - 30.0)) <= 1e-9 * 30.0
    assert np.max(np.abs(r["vehicle[2].x"] - (-30.0 + 30.0 * t))) <= 1e-9 * 60.0
    assert np.all(r["vehicle[1].a"][t >= 0.5 + 1e-9] == -4.0)
    assert np.all(r["vehicle[1].a"][t < 0.5 - 1e-9] == 0.0)
    assert np.all(r["vehicle[2].a"] == 0.0)
    # Slot 2 is a vehicle on the deck: its wheels carry its weight (R1 + R2 averaged over the
    # last second within 2 % of (m1 + m2 + m3) g = 196.2 kN; the wheel modes ring about it).
    late = t >= 2.0
    load = np.mean(r["vehicle[2].axle[1].R"][late] + r["vehicle[2].axle[2].R"][late])
    assert load == pytest.approx(20e3 * 9.81, rel=0.02)

    # The same run without slot 2: the deck's response changes (a sanity check, not a
    # tolerance: the second vehicle adds its 196 kN), slot 1's motion does not (it is a0's).
    one = simulate_slots(slot_unzipdir, slot_md, {**TWO, "vehicle[2].kind": "none"},
                         two_inputs(stop + 1.0), stop)
    assert np.array_equal(one["vehicle[1].v"], r["vehicle[1].v"])
    assert np.all(one["vehicle[2].x"] == 0.0)
    for m in range(1, SENSORS + 1):
        w2, w1 = r[f"sensor[{m}].w"], one[f"sensor[{m}].w"]
        assert np.max(np.abs(w2 - w1)) > 0.1 * np.max(np.abs(w1)), f"sensor[{m}].w"


def test_two_vehicles_stopped_on_the_deck_rest_on_the_piers(slot_unzipdir, slot_md):
    """Statics: both vehicles brake to a stop on the deck (slot 1 from 4 m/s at 4 m/s2 at
    x = 60 m, slot 2 from 2 m/s at 1 m/s2 at x = 20 m, its rear axle at 6 m), and the
    vibration decays (5 % bridge damping; the suspensions' own). The piers are the deck's only
    supports and the bridge's own weight is not applied (docs/model.md: gravity acts on the
    vehicle masses only), so at rest the piers' vertical base reactions pier[p].N sum to the
    two vehicles' weight, 2 (m1 + m2 + m3) g, and so do the vehicles' contact forces."""
    stop = 60.0
    start = {**TWO, "vehicle[1].x0": 60.0, "vehicle[1].v0": 4.0,
             "vehicle[2].x0": 20.0, "vehicle[2].v0": 2.0, "bridge.dampingRatio": 0.05}
    inputs = slot_inputs(stop, stop + 1.0, {"vehicle[1].a0": (-4.0, -4.0),
                                           "vehicle[2].a0": (-1.0, -1.0)})
    r = simulate_slots(slot_unzipdir, slot_md, start, inputs, stop, output_interval=1e-2)
    assert r["vehicle[1].v"][-1] == 0.0 and r["vehicle[2].v"][-1] == 0.0
    assert r["vehicle[1].x"][-1] == pytest.approx(62.0, abs=1e-9)  # 60 + 4^2 / (2 * 4)
    assert r["vehicle[2].x"][-1] == pytest.approx(22.0, abs=1e-9)  # 20 + 2^2 / (2 * 1)
    weight = 2 * 20e3 * 9.81
    last = r["time"] >= stop - 5.0
    reactions = sum(r[f"pier[{p}].N"][last] for p in range(1, PIERS + 1))
    contact = sum(r[f"vehicle[{k}].axle[{j}].R"][last] for k in (1, 2) for j in (1, 2))
    # Exact at rest; what is left is the decaying vibration (a 2.4 Hz mode): measured over
    # the last 5 s, 2.2e-12 of the weight for the reactions and 3.1e-12 for the contact
    # forces (3.5e-9 and 2.0e-9 at a 40 s stop, 2.8e-7 and 1.5e-7 at 30 s). 1e-9: a margin of
    # 300 over the measured residual, and far below a missing axle or pier (percents).
    assert np.max(np.abs(reactions / weight - 1.0)) <= 1e-9
    assert np.max(np.abs(contact / weight - 1.0)) <= 1e-9
    # Under two vehicles on spans 1 and 2 the first three piers are pressed down.
    assert all(np.all(r[f"pier[{p}].N"][last] > 1e4) for p in range(1, PIERS))


# --- d. a build.toml the FMU refuses ----------------------------------------------------------

@pytest.mark.parametrize("build_toml, said", [
    ("vehicles = 3\nsensors = 5\nwheels = 2\n", "build.toml: unknown key wheels"),
    ("vehicles = 0\nsensors = 5\n", "build.toml: build: vehicles = 0"),
    # A valid build, but not the one modelDescription.xml (its GUID) describes.
    ("vehicles = 2\nsensors = 5\n", "GUID mismatch"),
])
def test_a_refused_build_toml_fails_instantiation_with_a_logged_message(
        slot_fmu_path, slot_md, tmp_path, build_toml, said):
    unzipdir = extract(str(slot_fmu_path), unzipdir=str(tmp_path / "fmu"))
    (tmp_path / "fmu" / "resources" / "build.toml").write_text(build_toml)
    log = []

    def logger(_env, _instance, status, _category, message):
        log.append((status, message.decode("utf-8", "replace")))

    with pytest.raises(Exception, match="Failed to instantiate"):
        simulate_fmu(unzipdir, model_description=slot_md, fmi_type="CoSimulation",
                     stop_time=0.01, logger=logger)
    messages = [m for status, m in log if status >= 3]  # fmi2Error (3) or fmi2Fatal (4)
    assert any(said in m for m in messages), log


# --- packing: default file name, refused options ----------------------------------------------

def test_slot_build_file_names(slot_md, slot_fmu_path, tmp_path):
    with zipfile.ZipFile(slot_fmu_path) as zf:
        (tmp_path / "md.xml").write_bytes(zf.read("modelDescription.xml"))
    info = md_variables.read(tmp_path / "md.xml")
    name = lambda **o: build_fmu.SlotBuild(o, "").file_name(info)  # noqa: E731
    assert name(vehicles=3, sensors=5) == "VehicleBridge-3v5s.fmu"
    assert name(vehicles=3) == "VehicleBridge-3v5s.fmu"  # M from the table
    assert name(vehicles=3, axles=8, piers=4) == "VehicleBridge-3v5s-8a-4p.fmu"


def run_build(*args, env=None):
    return subprocess.run([sys.executable, str(BUILD_SCRIPT), "--no-cargo", "--platforms",
                           "linux64", *args], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, env=env)


@pytest.mark.parametrize("args, said", [
    (["--vehicles", "0"], "gen_model_description: build: vehicles = 0"),
    (["--vehicles", "2", "--sensors", "1001"], "sensors = 1001 (allowed: >= 0 and <= 1000)"),
    (["--vehicles", "two"], "--vehicles two: not a count"),
    (["--sensors", "5"], "a slot build needs --vehicles N"),
])
def test_refused_options_are_reported(slot_fmu_path, tmp_path, args, said):
    out = tmp_path / "x.fmu"
    run = run_build(*args, "--out", str(out))
    assert run.returncode != 0 and said in run.stderr, run.stderr
    assert not out.exists()


def test_binaries_are_the_default_fmus(fmu_path, slot_fmu_path, tmp_path):
    """conftest packs the slot build with --binaries-from fmu_path: the default FMU's binaries,
    byte for byte, for every platform it ships (the cross-binary tests run the slot build on
    each), and their list in the modelDescription's VendorAnnotations."""
    def binaries(fmu):
        with zipfile.ZipFile(fmu) as zf:
            return {n: zf.read(n) for n in zf.namelist() if n.startswith("binaries/")}

    shipped = binaries(fmu_path)
    assert shipped and binaries(slot_fmu_path) == shipped
    with zipfile.ZipFile(slot_fmu_path) as zf:
        md = zf.read("modelDescription.xml").decode("utf-8")
    for name in shipped:
        assert f'<Platform folder="{name.split("/")[1]}"' in md, name
    # A platform that the FMU given does not ship, or an FMU without binaries: refused, named.
    bare = tmp_path / "bare.fmu"
    with zipfile.ZipFile(bare, "w") as zf:
        zf.writestr("modelDescription.xml", "<fmiModelDescription/>")
    for given, platforms, said in ((bare, [], "ships no binary of linux64"),
                                   (bare, ["--platforms", "linux64"], "has no linux64 binary"),
                                   (slot_fmu_path, ["--platforms", "linux64,mips"],
                                    "unknown platform(s) ['mips']")):
        out = tmp_path / "x.fmu"
        run = subprocess.run([sys.executable, str(BUILD_SCRIPT), "--no-cargo", *platforms,
                              "--binaries-from", str(given), "--vehicles", "2", "--out",
                              str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        assert run.returncode != 0 and said in run.stderr, run.stderr
        assert not out.exists()


def test_no_cargo_without_gen_model_description_fails_clearly(tmp_path):
    env = {**os.environ, "CARGO_TARGET_DIR": str(tmp_path / "empty-target")}
    run = run_build("--vehicles", "2", "--out", str(tmp_path / "x.fmu"), env=env)
    assert run.returncode != 0
    assert "gen_model_description not found" in run.stderr, run.stderr
    assert "cargo build --profile ci --bin gen_model_description" in run.stderr


def test_traffic_md_example_prints_what_the_page_says(slot_fmu_path, tmp_path):
    """docs/traffic.md, "Slot builds": the FMPy example, run on the two-slot build it names
    (packed here as the page says, into a dist/ of a scratch folder), prints the page's
    output exactly."""
    text = (ROOT / "docs" / "traffic.md").read_text(encoding="utf-8")
    section = text[text.index("## Slot builds"):text.index("## From Rust")]
    code, = re.findall(r"```python\n(.*?)```", section, re.S)
    printed, = re.findall(r"it prints\n\n```text\n(.*?)```", section, re.S)
    assert "python3 scripts/build_fmu.py --vehicles 2 --platforms linux64" in section
    run = run_build("--vehicles", "2", "--out", str(tmp_path / "dist" / "VehicleBridge-2v4s.fmu"))
    assert run.returncode == 0, run.stderr
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=True,
                         stdout=subprocess.PIPE, text=True).stdout
    assert out == printed
