//! Integrators: estimators of the radiance arriving along a camera ray.

mod ao;
mod direct;
mod path;
pub mod photon;
pub mod photon_beam;
pub mod photon_beams;
pub mod photon_map;
mod photon_volume;
pub mod photonmapper;
pub mod sppm;
mod volpath;
mod whitted;

pub use photonmapper::{PhotonMapperParams, PhotonMaps};
pub use sppm::SppmParams;
pub use volpath::VolpathParams;
pub use whitted::WhittedParams;

use crate::geometry::Ray;
use crate::sampler::Sampler;
use crate::scene::Scene;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};

/// The integrators of turbid, with Mitsuba 3's parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Integrator {
    /// Unidirectional path tracing with next-event estimation and MIS (Mitsuba's `path`).
    Path {
        /// Longest path in segments (1: emitters seen directly, 2: direct lighting);
        /// `u32::MAX` for no limit (Mitsuba's −1).
        max_depth: u32,
        /// Depth from which Russian roulette is played.
        rr_depth: u32,
        /// Emitters seen directly by the camera are black.
        hide_emitters: bool,
    },
    /// Volumetric path tracing with the null-scattering path integral and spectral MIS
    /// (Mitsuba's `volpath`; pbrt-v4's `volpath`).
    Volpath(VolpathParams),
    /// Direct illumination by emitter and BSDF sampling combined with MIS (the lecture's soft
    /// shadows; Mitsuba's `direct`).
    Direct {
        /// Light samples per shading point.
        emitter_samples: u32,
        /// BSDF samples per shading point.
        bsdf_samples: u32,
        /// Emitters seen directly by the camera are black.
        hide_emitters: bool,
    },
    /// The lecture's recursive ray tracer: splitting or Russian roulette at specular surfaces,
    /// direct lighting elsewhere.
    Whitted(WhittedParams),
    /// Photon mapping with a global, a caustic and a volume map and final gathering (Jensen's
    /// practical guide; Mitsuba 0.6's `photonmapper`). Needs a photon pre-pass: render it with
    /// [`crate::render::render`] (it has no [`Integrator::per_ray`] estimate).
    PhotonMapper(PhotonMapperParams),
    /// Stochastic progressive photon mapping (Hachisuka & Jensen 2009; pbrt-v4's `sppm`):
    /// consistent as iterations grow. Rendered by [`crate::render::render`] alone.
    Sppm(SppmParams),
    /// Ambient occlusion: the surface's diffuse albedo under a white (D65) sky, times the
    /// cosine-weighted fraction of the hemisphere that is unoccluded within `ray_length`.
    Ao {
        /// Occlusion rays per shading point.
        shading_samples: u32,
        /// Longest occlusion ray (scene units).
        ray_length: f32,
    },
}

impl Integrator {
    /// Mitsuba's `path` with its defaults (max_depth −1, rr_depth 5).
    pub fn path_default() -> Self {
        Integrator::Path {
            max_depth: u32::MAX,
            rr_depth: 5,
            hide_emitters: false,
        }
    }

    /// True for the integrators that trace photons before the camera pass (those without an
    /// [`Integrator::per_ray`] estimate).
    pub fn needs_photon_pass(&self) -> bool {
        matches!(self, Integrator::PhotonMapper(_) | Integrator::Sppm(_))
    }

    /// How this integrator estimates an image: per camera ray, or with a photon pass first.
    pub fn estimator(&self) -> Estimator<'_> {
        Estimator::PerRay(match *self {
            Integrator::Path {
                max_depth,
                rr_depth,
                hide_emitters,
            } => RayIntegrator::Path {
                max_depth,
                rr_depth,
                hide_emitters,
            },
            Integrator::Volpath(p) => RayIntegrator::Volpath(p),
            Integrator::Direct {
                emitter_samples,
                bsdf_samples,
                hide_emitters,
            } => RayIntegrator::Direct {
                emitter_samples,
                bsdf_samples,
                hide_emitters,
            },
            Integrator::Whitted(p) => RayIntegrator::Whitted(p),
            Integrator::Ao {
                shading_samples,
                ray_length,
            } => RayIntegrator::Ao {
                shading_samples,
                ray_length,
            },
            Integrator::PhotonMapper(ref p) => return Estimator::PhotonMapper(p),
            Integrator::Sppm(ref p) => return Estimator::Sppm(p),
        })
    }

    /// The per-ray estimator of this integrator, or [`NeedsPhotonPass`] for the photon
    /// integrators, whose estimates need the photon maps that [`crate::render::render`]
    /// builds first.
    pub fn per_ray(&self) -> Result<RayIntegrator, NeedsPhotonPass> {
        match self.estimator() {
            Estimator::PerRay(r) => Ok(r),
            Estimator::PhotonMapper(_) => Err(NeedsPhotonPass("photonmapper")),
            Estimator::Sppm(_) => Err(NeedsPhotonPass("sppm")),
        }
    }
}

/// An [`Integrator`] split by how it renders (see [`Integrator::estimator`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Estimator<'a> {
    /// A function of one camera ray.
    PerRay(RayIntegrator),
    /// Photon maps first, then per-ray estimates with them.
    PhotonMapper(&'a PhotonMapperParams),
    /// Alternating camera and photon passes.
    Sppm(&'a SppmParams),
}

/// The integrator named (its Mitsuba name) traces photons before the camera pass, so it has
/// no per-ray estimate: render it with [`crate::render::render`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NeedsPhotonPass(pub &'static str);

impl std::fmt::Display for NeedsPhotonPass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the {} integrator traces photons first and has no per-ray estimate (render the whole image)",
            self.0
        )
    }
}

