//! CIE 1931 2° colour matching functions and the D65 illuminant.
//!
//! Data: `data/cie1931_2deg_cmf_1nm.csv` (CIE 018:2019 / CIE 15:2004, 1 nm) and
//! `data/cie_d65_spd.csv` (CIE 15:2004, 5 nm), both with their source in the header.
//! The tables are resampled once to 1 nm over the visible range and looked up with linear
//! interpolation.

use std::sync::OnceLock;

/// Shortest wavelength the renderer samples, in nanometres.
pub const LAMBDA_MIN: f32 = 360.0;
/// Longest wavelength the renderer samples, in nanometres.
pub const LAMBDA_MAX: f32 = 830.0;
/// ∫ ȳ(λ) dλ over 360–830 nm for the 1 nm CIE 1931 table (Mitsuba 3's `CIE_Y_integral`).
pub const CIE_Y_INTEGRAL: f32 = 106.856895;

const N_SAMPLES: usize = (LAMBDA_MAX - LAMBDA_MIN) as usize + 1;

struct Tables {
    x: [f32; N_SAMPLES],
    y: [f32; N_SAMPLES],
    z: [f32; N_SAMPLES],
    /// D65 divided by its luminance, so that it lands on the film as sRGB (1, 1, 1).
    d65: [f32; N_SAMPLES],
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
            x: [0.0; N_SAMPLES],
            y: [0.0; N_SAMPLES],
            z: [0.0; N_SAMPLES],
            d65: [0.0; N_SAMPLES],
        };
        for row in &cmf {
            let i = row[0] - LAMBDA_MIN as f64;
            if (0.0..N_SAMPLES as f64).contains(&i) {
                let i = i as usize;
                t.x[i] = row[1] as f32;
                t.y[i] = row[2] as f32;
                t.z[i] = row[3] as f32;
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
            y_d65 += *di * t.y[i] as f64;
            y_sum += t.y[i] as f64;
        }
        let norm = y_sum / y_d65;
        for i in 0..N_SAMPLES {
            t.d65[i] = (d[i] * norm) as f32;
        }
        t
    })
}

#[inline]
fn lookup(table: &[f32; N_SAMPLES], lambda: f32) -> f32 {
    let x = lambda - LAMBDA_MIN;
    if !(0.0..=(N_SAMPLES - 1) as f32).contains(&x) {
        return 0.0;
    }
    let i = (x as usize).min(N_SAMPLES - 2);
    let f = x - i as f32;
    table[i] * (1.0 - f) + table[i + 1] * f
}

/// The CIE 1931 2° matching functions (x̄, ȳ, z̄) at `lambda` nm; 0 outside 360–830 nm.
#[inline]
pub fn xyz_bar(lambda: f32) -> [f32; 3] {
    let t = tables();
    [
        lookup(&t.x, lambda),
        lookup(&t.y, lambda),
        lookup(&t.z, lambda),
    ]
}

/// ȳ(λ) alone (photopic luminous efficiency), 0 outside 360–830 nm.
#[inline]
pub fn y_bar(lambda: f32) -> f32 {
    lookup(&tables().y, lambda)
}

/// CIE D65 at `lambda` nm, scaled so that its luminance Y = ∫ȳ D65 / ∫ȳ is 1: on the film it
/// is the sRGB white (1, 1, 1). This is how Mitsuba 3 turns a plain number on an emitter into
/// a spectrum.
#[inline]
pub fn d65(lambda: f32) -> f32 {
    lookup(&tables().d65, lambda)
}

/// Integrates `f(λ)` against the CIE matching functions at 1 nm over 360–830 nm and returns
/// CIE XYZ normalised by ∫ȳ (so the equal-energy spectrum f = 1 has Y = 1).
pub fn spectrum_to_xyz(f: impl Fn(f32) -> f32) -> [f32; 3] {
    let t = tables();
    let mut xyz = [0f64; 3];
    let mut y_sum = 0f64;
    for i in 0..N_SAMPLES {
        let v = f(LAMBDA_MIN + i as f32) as f64;
        xyz[0] += v * t.x[i] as f64;
        xyz[1] += v * t.y[i] as f64;
        xyz[2] += v * t.z[i] as f64;
        y_sum += t.y[i] as f64;
    }
    xyz.map(|c| (c / y_sum) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_integral_matches_mitsuba_constant() {
        let s: f64 = tables().y.iter().map(|&v| v as f64).sum();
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
