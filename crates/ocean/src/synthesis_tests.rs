use super::*;
use crate::dispersion::{omega, G};
use crate::elfouhaily::{cox_munk, u12_5};
use crate::spectrum::{u19_5, Jonswap};
use crate::spreading::Spreading;

fn pm(u: f64, dir: f64) -> DirectionalSpectrum {
    DirectionalSpectrum::new(
        Spectrum::PiersonMoskowitz { wind_speed: u },
        Spreading::Mitsuyasu,
        dir,
    )
}

fn jonswap(u: f64, fetch: f64, dir: f64) -> DirectionalSpectrum {
    DirectionalSpectrum::new(
        Spectrum::Jonswap(Jonswap::new(u, fetch)),
        Spreading::Mitsuyasu,
        dir,
    )
}

fn patch(s: DirectionalSpectrum, size: f64, n: usize, chop: f64, seed: u64) -> OceanPatch {
    let p = PatchParams {
        size,
        resolution: n,
        choppiness: chop,
        seed,
        loop_period: None,
    };
    OceanPatch::new(s, p)
}

fn corr(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn parseval_fft_variance_equals_spectral_variance() {
    let mut p = patch(jonswap(10.0, 1e5, 0.3), 300.0, 128, 0.8, 1);
    for &t in &[0.0, 7.3] {
        p.update(t);
        let ms: f64 = p
            .fields()
            .height
            .iter()
            .map(|&v| (v as f64).powi(2))
            .sum::<f64>()
            / (128.0 * 128.0);
        let spec = p.spectral_mean_square();
        assert!((ms / spec - 1.0).abs() < 1e-4, "t {t}: {ms} vs {spec}");
    }
}

#[test]
fn hs_of_patch_matches_spectrum_m0() {
    // Hs = 4 √m₀: the realised variance, averaged over seeds, against the spectrum's m₀.
    let s = jonswap(10.0, 1e5, 0.0);
    let st: Vec<_> = (0..4)
        .map(|seed| patch(s, 1000.0, 256, 0.0, seed).stats())
        .collect();
    let m0 = st[0].spectrum_m0;
    let grid = st[0].expected_height_variance;
    assert!((grid / m0 - 1.0).abs() < 0.03, "grid {grid} vs m0 {m0}");
    let var = st.iter().map(|x| x.height_variance).sum::<f64>() / 4.0;
    let r = (var / m0).sqrt();
    assert!((r - 1.0).abs() < 0.05, "Hs ratio {r}");
}

#[test]
fn pierson_moskowitz_patch_hs_and_peak_follow_published_relations() {
    // Pierson & Moskowitz (1964) in Stewart (2008) §16.3: Hs = 0.21 U₁₉.₅²/g, ωp = 0.877 g/U₁₉.₅.
    let u = 10.0;
    let st: Vec<_> = (10..14)
        .map(|seed| patch(pm(u, 0.0), 1500.0, 256, 0.0, seed).stats())
        .collect();
    let hs = (st.iter().map(|x| x.height_variance).sum::<f64>() / 4.0).sqrt() * 4.0;
    let published = 0.21 * u19_5(u).powi(2) / G;
    assert!(
        (hs / published - 1.0).abs() < 0.07,
        "Hs {hs} vs {published}"
    );
    let tp = 2.0 * PI / (0.877 * G / u19_5(u));
    for x in &st {
        assert!(
            (x.peak_period / tp - 1.0).abs() < 0.1,
            "Tp {} vs {tp}",
            x.peak_period
        );
    }
}

#[test]
fn resolved_slope_variances_match_expectation_upwind_exceeds_crosswind() {
    let st = patch(jonswap(10.0, 1e5, 0.7), 200.0, 256, 0.0, 3).stats();
    let (r, e) = (st.slope_variance, st.expected_slope_variance);
    assert!((r.upwind / e.upwind - 1.0).abs() < 0.05, "{r:?} vs {e:?}");
    assert!(
        (r.crosswind / e.crosswind - 1.0).abs() < 0.05,
        "{r:?} vs {e:?}"
    );
    assert!(r.upwind > 1.2 * r.crosswind, "{r:?}");
}

/// Crest position along the mode's direction from the phase of its Fourier coefficient.
fn crest_shift(p: &OceanPatch, kvec: (f64, f64)) -> f64 {
    let n = p.params().resolution;
    let dx = p.spacing();
    let (mut c, mut s) = (0.0, 0.0);
    for iz in 0..n {
        for ix in 0..n {
            let ph = kvec.0 * ix as f64 * dx + kvec.1 * iz as f64 * dx;
            let h = p.fields().height[iz * n + ix] as f64;
            c += h * ph.cos();
            s += h * ph.sin();
        }
    }
    // h = a cos(k·x − φ): φ = atan2(s, c), the crest lies at distance φ/|k| along k̂.
    s.atan2(c) / kvec.0.hypot(kvec.1)
}

#[test]
fn crests_move_at_the_dispersion_phase_speed() {
    for &depth in &[f64::INFINITY, 5.0] {
        for &(mx, mz) in &[(3i64, 0i64), (0, -4), (2, 2)] {
            let mut s = pm(10.0, 0.0);
            s.depth = depth;
            let mut p = patch(s, 100.0, 64, 0.0, 0);
            p.set_single_mode(mx, mz, 1.0);
            let kv = (mx as f64 * TAU / 100.0, mz as f64 * TAU / 100.0);
            let k = kv.0.hypot(kv.1);
            let c = omega(k, depth) / k;
            let dt = 0.3 * (TAU / k) / c;
            p.update(1.0);
            let x1 = crest_shift(&p, kv);
            p.update(1.0 + dt);
            let x2 = crest_shift(&p, kv);
            let lambda = TAU / k;
            let shift = (x2 - x1 + 0.5 * lambda).rem_euclid(lambda) - 0.5 * lambda;
            let measured = shift / dt;
            assert!(
                (measured / c - 1.0).abs() < 1e-3,
                "depth {depth}: {measured} vs {c}"
            );
        }
    }
}

#[test]
fn waves_travel_downwind() {
    // Waves moving along ê satisfy ∂h/∂t ≈ −c ∂h/∂s: the time change anticorrelates with the
    // slope along the wind.
    for &dir in &[0.5f64, 2.6, -2.0] {
        let mut p = patch(jonswap(10.0, 1e5, dir), 400.0, 128, 0.0, 5);
        p.update(2.0);
        let h1: Vec<f64> = p.fields().height.iter().map(|&v| v as f64).collect();
        let (s, c) = dir.sin_cos();
        let slope: Vec<f64> = p
            .fields()
            .slope_x
            .iter()
            .zip(&p.fields().slope_z)
            .map(|(&x, &z)| x as f64 * c + z as f64 * s)
            .collect();
        p.update(2.05);
        let dh: Vec<f64> = p
            .fields()
            .height
            .iter()
            .zip(&h1)
            .map(|(&a, b)| a as f64 - b)
            .collect();
        let r = corr(&dh, &slope);
        assert!(r < -0.8, "wind {dir}: corr {r}");
    }
}

fn eulerian_skewness(p: &OceanPatch) -> f64 {
    let f = p.fields();
    let w: Vec<f64> = f.jacobian.iter().map(|&j| (j as f64).max(0.0)).collect();
    let ws: f64 = w.iter().sum();
    let m = f
        .height
        .iter()
        .zip(&w)
        .map(|(&h, w)| h as f64 * w)
        .sum::<f64>()
        / ws;
    let m2 = f
        .height
        .iter()
        .zip(&w)
        .map(|(&h, w)| (h as f64 - m).powi(2) * w)
        .sum::<f64>()
        / ws;
    let m3 = f
        .height
        .iter()
        .zip(&w)
        .map(|(&h, w)| (h as f64 - m).powi(3) * w)
        .sum::<f64>()
        / ws;
    m3 / m2.powf(1.5)
}

#[test]
fn positive_choppiness_sharpens_crests() {
    // Single wave: points crowd into the crest (J < 1) and spread in the trough (J > 1).
    let mut p = patch(pm(10.0, 0.0), 100.0, 64, 1.0, 0);
    p.set_single_mode(4, 0, 1.0);
    let f = p.fields();
    let imax = (0..64)
        .max_by(|&a, &b| f.height[a].total_cmp(&f.height[b]))
        .unwrap();
    let imin = (0..64)
        .min_by(|&a, &b| f.height[a].total_cmp(&f.height[b]))
        .unwrap();
    assert!(f.jacobian[imax] < 0.9 && f.jacobian[imin] > 1.1);
    // Crest width (h > 0) in displaced coordinates is less than half a wavelength.
    let xd = |i: usize| i as f64 * p.spacing() + f.disp_x[i % 64] as f64;
    let crest: f64 = (0..64)
        .filter(|&i| f.height[i] > 0.0)
        .map(|i| xd(i + 1) - xd(i))
        .sum();
    assert!(crest < 0.45 * 100.0, "crest width {crest}");
    // Random sea: heights anticorrelate with J, and the Eulerian height skewness is positive.
    let s = jonswap(10.0, 1e5, 0.4);
    let pos = patch(s, 600.0, 256, 1.0, 9);
    let h: Vec<f64> = pos.fields().height.iter().map(|&v| v as f64).collect();
    let j: Vec<f64> = pos.fields().jacobian.iter().map(|&v| v as f64).collect();
    assert!(corr(&h, &j) < -0.3);
    // Same amplitudes, so the Gaussian sampling noise of the skewness cancels in the ordering.
    let sk = |l| eulerian_skewness(&patch(s, 600.0, 256, l, 9));
    let (sp, s0, sn) = (sk(1.0), sk(0.0), sk(-1.0));
    assert!(
        sp > s0 + 0.01 && s0 > sn + 0.01,
        "skewness λ=1 {sp}, 0 {s0}, λ=-1 {sn}"
    );
}

#[test]
fn total_slope_variance_follows_cox_munk() {
    // Resolved (Pierson–Moskowitz, realised) + unresolved (E97 beyond the Nyquist wavenumber)
    // against Cox & Munk (1954), clean surface, within 10 %.
    for &u in &[5.0, 10.0, 15.0] {
        let lp = TAU * G / (0.877 * G / u19_5(u)).powi(2);
        let st = patch(pm(u, 0.0), 5.0 * lp, 512, 0.0, 2).stats();
        let total = st.slope_variance.total() + st.unresolved_slope_variance.total();
        let cm = cox_munk(u12_5(u));
        assert!(
            (total / cm.total() - 1.0).abs() < 0.1,
            "U {u}: {total} vs {}",
            cm.total()
        );
        let expected = st.expected_slope_variance.total() + st.unresolved_slope_variance.total();
        assert!(
            (expected / cm.total() - 1.0).abs() < 0.1,
            "U {u}: {expected}"
        );
    }
}

#[test]
fn animation_loops_and_synthesis_is_deterministic() {
    let s = jonswap(8.0, 5e4, 1.0);
    let params = PatchParams {
        size: 150.0,
        resolution: 64,
        choppiness: 0.7,
        seed: 4,
        loop_period: Some(20.0),
    };
    let mut a = OceanPatch::new(s, params);
    a.update(3.0);
    let h3 = a.fields().height.clone();
    a.update(23.0);
    let hmax = h3.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    let diff = h3
        .iter()
        .zip(&a.fields().height)
        .fold(0.0f32, |m, (x, y)| m.max((x - y).abs()));
    assert!(diff < 1e-4 * hmax, "loop mismatch {diff}");
    let mut b = OceanPatch::new(s, params);
    b.update(3.0);
    assert_eq!(b.fields().height, h3);
    let c = OceanPatch::new(s, PatchParams { seed: 5, ..params });
    assert_ne!(c.fields().height, b.fields().height);
}
