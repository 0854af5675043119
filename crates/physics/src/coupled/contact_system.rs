//! The small contact system of the low-rank path, `(I + F H) y = Uᵀ x₀ + F b` (see
//! [`super::low_rank`]), formed and solved in time linear in the number of contacts.
//!
//! - F is formed only for pairs within the reach of each other's truncated columns of `A_b⁻¹`
//!   (elsewhere it is exactly zero), each entry as the dense formation forms it.
//! - H is kept in compressed rows without its exact zeros: contacts of different vehicles,
//!   and of different cars of a train, are not coupled through the vehicles.
//! - Contacts off the deck whose whole car is off the deck have a row and a column of the
//!   identity and a zero right-hand side: they leave the system (y = 0).
//! - In the contacts' own order (front first, vehicle by vehicle) the system is banded when
//!   the vehicles are listed along the deck, and a banded LU solves it.
//!
//! Every skipped operation would add an exact zero, so in the contacts' own order the result
//! is identical to the bit to the dense solve of all contacts (the test
//! `matches_the_dense_solve_to_the_bit`). Only when several vehicles are listed in an order
//! that makes the band much wider than the order along the deck (vehicles listed out of their
//! order on the deck, near each other) are the contacts on the deck sorted along it: the
//! same system, eliminated in another order.
use nalgebra::DMatrix;

use super::contact::{ContactShape, ContactSpec};
use super::dense::{band_lu_solve_in_place, Band};
use super::low_rank::ColumnCache;

/// The constant `H = K − K G K` in compressed rows, without its exact zeros (other vehicles,
/// other cars of a train: a train's matrices are block-diagonal per car, and so, to the bit,
/// are the Cholesky factor and the inverse of its effective matrix). A contact's row thus
/// holds the contacts of its car.
#[derive(Debug, Clone)]
pub struct ContactCoupling {
    row_start: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl ContactCoupling {
    /// H from the vehicles' inverse effective matrices.
    pub fn new(contacts: &[ContactSpec], vehicle_inverse: &[DMatrix<f64>]) -> ContactCoupling {
        let mut coupling = ContactCoupling {
            row_start: vec![0],
            columns: Vec::new(),
            values: Vec::new(),
        };
        for (c, cc) in contacts.iter().enumerate() {
            for (d, cd) in contacts.iter().enumerate() {
                let mut value = if c == d { cc.k } else { 0.0 };
                if cc.vehicle == cd.vehicle {
                    let g = vehicle_inverse[cc.vehicle][(cc.local_dof, cd.local_dof)];
                    value -= cc.k * g * cd.k;
                }
                if value != 0.0 {
                    coupling.columns.push(d);
                    coupling.values.push(value);
                }
            }
            coupling.row_start.push(coupling.columns.len());
        }
        coupling
    }

    /// The number of contacts.
    pub fn len(&self) -> usize {
        self.row_start.len() - 1
    }

    /// Row c dense over the contacts it reaches: the first of them and `H[c][first..=last]`
    /// (zeros between, if any).
    pub fn row_span(&self, c: usize) -> (usize, Vec<f64>) {
        let reached = &self.columns[self.row_start[c]..self.row_start[c + 1]];
        let first = reached.first().copied().unwrap_or(c);
        let last = reached.last().copied().unwrap_or(c);
        let mut row = vec![0.0; last + 1 - first];
        for (d, value) in self.row(c) {
            row[d - first] = value;
        }
        (first, row)
    }

    /// The nonzero entries `(d, H[c][d])` of row c, d ascending.
    #[inline]
    pub fn row(&self, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.row_start[c]..self.row_start[c + 1];
        self.columns[range.clone()]
            .iter()
            .copied()
            .zip(self.values[range].iter().copied())
    }
}

/// A contact that is not in the system this step.
const OUT: usize = usize::MAX;

/// The order in which the contacts enter the system, see [`ContactWork::new`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactOrder {
    /// Always the contacts' own order (one vehicle: its results those of the dense solve).
    Own,
    /// The contacts' own order unless sorting those on the deck along it makes the band much
    /// narrower (several vehicles).
    OwnOrAlongDeck,
}

