//! Pseudo-random permutations of `0..n` without tables: element `i` of the permutation chosen
//! by a 64-bit key, in O(1) expected time (Kensler 2013, "Correlated Multi-Jittered Sampling",
//! Pixar technical memo 13-01, §3).
//!
//! A keyed bijection of `0..2^k` (the smallest power of two ≥ n) is applied to `i`, and again to
//! its result while that is ≥ n ("cycle walking"): following a cycle of a bijection until it
//! re-enters `0..n` gives a bijection of `0..n`. Fewer than two steps are needed on average. As
//! in Kensler's construction the result is then rotated by a keyed offset modulo n, which makes
//! each element exactly uniform over keys even where the bijections of a tiny domain are not.

use super::rng::mix_bits;

/// Element `i` (< `n`) of the permutation of `0..n` that `key` selects.
pub fn permutation_element(i: u32, n: u32, key: u64) -> u32 {
    debug_assert!(i < n, "permutation element {i} of {n}");
    let mask = ((n as u64).next_power_of_two() - 1) as u32;
    // Round keys: successive states of a 64-bit LCG (Knuth's MMIX constants) started from a
    // hash of the key; only their high halves and middle bits are used, which are well mixed.
    let mut state = mix_bits(key);
    let rounds: [u64; ROUNDS] = std::array::from_fn(|_| {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        state
    });
    let mut x = i;
    loop {
        x = bijection(x, mask, &rounds);
        if x < n {
            // The rotation: ⌊u·n⌋ for the last state's low half u, uniform in 0..n.
            let offset = (((rounds[ROUNDS - 1] & 0xffff_ffff) * n as u64) >> 32) as u32;
            return if x >= n - offset { x - (n - offset) } else { x + offset };
        }
    }
}

/// Rounds of [`bijection`], each with its own key: fewer (or keys repeating between rounds)
/// leave domains of a few elements measurably non-uniform in the pair test below.
const ROUNDS: usize = 8;

/// A bijection of `0..=mask` (`mask` = 2^k − 1): rounds of xor with a key, multiplication by an
/// odd key (which carries low bits into high ones), addition of a key and an xorshift to the
/// right (which carries high bits down). Each step is invertible modulo 2^k, so the composition
/// is too.
fn bijection(mut x: u32, mask: u32, rounds: &[u64; ROUNDS]) -> u32 {
    let shift = mask.count_ones().div_ceil(2).max(1);
    for &k in rounds {
        let (a, m) = ((k >> 32) as u32, (k >> 16) as u32 | 1);
        x = ((x ^ a).wrapping_mul(m).wrapping_add(a >> 16)) & mask;
        x ^= x >> shift;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::chi2_discrete;

    #[test]
    fn is_a_permutation_for_any_length() {
        for n in [1u32, 2, 3, 5, 16, 17, 100, 1000, 4096] {
            for key in 0..20u64 {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permutation_element(i, n, mix_bits(key));
                    assert!(p < n && !seen[p as usize], "n = {n}, key {key}: {i} ↦ {p} twice or out of range");
                    seen[p as usize] = true;
                }
            }
        }
    }

    /// Over random keys, element i is uniform over 0..n and the pair (π(i), π(j)) is uniform
    /// over the n(n − 1) distinct pairs: what padding needs to decorrelate two draws.
    #[test]
    fn elements_and_pairs_are_uniform_over_keys() {
        let family = 8; // χ² tests below, for the Šidák correction
        for n in [3u32, 5, 16, 24] {
            let mut key = 0u64;
            chi2_discrete(
                &format!("permutation_element_{n}"),
                &vec![1.0; n as usize],
                |_| {
                    key += 1;
                    permutation_element(2, n, mix_bits(key)) as usize
                },
                200_000,
                family,
            )
            .assert_passed();
            let mut key = 0u64;
            let weights: Vec<f64> = (0..n * n).map(|c| if c / n == c % n { 0.0 } else { 1.0 }).collect();
            chi2_discrete(
                &format!("permutation_pair_{n}"),
                &weights,
                |_| {
                    key += 1;
                    let k = mix_bits(key ^ 0xabc);
                    (permutation_element(1, n, k) * n + permutation_element(n - 1, n, k)) as usize
                },
                200_000,
                family,
            )
            .assert_passed();
        }
    }
}
