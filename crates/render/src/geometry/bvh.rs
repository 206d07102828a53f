//! A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007, "On
//! fast construction of SAH-based bounding volume hierarchies"), in parallel over subtrees,
//! then collapsed into a 4-wide hierarchy (each node holds the boxes of its up to four
//! children in SoA layout, tested together with 4-lane SIMD) for traversal.
//!
//! Traversal keeps each child's entry distance on the stack, so a node popped after a closer
//! hit was found is skipped without re-testing its box, and visits children near-first.

use super::Aabb;
use glam::{Vec3, Vec3A, Vec4};

/// A node of the binary hierarchy the builder produces (flattened depth-first: an interior
/// node's left child follows it, its right child is at `offset`; a leaf holds `count`
/// primitives starting at `offset`). It is collapsed into [`Bvh`]'s 4-wide nodes.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
pub struct BvhNode {
    /// Lower corner of the bounds.
    pub min: [f32; 3],
    /// Right child (interior) or first primitive (leaf).
    pub offset: u32,
    /// Upper corner of the bounds.
    pub max: [f32; 3],
    /// Number of primitives; 0 marks an interior node.
    pub count: u32,
}

/// A 4-wide node: the bounds of up to four children (empty boxes in unused slots) as
/// `[min x, min y, min z, max x, max y, max z]` lanes, and a reference per child.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct WideNode {
    bounds: [[f32; 4]; 6],
    /// Interior child: its node index. Leaf: `LEAF | (count - 1) << COUNT_SHIFT | first`.
    child: [u32; 4],
}

const LEAF: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const FIRST_MASK: u32 = (1 << COUNT_SHIFT) - 1;

impl WideNode {
    const EMPTY: WideNode = WideNode {
        bounds: [
            [f32::INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::NEG_INFINITY; 4],
        ],
        child: [u32::MAX; 4],
    };

    fn set_bounds(&mut self, slot: usize, n: &BvhNode) {
        for a in 0..3 {
            self.bounds[a][slot] = n.min[a];
            self.bounds[3 + a][slot] = n.max[a];
        }
    }

    fn bounds(&self) -> Aabb {
        let mut b = Aabb::EMPTY;
        for slot in 0..4 {
            if self.child[slot] != u32::MAX {
                let min = Vec3::new(
                    self.bounds[0][slot],
                    self.bounds[1][slot],
                    self.bounds[2][slot],
                );
                let max = Vec3::new(
                    self.bounds[3][slot],
                    self.bounds[4][slot],
                    self.bounds[5][slot],
                );
                b = b.union(&Aabb { min, max });
            }
        }
        b
    }
}

/// A BVH over primitives given by their bounds. Leaves refer to positions in
/// [`Bvh::prim_order`]: callers store their primitives in that order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// 4-wide nodes, root first.
    nodes: Vec<WideNode>,
    /// For each leaf slot, the index of the original primitive.
    pub prim_order: Vec<u32>,
}

const BINS: usize = 16;
const MAX_LEAF: usize = 8;
/// Cost of a (binary) node visit relative to one primitive test, for the SAH.
const TRAVERSAL_COST: f32 = 1.0;
const INTERSECT_COST: f32 = 1.0;
/// Subtrees larger than this are built on separate rayon tasks.
const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes larger than this are binned in parallel.
const PARALLEL_BINNING: usize = 1 << 16;
/// Entries of the traversal stack: at most 3 per level of the wide tree plus one, and the
/// binary tree (so the wide one) is at most `MAX_SAH_DEPTH` + 32 deep.
const STACK: usize = 256;

/// A box in SIMD registers.
#[derive(Clone, Copy)]
struct Box3 {
    min: Vec3A,
    max: Vec3A,
}

