//! e^x, ln x, sin/cos and the angles of uv maps (atan2, acos) in plain arithmetic, for the hot
//! loops that need many of them: libm's `expf`, `logf`, `sincosf`, `atan2f` and `acosf` are a
//! call per value, these are straight-line code the compiler turns into SIMD (four wavelengths
//! of a transmittance exp(−σ d), a row of Gaussian filter weights, the four wavelengths' inverse
//! CDF) or inlines (the concentric disk's angle, a sphere hit's uv).

use crate::spectrum::SampledSpectrum;

/// ln 2 in two parts (Cody & Waite 1980): n·LN2_HI is exact for |n| < 2¹⁵.
const LN2_HI: f32 = 0.693_359_375;
const LN2_LO: f32 = -2.121_944_4e-4;
/// 1.5·2²³: adding and subtracting it rounds an |x| < 2²² to the nearest integer.
const ROUND: f32 = 12_582_912.0;

/// e^x in f32: x = n ln 2 + r with |r| ≤ ln 2 / 2, eʳ by its Taylor series to r⁷ (remainder
/// below 0.35⁸/8! ≈ 6e-9 relative; measured within 1 ulp over [−87, 88]). 2ⁿ is applied in two
/// halves so that results down to the subnormals (x ≥ −104) come out as libm's do; below that
/// the result is 0, above 88 it is e⁸⁸, and NaN stays NaN.
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    // Rust's clamp lets NaN through.
    let xc = x.clamp(-104.0, 88.0);
    let n = (xc * std::f32::consts::LOG2_E + ROUND) - ROUND;
    let r = (xc - n * LN2_HI) - n * LN2_LO;
    let e = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0
                        + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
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

/// [`exp_f32`] in four lanes at once, bit for bit the same for every input (NaN stays NaN).
/// The integer steps (2ⁿ by the exponent bits)
/// have no glam form, so they use SSE2 directly on x86-64 and a lane loop elsewhere.
#[inline(always)]
pub fn exp4(x: glam::Vec4) -> glam::Vec4 {
    use glam::Vec4;
    let xc = x.max(Vec4::splat(-104.0)).min(Vec4::splat(88.0));
    let n = (xc * std::f32::consts::LOG2_E + Vec4::splat(ROUND)) - Vec4::splat(ROUND);
    let r = (xc - n * LN2_HI) - n * LN2_LO;
    let e = Vec4::ONE
        + r * (Vec4::ONE
            + r * (Vec4::splat(0.5)
                + r * (Vec4::splat(1.0 / 6.0)
                    + r * (Vec4::splat(1.0 / 24.0)
                        + r * (Vec4::splat(1.0 / 120.0)
                            + r * (Vec4::splat(1.0 / 720.0) + r * (1.0 / 5040.0)))))));
    let (s1, s2) = pow2_halves(n);
    let y = e * s1 * s2;
    let y = Vec4::select(x.cmplt(Vec4::splat(-104.0)), Vec4::ZERO, y);
    // max/min above replaced NaN by a bound: give it back.
    Vec4::select(x.cmpeq(x), y, x)
}

/// 2^⌊n/2⌋ and 2^(n − ⌊n/2⌋) for integral n in [−151, 127], lane by lane.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn pow2_halves(n: glam::Vec4) -> (glam::Vec4, glam::Vec4) {
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86-64 baseline.
    unsafe {
        let ni = _mm_cvttps_epi32(n.into());
        let h = _mm_srai_epi32::<1>(ni);
        let bias = _mm_set1_epi32(127);
        let s1 = _mm_slli_epi32::<23>(_mm_add_epi32(h, bias));
        let s2 = _mm_slli_epi32::<23>(_mm_add_epi32(_mm_sub_epi32(ni, h), bias));
        (_mm_castsi128_ps(s1).into(), _mm_castsi128_ps(s2).into())
    }
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn pow2_halves(n: glam::Vec4) -> (glam::Vec4, glam::Vec4) {
    let ni = n.to_array().map(|v| v as i32);
    let s1 = ni.map(|n| f32::from_bits((((n >> 1) + 127) << 23) as u32));
    let s2 = ni.map(|n| f32::from_bits(((n - (n >> 1) + 127) << 23) as u32));
    (glam::Vec4::from_array(s1), glam::Vec4::from_array(s2))
}

/// [`exp_f32`] per wavelength (x ≤ 88): [`SampledSpectrum::exp`] to within 2 ulp.
#[inline(always)]
pub fn exp(x: SampledSpectrum) -> SampledSpectrum {
    SampledSpectrum(exp4(glam::Vec4::from_array(x.0)).to_array())
}

