//! One Newmark step of the coupled system for a given step length: the right-hand side, the
//! linear solve (low-rank or monolithic), and the update of velocities, accelerations and
//! contact forces.
use nalgebra::DMatrix;

use std::ops::Range;

use super::contact::ContactSpec;
use super::contact_system::{ContactCoupling, ContactOrder, ContactWork};
use super::low_rank::{correct_bridge, support_room, ColumnCache};
use super::modal_step::{ModalStep, DECK_FLEXIBILITY_UP_TO};
use super::{Counters, Model, VehicleBlock, Workspace};
use crate::assembly::BridgeMatrices;
use crate::bridge_solve::BridgeFactor;
use crate::config::{ModeIntegration, SolvePath, EXACT_MODE_LIMIT};
use crate::damping::Rayleigh;
use crate::newmark::NewmarkCoefficients;
use crate::sparse::Cholesky;
use crate::state::{Dofs, State};

/// Cached columns of `A_b⁻¹` per wheel (see [`ColumnCache`]).
const COLUMNS_PER_WHEEL: usize = 24;

/// Why a step could not be solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepFailure {
    /// The named linear system has a zero or non-finite pivot.
    Singular(&'static str),
    /// The solution is not finite, or a displacement exceeds [`MAX_DISPLACEMENT`].
    NonFinite,
}

/// How many steps an operator is built for: what costs more to build than it saves in a step
/// is built only for an operator that takes many.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reuse {
    /// The operator of the step length dt or of a master's communication step.
    Many,
    /// The operator of one part of a substep (a deck-end crossing's).
    Once,
}

/// Everything that is constant for one step length.
#[derive(Debug)]
pub struct StepOperator {
    coefficients: NewmarkCoefficients,
    /// Per vehicle: its effective matrix `K_v + K_contact + c_m·M_v + c_c·C_v`.
    vehicle_effective: Vec<DMatrix<f64>>,
    path: PathData,
    /// Per vehicle, its independent DOF blocks (the cars of a train).
    cars: Vec<Vec<Range<usize>>>,
    /// Scratch for the vehicle solve.
    vehicle_solution: Vec<f64>,
}

/// The factor-once path's constant data.
#[derive(Debug)]
struct LowRankData {
    bridge: BridgePart,
    vehicle_inverse: Vec<DMatrix<f64>>,
    coupling: ContactCoupling,
}

/// The bridge's side of the low-rank path.
#[derive(Debug)]
enum BridgePart {
    /// The finite-element bridge.
    Nodal(Box<NodalPart>),
    /// The bridge in modal coordinates.
    Modal(Box<ModalStep>),
}

/// The finite-element bridge's factor, the cached columns of its inverse and the contact
/// system's scratch.
#[derive(Debug)]
struct NodalPart {
    factor: BridgeFactor,
    cache: ColumnCache,
    work: ContactWork,
}

/// How a step forms the bridge's free response.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Free {
    /// The right-hand side with the contact loads, then a solve with the sparse factor.
    Sparse,
    /// One product with the dense inverses; the contact loads enter through b.
    Dense,
    /// Per mode, with the contact loads on the modal rows.
    Modal,
}

#[derive(Debug)]
enum PathData {
    LowRank(Box<LowRankData>),
    Monolithic {
        bridge_lower: Vec<(usize, usize, f64)>,
    },
}

