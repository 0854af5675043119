//! # vbi-validation — the independent checks of `vbi-physics`
//!
//! Not part of the FMU: no product crate depends on this one (it depends on the FMU crate for
//! the variable table). It holds
//!
//! - [`cases`]: the paper's five validation cases (section 5), read from `scenarios/*.toml`
//!   through [`scenario`] (the files the Python tools run too);
//! - [`semi_analytical`]: the paper's semi-theoretical scheme (sections 2–3), written from the
//!   paper's equations with its own vehicle integrator and contact logic. It shares the bridge
//!   mesh, matrices, Hermite shapes and Cholesky factorization with the code under test, so it
//!   checks the vehicle, the contact and the braking terms independently but **not** the bridge
//!   assembly: every validation path also checks the bridge against closed forms (the Fryba
//!   series, the statics tests) and against `tests/python/reference_fe.py`, which assembles its
//!   own matrices;
//! - [`channels`]: the columns of a core run, the FMU's own outputs (the variable table read
//!   through `vehicle_bridge::model::outputs`);
//! - [`study`]: running a case with both schemes and comparing them channel by channel;
//! - [`accuracy`]: a case's error per step against the same model at a converged step, with
//!   one cause of error removed at a time (`docs/validation.md`, section 5a);
//! - [`traffic`]: the traffic studies (a braking train, a convoy against one vehicle);
//! - the binaries `validation_study` (docs/validation.md), `accuracy_study` (its section 5a),
//!   `vbi_run` (a case to CSV),
//!   `rail_car_bump` (a rail car over a bump to CSV, for tests/python/test_rail_car_bump.py)
//!   and `traffic_study` (docs/traffic.md).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod accuracy;
pub mod cases;
pub mod channels;
pub mod scenario;
pub mod semi_analytical;
pub mod study;
pub mod traffic;

/// Writes a binary's `text` output to the file `out`, or to stdout when `None`; the error
/// names the file.
pub fn write_output(out: Option<&str>, text: &str) -> Result<(), String> {
    use std::io::Write;
    match out {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("{path}: {e}")),
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| e.to_string()),
    }
}
