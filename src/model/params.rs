//! Parameter values to a physics [`SimulationConfig`], validated when the simulation is built
//! (`fmi2ExitInitializationMode`, or the first read of an output in initialization mode).
//! Every error names the variable, its value and the allowed range.
//!
//! The physics' own [`SimulationConfig::validate`] and [`Iso8608::validate`] check the physical
//! parameters, naming them by typed ids ([`Param`]); [`variable_of`] maps each id to its
//! variable. This module checks what the FMU adds: integer ranges, the sensor positions, the
//! road profile's exclusivity, seed and sample count.
//!
//! Random road (`road.Gd > 0`): an ISO 8608 profile of waviness 2 between `road.nMin` and
//! `road.nMax`, sampled every `dx = 1 / (8 nMax)` from `min(0, x0) - D - 10 m` to
//! `max(deck length, x0) + 200 m`.
use super::error::ModelError;
use super::uri::resolve_resource;
use super::values::Values;
use super::variables::by_name;
use super::variables::Vr;
use std::path::Path;
use vbi_physics::error::{RoadField, SectionField};
use vbi_physics::Iso8608;
use vbi_physics::{
    BridgeConfig, NewmarkParams, Param, PhysicsError, RoadProfile, Section, SimulationConfig,
    SolvePath, TwoAxleParams, VehicleConfig, VehicleKind,
};

fn param_err(vr: Vr, value: impl ToString, allowed: &str) -> ModelError {
    ModelError::Parameter {
        name: vr.name(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

fn count(values: &Values, vr: Vr) -> Result<usize, ModelError> {
    let n = values.integer(vr);
    if (1..=100_000).contains(&n) {
        Ok(n as usize)
    } else {
        Err(param_err(vr, n, ">= 1 and <= 100000"))
    }
}

fn section(values: &Values, e: Vr, a: Vr, i: Vr, m: Vr) -> Section {
    Section {
        e: values.real(e),
        area: values.real(a),
        inertia: values.real(i),
        mass_per_length: values.real(m),
    }
}

/// The variable name of a physics parameter id; `None` for parameters the FMU does not
/// expose (they are derived from others, or belong to vehicles beyond the first).
pub fn variable_of(param: Param) -> Option<&'static str> {
    let section = |e, a, i, m, field| match field {
        SectionField::YoungsModulus => e,
        SectionField::Area => a,
        SectionField::Inertia => i,
        SectionField::MassPerLength => m,
    };
    let vr = match param {
        Param::SpanCount => Vr::BridgeNSpans,
        Param::SpanLength => Vr::BridgeSpanLength,
        Param::PierHeight => Vr::BridgePierHeight,
        Param::ElementsPerSpan => Vr::BridgeElementsPerSpan,
        Param::ElementsPerPier => Vr::BridgeElementsPerPier,
        Param::Deck(f) => section(
            Vr::BridgeE,
            Vr::BridgeA,
            Vr::BridgeI,
            Vr::BridgeMassPerLength,
            f,
        ),
        Param::Pier(f) => section(Vr::PierE, Vr::PierA, Vr::PierI, Vr::PierMassPerLength, f),
        Param::DampingRatio => Vr::BridgeDampingRatio,
        // The FMU's one vehicle: the kind's parameter names are the variables' after `vehicle.`.
        Param::Vehicle { index: 0, field } => {
            return by_name(&format!("vehicle.{field}")).map(|v| v.name)
        }
        Param::Gravity => Vr::G,
        Param::TimeStep => Vr::SolverDt,
        Param::NewmarkBeta => Vr::SolverBeta,
        Param::NewmarkGamma => Vr::SolverGamma,
        Param::Road(RoadField::GdN0) => Vr::RoadGd,
        Param::Road(RoadField::NMin) => Vr::RoadNMin,
        Param::Road(RoadField::NMax) => Vr::RoadNMax,
        _ => return None,
    };
    Some(vr.name())
}

fn vehicle(v: &Values) -> VehicleConfig {
    let params = TwoAxleParams {
        m1: v.real(Vr::VehicleM1),
        m2: v.real(Vr::VehicleM2),
        m3: v.real(Vr::VehicleM3),
        inertia: v.real(Vr::VehicleI),
        d1: v.real(Vr::VehicleD1),
        d2: v.real(Vr::VehicleD2),
        hc: v.real(Vr::VehicleHc),
        k1: v.real(Vr::VehicleK1),
        k2: v.real(Vr::VehicleK2),
        kx1: v.real(Vr::VehicleKx1),
        kx2: v.real(Vr::VehicleKx2),
        c1: v.real(Vr::VehicleC1),
        c2: v.real(Vr::VehicleC2),
        cx1: v.real(Vr::VehicleCx1),
        cx2: v.real(Vr::VehicleCx2),
        contact_k1: v.real(Vr::VehicleContactK1),
        contact_k2: v.real(Vr::VehicleContactK2),
        contact_kx1: v.real(Vr::VehicleContactK1x),
        contact_kx2: v.real(Vr::VehicleContactK2x),
    };
    VehicleConfig {
        kind: VehicleKind::TwoAxle(params),
        x0: v.real(Vr::VehicleX0),
        v0: v.real(Vr::VehicleV0),
    }
}

fn check_sensors(values: &Values, deck_length: f64) -> Result<(), ModelError> {
    for vr in [Vr::Sensor1X, Vr::Sensor2X, Vr::Sensor3X, Vr::Sensor4X] {
        let x = values.real(vr);
        if !(x.is_finite() && (0.0..=deck_length).contains(&x)) {
            return Err(param_err(
                vr,
                x,
                &format!(">= 0 and <= deck length = {deck_length} m"),
            ));
        }
    }
    Ok(())
}

/// Largest road profile file read (bytes): 1e7 samples of about 40 characters.
pub const MAX_PROFILE_BYTES: u64 = 400 << 20;

/// Reads a road profile table. Only a regular file of at most [`MAX_PROFILE_BYTES`] is read:
/// a device such as `/dev/zero` would never end, a FIFO would block the importer.
fn read_profile(path: &Path) -> Result<String, ModelError> {
    use std::io::Read;
    let fail = |what: String| ModelError::Resource {
        reason: format!(
            "cannot read road.profileFile \"{}\": {what}",
            path.display()
        ),
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail("not a regular file".into()));
    }
    if meta.len() > MAX_PROFILE_BYTES {
        return Err(fail(format!(
            "{} bytes is more than the {MAX_PROFILE_BYTES} allowed",
            meta.len()
        )));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_PROFILE_BYTES).read_to_string(&mut text))
        .map_err(|e| fail(e.to_string()))?;
    Ok(text)
}

