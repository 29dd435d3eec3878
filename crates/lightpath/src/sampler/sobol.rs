//! The first two dimensions of the base-2 Sobol' sequence (Sobol' 1967), hash-based Owen
//! scrambling, and the padded per-pixel Sobol' sampler built on them.
//!
//! A Sobol' point is a matrix–vector product over GF(2): bit `k` of the index selects column
//! `k` of the dimension's generator matrix, and the selected columns are xor-ed. Dimension 0 is
//! the van der Corput sequence (the identity matrix: the index's bits reversed). Dimension 1
//! takes its columns from Joe and Kuo's direction numbers for the first primitive polynomial,
//! x + 1 (degree s = 1, a = 0, m₁ = 1; S. Joe and F. Y. Kuo 2008, "Constructing Sobol sequences
//! with better two-dimensional projections", SIAM J. Sci. Comput. 30(5), table row d = 2).
//! Together they are a (0, 2)-sequence: every aligned block of 2^m consecutive points has
//! exactly one point in each elementary interval [a/2^i, (a+1)/2^i) × [b/2^j, (b+1)/2^j) with
//! i + j = m.

use super::permutation::permutation_element;
use super::rng::mix_bits;
use super::unit_f32;
use glam::Vec2;

/// Generator matrix columns of dimension 1, column `k` for index bit `k`, as 32-bit fractions.
const MATRIX_1: [u32; 32] = direction_numbers(1, 0, &[1]);

/// The 32 direction numbers v_k = m_k / 2^k (as 32-bit fractions) of the primitive polynomial
/// of degree `s` with interior coefficients `a` (most significant first) and initial odd
/// integers `m_init`, by the recurrence of Bratley and Fox (1988, "Algorithm 659: Implementing
/// Sobol's quasirandom sequence generator", ACM TOMS 14(1)) in Joe and Kuo's form v_k = v_{k−s} ⊕ (v_{k−s} ≫ s) ⊕ ⨁_{j<s} a_j v_{k−j}.
const fn direction_numbers(s: usize, a: u32, m_init: &[u32]) -> [u32; 32] {
    let mut v = [0u32; 32];
    let mut k = 0;
    while k < 32 {
        v[k] = if k < s {
            m_init[k] << (31 - k)
        } else {
            let mut x = v[k - s] ^ (v[k - s] >> s);
            let mut j = 1;
            while j < s {
                if (a >> (s - 1 - j)) & 1 == 1 {
                    x ^= v[k - j];
                }
                j += 1;
            }
            x
        };
        k += 1;
    }
    v
}

/// [`MATRIX_1`] applied to each byte of an index: `BYTES_1[b][x]` is the xor of the columns
/// that the set bits of byte value `x` select in byte `b`, so a product takes four lookups.
const BYTES_1: [[u32; 256]; 4] = {
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            let mut k = 0;
            while k < 8 {
                if (x >> k) & 1 == 1 {
                    t[b][x] ^= MATRIX_1[8 * b + k];
                }
                k += 1;
            }
            x += 1;
        }
        b += 1;
    }
    t
};

/// [`BYTES_1`] with every entry's bits reversed: the xor of reversed columns is the reversed
/// product, and the scramble works on reversed fractions.
const BYTES_1_REVERSED: [[u32; 256]; 4] = {
    let mut t = BYTES_1;
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            t[b][x] = t[b][x].reverse_bits();
            x += 1;
        }
        b += 1;
    }
    t
};

/// Dimension `dim` (0 or 1) of Sobol' point `index` as a 32-bit fraction with its bits
/// reversed (dimension 0's reversed is the index itself). Only the low 32 bits of the index
/// matter: higher ones select columns below 2⁻³².
fn sobol_reversed(index: u64, dim: usize) -> u32 {
    let i = index as u32;
    match dim {
        0 => i,
        1 => (0..4).fold(0, |v, b| v ^ BYTES_1_REVERSED[b][((i >> (8 * b)) & 0xff) as usize]),
        _ => unreachable!("only the first two Sobol' dimensions are tabulated"),
    }
}

/// Dimension `dim` (0 or 1) of Sobol' point `index`, as a 32-bit fraction.
#[cfg(test)]
pub fn sobol_sample(index: u64, dim: usize) -> u32 {
    sobol_reversed(index, dim).reverse_bits()
}

/// An Owen scramble of the 32-bit fraction `v` chosen by `seed`: each bit is flipped by a hash
/// of the bits above it, so the map is a nested uniform-style permutation of the elementary
/// intervals and keeps every (0, m, 2)-net a net.
#[cfg(test)]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    owen_scramble_reversed(v.reverse_bits(), seed)
}

/// The Owen scramble of the fraction whose reversed bits are `x`, in normal bit order. The hash
/// is Laine and Karras's in bit-reversed form (B. Burley 2020, "Practical Hash-based Owen
/// Scrambling", JCGT 9(4)) with N. Vegdahl's better-mixing constants ("Building a Better LK
/// Hash", 2021): in reversed order a bit may only depend on lower ones, which multiplication by
/// an even number and addition respect. Taking the input reversed saves the two reversals of
/// the Sobol' value (dimension 0 is a reversal itself, dimension 1 has reversed tables).
fn owen_scramble_reversed(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x.reverse_bits()
}

