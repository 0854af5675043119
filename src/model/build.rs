//! A build of the FMU as a value: how many vehicle slots, sensors, piers and axles its
//! variable table has. [`super::layout`] turns a build into the rows of the table, each bound
//! to what it sets or reads (docs/architecture.md, "Builds as data").
use std::fmt;

/// The most slots, sensors, piers or axles a build may declare (keeps the table, and so the
/// modelDescription and the per-instance values, of a reasonable size).
pub const MAX_COUNT: usize = 1000;

/// A build description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Build {
    /// Vehicle slots: `None` = the default FMU's one `two_axle` vehicle under the contract's
    /// names (`vehicle.*`, `a0`, `contact.R1` ..); `Some(n)` = `n` slots `vehicle[1..n].*`,
    /// each accepting any kind with a parameter table.
    pub slots: Option<usize>,
    /// Deck sensors `sensor[1..sensors]`.
    pub sensors: usize,
    /// Pier outputs `pier[1..piers]` (a pier the bridge does not have reads 0).
    pub piers: usize,
    /// Axle outputs `vehicle[k].axle[1..axles]` of every slot (an axle the vehicle does not
    /// have reads 0); the default FMU's two-axle vehicle has 2.
    pub axles: usize,
}

/// Why a build description is refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BuildError {
    /// A count out of its range.
    Count {
        /// Which count, by the name of its option and `build.toml` key (`vehicles`, `sensors`,
        /// `piers`, `axles`).
        what: &'static str,
        /// The value given.
        value: usize,
        /// The allowed range in words.
        allowed: String,
    },
    /// Two kinds a slot accepts give one parameter name different units.
    UnitConflict {
        /// The parameter's name (after `vehicle[k].`).
        name: String,
        /// The first kind and its unit.
        first: (String, String),
        /// The other kind and its unit.
        second: (String, String),
    },
    /// Two rows of the generated table have one name (a kind parameter named like a slot's
    /// own variable, e.g. `x0`).
    DuplicateName(String),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Count {
                what,
                value,
                allowed,
            } => write!(f, "build: {what} = {value} (allowed: {allowed})"),
            BuildError::UnitConflict {
                name,
                first,
                second,
            } => write!(
                f,
                "build: parameter {name} has unit {} in kind {} but {} in kind {}",
                first.1, first.0, second.1, second.0
            ),
            BuildError::DuplicateName(name) => {
                write!(f, "build: two variables are named {name}")
            }
        }
    }
}

impl std::error::Error for BuildError {}

impl Build {
    /// The default FMU: the contract's one two-axle vehicle, 4 sensors, 4 piers (model.md).
    pub const fn default_fmu() -> Build {
        Build {
            slots: None,
            sensors: 4,
            piers: 4,
            axles: 2,
        }
    }

    /// A slot build with the traffic contract's default of 8 axles per slot.
    pub const fn with_slots(slots: usize, sensors: usize, piers: usize) -> Build {
        Build {
            slots: Some(slots),
            sensors,
            piers,
            axles: 8,
        }
    }

    /// The number of vehicles the build holds (1 for the default FMU).
    pub fn slot_count(&self) -> usize {
        self.slots.unwrap_or(1)
    }

    /// Checks the counts: slots and axles >= 1, sensors and piers >= 0, each at most
    /// [`MAX_COUNT`]; the default FMU has exactly 2 axles (its `contact.*` outputs).
    pub fn check(&self) -> Result<(), BuildError> {
        let range = |what, value: usize, min: usize| {
            if (min..=MAX_COUNT).contains(&value) {
                Ok(())
            } else {
                Err(BuildError::Count {
                    what,
                    value,
                    allowed: format!(">= {min} and <= {MAX_COUNT}"),
                })
            }
        };
        if let Some(n) = self.slots {
            range("vehicles", n, 1)?;
            range("axles", self.axles, 1)?;
        } else if self.axles != 2 {
            return Err(BuildError::Count {
                what: "axles",
                value: self.axles,
                allowed: "2 in the default FMU (contact.R1, contact.R2)".into(),
            });
        }
        range("sensors", self.sensors, 0)?;
        range("piers", self.piers, 0)
    }
}

impl Build {
    /// The build of command-line options `--vehicles N --sensors M [--axles J] [--piers P]`
    /// (those of `scripts/build_fmu.py`): no `--vehicles` is the default FMU (then only
    /// `--sensors 4 --piers 4` are its own values); with it, sensors and piers default to 4
    /// and axles to 8. The other arguments are returned in order.
    pub fn from_args(args: &[String]) -> Result<(Build, Vec<String>), String> {
        let mut counts: [Option<usize>; 4] = [None; 4];
        let keys = ["--vehicles", "--sensors", "--axles", "--piers"];
        let mut rest = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            match keys.iter().position(|k| k == a) {
                Some(i) => {
                    let v = it.next().ok_or_else(|| format!("{a} needs a count"))?;
                    let n = v
                        .parse::<usize>()
                        .map_err(|_| format!("{a} {v}: not a count"))?;
                    counts[i] = Some(n);
                }
                None => rest.push(a.clone()),
            }
        }
        let [vehicles, sensors, axles, piers] = counts;
        let build = match vehicles {
            None => Build {
                sensors: sensors.unwrap_or(4),
                piers: piers.unwrap_or(4),
                axles: axles.unwrap_or(2),
                slots: None,
            },
            Some(n) => Build {
                slots: Some(n),
                sensors: sensors.unwrap_or(4),
                piers: piers.unwrap_or(4),
                axles: axles.unwrap_or(8),
            },
        };
        build.check().map_err(|e| e.to_string())?;
        Ok((build, rest))
    }
}

