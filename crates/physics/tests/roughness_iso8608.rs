//! ISO 8608 random road profiles (ISO 8608:2016, harmonic superposition as in e.g. Agostinacchio
//! et al. 2014): reproducibility, variance = ∫ Gd(n) dn over the band, periodogram slope −w, and
//! the class table.
use std::f64::consts::PI;

use vbi_physics::roughness::{iso8608_class_gd, Iso8608, ISO8608_N0};
use vbi_physics::RoadProfile;

fn spec(seed: u64) -> Iso8608 {
    Iso8608 {
        gd_n0: iso8608_class_gd('C').unwrap(),
        waviness: 2.0,
        n_min: 0.05,
        n_max: 2.0,
        seed,
        x_start: 0.0,
        x_end: 2000.0,
        dx: 0.1,
    }
}

fn elevations(p: &RoadProfile) -> (Vec<f64>, Vec<f64>) {
    match p {
        RoadProfile::Table { x, r } => (x.clone(), r.clone()),
        other => panic!("expected a table, got {other:?}"),
    }
}

#[test]
fn same_seed_same_profile_other_seed_other_profile() {
    let short = |seed| Iso8608 {
        x_end: 200.0,
        ..spec(seed)
    };
    let a = RoadProfile::iso8608(&short(7)).unwrap();
    let b = RoadProfile::iso8608(&short(7)).unwrap();
    let c = RoadProfile::iso8608(&short(8)).unwrap();
    assert_eq!(a, b);
    let (ra, rc) = (elevations(&a).1, elevations(&c).1);
    let differing = ra
        .iter()
        .zip(&rc)
        .filter(|(x, y)| (*x - *y).abs() > 1e-6)
        .count();
    assert!(
        differing > ra.len() / 2,
        "only {differing} of {} points differ",
        ra.len()
    );
    let (x, _) = elevations(&a);
    assert_eq!((x[0], *x.last().unwrap(), x.len()), (0.0, 200.0, 2001));
}

#[test]
fn variance_is_the_band_integral_of_the_psd() {
    // w = 2: ∫ Gd(n0)(n/n0)^-2 dn = Gd(n0) n0² (1/n_min − 1/n_max).
    let s = spec(42);
    let expected = s.gd_n0 * ISO8608_N0 * ISO8608_N0 * (1.0 / s.n_min - 1.0 / s.n_max);
    for seed in [1, 2, 3] {
        let (_, r) = elevations(&RoadProfile::iso8608(&Iso8608 { seed, ..s.clone() }).unwrap());
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let variance = r.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / r.len() as f64;
        let ratio = variance / expected;
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "seed {seed}: variance {variance:e} vs {expected:e}"
        );
    }
}

/// Least-squares slope of log(periodogram) against log(n) over the band, from a direct DFT at
/// the frequencies k/L: ≈ −w.
fn periodogram_slope(waviness: f64) -> f64 {
    let s = Iso8608 {
        waviness,
        n_min: 0.02,
        n_max: 1.0,
        dx: 0.25,
        x_end: 1000.0,
        ..spec(11)
    };
    let (x, r) = elevations(&RoadProfile::iso8608(&s).unwrap());
    let length = x.last().unwrap() - x[0];
    let (mut points, mut k) = (Vec::new(), 1);
    loop {
        let n = k as f64 / length;
        k += 1;
        if n < 1.5 * s.n_min {
            continue;
        }
        if n > 0.8 * s.n_max {
            break;
        }
        let (re, im) = x.iter().zip(&r).fold((0.0, 0.0), |(re, im), (&xi, &ri)| {
            (
                re + ri * (2.0 * PI * n * xi).cos(),
                im - ri * (2.0 * PI * n * xi).sin(),
            )
        });
        points.push((n.ln(), (re * re + im * im).ln()));
    }
    let m = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / m, sy / m);
    let num: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    num / den
}

#[test]
fn periodogram_slope_is_minus_the_waviness() {
    for w in [2.0, 3.0] {
        let slope = periodogram_slope(w);
        assert!((slope + w).abs() < 0.25, "w = {w}: slope {slope}");
    }
}

#[test]
fn class_table_is_iso8608_geometric_means() {
    let expected = [
        16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6,
    ];
    for (class, gd) in "ABCDEFGH".chars().zip(expected) {
        assert!(
            (iso8608_class_gd(class).unwrap() - gd).abs() < 1e-18,
            "class {class}"
        );
        assert_eq!(
            iso8608_class_gd(class.to_ascii_lowercase()),
            iso8608_class_gd(class)
        );
    }
    assert_eq!(iso8608_class_gd('I'), None);
    assert_eq!(iso8608_class_gd('1'), None);
}

#[test]
fn bad_parameters_are_rejected() {
    let bad = [
        Iso8608 {
            n_max: 0.01,
            ..spec(1)
        },
        Iso8608 {
            n_min: 0.0,
            ..spec(1)
        },
        Iso8608 { dx: 1.0, ..spec(1) },
        Iso8608 {
            x_end: -1.0,
            ..spec(1)
        },
        Iso8608 {
            gd_n0: f64::NAN,
            ..spec(1)
        },
        Iso8608 {
            waviness: 0.0,
            ..spec(1)
        },
    ];
    for s in bad {
        assert!(RoadProfile::iso8608(&s).is_err(), "{s:?} accepted");
    }
}
