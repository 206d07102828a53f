//! Mitsuba 3's `principled` BSDF: the Disney "principled" model that Blender exports write
//! (Burley 2012, "Physically Based Shading at Disney"; Burley 2015, "Extending the Disney BRDF
//! to a BSDF with Integrated Subsurface Scattering"), with Mitsuba's parameters, defaults,
//! lobe weights and lobe-selection probabilities so that images agree with Mitsuba's.
//!
//! Lobes, weighted by brdf = (1 − metallic)(1 − spec_trans) and bsdf = (1 − metallic) spec_trans:
//! - a Disney diffuse with retro-reflection (and Hanrahan–Krueger-like "flatness"), brdf;
//! - sheen, sheen (1 − metallic), sampled through the diffuse lobe;
//! - the main GGX reflection with a Fresnel term blending the dielectric, metallic and tinted
//!   Schlick responses;
//! - GGX transmission (spec_trans), through the relative index η, weight bsdf √base_color;
//! - a GTR1 clearcoat (Schlick F₀ = 0.04, fixed Smith-GGX α = 0.25 masking).
//!
//! The back side (wo below the surface) is the inside of the dielectric: reflection and
//! transmission only, with the pure dielectric Fresnel term times bsdf, as in Mitsuba.

use super::fresnel::{fresnel_dielectric, reflect_about, refract_about};
use super::microfacet::{MicrofacetDistribution, MicrofacetType};
use super::{BsdfSample, TransportMode};
use crate::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use crate::spectrum::cie::y_bar;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use crate::texture::{ShadingContext, Texture};
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// How the dielectric index is given: Mitsuba's `eta`, or `specular` ∈ [0, 12.5), the
/// normal-incidence reflectance in units of 8 %, with η = 2/(1 − √(0.08 specular)) − 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PrincipledIor {
    /// Relative index η = interior / exterior.
    Eta(f32),
    /// Mitsuba's `specular` (default 0.5, i.e. η = 1.5).
    Specular(f32),
}

/// The parameters of [`Principled`], named and defaulted as in Mitsuba 3 (all dimensionless,
/// in [0, 1] except the index and the sampling rates).
#[derive(Clone, Debug)]
pub struct PrincipledParams {
    /// Colour of the diffuse, metallic and transmission lobes (default 0.5).
    pub base_color: Texture,
    /// Roughness of the main specular lobes; α = roughness² (default 0.5).
    pub roughness: Texture,
    /// Degree of anisotropy, 0 isotropic (default 0).
    pub anisotropic: Texture,
    /// Metallicness (default 0).
    pub metallic: Texture,
    /// Blend of the reflecting (0) and the transmitting (1) base (default 0).
    pub spec_trans: Texture,
    /// Fraction of base-colour tint on the dielectric reflection (default 0).
    pub spec_tint: Texture,
    /// Weight of the sheen lobe (default 0).
    pub sheen: Texture,
    /// Fraction of base-colour tint on the sheen (default 0).
    pub sheen_tint: Texture,
    /// Blend of the diffuse (0) and the fake-subsurface (1) response (default 0).
    pub flatness: Texture,
    /// Weight of the clearcoat lobe (default 0).
    pub clearcoat: Texture,
    /// Glossiness of the clearcoat: GTR1 α from 0.1 (0) to 0.001 (1) (default 0).
    pub clearcoat_gloss: Texture,
    /// The dielectric index (default `specular` = 0.5).
    pub ior: PrincipledIor,
    /// Relative rate of choosing the main specular lobes when sampling (default 1).
    pub main_specular_sampling_rate: f32,
    /// Relative rate of choosing the clearcoat when sampling (default 1).
    pub clearcoat_sampling_rate: f32,
    /// Relative rate of choosing the diffuse lobe when sampling (default 1).
    pub diffuse_reflectance_sampling_rate: f32,
}

