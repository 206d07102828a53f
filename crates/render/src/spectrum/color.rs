//! Colour spaces: CIE XYZ to linear sRGB (Rec. 709 primaries, D65 white), and the sRGB transfer
//! curve for 8-bit output.

/// XYZ → linear sRGB, the matrix Mitsuba 3 uses (`xyz_to_srgb`, IEC 61966-2-1 primaries).
pub const XYZ_TO_SRGB: [[f32; 3]; 3] = [
    [3.240479, -1.537150, -0.498535],
    [-0.969256, 1.875991, 0.041556],
    [0.055648, -0.204043, 1.057311],
];

/// Linear sRGB → XYZ, the inverse of [`XYZ_TO_SRGB`].
pub const SRGB_TO_XYZ: [[f32; 3]; 3] = [
    [0.412453, 0.357580, 0.180423],
    [0.212671, 0.715160, 0.072169],
    [0.019334, 0.119193, 0.950227],
];

#[inline]
fn mul(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// CIE XYZ to linear sRGB.
#[inline]
pub fn xyz_to_linear_srgb(xyz: [f32; 3]) -> [f32; 3] {
    mul(&XYZ_TO_SRGB, xyz)
}

/// Linear sRGB to CIE XYZ.
#[inline]
pub fn linear_srgb_to_xyz(rgb: [f32; 3]) -> [f32; 3] {
    mul(&SRGB_TO_XYZ, rgb)
}

/// Luminance (CIE Y) of a linear sRGB colour.
#[inline]
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.212671 * rgb[0] + 0.715160 * rgb[1] + 0.072169 * rgb[2]
}

/// The sRGB opto-electronic transfer function (IEC 61966-2-1), linear [0, 1] → encoded [0, 1].
#[inline]
pub fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        12.92 * v.max(0.0)
    } else {
        1.055 * v.min(1.0).powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`srgb_encode`].
#[inline]
pub fn srgb_decode(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrices_are_inverse() {
        for v in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.2, 0.5, 0.9]] {
            let back = xyz_to_linear_srgb(linear_srgb_to_xyz(v));
            for k in 0..3 {
                assert!((back[k] - v[k]).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn transfer_round_trip() {
        for i in 0..=100 {
            let v = i as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(v)) - v).abs() < 1e-5);
        }
        assert!((srgb_encode(0.5) - 0.735357).abs() < 1e-5);
    }
}
