//! The bridge's part of a low-rank step in modal coordinates (see [`crate::modal`]): its
//! Newmark matrix `A = c_m·I + c_c·(a·I + b·Ω²) + Ω²` is diagonal, so the free response is a
//! division per mode, and the contact system is formed from the wheels' modal shape rows.
//!
//! The equations are those of [`super::low_rank`] with `A_b` diagonal and the columns of `U`
//! the rows `N Φ`: `x₀ = A⁻¹ (f − U g)`, `(I + F H) y = Uᵀ x₀ + F b` with `F = Uᵀ A⁻¹ U`,
//! `h = H y − b` and `x = x₀ − A⁻¹ U h`. Every column of U is dense over the modes, so the
//! small system is dense and solved so. `x₀` is never formed apart: with the free end
//! displacement `q_free = A⁻¹ f`, `Uᵀ x₀ = Uᵀ q_free − F g`, and the end displacement is
//! `q_free + A⁻¹ p₁` with the end modal load `p₁ = −U (g + h)`, formed once the small system
//! is solved; the road displacements at the end of the step are `y` itself (`y = y₀ − F h = Uᵀ x`).
//!
//! F costs a product over the modes per pair of contacts, or, on a deck of at most
//! [`DECK_FLEXIBILITY_UP_TO`] DOFs, a few products per pair from the deck's nodal flexibility
//! `Φ A⁻¹ Φᵀ` formed with the operator (example 2: 57 DOFs, 26 kB). The two give the same F to
//! round-off (`the_deck_flexibility_gives_the_step_of_the_products_over_the_modes`).
use super::contact::{ContactShape, ContactSpec};
use super::contact_system::ContactCoupling;
use super::dense::lu_solve_in_place;
use super::operator::divergence_check;
use crate::damping::Rayleigh;
use crate::modal::{dot, weighted_dot, ModalBasis};
use crate::modal_exact::ExactStep;
use crate::newmark::NewmarkCoefficients;
use crate::state::Dofs;

/// The most deck DOFs for which a step operator keeps the deck's nodal flexibility
/// ([`DeckFlexibility`]): 256 DOFs are 512 kB, within L2, and about 3·10⁷ multiply-adds to
/// build at 1000 modes.
pub const DECK_FLEXIBILITY_UP_TO: usize = 256;

/// The constant data and scratch of the modal bridge for one step length.
///
/// A step takes four passes over the modes: the free end displacement
/// ([`ModalStep::start`]), the contacts' shape rows with their products with it
/// ([`ModalStep::free_response`]), the end modal load of the contact forces
/// ([`ModalStep::correct`]) and the update ([`ModalStep::update`]). With the deck's nodal
/// flexibility kept, the contacts' flexibility `F` costs a few products per pair of contacts
/// instead of a product over the modes.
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
    /// `b·ωᵢ²`: the stiffness-proportional damping per mode.
    stiffness_damping: Vec<f64>,
    /// The deck's nodal flexibility, if kept.
    deck: Option<DeckFlexibility>,
    /// Per mode, the end displacement without the contact loads.
    free: Vec<f64>,
    /// Per mode, the end modal load of the contact forces, `p₁ = −Σ_c (g_c + h_c)·(N Φ)_c`.
    load: Vec<f64>,
    /// Per contact, its shape row over the modes (contact after contact).
    rows: Vec<f64>,
    /// Without the deck's flexibility, per contact `A⁻¹` times its row (F from products of
    /// two streams, m of these passes against m² products).
    scaled: Vec<f64>,
    /// Per contact, whether it is on the deck this step.
    on_deck: Vec<bool>,
    /// Per contact, its load `g = k·t + P` on the bridge this step.
    loads: Vec<f64>,
    /// Per contact, the places of its shape's DOFs among the deck's (with the deck's
    /// flexibility).
    places: Vec<[usize; 4]>,
    /// Per contact, its row of H over the contacts from the first to the last it reaches (its
    /// car's): that first contact and the row.
    coupling: Vec<(usize, Vec<f64>)>,
    /// `F`, then the system `I + F H` (row-major), and its right-hand side.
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
/// basis is ascending and a mode takes its exact step when its ω·dt is within the limit.
///
/// The start load is the equation of motion at the start, `p₀ = a₀ + (a + b·ω²)·v₀ + ω²·q₀`
/// (so that the start accelerations' corrections at a deck-end crossing raise it as they raise
/// a₀), and it enters [`ExactStep::free_displacement`] and [`ExactStep::velocity`] through
/// those three: `q_free = (a_qq + b₀ω²)·q₀ + (a_qv + b₀·2ζω)·v₀ + b₀·a₀`, and the same with
/// c₀ for the velocity.
#[derive(Debug)]
struct ExactModes {
    free_q: Vec<f64>,
    free_v: Vec<f64>,
    free_a: Vec<f64>,
    velocity_q: Vec<f64>,
    velocity_v: Vec<f64>,
    velocity_a: Vec<f64>,
    velocity_p: Vec<f64>,
    /// ω².
    w2: Vec<f64>,
    /// The damping term `a + b·ω²` (2ζω).
    damping: Vec<f64>,
}

