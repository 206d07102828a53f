//! Analytic checks of the integrators: white furnaces, a point light over a plane, a spherical
//! area light over a plane, path vs direct agreement, and thread-count determinism.

mod common;
use common::{assert_close, estimate};

use glam::{Mat4, UVec2, Vec3};
use turbid_render::bsdf::Bsdf;
use turbid_render::camera::{Camera, FovAxis};
use turbid_render::film::{FilmSpec, Filter};
use turbid_render::geometry::{Ray, Sphere, Transform, TriangleMesh};
use turbid_render::integrator::Integrator;
use turbid_render::light::{Envmap, Light};
use turbid_render::render::{render, RenderSettings, SamplerSpec};
use turbid_render::sampler::{IndependentSampler, Sampler, SamplerKind};
use turbid_render::scene::Scene;
use turbid_render::shape::{rectangle_vertices, Geometry, Shape};
use turbid_render::spectrum::{SampledWavelengths, Spectrum};

fn diffuse(r: f32) -> Bsdf {
    Bsdf::Diffuse {
        reflectance: Spectrum::Constant(r).into(),
    }
}

fn sphere_shape(center: Vec3, radius: f32, bsdf: u32, light: Option<u32>) -> Shape {
    Shape {
        geometry: Geometry::Sphere(Sphere {
            center,
            radius,
            flip_normals: false,
            rotation: glam::Mat3::IDENTITY,
        }),
        bsdf,
        light,
        media: Default::default(),
    }
}

fn plane(half: f32, bsdf: u32) -> Shape {
    let (p, n, uv, i) = rectangle_vertices();
    let t = Transform::new(Mat4::from_scale(Vec3::splat(half))).unwrap();
    Shape {
        geometry: Geometry::Mesh(TriangleMesh::new(p, n, uv, i, &t, false).unwrap()),
        bsdf,
        light: None,
        media: Default::default(),
    }
}

fn integrators() -> Vec<(&'static str, Integrator)> {
    vec![
        ("path", Integrator::path_default()),
        (
            "direct",
            Integrator::Direct {
                emitter_samples: 1,
                bsdf_samples: 1,
                hide_emitters: false,
            },
        ),
        (
            "direct-emitter",
            Integrator::Direct {
                emitter_samples: 2,
                bsdf_samples: 0,
                hide_emitters: false,
            },
        ),
        (
            "direct-bsdf",
            Integrator::Direct {
                emitter_samples: 0,
                bsdf_samples: 2,
                hide_emitters: false,
            },
        ),
    ]
}

/// A convex diffuse object of reflectance ρ under uniform radiance L shows exactly ρ·L.
#[test]
fn white_furnace_constant_environment() {
    for rho in [0.3f32, 1.0] {
        let scene = Scene::new(
            vec![sphere_shape(Vec3::ZERO, 1.0, 0, None)],
            vec![diffuse(rho)],
            vec![Light::Constant {
                radiance: Spectrum::Constant(2.0),
            }],
        )
        .unwrap();
        for dir in [Vec3::Z, Vec3::new(0.1, 0.05, 1.0).normalize()] {
            let ray = Ray::new(Vec3::new(0.0, 0.0, -5.0), dir);
            for (name, integ) in integrators() {
                assert_close(
                    &format!("{name} ρ={rho}"),
                    estimate(&scene, &integ, ray, 40_000, 7),
                    2.0 * f64::from(rho),
                );
            }
            let miss = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::X);
            assert_close(
                "miss",
                estimate(&scene, &Integrator::path_default(), miss, 10, 7),
                2.0,
            );
        }
    }
}

