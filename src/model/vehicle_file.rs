//! Vehicle files (`vehicle[k].file` of a slot build): one vehicle's kind and parameters in
//! TOML, for the kinds whose parameter lists have no fixed length (`moving_force`, `train`)
//! and for keeping a fleet's vehicles in files.
//!
//! ```toml
//! kind = "three_axle"          # any kind; its parameters by the names of its table
//! m = 26000.0
//!
//! # kind = "moving_force": mass, and one [[axle]] table per axle, front first
//! # [[axle]]
//! # P = 195e3                  # vertical load (N)
//! # d = 0.0                    # distance behind the first axle (m)
//!
//! # kind = "train": preset = "ave_s103", or one [[car]] table per car, front first:
//! # [[car]]
//! # kind = "rail_car"          # a car is a vehicle table (not a train) ...
//! # gap = 4.9                  # ... plus, from the second car on, the distance from the
//! #                            # previous car's last axle to its first axle (m)
//! ```
//!
//! Every key is checked: an unknown key, a value that is not a number, a missing `gap` is
//! refused with the key's path in the file. The kinds' own range checks follow when the
//! simulation is built.
use vbi_physics::vehicle::{trains, AxleLoad, Car, MovingForceParams, TrainParams};
use vbi_physics::VehicleKind;

/// Most bytes of a vehicle file (a 100-car train of moving forces is a few hundred kB).
pub const MAX_VEHICLE_FILE_BYTES: u64 = 4 << 20;

/// The ready-made trains a file can name with `preset`.
pub const TRAIN_PRESETS: &[&str] = &["ave_s103"];

/// The vehicle of a vehicle file's text; the error names the key and what is wrong.
pub fn parse(text: &str) -> Result<VehicleKind, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map_or(1, |s| text[..s.start].matches('\n').count() + 1);
        format!("line {line}: {}", e.message())
    })?;
    vehicle(&table, "", true)
}

/// `key` of `table` as a string, if present.
fn string<'a>(table: &'a toml::Table, at: &str, key: &str) -> Result<Option<&'a str>, String> {
    match table.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(format!("{at}{key} = {v} is not a string")),
    }
}

/// A number (TOML float or integer).
fn number(v: &toml::Value, at: &str, key: &str) -> Result<f64, String> {
    match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        v => Err(format!("{at}{key} = {v} is not a number")),
    }
}

/// The array of tables `key` (`[[axle]]`, `[[car]]`).
fn tables<'a>(table: &'a toml::Table, at: &str, key: &str) -> Result<Vec<&'a toml::Table>, String> {
    match table.get(key) {
        None => Ok(Vec::new()),
        Some(toml::Value::Array(items)) => items
            .iter()
            .map(|item| {
                item.as_table()
                    .ok_or_else(|| format!("{at}{key}: each entry is a table ([[{key}]])"))
            })
            .collect(),
        Some(_) => Err(format!(
            "{at}{key}: an array of tables ([[{key}]]) is expected"
        )),
    }
}

/// A vehicle table at path `at` (`""`, `car[2].`); `train_allowed` is false inside a train.
fn vehicle(table: &toml::Table, at: &str, train_allowed: bool) -> Result<VehicleKind, String> {
    let name = string(table, at, "kind")?.ok_or_else(|| format!("{at}kind is missing"))?;
    match name {
        "train" if train_allowed => train(table, at),
        "train" => Err(format!(
            "{at}kind = \"train\": a car cannot itself be a train"
        )),
        "moving_force" => moving_force(table, at),
        _ => {
            let mut kind = VehicleKind::with_defaults(name).ok_or_else(|| {
                format!(
                    "{at}kind = \"{name}\" is not a kind (kinds: {}, train)",
                    VehicleKind::NAMES.join(", ")
                )
            })?;
            for (key, value) in table {
                if key == "kind" || (!train_allowed && key == "gap") {
                    continue;
                }
                let x = number(value, at, key)?;
                if !kind.set_param(key, x) {
                    return Err(format!(
                        "{at}{key} is not a parameter of {name} (its parameters: {})",
                        kind.param_names().join(", ")
                    ));
                }
            }
            Ok(kind)
        }
    }
}

fn moving_force(table: &toml::Table, at: &str) -> Result<VehicleKind, String> {
    let mut p = MovingForceParams {
        axles: Vec::new(),
        mass: 0.0,
    };
    for (key, value) in table {
        match key.as_str() {
            "kind" | "axle" | "gap" => {}
            "mass" => p.mass = number(value, at, key)?,
            _ => {
                return Err(format!(
                    "{at}{key} is not a key of moving_force (keys: mass, [[axle]] with P and d)"
                ))
            }
        }
    }
    for (j, axle) in tables(table, at, "axle")?.into_iter().enumerate() {
        let here = format!("{at}axle[{}].", j + 1);
        let mut load = AxleLoad {
            p: f64::NAN,
            d: f64::NAN,
        };
        for (key, value) in axle {
            match key.as_str() {
                "P" => load.p = number(value, &here, key)?,
                "d" => load.d = number(value, &here, key)?,
                _ => return Err(format!("{here}{key} is not a key of an axle (keys: P, d)")),
            }
        }
        for (key, x) in [("P", load.p), ("d", load.d)] {
            if x.is_nan() {
                return Err(format!("{here}{key} is missing"));
            }
        }
        p.axles.push(load);
    }
    if p.axles.is_empty() {
        return Err(format!(
            "{at}axle: a moving_force needs at least one [[axle]]"
        ));
    }
    Ok(VehicleKind::MovingForce(p))
}

