//! The bridge side of the semi-theoretical scheme: the FE frame (contract frame, Z up)
//! integrated by Newmark with its effective matrix factorized once (no contact stiffness in
//! it), loaded by the wheel forces through the shape functions of the deck element under each
//! wheel (Hermite for w, linear for u; Eq. 25).
use vbi_physics::assembly::BridgeMatrices;
use vbi_physics::config::BridgeConfig;
use vbi_physics::damping::{natural_frequencies, Rayleigh};
use vbi_physics::element::wheel::{hermite, hermite_second_derivative, linear};
use vbi_physics::error::PhysicsError;
use vbi_physics::mesh::{Mesh, NODE_DOFS, THETA, U, W};
use vbi_physics::newmark::NewmarkCoefficients;
use vbi_physics::sparse::Cholesky;

/// A point of the deck: the global DOFs of the deck element it lies on and the shape
/// functions there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeckPoint {
    /// Global DOF of (w₁, θ₁, w₂, θ₂) of the element, `None` where fixed.
    bending_dofs: [Option<usize>; 4],
    /// Global DOF of (u₁, u₂).
    axial_dofs: [Option<usize>; 2],
    /// Hermite functions at the point.
    hermite: [f64; 4],
    /// Their second derivatives d²N/dx² (1/m).
    curvature: [f64; 4],
    /// Linear functions at the point.
    linear: [f64; 2],
}

impl DeckPoint {
    /// The deck point at `x` (m), or `None` off the deck (x < 0 or x > deck length).
    pub fn locate(mesh: &Mesh, x: f64) -> Option<DeckPoint> {
        let (index, s) = mesh.locate_on_deck(x)?;
        let element = mesh.deck_elements[index];
        let (length, _, _) = mesh.element_geometry(element);
        let dofs = mesh.element_dofs(element);
        let slot = |node: usize, dof: usize| dofs[node * NODE_DOFS + dof];
        Some(DeckPoint {
            bending_dofs: [slot(0, W), slot(0, THETA), slot(1, W), slot(1, THETA)],
            axial_dofs: [slot(0, U), slot(1, U)],
            hermite: hermite(s, length),
            curvature: hermite_second_derivative(s, length),
            linear: linear(s, length),
        })
    }

    /// Vertical displacement w (Z up) at the point of the field `q` over the free DOFs.
    pub fn vertical(&self, q: &[f64]) -> f64 {
        interpolate(&self.bending_dofs, &self.hermite, q)
    }

    /// Longitudinal displacement u (+X) at the point.
    pub fn longitudinal(&self, q: &[f64]) -> f64 {
        interpolate(&self.axial_dofs, &self.linear, q)
    }

    /// Curvature w'' (1/m) at the point.
    pub fn curvature(&self, q: &[f64]) -> f64 {
        interpolate(&self.bending_dofs, &self.curvature, q)
    }

    /// Adds a point force (`fz` along Z up, `fx` along +X, N) to the nodal load vector `f`
    /// through the shape functions (Eq. 25: `{f} = [T2]ᵀ F`).
    pub fn add_force(&self, fz: f64, fx: f64, f: &mut [f64]) {
        scatter(&self.bending_dofs, &self.hermite, fz, f);
        scatter(&self.axial_dofs, &self.linear, fx, f);
    }
}

fn interpolate<const N: usize>(dofs: &[Option<usize>; N], shape: &[f64; N], q: &[f64]) -> f64 {
    dofs.iter()
        .zip(shape)
        .filter_map(|(dof, n)| dof.map(|i| n * q[i]))
        .sum()
}

fn scatter<const N: usize>(dofs: &[Option<usize>; N], shape: &[f64; N], force: f64, f: &mut [f64]) {
    for (dof, n) in dofs.iter().zip(shape) {
        if let Some(i) = *dof {
            f[i] += n * force;
        }
    }
}

/// Newmark integration of `M·ä + C·ḋ + K·d = f(t)` for the bridge alone, with Rayleigh
/// damping `C = a·M + b·K`; the effective matrix `(1 + c_c·b)·K + (c_m + c_c·a)·M` is
/// factorized once.
#[derive(Debug)]
pub struct BridgeIntegrator {
    matrices: BridgeMatrices,
    rayleigh: Rayleigh,
    effective: Cholesky,
    mass_factor: Cholesky,
    coefficients: NewmarkCoefficients,
    /// Displacements of the free DOFs at the last committed step (m, rad).
    pub d: Vec<f64>,
    /// Velocities of the free DOFs at the last committed step (m/s, rad/s).
    pub v: Vec<f64>,
    /// Accelerations of the free DOFs at the last committed step (m/s², rad/s²).
    pub a: Vec<f64>,
    a_start: Vec<f64>,
    history: Vec<f64>,
    mass_predictor: Vec<f64>,
    stiffness_predictor: Vec<f64>,
    trial: Vec<f64>,
}