/// Scratch of the contact system, sized once for the number of contacts.
#[derive(Debug, Clone)]
pub struct ContactWork {
    /// `Uᵀ x₀`, then y.
    pub y: Vec<f64>,
    /// `b = K Eᵀ A_v⁻¹ f_v`.
    pub b: Vec<f64>,
    /// Contact forces h.
    pub h: Vec<f64>,
    policy: ContactOrder,
    /// Per contact on the deck, the X range of its nodes, and that of its columns' supports.
    span: Vec<(f64, f64)>,
    reach: Vec<(f64, f64)>,
    /// The contacts on the deck, by the start of their span (then by index).
    by_x: Vec<usize>,
    /// Per contact, whether it is in the system in its own order.
    needed: Vec<bool>,
    /// The contacts of the system, in their order of elimination, and per contact its place
    /// there (or [`OUT`]).
    order: Vec<usize>,
    rank: Vec<usize>,
    /// Per contact, the least and greatest rank of the contacts of its row of H.
    coupled: Vec<(usize, usize)>,
    /// The nonzero flexibilities `(d, F[c][d])` of row c at `f_start[c]..f_start[c + 1]`,
    /// d ascending.
    f_start: Vec<usize>,
    flexibility: Vec<(usize, f64)>,
    /// The system `I + F H` in band storage, and its right-hand side `y₀ + F b`, then y.
    system: Vec<f64>,
    solution: Vec<f64>,
}

impl ContactWork {
    /// Scratch for `m` contacts, ordered by `policy`.
    pub fn new(m: usize, policy: ContactOrder) -> ContactWork {
        ContactWork {
            y: vec![0.0; m],
            b: vec![0.0; m],
            h: vec![0.0; m],
            policy,
            span: vec![(0.0, 0.0); m],
            reach: vec![(0.0, 0.0); m],
            by_x: Vec::with_capacity(m),
            needed: vec![false; m],
            order: Vec::with_capacity(m),
            rank: vec![OUT; m],
            coupled: vec![(OUT, 0); m],
            f_start: vec![0; m + 1],
            flexibility: Vec::with_capacity(m * m),
            // The widest band: lower = upper = m − 1.
            system: vec![0.0; m * (3 * m).max(1)],
            solution: vec![0.0; m],
        }
    }

    /// The pairs `(c, d)` of nonzero flexibility formed in the last solve.
    #[cfg(test)]
    fn pairs(&self) -> Vec<(usize, usize)> {
        (0..self.y.len())
            .flat_map(|c| {
                self.flexibility[self.f_start[c]..self.f_start[c + 1]]
                    .iter()
                    .map(move |&(d, _)| (c, d))
            })
            .collect()
    }
}

/// Solves the contact system for y, and sets `h = H y − b`. `x_b` holds x₀; `work.b` holds b.
/// Returns false if the system is singular.
pub fn solve_contact_system(
    shapes: &[ContactShape],
    coupling: &ContactCoupling,
    cache: &ColumnCache,
    x_b: &[f64],
    work: &mut ContactWork,
) -> bool {
    let m = shapes.len();
    // y₀ = Uᵀ x₀, and where each contact on the deck is and reaches.
    work.by_x.clear();
    for (c, shape) in shapes.iter().enumerate() {
        work.y[c] = shape.apply(x_b);
        if shape.len > 0 {
            let mut span = (f64::INFINITY, f64::NEG_INFINITY);
            let mut reach = span;
            for (dof, _) in shape.entries() {
                let x = cache.position(dof);
                let (lo, hi) = cache.reach(dof);
                span = (span.0.min(x), span.1.max(x));
                reach = (reach.0.min(lo), reach.1.max(hi));
            }
            work.span[c] = span;
            work.reach[c] = reach;
            work.by_x.push(c);
        }
    }
    let span = &work.span;
    work.by_x
        .sort_unstable_by(|&c, &d| span[c].0.total_cmp(&span[d].0).then(c.cmp(&d)));
    form_flexibility(shapes, cache, work);
    let band = choose_order(coupling, work);
    form_system(coupling, band, work);
    let n = band.n;
    if n > 0
        && !band_lu_solve_in_place(
            &mut work.system[..n * band.width()],
            band,
            &mut work.solution[..n],
        )
    {
        return false;
    }
    for c in 0..m {
        let r = work.rank[c];
        work.y[c] = if r == OUT { 0.0 } else { work.solution[r] };
    }
    for (c, force) in work.h.iter_mut().enumerate() {
        *force = coupling
            .row(c)
            .map(|(d, value)| value * work.y[d])
            .sum::<f64>()
            - work.b[c];
    }
    true
}

