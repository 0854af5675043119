//! FMU-state snapshots and their serialization.
//!
//! A [`Snapshot`] is a plain clone: the physics [`State`] (if the simulation exists) plus the
//! model's bookkeeping (lifecycle phase, variable values, times, input slope). Serialized layout,
//! all integers little-endian:
//!
//! ```text
//!  0  8   magic  b"VBFMUST\0"
//!  8  4   format version (u32) = FORMAT_VERSION
//! 12 38   GUID of the FMU that wrote it, ASCII "{8-4-4-4-12}"
//! 50  8   payload length n (u64)
//! 58  8   FNV-1a 64 checksum of the payload (u64)
//! 66  n   payload
//! ```
//!
//! Payload: phase code (u8, [`Phase::code`]); time, start time, last successful time, input slope (f64);
//! stop time flag (u8) and value (f64); value count (u32) and the values (tag u8: 0 Real f64,
//! 1 Integer i32, 2 Boolean u8, 3 String u32 length + UTF-8, 4 computed); physics flag (u8),
//! then physics length (u64) and `State::encode` bytes. A build with more than one vehicle slot
//! then has the input slopes of slots 2 .. N: their count (u32, N − 1) and each (f64); the
//! input slope above is slot 1's.
use super::error::ModelError;
use super::layout::{default_layout, Layout};
use super::lifecycle::Phase;
use super::values::{Value, Values};
use vbi_physics::State;

/// Magic bytes opening a serialized FMU state.
pub const MAGIC: &[u8; 8] = b"VBFMUST\0";
/// Version of the serialized layout.
pub const FORMAT_VERSION: u32 = 1;
const GUID_LEN: usize = 38;
const HEADER_LEN: usize = 8 + 4 + GUID_LEN + 8 + 8;

/// Everything needed to continue a run from a communication point.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Lifecycle phase at the time of the snapshot.
    pub phase: Phase,
    /// Variable values (parameters and input).
    pub values: Values,
    /// Current communication point (s).
    pub time: f64,
    /// Experiment start time (s).
    pub start_time: f64,
    /// Experiment stop time (s), if defined.
    pub stop_time: Option<f64>,
    /// Last successful communication point (s).
    pub last_successful_time: f64,
    /// Per vehicle slot (one for the default FMU), the input derivative d(a0)/dt set for the
    /// next step (m/s³).
    pub a0_slopes: Vec<f64>,
    /// The physics state, when the simulation exists.
    pub physics: Option<State>,
}

/// FNV-1a, 64 bits.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x100000001b3)
    })
}

fn corrupt(reason: impl Into<String>) -> ModelError {
    ModelError::Snapshot {
        reason: reason.into(),
    }
}

fn put_f64(out: &mut Vec<u8>, x: f64) {
    out.extend_from_slice(&x.to_le_bytes());
}

