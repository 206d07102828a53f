//! Sealed media (`turbid_render::medium::sealed`): which media are recognised as unreachable
//! by shadow rays (a medium-filled dielectric cube or sphere lit from outside is; a light
//! inside, an open or inside-out mesh, a null boundary, a second shape naming the medium, a
//! priority, a sensor in the medium are not), and that `volpath` skipping light sampling in
//! them gives bit for bit the radiance it gives without the shortcut.

use glam::{Mat3, Mat4, UVec2, Vec3};
use turbid_render::bsdf::{Bsdf, Dielectric};
use turbid_render::geometry::{Ray, Sphere, Transform, TriangleMesh};
use turbid_render::integrator::{Integrator, VolpathParams};
use turbid_render::light::Light;
use turbid_render::medium::{Coefficients, HomogeneousMedium, Medium, PhaseFunction};
use turbid_render::sampler::{IndependentSampler, Sampler, SamplerKind};
use turbid_render::scene::Scene;
use turbid_render::shape::{cube_vertices, rectangle_vertices, Geometry, MediumInterface, Shape};
use turbid_render::spectrum::ior::IorSpec;
use turbid_render::spectrum::{PiecewiseLinear, SampledWavelengths, Spectrum};

/// BSDF indices of [`Setup::media_cube`].
const DIFFUSE: u32 = 0;
const GLASS: u32 = 1;
const NULL: u32 = 2;

/// A scene before it is built, so that each test can change one thing.
struct Setup {
    shapes: Vec<Shape>,
    lights: Vec<Light>,
    camera_medium: Option<u32>,
}

fn mesh(vertices: (Vec<Vec3>, Vec<Vec3>, Vec<glam::Vec2>, Vec<[u32; 3]>), m: Mat4) -> TriangleMesh {
    let (p, n, uv, idx) = vertices;
    TriangleMesh::new(p, n, uv, idx, &Transform::new(m).unwrap(), false).unwrap()
}

fn shape(geometry: Geometry, bsdf: u32, light: Option<u32>, interior: Option<u32>) -> Shape {
    Shape {
        geometry,
        bsdf,
        light,
        media: MediumInterface {
            interior,
            exterior: None,
            priority: None,
        },
    }
}

/// The side-1 cube of `tests/scenes/media-cube.xml`: turned 30° about y, resting at y = 0.005.
fn cube_to_world() -> Mat4 {
    Mat4::from_translation(Vec3::new(0.0, 0.505, 0.0))
        * Mat4::from_rotation_y(30f32.to_radians())
        * Mat4::from_scale(Vec3::splat(0.5))
}

/// A rectangle of half-size `s` facing down at height `y` (an area light's shape).
fn ceiling_rectangle(s: f32, at: Vec3, light: u32) -> Shape {
    let m = Mat4::from_translation(at)
        * Mat4::from_rotation_x(90f32.to_radians())
        * Mat4::from_scale(Vec3::splat(s));
    shape(
        Geometry::Mesh(mesh(rectangle_vertices(), m)),
        DIFFUSE,
        Some(light),
        None,
    )
}

impl Setup {
    /// `media-cube.xml`: a floor, the medium-filled dielectric cube (shape 1), a rectangular
    /// area light above (shape 2, light 0) and a constant environment (light 1).
    fn media_cube() -> Self {
        let floor = Mat4::from_rotation_x(-90f32.to_radians()) * Mat4::from_scale(Vec3::splat(4.0));
        Self {
            shapes: vec![
                shape(
                    Geometry::Mesh(mesh(rectangle_vertices(), floor)),
                    DIFFUSE,
                    None,
                    None,
                ),
                shape(
                    Geometry::Mesh(mesh(cube_vertices(), cube_to_world())),
                    GLASS,
                    None,
                    Some(0),
                ),
                ceiling_rectangle(1.2, Vec3::new(-0.8, 2.6, -0.6), 0),
            ],
            lights: vec![
                Light::Area {
                    shape: 2,
                    radiance: Spectrum::Constant(3.0),
                },
                Light::Constant {
                    radiance: Spectrum::Constant(0.6),
                },
            ],
            camera_medium: None,
        }
    }

