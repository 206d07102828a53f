//! Light sources (Mitsuba's emitters) and their sampling.

mod emission;
mod sunsky;
pub use emission::EmissionSample;
pub use sunsky::{
    air_mass, astm_g173, astm_g173_at, sun_direction_local, sun_irradiance, sun_position,
    sun_transmittance, SunSky, SunSkyParams, SunTime, HW_CHANNELS, HW_LAMBDA0, HW_STEP,
    SUN_APERTURE_DEG,
};

use crate::geometry::{Frame, Transform};
use crate::sampling::{uniform_sphere, Distribution2D, UNIFORM_SPHERE_PDF};
use crate::shape::{Shape, ShapeSample};
use crate::spectrum::rgb2spec::sigmoid_polynomial4;
use crate::spectrum::{
    cie, color, unbounded_coeffs, SampledSpectrum, SampledWavelengths, Spectrum,
};
use crate::texture::{ShadingContext, Texture};
use glam::{Mat3, Vec2, Vec3};
use std::f32::consts::PI;

/// A light source.
#[derive(Clone, Debug)]
pub enum Light {
    /// Emission from the front side of a shape (Mitsuba's `area`), radiance in W·m⁻²·sr⁻¹·nm⁻¹.
    Area { shape: u32, radiance: Spectrum },
    /// An isotropic point source of `intensity` (W·sr⁻¹·nm⁻¹).
    Point { position: Vec3, intensity: Spectrum },
    /// A spot light along the local +z of `frame` at `position`: full intensity inside
    /// `beam_width`, falling off linearly in angle to 0 at `cutoff` (radians), optionally
    /// modulated by a texture projected through the cone (Mitsuba's `texture`).
    Spot {
        position: Vec3,
        frame: Frame,
        intensity: Spectrum,
        cutoff: f32,
        beam_width: f32,
        texture: Option<Box<SpotTexture>>,
    },
    /// Parallel light travelling along `direction` (unit) with `irradiance` (W·m⁻²·nm⁻¹) on a
    /// surface facing it.
    Directional {
        direction: Vec3,
        irradiance: Spectrum,
    },
    /// Uniform radiance from every direction (Mitsuba's `constant`).
    Constant { radiance: Spectrum },
    /// A latitude-longitude environment map (Mitsuba's `envmap`).
    Envmap(Box<Envmap>),
    /// The Hošek–Wilkie sky and the sun (Mitsuba's `sunsky`).
    SunSky(Box<SunSky>),
}

/// The texture of a spot light (Mitsuba's `spot` `texture`): the image spans the square of
/// directions whose tangent reaches tan(cutoff) along the spot's local x and y.
#[derive(Clone, Debug)]
pub struct SpotTexture {
    /// The image (or any texture) looked up at the projected uv.
    pub texture: Texture,
    /// World → spot-local linear map (the inverse of the emitter's `to_world`).
    pub to_local: Mat3,
    /// tan(cutoff).
    pub uv_factor: f32,
}

impl SpotTexture {
    /// A texture over a spot of `cutoff` (radians) whose local frame is mapped to the world by
    /// the linear part `to_world` (None if it is singular).
    pub fn new(texture: Texture, to_world: Mat3, cutoff: f32) -> Option<Self> {
        let det = to_world.determinant();
        if !(det.abs() > 0.0 && det.is_finite()) {
            return None;
        }
        Some(Self {
            texture,
            to_local: to_world.inverse(),
            uv_factor: cutoff.tan(),
        })
    }

    /// Texture coordinates of the emission direction `d` (world, any length): Mitsuba's
    /// `direction_to_uv`, (½ + ½ x/(z tan cutoff), ½ + ½ y/(z tan cutoff)) in the local frame.
    #[inline]
    pub fn uv(&self, d: Vec3) -> Vec2 {
        let l = self.to_local * d;
        let k = 0.5 / (l.z * self.uv_factor);
        Vec2::new(0.5 + l.x * k, 0.5 + l.y * k)
    }

    /// The texture's factor on the intensity emitted along `d` (world).
    #[inline]
    pub fn eval(&self, d: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        self.texture.sample(&ShadingContext::at_uv(self.uv(d)), wl)
    }
}

