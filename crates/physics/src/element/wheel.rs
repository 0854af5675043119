//! The moving wheel element of the paper (section 4.1, Eqs. 23–26).
//!
//! A contact spring k_r between a wheel node and the deck point under it. The deck point's
//! vertical displacement is the Hermite cubic interpolation of the element it lies on, its
//! longitudinal displacement the linear one. With the target element's DOFs `q` and the shape
//! row `N` (Eq. 24's `[T2]`), the deck point moves `N·q`; the element's stiffness is
//! `Tᵀ [k −k; −k k] T` (Eq. 23) and a force F at the wheel reaches the element nodes as `Nᵀ F`
//! (Eq. 25); an irregularity r adds `Nᵀ k r` (Eq. 26).
//!
//! Our θ is dw/dx (counter-clockwise, Z up), so N₂ and N₄ have the opposite sign of the
//! paper's, whose rotation is measured the other way.

/// Hermite cubic shape functions at local coordinate `s` of an element of length `l`, for the
/// element DOFs (w₁, θ₁, w₂, θ₂): `N₁ = 1 − 3ξ² + 2ξ³`, `N₂ = l(ξ − 2ξ² + ξ³)`,
/// `N₃ = 3ξ² − 2ξ³`, `N₄ = l(ξ³ − ξ²)`, ξ = s/l.
pub fn hermite(s: f64, l: f64) -> [f64; 4] {
    let xi = s / l;
    let (xi2, xi3) = (xi * xi, xi * xi * xi);
    [
        1.0 - 3.0 * xi2 + 2.0 * xi3,
        l * (xi - 2.0 * xi2 + xi3),
        3.0 * xi2 - 2.0 * xi3,
        l * (xi3 - xi2),
    ]
}

/// First derivatives dN/ds of the Hermite functions (the deck slope under a wheel).
pub fn hermite_derivative(s: f64, l: f64) -> [f64; 4] {
    let xi = s / l;
    let xi2 = xi * xi;
    [
        (-6.0 * xi + 6.0 * xi2) / l,
        1.0 - 4.0 * xi + 3.0 * xi2,
        (6.0 * xi - 6.0 * xi2) / l,
        3.0 * xi2 - 2.0 * xi,
    ]
}

/// Second derivatives d²N/ds² of the Hermite functions (for the bending moment EI·w'').
pub fn hermite_second_derivative(s: f64, l: f64) -> [f64; 4] {
    let xi = s / l;
    let l2 = l * l;
    [
        (-6.0 + 12.0 * xi) / l2,
        (-4.0 + 6.0 * xi) / l,
        (6.0 - 12.0 * xi) / l2,
        (6.0 * xi - 2.0) / l,
    ]
}

/// Linear shape functions at `s` of an element of length `l` for (u₁, u₂).
pub fn linear(s: f64, l: f64) -> [f64; 2] {
    let xi = s / l;
    [1.0 - xi, xi]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn translational_shape_functions_sum_to_one() {
        for k in 0..=20 {
            let s = 3.0 * k as f64 / 20.0;
            let n = hermite(s, 3.0);
            assert!((n[0] + n[2] - 1.0).abs() < 1e-15);
            let lin = linear(s, 3.0);
            assert!((lin[0] + lin[1] - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn hermite_reproduces_cubics_and_slopes() {
        // w(s) = a + b s + c s² + d s³ is represented exactly.
        let (l, a, b, c, d) = (2.0, 0.3, -0.7, 0.2, 0.05);
        let w = |s: f64| a + b * s + c * s * s + d * s * s * s;
        let dw = |s: f64| b + 2.0 * c * s + 3.0 * d * s * s;
        let q = [w(0.0), dw(0.0), w(l), dw(l)];
        for k in 0..=10 {
            let s = l * k as f64 / 10.0;
            let n = hermite(s, l);
            let interp: f64 = (0..4).map(|i| n[i] * q[i]).sum();
            assert!((interp - w(s)).abs() < 1e-13);
            let n1 = hermite_derivative(s, l);
            let slope: f64 = (0..4).map(|i| n1[i] * q[i]).sum();
            assert!((slope - dw(s)).abs() < 1e-12);
            let n2 = hermite_second_derivative(s, l);
            let curv: f64 = (0..4).map(|i| n2[i] * q[i]).sum();
            assert!((curv - (2.0 * c + 6.0 * d * s)).abs() < 1e-12);
        }
    }
}
