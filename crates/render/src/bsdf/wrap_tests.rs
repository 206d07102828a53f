//! Tests of the wrapping BSDFs (`blendbsdf`, `mask`, `bumpmap`, `normalmap`): sampling against
//! pdf (χ²), pdf normalisation, sample weights against eval / pdf, energy, and the limits in
//! which a wrapper is its nested BSDF.

use super::*;
use crate::geometry::Frame;
use crate::sampler::Pcg32;
use crate::sampling::tests::{assert_chi2, integrate_sphere};
use crate::spectrum::ior::IorSpec;
use crate::spectrum::Spectrum;
use crate::texture::{Bitmap, FilterType, RgbTexture, WrapMode};
use glam::Affine2;
use std::sync::Arc;

const R: TransportMode = TransportMode::Radiance;

fn wl() -> SampledWavelengths {
    SampledWavelengths::sample_visible(0.41)
}
fn c(v: f32) -> Spectrum {
    Spectrum::Constant(v)
}
fn diffuse(r: f32) -> Bsdf {
    Bsdf::Diffuse {
        reflectance: c(r).into(),
    }
}
fn rough_metal(alpha: f32) -> Bsdf {
    Bsdf::RoughConductor(RoughConductor::new(
        MicrofacetDistribution::isotropic(MicrofacetType::Ggx, alpha),
        c(0.2),
        c(3.0),
        c(1.0),
        true,
    ))
}
fn glass() -> Bsdf {
    Bsdf::Dielectric(Dielectric::new(
        IorSpec::Constant(1.5),
        IorSpec::Constant(1.0),
        c(1.0),
        c(1.0),
    ))
}
fn wos() -> [Vec3; 3] {
    [
        Vec3::Z,
        Vec3::new(0.5, -0.3, 0.8).normalize(),
        Vec3::new(-0.9, 0.2, 0.25).normalize(),
    ]
}
/// A 2×2 grey bitmap (bilinear, clamped) over the surface's uv.
fn grey_bitmap(v: [f32; 4]) -> Texture {
    Texture::Bitmap(Arc::new(Bitmap::from_linear_rgb(
        2,
        2,
        &v.map(|g| [g; 3]),
        FilterType::Bilinear,
        WrapMode::Clamp,
        Affine2::IDENTITY,
    )))
}
/// A context with a sheared, non-unit parameterisation and a tilted geometric normal.
fn sheared_ctx(uv: Vec2) -> ShadingContext<'static> {
    ShadingContext {
        uv,
        dpdu: Vec3::new(2.0, 0.0, 0.3),
        dpdv: Vec3::new(0.5, 1.5, -0.2),
        ng: Vec3::new(0.1, 0.0, 1.0).normalize(),
        ..ShadingContext::default()
    }
}
fn u1_of(u: Vec2) -> f32 {
    (u.x * 7919.0 + u.y * 104_729.0).fract()
}

/// χ² of the smooth samples against the pdf; ∫pdf equals the fraction of smooth samples; each
/// smooth sample's weight is eval / pdf and its pdf is `pdf()`. Returns ∫pdf.
fn check_sampling(b: &Bsdf, ctx: &ShadingContext, wo: Vec3) -> f64 {
    let wl = wl();
    let sample = |u: Vec2| {
        b.sample(ctx, wo, u1_of(u), u, &mut wl.clone(), R)
            .filter(|s| !s.delta)
            .map(|s| s.wi)
    };
    let integral = integrate_sphere(|wi| b.pdf(ctx, wo, wi, &wl, R));
    // (wo below the perturbed surface of a one-sided lobe: no smooth samples to test.)
    if integral > 1e-6 {
        assert_chi2(sample, |wi| b.pdf(ctx, wo, wi, &wl, R));
    }
    let (n, mut smooth) = (200_000, 0usize);
    let mut rng = Pcg32::new(9, 4);
    for _ in 0..n {
        let u = Vec2::new(rng.uniform(), rng.uniform());
        let Some(s) = b.sample(ctx, wo, rng.uniform(), u, &mut wl.clone(), R) else {
            continue;
        };
        if s.delta {
            continue;
        }
        smooth += 1;
        let pdf = b.pdf(ctx, wo, s.wi, &wl, R);
        assert!(
            (s.pdf - pdf).abs() <= 1e-3 * pdf.max(1.0),
            "{} vs {pdf}",
            s.pdf
        );
        let f = b.eval(ctx, wo, s.wi, &wl, R)[0];
        assert!(
            (f / s.pdf - s.weight[0]).abs() <= 1e-3 * s.weight[0].max(1.0),
            "weight {} vs f/pdf {}",
            s.weight[0],
            f / s.pdf
        );
    }
    let frac = smooth as f64 / n as f64;
    assert!(
        (integral - frac).abs() < 5e-3,
        "∫pdf {integral} vs smooth fraction {frac}"
    );
    integral
}

