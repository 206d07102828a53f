//! Warps from the unit square to directions and points, and discrete / piecewise-constant
//! distributions. Each warp has its pdf beside it; the χ² tests below check them against
//! each other.

use crate::fastexp::cos_sin_quarter;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Cosine-weighted hemisphere around +z (the lecture, slide 5): pdf = cos θ / π.
/// Malley's method through the concentric disk, so strata stay compact.
#[inline]
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = concentric_disk(u);
    let z = (1.0 - d.x * d.x - d.y * d.y).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`cosine_hemisphere`] per steradian.
#[inline]
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * FRAC_1_PI
}

/// Uniform point on the unit disk (Shirley & Chiu 1997 concentric map): pdf = 1/π.
#[inline]
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    // θ = π/4 · o.y/o.x, or π/2 − π/4 · o.x/o.y, whose cosine and sine are the sine and
    // cosine of π/4 · o.x/o.y: either way one angle in [−π/4, π/4].
    if o.x.abs() > o.y.abs() {
        let (c, s) = cos_sin_quarter(PI / 4.0 * (o.y / o.x));
        o.x * Vec2::new(c, s)
    } else {
        let (c, s) = cos_sin_quarter(PI / 4.0 * (o.x / o.y));
        o.y * Vec2::new(s, c)
    }
}

/// Uniform direction on the unit sphere: pdf = 1/(4π).
#[inline]
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (sin_phi, cos_phi) = crate::fastexp::sin_cos_turn(u.y);
    Vec3::new(r * cos_phi, r * sin_phi, z)
}

/// Density of [`uniform_sphere`].
pub const UNIFORM_SPHERE_PDF: f32 = 1.0 / (4.0 * PI);

/// Uniform direction in the cone of half-angle acos(`cos_max`) around +z: pdf = 1/(2π(1 − cos_max)).
#[inline]
pub fn uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let cos_theta = (1.0 - u.x) + u.x * cos_max;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = crate::fastexp::sin_cos_turn(u.y);
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// Density of [`uniform_cone`].
#[inline]
pub fn uniform_cone_pdf(cos_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_max))
}

/// Uniform barycentric coordinates (b0, b1, b2) on a triangle (the lecture, slide 5):
/// b0 = 1 − √ξ₁, b1 = (1 − ξ₂)√ξ₁, b2 = ξ₂√ξ₁.
#[inline]
pub fn uniform_triangle(u: Vec2) -> [f32; 3] {
    let s = u.x.sqrt();
    let b1 = (1.0 - u.y) * s;
    let b2 = u.y * s;
    [1.0 - b1 - b2, b1, b2]
}

/// Power heuristic with β = 2 (Veach 1997, eq. 9.13), as Mitsuba 3 and pbrt use.
#[inline]
pub fn power_heuristic(pdf_a: f32, pdf_b: f32) -> f32 {
    let a = pdf_a * pdf_a;
    let b = pdf_b * pdf_b;
    if a == 0.0 {
        0.0
    } else if a.is_infinite() {
        1.0
    } else {
        a / (a + b)
    }
}

/// A piecewise-constant density over [0, 1) with `n` equal cells, sampled by inverting its CDF.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    cdf: Vec<f32>,
    integral: f32,
}

