//! CIE 1931 2° colour matching functions and the D65 illuminant.
//!
//! Data: `data/cie1931_2deg_cmf_1nm.csv` (CIE 018:2019 / CIE 15:2004, 1 nm) and
//! `data/cie_d65_spd.csv` (CIE 15:2004, 5 nm), both with their source in the header.
//! The tables are resampled once to 1 nm over the visible range and looked up with linear
//! interpolation.

use glam::{BVec4A, Vec4};
use std::sync::OnceLock;

/// Shortest wavelength the renderer samples, in nanometres.
pub const LAMBDA_MIN: f32 = 360.0;
/// Longest wavelength the renderer samples, in nanometres.
pub const LAMBDA_MAX: f32 = 830.0;
/// ∫ ȳ(λ) dλ over 360–830 nm for the 1 nm CIE 1931 table (Mitsuba 3's `CIE_Y_integral`).
pub const CIE_Y_INTEGRAL: f32 = 106.856895;

const N_SAMPLES: usize = (LAMBDA_MAX - LAMBDA_MIN) as usize + 1;
/// A mask that keeps every cell index (0..N_SAMPLES − 1) as it is; the tables are padded with
/// zeros to `INDEX_MASK + 2` entries so that a masked index and its successor need no bounds
/// check.
const INDEX_MASK: usize = 511;
const TABLE_LEN: usize = INDEX_MASK + 2;
const _: () = assert!(N_SAMPLES - 2 <= INDEX_MASK);

struct Tables {
    /// (x̄, ȳ, z̄, 0) per nm, interleaved so that one lookup interpolates all three.
    xyz: [Vec4; TABLE_LEN],
    /// D65 divided by its luminance, so that it lands on the film as sRGB (1, 1, 1).
    d65: [f32; TABLE_LEN],
}

fn parse_csv(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| {
            let row: Result<Vec<f64>, _> = l.split(',').map(|v| v.trim().parse()).collect();
            row.ok()
        })
        .collect()
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let cmf = parse_csv(include_str!("../../data/cie1931_2deg_cmf_1nm.csv"));
        let d65 = parse_csv(include_str!("../../data/cie_d65_spd.csv"));
        let mut t = Tables {
            xyz: [Vec4::ZERO; TABLE_LEN],
            d65: [0.0; TABLE_LEN],
        };
        for row in &cmf {
            let i = row[0] - LAMBDA_MIN as f64;
            if (0.0..N_SAMPLES as f64).contains(&i) {
                t.xyz[i as usize] = Vec4::new(row[1] as f32, row[2] as f32, row[3] as f32, 0.0);
            }
        }
        let d65_at = |lambda: f64| -> f64 {
            let k = d65.partition_point(|r| r[0] <= lambda);
            if k == 0 || k == d65.len() {
                return if k == d65.len() && d65[k - 1][0] == lambda {
                    d65[k - 1][1]
                } else {
                    0.0
                };
            }
            let (a, b) = (&d65[k - 1], &d65[k]);
            let f = (lambda - a[0]) / (b[0] - a[0]);
            a[1] * (1.0 - f) + b[1] * f
        };
        let mut d = [0f64; N_SAMPLES];
        let (mut y_d65, mut y_sum) = (0.0f64, 0.0f64);
        for (i, di) in d.iter_mut().enumerate() {
            *di = d65_at(LAMBDA_MIN as f64 + i as f64);
            y_d65 += *di * t.xyz[i].y as f64;
            y_sum += t.xyz[i].y as f64;
        }
        let norm = y_sum / y_d65;
        for i in 0..N_SAMPLES {
            t.d65[i] = (d[i] * norm) as f32;
        }
        t
    })
}

/// The 1 nm cell of `lambda` nm: its index and the fraction into it; None outside 360–830 nm.
#[inline]
fn cell(lambda: f32) -> Option<(usize, f32)> {
    let x = lambda - LAMBDA_MIN;
    if !(0.0..=(N_SAMPLES - 1) as f32).contains(&x) {
        return None;
    }
    let i = (x as usize).min(N_SAMPLES - 2);
    Some((i, x - i as f32))
}

/// [`cell`] of four wavelengths: the indices (valid even outside the range), the fractions,
/// and which lanes lie in 360–830 nm.
#[inline]
fn cells4(lambda: Vec4) -> ([usize; 4], Vec4, BVec4A) {
    let x = lambda - Vec4::splat(LAMBDA_MIN);
    let inside = x.cmpge(Vec4::ZERO) & x.cmple(Vec4::splat((N_SAMPLES - 1) as f32));
    // Clamped (`max` maps NaN to 0) so that out-of-range lanes index the table safely; they are
    // masked out afterwards. In range this is `cell`'s index, so `f` is `cell`'s fraction.
    let i = x
        .max(Vec4::ZERO)
        .min(Vec4::splat((N_SAMPLES - 2) as f32))
        .trunc();
    let f = x - i;
    let i = lane_indices(i).map(|i| i & INDEX_MASK);
    (i, f, inside)
}

/// Four whole numbers in [0, 2²³) as indices. A whole number below 2²³ plus 2²³ holds the
/// number in its mantissa bits: a cheaper conversion than the saturating `as usize`, lane by
/// lane.
#[inline]
pub(super) fn lane_indices(i: Vec4) -> [usize; 4] {
    (i + Vec4::splat(8_388_608.0))
        .to_array()
        .map(|v| (v.to_bits() & 0x7f_ffff) as usize)
}

