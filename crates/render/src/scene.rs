//! The scene: shapes in one BVH, their BSDFs, and the lights with a power-based light sampler.
//! Immutable once built and shared by reference across render threads.
//!
//! Instancing is two-level (Mitsuba's `shapegroup` + `instance`): each shape group has its own
//! BVH over its member shapes (which live in [`Scene::shapes`], in the group's space, and are
//! not in the top-level BVH); an [`Instance`] is one primitive of the top-level BVH, and a ray
//! that reaches it is moved into the group's space (affine maps keep the ray parameter) and
//! traced through the group's BVH.

use crate::bsdf::{Bsdf, ShadedBsdf};
mod accel;

use crate::geometry::{offset_ray_origin, Aabb, Frame, Ray, SurfacePoint, Transform};
use crate::light::{Light, LightSample, SceneSphere};
use crate::medium::sealed::{sealed_media, SceneLayout};
use crate::medium::Medium;
use crate::nested::NestedInterfaces;
use crate::sampling::Distribution1D;
use crate::shape::{Geometry, Shape};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use crate::texture::ShadingContext;
use accel::{shape_prims, transformed_bounds, Accel, Prim, INSTANCE, NO_PRIM};
use glam::{Vec2, Vec3};

/// [`Hit::instance`] of a hit outside any instance.
pub const NO_INSTANCE: u32 = u32::MAX;

/// A placed copy of a shape group (Mitsuba's `instance`).
#[derive(Clone, Copy, Debug)]
pub struct Instance {
    /// Index of the group in the `groups` given to [`Scene::new_instanced`].
    pub group: u32,
    /// Group space → world.
    pub to_world: Transform,
}

/// The closest hit of a ray.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Distance along the ray (in units of the ray direction's length).
    pub t: f32,
    /// Index of the shape hit (for an instance: the group member hit).
    pub shape: u32,
    /// The instance the hit is in, or [`NO_INSTANCE`].
    pub instance: u32,
    /// Triangle index for meshes.
    pub prim: u32,
    /// Barycentric coordinates for triangles.
    pub b: [f32; 3],
}

/// Local surface data at a hit, with the shading frame.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceInteraction {
    /// Position, normals and uv.
    pub sp: SurfacePoint,
    /// Shading frame around `sp.ns`.
    pub frame: Frame,
    /// Index of the shape.
    pub shape: u32,
    /// Triangle index for meshes (0 for analytic shapes).
    pub prim: u32,
    /// Barycentric coordinates of the hit in its triangle (meshes).
    pub bary: [f32; 3],
    /// Distance from the ray origin.
    pub t: f32,
}

impl SurfaceInteraction {
    /// A ray leaving the surface in world direction `d`, offset to avoid self-intersection.
    #[inline]
    pub fn spawn_ray(&self, d: Vec3) -> Ray {
        Ray::new(offset_ray_origin(self.sp.p, self.sp.n, d), d)
    }
    /// A shadow ray towards a point at distance `dist` along unit direction `d`; its `t_max`
    /// stops just short of the target.
    #[inline]
    pub fn spawn_ray_to(&self, d: Vec3, dist: f32) -> Ray {
        let o = offset_ray_origin(self.sp.p, self.sp.n, d);
        let remaining = if dist.is_finite() {
            (dist - (o - self.sp.p).length()) * (1.0 - 1e-4)
        } else {
            f32::INFINITY
        };
        Ray {
            o,
            d,
            t_max: remaining,
        }
    }
}

/// Why a scene cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("shape {shape} refers to BSDF {bsdf}, but there are {count}")]
    BadBsdf {
        shape: usize,
        bsdf: u32,
        count: usize,
    },
    #[error("light {light} refers to shape {shape}, but there are {count}")]
    BadLightShape {
        light: usize,
        shape: u32,
        count: usize,
    },
    #[error("shape group {group} lists shape {shape}, which is missing, emits light or is already in a group")]
    BadGroupMember { group: usize, shape: u32 },
    #[error("shape group {0} is empty")]
    EmptyGroup(usize),
    #[error("instance {instance} refers to shape group {group}, but there are {count}")]
    BadInstance {
        instance: usize,
        group: u32,
        count: usize,
    },
    #[error("{what} refers to medium {medium}, but there are {count}")]
    BadMedium {
        what: String,
        medium: u32,
        count: usize,
    },
}

