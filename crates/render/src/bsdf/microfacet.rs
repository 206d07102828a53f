//! Microfacet normal distributions (Beckmann and GGX / Trowbridge–Reitz, anisotropic), Smith's
//! separable shadowing–masking, and sampling of all normals or of the visible ones, as used by
//! Mitsuba 3's rough BSDFs (Walter et al. 2007; Heitz 2014 "Understanding the masking-shadowing
//! function"). Local frame: the macro-normal is +z, α_u along x, α_v along y.

use crate::texture::{ShadingContext, Texture};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// The shape of the microfacet slope distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetType {
    /// Gaussian slopes (Beckmann & Spizzichino 1963); Mitsuba's default.
    Beckmann,
    /// Long-tailed GGX / Trowbridge–Reitz (Walter et al. 2007).
    Ggx,
}

/// A microfacet distribution with roughness α_u (along x) and α_v (along y), both ≥ 10⁻⁴ as in
/// Mitsuba. α is the RMS slope √2·σ for Beckmann and the GGX width parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetDistribution {
    /// Beckmann or GGX.
    pub kind: MicrofacetType,
    /// Roughness along the tangent (x), dimensionless.
    pub alpha_u: f32,
    /// Roughness along the bitangent (y), dimensionless.
    pub alpha_v: f32,
}

const INV_SQRT_PI: f32 = 0.564_189_6;

/// Textured roughness (Mitsuba's `alpha`, or `alpha_u` and `alpha_v`, given as textures): the
/// textures' scalar values at the hit (a bitmap's luminance) replace α_u and α_v.
#[derive(Clone, Debug)]
pub struct AlphaTextures {
    /// α along the tangent (x), dimensionless.
    pub alpha_u: Texture,
    /// α along the bitangent (y), dimensionless.
    pub alpha_v: Texture,
}

impl MicrofacetDistribution {
    /// A distribution of `kind` with roughness (α_u, α_v), clamped to ≥ 10⁻⁴ (Mitsuba).
    pub fn new(kind: MicrofacetType, alpha_u: f32, alpha_v: f32) -> Self {
        Self {
            kind,
            alpha_u: alpha_u.max(1e-4),
            alpha_v: alpha_v.max(1e-4),
        }
    }

    /// This distribution at a hit: its own roughness when `textures` is None, else the
    /// textures' values there (clamped as in [`Self::new`]).
    #[inline]
    pub fn at(&self, textures: Option<&AlphaTextures>, ctx: &ShadingContext) -> Self {
        match textures {
            None => *self,
            Some(t) => Self::new(
                self.kind,
                t.alpha_u.eval_float(ctx),
                t.alpha_v.eval_float(ctx),
            ),
        }
    }

    /// An isotropic distribution (α_u = α_v = `alpha`).
    pub fn isotropic(kind: MicrofacetType, alpha: f32) -> Self {
        Self::new(kind, alpha, alpha)
    }

    /// True when α_u = α_v.
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// The same distribution with both roughnesses multiplied by `s`.
    pub fn scaled(&self, s: f32) -> Self {
        Self::new(self.kind, self.alpha_u * s, self.alpha_v * s)
    }