impl Distribution1D {
    /// From non-negative cell values (negative or non-finite values count as 0). An all-zero
    /// function becomes uniform, so that sampling stays defined.
    pub fn new(func: &[f32]) -> Self {
        let n = func.len().max(1);
        let func: Vec<f32> = if func.is_empty() {
            vec![1.0]
        } else {
            func.iter()
                .map(|&v| if v.is_finite() && v > 0.0 { v } else { 0.0 })
                .collect()
        };
        let mut cdf = vec![0.0f32; n + 1];
        let mut acc = 0.0f64;
        for i in 0..n {
            acc += func[i] as f64 / n as f64;
            cdf[i + 1] = acc as f32;
        }
        let integral = acc as f32;
        if integral > 0.0 {
            for c in &mut cdf[1..] {
                *c /= integral;
            }
        } else {
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f32 / n as f32;
            }
        }
        cdf[n] = 1.0;
        Self {
            func,
            cdf,
            integral,
        }
    }
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.func.len()
    }
    /// True when there are no cells (never: an empty input makes one uniform cell).
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }
    /// ∫ f over [0, 1].
    pub fn integral(&self) -> f32 {
        self.integral
    }
    /// Samples a continuous x ∈ [0, 1); returns (x, pdf(x), cell index).
    #[inline]
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let n = self.func.len();
        let i = (self.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
        let width = self.cdf[i + 1] - self.cdf[i];
        let du = if width > 0.0 {
            (u - self.cdf[i]) / width
        } else {
            0.5
        };
        let x = ((i as f32 + du.clamp(0.0, 1.0)) / n as f32).min(1.0 - f32::EPSILON / 2.0);
        (x, self.pdf_cell(i), i)
    }
    /// Samples a cell with probability proportional to its value; returns (index, probability).
    #[inline]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32) {
        let n = self.func.len();
        let i = (self.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
        (i, self.pmf(i))
    }
    /// As [`Self::sample_discrete`], and also returns `u` rescaled to [0, 1) within the chosen
    /// cell, so one number can drive a discrete and a continuous choice.
    #[inline]
    pub fn sample_discrete_remapped(&self, u: f32) -> (usize, f32, f32) {
        let (i, pmf) = self.sample_discrete(u);
        let rest = if pmf > 0.0 {
            ((u - self.cdf[i]) / pmf).clamp(0.0, crate::sampler::ONE_MINUS_EPSILON)
        } else {
            0.5
        };
        (i, pmf, rest)
    }
    /// Probability of cell `i` in [`Self::sample_discrete`].
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        self.cdf[i + 1] - self.cdf[i]
    }
    /// Continuous density in cell `i`.
    #[inline]
    pub fn pdf_cell(&self, i: usize) -> f32 {
        if self.integral > 0.0 {
            self.func[i] / self.integral
        } else {
            1.0
        }
    }
}

