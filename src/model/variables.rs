//! The default FMU's variable table: the types of a variable's attributes, the value-reference
//! enum [`Vr`] (`#[repr(u32)]`, value reference = position) and [`VARIABLES`], the rows the
//! generator ([`super::layout`]) gives for the default build ([`Build::default_fmu`]), each
//! with its value reference. The modelDescription (`super::description`, written by
//! `crate::fmi2::model_description`), the GUID (`super::guid`), the start values
//! (`super::values`) and the output mapping (`super::outputs`) are all derived from it.
//!
//! Names, defaults and units are documented for users in docs/model.md; the extra outputs (deck
//! acceleration and moment at the sensors, body acceleration, effective acceleration, pier base
//! forces) and the road parameters are this FMU's additions to the paper's model.
#[allow(unused_imports)] // for the docs
use super::build::Build;
use super::layout::default_layout;
#[allow(unused_imports)] // for the docs
use super::layout::Layout;
use std::sync::LazyLock;

/// The type of a variable (each FMI version's writer names it in its XML: FMI 2.0 `Real`,
/// FMI 3.0 `Float64`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    /// A 64-bit float (f64).
    Real,
    /// A 32-bit signed integer (i32).
    Integer,
    /// A boolean.
    Boolean,
    /// A UTF-8 string.
    String,
}

impl VarType {
    /// The type's name in messages and in the GUID fingerprint (`Real`, `Integer`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
        }
    }
}

/// Causality: the variable's role towards the importer (the same values in FMI 2.0 and 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// A fixed parameter.
    Parameter,
    /// An input, set by the importer between steps.
    Input,
    /// An output, computed by the model.
    Output,
}

impl Causality {
    /// The XML attribute value.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::Input => "input",
            Self::Output => "output",
        }
    }
}

/// Variability: when the value may change (the same values in FMI 2.0 and 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// Continuous in time.
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Continuous => "continuous",
        }
    }
}

/// The `initial` attribute: how the initial value is determined (FMI 2.0 and 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// Computed by the FMU during initialization.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Calculated => "calculated",
        }
    }
}

/// A start value from the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// A Real start value.
    Real(f64),
    /// An Integer start value.
    Integer(i32),
    /// A Boolean start value.
    Boolean(bool),
    /// A String start value.
    String(&'static str),
    /// No start value (calculated outputs).
    None,
}

/// Everything about a variable except its name and value reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// The value's type.
    pub ty: VarType,
    /// Parameter, input or output.
    pub causality: Causality,
    /// Fixed after initialization, or continuous in time.
    pub variability: Variability,
    /// `initial` attribute; `None` where the standard forbids it (inputs).
    pub initial: Option<Initial>,
    /// The start value (the default of a parameter or input); `Start::None` for outputs.
    pub start: Start,
    /// Unit name (one of [`super::units::UNITS`]); `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// Description for the modelDescription.
    pub description: &'static str,
    /// For outputs: whether the output depends directly on the input `a0` at the same
    /// communication point (direct feedthrough). All other outputs depend on `a0` only
    /// through the state.
    pub feedthrough: bool,
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// The value reference (its position in [`VARIABLES`]).
    pub vr: Vr,
    /// The structured name (`bridge.nSpans`, `sensor[1].w`).
    pub name: &'static str,
    /// Type, causality, variability, start value, unit, description.
    pub spec: Spec,
}

/// Declares the value-reference enum from the default build's variables in order (their
/// names, units and everything else come from the generator, [`super::layout`]).
macro_rules! value_references {
    ($( $id:ident; )*) => {
        /// Value references of the default FMU: `Vr::X as u32` is the value reference of the
        /// variable, equal to its position in [`VARIABLES`] (the default layout's rows).
        #[repr(u32)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Vr {
            $( #[allow(missing_docs)] $id, )*
        }

        impl Vr {
            /// Every value reference, in order.
            pub const ALL: &'static [Vr] = &[$( Vr::$id, )*];
        }
    };
}

value_references! {
    BridgeNSpans;
    BridgeSpanLength;
    BridgePierHeight;
    BridgeElementsPerSpan;
    BridgeElementsPerPier;
    BridgeE;
    BridgeA;
    BridgeI;
    BridgeMassPerLength;
    BridgeDampingRatio;
    PierE;
    PierA;
    PierI;
    PierMassPerLength;
    VehicleM1;
    VehicleM2;
    VehicleM3;
    VehicleI;
    VehicleD1;
    VehicleD2;
    VehicleHc;
    VehicleK1;
    VehicleK2;
    VehicleKx1;
    VehicleKx2;
    VehicleC1;
    VehicleC2;
    VehicleCx1;
    VehicleCx2;
    VehicleContactK1;
    VehicleContactK2;
    VehicleContactK1x;
    VehicleContactK2x;
    VehicleV0;
    VehicleX0;
    ContactContinuous;
    G;
    SolverDt;
    SolverBeta;
    SolverGamma;
    Sensor1X;
    Sensor2X;
    Sensor3X;
    Sensor4X;
    RoadProfileFile;
    RoadGd;
    RoadSeed;
    RoadNMin;
    RoadNMax;
    A0;
    VehicleX;
    VehicleV;
    VehicleA;
    VehicleV3;
    VehicleA3;
    VehiclePhi;
    VehicleV1;
    VehicleV2;
    VehicleU3;
    VehicleU1;
    VehicleU2;
    ContactR1;
    ContactR2;
    ContactR1x;
    ContactR2x;
    Sensor1W;
    Sensor1U;
    Sensor1A;
    Sensor1M;
    Sensor2W;
    Sensor2U;
    Sensor2A;
    Sensor2M;
    Sensor3W;
    Sensor3U;
    Sensor3A;
    Sensor3M;
    Sensor4W;
    Sensor4U;
    Sensor4A;
    Sensor4M;
    Pier1V;
    Pier1M;
    Pier2V;
    Pier2M;
    Pier3V;
    Pier3M;
    Pier4V;
    Pier4M;
    SolverBridge;
    SolverModes;
    SolverFMax;
    SolverModalIntegration;
}

