//! One-dimensional frequency spectra S(ω) of wind seas, in m² s (variance per rad s⁻¹), so that
//! m₀ = ∫ S(ω) dω is the variance of the surface elevation and Hs = 4 √m₀.

use crate::dispersion::{group_velocity, wavenumber, G};
use crate::elfouhaily::Elfouhaily;

/// Phillips' (1958) equilibrium-range constant as used by Pierson & Moskowitz (1964).
pub const PHILLIPS_ALPHA: f64 = 8.1e-3;

/// Wind speed at 19.5 m from the wind speed at 10 m for a neutral log profile (Stewart 2008,
/// §16.3: U₁₉.₅ ≈ 1.026 U₁₀).
pub fn u19_5(u10: f64) -> f64 {
    1.026 * u10
}

/// A fetch-limited JONSWAP sea (Hasselmann et al. 1973).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jonswap {
    /// Wind speed at 10 m, m s⁻¹.
    pub wind_speed: f64,
    /// Fetch, m.
    pub fetch: f64,
    /// Peak enhancement γ (3.3 in the mean JONSWAP spectrum).
    pub gamma: f64,
    /// Peak width σ below the peak (0.07).
    pub sigma_a: f64,
    /// Peak width σ above the peak (0.09).
    pub sigma_b: f64,
}

impl Jonswap {
    /// The mean JONSWAP spectrum: γ = 3.3, σ = 0.07 / 0.09.
    pub fn new(wind_speed: f64, fetch: f64) -> Self {
        Self {
            wind_speed,
            fetch,
            gamma: 3.3,
            sigma_a: 0.07,
            sigma_b: 0.09,
        }
    }

    /// Dimensionless fetch χ = g F / U₁₀².
    pub fn dimensionless_fetch(&self) -> f64 {
        G * self.fetch / (self.wind_speed * self.wind_speed)
    }

    /// Phillips parameter α = 0.076 χ^-0.22 (Hasselmann et al. 1973, eq. 2.10).
    pub fn alpha(&self) -> f64 {
        0.076 * self.dimensionless_fetch().powf(-0.22)
    }

    /// Peak angular frequency ωp = 22 (g² / (U₁₀ F))^(1/3) in rad s⁻¹ (Hasselmann et al. 1973,
    /// eq. 2.9: ν = 3.5 χ^(-1/3)).
    pub fn peak_omega(&self) -> f64 {
        22.0 * (G * G / (self.wind_speed * self.fetch)).cbrt()
    }

    /// S(ω) = α g² ω⁻⁵ exp(-5/4 (ωp/ω)⁴) γ^r, r = exp(-(ω-ωp)² / (2σ²ωp²)), in m² s.
    pub fn s(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = self.peak_omega();
        let sigma = if omega <= wp {
            self.sigma_a
        } else {
            self.sigma_b
        };
        let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
        self.alpha() * G * G / omega.powi(5)
            * (-1.25 * (wp / omega).powi(4)).exp()
            * self.gamma.powf(r)
    }
}

/// Kitaigorodskii, Krasitskii & Zaslavskii (1975) depth factor of the TMA spectrum (Bouws et al.
/// 1985): Φ(ω, h) = tanh²(kh) / (1 + 2kh / sinh 2kh), k from ω² = g k tanh kh.
pub fn tma_depth_factor(omega: f64, depth: f64) -> f64 {
    let kh = wavenumber(omega, depth) * depth;
    if kh > 20.0 {
        return 1.0;
    }
    kh.tanh().powi(2) / (1.0 + 2.0 * kh / (2.0 * kh).sinh())
}

/// A frequency spectrum of the surface elevation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// Phillips (1958) saturation range with the low-frequency cut-off of Tessendorf (2001):
    /// S = α g² ω⁻⁵ exp(-(g / (U₁₀ ω))⁴); with cos²-like spreading this is Tessendorf's
    /// P(k) = A exp(-1/(kL)²) / k⁴, L = U²/g.
    Phillips { wind_speed: f64, alpha: f64 },
    /// Fully developed sea (Pierson & Moskowitz 1964): S = α g² ω⁻⁵ exp(-0.74 (g / (U₁₉.₅ ω))⁴).
    PiersonMoskowitz { wind_speed: f64 },
    /// Fetch-limited JONSWAP sea.
    Jonswap(Jonswap),
    /// JONSWAP in finite depth `depth` (m): S_TMA = S_J Φ(ω, h) (Bouws et al. 1985).
    Tma { jonswap: Jonswap, depth: f64 },
    /// The unified gravity–capillary spectrum of Elfouhaily et al. (1997), deep water,
    /// expressed in frequency: S(ω) = ψ(k) / (dω/dk).
    Elfouhaily(Elfouhaily),
}

