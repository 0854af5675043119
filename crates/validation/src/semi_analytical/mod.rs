//! The paper's semi-theoretical scheme (Ju & Lin 2007, sections 2–3): an independent check of
//! the finite-element scheme. The 7-DOF vehicle of Eq. 14 and the FE bridge are integrated
//! separately by Newmark and coupled through the contact forces by a fixed-point iteration.
//!
//! # Equations
//!
//! The vehicle is written literally in the paper's frame (z down, pitch φ positive front-down,
//! DOF order φ, v3, v1, v2, u3, u1, u2; see [`vehicle`]):
//!
//! ```text
//! [M]{q̈} + [C]{q̇} + [K]{q} = {P̄_F}                                          (Eqs. 14, 19)
//! P̄_F = {0, 0, P1 + P31 − R1, P2 + P32 − R2, −m3·a0, −R1x − m1·a0, −R2x − m2·a0} (Eq. 20)
//! R_i  = P_i + P_3i + K_i ·[v_i − ε_i·v(x_i, t) − r_i(x_i)]                  (Eq. 13)
//! R_ix =              K_ix·[u_i − ε_i·u(x_i, t)]                              (Eq. 12)
//! ```
//!
//! with q measured from the static equilibrium on rigid ground (hence the pre-compression
//! `P_i + P_3i = (m_i + m3·D_j/D)·g` in R_i), the longitudinal DOFs relative to the averaged
//! motion (Eqs. 16–18), contact points `x1 = x(t)`, `x2 = x(t) − D` and `ε_i` = 1 for
//! `0 ≤ x_i ≤ L`, 0 on rigid ground. The bridge is the contract's FE frame (Z up): the deck
//! deflection and the road elevation enter Eq. 13 as `v = −w` and `r_i = −r_up`. Wheel i
//! loads the deck with `−R_i` along Z and `+R_ix` along X at x_i, through the Hermite and
//! linear shape functions of the element under it (Eq. 25); see [`bridge`] and [`contact`].
//!
//! # Eqs. 21–22 are not applied
//!
//! The paper adds `R̄_1x = R_1x − m1·a0 − m3·a0·D2/D` (and likewise for wheel 2) to the deck.
//! That would be right if R_ix were only the elastic force of the *relative* motion in a
//! vehicle that did not itself carry the inertia loads. Here it does: Eq. 20 puts `−m·a0` on
//! every longitudinal DOF, and the only way those loads leave the vehicle is through the contact
//! springs, so in a steady acceleration `R1x + R2x = −(m1 + m2 + m3)·a0` already (tested). The
//! spring force R_ix *is* R̄_ix; adding Eqs. 21–22's terms on top would count the inertia twice.
//! (In steady state the body's share splits between the axles as kx1 : kx2, which is the
//! paper's D2/D : D1/D only for its symmetric vehicle.) The contract says the same: "the contact
//! springs carry the whole longitudinal force into the deck".
//!
//! # Time stepping (section 2, steps 1–5)
//!
//! Per step of length dt: the averaged motion advances exactly with a0 held over the step
//! ([`AveragedMotion`]); the contact forces are predicted from the last step; then repeatedly
//! the vehicle (7×7 Newmark, effective matrix factorized once) and the bridge (sparse Newmark,
//! effective matrix factorized once, no contact stiffness in it) are solved under those forces
//! and the forces recomputed from the new displacements, until Eq. 15,
//! `Eps = Σ|R_n − R_{n−1}| / Σ|R_n|` over R1, R2, R1x, R2x, is at most the tolerance. The
//! accepted state is the last solve; the stored forces are the ones recomputed from it.
//!
//! The iteration is explicit in the contact springs: one sweep changes a wheel force by about
//! `K·dt²/(4m)` times its change in the previous sweep (the wheel's Newmark compliance
//! `dt²/(4m)`, plus the deck's), so it converges only for `dt < 2·√(m/K)` ≈ 3.2e-4 s with the
//! paper's wheels (m = 1e3 kg, K = 3.85e10 N/m), and less with the deck's compliance added.
//!
//! Two choices the paper does not spell out:
//! - when a0 changes at a step start, the relative accelerations of the longitudinal DOFs
//!   jump by −Δa0 (the absolute ones are continuous); the Newmark step starts from the jumped
//!   values, which keeps a piecewise-constant a0 second-order accurate;
//! - `contact_continuous` (the contract's `contact.continuous`, default true): at a deck-end
//!   crossing each spring's reference offset takes up the jump of the road displacement at
//!   the crossing time (a Taylor expansion of the bridge state from the step start); false is
//!   the paper's literal switching;
//! - a wheel crossing a deck end θ·dt into a step steps the deck load by ΔF; the bridge's
//!   start acceleration then jumps by `(1 − 2θ)·M⁻¹·Nᵀ·ΔF`, which makes the trapezoidal
//!   impulse `(1 − θ)·dt·ΔF` exact (otherwise `dt/2·ΔF`, a first-order error in dt); at t = 0
//!   a wheel already on the deck gives the consistent start `M·a = Nᵀ·F`.
//!
//! # Outputs
//!
//! [`SemiAnalytical::vehicle`] and [`SemiAnalytical::deck`] report in the contract's frame
//! (Z up, pitch nose-up, longitudinal relative to the averaged motion).
pub mod bridge;
pub mod contact;
pub mod vehicle;

