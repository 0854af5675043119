//! The bridge's part of a low-rank step in modal coordinates (see [`crate::modal`]): its
//! Newmark matrix `A = c_m·I + c_c·(a·I + b·Ω²) + Ω²` is diagonal, so the free response is a
//! division per mode, and the contact system is formed from the wheels' modal shape rows.
//!
//! The equations are those of [`super::low_rank`] with `A_b` diagonal and the columns of `U`
//! the rows `N Φ`: `x₀ = A⁻¹ (f − U g)`, `(I + F H) y = Uᵀ x₀ + F b` with `F = Uᵀ A⁻¹ U`,
//! `h = H y − b` and `x = x₀ − A⁻¹ U h`. Every column of U is dense over the modes, so F is
//! formed in full and the small system solved dense: O(m²·modes + m³) for m contacts. `x₀` is
//! never formed apart (`Uᵀ x₀ = Uᵀ A⁻¹ f − F g`, and `x = A⁻¹ f − A⁻¹ U (g + h)` in one pass),
//! and the road displacements at the end of the step are `y` itself (`y = y₀ − F h = Uᵀ x`).
use super::contact::{ContactShape, ContactSpec};
use super::contact_system::ContactCoupling;
use super::dense::{band_lu_solve_in_place, Band};
use super::operator::divergence_check;
use crate::damping::Rayleigh;
use crate::modal::{dot, ModalBasis};
use crate::modal_exact::ExactStep;
use crate::newmark::NewmarkCoefficients;
use crate::state::Dofs;

/// The constant data and scratch of the modal bridge for one step length.
#[derive(Debug)]
pub struct ModalStep {
    /// Per mode, the compliance to the end-of-step load: `1 / Aᵢ` (trapezoidal rule) or the
    /// exact step's `b₁`.
    inverse: Vec<f64>,
    /// The exact steps of the modes that take one, when the modes are stepped exactly.
    exact: Option<ExactModes>,
    /// The trapezoidal rule's coefficients.
    coefficients: NewmarkCoefficients,
    /// The mass-proportional damping `a` (1/s).
    rayleigh_mass: f64,
    /// Per mode, the start load p₀ and the end displacement's free part (exact steps only).
    load_start: Vec<f64>,
    free: Vec<f64>,
    /// `b·ωᵢ²`: the stiffness-proportional damping per mode.
    stiffness_damping: Vec<f64>,
    /// Per contact, its shape row over the modes (contact after contact).
    rows: Vec<f64>,
    /// Per contact, `A⁻¹` times its row.
    scaled: Vec<f64>,
    /// Per contact, whether it is on the deck this step.
    on_deck: Vec<bool>,
    /// Per contact, its load `g = k·t + P` on the bridge this step.
    loads: Vec<f64>,
    /// `F`, then the system `I + F H` in full band storage, and its right-hand side.
    flexibility: Vec<f64>,
    system: Vec<f64>,
    /// `b = K Eᵀ A_v⁻¹ f_v`, on entry to [`ModalStep::correct`].
    pub b: Vec<f64>,
    /// The road displacements y of the contact system.
    pub y: Vec<f64>,
    h: Vec<f64>,
}

/// The exact steps ([`ExactStep`]) of the modes that take one, their coefficients side by side
/// (so that the loops over them are straight and vectorize): the modes `0..len()`, since the
/// basis is ascending and a mode takes its exact step when its ω·dt is within the limit. The
/// loops of [`ModalStep::start`] and [`ModalStep::exact_update`] are
/// [`ExactStep::free_displacement`] and [`ExactStep::velocity`] written out over these columns.
#[derive(Debug)]
struct ExactModes {
    a_qq: Vec<f64>,
    a_qv: Vec<f64>,
    a_vq: Vec<f64>,
    a_vv: Vec<f64>,
    b0: Vec<f64>,
    c0: Vec<f64>,
    c1: Vec<f64>,
    /// `1 / b₁`: a product in the step where a division would cost more.
    stiffness: Vec<f64>,
    /// ω².
    w2: Vec<f64>,
    /// The damping term `a + b·ω²` (2ζω).
    damping: Vec<f64>,
}

