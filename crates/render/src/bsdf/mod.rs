//! Bidirectional scattering distribution functions in the local shading frame, where the
//! shading normal is +z and `wo` (towards the viewer or the previous vertex) and `wi` (towards
//! the light or the next vertex) are unit vectors.
//!
//! As in Mitsuba 3, [`Bsdf::eval`] returns f(wo, wi)·|cos θi| (the cosine foreshortening
//! included), and [`BsdfSample::weight`] is f·|cos θi| / pdf.

pub mod blend;
pub mod bump;
pub mod conductor;
pub mod dielectric;
pub mod fresnel;
pub mod mask;
pub mod microfacet;
pub mod plastic;
pub mod principled;

use crate::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use crate::texture::{ShadingContext, Texture};
pub use blend::Blend;
use bump::Perturbed;
pub use bump::{BumpMap, NormalMap};
pub use conductor::{Conductor, RoughConductor};
pub use dielectric::{Dielectric, RoughDielectric, ThinDielectric};
use glam::{Vec2, Vec3};
pub use mask::Mask;
pub use microfacet::{AlphaTextures, MicrofacetDistribution, MicrofacetType};
pub use plastic::{Plastic, RoughPlastic};
pub use principled::{Principled, PrincipledIor, PrincipledParams};
use std::f32::consts::FRAC_1_PI;

/// What a path carries. Radiance is scaled by (nᵢ/nₜ)² across refracting interfaces; importance
/// and photon flux are not (Veach 1997, §5.2), so photon tracing reuses the same BSDFs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// A camera path: the path carries radiance from lights towards the camera.
    Radiance,
    /// A light or photon path: the path carries importance / flux.
    Importance,
}

/// A sampled scattering direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled direction in the local frame.
    pub wi: Vec3,
    /// f·|cos θi| / pdf (for a delta lobe: the lobe's weight).
    pub weight: SampledSpectrum,
    /// Solid-angle density of `wi` (for a delta lobe: the discrete probability of the lobe).
    pub pdf: f32,
    /// The sample came from a Dirac delta lobe (no MIS possible).
    pub delta: bool,
    /// Relative index of refraction ηₜ/ηᵢ crossed by the sample (1 for reflection).
    pub eta: f32,
    /// The sample crossed the surface (wi on the other side than wo).
    pub transmission: bool,
}

/// One Dirac-delta scattering event of a smooth surface: its direction and weight
/// (f·|cos θi| / δ, e.g. the Fresnel reflectance R for a mirror reflection).
#[derive(Clone, Copy, Debug)]
pub struct SpecularEvent {
    /// Outgoing direction in the local frame.
    pub wi: Vec3,
    /// Weight of the event (a spectrum: R, or (1 − R)/η² for radiance through a refraction).
    pub weight: SampledSpectrum,
    /// Relative index of refraction ηₜ/ηᵢ crossed (1 for reflection).
    pub eta: f32,
}

/// The delta events of a smooth specular surface for a given `wo`: the lecture's recursive
/// ray tracer traces both (splitting) or chooses one (Russian roulette).
#[derive(Clone, Copy, Debug, Default)]
pub struct SpecularEvents {
    /// Mirror reflection, if the surface reflects.
    pub reflection: Option<SpecularEvent>,
    /// Refraction, if the surface transmits (absent under total internal reflection).
    pub transmission: Option<SpecularEvent>,
}

