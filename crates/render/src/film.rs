//! The film: reconstruction filters, per-tile accumulation blocks and the developed image.
//!
//! As in Mitsuba 3's `hdrfilm`, each sample is splatted into every pixel whose centre lies within
//! the filter radius, weighted by the filter, and a pixel's value is Σ w·L / Σ w. Blocks are
//! merged in a fixed order, so the image does not depend on how tiles were scheduled.

use crate::fastexp::{exp4, exp_f32};
use glam::{IVec2, UVec2, Vec2, Vec4};
use std::path::Path;

/// A pixel reconstruction filter (Mitsuba's `rfilter`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// 1 inside |x| ≤ radius (Mitsuba: radius 0.5).
    Box { radius: f32 },
    /// max(0, 1 − |x|/radius) (Mitsuba: radius 1).
    Tent { radius: f32 },
    /// A Gaussian of standard deviation `stddev` truncated at 4σ, minus its value there so it
    /// reaches 0 continuously (Mitsuba: stddev 0.5).
    Gaussian { stddev: f32 },
    /// The Mitchell–Netravali cubic of parameters `b`, `c` on |x| < 2 (Mitchell & Netravali
    /// 1988, eq. 8; Mitsuba: B = C = 1/3). Negative lobes sharpen.
    Mitchell { b: f32, c: f32 },
    /// The Catmull–Rom spline: Mitchell–Netravali with B = 0, C = 1/2.
    CatmullRom,
    /// The Lanczos-windowed sinc sinc(x)·sinc(x/lobes) on |x| ≤ lobes (Mitsuba: 3 lobes).
    Lanczos { lobes: u32 },
}

/// Mitchell & Netravali 1988, eq. 8: the cubic of parameters (B, C) at |x| < 2.
#[inline]
fn mitchell_netravali(x: f32, b: f32, c: f32) -> f32 {
    let x = x.abs();
    let (x2, x3) = (x * x, x * x * x);
    let v = if x < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x3 + (-18.0 + 12.0 * b + 6.0 * c) * x2 + (6.0 - 2.0 * b)
    } else if x < 2.0 {
        (-b - 6.0 * c) * x3
            + (6.0 * b + 30.0 * c) * x2
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v / 6.0
}

#[inline]
fn box_weight(x: f32, radius: f32) -> f32 {
    if x.abs() <= radius {
        1.0
    } else {
        0.0
    }
}

#[inline]
fn tent_weight(x: f32, radius: f32) -> f32 {
    (1.0 - x.abs() / radius).max(0.0)
}

#[inline]
fn lanczos_weight(x: f32, lobes: u32) -> f32 {
    let x = x.abs();
    let a = lobes as f32;
    if x < f32::EPSILON {
        1.0
    } else if x > a {
        0.0
    } else {
        let (x1, x2) = (std::f32::consts::PI * x, std::f32::consts::PI * x / a);
        (x1.sin() * x2.sin()) / (x1 * x2)
    }
}

#[inline(always)]
fn gaussian_weight(x: f32, alpha: f32, bias: f32) -> f32 {
    (exp_f32(alpha * x * x) - bias).max(0.0)
}

/// α and the bias of [`gaussian_weight`] for a standard deviation `stddev`.
#[inline(always)]
fn gaussian_constants(stddev: f32) -> (f32, f32) {
    let alpha = -1.0 / (2.0 * stddev * stddev);
    let r = 4.0 * stddev;
    (alpha, exp_f32(alpha * r * r))
}

/// `[weight(first + i − p) for i in 0..N]`, with a length fixed at compile time so that the
/// loop vectorises.
#[inline(always)]
fn row<const N: usize>(first: i32, p: f32, weight: impl Fn(f32) -> f32) -> [f32; N] {
    let mut out = [0f32; N];
    for (i, w) in out.iter_mut().enumerate() {
        *w = weight((first + i as i32) as f32 - p);
    }
    out
}

