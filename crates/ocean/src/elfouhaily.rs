//! The unified gravity–capillary spectrum of Elfouhaily, Chapron, Katsaros & Vandemark (1997,
//! JGR 102(C7), 15781–15796; "E97" below), the Cox & Munk (1954) slope statistics, and the
//! slope variance of the waves a grid cannot resolve.

use crate::dispersion::G;
use std::f64::consts::{LN_2, PI};

/// Wavenumber of the phase-speed minimum k_m = 370 rad m⁻¹ (E97, below eq. 40).
pub const K_M: f64 = 370.0;
/// Minimum phase speed c_m = 0.23 m s⁻¹ (E97, below eq. 40).
pub const C_M: f64 = 0.23;

/// The E97 omnidirectional spectrum ψ(k) = k⁻³ (B_l + B_h) and its spreading Δ(k).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elfouhaily {
    /// Wind speed at 10 m, m s⁻¹.
    pub wind_speed: f64,
    /// Inverse wave age Ω_c = U₁₀ / c_p (0.84 fully developed).
    pub omega_c: f64,
}

impl Elfouhaily {
    /// A fully developed sea, Ω_c = 0.84.
    pub fn fully_developed(wind_speed: f64) -> Self {
        Self {
            wind_speed,
            omega_c: 0.84,
        }
    }

    /// A fetch-limited sea: Ω_c = 0.84 tanh((X/X₀)^0.4)^-0.75, X = k₀ x, X₀ = 2.2e4 (E97 eq. 37).
    pub fn with_fetch(wind_speed: f64, fetch: f64) -> Self {
        let x = G / (wind_speed * wind_speed) * fetch;
        Self {
            wind_speed,
            omega_c: 0.84 * (x / 2.2e4).powf(0.4).tanh().powf(-0.75),
        }
    }

    /// Friction velocity u* in m s⁻¹ from U₁₀ = (u*/0.4) ln(10/z₀) with the roughness length
    /// z₀ = 3.7e-5 (U₁₀²/g) Ω_c^0.9 (E97 eq. 66, after Donelan et al. 1993).
    pub fn friction_velocity(&self) -> f64 {
        let u = self.wind_speed;
        let z0 = 3.7e-5 * u * u / G * self.omega_c.powf(0.9);
        0.41 * u / (10.0 / z0).ln()
    }

    /// Peak wavenumber k_p = k₀ Ω_c², k₀ = g / U₁₀², in rad m⁻¹ (E97 eq. 4).
    pub fn peak_wavenumber(&self) -> f64 {
        G / (self.wind_speed * self.wind_speed) * self.omega_c * self.omega_c
    }

    /// Phase speed with capillarity c = √(g/k (1 + (k/k_m)²)) in m s⁻¹ (E97 eq. 24).
    pub fn phase_speed(k: f64) -> f64 {
        (G / k * (1.0 + (k / K_M).powi(2))).sqrt()
    }

    /// The curvature spectra (B_l, B_h), dimensionless (E97 eqs. 31–32 and 40–41, 44).
    pub fn curvature_parts(&self, k: f64) -> (f64, f64) {
        let om = self.omega_c;
        let kp = self.peak_wavenumber();
        let cp = (G / kp).sqrt();
        let c = Self::phase_speed(k);
        let lpm = (-1.25 * (kp / k).powi(2)).exp(); // eq. 2
        let gamma = if om <= 1.0 {
            1.7
        } else {
            1.7 + 6.0 * om.log10()
        }; // eq. 3
        let sigma = 0.08 * (1.0 + 4.0 * om.powi(-3)); // eq. 3
        let big_gamma = (-((k / kp).sqrt() - 1.0).powi(2) / (2.0 * sigma * sigma)).exp();
        let jp = gamma.powf(big_gamma);
        let fp = lpm * jp * (-om / 10f64.sqrt() * ((k / kp).sqrt() - 1.0)).exp(); // eq. 32
        let alpha_p = 6e-3 * om.powf(0.55); // eq. 34
        let bl = 0.5 * alpha_p * (cp / c) * fp; // eq. 31
        let us = self.friction_velocity();
        let alpha_m = if us <= C_M {
            0.01 * (1.0 + (us / C_M).ln())
        } else {
            0.01 * (1.0 + 3.0 * (us / C_M).ln())
        }; // eq. 44
        let fm = lpm * jp * (-0.25 * (k / K_M - 1.0).powi(2)).exp(); // eq. 41
        let bh = 0.5 * alpha_m * (C_M / c) * fm; // eq. 40
        (bl, bh)
    }