    fn cube_mesh(&mut self) -> &mut TriangleMesh {
        let Geometry::Mesh(m) = &mut self.shapes[1].geometry else {
            unreachable!("shape 1 is the cube")
        };
        m
    }

    fn build(self) -> Scene {
        let glass = Bsdf::Dielectric(Dielectric::new(
            IorSpec::Constant(1.33),
            IorSpec::Constant(1.0),
            Spectrum::Constant(1.0),
            Spectrum::Constant(1.0),
        ));
        let diffuse = Bsdf::Diffuse {
            reflectance: Spectrum::Constant(0.6).into(),
        };
        // σt rising from 1 in the red to 6 in the blue, as media-cube-spectrum.xml.
        let sigma_t =
            Spectrum::Table(PiecewiseLinear::new(vec![400.0, 700.0], vec![6.0, 1.0]).unwrap());
        let medium = Medium::Homogeneous(HomogeneousMedium {
            coefficients: Coefficients::ExtinctionAlbedo {
                sigma_t,
                albedo: Spectrum::Constant(0.9),
                scale: 1.0,
            },
            phase: PhaseFunction::HenyeyGreenstein { g: 0.7 },
            sample_emitters: true,
        });
        Scene::new(self.shapes, vec![diffuse, glass, Bsdf::Null], self.lights)
            .unwrap()
            .with_media(vec![medium], self.camera_medium)
            .unwrap()
    }
}

fn sealed(change: impl FnOnce(&mut Setup)) -> bool {
    let mut s = Setup::media_cube();
    change(&mut s);
    s.build().is_sealed(0)
}

fn glass_sphere(center: Vec3, radius: f32, interior: Option<u32>) -> Shape {
    shape(
        Geometry::Sphere(Sphere {
            center,
            radius,
            flip_normals: false,
            rotation: Mat3::IDENTITY,
        }),
        GLASS,
        None,
        interior,
    )
}

#[test]
fn a_dielectric_cube_or_sphere_lit_from_outside_seals_its_medium() {
    assert!(sealed(|_| {}), "media-cube");
    assert!(
        sealed(|s| s.shapes[1] = glass_sphere(Vec3::new(0.0, 0.6, 0.0), 0.5, Some(0))),
        "glass sphere"
    );
    assert!(
        sealed(|s| s.lights.push(Light::Point {
            position: Vec3::new(1.5, 0.5, 0.0),
            intensity: Spectrum::Constant(1.0),
        })),
        "point light beside the cube"
    );
    assert!(
        sealed(|s| s
            .shapes
            .push(glass_sphere(Vec3::new(0.0, 0.5, 0.0), 0.2, None))),
        "a blocking shape inside the cube"
    );
    assert!(
        sealed(|s| {
            let m = s.cube_mesh();
            m.indices.iter_mut().for_each(|t| t.swap(1, 2));
            m.flip_normals = true;
        }),
        "inside-out mesh with flipped normals"
    );
}

/// One change to [`Setup::media_cube`].
type Change = Box<dyn FnOnce(&mut Setup)>;

