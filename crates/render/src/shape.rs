//! Shapes: the geometry a scene is made of, with its BSDF and emitter.

use crate::geometry::{Aabb, Cylinder, Disk, Sphere, SurfacePoint, TriangleMesh};
use glam::{Vec2, Vec3};

/// Geometry of a shape.
#[derive(Clone, Debug)]
pub enum Geometry {
    /// A triangle mesh (also Mitsuba's `rectangle` and `cube`).
    Mesh(TriangleMesh),
    /// An analytic sphere.
    Sphere(Sphere),
    /// An analytic disk.
    Disk(Disk),
    /// An analytic open cylinder.
    Cylinder(Cylinder),
}

/// A point sampled on a shape as seen from a reference point ([`Shape::sample_from`]).
#[derive(Clone, Copy, Debug)]
pub struct ShapeSample {
    /// The point (world space).
    pub p: Vec3,
    /// The geometric normal there.
    pub n: Vec3,
    /// Solid-angle density of the direction from the reference point (sr⁻¹).
    pub pdf: f32,
    /// Distance from the reference point.
    pub dist: f32,
}

/// A shape of the scene.
#[derive(Clone, Debug)]
pub struct Shape {
    /// Its geometry.
    pub geometry: Geometry,
    /// Index into [`crate::scene::Scene::bsdfs`].
    pub bsdf: u32,
    /// Index into [`crate::scene::Scene::lights`] when the shape emits (an `area` emitter).
    pub light: Option<u32>,
    /// The media on either side, and the shape's priority among nested volumes.
    pub media: MediumInterface,
}

/// The media a shape separates (indices into [`crate::scene::Scene::media`]), as Mitsuba's
/// `interior` / `exterior`; `None` is vacuum. A shape with neither is not a medium transition:
/// crossing it leaves the current medium unchanged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MediumInterface {
    /// The medium inside (behind the geometric normal).
    pub interior: Option<u32>,
    /// The medium outside (on the side of the geometric normal).
    pub exterior: Option<u32>,
    /// turbid's extension for nested dielectrics (Schmidt & Budge 2002): when closed shapes
    /// overlap, the one of higher priority decides what fills the overlap; `None` opts out.
    pub priority: Option<i32>,
}

impl MediumInterface {
    /// True when crossing the shape changes the medium.
    #[inline]
    pub fn is_transition(&self) -> bool {
        self.interior.is_some() || self.exterior.is_some()
    }
    /// The medium a ray in direction `d` enters when crossing a surface of geometric normal `n`.
    #[inline]
    pub fn target(&self, n: Vec3, d: Vec3) -> Option<u32> {
        if n.dot(d) > 0.0 {
            self.exterior
        } else {
            self.interior
        }
    }
}

impl Shape {
    /// Number of primitives the shape contributes to the BVH.
    pub fn primitive_count(&self) -> usize {
        match &self.geometry {
            Geometry::Mesh(m) => m.triangle_count(),
            Geometry::Sphere(_) | Geometry::Disk(_) | Geometry::Cylinder(_) => 1,
        }
    }

