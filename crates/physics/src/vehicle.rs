//! Vehicles assembled from the paper's section 4 elements: lumped masses (Eq. 28),
//! spring-dampers (Eq. 27) attached through rigid links (Eqs. 29–31), and moving wheel
//! elements (Eqs. 23–26) that connect each wheel to the road.
//!
//! A vehicle's DOFs are measured from its static equilibrium on rigid ground under gravity,
//! so gravity never appears in its equations: the static contact forces go to the road as
//! constant loads instead. Longitudinal DOFs are relative to the averaged motion (section
//! 4.4): every mass gets the inertia force `−m·a0` along X.
use nalgebra::DMatrix;

use super::config::TwoAxleVehicleConfig;
use super::element::mass::LumpedMass;
use super::element::spring_damper::SpringDamper;
use super::rigid_link::RigidLink;

/// Direction of a spring-damper or contact spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Along X (longitudinal).
    Longitudinal,
    /// Along Z (vertical).
    Vertical,
}

/// A rigid body node with DOFs (u, w, θ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyNode {
    /// DOF indices of u, w, θ within the vehicle.
    pub dofs: [usize; 3],
}

/// A wheel node with DOFs (u, w); it has no rotary inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WheelNode {
    /// DOF indices of u, w within the vehicle.
    pub dofs: [usize; 2],
}

/// A point a spring-damper attaches to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attachment {
    /// A wheel node itself.
    Wheel(WheelNode),
    /// A slave point rigidly linked to a body node.
    Body(BodyNode, RigidLink),
}

impl Attachment {
    /// The weights of the vehicle DOFs in this point's displacement along `direction`.
    fn gather(&self, direction: Direction) -> Vec<(usize, f64)> {
        match (self, direction) {
            (Attachment::Wheel(w), Direction::Longitudinal) => vec![(w.dofs[0], 1.0)],
            (Attachment::Wheel(w), Direction::Vertical) => vec![(w.dofs[1], 1.0)],
            (Attachment::Body(b, link), dir) => {
                let weights = match dir {
                    Direction::Longitudinal => link.along_x(),
                    Direction::Vertical => link.along_z(),
                };
                b.dofs
                    .iter()
                    .zip(weights)
                    .filter(|(_, w)| *w != 0.0)
                    .map(|(&d, w)| (d, w))
                    .collect()
            }
        }
    }
}

/// A wheel's two contact springs (moving wheel elements) to the road under it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Distance of the wheel behind the vehicle's reference point, the front axle (m).
    pub offset: f64,
    /// The wheel node.
    pub node: WheelNode,
    /// Vertical contact stiffness K (N/m).
    pub k_vertical: f64,
    /// Longitudinal contact stiffness Kx (N/m).
    pub k_longitudinal: f64,
}

/// The assembled vehicle: matrices over its own DOFs (suspension only, no contact springs),
/// its wheels, and the loads that define its static state.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    /// Mass matrix (kg, kg m²).
    pub mass: DMatrix<f64>,
    /// Damping matrix (N s/m).
    pub damping: DMatrix<f64>,
    /// Stiffness matrix without the contact springs (N/m).
    pub stiffness: DMatrix<f64>,
    /// The wheels, front first.
    pub wheels: Vec<WheelContact>,
    /// 1 on the DOFs that move with a rigid translation along X, 0 elsewhere.
    pub longitudinal: Vec<f64>,
    /// 1 on the DOFs that move with a rigid translation along Z, 0 elsewhere.
    pub vertical: Vec<f64>,
}

/// Builds a [`VehicleModel`] element by element.
#[derive(Debug, Clone, Default)]
pub struct VehicleBuilder {
    mass: Vec<(usize, f64)>,
    stiffness: Vec<(usize, usize, f64)>,
    damping: Vec<(usize, usize, f64)>,
    longitudinal: Vec<usize>,
    vertical: Vec<usize>,
    wheels: Vec<WheelContact>,
    n_dofs: usize,
}

impl VehicleBuilder {
    /// A new empty vehicle.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a rigid body (lumped mass with rotary inertia, Eq. 28) with DOFs (u, w, θ).
    pub fn body(&mut self, mass: LumpedMass) -> BodyNode {
        let d = self.n_dofs;
        self.n_dofs += 3;
        for (k, m) in mass.diagonal().into_iter().enumerate() {
            self.mass.push((d + k, m));
        }
        self.longitudinal.push(d);
        self.vertical.push(d + 1);
        BodyNode {
            dofs: [d, d + 1, d + 2],
        }
    }

    /// Adds a wheel node (lumped mass without rotary inertia) with DOFs (u, w).
    pub fn wheel(&mut self, mass: f64) -> WheelNode {
        let d = self.n_dofs;
        self.n_dofs += 2;
        self.mass.push((d, mass));
        self.mass.push((d + 1, mass));
        self.longitudinal.push(d);
        self.vertical.push(d + 1);
        WheelNode { dofs: [d, d + 1] }
    }