impl ExactModes {
    fn new(steps: &[ExactStep], omega: &[f64], damping: &[f64]) -> ExactModes {
        let take = |f: fn(&ExactStep) -> f64| steps.iter().map(f).collect();
        ExactModes {
            a_qq: take(|s| s.a_qq),
            a_qv: take(|s| s.a_qv),
            a_vq: take(|s| s.a_vq),
            a_vv: take(|s| s.a_vv),
            b0: take(|s| s.b0),
            c0: take(|s| s.c0),
            c1: take(|s| s.c1),
            stiffness: steps.iter().map(|s| 1.0 / s.b1).collect(),
            w2: omega[..steps.len()].iter().map(|w| w * w).collect(),
            damping: damping[..steps.len()].to_vec(),
        }
    }

    fn len(&self) -> usize {
        self.a_qq.len()
    }
}

impl ModalStep {
    /// The diagonal Newmark matrix of `basis` for the coefficients `co`, and scratch for
    /// `contacts` contacts.
    pub fn new(
        basis: &ModalBasis,
        co: &NewmarkCoefficients,
        rayleigh: Rayleigh,
        contacts: usize,
        exact: Option<f64>,
    ) -> ModalStep {
        let r = basis.modes();
        let stiffness_damping: Vec<f64> = basis
            .omega
            .iter()
            .map(|w| rayleigh.stiffness * w * w)
            .collect();
        let damping: Vec<f64> = stiffness_damping
            .iter()
            .map(|bw2| rayleigh.mass + bw2)
            .collect();
        let steps: Vec<ExactStep> = match exact {
            Some(limit) => basis
                .omega
                .iter()
                .zip(&damping)
                .take_while(|(w, _)| *w * co.dt <= limit)
                .map(|(w, c)| ExactStep::new(*w, *c, co.dt))
                .collect(),
            None => Vec::new(),
        };
        let trapezoidal = |i: usize| {
            let w = basis.omega[i];
            1.0 / (co.mass + co.damping * damping[i] + w * w)
        };
        let inverse: Vec<f64> = (0..r)
            .map(|i| steps.get(i).map_or_else(|| trapezoidal(i), |step| step.b1))
            .collect();
        let exact = exact.map(|_| ExactModes::new(&steps, &basis.omega, &damping));
        let m = contacts;
        let band = full_band(m);
        ModalStep {
            inverse,
            load_start: vec![0.0; steps.len()],
            free: vec![0.0; steps.len()],
            exact,
            coefficients: *co,
            rayleigh_mass: rayleigh.mass,
            stiffness_damping,
            rows: vec![0.0; m * r],
            scaled: vec![0.0; m * r],
            on_deck: vec![false; m],
            loads: vec![0.0; m],
            flexibility: vec![0.0; m * m],
            system: vec![0.0; m * band.width()],
            b: vec![0.0; m],
            y: vec![0.0; m],
            h: vec![0.0; m],
        }
    }

    /// Whether the modes are stepped exactly ([`ExactStep`]) rather than by the trapezoidal
    /// rule.
    pub fn is_exact(&self) -> bool {
        self.exact.is_some()
    }