/// The nonzero `F[c][d] = Σ w_d · N_c · (column of d's DOF)` for the pairs within reach, by
/// rows, each formed as the dense formation forms it (F is symmetric only up to rounding).
fn form_flexibility(shapes: &[ContactShape], cache: &ColumnCache, work: &mut ContactWork) {
    let ContactWork {
        span,
        reach,
        by_x,
        f_start,
        flexibility,
        ..
    } = work;
    // Bounds of how far a span extends, and a reach beyond its span, over the contacts on the
    // deck: the candidates d of row c are the contacts whose span starts within them.
    let (mut extent, mut before, mut after) = (0.0_f64, 0.0_f64, 0.0_f64);
    for &d in by_x.iter() {
        extent = extent.max(span[d].1 - span[d].0);
        before = before.max(span[d].0 - reach[d].0);
        after = after.max(reach[d].1 - span[d].1);
    }
    flexibility.clear();
    f_start[0] = 0;
    for c in 0..shapes.len() {
        if shapes[c].len > 0 {
            let (lo, hi) = (span[c].0 - after - extent, span[c].1 + before);
            let first = by_x.partition_point(|&d| span[d].0 < lo);
            let row_start = flexibility.len();
            for &d in by_x[first..].iter() {
                if span[d].0 > hi {
                    break;
                }
                // Row c's nodes within the support of some column of d.
                if reach[d].0 > span[c].1 || reach[d].1 < span[c].0 {
                    continue;
                }
                let mut f = 0.0;
                for (dof_d, w_d) in shapes[d].entries() {
                    f += w_d * cache.apply(&shapes[c], dof_d);
                }
                if f != 0.0 {
                    flexibility.push((d, f));
                }
            }
            flexibility[row_start..].sort_unstable_by_key(|&(d, _)| d);
        }
        f_start[c + 1] = flexibility.len();
    }
}

/// Sets the order of elimination and the ranks; returns the band of the system in it.
fn choose_order(coupling: &ContactCoupling, work: &mut ContactWork) -> Band {
    // Own order: every contact on the deck, and every contact that H couples to one (its
    // column of F H is not that of the identity).
    work.needed.iter_mut().for_each(|n| *n = false);
    for &e in work.by_x.iter() {
        work.needed[e] = true;
        for (d, _) in coupling.row(e) {
            work.needed[d] = true;
        }
    }
    work.order.clear();
    for (c, &needed) in work.needed.iter().enumerate() {
        if needed {
            work.order.push(c);
        }
    }
    set_ranks(work);
    let own = band_of(coupling, work);
    if work.policy == ContactOrder::Own {
        return own;
    }
    // Along the deck, without the contacts off it (their y is zero).
    work.order.clear();
    work.order.extend_from_slice(&work.by_x);
    set_ranks(work);
    let along = band_of(coupling, work);
    // The own order unless its elimination costs more than twice as much and more than a few
    // microseconds (its results are then those of the dense solve, to the bit).
    if cost(own) > 2 * cost(along) + SMALL_ELIMINATION {
        return along;
    }
    work.order.clear();
    for (c, &needed) in work.needed.iter().enumerate() {
        if needed {
            work.order.push(c);
        }
    }
    set_ranks(work);
    own
}

/// The multiplications of a banded elimination, about.
fn cost(band: Band) -> usize {
    band.n * (band.lower + 1) * (band.lower + band.upper + 1)
}

/// An elimination cost (multiplications) below which the order does not matter.
const SMALL_ELIMINATION: usize = 8192;

fn set_ranks(work: &mut ContactWork) {
    work.rank.iter_mut().for_each(|r| *r = OUT);
    for (i, &c) in work.order.iter().enumerate() {
        work.rank[c] = i;
    }
}

