//! Emitter plugins: `area`, `point`, `spot`, `directional`, `constant`, `envmap`.

use super::spectrum::{spectrum, SpectrumUse};
use super::{to_world, Ctx};
use crate::xml::{Object, XmlError};
use glam::Vec3;
use turbid_render::film::Image;
use turbid_render::geometry::Frame;
use turbid_render::light::{Envmap, Light};
use turbid_render::spectrum::Spectrum;

fn emission(ctx: &Ctx, obj: &Object, name: &str) -> Result<Spectrum, XmlError> {
    Ok(spectrum(
        ctx,
        obj,
        name,
        SpectrumUse::Illuminant,
        Some(Spectrum::D65 { scale: 1.0 }),
    )?
    .unwrap())
}

/// Builds an emitter; `shape` is the index of the shape an `area` emitter is attached to.
pub(super) fn build_emitter(
    ctx: &Ctx,
    obj: &Object,
    shape: Option<u32>,
) -> Result<Light, XmlError> {
    Ok(match obj.plugin.as_str() {
        "area" => {
            let shape = shape.ok_or_else(|| obj.error("an area emitter must be nested in a <shape>"))?;
            Light::Area { shape, radiance: emission(ctx, obj, "radiance")? }
        }
        "point" => {
            let t = to_world(obj, "to_world")?;
            let position = match obj.point("position")? {
                Some(p) => Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32),
                None => t.point(Vec3::ZERO),
            };
            Light::Point { position, intensity: emission(ctx, obj, "intensity")? }
        }
        "spot" => {
            let t = to_world(obj, "to_world")?;
            let cutoff = obj.float_or("cutoff_angle", 20.0)?;
            let beam = obj.float_or("beam_width", 0.75 * cutoff)?;
            if !(cutoff > 0.0 && cutoff <= 180.0) {
                return Err(obj.param_error("cutoff_angle", format!("{cutoff}° must lie in (0°, 180°]")));
            }
            if !(beam > 0.0 && beam <= cutoff) {
                return Err(obj.param_error("beam_width", format!("{beam}° must lie in (0°, cutoff_angle]")));
            }
            let frame = Frame::from_normal(t.vector(Vec3::Z).normalize());
            Light::Spot {
                position: t.point(Vec3::ZERO),
                frame,
                intensity: emission(ctx, obj, "intensity")?,
                cutoff: (cutoff as f32).to_radians(),
                beam_width: (beam as f32).to_radians(),
            }
        }
        "directional" => {
            let t = to_world(obj, "to_world")?;
            let d = match obj.vector("direction")? {
                Some(d) => Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32),
                None => t.vector(Vec3::Z),
            };
            let direction = d.try_normalize().ok_or_else(|| obj.param_error("direction", "the direction must not be zero"))?;
            Light::Directional { direction, irradiance: emission(ctx, obj, "irradiance")? }
        }
        "constant" => Light::Constant { radiance: emission(ctx, obj, "radiance")? },
        "envmap" => {
            let filename = obj.string("filename")?.ok_or_else(|| obj.param_error("filename", "an envmap needs a filename"))?;
            let img = Image::read(std::path::Path::new(filename)).map_err(|e| obj.param_error("filename", e.to_string()))?;
            if img.width < 2 || img.height < 2 || img.width > 1 << 15 || img.height > 1 << 15 {
                return Err(obj.param_error("filename", format!("environment map size {}×{} is not usable", img.width, img.height)));
            }
            if let Some(p) = img.pixels.iter().find(|p| p.iter().any(|c| !c.is_finite() || *c < 0.0)) {
                return Err(obj.param_error("filename", format!("the environment map contains a negative or non-finite value {p:?}")));
            }
            let scale = obj.float_or("scale", 1.0)?;
            if !(scale >= 0.0 && scale.is_finite()) {
                return Err(obj.param_error("scale", format!("{scale} must be non-negative")));
            }
            let t = to_world(obj, "to_world")?;
            Light::Envmap(Box::new(Envmap::new(img.width as usize, img.height as usize, &img.pixels, scale as f32, t)))
        }
        other => {
            return Err(obj.error(format!(
                "unknown emitter plugin \"{other}\" (turbid offers area, point, spot, directional, constant, envmap)"
            )))
        }
    })
}
