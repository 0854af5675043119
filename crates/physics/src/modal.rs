//! The bridge in modal coordinates: the lowest natural modes of its finite-element model,
//! mass-normalized, `u = Φ q` with `Φᵀ M Φ = I` and `Φᵀ K Φ = Ω² = diag(ω²)`. Rayleigh damping
//! `C = a·M + b·K` is diagonal in them, `Φᵀ C Φ = a·I + b·Ω²`, so each mode is a damped
//! oscillator `q̈ᵢ + (a + b·ωᵢ²) q̇ᵢ + ωᵢ² qᵢ = φᵢᵀ F` and the bridge's Newmark matrix is
//! diagonal.
//!
//! A wheel's road displacement `N·u` becomes `(N Φ)·q`: its shape row over the deck element's
//! DOFs (Hermite or linear weights) times those DOFs' rows of Φ. A load `f·Nᵀ` becomes the
//! modal load `f·(N Φ)ᵀ`. The deck and pier responses read the DOFs they need back as rows of
//! Φ times q.
//!
//! With every mode kept the modal model is the finite-element one in other coordinates; the
//! truncation leaves out the bridge's response above the highest kept frequency. The modes
//! left out still answer the wheel loads statically, which matters most for stiff load paths
//! (the deck's axial stiffness carrying a braking force to the piers): the displacements that
//! the outputs read are recovered with that static part, the mode-acceleration method,
//! `u = Φ q + (K⁻¹ − Φ Ω⁻² Φᵀ) f` for the contact loads f at that moment
//! ([`ModalBasis::static_response`] less [`ModalBasis::static_modal_response`]).
//! The rows of K⁻¹ are solved with a factor of K as the outputs first ask for them.
//! docs/model.md gives the accuracy against the number of modes.
use std::collections::BTreeMap;
use std::sync::Mutex;

use super::assembly::BridgeMatrices;
use super::config::{ModeSelection, MAX_MODES};
use super::coupled::ContactShape;
use super::damping::{lowest_modes, modes_work, MODES_WORK_LIMIT};
use super::error::check::out_of_range;
use super::error::{Param, PhysicsError};
use super::sparse::Cholesky;

/// The modes a modal bridge keeps.
#[derive(Debug)]
pub struct ModalBasis {
    /// Natural circular frequencies ωᵢ (rad/s), ascending.
    pub omega: Vec<f64>,
    /// The mode shapes by finite-element DOF: row `d` (the `modes()` entries from `d·modes()`)
    /// holds DOF d's entry of every mode.
    shapes: Vec<f64>,
    /// The static flexibility, for the static correction of the outputs.
    flexibility: Mutex<Flexibility>,
}

/// A factor of the bridge's stiffness and the rows of its inverse solved so far.
struct Flexibility {
    stiffness: Cholesky,
    /// By DOF (a B-tree: no thread-local hasher seed, see `coupled::response::Readout`).
    rows: BTreeMap<usize, Vec<f64>>,
}

impl std::fmt::Debug for Flexibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Flexibility")
            .field("rows solved", &self.rows.len())
            .finish()
    }
}

/// The first number of modes tried when they are chosen by frequency; doubled until the
/// highest found lies above the limit.
const FIRST_TRY: usize = 16;