/// The same furnace with a uniform RGB environment map (importance-sampled).
#[test]
fn white_furnace_envmap() {
    let env = Envmap::new(
        16,
        8,
        &vec![[0.5, 0.5, 0.5]; 128],
        1.0,
        Transform::default(),
    );
    let scene = Scene::new(
        vec![sphere_shape(Vec3::ZERO, 1.0, 0, None)],
        vec![diffuse(0.6)],
        vec![Light::Envmap(Box::new(env.clone()))],
    )
    .unwrap();
    let ray = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
    let wl = SampledWavelengths::sample_visible(0.4);
    let l_env = f64::from(env.eval(Vec3::X, &wl)[0]);
    // Fix the hero wavelength: estimate at one λ by rejecting others is wasteful, so compare the
    // ratio ρ = L_sphere / L_env through the integrator's linearity at a fixed wavelength set.
    let mut sampler = Sampler::new(SamplerKind::Independent(IndependentSampler::new(3)));
    let n = 40_000;
    let (mut s, mut s2) = (0f64, 0f64);
    for i in 0..n {
        sampler.start_pixel_sample(UVec2::ZERO, i);
        let _ = sampler.next_1d();
        let l = f64::from(
            Integrator::path_default()
                .per_ray()
                .expect("path is per-ray")
                .li(&scene, ray, &mut wl.clone(), &mut sampler)[0],
        );
        s += l;
        s2 += l * l;
    }
    let mean = s / f64::from(n);
    let err = ((s2 / f64::from(n) - mean * mean).max(0.0) / f64::from(n)).sqrt();
    assert_close("envmap furnace", (mean, err), 0.6 * l_env);
}

/// Ambient occlusion of an unoccluded convex object is exactly its albedo (times D65 white).
#[test]
fn ao_of_convex_object_is_albedo() {
    let scene = Scene::new(
        vec![sphere_shape(Vec3::ZERO, 1.0, 0, None)],
        vec![diffuse(0.4)],
        vec![],
    )
    .unwrap();
    let ao = Integrator::Ao {
        shading_samples: 4,
        ray_length: f32::INFINITY,
    };
    let ray = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
    let wl = SampledWavelengths::sample_visible(0.25);
    let mut sampler = Sampler::new(SamplerKind::Independent(IndependentSampler::new(1)));
    for i in 0..100 {
        sampler.start_pixel_sample(UVec2::ZERO, i);
        let l = ao
            .per_ray()
            .expect("ao is per-ray")
            .li(&scene, ray, &mut wl.clone(), &mut sampler);
        let white = turbid_render::spectrum::cie::d65(wl.lambda[0]);
        assert!((l[0] - 0.4 * white).abs() < 1e-5 * white);
    }
}

/// A point light of intensity I at height h over a diffuse plane: L = ρ/π · I cos θ / d².
#[test]
fn point_light_over_plane_is_exact() {
    let (rho, intensity, h) = (0.5f32, 3.0f32, 2.0f32);
    let scene = Scene::new(
        vec![plane(100.0, 0)],
        vec![diffuse(rho)],
        vec![Light::Point {
            position: Vec3::new(0.0, 0.0, h),
            intensity: Spectrum::Constant(intensity),
        }],
    )
    .unwrap();
    for x in [0.0f32, 1.0, 3.0] {
        let target = Vec3::new(x, 0.5, 0.0);
        let o = Vec3::new(-1.0, -2.0, 4.0);
        let ray = Ray::new(o, (target - o).normalize());
        let d = Vec3::new(0.0, 0.0, h) - target;
        let expected =
            rho / std::f32::consts::PI * intensity * (d.z / d.length()) / d.length_squared();
        for (name, integ) in [
            ("path", Integrator::path_default()),
            (
                "direct",
                Integrator::Direct {
                    emitter_samples: 1,
                    bsdf_samples: 1,
                    hide_emitters: false,
                },
            ),
        ] {
            let (m, e) = estimate(&scene, &integ, ray, 200, 7);
            assert!(
                e < 1e-6 && (m - f64::from(expected)).abs() < 1e-5 * f64::from(expected),
                "{name} at x={x}: {m} vs {expected}"
            );
        }
    }
}