#[inline]
fn lookup(table: &[f32; TABLE_LEN], lambda: f32) -> f32 {
    match cell(lambda) {
        Some((i, f)) => table[i] * (1.0 - f) + table[i + 1] * f,
        None => 0.0,
    }
}

/// (x̄, ȳ, z̄, 0) at `lambda` nm, interpolated as [`lookup`] does each component.
#[inline]
fn xyz_row(t: &Tables, lambda: f32) -> Vec4 {
    match cell(lambda) {
        Some((i, f)) => t.xyz[i] * (1.0 - f) + t.xyz[i + 1] * f,
        None => Vec4::ZERO,
    }
}

/// The CIE 1931 2° matching functions (x̄, ȳ, z̄) at `lambda` nm; 0 outside 360–830 nm.
#[inline]
pub fn xyz_bar(lambda: f32) -> [f32; 3] {
    xyz_row(tables(), lambda).truncate().to_array()
}

/// (x̄, ȳ, z̄, 0) at each of four wavelengths (nm), the same values as [`xyz_bar`].
#[inline]
pub fn xyz_bar4(lambda: [f32; 4]) -> [Vec4; 4] {
    let t = tables();
    let (i, f, inside) = cells4(Vec4::from_array(lambda));
    let (f, inside) = (f.to_array(), inside.bitmask());
    std::array::from_fn(|k| {
        if inside & (1 << k) != 0 {
            t.xyz[i[k]] * (1.0 - f[k]) + t.xyz[i[k] + 1] * f[k]
        } else {
            Vec4::ZERO
        }
    })
}

/// ȳ(λ) alone (photopic luminous efficiency), 0 outside 360–830 nm.
#[inline]
pub fn y_bar(lambda: f32) -> f32 {
    xyz_row(tables(), lambda).y
}

/// CIE D65 at `lambda` nm, scaled so that its luminance Y = ∫ȳ D65 / ∫ȳ is 1: on the film it
/// is the sRGB white (1, 1, 1). This is how Mitsuba 3 turns a plain number on an emitter into
/// a spectrum.
#[inline]
pub fn d65(lambda: f32) -> f32 {
    lookup(&tables().d65, lambda)
}

/// [`d65`] at four wavelengths (nm) at once, with the same values.
#[inline]
pub fn d65_4(lambda: Vec4) -> Vec4 {
    let t = &tables().d65;
    let (i, f, inside) = cells4(lambda);
    let a = Vec4::from_array(i.map(|i| t[i]));
    let b = Vec4::from_array(i.map(|i| t[i + 1]));
    Vec4::select(inside, a * (Vec4::ONE - f) + b * f, Vec4::ZERO)
}

/// Integrates `f(λ)` against the CIE matching functions at 1 nm over 360–830 nm and returns
/// CIE XYZ normalised by ∫ȳ (so the equal-energy spectrum f = 1 has Y = 1).
pub fn spectrum_to_xyz(f: impl Fn(f32) -> f32) -> [f32; 3] {
    let t = tables();
    let mut xyz = [0f64; 3];
    let mut y_sum = 0f64;
    for i in 0..N_SAMPLES {
        let v = f(LAMBDA_MIN + i as f32) as f64;
        let b = t.xyz[i];
        xyz[0] += v * b.x as f64;
        xyz[1] += v * b.y as f64;
        xyz[2] += v * b.z as f64;
        y_sum += b.y as f64;
    }
    xyz.map(|c| (c / y_sum) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_integral_matches_mitsuba_constant() {
        let s: f64 = tables().xyz.iter().map(|v| v.y as f64).sum();
        assert!((s as f32 - CIE_Y_INTEGRAL).abs() < 1e-3, "∫ȳ = {s}");
    }

    #[test]
    fn d65_is_srgb_white() {
        let xyz = spectrum_to_xyz(d65);
        let rgb = super::super::color::xyz_to_linear_srgb(xyz);
        for c in rgb {
            assert!((c - 1.0).abs() < 2e-3, "D65 → {rgb:?}");
        }
        // CIE 1931 chromaticity of D65: (0.3127, 0.3290).
        let s = xyz[0] + xyz[1] + xyz[2];
        assert!((xyz[0] / s - 0.3127).abs() < 2e-4 && (xyz[1] / s - 0.3290).abs() < 2e-4);
    }

    #[test]
    fn equal_energy_lands_as_mitsuba_reports() {
        // MITSUBA-XML.md: a one-number spectrum of 1 on an emitter lands as (1.2055, 0.9493, 0.9102).
        let rgb = super::super::color::xyz_to_linear_srgb(spectrum_to_xyz(|_| 1.0));
        let want = [1.2055, 0.9493, 0.9102];
        for k in 0..3 {
            assert!((rgb[k] - want[k]).abs() < 2e-3, "{rgb:?}");
        }
    }

    #[test]
    fn interpolation_and_range() {
        assert_eq!(xyz_bar(300.0), [0.0; 3]);
        assert_eq!(xyz_bar(900.0), [0.0; 3]);
        let a = y_bar(555.0);
        let b = y_bar(556.0);
        assert!((y_bar(555.5) - 0.5 * (a + b)).abs() < 1e-7);
        assert!(y_bar(830.0) > 0.0);
    }
}
