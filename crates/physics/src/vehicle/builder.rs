//! The vehicle builder: lumped masses, spring-dampers on rigid links, moving wheels and pins,
//! assembled into a [`VehicleModel`] with its DOF names and output channels.
//!
//! # Pins (exact constraints)
//! A pin ([`VehicleBuilder::pin`]) joins a point `a` (a point node, or a point rigidly linked
//! to a body) and a point `b` of another body so that they share u and w; the rotations stay
//! free (the fifth wheel of a tractor-semitrailer). It eliminates the u and w DOFs of `b`'s
//! node: for `b` at offset (Δx, Δz) from its body centre (u_b, w_b, θ_b) the constraint
//! `u_b − Δz·θ_b = u_a`, `w_b + Δx·θ_b = w_a` gives
//!
//! ```text
//! u_b = u_a + Δz·θ_b,   w_b = w_a − Δx·θ_b
//! ```
//!
//! (u_a, w_a: the displacement of point `a`, a combination of its node's DOFs through its
//! rigid link). [`VehicleBuilder::build`] collects these as `q_full = T·q_reduced`, where
//! `q_reduced` are the DOFs that are not eliminated (in their order), and reduces the matrices
//! as `Tᵀ·X·T` (X = M, C, K): the virtual work of the constraint forces vanishes, so the
//! reduced equations are exact. A rigid translation in the reduced DOFs (1 on every u, or on
//! every w) maps to a rigid translation of the full ones, so the `longitudinal` and `vertical`
//! indicators are the full ones restricted to the kept DOFs, and the gravity and inertia loads
//! `Tᵀ·M·1` are those of the whole vehicle.
use nalgebra::DMatrix;

use crate::element::mass::LumpedMass;
use crate::element::spring_damper::SpringDamper;
use crate::error::PhysicsError;
use crate::rigid_link::RigidLink;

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

/// A point mass node with DOFs (u, w) and no rotary inertia: a wheel, or the body of a
/// sprung mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PointNode {
    /// DOF indices of u, w within the vehicle.
    pub dofs: [usize; 2],
}

/// A point a spring-damper attaches to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attachment {
    /// A point node itself.
    Point(PointNode),
    /// A slave point rigidly linked to a body node.
    Body(BodyNode, RigidLink),
}

impl Attachment {
    /// The weights of the vehicle DOFs in this point's displacement along `direction`.
    fn gather(&self, direction: Direction) -> Vec<(usize, f64)> {
        match (self, direction) {
            (Attachment::Point(w), Direction::Longitudinal) => vec![(w.dofs[0], 1.0)],
            (Attachment::Point(w), Direction::Vertical) => vec![(w.dofs[1], 1.0)],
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

/// A wheel's contact with the road under it: two penalty springs (moving wheel elements,
/// section 4.1), vertical and longitudinal, bilateral (the wheel never leaves the road).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// Distance of the wheel behind the vehicle's reference point, the first axle (m).
    pub offset: f64,
    /// The wheel node.
    pub node: PointNode,
    /// Vertical contact stiffness K (N/m).
    pub k_vertical: f64,
    /// Longitudinal contact stiffness Kx (N/m).
    pub k_longitudinal: f64,
    /// A constant vertical load on the wheel besides the weight of the vehicle's masses (N,
    /// downward): the axle load of a moving-force model, 0 for a wheel under a suspension.
    pub load: f64,
}

/// What an output channel reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A vehicle DOF (its displacement, velocity and acceleration).
    Dof(usize),
    /// The vertical contact force of wheel j (compression positive, N).
    WheelVertical(usize),
    /// The longitudinal force of wheel j on the road (+X, N).
    WheelLongitudinal(usize),
    /// A quantity the kind does not have (e.g. the pitch of a sprung mass): reads 0.
    Zero,
}

/// A named output channel of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The channel's name: a DOF name (`v3`), `body.w`, `body.pitch`, `axle[j].R`,
    /// `axle[j].Rx` (j from 1, front first).
    pub name: String,
    /// What it reads.
    pub quantity: Quantity,
}

/// A channel resolved once by [`VehicleModel::channel_id`]; reading it is an index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelId(pub(crate) usize);

