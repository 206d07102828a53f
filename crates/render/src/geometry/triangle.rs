//! Watertight ray–triangle intersection (Woop, Benthin & Wald 2013, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1)): the ray is sheared so that it points along +z, the triangle's
//! 2-D edge functions are evaluated in that space, and a ray crossing an edge shared by two
//! triangles hits exactly one of them (no cracks).

use glam::{Vec3, Vec4};

/// Per-ray data of the shear transform, computed once and reused for every triangle.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    o: Vec3,
    pub(super) kx: usize,
    pub(super) ky: usize,
    pub(super) kz: usize,
    sx: f32,
    sy: f32,
    sz: f32,
    /// The origin's permuted coordinates and the shear, splatted for [`intersect_triangle4`]
    /// once per ray rather than once per block of four triangles.
    pub(super) o4: [Vec4; 3],
    pub(super) s4: [Vec4; 3],
}

impl WatertightRay {
    /// Precomputes the shear for a ray with origin `o` and direction `d`.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        // kz: the dominant axis (the first of equals, x before y before z); kx, ky the next two
        // in cyclic order, swapped when d points down kz to keep the winding. All by integer
        // arithmetic, and the coordinates gathered by a permute, in registers: indexing d by a
        // variable sent it through memory, where its reload waited on a failed store forwarding,
        // and the axis is a coin toss for bounce rays, so branches on it mispredict.
        let a = d.abs();
        let (x_gt_y, x_gt_z, y_gt_z) = (
            (a.x > a.y) as usize,
            (a.x > a.z) as usize,
            (a.y > a.z) as usize,
        );
        let kz = x_gt_y * (2 - 2 * x_gt_z) + (1 - x_gt_y) * (2 - y_gt_z);
        let down = (d.cmplt(Vec3::ZERO).bitmask() as usize >> kz) & 1;
        let (kx, ky) = (
            kz + 1 - 3 * (kz == 2) as usize,
            kz + 2 - 3 * (kz >= 1) as usize,
        );
        let swap = (kx ^ ky) & 0usize.wrapping_sub(down);
        let (kx, ky) = (kx ^ swap, ky ^ swap);
        let [dx, dy, dz] = permute(d, [kx, ky, kz]);
        let sz = 1.0 / dz;
        let (sx, sy) = (-dx * sz, -dy * sz);
        let [ox, oy, oz] = permute(o, [kx, ky, kz]);
        Self {
            o,
            kx,
            ky,
            kz,
            sx,
            sy,
            sz,
            o4: [Vec4::splat(ox), Vec4::splat(oy), Vec4::splat(oz)],
            s4: [Vec4::splat(sx), Vec4::splat(sy), Vec4::splat(sz)],
        }
    }
}

