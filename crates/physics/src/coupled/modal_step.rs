//! The bridge's part of a low-rank step in modal coordinates (see [`crate::modal`]): its
//! Newmark matrix `A = c_m·I + c_c·(a·I + b·Ω²) + Ω²` is diagonal, so the free response is a
//! division per mode, and the contact system is formed from the wheels' modal shape rows.
//!
//! The equations are those of [`super::low_rank`] with `A_b` diagonal and the columns of `U`
//! the rows `N Φ`: `x₀ = A⁻¹ (f − U g)`, `(I + F H) y = Uᵀ x₀ + F b` with `F = Uᵀ A⁻¹ U`,
//! `h = H y − b` and `x = x₀ − A⁻¹ U h`. Every column of U is dense over the modes, so F is
//! formed in full and the small system solved dense: O(m²·modes + m³) for m contacts.
use super::contact::{ContactShape, ContactSpec};
use super::contact_system::ContactCoupling;
use super::dense::{band_lu_solve_in_place, Band};
use super::operator::MAX_DISPLACEMENT;
use crate::damping::Rayleigh;
use crate::modal::ModalBasis;
use crate::modal_exact::ExactStep;
use crate::newmark::NewmarkCoefficients;
use crate::state::Dofs;

/// The constant data and scratch of the modal bridge for one step length.
#[derive(Debug)]
pub struct ModalStep {
    /// Per mode, the compliance to the end-of-step load: `1 / Aᵢ` (trapezoidal rule) or the
    /// exact step's `b₁`.
    inverse: Vec<f64>,
    /// Per mode, the exact step (`None` for a mode left to the trapezoidal rule), when the
    /// modes are stepped exactly.
    exact: Option<Vec<Option<ExactStep>>>,
    /// The trapezoidal rule's coefficients.
    coefficients: NewmarkCoefficients,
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
    /// `F`, then the system `I + F H` in full band storage, and its right-hand side.
    flexibility: Vec<f64>,
    system: Vec<f64>,
    /// `b = K Eᵀ A_v⁻¹ f_v`, on entry to [`ModalStep::correct`].
    pub b: Vec<f64>,
    /// The road displacements y of the contact system.
    pub y: Vec<f64>,
    h: Vec<f64>,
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
        let exact: Option<Vec<Option<ExactStep>>> = exact.map(|limit| {
            basis
                .omega
                .iter()
                .zip(&stiffness_damping)
                .map(|(w, bw2)| {
                    (w * co.dt <= limit).then(|| ExactStep::new(*w, rayleigh.mass + bw2, co.dt))
                })
                .collect()
        });
        let trapezoidal = |i: usize| {
            let (w, bw2) = (basis.omega[i], stiffness_damping[i]);
            1.0 / (co.mass + co.damping * (rayleigh.mass + bw2) + w * w)
        };
        let inverse = (0..r)
            .map(|i| match exact.as_ref().and_then(|e| e[i]) {
                Some(step) => step.b1,
                None => trapezoidal(i),
            })
            .collect();
        let m = contacts;
        let band = full_band(m);
        ModalStep {
            inverse,
            load_start: vec![0.0; if exact.is_some() { r } else { 0 }],
            free: vec![0.0; if exact.is_some() { r } else { 0 }],
            exact,
            coefficients: *co,
            stiffness_damping,
            rows: vec![0.0; m * r],
            scaled: vec![0.0; m * r],
            on_deck: vec![false; m],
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

    /// The free part of the step, scaled by `A` (so that [`ModalStep::free_response`] can add
    /// the contact loads before dividing), into `x`: `M·p_m' + b·Ω²·p_c` from the trapezoidal
    /// predictors (`predictor_mass` holds `p_m + a·p_c`, as for the finite-element bridge;
    /// M = I), or for exact steps the free end displacement over `b₁` (the modes left to the
    /// trapezoidal rule take their predictors there too).
    pub fn start(
        &mut self,
        basis: &ModalBasis,
        rayleigh: Rayleigh,
        bridge: &Dofs,
        predictors: (&[f64], &[f64]),
        x: &mut [f64],
    ) {
        let r = basis.modes();
        let (pm, pc) = predictors;
        let trapezoidal = |i: usize| pm[i] + self.stiffness_damping[i] * pc[i];
        match &self.exact {
            None => {
                for (i, x) in x.iter_mut().enumerate().take(r) {
                    *x = trapezoidal(i);
                }
            }
            Some(steps) => {
                for (i, step) in steps.iter().enumerate() {
                    let Some(step) = step else {
                        x[i] = trapezoidal(i);
                        continue;
                    };
                    let (q, v, a) = (bridge.d[i], bridge.v[i], bridge.a[i]);
                    let w2 = basis.omega[i] * basis.omega[i];
                    // The start load from the start state, so that the start accelerations'
                    // corrections (a deck-end crossing) raise it as they raise a.
                    let p0 = a + (rayleigh.mass + self.stiffness_damping[i]) * v + w2 * q;
                    self.load_start[i] = p0;
                    self.free[i] = step.free_displacement(q, v, p0);
                    x[i] = self.free[i] / step.b1;
                }
            }
        }
    }

    /// The free response `x₀ = A⁻¹ (x − U g)` in place, `x` from [`ModalStep::start`], with
    /// the contact loads `g = k·t + P`; also forms the contacts' modal rows from `shapes`.
    pub fn free_response(
        &mut self,
        basis: &ModalBasis,
        shapes: &[ContactShape],
        contacts: &[ContactSpec],
        targets: &[f64],
        x: &mut [f64],
    ) {
        let r = basis.modes();
        for (c, (shape, spec)) in shapes.iter().zip(contacts).enumerate() {
            self.on_deck[c] = shape.len > 0;
            let row = &mut self.rows[c * r..(c + 1) * r];
            if !self.on_deck[c] {
                continue;
            }
            basis.shape_row(shape, row);
            let g = spec.k * targets[c] + spec.static_force;
            for (x, p) in x.iter_mut().zip(row.iter()) {
                *x -= g * p;
            }
            for ((s, p), inv) in self.scaled[c * r..(c + 1) * r]
                .iter_mut()
                .zip(row.iter())
                .zip(&self.inverse)
            {
                *s = p * inv;
            }
        }
        for (x, inv) in x.iter_mut().zip(&self.inverse) {
            *x *= inv;
        }
    }

    /// Solves the contact system and applies the correction `x ← x₀ − A⁻¹ U h` in place (`x`
    /// holds x₀, [`ModalStep::b`] holds b); y is left in [`ModalStep::y`]. Returns false if
    /// the small system is singular.
    pub fn correct(&mut self, coupling: &ContactCoupling, x: &mut [f64]) -> bool {
        let m = self.on_deck.len();
        let r = self.inverse.len();
        if !self.on_deck.iter().any(|&d| d) {
            self.y.iter_mut().for_each(|y| *y = 0.0);
            return true;
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        // F[c][d] = (N Φ)_c · A⁻¹ (N Φ)_d, zero for a contact off the deck; y₀ = Uᵀ x₀.
        for c in 0..m {
            let row_c = &self.rows[c * r..(c + 1) * r];
            for d in 0..m {
                self.flexibility[c * m + d] = if self.on_deck[c] && self.on_deck[d] {
                    dot(row_c, &self.scaled[d * r..(d + 1) * r])
                } else {
                    0.0
                };
            }
            self.y[c] = if self.on_deck[c] { dot(row_c, x) } else { 0.0 };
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
            let h = self.h[c];
            for (x, s) in x.iter_mut().zip(&self.scaled[c * r..(c + 1) * r]) {
                *x -= h * s;
            }
        }
        true
    }

    /// For exact steps, moves the modes to the end displacements `x`: the end loads from
    /// `x = free + b₁·p₁`, the velocities from the exact step, the accelerations from the
    /// equations of motion. Returns the sum of the new accelerations (NaN when a displacement
    /// exceeds [`MAX_DISPLACEMENT`]), as the trapezoidal update does.
    pub fn exact_update(
        &self,
        basis: &ModalBasis,
        rayleigh: Rayleigh,
        bridge: &mut Dofs,
        x: &[f64],
    ) -> f64 {
        let Some(steps) = &self.exact else {
            return f64::NAN;
        };
        let (mut sum, mut largest) = (0.0, 0.0_f64);
        for (i, step) in steps.iter().enumerate() {
            let (d, v, a) = (bridge.d[i], bridge.v[i], bridge.a[i]);
            let (v1, a1) = match step {
                None => self.coefficients.update(d, v, a, x[i]),
                Some(step) => {
                    let p1 = (x[i] - self.free[i]) / step.b1;
                    let v1 = step.velocity(d, v, self.load_start[i], p1);
                    let w2 = basis.omega[i] * basis.omega[i];
                    (
                        v1,
                        p1 - (rayleigh.mass + self.stiffness_damping[i]) * v1 - w2 * x[i],
                    )
                }
            };
            (bridge.d[i], bridge.v[i], bridge.a[i]) = (x[i], v1, a1);
            sum += a1;
            largest = largest.max(x[i].abs());
        }
        if largest > MAX_DISPLACEMENT {
            f64::NAN
        } else {
            sum
        }
    }

    /// The road displacement `(N Φ)_c · q` under contact c for modal displacements `q` (the
    /// rows of the last [`ModalStep::free_response`]; zero off the deck).
    pub fn road(&self, c: usize, q: &[f64]) -> f64 {
        if !self.on_deck[c] {
            return 0.0;
        }
        let r = self.inverse.len();
        self.rows[c * r..(c + 1) * r]
            .iter()
            .zip(q)
            .map(|(p, q)| p * q)
            .sum()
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
