//! Triangle meshes with optional per-vertex shading normals and texture coordinates.

use super::{Aabb, Frame, SurfacePoint, Transform};
use crate::sampling::{uniform_triangle, Distribution1D};
use glam::{Vec2, Vec3};

/// Why a mesh is unusable.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MeshError {
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the mesh has {count} vertices")]
    IndexOutOfRange {
        face: usize,
        index: u32,
        count: usize,
    },
    /// A vertex position is NaN or infinite.
    #[error("vertex {0} has a non-finite position")]
    NonFinitePosition(usize),
    /// Normal / uv arrays must match the vertex count.
    #[error("{what} has {found} entries for {count} vertices")]
    AttributeCount {
        what: &'static str,
        found: usize,
        count: usize,
    },
}

/// A triangle mesh in world space.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals (empty: flat shading with the face normal).
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates (empty: barycentric (b1, b2) as uv, as Mitsuba).
    pub uvs: Vec<Vec2>,
    /// Vertex indices of each triangle.
    pub indices: Vec<[u32; 3]>,
    /// Vertex / face colours for `mesh_attribute` textures.
    pub colors: Option<crate::texture::MeshColors>,
    /// Face and shading normals are negated.
    pub flip_normals: bool,
    area_distribution: Option<Distribution1D>,
    /// Set by [`Self::prepare_sampling`] when the mesh is one flat parallelogram.
    parallelogram: Option<Parallelogram>,
    total_area: f32,
}

/// A mesh of two triangles forming a parallelogram (Mitsuba's `rectangle`, or any flat quad of
/// that shape): the points o + x·e1 + y·e2 for (x, y) ∈ [0, 1]², facing `n` (unit, flipped
/// with `flip_normals`). Area sampling then needs no choice of triangle and no square root.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Parallelogram {
    o: Vec3,
    e1: Vec3,
    e2: Vec3,
    n: Vec3,
}

