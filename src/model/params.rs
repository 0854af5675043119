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
use super::layout::{
    default_layout, global_rows, table_kinds, Binding, Field, Global, Layout, Row, BRIDGE_ROWS,
};
use super::uri::resolve_resource;
use super::values::Values;
use super::variables::Start;
use super::vehicle_file::{self, MAX_VEHICLE_FILE_BYTES};
use std::path::Path;
use vbi_physics::config::{ModeIntegration, EVERY_MODE_UP_TO, MAX_MODES};
use vbi_physics::error::RoadField;
use vbi_physics::mesh::Mesh;
use vbi_physics::vehicle::KindParams;
use vbi_physics::Iso8608;
use vbi_physics::{
    BridgeModel, ModeSelection, Param, PhysicsError, RoadProfile, SimulationConfig, TwoAxleParams,
    VehicleConfig, VehicleKind,
};

fn param_err(name: &str, value: impl ToString, allowed: &str) -> ModelError {
    ModelError::Parameter {
        name: name.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

/// The variable of the default FMU naming a physics parameter id; `None` for parameters the
/// FMU does not expose (they are derived from others, or belong to vehicles beyond the first).
pub fn variable_of(param: Param) -> Option<String> {
    variable_in(default_layout(), &[Some(0)], param).map(str::to_string)
}

/// The variable of `layout` naming a physics parameter id; `vehicles[k]` is the slot of
/// vehicle k of the configuration.
pub fn variable_in<'a>(
    layout: &'a Layout,
    vehicles: &[Option<usize>],
    param: Param,
) -> Option<&'a str> {
    let wanted = match param {
        Param::Vehicle { index, field } => {
            let slot = vehicles.get(index).copied().flatten()?;
            match field {
                "x0" => Binding::SlotX0(slot),
                "v0" => Binding::SlotV0(slot),
                _ => {
                    return layout
                        .rows
                        .iter()
                        .find(|r| r.binding == Binding::SlotParam { slot, name: field })
                        .map(|r| r.name.as_str())
                }
            }
        }
        param => {
            let global = global_rows().find(|g| g.param == Some(param))?.global;
            Binding::Global(global)
        }
    };
    layout
        .rows
        .iter()
        .find(|r| r.binding == wanted)
        .map(|r| r.name.as_str())
}

/// A physics error as the FMU reports it: a parameter error names `layout`'s variable.
fn physics_err(layout: &Layout, vehicles: &[Option<usize>], e: PhysicsError) -> ModelError {
    if let PhysicsError::ParamOutOfRange {
        param,
        value,
        allowed,
    } = &e
    {
        if let Some(name) = variable_in(layout, vehicles, *param) {
            return ModelError::Parameter {
                name: name.to_string(),
                value: vbi_physics::error::number(*value),
                allowed: allowed.to_string(),
            };
        }
    }
    ModelError::Physics(e)
}

