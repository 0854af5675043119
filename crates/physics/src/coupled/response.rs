//! Reading the response: a view of each vehicle (DOFs, wheel forces, channels), the deck at any point (Hermite and
//! linear interpolation of the element under it), and the pier base reactions.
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
        let sample = |values: &[f64], weights: &[f64], dofs: &[Option<usize>]| -> f64 {
            weights
                .iter()
                .zip(dofs)
                .map(|(w, d)| d.map_or(0.0, |d| w * values[d]))
                .sum()
        };
        let q = &self.state.bridge;
        let section = self.model.mesh.elements[element].section;
        DeckResponse {
            w: Kin {
                d: sample(&q.d, &n, &bending),
                v: sample(&q.v, &n, &bending),
                a: sample(&q.a, &n, &bending),
            },
            u: Kin {
                d: sample(&q.d, &lin, &axial),
                v: sample(&q.v, &lin, &axial),
                a: sample(&q.a, &lin, &axial),
            },
            moment: section.e * section.inertia * sample(&q.d, &n2, &bending),
        }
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
        let gather = |values: &[f64]| {
            SVector::<f64, 6>::from_iterator(dofs.iter().map(|d| d.map_or(0.0, |d| values[d])))
        };
        let q = &self.state.bridge;
        let (d, v, a) = (gather(&q.d), gather(&q.v), gather(&q.a));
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