impl Spectrum {
    /// Wind speed at 10 m, m s⁻¹.
    pub fn wind_speed(&self) -> f64 {
        match self {
            Spectrum::Phillips { wind_speed, .. } | Spectrum::PiersonMoskowitz { wind_speed } => {
                *wind_speed
            }
            Spectrum::Jonswap(j) | Spectrum::Tma { jonswap: j, .. } => j.wind_speed,
            Spectrum::Elfouhaily(e) => e.wind_speed,
        }
    }

    /// Water depth in m this spectrum is defined for (infinite unless TMA).
    pub fn depth(&self) -> f64 {
        match self {
            Spectrum::Tma { depth, .. } => *depth,
            _ => f64::INFINITY,
        }
    }

    /// S(ω) in m² s.
    pub fn s(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        match self {
            Spectrum::Phillips { wind_speed, alpha } => {
                let w0 = G / wind_speed;
                alpha * G * G / omega.powi(5) * (-(w0 / omega).powi(4)).exp()
            }
            Spectrum::PiersonMoskowitz { wind_speed } => {
                let w0 = G / u19_5(*wind_speed);
                PHILLIPS_ALPHA * G * G / omega.powi(5) * (-0.74 * (w0 / omega).powi(4)).exp()
            }
            Spectrum::Jonswap(j) => j.s(omega),
            Spectrum::Tma { jonswap, depth } => jonswap.s(omega) * tma_depth_factor(omega, *depth),
            Spectrum::Elfouhaily(e) => {
                let k = wavenumber(omega, f64::INFINITY);
                e.omnidirectional(k) / group_velocity(k, f64::INFINITY)
            }
        }
    }

    /// Peak angular frequency ωp in rad s⁻¹ (for TMA the deep-water JONSWAP peak).
    pub fn peak_omega(&self) -> f64 {
        match self {
            // dS/dω = 0: ωp = (4/5)^(1/4) g / U.
            Spectrum::Phillips { wind_speed, .. } => 0.8f64.powf(0.25) * G / wind_speed,
            // ωp = (4 · 0.74 / 5)^(1/4) g / U₁₉.₅ = 0.877 g / U₁₉.₅ (Pierson & Moskowitz 1964).
            Spectrum::PiersonMoskowitz { wind_speed } => {
                (4.0 * 0.74 / 5.0f64).powf(0.25) * G / u19_5(*wind_speed)
            }
            Spectrum::Jonswap(j) | Spectrum::Tma { jonswap: j, .. } => j.peak_omega(),
            Spectrum::Elfouhaily(e) => (G * e.peak_wavenumber()).sqrt(),
        }
    }

    /// Inverse wave age Ω = U₁₀ ωp / g, at least 0.84 (fully developed).
    pub fn inverse_wave_age(&self) -> f64 {
        (self.wind_speed() * self.peak_omega() / G).clamp(0.84, 5.0)
    }

    /// m₀ = ∫ S(ω) dω in m², by the trapezoidal rule in ln ω from ωp/20 to 400 ωp.
    pub fn m0(&self) -> f64 {
        let wp = self.peak_omega();
        let (a, b, n) = ((wp / 20.0).ln(), (wp * 400.0).ln(), 8000);
        let h = (b - a) / n as f64;
        let f = |i: usize| {
            let w = (a + h * i as f64).exp();
            self.s(w) * w
        };
        h * ((1..n).map(f).sum::<f64>() + 0.5 * (f(0) + f(n)))
    }

    /// Significant wave height Hs = 4 √m₀ in m.
    pub fn significant_wave_height(&self) -> f64 {
        4.0 * self.m0().sqrt()
    }
}

/// The sea-state choices of the CLI and the scene format, by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeaState<'a> {
    /// Spectrum name: `pierson-moskowitz` (`pm`), `jonswap`, `tma`, `phillips`, `elfouhaily`.
    pub spectrum: &'a str,
    /// Wind speed at 10 m, m/s.
    pub wind_speed: f64,
    /// Fetch, m (JONSWAP and TMA default to 100 km; Elfouhaily fully developed without it).
    pub fetch: Option<f64>,
    /// Water depth, m (makes JONSWAP into TMA; TMA needs it).
    pub depth: Option<f64>,
    /// JONSWAP peak enhancement γ.
    pub gamma: f64,
}

