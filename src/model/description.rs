//! The modelDescription.xml, generated from the variable table with quick-xml.
//!
//! Model structure: every output is listed in `Outputs` and, being `initial="calculated"`,
//! in `InitialUnknowns` (without a `dependencies` attribute there: at initialization the
//! outputs may depend on every parameter). Between communication points the outputs depend on
//! the input `a0` only through the state (`dependencies=""`), except `vehicle.a`, which feeds
//! `a0` through (`dependencies` = the index of `a0`, kind `dependent`, the stop logic being a
//! switch).
use super::guid::guid;
use super::logging::CATEGORIES;
use super::units::UNITS;
use super::variables::{Causality, Start, Vr, VARIABLES};
use quick_xml::Writer;
use std::io;

/// `modelIdentifier` of the Co-Simulation interface (the shared library's name).
pub const MODEL_IDENTIFIER: &str = "VehicleBridge";
/// Default experiment stop time (s): the paper's example 2, case 1, rear axle off + 0.5 s.
pub const DEFAULT_STOP_TIME: f64 = 5.5;
/// Default communication step size (s).
pub const DEFAULT_STEP_SIZE: f64 = 1e-3;

fn fmt_real(x: f64) -> String {
    format!("{x:?}")
}

fn start_text(start: Start) -> Option<String> {
    match start {
        Start::Real(x) => Some(fmt_real(x)),
        Start::Integer(i) => Some(i.to_string()),
        Start::Boolean(b) => Some(b.to_string()),
        Start::String(s) => Some(s.to_string()),
        Start::None => None,
    }
}

/// The 1-based index of a variable in `ModelVariables`.
pub fn index_of(vr: Vr) -> usize {
    vr as usize + 1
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

fn write_variables<W: io::Write>(w: &mut Writer<W>) -> io::Result<()> {
    for v in VARIABLES {
        let s = &v.spec;
        let vr = (v.vr as u32).to_string();
        let mut attrs = vec![
            ("name", v.name),
            ("valueReference", vr.as_str()),
            ("description", s.description),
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
                let mut el = w.create_element(s.ty.name());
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

fn write_structure<W: io::Write>(w: &mut Writer<W>) -> io::Result<()> {
    let outputs: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.spec.causality == Causality::Output)
        .collect();
    let a0 = index_of(Vr::A0).to_string();
    w.create_element("Outputs").write_inner_content(|w| {
        for v in &outputs {
            let index = index_of(v.vr).to_string();
            let el = w
                .create_element("Unknown")
                .with_attribute(("index", index.as_str()));
            let el = if v.spec.feedthrough {
                el.with_attributes([
                    ("dependencies", a0.as_str()),
                    ("dependenciesKind", "dependent"),
                ])
            } else {
                el.with_attribute(("dependencies", ""))
            };
            el.write_empty()?;
        }
        Ok(())
    })?;
    w.create_element("InitialUnknowns")
        .write_inner_content(|w| {
            for v in &outputs {
                let index = index_of(v.vr).to_string();
                w.create_element("Unknown")
                    .with_attribute(("index", index.as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_document<W: io::Write>(w: &mut Writer<W>) -> io::Result<()> {
    let guid = guid();
    let tool = format!(
        "vehicle_bridge {} gen_model_description",
        env!("CARGO_PKG_VERSION")
    );
    w.write_event(quick_xml::events::Event::Decl(
        quick_xml::events::BytesDecl::new("1.0", Some("UTF-8"), None),
    ))?;
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("guid", guid.as_str()),
            ("description", "Vehicle-bridge interaction with braking and acceleration (Ju & Lin 2007): 2-D frame bridge, two-axle 7-DOF vehicle, moving wheel elements"),
            ("generationTool", tool.as_str()),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", MODEL_IDENTIFIER),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "true"),
                    ("maxOutputDerivativeOrder", "2"),
                    ("canRunAsynchronuously", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canNotUseMemoryManagementFunctions", "true"),
                    ("canGetAndSetFMUstate", "true"),
                    ("canSerializeFMUstate", "true"),
                    ("providesDirectionalDerivative", "false"),
                ])
                .write_empty()?;
            w.create_element("UnitDefinitions").write_inner_content(write_units)?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for c in CATEGORIES {
                    w.create_element("Category")
                        .with_attributes([("name", c.name()), ("description", c.description())])
                        .write_empty()?;
                }
                Ok(())
            })?;
            let (stop, step) = (fmt_real(DEFAULT_STOP_TIME), fmt_real(DEFAULT_STEP_SIZE));
            w.create_element("DefaultExperiment")
                .with_attributes([("startTime", "0.0"), ("stopTime", stop.as_str()), ("stepSize", step.as_str())])
                .write_empty()?;
            w.create_element("ModelVariables").write_inner_content(write_variables)?;
            w.create_element("ModelStructure").write_inner_content(write_structure)?;
            Ok(())
        })?;
    Ok(())
}

/// The modelDescription.xml text (UTF-8, two-space indentation, trailing newline).
pub fn model_description_xml() -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail: the only io errors come from the sink.
    if let Err(e) = write_document(&mut w) {
        unreachable!("writing XML into memory failed: {e}");
    }
    let mut text = String::from_utf8_lossy(&w.into_inner()).into_owned();
    text.push('\n');
    text
}
