//! All time-stepping state in one plain `Clone` struct: a snapshot is a clone, a restore is an
//! assignment. [`State::encode`] and [`State::decode`] give the raw, little-endian payload that
//! the FMI layer wraps with its header and checksum.
use super::error::PhysicsError;
use super::kinematics::AveragedMotion;

/// Displacements, velocities and accelerations of a set of DOFs.
#[derive(Debug, PartialEq, Default)]
pub struct Dofs {
    /// Displacements (m or rad), one per DOF.
    pub d: Vec<f64>,
    /// Velocities (m/s or rad/s), one per DOF.
    pub v: Vec<f64>,
    /// Accelerations (m/s² or rad/s²), one per DOF.
    pub a: Vec<f64>,
}

impl Dofs {
    /// `n` DOFs at rest.
    pub fn zeros(n: usize) -> Dofs {
        Dofs {
            d: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.d.len()
    }

    /// True when there are no DOFs.
    pub fn is_empty(&self) -> bool {
        self.d.is_empty()
    }
}

/// The state of one contact spring (one direction of one wheel).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactState {
    /// Whether the wheel stood on the deck at the last step (else on rigid ground).
    pub on_deck: bool,
    /// Reference offset taken up at deck-end crossings (m), keeping the force continuous.
    pub offset: f64,
    /// The contact force: vertical compression R (N, static load included) or the
    /// longitudinal force on the road Rx (N, +X).
    pub force: f64,
}

/// The state of one vehicle.
#[derive(Debug, PartialEq, Default)]
pub struct VehicleState {
    /// The averaged motion (front-axle position, speed, effective acceleration).
    pub motion: AveragedMotion,
    /// The vehicle DOFs, from the static equilibrium, longitudinal ones relative.
    pub dofs: Dofs,
}

/// The whole time-stepping state of a simulation.
#[derive(Debug, PartialEq, Default)]
pub struct State {
    /// Simulation time (s).
    pub time: f64,
    /// Number of Newmark steps taken.
    pub steps: u64,
    /// The bridge's free DOFs.
    pub bridge: Dofs,
    /// The vehicles.
    pub vehicles: Vec<VehicleState>,
    /// The contacts: per vehicle, per wheel, vertical then longitudinal.
    pub contacts: Vec<ContactState>,
}

// Clone by hand so that `clone_from` reuses the vectors' buffers field by field (the derived
// one would allocate a fresh copy): restoring a snapshot into a running simulation, or taking
// one into an existing FMU state, then allocates nothing.
impl Clone for Dofs {
    fn clone(&self) -> Self {
        Dofs {
            d: self.d.clone(),
            v: self.v.clone(),
            a: self.a.clone(),
        }
    }
    fn clone_from(&mut self, source: &Self) {
        self.d.clone_from(&source.d);
        self.v.clone_from(&source.v);
        self.a.clone_from(&source.a);
    }
}

impl Clone for VehicleState {
    fn clone(&self) -> Self {
        VehicleState {
            motion: self.motion,
            dofs: self.dofs.clone(),
        }
    }
    fn clone_from(&mut self, source: &Self) {
        self.motion = source.motion;
        self.dofs.clone_from(&source.dofs);
    }
}

impl Clone for State {
    fn clone(&self) -> Self {
        State {
            time: self.time,
            steps: self.steps,
            bridge: self.bridge.clone(),
            vehicles: self.vehicles.clone(),
            contacts: self.contacts.clone(),
        }
    }
    fn clone_from(&mut self, source: &Self) {
        self.time = source.time;
        self.steps = source.steps;
        self.bridge.clone_from(&source.bridge);
        self.vehicles.clone_from(&source.vehicles);
        self.contacts.clone_from(&source.contacts);
    }
}

const PAYLOAD_TAG: u32 = 0x5642_4931; // "VBI1"

impl State {
    /// Appends the state as a little-endian payload: sizes first, then every number.
    pub fn encode(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.u32(PAYLOAD_TAG);
        w.f64(self.time);
        w.u64(self.steps);
        w.dofs(&self.bridge);
        w.u64(self.vehicles.len() as u64);
        for v in &self.vehicles {
            w.f64(v.motion.x);
            w.f64(v.motion.v);
            w.f64(v.motion.a);
            w.dofs(&v.dofs);
        }
        w.u64(self.contacts.len() as u64);
        for c in &self.contacts {
            w.u64(c.on_deck as u64);
            w.f64(c.offset);
            w.f64(c.force);
        }
    }