fn train(table: &toml::Table, at: &str) -> Result<VehicleKind, String> {
    for key in table.keys() {
        if !["kind", "preset", "car"].contains(&key.as_str()) {
            return Err(format!(
                "{at}{key} is not a key of a train (keys: preset, or [[car]] tables)"
            ));
        }
    }
    let cars = tables(table, at, "car")?;
    if let Some(preset) = string(table, at, "preset")? {
        if !cars.is_empty() {
            return Err(format!("{at}preset and [[car]]: give one of them"));
        }
        return match preset {
            "ave_s103" => Ok(VehicleKind::Train(trains::ave_s103())),
            _ => Err(format!(
                "{at}preset = \"{preset}\" is not a train (presets: {})",
                TRAIN_PRESETS.join(", ")
            )),
        };
    }
    if cars.is_empty() {
        return Err(format!(
            "{at}car: a train needs preset or at least one [[car]]"
        ));
    }
    let mut row: Vec<Car> = Vec::with_capacity(cars.len());
    let mut offset = 0.0;
    for (i, car) in cars.into_iter().enumerate() {
        let here = format!("{at}car[{}].", i + 1);
        let kind = vehicle(car, &here, false)?;
        match (i, car.get("gap")) {
            (0, Some(_)) => return Err(format!("{here}gap: the first car has none")),
            (0, None) => {}
            (_, Some(gap)) => offset += number(gap, &here, "gap")?,
            (_, None) => {
                return Err(format!(
                "{here}gap is missing (from the previous car's last axle to this car's first, m)"
            ))
            }
        }
        let length = kind.length();
        row.push(Car { kind, offset });
        offset += length;
    }
    Ok(VehicleKind::Train(TrainParams { cars: row }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simple_kind_with_parameters() {
        let k = parse("kind = \"two_axle\"\nm3 = 18000\nK1 = 3.0e10\n").unwrap();
        assert_eq!(k.name(), "two_axle");
        assert_eq!(k.param("m3"), Some(18000.0));
        assert_eq!(k.param("K1"), Some(3.0e10));
    }

    #[test]
    fn moving_forces_and_trains() {
        let k = parse("kind = \"moving_force\"\nmass = 1e4\n[[axle]]\nP = 1e5\nd = 0\n[[axle]]\nP = 2e5\nd = 3.5\n")
            .unwrap();
        assert_eq!(k.param("axles"), Some(2.0));
        assert_eq!(k.param("axle[2].P"), Some(2e5));
        assert_eq!(k.param("axle[2].d"), Some(3.5));
        assert_eq!(k.param("mass"), Some(1e4));
        assert_eq!(
            parse("kind = \"train\"\npreset = \"ave_s103\"\n").unwrap(),
            VehicleKind::Train(trains::ave_s103())
        );
        let t = "kind = \"train\"\n[[car]]\nkind = \"two_axle\"\n[[car]]\nkind = \"two_axle\"\ngap = 2\nm3 = 9000\n";
        let VehicleKind::Train(train) = parse(t).unwrap() else {
            panic!("a train")
        };
        let length = VehicleKind::with_defaults("two_axle").unwrap().length();
        assert_eq!(train.cars.len(), 2);
        assert_eq!(train.cars[1].offset, length + 2.0);
        assert_eq!(train.cars[1].kind.param("m3"), Some(9000.0));
    }

    #[test]
    fn the_examples_of_the_docs_are_vehicles() {
        let docs = include_str!("../../docs/vehicles.md");
        let section = &docs[docs.find("## Vehicle files").unwrap()..];
        let blocks: Vec<&str> = section
            .split("```toml\n")
            .skip(1)
            .map(|b| &b[..b.find("```").unwrap()])
            .collect();
        assert_eq!(blocks.len(), 4, "the four examples");
        let kinds: Vec<&str> = blocks
            .iter()
            .map(|b| parse(b).unwrap_or_else(|e| panic!("{b}: {e}")).name())
            .collect();
        assert_eq!(kinds, ["three_axle", "moving_force", "train", "train"]);
    }

    #[test]
    fn mistakes_are_named() {
        for (text, wanted) in [
            ("m3 = 1", "kind is missing"),
            ("kind = \"bus\"", "kind = \"bus\" is not a kind"),
            (
                "kind = \"two_axle\"\nm33 = 1",
                "m33 is not a parameter of two_axle",
            ),
            (
                "kind = \"two_axle\"\nm3 = \"heavy\"",
                "m3 = \"heavy\" is not a number",
            ),
            ("kind = \"moving_force\"", "needs at least one [[axle]]"),
            (
                "kind = \"moving_force\"\n[[axle]]\nP = 1",
                "axle[1].d is missing",
            ),
            (
                "kind = \"moving_force\"\n[[axle]]\nP = 1\nd = 0\nq = 2",
                "axle[1].q is not a key",
            ),
            (
                "kind = \"train\"\npreset = \"tgv\"",
                "preset = \"tgv\" is not a train",
            ),
            (
                "kind = \"train\"\n[[car]]\nkind = \"two_axle\"\n[[car]]\nkind = \"two_axle\"",
                "car[2].gap is missing",
            ),
            (
                "kind = \"train\"\n[[car]]\nkind = \"train\"",
                "car[1].kind = \"train\": a car cannot itself be a train",
            ),
            ("kind = \"two_axle\"\nm3 = ", "line 2: "),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(wanted), "{text:?}: {e}");
        }
    }
}
