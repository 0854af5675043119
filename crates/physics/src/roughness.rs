//! Road irregularity r(x): the road surface elevation above its nominal line (m, positive up),
//! entering the contact springs as in the paper's Eqs. 13 and 26.
//!
//! Besides tables, [`RoadProfile::iso8608`] generates a random profile of ISO 8608 by harmonic
//! superposition: with the displacement PSD `Gd(n) = Gd(n0)·(n/n0)^(−w)` (n spatial frequency in
//! cycle/m, n0 = 0.1 cycle/m, waviness w = 2 in ISO 8608),
//!
//! ```text
//! r(x) = Σ_k sqrt(2·Gd(n_k)·Δn)·cos(2π·n_k·x + φ_k),   k = 1..N,
//! ```
//!
//! with N equal bands of width Δn = (n_max − n_min)/N over [n_min, n_max], n_k their centres
//! and φ_k independent phases uniform on [0, 2π) from a seeded SplitMix64 generator. Its
//! variance is `Σ Gd(n_k)·Δn ≈ ∫ Gd(n) dn` over the band (for w = 2:
//! `Gd(n0)·n0²·(1/n_min − 1/n_max)`). [`iso8608_class_gd`] gives Gd(n0) of the classes A–H.
use std::f64::consts::PI;

use super::error::{Param, PhysicsError, RoadField};

/// A road profile r(x).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum RoadProfile {
    /// r = 0 everywhere (the default).
    #[default]
    Flat,
    /// A table of (x, r) points with strictly increasing x, interpolated linearly; r = 0
    /// outside the table.
    Table {
        /// Abscissae (m), strictly increasing.
        x: Vec<f64>,
        /// Elevations (m, up).
        r: Vec<f64>,
    },
    /// A half-sine bump `r = height·sin(π·(x − start)/length)` for `start ≤ x ≤ start +
    /// length`, 0 elsewhere (a negative height is a dip). Its slope jumps at both ends.
    HalfSineBump {
        /// Where the bump begins (m).
        start: f64,
        /// Its length along the road (m, > 0).
        length: f64,
        /// Its peak elevation (m, up).
        height: f64,
    },
}

impl RoadProfile {
    /// A table profile, checked: equal lengths, at least two points, finite values, strictly
    /// increasing x.
    pub fn table(x: Vec<f64>, r: Vec<f64>) -> Result<Self, PhysicsError> {
        let bad = |reason: String| Err(PhysicsError::BadProfile { reason });
        if x.len() != r.len() {
            return bad(format!("{} abscissae but {} elevations", x.len(), r.len()));
        }
        if x.len() < 2 {
            return bad(format!("needs at least two points, got {}", x.len()));
        }
        if let Some(i) = (0..x.len()).find(|&i| !x[i].is_finite() || !r[i].is_finite()) {
            return bad(format!(
                "point {} is not finite: ({}, {})",
                i + 1,
                x[i],
                r[i]
            ));
        }
        if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
            return bad(format!(
                "x must increase strictly: x[{}] = {} after {}",
                i + 1,
                x[i],
                x[i - 1]
            ));
        }
        Ok(RoadProfile::Table { x, r })
    }

    /// Parses a two-column text table `x, r` (comma, semicolon, tab or space separated; lines
    /// starting with `#` and blank lines are skipped; one header line of non-numbers is allowed).
    pub fn parse_csv(text: &str) -> Result<Self, PhysicsError> {
        let (mut xs, mut rs) = (Vec::new(), Vec::new());
        let mut header_seen = false;
        for (line_no, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut fields = line
                .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
                .filter(|f| !f.is_empty());
            let (a, b) = match (fields.next(), fields.next()) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(PhysicsError::BadProfile {
                        reason: format!("line {}: expected two columns x, r", line_no + 1),
                    })
                }
            };
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(r)) => {
                    xs.push(x);
                    rs.push(r);
                }
                _ if !header_seen && xs.is_empty() => header_seen = true,
                _ => {
                    return Err(PhysicsError::BadProfile {
                        reason: format!("line {}: '{}' is not two numbers", line_no + 1, line),
                    })
                }
            }
        }
        Self::table(xs, rs)
    }

    /// The elevation r(x) (m, up).
    pub fn elevation(&self, at: f64) -> f64 {
        match self {
            RoadProfile::Flat => 0.0,
            RoadProfile::Table { x, r } => {
                let n = x.len();
                if at < x[0] || at > x[n - 1] {
                    return 0.0;
                }
                // First index with x > at, so that x[i-1] <= at < x[i].
                let i = x.partition_point(|&xi| xi <= at).clamp(1, n - 1);
                let t = (at - x[i - 1]) / (x[i] - x[i - 1]);
                r[i - 1] + t * (r[i] - r[i - 1])
            }
            RoadProfile::HalfSineBump {
                start,
                length,
                height,
            } => {
                let s = (at - start) / length;
                if (0.0..=1.0).contains(&s) {
                    height * (PI * s).sin()
                } else {
                    0.0
                }
            }
        }
    }
}

