//! The committed C header tests/c/fmi2_abi.h must be exactly what the generator writes from
//! the crate's declarations (regenerate with
//! `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h`).
use vehicle_bridge::fmi2::c_header::header;
use vehicle_bridge::fmi2::exports::EXPORTS;

#[test]
fn committed_c_header_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/c/fmi2_abi.h");
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == header(),
        "{path} is stale: run `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h`"
    );
}

/// Every function of the FMI 2.0 Co-Simulation interface (fmi2Functions.h: the common
/// functions and the Co-Simulation ones) is exported and declared in the header, and nothing
/// else is. The list is the standard's, written here independently of the crate.
#[test]
fn header_declares_every_fmi2_co_simulation_function() {
    let standard = [
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2SetDebugLogging",
        "fmi2Instantiate",
        "fmi2FreeInstance",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2SetReal",
        "fmi2SetInteger",
        "fmi2SetBoolean",
        "fmi2SetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ];
    let mut exported: Vec<&str> = EXPORTS.iter().map(|e| e.name).collect();
    exported.sort_unstable();
    let mut expected = standard.to_vec();
    expected.sort_unstable();
    assert_eq!(exported, expected);
    let text = header();
    for name in standard {
        assert!(text.contains(&format!("{name}TYPE {name};")), "{name}");
    }
}
