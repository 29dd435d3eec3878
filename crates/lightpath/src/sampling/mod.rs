//! Sampling math: warps from the unit square to common domains, the equal-area
//! square–sphere mapping, multiple importance sampling weights and tabulated distributions.
//! Everything here is pure math on `glam` vectors and slices; nothing depends on scene types.
//!
//! Warps come in triples: `sample_X(u)` maps uniform random numbers in `[0, 1)²` to the domain,
//! `X_pdf(..)` is the density of that mapping (with respect to area on planar domains and to
//! solid angle on directions), and `invert_X(..)` maps a point of the domain back to the `u`
//! that produces it (`invert_X(sample_X(u)) ≈ u`), which is what sample-space techniques such as
//! path guiding or primary-sample-space mutations need.

pub mod bilinear2d;
pub mod distribution;
pub mod distribution2d;
pub mod equal_area;
pub mod medium;
pub mod mis;
pub mod warp;
pub mod windowed2d;

pub use bilinear2d::Bilinear2D;
pub use distribution::{AliasTable, Distribution1D};
pub use distribution2d::Distribution2D;
pub use equal_area::{equal_area_sphere_to_square, equal_area_square_to_sphere};
pub use medium::{
    exponential_pdf, henyey_greenstein, invert_exponential, invert_henyey_greenstein, sample_exponential,
    sample_henyey_greenstein,
};
pub use mis::{balance_heuristic, power_heuristic};
pub use warp::*;
pub use windowed2d::WindowedDistribution2D;

/// The largest `f32` below 1 (`1 - 2^-24`): random numbers and remapped sample values are
/// clamped to it so that they stay in the half-open interval `[0, 1)`.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;
