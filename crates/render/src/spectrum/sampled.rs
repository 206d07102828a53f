//! Value types carried along a path: four wavelengths and a spectral value at each.

use super::cie::{xyz_bar4, CIE_Y_INTEGRAL, LAMBDA_MAX, LAMBDA_MIN};
use glam::Vec4;
use std::ops::{Add, AddAssign, Div, DivAssign, Index, IndexMut, Mul, MulAssign, Neg, Sub};

/// Wavelengths per camera path.
pub const N_WAVELENGTHS: usize = 4;

/// A spectral quantity at the [`N_WAVELENGTHS`] wavelengths of a path (radiance, throughput,
/// reflectance, …). A plain value type: copied, never allocated.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C, align(16))]
pub struct SampledSpectrum(pub [f32; N_WAVELENGTHS]);

impl SampledSpectrum {
    /// Every wavelength set to `v`.
    #[inline]
    pub const fn splat(v: f32) -> Self {
        Self([v; N_WAVELENGTHS])
    }
    /// Zero at every wavelength.
    #[inline]
    pub const fn zero() -> Self {
        Self::splat(0.0)
    }
    /// One at every wavelength.
    #[inline]
    pub const fn one() -> Self {
        Self::splat(1.0)
    }
    /// Builds from a function of the wavelength index.
    #[inline]
    pub fn from_fn(f: impl FnMut(usize) -> f32) -> Self {
        Self(std::array::from_fn(f))
    }
    /// Applies `f` to each value.
    #[inline]
    pub fn map(self, mut f: impl FnMut(f32) -> f32) -> Self {
        Self(self.0.map(&mut f))
    }
    /// True when every value is exactly zero.
    #[inline]
    pub fn is_black(&self) -> bool {
        self.0.iter().all(|&v| v == 0.0)
    }
    /// Largest value.
    #[inline]
    pub fn max_value(&self) -> f32 {
        self.0.iter().copied().fold(f32::NEG_INFINITY, f32::max)
    }
    /// Smallest value.
    #[inline]
    pub fn min_value(&self) -> f32 {
        self.0.iter().copied().fold(f32::INFINITY, f32::min)
    }
    /// Mean over the wavelengths.
    #[inline]
    pub fn average(&self) -> f32 {
        self.0.iter().sum::<f32>() / N_WAVELENGTHS as f32
    }
    /// True when every value is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
    /// Per-wavelength exponential, e.g. a transmittance exp(−σt d).
    #[inline]
    pub fn exp(self) -> Self {
        self.map(f32::exp)
    }
    /// Per-wavelength division that gives 0 where the divisor is 0.
    #[inline]
    pub fn safe_div(self, d: Self) -> Self {
        Self::from_fn(|i| {
            if d.0[i] != 0.0 {
                self.0[i] / d.0[i]
            } else {
                0.0
            }
        })
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl $tr for SampledSpectrum {
            type Output = Self;
            #[inline]
            fn $f(self, o: Self) -> Self {
                Self([self.0[0] $op o.0[0], self.0[1] $op o.0[1], self.0[2] $op o.0[2], self.0[3] $op o.0[3]])
            }
        }
        impl $tr<f32> for SampledSpectrum {
            type Output = Self;
            #[inline]
            fn $f(self, o: f32) -> Self {
                Self([self.0[0] $op o, self.0[1] $op o, self.0[2] $op o, self.0[3] $op o])
            }
        }
        impl $tra for SampledSpectrum {
            #[inline]
            fn $fa(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
        impl $tra<f32> for SampledSpectrum {
            #[inline]
            fn $fa(&mut self, o: f32) {
                *self = *self $op o;
            }
        }
    };
}
binop!(Add, add, AddAssign, add_assign, +);
binop!(Mul, mul, MulAssign, mul_assign, *);
binop!(Div, div, DivAssign, div_assign, /);

impl Sub for SampledSpectrum {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_fn(|i| self.0[i] - o.0[i])
    }
}
impl Mul<SampledSpectrum> for f32 {
    type Output = SampledSpectrum;
    #[inline]
    fn mul(self, s: SampledSpectrum) -> SampledSpectrum {
        s * self
    }
}
impl Neg for SampledSpectrum {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.map(|v| -v)
    }
}
impl Index<usize> for SampledSpectrum {
    type Output = f32;
    #[inline]
    fn index(&self, i: usize) -> &f32 {
        &self.0[i]
    }
}
impl IndexMut<usize> for SampledSpectrum {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut f32 {
        &mut self.0[i]
    }
}

