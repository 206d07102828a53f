//! Volumetric path tracing with the null-scattering path integral (Miller, Georgiev & Jarosz
//! 2019) in the manner of pbrt-v4's `VolPathIntegrator`: free-flight sampling against a
//! majorant with the hero wavelength, delta tracking for real collisions, ratio tracking for
//! transmittance on shadow rays, and spectral MIS over the path's wavelengths.
//!
//! Besides the throughput β, a path carries the rescaled path densities r_u (of sampling it
//! unidirectionally at each wavelength) and r_l (of reaching its last vertex by light
//! sampling), both relative to the density the path was actually sampled with. A contribution
//! is β·L / avg(r_u + r_l): the balance heuristic over the wavelengths and the two
//! techniques, so that a medium whose σt varies strongly with λ gives no coloured fireflies
//! (pbrt-v4 §14.3.3).
//!
//! Shadow rays pass only `null` surfaces, so from a scattering vertex in a medium that a
//! blocking closed shape encloses with every light outside it (a *sealed* medium, decided at
//! scene build by [`crate::medium::sealed`]: e.g. a medium-filled dielectric cube lit from
//! outside) light sampling would always return zero; there it is skipped, its sampler
//! dimensions still drawn, so the image is bit for bit the one without the shortcut. The
//! light such a medium receives arrives through the boundary by phase and BSDF sampling alone,
//! as it always did.

use crate::bsdf::{Bsdf, ShadedBsdf, TransportMode};
use crate::fastexp;
use crate::geometry::Ray;
use crate::medium::{homogeneous_t_maj, MajorantEvent, Medium, PhaseFunction};
use crate::nested::InteriorList;
use crate::sampler::{hash, Pcg32, Sampler};
use crate::scene::{Scene, SurfaceInteraction};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};

/// Parameters of the `volpath` integrator (Mitsuba's names).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolpathParams {
    /// Longest path in segments (Mitsuba's rule); `u32::MAX` for no limit.
    pub max_depth: u32,
    /// Depth from which Russian roulette is played.
    pub rr_depth: u32,
    /// Emitters seen directly by the camera are black.
    pub hide_emitters: bool,
    /// Spectral MIS over the path's wavelengths (true, the default); false tracks the hero
    /// wavelength alone in media (the secondary wavelengths are dropped on entering one), the
    /// single-wavelength baseline the efficiency study compares against.
    pub spectral_mis: bool,
}

impl Default for VolpathParams {
    fn default() -> Self {
        Self {
            max_depth: u32::MAX,
            rr_depth: 5,
            hide_emitters: false,
            spectral_mis: true,
        }
    }
}

/// The average over the wavelengths still carried (only the hero once the secondaries are
/// terminated: the path was then sampled for the hero alone).
#[inline]
fn mis_average(r: SampledSpectrum, wl: &SampledWavelengths) -> f32 {
    if wl.secondary_terminated() {
        r.0[0]
    } else {
        r.average()
    }
}

/// The coefficients (σa, σs) of the homogeneous medium a path was last in, at the path's
/// wavelengths: a path's λ are fixed, so they are evaluated once per medium and path rather
/// than at every segment and shadow ray.
#[derive(Clone, Copy, Default)]
struct CoefficientCache {
    slot: Option<(u32, SampledSpectrum, SampledSpectrum)>,
}

impl CoefficientCache {
    /// (σa, σs) of medium `m` when it is homogeneous.
    #[inline]
    fn homogeneous(
        &mut self,
        scene: &Scene,
        m: u32,
        wl: &SampledWavelengths,
    ) -> Option<(SampledSpectrum, SampledSpectrum)> {
        if let Some((cached, sa, ss)) = self.slot {
            if cached == m {
                return Some((sa, ss));
            }
        }
        let Medium::Homogeneous(h) = &scene.media[m as usize] else {
            return None;
        };
        let (sa, ss) = h.coefficients.sample(wl);
        self.slot = Some((m, sa, ss));
        Some((sa, ss))
    }
}

