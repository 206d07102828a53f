//! The render loop: image tiles in parallel with rayon, each sample a pure function of
//! (seed, pixel, sample index), tiles merged in a fixed order.

use crate::camera::Camera;
use crate::film::{Block, Film, FilmSpec};
use crate::geometry::Ray;
use crate::integrator::{photon_li_xyz, Estimator, Integrator, PhotonMaps};
use crate::sampler::{IndependentSampler, Sampler, SamplerKind, ZSobolSampler};
use crate::scene::Scene;
use crate::spectrum::{color, SampledWavelengths};
use glam::UVec2;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Which sampler to use, with its sample count and seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerSpec {
    /// Independent uniform numbers (Mitsuba's `independent`).
    Independent { spp: u32, seed: u64 },
    /// Owen-scrambled Sobol in Morton order (pbrt-v4's `zsobol`; also Mitsuba's `ldsampler`).
    ZSobol { spp: u32, seed: u64 },
}

impl SamplerSpec {
    /// Samples per pixel.
    pub fn spp(&self) -> u32 {
        match *self {
            SamplerSpec::Independent { spp, .. } | SamplerSpec::ZSobol { spp, .. } => spp,
        }
    }
    /// The sampler's seed.
    pub fn seed(&self) -> u64 {
        match *self {
            SamplerSpec::Independent { seed, .. } | SamplerSpec::ZSobol { seed, .. } => seed,
        }
    }
    /// The same sampler with another sample count.
    pub fn with_spp(self, n: u32) -> Self {
        match self {
            SamplerSpec::Independent { seed, .. } => SamplerSpec::Independent { spp: n, seed },
            SamplerSpec::ZSobol { seed, .. } => SamplerSpec::ZSobol { spp: n, seed },
        }
    }
    /// The same sampler with another seed.
    pub fn with_seed(self, s: u64) -> Self {
        match self {
            SamplerSpec::Independent { spp, .. } => SamplerSpec::Independent { spp, seed: s },
            SamplerSpec::ZSobol { spp, .. } => SamplerSpec::ZSobol { spp, seed: s },
        }
    }
    /// The sampler for a film of `film_size` pixels.
    pub(crate) fn build_sampler(&self, film_size: UVec2) -> Sampler {
        match *self {
            SamplerSpec::Independent { seed, .. } => {
                Sampler::new(SamplerKind::Independent(IndependentSampler::new(seed)))
            }
            SamplerSpec::ZSobol { spp, seed } => Sampler::new(SamplerKind::ZSobol(
                ZSobolSampler::new(spp, film_size, seed),
            )),
        }
    }
}

/// Everything besides the scene that a render needs.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    /// The camera.
    pub camera: Camera,
    /// Film size, crop window and filter.
    pub film: FilmSpec,
    /// Sampler, sample count and seed.
    pub sampler: SamplerSpec,
    /// The integrator.
    pub integrator: Integrator,
}

/// Statistics of a finished render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderStats {
    /// Camera samples taken.
    pub samples: u64,
    /// Samples discarded because their value was NaN or infinite.
    pub invalid_samples: u64,
}

/// Edge length of a render tile in pixels.
pub const TILE_SIZE: u32 = 16;

/// Renders the scene. `progress(done, total)` is called as tiles finish, with counts of camera
/// samples (for `photonmapper`, photons stored and then camera samples; for `sppm`,
/// iterations). Runs on the current rayon pool; the result does not
/// depend on its thread count. Photon integrators trace their photons first.
pub fn render(
    scene: &Scene,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> (Film, RenderStats) {
    match settings.integrator.estimator() {
        Estimator::PhotonMapper(p) => {
            // One count for both passes: photons stored, then camera samples.
            let film = &settings.film;
            let samples = u64::from(film.crop_size.x)
                * u64::from(film.crop_size.y)
                * u64::from(settings.sampler.spp());
            let photons = PhotonMaps::photon_total(scene, p);
            let maps = PhotonMaps::build_reporting(scene, p, settings.sampler.seed(), &|d, _| {
                progress(d, photons + samples)
            });
            render_tiles(
                settings,
                &|d, t| progress(photons + d, photons + t),
                &|ray, wl, sampler| photon_li_xyz(scene, ray, wl, sampler, &maps, p),
            )
        }
        Estimator::Sppm(p) => crate::integrator::sppm::render(scene, settings, p, progress),
        Estimator::PerRay(integrator) => render_tiles(settings, progress, &|ray, wl, sampler| {
            let l = integrator.li(scene, ray, wl, sampler);
            wl.to_xyz(l)
        }),
    }
}

/// The camera pass: `estimate` gives the CIE XYZ radiance along a camera ray.
fn render_tiles(
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    estimate: &(dyn Fn(Ray, &mut SampledWavelengths, &mut Sampler) -> [f32; 3] + Sync),
) -> (Film, RenderStats) {
    let spec = &settings.film;
    let spp = settings.sampler.spp();
    let lo = spec.crop_offset;
    let size = spec.crop_size;
    let tiles_x = size.x.div_ceil(TILE_SIZE);
    let tiles_y = size.y.div_ceil(TILE_SIZE);
    let total = u64::from(size.x) * u64::from(size.y) * u64::from(spp);
    let done = AtomicU64::new(0);
    let invalid = AtomicU64::new(0);
    let tiles: Vec<(UVec2, UVec2)> = (0..tiles_y)
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .map(|(tx, ty)| {
            let a = lo + UVec2::new(tx, ty) * TILE_SIZE;
            let b = (a + UVec2::splat(TILE_SIZE)).min(lo + size);
            (a, b)
        })
        .collect();
    let blocks: Vec<Block> = tiles
        .par_iter()
        .map(|&(a, b)| {
            let mut block = Block::new(a, b, &spec.filter);
            let mut sampler = settings.sampler.build_sampler(spec.size);
            let mut bad = 0u64;
            let aperture_sample = settings.camera.needs_aperture_sample();
            for y in a.y..b.y {
                for x in a.x..b.x {
                    let pixel = UVec2::new(x, y);
                    for s in 0..spp {
                        sampler.start_pixel_sample(pixel, s);
                        let pos = pixel.as_vec2() + sampler.next_2d();
                        let mut wl = SampledWavelengths::sample_visible(sampler.next_1d());
                        // As Mitsuba: the aperture sample is drawn only by cameras that use it.
                        let aperture = if aperture_sample {
                            sampler.next_2d()
                        } else {
                            glam::Vec2::splat(0.5)
                        };
                        let ray = settings.camera.generate_ray(pos, aperture);
                        let rgb = color::xyz_to_linear_srgb(estimate(ray, &mut wl, &mut sampler));
                        if rgb.iter().all(|c| c.is_finite()) {
                            block.put(pos, rgb, &spec.filter);
                        } else {
                            bad += 1;
                        }
                    }
                }
            }
            let n = u64::from((b.x - a.x) * (b.y - a.y)) * u64::from(spp);
            let d = done.fetch_add(n, Ordering::Relaxed) + n;
            invalid.fetch_add(bad, Ordering::Relaxed);
            progress(d, total);
            block
        })
        .collect();
    let mut film = Film::new(spec.clone());
    for b in &blocks {
        film.merge(b);
    }
    (
        film,
        RenderStats {
            samples: total,
            invalid_samples: invalid.load(Ordering::Relaxed),
        },
    )
}
