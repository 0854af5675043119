"""The bridge as a 2-D frame (docs/model.md, "The bridge"): stiffness and consistent mass of
deck and piers from the FMU's parameters, and its natural frequencies, for the tools (the deck-
acceleration filter of EN 1990 Annex A2 needs the first mode) and the tests' reference model.

Node DOFs (u, w, theta) in the global frame (X along the deck, Z up); deck nodes first (x = 0
.. deck length), then each pier's nodes from the top down, its base fixed.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np


def frame_element(E, A, I, mbar, L, c, s):
    """Global stiffness and consistent mass (6x6) of a frame element at angle (c, s)."""
    k = np.zeros((6, 6))
    ea, ei = E * A / L, E * I
    k[np.ix_([0, 3], [0, 3])] = ea * np.array([[1, -1], [-1, 1]])
    kb = ei / L**3 * np.array([[12, 6 * L, -12, 6 * L],
                               [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                               [-12, -6 * L, 12, -6 * L],
                               [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
    idx = [1, 2, 4, 5]
    k[np.ix_(idx, idx)] = kb
    m = np.zeros((6, 6))
    m[np.ix_([0, 3], [0, 3])] = mbar * L / 6 * np.array([[2, 1], [1, 2]])
    mb = mbar * L / 420 * np.array([[156, 22 * L, 54, -13 * L],
                                    [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                                    [54, 13 * L, 156, -22 * L],
                                    [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    m[np.ix_(idx, idx)] = mb
    t = np.zeros((6, 6))
    r = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    t[:3, :3] = r
    t[3:, 3:] = r
    return t.T @ k @ t, t.T @ m @ t


@dataclasses.dataclass
class Frame:
    """K and M over the free DOFs; `free`: their global DOF numbers; `gmap`: global DOF ->
    free index (-1 when fixed); `n_deck`: the deck's node count."""

    K: np.ndarray
    M: np.ndarray
    free: np.ndarray
    gmap: np.ndarray
    n_deck: int
    element_length: float
    deck_length: float


def build(n_spans: int, span: float, pier_height: float, ne_span: int, ne_pier: int,
          deck: tuple[float, float, float, float], pier: tuple[float, float, float, float]
          ) -> Frame:
    """The frame; `deck`, `pier`: (E, A, I, mass per length)."""
    le = span / ne_span
    n_deck = n_spans * ne_span + 1
    coords = [(i * le, 0.0) for i in range(n_deck)]
    elements = [(i, i + 1, deck) for i in range(n_deck - 1)]
    bases = []
    for k in range(n_spans + 1):
        prev, hp = k * ne_span, pier_height / ne_pier
        for j in range(1, ne_pier + 1):
            coords.append((k * span, -j * hp))
            elements.append((len(coords) - 1, prev, pier))  # from the lower node up
            prev = len(coords) - 1
        bases.append(prev)
    ndof = 3 * len(coords)
    K, M = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for a, b, (E, A, I, mbar) in elements:
        (xa, za), (xb, zb) = coords[a], coords[b]
        L = math.hypot(xb - xa, zb - za)
        ke, me = frame_element(E, A, I, mbar, L, (xb - xa) / L, (zb - za) / L)
        dofs = [3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2]
        K[np.ix_(dofs, dofs)] += ke
        M[np.ix_(dofs, dofs)] += me
    fixed = {3 * n + j for n in bases for j in range(3)}
    free = np.array([i for i in range(ndof) if i not in fixed])
    gmap = -np.ones(ndof, dtype=int)
    gmap[free] = np.arange(len(free))
    return Frame(K[np.ix_(free, free)], M[np.ix_(free, free)], free, gmap, n_deck, le,
                 n_spans * span)


def from_parameters(values: dict) -> Frame:
    """The frame of the FMU's bridge parameters (every one given, defaults included)."""
    section = lambda part: tuple(float(values[f"{part}.{q}"])  # noqa: E731
                                 for q in ("E", "A", "I", "massPerLength"))
    return build(int(values["bridge.nSpans"]), float(values["bridge.spanLength"]),
                 float(values["bridge.pierHeight"]), int(values["bridge.elementsPerSpan"]),
                 int(values["bridge.elementsPerPier"]), section("bridge"), section("pier"))


def modes(frame: Frame, count: int = 6) -> list[tuple[float, str]]:
    """The `count` lowest natural frequencies (Hz) with what moves most in each: 'vertical'
    (the deck's w) or 'sway' (the deck's u)."""
    L = np.linalg.cholesky(frame.M)
    Li = np.linalg.inv(L)
    w2, V = np.linalg.eigh(Li @ frame.K @ Li.T)
    shapes = Li.T @ V
    deck_u = frame.gmap[0:3 * frame.n_deck:3]
    deck_w = frame.gmap[1:3 * frame.n_deck:3]
    out = []
    for i in range(min(count, len(w2))):
        u = np.max(np.abs(shapes[deck_u[deck_u >= 0], i]))
        w = np.max(np.abs(shapes[deck_w[deck_w >= 0], i]))
        out.append((math.sqrt(max(w2[i], 0.0)) / (2 * math.pi), "vertical" if w >= u else "sway"))
    return out


def first_vertical_frequency(values: dict) -> float:
    """f0 (Hz): the lowest mode in which the deck moves mostly vertically."""
    frame = from_parameters(values)
    for count in (6, 24, len(frame.free)):
        found = [f for f, kind in modes(frame, count) if kind == "vertical"]
        if found:
            return found[0]
    raise ValueError("no vertical mode")