/// What scatters light at a path vertex towards the next one.
#[derive(Clone, Copy)]
enum Scatterer<'a> {
    Surface {
        bsdf: ShadedBsdf<'a>,
        si: &'a SurfaceInteraction,
        wo_local: Vec3,
    },
    Medium {
        phase: &'a PhaseFunction,
        p: Vec3,
        wo: Vec3,
    },
}

/// A random number generator for the tracking decisions of one path segment, seeded from the
/// sampler so that the image stays a pure function of (seed, pixel, sample).
#[inline]
fn segment_rng(u: f32, ray: &Ray) -> Pcg32 {
    let o = ray.o.to_array().map(|c| c.to_bits() as u64);
    let d = ray.d.to_array().map(|c| c.to_bits() as u64);
    // The six 32-bit coordinates packed into three words: half the mixing rounds.
    Pcg32::new(
        hash(&[o[0] | o[1] << 32, o[2] | d[0] << 32, d[1] | d[2] << 32]),
        u.to_bits() as u64,
    )
}

/// Transmittance along a shadow ray through media and index-matched (`null`) surfaces, by
/// ratio tracking, with its rescaled densities: (T, r_u, r_l), or None when blocked. Inlined
/// into its one caller: the large returned Option otherwise makes a round trip through memory.
#[inline(always)]
fn transmittance(
    scene: &Scene,
    mut ray: Ray,
    mut medium: Option<u32>,
    mut interior: InteriorList,
    wl: &SampledWavelengths,
    rng: &mut Pcg32,
    cache: &mut CoefficientCache,
) -> Option<(SampledSpectrum, SampledSpectrum, SampledSpectrum)> {
    let mut t_ray = SampledSpectrum::one();
    let mut r_u = SampledSpectrum::one();
    let mut r_l = SampledSpectrum::one();
    loop {
        let hit = scene.intersect(&ray);
        // Light passes index-matched surfaces and the false intersections of nested
        // dielectrics; anything else blocks it.
        let si = match &hit {
            Some(h) => {
                let shape = &scene.shapes[h.shape as usize];
                let null = matches!(scene.bsdfs[shape.bsdf as usize], Bsdf::Null);
                if shape.media.priority.is_none() && !null {
                    return None;
                }
                let si = scene.interaction(&ray, h);
                if let Some(p) = shape.media.priority {
                    if !null && is_true_hit(&interior, h.shape, p, si.sp.n, ray.d) {
                        return None;
                    }
                }
                Some(si)
            }
            None => None,
        };
        if let Some(m) = medium {
            let t_end = hit.as_ref().map_or(ray.t_max, |h| h.t);
            if let Some((sa, ss)) = cache.homogeneous(scene, m, wl) {
                // Exact transmittance: the expected value of ratio tracking against σt (which
                // degenerates to a 0/1 estimate there), with the same density ratios T(λ)/T(λ₀).
                let d = t_end * ray.d.length();
                let tr = fastexp::exp((sa + ss).map(|s| if s > 0.0 { -s * d } else { 0.0 }));
                let t0 = tr.0[0];
                if !(t0 > 0.0) {
                    return None;
                }
                t_ray *= tr;
                r_u *= tr / t0;
                r_l *= tr / t0;
            } else {
                let u = rng.uniform();
                let t_maj =
                    scene.media[m as usize].sample_t_maj(&ray, t_end, u, rng, wl, |ev, rng| {
                        let sigma_n = (ev.sigma_maj - ev.sigma_a - ev.sigma_s).map(|v| v.max(0.0));
                        let pdf = ev.t_maj.0[0] * ev.sigma_maj.0[0];
                        t_ray *= ev.t_maj * sigma_n / pdf;
                        r_l *= ev.t_maj * ev.sigma_maj / pdf;
                        r_u *= ev.t_maj * sigma_n / pdf;
                        // Russian roulette on low transmittance (pbrt-v4's rule).
                        let tr = t_ray / mis_average(r_l + r_u, wl);
                        if tr.max_value() < 0.05 {
                            if rng.uniform() < 0.75 {
                                t_ray = SampledSpectrum::zero();
                            } else {
                                t_ray /= 0.25;
                            }
                        }
                        !t_ray.is_black()
                    });
                let t0 = t_maj.0[0];
                if !(t0 > 0.0) {
                    return None;
                }
                t_ray *= t_maj / t0;
                r_l *= t_maj / t0;
                r_u *= t_maj / t0;
            }
        }
        if t_ray.is_black() || !t_ray.is_finite() {
            return None;
        }
        let (Some(h), Some(si)) = (hit, si) else {
            break;
        };
        medium = cross(scene, h.shape, si.sp.n, ray.d, true, medium, &mut interior);
        let remaining = ray.t_max - h.t;
        ray = si.spawn_ray_to(ray.d, remaining);
    }
    Some((t_ray, r_u, r_l))
}

