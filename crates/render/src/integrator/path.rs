//! Mitsuba 3's `path` integrator: the same loop, depth rule and Russian roulette, so that images
//! agree where paths are truncated.

use super::{emitted, Mis};
use crate::bsdf::TransportMode;
use crate::geometry::Ray;
use crate::sampler::Sampler;
use crate::sampling::power_heuristic;
use crate::scene::Scene;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};

pub(super) fn li(
    scene: &Scene,
    mut ray: Ray,
    wl: &mut SampledWavelengths,
    sampler: &mut Sampler,
    max_depth: u32,
    rr_depth: u32,
    hide_emitters: bool,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    let mut throughput = SampledSpectrum::one();
    let mut eta = 1.0f32;
    let mut depth = 0u32;
    let mut prev_p = ray.o;
    let mut prev_mis: Option<Mis> = None;
    loop {
        let hit = scene.intersect(&ray);
        let si = hit.map(|h| scene.interaction(&ray, &h));
        if !(hide_emitters && depth == 0) {
            l += throughput * emitted(scene, &ray, si.as_ref(), wl, prev_p, prev_mis);
        }
        let Some(si) = si else { break };
        // Mitsuba: a path of max_depth segments ends at its max_depth-th vertex.
        if depth.saturating_add(1) >= max_depth {
            break;
        }
        let bsdf = scene.bsdf_at(&si);
        let wo = si.frame.to_local(-ray.d);

        // The same sample dimensions whatever happens: light, then BSDF and roulette.
        let u_light = sampler.next_1d();
        let u_pos = sampler.next_2d();
        let u_lobe = sampler.next_1d();
        let u_dir = sampler.next_2d();
        let u_rr = sampler.next_1d();
        // Next-event estimation's light sample, then the BSDF sampled and evaluated towards
        // it at once (a Lambertian reads its reflectance once for both).
        // The light's spectrum is evaluated only for a sample that contributes.
        let light = if bsdf.is_smooth() {
            scene.sample_light_deferred(si.sp.p, u_light, u_pos, wl)
        } else {
            None
        };
        let wi_light = light.as_ref().map(|(_, ls)| si.frame.to_local(ls.wi));
        let (bs, f) =
            bsdf.sample_and_eval(wo, u_lobe, u_dir, wi_light, wl, TransportMode::Radiance);
        if let (Some((li, ls)), Some(wi)) = (light, wi_light) {
            if ls.pdf > 0.0 && !f.is_black() && !scene.occluded(&si.spawn_ray_to(ls.wi, ls.dist)) {
                let w = if ls.delta {
                    1.0
                } else {
                    power_heuristic(ls.pdf, bsdf.pdf(wo, wi, wl, TransportMode::Radiance))
                };
                l += throughput * f * scene.light_sample_value(li, &ls, wl) * (w / ls.pdf);
            }
        }

        // Continue with the BSDF sample.
        let Some(bs) = bs else {
            break;
        };
        throughput *= bs.weight;
        eta *= bs.eta;
        prev_p = si.sp.p;
        prev_mis = if bs.delta {
            None
        } else {
            Some(Mis {
                bsdf_pdf: bs.pdf,
                light_fraction: 1.0,
            })
        };
        ray = si.spawn_ray(si.frame.to_world(bs.wi));
        depth += 1;

        // Russian roulette, Mitsuba 3's rule: from rr_depth on, survive with
        // q = min(max(throughput)·η², 0.95).
        let t_max = throughput.max_value();
        if depth >= rr_depth {
            let q = (t_max * eta * eta).min(0.95);
            if u_rr >= q {
                break;
            }
            throughput /= q;
        }
        if t_max <= 0.0 || !t_max.is_finite() {
            break;
        }
    }
    l
}
