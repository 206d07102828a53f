//! The analytic open cylinder (Mitsuba's `cylinder`): the local surface x² + y² = 1,
//! 0 ≤ z ≤ 1 (no caps), normals outwards, placed by `to_world` · translate(p0) · frame(p1 − p0)
//! · scale(radius, radius, |p1 − p0|) as in Mitsuba 3's `src/shapes/cylinder.cpp`.

use super::{Aabb, Frame, SurfacePoint, Transform};
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::PI;

/// A cylinder: the local unit cylinder mapped to the world by an affine map whose x and y
/// axes are orthogonal and equally long (so a circle stays a circle).
#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder {
    /// Local → world.
    pub to_world: Transform,
    /// Normals point inwards.
    pub flip_normals: bool,
    area: f32,
}

/// Why a cylinder cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CylinderError {
    #[error("the radius {0} must be positive and finite")]
    BadRadius(f32),
    #[error("p0 and p1 must be distinct finite points")]
    BadAxis,
    #[error("the transform must keep the cross-section circular (no shear or unequal scale across the axis)")]
    NotCircular,
    #[error("the transform is singular")]
    Singular,
}

impl Cylinder {
    /// The cylinder of `radius` around the segment p0 → p1, placed by `to_world`.
    pub fn new(
        to_world: &Transform,
        p0: Vec3,
        p1: Vec3,
        radius: f32,
        flip_normals: bool,
    ) -> Result<Self, CylinderError> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(CylinderError::BadRadius(radius));
        }
        let axis = p1 - p0;
        let length = axis.length();
        if !(length > 0.0 && length.is_finite() && p0.is_finite()) {
            return Err(CylinderError::BadAxis);
        }
        let f = Frame::from_normal(axis / length);
        let frame = Mat4::from_cols(
            f.s.extend(0.0),
            f.t.extend(0.0),
            f.n.extend(0.0),
            p0.extend(1.0),
        );
        let m = to_world.m * frame * Mat4::from_scale(Vec3::new(radius, radius, length));
        let to_world = Transform::new(m).ok_or(CylinderError::Singular)?;
        let (ex, ey, ez) = (
            to_world.vector(Vec3::X),
            to_world.vector(Vec3::Y),
            to_world.vector(Vec3::Z),
        );
        let (rx, ry) = (ex.length(), ey.length());
        if (rx - ry).abs() > 1e-4 * rx || ex.dot(ey).abs() > 1e-4 * rx * ry {
            return Err(CylinderError::NotCircular);
        }
        // The side is swept by the circle along the axis: its area is the circumference times
        // the height measured perpendicular to the cross-section.
        let normal = ex.cross(ey).normalize();
        let height = ez.dot(normal).abs();
        Ok(Self {
            to_world,
            flip_normals,
            area: 2.0 * PI * rx * height,
        })
    }

    /// Closest intersection distance in (0, t_max). Affine maps preserve the ray parameter, so
    /// the quadratic (o + t d)²_xy = 1 is solved in the local frame, in f64 like the sphere.
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let lo = self.to_world.inv.transform_point3(o).as_dvec3();
        let ld = self.to_world.inv.transform_vector3(d).as_dvec3();
        let a = ld.x * ld.x + ld.y * ld.y;
        if a == 0.0 {
            return None;
        }
        let b = lo.x * ld.x + lo.y * ld.y;
        let c = lo.x * lo.x + lo.y * lo.y - 1.0;
        // Closest approach to the axis, as in the sphere's form (Haines et al. 2019, eq. 10).
        let l = glam::DVec2::new(lo.x - b / a * ld.x, lo.y - b / a * ld.y);
        let disc = a * (1.0 - l.length_squared());
        if disc < 0.0 {
            return None;
        }
        let q = -b - b.signum() * disc.sqrt();
        let (mut t0, mut t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q / a) };
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let t_max = f64::from(t_max);
        [t0, t1]
            .into_iter()
            .find(|&t| t > 0.0 && t < t_max && (0.0..=1.0).contains(&(lo.z + t * ld.z)))
            .map(|t| t as f32)
    }

    /// Surface data at a world-space point on (or, by rounding, near) the cylinder, projected
    /// back onto it; uv = (φ/2π, z) as Mitsuba.
    pub fn surface_point(&self, p: Vec3) -> SurfacePoint {
        let l = self.to_world.inv.transform_point3(p);
        let radial = Vec2::new(l.x, l.y).normalize_or(Vec2::X);
        let z = l.z.clamp(0.0, 1.0);
        let mut n = self.to_world.normal(radial.extend(0.0)).normalize();
        if self.flip_normals {
            n = -n;
        }
        SurfacePoint {
            p: self.to_world.point(radial.extend(z)),
            n,
            ns: n,
            uv: Vec2::new(crate::fastexp::atan2_turn(radial.y, radial.x), z),
            // Mitsuba's cylinder: u = φ/2π around the axis, v = z along it.
            dpdu: self
                .to_world
                .vector(Vec3::new(-radial.y, radial.x, 0.0) * (2.0 * PI)),
            dpdv: self.to_world.vector(Vec3::Z),
        }
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        self.area
    }

    /// A uniformly distributed point (pdf 1/area): (φ, z) uniform on the local cylinder stays
    /// uniform in area under a map that keeps the cross-section a circle.
    pub fn sample_area(&self, u: Vec2) -> SurfacePoint {
        let phi = 2.0 * PI * u.x;
        self.surface_point(self.to_world.point(Vec3::new(phi.cos(), phi.sin(), u.y)))
    }

    /// World bounds (of the local box [−1, 1]² × [0, 1]).
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { 0.0 } else { 1.0 },
            );
            b.grow(self.to_world.point(c));
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn z_cylinder(radius: f32, length: f32) -> Cylinder {
        Cylinder::new(
            &Transform::default(),
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, length),
            radius,
            false,
        )
        .unwrap()
    }

    #[test]
    fn intersection_against_analytic_cases() {
        let c = z_cylinder(2.0, 3.0);
        // From outside, perpendicular to the axis: enters at x = −2.
        let t = c
            .intersect(Vec3::new(-5.0, 0.0, 1.0), Vec3::X, 100.0)
            .unwrap();
        assert!((t - 3.0).abs() < 1e-5);
        // Off-centre chord at y = 1: x = ±√3.
        let t = c
            .intersect(Vec3::new(-5.0, 1.0, 1.0), Vec3::X, 100.0)
            .unwrap();
        assert!((t - (5.0 - 3f32.sqrt())).abs() < 1e-5, "{t}");
        // From inside: the far wall (open cylinder, no caps).
        let t = c
            .intersect(Vec3::new(0.5, 0.0, 1.5), Vec3::X, 100.0)
            .unwrap();
        assert!((t - 1.5).abs() < 1e-5);
        // Along the axis, through the open ends: no hit.
        assert!(c
            .intersect(Vec3::new(0.0, 0.0, -1.0), Vec3::Z, 100.0)
            .is_none());
        // Above the top (z > 3) and past t_max: no hit.
        assert!(c
            .intersect(Vec3::new(-5.0, 0.0, 3.5), Vec3::X, 100.0)
            .is_none());
        assert!(c
            .intersect(Vec3::new(-5.0, 0.0, 1.0), Vec3::X, 2.9)
            .is_none());
        // Misses beside the cylinder.
        assert!(c
            .intersect(Vec3::new(-5.0, 2.1, 1.0), Vec3::X, 100.0)
            .is_none());
        // A slanted ray that enters the side below the top but would exit above it: the
        // first root counts, the second (z > 3) does not.
        let d = Vec3::new(1.0, 0.0, 1.0).normalize();
        let t = c.intersect(Vec3::new(-3.0, 0.0, 0.5), d, 100.0).unwrap();
        let p = Vec3::new(-3.0, 0.0, 0.5) + t * d;
        assert!((p - Vec3::new(-2.0, 0.0, 1.5)).length() < 1e-5, "{p}");
        let sp = c.surface_point(p);
        assert!((sp.n - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-5);
        assert!((sp.uv - Vec2::new(0.5, 0.5)).length() < 1e-5, "{}", sp.uv);
    }

    #[test]
    fn placement_by_points_and_transform() {
        // Mitsuba's p0/p1/radius, then a to_world that scales uniformly and moves.
        let t = Transform::new(
            Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(2.0)),
        )
        .unwrap();
        let c = Cylinder::new(
            &t,
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            0.5,
            true,
        )
        .unwrap();
        // Axis along y from (1, −2, 0) to (1, 2, 0), radius 1: area 2π · 1 · 4.
        assert!((c.area() - 8.0 * PI).abs() < 1e-4);
        let hit = c
            .intersect(Vec3::new(1.0, 0.0, 5.0), -Vec3::Z, 100.0)
            .unwrap();
        assert!((hit - 4.0).abs() < 1e-5);
        // flip_normals: the normal points into the cylinder.
        let sp = c.surface_point(Vec3::new(1.0, 0.0, 1.0));
        assert!((sp.n - -Vec3::Z).length() < 1e-5, "{}", sp.n);
        let b = c.bounds();
        assert!(b.min.y <= -2.0 + 1e-5 && b.max.y >= 2.0 - 1e-5 && b.min.x <= 0.0 + 1e-5);
        // A non-uniform scale across the axis makes an ellipse: rejected like Mitsuba does.
        let squash = Transform::new(Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0))).unwrap();
        assert_eq!(
            Cylinder::new(&squash, Vec3::ZERO, Vec3::Z, 1.0, false).unwrap_err(),
            CylinderError::NotCircular
        );
        // Scaling along the axis is fine.
        let tall = Transform::new(Mat4::from_scale(Vec3::new(1.0, 1.0, 3.0))).unwrap();
        let c = Cylinder::new(&tall, Vec3::ZERO, Vec3::Z, 1.0, false).unwrap();
        assert!((c.area() - 6.0 * PI).abs() < 1e-4);
        assert_eq!(
            Cylinder::new(&Transform::default(), Vec3::ZERO, Vec3::ZERO, 1.0, false).unwrap_err(),
            CylinderError::BadAxis
        );
        assert_eq!(
            Cylinder::new(&Transform::default(), Vec3::ZERO, Vec3::Z, -1.0, false).unwrap_err(),
            CylinderError::BadRadius(-1.0)
        );
    }

    #[test]
    fn area_sampling_is_uniform_with_pdf_one_over_area() {
        // A tilted cylinder: sampled points lie on the surface, and the fraction in any band
        // of height or angle equals its share of the area (χ² over a 8 × 8 grid in (φ, z)).
        let t = Transform::new(
            Mat4::from_rotation_x(0.7) * Mat4::from_translation(Vec3::new(0.3, 0.0, -1.0)),
        )
        .unwrap();
        let c = Cylinder::new(
            &t,
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 2.0),
            0.75,
            false,
        )
        .unwrap();
        let height = 6f32.sqrt();
        assert!((c.area() - 2.0 * PI * 0.75 * height).abs() < 1e-4);
        let mut rng = crate::sampler::Pcg32::new(11, 0);
        let n = 64_000;
        let mut bins = [0u32; 64];
        for _ in 0..n {
            let sp = c.sample_area(Vec2::new(rng.uniform(), rng.uniform()));
            let l = c.to_world.inv.transform_point3(sp.p);
            assert!(
                ((l.x * l.x + l.y * l.y) - 1.0).abs() < 1e-4 && (-1e-5..=1.0 + 1e-5).contains(&l.z)
            );
            // The surface point is where the intersection finds the surface.
            let o = sp.p + sp.n * 0.5;
            let hit = c.intersect(o, -sp.n, 10.0).unwrap();
            assert!((hit - 0.5).abs() < 1e-3, "{hit}");
            let i = ((sp.uv.x * 8.0) as usize).min(7) * 8 + ((sp.uv.y * 8.0) as usize).min(7);
            bins[i] += 1;
        }
        let expected = n as f64 / 64.0;
        let chi2: f64 = bins
            .iter()
            .map(|&b| (f64::from(b) - expected).powi(2) / expected)
            .sum();
        // 63 degrees of freedom: p = 10⁻⁴ at χ² ≈ 110.
        assert!(chi2 < 110.0, "χ² = {chi2}");
    }
}
