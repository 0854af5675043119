//! Reading the response: a view of each vehicle (DOFs, wheel forces, channels), the deck at any point (Hermite and
//! linear interpolation of the element under it), and the pier base reactions.
use super::contact::{shape_at, ContactShape};
use super::Simulation;
use crate::assembly::element_matrices;
use crate::element::wheel::{hermite, hermite_second_derivative, linear};
use crate::mesh::{THETA, U, W};
use crate::outputs::{DeckResponse, Kin, PierBaseForces};
use crate::vehicle::VehicleView;
use nalgebra::SVector;

impl Simulation {
    /// The response of vehicle `k` (panics if `k` is out of range): a view that reads the
    /// state in place.
    pub fn vehicle(&self, k: usize) -> VehicleView<'_> {
        let block = &self.model.vehicles[k];
        VehicleView::new(
            &block.model,
            &self.state.vehicles[k],
            &self.state.contacts[block.contacts()],
        )
    }

    /// The deck response at `x` (m from the left end); zero off the deck. At an interior node
    /// the bending moment is the mean of the two adjacent elements' values.
    pub fn deck(&self, x: f64) -> DeckResponse {
        let Some((i, s)) = self.model.mesh.locate_on_deck(x) else {
            return DeckResponse::default();
        };
        let mut response = self.deck_in_element(i, s);
        let (l, _, _) = self
            .model
            .mesh
            .element_geometry(self.model.mesh.deck_elements[i]);
        if s.abs() <= 1e-9 * l && i > 0 {
            let (l_left, _, _) = self
                .model
                .mesh
                .element_geometry(self.model.mesh.deck_elements[i - 1]);
            let left = self.deck_in_element(i - 1, l_left);
            response.moment = 0.5 * (response.moment + left.moment);
        }
        response
    }

    fn deck_in_element(&self, i: usize, s: f64) -> DeckResponse {
        let element = self.model.mesh.deck_elements[i];
        let (l, _, _) = self.model.mesh.element_geometry(element);
        let [a, b] = self.model.mesh.elements[element].nodes;
        let dof = |node: usize, k: usize| self.model.mesh.dofs[node][k];
        let n = hermite(s, l);
        let n2 = hermite_second_derivative(s, l);
        let lin = linear(s, l);
        let bending = [dof(a, W), dof(a, THETA), dof(b, W), dof(b, THETA)];
        let axial = [dof(a, U), dof(b, U)];
        let bending = self.dof_kin(bending);
        let axial = self.dof_kin(axial);
        let sample = |weights: &[f64], kin: &[Kin]| Kin {
            d: weights.iter().zip(kin).map(|(w, k)| w * k.d).sum(),
            v: weights.iter().zip(kin).map(|(w, k)| w * k.v).sum(),
            a: weights.iter().zip(kin).map(|(w, k)| w * k.a).sum(),
        };
        let section = self.model.mesh.elements[element].section;
        DeckResponse {
            w: sample(&n, &bending),
            u: sample(&lin, &axial),
            moment: section.e * section.inertia * sample(&n2, &bending).d,
        }
    }

    /// Displacement, velocity and acceleration of each of `dofs` (zero for a fixed DOF): the
    /// state's for the finite-element bridge; for a modal one, read through the mode shapes,
    /// the displacement with the static correction of the modes left out (see
    /// [`crate::modal`]), each DOF computed once per state.
    fn dof_kin<const N: usize>(&self, dofs: [Option<usize>; N]) -> [Kin; N] {
        let q = &self.state.bridge;
        let Some(basis) = &self.model.modal else {
            return dofs.map(|d| {
                d.map_or(Kin::default(), |d| Kin {
                    d: q.d[d],
                    v: q.v[d],
                    a: q.a[d],
                })
            });
        };
        let mut readout = self
            .readout
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let Readout {
            loads,
            modal,
            values,
            read,
        } = &mut *readout;
        // Every mode kept: Φ Ω⁻² Φᵀ is K⁻¹, and the static correction is zero.
        let complete = basis.modes() == self.model.mesh.n_free;
        let loads: &[_] = if complete {
            &[]
        } else {
            loads.get_or_insert_with(|| self.deck_loads())
        };
        if modal.is_empty() {
            let statics = (!complete).then(|| basis.static_modal_response(loads));
            let modal_static = |i: usize| statics.as_ref().map_or(0.0, |s| s[i]);
            modal.extend((0..basis.modes()).map(|i| [q.d[i], q.v[i], q.a[i], modal_static(i)]));
            values.resize(self.model.mesh.n_free, None);
        }
        dofs.map(|d| {
            d.map_or(Kin::default(), |d| {
                *values[d].get_or_insert_with(|| {
                    read.push(d);
                    let [dis, vel, acc, modal_static] = basis.values(d, modal);
                    let correction = if complete {
                        0.0
                    } else {
                        basis.static_response(d, loads) - modal_static
                    };
                    Kin {
                        d: dis + correction,
                        v: vel,
                        a: acc,
                    }
                })
            })
        })
    }

    /// The loads of the wheels on the deck now, each with its shape row: `−R` vertically
    /// (the compression R pushes the deck down) and `Rx` longitudinally.
    fn deck_loads(&self) -> Vec<(ContactShape, f64)> {
        self.model
            .contacts
            .iter()
            .zip(&self.state.contacts)
            .filter_map(|(spec, contact)| {
                let x = spec.wheel_x(self.state.vehicles[spec.vehicle].motion.x);
                let shape = shape_at(&self.model.mesh, x, spec.direction)?;
                Some((shape, spec.road_load(contact.force)))
            })
            .collect()
    }

    /// The reactions of the foundation on pier `k` (0 = leftmost): the base node's row of the
    /// bottom element's dynamic equilibrium `K_e q + C_e q̇ + M_e q̈`.
    pub fn pier_base(&self, k: usize) -> PierBaseForces {
        let Some(pier) = self.model.mesh.piers.get(k) else {
            return PierBaseForces::default();
        };
        let element = pier.elements[0];
        let (ke, me) = element_matrices(&self.model.mesh, element);
        let dofs = self.model.mesh.element_dofs(element);
        let kin = self.dof_kin(dofs);
        let d = SVector::<f64, 6>::from_iterator(kin.iter().map(|k| k.d));
        let v = SVector::<f64, 6>::from_iterator(kin.iter().map(|k| k.v));
        let a = SVector::<f64, 6>::from_iterator(kin.iter().map(|k| k.a));
        let r = self.model.rayleigh;
        let f = ke * d + (me * r.mass + ke * r.stiffness) * v + me * a;
        // The base is the element's start node (piers are meshed from the base up).
        PierBaseForces {
            shear: f[0],
            axial: f[1],
            moment: f[2],
        }
    }
}

/// What the outputs of a modal bridge have read of the current state: the wheel loads on the
/// deck; the modal displacements, velocities, accelerations and the loads' static response
/// in the kept modes, interleaved ([`ModalBasis::values`]; empty until read); and per
/// finite-element DOF its displacement (statically corrected), velocity and acceleration, with
/// the DOFs read so far. Emptied whenever the state changes; its buffers are kept.
#[derive(Debug, Default)]
pub(super) struct Readout {
    loads: Option<Vec<(ContactShape, f64)>>,
    modal: Vec<[f64; 4]>,
    values: Vec<Option<Kin>>,
    read: Vec<usize>,
}

impl Readout {
    /// Forgets what was read (the state changed).
    pub(super) fn clear(&mut self) {
        self.loads = None;
        self.modal.clear();
        for d in self.read.drain(..) {
            self.values[d] = None;
        }
    }
}
