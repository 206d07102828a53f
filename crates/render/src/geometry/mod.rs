//! Geometry: rays, bounding boxes, frames, shapes and the BVH.

mod bvh;
mod cylinder;
mod disk;
mod mesh;
mod sphere;
mod triangle;
mod triangle_pair;

pub use bvh::{Blockers, Bvh, BvhNode, LeafBvh, Leaves};
pub use cylinder::{Cylinder, CylinderError};
pub use disk::Disk;
pub use mesh::{MeshError, TriangleMesh};
pub use sphere::Sphere;
pub use triangle::{
    intersect_triangle, intersect_triangle4, Triangle4, TriangleHit, TriangleHit4, WatertightRay,
};
pub use triangle_pair::{intersect_triangle4x2, TriangleHit8};

use glam::{Mat4, Vec3};

/// A ray o + t d for t ∈ (0, t_max).
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (not necessarily normalised; intersection distances are in units of |d|).
    pub d: Vec3,
    /// Largest parametric distance of interest.
    pub t_max: f32,
}

impl Ray {
    /// A ray with unbounded extent.
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Self {
            o,
            d,
            t_max: f32::INFINITY,
        }
    }
    /// Point at distance t.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + t * self.d
    }
}

/// Relative offset that moves a ray origin off the surface it leaves (scaled by the
/// position's magnitude, as Mitsuba 3's `RayEpsilon` scheme).
pub const RAY_EPSILON: f32 = 1e-5;

/// (cos φ, sin φ) of the point (x, y) at distance `r` = |(x, y)| from the axis, from the point
/// itself rather than from φ (no libm cos and sin); on the axis, where φ = atan2(0, 0) = 0,
/// (1, 0). The tangents of the sphere's and the disk's parameterisations need them.
#[inline(always)]
pub(crate) fn azimuth_cos_sin(x: f32, y: f32, r: f32) -> (f32, f32) {
    if r > 0.0 {
        (x / r, y / r)
    } else {
        (1.0, 0.0)
    }
}

/// Moves `p` off a surface with normal `n` towards the side of `d`, far enough that the new ray
/// does not hit the surface again through rounding.
#[inline]
pub fn offset_ray_origin(p: Vec3, n: Vec3, d: Vec3) -> Vec3 {
    let mag = 1.0 + p.abs().max_element();
    let off = n * (mag * RAY_EPSILON);
    if n.dot(d) < 0.0 {
        p - off
    } else {
        p + off
    }
}

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    /// The empty box (union identity).
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    /// Box around one point.
    #[inline]
    pub fn from_point(p: Vec3) -> Self {
        Self { min: p, max: p }
    }
    /// Grows to include `p`.
    #[inline]
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    /// Union of two boxes.
    #[inline]
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    /// True when the box contains no point.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }
    /// Centre point.
    #[inline]
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
    /// Edge lengths.
    #[inline]
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }
    /// Surface area (0 for an empty box).
    #[inline]
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }
    /// Centre and radius of a sphere that encloses the box.
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        if self.is_empty() {
            return (Vec3::ZERO, 0.0);
        }
        let c = self.center();
        (c, (self.max - c).length())
    }
}

/// An orthonormal frame (s, t, n) with n as local +z: BSDFs work in it, with cos θ = z.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// First tangent.
    pub s: Vec3,
    /// Second tangent.
    pub t: Vec3,
    /// Normal.
    pub n: Vec3,
}

impl Frame {
    /// A frame around a unit normal (Duff et al. 2017, "Building an orthonormal basis, revisited").
    #[inline]
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { s, t, n }
    }
    /// [`Self::from_normal_and_tangent`] for a `dpdu` already in the tangent plane up to
    /// rounding (∂p/∂u of a flat triangle, whose shading normal is its face normal): only
    /// normalised, so that the tangent need not wait for the normal (a hit's surface data is a
    /// dependency chain that every later step of a path waits on). `dpdu` = 0: any frame.
    #[inline]
    pub fn from_normal_and_planar_tangent(n: Vec3, dpdu: Vec3) -> Self {
        let len2 = dpdu.length_squared();
        if !(len2 > 1e-30) {
            return Self::from_normal(n);
        }
        let s = dpdu / len2.sqrt();
        Self {
            s,
            t: n.cross(s),
            n,
        }
    }
    /// A frame around `n` whose first tangent follows `dpdu` projected onto the tangent plane
    /// (Gram–Schmidt, as Mitsuba's shading frame); any frame when `dpdu` is (nearly) normal.
    #[inline]
    pub fn from_normal_and_tangent(n: Vec3, dpdu: Vec3) -> Self {
        let s = dpdu - n * n.dot(dpdu);
        let len2 = s.length_squared();
        if !(len2 > 1e-12 * dpdu.length_squared().max(1e-30)) {
            return Self::from_normal(n);
        }
        let s = s / len2.sqrt();
        Self {
            s,
            t: n.cross(s),
            n,
        }
    }
    /// World → local.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
    /// Local → world.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }
}

/// An affine transform with its inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Local → world matrix.
    pub m: Mat4,
    /// World → local matrix.
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            m: Mat4::IDENTITY,
            inv: Mat4::IDENTITY,
        }
    }
}

impl Transform {
    /// From a local → world matrix; `None` when it is singular or not finite.
    pub fn new(m: Mat4) -> Option<Self> {
        let det = m.determinant();
        if !det.is_finite() || det.abs() < 1e-30 || !m.is_finite() {
            return None;
        }
        Some(Self {
            m,
            inv: m.inverse(),
        })
    }
    /// Applies to a point.
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.transform_point3(p)
    }
    /// Applies to a direction.
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }
    /// Applies to a normal (by the inverse transpose).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.inv.transpose().transform_vector3(n)
    }
    /// True when the transform flips orientation (negative determinant).
    pub fn flips_handedness(&self) -> bool {
        self.m.determinant() < 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
        ] {
            let f = Frame::from_normal(n);
            assert!(f.s.dot(f.t).abs() < 1e-6 && f.s.dot(f.n).abs() < 1e-6);
            assert!((f.s.cross(f.t) - f.n).length() < 1e-5);
            let v = Vec3::new(0.2, 0.5, -0.1);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
        }
    }
}

/// A point on a surface with its geometric normal `n`, shading normal `ns` and texture
/// coordinates.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// Position.
    pub p: Vec3,
    /// Geometric normal (unit; flipped when the shape's `flip_normals` is set).
    pub n: Vec3,
    /// Shading normal (unit).
    pub ns: Vec3,
    /// Texture coordinates.
    pub uv: glam::Vec2,
    /// ∂p/∂u, the direction of the shading frame's first tangent (Mitsuba's `dp_du`); zero
    /// when the parameterisation gives none.
    pub dpdu: Vec3,
    /// ∂p/∂v (Mitsuba's `dp_dv`; with ∂p/∂u, what bump maps perturb); zero when the
    /// parameterisation gives none.
    pub dpdv: Vec3,
}
