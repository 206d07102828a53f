//! Amplitude functions S₁(θ), S₂(θ) and the phase function of one sphere (lecture slide 14;
//! Bohren & Huffman 1983, eq. 4.74).
//!
//! The angular functions obey πₙ(−μ) = (−1)ⁿ⁻¹ πₙ(μ) and τₙ(−μ) = (−1)ⁿ τₙ(μ) (BH eq. 4.48), so
//! the sums are split by the parity of n and each recurrence for |μ| gives both θ and π − θ.
//! Angles are processed in blocks of [`LANES`] so that the inner loop vectorises.

use crate::sphere::Series;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Number of angles advanced together through the πₙ, τₙ recurrences.
pub const LANES: usize = 8;

/// A set of scattering directions cos θ, prepared for the amplitude sums: the distinct |cos θ|
/// (padded to a multiple of [`LANES`]) and where each result goes.
#[derive(Clone, Debug)]
pub struct AngleSet {
    /// The cosines as given, in the order results are written.
    pub mu: Vec<f64>,
    abs_mu: Vec<f64>,
    /// For unique |μ| number j, `targets[offsets[j]..offsets[j+1]]` are (output index, μ < 0).
    offsets: Vec<usize>,
    targets: Vec<(usize, bool)>,
}

impl AngleSet {
    /// Prepares the cosines `mu` (each in [−1, 1]).
    pub fn from_cosines(mu: &[f64]) -> Self {
        let mut order: Vec<usize> = (0..mu.len()).collect();
        order.sort_by(|&i, &j| mu[i].abs().total_cmp(&mu[j].abs()));
        let mut abs_mu = Vec::new();
        let mut offsets = vec![0];
        let mut targets = Vec::with_capacity(mu.len());
        for &i in &order {
            let u = mu[i].abs().min(1.0);
            // Cosines equal to within rounding share one recurrence.
            if abs_mu.last().is_none_or(|&last: &f64| u - last > 1e-15) {
                if !abs_mu.is_empty() {
                    offsets.push(targets.len());
                }
                abs_mu.push(u);
            }
            targets.push((i, mu[i] < 0.0));
        }
        offsets.push(targets.len());
        while abs_mu.len() % LANES != 0 {
            abs_mu.push(0.0);
        }
        AngleSet {
            mu: mu.to_vec(),
            abs_mu,
            offsets,
            targets,
        }
    }

    /// Prepares scattering angles θ in degrees.
    pub fn from_degrees(theta_deg: &[f64]) -> Self {
        let mu: Vec<f64> = theta_deg.iter().map(|t| t.to_radians().cos()).collect();
        Self::from_cosines(&mu)
    }

    /// Number of directions.
    pub fn len(&self) -> usize {
        self.mu.len()
    }

    /// Whether there are no directions.
    pub fn is_empty(&self) -> bool {
        self.mu.is_empty()
    }

    /// Number of distinct |cos θ| (the cost of the sums is proportional to it).
    pub fn distinct(&self) -> usize {
        self.offsets.len() - 1
    }
}

/// Running sums for LANES angles: Re/Im of S₊(μ), S₋(μ), S₊(−μ), S₋(−μ), where S± = S₁ ± S₂.
type Acc = [[f64; LANES]; 8];

