//! The parameter tables of the vehicle kinds: each row reads and writes its own field (a row
//! that wrote its neighbour would pass any test of the defaults alone), names are unique, the
//! defaults pass their own checks, and the two-axle defaults are the contract's (written out
//! here independently of the table).
use vbi_physics::vehicle::{KindParams, RailCarParams, SprungMassParams};
use vbi_physics::{PhysicsError, TwoAxleParams};

fn rows_are_independent<P: KindParams + std::fmt::Debug>() {
    let table = P::table();
    let mut names: Vec<_> = table.iter().map(|r| r.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), table.len(), "{}: duplicate names", P::NAME);
    let defaults = P::defaults();
    defaults
        .check_table(0)
        .unwrap_or_else(|e| panic!("{}: defaults fail their checks: {e}", P::NAME));
    for (i, row) in table.iter().enumerate() {
        let mut p = defaults.clone();
        let marker = 1234.5 + i as f64;
        (row.set)(&mut p, marker);
        for (k, other) in table.iter().enumerate() {
            let expected = if k == i { marker } else { other.default };
            assert_eq!(
                (other.get)(&p),
                expected,
                "{}: setting {} changed {}",
                P::NAME,
                row.name,
                other.name
            );
        }
        assert!(!row.unit.is_empty() && !row.source.is_empty() && !row.description.is_empty());
    }
}

#[test]
fn two_axle_table() {
    rows_are_independent::<TwoAxleParams>();
    let contract = TwoAxleParams {
        m1: 1e3,
        m2: 1e3,
        m3: 18e3,
        inertia: 1e5,
        d1: 7.0,
        d2: 7.0,
        hc: 2.0,
        k1: 8e6,
        k2: 8e6,
        kx1: 8e6,
        kx2: 8e6,
        c1: 2e4,
        c2: 2e4,
        cx1: 2e4,
        cx2: 2e4,
        contact_k1: 3.85e10,
        contact_k2: 3.85e10,
        contact_kx1: 3.85e10,
        contact_kx2: 3.85e10,
    };
    assert_eq!(TwoAxleParams::paper(), contract);
}

#[test]
fn multi_axle_tables() {
    use vbi_physics::vehicle::{ThreeAxleParams, TractorSemitrailerParams};
    // Their rows reach into per-axle arrays (`axles.k[1]`): each must reach its own entry.
    rows_are_independent::<ThreeAxleParams>();
    rows_are_independent::<TractorSemitrailerParams>();
    assert_eq!(ThreeAxleParams::table().len(), 6 + 7 * 3);
    assert_eq!(TractorSemitrailerParams::table().len(), 11 + 7 * 4);
}

#[test]
fn sprung_mass_table() {
    rows_are_independent::<SprungMassParams>();
    let p = SprungMassParams::yang_yau();
    assert_eq!((p.mb, p.mw, p.kv, p.cv), (5750.0, 0.0, 1595e3, 0.0));
}

#[test]
fn rail_car_table() {
    rows_are_independent::<RailCarParams>();
    let p = RailCarParams::ave_s103();
    assert_eq!(
        (p.mc, p.mt, p.mw, p.lc, p.lt),
        (47800.0, 3500.0, 1800.0, 8.6875, 1.25)
    );
    let overlapping = RailCarParams { lc: 1.0, ..p };
    match overlapping.validate(0) {
        Err(PhysicsError::ParamOutOfRange { param, .. }) => {
            assert_eq!(param.to_string(), "vehicle 1 lc")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn table_checks_name_the_parameter() {
    let mut p = TwoAxleParams::paper();
    assert!(p.set("Hc", -1.0));
    match p.validate(2) {
        Err(PhysicsError::ParamOutOfRange { param, .. }) => {
            assert_eq!(param.to_string(), "vehicle 3 Hc")
        }
        other => panic!("{other:?}"),
    }
    assert!(!p.set("no_such", 1.0));
    assert_eq!(TwoAxleParams::paper().get("K2x"), Some(3.85e10));
}

#[test]
fn kinds_by_name_and_parameters_by_name() {
    use vbi_physics::vehicle::MovingForceParams;
    use vbi_physics::VehicleKind;
    for name in VehicleKind::NAMES {
        let kind = VehicleKind::with_defaults(name).unwrap();
        assert_eq!(kind.name(), *name);
        kind.validate(0).unwrap();
        for p in kind.param_names() {
            assert!(kind.param(&p).is_some(), "{name}: {p}");
        }
    }
    assert!(VehicleKind::with_defaults("train").is_none());
    let mut force = VehicleKind::MovingForce(MovingForceParams::default());
    assert!(force.set_param("axles", 3.0));
    assert!(force.set_param("axle[3].d", 5.0));
    assert!(force.set_param("axle[2].d", 2.0));
    assert_eq!(force.param("axle[3].P"), Some(250e3));
    assert_eq!(force.length(), 5.0);
    assert!(!force.set_param("axle[4].P", 1.0));
    assert!(!force.set_param("axles", 2.5));
    assert!(!force.set_param("axle[0].P", 1.0));
    assert_eq!(force.param_names().len(), 2 + 2 * 3);
}

/// The size limits of a moving force and a train are where the dense vehicle matrices still
/// assemble in about a second (docs/vehicles.md): the limit itself is accepted, one more is
/// refused naming the count.
#[test]
fn axle_and_car_limits() {
    use vbi_physics::vehicle::moving_force::MAX_AXLES;
    use vbi_physics::vehicle::train::{TrainParams, MAX_CARS};
    use vbi_physics::vehicle::MovingForceParams;
    use vbi_physics::VehicleKind;
    assert_eq!((MAX_AXLES, MAX_CARS), (500, 50));
    let force = |n: usize| {
        let axles: Vec<(f64, f64)> = (0..n).map(|j| (1e5, 1.5 * j as f64)).collect();
        MovingForceParams::from_axles(&axles)
    };
    force(MAX_AXLES).validate(0).unwrap();
    match force(MAX_AXLES + 1).validate(0) {
        Err(e @ PhysicsError::ParamOutOfRange { .. }) => {
            assert!(e.to_string().contains("<= 500"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    let train = |n: usize| {
        let car = VehicleKind::RailCar(RailCarParams::ave_s103_middle());
        TrainParams::coupled(vec![car; n], &vec![3.0; n - 1])
    };
    train(MAX_CARS).validate(0).unwrap();
    match train(MAX_CARS + 1).validate(0) {
        Err(e @ PhysicsError::ParamOutOfRange { .. }) => {
            assert!(e.to_string().contains("<= 50"), "{e}")
        }
        other => panic!("{other:?}"),
    }
}
