//! Writes the FMU's modelDescription.xml, generated from the variable table.
//!
//! Usage: `cargo run --bin gen_model_description -- modelDescription/modelDescription.xml`
//! (without an argument the XML goes to stdout). The test `tests/fmi_model_description.rs`
//! fails when the committed file differs from what this writes.
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let xml = vehicle_bridge::fmi2::model_description::model_description_xml();
    let result = match std::env::args_os().nth(1) {
        Some(path) => std::fs::write(&path, &xml),
        None => std::io::stdout().write_all(xml.as_bytes()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A command-line tool: stderr is the right channel here.
            let _ = writeln!(std::io::stderr(), "gen_model_description: {e}");
            ExitCode::FAILURE
        }
    }
}
