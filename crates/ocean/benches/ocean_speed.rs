//! Speed of turbid-ocean: re-synthesis of a 512² patch at a new time (target < 50 ms) and a
//! 1024² patch synthesized and meshed (target well under 1.5 s with the BVH). The peer is the
//! same work on one rayon thread; the ratio is the parallel speed-up.
//!
//! cargo bench -p turbid-ocean --bench ocean_speed

use std::time::Instant;
use turbid_ocean::{
    DirectionalSpectrum, Jonswap, Mesh, OceanPatch, PatchParams, Spectrum, Spreading,
};

fn sea() -> DirectionalSpectrum {
    let s = Spectrum::Jonswap(Jonswap::new(10.0, 1e5));
    DirectionalSpectrum::new(s, Spreading::Mitsuyasu, 30f64.to_radians())
}

fn params(n: usize, chop: f64) -> PatchParams {
    PatchParams {
        size: 200.0,
        resolution: n,
        choppiness: chop,
        seed: 1,
        loop_period: None,
    }
}

/// Median and minimum in ms of `reps` re-syntheses at new times.
fn resynthesis(n: usize, chop: f64, reps: usize) -> (f64, f64) {
    let mut p = OceanPatch::new(sea(), params(n, chop));
    let mut t: Vec<f64> = (0..reps)
        .map(|i| {
            let t0 = Instant::now();
            p.update(0.37 * (i + 1) as f64);
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[reps / 2], t[0])
}

fn mesh_1024() -> (f64, f64) {
    let t0 = Instant::now();
    let p = OceanPatch::new(sea(), params(1024, 1.0));
    let synth = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = Instant::now();
    let m = Mesh::from_patch(&p, 1);
    let mesh = t1.elapsed().as_secs_f64() * 1e3;
    assert_eq!(m.indices.len(), 2 * 1024 * 1024);
    (synth, mesh)
}

fn main() {
    let threads = rayon::current_num_threads();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    println!("turbid-ocean speed ({threads} rayon threads; peer: the same on 1 thread)");
    for &chop in &[1.0, 0.0] {
        let (med, min) = resynthesis(512, chop, 21);
        let (med1, _) = one.install(|| resynthesis(512, chop, 11));
        println!(
            "512² re-synthesis, λ = {chop}: median {med:.1} ms (min {min:.1}); 1 thread {med1:.1} ms; ratio {:.2}",
            med1 / med
        );
    }
    let (s, m) = mesh_1024();
    let (s1, m1) = one.install(mesh_1024);
    println!(
        "1024² new patch {s:.0} ms + mesh {m:.0} ms = {:.0} ms; 1 thread {:.0} ms; ratio {:.2}",
        s + m,
        s1 + m1,
        (s1 + m1) / (s + m)
    );
}
