//! Participating media: the coefficients σa(λ), σs(λ) (per scene unit) and the phase function
//! of the radiative transfer equation, and free-flight sampling against a majorant for the
//! null-scattering path integral (Novák et al. 2014; Miller et al. 2019; pbrt-v4 §14.2).

pub mod grid;
pub mod phase;
pub mod sealed;

pub use grid::{GridMedium, VolumeGrid};
pub use phase::{PhaseFunction, PhaseSample};

use crate::fastexp;
use crate::geometry::Ray;
use crate::sampler::Pcg32;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::Vec3;
use std::sync::Arc;

/// How a medium's coefficients are given.
#[derive(Clone, Debug, PartialEq)]
pub enum Coefficients {
    /// Mitsuba's form: σt = `scale`·`sigma_t`, σs = σt·`albedo`.
    ExtinctionAlbedo {
        /// Extinction coefficient before `scale` (per scene unit).
        sigma_t: Spectrum,
        /// Single-scattering albedo ∈ [0, 1].
        albedo: Spectrum,
        /// Multiplier of the extinction.
        scale: f32,
    },
    /// Our extension: the absorption and scattering coefficients themselves (per scene unit).
    AbsorptionScattering {
        /// Absorption coefficient σa.
        sigma_a: Spectrum,
        /// Scattering coefficient σs.
        sigma_s: Spectrum,
    },
}

impl Coefficients {
    /// (σa, σs) at the wavelengths of a path.
    #[inline]
    pub fn sample(&self, wl: &SampledWavelengths) -> (SampledSpectrum, SampledSpectrum) {
        match self {
            Coefficients::ExtinctionAlbedo {
                sigma_t,
                albedo,
                scale,
            } => {
                let st = sigma_t.sample(wl) * *scale;
                let a = albedo.sample(wl);
                let ss = st * a;
                (st - ss, ss)
            }
            Coefficients::AbsorptionScattering { sigma_a, sigma_s } => {
                (sigma_a.sample(wl), sigma_s.sample(wl))
            }
        }
    }
}

/// A medium of constant coefficients (Mitsuba's `homogeneous`).
#[derive(Clone, Debug, PartialEq)]
pub struct HomogeneousMedium {
    /// σa and σs.
    pub coefficients: Coefficients,
    /// The phase function.
    pub phase: PhaseFunction,
    /// Mitsuba's `sample_emitters` (default true): whether volpath samples lights at
    /// collisions in this medium; without, light is found only by phase-function sampling.
    pub sample_emitters: bool,
}

/// A participating medium.
#[derive(Clone, Debug)]
pub enum Medium {
    /// Constant coefficients everywhere (Mitsuba's `homogeneous`).
    Homogeneous(HomogeneousMedium),
    /// Coefficients from voxel grids inside a box (Mitsuba's `heterogeneous`).
    Grid(Arc<GridMedium>),
}

/// The medium at a tentative collision along a ray, sampled against the majorant.
#[derive(Clone, Copy, Debug)]
pub struct MajorantEvent {
    /// Position of the collision.
    pub p: Vec3,
    /// Distance along the ray (units of |ray.d|).
    pub t: f32,
    /// Absorption coefficient at `p`.
    pub sigma_a: SampledSpectrum,
    /// Scattering coefficient at `p`.
    pub sigma_s: SampledSpectrum,
    /// The majorant σ̄ ≥ σa + σs of the segment holding `p`.
    pub sigma_maj: SampledSpectrum,
    /// Majorant transmittance exp(−σ̄ Δt) since the previous event (or the ray origin).
    pub t_maj: SampledSpectrum,
}

/// A stretch of a ray with a constant majorant.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MajorantSegment {
    pub t_min: f32,
    pub t_max: f32,
    pub sigma_maj: SampledSpectrum,
}

/// The largest finite parameter used for rays that do not end (a medium with no boundary).
const T_FAR: f32 = 1e30;

impl Medium {
    /// The phase function at `p` (the same everywhere for turbid's media).
    #[inline]
    pub fn phase(&self) -> &PhaseFunction {
        match self {
            Medium::Homogeneous(h) => &h.phase,
            Medium::Grid(g) => &g.phase,
        }
    }

    /// Whether volpath samples lights at collisions in this medium (Mitsuba's
    /// `sample_emitters`).
    #[inline]
    pub fn samples_emitters(&self) -> bool {
        match self {
            Medium::Homogeneous(h) => h.sample_emitters,
            Medium::Grid(g) => g.sample_emitters,
        }
    }

    /// (σa, σs) at `p`.
    #[inline]
    pub fn coefficients_at(
        &self,
        p: Vec3,
        wl: &SampledWavelengths,
    ) -> (SampledSpectrum, SampledSpectrum) {
        match self {
            Medium::Homogeneous(h) => h.coefficients.sample(wl),
            Medium::Grid(g) => g.coefficients_at(p, wl),
        }
    }