    /// D(m), the density of micro-normals per unit solid angle and projected macro-area
    /// (∫ D(m) cos θm dωm = 1); 0 for m below the surface.
    #[inline]
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (xu, yv) = (m.x / self.alpha_u, m.y / self.alpha_v);
        let c2 = m.z * m.z;
        let r = match self.kind {
            // D = exp(−tan²θ (cos²φ/α_u² + sin²φ/α_v²)) / (π α_u α_v cos⁴θ) (Walter et al., eq. 25)
            MicrofacetType::Beckmann => {
                (-(xu * xu + yv * yv) / c2).exp() / (PI * self.alpha_u * self.alpha_v * c2 * c2)
            }
            // D = 1 / (π α_u α_v (x²/α_u² + y²/α_v² + z²)²) (Walter et al., eq. 33)
            MicrofacetType::Ggx => {
                let t = xu * xu + yv * yv + c2;
                1.0 / (PI * self.alpha_u * self.alpha_v * t * t)
            }
        };
        if r * m.z > 1e-20 && r.is_finite() {
            r
        } else {
            0.0
        }
    }

    /// Smith's Λ(v) for the direction `v` (Heitz 2014, eqs. 72 and 86), with the roughness
    /// projected on v's azimuth: α² tan²θ = (α_u² x² + α_v² y²)/z².
    #[inline]
    pub fn lambda(&self, v: Vec3) -> f32 {
        let xy = (self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2);
        if xy == 0.0 {
            return 0.0;
        }
        let a2t2 = xy / (v.z * v.z);
        match self.kind {
            // Λ = (−1 + √(1 + α² tan²θ)) / 2
            MicrofacetType::Ggx => 0.5 * ((1.0 + a2t2).sqrt() - 1.0),
            // Λ = (erf(a) − 1)/2 + exp(−a²)/(2a√π), a = 1/(α tanθ)
            MicrofacetType::Beckmann => {
                let a = 1.0 / a2t2.sqrt();
                if a > 8.0 {
                    return 0.0;
                }
                let e = (-a * a).exp();
                (0.5 * e * INV_SQRT_PI / a - 0.5 * erfc_scaled(a) * e).max(0.0)
            }
        }
    }

    /// Smith's masking G1(v, m) = 1/(1 + Λ(v)), 0 when v sees the back of m or m the back of
    /// the macro-surface (Mitsuba's orientation rule: (v·m)(v·n) ≤ 0 ⇒ 0).
    #[inline]
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(v))
    }

    /// Separable shadowing–masking G(wi, wo, m) = G1(wi, m) G1(wo, m), as Mitsuba 3.
    #[inline]
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// Samples a normal from the distribution of normals visible from `wi` (wi.z > 0),
    /// D_wi(m) = G1(wi, m) max(0, wi·m) D(m) / cos θi (Heitz & d'Eon 2014): for GGX by
    /// Heitz 2018 "Sampling the GGX Distribution of Visible Normals", for Beckmann by the
    /// stretch–sample–unstretch method with Jakob's (2014) numerical inversion, as Mitsuba 3.
    pub fn sample_visible(&self, wi: Vec3, u: Vec2) -> Vec3 {
        match self.kind {
            MicrofacetType::Ggx => {
                // Heitz 2018, listing 1: stretch, sample a projected hemisphere, unstretch.
                let vh = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
                let lensq = vh.x * vh.x + vh.y * vh.y;
                let t1 = if lensq > 0.0 {
                    Vec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt()
                } else {
                    Vec3::X
                };
                let t2 = vh.cross(t1);
                let r = u.x.sqrt();
                let (sp, cp) = crate::fastexp::sin_cos_turn(u.y);
                let p1 = r * cp;
                let s = 0.5 * (1.0 + vh.z);
                let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * sp;
                let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
                Vec3::new(self.alpha_u * nh.x, self.alpha_v * nh.y, nh.z.max(1e-6)).normalize()
            }
            MicrofacetType::Beckmann => {
                // Stretch wi to the α = 1 configuration (Heitz & d'Eon 2014, §4).
                let ws = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
                let r = (ws.x * ws.x + ws.y * ws.y).sqrt();
                let (sin_phi, cos_phi) = if r > 0.0 {
                    (ws.y / r, ws.x / r)
                } else {
                    (0.0, 1.0)
                };
                let slope = beckmann_visible_slope_11(ws.z, u);
                // Rotate back to wi's azimuth and unstretch.
                let sx = (cos_phi * slope.x - sin_phi * slope.y) * self.alpha_u;
                let sy = (sin_phi * slope.x + cos_phi * slope.y) * self.alpha_v;
                Vec3::new(-sx, -sy, 1.0).normalize()
            }
        }
    }

    /// Density of [`Self::sample_visible`] per solid angle of m.
    #[inline]
    pub fn pdf_visible(&self, wi: Vec3, m: Vec3) -> f32 {
        if wi.z <= 0.0 {
            return 0.0;
        }
        self.g1(wi, m) * wi.dot(m).max(0.0) * self.d(m) / wi.z
    }

    /// Samples a normal with density D(m) cos θm (all normals, Walter et al. 2007, eqs. 28, 35),
    /// the azimuth from the anisotropic marginal tan φ = (α_v/α_u) tan 2πu.
    pub fn sample_all(&self, u: Vec2) -> Vec3 {
        let (s, c) = crate::fastexp::sin_cos_turn(u.y);
        let phi = (self.alpha_v * s).atan2(self.alpha_u * c);
        let (sp, cp) = phi.sin_cos();
        let alpha2 = 1.0 / ((cp / self.alpha_u).powi(2) + (sp / self.alpha_v).powi(2));
        let tan2 = match self.kind {
            MicrofacetType::Beckmann => -alpha2 * (1.0 - u.x).ln(),
            MicrofacetType::Ggx => alpha2 * u.x / (1.0 - u.x),
        };
        let cos_t = 1.0 / (1.0 + tan2).sqrt();
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        Vec3::new(cp * sin_t, sp * sin_t, cos_t)
    }

    /// Density of [`Self::sample_all`]: D(m) cos θm.
    #[inline]
    pub fn pdf_all(&self, m: Vec3) -> f32 {
        self.d(m) * m.z.max(0.0)
    }

    /// Samples a normal, visible from `wi` if `visible` (Mitsuba's `sample_visible`), and
    /// returns it with its solid-angle density.
    #[inline]
    pub fn sample(&self, wi: Vec3, u: Vec2, visible: bool) -> (Vec3, f32) {
        let m = if visible {
            self.sample_visible(wi, u)
        } else {
            self.sample_all(u)
        };
        (m, self.pdf(wi, m, visible))
    }

    /// Density of [`Self::sample`].
    #[inline]
    pub fn pdf(&self, wi: Vec3, m: Vec3, visible: bool) -> f32 {
        if visible {
            self.pdf_visible(wi, m)
        } else {
            self.pdf_all(m)
        }
    }
}

