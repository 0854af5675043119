//! The input format of the slot-build fuzz target (fuzz/fuzz_targets/slot_build.rs), shared
//! with tests/fuzz_seeds.rs, which writes the seed corpus with [`encode`].
//!
//! An input is a header of [`HEADER`] bytes, two byte strings, a list of 10-byte parameter
//! records and a list of calls:
//!
//! | bytes | meaning |
//! |---|---|
//! | `h[0]` | bits 0-1: vehicle slots − 1; bit 2: the records are set in initialization mode (else before `fmi2SetupExperiment`); bits 3-4: the other build ([`other_build`]); bits 5-7 = 7: `build.toml` is the input's own bytes (else the counts below) |
//! | `h[1]`, `h[2]`, `h[3]` | sensors = 1 + `h[1]` % 6, axles = 1 + `h[2]` % 40, piers = 1 + `h[3]` % 12 |
//! | `h[4]` | vehicle file template: `TEMPLATES[h[4] % (TEMPLATES.len() + 1)]`, the last choice none |
//! | `h[5]` | where the insert goes into the template: at `h[5] · len / 255` |
//! | `h[6..8]` | insert length (u16 LE) |
//! | `h[8..10]` | `build.toml` length (u16 LE; only when bits 5-7 of `h[0]` are 7) |
//! | `h[10]` | number of records |
//!
//! Then the insert (the vehicle file is the template with the insert at the cut), the
//! `build.toml` bytes, the records `[group][row][value: 8 bytes]` ([`groups`]: one group per
//! slot, then the bridge, solver, road and sensor parameters; the row is `row % group.len()`;
//! the value is an f64 LE for a Real, an i32 LE in its first four bytes for an Integer, byte 0
//! != 0 for a Boolean and byte 0 indexing [`KINDS`] for `vehicle[k].kind`, [`FILES`] for every
//! other String), and the calls: one byte each, `byte % OPS.len()`, the calls that need an
//! argument taking it from the next bytes. Every part may be cut short by the end of the input
//! (a missing header byte reads 0).
use vehicle_bridge::model::build::Build;
use vehicle_bridge::model::layout::{Binding, Layout};
use vehicle_bridge::model::variables::Causality;

pub const HEADER: usize = 11;
pub const RECORD: usize = 10;

/// Values for `vehicle[k].kind`: the kinds with a parameter table, `none`, and names a slot
/// refuses (the two kinds only a file gives, an empty name, a wrong case).
pub const KINDS: &[&str] = &[
    "two_axle",
    "sprung_mass",
    "rail_car",
    "three_axle",
    "tractor_semitrailer",
    "none",
    "moving_force",
    "train",
    "",
    "Two_Axle",
];

/// The input's vehicle file in the resources folder.
pub const VEHICLE_FILE: &str = "vehicle.toml";
/// [`FILES`] entries the target replaces by the vehicle file's absolute path and file URI.
pub const ABSOLUTE: &str = "<absolute>";
pub const URI: &str = "<uri>";

/// Values for `vehicle[k].file` (and `road.profileFile`): the vehicle file by its name, its
/// absolute path and its URI, the build file (TOML of another shape), none, and names that
/// are no readable file.
pub const FILES: &[&str] = &[
    VEHICLE_FILE,
    ABSOLUTE,
    URI,
    "build.toml",
    "",
    "missing.toml",
    "/dev/zero",
    ".",
    "file://host/vehicle.toml",
    "%ZZ",
];

/// Vehicle files the insert mutates: a kind with parameters, moving forces, trains by preset
/// and by cars (one of them with a moving-force car).
pub const TEMPLATES: &[&str] = &[
    "kind = \"three_axle\"\nm3 = 9000.0\n",
    "kind = \"moving_force\"\nmass = 20000.0\n[[axle]]\nP = 100e3\nd = 0.0\n[[axle]]\nP = 150e3\nd = 4.5\n",
    "kind = \"train\"\npreset = \"ave_s103\"\n",
    "kind = \"train\"\n[[car]]\nkind = \"rail_car\"\n[[car]]\nkind = \"rail_car\"\ngap = 4.9\nmc = 40000.0\n",
    "kind = \"sprung_mass\"\n",
    "kind = \"tractor_semitrailer\"\n",
    "kind = \"train\"\n[[car]]\nkind = \"two_axle\"\n[[car]]\nkind = \"moving_force\"\ngap = 3.0\n[[car.axle]]\nP = 1e5\nd = 0.0\n",
];

