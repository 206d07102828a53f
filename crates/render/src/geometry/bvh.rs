//! A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007, "On
//! fast construction of SAH-based bounding volume hierarchies"), in parallel over subtrees,
//! then collapsed into an 8-wide hierarchy (each node holds the boxes of its up to eight
//! children in SoA layout, tested together with 8-lane SIMD; see `bvh/wide.rs`) for traversal.

mod wide;

use super::Aabb;
use glam::{Vec3, Vec3A};
use wide::{WideNode, COUNT_SHIFT, FIRST_MASK, LEAF, WIDTH};

/// A node of the binary hierarchy the builder produces (flattened depth-first: an interior
/// node's left child follows it, its right child is at `offset`; a leaf holds `count`
/// primitives starting at `offset`). It is collapsed into [`Bvh`]'s 8-wide nodes.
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
    /// 8-wide nodes, root first.
    nodes: Vec<WideNode>,
    /// Wide nodes on the longest root-to-leaf path.
    depth: u32,
    /// For each leaf slot, the index of the original primitive.
    pub prim_order: Vec<u32>,
}

/// A [`Bvh`] whose leaves carry caller-defined payloads (31 bits) instead of slot ranges, so
/// that a caller can lay out each leaf's primitives as it likes (e.g. in SIMD blocks) and find
/// them without an indirection. Made by [`Bvh::with_leaf_payloads`].
#[derive(Clone, Debug, Default)]
pub struct LeafBvh {
    nodes: Vec<WideNode>,
    depth: u32,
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

/// A primitive during the build: its bounds. The builder reorders these (with the primitive
/// indices beside them) as it partitions, so every pass reads memory sequentially.
#[derive(Clone, Copy)]
struct BuildPrim {
    bounds: Box3,
}

impl BuildPrim {
    #[inline(always)]
    fn centroid(&self) -> Vec3A {
        (self.bounds.min + self.bounds.max) * 0.5
    }
}

fn node_from(bounds: &Box3, offset: u32, count: u32) -> BvhNode {
    BvhNode {
        min: bounds.min.to_array(),
        offset,
        max: bounds.max.to_array(),
        count,
    }
}

/// Beyond this depth nodes are split in the middle of their list, which bounds the depth of
/// any tree (and so the traversal stack) whatever the input.
const MAX_SAH_DEPTH: u32 = 40;
/// Deepest binary tree: past [`MAX_SAH_DEPTH`] every split halves the list, and a tree holds
/// fewer than 2²⁷ primitives.
const MAX_BINARY_DEPTH: u32 = MAX_SAH_DEPTH + 32;

/// Bounds and centroid bounds of `prims`.
fn bounds_of(prims: &[BuildPrim]) -> (Box3, Box3) {
    let serial = |prims: &[BuildPrim]| {
        let mut b = Box3::EMPTY;
        let mut c = Box3::EMPTY;
        for p in prims {
            b = b.union(p.bounds);
            c = c.grow(p.centroid());
        }
        (b, c)
    };
    if prims.len() > PARALLEL_BINNING {
        use rayon::prelude::*;
        prims.par_chunks(PARALLEL_BINNING / 4).map(serial).reduce(
            || (Box3::EMPTY, Box3::EMPTY),
            |a, b| (a.0.union(b.0), a.1.union(b.1)),
        )
    } else {
        serial(prims)
    }
}

/// The node of a subtree: its primitives (positions `first..` of the final order), with their
/// bounds and centroid bounds.
struct Task<'a> {
    prims: &'a mut [BuildPrim],
    ids: &'a mut [u32],
    first: u32,
    bounds: Box3,
    cbounds: Box3,
    depth: u32,
}

