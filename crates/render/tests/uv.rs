//! A sphere's hits compute uv and ∂p/∂v only for BSDFs that read them
//! (`Bsdf::reads_uv`), and the rest of the surface data is the same either way.

use glam::{Affine2, Mat3, Vec3};
use turbid_render::bsdf::bump::BumpMap;
use turbid_render::bsdf::{Blend, Bsdf};
use turbid_render::geometry::{Ray, Sphere};
use turbid_render::scene::Scene;
use turbid_render::shape::{Geometry, Shape};
use turbid_render::spectrum::Spectrum;
use turbid_render::texture::{Checkerboard, Texture};

fn constant(v: f32) -> Texture {
    Texture::Constant(Spectrum::Constant(v))
}

fn checker() -> Texture {
    Texture::Checkerboard(Box::new(Checkerboard {
        color0: constant(0.2),
        color1: constant(0.8),
        to_uv: Affine2::IDENTITY,
    }))
}

fn diffuse(t: Texture) -> Bsdf {
    Bsdf::Diffuse { reflectance: t }
}

#[test]
fn reads_uv_finds_textures_and_bump_maps() {
    assert!(!diffuse(constant(0.5)).reads_uv());
    assert!(diffuse(checker()).reads_uv());
    assert!(!Bsdf::TwoSided(Box::new(diffuse(constant(0.5)))).reads_uv());
    assert!(Bsdf::TwoSided(Box::new(diffuse(checker()))).reads_uv());
    assert!(!Bsdf::Null.reads_uv());
    let blend =
        |w: Texture, a: Bsdf| Bsdf::Blend(Box::new(Blend::new(w, a, diffuse(constant(0.1)))));
    assert!(!blend(constant(0.3), diffuse(constant(0.5))).reads_uv());
    assert!(blend(checker(), diffuse(constant(0.5))).reads_uv());
    assert!(blend(constant(0.3), diffuse(checker())).reads_uv());
    // A bump map differentiates its height in uv, constant or not.
    let bump = Bsdf::BumpMap(Box::new(BumpMap {
        height: constant(0.0),
        scale: 1.0,
        nested: diffuse(constant(0.5)),
    }));
    assert!(bump.reads_uv());
}

#[test]
fn sphere_hits_skip_uv_only_where_unread() {
    let rotation = Mat3::from_rotation_y(0.7) * Mat3::from_rotation_x(-0.4);
    let sphere = |x: f32, bsdf: u32| Shape {
        geometry: Geometry::Sphere(Sphere {
            center: Vec3::new(x, 0.0, 0.0),
            radius: 0.8,
            flip_normals: false,
            rotation,
        }),
        bsdf,
        light: None,
        media: Default::default(),
    };
    let bsdfs = vec![diffuse(constant(0.5)), diffuse(checker())];
    let scene = Scene::new(vec![sphere(-2.0, 0), sphere(2.0, 1)], bsdfs, Vec::new()).unwrap();
    for (x, textured) in [(-2.0f32, false), (2.0, true)] {
        for (dy, dz) in [(0.1f32, 0.2f32), (-0.5, 0.3), (0.6, -0.4)] {
            let ray = Ray {
                o: Vec3::new(x, dy, 5.0),
                d: Vec3::new(0.0, 0.0, -1.0) + Vec3::new(0.0, 0.0, dz * 0.01),
                t_max: f32::INFINITY,
            };
            let hit = scene.intersect(&ray).expect("the ray points at the sphere");
            let si = scene.interaction(&ray, &hit);
            let Geometry::Sphere(s) = &scene.shapes[hit.shape as usize].geometry else {
                unreachable!()
            };
            let full = s.surface_point(ray.o + hit.t * ray.d);
            assert_eq!(si.sp.p, full.p);
            assert_eq!(si.sp.n, full.n);
            assert_eq!(
                si.sp.dpdu, full.dpdu,
                "the shading frame follows ∂p/∂u either way"
            );
            if textured {
                assert_eq!(si.sp.uv, full.uv);
                assert_eq!(si.sp.dpdv, full.dpdv);
                assert!(full.uv != glam::Vec2::ZERO);
            } else {
                assert_eq!(si.sp.uv, glam::Vec2::ZERO);
                assert_eq!(si.sp.dpdv, Vec3::ZERO);
            }
        }
    }
}
