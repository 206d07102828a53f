//! The analytic disk (Mitsuba's `disk`): the unit disk in the local z = 0 plane, normal +z,
//! placed by an affine `to_world`.

use super::{SurfacePoint, Transform};
use crate::sampling::concentric_disk;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A disk: the unit disk of the local xy-plane mapped to the world by `to_world`.
#[derive(Clone, Debug, PartialEq)]
pub struct Disk {
    /// Local → world.
    pub to_world: Transform,
    /// Normals point along local −z.
    pub flip_normals: bool,
    normal: Vec3,
    area: f32,
}

impl Disk {
    /// A disk placed by `to_world`.
    pub fn new(to_world: Transform, flip_normals: bool) -> Self {
        let ex = to_world.vector(Vec3::X);
        let ey = to_world.vector(Vec3::Y);
        let mut normal = to_world.normal(Vec3::Z).normalize();
        if flip_normals {
            normal = -normal;
        }
        Self {
            to_world,
            flip_normals,
            normal,
            area: PI * ex.cross(ey).length(),
        }
    }

    /// Intersection distance in (0, t_max). Affine maps preserve the ray parameter, so the
    /// test runs in the local frame.
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let lo = self.to_world.inv.transform_point3(o);
        let ld = self.to_world.inv.transform_vector3(d);
        if ld.z == 0.0 {
            return None;
        }
        let t = -lo.z / ld.z;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let p = lo + t * ld;
        if p.x * p.x + p.y * p.y > 1.0 {
            return None;
        }
        Some(t)
    }

    /// Surface data at a world-space point on the disk; uv = (r, φ/2π) as Mitsuba.
    pub fn surface_point(&self, p: Vec3) -> SurfacePoint {
        let mut l = self.to_world.inv.transform_point3(p);
        l.z = 0.0;
        let r = l.truncate().length();
        let uv = Vec2::new(r, crate::fastexp::atan2_turn(l.y, l.x));
        let (cos_phi, sin_phi) = super::azimuth_cos_sin(l.x, l.y, r);
        SurfacePoint {
            p: self.to_world.point(l),
            n: self.normal,
            ns: self.normal,
            uv,
            // Mitsuba's disk: u is the radius, so ∂p/∂u points outwards; v = φ/2π.
            dpdu: self.to_world.vector(Vec3::new(cos_phi, sin_phi, 0.0)),
            dpdv: self.to_world.vector(Vec3::new(-l.y, l.x, 0.0) * (2.0 * PI)),
        }
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        self.area
    }

    /// A uniformly distributed point (pdf 1/area): uniform in the local disk stays uniform
    /// under an affine map.
    pub fn sample_area(&self, u: Vec2) -> SurfacePoint {
        let d = concentric_disk(u);
        self.surface_point(self.to_world.point(Vec3::new(d.x, d.y, 0.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Mat4;

    #[test]
    fn scaled_disk() {
        let m = Mat4::from_translation(Vec3::new(0.0, 0.0, 2.0))
            * Mat4::from_scale(Vec3::new(2.0, 3.0, 1.0));
        let d = Disk::new(Transform::new(m).unwrap(), false);
        assert!((d.area() - 6.0 * PI).abs() < 1e-4);
        assert!(
            (d.intersect(Vec3::new(1.9, 0.0, 0.0), Vec3::Z, 10.0)
                .unwrap()
                - 2.0)
                .abs()
                < 1e-6
        );
        assert!(d
            .intersect(Vec3::new(2.1, 0.0, 0.0), Vec3::Z, 10.0)
            .is_none());
        assert!(d
            .intersect(Vec3::new(0.0, 2.9, 0.0), Vec3::Z, 10.0)
            .is_some());
        assert!((d.surface_point(Vec3::new(0.0, 0.0, 2.0)).n - Vec3::Z).length() < 1e-6);
        let f = Disk::new(Transform::new(m).unwrap(), true);
        assert!((f.surface_point(Vec3::new(0.0, 0.0, 2.0)).n + Vec3::Z).length() < 1e-6);
        for i in 0..100 {
            let p = d.sample_area(Vec2::new(i as f32 / 100.0, 0.37)).p;
            assert!((p.z - 2.0).abs() < 1e-5);
            assert!((p.x / 2.0).powi(2) + (p.y / 3.0).powi(2) <= 1.0 + 1e-4);
        }
    }
}