/// The coordinates `k` of `v` (each index below 3), gathered in registers.
#[inline(always)]
fn permute(v: Vec3, k: [usize; 3]) -> [f32; 3] {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        use std::arch::x86_64::{_mm_permutevar_ps, _mm_setr_epi32};
        // SAFETY: AVX is enabled at compile time; vpermilps reads lanes 0–3 only.
        let p = unsafe {
            _mm_permutevar_ps(
                v.extend(0.0).into(),
                _mm_setr_epi32(k[0] as i32, k[1] as i32, k[2] as i32, 3),
            )
        };
        Vec4::from(p).truncate().to_array()
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    {
        let a = v.to_array();
        [a[k[0]], a[k[1]], a[k[2]]]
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

/// Four triangles in SoA layout for [`intersect_triangle4`]: `p[vertex][axis]` holds that
/// coordinate of the vertex for each of the four lanes. Unused lanes hold NaN vertices, which
/// never hit.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct Triangle4 {
    /// Vertex coordinates, `p[vertex][axis]` over the four lanes.
    pub p: [[Vec4; 3]; 3],
}

impl Triangle4 {
    /// Four empty lanes.
    pub const EMPTY: Triangle4 = Triangle4 {
        p: [[Vec4::NAN; 3]; 3],
    };

    /// Up to four triangles; lanes past `tris.len()` stay empty.
    pub fn new(tris: &[[Vec3; 3]]) -> Triangle4 {
        assert!(tris.len() <= 4, "a Triangle4 holds at most four triangles");
        let mut out = Triangle4::EMPTY;
        for (lane, t) in tris.iter().enumerate() {
            out.set(lane, t);
        }
        out
    }

    /// Stores triangle `t` in `lane`.
    pub fn set(&mut self, lane: usize, t: &[Vec3; 3]) {
        for v in 0..3 {
            for a in 0..3 {
                self.p[v][a][lane] = t[v][a];
            }
        }
    }

    /// The triangle in `lane` (NaN vertices for an empty lane).
    pub fn get(&self, lane: usize) -> [Vec3; 3] {
        std::array::from_fn(|v| {
            Vec3::new(self.p[v][0][lane], self.p[v][1][lane], self.p[v][2][lane])
        })
    }
}

/// Result of [`intersect_triangle4`]: the lanes hit within (0, t_max), with each lane's
/// distance and barycentric coordinates (meaningful only in hit lanes).
#[derive(Clone, Copy, Debug)]
pub struct TriangleHit4 {
    /// Bit `i` is set when lane `i` is hit.
    pub mask: u32,
    /// Distances.
    pub t: Vec4,
    /// Barycentric coordinates of the three vertices.
    pub b: [Vec4; 3],
}

impl TriangleHit4 {
    /// The nearest hit lane (the lowest lane among equal distances), with its hit.
    #[inline]
    pub fn nearest(&self) -> Option<(usize, TriangleHit)> {
        let lane = nearest_lane(self.mask, &self.t.to_array())?;
        Some((
            lane,
            TriangleHit {
                t: self.t[lane],
                b: [self.b[0][lane], self.b[1][lane], self.b[2][lane]],
            },
        ))
    }
}

/// Among the lanes set in `mask`, the one with the smallest `t`, the lowest lane among equal
/// distances (the order in which sequential tests would have accepted them).
#[inline]
pub(super) fn nearest_lane(mask: u32, t: &[f32]) -> Option<usize> {
    if mask == 0 {
        return None;
    }
    let mut lane = mask.trailing_zeros() as usize;
    let mut rest = mask & (mask - 1);
    while rest != 0 {
        let i = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        if t[i] < t[lane] {
            lane = i;
        }
    }
    Some(lane)
}

/// Intersects four triangles at once within (0, t_max), with the same arithmetic as
/// [`intersect_triangle`] in each lane: a lane hits exactly when the scalar test hits it with
/// the same `t_max`, at the same distance and barycentrics. A lane on an exact edge (an edge
/// function of 0, where the scalar test switches to double precision) sends the whole block
/// through the scalar test.
#[inline(always)]
pub fn intersect_triangle4(r: &WatertightRay, tri: &Triangle4, t_max: f32) -> TriangleHit4 {
    let [o_x, o_y, o_z] = r.o4;
    let [sx, sy, sz] = r.s4;
    let (kx, ky, kz) = (r.kx, r.ky, r.kz);
    debug_assert!(kx < 3 && ky < 3 && kz < 3);
    // Vertex `v` relative to the origin, sheared: (x, y) in the ray's plane, and z.
    let shear = |v: usize| {
        let p = &tri.p[v];
        // SAFETY: `WatertightRay::new` makes kx, ky, kz a permutation of 0, 1, 2; unchecked
        // indexing drops nine bounds checks per block from the hottest loop of the renderer.
        let (px, py, pz) = unsafe {
            (
                *p.get_unchecked(kx),
                *p.get_unchecked(ky),
                *p.get_unchecked(kz),
            )
        };
        let z = pz - o_z;
        (px - o_x + sx * z, py - o_y + sy * z, z)
    };
    let (ax, ay, a_z) = shear(0);
    let (bx, by, b_z) = shear(1);
    let (cx, cy, c_z) = shear(2);
    let u = cx * by - cy * bx;
    let v = ax * cy - ay * cx;
    let w = bx * ay - by * ax;
    let zero = Vec4::ZERO;
    if (u.cmpeq(zero) | v.cmpeq(zero) | w.cmpeq(zero)).any() {
        return intersect_triangle4_scalar(r, tri, t_max);
    }
    // No edge function is 0 here, so "some negative and some positive" is min < 0 < max.
    let mixed = u.min(v).min(w).cmplt(zero) & u.max(v).max(w).cmpgt(zero);
    let det = u + v + w;
    let t_scaled = u * (sz * a_z) + v * (sz * b_z) + w * (sz * c_z);
    // The scalar test's two cases (det > 0: 0 < t_scaled ≤ t_max·det; det < 0: the mirror
    // image) in one, by moving det's sign onto t_scaled (negation is exact).
    let sign = Vec4::select(det.cmplt(zero), Vec4::NEG_ONE, Vec4::ONE);
    let (t_signed, det_abs) = (t_scaled * sign, det.abs());
    let in_range = t_signed.cmpgt(zero) & t_signed.cmple(Vec4::splat(t_max) * det_abs);
    let mut mask = (!mixed & in_range).bitmask();
    if mask == 0 {
        return TriangleHit4 {
            mask,
            t: Vec4::INFINITY,
            b: [zero; 3],
        };
    }
    let inv = Vec4::ONE / det;
    let t = t_scaled * inv;
    mask &= (t.cmpgt(zero) & t.cmplt(Vec4::splat(t_max))).bitmask();
    TriangleHit4 {
        mask,
        t,
        b: [u * inv, v * inv, w * inv],
    }
}

#[cold]
#[inline(never)]
fn intersect_triangle4_scalar(r: &WatertightRay, tri: &Triangle4, t_max: f32) -> TriangleHit4 {
    let mut out = TriangleHit4 {
        mask: 0,
        t: Vec4::INFINITY,
        b: [Vec4::ZERO; 3],
    };
    for lane in 0..4 {
        let [p0, p1, p2] = tri.get(lane);
        if let Some(h) = intersect_triangle(r, p0, p1, p2, t_max) {
            out.mask |= 1 << lane;
            out.t[lane] = h.t;
            for k in 0..3 {
                out.b[k][lane] = h.b[k];
            }
        }
    }
    out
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

    /// The 4-wide test agrees with the scalar one lane by lane, bit for bit.
    #[test]
    fn four_wide_matches_scalar() {
        let mut rng = Pcg32::new(5, 6);
        let mut v = || Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0 - Vec3::ONE;
        let mut hits = 0;
        for i in 0..20_000 {
            let n = 1 + i % 4;
            let tris: Vec<[Vec3; 3]> = (0..n).map(|_| [v(), v(), v()]).collect();
            let t4 = Triangle4::new(&tris);
            let o = v() * 3.0;
            // Aimed near the first triangle, so that many rays hit.
            let c = (tris[0][0] + tris[0][1] + tris[0][2]) / 3.0;
            let d = c + 0.3 * v() - o;
            let r = WatertightRay::new(o, d);
            let t_max = if i % 3 == 0 { f32::INFINITY } else { 2.0 };
            let h4 = intersect_triangle4(&r, &t4, t_max);
            for lane in 0..4 {
                let s = tris
                    .get(lane)
                    .and_then(|t| intersect_triangle(&r, t[0], t[1], t[2], t_max));
                assert_eq!(s.is_some(), h4.mask & (1 << lane) != 0, "lane {lane}");
                if let Some(s) = s {
                    hits += 1;
                    assert_eq!(s.t, h4.t[lane]);
                    for k in 0..3 {
                        assert_eq!(s.b[k], h4.b[k][lane]);
                    }
                }
            }
        }
        assert!(hits > 5000, "{hits} hits");
    }

    /// Rays through the shared edge of two triangles in one block hit at least one lane.
    #[test]
    fn four_wide_watertight_on_shared_edges() {
        let q = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let t4 = Triangle4::new(&[[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
        let mut rng = Pcg32::new(3, 4);
        for _ in 0..100_000 {
            let s = rng.uniform() * 2.0 - 1.0;
            let target = Vec3::new(s, s, 0.0);
            let o = Vec3::new(
                rng.uniform() * 4.0 - 2.0,
                rng.uniform() * 4.0 - 2.0,
                1.0 + rng.uniform() * 3.0,
            );
            let r = WatertightRay::new(o, target - o);
            assert!(
                intersect_triangle4(&r, &t4, f32::INFINITY).mask & 3 != 0,
                "crack at {target}"
            );
        }
    }
}