/// A renderable scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The shapes.
    pub shapes: Vec<Shape>,
    /// The BSDFs shapes refer to.
    pub bsdfs: Vec<Bsdf>,
    /// All lights.
    pub lights: Vec<Light>,
    /// Indices of the lights at infinity.
    pub infinite_lights: Vec<u32>,
    /// Bounds of all shapes.
    pub bounds: Aabb,
    /// Bounding sphere of the scene (for lights at infinity).
    pub sphere: SceneSphere,
    /// The participating media shapes and the camera refer to.
    pub media: Vec<Medium>,
    /// The medium the sensor sits in (Mitsuba's `<ref>` to a medium inside the sensor).
    pub camera_medium: Option<u32>,
    /// Per medium: sealed inside a blocking closed shape with every light outside it (see
    /// [`crate::medium::sealed`]), so that `volpath` skips light sampling from scattering
    /// vertices in it. Set by [`Scene::with_media`]; clearing it turns the shortcut off and
    /// renders the same image, more slowly.
    pub sealed_media: Vec<bool>,
    /// Interfaces between overlapping prioritised dielectrics (see [`crate::nested`]).
    pub nested: NestedInterfaces,
    /// Placed copies of shape groups.
    pub instances: Vec<Instance>,
    /// The top-level hierarchy (shapes outside groups, and instances).
    accel: Accel,
    /// One hierarchy per shape group, over its members.
    groups: Vec<Accel>,
    primitive_count: usize,
    light_distribution: Distribution1D,
    /// Per shape: the triangle frames of a flat-shaded mesh outside groups
    /// ([`crate::geometry::TriangleMesh::flat_frames`]); empty otherwise.
    flat_frames: Vec<Vec<Frame>>,
    /// Per shape: its BSDF may read uv or ∂p/∂v ([`Bsdf::reads_uv`]; true for shapes with a
    /// nesting priority, whose hits may be shaded by a derived interface BSDF).
    reads_uv: Vec<bool>,
}

impl Scene {
    /// Builds the BVH (in parallel) and the light sampler. Area lights must name their shape,
    /// and such shapes must point back to them through [`Shape::light`].
    pub fn new(
        shapes: Vec<Shape>,
        bsdfs: Vec<Bsdf>,
        lights: Vec<Light>,
    ) -> Result<Self, SceneError> {
        Self::new_instanced(shapes, bsdfs, lights, Vec::new(), Vec::new())
    }

