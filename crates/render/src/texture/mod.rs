//! Textures: spatially varying BSDF parameters (Mitsuba 3's `bitmap`, `checkerboard` and
//! `mesh_attribute`), evaluated at a hit's texture coordinates, triangle and barycentrics and
//! the path's sampled wavelengths.
//!
//! Colour texels and vertex colours are upsampled to spectra once, at load, with the
//! Jakob–Hanika sigmoid-polynomial table ([`crate::spectrum::rgb2spec`]); a lookup evaluates
//! the four (bilinear) or one (nearest) stored spectra at the sampled wavelengths and
//! interpolates them, as Mitsuba 3's spectral variants do, and allocates nothing.

pub mod bitmap;
pub mod rgb;

use crate::geometry::TriangleMesh;
use crate::spectrum::rgb2spec::{sigmoid_polynomial, sigmoid_polynomial4, RgbToSpectrumTable};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
pub use bitmap::{Bitmap, BitmapError, FilterType, WrapMode};
use glam::{Affine2, Vec2, Vec3, Vec4};
pub use rgb::{RgbImage, RgbTexture};
use std::sync::Arc;

/// What a texture lookup (and a BSDF that perturbs the shading frame) needs from the hit.
#[derive(Clone, Copy, Debug)]
pub struct ShadingContext<'a> {
    /// Surface texture coordinates (before any texture's `to_uv`).
    pub uv: Vec2,
    /// Triangle index within a mesh (0 for analytic shapes).
    pub prim: u32,
    /// Barycentric coordinates of the hit in its triangle.
    pub bary: [f32; 3],
    /// The mesh hit, for `mesh_attribute` textures (None for analytic shapes).
    pub mesh: Option<&'a TriangleMesh>,
    /// ∂p/∂u in the local shading frame (scene units per unit of u; the frame's tangents
    /// where the surface has no parameterisation), for bump and normal maps.
    pub dpdu: Vec3,
    /// ∂p/∂v in the local shading frame.
    pub dpdv: Vec3,
    /// The geometric normal in the local shading frame (unit).
    pub ng: Vec3,
}

impl Default for ShadingContext<'_> {
    /// uv (0, 0) on a flat, unit-parameterised surface whose shading frame is its own.
    fn default() -> Self {
        Self {
            uv: Vec2::ZERO,
            prim: 0,
            bary: [0.0; 3],
            mesh: None,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            ng: Vec3::Z,
        }
    }
}

impl ShadingContext<'_> {
    /// A context at texture coordinates `uv` alone (no mesh).
    pub fn at_uv(uv: Vec2) -> Self {
        Self {
            uv,
            ..Self::default()
        }
    }
}

/// One RGB value upsampled to a spectrum: `scale` · S(c₀λ² + c₁λ + c₂), with the luminance of
/// the RGB value for scalar use (roughness, weights).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texel {
    /// Sigmoid-polynomial coefficients (λ in nm).
    pub coeffs: [f32; 3],
    /// Scale of the sigmoid (1 for RGB values in [0, 1]; 2·max otherwise, as pbrt-v4's
    /// `RGBUnboundedSpectrum`).
    pub scale: f32,
    /// Luminance (Y of linear sRGB) of the value.
    pub luminance: f32,
}

impl Texel {
    /// Upsamples linear sRGB `rgb` (non-negative; NaN read as 0).
    pub fn from_rgb(rgb: [f32; 3]) -> Self {
        let rgb = rgb.map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 });
        let m = rgb[0].max(rgb[1]).max(rgb[2]);
        let scale = if m <= 1.0 { 1.0 } else { 2.0 * m };
        let coeffs = RgbToSpectrumTable::srgb().coefficients(rgb.map(|v| v / scale));
        Self {
            coeffs,
            scale,
            luminance: crate::spectrum::color::luminance(rgb),
        }
    }

    /// The spectrum at one wavelength (nm).
    #[inline]
    pub fn eval(&self, lambda: f32) -> f32 {
        self.scale * sigmoid_polynomial(self.coeffs, lambda)
    }

    /// The spectrum at the path's wavelengths.
    #[inline]
    pub fn sample(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        let s = sigmoid_polynomial4(self.coeffs, Vec4::from_array(wl.lambda));
        SampledSpectrum((Vec4::splat(self.scale) * s).to_array())
    }
}