/// Whether a hit on the prioritised `shape` by a ray along `d` is a true intersection (see
/// [`crate::nested`]); leaving a shape the path was not known to be in counts as true.
#[inline]
fn is_true_hit(interior: &InteriorList, shape: u32, priority: i32, n: Vec3, d: Vec3) -> bool {
    let entering = n.dot(d) < 0.0;
    if entering || interior.contains(shape) {
        interior.is_true_hit(shape, priority)
    } else {
        true
    }
}

/// The medium after leaving a surface of `shape` (geometric normal `n`) along `d_out`;
/// `crossed` when the path goes through the surface. Prioritised shapes update `interior`.
#[inline]
fn cross(
    scene: &Scene,
    shape: u32,
    n: Vec3,
    d_out: Vec3,
    crossed: bool,
    medium: Option<u32>,
    interior: &mut InteriorList,
) -> Option<u32> {
    if !crossed {
        return medium;
    }
    let s = &scene.shapes[shape as usize];
    match s.media.priority {
        Some(p) => interior.cross(&scene.shapes, shape, p, n.dot(d_out) < 0.0),
        None if s.media.is_transition() => s.media.target(n, d_out),
        None => medium,
    }
}

/// The scattering function towards a sampled light: a surface's already evaluated (f, pdf), or
/// a phase function still to be evaluated for the direction `wo` to the previous vertex.
enum Lobe<'a> {
    Evaluated(SampledSpectrum, SampledSpectrum),
    Phase(&'a PhaseFunction, Vec3),
}

/// Next-event estimation from a surface or medium vertex: β·f·T·L / avg(r_l + r_u), where
/// `r_p` are the path's rescaled unidirectional densities.
#[allow(clippy::too_many_arguments)]
fn sample_ld(
    scene: &Scene,
    scatterer: Scatterer,
    medium: Option<u32>,
    interior: &InteriorList,
    wl: &SampledWavelengths,
    (u_light, u_pos): (f32, Vec2),
    rng: &mut Pcg32,
    beta: SampledSpectrum,
    r_p: SampledSpectrum,
    cache: &mut CoefficientCache,
) -> SampledSpectrum {
    let p = match scatterer {
        Scatterer::Surface { si, .. } => si.sp.p,
        Scatterer::Medium { p, .. } => p,
    };
    let Some((_, ls)) = scene.sample_light(p, u_light, u_pos, wl) else {
        return SampledSpectrum::zero();
    };
    if !(ls.pdf > 0.0) || ls.value.is_black() {
        return SampledSpectrum::zero();
    }
    // The surface's f is evaluated before the shadow ray (which a black f saves); the phase
    // function's after it, as inside a medium bounded by a dielectric the ray is mostly blocked.
    let (f_surface, ray, shadow_medium, shadow_interior) = match scatterer {
        Scatterer::Surface { bsdf, si, wo_local } => {
            let wi = si.frame.to_local(ls.wi);
            let f = bsdf.eval(wo_local, wi, wl, TransportMode::Radiance);
            if f.is_black() {
                return SampledSpectrum::zero();
            }
            let pdf = bsdf.pdf(wo_local, wi, wl, TransportMode::Radiance);
            let mut list = *interior;
            let crossed = (wi.z > 0.0) != (wo_local.z > 0.0);
            let wo_world = si.frame.to_world(wo_local);
            let crossed = crossed && (si.sp.n.dot(ls.wi) > 0.0) != (si.sp.n.dot(wo_world) > 0.0);
            let m = cross(scene, si.shape, si.sp.n, ls.wi, crossed, medium, &mut list);
            (
                Lobe::Evaluated(f, SampledSpectrum::splat(pdf)),
                si.spawn_ray_to(ls.wi, ls.dist),
                m,
                list,
            )
        }
        Scatterer::Medium { phase, p, wo } => {
            let t_max = if ls.dist.is_finite() {
                ls.dist * (1.0 - 1e-4)
            } else {
                f32::INFINITY
            };
            (
                Lobe::Phase(phase, wo),
                Ray {
                    o: p,
                    d: ls.wi,
                    t_max,
                },
                medium,
                *interior,
            )
        }
    };
    let Some((t_ray, r_u, r_l)) =
        transmittance(scene, ray, shadow_medium, shadow_interior, wl, rng, cache)
    else {
        return SampledSpectrum::zero();
    };
    let (f_hat, scatter_pdf) = match f_surface {
        Lobe::Evaluated(f, pdf) => (f, pdf),
        Lobe::Phase(phase, wo) => {
            let f = phase.eval(wo, ls.wi, wl);
            if f.is_black() {
                return SampledSpectrum::zero();
            }
            // The phase function's density differs per wavelength for tabulated tables.
            (f, f)
        }
    };
    let r_l = r_l * r_p * ls.pdf;
    let contribution = beta * f_hat * t_ray * ls.value;
    if ls.delta {
        contribution / mis_average(r_l, wl)
    } else {
        let r_u = r_u * r_p * scatter_pdf;
        contribution / mis_average(r_l + r_u, wl)
    }
}