/// The factor of an optional spot texture (one where there is none).
#[inline]
pub(crate) fn spot_texture_factor(
    t: &Option<Box<SpotTexture>>,
    d: Vec3,
    wl: &SampledWavelengths,
) -> SampledSpectrum {
    match t {
        None => SampledSpectrum::one(),
        Some(t) => t.eval(d, wl),
    }
}

/// A sampled light direction at a reference point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the reference point towards the light.
    pub wi: Vec3,
    /// Distance to the sampled point (infinite for lights at infinity).
    pub dist: f32,
    /// Radiance (or intensity / distance², or irradiance, for delta lights) arriving along `wi`.
    pub value: SampledSpectrum,
    /// Solid-angle density of `wi` (the probability 1 for delta lights), selection not included.
    pub pdf: f32,
    /// The light is a Dirac delta in position or direction (no MIS).
    pub delta: bool,
}

/// Scene extent that lights at infinity need (to place directional and environment samples).
#[derive(Clone, Copy, Debug)]
pub struct SceneSphere {
    /// Centre of the scene's bounding sphere.
    pub center: Vec3,
    /// Radius of the scene's bounding sphere.
    pub radius: f32,
}

/// A latitude-longitude environment map, importance-sampled by luminance.
#[derive(Clone, Debug)]
pub struct Envmap {
    width: usize,
    height: usize,
    /// Per texel: sigmoid-polynomial coefficients and scale of an RGB illuminant (× D65).
    texels: Vec<([f32; 3], f32)>,
    scale: f32,
    to_world: Transform,
    distribution: Distribution2D,
    mean_luminance: f32,
}

impl Envmap {
    /// An environment map from linear sRGB texels (row-major, top row = +y), times `scale`,
    /// oriented by `to_world`. Texels must be finite and non-negative.
    pub fn new(
        width: usize,
        height: usize,
        rgb: &[[f32; 3]],
        scale: f32,
        to_world: Transform,
    ) -> Self {
        let texels: Vec<([f32; 3], f32)> = rgb
            .iter()
            .map(|&c| unbounded_coeffs(c.map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 })))
            .collect();
        let lum: Vec<f32> = rgb.iter().map(|&c| color::luminance(c).max(0.0)).collect();
        let mut mean = 0.0f64;
        let mut func = vec![0f32; width * height];
        for y in 0..height {
            let sin_theta = ((y as f32 + 0.5) / height as f32 * PI).sin();
            for x in 0..width {
                // Bilinear lookups reach the neighbours: take their maximum so the pdf is
                // positive wherever the interpolated map is.
                let mut m = 0f32;
                for dy in -1i64..=1 {
                    let yy = (y as i64 + dy).clamp(0, height as i64 - 1) as usize;
                    for dx in -1i64..=1 {
                        let xx = (x as i64 + dx).rem_euclid(width as i64) as usize;
                        m = m.max(lum[yy * width + xx]);
                    }
                }
                func[y * width + x] = m * sin_theta;
                mean += f64::from(lum[y * width + x] * sin_theta);
            }
        }
        let mean_luminance =
            (mean / (width * height) as f64 * std::f64::consts::FRAC_PI_2) as f32 * scale;
        let floor = func.iter().fold(0f32, |a, &b| a.max(b)) * 1e-4;
        let func: Vec<f32> = func.iter().map(|&v| v.max(floor).max(1e-12)).collect();
        Self {
            width,
            height,
            texels,
            scale,
            to_world,
            distribution: Distribution2D::new(&func, width, height),
            mean_luminance,
        }
    }

    /// Radiance arriving from world direction `d` (unit). As Mitsuba 3's `envmap`: texel
    /// columns sit at u = (i + ½)/W (periodic), rows at v = j/(H − 1) (row 0 at the zenith),
    /// and the normalised spectra and the scales are interpolated bilinearly each on their own
    /// before they are multiplied.
    pub fn eval(&self, d: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let uv = self.direction_to_uv(self.to_world.inv.transform_vector3(d).normalize());
        let x = uv.x * self.width as f32 - 0.5;
        let y = (uv.y * (self.height - 1) as f32).clamp(0.0, (self.height - 1) as f32);
        let x0 = x.floor();
        let y0 = y.floor().min((self.height - 2) as f32);
        let (fx, fy) = (x - x0, y - y0);
        let xa = (x0 as i64).rem_euclid(self.width as i64) as usize;
        let xb = (xa + 1) % self.width;
        let (ya, yb) = (y0 as usize, y0 as usize + 1);
        let w = [
            (1.0 - fx) * (1.0 - fy),
            fx * (1.0 - fy),
            (1.0 - fx) * fy,
            fx * fy,
        ];
        let mut scale = 0.0;
        let lambda = glam::Vec4::from_array(wl.lambda);
        let mut s = SampledSpectrum::zero();
        for (k, (x, y)) in [(xa, ya), (xb, ya), (xa, yb), (xb, yb)]
            .into_iter()
            .enumerate()
        {
            let (c, sc) = self.texels[y * self.width + x];
            scale += w[k] * sc;
            s += SampledSpectrum(sigmoid_polynomial4(c, lambda).to_array()) * w[k];
        }
        s * SampledSpectrum(cie::d65_4(lambda).to_array()) * (scale * self.scale)
    }
    /// Mitsuba 3's mapping: u = atan2(x, −z)/2π, v = acos(y)/π in the map's local frame.
    fn direction_to_uv(&self, d: Vec3) -> Vec2 {
        let mut u = d.x.atan2(-d.z) * (0.5 / PI);
        if u < 0.0 {
            u += 1.0;
        }
        Vec2::new(u, d.y.clamp(-1.0, 1.0).acos() / PI)
    }

    fn uv_to_direction(&self, uv: Vec2) -> (Vec3, f32) {
        let (phi, theta) = (uv.x * 2.0 * PI, uv.y * PI);
        let (st, ct) = theta.sin_cos();
        let local = Vec3::new(phi.sin() * st, ct, -phi.cos() * st);
        (self.to_world.vector(local).normalize(), st)
    }

    /// Samples a direction proportional to (a bound of) luminance; returns it and its density.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let (d, sin_theta) = self.uv_to_direction(uv);
        if sin_theta <= 0.0 || pdf_uv <= 0.0 {
            return None;
        }
        Some((d, pdf_uv / (2.0 * PI * PI * sin_theta)))
    }

    /// Density of [`Self::sample`] for world direction `d`.
    pub fn pdf(&self, d: Vec3) -> f32 {
        let local = self.to_world.inv.transform_vector3(d).normalize();
        let sin_theta = (1.0 - local.y * local.y).max(0.0).sqrt();
        if sin_theta <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(self.direction_to_uv(local)) / (2.0 * PI * PI * sin_theta)
    }
}