/// [`row`] of [`gaussian_weight`]s, four exponentials at a time where `N` allows (the same
/// values: [`exp4`] is [`exp_f32`] lane by lane).
#[inline(always)]
fn gaussian_row<const N: usize>(first: i32, p: f32, alpha: f32, bias: f32) -> [f32; N] {
    if !N.is_multiple_of(4) {
        return row(first, p, |x| gaussian_weight(x, alpha, bias));
    }
    let mut out = [0f32; N];
    for (k, chunk) in out.chunks_exact_mut(4).enumerate() {
        let i = (4 * k) as i32;
        let x = Vec4::new(
            (first + i) as f32 - p,
            (first + i + 1) as f32 - p,
            (first + i + 2) as f32 - p,
            (first + i + 3) as f32 - p,
        );
        let w = (exp4(Vec4::splat(alpha) * x * x) - Vec4::splat(bias)).max(Vec4::ZERO);
        chunk.copy_from_slice(&w.to_array());
    }
    out
}

impl Default for Filter {
    fn default() -> Self {
        Filter::Gaussian { stddev: 0.5 }
    }
}

impl Filter {
    /// The largest [`Filter::radius`] a film accepts, in pixels (a sample touches at most
    /// 2·31.5 + 1 = 64 pixels per row).
    pub const MAX_RADIUS: f32 = 31.5;

    /// Half-width of the filter's support, in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box { radius } | Filter::Tent { radius } => radius,
            Filter::Gaussian { stddev } => 4.0 * stddev,
            Filter::Mitchell { .. } | Filter::CatmullRom => 2.0,
            Filter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// `[eval(first + i − p) for i in 0..N]`: the weights of a row of `N` pixels `first`,
    /// `first + 1`, … around a sample at `p` (pixels), the filter's constants computed once.
    #[inline(always)]
    pub fn eval_row<const N: usize>(&self, first: i32, p: f32) -> [f32; N] {
        match *self {
            Filter::Box { radius } => row(first, p, |x| box_weight(x, radius)),
            Filter::Tent { radius } => row(first, p, |x| tent_weight(x, radius)),
            Filter::Gaussian { stddev } => {
                let (alpha, bias) = gaussian_constants(stddev);
                gaussian_row(first, p, alpha, bias)
            }
            Filter::Mitchell { b, c } => row(first, p, |x| mitchell_netravali(x, b, c)),
            Filter::CatmullRom => row(first, p, |x| mitchell_netravali(x, 0.0, 0.5)),
            Filter::Lanczos { lobes } => row(first, p, |x| lanczos_weight(x, lobes)),
        }
    }

    /// [`Self::eval_row`] for the columns (`first.x`, `p.x`) and the rows (`first.y`, `p.y`)
    /// of a splat, the filter's constants computed once for both.
    #[inline(always)]
    pub fn eval_rows<const N: usize>(&self, first: IVec2, p: Vec2) -> ([f32; N], [f32; N]) {
        match *self {
            Filter::Gaussian { stddev } => {
                let (alpha, bias) = gaussian_constants(stddev);
                (
                    gaussian_row(first.x, p.x, alpha, bias),
                    gaussian_row(first.y, p.y, alpha, bias),
                )
            }
            _ => (self.eval_row(first.x, p.x), self.eval_row(first.y, p.y)),
        }
    }

    /// The separable 1-D weight at offset `x` pixels from the sample.
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        match *self {
            Filter::Box { radius } => box_weight(x, radius),
            Filter::Tent { radius } => tent_weight(x, radius),
            Filter::Gaussian { stddev } => {
                let (alpha, bias) = gaussian_constants(stddev);
                gaussian_weight(x, alpha, bias)
            }
            Filter::Mitchell { b, c } => mitchell_netravali(x, b, c),
            Filter::CatmullRom => mitchell_netravali(x, 0.0, 0.5),
            Filter::Lanczos { lobes } => lanczos_weight(x, lobes),
        }
    }
}