impl Snapshot {
    /// Serializes with the header of the module docs; `guid` is this FMU's GUID.
    pub fn serialize(&self, guid: &str) -> Vec<u8> {
        let mut p = Vec::new();
        p.push(self.phase.code());
        for x in [
            self.time,
            self.start_time,
            self.last_successful_time,
            self.a0_slopes.first().copied().unwrap_or(0.0),
        ] {
            put_f64(&mut p, x);
        }
        p.push(u8::from(self.stop_time.is_some()));
        put_f64(&mut p, self.stop_time.unwrap_or(0.0));
        let values = self.values.as_slice();
        p.extend_from_slice(&(values.len() as u32).to_le_bytes());
        for v in values {
            match v {
                Value::Real(x) => {
                    p.push(0);
                    put_f64(&mut p, *x);
                }
                Value::Integer(i) => {
                    p.push(1);
                    p.extend_from_slice(&i.to_le_bytes());
                }
                Value::Boolean(b) => {
                    p.push(2);
                    p.push(u8::from(*b));
                }
                Value::String(s) => {
                    p.push(3);
                    p.extend_from_slice(&(s.len() as u32).to_le_bytes());
                    p.extend_from_slice(s.as_bytes());
                }
                Value::Computed => p.push(4),
            }
        }
        match &self.physics {
            Some(state) => {
                p.push(1);
                let mut bytes = Vec::new();
                state.encode(&mut bytes);
                p.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
                p.extend_from_slice(&bytes);
            }
            None => p.push(0),
        }
        if self.a0_slopes.len() > 1 {
            p.extend_from_slice(&((self.a0_slopes.len() - 1) as u32).to_le_bytes());
            for x in &self.a0_slopes[1..] {
                put_f64(&mut p, *x);
            }
        }
        let mut out = Vec::with_capacity(HEADER_LEN + p.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        let mut g = [b' '; GUID_LEN];
        for (d, s) in g.iter_mut().zip(guid.bytes()) {
            *d = s;
        }
        out.extend_from_slice(&g);
        out.extend_from_slice(&(p.len() as u64).to_le_bytes());
        out.extend_from_slice(&fnv1a_64(&p).to_le_bytes());
        out.extend_from_slice(&p);
        out
    }

    /// Parses bytes written by [`Snapshot::serialize`]; rejects foreign, truncated, corrupt
    /// or other-version bytes with a reason.
    pub fn deserialize(bytes: &[u8], guid: &str) -> Result<Snapshot, ModelError> {
        Snapshot::deserialize_in(bytes, guid, default_layout())
    }

    /// [`Snapshot::deserialize`] for the FMU of `layout` (its values checked against the
    /// layout's rows).
    pub fn deserialize_in(
        bytes: &[u8],
        guid: &str,
        layout: &Layout,
    ) -> Result<Snapshot, ModelError> {
        if bytes.len() < HEADER_LEN {
            return Err(corrupt(format!(
                "{} bytes is shorter than the {HEADER_LEN}-byte header (truncated?)",
                bytes.len()
            )));
        }
        let mut r = Reader { bytes, pos: 0 };
        if r.take(8)? != MAGIC {
            return Err(corrupt(
                "bad magic: not a serialized VehicleBridge FMU state",
            ));
        }
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(corrupt(format!(
                "format version {version}, this FMU reads {FORMAT_VERSION}"
            )));
        }
        let stored_guid = r.take(GUID_LEN)?;
        if stored_guid != guid.as_bytes() {
            return Err(corrupt(format!(
                "written by an FMU with GUID {}, this FMU is {guid}",
                String::from_utf8_lossy(stored_guid).trim_end()
            )));
        }
        let len = r.u64()?;
        let checksum = r.u64()?;
        let payload = &bytes[HEADER_LEN..];
        if payload.len() as u64 != len {
            return Err(corrupt(format!(
                "payload is {} bytes, the header says {len} (truncated or padded)",
                payload.len()
            )));
        }
        if fnv1a_64(payload) != checksum {
            return Err(corrupt("checksum mismatch (the bytes were altered)"));
        }
        let mut r = Reader {
            bytes: payload,
            pos: 0,
        };
        let snap = r.snapshot(layout)?;
        if r.pos != payload.len() {
            return Err(corrupt("trailing bytes after the payload"));
        }
        Ok(snap)
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], ModelError> {
        let end = self.pos.checked_add(n).filter(|e| *e <= self.bytes.len());
        let end = end.ok_or_else(|| corrupt("payload ends early"))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], ModelError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn u8(&mut self) -> Result<u8, ModelError> {
        Ok(self.array::<1>()?[0])
    }