impl Light {
    /// True for lights at infinity (seen by rays that leave the scene).
    pub fn is_infinite(&self) -> bool {
        matches!(
            self,
            Light::Directional { .. }
                | Light::Constant { .. }
                | Light::Envmap(_)
                | Light::SunSky(_)
        )
    }

    /// Approximate emitted power (luminance-weighted), for choosing lights proportionally.
    ///
    /// Lights at infinity have no finite power; they are given the flux they would deliver onto
    /// the scene's surfaces of total area `scene_area` if nothing occluded them: π·A·L̄ for an
    /// environment and E·A/4 for a directional light (A/4 is the mean projected area of a convex
    /// body, Cauchy's formula). pbrt's choice, the flux through the scene's bounding disk times
    /// 4π, overrates environments in open scenes and starves the local lights.
    pub fn power(&self, shapes: &[Shape], scene_area: f32) -> f32 {
        match self {
            Light::Area { shape, radiance } => {
                PI * shapes[*shape as usize].area() * radiance.luminance_mean()
            }
            Light::Point { intensity, .. } => 4.0 * PI * intensity.luminance_mean(),
            Light::Spot {
                intensity,
                cutoff,
                beam_width,
                texture,
                ..
            } => {
                // A texture scales the power by about its mean (only light selection uses it).
                let t = texture
                    .as_ref()
                    .map_or(1.0, |t| t.texture.mean_spectrum().luminance_mean());
                2.0 * PI
                    * (1.0 - 0.5 * (beam_width.cos() + cutoff.cos()))
                    * intensity.luminance_mean()
                    * t
            }
            Light::Directional { irradiance, .. } => {
                0.25 * scene_area * irradiance.luminance_mean()
            }
            Light::Constant { radiance } => PI * scene_area * radiance.luminance_mean(),
            Light::Envmap(e) => PI * scene_area * e.mean_luminance,
            Light::SunSky(s) => s.power(scene_area),
        }
    }

