//! The 8-wide nodes the binary SAH tree is collapsed into, their ray–box test and the
//! closest-hit and any-hit traversals over them.
//!
//! Eight children per node is the width Embree uses on AVX2/AVX-512 machines (Wald et al.
//! 2014, "Embree: a kernel framework for efficient CPU ray tracing"; multi-branching BVHs for
//! single rays: Dammertz et al. 2008, "Shallow bounding volume hierarchies for fast SIMD ray
//! tracing of incoherent rays"): one 256-bit slab test covers all children, and the tree is
//! about a third less deep than a 4-wide one, so an incoherent ray waits on fewer dependent
//! node loads.
//!
//! Traversal keeps each child's entry distance on the stack, so a node popped after a closer
//! hit was found is skipped without re-testing its box, and visits children near-first.

use glam::Vec3;
use std::mem::MaybeUninit;

/// Children per node.
pub(super) const WIDTH: usize = 8;

/// An 8-wide node: the bounds of up to eight children (empty boxes in unused slots) as
/// `[min x, min y, min z, max x, max y, max z]` lanes, and a reference per child. 224 bytes;
/// aligned to 32 so that each bounds row is one aligned 256-bit load.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
pub(super) struct WideNode {
    pub(super) bounds: [[f32; WIDTH]; 6],
    /// Interior child: its node index. Leaf: `LEAF | (count - 1) << COUNT_SHIFT | first`.
    /// Unused slot: `u32::MAX`.
    pub(super) child: [u32; WIDTH],
}

pub(super) const LEAF: u32 = 1 << 31;
pub(super) const COUNT_SHIFT: u32 = 27;
pub(super) const FIRST_MASK: u32 = (1 << COUNT_SHIFT) - 1;

impl WideNode {
    pub(super) const EMPTY: WideNode = WideNode {
        bounds: [
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [u32::MAX; WIDTH],
    };

    /// Sets the box of `slot` from its lower and upper corners.
    pub(super) fn set_bounds(&mut self, slot: usize, min: [f32; 3], max: [f32; 3]) {
        for a in 0..3 {
            self.bounds[a][slot] = min[a];
            self.bounds[3 + a][slot] = max[a];
        }
    }

    /// The union of the boxes of the used slots.
    pub(super) fn bounds(&self) -> super::Aabb {
        let mut b = super::Aabb::EMPTY;
        for slot in 0..WIDTH {
            if self.child[slot] != u32::MAX {
                let corner = |r: usize| {
                    Vec3::new(
                        self.bounds[r][slot],
                        self.bounds[r + 1][slot],
                        self.bounds[r + 2][slot],
                    )
                };
                b = b.union(&super::Aabb {
                    min: corner(0),
                    max: corner(3),
                });
            }
        }
        b
    }
}

/// Eight f32 lanes with the operations of the box test. The semantics are those of x86's
/// `maxps`/`minps` and ordered compares, which the portable and the AVX forms share, so both
/// give bit-identical results (and the same as the former 4-wide SSE test).
trait Lanes: Copy {
    fn splat(x: f32) -> Self;
    fn load(a: &[f32; WIDTH]) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    /// `self > o ? self : o` per lane: `o` where either is NaN.
    fn max(self, o: Self) -> Self;
    /// `self < o ? self : o` per lane: `o` where either is NaN.
    fn min(self, o: Self) -> Self;
    /// Bit i set where `self[i] <= hi[i]` and `self[i] < t` (false on NaN).
    fn entered(self, hi: Self, t: f32) -> u32;
    fn to_array(self) -> [f32; WIDTH];
}

/// The portable form: plain per-lane loops (LLVM vectorises them where it can). Used where
/// AVX is not enabled, and by the tests, which compare it with the AVX form.
#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "avx"))))]
#[derive(Clone, Copy)]
struct Portable([f32; WIDTH]);

#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "avx"))))]
impl Lanes for Portable {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Portable([x; WIDTH])
    }
    #[inline(always)]
    fn load(a: &[f32; WIDTH]) -> Self {
        Portable(*a)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Portable(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Portable(std::array::from_fn(|i| self.0[i] * o.0[i]))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Portable(std::array::from_fn(|i| {
            if self.0[i] > o.0[i] {
                self.0[i]
            } else {
                o.0[i]
            }
        }))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Portable(std::array::from_fn(|i| {
            if self.0[i] < o.0[i] {
                self.0[i]
            } else {
                o.0[i]
            }
        }))
    }
    #[inline(always)]
    fn entered(self, hi: Self, t: f32) -> u32 {
        let mut m = 0;
        for i in 0..WIDTH {
            m |= ((self.0[i] <= hi.0[i] && self.0[i] < t) as u32) << i;
        }
        m
    }
    #[inline(always)]
    fn to_array(self) -> [f32; WIDTH] {
        self.0
    }
}

/// The AVX form: one 256-bit register per row.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
mod avx {
    use super::{Lanes, WIDTH};
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub(super) struct Avx(__m256);

