//! FFT synthesis of a periodic L × L ocean patch on an N × N grid (Tessendorf 2001).
//!
//! h(x, t) = Σ_k h̃(k, t) e^{i k·x}, h̃(k, t) = h₀(k) e^{-iωt} + h₀*(-k) e^{+iωt}, with
//! h₀(k) = (ξ_r + i ξ_i) √(F(k) Δk² / 4) and ξ standard normal, so that E|h̃(k)|² = F(k) Δk²
//! summed over ±k gives the spectrum's variance. The component h₀(k) e^{i(k·x - ωt)} travels
//! along +k, hence downwind. Choppy displacement D(x) = Σ i (k/|k|) h̃ e^{i k·x}; a point moves
//! to x + λ D, which for λ > 0 gathers points into crests (Gerstner-like sharp crests).

use crate::directional::DirectionalSpectrum;
use crate::elfouhaily::{Elfouhaily, SlopeVariance};
use crate::fft2::Fft2;
use crate::par::for_each_chunk;
use crate::rng::mode_gaussians;
use crate::spectrum::Spectrum;
use num_complex::Complex32;
use std::f64::consts::{PI, TAU};

/// Parameters of a synthesized patch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchParams {
    /// Side L of the square periodic patch, m.
    pub size: f64,
    /// Grid points N along each side (even; powers of two are fastest).
    pub resolution: usize,
    /// Choppiness λ (dimensionless; 0 = linear heights only, ~1 = Gerstner-like).
    pub choppiness: f64,
    /// Seed of the random amplitudes.
    pub seed: u64,
    /// Loop period T in s: frequencies are rounded to multiples of 2π/T so h(t + T) = h(t).
    pub loop_period: Option<f64>,
}

/// Fields on the N × N grid, row-major `[iz * n + ix]`, at grid point x = ix L/N, z = iz L/N.
#[derive(Clone, Debug, Default)]
pub struct Fields {
    /// Surface height h (y), m.
    pub height: Vec<f32>,
    /// Horizontal displacement λ D_x, m.
    pub disp_x: Vec<f32>,
    /// Horizontal displacement λ D_z, m.
    pub disp_z: Vec<f32>,
    /// ∂h/∂x on the undisplaced grid.
    pub slope_x: Vec<f32>,
    /// ∂h/∂z on the undisplaced grid.
    pub slope_z: Vec<f32>,
    /// λ ∂D_x/∂x.
    pub dxx: Vec<f32>,
    /// λ ∂D_z/∂z.
    pub dzz: Vec<f32>,
    /// λ ∂D_x/∂z = λ ∂D_z/∂x.
    pub dxz: Vec<f32>,
    /// Jacobian of the horizontal map J = (1 + D_xx)(1 + D_zz) − D_xz²; J < 0 where the surface
    /// folds (foam).
    pub jacobian: Vec<f32>,
}

/// Realised statistics of a patch next to the spectrum's expectations on the same grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchStats {
    /// Variance of the heights over the grid, m².
    pub height_variance: f64,
    /// Significant wave height 4 √(height variance), m.
    pub hs: f64,
    /// Expected height variance Σ F Δk² over the grid's modes, m².
    pub expected_height_variance: f64,
    /// The spectrum's m₀ over all wavenumbers, m².
    pub spectrum_m0: f64,
    /// Peak period 2π/ω of the most energetic ring of realised modes, s.
    pub peak_period: f64,
    /// Realised slope variances of the displaced surface (area-weighted), along/across wind.
    pub slope_variance: SlopeVariance,
    /// Expected resolved slope variances Σ (k·ê)² F Δk².
    pub expected_slope_variance: SlopeVariance,
    /// Slope variance of the waves beyond the grid's Nyquist wavenumber (E97 spectrum).
    pub unresolved_slope_variance: SlopeVariance,
    /// Fraction of grid points where the surface folds (J < 0).
    pub folded_fraction: f64,
}

