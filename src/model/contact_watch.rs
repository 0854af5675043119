//! The FMU's warning about vertical contact forces the penalty contact cannot stand for.
//!
//! The contact springs hold every wheel to the road: they pull as readily as they push, and
//! nothing limits their force. A rough road can then give a tensile contact force (the wheel
//! would have left the road) or one far beyond any tyre's (docs/model.md, "What the penalty
//! contact can and cannot represent"). The forces are judged as the tools show them, averaged
//! over [`WINDOW`]: the raw values also carry the wheels' ~1 kHz ringing after the deck-end
//! crossings, which goes briefly tensile even on the paper's smooth road (contact.R2 of
//! example 2, case 3: -5.8 kN for about a millisecond at t = 0.359 s) without meaning
//! anything for the deck. After each step the average over the last [`WINDOW`] (or the step,
//! if longer; from the first [`WINDOW`] of the run on) comes from the simulation's contact impulses; the first time a wheel's goes
//! below 0 or above [`STATIC_MULTIPLE`] times its static load, a warning names the time, the
//! output and the value. The raw force of every substep is judged too, by its distance from
//! the static load: farther than [`STATIC_MULTIPLE`] times the static load (a dynamic
//! increment no tyre or wheel carries, and a pull that no wheel exerts) is warned about
//! whatever the average; the crossing ringing of the paper's cases stays within 1.5 times
//! (example 2, case 3: -46 .. 216 kN around 98.1 kN), a rough road goes far beyond
//! (`road.Gd = 1e-6`: -16.2 .. 16.3 MN). Each wheel warns once per kind of excess per
//! simulation, so a master's log stays readable.
use super::layout::Layout;
use vbi_physics::coupled::ForceExtremes;
use vbi_physics::vehicle::Direction;
use vbi_physics::Simulation;

/// The multiple of its static load above which a wheel's vertical force is not a tyre's: the
/// dynamic load of a road vehicle's or a railway wheel stays well below 3 times the static
/// (the same rule as `vbi`'s warning).
pub const STATIC_MULTIPLE: f64 = 3.0;

/// The averaging window of the judged force (s): the 20 ms of the tools' plots and peaks.
pub const WINDOW: f64 = 0.02;

/// Readings kept per window: one at least every `WINDOW / SLOTS`, so that the window averaged
/// over is between `WINDOW` and `WINDOW · (1 + 1 / SLOTS)` long.
const SLOTS: usize = 20;

/// Which warnings each vertical contact has given, and the outputs that name them.
#[derive(Debug, Clone, Default)]
pub struct ContactWatch {
    /// Per contact: bit 0 tensile average warned, bit 1 overload average warned, bit 2 raw
    /// excursion warned.
    warned: Vec<u8>,
    /// Per contact: the output of its force (`contact.R1`, `vehicle[2].axle[3].R`); empty
    /// for the longitudinal contacts.
    names: Vec<String>,
    /// Recent readings, oldest first: the time and every contact's impulse, `SLOTS + 1` of
    /// them in a ring (`head` the oldest), allocated once.
    times: Vec<f64>,
    impulses: Vec<Vec<f64>>,
    head: usize,
    len: usize,
}

impl ContactWatch {
    /// A watch for `sim`'s contacts, none warned yet; `vehicle_of[k]` is the simulation's
    /// vehicle of slot k (`None`: an empty slot).
    pub fn new(sim: &Simulation, layout: &Layout, vehicle_of: &[Option<usize>]) -> ContactWatch {
        let names = sim
            .contacts()
            .iter()
            .enumerate()
            .map(|(c, spec)| {
                if spec.direction != Direction::Vertical {
                    return String::new();
                }
                let wheel = (c - sim.vehicles()[spec.vehicle].first_contact) / 2 + 1;
                match layout.build.slots {
                    None => format!("contact.R{wheel}"),
                    Some(_) => {
                        let slot = vehicle_of.iter().position(|v| *v == Some(spec.vehicle));
                        format!("vehicle[{}].axle[{wheel}].R", slot.map_or(0, |s| s + 1))
                    }
                }
            })
            .collect();
        let n = sim.contacts().len();
        let mut watch = ContactWatch {
            warned: vec![0; n],
            names,
            times: vec![0.0; SLOTS + 1],
            impulses: vec![vec![0.0; n]; SLOTS + 1],
            head: 0,
            len: 0,
        };
        watch.restart(sim);
        watch
    }