/// The wavelengths of one path (nm) and the pdf each was sampled with (per nm).
///
/// Index 0 is the hero wavelength. A dispersive event terminates the secondary wavelengths
/// ([`SampledWavelengths::terminate_secondary`]): their pdf becomes 0 and the hero's is divided
/// by [`N_WAVELENGTHS`], which moves their share of the estimate to the hero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths {
    /// Wavelengths in nanometres.
    pub lambda: [f32; N_WAVELENGTHS],
    /// Sampling density of each wavelength, per nanometre.
    pub pdf: [f32; N_WAVELENGTHS],
}

/// The visible-range importance density of pbrt-v4 and Mitsuba 3:
/// p(λ) = 0.0039398 / cosh²(0.0072 (λ − 538)) on 360–830 nm (Radziszewski et al. 2009).
#[inline]
pub fn visible_wavelengths_pdf(lambda: f32) -> f32 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let c = (0.0072 * (lambda - 538.0)).cosh();
    0.003_939_804_2 / (c * c)
}

/// Inverse CDF of [`visible_wavelengths_pdf`] for u ∈ [0, 1).
#[inline]
pub fn sample_visible_wavelength(u: f32) -> f32 {
    sample_visible_wavelength_with_pdf(u).0
}

/// [`sample_visible_wavelength`] and the pdf of the result, with one logarithm: with
/// y = 0.8569106 − 1.827502 u, λ = 538 − atanh(y)/0.0072, so 0.0072 (λ − 538) = −atanh(y) and
/// cosh²(atanh y) = 1/(1 − y²), hence p(λ) = 0.0039398 (1 − y²).
#[inline]
pub fn sample_visible_wavelength_with_pdf(u: f32) -> (f32, f32) {
    let y = VISIBLE_Y0 - VISIBLE_Y_SLOPE * u;
    let atanh = 0.5 * crate::fastexp::ln_f32((1.0 + y) / (1.0 - y));
    let lambda = (VISIBLE_CENTRE - VISIBLE_INV_K * atanh).clamp(LAMBDA_MIN, LAMBDA_MAX);
    (lambda, VISIBLE_PDF_NORM * (1.0 - y * y))
}

// The constants of the visible-range inverse CDF, shared by the scalar and four-lane versions.
const VISIBLE_Y0: f32 = 0.856_910_6;
const VISIBLE_Y_SLOPE: f32 = 1.827_502;
/// nm.
const VISIBLE_CENTRE: f32 = 538.0;
/// 1 / 0.0072, nm.
const VISIBLE_INV_K: f32 = 138.888_89;
/// nm⁻¹.
const VISIBLE_PDF_NORM: f32 = 0.003_939_804_2;

impl SampledWavelengths {
    /// Four wavelengths from one uniform number: the hero λ₀ from `u`, the others from
    /// `u + i/4 (mod 1)`, each through the visible-range inverse CDF (stratified over the pdf).
    pub fn sample_visible(u: f32) -> Self {
        // `sample_visible_wavelength_with_pdf` four lanes wide (the same operations, so the
        // same values).
        let up = Vec4::splat(u) + Vec4::new(0.0, 0.25, 0.5, 0.75);
        let up = Vec4::select(up.cmpge(Vec4::ONE), up - Vec4::ONE, up);
        let y = Vec4::splat(VISIBLE_Y0) - Vec4::splat(VISIBLE_Y_SLOPE) * up;
        let ratio = (Vec4::ONE + y) / (Vec4::ONE - y);
        let atanh =
            Vec4::splat(0.5) * Vec4::from_array(ratio.to_array().map(crate::fastexp::ln_f32));
        let lambda = (Vec4::splat(VISIBLE_CENTRE) - Vec4::splat(VISIBLE_INV_K) * atanh)
            .max(Vec4::splat(LAMBDA_MIN))
            .min(Vec4::splat(LAMBDA_MAX));
        let pdf = Vec4::splat(VISIBLE_PDF_NORM) * (Vec4::ONE - y * y);
        Self {
            lambda: lambda.to_array(),
            pdf: pdf.to_array(),
        }
    }

