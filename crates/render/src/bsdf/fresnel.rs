//! The Fresnel equations (the lecture, slides 6–7; Born & Wolf, *Principles of Optics*, §1.5)
//! and the laws of reflection and refraction, in the local frame (normal +z).
//!
//! Indices are relative: η = ηₜ/ηᵢ of the interface, with ηₜ the index on the side the normal
//! points away from (the interior), as `int_ior / ext_ior` in Mitsuba.

use crate::spectrum::SampledSpectrum;
use glam::Vec3;

/// Unpolarised Fresnel reflectance of a dielectric interface of relative index `eta`, with the
/// semantics of Mitsuba 3's `fresnel(cos_theta_i, eta)`.
///
/// `cos_theta_i` is the cosine between the normal and the incident direction (pointing away
/// from the surface); a negative value means the direction is inside (below the surface), where
/// the relative index is 1/η. Returns `(R, cos_theta_t, eta_it, eta_ti)`:
/// - `R` ∈ [0, 1], 1 under total internal reflection;
/// - `cos_theta_t`, the cosine of the refracted direction, signed opposite to `cos_theta_i`
///   (0 under total internal reflection);
/// - `eta_it`, the relative index ηₜ/ηᵢ in the direction of travel;
/// - `eta_ti` = 1/`eta_it`, the factor on the tangential components of the refracted direction.
#[inline]
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> (f32, f32, f32, f32) {
    let outside = cos_theta_i >= 0.0;
    let (eta_it, eta_ti) = if outside {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    // Snell's law (the lecture, slide 7): sin θt = (ηᵢ/ηₜ) sin θi.
    let cos_t2 = 1.0 - (1.0 - cos_theta_i * cos_theta_i) * eta_ti * eta_ti;
    let ci = cos_theta_i.abs();
    if eta == 1.0 {
        return (0.0, -cos_theta_i, 1.0, 1.0);
    }
    if cos_t2 <= 0.0 {
        return (1.0, 0.0, eta_it, eta_ti); // total internal reflection
    }
    let ct = cos_t2.sqrt();
    let cos_t = if outside { -ct } else { ct };
    if ci == 0.0 {
        return (1.0, cos_t, eta_it, eta_ti); // grazing incidence
    }
    let (rs, rp) = fresnel_amplitudes(ci, ct, eta_it);
    // R = ½(R⊥ + R∥) with R = |r̃|² (the lecture, slide 7).
    (0.5 * (rs * rs + rp * rp), cos_t, eta_it, eta_ti)
}

/// Amplitude ratios (r̃⊥, r̃∥) for |cos θi| = `ci`, |cos θt| = `ct` and ηₜ/ηᵢ = `eta_it`
/// (the lecture, slide 6, divided through by ηᵢ).
#[inline]
fn fresnel_amplitudes(ci: f32, ct: f32, eta_it: f32) -> (f32, f32) {
    let rs = (ci - eta_it * ct) / (ci + eta_it * ct);
    let rp = (eta_it * ci - ct) / (eta_it * ci + ct);
    (rs, rp)
}

/// Polarised reflectances (R⊥, R∥) of a dielectric interface, same arguments as
/// [`fresnel_dielectric`]; (1, 1) under total internal reflection.
pub fn fresnel_dielectric_polarized(cos_theta_i: f32, eta: f32) -> (f32, f32) {
    let eta_it = if cos_theta_i >= 0.0 { eta } else { 1.0 / eta };
    let cos_t2 = 1.0 - (1.0 - cos_theta_i * cos_theta_i) / (eta_it * eta_it);
    if cos_t2 <= 0.0 {
        return (1.0, 1.0);
    }
    let (rs, rp) = fresnel_amplitudes(cos_theta_i.abs(), cos_t2.sqrt(), eta_it);
    (rs * rs, rp * rp)
}

/// Unpolarised reflectance of a conductor of complex relative index n = `eta` + i`k`, for light
/// arriving from outside (`cos_theta_i` ≥ 0). Exact: the same equations as
/// [`fresnel_dielectric`] with complex ηₜ (the lecture, slide 7: "the Fresnel equations work for
/// complex indices"; Born & Wolf §14.2), with nₜ cos θt = √(n² − sin² θi).
#[inline]
pub fn fresnel_conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    let ci = cos_theta_i.clamp(0.0, 1.0);
    let n2 = Complex::new(eta * eta - k * k, 2.0 * eta * k);
    let w = (n2 - Complex::new(1.0 - ci * ci, 0.0)).sqrt(); // nₜ cos θt
    let c = Complex::new(ci, 0.0);
    // r̃⊥ = (cos θi − nₜ cos θt) / (cos θi + nₜ cos θt).
    let rs = (c - w).norm2() / (c + w).norm2().max(f32::MIN_POSITIVE);
    // r̃∥ = (nₜ cos θi − cos θt)/(nₜ cos θi + cos θt) = (n² cos θi − w)/(n² cos θi + w).
    let n2c = n2 * ci;
    let rp = (n2c - w).norm2() / (n2c + w).norm2().max(f32::MIN_POSITIVE);
    (0.5 * (rs + rp)).min(1.0)
}