/// The band of `I + F H` in the current order: row rank(c) reaches the ranks of the contacts
/// of H's rows of the contacts in c's row of F.
fn band_of(coupling: &ContactCoupling, work: &mut ContactWork) -> Band {
    // Per contact e, the least and greatest rank in its row of H.
    for (e, range) in work.coupled.iter_mut().enumerate() {
        *range = coupling
            .row(e)
            .map(|(d, _)| work.rank[d])
            .filter(|&r| r != OUT)
            .fold((OUT, 0), |(lo, hi), r| (lo.min(r), hi.max(r)));
    }
    let (mut lower, mut upper) = (0, 0);
    for (r, &c) in work.order.iter().enumerate() {
        for &(e, _) in &work.flexibility[work.f_start[c]..work.f_start[c + 1]] {
            let (lo, hi) = work.coupled[e];
            if lo != OUT {
                lower = lower.max(r.saturating_sub(lo));
                upper = upper.max(hi.saturating_sub(r));
            }
        }
    }
    Band {
        n: work.order.len(),
        lower,
        upper,
    }
}

/// `I + F H` and `y₀ + F b` in the current order, each entry summed over e ascending as the
/// dense formation sums it (skipping only exact zeros).
fn form_system(coupling: &ContactCoupling, band: Band, work: &mut ContactWork) {
    let ContactWork {
        y,
        b,
        order,
        rank,
        f_start,
        flexibility,
        system,
        solution,
        ..
    } = work;
    for (r, &c) in order.iter().enumerate() {
        let (first, end) = band.columns(r);
        system[band.index(r, first)..band.index(r, first) + (end - first)].fill(0.0);
        let row = &flexibility[f_start[c]..f_start[c + 1]];
        for &(e, f) in row {
            for (d, value) in coupling.row(e) {
                if rank[d] != OUT {
                    system[band.index(r, rank[d])] += f * value;
                }
            }
        }
        system[band.index(r, r)] += 1.0;
        solution[r] = y[c] + row.iter().map(|&(e, f)| f * b[e]).sum::<f64>();
    }
}

#[cfg(test)]
mod tests {
    use super::super::dense::lu_solve_in_place;
    use super::*;
    use crate::bridge_solve::BridgeFactor;
    use crate::sparse::Cholesky;
    use crate::vehicle::Direction;

    /// A chain of `n` DOFs 1 m apart with the effective matrix tridiag(−1, 4, −1): its inverse
    /// decays by 2 − √3 per metre, so a column reaches about 31 m before the cache drops it.
    fn chain(n: usize) -> BridgeFactor {
        let mut lower = Vec::new();
        for i in 0..n {
            lower.push((i, i, 4.0));
            if i > 0 {
                lower.push((i, i - 1, -1.0));
            }
        }
        BridgeFactor::Sparse(Cholesky::new(n, &lower, "test chain").unwrap())
    }

    /// A linear shape at `x` on the chain (no entries for `None`: off the deck).
    fn shape(x: Option<f64>) -> ContactShape {
        let mut s = ContactShape::default();
        if let Some(x) = x {
            let i = x.floor() as usize;
            let t = x - i as f64;
            s.len = 2;
            s.dofs[..2].copy_from_slice(&[i, i + 1]);
            s.weights[..2].copy_from_slice(&[1.0 - t, t]);
        }
        s
    }

    /// Contacts of `cars` (contacts per car) on one vehicle each listed in `vehicles`, with
    /// per-car inverse effective matrices `G = (I + coupling·offdiagonal)/(2k)` (exact zeros
    /// between cars).
    fn vehicles(cars: &[&[usize]], k: f64) -> (Vec<ContactSpec>, Vec<DMatrix<f64>>) {
        let (mut specs, mut inverses) = (Vec::new(), Vec::new());
        let mut dof = 0;
        for (v, train) in cars.iter().enumerate() {
            let n: usize = train.iter().sum();
            let mut g = DMatrix::zeros(n, n);
            let mut start = 0;
            for &len in train.iter() {
                for i in start..start + len {
                    for j in start..start + len {
                        let coupling = 0.3 / (1.0 + (i as f64 - j as f64).abs());
                        g[(i, j)] = if i == j { 1.0 } else { coupling } / (2.0 * k);
                    }
                }
                start += len;
            }
            for i in 0..n {
                specs.push(ContactSpec {
                    vehicle: v,
                    wheel_offset: 0.0,
                    direction: Direction::Vertical,
                    k,
                    static_force: 0.0,
                    vehicle_dof: dof + i,
                    local_dof: i,
                });
            }
            dof += n;
            inverses.push(g);
        }
        (specs, inverses)
    }

