//! Lorenz-Mie theory for homogeneous spheres in a possibly absorbing host.
//!
//! - [`Sphere`] / [`Series`]: one particle → coefficients aₙ, bₙ, [`CrossSections`]
//!   (Qext, Qsca, Qabs, Qback, g), amplitudes S₁, S₂ and the normalised phase function.
//! - [`phase`]: the phase function tabulated on a forward-peaked cos θ grid with its CDF
//!   ([`TabulatedPhase`]), for a renderer's per-wavelength tabulated phase function.
//! - [`population`]: size distributions, volume fractions and mixtures → bulk σs, σa, σt, g and
//!   the ensemble phase function, integrated adaptively over radius with an error bound.
//!
//! Refractive indices are n + i k with k ≥ 0 for absorption (Bohren & Huffman 1983). The size
//! parameter is taken in the host, x = 2π r n_med / λ. The lecture's slides 13–14 give the
//! series; Frisvad, Christensen & Jensen (ACM TOG 26(3), 2007) the absorbing-host formulation.

pub mod amplitude;
pub mod bessel;
pub mod distribution;
pub mod index;
pub mod phase;
pub mod population;
pub mod quadrature;
pub mod sphere;

pub use amplitude::AngleSet;
pub use distribution::SizeDistribution;
pub use index::RefractiveIndex;
pub use num_complex::Complex64;
pub use phase::TabulatedPhase;
pub use population::{BulkProperties, Population, PopulationOptions, Species};
pub use sphere::{cross_sections, CrossSections, Series, Sphere};