    /// Bounds of primitive `i`.
    pub fn primitive_bounds(&self, i: usize) -> Aabb {
        match &self.geometry {
            Geometry::Mesh(m) => m.triangle_bounds(i),
            Geometry::Sphere(s) => Aabb {
                min: s.center - Vec3::splat(s.radius),
                max: s.center + Vec3::splat(s.radius),
            },
            Geometry::Disk(d) => {
                let mut b = Aabb::EMPTY;
                for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                    b.grow(d.to_world.point(Vec3::new(x, y, 0.0)));
                }
                b
            }
            Geometry::Cylinder(c) => c.bounds(),
        }
    }

    /// Bounds of the whole shape (world space, or group space for a group member).
    pub fn bounds(&self) -> Aabb {
        (0..self.primitive_count()).fold(Aabb::EMPTY, |b, i| b.union(&self.primitive_bounds(i)))
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        match &self.geometry {
            Geometry::Mesh(m) => m.area(),
            Geometry::Sphere(s) => s.area(),
            Geometry::Disk(d) => d.area(),
            Geometry::Cylinder(c) => c.area(),
        }
    }

    /// A point distributed uniformly over the surface (pdf 1/area).
    pub fn sample_area(&self, u: Vec2) -> SurfacePoint {
        match &self.geometry {
            Geometry::Mesh(m) => m.sample_area(u),
            Geometry::Sphere(s) => s.sample_area(u),
            Geometry::Disk(d) => d.sample_area(u),
            Geometry::Cylinder(c) => c.sample_area(u),
        }
    }

    /// Samples a point as seen from `r`: by solid angle for spheres, by area otherwise.
    /// Returns the point, its geometric normal, and the solid-angle density of the direction
    /// towards it.
    #[inline]
    pub fn sample_from(&self, r: Vec3, u: Vec2) -> Option<ShapeSample> {
        let (p, n) = match &self.geometry {
            Geometry::Sphere(s) => {
                let (sp, pdf) = s.sample_solid_angle(r, u)?;
                return Some(ShapeSample {
                    p: sp.p,
                    n: sp.n,
                    pdf,
                    dist: (sp.p - r).length(),
                });
            }
            Geometry::Mesh(m) => m.sample_position(u),
            _ => {
                let sp = self.sample_area(u);
                (sp.p, sp.n)
            }
        };
        let w = p - r;
        let dist2 = w.length_squared();
        let nw = n.dot(w).abs();
        if dist2 == 0.0 || nw == 0.0 {
            return None;
        }
        let dist = dist2.sqrt();
        // dist² / (cos θ · A) with cos θ = |n·w| / dist, as two quotients that need not wait
        // for each other (light sampling is one long dependency chain).
        Some(ShapeSample {
            p,
            n,
            pdf: (dist2 / self.area()) * (dist / nw),
            dist,
        })
    }

    /// Solid-angle density of [`Self::sample_from`] for the direction `wi` (unit) from `r`
    /// that reaches the surface at `p` with geometric normal `n`.
    pub fn pdf_from(&self, r: Vec3, p: Vec3, n: Vec3, wi: Vec3) -> f32 {
        if let Geometry::Sphere(s) = &self.geometry {
            return s.pdf_solid_angle(r, p, wi);
        }
        let cos = n.dot(wi).abs();
        if cos == 0.0 {
            return 0.0;
        }
        (p - r).length_squared() / (cos * self.area())
    }
}

/// Mitsuba's `rectangle`: [−1, 1]² in the z = 0 plane, normal +z, uv from (0, 0) to (1, 1).
pub fn rectangle_vertices() -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<[u32; 3]>) {
    let p = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let uv = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    (p, vec![Vec3::Z; 4], uv, vec![[0, 1, 2], [2, 3, 0]])
}

/// Mitsuba's `cube`: [−1, 1]³ with outward face normals, 24 vertices (flat faces).
pub fn cube_vertices() -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<[u32; 3]>) {
    let (mut p, mut n, mut uv, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut normal = Vec3::ZERO;
            normal[axis] = sign;
            // Two tangents such that (t1 × t2) = normal.
            let mut t1 = Vec3::ZERO;
            t1[(axis + 1) % 3] = 1.0;
            let mut t2 = normal.cross(t1);
            if t1.cross(t2).dot(normal) < 0.0 {
                t2 = -t2;
            }
            let base = p.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                p.push(normal + a * t1 + b * t2);
                n.push(normal);
                uv.push(Vec2::new(0.5 * (a + 1.0), 0.5 * (b + 1.0)));
            }
            idx.push([base, base + 1, base + 2]);
            idx.push([base + 2, base + 3, base]);
        }
    }
    (p, n, uv, idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_point_outwards() {
        let (p, _, _, idx) = cube_vertices();
        for t in idx {
            let [a, b, c] = t.map(|i| p[i as usize]);
            let n = (b - a).cross(c - a);
            let centre = (a + b + c) / 3.0;
            assert!(n.dot(centre) > 0.0);
        }
    }

    #[test]
    fn rectangle_faces_plus_z() {
        let (p, _, _, idx) = rectangle_vertices();
        for t in idx {
            let [a, b, c] = t.map(|i| p[i as usize]);
            assert!((b - a).cross(c - a).z > 0.0);
        }
    }
}