    /// The dense solve this replaces, as the low-rank path formed and solved it before (F for
    /// every pair, H dense, a dense LU on all contacts in their order): y and h.
    fn dense_solve(
        shapes: &[ContactShape],
        coupling: &ContactCoupling,
        cache: &ColumnCache,
        x0: &[f64],
        b: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let m = shapes.len();
        let mut h_dense = vec![0.0; m * m];
        for c in 0..m {
            for (d, value) in coupling.row(c) {
                h_dense[c * m + d] = value;
            }
        }
        let mut flexibility = vec![0.0; m * m];
        let mut y = vec![0.0; m];
        for c in 0..m {
            y[c] = shapes[c].apply(x0);
            for d in 0..m {
                let mut f = 0.0;
                for (dof_d, w_d) in shapes[d].entries() {
                    f += w_d * cache.apply(&shapes[c], dof_d);
                }
                flexibility[c * m + d] = f;
            }
        }
        let mut system = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for c in 0..m {
            let row = &flexibility[c * m..(c + 1) * m];
            rhs[c] = y[c] + row.iter().zip(b).map(|(f, b)| f * b).sum::<f64>();
            for d in 0..m {
                let fh: f64 = (0..m).map(|e| row[e] * h_dense[e * m + d]).sum();
                system[c * m + d] = if c == d { 1.0 } else { 0.0 } + fh;
            }
        }
        assert!(lu_solve_in_place(&mut system, m, &mut rhs));
        let h = (0..m)
            .map(|c| (0..m).map(|d| h_dense[c * m + d] * rhs[d]).sum::<f64>() - b[c])
            .collect();
        (rhs, h)
    }

    /// Runs the sparse solve and the dense one on the same data; returns the sparse solve's
    /// work (its pairs and order) and the largest differences of y and h relative to their
    /// largest magnitudes, and whether they are equal to the bit.
    fn compare(
        positions: &[Option<f64>],
        cars: &[&[usize]],
        policy: ContactOrder,
    ) -> (ContactWork, f64, bool) {
        let n = 200;
        let mut factor = chain(n);
        let mut cache = ColumnCache::with_positions((0..n).map(|i| i as f64).collect(), n);
        let shapes: Vec<ContactShape> = positions.iter().map(|&x| shape(x)).collect();
        cache.next_step();
        for s in &shapes {
            for (dof, _) in s.entries() {
                cache.ensure(dof, &mut factor);
            }
        }
        let (specs, inverses) = vehicles(cars, 10.0);
        assert_eq!(specs.len(), shapes.len());
        let coupling = ContactCoupling::new(&specs, &inverses);
        let x0: Vec<f64> = (0..n).map(|i| (0.05 * i as f64).sin()).collect();
        let b: Vec<f64> = (0..shapes.len()).map(|c| 0.1 * c as f64 - 0.3).collect();
        let (y_dense, h_dense) = dense_solve(&shapes, &coupling, &cache, &x0, &b);
        let mut work = ContactWork::new(shapes.len(), policy);
        work.b.copy_from_slice(&b);
        assert!(solve_contact_system(
            &shapes, &coupling, &cache, &x0, &mut work
        ));
        let relative = |a: &[f64], e: &[f64]| {
            let scale = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            a.iter()
                .zip(e)
                .fold(0.0_f64, |m, (a, e)| m.max((a - e).abs() / scale))
        };
        let error = relative(&work.y, &y_dense).max(relative(&work.h, &h_dense));
        let same = work.y.iter().zip(&y_dense).all(|(a, e)| a == e)
            && work.h.iter().zip(&h_dense).all(|(a, e)| a == e);
        (work, error, same)
    }