/// The BSDFs of turbid.
#[derive(Clone, Debug)]
pub enum Bsdf {
    /// Lambertian reflection on the front side only (Mitsuba's `diffuse`).
    Diffuse {
        /// Albedo ρ(λ) ∈ [0, 1], possibly textured.
        reflectance: Texture,
    },
    /// A smooth metal (Mitsuba's `conductor`).
    Conductor(Conductor),
    /// A rough metal (Mitsuba's `roughconductor`).
    RoughConductor(RoughConductor),
    /// A smooth dielectric interface (Mitsuba's `dielectric`), optionally dispersive.
    Dielectric(Dielectric),
    /// A thin dielectric sheet (Mitsuba's `thindielectric`).
    ThinDielectric(ThinDielectric),
    /// A rough dielectric interface (Mitsuba's `roughdielectric`).
    RoughDielectric(RoughDielectric),
    /// A smooth dielectric coating over a diffuse base (Mitsuba's `plastic`).
    Plastic(Plastic),
    /// A rough dielectric coating over a diffuse base (Mitsuba's `roughplastic`).
    RoughPlastic(Box<RoughPlastic>),
    /// The Disney principled BSDF (Mitsuba's `principled`).
    Principled(Box<Principled>),
    /// An index-matched boundary (Mitsuba's `null`): light passes straight through. It only
    /// delimits media; as in Mitsuba's `path`, it still counts as a path vertex.
    Null,
    /// The same BSDF on both sides (Mitsuba's `twosided`): the back side sees the front BSDF
    /// mirrored through the surface.
    TwoSided(Box<Bsdf>),
    /// Two BSDFs mixed by a (textured) weight (Mitsuba's `blendbsdf`).
    Blend(Box<Blend>),
    /// A cut-out: the nested BSDF where opaque, nothing elsewhere (Mitsuba's `mask`).
    Mask(Box<Mask>),
    /// The nested BSDF on a height field (Mitsuba's `bumpmap`).
    BumpMap(Box<BumpMap>),
    /// The nested BSDF with a tangent-space normal map (Mitsuba's `normalmap`).
    NormalMap(Box<NormalMap>),
}

impl Bsdf {
    /// True when the BSDF has a non-delta component (next-event estimation is worthwhile).
    /// Inlined into every path vertex: the wrappers' arms recurse through an out-of-line
    /// call, so that this function itself is not recursive.
    #[inline(always)]
    pub fn is_smooth(&self) -> bool {
        match self {
            Bsdf::Diffuse { .. } => true,
            Bsdf::Conductor(b) => b.has_smooth_lobe(),
            Bsdf::RoughConductor(b) => b.has_smooth_lobe(),
            Bsdf::Dielectric(b) => b.has_smooth_lobe(),
            Bsdf::ThinDielectric(b) => b.has_smooth_lobe(),
            Bsdf::RoughDielectric(b) => b.has_smooth_lobe(),
            Bsdf::Plastic(b) => b.has_smooth_lobe(),
            Bsdf::RoughPlastic(b) => b.has_smooth_lobe(),
            Bsdf::Principled(b) => b.has_smooth_lobe(),
            Bsdf::Null => false,
            Bsdf::TwoSided(_)
            | Bsdf::Blend(_)
            | Bsdf::Mask(_)
            | Bsdf::BumpMap(_)
            | Bsdf::NormalMap(_) => self.wrapped_is_smooth(),
        }
    }

    /// True when the BSDF may read the surface's texture coordinates or ∂p/∂v at a hit: a
    /// texture that is not constant, or a bump or normal map. Conservative (the principled BSDF
    /// always counts). A hit on a shape whose BSDF does not need them is spared computing them
    /// (a sphere's uv take an arctangent and an arccosine); the shading frame, which follows
    /// ∂p/∂u, is computed either way.
    pub fn reads_uv(&self) -> bool {
        let varies = |ts: &[&Texture]| ts.iter().any(|t| t.as_constant().is_none());
        match self {
            Bsdf::Diffuse { reflectance } => varies(&[reflectance]),
            Bsdf::Conductor(b) => varies(&[&b.eta, &b.k, &b.specular_reflectance]),
            Bsdf::RoughConductor(b) => {
                b.alpha_textures.is_some() || varies(&[&b.eta, &b.k, &b.specular_reflectance])
            }
            Bsdf::Dielectric(b) => varies(&[&b.specular_reflectance, &b.specular_transmittance]),
            Bsdf::ThinDielectric(b) => {
                varies(&[&b.specular_reflectance, &b.specular_transmittance])
            }
            Bsdf::RoughDielectric(b) => {
                b.alpha_textures.is_some()
                    || varies(&[&b.specular_reflectance, &b.specular_transmittance])
            }
            Bsdf::Plastic(b) => varies(&[&b.diffuse_reflectance, &b.specular_reflectance]),
            Bsdf::RoughPlastic(b) => varies(&[&b.diffuse_reflectance, &b.specular_reflectance]),
            Bsdf::Null => false,
            Bsdf::TwoSided(b) => b.reads_uv(),
            Bsdf::Blend(b) => varies(&[&b.weight]) || b.bsdfs.iter().any(Bsdf::reads_uv),
            Bsdf::Mask(b) => varies(&[&b.opacity]) || b.nested.reads_uv(),
            Bsdf::Principled(_) | Bsdf::BumpMap(_) | Bsdf::NormalMap(_) => true,
        }
    }