/// Slopes of visible normals for α = 1 seen from cos θ = `cos_theta_i`: Jakob 2014, "An
/// Improved Visible Normal Sampling Routine for the Beckmann Distribution" (the routine of
/// Mitsuba 3): invert the marginal CDF of the x-slope by Newton steps in the erf domain, the
/// y-slope is Gaussian.
fn beckmann_visible_slope_11(cos_theta_i: f32, u: Vec2) -> Vec2 {
    let tan_t = (1.0 - cos_theta_i * cos_theta_i).max(0.0).sqrt() / cos_theta_i;
    let cot_t = 1.0 / tan_t;
    let maxval = erf(cot_t);
    let u = u.clamp(Vec2::splat(1e-6), Vec2::splat(1.0 - 1e-6));
    // Initial guess: the exact solution at θ = 90°.
    let mut x = maxval - (maxval + 1.0) * erf((-u.x.ln()).sqrt());
    // Normalisation of the CDF: 1 + erf(cot θ) + tan θ exp(−cot²θ)/√π.
    let target = u.x * (1.0 + maxval + INV_SQRT_PI * tan_t * (-cot_t * cot_t).exp());
    for _ in 0..3 {
        let slope = erfinv(x);
        let value = 1.0 + x + INV_SQRT_PI * tan_t * (-slope * slope).exp() - target;
        let derivative = 1.0 - slope * tan_t;
        x -= value / derivative;
    }
    Vec2::new(erfinv(x), erfinv(2.0 * u.y - 1.0))
}

/// erfc(x)·exp(x²) for x ≥ 0 (Abramowitz & Stegun 7.1.26, |error of erf| ≤ 1.5·10⁻⁷).
#[inline]
fn erfc_scaled(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    t * (0.254_829_6
        + t * (-0.284_496_74 + t * (1.421_413_7 + t * (-1.453_152_1 + t * 1.061_405_4))))
}

/// The error function (Abramowitz & Stegun 7.1.26).
#[inline]
pub(crate) fn erf(x: f32) -> f32 {
    let a = x.abs();
    let r = 1.0 - erfc_scaled(a) * (-a * a).exp();
    r.copysign(x)
}

