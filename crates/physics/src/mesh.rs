//! The 2-D frame mesh: nodes in the X–Z plane, Euler–Bernoulli frame elements, supports, and
//! the numbering of the free DOFs (u, w, theta) per node.
//!
//! The contract's bridge ([`Mesh::viaduct`]) is a straight deck on the X axis from 0 to
//! `n_spans * span_length`, with a pier under every support `x = k * span_length`, fixed at its
//! base `z = -pier_height` and sharing its top node with the deck (a rigid joint). The deck is
//! numbered first, so its nodes are `0..=n_deck_elements` from left to right.
use super::config::{BridgeConfig, Section};

/// DOFs per node: longitudinal u, vertical w, rotation theta = dw/dx.
pub const NODE_DOFS: usize = 3;

/// Index of a node DOF: u (along X).
pub const U: usize = 0;
/// Index of a node DOF: w (along Z).
pub const W: usize = 1;
/// Index of a node DOF: theta (about Y, counter-clockwise).
pub const THETA: usize = 2;

/// A mesh node at (x, z) (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// X coordinate (m).
    pub x: f64,
    /// Z coordinate (m, up).
    pub z: f64,
}

/// A 2-D Euler–Bernoulli frame element between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameElement {
    /// Start and end node.
    pub nodes: [usize; 2],
    /// Section and material.
    pub section: Section,
}

/// A pier: its elements from the base up, and its fixed base node.
#[derive(Debug, Clone, PartialEq)]
pub struct Pier {
    /// Element indices, base first.
    pub elements: Vec<usize>,
    /// The fixed base node.
    pub base_node: usize,
}

/// The frame mesh with its DOF numbering.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// The nodes: the deck's from left to right, then each pier's below the deck, base first.
    pub nodes: Vec<Node>,
    /// The frame elements (deck and piers), each joining two nodes.
    pub elements: Vec<FrameElement>,
    /// For each node, the global index of its (u, w, theta) DOFs, `None` where fixed.
    pub dofs: Vec<[Option<usize>; NODE_DOFS]>,
    /// Number of free DOFs.
    pub n_free: usize,
    /// The deck elements from x = 0 to the deck end, in order.
    pub deck_elements: Vec<usize>,
    /// X coordinates of the deck nodes (one more than deck elements), increasing.
    pub deck_x: Vec<f64>,
    /// The piers, left to right.
    pub piers: Vec<Pier>,
}

/// How a single-span beam is supported, for verification meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeamSupports {
    /// Pinned at x = 0 (u, w fixed), roller at the far end (w fixed).
    SimplySupported,
    /// Clamped at x = 0.
    Cantilever,
}

impl Mesh {
    /// The contract's bridge: deck and piers from the bridge parameters.
    pub fn viaduct(cfg: &BridgeConfig) -> Mesh {
        let n_deck = cfg.n_spans * cfg.elements_per_span;
        let dx = cfg.span_length / cfg.elements_per_span as f64;
        let mut nodes: Vec<Node> = (0..=n_deck)
            .map(|i| Node {
                x: i as f64 * dx,
                z: 0.0,
            })
            .collect();
        let mut elements: Vec<FrameElement> = (0..n_deck)
            .map(|i| FrameElement {
                nodes: [i, i + 1],
                section: cfg.deck,
            })
            .collect();
        let mut fixed: Vec<usize> = Vec::new();
        let mut piers = Vec::new();
        let dz = cfg.pier_height / cfg.elements_per_pier as f64;
        for k in 0..=cfg.n_spans {
            let top = k * cfg.elements_per_span;
            let x = nodes[top].x;
            let base = nodes.len();
            // Nodes from the base up, the top one being the deck node.
            let mut chain = Vec::with_capacity(cfg.elements_per_pier + 1);
            for j in 0..cfg.elements_per_pier {
                nodes.push(Node {
                    x,
                    z: -cfg.pier_height + j as f64 * dz,
                });
                chain.push(base + j);
            }
            chain.push(top);
            fixed.push(base);
            let mut pier_elements = Vec::with_capacity(cfg.elements_per_pier);
            for pair in chain.windows(2) {
                pier_elements.push(elements.len());
                elements.push(FrameElement {
                    nodes: [pair[0], pair[1]],
                    section: cfg.pier,
                });
            }
            piers.push(Pier {
                elements: pier_elements,
                base_node: base,
            });
        }
        let fixed_dofs: Vec<(usize, usize)> = fixed
            .iter()
            .flat_map(|&n| (0..NODE_DOFS).map(move |d| (n, d)))
            .collect();
        let deck_x = (0..=n_deck).map(|i| nodes[i].x).collect();
        Mesh::number(
            nodes,
            elements,
            &fixed_dofs,
            (0..n_deck).collect(),
            deck_x,
            piers,
        )
    }

    /// A straight single-span beam on the X axis, for verification against closed forms.
    pub fn beam(length: f64, n_elements: usize, section: Section, supports: BeamSupports) -> Mesh {
        let dx = length / n_elements as f64;
        let nodes: Vec<Node> = (0..=n_elements)
            .map(|i| Node {
                x: i as f64 * dx,
                z: 0.0,
            })
            .collect();
        let elements = (0..n_elements)
            .map(|i| FrameElement {
                nodes: [i, i + 1],
                section,
            })
            .collect();
        let fixed = match supports {
            BeamSupports::SimplySupported => vec![(0, U), (0, W), (n_elements, W)],
            BeamSupports::Cantilever => vec![(0, U), (0, W), (0, THETA)],
        };
        let deck_x = nodes.iter().map(|n| n.x).collect();
        Mesh::number(
            nodes,
            elements,
            &fixed,
            (0..n_elements).collect(),
            deck_x,
            Vec::new(),
        )
    }

