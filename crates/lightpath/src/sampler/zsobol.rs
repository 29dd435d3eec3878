//! The ZSobol sampler (A. G. M. Ahmed and P. Wonka 2020, "Screen-Space Blue-Noise Diffusion of
//! Monte Carlo Sampling Error via Hierarchical Ordering of Pixels", ACM TOG 39(6); pbrt-v4's
//! `ZSobolSampler`).
//!
//! One Owen-scrambled 2D Sobol' sequence covers the whole image: sample `i` of pixel `p` is
//! point number `(morton(p) << log2 spp) | i` after a random permutation of that number's
//! base-4 digits. Each digit is permuted by one of the 24 permutations of {0, 1, 2, 3}, chosen
//! by a hash of the digits above it and of the draw's dimension: a nested permutation, so the
//! samples of a pixel, of a 2 × 2 block of pixels, of a 4 × 4 block and so on are still
//! aligned blocks of the sequence, hence (0, m, 2)-nets, while which block goes where is
//! random. Neighbouring pixels therefore receive complementary parts of one net, which is what
//! makes the error blue noise. Each draw has its own digit permutation and scramble, so draws
//! are decorrelated from one another.
//!
//! With a sample count that is not a power of two, each pixel owns a block of the next power of
//! two and uses its first `spp` points (pbrt-v4 instead renders the power of two below).

use super::rng::mix_bits;
use super::sobol::{scrambled_1d, scrambled_2d};
use glam::{UVec2, Vec2};

/// The sampler's constants for one render.
#[derive(Clone, Copy, Debug)]
pub struct ZSobol {
    /// ⌈log2 spp⌉: the index bits of a pixel's own block.
    log2_spp: u32,
    /// Base-4 digits of a point number: the Morton code of the (power-of-two) image and the
    /// pixel's block, rounded up to whole digits.
    digits: u32,
    seed: u64,
    /// 1 when log2 spp is odd: the lowest bit is then a digit of its own, so digit `i` covers
    /// bits `2i − odd` and `2i − odd + 1`.
    odd: u32,
    /// The lowest digit wholly above the sample index bits.
    first: u32,
    /// Digits from this one on depend only on the point-number bits above the lowest digit,
    /// `morton >> key_shift`, so a pixel's next samples reuse them.
    split: u32,
    key_shift: u32,
}

impl ZSobol {
    pub fn new(spp: u32, resolution: UVec2, seed: u64) -> ZSobol {
        let log2_spp = spp.next_power_of_two().trailing_zeros();
        let log2_res = resolution.max_element().next_power_of_two().trailing_zeros();
        let odd = log2_spp & 1;
        let first = (log2_spp + odd) / 2;
        let split = (odd + 1).min(first);
        ZSobol {
            log2_spp,
            digits: log2_res + log2_spp.div_ceil(2),
            seed,
            odd,
            first,
            split,
            key_shift: 2 * split - odd,
        }
    }

    pub fn stream(&self, pixel: UVec2, index: u32) -> Stream {
        Stream {
            z: *self,
            morton: (morton2(pixel) << self.log2_spp) | index as u64,
            per_dim: Box::new([PerDim::STALE; CACHED_DIMS]),
        }
    }

    /// Draw `dim`'s per-pixel values for the pixel of point number `morton`.
    fn per_dim(&self, morton: u64, dim: u32) -> PerDim {
        let dim_key = mix_bits(self.seed ^ mix_bits(((dim as u64) << 32) | 0x5a5a));
        // The per-draw scramble seeds are the same for every pixel: the digit permutation
        // alone tells pixels apart.
        let seeds = mix_bits(self.seed ^ mix_bits(dim as u64 + 1));
        let block = self.permute_digits(morton, dim_key, self.first, self.digits);
        PerDim { pixel: morton >> self.log2_spp, dim_key, seeds, block, upper_key: u64::MAX, upper: 0, lowest: 0 }
    }

    /// Digits `from..to` of the point number `morton` permuted, each by one of the 24
    /// permutations of {0, 1, 2, 3} chosen by a hash of the digits above it and `dim_key`, in
    /// place.
    fn permute_digits(&self, morton: u64, dim_key: u64, from: u32, to: u32) -> u64 {
        let mut index = 0u64;
        for i in from.max(self.odd)..to {
            let shift = 2 * i - self.odd;
            let digit = (morton >> shift) & 3;
            let p = digit_permutation(morton >> (shift + 2), dim_key);
            index |= (PERMUTATIONS[p][digit as usize] as u64) << shift;
        }
        index
    }
}

