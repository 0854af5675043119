"""The paper's five validation cases (Ju & Lin 2007, section 5; model contract "The paper's
validation cases"), each run through fmpy.simulate_fmu with a0 as an input table, checked
against facts that do not come from the FMU:

- the prescribed averaged motion: x(t), v(t) in closed form (vbi.cases, from the scenario files);
- statics: the axle loads of the vehicle at rest, (m1 + m3 D2/D) g and (m2 + m3 D1/D) g;
- Newton's second law for the whole vehicle along X over a 20 ms window late in the
  acceleration phase, in the discrete form Newmark's scheme satisfies exactly, and, averaged over
  the last second of the acceleration phase, R1x + R2x = -(m1 + m2 + m3) a0 (contract,
  "Braking and acceleration");
- the deck's midspan sags (w < 0) while both axles are on that span, by less than the static
  deflection of a simply supported span under the same two axle loads times a dynamic factor.
"""
from __future__ import annotations

import numpy as np
import pytest

from vbi import cases as vbi_cases

CASES = sorted(vbi_cases.CASES)
WINDOW = 0.020  # s, the averaging window for contact forces (they alias at 1 ms sampling)


def at(result, t: float) -> int:
    """Index of the sample nearest to t."""
    return int(np.argmin(np.abs(result["time"] - t)))


@pytest.mark.parametrize("name", CASES)
def test_run_ends_at_case_end(run_case, name):
    case = vbi_cases.CASES[name]
    r = run_case(name)
    assert r["time"][0] == 0.0
    assert r["time"][-1] == pytest.approx(case.t_end, abs=1e-9)
    assert np.all(np.isfinite(r.view((np.float64, len(r.dtype.names)))))


@pytest.mark.parametrize("name", CASES)
def test_final_speed_is_closed_form(run_case, name):
    """v(t_end): the target speed where the acceleration phase ended before t_end (ex1 case 1,
    ex2 cases 1 and 3), v0 + a0 t_end where the case ends first (ex1 case 2, ex2 case 2)."""
    case = vbi_cases.CASES[name]
    r = run_case(name)
    expected = float(case.v(case.t_end))
    if case.t_accel_end < case.t_end:
        assert expected == case.v_target
    assert abs(r["vehicle.v"][-1] - expected) <= 1e-9


