//! Metals: Mitsuba 3's `conductor` (a smooth mirror with the complex-index Fresnel
//! reflectance) and `roughconductor` (Cook–Torrance with Smith masking, Walter et al. 2007),
//! and the measured η, k of its named materials.

use super::fresnel::{fresnel_conductor_spectrum, reflect, reflect_about};
use super::microfacet::{AlphaTextures, MicrofacetDistribution};
use super::{BsdfSample, SpecularEvent, SpecularEvents, TransportMode};
use crate::spectrum::{PiecewiseLinear, SampledSpectrum, SampledWavelengths, Spectrum};
use crate::texture::{ShadingContext, Texture};
use glam::{Vec2, Vec3};

/// A smooth conductor (Mitsuba's `conductor`): mirror reflection weighted by
/// F(cos θ; η + ik) · `specular_reflectance`, front side only.
#[derive(Clone, Debug)]
pub struct Conductor {
    /// Real part η(λ) of the relative complex index, possibly textured.
    pub eta: Texture,
    /// Extinction coefficient k(λ), possibly textured.
    pub k: Texture,
    /// Extra factor on the reflectance, in [0, 1], possibly textured.
    pub specular_reflectance: Texture,
}

impl Conductor {
    /// A conductor of complex index η + ik with an extra reflectance factor.
    pub fn new(
        eta: impl Into<Texture>,
        k: impl Into<Texture>,
        specular_reflectance: impl Into<Texture>,
    ) -> Self {
        Self {
            eta: eta.into(),
            k: k.into(),
            specular_reflectance: specular_reflectance.into(),
        }
    }

    /// Mitsuba's `material="none"`: η = 0, k = 1, a perfect mirror (F = 1).
    pub fn mirror() -> Self {
        Self::new(
            Spectrum::Constant(0.0),
            Spectrum::Constant(1.0),
            Spectrum::Constant(1.0),
        )
    }

    fn reflectance(
        &self,
        ctx: &ShadingContext,
        cos_theta: f32,
        wl: &SampledWavelengths,
    ) -> SampledSpectrum {
        conductor_reflectance(
            ctx,
            cos_theta,
            wl,
            &self.eta,
            &self.k,
            &self.specular_reflectance,
        )
    }

    /// f·|cos θi|: always 0 (a Dirac delta).
    pub fn eval(
        &self,
        _ctx: &ShadingContext,
        _wo: Vec3,
        _wi: Vec3,
        _wl: &SampledWavelengths,
        _mode: TransportMode,
    ) -> SampledSpectrum {
        SampledSpectrum::zero()
    }

    /// Always 0 (a Dirac delta).
    pub fn pdf(
        &self,
        _ctx: &ShadingContext,
        _wo: Vec3,
        _wi: Vec3,
        _wl: &SampledWavelengths,
        _mode: TransportMode,
    ) -> f32 {
        0.0
    }

    /// The mirror direction with weight F · specular_reflectance (pdf 1, delta).
    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        _u1: f32,
        _u2: Vec2,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let e = self.specular_events(ctx, wo, wl, mode).reflection?;
        Some(BsdfSample {
            wi: e.wi,
            weight: e.weight,
            pdf: 1.0,
            delta: true,
            eta: 1.0,
            transmission: false,
        })
    }

    /// The one delta event, mirror reflection with weight F · specular_reflectance; none
    /// from below the surface. (`wl` and `mode` are unused: the signature is the dielectric's.)
    pub fn specular_events(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wl: &mut SampledWavelengths,
        _mode: TransportMode,
    ) -> SpecularEvents {
        if wo.z <= 0.0 {
            return SpecularEvents::default();
        }
        SpecularEvents {
            reflection: Some(SpecularEvent {
                wi: reflect(wo),
                weight: self.reflectance(ctx, wo.z, wl),
                eta: 1.0,
            }),
            transmission: None,
        }
    }

    /// False: a smooth conductor has no lobe that light sampling could hit.
    pub fn has_smooth_lobe(&self) -> bool {
        false
    }
}