impl ExactModes {
    fn new(steps: &[ExactStep], omega: &[f64], damping: &[f64]) -> ExactModes {
        let w2: Vec<f64> = omega[..steps.len()].iter().map(|w| w * w).collect();
        let damping = damping[..steps.len()].to_vec();
        let take = |f: &dyn Fn(&ExactStep, f64, f64) -> f64| {
            steps
                .iter()
                .zip(&w2)
                .zip(&damping)
                .map(|((s, w2), c)| f(s, *w2, *c))
                .collect()
        };
        ExactModes {
            free_q: take(&|s, w2, _| s.a_qq + s.b0 * w2),
            free_v: take(&|s, _, c| s.a_qv + s.b0 * c),
            free_a: take(&|s, _, _| s.b0),
            velocity_q: take(&|s, w2, _| s.a_vq + s.c0 * w2),
            velocity_v: take(&|s, _, c| s.a_vv + s.c0 * c),
            velocity_a: take(&|s, _, _| s.c0),
            velocity_p: take(&|s, _, _| s.c1),
            w2,
            damping,
        }
    }

    fn len(&self) -> usize {
        self.w2.len()
    }
}

/// The deck's nodal flexibility to the end-of-step load, `G = Φ B Φᵀ` over the deck's DOFs
/// (B the modes' compliances, [`ModalStep`]'s `inverse`): the flexibility of two contacts is
/// `F_cd = Σ_kl w_ck·w_dl·G[k, l]` over their shapes' entries.
#[derive(Debug)]
struct DeckFlexibility {
    /// Per bridge DOF, its place among the deck's DOFs (`u32::MAX` for a pier's).
    place: Vec<u32>,
    /// Row-major, of order `order`.
    values: Vec<f64>,
    order: usize,
}

impl DeckFlexibility {
    fn new(basis: &ModalBasis, inverse: &[f64], deck_dofs: &[usize]) -> DeckFlexibility {
        let order = deck_dofs.len();
        let mut place = vec![u32::MAX; basis.row_count()];
        for (k, &dof) in deck_dofs.iter().enumerate() {
            place[dof] = k as u32;
        }
        let mut values = vec![0.0; order * order];
        for (k, &dk) in deck_dofs.iter().enumerate() {
            let row_k = basis.row(dk);
            for (l, &dl) in deck_dofs.iter().enumerate().skip(k) {
                let g = weighted_dot(row_k, inverse, basis.row(dl));
                values[k * order + l] = g;
                values[l * order + k] = g;
            }
        }
        DeckFlexibility {
            place,
            values,
            order,
        }
    }

    /// The places among the deck's DOFs of `shape`'s.
    fn places(&self, shape: &ContactShape) -> [usize; 4] {
        let mut places = [0; 4];
        for (p, &dof) in places.iter_mut().zip(&shape.dofs[..shape.len]) {
            *p = self.place[dof] as usize;
        }
        places
    }

    /// `F_cd` of two contacts on the deck, from their shapes and places.
    fn pair(&self, c: (&ContactShape, &[usize; 4]), d: (&ContactShape, &[usize; 4])) -> f64 {
        let mut f = 0.0;
        for (&w_c, &p_c) in c.0.weights[..c.0.len].iter().zip(c.1) {
            let g = &self.values[p_c * self.order..(p_c + 1) * self.order];
            let mut s = 0.0;
            for (&w_d, &p_d) in d.0.weights[..d.0.len].iter().zip(d.1) {
                s += w_d * g[p_d];
            }
            f += w_c * s;
        }
        f
    }
}