    /// Curvature spectrum B(k) = k³ ψ(k), dimensionless.
    pub fn curvature(&self, k: f64) -> f64 {
        let (bl, bh) = self.curvature_parts(k);
        bl + bh
    }

    /// Omnidirectional spectrum ψ(k) in m³ (∫ ψ dk = m₀) (E97 eq. 30).
    pub fn omnidirectional(&self, k: f64) -> f64 {
        if k <= 0.0 {
            return 0.0;
        }
        self.curvature(k) / (k * k * k)
    }

    /// Up-/cross-wind spreading ratio Δ(k) = tanh(a₀ + a_p (c/c_p)^2.5 + a_m (c_m/c)^2.5) with
    /// a₀ = ln2/4, a_p = 4, a_m = 0.13 u*/c_m (E97 eq. 57); the directional spectrum is
    /// ψ(k)/k · (1 + Δ cos 2φ) / 2π (E97 eq. 67).
    pub fn spreading_delta(&self, k: f64) -> f64 {
        let cp = (G / self.peak_wavenumber()).sqrt();
        let c = Self::phase_speed(k);
        let am = 0.13 * self.friction_velocity() / C_M;
        (LN_2 / 4.0 + 4.0 * (c / cp).powf(2.5) + am * (C_M / c).powf(2.5)).tanh()
    }

    /// Slope variances of all waves outside the square |k_x|, |k_z| ≤ `k_nyquist` (rad m⁻¹), for
    /// a wind blowing at `wind_direction` (rad, from +x toward +z):
    /// σ² = ∫∫ (k·ê)² Ψ d²k = ∫ dφ ∫ B(k) (k̂·ê)² (1 + Δ cos 2φ)/2π d ln k.
    pub fn slope_variance_outside(&self, k_nyquist: f64, wind_direction: f64) -> SlopeVariance {
        // Cumulative tails C0(ln k) = ∫ B d ln k and C2 = ∫ B Δ d ln k from k to 30 k_m.
        let (a, b, n) = (
            k_nyquist.ln(),
            (30.0 * K_M).ln().max(k_nyquist.ln() + 1.0),
            6000,
        );
        let h = (b - a) / n as f64;
        let mut c0 = vec![0.0; n + 1];
        let mut c2 = vec![0.0; n + 1];
        let f = |i: usize| {
            let k = (a + h * i as f64).exp();
            let bk = self.curvature(k);
            (bk, bk * self.spreading_delta(k))
        };
        let mut prev = f(n);
        for i in (0..n).rev() {
            let cur = f(i);
            c0[i] = c0[i + 1] + 0.5 * h * (cur.0 + prev.0);
            c2[i] = c2[i + 1] + 0.5 * h * (cur.1 + prev.1);
            prev = cur;
        }
        let tail = |k: f64| {
            let x = ((k.ln() - a) / h).clamp(0.0, n as f64);
            let i = (x as usize).min(n - 1);
            let t = x - i as f64;
            (
                c0[i] * (1.0 - t) + c0[i + 1] * t,
                c2[i] * (1.0 - t) + c2[i + 1] * t,
            )
        };
        let m = 4096;
        let dphi = 2.0 * PI / m as f64;
        let (mut up, mut cross) = (0.0, 0.0);
        for j in 0..m {
            let phi = (j as f64 + 0.5) * dphi;
            // The square's boundary along direction φ.
            let kb = k_nyquist / phi.cos().abs().max(phi.sin().abs());
            let (t0, t2) = tail(kb);
            let rel = phi - wind_direction;
            let (s, c) = rel.sin_cos();
            let cos2 = (2.0 * rel).cos();
            up += c * c * (t0 + t2 * cos2) * dphi / (2.0 * PI);
            cross += s * s * (t0 + t2 * cos2) * dphi / (2.0 * PI);
        }
        SlopeVariance {
            upwind: up,
            crosswind: cross,
        }
    }