impl ModalBasis {
    /// The modes of `bridge` that `selection` asks for.
    pub fn new(
        bridge: &BridgeMatrices,
        selection: ModeSelection,
    ) -> Result<ModalBasis, PhysicsError> {
        let n = bridge.stiffness.n();
        let (values, vectors) = match selection {
            ModeSelection::Count(count) => {
                if modes_work(n, count) > MODES_WORK_LIMIT {
                    return Err(out_of_range(
                        Param::ModeCount,
                        count as f64,
                        "few enough for the eigensolve's work limit on this bridge (DOFs x (2 x modes)^2 below 3e10, docs/model.md)",
                    ));
                }
                lowest_modes(bridge, count.min(n))?
            }
            ModeSelection::UpTo(hz) => {
                let limit = (2.0 * std::f64::consts::PI * hz).powi(2);
                let mut tried = FIRST_TRY.min(n);
                loop {
                    let (values, vectors) = lowest_modes(bridge, tried)?;
                    let below = values.iter().take_while(|&&l| l <= limit).count();
                    if below == 0 {
                        return Err(out_of_range(
                            Param::MaxFrequency,
                            hz,
                            "at least the bridge's lowest natural frequency",
                        ));
                    }
                    if below < tried || tried == n {
                        break (
                            values[..below].to_vec(),
                            vectors.columns(0, below).into_owned(),
                        );
                    }
                    let next = (2 * tried).min(n).min(MAX_MODES);
                    if tried >= MAX_MODES || modes_work(n, next) > MODES_WORK_LIMIT {
                        return Err(out_of_range(
                            Param::MaxFrequency,
                            hz,
                            "low enough for at most 2000 modes, within the eigensolve's work limit on this bridge (docs/model.md)",
                        ));
                    }
                    tried = next;
                }
            }
        };
        let modes = values.len();
        let mut shapes = vec![0.0; n * modes];
        for i in 0..modes {
            for d in 0..n {
                shapes[d * modes + i] = vectors[(d, i)];
            }
        }
        let lower: Vec<_> = bridge.stiffness.lower_entries().collect();
        let stiffness = Cholesky::new(n, &lower, "bridge stiffness")?;
        Ok(ModalBasis {
            omega: values.iter().map(|&l| l.max(0.0).sqrt()).collect(),
            shapes,
            flexibility: Mutex::new(Flexibility {
                stiffness,
                rows: BTreeMap::new(),
            }),
        })
    }

    /// Checks that every kept mode is what the modal step takes it for: its Rayleigh quotient
    /// `φᵀKφ / φᵀMφ` within `1e-6·ω² + 1e-12/dt²` of its ω². A dense eigensolve is accurate
    /// to about `1e-14·ω²_max` in absolute terms, so the lowest modes lose their digits when
    /// the bridge's frequencies spread over many decades (piers of next to no mass): at
    /// example 2 with 1e-3 kg/m piers the first mode's ω² is off by 6e-6 of itself, at 1e-9
    /// kg/m it comes out negative. The bound asks the frequency to 5e-7 of itself (Newmark's
    /// period error is (ω·dt)²/12, 3e-4 at ω·dt = 0.06), and of a mode too slow to move within
    /// a step (a deck of next to no bending stiffness) only that its (ω·dt)² be right to 1e-12.
    pub fn check_accuracy(&self, bridge: &BridgeMatrices, dt: f64) -> Result<(), PhysicsError> {
        let r = self.modes();
        let quadratic = |a: &super::sparse::Csc| {
            let mut sums = vec![0.0; r];
            for (i, j, v) in a.entries() {
                for ((s, x), y) in sums.iter_mut().zip(self.row(i)).zip(self.row(j)) {
                    *s += v * x * y;
                }
            }
            sums
        };
        let (k, m) = (quadratic(&bridge.stiffness), quadratic(&bridge.mass));
        let highest_hz = self.omega.last().copied().unwrap_or(0.0) / (2.0 * std::f64::consts::PI);
        for ((omega, k), m) in self.omega.iter().zip(k).zip(m) {
            // A NaN quotient (a shape of NaNs) fails too.
            let (eigenvalue, rayleigh) = (omega * omega, k / m);
            let bound = 1e-6 * eigenvalue + 1e-12 / (dt * dt);
            let within = (rayleigh - eigenvalue).abs() <= bound;
            if !within {
                return Err(PhysicsError::InaccurateModes {
                    eigenvalue,
                    rayleigh,
                    highest_hz,
                });
            }
        }
        Ok(())
    }

    /// The modal coordinates of the static response of the kept modes to the loads
    /// `(shape, f)` on the deck (a force f along the shape's direction, `f·Nᵀ` on the
    /// bridge): `Ω⁻² Φᵀ f`.
    pub fn static_modal_response(&self, loads: &[(ContactShape, f64)]) -> Vec<f64> {
        let mut modal = vec![0.0; self.modes()];
        let mut row = vec![0.0; self.modes()];
        for (shape, f) in loads {
            self.shape_row(shape, &mut row);
            for ((z, p), w) in modal.iter_mut().zip(&row).zip(&self.omega) {
                *z += f * p / (w * w);
            }
        }
        modal
    }

    /// The static displacement of finite-element DOF `dof` under the same loads, of the whole
    /// finite-element bridge: `(K⁻¹ f)[dof]`.
    pub fn static_response(&self, dof: usize, loads: &[(ContactShape, f64)]) -> f64 {
        let mut flexibility = self
            .flexibility
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let Flexibility { stiffness, rows } = &mut *flexibility;
        // K is symmetric: its inverse's row is the solution for the unit load at `dof`.
        let row = rows.entry(dof).or_insert_with(|| {
            let mut e = vec![0.0; stiffness.n()];
            e[dof] = 1.0;
            stiffness.solve_in_place(&mut e);
            e
        });
        loads.iter().map(|(shape, f)| f * shape.apply(row)).sum()
    }