/// The reference spatial frequency n0 of ISO 8608 (cycle/m).
pub const ISO8608_N0: f64 = 0.1;

/// Number of harmonics of an ISO 8608 profile.
pub const ISO8608_HARMONICS: usize = 1000;

/// An ISO 8608 random road profile: PSD, band, seed and the sampled stretch of road.
#[derive(Debug, Clone, PartialEq)]
pub struct Iso8608 {
    /// Displacement PSD Gd(n0) at n0 = 0.1 cycle/m (m³); see [`iso8608_class_gd`].
    pub gd_n0: f64,
    /// Waviness w, the PSD's slope exponent (ISO 8608: 2; allowed 0.5..=4).
    pub waviness: f64,
    /// Lowest spatial frequency of the band (cycle/m, > 0).
    pub n_min: f64,
    /// Highest spatial frequency of the band (cycle/m, > n_min).
    pub n_max: f64,
    /// Seed of the phases: the same seed gives the same profile.
    pub seed: u64,
    /// First abscissa of the table (m).
    pub x_start: f64,
    /// Last abscissa of the table (m, > x_start).
    pub x_end: f64,
    /// Sampling step of the table (m, > 0, at most a quarter of the shortest wavelength 1/n_max).
    pub dx: f64,
}

/// Gd(n0) (m³) at n0 = 0.1 cycle/m of the ISO 8608 road classes `A`..`H` (case-insensitive):
/// the geometric mean of each class, 16e-6 m³ for A and four times more per class
/// (A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6, F 16384e-6, G 65536e-6, H 262144e-6).
/// `None` for other letters.
pub fn iso8608_class_gd(class: char) -> Option<f64> {
    let index = "ABCDEFGH".find(class.to_ascii_uppercase())?;
    Some(16e-6 * 4f64.powi(index as i32))
}

