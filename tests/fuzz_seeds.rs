//! The committed seed corpus of the fuzz targets (fuzz/seeds/<target>/), and its check.
//!
//! `cargo test --test fuzz_seeds` checks that every seed is what its target expects: the
//! serialized FMU states deserialize in this build (they carry the GUID, which changes with
//! the variable table), the parameter records and call sequences decode to the calls the
//! seed's name says. `VBI_WRITE_FUZZ_SEEDS=1 cargo test --test fuzz_seeds` rewrites them.
//!
//! Each seed is a realistic starting point the fuzzer mutates from: states taken in each
//! reachable FMI state (and of a bridge other than the default, so that restoring rebuilds the
//! model), parameter sets of the paper's cases and of the absurd values masters send, and
//! the call sequences of common masters, and slot builds with vehicles by kind and from files
//! (moving forces, trains), refused kinds and files, and states carried to other builds.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::sequence_ops::OPS;
use fmi_support::*;
use std::path::{Path, PathBuf};
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VarType, VARIABLES};

fn dir(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target)
}

fn writing() -> bool {
    std::env::var_os("VBI_WRITE_FUZZ_SEEDS").is_some()
}

/// Writes the seeds (when asked) or checks the committed ones are byte-identical.
fn write_or_check(target: &str, seeds: &[(String, Vec<u8>)], exact: bool) {
    let d = dir(target);
    if writing() {
        std::fs::create_dir_all(&d).unwrap();
        for (name, bytes) in seeds {
            std::fs::write(d.join(name), bytes).unwrap();
        }
        return;
    }
    for (name, bytes) in seeds {
        let path = d.join(name);
        let committed = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; rewrite with VBI_WRITE_FUZZ_SEEDS=1",
                path.display()
            )
        });
        if exact {
            assert_eq!(
                &committed, bytes,
                "{name}: rewrite with VBI_WRITE_FUZZ_SEEDS=1"
            );
        }
    }
}