use bridge::BridgeIntegrator;
use contact::{ContactForces, ContactSprings, Crossing, RoadDisplacement, WheelSupport};
use vbi_physics::config::{BridgeConfig, SimulationConfig};
use vbi_physics::error::{Param, PhysicsError};
use vbi_physics::kinematics::AveragedMotion;
use vbi_physics::mesh::Mesh;
use vbi_physics::newmark::NewmarkParams;
use vbi_physics::outputs::{DeckResponse, Kin};
use vbi_physics::roughness::RoadProfile;
use vbi_physics::{TwoAxleParams, TwoAxleResponse, VehicleConfig, VehicleKind};
use vehicle::{Vec7, VehicleIntegrator};

/// Everything the semi-theoretical scheme needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SemiAnalyticalConfig {
    /// The bridge (the paper uses 20 elements per span for this scheme).
    pub bridge: BridgeConfig,
    /// The two-axle vehicle.
    pub vehicle: TwoAxleParams,
    /// Initial front-axle position x0 (m).
    pub x0: f64,
    /// Initial speed v0 (m/s).
    pub v0: f64,
    /// Newmark constants, for the vehicle and the bridge alike.
    pub newmark: NewmarkParams,
    /// Time step (s, > 0 and ≤ 1); the iteration needs dt below about 3e-4 s (see the module doc).
    pub dt: f64,
    /// Gravity (m/s², ≥ 0), on the vehicle masses only.
    pub g: f64,
    /// Convergence tolerance on Eq. 15's Eps (> 0; the paper's 1e-4).
    pub tolerance: f64,
    /// Most fixed-point sweeps per step (≥ 1) before the step fails.
    pub max_iterations: usize,
    /// The contract's `contact.continuous`: contact forces continuous across the deck ends.
    pub contact_continuous: bool,
    /// Road irregularity r(x) (m, up).
    pub roughness: RoadProfile,
}

impl SemiAnalyticalConfig {
    /// The paper's semi-theoretical setting for its example 2: the contract's defaults with 20
    /// elements per span, dt = 1e-5 s, Eps ≤ 1e-4, at most 200 sweeps per step.
    pub fn paper_example2() -> Self {
        SemiAnalyticalConfig {
            bridge: BridgeConfig {
                elements_per_span: 20,
                ..BridgeConfig::paper_example2()
            },
            vehicle: TwoAxleParams::paper(),
            x0: 0.0,
            v0: 30.0,
            newmark: NewmarkParams::AVERAGE_ACCELERATION,
            dt: 1e-5,
            g: 9.81,
            tolerance: 1e-4,
            max_iterations: 200,
            contact_continuous: true,
            roughness: RoadProfile::Flat,
        }
    }

    /// The same for the paper's example 1 (one 40 m span on 10 m piers).
    pub fn paper_example1() -> Self {
        let bridge = BridgeConfig {
            elements_per_span: 20,
            ..BridgeConfig::paper_example1()
        };
        SemiAnalyticalConfig {
            bridge,
            ..Self::paper_example2()
        }
    }

    /// Checks every parameter against its allowed range (the FE scheme's ranges, plus the
    /// tolerance and the iteration cap).
    pub fn validate(&self) -> Result<(), PhysicsError> {
        SimulationConfig {
            bridge: self.bridge.clone(),
            vehicles: vec![VehicleConfig {
                kind: VehicleKind::TwoAxle(self.vehicle.clone()),
                x0: self.x0,
                v0: self.v0,
            }],
            newmark: self.newmark,
            dt: self.dt,
            g: self.g,
            contact_continuous: self.contact_continuous,
            roughness: self.roughness.clone(),
            solve_path: Default::default(),
            bridge_solve: Default::default(),
            bridge_model: Default::default(),
            mode_integration: Default::default(),
        }
        .validate()?;
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(PhysicsError::ParamOutOfRange {
                param: Param::Named("semiAnalytical.tolerance"),
                value: self.tolerance,
                allowed: "> 0 and < 1",
            });
        }
        if !(1..=1_000_000).contains(&self.max_iterations) {
            return Err(PhysicsError::ParamOutOfRange {
                param: Param::Named("semiAnalytical.maxIterations"),
                value: self.max_iterations as f64,
                allowed: ">= 1 and <= 1000000",
            });
        }
        Ok(())
    }
}