    /// Reads a payload written by [`State::encode`]; rejects truncated, oversized or
    /// inconsistent bytes.
    pub fn decode(bytes: &[u8]) -> Result<State, PhysicsError> {
        let mut r = Reader { bytes, pos: 0 };
        if r.u32()? != PAYLOAD_TAG {
            return Err(corrupt("payload tag is not a vehicle-bridge state"));
        }
        let time = r.f64()?;
        let steps = r.u64()?;
        let bridge = r.dofs()?;
        let n_vehicles = r.len(24)?;
        let mut vehicles = Vec::with_capacity(n_vehicles);
        for _ in 0..n_vehicles {
            let motion = AveragedMotion {
                x: r.f64()?,
                v: r.f64()?,
                a: r.f64()?,
            };
            vehicles.push(VehicleState {
                motion,
                dofs: r.dofs()?,
            });
        }
        let n_contacts = r.len(24)?;
        let mut contacts = Vec::with_capacity(n_contacts);
        for _ in 0..n_contacts {
            let on_deck = match r.u64()? {
                0 => false,
                1 => true,
                other => return Err(corrupt(&format!("contact flag {other} is not 0 or 1"))),
            };
            contacts.push(ContactState {
                on_deck,
                offset: r.f64()?,
                force: r.f64()?,
            });
        }
        if r.pos != bytes.len() {
            return Err(corrupt(&format!("{} trailing bytes", bytes.len() - r.pos)));
        }
        Ok(State {
            time,
            steps,
            bridge,
            vehicles,
            contacts,
        })
    }

    /// True when every number in the state is finite.
    pub fn is_finite(&self) -> bool {
        let dofs_ok = |d: &Dofs| d.d.iter().chain(&d.v).chain(&d.a).all(|x| x.is_finite());
        self.time.is_finite()
            && dofs_ok(&self.bridge)
            && self
                .vehicles
                .iter()
                .all(|v| dofs_ok(&v.dofs) && v.motion.x.is_finite() && v.motion.v.is_finite())
            && self
                .contacts
                .iter()
                .all(|c| c.force.is_finite() && c.offset.is_finite())
    }
}

fn corrupt(reason: &str) -> PhysicsError {
    PhysicsError::CorruptState {
        reason: reason.to_string(),
    }
}

struct Writer<'a>(&'a mut Vec<u8>);

impl Writer<'_> {
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn dofs(&mut self, d: &Dofs) {
        self.u64(d.len() as u64);
        for x in d.d.iter().chain(&d.v).chain(&d.a) {
            self.f64(*x);
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], PhysicsError> {
        let end = self.pos.checked_add(N).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| corrupt(&format!("truncated at byte {}", self.pos)))?;
        let mut out = [0u8; N];
        out.copy_from_slice(&self.bytes[self.pos..end]);
        self.pos = end;
        Ok(out)
    }
    fn u32(&mut self) -> Result<u32, PhysicsError> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64, PhysicsError> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn f64(&mut self) -> Result<f64, PhysicsError> {
        Ok(f64::from_le_bytes(self.take()?))
    }
    /// A count whose items take at least `item_bytes` each: bounded by the bytes left.
    fn len(&mut self, item_bytes: usize) -> Result<usize, PhysicsError> {
        let n = self.u64()?;
        let left = (self.bytes.len() - self.pos) as u64;
        if n.saturating_mul(item_bytes as u64) > left {
            return Err(corrupt(&format!("count {n} exceeds the {left} bytes left")));
        }
        Ok(n as usize)
    }
    fn dofs(&mut self) -> Result<Dofs, PhysicsError> {
        let n = self.len(24)?;
        let mut read = |n: usize| (0..n).map(|_| self.f64()).collect::<Result<Vec<f64>, _>>();
        let d = read(n)?;
        let v = read(n)?;
        let a = read(n)?;
        Ok(Dofs { d, v, a })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> State {
        State {
            time: 1.25,
            steps: 1250,
            bridge: Dofs {
                d: vec![1.0, -2.0],
                v: vec![0.5, f64::MIN_POSITIVE],
                a: vec![3.0, -0.0],
            },
            vehicles: vec![VehicleState {
                motion: AveragedMotion {
                    x: 40.0,
                    v: 35.0,
                    a: -5.0,
                },
                dofs: Dofs::zeros(7),
            }],
            contacts: vec![
                ContactState {
                    on_deck: true,
                    offset: 1e-3,
                    force: 98100.0
                };
                4
            ],
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let s = sample();
        let mut bytes = Vec::new();
        s.encode(&mut bytes);
        assert_eq!(State::decode(&bytes).unwrap(), s);
    }

    #[test]
    fn truncated_and_padded_payloads_are_rejected() {
        let mut bytes = Vec::new();
        sample().encode(&mut bytes);
        for cut in [0, 3, 4, 20, bytes.len() - 1] {
            assert!(State::decode(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        bytes.push(0);
        assert!(State::decode(&bytes).is_err());
    }
}