impl Spectrum {
    /// The spectrum a [`SeaState`] names, or a message saying what is wrong.
    pub fn from_sea_state(s: &SeaState) -> Result<Spectrum, String> {
        let u = s.wind_speed;
        if !(u > 0.0 && u.is_finite()) {
            return Err(format!("wind speed {u} m/s must be positive"));
        }
        if let Some(f) = s.fetch {
            if !(f > 0.0 && f.is_finite()) {
                return Err(format!("fetch {f} m must be positive"));
            }
        }
        if let Some(d) = s.depth {
            if !(d > 0.0 && d.is_finite()) {
                return Err(format!("depth {d} m must be positive"));
            }
        }
        let jonswap = || Jonswap {
            gamma: s.gamma,
            ..Jonswap::new(u, s.fetch.unwrap_or(1e5))
        };
        Ok(match s.spectrum.to_ascii_lowercase().as_str() {
            "pierson-moskowitz" | "pm" => Spectrum::PiersonMoskowitz { wind_speed: u },
            "phillips" => Spectrum::Phillips { wind_speed: u, alpha: PHILLIPS_ALPHA },
            "jonswap" | "tma" => match (s.depth, s.spectrum.eq_ignore_ascii_case("tma")) {
                (Some(depth), _) => Spectrum::Tma { jonswap: jonswap(), depth },
                (None, true) => return Err("the tma spectrum needs a depth".into()),
                (None, false) => Spectrum::Jonswap(jonswap()),
            },
            "elfouhaily" => Spectrum::Elfouhaily(match s.fetch {
                Some(f) => crate::Elfouhaily::with_fetch(u, f),
                None => crate::Elfouhaily::fully_developed(u),
            }),
            other => {
                return Err(format!(
                    "unknown spectrum \"{other}\" (pierson-moskowitz, jonswap, tma, phillips, elfouhaily)"
                ))
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argmax_omega(s: &Spectrum) -> f64 {
        let wp = s.peak_omega();
        (0..20000)
            .map(|i| wp * (0.5 + i as f64 * 1e-4))
            .max_by(|a, b| s.s(*a).total_cmp(&s.s(*b)))
            .unwrap()
    }

    #[test]
    fn pierson_moskowitz_hs_and_peak() {
        // Pierson & Moskowitz (1964) as in Stewart (2008) §16.3: H₁/₃ = 0.21 U₁₉.₅² / g,
        // ωp = 0.877 g / U₁₉.₅.
        for &u in &[5.0, 10.0, 20.0] {
            let s = Spectrum::PiersonMoskowitz { wind_speed: u };
            let hs = 0.21 * u19_5(u).powi(2) / G;
            assert!(
                (s.significant_wave_height() / hs - 1.0).abs() < 0.01,
                "U {u}"
            );
            let wp = 0.877 * G / u19_5(u);
            assert!((argmax_omega(&s) / wp - 1.0).abs() < 1e-3);
            assert!((s.peak_omega() / wp - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn jonswap_peak_and_fetch_limited_growth() {
        // Hasselmann et al. (1973), eq. 2.9 and Fig. 6: ν = fp U / g = 3.5 χ^-0.33 and
        // ε = g² m₀ / U⁴ = 1.6e-7 χ over 10² < χ < 10⁴ (fetch-limited growth). Their fits of α
        // and ν give ε ∝ χ^1.11, so the mean spectrum drifts from 1.04 (χ = 10²) to 1.75 × the ε fit (χ = 10⁴).
        for &fetch in &[1e3, 1e4, 1e5] {
            let j = Jonswap::new(10.0, fetch);
            let s = Spectrum::Jonswap(j);
            assert!((argmax_omega(&s) / j.peak_omega() - 1.0).abs() < 2e-3);
            let chi = j.dimensionless_fetch();
            let nu = j.peak_omega() / std::f64::consts::TAU * 10.0 / G;
            assert!((nu / (3.5 * chi.powf(-0.33)) - 1.0).abs() < 0.05, "ν {nu}");
            let eps = G * G * s.m0() / 10f64.powi(4);
            let r = eps / (1.6e-7 * chi);
            assert!(r > 0.9 && r < 1.8, "fetch {fetch}: ε / 1.6e-7 χ = {r}");
        }
        // Growth: energy grows with fetch, peak frequency falls.
        let m = |f| Spectrum::Jonswap(Jonswap::new(10.0, f)).m0();
        assert!(m(1e3) < m(1e4) && m(1e4) < m(1e5));
        let slope = (m(1e5) / m(1e3)).log10() / 2.0;
        assert!((slope - 1.11).abs() < 0.05, "d ln ε / d ln χ = {slope}");
    }

    #[test]
    fn tma_depth_factor_limits() {
        // Deep water → 1; shallow water → ω_h² / 2 with ω_h = ω √(h/g) (Thompson & Vincent 1983).
        assert!((tma_depth_factor(1.0, 1000.0) - 1.0).abs() < 1e-12);
        let (w, h) = (0.2, 0.5);
        let wh2 = w * w * h / G;
        assert!((tma_depth_factor(w, h) / (0.5 * wh2) - 1.0).abs() < 0.01);
        let j = Jonswap::new(10.0, 1e5);
        let tma = Spectrum::Tma {
            jonswap: j,
            depth: 10.0,
        };
        assert!(tma.m0() < Spectrum::Jonswap(j).m0());
    }
}
