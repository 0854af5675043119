//! Vehicle files (`vehicle[k].file`) in a slot build, through the C functions: a moving-force
//! vehicle and the AVE S-103 train from TOML files in the FMU's resources, each checked
//! against what its model makes exact (a moving force's contact force is its load P; a train
//! at rest on the approach carries its static axle loads), and the refusals of a file that
//! clashes with the slot's own rows or is malformed, each naming what is wrong.
mod fmi_support;

use fmi_support::Fmu;
use std::ffi::CString;
use std::path::PathBuf;
use vbi_physics::vehicle::trains;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::build::{Build, BUILD_FILE};
use vehicle_bridge::model::guid::guid_of;
use vehicle_bridge::model::layout::{shared, Layout};

/// A slot build's FMU with `files` (name, text) in its resources folder.
struct SlotFmu {
    fmu: Fmu,
    layout: std::sync::Arc<Layout>,
    dir: PathBuf,
}

impl SlotFmu {
    fn new(tag: &str, build: &str, files: &[(&str, &str)]) -> SlotFmu {
        let dir = std::env::temp_dir().join(format!("vb_vfile_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(BUILD_FILE), build).unwrap();
        for (name, text) in files {
            std::fs::write(dir.join(name), text).unwrap();
        }
        let layout = shared(Build::from_toml(build).unwrap()).unwrap();
        let guid = CString::new(guid_of(&layout)).unwrap();
        let uri = format!("file://{}", dir.display()).replace(' ', "%20");
        let fmu = Fmu::try_new(tag, &guid, Some(&uri), false).unwrap_or_else(|r| panic!("{r:?}"));
        // SAFETY: a live instance.
        fmu.ok(unsafe { fmi2SetupExperiment(fmu.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
        fmu.ok(unsafe { fmi2EnterInitializationMode(fmu.c) });
        SlotFmu { fmu, layout, dir }
    }

    fn vr(&self, name: &str) -> u32 {
        self.layout
            .by_name(name)
            .unwrap_or_else(|| panic!("no {name}"))
            .0
    }

    fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { fmi2SetReal(self.fmu.c, &self.vr(name), 1, &x) }
    }

    fn set_string(&self, name: &str, text: &str) -> fmi2Status {
        let text = CString::new(text).unwrap();
        // SAFETY: one-element arrays; the string outlives the call.
        unsafe { fmi2SetString(self.fmu.c, &self.vr(name), 1, &text.as_ptr()) }
    }

    fn real(&self, name: &str) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        self.fmu
            .ok(unsafe { fmi2GetReal(self.fmu.c, &self.vr(name), 1, &mut x) });
        x
    }
}

impl Drop for SlotFmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

const MOVING_FORCES: &str = "kind = \"moving_force\"\nmass = 20000\n\
    [[axle]]\nP = 100e3\nd = 0\n[[axle]]\nP = 150e3\nd = 4.5\n";

#[test]
fn a_moving_force_vehicle_from_a_file_carries_its_loads() {
    let s = SlotFmu::new("mf", "vehicles = 2\n", &[("forces.toml", MOVING_FORCES)]);
    s.fmu.ok(s.set_string("vehicle[1].kind", "none"));
    s.fmu.ok(s.set_string("vehicle[2].file", "forces.toml"));
    s.fmu.ok(s.set_real("vehicle[2].x0", -5.0));
    s.fmu.ok(s.set_real("vehicle[2].v0", 20.0));
    s.fmu.ok(s.fmu.exit_init());
    let h = 0.002;
    let mut on_deck = false;
    for step in 0..1000 {
        s.fmu
            .ok(s.set_real("vehicle[2].a0", if step < 500 { 0.0 } else { -3.0 }));
        s.fmu.ok(s.fmu.step(step as f64 * h, h));
        // A moving force's contact force is its load, exactly, wherever the axle is; its
        // longitudinal force the braking share -m_j a0 (m_j = mass P_j / sum P); the
        // tolerance is the rounding of the step's solve (contact springs of 3.85e10 N/m).
        let a0 = if step < 500 { 0.0 } else { -3.0 };
        for (j, p) in [(1, 100e3), (2, 150e3)] {
            let r = s.real(&format!("vehicle[2].axle[{j}].R"));
            let rx = s.real(&format!("vehicle[2].axle[{j}].Rx"));
            assert!((r - p).abs() <= 1e-6 * p, "step {step}: axle {j} R = {r}");
            let m_j = 20000.0 * p / 250e3;
            assert!(
                (rx + m_j * a0).abs() <= 1e-6 * p,
                "step {step}: axle {j} Rx = {rx}"
            );
        }
        assert_eq!(
            s.real("vehicle[2].axle[3].R"),
            0.0,
            "an axle it does not have"
        );
        assert_eq!(s.real("vehicle[1].x"), 0.0, "an empty slot");
        // sensor 1 is at mid first span, which the loads cross in the first 1.5 s.
        on_deck |= s.real("sensor[1].w") < -1e-4;
    }
    assert!(on_deck, "the loads bent the deck");
    assert_eq!(s.real("vehicle[2].length"), 4.5, "the last axle's d");
    assert_eq!(s.real("vehicle[1].length"), 0.0, "an empty slot");
    // 1 s at 20 m/s, then 1 s braking at 3 m/s2: x = -5 + 20 + 20 - 1.5.
    let x = s.real("vehicle[2].x");
    assert!((x - 33.5).abs() < 1e-9, "x = {x}");
}

#[test]
fn the_ave_s103_from_a_file_stands_on_its_static_axle_loads() {
    let s = SlotFmu::new(
        "ave",
        "vehicles = 1\naxles = 32\n",
        &[("ave.toml", "kind = \"train\"\npreset = \"ave_s103\"\n")],
    );
    s.fmu.ok(s.set_string("vehicle[1].file", "ave.toml"));
    // At rest far behind the deck (the train is 200 m long), on rigid smooth ground.
    s.fmu.ok(s.set_real("vehicle[1].x0", -300.0));
    s.fmu.ok(s.set_real("vehicle[1].v0", 0.0));
    s.fmu.ok(s.fmu.exit_init());
    let model = vbi_physics::VehicleKind::Train(trains::ave_s103()).assemble();
    let loads = model.static_wheel_loads(9.81).unwrap();
    assert_eq!(loads.len(), 32);
    for step in 0..50 {
        s.fmu.ok(s.fmu.step(step as f64 * 0.01, 0.01));
    }
    // Started in static equilibrium, the train stays in it: each axle's force is its static
    // load to the rounding of the solve.
    for (j, load) in loads.iter().enumerate() {
        let r = s.real(&format!("vehicle[1].axle[{}].R", j + 1));
        assert!(
            (r - load).abs() <= 1e-6 * load,
            "axle {}: {r} vs {load}",
            j + 1
        );
    }
    assert_eq!(s.real("vehicle[1].length"), model.length());
    let total: f64 = loads.iter().sum();
    assert!(
        (total / 9.81 - 482.8e3).abs() < 0.1e3,
        "482.8 t: {}",
        total / 9.81
    );
}

/// What a refusal case sets on the instance before initialization ends.
type Setter = dyn Fn(&SlotFmu);

fn refusal(tag: &str, files: &[(&str, &str)], set: impl Fn(&SlotFmu)) -> String {
    let s = SlotFmu::new(tag, "vehicles = 2\n", files);
    set(&s);
    assert_ne!(s.fmu.exit_init(), fmi2Status::fmi2OK);
    s.fmu.last_error()
}

#[test]
fn a_file_that_clashes_or_is_malformed_is_refused_by_name() {
    let files = [
        ("forces.toml", MOVING_FORCES),
        ("typo.toml", "kind = \"three_axle\"\nmass = 1\n"),
        (
            "bad.toml",
            "kind = \"moving_force\"\n[[axle]]\nP = -1\nd = 0\n",
        ),
    ];
    let cases: [(&str, &Setter, &str); 5] = [
        (
            "kind",
            &|s| {
                s.fmu.ok(s.set_string("vehicle[2].kind", "two_axle"));
                s.fmu.ok(s.set_string("vehicle[2].file", "forces.toml"));
            },
            "vehicle[2].kind = \"two_axle\" is out of range (allowed: \"none\" (its start value)",
        ),
        (
            "param",
            &|s| {
                s.fmu.ok(s.set_string("vehicle[2].file", "forces.toml"));
                s.fmu.ok(s.set_real("vehicle[2].m3", 9000.0));
            },
            "vehicle[2].m3",
        ),
        (
            "missing",
            &|s| s.fmu.ok(s.set_string("vehicle[2].file", "nowhere.toml")),
            "cannot read vehicle[2].file",
        ),
        (
            "typo",
            &|s| s.fmu.ok(s.set_string("vehicle[2].file", "typo.toml")),
            "mass is not a parameter of three_axle",
        ),
        (
            "range",
            &|s| s.fmu.ok(s.set_string("vehicle[2].file", "bad.toml")),
            "vehicle[2].file \"bad.toml\": axle[1].P = -1 is out of range",
        ),
    ];
    for (tag, set, wanted) in cases {
        let e = refusal(tag, &files, set);
        eprintln!("{tag}: {e}");
        assert!(e.contains(wanted), "{tag}: {e}");
    }
}