impl TriangleMesh {
    /// Validates and transforms a mesh into world space. Normals are transformed by the
    /// inverse transpose and renormalised.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Vec<Vec3>,
        uvs: Vec<Vec2>,
        indices: Vec<[u32; 3]>,
        to_world: &Transform,
        flip_normals: bool,
    ) -> Result<Self, MeshError> {
        let count = positions.len();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition(i));
        }
        for (what, found) in [("normal list", normals.len()), ("uv list", uvs.len())] {
            if found != 0 && found != count {
                return Err(MeshError::AttributeCount { what, found, count });
            }
        }
        for (face, tri) in indices.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= count) {
                return Err(MeshError::IndexOutOfRange { face, index, count });
            }
        }
        let identity = *to_world == Transform::default();
        let positions = if identity {
            positions
        } else {
            positions.into_iter().map(|p| to_world.point(p)).collect()
        };
        let normals = if identity {
            normals
        } else {
            normals
                .into_iter()
                .map(|n| to_world.normal(n).normalize_or_zero())
                .collect()
        };
        let mut mesh = Self {
            positions,
            normals,
            uvs,
            indices,
            colors: None,
            flip_normals,
            area_distribution: None,
            parallelogram: None,
            total_area: 0.0,
        };
        mesh.total_area = (0..mesh.indices.len()).map(|i| mesh.triangle_area(i)).sum();
        Ok(mesh)
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three vertex positions of triangle `i`.
    #[inline]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[i];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Area of triangle `i`.
    pub fn triangle_area(&self, i: usize) -> f32 {
        let [a, b, c] = self.triangle(i);
        0.5 * (b - a).cross(c - a).length()
    }

    /// Bounds of triangle `i`.
    pub fn triangle_bounds(&self, i: usize) -> Aabb {
        let [a, b, c] = self.triangle(i);
        let mut bb = Aabb::from_point(a);
        bb.grow(b);
        bb.grow(c);
        bb
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.total_area
    }

    /// True when the mesh encloses a volume with its front side (the side of the geometric
    /// normal, flipped with `flip_normals`) outside: every directed edge a→b, vertices compared
    /// by position, occurs in exactly one triangle and its reverse b→a in exactly one other (a
    /// watertight, consistently oriented surface, so [`super::intersect_triangle4`]'s
    /// watertight test lets no ray through), no triangle repeats a position, and the signed
    /// volume Σ a·(b×c)/6 is positive (negative when flipped). Self-intersection is not
    /// checked. O(triangles), with a hash map of the edges; meant for scene build.
    pub fn is_closed(&self) -> bool {
        use std::collections::HashMap;
        if self.indices.is_empty() {
            return false;
        }
        // −0 and +0 are one position for the intersection arithmetic.
        let key = |p: Vec3| p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() });
        let origin = self.positions[self.indices[0][0] as usize].as_dvec3();
        let mut edges: HashMap<([u32; 3], [u32; 3]), u32> =
            HashMap::with_capacity(3 * self.indices.len());
        let mut volume = 0.0f64;
        for i in 0..self.indices.len() {
            let [a, b, c] = self.triangle(i);
            if a == b || b == c || c == a {
                return false;
            }
            for (p, q) in [(a, b), (b, c), (c, a)] {
                *edges.entry((key(p), key(q))).or_insert(0) += 1;
            }
            // Relative to one vertex so that a small mesh far from the origin keeps its digits.
            let [a, b, c] = [a, b, c].map(|v| v.as_dvec3() - origin);
            volume += a.dot(b.cross(c));
        }
        let paired = edges
            .iter()
            .all(|(&(p, q), &n)| n == 1 && edges.get(&(q, p)) == Some(&1));
        paired
            && if self.flip_normals {
                volume < 0.0
            } else {
                volume > 0.0
            }
    }

    /// Prepares area sampling (a distribution over triangle areas); called for emitters.
    pub fn prepare_sampling(&mut self) {
        if self.area_distribution.is_none() {
            let areas: Vec<f32> = (0..self.indices.len())
                .map(|i| self.triangle_area(i))
                .collect();
            self.area_distribution = Some(Distribution1D::new(&areas));
            self.parallelogram = self.find_parallelogram();
        }
    }

    /// The parallelogram this mesh is, if it is two triangles that share an edge (by vertex
    /// index) as the diagonal of a parallelogram and face the same way.
    fn find_parallelogram(&self) -> Option<Parallelogram> {
        let &[t0, t1] = self.indices.as_slice() else {
            return None;
        };
        let shared: Vec<u32> = t0.iter().copied().filter(|v| t1.contains(v)).collect();
        let (&[s0, s1], Some(&a), Some(&b)) = (
            shared.as_slice(),
            t0.iter().find(|v| !t1.contains(v)),
            t1.iter().find(|v| !t0.contains(v)),
        ) else {
            return None;
        };
        let p = |i: u32| self.positions[i as usize];
        let (o, e1, e2) = (p(a), p(s0) - p(a), p(s1) - p(a));
        // The diagonals bisect each other: the fourth vertex is o + e1 + e2 (up to rounding).
        let scale = e1.length() + e2.length();
        if !(scale > 0.0) || (p(s0) + p(s1) - p(a) - p(b)).length() > 1e-5 * scale {
            return None;
        }
        let face = |[x, y, z]: [Vec3; 3]| (y - x).cross(z - x);
        let (n0, n1) = (face(self.triangle(0)), face(self.triangle(1)));
        if !(n0.dot(n1) > 0.0) {
            return None;
        }
        let n = n0.try_normalize()?;
        Some(Parallelogram {
            o,
            e1,
            e2,
            n: if self.flip_normals { -n } else { n },
        })
    }

    /// Surface data at barycentric coordinates `b` of triangle `i`.
    pub fn surface_point(&self, i: usize, b: [f32; 3]) -> SurfacePoint {
        let [ia, ib, ic] = self.indices[i].map(|v| v as usize);
        let (pa, pb, pc) = (self.positions[ia], self.positions[ib], self.positions[ic]);
        let n = (pb - pa).cross(pc - pa).normalize_or(Vec3::Z);
        let ns = if self.normals.is_empty() {
            n
        } else {
            let s = b[0] * self.normals[ia] + b[1] * self.normals[ib] + b[2] * self.normals[ic];
            s.try_normalize().unwrap_or(n)
        };
        let (n, ns) = if self.flip_normals {
            (-n, -ns)
        } else {
            (n, ns)
        };
        self.surface_point_with([ia, ib, ic], [pa, pb, pc], b, n, ns)
    }

    /// [`Self::surface_point`] of a flat-shaded mesh (no per-vertex normals) whose triangle
    /// `i` has the unit normal `n` (flipped with `flip_normals`) of [`Self::flat_frames`].
    #[inline]
    pub fn surface_point_flat(&self, i: usize, b: [f32; 3], n: Vec3) -> SurfacePoint {
        let [ia, ib, ic] = self.indices[i].map(|v| v as usize);
        let p = [self.positions[ia], self.positions[ib], self.positions[ic]];
        self.surface_point_with([ia, ib, ic], p, b, n, n)
    }

    /// The frames of a flat-shaded mesh's triangles: around each unit face normal (flipped
    /// with `flip_normals`), the first tangent along ∂p/∂u as [`Frame::from_normal_and_planar_tangent`]
    /// builds it at a hit. Empty for a mesh with per-vertex normals. A scene keeps these so that
    /// a hit's frame is a lookup, not the square roots and divisions that every later step of
    /// a path would wait for.
    pub fn flat_frames(&self) -> Vec<Frame> {
        if !self.normals.is_empty() {
            return Vec::new();
        }
        (0..self.indices.len())
            .map(|i| {
                let sp = self.surface_point(i, [1.0 / 3.0; 3]);
                Frame::from_normal_and_planar_tangent(sp.ns, sp.dpdu)
            })
            .collect()
    }

    /// Position, uv and ∂p/∂(u, v) at barycentric coordinates `b` of the triangle with vertex
    /// indices `[ia, ib, ic]` at positions `[pa, pb, pc]` (which the caller has loaded), with
    /// the given normals. Always inlined, so that the vertex data stays in registers.
    #[inline(always)]
    fn surface_point_with(
        &self,
        [ia, ib, ic]: [usize; 3],
        [pa, pb, pc]: [Vec3; 3],
        b: [f32; 3],
        n: Vec3,
        ns: Vec3,
    ) -> SurfacePoint {
        let p = b[0] * pa + b[1] * pb + b[2] * pc;
        let uv = if self.uvs.is_empty() {
            Vec2::new(b[1], b[2])
        } else {
            b[0] * self.uvs[ia] + b[1] * self.uvs[ib] + b[2] * self.uvs[ic]
        };
        // ∂p/∂u and ∂p/∂v from the texture parameterisation (pbrt-v4 §6.5.3, eq. 6.7);
        // none without uvs.
        let (dpdu, dpdv) = if self.uvs.is_empty() {
            (Vec3::ZERO, Vec3::ZERO)
        } else {
            let (duv02, duv12) = (self.uvs[ia] - self.uvs[ic], self.uvs[ib] - self.uvs[ic]);
            let det = duv02.x * duv12.y - duv02.y * duv12.x;
            if det.abs() < 1e-12 {
                (Vec3::ZERO, Vec3::ZERO)
            } else {
                let (dp02, dp12) = (pa - pc, pb - pc);
                (
                    (dp02 * duv12.y - dp12 * duv02.y) / det,
                    (dp12 * duv02.x - dp02 * duv12.x) / det,
                )
            }
        };
        SurfacePoint {
            p,
            n,
            ns,
            uv,
            dpdu,
            dpdv,
        }
    }

    /// Position and geometric normal (flipped with `flip_normals`) of a point uniformly
    /// distributed over the mesh's area: [`Self::sample_area`] without the shading data, which
    /// light sampling does not need. [`Self::prepare_sampling`] must have been called.
    #[inline]
    pub fn sample_position(&self, u: Vec2) -> (Vec3, Vec3) {
        if let Some(q) = &self.parallelogram {
            // Uniform over the parallelogram, as Mitsuba 3 samples its `rectangle`.
            return (q.o + u.x * q.e1 + u.y * q.e2, q.n);
        }
        let dist = self
            .area_distribution
            .as_ref()
            .expect("prepare_sampling before sampling a mesh");
        let (i, _, u_rest) = dist.sample_discrete_remapped(u.x);
        let b = uniform_triangle(Vec2::new(u_rest, u.y));
        let [pa, pb, pc] = self.triangle(i);
        let n = (pb - pa).cross(pc - pa).normalize_or(Vec3::Z);
        let p = b[0] * pa + b[1] * pb + b[2] * pc;
        (p, if self.flip_normals { -n } else { n })
    }

    /// A point uniformly distributed over the mesh's area (pdf 1/area): a triangle chosen in
    /// proportion to its area, then a uniform point on it (the lecture, slide 5).
    /// [`Self::prepare_sampling`] must have been called.
    pub fn sample_area(&self, u: Vec2) -> SurfacePoint {
        let dist = self
            .area_distribution
            .as_ref()
            .expect("prepare_sampling before sampling a mesh");
        let (i, _, u_rest) = dist.sample_discrete_remapped(u.x);
        self.surface_point(i, uniform_triangle(Vec2::new(u_rest, u.y)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tetrahedron with outward faces, its triangles given by `faces`.
    fn tetrahedron(faces: Vec<[u32; 3]>, flip_normals: bool) -> TriangleMesh {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        TriangleMesh::new(
            p,
            vec![],
            vec![],
            faces,
            &Transform::default(),
            flip_normals,
        )
        .unwrap()
    }

    /// A rectangle (Mitsuba's, under a shearing transform: a parallelogram) is sampled as
    /// one parallelogram, uniformly: χ² over a 6 × 6 grid of its (x, y) parameterisation, each
    /// point on the mesh plane with the face normal. A kite of two triangles is not a
    /// parallelogram, and neither are two triangles facing opposite ways.
    #[test]
    fn parallelograms_are_sampled_uniformly() {
        let (p, _, _, idx) = crate::shape::rectangle_vertices();
        let t = Transform::new(glam::Mat4::from_cols_array(&[
            2.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.3, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 2.0, 3.0, 1.0,
        ]))
        .unwrap();
        let mut m = TriangleMesh::new(p.clone(), vec![], vec![], idx.clone(), &t, true).unwrap();
        m.prepare_sampling();
        let q = m.parallelogram.expect("a parallelogram");
        let n_face = (m.positions[1] - m.positions[0])
            .cross(m.positions[2] - m.positions[0])
            .normalize();
        assert!((q.n + n_face).length() < 1e-6, "flipped face normal");
        let mut counts = [0u32; 36];
        let mut rng = crate::sampler::Pcg32::new(4, 1);
        let n = 360_000;
        // (x, y) of a point in the parallelogram's frame, by least squares on e1, e2.
        let (g11, g12, g22) = (q.e1.dot(q.e1), q.e1.dot(q.e2), q.e2.dot(q.e2));
        let det = g11 * g22 - g12 * g12;
        for _ in 0..n {
            let (x, nrm) = m.sample_position(Vec2::new(rng.uniform(), rng.uniform()));
            assert_eq!(nrm, q.n);
            let d = x - q.o;
            assert!(d.dot(q.n).abs() < 1e-5, "off the plane");
            let (b1, b2) = (d.dot(q.e1), d.dot(q.e2));
            let (a, b) = ((g22 * b1 - g12 * b2) / det, (g11 * b2 - g12 * b1) / det);
            let cell = |v: f32| ((v * 6.0) as usize).min(5);
            counts[cell(a) * 6 + cell(b)] += 1;
        }
        let expected = n as f64 / 36.0;
        let chi2: f64 = counts
            .iter()
            .map(|&c| (c as f64 - expected).powi(2) / expected)
            .sum();
        // 35 degrees of freedom: p = 1e-4 at χ² ≈ 72.
        assert!(chi2 < 72.0, "chi2 {chi2}");

        let kite = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.5, 1.5, 0.0), Vec3::Y];
        let mut m =
            TriangleMesh::new(kite, vec![], vec![], idx, &Transform::default(), false).unwrap();
        m.prepare_sampling();
        assert!(m.parallelogram.is_none(), "kite");
        let mut m = TriangleMesh::new(
            p,
            vec![],
            vec![],
            vec![[0, 1, 2], [0, 3, 2]],
            &Transform::default(),
            false,
        )
        .unwrap();
        m.prepare_sampling();
        assert!(m.parallelogram.is_none(), "opposite faces");
    }

    const OUTWARD: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

    #[test]
    fn closed_meshes_are_watertight_consistent_and_outward() {
        assert!(tetrahedron(OUTWARD.to_vec(), false).is_closed());
        let inward: Vec<[u32; 3]> = OUTWARD.iter().map(|&[a, b, c]| [a, c, b]).collect();
        assert!(!tetrahedron(inward.clone(), false).is_closed());
        assert!(tetrahedron(inward, true).is_closed());
        assert!(!tetrahedron(OUTWARD.to_vec(), true).is_closed());
        assert!(
            !tetrahedron(OUTWARD[..3].to_vec(), false).is_closed(),
            "open"
        );
        let mut one_flipped = OUTWARD.to_vec();
        one_flipped[3] = [1, 3, 2];
        assert!(!tetrahedron(one_flipped, false).is_closed(), "inconsistent");
        let mut doubled = OUTWARD.to_vec();
        doubled.push([1, 2, 3]);
        assert!(
            !tetrahedron(doubled, false).is_closed(),
            "an edge in three faces"
        );
        let mut degenerate = OUTWARD.to_vec();
        degenerate.push([0, 0, 1]);
        assert!(!tetrahedron(degenerate, false).is_closed(), "degenerate");
        assert!(!tetrahedron(vec![], false).is_closed(), "empty");
    }
}
