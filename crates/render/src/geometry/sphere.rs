//! The analytic sphere (Mitsuba's `sphere`).

use super::{Frame, SurfacePoint};
use crate::sampling::{uniform_cone, uniform_sphere};
use glam::{Mat3, Vec2, Vec3};
use std::f32::consts::PI;

/// A sphere of `radius` around `center`; normals point outwards unless `flip_normals`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    /// Centre in world space.
    pub center: Vec3,
    /// Radius in scene units.
    pub radius: f32,
    /// Normals point inwards.
    pub flip_normals: bool,
    /// The rotation of the sphere's `to_world` (object → world): uv and ∂p/∂u, ∂p/∂v are those
    /// of the object frame, as Mitsuba's (a rotated sphere rotates its texture).
    pub rotation: Mat3,
}

impl Sphere {
    /// Closest intersection distance in (0, t_max), computed in the form of Haines et al.
    /// ("Precision improvements for ray/sphere intersection", Ray Tracing Gems, ch. 7, eq. 10),
    /// which stays accurate for small spheres far from the ray origin, and in f64 as Mitsuba 3
    /// does: in f32, c = |o − centre|² − r² loses all precision for large spheres (r = 10⁴ gives
    /// errors of 10⁻³ in t).
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let f = o.as_dvec3() - self.center.as_dvec3();
        let d = d.as_dvec3();
        let r = f64::from(self.radius);
        let a = d.length_squared();
        let b = -f.dot(d);
        let c = f.length_squared() - r * r;
        let l = f + (b / a) * d;
        let disc = a * (r * r - l.length_squared());
        if disc < 0.0 {
            return None;
        }
        let q = b + b.signum() * disc.sqrt();
        let (mut t0, mut t1) = (c / q, q / a);
        if q == 0.0 {
            t0 = 0.0;
            t1 = 0.0;
        }
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let t_max = f64::from(t_max);
        if t0 > 0.0 && t0 < t_max {
            Some(t0 as f32)
        } else if t1 > 0.0 && t1 < t_max {
            Some(t1 as f32)
        } else {
            None
        }
    }

    /// Surface data at a point on (or, by rounding, near) the sphere; the point is projected
    /// back onto the surface.
    pub fn surface_point(&self, p: Vec3) -> SurfacePoint {
        let (mut sp, local) = self.surface_frame(p);
        sp.uv = Vec2::new(
            crate::fastexp::atan2_turn(local.y, local.x),
            crate::fastexp::acos_half_turn(local.z),
        );
        // ∂p/∂v = πr(cos θ cos φ, cos θ sin φ, −sin θ) (Mitsuba's v = θ/π from +z).
        let sin_theta = local.truncate().length();
        let (cos_phi, sin_phi) = super::azimuth_cos_sin(local.x, local.y, sin_theta);
        sp.dpdv = self.rotation
            * Vec3::new(local.z * cos_phi, local.z * sin_phi, -sin_theta)
            * (PI * self.radius);
        sp
    }

    /// [`Self::surface_point`] without the uv and ∂p/∂v (left zero), for a BSDF that reads
    /// neither ([`crate::bsdf::Bsdf::reads_uv`]): position, normals and ∂p/∂u, which orients
    /// the shading frame, are the same.
    #[inline]
    pub fn surface_point_without_uv(&self, p: Vec3) -> SurfacePoint {
        self.surface_frame(p).0
    }

    /// Position, normals and ∂p/∂u at a point near the sphere (uv and ∂p/∂v zero), and the
    /// unit direction from the centre in the object frame.
    #[inline(always)]
    fn surface_frame(&self, p: Vec3) -> (SurfacePoint, Vec3) {
        let world = (p - self.center).normalize_or(Vec3::Z);
        let p = self.center + world * self.radius;
        let local = self.rotation.transpose() * world;
        let n = if self.flip_normals { -world } else { world };
        // Mitsuba's sphere: u = φ/2π around z, so ∂p/∂u = 2πr(−y, x, 0).
        let dpdu = self.rotation * Vec3::new(-local.y, local.x, 0.0) * (2.0 * PI * self.radius);
        let sp = SurfacePoint {
            p,
            n,
            ns: n,
            uv: Vec2::ZERO,
            dpdu,
            dpdv: Vec3::ZERO,
        };
        (sp, local)
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }

    /// A uniformly distributed point (pdf 1/area).
    pub fn sample_area(&self, u: Vec2) -> SurfacePoint {
        self.surface_point(self.center + self.radius * uniform_sphere(u))
    }

    /// Samples the solid angle the sphere subtends at `r` (uniform in the cone of visible
    /// directions, pbrt-v4 §6.2.4); returns the point and its solid-angle density. From inside
    /// the sphere it samples the area and converts the density.
    pub fn sample_solid_angle(&self, r: Vec3, u: Vec2) -> Option<(SurfacePoint, f32)> {
        let dc2 = (r - self.center).length_squared();
        let r2 = self.radius * self.radius;
        if dc2 <= r2 * 1.0001 {
            let sp = self.sample_area(u);
            let w = sp.p - r;
            let dist2 = w.length_squared();
            let cos = sp.n.dot(-w.normalize_or_zero()).abs();
            if dist2 == 0.0 || cos == 0.0 {
                return None;
            }
            return Some((sp, dist2 / (cos * self.area())));
        }
        let dc = dc2.sqrt();
        let sin_max2 = r2 / dc2;
        let cos_max = (1.0 - sin_max2).max(0.0).sqrt();
        let frame = Frame::from_normal((self.center - r) / dc);
        let local = uniform_cone(u, cos_max);
        let dir = frame.to_world(local);
        // The point where the sampled direction meets the sphere (nearest root).
        let t = self.intersect(r, dir, f32::INFINITY).unwrap_or_else(|| {
            // Grazing rounding: use the tangent point.
            (dc2 - r2).max(0.0).sqrt()
        });
        let sp = self.surface_point(r + t * dir);
        Some((sp, 1.0 / (2.0 * PI * (1.0 - cos_max))))
    }

    /// Solid-angle density of [`Self::sample_solid_angle`] for a direction that hits the
    /// sphere at `p_hit` with (unit) direction `wi` from `r`.
    pub fn pdf_solid_angle(&self, r: Vec3, p_hit: Vec3, wi: Vec3) -> f32 {
        let dc2 = (r - self.center).length_squared();
        let r2 = self.radius * self.radius;
        if dc2 <= r2 * 1.0001 {
            let sp = self.surface_point(p_hit);
            let dist2 = (p_hit - r).length_squared();
            let cos = sp.n.dot(wi).abs();
            if cos == 0.0 {
                return 0.0;
            }
            return dist2 / (cos * self.area());
        }
        let cos_max = (1.0 - r2 / dc2).max(0.0).sqrt();
        1.0 / (2.0 * PI * (1.0 - cos_max))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::tests::{assert_chi2, integrate_sphere};

    #[test]
    fn intersection() {
        let s = Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
            flip_normals: false,
            rotation: glam::Mat3::IDENTITY,
        };
        let t = s.intersect(Vec3::ZERO, Vec3::Z, f32::INFINITY).unwrap();
        assert!((t - 4.0).abs() < 1e-5);
        let t = s
            .intersect(Vec3::new(0.0, 0.0, 5.0), Vec3::Z, f32::INFINITY)
            .unwrap();
        assert!((t - 1.0).abs() < 1e-5);
        assert!(s.intersect(Vec3::ZERO, -Vec3::Z, f32::INFINITY).is_none());
        assert!(s
            .intersect(Vec3::new(1.01, 0.0, 0.0), Vec3::Z, f32::INFINITY)
            .is_none());
        // A tiny sphere far away stays accurate.
        let small = Sphere {
            center: Vec3::new(0.0, 0.0, 1e4),
            radius: 1e-2,
            flip_normals: false,
            rotation: glam::Mat3::IDENTITY,
        };
        let t = small.intersect(Vec3::ZERO, Vec3::Z, f32::INFINITY).unwrap();
        assert!((t - (1e4 - 1e-2)).abs() < 2e-3, "{t}");
    }

    /// χ² of solid-angle sampling, seen from outside, and its pdf integrating to 1 over the
    /// directions that hit the sphere.
    #[test]
    fn solid_angle_sampling_chi2() {
        let s = Sphere {
            center: Vec3::new(0.3, -0.2, 2.5),
            radius: 1.2,
            flip_normals: false,
            rotation: glam::Mat3::IDENTITY,
        };
        let r = Vec3::ZERO;
        let pdf = |d: Vec3| match s.intersect(r, d, f32::INFINITY) {
            Some(t) => s.pdf_solid_angle(r, r + t * d, d),
            None => 0.0,
        };
        assert_chi2(
            |u| {
                s.sample_solid_angle(r, u)
                    .map(|(sp, _)| (sp.p - r).normalize())
            },
            pdf,
        );
        let i = integrate_sphere(pdf);
        assert!((i - 1.0).abs() < 1e-2, "∫pdf = {i}");
    }

    /// From inside, area sampling converted to solid angle: χ² and normalisation.
    #[test]
    fn inside_sampling_chi2() {
        let s = Sphere {
            center: Vec3::ZERO,
            radius: 2.0,
            flip_normals: true,
            rotation: glam::Mat3::IDENTITY,
        };
        let r = Vec3::new(0.5, 0.3, -0.4);
        let pdf = |d: Vec3| match s.intersect(r, d, f32::INFINITY) {
            Some(t) => s.pdf_solid_angle(r, r + t * d, d),
            None => 0.0,
        };
        assert_chi2(
            |u| {
                s.sample_solid_angle(r, u)
                    .map(|(sp, _)| (sp.p - r).normalize())
            },
            pdf,
        );
        let i = integrate_sphere(pdf);
        assert!((i - 1.0).abs() < 1e-2, "∫pdf = {i}");
    }

    #[test]
    fn area_sampling_is_uniform_on_the_sphere() {
        let s = Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 0.5,
            flip_normals: false,
            rotation: glam::Mat3::IDENTITY,
        };
        assert_chi2(|u| Some(s.sample_area(u).n), |_| 1.0 / (4.0 * PI));
    }
}

