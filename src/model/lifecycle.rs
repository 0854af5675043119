//! The lifecycle phases of an instance, independent of the FMI version.
//!
//! An [`super::Instance`] is always in one [`Phase`]; its methods (the operations: set and get
//! values, set up the experiment, enter and exit initialization, step, terminate, reset, take,
//! restore and serialize FMU states) move it between phases. Which operation an importer may
//! call in which phase is the FMI version's rule, and lives in its adapter (for FMI 2.0 the
//! state masks of [`crate::fmi2::state_machine`]); the instance only refuses what it cannot do
//! (stepping before the simulation exists, setting a fixed parameter after initialization).

/// Where an instance is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Created, start values set; parameters and the experiment can be set.
    Instantiated,
    /// Parameters can still change; outputs are those of t = 0 for the current parameters.
    Initialization,
    /// The simulation is built and advances by steps; only the input can change.
    Stepping,
    /// The run is over; values can still be read.
    Terminated,
    /// A call failed: only reading, resetting, restoring an FMU state and freeing remain.
    Error,
    /// An internal error (a caught panic): the instance can only be freed.
    Fatal,
}

impl Phase {
    /// Every phase, in declaration order.
    pub const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::Initialization,
        Phase::Stepping,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    /// The phase's bit, for an adapter's masks of the phases in which a call is allowed.
    pub const fn bit(self) -> u32 {
        1 << self.code()
    }

    /// Stable one-byte code, used by FMU-state serialization. The numbers are those of
    /// serialization format 1, which numbered the ten FMI 2.0 Co-Simulation states
    /// (startAndEnd = 0 ... fatal = 9); the phases keep them, so states serialized before the
    /// phases existed still read. Codes 0, 4, 5 and 6 (startAndEnd and the asynchronous-step
    /// states) belong to no phase: this FMU never entered them.
    pub const fn code(self) -> u8 {
        match self {
            Self::Instantiated => 1,
            Self::Initialization => 2,
            Self::Stepping => 3,
            Self::Terminated => 7,
            Self::Error => 8,
            Self::Fatal => 9,
        }
    }

    /// Inverse of [`Phase::code`].
    pub const fn from_code(code: u8) -> Option<Phase> {
        Some(match code {
            1 => Self::Instantiated,
            2 => Self::Initialization,
            3 => Self::Stepping,
            7 => Self::Terminated,
            8 => Self::Error,
            9 => Self::Fatal,
            _ => return None,
        })
    }

    /// Whether parameters (variability fixed) may still be set.
    pub const fn parameters_settable(self) -> bool {
        matches!(self, Self::Instantiated | Self::Initialization)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_are_those_of_format_1() {
        for p in Phase::ALL {
            assert_eq!(Phase::from_code(p.code()), Some(p));
        }
        let codes: Vec<u8> = Phase::ALL.iter().map(|p| p.code()).collect();
        assert_eq!(codes, [1, 2, 3, 7, 8, 9]);
        for code in [0, 4, 5, 6, 10, 255] {
            assert_eq!(Phase::from_code(code), None, "code {code}");
        }
    }

    #[test]
    fn bits_are_distinct() {
        let all = Phase::ALL.iter().fold(0, |acc, p| {
            assert_eq!(acc & p.bit(), 0, "{p:?}");
            acc | p.bit()
        });
        assert_eq!(all.count_ones(), 6);
    }
}
