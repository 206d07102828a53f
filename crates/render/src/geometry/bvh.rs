//! A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007, "On
//! fast construction of SAH-based bounding volume hierarchies"), in parallel over subtrees,
//! and flattened depth-first into 32-byte nodes for traversal.

use super::Aabb;
use glam::{Vec3, Vec3A};

/// A flattened node: an interior node's left child follows it, its right child is at
/// `offset`; a leaf holds `count` primitives starting at `offset`.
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

/// A BVH over primitives given by their bounds. Leaves refer to positions in
/// [`Bvh::prim_order`]: callers store their primitives in that order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// Nodes, root first.
    pub nodes: Vec<BvhNode>,
    /// For each leaf slot, the index of the original primitive.
    pub prim_order: Vec<u32>,
}

const BINS: usize = 16;
const MAX_LEAF: usize = 8;
const TRAVERSAL_COST: f32 = 1.0;
const INTERSECT_COST: f32 = 1.0;
/// Subtrees larger than this are built on separate rayon tasks.
const PARALLEL_THRESHOLD: usize = 4096;

#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

struct BuildPrim {
    bounds: Aabb,
    centroid: Vec3,
}

fn node_from(bounds: &Aabb, offset: u32, count: u32) -> BvhNode {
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

fn build_into(
    prims: &[BuildPrim],
    ids: &mut [u32],
    first: u32,
    depth: u32,
    nodes: &mut Vec<BvhNode>,
) {
    let mut bounds = Aabb::EMPTY;
    let mut cbounds = Aabb::EMPTY;
    for &i in ids.iter() {
        let p = &prims[i as usize];
        bounds = bounds.union(&p.bounds);
        cbounds.grow(p.centroid);
    }
    let n = ids.len();
    let me = nodes.len();
    nodes.push(node_from(&bounds, first, n as u32));
    if n <= 2 {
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

/// The best binned SAH split over all three axes, or `None` when a leaf is cheaper.
fn find_split(
    prims: &[BuildPrim],
    ids: &[u32],
    bounds: &Aabb,
    cbounds: &Aabb,
) -> Option<(usize, usize)> {
    let n = ids.len();
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        let lo = cbounds.min[axis];
        let extent = cbounds.max[axis] - lo;
        if !(extent > 0.0) {
            continue;
        }
        let scale = BINS as f32 / extent;
        let mut bins = [Bin {
            bounds: Aabb::EMPTY,
            count: 0,
        }; BINS];
        for &i in ids {
            let p = &prims[i as usize];
            let b = (((p.centroid[axis] - lo) * scale) as usize).min(BINS - 1);
            bins[b].count += 1;
            bins[b].bounds = bins[b].bounds.union(&p.bounds);
        }
        // Sweep from the right to get the cost of every right part.
        let mut right_area = [0f32; BINS];
        let mut right_count = [0u32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0;
        for b in (1..BINS).rev() {
            acc = acc.union(&bins[b].bounds);
            cnt += bins[b].count;
            right_area[b] = acc.surface_area();
            right_count[b] = cnt;
        }
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0;
        for b in 0..BINS - 1 {
            acc = acc.union(&bins[b].bounds);
            cnt += bins[b].count;
            if cnt == 0 || right_count[b + 1] == 0 {
                continue;
            }
            let cost =
                acc.surface_area() * cnt as f32 + right_area[b + 1] * right_count[b + 1] as f32;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let (cost, axis, bin) = best?;
    let area = bounds.surface_area();
    let split_cost = TRAVERSAL_COST + INTERSECT_COST * cost / area.max(f32::MIN_POSITIVE);
    let leaf_cost = INTERSECT_COST * n as f32;
    if n <= MAX_LEAF && leaf_cost <= split_cost {
        return None;
    }
    Some((axis, bin))
}

/// Per-ray data for box tests.
#[derive(Clone, Copy)]
struct RayBoxData {
    o: Vec3A,
    inv_d: Vec3A,
}

impl RayBoxData {
    #[inline(always)]
    fn hit(&self, node: &BvhNode, t_max: f32) -> f32 {
        let t0 = (Vec3A::from(node.min) - self.o) * self.inv_d;
        let t1 = (Vec3A::from(node.max) - self.o) * self.inv_d;
        let tmin = t0.min(t1).max_element().max(0.0);
        // Robust slab test: widen the exit distance by 2γ₃ (pbrt-v4, §6.8.2).
        let tmax = t0.max(t1).min_element() * (1.0 + 2.0 * 3.0 * f32::EPSILON * 0.5);
        if tmin <= tmax && tmin < t_max {
            tmin
        } else {
            f32::INFINITY
        }
    }
}

impl Bvh {
    /// Builds over primitives with the given bounds (in parallel for large inputs).
    pub fn build(bounds: &[Aabb]) -> Bvh {
        if bounds.is_empty() {
            return Bvh::default();
        }
        let prims: Vec<BuildPrim> = bounds
            .iter()
            .map(|b| BuildPrim {
                bounds: *b,
                centroid: b.center(),
            })
            .collect();
        let mut ids: Vec<u32> = (0..bounds.len() as u32).collect();
        let nodes = build_recursive(&prims, &mut ids, 0, 0);
        Bvh {
            nodes,
            prim_order: ids,
        }
    }

    /// Bounds of everything in the hierarchy.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| Aabb {
            min: n.min.into(),
            max: n.max.into(),
        })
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
        let r = RayBoxData {
            o: o.into(),
            inv_d: Vec3A::ONE / Vec3A::from(d),
        };
        let mut stack = [0u32; 96];
        let mut sp = 0usize;
        let mut idx = 0u32;
        if r.hit(&self.nodes[0], t_max) == f32::INFINITY {
            return t_max;
        }
        loop {
            let node = &self.nodes[idx as usize];
            if node.count > 0 {
                for slot in node.offset..node.offset + node.count {
                    hit(slot, &mut t_max);
                }
            } else {
                let (l, rgt) = (idx + 1, node.offset);
                let tl = r.hit(&self.nodes[l as usize], t_max);
                let tr = r.hit(&self.nodes[rgt as usize], t_max);
                match (tl < f32::INFINITY, tr < f32::INFINITY) {
                    (true, true) => {
                        let (near, far) = if tl <= tr { (l, rgt) } else { (rgt, l) };
                        stack[sp] = far;
                        sp += 1;
                        idx = near;
                        continue;
                    }
                    (true, false) => {
                        idx = l;
                        continue;
                    }
                    (false, true) => {
                        idx = rgt;
                        continue;
                    }
                    (false, false) => {}
                }
            }
            // Pop, skipping nodes that the closer hits found since have made irrelevant.
            loop {
                if sp == 0 {
                    return t_max;
                }
                sp -= 1;
                idx = stack[sp];
                if r.hit(&self.nodes[idx as usize], t_max) < f32::INFINITY {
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
        let r = RayBoxData {
            o: o.into(),
            inv_d: Vec3A::ONE / Vec3A::from(d),
        };
        let mut stack = [0u32; 96];
        let mut sp = 0usize;
        let mut idx = 0u32;
        loop {
            let node = &self.nodes[idx as usize];
            if r.hit(node, t_max) < f32::INFINITY {
                if node.count > 0 {
                    for slot in node.offset..node.offset + node.count {
                        if hit(slot, t_max) {
                            return true;
                        }
                    }
                } else {
                    stack[sp] = node.offset;
                    sp += 1;
                    idx += 1;
                    continue;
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
    }
}
