//! The paper's validation cases (section 5, as fixed by the contract): bridge, vehicle speed
//! and the a0 schedule, run from t = 0 (front wheel at x = 0) until the rear axle has left the
//! deck, plus 0.5 s.
use vbi_physics::config::{BridgeConfig, SimulationConfig};
use vbi_physics::coupled::Simulation;

/// One of the five validation cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperCase {
    /// Example 1 (one 40 m span, 10 m piers), v0 = 30, a0 = +5 until v = 40 (t = 2 s).
    Ex1Case1,
    /// Example 1, v0 = 30, a0 = +2 until v = 40 (t = 5 s).
    Ex1Case2,
    /// Example 2 (three 40 m spans, 15 m piers), v0 = 30, a0 = +5 until v = 45 (t = 3 s).
    Ex2Case1,
    /// Example 2, v0 = 30, a0 = +2 until v = 45 (t = 7.5 s).
    Ex2Case2,
    /// Example 2, v0 = 40, a0 = −5 until v = 30 (t = 2 s).
    Ex2Case3,
}

/// The names of the vehicle channels returned by [`channels`], in order (FMU names).
pub const CHANNELS: [&str; 13] = [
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
];

impl PaperCase {
    /// All five cases.
    pub const ALL: [PaperCase; 5] = [
        PaperCase::Ex1Case1,
        PaperCase::Ex1Case2,
        PaperCase::Ex2Case1,
        PaperCase::Ex2Case2,
        PaperCase::Ex2Case3,
    ];

    /// Parses `ex1-1` … `ex2-3`.
    pub fn from_name(name: &str) -> Option<PaperCase> {
        PaperCase::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The short name, `ex1-1` … `ex2-3`.
    pub fn name(self) -> &'static str {
        match self {
            PaperCase::Ex1Case1 => "ex1-1",
            PaperCase::Ex1Case2 => "ex1-2",
            PaperCase::Ex2Case1 => "ex2-1",
            PaperCase::Ex2Case2 => "ex2-2",
            PaperCase::Ex2Case3 => "ex2-3",
        }
    }

    /// (v0, a0, time at which a0 drops to 0).
    pub fn schedule(self) -> (f64, f64, f64) {
        match self {
            PaperCase::Ex1Case1 => (30.0, 5.0, 2.0),
            PaperCase::Ex1Case2 => (30.0, 2.0, 5.0),
            PaperCase::Ex2Case1 => (30.0, 5.0, 3.0),
            PaperCase::Ex2Case2 => (30.0, 2.0, 7.5),
            PaperCase::Ex2Case3 => (40.0, -5.0, 2.0),
        }
    }

    /// The bridge of the case.
    pub fn bridge(self) -> BridgeConfig {
        match self {
            PaperCase::Ex1Case1 | PaperCase::Ex1Case2 => BridgeConfig::paper_example1(),
            _ => BridgeConfig::paper_example2(),
        }
    }

    /// The FE-scheme configuration (6 elements per span, dt = 1e-3 s).
    pub fn config(self) -> SimulationConfig {
        let mut c = SimulationConfig::paper_example2();
        c.bridge = self.bridge();
        c.vehicles[0].v0 = self.schedule().0;
        c
    }

    /// a0 at time t (m/s²): the case's value before the switch time, 0 after. Times within
    /// 1e-9 s of the switch count as after it, so that a step grid that lands on it switches
    /// there.
    pub fn acceleration_at(self, t: f64) -> f64 {
        let (_, a0, t_switch) = self.schedule();
        if t < t_switch - 1e-9 {
            a0
        } else {
            0.0
        }
    }

    /// The time at which the rear axle leaves the deck plus 0.5 s.
    pub fn end_time(self) -> f64 {
        let (v0, a0, t_switch) = self.schedule();
        let cfg = self.config();
        let distance = cfg.bridge.deck_length() + cfg.vehicles[0].length() - cfg.vehicles[0].x0;
        let x_switch = v0 * t_switch + 0.5 * a0 * t_switch * t_switch;
        let t_leave = if x_switch >= distance {
            // v0 t + a0 t²/2 = distance during the acceleration phase.
            (-v0 + (v0 * v0 + 2.0 * a0 * distance).sqrt()) / a0
        } else {
            t_switch + (distance - x_switch) / (v0 + a0 * t_switch)
        };
        t_leave + 0.5
    }

    /// Deck sensor positions (m) used for this case: the contract's defaults for example 2,
    /// the midspan and the quarter points for example 1's single span.
    pub fn sensors(self) -> Vec<f64> {
        match self {
            PaperCase::Ex1Case1 | PaperCase::Ex1Case2 => vec![20.0, 10.0, 30.0, 40.0],
            _ => vec![20.0, 60.0, 100.0, 120.0],
        }
    }
}

/// The contract's vehicle outputs ([`CHANNELS`] order), then `w`, `u` of each deck sensor.
pub fn channels(sim: &Simulation, sensors: &[f64]) -> Vec<f64> {
    let v = sim.vehicle(0).two_axle();
    let mut out = vec![
        v.motion.d, v.motion.v, v.v3.d, v.phi.d, v.v1.d, v.v2.d, v.u3.d, v.u1.d, v.u2.d, v.r1,
        v.r2, v.r1x, v.r2x,
    ];
    for &x in sensors {
        let deck = sim.deck(x);
        out.push(deck.w.d);
        out.push(deck.u.d);
    }
    out
}
