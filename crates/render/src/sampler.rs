//! Samplers. Every number a sampler returns is a pure function of (seed, pixel, sample index,
//! dimension), so an image does not depend on how work is split over threads or processes.

use glam::{UVec2, Vec2};

/// The largest f32 below 1.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// 64-bit finaliser (Stafford's "Mix13" variant of the SplitMix64 / MurmurHash3 finaliser).
#[inline]
pub fn mix_bits(mut v: u64) -> u64 {
    v ^= v >> 31;
    v = v.wrapping_mul(0x7fb5_d329_728e_a185);
    v ^= v >> 27;
    v = v.wrapping_mul(0x81da_def4_bc2d_d44d);
    v ^= v >> 33;
    v
}

/// Hash of a few 64-bit words.
#[inline]
pub fn hash(words: &[u64]) -> u64 {
    let mut h = 0x9e37_79b9_7f4a_7c15u64;
    for &w in words {
        h = mix_bits(h ^ w.wrapping_add(0x9e37_79b9_7f4a_7c15).wrapping_add(h << 6));
    }
    h
}

/// PCG32 (O'Neill 2014): a small, fast generator with 2⁶⁴ period per stream and O(log n) skip-ahead.
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

const PCG_MULT: u64 = 0x5851_f42d_4c95_7f2d;

impl Pcg32 {
    /// A generator on stream `seq` starting from `seed`.
    pub fn new(seed: u64, seq: u64) -> Self {
        let mut r = Self {
            state: 0,
            inc: (seq << 1) | 1,
        };
        r.next_u32();
        r.state = r.state.wrapping_add(seed);
        r.next_u32();
        r
    }
    /// Next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }
    /// Uniform float in [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f32 {
        ((self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)).min(ONE_MINUS_EPSILON)
    }
    /// Advances the generator by `delta` steps (Brown 1994, arbitrary-stride LCG jump).
    pub fn advance(&mut self, mut delta: u64) {
        let (mut cur_mult, mut cur_plus) = (PCG_MULT, self.inc);
        let (mut acc_mult, mut acc_plus) = (1u64, 0u64);
        while delta > 0 {
            if delta & 1 == 1 {
                acc_mult = acc_mult.wrapping_mul(cur_mult);
                acc_plus = acc_plus.wrapping_mul(cur_mult).wrapping_add(cur_plus);
            }
            cur_plus = cur_mult.wrapping_add(1).wrapping_mul(cur_plus);
            cur_mult = cur_mult.wrapping_mul(cur_mult);
            delta >>= 1;
        }
        self.state = acc_mult.wrapping_mul(self.state).wrapping_add(acc_plus);
    }
}

/// Dimensions reserved per sample in [`IndependentSampler`]: a path may use up to this many
/// numbers before two samples' streams overlap.
const DIMENSIONS_PER_SAMPLE: u64 = 1 << 16;

/// The PCG32 jump over one sample's [`DIMENSIONS_PER_SAMPLE`] steps: state ↦ mult·state +
/// plus·inc. `advance`'s squarings with inc = 1; the increment term is linear in inc.
const SAMPLE_JUMP: (u64, u64) = {
    let (mut mult, mut plus) = (PCG_MULT, 1u64);
    let mut steps = DIMENSIONS_PER_SAMPLE;
    while steps > 1 {
        plus = mult.wrapping_add(1).wrapping_mul(plus);
        mult = mult.wrapping_mul(mult);
        steps >>= 1;
    }
    (mult, plus)
};

/// Independent uniform random numbers, keyed by (seed, pixel) to pick a PCG stream and by
/// (sample index, dimension) to position in it (as pbrt-v4's IndependentSampler).
#[derive(Clone, Debug)]
pub struct IndependentSampler {
    seed: u64,
    rng: Pcg32,
    /// The pixel and sample index `sample_state` belongs to: the render loop takes a pixel's
    /// samples in order, and one [`SAMPLE_JUMP`] from the previous sample's start replaces the
    /// stream's hashing and an O(log n) advance. The numbers are the same either way.
    last: Option<(UVec2, u32)>,
    /// The generator's state at dimension 0 of sample `last`.
    sample_state: u64,
}