impl Default for PrincipledParams {
    fn default() -> Self {
        let c = |v: f32| Texture::Constant(Spectrum::Constant(v));
        Self {
            base_color: c(0.5),
            roughness: c(0.5),
            anisotropic: c(0.0),
            metallic: c(0.0),
            spec_trans: c(0.0),
            spec_tint: c(0.0),
            sheen: c(0.0),
            sheen_tint: c(0.0),
            flatness: c(0.0),
            clearcoat: c(0.0),
            clearcoat_gloss: c(0.0),
            ior: PrincipledIor::Specular(0.5),
            main_specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
            diffuse_reflectance_sampling_rate: 1.0,
        }
    }
}

/// Which optional lobes are on: a parameter that is absent or the constant 0 switches its
/// code path off, as Mitsuba's `get_flag` (this only matters for η = 1 with transmission).
#[derive(Clone, Copy, Debug, Default)]
struct Flags {
    spec_trans: bool,
    clearcoat: bool,
    sheen: bool,
    sheen_tint: bool,
    anisotropic: bool,
    metallic: bool,
    spec_tint: bool,
    flatness: bool,
}

/// Mitsuba 3's `principled` BSDF.
#[derive(Clone, Debug)]
pub struct Principled {
    p: PrincipledParams,
    eta: f32,
    has: Flags,
}

/// The scalar parameters at one hit.
#[derive(Clone, Copy, Debug)]
struct Local {
    roughness: f32,
    metallic: f32,
    clearcoat: f32,
    /// Weight of the reflecting base, (1 − metallic)(1 − spec_trans).
    brdf: f32,
    /// Weight of the transmitting base, (1 − metallic) spec_trans.
    bsdf: f32,
    dist: MicrofacetDistribution,
}

/// Lobe-selection probabilities (normalised).
#[derive(Clone, Copy, Debug)]
struct Probs {
    reflect: f32,
    trans: f32,
    clearcoat: f32,
    diffuse: f32,
}

/// Schlick's weight (1 − cos)⁵ (Schlick 1994, eq. 15), cos clamped to [0, 1].
#[inline]
fn schlick_weight(c: f32) -> f32 {
    let m = (1.0 - c).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// Schlick's Fresnel approximation R₀ + (1 − R₀)(1 − cos)⁵ with Mitsuba's choice of angle: the
/// transmitted one when light goes towards the optically thinner side.
#[inline]
fn schlick_weight_at(cos_theta: f32, eta: f32) -> f32 {
    let eta_it = if cos_theta >= 0.0 { eta } else { 1.0 / eta };
    if eta_it > 1.0 {
        schlick_weight(cos_theta.abs())
    } else {
        let cos_t2 = 1.0 - (1.0 - cos_theta * cos_theta) / (eta_it * eta_it);
        schlick_weight(cos_t2.max(0.0).sqrt())
    }
}

/// Normal-incidence reflectance ((η − 1)/(η + 1))² (Fresnel at θ = 0).
#[inline]
fn schlick_r0(eta: f32) -> f32 {
    ((eta - 1.0) / (eta + 1.0)).powi(2)
}

/// Burley's GTR1 ("generalised Trowbridge–Reitz", γ = 1) distribution of the clearcoat:
/// D(m) = (α² − 1) / (π ln α² (1 + (α² − 1) cos²θm)) (Burley 2012, appendix B.2, eq. 4).
#[derive(Clone, Copy, Debug)]
struct Gtr1 {
    alpha2: f32,
    norm: f32,
}

impl Gtr1 {
    fn new(alpha: f32) -> Self {
        let alpha2 = alpha * alpha;
        Self {
            alpha2,
            norm: (alpha2 - 1.0) / (PI * alpha2.ln()),
        }
    }

    #[inline]
    fn d(&self, m: Vec3) -> f32 {
        let c = m.z;
        let r = self.norm / (1.0 + (self.alpha2 - 1.0) * c * c);
        if r * c > 1e-20 {
            r
        } else {
            0.0
        }
    }

    /// Density of [`Self::sample`]: D(m) cos θm.
    #[inline]
    fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 {
            0.0
        } else {
            m.z * self.d(m)
        }
    }

    /// Inverts the CDF of D cos: cos²θ = (1 − α^{2(1−u)}) / (1 − α²) (Burley 2012, B.2, eq. 5).
    fn sample(&self, u: Vec2) -> Vec3 {
        let (sp, cp) = crate::fastexp::sin_cos_turn(u.x);
        let cos2 = (1.0 - self.alpha2.powf(1.0 - u.y)) / (1.0 - self.alpha2);
        let (s, c) = ((1.0 - cos2).max(0.0).sqrt(), cos2.max(0.0).sqrt());
        Vec3::new(cp * s, sp * s, c)
    }
}