impl BridgeIntegrator {
    /// Assembles the bridge of `mesh`, sets Rayleigh damping from `config.damping_ratio` on the
    /// first two natural frequencies (none when the ratio is 0), and factorizes the effective
    /// matrix. The bridge starts unloaded and at rest.
    pub fn new(
        mesh: &Mesh,
        config: &BridgeConfig,
        coefficients: NewmarkCoefficients,
    ) -> Result<Self, PhysicsError> {
        let matrices = BridgeMatrices::assemble(mesh);
        let rayleigh = if config.damping_ratio > 0.0 {
            let omega = natural_frequencies(&matrices, 2)?;
            Rayleigh::from_two_frequencies(config.damping_ratio, omega[0], omega[1])
        } else {
            Rayleigh::default()
        };
        let c = &coefficients;
        let lower = matrices.combined_lower(
            1.0 + c.damping * rayleigh.stiffness,
            c.mass + c.damping * rayleigh.mass,
        );
        let n = mesh.n_free;
        let effective = Cholesky::new(n, &lower, "bridge effective")?;
        let mass_lower: Vec<_> = matrices.mass.lower_entries().collect();
        let mass_factor = Cholesky::new(n, &mass_lower, "bridge mass")?;
        Ok(BridgeIntegrator {
            matrices,
            rayleigh,
            effective,
            mass_factor,
            coefficients,
            d: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            a_start: vec![0.0; n],
            history: vec![0.0; n],
            mass_predictor: vec![0.0; n],
            stiffness_predictor: vec![0.0; n],
            trial: vec![0.0; n],
        })
    }

    /// The Rayleigh coefficients in use.
    pub fn rayleigh(&self) -> Rayleigh {
        self.rayleigh
    }

    /// Adds to the committed accelerations the jump `M⁻¹·f` of a load `f` that appears
    /// suddenly (a wheel on the deck at t = 0): the consistent start of Newmark's recursion.
    pub fn add_sudden_load(&mut self, loads: impl IntoIterator<Item = (DeckPoint, f64, f64)>) {
        self.acceleration_jump(loads);
        self.a
            .iter_mut()
            .zip(&self.history)
            .for_each(|(a, j)| *a += *j);
    }

    /// `M⁻¹·Σ Nᵀ F` for the point loads, in the history scratch.
    fn acceleration_jump(&mut self, loads: impl IntoIterator<Item = (DeckPoint, f64, f64)>) {
        self.history.iter_mut().for_each(|h| *h = 0.0);
        for (point, fz, fx) in loads {
            point.add_force(fz, fx, &mut self.history);
        }
        self.mass_factor.solve_in_place(&mut self.history);
    }

    /// Starts a step. `load_changes` are the load steps `(point, Δfz, Δfx)` of wheels crossing
    /// a deck end within the step, already weighted by `1 − 2θ` (θ dt after the step start):
    /// the start acceleration jumps by `M⁻¹` of them, which makes the trapezoidal rule's
    /// impulse over the step exact, `(1 − θ)·dt·ΔF`, instead of `dt/2·ΔF` (first order in
    /// the crossing time otherwise). Then the step's history `M·(p_m + a·p_c) + K·(b·p_c)`
    /// is formed with the predictors `p_m = c_m d + c_mv v + c_ma a`,
    /// `p_c = c_c d + c_cv v + c_ca a`.
    pub fn begin_step(&mut self, load_changes: impl IntoIterator<Item = (DeckPoint, f64, f64)>) {
        let mut load_changes = load_changes.into_iter().peekable();
        if load_changes.peek().is_some() {
            self.acceleration_jump(load_changes);
            for i in 0..self.a.len() {
                self.a_start[i] = self.a[i] + self.history[i];
            }
        } else {
            self.a_start.copy_from_slice(&self.a);
        }
        let c = &self.coefficients;
        let Rayleigh {
            mass: ray_m,
            stiffness: ray_k,
        } = self.rayleigh;
        for i in 0..self.d.len() {
            let (d, v, a) = (self.d[i], self.v[i], self.a_start[i]);
            let damping = c.damping_predictor(d, v, a);
            self.mass_predictor[i] = c.mass_predictor(d, v, a) + ray_m * damping;
            self.stiffness_predictor[i] = ray_k * damping;
        }
        self.history.iter_mut().for_each(|h| *h = 0.0);
        self.matrices
            .mass
            .mul_add(1.0, &self.mass_predictor, &mut self.history);
        if ray_k != 0.0 {
            self.matrices
                .stiffness
                .mul_add(1.0, &self.stiffness_predictor, &mut self.history);
        }
    }

    /// Solves the step for the end-of-step point loads `(point, fz up, fx)` and returns the
    /// trial displacements (kept until the next trial or commit).
    pub fn trial(&mut self, loads: impl IntoIterator<Item = (DeckPoint, f64, f64)>) -> &[f64] {
        self.trial.copy_from_slice(&self.history);
        for (point, fz, fx) in loads {
            point.add_force(fz, fx, &mut self.trial);
        }
        self.effective.solve_in_place(&mut self.trial);
        &self.trial
    }

    /// Accepts the last trial as the end-of-step state.
    pub fn commit(&mut self) {
        let c = &self.coefficients;
        for i in 0..self.d.len() {
            let (v1, a1) = c.update(self.d[i], self.v[i], self.a_start[i], self.trial[i]);
            self.d[i] = self.trial[i];
            self.v[i] = v1;
            self.a[i] = a1;
        }
    }
}