/// A synthesized ocean patch whose fields can be re-evaluated at any time without allocating.
pub struct OceanPatch {
    params: PatchParams,
    spectrum: DirectionalSpectrum,
    /// h₀(k) per mode, FFT-input layout `[mx_index * n + mz_index]`.
    h0: Vec<Complex32>,
    /// h₀*(-k) per mode, same layout.
    h0_minus_conj: Vec<Complex32>,
    /// ω(k) per mode, rad s⁻¹.
    omega: Vec<f64>,
    /// h̃(k, t) at the current time, same layout.
    ht: Vec<Complex32>,
    /// Four packed complex spectra (h + i h_x, h_z + i D_x, D_z + i D_xx, D_zz + i D_xz).
    bufs: [Vec<Complex32>; 4],
    fft: Fft2,
    fields: Fields,
    time: f64,
}

/// Signed integer wave index of FFT index `i` (Nyquist index n/2 maps to -n/2).
fn signed_index(i: usize, n: usize) -> i64 {
    if i < n / 2 {
        i as i64
    } else {
        i as i64 - n as i64
    }
}

impl OceanPatch {
    /// Draws the random amplitudes for `spectrum` and evaluates the fields at t = 0.
    pub fn new(spectrum: DirectionalSpectrum, params: PatchParams) -> Self {
        let n = params.resolution;
        assert!(
            n >= 4 && n.is_multiple_of(2),
            "resolution must be even and at least 4"
        );
        assert!(params.size > 0.0);
        let dk = TAU / params.size;
        let amp = |mx: i64, mz: i64| -> Complex32 {
            // Nyquist modes have no partner -k on the grid: left out so the field is real.
            if (mx == 0 && mz == 0) || mx == -(n as i64) / 2 || mz == -(n as i64) / 2 {
                return Complex32::default();
            }
            let f = spectrum.f_k(mx as f64 * dk, mz as f64 * dk);
            let (a, b) = mode_gaussians(params.seed, mx, mz);
            let s = (f * dk * dk / 4.0).sqrt();
            Complex32::new((a * s) as f32, (b * s) as f32)
        };
        let mut h0 = vec![Complex32::default(); n * n];
        for_each_chunk(&mut h0, n, |i, row| {
            let mx = signed_index(i, n);
            for (j, v) in row.iter_mut().enumerate() {
                *v = amp(mx, signed_index(j, n));
            }
        });
        // h₀*(-k): the mode at index (-i mod n, -j mod n).
        let mut h0m = vec![Complex32::default(); n * n];
        for_each_chunk(&mut h0m, n, |i, row| {
            let im = (n - i) % n;
            for (j, v) in row.iter_mut().enumerate() {
                *v = h0[im * n + (n - j) % n].conj();
            }
        });
        let mut omega = vec![0.0; n * n];
        let wt = params.loop_period.map(|t| TAU / t);
        for_each_chunk(&mut omega, n, |i, row| {
            let kx = signed_index(i, n) as f64 * dk;
            for (j, v) in row.iter_mut().enumerate() {
                let w = spectrum.omega(kx.hypot(signed_index(j, n) as f64 * dk));
                *v = match wt {
                    Some(wt) => (w / wt).round() * wt,
                    None => w,
                };
            }
        });
        let zeros = vec![0.0f32; n * n];
        let fields = Fields {
            height: zeros.clone(),
            disp_x: zeros.clone(),
            disp_z: zeros.clone(),
            slope_x: zeros.clone(),
            slope_z: zeros.clone(),
            dxx: zeros.clone(),
            dzz: zeros.clone(),
            dxz: zeros.clone(),
            jacobian: zeros,
        };
        let mut patch = Self {
            params,
            spectrum,
            h0,
            h0_minus_conj: h0m,
            omega,
            ht: vec![Complex32::default(); n * n],
            bufs: std::array::from_fn(|_| vec![Complex32::default(); n * n]),
            fft: Fft2::new(n),
            fields,
            time: f64::NAN,
        };
        patch.update(0.0);
        patch
    }