impl std::error::Error for NeedsPhotonPass {}

/// The integrators whose estimate is a function of one camera ray: the variants of
/// [`Integrator`] without a photon pass, with the same parameters (see there). Obtained from
/// [`Integrator::per_ray`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RayIntegrator {
    /// [`Integrator::Path`].
    Path {
        /// Longest path in segments (`u32::MAX`: no limit).
        max_depth: u32,
        /// Depth from which Russian roulette is played.
        rr_depth: u32,
        /// Emitters seen directly by the camera are black.
        hide_emitters: bool,
    },
    /// [`Integrator::Volpath`].
    Volpath(VolpathParams),
    /// [`Integrator::Direct`].
    Direct {
        /// Light samples per shading point.
        emitter_samples: u32,
        /// BSDF samples per shading point.
        bsdf_samples: u32,
        /// Emitters seen directly by the camera are black.
        hide_emitters: bool,
    },
    /// [`Integrator::Whitted`].
    Whitted(WhittedParams),
    /// [`Integrator::Ao`].
    Ao {
        /// Occlusion rays per shading point.
        shading_samples: u32,
        /// Longest occlusion ray (scene units).
        ray_length: f32,
    },
}

impl RayIntegrator {
    /// Radiance along `ray` at the wavelengths `wl` (which a dispersive event may reduce to the
    /// hero wavelength, see [`SampledWavelengths::terminate_secondary`]).
    #[inline]
    pub fn li(
        &self,
        scene: &Scene,
        ray: Ray,
        wl: &mut SampledWavelengths,
        sampler: &mut Sampler,
    ) -> SampledSpectrum {
        match *self {
            RayIntegrator::Path {
                max_depth,
                rr_depth,
                hide_emitters,
            } => path::li(scene, ray, wl, sampler, max_depth, rr_depth, hide_emitters),
            RayIntegrator::Direct {
                emitter_samples,
                bsdf_samples,
                hide_emitters,
            } => direct::li(
                scene,
                ray,
                wl,
                sampler,
                emitter_samples,
                bsdf_samples,
                hide_emitters,
            ),
            RayIntegrator::Ao {
                shading_samples,
                ray_length,
            } => ao::li(scene, ray, wl, sampler, shading_samples, ray_length),
            RayIntegrator::Whitted(p) => whitted::li(scene, ray, wl, sampler, p),
            RayIntegrator::Volpath(p) => volpath::li(scene, ray, wl, sampler, p),
        }
    }
}

/// Radiance along a camera ray for the photon mapper with its prepared `maps`, in CIE XYZ.
#[inline]
pub fn photon_li_xyz(
    scene: &Scene,
    ray: Ray,
    wl: &mut SampledWavelengths,
    sampler: &mut Sampler,
    maps: &PhotonMaps,
    params: &PhotonMapperParams,
) -> [f32; 3] {
    let (l, xyz) = photonmapper::li(scene, ray, wl, sampler, maps, params);
    let c = wl.to_xyz(l);
    [c[0] + xyz[0], c[1] + xyz[1], c[2] + xyz[2]]
}

/// How a BSDF-sampled ray that reaches a light is weighted against light sampling: the power
/// heuristic of `bsdf_pdf` against the light-sampling density times `light_fraction` (the share
/// of light samples, 1 for `path`; Veach 1997, eq. 9.13 with sample counts).
#[derive(Clone, Copy, Debug)]
struct Mis {
    bsdf_pdf: f32,
    light_fraction: f32,
}

/// Radiance the lights emit towards a ray that hit an emitting shape or left the scene,
/// weighted by MIS against light sampling from `prev_p`; `mis` is None for camera rays and
/// delta lobes (no MIS).
#[inline(always)]
fn emitted(
    scene: &Scene,
    ray: &Ray,
    hit: Option<&crate::scene::SurfaceInteraction>,
    wl: &SampledWavelengths,
    prev_p: glam::Vec3,
    mis: Option<Mis>,
) -> SampledSpectrum {
    use crate::sampling::power_heuristic;
    let weight = |li: u32, p: glam::Vec3, n: glam::Vec3| match mis {
        None => 1.0,
        Some(m) => power_heuristic(
            m.bsdf_pdf,
            scene.light_pdf(li, prev_p, ray.d, p, n) * m.light_fraction,
        ),
    };
    let mut l = SampledSpectrum::zero();
    match hit {
        Some(si) => {
            if let Some(li) = scene.shapes[si.shape as usize].light {
                let le = scene.lights[li as usize].eval_area(si.sp.n, -ray.d, wl);
                if !le.is_black() {
                    l += le * weight(li, si.sp.p, si.sp.n);
                }
            }
        }
        None => {
            for &li in &scene.infinite_lights {
                let le = scene.lights[li as usize].eval_infinite(ray.d, wl);
                if !le.is_black() {
                    l += le * weight(li, glam::Vec3::ZERO, glam::Vec3::ZERO);
                }
            }
        }
    }
    l
}
