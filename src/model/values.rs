//! The current values of the settable variables (parameters and the input), indexed by value
//! reference. Outputs have no slot value: they are computed from the simulation.
use super::layout::{default_layout, Layout};
use super::variables::{Causality, Start, Vr, VARIABLES};

/// One stored value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// An output (no stored value).
    Computed,
}

impl Value {
    /// The value of a table start.
    pub fn from_start(start: Start) -> Value {
        match start {
            Start::Real(x) => Value::Real(x),
            Start::Integer(i) => Value::Integer(i),
            Start::Boolean(b) => Value::Boolean(b),
            Start::String(s) => Value::String(s.to_string()),
            Start::None => Value::Computed,
        }
    }
}

/// The values of all variables, in value-reference order.
#[derive(Debug, Clone, PartialEq)]
pub struct Values(Vec<Value>);

impl Default for Values {
    fn default() -> Self {
        Self::defaults()
    }
}

impl Values {
    /// The start values of the table.
    pub fn defaults() -> Self {
        Values(
            VARIABLES
                .iter()
                .map(|v| Value::from_start(v.spec.start))
                .collect(),
        )
    }

    /// The start values of `layout`'s rows.
    pub fn for_layout(layout: &Layout) -> Self {
        Values(
            layout
                .rows
                .iter()
                .map(|r| Value::from_start(r.start))
                .collect(),
        )
    }

    /// Replaces the stored value of row `i` (the caller checks the type against the table).
    pub fn set_at(&mut self, i: usize, value: Value) {
        self.0[i] = value;
    }

    /// Builds from a list (used by FMU-state deserialization); `None` when the list does not
    /// match the table in length or types.
    pub fn from_vec(values: Vec<Value>) -> Option<Self> {
        Values::from_vec_in(values, default_layout())
    }

    /// Builds from a list; `None` when the list does not match `layout`'s rows in length or
    /// types.
    pub fn from_vec_in(values: Vec<Value>, layout: &Layout) -> Option<Self> {
        let fits = values.len() == layout.rows.len()
            && values.iter().zip(&layout.rows).all(|(v, r)| {
                std::mem::discriminant(v) == std::mem::discriminant(&Value::from_start(r.start))
            });
        fits.then_some(Values(values))
    }

    /// All values in value-reference order.
    pub fn as_slice(&self) -> &[Value] {
        &self.0
    }

    /// The stored value of a variable.
    pub fn get(&self, vr: Vr) -> &Value {
        &self.0[vr as usize]
    }

    /// Replaces the stored value (the caller checks the type against the table).
    pub fn set(&mut self, vr: Vr, value: Value) {
        self.0[vr as usize] = value;
    }

    /// A Real value; NaN if `vr` is not a Real (never for table-checked callers, and NaN is
    /// then rejected by validation).
    pub fn real(&self, vr: Vr) -> f64 {
        match self.get(vr) {
            Value::Real(x) => *x,
            _ => f64::NAN,
        }
    }

    /// The Real value of row `i` (NaN if it is not a Real or out of range).
    pub fn real_at(&self, i: usize) -> f64 {
        match self.0.get(i) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        }
    }

    /// The Integer value of row `i` (0 if it is not an Integer).
    pub fn integer_at(&self, i: usize) -> i32 {
        match self.0.get(i) {
            Some(Value::Integer(k)) => *k,
            _ => 0,
        }
    }

    /// The Boolean value of row `i` (false if it is not a Boolean).
    pub fn boolean_at(&self, i: usize) -> bool {
        matches!(self.0.get(i), Some(Value::Boolean(true)))
    }

    /// The String value of row `i` ("" if it is not a String).
    pub fn string_at(&self, i: usize) -> &str {
        match self.0.get(i) {
            Some(Value::String(s)) => s,
            _ => "",
        }
    }

    /// An Integer value (0 if `vr` is not an Integer).
    pub fn integer(&self, vr: Vr) -> i32 {
        match self.get(vr) {
            Value::Integer(i) => *i,
            _ => 0,
        }
    }

    /// A Boolean value (false if `vr` is not a Boolean).
    pub fn boolean(&self, vr: Vr) -> bool {
        matches!(self.get(vr), Value::Boolean(true))
    }

    /// A String value ("" if `vr` is not a String).
    pub fn string(&self, vr: Vr) -> &str {
        match self.get(vr) {
            Value::String(s) => s,
            _ => "",
        }
    }

    /// Whether the parameters of `layout` (everything but its inputs and outputs) are equal.
    pub fn same_parameters_in(&self, layout: &Layout, other: &Values) -> bool {
        self.0.len() == other.0.len()
            && self
                .0
                .iter()
                .zip(&other.0)
                .zip(&layout.rows)
                .all(|((a, b), row)| row.causality == Causality::Input || a == b)
    }

    /// Whether the parameters (everything but the input `a0` and the outputs) are equal.
    pub fn same_parameters(&self, other: &Values) -> bool {
        self.0
            .iter()
            .zip(&other.0)
            .enumerate()
            .all(|(i, (a, b))| i == Vr::A0 as usize || a == b)
    }
}
