//! The operations inside `<transform>`: `translate`, `rotate`, `scale`, `matrix`, `lookat`, as
//! matrices built the way Mitsuba 3's `Transform4f` builds them.

use glam::{DMat3, DMat4, DVec3, DVec4};

/// Translation by `t`.
pub fn translate(t: DVec3) -> DMat4 {
    DMat4::from_translation(t)
}

/// Non-uniform scale by `s`.
pub fn scale(s: DVec3) -> DMat4 {
    DMat4::from_scale(s)
}

/// Counter-clockwise rotation by `angle_deg` degrees about `axis` (normalised here; must not be
/// zero), right-handed: Rodrigues' formula `R = cos θ I + sin θ [a]× + (1 − cos θ) a aᵀ`.
pub fn rotate(axis: DVec3, angle_deg: f64) -> Result<DMat4, String> {
    if axis == DVec3::ZERO || !axis.is_finite() {
        return Err("the rotation axis must be a finite non-zero vector".into());
    }
    let a = axis.normalize();
    let (sin, cos) = angle_deg.to_radians().sin_cos();
    let cross = DMat3::from_cols(
        DVec3::new(0.0, a.z, -a.y),
        DVec3::new(-a.z, 0.0, a.x),
        DVec3::new(a.y, -a.x, 0.0),
    );
    let outer = DMat3::from_cols(a * a.x, a * a.y, a * a.z);
    let r = DMat3::IDENTITY * cos + cross * sin + outer * (1.0 - cos);
    Ok(DMat4::from_mat3(r))
}

/// A matrix from 16 numbers (row-major, 4×4) or 9 numbers (row-major 3×3, completed by the
/// identity's last row and column).
pub fn matrix(values: &[f64]) -> Result<DMat4, String> {
    match values.len() {
        16 => Ok(DMat4::from_cols_slice(values).transpose()),
        9 => Ok(DMat4::from_mat3(DMat3::from_cols_slice(values).transpose())),
        n => Err(format!("a matrix needs 16 or 9 numbers, found {n}")),
    }
}

/// The camera-to-world matrix of a camera at `origin` looking at `target`, Mitsuba's
/// `Transform4f::look_at`: camera space has +X left (`cross(up, dir)`), +Y up, +Z forward, so
/// the columns are `(left, up', dir, origin)`. When `up` is absent (zero) or parallel to the
/// viewing direction, a perpendicular one is chosen as Mitsuba's `coordinate_system` does.
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Result<DMat4, String> {
    let dir = (target - origin).normalize_or_zero();
    if dir == DVec3::ZERO || !dir.is_finite() {
        return Err("lookat: origin and target must be distinct finite points".into());
    }
    let mut left = up.cross(dir);
    if !(left.length() > 1e-9 * up.length()) || up == DVec3::ZERO {
        left = coordinate_system(dir).0.cross(dir);
    }
    let left = left.normalize();
    let new_up = dir.cross(left);
    Ok(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        DVec4::new(origin.x, origin.y, origin.z, 1.0),
    ))
}

/// Two unit vectors completing the unit vector `n` to an orthonormal basis, by the method of
/// Duff et al. 2017 ("Building an orthonormal basis, revisited"), as in Mitsuba 3.
pub fn coordinate_system(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DMat4, b: DMat4) -> bool {
        a.abs_diff_eq(b, 1e-12)
    }

    #[test]
    fn rotation_is_counter_clockwise() {
        let r = rotate(DVec3::Z, 90.0).unwrap();
        assert!(r.transform_vector3(DVec3::X).abs_diff_eq(DVec3::Y, 1e-12));
        let g = DMat4::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        assert!(close(
            rotate(DVec3::new(2.0, 4.0, 6.0), 0.7f64.to_degrees()).unwrap(),
            g
        ));
        assert!(rotate(DVec3::ZERO, 10.0).is_err());
    }

    #[test]
    fn matrices_are_row_major() {
        let m: Vec<f64> = (0..16).map(f64::from).collect();
        let m = matrix(&m).unwrap();
        assert_eq!(m.row(0), DVec4::new(0.0, 1.0, 2.0, 3.0));
        assert_eq!(m.col(3), DVec4::new(3.0, 7.0, 11.0, 15.0));
        let m3 = matrix(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]).unwrap();
        assert_eq!(m3.row(1), DVec4::new(4.0, 5.0, 6.0, 0.0));
        assert_eq!(m3.row(3), DVec4::W);
        assert!(matrix(&[1.0; 4]).is_err());
    }

    #[test]
    fn look_at_axes() {
        let m = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        // Looking down −Z with +Y up, camera +X (left) is cross(Y, −Z) = −X in the world.
        assert!(m.col(2).truncate().abs_diff_eq(-DVec3::Z, 1e-12));
        assert!(m.col(1).truncate().abs_diff_eq(DVec3::Y, 1e-12));
        assert!(m.col(0).truncate().abs_diff_eq(-DVec3::X, 1e-12));
        assert!(m.col(3).abs_diff_eq(DVec4::new(0.0, 0.0, 5.0, 1.0), 1e-12));
        // Parallel or absent `up`: some orthonormal frame is chosen.
        for up in [DVec3::ZERO, DVec3::Z] {
            let m = look_at(DVec3::ZERO, DVec3::Z, up).unwrap();
            let r = DMat3::from_mat4(m);
            assert!((r.transpose() * r).abs_diff_eq(DMat3::IDENTITY, 1e-12));
            assert!((r.determinant() - 1.0).abs() < 1e-12);
        }
        assert!(look_at(DVec3::ONE, DVec3::ONE, DVec3::Y).is_err());
    }

    #[test]
    fn coordinate_system_is_orthonormal() {
        for n in [DVec3::Z, -DVec3::Z, DVec3::new(0.3, -0.4, 0.5).normalize()] {
            let (s, t) = coordinate_system(n);
            assert!((s.length() - 1.0).abs() < 1e-12 && (t.length() - 1.0).abs() < 1e-12);
            assert!(s.dot(n).abs() < 1e-12 && t.dot(n).abs() < 1e-12 && s.dot(t).abs() < 1e-12);
        }
    }
}
