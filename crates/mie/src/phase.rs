//! Phase functions tabulated on a non-uniform cos θ grid that resolves forward peaks, with the
//! CDF a renderer samples from. Plain data: the renderer's per-wavelength tabulated phase
//! function consumes [`TabulatedPhase`] as it is.

use crate::amplitude::AngleSet;
use crate::sphere::Series;
use std::f64::consts::PI;

/// A phase function p(cos θ) per steradian, linear in cos θ between the nodes.
///
/// `cos_theta` ascends from −1 to 1; `values` are normalised so that the piecewise-linear
/// interpolant integrates to 1 over the sphere (2π ∫ p dμ = 1); `cdf[i]` = 2π ∫₋₁^{μᵢ} p dμ of
/// that interpolant, from 0 to 1. Sampling with [`TabulatedPhase::sample`] is exact for it.
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedPhase {
    /// Nodes cos θ, ascending from −1 to 1.
    pub cos_theta: Vec<f64>,
    /// p(cos θ) at the nodes (sr⁻¹).
    pub values: Vec<f64>,
    /// Cumulative probability 2π ∫₋₁^{cos θ} p dμ at the nodes (dimensionless, 0 … 1).
    pub cdf: Vec<f64>,
}

/// A cos θ grid of `n` ≥ 2 nodes (ascending), dense near θ = 0.
///
/// Nodes are uniform in w(θ) = ln(1 + θ/θ₀) + βθ with β = ln(1 + π/θ₀)/π: about half of them
/// log-spaced in θ down to the peak width θ₀ (radians), the rest spread evenly to θ = π. For a
/// sphere of size parameter x the forward lobe has width ~ 1/x, so θ₀ ≈ 0.5/x resolves it.
pub fn forward_peaked_grid(n: usize, theta0: f64) -> Vec<f64> {
    assert!(n >= 2, "a phase table needs at least two nodes");
    let theta0 = theta0.clamp(1e-7, 1.0);
    let beta = (1.0 + PI / theta0).ln() / PI;
    let w = |t: f64| (1.0 + t / theta0).ln() + beta * t;
    let dw = |t: f64| 1.0 / (theta0 + t) + beta;
    let w_max = w(PI);
    let mut mu = Vec::with_capacity(n);
    let mut t: f64 = 0.0;
    for i in (0..n).rev() {
        let target = w_max * i as f64 / (n - 1) as f64;
        // Newton from the previous node: w is increasing and concave.
        t = if i == n - 1 { PI } else { t };
        for _ in 0..50 {
            let step = (w(t) - target) / dw(t);
            t = (t - step).clamp(0.0, PI);
            if step.abs() < 1e-15 * (1.0 + t) {
                break;
            }
        }
        let t = if i == 0 { 0.0 } else { t };
        mu.push(if i == n - 1 { -1.0 } else { t.cos() });
    }
    mu
}

impl TabulatedPhase {
    /// Tabulates from values p at ascending nodes `cos_theta`, renormalising the
    /// piecewise-linear interpolant to 1 (trapezoid rule in μ, exact for it).
    pub fn from_values(cos_theta: Vec<f64>, mut values: Vec<f64>) -> Self {
        assert_eq!(cos_theta.len(), values.len());
        let mut cdf = vec![0.0; cos_theta.len()];
        for i in 1..cos_theta.len() {
            let d = cos_theta[i] - cos_theta[i - 1];
            cdf[i] = cdf[i - 1] + 2.0 * PI * 0.5 * d * (values[i] + values[i - 1]);
        }
        let total = *cdf.last().unwrap_or(&1.0);
        if total > 0.0 {
            cdf.iter_mut().for_each(|c| *c /= total);
            values.iter_mut().for_each(|v| *v /= total);
        }
        if let Some(last) = cdf.last_mut() {
            *last = 1.0;
        }
        TabulatedPhase {
            cos_theta,
            values,
            cdf,
        }
    }

    /// p(cos θ) per steradian, linear between nodes.
    pub fn eval(&self, mu: f64) -> f64 {
        let (i, t) = self.locate(mu);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }

    fn locate(&self, mu: f64) -> (usize, f64) {
        let x = &self.cos_theta;
        let i = x.partition_point(|&c| c <= mu).clamp(1, x.len() - 1) - 1;
        let t = ((mu - x[i]) / (x[i + 1] - x[i])).clamp(0.0, 1.0);
        (i, t)
    }