/// The assembled vehicle: matrices over its own DOFs (suspension only, no contact springs),
/// its wheels, the loads that define its static state, its DOF names and channels.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    /// The kind's name (e.g. `two_axle`).
    pub kind: &'static str,
    /// Mass matrix (kg, kg m²); may be singular (massless wheels).
    pub mass: DMatrix<f64>,
    /// Damping matrix (N s/m).
    pub damping: DMatrix<f64>,
    /// Stiffness matrix without the contact springs (N/m).
    pub stiffness: DMatrix<f64>,
    /// The wheels, front first; the axle count is their number.
    pub wheels: Vec<WheelContact>,
    /// 1 on the DOFs that move with a rigid translation along X, 0 elsewhere.
    pub longitudinal: Vec<f64>,
    /// 1 on the DOFs that move with a rigid translation along Z, 0 elsewhere.
    pub vertical: Vec<f64>,
    /// Per DOF, a mass (kg) whose inertia `−m·a0` loads the DOF besides the mass matrix's
    /// `−M·1_x·a0`, with no inertia of its own (a moving force's braking mass); 0 elsewhere.
    pub braking_mass: Vec<f64>,
    /// The name of each DOF (e.g. `u3`, `v3`, `phi`; `car[2].v3` in a train).
    pub dof_names: Vec<String>,
    /// The output channels.
    pub channels: Vec<Channel>,
}

/// Builds a [`VehicleModel`] element by element.
#[derive(Debug, Clone, Default)]
pub struct VehicleBuilder {
    mass: Vec<(usize, f64)>,
    stiffness: Vec<(usize, usize, f64)>,
    damping: Vec<(usize, usize, f64)>,
    longitudinal: Vec<usize>,
    vertical: Vec<usize>,
    braking: Vec<(usize, f64)>,
    wheels: Vec<WheelContact>,
    names: Vec<String>,
    channels: Vec<Channel>,
    /// Eliminated DOFs, each as a combination of other DOFs of the full vehicle.
    constraints: Vec<(usize, Vec<(usize, f64)>)>,
}

impl VehicleBuilder {
    /// A new empty vehicle.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a rigid body (lumped mass with rotary inertia, Eq. 28) with DOFs (u, w, θ) named
    /// `names`.
    pub fn body(&mut self, mass: LumpedMass, names: [&str; 3]) -> BodyNode {
        let d = self.names.len();
        self.names.extend(names.map(str::to_string));
        for (k, m) in mass.diagonal().into_iter().enumerate() {
            self.mass.push((d + k, m));
        }
        self.longitudinal.push(d);
        self.vertical.push(d + 1);
        BodyNode {
            dofs: [d, d + 1, d + 2],
        }
    }

    /// Adds a point mass (a wheel, or a body without pitch) with DOFs (u, w) named `names`;
    /// `mass` may be 0.
    pub fn point(&mut self, mass: f64, names: [&str; 2]) -> PointNode {
        let d = self.names.len();
        self.names.extend(names.map(str::to_string));
        self.mass.push((d, mass));
        self.mass.push((d + 1, mass));
        self.longitudinal.push(d);
        self.vertical.push(d + 1);
        PointNode { dofs: [d, d + 1] }
    }