/// Builds the subtree of `task` into `nodes`, whose first entry has global index `base`. A
/// subtree over n primitives takes at most 2n − 1 nodes: its root, then the left subtree (over
/// `mid` primitives, so 2·mid − 1 entries), then the right one at `base + 2·mid`. The ranges
/// are disjoint, so subtrees build in parallel without copying; entries a subtree with
/// multi-primitive leaves leaves unused stay unreferenced.
fn build_into(task: Task, base: u32, nodes: &mut [BvhNode]) {
    let Task {
        prims,
        ids,
        first,
        bounds,
        cbounds,
        depth,
    } = task;
    let n = prims.len();
    nodes[0] = node_from(&bounds, first, n as u32);
    if n <= 1 {
        return;
    }
    if n as u32 <= LEAF_BLOCK {
        // One leaf block costs no more than the traversal step of any split.
        return;
    }
    let split = if depth < MAX_SAH_DEPTH {
        find_split(prims, &bounds, &cbounds)
    } else {
        None
    };
    let parts = match split {
        Some(split) => partition(prims, ids, &cbounds, split),
        None if n <= MAX_LEAF => return,
        None => None,
    };
    // No useful SAH split (all centroids coincide, or too deep): split the list in the middle.
    let (mid, lb, lc, rb, rc) = parts.unwrap_or_else(|| {
        let mid = n / 2;
        let (lb, lc) = bounds_of(&prims[..mid]);
        let (rb, rc) = bounds_of(&prims[mid..]);
        (mid, lb, lc, rb, rc)
    });
    nodes[0].count = 0;
    nodes[0].offset = base + 2 * mid as u32;
    let (left_nodes, right_nodes) = nodes[1..].split_at_mut(2 * mid - 1);
    let (left_prims, right_prims) = prims.split_at_mut(mid);
    let (left_ids, right_ids) = ids.split_at_mut(mid);
    let left = Task {
        prims: left_prims,
        ids: left_ids,
        first,
        bounds: lb,
        cbounds: lc,
        depth: depth + 1,
    };
    let right = Task {
        prims: right_prims,
        ids: right_ids,
        first: first + mid as u32,
        bounds: rb,
        cbounds: rc,
        depth: depth + 1,
    };
    if n > PARALLEL_THRESHOLD {
        rayon::join(
            || build_into(left, base + 1, left_nodes),
            || build_into(right, base + 2 * mid as u32, right_nodes),
        );
    } else {
        build_into(left, base + 1, left_nodes);
        build_into(right, base + 2 * mid as u32, right_nodes);
    }
}

/// Bin of a centroid coordinate among `bins`, as [`find_split`] bins it.
#[inline(always)]
fn bin_index(c: f32, lo: f32, scale: f32, bins: usize) -> usize {
    (((c - lo) * scale) as usize).min(bins - 1)
}

/// Partitions in place by bin along `axis` (bins up to `split_bin` go left) and returns the
/// size of the left part with the bounds and centroid bounds of both parts, or `None` when
/// one part is empty.
#[allow(clippy::type_complexity)]
fn partition(
    prims: &mut [BuildPrim],
    ids: &mut [u32],
    cbounds: &Box3,
    (axis, split_bin, bins): (usize, usize, usize),
) -> Option<(usize, Box3, Box3, Box3, Box3)> {
    let n = prims.len();
    let lo = cbounds.min[axis];
    let scale = bins as f32 / (cbounds.max[axis] - lo);
    let (mut lb, mut lc, mut rb, mut rc) = (Box3::EMPTY, Box3::EMPTY, Box3::EMPTY, Box3::EMPTY);
    let mut l = 0;
    let mut r = n;
    while l < r {
        let p = prims[l];
        let c = p.centroid();
        if bin_index(c[axis], lo, scale, bins) <= split_bin {
            lb = lb.union(p.bounds);
            lc = lc.grow(c);
            l += 1;
        } else {
            rb = rb.union(p.bounds);
            rc = rc.grow(c);
            r -= 1;
            prims.swap(l, r);
            ids.swap(l, r);
        }
    }
    if l == 0 || l == n {
        return None;
    }
    Some((l, lb, lc, rb, rc))
}

/// Bins of all three axes.
#[derive(Clone, Copy)]
struct Bins<const B: usize> {
    bounds: [[Box3; B]; 3],
    count: [[u32; B]; 3],
}

