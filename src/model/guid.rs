//! The GUID: a 128-bit FNV-1a hash of the variable table (names, types, causalities,
//! variabilities, initials, starts, units) and the unit definitions, formatted
//! `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`. It changes whenever the table changes, so a
//! modelDescription from another build is rejected at instantiation. (FMI 2.0 calls it
//! `guid`; FMI 3.0 would write the same text as `instantiationToken`.)
use super::layout::{default_layout, Layout};
use super::units::UNITS;
use super::variables::Start;
use std::fmt::Write;

const FNV128_OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
const FNV128_PRIME: u128 = 0x0000000001000000000000000000013b;

/// FNV-1a, 128 bits.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV128_OFFSET, |h, b| {
        (h ^ u128::from(*b)).wrapping_mul(FNV128_PRIME)
    })
}

/// The canonical text the default FMU's GUID hashes.
pub fn table_fingerprint() -> String {
    fingerprint_of(default_layout())
}

/// The canonical text the GUID of `layout` hashes: one line per variable and per unit.
pub fn fingerprint_of(layout: &Layout) -> String {
    let mut s = String::new();
    for (vr, p) in layout.rows.iter().enumerate() {
        let start = match p.start {
            Start::Real(x) => format!("{:e}", x),
            Start::Integer(i) => i.to_string(),
            Start::Boolean(b) => b.to_string(),
            Start::String(t) => format!("{t:?}"),
            Start::None => "-".to_string(),
        };
        let _ = writeln!(
            s,
            "{}|{}|{}|{}|{}|{}|{}|{}|{}",
            vr,
            p.name,
            p.ty.name(),
            p.causality.name(),
            p.variability.name(),
            p.initial.map_or("-", |i| i.name()),
            start,
            p.unit.unwrap_or("-"),
            p.feedthrough
        );
    }
    for u in UNITS {
        let _ = writeln!(s, "unit|{}|{}|{}|{}|{}", u.name, u.kg, u.m, u.s, u.rad);
    }
    s
}

/// The GUID of the default FMU, `{8-4-4-4-12}` lower-case hex.
pub fn guid() -> String {
    guid_of(default_layout())
}

/// The GUID of the FMU of `layout`.
pub fn guid_of(layout: &Layout) -> String {
    let h = fnv1a_128(fingerprint_of(layout).as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_reference_values() {
        // Reference values of FNV-1a 128 (draft-eastlake-fnv test vectors).
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn builds_have_their_own_guids() {
        use super::super::build::Build;
        use super::super::layout::shared;
        let one = guid_of(&shared(Build::with_slots(1, 4, 4)).unwrap());
        let two = guid_of(&shared(Build::with_slots(2, 4, 4)).unwrap());
        assert!(one != two && one != guid() && two != guid());
    }

    #[test]
    fn guid_format() {
        let g = guid();
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let parts: Vec<_> = g[1..37].split('-').map(str::len).collect();
        assert_eq!(parts, [8, 4, 4, 4, 12]);
    }
}
