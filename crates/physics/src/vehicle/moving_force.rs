//! Moving forces (traffic contract `moving_force`): constant vertical axle loads P_j at
//! distances d_j behind the first axle, with no inertia, as the load models of the codes
//! (EN 1991-2's HSLM trains, Fryba's moving force). An optional mass m is the inertia of
//! braking: each axle gets the share `m_j = m·P_j / ΣP`, so a0 puts `Rx_j = −m_j·a0` into the
//! road along X.
//!
//! Each axle is a massless point tied to the road by its two contact springs alone: the
//! step's solve gives it the road's displacement plus the springs' static deflections, so the
//! vertical contact force is exactly P_j and the longitudinal one exactly −m_j·a0, from the
//! step a0 changes on, wherever the axle is (deck or ground). The braking share is a load on
//! the axle's longitudinal DOF (`−m_j·a0`), not a mass: a mass on the undamped contact spring
//! would ring at √(Kx/m_j) (hundreds of Hz) with the amplitude of the braking force after
//! every change of a0 (tests/moving_force_braking_load.rs). The contact stiffnesses are those
//! of the paper's wheels ([`CONTACT_STIFFNESS`]); with no mass they do not change the forces.
use super::builder::{VehicleBuilder, VehicleModel};
use crate::error::check::{non_negative, out_of_range};
use crate::error::{Param, PhysicsError};

/// The kind's name.
pub const NAME: &str = "moving_force";

/// Most axles of one moving-force vehicle: a 740 m freight train of 4-axle wagons has about
/// 180, a 1.5 km one 400. The vehicle's matrices are dense (2 DOFs per axle), and their
/// factorizations at assembly grow as the cube: 500 axles assemble in 0.6 s, 1000 took 15 s
/// (`--profile ci`, docs/vehicles.md).
pub const MAX_AXLES: usize = 500;

/// Contact stiffness of each axle, vertical and longitudinal (N/m): the paper's wheels'.
pub const CONTACT_STIFFNESS: f64 = 3.85e10;

/// One axle: its load and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleLoad {
    /// Vertical load P (N, downward positive, ≥ 0).
    pub p: f64,
    /// Distance behind the first axle d (m); 0 for the first, increasing with the axle.
    pub d: f64,
}

/// The parameters of a moving-force vehicle (the contract's `vehicle[k].axles`,
/// `vehicle[k].axle[j].P`, `vehicle[k].axle[j].d`, `vehicle[k].mass`).
#[derive(Debug, Clone, PartialEq)]
pub struct MovingForceParams {
    /// The axles, first (front) first.
    pub axles: Vec<AxleLoad>,
    /// The mass whose inertia −mass·a0 goes into the deck along X (kg, ≥ 0; default 0).
    pub mass: f64,
}

/// The default axle load (N): EN 1991-2, 6.3.2, Load Model 71's characteristic axle load
/// Qvk = 250 kN.
pub const DEFAULT_AXLE_LOAD: f64 = 250e3;

impl Default for MovingForceParams {
    /// One axle of [`DEFAULT_AXLE_LOAD`], no mass.
    fn default() -> Self {
        Self::single(DEFAULT_AXLE_LOAD)
    }
}

/// `axle[j].P` or `axle[j].d` (j from 1) as (j − 1, field).
fn axle_field(name: &str) -> Option<(usize, &str)> {
    let rest = name.strip_prefix("axle[")?;
    let (j, field) = rest.split_once("].")?;
    let j: usize = j.parse().ok()?;
    (j >= 1 && (field == "P" || field == "d")).then_some((j - 1, field))
}

impl MovingForceParams {
    /// The parameter `name`: `mass`, `axles` (the count), `axle[j].P`, `axle[j].d`.
    pub fn param(&self, name: &str) -> Option<f64> {
        match name {
            "mass" => Some(self.mass),
            "axles" => Some(self.axles.len() as f64),
            _ => {
                let (j, field) = axle_field(name)?;
                let axle = self.axles.get(j)?;
                Some(if field == "P" { axle.p } else { axle.d })
            }
        }
    }