/// S₁, S₂ at +|μ| and −|μ| for one block: returns [S₁(μ), S₂(μ), S₁(−μ), S₂(−μ)] per lane.
///
/// With cₙ = wₙ(aₙ + bₙ), dₙ = wₙ(aₙ − bₙ), σₙ = πₙ + τₙ, δₙ = πₙ − τₙ:
/// S₁ + S₂ = Σ cₙσₙ, S₁ − S₂ = Σ dₙδₙ (BH eq. 4.74), and by BH eq. 4.48
/// σₙ(−μ) = (−1)ⁿ⁻¹ δₙ(μ), δₙ(−μ) = (−1)ⁿ⁻¹ σₙ(μ): eight multiply-adds give both directions.
#[inline(always)]
fn block_generic(cs: &[C64], cd: &[C64], mu: &[f64; LANES]) -> [[C64; 4]; LANES] {
    let mut p0 = [0.0; LANES]; // π₀ = 0
    let mut p1 = [1.0; LANES]; // π₁ = 1
    let mut acc: Acc = [[0.0; LANES]; 8];
    let mut sign = 1.0; // (−1)ⁿ⁻¹
    for (k, (c, d)) in cs.iter().zip(cd).enumerate() {
        let nf = (k + 1) as f64;
        let n1 = nf + 1.0;
        // πₙ₊₁ = αₙ μ πₙ − βₙ πₙ₋₁, αₙ = (2n+1)/n, βₙ = (n+1)/n (BH eq. 4.47).
        let (alpha, beta) = ((2.0 * nf + 1.0) / nf, n1 / nf);
        let (sc, sd) = (sign * c, sign * d);
        for l in 0..LANES {
            let pi = p1[l];
            let mp = mu[l] * pi;
            // τₙ = n μ πₙ − (n+1) πₙ₋₁ (BH eq. 4.47).
            let tau = nf * mp - n1 * p0[l];
            let (sig, del) = (pi + tau, pi - tau);
            acc[0][l] += c.re * sig;
            acc[1][l] += c.im * sig;
            acc[2][l] += d.re * del;
            acc[3][l] += d.im * del;
            acc[4][l] += sc.re * del;
            acc[5][l] += sc.im * del;
            acc[6][l] += sd.re * sig;
            acc[7][l] += sd.im * sig;
            // One multiply-add on the dependency chain of the recurrence.
            p1[l] = (alpha * mu[l]) * pi - beta * p0[l];
            p0[l] = pi;
        }
        sign = -sign;
    }
    let mut out = [[C64::new(0.0, 0.0); 4]; LANES];
    for (l, o) in out.iter_mut().enumerate() {
        let v = |k: usize| C64::new(acc[k][l], acc[k + 1][l]);
        let (sp, sm, tp, tm) = (v(0), v(2), v(4), v(6));
        *o = [
            0.5 * (sp + sm),
            0.5 * (sp - sm),
            0.5 * (tp + tm),
            0.5 * (tp - tm),
        ];
    }
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn block_avx512(cs: &[C64], cd: &[C64], mu: &[f64; LANES]) -> [[C64; 4]; LANES] {
    block_generic(cs, cd, mu)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_avx2(cs: &[C64], cd: &[C64], mu: &[f64; LANES]) -> [[C64; 4]; LANES] {
    block_generic(cs, cd, mu)
}

/// Dispatches to the widest vector unit the CPU has (the same arithmetic in each).
fn block(series: &Series, mu: &[f64; LANES]) -> [[C64; 4]; LANES] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("fma") {
            // SAFETY: the CPU supports the features the function is compiled for.
            return unsafe { block_avx512(&series.ca, &series.cb, mu) };
        }
        if has!("avx2") && has!("fma") {
            // SAFETY: as above.
            return unsafe { block_avx2(&series.ca, &series.cb, mu) };
        }
    }
    block_generic(&series.ca, &series.cb, mu)
}

impl Series {
    /// Visits S₁, S₂ (Bohren–Huffman convention) at every direction of `angles` as
    /// `f(index, s1, s2)`, without allocating.
    pub fn for_each_amplitude(&self, angles: &AngleSet, mut f: impl FnMut(usize, C64, C64)) {
        let n_unique = angles.distinct();
        for (blk, chunk) in angles.abs_mu.chunks_exact(LANES).enumerate() {
            let mu: &[f64; LANES] = chunk.try_into().expect("padded to LANES");
            let out = block(self, mu);
            for (l, s) in out.iter().enumerate() {
                let j = blk * LANES + l;
                if j >= n_unique {
                    break;
                }
                for &(i, neg) in &angles.targets[angles.offsets[j]..angles.offsets[j + 1]] {
                    if neg {
                        f(i, s[2], s[3]);
                    } else {
                        f(i, s[0], s[1]);
                    }
                }
            }
        }
    }

    /// S₁(θ), S₂(θ) (dimensionless, Bohren–Huffman convention) into `s1`, `s2`.
    pub fn amplitudes(&self, angles: &AngleSet, s1: &mut [C64], s2: &mut [C64]) {
        self.for_each_amplitude(angles, |i, a, b| {
            s1[i] = a;
            s2[i] = b;
        });
    }

    /// Phase function p(θ) = (|S₁|² + |S₂|²)/(2 |k|² Cs) per steradian, normalised to 1 over
    /// the sphere (slide 14), into `out`. In an absorbing host Cs is taken without the host
    /// attenuation factor so that the normalisation holds.
    pub fn phase(&self, angles: &AngleSet, out: &mut [f64]) {
        // ∫(|S₁|²+|S₂|²) dΩ = 4π Σ(2n+1)(|aₙ|²+|bₙ|²) (BH eqs. 3.26, 4.61).
        let norm = 1.0 / (4.0 * PI * self.scattering_sum());
        self.for_each_amplitude(angles, |i, a, b| {
            out[i] = (a.norm_sqr() + b.norm_sqr()) * norm
        });
    }

