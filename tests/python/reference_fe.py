"""An independent, dense NumPy implementation of the model's FE scheme (docs/model.md; Ju & Lin
2007, section 4), written from the model's description alone, as an oracle for the FMU.

Notation (frame of docs/model.md: X along travel, Z up, rotations counter-clockwise seen with X
to the right and Z up, so a deck slope dw/dx > 0 and a nose-up pitch are positive):

- Bridge: 2-D Euler-Bernoulli frame elements, node DOFs (u, w, theta = dw/dx on the deck),
  consistent mass (axial m L/6 [2 1; 1 2], transverse m L/420 [156 22L 54 -13L; ...]), no
  rotary inertia; piers fixed at their bases and sharing the deck node at x = k L_span.
- Vehicle DOFs q = (v1, v2, v3, phi, u1, u2, u3) measured from the static state; suspension
  elongations v3 + D1 phi - v1, v3 - D2 phi - v2, u3 + Hc phi - u1, u3 + Hc phi - u2 (the
  paper's Eq. 14 elongations with z up and pitch nose-up).
- Contact of wheel i at x_i: compression c_i = w_road(x_i) - v_i + delta_i, R_i = R_i,static +
  K_i c_i; R_ix = Kx_i (u_i - u_road(x_i) + deltax_i), the wheel's force on the road (+X).
  w_road is the deck's Hermite interpolation (u_road linear) for 0 <= x_i <= L_deck, else 0.
  The deck is loaded by -R_i (vertical) and +R_ix (longitudinal) through the same shape
  functions. delta_i, deltax_i: the continuity offsets (contact.continuous = true): when wheel i
  changes road within a step, they take up the jump of the road displacement at the deck end it
  crosses, evaluated with the deck displacements at the start of the step.
- Inertia force -m a0 on each vehicle mass along X; x, v integrated exactly for a0 held.
- Newmark (gamma = 1/2, beta = 1/4) on the coupled system with the contact stiffness at the
  end-of-step positions; initial acceleration from equilibrium at t = 0 with a0 = 0 there (the
  vehicle is in static equilibrium at t = 0, a0 acts from t = 0+). When a0 steps between two
  steps, the inertia load -m a0 steps with it while the absolute accelerations stay
  continuous, so the relative longitudinal accelerations start the step lowered by the jump of
  a0 (the FE scheme's requirement: Newmark must start from accelerations in equilibrium with the
  loads at the step start).

Only what the tests need: no Rayleigh damping (dampingRatio = 0), smooth road, one vehicle.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from vbi import frame


@dataclasses.dataclass
class Params:
    n_spans: int = 3
    span: float = 40.0
    pier_height: float = 15.0
    ne_span: int = 6
    ne_pier: int = 4
    E: float = 2e11
    A: float = 0.2
    I: float = 0.03
    mbar: float = 4e3
    pier_E: float = 2e11
    pier_A: float = 0.2
    pier_I: float = 0.03
    pier_mbar: float = 4e3
    m1: float = 1e3
    m2: float = 1e3
    m3: float = 18e3
    Iv: float = 1e5
    D1: float = 7.0
    D2: float = 7.0
    Hc: float = 2.0
    k1: float = 8e6
    k2: float = 8e6
    kx1: float = 8e6
    kx2: float = 8e6
    c1: float = 2e4
    c2: float = 2e4
    cx1: float = 2e4
    cx2: float = 2e4
    K1: float = 3.85e10
    K2: float = 3.85e10
    K1x: float = 3.85e10
    K2x: float = 3.85e10
    v0: float = 30.0
    x0: float = 0.0
    g: float = 9.81
    dt: float = 1e-3
    beta: float = 0.25
    gamma: float = 0.5
    sensors: tuple = (20.0, 60.0, 100.0, 120.0)

    # FMU start-value names -> fields
    NAMES = {
        "bridge.nSpans": "n_spans", "bridge.spanLength": "span", "bridge.pierHeight": "pier_height",
        "bridge.elementsPerSpan": "ne_span", "bridge.elementsPerPier": "ne_pier",
        "vehicle.v0": "v0", "vehicle.x0": "x0",
    }

    @classmethod
    def from_start_values(cls, sv: dict) -> "Params":
        p = cls()
        sensors = list(p.sensors)
        for name, value in sv.items():
            if name in cls.NAMES:
                field = cls.NAMES[name]
                setattr(p, field, type(getattr(p, field))(value))
            elif name.startswith("sensor[") and name.endswith("].x"):
                sensors[int(name[len("sensor["):-len("].x")]) - 1] = float(value)
            else:
                raise KeyError(f"reference_fe: start value {name} not supported")
        p.sensors = tuple(sensors)
        return p


class Reference:
    """Builds the bridge once; `run(a0_of_t, t_end, h)` returns a dict of output arrays."""

    def __init__(self, p: Params):
        self.p = p
        # the bridge: the frame of vbi.frame (deck nodes first, then the piers, bases fixed)
        fr = frame.build(p.n_spans, p.span, p.pier_height, p.ne_span, p.ne_pier,
                         (p.E, p.A, p.I, p.mbar), (p.pier_E, p.pier_A, p.pier_I, p.pier_mbar))
        self.L_deck = fr.deck_length
        self.le = fr.element_length
        self.free, self.gmap = fr.free, fr.gmap
        nb = len(self.free)
        self.nb = nb
        n = nb + 7
        self.n = n
        self.Kb = np.zeros((n, n))
        self.Mb = np.zeros((n, n))
        self.Kb[:nb, :nb] = fr.K
        self.Mb[:nb, :nb] = fr.M
        self.Cb = np.zeros((n, n))
        # vehicle: q = (v1, v2, v3, phi, u1, u2, u3) at indices nb..nb+6
        V1, V2, V3, PHI, U1, U2, U3 = range(nb, nb + 7)
        self.iv = (V1, V2, V3, PHI, U1, U2, U3)
        for idx, mass in ((V1, p.m1), (V2, p.m2), (V3, p.m3), (PHI, p.Iv), (U1, p.m1),
                          (U2, p.m2), (U3, p.m3)):
            self.Mb[idx, idx] = mass
        for coeffs, kk, cc in (
            ({V3: 1, PHI: p.D1, V1: -1}, p.k1, p.c1),
            ({V3: 1, PHI: -p.D2, V2: -1}, p.k2, p.c2),
            ({U3: 1, PHI: p.Hc, U1: -1}, p.kx1, p.cx1),
            ({U3: 1, PHI: p.Hc, U2: -1}, p.kx2, p.cx2),
        ):
            b = np.zeros(n)
            for i, v in coeffs.items():
                b[i] = v
            self.Kb += kk * np.outer(b, b)
            self.Cb += cc * np.outer(b, b)
        d = p.D1 + p.D2
        self.R_static = ((p.m1 + p.m3 * p.D2 / d) * p.g, (p.m2 + p.m3 * p.D1 / d) * p.g)

    def shape(self, x: float):
        """(Nw, Nu): row vectors over the system DOFs interpolating the road's w and u at x;
        zeros off the deck (rigid ground)."""
        nw = np.zeros(self.n)
        nu = np.zeros(self.n)
        if not (0.0 <= x <= self.L_deck):
            return nw, nu
        le = self.le
        e = min(int(x // le), self.p.n_spans * self.p.ne_span - 1)
        xi = (x - e * le) / le
        i, j = e, e + 1
        hw = (1 - 3 * xi**2 + 2 * xi**3, le * (xi - 2 * xi**2 + xi**3),
              3 * xi**2 - 2 * xi**3, le * (-xi**2 + xi**3))
        for g, v in zip((3 * i + 1, 3 * i + 2, 3 * j + 1, 3 * j + 2), hw):
            if self.gmap[g] >= 0:
                nw[self.gmap[g]] += v
        for g, v in zip((3 * i, 3 * j), (1 - xi, xi)):
            if self.gmap[g] >= 0:
                nu[self.gmap[g]] += v
        return nw, nu

    def contact(self, x1: float, x2: float, delta, deltax):
        """Contact terms at wheel positions x1, x2: a list of (dofs, matrix block) to add to the
        system matrix, and the load vector (without a0)."""
        p = self.p
        blocks = []
        f = np.zeros(self.n)
        V1, V2, _, _, U1, U2, _ = self.iv
        for x, vi, ui, Kv, Kx, rs, dl, dlx in ((x1, V1, U1, p.K1, p.K1x, self.R_static[0],
                                                  delta[0], deltax[0]),
                                                 (x2, V2, U2, p.K2, p.K2x, self.R_static[1],
                                                  delta[1], deltax[1])):
            nw, nu = self.shape(x)
            bw = nw.copy()
            bw[vi] -= 1.0  # c = Nw d - v_i + delta
            iw = np.flatnonzero(bw)
            blocks.append((iw, Kv * np.outer(bw[iw], bw[iw])))
            f += -Kv * dl * bw - rs * nw
            bx = -nu
            bx[ui] += 1.0  # Rx = Kx (u_i - Nu d + deltax)
            ix = np.flatnonzero(bx)
            blocks.append((ix, Kx * np.outer(bx[ix], bx[ix])))
            f += -Kx * dlx * bx
        return blocks, f

    def forces(self, d, x1, x2, delta, deltax):
        p = self.p
        V1, V2, _, _, U1, U2, _ = self.iv
        out = []
        for x, vi, ui, Kv, Kx, rs, dl, dlx in ((x1, V1, U1, p.K1, p.K1x, self.R_static[0],
                                                  delta[0], deltax[0]),
                                                 (x2, V2, U2, p.K2, p.K2x, self.R_static[1],
                                                  delta[1], deltax[1])):
            nw, nu = self.shape(x)
            out.append((rs + Kv * (nw @ d - d[vi] + dl), Kx * (d[ui] - nu @ d + dlx)))
        return out

    def run(self, a0_of_t, t_end: float, h: float = 1e-3):
        p = self.p
        n_steps = int(math.floor(t_end / h + 1e-9))
        Dw = p.D1 + p.D2
        V1, V2, V3, PHI, U1, U2, U3 = self.iv
        inertia = np.zeros(self.n)
        inertia[[U1, U2, U3]] = [p.m1, p.m2, p.m3]
        on = lambda x: 0.0 <= x <= self.L_deck  # noqa: E731
        x, v = p.x0, p.v0
        delta, deltax = [0.0, 0.0], [0.0, 0.0]
        d = np.zeros(self.n)
        vel = np.zeros(self.n)
        blocks, fc = self.contact(x, x - Dw, delta, deltax)
        acc = np.linalg.solve(self.Mb, fc)  # d = 0 at t = 0
        beta, gamma = p.beta, p.gamma
        names = ["time", "vehicle.x", "vehicle.v", "vehicle.v1", "vehicle.v2", "vehicle.v3",
                 "vehicle.phi", "vehicle.u1", "vehicle.u2", "vehicle.u3", "contact.R1",
                 "contact.R2", "contact.R1x", "contact.R2x"] + [
                     f"sensor[{k + 1}].{c}" for k in range(len(p.sensors)) for c in ("w", "u")]
        rows = []

        def record(t):
            (r1, r1x), (r2, r2x) = self.forces(d, x, x - Dw, delta, deltax)
            row = [t, x, v, d[V1], d[V2], d[V3], d[PHI], d[U1], d[U2], d[U3], r1, r2, r1x, r2x]
            for xs in p.sensors:
                nw, nu = self.shape(xs)
                row += [nw @ d, nu @ d]
            rows.append(row)

        record(0.0)
        # the 1 ms grid, the last step shortened to land on t_end (as fmpy does)
        times = [k * h for k in range(n_steps + 1)]
        if times[-1] < t_end - 1e-9 * h:
            times.append(t_end)
        else:
            times[-1] = t_end
        operators = {}
        a0_prev = 0.0
        for k in range(len(times) - 1):
            t, hk = times[k], times[k + 1] - times[k]
            key = round(hk / h, 9)
            if key not in operators:
                a_coef = 1.0 / (beta * hk * hk)
                c_coef = gamma / (beta * hk)
                operators[key] = (a_coef, c_coef, self.Kb + a_coef * self.Mb + c_coef * self.Cb)
            a_coef, c_coef, A0 = operators[key]
            a0 = a0_of_t(t)
            acc[[U1, U2, U3]] -= a0 - a0_prev
            a0_prev = a0
            x_new = x + v * hk + 0.5 * a0 * hk * hk
            v_new = v + a0 * hk
            # continuity offsets for wheels changing road in this step
            for i, (xo, xn) in enumerate(((x, x_new), (x - Dw, x_new - Dw))):
                if on(xo) != on(xn):
                    # the road jumps at the deck end that the wheel crosses
                    nw, nu = self.shape(0.0 if xn < 0.5 * self.L_deck else self.L_deck)
                    w_deck, u_deck = nw @ d, nu @ d
                    sign = 1.0 if on(xo) else -1.0  # leaving: deck -> ground; entering: reverse
                    delta[i] += sign * w_deck   # c = w_road - v + delta kept
                    deltax[i] -= sign * u_deck  # Rx = Kx (u - u_road + deltax) kept
            blocks, fc = self.contact(x_new, x_new - Dw, delta, deltax)
            f = fc - a0 * inertia
            A = A0.copy()
            for idx, blk in blocks:
                A[np.ix_(idx, idx)] += blk
            rhs = f + self.Mb @ (a_coef * d + vel / (beta * hk) + (0.5 / beta - 1) * acc) + \
                self.Cb @ (c_coef * d + (gamma / beta - 1) * vel
                           + hk * (gamma / (2 * beta) - 1) * acc)
            d_new = np.linalg.solve(A, rhs)
            acc_new = a_coef * (d_new - d) - vel / (beta * hk) - (0.5 / beta - 1) * acc
            vel = vel + hk * ((1 - gamma) * acc + gamma * acc_new)
            d, acc = d_new, acc_new
            x, v = x_new, v_new
            record(times[k + 1])
        arr = np.array(rows)
        return {name: arr[:, j] for j, name in enumerate(names)}
