//! # lightpath
//!
//! A physically based Monte Carlo path tracer. It estimates the rendering equation
//! `L_o = L_e + ∫ f_r L_i cos θ dω` with next-event estimation and BSDF sampling combined by
//! multiple importance sampling, and Russian roulette.
//!
//! Reading order for newcomers: [`math`] and [`color`] → [`sampling`] (pure warps and
//! distributions) → [`geometry`] and [`accel`] (meshes, ray–triangle, BVH) → [`bsdf`] and
//! [`light`] → [`camera`], [`sampler`] and [`film`] → [`integrator`] (the path-tracing loop) →
//! [`scene`] and [`render`]; [`stats`] and [`metrics`] measure images against references. Conventions (directions, measures, units) are in `ARCHITECTURE.md`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod accel;
pub mod bsdf;
pub mod camera;
pub mod color;
pub mod film;
pub mod geometry;
pub mod integrator;
pub mod light;
pub mod math;
pub mod medium;
pub mod metrics;
pub mod render;
pub mod sampler;
pub mod sampling;
pub mod scene;
pub mod spectrum;
pub mod stats;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod texture;

pub use color::Rgb;