    /// The number of modes kept.
    #[inline]
    pub fn modes(&self) -> usize {
        self.omega.len()
    }

    /// Finite-element DOF `dof`'s entry of every mode.
    #[inline]
    pub fn row(&self, dof: usize) -> &[f64] {
        let r = self.modes();
        &self.shapes[dof * r..(dof + 1) * r]
    }

    /// Finite-element DOF `dof`'s value for modal coordinates `q`: `Φ[dof, :]·q`.
    #[inline]
    pub fn value(&self, dof: usize, q: &[f64]) -> f64 {
        dot(self.row(dof), q)
    }

    /// DOF `dof`'s value for each of four sets of modal coordinates (displacement, velocity,
    /// acceleration, ...), side by side per mode (`sets[i]` holds mode i's four): one pass over its row
    /// of Φ, where each mode's entry scales the four sets at once (a vector operation) and
    /// four modes are summed apart, so no sum waits on the one before.
    pub fn values(&self, dof: usize, sets: &[[f64; 4]]) -> [f64; 4] {
        const UNROLL: usize = 4;
        let row = self.row(dof);
        let mut sums = [[0.0; 4]; UNROLL];
        let whole = row.len() / UNROLL * UNROLL;
        for (p, q) in row[..whole]
            .chunks_exact(UNROLL)
            .zip(sets[..whole].chunks_exact(UNROLL))
        {
            for j in 0..UNROLL {
                for k in 0..4 {
                    sums[j][k] += p[j] * q[j][k];
                }
            }
        }
        let mut out = [0.0; 4];
        for (p, q) in row[whole..].iter().zip(&sets[whole..]) {
            for k in 0..4 {
                out[k] += p * q[k];
            }
        }
        for sum in &sums {
            for k in 0..4 {
                out[k] += sum[k];
            }
        }
        out
    }

    /// A contact's shape row in modal coordinates, `N Φ`, into `out` (zeros off the deck).
    pub fn shape_row(&self, shape: &ContactShape, out: &mut [f64]) {
        let [d0, d1, d2, d3] = shape.dofs;
        let [w0, w1, w2, w3] = shape.weights;
        match shape.len {
            // A beam element's vertical shape (two nodes, w and θ): one pass for the four rows.
            4 => {
                let rows = (self.row(d0), self.row(d1), self.row(d2), self.row(d3));
                for (i, o) in out.iter_mut().enumerate() {
                    *o = w0 * rows.0[i] + w1 * rows.1[i] + w2 * rows.2[i] + w3 * rows.3[i];
                }
            }
            // Its axial shape (two nodes, u).
            2 => {
                let rows = (self.row(d0), self.row(d1));
                for (i, o) in out.iter_mut().enumerate() {
                    *o = w0 * rows.0[i] + w1 * rows.1[i];
                }
            }
            _ => {
                out.iter_mut().for_each(|x| *x = 0.0);
                for (dof, w) in shape.entries() {
                    for (o, p) in out.iter_mut().zip(self.row(dof)) {
                        *o += w * p;
                    }
                }
            }
        }
    }