/// ∫ f·cos dω (smooth part) plus the mean weight of the delta samples times their share.
fn albedo(b: &Bsdf, ctx: &ShadingContext, wo: Vec3) -> f64 {
    let wl = wl();
    let smooth = integrate_sphere(|wi| b.eval(ctx, wo, wi, &wl, R)[0]);
    let (n, mut delta) = (100_000, 0.0f64);
    let mut rng = Pcg32::new(5, 8);
    for _ in 0..n {
        let u = Vec2::new(rng.uniform(), rng.uniform());
        if let Some(s) = b.sample(ctx, wo, rng.uniform(), u, &mut wl.clone(), R) {
            if s.delta {
                delta += f64::from(s.weight[0]);
            }
        }
    }
    smooth + delta / n as f64
}

fn blends() -> Vec<Bsdf> {
    let tex = grey_bitmap([0.1, 0.9, 0.4, 0.6]);
    vec![
        Bsdf::Blend(Box::new(Blend::new(
            c(0.3).into(),
            diffuse(0.8),
            rough_metal(0.3),
        ))),
        Bsdf::Blend(Box::new(Blend::new(tex, rough_metal(0.5), diffuse(0.5)))),
        Bsdf::Blend(Box::new(Blend::new(c(0.6).into(), glass(), diffuse(0.9)))),
    ]
}

#[test]
fn blend_sampling_matches_pdf() {
    let ctx = ShadingContext::at_uv(Vec2::new(0.3, 0.6));
    for b in blends() {
        for wo in wos() {
            let i = check_sampling(&b, &ctx, wo);
            let Bsdf::Blend(bl) = &b else { unreachable!() };
            let w = f64::from(bl.weight_at(&ctx));
            let parts: Vec<f64> = bl
                .bsdfs
                .iter()
                .map(|p| integrate_sphere(|wi| p.pdf(&ctx, wo, wi, &wl(), R)))
                .collect();
            let expect = (1.0 - w) * parts[0] + w * parts[1];
            assert!((i - expect).abs() < 1e-3, "∫pdf {i} vs {expect}");
        }
    }
    // Two Lambertian lobes: a proper density.
    let b = Bsdf::Blend(Box::new(Blend::new(
        c(0.25).into(),
        diffuse(0.2),
        diffuse(0.9),
    )));
    let i = check_sampling(&b, &ctx, wos()[1]);
    assert!((i - 1.0).abs() < 2e-3, "∫pdf = {i}");
}

/// The blend's albedo is the weighted mean of its components' (white furnace of the BSDF).
#[test]
fn blend_energy_is_the_mix() {
    let ctx = ShadingContext::at_uv(Vec2::new(0.7, 0.2));
    for b in blends() {
        let Bsdf::Blend(bl) = &b else { unreachable!() };
        let w = f64::from(bl.weight_at(&ctx));
        for wo in wos() {
            let a = albedo(&b, &ctx, wo);
            let parts: Vec<f64> = bl.bsdfs.iter().map(|p| albedo(p, &ctx, wo)).collect();
            let expect = (1.0 - w) * parts[0] + w * parts[1];
            assert!((a - expect).abs() < 1e-2, "{a} vs {expect}");
            assert!(a <= 1.0 + 5e-3, "{a}");
        }
    }
    // Weight 0 and 1 are the components themselves.
    let wl = wl();
    let (wo, wi) = (wos()[1], Vec3::new(0.2, 0.3, 0.9).normalize());
    for (w, expect) in [(0.0, diffuse(0.8)), (1.0, rough_metal(0.3))] {
        let b = Blend::new(c(w).into(), diffuse(0.8), rough_metal(0.3));
        let (f, g) = (
            b.eval(&ctx, wo, wi, &wl, R)[0],
            expect.eval(&ctx, wo, wi, &wl, R)[0],
        );
        assert!((f - g).abs() < 1e-6, "{f} vs {g}");
    }
}