/// How a step's fixed-point iteration went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Vehicle-and-bridge solves done (≥ 1).
    pub iterations: usize,
    /// Eps of Eq. 15 at acceptance.
    pub eps: f64,
}

/// The semi-theoretical vehicle–bridge simulation of one two-axle vehicle.
#[derive(Debug)]
pub struct SemiAnalytical {
    config: SemiAnalyticalConfig,
    mesh: Mesh,
    vehicle: VehicleIntegrator,
    bridge: BridgeIntegrator,
    springs: ContactSprings,
    motion: AveragedMotion,
    supports: [WheelSupport; 2],
    forces: ContactForces,
    steps: u64,
}

impl SemiAnalytical {
    /// Validates the configuration, builds the bridge and the vehicle and factorizes both
    /// effective matrices. At t = 0 the vehicle rests in its static equilibrium at x0 with
    /// speed v0, the bridge is unloaded and at rest.
    pub fn new(config: SemiAnalyticalConfig) -> Result<Self, PhysicsError> {
        config.validate()?;
        let coefficients = config.newmark.coefficients(config.dt);
        let mesh = Mesh::viaduct(&config.bridge);
        let vehicle = VehicleIntegrator::new(&config.vehicle, coefficients)?;
        let bridge = BridgeIntegrator::new(&mesh, &config.bridge, coefficients)?;
        let v = &config.vehicle;
        let static_loads = vehicle::static_axle_loads(v, config.g);
        let springs = ContactSprings {
            vertical_stiffness: [v.contact_k1, v.contact_k2],
            longitudinal_stiffness: [v.contact_kx1, v.contact_kx2],
            static_loads,
            offsets: [RoadDisplacement::default(); 2],
        };
        let motion = AveragedMotion {
            x: config.x0,
            v: config.v0,
            a: 0.0,
        };
        let supports = wheel_supports(&mesh, &config, motion.x);
        let mut bridge = bridge;
        let forces = springs.forces(&Vec7::zeros(), &supports, &bridge.d);
        // A wheel on the deck at t = 0 loads it from 0⁺: consistent start accelerations.
        bridge.add_sudden_load(deck_loads(&supports, &forces));
        Ok(SemiAnalytical {
            config,
            mesh,
            vehicle,
            bridge,
            springs,
            motion,
            supports,
            forces,
            steps: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SemiAnalyticalConfig {
        &self.config
    }

    /// The bridge mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Current time (s): steps done times dt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt
    }

    /// Advances one step dt with the averaged acceleration `a0` (m/s², negative braking)
    /// held over it, iterating the contact forces to Eq. 15's tolerance. On error the state is
    /// left at the start of the step: [`PhysicsError::BadInput`] for a non-finite a0,
    /// [`PhysicsError::NonFinite`] when the iteration diverges or does not converge within
    /// `max_iterations` sweeps (dt too large for the contact stiffness).
    pub fn step(&mut self, a0: f64) -> Result<StepInfo, PhysicsError> {
        if !a0.is_finite() {
            return Err(PhysicsError::BadInput {
                name: "a0",
                value: a0,
            });
        }
        let t_end = (self.steps + 1) as f64 * self.config.dt;
        let mut motion = self.motion;
        motion.advance(a0, 0.0, self.config.dt);
        let supports = wheel_supports(&self.mesh, &self.config, motion.x);
        let mut springs = self.springs.clone();
        if self.config.contact_continuous {
            let bridge = [&self.bridge.d[..], &self.bridge.v, &self.bridge.a];
            springs.take_up_crossings(
                &self.mesh,
                &self.supports,
                &supports,
                bridge,
                self.config.dt,
            );
        }
        self.vehicle.begin_step(motion.a - self.motion.a);
        let load_changes = self.crossing_load_changes(&supports);
        self.bridge.begin_step(load_changes.into_iter().flatten());
        let mut forces = self.forces;
        for iteration in 1..=self.config.max_iterations {
            let (vehicle_d, new_forces) = self.sweep(&springs, &supports, &forces, motion.a);
            let eps = new_forces.relative_change(&forces);
            forces = new_forces;
            if !eps.is_finite() {
                break;
            }
            if eps <= self.config.tolerance {
                self.vehicle.commit(&vehicle_d);
                self.bridge.commit();
                (self.motion, self.supports, self.springs, self.forces) =
                    (motion, supports, springs, forces);
                self.steps += 1;
                return Ok(StepInfo {
                    iterations: iteration,
                    eps,
                });
            }
        }
        Err(PhysicsError::NonFinite { time: t_end })
    }

    /// The deck load steps of wheels crossing a deck end in the coming step, weighted for
    /// [`BridgeIntegrator::begin_step`] by `1 − 2θ`, with the wheel forces of the step start.
    fn crossing_load_changes(
        &self,
        new: &[WheelSupport; 2],
    ) -> [Option<(bridge::DeckPoint, f64, f64)>; 2] {
        [0, 1].map(|wheel| {
            let c = Crossing::between(&self.mesh, &self.supports[wheel], &new[wheel])?;
            let weight = c.direction * (1.0 - 2.0 * c.fraction);
            Some((
                c.end,
                -weight * self.forces.vertical[wheel],
                weight * self.forces.longitudinal[wheel],
            ))
        })
    }

    /// One fixed-point sweep (steps 2, 3 and 5 of section 2): vehicle and bridge under the
    /// forces `forces`, then the forces from their new displacements.
    fn sweep(
        &mut self,
        springs: &ContactSprings,
        supports: &[WheelSupport; 2],
        forces: &ContactForces,
        a0: f64,
    ) -> (Vec7, ContactForces) {
        let load = vehicle::load_vector(
            &self.config.vehicle,
            self.config.g,
            forces.vertical,
            forces.longitudinal,
            a0,
        );
        let vehicle_d = self.vehicle.trial(&load);
        let bridge_d = self.bridge.trial(deck_loads(supports, forces));
        let new_forces = springs.forces(&vehicle_d, supports, bridge_d);
        (vehicle_d, new_forces)
    }

    /// The vehicle response in the contract's frame (Z up, pitch nose-up).
    pub fn vehicle(&self) -> TwoAxleResponse {
        let (d, v, a) = (&self.vehicle.d, &self.vehicle.v, &self.vehicle.a);
        // Paper frame → contract frame: vertical and pitch change sign, longitudinal do not.
        let kin = |dof: usize, sign: f64| Kin {
            d: sign * d[dof],
            v: sign * v[dof],
            a: sign * a[dof],
        };
        TwoAxleResponse {
            motion: Kin {
                d: self.motion.x,
                v: self.motion.v,
                a: self.motion.a,
            },
            v3: kin(vehicle::V3, -1.0),
            phi: kin(vehicle::PHI, -1.0),
            v1: kin(vehicle::V1, -1.0),
            v2: kin(vehicle::V2, -1.0),
            u3: kin(vehicle::U3, 1.0),
            u1: kin(vehicle::U1, 1.0),
            u2: kin(vehicle::U2, 1.0),
            r1: self.forces.vertical[0],
            r2: self.forces.vertical[1],
            r1x: self.forces.longitudinal[0],
            r2x: self.forces.longitudinal[1],
        }
    }

    /// The deck response at `x` (m): w (Z up, Hermite), u (+X, linear) with velocities and
    /// accelerations, and the bending moment `EI·w''` (sagging positive). Zero off the deck
    /// (rigid ground).
    pub fn deck(&self, x: f64) -> DeckResponse {
        let Some(point) = bridge::DeckPoint::locate(&self.mesh, x) else {
            return DeckResponse::default();
        };
        let b = &self.bridge;
        let deck = &self.config.bridge.deck;
        DeckResponse {
            w: Kin {
                d: point.vertical(&b.d),
                v: point.vertical(&b.v),
                a: point.vertical(&b.a),
            },
            u: Kin {
                d: point.longitudinal(&b.d),
                v: point.longitudinal(&b.v),
                a: point.longitudinal(&b.a),
            },
            moment: deck.e * deck.inertia * point.curvature(&b.d),
        }
    }
}

/// The point loads `(point, −R_i along Z, R_ix along X)` of the wheels on the deck.
fn deck_loads<'a>(
    supports: &'a [WheelSupport; 2],
    forces: &'a ContactForces,
) -> impl Iterator<Item = (bridge::DeckPoint, f64, f64)> + 'a {
    (0..2).filter_map(|wheel| {
        let point = supports[wheel].deck?;
        Some((point, -forces.vertical[wheel], forces.longitudinal[wheel]))
    })
}

/// The supports of the front (x) and rear (x − D) wheels.
fn wheel_supports(mesh: &Mesh, config: &SemiAnalyticalConfig, x: f64) -> [WheelSupport; 2] {
    let rear = x - config.vehicle.wheel_base();
    [
        WheelSupport::at(mesh, &config.roughness, x),
        WheelSupport::at(mesh, &config.roughness, rear),
    ]
}