impl Iso8608 {
    /// Checks the parameters (errors name them by [`RoadField`]).
    pub fn validate(&self) -> Result<(), PhysicsError> {
        let check = |field: RoadField, value: f64, ok: bool, allowed: &'static str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(PhysicsError::ParamOutOfRange {
                    param: Param::Road(field),
                    value,
                    allowed,
                })
            }
        };
        check(
            RoadField::GdN0,
            self.gd_n0,
            self.gd_n0 >= 0.0 && self.gd_n0 <= 1.0,
            ">= 0 and <= 1 m^3",
        )?;
        check(
            RoadField::Waviness,
            self.waviness,
            (0.5..=4.0).contains(&self.waviness),
            ">= 0.5 and <= 4",
        )?;
        check(
            RoadField::NMin,
            self.n_min,
            (1e-3..=100.0).contains(&self.n_min),
            ">= 0.001 and <= 100 cycle/m",
        )?;
        check(
            RoadField::NMax,
            self.n_max,
            self.n_max > self.n_min && self.n_max <= 100.0,
            "> nMin and <= 100 cycle/m",
        )?;
        check(
            RoadField::XStart,
            self.x_start,
            self.x_start.abs() < 1e9,
            "finite, |xStart| < 1e9",
        )?;
        check(
            RoadField::XEnd,
            self.x_end,
            self.x_end > self.x_start && self.x_end < 1e9,
            "> xStart and < 1e9",
        )?;
        let max_dx = 0.25 / self.n_max;
        check(
            RoadField::Dx,
            self.dx,
            self.dx > 0.0 && self.dx <= max_dx,
            "> 0 and <= 1/(4 nMax)",
        )?;
        let points = (self.x_end - self.x_start) / self.dx;
        check(
            RoadField::Dx,
            self.dx,
            points <= 1e7,
            "at most 1e7 table points over [xStart, xEnd]",
        )
    }

    /// The harmonics (n_k, amplitude sqrt(2·Gd(n_k)·Δn), phase φ_k) of the profile.
    pub fn harmonics(&self) -> Vec<(f64, f64, f64)> {
        let dn = (self.n_max - self.n_min) / ISO8608_HARMONICS as f64;
        let mut phases = SplitMix64::new(self.seed);
        (0..ISO8608_HARMONICS)
            .map(|k| {
                let n = self.n_min + (k as f64 + 0.5) * dn;
                let gd = self.gd_n0 * (n / ISO8608_N0).powf(-self.waviness);
                (n, (2.0 * gd * dn).sqrt(), 2.0 * PI * phases.next_unit())
            })
            .collect()
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fast, reproducible 64-bit generator.
#[derive(Debug, Clone)]
struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1) with 53 random bits.
    fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

impl RoadProfile {
    /// An ISO 8608 random profile (see the module doc), sampled every `dx` from `x_start` to
    /// `x_end` into a [`RoadProfile::Table`] (r = 0 outside it).
    pub fn iso8608(spec: &Iso8608) -> Result<RoadProfile, PhysicsError> {
        spec.validate()?;
        let harmonics = spec.harmonics();
        let count = ((spec.x_end - spec.x_start) / spec.dx).ceil() as usize + 1;
        let x: Vec<f64> = (0..count)
            .map(|i| (spec.x_start + i as f64 * spec.dx).min(spec.x_end))
            .collect();
        let r = synthesize(&harmonics, &x, spec.x_start, spec.dx);
        RoadProfile::table(x, r)
    }
}

/// Samples between exact re-evaluations of a harmonic's phase in [`synthesize`].
const RESYNC: usize = 256;
/// Harmonics advanced side by side in [`synthesize`].
const LANES: usize = 8;
/// (n, amplitude, phase) of [`LANES`] harmonics.
type Lanes = [(f64, f64, f64); LANES];
/// (sin, cos) of the phase step 2 pi n dx of each of [`LANES`] harmonics.
type Rotations = [(f64, f64); LANES];