/// The file in the FMU's resources folder that gives its build (absent: the default FMU).
pub const BUILD_FILE: &str = "build.toml";

impl Build {
    /// The build of a `build.toml` text: integers `vehicles`, `sensors`, `axles`, `piers`
    /// (the options of [`Build::from_args`], same defaults); other keys are refused.
    pub fn from_toml(text: &str) -> Result<Build, String> {
        let table: toml::Table = toml::from_str(text).map_err(|e| format!("{BUILD_FILE}: {e}"))?;
        let mut args = Vec::new();
        for (key, value) in &table {
            if !["vehicles", "sensors", "axles", "piers"].contains(&key.as_str()) {
                return Err(format!(
                    "{BUILD_FILE}: unknown key {key} (allowed: vehicles, sensors, axles, piers)"
                ));
            }
            let n = value
                .as_integer()
                .filter(|n| *n >= 0)
                .ok_or_else(|| format!("{BUILD_FILE}: {key} = {value} is not a count"))?;
            args.push(format!("--{key}"));
            args.push(n.to_string());
        }
        Build::from_args(&args)
            .map(|(b, _)| b)
            .map_err(|e| format!("{BUILD_FILE}: {e}"))
    }

    /// The build of the FMU whose resources folder is `resources`: its [`BUILD_FILE`], or the
    /// default FMU when there is none (or no resources folder).
    pub fn from_resources(resources: Option<&std::path::Path>) -> Result<Build, String> {
        let Some(path) = resources.map(|r| r.join(BUILD_FILE)) else {
            return Ok(Build::default_fmu());
        };
        match std::fs::read_to_string(&path) {
            Ok(text) => Build::from_toml(&text),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Build::default_fmu()),
            Err(e) => Err(format!("{}: {e}", path.display())),
        }
    }
}

impl Default for Build {
    fn default() -> Self {
        Build::default_fmu()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_from_toml_and_resources() {
        assert_eq!(
            Build::from_toml("vehicles = 3\nsensors = 6\npiers = 11\n"),
            Ok(Build::with_slots(3, 6, 11))
        );
        assert_eq!(Build::from_toml(""), Ok(Build::default_fmu()));
        for bad in [
            "vehicles = -1",
            "wheels = 2",
            "vehicles = \"3\"",
            "vehicles = 0",
            "[x",
        ] {
            let msg = Build::from_toml(bad).unwrap_err();
            assert!(msg.starts_with(BUILD_FILE), "{msg}");
        }
        let dir = std::env::temp_dir().join(format!("vb_build_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(Build::from_resources(Some(&dir)), Ok(Build::default_fmu()));
        assert_eq!(Build::from_resources(None), Ok(Build::default_fmu()));
        std::fs::write(dir.join(BUILD_FILE), "vehicles = 2\n").unwrap();
        assert_eq!(
            Build::from_resources(Some(&dir)),
            Ok(Build::with_slots(2, 4, 4))
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn builds_from_command_line_options() {
        let args = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        assert_eq!(
            Build::from_args(&args("out.xml")),
            Ok((Build::default_fmu(), args("out.xml")))
        );
        assert_eq!(
            Build::from_args(&args("--vehicles 3 --sensors 6 x --piers 11")),
            Ok((Build::with_slots(3, 6, 11), args("x")))
        );
        let (b, _) = Build::from_args(&args("--vehicles 2 --axles 40")).unwrap();
        assert_eq!((b.slots, b.axles, b.sensors), (Some(2), 40, 4));
        for bad in ["--vehicles", "--vehicles two", "--vehicles 0", "--axles 3"] {
            assert!(Build::from_args(&args(bad)).is_err(), "{bad}");
        }
        // A refused count is named as the user wrote it (option and build.toml key).
        let msg = Build::from_args(&args("--vehicles 0")).unwrap_err();
        assert!(msg.contains("vehicles = 0"), "{msg}");
        let msg = Build::from_toml("vehicles = 0").unwrap_err();
        assert!(msg.contains("vehicles = 0"), "{msg}");
    }

    #[test]
    fn default_build_is_valid_and_counts_are_checked() {
        assert_eq!(Build::default_fmu().check(), Ok(()));
        assert_eq!(Build::default_fmu().slot_count(), 1);
        assert_eq!(Build::with_slots(3, 5, 11).check(), Ok(()));
        let bad = [
            Build::with_slots(0, 4, 4),
            Build::with_slots(1, 4, MAX_COUNT + 1),
            Build {
                axles: 0,
                ..Build::with_slots(1, 4, 4)
            },
            Build {
                axles: 3,
                ..Build::default_fmu()
            },
        ];
        for b in bad {
            let msg = b.check().unwrap_err().to_string();
            assert!(msg.contains("allowed"), "{msg}");
        }
    }
}
