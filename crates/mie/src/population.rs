//! Populations of particles → bulk scattering properties (lecture slide 14): number densities
//! scaled to a volume fraction, σs = ∫ Cs N dr, σt likewise, the ensemble phase function and g,
//! integrated adaptively over radius with an error estimate; mixtures of species.
//!
//! Units: radii in µm, vacuum wavelengths in nm, coefficients in m⁻¹.

use crate::amplitude::AngleSet;
use crate::distribution::{log_breaks, SizeDistribution};
use crate::index::RefractiveIndex;
use crate::phase::{forward_peaked_grid, TabulatedPhase};
use crate::quadrature::{integrate_adaptive, kronrod_nodes};
use crate::sphere::{Series, Sphere};
use rayon::prelude::*;
use std::f64::consts::PI;

/// One kind of particle: a size distribution, its volume fraction and its index.
#[derive(Clone, Debug, PartialEq)]
pub struct Species {
    /// A name for reports.
    pub name: String,
    /// Shape of the number density over radius.
    pub size: SizeDistribution,
    /// Fraction of the volume the particles occupy, v = 4π/3 ∫ r³ N(r) dr (dimensionless).
    pub volume_fraction: f64,
    /// Refractive index of the particle material.
    pub index: RefractiveIndex,
}

/// A host medium holding a mixture of particle species.
#[derive(Clone, Debug, PartialEq)]
pub struct Population {
    /// Refractive index of the host (its imaginary part is the host's own absorption).
    pub host: RefractiveIndex,
    /// The particle species.
    pub species: Vec<Species>,
}

/// Accuracy and output options of a population computation.
#[derive(Clone, Debug, PartialEq)]
pub struct PopulationOptions {
    /// Relative error allowed in σs of each species (estimate |Kronrod − Gauss| summed).
    pub rel_tol: f64,
    /// Maximum number of radius intervals per species and wavelength.
    pub max_intervals: usize,
    /// Nodes of the tabulated ensemble phase function; 0 for none.
    pub phase_nodes: usize,
    /// Forward-peak width θ₀ (rad) of the phase grid; `None`: 0.5 / the largest size parameter.
    pub theta0: Option<f64>,
    /// Keep the radius nodes and weights of the final quadrature in the result.
    pub keep_nodes: bool,
    /// Length in ln r of the initial intervals of the adaptive integration (refined from there).
    pub initial_step: f64,
}

impl Default for PopulationOptions {
    fn default() -> Self {
        PopulationOptions {
            rel_tol: 1e-3,
            max_intervals: 4000,
            phase_nodes: 0,
            theta0: None,
            keep_nodes: false,
            initial_step: 2.0,
        }
    }
}

/// Bulk properties of one species at one wavelength.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeciesProperties {
    /// Scattering coefficient σs (m⁻¹).
    pub sigma_s: f64,
    /// Extinction coefficient σt (m⁻¹).
    pub sigma_t: f64,
    /// Absorption coefficient of the particles, σt − σs (m⁻¹).
    pub sigma_a: f64,
    /// Scattering-weighted asymmetry parameter.
    pub g: f64,
    /// Error estimate of σs (m⁻¹).
    pub error_sigma_s: f64,
    /// Number of radii at which the Mie series was evaluated.
    pub evaluations: usize,
    /// Final quadrature as (radius µm, weight N(r) dr in µm⁻³), when asked for.
    pub nodes: Vec<[f64; 2]>,
}

/// Bulk properties of a population at one wavelength.
#[derive(Clone, Debug, PartialEq)]
pub struct BulkProperties {
    /// Vacuum wavelength (nm).
    pub wavelength_nm: f64,
    /// Scattering coefficient σs (m⁻¹).
    pub sigma_s: f64,
    /// Absorption coefficient σa of particles and host together (m⁻¹).
    pub sigma_a: f64,
    /// The host's own absorption 4π Im(n_med)/λ (m⁻¹), included in `sigma_a`.
    pub sigma_a_host: f64,
    /// Extinction coefficient σt = σs + σa (m⁻¹).
    pub sigma_t: f64,
    /// Asymmetry parameter of the ensemble phase function.
    pub g: f64,
    /// Error estimate of σs (m⁻¹).
    pub error_sigma_s: f64,
    /// Per-species properties, in the order of `Population::species`.
    pub species: Vec<SpeciesProperties>,
    /// Ensemble phase function, when `phase_nodes > 0`.
    pub phase: Option<TabulatedPhase>,
}

