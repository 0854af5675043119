//! The units used by the variable table, with their SI base-unit exponents for the
//! modelDescription's `UnitDefinitions`.

/// One unit: its name as used in `unit="..."` and its exponents of kg, m, s and rad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitDef {
    /// Unit name (e.g. `N.s/m`).
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i8,
    /// Exponent of m.
    pub m: i8,
    /// Exponent of s.
    pub s: i8,
    /// Exponent of rad.
    pub rad: i8,
}

const fn u(name: &'static str, kg: i8, m: i8, s: i8, rad: i8) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
    }
}

/// Every unit a variable of the table may use.
pub const UNITS: &[UnitDef] = &[
    u("m", 0, 1, 0, 0),
    u("m/s", 0, 1, -1, 0),
    u("m/s2", 0, 1, -2, 0),
    u("rad", 0, 0, 0, 1),
    u("s", 0, 0, 1, 0),
    u("kg", 1, 0, 0, 0),
    u("kg/m", 1, -1, 0, 0),
    u("kg.m2", 1, 2, 0, 0),
    u("N", 1, 1, -2, 0),
    u("N.m", 1, 2, -2, 0),
    u("N/m", 1, 0, -2, 0),
    u("N.s/m", 1, 0, -1, 0),
    u("Pa", 1, -1, -2, 0),
    u("m2", 0, 2, 0, 0),
    u("m3", 0, 3, 0, 0),
    u("m4", 0, 4, 0, 0),
    u("cycle/m", 0, -1, 0, 0),
    u("Hz", 0, 0, -1, 0),
];

/// Looks a unit up by name.
pub fn unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}