/// A rough conductor (Mitsuba's `roughconductor`): f = F(wo·m) D(m) G(wo, wi, m) /
/// (4 cos θo cos θi) · `specular_reflectance`, m the half vector, front side only.
#[derive(Clone, Debug)]
pub struct RoughConductor {
    /// Microfacet distribution and roughness (the roughness where it is not textured).
    pub distribution: MicrofacetDistribution,
    /// Textured α_u, α_v (Mitsuba's `alpha` / `alpha_u` / `alpha_v` as textures), replacing
    /// the distribution's roughness at each hit.
    pub alpha_textures: Option<Box<AlphaTextures>>,
    /// Real part η(λ) of the relative complex index, possibly textured.
    pub eta: Texture,
    /// Extinction coefficient k(λ), possibly textured.
    pub k: Texture,
    /// Extra factor on the reflectance, in [0, 1], possibly textured.
    pub specular_reflectance: Texture,
    /// Sample visible normals (Mitsuba default true) instead of D(m) cos θm.
    pub sample_visible: bool,
}

/// F(cos θ; η + ik) · `specular_reflectance`, every factor looked up at the hit.
#[inline]
fn conductor_reflectance(
    ctx: &ShadingContext,
    cos_theta: f32,
    wl: &SampledWavelengths,
    eta: &Texture,
    k: &Texture,
    specular_reflectance: &Texture,
) -> SampledSpectrum {
    fresnel_conductor_spectrum(cos_theta, eta.sample(ctx, wl), k.sample(ctx, wl))
        * specular_reflectance.sample(ctx, wl)
}

impl RoughConductor {
    /// A rough conductor (Mitsuba's defaults: Beckmann, α = 0.1, `sample_visible` true).
    pub fn new(
        distribution: MicrofacetDistribution,
        eta: impl Into<Texture>,
        k: impl Into<Texture>,
        specular_reflectance: impl Into<Texture>,
        sample_visible: bool,
    ) -> Self {
        Self {
            distribution,
            alpha_textures: None,
            eta: eta.into(),
            k: k.into(),
            specular_reflectance: specular_reflectance.into(),
            sample_visible,
        }
    }

    /// The same conductor with textured roughness.
    pub fn with_alpha_textures(mut self, alpha: AlphaTextures) -> Self {
        self.alpha_textures = Some(Box::new(alpha));
        self
    }

    /// The microfacet distribution at the hit.
    #[inline]
    pub fn distribution_at(&self, ctx: &ShadingContext) -> MicrofacetDistribution {
        self.distribution.at(self.alpha_textures.as_deref(), ctx)
    }

    /// What the BSDF reads at the hit: the distribution and the spectra of η, k and the
    /// specular reflectance.
    #[inline(always)]
    fn at(&self, ctx: &ShadingContext, wl: &SampledWavelengths) -> RoughConductorAt {
        RoughConductorAt {
            md: self.distribution_at(ctx),
            eta: self.eta.sample(ctx, wl),
            k: self.k.sample(ctx, wl),
            specular: self.specular_reflectance.sample(ctx, wl),
            sample_visible: self.sample_visible,
        }
    }

    /// f(wo, wi)·cos θi = F D G / (4 cos θo).
    pub fn eval(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        _mode: TransportMode,
    ) -> SampledSpectrum {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.at(ctx, wl).eval(wo, wi)
    }

    /// Solid-angle density of [`Self::sample`]: p(m) / (4 wi·m) (Walter et al., eq. 14).
    pub fn pdf(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        _wl: &SampledWavelengths,
        _mode: TransportMode,
    ) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let m = (wo + wi).normalize();
        if wo.dot(m) <= 0.0 || wi.dot(m) <= 0.0 {
            return 0.0;
        }
        self.distribution_at(ctx).pdf(wo, m, self.sample_visible) / (4.0 * wi.dot(m))
    }

    /// Samples a micro-normal (visible from wo, or from D cos θm) and reflects wo about it.
    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        _u1: f32,
        u2: Vec2,
        wl: &mut SampledWavelengths,
        _mode: TransportMode,
    ) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        self.at(ctx, wl).sample(wo, u2)
    }

    /// [`Self::sample`], and [`Self::eval`] towards `wi`, at once: what the BSDF reads at the
    /// hit (the distribution, and gold's 56-node tables of n and k, say) is looked up once for
    /// both. The same values as the two calls.
    pub fn sample_and_eval(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u2: Vec2,
        wi: Option<Vec3>,
        wl: &SampledWavelengths,
    ) -> (Option<BsdfSample>, SampledSpectrum) {
        if wo.z <= 0.0 {
            return (None, SampledSpectrum::zero());
        }
        let at = self.at(ctx, wl);
        let f = match wi {
            Some(wi) if wi.z > 0.0 => at.eval(wo, wi),
            _ => SampledSpectrum::zero(),
        };
        (at.sample(wo, u2), f)
    }

    /// True: a glossy lobe.
    pub fn has_smooth_lobe(&self) -> bool {
        true
    }
}