impl IndependentSampler {
    /// A sampler for the scene's `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            seed,
            rng: Pcg32::new(0, 0),
            last: None,
            sample_state: 0,
        }
    }

    /// Positions the generator at dimension 0 of sample `index` of `pixel`.
    #[inline]
    fn start(&mut self, pixel: UVec2, index: u32) {
        match self.last {
            Some((p, i)) if p == pixel && i == index => {}
            Some((p, i)) if p == pixel && i.checked_add(1) == Some(index) => {
                let (mult, plus) = SAMPLE_JUMP;
                self.sample_state = mult
                    .wrapping_mul(self.sample_state)
                    .wrapping_add(plus.wrapping_mul(self.rng.inc));
            }
            _ => {
                let key = hash(&[pixel.x as u64, pixel.y as u64, self.seed]);
                self.rng = Pcg32::new(mix_bits(key ^ 0x5bd1_e995), key);
                self.rng.advance(index as u64 * DIMENSIONS_PER_SAMPLE);
                self.sample_state = self.rng.state;
            }
        }
        self.last = Some((pixel, index));
        self.rng.state = self.sample_state;
    }
}

/// The second dimension of the Sobol sequence (primitive polynomial x + 1): direction numbers
/// v₀ = 2³¹, vᵢ = vᵢ₋₁ ⊕ (vᵢ₋₁ >> 1) (Joe & Kuo 2008, dimension 2).
const SOBOL_DIM1: [u32; 32] = {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut i = 1;
    while i < 32 {
        v[i] = v[i - 1] ^ (v[i - 1] >> 1);
        i += 1;
    }
    v
};

/// Sobol sample `a` in dimension 0 (van der Corput: bit reversal) or 1, as 32 bits.
#[inline]
fn sobol_bits(mut a: u64, dim: usize) -> u32 {
    if dim == 0 {
        return (a as u32).reverse_bits();
    }
    let mut v = 0u32;
    let mut i = 0;
    while a != 0 && i < 32 {
        if a & 1 == 1 {
            v ^= SOBOL_DIM1[i];
        }
        a >>= 1;
        i += 1;
    }
    v
}

/// Owen scrambling by a hash-driven nested permutation of bits (Laine & Karras 2011, as used by
/// Burley 2020 and pbrt-v4's FastOwenScrambler).
#[inline]
fn fast_owen_scramble(mut v: u32, seed: u32) -> u32 {
    v = v.reverse_bits();
    v ^= v.wrapping_mul(0x3d20_adea);
    v = v.wrapping_add(seed);
    v = v.wrapping_mul((seed >> 16) | 1);
    v ^= v.wrapping_mul(0x0552_6c56);
    v ^= v.wrapping_mul(0x53a2_2864);
    v.reverse_bits()
}

#[inline]
fn bits_to_unit(v: u32) -> f32 {
    (v as f32 * (1.0 / 4_294_967_296.0)).min(ONE_MINUS_EPSILON)
}

/// Interleaves the bits of x and y (Morton order).
#[inline]
fn morton2(x: u32, y: u32) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut v = v as u64;
        v = (v | (v << 16)) & 0x0000_ffff_0000_ffff;
        v = (v | (v << 8)) & 0x00ff_00ff_00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        v = (v | (v << 1)) & 0x5555_5555_5555_5555;
        v
    }
    spread(x) | (spread(y) << 1)
}

