//! The layers are enforced by the crate graph, and this test keeps the graph as designed:
//!
//! - `vbi-physics` depends on numerical crates only (faer, nalgebra): a `use` of the FMU layer
//!   inside it does not compile (its doc test `compile_fail` shows it);
//! - no product crate (`vbi-physics`, `vehicle_bridge`) has `vbi-validation` among its normal
//!   dependencies (only this crate's tests and benches use it; vbi-validation depends on this
//!   crate for the variable table, and no unit test in `src/` uses it, so the cycle is harmless);
//! - `unsafe` appears only in the FMI adapter (`src/fmi2/`); the physics, validation and model
//!   code forbid it at their roots.
use std::path::Path;

fn read(path: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(root.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The dependency names of the `[dependencies]` table of a manifest (not dev- or build-).
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut in_table = false;
    let mut names = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_table = line == "[dependencies]";
        } else if in_table && !line.is_empty() && !line.starts_with('#') {
            let name = line.split(['=', '.', ' ']).next().unwrap_or_default();
            names.push(name.to_string());
        }
    }
    names
}

#[test]
fn physics_depends_on_numerical_crates_only() {
    let deps = normal_dependencies(&read("crates/physics/Cargo.toml"));
    assert_eq!(deps, ["faer", "nalgebra"], "vbi-physics dependencies");
}

#[test]
fn no_product_crate_depends_on_the_validation_code() {
    for manifest in ["Cargo.toml", "crates/physics/Cargo.toml"] {
        let deps = normal_dependencies(&read(manifest));
        assert!(
            !deps.is_empty(),
            "{manifest}: no [dependencies] table found"
        );
        assert!(
            !deps.iter().any(|d| d == "vbi-validation"),
            "{manifest} depends on vbi-validation: {deps:?}"
        );
    }
}

#[test]
fn unsafe_code_is_forbidden_outside_the_fmi_adapter() {
    for root in [
        "crates/physics/src/lib.rs",
        "crates/validation/src/lib.rs",
        "src/model/mod.rs",
    ] {
        assert!(
            read(root).contains("#![forbid(unsafe_code)]"),
            "{root} does not forbid unsafe code"
        );
    }
}

/// vbi-validation depends on this crate (the variable table names a core run's columns) and
/// this crate's tests on vbi-validation: a dev-dependency cycle that cargo allows and that is
/// harmless as long as no unit test inside `src/` uses vbi-validation (such a test would see
/// two copies of this crate, one built for the test and one linked by vbi-validation).
#[test]
fn no_unit_test_in_src_uses_the_validation_crate() {
    fn visit(dir: &Path, offenders: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                visit(&path, offenders);
            } else if path.extension().is_some_and(|e| e == "rs")
                && std::fs::read_to_string(&path)
                    .unwrap()
                    .contains("vbi_validation")
            {
                offenders.push(path.display().to_string());
            }
        }
    }
    let mut offenders = Vec::new();
    visit(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut offenders,
    );
    assert!(offenders.is_empty(), "{offenders:?}");
}