/// ln x for finite x > 0 in f32, within 1.5 ulp of the exact value (measured 1.13 ulp): x = m·2ᵉ with
/// m ∈ [√½, √2), ln m = 2 atanh(s) = 2(s + s³/3 + … + s⁹/9) with s = (m − 1)/(m + 1), |s| ≤ 0.172
/// (remainder 2 s¹¹/11 < 7e-10). Zero, negative, subnormal, infinite and NaN inputs are not
/// handled: the callers' arguments are normal positive numbers by construction.
#[inline(always)]
pub fn ln_f32(x: f32) -> f32 {
    let bits = x.to_bits();
    // Shift the split point from 1 to √½ so that the mantissa lands in [√½, √2).
    let offset = bits.wrapping_sub(0x3f35_04f3);
    let e = (offset as i32) >> 23;
    let m = f32::from_bits(bits.wrapping_sub((e as u32) << 23));
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series =
        s * (2.0 + s2 * (2.0 / 3.0 + s2 * (2.0 / 5.0 + s2 * (2.0 / 7.0 + s2 * (2.0 / 9.0)))));
    let ef = e as f32;
    (ef * LN2_LO + series) + ef * LN2_HI
}

/// (cos a, sin a) for |a| ≤ π/4, within 1 ulp: the minimax polynomials of Cephes' `sinf`/`cosf`
/// (Moshier 1989) for that interval, without the range reduction that libm's `sincosf` needs
/// for arbitrary angles.
#[inline(always)]
pub fn cos_sin_quarter(a: f32) -> (f32, f32) {
    let z = a * a;
    let sin = a + a * z * (-1.666_665_5e-1 + z * (8.332_161e-3 + z * -1.951_529_6e-4));
    let cos = 1.0 - 0.5 * z + z * z * (4.166_664_6e-2 + z * (-1.388_731_6e-3 + z * 2.443_315_7e-5));
    (cos, sin)
}