fn road(
    values: &Values,
    resources: Option<&Path>,
    cfg: &SimulationConfig,
) -> Result<RoadProfile, ModelError> {
    let gd = values.real(Vr::RoadGd);
    if !(gd.is_finite() && (0.0..=1.0).contains(&gd)) {
        return Err(param_err(Vr::RoadGd, gd, ">= 0 and <= 1 m3"));
    }
    let file = values.string(Vr::RoadProfileFile);
    if !file.is_empty() {
        if gd > 0.0 {
            return Err(param_err(Vr::RoadGd, gd, "0 when road.profileFile is set"));
        }
        let path = resolve_resource(file, resources).map_err(|e| ModelError::Resource {
            reason: format!("road.profileFile: {e}"),
        })?;
        return RoadProfile::parse_csv(&read_profile(&path)?).map_err(|e| ModelError::Resource {
            reason: format!("road.profileFile \"{}\": {e}", path.display()),
        });
    }
    if gd == 0.0 {
        return Ok(RoadProfile::Flat);
    }
    let seed = values.integer(Vr::RoadSeed);
    let veh = &cfg.vehicles[0];
    let x_start = veh.x0.min(0.0) - veh.length() - 10.0;
    let x_end = cfg.bridge.deck_length().max(veh.x0) + 200.0;
    let n_max = values.real(Vr::RoadNMax);
    let iso = Iso8608 {
        gd_n0: gd,
        waviness: 2.0,
        n_min: values.real(Vr::RoadNMin),
        n_max,
        seed: seed.max(0) as u64,
        x_start,
        x_end,
        dx: 1.0 / (8.0 * n_max),
    };
    // nMin, nMax: the physics' range check. Its table-size limit is on dx, which the FMU
    // derives from nMax: that error names nMax.
    iso.validate().map_err(|e| match e {
        PhysicsError::ParamOutOfRange {
            param: Param::Road(RoadField::Dx),
            ..
        } => param_err(
            Vr::RoadNMax,
            n_max,
            "small enough for at most 1e7 profile samples over the run (dx = 1/(8 nMax))",
        ),
        e => e.into(),
    })?;
    if seed < 0 {
        return Err(param_err(Vr::RoadSeed, seed, ">= 0"));
    }
    Ok(RoadProfile::iso8608(&iso)?)
}