/// The calls after initialization; "fmi2GetReal" reads every output.
pub const OPS: &[&str] = &[
    "fmi2DoStep",
    "fmi2SetReal", // slot byte, value byte: vehicle[k].a0 = (b - 128) / 16
    "fmi2GetReal",
    "fmi2GetFMUstate",         // slot byte (2 slots)
    "fmi2SetFMUstate",         // slot byte
    "fmi2DeSerializeFMUstate", // from, to
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
];

/// The slot a row belongs to, if any.
pub fn slot_of(b: &Binding) -> Option<usize> {
    match *b {
        Binding::SlotKind(k)
        | Binding::SlotFile(k)
        | Binding::SlotX0(k)
        | Binding::SlotV0(k)
        | Binding::SlotA0(k) => Some(k),
        Binding::SlotParam { slot, .. } => Some(slot),
        _ => None,
    }
}

/// The settable rows (parameters and inputs) of `layout` by group: one per slot, then the
/// others (bridge, solver, contact, road, sensor positions); row indices are value references.
pub fn groups(layout: &Layout) -> Vec<Vec<usize>> {
    let slots = layout.build.slot_count();
    let mut groups = vec![Vec::new(); slots + 1];
    for (i, row) in layout.rows.iter().enumerate() {
        if row.causality == Causality::Output {
            continue;
        }
        groups[slot_of(&row.binding).unwrap_or(slots)].push(i);
    }
    groups
}

/// The build the header asks for, without its own `build.toml` text.
pub fn build_of(h: &[u8; HEADER]) -> Build {
    Build {
        slots: Some(1 + usize::from(h[0] & 3)),
        sensors: 1 + usize::from(h[1]) % 6,
        axles: 1 + usize::from(h[2]) % 40,
        piers: 1 + usize::from(h[3]) % 12,
    }
}

/// Whether `build.toml` comes from the input.
pub fn raw_build(h: &[u8; HEADER]) -> bool {
    h[0] >> 5 == 7
}

/// The build another instance is made of, to restore the state into (`None`: the default FMU
/// without resources): `choice` 0 the default FMU, 1 another number of slots, 2 of sensors,
/// 3 of axles (of piers for a default-style build). Never `build` itself.
pub fn other_build(build: &Build, choice: u8) -> Option<Build> {
    let b = *build;
    let other = match choice & 3 {
        0 if b == Build::default_fmu() => Build::with_slots(1, 4, 4),
        0 => return None,
        1 => match b.slots {
            Some(n) => Build {
                slots: Some(n % 4 + 1),
                ..b
            },
            None => Build::with_slots(2, b.sensors, b.piers),
        },
        2 => Build {
            sensors: b.sensors % 6 + 1,
            ..b
        },
        _ => match b.slots {
            Some(_) => Build {
                axles: b.axles % 40 + 1,
                ..b
            },
            None => Build {
                piers: b.piers % 12 + 1,
                ..b
            },
        },
    };
    Some(other)
}

/// The `build.toml` text of `build`.
pub fn build_toml(b: &Build) -> String {
    let mut s = String::new();
    if let Some(n) = b.slots {
        s += &format!("vehicles = {n}\naxles = {}\n", b.axles);
    }
    s + &format!("sensors = {}\npiers = {}\n", b.sensors, b.piers)
}

