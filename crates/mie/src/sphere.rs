//! One sphere in a possibly absorbing host: the Lorenz-Mie coefficients aₙ, bₙ and the
//! quantities that follow from them (lecture slides 13–14; Frisvad, Christensen & Jensen 2007).

use crate::bessel::{log_derivative_down, n_terms};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// A homogeneous sphere in a homogeneous host, lit by a plane wave.
///
/// Indices follow Bohren & Huffman: n + i k with k ≥ 0 for absorption. `radius` and
/// `wavelength` (in vacuum) share one length unit, any unit; cross sections come out in that
/// unit squared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Sphere radius (length unit).
    pub radius: f64,
    /// Vacuum wavelength (same length unit as `radius`).
    pub wavelength: f64,
    /// Complex refractive index of the particle, n + i k.
    pub n_particle: C64,
    /// Complex refractive index of the host medium, n + i k (k > 0: absorbing host).
    pub n_host: C64,
}

impl Sphere {
    /// A sphere of relative index `m` and (real) size parameter `x` in a clear host of index 1:
    /// wavelength 2π and radius x, so that cross sections equal π x² times the efficiencies.
    pub fn from_size_parameter(m: C64, x: f64) -> Self {
        Sphere {
            radius: x,
            wavelength: 2.0 * PI,
            n_particle: m,
            n_host: C64::new(1.0, 0.0),
        }
    }

    /// Size parameter in the host, x = 2π r n_med / λ (complex when the host absorbs).
    pub fn size_parameter(&self) -> C64 {
        2.0 * PI * self.radius / self.wavelength * self.n_host
    }

    /// Relative refractive index m = n_particle / n_host.
    pub fn relative_index(&self) -> C64 {
        self.n_particle / self.n_host
    }

    /// Wavenumber in the host, k = 2π n_med / λ (inverse length unit).
    pub fn host_wavenumber(&self) -> C64 {
        2.0 * PI / self.wavelength * self.n_host
    }
}

/// Cross sections and efficiencies of one sphere.
///
/// In an absorbing host these are Frisvad et al. 2007's apparent cross sections (scattering
/// attenuated over the particle by e^{-α}/γ); `c_abs = c_ext − c_sca` may then be negative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossSections {
    /// Extinction cross section Ct (length unit²).
    pub c_ext: f64,
    /// Scattering cross section Cs (length unit²).
    pub c_sca: f64,
    /// Absorption cross section Ca = Ct − Cs (length unit²).
    pub c_abs: f64,
    /// Extinction efficiency Ct / (π r²).
    pub q_ext: f64,
    /// Scattering efficiency Cs / (π r²).
    pub q_sca: f64,
    /// Absorption efficiency Ca / (π r²).
    pub q_abs: f64,
    /// Radar backscattering efficiency |Σ(2n+1)(−1)ⁿ(aₙ−bₙ)|² / |x|² (BH eq. 4.82).
    pub q_back: f64,
    /// Asymmetry parameter g = ⟨cos θ⟩ of the phase function (dimensionless).
    pub g: f64,
}

/// The Lorenz-Mie coefficients of one sphere, with the buffers to compute them.
///
/// Reuse one `Series` for many spheres: after the first few calls `compute` does not
/// allocate. `ca[n-1] = wₙ(aₙ + bₙ)` and `cb[n-1] = wₙ(aₙ − bₙ)`, wₙ = (2n+1)/(n(n+1)), are
/// the weights of the sums S₁ ± S₂ (BH eq. 4.74).
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// aₙ for n = 1..=N, stored at index n − 1.
    pub a: Vec<C64>,
    /// bₙ for n = 1..=N, stored at index n − 1.
    pub b: Vec<C64>,
    pub(crate) ca: Vec<C64>,
    pub(crate) cb: Vec<C64>,
    d_y: Vec<C64>,
    d_x: Vec<C64>,
    /// Σ(2n+1)(Re aₙ − |aₙ|² + Re bₙ − |bₙ|²) computed without cancellation (clear host only).
    abs_sum: Option<f64>,
    sphere: Option<Sphere>,
}

impl Series {
    /// An empty series; call [`Series::compute`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Coefficients of `sphere`, computed in place.
    pub fn of(sphere: &Sphere) -> Self {
        let mut s = Self::new();
        s.compute(sphere);
        s
    }

