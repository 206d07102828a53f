//! BVH benchmark: turbid's binned-SAH BVH (collapsed to 8-wide nodes) against the `obvhs` crate (CWBVH and BVH2), on the
//! Stanford bunny and on the bunny subdivided to ~1.8M triangles.
//!
//! Both hierarchies use turbid's watertight triangle test in their leaf callbacks, so the
//! figures compare the hierarchies (build and traversal), not the triangle tests. The row
//! "4-wide leaf" is turbid's BVH as the renderer uses it: each leaf's triangles in SoA blocks
//! of four, tested together by the same watertight test in SIMD. Traversal is
//! single-threaded; builds are timed in a 1-thread and a 2-thread rayon pool. Every timing is
//! the median of several repetitions, and the implementations alternate within each
//! repetition so that they see the same machine load.
//!
//! ```text
//! cargo bench -p turbid-render --bench bvh                # full run
//! cargo bench -p turbid-render --bench bvh -- --reps 3    # fewer repetitions
//! cargo bench -p turbid-render --bench bvh -- --small     # bunny only
//! cargo bench -p turbid-render --bench bvh -- --levels 2  # 446k-triangle mesh instead
//! cargo bench -p turbid-render --bench bvh -- --grid 1024 # builds only, over a 1024² height
//!                                                         # field (2M triangles, as an ocean patch)
//! ```
//! See `bench/bvh/README.md` for figures.

use glam::Vec3;
use obvhs::{
    bvh2::{builder::build_bvh2_from_tris, Bvh2},
    cwbvh::{builder::build_cwbvh_from_tris, CwBvh},
    ray::RayHit,
    BvhBuildParams,
};
use std::collections::HashMap;
use std::hint::black_box;
use std::time::{Duration, Instant};
use turbid_render::geometry::{
    intersect_triangle, intersect_triangle4, offset_ray_origin, Aabb, Bvh, LeafBvh, Triangle4,
    WatertightRay,
};
use turbid_render::sampler::Pcg32;

type Tri = [Vec3; 3];