/// A spherical area light of radiance L and radius r at height d over the plane:
/// E = π L (r/d)², so the plane below shows ρ L (r/d)² (both sampling strategies of `direct`).
#[test]
fn spherical_area_light_over_plane() {
    let (rho, radiance, r, d) = (0.8f32, 5.0f32, 0.5f32, 3.0f32);
    let scene = Scene::new(
        vec![
            plane(100.0, 0),
            sphere_shape(Vec3::new(0.0, 0.0, d), r, 1, Some(0)),
        ],
        vec![diffuse(rho), diffuse(0.0)],
        vec![Light::Area {
            shape: 1,
            radiance: Spectrum::Constant(radiance),
        }],
    )
    .unwrap();
    let o = Vec3::new(-1.0, -1.0, 1.0);
    let ray = Ray::new(o, (Vec3::ZERO - o).normalize());
    let expected = f64::from(rho * radiance * (r / d) * (r / d));
    for (name, integ) in integrators() {
        assert_close(name, estimate(&scene, &integ, ray, 100_000, 7), expected);
    }
    // Seen directly, the light shows its radiance.
    let up = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::Z);
    assert_close(
        "emitter",
        estimate(&scene, &Integrator::path_default(), up, 10, 7),
        f64::from(radiance),
    );
}

/// A small scene for image-level tests: a plane, a sphere, an area light and an environment.
fn small_scene() -> (Scene, RenderSettings) {
    let scene = Scene::new(
        vec![
            plane(5.0, 0),
            sphere_shape(Vec3::new(0.0, 0.0, 1.0), 1.0, 1, None),
            sphere_shape(Vec3::new(2.0, 1.0, 4.0), 0.6, 2, Some(0)),
        ],
        vec![
            diffuse(0.7),
            Bsdf::Diffuse {
                reflectance: Spectrum::rgb_albedo([0.8, 0.2, 0.1]).unwrap().into(),
            },
            diffuse(0.0),
        ],
        vec![
            Light::Area {
                shape: 2,
                radiance: Spectrum::rgb_illuminant([8.0, 8.0, 6.0]).unwrap(),
            },
            Light::Constant {
                radiance: Spectrum::D65 { scale: 0.3 },
            },
        ],
    )
    .unwrap();
    let look =
        Mat4::look_at_rh(Vec3::new(0.0, -6.0, 3.0), Vec3::new(0.0, 0.0, 0.8), Vec3::Z).inverse();
    // look_at_rh looks down −z with +x right; Mitsuba cameras look down +z with +x left.
    let to_world = look * Mat4::from_scale(Vec3::new(-1.0, 1.0, -1.0));
    let camera = Camera::perspective(
        Transform::new(to_world).unwrap(),
        UVec2::new(40, 30),
        45.0,
        FovAxis::X,
        0.01,
        1e4,
    )
    .unwrap();
    let settings = RenderSettings {
        camera,
        film: FilmSpec::new(40, 30, Filter::default()),
        sampler: SamplerSpec::Independent { spp: 16, seed: 3 },
        integrator: Integrator::path_default(),
    };
    (scene, settings)
}

fn render_with_threads(scene: &Scene, settings: &RenderSettings, threads: usize) -> Vec<[f32; 3]> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| render(scene, settings, &|_, _| {}).0.develop().pixels)
}

#[test]
fn image_is_independent_of_thread_count() {
    let (scene, mut settings) = small_scene();
    for sampler in [
        SamplerSpec::Independent { spp: 8, seed: 1 },
        SamplerSpec::ZSobol { spp: 8, seed: 1 },
    ] {
        settings.sampler = sampler;
        let a = render_with_threads(&scene, &settings, 1);
        let b = render_with_threads(&scene, &settings, 2);
        let c = render_with_threads(&scene, &settings, 3);
        assert!(a == b && b == c, "{sampler:?}");
        assert!(a.iter().any(|p| p[0] > 0.0));
    }
}