    /// Sets the parameter `name` (see [`MovingForceParams::param`]); `axles = n` keeps the
    /// first n axles and adds new ones of [`DEFAULT_AXLE_LOAD`] at the last axle's d. False
    /// for an unknown name, an axle beyond the count, or a count that is not a whole number in
    /// 1 ..= [`MAX_AXLES`].
    pub fn set_param(&mut self, name: &str, value: f64) -> bool {
        match name {
            "mass" => self.mass = value,
            "axles" => {
                let whole = value.fract() == 0.0 && (1.0..=MAX_AXLES as f64).contains(&value);
                if !whole {
                    return false;
                }
                let last = self.axles.last().map_or(0.0, |a| a.d);
                self.axles.resize(
                    value as usize,
                    AxleLoad {
                        p: DEFAULT_AXLE_LOAD,
                        d: last,
                    },
                );
            }
            _ => match axle_field(name) {
                Some((j, field)) if j < self.axles.len() => {
                    let axle = &mut self.axles[j];
                    if field == "P" {
                        axle.p = value
                    } else {
                        axle.d = value
                    }
                }
                _ => return false,
            },
        }
        true
    }

    /// `mass`, `axles`, then `axle[j].P` and `axle[j].d` for each axle.
    pub fn param_names(&self) -> Vec<String> {
        let mut names = vec!["mass".to_string(), "axles".to_string()];
        for j in 1..=self.axles.len() {
            names.push(format!("axle[{j}].P"));
            names.push(format!("axle[{j}].d"));
        }
        names
    }

    /// One axle of load `p` (N) and no mass.
    pub fn single(p: f64) -> Self {
        MovingForceParams {
            axles: vec![AxleLoad { p, d: 0.0 }],
            mass: 0.0,
        }
    }

    /// Axles of loads `p` at distances `d` behind the first (pairs), no mass.
    pub fn from_axles(axles: &[(f64, f64)]) -> Self {
        MovingForceParams {
            axles: axles.iter().map(|&(p, d)| AxleLoad { p, d }).collect(),
            mass: 0.0,
        }
    }

    /// Sum of the axle loads ΣP (N).
    pub fn total_load(&self) -> f64 {
        self.axles.iter().map(|a| a.p).sum()
    }

    /// 1 ..= [`MAX_AXLES`] axles; P in [0, 1e15]; d_1 = 0 and d_j ≥ d_(j−1), each finite
    /// and ≤ 1e4 m; mass in [0, 1e15]; a mass needs ΣP > 0 to share it.
    pub fn validate(&self, index: usize) -> Result<(), PhysicsError> {
        let param = |field| Param::Vehicle { index, field };
        let n = self.axles.len();
        if !(1..=MAX_AXLES).contains(&n) {
            return Err(out_of_range(param("axles"), n as f64, ">= 1 and <= 500"));
        }
        let mut previous = 0.0;
        for (j, axle) in self.axles.iter().enumerate() {
            let axle_param = |field| Param::Axle {
                index,
                axle: j,
                field,
            };
            non_negative(axle_param("P"), axle.p)?;
            if j == 0 && axle.d != 0.0 {
                return Err(out_of_range(
                    axle_param("d"),
                    axle.d,
                    "0 for the first axle",
                ));
            }
            if !(axle.d.is_finite() && axle.d >= previous && axle.d <= 1e4) {
                return Err(out_of_range(
                    axle_param("d"),
                    axle.d,
                    ">= the previous axle's d and <= 1e4 m",
                ));
            }
            previous = axle.d;
        }
        non_negative(param("mass"), self.mass)?;
        if self.mass > 0.0 && self.total_load() <= 0.0 {
            return Err(out_of_range(
                param("mass"),
                self.mass,
                "0 when every axle load P is 0 (the mass is shared in proportion to P)",
            ));
        }
        Ok(())
    }

    /// One massless point per axle (DOFs `axle[j].u`, `axle[j].w`) with its moving wheel, its
    /// load P_j and its braking share m_j of the mass.
    pub fn assemble(&self) -> VehicleModel {
        let total = self.total_load();
        let mut b = VehicleBuilder::new();
        for (j, axle) in self.axles.iter().enumerate() {
            let share = if self.mass > 0.0 {
                self.mass * axle.p / total
            } else {
                0.0
            };
            let (u, w) = (format!("axle[{}].u", j + 1), format!("axle[{}].w", j + 1));
            let node = b.point(0.0, [&u, &w]);
            b.braking_mass(node, share);
            b.moving_wheel(node, axle.d, CONTACT_STIFFNESS, CONTACT_STIFFNESS);
            b.wheel_load(axle.p);
        }
        b.build(NAME)
    }
}
