//! Materials: which BSDF a surface shows on each side, and the world-space wrapper the
//! integrator uses at a hit.

use super::{Bsdf, BsdfSample};
use crate::color::Rgb;
use crate::math::{Frame, Vec2, Vec3};
use crate::scene::MaterialDesc;

/// A surface's BSDFs. Mitsuba semantics: the side is decided by `wo` against the shading
/// normal; without a `back` BSDF the surface is black from behind (one-sided), and Mitsuba's
/// `twosided` gives the back its own BSDF, evaluated with the normal flipped.
#[derive(Clone, Debug)]
pub struct Material {
    front: Bsdf,
    back: Option<Bsdf>,
}

impl Material {
    /// The material a description names.
    pub fn new(desc: &MaterialDesc) -> Material {
        Material { front: Bsdf::new(&desc.front), back: desc.back.as_ref().map(Bsdf::new) }
    }

    /// The BSDF seen from direction `wo` (world space, pointing away from the surface) at a
    /// point with shading normal `n_shading`; `None` when that side does not scatter.
    pub fn at(&self, n_shading: Vec3, wo: Vec3) -> Option<SurfaceBsdf<'_>> {
        let cos = n_shading.dot(wo);
        if cos > 0.0 {
            Some(SurfaceBsdf { frame: Frame::from_z(n_shading), bsdf: &self.front })
        } else if cos < 0.0 {
            let bsdf = self.back.as_ref()?;
            Some(SurfaceBsdf { frame: Frame::from_z(-n_shading), bsdf })
        } else {
            None
        }
    }
}

/// A BSDF placed at a hit: world-space directions in, world-space directions out.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceBsdf<'a> {
    frame: Frame,
    bsdf: &'a Bsdf,
}

impl SurfaceBsdf<'_> {
    /// The shading normal on the side being shaded.
    pub fn normal(&self) -> Vec3 {
        self.frame.n
    }
    /// f(wo, wi) without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        self.bsdf.eval(self.frame.to_local(wo), self.frame.to_local(wi))
    }
    /// Solid-angle pdf of sampling `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.bsdf.pdf(self.frame.to_local(wo), self.frame.to_local(wi))
    }
    /// Samples a world-space direction.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2) -> Option<BsdfSample> {
        let s = self.bsdf.sample(self.frame.to_local(wo), uc, u)?;
        Some(BsdfSample { wi: self.frame.to_world(s.wi), ..s })
    }
    /// True when only delta lobes remain.
    pub fn is_delta(&self) -> bool {
        self.bsdf.is_delta()
    }
}
