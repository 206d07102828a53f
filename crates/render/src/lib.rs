//! turbid-render: spectral light transport.
//!
//! A general spectral Monte Carlo engine: spectra and colour ([`spectrum`]), geometry and the
//! BVH ([`geometry`]), cameras ([`camera`]), BSDFs ([`bsdf`]), lights ([`light`]), samplers
//! ([`sampler`]), integrators ([`integrator`]) and the film ([`film`]). It knows nothing of scene
//! files, water or waves: `turbid-scene` builds a [`Scene`] from those.

pub mod geometry;
pub mod sampler;
pub mod sampling;
pub mod spectrum;