    /// [`Self::is_smooth`] of the wrappers, out of line.
    #[inline(never)]
    fn wrapped_is_smooth(&self) -> bool {
        match self {
            Bsdf::TwoSided(b) => b.is_smooth(),
            Bsdf::Blend(b) => b.is_smooth(),
            Bsdf::Mask(b) => b.nested.is_smooth(),
            Bsdf::BumpMap(b) => b.nested.is_smooth(),
            Bsdf::NormalMap(b) => b.nested.is_smooth(),
            _ => unreachable!("is_smooth answers the other variants itself"),
        }
    }

    /// True when the BSDF has a Dirac-delta component (a mirror, a refraction, a smooth
    /// coating or a mask's pass-through), which no direction sampled from a light can hit.
    pub fn has_delta_lobe(&self) -> bool {
        match self {
            Bsdf::Diffuse { .. }
            | Bsdf::RoughConductor(_)
            | Bsdf::RoughDielectric(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Principled(_) => false,
            Bsdf::Conductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::ThinDielectric(_)
            | Bsdf::Plastic(_)
            | Bsdf::Null
            | Bsdf::Mask(_) => true,
            Bsdf::TwoSided(b) => b.has_delta_lobe(),
            Bsdf::Blend(b) => b.bsdfs.iter().any(Bsdf::has_delta_lobe),
            Bsdf::BumpMap(b) => b.nested.has_delta_lobe(),
            Bsdf::NormalMap(b) => b.nested.has_delta_lobe(),
        }
    }

    /// The delta events at a purely specular surface (None for surfaces with a smooth lobe).
    /// May terminate the secondary wavelengths at a dispersive interface.
    pub fn specular_events(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<SpecularEvents> {
        match self {
            Bsdf::Conductor(b) => Some(b.specular_events(ctx, wo, wl, mode)),
            Bsdf::Dielectric(b) => Some(b.specular_events(ctx, wo, wl, mode)),
            Bsdf::ThinDielectric(b) => Some(b.specular_events(ctx, wo, wl, mode)),
            Bsdf::Null => Some(SpecularEvents {
                reflection: None,
                transmission: Some(SpecularEvent {
                    wi: -wo,
                    weight: SampledSpectrum::one(),
                    eta: 1.0,
                }),
            }),
            Bsdf::TwoSided(b) => {
                if wo.z < 0.0 {
                    let mut e = b.specular_events(ctx, flip(wo), wl, mode)?;
                    for ev in [&mut e.reflection, &mut e.transmission]
                        .into_iter()
                        .flatten()
                    {
                        ev.wi = flip(ev.wi);
                    }
                    Some(e)
                } else {
                    b.specular_events(ctx, wo, wl, mode)
                }
            }
            Bsdf::BumpMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).specular_events(&b.nested, wo, wl, mode)
            }
            Bsdf::NormalMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).specular_events(&b.nested, wo, wl, mode)
            }
            // A blend or mask of specular surfaces has more delta events than the two slots
            // hold (e.g. the pass-through beside a refraction): the integrators sample them.
            _ => None,
        }
    }

    /// f(wo, wi)·|cos θi| at the path's wavelengths.
    pub fn eval(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        mode: TransportMode,
    ) -> SampledSpectrum {
        match self {
            Bsdf::Diffuse { reflectance } => {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return SampledSpectrum::zero();
                }
                reflectance.sample(ctx, wl) * (FRAC_1_PI * wi.z)
            }
            Bsdf::Conductor(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::RoughConductor(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::Dielectric(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::ThinDielectric(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::RoughDielectric(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::Plastic(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::RoughPlastic(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::Principled(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::Null => SampledSpectrum::zero(),
            Bsdf::TwoSided(b) => {
                let (wo, wi) = if wo.z < 0.0 {
                    (flip(wo), flip(wi))
                } else {
                    (wo, wi)
                };
                b.eval(ctx, wo, wi, wl, mode)
            }
            Bsdf::Blend(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::Mask(b) => b.eval(ctx, wo, wi, wl, mode),
            Bsdf::BumpMap(b) => Perturbed::new(b.frame(ctx), ctx).eval(&b.nested, wo, wi, wl, mode),
            Bsdf::NormalMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).eval(&b.nested, wo, wi, wl, mode)
            }
        }
    }

    /// Solid-angle density with which [`Bsdf::sample`] produces `wi`.
    pub fn pdf(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        mode: TransportMode,
    ) -> f32 {
        match self {
            Bsdf::Diffuse { .. } => {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    0.0
                } else {
                    cosine_hemisphere_pdf(wi.z)
                }
            }
            Bsdf::Conductor(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::RoughConductor(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::Dielectric(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::ThinDielectric(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::RoughDielectric(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::Plastic(b) => b.pdf(wo, wi, wl, mode),
            Bsdf::RoughPlastic(b) => b.pdf(wo, wi, wl, mode),
            Bsdf::Principled(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::Null => 0.0,
            Bsdf::TwoSided(b) => {
                let (wo, wi) = if wo.z < 0.0 {
                    (flip(wo), flip(wi))
                } else {
                    (wo, wi)
                };
                b.pdf(ctx, wo, wi, wl, mode)
            }
            Bsdf::Blend(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::Mask(b) => b.pdf(ctx, wo, wi, wl, mode),
            Bsdf::BumpMap(b) => Perturbed::new(b.frame(ctx), ctx).pdf(&b.nested, wo, wi, wl, mode),
            Bsdf::NormalMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).pdf(&b.nested, wo, wi, wl, mode)
            }
        }
    }

    /// Samples `wi` given `wo`, with one number `u1` to choose a lobe and `u2` for the direction.
    /// A dispersive interface may terminate the secondary wavelengths of `wl`.
    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u1: f32,
        u2: Vec2,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse { reflectance } => {
                if wo.z <= 0.0 {
                    return None;
                }
                let wi = cosine_hemisphere(u2);
                if wi.z <= 0.0 {
                    return None;
                }
                Some(lambertian_sample(wi, reflectance.sample(ctx, wl)))
            }
            Bsdf::Conductor(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::RoughConductor(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::Dielectric(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::ThinDielectric(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::RoughDielectric(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::Plastic(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::RoughPlastic(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::Principled(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::Null => Some(BsdfSample {
                wi: -wo,
                weight: SampledSpectrum::one(),
                pdf: 1.0,
                delta: true,
                eta: 1.0,
                transmission: true,
            }),
            Bsdf::TwoSided(b) => {
                if wo.z < 0.0 {
                    let mut s = b.sample(ctx, flip(wo), u1, u2, wl, mode)?;
                    s.wi = flip(s.wi);
                    Some(s)
                } else {
                    b.sample(ctx, wo, u1, u2, wl, mode)
                }
            }
            Bsdf::Blend(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::Mask(b) => b.sample(ctx, wo, u1, u2, wl, mode),
            Bsdf::BumpMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).sample(&b.nested, wo, u1, u2, wl, mode)
            }
            Bsdf::NormalMap(b) => {
                Perturbed::new(b.frame(ctx), ctx).sample(&b.nested, wo, u1, u2, wl, mode)
            }
        }
    }

    /// [`Bsdf::sample`] for `wo` and, when `wi` is given, [`Bsdf::eval`] of (`wo`, `wi`): what a
    /// path vertex with next-event estimation needs. A Lambertian (also two-sided) reads its
    /// reflectance once for both; the others are sampled and evaluated apart. The results are
    /// those of the two calls, bit for bit.
    #[allow(clippy::too_many_arguments)]
    pub fn sample_and_eval(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u1: f32,
        u2: Vec2,
        wi: Option<Vec3>,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> (Option<BsdfSample>, SampledSpectrum) {
        match self {
            Bsdf::Diffuse { reflectance } => {
                if wo.z <= 0.0 {
                    return (None, SampledSpectrum::zero());
                }
                let rho = reflectance.sample(ctx, wl);
                let f = match wi {
                    Some(wi) if wi.z > 0.0 => rho * (FRAC_1_PI * wi.z),
                    _ => SampledSpectrum::zero(),
                };
                let d = cosine_hemisphere(u2);
                ((d.z > 0.0).then(|| lambertian_sample(d, rho)), f)
            }
            Bsdf::TwoSided(b) if wo.z < 0.0 => {
                let (s, f) = b.sample_and_eval(ctx, flip(wo), u1, u2, wi.map(flip), wl, mode);
                let s = s.map(|mut s| {
                    s.wi = flip(s.wi);
                    s
                });
                (s, f)
            }
            Bsdf::TwoSided(b) => b.sample_and_eval(ctx, wo, u1, u2, wi, wl, mode),
            Bsdf::RoughConductor(b) => b.sample_and_eval(ctx, wo, u2, wi, wl),
            _ => {
                let s = self.sample(ctx, wo, u1, u2, wl, mode);
                let f = wi.map_or(SampledSpectrum::zero(), |wi| {
                    self.eval(ctx, wo, wi, wl, mode)
                });
                (s, f)
            }
        }
    }
}

/// A BSDF at a surface point: its textures resolved through the hit's [`ShadingContext`].
/// The integrators' entry point (see [`crate::scene::Scene::bsdf_at`]); same methods as
/// [`Bsdf`] without the context. Two references and a few numbers: copied freely, nothing
/// allocated.
#[derive(Clone, Copy, Debug)]
pub struct ShadedBsdf<'a> {
    /// The BSDF.
    pub bsdf: &'a Bsdf,
    /// Where its textures are looked up.
    pub ctx: ShadingContext<'a>,
}

impl ShadedBsdf<'_> {
    /// See [`Bsdf::is_smooth`].
    #[inline]
    pub fn is_smooth(&self) -> bool {
        self.bsdf.is_smooth()
    }

    /// See [`Bsdf::has_delta_lobe`].
    #[inline]
    pub fn has_delta_lobe(&self) -> bool {
        self.bsdf.has_delta_lobe()
    }

    /// True for Mitsuba's `null` (an index-matched boundary).
    #[inline]
    pub fn is_null(&self) -> bool {
        matches!(self.bsdf, Bsdf::Null)
    }

    /// See [`Bsdf::specular_events`].
    #[inline]
    pub fn specular_events(
        &self,
        wo: Vec3,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<SpecularEvents> {
        self.bsdf.specular_events(&self.ctx, wo, wl, mode)
    }

    /// See [`Bsdf::eval`].
    #[inline]
    pub fn eval(
        &self,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        mode: TransportMode,
    ) -> SampledSpectrum {
        self.bsdf.eval(&self.ctx, wo, wi, wl, mode)
    }

    /// See [`Bsdf::pdf`].
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, wl: &SampledWavelengths, mode: TransportMode) -> f32 {
        self.bsdf.pdf(&self.ctx, wo, wi, wl, mode)
    }

    /// See [`Bsdf::sample`].
    #[inline]
    pub fn sample(
        &self,
        wo: Vec3,
        u1: f32,
        u2: Vec2,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        self.bsdf.sample(&self.ctx, wo, u1, u2, wl, mode)
    }

    /// See [`Bsdf::sample_and_eval`].
    #[inline]
    pub fn sample_and_eval(
        &self,
        wo: Vec3,
        u1: f32,
        u2: Vec2,
        wi: Option<Vec3>,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> (Option<BsdfSample>, SampledSpectrum) {
        self.bsdf
            .sample_and_eval(&self.ctx, wo, u1, u2, wi, wl, mode)
    }
}

/// A Lambertian's sample of the cosine-distributed direction `wi` (above the surface): its
/// weight f cos / pdf = (ρ/π) cos / (cos/π) is the reflectance ρ.
#[inline(always)]
fn lambertian_sample(wi: Vec3, rho: SampledSpectrum) -> BsdfSample {
    BsdfSample {
        wi,
        weight: rho,
        pdf: cosine_hemisphere_pdf(wi.z),
        delta: false,
        eta: 1.0,
        transmission: false,
    }
}

#[inline]
fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

#[cfg(test)]
mod textured;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::sampling::tests::{assert_chi2, integrate_sphere};
    use crate::spectrum::Spectrum;

    fn wl() -> SampledWavelengths {
        SampledWavelengths::sample_visible(0.3)
    }

    fn bsdfs() -> Vec<Bsdf> {
        let d = Bsdf::Diffuse {
            reflectance: Spectrum::Constant(0.7).into(),
        };
        vec![d.clone(), Bsdf::TwoSided(Box::new(d))]
    }

    /// χ² of sampling against pdf, ∫pdf = 1, and sample weights equal to eval / pdf.
    #[test]
    fn sampling_matches_pdf_and_eval() {
        let wl = wl();
        for b in bsdfs() {
            for wo in [
                Vec3::new(0.3, 0.2, 0.93).normalize(),
                Vec3::new(-0.7, 0.1, 0.2).normalize(),
            ] {
                assert_chi2(
                    |u| {
                        b.sample(
                            &ShadingContext::default(),
                            wo,
                            0.5,
                            u,
                            &mut wl.clone(),
                            TransportMode::Radiance,
                        )
                        .map(|s| s.wi)
                    },
                    |wi| {
                        b.pdf(
                            &ShadingContext::default(),
                            wo,
                            wi,
                            &wl,
                            TransportMode::Radiance,
                        )
                    },
                );
                let i = integrate_sphere(|wi| {
                    b.pdf(
                        &ShadingContext::default(),
                        wo,
                        wi,
                        &wl,
                        TransportMode::Radiance,
                    )
                });
                assert!((i - 1.0).abs() < 2e-3, "∫pdf = {i}");
                let mut rng = Pcg32::new(1, 2);
                for _ in 0..1000 {
                    let u = Vec2::new(rng.uniform(), rng.uniform());
                    if let Some(s) = b.sample(
                        &ShadingContext::default(),
                        wo,
                        0.5,
                        u,
                        &mut wl.clone(),
                        TransportMode::Radiance,
                    ) {
                        let f = b.eval(
                            &ShadingContext::default(),
                            wo,
                            s.wi,
                            &wl,
                            TransportMode::Radiance,
                        );
                        assert!(((f / s.pdf)[0] - s.weight[0]).abs() < 1e-4);
                    }
                }
            }
        }
    }

    /// Energy: ∫ f cos dω = ρ for the Lambertian lobe (white furnace of the BSDF alone).
    #[test]
    fn diffuse_albedo_is_reflectance() {
        let wl = wl();
        for b in bsdfs() {
            let wo = Vec3::new(0.1, -0.4, 0.9).normalize();
            let albedo = integrate_sphere(|wi| {
                b.eval(
                    &ShadingContext::default(),
                    wo,
                    wi,
                    &wl,
                    TransportMode::Radiance,
                )[0]
            });
            assert!((albedo - 0.7).abs() < 2e-3, "{albedo}");
        }
    }

    #[test]
    fn one_sided_and_two_sided() {
        let wl = wl();
        let [one, two]: [Bsdf; 2] = bsdfs().try_into().unwrap();
        let (wo, wi) = (Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 0.6, -0.8));
        assert!(one
            .eval(
                &ShadingContext::default(),
                wo,
                wi,
                &wl,
                TransportMode::Radiance
            )
            .is_black());
        assert!(one
            .sample(
                &ShadingContext::default(),
                wo,
                0.5,
                Vec2::splat(0.3),
                &mut wl.clone(),
                TransportMode::Radiance
            )
            .is_none());
        assert!(
            (two.eval(
                &ShadingContext::default(),
                wo,
                wi,
                &wl,
                TransportMode::Radiance
            )[0] - 0.7 * 0.8 / std::f32::consts::PI)
                .abs()
                < 1e-6
        );
        let s = two
            .sample(
                &ShadingContext::default(),
                wo,
                0.5,
                Vec2::splat(0.3),
                &mut wl.clone(),
                TransportMode::Radiance,
            )
            .unwrap();
        assert!(s.wi.z < 0.0);
    }
}

#[cfg(test)]
mod wrap_tests;