/// The vehicle file: the template with the insert at the header's cut.
pub fn vehicle_text(h: &[u8; HEADER], insert: &[u8]) -> Vec<u8> {
    let template = TEMPLATES
        .get(usize::from(h[4]) % (TEMPLATES.len() + 1))
        .map_or(&b""[..], |t| t.as_bytes());
    let cut = usize::from(h[5]) * template.len() / 255;
    [&template[..cut], insert, &template[cut..]].concat()
}

/// An input split into its parts.
pub struct Input<'a> {
    pub header: [u8; HEADER],
    pub insert: &'a [u8],
    /// `Some` when `build.toml` comes from the input.
    pub build_toml: Option<&'a [u8]>,
    pub records: Vec<[u8; RECORD]>,
    pub ops: &'a [u8],
}

pub fn decode(data: &[u8]) -> Input<'_> {
    let mut header = [0u8; HEADER];
    let n = data.len().min(HEADER);
    header[..n].copy_from_slice(&data[..n]);
    let mut rest = &data[n..];
    let mut take = |len: usize| {
        let (a, b) = rest.split_at(len.min(rest.len()));
        rest = b;
        a
    };
    let insert = take(usize::from(u16::from_le_bytes([header[6], header[7]])));
    let build_toml =
        raw_build(&header).then(|| take(usize::from(u16::from_le_bytes([header[8], header[9]]))));
    let records = (0..header[10])
        .map_while(|_| take(RECORD).try_into().ok())
        .collect();
    Input {
        header,
        insert,
        build_toml,
        records,
        ops: rest,
    }
}

/// What a seed's record sets.
#[derive(Clone, Copy, Debug)]
pub enum Set {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    /// An index into [`KINDS`] or [`FILES`].
    Choice(u8),
}

/// The record setting row `name` of `layout` to `value`.
pub fn record(layout: &Layout, name: &str, value: Set) -> [u8; RECORD] {
    let (vr, _) = layout
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    let groups = groups(layout);
    let (g, r) = groups
        .iter()
        .enumerate()
        .find_map(|(g, rows)| Some((g, rows.iter().position(|i| *i == vr as usize)?)))
        .unwrap_or_else(|| panic!("{name} is not settable"));
    let mut rec = [0u8; RECORD];
    rec[0] = u8::try_from(g).unwrap();
    rec[1] = u8::try_from(r).unwrap();
    match value {
        Set::Real(x) => rec[2..].copy_from_slice(&x.to_le_bytes()),
        Set::Integer(i) => rec[2..6].copy_from_slice(&i.to_le_bytes()),
        Set::Boolean(b) => rec[2] = u8::from(b),
        Set::Choice(k) => rec[2] = k,
    }
    rec
}

/// The index of `text` in `list` ([`KINDS`], [`FILES`]).
pub fn choice(list: &[&str], text: &str) -> Set {
    Set::Choice(u8::try_from(list.iter().position(|s| *s == text).unwrap()).unwrap())
}

/// An input of the parts; `ops` are call names (from [`OPS`]) or argument bytes as numbers.
pub fn encode(
    header: [u8; HEADER],
    insert: &[u8],
    build_toml: Option<&[u8]>,
    records: &[[u8; RECORD]],
    ops: &[&str],
) -> Vec<u8> {
    let mut h = header;
    h[6..8].copy_from_slice(&u16::try_from(insert.len()).unwrap().to_le_bytes());
    if let Some(b) = build_toml {
        h[0] |= 7 << 5;
        h[8..10].copy_from_slice(&u16::try_from(b.len()).unwrap().to_le_bytes());
    }
    h[10] = u8::try_from(records.len()).unwrap();
    let mut out = h.to_vec();
    out.extend_from_slice(insert);
    out.extend_from_slice(build_toml.unwrap_or_default());
    for r in records {
        out.extend_from_slice(r);
    }
    for op in ops {
        out.push(op.parse::<u8>().unwrap_or_else(|_| {
            let k = OPS.iter().position(|o| o == op);
            u8::try_from(k.unwrap_or_else(|| panic!("no op {op}"))).unwrap()
        }));
    }
    out
}