/// An error of building the simulation (`Simulation::new`) as the FMU reports it: a matrix
/// that is singular in floating point names the variables it is made of (the bridge's, or
/// those of the vehicles in the slots of `vehicle_of`; the physics does not say which vehicle),
/// and modes beyond double precision's reach name the bridge's.
pub fn simulation_err(
    layout: &Layout,
    values: &Values,
    vehicle_of: &[Option<usize>],
    e: PhysicsError,
) -> ModelError {
    let bridge_names = |with_solver: bool| -> Vec<&str> {
        let solver = [Global::SolverDt, Global::SolverBeta, Global::SolverGamma];
        layout
            .rows
            .iter()
            .filter(|r| match r.binding {
                Binding::Global(g) => {
                    BRIDGE_ROWS.iter().any(|b| b.global == g)
                        || (with_solver && solver.contains(&g))
                }
                _ => false,
            })
            .map(|r| r.name.as_str())
            .collect()
    };
    let matrix = match e {
        PhysicsError::NotPositiveDefinite { matrix } => matrix,
        PhysicsError::InaccurateModes { .. } => {
            return ModelError::Conditioning {
                what: e.to_string(),
                check: format!("the parameters {}", bridge_names(false).join(", ")),
            }
        }
        _ => return e.into(),
    };
    let names: Vec<&str> = if matrix.contains("bridge") {
        bridge_names(matrix.contains("effective"))
    } else {
        // Each vehicle's file when it has one, else its kind, else (the default FMU) its
        // parameters.
        let occupied = |k: usize| vehicle_of.get(k).copied().flatten().is_some();
        let rows = |k: usize| {
            layout
                .rows
                .iter()
                .enumerate()
                .filter(move |(_, r)| match r.binding {
                    Binding::SlotKind(s) | Binding::SlotFile(s) => s == k,
                    Binding::SlotParam { slot, .. } => slot == k,
                    _ => false,
                })
        };
        (0..layout.build.slot_count())
            .filter(|&k| occupied(k))
            .flat_map(|k| {
                let file = rows(k).find(|(i, r)| {
                    matches!(r.binding, Binding::SlotFile(_)) && !values.string_at(*i).is_empty()
                });
                let kind = rows(k).find(|(_, r)| matches!(r.binding, Binding::SlotKind(_)));
                match file.or(kind) {
                    Some((_, r)) => vec![r.name.as_str()],
                    None => rows(k).map(|(_, r)| r.name.as_str()).collect(),
                }
            })
            .collect()
    };
    ModelError::Singular {
        matrix,
        check: format!("the parameters {}", names.join(", ")),
    }
}

/// The row (value reference and row) of global parameter `g` in `layout`.
fn global_row(layout: &Layout, g: Global) -> (usize, &str) {
    layout
        .rows
        .iter()
        .position(|r| r.binding == Binding::Global(g))
        .map_or((usize::MAX, ""), |i| (i, layout.rows[i].name.as_str()))
}

fn check_sensors(layout: &Layout, values: &Values, deck_length: f64) -> Result<(), ModelError> {
    for (i, row) in layout.rows.iter().enumerate() {
        if let Binding::SensorX(_) = row.binding {
            let x = values.real_at(i);
            if !(x.is_finite() && (0.0..=deck_length).contains(&x)) {
                let number = vbi_physics::error::number;
                return Err(param_err(
                    &row.name,
                    number(x),
                    &format!(">= 0 and <= deck length = {} m", number(deck_length)),
                ));
            }
        }
    }
    Ok(())
}

/// Largest road profile file read (bytes): 1e7 samples of about 40 characters.
pub const MAX_PROFILE_BYTES: u64 = 400 << 20;

/// Reads the file of `variable` (a road profile table, a vehicle file). Only a regular file of
/// at most `max_bytes` is read: a device such as `/dev/zero` would never end, a FIFO would
/// block the importer.
fn read_text(variable: &str, path: &Path, max_bytes: u64) -> Result<String, ModelError> {
    use std::io::Read;
    let fail = |what: String| ModelError::Resource {
        reason: format!("cannot read {variable} \"{}\": {what}", path.display()),
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail("not a regular file".into()));
    }
    if meta.len() > max_bytes {
        return Err(fail(format!(
            "{} bytes is more than the {max_bytes} allowed",
            meta.len()
        )));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max_bytes).read_to_string(&mut text))
        .map_err(|e| fail(e.to_string()))?;
    Ok(text)
}

/// The bridge model from `solver.bridge`, `solver.modes` and `solver.fMax`.
fn bridge_model(layout: &Layout, values: &Values) -> Result<BridgeModel, ModelError> {
    let (model_at, model_name) = global_row(layout, Global::SolverBridge);
    let (modes_at, modes_name) = global_row(layout, Global::SolverModes);
    let (f_at, f_name) = global_row(layout, Global::SolverFMax);
    let (modes, f_max) = (values.integer_at(modes_at), values.real_at(f_at));
    let model = values.string_at(model_at);
    if model == "fe" {
        return Ok(BridgeModel::FiniteElement);
    }
    if model != "modal" {
        return Err(param_err(
            model_name,
            format!("\"{model}\""),
            "\"fe\" or \"modal\"",
        ));
    }
    if !(0..=MAX_MODES as i32).contains(&modes) {
        return Err(param_err(modes_name, modes, ">= 0 and <= 2000"));
    }
    if !(f_max.is_finite() && f_max >= 0.0) {
        return Err(param_err(f_name, f_max, ">= 0 Hz"));
    }
    match (modes, f_max > 0.0) {
        (0, true) => Ok(BridgeModel::Modal(ModeSelection::UpTo(f_max))),
        (n, false) if n > 0 => Ok(BridgeModel::Modal(ModeSelection::Count(n as usize))),
        (0, false) => Err(param_err(
            modes_name,
            0,
            ">= 1, or solver.fMax > 0, when solver.bridge is \"modal\"",
        )),
        _ => Err(param_err(
            modes_name,
            modes,
            "0 when solver.fMax is set (one of the two chooses the modes)",
        )),
    }
}