    /// Four wavelengths spaced uniformly over 360–830 nm from `u` (pdf 1/470 each).
    pub fn sample_uniform(u: f32) -> Self {
        let range = LAMBDA_MAX - LAMBDA_MIN;
        let mut lambda = [0.0; N_WAVELENGTHS];
        for (i, l) in lambda.iter_mut().enumerate() {
            let mut up = u + i as f32 / N_WAVELENGTHS as f32;
            if up >= 1.0 {
                up -= 1.0;
            }
            *l = LAMBDA_MIN + up * range;
        }
        Self {
            lambda,
            pdf: [1.0 / range; N_WAVELENGTHS],
        }
    }

    /// The hero wavelength in nm.
    #[inline]
    pub fn hero(&self) -> f32 {
        self.lambda[0]
    }

    /// True once [`Self::terminate_secondary`] has been called.
    #[inline]
    pub fn secondary_terminated(&self) -> bool {
        self.pdf[1..].iter().all(|&p| p == 0.0)
    }

    /// Keeps only the hero wavelength (for events whose direction depends on λ, e.g. dispersion):
    /// the secondary pdfs become 0 and the hero's is divided by N, so the estimator stays unbiased.
    pub fn terminate_secondary(&mut self) {
        if self.secondary_terminated() {
            return;
        }
        for p in &mut self.pdf[1..] {
            *p = 0.0;
        }
        self.pdf[0] /= N_WAVELENGTHS as f32;
    }

    /// The pdfs as a spectrum.
    #[inline]
    pub fn pdf(&self) -> SampledSpectrum {
        SampledSpectrum(self.pdf)
    }

    /// Converts a spectral radiance sample at these wavelengths to CIE XYZ: the Monte Carlo
    /// estimate (1/N) Σ x̄(λᵢ) L(λᵢ) / p(λᵢ), normalised by ∫ȳ as Mitsuba 3 does.
    pub fn to_xyz(&self, l: SampledSpectrum) -> [f32; 3] {
        let t = self.xyz_terms(l);
        ((t[0] + t[1] + t[2] + t[3]) / (N_WAVELENGTHS as f32 * CIE_Y_INTEGRAL))
            .truncate()
            .to_array()
    }

    /// [`Self::to_xyz`] of each wavelength's part of `l` alone (zero for a terminated
    /// wavelength): the four sum to `to_xyz(l)`.
    pub fn to_xyz_each(&self, l: SampledSpectrum) -> [[f32; 3]; N_WAVELENGTHS] {
        self.xyz_terms(l).map(|t| {
            (t / (N_WAVELENGTHS as f32 * CIE_Y_INTEGRAL))
                .truncate()
                .to_array()
        })
    }