/// A piecewise-constant density on [0, 1)² (rows of conditional 1-D densities), e.g. an
/// environment map's luminance × sin θ.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    conditional: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// `func` is row-major with `nu` columns and `nv` rows.
    pub fn new(func: &[f32], nu: usize, nv: usize) -> Self {
        let conditional: Vec<_> = (0..nv)
            .map(|v| Distribution1D::new(&func[v * nu..(v + 1) * nu]))
            .collect();
        let marg: Vec<f32> = conditional.iter().map(|c| c.integral()).collect();
        Self {
            conditional,
            marginal: Distribution1D::new(&marg),
        }
    }
    /// Samples (u, v) ∈ [0, 1)²; returns the point and its density.
    #[inline]
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, iv) = self.marginal.sample_continuous(u.y);
        let (x, pdf_u, _) = self.conditional[iv].sample_continuous(u.x);
        (Vec2::new(x, v), pdf_u * pdf_v)
    }
    /// Density at (u, v).
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let nv = self.conditional.len();
        let iv = ((p.y * nv as f32) as usize).min(nv - 1);
        let c = &self.conditional[iv];
        let iu = ((p.x * c.len() as f32) as usize).min(c.len() - 1);
        if self.marginal.integral() > 0.0 {
            c.func[iu] / self.marginal.integral()
        } else {
            1.0
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// χ² test of a direction sampler against its pdf on a (cos θ, φ) grid of the sphere.
    /// Cells with expected counts below 5 are pooled, as in Mitsuba's chi2 module.
    pub fn chi2_sphere(
        sample: impl Fn(Vec2) -> Option<Vec3>,
        pdf: impl Fn(Vec3) -> f32,
        n_samples: usize,
        seed: u64,
    ) -> (f64, usize) {
        let (nt, np) = (16usize, 32usize);
        let mut hist = vec![0f64; nt * np];
        let mut rng = Pcg32::new(seed, 7);
        let cell = |d: Vec3| {
            let t = (((1.0 - d.z.clamp(-1.0, 1.0)) / 2.0) * nt as f32) as usize;
            let mut phi = d.y.atan2(d.x);
            if phi < 0.0 {
                phi += 2.0 * PI;
            }
            let p = ((phi / (2.0 * PI)) * np as f32) as usize;
            t.min(nt - 1) * np + p.min(np - 1)
        };
        for _ in 0..n_samples {
            if let Some(d) = sample(Vec2::new(rng.uniform(), rng.uniform())) {
                hist[cell(d)] += 1.0;
            }
        }
        // Expected counts by midpoint integration of the pdf over each cell; cells where the
        // pdf varies (edges of a cone, peaks) are integrated again on a much finer grid.
        let cell_integral = |t: usize, p: usize, sub: usize| {
            let (mut acc, mut lo, mut hi) = (0.0f64, f64::INFINITY, 0.0f64);
            for i in 0..sub {
                for j in 0..sub {
                    let z = 1.0 - 2.0 * (t as f64 + (i as f64 + 0.5) / sub as f64) / nt as f64;
                    let phi =
                        2.0 * PI as f64 * (p as f64 + (j as f64 + 0.5) / sub as f64) / np as f64;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let v = f64::from(pdf(Vec3::new(
                        (r * phi.cos()) as f32,
                        (r * phi.sin()) as f32,
                        z as f32,
                    )));
                    acc += v;
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            (acc / (sub * sub) as f64, hi - lo > 1e-3 * hi)
        };
        let mut expected = vec![0f64; nt * np];
        let area = 4.0 * PI as f64 / (nt * np) as f64;
        for (t, row) in expected.chunks_mut(np).enumerate() {
            for (p, e) in row.iter_mut().enumerate() {
                let (mut mean, varies) = cell_integral(t, p, 8);
                if varies {
                    mean = cell_integral(t, p, 128).0;
                }
                *e = mean * area * n_samples as f64;
            }
        }
        chi2_from(&hist, &expected)
    }

    /// Pearson's χ² with pooling of low-expectation cells; returns (χ², degrees of freedom).
    pub fn chi2_from(obs: &[f64], exp: &[f64]) -> (f64, usize) {
        let mut idx: Vec<usize> = (0..obs.len()).collect();
        idx.sort_by(|&a, &b| exp[a].partial_cmp(&exp[b]).unwrap());
        let (mut chi2, mut dof) = (0.0, 0usize);
        let (mut po, mut pe) = (0.0, 0.0);
        for i in idx {
            if exp[i] == 0.0 {
                assert!(obs[i] == 0.0, "samples fell in a cell of zero density");
                continue;
            }
            if exp[i] < 5.0 {
                po += obs[i];
                pe += exp[i];
                if pe >= 5.0 {
                    chi2 += (po - pe) * (po - pe) / pe;
                    dof += 1;
                    po = 0.0;
                    pe = 0.0;
                }
                continue;
            }
            chi2 += (obs[i] - exp[i]) * (obs[i] - exp[i]) / exp[i];
            dof += 1;
        }
        if pe > 0.0 {
            chi2 += (po - pe) * (po - pe) / pe;
            dof += 1;
        }
        (chi2, dof.saturating_sub(1))
    }

    /// Upper 1e-4 quantile of χ²(k), by the Wilson–Hilferty approximation.
    pub fn chi2_threshold(dof: usize) -> f64 {
        let k = dof as f64;
        let z = 3.719; // standard normal quantile at 1 − 1e-4
        k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3)
    }

    pub fn assert_chi2(sample: impl Fn(Vec2) -> Option<Vec3>, pdf: impl Fn(Vec3) -> f32) {
        let (chi2, dof) = chi2_sphere(sample, pdf, 1_000_000, 1);
        let thr = chi2_threshold(dof);
        assert!(
            chi2 < thr,
            "χ² = {chi2:.1} with {dof} dof (threshold {thr:.1})"
        );
    }

    /// ∫ pdf dω over the sphere, by a fine midpoint rule.
    pub fn integrate_sphere(pdf: impl Fn(Vec3) -> f32) -> f64 {
        let (nt, np) = (512, 1024);
        let mut acc = 0.0f64;
        for t in 0..nt {
            let z = 1.0 - 2.0 * (t as f32 + 0.5) / nt as f32;
            let r = (1.0 - z * z).max(0.0).sqrt();
            for p in 0..np {
                let phi = 2.0 * PI * (p as f32 + 0.5) / np as f32;
                acc += pdf(Vec3::new(r * phi.cos(), r * phi.sin(), z)) as f64;
            }
        }
        acc * 4.0 * PI as f64 / (nt * np) as f64
    }

    #[test]
    fn cosine_hemisphere_chi2_and_normalisation() {
        assert_chi2(
            |u| Some(cosine_hemisphere(u)),
            |d| cosine_hemisphere_pdf(d.z),
        );
        let i = integrate_sphere(|d| cosine_hemisphere_pdf(d.z));
        assert!((i - 1.0).abs() < 1e-3, "{i}");
    }

    #[test]
    fn uniform_sphere_chi2() {
        assert_chi2(|u| Some(uniform_sphere(u)), |_| UNIFORM_SPHERE_PDF);
    }

    #[test]
    fn uniform_cone_chi2_and_normalisation() {
        for cos_max in [0.875f32, 0.5, -0.5] {
            let pdf = move |d: Vec3| {
                if d.z >= cos_max {
                    uniform_cone_pdf(cos_max)
                } else {
                    0.0
                }
            };
            assert_chi2(|u| Some(uniform_cone(u, cos_max)), pdf);
            let i = integrate_sphere(pdf);
            assert!((i - 1.0).abs() < 5e-3, "cos_max {cos_max}: {i}");
        }
    }

    /// Uniformity of triangle sampling: χ² over a grid of the triangle's barycentric domain.
    #[test]
    fn uniform_triangle_chi2() {
        let n = 16usize;
        let mut hist = vec![0f64; n * n];
        let mut rng = Pcg32::new(3, 1);
        let m = 500_000;
        for _ in 0..m {
            let b = uniform_triangle(Vec2::new(rng.uniform(), rng.uniform()));
            assert!(b.iter().all(|&x| (-1e-6..=1.0 + 1e-6).contains(&x)));
            let (i, j) = ((b[1] * n as f32) as usize, (b[2] * n as f32) as usize);
            hist[i.min(n - 1) * n + j.min(n - 1)] += 1.0;
        }
        // Expected: the area of each grid cell inside b1 + b2 ≤ 1, over the triangle's area ½.
        let mut exp = vec![0f64; n * n];
        let s = 32;
        for i in 0..n {
            for j in 0..n {
                let mut inside = 0;
                for a in 0..s {
                    for b in 0..s {
                        let x = (i as f64 + (a as f64 + 0.5) / s as f64) / n as f64;
                        let y = (j as f64 + (b as f64 + 0.5) / s as f64) / n as f64;
                        if x + y <= 1.0 {
                            inside += 1;
                        }
                    }
                }
                exp[i * n + j] = inside as f64 / (s * s) as f64 / (n * n) as f64 * 2.0 * m as f64;
            }
        }
        let (chi2, dof) = chi2_from(&hist, &exp);
        assert!(chi2 < chi2_threshold(dof) * 1.05, "χ² = {chi2} ({dof} dof)");
    }

    #[test]
    fn concentric_disk_is_uniform() {
        let n = 16;
        let mut hist = vec![0f64; n * n];
        let mut rng = Pcg32::new(5, 1);
        let m = 400_000;
        for _ in 0..m {
            let d = concentric_disk(Vec2::new(rng.uniform(), rng.uniform()));
            let r2 = d.length_squared();
            assert!(r2 <= 1.0 + 1e-5);
            let mut phi = d.y.atan2(d.x);
            if phi < 0.0 {
                phi += 2.0 * PI;
            }
            let (i, j) = (
                (r2 * n as f32) as usize,
                (phi / (2.0 * PI) * n as f32) as usize,
            );
            hist[i.min(n - 1) * n + j.min(n - 1)] += 1.0;
        }
        let exp = vec![m as f64 / (n * n) as f64; n * n];
        let (chi2, dof) = chi2_from(&hist, &exp);
        assert!(chi2 < chi2_threshold(dof), "χ² = {chi2}");
    }

    #[test]
    fn distribution_1d_sampling_matches_function() {
        let f = [1.0, 0.0, 3.0, 6.0];
        let d = Distribution1D::new(&f);
        assert!((d.integral() - 2.5).abs() < 1e-6);
        let mut counts = [0f64; 4];
        let mut rng = Pcg32::new(9, 2);
        let m = 200_000;
        for _ in 0..m {
            let (x, pdf, i) = d.sample_continuous(rng.uniform());
            assert!((0.0..1.0).contains(&x));
            assert_eq!(i, (x * 4.0) as usize);
            assert!((pdf - f[i] / 2.5).abs() < 1e-5);
            counts[i] += 1.0;
        }
        let exp: Vec<f64> = f.iter().map(|&v| f64::from(v) / 10.0 * m as f64).collect();
        let (chi2, dof) = chi2_from(&counts, &exp);
        assert!(chi2 < chi2_threshold(dof), "χ² = {chi2}");
        assert_eq!(d.sample_discrete(0.05).0, 0);
        assert!((d.pmf(3) - 0.6).abs() < 1e-6);
    }

    #[test]
    fn distribution_2d_pdf_integrates_to_one() {
        let (nu, nv) = (8, 4);
        let f: Vec<f32> = (0..nu * nv).map(|i| ((i * 7) % 5) as f32).collect();
        let d = Distribution2D::new(&f, nu, nv);
        let mut acc = 0.0;
        let s = 64;
        for i in 0..s {
            for j in 0..s {
                acc += d.pdf(Vec2::new(
                    (i as f32 + 0.5) / s as f32,
                    (j as f32 + 0.5) / s as f32,
                ));
            }
        }
        assert!((acc / (s * s) as f32 - 1.0).abs() < 1e-4);
        let mut rng = Pcg32::new(1, 1);
        for _ in 0..1000 {
            let (p, pdf) = d.sample(Vec2::new(rng.uniform(), rng.uniform()));
            assert!((d.pdf(p) - pdf).abs() < 1e-4 * pdf.max(1.0));
        }
    }
}