/// The inverse error function on (−1, 1) (Giles 2010, "Approximating the erfinv function",
/// single-precision version).
#[inline]
pub(crate) fn erfinv(x: f32) -> f32 {
    let mut w = -((1.0 - x) * (1.0 + x)).ln();
    let p = if w < 5.0 {
        w -= 2.5;
        let mut p = 2.810_226_4e-8;
        for c in [
            3.432_739_4e-7,
            -3.523_387_7e-6,
            -4.391_506_5e-6,
            2.185_808_7e-4,
            -1.253_725e-3,
            -4.177_681_6e-3,
            0.246_640_73,
            1.501_409_4,
        ] {
            p = c + p * w;
        }
        p
    } else {
        w = w.sqrt() - 3.0;
        let mut p = -2.002_142_6e-4;
        for c in [
            1.009_505_6e-4,
            1.349_343_2e-3,
            -3.673_428_4e-3,
            5.739_507_7e-3,
            -7.622_461e-3,
            9.438_870_5e-3,
            1.001_674_1,
            2.832_976_8,
        ] {
            p = c + p * w;
        }
        p
    };
    p * x
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::sampling::tests::{chi2_from, chi2_threshold};
    use std::f64::consts::PI as PI64;

    /// χ² of a direction sampler against its pdf on a grid adapted to a lobe around `axis`:
    /// cells uniform in φ and in q with θ = β (exp(kq) − 1), k = ln(1 + π/β), θ the angle from
    /// the axis, so cells grow geometrically from width ≈ β at the axis to the antipode and
    /// narrow lobes (β ≈ α/2) are resolved as well as wide ones. Returns (χ², dof).
    pub(crate) fn chi2_lobe(
        sample: impl Fn(Vec2) -> Option<Vec3>,
        pdf: impl Fn(Vec3) -> f32,
        axis: Vec3,
        beta: f64,
        n_samples: usize,
        seed: u64,
    ) -> (f64, usize) {
        let (nq, np) = (24usize, 24usize);
        let k = (1.0 + PI64 / beta).ln();
        let (t1, t2) = orthonormal(axis);
        let ax = axis.as_dvec3();
        let mut hist = vec![0f64; nq * np];
        let mut rng = Pcg32::new(seed, 11);
        for _ in 0..n_samples {
            let Some(d) = sample(Vec2::new(rng.uniform(), rng.uniform())) else {
                continue;
            };
            let d = d.as_dvec3().normalize();
            let theta = d.dot(ax).clamp(-1.0, 1.0).acos();
            let q = (theta / beta).ln_1p() / k;
            let phi = d.dot(t2).atan2(d.dot(t1)).rem_euclid(2.0 * PI64);
            let (iq, ip) = (
                (q * nq as f64) as usize,
                (phi / (2.0 * PI64) * np as f64) as usize,
            );
            hist[iq.min(nq - 1) * np + ip.min(np - 1)] += 1.0;
        }
        // Mean of pdf · sin θ · dθ/dq over a cell by the midpoint rule on sub × sub points;
        // also whether the integrand varies much (then it is integrated again more finely).
        let cell_mean = |iq: usize, ip: usize, sub: usize| {
            let (mut acc, mut lo, mut hi) = (0.0f64, f64::INFINITY, 0.0f64);
            for a in 0..sub {
                let q = (iq as f64 + (a as f64 + 0.5) / sub as f64) / nq as f64;
                let theta = beta * (k * q).exp_m1();
                let jac = theta.sin().abs() * beta * k * (k * q).exp();
                for b in 0..sub {
                    let phi = 2.0 * PI64 * (ip as f64 + (b as f64 + 0.5) / sub as f64) / np as f64;
                    let d = t1 * (theta.sin() * phi.cos())
                        + t2 * (theta.sin() * phi.sin())
                        + ax * theta.cos();
                    let v = f64::from(pdf(d.as_vec3())) * jac;
                    acc += v;
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            (acc / (sub * sub) as f64, hi - lo > 0.05 * hi || hi == 0.0)
        };
        let cell = (1.0 / nq as f64) * (2.0 * PI64 / np as f64);
        let mut expected = vec![0f64; nq * np];
        for iq in 0..nq {
            for ip in 0..np {
                let (mut mean, varies) = cell_mean(iq, ip, 8);
                if varies {
                    mean = cell_mean(iq, ip, 48).0;
                }
                expected[iq * np + ip] = mean * cell * n_samples as f64;
            }
        }
        chi2_from(&hist, &expected)
    }

    /// ∫ f dω over the sphere on the grid of [`chi2_lobe`] (fine near `axis`, scale β).
    pub(crate) fn integrate_lobe(f: impl Fn(Vec3) -> f32, axis: Vec3, beta: f64) -> f64 {
        let (nq, np) = (600usize, 256usize);
        let k = (1.0 + PI64 / beta).ln();
        let (t1, t2) = orthonormal(axis);
        let ax = axis.as_dvec3();
        let mut acc = 0.0;
        for iq in 0..nq {
            let q = (iq as f64 + 0.5) / nq as f64;
            let theta = beta * (k * q).exp_m1();
            let jac = theta.sin().abs() * beta * k * (k * q).exp();
            for ip in 0..np {
                let phi = 2.0 * PI64 * (ip as f64 + 0.5) / np as f64;
                let d = t1 * (theta.sin() * phi.cos())
                    + t2 * (theta.sin() * phi.sin())
                    + ax * theta.cos();
                acc += f64::from(f(d.as_vec3())) * jac;
            }
        }
        acc * (1.0 / nq as f64) * (2.0 * PI64 / np as f64)
    }

    pub(crate) fn assert_chi2_lobe(
        sample: impl Fn(Vec2) -> Option<Vec3>,
        pdf: impl Fn(Vec3) -> f32,
        axis: Vec3,
        beta: f64,
        what: &str,
    ) {
        let (chi2, dof) = chi2_lobe(sample, pdf, axis, beta, 400_000, 3);
        let thr = chi2_threshold(dof);
        assert!(
            chi2 < thr,
            "{what}: χ² = {chi2:.1}, {dof} dof (threshold {thr:.1})"
        );
    }

    fn orthonormal(n: Vec3) -> (glam::DVec3, glam::DVec3) {
        let n = n.as_dvec3();
        let a = if n.x.abs() > 0.9 {
            glam::DVec3::Y
        } else {
            glam::DVec3::X
        };
        let t1 = n.cross(a).normalize();
        (t1, n.cross(t1))
    }

    /// ∫ f over the upper hemisphere in (θ, φ) with a θ grid fine enough for α = 0.05.
    fn integrate_hemisphere(f: impl Fn(Vec3) -> f32) -> f64 {
        let (nt, np) = (6000, 96);
        let mut acc = 0.0;
        for i in 0..nt {
            let th = (i as f64 + 0.5) / nt as f64 * PI64 / 2.0;
            let (s, c) = th.sin_cos();
            for j in 0..np {
                let ph = (j as f64 + 0.5) / np as f64 * 2.0 * PI64;
                let v = Vec3::new((s * ph.cos()) as f32, (s * ph.sin()) as f32, c as f32);
                acc += f64::from(f(v)) * s;
            }
        }
        acc * (PI64 / 2.0 / nt as f64) * (2.0 * PI64 / np as f64)
    }

    fn distributions() -> Vec<MicrofacetDistribution> {
        let mut v = Vec::new();
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.05, 0.05), (0.2, 0.2), (0.5, 0.5), (1.0, 1.0), (0.1, 0.4)] {
                v.push(MicrofacetDistribution::new(kind, au, av));
            }
        }
        v
    }

    fn incidents() -> [Vec3; 3] {
        [
            Vec3::Z,
            Vec3::new(0.5, 0.3, 0.7).normalize(),
            Vec3::new(-0.95, 0.1, 0.12).normalize(),
        ]
    }

    #[test]
    fn erf_and_erfinv() {
        // erf(0.5) = 0.5204998778, erf(1) = 0.8427007929, erf(2) = 0.9953222650.
        for (x, e) in [
            (0.5f32, 0.520_499_9),
            (1.0, 0.842_700_8),
            (2.0, 0.995_322_3),
        ] {
            assert!((erf(x) - e).abs() < 3e-7 && (erf(-x) + e).abs() < 3e-7);
            assert!((erfinv(e) - x).abs() < 2e-5 * x.max(1.0), "{x}");
        }
    }

    /// Normalisation: ∫ D(m) cos θm dωm = 1 and ∫ D_wi(m) dωm = 1 (the latter checks Λ).
    #[test]
    fn d_and_visible_d_are_normalised() {
        for md in distributions() {
            let i = integrate_hemisphere(|m| md.d(m) * m.z);
            assert!((i - 1.0).abs() < 2e-3, "{md:?}: ∫D cos = {i}");
            for wi in incidents() {
                let iv = integrate_hemisphere(|m| md.pdf_visible(wi, m));
                assert!((iv - 1.0).abs() < 3e-3, "{md:?} wi {wi}: ∫D_wi = {iv}");
            }
        }
    }

    #[test]
    fn g1_is_one_at_normal_incidence_and_falls_at_grazing() {
        for md in distributions() {
            assert_eq!(md.g1(Vec3::Z, Vec3::Z), 1.0);
            let graze = Vec3::new(0.999, 0.0, 0.0447).normalize();
            assert!(md.g1(graze, Vec3::Z) < md.g1(Vec3::new(0.6, 0.0, 0.8), Vec3::Z));
            let m = Vec3::new(-0.9, 0.0, 0.3).normalize();
            assert_eq!(md.g1(Vec3::new(0.6, 0.0, 0.8), m), 0.0, "back of the facet");
        }
    }

    #[test]
    fn sampled_visible_normals_match_pdf() {
        for md in distributions() {
            let beta = f64::from((md.alpha_u * md.alpha_v).sqrt()) * 0.5;
            for wi in incidents() {
                assert_chi2_lobe(
                    |u| Some(md.sample_visible(wi, u)),
                    |m| md.pdf_visible(wi, m),
                    Vec3::Z,
                    beta,
                    &format!("visible {md:?} wi {wi}"),
                );
            }
        }
    }

    #[test]
    fn sampled_normals_match_pdf() {
        for md in distributions() {
            let beta = f64::from((md.alpha_u * md.alpha_v).sqrt()) * 0.5;
            assert_chi2_lobe(
                |u| Some(md.sample_all(u)),
                |m| md.pdf_all(m),
                Vec3::Z,
                beta,
                &format!("all {md:?}"),
            );
            let (m, p) = md.sample(Vec3::Z, Vec2::new(0.3, 0.8), false);
            assert!((p - md.pdf_all(m)).abs() <= 1e-5 * p);
        }
    }
}