/// Film geometry: the full size and the crop window actually rendered.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmSpec {
    /// Full film size in pixels.
    pub size: UVec2,
    /// Top-left pixel of the crop window.
    pub crop_offset: UVec2,
    /// Size of the crop window in pixels.
    pub crop_size: UVec2,
    /// Reconstruction filter.
    pub filter: Filter,
}

impl FilmSpec {
    /// A film rendering all of its `width × height` pixels.
    pub fn new(width: u32, height: u32, filter: Filter) -> Self {
        Self {
            size: UVec2::new(width, height),
            crop_offset: UVec2::ZERO,
            crop_size: UVec2::new(width, height),
            filter,
        }
    }
}

/// Accumulated Σ w·rgb and Σ w over a rectangle of pixels (a tile plus the filter's margin).
#[derive(Clone, Debug)]
pub struct Block {
    /// Top-left pixel of the block in full-film coordinates (may be outside the crop window).
    pub origin: glam::IVec2,
    /// Size in pixels.
    pub size: UVec2,
    /// Weighted linear sRGB and the weight sum (x, y, z, w), per pixel, row-major.
    pub data: Vec<Vec4>,
}

impl Block {
    /// A block covering the pixels [lo, hi) grown by the filter's reach.
    pub fn new(lo: UVec2, hi: UVec2, filter: &Filter) -> Self {
        let margin = (filter.radius() - 0.5).ceil().max(0.0) as i32;
        let origin = lo.as_ivec2() - glam::IVec2::splat(margin);
        let size = (hi - lo) + UVec2::splat(2 * margin as u32);
        Self {
            origin,
            size,
            data: vec![Vec4::ZERO; (size.x * size.y) as usize],
        }
    }

    /// Splats a linear sRGB sample at film position `pos` (pixels, full-film coordinates).
    /// A splat of one pixel (nearly every sample of the default radius-½ box) is inlined into
    /// the caller, with the box weight computed directly; wider splats go through an
    /// out-of-line call.
    #[inline(always)]
    pub fn put(&mut self, pos: Vec2, rgb: [f32; 3], filter: &Filter) {
        let r = filter.radius();
        // Pixel i has its centre at i + 0.5.
        let p = pos - Vec2::splat(0.5) - self.origin.as_vec2();
        // The pixels within the radius, ⌈p − r⌉ = −⌊r − p⌋ to ⌊p + r⌋, clamped to the block while
        // still floats so that the conversions need no saturation (NaN fails the test).
        let x0 = (-(r - p.x).floor()).max(0.0);
        let y0 = (-(r - p.y).floor()).max(0.0);
        let x1 = (p.x + r).floor().min((self.size.x - 1) as f32);
        let y1 = (p.y + r).floor().min((self.size.y - 1) as f32);
        if !(x0 <= x1 && y0 <= y1) {
            return;
        }
        // SAFETY: all four are integers in [0, size) (a block is far smaller than 2³¹ pixels).
        let [x0, y0, x1, y1] = [x0, y0, x1, y1].map(|v| unsafe { v.to_int_unchecked::<i32>() });
        let value = Vec4::new(rgb[0], rgb[1], rgb[2], 1.0);
        if x0 == x1 && y0 == y1 {
            // One pixel: `splat`'s arithmetic with rows of one, without its slices.
            let (wx, wy) = match *filter {
                Filter::Box { radius } => (
                    box_weight(x0 as f32 - p.x, radius),
                    box_weight(y0 as f32 - p.y, radius),
                ),
                _ => {
                    let ([wx], [wy]) = filter.eval_rows::<1>(IVec2::new(x0, y0), p);
                    (wx, wy)
                }
            };
            let i = y0 as usize * self.size.x as usize + x0 as usize;
            if let Some(px) = self.data.get_mut(i) {
                *px += (value * wx) * wy;
            }
            return;
        }
        let first = UVec2::new(x0 as u32, y0 as u32);
        let n = UVec2::new((x1 - x0 + 1) as u32, (y1 - y0 + 1) as u32);
        self.put_wide(first, n, p, value, filter);
    }