    /// A vertical cantilever from z = −height (clamped) up to z = 0 (free), for verification.
    pub fn cantilever_pier(height: f64, n_elements: usize, section: Section) -> Mesh {
        let dz = height / n_elements as f64;
        let nodes: Vec<Node> = (0..=n_elements)
            .map(|i| Node {
                x: 0.0,
                z: -height + i as f64 * dz,
            })
            .collect();
        let elements = (0..n_elements)
            .map(|i| FrameElement {
                nodes: [i, i + 1],
                section,
            })
            .collect();
        let fixed = [(0, U), (0, W), (0, THETA)];
        let piers = vec![Pier {
            elements: (0..n_elements).collect(),
            base_node: 0,
        }];
        Mesh::number(nodes, elements, &fixed, Vec::new(), vec![0.0], piers)
    }

    fn number(
        nodes: Vec<Node>,
        elements: Vec<FrameElement>,
        fixed: &[(usize, usize)],
        deck_elements: Vec<usize>,
        deck_x: Vec<f64>,
        piers: Vec<Pier>,
    ) -> Mesh {
        // Mark the fixed DOFs first: a search of `fixed` per DOF was quadratic in the bridge
        // size (a 16,387-span bridge took > 30 s under the fuzzer; found by
        // fuzz/fuzz_targets/deserialize_state.rs).
        let mut is_fixed = vec![[false; NODE_DOFS]; nodes.len()];
        for &(node, d) in fixed {
            is_fixed[node][d] = true;
        }
        let mut dofs = vec![[None; NODE_DOFS]; nodes.len()];
        let mut n_free = 0;
        for (slots, fixed) in dofs.iter_mut().zip(&is_fixed) {
            for (slot, _) in slots.iter_mut().zip(fixed).filter(|(_, f)| !**f) {
                *slot = Some(n_free);
                n_free += 1;
            }
        }
        Mesh {
            nodes,
            elements,
            dofs,
            n_free,
            deck_elements,
            deck_x,
            piers,
        }
    }

    /// Deck length (m).
    pub fn deck_length(&self) -> f64 {
        self.deck_x.last().copied().unwrap_or(0.0) - self.deck_x[0]
    }

    /// The six global DOF slots (u, w, theta of the start node, then of the end node) of an
    /// element.
    pub fn element_dofs(&self, element: usize) -> [Option<usize>; 2 * NODE_DOFS] {
        let [a, b] = self.elements[element].nodes;
        let (da, db) = (self.dofs[a], self.dofs[b]);
        [da[0], da[1], da[2], db[0], db[1], db[2]]
    }

    /// Length and direction cosines (cos, sin of the angle from X towards Z) of an element.
    pub fn element_geometry(&self, element: usize) -> (f64, f64, f64) {
        let [a, b] = self.elements[element].nodes;
        let (dx, dz) = (
            self.nodes[b].x - self.nodes[a].x,
            self.nodes[b].z - self.nodes[a].z,
        );
        let length = dx.hypot(dz);
        (length, dx / length, dz / length)
    }

    /// The free DOFs of the deck's nodes, ascending: those a wheel's shape can reach.
    pub fn deck_dofs(&self) -> Vec<usize> {
        let mut dofs: Vec<usize> = self
            .deck_elements
            .iter()
            .flat_map(|&e| self.elements[e].nodes)
            .flat_map(|node| self.dofs[node].into_iter().flatten())
            .collect();
        dofs.sort_unstable();
        dofs.dedup();
        dofs
    }

    /// Whether `x` lies on the deck, its ends included (where [`Mesh::locate_on_deck`] finds
    /// an element).
    pub fn is_on_deck(&self, x: f64) -> bool {
        let n = self.deck_x.len();
        n >= 2 && x >= self.deck_x[0] && x <= self.deck_x[n - 1]
    }

    /// The deck element under `x` and the local coordinate s from its start node, or `None`
    /// off the deck. A point on an interior node belongs to the element on its right; the deck
    /// end belongs to the last element.
    pub fn locate_on_deck(&self, x: f64) -> Option<(usize, f64)> {
        if !self.is_on_deck(x) {
            return None;
        }
        let n = self.deck_x.len();
        let i = (self.deck_x.partition_point(|&xi| xi <= x)).clamp(1, n - 1) - 1;
        Some((i, x - self.deck_x[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viaduct_counts() {
        let cfg = BridgeConfig::paper_example2();
        let m = Mesh::viaduct(&cfg);
        // 19 deck nodes + 4 piers x 3 interior nodes are free; 4 bases fixed.
        assert_eq!(m.n_free, (19 + 12) * 3);
        assert_eq!(m.elements.len(), 18 + 16);
        assert_eq!(m.piers.len(), 4);
        assert_eq!(m.deck_length(), 120.0);
        assert_eq!(m.locate_on_deck(0.0), Some((0, 0.0)));
        assert_eq!(m.locate_on_deck(120.0).map(|l| l.0), Some(17));
        assert!(m.locate_on_deck(-1e-9).is_none() && m.locate_on_deck(120.000001).is_none());
        let (i, s) = m.locate_on_deck(61.0).unwrap();
        assert_eq!(i, 9);
        assert!((s - 1.0).abs() < 1e-12);
    }
}