    fn u32(&mut self) -> Result<u32, ModelError> {
        self.array().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Result<u64, ModelError> {
        self.array().map(u64::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, ModelError> {
        self.array().map(f64::from_le_bytes)
    }

    fn value(&mut self) -> Result<Value, ModelError> {
        Ok(match self.u8()? {
            0 => Value::Real(self.f64()?),
            1 => Value::Integer(i32::from_le_bytes(self.array()?)),
            2 => Value::Boolean(self.u8()? != 0),
            3 => {
                let n = self.u32()? as usize;
                let s = std::str::from_utf8(self.take(n)?)
                    .map_err(|_| corrupt("string is not UTF-8"))?;
                Value::String(s.to_string())
            }
            4 => Value::Computed,
            t => return Err(corrupt(format!("unknown value tag {t}"))),
        })
    }

    fn snapshot(&mut self, layout: &Layout) -> Result<Snapshot, ModelError> {
        let code = self.u8()?;
        // A snapshot can only be taken in a phase the master can continue from: a forged one
        // claiming fatal (or, in format 1's numbering, startAndEnd or stepInProgress) would
        // leave an instance that cannot even be freed (regression_forged_state_phase).
        let phase = Phase::from_code(code)
            .filter(|p| *p != Phase::Fatal)
            .ok_or_else(|| corrupt(format!("unknown or impossible phase code {code}")))?;
        let (time, start_time, last_successful_time, a0_slope) =
            (self.f64()?, self.f64()?, self.f64()?, self.f64()?);
        let has_stop = self.u8()? != 0;
        let stop = self.f64()?;
        let n = self.u32()? as usize;
        if n > self.bytes.len() {
            return Err(corrupt("value count exceeds the payload"));
        }
        let values = (0..n)
            .map(|_| self.value())
            .collect::<Result<Vec<_>, _>>()?;
        let values = Values::from_vec_in(values, layout)
            .ok_or_else(|| corrupt("the values do not match the variable table"))?;
        let physics = match self.u8()? {
            0 => None,
            1 => {
                let len = usize::try_from(self.u64()?)
                    .map_err(|_| corrupt("physics length too large"))?;
                Some(State::decode(self.take(len)?)?)
            }
            f => return Err(corrupt(format!("bad physics flag {f}"))),
        };
        let mut a0_slopes = vec![a0_slope];
        let slots = layout.build.slot_count();
        if slots > 1 {
            let more = self.u32()? as usize;
            if more != slots - 1 {
                return Err(corrupt(format!(
                    "{more} further input slopes, this build has {} more slots",
                    slots - 1
                )));
            }
            for _ in 1..slots {
                a0_slopes.push(self.f64()?);
            }
        }
        Ok(Snapshot {
            phase,
            values,
            time,
            start_time,
            stop_time: has_stop.then_some(stop),
            last_successful_time,
            a0_slopes,
            physics,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap() -> Snapshot {
        Snapshot {
            phase: Phase::Stepping,
            values: Values::defaults(),
            time: 0.25,
            start_time: 0.0,
            stop_time: Some(5.5),
            last_successful_time: 0.25,
            a0_slopes: vec![-1.5],
            physics: None,
        }
    }

    const G: &str = "{01234567-89ab-cdef-0123-456789abcdef}";

    #[test]
    fn slot_build_states_round_trip_against_their_layout() {
        use super::super::build::Build;
        use super::super::layout::shared;
        let layout = &shared(Build::with_slots(2, 3, 2)).unwrap();
        let s = Snapshot {
            values: Values::for_layout(layout),
            a0_slopes: vec![-1.5, 2.5],
            ..snap()
        };
        let bytes = s.serialize(G);
        assert_eq!(Snapshot::deserialize_in(&bytes, G, layout).unwrap(), s);
        let msg = Snapshot::deserialize(&bytes, G).unwrap_err().to_string();
        assert!(msg.contains("variable table"), "{msg}");
        // Each slot's input slope is its own; a count that is not the build's is refused.
        let three = Snapshot {
            a0_slopes: vec![-1.5, 2.5, 0.5],
            ..s.clone()
        };
        let msg = Snapshot::deserialize_in(&three.serialize(G), G, layout)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("2 further input slopes, this build has 1 more"),
            "{msg}"
        );
    }

    #[test]
    fn round_trip() {
        let s = snap();
        assert_eq!(Snapshot::deserialize(&s.serialize(G), G).unwrap(), s);
    }

    #[test]
    fn every_truncation_and_bit_flip_is_rejected() {
        let bytes = snap().serialize(G);
        for n in 0..bytes.len() {
            assert!(
                Snapshot::deserialize(&bytes[..n], G).is_err(),
                "truncated to {n}"
            );
        }
        for i in 0..bytes.len() {
            let mut b = bytes.clone();
            b[i] ^= 0x10;
            assert!(Snapshot::deserialize(&b, G).is_err(), "flip at {i}");
        }
        let other = "{11111111-89ab-cdef-0123-456789abcdef}";
        let msg = Snapshot::deserialize(&bytes, other)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("GUID"), "{msg}");
    }
}