/// All 24 permutations of four base-4 digits.
const PERMUTATIONS: [[u8; 4]; 24] = [
    [0, 1, 2, 3],
    [0, 1, 3, 2],
    [0, 2, 1, 3],
    [0, 2, 3, 1],
    [0, 3, 2, 1],
    [0, 3, 1, 2],
    [1, 0, 2, 3],
    [1, 0, 3, 2],
    [1, 2, 0, 3],
    [1, 2, 3, 0],
    [1, 3, 2, 0],
    [1, 3, 0, 2],
    [2, 1, 0, 3],
    [2, 1, 3, 0],
    [2, 0, 1, 3],
    [2, 0, 3, 1],
    [2, 3, 0, 1],
    [2, 3, 1, 0],
    [3, 1, 2, 0],
    [3, 1, 0, 2],
    [3, 2, 1, 0],
    [3, 2, 0, 1],
    [3, 0, 2, 1],
    [3, 0, 1, 2],
];

/// Owen-scrambled Sobol points distributed over pixels in Morton order with randomly permuted
/// base-4 digits (Ahmed & Wonka 2020, "Screen-space blue-noise diffusion of Monte Carlo
/// sampling error via hierarchical ordering of pixels"; pbrt-v4's ZSobolSampler). Each pixel
/// gets a well-stratified (0, 2)-sequence in every pair of dimensions, and neighbouring pixels
/// get decorrelated ones.
#[derive(Clone, Debug)]
pub struct ZSobolSampler {
    seed: u64,
    log2_spp: u32,
    n_base4_digits: u32,
    morton_index: u64,
    /// [`ZSobolSampler::scramble_hash`] of the first dimensions, which every sample uses.
    dim_hashes: Box<[u64; ZSobolSampler::CACHED_DIMS]>,
}

impl ZSobolSampler {
    /// A sampler for `spp` samples per pixel (rounded up to a power of two for the digit
    /// layout; any count may be used) over an image of `resolution`.
    pub fn new(spp: u32, resolution: UVec2, seed: u64) -> Self {
        let log2_spp = spp.max(1).next_power_of_two().trailing_zeros();
        let res = resolution.x.max(resolution.y).max(1).next_power_of_two();
        let log4_res = res.trailing_zeros().div_ceil(2);
        let n_base4_digits = log4_res + log2_spp.div_ceil(2);
        Self {
            seed,
            log2_spp,
            n_base4_digits,
            morton_index: 0,
            dim_hashes: Box::new(std::array::from_fn(|d| Self::hash_of(d as u32, seed))),
        }
    }

    /// Dimensions whose scrambling seed is precomputed.
    const CACHED_DIMS: usize = 64;

    fn hash_of(dim: u32, seed: u64) -> u64 {
        hash(&[dim as u64, seed])
    }

    /// The Owen scrambling seeds of dimension `dim` (low and high 32 bits for the two axes).
    #[inline]
    fn scramble_hash(&self, dim: u32) -> u64 {
        match self.dim_hashes.get(dim as usize) {
            Some(&h) => h,
            None => Self::hash_of(dim, self.seed),
        }
    }

    fn start(&mut self, pixel: UVec2, index: u32) {
        self.morton_index = (morton2(pixel.x, pixel.y) << self.log2_spp) | index as u64;
    }

    fn sample_index(&self, dim: u32) -> u64 {
        let mut index = 0u64;
        let pow2 = self.log2_spp & 1 == 1;
        let last = if pow2 { 1 } else { 0 };
        let dim_mask = 0x5555_5555u64.wrapping_mul(dim as u64);
        let mut i = self.n_base4_digits as i32 - 1;
        while i >= last {
            let shift = 2 * i as u32 - if pow2 { 1 } else { 0 };
            let digit = (self.morton_index >> shift) & 3;
            let higher = self.morton_index >> (shift + 2);
            let p = ((mix_bits(higher ^ dim_mask) >> 24) % 24) as usize;
            index |= (PERMUTATIONS[p][digit as usize] as u64) << shift;
            i -= 1;
        }
        if pow2 {
            let digit = self.morton_index & 1;
            index |= digit ^ (mix_bits((self.morton_index >> 1) ^ dim_mask) & 1);
        }
        index
    }

    fn get_1d(&self, dim: u32) -> f32 {
        let index = self.sample_index(dim);
        let h = self.scramble_hash(dim) as u32;
        bits_to_unit(fast_owen_scramble(sobol_bits(index, 0), h))
    }

