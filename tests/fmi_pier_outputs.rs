//! The pier outputs through the C API when the bridge has fewer than three spans: the outputs
//! of piers that do not exist (pier[k] with k > nSpans + 1) read 0 at every communication
//! point, and those that exist carry the statics of the frame.
//!
//! The statics: a vehicle parked (v0 = 0) symmetrically on the deck, the bridge damped
//! (ζ = 5 %) and run for 20 s so that its response has decayed to its static state (any
//! remainder would show against the tolerance below). The axle loads are then
//! (m_i + m3·D_j/D)·g, and slope-deflection with inextensible members gives the base shear
//! 6EI·θ/h² and the base moment 2EI·θ/h of an end pier, θ the rotation of its top.
//!
//! The tolerance is the effect slope-deflection neglects: the deck's axial shortening pulls
//! the pier tops inward, which changes the pier forces by about 6·I·L/(h³·A) relative (the
//! pier's sway stiffness 12EI/h³ against the half deck's axial EA/(L/2)): 3.6e-2 for 10 m
//! piers, 1.1e-2 for 15 m piers with the paper's sections; the tolerance is twice that. (With
//! axially rigid sections, A = 1e4 m², the closed form would be exact, but the subspace
//! iteration of the Rayleigh damping does not converge in 500 iterations for them.)
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;

/// Parks the paper's vehicle (v0 = 0) with its body centre at `centre` (m); returns the two
/// axles' (position, static load) from the FMU's own vehicle parameters.
fn park_vehicle(f: &Fmu, centre: f64) -> [(f64, f64); 2] {
    let (m1, m2, m3) = (
        f.real("vehicle.m1"),
        f.real("vehicle.m2"),
        f.real("vehicle.m3"),
    );
    let (d1, d2, g) = (f.real("vehicle.D1"), f.real("vehicle.D2"), f.real("g"));
    f.ok(f.set_real("vehicle.v0", 0.0));
    f.ok(f.set_real("vehicle.x0", centre + d1));
    let d = d1 + d2;
    [
        (centre + d1, (m1 + m3 * d2 / d) * g),
        (centre - d2, (m2 + m3 * d1 / d) * g),
    ]
}

/// A damped frame of `spans` spans on piers of height `h`, the paper's sections, with the vehicle
/// parked at `centre`, run for 20 s; returns the instance, the axles, and the largest
/// |pier[k].V| and |pier[k].M| seen for each missing pier k over the run.
fn settled(spans: i32, h: f64, centre: f64) -> (Fmu, [(f64, f64); 2], Vec<f64>) {
    let f = Fmu::in_init("piers");
    f.ok(f.set_integer("bridge.nSpans", spans));
    f.ok(f.set_real("bridge.pierHeight", h));
    f.ok(f.set_real("bridge.dampingRatio", 0.05));
    // The default sensors (up to x = 120 m) must lie on the shorter deck.
    for k in 1..=4 {
        f.ok(f.set_real(&format!("sensor[{k}].x"), 10.0 * k as f64));
    }
    let axles = park_vehicle(&f, centre);
    f.ok(f.exit_init());
    let missing: Vec<usize> = (spans as usize + 2..=4).collect();
    let mut seen = vec![0.0_f64; missing.len()];
    let h_step = 0.01;
    for i in 0..2000 {
        f.ok(f.step(i as f64 * h_step, h_step));
        for (s, k) in seen.iter_mut().zip(&missing) {
            let (v, m) = (
                f.real(&format!("pier[{k}].V")),
                f.real(&format!("pier[{k}].M")),
            );
            *s = s.max(v.abs()).max(m.abs());
        }
    }
    (f, axles, seen)
}

fn ei(f: &Fmu, prefix: &str) -> f64 {
    f.real(&format!("{prefix}.E")) * f.real(&format!("{prefix}.I"))
}

