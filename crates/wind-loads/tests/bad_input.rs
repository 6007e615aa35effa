//! Bad input gives clear errors (issue 6): negative or zero wind speeds,
//! wind outside cut-in / cut-out, malformed CSV files with line numbers.

use wind_loads::{
    AeroTorque, ConstantWind, OutsideRange, Turbine, TurbulenceParams, WindError, WindSeries,
};

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("wind-loads-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn csv_file_errors_name_file_and_line() {
    let cases = [
        ("missing_col.csv", "time_s,speed\n0,10\n", 1usize),
        (
            "non_monotonic.csv",
            "# wind\ntime_s,wind_speed_m_s\n0,10\n2,11\n1,12\n",
            5,
        ),
        ("nan.csv", "t,v\n0,10\n1,NaN\n", 3),
        ("short_row.csv", "t,v,gust\n0,10,1\n1,11\n", 3),
    ];
    for (name, text, line) in cases {
        let p = temp_file(name, text);
        let e = WindSeries::from_csv_file(&p).unwrap_err();
        let msg = e.to_string();
        std::fs::remove_file(&p).ok();
        assert!(
            matches!(e, WindError::Csv { line: l, .. } if l == line),
            "{name}: {msg}"
        );
        assert!(
            msg.contains(&format!("{}:{line}:", p.display())),
            "{name}: {msg}"
        );
    }
    let e = WindSeries::from_csv_file("/nonexistent/wind.csv").unwrap_err();
    assert!(matches!(e, WindError::Io { .. }));
}

#[test]
fn non_positive_wind_is_rejected_everywhere() {
    let p = temp_file("neg.csv", "t,v\n0,10\n1,-1\n");
    let e = WindSeries::from_csv_file(&p).unwrap_err();
    std::fs::remove_file(&p).ok();
    assert!(
        matches!(e, WindError::NonPositiveWind { .. }) && e.to_string().contains(":3)"),
        "{e}"
    );
    for v in [0.0, -5.0, f64::NAN] {
        assert!(
            AeroTorque::new(Turbine::paper_1p5mw())
                .unwrap()
                .with_constant_wind(v)
                .is_err()
        );
        let m = AeroTorque::new(Turbine::paper_1p5mw())
            .unwrap()
            .with_wind(ConstantWind(v));
        let e = m.torque(2.5, None).unwrap_err();
        assert!(e.to_string().contains("t = 2.5 s"), "{e}");
    }
    for v in [0.0, -5.0] {
        let p = TurbulenceParams {
            mean_speed_m_s: v,
            ..TurbulenceParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(WindError::InvalidParameter {
                name: "mean_speed_m_s",
                ..
            })
        ));
    }
}

#[test]
fn wind_outside_operating_range() {
    // default: the turbine idles (zero torque) below cut-in and above cut-out
    let idle = AeroTorque::new(Turbine::paper_1p5mw()).unwrap();
    for v in [3.0, 25.0] {
        let m = AeroTorque::new(Turbine::paper_1p5mw())
            .unwrap()
            .with_constant_wind(v)
            .unwrap();
        assert_eq!(m.torque(0.0, None).unwrap(), 0.0);
    }
    assert!(idle.torque(0.0, None).unwrap() > 0.0);
    // strict: an error that names the value, the range and the time
    let strict = Turbine {
        outside_range: OutsideRange::Error,
        ..Turbine::paper_1p5mw()
    };
    let e = AeroTorque::new(strict.clone())
        .unwrap()
        .with_constant_wind(25.0)
        .unwrap_err();
    assert!(matches!(e, WindError::OutsideOperatingRange { .. }), "{e}");
    let m = AeroTorque::new(strict)
        .unwrap()
        .with_wind(ConstantWind(4.0));
    let e = m.torque(1.0, None).unwrap_err();
    assert!(
        e.to_string().contains("[5, 20]") && e.to_string().contains("t = 1 s"),
        "{e}"
    );
    // a CSV series checked against the range names its line
    let s = WindSeries::from_csv_str("t,v\n0,10\n1,12\n2,21\n", "w.csv").unwrap();
    let e = s.check_operating_range(5.0, 20.0).unwrap_err();
    assert!(e.to_string().contains("w.csv:4"), "{e}");
}
