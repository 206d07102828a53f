//! Speed of turbid-mie on the two jobs (plain `main`, run by bench/mie/run.sh):
//!
//! 1. one sphere, x = 1e4, m = 1.33 + 1e-8 i: coefficients + phase function at 1000 angles,
//!    on one core;
//! 2. a population: 40 wavelengths (380–770 nm) × a power law N ∝ r⁻⁴ from 0.01 to 50 µm of
//!    mineral particles (n = 1.55 + 0.001 i) in water (n = 1.33), σs to 1 %, with the ensemble
//!    phase function at 1000 cos θ, on all cores of the rayon pool.
//!
//! `--nodes FILE` writes the job's radius quadrature as JSON so that bench/mie/miepython_job.py
//! can do the same job with miepython.

use std::time::Instant;
use turbid_mie::{
    AngleSet, Complex64 as C64, Population, PopulationOptions, RefractiveIndex, Series,
    SizeDistribution, Species, Sphere,
};

/// The population job of the issue.
pub fn job() -> (Population, Vec<f64>, PopulationOptions) {
    let pop = Population {
        host: RefractiveIndex::Constant(C64::new(1.33, 0.0)),
        species: vec![Species {
            name: "mineral".into(),
            size: SizeDistribution::PowerLaw {
                exponent: 4.0,
                r_min: 0.01,
                r_max: 50.0,
            },
            volume_fraction: 1e-6,
            index: RefractiveIndex::Constant(C64::new(1.55, 1e-3)),
        }],
    };
    let wavelengths: Vec<f64> = (0..40).map(|i| 380.0 + 10.0 * i as f64).collect();
    let opts = PopulationOptions {
        rel_tol: 1e-2,
        phase_nodes: 1000,
        keep_nodes: true,
        ..Default::default()
    };
    (pop, wavelengths, opts)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nodes_path = args
        .iter()
        .position(|a| a == "--nodes")
        .map(|i| args[i + 1].clone());

    // 1. Single sphere, one core (the computation is serial).
    let sphere = Sphere::from_size_parameter(C64::new(1.33, 1e-8), 1e4);
    let deg: Vec<f64> = (0..1000).map(|i| 180.0 * i as f64 / 999.0).collect();
    let angles = AngleSet::from_degrees(&deg);
    let mut series = Series::new();
    let mut p = vec![0.0; deg.len()];
    let mut times = Vec::new();
    for _ in 0..30 {
        let t = Instant::now();
        series.compute(&sphere);
        series.phase(&angles, &mut p);
        times.push(t.elapsed().as_secs_f64());
    }
    let t = Instant::now();
    for _ in 0..10 {
        series.compute(&sphere);
    }
    let t_coef = t.elapsed().as_secs_f64() / 10.0;
    let q = series.cross_sections();
    println!("  of which coefficients aₙ, bₙ: {:.3} ms", 1e3 * t_coef);
    println!(
        "sphere x=1e4 m=1.33+1e-8i, 1000 angles: median {:.3} ms, best {:.3} ms (1 core); qext={:.6} g={:.6}",
        1e3 * median(times.clone()),
        1e3 * times.iter().cloned().fold(f64::INFINITY, f64::min),
        q.q_ext,
        q.g
    );

    // 2. Population job on the rayon pool.
    let (pop, wavelengths, opts) = job();
    let threads = rayon::current_num_threads();
    let _warm = pop.properties_many(&wavelengths[..2], &opts);
    let mut times = Vec::new();
    let mut result = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        result = pop.properties_many(&wavelengths, &opts);
        times.push(t.elapsed().as_secs_f64());
    }
    let evals: usize = result.iter().map(|r| r.species[0].evaluations).sum();
    let nodes: usize = result.iter().map(|r| r.species[0].nodes.len()).sum();
    let worst = result
        .iter()
        .map(|r| r.error_sigma_s / r.sigma_s)
        .fold(0.0, f64::max);
    println!(
        "population 40 λ × power law 0.01–50 µm × 1000 angles: median {:.3} s, best {:.3} s ({threads} threads); \
         {evals} Mie evaluations for σs, {nodes} radius nodes for the phase function, worst σs error estimate {:.2} %",
        median(times.clone()),
        times.iter().cloned().fold(f64::INFINITY, f64::min),
        100.0 * worst
    );
    println!("RUST_POPULATION_SECONDS {:.6}", median(times));

    if let Some(path) = nodes_path {
        let mut s = String::from("{\"n_host\": 1.33, \"n_particle\": [1.55, 0.001], \"phase_nodes\": 1000, \"jobs\": [\n");
        for (i, r) in result.iter().enumerate() {
            let ph = r.phase.as_ref().expect("phase");
            let fmt = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{x:e}"))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            let nodes: Vec<String> = r.species[0]
                .nodes
                .iter()
                .map(|[a, b]| format!("[{a:e},{b:e}]"))
                .collect();
            s += &format!(
                "{{\"wavelength_nm\": {}, \"sigma_s\": {:e}, \"g\": {:e}, \"nodes\": [{}], \"cos_theta\": [{}], \"phase\": [{}]}}{}\n",
                r.wavelength_nm,
                r.sigma_s,
                r.g,
                nodes.join(","),
                fmt(&ph.cos_theta),
                fmt(&ph.values),
                if i + 1 < result.len() { "," } else { "" }
            );
        }
        s += "]}\n";
        std::fs::write(&path, s).expect("write nodes");
        println!("wrote {path}");
    }
}