/// Which per-mesh colour a `mesh_attribute` texture reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshAttribute {
    /// `vertex_color`: interpolated over the triangle with the hit's barycentrics.
    VertexColor,
    /// `face_color`: one colour per triangle.
    FaceColor,
}

/// A spectral texture (Mitsuba's `<texture>` on a colour parameter, or a plain spectrum).
#[derive(Clone, Debug)]
pub enum Texture {
    /// The same spectrum everywhere.
    Constant(Spectrum),
    /// An image (shared between the BSDFs that refer to it).
    Bitmap(Arc<Bitmap>),
    /// Two values (spectra or textures) in a checker pattern of 2 × 2 squares per unit of
    /// (transformed) uv.
    Checkerboard(Box<Checkerboard>),
    /// A colour stored with the mesh (PLY `vertex_color` / `face_color`); black on shapes
    /// without it.
    MeshAttribute(MeshAttribute),
}

/// Mitsuba's `checkerboard`.
#[derive(Clone, Debug)]
pub struct Checkerboard {
    /// The value where both fractional coordinates are on the same side of ½.
    pub color0: Texture,
    /// The value elsewhere.
    pub color1: Texture,
    /// Surface uv → pattern uv (the nested textures see the surface's own uv, as Mitsuba's).
    pub to_uv: Affine2,
}

impl Checkerboard {
    /// The colour texture that applies at the hit when a spectrum is looked up.
    #[inline]
    fn at(&self, ctx: &ShadingContext) -> &Texture {
        if checker_is_color0(&self.to_uv, ctx.uv) {
            &self.color0
        } else {
            &self.color1
        }
    }

    /// The colour texture that applies at the hit when a scalar is looked up: the other
    /// square's. Mitsuba 3.9.1's `checkerboard` tests `mask.x == mask.y` for `color0` in `eval`
    /// but `mask.x != mask.y` in `eval_1`, which every scalar parameter (roughness, blend
    /// weight, opacity, the `principled` factors) reads; checked with pip Mitsuba: at
    /// uv = (0.25, 0.25) `eval` gives color0 and `eval_1` color1.
    #[inline]
    fn at_float(&self, ctx: &ShadingContext) -> &Texture {
        if checker_is_color0(&self.to_uv, ctx.uv) {
            &self.color1
        } else {
            &self.color0
        }
    }
}

impl From<Spectrum> for Texture {
    fn from(s: Spectrum) -> Self {
        Texture::Constant(s)
    }
}

/// Mitsuba's checkerboard test: true where `color0` applies.
#[inline]
fn checker_is_color0(to_uv: &Affine2, uv: Vec2) -> bool {
    let p = to_uv.transform_point2(uv);
    let f = p - p.floor();
    (f.x > 0.5) == (f.y > 0.5)
}

impl Texture {
    /// The texture's spectrum at the hit and the path's wavelengths.
    #[inline]
    pub fn sample(&self, ctx: &ShadingContext, wl: &SampledWavelengths) -> SampledSpectrum {
        // The constant case inline at the BSDF; the others (larger, recursive) behind a call.
        match self {
            Texture::Constant(s) => s.sample(wl),
            _ => self.sample_varying(ctx, wl),
        }
    }