@pytest.mark.parametrize("name", CASES)
def test_position_and_speed_follow_closed_form(run_case, name):
    case = vbi_cases.CASES[name]
    r = run_case(name)
    t = r["time"]
    np.testing.assert_allclose(r["vehicle.x"], case.x(t), rtol=0, atol=1e-8)
    np.testing.assert_allclose(r["vehicle.v"], case.v(t), rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", CASES)
def test_static_axle_loads_at_start(run_case, name):
    case = vbi_cases.CASES[name]
    r = run_case(name)
    r1, r2 = case.static_axle_loads()
    assert r1 == pytest.approx(98100.0, rel=1e-12)  # (1e3 + 18e3 * 7/14) * 9.81
    assert r["contact.R1"][0] == pytest.approx(r1, rel=1e-6)
    assert r["contact.R2"][0] == pytest.approx(r2, rel=1e-6)
    # measured from the static state: no displacement at t = 0
    for name_ in ("vehicle.v3", "vehicle.phi", "vehicle.u3", "contact.R1x", "contact.R2x"):
        assert abs(r[name_][0]) < 1e-9, name_


def _window(case, length: float) -> tuple[float, float]:
    """A window of `length` s ending 10 ms before the acceleration phase (or the run) ends."""
    t_stop = min(case.t_accel_end, case.t_end)
    return t_stop - 0.010 - length, t_stop - 0.010


def _half_step_momentum(r, case, n: int) -> float:
    """P_{n+1/2} = sum_k m_k (u_k[n+1] - u_k[n]) / h: the vehicle's relative momentum along X at
    the middle of step n (N s). With Newmark gamma = 1/2, beta = 1/4 the difference quotient of
    the displacements is exactly the mean of the step's end velocities."""
    h = r["time"][n + 1] - r["time"][n]
    return sum(case.param(mass) * (r[dof][n + 1] - r[dof][n]) / h
               for dof, mass in (("vehicle.u1", "vehicle.m1"), ("vehicle.u2", "vehicle.m2"),
                                 ("vehicle.u3", "vehicle.m3")))


@pytest.mark.parametrize("name", CASES)
def test_longitudinal_momentum_balance_over_20ms(run_case, name):
    """Newton's second law for the whole vehicle along X over a 20 ms window [t_i, t_j] late in
    the acceleration phase, in the discrete form that Newmark's average-acceleration scheme
    satisfies exactly (v_{n+1} = v_n + h (a_n + a_{n+1}) / 2, M a_n = F_n):

        P_{j+1/2} - P_{i-1/2} = h [sum_{n=i..j} F_n + (F_{i-1} - F_i + F_{j+1} - F_j) / 4],

    with F_n = -(R1x + R2x)_n - (m1 + m2 + m3) a0, the road's force on the vehicle plus the
    inertia force of the averaged motion (suspension forces are internal). Holds to round-off
    whatever the suspension transient or the bridge sway, so it checks the signs and sizes of
    R1x, R2x, u1, u2, u3 and the -m a0 loading against each other (default solver.dt = 1 ms =
    the output interval)."""
    case = vbi_cases.CASES[name]
    r = run_case(name)
    t1, t2 = _window(case, WINDOW)
    i, j = at(r, t1), at(r, t2)
    h = r["time"][i + 1] - r["time"][i]
    force = -(r["contact.R1x"] + r["contact.R2x"]) - case.total_mass * case.a0
    lhs = _half_step_momentum(r, case, j) - _half_step_momentum(r, case, i - 1)
    rhs = h * (force[i:j + 1].sum() + (force[i - 1] - force[i] + force[j + 1] - force[j]) / 4)
    impulse_scale = case.total_mass * abs(case.a0) * (r["time"][j] - r["time"][i])
    assert abs(lhs - rhs) <= 1e-6 * impulse_scale, (
        f"momentum change {lhs:.6g} N s vs impulse {rhs:.6g} N s (M a0 T = {impulse_scale:.6g})")


STEADY_WINDOW = 1.0  # s


@pytest.mark.parametrize("name", CASES)
def test_longitudinal_force_sum_in_steady_acceleration(run_case, name):
    """R1x + R2x = -(m1 + m2 + m3) a0 on average (contract, "Braking and acceleration"), within
    2 %, over the last second of the acceleration phase. A 20 ms window is too short for this:
    the a0 step at t = 0 rings the vehicle's surge-pitch mode (4.5 Hz, damping ratio 3.6 % with
    the default suspension, so still 5-13 % of M a0 two to three seconds later) and the
    undamped bridge sway; over 1 s both average out (independent reference: within 1.3 %)."""
    case = vbi_cases.CASES[name]
    r = run_case(name)
    t1, t2 = _window(case, STEADY_WINDOW)
    i, j = at(r, t1), at(r, t2)
    force = r["contact.R1x"][i:j + 1] + r["contact.R2x"][i:j + 1]
    assert float(np.mean(force)) == pytest.approx(-case.total_mass * case.a0, rel=0.02)


def _simply_supported_midspan_static(span: float, ei: float, loads) -> float:
    """Largest midspan deflection (m, downward positive) of a simply supported span of length
    `span` under two point loads a wheel base apart, over all positions with both on the span:
    w_mid = P a (3 L^2 - 4 a^2) / (48 EI) for a load at a <= L/2 from the nearer support."""
    (p1, p2), d = loads
    best = 0.0
    for xf in np.linspace(d, span, 2001):
        w = 0.0
        for p, xp in ((p1, xf), (p2, xf - d)):
            a = min(xp, span - xp)
            w += p * a * (3 * span**2 - 4 * a**2) / (48 * ei)
        best = max(best, w)
    return best


# Bound on the dynamic amplification of the moving axle loads: speed parameter
# v / (2 f1 L) < 0.5 here, where a moving force's amplification stays below 1.5 (Fryba).
DYNAMIC_FACTOR = 1.5


@pytest.mark.parametrize("name", CASES)
def test_midspan_sags_while_vehicle_on_span(run_case, name):
    case = vbi_cases.CASES[name]
    r = run_case(name)
    t = r["time"]
    x_front = r["vehicle.x"]
    x_rear = x_front - case.wheel_base
    example = name.split("_")[0]
    span = case.param("bridge.spanLength")
    w_ss = _simply_supported_midspan_static(
        span, 2e11 * 0.03, (case.static_axle_loads(), case.wheel_base))
    for sensor, x_start, x_end in vbi_cases.MIDSPAN_SENSORS[example]:
        on_span = (x_rear >= x_start) & (x_front <= x_end)
        assert on_span.sum() > 100, f"{sensor}: vehicle on the span for too few samples"
        w = r[f"{sensor}.w"][on_span]
        assert np.all(w < 0.0), (
            f"{sensor}.w not negative at t = {t[on_span][w >= 0][:5]} while both axles on the span")
        assert -w.min() < DYNAMIC_FACTOR * w_ss, (
            f"{sensor}: sag {-w.min():.4f} m exceeds {DYNAMIC_FACTOR} x simply supported "
            f"static {w_ss:.4f} m")
        assert -w.min() > 0.1 * w_ss, f"{sensor}: sag {-w.min():.2e} m implausibly small"