/// A [`RoughConductor`] with what it reads at one hit looked up, for wo and wi above the surface.
struct RoughConductorAt {
    md: MicrofacetDistribution,
    eta: SampledSpectrum,
    k: SampledSpectrum,
    specular: SampledSpectrum,
    sample_visible: bool,
}

impl RoughConductorAt {
    /// F(cos θ; η + ik) · specular reflectance.
    #[inline(always)]
    fn fresnel(&self, cos_theta: f32) -> SampledSpectrum {
        fresnel_conductor_spectrum(cos_theta, self.eta, self.k) * self.specular
    }

    /// f(wo, wi)·cos θi = F D G / (4 cos θo).
    #[inline(always)]
    fn eval(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        let md = &self.md;
        let m = (wo + wi).normalize();
        let d = md.d(m);
        if d == 0.0 {
            return SampledSpectrum::zero();
        }
        let g = md.g(wo, wi, m);
        // Cook–Torrance / Walter et al. 2007, eq. 20, times cos θi.
        self.fresnel(wo.dot(m)) * (d * g / (4.0 * wo.z))
    }

    /// A micro-normal sampled (visible from wo, or from D cos θm) and wo reflected about it.
    #[inline(always)]
    fn sample(&self, wo: Vec3, u2: Vec2) -> Option<BsdfSample> {
        let md = &self.md;
        let (m, pm) = md.sample(wo, u2, self.sample_visible);
        let wi = reflect_about(wo, m);
        if pm == 0.0 || wi.z <= 0.0 || wo.dot(m) <= 0.0 {
            return None;
        }
        // Weight f cos θi / pdf: G1(wi) with visible normals (Heitz & d'Eon 2014), else
        // G (wo·m) / (cos θo cos θm) (Walter et al., eq. 41).
        let w = if self.sample_visible {
            md.g1(wi, m)
        } else {
            md.g(wo, wi, m) * wo.dot(m) / (wo.z * m.z)
        };
        Some(BsdfSample {
            wi,
            weight: self.fresnel(wo.dot(m)) * w,
            pdf: pm / (4.0 * wi.dot(m)),
            delta: false,
            eta: 1.0,
            transmission: false,
        })
    }
}

/// The materials of Mitsuba 3's `conductor` list whose measured tables ship with turbid.
const CONDUCTORS: [(&str, &str, &str); 33] = {
    macro_rules! m {
        ($($n:literal),*) => {
            [$(($n,
                include_str!(concat!("../../data/ior/", $n, ".eta.spd")),
                include_str!(concat!("../../data/ior/", $n, ".k.spd")))),*]
        };
    }
    m!(
        "Ag", "Al", "Au", "Be", "Cr", "Cu", "Cu2O", "CuO", "Hg", "Ir", "K", "Li", "MgO", "Mo",
        "Na_palik", "Nb", "Ni_palik", "Rh", "Se", "SiC", "SnTe", "Ta", "Te", "ThF4", "TiC", "TiN",
        "TiO2", "VC", "VN", "V_palik", "W", "a-C", "d-C"
    )
};

/// Parses a `.spd` table: lines "λ value" (λ in nm), `#` comments and blank lines ignored.
fn parse_spd(text: &str) -> Spectrum {
    let (mut lambda, mut values) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut it = line.split_whitespace().map(|t| t.parse::<f32>());
        if let (Some(Ok(l)), Some(Ok(v))) = (it.next(), it.next()) {
            lambda.push(l);
            values.push(v);
        }
    }
    Spectrum::Table(PiecewiseLinear::new(lambda, values).expect("valid shipped .spd table"))
}

/// The complex index (η(λ), k(λ)) of a conductor named as in Mitsuba 3 (`material="Au"`),
/// measured data of Palik via LuxPop, piecewise linear in nm and 0 outside the measured range
/// (like Mitsuba's `irregular` spectrum); `"none"` is the perfect mirror (0, 1). `None` for an
/// unknown name. Allocates: call when building a scene, not per ray.
pub fn named_conductor(name: &str) -> Option<(Spectrum, Spectrum)> {
    if name == "none" {
        return Some((Spectrum::Constant(0.0), Spectrum::Constant(1.0)));
    }
    CONDUCTORS
        .iter()
        .find(|(n, ..)| *n == name)
        .map(|(_, eta, k)| (parse_spd(eta), parse_spd(k)))
}