/// The micro-normal `m` can produce the pair: both directions on its front for reflection, wo
/// on its front and wi behind it for refraction (`m` taken on wo's side of the surface).
#[inline]
fn compatible(m: Vec3, wo: Vec3, wi: Vec3, cos_o: f32, reflection: bool) -> bool {
    let m = if cos_o < 0.0 { -m } else { m };
    wo.dot(m) > 0.0
        && if reflection {
            wi.dot(m) > 0.0
        } else {
            wi.dot(m) < 0.0
        }
}

/// Mitsuba's spectral luminance of the path's samples: the mean of ȳ(λ) s(λ).
#[inline]
fn luminance(s: &SampledSpectrum, wl: &SampledWavelengths) -> f32 {
    let n = wl.lambda.len();
    (0..n).map(|i| y_bar(wl.lambda[i]) * s[i]).sum::<f32>() / n as f32
}

/// Masking of the clearcoat: separable Smith GGX with the fixed α = 0.25 of Burley 2012.
const CLEARCOAT_MASKING: MicrofacetDistribution = MicrofacetDistribution {
    kind: MicrofacetType::Ggx,
    alpha_u: 0.25,
    alpha_v: 0.25,
};

fn is_zero(t: &Texture) -> bool {
    matches!(t, Texture::Constant(Spectrum::Constant(v)) if *v == 0.0)
}

impl Principled {
    /// A principled BSDF. As Mitsuba, η = 1 (or `specular` = 0) is nudged to 1.001 (10⁻³) when
    /// the transmission lobe is on, where an index-matched interface is not plausible.
    pub fn new(p: PrincipledParams) -> Self {
        let has = Flags {
            spec_trans: !is_zero(&p.spec_trans),
            clearcoat: !is_zero(&p.clearcoat),
            sheen: !is_zero(&p.sheen),
            sheen_tint: !is_zero(&p.sheen_tint),
            anisotropic: !is_zero(&p.anisotropic),
            metallic: !is_zero(&p.metallic),
            spec_tint: !is_zero(&p.spec_tint),
            flatness: !is_zero(&p.flatness),
        };
        let eta = match p.ior {
            PrincipledIor::Eta(e) if has.spec_trans && e == 1.0 => 1.001,
            PrincipledIor::Eta(e) => e,
            PrincipledIor::Specular(s) => {
                let s = if has.spec_trans && s == 0.0 { 1e-3 } else { s };
                // Inverse of F₀ = ((η − 1)/(η + 1))² = 0.08 specular.
                2.0 / (1.0 - (0.08 * s).sqrt()) - 1.0
            }
        };
        Self { p, eta, has }
    }

    /// The parameters.
    pub fn params(&self) -> &PrincipledParams {
        &self.p
    }

    /// The relative index η of the dielectric (interior / exterior).
    pub fn eta(&self) -> f32 {
        self.eta
    }

    /// True: diffuse and glossy lobes.
    pub fn has_smooth_lobe(&self) -> bool {
        true
    }