    /// The sphere these coefficients belong to.
    pub fn sphere(&self) -> &Sphere {
        self.sphere.as_ref().expect("Series::compute not called")
    }

    /// Number of terms N.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Whether no coefficients have been computed.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// Computes aₙ, bₙ for `sphere`.
    ///
    /// Dₙ(mx) and Dₙ(x) by downward recurrence from Lentz's continued fraction; ψₙ(x) upward
    /// by ψₙ = ψₙ₋₁ / (Dₙ(x) + n/x), which is stable for every n, and ξₙ(x) by the upward
    /// recurrence of its dominant solution.
    pub fn compute(&mut self, sphere: &Sphere) {
        let x = sphere.size_parameter();
        let m = sphere.relative_index();
        let y = m * x;
        let n = n_terms(x.norm());
        for v in [&mut self.a, &mut self.b, &mut self.ca, &mut self.cb] {
            v.resize(n, C64::new(0.0, 0.0));
        }
        self.d_y.resize(n + 1, C64::new(0.0, 0.0));
        self.d_x.resize(n + 1, C64::new(0.0, 0.0));
        log_derivative_down(y, n, &mut self.d_y);
        log_derivative_down(x, n, &mut self.d_x);

        let inv_x = 1.0 / x;
        let inv_m = 1.0 / m;
        let i = C64::new(0.0, 1.0);
        let eix = (i * x).exp();
        // ψ₀ = sin x, ξ₋₁ = e^{ix}, ξ₀ = −i e^{ix} (BH §4.8, BHMIE's starting values).
        let clear = x.im == 0.0;
        let zero = C64::new(0.0, 0.0);
        let mut abs_sum = 0.0;
        let mut psi = x.sin();
        let mut xi_prev = eix;
        let mut xi = -i * eix;
        for k in 1..=n {
            let nk = k as f64;
            let nx = nk * inv_x;
            // ψₖ = ψₖ₋₁ / (Dₖ(x) + k/x), from ψₖ' = ψₖ₋₁ − k ψₖ / x (BH eq. 4.89).
            psi /= self.d_x[k] + nx;
            // ξₖ = (2k−1)/x ξₖ₋₁ − ξₖ₋₂ (BH eq. 4.88 recurrence).
            let xi_next = (2.0 * nk - 1.0) * inv_x * xi - xi_prev;
            xi_prev = xi;
            xi = xi_next;
            let da = self.d_y[k] * inv_m;
            let db = self.d_y[k] * m;
            // BH eq. 4.88 with Dₙ(mx); the numerator uses ψₙ₋₁ = (Dₙ(x) + n/x) ψₙ exactly.
            let pa = psi * (da - self.d_x[k]);
            let pb = psi * (db - self.d_x[k]);
            let (a, b) = if clear {
                // Real x: ξ = ψ − iχ, so aₙ = P/(P − iQ) with Q = (Dₙ/m + n/x)χₙ − χₙ₋₁, and
                // Re(aₙ) − |aₙ|² = Im(Q/P)|aₙ|² exactly: absorption without cancellation.
                let (chi, chi_prev) = (-xi.im, -xi_prev.im);
                let qa = (da + nx) * chi - chi_prev;
                let qb = (db + nx) * chi - chi_prev;
                let a = if pa == zero { zero } else { pa / (pa - i * qa) };
                let b = if pb == zero { zero } else { pb / (pb - i * qb) };
                let ua = if pa == zero { 0.0 } else { (qa / pa).im };
                let ub = if pb == zero { 0.0 } else { (qb / pb).im };
                abs_sum += (2.0 * nk + 1.0) * (ua * a.norm_sqr() + ub * b.norm_sqr());
                (a, b)
            } else {
                (
                    pa / ((da + nx) * xi - xi_prev),
                    pb / ((db + nx) * xi - xi_prev),
                )
            };
            let w = (2.0 * nk + 1.0) / (nk * (nk + 1.0));
            self.a[k - 1] = a;
            self.b[k - 1] = b;
            self.ca[k - 1] = w * (a + b);
            self.cb[k - 1] = w * (a - b);
        }
        self.abs_sum = clear.then_some(abs_sum);
        self.sphere = Some(*sphere);
    }