/// Draws whose per-pixel work a stream keeps: enough for 18 bounces of the path tracer's
/// layout (4 camera numbers, 7 per bounce).
const CACHED_DIMS: usize = 128;

/// What a draw's point needs that is the same for every sample of a pixel.
#[derive(Clone, Copy, Debug)]
struct PerDim {
    /// The pixel's Morton code these values are for (`u64::MAX`: none yet).
    pixel: u64,
    /// The draw's key for the digit permutations.
    dim_key: u64,
    /// The draw's Owen scramble seeds.
    seeds: u64,
    /// The permuted digits above the sample index: the pixel's block in this draw.
    block: u64,
    /// The permuted index digits above the lowest one, `upper`, for the point-number bits
    /// `upper_key` they depend on: the same for four consecutive samples. The lowest digit's
    /// permutation (a row of `PERMUTATIONS`) depends on the same bits, so it is kept too.
    upper_key: u64,
    upper: u64,
    lowest: u8,
}

impl PerDim {
    /// Values for no pixel.
    const STALE: PerDim =
        PerDim { pixel: u64::MAX, dim_key: 0, seeds: 0, block: 0, upper_key: u64::MAX, upper: 0, lowest: 0 };
}

/// Interleaves the bits of x (even positions) and y (odd positions).
fn morton2(p: UVec2) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut x = v as u64;
        x = (x | (x << 16)) & 0x0000_ffff_0000_ffff;
        x = (x | (x << 8)) & 0x00ff_00ff_00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333_3333_3333;
        (x | (x << 1)) & 0x5555_5555_5555_5555
    }
    spread(p.x) | (spread(p.y) << 1)
}

/// Which of the 24 permutations permutes a digit, from the point-number bits `above` it and
/// the draw's key: a hash, uniform in 0..24.
fn digit_permutation(above: u64, dim_key: u64) -> usize {
    (((mix_bits(above ^ dim_key) >> 32) * 24) >> 32) as usize
}

/// The 24 permutations of {0, 1, 2, 3}: entry `p` decodes `p` in the factorial number system
/// (its Lehmer code), so every permutation appears exactly once.
const PERMUTATIONS: [[u8; 4]; 24] = {
    let mut table = [[0u8; 4]; 24];
    let mut p = 0;
    while p < 24 {
        let (mut left, mut code, mut k) = ([0u8, 1, 2, 3], p, 0);
        while k < 4 {
            let f = [6, 2, 1, 1][k]; // (3 − k)!: the choices left after this one
            let pick = code / f;
            code %= f;
            table[p][k] = left[pick];
            let mut j = pick; // remove the pick from the digits left
            while j + 1 < 4 - k {
                left[j] = left[j + 1];
                j += 1;
            }
            k += 1;
        }
        p += 1;
    }
    table
};

/// One sample's state in [`ZSobol`]. It keeps, per draw, the work that depends only on the
/// pixel (the permutation of the Morton digits, the draw's keys), so that the pixel's further
/// samples ([`Stream::restart`]) only permute the digits of their index.
#[derive(Clone, Debug)]
pub struct Stream {
    z: ZSobol,
    /// The unpermuted point number: Morton code of the pixel, then the sample index.
    morton: u64,
    /// Per draw, its values for the pixel they name. Boxed, so that the other samplers'
    /// streams stay small.
    per_dim: Box<[PerDim; CACHED_DIMS]>,
}

impl Stream {
    /// The stream of sample `index` of `pixel`, keeping the per-pixel work when the pixel is
    /// the one before (and the allocation either way).
    pub fn restart(&mut self, pixel: UVec2, index: u32) {
        self.morton = (morton2(pixel) << self.z.log2_spp) | index as u64;
    }