/// (sin 2πu, cos 2πu) for u ∈ [0, 1] (a fraction of a full turn, as sampling routines have it),
/// within 2 ulp: u is split exactly into a quarter turn k/4 and a remainder r with |r| ≤ 1/8
/// (Sterbenz: u − k/4 is exact), [`cos_sin_quarter`] gives the remainder's angle 2πr and the
/// quadrant swaps and negates. Cheaper than libm's `sincosf`, and more accurate near the
/// quadrant boundaries, where libm's argument 2π·u has already been rounded.
#[inline(always)]
pub fn sin_cos_turn(u: f32) -> (f32, f32) {
    let k = (4.0 * u).round();
    let r = u - 0.25 * k;
    let (c, s) = cos_sin_quarter(std::f32::consts::TAU * r);
    // Rotation by k quarter turns (k = 4 is a full turn).
    match (k as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// atan(a) for a ∈ [0, 1], within 2 ulp: Cephes' `atanf` (Moshier 1989), whose polynomial
/// covers |a| ≤ tan(π/8); above that, atan a = π/4 + atan((a − 1)/(a + 1)).
#[inline(always)]
fn atan_unit(a: f32) -> f32 {
    // tan(π/8) = √2 − 1.
    const TAN_PI_8: f32 = std::f32::consts::SQRT_2 - 1.0;
    let high = a > TAN_PI_8;
    let x = if high { (a - 1.0) / (a + 1.0) } else { a };
    let z = x * x;
    let p =
        (((8.053_744_5e-2 * z - 1.387_768_6e-1) * z + 1.997_771_1e-1) * z - 3.333_294_9e-1) * z * x
            + x;
    if high {
        std::f32::consts::FRAC_PI_4 + p
    } else {
        p
    }
}

/// The angle of (x, y) as a fraction of a full turn in [0, 1): atan2(y, x)/2π, with the
/// negative half-plane mapped to (½, 1), as Mitsuba's sphere, disk and cylinder uv have it.
/// Within 1.5e-7 absolute of the exact value (measured 5.3e-8), from straight-line arithmetic
/// instead of libm's `atan2f` call. (±0, ±0), a pole without an angle, gives 0 (atan2 gives 0
/// or ½ there, by the signs of the zeros).
#[inline(always)]
pub fn atan2_turn(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    if !(hi > 0.0) {
        return 0.0;
    }
    // The first octant, then reflections: about the diagonal, the y axis, the x axis.
    let mut t = atan_unit(lo / hi) * (0.5 / std::f32::consts::PI);
    if ay > ax {
        t = 0.25 - t;
    }
    if x < 0.0 {
        t = 0.5 - t;
    }
    if y < 0.0 {
        t = 1.0 - t;
    }
    // 1 − t rounds to 1 for t below half an ulp of 1.
    if t >= 1.0 {
        0.0
    } else {
        t
    }
}

/// acos(z)/π for z ∈ [−1, 1] (values outside are clamped), within 1.5e-7 absolute (measured
/// 8.6e-8): Cephes' `asinf` polynomial (Moshier 1989) on |z| ≤ ½, and acos z = 2 asin √((1 − z)/2)
/// beyond, so that no precision is lost near the poles.
#[inline(always)]
pub fn acos_half_turn(z: f32) -> f32 {
    let z = z.clamp(-1.0, 1.0);
    let a = z.abs();
    let far = a > 0.5;
    let x = if far { ((1.0 - a) * 0.5).sqrt() } else { a };
    let w = x * x;
    let asin = ((((4.216_32e-2 * w + 2.418_131_1e-2) * w + 4.547_002_6e-2) * w + 7.495_300_3e-2)
        * w
        + 1.666_675_2e-1)
        * w
        * x
        + x;
    let inv_pi = 1.0 / std::f32::consts::PI;
    // acos |z| / π, then acos(−a) = π − acos a.
    let t = if far {
        2.0 * asin * inv_pi
    } else {
        0.5 - asin * inv_pi
    };
    if z < 0.0 {
        1.0 - t
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f64) -> f64 {
        // Error in units of the f32 spacing at the exact value.
        let spacing = (b as f32).abs().max(f32::MIN_POSITIVE) * f32::EPSILON;
        (a as f64 - b).abs() / spacing as f64
    }

    /// `exp_f32` against the exact exponential over its whole range: within 1 ulp (measured
    /// 9.7e-8 relative).
    #[test]
    fn exp_f32_is_within_1_ulp() {
        let mut max_rel = 0f64;
        let n = 1_000_000;
        for k in 0..=n {
            let x = (-87.0 + 175.0 * k as f64 / n as f64) as f32;
            let exact = (x as f64).exp();
            max_rel = max_rel.max((exp_f32(x) as f64 - exact).abs() / exact);
        }
        assert!(max_rel < f32::EPSILON as f64, "{max_rel:e}");
        assert_eq!(exp_f32(0.0), 1.0);
        println!("exp_f32: max relative error {max_rel:.3e}");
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

    /// `ln_f32` against the exact logarithm, over a geometric sweep of [1e-30, 1e30] and
    /// densely around 1 (where the split point and cancellation are): within 1.5 ulp.
    #[test]
    fn ln_f32_is_within_1_5_ulp() {
        let mut worst = 0.0f64;
        let n = 2_000_000;
        for k in 0..=n {
            let x = (1e-30f64 * (1e60f64).powf(k as f64 / n as f64)) as f32;
            let y = (0.5 + 1.5 * k as f64 / n as f64) as f32;
            for x in [x, y] {
                let exact = (x as f64).ln();
                let got = ln_f32(x) as f64;
                // Near x = 1 the value is tiny: measure against the spacing of ln at 1 ulp of x.
                let tol = (exact.abs() * f32::EPSILON as f64).max(f32::EPSILON as f64 * 0.5);
                worst = worst.max((got - exact).abs() / tol);
            }
        }
        assert!(worst <= 1.5, "worst error {worst} ulp");
        assert_eq!(ln_f32(1.0), 0.0);
        assert_eq!(ln_f32(2.0), std::f32::consts::LN_2);
        println!("ln_f32: worst error {worst:.3} ulp");
    }

    #[test]
    fn cos_sin_quarter_is_within_1_ulp() {
        let mut worst = 0.0f64;
        let n = 1_000_000;
        let q = std::f64::consts::FRAC_PI_4;
        for k in 0..=n {
            let a = (-q + 2.0 * q * k as f64 / n as f64) as f32;
            let (c, s) = cos_sin_quarter(a);
            let (es, ec) = (a as f64).sin_cos();
            worst = worst.max(ulps(c, ec)).max(ulps(s, es));
        }
        assert!(worst <= 1.0, "worst error {worst} ulp");
        assert_eq!(cos_sin_quarter(0.0), (1.0, 0.0));
        println!("cos_sin_quarter: worst error {worst:.3} ulp");
    }

    /// `exp4` is `exp_f32` lane by lane, bit for bit, over the whole range and beyond it.
    #[test]
    fn exp4_matches_exp_f32_bit_for_bit() {
        let n = 1_000_000;
        for k in 0..=n {
            let x = -120.0 + 220.0 * k as f32 / n as f32;
            let xs = [x, -x, 0.5 * x, x - 0.37];
            let got = exp4(glam::Vec4::from_array(xs)).to_array();
            for (g, x) in got.iter().zip(xs) {
                assert_eq!(g.to_bits(), exp_f32(x).to_bits(), "x = {x}");
            }
        }
        let edge = [0.0, -0.0, f32::NEG_INFINITY, f32::INFINITY];
        let got = exp4(glam::Vec4::from_array(edge)).to_array();
        for (g, x) in got.iter().zip(edge) {
            assert_eq!(g.to_bits(), exp_f32(x).to_bits(), "x = {x}");
        }
        let got = exp4(glam::Vec4::new(f32::NAN, 1.0, -f32::NAN, -200.0)).to_array();
        assert!(got[0].is_nan() && got[2].is_nan());
        assert_eq!([got[1], got[3]], [exp_f32(1.0), 0.0]);
    }

    /// `sin_cos_turn` against the exact sin and cos of 2πu over [0, 1]: within 2 ulp of the
    /// exact value, or 2⁻²⁴ absolutely where the value is near zero (as any f32 rounding of
    /// the angle would give).
    #[test]
    fn sin_cos_turn_is_within_2_ulp() {
        let mut worst = 0.0f64;
        let n = 2_000_000;
        for k in 0..=n {
            let u = (k as f64 / n as f64) as f32;
            for u in [u, f32::from_bits(u.to_bits().wrapping_add(1)).min(1.0)] {
                let (s, c) = sin_cos_turn(u);
                let (es, ec) = (std::f64::consts::TAU * u as f64).sin_cos();
                for (g, e) in [(s, es), (c, ec)] {
                    let spacing = (e.abs().max(1.0 / 16_777_216.0) as f32) * f32::EPSILON;
                    worst = worst.max((g as f64 - e).abs() / spacing as f64);
                }
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(sin_cos_turn(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turn(0.25), (1.0, -0.0));
        println!("sin_cos_turn: worst error {worst:.3} ulp");
    }

    /// `atan2_turn` against atan2 in f64 over the whole circle and at the axes and diagonals.
    #[test]
    fn atan2_turn_matches_atan2() {
        let exact = |y: f32, x: f32| {
            let t = (y as f64).atan2(x as f64) / (2.0 * std::f64::consts::PI);
            if t < 0.0 {
                t + 1.0
            } else {
                t
            }
        };
        let mut max_err = 0f64;
        let n = 400_000;
        for i in 0..n {
            let a = (i as f64 + 0.5) / n as f64 * 2.0 * std::f64::consts::PI;
            for r in [1e-3f64, 1.0, 7.5e4] {
                let (y, x) = ((r * a.sin()) as f32, (r * a.cos()) as f32);
                let (got, want) = (atan2_turn(y, x) as f64, exact(y, x));
                // Near a full turn, 1 − ε and 0 are the same angle.
                let err = (got - want)
                    .abs()
                    .min((got - want + 1.0).abs())
                    .min((got - want - 1.0).abs());
                max_err = max_err.max(err);
                assert!((0.0..1.0).contains(&got), "{got} at ({x}, {y})");
            }
        }
        assert!(max_err < 1.5e-7, "max error {max_err:e}");
        for (y, x, want) in [
            (0.0, 1.0, 0.0),
            (1.0, 0.0, 0.25),
            (0.0, -1.0, 0.5),
            (-1.0, 0.0, 0.75),
            (1.0, 1.0, 0.125),
            (-1.0, -1.0, 0.625),
            (0.0, 0.0, 0.0),
        ] {
            assert!((atan2_turn(y, x) - want).abs() < 1e-7, "({x}, {y})");
        }
    }

    /// `acos_half_turn` against acos in f64 over [−1, 1], including both ends.
    #[test]
    fn acos_half_turn_matches_acos() {
        let mut max_err = 0f64;
        let n = 2_000_000;
        for i in 0..=n {
            let z = (-1.0 + 2.0 * i as f64 / n as f64) as f32;
            let want = (z as f64).acos() / std::f64::consts::PI;
            max_err = max_err.max((acos_half_turn(z) as f64 - want).abs());
        }
        assert!(max_err < 1.5e-7, "max error {max_err:e}");
        assert_eq!(acos_half_turn(1.0), 0.0);
        assert_eq!(acos_half_turn(-1.0), 1.0);
        assert_eq!(acos_half_turn(0.0), 0.5);
        assert_eq!(acos_half_turn(1.5), 0.0);
    }
}