#[test]
fn mask_limits_and_sampling() {
    let wl = wl();
    let ctx = ShadingContext::at_uv(Vec2::new(0.4, 0.4));
    let nested = rough_metal(0.4);
    let (wo, wi) = (wos()[1], Vec3::new(-0.2, 0.4, 0.8).normalize());
    // Opacity 0: invisible (no smooth lobe; every sample passes straight through, weight 1).
    let clear = Bsdf::Mask(Box::new(Mask::new(c(0.0).into(), nested.clone())));
    assert!(clear.eval(&ctx, wo, wi, &wl, R).is_black());
    assert_eq!(clear.pdf(&ctx, wo, wi, &wl, R), 0.0);
    for u1 in [0.0, 0.5, 0.999] {
        let s = clear
            .sample(&ctx, wo, u1, Vec2::splat(0.3), &mut wl.clone(), R)
            .unwrap();
        assert!(s.delta && s.transmission && s.wi == -wo && s.weight[0] == 1.0);
    }
    // Opacity 1: the nested BSDF.
    let opaque = Bsdf::Mask(Box::new(Mask::new(c(1.0).into(), nested.clone())));
    assert_eq!(
        opaque.eval(&ctx, wo, wi, &wl, R)[0],
        nested.eval(&ctx, wo, wi, &wl, R)[0]
    );
    assert_eq!(
        opaque.pdf(&ctx, wo, wi, &wl, R),
        nested.pdf(&ctx, wo, wi, &wl, R)
    );
    // A textured opacity: smooth samples follow α·pdf, and the rest pass through.
    let tex = grey_bitmap([0.2, 0.8, 0.5, 0.5]);
    let m = Bsdf::Mask(Box::new(Mask::new(tex, diffuse(0.6))));
    let Bsdf::Mask(mk) = &m else { unreachable!() };
    let a = f64::from(mk.opacity_at(&ctx));
    assert!(a > 0.2 && a < 0.8);
    for wo in wos() {
        let i = check_sampling(&m, &ctx, wo);
        assert!((i - a).abs() < 2e-3, "∫pdf {i} vs α {a}");
        // Energy: α·ρ reflected, 1 − α passed through.
        let alb = albedo(&m, &ctx, wo);
        let expect = a * 0.6 + (1.0 - a);
        assert!((alb - expect).abs() < 1e-2, "{alb} vs {expect}");
    }
}

fn frame_is_orthonormal(f: &Frame) {
    for (a, b) in [(f.s, f.t), (f.t, f.n), (f.n, f.s)] {
        assert!(a.dot(b).abs() < 1e-5);
    }
    for v in [f.s, f.t, f.n] {
        assert!((v.length() - 1.0).abs() < 1e-5);
    }
    assert!((f.s.cross(f.t) - f.n).length() < 1e-5);
}

fn same_bsdf(a: &Bsdf, b: &Bsdf, ctx: &ShadingContext) {
    let wl = wl();
    let mut rng = Pcg32::new(2, 3);
    for wo in wos() {
        for _ in 0..200 {
            let wi = crate::sampling::uniform_sphere(Vec2::new(rng.uniform(), rng.uniform()));
            let (fa, fb) = (
                a.eval(ctx, wo, wi, &wl, R)[0],
                b.eval(ctx, wo, wi, &wl, R)[0],
            );
            assert!((fa - fb).abs() <= 1e-4 * fb.max(1.0), "{fa} vs {fb}");
            let (pa, pb) = (a.pdf(ctx, wo, wi, &wl, R), b.pdf(ctx, wo, wi, &wl, R));
            assert!((pa - pb).abs() <= 1e-4 * pb.max(1.0), "{pa} vs {pb}");
        }
    }
}

