//! Linear (Airy) dispersion of surface gravity waves in water of depth h.
//!
//! ω² = g k tanh(k h) (Airy 1845; e.g. Kinsman 1965, eq. 3.2-6). Depth `f64::INFINITY` means
//! deep water, ω² = g k.

/// Standard gravity in m s⁻².
pub const G: f64 = 9.81;

/// kh beyond which tanh(kh) = 1 to double precision.
const DEEP_KH: f64 = 20.0;

/// Angular frequency ω in rad s⁻¹ of a wave of wavenumber `k` (rad m⁻¹) in depth `depth` (m).
pub fn omega(k: f64, depth: f64) -> f64 {
    let kh = k * depth;
    if !depth.is_finite() || kh > DEEP_KH {
        (G * k).sqrt()
    } else {
        (G * k * kh.tanh()).sqrt()
    }
}

/// Group velocity dω/dk in m s⁻¹: g (tanh kh + kh sech² kh) / (2ω).
pub fn group_velocity(k: f64, depth: f64) -> f64 {
    let kh = k * depth;
    let w = omega(k, depth);
    if w == 0.0 {
        return if depth.is_finite() {
            (G * depth).sqrt()
        } else {
            f64::INFINITY
        };
    }
    if !depth.is_finite() || kh > DEEP_KH {
        0.5 * w / k
    } else {
        let t = kh.tanh();
        G * (t + kh * (1.0 - t * t)) / (2.0 * w)
    }
}

/// Phase speed c = ω / k in m s⁻¹.
pub fn phase_speed(k: f64, depth: f64) -> f64 {
    omega(k, depth) / k
}

/// Wavenumber k in rad m⁻¹ of angular frequency `omega` (rad s⁻¹) in depth `depth` (m): the
/// root of ω² = g k tanh(kh) by Newton's method from Eckart's (1952) approximation.
pub fn wavenumber(omega: f64, depth: f64) -> f64 {
    let k0 = omega * omega / G;
    if !depth.is_finite() || k0 * depth > DEEP_KH || omega <= 0.0 {
        return k0;
    }
    let mut k = k0 / (k0 * depth).tanh().sqrt();
    for _ in 0..50 {
        let kh = k * depth;
        let t = kh.tanh();
        let f = G * k * t - omega * omega;
        let df = G * (t + kh * (1.0 - t * t));
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-14 * k {
            break;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deep_and_shallow_limits() {
        // Deep water: c = sqrt(g/k); shallow water (kh ≪ 1): c = sqrt(g h).
        let k = 0.1;
        assert!((phase_speed(k, f64::INFINITY) - (G / k).sqrt()).abs() < 1e-12);
        let h = 0.5;
        assert!((phase_speed(1e-3, h) - (G * h).sqrt()).abs() / (G * h).sqrt() < 1e-5);
        assert!((group_velocity(k, f64::INFINITY) - 0.5 * (G / k).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn wavenumber_inverts_omega_and_group_velocity_is_derivative() {
        for &h in &[1.0, 5.0, 30.0, f64::INFINITY] {
            for &k in &[0.005, 0.05, 0.3, 2.0] {
                let w = omega(k, h);
                assert!(
                    (wavenumber(w, h) - k).abs() < 1e-10 * k.max(1.0),
                    "h {h} k {k}"
                );
                let dk = 1e-6 * k;
                let num = (omega(k + dk, h) - omega(k - dk, h)) / (2.0 * dk);
                assert!(
                    (group_velocity(k, h) - num).abs() < 1e-6 * num,
                    "h {h} k {k}"
                );
            }
        }
    }
}