/// `r(x_i) = sum_k amp_k cos(2 pi n_k x_i + phase_k)` on the grid `x_i = x_start + i dx` (the
/// last sample may be clamped short of the grid: it is summed directly).
///
/// One harmonic at a time, advancing its phase by a rotation (cos, sin of `2 pi n dx`) from
/// sample to sample instead of calling `cos` per sample and harmonic: the same sum at a
/// fraction of the cost (the 1000 harmonics x 1e6 samples of a 12 km deck were 1e9 `cos`
/// calls). The rotation's round-off grows by about 1 ulp per sample, so the phase is
/// re-evaluated exactly every [`RESYNC`] samples: the difference to the direct sum is 1.3e-13
/// of the amplitude sum on a 1.26 km road, the size of the direct sum's own rounding (its
/// phases 2 pi n x reach 8e4 rad, whose ulp is 1.5e-11 rad; unit test
/// `synthesis_equals_the_direct_sum`).
fn synthesize(harmonics: &[(f64, f64, f64)], x: &[f64], x_start: f64, dx: f64) -> Vec<f64> {
    let mut r = vec![0.0; x.len()];
    let Some(last) = x.len().checked_sub(1) else {
        return r;
    };
    let on_grid = if x[last] == x_start + last as f64 * dx {
        x.len()
    } else {
        last
    };
    // LANES harmonics side by side: independent rotations the CPU runs in parallel (one
    // harmonic alone is a chain of dependent multiplications). Padding harmonics have amp 0.
    // Blocks of samples outside, harmonics inside: a block of r stays in the L1 cache.
    let groups: Vec<(Lanes, Rotations)> = harmonics
        .chunks(LANES)
        .map(|group| {
            let mut lanes = [(0.0, 0.0, 0.0); LANES];
            lanes[..group.len()].copy_from_slice(group);
            let rot = lanes.map(|(n, _, _)| (2.0 * PI * n * dx).sin_cos());
            (lanes, rot)
        })
        .collect();
    for (b, block) in r[..on_grid].chunks_mut(RESYNC).enumerate() {
        let x0 = x_start + (b * RESYNC) as f64 * dx;
        for (lanes, rot) in &groups {
            let (mut s, mut c) = ([0.0; LANES], [0.0; LANES]);
            for (k, &(n, _, phase)) in lanes.iter().enumerate() {
                (s[k], c[k]) = (2.0 * PI * n * x0 + phase).sin_cos();
            }
            for ri in block.iter_mut() {
                let mut sum = 0.0;
                for k in 0..LANES {
                    sum += lanes[k].1 * c[k];
                    let (sin_w, cos_w) = rot[k];
                    (c[k], s[k]) = (c[k] * cos_w - s[k] * sin_w, s[k] * cos_w + c[k] * sin_w);
                }
                *ri += sum;
            }
        }
    }
    if on_grid == last {
        r[last] = harmonics
            .iter()
            .map(|&(n, amp, phase)| amp * (2.0 * PI * n * x[last] + phase).cos())
            .sum();
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthesis_equals_the_direct_sum() {
        let spec = Iso8608 {
            gd_n0: 64e-6,
            waviness: 2.0,
            n_min: 0.011,
            n_max: 10.0,
            seed: 3,
            x_start: -24.0,
            x_end: 1234.5678, // not on the grid: the last sample is clamped
            dx: 1.0 / 80.0,
        };
        let RoadProfile::Table { x, r } = RoadProfile::iso8608(&spec).unwrap() else {
            panic!("a table")
        };
        let harmonics = spec.harmonics();
        let scale: f64 = harmonics.iter().map(|h| h.1).sum();
        let worst = x
            .iter()
            .zip(&r)
            .map(|(&xi, &ri)| {
                let direct: f64 = harmonics
                    .iter()
                    .map(|&(n, amp, phase)| amp * (2.0 * PI * n * xi + phase).cos())
                    .sum();
                (ri - direct).abs()
            })
            .fold(0.0, f64::max);
        // Measured 1.3e-13 (see `synthesize`); 1e-12 leaves room for other libm roundings.
        assert!(
            worst < 1e-12 * scale,
            "{worst:e} vs amplitude sum {scale:e}"
        );
        assert_eq!(*x.last().unwrap(), 1234.5678);
    }

    #[test]
    fn table_interpolates_linearly_and_is_zero_outside() {
        let p = RoadProfile::parse_csv("# x r\nx,r\n0, 0\n1, 0.01\n3, -0.01\n").unwrap();
        assert_eq!(p.elevation(-1.0), 0.0);
        assert!((p.elevation(0.5) - 0.005).abs() < 1e-15);
        assert!((p.elevation(2.0) - 0.0).abs() < 1e-15);
        assert!((p.elevation(3.0) + 0.01).abs() < 1e-15);
        assert_eq!(p.elevation(3.5), 0.0);
    }

    #[test]
    fn malformed_tables_are_rejected() {
        assert!(RoadProfile::parse_csv("0,0\n0,1\n").is_err());
        assert!(RoadProfile::parse_csv("0,0\n").is_err());
        assert!(RoadProfile::parse_csv("0,0\n1,abc\n").is_err());
        assert!(RoadProfile::table(vec![0.0, f64::NAN], vec![0.0, 0.0]).is_err());
    }
}