    #[inline]
    fn opt(&self, on: bool, t: &Texture, ctx: &ShadingContext) -> f32 {
        if on {
            t.eval_float(ctx)
        } else {
            0.0
        }
    }

    /// The parameters that sampling and the pdf need, at the hit.
    fn local(&self, ctx: &ShadingContext) -> Local {
        let roughness = self.p.roughness.eval_float(ctx);
        let anisotropic = self.opt(self.has.anisotropic, &self.p.anisotropic, ctx);
        let spec_trans = self.opt(self.has.spec_trans, &self.p.spec_trans, ctx);
        let metallic = self.opt(self.has.metallic, &self.p.metallic, ctx);
        let clearcoat = self.opt(self.has.clearcoat, &self.p.clearcoat, ctx);
        // α = roughness², stretched by the aspect √(1 − 0.9 anisotropic) (Burley 2012, B.2).
        let r2 = roughness * roughness;
        let (ax, ay) = if self.has.anisotropic {
            let aspect = (1.0 - 0.9 * anisotropic).max(1e-8).sqrt();
            (r2 / aspect, r2 * aspect)
        } else {
            (r2, r2)
        };
        Local {
            roughness,
            metallic,
            clearcoat,
            brdf: (1.0 - metallic) * (1.0 - spec_trans),
            bsdf: (1.0 - metallic) * spec_trans,
            dist: MicrofacetDistribution::new(MicrofacetType::Ggx, ax.max(0.001), ay.max(0.001)),
        }
    }

    /// Mitsuba's lobe-selection probabilities given the dielectric Fresnel term `f` at the
    /// micro-normal: on the front, specular : clearcoat : diffuse = rate_s : ¼ clearcoat rate_c
    /// : brdf rate_d, the specular share split by F between reflection and transmission; inside,
    /// reflection F and transmission 1 − F.
    #[inline]
    fn probs(&self, l: &Local, front: bool, f: f32) -> Probs {
        let rs = self.p.main_specular_sampling_rate;
        let (reflect, trans, clearcoat, diffuse) = if front {
            (
                rs * (1.0 - l.bsdf * (1.0 - f)),
                if self.has.spec_trans {
                    rs * l.bsdf * (1.0 - f)
                } else {
                    0.0
                },
                if self.has.clearcoat {
                    0.25 * l.clearcoat * self.p.clearcoat_sampling_rate
                } else {
                    0.0
                },
                l.brdf * self.p.diffuse_reflectance_sampling_rate,
            )
        } else {
            (f, if self.has.spec_trans { 1.0 - f } else { 0.0 }, 0.0, 0.0)
        };
        let total = reflect + trans + clearcoat + diffuse;
        let k = if total > 0.0 { 1.0 / total } else { 0.0 };
        Probs {
            reflect: reflect * k,
            trans: trans * k,
            clearcoat: clearcoat * k,
            diffuse: diffuse * k,
        }
    }

    /// The generalised half vector of (wo, wi), on the outer side (None when undefined).
    #[inline]
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<Vec3> {
        let reflect = wo.z * wi.z > 0.0;
        let eta_path = if wo.z > 0.0 { self.eta } else { 1.0 / self.eta };
        // Walter et al. 2007, eq. 16: h ∝ −(ηᵢ wo + ηₜ wi) for refraction.
        let h = (wo + wi * if reflect { 1.0 } else { eta_path }).normalize();
        if !h.is_finite() {
            return None;
        }
        Some(if h.z < 0.0 { -h } else { h })
    }

