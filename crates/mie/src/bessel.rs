//! Riccati–Bessel machinery: the number of series terms, logarithmic derivatives by downward
//! recurrence started from Lentz's continued fraction, and ψₙ, ξₙ by stable upward recurrences.
//!
//! Conventions of Bohren & Huffman (1983), §4.8: ψₙ(z) = z jₙ(z), ξₙ(z) = z hₙ⁽¹⁾(z), time
//! dependence e^{-iωt}, so an absorbing medium has Im(n) ≥ 0.

use num_complex::Complex64 as C64;

/// Number of terms of the Lorenz-Mie series for size parameter modulus `x_abs` (dimensionless):
/// N = ⌈|x| + 4.3·|x|^(1/3) + 1⌉, the lecture's slide 14 (Wiscombe 1980; Cachorro & Salcedo 1991),
/// for a truncation error of about 1e-8. At least 2 terms are always taken.
pub fn n_terms(x_abs: f64) -> usize {
    // Lecture slide 14, p = 4.3.
    let n = (x_abs + 4.3 * x_abs.cbrt() + 1.0).ceil();
    (n as usize).max(2)
}

/// Ratio ψₙ₋₁(z)/ψₙ(z) = jₙ₋₁(z)/jₙ(z) by the modified Lentz algorithm (Lentz 1976; Thompson &
/// Barnett 1986) on the continued fraction J_{ν-1}/J_ν = 2ν/z − 1/(2(ν+1)/z − …), ν = n + ½.
pub fn psi_ratio_lentz(n: usize, z: C64) -> C64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-16;
    let inv_z = 1.0 / z;
    let b = |j: usize| C64::new((2 * (n + j) + 1) as f64, 0.0) * inv_z;
    let mut f = b(0);
    if f.norm_sqr() == 0.0 {
        f = C64::new(TINY, 0.0);
    }
    let mut c = f;
    let mut d = C64::new(0.0, 0.0);
    // The fraction converges after about |z| − n terms when |z| > n, fast otherwise.
    let max_iter = 100_000 + 4 * z.norm() as usize;
    for j in 1..max_iter {
        let bj = b(j);
        d = bj - d; // a_j = −1 for j ≥ 1
        if d.norm_sqr() == 0.0 {
            d = C64::new(TINY, 0.0);
        }
        c = bj - 1.0 / c;
        if c.norm_sqr() == 0.0 {
            c = C64::new(TINY, 0.0);
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).norm() < EPS {
            break;
        }
    }
    f
}

/// Fills `d[0..=n_max]` with the logarithmic derivative Dₙ(z) = ψₙ'(z)/ψₙ(z).
///
/// D_N is started exactly from Lentz's continued fraction and recurred downward,
/// Dₙ₋₁ = n/z − 1/(Dₙ + n/z) (Bohren & Huffman 1983, eq. 4.89), which is stable for all z.
/// `d` must hold at least `n_max + 1` entries.
pub fn log_derivative_down(z: C64, n_max: usize, d: &mut [C64]) {
    let inv_z = 1.0 / z;
    // ψ_{N-1}/ψ_N = D_N + N/z (from ψₙ' = ψₙ₋₁ − n ψₙ / z, BH eq. 4.89).
    d[n_max] = psi_ratio_lentz(n_max, z) - n_max as f64 * inv_z;
    for n in (1..=n_max).rev() {
        let nz = n as f64 * inv_z;
        d[n - 1] = nz - 1.0 / (d[n] + nz); // BH eq. 4.89
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ψₙ by the closed forms for n = 0, 1, 2 (spherical Bessel functions times z).
    fn psi_closed(n: usize, z: C64) -> C64 {
        let (s, c) = (z.sin(), z.cos());
        match n {
            0 => s,
            1 => s / z - c,
            2 => (3.0 / (z * z) - 1.0) * s - 3.0 * c / z,
            _ => unreachable!(),
        }
    }

    #[test]
    fn log_derivative_matches_closed_forms() {
        for &z in &[
            C64::new(0.3, 0.0),
            C64::new(5.0, 0.2),
            C64::new(20.0, -3.0),
            C64::new(1.5, 10.0),
        ] {
            let mut d = vec![C64::new(0.0, 0.0); 41];
            log_derivative_down(z, 40, &mut d);
            for n in 1..=2 {
                let h = 1e-6;
                let dz = C64::new(h, 0.0);
                let deriv = (psi_closed(n, z + dz) - psi_closed(n, z - dz)) / (2.0 * h);
                let want = deriv / psi_closed(n, z);
                assert!(
                    (d[n] - want).norm() < 1e-7 * want.norm().max(1.0),
                    "z={z} n={n}"
                );
            }
        }
    }

    #[test]
    fn n_terms_follows_the_lecture() {
        assert_eq!(n_terms(1e-6), 2);
        assert_eq!(
            n_terms(10.0),
            (10.0f64 + 4.3 * 10f64.cbrt() + 1.0).ceil() as usize
        );
        assert!(n_terms(1e5) > 100_000);
    }
}