    /// Radiance leaving an area light at surface point `sp` in direction `w` (unit, away from
    /// the surface): only the side the normal points to emits.
    #[inline]
    pub fn eval_area(&self, sp_normal: Vec3, w: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Light::Area { radiance, .. } if sp_normal.dot(w) > 0.0 => radiance.sample(wl),
            _ => SampledSpectrum::zero(),
        }
    }

    /// Radiance arriving along a ray with direction `d` that left the scene.
    #[inline]
    pub fn eval_infinite(&self, d: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Light::Constant { radiance } => radiance.sample(wl),
            Light::Envmap(e) => e.eval(d, wl),
            Light::SunSky(s) => s.eval(d, wl),
            _ => SampledSpectrum::zero(),
        }
    }

    /// Samples a direction towards the light from reference point `r`.
    pub fn sample(
        &self,
        shapes: &[Shape],
        sphere: SceneSphere,
        r: Vec3,
        u: Vec2,
        wl: &SampledWavelengths,
    ) -> Option<LightSample> {
        let mut s = self.sample_deferred(shapes, sphere, r, u, wl)?;
        s.value = self.sample_value(&s, wl);
        Some(s)
    }

    /// The `value` of a sample `s` of this light from [`Self::sample_deferred`]: what
    /// [`Self::sample`] gives.
    #[inline]
    pub fn sample_value(&self, s: &LightSample, wl: &SampledWavelengths) -> SampledSpectrum {
        match self.uniform_radiance() {
            Some(radiance) => radiance.sample(wl),
            None => s.value,
        }
    }

    /// The one spectrum an area light or a constant environment emits, whatever the point
    /// and direction; `None` for the other lights.
    #[inline]
    pub fn uniform_radiance(&self) -> Option<&Spectrum> {
        match self {
            Light::Area { radiance, .. } | Light::Constant { radiance } => Some(radiance),
            _ => None,
        }
    }

    /// [`Self::sample`] without evaluating the spectrum of a light that emits one spectrum
    /// everywhere ([`Self::uniform_radiance`]: area lights, constant environments): their
    /// `value` is left zero, for the caller to fill in once the sample has proved useful.
    pub fn sample_deferred(
        &self,
        shapes: &[Shape],
        sphere: SceneSphere,
        r: Vec3,
        u: Vec2,
        wl: &SampledWavelengths,
    ) -> Option<LightSample> {
        match self {
            Light::Area { shape, .. } => {
                let ShapeSample { p, n, pdf, dist } = shapes[*shape as usize].sample_from(r, u)?;
                let w = p - r;
                // The light faces away (tested on w, not on w / dist, so as not to wait for it).
                if dist == 0.0 || !(pdf > 0.0) || !pdf.is_finite() || n.dot(w) >= 0.0 {
                    return None;
                }
                let wi = w / dist;
                Some(LightSample {
                    wi,
                    dist,
                    value: SampledSpectrum::zero(),
                    pdf,
                    delta: false,
                })
            }
            Light::Point {
                position,
                intensity,
            } => {
                let w = *position - r;
                let d2 = w.length_squared();
                if d2 == 0.0 {
                    return None;
                }
                let dist = d2.sqrt();
                Some(LightSample {
                    wi: w / dist,
                    dist,
                    value: intensity.sample(wl) / d2,
                    pdf: 1.0,
                    delta: true,
                })
            }
            Light::Spot {
                position,
                frame,
                intensity,
                cutoff,
                beam_width,
                texture,
            } => {
                let w = *position - r;
                let d2 = w.length_squared();
                if d2 == 0.0 {
                    return None;
                }
                let dist = d2.sqrt();
                let wi = w / dist;
                let f = spot_falloff(frame.to_local(-wi).z, *cutoff, *beam_width);
                if f == 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi,
                    dist,
                    value: intensity.sample(wl) * spot_texture_factor(texture, -wi, wl) * (f / d2),
                    pdf: 1.0,
                    delta: true,
                })
            }
            Light::Directional {
                direction,
                irradiance,
            } => Some(LightSample {
                wi: -*direction,
                dist: 2.0 * sphere.radius + (r - sphere.center).length(),
                value: irradiance.sample(wl),
                pdf: 1.0,
                delta: true,
            }),
            Light::Constant { .. } => {
                let wi = uniform_sphere(u);
                Some(LightSample {
                    wi,
                    dist: f32::INFINITY,
                    value: SampledSpectrum::zero(),
                    pdf: UNIFORM_SPHERE_PDF,
                    delta: false,
                })
            }
            Light::Envmap(e) => {
                let (wi, pdf) = e.sample(u)?;
                Some(LightSample {
                    wi,
                    dist: f32::INFINITY,
                    value: e.eval(wi, wl),
                    pdf,
                    delta: false,
                })
            }
            Light::SunSky(s) => {
                let (wi, pdf) = s.sample(u)?;
                Some(LightSample {
                    wi,
                    dist: f32::INFINITY,
                    value: s.eval(wi, wl),
                    pdf,
                    delta: false,
                })
            }
        }
    }

    /// Solid-angle density of [`Self::sample`] producing `wi` from `r`; for area lights the
    /// direction reaches the light's surface at `p` with geometric normal `n`.
    pub fn pdf(&self, shapes: &[Shape], r: Vec3, wi: Vec3, p: Vec3, n: Vec3) -> f32 {
        match self {
            Light::Area { shape, .. } => {
                if n.dot(-wi) <= 0.0 {
                    return 0.0;
                }
                shapes[*shape as usize].pdf_from(r, p, n, wi)
            }
            Light::Constant { .. } => UNIFORM_SPHERE_PDF,
            Light::Envmap(e) => e.pdf(wi),
            Light::SunSky(s) => s.pdf(wi),
            Light::Point { .. } | Light::Spot { .. } | Light::Directional { .. } => 0.0,
        }
    }
}