    /// (x̄, ȳ, z̄, 0)(λᵢ) L(λᵢ) / p(λᵢ) per wavelength; a terminated wavelength (pdf 0)
    /// contributes nothing, whatever its value.
    #[inline]
    fn xyz_terms(&self, l: SampledSpectrum) -> [Vec4; N_WAVELENGTHS] {
        let pdf = Vec4::from_array(self.pdf);
        let w = Vec4::select(
            pdf.cmpne(Vec4::ZERO),
            Vec4::from_array(l.0) / pdf,
            Vec4::ZERO,
        )
        .to_array();
        let b = xyz_bar4(self.lambda);
        std::array::from_fn(|i| b[i] * w[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_pdf_integrates_to_one() {
        let n = 47_000;
        let h = (LAMBDA_MAX - LAMBDA_MIN) as f64 / n as f64;
        let s: f64 = (0..n)
            .map(|i| visible_wavelengths_pdf(LAMBDA_MIN + ((i as f64 + 0.5) * h) as f32) as f64 * h)
            .sum();
        assert!((s - 1.0).abs() < 1e-4, "∫p = {s}");
    }

    #[test]
    fn inverse_cdf_covers_the_range() {
        assert!((sample_visible_wavelength(0.0) - LAMBDA_MIN).abs() < 0.1);
        assert!((sample_visible_wavelength(1.0) - LAMBDA_MAX).abs() < 0.1);
        for k in 0..100 {
            let (l, p) = sample_visible_wavelength_with_pdf((k as f32 + 0.5) / 100.0);
            assert!(
                (p / visible_wavelengths_pdf(l) - 1.0).abs() < 1e-4,
                "λ {l}: {p}"
            );
        }
    }

    /// χ² goodness of fit of the wavelength sampler against its pdf.
    #[test]
    fn wavelength_sampler_chi2() {
        let bins = 47;
        let n = 200_000usize;
        let mut hist = vec![0f64; bins];
        let width = (LAMBDA_MAX - LAMBDA_MIN) / bins as f32;
        for k in 0..n / N_WAVELENGTHS {
            let u = (k as f64 + 0.5) as f32 / (n / N_WAVELENGTHS) as f32;
            // Use a scrambled sequence so the test is not trivially stratified.
            let u = (u * 7919.0).fract();
            let wl = SampledWavelengths::sample_visible(u);
            for l in wl.lambda {
                let b = (((l - LAMBDA_MIN) / width) as usize).min(bins - 1);
                hist[b] += 1.0;
            }
        }
        let mut chi2 = 0.0;
        for (b, &obs) in hist.iter().enumerate() {
            let a = LAMBDA_MIN + b as f32 * width;
            let m = 64;
            let p: f64 = (0..m)
                .map(|j| visible_wavelengths_pdf(a + (j as f32 + 0.5) * width / m as f32) as f64)
                .sum::<f64>()
                * (width / m as f32) as f64;
            let e = p * n as f64;
            chi2 += (obs - e) * (obs - e) / e;
        }
        // 46 degrees of freedom: the 0.999 quantile is about 81.
        assert!(chi2 < 81.0, "χ² = {chi2}");
    }

    /// The four-lane `sample_visible` gives the scalar inverse CDF's values bit for bit.
    #[test]
    fn sample_visible_matches_scalar() {
        let mut rng = crate::sampler::Pcg32::new(11, 5);
        let us = (0..20_000).map(|_| rng.uniform()).chain([
            0.0,
            0.25,
            0.5,
            0.75,
            0.25f32.next_down(),
            1.0f32.next_down(),
        ]);
        for u in us {
            let wl = SampledWavelengths::sample_visible(u);
            for i in 0..N_WAVELENGTHS {
                let mut up = u + i as f32 / N_WAVELENGTHS as f32;
                if up >= 1.0 {
                    up -= 1.0;
                }
                let (l, p) = sample_visible_wavelength_with_pdf(up);
                assert_eq!(wl.lambda[i].to_bits(), l.to_bits(), "u {u} lane {i}");
                assert_eq!(wl.pdf[i].to_bits(), p.to_bits(), "u {u} lane {i}");
            }
        }
    }

    /// `to_xyz` gives the per-wavelength sum of x̄ L / p bit for bit, terminated wavelengths
    /// and wavelengths outside the CMF table included.
    #[test]
    fn to_xyz_matches_per_wavelength_sum() {
        let reference = |wl: &SampledWavelengths, l: SampledSpectrum| {
            let mut xyz = [0.0f32; 3];
            for i in 0..N_WAVELENGTHS {
                if wl.pdf[i] == 0.0 {
                    continue;
                }
                let w = l.0[i] / wl.pdf[i];
                let b = super::super::cie::xyz_bar(wl.lambda[i]);
                for c in 0..3 {
                    xyz[c] += b[c] * w;
                }
            }
            xyz.map(|c| c / (N_WAVELENGTHS as f32 * CIE_Y_INTEGRAL))
        };
        let mut rng = crate::sampler::Pcg32::new(13, 1);
        for k in 0..20_000 {
            let mut wl = SampledWavelengths::sample_visible(rng.uniform());
            if k % 5 == 0 {
                wl.lambda[1] = 300.0 + 600.0 * rng.uniform();
                wl.lambda[2] = [LAMBDA_MIN, LAMBDA_MAX, 829.5, 360.5][k % 4];
            }
            if k % 7 == 0 {
                wl.terminate_secondary();
            }
            let l = SampledSpectrum::from_fn(|_| 10.0 * rng.uniform() - 1.0);
            let (got, want) = (wl.to_xyz(l), reference(&wl, l));
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "{wl:?} {l:?}"
            );
        }
    }

    #[test]
    fn terminate_secondary_moves_weight_to_hero() {
        let mut wl = SampledWavelengths::sample_visible(0.3);
        let p0 = wl.pdf[0];
        wl.terminate_secondary();
        assert_eq!(wl.pdf[0], p0 / 4.0);
        assert!(wl.secondary_terminated());
    }
}