    /// Loads the longitudinal DOF of `node` with the inertia force `−mass·a0` of the averaged
    /// motion, without giving it that inertia of its own: the braking mass of a load model
    /// (a moving-force axle), which reaches the road through the contact spring within the
    /// step instead of ringing on it.
    pub fn braking_mass(&mut self, node: PointNode, mass: f64) {
        self.braking.push((node.dofs[0], mass));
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

    /// Adds a moving wheel element (section 4.1) at a point node, `offset` metres behind the
    /// vehicle's reference point (the first axle).
    pub fn moving_wheel(
        &mut self,
        node: PointNode,
        offset: f64,
        k_vertical: f64,
        k_longitudinal: f64,
    ) {
        self.wheels.push(WheelContact {
            offset,
            node,
            k_vertical,
            k_longitudinal,
            load: 0.0,
        });
    }

    /// Adds a constant vertical load `p` (N, downward) on the last wheel added: the axle
    /// load of a moving-force model, carried by its contact spring alone.
    pub fn wheel_load(&mut self, p: f64) {
        if let Some(w) = self.wheels.last_mut() {
            w.load += p;
        }
    }

    /// Pins point `b` to point `a` (a hinge: they share u and w, the rotations stay free) by
    /// eliminating the u and w DOFs of `b`'s node (see the module doc): `b` is a point node or
    /// a point rigidly linked to a body, whose centre then moves with `a` and its own pitch.
    ///
    /// # Panics
    /// If `b`'s node is already eliminated by another pin (a kind-assembly error).
    pub fn pin(&mut self, a: Attachment, b: Attachment) {
        let (slaved, rotation) = match b {
            Attachment::Point(p) => ([p.dofs[0], p.dofs[1]], None),
            Attachment::Body(body, link) => ([body.dofs[0], body.dofs[1]], Some((body, link))),
        };
        for (k, direction) in [Direction::Longitudinal, Direction::Vertical]
            .into_iter()
            .enumerate()
        {
            let dof = slaved[k];
            assert!(
                self.constraints.iter().all(|(s, _)| *s != dof),
                "DOF {} is pinned twice",
                self.names[dof]
            );
            let mut expression = a.gather(direction);
            if let Some((body, link)) = rotation {
                // u_b = u_a + Δz·θ_b, w_b = w_a − Δx·θ_b.
                let weight = match direction {
                    Direction::Longitudinal => link.dz,
                    Direction::Vertical => -link.dx,
                };
                if weight != 0.0 {
                    expression.push((body.dofs[2], weight));
                }
            }
            self.constraints.push((dof, expression));
        }
    }

    /// Declares a named output channel (every DOF is one already, under its name).
    pub fn channel(&mut self, name: &str, quantity: Quantity) {
        self.channels.push(Channel {
            name: name.to_string(),
            quantity,
        });
    }

    /// The transformation `q_full = T·q_reduced` of the pins and, per full DOF, its index in
    /// `q_reduced` (`None` if eliminated).
    ///
    /// # Panics
    /// If the pins form a cycle (a DOF that depends on itself).
    fn transformation(&self) -> (DMatrix<f64>, Vec<Option<usize>>) {
        let n = self.names.len();
        let mut reduced = vec![None; n];
        let mut next = 0;
        for (d, slot) in reduced.iter_mut().enumerate() {
            if self.constraints.iter().all(|(s, _)| *s != d) {
                *slot = Some(next);
                next += 1;
            }
        }
        let mut t = DMatrix::zeros(n, next);
        let mut resolved = vec![false; n];
        for (d, r) in reduced.iter().enumerate() {
            if let Some(r) = r {
                t[(d, *r)] = 1.0;
                resolved[d] = true;
            }
        }
        // Each pass resolves every constraint whose terms are all resolved; a chain of k pins
        // takes k passes, so more passes than constraints means a cycle.
        for _ in 0..=self.constraints.len() {
            let mut progress = false;
            for (s, expression) in &self.constraints {
                if resolved[*s] || !expression.iter().all(|(d, _)| resolved[*d]) {
                    continue;
                }
                for &(d, w) in expression {
                    let row = t.row(d) * w;
                    let mut target = t.row_mut(*s);
                    target += row;
                }
                resolved[*s] = true;
                progress = true;
            }
            if !progress {
                break;
            }
        }
        assert!(resolved.iter().all(|r| *r), "the pins form a cycle");
        (t, reduced)
    }

    /// Assembles the matrices and eliminates the pinned DOFs (`Tᵀ·X·T`). The channels are the
    /// kept DOFs by name, the kind's own, then `axle[j].R` and `axle[j].Rx` per wheel;
    /// `body.w` and `body.pitch` read 0 unless the kind declared them.
    ///
    /// # Panics
    /// If a wheel or a declared channel is on an eliminated DOF (a kind-assembly error).
    pub fn build(mut self, kind: &'static str) -> VehicleModel {
        let (t, reduced) = self.transformation();
        let keep = |d: usize, what: &str| {
            reduced[d].unwrap_or_else(|| panic!("{what} on the eliminated DOF {d}"))
        };
        for w in &mut self.wheels {
            w.node.dofs = w.node.dofs.map(|d| keep(d, "a wheel"));
        }
        for c in &mut self.channels {
            if let Quantity::Dof(d) = c.quantity {
                c.quantity = Quantity::Dof(keep(d, "a channel"));
            }
        }
        let n = self.names.len();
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
        let reduce = |x: DMatrix<f64>| congruence(&t, &x);
        let (mass, stiffness, damping) = (reduce(mass), reduce(stiffness), reduce(damping));
        // A rigid translation is one in the kept DOFs too (module doc).
        let indicator = |dofs: &[usize]| {
            let mut v = vec![0.0; n];
            dofs.iter().for_each(|&d| v[d] = 1.0);
            (0..n)
                .filter(|&d| reduced[d].is_some())
                .map(|d| v[d])
                .collect::<Vec<f64>>()
        };
        let names: Vec<String> = (0..n)
            .filter(|&d| reduced[d].is_some())
            .map(|d| self.names[d].clone())
            .collect();
        let mut channels: Vec<Channel> = names
            .iter()
            .enumerate()
            .map(|(i, name)| Channel {
                name: name.clone(),
                quantity: Quantity::Dof(i),
            })
            .collect();
        for generic in ["body.w", "body.pitch"] {
            if !self.channels.iter().any(|c| c.name == generic) {
                self.channels.push(Channel {
                    name: generic.to_string(),
                    quantity: Quantity::Zero,
                });
            }
        }
        channels.append(&mut self.channels);
        channels.extend(axle_channels(self.wheels.len()));
        // The braking loads −m·a0 are forces on the full DOFs: reduced as Tᵀ·f.
        let mut braking_full = nalgebra::DVector::zeros(n);
        for (d, m) in self.braking {
            braking_full[d] += m;
        }
        let braking_mass: Vec<f64> = (t.transpose() * braking_full).iter().copied().collect();
        VehicleModel {
            kind,
            braking_mass,
            longitudinal: indicator(&self.longitudinal),
            vertical: indicator(&self.vertical),
            mass,
            damping,
            stiffness,
            wheels: self.wheels,
            dof_names: names,
            channels,
        }
    }
}

/// `Tᵀ·X·T` by loops over T's nonzeros (T is the pins' transformation: mostly unit columns).
/// Written out rather than nalgebra's dense product, whose matrix-multiply kernels keep
/// thread-local buffers that outlive an FMU library unloaded by its importer. Each column's
/// nonzeros are listed once, so the cost is O(n · nonzeros of T), about n² for a train or a
/// moving force of hundreds of axles (a scan of every T[k][i] for every entry of the result
/// was n³: 51 s for 1000 axles); the sums run over k in ascending order, as the scan did.
fn congruence(t: &DMatrix<f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = t.shape();
    let columns: Vec<Vec<(usize, f64)>> = (0..m)
        .map(|j| {
            (0..n)
                .filter(|&k| t[(k, j)] != 0.0)
                .map(|k| (k, t[(k, j)]))
                .collect()
        })
        .collect();
    let mut xt = DMatrix::<f64>::zeros(n, m);
    for (j, column) in columns.iter().enumerate() {
        for &(k, tkj) in column {
            for i in 0..n {
                xt[(i, j)] += x[(i, k)] * tkj;
            }
        }
    }
    let mut out = DMatrix::<f64>::zeros(m, m);
    for j in 0..m {
        for (i, column) in columns.iter().enumerate() {
            let mut sum = 0.0_f64;
            for &(k, tki) in column {
                sum += tki * xt[(k, j)];
            }
            out[(i, j)] = sum;
        }
    }
    out
}

/// The channels `axle[j].R` and `axle[j].Rx` (j from 1, front first) of `axles` wheels.
pub(super) fn axle_channels(axles: usize) -> impl Iterator<Item = Channel> {
    (0..axles).flat_map(|j| {
        [
            Channel {
                name: format!("axle[{}].R", j + 1),
                quantity: Quantity::WheelVertical(j),
            },
            Channel {
                name: format!("axle[{}].Rx", j + 1),
                quantity: Quantity::WheelLongitudinal(j),
            },
        ]
    })
}

impl VehicleModel {
    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// Number of axles (wheels).
    pub fn axle_count(&self) -> usize {
        self.wheels.len()
    }