impl StepOperator {
    /// Factorizes (low-rank path) or prepares (monolithic path) the system for step `dt`. The
    /// mesh gives the position of each bridge DOF, which bounds the reach of the columns of
    /// `A_b⁻¹` and orders the contacts along the deck. With a `template` (the operator of
    /// another step length) the bridge factor reuses its ordering and symbolic factorization.
    pub fn new(
        model: &Model,
        dt: f64,
        reuse: Reuse,
        counters: &mut Counters,
        template: Option<&StepOperator>,
    ) -> Result<StepOperator, crate::PhysicsError> {
        let Model {
            config,
            bridge,
            rayleigh,
            vehicles,
            contacts,
            ..
        } = model;
        let rayleigh = *rayleigh;
        let coefficients = config.newmark.coefficients(dt);
        let k_scale = 1.0 + coefficients.damping * rayleigh.stiffness;
        let m_scale = coefficients.mass + coefficients.damping * rayleigh.mass;
        let bridge_lower = bridge.combined_lower(k_scale, m_scale);
        let vehicle_effective: Vec<DMatrix<f64>> = vehicles
            .iter()
            .map(|v| {
                v.model.stiffness_on_ground()
                    + &v.model.mass * coefficients.mass
                    + &v.model.damping * coefficients.damping
            })
            .collect();
        let n_v: usize = vehicles.iter().map(|v| v.model.n_dofs()).sum();
        let path = match config.solve_path {
            SolvePath::LowRank => {
                let vehicle_inverse = vehicle_effective
                    .iter()
                    .map(|a| {
                        a.clone().cholesky().map(|c| c.inverse()).ok_or(
                            crate::PhysicsError::NotPositiveDefinite {
                                matrix: "vehicle effective",
                            },
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let coupling = ContactCoupling::new(contacts, &vehicle_inverse);
                let bridge = match &model.modal {
                    Some(basis) => BridgePart::Modal(Box::new(ModalStep::new(
                        basis,
                        &coefficients,
                        rayleigh,
                        &coupling,
                        (config.mode_integration == ModeIntegration::Exact)
                            .then_some(EXACT_MODE_LIMIT),
                        deck_dofs(model, reuse).as_deref(),
                    ))),
                    None => {
                        let template = template.and_then(|t| match &t.path {
                            PathData::LowRank(data) => match &data.bridge {
                                BridgePart::Nodal(nodal) => Some(&nodal.factor),
                                BridgePart::Modal(_) => None,
                            },
                            PathData::Monolithic { .. } => None,
                        });
                        let factor = BridgeFactor::new(
                            config.bridge_solve,
                            bridge,
                            &bridge_lower,
                            rayleigh.stiffness != 0.0,
                            template,
                        )?;
                        nodal_part(model, factor)
                    }
                };
                counters.numeric_factorizations += 1;
                PathData::LowRank(Box::new(LowRankData {
                    bridge,
                    vehicle_inverse,
                    coupling,
                }))
            }
            SolvePath::Monolithic => PathData::Monolithic { bridge_lower },
        };
        let cars = vehicles
            .iter()
            .enumerate()
            .map(|(v, block)| {
                let mut matrices = vec![&block.model.mass, &block.model.damping];
                matrices.push(&vehicle_effective[v]);
                if let PathData::LowRank(data) = &path {
                    matrices.push(&data.vehicle_inverse[v]);
                }
                independent_blocks(&matrices)
            })
            .collect();
        Ok(StepOperator {
            coefficients,
            vehicle_effective,
            path,
            cars,
            vehicle_solution: vec![0.0; n_v],
        })
    }

    /// The step length this operator is for.
    pub fn dt(&self) -> f64 {
        self.coefficients.dt
    }

    /// Advances the state by one step; the averaged motion and the contact shapes and targets
    /// in `work` are already those of the step's end.
    pub fn solve_step(
        &mut self,
        model: &Model,
        state: &mut State,
        work: &mut Workspace,
        counters: &mut Counters,
    ) -> Result<(), StepFailure> {
        let Model {
            bridge,
            rayleigh,
            vehicles,
            contacts,
            modal,
            ..
        } = model;
        let rayleigh = *rayleigh;
        let co = self.coefficients;
        let free = match &self.path {
            PathData::LowRank(data) => match &data.bridge {
                BridgePart::Nodal(nodal) if matches!(nodal.factor, BridgeFactor::Dense(..)) => {
                    Free::Dense
                }
                BridgePart::Nodal(_) => Free::Sparse,
                BridgePart::Modal(_) => Free::Modal,
            },
            PathData::Monolithic { .. } => Free::Sparse,
        };
        // The bridge's part first: the vehicles' right-hand side reuses the predictor scratch.
        let n = state.bridge.len();
        match &mut self.path {
            PathData::LowRank(data) => match &mut data.bridge {
                // The dense bridge solve forms x₀'s free part A_b⁻¹(M·p_m + b·K·p_c) at once;
                // the contact loads then enter through b (below) instead of the right-hand
                // side.
                BridgePart::Nodal(nodal) if matches!(nodal.factor, BridgeFactor::Dense(..)) => {
                    let BridgeFactor::Dense(inverse, _) = &nodal.factor else {
                        return Err(StepFailure::Singular("dense bridge"));
                    };
                    bridge_predictors(&co, rayleigh, &state.bridge, work);
                    inverse.free_response(
                        &work.predictor_mass[..n],
                        &work.predictor_damping[..n],
                        rayleigh.stiffness,
                        &mut work.rhs_bridge,
                    );
                }
                BridgePart::Nodal(_) => bridge_rhs(&co, bridge, rayleigh, &state.bridge, work),
                BridgePart::Modal(step) => {
                    let Some(basis) = modal else {
                        return Err(StepFailure::Singular("modal bridge"));
                    };
                    step.start(&state.bridge);
                    step.free_response(basis, &work.shapes, contacts, &work.targets);
                }
            },
            PathData::Monolithic { .. } => bridge_rhs(&co, bridge, rayleigh, &state.bridge, work),
        }
        vehicle_rhs(&co, vehicles, &self.cars, state, work);
        for (c, spec) in contacts.iter().enumerate() {
            // The contact target t and static load P reach the road as −(k·t + P)·Nᵀ and the
            // wheel as +k·t (see `contact`).
            let t = work.targets[c];
            if free == Free::Sparse {
                work.shapes[c].scatter(-(spec.k * t + spec.static_force), &mut work.rhs_bridge);
            }
            work.rhs_vehicle[spec.vehicle_dof] += spec.k * t;
        }
        match &mut self.path {
            PathData::LowRank(data) => {
                let LowRankData {
                    bridge: part,
                    vehicle_inverse,
                    coupling,
                } = &mut **data;
                match part {
                    BridgePart::Nodal(nodal) => {
                        let NodalPart { factor, cache, .. } = &mut **nodal;
                        // The wheels on the deck guide the eviction of cached columns.
                        cache.next_step_at(
                            work.shapes
                                .iter()
                                .zip(&work.positions)
                                .filter(|(shape, _)| shape.len > 0)
                                .map(|(_, &x)| x),
                        );
                        for shape in &work.shapes {
                            for (dof, _) in shape.entries() {
                                counters.column_solves += cache.ensure(dof, factor);
                            }
                        }
                        if free == Free::Sparse {
                            factor.solve_in_place(&mut work.rhs_bridge);
                        }
                    }
                    BridgePart::Modal(_) => {}
                }
                // z = A_v⁻¹ f_v per vehicle, and b = K Eᵀ z.
                for ((v, inv), cars) in vehicles.iter().zip(vehicle_inverse.iter()).zip(&self.cars)
                {
                    for car in cars {
                        block_mul(
                            inv,
                            car.clone(),
                            &work.rhs_vehicle[v.offset..],
                            &mut self.vehicle_solution[v.offset..],
                        );
                    }
                }
                let b = match part {
                    BridgePart::Nodal(nodal) => &mut nodal.work.b,
                    BridgePart::Modal(step) => &mut step.b,
                };
                for (c, spec) in contacts.iter().enumerate() {
                    b[c] = spec.k * self.vehicle_solution[spec.vehicle_dof];
                    if free == Free::Dense {
                        // x₀ = x_free − A_b⁻¹ U g with the loads g = k·t + P: solving with
                        // b − g gives the same y, and h + g in place of h, so the correction
                        // x_free − A_b⁻¹ U (h + g) is x₀ − A_b⁻¹ U h.
                        b[c] -= spec.k * work.targets[c] + spec.static_force;
                    }
                }
                let (solved, y) = match part {
                    BridgePart::Nodal(nodal) => {
                        let NodalPart {
                            cache, work: cw, ..
                        } = &mut **nodal;
                        (
                            correct_bridge(&work.shapes, coupling, cache, &mut work.rhs_bridge, cw),
                            &cw.y,
                        )
                    }
                    BridgePart::Modal(step) => (step.correct(), &step.y),
                };
                if !solved {
                    return Err(StepFailure::Singular("contact system"));
                }
                // x_v = z + A_v⁻¹ E K y.
                for (c, spec) in contacts.iter().enumerate() {
                    let v = &vehicles[spec.vehicle];
                    let inv = &vehicle_inverse[spec.vehicle];
                    let col = spec.local_dof;
                    let s = spec.k * y[c];
                    if s == 0.0 {
                        continue; // off the deck: adds exact zeros
                    }
                    // Column `col` of A_v⁻¹ over the wheel's car.
                    let car = car_of(&self.cars[spec.vehicle], col);
                    let column = column_part(inv, col, car.clone());
                    let solution = &mut self.vehicle_solution[v.offset + car.start..][..car.len()];
                    for (x, g) in solution.iter_mut().zip(column) {
                        *x += g * s;
                    }
                }
                work.rhs_vehicle.copy_from_slice(&self.vehicle_solution);
            }
            PathData::Monolithic { bridge_lower } => {
                monolithic_solve(
                    bridge_lower,
                    &self.vehicle_effective,
                    vehicles,
                    contacts,
                    work,
                )?;
                counters.numeric_factorizations += 1;
            }
        }
        // Newmark update of velocities and accelerations (the bridge's modes by their exact
        // step, if so chosen).
        let mut sum = match &self.path {
            PathData::LowRank(data) => match &data.bridge {
                BridgePart::Modal(step) => step.update(&mut state.bridge),
                BridgePart::Nodal(_) => newmark_update(&co, &mut state.bridge, &work.rhs_bridge),
            },
            _ => newmark_update(&co, &mut state.bridge, &work.rhs_bridge),
        };
        for (v, vs) in vehicles.iter().zip(state.vehicles.iter_mut()) {
            let n = v.model.n_dofs();
            sum += newmark_update(&co, &mut vs.dofs, &work.rhs_vehicle[v.offset..v.offset + n]);
        }
        // Contact forces from the new displacements.
        for (c, spec) in contacts.iter().enumerate() {
            let wheel = state.vehicles[spec.vehicle].dofs.d[spec.local_dof];
            let road = match &self.path {
                PathData::LowRank(data) => match &data.bridge {
                    BridgePart::Modal(step) => step.road(c),
                    BridgePart::Nodal(_) => work.shapes[c].apply(&state.bridge.d),
                },
                PathData::Monolithic { .. } => work.shapes[c].apply(&state.bridge.d),
            };
            state.contacts[c].force = spec.force(wheel - road - work.targets[c]);
        }
        if !sum.is_finite() {
            return Err(StepFailure::NonFinite);
        }
        Ok(())
    }
}

/// The DOFs of the deck's nodes, for the deck's nodal flexibility of a modal bridge
/// ([`ModalStep`]): for an operator that takes many steps on a deck of at most
/// [`DECK_FLEXIBILITY_UP_TO`] DOFs.
fn deck_dofs(model: &Model, reuse: Reuse) -> Option<Vec<usize>> {
    if reuse == Reuse::Once {
        return None;
    }
    let dofs = model.mesh.deck_dofs();
    (dofs.len() <= DECK_FLEXIBILITY_UP_TO).then_some(dofs)
}

/// The finite-element bridge's part of the low-rank path around its factor: the column cache
/// sized for the wheels and the reach of the columns, and the contact system's scratch.
fn nodal_part(model: &Model, mut factor: BridgeFactor) -> BridgePart {
    let Model {
        mesh,
        vehicles,
        contacts,
        ..
    } = model;
    let n_b = mesh.n_free;
    let wheels: usize = vehicles.iter().map(|v| v.model.wheels.len()).sum();
    let mut dof_x = vec![0.0; n_b];
    for (node, dofs) in mesh.nodes.iter().zip(&mesh.dofs) {
        for dof in dofs.iter().flatten() {
            dof_x[*dof] = node.x;
        }
    }
    // One vehicle keeps its contacts' order: its results are those of the dense
    // solve, to the bit.
    let policy = if vehicles.len() > 1 {
        ContactOrder::OwnOrAlongDeck
    } else {
        ContactOrder::Own
    };
    // Room per slot for the support of a column, from those of the nodes at every
    // eighth of the deck; 24 columns per wheel hold those a paper vehicle's front
    // axle solved until its rear axle needs them.
    let deck = &mesh.deck_elements;
    let sample = (0..=8)
        .filter(|_| !deck.is_empty())
        .map(|k| mesh.elements[deck[k * (deck.len() - 1) / 8]].nodes[0])
        .flat_map(|node| mesh.dofs[node].iter().flatten().copied());
    // The deck's DOFs are numbered first (see `Mesh`): they end after those of its
    // last node.
    let deck_end = deck
        .iter()
        .flat_map(|&e| mesh.elements[e].nodes)
        .flat_map(|node| mesh.dofs[node].iter().flatten().copied())
        .max()
        .map_or(n_b, |d| d + 1);
    let room = support_room(&mut factor, n_b, deck_end, sample);
    let capacity = (COLUMNS_PER_WHEEL * wheels).min(n_b).max(1);
    let mut cache = ColumnCache::with_room(dof_x, deck_end, capacity, room);
    cache.reserve_wheels(contacts.len());
    BridgePart::Nodal(Box::new(NodalPart {
        factor,
        cache,
        work: ContactWork::new(contacts.len(), policy),
    }))
}

/// The Newmark predictors of the bridge: `p_m + a·p_c` into `work.predictor_mass` and
/// `p_c` into `work.predictor_damping`.
fn bridge_predictors(
    co: &NewmarkCoefficients,
    rayleigh: Rayleigh,
    dofs: &Dofs,
    work: &mut Workspace,
) {
    let n = dofs.len();
    let (pm, pc) = (
        &mut work.predictor_mass[..n],
        &mut work.predictor_damping[..n],
    );
    for i in 0..n {
        let (d, v, a) = (dofs.d[i], dofs.v[i], dofs.a[i]);
        pc[i] = co.damping_predictor(d, v, a);
        pm[i] = co.mass_predictor(d, v, a) + rayleigh.mass * pc[i];
    }
}

/// `f_b = M·(p_m + a·p_c) + b·K·p_c` with the Newmark predictors p of the bridge.
fn bridge_rhs(
    co: &NewmarkCoefficients,
    bridge: &BridgeMatrices,
    rayleigh: Rayleigh,
    dofs: &Dofs,
    work: &mut Workspace,
) {
    let n = dofs.len();
    bridge_predictors(co, rayleigh, dofs, work);
    let (pm, pc) = (&work.predictor_mass[..n], &work.predictor_damping[..n]);
    work.rhs_bridge.iter_mut().for_each(|x| *x = 0.0);
    bridge.mass.mul_add(1.0, pm, &mut work.rhs_bridge);
    if rayleigh.stiffness != 0.0 {
        bridge
            .stiffness
            .mul_add(rayleigh.stiffness, pc, &mut work.rhs_bridge);
    }
}

/// `f_v = M_v·p_m + C_v·p_c − (M_v·1_x + m_b)·a0` per vehicle (inertia of the averaged
/// motion; `m_b` the braking masses of load models, which have no inertia of their own).
fn vehicle_rhs(
    co: &NewmarkCoefficients,
    vehicles: &[VehicleBlock],
    cars: &[Vec<Range<usize>>],
    state: &State,
    work: &mut Workspace,
) {
    for ((v, vs), cars) in vehicles.iter().zip(&state.vehicles).zip(cars) {
        let n = v.model.n_dofs();
        let a0 = vs.motion.a;
        let (pm, pc) = (
            &mut work.predictor_mass[..n],
            &mut work.predictor_damping[..n],
        );
        for j in 0..n {
            let (d, vel, acc) = (vs.dofs.d[j], vs.dofs.v[j], vs.dofs.a[j]);
            pm[j] = co.mass_predictor(d, vel, acc) - v.model.longitudinal[j] * a0;
            pc[j] = co.damping_predictor(d, vel, acc);
        }
        // Column-major walk over the (small, dense) vehicle matrices, car by car.
        let out = &mut work.rhs_vehicle[v.offset..v.offset + n];
        out.iter_mut().for_each(|f| *f = 0.0);
        for car in cars {
            let out = &mut out[car.clone()];
            for j in car.clone() {
                let m_col = column_part(&v.model.mass, j, car.clone());
                let c_col = column_part(&v.model.damping, j, car.clone());
                let (pm, pc) = (pm[j], pc[j]);
                for ((o, m), c) in out.iter_mut().zip(m_col).zip(c_col) {
                    *o += m * pm + c * pc;
                }
            }
        }
        for (f, m) in out.iter_mut().zip(&v.model.braking_mass) {
            *f -= m * a0;
        }
    }
}

/// `y = A x` over the rows and columns of one independent block: column by column, which adds
/// each row's products in the order of a row's sum.
fn block_mul(a: &DMatrix<f64>, block: Range<usize>, x: &[f64], y: &mut [f64]) {
    let y = &mut y[block.clone()];
    y.iter_mut().for_each(|y| *y = 0.0);
    for j in block.clone() {
        for (y, a) in y.iter_mut().zip(column_part(a, j, block.clone())) {
            *y += a * x[j];
        }
    }
}

/// The entries `rows` of column `j` of `a`, as they are stored (column-major).
fn column_part(a: &DMatrix<f64>, j: usize, rows: Range<usize>) -> &[f64] {
    let n = a.nrows();
    &a.as_slice()[j * n + rows.start..j * n + rows.end]
}

/// The consecutive DOF ranges that none of `matrices` couples to each other (exact zeros
/// outside the diagonal blocks): the cars of a train, which interact only through the road.
/// Products restricted to them skip only exact zeros, so they equal the full products to the
/// bit, in O(Σ block²) instead of O(n²) for a train of many cars.
fn independent_blocks(matrices: &[&DMatrix<f64>]) -> Vec<Range<usize>> {
    let n = matrices.first().map_or(0, |a| a.nrows());
    let mut blocks = Vec::new();
    let (mut start, mut end) = (0, 0);
    for i in 0..n {
        // The farthest DOF that row or column i reaches.
        for a in matrices {
            for j in (i + 1..n).rev() {
                if a[(i, j)] != 0.0 || a[(j, i)] != 0.0 {
                    end = end.max(j);
                    break;
                }
            }
        }
        if end <= i {
            blocks.push(start..i + 1);
            start = i + 1;
            end = start;
        }
    }
    blocks
}

/// The block that holds DOF `dof`.
fn car_of(cars: &[Range<usize>], dof: usize) -> Range<usize> {
    cars.iter()
        .find(|car| car.contains(&dof))
        .cloned()
        .unwrap_or(0..0)
}

/// The largest displacement of a DOF (m or rad) that a step accepts. No physical state comes
/// near it: only a diverging integration or a forged state does, and then the outputs that
/// multiply the state by element matrices (pier forces, moments) can overflow a double while
/// the accelerations stay finite (a fuzzed state of example 2 with a bridge rate of 6.7e305:
/// tests/regression_fuzz_deserialize_state_dense_overflow.rs).
pub const MAX_DISPLACEMENT: f64 = 1e100;

/// Updates displacements, velocities and accelerations; returns [`divergence_check`] of the
/// new state.
fn newmark_update(co: &NewmarkCoefficients, dofs: &mut Dofs, d_new: &[f64]) -> f64 {
    let Dofs { d, v, a } = dofs;
    for (((d, v), a), &d1) in d.iter_mut().zip(v.iter_mut()).zip(a.iter_mut()).zip(d_new) {
        let (v1, a1) = co.update(*d, *v, *a, d1);
        (*d, *v, *a) = (d1, v1, a1);
    }
    divergence_check(dofs)
}

/// The sum of the accelerations, which is finite exactly when they all are (NaN and ±Inf
/// propagate; a NaN displacement gives a NaN acceleration in either update), or NaN when a
/// displacement exceeds [`MAX_DISPLACEMENT`]. A pass of its own in four partial sums and
/// maxima, so that neither the update's loop nor this one waits on each addition.
pub(super) fn divergence_check(dofs: &Dofs) -> f64 {
    let n = dofs.d.len().min(dofs.a.len());
    let (d, a) = (&dofs.d[..n], &dofs.a[..n]);
    let whole = n / 4 * 4;
    let (mut sums, mut largest) = ([0.0; 4], [0.0_f64; 4]);
    for (dc, ac) in d[..whole].chunks_exact(4).zip(a[..whole].chunks_exact(4)) {
        for k in 0..4 {
            sums[k] += ac[k];
            // A comparison rather than f64::max (whose NaN rule does not vectorize).
            let size = dc[k].abs();
            largest[k] = if size > largest[k] { size } else { largest[k] };
        }
    }
    let mut sum = (sums[0] + sums[1]) + (sums[2] + sums[3]);
    let mut big = largest
        .iter()
        .fold(0.0_f64, |m, &x| if x > m { x } else { m });
    for (dk, ak) in d[whole..].iter().zip(&a[whole..]) {
        sum += ak;
        big = if dk.abs() > big { dk.abs() } else { big };
    }
    if big > MAX_DISPLACEMENT {
        f64::NAN
    } else {
        sum
    }
}

/// Assembles the whole coupled effective matrix (bridge, contacts, vehicles), factorizes it
/// and solves: the paper's approach, kept as the test oracle.
fn monolithic_solve(
    bridge_lower: &[(usize, usize, f64)],
    vehicle_effective: &[DMatrix<f64>],
    vehicles: &[VehicleBlock],
    contacts: &[ContactSpec],
    work: &mut Workspace,
) -> Result<(), StepFailure> {
    let n_b = work.rhs_bridge.len();
    let n = n_b + work.rhs_vehicle.len();
    let mut entries = bridge_lower.to_vec();
    for (c, spec) in contacts.iter().enumerate() {
        let shape = &work.shapes[c];
        for (i, wi) in shape.entries() {
            for (j, wj) in shape.entries() {
                if i >= j {
                    entries.push((i, j, spec.k * wi * wj));
                }
            }
            entries.push((n_b + spec.vehicle_dof, i, -spec.k * wi));
        }
    }
    for (v, a) in vehicles.iter().zip(vehicle_effective) {
        for j in 0..a.ncols() {
            for i in j..a.nrows() {
                entries.push((n_b + v.offset + i, n_b + v.offset + j, a[(i, j)]));
            }
        }
    }
    let mut factor = Cholesky::new(n, &entries, "coupled effective")
        .map_err(|_| StepFailure::Singular("coupled effective matrix"))?;
    let mut x: Vec<f64> = work
        .rhs_bridge
        .iter()
        .chain(&work.rhs_vehicle)
        .copied()
        .collect();
    factor.solve_in_place(&mut x);
    work.rhs_bridge.copy_from_slice(&x[..n_b]);
    work.rhs_vehicle.copy_from_slice(&x[n_b..]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divergence_check_sees_every_entry() {
        for n in 0..10 {
            let dofs = |i: usize| Dofs {
                d: (0..n).map(|k| 1e-3 * (k as f64 + 1.0)).collect(),
                v: vec![0.0; n],
                a: (0..n).map(|k| (k + i) as f64).collect(),
            };
            let sum: f64 = dofs(0).a.iter().sum();
            assert_eq!(divergence_check(&dofs(0)), sum, "n = {n}");
            for k in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut s = dofs(0);
                    s.a[k] = bad;
                    assert!(!divergence_check(&s).is_finite(), "n = {n}, a[{k}] = {bad}");
                }
                for size in [1.01 * MAX_DISPLACEMENT, -1.01 * MAX_DISPLACEMENT] {
                    let mut s = dofs(0);
                    s.d[k] = size;
                    assert!(divergence_check(&s).is_nan(), "n = {n}, d[{k}] = {size}");
                }
            }
        }
    }

    #[test]
    fn independent_blocks_are_the_uncoupled_cars() {
        // Cars of 2, 3 and 1 DOFs; the second's coupling (1, 3) only in the second matrix's
        // upper triangle, and (4, 2) only in the first's lower one.
        let mut a = DMatrix::<f64>::identity(6, 6);
        a[(0, 1)] = 0.5;
        a[(1, 0)] = 0.5;
        a[(4, 2)] = -0.25;
        let mut b = DMatrix::<f64>::zeros(6, 6);
        b[(2, 3)] = 1.0;
        assert_eq!(independent_blocks(&[&a, &b]), vec![0..2, 2..5, 5..6]);
        b[(1, 5)] = 1.0;
        assert_eq!(independent_blocks(&[&a, &b]), vec![0..6]);
        assert_eq!(car_of(&[0..2, 2..5, 5..6], 3), 2..5);
    }
}
