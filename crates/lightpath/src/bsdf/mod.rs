//! BSDFs in the local shading frame.
//!
//! Conventions (see ARCHITECTURE.md): `wo` points toward the previous path vertex (the camera
//! side), `wi` is the sampled direction toward the next vertex or the light; both point away
//! from the surface, are unit length and are given in the local frame where +z is the shading
//! normal on the side `wo` lies. `eval` returns f(wo, wi) **without** the cosine; pdfs are per
//! unit solid angle. A delta lobe's `BsdfSample::pdf` is the probability of having chosen it
//! and its `f` already contains the delta's weight divided by the cosine.

mod diffuse;
mod material;

pub use diffuse::Diffuse;
pub use material::{Material, SurfaceBsdf};

use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::scene::BsdfDesc;

/// A sampled direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled direction (local frame when returned by [`Bsdf`], world by [`SurfaceBsdf`]).
    pub wi: Vec3,
    /// f(wo, wi) without the cosine.
    pub f: Rgb,
    /// Solid-angle pdf of `wi` (a lobe probability for delta lobes).
    pub pdf: f32,
    /// True when a delta lobe was sampled: no MIS, the light sample could not have found `wi`.
    pub specular: bool,
}

/// The closed set of BSDF models.
#[derive(Clone, Debug)]
pub enum Bsdf {
    /// Lambertian reflection.
    Diffuse(Diffuse),
}

impl Bsdf {
    /// The BSDF a description names.
    pub fn new(desc: &BsdfDesc) -> Bsdf {
        match desc {
            BsdfDesc::Diffuse { reflectance } => Bsdf::Diffuse(Diffuse::new(*reflectance)),
        }
    }
    /// f(wo, wi), without the cosine. Zero for delta lobes.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.eval(wo, wi),
        }
    }
    /// Samples `wi` given `wo`; `uc` picks a lobe, `u` the direction within it.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wo, uc, u),
        }
    }
    /// Solid-angle pdf with which `sample` returns `wi`. Zero for delta lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wo, wi),
        }
    }
    /// True when every lobe is a delta (light sampling cannot help).
    pub fn is_delta(&self) -> bool {
        match self {
            Bsdf::Diffuse(_) => false,
        }
    }
}
