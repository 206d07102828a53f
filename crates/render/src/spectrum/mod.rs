//! Spectra: sampled wavelengths, sampled spectral values, spectral distributions and colour.
//!
//! Each camera path carries [`N_WAVELENGTHS`] wavelengths (hero-wavelength sampling, Wilkie et
//! al. 2014): the first is the hero, the others are rotations of it over the visible range,
//! each importance-sampled by the visible-range pdf of pbrt-v4 / Mitsuba 3.

pub mod cie;
pub mod color;
pub mod ior;
pub mod rgb2spec;
mod sampled;
mod spectra;

pub use cie::{CIE_Y_INTEGRAL, LAMBDA_MAX, LAMBDA_MIN};
pub use sampled::{
    sample_visible_wavelength, sample_visible_wavelength_with_pdf, visible_wavelengths_pdf,
    SampledSpectrum, SampledWavelengths, N_WAVELENGTHS,
};
pub use spectra::{blackbody, unbounded_coeffs, PiecewiseLinear, Spectrum, SpectrumError};
