//! Particle size distributions N(r): the shape of the number density over radius, before the
//! volume-fraction scaling of [`crate::population`]. Radii in micrometres.

use crate::quadrature::integrate_adaptive;
use std::f64::consts::PI;

/// Shape of a number-density distribution over radius r (µm); any overall factor is removed
/// by the volume-fraction scaling.
#[derive(Clone, Debug, PartialEq)]
pub enum SizeDistribution {
    /// Power law (Junge): N(r) ∝ r^(−exponent) for r_min ≤ r ≤ r_max.
    PowerLaw {
        /// Exponent ν of N(r) ∝ r^(−ν) (dimensionless; ocean particles ≈ 3–5).
        exponent: f64,
        /// Smallest radius (µm).
        r_min: f64,
        /// Largest radius (µm).
        r_max: f64,
    },
    /// Log-normal: N(r) ∝ exp(−(ln r − ln r_median)²/(2σ²))/r, truncated where it and its
    /// volume moment are negligible (ln r from ln r_median − 6σ to ln r_median + 3σ² + 6σ).
    LogNormal {
        /// Median radius of the number distribution (µm).
        r_median: f64,
        /// Standard deviation σ of ln r (dimensionless).
        sigma: f64,
    },
    /// Gamma (Hansen & Travis 1974, eq. 2.56): N(r) ∝ r^((1−3b)/b) e^(−r/(a b)) with effective
    /// radius a and effective variance b (0 < b < 1/3), truncated to 1e-3·a … where the
    /// volume moment is negligible.
    Gamma {
        /// Effective radius a (µm).
        r_eff: f64,
        /// Effective variance b (dimensionless).
        v_eff: f64,
    },
    /// Tabulated N(r) at ascending radii (µm), linear in between, zero outside.
    Tabulated {
        /// Radii (µm), ascending.
        radius: Vec<f64>,
        /// Relative number density at each radius (any unit).
        density: Vec<f64>,
    },
}

impl SizeDistribution {
    /// Unnormalised density N(r) at radius `r` (µm).
    pub fn density(&self, r: f64) -> f64 {
        let (lo, hi) = self.support();
        if r < lo || r > hi {
            return 0.0;
        }
        match self {
            SizeDistribution::PowerLaw { exponent, .. } => r.powf(-exponent),
            SizeDistribution::LogNormal { r_median, sigma } => {
                let z = (r / r_median).ln() / sigma;
                (-0.5 * z * z).exp() / (r * sigma * (2.0 * PI).sqrt())
            }
            SizeDistribution::Gamma { r_eff, v_eff } => {
                let alpha = (1.0 - 3.0 * v_eff) / v_eff;
                let c = r_eff * v_eff;
                // In logs to avoid overflow of r^α for narrow distributions.
                (alpha * (r / r_eff).ln() - (r - r_eff) / c).exp()
            }
            SizeDistribution::Tabulated { radius, density } => {
                let i = radius
                    .partition_point(|&x| x <= r)
                    .clamp(1, radius.len() - 1)
                    - 1;
                let t = ((r - radius[i]) / (radius[i + 1] - radius[i])).clamp(0.0, 1.0);
                density[i] + t * (density[i + 1] - density[i])
            }
        }
    }

    /// Radii (µm) outside which N(r) is zero or negligible.
    pub fn support(&self) -> (f64, f64) {
        match self {
            SizeDistribution::PowerLaw { r_min, r_max, .. } => (*r_min, *r_max),
            SizeDistribution::LogNormal { r_median, sigma } => (
                r_median * (-6.0 * sigma).exp(),
                r_median * (3.0 * sigma * sigma + 6.0 * sigma).exp(),
            ),
            SizeDistribution::Gamma { r_eff, v_eff } => {
                let alpha = (1.0 - 3.0 * v_eff) / v_eff;
                let c = r_eff * v_eff;
                // Volume moment ∝ Gamma(α+4, c): mean (α+4)c, sd √(α+4) c.
                (
                    1e-3 * r_eff,
                    c * (alpha + 4.0 + 12.0 * (alpha + 4.0).sqrt() + 40.0),
                )
            }
            SizeDistribution::Tabulated { radius, .. } => (radius[0], radius[radius.len() - 1]),
        }
    }

