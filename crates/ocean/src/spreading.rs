//! Directional spreading functions D(ω, θ) in rad⁻¹, normalised so that ∫₋π^π D dθ = 1, where
//! θ is the angle of travel measured from the wind direction.

use crate::dispersion::G;
use std::f64::consts::PI;

/// A directional spreading function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spreading {
    /// cos²ˢ(θ/2) with a fixed exponent s (Longuet-Higgins, Cartwright & Smith 1963).
    Cos2s { s: f64 },
    /// cos²ˢ(θ/2) with s(ω) of Mitsuyasu et al. (1975): s = sp (ω/ωp)⁵ below the peak,
    /// sp (ω/ωp)^-2.5 above, sp = 11.5 (ωp U₁₀ / g)^-2.5.
    Mitsuyasu,
    /// cos²ˢ(θ/2) with s(ω) of Hasselmann, Dunckel & Ewing (1980): s = 6.97 (ω/ωp)^4.06 below
    /// the peak, 9.77 (ω/ωp)^μ above, μ = -2.33 - 1.45 (U₁₀/cp - 1.17).
    Hasselmann,
    /// sech²(βθ) of Donelan, Hamilton & Hui (1985) with Banner's (1990) high-frequency β.
    DonelanBanner,
}

/// ln Γ(x) for x > 0 (Lanczos 1964, g = 7, n = 9).
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// cos²ˢ(θ/2) Γ(s+1) / (2√π Γ(s+½)), normalised over (-π, π].
fn cos2s(s: f64, theta: f64) -> f64 {
    let norm = (ln_gamma(s + 1.0) - ln_gamma(s + 0.5)).exp() / (2.0 * PI.sqrt());
    norm * (0.5 * theta).cos().abs().powf(2.0 * s)
}

impl Spreading {
    /// D(ω, θ) in rad⁻¹ for angular frequency `omega` (rad s⁻¹), angle `theta` (rad) from the
    /// wind, peak frequency `omega_p` (rad s⁻¹) and wind speed `wind_speed` at 10 m (m s⁻¹).
    pub fn d(&self, omega: f64, theta: f64, omega_p: f64, wind_speed: f64) -> f64 {
        let theta = (theta + PI).rem_euclid(2.0 * PI) - PI;
        let r = omega / omega_p;
        match *self {
            Spreading::Cos2s { s } => cos2s(s, theta),
            Spreading::Mitsuyasu => {
                let sp = 11.5 * (omega_p * wind_speed / G).powf(-2.5);
                let s = if r <= 1.0 {
                    sp * r.powi(5)
                } else {
                    sp * r.powf(-2.5)
                };
                cos2s(s, theta)
            }
            Spreading::Hasselmann => {
                let s = if r < 1.0 {
                    6.97 * r.powf(4.06)
                } else {
                    let cp = G / omega_p;
                    9.77 * r.powf(-2.33 - 1.45 * (wind_speed / cp - 1.17))
                };
                cos2s(s, theta)
            }
            Spreading::DonelanBanner => {
                let beta = if r < 0.95 {
                    2.61 * r.max(0.56).powf(1.3)
                } else if r < 1.6 {
                    2.28 * r.powf(-1.3)
                } else {
                    // Banner (1990), eq. 26.
                    10f64.powf(-0.4 + 0.8393 * (-0.567 * (r * r).ln()).exp())
                };
                beta / (2.0 * (beta * PI).tanh()) / (beta * theta).cosh().powi(2)
            }
        }
    }
}

impl Spreading {
    /// The spreading function by name: `mitsuyasu`, `hasselmann`, `donelan-banner`, or `cos2s`
    /// with exponent `s`.
    pub fn from_name(name: &str, s: f64) -> Result<Spreading, String> {
        Ok(match name.to_ascii_lowercase().as_str() {
            "mitsuyasu" => Spreading::Mitsuyasu,
            "hasselmann" => Spreading::Hasselmann,
            "donelan-banner" | "donelan" => Spreading::DonelanBanner,
            "cos2s" => Spreading::Cos2s { s },
            other => {
                return Err(format!(
                    "unknown spreading \"{other}\" (mitsuyasu, hasselmann, donelan-banner, cos2s)"
                ))
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_known_values() {
        assert!(ln_gamma(1.0).abs() < 1e-13);
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-11);
    }

    #[test]
    fn spreading_functions_are_normalised_and_peak_downwind() {
        let (wp, u) = (0.8, 10.0);
        for sp in [
            Spreading::Cos2s { s: 4.0 },
            Spreading::Mitsuyasu,
            Spreading::Hasselmann,
            Spreading::DonelanBanner,
        ] {
            for &r in &[0.7, 1.0, 1.5, 3.0, 8.0] {
                let n = 20_000;
                let h = 2.0 * PI / n as f64;
                let total: f64 = (0..n)
                    .map(|i| sp.d(r * wp, -PI + (i as f64 + 0.5) * h, wp, u) * h)
                    .sum();
                assert!((total - 1.0).abs() < 1e-6, "{sp:?} ω/ωp {r}: ∫D = {total}");
                assert!(sp.d(r * wp, 0.0, wp, u) > sp.d(r * wp, 2.5, wp, u));
            }
        }
    }
}