    /// cos θ distributed by the table, from a uniform `u` in [0, 1) (inverse of the CDF of the
    /// piecewise-linear density: a quadratic in each interval).
    pub fn sample(&self, u: f64) -> f64 {
        let i = self
            .cdf
            .partition_point(|&c| c <= u)
            .clamp(1, self.cdf.len() - 1)
            - 1;
        let (m0, m1) = (self.cos_theta[i], self.cos_theta[i + 1]);
        let (p0, p1) = (self.values[i], self.values[i + 1]);
        let d = m1 - m0;
        // Mass to cover inside the interval, in units of 2π·d: ∫₀ᵗ (p0 + (p1−p0)s) ds.
        let mass = (u - self.cdf[i]) / (2.0 * PI * d);
        let a = 0.5 * (p1 - p0);
        let t = if a.abs() < 1e-12 * p0.abs().max(p1.abs()) {
            if p0 > 0.0 {
                mass / p0
            } else {
                0.5
            }
        } else {
            // a t² + p0 t − mass = 0, root in [0, 1] (stable form).
            let disc = (p0 * p0 + 4.0 * a * mass).max(0.0);
            2.0 * mass / (p0 + disc.sqrt())
        };
        m0 + d * t.clamp(0.0, 1.0)
    }

    /// Mean cosine ⟨cos θ⟩ of the piecewise-linear table (exact for the interpolant).
    pub fn mean_cosine(&self) -> f64 {
        let (x, p) = (&self.cos_theta, &self.values);
        let mut s = 0.0;
        for i in 1..x.len() {
            let d = x[i] - x[i - 1];
            s += d / 6.0 * (p[i - 1] * (2.0 * x[i - 1] + x[i]) + p[i] * (x[i - 1] + 2.0 * x[i]));
        }
        2.0 * PI * s
    }

    /// Fraction of scattering into the backward hemisphere, CDF at cos θ = 0.
    pub fn backscatter_fraction(&self) -> f64 {
        let (i, t) = self.locate(0.0);
        let (m0, p0, p1) = (self.cos_theta[i], self.values[i], self.values[i + 1]);
        let d = self.cos_theta[i + 1] - m0;
        self.cdf[i] + 2.0 * PI * d * t * (p0 + 0.5 * t * (p1 - p0))
    }
}

impl Series {
    /// The phase function tabulated on `n` nodes of [`forward_peaked_grid`] with θ₀ = 0.5/|x|.
    pub fn tabulated_phase(&self, n: usize) -> TabulatedPhase {
        let x = self.sphere().size_parameter().norm();
        let mu = forward_peaked_grid(n, (0.5 / x).min(0.2));
        let set = AngleSet::from_cosines(&mu);
        let mut p = vec![0.0; mu.len()];
        self.phase(&set, &mut p);
        TabulatedPhase::from_values(mu, p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::Sphere;
    use num_complex::Complex64 as C64;

    #[test]
    fn grid_spans_and_ascends() {
        let g = forward_peaked_grid(1000, 1e-4);
        assert_eq!(g.len(), 1000);
        assert_eq!(g[0], -1.0);
        assert_eq!(*g.last().unwrap(), 1.0);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
        // Resolves the peak: the node next to θ = 0 is well inside θ₀.
        assert!(g[998].acos() < 1e-4);
    }

    #[test]
    fn forward_peak_with_g_0999_is_resolved() {
        // Soft large sphere (m = 1.01, x = 2000): g ≈ 0.999, the forward-peaked case. A single
        // sphere's phase function oscillates with period ~π/x in θ, so the table needs more
        // nodes than a (smooth) population's.
        let s = Series::of(&Sphere::from_size_parameter(C64::new(1.01, 0.0), 2000.0));
        let g = s.cross_sections().g;
        assert!(g > 0.998, "g = {g}");
        let t = s.tabulated_phase(4000);
        let gt = t.mean_cosine();
        assert!(
            (gt - g).abs() < 0.01 * (1.0 - g),
            "table g {gt} vs series {g}"
        );
        assert!((t.cdf[t.cdf.len() - 1] - 1.0).abs() < 1e-15);
        let bf = s.backscatter_fraction();
        assert!(
            (t.backscatter_fraction() - bf).abs() < 0.02 * bf + 1e-12,
            "{} {bf}",
            t.backscatter_fraction()
        );
    }

    #[test]
    fn sampling_follows_the_cdf() {
        let s = Series::of(&Sphere::from_size_parameter(C64::new(1.33, 0.0), 10.0));
        let t = s.tabulated_phase(400);
        let n = 200_000;
        let mut mean = 0.0;
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let mu = t.sample(u);
            assert!((-1.0..=1.0).contains(&mu));
            mean += mu;
        }
        mean /= n as f64;
        assert!(
            (mean - t.mean_cosine()).abs() < 1e-4,
            "{mean} {}",
            t.mean_cosine()
        );
        // Sampling inverts the CDF at the nodes.
        for i in (1..t.cdf.len()).step_by(37) {
            assert!((t.sample(t.cdf[i] - 1e-12) - t.cos_theta[i]).abs() < 1e-6);
        }
    }
}
