//! bsdf (in progress).