    /// [`Texture::sample`] of the textures that vary over the surface.
    fn sample_varying(&self, ctx: &ShadingContext, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Texture::Constant(s) => s.sample(wl),
            Texture::Bitmap(b) => b.sample(ctx.uv, wl),
            Texture::Checkerboard(c) => c.at(ctx).sample(ctx, wl),
            Texture::MeshAttribute(a) => match ctx.mesh.and_then(|m| m.colors.as_ref()) {
                Some(c) => c.sample(*a, ctx.prim, ctx.bary, wl),
                None => SampledSpectrum::zero(),
            },
        }
    }

    /// A scalar value at the hit (a bitmap's luminance; a spectrum's value at 550 nm; a
    /// checkerboard's squares swapped, as Mitsuba's `eval_1`).
    #[inline]
    pub fn eval_float(&self, ctx: &ShadingContext) -> f32 {
        match self {
            Texture::Constant(s) => s.eval(550.0),
            Texture::Bitmap(b) => b.eval_float(ctx.uv),
            Texture::Checkerboard(c) => c.at_float(ctx).eval_float(ctx),
            Texture::MeshAttribute(a) => match ctx.mesh.and_then(|m| m.colors.as_ref()) {
                Some(c) => c.luminance(*a, ctx.prim, ctx.bary),
                None => 0.0,
            },
        }
    }

    /// [`Texture::eval_float`] clamped to [0, 1], NaN read as 0: a weight or opacity as
    /// Mitsuba's `blendbsdf` and `mask` take it.
    #[inline]
    pub fn eval_unit(&self, ctx: &ShadingContext) -> f32 {
        let v = self.eval_float(ctx);
        if v.is_nan() {
            0.0
        } else {
            v.clamp(0.0, 1.0)
        }
    }

    /// ∂/∂(u, v) of [`Texture::eval_float`] in surface texture coordinates (Mitsuba's
    /// `eval_1_grad`): a bilinear bitmap's exact derivative; zero for the piecewise constant
    /// textures (constants, checkerboards, nearest-filtered bitmaps, mesh colours).
    #[inline]
    pub fn eval_float_grad(&self, ctx: &ShadingContext) -> Vec2 {
        match self {
            Texture::Bitmap(b) => b.eval_float_grad(ctx.uv),
            Texture::Constant(_) | Texture::Checkerboard { .. } | Texture::MeshAttribute(_) => {
                Vec2::ZERO
            }
        }
    }

    /// The spectrum itself when the texture does not vary over the surface.
    pub fn as_constant(&self) -> Option<&Spectrum> {
        match self {
            Texture::Constant(s) => Some(s),
            _ => None,
        }
    }

    /// A representative spectrum of the texture's mean (Mitsuba's `Texture::mean`, used to
    /// weight lobes chosen at construction): the constant, the checkerboard's average of its
    /// two values, or the mean texel colour.
    pub fn mean_spectrum(&self) -> Spectrum {
        match self {
            Texture::Constant(s) => s.clone(),
            Texture::Bitmap(b) => {
                let t = b.mean_texel();
                Spectrum::RgbUnbounded {
                    coeffs: t.coeffs,
                    scale: t.scale,
                }
            }
            Texture::Checkerboard(c) => Spectrum::Constant(
                0.5 * (c.color0.mean_spectrum().luminance_mean()
                    + c.color1.mean_spectrum().luminance_mean()),
            ),
            Texture::MeshAttribute(_) => Spectrum::Constant(0.5),
        }
    }
}

/// Per-vertex or per-face colours of a mesh, upsampled at load.
#[derive(Clone, Debug, Default)]
pub struct MeshColors {
    /// One texel per vertex (empty when the mesh has none).
    pub vertex: Vec<Texel>,
    /// One texel per triangle (empty when the mesh has none).
    pub face: Vec<Texel>,
    /// Vertex indices of each triangle (a copy of the mesh's, for interpolation).
    indices: Vec<[u32; 3]>,
}

impl MeshColors {
    /// Upsamples linear RGB vertex and face colours (either list may be empty).
    pub fn new(vertex_rgb: &[[f32; 3]], face_rgb: &[[f32; 3]], indices: &[[u32; 3]]) -> Self {
        Self {
            vertex: vertex_rgb.iter().map(|&c| Texel::from_rgb(c)).collect(),
            face: face_rgb.iter().map(|&c| Texel::from_rgb(c)).collect(),
            indices: indices.to_vec(),
        }
    }

