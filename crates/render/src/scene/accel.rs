//! The scene's acceleration structure: a BVH over its primitives (triangles in blocks of four,
//! analytic shapes, instances) with the leaf tests that the traversal loops inline.

use super::{Hit, Scene, NO_INSTANCE};
use crate::geometry::{
    intersect_triangle4, intersect_triangle4x2, Aabb, Blockers, Bvh, LeafBvh, Leaves, Transform,
    Triangle4, WatertightRay,
};
use crate::shape::{Geometry, Shape};
use glam::Vec3;

/// A primitive: its shape and, for meshes, its triangle.
#[derive(Clone, Copy, Debug)]
pub(super) struct Prim {
    pub(super) shape: u32,
    /// Triangle index within a mesh, or [`ANALYTIC`].
    pub(super) index: u32,
}

/// [`Prim::index`] of spheres, disks and cylinders.
pub(super) const ANALYTIC: u32 = u32::MAX;

/// [`Prim::index`] of an instance; its [`Prim::shape`] is the instance's index.
pub(super) const INSTANCE: u32 = u32::MAX - 1;

/// Prim of an unused lane of a [`Triangle4`] block.
pub(super) const NO_PRIM: Prim = Prim {
    shape: u32::MAX,
    index: ANALYTIC,
};

/// A BVH leaf's payload: its first block in [`Accel::blocks`], then its triangle blocks
/// (four triangles each, tested together) and after them one block per analytic shape.
const LEAF_FIRST_BITS: u32 = 25;
const LEAF_TRI_BITS: u32 = 2;

#[inline(always)]
fn leaf_payload(first: u32, tri_blocks: u32, analytic: u32) -> u32 {
    assert!(
        first < 1 << LEAF_FIRST_BITS,
        "a scene holds at most 2^25 leaf blocks"
    );
    assert!(tri_blocks < 1 << LEAF_TRI_BITS && analytic < 16);
    first | tri_blocks << LEAF_FIRST_BITS | analytic << (LEAF_FIRST_BITS + LEAF_TRI_BITS)
}

/// (first block, triangle blocks, analytic blocks) of a leaf payload.
#[inline(always)]
fn leaf_blocks(payload: u32) -> (usize, usize, usize) {
    (
        (payload & ((1 << LEAF_FIRST_BITS) - 1)) as usize,
        ((payload >> LEAF_FIRST_BITS) & ((1 << LEAF_TRI_BITS) - 1)) as usize,
        (payload >> (LEAF_FIRST_BITS + LEAF_TRI_BITS)) as usize,
    )
}
/// The leaf test of [`Accel::intersect`], inlined into the traversal loop (as a closure it
/// was a call, whose saved and reloaded registers cost a few percent of a render).
struct ClosestLeaves<'a> {
    accel: &'a Accel,
    scene: &'a Scene,
    wr: WatertightRay,
    o: Vec3,
    d: Vec3,
    /// (block, lane, barycentrics) of the closest triangle or analytic hit so far.
    best: Option<(usize, usize, [f32; 3])>,
    /// Or the closest hit inside an instance.
    best_instance: Option<Hit>,
}

impl Leaves for ClosestLeaves<'_> {
    #[inline(always)]
    fn visit(&mut self, payload: u32, t_max: &mut f32) {
        let (first, tri, analytic) = leaf_blocks(payload);
        let blocks = &self.accel.blocks;
        // Blocks two at a time (eight lanes in one 256-bit test), an odd one alone.
        let mut b = first;
        while b + 1 < first + tri {
            let (ta, tb) = (&blocks[b], &blocks[b + 1]);
            if let Some((lane, h)) = intersect_triangle4x2(&self.wr, ta, tb, *t_max).nearest() {
                *t_max = h.t;
                self.best = Some((b + lane / 4, lane % 4, h.b));
                self.best_instance = None;
            }
            b += 2;
        }
        if b < first + tri {
            if let Some((lane, h)) = intersect_triangle4(&self.wr, &blocks[b], *t_max).nearest() {
                *t_max = h.t;
                self.best = Some((b, lane, h.b));
                self.best_instance = None;
            }
        }
        for b in first + tri..first + tri + analytic {
            let p = self.accel.block_prims[b][0];
            if p.index == INSTANCE {
                if let Some(h) = self
                    .scene
                    .intersect_instance(p.shape, self.o, self.d, *t_max)
                {
                    *t_max = h.t;
                    self.best_instance = Some(h);
                    self.best = None;
                }
            } else if let Some(t) = self
                .scene
                .intersect_analytic(p.shape, self.o, self.d, *t_max)
            {
                *t_max = t;
                self.best = Some((b, 0, [0.0; 3]));
                self.best_instance = None;
            }
        }
    }
}

/// The leaf test of [`Accel::occluded`], inlined into the traversal loop as
/// [`ClosestLeaves`] is.
struct ShadowLeaves<'a> {
    accel: &'a Accel,
    scene: &'a Scene,
    wr: WatertightRay,
    o: Vec3,
    d: Vec3,
}

