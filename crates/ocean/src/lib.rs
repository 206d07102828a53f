//! turbid-ocean: wind-driven ocean waves as plain data.
//!
//! Directional wave spectra ([`Spectrum`] × [`Spreading`] → [`DirectionalSpectrum`]), FFT
//! synthesis of a periodic patch at time t with choppy displacement, slopes and the Jacobian
//! ([`OceanPatch`]), the slope variance the grid cannot resolve from the unified spectrum of
//! Elfouhaily et al. (1997) ([`Elfouhaily`]), and triangle meshes ([`Mesh`]) with OBJ / PLY
//! writers. Units are metres, seconds and radians; the horizontal plane is (x, z), heights are
//! along y, and the wind direction is an angle from +x toward +z. See docs/ocean.md.

pub mod directional;
pub mod dispersion;
pub mod elfouhaily;
mod fft2;
pub mod mesh;
mod par;
pub mod rng;
pub mod spectrum;
pub mod spreading;
pub mod synthesis;

pub use directional::DirectionalSpectrum;
pub use dispersion::G;
pub use elfouhaily::{cox_munk, u12_5, Elfouhaily, SlopeVariance};
pub use mesh::Mesh;
pub use spectrum::{Jonswap, SeaState, Spectrum};
pub use spreading::Spreading;
pub use synthesis::{Fields, OceanPatch, PatchParams, PatchStats};
