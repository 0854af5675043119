//! The paper's cases as read from `scenarios/*.toml` are the cases of section 5 of the paper
//! (Ju & Lin 2007): the bridge of each example, v0, the a0 schedule and the stop time, checked
//! against the paper's table written out here, and the schedule's closed-form switch and
//! leave times against the averaged motion integrated independently in small steps.
use vbi_physics::config::BridgeConfig;
use vbi_validation::cases::{default_sensors, PaperCase};
use vbi_validation::scenario::{Scenario, Stop};

/// Section 5 of the paper: (case, bridge, v0, a0, speed at which a0 returns to 0).
fn paper_table() -> [(PaperCase, BridgeConfig, f64, f64, f64); 5] {
    let (ex1, ex2) = (
        BridgeConfig::paper_example1(),
        BridgeConfig::paper_example2(),
    );
    [
        (PaperCase::Ex1Case1, ex1.clone(), 30.0, 5.0, 40.0),
        (PaperCase::Ex1Case2, ex1, 30.0, 2.0, 40.0),
        (PaperCase::Ex2Case1, ex2.clone(), 30.0, 5.0, 45.0),
        (PaperCase::Ex2Case2, ex2.clone(), 30.0, 2.0, 45.0),
        (PaperCase::Ex2Case3, ex2, 40.0, -5.0, 30.0),
    ]
}

#[test]
fn scenario_files_give_the_papers_bridges_speeds_and_schedules() {
    for (case, bridge, v0, a0, v_end) in paper_table() {
        let config = case.config();
        assert_eq!(config.bridge, bridge, "{}", case.name());
        assert_eq!(config.vehicles[0].v0, v0, "{}", case.name());
        assert_eq!(config.dt, 1e-3, "{}", case.name());
        let phases = case.phases();
        assert_eq!(phases.len(), 2, "{}", case.name());
        assert_eq!((phases[0].a0, phases[1].a0), (a0, 0.0), "{}", case.name());
        // a0 held until v reaches v_end: t = (v_end − v0)/a0, exact in binary for these values.
        assert_eq!(phases[0].end, (v_end - v0) / a0, "{}", case.name());
        assert_eq!(phases[1].start, phases[0].end);
        assert_eq!(case.acceleration_at(0.0), a0);
        assert_eq!(case.acceleration_at(phases[0].end - 1e-3), a0);
        assert_eq!(case.acceleration_at(phases[0].end), 0.0);
        assert_eq!(case.output_interval(), 1e-3);
    }
}

#[test]
fn sensors_are_the_defaults_for_example2_and_the_files_for_example1() {
    for case in [
        PaperCase::Ex2Case1,
        PaperCase::Ex2Case2,
        PaperCase::Ex2Case3,
    ] {
        assert_eq!(case.sensors(), default_sensors());
    }
    for case in [PaperCase::Ex1Case1, PaperCase::Ex1Case2] {
        assert_eq!(case.sensors(), vec![20.0, 10.0, 30.0, 40.0]);
    }
}

/// The end time is when the rear axle (x − D1 − D2) passes the deck end, plus 0.5 s: found
/// here by stepping the averaged motion (exact for a0 held) in 1 µs steps and locating the
/// crossing by linear interpolation within the step, which is accurate to (1e-6)²·a/v ≈ 1e-13
/// s, far below the 1e-9 s asked.
#[test]
fn end_time_is_when_the_rear_axle_leaves_the_deck_plus_half_a_second() {
    for case in PaperCase::ALL {
        let config = case.config();
        let v = &config.vehicles[0];
        let target = config.bridge.deck_length() + v.length();
        let (mut t, mut x, mut speed) = (0.0_f64, v.x0, v.v0);
        let h = 1e-6;
        let leave = loop {
            let a = case.acceleration_at(t);
            let x_next = x + speed * h + 0.5 * a * h * h;
            if x_next >= target {
                break t + h * (target - x) / (x_next - x);
            }
            (t, x, speed) = (t + h, x_next, speed + a * h);
        };
        let expected = leave + 0.5;
        assert!(
            (case.end_time() - expected).abs() < 1e-9,
            "{}: end time {} vs stepped {expected}",
            case.name(),
            case.end_time()
        );
    }
}

#[test]
fn scenario_errors_name_the_file_and_the_problem() {
    let bad = [
        ("x = 1\n[[segment]]\na0 = 0.0\n", "unknown key `x`"),
        (
            "[[segment]]\na0 = 1.0\nuntil_sped = 3.0\n",
            "unknown segment key",
        ),
        (
            "[parameters]\n\"vehicle.v0\" = \"fast\"\n[[segment]]\na0 = 0.0\n",
            "number",
        ),
        ("[drive_cycle]\nfile = \"c.csv\"\n", "`vbi simulate`"),
        ("name = 3\n[[segment]]\na0 = 0.0\n", "`name`"),
        ("[output]\ninterval = 1e-3\n", "[[segment]]"),
    ];
    for (text, needle) in bad {
        let e = Scenario::parse("broken.toml", text).unwrap_err();
        let message = e.to_string();
        assert!(
            message.starts_with("broken.toml: ") && message.contains(needle),
            "{message:?} should mention {needle:?}"
        );
    }
    let fixed = Scenario::parse("t", "[[segment]]\na0 = 1\n[stop]\ntime = 2.5\n").unwrap();
    assert_eq!(fixed.stop, Stop::Time(2.5));
    assert_eq!(fixed.name, "t");
    assert_eq!(fixed.segments[0].a0, 1.0);
}
