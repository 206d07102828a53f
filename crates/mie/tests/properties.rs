//! Property tests over random spheres in a clear host (proptest): the efficiencies are finite
//! and physical, |g| ≤ 1, and the phase function stays finite and non-negative.

use proptest::prelude::*;
use turbid_mie::{AngleSet, Complex64 as C64, Series, Sphere};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn efficiencies_are_physical(n in 1.0001f64..10.0, k_exp in -8.0f64..1.0, absorb in any::<bool>(), x_exp in -6.0f64..3.5) {
        let k = if absorb { 10f64.powf(k_exp) } else { 0.0 };
        let x = 10f64.powf(x_exp);
        let s = Series::of(&Sphere::from_size_parameter(C64::new(n, k), x));
        let q = s.cross_sections();
        for v in [q.q_ext, q.q_sca, q.q_abs, q.q_back, q.g] {
            prop_assert!(v.is_finite(), "{q:?}");
        }
        let tol = 1e-9 * q.q_ext.abs() + 1e-300;
        prop_assert!(q.q_sca <= q.q_ext + tol, "{q:?}");
        prop_assert!(q.q_abs >= -tol, "{q:?}");
        prop_assert!(q.q_sca >= 0.0);
        prop_assert!(q.g.abs() <= 1.0 + 1e-12, "{q:?}");
        if x < 300.0 {
            let set = AngleSet::from_cosines(&[-1.0, -0.5, 0.0, 0.5, 1.0]);
            let mut p = [0.0; 5];
            s.phase(&set, &mut p);
            prop_assert!(p.iter().all(|v| v.is_finite() && *v >= 0.0), "{p:?}");
        }
    }
}

#[test]
fn extreme_indices_are_finite() {
    // |m| up to 10, Im(m) up to 10, x from 1e-6 to 1e5.
    for &(n, k) in &[
        (10.0, 10.0),
        (1.0 + 1e-9, 0.0),
        (1.33, 0.0),
        (0.75, 0.0),
        (1.5, 10.0),
    ] {
        for &x in &[1e-6, 1e-2, 1.0, 100.0, 1e4, 1e5] {
            let q = Series::of(&Sphere::from_size_parameter(C64::new(n, k), x)).cross_sections();
            assert!(
                q.q_ext.is_finite() && q.q_sca.is_finite() && q.g.is_finite(),
                "m={n}+{k}i x={x}: {q:?}"
            );
            assert!(
                q.q_sca <= q.q_ext * (1.0 + 1e-9) + 1e-300 && q.g.abs() <= 1.0 + 1e-12,
                "m={n}+{k}i x={x}: {q:?}"
            );
        }
    }
}