    /// Total slope variances over all wavenumbers (up to 30 k_m).
    pub fn slope_variance_total(&self) -> SlopeVariance {
        self.slope_variance_outside(1e-4 * self.peak_wavenumber(), 0.0)
    }
}

/// Slope variances (dimensionless) along and across the wind.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SlopeVariance {
    /// Variance of the slope component along the wind.
    pub upwind: f64,
    /// Variance of the slope component across the wind.
    pub crosswind: f64,
}

impl SlopeVariance {
    /// Total slope variance σ² = σ_u² + σ_c² (the mean square slope).
    pub fn total(&self) -> f64 {
        self.upwind + self.crosswind
    }
}

/// Cox & Munk (1954) clean-surface slope variances for the wind speed `u12_5` (m s⁻¹) at 12.5 m:
/// σ_u² = 3.16e-3 U, σ_c² = 0.003 + 1.92e-3 U (their eqs. for the clean surface; σ² = 0.003 +
/// 5.12e-3 U ± 0.004).
pub fn cox_munk(u12_5: f64) -> SlopeVariance {
    SlopeVariance {
        upwind: 3.16e-3 * u12_5,
        crosswind: 0.003 + 1.92e-3 * u12_5,
    }
}

/// Wind speed at 12.5 m (Cox & Munk's anemometer, 41 ft) from the 10 m speed for a log profile
/// with the roughness length of E97 eq. 66 for a fully developed sea.
pub fn u12_5(u10: f64) -> f64 {
    let z0 = 3.7e-5 * u10 * u10 / G * 0.84f64.powf(0.9);
    u10 * (12.5 / z0).ln() / (10.0 / z0).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_speed_minimum_is_c_m_near_k_m() {
        let (kmin, cmin) = (100..1000)
            .map(|i| i as f64)
            .map(|k| (k, Elfouhaily::phase_speed(k)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            (kmin - K_M).abs() < 2.0 && (cmin - C_M).abs() < 0.005,
            "{kmin} {cmin}"
        );
    }

    #[test]
    fn e97_total_slope_variance_is_close_to_cox_munk() {
        // E97 Fig. 10: the unified spectrum's mss follows Cox & Munk's clean surface.
        for &u in &[5.0, 10.0, 15.0] {
            let e = Elfouhaily::fully_developed(u);
            let s = e.slope_variance_total();
            let cm = cox_munk(u12_5(u));
            assert!(
                (s.total() / cm.total() - 1.0).abs() < 0.2,
                "U {u}: {s:?} vs {cm:?}"
            );
            assert!(s.upwind > s.crosswind);
        }
    }

    #[test]
    fn fully_developed_hs_is_pierson_moskowitz_like() {
        let e = Elfouhaily::fully_developed(10.0);
        let (a, b, n) = ((1e-3f64).ln(), (1e4f64).ln(), 20_000);
        let h = (b - a) / n as f64;
        let m0: f64 = (0..n)
            .map(|i| {
                let k = (a + (i as f64 + 0.5) * h).exp();
                e.omnidirectional(k) * k * h
            })
            .sum();
        let hs = 4.0 * m0.sqrt();
        assert!(
            (hs / (0.21 * (1.026f64 * 10.0).powi(2) / G) - 1.0).abs() < 0.2,
            "Hs {hs}"
        );
    }
}