/// How the bridge is stepped in time, from `solver.modalIntegration` (the bridge's size, which
/// "exact" on a finite-element bridge depends on, is checked when it is built).
fn mode_integration(layout: &Layout, values: &Values) -> Result<ModeIntegration, ModelError> {
    let (at, name) = global_row(layout, Global::SolverModalIntegration);
    let text = values.string_at(at);
    ModeIntegration::from_name(text).ok_or_else(|| {
        param_err(
            name,
            format!("\"{text}\""),
            "\"auto\", \"newmark\" or \"exact\"",
        )
    })
}

/// "exact" on a finite-element bridge steps it in all its modes, which the core allows up to
/// [`EVERY_MODE_UP_TO`] free DOFs (`ModeIntegration::steps_every_mode`, when the simulation is
/// built): asked here, on a valid bridge, so that the message names the DOF count.
fn check_every_mode(layout: &Layout, cfg: &SimulationConfig) -> Result<(), ModelError> {
    if cfg.mode_integration != ModeIntegration::Exact
        || cfg.bridge_model != BridgeModel::FiniteElement
    {
        return Ok(());
    }
    let n_free = Mesh::viaduct(&cfg.bridge).n_free;
    if cfg
        .mode_integration
        .steps_every_mode(n_free, cfg.solve_path)
        .is_ok()
    {
        return Ok(());
    }
    let (_, name) = global_row(layout, Global::SolverModalIntegration);
    Err(param_err(
        name,
        "\"exact\"",
        &format!(
            "\"newmark\" or \"auto\" on this finite-element bridge of {n_free} free DOFs \
             (\"exact\" steps it in all its modes, at most {EVERY_MODE_UP_TO} DOFs)"
        ),
    ))
}

fn road(
    layout: &Layout,
    values: &Values,
    resources: Option<&Path>,
    cfg: &SimulationConfig,
) -> Result<RoadProfile, ModelError> {
    let (gd_at, gd_name) = global_row(layout, Global::RoadGd);
    let (file_at, _) = global_row(layout, Global::RoadProfileFile);
    let (seed_at, seed_name) = global_row(layout, Global::RoadSeed);
    let (n_min_at, _) = global_row(layout, Global::RoadNMin);
    let (n_max_at, n_max_name) = global_row(layout, Global::RoadNMax);
    let gd = values.real_at(gd_at);
    if !(gd.is_finite() && (0.0..=1.0).contains(&gd)) {
        return Err(param_err(gd_name, gd, ">= 0 and <= 1 m3"));
    }
    let file = values.string_at(file_at);
    if !file.is_empty() {
        if gd > 0.0 {
            return Err(param_err(gd_name, gd, "0 when road.profileFile is set"));
        }
        let path = resolve_resource("road.profileFile", file, resources)?;
        let text = read_text("road.profileFile", &path, MAX_PROFILE_BYTES)?;
        return RoadProfile::parse_csv(&text).map_err(|e| ModelError::Resource {
            reason: format!("road.profileFile \"{}\": {e}", path.display()),
        });
    }
    if gd == 0.0 {
        return Ok(RoadProfile::Flat);
    }
    let seed = values.integer_at(seed_at);
    // From behind the last axle of the vehicle furthest back to 200 m past the deck or the
    // furthest vehicle.
    let x_start = cfg
        .vehicles
        .iter()
        .map(|v| v.x0.min(0.0) - v.length())
        .fold(0.0, f64::min)
        - 10.0;
    let x_end = cfg
        .vehicles
        .iter()
        .map(|v| v.x0)
        .fold(cfg.bridge.deck_length(), f64::max)
        + 200.0;
    let n_max = values.real_at(n_max_at);
    let iso = Iso8608 {
        gd_n0: gd,
        waviness: 2.0,
        n_min: values.real_at(n_min_at),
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
            n_max_name,
            n_max,
            "small enough for at most 1e7 profile samples over the run (dx = 1/(8 nMax))",
        ),
        e => physics_err(layout, &[], e),
    })?;
    if seed < 0 {
        return Err(param_err(seed_name, seed, ">= 0"));
    }
    RoadProfile::iso8608(&iso).map_err(|e| physics_err(layout, &[], e))
}