impl Blockers for ShadowLeaves<'_> {
    #[inline(always)]
    fn blocks(&mut self, payload: u32, t_max: f32) -> bool {
        let (first, tri, analytic) = leaf_blocks(payload);
        let (blocks, wr) = (&self.accel.blocks, &self.wr);
        let end = first + tri;
        // Blocks two at a time, an odd one alone, as in `ClosestLeaves` (a plain loop: an
        // iterator adapter here was compiled into an out-of-line call).
        let mut b = first;
        while b + 1 < end {
            if intersect_triangle4x2(wr, &blocks[b], &blocks[b + 1], t_max).mask != 0 {
                return true;
            }
            b += 2;
        }
        (b < end && intersect_triangle4(wr, &blocks[b], t_max).mask != 0)
            || (end..end + analytic).any(|b| {
                let p = self.accel.block_prims[b][0];
                let (scene, o, d) = (self.scene, self.o, self.d);
                if p.index == INSTANCE {
                    let inst = &scene.instances[p.shape as usize];
                    let lo = inst.to_world.inv.transform_point3(o);
                    let ld = inst.to_world.inv.transform_vector3(d);
                    scene.groups[inst.group as usize].occluded(scene, lo, ld, t_max)
                } else {
                    scene.intersect_analytic(p.shape, o, d, t_max).is_some()
                }
            })
    }
}

/// The primitives of `shapes` (by index) and their bounds.
pub(super) fn shape_prims(
    shapes: &[Shape],
    which: impl Iterator<Item = u32>,
) -> (Vec<Prim>, Vec<Aabb>) {
    let (mut prims, mut bounds) = (Vec::new(), Vec::new());
    for si in which {
        let s = &shapes[si as usize];
        let tri = matches!(s.geometry, Geometry::Mesh(_));
        for i in 0..s.primitive_count() {
            prims.push(Prim {
                shape: si,
                index: if tri { i as u32 } else { ANALYTIC },
            });
            bounds.push(s.primitive_bounds(i));
        }
    }
    (prims, bounds)
}

/// The world bounds of box `b` given in the local space of `t`.
pub(super) fn transformed_bounds(b: &Aabb, t: &Transform) -> Aabb {
    let mut out = Aabb::EMPTY;
    for i in 0..8 {
        let pick = |bit: usize, a: usize| if i & bit == 0 { b.min[a] } else { b.max[a] };
        out.grow(t.point(Vec3::new(pick(1, 0), pick(2, 1), pick(4, 2))));
    }
    out
}

/// A BVH over primitives with their leaf blocks: the top level, or one shape group.
#[derive(Clone, Debug)]
pub(super) struct Accel {
    pub(super) bvh: LeafBvh,
    /// Leaf primitives in blocks of four triangles (SoA) or one analytic shape or instance
    /// (whose vertices are unused), in BVH leaf order.
    blocks: Vec<Triangle4>,
    /// The primitive in each lane of each block.
    pub(super) block_prims: Vec<[Prim; 4]>,
}

impl Accel {
    /// Builds the BVH (in parallel) over `all` (with their `bounds`).
    pub(super) fn build(shapes: &[Shape], all: &[Prim], bounds: &[Aabb]) -> Self {
        let bvh = Bvh::build(bounds);
        let mut blocks = Vec::with_capacity(all.len() / 2 + 1);
        let mut block_prims = Vec::with_capacity(all.len() / 2 + 1);
        let is_tri = |p: &Prim| p.index != ANALYTIC && p.index != INSTANCE;
        let bvh = bvh.with_leaf_payloads(|ids| {
            let first = blocks.len() as u32;
            let prims = || ids.iter().map(|&i| all[i as usize]);
            let mut tri_blocks = 0;
            let mut lane = 4;
            for p in prims().filter(is_tri) {
                if lane == 4 {
                    blocks.push(Triangle4::EMPTY);
                    block_prims.push([NO_PRIM; 4]);
                    tri_blocks += 1;
                    lane = 0;
                }
                let Geometry::Mesh(m) = &shapes[p.shape as usize].geometry else {
                    unreachable!("triangles belong to meshes")
                };
                blocks
                    .last_mut()
                    .unwrap()
                    .set(lane, &m.triangle(p.index as usize));
                block_prims.last_mut().unwrap()[lane] = p;
                lane += 1;
            }
            let mut analytic = 0;
            for p in prims().filter(|p| !is_tri(p)) {
                blocks.push(Triangle4::EMPTY);
                block_prims.push([p, NO_PRIM, NO_PRIM, NO_PRIM]);
                analytic += 1;
            }
            leaf_payload(first, tri_blocks, analytic)
        });
        Self {
            bvh,
            blocks,
            block_prims,
        }
    }

    /// Closest hit along o + t·d within (0, t_max); instances are traced through their groups.
    #[inline(always)]
    pub(super) fn intersect(&self, scene: &Scene, o: Vec3, d: Vec3, t_max: f32) -> Option<Hit> {
        let mut leaves = ClosestLeaves {
            accel: self,
            scene,
            wr: WatertightRay::new(o, d),
            o,
            d,
            best: None,
            best_instance: None,
        };
        let t = self.bvh.traverse_leaves(o, d, t_max, &mut leaves);
        if leaves.best_instance.is_some() {
            return leaves.best_instance;
        }
        leaves.best.map(|(b, lane, bary)| {
            let p = self.block_prims[b][lane];
            Hit {
                t,
                shape: p.shape,
                instance: NO_INSTANCE,
                prim: if p.index == ANALYTIC { 0 } else { p.index },
                b: bary,
            }
        })
    }

    /// True when something blocks o + t·d within (0, t_max).
    #[inline]
    pub(super) fn occluded(&self, scene: &Scene, o: Vec3, d: Vec3, t_max: f32) -> bool {
        let mut leaves = ShadowLeaves {
            accel: self,
            scene,
            wr: WatertightRay::new(o, d),
            o,
            d,
        };
        self.bvh.any_hit_leaves(o, d, t_max, &mut leaves)
    }
}
