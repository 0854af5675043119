//! The committed modelDescription/modelDescription.xml must be exactly what the generator
//! writes from the variable table (regenerate with
//! `cargo run --bin gen_model_description -- modelDescription/modelDescription.xml`).
use vehicle_bridge::fmi2::model_description::model_description_xml;
use vehicle_bridge::model::guid;
use vehicle_bridge::model::variables::VARIABLES;

#[test]
fn committed_model_description_is_up_to_date() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == model_description_xml(),
        "{path} is stale: run `cargo run --bin gen_model_description -- modelDescription/modelDescription.xml`"
    );
}

#[test]
fn model_description_carries_guid_and_every_variable() {
    let xml = model_description_xml();
    assert!(xml.contains(&format!("guid=\"{}\"", guid())));
    for v in VARIABLES {
        assert!(
            xml.contains(&format!(
                "name=\"{}\" valueReference=\"{}\"",
                v.name, v.vr as u32
            )),
            "{}",
            v.name
        );
    }
    assert!(xml.contains("modelIdentifier=\"VehicleBridge\""));
}