    fn get_2d(&self, dim: u32) -> Vec2 {
        let index = self.sample_index(dim);
        let h = self.scramble_hash(dim);
        Vec2::new(
            bits_to_unit(fast_owen_scramble(sobol_bits(index, 0), h as u32)),
            bits_to_unit(fast_owen_scramble(sobol_bits(index, 1), (h >> 32) as u32)),
        )
    }
}

/// The samplers turbid offers.
#[derive(Clone, Debug)]
pub enum SamplerKind {
    /// Independent uniform numbers (Mitsuba's `independent`).
    Independent(IndependentSampler),
    /// Owen-scrambled Sobol in Morton order (pbrt-v4's `zsobol`).
    ZSobol(ZSobolSampler),
}

/// A sampler positioned at one (pixel, sample index); hands out consecutive dimensions.
#[derive(Clone, Debug)]
pub struct Sampler {
    kind: SamplerKind,
    dim: u32,
}

impl Sampler {
    /// Wraps a sampler kind.
    pub fn new(kind: SamplerKind) -> Self {
        Self { kind, dim: 0 }
    }
    /// Positions the sampler at sample `index` of `pixel`, dimension 0.
    pub fn start_pixel_sample(&mut self, pixel: UVec2, index: u32) {
        self.dim = 0;
        match &mut self.kind {
            SamplerKind::Independent(s) => s.start(pixel, index),
            SamplerKind::ZSobol(s) => s.start(pixel, index),
        }
    }
    /// The next uniform number in [0, 1).
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        let d = self.dim;
        self.dim += 1;
        match &mut self.kind {
            SamplerKind::Independent(s) => s.rng.uniform(),
            SamplerKind::ZSobol(s) => s.get_1d(d),
        }
    }
    /// The next pair of uniform numbers in [0, 1)².
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let d = self.dim;
        self.dim += 2;
        match &mut self.kind {
            SamplerKind::Independent(s) => {
                let x = s.rng.uniform();
                Vec2::new(x, s.rng.uniform())
            }
            SamplerKind::ZSobol(s) => s.get_2d(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg_advance_matches_stepping() {
        let mut a = Pcg32::new(42, 54);
        let mut b = a.clone();
        for _ in 0..1000 {
            a.next_u32();
        }
        b.advance(1000);
        assert_eq!(a.next_u32(), b.next_u32());
    }

    /// The stream of (seed, pixel, index) as defined: hash the pixel, advance to the sample.
    fn independent_reference(seed: u64, pixel: UVec2, index: u32, n: usize) -> Vec<f32> {
        let key = hash(&[pixel.x as u64, pixel.y as u64, seed]);
        let mut rng = Pcg32::new(mix_bits(key ^ 0x5bd1_e995), key);
        rng.advance(index as u64 * DIMENSIONS_PER_SAMPLE);
        (0..n).map(|_| rng.uniform()).collect()
    }

    /// Consecutive samples of a pixel take a jump from the previous one; any order of
    /// (pixel, index) gives the reference stream.
    #[test]
    fn independent_jumps_equal_the_reference_stream() {
        let seed = 1234;
        let mut s = Sampler::new(SamplerKind::Independent(IndependentSampler::new(seed)));
        let order = [
            (UVec2::new(3, 5), 0u32),
            (UVec2::new(3, 5), 1),
            (UVec2::new(3, 5), 2),
            (UVec2::new(3, 5), 2),
            (UVec2::new(3, 5), 7),
            (UVec2::new(3, 5), 8),
            (UVec2::new(4, 5), 9),
            (UVec2::new(4, 5), 10),
            (UVec2::new(3, 5), 3),
            (UVec2::new(0, 0), u32::MAX - 1),
            (UVec2::new(0, 0), u32::MAX),
            (UVec2::new(0, 0), 0),
        ];
        for (pixel, index) in order {
            s.start_pixel_sample(pixel, index);
            let got: Vec<f32> = (0..9).map(|_| s.next_1d()).collect();
            assert_eq!(
                got,
                independent_reference(seed, pixel, index, 9),
                "{pixel} {index}"
            );
        }
        // A long run of a pixel's samples stays on the reference.
        for index in 0..300 {
            s.start_pixel_sample(UVec2::new(17, 2), index);
            let got = s.next_2d();
            let want = independent_reference(seed, UVec2::new(17, 2), index, 2);
            assert_eq!([got.x, got.y], [want[0], want[1]], "{index}");
        }
    }

    #[test]
    fn samples_are_pure_functions_of_their_keys() {
        for kind in [
            SamplerKind::Independent(IndependentSampler::new(7)),
            SamplerKind::ZSobol(ZSobolSampler::new(16, UVec2::new(64, 32), 7)),
        ] {
            let mut s = Sampler::new(kind);
            s.start_pixel_sample(UVec2::new(3, 5), 9);
            let a: Vec<f32> = (0..10).map(|_| s.next_1d()).collect();
            s.start_pixel_sample(UVec2::new(10, 1), 2);
            s.next_2d();
            s.start_pixel_sample(UVec2::new(3, 5), 9);
            let b: Vec<f32> = (0..10).map(|_| s.next_1d()).collect();
            assert_eq!(a, b);
            assert!(a.iter().all(|v| (0.0..1.0).contains(v)));
        }
    }

    /// Each pixel's first 2-D pattern of a power-of-four sample count is stratified: one point
    /// per cell of the 4×4 (for 16 spp) grid, the (0, 2)-sequence property.
    #[test]
    fn zsobol_stratifies_each_pixel() {
        let spp = 16;
        let s = ZSobolSampler::new(spp, UVec2::new(16, 16), 3);
        for pixel in [UVec2::new(0, 0), UVec2::new(5, 9), UVec2::new(15, 15)] {
            let mut sampler = Sampler::new(SamplerKind::ZSobol(s.clone()));
            let mut cells = vec![0; 16];
            for i in 0..spp {
                sampler.start_pixel_sample(pixel, i);
                sampler.next_1d();
                let p = sampler.next_2d();
                cells[(p.x * 4.0) as usize * 4 + (p.y * 4.0) as usize] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "pixel {pixel}: {cells:?}");
        }
    }

    /// The cached scrambling seeds give the numbers of the defining hash, below and above
    /// the cached dimensions.
    #[test]
    fn zsobol_cached_hashes_equal_the_definition() {
        let seed = 99;
        let mut s = ZSobolSampler::new(8, UVec2::new(40, 30), seed);
        s.start(UVec2::new(7, 11), 5);
        for dim in 0..(ZSobolSampler::CACHED_DIMS as u32 + 8) {
            let h = hash(&[dim as u64, seed]);
            let index = s.sample_index(dim);
            let want = Vec2::new(
                bits_to_unit(fast_owen_scramble(sobol_bits(index, 0), h as u32)),
                bits_to_unit(fast_owen_scramble(sobol_bits(index, 1), (h >> 32) as u32)),
            );
            assert_eq!(s.get_2d(dim), want, "dim {dim}");
            assert_eq!(s.get_1d(dim), want.x, "dim {dim}");
        }
    }

    #[test]
    fn zsobol_mean_is_unbiased() {
        let s = ZSobolSampler::new(64, UVec2::new(32, 32), 11);
        let mut sampler = Sampler::new(SamplerKind::ZSobol(s));
        let mut acc = 0.0f64;
        let mut n = 0;
        for y in 0..32 {
            for x in 0..32 {
                for i in 0..64 {
                    sampler.start_pixel_sample(UVec2::new(x, y), i);
                    for _ in 0..5 {
                        acc += sampler.next_1d() as f64;
                        n += 1;
                    }
                }
            }
        }
        assert!((acc / n as f64 - 0.5).abs() < 1e-3);
    }
}