/// A constant height and the flat normal (0.5, 0.5, 1) leave the nested BSDF unchanged, on
/// a sheared parameterisation too.
#[test]
fn flat_bump_and_normal_maps_are_the_nested_bsdf() {
    let ctx = ShadingContext {
        ng: Vec3::Z,
        ..sheared_ctx(Vec2::new(0.3, 0.7))
    };
    for nested in [diffuse(0.7), rough_metal(0.2)] {
        let bump = Bsdf::BumpMap(Box::new(BumpMap {
            height: grey_bitmap([0.4; 4]),
            scale: 3.0,
            nested: nested.clone(),
        }));
        same_bsdf(&bump, &nested, &ctx);
        let normal = Bsdf::NormalMap(Box::new(NormalMap {
            normals: RgbTexture::Constant(Vec3::new(0.5, 0.5, 1.0)),
            nested: nested.clone(),
        }));
        same_bsdf(&normal, &nested, &ctx);
    }
}

/// h = a·u tilts the normal to (−a·∂p/∂u-direction): with ∂p/∂u = x, ∂p/∂v = y the bumped
/// normal is (−a, 0, 1)/√(1 + a²).
#[test]
fn bump_map_tilts_by_the_height_gradient() {
    // Texel centres at u = ¼, ¾: the ramp 0 → 1 over ½ of u has slope 2 between them.
    let ramp = grey_bitmap([0.0, 1.0, 0.0, 1.0]);
    let b = BumpMap {
        height: ramp,
        scale: 0.25,
        nested: diffuse(0.5),
    };
    let f = b.frame(&ShadingContext::at_uv(Vec2::new(0.5, 0.5)));
    let expect = Vec3::new(-0.5, 0.0, 1.0).normalize();
    assert!((f.n - expect).length() < 1e-5, "{}", f.n);
    frame_is_orthonormal(&f);
    // Sheared parameterisation, tilted geometric normal: still orthonormal, on ng's side.
    let f = b.frame(&sheared_ctx(Vec2::new(0.5, 0.5)));
    frame_is_orthonormal(&f);
    assert!(f.n.dot(sheared_ctx(Vec2::ZERO).ng) > 0.0);
}

#[test]
fn normal_map_frame() {
    let n = NormalMap {
        normals: RgbTexture::Constant(Vec3::new(0.8, 0.35, 0.9)),
        nested: diffuse(0.5),
    };
    let ctx = sheared_ctx(Vec2::ZERO);
    let f = n.frame(&ctx);
    let expect = Vec3::new(0.6, -0.3, 0.8).normalize();
    assert!((f.n - expect).length() < 1e-6, "{}", f.n);
    frame_is_orthonormal(&f);
    // The tangent is ∂p/∂u made orthogonal to n: in the plane of n and ∂p/∂u.
    assert!(f.t.dot(ctx.dpdu).abs() < 1e-5 && f.s.dot(ctx.dpdu) > 0.0);
}

/// Sampling through a perturbed frame: χ², ∫pdf = the fraction of samples kept (those on
/// the same side of both frames), weights = eval / pdf, for bumped and normal-mapped lobes.
#[test]
fn perturbed_sampling_matches_pdf() {
    let ctx = sheared_ctx(Vec2::new(0.5, 0.5));
    let tilted = RgbTexture::Constant(Vec3::new(0.75, 0.4, 0.85));
    for nested in [diffuse(0.8), rough_metal(0.4)] {
        let bump = Bsdf::BumpMap(Box::new(BumpMap {
            height: grey_bitmap([0.0, 1.0, 0.2, 0.6]),
            scale: 0.3,
            nested: nested.clone(),
        }));
        let normal = Bsdf::NormalMap(Box::new(NormalMap {
            normals: tilted.clone(),
            nested,
        }));
        for b in [bump, normal] {
            for wo in wos() {
                let i = check_sampling(&b, &ctx, wo);
                assert!(i <= 1.0 + 2e-3, "{i}");
                // Energy: no more than the nested BSDF can reflect.
                assert!(albedo(&b, &ctx, wo) <= 1.0 + 5e-3);
            }
        }
    }
    // Specular events of a bumped mirror are the mirror's in the perturbed frame.
    let mirror = Bsdf::NormalMap(Box::new(NormalMap {
        normals: tilted,
        nested: Bsdf::Conductor(Conductor::mirror()),
    }));
    let Bsdf::NormalMap(nm) = &mirror else {
        unreachable!()
    };
    let f = nm.frame(&ctx);
    let wo = wos()[1];
    let e = mirror
        .specular_events(&ctx, wo, &mut wl(), R)
        .unwrap()
        .reflection
        .unwrap();
    let expect = 2.0 * wo.dot(f.n) * f.n - wo;
    assert!((e.wi - expect).length() < 1e-5, "{} vs {expect}", e.wi);
}

