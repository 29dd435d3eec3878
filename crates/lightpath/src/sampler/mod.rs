//! sampler (in progress).
