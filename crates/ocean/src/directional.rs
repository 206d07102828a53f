//! The directional wavenumber spectrum F(k_x, k_z) from S(ω) D(ω, θ).

use crate::dispersion::{group_velocity, omega};
use crate::spectrum::Spectrum;
use crate::spreading::Spreading;

/// A directional sea: frequency spectrum, spreading, wind direction and depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalSpectrum {
    /// The frequency spectrum S(ω).
    pub spectrum: Spectrum,
    /// The spreading D(ω, θ).
    pub spreading: Spreading,
    /// Direction the wind blows toward (and the waves travel), rad from +x toward +z.
    pub wind_direction: f64,
    /// Water depth in m used by the dispersion relation (`f64::INFINITY`: deep).
    pub depth: f64,
}

impl DirectionalSpectrum {
    /// A sea with the depth of the spectrum (TMA's, else deep water).
    pub fn new(spectrum: Spectrum, spreading: Spreading, wind_direction: f64) -> Self {
        Self {
            spectrum,
            spreading,
            wind_direction,
            depth: spectrum.depth(),
        }
    }

    /// Angular frequency in rad s⁻¹ of wavenumber `k` (rad m⁻¹): ω² = g k tanh(k h).
    pub fn omega(&self, k: f64) -> f64 {
        omega(k, self.depth)
    }

    /// F(k, θ) in m⁴ for wavenumber magnitude `k` and direction `theta` (rad, from +x toward
    /// +z): F(k, θ) k dk dθ = S(ω) D(ω, θ) dω dθ, so F = S(ω) D(ω, θ) (dω/dk) / k.
    pub fn f_polar(&self, k: f64, theta: f64) -> f64 {
        if k <= 0.0 {
            return 0.0;
        }
        let w = self.omega(k);
        let wp = self.spectrum.peak_omega();
        let d = self.spreading.d(
            w,
            theta - self.wind_direction,
            wp,
            self.spectrum.wind_speed(),
        );
        self.spectrum.s(w) * d * group_velocity(k, self.depth) / k
    }

    /// F(k_x, k_z) in m⁴, with ∫∫ F dk_x dk_z = m₀.
    pub fn f_k(&self, kx: f64, kz: f64) -> f64 {
        self.f_polar(kx.hypot(kz), kz.atan2(kx))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Jonswap;
    use std::f64::consts::PI;

    #[test]
    fn wavenumber_spectrum_integrates_to_m0() {
        // The Jacobian dω/dk / k: ∫∫ F k dk dθ = ∫ S dω, also in finite depth.
        let j = Jonswap::new(10.0, 1e5);
        for (s, sp) in [
            (
                Spectrum::PiersonMoskowitz { wind_speed: 10.0 },
                Spreading::Mitsuyasu,
            ),
            (
                Spectrum::Tma {
                    jonswap: j,
                    depth: 8.0,
                },
                Spreading::DonelanBanner,
            ),
            (Spectrum::Jonswap(j), Spreading::Hasselmann),
        ] {
            let ds = DirectionalSpectrum::new(s, sp, 0.5);
            let kp = crate::dispersion::wavenumber(s.peak_omega(), ds.depth);
            let (a, b, n, m) = ((kp / 30.0).ln(), (kp * 1.6e5).ln(), 4000, 720);
            let (h, dt) = ((b - a) / n as f64, 2.0 * PI / m as f64);
            let mut total = 0.0;
            for i in 0..n {
                let k = (a + (i as f64 + 0.5) * h).exp();
                for jj in 0..m {
                    total += ds.f_polar(k, (jj as f64 + 0.5) * dt) * k * k * h * dt;
                }
            }
            assert!(
                (total / s.m0() - 1.0).abs() < 5e-3,
                "{s:?}: {total} vs {}",
                s.m0()
            );
        }
    }
}