    /// As [`Scene::new`], with shape groups (lists of indices into `shapes` of the members,
    /// placed in group space; each shape in at most one group, none emitting) and instances
    /// of them.
    pub fn new_instanced(
        mut shapes: Vec<Shape>,
        bsdfs: Vec<Bsdf>,
        lights: Vec<Light>,
        groups: Vec<Vec<u32>>,
        instances: Vec<Instance>,
    ) -> Result<Self, SceneError> {
        for (i, s) in shapes.iter().enumerate() {
            if s.bsdf as usize >= bsdfs.len() {
                return Err(SceneError::BadBsdf {
                    shape: i,
                    bsdf: s.bsdf,
                    count: bsdfs.len(),
                });
            }
        }
        for (i, l) in lights.iter().enumerate() {
            if let Light::Area { shape, .. } = l {
                if *shape as usize >= shapes.len() {
                    return Err(SceneError::BadLightShape {
                        light: i,
                        shape: *shape,
                        count: shapes.len(),
                    });
                }
                if let Geometry::Mesh(m) = &mut shapes[*shape as usize].geometry {
                    m.prepare_sampling();
                }
            }
        }
        let mut in_group = vec![false; shapes.len()];
        let mut group_accels = Vec::with_capacity(groups.len());
        let mut primitive_count = 0;
        for (g, members) in groups.iter().enumerate() {
            if members.is_empty() {
                return Err(SceneError::EmptyGroup(g));
            }
            for &m in members {
                let bad = shapes.get(m as usize).is_none_or(|s| s.light.is_some())
                    || std::mem::replace(&mut in_group[m as usize], true);
                if bad {
                    return Err(SceneError::BadGroupMember { group: g, shape: m });
                }
            }
            let (prims, bounds) = shape_prims(&shapes, members.iter().copied());
            primitive_count += prims.len();
            group_accels.push(Accel::build(&shapes, &prims, &bounds));
        }
        let top = (0..shapes.len() as u32).filter(|&i| !in_group[i as usize]);
        let (mut all, mut bounds) = shape_prims(&shapes, top);
        for (i, inst) in instances.iter().enumerate() {
            let Some(g) = group_accels.get(inst.group as usize) else {
                return Err(SceneError::BadInstance {
                    instance: i,
                    group: inst.group,
                    count: group_accels.len(),
                });
            };
            all.push(Prim {
                shape: i as u32,
                index: INSTANCE,
            });
            bounds.push(transformed_bounds(&g.bvh.bounds(), &inst.to_world));
        }
        primitive_count += all.len();
        let accel = Accel::build(&shapes, &all, &bounds);
        drop((all, bounds));
        let scene_bounds = accel.bvh.bounds();
        let (center, radius) = if scene_bounds.is_empty() {
            (Vec3::ZERO, 1.0)
        } else {
            scene_bounds.bounding_sphere()
        };
        let sphere = SceneSphere {
            center,
            radius: radius.max(1e-3),
        };
        let scene_area: f32 = shapes
            .iter()
            .zip(&in_group)
            .filter(|(_, &g)| !g)
            .map(|(s, _)| s.area())
            .sum::<f32>()
            .max(1e-6);
        let powers: Vec<f32> = lights
            .iter()
            .map(|l| l.power(&shapes, scene_area).max(0.0))
            .collect();
        let light_distribution = if powers.iter().any(|&p| p > 0.0 && p.is_finite()) {
            Distribution1D::new(
                &powers
                    .iter()
                    .map(|&p| if p.is_finite() { p } else { 0.0 })
                    .collect::<Vec<_>>(),
            )
        } else {
            Distribution1D::new(&vec![1.0; lights.len().max(1)])
        };
        let infinite_lights = lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_infinite())
            .map(|(i, _)| i as u32)
            .collect();
        let flat_frames = shapes
            .iter()
            .zip(&in_group)
            .map(|(s, &g)| match &s.geometry {
                Geometry::Mesh(m) if !g => m.flat_frames(),
                _ => Vec::new(),
            })
            .collect();
        let reads_uv = shapes
            .iter()
            .map(|s| bsdfs[s.bsdf as usize].reads_uv() || s.media.priority.is_some())
            .collect();
        Ok(Self {
            shapes,
            bsdfs,
            lights,
            infinite_lights,
            bounds: scene_bounds,
            sphere,
            media: Vec::new(),
            camera_medium: None,
            sealed_media: Vec::new(),
            nested: NestedInterfaces::default(),
            instances,
            accel,
            groups: group_accels,
            primitive_count,
            light_distribution,
            flat_frames,
            reads_uv,
        })
    }

    /// Adds the media that shapes' [`crate::shape::MediumInterface`]s and the camera refer to.
    pub fn with_media(
        mut self,
        media: Vec<Medium>,
        camera_medium: Option<u32>,
    ) -> Result<Self, SceneError> {
        let count = media.len();
        let check = |m: Option<u32>, what: String| match m {
            Some(i) if i as usize >= count => Err(SceneError::BadMedium {
                what,
                medium: i,
                count,
            }),
            _ => Ok(()),
        };
        for (i, s) in self.shapes.iter().enumerate() {
            check(s.media.interior, format!("shape {i}"))?;
            check(s.media.exterior, format!("shape {i}"))?;
        }
        check(camera_medium, "the sensor".into())?;
        self.media = media;
        self.camera_medium = camera_medium;
        self.nested = NestedInterfaces::build(&self.shapes, &mut self.bsdfs);
        let mut in_group = vec![false; self.shapes.len()];
        for g in &self.groups {
            for p in g.block_prims.iter().flatten() {
                if p.index != INSTANCE && p.shape != NO_PRIM.shape {
                    in_group[p.shape as usize] = true;
                }
            }
        }
        let instance_bounds: Vec<Aabb> = self
            .instances
            .iter()
            .map(|i| transformed_bounds(&self.groups[i.group as usize].bvh.bounds(), &i.to_world))
            .collect();
        self.sealed_media = sealed_media(
            &self.shapes,
            &self.bsdfs,
            &self.lights,
            &SceneLayout {
                in_group: &in_group,
                instance_bounds: &instance_bounds,
                media: self.media.len(),
                camera_medium,
            },
        );
        Ok(self)
    }

    /// Whether medium `m` is sealed (see [`Scene::sealed_media`]).
    #[inline]
    pub fn is_sealed(&self, m: u32) -> bool {
        self.sealed_media.get(m as usize).copied().unwrap_or(false)
    }

    /// Number of primitives (triangles and analytic shapes).
    pub fn primitive_count(&self) -> usize {
        self.primitive_count
    }

    /// Closest hit along `ray` within (0, ray.t_max).
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.accel.intersect(self, ray.o, ray.d, ray.t_max)
    }

    /// True when something blocks `ray` within (0, ray.t_max).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.accel.occluded(self, ray.o, ray.d, ray.t_max)
    }

    #[inline]
    fn intersect_analytic(&self, shape: u32, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        match &self.shapes[shape as usize].geometry {
            Geometry::Sphere(s) => s.intersect(o, d, t_max),
            Geometry::Disk(k) => k.intersect(o, d, t_max),
            Geometry::Cylinder(c) => c.intersect(o, d, t_max),
            Geometry::Mesh(_) => None,
        }
    }

    /// The closest hit in instance `i` of a ray given in world space.
    #[inline]
    fn intersect_instance(&self, i: u32, o: Vec3, d: Vec3, t_max: f32) -> Option<Hit> {
        let inst = &self.instances[i as usize];
        let (lo, ld) = (
            inst.to_world.inv.transform_point3(o),
            inst.to_world.inv.transform_vector3(d),
        );
        let hit = self.groups[inst.group as usize].intersect(self, lo, ld, t_max)?;
        Some(Hit { instance: i, ..hit })
    }

    /// Surface data at a hit of `ray`.
    pub fn interaction(&self, ray: &Ray, hit: &Hit) -> SurfaceInteraction {
        let shape = &self.shapes[hit.shape as usize];
        let instance = self.instances.get(hit.instance as usize);
        let mut p = ray.at(hit.t);
        if let Some(inst) = instance {
            p = inst.to_world.inv.transform_point3(p);
        }
        // A flat-shaded triangle's frame, when the scene keeps it.
        let flat = match instance {
            None => self.flat_frames[hit.shape as usize].get(hit.prim as usize),
            Some(_) => None,
        };
        let mut sp = match (&shape.geometry, flat) {
            (Geometry::Mesh(m), Some(f)) => m.surface_point_flat(hit.prim as usize, hit.b, f.n),
            (Geometry::Mesh(m), None) => m.surface_point(hit.prim as usize, hit.b),
            (Geometry::Sphere(s), _) if self.reads_uv[hit.shape as usize] => s.surface_point(p),
            (Geometry::Sphere(s), _) => s.surface_point_without_uv(p),
            (Geometry::Disk(k), _) => k.surface_point(p),
            (Geometry::Cylinder(c), _) => c.surface_point(p),
        };
        if let Some(inst) = instance {
            // Group space → world: normals by the inverse transpose, as Mitsuba's instance.
            let t = &inst.to_world;
            sp.p = t.point(sp.p);
            sp.n = t.normal(sp.n).normalize();
            sp.ns = t.normal(sp.ns).normalize();
            sp.dpdu = t.vector(sp.dpdu);
            sp.dpdv = t.vector(sp.dpdv);
        }
        SurfaceInteraction {
            sp,
            frame: match flat {
                Some(f) => *f,
                None => Frame::from_normal_and_tangent(sp.ns, sp.dpdu),
            },
            shape: hit.shape,
            prim: if matches!(shape.geometry, Geometry::Mesh(_)) {
                hit.prim
            } else {
                0
            },
            bary: hit.b,
            t: hit.t,
        }
    }

    /// What the textures of a BSDF need at `si`.
    #[inline]
    pub fn shading_context(&self, si: &SurfaceInteraction) -> ShadingContext<'_> {
        // Without a parameterisation, the tangents of the shading frame (Mitsuba's
        // `coordinate_system`).
        let (dpdu, dpdv) = if si.sp.dpdu == Vec3::ZERO || si.sp.dpdv == Vec3::ZERO {
            (Vec3::X, Vec3::Y)
        } else {
            (si.frame.to_local(si.sp.dpdu), si.frame.to_local(si.sp.dpdv))
        };
        ShadingContext {
            uv: si.sp.uv,
            prim: si.prim,
            bary: si.bary,
            mesh: match &self.shapes[si.shape as usize].geometry {
                Geometry::Mesh(m) => Some(m),
                _ => None,
            },
            dpdu,
            dpdv,
            ng: si.frame.to_local(si.sp.n),
        }
    }

    /// The BSDF of the shape hit, with its textures resolved at `si` (the per-hit lookup every
    /// integrator uses).
    #[inline]
    pub fn bsdf_at(&self, si: &SurfaceInteraction) -> ShadedBsdf<'_> {
        self.bsdf_with(self.shapes[si.shape as usize].bsdf, si)
    }

    /// BSDF `index` (e.g. a nested-dielectric interface) with its textures resolved at `si`.
    #[inline]
    pub fn bsdf_with(&self, index: u32, si: &SurfaceInteraction) -> ShadedBsdf<'_> {
        ShadedBsdf {
            bsdf: &self.bsdfs[index as usize],
            ctx: self.shading_context(si),
        }
    }

    /// Chooses a light in proportion to its power and samples a direction towards it from `r`.
    /// The returned pdf includes the selection probability.
    #[inline]
    pub fn sample_light(
        &self,
        r: Vec3,
        u_select: f32,
        u: Vec2,
        wl: &SampledWavelengths,
    ) -> Option<(u32, LightSample)> {
        let (i, mut s) = self.sample_light_deferred(r, u_select, u, wl)?;
        s.value = self.light_sample_value(i, &s, wl);
        Some((i, s))
    }

    /// [`Self::sample_light`] that leaves an area light's or constant environment's spectrum
    /// unevaluated (`value` zero) until [`Self::light_sample_value`] asks for it: about half
    /// of a path's light samples end unused (facing away from the BSDF's lobes, or blocked),
    /// and an RGB illuminant's spectrum is the dearest part of a light sample.
    #[inline]
    pub fn sample_light_deferred(
        &self,
        r: Vec3,
        u_select: f32,
        u: Vec2,
        wl: &SampledWavelengths,
    ) -> Option<(u32, LightSample)> {
        if self.lights.is_empty() {
            return None;
        }
        let (i, pmf) = self.light_distribution.sample_discrete(u_select);
        let mut s = self.lights[i].sample_deferred(&self.shapes, self.sphere, r, u, wl)?;
        s.pdf *= pmf;
        Some((i as u32, s))
    }

    /// The `value` of a light sample of light `i` from [`Self::sample_light_deferred`]: the
    /// same as [`Self::sample_light`] gives.
    #[inline]
    pub fn light_sample_value(
        &self,
        i: u32,
        s: &LightSample,
        wl: &SampledWavelengths,
    ) -> SampledSpectrum {
        self.lights[i as usize].sample_value(s, wl)
    }

    /// Probability of choosing light `i`.
    #[inline]
    pub fn light_pmf(&self, i: u32) -> f32 {
        self.light_distribution.pmf(i as usize)
    }

    /// Density (selection included) of [`Self::sample_light`] producing direction `wi` from `r`
    /// towards light `i`, reaching it at `p` with normal `n` (area lights).
    #[inline]
    pub fn light_pdf(&self, i: u32, r: Vec3, wi: Vec3, p: Vec3, n: Vec3) -> f32 {
        self.lights[i as usize].pdf(&self.shapes, r, wi, p, n) * self.light_pmf(i)
    }
}
