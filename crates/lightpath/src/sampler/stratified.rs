//! Jittered stratification with padding (pbrt-v4's `StratifiedSampler`, Mitsuba's
//! `stratified`): each 1D draw splits [0, 1) into `spp` strata and each 2D draw splits [0, 1)²
//! into an `nx × ny = spp` grid; a pixel's samples visit the strata in an order permuted per
//! (pixel, dimension), and each sample is jittered uniformly inside its stratum.
//!
//! The grid is the most nearly square factorisation of `spp` (pbrt-v4's rule when the sample
//! count is given on its command line): `ny` the largest divisor ≤ √spp, `nx = spp / ny`. A
//! prime count gives a 1 × spp grid, stratified along y only.

use super::permutation::permutation_element;
use super::rng::{mix_bits, Pcg32};
use super::TO_UNIT;
use glam::Vec2;

/// The `nx × ny` grid of a 2D draw's strata for `spp` samples: `ny` the largest divisor of
/// `spp` that is at most √spp.
pub fn strata_grid(spp: u32) -> (u32, u32) {
    let mut ny = spp.isqrt();
    while spp % ny != 0 {
        ny -= 1;
    }
    (spp / ny, ny)
}

/// The strata of one pixel's samples.
#[derive(Clone, Copy, Debug)]
pub struct Stratified {
    nx: u32,
    ny: u32,
    /// False: samples at the strata's centres (a deterministic rule; biased, as in Mitsuba and
    /// pbrt, where `jitter` false exists for comparison).
    jitter: bool,
}

impl Stratified {
    pub fn new(spp: u32, jitter: bool) -> Stratified {
        let (nx, ny) = strata_grid(spp);
        Stratified { nx, ny, jitter }
    }

    /// The stream of sample `index` of the pixel whose hash (with the seed) is `pixel_key`,
    /// jittered by `rng`.
    pub fn stream(&self, pixel_key: u64, index: u32, rng: Pcg32) -> Stream {
        Stream { strata: *self, pixel_key, index, rng }
    }
}

/// One sample's state in [`Stratified`].
#[derive(Clone, Debug)]
pub struct Stream {
    strata: Stratified,
    pixel_key: u64,
    index: u32,
    rng: Pcg32,
}

impl Stream {
    /// The stratum (of `nx·ny`) this sample takes in draw `dim`.
    fn stratum(&self, dim: u32) -> u32 {
        let Stratified { nx, ny, .. } = self.strata;
        permutation_element(self.index, nx * ny, mix_bits(self.pixel_key ^ mix_bits(dim as u64 + 1)))
    }

    /// 24 uniform bits of jitter, or the middle of the stratum.
    fn jitter(&mut self) -> u32 {
        if self.strata.jitter {
            self.rng.next_u32() >> 8
        } else {
            1 << 23
        }
    }

    /// Passes over `n` dimensions: each takes one jitter number.
    pub fn skip(&mut self, n: u32) {
        if self.strata.jitter {
            self.rng.advance(n as u64);
        }
    }

    pub fn get_1d(&mut self, dim: u32) -> f32 {
        let Stratified { nx, ny, .. } = self.strata;
        let s = self.stratum(dim);
        in_stratum(s, nx * ny, self.jitter())
    }

    pub fn get_2d(&mut self, dim: u32) -> Vec2 {
        let nx = self.strata.nx;
        let s = self.stratum(dim);
        let (jx, jy) = (self.jitter(), self.jitter());
        Vec2::new(in_stratum(s % nx, nx, jx), in_stratum(s / nx, self.strata.ny, jy))
    }
}

/// The point of stratum `s` of `n` equal strata of [0, 1) that the 24-bit `jitter` selects,
/// among the multiples of 2⁻²⁴ inside the stratum, and exactly inside it (a float expression
/// like (s + j)/n alone can round onto the next stratum's edge, or onto 1). The grid point is
/// found in f64, within one step of exact, and moved into the stratum by integer checks.
fn in_stratum(s: u32, n: u32, jitter: u32) -> f32 {
    let scale = (1u64 << 24) as f64;
    let mut g = ((s as f64 + jitter as f64 / scale) / n as f64 * scale) as u64;
    let (lo, hi, n) = ((s as u64) << 24, (s as u64 + 1) << 24, n as u64);
    if g * n < lo {
        g += 1;
    } else if g * n >= hi {
        g -= 1;
    }
    g as f32 * TO_UNIT
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_are_the_most_square_factorisations() {
        for (spp, nx, ny) in [(1, 1, 1), (4, 2, 2), (8, 4, 2), (12, 4, 3), (16, 4, 4), (7, 7, 1), (18, 6, 3)] {
            assert_eq!(strata_grid(spp), (nx, ny), "spp {spp}");
        }
    }

    /// The extreme jitters stay inside the stratum, whatever the count; the middle one is the
    /// centre up to the grid spacing.
    #[test]
    fn points_stay_inside_their_stratum() {
        for n in [1u32, 3, 7, 10, 1000, 1 << 24] {
            for s in [0, n / 2, n - 1] {
                for j in [0, 1 << 23, (1 << 24) - 1] {
                    let u = in_stratum(s, n, j) as f64;
                    assert!(u * n as f64 >= s as f64 && u * (n as f64) < (s + 1) as f64, "{u} in {s}/{n}");
                }
                let centre = (s as f64 + 0.5) / n as f64;
                assert!((in_stratum(s, n, 1 << 23) as f64 - centre).abs() <= 1.0 / (1 << 24) as f64);
            }
        }
    }
}