/// Radiance along a camera ray.
pub(super) fn li(
    scene: &Scene,
    mut ray: Ray,
    wl: &mut SampledWavelengths,
    sampler: &mut Sampler,
    params: VolpathParams,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    let mut beta = SampledSpectrum::one();
    let mut r_u = SampledSpectrum::one();
    let mut r_l = SampledSpectrum::one();
    let mut specular_bounce = false;
    let mut eta = 1.0f32;
    let mut depth = 0u32;
    let mut medium = scene.camera_medium;
    let mut interior = InteriorList::default();
    let mut prev_p = ray.o;
    let mut cache = CoefficientCache::default();
    loop {
        let hit = scene.intersect(&ray);
        if let Some(m) = medium {
            if !params.spectral_mis {
                wl.terminate_secondary();
            }
            let wl_now = *wl;
            let t_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t);
            let u = sampler.next_1d();
            let mut rng = segment_rng(u, &ray);
            let mut scattered = false;
            let mut terminated = false;
            let mut next_ray = ray;
            let med = &scene.media[m as usize];
            let sealed = scene.is_sealed(m);
            let homogeneous = cache.homogeneous(scene, m, &wl_now);
            let on_event = |ev: &MajorantEvent, rng: &mut Pcg32| {
                let sm0 = ev.sigma_maj.0[0];
                let sigma_t = ev.sigma_a + ev.sigma_s;
                // A real collision (absorption or scattering) or a null one, chosen with the
                // hero's σt / σ̄. Absorption is carried as the weight σs/σt rather than sampled
                // as an event (implicit capture, as Mitsuba's volpath), which halves the
                // variance of dark media; Russian roulette ends the paths it dims.
                let u_mode = rng.uniform();
                if u_mode < sigma_t.0[0] / sm0 {
                    if depth.saturating_add(1) >= params.max_depth {
                        terminated = true;
                        return false;
                    }
                    let pdf = ev.t_maj.0[0] * sigma_t.0[0];
                    beta *= ev.t_maj * ev.sigma_s / pdf;
                    r_u *= ev.t_maj * sigma_t / pdf;
                    if beta.is_black() || r_u.is_black() {
                        terminated = true;
                        return false;
                    }
                    let wo = -ray.d.normalize();
                    let phase = med.phase();
                    // Mitsuba's `sample_emitters="false"`: no light sampling here; the light
                    // that phase sampling then reaches counts in full, as after a delta lobe.
                    let nee = med.samples_emitters();
                    let u_nee = nee.then(|| (sampler.next_1d(), sampler.next_2d()));
                    let u_phase = sampler.next_2d();
                    // Sampled before light sampling, which does not depend on it, so that the
                    // two overlap in the processor (as in `path`).
                    let ps = phase.sample(wo, u_phase, &wl_now);
                    // In a sealed medium every shadow ray ends on the medium's blocking
                    // boundary (crate::medium::sealed): light sampling would add exactly zero.
                    // Its two sampler dimensions are still drawn, above, so that the rest of the
                    // path, and so the image, stays the same. (Its ratio-tracking numbers come
                    // from `rng`, which this segment no longer uses.)
                    if let (Some(u_nee), false) = (u_nee, sealed) {
                        l += sample_ld(
                            scene,
                            Scatterer::Medium { phase, p: ev.p, wo },
                            medium,
                            &interior,
                            &wl_now,
                            u_nee,
                            rng,
                            beta,
                            r_u,
                            &mut cache,
                        );
                    }
                    let Some(ps) = ps else {
                        terminated = true;
                        return false;
                    };
                    beta *= ps.value / ps.pdf;
                    r_l = r_u / ps.pdf;
                    r_u *= ps.value / ps.pdf;
                    prev_p = ev.p;
                    scattered = true;
                    specular_bounce = !nee;
                    next_ray = Ray::new(ev.p, ps.wi);
                    return false;
                }
                // A null collision.
                let sigma_n = (ev.sigma_maj - sigma_t).map(|v| v.max(0.0));
                let pdf = ev.t_maj.0[0] * sigma_n.0[0];
                if pdf > 0.0 {
                    beta *= ev.t_maj * sigma_n / pdf;
                    r_u *= ev.t_maj * sigma_n / pdf;
                    r_l *= ev.t_maj * ev.sigma_maj / pdf;
                } else {
                    beta = SampledSpectrum::zero();
                }
                !beta.is_black() && !r_u.is_black()
            };
            let t_maj = match homogeneous {
                Some(c) => homogeneous_t_maj(c, &ray, t_max, u, &mut rng, on_event),
                None => med.sample_t_maj(&ray, t_max, u, &mut rng, &wl_now, on_event),
            };
            if terminated || beta.is_black() || r_u.is_black() || !beta.is_finite() {
                return l;
            }
            if scattered {
                ray = next_ray;
                depth += 1;
                if !russian_roulette(&mut beta, r_u, eta, depth, params, sampler, wl) {
                    return l;
                }
                continue;
            }
            let t0 = t_maj.0[0];
            if !(t0 > 0.0) {
                return l;
            }
            beta *= t_maj / t0;
            r_u *= t_maj / t0;
            r_l *= t_maj / t0;
        }

        // The ray reached a surface or left the scene. Emission found after the camera ray or
        // a delta lobe has no light-sampling counterpart to be weighted against.
        let unweighted = depth == 0 || specular_bounce;
        let Some(hit) = hit else {
            if !(params.hide_emitters && depth == 0) {
                for &li in &scene.infinite_lights {
                    let le = scene.lights[li as usize].eval_infinite(ray.d, wl);
                    l += emission(beta, le, r_u, r_l, unweighted, wl, || {
                        scene.light_pdf(li, prev_p, ray.d, Vec3::ZERO, Vec3::ZERO)
                    });
                }
            }
            break;
        };
        let si = scene.interaction(&ray, &hit);
        let shape = &scene.shapes[hit.shape as usize];
        // Inside a shape of higher priority, this surface is not there (see crate::nested).
        let false_hit = shape
            .media
            .priority
            .is_some_and(|p| !is_true_hit(&interior, hit.shape, p, si.sp.n, ray.d));
        let mut bsdf_index = shape.bsdf;
        if !false_hit {
            if shape.media.priority.is_some() {
                let outer = interior.outside_dielectric(&scene.shapes, &scene.bsdfs, hit.shape);
                bsdf_index = scene.nested.interface(shape.bsdf, outer);
            }
            if let (Some(li), false) = (shape.light, params.hide_emitters && depth == 0) {
                let le = scene.lights[li as usize].eval_area(si.sp.n, -ray.d, wl);
                l += emission(beta, le, r_u, r_l, unweighted, wl, || {
                    scene.light_pdf(li, prev_p, ray.d, si.sp.p, si.sp.n)
                });
            }
        }
        let bsdf = scene.bsdf_with(bsdf_index, &si);
        if false_hit || bsdf.is_null() {
            // An index-matched boundary or a false hit: only the medium changes; not a vertex.
            medium = cross(
                scene,
                hit.shape,
                si.sp.n,
                ray.d,
                true,
                medium,
                &mut interior,
            );
            let remaining = ray.t_max - hit.t;
            ray = si.spawn_ray_to(ray.d, remaining);
            continue;
        }
        if depth.saturating_add(1) >= params.max_depth {
            break;
        }
        let wo_local = si.frame.to_local(-ray.d);
        let u_nee = bsdf.is_smooth().then(|| {
            let u = sampler.next_1d();
            (u, (sampler.next_1d(), sampler.next_2d()))
        });
        let u_lobe = sampler.next_1d();
        let u_dir = sampler.next_2d();
        // Sampled before light sampling, which does not depend on it (as in `path`).
        let bs = bsdf.sample(wo_local, u_lobe, u_dir, wl, TransportMode::Radiance);
        if let Some((u, u_ld)) = u_nee {
            let mut rng = segment_rng(u, &ray);
            l += sample_ld(
                scene,
                Scatterer::Surface {
                    bsdf,
                    si: &si,
                    wo_local,
                },
                medium,
                &interior,
                wl,
                u_ld,
                &mut rng,
                beta,
                r_u,
                &mut cache,
            );
        }
        let Some(bs) = bs else {
            break;
        };
        beta *= bs.weight;
        eta *= bs.eta;
        specular_bounce = bs.delta;
        if !bs.delta {
            r_l = r_u / bs.pdf;
        }
        prev_p = si.sp.p;
        let wi = si.frame.to_world(bs.wi);
        let crossed = (si.sp.n.dot(wi) > 0.0) != (si.sp.n.dot(-ray.d) > 0.0);
        medium = cross(
            scene,
            hit.shape,
            si.sp.n,
            wi,
            crossed,
            medium,
            &mut interior,
        );
        ray = si.spawn_ray(wi);
        depth += 1;
        if !russian_roulette(&mut beta, r_u, eta, depth, params, sampler, wl) {
            break;
        }
    }
    l
}