/// Builds and validates the default FMU's simulation configuration from the parameter
/// values. `resources` is the FMU's resources folder, for a relative `road.profileFile`.
pub fn build_config(
    values: &Values,
    resources: Option<&Path>,
) -> Result<SimulationConfig, ModelError> {
    build_config_for(default_layout(), values, resources).map(|(cfg, _)| cfg)
}

/// The kind named by slot `k`'s row `row` (`none` = an empty slot).
fn slot_kind(row: &str, name: &str) -> Result<Option<VehicleKind>, ModelError> {
    if name == "none" {
        return Ok(None);
    }
    VehicleKind::with_defaults(name)
        .filter(|_| table_kinds().iter().any(|t| t.kind == name))
        .map(Some)
        .ok_or_else(|| {
            let kinds: Vec<&str> = table_kinds().iter().map(|t| t.kind).collect();
            param_err(
                row,
                format!("\"{name}\""),
                &format!(
                    "{} or none; a moving_force or a train comes from a vehicle file \
                     (vehicle[k].file)",
                    kinds.join(", ")
                ),
            )
        })
}

/// For a refused vehicle parameter: the vehicle's index in the configuration, the parameter's
/// key as a vehicle file writes it (`m3`, `axle[2].P`, `car[3].offset`; a car's own
/// parameters by their names), its value and the allowed range.
fn file_key(e: &PhysicsError) -> Option<(usize, String, String, String)> {
    let PhysicsError::ParamOutOfRange {
        param,
        value,
        allowed,
    } = e
    else {
        return None;
    };
    let (index, key) = match *param {
        Param::Vehicle { index, field } => (index, field.to_string()),
        Param::Axle { index, axle, field } => (index, format!("axle[{}].{field}", axle + 1)),
        Param::Car { index, car, field } => (index, format!("car[{}].{field}", car + 1)),
        _ => return None,
    };
    let value = vbi_physics::error::number(*value);
    Some((index, key, value, allowed.to_string()))
}

fn start_string(row: &Row) -> &'static str {
    match row.start {
        Start::String(s) => s,
        _ => "",
    }
}

/// The vehicle of slot file row `row` (file name `name`).
fn slot_file(row: &str, name: &str, resources: Option<&Path>) -> Result<VehicleKind, ModelError> {
    let path = resolve_resource(row, name, resources)?;
    let text = read_text(row, &path, MAX_VEHICLE_FILE_BYTES)?;
    vehicle_file::parse(&text).map_err(|e| ModelError::Resource {
        reason: format!("{row} \"{}\": {e}", path.display()),
    })
}