    /// Starts the averaging afresh from `sim`'s present time (after a restore or a reset; the
    /// warnings given stay given).
    pub fn restart(&mut self, sim: &Simulation) {
        self.head = 0;
        self.len = 0;
        self.push(sim);
    }

    fn push(&mut self, sim: &Simulation) {
        let slot = (self.head + self.len) % self.times.len();
        self.times[slot] = sim.time();
        self.impulses[slot].copy_from_slice(sim.contact_impulses());
        if self.len == self.times.len() {
            self.head = (self.head + 1) % self.times.len();
        } else {
            self.len += 1;
        }
    }

    /// The warnings of the step just taken by `sim`.
    pub fn check(&mut self, sim: &mut Simulation) -> Vec<String> {
        let mut out = Vec::new();
        if self.len == 0 || self.names.len() != sim.contacts().len() {
            return out;
        }
        let ring = self.times.len();
        let newest = (self.head + self.len - 1) % ring;
        let now = sim.time();
        // The newest reading at least WINDOW old, else the oldest kept.
        let from = (0..self.len)
            .rev()
            .map(|i| (self.head + i) % ring)
            .find(|&i| self.times[i] <= now - WINDOW)
            .unwrap_or(self.head);
        let span = now - self.times[from];
        // Judged over a whole window only (the first WINDOW of a run is judged at its end).
        if span >= WINDOW * (1.0 - 1e-9) {
            let at = now;
            for (c, spec) in sim.contacts().iter().enumerate() {
                if spec.direction != Direction::Vertical {
                    continue;
                }
                let mean = (sim.contact_impulses()[c] - self.impulses[from][c]) / span;
                self.judge(c, spec.static_force, mean, at, span, &mut out);
            }
        }
        for (c, (spec, e)) in sim
            .contacts()
            .iter()
            .zip(sim.contact_extremes())
            .enumerate()
        {
            if spec.direction == Direction::Vertical {
                self.judge_raw(c, spec.static_force, e, &mut out);
            }
        }
        sim.clear_contact_extremes();
        if now - self.times[newest] >= WINDOW / SLOTS as f64 {
            self.push(sim);
        }
        out
    }

    fn judge_raw(&mut self, c: usize, load: f64, e: &ForceExtremes, out: &mut Vec<String>) {
        if load <= 0.0 || self.warned[c] & 4 != 0 {
            return;
        }
        let (force, at) = if load - e.min > e.max - load {
            (e.min, e.at_min)
        } else {
            (e.max, e.at_max)
        };
        let away = (force - load).abs() / load;
        if away > STATIC_MULTIPLE {
            self.warned[c] |= 4;
            out.push(format!(
                "t = {at:.4} s: {} = {:.4} kN in a substep, {away:.1} times its static {:.4} kN \
                 away from it (more than {STATIC_MULTIPLE}): the wheel rings on the stiff \
                 penalty contact (about 1 kHz) with forces no tyre or wheel carries or pulls; \
                 results from here on are not physical",
                self.names[c],
                force / 1e3,
                load / 1e3
            ));
        }
    }

    fn judge(&mut self, c: usize, load: f64, mean: f64, at: f64, span: f64, out: &mut Vec<String>) {
        let name = &self.names[c];
        let window = span * 1e3;
        let static_kn = load / 1e3;
        if mean < 0.0 && self.warned[c] & 1 == 0 {
            self.warned[c] |= 1;
            out.push(format!(
                "t = {at:.4} s: {name} averaged over the last {window:.3} ms is {:.4} kN, \
                 tensile (static {static_kn:.4} kN): the penalty contact holds the wheel to the \
                 road, a real wheel would have left it; results from here on are not physical",
                mean / 1e3
            ));
        }
        if load > 0.0 && mean > STATIC_MULTIPLE * load && self.warned[c] & 2 == 0 {
            self.warned[c] |= 2;
            out.push(format!(
                "t = {at:.4} s: {name} averaged over the last {window:.3} ms is {:.4} kN, {:.1} \
                 times its static {static_kn:.4} kN (more than {STATIC_MULTIPLE}): beyond what a \
                 tyre or wheel carries, which the penalty contact does not limit; results from \
                 here on are not physical",
                mean / 1e3,
                mean / load
            ));
        }
    }
}