    /// The principled Fresnel term of the main reflection at wo·h = `cos`: the dielectric F
    /// weighted (1 − metallic)(1 − spec_tint) plus Schlick terms with F₀ = base_color
    /// (metallic) and F₀ = c_tint F₀(η) ((1 − metallic) spec_tint); inside, bsdf F.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn fresnel(
        &self,
        l: &Local,
        f_d: f32,
        spec_tint: f32,
        base: &SampledSpectrum,
        lum: f32,
        cos: f32,
        front: bool,
    ) -> SampledSpectrum {
        if !front {
            return SampledSpectrum::splat(l.bsdf * f_d);
        }
        let mut f = SampledSpectrum::splat((1.0 - l.metallic) * (1.0 - spec_tint) * f_d);
        if self.has.metallic || self.has.spec_tint {
            let w = schlick_weight_at(cos, self.eta);
            // R₀ + (1 − R₀) w for each term.
            let schlick = |r0: SampledSpectrum| r0 + (SampledSpectrum::one() - r0) * w;
            if self.has.metallic {
                f += schlick(*base) * l.metallic;
            }
            if self.has.spec_tint {
                let eta_it = if cos >= 0.0 { self.eta } else { 1.0 / self.eta };
                let c_tint = if lum > 0.0 {
                    *base / lum
                } else {
                    SampledSpectrum::one()
                };
                f += schlick(c_tint * schlick_r0(eta_it)) * ((1.0 - l.metallic) * spec_tint);
            }
        }
        f
    }

    /// f(wo, wi)·|cos θi|.
    pub fn eval(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        mode: TransportMode,
    ) -> SampledSpectrum {
        self.eval_local(&self.local(ctx), ctx, wo, wi, wl, mode)
    }

    fn eval_local(
        &self,
        l: &Local,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        wl: &SampledWavelengths,
        mode: TransportMode,
    ) -> SampledSpectrum {
        let (cos_o, cos_i) = (wo.z, wi.z);
        let mut value = SampledSpectrum::zero();
        if cos_o == 0.0 {
            return value;
        }
        let Some(h) = self.half_vector(wo, wi) else {
            return value;
        };
        let reflect = cos_o * cos_i > 0.0;
        let refract = cos_o * cos_i < 0.0;
        let front = cos_o > 0.0;
        let eta_path = if front { self.eta } else { 1.0 / self.eta };
        let (o_h, i_h) = (wo.dot(h), wi.dot(h));
        let f_d = fresnel_dielectric(o_h, self.eta).0;
        let spec_reflect = reflect && compatible(h, wo, wi, cos_o, true) && f_d > 0.0;
        let clearcoat_on = self.has.clearcoat
            && l.clearcoat > 0.0
            && reflect
            && front
            && compatible(h, wo, wi, cos_o, true);
        let spec_trans = self.has.spec_trans
            && l.bsdf > 0.0
            && refract
            && compatible(h, wo, wi, cos_o, false)
            && f_d < 1.0;
        let diffuse = l.brdf > 0.0 && reflect && front;
        if !(spec_reflect || clearcoat_on || spec_trans || diffuse) {
            return value;
        }
        let base = self.p.base_color.sample(ctx, wl);
        let needs_lum = self.has.spec_tint || self.has.sheen_tint;
        let lum = if needs_lum { luminance(&base, wl) } else { 1.0 };
        let (d, g) = (l.dist.d(h), l.dist.g(wo, wi, h));

        if spec_reflect {
            let spec_tint = self.opt(self.has.spec_tint, &self.p.spec_tint, ctx);
            let f = self.fresnel(l, f_d, spec_tint, &base, lum, o_h, front);
            // Walter et al. 2007, eq. 20, times cos θi.
            value += f * (d * g / (4.0 * cos_o.abs()));
        }
        if spec_trans {
            // Walter et al. 2007, eq. 21, times cos θi; radiance is compressed by 1/η².
            let scale = match mode {
                TransportMode::Radiance => 1.0 / (eta_path * eta_path),
                TransportMode::Importance => 1.0,
            };
            let denom = o_h + eta_path * i_h;
            let t = (scale * (1.0 - f_d) * d * g * eta_path * eta_path * o_h * i_h
                / (cos_o * denom * denom))
                .abs();
            value += base.map(f32::sqrt) * (l.bsdf * t);
        }
        if clearcoat_on {
            let gloss = self.p.clearcoat_gloss.eval_float(ctx);
            // Schlick with F₀ = 0.04 (index 1.5), GTR1 with α = lerp(0.1, 0.001, gloss).
            let w = schlick_weight_at(o_h, self.eta);
            let f = 0.04 + 0.96 * w;
            let gtr = Gtr1::new(0.1 + (0.001 - 0.1) * gloss);
            let gc = CLEARCOAT_MASKING.g(wo, wi, h);
            // Mitsuba's clearcoat value ¼ clearcoat F D G |cos θi| (Burley's 0.25 weight).
            value += SampledSpectrum::splat(0.25 * l.clearcoat * f * gtr.d(h) * gc * cos_i.abs());
        }
        if diffuse {
            // Burley 2012, §5.3: Schlick-shaped diffuse and retro-reflection, F_D90 − 1 = R_R.
            let fi = schlick_weight(cos_i.abs());
            let fo = schlick_weight(cos_o.abs());
            let f_diff = (1.0 - 0.5 * fo) * (1.0 - 0.5 * fi);
            let cos_d = h.dot(wi);
            let rr = 2.0 * l.roughness * cos_d * cos_d;
            let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
            let shape = if self.has.flatness {
                let flatness = self.p.flatness.eval_float(ctx);
                // Burley 2012, §5.3: Hanrahan–Krueger-like subsurface, F_SS90 = roughness cos²θd.
                let fss90 = 0.5 * rr;
                let fss = (1.0 + (fss90 - 1.0) * fi) * (1.0 + (fss90 - 1.0) * fo);
                let f_ss = 1.25 * (fss * (1.0 / (cos_i.abs() + cos_o.abs()) - 0.5) + 0.5);
                let a = f_diff + f_retro;
                a + (f_ss - a) * flatness
            } else {
                f_diff + f_retro
            };
            value += base * (l.brdf * cos_i.abs() * FRAC_1_PI * shape);
            let sheen = self.opt(self.has.sheen, &self.p.sheen, ctx);
            if sheen > 0.0 && 1.0 - l.metallic > 0.0 {
                // Burley 2012, §5.4: sheen (1 − cos θd)⁵, tinted towards the base hue.
                let fd = schlick_weight(cos_d.abs());
                let c = if self.has.sheen_tint {
                    let t = self.p.sheen_tint.eval_float(ctx);
                    let c_tint = if lum > 0.0 {
                        base / lum
                    } else {
                        SampledSpectrum::one()
                    };
                    SampledSpectrum::one() + (c_tint - SampledSpectrum::one()) * t
                } else {
                    SampledSpectrum::one()
                };
                value += c * (sheen * (1.0 - l.metallic) * fd * cos_i.abs());
            }
        }
        value
    }

    /// Solid-angle density of [`Self::sample`].
    pub fn pdf(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        wi: Vec3,
        _wl: &SampledWavelengths,
        _mode: TransportMode,
    ) -> f32 {
        self.pdf_local(&self.local(ctx), ctx, wo, wi)
    }

    fn pdf_local(&self, l: &Local, ctx: &ShadingContext, wo: Vec3, wi: Vec3) -> f32 {
        let cos_o = wo.z;
        if cos_o == 0.0 {
            return 0.0;
        }
        let Some(h) = self.half_vector(wo, wi) else {
            return 0.0;
        };
        let front = cos_o > 0.0;
        // Sampling never leaves the inside of an opaque base (Mitsuba's pdf is not 0 there,
        // where eval is).
        if !(front || (self.has.spec_trans && l.bsdf > 0.0)) {
            return 0.0;
        }
        let reflect = cos_o * wi.z > 0.0;
        let refract = cos_o * wi.z < 0.0;
        let eta_path = if front { self.eta } else { 1.0 / self.eta };
        let (o_h, i_h) = (wo.dot(h), wi.dot(h));
        let pr = self.probs(l, front, fresnel_dielectric(o_h, self.eta).0);
        // |dh/dwi|: 1/(4 |wi·h|) for reflection, η²|wi·h| / (wo·h + η wi·h)² for refraction
        // (Walter et al. 2007, eqs. 14 and 17).
        let jacobian = if refract && self.has.spec_trans {
            let denom = o_h + eta_path * i_h;
            (eta_path * eta_path * i_h / (denom * denom)).abs()
        } else {
            (1.0 / (4.0 * i_h)).abs()
        };
        let wo_up = if front { wo } else { -wo };
        let mut pdf = 0.0;
        let reflect_ok = reflect && compatible(h, wo, wi, cos_o, true);
        if reflect_ok {
            pdf += pr.reflect * l.dist.pdf_visible(wo_up, h) * jacobian;
            if self.has.clearcoat {
                let gloss = self.p.clearcoat_gloss.eval_float(ctx);
                pdf += pr.clearcoat * Gtr1::new(0.1 + (0.001 - 0.1) * gloss).pdf(h) * jacobian;
            }
        }
        if reflect {
            pdf += pr.diffuse * cosine_hemisphere_pdf(wi.z);
        }
        if self.has.spec_trans && refract && compatible(h, wo, wi, cos_o, false) {
            pdf += pr.trans * l.dist.pdf_visible(wo_up, h) * jacobian;
        }
        pdf
    }

    /// Chooses a lobe with Mitsuba's probabilities (given F at a visible GGX normal sampled
    /// from `u2`) and samples it; weight = eval / pdf of the mixture.
    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u1: f32,
        u2: Vec2,
        wl: &mut SampledWavelengths,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let cos_o = wo.z;
        if cos_o == 0.0 {
            return None;
        }
        let l = self.local(ctx);
        let front = cos_o > 0.0;
        if !(front || (self.has.spec_trans && l.bsdf > 0.0)) {
            return None;
        }
        let wo_up = if front { wo } else { -wo };
        let m = l.dist.sample_visible(wo_up, u2);
        let (f_d, cos_t, eta_it, eta_ti) = fresnel_dielectric(wo.dot(m), self.eta);
        let pr = self.probs(&l, front, f_d);
        let (wi, eta, transmission) = if u1 < pr.diffuse {
            let wi = cosine_hemisphere(u2);
            if wi.z * cos_o <= 0.0 {
                return None;
            }
            (wi, 1.0, false)
        } else if u1 < pr.diffuse + pr.clearcoat {
            let gloss = self.p.clearcoat_gloss.eval_float(ctx);
            let mc = Gtr1::new(0.1 + (0.001 - 0.1) * gloss).sample(u2);
            let wi = reflect_about(wo, mc);
            if wi.z * cos_o <= 0.0 || !compatible(mc, wo, wi, cos_o, true) {
                return None;
            }
            (wi, 1.0, false)
        } else if u1 < pr.diffuse + pr.clearcoat + pr.trans {
            let wi = refract_about(wo, m, cos_t, eta_ti);
            if wi.z * cos_o >= 0.0 || !compatible(m, wo, wi, cos_o, false) {
                return None;
            }
            (wi, eta_it, true)
        } else {
            let wi = reflect_about(wo, m);
            if wi.z * cos_o <= 0.0 || !compatible(m, wo, wi, cos_o, true) {
                return None;
            }
            (wi, 1.0, false)
        };
        let pdf = self.pdf_local(&l, ctx, wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        let weight = self.eval_local(&l, ctx, wo, wi, wl, mode) / pdf;
        Some(BsdfSample {
            wi,
            weight,
            pdf,
            delta: false,
            eta,
            transmission,
        })
    }
}

#[cfg(test)]
#[path = "principled_tests.rs"]
mod tests;
