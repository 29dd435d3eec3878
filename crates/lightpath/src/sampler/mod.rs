//! Per-sample random numbers. Every value is a pure function of (pixel, sample index,
//! dimension, seed): a sample's generator is seeded from a hash of the first three, and
//! dimensions are consumed in a fixed order, so images do not depend on thread count or
//! scheduling.

pub mod rng;

pub use rng::{mix_bits, Pcg32};

use glam::{UVec2, Vec2};

/// The independent sampler (Mitsuba's `independent`): uniform PCG32 numbers.
#[derive(Clone, Copy, Debug)]
pub struct IndependentSampler {
    seed: u64,
}

impl IndependentSampler {
    /// A sampler whose every sequence derives from `seed`.
    pub fn new(seed: u64) -> IndependentSampler {
        IndependentSampler { seed }
    }
    /// The random stream of sample `index` of `pixel`.
    pub fn stream(&self, pixel: UVec2, index: u32) -> SampleStream {
        let key = mix_bits(self.seed ^ mix_bits(((pixel.y as u64) << 32) | pixel.x as u64));
        SampleStream { rng: Pcg32::new(mix_bits(key ^ mix_bits(index as u64 + 1)), key >> 1) }
    }
}

/// The numbers of one pixel sample, drawn dimension after dimension.
#[derive(Clone, Debug)]
pub struct SampleStream {
    rng: Pcg32,
}

impl SampleStream {
    /// Next dimension, uniform in [0, 1).
    pub fn next_1d(&mut self) -> f32 {
        self.rng.next_f32()
    }
    /// Next two dimensions, uniform in [0, 1)².
    pub fn next_2d(&mut self) -> Vec2 {
        let x = self.rng.next_f32();
        Vec2::new(x, self.rng.next_f32())
    }
}