    /// Samples tentative collisions along `ray` up to `t_max` with the hero wavelength's
    /// majorant (pbrt-v4's `SampleT_maj`). `callback` sees each collision and returns whether to
    /// go on; `u` is the first uniform number and `rng` supplies the rest (and is lent to the
    /// callback). Returns the majorant transmittance from the last collision to `t_max` (ones
    /// if the callback stopped).
    pub fn sample_t_maj(
        &self,
        ray: &Ray,
        t_max: f32,
        mut u: f32,
        rng: &mut Pcg32,
        wl: &SampledWavelengths,
        mut callback: impl FnMut(&MajorantEvent, &mut Pcg32) -> bool,
    ) -> SampledSpectrum {
        let g = match self {
            Medium::Homogeneous(h) => {
                return homogeneous_t_maj(h.coefficients.sample(wl), ray, t_max, u, rng, callback)
            }
            Medium::Grid(g) => g,
        };
        let Some((d, len, t_max)) = unit_span(ray, t_max) else {
            return SampledSpectrum::one();
        };
        let unit = Ray { o: ray.o, d, t_max };
        let mut t_maj = SampledSpectrum::one();
        let mut run = |seg: MajorantSegment, t_maj: &mut SampledSpectrum| -> bool {
            let sm = seg.sigma_maj;
            if sm.0[0] <= 0.0 {
                *t_maj *= fastexp::exp(-sm * (seg.t_max - seg.t_min));
                return true;
            }
            let mut t = seg.t_min;
            loop {
                let dt = -fastexp::ln_f32((1.0 - u).max(f32::MIN_POSITIVE)) / sm.0[0];
                u = rng.uniform();
                if t + dt >= seg.t_max {
                    *t_maj *= fastexp::exp(-sm * (seg.t_max - t));
                    return true;
                }
                t += dt;
                *t_maj *= fastexp::exp(-sm * dt);
                let p = unit.o + unit.d * t;
                let (sigma_a, sigma_s) = g.coefficients_at(p, wl);
                let ev = MajorantEvent {
                    p,
                    t: t / len,
                    sigma_a,
                    sigma_s,
                    sigma_maj: sm,
                    t_maj: *t_maj,
                };
                if !callback(&ev, rng) {
                    return false;
                }
                *t_maj = SampledSpectrum::one();
            }
        };
        let mut stopped = false;
        g.for_each_segment(&unit, wl, |seg| {
            if run(seg, &mut t_maj) {
                true
            } else {
                stopped = true;
                false
            }
        });
        if stopped {
            return SampledSpectrum::one();
        }
        t_maj
    }
}

/// The unit direction, the length of `ray.d`, and `t_max` (in units of `ray.d`) as a distance
/// along the unit direction (capped at [`T_FAR`]): tracking works with unit directions so that
/// coefficients are per scene unit. `None` when `ray.d` has zero (or NaN) length.
#[inline(always)]
fn unit_span(ray: &Ray, t_max: f32) -> Option<(Vec3, f32, f32)> {
    let len = ray.d.length();
    if !(len > 0.0) {
        return None;
    }
    let t_max = if t_max.is_finite() {
        (t_max * len).min(T_FAR)
    } else {
        T_FAR
    };
    Some((ray.d / len, len, t_max))
}

/// [`Medium::sample_t_maj`] for a homogeneous medium whose (σa, σs) at the path's wavelengths
/// are `coefficients` (per scene unit): the majorant is σt itself, so this is delta tracking
/// with analytic free-flight distances. Callers that track many segments through the same
/// medium evaluate the coefficients once per path rather than once per segment.
#[inline(always)]
pub fn homogeneous_t_maj(
    coefficients: (SampledSpectrum, SampledSpectrum),
    ray: &Ray,
    t_max: f32,
    mut u: f32,
    rng: &mut Pcg32,
    mut callback: impl FnMut(&MajorantEvent, &mut Pcg32) -> bool,
) -> SampledSpectrum {
    let Some((d, len, t_max)) = unit_span(ray, t_max) else {
        return SampledSpectrum::one();
    };
    let (sigma_a, sigma_s) = coefficients;
    let sm = sigma_a + sigma_s;
    if sm.0[0] <= 0.0 {
        return fastexp::exp(-sm * t_max);
    }
    let mut t = 0.0f32;
    loop {
        // Free-flight distance with the hero's σt (pbrt-v4 eq. 14.2 inverted: t = −ln(1−u)/σ).
        let dt = -fastexp::ln_f32((1.0 - u).max(f32::MIN_POSITIVE)) / sm.0[0];
        u = rng.uniform();
        if t + dt >= t_max {
            return fastexp::exp(-sm * (t_max - t));
        }
        t += dt;
        let ev = MajorantEvent {
            p: ray.o + d * t,
            t: t / len,
            sigma_a,
            sigma_s,
            sigma_maj: sm,
            t_maj: fastexp::exp(-sm * dt),
        };
        if !callback(&ev, rng) {
            return SampledSpectrum::one();
        }
    }
}