    /// The patch's parameters.
    pub fn params(&self) -> &PatchParams {
        &self.params
    }

    /// The directional spectrum the patch was drawn from.
    pub fn spectrum(&self) -> &DirectionalSpectrum {
        &self.spectrum
    }

    /// The fields at [`Self::time`].
    pub fn fields(&self) -> &Fields {
        &self.fields
    }

    /// The time in s of the current fields.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Grid spacing L/N in m.
    pub fn spacing(&self) -> f64 {
        self.params.size / self.params.resolution as f64
    }

    /// Nyquist wavenumber π N / L in rad m⁻¹.
    pub fn nyquist_wavenumber(&self) -> f64 {
        PI / self.spacing()
    }

    /// Re-evaluates all fields at time `t` (s): no allocation, 4 (2 when λ = 0) inverse FFTs.
    pub fn update(&mut self, t: f64) {
        let n = self.params.resolution;
        let dk = (TAU / self.params.size) as f32;
        let chop = self.params.choppiness != 0.0;
        let (h0, h0m, omega) = (&self.h0, &self.h0_minus_conj, &self.omega);
        // h̃ = h₀ e^{-iωt} + h₀*(-k) e^{iωt}; the phase is reduced in f64 so that large t keeps
        // its precision.
        for_each_chunk(&mut self.ht, n, |i, row| {
            for (j, out) in row.iter_mut().enumerate() {
                let idx = i * n + j;
                let (s, c) = ((omega[idx] * t) % TAU).sin_cos();
                let e = Complex32::new(c as f32, -s as f32);
                *out = h0[idx] * e + h0m[idx] * e.conj();
            }
        });
        let ht = &self.ht;
        let nbuf = if chop { 4 } else { 2 };
        for (b, buf) in self.bufs.iter_mut().enumerate().take(nbuf) {
            for_each_chunk(buf, n, |i, row| {
                let kx = signed_index(i, n) as f32 * dk;
                let hrow = &ht[i * n..(i + 1) * n];
                for (j, (out, &h)) in row.iter_mut().zip(hrow).enumerate() {
                    let kz = signed_index(j, n) as f32 * dk;
                    let k = (kx * kx + kz * kz).sqrt();
                    let inv_k = if k > 0.0 { 1.0 / k } else { 0.0 };
                    *out = match b {
                        // h + i h_x: h̃ + i (i k_x h̃)
                        0 => h * (1.0 - kx),
                        // h_z + i D_x: i k_z h̃ + i (i k_x/k h̃)
                        1 => h * Complex32::new(-kx * inv_k, kz),
                        // D_z + i D_xx: i k_z/k h̃ + i (−k_x²/k h̃)
                        2 => h * Complex32::new(0.0, (kz - kx * kx) * inv_k),
                        // D_zz + i D_xz: −k_z²/k h̃ + i (−k_x k_z/k h̃)
                        _ => h * Complex32::new(-kz * kz * inv_k, -kx * kz * inv_k),
                    };
                }
            });
            self.fft.inverse_transposed(buf);
        }
        let bufs = &self.bufs;
        let lam = self.params.choppiness as f32;
        let f = &mut self.fields;
        let (b0, b1) = (&bufs[0], &bufs[1]);
        for_each_chunk(&mut f.height, n, |r, o| {
            copy_part(o, &b0[r * n..], |v| v.re)
        });
        for_each_chunk(&mut f.slope_x, n, |r, o| {
            copy_part(o, &b0[r * n..], |v| v.im)
        });
        for_each_chunk(&mut f.slope_z, n, |r, o| {
            copy_part(o, &b1[r * n..], |v| v.re)
        });
        if chop {
            let (b2, b3) = (&bufs[2], &bufs[3]);
            for_each_chunk(&mut f.disp_x, n, |r, o| {
                copy_part(o, &b1[r * n..], |v| lam * v.im)
            });
            for_each_chunk(&mut f.disp_z, n, |r, o| {
                copy_part(o, &b2[r * n..], |v| lam * v.re)
            });
            for_each_chunk(&mut f.dxx, n, |r, o| {
                copy_part(o, &b2[r * n..], |v| lam * v.im)
            });
            for_each_chunk(&mut f.dzz, n, |r, o| {
                copy_part(o, &b3[r * n..], |v| lam * v.re)
            });
            for_each_chunk(&mut f.dxz, n, |r, o| {
                copy_part(o, &b3[r * n..], |v| lam * v.im)
            });
            let (dxx, dzz, dxz) = (&f.dxx, &f.dzz, &f.dxz);
            for_each_chunk(&mut f.jacobian, n, |r, o| {
                for (c, v) in o.iter_mut().enumerate() {
                    let i = r * n + c;
                    *v = (1.0 + dxx[i]) * (1.0 + dzz[i]) - dxz[i] * dxz[i];
                }
            });
        } else {
            for v in [
                &mut f.disp_x,
                &mut f.disp_z,
                &mut f.dxx,
                &mut f.dzz,
                &mut f.dxz,
            ] {
                v.fill(0.0);
            }
            f.jacobian.fill(1.0);
        }
        self.time = t;
    }

