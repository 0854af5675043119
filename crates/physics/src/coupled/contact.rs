//! The moving wheel elements in the global system: where each contact spring acts on the
//! deck (its shape row over the deck element's DOFs, Eq. 24's `[T2]`), and its target.
//!
//! Contact c ties a vehicle wheel DOF x_w to the road under the wheel, `y = N·q` (Hermite
//! for the vertical, linear for the longitudinal direction; `N = 0` on rigid ground). With the
//! target t (vertical: road irregularity r(x) plus the crossing offset; longitudinal: the
//! offset) the spring's elongation is `g = x_w − y − t` and
//!
//! - the force on the wheel is `−k·g` (plus, vertically, the static load P that balances the
//!   vehicle's weight in its static equilibrium),
//! - the force on the road is `k·g − P` along +Z or +X.
//!
//! So the vertical compression is `R = P − k·g` and the longitudinal force on the road
//! `Rx = k·g`.
use crate::element::wheel::{hermite, linear};
use crate::mesh::{Mesh, THETA, U, W};
use crate::vehicle::Direction;

/// A contact spring: one direction of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSpec {
    /// The vehicle it belongs to.
    pub vehicle: usize,
    /// Distance of the wheel behind the vehicle's front axle (m).
    pub wheel_offset: f64,
    /// Vertical or longitudinal.
    pub direction: Direction,
    /// Penalty stiffness k (N/m).
    pub k: f64,
    /// Static load P (N): the compression in the static equilibrium on rigid ground
    /// (vertical), 0 longitudinally.
    pub static_force: f64,
    /// The wheel DOF, indexed in the global vehicle DOF vector.
    pub vehicle_dof: usize,
    /// The same DOF in its own vehicle's DOF vector.
    pub local_dof: usize,
}

impl ContactSpec {
    /// The wheel's position (m) when its vehicle's front axle is at `front_axle`.
    #[inline]
    pub fn wheel_x(&self, front_axle: f64) -> f64 {
        front_axle - self.wheel_offset
    }

    /// The contact force for the spring's elongation `g` (wheel − road − target): vertically
    /// the compression `P − k·g` (static load P), longitudinally the force `k·g` of the wheel
    /// on the road along +X.
    #[inline]
    pub fn force(&self, elongation: f64) -> f64 {
        match self.direction {
            Direction::Vertical => self.static_force - self.k * elongation,
            Direction::Longitudinal => self.k * elongation,
        }
    }

    /// The load of the contact force `force` on the road along this contact's shape row: the
    /// compression pushes the deck down (`−R`), the longitudinal force drags it along (`+Rx`).
    #[inline]
    pub fn road_load(&self, force: f64) -> f64 {
        match self.direction {
            Direction::Vertical => -force,
            Direction::Longitudinal => force,
        }
    }
}

/// The shape row of a contact on the deck: up to four bridge DOFs and their weights.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactShape {
    /// Number of entries used (0 on rigid ground).
    pub len: usize,
    /// Bridge DOF indices.
    pub dofs: [usize; 4],
    /// Shape-function weights.
    pub weights: [f64; 4],
}

impl ContactShape {
    /// The road displacement `N·q` under the wheel for bridge displacements `q`.
    #[inline]
    pub fn apply(&self, q: &[f64]) -> f64 {
        (0..self.len)
            .map(|k| self.weights[k] * q[self.dofs[k]])
            .sum()
    }

    /// Adds `f·Nᵀ` to a bridge force vector (Eq. 25).
    #[inline]
    pub fn scatter(&self, f: f64, out: &mut [f64]) {
        for k in 0..self.len {
            out[self.dofs[k]] += f * self.weights[k];
        }
    }

    /// The entries `(dof, weight)` in use.
    pub fn entries(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        (0..self.len).map(|k| (self.dofs[k], self.weights[k]))
    }
}

/// The shape row of a point at `x` on the deck along `direction`, or `None` off the deck.
/// Fixed DOFs (supports of verification beams) are dropped.
pub fn shape_at(mesh: &Mesh, x: f64, direction: Direction) -> Option<ContactShape> {
    let (i, s) = mesh.locate_on_deck(x)?;
    let element = mesh.deck_elements[i];
    // Deck elements lie along X: their length is the spacing of their nodes.
    let l = mesh.deck_x[i + 1] - mesh.deck_x[i];
    let [a, b] = mesh.elements[element].nodes;
    let mut shape = ContactShape::default();
    let mut push = |dof: Option<usize>, weight: f64| {
        if let Some(d) = dof {
            shape.dofs[shape.len] = d;
            shape.weights[shape.len] = weight;
            shape.len += 1;
        }
    };
    match direction {
        Direction::Vertical => {
            let n = hermite(s, l);
            push(mesh.dofs[a][W], n[0]);
            push(mesh.dofs[a][THETA], n[1]);
            push(mesh.dofs[b][W], n[2]);
            push(mesh.dofs[b][THETA], n[3]);
        }
        Direction::Longitudinal => {
            let n = linear(s, l);
            push(mesh.dofs[a][U], n[0]);
            push(mesh.dofs[b][U], n[1]);
        }
    }
    Some(shape)
}