/// Builds and validates the simulation configuration of `layout` from the parameter values:
/// one loop over the parameter rows, each applied through its binding. Also gives, per slot,
/// the index of its vehicle in the configuration (`None` for an empty slot).
///
/// A slot's kind starts from its own defaults; a kind parameter row whose value is its start
/// value leaves the kind's default (rows shared by several kinds start at the first kind's).
pub fn build_config_for(
    layout: &Layout,
    values: &Values,
    resources: Option<&Path>,
) -> Result<(SimulationConfig, Vec<Option<usize>>), ModelError> {
    // Every field below is set by a row: the paper's configuration is only the frame.
    let mut cfg = SimulationConfig::paper_example2();
    let slots = layout.build.slot_count();
    let mut kinds: Vec<Option<VehicleKind>> = match layout.build.slots {
        None => vec![Some(VehicleKind::TwoAxle(TwoAxleParams::defaults()))],
        Some(_) => vec![None; slots],
    };
    let mut starts = vec![(0.0, 0.0); slots];
    // Per slot, the row of its vehicle file when it has one.
    let mut file_of: Vec<Option<usize>> = vec![None; slots];
    let mut kind_row = vec![usize::MAX; slots];
    for (i, row) in layout.rows.iter().enumerate() {
        match row.binding {
            Binding::SlotKind(k) => {
                kinds[k] = slot_kind(&row.name, values.string_at(i))?;
                kind_row[k] = i;
            }
            Binding::SlotFile(k) if !values.string_at(i).is_empty() => {
                let kind_at = kind_row[k];
                if values.string_at(kind_at) != start_string(&layout.rows[kind_at]) {
                    return Err(param_err(
                        &layout.rows[kind_at].name,
                        format!("\"{}\"", values.string_at(kind_at)),
                        &format!(
                            "\"{}\" (its start value) when {} gives the vehicle",
                            start_string(&layout.rows[kind_at]),
                            row.name
                        ),
                    ));
                }
                kinds[k] = Some(slot_file(&row.name, values.string_at(i), resources)?);
                file_of[k] = Some(i);
            }
            _ => {}
        }
    }
    for (i, row) in layout.rows.iter().enumerate() {
        match row.binding {
            Binding::Global(g) => match global_rows().find(|r| r.global == g).map(|r| r.field) {
                Some(Field::Count(field)) => {
                    let n = values.integer_at(i);
                    if !(1..=100_000).contains(&n) {
                        return Err(param_err(&row.name, n, ">= 1 and <= 100000"));
                    }
                    *field(&mut cfg) = n as usize;
                }
                Some(Field::Real(field)) => *field(&mut cfg) = values.real_at(i),
                Some(Field::Flag(field)) => *field(&mut cfg) = values.boolean_at(i),
                Some(Field::Road | Field::BridgeModel) | None => {}
            },
            Binding::SlotX0(k) => starts[k].0 = values.real_at(i),
            Binding::SlotV0(k) => starts[k].1 = values.real_at(i),
            Binding::SlotParam { slot, name } => {
                let x = values.real_at(i);
                if let Some(file) = file_of[slot] {
                    if row.start != Start::Real(x) {
                        return Err(param_err(
                            &row.name,
                            x,
                            &format!(
                                "its start value: {} gives the vehicle and its parameters",
                                layout.rows[file].name
                            ),
                        ));
                    }
                } else if let Some(kind) = kinds[slot].as_mut() {
                    if row.start != Start::Real(x) || layout.build.slots.is_none() {
                        kind.set_param(name, x);
                    }
                }
            }
            _ => {}
        }
    }
    let mut slot_of = Vec::new();
    cfg.vehicles = kinds
        .into_iter()
        .zip(starts)
        .enumerate()
        .filter_map(|(k, (kind, (x0, v0)))| {
            kind.map(|kind| {
                slot_of.push(Some(k));
                VehicleConfig { kind, x0, v0 }
            })
        })
        .collect();
    if cfg.vehicles.is_empty() {
        // Every slot empty (the default FMU always has its vehicle): the physics needs one;
        // named by the first slot's kind, which is "none" as all are.
        let kind = layout
            .rows
            .get(kind_row[0])
            .map_or("vehicle[1].kind", |r| r.name.as_str());
        return Err(param_err(
            kind,
            "\"none\"",
            &format!(
                "a kind other than none, or a vehicle[k].file, in at least one of the {slots} \
                 slots: the bridge needs a vehicle"
            ),
        ));
    }
    cfg.bridge_model = bridge_model(layout, values)?;
    cfg.mode_integration = mode_integration(layout, values)?;
    cfg.validate().map_err(|e| match file_key(&e) {
        // A vehicle from a file: its parameters have no variables; the file's key is named.
        Some((v, key, value, allowed)) if file_of[slot_of[v].unwrap_or(0)].is_some() => {
            let file = file_of[slot_of[v].unwrap_or(0)].unwrap_or(0);
            ModelError::Parameter {
                name: format!(
                    "{} \"{}\": {key}",
                    layout.rows[file].name,
                    values.string_at(file)
                ),
                value,
                allowed,
            }
        }
        _ => physics_err(layout, &slot_of, e),
    })?;
    check_every_mode(layout, &cfg)?;
    check_sensors(layout, values, cfg.bridge.deck_length())?;
    cfg.roughness = road(layout, values, resources, &cfg)?;
    let mut vehicle_of = vec![None; slots];
    for (i, k) in slot_of.iter().enumerate() {
        if let Some(k) = *k {
            vehicle_of[k] = Some(i);
        }
    }
    Ok((cfg, vehicle_of))
}

