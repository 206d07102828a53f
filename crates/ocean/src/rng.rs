//! Deterministic per-mode random numbers: SplitMix64 (Steele, Lea & Flood 2014) and Box–Muller.
//!
//! Each Fourier mode draws from a stream keyed by (seed, mx, mz), so a mode's amplitude does
//! not depend on the grid resolution or on the order in which modes are visited.

/// One SplitMix64 step: advances `state` and returns 64 random bits.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) from 53 random bits.
fn uniform_open(state: &mut u64) -> f64 {
    ((splitmix64(state) >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Two independent standard normal numbers for the mode with integer wave indices (`mx`, `mz`)
/// (Box & Muller 1958).
pub fn mode_gaussians(seed: u64, mx: i64, mz: i64) -> (f64, f64) {
    let mut s = seed ^ 0xD1B5_4A32_D192_ED03;
    splitmix64(&mut s);
    s ^= (mx as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    splitmix64(&mut s);
    s ^= (mz as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    let u1 = uniform_open(&mut s);
    let u2 = uniform_open(&mut s);
    let r = (-2.0 * u1.ln()).sqrt();
    let (sn, cs) = (std::f64::consts::TAU * u2).sin_cos();
    (r * cs, r * sn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussians_have_unit_variance_and_are_deterministic() {
        let (mut m, mut v, n) = (0.0, 0.0, 200_000);
        for i in 0..n / 2 {
            let (a, b) = mode_gaussians(7, i as i64 % 400 - 200, i as i64 / 400);
            m += a + b;
            v += a * a + b * b;
        }
        let (m, v) = (m / n as f64, v / n as f64);
        assert!(
            m.abs() < 0.01 && (v - 1.0).abs() < 0.015,
            "mean {m} var {v}"
        );
        assert_eq!(mode_gaussians(3, 5, -2), mode_gaussians(3, 5, -2));
        assert_ne!(mode_gaussians(3, 5, -2), mode_gaussians(4, 5, -2));
    }
}