/// µm⁻¹ → m⁻¹.
const PER_UM_TO_PER_M: f64 = 1e6;

impl Population {
    /// Bulk properties at each of `wavelengths_nm`, in parallel over wavelengths.
    pub fn properties_many(
        &self,
        wavelengths_nm: &[f64],
        opts: &PopulationOptions,
    ) -> Vec<BulkProperties> {
        wavelengths_nm
            .par_iter()
            .map(|&w| self.properties(w, opts))
            .collect()
    }

    /// Bulk properties at vacuum wavelength `wavelength_nm` (nm).
    pub fn properties(&self, wavelength_nm: f64, opts: &PopulationOptions) -> BulkProperties {
        let lambda_um = wavelength_nm * 1e-3;
        let n_host = self.host.at(wavelength_nm);
        let mut species = Vec::with_capacity(self.species.len());
        let mut quads = Vec::with_capacity(self.species.len());
        for sp in &self.species {
            let (props, nodes) = species_cross_sections(sp, n_host, lambda_um, opts);
            species.push(props);
            quads.push(nodes);
        }
        let sigma_s: f64 = species.iter().map(|s| s.sigma_s).sum();
        let sigma_a_particles: f64 = species.iter().map(|s| s.sigma_a).sum();
        // Absorption coefficient of the host, 4π κ / λ (e.g. Frisvad et al. 2007, §4).
        let sigma_a_host = 4.0 * PI * n_host.im / lambda_um * PER_UM_TO_PER_M;
        let g = if sigma_s > 0.0 {
            species.iter().map(|s| s.g * s.sigma_s).sum::<f64>() / sigma_s
        } else {
            0.0
        };
        let phase = (opts.phase_nodes > 0).then(|| {
            let x_max = self
                .species
                .iter()
                .map(|s| 2.0 * PI * s.size.support().1 * n_host.norm() / lambda_um)
                .fold(1e-3, f64::max);
            let theta0 = opts.theta0.unwrap_or((0.5 / x_max).min(0.2));
            ensemble_phase(
                self,
                &quads,
                n_host,
                wavelength_nm,
                opts.phase_nodes,
                theta0,
            )
        });
        let error_sigma_s = species.iter().map(|s| s.error_sigma_s).sum();
        if !opts.keep_nodes {
            species.iter_mut().for_each(|s| s.nodes.clear());
        }
        BulkProperties {
            wavelength_nm,
            sigma_s,
            sigma_a: sigma_a_particles + sigma_a_host,
            sigma_a_host,
            sigma_t: sigma_s + sigma_a_particles + sigma_a_host,
            g,
            error_sigma_s,
            species,
            phase,
        }
    }
}

/// σs, σt, g of one species by adaptive GK15 over ln r, and the final nodes (r, N(r) dr).
fn species_cross_sections(
    sp: &Species,
    n_host: num_complex::Complex64,
    lambda_um: f64,
    opts: &PopulationOptions,
) -> (SpeciesProperties, Vec<[f64; 2]>) {
    let scale = sp.volume_fraction / sp.size.volume_moment(); // N(r) = v · shape / (4π/3 ∫ r³ shape dr), slide 14
    let n_particle = sp.index.at(lambda_um * 1e3);
    let mut series = Series::new();
    let mut evaluations = 0;
    // Integrand in t = ln r: dr = r dt. Components: Cs N r, Ct N r, g Cs N r (µm⁻¹ per unit t).
    let mut f = |t: f64| {
        let r = t.exp();
        let w = sp.size.density(r) * scale * r;
        if w == 0.0 {
            return [0.0; 3];
        }
        series.compute(&Sphere {
            radius: r,
            wavelength: lambda_um,
            n_particle,
            n_host,
        });
        evaluations += 1;
        let c = series.cross_sections();
        [c.c_sca * w, c.c_ext * w, c.g * c.c_sca * w]
    };
    let breaks = log_breaks(&sp.size.breakpoints(), opts.initial_step);
    let res = integrate_adaptive(&mut f, &breaks, 0, opts.rel_tol, opts.max_intervals);
    let mut nodes = Vec::with_capacity(15 * res.intervals.len());
    for iv in &res.intervals {
        for (t, w) in kronrod_nodes(iv.a, iv.b) {
            let r = t.exp();
            let weight = w * r * sp.size.density(r) * scale;
            if weight > 0.0 {
                nodes.push([r, weight]);
            }
        }
    }
    let [s, t, gs] = res.value;
    let props = SpeciesProperties {
        sigma_s: s * PER_UM_TO_PER_M,
        sigma_t: t * PER_UM_TO_PER_M,
        sigma_a: (t - s) * PER_UM_TO_PER_M,
        g: if s > 0.0 { gs / s } else { 0.0 },
        error_sigma_s: res.error * PER_UM_TO_PER_M,
        evaluations,
        nodes: nodes.clone(),
    };
    (props, nodes)
}