fn state_seeds() -> Vec<(String, Vec<u8>)> {
    let mut seeds = Vec::new();
    let f = Fmu::new("seed");
    seeds.push(("instantiated.bin".to_string(), f.serialize_current()));
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    seeds.push(("initialization.bin".to_string(), f.serialize_current()));
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    let mut t = 0.0;
    for _ in 0..20 {
        f.ok(f.set_real("a0", -3.0));
        f.ok(f.step(t, 1e-3));
        t += 1e-3;
    }
    seeds.push(("step_complete.bin".to_string(), f.serialize_current()));
    f.ok(unsafe { fmi2Terminate(f.c) });
    seeds.push(("terminated.bin".to_string(), f.serialize_current()));
    // Error after a refused step: the state still holds the run.
    let g = Fmu::ready("seed_error");
    g.ok(g.step(0.0, 1e-3));
    assert_eq!(g.step(1.0, 1e-3), fmi2Status::fmi2Error);
    seeds.push(("error.bin".to_string(), g.serialize_current()));
    // Another bridge (one span, four elements, on a rough road): restoring rebuilds the model.
    let h = Fmu::new("seed_small");
    h.ok(h.set_integer("bridge.nSpans", 1));
    h.ok(h.set_integer("bridge.elementsPerSpan", 4));
    h.ok(h.set_real("road.Gd", 1e-6));
    h.ok(h.set_real("road.nMax", 2.0));
    for k in 1..=4 {
        h.ok(h.set_real(&format!("sensor[{k}].x"), 10.0 * k as f64 - 5.0));
    }
    h.ok(unsafe { fmi2SetupExperiment(h.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    h.ok(unsafe { fmi2EnterInitializationMode(h.c) });
    h.ok(unsafe { fmi2ExitInitializationMode(h.c) });
    h.ok(h.step(0.0, 5e-3));
    seeds.push(("one_span_rough.bin".to_string(), h.serialize_current()));
    seeds
}

/// Index of a variable among the settable ones (the parameters target's first record byte).
fn settable_index(name: &str) -> u8 {
    let k = VARIABLES
        .iter()
        .filter(|v| v.spec.causality != Causality::Output)
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is not settable"));
    u8::try_from(k).unwrap()
}

/// One 9-byte record of the parameters target.
#[derive(Clone, Copy)]
enum Set {
    Real(&'static str, f64),
    Integer(&'static str, i32),
    Boolean(&'static str, bool),
    /// One of the target's `STRINGS`, by index.
    Text(&'static str, u8),
}

fn record(set: Set) -> [u8; 9] {
    let mut r = [0u8; 9];
    let (name, ty) = match set {
        Set::Real(n, x) => {
            r[1..9].copy_from_slice(&x.to_le_bytes());
            (n, VarType::Real)
        }
        Set::Integer(n, i) => {
            r[1..5].copy_from_slice(&i.to_le_bytes());
            (n, VarType::Integer)
        }
        Set::Boolean(n, b) => {
            r[1] = u8::from(b);
            (n, VarType::Boolean)
        }
        Set::Text(n, k) => {
            r[1] = 128;
            r[2] = k;
            (n, VarType::String)
        }
    };
    assert_eq!(by_type(name), ty, "{name}");
    r[0] = settable_index(name);
    r
}

fn by_type(name: &str) -> VarType {
    VARIABLES.iter().find(|v| v.name == name).unwrap().spec.ty
}

fn parameter_seeds() -> Vec<(String, Vec<u8>)> {
    use Set::*;
    let sets: &[(&str, &[Set])] = &[
        ("defaults", &[]),
        (
            "ex1_case1",
            &[Integer("bridge.nSpans", 1), Real("vehicle.v0", 20.0)],
        ),
        (
            "brake_to_stop",
            &[Real("vehicle.v0", 5.0), Real("a0", -5.0)],
        ),
        (
            "rough_road",
            &[
                Real("road.Gd", 16e-6),
                Real("road.nMax", 4.0),
                Integer("road.seed", 7),
            ],
        ),
        ("profile_dev_zero", &[Text("road.profileFile", 4)]),
        ("profile_missing", &[Text("road.profileFile", 2)]),
        (
            "unstable_newmark",
            &[Real("solver.beta", 0.0), Real("solver.gamma", 0.5)],
        ),
        (
            "stiff_and_light",
            &[
                Real("vehicle.K1", 1e15),
                Real("vehicle.m1", 1e-3),
                Real("solver.dt", 1e-5),
            ],
        ),
        (
            "sensor_off_deck",
            &[
                Real("sensor[1].x", 1e3),
                Boolean("contact.continuous", false),
            ],
        ),
        ("nan_speed", &[Real("vehicle.v0", f64::NAN)]),
    ];
    sets.iter()
        .map(|(name, records)| {
            let bytes = records.iter().flat_map(|s| record(*s)).collect();
            (format!("{name}.bin"), bytes)
        })
        .collect()
}

fn op(name: &str) -> u8 {
    let k = OPS.iter().position(|o| *o == name);
    u8::try_from(k.unwrap_or_else(|| panic!("no op {name}"))).unwrap()
}

fn sequence_seeds() -> Vec<(String, Vec<u8>)> {
    // (name, calls; a number after a call is its argument byte)
    let init = [
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
    ];
    let mut seeds = Vec::new();
    let mut push = |name: &str, calls: &[&str]| {
        let bytes = calls
            .iter()
            .map(|c| c.parse::<u8>().unwrap_or_else(|_| op(c)))
            .collect();
        seeds.push((format!("{name}.bin"), bytes));
    };
    let mut fmpy_like: Vec<&str> = init.to_vec();
    for _ in 0..5 {
        fmpy_like.extend(["fmi2SetReal", "100", "fmi2DoStep", "0", "fmi2GetReal"]);
    }
    fmpy_like.extend(["fmi2Terminate", "fmi2FreeInstance"]);
    push("fmpy_like", &fmpy_like);
    let mut rollback: Vec<&str> = init.to_vec();
    rollback.extend([
        "fmi2GetFMUstate",
        "0",
        "fmi2DoStep",
        "3",
        "fmi2SetFMUstate",
        "0",
        "fmi2DoStep",
        "1",
        "fmi2DeSerializeFMUstate",
        "0",
        "1",
        "fmi2SetFMUstate",
        "1",
        "fmi2FreeFMUstate",
        "0",
    ]);
    push("rollback", &rollback);
    let mut mistakes: Vec<&str> = init.to_vec();
    mistakes.extend([
        "fmi2DoStep@wrongTime",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2SetInteger",
        "fmi2ExitInitializationMode",
        "fmi2SetInteger",
        "fmi2GetRealStatus",
        "fmi2Reset",
    ]);
    push("master_mistakes", &mistakes);
    push(
        "before_initialization",
        &[
            "fmi2GetReal",
            "fmi2SetReal",
            "40",
            "fmi2SetRealInputDerivatives",
            "fmi2DoStep",
            "0",
        ],
    );
    seeds
}

/// The slot-build target's seeds (input format: tests/fmi_support/slot_input.rs).
fn slot_build_seeds() -> Vec<(String, Vec<u8>)> {
    use fmi_support::slot_input::*;
    use vehicle_bridge::model::build::Build;
    use vehicle_bridge::model::layout::shared;
    /// The header of a build of `v` slots, `s` sensors, `j` axles, 4 piers, with the vehicle
    /// file `template` (none: the file is the insert alone), the other build `other` and the
    /// records set in initialization mode when `init_first`.
    fn header(
        v: u8,
        s: u8,
        j: u8,
        template: Option<usize>,
        other: u8,
        init_first: bool,
    ) -> [u8; HEADER] {
        let mut h = [0u8; HEADER];
        h[0] = (v - 1) | u8::from(init_first) << 2 | other << 3;
        (h[1], h[2], h[3]) = (s - 1, j - 1, 3);
        h[4] = u8::try_from(template.unwrap_or(TEMPLATES.len())).unwrap();
        h[5] = 255; // the insert after the template
        h
    }
    let mut seeds = Vec::new();
    let mut push = |name: &str,
                    h: [u8; HEADER],
                    insert: &str,
                    build: Option<&str>,
                    sets: &[(&str, Set)],
                    ops: &[&str]| {
        let b = match build {
            Some(text) => Build::from_toml(text).unwrap(),
            None => build_of(&h),
        };
        let layout = shared(b).unwrap();
        let records: Vec<_> = sets.iter().map(|(n, v)| record(&layout, n, *v)).collect();
        let bytes = encode(
            h,
            insert.as_bytes(),
            build.map(str::as_bytes),
            &records,
            ops,
        );
        seeds.push((format!("{name}.bin"), bytes));
    };
    let file = |f: &str| choice(FILES, f);
    let kind = |k: &str| choice(KINDS, k);
    // The default FMU's vehicle in slot 1; its state refused by the default FMU.
    push(
        "two_axle_in_slot_1",
        header(1, 4, 8, None, 0, false),
        "",
        None,
        &[("vehicle[1].v0", Set::Real(20.0))],
        &[
            "fmi2DoStep",
            "fmi2DoStep",
            "fmi2SetReal",
            "0",
            "100",
            "fmi2DoStep",
            "fmi2GetReal",
        ],
    );
    push(
        "moving_force_file",
        header(2, 4, 8, Some(1), 2, false),
        "",
        None,
        &[
            ("vehicle[1].kind", kind("none")),
            ("vehicle[2].file", file(VEHICLE_FILE)),
            ("vehicle[2].x0", Set::Real(-5.0)),
            ("vehicle[2].v0", Set::Real(20.0)),
        ],
        &[
            "fmi2DoStep",
            "fmi2DoStep",
            "fmi2SetReal",
            "1",
            "80",
            "fmi2DoStep",
            "fmi2DoStep",
        ],
    );
    push(
        "train_preset_file",
        header(1, 4, 32, Some(2), 3, true),
        "",
        None,
        &[
            ("vehicle[1].file", file(URI)),
            ("vehicle[1].x0", Set::Real(-300.0)),
            ("vehicle[1].v0", Set::Real(0.0)),
        ],
        &["fmi2DoStep", "fmi2DoStep", "fmi2GetReal"],
    );
    // Refused at initialization; then reset and run on the defaults.
    push(
        "refused_kind",
        header(2, 4, 8, None, 0, false),
        "",
        None,
        &[("vehicle[2].kind", kind("moving_force"))],
        &[
            "fmi2Reset",
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2DoStep",
        ],
    );
    push(
        "file_and_kind_clash",
        header(2, 4, 8, Some(1), 0, true),
        "",
        None,
        &[
            ("vehicle[2].kind", kind("two_axle")),
            ("vehicle[2].file", file(VEHICLE_FILE)),
        ],
        &[],
    );
    push(
        "malformed_file",
        header(1, 4, 8, None, 0, false),
        "kind = \"moving_force\"\n[[axle]]\nP = [1,\n",
        None,
        &[("vehicle[1].file", file(ABSOLUTE))],
        &[],
    );
    // A rollback across reset, and the final state into a build of another slot count.
    push(
        "cross_build_state",
        header(3, 6, 8, Some(0), 1, false),
        "",
        None,
        &[
            ("vehicle[2].file", file(VEHICLE_FILE)),
            ("vehicle[2].x0", Set::Real(-20.0)),
            ("vehicle[3].kind", kind("sprung_mass")),
            ("vehicle[3].x0", Set::Real(-40.0)),
        ],
        &[
            "fmi2DoStep",
            "fmi2GetFMUstate",
            "0",
            "fmi2DoStep",
            "fmi2SetFMUstate",
            "0",
            "fmi2DoStep",
            "fmi2Terminate",
            "fmi2Reset",
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2SetFMUstate",
            "0",
            "fmi2DeSerializeFMUstate",
            "0",
            "1",
            "fmi2DoStep",
        ],
    );
    // A longer file of the input's own bytes (libFuzzer's length limit starts at the longest
    // seed): a train of three cars of three kinds, one a moving force.
    push(
        "train_of_three_kinds",
        header(2, 3, 12, None, 3, false),
        "kind = \"train\"\n[[car]]\nkind = \"three_axle\"\nm3 = 9000.0\n[[car]]\n\
         kind = \"sprung_mass\"\ngap = 2.5\n[[car]]\nkind = \"moving_force\"\ngap = 3.0\n\
         mass = 1000.0\n[[car.axle]]\nP = 5e4\nd = 0.0\n[[car.axle]]\nP = 5e4\nd = 1.2\n",
        None,
        &[
            ("vehicle[1].kind", kind("none")),
            ("vehicle[2].file", file(URI)),
            ("vehicle[2].x0", Set::Real(-25.0)),
            ("vehicle[2].v0", Set::Real(15.0)),
        ],
        &[
            "fmi2DoStep",
            "fmi2SetReal",
            "1",
            "64",
            "fmi2DoStep",
            "fmi2GetFMUstate",
            "1",
            "fmi2DoStep",
        ],
    );
    push(
        "build_toml_with_a_train_of_cars",
        header(1, 4, 8, Some(6), 2, false),
        "",
        Some("vehicles = 2\naxles = 4\nsensors = 2\n"),
        &[
            ("vehicle[2].file", file(VEHICLE_FILE)),
            ("vehicle[2].x0", Set::Real(-30.0)),
        ],
        &["fmi2DoStep", "fmi2DoStep"],
    );
    seeds
}

#[test]
fn deserialize_state_seeds_are_accepted_by_this_build() {
    let seeds = state_seeds();
    // The states hold floating-point results: check acceptance, not bytes.
    write_or_check("deserialize_state", &seeds, false);
    let f = Fmu::new("check");
    for entry in std::fs::read_dir(dir("deserialize_state")).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: valid buffer; the state is freed below.
        let s =
            unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
        assert_eq!(
            s,
            fmi2Status::fmi2OK,
            "{} no longer deserializes ({}): rewrite with VBI_WRITE_FUZZ_SEEDS=1",
            path.display(),
            f.last_error()
        );
        f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut state) });
    }
}

#[test]
fn parameter_seeds_are_current() {
    write_or_check("parameters", &parameter_seeds(), true);
}

#[test]
fn call_sequence_seeds_are_current() {
    write_or_check("call_sequence", &sequence_seeds(), true);
}

#[test]
fn slot_build_seeds_are_current() {
    write_or_check("slot_build", &slot_build_seeds(), true);
}
