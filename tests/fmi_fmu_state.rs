//! FMU states: get/set and serialize/deserialize continue a run bit-identically; corrupt,
//! truncated and foreign bytes are rejected with a reason.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

const H: f64 = 2e-3;

fn run(f: &Fmu, from: usize, n: usize) -> Vec<Vec<u64>> {
    (from..from + n)
        .map(|k| {
            f.ok(f.set_real("a0", if k < 40 { -3.0 } else { 1.0 }));
            f.ok(f.step(k as f64 * H, H));
            f.output_bits()
        })
        .collect()
}

#[test]
fn get_set_and_serialize_continue_bit_identically() {
    let f = Fmu::ready("orig");
    run(&f, 0, 30);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    assert!(!s.is_null());
    let bytes = f.serialize(s);
    let reference = run(&f, 30, 30);

    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    assert_eq!(
        run(&f, 30, 30),
        reference,
        "SetFMUstate must continue identically"
    );

    // A fresh instance, never initialized, continues from the deserialized state.
    let g = Fmu::new("copy");
    let mut t: fmi2FMUstate = std::ptr::null_mut();
    g.ok(unsafe { fmi2DeSerializeFMUstate(g.c, bytes.as_ptr().cast(), bytes.len(), &mut t) });
    g.ok(unsafe { fmi2SetFMUstate(g.c, t) });
    assert_eq!(
        run(&g, 30, 30),
        reference,
        "deserialized state must continue identically"
    );

    // Re-getting into an existing state overwrites it in place.
    let before = t;
    g.ok(unsafe { fmi2GetFMUstate(g.c, &mut t) });
    assert_eq!(t, before);
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut t) });
    assert!(t.is_null());
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) }); // NULL: nothing to do
}

#[test]
fn state_taken_in_error_can_be_left_by_restoring_an_earlier_one() {
    let f = Fmu::ready("recover");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    assert_eq!(f.step(1.0, H), fmi2Status::fmi2Error);
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    f.ok(f.step(0.0, H));
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
}

#[test]
fn corrupt_truncated_and_foreign_bytes_are_rejected() {
    let f = Fmu::ready("src");
    run(&f, 0, 5);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    let bytes = f.serialize(s);
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });

    let mut flipped = bytes.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 1;
    let mut foreign = bytes.clone();
    foreign[0] = b'X';
    let cases: [(&[u8], &str); 4] = [
        (&flipped, "checksum"),
        (&bytes[..bytes.len() - 3], "truncated"),
        (&bytes[..10], "header"),
        (&foreign, "magic"),
    ];
    for (data, reason) in cases {
        let g = Fmu::new("dst");
        let mut t: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            unsafe { fmi2DeSerializeFMUstate(g.c, data.as_ptr().cast(), data.len(), &mut t) },
            fmi2Status::fmi2Error
        );
        assert!(t.is_null());
        assert!(
            g.last_error().contains(reason),
            "{reason}: {}",
            g.last_error()
        );
    }
    let g = Fmu::new("small");
    let mut t: fmi2FMUstate = std::ptr::null_mut();
    g.ok(unsafe { fmi2GetFMUstate(g.c, &mut t) });
    let mut small = vec![0u8; 4];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(g.c, t, small.as_mut_ptr().cast(), 4) },
        fmi2Status::fmi2Error
    );
    assert!(g.last_error().contains("smaller"), "{}", g.last_error());
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut t) });
}