impl Box3 {
    const EMPTY: Box3 = Box3 {
        min: Vec3A::INFINITY,
        max: Vec3A::NEG_INFINITY,
    };
    #[inline(always)]
    fn union(self, o: Box3) -> Box3 {
        Box3 {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    #[inline(always)]
    fn grow(self, p: Vec3A) -> Box3 {
        Box3 {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }
    #[inline(always)]
    fn half_area(&self) -> f32 {
        let e = (self.max - self.min).max(Vec3A::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

struct BuildPrim {
    bounds: Box3,
    centroid: Vec3A,
}

fn node_from(bounds: &Box3, offset: u32, count: u32) -> BvhNode {
    BvhNode {
        min: bounds.min.to_array(),
        offset,
        max: bounds.max.to_array(),
        count,
    }
}

/// Builds the subtree over `ids` (positions `first..first + ids.len()` of the final order) and
/// returns its nodes, with child offsets relative to the subtree's root.
fn build_recursive(prims: &[BuildPrim], ids: &mut [u32], first: u32, depth: u32) -> Vec<BvhNode> {
    let mut nodes = Vec::with_capacity(ids.len() / 2 + 1);
    build_into(prims, ids, first, depth, &mut nodes);
    nodes
}

/// Beyond this depth nodes are split in the middle of their list, which bounds the depth of
/// any tree (and so the traversal stack) whatever the input.
const MAX_SAH_DEPTH: u32 = 40;

/// Bounds and centroid bounds of `ids`.
fn bounds_of(prims: &[BuildPrim], ids: &[u32]) -> (Box3, Box3) {
    let serial = |ids: &[u32]| {
        let mut b = Box3::EMPTY;
        let mut c = Box3::EMPTY;
        for &i in ids {
            let p = &prims[i as usize];
            b = b.union(p.bounds);
            c = c.grow(p.centroid);
        }
        (b, c)
    };
    if ids.len() > PARALLEL_BINNING {
        use rayon::prelude::*;
        ids.par_chunks(PARALLEL_BINNING / 4).map(serial).reduce(
            || (Box3::EMPTY, Box3::EMPTY),
            |a, b| (a.0.union(b.0), a.1.union(b.1)),
        )
    } else {
        serial(ids)
    }
}

fn build_into(
    prims: &[BuildPrim],
    ids: &mut [u32],
    first: u32,
    depth: u32,
    nodes: &mut Vec<BvhNode>,
) {
    let (bounds, cbounds) = bounds_of(prims, ids);
    let n = ids.len();
    let me = nodes.len();
    nodes.push(node_from(&bounds, first, n as u32));
    if n <= 1 {
        return;
    }
    let split = if depth < MAX_SAH_DEPTH {
        find_split(prims, ids, &bounds, &cbounds)
    } else {
        None
    };
    let Some((axis, split_bin)) = split else {
        if n <= MAX_LEAF {
            return;
        }
        // No useful SAH split (all centroids coincide, or too deep): split the list in the middle.
        build_children(prims, ids, n / 2, first, depth, me, nodes);
        return;
    };
    let lo = cbounds.min[axis];
    let scale = BINS as f32 / (cbounds.max[axis] - lo);
    let bin_of = |i: u32| -> usize {
        (((prims[i as usize].centroid[axis] - lo) * scale) as usize).min(BINS - 1)
    };
    // In-place partition by bin.
    let mut l = 0;
    let mut r = n;
    while l < r {
        if bin_of(ids[l]) <= split_bin {
            l += 1;
        } else {
            r -= 1;
            ids.swap(l, r);
        }
    }
    let mid = if l == 0 || l == n { n / 2 } else { l };
    build_children(prims, ids, mid, first, depth, me, nodes);
}

fn build_children(
    prims: &[BuildPrim],
    ids: &mut [u32],
    mid: usize,
    first: u32,
    depth: u32,
    me: usize,
    nodes: &mut Vec<BvhNode>,
) {
    let (left_ids, right_ids) = ids.split_at_mut(mid);
    if left_ids.len() + right_ids.len() > PARALLEL_THRESHOLD {
        let (left, right) = rayon::join(
            || build_recursive(prims, left_ids, first, depth + 1),
            || build_recursive(prims, right_ids, first + mid as u32, depth + 1),
        );
        let base_l = nodes.len() as u32;
        nodes.extend(left.into_iter().map(|mut nd| {
            if nd.count == 0 {
                nd.offset += base_l;
            }
            nd
        }));
        let base_r = nodes.len() as u32;
        nodes.extend(right.into_iter().map(|mut nd| {
            if nd.count == 0 {
                nd.offset += base_r;
            }
            nd
        }));
        nodes[me].offset = base_r;
    } else {
        build_into(prims, left_ids, first, depth + 1, nodes);
        let right = nodes.len() as u32;
        build_into(prims, right_ids, first + mid as u32, depth + 1, nodes);
        nodes[me].offset = right;
    }
    nodes[me].count = 0;
}

/// Bins of all three axes.
#[derive(Clone, Copy)]
struct Bins {
    bounds: [[Box3; BINS]; 3],
    count: [[u32; BINS]; 3],
}

impl Bins {
    fn new() -> Bins {
        Bins {
            bounds: [[Box3::EMPTY; BINS]; 3],
            count: [[0; BINS]; 3],
        }
    }
    fn merge(mut self, o: Bins) -> Bins {
        for a in 0..3 {
            for b in 0..BINS {
                self.bounds[a][b] = self.bounds[a][b].union(o.bounds[a][b]);
                self.count[a][b] += o.count[a][b];
            }
        }
        self
    }
}

/// The best binned SAH split over all three axes, or `None` when a leaf is cheaper.
fn find_split(
    prims: &[BuildPrim],
    ids: &[u32],
    bounds: &Box3,
    cbounds: &Box3,
) -> Option<(usize, usize)> {
    let n = ids.len();
    let lo = cbounds.min;
    let extent = cbounds.max - lo;
    // Axes without extent bin everything into bin 0 and are skipped below.
    let scale = Vec3A::select(
        extent.cmpgt(Vec3A::ZERO),
        Vec3A::splat(BINS as f32) / extent,
        Vec3A::ZERO,
    );
    let bin_into = |mut bins: Bins, ids: &[u32]| {
        for &i in ids {
            let p = &prims[i as usize];
            let b = ((p.centroid - lo) * scale).to_array();
            for a in 0..3 {
                let k = (b[a] as usize).min(BINS - 1);
                bins.count[a][k] += 1;
                bins.bounds[a][k] = bins.bounds[a][k].union(p.bounds);
            }
        }
        bins
    };
    let bins = if n > PARALLEL_BINNING {
        use rayon::prelude::*;
        ids.par_chunks(PARALLEL_BINNING / 4)
            .fold(Bins::new, bin_into)
            .reduce(Bins::new, Bins::merge)
    } else {
        bin_into(Bins::new(), ids)
    };
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        let (bb, bc) = (&bins.bounds[axis], &bins.count[axis]);
        // Sweep from the right to get the cost of every right part.
        let mut right_area = [0f32; BINS];
        let mut right_count = [0u32; BINS];
        let mut acc = Box3::EMPTY;
        let mut cnt = 0;
        for b in (1..BINS).rev() {
            acc = acc.union(bb[b]);
            cnt += bc[b];
            right_area[b] = acc.half_area();
            right_count[b] = cnt;
        }
        let mut acc = Box3::EMPTY;
        let mut cnt = 0;
        for b in 0..BINS - 1 {
            acc = acc.union(bb[b]);
            cnt += bc[b];
            if cnt == 0 || right_count[b + 1] == 0 {
                continue;
            }
            let cost = acc.half_area() * cnt as f32 + right_area[b + 1] * right_count[b + 1] as f32;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let (cost, axis, bin) = best?;
    let area = bounds.half_area();
    let split_cost = TRAVERSAL_COST + INTERSECT_COST * cost / area.max(f32::MIN_POSITIVE);
    let leaf_cost = INTERSECT_COST * n as f32;
    if n <= MAX_LEAF && leaf_cost <= split_cost {
        return None;
    }
    Some((axis, bin))
}

fn child_ref(bin: &[BvhNode], k: usize, out: &mut Vec<WideNode>) -> u32 {
    let n = &bin[k];
    if n.count > 0 {
        debug_assert!(n.count as usize <= 16 && n.offset <= FIRST_MASK);
        LEAF | (n.count - 1) << COUNT_SHIFT | n.offset
    } else {
        collapse(bin, k, out)
    }
}

/// Collapses the binary subtree at `root` (an interior node) into 4-wide nodes appended to
/// `out` depth-first, and returns the index of its wide root: children are opened largest
/// surface area first until there are four.
fn collapse(bin: &[BvhNode], root: usize, out: &mut Vec<WideNode>) -> u32 {
    let me = out.len();
    out.push(WideNode::EMPTY);
    let mut kids = [0usize; 4];
    kids[0] = root + 1;
    kids[1] = bin[root].offset as usize;
    let mut len = 2;
    while len < 4 {
        let area = |k: usize| {
            let n = &bin[k];
            Box3 {
                min: n.min.into(),
                max: n.max.into(),
            }
            .half_area()
        };
        let Some(open) = (0..len)
            .filter(|&i| bin[kids[i]].count == 0)
            .max_by(|&a, &b| area(kids[a]).total_cmp(&area(kids[b])))
        else {
            break;
        };
        let k = kids[open];
        kids[open] = k + 1;
        kids[len] = bin[k].offset as usize;
        len += 1;
    }
    let mut node = WideNode::EMPTY;
    for (slot, &k) in kids[..len].iter().enumerate() {
        node.set_bounds(slot, &bin[k]);
        node.child[slot] = child_ref(bin, k, out);
    }
    out[me] = node;
    me as u32
}

/// Per-ray data for the 4-wide box test: for each axis, which bounds lane is the near and
/// which the far plane (by the sign of the direction).
#[derive(Clone, Copy)]
struct Ray4 {
    o: [Vec4; 3],
    inv_d: [Vec4; 3],
    near: [usize; 3],
    far: [usize; 3],
}

impl Ray4 {
    #[inline(always)]
    fn new(o: Vec3, d: Vec3) -> Ray4 {
        let inv = Vec3::ONE / d;
        let near = |a: usize| if inv[a] >= 0.0 { a } else { a + 3 };
        let far = |a: usize| if inv[a] >= 0.0 { a + 3 } else { a };
        Ray4 {
            o: [Vec4::splat(o.x), Vec4::splat(o.y), Vec4::splat(o.z)],
            inv_d: [Vec4::splat(inv.x), Vec4::splat(inv.y), Vec4::splat(inv.z)],
            near: [near(0), near(1), near(2)],
            far: [far(0), far(1), far(2)],
        }
    }

    /// Entry distances of the four child boxes and the mask of those entered within
    /// [0, t_max). Empty boxes (min = +inf, max = -inf) are never entered; a NaN slab
    /// distance (a ray in a slab plane, parallel to it) leaves that slab unconstrained.
    #[inline(always)]
    fn hit(&self, n: &WideNode, t_max: f32) -> (Vec4, u32) {
        let b = &n.bounds;
        let mut tmin = Vec4::ZERO;
        let mut tmax = Vec4::splat(t_max);
        for a in 0..3 {
            let t0 = (Vec4::from_array(b[self.near[a]]) - self.o[a]) * self.inv_d[a];
            let t1 = (Vec4::from_array(b[self.far[a]]) - self.o[a]) * self.inv_d[a];
            tmin = t0.max(tmin);
            tmax = t1.min(tmax);
        }
        // Robust slab test: widen the exit distance by 2γ₃ (pbrt-v4, §6.8.2).
        let tmax = tmax * (1.0 + 2.0 * 3.0 * f32::EPSILON * 0.5);
        let mask = tmin.cmple(tmax) & tmin.cmplt(Vec4::splat(t_max));
        (tmin, mask.bitmask())
    }
}

#[inline(always)]
fn leaf_range(c: u32) -> std::ops::Range<u32> {
    let first = c & FIRST_MASK;
    first..first + ((c >> COUNT_SHIFT) & 15) + 1
}

impl Bvh {
    /// Builds over primitives with the given bounds (in parallel for large inputs).
    pub fn build(bounds: &[Aabb]) -> Bvh {
        if bounds.is_empty() {
            return Bvh::default();
        }
        assert!(
            bounds.len() <= FIRST_MASK as usize,
            "a BVH holds at most {FIRST_MASK} primitives"
        );
        let prims: Vec<BuildPrim> = bounds
            .iter()
            .map(|b| {
                let bounds = Box3 {
                    min: b.min.into(),
                    max: b.max.into(),
                };
                BuildPrim {
                    bounds,
                    centroid: (bounds.min + bounds.max) * 0.5,
                }
            })
            .collect();
        let mut ids: Vec<u32> = (0..bounds.len() as u32).collect();
        let bin = build_recursive(&prims, &mut ids, 0, 0);
        drop(prims);
        let mut nodes = Vec::with_capacity(bin.len() / 3 + 1);
        if bin[0].count > 0 {
            let mut root = WideNode::EMPTY;
            root.set_bounds(0, &bin[0]);
            root.child[0] = child_ref(&bin, 0, &mut nodes);
            nodes.push(root);
        } else {
            collapse(&bin, 0, &mut nodes);
        }
        Bvh {
            nodes,
            prim_order: ids,
        }
    }

    /// Bounds of everything in the hierarchy.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, WideNode::bounds)
    }

    /// Closest-hit traversal. `hit(slot, t_max)` intersects the primitive in leaf slot `slot`,
    /// and on a hit closer than `*t_max` lowers `*t_max`; children are visited near-first.
    #[inline]
    pub fn traverse<F: FnMut(u32, &mut f32)>(
        &self,
        o: Vec3,
        d: Vec3,
        mut t_max: f32,
        mut hit: F,
    ) -> f32 {
        if self.nodes.is_empty() {
            return t_max;
        }
        let r = Ray4::new(o, d);
        let mut stack = [(0u32, 0f32); STACK];
        let mut sp = 0usize;
        let mut idx = 0u32;
        loop {
            let node = &self.nodes[idx as usize];
            let (tmin, mut mask) = r.hit(node, t_max);
            let tmin = tmin.to_array();
            // Push the children entered, sorted so that the nearest ends on top.
            let base = sp;
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let e = (node.child[i], tmin[i]);
                let mut j = sp;
                while j > base && stack[j - 1].1 < e.1 {
                    stack[j] = stack[j - 1];
                    j -= 1;
                }
                stack[j] = e;
                sp += 1;
            }
            // Pop, skipping entries that the closer hits found since have made irrelevant.
            loop {
                if sp == 0 {
                    return t_max;
                }
                sp -= 1;
                let (c, t) = stack[sp];
                if !(t < t_max) {
                    continue;
                }
                if c & LEAF != 0 {
                    for slot in leaf_range(c) {
                        hit(slot, &mut t_max);
                    }
                } else {
                    idx = c;
                    break;
                }
            }
        }
    }

    /// Any-hit traversal: `hit(slot, t_max)` returns true when the primitive blocks the ray,
    /// which ends the traversal.
    #[inline]
    pub fn any_hit<F: FnMut(u32, f32) -> bool>(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        mut hit: F,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let r = Ray4::new(o, d);
        let mut stack = [0u32; STACK];
        let mut sp = 0usize;
        let mut idx = 0u32;
        loop {
            let node = &self.nodes[idx as usize];
            let (_, mut mask) = r.hit(node, t_max);
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let c = node.child[i];
                if c & LEAF != 0 {
                    for slot in leaf_range(c) {
                        if hit(slot, t_max) {
                            return true;
                        }
                    }
                } else {
                    stack[sp] = c;
                    sp += 1;
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            idx = stack[sp];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{intersect_triangle, WatertightRay};
    use super::*;
    use crate::sampler::Pcg32;

    fn random_triangles(n: usize, seed: u64) -> Vec<[Vec3; 3]> {
        let mut rng = Pcg32::new(seed, 1);
        let mut v = || Vec3::new(rng.uniform(), rng.uniform(), rng.uniform());
        (0..n)
            .map(|_| {
                let c = v() * 10.0;
                [
                    c + v() - Vec3::splat(0.5),
                    c + v() - Vec3::splat(0.5),
                    c + v() - Vec3::splat(0.5),
                ]
            })
            .collect()
    }

    fn bounds_of(t: &[Vec3; 3]) -> Aabb {
        let mut b = Aabb::from_point(t[0]);
        b.grow(t[1]);
        b.grow(t[2]);
        b
    }

    /// The BVH finds the same closest hit as brute force, for every ray.
    #[test]
    fn matches_brute_force() {
        for n in [1usize, 3, 50, 20_000] {
            let tris = random_triangles(n, n as u64);
            let bounds: Vec<Aabb> = tris.iter().map(bounds_of).collect();
            let bvh = Bvh::build(&bounds);
            let mut sorted = bvh.prim_order.clone();
            sorted.sort();
            assert_eq!(
                sorted,
                (0..n as u32).collect::<Vec<_>>(),
                "every primitive exactly once"
            );
            let ordered: Vec<[Vec3; 3]> =
                bvh.prim_order.iter().map(|&i| tris[i as usize]).collect();
            let mut rng = Pcg32::new(99, 3);
            for _ in 0..500 {
                let o = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 14.0
                    - Vec3::splat(2.0);
                let d = Vec3::new(
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                );
                let wr = WatertightRay::new(o, d);
                let brute = tris
                    .iter()
                    .filter_map(|t| intersect_triangle(&wr, t[0], t[1], t[2], f32::INFINITY))
                    .map(|h| h.t)
                    .fold(f32::INFINITY, f32::min);
                let t = bvh.traverse(o, d, f32::INFINITY, |slot, t_max| {
                    let t = &ordered[slot as usize];
                    if let Some(h) = intersect_triangle(&wr, t[0], t[1], t[2], *t_max) {
                        *t_max = h.t;
                    }
                });
                assert_eq!(t, brute);
                let any = bvh.any_hit(o, d, f32::INFINITY, |slot, t_max| {
                    let t = &ordered[slot as usize];
                    intersect_triangle(&wr, t[0], t[1], t[2], t_max).is_some()
                });
                assert_eq!(any, brute < f32::INFINITY);
            }
        }
    }

    #[test]
    fn degenerate_input_builds() {
        // All primitives at one point: no SAH split exists, the builder must still terminate.
        let bounds = vec![Aabb::from_point(Vec3::ONE); 1000];
        let bvh = Bvh::build(&bounds);
        assert_eq!(bvh.prim_order.len(), 1000);
        assert!(Bvh::build(&[]).nodes.is_empty());
        let one = Bvh::build(&[Aabb::from_point(Vec3::ZERO)]);
        assert_eq!(one.prim_order, vec![0]);
    }
}