    /// [`ModalBasis::shape_row`] into `out`, returning its product with `q` (`N Φ q`, the
    /// road displacement for modal coordinates q) from the same pass, in four partial sums.
    pub fn shape_row_dot(&self, shape: &ContactShape, out: &mut [f64], q: &[f64]) -> f64 {
        let r = self.modes();
        let (out, q) = (&mut out[..r], &q[..r]);
        let [d0, d1, d2, d3] = shape.dofs;
        let [w0, w1, w2, w3] = shape.weights;
        let mut sums = [0.0; 4];
        let whole = r / 4 * 4;
        // Four modes a pass, each its own sum: chunks of one length, so no bounds checks.
        fn quads(row: &[f64], whole: usize) -> (std::slice::ChunksExact<'_, f64>, &[f64]) {
            (row[..whole].chunks_exact(4), &row[whole..])
        }
        let quads = |row| quads(&self.row(row)[..r], whole);
        match shape.len {
            4 => {
                let ((c0, t0), (c1, t1), (c2, t2), (c3, t3)) =
                    (quads(d0), quads(d1), quads(d2), quads(d3));
                let (o, tail_o) = out.split_at_mut(whole);
                let (qq, tail_q) = q.split_at(whole);
                for (((((o, q), p0), p1), p2), p3) in o
                    .chunks_exact_mut(4)
                    .zip(qq.chunks_exact(4))
                    .zip(c0)
                    .zip(c1)
                    .zip(c2)
                    .zip(c3)
                {
                    for k in 0..4 {
                        o[k] = w0 * p0[k] + w1 * p1[k] + w2 * p2[k] + w3 * p3[k];
                        sums[k] += o[k] * q[k];
                    }
                }
                for (j, o) in tail_o.iter_mut().enumerate() {
                    *o = w0 * t0[j] + w1 * t1[j] + w2 * t2[j] + w3 * t3[j];
                    sums[0] += *o * tail_q[j];
                }
            }
            2 => {
                let ((c0, t0), (c1, t1)) = (quads(d0), quads(d1));
                let (o, tail_o) = out.split_at_mut(whole);
                let (qq, tail_q) = q.split_at(whole);
                for (((o, q), p0), p1) in o
                    .chunks_exact_mut(4)
                    .zip(qq.chunks_exact(4))
                    .zip(c0)
                    .zip(c1)
                {
                    for k in 0..4 {
                        o[k] = w0 * p0[k] + w1 * p1[k];
                        sums[k] += o[k] * q[k];
                    }
                }
                for (j, o) in tail_o.iter_mut().enumerate() {
                    *o = w0 * t0[j] + w1 * t1[j];
                    sums[0] += *o * tail_q[j];
                }
            }
            _ => {
                self.shape_row(shape, out);
                return dot(out, q);
            }
        }
        (sums[0] + sums[1]) + (sums[2] + sums[3])
    }

    /// The number of finite-element DOFs the shapes are given at.
    #[inline]
    pub fn row_count(&self) -> usize {
        self.shapes.len().checked_div(self.modes()).unwrap_or(0)
    }

    /// Adds the modal load `Φᵀ f` of the finite-element load `f` to `out`.
    pub fn project_add(&self, f: &[f64], out: &mut [f64]) {
        for (d, &fd) in f.iter().enumerate() {
            if fd != 0.0 {
                for (o, p) in out.iter_mut().zip(self.row(d)) {
                    *o += fd * p;
                }
            }
        }
    }
}

/// `a·b` summed in four independent partial sums: a sequential sum waits on each addition
/// before the next (its latency, about four cycles), four of them fill the adder.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let whole = n / 4 * 4;
    let mut sums = [0.0; 4];
    for (p, q) in a[..whole].chunks_exact(4).zip(b[..whole].chunks_exact(4)) {
        for k in 0..4 {
            sums[k] += p[k] * q[k];
        }
    }
    let tail: f64 = a[whole..].iter().zip(&b[whole..]).map(|(p, q)| p * q).sum();
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