#[cfg(test)]
mod tests {
    use super::super::build::Build;
    use super::super::layout::shared;
    use super::super::values::Value;
    use super::super::variables::Vr;
    use super::*;

    /// The paper's example 2 as the FMU steps it by default: in the bridge's modes where they
    /// are at hand (`solver.modalIntegration = "auto"`); the core's default is Newmark's rule.
    fn fmu_default() -> SimulationConfig {
        SimulationConfig {
            mode_integration: ModeIntegration::Auto,
            ..SimulationConfig::paper_example2()
        }
    }

    #[test]
    fn defaults_are_the_paper_example() {
        let cfg = build_config(&Values::defaults(), None).unwrap();
        assert_eq!(cfg, fmu_default());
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

    /// A slot build with the default two-axle vehicle in slot 1 and the other slots empty is
    /// the default FMU's configuration.
    #[test]
    fn slot_build_with_one_two_axle_is_the_default_configuration() {
        let layout = &shared(Build::with_slots(3, 4, 4)).unwrap();
        let values = Values::for_layout(layout);
        let (cfg, slots) = build_config_for(layout, &values, None).unwrap();
        assert_eq!(cfg, fmu_default());
        assert_eq!(slots, [Some(0), None, None]);
    }

    #[test]
    fn slot_build_errors_name_the_slot_variable() {
        let layout = &shared(Build::with_slots(3, 4, 4)).unwrap();
        let set = |values: &mut Values, name: &str, value: Value| {
            values.set_at(layout.by_name(name).unwrap().0 as usize, value)
        };
        let mut v = Values::for_layout(layout);
        set(
            &mut v,
            "vehicle[3].kind",
            Value::String("three_axle".into()),
        );
        set(&mut v, "vehicle[3].m3", Value::Real(-1.0));
        let msg = build_config_for(layout, &v, None).unwrap_err().to_string();
        assert!(msg.contains("vehicle[3].m3 = -1"), "{msg}");
        set(&mut v, "vehicle[3].m3", Value::Real(800.0));
        set(&mut v, "vehicle[3].x0", Value::Real(-30.0));
        let (cfg, slots) = build_config_for(layout, &v, None).unwrap();
        assert_eq!(slots, [Some(0), None, Some(1)]);
        assert_eq!(cfg.vehicles[1].kind.name(), "three_axle");
        assert_eq!(cfg.vehicles[1].kind.param("m3"), Some(800.0));
        assert_eq!(cfg.vehicles[1].x0, -30.0);
        // Untouched shared rows keep the kind's own defaults.
        let own = VehicleKind::with_defaults("three_axle").unwrap();
        assert_eq!(cfg.vehicles[1].kind.param("m1"), own.param("m1"));
        set(&mut v, "vehicle[2].kind", Value::String("bicycle".into()));
        let msg = build_config_for(layout, &v, None).unwrap_err().to_string();
        assert!(
            msg.contains("vehicle[2].kind = \"bicycle\"") && msg.contains("none"),
            "{msg}"
        );
        set(&mut v, "vehicle[2].kind", Value::String("none".into()));
        set(&mut v, "vehicle[1].v0", Value::Real(-1.0));
        let msg = build_config_for(layout, &v, None).unwrap_err().to_string();
        assert!(msg.contains("vehicle[1].v0 = -1"), "{msg}");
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