/// Vertices and triangles of an OBJ file (polygons fan-triangulated).
fn load_obj(path: &str) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut v = Vec::new();
    let mut f = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f32> = it.take(3).map(|s| s.parse().unwrap()).collect();
                v.push(Vec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<u32> = it
                    .map(|s| {
                        let i: i64 = s.split('/').next().unwrap().parse().unwrap();
                        if i < 0 {
                            (v.len() as i64 + i) as u32
                        } else {
                            (i - 1) as u32
                        }
                    })
                    .collect();
                for k in 1..idx.len() - 1 {
                    f.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    (v, f)
}

/// Splits every triangle into four at its edge midpoints (shared midpoints, so the mesh stays
/// watertight), moving each new vertex by a deterministic pseudo-random offset of up to
/// `amp` times the edge length so that the result is not planar within the old triangles.
fn subdivide(v: &mut Vec<Vec3>, f: &[[u32; 3]], amp: f32) -> Vec<[u32; 3]> {
    let mut mid: HashMap<(u32, u32), u32> = HashMap::with_capacity(f.len() * 3 / 2);
    let mut out = Vec::with_capacity(f.len() * 4);
    let mut midpoint = |v: &mut Vec<Vec3>, a: u32, b: u32| -> u32 {
        let key = (a.min(b), a.max(b));
        *mid.entry(key).or_insert_with(|| {
            let (pa, pb) = (v[a as usize], v[b as usize]);
            let mut rng = Pcg32::new(((key.0 as u64) << 32) | key.1 as u64, 7);
            let jitter = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0 - 1.0;
            v.push(0.5 * (pa + pb) + jitter * (amp * (pb - pa).length()));
            v.len() as u32 - 1
        })
    };
    for &[a, b, c] in f {
        let ab = midpoint(v, a, b);
        let bc = midpoint(v, b, c);
        let ca = midpoint(v, c, a);
        out.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    out
}

#[derive(Clone, Copy)]
struct TestRay {
    o: Vec3,
    d: Vec3,
    t_max: f32,
}

struct RaySets {
    coherent: Vec<TestRay>,
    coherent_shadow: Vec<TestRay>,
    incoherent: Vec<TestRay>,
    incoherent_shadow: Vec<TestRay>,
}

fn bounds_of(t: &Tri) -> Aabb {
    let mut b = Aabb::from_point(t[0]);
    b.grow(t[1]);
    b.grow(t[2]);
    b
}

/// The blocks of a leaf of [`Kind::Ours4`]: first block in the low 28 bits, count above.
#[inline(always)]
fn leaf_blocks(payload: u32) -> std::ops::Range<usize> {
    let first = (payload & ((1 << 28) - 1)) as usize;
    first..first + (payload >> 28) as usize
}

/// Closest hit with turbid's BVH; `tris` are in leaf order.
#[inline(always)]
fn ours_closest(bvh: &Bvh, tris: &[Tri], r: &TestRay) -> (f32, u32) {
    let wr = WatertightRay::new(r.o, r.d);
    let mut id = u32::MAX;
    let t = bvh.traverse(r.o, r.d, r.t_max, |slot, t_max| {
        let [a, b, c] = tris[slot as usize];
        if let Some(h) = intersect_triangle(&wr, a, b, c, *t_max) {
            *t_max = h.t;
            id = slot;
        }
    });
    (if id == u32::MAX { f32::INFINITY } else { t }, id)
}

#[inline(always)]
fn ours_any(bvh: &Bvh, tris: &[Tri], r: &TestRay) -> bool {
    let wr = WatertightRay::new(r.o, r.d);
    bvh.any_hit(r.o, r.d, r.t_max, |slot, t_max| {
        let [a, b, c] = tris[slot as usize];
        intersect_triangle(&wr, a, b, c, t_max).is_some()
    })
}

fn obvhs_ray(r: &TestRay) -> obvhs::ray::Ray {
    obvhs::ray::Ray::new(r.o.to_array().into(), r.d.to_array().into(), 0.0, r.t_max)
}

#[inline(always)]
fn tri_t(wr: &WatertightRay, t: &Tri, t_max: f32) -> f32 {
    intersect_triangle(wr, t[0], t[1], t[2], t_max).map_or(f32::INFINITY, |h| h.t)
}

/// The hierarchies under test, each with its triangles in its own leaf order.
enum Accel {
    Ours(Bvh, Vec<Tri>),
    Ours4(LeafBvh, Vec<Triangle4>),
    Cw(CwBvh, Vec<Tri>),
    B2(Bvh2, Vec<Tri>),
}

impl Accel {
    fn closest(&self, r: &TestRay) -> f32 {
        match self {
            Accel::Ours(b, t) => ours_closest(b, t, r).0,
            Accel::Ours4(b, blocks) => {
                let wr = WatertightRay::new(r.o, r.d);
                let mut hit = false;
                let t = b.traverse(r.o, r.d, r.t_max, |leaf, t_max| {
                    for blk in &blocks[leaf_blocks(leaf)] {
                        if let Some((_, h)) = intersect_triangle4(&wr, blk, *t_max).nearest() {
                            *t_max = h.t;
                            hit = true;
                        }
                    }
                });
                if hit {
                    t
                } else {
                    f32::INFINITY
                }
            }
            Accel::Cw(b, tris) => {
                let wr = WatertightRay::new(r.o, r.d);
                let mut hit = RayHit::none();
                b.ray_traverse(obvhs_ray(r), &mut hit, |ray, id| {
                    tri_t(&wr, &tris[id], ray.tmax)
                });
                hit.t
            }
            Accel::B2(b, tris) => {
                let wr = WatertightRay::new(r.o, r.d);
                let mut hit = RayHit::none();
                b.ray_traverse(obvhs_ray(r), &mut hit, |ray, id| {
                    tri_t(&wr, &tris[id], ray.tmax)
                });
                hit.t
            }
        }
    }

    fn any(&self, r: &TestRay) -> bool {
        match self {
            Accel::Ours(b, t) => ours_any(b, t, r),
            Accel::Ours4(b, blocks) => {
                let wr = WatertightRay::new(r.o, r.d);
                b.any_hit(r.o, r.d, r.t_max, |leaf, t_max| {
                    blocks[leaf_blocks(leaf)]
                        .iter()
                        .any(|blk| intersect_triangle4(&wr, blk, t_max).mask != 0)
                })
            }
            Accel::Cw(b, tris) => {
                let wr = WatertightRay::new(r.o, r.d);
                !b.ray_traverse_miss(obvhs_ray(r), |ray, id| tri_t(&wr, &tris[id], ray.tmax))
            }
            Accel::B2(b, tris) => {
                let wr = WatertightRay::new(r.o, r.d);
                !b.ray_traverse_miss(obvhs_ray(r), |ray, id| tri_t(&wr, &tris[id], ray.tmax))
            }
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Ours,
    Ours4,
    ObvhsCw,
    ObvhsBvh2,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Ours => "turbid SAH BVH8",
            Kind::Ours4 => "turbid BVH8, 4-wide leaf",
            Kind::ObvhsCw => "obvhs CWBVH (medium)",
            Kind::ObvhsBvh2 => "obvhs BVH2 (medium)",
        }
    }

    fn build(self, tris: &[Tri]) -> Accel {
        let reorder = |ids: &[u32]| ids.iter().map(|&i| tris[i as usize]).collect::<Vec<_>>();
        let otris = || -> Vec<obvhs::triangle::Triangle> {
            tris.iter()
                .map(|t| obvhs::triangle::Triangle {
                    v0: t[0].to_array().into(),
                    v1: t[1].to_array().into(),
                    v2: t[2].to_array().into(),
                })
                .collect()
        };
        let params = BvhBuildParams::medium_build();
        match self {
            Kind::Ours => {
                let bounds: Vec<Aabb> = tris.iter().map(bounds_of).collect();
                let b = Bvh::build(&bounds);
                let t = reorder(&b.prim_order);
                Accel::Ours(b, t)
            }
            Kind::Ours4 => {
                let bounds: Vec<Aabb> = tris.iter().map(bounds_of).collect();
                let mut blocks = Vec::new();
                let b = Bvh::build(&bounds).with_leaf_payloads(|ids| {
                    let first = blocks.len() as u32;
                    for chunk in ids.chunks(4) {
                        let t: Vec<Tri> = chunk.iter().map(|&i| tris[i as usize]).collect();
                        blocks.push(Triangle4::new(&t));
                    }
                    first | (blocks.len() as u32 - first) << 28
                });
                Accel::Ours4(b, blocks)
            }
            Kind::ObvhsCw => {
                let b = build_cwbvh_from_tris(&otris(), params, &mut Duration::default());
                let t = reorder(&b.primitive_indices);
                Accel::Cw(b, t)
            }
            Kind::ObvhsBvh2 => {
                let b = build_bvh2_from_tris(&otris(), params, &mut Duration::default());
                let t = reorder(&b.primitive_indices);
                Accel::B2(b, t)
            }
        }
    }
}

fn make_rays(tris: &[Tri], bvh: &Bvh, bvh_tris: &[Tri], res: usize, n_random: usize) -> RaySets {
    let mut bounds = Aabb::EMPTY;
    for t in tris {
        bounds = bounds.union(&bounds_of(t));
    }
    let (center, radius) = bounds.bounding_sphere();
    // Camera in front of the mesh (+z), slightly above, 40° vertical field of view.
    let eye = center + Vec3::new(0.15, 0.25, 2.4) * radius;
    let fwd = (center - eye).normalize();
    let right = fwd.cross(Vec3::Y).normalize();
    let up = right.cross(fwd);
    let h = (20f32).to_radians().tan();
    let light = center + Vec3::new(1.0, 2.0, 1.5) * radius;
    let mut coherent = Vec::with_capacity(res * res);
    let mut coherent_shadow = Vec::with_capacity(res * res);
    for y in 0..res {
        for x in 0..res {
            let sx = (2.0 * (x as f32 + 0.5) / res as f32 - 1.0) * h;
            let sy = (1.0 - 2.0 * (y as f32 + 0.5) / res as f32) * h;
            let r = TestRay {
                o: eye,
                d: (fwd + sx * right + sy * up).normalize(),
                t_max: f32::INFINITY,
            };
            coherent.push(r);
            // Shadow ray from the visible point to a point light (the camera ray on a miss).
            let (t, slot) = ours_closest(bvh, bvh_tris, &r);
            if t.is_finite() {
                let p = r.o + t * r.d;
                let [a, b1, c] = bvh_tris[slot as usize];
                let n = (b1 - a).cross(c - a).normalize();
                let d = light - p;
                let o = offset_ray_origin(p, n, d);
                coherent_shadow.push(TestRay {
                    o,
                    d: light - o,
                    t_max: 1.0 - 1e-4,
                });
            } else {
                coherent_shadow.push(r);
            }
        }
    }
    let mut rng = Pcg32::new(2024, 11);
    let mut incoherent = Vec::with_capacity(n_random);
    let mut incoherent_shadow = Vec::with_capacity(n_random);
    for _ in 0..n_random {
        // Uniform direction on the sphere of radius 1.5 r around the mesh, towards a uniform
        // point inside its bounds.
        let z = 1.0 - 2.0 * rng.uniform();
        let phi = std::f32::consts::TAU * rng.uniform();
        let s = (1.0 - z * z).max(0.0).sqrt();
        let o = center + 1.5 * radius * Vec3::new(s * phi.cos(), s * phi.sin(), z);
        let u = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform());
        let target = bounds.min + u * (bounds.max - bounds.min);
        let d = target - o;
        incoherent.push(TestRay {
            o,
            d: d.normalize(),
            t_max: f32::INFINITY,
        });
        incoherent_shadow.push(TestRay { o, d, t_max: 1.0 });
    }
    RaySets {
        coherent,
        coherent_shadow,
        incoherent,
        incoherent_shadow,
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn time_build(kind: Kind, tris: &[Tri], threads: usize, reps: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut ms: Vec<f64> = (0..reps)
        .map(|_| {
            pool.install(|| {
                let t0 = Instant::now();
                let a = kind.build(tris);
                let dt = t0.elapsed().as_secs_f64() * 1e3;
                drop(black_box(a));
                dt
            })
        })
        .collect();
    median(&mut ms)
}

struct Row {
    name: &'static str,
    build1: f64,
    build2: f64,
    /// M rays/s: coherent closest, incoherent closest, coherent shadow, incoherent shadow.
    mrays: [f64; 4],
}

fn bench_mesh(label: &str, tris: &[Tri], kinds: &[Kind], reps: usize, build_reps: usize) {
    println!(
        "\n== {label}: {} triangles ==",
        tris.len().to_string().as_str()
    );
    let accels: Vec<Accel> = kinds.iter().map(|k| k.build(tris)).collect();
    let Accel::Ours(ours, ours_tris) = &accels[0] else {
        unreachable!("turbid's BVH comes first")
    };
    let rays = make_rays(tris, ours, ours_tris, 1024, 1 << 20);
    // Correctness: identical closest-hit distances and any-hit answers on every ray.
    for (k, a) in kinds.iter().zip(&accels).skip(1) {
        for (set_name, set, shadow) in [
            ("coherent", &rays.coherent, &rays.coherent_shadow),
            ("incoherent", &rays.incoherent, &rays.incoherent_shadow),
        ] {
            let mut bad_t = 0usize;
            let mut first = None;
            for (i, r) in set.iter().enumerate() {
                let (ta, tb) = (accels[0].closest(r), a.closest(r));
                let same = (ta.is_infinite() && tb.is_infinite())
                    || (ta - tb).abs() <= 1e-4 * ta.abs().max(tb.abs());
                if !same {
                    bad_t += 1;
                    first.get_or_insert((i, ta, tb));
                }
            }
            let bad_any = shadow
                .iter()
                .filter(|r| accels[0].any(r) != a.any(r))
                .count();
            let hits = set
                .iter()
                .filter(|r| accels[0].closest(r).is_finite())
                .count();
            let occl = shadow.iter().filter(|r| accels[0].any(r)).count();
            println!(
                "check {:<22} {set_name:<10}: {bad_t} closest-hit mismatches, {bad_any} any-hit \
                 mismatches of {} rays ({hits} hit, {occl} shadow rays occluded){}",
                k.name(),
                set.len(),
                first.map_or(String::new(), |(i, ta, tb)| format!(
                    "; first at ray {i}: {ta} vs {tb}"
                )),
            );
        }
    }
    let mut samples = vec![[const { Vec::<f64>::new() }; 4]; kinds.len()];
    let sets = [
        &rays.coherent,
        &rays.incoherent,
        &rays.coherent_shadow,
        &rays.incoherent_shadow,
    ];
    for _ in 0..reps {
        for (q, set) in sets.iter().enumerate() {
            for (ai, a) in accels.iter().enumerate() {
                let t0 = Instant::now();
                if q < 2 {
                    let mut sum = 0.0f32;
                    for r in set.iter() {
                        let t = a.closest(r);
                        if t.is_finite() {
                            sum += t;
                        }
                    }
                    black_box(sum);
                } else {
                    let mut n = 0u32;
                    for r in set.iter() {
                        n += a.any(r) as u32;
                    }
                    black_box(n);
                }
                let dt = t0.elapsed().as_secs_f64();
                samples[ai][q].push(set.len() as f64 / dt / 1e6);
            }
        }
    }
    drop(accels);
    let mut rows = Vec::new();
    for (ai, &k) in kinds.iter().enumerate() {
        let mut mrays = [0.0; 4];
        for q in 0..4 {
            mrays[q] = median(&mut samples[ai][q]);
        }
        rows.push(Row {
            name: k.name(),
            build1: time_build(k, tris, 1, build_reps),
            build2: time_build(k, tris, 2, build_reps),
            mrays,
        });
    }
    println!(
        "{:<22} | {:>10} | {:>10} | {:>9} | {:>9} | {:>9} | {:>9}",
        "BVH", "build 1T", "build 2T", "closest", "closest", "shadow", "shadow"
    );
    println!(
        "{:<22} | {:>10} | {:>10} | {:>9} | {:>9} | {:>9} | {:>9}",
        "", "ms", "ms", "coherent", "incoh.", "coherent", "incoh."
    );
    for r in &rows {
        println!(
            "{:<22} | {:>10.1} | {:>10.1} | {:>9.2} | {:>9.2} | {:>9.2} | {:>9.2}",
            r.name, r.build1, r.build2, r.mrays[0], r.mrays[1], r.mrays[2], r.mrays[3]
        );
    }
    println!(
        "(traversal in M rays/s, single thread, median of {reps}; builds median of {build_reps})"
    );
}

/// An n×n height field over [0, 200]² (two triangles per cell), wavy like an ocean patch.
fn grid(n: usize) -> Vec<Tri> {
    let h = 200.0 / n as f32;
    let p = |i: usize, j: usize| {
        let (x, z) = (i as f32 * h, j as f32 * h);
        Vec3::new(x, 0.8 * (0.13 * x).sin() * (0.07 * z + 0.3 * x).cos(), z)
    };
    let mut tris = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    tris
}

/// Build times only (median of `reps`), in 1- and 2-thread pools.
fn bench_builds(label: &str, tris: &[Tri], kinds: &[Kind], reps: usize) {
    println!("\n== {label}: {} triangles, builds ==", tris.len());
    for &k in kinds {
        let b1 = time_build(k, tris, 1, reps);
        let b2 = time_build(k, tris, 2, reps);
        println!(
            "{:<22} | build 1T {b1:>8.1} ms | build 2T {b2:>8.1} ms",
            k.name()
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let opt = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .map(|s| s.parse::<usize>().expect("a number"))
    };
    let reps = opt("--reps").unwrap_or(5);
    let levels = opt("--levels").unwrap_or(3);
    let small = args.iter().any(|a| a == "--small");
    let ours_only = args.iter().any(|a| a == "--ours-only");
    let kinds: &[Kind] = if ours_only {
        &[Kind::Ours, Kind::Ours4]
    } else {
        &[Kind::Ours, Kind::Ours4, Kind::ObvhsCw, Kind::ObvhsBvh2]
    };

    if let Some(n) = opt("--grid") {
        bench_builds(&format!("{n}² height field"), &grid(n), kinds, reps);
        return;
    }

    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/meshes/stanford-bunny.obj"
    );
    let (mut v, f) = load_obj(path);
    let to_tris = |v: &[Vec3], f: &[[u32; 3]]| -> Vec<Tri> {
        f.iter()
            .map(|&[a, b, c]| [v[a as usize], v[b as usize], v[c as usize]])
            .collect()
    };
    let bunny = to_tris(&v, &f);
    bench_mesh("Stanford bunny", &bunny, kinds, reps, 2 * reps + 1);
    if !small {
        let mut faces = f;
        for _ in 0..levels {
            faces = subdivide(&mut v, &faces, 0.05);
        }
        let big = to_tris(&v, &faces);
        drop(faces);
        bench_mesh(
            &format!("bunny subdivided {levels}x"),
            &big,
            kinds,
            reps,
            reps,
        );
    }
}