    /// Unit normal (y up) of the displaced surface at grid point (`ix`, `iz`), from the tangents
    /// ∂X/∂x = (1 + D_xx, h_x, D_xz) and ∂X/∂z = (D_xz, h_z, 1 + D_zz), n = ∂X/∂z × ∂X/∂x.
    pub fn normal(&self, ix: usize, iz: usize) -> [f32; 3] {
        let f = &self.fields;
        let i = iz * self.params.resolution + ix;
        let tx = [1.0 + f.dxx[i], f.slope_x[i], f.dxz[i]];
        let tz = [f.dxz[i], f.slope_z[i], 1.0 + f.dzz[i]];
        let n = [
            tz[1] * tx[2] - tz[2] * tx[1],
            tz[2] * tx[0] - tz[0] * tx[2],
            tz[0] * tx[1] - tz[1] * tx[0],
        ];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        [n[0] / l, n[1] / l, n[2] / l]
    }

    /// The slope variances of the waves the grid cannot resolve: the E97 spectrum (with the
    /// inverse wave age of this sea) outside the square |k_x|, |k_z| ≤ π N / L.
    pub fn unresolved_slope_variance(&self) -> SlopeVariance {
        let s = &self.spectrum.spectrum;
        let e = match s {
            Spectrum::Elfouhaily(e) => *e,
            _ => Elfouhaily {
                wind_speed: s.wind_speed(),
                omega_c: s.inverse_wave_age(),
            },
        };
        e.slope_variance_outside(self.nyquist_wavenumber(), self.spectrum.wind_direction)
    }

