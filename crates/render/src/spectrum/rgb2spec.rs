//! RGB to spectrum upsampling with the sigmoid-polynomial function space of Jakob & Hanika,
//! "A Low-Dimensional Function Space for Efficient Spectral Upsampling" (CGF 38(2), 2019).
//!
//! The coefficient table is produced by our own optimiser, `tools/rgb2spec-opt` (run
//! `cargo run --release -p turbid-rgb2spec-opt -- crates/render/data/srgb_rgb2spec.bin`), and
//! committed. Its little-endian layout:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `TRBRGB2S` |
//! | 4 | format version (u32, 1) |
//! | 4 | resolution `res` (u32) |
//! | 4·res | brightness nodes z_k (f32, increasing from 0 to 1) |
//! | 4·3·res³·3 | coefficients (f32), indexed `[largest component][k][j][i][c]` |
//!
//! Entry (l, k, j, i) holds the fit of the colour whose largest component l equals z_k and whose
//! components (l+1) mod 3 and (l+2) mod 3 equal z_k·i/(res−1) and z_k·j/(res−1). The coefficients
//! are those of S(c₀λ² + c₁λ + c₂) with λ in nanometres.

use glam::Vec4;
use std::sync::OnceLock;

static SRGB_TABLE_BYTES: &[u8] = include_bytes!("../../data/srgb_rgb2spec.bin");

/// |x| beyond which S(x) rounds to 0 or 1. At ±2⁶⁰ the sigmoid below is exactly 0 or 1
/// (x² = 2¹²⁰ is exact, 1 + x² rounds to x², √ gives |x| back), so clamping the polynomial there
/// maps ±∞ (the coefficients of black and white) to their limits without a branch and changes
/// no finite value up to ±2⁶⁴, where x² would overflow.
const SIGMOID_X_MAX: f32 = (1u64 << 60) as f32;

/// The sigmoid S(x) = ½ + x / (2√(1+x²)) of the quadratic c₀λ² + c₁λ + c₂ (λ in nm).
#[inline]
pub fn sigmoid_polynomial(c: [f32; 3], lambda: f32) -> f32 {
    // JH19, eq. 8: the polynomial evaluated in Horner form.
    // Plain multiply-adds: without a target FMA unit `mul_add` becomes a slow library call.
    let x = ((c[0] * lambda + c[1]) * lambda + c[2]).clamp(-SIGMOID_X_MAX, SIGMOID_X_MAX);
    // JH19, eq. 9: the algebraic sigmoid.
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// [`sigmoid_polynomial`] at four wavelengths (nm) at once: the same operations in the same
/// order lane by lane, hence the same values.
#[inline]
pub fn sigmoid_polynomial4(c: [f32; 3], lambda: Vec4) -> Vec4 {
    // JH19, eq. 8 (Horner) and eq. 9 (the algebraic sigmoid), as in `sigmoid_polynomial`.
    let x = (Vec4::splat(c[0]) * lambda + Vec4::splat(c[1])) * lambda + Vec4::splat(c[2]);
    let x = Vec4::splat(SIGMOID_X_MAX).min(Vec4::splat(-SIGMOID_X_MAX).max(x));
    let root = Vec4::from_array((Vec4::ONE + x * x).to_array().map(f32::sqrt));
    Vec4::splat(0.5) + x / (Vec4::splat(2.0) * root)
}

/// Precomputed sigmoid-polynomial coefficients over the RGB cube of one colour space.
pub struct RgbToSpectrumTable {
    res: usize,
    z_nodes: Vec<f32>,
    coeffs: Vec<f32>,
}

/// Why a coefficient table could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("not an RGB-to-spectrum table (bad magic or version)")]
    BadHeader,
    #[error("RGB-to-spectrum table has {got} bytes, expected {expected}")]
    BadSize { got: usize, expected: usize },
}