impl<const B: usize> Bins<B> {
    fn new() -> Self {
        Bins {
            bounds: [[Box3::EMPTY; B]; 3],
            count: [[0; B]; 3],
        }
    }
    fn merge(mut self, o: Self) -> Self {
        for a in 0..3 {
            for b in 0..B {
                self.bounds[a][b] = self.bounds[a][b].union(o.bounds[a][b]);
                self.count[a][b] += o.count[a][b];
            }
        }
        self
    }
}

/// Leaves are tested [`LEAF_BLOCK`] primitives at a time (4-wide SIMD triangle tests), so the
/// SAH counts the cost of a leaf of n primitives as that of ⌈n / LEAF_BLOCK⌉ tests.
const LEAF_BLOCK: u32 = 4;

#[inline(always)]
fn blocks(n: u32) -> f32 {
    n.div_ceil(LEAF_BLOCK) as f32
}

/// Nodes with fewer primitives than this are binned into [`SMALL_BINS`] bins: their binning
/// is dominated by the fixed cost of setting up and sweeping the bins.
const SMALL_NODE: usize = 256;
const SMALL_BINS: usize = 8;

/// The best binned SAH split over all three axes as (axis, last bin of the left part,
/// number of bins), or `None` when a leaf is cheaper.
fn find_split(prims: &[BuildPrim], bounds: &Box3, cbounds: &Box3) -> Option<(usize, usize, usize)> {
    if prims.len() < SMALL_NODE {
        find_split_with::<SMALL_BINS>(prims, bounds, cbounds)
    } else {
        find_split_with::<BINS>(prims, bounds, cbounds)
    }
}

