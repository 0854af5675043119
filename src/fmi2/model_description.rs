//! The FMI 2.0 modelDescription.xml, written with quick-xml from the variable table and the
//! version-neutral facts of [`crate::model::description`]: `fmiVersion="2.0"`, the `guid`,
//! one `ScalarVariable` per variable, the `CoSimulation` capability flags, and the model
//! structure with 1-based `ModelVariables` indices. A writer for another FMI version takes
//! the same inputs and writes its own elements.
use crate::model::description::{
    direct_dependencies, model_description_text, outputs, real_text, start_text, CAPABILITIES,
    DEFAULT_START_TIME, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, MODEL_IDENTIFIER,
};
use crate::model::guid::guid_of;
use crate::model::layout::{default_layout, Layout};
use crate::model::logging::CATEGORIES;
use crate::model::units::UNITS;
use crate::model::variables::VarType;
use quick_xml::Writer;
use std::io;

/// The 1-based index of a variable in `ModelVariables`, by which FMI 2.0's model structure
/// refers to it.
pub fn index_of(vr: usize) -> usize {
    vr + 1
}

/// The FMI 2.0 element name of a variable type.
pub const fn type_element(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

fn write_units<W: io::Write>(w: &mut Writer<W>) -> io::Result<()> {
    for u in UNITS {
        let mut exps: Vec<(&str, String)> = Vec::new();
        for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                exps.push((name, e.to_string()));
            }
        }
        w.create_element("Unit")
            .with_attribute(("name", u.name))
            .write_inner_content(|w| {
                w.create_element("BaseUnit")
                    .with_attributes(exps.iter().map(|(k, v)| (*k, v.as_str())))
                    .write_empty()
                    .map(|_| ())
            })?;
    }
    Ok(())
}

fn write_variables<W: io::Write>(w: &mut Writer<W>, layout: &Layout) -> io::Result<()> {
    for (vr, s) in layout.rows.iter().enumerate() {
        let vr = vr.to_string();
        let mut attrs = vec![
            ("name", s.name.as_str()),
            ("valueReference", vr.as_str()),
            ("description", s.description.as_str()),
            ("causality", s.causality.name()),
            ("variability", s.variability.name()),
        ];
        if let Some(i) = s.initial {
            attrs.push(("initial", i.name()));
        }
        let start = start_text(s.start);
        w.create_element("ScalarVariable")
            .with_attributes(attrs)
            .write_inner_content(|w| {
                let mut el = w.create_element(type_element(s.ty));
                if let Some(st) = &start {
                    el = el.with_attribute(("start", st.as_str()));
                }
                if let Some(u) = s.unit {
                    el = el.with_attribute(("unit", u));
                }
                el.write_empty().map(|_| ())
            })?;
    }
    Ok(())
}

fn write_structure<W: io::Write>(w: &mut Writer<W>, layout: &Layout) -> io::Result<()> {
    w.create_element("Outputs").write_inner_content(|w| {
        for (vr, row) in outputs(layout) {
            let index = index_of(vr).to_string();
            let el = w
                .create_element("Unknown")
                .with_attribute(("index", index.as_str()));
            let inputs = direct_dependencies(layout, row);
            let el = if inputs.is_empty() {
                el.with_attribute(("dependencies", ""))
            } else {
                let indices: Vec<String> =
                    inputs.iter().map(|i| index_of(*i).to_string()).collect();
                let kinds = vec!["dependent"; inputs.len()];
                el.with_attributes([
                    ("dependencies", indices.join(" ").as_str()),
                    ("dependenciesKind", kinds.join(" ").as_str()),
                ])
            };
            el.write_empty()?;
        }
        Ok(())
    })?;
    w.create_element("InitialUnknowns")
        .write_inner_content(|w| {
            for (vr, _) in outputs(layout) {
                let index = index_of(vr).to_string();
                w.create_element("Unknown")
                    .with_attribute(("index", index.as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_document<W: io::Write>(w: &mut Writer<W>, layout: &Layout) -> io::Result<()> {
    let guid = guid_of(layout);
    let tool = format!(
        "vehicle_bridge {} gen_model_description",
        env!("CARGO_PKG_VERSION")
    );
    let caps = CAPABILITIES;
    let derivative_order = caps.max_output_derivative_order.to_string();
    let description = model_description_text(layout);
    w.write_event(quick_xml::events::Event::Decl(
        quick_xml::events::BytesDecl::new("1.0", Some("UTF-8"), None),
    ))?;
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("guid", guid.as_str()),
            ("description", description.as_str()),
            ("generationTool", tool.as_str()),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", MODEL_IDENTIFIER),
                    (
                        "canHandleVariableCommunicationStepSize",
                        flag(caps.variable_step_size),
                    ),
                    ("canInterpolateInputs", flag(caps.interpolates_inputs)),
                    ("maxOutputDerivativeOrder", derivative_order.as_str()),
                    ("canRunAsynchronuously", flag(caps.asynchronous_steps)),
                    (
                        "canBeInstantiatedOnlyOncePerProcess",
                        flag(caps.one_instance_per_process),
                    ),
                    (
                        "canNotUseMemoryManagementFunctions",
                        flag(caps.needs_no_memory_callbacks),
                    ),
                    ("canGetAndSetFMUstate", flag(caps.get_and_set_state)),
                    ("canSerializeFMUstate", flag(caps.serialize_state)),
                    (
                        "providesDirectionalDerivative",
                        flag(caps.directional_derivatives),
                    ),
                ])
                .write_empty()?;
            w.create_element("UnitDefinitions")
                .write_inner_content(write_units)?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for c in CATEGORIES {
                    let description = c.description("fmi2");
                    w.create_element("Category")
                        .with_attributes([
                            ("name", c.name()),
                            ("description", description.as_str()),
                        ])
                        .write_empty()?;
                }
                Ok(())
            })?;
            let (start, stop, step) = (
                real_text(DEFAULT_START_TIME),
                real_text(DEFAULT_STOP_TIME),
                real_text(DEFAULT_STEP_SIZE),
            );
            w.create_element("DefaultExperiment")
                .with_attributes([
                    ("startTime", start.as_str()),
                    ("stopTime", stop.as_str()),
                    ("stepSize", step.as_str()),
                ])
                .write_empty()?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| write_variables(w, layout))?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| write_structure(w, layout))?;
            Ok(())
        })?;
    Ok(())
}

/// The default FMU's modelDescription.xml text (UTF-8, two-space indentation, trailing
/// newline).
pub fn model_description_xml() -> String {
    model_description_xml_for(default_layout())
}

/// The modelDescription.xml text of the FMU of `layout`.
pub fn model_description_xml_for(layout: &Layout) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail: the only io errors come from the sink.
    if let Err(e) = write_document(&mut w, layout) {
        unreachable!("writing XML into memory failed: {e}");
    }
    let mut text = String::from_utf8_lossy(&w.into_inner()).into_owned();
    text.push('\n');
    text
}