    #[test]
    fn matches_the_dense_solve_to_the_bit() {
        // One vehicle whose contacts all couple, every 3 m over 45 m: the band is full.
        let positions: Vec<Option<f64>> = (0..16).map(|i| Some(80.2 - 3.0 * i as f64)).collect();
        let (work, _, same) = compare(&positions, &[&[16]], ContactOrder::Own);
        assert!(same);
        assert!(work.pairs().len() > 16 * 8, "{} pairs", work.pairs().len());
        // A train of four cars along 120 m entering the deck: banded, coupled across cars by
        // the bridge; the two rear cars still off the deck, the second's last wheel too.
        let positions: Vec<Option<f64>> = (0..16)
            .map(|i| Some(140.6 - 7.5 * i as f64).filter(|&x| x >= 90.0))
            .collect();
        let (work, _, same) = compare(&positions, &[&[4, 4, 4, 4]], ContactOrder::Own);
        assert!(same);
        let pairs = work.pairs();
        assert!(pairs.iter().any(|&(c, d)| c / 4 != d / 4));
        // The off-deck wheel of the second car stays (its car is on the deck), the two rear
        // cars leave the system.
        assert_eq!(work.order, (0..8).collect::<Vec<_>>());
        // Vehicles along the deck in their own order: the same, with either policy.
        let positions = [
            Some(22.5),
            Some(18.25),
            None,
            Some(60.5),
            Some(57.0),
            Some(43.75),
            Some(40.0),
        ];
        for policy in [ContactOrder::Own, ContactOrder::OwnOrAlongDeck] {
            let (work, _, same) = compare(&positions, &[&[3], &[2, 2]], policy);
            assert!(same, "{policy:?}");
            assert_eq!(work.order, (0..7).collect::<Vec<_>>());
        }
    }

    #[test]
    fn two_distant_groups_of_contacts_form_two_blocks() {
        // Vehicle 0 near x = 20 m, vehicle 1 (two cars) near x = 150 m, a wheel of vehicle 0
        // still off the deck.
        let positions = [
            Some(22.5),
            None,
            Some(18.25),
            Some(150.5),
            Some(147.0),
            Some(143.75),
            Some(155.0),
        ];
        let (work, _, same) = compare(&positions, &[&[3], &[2, 2]], ContactOrder::Own);
        assert!(same);
        let pairs = work.pairs();
        let group = |c: usize| usize::from(c >= 3);
        assert!(pairs.iter().all(|&(c, d)| group(c) == group(d)));
        assert!(pairs.iter().all(|&(c, d)| c != 1 && d != 1));
        // Every pair within a group is coupled by the flexibility (within its reach).
        assert_eq!(pairs.len(), 2 * 2 + 4 * 4);
    }

    #[test]
    fn vehicles_listed_out_of_their_order_on_the_deck_are_sorted_along_it() {
        // Forty vehicles of two contacts 4 m apart, listed alternately from both ends of the
        // stretch: in their own order the band spans all the contacts.
        let places: Vec<usize> = (0..40)
            .map(|i| if i % 2 == 0 { i / 2 } else { 39 - i / 2 })
            .collect();
        let positions: Vec<Option<f64>> = places
            .iter()
            .flat_map(|&p| {
                let x = 20.3 + 4.0 * p as f64;
                [Some(x + 2.5), Some(x)]
            })
            .collect();
        let cars: Vec<&[usize]> = vec![&[2]; 40];
        let (work, error, _) = compare(&positions, &cars, ContactOrder::OwnOrAlongDeck);
        assert!(error < 1e-13, "error {error}");
        assert_ne!(work.order, (0..80).collect::<Vec<_>>());
        let x: Vec<f64> = work.order.iter().map(|&c| positions[c].unwrap()).collect();
        assert!(x.windows(2).all(|w| w[0] <= w[1]), "{x:?}");
        // The own order is kept for one vehicle, whatever its band.
        let (work, _, same) = compare(&positions, &[&[80]], ContactOrder::Own);
        assert!(same);
        assert_eq!(work.order, (0..80).collect::<Vec<_>>());
    }
}
