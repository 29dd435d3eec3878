//! Samplers: where a pixel sample's uniform random numbers come from.
//!
//! A render draws, for sample `index` of `pixel`, a [`SampleStream`] and takes its numbers one
//! 1D or 2D draw at a time, always in the same order (the layout is named in one place,
//! [`crate::integrator::samples`]). Every value is a pure function of (pixel, sample index,
//! dimension, seed), so images do not depend on thread count or scheduling. The dimension of a
//! draw is the count of numbers drawn before it (a 1D draw takes one, a 2D draw two), as in
//! pbrt-v4.
//!
//! The samplers (a closed set, [`SamplerKind`]):
//!
//! - **independent**: PCG32 numbers, independent across samples and dimensions (Mitsuba's and
//!   pbrt's `independent`).
//! - **stratified**: each draw puts the pixel's samples in a fixed grid of strata, one sample
//!   per stratum, jittered inside it; the pairing of strata across draws is a pseudo-random
//!   permutation per (pixel, dimension) ("padding", pbrt-v4's `StratifiedSampler`).
//! - **sobol**: each draw takes the pixel's samples from the 2D Sobol' (0, 2)-sequence, Owen
//!   scrambled, with the sample order permuted per (pixel, dimension) (pbrt-v4's
//!   `PaddedSobolSampler`; Mitsuba's `ldsampler` is the same construction with a random-digit
//!   scramble). A pixel's samples form a (0, m, 2)-net in every draw when their count is 2^m.
//! - **zsobol**: one Owen-scrambled Sobol' sequence for the whole image, its points dealt to
//!   pixels in Morton (Z) order with a random base-4 digit permutation per draw, so that
//!   neighbouring pixels get complementary points and the error is blue noise (Ahmed & Wonka
//!   2020, "Screen-Space Blue-Noise Diffusion of Monte Carlo Sampling Error via Hierarchical
//!   Ordering of Pixels"; pbrt-v4's `ZSobolSampler`). A pixel's samples still form a
//!   (0, m, 2)-net in every draw when its sample count is 2^m.
//!
//! Each draw of the stratified and Sobol' samplers is its own point set, randomised
//! independently of the other draws (padding): no two decisions share a dimension, and every
//! single sample is uniform over all its dimensions jointly, which keeps the estimate
//! unbiased, while the stratification within each draw lowers its variance.

mod permutation;
pub mod rng;
mod sobol;
mod stratified;
mod zsobol;

pub use rng::{mix_bits, Pcg32};
pub use stratified::strata_grid;

use crate::scene::{SamplerDesc, SamplerKind};
use glam::{UVec2, Vec2};
use sobol::PaddedSobol;
use stratified::Stratified;
use zsobol::ZSobol;

/// The spacing of the grid of values samplers return: 2⁻²⁴, the f32 resolution below 1.
const TO_UNIT: f32 = 1.0 / (1u32 << 24) as f32;

/// The top 24 bits of `v` as a number in [0, 1), exactly (never rounded up to 1).
fn unit_f32(v: u32) -> f32 {
    (v >> 8) as f32 * TO_UNIT
}

/// A sampler set up for one render: its kind, seed, sample count and image size.
#[derive(Clone, Copy, Debug)]
pub struct Sampler {
    seed: u64,
    kind: Kind,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Independent,
    Stratified(Stratified),
    Sobol(PaddedSobol),
    ZSobol(ZSobol),
}

impl Sampler {
    /// The sampler `desc` names for an image of `resolution` pixels (ZSobol orders all of
    /// them). `desc.spp` must be between 1 and 2²⁴ (the scene checks it).
    pub fn new(desc: &SamplerDesc, resolution: UVec2) -> Sampler {
        assert!((1..=MAX_SPP).contains(&desc.spp), "spp {} out of range", desc.spp);
        let kind = match desc.kind {
            SamplerKind::Independent => Kind::Independent,
            SamplerKind::Stratified { jitter } => Kind::Stratified(Stratified::new(desc.spp, jitter)),
            SamplerKind::Sobol => Kind::Sobol(PaddedSobol::new(desc.spp)),
            SamplerKind::ZSobol => Kind::ZSobol(ZSobol::new(desc.spp, resolution, desc.seed)),
        };
        Sampler { seed: desc.seed, kind }
    }

    /// The random stream of sample `index` of `pixel`.
    pub fn stream(&self, pixel: UVec2, index: u32) -> SampleStream {
        // The independent numbers of this sample (also the stratified sampler's jitter).
        let key = pixel_key(self.seed, pixel);
        let rng = || Pcg32::new(mix_bits(key ^ mix_bits(index as u64 + 1)), key >> 1);
        let state = match &self.kind {
            Kind::Independent => State::Independent(rng()),
            Kind::Stratified(s) => State::Stratified(s.stream(key, index, rng())),
            Kind::Sobol(s) => State::Sobol(s.stream(key, index)),
            Kind::ZSobol(s) => State::ZSobol(s.stream(pixel, index)),
        };
        SampleStream { dim: 0, state, sample: (self.seed, pixel, index) }
    }
}