    /// Σ (2n+1)(|aₙ|² + |bₙ|²), the scattering sum of slide 14 (dimensionless).
    pub fn scattering_sum(&self) -> f64 {
        let mut s = 0.0;
        for (k, (a, b)) in self.a.iter().zip(&self.b).enumerate() {
            s += (2 * k + 3) as f64 * (a.norm_sqr() + b.norm_sqr());
        }
        s
    }

    /// Attenuation e^{-α}/γ of the scattered power by an absorbing host over the particle,
    /// α = 4π r Im(n_med)/λ, γ = 2(1 + (α−1)e^α)/α² (Frisvad et al. 2007, eq. for Cs; Mundy
    /// et al. 1974). Equals 1 in a clear host.
    pub fn host_attenuation(&self) -> f64 {
        let s = self.sphere();
        let alpha = 4.0 * PI * s.radius * s.n_host.im / s.wavelength;
        if alpha.abs() < 1e-5 {
            // Series of e^{-α}/γ: γ = 1 + 2α/3 + α²/4 + …, e^{-α}/γ ≈ 1 − 5α/3 + …
            return (-alpha).exp() / (1.0 + 2.0 * alpha / 3.0 + alpha * alpha / 4.0);
        }
        let gamma = 2.0 * (1.0 + (alpha - 1.0) * alpha.exp()) / (alpha * alpha);
        (-alpha).exp() / gamma
    }

    /// Cross sections, efficiencies, backscattering efficiency and asymmetry parameter.
    pub fn cross_sections(&self) -> CrossSections {
        let s = self.sphere();
        let lam2 = s.wavelength * s.wavelength;
        let nmed2 = s.n_host * s.n_host;
        let mut ext = C64::new(0.0, 0.0);
        let mut back = C64::new(0.0, 0.0);
        let mut g1 = 0.0;
        let mut g2 = 0.0;
        let n = self.len();
        for k in 0..n {
            let nn = (k + 1) as f64;
            let (a, b) = (self.a[k], self.b[k]);
            ext += (2.0 * nn + 1.0) * (a + b);
            let sign = if k % 2 == 0 { -1.0 } else { 1.0 }; // (−1)ⁿ
            back += (2.0 * nn + 1.0) * sign * (a - b);
            // BH eq. 4.62: g Qsca x²/4 = Σ n(n+2)/(n+1) Re(aₙa*ₙ₊₁ + bₙb*ₙ₊₁) + Σ (2n+1)/(n(n+1)) Re(aₙb*ₙ).
            if k + 1 < n {
                let (a1, b1) = (self.a[k + 1], self.b[k + 1]);
                g1 += nn * (nn + 2.0) / (nn + 1.0) * (a * a1.conj() + b * b1.conj()).re;
            }
            g2 += (2.0 * nn + 1.0) / (nn * (nn + 1.0)) * (a * b.conj()).re;
        }
        let ssum = self.scattering_sum();
        // Frisvad et al. 2007: Ct = λ²/(2π) Re Σ (2n+1)(aₙ+bₙ)/n_med².
        let c_ext = lam2 / (2.0 * PI) * (ext / nmed2).re;
        // Frisvad et al. 2007: Cs = λ² e^{-α} / (2π γ |n_med|²) Σ (2n+1)(|aₙ|²+|bₙ|²).
        let c_sca = lam2 / (2.0 * PI * nmed2.norm()) * ssum * self.host_attenuation();
        let (c_ext, c_abs) = match self.abs_sum {
            // Clear host: Ca from the cancellation-free sum, Ct = Cs + Ca (BH eqs. 4.61, 4.62).
            Some(a) => {
                let c_abs = lam2 / (2.0 * PI * nmed2.re) * a;
                (c_sca + c_abs, c_abs)
            }
            None => (c_ext, c_ext - c_sca),
        };
        let geo = PI * s.radius * s.radius;
        let x2 = s.size_parameter().norm_sqr();
        let g = if ssum > 0.0 {
            2.0 * (g1 + g2) / ssum
        } else {
            0.0
        };
        CrossSections {
            c_ext,
            c_sca,
            c_abs,
            q_ext: c_ext / geo,
            q_sca: c_sca / geo,
            q_abs: c_abs / geo,
            q_back: back.norm_sqr() / x2,
            g,
        }
    }
}