/// [`fresnel_conductor`] at the wavelengths of a path.
#[inline]
pub fn fresnel_conductor_spectrum(
    cos_theta_i: f32,
    eta: SampledSpectrum,
    k: SampledSpectrum,
) -> SampledSpectrum {
    SampledSpectrum::from_fn(|i| fresnel_conductor(cos_theta_i, eta[i], k[i]))
}

/// Mitsuba 3's fit of the diffuse Fresnel reflectance F_dr(η), the hemispherical average of
/// R over cosine-weighted incidence: Egan & Hilgeman (1973) for η < 1, d'Eon & Irving (2011)
/// for η ≥ 1.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let i = 1.0 / eta;
        0.919317 - 3.4793 * i + 6.75335 * i * i - 7.80989 * i.powi(3) + 4.98554 * i.powi(4)
            - 1.36881 * i.powi(5)
    }
}

/// Mirror reflection about the normal +z (law of reflection): (−x, −y, z).
#[inline]
pub fn reflect(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// Mirror reflection of `w` about the unit vector `m`: 2(w·m)m − w.
#[inline]
pub fn reflect_about(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

/// Refraction of `w` through the surface with normal +z, given `cos_theta_t` and `eta_ti` from
/// [`fresnel_dielectric`]: (−η_ti x, −η_ti y, cos θt).
#[inline]
pub fn refract(w: Vec3, cos_theta_t: f32, eta_ti: f32) -> Vec3 {
    Vec3::new(-eta_ti * w.x, -eta_ti * w.y, cos_theta_t)
}

/// Refraction of `w` through a facet with unit normal `m`, given `cos_theta_t` and `eta_ti`
/// from [`fresnel_dielectric`] at cos θ = w·m: m (η_ti (w·m) + cos θt) − η_ti w.
#[inline]
pub fn refract_about(w: Vec3, m: Vec3, cos_theta_t: f32, eta_ti: f32) -> Vec3 {
    m * (w.dot(m) * eta_ti + cos_theta_t) - w * eta_ti
}

/// A minimal complex number for the conductor Fresnel equations.
#[derive(Clone, Copy, Debug)]
struct Complex {
    re: f32,
    im: f32,
}

impl Complex {
    #[inline]
    fn new(re: f32, im: f32) -> Self {
        Self { re, im }
    }
    #[inline]
    fn norm2(self) -> f32 {
        self.re * self.re + self.im * self.im
    }
    /// Principal square root (non-negative real part).
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.norm2().sqrt();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt();
        Self::new(re, im.copysign(self.im))
    }
}

impl std::ops::Add for Complex {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}
impl std::ops::Sub for Complex {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}
impl std::ops::Mul<f32> for Complex {
    type Output = Self;
    #[inline]
    fn mul(self, s: f32) -> Self {
        Self::new(self.re * s, self.im * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::conductor::named_conductor;

    #[test]
    fn normal_incidence_is_closed_form() {
        for n in [1.000277f32, 1.333, 1.5046, 2.419, 0.75] {
            let (r, ct, eta_it, eta_ti) = fresnel_dielectric(1.0, n);
            let r0 = ((n - 1.0) / (n + 1.0)).powi(2);
            assert!((r - r0).abs() < 1e-6, "n = {n}: {r} vs {r0}");
            assert!((ct + 1.0).abs() < 1e-6);
            assert_eq!((eta_it, eta_ti), (n, 1.0 / n));
            // From inside the same reflectance, transmitted direction upwards.
            let (r_in, ct_in, eta_it_in, _) = fresnel_dielectric(-1.0, n);
            assert!((r_in - r0).abs() < 1e-6);
            assert!((ct_in - 1.0).abs() < 1e-6);
            assert!((eta_it_in - 1.0 / n).abs() < 1e-7);
        }
    }

    /// Brewster's angle tan θB = n: the parallel reflectance vanishes, and the unpolarised
    /// reflectance is ½R⊥ = ½ ((n² − 1)/(n² + 1))² (since θi + θt = 90°).
    #[test]
    fn brewster_angle() {
        for n in [1.333f32, 1.5, 2.4] {
            let cos_b = 1.0 / (1.0 + n * n).sqrt();
            let (rs, rp) = fresnel_dielectric_polarized(cos_b, n);
            assert!(rp < 1e-10, "R∥ = {rp}");
            let rs_closed = ((n * n - 1.0) / (n * n + 1.0)).powi(2);
            assert!((rs - rs_closed).abs() < 1e-5, "{rs} vs {rs_closed}");
            let (r, ..) = fresnel_dielectric(cos_b, n);
            assert!((r - 0.5 * rs_closed).abs() < 1e-5);
            // Inside, at the internal Brewster angle tan θ = 1/n.
            let cos_bi = n / (1.0 + n * n).sqrt();
            assert!(fresnel_dielectric_polarized(-cos_bi, n).1 < 1e-10);
        }
    }

    #[test]
    fn total_internal_reflection_beyond_critical_angle() {
        let n = 1.5f32;
        let cos_crit = (1.0 - 1.0 / (n * n)).sqrt();
        for cos_i in [cos_crit * 0.999, 0.5, 0.1, 1e-4] {
            let (r, ct, ..) = fresnel_dielectric(-cos_i, n);
            assert_eq!(r, 1.0, "cos {cos_i}");
            assert_eq!(ct, 0.0);
            assert_eq!(fresnel_dielectric_polarized(-cos_i, n), (1.0, 1.0));
        }
        // Just inside the critical angle light still gets out.
        assert!(fresnel_dielectric(-cos_crit * 1.01, n).0 < 1.0);
    }

    /// R + T = 1 with T from the transmitted fluxes of both polarisations,
    /// T = (ηₜ cos θt / ηᵢ cos θi) |t̃|² (Born & Wolf §1.5.3), and Snell's law holds.
    #[test]
    fn energy_and_snell() {
        for n in [1.333f32, 1.5, 2.4] {
            for k in 0..=20 {
                let cos_i = k as f32 / 20.0;
                for c in [cos_i, -cos_i] {
                    let (r, ct, eta_it, eta_ti) = fresnel_dielectric(c, n);
                    if ct == 0.0 {
                        continue;
                    }
                    let (ci, cta) = (c.abs(), ct.abs());
                    let ts = 2.0 * ci / (ci + eta_it * cta);
                    let tp = 2.0 * ci / (eta_it * ci + cta);
                    let t = 0.5 * (ts * ts + tp * tp) * eta_it * cta / ci.max(1e-12);
                    if ci > 0.0 {
                        assert!((r + t - 1.0).abs() < 1e-5, "n {n} cos {c}: R {r} T {t}");
                    }
                    // Snell: ηᵢ sin θi = ηₜ sin θt.
                    let wi = Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
                    let wt = refract(wi, ct, eta_ti);
                    assert!((wt.length() - 1.0).abs() < 1e-5);
                    assert!((wi.x - eta_it * -wt.x).abs() < 1e-5);
                    assert!(wt.z * c <= 0.0);
                    let m = Vec3::new(0.3, -0.2, 0.9).normalize();
                    let wm = Vec3::new(0.5, 0.4, 0.2).normalize();
                    let (_, ctm, _, etm) = fresnel_dielectric(wm.dot(m), n);
                    if ctm != 0.0 {
                        let wtm = refract_about(wm, m, ctm, etm);
                        assert!((wtm.length() - 1.0).abs() < 1e-5);
                        assert!((wtm.dot(m) - ctm).abs() < 1e-5);
                    }
                }
            }
        }
    }

    #[test]
    fn conductor_reduces_to_dielectric_and_mirror() {
        for k in 0..=10 {
            let c = k as f32 / 10.0;
            let d = fresnel_dielectric(c, 1.5).0;
            assert!((fresnel_conductor(c, 1.5, 0.0) - d).abs() < 1e-5, "cos {c}");
            // Mitsuba's "none": η = 0, k = 1 is a perfect mirror.
            assert!((fresnel_conductor(c, 0.0, 1.0) - 1.0).abs() < 1e-6);
        }
        let m = Vec3::new(0.0, 0.6, 0.8);
        let w = Vec3::new(0.3, 0.1, 0.9).normalize();
        assert!((reflect_about(w, m).dot(m) - w.dot(m)).abs() < 1e-6);
        assert_eq!(reflect(w), Vec3::new(-w.x, -w.y, w.z));
    }

    /// Gold at 550 nm from the tabulated n, k, against the textbook closed form
    /// (Moeller, *Optics* 1988, as in pbrt-v3 and Mitsuba):
    /// a² + b² = √((n² − k² − sin²θ)² + 4n²k²), a = √(½(a² + b² + n² − k² − sin²θ)),
    /// R⊥ = (a²+b² − 2a cosθ + cos²θ)/(a²+b² + 2a cosθ + cos²θ),
    /// R∥ = R⊥ (a²+b² cos²θ − 2a cosθ sin²θ + sin⁴θ)/(a²+b² cos²θ + 2a cosθ sin²θ + sin⁴θ).
    #[test]
    fn gold_at_550nm() {
        let (eta, k) = named_conductor("Au").unwrap();
        let (n, k) = (eta.eval(550.0) as f64, k.eval(550.0) as f64);
        // Palik via LuxPop: n ≈ 0.35, k ≈ 2.71 at 550 nm.
        assert!(
            (0.3..0.4).contains(&n) && (2.6..2.8).contains(&k),
            "{n} {k}"
        );
        for deg in [0.0f64, 20.0, 45.0, 60.0, 80.0, 89.0] {
            let (s, c) = deg.to_radians().sin_cos();
            let s2 = s * s;
            let t = n * n - k * k - s2;
            let a2b2 = (t * t + 4.0 * n * n * k * k).sqrt();
            let a = (0.5 * (a2b2 + t)).sqrt();
            let rs = (a2b2 - 2.0 * a * c + c * c) / (a2b2 + 2.0 * a * c + c * c);
            let rp = rs * (a2b2 * c * c - 2.0 * a * c * s2 + s2 * s2)
                / (a2b2 * c * c + 2.0 * a * c * s2 + s2 * s2);
            let closed = 0.5 * (rs + rp);
            let ours = fresnel_conductor(c as f32, n as f32, k as f32) as f64;
            assert!((ours - closed).abs() < 2e-5, "{deg}°: {ours} vs {closed}");
            if deg == 0.0 {
                // Normal incidence: ((n−1)² + k²)/((n+1)² + k²) ≈ 0.77 for gold in the green.
                let r0 = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
                assert!((ours - r0).abs() < 1e-5 && (0.8..0.9).contains(&r0));
            }
        }
    }

    #[test]
    fn diffuse_fresnel_fit_matches_integral() {
        // F_dr(η) = 2 ∫₀¹ R(μ, η) μ dμ, the cosine-weighted hemispherical average.
        for eta in [1.0 / 1.49f32, 1.33, 1.49, 2.0] {
            let n = 20_000;
            let integral: f64 = (0..n)
                .map(|i| {
                    let mu = (i as f64 + 0.5) / n as f64;
                    2.0 * mu * fresnel_dielectric(mu as f32, eta).0 as f64 / n as f64
                })
                .sum();
            let fit = fresnel_diffuse_reflectance(eta) as f64;
            assert!(
                (fit - integral).abs() < 0.01 * integral.max(0.05),
                "{eta}: {fit} vs {integral}"
            );
        }
    }
}
