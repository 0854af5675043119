//! Scenario files (`scenarios/*.toml`): the schema that `python/vbi/scenario.py` also reads,
//! parsed into plain data. A scenario sets FMU start values by variable name, an a0 schedule of
//! segments, the output interval and when to stop:
//!
//! ```toml
//! name = "ex2_case3"
//! [parameters]
//! "vehicle.v0" = 40.0
//! [[segment]]          # a0 held until a speed, a front-axle position or a time
//! a0 = -5.0
//! until_speed = 30.0
//! [[segment]]          # the last segment may have no end
//! a0 = 0.0
//! [output]
//! interval = 1e-3
//! [stop]               # rear axle off the deck, then `tail` seconds; or `time = ...`
//! rear_off_deck = true
//! tail = 0.5
//! ```
//!
//! Drive cycles (`[drive_cycle]`, a CSV table) are run by `vbi simulate` only; this
//! reader rejects them with a message saying so. Defaults are those of the Python reader:
//! interval 1e-3 s, tail 0.5 s, max_time 120 s, `rear_off_deck` unless a `time` is given.
use std::fmt;

use toml::{Table, Value};

/// One segment of the a0 schedule: a0 held until the first of its end conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Averaged acceleration a0 (m/s²) held over the segment.
    pub a0: f64,
    /// The segment ends when the speed reaches this value (m/s).
    pub until_speed: Option<f64>,
    /// The segment ends when the front axle reaches this position (m).
    pub until_position: Option<f64>,
    /// The segment ends at this time (s).
    pub until_time: Option<f64>,
}

/// When a scenario stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// `tail` seconds after the rear axle has left the deck (x − D1 − D2 > deck length), or at
    /// `max_time` if it never does.
    RearOffDeck {
        /// Seconds run after the rear axle has left the deck.
        tail: f64,
        /// Guard: a vehicle stopped on the deck never leaves it (s).
        max_time: f64,
    },
    /// At a fixed time (s).
    Time(f64),
}

/// A parsed scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The scenario's name (`name`, else the file stem given to [`Scenario::parse`]).
    pub name: String,
    /// Free text.
    pub description: String,
    /// FMU start values by variable name, in file order; integers are stored as their f64.
    pub parameters: Vec<(String, f64)>,
    /// The a0 schedule, in order.
    pub segments: Vec<Segment>,
    /// Output (communication) interval (s).
    pub output_interval: f64,
    /// When to stop.
    pub stop: Stop,
}

/// A scenario file that does not follow the schema.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// The file (or name) being read.
    pub source: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.source, self.message)
    }
}

impl std::error::Error for ScenarioError {}

impl Scenario {
    /// Parses the text of a scenario file; `source` names it in errors and is the default name.
    pub fn parse(source: &str, text: &str) -> Result<Scenario, ScenarioError> {
        let err = |message: String| ScenarioError {
            source: source.to_string(),
            message,
        };
        let doc: Table = text.parse().map_err(|e| err(format!("not TOML: {e}")))?;
        let known = [
            "name",
            "description",
            "fmu",
            "parameters",
            "segment",
            "drive_cycle",
            "output",
            "stop",
        ];
        if let Some(k) = doc.keys().find(|k| !known.contains(&k.as_str())) {
            return Err(err(format!("unknown key `{k}`")));
        }
        if doc.contains_key("drive_cycle") {
            return Err(err(
                "[drive_cycle] scenarios are run by `vbi simulate` only (the Python package)"
                    .into(),
            ));
        }
        let name = match doc.get("name") {
            Some(v) => v.as_str().ok_or(err("`name` must be a string".into()))?,
            None => source,
        }
        .to_string();
        let description = match doc.get("description") {
            Some(v) => v
                .as_str()
                .ok_or(err("`description` must be a string".into()))?,
            None => "",
        }
        .to_string();
        let mut parameters = Vec::new();
        if let Some(p) = doc.get("parameters") {
            let p = p
                .as_table()
                .ok_or(err("[parameters] must be a table".into()))?;
            for (k, v) in p {
                let x = number(v).ok_or(err(format!("parameter `{k}` must be a number")))?;
                parameters.push((k.clone(), x));
            }
        }
        let segments = segments(&doc).map_err(err)?;
        let output = table(&doc, "output").map_err(err)?;
        let stop = table(&doc, "stop").map_err(err)?;
        let output_interval = real(&output, "output", "interval", 1e-3).map_err(err)?;
        let stop = if stop.contains_key("time") {
            Stop::Time(real(&stop, "stop", "time", 0.0).map_err(err)?)
        } else {
            let rear = match stop.get("rear_off_deck") {
                Some(v) => v
                    .as_bool()
                    .ok_or(err("`stop.rear_off_deck` must be true or false".into()))?,
                None => true,
            };
            if !rear {
                return Err(err("[stop] needs `time` or `rear_off_deck = true`".into()));
            }
            Stop::RearOffDeck {
                tail: real(&stop, "stop", "tail", 0.5).map_err(err)?,
                max_time: real(&stop, "stop", "max_time", 120.0).map_err(err)?,
            }
        };
        Ok(Scenario {
            name,
            description,
            parameters,
            segments,
            output_interval,
            stop,
        })
    }

    /// The value the scenario gives the FMU variable `name`, if any.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| *v)
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn table(doc: &Table, key: &str) -> Result<Table, String> {
    match doc.get(key) {
        None => Ok(Table::new()),
        Some(Value::Table(t)) => Ok(t.clone()),
        Some(_) => Err(format!("[{key}] must be a table")),
    }
}

fn real(t: &Table, section: &str, key: &str, default: f64) -> Result<f64, String> {
    match t.get(key) {
        None => Ok(default),
        Some(v) => number(v).ok_or(format!("`{section}.{key}` must be a number")),
    }
}

fn segments(doc: &Table) -> Result<Vec<Segment>, String> {
    let list = match doc.get("segment") {
        Some(Value::Array(a)) if !a.is_empty() => a,
        _ => return Err("give at least one [[segment]]".into()),
    };
    list.iter()
        .map(|s| {
            let s = s
                .as_table()
                .ok_or("[[segment]] entries must be tables".to_string())?;
            let keys = ["a0", "until_speed", "until_position", "until_time"];
            if let Some(k) = s.keys().find(|k| !keys.contains(&k.as_str())) {
                return Err(format!("unknown segment key `{k}`"));
            }
            let a0 = s.get("a0").and_then(number).ok_or("a segment needs a0")?;
            let opt = |k: &str| -> Result<Option<f64>, String> {
                s.get(k)
                    .map(|v| number(v).ok_or(format!("`segment.{k}` must be a number")))
                    .transpose()
            };
            Ok(Segment {
                a0,
                until_speed: opt("until_speed")?,
                until_position: opt("until_position")?,
                until_time: opt("until_time")?,
            })
        })
        .collect()
}