/// Mitsuba 3's spot profile: 1 inside the beam width, then linear in angle to 0 at the cutoff.
#[inline]
pub fn spot_falloff(cos_theta: f32, cutoff: f32, beam_width: f32) -> f32 {
    if cos_theta <= cutoff.cos() {
        return 0.0;
    }
    if cos_theta >= beam_width.cos() {
        return 1.0;
    }
    ((cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (cutoff - beam_width)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::tests::{assert_chi2, integrate_sphere};

    fn test_map() -> Envmap {
        let (w, h) = (32, 16);
        let rgb: Vec<[f32; 3]> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if (8..12).contains(&x) && (3..6).contains(&y) {
                    [20.0, 10.0, 5.0]
                } else {
                    [0.2 + 0.01 * x as f32, 0.3, 0.1 + 0.02 * y as f32]
                }
            })
            .collect();
        let m = glam::Mat4::from_rotation_x(0.3);
        Envmap::new(w, h, &rgb, 1.5, Transform::new(m).unwrap())
    }

    /// Mitsuba's spot texture: uv = ½ + ½ (x, y)/(z tan cutoff) in the emitter's frame (here a
    /// rotation taking local z to world −y), the same factor for light sampling and emission.
    #[test]
    fn spot_texture_is_projected_through_the_cone() {
        use crate::texture::Checkerboard;
        let cutoff = 30f32.to_radians();
        // u < ½ and v < ½ (or both above): 1; elsewhere 0.25 (one square per quadrant).
        let board = Texture::Checkerboard(Box::new(Checkerboard {
            color0: Spectrum::Constant(1.0).into(),
            color1: Spectrum::Constant(0.25).into(),
            to_uv: glam::Affine2::IDENTITY,
        }));
        let rot = Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2);
        let position = Vec3::new(0.0, 3.0, 0.0);
        let spot = Light::Spot {
            position,
            frame: Frame::from_normal(rot * Vec3::Z),
            intensity: Spectrum::Constant(2.0),
            cutoff,
            beam_width: cutoff,
            texture: SpotTexture::new(board, rot, cutoff).map(Box::new),
        };
        let Light::Spot {
            texture: Some(t), ..
        } = &spot
        else {
            unreachable!()
        };
        let wl = SampledWavelengths::sample_visible(0.4);
        let sphere = SceneSphere {
            center: Vec3::ZERO,
            radius: 5.0,
        };
        let tan = cutoff.tan();
        for (lx, ly, expected_uv, value) in [
            (-0.6, -0.4, Vec2::new(0.2, 0.3), 1.0),
            (0.5, 0.0, Vec2::new(0.75, 0.5), 0.25),
            (-0.5, 0.2, Vec2::new(0.25, 0.6), 0.25),
            (0.4, 0.4, Vec2::new(0.7, 0.7), 1.0),
            (0.3, -0.6, Vec2::new(0.65, 0.2), 0.25),
        ] {
            let local = Vec3::new(lx * tan, ly * tan, 1.0);
            let d = rot * local;
            assert!((t.uv(d) - expected_uv).length() < 1e-5, "{:?}", t.uv(d));
            // A receiver along d, 2 units away.
            let r = position + d.normalize() * 2.0;
            let ls = spot.sample(&[], sphere, r, Vec2::ZERO, &wl).unwrap();
            assert!(
                (ls.value[0] - 2.0 * value / 4.0).abs() < 1e-5,
                "{}",
                ls.value[0]
            );
        }
        // Emission: every emitted ray carries the texture of its direction.
        let mut rng = crate::sampler::Pcg32::new(5, 1);
        for _ in 0..200 {
            let u = Vec2::new(rng.uniform(), rng.uniform());
            let e = spot
                .sample_emission(&[], sphere, Vec2::ZERO, u, &wl)
                .unwrap();
            let f = t.eval(e.ray.d, &wl)[0];
            let cone = crate::sampling::uniform_cone_pdf(cutoff.cos());
            assert!((e.le[0] - 2.0 * f).abs() < 1e-5 && (e.pdf_dir - cone).abs() < 1e-3);
        }
        // Power: the intensity's times the texture's mean (½ · (1 + 0.25)).
        let plain = 2.0 * PI * (1.0 - cutoff.cos()) * 2.0;
        assert!((spot.power(&[], 1.0) - plain * 0.625).abs() < 1e-3 * plain);
    }

    #[test]
    fn envmap_sampling_chi2_and_normalisation() {
        let e = test_map();
        assert_chi2(|u| e.sample(u).map(|(d, _)| d), |d| e.pdf(d));
        let i = integrate_sphere(|d| e.pdf(d));
        assert!((i - 1.0).abs() < 1e-2, "∫pdf = {i}");
        for u in [Vec2::new(0.3, 0.2), Vec2::new(0.9, 0.7)] {
            let (d, pdf) = e.sample(u).unwrap();
            assert!((pdf / e.pdf(d) - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn envmap_eval_matches_texel_colour() {
        // A uniform map of rgb c looks like c·D65: its film colour is c.
        let rgb = vec![[0.2, 0.4, 0.6]; 8 * 4];
        let e = Envmap::new(8, 4, &rgb, 1.0, Transform::default());
        let xyz = cie::spectrum_to_xyz(|l| {
            let wl = SampledWavelengths {
                lambda: [l; 4],
                pdf: [1.0; 4],
            };
            e.eval(Vec3::new(0.3, 0.5, -0.2).normalize(), &wl)[0]
        });
        let c = color::xyz_to_linear_srgb(xyz);
        for (a, b) in c.iter().zip([0.2, 0.4, 0.6]) {
            assert!((a - b).abs() < 2e-3, "{c:?}");
        }
    }

    #[test]
    fn envmap_uv_mapping_is_mitsubas() {
        let e = Envmap::new(4, 2, &[[1.0; 3]; 8], 1.0, Transform::default());
        // −z maps to u = 0, +x to u = 1/4, +y to v = 0.
        assert!(e.direction_to_uv(-Vec3::Z).x.abs() < 1e-6);
        assert!((e.direction_to_uv(Vec3::X).x - 0.25).abs() < 1e-6);
        assert!(e.direction_to_uv(Vec3::Y).y.abs() < 1e-6);
        let (d, _) = e.uv_to_direction(Vec2::new(0.25, 0.5));
        assert!((d - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn spot_profile() {
        let (c, b) = (20f32.to_radians(), 15f32.to_radians());
        assert_eq!(spot_falloff(1.0, c, b), 1.0);
        assert_eq!(spot_falloff(21f32.to_radians().cos(), c, b), 0.0);
        assert!((spot_falloff(17.5f32.to_radians().cos(), c, b) - 0.5).abs() < 1e-3);
    }
}
