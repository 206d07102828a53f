//! Sealed media: media that no light sample can reach by a straight shadow ray, so that
//! `volpath`'s next-event estimation from a scattering vertex in them is provably zero.
//!
//! `volpath`'s shadow rays pass only `null` surfaces (and false hits of prioritised shapes);
//! any other surface blocks them. A medium M is sealed when
//!
//! - exactly one shape S names M, as its interior (not its exterior), S has no `priority`, is
//!   not in a shape group, and the sensor is not in M: then a path is in M only after crossing
//!   S inwards, so its vertices in M lie inside S;
//! - S is closed with its front side outside (a sphere, or a mesh for which
//!   [`crate::geometry::TriangleMesh::is_closed`] holds) and its BSDF is not `null`: a shadow
//!   ray from inside S to a point outside S hits S and stops there;
//! - no shape that shadow rays pass (a `null` BSDF, a `priority`) and no instance has bounds
//!   near S's bounds, so that the first surface a shadow ray from inside S meets is a blocking
//!   one and nothing (no ratio-tracking random number either) happens before it;
//! - every light is outside S: lights at infinity always (a directional light's shadow ray
//!   reaches beyond the scene's bounding sphere); point and spot lights, and the shapes of area
//!   lights, with bounds apart from S's bounds by [`MARGIN`] of their joint diagonal, more than
//!   the 10⁻⁴ by which shadow rays stop short of the light.
//!
//! Each test is conservative (bounding boxes, not shapes). What it does not cover is float
//! rounding at the wall: a scattering vertex sampled within rounding of S's surface, where the
//! unshortcut shadow ray could miss S and count light through the wall.

use crate::bsdf::Bsdf;
use crate::geometry::Aabb;
use crate::light::Light;
use crate::shape::{Geometry, Shape};

/// Smallest gap between S's bounds and a light's (or a passable shape's), as a fraction of the
/// diagonal of the box around both: ten times the 10⁻⁴ relative shortening of shadow rays.
pub const MARGIN: f32 = 1e-3;

/// What [`sealed_media`] needs to know about the scene besides its shapes, BSDFs and lights.
pub struct SceneLayout<'a> {
    /// Per shape: whether it is a member of a shape group (placed only through instances).
    pub in_group: &'a [bool],
    /// World bounds of each instance.
    pub instance_bounds: &'a [Aabb],
    /// Number of media.
    pub media: usize,
    /// The medium the sensor sits in.
    pub camera_medium: Option<u32>,
}

/// Per medium: whether it is sealed (see the module docs).
pub fn sealed_media(
    shapes: &[Shape],
    bsdfs: &[Bsdf],
    lights: &[Light],
    layout: &SceneLayout,
) -> Vec<bool> {
    let mut naming: Vec<Vec<u32>> = vec![Vec::new(); layout.media];
    for (i, s) in shapes.iter().enumerate() {
        for m in [s.media.interior, s.media.exterior].into_iter().flatten() {
            if let Some(list) = naming.get_mut(m as usize) {
                if list.last() != Some(&(i as u32)) {
                    list.push(i as u32);
                }
            }
        }
    }
    (0..layout.media as u32)
        .map(|m| match naming[m as usize].as_slice() {
            &[s] => is_sealed_by(m, s, shapes, bsdfs, lights, layout),
            _ => false,
        })
        .collect()
}

/// Whether medium `m`, named by shape `s` alone, is sealed by it.
fn is_sealed_by(
    m: u32,
    s: u32,
    shapes: &[Shape],
    bsdfs: &[Bsdf],
    lights: &[Light],
    layout: &SceneLayout,
) -> bool {
    let shape = &shapes[s as usize];
    // `volpath`'s transmittance passes exactly `Bsdf::Null` and prioritised shapes.
    let passable =
        |sh: &Shape| matches!(bsdfs[sh.bsdf as usize], Bsdf::Null) || sh.media.priority.is_some();
    if shape.media.interior != Some(m)
        || shape.media.exterior == Some(m)
        || passable(shape)
        || layout.in_group[s as usize]
        || layout.camera_medium == Some(m)
        || !is_closed(&shape.geometry)
    {
        return false;
    }
    let b = shape.bounds();
    let shapes_apart = shapes.iter().enumerate().all(|(i, other)| {
        i == s as usize || layout.in_group[i] || !passable(other) || apart(&other.bounds(), &b)
    });
    let instances_apart = layout.instance_bounds.iter().all(|ib| apart(ib, &b));
    let lights_outside = lights.iter().all(|l| match l {
        Light::Area { shape: ls, .. } => apart(&shapes[*ls as usize].bounds(), &b),
        Light::Point { position, .. } | Light::Spot { position, .. } => {
            apart(&Aabb::from_point(*position), &b)
        }
        Light::Directional { .. }
        | Light::Constant { .. }
        | Light::Envmap(_)
        | Light::SunSky(_) => true,
    });
    shapes_apart && instances_apart && lights_outside
}

/// Whether a geometry encloses its interior (the side behind its geometric normal).
fn is_closed(g: &Geometry) -> bool {
    match g {
        Geometry::Sphere(s) => s.radius > 0.0 && !s.flip_normals,
        Geometry::Mesh(m) => m.is_closed(),
        // Disks and open cylinders enclose nothing.
        Geometry::Disk(_) | Geometry::Cylinder(_) => false,
    }
}

/// True when boxes `a` and `b` are separated along some axis by more than [`MARGIN`] of the
/// diagonal of the box around both (so every point of one is that far from every point of the
/// other).
fn apart(a: &Aabb, b: &Aabb) -> bool {
    if a.is_empty() || b.is_empty() {
        return false;
    }
    let gap = MARGIN * a.union(b).extent().length();
    let separated = (a.min - b.max).max(b.min - a.max);
    separated.max_element() > gap
}