/// Cross sections of one sphere (allocates a [`Series`]; reuse one for many spheres).
pub fn cross_sections(sphere: &Sphere) -> CrossSections {
    Series::of(sphere).cross_sections()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn rayleigh_limit() {
        // BH eq. 5.8: Qsca → (8/3) x⁴ |(m²−1)/(m²+2)|², Qabs → 4x Im((m²−1)/(m²+2)).
        for &m in &[c(1.33, 0.0), c(1.5, 0.1), c(3.0, 4.0), c(1.01, 0.0)] {
            for &x in &[1e-6, 1e-4, 1e-3] {
                let q = cross_sections(&Sphere::from_size_parameter(m, x));
                let pol = (m * m - 1.0) / (m * m + 2.0);
                let qs = 8.0 / 3.0 * x.powi(4) * pol.norm_sqr();
                assert!(
                    (q.q_sca / qs - 1.0).abs() < 1e-4,
                    "m={m} x={x} {} {}",
                    q.q_sca,
                    qs
                );
                if m.im > 0.0 {
                    let qa = 4.0 * x * pol.im;
                    assert!((q.q_abs / qa - 1.0).abs() < 1e-3, "m={m} x={x}");
                }
                assert!(q.g.abs() < 1e-3);
            }
        }
    }

    #[test]
    fn extinction_paradox_large_x() {
        // Qext → 2 as x → ∞ (van de Hulst 1957, §8.22).
        for &m in &[c(1.33, 0.0), c(1.5, 1e-3), c(2.0, 1.0), c(10.0, 10.0)] {
            let q = cross_sections(&Sphere::from_size_parameter(m, 1e5));
            assert!((q.q_ext - 2.0).abs() < 5e-3, "m={m}: {}", q.q_ext);
            assert!(q.q_ext.is_finite() && q.g.is_finite());
        }
    }

    #[test]
    fn soft_particles_m_near_one() {
        // Anomalous diffraction (van de Hulst 1957, eq. 11.22): Qext = 2 − 4 sin ρ/ρ + 4(1−cos ρ)/ρ².
        for &x in &[100.0, 1000.0] {
            let m = 1.01;
            let q = cross_sections(&Sphere::from_size_parameter(c(m, 0.0), x));
            let rho = 2.0 * x * (m - 1.0);
            let adt = 2.0 - 4.0 * rho.sin() / rho + 4.0 * (1.0 - rho.cos()) / (rho * rho);
            assert!(
                (q.q_ext - adt).abs() < 0.05 * adt,
                "x={x}: {} vs {adt}",
                q.q_ext
            );
            assert!(q.q_abs.abs() < 1e-9);
        }
        let q = cross_sections(&Sphere::from_size_parameter(c(1.0 + 1e-9, 0.0), 10.0));
        assert!(q.q_sca >= 0.0 && q.q_sca < 1e-14 && q.q_ext.abs() < 1e-12);
    }

    #[test]
    fn absorbing_host_tends_to_classical() {
        // Frisvad et al. 2007 reduce to the classical result as Im(n_med) → 0.
        let base = Sphere {
            radius: 0.5,
            wavelength: 0.5,
            n_particle: c(1.55, 1e-3),
            n_host: c(1.33, 0.0),
        };
        let q0 = cross_sections(&base);
        let mut last = f64::INFINITY;
        for &k in &[1e-3, 1e-5, 1e-7, 1e-9] {
            let q = cross_sections(&Sphere {
                n_host: c(1.33, k),
                ..base
            });
            let err = (q.q_sca - q0.q_sca).abs() + (q.q_ext - q0.q_ext).abs() + (q.g - q0.g).abs();
            assert!(err < last);
            last = err;
        }
        assert!(last < 1e-6, "{last}");
        // A clear host of index n is the same as a vacuum host with m = n_p/n and λ/n.
        let q1 = cross_sections(&Sphere::from_size_parameter(
            c(1.55 / 1.33, 1e-3 / 1.33),
            base.size_parameter().re,
        ));
        assert!((q1.q_ext - q0.q_ext).abs() < 1e-12 && (q1.g - q0.g).abs() < 1e-12);
    }
}