/// Twice the relative effect of the deck's axial shortening on the pier forces (module doc).
fn tolerance(f: &Fmu, h: f64) -> f64 {
    let (i, a, l) = (
        f.real("pier.I"),
        f.real("bridge.A"),
        f.real("bridge.spanLength"),
    );
    2.0 * 6.0 * i * l / (h.powi(3) * a)
}

fn assert_close(what: &str, value: f64, exact: f64, tolerance: f64) {
    assert!(
        (value - exact).abs() < tolerance * exact.abs(),
        "{what} = {value:e}, slope-deflection {exact:e} (tolerance {tolerance:.1e})"
    );
}

/// One span (the paper's example 1 bridge, 10 m piers), axles symmetric about midspan:
/// the fixed-end moment of the beam at its ends is F = Σ P·a·b²/L² = P·a·b/L for the pair,
/// joint equilibrium gives θ = F/(2EI/L + 4EI/h) (the far joint rotates by −θ).
#[test]
fn one_span_missing_piers_read_zero_and_end_piers_match_statics() {
    let (span, h) = (40.0, 10.0);
    let (f, axles, missing) = settled(1, h, span / 2.0);
    assert_eq!(
        missing,
        vec![0.0, 0.0],
        "pier[3], pier[4] of a one-span bridge"
    );
    let (eib, eip) = (ei(&f, "bridge"), ei(&f, "pier"));
    let tol = tolerance(&f, h);
    let (a, p) = (axles[1].0, axles[1].1);
    assert_eq!(axles[0].1, p, "the paper's vehicle loads both axles alike");
    let fixed_end = p * a * (span - a) / span;
    let theta = fixed_end / (2.0 * eib / span + 4.0 * eip / h);
    let (shear, moment) = (6.0 * eip * theta / (h * h), 2.0 * eip * theta / h);
    let (v1, v2) = (f.real("pier[1].V"), f.real("pier[2].V"));
    let (m1, m2) = (f.real("pier[1].M"), f.real("pier[2].M"));
    // Under gravity a portal's feet are pushed outward; the foundations push inward.
    assert_close("pier[1].V", v1, shear, tol);
    assert_close("pier[2].V", v2, -shear, tol);
    assert_close("|pier[1].M|", m1.abs(), moment, tol);
    assert_close("pier[2].M", m2, -m1, tol);
}

/// Two spans (15 m piers), the vehicle centred over the middle pier, one axle on each span
/// at b = D/2 from it: by symmetry the middle joint does not rotate and the middle pier
/// carries no shear or moment; for the end pier the fixed-end moment is P·a·b²/L² and
/// θ = P·a·b²/L² / (4EI/L + 4EI/h).
#[test]
fn two_spans_missing_pier_reads_zero_and_piers_match_statics() {
    let (span, h) = (40.0, 15.0);
    let (f, axles, missing) = settled(2, h, span);
    assert_eq!(missing, vec![0.0], "pier[4] of a two-span bridge");
    let (eib, eip) = (ei(&f, "bridge"), ei(&f, "pier"));
    let tol = tolerance(&f, h);
    let (a, p) = (axles[1].0, axles[1].1);
    let b = span - a;
    let theta = p * a * b * b / (span * span) / (4.0 * eib / span + 4.0 * eip / h);
    let (shear, moment) = (6.0 * eip * theta / (h * h), 2.0 * eip * theta / h);
    let (v1, v3) = (f.real("pier[1].V"), f.real("pier[3].V"));
    let (m1, m3) = (f.real("pier[1].M"), f.real("pier[3].M"));
    assert_close("pier[1].V", v1, shear, tol);
    assert_close("pier[3].V", v3, -shear, tol);
    assert_close("|pier[1].M|", m1.abs(), moment, tol);
    assert_close("pier[3].M", m3, -m1, tol);
    for name in ["pier[2].V", "pier[2].M"] {
        let x = f.real(name);
        let scale = if name.ends_with('V') { shear } else { moment };
        // Symmetry makes these zero up to the rounding of the solves.
        assert!(x.abs() < 1e-9 * scale, "{name} = {x:e} (symmetry: 0)");
    }
}