impl ModalStep {
    /// The diagonal Newmark matrix of `basis` for the coefficients `co`, and scratch for the
    /// contacts of `coupling` (whose rows it keeps dense over each car's contacts). With `deck_dofs` (the DOFs a contact's shape can reach) the deck's
    /// nodal flexibility is kept, for an operator that takes many steps.
    pub fn new(
        basis: &ModalBasis,
        co: &NewmarkCoefficients,
        rayleigh: Rayleigh,
        coupling: &ContactCoupling,
        exact: Option<f64>,
        deck_dofs: Option<&[usize]>,
    ) -> ModalStep {
        let m = coupling.len();
        let coupling = (0..m).map(|c| coupling.row_span(c)).collect();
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
        let deck = deck_dofs.map(|dofs| DeckFlexibility::new(basis, &inverse, dofs));
        let scaled = match deck {
            Some(_) => Vec::new(),
            None => vec![0.0; m * r],
        };
        ModalStep {
            inverse,
            exact,
            coefficients: *co,
            rayleigh_mass: rayleigh.mass,
            stiffness_damping,
            deck,
            free: vec![0.0; r],
            load: vec![0.0; r],
            rows: vec![0.0; m * r],
            scaled,
            on_deck: vec![false; m],
            loads: vec![0.0; m],
            places: vec![[0; 4]; m],
            coupling,
            flexibility: vec![0.0; m * m],
            system: vec![0.0; m * m],
            b: vec![0.0; m],
            y: vec![0.0; m],
            h: vec![0.0; m],
        }
    }

    /// The free end displacement of every mode from the start state: for the modes stepped
    /// exactly [`ExactStep::free_displacement`], for the others `A⁻¹ (M·p_m' + b·Ω²·p_c)` from
    /// the trapezoidal predictors (`p_m' = p_m + a·p_c` as for the finite-element bridge;
    /// M = I).
    pub fn start(&mut self, bridge: &Dofs) {
        let r = self.free.len();
        let (d, v, a) = (&bridge.d[..r], &bridge.v[..r], &bridge.a[..r]);
        let n = self.exact.as_ref().map_or(0, ExactModes::len);
        let free = &mut self.free[..r];
        if let Some(e) = &self.exact {
            // Sliced to one length, so that the loop runs without bounds checks.
            let (fq, fv, fa) = (&e.free_q[..n], &e.free_v[..n], &e.free_a[..n]);
            for i in 0..n {
                free[i] = fq[i] * d[i] + fv[i] * v[i] + fa[i] * a[i];
            }
        }
        let co = &self.coefficients;
        let (damping, inverse) = (&self.stiffness_damping[..r], &self.inverse[..r]);
        for i in n..r {
            let pc = co.damping_predictor(d[i], v[i], a[i]);
            let pm = co.mass_predictor(d[i], v[i], a[i]) + self.rayleigh_mass * pc;
            free[i] = inverse[i] * (pm + damping[i] * pc);
        }
    }