#[test]
fn media_that_light_may_reach_are_not_sealed() {
    let inside = Vec3::new(0.0, 0.5, 0.0);
    let cases: Vec<(&str, Change)> = vec![
        (
            "point light inside",
            Box::new(move |s| {
                s.lights.push(Light::Point {
                    position: inside,
                    intensity: Spectrum::Constant(1.0),
                })
            }),
        ),
        (
            "area light through the cube",
            Box::new(|s| s.shapes[2] = ceiling_rectangle(1.2, Vec3::new(-0.8, 0.9, -0.6), 0)),
        ),
        (
            "area light touching the cube's top",
            Box::new(|s| s.shapes[2] = ceiling_rectangle(0.3, Vec3::new(0.0, 1.005, 0.0), 0)),
        ),
        (
            "open mesh",
            Box::new(|s| {
                s.cube_mesh().indices.pop();
            }),
        ),
        (
            "inside-out mesh",
            Box::new(|s| s.cube_mesh().indices.iter_mut().for_each(|t| t.swap(1, 2))),
        ),
        (
            "flipped normals",
            Box::new(|s| s.cube_mesh().flip_normals = true),
        ),
        ("null boundary", Box::new(|s| s.shapes[1].bsdf = NULL)),
        (
            "second shape with the medium inside",
            Box::new(|s| {
                s.shapes
                    .push(glass_sphere(Vec3::new(2.0, 0.5, 0.0), 0.3, Some(0)))
            }),
        ),
        (
            "second shape with the medium outside",
            Box::new(|s| s.shapes[0].media.exterior = Some(0)),
        ),
        (
            "the medium on both sides",
            Box::new(|s| s.shapes[1].media.exterior = Some(0)),
        ),
        (
            "a null shape inside",
            Box::new(move |s| {
                let mut sphere = glass_sphere(inside, 0.2, None);
                sphere.bsdf = NULL;
                s.shapes.push(sphere)
            }),
        ),
        (
            "priority",
            Box::new(|s| s.shapes[1].media.priority = Some(1)),
        ),
        (
            "sensor in the medium",
            Box::new(|s| s.camera_medium = Some(0)),
        ),
        (
            "a rectangle as the boundary",
            Box::new(|s| s.shapes[1].geometry = s.shapes[0].geometry.clone()),
        ),
    ];
    for (what, change) in cases {
        assert!(!sealed(change), "{what}");
    }
}

/// (bits of L, bits of the wavelengths) of `n` samples on each of a grid of camera rays
/// through the cube, as media-cube's camera sees it.
fn radiance_bits(scene: &Scene, params: VolpathParams, n: u32) -> (Vec<[u32; 8]>, usize) {
    let integrator = Integrator::Volpath(params);
    let eye = Vec3::new(0.0, 1.7, 3.4);
    let mut sampler = Sampler::new(SamplerKind::Independent(IndependentSampler::new(7)));
    let mut out = Vec::new();
    let mut lit = 0;
    for y in 0..6u32 {
        for x in 0..6u32 {
            let target = Vec3::new(-0.6 + 0.24 * x as f32, 0.1 + 0.18 * y as f32, 0.0);
            let ray = Ray::new(eye, (target - eye).normalize());
            for i in 0..n {
                sampler.start_pixel_sample(UVec2::new(x, y), i);
                let mut wl = SampledWavelengths::sample_visible(sampler.next_1d());
                let l = integrator.per_ray().expect("per-ray integrator").li(
                    scene,
                    ray,
                    &mut wl,
                    &mut sampler,
                );
                lit += usize::from(!l.is_black());
                let mut bits = [0; 8];
                for k in 0..4 {
                    bits[k] = l.0[k].to_bits();
                    bits[4 + k] = wl.lambda[k].to_bits();
                }
                out.push(bits);
            }
        }
    }
    (out, lit)
}

#[test]
fn skipping_light_sampling_in_a_sealed_medium_changes_no_bit() {
    let scene = Setup::media_cube().build();
    assert!(scene.is_sealed(0));
    let mut unsealed = scene.clone();
    unsealed.sealed_media.fill(false);
    assert!(!unsealed.is_sealed(0));
    for spectral_mis in [true, false] {
        let params = VolpathParams {
            spectral_mis,
            ..Default::default()
        };
        let (a, lit) = radiance_bits(&scene, params, 200);
        let (b, _) = radiance_bits(&unsealed, params, 200);
        assert!(lit > a.len() / 2, "{lit} of {} samples lit", a.len());
        let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
        assert_eq!(
            differ, 0,
            "spectral_mis {spectral_mis}: {differ} samples differ"
        );
    }
}