    /// [`Block::put`] of a sample that touches more than one pixel (`n` from `first`, block
    /// coordinates), out of line.
    #[inline(never)]
    fn put_wide(&mut self, first: UVec2, n: UVec2, p: Vec2, value: Vec4, filter: &Filter) {
        // Weight arrays just long enough: 1–2 pixels per axis for the box, 4 for the Gaussian,
        // Mitchell and Catmull–Rom, 6 for Lanczos.
        match n.max_element() {
            0..=2 => self.splat::<2>(first, n, p, value, filter),
            3..=4 => self.splat::<4>(first, n, p, value, filter),
            5..=8 => self.splat::<8>(first, n, p, value, filter),
            _ => self.splat_wide(first, n, p, value, filter),
        }
    }

    /// [`Block::splat`] for filters wider than 8 pixels, out of line.
    #[cold]
    #[inline(never)]
    fn splat_wide(&mut self, first: UVec2, n: UVec2, p: Vec2, value: Vec4, filter: &Filter) {
        self.splat::<64>(first, n, p, value, filter);
    }

    /// Adds `value` weighted by the filter to the `n` pixels from `first` (block coordinates),
    /// the sample being at `p`; `N` bounds the weights per row and column.
    #[inline(always)]
    fn splat<const N: usize>(
        &mut self,
        first: UVec2,
        n: UVec2,
        p: Vec2,
        value: Vec4,
        filter: &Filter,
    ) {
        let (wx, wy): ([f32; N], [f32; N]) = filter.eval_rows(first.as_ivec2(), p);
        // The value weighted by each column's weight, then by each row's: one 4-wide
        // multiply-add per pixel.
        let columns: [Vec4; N] = std::array::from_fn(|i| value * wx[i]);
        let stride = self.size.x as usize;
        if n.x as usize == N {
            // Whole rows of N (the Gaussian's usual 4 × 4): fixed-length loops that unroll.
            for (j, &wyj) in wy.iter().enumerate().take(n.y as usize) {
                let start = (first.y as usize + j) * stride + first.x as usize;
                let Some(row) = self.data.get_mut(start..start + N) else {
                    return;
                };
                let row: &mut [Vec4; N] = row.try_into().expect("a slice of length N");
                for (px, &c) in row.iter_mut().zip(&columns) {
                    *px += c * wyj;
                }
            }
            return;
        }
        let (columns, wy) = (
            &columns[..(n.x as usize).min(N)],
            &wy[..(n.y as usize).min(N)],
        );
        for (j, &wyj) in wy.iter().enumerate() {
            let start = (first.y as usize + j) * stride + first.x as usize;
            let Some(row) = self.data.get_mut(start..start + columns.len()) else {
                return;
            };
            for (px, &c) in row.iter_mut().zip(columns) {
                *px += c * wyj;
            }
        }
    }
}

/// A developed image: linear sRGB, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear sRGB values.
    pub pixels: Vec<[f32; 3]>,
}

/// Why an image could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: unsupported image extension (use .exr or .png)")]
    UnsupportedFormat { path: String },
    #[error("{path}: {message}")]
    Io { path: String, message: String },
}

/// The accumulation buffer of the crop window.
#[derive(Clone, Debug)]
pub struct Film {
    /// Geometry and filter.
    pub spec: FilmSpec,
    data: Vec<[f64; 4]>,
}

impl Film {
    /// An empty film.
    pub fn new(spec: FilmSpec) -> Self {
        let n = (spec.crop_size.x * spec.crop_size.y) as usize;
        Self {
            spec,
            data: vec![[0.0; 4]; n],
        }
    }