#[cfg(test)]
mod rotated_tests {
    use super::*;

    /// A rotated sphere's uv and ∂p/∂u are those of its object frame: values from pip Mitsuba
    /// 3.9.1 (`sphere` with to_world = translate(0, 0, 1) · rotate(z, 225°), ray hits at the
    /// points below).
    #[test]
    fn rotated_sphere_uv_matches_mitsuba() {
        let a = 225f32.to_radians();
        let s = Sphere {
            center: Vec3::Z,
            radius: 1.0,
            flip_normals: false,
            rotation: Mat3::from_rotation_z(a),
        };
        for (p, uv, dpdu) in [
            (
                Vec3::new(0.940_721, 0.282_216, 1.188_144),
                Vec2::new(0.421_387, 0.439_753),
                Vec3::new(-1.773_217, 5.910_723, 0.0),
            ),
            (
                Vec3::new(-0.176_090, 0.880_451, 1.440_225),
                Vec2::new(0.656_416, 0.354_899),
                Vec3::new(-5.532_036, -1.106_407, 0.0),
            ),
        ] {
            let sp = s.surface_point(p);
            assert!(
                (sp.uv - uv).abs().max_element() < 1e-5,
                "{:?} vs {uv:?}",
                sp.uv
            );
            assert!(
                (sp.dpdu - dpdu).abs().max_element() < 1e-4,
                "{:?} vs {dpdu:?}",
                sp.dpdu
            );
        }
    }
}