/// The default FMU's variable table (the rows of [`Layout::default_fmu`] with their value
/// references), generated once.
static TABLE: LazyLock<Vec<Variable>> = LazyLock::new(|| {
    let layout = default_layout();
    assert_eq!(
        layout.rows.len(),
        Vr::ALL.len(),
        "Vr and the default layout"
    );
    layout
        .rows
        .iter()
        .zip(Vr::ALL)
        .map(|(row, &vr)| Variable {
            vr,
            name: &row.name,
            spec: Spec {
                ty: row.ty,
                causality: row.causality,
                variability: row.variability,
                initial: row.initial,
                start: row.start,
                unit: row.unit,
                description: &row.description,
                feedthrough: row.feedthrough,
            },
        })
        .collect()
});

/// The default FMU's variable table in value-reference order: a slice of [`Variable`]
/// (`VARIABLES.iter()`, `VARIABLES.len()`, `for v in VARIABLES`), generated from the default
/// build's layout on first use.
pub const VARIABLES: Variables = Variables;

/// The type of [`VARIABLES`] (dereferences to the generated table).
#[derive(Debug, Clone, Copy)]
pub struct Variables;

impl std::ops::Deref for Variables {
    type Target = [Variable];

    fn deref(&self) -> &'static [Variable] {
        &TABLE
    }
}

impl IntoIterator for Variables {
    type Item = &'static Variable;
    type IntoIter = std::slice::Iter<'static, Variable>;

    fn into_iter(self) -> Self::IntoIter {
        TABLE.iter()
    }
}

impl Vr {
    /// The table row of this variable.
    pub fn variable(self) -> &'static Variable {
        &VARIABLES[self as usize]
    }

    /// The variable's name.
    pub fn name(self) -> &'static str {
        self.variable().name
    }
}

impl TryFrom<u32> for Vr {
    type Error = u32;

    /// Maps a value reference to its variable; the unknown reference is the error.
    fn try_from(vr: u32) -> Result<Vr, u32> {
        VARIABLES.get(vr as usize).map(|v| v.vr).ok_or(vr)
    }
}

/// Looks a variable up by name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

#[cfg(test)]
mod tests {
    use super::super::units::unit;
    use super::*;

    #[test]
    fn value_references_are_positions() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(Vr::try_from(i as u32), Ok(v.vr));
        }
        assert_eq!(
            Vr::try_from(VARIABLES.len() as u32),
            Err(VARIABLES.len() as u32)
        );
    }

    /// Each `Vr` identifier spells its row's name (letters and digits, case aside; the
    /// contact stiffnesses `vehicle.K1` .. are `VehicleContactK1` ..).
    #[test]
    fn value_reference_names_spell_the_rows() {
        let squash = |s: &str| {
            s.chars()
                .filter(char::is_ascii_alphanumeric)
                .collect::<String>()
                .to_lowercase()
        };
        for v in VARIABLES {
            let id = format!("{:?}", v.vr).replacen("VehicleContact", "Vehicle", 1);
            assert_eq!(squash(&id), squash(v.name), "{:?}", v.vr);
        }
    }

    #[test]
    fn names_unique_and_units_defined() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert!(
                VARIABLES[..i].iter().all(|w| w.name != v.name),
                "duplicate {}",
                v.name
            );
            if let Some(u) = v.spec.unit {
                assert!(unit(u).is_some(), "{} uses undefined unit {u}", v.name);
            }
        }
    }

    #[test]
    fn start_matches_type_and_causality() {
        for v in VARIABLES {
            let s = &v.spec;
            let typed = matches!(
                (s.ty, s.start),
                (VarType::Real, Start::Real(_))
                    | (VarType::Integer, Start::Integer(_))
                    | (VarType::Boolean, Start::Boolean(_))
                    | (VarType::String, Start::String(_))
            );
            match s.causality {
                Causality::Output => assert_eq!(s.start, Start::None, "{}", v.name),
                _ => assert!(typed, "{}", v.name),
            }
        }
    }

    #[test]
    fn contract_core_outputs_exist() {
        for name in [
            "vehicle.x",
            "vehicle.v",
            "vehicle.v3",
            "vehicle.phi",
            "vehicle.v1",
            "vehicle.v2",
            "vehicle.u3",
            "vehicle.u1",
            "vehicle.u2",
            "contact.R1",
            "contact.R2",
            "contact.R1x",
            "contact.R2x",
            "sensor[1].w",
            "sensor[4].u",
        ] {
            assert_eq!(
                by_name(name).map(|v| v.spec.causality),
                Some(Causality::Output),
                "{name}"
            );
        }
    }
}