    /// The free part of the step, scaled by `A` (so that [`ModalStep::correct`] can add the
    /// contact loads before dividing), into `x`: for the modes stepped exactly the free end
    /// displacement over `b₁`, for the others `M·p_m' + b·Ω²·p_c` from the trapezoidal
    /// predictors (`p_m' = p_m + a·p_c` as for the finite-element bridge; M = I).
    pub fn start(&mut self, bridge: &Dofs, x: &mut [f64]) {
        let r = x.len();
        let (d, v, a) = (&bridge.d[..r], &bridge.v[..r], &bridge.a[..r]);
        let n = self.exact.as_ref().map_or(0, ExactModes::len);
        if let Some(e) = &self.exact {
            // Sliced to one length, so that the loop runs without bounds checks.
            let (a_qq, a_qv, b0) = (&e.a_qq[..n], &e.a_qv[..n], &e.b0[..n]);
            let (damping, w2, stiffness) = (&e.damping[..n], &e.w2[..n], &e.stiffness[..n]);
            let (load_start, free, x) =
                (&mut self.load_start[..n], &mut self.free[..n], &mut x[..n]);
            for i in 0..n {
                // The start load from the start state, so that the start accelerations'
                // corrections (a deck-end crossing) raise it as they raise a.
                let p0 = a[i] + damping[i] * v[i] + w2[i] * d[i];
                load_start[i] = p0;
                free[i] = a_qq[i] * d[i] + a_qv[i] * v[i] + b0[i] * p0;
                x[i] = free[i] * stiffness[i];
            }
        }
        let co = &self.coefficients;
        let damping = &self.stiffness_damping[..r];
        for i in n..r {
            let pc = co.damping_predictor(d[i], v[i], a[i]);
            let pm = co.mass_predictor(d[i], v[i], a[i]) + self.rayleigh_mass * pc;
            x[i] = pm + damping[i] * pc;
        }
    }

    /// Forms the contacts' modal rows from `shapes`, the rows scaled by `A⁻¹`, the flexibility
    /// `F` and `y₀ = Uᵀ x₀` of the free response `x₀ = A⁻¹ (x − U g)` with the contact loads
    /// `g = k·t + P`, `x` from [`ModalStep::start`]. `x` is left as it is: x₀ is never formed
    /// apart, [`ModalStep::correct`] forms `x₀ − A⁻¹ U h` in one pass, and `y₀ = Uᵀ A⁻¹ x − F g`
    /// reads nothing more than the rows.
    pub fn free_response(
        &mut self,
        basis: &ModalBasis,
        shapes: &[ContactShape],
        contacts: &[ContactSpec],
        targets: &[f64],
        x: &[f64],
    ) {
        let r = basis.modes();
        let m = self.on_deck.len();
        for (c, (shape, spec)) in shapes.iter().zip(contacts).enumerate() {
            self.on_deck[c] = shape.len > 0;
            self.loads[c] = spec.k * targets[c] + spec.static_force;
            self.y[c] = 0.0;
            if !self.on_deck[c] {
                continue;
            }
            let row = &mut self.rows[c * r..(c + 1) * r];
            basis.shape_row(shape, row);
            let scaled = &mut self.scaled[c * r..(c + 1) * r];
            for ((s, p), inv) in scaled.iter_mut().zip(row.iter()).zip(&self.inverse) {
                *s = p * inv;
            }
            self.y[c] = dot(scaled, x);
        }
        // F[c][d] = (N Φ)_c · A⁻¹ (N Φ)_d, zero for a contact off the deck (symmetric: the
        // upper triangle is formed, the lower copied).
        for c in 0..m {
            let row_c = &self.rows[c * r..(c + 1) * r];
            for d in c..m {
                let f = if self.on_deck[c] && self.on_deck[d] {
                    dot(row_c, &self.scaled[d * r..(d + 1) * r])
                } else {
                    0.0
                };
                self.flexibility[c * m + d] = f;
                self.flexibility[d * m + c] = f;
            }
        }
        for c in (0..m).filter(|&c| self.on_deck[c]) {
            let f = &self.flexibility[c * m..(c + 1) * m];
            self.y[c] -= dot(f, &self.loads);
        }
    }