/// Builds and validates the simulation configuration from the parameter values.
/// `resources` is the FMU's resources folder, for a relative `road.profileFile`.
pub fn build_config(
    values: &Values,
    resources: Option<&Path>,
) -> Result<SimulationConfig, ModelError> {
    let bridge = BridgeConfig {
        n_spans: count(values, Vr::BridgeNSpans)?,
        span_length: values.real(Vr::BridgeSpanLength),
        pier_height: values.real(Vr::BridgePierHeight),
        elements_per_span: count(values, Vr::BridgeElementsPerSpan)?,
        elements_per_pier: count(values, Vr::BridgeElementsPerPier)?,
        deck: section(
            values,
            Vr::BridgeE,
            Vr::BridgeA,
            Vr::BridgeI,
            Vr::BridgeMassPerLength,
        ),
        pier: section(
            values,
            Vr::PierE,
            Vr::PierA,
            Vr::PierI,
            Vr::PierMassPerLength,
        ),
        damping_ratio: values.real(Vr::BridgeDampingRatio),
    };
    let mut cfg = SimulationConfig {
        bridge,
        vehicles: vec![vehicle(values)],
        newmark: NewmarkParams {
            beta: values.real(Vr::SolverBeta),
            gamma: values.real(Vr::SolverGamma),
        },
        dt: values.real(Vr::SolverDt),
        g: values.real(Vr::G),
        contact_continuous: values.boolean(Vr::ContactContinuous),
        roughness: RoadProfile::Flat,
        solve_path: SolvePath::LowRank,
    };
    cfg.validate()?;
    check_sensors(values, cfg.bridge.deck_length())?;
    cfg.roughness = road(values, resources, &cfg)?;
    Ok(cfg)
}

#[cfg(test)]
mod tests {
    use super::super::values::Value;
    use super::*;

    #[test]
    fn defaults_are_the_paper_example() {
        let cfg = build_config(&Values::defaults(), None).unwrap();
        assert_eq!(cfg, SimulationConfig::paper_example2());
    }

    #[test]
    fn errors_name_the_variable() {
        let cases = [
            (Vr::BridgeNSpans, Value::Integer(0), "bridge.nSpans = 0"),
            (Vr::VehicleM1, Value::Real(-1.0), "vehicle.m1 = -1"),
            (Vr::Sensor3X, Value::Real(500.0), "sensor[3].x = 500"),
            (Vr::RoadGd, Value::Real(-1.0), "road.Gd = -1"),
            (Vr::RoadSeed, Value::Integer(-3), "road.seed"),
        ];
        for (vr, value, expected) in cases {
            let mut v = Values::defaults();
            v.set(vr, value);
            if vr == Vr::RoadSeed {
                v.set(Vr::RoadGd, Value::Real(1e-6));
            }
            let msg = build_config(&v, None).unwrap_err().to_string();
            assert!(msg.contains(expected), "{msg}");
            assert!(msg.contains("allowed"), "{msg}");
        }
    }

    #[test]
    fn profile_file_relative_to_resources() {
        let dir = std::env::temp_dir().join(format!("vb_params_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("road.csv"), "# x, r\n0, 0\n10, 0.001\n200, 0\n").unwrap();
        let mut v = Values::defaults();
        v.set(Vr::RoadProfileFile, Value::String("road.csv".into()));
        let cfg = build_config(&v, Some(&dir)).unwrap();
        assert_ne!(cfg.roughness, RoadProfile::Flat);
        v.set(Vr::RoadProfileFile, Value::String("missing.csv".into()));
        let msg = build_config(&v, Some(&dir)).unwrap_err().to_string();
        assert!(msg.contains("missing.csv"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