/// The seed and pixel in one key.
fn pixel_key(seed: u64, pixel: UVec2) -> u64 {
    mix_bits(seed ^ mix_bits(((pixel.y as u64) << 32) | pixel.x as u64))
}

/// A pixel sample's own generator for decisions that take an unbounded count of numbers
/// (tracking through heterogeneous media), which no sample dimension can hold: seeded by
/// (seed, pixel, sample index) only, so images do not depend on the thread count, and made
/// at its first use, so paths that never need it pay nothing.
#[derive(Clone, Debug)]
pub struct TrackingRng {
    sample: (u64, UVec2, u32),
    rng: Option<Pcg32>,
}

impl TrackingRng {
    /// The generator, made on the first call.
    pub fn get(&mut self) -> &mut Pcg32 {
        let (seed, pixel, index) = self.sample;
        self.rng.get_or_insert_with(|| {
            // Keyed apart from the independent sampler's own generator for this sample.
            let key = mix_bits(pixel_key(seed, pixel) ^ mix_bits(u64::from(index) ^ 0x6c8e_9cf5_7032_79b5));
            Pcg32::new(key, key >> 1)
        })
    }
}

impl SampleStream {
    /// Makes this the stream of sample `index` of `pixel`, as [`Sampler::stream`] would give
    /// it, keeping ZSobol's per-pixel work when the pixel is the one before, and its cache's
    /// allocation always (a render reuses one stream per row).
    pub fn restart(&mut self, sampler: &Sampler, pixel: UVec2, index: u32) {
        match &mut self.state {
            State::ZSobol(s) => {
                s.restart(pixel, index);
                self.dim = 0;
                self.sample = (sampler.seed, pixel, index);
            }
            _ => *self = sampler.stream(pixel, index),
        }
    }
}

/// The largest sample count: stratified draws need strata at least one 2⁻²⁴ step wide.
pub const MAX_SPP: u32 = 1 << 24;

/// The numbers of one pixel sample, drawn dimension after dimension.
#[derive(Clone, Debug)]
pub struct SampleStream {
    /// Numbers drawn so far: the dimension of the next draw.
    dim: u32,
    state: State,
    /// Seed, pixel and sample index, for [`SampleStream::tracking_rng`].
    sample: (u64, UVec2, u32),
}

#[derive(Clone, Debug)]
enum State {
    Independent(Pcg32),
    Stratified(stratified::Stream),
    Sobol(sobol::Stream),
    ZSobol(zsobol::Stream),
}

impl SampleStream {
    /// Next dimension, uniform in [0, 1).
    pub fn next_1d(&mut self) -> f32 {
        let d = self.dim;
        self.dim = d.wrapping_add(1);
        match &mut self.state {
            State::Independent(rng) => rng.next_f32(),
            State::Stratified(s) => s.get_1d(d),
            State::Sobol(s) => s.get_1d(d),
            State::ZSobol(s) => s.get_1d(d),
        }
    }

    /// Next two dimensions, uniform in [0, 1)².
    pub fn next_2d(&mut self) -> Vec2 {
        let d = self.dim;
        self.dim = d.wrapping_add(2);
        match &mut self.state {
            State::Independent(rng) => {
                let x = rng.next_f32();
                Vec2::new(x, rng.next_f32())
            }
            State::Stratified(s) => s.get_2d(d),
            State::Sobol(s) => s.get_2d(d),
            State::ZSobol(s) => s.get_2d(d),
        }
    }

    /// Passes over the next `n` dimensions without computing their numbers, for decisions a
    /// path does not make: the draws after it get the dimensions, and the values, they would
    /// have had if the numbers had been drawn.
    pub fn skip(&mut self, n: u32) {
        self.dim = self.dim.wrapping_add(n);
        match &mut self.state {
            // One PCG output per dimension.
            State::Independent(rng) => rng.advance(n as u64),
            State::Stratified(s) => s.skip(n),
            // Random access by dimension: nothing to step.
            State::Sobol(_) | State::ZSobol(_) => {}
        }
    }

    /// This pixel sample's own generator for tracking ([`TrackingRng`]).
    pub fn tracking_rng(&self) -> TrackingRng {
        TrackingRng { sample: self.sample, rng: None }
    }

    /// The dimension of the next draw (the count of numbers drawn so far).
    pub fn dimension(&self) -> u32 {
        self.dim
    }
}