    /// Adds a block; pixels outside the crop window are dropped.
    pub fn merge(&mut self, block: &Block) {
        let off = self.spec.crop_offset.as_ivec2();
        let cs = self.spec.crop_size.as_ivec2();
        for by in 0..block.size.y as i32 {
            let y = block.origin.y + by - off.y;
            if y < 0 || y >= cs.y {
                continue;
            }
            for bx in 0..block.size.x as i32 {
                let x = block.origin.x + bx - off.x;
                if x < 0 || x >= cs.x {
                    continue;
                }
                let s = block.data[(by * block.size.x as i32 + bx) as usize];
                let d = &mut self.data[(y * cs.x + x) as usize];
                for c in 0..4 {
                    d[c] += f64::from(s[c]);
                }
            }
        }
    }

    /// Σ w·L / Σ w per pixel (black where no sample landed).
    pub fn develop(&self) -> Image {
        let pixels = self
            .data
            .iter()
            .map(|d| {
                if d[3] > 0.0 {
                    [
                        (d[0] / d[3]) as f32,
                        (d[1] / d[3]) as f32,
                        (d[2] / d[3]) as f32,
                    ]
                } else {
                    [0.0; 3]
                }
            })
            .collect();
        Image {
            width: self.spec.crop_size.x,
            height: self.spec.crop_size.y,
            pixels,
        }
    }
}

impl Image {
    /// Mean of each channel.
    pub fn mean(&self) -> [f64; 3] {
        let mut m = [0f64; 3];
        for p in &self.pixels {
            for c in 0..3 {
                m[c] += f64::from(p[c]);
            }
        }
        m.map(|v| v / self.pixels.len().max(1) as f64)
    }

