//! Property tests (proptest): the base-excitation load is −M times the
//! rigid-body acceleration field, for any node layout and motion.

use fe_core::{CscMatrix, DofMap};
use platform::{BaseExcitation, Harmonic, PlatformDof, PlatformMotion};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn load_is_minus_mass_times_rigid_acceleration(
        pos in proptest::collection::vec(proptest::array::uniform3(-5.0..5.0f64), 1..6),
        amps in proptest::array::uniform6(-0.5..0.5f64),
        t in 0.0..20.0f64,
        centripetal in any::<bool>(),
    ) {
        let n = pos.len();
        let map = DofMap::new(n);
        let d: Vec<f64> = (0..6 * n).map(|i| 10.0 + i as f64).collect();
        let m = CscMatrix::diagonal(&d);
        let mut motion = PlatformMotion::none();
        for (k, dof) in PlatformDof::ALL.into_iter().enumerate() {
            motion = motion.with(Harmonic { dof, amplitude: amps[k], frequency_hz: 0.1 + 0.05 * k as f64, phase_rad: 0.3 * k as f64 });
        }
        let reference = [0.1, -80.0, 0.2];
        let b = BaseExcitation::new(&m, &map, &pos, reference, motion.clone()).unwrap()
            .with_centripetal(centripetal).unwrap();
        let s = motion.state(t).unwrap();
        let mut f = vec![0.0; 6 * n];
        b.add_state_load(&s, &mut f).unwrap();
        for (k, p) in pos.iter().enumerate() {
            let rho = [p[0] - reference[0], p[1] - reference[1], p[2] - reference[2]];
            let a = b.point_acceleration(&s, rho);
            for i in 0..6 {
                let expect = -d[6 * k + i] * a[i];
                prop_assert!((f[6 * k + i] - expect).abs() <= 1e-9 * (1.0 + expect.abs()));
            }
        }
    }
}
