//! Per-sample random numbers. Every value is a pure function of (pixel, sample index,
//! dimension, seed), so images do not depend on thread count or scheduling.

pub mod rng;

pub use rng::{mix_bits, Pcg32};
