//! Two [`Triangle4`] blocks tested at once in 256-bit registers (AVX), for BVH leaves that hold
//! more than four triangles: one pass of the watertight test instead of two, and the nearest
//! of eight lanes picked once.
//!
//! Lane by lane this is [`intersect_triangle4`]'s arithmetic (the same operations in the same
//! order, no fused multiply-adds), so a lane hits exactly when the four-wide test of its block
//! with the same `t_max` hits it, at the same distance and barycentrics. Where AVX is not
//! compiled in, the two blocks go through [`intersect_triangle4`] one after the other.

use super::triangle::{
    intersect_triangle4, nearest_lane, Triangle4, TriangleHit, TriangleHit4, WatertightRay,
};

/// Result of [`intersect_triangle4x2`]: lanes 0–3 are the first block's, 4–7 the second's.
#[derive(Clone, Copy, Debug)]
pub struct TriangleHit8 {
    /// Bit `i` is set when lane `i` is hit.
    pub mask: u32,
    /// Distances.
    pub t: [f32; 8],
    /// Barycentric coordinates of the three vertices.
    pub b: [[f32; 8]; 3],
}

impl TriangleHit8 {
    fn from_halves(a: &TriangleHit4, b: &TriangleHit4) -> Self {
        let join = |x: glam::Vec4, y: glam::Vec4| {
            let mut out = [0.0; 8];
            out[..4].copy_from_slice(&x.to_array());
            out[4..].copy_from_slice(&y.to_array());
            out
        };
        Self {
            mask: a.mask | (b.mask << 4),
            t: join(a.t, b.t),
            b: [
                join(a.b[0], b.b[0]),
                join(a.b[1], b.b[1]),
                join(a.b[2], b.b[2]),
            ],
        }
    }

    /// The nearest hit lane (the lowest lane among equal distances), with its hit.
    #[inline]
    pub fn nearest(&self) -> Option<(usize, TriangleHit)> {
        let lane = nearest_lane(self.mask, &self.t)?;
        Some((
            lane,
            TriangleHit {
                t: self.t[lane],
                b: [self.b[0][lane], self.b[1][lane], self.b[2][lane]],
            },
        ))
    }
}

/// [`intersect_triangle4`] of blocks `a` and `b` with the same `t_max`, eight lanes at once.
#[inline(always)]
pub fn intersect_triangle4x2(
    r: &WatertightRay,
    a: &Triangle4,
    b: &Triangle4,
    t_max: f32,
) -> TriangleHit8 {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        // SAFETY: AVX is enabled at compile time.
        unsafe { avx::intersect(r, a, b, t_max) }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    {
        TriangleHit8::from_halves(
            &intersect_triangle4(r, a, t_max),
            &intersect_triangle4(r, b, t_max),
        )
    }
}