    /// Points (µm) where N(r) has kinks, to start adaptive integration from.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (lo, hi) = self.support();
        match self {
            SizeDistribution::Tabulated { radius, .. } => radius.clone(),
            SizeDistribution::LogNormal { r_median, .. } => vec![lo, *r_median, hi],
            _ => vec![lo, hi],
        }
    }

    /// Checks the parameters, returning a description of the first problem.
    pub fn validate(&self) -> Result<(), String> {
        let ok = match self {
            SizeDistribution::PowerLaw {
                exponent,
                r_min,
                r_max,
            } => exponent.is_finite() && *r_min > 0.0 && r_max > r_min,
            SizeDistribution::LogNormal { r_median, sigma } => *r_median > 0.0 && *sigma > 0.0,
            SizeDistribution::Gamma { r_eff, v_eff } => {
                *r_eff > 0.0 && *v_eff > 0.0 && *v_eff < 1.0 / 3.0
            }
            SizeDistribution::Tabulated { radius, density } => {
                radius.len() >= 2
                    && radius.len() == density.len()
                    && radius[0] > 0.0
                    && radius.windows(2).all(|w| w[1] > w[0])
                    && density.iter().all(|d| *d >= 0.0)
            }
        };
        if ok {
            Ok(())
        } else {
            Err(format!("invalid size distribution {self:?}"))
        }
    }

    /// Volume per unit of the unnormalised density, 4π/3 ∫ r³ N(r) dr (µm³ × density unit),
    /// by adaptive quadrature in ln r (lecture slide 14's volume fraction integral).
    pub fn volume_moment(&self) -> f64 {
        let breaks: Vec<f64> = log_breaks(&self.breakpoints(), 1.0);
        let mut f = |t: f64| {
            let r = t.exp();
            [r.powi(4) * self.density(r)]
        };
        4.0 / 3.0 * PI * integrate_adaptive(&mut f, &breaks, 0, 1e-10, 10_000).value[0]
    }
}

/// ln of the radii `points`, subdivided so that no interval is longer than `max_step` in ln r.
pub fn log_breaks(points: &[f64], max_step: f64) -> Vec<f64> {
    let mut out = vec![points[0].ln()];
    for w in points.windows(2) {
        let (a, b) = (w[0].ln(), w[1].ln());
        let k = ((b - a) / max_step).ceil().max(1.0) as usize;
        for j in 1..=k {
            out.push(a + (b - a) * j as f64 / k as f64);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volume_moments_match_closed_forms() {
        // Power law: 4π/3 ∫ r^(3−ν) dr = 4π/3 (b^(4−ν) − a^(4−ν))/(4−ν).
        let p = SizeDistribution::PowerLaw {
            exponent: 3.5,
            r_min: 0.01,
            r_max: 50.0,
        };
        let want = 4.0 / 3.0 * PI * (50f64.powf(0.5) - 0.01f64.powf(0.5)) / 0.5;
        assert!((p.volume_moment() / want - 1.0).abs() < 1e-9);
        // Log-normal: ∫ r³ N dr = exp(3 ln r_m + 9σ²/2).
        let l = SizeDistribution::LogNormal {
            r_median: 0.5,
            sigma: 0.4,
        };
        let want = 4.0 / 3.0 * PI * (3.0 * 0.5f64.ln() + 4.5 * 0.16).exp();
        assert!(
            (l.volume_moment() / want - 1.0).abs() < 1e-6,
            "{} {want}",
            l.volume_moment()
        );
        // Gamma with b = 0.1: α = 7, c = 0.1 a; ∫ r^(α+3) e^(−r/c) dr = Γ(α+4) c^(α+4), scaled by a^−α e^(a/c).
        let (a, b) = (2.0, 0.1);
        let g = SizeDistribution::Gamma { r_eff: a, v_eff: b };
        let c: f64 = a * b;
        let fact10: f64 = (1..=10).map(|k| k as f64).product();
        let want = 4.0 / 3.0 * PI * fact10 * c.powi(11) * a.powi(-7) * (a / c).exp();
        assert!(
            (g.volume_moment() / want - 1.0).abs() < 1e-6,
            "{} {want}",
            g.volume_moment()
        );
        // Hansen & Travis: the effective radius of the gamma distribution is a.
        let mut f = |t: f64| {
            let r = t.exp();
            [r.powi(4) * g.density(r), r.powi(3) * g.density(r)]
        };
        let br = log_breaks(&g.breakpoints(), 1.0);
        let m = integrate_adaptive(&mut f, &br, 0, 1e-10, 1000).value;
        assert!((m[0] / m[1] / a - 1.0).abs() < 1e-6);
    }

    #[test]
    fn tabulated_is_linear_and_zero_outside() {
        let t = SizeDistribution::Tabulated {
            radius: vec![1.0, 2.0, 4.0],
            density: vec![1.0, 3.0, 0.0],
        };
        assert_eq!(t.density(1.5), 2.0);
        assert_eq!(t.density(0.5), 0.0);
        assert_eq!(t.density(5.0), 0.0);
        assert!(t.validate().is_ok());
        assert!(SizeDistribution::Gamma {
            r_eff: 1.0,
            v_eff: 0.5
        }
        .validate()
        .is_err());
    }
}
