//! Assembly of the bridge's global stiffness and consistent mass matrices over the free DOFs,
//! and of the Newmark effective matrix `(1 + c_c·b)·K + (c_m + c_c·a)·M` for Rayleigh damping
//! `C = a·M + b·K`.
use super::element::beam;
use super::mesh::Mesh;
use super::sparse::Csc;

/// The bridge's global matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct BridgeMatrices {
    /// Stiffness K (N/m, over the free DOFs).
    pub stiffness: Csc,
    /// Consistent mass M (kg).
    pub mass: Csc,
}

impl BridgeMatrices {
    /// Assembles K and M of every frame element of the mesh; fixed DOFs are dropped.
    pub fn assemble(mesh: &Mesh) -> BridgeMatrices {
        let mut k_entries = Vec::with_capacity(mesh.elements.len() * 36);
        let mut m_entries = Vec::with_capacity(mesh.elements.len() * 36);
        for (e, element) in mesh.elements.iter().enumerate() {
            let (k, m) = element_matrices(mesh, e);
            let _ = element;
            let dofs = mesh.element_dofs(e);
            for (a, da) in dofs.iter().enumerate() {
                let Some(i) = *da else { continue };
                for (b, db) in dofs.iter().enumerate() {
                    let Some(j) = *db else { continue };
                    k_entries.push((i, j, k[(a, b)]));
                    m_entries.push((i, j, m[(a, b)]));
                }
            }
        }
        BridgeMatrices {
            stiffness: Csc::from_entries(mesh.n_free, &k_entries),
            mass: Csc::from_entries(mesh.n_free, &m_entries),
        }
    }

    /// Lower-triangle entries of `k_scale·K + m_scale·M` (duplicates to be summed).
    pub fn combined_lower(&self, k_scale: f64, m_scale: f64) -> Vec<(usize, usize, f64)> {
        self.stiffness
            .lower_entries()
            .map(|(i, j, v)| (i, j, k_scale * v))
            .chain(
                self.mass
                    .lower_entries()
                    .map(|(i, j, v)| (i, j, m_scale * v)),
            )
            .collect()
    }
}

/// Global (rotated) stiffness and consistent mass of element `e` of the mesh.
pub fn element_matrices(mesh: &Mesh, e: usize) -> (beam::Mat6, beam::Mat6) {
    let s = mesh.elements[e].section;
    let (l, c, sn) = mesh.element_geometry(e);
    beam::global_matrices(s.e * s.area, s.e * s.inertia, s.mass_per_length, l, c, sn)
}