    fn sample(
        &self,
        a: MeshAttribute,
        prim: u32,
        b: [f32; 3],
        wl: &SampledWavelengths,
    ) -> SampledSpectrum {
        match a {
            MeshAttribute::FaceColor => self
                .face
                .get(prim as usize)
                .map_or(SampledSpectrum::zero(), |t| t.sample(wl)),
            MeshAttribute::VertexColor => match self.indices.get(prim as usize) {
                Some(tri) if !self.vertex.is_empty() => {
                    let mut s = SampledSpectrum::zero();
                    for k in 0..3 {
                        s += self.vertex[tri[k] as usize].sample(wl) * b[k];
                    }
                    s
                }
                _ => SampledSpectrum::zero(),
            },
        }
    }

    fn luminance(&self, a: MeshAttribute, prim: u32, b: [f32; 3]) -> f32 {
        match a {
            MeshAttribute::FaceColor => self.face.get(prim as usize).map_or(0.0, |t| t.luminance),
            MeshAttribute::VertexColor => match self.indices.get(prim as usize) {
                Some(tri) if !self.vertex.is_empty() => (0..3)
                    .map(|k| self.vertex[tri[k] as usize].luminance * b[k])
                    .sum(),
                _ => 0.0,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wl() -> SampledWavelengths {
        SampledWavelengths::sample_visible(0.37)
    }

    /// Mitsuba's checkerboard: color0 where both fractional parts are on the same side of ½.
    #[test]
    fn checkerboard_pattern() {
        let t = Texture::Checkerboard(Box::new(Checkerboard {
            color0: Spectrum::Constant(0.4).into(),
            color1: Spectrum::Constant(0.2).into(),
            to_uv: Affine2::from_scale(Vec2::splat(2.0)),
        }));
        let at = |u: f32, v: f32| t.sample(&ShadingContext::at_uv(Vec2::new(u, v)), &wl())[0];
        // Scale 2: the pattern repeats every ½ of the surface's uv.
        assert_eq!(at(0.1, 0.1), 0.4);
        assert_eq!(at(0.3, 0.1), 0.2);
        assert_eq!(at(0.1, 0.3), 0.2);
        assert_eq!(at(0.3, 0.3), 0.4);
        assert_eq!(at(0.6, 0.1), 0.4);
        assert_eq!(at(-0.1, 0.1), 0.2);
        // The scalar lookup swaps the squares, as Mitsuba 3.9.1's `eval_1` (pip Mitsuba, this
        // board: `eval_1` 0.4 at uv (0.3, 0.1) and 0.2 at (0.1, 0.1), where `eval` gives 0.2
        // and 0.4).
        let at_float = |u: f32, v: f32| t.eval_float(&ShadingContext::at_uv(Vec2::new(u, v)));
        assert_eq!(at_float(0.3, 0.1), 0.4);
        assert_eq!(at_float(0.1, 0.1), 0.2);
    }

    /// `to_uv` maps the surface's uv before the pattern: a translation by ¼ and a rotation by
    /// 90° move the squares accordingly; the nested colour textures see the surface's uv.
    #[test]
    fn checkerboard_to_uv_and_nested_colours() {
        let ctx = |u: f32, v: f32| ShadingContext::at_uv(Vec2::new(u, v));
        let inner = Texture::Checkerboard(Box::new(Checkerboard {
            color0: Spectrum::Constant(0.9).into(),
            color1: Spectrum::Constant(0.7).into(),
            to_uv: Affine2::from_scale(Vec2::splat(4.0)),
        }));
        let shifted = Texture::Checkerboard(Box::new(Checkerboard {
            color0: inner.clone(),
            color1: Spectrum::Constant(0.2).into(),
            to_uv: Affine2::from_translation(Vec2::new(0.25, 0.0)),
        }));
        let wl = wl();
        // (0.1, 0.1) → (0.35, 0.1): color0, the inner board at (0.1, 0.1)·4 = (0.4, 0.4): 0.9.
        assert_eq!(shifted.sample(&ctx(0.1, 0.1), &wl)[0], 0.9);
        // (0.3, 0.1) → (0.55, 0.1): color1.
        assert_eq!(shifted.sample(&ctx(0.3, 0.1), &wl)[0], 0.2);
        // Scalar lookups swap the squares of both boards (pip Mitsuba's `eval_1` of this
        // nesting: 0.7 at (0.3, 0.1), 0.2 at (0.1, 0.1) and (0.2, 0.05)): (0.3, 0.1) → (0.55,
        // 0.1) gives color0, the inner board at (1.2, 0.4) its color1.
        assert_eq!(shifted.eval_float(&ctx(0.3, 0.1)), 0.7);
        assert_eq!(shifted.eval_float(&ctx(0.1, 0.1)), 0.2);
        assert_eq!(shifted.eval_float(&ctx(0.2, 0.05)), 0.2);
        // (0.2, 0.05) → (0.45, 0.05): color0; the inner board at (0.8, 0.2): 0.7.
        assert_eq!(shifted.sample(&ctx(0.2, 0.05), &wl)[0], 0.7);
        let rotated = Texture::Checkerboard(Box::new(Checkerboard {
            color0: Spectrum::Constant(0.4).into(),
            color1: Spectrum::Constant(0.2).into(),
            to_uv: Affine2::from_angle(std::f32::consts::FRAC_PI_2),
        }));
        // A rotation by 90°: (u, v) → (−v, u); (0.1, 0.3) → (−0.3, 0.1), fractional (0.7, 0.1).
        assert_eq!(rotated.sample(&ctx(0.1, 0.3), &wl)[0], 0.2);
        // (0.3, 0.7) → (−0.7, 0.3), fractional (0.3, 0.3): color0 (unrotated it is color1).
        assert_eq!(rotated.sample(&ctx(0.3, 0.7), &wl)[0], 0.4);
        // The mean of nested colours: half of each board's mean.
        let m = shifted.mean_spectrum().eval(550.0);
        assert!((m - 0.5 * (0.8 + 0.2)).abs() < 1e-6, "{m}");
    }

    /// A grey texel is the constant spectrum; a red one peaks at long wavelengths.
    #[test]
    fn texels_upsample_rgb() {
        let g = Texel::from_rgb([0.25; 3]);
        for l in [400.0, 550.0, 700.0] {
            assert!((g.eval(l) - 0.25).abs() < 1e-3, "{}", g.eval(l));
        }
        let r = Texel::from_rgb([0.8, 0.1, 0.1]);
        assert!(r.eval(650.0) > 0.6 && r.eval(450.0) < 0.2);
        let bright = Texel::from_rgb([3.0, 3.0, 3.0]);
        assert!((bright.eval(550.0) - 3.0).abs() < 1e-2);
        assert!((bright.luminance - 3.0).abs() < 1e-5);
    }

    /// A texel's four-lane `sample` gives its `eval` bit for bit.
    #[test]
    fn texel_sample_matches_eval() {
        let mut rng = crate::sampler::Pcg32::new(3, 9);
        for rgb in [
            [0.0; 3],
            [1.0; 3],
            [0.2, 0.5, 0.9],
            [4.0, 0.5, 0.0],
            [0.63, 0.065, 0.05],
        ] {
            let t = Texel::from_rgb(rgb);
            for _ in 0..2000 {
                let wl = SampledWavelengths::sample_visible(rng.uniform());
                let s = t.sample(&wl);
                for i in 0..4 {
                    assert_eq!(s[i].to_bits(), t.eval(wl.lambda[i]).to_bits(), "{rgb:?}");
                }
            }
        }
    }

    #[test]
    fn mesh_colors_interpolate() {
        let c = MeshColors::new(&[[0.2; 3], [0.4; 3], [0.6; 3]], &[[0.9; 3]], &[[0, 1, 2]]);
        let wl = wl();
        let v = c.sample(MeshAttribute::VertexColor, 0, [0.5, 0.25, 0.25], &wl)[0];
        assert!((v - 0.35).abs() < 1e-3, "{v}");
        let f = c.sample(MeshAttribute::FaceColor, 0, [0.5, 0.25, 0.25], &wl)[0];
        assert!((f - 0.9).abs() < 1e-3, "{f}");
        assert!(c
            .sample(MeshAttribute::FaceColor, 5, [1.0, 0.0, 0.0], &wl)
            .is_black());
    }
}