fn find_split_with<const B: usize>(
    prims: &[BuildPrim],
    bounds: &Box3,
    cbounds: &Box3,
) -> Option<(usize, usize, usize)> {
    let n = prims.len();
    let lo = cbounds.min;
    let extent = cbounds.max - lo;
    // Axes without extent bin everything into bin 0 and are skipped below.
    let scale = Vec3A::select(
        extent.cmpgt(Vec3A::ZERO),
        Vec3A::splat(B as f32) / extent,
        Vec3A::ZERO,
    );
    let bin_into = |bins: &mut Bins<B>, prims: &[BuildPrim]| {
        for p in prims {
            let c = p.centroid();
            for a in 0..3 {
                let k = bin_index(c[a], lo[a], scale[a], B);
                bins.count[a][k] += 1;
                bins.bounds[a][k] = bins.bounds[a][k].union(p.bounds);
            }
        }
    };
    let bins = if n > PARALLEL_BINNING {
        use rayon::prelude::*;
        prims
            .par_chunks(PARALLEL_BINNING / 4)
            .map(|c| {
                let mut bins = Bins::new();
                bin_into(&mut bins, c);
                bins
            })
            .reduce(Bins::new, Bins::merge)
    } else {
        let mut bins = Bins::new();
        bin_into(&mut bins, prims);
        bins
    };
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        let (bb, bc) = (&bins.bounds[axis], &bins.count[axis]);
        // Sweep from the right to get the cost of every right part.
        let mut right_area = [0f32; B];
        let mut right_count = [0u32; B];
        let mut acc = Box3::EMPTY;
        let mut cnt = 0;
        for b in (1..B).rev() {
            acc = acc.union(bb[b]);
            cnt += bc[b];
            right_area[b] = acc.half_area();
            right_count[b] = cnt;
        }
        let mut acc = Box3::EMPTY;
        let mut cnt = 0;
        for b in 0..B - 1 {
            acc = acc.union(bb[b]);
            cnt += bc[b];
            if cnt == 0 || right_count[b + 1] == 0 {
                continue;
            }
            let cost =
                acc.half_area() * blocks(cnt) + right_area[b + 1] * blocks(right_count[b + 1]);
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let (cost, axis, bin) = best?;
    let area = bounds.half_area();
    let split_cost = TRAVERSAL_COST + INTERSECT_COST * cost / area.max(f32::MIN_POSITIVE);
    let leaf_cost = INTERSECT_COST * blocks(n as u32);
    if n <= MAX_LEAF && leaf_cost <= split_cost {
        return None;
    }
    Some((axis, bin, B))
}

/// The reference to binary node `k` in a wide node, collapsing it first if it is interior;
/// `depth` grows to the depth of the wide subtree.
fn child_ref(bin: &[BvhNode], k: usize, out: &mut Vec<WideNode>, depth: &mut u32) -> u32 {
    let n = &bin[k];
    if n.count > 0 {
        debug_assert!(n.count as usize <= 16 && n.offset <= FIRST_MASK);
        LEAF | (n.count - 1) << COUNT_SHIFT | n.offset
    } else {
        let (r, d) = collapse(bin, k, out);
        *depth = (*depth).max(d);
        r
    }
}

/// Collapses the binary subtree at `root` (an interior node) into 8-wide nodes appended to
/// `out` depth-first, and returns the index of its wide root and the depth of the wide
/// subtree: the interior child with the largest surface area is opened (replaced by its two
/// children) until there are eight children or only leaves, as the SAH weighs a child by its
/// area (as in Wald et al. 2008, "Getting rid of packets").
fn collapse(bin: &[BvhNode], root: usize, out: &mut Vec<WideNode>) -> (u32, u32) {
    let me = out.len();
    out.push(WideNode::EMPTY);
    let mut kids = [0usize; WIDTH];
    kids[0] = root + 1;
    kids[1] = bin[root].offset as usize;
    let mut len = 2;
    while len < WIDTH {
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
    let mut depth = 0;
    for (slot, &k) in kids[..len].iter().enumerate() {
        node.set_bounds(slot, bin[k].min, bin[k].max);
        node.child[slot] = child_ref(bin, k, out, &mut depth);
    }
    out[me] = node;
    (me as u32, depth + 1)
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
        use rayon::prelude::*;
        let mut prims: Vec<BuildPrim> = bounds
            .par_iter()
            .map(|b| BuildPrim {
                bounds: Box3 {
                    min: b.min.into(),
                    max: b.max.into(),
                },
            })
            .collect();
        let mut ids: Vec<u32> = (0..bounds.len() as u32).collect();
        let (root_bounds, root_cbounds) = bounds_of(&prims);
        let mut bin = vec![BvhNode::default(); 2 * bounds.len() - 1];
        let root = Task {
            prims: &mut prims,
            ids: &mut ids,
            first: 0,
            bounds: root_bounds,
            cbounds: root_cbounds,
            depth: 0,
        };
        build_into(root, 0, &mut bin);
        drop(prims);
        let mut nodes = Vec::with_capacity(bin.len() / (WIDTH - 1) + 1);
        let depth = if bin[0].count > 0 {
            let mut root = WideNode::EMPTY;
            root.set_bounds(0, bin[0].min, bin[0].max);
            root.child[0] = child_ref(&bin, 0, &mut nodes, &mut 0);
            nodes.push(root);
            1
        } else {
            collapse(&bin, 0, &mut nodes).1
        };
        debug_assert!(depth <= wide::MAX_DEPTH);
        Bvh {
            nodes,
            depth,
            prim_order: ids,
        }
    }

    /// Replaces each leaf by `payload(prims)`, where `prims` are the indices of the leaf's
    /// primitives in the input of [`Bvh::build`]: a value below 2³¹ that [`LeafBvh`]'s
    /// traversals hand to their leaf callbacks. Leaves are visited in depth-first order, so
    /// payloads numbered in call order keep nearby leaves together.
    pub fn with_leaf_payloads<F: FnMut(&[u32]) -> u32>(self, mut payload: F) -> LeafBvh {
        let mut nodes = self.nodes;
        // Wide nodes are stored depth-first with parents first; visiting children in
        // pre-order keeps the leaves in depth-first order too.
        if !nodes.is_empty() {
            let mut stack = vec![0u32];
            while let Some(i) = stack.pop() {
                let node = &mut nodes[i as usize];
                let mut interior = [u32::MAX; WIDTH];
                for slot in 0..WIDTH {
                    let c = node.child[slot];
                    if c == u32::MAX {
                        continue;
                    }
                    if c & LEAF != 0 {
                        let r = leaf_range(c);
                        let p = payload(&self.prim_order[r.start as usize..r.end as usize]);
                        assert!(p < LEAF, "leaf payloads have 31 bits");
                        node.child[slot] = LEAF | p;
                    } else {
                        interior[slot] = c;
                    }
                }
                stack.extend(interior.iter().rev().filter(|&&c| c != u32::MAX));
            }
        }
        LeafBvh {
            nodes,
            depth: self.depth,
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
        t_max: f32,
        mut hit: F,
    ) -> f32 {
        let mut leaf = FnLeaves(|c, t_max: &mut f32| {
            for slot in leaf_range(c) {
                hit(slot, t_max);
            }
        });
        wide::traverse(&self.nodes, self.depth, o, d, t_max, &mut leaf)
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
        let mut leaf = FnBlockers(|c, t_max| leaf_range(c).any(|slot| hit(slot, t_max)));
        wide::any_hit(&self.nodes, self.depth, o, d, t_max, &mut leaf)
    }
}

/// The leaf test of a closest-hit traversal: `visit(payload, t_max)` intersects the primitives
/// of the leaf with that payload and lowers `*t_max` on a closer hit.
pub trait Leaves {
    /// Tests one leaf.
    fn visit(&mut self, payload: u32, t_max: &mut f32);
}

/// The leaf test of an any-hit traversal: `blocks(payload, t_max)` is true when a primitive
/// of the leaf with that payload blocks the ray within (0, t_max).
pub trait Blockers {
    /// Tests one leaf.
    fn blocks(&mut self, payload: u32, t_max: f32) -> bool;
}

/// A closure as [`Blockers`].
struct FnBlockers<F>(F);

impl<F: FnMut(u32, f32) -> bool> Blockers for FnBlockers<F> {
    #[inline]
    fn blocks(&mut self, payload: u32, t_max: f32) -> bool {
        (self.0)(payload, t_max)
    }
}

/// A closure as [`Leaves`].
struct FnLeaves<F>(F);

impl<F: FnMut(u32, &mut f32)> Leaves for FnLeaves<F> {
    #[inline]
    fn visit(&mut self, payload: u32, t_max: &mut f32) {
        (self.0)(payload, t_max)
    }
}

impl LeafBvh {
    /// Bounds of everything in the hierarchy.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, WideNode::bounds)
    }

    /// Closest-hit traversal. `leaf(payload, t_max)` intersects the primitives of a leaf, and
    /// on a hit closer than `*t_max` lowers `*t_max`; children are visited near-first.
    #[inline(always)]
    pub fn traverse<F: FnMut(u32, &mut f32)>(&self, o: Vec3, d: Vec3, t_max: f32, leaf: F) -> f32 {
        self.traverse_leaves(o, d, t_max, &mut FnLeaves(leaf))
    }

    /// [`Self::traverse`] with the leaf test given as [`Leaves`], whose `visit` the traversal
    /// loop inlines when it is `#[inline(always)]` (a closure of that size is called).
    #[inline(always)]
    pub fn traverse_leaves<L: Leaves>(&self, o: Vec3, d: Vec3, t_max: f32, leaf: &mut L) -> f32 {
        wide::traverse(&self.nodes, self.depth, o, d, t_max, leaf)
    }

    /// Any-hit traversal: `leaf(payload, t_max)` returns true when a primitive of the leaf
    /// blocks the ray, which ends the traversal.
    #[inline]
    pub fn any_hit<F: FnMut(u32, f32) -> bool>(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        leaf: F,
    ) -> bool {
        self.any_hit_leaves(o, d, t_max, &mut FnBlockers(leaf))
    }

    /// [`Self::any_hit`] with the leaf test given as [`Blockers`] (inlined into the traversal
    /// loop when its `blocks` is `#[inline(always)]`).
    #[inline(always)]
    pub fn any_hit_leaves<B: Blockers>(&self, o: Vec3, d: Vec3, t_max: f32, leaf: &mut B) -> bool {
        wide::any_hit(&self.nodes, self.depth, o, d, t_max, leaf)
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
