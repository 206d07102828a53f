//! The pinhole perspective camera (Mitsuba's `perspective`).
//!
//! Camera space follows Mitsuba 3: +Z looks forward, +Y is up and **+X points left**, so that a
//! `lookat` transform maps (left, up, forward) to (up × dir, up, dir). Film coordinates have
//! their origin at the top-left corner of the full film, x to the right and y down, in pixels.

use crate::geometry::{Ray, Transform};
use glam::{Vec2, Vec3};

/// Which film axis the field of view is measured along (Mitsuba's `fov_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// Horizontal.
    X,
    /// Vertical.
    Y,
    /// The film diagonal.
    Diagonal,
    /// The smaller of the two film axes.
    Smaller,
    /// The larger of the two film axes.
    Larger,
}

/// A pinhole camera.
#[derive(Clone, Debug)]
pub struct PerspectiveCamera {
    /// Camera → world.
    pub to_world: Transform,
    /// Full film size in pixels (the crop window does not change the projection).
    pub film_size: glam::UVec2,
    /// Rays start at this distance along the view axis (scene units).
    pub near_clip: f32,
    /// Rays end at this distance along the view axis (scene units).
    pub far_clip: f32,
    tan_half: Vec2,
}

/// Why a camera cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CameraError {
    #[error("field of view {0}° is outside (0°, 180°)")]
    BadFov(f32),
    #[error("near_clip {near} and far_clip {far} must satisfy 0 < near_clip < far_clip")]
    BadClip { near: f32, far: f32 },
    #[error("film size {0}×{1} must be positive")]
    BadFilm(u32, u32),
}

impl PerspectiveCamera {
    /// A camera with field of view `fov_degrees` along `axis`.
    pub fn new(
        to_world: Transform,
        film_size: glam::UVec2,
        fov_degrees: f32,
        axis: FovAxis,
        near_clip: f32,
        far_clip: f32,
    ) -> Result<Self, CameraError> {
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
            return Err(CameraError::BadFov(fov_degrees));
        }
        if !(near_clip > 0.0 && far_clip > near_clip && far_clip.is_finite()
            || far_clip == f32::INFINITY && near_clip > 0.0)
        {
            return Err(CameraError::BadClip {
                near: near_clip,
                far: far_clip,
            });
        }
        if film_size.x == 0 || film_size.y == 0 {
            return Err(CameraError::BadFilm(film_size.x, film_size.y));
        }
        let (w, h) = (film_size.x as f32, film_size.y as f32);
        let t = (0.5 * fov_degrees.to_radians()).tan();
        let axis = match axis {
            FovAxis::Smaller if w <= h => FovAxis::X,
            FovAxis::Smaller => FovAxis::Y,
            FovAxis::Larger if w >= h => FovAxis::X,
            FovAxis::Larger => FovAxis::Y,
            a => a,
        };
        let tan_half = match axis {
            FovAxis::X => Vec2::new(t, t * h / w),
            FovAxis::Y => Vec2::new(t * w / h, t),
            _ => {
                let diag = (w * w + h * h).sqrt();
                Vec2::new(t * w / diag, t * h / diag)
            }
        };
        Ok(Self {
            to_world,
            film_size,
            near_clip,
            far_clip,
            tan_half,
        })
    }

    /// Tangents of the half field of view along x and y.
    pub fn tan_half_fov(&self) -> Vec2 {
        self.tan_half
    }

    /// The primary ray through `film_pos` (pixels, full-film coordinates); `t` starts at the
    /// near clip plane and ends at the far one. The ray direction is unit length.
    #[inline]
    pub fn generate_ray(&self, film_pos: Vec2) -> Ray {
        let ndc = film_pos / self.film_size.as_vec2() * 2.0 - Vec2::ONE;
        // +X is left and +Y up in camera space, while film x runs right and y down.
        let local = Vec3::new(-ndc.x * self.tan_half.x, -ndc.y * self.tan_half.y, 1.0);
        let inv_len = 1.0 / local.length();
        let d = self.to_world.vector(local * inv_len).normalize();
        let o = self.to_world.point(Vec3::ZERO);
        // Distances along the view axis become distances along the (unit) ray.
        let t_min = self.near_clip * inv_len.recip();
        let t_max = self.far_clip * inv_len.recip();
        Ray {
            o: o + d * t_min,
            d,
            t_max: t_max - t_min,
        }
    }

    /// Camera position in world space.
    pub fn position(&self) -> Vec3 {
        self.to_world.point(Vec3::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, UVec2};

    fn cam(axis: FovAxis, size: UVec2) -> PerspectiveCamera {
        PerspectiveCamera::new(Transform::default(), size, 90.0, axis, 0.01, 100.0).unwrap()
    }

    #[test]
    fn centre_ray_looks_forward_and_x_is_left() {
        let c = cam(FovAxis::X, UVec2::new(200, 100));
        let r = c.generate_ray(Vec2::new(100.0, 50.0));
        assert!((r.d - Vec3::Z).length() < 1e-6);
        // Left edge of the film: direction (1, 0, 1)/√2 in camera space (+X left, fov 90°).
        let l = c.generate_ray(Vec2::new(0.0, 50.0));
        assert!((l.d - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-6);
        // Top edge: up, with half the tangent (aspect 2).
        let t = c.generate_ray(Vec2::new(100.0, 0.0));
        assert!((t.d - Vec3::new(0.0, 0.5, 1.0).normalize()).length() < 1e-6);
        assert!((r.o.z - 0.01).abs() < 1e-7 && (r.t_max - (100.0 - 0.01)).abs() < 1e-3);
    }

    #[test]
    fn fov_axes() {
        let s = UVec2::new(200, 100);
        assert!((cam(FovAxis::Y, s).tan_half_fov() - Vec2::new(2.0, 1.0)).length() < 1e-6);
        assert!((cam(FovAxis::Smaller, s).tan_half_fov().y - 1.0).abs() < 1e-6);
        assert!((cam(FovAxis::Larger, s).tan_half_fov().x - 1.0).abs() < 1e-6);
        let d = cam(FovAxis::Diagonal, s).tan_half_fov();
        assert!((d.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn to_world_moves_rays() {
        let m = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
            * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let c = PerspectiveCamera::new(
            Transform::new(m).unwrap(),
            UVec2::new(10, 10),
            40.0,
            FovAxis::X,
            1.0,
            10.0,
        )
        .unwrap();
        let r = c.generate_ray(Vec2::new(5.0, 5.0));
        assert!((r.d - Vec3::X).length() < 1e-6);
        assert!((r.o - Vec3::new(2.0, 2.0, 3.0)).length() < 1e-5);
    }

    #[test]
    fn rejects_bad_parameters() {
        let t = Transform::default();
        assert!(PerspectiveCamera::new(t, UVec2::new(1, 1), 0.0, FovAxis::X, 0.1, 1.0).is_err());
        assert!(PerspectiveCamera::new(t, UVec2::new(1, 1), 180.0, FovAxis::X, 0.1, 1.0).is_err());
        assert!(PerspectiveCamera::new(t, UVec2::new(1, 1), 45.0, FovAxis::X, 1.0, 0.5).is_err());
        assert!(PerspectiveCamera::new(t, UVec2::new(0, 1), 45.0, FovAxis::X, 0.1, 1.0).is_err());
    }
}
