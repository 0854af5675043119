//! Writes the modelDescription.xml of a build, generated from its layout.
//!
//! Usage: `cargo run --bin gen_model_description -- [--vehicles N --sensors M [--axles J]
//! [--piers P]] [PATH]`; without options the default FMU's (the committed
//! `modelDescription/modelDescription.xml`), without a path to stdout. The test
//! `tests/fmi_model_description.rs` fails when the committed file differs from what this writes.
//! The same binary serves every build: at instantiation it reads the build from the FMU's
//! `resources/build.toml` (written by `scripts/build_fmu.py`) and checks the GUID against it.
use std::io::Write;
use std::process::ExitCode;
use vehicle_bridge::fmi2::model_description::model_description_xml_for;
use vehicle_bridge::model::build::Build;
use vehicle_bridge::model::layout::shared;

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (build, rest) = Build::from_args(&args)?;
    let layout = shared(build).map_err(|e| e.to_string())?;
    let xml = model_description_xml_for(&layout);
    match rest.as_slice() {
        [path] => std::fs::write(path, &xml).map_err(|e| format!("{path}: {e}")),
        [] => std::io::stdout()
            .write_all(xml.as_bytes())
            .map_err(|e| e.to_string()),
        more => Err(format!("one output path expected, got {more:?}")),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A command-line tool: stderr is the right channel here.
            let _ = writeln!(std::io::stderr(), "gen_model_description: {e}");
            ExitCode::FAILURE
        }
    }
}