/// Ensemble phase function Σ ∫ Cs(r) p_r(θ) N(r) dr / σs on the radius nodes of the σs
/// quadrature, in parallel over nodes; Cs p_r = e^{-α}/γ λ²/(2π|n|²) (|S₁|²+|S₂|²)/(4π).
fn ensemble_phase(
    pop: &Population,
    quads: &[Vec<[f64; 2]>],
    n_host: num_complex::Complex64,
    wavelength_nm: f64,
    n: usize,
    theta0: f64,
) -> TabulatedPhase {
    let lambda_um = wavelength_nm * 1e-3;
    let mu = forward_peaked_grid(n, theta0);
    let angles = AngleSet::from_cosines(&mu);
    let jobs: Vec<(usize, [f64; 2])> = quads
        .iter()
        .enumerate()
        .flat_map(|(s, q)| q.iter().map(move |&rw| (s, rw)))
        .collect();
    let factor = lambda_um * lambda_um / (2.0 * PI * n_host.norm_sqr()) / (4.0 * PI);
    let sum = jobs
        .par_iter()
        .fold(
            || (Series::new(), vec![0.0; n]),
            |(mut series, mut acc), &(s, [r, w])| {
                let sp = &pop.species[s];
                let sphere = Sphere {
                    radius: r,
                    wavelength: lambda_um,
                    n_particle: sp.index.at(wavelength_nm),
                    n_host,
                };
                series.compute(&sphere);
                let k = factor * w * series.host_attenuation();
                series.for_each_amplitude(&angles, |i, s1, s2| {
                    acc[i] += k * (s1.norm_sqr() + s2.norm_sqr())
                });
                (series, acc)
            },
        )
        .map(|(_, acc)| acc)
        .reduce(
            || vec![0.0; n],
            |mut a, b| {
                a.iter_mut().zip(&b).for_each(|(x, y)| *x += y);
                a
            },
        );
    TabulatedPhase::from_values(mu, sum)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::cross_sections;
    use num_complex::Complex64 as C64;

    fn water_with(size: SizeDistribution, v: f64) -> Population {
        Population {
            host: RefractiveIndex::Constant(C64::new(1.33, 0.0)),
            species: vec![Species {
                name: "mineral".into(),
                size,
                volume_fraction: v,
                index: RefractiveIndex::Constant(C64::new(1.55, 1e-3)),
            }],
        }
    }

    #[test]
    fn narrow_lognormal_tends_to_monodisperse() {
        // A very narrow distribution of radius r₀ and volume fraction v has N = v/(4π r₀³/3).
        let r0 = 0.8;
        let pop = water_with(
            SizeDistribution::LogNormal {
                r_median: r0,
                sigma: 1e-4,
            },
            1e-6,
        );
        let p = pop.properties(
            500.0,
            &PopulationOptions {
                rel_tol: 1e-8,
                ..Default::default()
            },
        );
        let c = cross_sections(&Sphere {
            radius: r0,
            wavelength: 0.5,
            n_particle: C64::new(1.55, 1e-3),
            n_host: C64::new(1.33, 0.0),
        });
        let number = 1e-6 / (4.0 / 3.0 * PI * r0.powi(3));
        let want = c.c_sca * number * 1e6;
        assert!(
            (p.sigma_s / want - 1.0).abs() < 1e-4,
            "{} {want}",
            p.sigma_s
        );
        assert!((p.g - c.g).abs() < 1e-4);
    }

    #[test]
    fn scales_with_volume_fraction_and_mixes() {
        let size = SizeDistribution::PowerLaw {
            exponent: 4.0,
            r_min: 0.05,
            r_max: 5.0,
        };
        let a = water_with(size.clone(), 1e-6).properties(550.0, &PopulationOptions::default());
        let b = water_with(size.clone(), 3e-6).properties(550.0, &PopulationOptions::default());
        assert!((b.sigma_s / a.sigma_s - 3.0).abs() < 1e-9);
        let mut mix = water_with(size.clone(), 1e-6);
        mix.species.push(Species {
            name: "algae".into(),
            size: SizeDistribution::Gamma {
                r_eff: 2.0,
                v_eff: 0.1,
            },
            volume_fraction: 2e-6,
            index: RefractiveIndex::Constant(C64::new(1.40, 1e-3)),
        });
        let m = mix.properties(550.0, &PopulationOptions::default());
        let s1 = &m.species[1];
        assert!((m.sigma_s - a.sigma_s - s1.sigma_s).abs() < 1e-9 * m.sigma_s);
        assert!((m.g - (a.g * a.sigma_s + s1.g * s1.sigma_s) / m.sigma_s).abs() < 1e-12);
        assert!(m.error_sigma_s <= 1e-3 * m.sigma_s);
    }

    #[test]
    fn error_bound_holds_against_a_tight_reference() {
        let pop = water_with(
            SizeDistribution::PowerLaw {
                exponent: 3.5,
                r_min: 0.01,
                r_max: 50.0,
            },
            1e-6,
        );
        let coarse = pop.properties(
            450.0,
            &PopulationOptions {
                rel_tol: 1e-2,
                ..Default::default()
            },
        );
        let fine = pop.properties(
            450.0,
            &PopulationOptions {
                rel_tol: 1e-6,
                ..Default::default()
            },
        );
        assert!(
            (coarse.sigma_s - fine.sigma_s).abs() <= coarse.error_sigma_s.max(1e-3 * fine.sigma_s)
        );
        assert!((coarse.sigma_s / fine.sigma_s - 1.0).abs() < 1e-2);
    }

    #[test]
    fn host_absorption_is_reported_and_phase_is_consistent() {
        let mut pop = water_with(
            SizeDistribution::LogNormal {
                r_median: 0.5,
                sigma: 0.5,
            },
            1e-5,
        );
        pop.host = RefractiveIndex::Constant(C64::new(1.33, 1e-8));
        let p = pop.properties(
            600.0,
            &PopulationOptions {
                phase_nodes: 1000,
                ..Default::default()
            },
        );
        let want_host = 4.0 * PI * 1e-8 / 0.6e-6;
        assert!((p.sigma_a_host / want_host - 1.0).abs() < 1e-12);
        assert!(p.sigma_a > p.sigma_a_host);
        assert!((p.sigma_t - p.sigma_s - p.sigma_a).abs() < 1e-9 * p.sigma_t);
        let t = p.phase.expect("phase asked for");
        assert!(
            (t.mean_cosine() - p.g).abs() < 2e-3,
            "{} {}",
            t.mean_cosine(),
            p.g
        );
    }

    #[test]
    fn forward_peaked_ensemble_g_0999() {
        // Large soft particles (fat-globule-like, m ≈ 1.01) in water: g ≈ 0.999.
        let pop = Population {
            host: RefractiveIndex::Constant(C64::new(1.33, 0.0)),
            species: vec![Species {
                name: "soft".into(),
                size: SizeDistribution::LogNormal {
                    r_median: 20.0,
                    sigma: 0.3,
                },
                volume_fraction: 1e-5,
                index: RefractiveIndex::Constant(C64::new(1.345, 0.0)),
            }],
        };
        let p = pop.properties(
            500.0,
            &PopulationOptions {
                phase_nodes: 1000,
                ..Default::default()
            },
        );
        assert!(p.g > 0.998, "g = {}", p.g);
        let t = p.phase.expect("phase asked for");
        let gt = t.mean_cosine();
        assert!(
            (gt - p.g).abs() < 0.01 * (1.0 - p.g),
            "table {gt} vs {}",
            p.g
        );
    }
}