    /// The channel named `name`, resolved once (then read by index).
    pub fn channel_id(&self, name: &str) -> Option<ChannelId> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .map(ChannelId)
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

    /// Distance from the first to the last axle (m): the largest wheel offset.
    pub fn length(&self) -> f64 {
        self.wheels.iter().fold(0.0, |l, w| l.max(w.offset))
    }

    /// The static vertical contact force (compression, N) of each wheel standing on rigid
    /// ground under gravity `g` and the wheels' own loads: from the static solve
    /// `(K + K_contact)·q = −M·1_z·g − Σ load·e_wheel`.
    /// A vehicle that cannot stand (a mechanism: a mass held by no spring) is an error.
    pub fn static_wheel_loads(&self, g: f64) -> Result<Vec<f64>, PhysicsError> {
        let mut weight = -(&self.mass * nalgebra::DVector::from_vec(self.vertical.clone())) * g;
        for w in &self.wheels {
            weight[w.node.dofs[1]] -= w.load;
        }
        let q = self
            .stiffness_on_ground()
            .lu()
            .solve(&weight)
            .filter(|q| q.iter().all(|x| x.is_finite()))
            .ok_or(PhysicsError::NotPositiveDefinite {
                matrix: "vehicle stiffness on rigid ground",
            })?;
        Ok(self
            .wheels
            .iter()
            .map(|w| -w.k_vertical * q[w.node.dofs[1]])
            .collect())
    }
}