/// With max_depth = 2, `path` computes direct illumination: its image mean equals `direct`'s.
#[test]
fn path_depth_two_agrees_with_direct() {
    let (scene, mut settings) = small_scene();
    settings.sampler = SamplerSpec::Independent { spp: 256, seed: 5 };
    settings.integrator = Integrator::Path {
        max_depth: 2,
        rr_depth: 5,
        hide_emitters: false,
    };
    let a = render(&scene, &settings, &|_, _| {}).0.develop();
    settings.sampler = SamplerSpec::Independent { spp: 256, seed: 6 };
    settings.integrator = Integrator::Direct {
        emitter_samples: 1,
        bsdf_samples: 1,
        hide_emitters: false,
    };
    let b = render(&scene, &settings, &|_, _| {}).0.develop();
    let (ma, mb) = (a.mean(), b.mean());
    for c in 0..3 {
        assert!(
            (ma[c] - mb[c]).abs() < 0.01 * mb[c],
            "channel {c}: {ma:?} vs {mb:?}"
        );
    }
    // And a deeper path adds indirect light.
    settings.integrator = Integrator::path_default();
    let c = render(&scene, &settings, &|_, _| {}).0.develop().mean();
    assert!(c[0] > ma[0] * 1.02);
}

/// A deferred light sample (`Scene::sample_light_deferred`, its spectrum from
/// `Scene::light_sample_value`) is the sample `Scene::sample_light` gives, bit for bit, for
/// area, constant and point lights; and only the lights with one spectrum defer it.
#[test]
fn deferred_light_samples_match_sample_light() {
    let scene = Scene::new(
        vec![
            plane(5.0, 0),
            sphere_shape(Vec3::new(2.0, 1.0, 4.0), 0.6, 1, Some(0)),
        ],
        vec![diffuse(0.7), diffuse(0.0)],
        vec![
            Light::Area {
                shape: 1,
                radiance: Spectrum::rgb_illuminant([8.0, 8.0, 6.0]).unwrap(),
            },
            Light::Constant {
                radiance: Spectrum::rgb_illuminant([0.2, 0.3, 0.4]).unwrap(),
            },
            Light::Point {
                position: Vec3::new(-1.0, 0.5, 3.0),
                intensity: Spectrum::D65 { scale: 5.0 },
            },
        ],
    )
    .unwrap();
    let mut rng = turbid_render::sampler::Pcg32::new(5, 9);
    let mut seen = [0u32; 3];
    for _ in 0..3000 {
        let r = Vec3::new(
            4.0 * rng.uniform() - 2.0,
            4.0 * rng.uniform() - 2.0,
            2.0 * rng.uniform(),
        );
        let (u_select, u) = (rng.uniform(), glam::Vec2::new(rng.uniform(), rng.uniform()));
        let wl = SampledWavelengths::sample_visible(rng.uniform());
        let full = scene.sample_light(r, u_select, u, &wl);
        let deferred = scene.sample_light_deferred(r, u_select, u, &wl);
        let (Some((i, a)), Some((j, b))) = (full, deferred) else {
            assert_eq!(full.is_none(), deferred.is_none());
            continue;
        };
        assert_eq!(i, j);
        seen[i as usize] += 1;
        assert_eq!(a.wi, b.wi);
        assert_eq!(a.dist.to_bits(), b.dist.to_bits());
        assert_eq!(a.pdf.to_bits(), b.pdf.to_bits());
        assert_eq!(a.delta, b.delta);
        let value = scene.light_sample_value(j, &b, &wl);
        assert_eq!(a.value.0.map(f32::to_bits), value.0.map(f32::to_bits));
        assert!(!a.value.is_black());
        // The point light's intensity / d² cannot be deferred; the others are left zero.
        assert_eq!(b.value.is_black(), i != 2, "light {i}");
    }
    assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
}
