//! turbid-render: spectral light transport.
//!
//! Data flows one way: a [`scene::Scene`] and [`render::RenderSettings`] go into
//! [`render::render`], which runs an [`integrator::Integrator`] over the image in parallel
//! and returns a [`film::Film`] of linear sRGB.

pub mod bsdf;
pub mod camera;
pub mod fastexp;
pub mod film;
pub mod geometry;
pub mod integrator;
pub mod light;
pub mod medium;
pub mod meter;
pub mod nested;
pub mod render;
pub mod sampler;
pub mod sampling;
pub mod scene;
pub mod shape;
pub mod spectrum;
pub mod texture;
