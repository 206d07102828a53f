//! e^x at the four wavelengths of a path, for transmittances exp(−σ d): libm's `expf` is one
//! call per wavelength, this is straight-line code the compiler turns into SIMD.

use crate::spectrum::SampledSpectrum;

/// Cephes' `expf` range reduction constants: ln 2 = C1 − C2, with C1 exact in few bits.
const C1: f32 = 0.693_359_4;
const C2: f32 = -2.121_944_4e-4;
/// 1.5·2²³: adding and subtracting it rounds an |x| < 2²² to the nearest integer.
const ROUND: f32 = 12_582_912.0;

/// e^x in one lane (Cephes `expf`, S. Moshier 1989: x = n ln 2 + r, |r| ≤ ln2/2, e^r by a
/// degree-6 polynomial; relative error ≤ 2 ulp). 2ⁿ is applied in two halves so that results
/// down to the subnormals (x ≥ −104) come out as libm's do; below that the result is 0.
#[inline(always)]
fn exp_lane(x: f32) -> f32 {
    // Rust's clamp lets NaN through, so a NaN stays NaN.
    let xc = x.clamp(-104.0, 88.0);
    let n = (xc * std::f32::consts::LOG2_E + ROUND) - ROUND;
    let r = (xc - n * C1) - n * C2;
    let p = 1.987_569_1e-4;
    let p = p * r + 1.398_199_9e-3;
    let p = p * r + 8.333_452e-3;
    let p = p * r + 4.166_579_6e-2;
    let p = p * r + 1.666_666_5e-1;
    let p = p * r + 5.000_000_1e-1;
    let e = p * (r * r) + r + 1.0;
    let ni = n as i32;
    let h = ni >> 1;
    let s1 = f32::from_bits(((h + 127) << 23) as u32);
    let s2 = f32::from_bits(((ni - h + 127) << 23) as u32);
    let y = e * s1 * s2;
    if x < -104.0 {
        0.0
    } else {
        y
    }
}

/// e^x per wavelength (x ≤ 88), as [`SampledSpectrum::exp`] to within 2 ulp.
#[inline(always)]
pub fn exp(x: SampledSpectrum) -> SampledSpectrum {
    SampledSpectrum(x.0.map(exp_lane))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f64) -> f64 {
        // Error in units of the f32 spacing at the exact value.
        let spacing = (b as f32).abs().max(f32::MIN_POSITIVE) * f32::EPSILON;
        (a as f64 - b).abs() / spacing as f64
    }

    #[test]
    fn matches_exp_to_two_ulp() {
        let mut worst = 0.0f64;
        let n = 2_000_000;
        for i in 0..=n {
            let x = -87.0 + 175.0 * i as f32 / n as f32;
            let x = x.min(88.0);
            let got = exp(SampledSpectrum([x, -x.abs(), x * 0.5, 0.0]));
            for (g, x) in got.0.iter().zip([x, -x.abs(), x * 0.5, 0.0]) {
                worst = worst.max(ulps(*g, (x as f64).exp()));
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
    }

    #[test]
    fn exact_and_limit_values() {
        let got = exp(SampledSpectrum([0.0, -0.0, f32::NEG_INFINITY, -200.0]));
        assert_eq!(got.0, [1.0, 1.0, 0.0, 0.0]);
        assert!(exp(SampledSpectrum([f32::NAN, 0.0, 0.0, 0.0])).0[0].is_nan());
        // Subnormal results agree with libm's to within a few units of the least subnormal.
        for i in 0..1000 {
            let x = -87.0 - 17.0 * i as f32 / 1000.0;
            let got = exp(SampledSpectrum::splat(x)).0[0];
            let want = (x as f64).exp();
            assert!(
                (got as f64 - want).abs() <= 2e-7 * want + 3e-45,
                "x = {x}: {got} vs {want}"
            );
        }
    }
}