/// Dimension 0 of Sobol' point `index`, Owen-scrambled by the low half of `seeds`.
pub fn scrambled_1d(index: u64, seeds: u64) -> f32 {
    unit_f32(owen_scramble_reversed(sobol_reversed(index, 0), seeds as u32))
}

/// Dimensions 0 and 1 of Sobol' point `index`, Owen-scrambled by the two halves of `seeds`.
pub fn scrambled_2d(index: u64, seeds: u64) -> Vec2 {
    let y = owen_scramble_reversed(sobol_reversed(index, 1), (seeds >> 32) as u32);
    Vec2::new(scrambled_1d(index, seeds), unit_f32(y))
}

/// Owen-scrambled Sobol' points for each pixel alone: every draw takes the pixel's samples from
/// the sequence's first `spp` points, in an order permuted per (pixel, dimension), and
/// scrambles them per (pixel, dimension) (pbrt-v4's `PaddedSobolSampler`). The permutations
/// pair the draws' orders uniformly at random. Owen-scrambling the index instead (Burley 2020's
/// shuffle) would be cheaper, but its nested permutations pair the draws alike: samples 2k and
/// 2k + 1 would land in opposite halves of every draw at once.
#[derive(Clone, Copy, Debug)]
pub struct PaddedSobol {
    spp: u32,
}

impl PaddedSobol {
    pub fn new(spp: u32) -> PaddedSobol {
        PaddedSobol { spp }
    }

    /// The stream of sample `index` of the pixel whose hash (with the seed) is `pixel_key`.
    pub fn stream(&self, pixel_key: u64, index: u32) -> Stream {
        Stream { pixel_key, index, spp: self.spp }
    }
}

/// One sample's state in [`PaddedSobol`].
#[derive(Clone, Debug)]
pub struct Stream {
    pixel_key: u64,
    index: u32,
    spp: u32,
}

impl Stream {
    /// The point index of this sample in draw `dim`, and that draw's scramble seeds.
    fn point(&self, dim: u32) -> (u64, u64) {
        let key = mix_bits(self.pixel_key ^ mix_bits(dim as u64 + 1));
        (permutation_element(self.index, self.spp, key) as u64, mix_bits(key))
    }

    pub fn get_1d(&mut self, dim: u32) -> f32 {
        let (i, seeds) = self.point(dim);
        scrambled_1d(i, seeds)
    }

    pub fn get_2d(&mut self, dim: u32) -> Vec2 {
        let (i, seeds) = self.point(dim);
        scrambled_2d(i, seeds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first six points, worked out by hand from the columns 1/2, 3/4, 5/8 (m = 1, 3, 5).
    #[test]
    fn first_points_match_the_direction_numbers() {
        let expect = [(0.0, 0.0), (0.5, 0.5), (0.25, 0.75), (0.75, 0.25), (0.125, 0.625), (0.625, 0.125)];
        for (i, (x, y)) in expect.into_iter().enumerate() {
            let p = |d| sobol_sample(i as u64, d) as f64 / 2f64.powi(32);
            assert_eq!((p(0), p(1)), (x, y), "point {i}");
        }
        // m_k for k = 1..=8 from the recurrence m_k = 2 m_{k−1} ⊕ m_{k−1}: 1, 3, 5, 15, 17, 51, 85, 255.
        for (k, m) in [1u32, 3, 5, 15, 17, 51, 85, 255].into_iter().enumerate() {
            assert_eq!(MATRIX_1[k], m << (31 - k), "column {k}");
        }
    }

    /// The byte tables give the matrix–vector product bit by bit.
    #[test]
    fn byte_tables_match_the_columns() {
        for i in (0..1000u64).map(mix_bits).chain([0, 1, u32::MAX as u64]) {
            let i = i as u32;
            let direct = (0..32).filter(|k| (i >> k) & 1 == 1).fold(0, |v, k| v ^ MATRIX_1[k]);
            assert_eq!(sobol_sample(i as u64, 1), direct, "index {i:#x}");
        }
    }

    /// The scramble keeps the leading bits' partition: values sharing their top j bits still
    /// share them after scrambling (what makes it preserve elementary intervals), and it
    /// permutes, never merges, distinct values.
    #[test]
    fn owen_scramble_is_nested_and_bijective() {
        let seed = 0x1234_5678;
        for j in 1..12 {
            for v in (0u32..200).map(|i| mix_bits(i as u64) as u32) {
                let w = v ^ (mix_bits(v as u64 + 7) as u32 >> j); // same top j bits as v
                let (a, b) = (owen_scramble(v, seed), owen_scramble(w, seed));
                assert_eq!(a >> (32 - j), b >> (32 - j), "top {j} bits of {v:#x} and {w:#x}");
            }
        }
        let mut seen: Vec<u32> = (0u32..1 << 12).map(|v| owen_scramble(v << 20, seed) >> 20).collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), 1 << 12);
    }
}