/// The names [`named_conductor`] accepts.
pub fn named_conductor_names() -> impl Iterator<Item = &'static str> {
    std::iter::once("none").chain(CONDUCTORS.iter().map(|(n, ..)| *n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An untextured BSDF reads nothing from the hit.
    const C: ShadingContext<'static> = ShadingContext {
        uv: Vec2::ZERO,
        prim: 0,
        bary: [0.0; 3],
        mesh: None,
        dpdu: glam::Vec3::X,
        dpdv: glam::Vec3::Y,
        ng: glam::Vec3::Z,
    };
    use crate::bsdf::microfacet::tests::assert_chi2_lobe;
    use crate::bsdf::microfacet::MicrofacetType;
    use crate::sampler::Pcg32;
    use crate::sampling::tests::{assert_chi2, integrate_sphere};

    const R: TransportMode = TransportMode::Radiance;

    fn wl() -> SampledWavelengths {
        SampledWavelengths::sample_visible(0.37)
    }

    fn rough(kind: MicrofacetType, au: f32, av: f32, visible: bool) -> RoughConductor {
        let (eta, k) = named_conductor("Au").unwrap();
        RoughConductor::new(
            MicrofacetDistribution::new(kind, au, av),
            eta,
            k,
            Spectrum::Constant(1.0),
            visible,
        )
    }

    fn roughs() -> Vec<RoughConductor> {
        let mut v = Vec::new();
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.1, 0.1), (0.4, 0.4), (0.15, 0.5)] {
                for visible in [true, false] {
                    v.push(rough(kind, au, av, visible));
                }
            }
        }
        v
    }

    fn wos() -> [Vec3; 3] {
        [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.4, -0.3, 0.8).normalize(),
            Vec3::new(-0.9, 0.2, 0.15).normalize(),
        ]
    }

    #[test]
    fn all_named_materials_load() {
        let names: Vec<_> = named_conductor_names().collect();
        assert_eq!(names.len(), 34);
        for n in names {
            let (eta, k) = named_conductor(n).unwrap_or_else(|| panic!("{n}"));
            assert!(eta.max_value() > 0.0 || n == "none", "{n}");
            assert!(k.max_value() >= 0.0, "{n}");
        }
        assert!(named_conductor("Unobtainium").is_none());
        let (eta, k) = named_conductor("Cu").unwrap();
        // Copper is reddish: it reflects more at 650 nm than at 450 nm.
        let r = |l: f32| crate::bsdf::fresnel::fresnel_conductor(1.0, eta.eval(l), k.eval(l));
        assert!(r(650.0) > r(450.0) + 0.2);
    }

    #[test]
    fn smooth_conductor_is_a_fresnel_mirror() {
        let wl = wl();
        let (eta, k) = named_conductor("Au").unwrap();
        let c = Conductor::new(eta.clone(), k.clone(), Spectrum::Constant(0.9));
        let wo = Vec3::new(0.3, 0.4, 0.866).normalize();
        let s = c
            .sample(&C, wo, 0.5, Vec2::splat(0.5), &mut wl.clone(), R)
            .unwrap();
        assert!(s.delta && s.pdf == 1.0 && !s.transmission);
        assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
        for i in 0..4 {
            let f = crate::bsdf::fresnel::fresnel_conductor(
                wo.z,
                eta.eval(wl.lambda[i]),
                k.eval(wl.lambda[i]),
            );
            assert!((s.weight[i] - 0.9 * f).abs() < 1e-6);
        }
        assert!(c.eval(&C, wo, s.wi, &wl, R).is_black() && c.pdf(&C, wo, s.wi, &wl, R) == 0.0);
        assert!(c
            .sample(&C, -wo, 0.5, Vec2::ZERO, &mut wl.clone(), R)
            .is_none());
        let m = Conductor::mirror().specular_events(&C, wo, &mut wl.clone(), R);
        assert!((m.reflection.unwrap().weight.min_value() - 1.0).abs() < 1e-6);
        assert!(m.transmission.is_none());
        assert!(!c.has_smooth_lobe());
    }

    #[test]
    fn rough_sampling_matches_pdf() {
        for b in roughs() {
            for wo in wos() {
                let what = format!("{:?} vis {} wo {wo}", b.distribution, b.sample_visible);
                let sample = |u: Vec2| b.sample(&C, wo, 0.5, u, &mut wl(), R).map(|s| s.wi);
                let pdf = |wi: Vec3| b.pdf(&C, wo, wi, &wl(), R);
                if b.distribution.alpha_u.min(b.distribution.alpha_v) < 0.2 {
                    let axis = Vec3::new(-wo.x, -wo.y, wo.z);
                    let beta = f64::from(b.distribution.alpha_u.max(b.distribution.alpha_v));
                    assert_chi2_lobe(sample, pdf, axis, beta, &what);
                } else {
                    assert_chi2(sample, pdf);
                }
            }
        }
    }

    #[test]
    fn rough_pdf_integrates_to_sampled_fraction_and_weights_match() {
        let wl = wl();
        for b in roughs() {
            for wo in wos() {
                // ∫pdf = the probability that a sample is valid (wi above the surface).
                let mut rng = Pcg32::new(5, 9);
                let n = 40_000;
                let mut valid = 0;
                for _ in 0..n {
                    let u = Vec2::new(rng.uniform(), rng.uniform());
                    if let Some(s) = b.sample(&C, wo, 0.5, u, &mut wl.clone(), R) {
                        valid += 1;
                        let f = b.eval(&C, wo, s.wi, &wl, R);
                        let p = b.pdf(&C, wo, s.wi, &wl, R);
                        assert!(
                            (p - s.pdf).abs() <= 2e-3 * p.max(1e-3),
                            "pdf {p} vs {}",
                            s.pdf
                        );
                        for i in 0..4 {
                            let w = f[i] / s.pdf;
                            assert!(
                                (w - s.weight[i]).abs() <= 2e-3 * w.max(1e-2),
                                "{w} vs {}",
                                s.weight[i]
                            );
                        }
                    }
                }
                let i = integrate_sphere(|wi| b.pdf(&C, wo, wi, &wl, R));
                let frac = valid as f64 / n as f64;
                assert!(
                    (i - frac).abs() < 0.01 + 0.02 * (1.0 - frac),
                    "{:?} wo {wo}: ∫pdf {i} vs {frac}",
                    b.distribution
                );
                assert!(i <= 1.005);
            }
        }
    }

    #[test]
    fn rough_is_reciprocal_and_conserves_energy() {
        let wl = wl();
        let mut rng = Pcg32::new(3, 3);
        for b in roughs() {
            for _ in 0..200 {
                let d = |rng: &mut Pcg32| {
                    crate::sampling::cosine_hemisphere(Vec2::new(rng.uniform(), rng.uniform()))
                };
                let (wo, wi) = (d(&mut rng), d(&mut rng));
                let a = b.eval(&C, wo, wi, &wl, R) / wi.z;
                let c = b.eval(&C, wi, wo, &wl, R) / wo.z;
                for i in 0..4 {
                    assert!(
                        (a[i] - c[i]).abs() <= 1e-4 * a[i].max(1.0),
                        "{a:?} vs {c:?}"
                    );
                }
            }
            for wo in wos() {
                // White furnace of the BSDF: ∫ f cos ≤ 1 (here with F = 1, the mirror), by
                // importance sampling: the mean weight.
                let mirror = RoughConductor {
                    eta: Spectrum::Constant(0.0).into(),
                    k: Spectrum::Constant(1.0).into(),
                    ..b.clone()
                };
                let mut sum = 0.0f64;
                let n = 100_000;
                for _ in 0..n {
                    let u = Vec2::new(rng.uniform(), rng.uniform());
                    if let Some(s) = mirror.sample(&C, wo, 0.5, u, &mut wl.clone(), R) {
                        sum += f64::from(s.weight[0]);
                    }
                }
                let albedo = sum / n as f64;
                assert!(albedo <= 1.0 + 2e-3, "albedo {albedo}");
                let md = b.distribution;
                if md.kind == MicrofacetType::Beckmann && md.alpha_u == 0.1 && wo.z > 0.5 {
                    // → 1 as α → 0 (a smooth mirror loses nothing).
                    assert!(albedo > 0.999, "albedo {albedo} at wo {wo}");
                }
                if md.alpha_u >= 0.4 {
                    // The same by quadrature of eval.
                    let q = integrate_sphere(|wi| mirror.eval(&C, wo, wi, &wl, R)[0]);
                    assert!((q - albedo).abs() < 0.01, "quadrature {q} vs MC {albedo}");
                }
            }
        }
    }
}