/// `Σ aᵢ·wᵢ·bᵢ` in four partial sums, as [`dot`].
#[inline]
pub fn weighted_dot(a: &[f64], w: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(w.len()).min(b.len());
    let (a, w, b) = (&a[..n], &w[..n], &b[..n]);
    let whole = n / 4 * 4;
    let mut sums = [0.0; 4];
    for ((p, v), q) in a[..whole]
        .chunks_exact(4)
        .zip(w[..whole].chunks_exact(4))
        .zip(b[..whole].chunks_exact(4))
    {
        for k in 0..4 {
            sums[k] += p[k] * v[k] * q[k];
        }
    }
    let tail: f64 = (whole..n).map(|i| a[i] * w[i] * b[i]).sum();
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BridgeConfig;
    use crate::mesh::Mesh;

    #[test]
    fn dot_is_the_sum_of_the_products_at_every_length() {
        for n in 0..12 {
            let a: Vec<f64> = (0..n).map(|k| 1.0 + k as f64).collect();
            let b: Vec<f64> = (0..n).map(|k| 0.5 - k as f64).collect();
            let naive: f64 = a.iter().zip(&b).map(|(p, q)| p * q).sum();
            // Integers and halves: every partial sum is exact, in any order.
            assert_eq!(dot(&a, &b), naive, "n = {n}");
        }
    }

    #[test]
    fn modes_are_mass_orthonormal_and_diagonalize_the_stiffness() {
        let bridge = BridgeMatrices::assemble(&Mesh::viaduct(&BridgeConfig::paper_example2()));
        let basis = ModalBasis::new(&bridge, ModeSelection::Count(12)).unwrap();
        let n = bridge.stiffness.n();
        let column = |i: usize| (0..n).map(|d| basis.row(d)[i]).collect::<Vec<_>>();
        for i in 0..basis.modes() {
            let (mut mi, mut ki) = (vec![0.0; n], vec![0.0; n]);
            bridge.mass.mul_add(1.0, &column(i), &mut mi);
            bridge.stiffness.mul_add(1.0, &column(i), &mut ki);
            for j in 0..basis.modes() {
                let phi_j = column(j);
                let m: f64 = mi.iter().zip(&phi_j).map(|(a, b)| a * b).sum();
                let k: f64 = ki.iter().zip(&phi_j).map(|(a, b)| a * b).sum();
                let (m_ref, k_ref) = if i == j {
                    (1.0, basis.omega[i].powi(2))
                } else {
                    (0.0, 0.0)
                };
                // Round-off of sums over ~100 terms (mass) and of the stiffness's
                // cancellation of axial and bending terms (scale ω_max²).
                assert!((m - m_ref).abs() < 1e-10, "m[{i}][{j}] = {m}");
                let scale = basis.omega[basis.modes() - 1].powi(2);
                assert!((k - k_ref).abs() < 1e-8 * scale, "k[{i}][{j}] = {k}");
            }
        }
    }

    #[test]
    fn modes_up_to_a_frequency_are_those_below_it() {
        let bridge = BridgeMatrices::assemble(&Mesh::viaduct(&BridgeConfig::paper_example2()));
        let all = ModalBasis::new(&bridge, ModeSelection::Count(40)).unwrap();
        let f = |i: usize| all.omega[i] / (2.0 * std::f64::consts::PI);
        // A limit between the 20th and 21st modes keeps 20 (found after one doubling).
        let limit = 0.5 * (f(19) + f(20));
        let up_to = ModalBasis::new(&bridge, ModeSelection::UpTo(limit)).unwrap();
        assert_eq!(up_to.modes(), 20);
        for i in 0..20 {
            assert!((up_to.omega[i] - all.omega[i]).abs() <= 1e-9 * all.omega[i]);
        }
        let below_first = 0.5 * f(0);
        assert!(matches!(
            ModalBasis::new(&bridge, ModeSelection::UpTo(below_first)),
            Err(PhysicsError::ParamOutOfRange {
                param: Param::MaxFrequency,
                ..
            })
        ));
    }

    /// Example 2 with piers of `mass` kg/m in all its modes.
    fn every_mode_with_piers_of(mass: f64) -> (BridgeMatrices, ModalBasis) {
        let mut config = BridgeConfig::paper_example2();
        config.pier.mass_per_length = mass;
        let bridge = BridgeMatrices::assemble(&Mesh::viaduct(&config));
        let n = bridge.stiffness.n();
        let basis = ModalBasis::new(&bridge, ModeSelection::Count(n)).unwrap();
        (bridge, basis)
    }

    #[test]
    fn the_paper_bridges_modes_pass_the_accuracy_check_at_every_step() {
        // Example 2's modes are right to 1.3e-12 of themselves (its frequencies span 1.5 Hz
        // to 560 Hz); the check holds from dt = 10 µs to 10 ms.
        let (bridge, basis) = every_mode_with_piers_of(4e3);
        for dt in [1e-5, 1e-3, 1e-2] {
            basis.check_accuracy(&bridge, dt).unwrap();
        }
    }

    #[test]
    fn light_piers_fail_the_accuracy_check() {
        // 1 kg/m: the first eigenvalue right to 8e-9 of itself; 1e-3 kg/m: off by 6e-6, the
        // piers' axial modes reaching 1e6 Hz; 1e-9 kg/m: the first eigenvalue negative.
        let (bridge, basis) = every_mode_with_piers_of(1.0);
        basis.check_accuracy(&bridge, 1e-3).unwrap();
        for mass in [1e-3, 1e-9] {
            let (bridge, basis) = every_mode_with_piers_of(mass);
            assert!(
                matches!(
                    basis.check_accuracy(&bridge, 1e-3),
                    Err(PhysicsError::InaccurateModes { .. })
                ),
                "pier mass {mass:e}"
            );
        }
    }
}