    /// Writes the image; the format follows the extension: `.exr` (linear sRGB, 32-bit float)
    /// or `.png` (sRGB-encoded 8-bit after multiplying by 2^`exposure`).
    pub fn write(&self, path: &Path, exposure: f32) -> Result<(), ImageError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let io = |e: String| ImageError::Io {
            path: path.display().to_string(),
            message: e,
        };
        match ext.as_deref() {
            Some("exr") => {
                let w = self.width as usize;
                // Sequential writing keeps the chunk order, hence the file's bytes, fixed: the
                // parallel writer emits chunks in completion order.
                use exr::prelude::{
                    Image as ExrImage, SpecificChannels, Vec2 as ExrVec2, WritableImage,
                };
                let channels = SpecificChannels::rgb(|p: ExrVec2<usize>| {
                    let v = self.pixels[p.y() * w + p.x()];
                    (v[0], v[1], v[2])
                });
                ExrImage::from_channels((w, self.height as usize), channels)
                    .write()
                    .non_parallel()
                    .to_file(path)
                    .map_err(|e| io(e.to_string()))
            }
            Some("png") => {
                let k = exposure.exp2();
                let bytes: Vec<u8> = self
                    .pixels
                    .iter()
                    .flat_map(|p| {
                        p.map(|v| {
                            (crate::spectrum::color::srgb_encode((v * k).max(0.0)).min(1.0) * 255.0
                                + 0.5) as u8
                        })
                    })
                    .collect();
                image::save_buffer(
                    path,
                    &bytes,
                    self.width,
                    self.height,
                    image::ExtendedColorType::Rgb8,
                )
                .map_err(|e| io(e.to_string()))
            }
            _ => Err(ImageError::UnsupportedFormat {
                path: path.display().to_string(),
            }),
        }
    }

    /// Reads an RGB(A) EXR or Radiance HDR file as linear values (alpha dropped).
    pub fn read(path: &Path) -> Result<Image, ImageError> {
        let io = |e: String| ImageError::Io {
            path: path.display().to_string(),
            message: e,
        };
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("exr") => {
                let img = exr::prelude::read_first_rgba_layer_from_file(
                    path,
                    |res, _| (vec![[0f32; 3]; res.width() * res.height()], res.width()),
                    |(px, w), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                        px[pos.y() * *w + pos.x()] = [r, g, b]
                    },
                )
                .map_err(|e| io(e.to_string()))?;
                let size = img.layer_data.size;
                let (pixels, _) = img.layer_data.channel_data.pixels;
                Ok(Self {
                    width: size.width() as u32,
                    height: size.height() as u32,
                    pixels,
                })
            }
            Some("hdr") => {
                let img = image::open(path)
                    .map_err(|e| io(e.to_string()))?
                    .into_rgb32f();
                let (width, height) = img.dimensions();
                let pixels = img.pixels().map(|p| p.0).collect();
                Ok(Image {
                    width,
                    height,
                    pixels,
                })
            }
            _ => Err(io(
                "unsupported environment map format (use .exr or .hdr)".into()
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters_have_mitsuba_support() {
        assert_eq!(Filter::Box { radius: 0.5 }.eval(0.49), 1.0);
        assert_eq!(Filter::Box { radius: 0.5 }.eval(0.51), 0.0);
        assert!((Filter::Tent { radius: 1.0 }.eval(0.25) - 0.75).abs() < 1e-6);
        let g = Filter::default();
        assert_eq!(g.radius(), 2.0);
        assert_eq!(g.eval(2.0), 0.0);
        assert!(g.eval(0.0) > g.eval(0.5));
    }

    #[test]
    fn cubic_and_lanczos_filters() {
        let mitchell = Filter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0,
        };
        // The BC-splines reproduce constants: Σₖ f(x − k) = 1 for every offset x.
        for f in [
            mitchell,
            Filter::CatmullRom,
            Filter::Mitchell { b: 0.2, c: 0.7 },
        ] {
            assert_eq!(f.radius(), 2.0);
            for x in [0.0f32, 0.1, 0.37, 0.5, 0.93] {
                let sum: f32 = (-3..=3).map(|k| f.eval(x - k as f32)).sum();
                assert!((sum - 1.0).abs() < 1e-5, "{f:?} at {x}: {sum}");
            }
            assert_eq!(f.eval(2.0), 0.0);
        }
        // Mitchell–Netravali (1/3, 1/3): f(0) = 8/9, f(1) = 1/18, a negative lobe beyond 1.
        assert!((mitchell.eval(0.0) - 8.0 / 9.0).abs() < 1e-6);
        assert!((mitchell.eval(1.0) - 1.0 / 18.0).abs() < 1e-6);
        assert!(mitchell.eval(1.5) < 0.0);
        // Catmull–Rom interpolates: 1 at 0, 0 at ±1.
        assert!((Filter::CatmullRom.eval(0.0) - 1.0).abs() < 1e-6);
        assert!(Filter::CatmullRom.eval(1.0).abs() < 1e-6);
        let l = Filter::Lanczos { lobes: 3 };
        assert_eq!((l.radius(), l.eval(0.0)), (3.0, 1.0));
        for k in [1.0f32, 2.0, 3.0] {
            assert!(l.eval(k).abs() < 1e-6 && l.eval(-k).abs() < 1e-6);
        }
        assert!(l.eval(1.5) < 0.0 && l.eval(3.5) == 0.0);
    }

    #[test]
    fn row_weights_equal_pointwise_weights() {
        for f in [
            Filter::Box { radius: 1.5 },
            Filter::Tent { radius: 2.0 },
            Filter::default(),
            Filter::Gaussian { stddev: 1.3 },
            Filter::Mitchell { b: 0.2, c: 0.7 },
            Filter::CatmullRom,
            Filter::Lanczos { lobes: 2 },
        ] {
            for p in [3.5f32, 7.137, 0.01] {
                let first = (p - f.radius()).ceil() as i32;
                let row: [f32; 8] = f.eval_row(first, p);
                for (i, w) in row.iter().enumerate() {
                    let x = (first + i as i32) as f32 - p;
                    assert_eq!(*w, f.eval(x), "{f:?} at {p}, {i}");
                }
            }
        }
    }

    /// The footprint of a splat is the pixels within the radius, as ⌈p − r⌉ … ⌊p + r⌋ with
    /// `f32::ceil`/`floor` give it, near and on pixel boundaries too.
    #[test]
    fn splat_footprint_matches_ceil_and_floor() {
        let f = Filter::Box { radius: 1.5 };
        let mut rng = crate::sampler::Pcg32::new(5, 6);
        for k in 0..20_000 {
            let mut b = Block::new(UVec2::new(8, 8), UVec2::new(40, 40), &f);
            let pos = if k % 2 == 0 {
                Vec2::new(8.0 + 32.0 * rng.uniform(), 8.0 + 32.0 * rng.uniform())
            } else {
                // Exactly on and next to boundaries.
                let q = |u: f32| 8.0 + (u * 64.0).floor() * 0.5;
                Vec2::new(q(rng.uniform()), q(rng.uniform()))
            };
            b.put(pos, [1.0; 3], &f);
            let p = pos - Vec2::splat(0.5) - b.origin.as_vec2();
            let r = f.radius();
            let (x0, x1) = ((p.x - r).ceil() as i32, (p.x + r).floor() as i32);
            let (y0, y1) = ((p.y - r).ceil() as i32, (p.y + r).floor() as i32);
            for y in 0..b.size.y as i32 {
                for x in 0..b.size.x as i32 {
                    let inside = (x0..=x1).contains(&x) && (y0..=y1).contains(&y);
                    let w = b.data[(y as u32 * b.size.x + x as u32) as usize].w;
                    assert_eq!(w != 0.0, inside, "{pos} at ({x}, {y})");
                }
            }
        }
    }

    /// The Gaussian against its definition in f64 with the exact exponential, densely over
    /// and past the support: the weights are within 1e-7 of the peak (measured 7e-8, as f32
    /// rounding of libm's `expf` would give).
    #[test]
    fn gaussian_weights_match_the_exact_gaussian() {
        for stddev in [0.5f32, 0.3, 1.0, 4.0] {
            let f = Filter::Gaussian { stddev };
            let r = f.radius();
            let s = stddev as f64;
            let mut max_err = 0f64;
            let n = 200_000;
            for k in 0..n {
                let x = ((k as f64 / n as f64 * 2.0 - 1.0) * (r as f64 + 1.0)) as f32;
                let x64 = x as f64;
                let exact = ((-x64 * x64 / (2.0 * s * s)).exp() - (-8.0f64).exp()).max(0.0);
                let w = f.eval(x);
                assert!(
                    w >= 0.0 && (x.abs() < r || w == 0.0),
                    "σ {stddev} at {x}: {w}"
                );
                max_err = max_err.max((w as f64 - exact).abs());
            }
            assert!(max_err < 1e-7, "σ {stddev}: {max_err:e}");
            println!("σ {stddev}: max |w − exact| = {max_err:.3e}");
        }
    }

    /// A splat equals the separable product of the row weights, for every filter and sizes
    /// that take both the small and the large weight arrays.
    #[test]
    fn splat_is_the_product_of_row_weights() {
        for f in [
            Filter::Box { radius: 0.5 },
            Filter::Box { radius: 1.5 },
            Filter::Tent { radius: 1.0 },
            Filter::default(),
            Filter::Gaussian { stddev: 2.5 },
            Filter::Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            },
            Filter::CatmullRom,
            Filter::Lanczos { lobes: 3 },
        ] {
            let mut b = Block::new(UVec2::new(16, 16), UVec2::new(48, 48), &f);
            let pos = Vec2::new(30.3, 29.85);
            let rgb = [0.5, 2.0, -1.0];
            b.put(pos, rgb, &f);
            let p = pos - Vec2::splat(0.5) - b.origin.as_vec2();
            let mut touched = 0;
            for y in 0..b.size.y as i32 {
                for x in 0..b.size.x as i32 {
                    let (wx, wy) = (f.eval(x as f32 - p.x), f.eval(y as f32 - p.y));
                    let inside = (x as f32 - p.x).abs() <= f.radius()
                        && (y as f32 - p.y).abs() <= f.radius();
                    let want = if inside {
                        [
                            rgb[0] * wx * wy,
                            rgb[1] * wx * wy,
                            rgb[2] * wx * wy,
                            wx * wy,
                        ]
                    } else {
                        [0.0; 4]
                    };
                    let w = want[3];
                    let got = b.data[(y as u32 * b.size.x + x as u32) as usize].to_array();
                    assert_eq!(got, want, "{f:?} at ({x}, {y})");
                    touched += usize::from(w != 0.0);
                }
            }
            assert!(touched > 0, "{f:?}");
        }
    }

    #[test]
    fn wide_filters_reach_every_pixel_of_their_support() {
        // Radius 16: a sample touches 33 pixels per row.
        let f = Filter::Gaussian { stddev: 4.0 };
        let mut b = Block::new(UVec2::new(20, 20), UVec2::new(21, 21), &f);
        b.put(Vec2::new(20.5, 20.5), [1.0; 3], &f);
        let row = (b.size.y / 2) as usize * b.size.x as usize;
        let touched = (0..b.size.x as usize)
            .filter(|&i| b.data[row + i][3] > 0.0)
            .count();
        assert_eq!(
            touched, 31,
            "columns within 16 px, less the two at exactly 16 where w = 0"
        );
    }

    #[test]
    fn box_splat_hits_one_pixel_and_develop_normalises() {
        let f = Filter::Box { radius: 0.5 };
        let spec = FilmSpec::new(4, 4, f);
        let mut b = Block::new(UVec2::ZERO, UVec2::new(4, 4), &f);
        b.put(Vec2::new(1.3, 2.7), [2.0, 4.0, 6.0], &f);
        b.put(Vec2::new(1.6, 2.2), [4.0, 4.0, 4.0], &f);
        let mut film = Film::new(spec);
        film.merge(&b);
        let img = film.develop();
        assert_eq!(img.pixels[2 * 4 + 1], [3.0, 4.0, 5.0]);
        assert_eq!(img.pixels.iter().filter(|p| p[0] != 0.0).count(), 1);
    }

    #[test]
    fn gaussian_splat_spreads_and_crop_drops() {
        let f = Filter::default();
        let mut spec = FilmSpec::new(8, 8, f);
        spec.crop_offset = UVec2::new(2, 2);
        spec.crop_size = UVec2::new(4, 4);
        let mut b = Block::new(UVec2::new(2, 2), UVec2::new(6, 6), &f);
        assert_eq!(b.origin, glam::IVec2::new(0, 0));
        b.put(Vec2::new(2.5, 2.5), [1.0; 3], &f);
        let mut film = Film::new(spec);
        film.merge(&b);
        let img = film.develop();
        assert_eq!(img.width, 4);
        let lit = img.pixels.iter().filter(|p| p[0] > 0.0).count();
        assert_eq!(lit, 4, "pixels 2..=3 in x and y within radius 2 − ε");
    }

    #[test]
    fn exr_and_png_round_trip() {
        let dir = std::env::temp_dir().join(format!("turbid-film-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let img = Image {
            width: 3,
            height: 2,
            pixels: vec![
                [0.25, 0.5, 1.5],
                [0.0; 3],
                [1.0; 3],
                [0.1; 3],
                [0.2; 3],
                [0.3; 3],
            ],
        };
        let exr = dir.join("a.exr");
        img.write(&exr, 0.0).unwrap();
        assert_eq!(Image::read(&exr).unwrap(), img);
        let png = dir.join("a.png");
        img.write(&png, 0.0).unwrap();
        let back = image::open(&png).unwrap().into_rgb8();
        assert_eq!(back.get_pixel(0, 0).0, [137, 188, 255]);
        assert!(img.write(&dir.join("a.tiff"), 0.0).is_err());
    }
}