/// `sample_and_eval` returns what `sample` and `eval` return, bit for bit, for the BSDFs it
/// handles itself (Lambertian, also two-sided and textured; rough conductors) and for those it
/// passes on; from both sides of the surface, with and without a light direction.
#[test]
fn sample_and_eval_is_sample_then_eval() {
    let textured = Bsdf::Diffuse {
        reflectance: grey_bitmap([0.1, 0.9, 0.4, 0.6]),
    };
    let bsdfs = [
        diffuse(0.7),
        Bsdf::TwoSided(Box::new(diffuse(0.3))),
        Bsdf::TwoSided(Box::new(textured.clone())),
        textured,
        rough_metal(0.3),
        Bsdf::TwoSided(Box::new(rough_metal(0.2))),
        // Anisotropic Beckmann, sampled from D cos θm rather than the visible normals, with a
        // textured specular reflectance.
        Bsdf::RoughConductor(RoughConductor::new(
            MicrofacetDistribution::new(MicrofacetType::Beckmann, 0.1, 0.4),
            c(0.3),
            c(2.5),
            grey_bitmap([0.2, 0.8, 0.5, 1.0]),
            false,
        )),
        glass(),
        blends().remove(0),
    ];
    let mut rng = Pcg32::new(17, 5);
    let mut checked = 0;
    for b in &bsdfs {
        for i in 0..400 {
            let ctx = sheared_ctx(Vec2::new(rng.uniform(), rng.uniform()));
            let mut dir =
                || crate::sampling::uniform_sphere(Vec2::new(rng.uniform(), rng.uniform()));
            let (wo, wi) = (dir(), dir());
            let wi = (i % 4 != 0).then_some(wi);
            let (u1, u2) = (rng.uniform(), Vec2::new(rng.uniform(), rng.uniform()));
            let (mut wa, mut wb) = (wl(), wl());
            let (s, f) = b.sample_and_eval(&ctx, wo, u1, u2, wi, &mut wa, R);
            let want_s = b.sample(&ctx, wo, u1, u2, &mut wb, R);
            let want_f = wi.map_or(SampledSpectrum::zero(), |wi| b.eval(&ctx, wo, wi, &wb, R));
            let bits = |v: SampledSpectrum| v.0.map(f32::to_bits);
            assert_eq!(bits(f), bits(want_f), "{b:?}: eval at wo {wo} wi {wi:?}");
            match (s, want_s) {
                (Some(s), Some(w)) => {
                    assert_eq!(
                        s.wi.to_array().map(f32::to_bits),
                        w.wi.to_array().map(f32::to_bits)
                    );
                    assert_eq!(bits(s.weight), bits(w.weight));
                    assert_eq!(
                        (s.pdf.to_bits(), s.delta, s.eta.to_bits(), s.transmission),
                        (w.pdf.to_bits(), w.delta, w.eta.to_bits(), w.transmission)
                    );
                    checked += 1;
                }
                (None, None) => {}
                (s, w) => panic!("{b:?} at wo {wo}: {s:?} against {w:?}"),
            }
            assert_eq!(wa.pdf.map(f32::to_bits), wb.pdf.map(f32::to_bits));
        }
    }
    assert!(checked > 1000, "{checked} samples compared");
}
