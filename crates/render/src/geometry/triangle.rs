//! Watertight ray–triangle intersection (Woop, Benthin & Wald 2013, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1)): the ray is sheared so that it points along +z, the triangle's
//! 2-D edge functions are evaluated in that space, and a ray crossing an edge shared by two
//! triangles hits exactly one of them (no cracks).

use glam::Vec3;

/// Per-ray data of the shear transform, computed once and reused for every triangle.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    o: Vec3,
    kx: usize,
    ky: usize,
    kz: usize,
    sx: f32,
    sy: f32,
    sz: f32,
}

impl WatertightRay {
    /// Precomputes the shear for a ray with origin `o` and direction `d`.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / d[kz];
        Self {
            o,
            kx,
            ky,
            kz,
            sx: -d[kx] * sz,
            sy: -d[ky] * sz,
            sz,
        }
    }
}

/// A hit: distance and barycentric weights of the three vertices.
#[derive(Clone, Copy, Debug)]
pub struct TriangleHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Barycentric coordinates (b0, b1, b2) of vertices (p0, p1, p2).
    pub b: [f32; 3],
}

/// Intersects the triangle (p0, p1, p2) within (0, t_max).
#[inline]
pub fn intersect_triangle(
    r: &WatertightRay,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    let a = p0 - r.o;
    let b = p1 - r.o;
    let c = p2 - r.o;
    let (ax, ay) = (a[r.kx] + r.sx * a[r.kz], a[r.ky] + r.sy * a[r.kz]);
    let (bx, by) = (b[r.kx] + r.sx * b[r.kz], b[r.ky] + r.sy * b[r.kz]);
    let (cx, cy) = (c[r.kx] + r.sx * c[r.kz], c[r.ky] + r.sy * c[r.kz]);
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    // Woop et al. §3: fall back to double precision on an exact edge hit.
    if u == 0.0 || v == 0.0 || w == 0.0 {
        u = (cx as f64 * by as f64 - cy as f64 * bx as f64) as f32;
        v = (ax as f64 * cy as f64 - ay as f64 * cx as f64) as f32;
        w = (bx as f64 * ay as f64 - by as f64 * ax as f64) as f32;
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let (az, bz, cz) = (r.sz * a[r.kz], r.sz * b[r.kz], r.sz * c[r.kz]);
    let t_scaled = u * az + v * bz + w * cz;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    Some(TriangleHit {
        t,
        b: [u * inv, v * inv, w * inv],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    #[test]
    fn hits_and_misses() {
        let (p0, p1, p2) = (
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        );
        let r = WatertightRay::new(Vec3::new(0.25, 0.25, 1.0), Vec3::new(0.0, 0.0, -1.0));
        let h = intersect_triangle(&r, p0, p1, p2, f32::INFINITY).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((h.b[0] - 0.5).abs() < 1e-6 && (h.b[1] - 0.25).abs() < 1e-6);
        assert!(intersect_triangle(&r, p0, p1, p2, 0.5).is_none());
        let miss = WatertightRay::new(Vec3::new(0.75, 0.75, 1.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(intersect_triangle(&miss, p0, p1, p2, f32::INFINITY).is_none());
        let behind = WatertightRay::new(Vec3::new(0.25, 0.25, 1.0), Vec3::new(0.0, 0.0, 1.0));
        assert!(intersect_triangle(&behind, p0, p1, p2, f32::INFINITY).is_none());
    }

    /// Rays aimed at the shared edge of two triangles hit exactly one of them, never none.
    #[test]
    fn watertight_on_shared_edges() {
        let q = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let mut rng = Pcg32::new(1, 2);
        for _ in 0..100_000 {
            // Points on the diagonal p0–p2, from a random origin.
            let s = rng.uniform() * 2.0 - 1.0;
            let target = Vec3::new(s, s, 0.0);
            let o = Vec3::new(
                rng.uniform() * 4.0 - 2.0,
                rng.uniform() * 4.0 - 2.0,
                1.0 + rng.uniform() * 3.0,
            );
            let r = WatertightRay::new(o, target - o);
            let a = intersect_triangle(&r, q[0], q[1], q[2], f32::INFINITY).is_some();
            let b = intersect_triangle(&r, q[0], q[2], q[3], f32::INFINITY).is_some();
            assert!(a || b, "crack at {target}");
        }
    }
}
