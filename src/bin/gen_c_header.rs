//! Writes the C header of the FMU's FMI 2.0 interface, generated from the crate's own
//! declarations (see `vehicle_bridge::fmi2::c_header`).
//!
//! Usage: `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h` (without an argument the
//! header goes to stdout). The test `tests/fmi2_c_header.rs` fails when the committed file
//! differs from what this writes.
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let text = vehicle_bridge::fmi2::c_header::header();
    let result = match std::env::args_os().nth(1) {
        Some(path) => std::fs::write(&path, &text),
        None => std::io::stdout().write_all(text.as_bytes()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A command-line tool: stderr is the right channel here.
            let _ = writeln!(std::io::stderr(), "gen_c_header: {e}");
            ExitCode::FAILURE
        }
    }
}
