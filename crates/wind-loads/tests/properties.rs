//! Property tests (proptest) of invariants of the wind models.

use std::f64::consts::PI;

use proptest::prelude::*;
use wind_loads::{RotorGeometry, WindSeries, WindSpeed};

fn rotor() -> impl Strategy<Value = RotorGeometry> {
    (
        10.0..60.0f64,
        1.4..3.0f64,
        0.5..3.0f64,
        1.2..4.0f64,
        -0.3..0.4f64,
        1u32..6,
    )
        .prop_map(|(r, h_over_r, a, x_over_a, alpha, b)| RotorGeometry {
            radius_m: r,
            hub_height_m: r * h_over_r,
            tower_radius_m: a,
            overhang_m: a * x_over_a,
            shear_exponent: alpha,
            blades: b,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Shear and shadow are periodic in the azimuth with period 2π/B and
    /// scale linearly with the hub wind speed.
    #[test]
    fn equivalent_wind_periodic_and_linear(g in rotor(), th in 0.0..(2.0 * PI), v in 3.0..30.0f64) {
        prop_assume!(g.validate().is_ok());
        let p = 2.0 * PI / f64::from(g.blades);
        for f in [RotorGeometry::wind_shear_veq, RotorGeometry::tower_shadow_veq] {
            let a = f(&g, v, th);
            let b = f(&g, v, th + p);
            prop_assert!((a - b).abs() <= 1e-9 * (1.0 + a.abs()));
            let c = f(&g, 2.0 * v, th);
            prop_assert!((c - 2.0 * a).abs() <= 1e-12 * (1.0 + c.abs()));
        }
    }

    /// The tower-shadow closed form equals the quadrature of the potential
    /// flow field for any geometry (Simpson, 4000 panels: the integrand is
    /// smooth on [0, R] with length scale x ≥ 0.01 R here, i.e. ≥ 40 panels
    /// per scale, so the Simpson error stays below 1e-6 of V_h = 10 m/s).
    #[test]
    fn shadow_closed_form_equals_quadrature(g in rotor(), th in 0.0..(2.0 * PI)) {
        prop_assume!(g.validate().is_ok());
        let c = g.tower_shadow_veq(10.0, th);
        let q = g.tower_shadow_veq_quadrature(10.0, th, 4000);
        prop_assert!((c - q).abs() < 1e-5, "{} vs {}", c, q);
    }

    /// A CSV written from samples reads back to the same interpolant.
    #[test]
    fn csv_round_trip(steps in proptest::collection::vec((0.01..2.0f64, 0.5..30.0f64), 2..40)) {
        let mut t = 0.0;
        let mut text = String::from("time_s,wind_speed_m_s\n");
        let (mut ts, mut vs) = (Vec::new(), Vec::new());
        for (dt, v) in &steps {
            t += dt;
            text += &format!("{t},{v}\n");
            ts.push(t);
            vs.push(*v);
        }
        let s = WindSeries::from_csv_str(&text, "p.csv").unwrap();
        let direct = WindSeries::new(ts.clone(), vs).unwrap();
        for i in 0..ts.len() - 1 {
            let m = 0.5 * (ts[i] + ts[i + 1]);
            prop_assert_eq!(s.speed(m).unwrap(), direct.speed(m).unwrap());
        }
    }
}