    /// Fraction of the scattered power going into the backward hemisphere, 2π ∫₋₁⁰ p dμ,
    /// by Gauss–Legendre quadrature exact for the polynomial p(μ) (N + 2 nodes; cost O(N²)).
    pub fn backscatter_fraction(&self) -> f64 {
        let (nodes, weights) = crate::quadrature::gauss_legendre(self.len() + 2);
        let mu: Vec<f64> = nodes.iter().map(|t| 0.5 * (t - 1.0)).collect();
        let set = AngleSet::from_cosines(&mu);
        let mut p = vec![0.0; mu.len()];
        self.phase(&set, &mut p);
        2.0 * PI * 0.5 * p.iter().zip(&weights).map(|(p, w)| p * w).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::gauss_legendre;
    use crate::sphere::Sphere;

    fn naive(series: &Series, mu: f64) -> (C64, C64) {
        let (mut s1, mut s2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let (mut p0, mut p1) = (0.0, 1.0);
        for n in 1..=series.len() {
            let nf = n as f64;
            let tau = nf * mu * p1 - (nf + 1.0) * p0;
            let w = (2.0 * nf + 1.0) / (nf * (nf + 1.0));
            let (a, b) = (w * series.a[n - 1], w * series.b[n - 1]);
            s1 += a * p1 + b * tau;
            s2 += a * tau + b * p1;
            let next = ((2.0 * nf + 1.0) * mu * p1 - (nf + 1.0) * p0) / nf;
            p0 = p1;
            p1 = next;
        }
        (s1, s2)
    }

    #[test]
    fn parity_split_matches_direct_sum() {
        let s = Series::of(&Sphere::from_size_parameter(C64::new(1.5, 0.01), 37.3));
        let mu = [-1.0, -0.7, -0.3, 0.0, 0.3, 0.5, 0.7, 0.99, 1.0];
        let set = AngleSet::from_cosines(&mu);
        let mut s1 = vec![C64::new(0.0, 0.0); mu.len()];
        let mut s2 = s1.clone();
        s.amplitudes(&set, &mut s1, &mut s2);
        for (i, &m) in mu.iter().enumerate() {
            let (a, b) = naive(&s, m);
            assert!((s1[i] - a).norm() < 1e-10 * a.norm().max(1.0), "mu={m}");
            assert!((s2[i] - b).norm() < 1e-10 * b.norm().max(1.0), "mu={m}");
        }
    }

    #[test]
    fn optical_theorem() {
        // Qext = 4/x² Re S(0) (BH eq. 4.76); in an absorbing host Ct = 4π Re(S(0)/k²).
        for sphere in [
            Sphere::from_size_parameter(C64::new(1.33, 1e-5), 100.0),
            Sphere::from_size_parameter(C64::new(1.5, 1.0), 3.0),
            Sphere {
                radius: 1.0,
                wavelength: 0.5,
                n_particle: C64::new(1.1, 0.0),
                n_host: C64::new(1.33, 1e-3),
            },
        ] {
            let s = Series::of(&sphere);
            let set = AngleSet::from_cosines(&[1.0]);
            let (mut s1, mut s2) = ([C64::new(0.0, 0.0)], [C64::new(0.0, 0.0)]);
            s.amplitudes(&set, &mut s1, &mut s2);
            assert!((s1[0] - s2[0]).norm() < 1e-12 * s1[0].norm());
            let k = sphere.host_wavenumber();
            let c_ext = 4.0 * PI * (s1[0] / (k * k)).re;
            let cs = s.cross_sections();
            assert!(
                (c_ext / cs.c_ext - 1.0).abs() < 1e-12,
                "{c_ext} {}",
                cs.c_ext
            );
        }
    }

    #[test]
    fn phase_normalised_and_first_moment_is_g() {
        for (m, x) in [
            (C64::new(1.33, 0.0), 0.5),
            (C64::new(1.33, 1e-5), 50.0),
            (C64::new(1.05, 0.0), 300.0),
            (C64::new(3.0, 2.0), 20.0),
        ] {
            let s = Series::of(&Sphere::from_size_parameter(m, x));
            let (t, w) = gauss_legendre(s.len() + 2); // exact for degree ≤ 2N+3
            let set = AngleSet::from_cosines(&t);
            let mut p = vec![0.0; t.len()];
            s.phase(&set, &mut p);
            let norm: f64 = 2.0 * PI * p.iter().zip(&w).map(|(p, w)| p * w).sum::<f64>();
            let mean: f64 = 2.0
                * PI
                * p.iter()
                    .zip(&w)
                    .zip(&t)
                    .map(|((p, w), t)| p * w * t)
                    .sum::<f64>();
            let g = s.cross_sections().g;
            assert!((norm - 1.0).abs() < 1e-10, "m={m} x={x} {norm}");
            assert!((mean - g).abs() < 1e-10, "m={m} x={x} {mean} {g}");
        }
    }

    #[test]
    fn backscatter_fraction_of_rayleigh_is_half() {
        let s = Series::of(&Sphere::from_size_parameter(C64::new(1.33, 0.0), 1e-3));
        assert!((s.backscatter_fraction() - 0.5).abs() < 1e-6);
    }
}