    /// Solves the contact system and forms the end displacements `x ← A⁻¹ x − A⁻¹ U (g + h)`
    /// in place (`x` as from [`ModalStep::start`], [`ModalStep::b`] holds b); y is left in
    /// [`ModalStep::y`]. Returns false if the small system is singular.
    pub fn correct(&mut self, coupling: &ContactCoupling, x: &mut [f64]) -> bool {
        let m = self.on_deck.len();
        let r = self.inverse.len();
        for (x, inv) in x.iter_mut().zip(&self.inverse) {
            *x *= inv;
        }
        if !self.on_deck.iter().any(|&d| d) {
            self.y.iter_mut().for_each(|y| *y = 0.0);
            return true;
        }
        // I + F H and y₀ + F b.
        let band = full_band(m);
        self.system.iter_mut().for_each(|s| *s = 0.0);
        for c in 0..m {
            self.system[band.index(c, c)] = 1.0;
            for d in 0..m {
                let f = self.flexibility[c * m + d];
                if f == 0.0 {
                    continue;
                }
                for (e, value) in coupling.row(d) {
                    self.system[band.index(c, e)] += f * value;
                }
                self.y[c] += f * self.b[d];
            }
        }
        if !band_lu_solve_in_place(&mut self.system, band, &mut self.y) {
            return false;
        }
        for (c, h) in self.h.iter_mut().enumerate() {
            *h = coupling.row(c).map(|(d, v)| v * self.y[d]).sum::<f64>() - self.b[c];
        }
        for c in (0..m).filter(|&c| self.on_deck[c]) {
            let load = self.loads[c] + self.h[c];
            for (x, s) in x.iter_mut().zip(&self.scaled[c * r..(c + 1) * r]) {
                *x -= load * s;
            }
        }
        true
    }

    /// For exact steps, moves the modes to the end displacements `x`: the end loads from
    /// `x = free + b₁·p₁`, the velocities from the exact step, the accelerations from the
    /// equations of motion. Returns the sum of the new accelerations (NaN when a displacement
    /// exceeds [`super::operator::MAX_DISPLACEMENT`]), as the trapezoidal update does.
    pub fn exact_update(&self, bridge: &mut Dofs, x: &[f64]) -> f64 {
        let Some(e) = &self.exact else {
            return f64::NAN;
        };
        let r = x.len();
        let (d, v, a) = (&mut bridge.d[..r], &mut bridge.v[..r], &mut bridge.a[..r]);
        let n = e.len();
        // Sliced to one length, so that the loop runs without bounds checks.
        let (a_vq, a_vv, c0, c1) = (&e.a_vq[..n], &e.a_vv[..n], &e.c0[..n], &e.c1[..n]);
        let (damping, w2, stiffness) = (&e.damping[..n], &e.w2[..n], &e.stiffness[..n]);
        let (load_start, free) = (&self.load_start[..n], &self.free[..n]);
        for i in 0..n {
            let p1 = (x[i] - free[i]) * stiffness[i];
            let v1 = a_vq[i] * d[i] + a_vv[i] * v[i] + c0[i] * load_start[i] + c1[i] * p1;
            let a1 = p1 - damping[i] * v1 - w2[i] * x[i];
            (d[i], v[i], a[i]) = (x[i], v1, a1);
        }
        for i in n..r {
            let (v1, a1) = self.coefficients.update(d[i], v[i], a[i], x[i]);
            (d[i], v[i], a[i]) = (x[i], v1, a1);
        }
        divergence_check(bridge)
    }

    /// The road displacement `(N Φ)_c · q` under contact c at the end of the step, zero off
    /// the deck: the contact system's `y`, since `y = y₀ − F h = Uᵀ (x₀ − A⁻¹ U h)`.
    pub fn road(&self, c: usize) -> f64 {
        if self.on_deck[c] {
            self.y[c]
        } else {
            0.0
        }
    }
}

/// A band that holds the whole of an `m × m` matrix.
fn full_band(m: usize) -> Band {
    let w = m.saturating_sub(1);
    Band {
        n: m,
        lower: w,
        upper: w,
    }
}