impl RgbToSpectrumTable {
    /// Parses a table in the layout documented in this module.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, TableError> {
        if bytes.len() < 16 || &bytes[0..8] != b"TRBRGB2S" {
            return Err(TableError::BadHeader);
        }
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        if u32_at(8) != 1 {
            return Err(TableError::BadHeader);
        }
        let res = u32_at(12) as usize;
        let n_coeffs = 3 * res * res * res * 3;
        let expected = 16 + 4 * (res + n_coeffs);
        if bytes.len() != expected || res < 2 {
            return Err(TableError::BadSize {
                got: bytes.len(),
                expected,
            });
        }
        let floats: Vec<f32> = bytes[16..]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect();
        let (z_nodes, coeffs) = floats.split_at(res);
        Ok(Self {
            res,
            z_nodes: z_nodes.to_vec(),
            coeffs: coeffs.to_vec(),
        })
    }

    /// The table for linear sRGB primaries under D65 (as Mitsuba 3 and pbrt-v4 use).
    pub fn srgb() -> &'static Self {
        static TABLE: OnceLock<RgbToSpectrumTable> = OnceLock::new();
        TABLE.get_or_init(|| {
            Self::from_bytes(SRGB_TABLE_BYTES).expect("the committed sRGB table is valid")
        })
    }

    /// Coefficients of the spectrum whose colour under D65 is `rgb` (each clamped to [0, 1]).
    pub fn coefficients(&self, rgb: [f32; 3]) -> [f32; 3] {
        let rgb = rgb.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
        if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
            // A grey is a constant spectrum: S(c₂) = v for c₂ = (v − ½)/√(v(1−v)).
            let v = rgb[0];
            return if v <= 0.0 {
                [0.0, 0.0, f32::NEG_INFINITY]
            } else if v >= 1.0 {
                [0.0, 0.0, f32::INFINITY]
            } else {
                [0.0, 0.0, (v - 0.5) / (v * (1.0 - v)).sqrt()]
            };
        }
        let res = self.res;
        let l = if rgb[0] >= rgb[1] && rgb[0] >= rgb[2] {
            0
        } else if rgb[1] >= rgb[2] {
            1
        } else {
            2
        };
        let z = rgb[l];
        let scale = (res - 1) as f32 / z;
        let x = rgb[(l + 1) % 3] * scale;
        let y = rgb[(l + 2) % 3] * scale;
        let xi = (x as usize).min(res - 2);
        let yi = (y as usize).min(res - 2);
        let zi = self.z_nodes.partition_point(|&n| n <= z).clamp(1, res - 1) - 1;
        let dx = x - xi as f32;
        let dy = y - yi as f32;
        let dz = (z - self.z_nodes[zi]) / (self.z_nodes[zi + 1] - self.z_nodes[zi]);
        let at = |k: usize, j: usize, i: usize, c: usize| {
            self.coeffs[(((l * res + k) * res + j) * res + i) * 3 + c]
        };
        let lerp = |t: f32, a: f32, b: f32| a + t * (b - a);
        std::array::from_fn(|c| {
            let plane = |k: usize| {
                lerp(
                    dy,
                    lerp(dx, at(k, yi, xi, c), at(k, yi, xi + 1, c)),
                    lerp(dx, at(k, yi + 1, xi, c), at(k, yi + 1, xi + 1, c)),
                )
            };
            lerp(dz, plane(zi), plane(zi + 1))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigmoid_limits() {
        assert_eq!(sigmoid_polynomial([0.0, 0.0, 0.0], 500.0), 0.5);
        assert_eq!(sigmoid_polynomial([0.0, 0.0, f32::INFINITY], 500.0), 1.0);
        assert_eq!(
            sigmoid_polynomial([0.0, 0.0, f32::NEG_INFINITY], 500.0),
            0.0
        );
        assert!(sigmoid_polynomial([0.0, 1.0, -500.0], 700.0) > 0.99);
        // Huge finite polynomials reach the limits too (x² would overflow past 2⁶⁴).
        assert_eq!(sigmoid_polynomial([0.0, 0.0, 1e30], 500.0), 1.0);
        assert_eq!(sigmoid_polynomial([0.0, 0.0, -1e30], 500.0), 0.0);
        assert_eq!(sigmoid_polynomial([0.0, 0.0, 1e18], 500.0), 1.0);
        let l = Vec4::new(400.0, 500.0, 600.0, 700.0);
        assert_eq!(sigmoid_polynomial4([0.0, 0.0, f32::INFINITY], l), Vec4::ONE);
        assert_eq!(
            sigmoid_polynomial4([0.0, 0.0, f32::NEG_INFINITY], l),
            Vec4::ZERO
        );
    }

    #[test]
    fn grey_is_constant() {
        let c = RgbToSpectrumTable::srgb().coefficients([0.3, 0.3, 0.3]);
        for lambda in [380.0, 500.0, 700.0] {
            assert!((sigmoid_polynomial(c, lambda) - 0.3).abs() < 1e-6);
        }
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(RgbToSpectrumTable::from_bytes(b"garbage").is_err());
        let mut b = SRGB_TABLE_BYTES[..100].to_vec();
        assert!(RgbToSpectrumTable::from_bytes(&b).is_err());
        b[0] = b'X';
        assert!(RgbToSpectrumTable::from_bytes(&b).is_err());
    }
}