    /// Forms the contacts' modal rows from `shapes`, the flexibility `F` and the road
    /// displacements of the free response `y₀ = Uᵀ (q_free − A⁻¹ U g)` with the contact loads
    /// `g = k·t + P`.
    pub fn free_response(
        &mut self,
        basis: &ModalBasis,
        shapes: &[ContactShape],
        contacts: &[ContactSpec],
        targets: &[f64],
    ) {
        let r = basis.modes();
        let m = self.on_deck.len();
        for (c, (shape, spec)) in shapes.iter().zip(contacts).enumerate() {
            self.on_deck[c] = shape.len > 0;
            self.loads[c] = spec.k * targets[c] + spec.static_force;
            self.y[c] = if self.on_deck[c] {
                basis.shape_row_dot(shape, &mut self.rows[c * r..(c + 1) * r], &self.free)
            } else {
                0.0
            };
            match (&self.deck, self.on_deck[c]) {
                (_, false) => {}
                (Some(deck), true) => self.places[c] = deck.places(shape),
                (None, true) => {
                    let row = &self.rows[c * r..(c + 1) * r];
                    let scaled = &mut self.scaled[c * r..(c + 1) * r];
                    for ((s, p), inv) in scaled.iter_mut().zip(row).zip(&self.inverse) {
                        *s = p * inv;
                    }
                }
            }
        }
        // F[c][d] = (N Φ)_c · A⁻¹ (N Φ)_d, zero for a contact off the deck (symmetric: the
        // upper triangle is formed, the lower copied).
        for c in 0..m {
            let row_c = &self.rows[c * r..(c + 1) * r];
            for d in c..m {
                let f = match (&self.deck, self.on_deck[c] && self.on_deck[d]) {
                    (_, false) => 0.0,
                    (Some(deck), true) => {
                        deck.pair((&shapes[c], &self.places[c]), (&shapes[d], &self.places[d]))
                    }
                    (None, true) => dot(row_c, &self.scaled[d * r..(d + 1) * r]),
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

    /// Solves the contact system ([`ModalStep::b`] holds b) and forms the end modal load
    /// `p₁ = −Σ_c (g_c + h_c)·(N Φ)_c`; y is left in [`ModalStep::y`]. Returns false if the
    /// small system is singular.
    pub fn correct(&mut self) -> bool {
        let m = self.on_deck.len();
        let r = self.inverse.len();
        self.load.iter_mut().for_each(|p| *p = 0.0);
        if !self.on_deck.iter().any(|&d| d) {
            self.y.iter_mut().for_each(|y| *y = 0.0);
            return true;
        }
        // I + F H and y₀ + F b.
        self.system.iter_mut().for_each(|s| *s = 0.0);
        for c in 0..m {
            let row = &mut self.system[c * m..(c + 1) * m];
            row[c] = 1.0;
            for d in 0..m {
                let f = self.flexibility[c * m + d];
                if f == 0.0 {
                    continue;
                }
                let (first, coupling) = &self.coupling[d];
                for (x, value) in row[*first..*first + coupling.len()]
                    .iter_mut()
                    .zip(coupling)
                {
                    *x += f * value;
                }
                self.y[c] += f * self.b[d];
            }
        }
        if !lu_solve_in_place(&mut self.system, m, &mut self.y) {
            return false;
        }
        for ((h, (first, coupling)), b) in self.h.iter_mut().zip(&self.coupling).zip(&self.b) {
            let y = &self.y[*first..*first + coupling.len()];
            *h = coupling.iter().zip(y).map(|(v, y)| v * y).sum::<f64>() - b;
        }
        // The rows of the contacts on the deck, four to a pass.
        let mut pending = [(0usize, 0.0f64); 4];
        let mut count = 0;
        for c in (0..m).filter(|&c| self.on_deck[c]) {
            pending[count] = (c, -(self.loads[c] + self.h[c]));
            count += 1;
            if count == 4 {
                add_rows(&self.rows, r, &pending, &mut self.load);
                count = 0;
            }
        }
        if count > 0 {
            add_rows(&self.rows, r, &pending[..count], &mut self.load);
        }
        true
    }

    /// Moves the modes to the end of the step: the end displacements `q_free + A⁻¹ p₁`, the
    /// velocities (and accelerations) from the exact step and the equations of motion, or from
    /// the trapezoidal rule. Returns the sum of the new accelerations (NaN when a displacement
    /// exceeds [`super::operator::MAX_DISPLACEMENT`]), as the finite-element update does.
    pub fn update(&self, bridge: &mut Dofs) -> f64 {
        let r = self.free.len();
        let (d, v, a) = (&mut bridge.d[..r], &mut bridge.v[..r], &mut bridge.a[..r]);
        let (free, load, inverse) = (&self.free[..r], &self.load[..r], &self.inverse[..r]);
        let n = self.exact.as_ref().map_or(0, ExactModes::len);
        if let Some(e) = &self.exact {
            // Sliced to one length, so that the loop runs without bounds checks.
            let (vq, vv, va, vp) = (
                &e.velocity_q[..n],
                &e.velocity_v[..n],
                &e.velocity_a[..n],
                &e.velocity_p[..n],
            );
            let (damping, w2) = (&e.damping[..n], &e.w2[..n]);
            for i in 0..n {
                let p1 = load[i];
                let q1 = free[i] + inverse[i] * p1;
                let v1 = vq[i] * d[i] + vv[i] * v[i] + va[i] * a[i] + vp[i] * p1;
                let a1 = p1 - damping[i] * v1 - w2[i] * q1;
                (d[i], v[i], a[i]) = (q1, v1, a1);
            }
        }
        for i in n..r {
            let q1 = free[i] + inverse[i] * load[i];
            let (v1, a1) = self.coefficients.update(d[i], v[i], a[i], q1);
            (d[i], v[i], a[i]) = (q1, v1, a1);
        }
        divergence_check(bridge)
    }

    /// The road displacement `(N Φ)_c · q` under contact c at the end of the step, zero off
    /// the deck: the contact system's `y`, since `y = y₀ − F h = Uᵀ q₁`.
    pub fn road(&self, c: usize) -> f64 {
        if self.on_deck[c] {
            self.y[c]
        } else {
            0.0
        }
    }
}

/// Adds `Σ w·row_c` over up to four `(c, w)` to `out`, in one pass.
fn add_rows(rows: &[f64], r: usize, terms: &[(usize, f64)], out: &mut [f64]) {
    let row = |c: usize| &rows[c * r..(c + 1) * r];
    let out = &mut out[..r];
    match *terms {
        [(c0, w0), (c1, w1), (c2, w2), (c3, w3)] => {
            let (r0, r1, r2, r3) = (row(c0), row(c1), row(c2), row(c3));
            for i in 0..r {
                out[i] += w0 * r0[i] + w1 * r1[i] + w2 * r2[i] + w3 * r3[i];
            }
        }
        _ => {
            for &(c, w) in terms {
                for (o, p) in out.iter_mut().zip(&rows[c * r..(c + 1) * r]) {
                    *o += w * p;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::*;
    use crate::assembly::BridgeMatrices;
    use crate::config::{BridgeConfig, ModeSelection, EXACT_MODE_LIMIT};
    use crate::coupled::contact::shape_at;
    use crate::mesh::Mesh;
    use crate::newmark::NewmarkParams;
    use crate::vehicle::Direction;

    /// Two wheels of a vehicle on example 2's deck, in different elements, each with its
    /// vertical and longitudinal contact; and the steps of its modal bridge with and without the
    /// deck's nodal flexibility.
    fn two_wheels() -> (
        ModalBasis,
        Vec<ContactShape>,
        Vec<ContactSpec>,
        [ModalStep; 2],
    ) {
        let mesh = Mesh::viaduct(&BridgeConfig::paper_example2());
        let bridge = BridgeMatrices::assemble(&mesh);
        let basis = ModalBasis::new(&bridge, ModeSelection::Count(bridge.stiffness.n())).unwrap();
        let mut specs = Vec::new();
        let mut shapes = Vec::new();
        for (wheel, x) in [(0, 47.3), (1, 41.9)] {
            for (k, direction) in [Direction::Vertical, Direction::Longitudinal]
                .into_iter()
                .enumerate()
            {
                let dof = 2 * wheel + k;
                specs.push(ContactSpec {
                    vehicle: 0,
                    wheel_offset: 47.3 - x,
                    direction,
                    k: 3.5e9,
                    static_force: 1e5 * (1 - k) as f64,
                    vehicle_dof: dof,
                    local_dof: dof,
                });
                shapes.push(shape_at(&mesh, x, direction).unwrap());
            }
        }
        // A symmetric, positive definite A_v⁻¹ that couples all four wheel DOFs.
        let inverse = DMatrix::from_fn(4, 4, |i, j| if i == j { 2e-9 } else { 3e-10 });
        let coupling = ContactCoupling::new(&specs, &[inverse]);
        let co = NewmarkParams::AVERAGE_ACCELERATION.coefficients(1e-3);
        let rayleigh = Rayleigh {
            mass: 0.3,
            stiffness: 2e-4,
        };
        let deck_dofs = mesh.deck_dofs();
        let step = |deck: Option<&[usize]>| {
            ModalStep::new(
                &basis,
                &co,
                rayleigh,
                &coupling,
                Some(EXACT_MODE_LIMIT),
                deck,
            )
        };
        let steps = [step(Some(&deck_dofs)), step(None)];
        (basis, shapes, specs, steps)
    }

    #[test]
    fn the_deck_flexibility_gives_the_step_of_the_products_over_the_modes() {
        let (basis, shapes, specs, mut steps) = two_wheels();
        let r = basis.modes();
        let wave = |scale: f64, phase: f64| -> Vec<f64> {
            (0..r)
                .map(|i| scale * (0.37 * i as f64 + phase).sin())
                .collect()
        };
        let start = Dofs {
            d: wave(1e-3, 0.1),
            v: wave(1e-2, 0.7),
            a: wave(1e-1, 1.9),
        };
        let targets = [1e-4, 0.0, -2e-4, 0.0];
        let mut ends = Vec::new();
        for step in &mut steps {
            let mut bridge = start.clone();
            step.start(&bridge);
            step.free_response(&basis, &shapes, &specs, &targets);
            step.b.copy_from_slice(&[1e3, -2e3, 5e2, 4e3]);
            assert!(step.correct());
            assert!(step.update(&mut bridge).is_finite());
            ends.push((bridge, step.flexibility.clone(), step.y.clone()));
        }
        assert!(steps[0].deck.is_some() && steps[1].deck.is_none());
        // The same sums in another order: round-off of sums over the 93 modes.
        let close = |a: &[f64], b: &[f64], what: &str| {
            let peak = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            assert!(peak > 0.0, "{what} vanishes");
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() <= 1e-12 * peak, "{what}: {x} against {y}");
            }
        };
        let ((with, f_with, y_with), (without, f_without, y_without)) = (&ends[0], &ends[1]);
        close(f_with, f_without, "F");
        close(y_with, y_without, "y");
        close(&with.d, &without.d, "d");
        close(&with.v, &without.v, "v");
        close(&with.a, &without.a, "a");
    }
}