    /// Adds a spring-damper (Eq. 27) between two attachments along `direction`; a body
    /// attachment is transformed through its rigid link, `Tᵀ S T` (Eq. 31).
    pub fn spring_damper(
        &mut self,
        a: Attachment,
        b: Attachment,
        direction: Direction,
        element: SpringDamper,
    ) {
        let ga = a.gather(direction);
        let gb = b.gather(direction);
        // Elongation e = x_a − x_b; S = s·[1 −1; −1 1] becomes s·gᵀg with g = g_a − g_b.
        let g: Vec<(usize, f64)> = ga
            .into_iter()
            .chain(gb.into_iter().map(|(d, w)| (d, -w)))
            .collect();
        for &(i, wi) in &g {
            for &(j, wj) in &g {
                self.stiffness.push((i, j, element.k * wi * wj));
                self.damping.push((i, j, element.c * wi * wj));
            }
        }
    }

    /// Adds a moving wheel element (section 4.1) at a wheel node, `offset` metres behind the
    /// vehicle's reference point.
    pub fn moving_wheel(
        &mut self,
        node: WheelNode,
        offset: f64,
        k_vertical: f64,
        k_longitudinal: f64,
    ) {
        self.wheels.push(WheelContact {
            offset,
            node,
            k_vertical,
            k_longitudinal,
        });
    }

    /// Assembles the matrices.
    pub fn build(self) -> VehicleModel {
        let n = self.n_dofs;
        let mut mass = DMatrix::zeros(n, n);
        for (i, m) in self.mass {
            mass[(i, i)] += m;
        }
        let mut stiffness = DMatrix::zeros(n, n);
        for (i, j, v) in self.stiffness {
            stiffness[(i, j)] += v;
        }
        let mut damping = DMatrix::zeros(n, n);
        for (i, j, v) in self.damping {
            damping[(i, j)] += v;
        }
        let indicator = |dofs: &[usize]| {
            let mut v = vec![0.0; n];
            dofs.iter().for_each(|&d| v[d] = 1.0);
            v
        };
        VehicleModel {
            longitudinal: indicator(&self.longitudinal),
            vertical: indicator(&self.vertical),
            mass,
            damping,
            stiffness,
            wheels: self.wheels,
        }
    }
}

/// Named DOFs of the two-axle vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TwoAxleDofs {
    /// The body: u3, w3 (v3 of the contract), phi.
    pub body: BodyNode,
    /// The front wheel: u1, w1.
    pub front: WheelNode,
    /// The rear wheel: u2, w2.
    pub rear: WheelNode,
}

/// The two-axle vehicle of the paper's Fig. 1, from three lumped masses, four spring-dampers
/// on rigid links (at D1 ahead, D2 behind and Hc below the body centre) and two moving wheels.
pub fn two_axle(p: &TwoAxleVehicleConfig) -> (VehicleModel, TwoAxleDofs) {
    let mut b = VehicleBuilder::new();
    let body = b.body(LumpedMass {
        m: p.m3,
        iy: p.inertia,
    });
    let front = b.wheel(p.m1);
    let rear = b.wheel(p.m2);
    let front_link = Attachment::Body(
        body,
        RigidLink {
            dx: p.d1,
            dz: -p.hc,
        },
    );
    let rear_link = Attachment::Body(
        body,
        RigidLink {
            dx: -p.d2,
            dz: -p.hc,
        },
    );
    let suspension = [
        (front_link, front, Direction::Vertical, p.k1, p.c1),
        (rear_link, rear, Direction::Vertical, p.k2, p.c2),
        (front_link, front, Direction::Longitudinal, p.kx1, p.cx1),
        (rear_link, rear, Direction::Longitudinal, p.kx2, p.cx2),
    ];
    for (top, wheel, dir, k, c) in suspension {
        b.spring_damper(top, Attachment::Wheel(wheel), dir, SpringDamper { k, c });
    }
    b.moving_wheel(front, 0.0, p.contact_k1, p.contact_kx1);
    b.moving_wheel(rear, p.wheel_base(), p.contact_k2, p.contact_kx2);
    (b.build(), TwoAxleDofs { body, front, rear })
}

impl VehicleModel {
    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// The stiffness with the contact springs to rigid ground added.
    pub fn stiffness_on_ground(&self) -> DMatrix<f64> {
        let mut k = self.stiffness.clone();
        for w in &self.wheels {
            k[(w.node.dofs[1], w.node.dofs[1])] += w.k_vertical;
            k[(w.node.dofs[0], w.node.dofs[0])] += w.k_longitudinal;
        }
        k
    }

    /// The static vertical contact force (compression, N) of each wheel standing on rigid
    /// ground under gravity `g`: from the static solve `(K + K_contact)·q = −M·1_z·g`.
    pub fn static_wheel_loads(&self, g: f64) -> Vec<f64> {
        let n = self.n_dofs();
        let weight = -(&self.mass * nalgebra::DVector::from_vec(self.vertical.clone())) * g;
        let q = self
            .stiffness_on_ground()
            .lu()
            .solve(&weight)
            .unwrap_or_else(|| nalgebra::DVector::zeros(n));
        self.wheels
            .iter()
            .map(|w| -w.k_vertical * q[w.node.dofs[1]])
            .collect()
    }
}
