//! Materials: the textured BSDF description of each side of a surface, evaluated at a hit
//! into a [`Bsdf`] placed in world space ([`SurfaceBsdf`]).

use super::microfacet::Microfacet;
use super::{Bsdf, BsdfFlags, BsdfSample, Conductor, ConductorFresnel, Diffuse, RoughConductor, TransportMode};
use crate::color::Rgb;
use crate::math::{Frame, Vec2, Vec3};
use crate::scene::{BsdfDesc, MaterialDesc};
use crate::texture::TextureContext;

impl BsdfDesc {
    /// The BSDF with its textured parameters evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Bsdf {
        match self {
            BsdfDesc::Diffuse { reflectance } => Bsdf::Diffuse(Diffuse::new(reflectance.eval(ctx))),
            BsdfDesc::Plastic(d) => Bsdf::Plastic(d.evaluate(ctx)),
            BsdfDesc::RoughPlastic(d) => Bsdf::RoughPlastic(d.evaluate(ctx)),
            BsdfDesc::Principled(d) => Bsdf::Principled(d.evaluate(ctx)),
            BsdfDesc::Conductor(d) => Bsdf::Conductor(Conductor::new(
                ConductorFresnel::Complex { eta: d.eta, k: d.k },
                d.specular_reflectance.eval(ctx),
            )),
            BsdfDesc::RoughConductor(d) => Bsdf::RoughConductor(RoughConductor::new(
                Microfacet::new(d.distribution, d.alpha_u.eval_f32(ctx), d.alpha_v.eval_f32(ctx)),
                ConductorFresnel::Complex { eta: d.eta, k: d.k },
                d.specular_reflectance.eval(ctx),
            )),
            BsdfDesc::Dielectric(d) => Bsdf::Dielectric(d.evaluate(ctx)),
            BsdfDesc::RoughDielectric(d) => Bsdf::RoughDielectric(d.evaluate(ctx)),
            BsdfDesc::ThinDielectric(d) => Bsdf::ThinDielectric(d.evaluate(ctx)),
        }
    }
}

/// A surface's BSDFs. Mitsuba semantics: reflection-only models are one-sided (black from
/// behind, the side being decided by `wo` against the shading normal) unless wrapped in
/// `twosided`, which gives the back a BSDF of its own, evaluated with the normal flipped.
/// Models that transmit light tell the sides apart themselves.
#[derive(Clone, Debug)]
pub struct Material {
    front: BsdfDesc,
    back: Option<BsdfDesc>,
}

impl Material {
    /// The material a description names.
    pub fn new(desc: &MaterialDesc) -> Material {
        Material { front: desc.front.clone(), back: desc.back.clone() }
    }

    /// The BSDF seen from direction `wo` (world space, pointing away from the surface) at a
    /// point with shading normal `n_shading`; `None` when that side does not scatter.
    pub fn at(&self, n_shading: Vec3, wo: Vec3, ctx: &TextureContext) -> Option<SurfaceBsdf> {
        let cos = n_shading.dot(wo);
        let front = self.front.evaluate(ctx);
        if front.handles_both_sides() && self.back.is_none() {
            return Some(SurfaceBsdf { frame: Frame::from_z(n_shading), bsdf: front });
        }
        if cos > 0.0 {
            Some(SurfaceBsdf { frame: Frame::from_z(n_shading), bsdf: front })
        } else if cos < 0.0 {
            let back = self.back.as_ref()?.evaluate(ctx);
            Some(SurfaceBsdf { frame: Frame::from_z(-n_shading), bsdf: back })
        } else {
            None
        }
    }
}

/// A BSDF placed at a hit: world-space directions in, world-space directions out.
#[derive(Clone, Debug)]
pub struct SurfaceBsdf {
    frame: Frame,
    bsdf: Bsdf,
}

impl SurfaceBsdf {
    /// The shading normal of the local frame (+z).
    pub fn normal(&self) -> Vec3 {
        self.frame.n
    }
    /// f(wo, wi) without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        self.bsdf.eval(self.frame.to_local(wo), self.frame.to_local(wi), mode)
    }
    /// Solid-angle pdf of sampling `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        self.bsdf.pdf(self.frame.to_local(wo), self.frame.to_local(wi), mode)
    }
    /// Samples a world-space direction.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let s = self.bsdf.sample(self.frame.to_local(wo), uc, u, mode)?;
        Some(BsdfSample { wi: self.frame.to_world(s.wi), ..s })
    }
    /// The lobes of the BSDF.
    pub fn flags(&self) -> BsdfFlags {
        self.bsdf.flags()
    }
}
