//! The committed C header tests/c/fmi2_abi.h must be exactly what the generator writes from
//! the crate's declarations (regenerate with
//! `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h`).
mod fmi_support;

use fmi_support::standard::{STANDARD, WITHOUT_INSTANCE};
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
/// else is. The list is the standard's (tests/fmi_support/standard.rs, written from FMI 2.0.4
/// independently of the crate).
#[test]
fn header_declares_every_fmi2_co_simulation_function() {
    let standard: Vec<&str> = WITHOUT_INSTANCE
        .iter()
        .copied()
        .chain(STANDARD.iter().map(|(name, _)| *name))
        .collect();
    let mut exported: Vec<&str> = EXPORTS.iter().map(|e| e.name).collect();
    exported.sort_unstable();
    let mut expected = standard.clone();
    expected.sort_unstable();
    assert_eq!(exported, expected);
    assert_eq!(
        expected.len(),
        34,
        "fmi2Functions.h declares 34 functions for Co-Simulation"
    );
    let text = header();
    for name in standard {
        assert!(text.contains(&format!("{name}TYPE {name};")), "{name}");
    }
}