    /// Realised and expected statistics of the current fields.
    pub fn stats(&self) -> PatchStats {
        let n = self.params.resolution;
        let f = &self.fields;
        let nn = (n * n) as f64;
        let mean = f.height.iter().map(|&v| v as f64).sum::<f64>() / nn;
        let var = f
            .height
            .iter()
            .map(|&v| (v as f64 - mean).powi(2))
            .sum::<f64>()
            / nn;
        let (sw, cw) = self.spectrum.wind_direction.sin_cos();
        // Slopes of the displaced surface, weighted by the area J each grid cell covers.
        let (mut wsum, mut su, mut sc, mut folded) = (0.0, 0.0, 0.0, 0usize);
        for iz in 0..n {
            for ix in 0..n {
                let i = iz * n + ix;
                let j = f.jacobian[i] as f64;
                if j < 0.0 {
                    folded += 1;
                }
                let w = j.max(0.0);
                let nv = self.normal(ix, iz);
                let (gx, gz) = (-nv[0] as f64 / nv[1] as f64, -nv[2] as f64 / nv[1] as f64);
                let (u, c) = (gx * cw + gz * sw, -gx * sw + gz * cw);
                wsum += w;
                su += w * u * u;
                sc += w * c * c;
            }
        }
        // Expectations over the grid's modes and the realised peak ring.
        let dk = TAU / self.params.size;
        let (mut ev, mut eu, mut ec) = (0.0, 0.0, 0.0);
        let mut rings = vec![0.0f64; n];
        for i in 0..n {
            let kx = signed_index(i, n) as f64 * dk;
            for j in 0..n {
                let kz = signed_index(j, n) as f64 * dk;
                let idx = i * n + j;
                let e = (self.h0[idx].norm_sqr() + self.h0_minus_conj[idx].norm_sqr()) as f64;
                let k = kx.hypot(kz);
                let r = (k / dk).round() as usize;
                if r < n {
                    rings[r] += e;
                }
                if i == n / 2 || j == n / 2 || idx == 0 {
                    continue;
                }
                let fk = self.spectrum.f_k(kx, kz) * dk * dk;
                let (ku, kc) = (kx * cw + kz * sw, -kx * sw + kz * cw);
                ev += fk;
                eu += ku * ku * fk;
                ec += kc * kc * fk;
            }
        }
        // Energy per unit ω in ring r is E_r / (dω/dk Δk).
        let depth = self.spectrum.depth;
        let (mut best, mut wpk) = (0.0, 0.0);
        for (r, e) in rings.iter().enumerate().skip(1) {
            let k = r as f64 * dk;
            let s = e / crate::dispersion::group_velocity(k, depth);
            if s > best {
                best = s;
                wpk = self.spectrum.omega(k);
            }
        }
        PatchStats {
            height_variance: var,
            hs: 4.0 * var.sqrt(),
            expected_height_variance: ev,
            spectrum_m0: self.spectrum.spectrum.m0(),
            peak_period: if wpk > 0.0 { TAU / wpk } else { f64::INFINITY },
            slope_variance: SlopeVariance {
                upwind: su / wsum,
                crosswind: sc / wsum,
            },
            expected_slope_variance: SlopeVariance {
                upwind: eu,
                crosswind: ec,
            },
            unresolved_slope_variance: self.unresolved_slope_variance(),
            folded_fraction: folded as f64 / nn,
        }
    }

    /// Σ_k |h̃(k, t)|² at the current time: by Parseval the mean square of the height field.
    pub fn spectral_mean_square(&self) -> f64 {
        let t = self.time;
        self.h0
            .iter()
            .zip(&self.h0_minus_conj)
            .zip(&self.omega)
            .map(|((a, b), w)| {
                let (s, c) = ((w * t) % TAU).sin_cos();
                let e = num_complex::Complex64::new(c, -s);
                let a = num_complex::Complex64::new(a.re as f64, a.im as f64);
                let b = num_complex::Complex64::new(b.re as f64, b.im as f64);
                (a * e + b * e.conj()).norm_sqr()
            })
            .sum()
    }

    /// Replaces all amplitudes by one travelling wave h = a cos(k·x − ωt) with k = (mx, mz) 2π/L.
    pub fn set_single_mode(&mut self, mx: i64, mz: i64, amplitude: f64) {
        let n = self.params.resolution;
        let idx = |m: i64| m.rem_euclid(n as i64) as usize;
        self.h0.fill(Complex32::default());
        self.h0_minus_conj.fill(Complex32::default());
        self.h0[idx(mx) * n + idx(mz)] = Complex32::new(0.5 * amplitude as f32, 0.0);
        self.h0_minus_conj[idx(-mx) * n + idx(-mz)] = Complex32::new(0.5 * amplitude as f32, 0.0);
        self.update(self.time);
    }
}

fn copy_part(out: &mut [f32], src: &[Complex32], f: impl Fn(&Complex32) -> f32) {
    for (o, v) in out.iter_mut().zip(src) {
        *o = f(v);
    }
}

#[cfg(test)]
#[path = "synthesis_tests.rs"]
mod tests;