/// The pair test of a ray through an edge or vertex: each block's four-wide test. Out of line,
/// so that the inlined fast path keeps its loaded vertices in registers instead of saving them
/// for this rare case.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[cold]
#[inline(never)]
fn on_edge_pair(r: &WatertightRay, a: &Triangle4, b: &Triangle4, t_max: f32) -> TriangleHit8 {
    TriangleHit8::from_halves(
        &intersect_triangle4(r, a, t_max),
        &intersect_triangle4(r, b, t_max),
    )
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
mod avx {
    use super::*;
    use std::arch::x86_64::*;

    #[inline(always)]
    unsafe fn join(a: glam::Vec4, b: glam::Vec4) -> __m256 {
        _mm256_set_m128(b.into(), a.into())
    }

    #[inline(always)]
    pub(super) unsafe fn intersect(
        r: &WatertightRay,
        a: &Triangle4,
        b: &Triangle4,
        t_max: f32,
    ) -> TriangleHit8 {
        let [o_x, o_y, o_z] = r.o4.map(|v| join(v, v));
        let [sx, sy, sz] = r.s4.map(|v| join(v, v));
        let (kx, ky, kz) = (r.kx, r.ky, r.kz);
        debug_assert!(kx < 3 && ky < 3 && kz < 3);
        // As in `intersect_triangle4`: vertex `v` relative to the origin, sheared.
        let shear = |v: usize| {
            let (pa, pb) = (&a.p[v], &b.p[v]);
            // SAFETY: `WatertightRay::new` makes kx, ky, kz a permutation of 0, 1, 2.
            let (px, py, pz) = (
                join(*pa.get_unchecked(kx), *pb.get_unchecked(kx)),
                join(*pa.get_unchecked(ky), *pb.get_unchecked(ky)),
                join(*pa.get_unchecked(kz), *pb.get_unchecked(kz)),
            );
            let z = _mm256_sub_ps(pz, o_z);
            (
                _mm256_add_ps(_mm256_sub_ps(px, o_x), _mm256_mul_ps(sx, z)),
                _mm256_add_ps(_mm256_sub_ps(py, o_y), _mm256_mul_ps(sy, z)),
                z,
            )
        };
        let (ax, ay, a_z) = shear(0);
        let (bx, by, b_z) = shear(1);
        let (cx, cy, c_z) = shear(2);
        let u = _mm256_sub_ps(_mm256_mul_ps(cx, by), _mm256_mul_ps(cy, bx));
        let v = _mm256_sub_ps(_mm256_mul_ps(ax, cy), _mm256_mul_ps(ay, cx));
        let w = _mm256_sub_ps(_mm256_mul_ps(bx, ay), _mm256_mul_ps(by, ax));
        let zero = _mm256_setzero_ps();
        let on_edge = _mm256_or_ps(
            _mm256_or_ps(
                _mm256_cmp_ps::<_CMP_EQ_OQ>(u, zero),
                _mm256_cmp_ps::<_CMP_EQ_OQ>(v, zero),
            ),
            _mm256_cmp_ps::<_CMP_EQ_OQ>(w, zero),
        );
        if _mm256_movemask_ps(on_edge) != 0 {
            // The four-wide test sends such a block through the scalar test: do the same.
            return on_edge_pair(r, a, b, t_max);
        }
        let mixed = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_min_ps(_mm256_min_ps(u, v), w), zero),
            _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_max_ps(_mm256_max_ps(u, v), w), zero),
        );
        let det = _mm256_add_ps(_mm256_add_ps(u, v), w);
        let t_scaled = _mm256_add_ps(
            _mm256_add_ps(
                _mm256_mul_ps(u, _mm256_mul_ps(sz, a_z)),
                _mm256_mul_ps(v, _mm256_mul_ps(sz, b_z)),
            ),
            _mm256_mul_ps(w, _mm256_mul_ps(sz, c_z)),
        );
        let negative = _mm256_cmp_ps::<_CMP_LT_OQ>(det, zero);
        let sign = _mm256_blendv_ps(_mm256_set1_ps(1.0), _mm256_set1_ps(-1.0), negative);
        let t_signed = _mm256_mul_ps(t_scaled, sign);
        let det_abs = _mm256_andnot_ps(_mm256_set1_ps(-0.0), det);
        let t_max8 = _mm256_set1_ps(t_max);
        let in_range = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GT_OQ>(t_signed, zero),
            _mm256_cmp_ps::<_CMP_LE_OQ>(t_signed, _mm256_mul_ps(t_max8, det_abs)),
        );
        let mut mask = _mm256_movemask_ps(_mm256_andnot_ps(mixed, in_range)) as u32;
        let mut out = TriangleHit8 {
            mask: 0,
            t: [f32::INFINITY; 8],
            b: [[0.0; 8]; 3],
        };
        if mask == 0 {
            return out;
        }
        let inv = _mm256_div_ps(_mm256_set1_ps(1.0), det);
        let t = _mm256_mul_ps(t_scaled, inv);
        mask &= _mm256_movemask_ps(_mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GT_OQ>(t, zero),
            _mm256_cmp_ps::<_CMP_LT_OQ>(t, t_max8),
        )) as u32;
        out.mask = mask;
        _mm256_storeu_ps(out.t.as_mut_ptr(), t);
        _mm256_storeu_ps(out.b[0].as_mut_ptr(), _mm256_mul_ps(u, inv));
        _mm256_storeu_ps(out.b[1].as_mut_ptr(), _mm256_mul_ps(v, inv));
        _mm256_storeu_ps(out.b[2].as_mut_ptr(), _mm256_mul_ps(w, inv));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use glam::Vec3;

    /// Every lane of the pair test equals the four-wide test of its block, bit for bit, and so
    /// does the nearest hit over the eight lanes; also for rays through vertices and edges
    /// (exact zeros of the edge functions).
    #[test]
    fn pair_matches_two_four_wide_tests() {
        let mut rng = Pcg32::new(9, 2);
        let mut v = || Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0 - Vec3::ONE;
        let mut hits = 0;
        for i in 0..40_000 {
            let n = 1 + i % 8;
            let mut tris: Vec<[Vec3; 3]> = (0..n).map(|_| [v(), v(), v()]).collect();
            if i % 5 == 0 {
                // Axis-aligned grid triangles, so that rays along an axis meet exact edges.
                let k = (i / 5) % 3;
                let q = |x: f32, y: f32| {
                    let mut p = [0.0; 3];
                    p[(k + 1) % 3] = x;
                    p[(k + 2) % 3] = y;
                    Vec3::from_array(p)
                };
                tris[0] = [q(0.0, 0.0), q(1.0, 0.0), q(0.0, 1.0)];
            }
            let (lo, hi) = tris.split_at(n.min(4));
            let (ta, tb) = (Triangle4::new(lo), Triangle4::new(hi));
            let o = v() * 3.0;
            let c = (tris[0][0] + tris[0][1] + tris[0][2]) / 3.0;
            let mut d = c + 0.3 * v() - o;
            let mut o = o;
            if i % 5 == 0 {
                // Straight down an axis onto a vertex or an edge of the grid triangle.
                let k = (i / 5) % 3;
                let mut p = [0.0; 3];
                p[(k + 1) % 3] = [0.0, 0.5, 1.0][(i / 15) % 3];
                p[k] = 2.0;
                o = Vec3::from_array(p);
                let mut dd = [0.0; 3];
                dd[k] = -1.0;
                d = Vec3::from_array(dd);
            }
            let r = WatertightRay::new(o, d);
            let t_max = if i % 3 == 0 { f32::INFINITY } else { 4.0 };
            let pair = intersect_triangle4x2(&r, &ta, &tb, t_max);
            let (ha, hb) = (
                intersect_triangle4(&r, &ta, t_max),
                intersect_triangle4(&r, &tb, t_max),
            );
            let want = TriangleHit8::from_halves(&ha, &hb);
            assert_eq!(pair.mask, want.mask, "ray {i}");
            for lane in 0..8 {
                if want.mask & (1 << lane) != 0 {
                    hits += 1;
                    assert_eq!(pair.t[lane].to_bits(), want.t[lane].to_bits());
                    for k in 0..3 {
                        assert_eq!(pair.b[k][lane].to_bits(), want.b[k][lane].to_bits());
                    }
                }
            }
            let (p, w) = (pair.nearest(), want.nearest());
            assert_eq!(p.map(|(l, h)| (l, h.t)), w.map(|(l, h)| (l, h.t)));
        }
        assert!(hits > 10_000, "{hits} hits");
    }
}