    /// The point number of this sample in draw `dim` and the draw's scramble seeds: its base-4
    /// digits permuted, each by a hash of the digits above it. With an odd log2 spp the lowest
    /// bit is a digit of its own, flipped by a hash likewise, so that a pixel's block stays
    /// aligned.
    fn point(&mut self, dim: u32) -> (u64, u64) {
        let (z, morton) = (self.z, self.morton);
        let mut uncached = PerDim::STALE;
        let d = self.per_dim.get_mut(dim as usize).unwrap_or(&mut uncached);
        if d.pixel != morton >> z.log2_spp {
            *d = z.per_dim(morton, dim);
        }
        let key = morton >> z.key_shift;
        if d.upper_key != key {
            // The lowest permuted digit, if any (`odd..split` is one digit or none), is the
            // one just below `key`'s bits: its permutation is chosen by `key` itself.
            d.upper = z.permute_digits(morton, d.dim_key, z.split, z.first);
            d.lowest = digit_permutation(key, d.dim_key) as u8;
            d.upper_key = key;
        }
        let mut index = d.block | d.upper;
        if z.odd < z.split {
            let digit = (morton >> z.odd) & 3;
            index |= (PERMUTATIONS[d.lowest as usize][digit as usize] as u64) << z.odd;
        }
        if z.odd == 1 {
            index |= (morton & 1) ^ (mix_bits((morton >> 1) ^ d.dim_key) & 1);
        }
        (index, d.seeds)
    }

    pub fn get_1d(&mut self, dim: u32) -> f32 {
        let (index, seeds) = self.point(dim);
        scrambled_1d(index, seeds)
    }

    pub fn get_2d(&mut self, dim: u32) -> Vec2 {
        let (index, seeds) = self.point(dim);
        scrambled_2d(index, seeds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digit_permutations_are_the_24_distinct_ones() {
        let mut all = PERMUTATIONS.to_vec();
        for p in &all {
            let mut s = *p;
            s.sort_unstable();
            assert_eq!(s, [0, 1, 2, 3], "{p:?} is not a permutation");
        }
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), 24);
    }

    #[test]
    fn morton_interleaves_x_then_y() {
        assert_eq!(morton2(UVec2::new(1, 0)), 1);
        assert_eq!(morton2(UVec2::new(0, 1)), 2);
        assert_eq!(morton2(UVec2::new(3, 5)), 0b10_01_11);
        assert_eq!(morton2(UVec2::new(u32::MAX, 0)), 0x5555_5555_5555_5555);
    }

    /// A restarted stream draws what a fresh one of the same sample does, whatever the draws
    /// before it cached, for the same pixel or another.
    #[test]
    fn restart_matches_a_fresh_stream() {
        for spp in [1u32, 8, 32, 5] {
            let z = ZSobol::new(spp, UVec2::new(37, 20), 3);
            let mut reused = z.stream(UVec2::new(33, 17), 0);
            for (x, y, i) in
                [(33, 17, 0), (33, 17, spp - 1), (33, 17, spp / 2), (34, 17, 0), (34, 17, spp - 1), (0, 0, 0)]
            {
                let pixel = UVec2::new(x, y);
                reused.restart(pixel, i);
                let mut fresh = z.stream(pixel, i);
                for dim in [0, 2, 5, 7, 200, 127, 2] {
                    assert_eq!(
                        reused.get_2d(dim),
                        fresh.get_2d(dim),
                        "spp {spp}, pixel {pixel}, sample {i}, dim {dim}"
                    );
                }
            }
        }
    }

    /// The digit permutation is a bijection of point numbers: distinct (pixel, index) pairs of
    /// an image get distinct points in every draw, and a pixel's samples an aligned block.
    #[test]
    fn pixels_get_distinct_aligned_blocks() {
        for spp in [1u32, 2, 8, 16, 5] {
            let z = ZSobol::new(spp, UVec2::new(6, 5), 7);
            let block = spp.next_power_of_two() as u64;
            for dim in [0, 3, 10] {
                let mut points = Vec::new();
                for y in 0..5 {
                    for x in 0..6 {
                        let starts: Vec<u64> =
                            (0..spp).map(|i| z.stream(UVec2::new(x, y), i).point(dim).0 / block).collect();
                        assert!(starts.iter().all(|&s| s == starts[0]), "spp {spp}: pixel ({x}, {y}) not in one block");
                        points.extend((0..spp).map(|i| z.stream(UVec2::new(x, y), i).point(dim).0));
                    }
                }
                let n = points.len();
                points.sort_unstable();
                points.dedup();
                assert_eq!(points.len(), n, "spp {spp}, dim {dim}: two samples share a point");
            }
        }
    }
}