    // SAFETY (every block below): the crate is compiled with AVX enabled (the cfg above), so
    // the CPU has the instructions; loads and stores go through 8-element arrays.
    impl Lanes for Avx {
        #[inline(always)]
        fn splat(x: f32) -> Self {
            Avx(unsafe { _mm256_set1_ps(x) })
        }
        #[inline(always)]
        fn load(a: &[f32; WIDTH]) -> Self {
            Avx(unsafe { _mm256_loadu_ps(a.as_ptr()) })
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            Avx(unsafe { _mm256_sub_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            Avx(unsafe { _mm256_mul_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // maxps returns its second operand when either is NaN.
            Avx(unsafe { _mm256_max_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            Avx(unsafe { _mm256_min_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn entered(self, hi: Self, t: f32) -> u32 {
            unsafe {
                let le = _mm256_cmp_ps::<_CMP_LE_OQ>(self.0, hi.0);
                let lt = _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, _mm256_set1_ps(t));
                _mm256_movemask_ps(_mm256_and_ps(le, lt)) as u32
            }
        }
        #[inline(always)]
        fn to_array(self) -> [f32; WIDTH] {
            let mut a = [0.0; WIDTH];
            unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
            a
        }
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
type Native = avx::Avx;
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
type Native = Portable;

/// Per-ray data for the box test: for each axis, which bounds row is the near and which the
/// far plane (by the sign of the direction).
#[derive(Clone, Copy)]
pub(super) struct Ray8 {
    o: [f32; 3],
    inv_d: [f32; 3],
    near: [usize; 3],
    far: [usize; 3],
}

impl Ray8 {
    #[inline(always)]
    pub(super) fn new(o: Vec3, d: Vec3) -> Ray8 {
        let inv = Vec3::ONE / d;
        let near = |a: usize| if inv[a] >= 0.0 { a } else { a + 3 };
        let far = |a: usize| if inv[a] >= 0.0 { a + 3 } else { a };
        Ray8 {
            o: o.to_array(),
            inv_d: inv.to_array(),
            near: [near(0), near(1), near(2)],
            far: [far(0), far(1), far(2)],
        }
    }

    /// Entry distances of the eight child boxes and the mask of those entered within
    /// [0, t_max). Empty boxes (min = +inf, max = -inf) are never entered; a NaN slab
    /// distance (a ray in a slab plane, parallel to it) leaves that slab unconstrained.
    #[inline(always)]
    pub(super) fn hit(&self, n: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
        self.hit_with::<Native>(n, t_max)
    }

    #[inline(always)]
    fn hit_with<L: Lanes>(&self, n: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
        let b = &n.bounds;
        let mut tmin = L::splat(0.0);
        let mut tmax = L::splat(t_max);
        for a in 0..3 {
            let o = L::splat(self.o[a]);
            let inv = L::splat(self.inv_d[a]);
            let t0 = L::load(&b[self.near[a]]).sub(o).mul(inv);
            let t1 = L::load(&b[self.far[a]]).sub(o).mul(inv);
            tmin = t0.max(tmin);
            tmax = t1.min(tmax);
        }
        // Robust slab test: widen the exit distance by 2γ₃ (pbrt-v4, §6.8.2).
        let tmax = tmax.mul(L::splat(1.0 + 2.0 * 3.0 * f32::EPSILON * 0.5));
        (tmin.to_array(), tmin.entered(tmax, t_max))
    }
}

/// Stack entries for trees of at most [`SMALL_DEPTH`] levels (all but pathological ones): at
/// most `WIDTH - 1` entries per level are pushed, plus one. A smaller array keeps the frame
/// within a page.
const SMALL_STACK: usize = 128;
const SMALL_DEPTH: u32 = (SMALL_STACK as u32 - 1) / (WIDTH as u32 - 1);
/// Deepest wide tree: no deeper than the binary tree it collapses.
pub(super) const MAX_DEPTH: u32 = super::MAX_BINARY_DEPTH;
const STACK: usize = (WIDTH - 1) * MAX_DEPTH as usize + 1;

/// Closest-hit traversal over `nodes` (`depth` levels); `leaf.visit(child reference, t_max)`
/// intersects a leaf and lowers `t_max` on a closer hit.
#[inline(always)]
pub(super) fn traverse<L: super::Leaves>(
    nodes: &[WideNode],
    depth: u32,
    o: Vec3,
    d: Vec3,
    t_max: f32,
    leaf: &mut L,
) -> f32 {
    if nodes.is_empty() {
        return t_max;
    }
    if depth <= SMALL_DEPTH {
        traverse_with::<SMALL_STACK, L>(nodes, o, d, t_max, leaf)
    } else {
        traverse_with::<STACK, L>(nodes, o, d, t_max, leaf)
    }
}

#[inline(always)]
fn traverse_with<const S: usize, L: super::Leaves>(
    nodes: &[WideNode],
    o: Vec3,
    d: Vec3,
    mut t_max: f32,
    leaf: &mut L,
) -> f32 {
    let r = Ray8::new(o, d);
    // Uninitialised: zeroing the stack for every ray cost ~2.5 % of a render; every slot is
    // written before it is read (slots below `sp` only).
    let mut stack = [MaybeUninit::<(u32, f32)>::uninit(); S];
    let mut sp = 0usize;
    let mut idx = 0u32;
    loop {
        let node = &nodes[idx as usize];
        let (tmin, mut mask) = r.hit(node, t_max);
        // The nearest child entered is visited next without a trip through the stack (a single
        // child is the common case); the others are pushed so that the nearest ends on top,
        // and among equal distances the later slot.
        let mut next = None;
        let base = sp;
        if mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let mut best = (node.child[i], tmin[i]);
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let mut e = (node.child[i], tmin[i]);
                if !(best.1 < e.1) {
                    std::mem::swap(&mut best, &mut e);
                }
                // `e` is the farther of the two: insert it into this node's pushed entries.
                let mut j = sp;
                // SAFETY: slots below `sp` were written.
                while j > base && unsafe { stack[j - 1].assume_init() }.1 < e.1 {
                    stack[j] = stack[j - 1];
                    j -= 1;
                }
                stack[j] = MaybeUninit::new(e);
                sp += 1;
            }
            next = Some(best.0);
        }
        // Leaves are intersected at once; then pop, skipping entries that the closer hits
        // found since have made irrelevant.
        loop {
            let c = match next.take() {
                Some(c) => c,
                None => {
                    if sp == 0 {
                        return t_max;
                    }
                    sp -= 1;
                    // SAFETY: slots below the old `sp` were written.
                    let (c, t) = unsafe { stack[sp].assume_init() };
                    if !(t < t_max) {
                        continue;
                    }
                    c
                }
            };
            if c & LEAF != 0 {
                leaf.visit(c & !LEAF, &mut t_max);
            } else {
                idx = c;
                break;
            }
        }
    }
}

/// Any-hit traversal over `nodes` (`depth` levels); `leaf.blocks(child reference, t_max)`
/// returns true on a hit, which ends the traversal.
#[inline(always)]
pub(super) fn any_hit<B: super::Blockers>(
    nodes: &[WideNode],
    depth: u32,
    o: Vec3,
    d: Vec3,
    t_max: f32,
    leaf: &mut B,
) -> bool {
    if nodes.is_empty() {
        return false;
    }
    if depth <= SMALL_DEPTH {
        any_hit_with::<SMALL_STACK, B>(nodes, o, d, t_max, leaf)
    } else {
        any_hit_with::<STACK, B>(nodes, o, d, t_max, leaf)
    }
}

#[inline(always)]
fn any_hit_with<const S: usize, B: super::Blockers>(
    nodes: &[WideNode],
    o: Vec3,
    d: Vec3,
    t_max: f32,
    leaf: &mut B,
) -> bool {
    let r = Ray8::new(o, d);
    let mut stack = [MaybeUninit::<u32>::uninit(); S];
    let mut sp = 0usize;
    let mut idx = 0u32;
    loop {
        let node = &nodes[idx as usize];
        let (_, mut mask) = r.hit(node, t_max);
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let c = node.child[i];
            if c & LEAF != 0 {
                if leaf.blocks(c & !LEAF, t_max) {
                    return true;
                }
            } else {
                stack[sp] = MaybeUninit::new(c);
                sp += 1;
            }
        }
        if sp == 0 {
            return false;
        }
        sp -= 1;
        // SAFETY: slots below the old `sp` were written.
        idx = unsafe { stack[sp].assume_init() };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// The textbook scalar slab test (Kay and Kajiya 1986) with the same widening and NaN
    /// rule: the entry distance when the box is entered within [0, t_max).
    fn slab(o: Vec3, d: Vec3, min: Vec3, max: Vec3, t_max: f32) -> Option<f32> {
        let (mut t0, mut t1) = (0.0f32, t_max);
        for a in 0..3 {
            let inv = 1.0 / d[a];
            let (near, far) = if inv >= 0.0 {
                (min[a], max[a])
            } else {
                (max[a], min[a])
            };
            let tn = (near - o[a]) * inv;
            let tf = (far - o[a]) * inv;
            // A NaN (0 · ∞: the ray lies in the slab's plane) constrains nothing.
            if tn > t0 {
                t0 = tn;
            }
            if tf < t1 {
                t1 = tf;
            }
        }
        let t1 = t1 * (1.0 + 3.0 * f32::EPSILON);
        (t0 <= t1 && t0 < t_max).then_some(t0)
    }

    /// Both forms of the 8-wide test agree bit for bit with each other and with the scalar
    /// slab test, on random boxes and on the edge cases: empty slots, axis-parallel rays
    /// (±0 direction components) in and on slab planes, origins on faces and inside, flat
    /// boxes, and entry distances at t_max.
    #[test]
    fn node_test_matches_scalar_slabs() {
        let mut rng = Pcg32::new(5, 11);
        let mut u = move || rng.uniform();
        let mut checked = [0usize; 2];
        for case in 0..20_000 {
            // Coordinates on a coarse grid make rays in slab planes and on faces common.
            let grid = |x: f32| {
                if case % 2 == 0 {
                    (x * 8.0).floor() / 2.0
                } else {
                    x * 4.0
                }
            };
            let mut node = WideNode::EMPTY;
            let mut boxes = [None; WIDTH];
            for (slot, bx) in boxes.iter_mut().enumerate() {
                if u() < 0.15 {
                    continue; // unused slot
                }
                let p = Vec3::new(grid(u()), grid(u()), grid(u()));
                let q = Vec3::new(grid(u()), grid(u()), grid(u()));
                let (mut min, max) = (p.min(q), p.max(q));
                if u() < 0.1 {
                    min.y = max.y; // flat box
                }
                node.set_bounds(slot, min.to_array(), max.to_array());
                node.child[slot] = slot as u32;
                *bx = Some((min, max));
            }
            let o = Vec3::new(grid(u()), grid(u()), grid(u()));
            let comp = |x: f32| match (x * 10.0) as u32 {
                0 => 0.0,
                1 => -0.0,
                _ => x - 0.5,
            };
            let mut d = Vec3::new(comp(u()), comp(u()), comp(u()));
            if d == Vec3::ZERO {
                d.x = 1.0;
            }
            let t_max = match case % 3 {
                0 => f32::INFINITY,
                1 => u() * 4.0,
                _ => 0.5,
            };
            let r = Ray8::new(o, d);
            let (tn, mn) = r.hit_with::<Native>(&node, t_max);
            let (tp, mp) = r.hit_with::<Portable>(&node, t_max);
            assert_eq!(mn, mp, "native and portable masks");
            for slot in 0..WIDTH {
                assert_eq!(tn[slot].to_bits(), tp[slot].to_bits(), "entry distances");
                let want = boxes[slot].and_then(|(min, max)| slab(o, d, min, max, t_max));
                let got = (mn >> slot & 1 != 0).then_some(tn[slot]);
                assert_eq!(
                    got.map(f32::to_bits),
                    want.map(f32::to_bits),
                    "slot {slot}: o {o} d {d} box {:?} t_max {t_max}",
                    boxes[slot]
                );
                checked[want.is_some() as usize] += 1;
            }
        }
        // Both outcomes occur often, so the comparison can fail either way.
        assert!(checked[0] > 10_000 && checked[1] > 10_000, "{checked:?}");
    }

    /// Hand-picked cases: a ray along a face plane enters (NaN slab), a box behind the
    /// origin and one beyond t_max do not, an entry exactly at t_max does not.
    #[test]
    fn node_test_edge_cases() {
        let mut node = WideNode::EMPTY;
        let unit = |node: &mut WideNode, slot: usize, lo: Vec3| {
            node.set_bounds(slot, lo.to_array(), (lo + Vec3::ONE).to_array());
            node.child[slot] = slot as u32;
        };
        unit(&mut node, 0, Vec3::new(0.0, -0.5, -0.5)); // ahead: entered at 2
        unit(&mut node, 1, Vec3::new(-4.0, -0.5, -0.5)); // behind
        unit(&mut node, 2, Vec3::new(3.0, 0.0, -0.5)); // ray in its y = 0 face plane
        unit(&mut node, 3, Vec3::new(10.0, -0.5, -0.5)); // beyond t_max = 12 (entered at 12)
        let r = Ray8::new(Vec3::new(-2.0, 0.0, 0.0), Vec3::X);
        for (t, mask) in [
            r.hit_with::<Native>(&node, 12.0),
            r.hit_with::<Portable>(&node, 12.0),
        ] {
            assert_eq!(mask, 0b101, "{t:?}");
            assert_eq!(t[0], 2.0);
            assert_eq!(t[2], 5.0);
        }
        // Unused slots are never entered, even by a ray through everything.
        let r = Ray8::new(Vec3::splat(-100.0), Vec3::new(1.0, -0.0, 0.0));
        assert_eq!(r.hit(&WideNode::EMPTY, f32::INFINITY).1, 0);
    }
}