/// β·Le weighted by spectral MIS against light sampling (whose density `light_pdf` gives), or
/// against unidirectional sampling alone when `unweighted`.
#[inline]
fn emission(
    beta: SampledSpectrum,
    le: SampledSpectrum,
    r_u: SampledSpectrum,
    r_l: SampledSpectrum,
    unweighted: bool,
    wl: &SampledWavelengths,
    light_pdf: impl FnOnce() -> f32,
) -> SampledSpectrum {
    if le.is_black() {
        SampledSpectrum::zero()
    } else if unweighted {
        beta * le / mis_average(r_u, wl)
    } else {
        beta * le / mis_average(r_u + r_l * light_pdf(), wl)
    }
}

/// Russian roulette from `rr_depth` on: survive with q = max(β / avg r_u)·η² when that is below
/// 0.95 (Mitsuba 3's probability) and always otherwise — Mitsuba's q = min(·, 0.95) would also
/// play roulette at full throughput, and over the long random walks of a bright medium (where
/// β barely decays) that makes β grow as 0.95⁻ⁿ, giving fireflies. Returns whether to go on.
#[inline(always)]
fn russian_roulette(
    beta: &mut SampledSpectrum,
    r_u: SampledSpectrum,
    eta: f32,
    depth: u32,
    params: VolpathParams,
    sampler: &mut Sampler,
    wl: &SampledWavelengths,
) -> bool {
    let u_rr = sampler.next_1d();
    let throughput = (*beta / mis_average(r_u, wl)).max_value();
    if !(throughput > 0.0) || !throughput.is_finite() {
        return false;
    }
    let q = throughput * eta * eta;
    if depth >= params.rr_depth && q < 0.95 {
        if u_rr >= q {
            return false;
        }
        *beta /= q;
    }
    true
}
